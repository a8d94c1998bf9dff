/* fig_stability.c — Campbell and stability diagram of the linearised model (rbs/fig_stability.h).
 *
 * Method: (a) damped natural frequencies against speed coloured by log decrement (viridis), unstable
 * modes ringed red, 1× and 0.5× order lines; (b) the log decrement of each of the first six modes with
 * the zero line; dashed vertical lines at the linear stability threshold of each method, named in the
 * legend (a free corner) rather than labelled over the data. VP is drawn first and the traditional
 * model's open squares as rings on top, so neither hides the other. Modes are numbered at their right
 * end (mode 1 = lowest frequency at the top speed). Every crossing of δ = 0 of every mode comes from
 * core's one mode tracker (rbs_stability_track: nearest eigenvalue from one speed to the next, each mode
 * used once), the one the verdict and results.json use, marked in (b) and listed in the caption
 * (rbs_fig_stability_crossings).
 * References: API 684 (Campbell / stability practice); doc/method.md §6.1. */
#include "rbs/fig_stability.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/plot.h"
#include "rbs/stability.h"

/* The ranges both panels share: speed axis, top of the frequency axis, range of the log decrements. */
typedef struct ranges {
    double slo, shi, wmax, dlo, dhi;
} ranges;

static ranges campbell_ranges(const rbs_results *r)
{
    double slo, shi;
    rbs_figkit_speed_range(r, &slo, &shi);
    double wmax = 0, dlo = INFINITY, dhi = -INFINITY;
    int any = 0;
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        if (!m || !m->modes)
            continue;
        for (size_t i = 0; i < m->n_speeds; i++)
            for (size_t j = 0; j < m->modes[i].n; j++) {
                if (isfinite(m->modes[i].wd[j]))
                    wmax = fmax(wmax, m->modes[i].wd[j]);
                if (isfinite(m->modes[i].logdec[j])) {
                    dlo = fmin(dlo, m->modes[i].logdec[j]);
                    dhi = fmax(dhi, m->modes[i].logdec[j]);
                    any = 1;
                }
            }
    }
    if (!any) {
        dlo = -1;
        dhi = 1;
    }
    wmax = fmax(wmax * 1.1, shi * 0.55);
    wmax = fmin(wmax, shi * 1.1);
    return (ranges){slo, shi, wmax, dlo, dhi};
}

size_t rbs_fig_stability_crossings(const rbs_method_result *m, rbs_stability_crossing *out, size_t cap)
{
    /* core's one tracker (rbs_stability_track, the verdict's too), in speed order */
    rbs_crossing c[RBS_CRITERIA_MAX_CROSSINGS];
    const size_t n = rbs_stability_method_crossings(m, c, RBS_CRITERIA_MAX_CROSSINGS, NULL);
    for (size_t i = 0; i < n && i < cap && i < RBS_CRITERIA_MAX_CROSSINGS; i++) {
        out[i].speed = c[i].speed;
        out[i].wd = c[i].frequency;
        out[i].mode = c[i].mode;
        out[i].destabilising = c[i].direction > 0;
    }
    return n;
}

/* Dashed vertical lines at each method's linear stability threshold (named in the legend, not labelled). */
static int threshold_lines(rbs_axes *ax, const rbs_results *r, rbs_error *err)
{
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (m)
            RBS_FIGKIT_TRY(rbs_plot_vline(ax, m->events[RBS_EV_STABILITY].value, NULL, rbs_figkit_method_color(method), 1,
                                          0.0, err));
    }
    return RBS_OK;
}

/* "mode j" on each VP mode's own curve (the traditional one when VP has no modes; issue 23): frequency
 * (logdec = 0) or log decrement (logdec = 1) of the j-th mode by frequency. Each label is tried just above its
 * curve's point at the top speed, then at speeds further left (about 60 steps), and put at the first place
 * inside the plot that collides with no label placed before and covers no avoided data (the markers); where
 * none is free, at the top speed as before (rbs_plot_label then moves it to the nearest free place). */
