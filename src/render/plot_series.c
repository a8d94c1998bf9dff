/* plot_series.c — the series of the plotting layer (rbs/plot.h): lines, markers, dense scatter, the
 * labels and legends placed inside a plot, vertical lines and rays.
 *
 * Method
 *   - Dense scatter: each dot composited separately with alpha, so overlapping points darken (density
 *     stays readable where thousands of Poincaré points fall on a ring). Round dots are zero-length
 *     round-capped strokes; a cloud of RBS_PLOT_CLOUD_MIN dots or more is rasterised by cairo into one
 *     8-bit coverage mask over the plot area, painted in the series colour as one image layer under the
 *     vector axes and text (far smaller in a PDF than thousands of vector dots).
 *   - Lines and waterfall traces are simplified while emitted: points within 0.03 pt of the drawn
 *     segment are left out (no visible change; dense spectra and time histories write a fraction).
 *   - Labels and legends: every label or legend placed inside a plot records its box (ax->placed); a
 *     later one takes the free position (no intersection with a placed box) that covers the fewest of
 *     the data points registered with rbs_plot_axes_avoid, nearest its preferred place; a label with
 *     no free position is shortened to its number or left out, so they never overlap. Titles wider
 *     than their panel wrap (never cut short with an ellipsis).
 *
 * References: as plot.c (the look, the text, the axes). */
#include "rbs/plot.h"

#include <math.h>
#include <pango/pangocairo.h>
#include <pixman.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_priv.h"

/* series */

static void apply_line_style(rbs_canvas *cv, const rbs_series_style *st)
{
    rbs_canvas_set_line_width(cv, st->line_width);
    rbs_canvas_set_line_join(cv, RBS_CANVAS_JOIN_ROUND);
    rbs_canvas_set_line_cap(cv, RBS_CANVAS_CAP_BUTT);
    if (st->dashed) {
        double d[2] = {3.2 * st->line_width + 1.5, 1.8 * st->line_width + 1.0};
        rbs_canvas_set_dash(cv, d, 2, 0);
    } else
        rbs_canvas_set_dash(cv, NULL, 0, 0);
    rbs_pl_set_rgb(cv, st->color, st->alpha);
}

static double seg_dist2(double x, double y, double x0, double y0, double x1, double y1)
{
    double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((x - x0) * dx + (y - y0) * dy) / l2 : 0.0;
    t = fmin(fmax(t, 0.0), 1.0);
    double ex = x0 + t * dx - x, ey = y0 + t * dy - y;
    return ex * ex + ey * ey;
}

void rbs_pl_poly_end(poly *p)
{
    if (p->open && p->k > 0)
        rbs_canvas_line_to(p->cv, p->px[p->k - 1], p->py[p->k - 1]);
    p->open = 0;
    p->k = 0;
}

void rbs_pl_poly_point(poly *p, double x, double y)
{
    if (!p->open) {
        rbs_canvas_move_to(p->cv, x, y);
        p->ax = x;
        p->ay = y;
        p->open = 1;
        p->k = 0;
        return;
    }
    int ok = p->k < POLY_RUN;
    for (size_t i = 0; ok && i < p->k; i++)
        ok = seg_dist2(p->px[i], p->py[i], p->ax, p->ay, x, y) <= POLY_TOL * POLY_TOL;
    if (!ok) {
        /* the pending candidate becomes a vertex; the points before it are within POLY_TOL of the
         * segment up to it (checked when it was added) */
        p->ax = p->px[p->k - 1];
        p->ay = p->py[p->k - 1];
        rbs_canvas_line_to(p->cv, p->ax, p->ay);
        p->k = 0;
    }
    p->px[p->k] = x;
    p->py[p->k] = y;
    p->k++;
}

