/* rbs/analysis.h — motion classification, spectral components and the events of doc/method.md §5. Operates on the
 * data model of rbs/results.h (types only). */
#ifndef RBS_ANALYSIS_H
#define RBS_ANALYSIS_H

#include <stddef.h>
#include "rbs/result.h"

#define RBS_BIF_SPREAD 1e-3     /* clearance units: kept Poincaré spread that ends period-1 */
#define RBS_PERIOD_TOL 1e-3     /* clearance units: |P(k+n) − P(k)| below this = period n */
#define RBS_PERIOD_MAX 8
#define RBS_CHAOS_DIVERGENCE 0.25 /* mean log neighbour divergence per revolution above this = chaotic */
#define RBS_CHAOS_STEPS 4       /* revolutions the neighbour pairs are followed for that estimate */
#define RBS_WHIRL_BAND_LO 0.40
#define RBS_WHIRL_BAND_HI 0.60
#define RBS_WHIRL_RATIO 5.0     /* journal sub-synchronous component / 1× component */
#define RBS_WHIRL_AMP 0.5       /* journal half peak-to-peak of Y2 [c] */

/* Classify n Poincaré points (stride doubles apart; the first 4 values are x1 y1 x2 y2, the next 4 their
 * velocities). Returns RBS_MOTION_PERIOD1/PERIODN/QUASI/CHAOTIC; *period gets n (1 for period-1, 0 for
 * quasi/chaos); *spread the largest range of the four displacements; *divergence the mean log growth per
 * revolution of nearest-neighbour distances, as the slope over RBS_CHAOS_STEPS revolutions (0 when not
 * computed). */
int rbs_analysis_motion(const double *P, size_t n, size_t stride, int *period, double *spread, double *divergence);

/* Range (max − min) of coordinate q over the points. */
double rbs_analysis_spread(const double *P, size_t n, size_t stride, int q);

/* From an amplitude spectrum over `revs` revolutions (bin k = order k/revs): the 1× amplitude and the
 * largest component in [0.40, 0.60]× with its order. */
void rbs_analysis_components(const double *amp, size_t nbins, unsigned revs, double *c1x, double *chalf,
                             double *half_order);

/* Vertex abscissa of the parabola through (x[i], y[i]), i = 0..2 (x[1] when degenerate). */
double rbs_analysis_parabola_vertex(const double *x, const double *y);

/* Events of one method from its per-speed results (sorted by speed) and modes (may be NULL):
 * critical speed, bifurcation point, oil-film instability and linear stability threshold, each with its
 * rule, evidence, or the reason it is absent. Also the linearised critical speed estimate. */
void rbs_analysis_events(rbs_method_result *mr);

/* Coast-down return of period-1. S: the coast-down's n speeds in run order (descending speed). Returns the
 * index of the first speed going down whose disk Poincaré spread (x1, y1) is <= RBS_BIF_SPREAD (the
 * threshold of the run-up's bifurcation rule) after at least one speed with a larger spread; speeds that
 * ended in contact or divergence are skipped (as the bifurcation rule skips them). n when none. */
size_t rbs_analysis_coastdown_return(const rbs_speed_result *S, size_t n);

/* The coast-down's method fields from mr->coast (all NAN without one): coastdown_return (the speed of
 * rbs_analysis_coastdown_return), hysteresis_width = bifurcation_speed − coastdown_return (both grid
 * speeds; NAN when either is absent), coastdown_lowest (the last speed the coast-down ran). Call after
 * rbs_analysis_events. */
void rbs_analysis_coastdown(rbs_method_result *mr);
/* Transients near the loss of synchronous stability: 1 when the kept Poincaré spread grows through the
 * window — the largest displacement range over the second half of the n points exceeds the first half's
 * by more than RBS_SPREAD_GROWTH (relative), with the second half's range above RBS_PERIOD_TOL / 10.
 * 1 %: a spiral growing like |mu|^k with |mu| = 1 + 4.4e-4 grows 3.4 % over half of a 150-revolution
 * window; settled tori of the shipped variants differ by < 0.5 % between the halves. */
#define RBS_SPREAD_GROWTH 0.01
#define RBS_TRANSIENT_MU_TOL 1e-3  /* |max |mu| - 1| below this + a growing spread = motion "transient" */
int rbs_analysis_spread_growing(const double *P, size_t n, size_t stride);

/* Reclassify as RBS_MOTION_TRANSIENT (period 0) every speed without contact classified period-n,
 * quasi-periodic or chaotic whose Poincaré spread is still growing (rbs_analysis_spread_growing) while its
 * continued period-1 orbit has |max |mu| - 1| < 1e-3 (floquet_status RBS_FLOQ_OK). Returns the count. */
size_t rbs_analysis_transient(rbs_method_result *mr);

#endif
