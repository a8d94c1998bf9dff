/* plot_waterfall.c — the waterfall (cascade) plot of the plotting layer (rbs/plot.h).
 *
 * Method
 *   - Lines and waterfall traces are simplified while emitted: points within 0.03 pt of the drawn
 *     segment are left out (no visible change; dense spectra and time histories write a fraction).
 *   - Waterfall: traces drawn from the back (highest depth) to the front, each trace's area under the
 *     curve filled with the background before it is stroked, so nearer traces hide what is behind them
 *     (painter's algorithm hidden-line removal). Order lines are drawn on the floor one depth slab at a
 *     time, just before the trace in front of that slab, so they are hidden the same way.
 *   - Waterfall traces closer than RBS_PLOT_WATERFALL_MIN_GAP on the page are thinned (every k-th
 *     speed, the front one always), so a dense sweep at a journal-column size shows no moiré.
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

/* Geometry of a waterfall: the oblique box (front floor corner X0, Y0; plot width W and height H of one
 * trace; depth offset ox, oy), the scales and the axes with their ticks. */
typedef struct wf_geom {
    double left, ox, oy, W, H, X0, Y0, xspan, vmax, dmin, dmax;
    double dh, dtw;     /* tick label height, widest depth tick label */
    size_t nb_draw;     /* bins up to xmax */
    rbs_axis va, da;    /* height and depth axes */
} wf_geom;

/* Position of trace k along the depth axis, 0 (front) to 1 (back). */
static double depth_t(const rbs_waterfall *wf, const wf_geom *g, size_t k)
{
    return wf->n > 1 && g->dmax > g->dmin ? (wf->d[k] - g->dmin) / (g->dmax - g->dmin) : 0.0;
}

/* Margins from the measured tick labels and axis labels, then the oblique box inside them. */
static int wf_layout(rbs_canvas *cv, double x, double y, double w, double h, const rbs_waterfall *wf, wf_geom *g,
                     rbs_error *err)
{
    int st;
    memset(g, 0, sizeof *g);
    if (wf->n == 0 || wf->nb < 2)
        return rbs_error_set(err, RBS_EINVAL, "waterfall: no data");
    double dw, dh;
    if ((st = rbs_plot_text_size(cv, "0", RBS_PLOT_TICK_PT, &dw, &dh, err)))
        return st;
    double lab_w, lab_h;
    if ((st = rbs_plot_text_size(cv, wf->vlabel ? wf->vlabel : "", RBS_PLOT_LABEL_PT, &lab_w, &lab_h, err)))
        return st;
    /* height scale */
    double vmax = wf->vmax;
    if (!(vmax > 0)) {
        vmax = 0;
        for (size_t i = 0; i < wf->n * wf->nb; i++)
            if (isfinite(wf->v[i]))
                vmax = fmax(vmax, wf->v[i]);
        if (!(vmax > 0))
            vmax = 1;
    }
    rbs_axis va;
    memset(&va, 0, sizeof va);
    va.min = 0;
    va.max = vmax;
    /* margins: left for the height bar labels, right for the depth labels, bottom for the abscissa */
    double dlw = 0, dlh = 0;
    double dmin = wf->d[0], dmax = wf->d[wf->n - 1];
    rbs_axis da;
    memset(&da, 0, sizeof da);
    da.min = dmin;
    da.max = dmax > dmin ? dmax : dmin + 1;
    rbs_pl_axis_ticks(&da, 6);
    double dtw = 0;
    for (size_t i = 0; i < da.nticks; i++) {
        double tw, th;
        if ((st = rbs_plot_text_size(cv, da.tick_text[i], RBS_PLOT_TICK_PT, &tw, &th, err)))
            return st;
        dtw = fmax(dtw, tw);
    }
    if (wf->dlabel && (st = rbs_plot_text_size(cv, wf->dlabel, RBS_PLOT_LABEL_PT, &dlw, &dlh, err)))
        return st;
    rbs_pl_axis_ticks(&va, 4);
    double vtw = 0;
    for (size_t i = 0; i < va.nticks; i++) {
        double tw, th;
        if ((st = rbs_plot_text_size(cv, va.tick_text[i], RBS_PLOT_TICK_PT, &tw, &th, err)))
            return st;
        vtw = fmax(vtw, tw);
    }
    double left = PAD + lab_h + PAD + vtw + TICK_LEN + PAD;
    double right = PAD + dtw + TICK_LEN + PAD + dlh + PAD;
    double bottom = PAD + dh + TICK_LEN + PAD + lab_h + PAD;
    double top = PAD + dh;
    double aw = w - left - right, ah = h - top - bottom;
    if (aw < 40 || ah < 40)
        return rbs_error_set(err, RBS_EINVAL, "waterfall region too small");
    double ox = wf->depth_dx > 0 ? wf->depth_dx * aw : 0.22 * aw;
    double oy = wf->depth_dy > 0 ? wf->depth_dy * ah : 0.62 * ah;
    double W = aw - ox, H = ah - oy;
    double X0 = x + left, Y0 = y + top + ah; /* front-left floor corner */
    double xspan = wf->xmax - wf->x0;
    if (!(xspan > 0))
        return rbs_error_set(err, RBS_EINVAL, "waterfall: empty abscissa range");
    size_t nb_draw = wf->nb;
    while (nb_draw > 1 && wf->x0 + wf->dx * (double)(nb_draw - 1) > wf->xmax + 1e-9)
        nb_draw--;
    g->left = left;
    g->ox = ox;
    g->oy = oy;
    g->W = W;
    g->H = H;
    g->X0 = X0;
    g->Y0 = Y0;
    g->xspan = xspan;
    g->vmax = vmax;
    g->dmin = dmin;
    g->dmax = dmax;
    g->dh = dh;
    g->dtw = dtw;
    g->nb_draw = nb_draw;
    g->va = va;
    g->da = da;
    return RBS_OK;
}