void rbs_plot_line(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride,
                   const rbs_series_style *st)
{
    if (st->line_width <= 0 || n == 0)
        return;
    rbs_canvas *cv = ax->cv;
    rbs_canvas_save(cv);
    apply_line_style(cv, st);
    poly pl = {.cv = cv};
    for (size_t i = 0; i < n; i++) {
        double X = x[i * stride], Y = y[i * stride];
        if (!isfinite(X) || !isfinite(Y) || (ax->x.log && X <= 0) || (ax->y.log && Y <= 0)) {
            rbs_pl_poly_end(&pl);
            continue;
        }
        rbs_pl_poly_point(&pl, rbs_plot_px(ax, X), rbs_plot_py(ax, Y));
    }
    rbs_pl_poly_end(&pl);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
}

/* The outline of one marker as a sub-path of the current path. */
static void marker_path(rbs_canvas *cv, double x, double y, const rbs_series_style *st)
{
    double r = st->marker_size / 2;
    rbs_canvas_new_sub_path(cv);
    switch (st->marker) {
    case RBS_MARK_SQUARE: rbs_canvas_rectangle(cv, x - r * 0.9, y - r * 0.9, 1.8 * r, 1.8 * r); break;
    case RBS_MARK_TRIANGLE:
        rbs_canvas_move_to(cv, x, y - r * 1.1);
        rbs_canvas_line_to(cv, x + r, y + r * 0.75);
        rbs_canvas_line_to(cv, x - r, y + r * 0.75);
        rbs_canvas_close_path(cv);
        break;
    default: rbs_canvas_arc(cv, x, y, r, 0, 2 * M_PI); break;
    }
}

/* Paint the marker paths of the current path: filled, or ring (outline only, what is below stays visible). */
static void marker_paint(rbs_canvas *cv, const rbs_series_style *st)
{
    if (st->marker == RBS_MARK_DOT || st->filled > 0) {
        rbs_pl_set_rgb(cv, st->color, st->alpha);
        rbs_canvas_fill(cv);
    } else {
        rbs_canvas_set_dash(cv, NULL, 0, 0);
        rbs_canvas_set_line_width(cv, 0.5);
        rbs_pl_set_rgb(cv, st->color, st->alpha);
        rbs_canvas_stroke(cv);
    }
}

void rbs_plot_marker(rbs_canvas *cv, double x, double y, const rbs_series_style *st)
{
    if (st->marker == RBS_MARK_NONE)
        return;
    marker_path(cv, x, y, st);
    if (st->marker == RBS_MARK_DOT || st->filled != 0) {
        marker_paint(cv, st);
    } else {
        rbs_canvas_set_rgb(cv, 1, 1, 1);
        rbs_canvas_fill_preserve(cv);
        rbs_canvas_set_dash(cv, NULL, 0, 0);
        rbs_canvas_set_line_width(cv, st->marker_size > 4.5 ? 0.5 : 0.7);
        rbs_pl_set_rgb(cv, st->color, st->alpha);
        rbs_canvas_stroke(cv);
    }
}

/* A dense cloud of round dots as one image layer over the plot area (RBS_PLOT_CLOUD_PX pixels per point),
 * each dot composited on its own (OVER) so that overlapping translucent dots darken as they do in vector
 * form. One cairo fill per dot costs ~35k instructions (path, tessellation, a mask the size of the dot's
 * extents cleared each time); instead the dot is drawn once by cairo at CLOUD_PHASES x CLOUD_PHASES
 * sub-pixel positions and pixman composites the stamp of the nearest phase at each dot (centre within
 * 1/(2 CLOUD_PHASES) px = 0.04 pt of the exact one at 3 px/pt): the same coverage and compositing rule. */