/* Distance [pt] from box b to the nearest point of trace t inside the plot (INFINITY: none). */
static double trace_dist(const rbs_axes *ax, const rbs_plot_trace *t, rbs_box b)
{
    double d = INFINITY;
    for (size_t i = 0; i < t->n; i++) {
        if (!(t->y[i] >= ax->y.min && t->y[i] <= ax->y.max))
            continue;
        const double X = rbs_plot_px(ax, t->x[i]), Y = rbs_plot_py(ax, t->y[i]);
        const double dx = fmax(fmax(b.x - X, X - (b.x + b.w)), 0), dy = fmax(fmax(b.y - Y, Y - (b.y + b.h)), 0);
        d = fmin(d, hypot(dx, dy));
    }
    return d;
}

static int mode_label(rbs_axes *ax, const rbs_method_result *m, const rbs_modes *md, size_t last, size_t step, size_t j,
                      int logdec, const rbs_plot_trace *tr, rbs_fig_stability_layout *lay, rbs_error *err);

static int mode_labels(rbs_axes *ax, const rbs_results *r, int logdec, rbs_fig_stability_layout *lay, rbs_error *err)
{
    /* the modes of the first method in report order that has them (VP, else traditional) */
    const rbs_method_result *m = NULL;
    for (int k = 0; k < rbs_figkit_nmethods() && !m; k++) {
        const rbs_method_result *c = rbs_figkit_method(r, rbs_figkit_report_id(k));
        if (c && c->modes && c->n_speeds)
            m = c;
    }
    if (!m)
        return RBS_OK;
    const size_t last = m->n_speeds - 1;
    const rbs_modes *md = &m->modes[last];
    const size_t step = m->n_speeds / 60 + 1;
    /* top of the page first, so the upper modes take their places first */
    size_t order[6], no = 0;
    for (size_t j = 0; j < md->n && j < 6; j++) {
        const double v = logdec ? md->logdec[j] : md->wd[j];
        if (!isfinite(v) || v < ax->y.min || v > ax->y.max)
            continue;
        size_t u = no++;
        for (; u > 0 && (logdec ? md->logdec[order[u - 1]] : md->wd[order[u - 1]]) < v; u--)
            order[u] = order[u - 1];
        order[u] = j;
    }
    /* issue 23: each mode's curve of m as points about 1 pt apart, for a label to keep off the other modes' */
    rbs_plot_trace tr[6];
    memset(tr, 0, sizeof tr);
    double *cx = malloc(2 * m->n_speeds * sizeof *cx);
    int st = cx ? RBS_OK : rbs_error_set(err, RBS_ENOMEM, "campbell: out of memory for the mode labels");
    for (size_t j = 0; j < 6 && st == RBS_OK; j++) {
        for (size_t i = 0; i < m->n_speeds; i++) {
            const rbs_modes *mi = &m->modes[i];
            cx[i] = isfinite(mi->speed) ? mi->speed : m->speeds[i].speed;
            cx[m->n_speeds + i] = j < mi->n ? (logdec ? mi->logdec[j] : mi->wd[j]) : NAN;
        }
        st = rbs_plot_trace_add(&tr[j], ax, cx, cx + m->n_speeds, m->n_speeds, 1, 1.0, err);
    }
    free(cx);
    for (size_t q = 0; q < no && st == RBS_OK; q++)
        st = mode_label(ax, m, md, last, step, order[q], logdec, tr, lay, err);
    for (size_t j = 0; j < 6; j++)
        rbs_plot_trace_free(&tr[j]);
    return st;
}

