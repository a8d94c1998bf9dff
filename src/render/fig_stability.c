/* fig_stability.c — Campbell and stability diagram of the linearised model (rbs/fig_stability.h).
 *
 * Method: (a) damped natural frequencies against speed coloured by log decrement (viridis), unstable
 * modes ringed red, 1× and 0.5× order lines; (b) the log decrement of each of the first six modes with
 * the zero line; dashed vertical lines at the linear stability threshold of each method.
 * References: API 684 (Campbell / stability practice); PLOTS.md. */
#include "rbs/fig_stability.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/model.h"
#include "rbs/sim.h"
#include "rbs/plot.h"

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

/* Dashed vertical lines at each method's linear stability threshold, labelled or not. */
static int threshold_lines(rbs_axes *ax, const rbs_results *r, int labelled, rbs_error *err)
{
    for (int k = 0; k < 2; k++) {
        int method = RBS_FIGKIT_DRAW_ORDER[k];
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m)
            continue;
        double v = m->events[RBS_EV_STABILITY].value;
        if (!isfinite(v))
            continue;
        char lab[64], sp[32];
        rbs_figkit_fmt_speed(sp, sizeof sp, v);
        snprintf(lab, sizeof lab, "threshold %s", sp);
        RBS_FIGKIT_TRY(rbs_plot_vline(ax, v, labelled ? lab : NULL, rbs_figkit_method_color(method), 1,
                                      labelled && method != RBS_METHOD_VP ? 0.45 : 0.0, err));
    }
    return RBS_OK;
}

/* (a) Campbell diagram in (x, y, w − cbw, h) with its colour bar in the last cbw points. */
static int panel_frequencies(rbs_canvas *cv, double x, double y, double w, double h, double cbw, const rbs_results *r,
                             ranges g, rbs_error *err)
{
    double slo = g.slo, shi = g.shi, wmax = g.wmax, dlo = g.dlo, dhi = g.dhi;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, x, y, w - cbw, h);
    double w0 = 0, w1 = wmax;
    rbs_plot_nice_range(&w0, &w1);
    w0 = 0;
    rbs_plot_axes_range(&ax, slo, shi, w0, w1);
    rbs_plot_axes_labels(&ax, "Ω [rad/s]", "ω<sub>d</sub> [rad/s]",
                         "(a) Campbell diagram: damped natural frequencies, colour = log decrement δ");
    RBS_FIGKIT_TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    RBS_FIGKIT_TRY(rbs_figkit_operating(&ax, r, err)); /* operating range, trip speed */
    rbs_plot_ray(&ax, 1.0, RBS_FIGKIT_MUTED, 0.6, 0);
    rbs_plot_ray(&ax, 0.5, RBS_FIGKIT_MUTED, 0.6, 1);
    double cl = fmax(dlo, -2.0), ch = fmin(dhi, 6.0);
    if (!(ch > cl)) {
        cl -= 0.5;
        ch += 0.5;
    }
    rbs_plot_nice_range(&cl, &ch);
    rbs_plot_clip(&ax);
    for (int k = 0; k < 2; k++) {
        int method = RBS_FIGKIT_DRAW_ORDER[k];
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->modes)
            continue;
        for (size_t i = 0; i < m->n_speeds; i++)
            for (size_t j = 0; j < m->modes[i].n; j++) {
                double sp = m->modes[i].speed, wd = m->modes[i].wd[j], ld = m->modes[i].logdec[j];
                if (!isfinite(sp))
                    sp = m->speeds[i].speed;
                rbs_series_style s = rbs_figkit_method_style(method);
                s.color = rbs_plot_viridis((ld - cl) / (ch - cl));
                s.marker_size = 3.4;
                if (method == RBS_METHOD_TRAD) {
                    s.filled = 0;
                    s.marker = RBS_MARK_SQUARE;
                }
                rbs_plot_scatter(&ax, &sp, &wd, 1, 1, &s);
                if (ld < 0) { /* unstable mode: a red ring */
                    rbs_series_style u = {{0.8, 0.0, 0.0}, 0, 0, RBS_MARK_CIRCLE, -1, 5.2, 0.9};
                    rbs_plot_scatter(&ax, &sp, &wd, 1, 1, &u);
                }
            }
    }
    rbs_plot_unclip(&ax);
    for (int o = 0; o < 2; o++) {
        /* label where the order line leaves the plot (top or right edge) */
        double sl = o ? 0.5 : 1.0, xe = fmin(shi, w1 / sl), ye = sl * xe;
        if (xe <= slo)
            continue;
        RBS_FIGKIT_TRY(rbs_plot_text(cv, rbs_plot_px(&ax, xe) - 3, rbs_plot_py(&ax, ye) + 2, o ? "0.5×" : "1×", RBS_PLOT_TICK_PT,
                          1, 0, 0, RBS_FIGKIT_MUTED, NULL, err));
    }
    RBS_FIGKIT_TRY(threshold_lines(&ax, r, 1, err));
    {
        const char *labels[3] = {"VP (filled circles)", "traditional (open squares)", "δ &lt; 0: unstable"};
        rbs_series_style ls[3];
        ls[0] = rbs_figkit_method_style(RBS_METHOD_VP);
        ls[0].line_width = 0;
        ls[0].color = RBS_FIGKIT_INK;
        ls[1] = rbs_figkit_method_style(RBS_METHOD_TRAD);
        ls[1].line_width = 0;
        ls[1].color = RBS_FIGKIT_INK;
        ls[2] = (rbs_series_style){{0.8, 0, 0}, 0, 0, RBS_MARK_CIRCLE, -1, 5.2, 1.0};
        RBS_FIGKIT_TRY(rbs_plot_legend(&ax, labels, ls, 3, 1, err));
    }
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    RBS_FIGKIT_TRY(rbs_plot_colorbar(cv, x + w - cbw + 6, ax.plot.y, cbw - 6, ax.plot.h, cl, ch, 0, "log decrement δ", err));
    return RBS_OK;
}

