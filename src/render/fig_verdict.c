/* fig_verdict.c — design-review figures (rbs/fig_verdict.h): Bode plot and linearised coefficients.
 *
 * Method
 *   Bode: (a) the 1× amplitude of the disk |Y1|/C against speed — the linearised unbalance response per
 *   speed (results.json speeds[i].linear_response.y1, a line per method) and the nonlinear sweep's 1×
 *   component at period-1 speeds (component_1x.y1, markers); at every critical speed of
 *   methods.<m>.criteria.criticals the half-power points (0.707 × peak) joined by a bar labelled with the
 *   amplification factor AF = Nc/(N2 − N1) (a bound written as a bound), and the band the operating range
 *   must stay out of, [Nc/(1 + SM_above), Nc (1 + SM_below)] with the API 684 requirements of its AF
 *   (rbs_criteria_sm_required), shaded in the method's colour; (b) the phase lag of Y1 behind the
 *   unbalance force of the linearised response [deg]. (b) journal 2's |Y2|/c the same way (issue 23). The
 *   linearised curves are broken where that method's linearised rotor is unstable (max Re λ > 0: no steady
 *   response) and those ranges shaded grey and labelled (rbs_analysis_unstable_ranges).
 *   Coefficients: Muszynska's linearised seal coefficients at the static equilibrium (direct and
 *   cross-coupled stiffness K, k, damping C, c, added mass M, whirl-frequency ratio k/(CΩ)) and the
 *   bearing film coefficients of journal 2 against speed, both methods: direct kxx, kyy, cxx, cyy and
 *   cross-coupled kxy, kyx, cxy, cyx (issue 23: the cross-coupled film stiffness is what drives oil whirl).
 * References: API 684 (amplification factor, separation margin); Muszynska (1986) seal model;
 * doc/method.md §6.1 (method styles). */
#include "rbs/fig_verdict.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/criteria.h"
#include "rbs/figkit.h"
#include "rbs/plot.h"

/* One per-speed value of a method into a fresh array (NAN where absent); NULL when out of memory. */
static double *column(const rbs_method_result *m, double (*get)(const rbs_speed_result *s))
{
    double *v = malloc((m->n_speeds ? m->n_speeds : 1) * sizeof *v);
    if (v)
        for (size_t i = 0; i < m->n_speeds; i++)
            v[i] = get(&m->speeds[i]);
    return v;
}

static double g_speed(const rbs_speed_result *s) { return s->speed; }
static double g_amp(const rbs_speed_result *s) { return s->lin_amp[1]; }
static double g_phase(const rbs_speed_result *s) { return s->lin_phase[1] * 180.0 / M_PI; }
static double g_nl(const rbs_speed_result *s) { return s->motion == RBS_MOTION_PERIOD1 ? s->comp1x[0] : NAN; }
static double g_amp2(const rbs_speed_result *s) { return s->lin_amp[3]; }
static double g_nl2(const rbs_speed_result *s) { return s->motion == RBS_MOTION_PERIOD1 ? s->comp1x[1] : NAN; }
static double g_K(const rbs_speed_result *s) { return s->lin_seal[0] * 1e-6; }
static double g_k(const rbs_speed_result *s) { return s->lin_seal[1] * 1e-6; }
static double g_C(const rbs_speed_result *s) { return s->lin_seal[2] * 1e-3; }
static double g_c(const rbs_speed_result *s) { return s->lin_seal[3] * 1e-3; }
static double g_M(const rbs_speed_result *s) { return s->lin_seal[4]; }
static double g_wfr(const rbs_speed_result *s) { return s->lin_seal[5]; }
static double g_kxx(const rbs_speed_result *s) { return s->lin_brg2_k[0] * 1e-6; }
static double g_kyy(const rbs_speed_result *s) { return s->lin_brg2_k[3] * 1e-6; }
static double g_cxx(const rbs_speed_result *s) { return s->lin_brg2_c[0] * 1e-3; }
static double g_cyy(const rbs_speed_result *s) { return s->lin_brg2_c[3] * 1e-3; }
static double g_kxy(const rbs_speed_result *s) { return s->lin_brg2_k[1] * 1e-6; }
static double g_kyx(const rbs_speed_result *s) { return s->lin_brg2_k[2] * 1e-6; }
static double g_cxy(const rbs_speed_result *s) { return s->lin_brg2_c[1] * 1e-3; }
static double g_cyx(const rbs_speed_result *s) { return s->lin_brg2_c[2] * 1e-3; }