/* The label "mode j+1" of mode_labels (tr: the six modes' traces). */
static int mode_label(rbs_axes *ax, const rbs_method_result *m, const rbs_modes *md, size_t last, size_t step, size_t j,
                      int logdec, const rbs_plot_trace *tr, rbs_fig_stability_layout *lay, rbs_error *err)
{
    (void)md; /* (the top speed's modes: the labels' order, chosen by the caller) */
    {
        char lab[16];
        snprintf(lab, sizeof lab, "mode %zu", j + 1);
        double tw, th;
        RBS_FIGKIT_TRY(rbs_plot_text_size(ax->cv, lab, RBS_PLOT_TICK_PT, &tw, &th, err));
        double bx = NAN, by = NAN, best_x = NAN, best_y = NAN;
        size_t best_cnt = (size_t)-1;
        for (size_t k = last + step; k >= step && !isfinite(bx); k -= step) {
            const size_t i = k - step;
            const rbs_modes *mi = &m->modes[i];
            if (mi->n <= j)
                continue;
            const double v = logdec ? mi->logdec[j] : mi->wd[j], sp = isfinite(mi->speed) ? mi->speed : m->speeds[i].speed;
            if (!isfinite(v) || v < ax->y.min || v > ax->y.max || !isfinite(sp))
                continue;
            /* above left of the point first (as before), then above right, below left, below right (issue 23) */
            for (int c = 0; c < 4 && !isfinite(bx); c++) {
            const double PX = rbs_plot_px(ax, sp), PY = rbs_plot_py(ax, v);
            const rbs_box b = {c % 2 ? PX + 3 : PX - 3 - tw, c < 2 ? PY - 2 - th : PY + 2, tw, th};
            const double X = b.x + tw, Y = b.y + th; /* (the box's lower right corner: the label's anchor) */
            if (b.x < ax->plot.x + 1 || b.y < ax->plot.y + 1 || b.x + b.w > ax->plot.x + ax->plot.w - 1 ||
                b.y + b.h > ax->plot.y + ax->plot.h - 1)
                continue;
            const size_t cnt = rbs_plot_avoid_count(ax, b);
            int hit = 0;
            /* issue 23: on no other mode's curve (their segments too): 3 pt clear of it, or nearer its own by 1 pt */
            const double own = trace_dist(ax, &tr[j], b);
            for (size_t o = 0; o < 6 && !hit; o++) {
                const double d = o != j ? trace_dist(ax, &tr[o], b) : INFINITY;
                hit = d < 3.0 && d < own + 1.0;
            }
            for (size_t p = 0; p < ax->nplaced && !hit; p++)
                hit = rbs_plot_box_overlap((rbs_box){b.x - 0.5, b.y - 0.5, b.w + 1, b.h + 1}, ax->placed[p]);
            if (!hit && cnt == 0) {
                bx = X;
                by = Y;
            } else if (!hit && cnt < best_cnt) { /* issue 23: else the place on the curve covering fewest markers */
                best_cnt = cnt;
                best_x = X;
                best_y = Y;
            }
            }
        }
        if (!isfinite(bx) && isfinite(best_x)) {
            bx = best_x;
            by = best_y;
        }
        if (!isfinite(bx))
            return RBS_OK; /* issue 23: no place on its own curve (a narrow panel): left out, not put on another */
        /* (the place checked above is kept: rbs_plot_label would move a label covering markers off its curve) */
        const double *avx = ax->avoid_x, *avy = ax->avoid_y;
        const size_t avn = ax->avoid_n, avs = ax->avoid_stride;
        rbs_plot_axes_avoid(ax, NULL, NULL, 0, 1);
        rbs_box box;
        const int st = rbs_plot_label(ax, bx, by, lab, RBS_PLOT_TICK_PT, 1, 1, RBS_FIGKIT_INK, &box, err);
        rbs_plot_axes_avoid(ax, avx, avy, avn, avs);
        RBS_FIGKIT_TRY(st);
        if (lay && lay->n < sizeof lay->labels / sizeof lay->labels[0])
            lay->labels[lay->n++] = (rbs_fig_mode_label){logdec, m->method, j, box};
    }
    return RBS_OK;
}

/* Colour classes of the log decrement on the Campbell diagram: markers of one class share one path. */
#define CAMPBELL_CLASSES 32

/* The modes of method m as markers coloured by log decrement over [cl, ch] (viridis in CAMPBELL_CLASSES
 * classes, each class drawn as one series so that the vector output stays compact), unstable modes
 * ringed red. */