#define CLOUD_PHASES 4
static void scatter_cloud(rbs_axes *ax, const double *ux, const double *uy, size_t n, const rbs_series_style *st)
{
    double k = RBS_PLOT_CLOUD_PX;
    int iw = (int)ceil(ax->plot.w * k), ih = (int)ceil(ax->plot.h * k);
    if (iw < 1 || ih < 1 || iw > 30000 || ih > 30000)
        return;
    const double R = st->marker_size / 2 * k;        /* dot radius [px] */
    const int c = (int)ceil(R) + 1, sw = 2 * c + 2; /* stamp: the dot's centre at (c + qx/P, c + qy/P) */
    /* ARGB32, not A8: the same coverage, on pixman's fast path (rbs_canvas_mask_argb32) */
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, iw, ih);
    cairo_surface_t *stamp[CLOUD_PHASES * CLOUD_PHASES] = {0};
    pixman_image_t *pstamp[CLOUD_PHASES * CLOUD_PHASES] = {0}, *dst = NULL;
    int ok = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
    for (int q = 0; ok && q < CLOUD_PHASES * CLOUD_PHASES; q++) {
        stamp[q] = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, sw, sw);
        cairo_t *cr = cairo_create(stamp[q]);
        cairo_set_source_rgba(cr, 0, 0, 0, st->alpha);
        cairo_arc(cr, c + (double)(q % CLOUD_PHASES) / CLOUD_PHASES, c + (double)(q / CLOUD_PHASES) / CLOUD_PHASES, R,
                  0, 2 * M_PI);
        cairo_fill(cr);
        ok = cairo_status(cr) == CAIRO_STATUS_SUCCESS;
        cairo_destroy(cr);
        cairo_surface_flush(stamp[q]);
        ok = ok && cairo_surface_status(stamp[q]) == CAIRO_STATUS_SUCCESS;
        if (ok)
            pstamp[q] = pixman_image_create_bits(PIXMAN_a8r8g8b8, sw, sw,
                                                 (uint32_t *)(void *)cairo_image_surface_get_data(stamp[q]),
                                                 cairo_image_surface_get_stride(stamp[q]));
        ok = ok && pstamp[q];
    }
    if (ok) {
        cairo_surface_flush(s);
        dst = pixman_image_create_bits(PIXMAN_a8r8g8b8, iw, ih, (uint32_t *)(void *)cairo_image_surface_get_data(s),
                                       cairo_image_surface_get_stride(s));
        ok = dst != NULL;
    }
    for (size_t i = 0; ok && i < n; i++) {
        const double px = (ux[i] - ax->plot.x) * k, py = (uy[i] - ax->plot.y) * k;
        if (!(px > -sw && px < iw + sw && py > -sw && py < ih + sw))
            continue; /* wholly outside the layer (pixman clips the rest to the destination) */
        const double fx = floor(px * CLOUD_PHASES + 0.5) / CLOUD_PHASES, fy = floor(py * CLOUD_PHASES + 0.5) / CLOUD_PHASES;
        const int ix = (int)floor(fx), iy = (int)floor(fy);
        const int q = (int)((fx - ix) * CLOUD_PHASES + 0.5) + CLOUD_PHASES * (int)((fy - iy) * CLOUD_PHASES + 0.5);
        pixman_image_composite32(PIXMAN_OP_OVER, pstamp[q], NULL, dst, 0, 0, 0, 0, ix - c, iy - c, sw, sw);
    }
    if (dst) {
        pixman_image_unref(dst);
        cairo_surface_mark_dirty(s);
    }
    for (int q = 0; q < CLOUD_PHASES * CLOUD_PHASES; q++) {
        if (pstamp[q])
            pixman_image_unref(pstamp[q]);
        cairo_surface_destroy(stamp[q]);
    }
    if (ok) {
        rbs_canvas_save(ax->cv);
        rbs_canvas_set_rgb(ax->cv, st->color.r, st->color.g, st->color.b);
        rbs_canvas_mask_argb32(ax->cv, cairo_image_surface_get_data(s), iw, ih, cairo_image_surface_get_stride(s),
                               ax->plot.x, ax->plot.y, iw / k, ih / k);
        rbs_canvas_restore(ax->cv);
    } else
        rbs_canvas_set_error(ax->cv, RBS_ENOMEM, "out of memory for a point-cloud image layer");
    cairo_surface_destroy(s);
}

