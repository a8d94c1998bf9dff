/* plot_priv.h — private to src/render/plot*.c: what the pieces of the plotting layer share (the ink
 * colour, the axis helpers, the polyline simplifier). Not installed; see rbs/plot.h for the interface. */
#ifndef RBS_PLOT_PRIV_H
#define RBS_PLOT_PRIV_H

#include "rbs/plot.h"

/* axis layout [pt] */
#define TICK_LEN 3.0
#define PAD 2.0
#define GAP_X 5.0  /* minimal horizontal gap between x tick labels */
#define GAP_Y 2.0  /* minimal vertical gap between y tick labels */

/* Polyline simplification while emitting a path: a point is left out when the segment from the last
 * emitted point to the next one passes within POLY_TOL [user units, pt] of it and of every point left out
 * since (at most POLY_RUN in a row), so the drawn line differs from the data by less than POLY_TOL — far
 * below a line width, invisible at any zoom, but dense series (spectra with thousands of bins, long time
 * histories) write a fraction of the path. No allocation. */
#define POLY_TOL 0.03
#define POLY_RUN 64

typedef struct poly {
    rbs_canvas *cv;
    int open;
    double ax, ay;                      /* last emitted point */
    size_t k;                           /* pending points (left out so far, the last is the candidate) */
    double px[POLY_RUN], py[POLY_RUN];
} poly;

/* plot.c */
extern const rbs_rgb rbs_pl_ink;
double rbs_pl_axis_frac(const rbs_axis *a, double v);
void rbs_pl_axis_label_text(const rbs_axis *a, char *buf, size_t len);
void rbs_pl_axis_ticks(rbs_axis *a, size_t max_ticks);
void rbs_pl_set_rgb(rbs_canvas *cv, rbs_rgb c, double alpha);

/* plot_maps.c */
void rbs_pl_thin_ticks(rbs_canvas *cv, rbs_axis *a, size_t maxt, double p0, double scale, double extent, double gap);

/* plot_series.c */
void rbs_pl_poly_end(poly *p);
void rbs_pl_poly_point(poly *p, double x, double y);

#endif