static int campbell_markers(rbs_axes *ax, const rbs_method_result *m, int method, double cl, double ch, rbs_error *err)
{
    size_t np = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        np += m->modes[i].n;
    double *buf = malloc((4 * np + 1) * sizeof *buf);
    int *cls = malloc((np + 1) * sizeof *cls);
    if (!buf || !cls) {
        free(buf);
        free(cls);
        return rbs_error_set(err, RBS_ENOMEM, "campbell: out of memory for %zu modes", np);
    }
    double *sx = buf, *wy = buf + np, *cx = buf + 2 * np, *cy = buf + 3 * np;
    size_t q = 0, nu = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        for (size_t j = 0; j < m->modes[i].n; j++) {
            double sp = isfinite(m->modes[i].speed) ? m->modes[i].speed : m->speeds[i].speed;
            double ld = m->modes[i].logdec[j], t = (ld - cl) / (ch - cl);
            sx[q] = sp;
            wy[q] = m->modes[i].wd[j];
            cls[q++] = (int)lround(fmin(fmax(isfinite(t) ? t : 0.0, 0.0), 1.0) * (CAMPBELL_CLASSES - 1));
            if (ld < 0) {
                cx[nu] = sp;
                cy[nu++] = m->modes[i].wd[j];
            }
        }
    rbs_series_style s = rbs_figkit_method_style(method);
    s.marker_size = 3.4;
    if (rbs_figkit_rank(method) > 0) { /* the others: open squares as rings over the first's */
        s.filled = -1;
        s.marker = RBS_MARK_SQUARE;
        s.marker_size = 4.2;
    }
    /* per class: compact the class's points to the front of scratch arrays and draw them in one call */
    double *px = malloc((2 * np + 1) * sizeof *px);
    if (!px) {
        free(buf);
        free(cls);
        return rbs_error_set(err, RBS_ENOMEM, "campbell: out of memory");
    }
    for (int c = 0; c < CAMPBELL_CLASSES; c++) {
        size_t n = 0;
        for (size_t i = 0; i < np; i++)
            if (cls[i] == c) {
                px[n] = sx[i];
                px[np + n] = wy[i];
                n++;
            }
        if (!n)
            continue;
        s.color = rbs_plot_viridis((double)c / (CAMPBELL_CLASSES - 1));
        rbs_plot_scatter(ax, px, px + np, n, 1, &s);
    }
    rbs_series_style u = {{0.8, 0.0, 0.0}, 0, 0, RBS_MARK_CIRCLE, -1, 5.2, 1.0}; /* unstable: a red ring */
    rbs_plot_scatter(ax, cx, cy, nu, 1, &u);
    free(px);
    free(buf);
    free(cls);
    return RBS_OK;
}

/* Every mode of both methods as (speed, value) points, value = ω_d or (logdec) δ: xy[0..n) speeds,
 * xy[n..2n) values, for the labels to avoid. NULL when out of memory. */
static double *mode_points(const rbs_results *r, int logdec, size_t *n)
{
    size_t np = 0, q = 0;
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        for (size_t i = 0; m && m->modes && i < m->n_speeds; i++)
            np += m->modes[i].n;
    }
    double *xy = malloc((2 * np + 1) * sizeof *xy);
    for (int k = 0; xy && k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        for (size_t i = 0; m && m->modes && i < m->n_speeds; i++)
            for (size_t j = 0; j < m->modes[i].n; j++) {
                xy[q] = isfinite(m->modes[i].speed) ? m->modes[i].speed : m->speeds[i].speed;
                xy[np + q++] = logdec ? m->modes[i].logdec[j] : m->modes[i].wd[j];
            }
    }
    *n = np;
    return xy;
}

/* Labels of panel ax (order lines, modes) clear of each other and of the modes' points. */
static int labels_clear(rbs_axes *ax, const rbs_results *r, int logdec, double shi, double w1,
                        rbs_fig_stability_layout *lay, rbs_error *err)
{
    size_t np = 0;
    double *xy = mode_points(r, logdec, &np);
    if (!xy)
        return rbs_error_set(err, RBS_ENOMEM, "campbell: out of memory");
    rbs_plot_axes_avoid(ax, xy, xy + np, np, 1);
    int st = RBS_OK;
    for (int o = 0; !logdec && o < 2 && st == RBS_OK; o++) {
        /* label where the order line leaves the plot (top or right edge) */
        double sl = o ? 0.5 : 1.0, xe = fmin(shi, w1 / sl), ye = sl * xe;
        if (xe > ax->x.min)
            st = rbs_plot_label(ax, rbs_plot_px(ax, xe) - 3, rbs_plot_py(ax, ye) + 2, o ? "0.5×" : "1×", RBS_PLOT_TICK_PT,
                                1, 0, RBS_FIGKIT_MUTED, NULL, err);
    }
    if (st == RBS_OK)
        st = mode_labels(ax, r, logdec, lay, err);
    rbs_plot_axes_avoid(ax, NULL, NULL, 0, 1);
    free(xy);
    return st;
}

