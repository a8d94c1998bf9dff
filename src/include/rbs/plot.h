/* rbs/plot.h — a small plotting layer over rbs_canvas with pango text (src/render/plot.c): axes with
 * round-number ticks laid out so labels never overlap or leave the region, lines, scatter clouds, heat
 * maps with contour lines, colour bars, legends and an oblique waterfall with hidden-line removal.
 *
 * Units: user space of the canvas in points (1/72 in). The caller scales the canvas (or the cairo
 * context under it) for raster output.
 * Text is pango markup ("x<sub>1</sub> = X<sub>1</sub>/C", "Ω [rad/s]"). All calls draw into a rectangle
 * given by the caller; nothing is drawn outside it. Errors: the canvas's sticky status is checked and
 * mapped to RBS_ELIB with a message. */
#ifndef RBS_PLOT_H
#define RBS_PLOT_H

#include "rbs/canvas.h"
#include <stddef.h>

#include "rbs/error.h"

#define RBS_PLOT_FONT "DejaVu Sans"
#define RBS_PLOT_MAX_TICKS 24

typedef struct rbs_rgb {
    double r, g, b;
} rbs_rgb;

enum { RBS_MARK_NONE = 0, RBS_MARK_CIRCLE = 1, RBS_MARK_SQUARE = 2, RBS_MARK_TRIANGLE = 3, RBS_MARK_DOT = 4 };

/* How a data series looks (the two methods' fixed styles: rbs_figkit_method_style in rbs/figkit.h). */
typedef struct rbs_series_style {
    rbs_rgb color;
    double line_width;   /* [pt]; 0 = no line */
    int dashed;          /* 1: dashed line */
    int marker;          /* RBS_MARK_* */
    int filled;          /* filled (1), open with a white inside (0), or a ring over what is below (-1) */
    double marker_size;  /* [pt] diameter */
    double alpha;        /* 0..1 */
} rbs_series_style;

/* Style constants used by every figure. */
#define RBS_PLOT_TICK_PT 7.0     /* tick label size */
#define RBS_PLOT_LABEL_PT 8.0    /* axis label size */
#define RBS_PLOT_TITLE_PT 8.5    /* panel title size */
#define RBS_PLOT_AXIS_LW 0.6     /* frame line width */

typedef struct rbs_box {
    double x, y, w, h;
} rbs_box;

/* One axis: range, scale, chosen ticks and their label boxes (after layout). */
typedef struct rbs_axis {
    double min, max;
    int log;                         /* log10 scale (min > 0) */
    int hidden;                      /* no ticks or labels (e.g. the depth of a waterfall) */
    char label[160];                 /* pango markup */
    size_t nticks;
    double ticks[RBS_PLOT_MAX_TICKS];
    char tick_text[RBS_PLOT_MAX_TICKS][48];
    rbs_box tick_box[RBS_PLOT_MAX_TICKS];
    int exp10;                       /* labels are value / 10^exp10, the label says "×10^exp10" */
} rbs_axis;

typedef struct rbs_axes {
    rbs_canvas *cv;
    rbs_box outer;                   /* region given by the caller */
    rbs_box plot;                    /* data area after layout */
    rbs_axis x, y;
    /* optional secondary x axis at the top: value = x2_scale × x (its own round ticks, label x2.label left of
     * its tick labels); x2_scale = 0: none. An x axis labelled "Ω [rad/s]..." gets the rpm axis
     * (x2_scale = 30/π, label "rpm") at layout unless x2_scale < 0 (rbs_plot_axes_secondary_x(ax, -1, NULL)). */
    rbs_axis x2;
    double x2_scale;
    char title[200];                 /* markup, above the plot */
    int equal_aspect;                /* 1: one data unit is the same length on both axes */
    int grid;                        /* 1: light grid lines at ticks */
    int laid_out;
    size_t nplaced;                  /* labels and legends placed inside the plot (they avoid each other) */
    rbs_box placed[24];
    rbs_box title_box;               /* where the title goes (after layout; wrapped, never cut short) */
    int title_lines;                 /* lines of the title (0: none) */
    /* data that labels and legends avoid (rbs_plot_axes_avoid; not owned, valid while drawing) */
    const double *avoid_x, *avoid_y;
    size_t avoid_n, avoid_stride;
    /* 1: a vertical line's label (rbs_plot_vline) that would cover avoided data anywhere along the line is
     * left out rather than drawn over them (dense clouds; the caption names the line) */
    int labels_off_data;
    /* issue 23: 1: the avoided data are curves (rbs_plot_trace): a vertical line's label keeps 1.5 pt clear of
     * them, and one that would cover them wherever it goes is shortened to its number ("trip 6300 rpm" ->
     * "6300 rpm") where that fits clear of them; else the full label, fewest points covered */
    int labels_off_curves;
    /* issue 23: > 0: the plot region at most plot_max_w wide and plot_max_h high [pt], centred in the room the
     * labels leave (the panels of one figure laid out at one plot size); 0: as large as the room allows */
    double plot_max_w, plot_max_h;
    rbs_box room;                    /* after layout: the room the labels leave the plot (before aspect and caps) */
    /* issue 23: 1: the title starts at the region's left edge (not the plot's), so a small panel's title has the
     * region's width */
    int title_left;
} rbs_axes;

