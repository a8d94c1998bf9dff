/* rbs/fig_stability.h — Campbell and stability diagram (src/render/fig_stability.c). */
#ifndef RBS_FIG_STABILITY_H
#define RBS_FIG_STABILITY_H

#include "rbs/figures.h"
#include "rbs/plot.h"
#include "rbs/result.h"

/* One crossing of δ = 0 by one mode between two swept speeds (linear interpolation). */
typedef struct rbs_stability_crossing {
    double speed;      /* [rad/s] */
    double wd;         /* damped natural frequency there [rad/s] */
    int mode;          /* 1-based index of the mode at the lower speed (frequency order of the stored modes) */
    int destabilising; /* 1: δ goes from >= 0 to < 0 with rising speed; 0: it becomes stable again */
} rbs_stability_crossing;

/* Every crossing of δ = 0 of every stored mode of m, by ascending speed, from core's one mode tracker
 * (rbs_stability_method_crossings, the one behind the verdict's zero_crossings). Writes up to cap
 * crossings into out (at most RBS_CRITERIA_MAX_CROSSINGS) and returns how many there are (may exceed
 * cap). 0 when m or its modes are NULL. */
size_t rbs_fig_stability_crossings(const rbs_method_result *m, rbs_stability_crossing *out, size_t cap);

/* Where the Campbell figure put its "mode j" labels (issue 23: for tests that each lies on its own curve). */
typedef struct rbs_fig_mode_label {
    int panel;     /* 0: (a) damped natural frequencies, 1: (b) log decrement */
    int method;    /* RBS_METHOD_* whose curves are labelled (VP, or traditional when VP has no modes) */
    size_t mode;   /* 0-based mode index j (the label reads "mode j+1") */
    rbs_box box;   /* the label's box [pt] */
} rbs_fig_mode_label;
typedef struct rbs_fig_stability_layout {
    rbs_axes panel[2];            /* the axes of (a) and (b) as laid out (data to page: rbs_plot_px/py) */
    rbs_fig_mode_label labels[12];
    size_t n;
} rbs_fig_stability_layout;

/* Draw the Campbell figure f of r into (x, y, w, h) [pt] of cv as rbs_figure_draw does and fill *out (the
 * caller's) with its panels' axes and its mode labels' boxes. Returns the drawing's status. */
int rbs_fig_stability_layout_draw(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                                  const rbs_figure *f, rbs_fig_stability_layout *out, rbs_error *err);

/* Damped natural frequencies and log decrements of the linearised model against speed. */
extern const rbs_figure_kind rbs_fig_stability_campbell;

#endif