typedef double (*getter)(const rbs_speed_result *s);

/* Range of the finite values of up to 2 getters over both methods. */
static void value_range(const rbs_results *r, const getter *g, int ng, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        for (size_t i = 0; m && i < m->n_speeds; i++)
            for (int j = 0; j < ng; j++) {
                double v = g[j](&m->speeds[i]);
                if (isfinite(v)) {
                    *lo = fmin(*lo, v);
                    *hi = fmax(*hi, v);
                }
            }
    }
    if (!(*hi >= *lo)) {
        *lo = 0;
        *hi = 1;
    }
    if (*hi == *lo) {
        double d = fabs(*hi) > 0 ? 0.1 * fabs(*hi) : 1;
        *lo -= d;
        *hi += d;
    }
}

/* Lines of the getters for both methods (traditional first); the second getter with triangles. unstable_gap:
 * the line is broken at the speeds where that method's linearised rotor is unstable (max Re λ > 0: no steady
 * linear response there; issue 23). */
static int curves(rbs_axes *ax, const rbs_results *r, const getter *g, int ng, int unstable_gap, rbs_error *err)
{
    rbs_plot_clip(ax);
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->n_speeds)
            continue;
        double *sx = column(m, g_speed);
        for (int j = 0; j < ng && sx; j++) {
            double *v = column(m, g[j]);
            if (!v) {
                free(sx);
                rbs_plot_unclip(ax);
                return rbs_error_set(err, RBS_ENOMEM, "out of memory");
            }
            if (unstable_gap && m->modes)
                for (size_t i = 0; i < m->n_speeds; i++)
                    if (isfinite(m->modes[i].max_re) && m->modes[i].max_re > 0)
                        v[i] = NAN;
            rbs_series_style st = rbs_figkit_method_style(method);
            st.marker = RBS_MARK_NONE;
            if (j == 1) {
                st.line_width = 0.7;
                st.marker = RBS_MARK_TRIANGLE;
                st.marker_size = 2.6;
            }
            rbs_plot_line(ax, sx, v, m->n_speeds, 1, &st);
            if (j == 1) {
                /* markers thinned to about 25 per curve */
                size_t step = m->n_speeds / 25 + 1;
                for (size_t i = 0; i < m->n_speeds; i += step)
                    rbs_plot_scatter(ax, &sx[i], &v[i], 1, 1, &st);
            }
            free(v);
        }
        if (!sx) {
            rbs_plot_unclip(ax);
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        }
        free(sx);
    }
    rbs_plot_unclip(ax);
    return RBS_OK;
}

/* The legend of a whole figure as a row above its panels: the methods' lines (and with markers, the
 * nonlinear sweep's markers) and, for the coefficients, which of a panel's two coefficients is which;
 * outside the plots, so it covers no data; *y and *h are moved below it. */
static int figure_legend(rbs_canvas *cv, double x, double *y, double w, double *h, int bode, rbs_error *err)
{
    const char *labels[4];
    rbs_series_style ls[4];
    int pair[2]; /* the pair the report compares: VP, traditional */
    rbs_method_pair_ids(0, pair);
    char tl[4][64];
    ls[0] = rbs_figkit_method_style(pair[0]);
    ls[1] = rbs_figkit_method_style(pair[1]);
    ls[0].marker = ls[1].marker = RBS_MARK_NONE;
    if (bode) {
        for (int i = 0; i < 2; i++) {
            snprintf(tl[i], sizeof tl[i], "%s linearised", rbs_figkit_method_label(pair[i]));
            snprintf(tl[2 + i], sizeof tl[2 + i], "%s nonlinear 1×", rbs_figkit_method_label(pair[i]));
            labels[i] = tl[i];
            labels[2 + i] = tl[2 + i];
        }
        ls[2] = rbs_figkit_method_style(pair[0]);
        ls[3] = rbs_figkit_method_style(pair[1]);
        ls[2].line_width = ls[3].line_width = 0;
    } else {
        labels[0] = rbs_figkit_method_label(pair[0]);
        labels[1] = rbs_figkit_method_label(pair[1]);
        labels[2] = "first coefficient named";
        labels[3] = "second (triangles)";
        ls[2] = (rbs_series_style){RBS_FIGKIT_INK, 1.0, 0, RBS_MARK_NONE, 0, 0, 1.0};
        ls[3] = (rbs_series_style){RBS_FIGKIT_INK, 0.7, 0, RBS_MARK_TRIANGLE, 1, 2.6, 1.0};
    }
    return rbs_figkit_legend_top(cv, x, y, w, h, labels, ls, 4, err);
}