size_t rbs_plot_waterfall_every(size_t n, double depth_pt)
{
    if (n < 2 || !(depth_pt > 0))
        return 1;
    double gap = depth_pt / (double)(n - 1);
    size_t k = (size_t)ceil(RBS_PLOT_WATERFALL_MIN_GAP / gap - 1e-9);
    return k < 1 ? 1 : k;
}

/* Floor outline and the traces from the back to the front, each trace's area filled with the background
 * first so nearer traces hide what is behind them. */
static void wf_traces(rbs_canvas *cv, double x, double y, double w, double h, const rbs_waterfall *wf, const wf_geom *g)
{
    const double ox = g->ox, oy = g->oy, W = g->W, H = g->H, X0 = g->X0, Y0 = g->Y0, xspan = g->xspan,
                 vmax = g->vmax;
    rbs_canvas_save(cv);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_clip(cv);
    /* floor outline (back and right edges) in light grey */
    rbs_canvas_set_line_width(cv, 0.4);
    rbs_pl_set_rgb(cv, (rbs_rgb){0.7, 0.7, 0.7}, 1.0);
    rbs_canvas_move_to(cv, X0, Y0);
    rbs_canvas_line_to(cv, X0 + ox, Y0 - oy);
    rbs_canvas_line_to(cv, X0 + ox + W, Y0 - oy);
    rbs_canvas_stroke(cv);
    /* traces closer than RBS_PLOT_WATERFALL_MIN_GAP on the page are thinned (no moiré) */
    size_t every = rbs_plot_waterfall_every(wf->n, oy), shown = (wf->n + every - 1) / every;
    double lw = shown > 80 ? 0.35 : shown > 40 ? 0.5 : 0.7;
    for (size_t kk = wf->n; kk-- > 0;) {
        if (kk % every)
            continue;
        double t = depth_t(wf, g, kk);
        double bx = X0 + t * ox, by = Y0 - t * oy;
        const double *v = wf->v + kk * wf->nb;
        /* area under the trace: background */
        poly pl = {.cv = cv};
        rbs_pl_poly_point(&pl, bx, by);
        for (size_t b = 0; b < g->nb_draw; b++) {
            double val = isfinite(v[b]) ? fmin(fmax(v[b], 0.0), vmax) : 0.0;
            rbs_pl_poly_point(&pl, bx + (wf->dx * (double)b) / xspan * W, by - val / vmax * H);
        }
        rbs_pl_poly_point(&pl, bx + (wf->dx * (double)(g->nb_draw - 1)) / xspan * W, by);
        rbs_pl_poly_end(&pl);
        rbs_canvas_close_path(cv);
        rbs_canvas_set_rgb(cv, 1, 1, 1);
        rbs_canvas_fill(cv);
        /* the trace */
        for (size_t b = 0; b < g->nb_draw; b++) {
            double val = isfinite(v[b]) ? fmin(fmax(v[b], 0.0), vmax) : 0.0;
            rbs_pl_poly_point(&pl, bx + (wf->dx * (double)b) / xspan * W, by - val / vmax * H);
        }
        rbs_pl_poly_end(&pl);
        rbs_canvas_set_line_width(cv, lw);
        rbs_pl_set_rgb(cv, wf->color, 1.0);
        rbs_canvas_stroke(cv);
    }
    rbs_canvas_restore(cv);
}