void rbs_plot_scatter(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride,
                      const rbs_series_style *st)
{
    rbs_canvas *cv = ax->cv;
    int round_dot = st->marker == RBS_MARK_DOT || (st->marker == RBS_MARK_CIRCLE && st->filled > 0);
    if (!round_dot || n < 2) {
        /* opaque filled markers and rings: all in one path, painted once (compact vector output); open
         * markers with a white inside and translucent ones: one at a time (each covers what is below) */
        int one_path = st->marker != RBS_MARK_NONE && st->filled != 0 && st->alpha >= 1.0;
        rbs_canvas_save(cv);
        for (size_t i = 0; i < n; i++) {
            double X = x[i * stride], Y = y[i * stride];
            if (!isfinite(X) || !isfinite(Y) || (ax->x.log && X <= 0) || (ax->y.log && Y <= 0))
                continue;
            if (one_path)
                marker_path(cv, rbs_plot_px(ax, X), rbs_plot_py(ax, Y), st);
            else
                rbs_plot_marker(cv, rbs_plot_px(ax, X), rbs_plot_py(ax, Y), st);
        }
        if (one_path)
            marker_paint(cv, st);
        rbs_canvas_restore(cv);
        return;
    }
    double *u = malloc(2 * n * sizeof *u);
    if (!u) {
        rbs_canvas_set_error(cv, RBS_ENOMEM, "out of memory for a scatter series");
        return;
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        double X = x[i * stride], Y = y[i * stride];
        if (!isfinite(X) || !isfinite(Y) || (ax->x.log && X <= 0) || (ax->y.log && Y <= 0))
            continue;
        u[m] = rbs_plot_px(ax, X);
        u[n + m] = rbs_plot_py(ax, Y);
        m++;
    }
    if (st->marker == RBS_MARK_DOT && m >= RBS_PLOT_CLOUD_MIN) {
        scatter_cloud(ax, u, u + n, m, st);
    } else {
        /* round dots as zero-length round-capped strokes: one path (opaque) or one stroke per dot
         * (translucent, so overlaps darken) */
        rbs_canvas_save(cv);
        rbs_canvas_set_dash(cv, NULL, 0, 0);
        rbs_canvas_set_line_cap(cv, RBS_CANVAS_CAP_ROUND);
        rbs_canvas_set_line_width(cv, st->marker_size);
        rbs_pl_set_rgb(cv, st->color, st->alpha);
        for (size_t i = 0; i < m; i++) {
            rbs_canvas_move_to(cv, u[i], u[n + i]);
            rbs_canvas_line_to(cv, u[i], u[n + i]);
            if (st->alpha < 1.0)
                rbs_canvas_stroke(cv);
        }
        if (st->alpha >= 1.0)
            rbs_canvas_stroke(cv);
        rbs_canvas_restore(cv);
    }
    free(u);
}

void rbs_plot_axes_avoid(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride)
{
    ax->avoid_x = x;
    ax->avoid_y = y;
    ax->avoid_n = x && y ? n : 0;
    ax->avoid_stride = stride ? stride : 1;
}

static int trace_push(rbs_plot_trace *t, double x, double y)
{
    if (t->n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 256;
        double *nx = realloc(t->x, cap * sizeof *nx);
        if (!nx)
            return 0;
        t->x = nx;
        double *ny = realloc(t->y, cap * sizeof *ny);
        if (!ny)
            return 0;
        t->y = ny;
        t->cap = cap;
    }
    t->x[t->n] = x;
    t->y[t->n++] = y;
    return 1;
}

int rbs_plot_trace_add(rbs_plot_trace *t, const rbs_axes *ax, const double *x, const double *y, size_t n,
                       size_t stride, double step_pt, rbs_error *err)
{
    stride = stride ? stride : 1;
    step_pt = step_pt > 0.05 ? step_pt : 0.05;
    for (size_t i = 0; i < n; i++) {
        const double x1 = x[i * stride], y1 = y[i * stride];
        if (!isfinite(x1) || !isfinite(y1))
            continue;
        const double x0 = i ? x[(i - 1) * stride] : NAN, y0 = i ? y[(i - 1) * stride] : NAN;
        size_t k = 1; /* sub-steps from the previous vertex (none when there is no finite one) */
        if (isfinite(x0) && isfinite(y0)) {
            const double d = hypot(rbs_plot_px(ax, x1) - rbs_plot_px(ax, x0), rbs_plot_py(ax, y1) - rbs_plot_py(ax, y0));
            k = isfinite(d) ? (size_t)fmin(ceil(d / step_pt), 1e5) : 1;
            k = k ? k : 1;
        }
        for (size_t j = 1; j <= k; j++) {
            const double u = (double)j / (double)k;
            const int okp = k == 1 ? trace_push(t, x1, y1) : trace_push(t, x0 + u * (x1 - x0), y0 + u * (y1 - y0));
            if (!okp)
                return rbs_error_set(err, RBS_ENOMEM, "out of memory for a curve the labels avoid");
        }
    }
    return RBS_OK;
}

