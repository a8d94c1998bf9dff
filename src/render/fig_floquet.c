/* fig_floquet.c — the Floquet figure (rbs/fig_floquet.h).
 *
 * Method: (a) the largest modulus max |mu| of the Floquet multipliers (eigenvalues of the monodromy
 * matrix of the continued period-1 orbit, rbs_periodic_sweep) against speed for both methods in their
 * fixed styles, the unit line |mu| = 1, and each located crossing (max |mu| = 1 solved between grid
 * speeds) as a ring on the unit line with a vertical line labelled with its speed to 0.01 rad/s and its
 * type; (b, c) per method, the 12 multipliers of the first grid speed above the located loss in the
 * complex plane with the unit circle (equal aspect), the located critical pair marked on the circle.
 * References: Floquet theory of periodic orbits (e.g. Nayfeh & Balachandran, Applied Nonlinear Dynamics,
 * ch. 7); doc/method.md §6.1 (method styles). */
#include "rbs/fig_floquet.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/plot.h"

const char *rbs_fig_floquet_type_words(int type)
{
    switch (type) {
    case RBS_BIF_NEIMARK_SACKER: return "Neimark–Sacker";
    case RBS_BIF_PERIOD_DOUBLING: return "period-doubling";
    case RBS_BIF_FOLD: return "fold";
    default: return "none";
    }
}

static const char *type_short(int type)
{
    switch (type) {
    case RBS_BIF_NEIMARK_SACKER: return "NS";
    case RBS_BIF_PERIOD_DOUBLING: return "PD";
    case RBS_BIF_FOLD: return "fold";
    default: return "?";
    }
}

static int has_floquet(const rbs_method_result *m)
{
    if (!m || !m->floquet.computed)
        return 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (m->speeds[i].floquet_status == RBS_FLOQ_OK)
            return 1;
    return 0;
}

/* Index of the speed whose multipliers the panel shows: the first grid speed with an orbit above the
 * located loss; without a loss, the speed with the largest max |mu|. n_speeds when there is none. */
static size_t panel_speed(const rbs_method_result *m)
{
    double v = m->floquet.ev.value;
    size_t best = m->n_speeds;
    for (size_t i = 0; i < m->n_speeds; i++) {
        const rbs_speed_result *s = &m->speeds[i];
        if (s->floquet_status != RBS_FLOQ_OK || !isfinite(s->floquet_max_abs))
            continue;
        if (isfinite(v)) {
            if (s->speed > v)
                return i;
        } else if (best == m->n_speeds || s->floquet_max_abs > m->speeds[best].floquet_max_abs)
            best = i;
    }
    return best;
}

/* The max |mu| of method m as (speed, value) in sx[0..n), sx[n..2n) (NAN where no orbit); NULL when out of memory. */
static double *max_abs_curve(const rbs_method_result *m)
{
    const size_t n = m->n_speeds;
    double *sx = malloc((2 * n + 1) * sizeof *sx);
    for (size_t i = 0; sx && i < n; i++) {
        sx[i] = m->speeds[i].speed;
        sx[n + i] = m->speeds[i].floquet_status == RBS_FLOQ_OK ? m->speeds[i].floquet_max_abs : NAN;
    }
    return sx;
}

