/* rbs/figkit.h — what every figure family shares (src/render/figkit.c): the two method styles, the
 * method lookup, the padded speed axis, event lines, number formats of speeds, and the helper that
 * appends a figure instance to an expansion. Used by src/render/fig_*.c and the report's texts. */
#ifndef RBS_FIGKIT_H
#define RBS_FIGKIT_H

#include "rbs/canvas.h"
#include <stddef.h>

#include "rbs/figures.h"
#include "rbs/plot.h"
#include "rbs/results.h"

/* Text and muted grey of every figure. */
static const rbs_rgb RBS_FIGKIT_INK = {0.13, 0.13, 0.13};
static const rbs_rgb RBS_FIGKIT_MUTED = {0.45, 0.45, 0.45};
/* issue 23: the baseline a regressed figure of the nightly is drawn against (rbs_figure.overlay): grey, dashed,
 * under the current data, named "baseline ..." in the figure's legend. */
static const rbs_series_style RBS_FIGKIT_BASELINE = {{0.55, 0.55, 0.55}, 1.0, 1, RBS_MARK_NONE, 0, 0.0, 1.0};

/* The methods of the vocabulary in an order, as ids (RBS_METHOD_*), k = 0 .. rbs_figkit_nmethods() - 1 (absent
 * ones are skipped by the figures through rbs_figkit_method; -1 for k out of range). Drawing order: descending
 * rank (rbs_method_info), so the first-ranked method (VP, the subject) is drawn last, on top; report order:
 * rank ascending (VP first). */
int rbs_figkit_nmethods(void);
int rbs_figkit_draw_id(int k);
int rbs_figkit_report_id(int k);
/* The method's rank (rbs_method_info: 0 the subject, VP; 1 traditional); RBS_NMETHODS for an unknown id. */
int rbs_figkit_rank(int method);
/* 1 when name is "<group>-<m>" for a method m (its name, rbs_method_name) other than method: the group of one
 * method, which leaves the others out; 0 otherwise (the group itself, or any other name). */
int rbs_figkit_other_method(const char *name, const char *group, int method);

#define RBS_FIGKIT_TRY(x)                                                                                          \
    do {                                                                                                          \
        int st_ = (x);                                                                                            \
        if (st_ != RBS_OK)                                                                                        \
            return st_;                                                                                           \
    } while (0)

/* The method's style from its identity (rbs_method_info): its colour; rank 0 (VP) solid with filled circles,
 * the others dashed with open squares. method = RBS_METHOD_*. */
rbs_rgb rbs_figkit_method_color(int method);
rbs_series_style rbs_figkit_method_style(int method);

const char *rbs_figkit_method_label(int method);        /* its title: "VP", "traditional" */
const char *rbs_figkit_mode_text(const char *mode);     /* "run-up (continuation)", ... */
/* Parameter value by section/key (NAN when absent or textual). */
double rbs_figkit_param(const rbs_results *r, const char *section, const char *key);

/* The method's results, NULL when that method was not run (or method is out of range). */
const rbs_method_result *rbs_figkit_method(const rbs_results *r, int method);
/* 1 when the method has at least one speed with a spectrum of 2 bins or more. */
int rbs_figkit_has_spectra(const rbs_results *r, int method);
/* 1 when any method of r has (rbs_figkit_has_spectra). */
int rbs_figkit_any_spectra(const rbs_results *r);
/* Index of the swept speed nearest to speed [rad/s] (0 when there are none). */
size_t rbs_figkit_nearest_speed(const rbs_method_result *m, double speed);
/* "880", "882.5" or "—" (not finite). */
void rbs_figkit_fmt_speed(char *buf, size_t len, double v);
/* White background of a region [pt]. */
void rbs_figkit_white(rbs_canvas *cv, double x, double y, double w, double h);
/* The speed axis of the sweep, padded and rounded outwards to 50 or 10 rad/s. */
void rbs_figkit_speed_range(const rbs_results *r, double *lo, double *hi);
/* Event lines of one method on a speed axis; labels staggered so the two methods do not collide. */
int rbs_figkit_event_lines(rbs_axes *ax, const rbs_method_result *m, int method, int with_threshold, rbs_error *err);
/* issue 23: the events of a baseline's method m (NULL: none) as unlabelled grey dashed lines, under the current
 * ones (the stability threshold too when with_threshold). */
