/* rbs/analysis.h — motion classification, spectral components and the events of doc/method.md §5. Operates on the
 * data model of rbs/results.h (types only). */
#ifndef RBS_ANALYSIS_H
#define RBS_ANALYSIS_H

#include <stddef.h>
#include "rbs/result.h"

#define RBS_BIF_SPREAD 1e-3     /* clearance units: kept Poincaré spread that ends period-1 */
#define RBS_PERIOD_TOL 1e-3     /* clearance units: |P(k+n) − P(k)| below this = period n ... */
#define RBS_PERIOD_MAX 8
#define RBS_PERIOD_REL 2e-3     /* ... and below this fraction of the cloud's spread (genuine period-n sets of the
                                 * shipped variants return within 2e-4 of it; the tori just past their
                                 * Neimark–Sacker points within 8e-3 .. 0.14) */
#define RBS_PERIOD_ROT_TOL 0.01 /* ... and n × the cloud's rotation number within this of an integer */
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

/* Rotation number of the Poincaré points about their centroid in the disk plane (x1, y1): the mean angle
 * advance per revolution over the first `steps` steps (0 or more than n − 1: all), in turns (−½, ½]. For a
 * torus section it is the torus rotation number (mod 1, up to sign); for a period-n set over a multiple of n
 * steps exactly p/n. NAN with fewer than 3 points. */
double rbs_analysis_rotation(const double *P, size_t n, size_t stride, size_t steps);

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
/* Where the coast-down regains period-1 below a located loss (issue 22). S: the coast-down's n speeds in run
 * order (descending). A speed counts when its outcome is ok and it settled: classified period-1, or
 * its transient ended by the settle test (settle_win > 0; with NaN, from files without the key: a kept
 * spread neither growing nor shrinking by more than RBS_SPREAD_GROWTH between the halves of its window);
 * the others are left out (*excluded). Going down, hi = the lowest counted
 * non-period-1 speed above the first counted period-1 speed lo. Returns RBS_HYST_BRACKET when hi < loss
 * (a settled whirl coexists with the stable orbit below the loss), RBS_HYST_NONE when period-1 is
 * regained with no counted non-period-1 speed below the loss, RBS_HYST_UNKNOWN when no counted period-1
 * speed follows (lo, hi NAN) or n = 0. */
int rbs_analysis_regain(const rbs_speed_result *S, size_t n, double loss, double *lo, double *hi,
                        unsigned *excluded);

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

/* ---- periodic windows inside the whirl, the dominant journal line, threshold sensitivity ---- */
#define RBS_LINE_MIN_ORDER 0.05 /* lowest order the dominant line is looked for at (below: the drift of a
                                 * slow transient, not a whirl) */

/* Dominant line of a speed's stored amplitude spectrum (coord 0: Y1, 1: Y2; bin k = order k·order_step):
 * the largest finite bin at order >= RBS_LINE_MIN_ORDER. Returns its order and *amp (may be NULL) its
 * amplitude [clearances]; NAN (both) without a spectrum or with order_step <= 0. */
double rbs_analysis_dominant_line(const rbs_speed_result *s, int coord, double order_step, double *amp);

/* ---- whirl ratio and direction from the full spectra (issue 23; doc/method.md §5) ---- */
#define RBS_FULLWHIRL_MIN_ORDER 0.05 /* |order| above this ... */
#define RBS_FULLWHIRL_MAX_ORDER 0.9  /* ... and below this is sub-synchronous */
#define RBS_FULLWHIRL_REL_1X 0.05    /* significant: >= this share of the forward 1x line ... */
#define RBS_FULLWHIRL_MIN_AMP 1e-3   /* ... and >= this [clearance units] */

/* Dominant sub-synchronous line of a speed's amplitude spectrum of Y1 (coord 0) or Y2 (coord 1), bins at
 * order k·order_step: the largest bin with RBS_FULLWHIRL_MIN_ORDER < order < RBS_FULLWHIRL_MAX_ORDER, when
 * significant (>= RBS_FULLWHIRL_MIN_AMP and >= RBS_FULLWHIRL_REL_1X of the 1x component comp1x[coord], or of
 * the spectrum at 1x when that is not finite). Returns its order (*amp its amplitude, may be NULL), NAN
 * otherwise. The whirl figure draws it (rbs_fig_whirl_ratio). */
double rbs_analysis_subsync_line(const rbs_speed_result *s, int coord, double order_step, double *amp);

/* Dominant sub-synchronous line of a speed's full spectrum (coord 0: disk x1 + i y1, 1: journal x2 + i y2;
 * bins j at order (j − (n_spectrum − 1))·order_step): the largest bin with RBS_FULLWHIRL_MIN_ORDER < |order| <
 * RBS_FULLWHIRL_MAX_ORDER, when significant. Returns its signed order (> 0 forward whirl, < 0 backward) and
 * *amp (may be NULL) its amplitude [clearances]; NAN (both) without a full spectrum, with order_step <= 0 or
 * when the line is not significant. */
double rbs_analysis_full_whirl(const rbs_speed_result *s, int coord, double order_step, double *amp);