void rbs_plot_trace_free(rbs_plot_trace *t)
{
    if (!t)
        return;
    free(t->x);
    free(t->y);
    *t = (rbs_plot_trace){NULL, NULL, 0, 0};
}

int rbs_plot_box_overlap(rbs_box a, rbs_box b)
{
    return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

size_t rbs_plot_avoid_count(const rbs_axes *ax, rbs_box b)
{
    size_t cnt = 0;
    for (size_t i = 0; i < ax->avoid_n; i++) {
        double X = ax->avoid_x[i * ax->avoid_stride], Y = ax->avoid_y[i * ax->avoid_stride];
        if (!isfinite(X) || !isfinite(Y))
            continue;
        double px = rbs_plot_px(ax, X), py = rbs_plot_py(ax, Y);
        cnt += px >= b.x && px <= b.x + b.w && py >= b.y && py <= b.y + b.h;
    }
    return cnt;
}

static int collides_placed(const rbs_axes *ax, rbs_box b, double gap)
{
    rbs_box g = {b.x - gap, b.y - gap, b.w + 2 * gap, b.h + 2 * gap};
    for (size_t i = 0; i < ax->nplaced; i++)
        if (rbs_plot_box_overlap(g, ax->placed[i]))
            return 1;
    return 0;
}

static void add_placed(rbs_axes *ax, rbs_box b)
{
    if (ax->nplaced < sizeof ax->placed / sizeof ax->placed[0])
        ax->placed[ax->nplaced++] = b;
}

/* The best free box of a rotated label (extent across the line tw, along it tl) beside the line at X:
 * no collision with placed boxes, fewest avoided points, then nearest the preferred top ypref. Candidate
 * tops in 1.5 pt steps on both sides (the right side first). Returns 0 when none is free. */
static int free_label_box(const rbs_axes *ax, double X, double tw, double tl, double ypref, rbs_box *out,
                          size_t *covered)
{
    const rbs_box p = ax->plot;
    double y0 = p.y + 2, y1 = p.y + p.h - 1 - tl;
    if (y1 < y0)
        return 0;
    /* the avoided points near the line, as page coordinates (a narrow strip: cheap to count) */
    size_t ns = 0;
    double *sx = NULL, *sy = NULL;
    if (ax->avoid_n) {
        sx = malloc(2 * ax->avoid_n * sizeof *sx);
        sy = sx ? sx + ax->avoid_n : NULL;
        for (size_t i = 0; sx && i < ax->avoid_n; i++) {
            double DX = ax->avoid_x[i * ax->avoid_stride], DY = ax->avoid_y[i * ax->avoid_stride];
            if (!isfinite(DX) || !isfinite(DY))
                continue;
            double px = rbs_plot_px(ax, DX);
            if (fabs(px - X) > tw + 3)
                continue;
            sx[ns] = px;
            sy[ns++] = rbs_plot_py(ax, DY);
        }
    }
    int found = 0;
    size_t best_cnt = 0;
    double best_d = 0;
    for (int side = 0; side < 2; side++) {
        double xl = side == 0 ? X + 1.0 : X - 1.0 - tw;
        if (xl < p.x + 0.5 || xl + tw > p.x + p.w - 0.5)
            continue;
        for (double yt = y0; yt <= y1 + 1e-9; yt += 1.5) {
            rbs_box b = {xl, yt, tw, tl};
            if (collides_placed(ax, b, 1.0))
                continue;
            size_t cnt = 0;
            /* (off the data: a marker's radius and more clear of the box, not just its centre) */
            const double mg = ax->labels_off_data ? 2.5 : ax->labels_off_curves ? 1.5 : 0.5;
            for (size_t i = 0; i < ns; i++)
                cnt += sx[i] >= b.x - mg && sx[i] <= b.x + b.w + mg && sy[i] >= b.y - mg && sy[i] <= b.y + b.h + mg;
            double d = fabs(yt - ypref) + (side ? 0.5 : 0.0);
            if (!found || cnt < best_cnt || (cnt == best_cnt && d < best_d)) {
                found = 1;
                best_cnt = cnt;
                best_d = d;
                *out = b;
            }
        }
    }
    free(sx);
    *covered = best_cnt;
    return found;
}

int rbs_plot_vline(rbs_axes *ax, double x, const char *label, rbs_rgb color, int dashed, double label_frac,
                   rbs_error *err)
{
    if (!isfinite(x) || x < fmin(ax->x.min, ax->x.max) || x > fmax(ax->x.min, ax->x.max))
        return RBS_OK;
    rbs_canvas *cv = ax->cv;
    double X = rbs_plot_px(ax, x);
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.55);
    if (dashed) {
        double d[2] = {2.5, 1.5};
        rbs_canvas_set_dash(cv, d, 2, 0);
    }
    rbs_pl_set_rgb(cv, color, 1.0);
    rbs_canvas_move_to(cv, X, ax->plot.y);
    rbs_canvas_line_to(cv, X, ax->plot.y + ax->plot.h);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    if (label && *label) {
        /* rotated label along the line, inside the plot, where no other label is and fewest data are;
         * else its last word (the number); else none */
        const char *num = label;
        while (*num && !((*num >= '0' && *num <= '9') || (num[0] == '\xe2' && num[1] == '\x88' && num[2] == '\x92')))
            num = (num = strchr(num, ' ')) ? num + 1 : label + strlen(label);
        const char *tries[2] = {label, *num && num != label ? num : NULL};
        for (int t = 0; t < 2 && tries[t]; t++) {
            double w, h;
            int st = rbs_plot_text_size(cv, tries[t], RBS_PLOT_TICK_PT, &w, &h, err);
            if (st)
                return st;
            double free_h = fmax(0.0, ax->plot.h - w - 4);
            double ypref = ax->plot.y + 2 + fmin(fmax(label_frac, 0.0), 1.0) * free_h;
            rbs_box b = {0, 0, 0, 0};
            size_t covered = 0;
            if (!free_label_box(ax, X, h, w, ypref, &b, &covered))
                continue;
            if (ax->labels_off_data && covered > 0)
                continue; /* (issue 23: a label that would sit on the data is left out; the caption names it) */
            if (ax->labels_off_curves && covered > 0 && t == 0 && tries[1]) {
                /* issue 23: the number alone where it is clear of the curves */
                double w1, h1;
                st = rbs_plot_text_size(cv, tries[1], RBS_PLOT_TICK_PT, &w1, &h1, err);
                if (st)
                    return st;
                rbs_box b1 = {0, 0, 0, 0};
                size_t c1 = 0;
                const double yp1 = ax->plot.y + 2 + fmin(fmax(label_frac, 0.0), 1.0) * fmax(0.0, ax->plot.h - w1 - 4);
                if (free_label_box(ax, X, h1, w1, yp1, &b1, &c1) && c1 == 0) {
                    b = b1;
                    t = 1;
                }
            }
            add_placed(ax, b);
            rbs_canvas_save(cv);
            rbs_canvas_set_rgba(cv, 1, 1, 1, 0.8);
            rbs_canvas_rectangle(cv, b.x, b.y, b.w, b.h);
            rbs_canvas_fill(cv);
            rbs_canvas_restore(cv);
            /* angle π/2: text runs upwards; anchor (1, 0) puts the end of the text at the top */
            st = rbs_plot_text(cv, b.x, b.y, tries[t], RBS_PLOT_TICK_PT, 1, 0, M_PI / 2, color, NULL, err);
            if (st)
                return st;
            break;
        }
    }
    return rbs_plot_check(cv, "vline", err);
}