int rbs_figkit_baseline_lines(rbs_axes *ax, const rbs_method_result *m, int with_threshold, rbs_error *err);
/* A light vertical band from data x0 to x1 [speed] over the plot height (after layout), colour c at alpha. */
void rbs_figkit_band(rbs_axes *ax, double x0, double x1, rbs_rgb c, double alpha);
/* The operating range on a speed axis (after layout, before the data): the band from minimum to maximum
 * continuous speed shaded light and the trip speed as a dashed grey line labelled in rpm; nothing without
 * an operating range. */
int rbs_figkit_operating(rbs_axes *ax, const rbs_results *r, rbs_error *err);
/* issue 23: its two halves, for a figure whose trip label must avoid its curves (rbs_plot_axes_avoid set
 * between them): the band, then the trip line and label. */
void rbs_figkit_operating_band(rbs_axes *ax, const rbs_results *r);
int rbs_figkit_trip_line(rbs_axes *ax, const rbs_results *r, rbs_error *err);
/* The same on a dark map (heat maps; issue 23: the operating range visible there): the band lightened, its
 * edges as light lines, "operating" along it, the trip line light grey. */
int rbs_figkit_operating_dark(rbs_axes *ax, const rbs_results *r, rbs_error *err);

/* The Poincaré points of coordinate k (0..3: x1, y1, x2, y2) of method m, the coast-down branch first and
 * then the run-up, as one array *xy of 2·N doubles (N = *n_coast + *n_up): speeds [rad/s] in xy[0..N),
 * values in xy[N..2N). The caller frees *xy. RBS_ENOMEM. */
int rbs_figkit_poincare_points(const rbs_method_result *m, int k, double **xy, size_t *n_coast, size_t *n_up,
                               rbs_error *err);
/* The range of coordinate k over the Poincaré points of both methods, run-up and coast-down, so that the
 * two methods' maps share their axes and no point is clipped; *lo > *hi when there are none. */
void rbs_figkit_poincare_range(const rbs_results *r, int k, double *lo, double *hi);
/* Legend entries for the methods present, in report order (VP first): the method's style with markers of
 * marker_size [pt] and the label "<title><suffix>" (written to text[*n], pointed to by labels[*n]), the method id
 * in ids[*n] (ids may be NULL), appended at index *n of each (room for RBS_NMETHODS more). */
void rbs_figkit_method_legend(const rbs_results *r, double marker_size, const char *suffix, char (*text)[64],
                              const char **labels, rbs_series_style *styles, int *ids, size_t *n);

/* A panel on the speed axis in region b [pt]: abscissa the padded speed range (rbs_figkit_speed_range,
 * "Ω [rad/s]" with its rpm axis), ordinate [lo, hi] labelled ylabel, the title; laid out, with the grid and
 * the operating range drawn (before the data). */
int rbs_figkit_speed_axes(rbs_axes *ax, rbs_canvas *cv, rbs_box b, const rbs_results *r, double lo, double hi,
                          const char *ylabel, const char *title, rbs_error *err);
/* The same with the band but without the trip line (issue 23): the caller sets the data the trip label avoids
 * (rbs_plot_axes_avoid) and calls rbs_figkit_trip_line before drawing its data. */
int rbs_figkit_speed_axes_band(rbs_axes *ax, rbs_canvas *cv, rbs_box b, const rbs_results *r, double lo, double hi,
                               const char *ylabel, const char *title, rbs_error *err);

/* A legend row across the top of a figure's region (x, *y, w, *h): outside the plots, so it covers no data
 * and no label; *y and *h are moved below it. */
int rbs_figkit_legend_top(rbs_canvas *cv, double x, double *y, double w, double *h, const char *const *labels,
                          const rbs_series_style *styles, size_t n, rbs_error *err);

/* Append an instance to out[*n] (at most cap); a name already there is not added twice. */
int rbs_figkit_add(rbs_figure *out, size_t cap, size_t *n, int kind, int method, int coord, size_t hist,
                   const char *id, const char *title, rbs_error *err);

#endif