/* The dominant full-spectrum sub-synchronous line of one coordinate tracked over a method's speeds (in
 * ascending speed order): how many speeds carry a forward / a backward one, the first and last such speed
 * [rad/s] with their whirl ratios |order|, and the range of the ratio over the forward and over the backward
 * speeds (NAN when there are none). n_speeds: speeds with a full spectrum. */
typedef struct rbs_whirl_track {
    unsigned n_speeds, n_forward, n_backward;
    double first_speed, first_ratio, last_speed, last_ratio;
    int first_dir, last_dir;  /* +1 forward, -1 backward, 0 none */
    double fwd_min, fwd_max, bwd_min, bwd_max;
} rbs_whirl_track;
void rbs_analysis_whirl_track(const rbs_method_result *m, int coord, double order_step, rbs_whirl_track *out);

/* The run-up speed of m with the smallest finite speed above last [rad/s] (-INFINITY for the first), NULL
 * after the largest or for m NULL: the speeds in ascending order without sorting them (borrowed from m). */
const rbs_speed_result *rbs_analysis_next_speed(const rbs_method_result *m, double last);

/* Mean of the seal's whirl-frequency ratio k/(C Ω) (linear_coefficients seal_wfr) over the run-up speeds in
 * [lo, hi] [rad/s] with a finite value; *n (may be NULL) the speeds used. NAN when there are none. */
double rbs_analysis_seal_wfr_mean(const rbs_method_result *m, double lo, double hi, unsigned *n);

/* The 8 linearised coefficients of one element at speed v [rad/s] (issue 23): element 0 the seal (isotropic
 * Muszynska form: kxx = kyy = K, kxy = −kyx = k, cxx = cyy = C, cxy = −cyx = c), 1 bearing 2, 2 bearing 3;
 * k[4] = kxx kxy kyx kyy [N/m], c[4] = cxx cxy cyx cyy [N s/m]. Linear interpolation between the nearest run-up
 * speeds below and above v with all 8 finite (*lo, *hi: those speeds; *lo == *hi when v is a swept speed or
 * only one side has values, which is then taken as is). Returns 0 when no speed has them (k, c NAN). */
/* The speed ranges where the linearised rotor is unstable (issue 23: the Bode is not a steady response
 * there): runs of run-up speeds whose modes[i].max_re > 0, each widened to the zero of max_re interpolated
 * linearly towards the stable neighbour on either side (the sweep's end when there is none). Speeds without
 * modes or with a non-finite max_re count as stable. lo[k], hi[k] [rad/s], ascending; returns the number
 * of ranges (at most cap stored; the count is of all). The speeds must be ascending (as a run-up is). */
size_t rbs_analysis_unstable_ranges(const rbs_method_result *m, double *lo, double *hi, size_t cap);

int rbs_analysis_coeffs_at(const rbs_method_result *m, double v, int element, double k[4], double c[4], double *lo,
                           double *hi);

/* Distinct Poincaré points: how many of the n points have no earlier point within tol in every
 * displacement (max norm over x1 y1 x2 y2). n for a cloud, n' for a period-n' orbit whose clusters are more
 * than tol apart and less than tol wide. */
unsigned rbs_analysis_distinct_points(const double *P, size_t n, size_t stride, double tol);

/* Periodic windows of a method (speeds sorted by speed, motions as classified): every maximal run of
 * consecutive grid speeds with outcome ok classified period-1 or period-n whose grid neighbours right
 * below and right above are both quasi-periodic or chaotic with outcome ok (strictly inside an irregular
 * stretch: a run next to a contact, transient or unfinished speed, or at either end of the sweep, is none).
 * The first cap windows go to w with their evidence (rbs_periodic_window: bounds, periods, the return
 * distance, the distinct points at period_tol [C], the journal's dominant line, the neighbours' spread).
 * Returns the number of windows (may exceed cap). */
size_t rbs_analysis_windows(const rbs_method_result *mr, double period_tol, double order_step, rbs_periodic_window *w,
                            size_t cap);

/* The events recomputed with both Poincaré tolerances (RBS_BIF_SPREAD, RBS_PERIOD_TOL) multiplied by
 * factor, from the stored Poincaré points (no new simulation): every speed with outcome ok is classified
 * again, the transient rule applied again (rbs_analysis_transient), then the critical speed, bifurcation
 * point and oil whirl (events[], the stability threshold unchanged: it does not read the Poincaré points),
 * the coast-down return and the periodic windows. mr is not changed. Returns RBS_OK or RBS_ENOMEM. */
int rbs_analysis_threshold_case(const rbs_method_result *mr, double order_step, double factor, rbs_threshold_case *out);

/* After rbs_analysis_events and rbs_analysis_coastdown: the journal's dominant Y2 line at the oil-whirl
 * speed (whirl_line_order, whirl_line_amp; appended to the oil whirl's evidence), the periodic windows
 * (windows, n_windows) and the threshold sensitivity (sensitivity[0]: factor 0.5, [1]: 2); sets annotated.
 * order_step: the spectra's order spacing (rbs_results.spectrum_order_step). Returns RBS_OK or
 * RBS_ENOMEM. */
int rbs_analysis_annotate(rbs_method_result *mr, double order_step);

#endif