/* (a) Campbell diagram in (x, y, w − cbw, h) with its colour bar in the last cbw points. */
static int panel_frequencies(rbs_canvas *cv, double x, double y, double w, double h, double cbw, const rbs_results *r,
                             ranges g, rbs_fig_stability_layout *lay, rbs_error *err)
{
    double shi = g.shi, wmax = g.wmax, dlo = g.dlo, dhi = g.dhi;
    /* the legend above the panel, outside the data */
    {
        /* the markers of the pair the report compares (rank 0: filled circles, the other open squares) */
        int pair[2];
        rbs_method_pair_ids(0, pair);
        char ml[2][64];
        for (int i = 0; i < 2; i++)
            snprintf(ml[i], sizeof ml[i], "%s (%s)", rbs_figkit_method_label(pair[i]),
                     rbs_figkit_rank(pair[i]) == 0 ? "filled circles" : "open squares");
        const char *labels[3 + RBS_NMETHODS] = {ml[0], ml[1], "δ &lt; 0: unstable"};
        rbs_series_style ls[3 + RBS_NMETHODS];
        size_t nl = 3;
        char tl[RBS_NMETHODS][64];
        for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* report order: VP first */
            const rbs_method_result *m = rbs_figkit_method(r, rbs_figkit_report_id(k));
            double v = m ? m->events[RBS_EV_STABILITY].value : NAN;
            if (!isfinite(v))
                continue;
            char sp[32];
            rbs_figkit_fmt_speed(sp, sizeof sp, v);
            snprintf(tl[k], sizeof tl[k], "%s threshold %s rad/s", rbs_figkit_method_label(rbs_figkit_report_id(k)), sp);
            labels[nl] = tl[k];
            ls[nl] = (rbs_series_style){rbs_figkit_method_color(rbs_figkit_report_id(k)), 0.8, 1, RBS_MARK_NONE, 0, 0, 1.0};
            nl++;
        }
        for (int i = 0; i < 2; i++) {
            ls[i] = rbs_figkit_method_style(pair[i]);
            ls[i].line_width = 0;
            ls[i].color = RBS_FIGKIT_INK;
        }
        ls[2] = (rbs_series_style){{0.8, 0, 0}, 0, 0, RBS_MARK_CIRCLE, -1, 5.2, 1.0};
        RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, x, &y, w - cbw, &h, labels, ls, nl, err));
    }
    rbs_axes ax;
    double w0 = 0, w1 = wmax;
    rbs_plot_nice_range(&w0, &w1);
    w0 = 0;
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, (rbs_box){x, y, w - cbw, h}, r, w0, w1, "ω<sub>d</sub> [rad/s]",
                                         "(a) Campbell diagram: damped natural frequencies, colour = log decrement δ",
                                         err));
    rbs_plot_ray(&ax, 1.0, RBS_FIGKIT_MUTED, 0.6, 0);
    rbs_plot_ray(&ax, 0.5, RBS_FIGKIT_MUTED, 0.6, 1);
    double cl = fmax(dlo, -2.0), ch = fmin(dhi, 6.0);
    if (!(ch > cl)) {
        cl -= 0.5;
        ch += 0.5;
    }
    rbs_plot_nice_range(&cl, &ch);
    rbs_plot_clip(&ax);
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* VP first, the traditional open squares as rings on top */
        int method = rbs_figkit_report_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (m && m->modes)
            RBS_FIGKIT_TRY(campbell_markers(&ax, m, method, cl, ch, err));
    }
    rbs_plot_unclip(&ax);
    RBS_FIGKIT_TRY(threshold_lines(&ax, r, err));
    RBS_FIGKIT_TRY(labels_clear(&ax, r, 0, shi, w1, lay, err));
    if (lay)
        lay->panel[0] = ax;
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    RBS_FIGKIT_TRY(rbs_plot_colorbar(cv, x + w - cbw + 6, ax.plot.y, cbw - 6, ax.plot.h, cl, ch, 0, "log decrement δ", err));
    return RBS_OK;
}