/* Text: draw markup at (x, y) with the anchor (ax, ay) in 0..1 of the text box (0,0 = top left), rotated
 * by angle (radians, counter-clockwise on the page). size in pt. The box drawn is returned in *box (may
 * be NULL). Returns RBS_OK or RBS_ELIB (bad markup or cairo error). */
int rbs_plot_text(rbs_canvas *cv, double x, double y, const char *markup, double size, double ax, double ay,
                  double angle, rbs_rgb color, rbs_box *box, rbs_error *err);

/* Unrotated text at (x, y) (anchor ax, ay) shortened with an ellipsis to at most maxw pt. */
int rbs_plot_text_fit(rbs_canvas *cv, double x, double y, const char *markup, double size, double maxw, double ax,
                      double ay, rbs_rgb color, rbs_error *err);

/* Size of markup at size pt (unrotated). */
int rbs_plot_text_size(rbs_canvas *cv, const char *markup, double size, double *w, double *h, rbs_error *err);

/* Text wrapped to width w (pt), top-left at (x, y). Height used in *h. */
int rbs_plot_text_wrapped_size(rbs_canvas *cv, const char *markup, double size, double w, double *h, int *lines,
                               rbs_error *err);
int rbs_plot_text_wrapped(rbs_canvas *cv, double x, double y, double w, const char *markup, double size,
                          rbs_rgb color, double *h, rbs_error *err);

/* Round-number ticks for [min, max] with at most max_ticks ticks: steps 1, 2, 2.5, 5 × 10^k. Writes the
 * tick values inside [min, max] (up to RBS_PLOT_MAX_TICKS) and returns the step. */
double rbs_plot_nice_ticks(double min, double max, size_t max_ticks, double *ticks, size_t *n);

/* Extend [*min, *max] outwards to round numbers (for data ranges), keeping a zero-width range valid. */
void rbs_plot_nice_range(double *min, double *max);

/* Axes in region (x, y, w, h). Set ranges and labels, then rbs_plot_axes_layout, then draw data, then
 * rbs_plot_axes_frame (frame drawn last so it stays on top of the data). */
void rbs_plot_axes_init(rbs_axes *ax, rbs_canvas *cv, double x, double y, double w, double h);
void rbs_plot_axes_range(rbs_axes *ax, double xmin, double xmax, double ymin, double ymax);
void rbs_plot_axes_labels(rbs_axes *ax, const char *xlabel, const char *ylabel, const char *title);
/* Secondary x axis at the top showing scale × x with its own round ticks and label (e.g. 30/π, "rpm");
 * scale < 0: none, not even the automatic rpm axis of a speed axis. Before rbs_plot_axes_layout. */
void rbs_plot_axes_secondary_x(rbs_axes *ax, double scale, const char *label);
/* Points (x[i·stride], y[i·stride]) in data units that labels placed later (rbs_plot_vline) and legends
 * (rbs_plot_legend) avoid: they take the free position with the fewest points under them. The arrays
 * are not copied and must stay valid until the last label is drawn; n = 0: none. */
void rbs_plot_axes_avoid(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride);
/* issue 23: a polyline as points labels can avoid. The avoidance counts points, so a curve given only by its
 * vertices (a horizontal limit line has two) lets a label sit on its segments; rbs_plot_trace_add appends the
 * polyline (x[i·stride], y[i·stride]) in data units, resampled so that neighbours lie at most step_pt [pt]
 * apart on the page (after layout; linear interpolation in data units, exact on linear axes; broken at
 * non-finite values). Pass t->x, t->y, t->n to rbs_plot_axes_avoid. Owns its arrays: rbs_plot_trace_free. */