/* Front axes, tick marks (abscissa thinned until its labels keep a gap), tick labels, axis labels and the
 * order labels at the back end of each order line. */
static int wf_axes(rbs_canvas *cv, double x, const rbs_waterfall *wf, const wf_geom *g, rbs_error *err)
{
    int st;
    const double ox = g->ox, oy = g->oy, W = g->W, H = g->H, X0 = g->X0, Y0 = g->Y0, xspan = g->xspan,
                 vmax = g->vmax, dmin = g->dmin;
    /* front axis: abscissa */
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    rbs_pl_set_rgb(cv, rbs_pl_ink, 1.0);
    rbs_canvas_move_to(cv, X0, Y0);
    rbs_canvas_line_to(cv, X0 + W, Y0);
    rbs_canvas_line_to(cv, X0 + W + ox, Y0 - oy);
    rbs_canvas_move_to(cv, X0, Y0);
    rbs_canvas_line_to(cv, X0, Y0 - H);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    rbs_axis xa;
    memset(&xa, 0, sizeof xa);
    xa.min = wf->x0;
    xa.max = wf->xmax;
    size_t mx = (size_t)fmax(2.0, floor(W / 36.0) + 1);
    rbs_pl_thin_ticks(cv, &xa, mx, X0, W, 0, GAP_X);
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    rbs_pl_set_rgb(cv, rbs_pl_ink, 1.0);
    for (size_t i = 0; i < xa.nticks; i++) {
        double xc = X0 + (xa.ticks[i] - wf->x0) / xspan * W;
        rbs_canvas_move_to(cv, xc, Y0);
        rbs_canvas_line_to(cv, xc, Y0 + TICK_LEN);
    }
    for (size_t i = 0; i < g->da.nticks; i++) {
        double t = (g->da.ticks[i] - dmin) / (g->da.max - g->da.min);
        double xr = X0 + W + t * ox, yr = Y0 - t * oy;
        rbs_canvas_move_to(cv, xr, yr);
        rbs_canvas_line_to(cv, xr + TICK_LEN, yr);
    }
    for (size_t i = 0; i < g->va.nticks; i++) {
        double yv = Y0 - g->va.ticks[i] / vmax * H;
        rbs_canvas_move_to(cv, X0, yv);
        rbs_canvas_line_to(cv, X0 - TICK_LEN, yv);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t i = 0; i < xa.nticks; i++) {
        double xc = X0 + (xa.ticks[i] - wf->x0) / xspan * W;
        if ((st = rbs_plot_text(cv, xc, Y0 + TICK_LEN + PAD * 0.5, xa.tick_text[i], RBS_PLOT_TICK_PT, 0.5, 0, 0, rbs_pl_ink,
                                NULL, err)))
            return st;
    }
    if (wf->xlabel && (st = rbs_plot_text(cv, X0 + W / 2, Y0 + TICK_LEN + PAD + g->dh + PAD * 0.5, wf->xlabel,
                                          RBS_PLOT_LABEL_PT, 0.5, 0, 0, rbs_pl_ink, NULL, err)))
        return st;
    /* depth labels: skip ticks whose labels would collide along the oblique edge */
    double last_y = INFINITY;
    for (size_t i = 0; i < g->da.nticks; i++) {
        double t = (g->da.ticks[i] - dmin) / (g->da.max - g->da.min);
        double xr = X0 + W + t * ox, yr = Y0 - t * oy;
        if (last_y - yr < g->dh + GAP_Y)
            continue;
        last_y = yr;
        if ((st = rbs_plot_text(cv, xr + TICK_LEN + 1, yr, g->da.tick_text[i], RBS_PLOT_TICK_PT, 0, 0.5, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    if (wf->dlabel) {
        /* right of the rightmost (back) tick labels, at mid depth, so it meets none of them */
        double xr = X0 + W + ox + TICK_LEN + 1 + g->dtw + PAD, yr = Y0 - 0.5 * oy;
        if ((st = rbs_plot_text(cv, xr, yr, wf->dlabel, RBS_PLOT_LABEL_PT, 0.5, 0, M_PI / 2, rbs_pl_ink, NULL, err)))
            return st;
    }
    for (size_t i = 0; i < g->va.nticks; i++) {
        double yv = Y0 - g->va.ticks[i] / vmax * H;
        if ((st = rbs_plot_text(cv, X0 - TICK_LEN - 1, yv, g->va.tick_text[i], RBS_PLOT_TICK_PT, 1, 0.5, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    if (wf->vlabel) {
        char lab[256];
        rbs_pl_axis_label_text(&g->va, lab, sizeof lab);
        char full[320];
        snprintf(full, sizeof full, "%s%s", wf->vlabel, lab + strlen(g->va.label));
        if ((st = rbs_plot_text(cv, x + PAD, Y0 - H / 2, full, RBS_PLOT_LABEL_PT, 0.5, 0, M_PI / 2, rbs_pl_ink, NULL, err)))
            return st;
    }
    return RBS_OK;
}

/* Order lines in front of the traces: dashed along the floor from the front edge to the back edge, so an
 * order can be read at every depth, with tick marks on both edges and the label above the back end, in
 * the top margin (above every trace, whose heights are clipped at the scale's top). */
static int wf_orders(rbs_canvas *cv, double x, double y, double w, double h, const rbs_waterfall *wf,
                     const wf_geom *g, rbs_error *err)
{
    const double ox = g->ox, oy = g->oy, W = g->W, H = g->H, X0 = g->X0, Y0 = g->Y0, xspan = g->xspan;
    const rbs_rgb oc = {0.30, 0.30, 0.30};
    rbs_canvas_save(cv);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_clip(cv);
    rbs_canvas_set_line_width(cv, 0.6);
    double dsh[2] = {2.5, 1.5};
    rbs_canvas_set_dash(cv, dsh, 2, 0);
    rbs_pl_set_rgb(cv, oc, 1.0);
    for (size_t o = 0; o < wf->n_orders; o++) {
        double fx = (wf->order_x[o] - wf->x0) / xspan * W;
        if (fx < 0 || fx > W)
            continue;
        rbs_canvas_move_to(cv, X0 + fx, Y0);
        rbs_canvas_line_to(cv, X0 + ox + fx, Y0 - oy);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_set_dash(cv, NULL, 0, 0);
    for (size_t o = 0; o < wf->n_orders; o++) {
        double fx = (wf->order_x[o] - wf->x0) / xspan * W;
        if (fx < 0 || fx > W)
            continue;
        rbs_canvas_move_to(cv, X0 + ox + fx, Y0 - oy);
        rbs_canvas_line_to(cv, X0 + ox + fx, Y0 - oy + TICK_LEN);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t o = 0; o < wf->n_orders; o++) {
        double fx = (wf->order_x[o] - wf->x0) / xspan * W;
        if (fx < 0 || fx > W || !wf->order_label)
            continue;
        int st = rbs_plot_text(cv, X0 + ox + fx, Y0 - oy - H - 1, wf->order_label[o], RBS_PLOT_TICK_PT, 0.5, 1, 0, oc,
                               NULL, err);
        if (st)
            return st;
    }
    return RBS_OK;
}

/* issue 23: the track (rbs_waterfall.n_track) on the floor, over the traces: a dashed line through the points
 * of consecutive depths that both have one, and an open circle at each point. */
static void wf_track(rbs_canvas *cv, double x, double y, double w, double h, const rbs_waterfall *wf, const wf_geom *g)
{
    if (!wf->n_track || !wf->track_x || !wf->track_d)
        return;
    rbs_canvas_save(cv);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_clip(cv);
    rbs_pl_set_rgb(cv, wf->track_color, 1.0);
    rbs_canvas_set_line_width(cv, 0.9);
    const double dsh[2] = {3.0, 1.5}, span = g->dmax > g->dmin ? g->dmax - g->dmin : 1.0;
    for (int pass = 0; pass < 2; pass++) {
        int open = 0;
        double lx = -INFINITY, ly = -INFINITY; /* the last circle: circles closer than 3.6 pt are left out */
        rbs_canvas_set_dash(cv, pass ? NULL : dsh, pass ? 0 : 2, 0);
        for (size_t i = 0; i < wf->n_track; i++) {
            const double t = (wf->track_d[i] - g->dmin) / span, fx = (wf->track_x[i] - wf->x0) / g->xspan;
            if (!(isfinite(t) && isfinite(fx) && t >= -1e-9 && t <= 1 + 1e-9 && fx >= 0 && fx <= 1)) {
                open = 0;
                continue;
            }
            const double px = g->X0 + t * g->ox + fx * g->W, py = g->Y0 - t * g->oy;
            if (pass) {
                if (hypot(px - lx, py - ly) < 3.6)
                    continue;
                lx = px, ly = py;
                rbs_canvas_new_path(cv);
                rbs_canvas_arc(cv, px, py, 1.6, 0, 2 * M_PI);
                rbs_canvas_stroke(cv);
            } else if (open) {
                rbs_canvas_line_to(cv, px, py);
            } else {
                rbs_canvas_move_to(cv, px, py);
                open = 1;
            }
        }
        if (!pass)
            rbs_canvas_stroke(cv);
    }
    rbs_canvas_restore(cv);
}

int rbs_plot_waterfall(rbs_canvas *cv, double x, double y, double w, double h, const rbs_waterfall *wf,
                       rbs_error *err)
{
    if (wf->n == 0 || wf->nb < 2)
        return rbs_error_set(err, RBS_EINVAL, "waterfall: no data");
    wf_geom g;
    int st = wf_layout(cv, x, y, w, h, wf, &g, err);
    if (st != RBS_OK)
        return st;
    wf_traces(cv, x, y, w, h, wf, &g);
    if ((st = wf_orders(cv, x, y, w, h, wf, &g, err)))
        return st;
    wf_track(cv, x, y, w, h, wf, &g);
    if ((st = wf_axes(cv, x, wf, &g, err)))
        return st;
    return rbs_plot_check(cv, "waterfall", err);
}