/* (b) log decrement of each mode against speed in (x, y, w, h). */
/* issue 23: the log decrement of each of the first six modes of the baseline base (the nightly's regressed
 * figure), both methods, as grey dashed curves under the current markers, and its thresholds dashed grey. */
static int baseline_logdec(rbs_axes *bx, const rbs_results *base, rbs_error *err)
{
    for (int k = 0; base && k < rbs_figkit_nmethods(); k++) {
        const rbs_method_result *m = rbs_figkit_method(base, rbs_figkit_draw_id(k));
        if (!m || !m->modes || !m->n_speeds)
            continue;
        double *sx = malloc(2 * m->n_speeds * sizeof *sx);
        if (!sx)
            return rbs_error_set(err, RBS_ENOMEM, "campbell: out of memory for the baseline");
        double *ld = sx + m->n_speeds;
        rbs_plot_clip(bx);
        for (size_t j = 0; j < 6; j++) {
            size_t cnt = 0;
            for (size_t i = 0; i < m->n_speeds; i++) {
                sx[i] = isfinite(m->modes[i].speed) ? m->modes[i].speed : m->speeds[i].speed;
                ld[i] = j < m->modes[i].n ? m->modes[i].logdec[j] : NAN;
                cnt += isfinite(ld[i]) != 0;
            }
            if (cnt)
                rbs_plot_line(bx, sx, ld, m->n_speeds, 1, &RBS_FIGKIT_BASELINE);
        }
        rbs_plot_unclip(bx);
        free(sx);
        RBS_FIGKIT_TRY(rbs_plot_vline(bx, m->events[RBS_EV_STABILITY].value, NULL, RBS_FIGKIT_BASELINE.color, 1, 0.0,
                                      err));
    }
    return RBS_OK;
}

