/* fig_bifurcation.c — bifurcation maps (paper Figs 10-11) and amplitude against speed (rbs/fig_bifurcation.h).
 *
 * Method: four panels (disk and journal, horizontal and vertical) of the kept Poincaré points against
 * speed, one translucent dot per point so dense rings darken; speeds that ended in contact or divergence
 * get an open triangle at the top of the panel. Each panel's ordinate spans the union of both methods'
 * points, run-up and coast-down (rbs_figkit_poincare_range), so the VP and traditional maps are drawn
 * on the same axis limits, can be compared, and clip no point. The run-up / coast-down legend is a row
 * above the panels; event labels are placed clear of each other and of the densest points. The
 * amplitude figure draws the half peak-to-peak and the
 * 1× component of Y1 and Y2 for both methods, traditional first so VP is on top, markers thinned on
 * dense sweeps. References: the paper (Machines 2022, 10, 1238) Figs 10-11; doc/method.md §6.1. */
#include "rbs/fig_bifurcation.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/plot.h"

static const char *const COORD_MARKUP[4] = {"x<sub>1</sub> = X<sub>1</sub>/C", "y<sub>1</sub> = Y<sub>1</sub>/C",
                                      "x<sub>2</sub> = X<sub>2</sub>/c", "y<sub>2</sub> = Y<sub>2</sub>/c"};

/* The coast-down branch: larger light-grey dots under the run-up's dark ones (told apart in grey-scale by
 * lightness and size), the whole branch in one call so that a dense branch becomes one image layer like
 * the run-up cloud (a ring per point made the report 2.7x larger). */
static const rbs_series_style COAST_RING = {{0.70, 0.70, 0.70}, 0, 0, RBS_MARK_DOT, 1, 3.4, 1.0};
/* issue 23: the baseline's points (the nightly's regressed maps): small mid-grey dots over the coast-down's
 * light ones and under the current run-up. */
static const rbs_series_style BASE_DOT = {{0.50, 0.50, 0.50}, 0, 0, RBS_MARK_DOT, 1, 1.5, 0.55};

/* Legend "run-up" / "coast-down" as a row above the four panels when there is a coast-down (outside the
 * plots, so it covers neither data nor event labels); *y and *h are moved below it. */
static int coast_legend(rbs_canvas *cv, double x, double *y, double w, double *h, const rbs_method_result *m,
                        int method, int baseline, rbs_error *err)
{
    const int coast = m->coast && m->n_coast;
    if (!coast && !baseline)
        return RBS_OK;
    rbs_series_style up = rbs_figkit_method_style(method);
    up.marker = RBS_MARK_CIRCLE;
    up.filled = 1; /* the run-up's dots are filled in both methods */
    up.line_width = 0;
    up.marker_size = 2.6;
    const char *labels[3] = {"run-up", "coast-down"};
    rbs_series_style styles[3] = {up, COAST_RING};
    size_t n = coast ? 2 : 0;
    if (baseline) { /* issue 23: the nightly's regressed map against the baseline */
        labels[n] = "baseline: points and events (grey, dashed)";
        styles[n] = BASE_DOT;
        styles[n].line_width = RBS_FIGKIT_BASELINE.line_width;
        styles[n].dashed = 1;
        n++;
    }
    return rbs_figkit_legend_top(cv, x, y, w, h, labels, styles, n, err);
}

/* One panel: coordinate k of method m in (x, y, w, h), on the ordinate of both methods' points (run-up and
 * coast-down), event labels placed clear of each other and of the densest data. */