int rbs_plot_label(rbs_axes *ax, double x, double y, const char *markup, double size, double ax_, double ay_,
                   rbs_rgb color, rbs_box *box, rbs_error *err)
{
    double w, h;
    int st = rbs_plot_text_size(ax->cv, markup, size, &w, &h, err);
    if (box)
        *box = (rbs_box){x, y, 0, 0};
    if (st)
        return st;
    const rbs_box p = ax->plot;
    double x0 = x - ax_ * w, y0 = y - ay_ * h;
    if (x0 < p.x + 0.5)
        x0 = p.x + 0.5;
    if (x0 + w > p.x + p.w - 0.5)
        x0 = p.x + p.w - 0.5 - w;
    int found = 0;
    size_t best_cnt = 0;
    double best_d = 0;
    rbs_box best = {0, 0, 0, 0};
    static const double DX[7] = {0, -0.25, 0.25, -0.5, 0.5, -1, 1}; /* shifts along x, as shares of the width */
    for (int i = 0; i < 7; i++)
        for (double d = 0; d <= p.h; d += 1.0)
            for (int sgn = 0; sgn < (d > 0 ? 2 : 1); sgn++) {
                rbs_box b = {x0 + DX[i] * w, y0 + (sgn ? -d : d), w, h};
                double dist = d + fabs(DX[i]) * w;
                if (found && (dist >= best_d && best_cnt == 0))
                    continue;
                if (b.y < p.y + 0.5 || b.y + b.h > p.y + p.h - 0.5 || b.x < p.x + 0.5 || b.x + b.w > p.x + p.w - 0.5 ||
                    collides_placed(ax, b, 0.5))
                    continue;
                size_t cnt = rbs_plot_avoid_count(ax, b);
                if (!found || cnt < best_cnt || (cnt == best_cnt && dist < best_d)) {
                    found = 1;
                    best_cnt = cnt;
                    best_d = dist;
                    best = b;
                }
            }
    if (!found)
        return RBS_OK;
    add_placed(ax, best);
    if (box)
        *box = best;
    return rbs_plot_text(ax->cv, best.x, best.y, markup, size, 0, 0, 0, color, NULL, err);
}