static int panel_logdec(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, ranges g,
                        const rbs_results *base, rbs_fig_stability_layout *lay, rbs_error *err)
{
    double shi = g.shi, dlo = g.dlo, dhi = g.dhi;
    {
        int pair[2]; /* the pair the report compares: VP, traditional */
        rbs_method_pair_ids(0, pair);
        const char *labels[4] = {rbs_figkit_method_label(pair[0]), rbs_figkit_method_label(pair[1]), "crossing of δ = 0",
                                 "baseline δ and threshold"};
        rbs_series_style ls[4] = {rbs_figkit_method_style(pair[0]), rbs_figkit_method_style(pair[1]),
                                  {RBS_FIGKIT_INK, 0, 0, RBS_MARK_CIRCLE, -1, 7.0, 1.0}, RBS_FIGKIT_BASELINE};
        ls[0].line_width = ls[1].line_width = 0;
        ls[1].filled = -1;
        RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, x, &y, w, &h, labels, ls, base ? 4 : 3, err));
    }
    rbs_axes bx;
    /* issue 22: an axis on which the requirement can be read (0.08 and 0.19 visibly apart): at most −0.5 .. 1,
     * values beyond are clipped (the Campbell diagram's colours give them) */
    const double req = r->criteria.min_log_decrement;
    double l0 = fmin(dlo, 0.0), l1 = fmax(dhi, fmax(0.1, 2.0 * req));
    l0 = fmax(l0, -0.5);
    l1 = fmin(l1, fmax(1.0, 2.0 * req));
    rbs_plot_nice_range(&l0, &l1);
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&bx, cv, (rbs_box){x, y, w, h}, r, l0, l1, "δ [−]",
                                         "(b) log decrement of each mode; δ &lt; 0 is unstable", err));
    rbs_plot_ray(&bx, 0.0, RBS_FIGKIT_INK, 0.8, 0);
    RBS_FIGKIT_TRY(baseline_logdec(&bx, base, err)); /* issue 23 (NULL: none) */
    rbs_plot_clip(&bx);
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* VP first, the traditional open squares as rings on top */
        int method = rbs_figkit_report_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->modes)
            continue;
        rbs_series_style s = rbs_figkit_method_style(method);
        s.marker_size = 2.8;
        if (rbs_figkit_rank(method) > 0) {
            s.filled = -1;
            s.marker_size = 3.6;
        }
        for (size_t j = 0; j < 6; j++) {
            double *sx = malloc(m->n_speeds * sizeof *sx), *ld = malloc(m->n_speeds * sizeof *ld);
            if (!sx || !ld) {
                free(sx);
                free(ld);
                rbs_plot_unclip(&bx);
                return rbs_error_set(err, RBS_ENOMEM, "out of memory");
            }
            size_t cnt = 0;
            for (size_t i = 0; i < m->n_speeds; i++) {
                sx[i] = m->speeds[i].speed;
                ld[i] = j < m->modes[i].n ? m->modes[i].logdec[j] : NAN;
                if (isfinite(ld[i]))
                    cnt++;
            }
            rbs_series_style sl = s;
            sl.line_width = 0.5;
            if (cnt)
                rbs_plot_scatter(&bx, sx, ld, m->n_speeds, 1, &sl);
            free(sx);
            free(ld);
        }
    }
    /* every crossing of δ = 0: a ring on the zero line */
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        rbs_stability_crossing c[32];
        size_t nc = rbs_fig_stability_crossings(m, c, 32);
        for (size_t i = 0; i < nc && i < 32; i++) {
            double zero = 0;
            rbs_series_style u = {rbs_figkit_method_color(k), 0, 0, RBS_MARK_CIRCLE, -1, 7.0, 1.0};
            rbs_plot_scatter(&bx, &c[i].speed, &zero, 1, 1, &u);
        }
    }
    rbs_plot_unclip(&bx);
    /* issue 22: the requirement where it is judged: δ = min_log_decrement, dashed, labelled */
    if (req > l0 && req < l1) {
        const double hx[2] = {g.slo, g.shi}, hy[2] = {req, req};
        const rbs_series_style rs = {RBS_FIGKIT_INK, 0.8, 1, RBS_MARK_NONE, 0, 0.0, 1.0};
        rbs_plot_line(&bx, hx, hy, 2, 1, &rs);
        char lab[48];
        snprintf(lab, sizeof lab, "required δ ≥ %g", req);
        RBS_FIGKIT_TRY(rbs_plot_label(&bx, rbs_plot_px(&bx, g.slo) + 3, rbs_plot_py(&bx, req) - 1, lab, RBS_PLOT_TICK_PT,
                                      0, 1, RBS_FIGKIT_INK, NULL, err));
    }
    RBS_FIGKIT_TRY(threshold_lines(&bx, r, err));
    RBS_FIGKIT_TRY(labels_clear(&bx, r, 1, shi, 0, lay, err));
    if (lay)
        lay->panel[1] = bx;
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&bx, err));
    return RBS_OK;
}

static int draw_layout(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                       const rbs_figure *f, rbs_fig_stability_layout *lay, rbs_error *err)
{
    rbs_figkit_white(cv, x, y, w, h);
    ranges g = campbell_ranges(r);
    double cbw = 52, top_h = h * 0.58;
    if (lay)
        lay->n = 0;
    RBS_FIGKIT_TRY(panel_frequencies(cv, x, y, w, top_h, cbw, r, g, lay, err));
    RBS_FIGKIT_TRY(panel_logdec(cv, x, y + top_h, w - cbw, h - top_h, r, g, f->overlay, lay, err));
    return rbs_plot_check(cv, "campbell", err);
}

static int draw_campbell(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                         const rbs_figure *f, rbs_error *err)
{
    return draw_layout(cv, x, y, w, h, r, f, NULL, err);
}

int rbs_fig_stability_layout_draw(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                                  const rbs_figure *f, rbs_fig_stability_layout *out, rbs_error *err)
{
    return draw_layout(cv, x, y, w, h, r, f, out, err);
}

static int expand_campbell(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                           rbs_error *err)
{
    (void)name;
    int has = 0;
    for (size_t k = 0; k < r->n_methods; k++)
        if (r->methods[k].present && r->methods[k].modes)
            has = 1;
    if (has)
        return rbs_figkit_add(out, cap, n, RBS_FIG_CAMPBELL, -1, 0, 0, "campbell", "Campbell and stability diagram",
                              err);
    return RBS_OK;
}

const rbs_figure_kind rbs_fig_stability_campbell = {NULL, expand_campbell, NULL, 0.95, draw_campbell, 1.25};