/* (b) log decrement of each mode against speed in (x, y, w, h). */
static int panel_logdec(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, ranges g,
                        rbs_error *err)
{
    double slo = g.slo, shi = g.shi, dlo = g.dlo, dhi = g.dhi;
    rbs_axes bx;
    rbs_plot_axes_init(&bx, cv, x, y, w, h);
    double l0 = fmin(dlo, 0.0), l1 = fmax(dhi, 0.1);
    l0 = fmax(l0, -3);
    l1 = fmin(l1, 8);
    rbs_plot_nice_range(&l0, &l1);
    rbs_plot_axes_range(&bx, slo, shi, l0, l1);
    rbs_plot_axes_labels(&bx, "Ω [rad/s]", "δ [−]", "(b) log decrement of each mode; δ &lt; 0 is unstable");
    RBS_FIGKIT_TRY(rbs_plot_axes_layout(&bx, err));
    rbs_plot_axes_grid(&bx);
    RBS_FIGKIT_TRY(rbs_figkit_operating(&bx, r, err)); /* operating range, trip speed */
    rbs_plot_ray(&bx, 0.0, RBS_FIGKIT_INK, 0.8, 0);
    rbs_plot_clip(&bx);
    for (int k = 0; k < 2; k++) {
        int method = RBS_FIGKIT_DRAW_ORDER[k];
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->modes)
            continue;
        rbs_series_style s = rbs_figkit_method_style(method);
        s.marker_size = 2.8;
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
    rbs_plot_unclip(&bx);
    RBS_FIGKIT_TRY(threshold_lines(&bx, r, 0, err));
    {
        const char *labels[2] = {"VP", "traditional"};
        rbs_series_style ls[2] = {rbs_figkit_method_style(RBS_METHOD_VP), rbs_figkit_method_style(RBS_METHOD_TRAD)};
        ls[0].line_width = ls[1].line_width = 0;
        RBS_FIGKIT_TRY(rbs_plot_legend(&bx, labels, ls, 2, 0, err));
    }
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&bx, err));
    return RBS_OK;
}

static int draw_campbell(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                         const rbs_figure *f, rbs_error *err)
{
    (void)f;
    rbs_figkit_white(cv, x, y, w, h);
    ranges g = campbell_ranges(r);
    double cbw = 52, top_h = h * 0.58;
    RBS_FIGKIT_TRY(panel_frequencies(cv, x, y, w, top_h, cbw, r, g, err));
    RBS_FIGKIT_TRY(panel_logdec(cv, x, y + top_h, w - cbw, h - top_h, r, g, err));
    return rbs_plot_check(cv, "campbell", err);
}

static int expand_campbell(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                           rbs_error *err)
{
    (void)name;
    int has = 0;
    for (int k = 0; k < 2; k++)
        if (rbs_figkit_method(r, k) && r->methods[k].modes)
            has = 1;
    if (has)
        return rbs_figkit_add(out, cap, n, RBS_FIG_CAMPBELL, -1, 0, 0, "campbell", "Campbell and stability diagram",
                              err);
    return RBS_OK;
}

const rbs_figure_kind rbs_fig_stability_campbell = {NULL, expand_campbell, NULL, 0.95, draw_campbell};