/* ---- Bode ---- */

/* The speed ranges where each method's linearised rotor is unstable (rbs_analysis_unstable_ranges), shaded
 * grey; labels (labels = 1) "unstable (VP)" in the method's colour at the top of each range, the methods
 * one above the other. */
static int unstable_bands(rbs_axes *ax, const rbs_results *r, int labels, rbs_error *err)
{
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        const int method = rbs_figkit_report_id(k); /* report order: VP first */
        const rbs_method_result *m = rbs_figkit_method(r, method);
        double lo[8], hi[8];
        size_t n = m ? rbs_analysis_unstable_ranges(m, lo, hi, 8) : 0;
        if (n > 8)
            n = 8;
        for (size_t i = 0; i < n; i++) {
            rbs_figkit_band(ax, lo[i], hi[i], (rbs_rgb){0.35, 0.35, 0.35}, 0.16);
            const double px0 = rbs_plot_px(ax, fmax(lo[i], ax->x.min)), px1 = rbs_plot_px(ax, fmin(hi[i], ax->x.max));
            if (!labels || px1 - px0 < 2)
                continue;
            char lab[64];
            snprintf(lab, sizeof lab, "unstable (%s)", rbs_figkit_method_label(method));
            double tw, th;
            RBS_FIGKIT_TRY(rbs_plot_text_size(ax->cv, lab, RBS_PLOT_TICK_PT - 1, &tw, &th, err));
            /* inside the range when it fits, else right-aligned to its start */
            const int inside = px1 - px0 >= tw + 4;
            const double tx = inside ? px0 + 2 : px0 - 2;
            RBS_FIGKIT_TRY(rbs_plot_label(ax, tx, ax->plot.y + 2 + k * (th + 1), lab, RBS_PLOT_TICK_PT - 1,
                                          inside ? 0 : 1, 0, rbs_figkit_method_color(method), NULL, err));
        }
    }
    return RBS_OK;
}