static int panel_main(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                      const rbs_results *base, rbs_error *err)
{
    double slo, shi;
    rbs_figkit_speed_range(r, &slo, &shi);
    double hi = 1.05;
    for (int k = 0; k < 4; k++) { /* the current results, then the baseline's (issue 23; NULL: none) */
        const rbs_method_result *m = k < 2 ? rbs_figkit_method(r, k) : base ? rbs_figkit_method(base, k - 2) : NULL;
        if (!has_floquet(m))
            continue;
        for (size_t i = 0; i < m->n_speeds; i++)
            if (m->speeds[i].floquet_status == RBS_FLOQ_OK && isfinite(m->speeds[i].floquet_max_abs))
                hi = fmax(hi, m->speeds[i].floquet_max_abs);
    }
    double lo = 0;
    hi *= 1.05;
    rbs_plot_nice_range(&lo, &hi);
    lo = 0;
    rbs_axes ax;
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, (rbs_box){x, y, w, h}, r, lo, hi, "max |μ|",
                         w < RBS_FIGURE_NARROW_PT ? "(a) largest Floquet multiplier"
                                 : "(a) largest Floquet multiplier of the continued period-1 orbit", err));
    rbs_plot_clip(&ax);
    {
        double ux[2] = {slo, shi}, uy[2] = {1.0, 1.0};
        rbs_series_style u = {RBS_FIGKIT_INK, 0.8, 0, RBS_MARK_NONE, 0, 0, 1.0};
        rbs_plot_line(&ax, ux, uy, 2, 1, &u);
    }
    for (int k = 0; base && k < rbs_figkit_nmethods(); k++) { /* issue 23: the baseline's max |mu| grey dashed, under the current */
        const rbs_method_result *m = rbs_figkit_method(base, rbs_figkit_draw_id(k));
        if (!has_floquet(m))
            continue;
        double *sx = max_abs_curve(m);
        if (!sx) {
            rbs_plot_unclip(&ax);
            return rbs_error_set(err, RBS_ENOMEM, "Floquet figure: out of memory for the baseline");
        }
        rbs_plot_line(&ax, sx, sx + m->n_speeds, m->n_speeds, 1, &RBS_FIGKIT_BASELINE);
        free(sx);
    }
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* traditional first, VP on top */
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!has_floquet(m))
            continue;
        size_t n = m->n_speeds;
        double *sx = malloc(2 * n * sizeof *sx);
        if (!sx) {
            rbs_plot_unclip(&ax);
            return rbs_error_set(err, RBS_ENOMEM, "Floquet figure: out of memory for %zu speeds", n);
        }
        for (size_t i = 0; i < n; i++) {
            int okk = m->speeds[i].floquet_status == RBS_FLOQ_OK;
            sx[i] = m->speeds[i].speed;
            sx[n + i] = okk ? m->speeds[i].floquet_max_abs : NAN;
        }
        rbs_series_style st = rbs_figkit_method_style(method);
        rbs_plot_line(&ax, sx, sx + n, n, 1, &st);
        size_t every = n > 36 ? (n + 35) / 36 : 1, phase = rbs_figkit_rank(method) == 0 ? 0 : every / 2;
        for (size_t i = phase; i < n; i += every)
            rbs_plot_scatter(&ax, sx + i, sx + n + i, 1, 1, &st);
        free(sx);
        /* the located crossings: a large ring on the unit line */
        rbs_series_style ring = rbs_figkit_method_style(method);
        ring.marker = RBS_MARK_CIRCLE;
        ring.filled = -1;
        ring.marker_size = 7.0;
        for (size_t c = 0; c < m->floquet.n_crossings && c < RBS_FLOQ_MAX_CROSSINGS; c++) {
            double sp = m->floquet.crossings[c].speed, one = 1.0;
            rbs_plot_scatter(&ax, &sp, &one, 1, 1, &ring);
        }
    }
    rbs_plot_unclip(&ax);
    RBS_FIGKIT_TRY(rbs_plot_text(cv, rbs_plot_px(&ax, slo) + 3, rbs_plot_py(&ax, 1.0) - 1, "|μ| = 1",
                                 RBS_PLOT_TICK_PT, 0, 1, 0, RBS_FIGKIT_INK, NULL, err));
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!has_floquet(m))
            continue;
        for (size_t c = 0; c < m->floquet.n_crossings && c < RBS_FLOQ_MAX_CROSSINGS; c++) {
            const rbs_floquet_crossing *X = &m->floquet.crossings[c];
            char lab[96];
            snprintf(lab, sizeof lab, "%s %s %.2f%s", rbs_figkit_method_label(method), type_short(X->type), X->speed,
                     X->direction < 0 ? " (regain)" : "");
            RBS_FIGKIT_TRY(rbs_plot_vline(&ax, X->speed, lab, rbs_figkit_method_color(method), X->direction < 0,
                                          rbs_figkit_rank(method) == 0 ? 0.0 : 0.5, err));
        }
    }
    return rbs_plot_axes_frame(&ax, err);
}