typedef struct rbs_plot_trace {
    double *x, *y;
    size_t n, cap;
} rbs_plot_trace;
int rbs_plot_trace_add(rbs_plot_trace *t, const rbs_axes *ax, const double *x, const double *y, size_t n,
                       size_t stride, double step_pt, rbs_error *err);
void rbs_plot_trace_free(rbs_plot_trace *t); /* t's arrays (t itself is the caller's); NULL accepted */
/* Points of the avoided data whose position falls inside box b [pt] (after layout). */
size_t rbs_plot_avoid_count(const rbs_axes *ax, rbs_box b);
/* 1 when the boxes intersect (touching edges do not). */
int rbs_plot_box_overlap(rbs_box a, rbs_box b);
/* Choose ticks (thinned until labels do not overlap) and the plot area (labels inside the region). A
 * title wider than the region is wrapped onto more lines (never shortened); title_box says where. */
int rbs_plot_axes_layout(rbs_axes *ax, rbs_error *err);
int rbs_plot_axes_frame(rbs_axes *ax, rbs_error *err);
/* Light grid lines at the ticks (after layout, before data). */
void rbs_plot_axes_grid(rbs_axes *ax);

/* Data -> user coordinates (after layout). */
double rbs_plot_px(const rbs_axes *ax, double x);
double rbs_plot_py(const rbs_axes *ax, double y);

/* Clip subsequent drawing to the plot area (rbs_plot_unclip restores). */
void rbs_plot_clip(rbs_axes *ax);
void rbs_plot_unclip(rbs_axes *ax);

/* Polyline through (x[i*stride], y[i*stride]); non-finite points break the line. */
void rbs_plot_line(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride,
                   const rbs_series_style *st);
/* Markers (or, for RBS_MARK_DOT, small round dots drawn with alpha so dense clouds show density). Round
 * dots (RBS_MARK_DOT, filled circles) are zero-length round-capped strokes; a cloud of at least
 * RBS_PLOT_CLOUD_MIN dots is drawn as one image layer over the plot area at RBS_PLOT_CLOUD_PX pixels per
 * point (smaller than vector dots in a PDF; draw it before the axes frame so axes and text stay on top). */
#define RBS_PLOT_CLOUD_MIN 1500
#define RBS_PLOT_CLOUD_PX 3.0
void rbs_plot_scatter(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride,
                      const rbs_series_style *st);
void rbs_plot_marker(rbs_canvas *cv, double x, double y, const rbs_series_style *st);

/* Thin vertical line at data x over the plot height with a label (rotated, inside the plot): the label
 * takes a position beside the line that collides with no label or legend placed before (ax->placed)
 * and covers the fewest avoided data points (rbs_plot_axes_avoid), nearest the preferred start
 * label_frac (0..1, share of the free height) among equals. When no position is free the label is
 * shortened to its words from the first number on ("trip 6300 rpm" -> "6300 rpm"), and when that does not fit either it is left out (the
 * caption states the value): labels never overlap. The label's box is added to ax->placed. */
int rbs_plot_vline(rbs_axes *ax, double x, const char *label, rbs_rgb color, int dashed, double label_frac,
                   rbs_error *err);
/* Horizontal text at (x, y) [pt] (anchor ax_, ay_ in 0..1 of its box) or, where that collides with a label
 * or legend placed before or covers avoided data (rbs_plot_axes_avoid), at the nearest position up or
 * down (1 pt steps) that is inside the plot, collides with nothing placed and covers the fewest avoided
 * points. The box is added to ax->placed and returned in *box (w = 0: no position inside the plot was
 * free, nothing drawn). */
int rbs_plot_label(rbs_axes *ax, double x, double y, const char *markup, double size, double ax_, double ay_,
                   rbs_rgb color, rbs_box *box, rbs_error *err);
/* Line y = a x through the plot (order lines in speed/frequency plots). */
void rbs_plot_ray(rbs_axes *ax, double slope, rbs_rgb color, double lw, int dashed);

/* Colour maps: viridis (sequential, colour-blind safe). t in 0..1 (clamped). */
rbs_rgb rbs_plot_viridis(double t);

/* Largest image of a heat map along each axis [cells]; finer grids are drawn block-wise (largest value). */
#define RBS_PLOT_HEATMAP_MAX_CELLS 4096
/* Heat map of a grid z[j*nx + i] at cell centres spanning [x0, x1] × [y0, y1], colour = viridis over
 * [zmin, zmax] (log10 when log; values <= 0 get the lowest colour), non-finite cells left blank.
 * smooth: bilinear interpolation (surfaces) instead of nearest cells (spectra). */