static int bode_amplitude(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                          int journal, rbs_error *err)
{
    double slo, shi;
    rbs_figkit_speed_range(r, &slo, &shi);
    getter ga[2] = {journal ? g_amp2 : g_amp, journal ? g_nl2 : g_nl};
    double lo, hi;
    value_range(r, ga, 2, &lo, &hi);
    lo = 0;
    hi *= 1.15;
    rbs_plot_nice_range(&lo, &hi);
    lo = 0;
    double C = rbs_figkit_param(r, journal ? "bearing" : "seal", "clearance");
    char ylab[160];
    if (isfinite(C) && w >= RBS_FIGURE_NARROW_PT) /* in a column the panels are too low for it (the caption has it) */
        snprintf(ylab, sizeof ylab, journal ? "|Y<sub>2</sub>|/c [−]  (1 = c = %.0f µm)" : "|Y<sub>1</sub>|/C [−]  (1 = C = %.0f µm)",
                 C * 1e6);
    else
        snprintf(ylab, sizeof ylab, journal ? "|Y<sub>2</sub>|/c [−]" : "|Y<sub>1</sub>|/C [−]");
    rbs_axes ax;
    const char *title = journal ? (w < RBS_FIGURE_NARROW_PT ? "(b) 1× amplitude of journal 2"
                                                            : "(b) 1× amplitude of journal 2 (bearing 2): linearised response (lines), "
                                                              "nonlinear sweep (markers)")
                                : (w < RBS_FIGURE_NARROW_PT ? "(a) 1× amplitude of the disk"
                                                            : "(a) 1× amplitude of the disk: linearised response (lines), nonlinear sweep (markers)");
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, (rbs_box){x, y, w, h}, r, lo, hi, ylab, title, err));
    RBS_FIGKIT_TRY(unstable_bands(&ax, r, 1, err));
    /* separation-margin bands around each critical (API 684 requirement of its AF) */
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->criteria.given || journal)
            continue;
        for (size_t i = 0; i < m->criteria.n_criticals; i++) {
            const rbs_critical *k0 = &m->criteria.criticals[i];
            if (m->criteria.source[i] != RBS_SOURCE_LINEAR || !isfinite(k0->speed))
                continue;
            double below = rbs_criteria_sm_required(k0->af, 0, &r->criteria),
                   above = rbs_criteria_sm_required(k0->af, 1, &r->criteria);
            if (m->criteria.margins[i].critically_damped)
                continue;
            rbs_figkit_band(&ax, k0->speed / (1 + above), k0->speed * (1 + below), rbs_figkit_method_color(method), 0.13);
        }
    }
    RBS_FIGKIT_TRY(curves(&ax, r, ga, 1, 1, err));
    /* nonlinear 1× component: markers only */
    rbs_plot_clip(&ax);
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m)
            continue;
        rbs_series_style st = rbs_figkit_method_style(method);
        st.line_width = 0;
        st.marker_size = 2.6;
        size_t step = m->n_speeds / 60 + 1;
        for (size_t i = 0; i < m->n_speeds; i += step) {
            /* the panel's own station: the disk's 1× in (a), journal 2's in (b) (issue 23: (b) drew the disk's
               |Y1|/C, which sat above journal 2's |Y2|/c curve) */
            double sp = m->speeds[i].speed, v = ga[1](&m->speeds[i]);
            if (isfinite(v))
                rbs_plot_scatter(&ax, &sp, &v, 1, 1, &st);
        }
    }
    rbs_plot_unclip(&ax);
    /* half-power points and AF of the linear criticals */
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->criteria.given || journal)
            continue;
        int n_lab = 0;
        for (size_t i = 0; i < m->criteria.n_criticals; i++) {
            const rbs_critical *c0 = &m->criteria.criticals[i];
            if (m->criteria.source[i] != RBS_SOURCE_LINEAR || !isfinite(c0->amp))
                continue;
            double yh = c0->amp / sqrt(2.0);
            rbs_series_style st = rbs_figkit_method_style(method);
            st.marker = RBS_MARK_NONE;
            st.dashed = 0;
            st.line_width = 0.8;
            double xs[2] = {c0->n1, c0->n2}, ys[2] = {yh, yh};
            if (isfinite(xs[0]) && isfinite(xs[1]))
                rbs_plot_line(&ax, xs, ys, 2, 1, &st);
            rbs_series_style mk = st;
            mk.marker = RBS_MARK_CIRCLE;
            mk.filled = 0;
            mk.marker_size = 3.0;
            for (int e = 0; e < 2; e++)
                if (isfinite(xs[e]))
                    rbs_plot_scatter(&ax, &xs[e], &ys[e], 1, 1, &mk);
            char lab[96], a[32];
            if (isfinite(c0->af))
                rbs_plot_format(a, sizeof a, c0->af, 2);
            snprintf(lab, sizeof lab, "%s: N<sub>c</sub> %.0f, AF %s%s", rbs_figkit_method_label(method), c0->speed,
                     c0->af_bound ? "≤ " : "", isfinite(c0->af) ? a : "—");
            double px = rbs_plot_px(&ax, c0->speed), py = rbs_plot_py(&ax, c0->amp);
            if (px > ax.plot.x && px < ax.plot.x + ax.plot.w) {
                /* beside the peak, VP above and traditional below it, moved clear of labels placed before */
                double tw = 0, th = 0;
                RBS_FIGKIT_TRY(rbs_plot_text_size(cv, lab, RBS_PLOT_TICK_PT, &tw, &th, err));
                int left = px + 6 + tw > ax.plot.x + ax.plot.w - 4;
                double dy = rbs_figkit_rank(method) == 0 ? -4 - 10.0 * n_lab : 10 + 10.0 * n_lab;
                RBS_FIGKIT_TRY(rbs_plot_label(&ax, left ? px - 6 : px + 6, py + dy, lab, RBS_PLOT_TICK_PT, left ? 1 : 0,
                                              0.5, rbs_figkit_method_color(method), NULL, err));
            }
            n_lab++;
        }
    }
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    return RBS_OK;
}