static int map_panel(rbs_canvas *cv, rbs_box b, const rbs_results *r, const rbs_method_result *m, int method, int k,
                     const rbs_results *base, rbs_error *err)
{
    const rbs_method_result *bm = base ? rbs_figkit_method(base, method) : NULL;
    static const char *const TITLES[4] = {"(a) disk, horizontal", "(b) disk, vertical", "(c) journal, horizontal",
                                          "(d) journal, vertical"};
    static const char *const SHORT[4] = {"(a) disk", "(b) disk", "(c) journal", "(d) journal"};
    double lo, hi;
    rbs_figkit_poincare_range(r, k, &lo, &hi);
    if (bm) { /* issue 23: the baseline's points inside the axis too */
        double blo, bhi;
        rbs_figkit_poincare_range(base, k, &blo, &bhi);
        if (bhi >= blo && hi >= lo) {
            lo = fmin(lo, blo);
            hi = fmax(hi, bhi);
        } else if (bhi >= blo) {
            lo = blo;
            hi = bhi;
        }
    }
    if (!(hi >= lo)) {
        lo = -1;
        hi = 1;
    }
    double span = hi - lo;
    lo -= 0.05 * span + 1e-3;
    hi += 0.05 * span + 1e-3;
    rbs_plot_nice_range(&lo, &hi);
    rbs_axes ax;
    /* narrow panels: the short title (the ordinate's label names the direction) */
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, b, r, lo, hi, COORD_MARKUP[k],
                                         b.w < RBS_FIGURE_NARROW_PT / 2 ? SHORT[k] : TITLES[k], err));
    double *xy = NULL;
    size_t nc = 0, nu = 0;
    RBS_FIGKIT_TRY(rbs_figkit_poincare_points(m, k, &xy, &nc, &nu, err));
    size_t N = nc + nu;
    rbs_series_style st = rbs_figkit_method_style(method);
    st.marker = RBS_MARK_DOT;
    st.marker_size = 1.1;
    st.alpha = 0.45;
    /* issue 22: periodic windows inside the whirl, a light band from half a step below to half a step above,
     * labelled with their period at the top of the panel (a period-3 window otherwise reads as missing data) */
    for (size_t i = 0; m->annotated && i < m->n_windows && i < RBS_MAX_WINDOWS; i++) {
        const rbs_periodic_window *wn = &m->windows[i];
        const double h2 = 0.5 * r->step;
        rbs_figkit_band(&ax, wn->start - h2, wn->stop + h2, (rbs_rgb){0.55, 0.45, 0.75}, 0.16);
        char lab[32];
        if (wn->period_max > wn->period)
            snprintf(lab, sizeof lab, "P%d–%d", wn->period, wn->period_max);
        else
            snprintf(lab, sizeof lab, "P%d", wn->period);
        RBS_FIGKIT_TRY(rbs_plot_label(&ax, rbs_plot_px(&ax, 0.5 * (wn->start + wn->stop)), ax.plot.y + 2, lab,
                                      RBS_PLOT_TICK_PT, 0.5, 0, RBS_FIGKIT_INK, NULL, err));
    }
    rbs_plot_clip(&ax);
    /* each cloud in one call (an image layer under the vector axes when dense), coast-down below */
    rbs_plot_scatter(&ax, xy, xy + N, nc, 1, &COAST_RING);
    if (bm) { /* issue 23: the baseline's points (run-up and coast-down) under the current run-up */
        double *bxy = NULL;
        size_t bc = 0, bu = 0;
        int sb = rbs_figkit_poincare_points(bm, k, &bxy, &bc, &bu, err);
        if (sb != RBS_OK) {
            rbs_plot_unclip(&ax);
            free(xy);
            return sb;
        }
        rbs_plot_scatter(&ax, bxy, bxy + bc + bu, bc + bu, 1, &BASE_DOT);
        free(bxy);
    }
    rbs_plot_scatter(&ax, xy + nc, xy + N + nc, nu, 1, &st);
    for (size_t i = 0; i < m->n_speeds; i++) {
        const rbs_speed_result *s = &m->speeds[i];
        if (s->outcome != RBS_OUTCOME_OK) {
            /* contact / divergence: an open triangle at the top of the panel */
            rbs_series_style c = rbs_figkit_method_style(method);
            c.marker = RBS_MARK_TRIANGLE;
            c.filled = 0;
            double sp = s->speed, v = hi - 0.04 * (hi - lo);
            rbs_plot_scatter(&ax, &sp, &v, 1, 1, &c);
        }
    }
    rbs_plot_unclip(&ax);
    rbs_plot_axes_avoid(&ax, xy, xy + N, N, 1);
    ax.labels_off_data = 1; /* no event label on the cloud (the caption lists the lines' speeds) */
    int st2 = rbs_figkit_baseline_lines(&ax, bm, 0, err); /* issue 23 (NULL: none) */
    if (st2 == RBS_OK)
        st2 = rbs_figkit_event_lines(&ax, m, method, 0, err);
    ax.labels_off_data = 0;
    rbs_plot_axes_avoid(&ax, NULL, NULL, 0, 1);
    free(xy);
    RBS_FIGKIT_TRY(st2);
    return rbs_plot_axes_frame(&ax, err);
}