static int panel_plane(rbs_canvas *cv, double x, double y, double w, double h, const rbs_method_result *m, int method,
                       const char *letter, rbs_error *err)
{
    size_t i = panel_speed(m);
    const rbs_speed_result *s = i < m->n_speeds ? &m->speeds[i] : NULL;
    double R = 1.2;
    if (s)
        for (int j = 0; j < 12; j++)
            R = fmax(R, 1.1 * hypot(s->floquet_mu_re[j], s->floquet_mu_im[j]));
    if (!isfinite(R))
        R = 1.2;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, x, y, w, h);
    ax.equal_aspect = 1;
    double lo = -R, hi = R;
    rbs_plot_nice_range(&lo, &hi);
    rbs_plot_axes_range(&ax, lo, hi, lo, hi);
    char title[200], sp[32];
    rbs_figkit_fmt_speed(sp, sizeof sp, s ? s->speed : NAN);
    if (s && isfinite(m->floquet.ev.value))
        snprintf(title, sizeof title, "(%s) %s, %s%s", letter, w < 200 ? rbs_method_info_of(method)->short_title : rbs_figkit_method_label(method), sp, w < 200 ? "" : " rad/s");
    else if (s)
        snprintf(title, sizeof title, "(%s) %s, %s rad/s (no loss)", letter, rbs_figkit_method_label(method), sp);
    else
        snprintf(title, sizeof title, "(%s) %s: no orbit", letter, rbs_figkit_method_label(method));
    rbs_plot_axes_labels(&ax, "Re μ", "Im μ", title);
    RBS_FIGKIT_TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    rbs_plot_clip(&ax);
    {
        double cx[97], cy[97];
        for (int j = 0; j <= 96; j++) {
            cx[j] = cos(2 * M_PI * j / 96);
            cy[j] = sin(2 * M_PI * j / 96);
        }
        rbs_series_style u = {RBS_FIGKIT_INK, 0.7, 0, RBS_MARK_NONE, 0, 0, 1.0};
        rbs_plot_line(&ax, cx, cy, 97, 1, &u);
    }
    if (isfinite(m->floquet.ev.value)) { /* the critical pair where it crosses the circle */
        double px[2] = {m->floquet.mu_re, m->floquet.mu_re}, py[2] = {m->floquet.mu_im, -m->floquet.mu_im};
        rbs_series_style c = {RBS_FIGKIT_MUTED, 0, 0, RBS_MARK_CIRCLE, -1, 7.0, 1.0};
        rbs_plot_scatter(&ax, px, py, 2, 1, &c);
    }
    if (s) {
        rbs_series_style st = rbs_figkit_method_style(method);
        st.line_width = 0;
        rbs_plot_scatter(&ax, s->floquet_mu_re, s->floquet_mu_im, 12, 1, &st);
    }
    rbs_plot_unclip(&ax);
    return rbs_plot_axes_frame(&ax, err);
}

static int draw(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                rbs_error *err)
{
    rbs_figkit_white(cv, x, y, w, h);
    const char *labels[5];
    rbs_series_style styles[5];
    size_t nl = 0;
    for (int k = rbs_figkit_nmethods() - 1; k >= 0; k--) {
        int method = rbs_figkit_draw_id(k);
        if (!has_floquet(rbs_figkit_method(r, method)))
            continue;
        labels[nl] = rbs_figkit_method_label(method);
        styles[nl++] = rbs_figkit_method_style(method);
    }
    labels[nl] = "|μ| = 1";
    styles[nl++] = (rbs_series_style){RBS_FIGKIT_INK, 0.8, 0, RBS_MARK_NONE, 0, 0, 1.0};
    labels[nl] = "located max |μ| = 1";
    styles[nl++] = (rbs_series_style){RBS_FIGKIT_INK, 0, 0, RBS_MARK_CIRCLE, -1, 7.0, 1.0};
    if (f->overlay) { /* issue 23 */
        labels[nl] = "baseline max |μ|";
        styles[nl++] = RBS_FIGKIT_BASELINE;
    }
    RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, x, &y, w, &h, labels, styles, nl, err));
    int wide = w >= RBS_FIGURE_NARROW_PT;
    double mw = wide ? 0.62 * w : w, mh = wide ? h : 0.52 * h;
    RBS_FIGKIT_TRY(panel_main(cv, x, y, mw, mh, r, f->overlay, err));
    static const char *const LETTER[2] = {"b", "c"};
    int np = 0;
    for (int k = rbs_figkit_nmethods() - 1; k >= 0; k--) { /* VP first */
        int method = rbs_figkit_draw_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!has_floquet(m))
            continue;
        double px = wide ? x + mw : x + np * w / 2, py = wide ? y + np * h / 2 : y + mh;
        double pw = wide ? w - mw : w / 2, ph = wide ? h / 2 : h - mh;
        RBS_FIGKIT_TRY(panel_plane(cv, px, py, pw, ph, m, method, LETTER[np], err));
        np++;
    }
    return rbs_plot_check(cv, "Floquet figure", err);
}

static int expand(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    (void)name;
    int any = 0;
    for (size_t k = 0; k < r->n_methods; k++)
        any |= has_floquet(r->methods[k].present ? &r->methods[k] : NULL);
    if (!any)
        return RBS_OK; /* no Floquet analysis in these results: no figure */
    return rbs_figkit_add(out, cap, n, RBS_FIG_FLOQUET, -1, 0, 0, "floquet",
                          "Floquet multipliers: loss of synchronous stability", err);
}

const rbs_figure_kind rbs_fig_floquet = {NULL, expand, NULL, 0.62, draw, 1.05};