static int bode_phase(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, rbs_error *err)
{
    double slo, shi;
    rbs_figkit_speed_range(r, &slo, &shi);
    getter gp[1] = {g_phase};
    double lo, hi;
    value_range(r, gp, 1, &lo, &hi);
    lo = fmin(lo, 0);
    hi = fmax(hi, 180);
    rbs_plot_nice_range(&lo, &hi);
    rbs_axes ax;
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, (rbs_box){x, y, w, h}, r, lo, hi, "phase lag [°]",
                         w < RBS_FIGURE_NARROW_PT ? "(c) phase lag of Y<sub>1</sub>"
                                 : "(c) phase lag of Y<sub>1</sub> behind the unbalance force (linearised response)", err));
    RBS_FIGKIT_TRY(unstable_bands(&ax, r, 0, err));
    RBS_FIGKIT_TRY(curves(&ax, r, gp, 1, 1, err));
    /* 90° line: the phase at an undamped resonance */
    {
        double xs[2] = {slo, shi}, ys[2] = {90, 90};
        rbs_series_style st = {RBS_FIGKIT_MUTED, 0.5, 1, RBS_MARK_NONE, 0, 0, 1};
        rbs_plot_line(&ax, xs, ys, 2, 1, &st);
    }
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    return RBS_OK;
}

static int draw_bode(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                     rbs_error *err)
{
    (void)f;
    rbs_figkit_white(cv, x, y, w, h);
    RBS_FIGKIT_TRY(figure_legend(cv, x, &y, w, &h, 1, err));
    const double top = h * 0.40, mid = h * 0.31;
    RBS_FIGKIT_TRY(bode_amplitude(cv, x, y, w, top, r, 0, err));
    RBS_FIGKIT_TRY(bode_amplitude(cv, x, y + top, w, mid, r, 1, err));
    RBS_FIGKIT_TRY(bode_phase(cv, x, y + top + mid, w, h - top - mid, r, err));
    return rbs_plot_check(cv, "bode", err);
}

/* 1 when some method has a finite value of g at some speed. */
static int has_values(const rbs_results *r, getter g)
{
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        for (size_t i = 0; m && i < m->n_speeds; i++)
            if (isfinite(g(&m->speeds[i])))
                return 1;
    }
    return 0;
}

static int expand_bode(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    (void)name;
    if (!has_values(r, g_amp))
        return RBS_OK;
    return rbs_figkit_add(out, cap, n, RBS_FIG_BODE, -1, 0, 0, "bode", "Bode plot of the 1× unbalance response", err);
}

/* ---- coefficients ---- */

/* issue 23: the lines of curves() (unstable_gap 0) as points labels avoid (rbs_plot_trace). */
static int curves_trace(rbs_plot_trace *tr, const rbs_axes *ax, const rbs_results *r, const getter *g, int ng,
                        rbs_error *err)
{
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
        if (!m || !m->n_speeds)
            continue;
        double *sx = column(m, g_speed);
        for (int j = 0; j < ng && sx; j++) {
            double *v = column(m, g[j]);
            int st = v ? rbs_plot_trace_add(tr, ax, sx, v, m->n_speeds, 1, 1.0, err)
                       : rbs_error_set(err, RBS_ENOMEM, "out of memory");
            free(v);
            if (st != RBS_OK) {
                free(sx);
                return st;
            }
        }
        if (!sx)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        free(sx);
    }
    return RBS_OK;
}

typedef struct coef_panel {
    const char *title, *short_title, *ylabel;
    getter g[2];
} coef_panel;