int rbs_plot_heatmap(rbs_axes *ax, const double *z, size_t nx, size_t ny, double x0, double x1, double y0,
                     double y1, double zmin, double zmax, int log, int smooth, rbs_error *err);
/* Smooth heat maps are interpolated to this many pixels per point before they become an image layer. */
#define RBS_PLOT_SMOOTH_PX 2.0
/* Contour lines (marching squares) of the same grid at the given levels. */
void rbs_plot_contours(rbs_axes *ax, const double *z, size_t nx, size_t ny, double x0, double x1, double y0,
                       double y1, const double *levels, size_t nlev, rbs_rgb color, double lw);
/* Vertical colour bar in region (x, y, w, h) with its own ticks and label. */
int rbs_plot_colorbar(rbs_canvas *cv, double x, double y, double w, double h, double zmin, double zmax, int log,
                      const char *label, rbs_error *err);

/* Legend in a corner of the plot (corner 0 = top right, 1 = top left, 2 = bottom right, 3 = bottom left):
 * the preferred corner unless another one collides with fewer placed labels and covers fewer avoided
 * data points (rbs_plot_axes_avoid); its box is added to ax->placed so that labels placed later avoid
 * it. *box (may be NULL) gets the box drawn. */
int rbs_plot_legend(rbs_axes *ax, const char *const *labels, const rbs_series_style *styles, size_t n,
                    int corner, rbs_error *err);
int rbs_plot_legend_box(rbs_axes *ax, const char *const *labels, const rbs_series_style *styles, size_t n,
                        int corner, rbs_box *box, rbs_error *err);

/* Legend as one row (wrapping to more rows when needed) in the strip (x, y, w); height used in *h. */
int rbs_plot_legend_row(rbs_canvas *cv, double x, double y, double w, const char *const *labels,
                        const rbs_series_style *styles, size_t n, double *h, rbs_error *err);

/* Oblique waterfall (cascade): n traces, trace k at depth d[k] (ascending), values v[k*nb + b] at
 * abscissa x0 + b*dx. Drawn back to front with the area under each trace filled with the background
 * (hidden-line removal). Order lines: dashed lines at abscissae order_x[] along the floor from the front
 * to the back edge, drawn in front of the traces (readable at every depth), labelled above the back end. Axes: abscissa along the front edge, depth along the right edge, height bar at the left. */
typedef struct rbs_waterfall {
    size_t n, nb;
    const double *d, *v;
    double x0, dx, xmax;            /* abscissa of bin 0, spacing, right end of the axis */
    double vmax;                    /* height scale (<= 0: from data) */
    const char *xlabel, *dlabel, *vlabel;
    const double *order_x;
    const char *const *order_label;
    size_t n_orders;
    rbs_rgb color;
    double depth_dx, depth_dy;      /* oblique offset of the back trace as share of the width/height */
    /* issue 23: a track on the floor drawn over the traces (the nightly's baseline sub-synchronous line):
     * n_track points at abscissa track_x[i] and depth track_d[i] (NAN abscissa: no point there, the line
     * breaks), as open circles (none closer than 3.6 pt to the last) joined by a dashed line in track_color;
     * points outside the axes are left out.
     * n_track 0: none. */
    size_t n_track;
    const double *track_x, *track_d;
    rbs_rgb track_color;
} rbs_waterfall;
/* Traces closer than this on the page [pt] are thinned (every k-th drawn, the front one always), so a
 * dense sweep at a small size shows no moiré. */
#define RBS_PLOT_WATERFALL_MIN_GAP 2.2
/* The stride k for n traces spread over a depth of depth_pt [pt] (1: every trace). */
size_t rbs_plot_waterfall_every(size_t n, double depth_pt);
int rbs_plot_waterfall(rbs_canvas *cv, double x, double y, double w, double h, const rbs_waterfall *wf,
                       rbs_error *err);

/* Check the canvas's sticky status; on error record "what: message" (RBS_ELIB, RBS_ENOMEM). */
int rbs_plot_check(rbs_canvas *cv, const char *what, rbs_error *err);

/* Format a number for a label with a real minus sign (U+2212): "%.*f", or "%.*g" when decimals < 0. */
void rbs_plot_format(char *buf, size_t len, double v, int decimals);

#endif