void rbs_plot_ray(rbs_axes *ax, double slope, rbs_rgb color, double lw, int dashed)
{
    rbs_canvas *cv = ax->cv;
    rbs_plot_clip(ax);
    rbs_canvas_set_line_width(cv, lw);
    if (dashed) {
        double d[2] = {3, 2};
        rbs_canvas_set_dash(cv, d, 2, 0);
    }
    rbs_pl_set_rgb(cv, color, 1.0);
    double x0 = ax->x.min, x1 = ax->x.max;
    rbs_canvas_move_to(cv, rbs_plot_px(ax, x0), rbs_plot_py(ax, slope * x0));
    rbs_canvas_line_to(cv, rbs_plot_px(ax, x1), rbs_plot_py(ax, slope * x1));
    rbs_canvas_stroke(cv);
    rbs_plot_unclip(ax);
}

/* A legend entry's sample at (x0, yc): the line over [x0, x0 + sample] and the marker in its middle. */
static void legend_sample(rbs_canvas *cv, const rbs_series_style *style, double x0, double yc, double sample)
{
    rbs_canvas_save(cv);
    if (style->line_width > 0) {
        apply_line_style(cv, style);
        rbs_canvas_set_rgb(cv, style->color.r, style->color.g, style->color.b);
        rbs_canvas_move_to(cv, x0, yc);
        rbs_canvas_line_to(cv, x0 + sample, yc);
        rbs_canvas_stroke(cv);
    }
    if (style->marker != RBS_MARK_NONE) {
        rbs_series_style m = *style;
        m.alpha = 1.0;
        if (m.marker == RBS_MARK_DOT)
            m.marker_size = fmax(m.marker_size, 2.5);
        rbs_plot_marker(cv, x0 + sample / 2, yc, &m);
    }
    rbs_canvas_restore(cv);
}

int rbs_plot_legend(rbs_axes *ax, const char *const *labels, const rbs_series_style *styles, size_t n, int corner,
                    rbs_error *err)
{
    return rbs_plot_legend_box(ax, labels, styles, n, corner, NULL, err);
}