static int draw_map(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f, rbs_error *err)
{
    int method = f->method;
    const rbs_method_result *m = rbs_figkit_method(r, method);
    if (!m)
        return rbs_error_set(err, RBS_EINVAL, "bifurcation map: method %s not in the results", rbs_method_name(method));
    rbs_figkit_white(cv, x, y, w, h);
    RBS_FIGKIT_TRY(coast_legend(cv, x, &y, w, &h, m, method, f->overlay != NULL, err));
    for (int k = 0; k < 4; k++) {
        int col = k % 2, row = k / 2;
        rbs_box b = {x + col * w / 2, y + row * h / 2, w / 2, h / 2};
        RBS_FIGKIT_TRY(map_panel(cv, b, r, m, method, k, f->overlay, err));
    }
    return rbs_plot_check(cv, "bifurcation map", err);
}

/* The 1× component's style: thin line with triangles in the method's colour. */
static rbs_series_style comp1x_style(int method)
{
    rbs_series_style s1 = rbs_figkit_method_style(method);
    s1.line_width = 0.6;
    s1.marker = RBS_MARK_TRIANGLE;
    s1.marker_size = 2.8;
    return s1;
}

/* issue 23: the half peak-to-peak amplitudes of f->overlay (the baseline) in grey, dashed, under the
 * current curves; *hi (may be NULL) raised to their largest value. */
static void overlay_amplitude(rbs_axes *ax, const rbs_figure *f, int part, double *hi)
{
    for (int k = 0; f->overlay && k < rbs_figkit_nmethods(); k++) {
        const rbs_method_result *m = rbs_figkit_method(f->overlay, rbs_figkit_draw_id(k));
        if (!m || !m->n_speeds)
            continue;
        double *sx = malloc(2 * m->n_speeds * sizeof *sx);
        if (!sx) {
            rbs_canvas_set_error(ax->cv, RBS_ENOMEM, "out of memory for the baseline overlay");
            return;
        }
        for (size_t i = 0; i < m->n_speeds; i++) {
            sx[i] = m->speeds[i].speed;
            sx[m->n_speeds + i] = m->speeds[i].amplitude[part ? 3 : 1];
            if (hi && isfinite(sx[m->n_speeds + i]))
                *hi = fmax(*hi, sx[m->n_speeds + i]);
        }
        if (!hi) {
            rbs_plot_clip(ax);
            rbs_plot_line(ax, sx, sx + m->n_speeds, m->n_speeds, 1, &RBS_FIGKIT_BASELINE);
            rbs_plot_unclip(ax);
        }
        free(sx);
    }
}

/* issue 23: the curves of amplitude panel `part` as points labels avoid (rbs_plot_trace): half peak-to-peak and
 * 1× component of both methods, the baseline's half peak-to-peak (f->overlay), the limit line at lim (NAN: none). */
static int amplitude_trace(rbs_plot_trace *tr, const rbs_axes *ax, const rbs_results *r, const rbs_figure *f,
                           int part, double lim, rbs_error *err)
{
    for (int src = 0; src < 2; src++) {
        const rbs_results *rr = src ? f->overlay : r;
        for (int k = 0; rr && k < 2; k++) {
            const rbs_method_result *m = rbs_figkit_method(rr, k);
            if (!m || !m->n_speeds)
                continue;
            const size_t n = m->n_speeds;
            double *sx = malloc(3 * n * sizeof *sx);
            if (!sx)
                return rbs_error_set(err, RBS_ENOMEM, "out of memory");
            for (size_t i = 0; i < n; i++) {
                sx[i] = m->speeds[i].speed;
                sx[n + i] = m->speeds[i].amplitude[part ? 3 : 1];
                sx[2 * n + i] = src ? NAN : m->speeds[i].comp1x[part];
            }
            int st = rbs_plot_trace_add(tr, ax, sx, sx + n, n, 1, 1.0, err);
            if (st == RBS_OK)
                st = rbs_plot_trace_add(tr, ax, sx, sx + 2 * n, n, 1, 1.0, err);
            free(sx);
            RBS_FIGKIT_TRY(st);
        }
    }
    if (isfinite(lim)) {
        double s0, s1;
        rbs_figkit_speed_range(r, &s0, &s1);
        const double hx[2] = {s0, s1}, hy[2] = {lim, lim};
        RBS_FIGKIT_TRY(rbs_plot_trace_add(tr, ax, hx, hy, 2, 1, 1.0, err));
    }
    return RBS_OK;
}