#define COEF_PANELS 8
static const coef_panel PANELS[COEF_PANELS] = {
    {"(a) seal stiffness: direct K, cross-coupled k", "(a) seal K, k", "[MN/m]", {g_K, g_k}},
    {"(b) seal damping: direct C, cross-coupled c", "(b) seal C, c", "[kN s/m]", {g_C, g_c}},
    {"(c) seal added mass M", "(c) seal M", "M [kg]", {g_M, NULL}},
    {"(d) whirl-frequency ratio k/(CΩ)", "(d) k/(CΩ)", "k/(CΩ) [−]", {g_wfr, NULL}},
    {"(e) bearing 2 film stiffness k<sub>xx</sub>, k<sub>yy</sub>", "(e) bearing k<sub>xx</sub>, k<sub>yy</sub>",
     "[MN/m]", {g_kxx, g_kyy}},
    {"(f) bearing 2 film damping c<sub>xx</sub>, c<sub>yy</sub>", "(f) bearing c<sub>xx</sub>, c<sub>yy</sub>",
     "[kN s/m]", {g_cxx, g_cyy}},
    {"(g) bearing 2 cross-coupled stiffness k<sub>xy</sub>, k<sub>yx</sub>",
     "(g) bearing k<sub>xy</sub>, k<sub>yx</sub>", "[MN/m]", {g_kxy, g_kyx}},
    {"(h) bearing 2 cross-coupled damping c<sub>xy</sub>, c<sub>yx</sub>",
     "(h) bearing c<sub>xy</sub>, c<sub>yx</sub>", "[kN s/m]", {g_cxy, g_cyx}},
};

static int draw_coefficients(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                             const rbs_figure *f, rbs_error *err)
{
    (void)f;
    rbs_figkit_white(cv, x, y, w, h);
    RBS_FIGKIT_TRY(figure_legend(cv, x, &y, w, &h, 0, err));
    const int rows = COEF_PANELS / 2;
    for (int p = 0; p < COEF_PANELS; p++) {
        const coef_panel *P = &PANELS[p];
        int ng = P->g[1] ? 2 : 1;
        double lo, hi;
        value_range(r, P->g, ng, &lo, &hi);
        double pad = 0.06 * (hi - lo);
        lo -= pad;
        hi += pad;
        rbs_plot_nice_range(&lo, &hi);
        rbs_axes ax;
        int col = p % 2, row = p / 2;
        RBS_FIGKIT_TRY(rbs_figkit_speed_axes_band(&ax, cv, (rbs_box){x + col * w / 2, y + row * h / rows, w / 2, h / rows}, r, lo, hi, P->ylabel, w < RBS_FIGURE_NARROW_PT ? P->short_title : P->title, err));
        /* issue 23: the trip label clear of the curves (their segments, not only their vertices) */
        rbs_plot_trace tr = {NULL, NULL, 0, 0};
        int st = curves_trace(&tr, &ax, r, P->g, ng, err);
        rbs_plot_axes_avoid(&ax, tr.x, tr.y, tr.n, 1);
        ax.labels_off_curves = 1;
        if (st == RBS_OK)
            st = rbs_figkit_trip_line(&ax, r, err);
        rbs_plot_axes_avoid(&ax, NULL, NULL, 0, 1);
        rbs_plot_trace_free(&tr);
        RBS_FIGKIT_TRY(st);
        RBS_FIGKIT_TRY(curves(&ax, r, P->g, ng, 0, err));
        RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    }
    return rbs_plot_check(cv, "coefficients", err);
}

static int expand_coefficients(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                               rbs_error *err)
{
    (void)name;
    if (!has_values(r, g_K))
        return RBS_OK;
    return rbs_figkit_add(out, cap, n, RBS_FIG_COEFFICIENTS, -1, 0, 0, "coefficients",
                          "Linearised seal and bearing coefficients", err);
}

const rbs_figure_kind rbs_fig_verdict_bode = {NULL, expand_bode, NULL, 1.05, draw_bode, 1.0};
const rbs_figure_kind rbs_fig_verdict_coefficients = {NULL, expand_coefficients, NULL, 1.2,
                                                      draw_coefficients, 1.6};