int rbs_plot_legend_box(rbs_axes *ax, const char *const *labels, const rbs_series_style *styles, size_t n,
                        int corner, rbs_box *box, rbs_error *err)
{
    rbs_canvas *cv = ax->cv;
    int st;
    double maxw = 0, lh = 0;
    for (size_t i = 0; i < n; i++) {
        double w, h;
        if ((st = rbs_plot_text_size(cv, labels[i], RBS_PLOT_TICK_PT, &w, &h, err)))
            return st;
        maxw = fmax(maxw, w);
        lh = fmax(lh, h);
    }
    double sample = 16, pad = 3;
    double bw = pad * 3 + sample + maxw, bh = pad * 2 + lh * (double)n;
    /* the preferred corner first; another one only when it collides with fewer labels or covers fewer
     * data points */
    double bx = 0, by = 0;
    int bestc = -1;
    size_t best_hit = 0, best_cnt = 0;
    for (int k = 0; k < 4; k++) {
        int c = (corner + k) % 4;
        double cx = (c == 1 || c == 3) ? ax->plot.x + 4 : ax->plot.x + ax->plot.w - bw - 4;
        double cy = (c >= 2) ? ax->plot.y + ax->plot.h - bh - 4 : ax->plot.y + 4;
        rbs_box b = {cx, cy, bw, bh};
        size_t hit = (size_t)collides_placed(ax, b, 1.0), cnt = rbs_plot_avoid_count(ax, b);
        if (bestc < 0 || hit < best_hit || (hit == best_hit && cnt < best_cnt)) {
            bestc = c;
            best_hit = hit;
            best_cnt = cnt;
            bx = cx;
            by = cy;
        }
    }
    add_placed(ax, (rbs_box){bx, by, bw, bh});
    if (box)
        *box = (rbs_box){bx, by, bw, bh};
    rbs_canvas_save(cv);
    rbs_canvas_set_rgba(cv, 1, 1, 1, 0.88);
    rbs_canvas_rectangle(cv, bx, by, bw, bh);
    rbs_canvas_fill_preserve(cv);
    rbs_canvas_set_line_width(cv, 0.4);
    rbs_pl_set_rgb(cv, (rbs_rgb){0.6, 0.6, 0.6}, 1.0);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t i = 0; i < n; i++) {
        double yc = by + pad + lh * ((double)i + 0.5);
        legend_sample(cv, &styles[i], bx + pad, yc, sample);
        if ((st = rbs_plot_text(cv, bx + pad * 2 + sample, yc, labels[i], RBS_PLOT_TICK_PT, 0, 0.5, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    return rbs_plot_check(cv, "legend", err);
}

int rbs_plot_legend_row(rbs_canvas *cv, double x, double y, double w, const char *const *labels,
                        const rbs_series_style *styles, size_t n, double *h, rbs_error *err)
{
    int st;
    double sample = 16, gap = 12, cx = x, lh = 0;
    for (size_t i = 0; i < n; i++) {
        double tw, th;
        if ((st = rbs_plot_text_size(cv, labels[i], RBS_PLOT_TICK_PT, &tw, &th, err)))
            return st;
        lh = fmax(lh, th);
    }
    double cy = y + lh / 2;
    for (size_t i = 0; i < n; i++) {
        double tw, th;
        rbs_plot_text_size(cv, labels[i], RBS_PLOT_TICK_PT, &tw, &th, NULL);
        double ew = sample + 3 + tw;
        if (cx > x && cx + ew > x + w) {
            cx = x;
            cy += lh + 1;
        }
        legend_sample(cv, &styles[i], cx, cy, sample);
        if ((st = rbs_plot_text_fit(cv, cx + sample + 3, cy, labels[i], RBS_PLOT_TICK_PT, x + w - (cx + sample + 3), 0,
                                    0.5, rbs_pl_ink, err)))
            return st;
        cx += ew + gap;
    }
    if (h)
        *h = cy + lh / 2 - y;
    return rbs_plot_check(cv, "legend", err);
}

/* waterfall */