static int draw_amplitude(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f, rbs_error *err)
{
    rbs_figkit_white(cv, x, y, w, h);
    /* one legend for both panels, above them */
    char text[2 * RBS_MAX_METHODS + 1][64];
    const char *labels[2 * RBS_MAX_METHODS + 1];
    rbs_series_style styles[2 * RBS_MAX_METHODS + 1];
    int ids[2 * RBS_MAX_METHODS + 1];
    size_t nl = 0;
    rbs_figkit_method_legend(r, 3.2, ", half peak-to-peak", text, labels, styles, ids, &nl);
    size_t n_hp = nl;
    rbs_figkit_method_legend(r, 3.2, ", 1× component", text, labels, styles, ids, &nl);
    for (size_t i = n_hp; i < nl; i++)
        styles[i] = comp1x_style(ids[i]);
    if (f->overlay) { /* issue 23 */
        labels[nl] = "baseline, half peak-to-peak";
        styles[nl++] = RBS_FIGKIT_BASELINE;
    }
    RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, x, &y, w, &h, labels, styles, nl, err));
    for (int part = 0; part < 2; part++) { /* 0 disk, 1 journal */
        rbs_axes ax;
        double lh = h * 0.5;
        double hi = 0;
        for (int k = 0; k < rbs_figkit_nmethods(); k++) {
            const rbs_method_result *m = rbs_figkit_method(r, rbs_figkit_draw_id(k));
            if (!m)
                continue;
            for (size_t i = 0; i < m->n_speeds; i++) {
                double a = m->speeds[i].amplitude[part ? 3 : 1];
                if (isfinite(a))
                    hi = fmax(hi, a);
            }
        }
        overlay_amplitude(NULL, f, part, &hi); /* issue 23: the baseline's range too */
        double lo = 0;
        /* issue 22: the amplitude limit (peak-to-peak over the diametral clearance = half peak-to-peak over
         * the radial clearance) is drawn where a verdict is judged */
        const double lim = r->operating.given ? r->criteria.max_amplitude_ratio : NAN;
        if (isfinite(lim))
            hi = fmax(hi, 1.05 * lim);
        hi *= 1.08;
        rbs_plot_nice_range(&lo, &hi);
        lo = 0;
        int narrow = w < RBS_FIGURE_NARROW_PT;
        RBS_FIGKIT_TRY(rbs_figkit_speed_axes_band(
            &ax, cv, (rbs_box){x, y + part * lh, w, lh}, r, lo, hi, part ? "Y<sub>2</sub>/c" : "Y<sub>1</sub>/C",
            part ? (narrow ? "(b) journal" : "(b) journal: vertical amplitude (half peak-to-peak) and 1× component")
                 : (narrow ? "(a) disk" : "(a) disk: vertical amplitude (half peak-to-peak) and 1× component"),
            err));
        /* issue 23: the trip and critical-speed labels clear of the curves and the limit line (their segments,
         * not only their vertices) */
        rbs_plot_trace tr = {NULL, NULL, 0, 0};
        int st_tr = amplitude_trace(&tr, &ax, r, f, part, isfinite(lim) && lim < hi ? lim : NAN, err);
        rbs_plot_axes_avoid(&ax, tr.x, tr.y, tr.n, 1);
        ax.labels_off_curves = 1;
        if (st_tr == RBS_OK)
            st_tr = rbs_figkit_trip_line(&ax, r, err);
        if (st_tr != RBS_OK) {
            rbs_plot_trace_free(&tr);
            return st_tr;
        }
        overlay_amplitude(&ax, f, part, NULL); /* issue 23: the baseline under the current curves */
        for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* traditional first, VP on top */
            int method = rbs_figkit_draw_id(k);
            const rbs_method_result *m = rbs_figkit_method(r, method);
            if (!m)
                continue;
            size_t n = m->n_speeds;
            /* dense sweeps: a marker every `every` speeds, the two methods offset so they do not stack */
            size_t every = n > 36 ? (n + 35) / 36 : 1;
            size_t phase = rbs_figkit_rank(method) == 0 ? 0 : every / 2;
            double *sx = malloc((3 * n + 1) * sizeof *sx); /* speeds, amplitudes, 1x components */
            if (!sx) {
                rbs_plot_trace_free(&tr);
                return rbs_error_set(err, RBS_ENOMEM, "out of memory");
            }
            double *a = sx + n, *c = sx + 2 * n;
            for (size_t i = 0; i < n; i++) {
                sx[i] = m->speeds[i].speed;
                a[i] = m->speeds[i].amplitude[part ? 3 : 1];
                c[i] = m->speeds[i].comp1x[part];
            }
            rbs_series_style st = rbs_figkit_method_style(method), s1 = comp1x_style(method);
            rbs_plot_clip(&ax);
            rbs_plot_line(&ax, sx, c, n, 1, &s1);
            rbs_plot_line(&ax, sx, a, n, 1, &st);
            for (size_t i = phase; i < n; i += every) {
                rbs_plot_scatter(&ax, sx + i, c + i, 1, 1, &s1);
                rbs_plot_scatter(&ax, sx + i, a + i, 1, 1, &st);
            }
            rbs_plot_unclip(&ax);
            free(sx);
        }
        if (isfinite(lim) && lim < hi) {
            /* issue 23: the limit line and its label before the critical speeds' labels, which then avoid both */
            double s0, s1;
            rbs_figkit_speed_range(r, &s0, &s1);
            const double hx[2] = {s0, s1}, hy[2] = {lim, lim};
            const rbs_series_style rs = {RBS_FIGKIT_INK, 0.8, 1, RBS_MARK_NONE, 0, 0.0, 1.0};
            rbs_plot_line(&ax, hx, hy, 2, 1, &rs);
            char lab[64];
            snprintf(lab, sizeof lab, "limit %g %% of the clearance", 100.0 * lim);
            rbs_plot_axes_avoid(&ax, NULL, NULL, 0, 1); /* (the label sits on its own line) */
            st_tr = rbs_plot_label(&ax, rbs_plot_px(&ax, s0) + 3, rbs_plot_py(&ax, lim) - 1, lab, RBS_PLOT_TICK_PT, 0, 1,
                                   RBS_FIGKIT_INK, NULL, err);
            rbs_plot_axes_avoid(&ax, tr.x, tr.y, tr.n, 1);
            if (st_tr != RBS_OK) {
                rbs_plot_trace_free(&tr);
                return st_tr;
            }
        }
        for (int k = 0; k < rbs_figkit_nmethods(); k++) {
            const rbs_method_result *m = rbs_figkit_method(r, rbs_figkit_draw_id(k));
            if (!m)
                continue;
            double v = m->events[RBS_EV_CRITICAL].value;
            if (isfinite(v)) {
                char lab[64], sp[32];
                rbs_figkit_fmt_speed(sp, sizeof sp, v);
                snprintf(lab, sizeof lab, "critical %s rad/s", sp);
                st_tr = rbs_plot_vline(&ax, v, lab, rbs_figkit_method_color(rbs_figkit_draw_id(k)), 0,
                                       rbs_figkit_rank(rbs_figkit_draw_id(k)) == 0 ? 0.0 : 0.5, err);
                if (st_tr != RBS_OK) {
                    rbs_plot_trace_free(&tr);
                    return st_tr;
                }
            }
        }
        rbs_plot_axes_avoid(&ax, NULL, NULL, 0, 1);
        rbs_plot_trace_free(&tr);
        RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    }
    return rbs_plot_check(cv, "amplitude", err);
}

static int expand_map(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    char id[64], title[200];
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        const char *mn = rbs_method_name(rbs_figkit_report_id(k));
        const rbs_method_result *m = rbs_figkit_method(r, rbs_figkit_report_id(k));
        if (!m || !m->n_speeds || (name[11] == '-' && strcmp(name + 12, mn)))
            continue;
        snprintf(id, sizeof id, "bifurcation-%s", mn);
        snprintf(title, sizeof title, "Bifurcation maps, %s method", rbs_figkit_method_label(rbs_figkit_report_id(k)));
        RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_BIFURCATION, rbs_figkit_report_id(k), 0, 0, id, title, err));
    }
    return RBS_OK;
}

static int expand_amplitude(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                            rbs_error *err)
{
    (void)r;
    (void)name;
    return rbs_figkit_add(out, cap, n, RBS_FIG_AMPLITUDE, -1, 0, 0, "amplitude", "Amplitude against speed", err);
}

const rbs_figure_kind rbs_fig_bifurcation_map = {NULL, expand_map, NULL, 0.78, draw_map, 0.95};
const rbs_figure_kind rbs_fig_bifurcation_amplitude = {NULL, expand_amplitude, NULL, 0.80, draw_amplitude, 0.95};
