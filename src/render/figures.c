/* figures.c — the report's figures (SPEC §6, PLOTS.md), drawn from results.json data with the plotting
 * layer of plot.c: bifurcation maps (paper Figs 10-11), amplitude against speed, FFT cascades (Figs 12-13)
 * with a heat-map companion, characteristic-speed panels (Figs 14-16), RBF response surfaces (Fig 8),
 * Campbell / stability diagram and the event table.
 *
 * Method: every figure splits its region into panels, each an rbs_axes laid out by plot.c (so no label
 * overlaps or leaves the region), draws its data and frames it last. Colours and markers come from
 * rbs_plot_method_style only: VP solid dark blue / filled, traditional dashed orange / open. Event speeds
 * are thin vertical lines in the method's colour labelled "critical", "bifurcation", "oil whirl".
 * The RBF surfaces are rebuilt here from the samples stored in the results with rbs_rbf_new (core is
 * called from the render layer: data flows down) and evaluated on a 121 × 101 grid.
 *
 * References: the paper (Machines 2022, 10, 1238) Figs 8, 10-16; API 684 (Bode / Campbell practice);
 * Bently Nevada orbit and cascade conventions as summarised in PLOTS.md. */
#include "rbs/figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/model.h"
#include "rbs/plot.h"
#include "rbs/rbf.h"
#include "rbs/sim.h"

static const rbs_rgb INK = {0.13, 0.13, 0.13};
static const rbs_rgb MUTED = {0.45, 0.45, 0.45};

#define TRY(x)                                                                                                    \
    do {                                                                                                          \
        int st_ = (x);                                                                                            \
        if (st_ != RBS_OK)                                                                                        \
            return st_;                                                                                           \
    } while (0)

/* ------------------------------------------------------------------------------------------------ */
/* helpers                                                                                          */

const char *rbs_figures_method_label(int method)
{
    return method == RBS_METHOD_VP ? "VP" : "traditional";
}

const char *rbs_figures_mode_text(const char *mode)
{
    if (!strcmp(mode, "continuation"))
        return "run-up (continuation: each speed starts from the previous speed's last state)";
    if (!strcmp(mode, "coastdown"))
        return "coast-down (from the top speed down, each speed from the previous one's last state)";
    if (!strcmp(mode, "independent"))
        return "independent (each speed from its own static equilibrium)";
    return mode;
}

double rbs_figures_param(const rbs_results *r, const char *section, const char *key)
{
    for (size_t i = 0; i < r->n_params; i++)
        if (!strcmp(r->params[i].section, section) && !strcmp(r->params[i].key, key) && !r->params[i].text[0])
            return r->params[i].value;
    return NAN;
}

double rbs_figures_paper_value(int event, int method)
{
    /* Table 2 of the paper [rad/s]: first critical speed, bifurcation point, oil-film instability */
    static const double VP[3] = {300, 880, 1400}, TR[3] = {300, 710, 1360};
    if (event < 0 || event > RBS_EV_OIL_WHIRL)
        return NAN;
    return method == RBS_METHOD_VP ? VP[event] : TR[event];
}

static const rbs_method_result *meth(const rbs_results *r, int method)
{
    if (method < 0 || method >= RBS_NMETHODS || !r->methods[method].present)
        return NULL;
    return &r->methods[method];
}

/* the two methods in drawing order: traditional first so VP (the subject) is on top */
static const int DRAW_ORDER[2] = {RBS_METHOD_TRAD, RBS_METHOD_VP};

static size_t nearest_speed(const rbs_method_result *m, double speed)
{
    size_t best = 0;
    double bd = INFINITY;
    for (size_t i = 0; i < m->n_speeds; i++) {
        double d = fabs(m->speeds[i].speed - speed);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

static void fmt_speed(char *buf, size_t len, double v)
{
    if (!isfinite(v))
        snprintf(buf, len, "—");
    else if (fabs(v - round(v)) < 0.05)
        snprintf(buf, len, "%.0f", v);
    else
        snprintf(buf, len, "%.1f", v);
}

static void white(cairo_t *cr, double x, double y, double w, double h)
{
    cairo_save(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill(cr);
    cairo_restore(cr);
}

static const char *const EVENT_SHORT[RBS_NEVENTS] = {"critical", "bifurcation", "oil whirl", "linear threshold"};

/* Event lines of one method on a speed axis; labels staggered so the two methods do not collide. */
static int event_lines(rbs_axes *ax, const rbs_method_result *m, int method, int with_threshold, rbs_error *err)
{
    for (int e = 0; e < RBS_NEVENTS; e++) {
        if (e == RBS_EV_STABILITY && !with_threshold)
            continue;
        double v = m->events[e].value;
        if (!isfinite(v))
            continue;
        char lab[96], sp[32];
        fmt_speed(sp, sizeof sp, v);
        snprintf(lab, sizeof lab, "%s %s", EVENT_SHORT[e], sp);
        double frac = method == RBS_METHOD_VP ? 0.0 : 0.45;
        TRY(rbs_plot_vline(ax, v, lab, rbs_plot_method_color(method), e == RBS_EV_STABILITY, frac, err));
    }
    return RBS_OK;
}

static void speed_range(const rbs_results *r, double *lo, double *hi)
{
    *lo = r->start;
    *hi = r->stop;
    double pad = fmax(r->step * 0.5, (r->stop - r->start) * 0.02);
    if (!(pad > 0))
        pad = 1;
    *lo -= pad;
    *hi += pad;
    /* round outwards to a multiple of 50 or 10 rad/s */
    double q = (*hi - *lo) > 400 ? 50 : 10;
    *lo = floor(*lo / q) * q;
    *hi = ceil(*hi / q) * q;
    if (*lo < 0)
        *lo = 0;
}

static const char *const COORD_MARKUP[4] = {"x<sub>1</sub> = X<sub>1</sub>/C", "y<sub>1</sub> = Y<sub>1</sub>/C",
                                      "x<sub>2</sub> = X<sub>2</sub>/c", "y<sub>2</sub> = Y<sub>2</sub>/c"};

/* ------------------------------------------------------------------------------------------------ */
/* 1. bifurcation maps                                                                              */

int rbs_figures_bifurcation(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int method,
                            rbs_error *err)
{
    const rbs_method_result *m = meth(r, method);
    if (!m)
        return rbs_error_set(err, RBS_EINVAL, "bifurcation map: method %s not in the results", rbs_method_name(method));
    white(cr, x, y, w, h);
    static const char *const TITLES[4] = {"(a) disk, horizontal", "(b) disk, vertical", "(c) journal, horizontal",
                                    "(d) journal, vertical"};
    rbs_series_style st = rbs_plot_method_style(method);
    st.marker = RBS_MARK_DOT;
    st.marker_size = 1.1;
    st.alpha = 0.45;
    double slo, shi;
    speed_range(r, &slo, &shi);
    for (int k = 0; k < 4; k++) {
        int col = k % 2, row = k / 2;
        rbs_axes ax;
        rbs_plot_axes_init(&ax, cr, x + col * w / 2, y + row * h / 2, w / 2, h / 2);
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < m->n_speeds; i++)
            for (size_t p = 0; p < m->speeds[i].n_poincare; p++) {
                double v = m->speeds[i].poincare[p * RBS_NPC + (size_t)k];
                if (isfinite(v)) {
                    lo = fmin(lo, v);
                    hi = fmax(hi, v);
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
        rbs_plot_axes_range(&ax, slo, shi, lo, hi);
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", COORD_MARKUP[k], TITLES[k]);
        TRY(rbs_plot_axes_layout(&ax, err));
        rbs_plot_axes_grid(&ax);
        rbs_plot_clip(&ax);
        for (size_t i = 0; i < m->n_speeds; i++) {
            const rbs_speed_result *s = &m->speeds[i];
            for (size_t p = 0; p < s->n_poincare; p++) {
                double sp = s->speed, v = s->poincare[p * RBS_NPC + (size_t)k];
                rbs_plot_scatter(&ax, &sp, &v, 1, 1, &st);
            }
            if (s->outcome != RBS_OUTCOME_OK) {
                /* contact / divergence: a cross at the top of the panel */
                rbs_series_style c = rbs_plot_method_style(method);
                c.marker = RBS_MARK_TRIANGLE;
                c.filled = 0;
                double sp = s->speed, v = hi - 0.04 * (hi - lo);
                rbs_plot_scatter(&ax, &sp, &v, 1, 1, &c);
            }
        }
        rbs_plot_unclip(&ax);
        TRY(event_lines(&ax, m, method, 0, err));
        TRY(rbs_plot_axes_frame(&ax, err));
    }
    return rbs_plot_check(cr, "bifurcation map", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* 2. amplitude against speed                                                                       */

int rbs_figures_amplitude(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err)
{
    white(cr, x, y, w, h);
    double slo, shi;
    speed_range(r, &slo, &shi);
    /* one legend for both panels, above them */
    const char *labels[4];
    rbs_series_style styles[4];
    size_t nl = 0;
    for (int k = 1; k >= 0; k--) {
        int method = DRAW_ORDER[k];
        if (!meth(r, method))
            continue;
        rbs_series_style st = rbs_plot_method_style(method);
        rbs_series_style s1 = st;
        s1.line_width = 0.6;
        s1.marker = RBS_MARK_TRIANGLE;
        s1.marker_size = 2.8;
        labels[nl] = method == RBS_METHOD_VP ? "VP, half peak-to-peak" : "traditional, half peak-to-peak";
        styles[nl++] = st;
        labels[nl] = method == RBS_METHOD_VP ? "VP, 1× component" : "traditional, 1× component";
        styles[nl++] = s1;
    }
    double legh = 0;
    TRY(rbs_plot_legend_row(cr, x + 40, y + 2, w - 44, labels, styles, nl, &legh, err));
    y += legh + 4;
    h -= legh + 4;
    for (int part = 0; part < 2; part++) { /* 0 disk, 1 journal */
        rbs_axes ax;
        double lh = h * 0.5;
        rbs_plot_axes_init(&ax, cr, x, y + part * lh, w, lh);
        double hi = 0;
        for (int k = 0; k < 2; k++) {
            const rbs_method_result *m = meth(r, DRAW_ORDER[k]);
            if (!m)
                continue;
            for (size_t i = 0; i < m->n_speeds; i++) {
                double a = m->speeds[i].amplitude[part ? 3 : 1];
                if (isfinite(a))
                    hi = fmax(hi, a);
            }
        }
        double lo = 0;
        hi *= 1.08;
        rbs_plot_nice_range(&lo, &hi);
        lo = 0;
        rbs_plot_axes_range(&ax, slo, shi, lo, hi);
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", part ? "Y<sub>2</sub>/c" : "Y<sub>1</sub>/C",
                             part ? (w < 380 ? "(b) journal" : "(b) journal: vertical amplitude (half peak-to-peak) and 1× component")
                                  : (w < 380 ? "(a) disk" : "(a) disk: vertical amplitude (half peak-to-peak) and 1× component"));
        TRY(rbs_plot_axes_layout(&ax, err));
        rbs_plot_axes_grid(&ax);
        for (int k = 0; k < 2; k++) { /* traditional first, VP on top */
            int method = DRAW_ORDER[k];
            const rbs_method_result *m = meth(r, method);
            if (!m)
                continue;
            size_t n = m->n_speeds;
            /* dense sweeps: a marker every `every` speeds, the two methods offset so they do not stack */
            size_t every = n > 36 ? (n + 35) / 36 : 1;
            size_t phase = method == RBS_METHOD_VP ? 0 : every / 2;
            double *sx = malloc((n ? n : 1) * sizeof *sx), *a = malloc((n ? n : 1) * sizeof *a),
                   *c = malloc((n ? n : 1) * sizeof *c);
            if (!sx || !a || !c) {
                free(sx);
                free(a);
                free(c);
                return rbs_error_set(err, RBS_ENOMEM, "out of memory");
            }
            for (size_t i = 0; i < n; i++) {
                sx[i] = m->speeds[i].speed;
                a[i] = m->speeds[i].amplitude[part ? 3 : 1];
                c[i] = m->speeds[i].comp1x[part];
            }
            rbs_series_style st = rbs_plot_method_style(method);
            rbs_series_style s1 = st;
            s1.line_width = 0.6;
            s1.marker = RBS_MARK_TRIANGLE;
            s1.marker_size = 2.8;
            rbs_plot_clip(&ax);
            rbs_plot_line(&ax, sx, c, n, 1, &s1);
            rbs_plot_line(&ax, sx, a, n, 1, &st);
            for (size_t i = phase; i < n; i += every) {
                rbs_plot_scatter(&ax, sx + i, c + i, 1, 1, &s1);
                rbs_plot_scatter(&ax, sx + i, a + i, 1, 1, &st);
            }
            rbs_plot_unclip(&ax);
            free(sx);
            free(a);
            free(c);
        }
        for (int k = 0; k < 2; k++) {
            const rbs_method_result *m = meth(r, DRAW_ORDER[k]);
            if (!m)
                continue;
            double v = m->events[RBS_EV_CRITICAL].value;
            if (isfinite(v)) {
                char lab[64], sp[32];
                fmt_speed(sp, sizeof sp, v);
                snprintf(lab, sizeof lab, "critical %s rad/s", sp);
                TRY(rbs_plot_vline(&ax, v, lab, rbs_plot_method_color(DRAW_ORDER[k]), 0,
                                   DRAW_ORDER[k] == RBS_METHOD_VP ? 0.0 : 0.5, err));
            }
        }
        TRY(rbs_plot_axes_frame(&ax, err));
    }
    return rbs_plot_check(cr, "amplitude", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* 3. cascades and spectrum maps                                                                    */

static double spectrum_max_order(const rbs_results *r, const rbs_method_result *m)
{
    size_t nb = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (m->speeds[i].n_spectrum > nb)
            nb = m->speeds[i].n_spectrum;
    double top = nb > 0 ? r->spectrum_order_step * (double)(nb - 1) : 3.0;
    return top > 0 ? top : 3.0;
}

int rbs_figures_cascade(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int method,
                        int coord, rbs_error *err)
{
    const rbs_method_result *m = meth(r, method);
    if (!m)
        return rbs_error_set(err, RBS_EINVAL, "cascade: method %s not in the results", rbs_method_name(method));
    white(cr, x, y, w, h);
    size_t nb = 0, n = 0;
    for (size_t i = 0; i < m->n_speeds; i++) {
        const rbs_speed_result *s = &m->speeds[i];
        if (s->n_spectrum > nb)
            nb = s->n_spectrum;
    }
    if (nb < 2 || m->n_speeds == 0)
        return rbs_error_set(err, RBS_EINVAL, "cascade: no spectra in the results");
    double *d = malloc(m->n_speeds * sizeof *d), *v = calloc(m->n_speeds * nb, sizeof *v);
    if (!d || !v) {
        free(d);
        free(v);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    /* speeds ascending (coast-down results are stored in sweep order) */
    size_t *idx = malloc(m->n_speeds * sizeof *idx);
    if (!idx) {
        free(d);
        free(v);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < m->n_speeds; i++)
        idx[i] = i;
    for (size_t i = 1; i < m->n_speeds; i++)
        for (size_t j = i; j > 0 && m->speeds[idx[j - 1]].speed > m->speeds[idx[j]].speed; j--) {
            size_t t = idx[j];
            idx[j] = idx[j - 1];
            idx[j - 1] = t;
        }
    for (size_t k = 0; k < m->n_speeds; k++) {
        const rbs_speed_result *s = &m->speeds[idx[k]];
        if (!isfinite(s->speed))
            continue;
        const double *sp = coord ? s->spectrum_y2 : s->spectrum_y1;
        d[n] = s->speed;
        for (size_t b = 0; b < nb; b++)
            v[n * nb + b] = (sp && b < s->n_spectrum) ? sp[b] : NAN;
        n++;
    }
    free(idx);
    static const double ORD[3] = {0.5, 1.0, 2.0};
    static const char *const OL[3] = {"0.5×", "1×", "2×"};
    char vlabel[64];
    snprintf(vlabel, sizeof vlabel, "%s", coord ? "Y<sub>2</sub>/c" : "Y<sub>1</sub>/C");
    rbs_waterfall wf = {
        .n = n,
        .nb = nb,
        .d = d,
        .v = v,
        .x0 = 0,
        .dx = r->spectrum_order_step > 0 ? r->spectrum_order_step : 1.0 / (double)nb,
        .xmax = fmin(spectrum_max_order(r, m), 3.0),
        .vmax = 0,
        .xlabel = "f / f<sub>rot</sub>  (order)",
        .dlabel = "Ω [rad/s]",
        .vlabel = vlabel,
        .order_x = ORD,
        .order_label = OL,
        .n_orders = 3,
        .color = rbs_plot_method_color(method),
        .depth_dx = 0.22,
        .depth_dy = 0.6,
    };
    char title[160];
    snprintf(title, sizeof title, "%s method: cascade of %s", rbs_figures_method_label(method),
             coord ? "Y<sub>2</sub> (journal)" : "Y<sub>1</sub> (disk)");
    double tw, th;
    int st = rbs_plot_text_size(cr, title, RBS_PLOT_TITLE_PT, &tw, &th, err);
    if (st == RBS_OK)
        st = rbs_plot_text_fit(cr, x + 2, y + 2, title, RBS_PLOT_TITLE_PT, w - 4, 0, 0, INK, err);
    if (st == RBS_OK)
        st = rbs_plot_waterfall(cr, x, y + th + 4, w, h - th - 4, &wf, err);
    free(d);
    free(v);
    return st ? st : rbs_plot_check(cr, "cascade", err);
}

int rbs_figures_spectrum_map(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int coord,
                             rbs_error *err)
{
    white(cr, x, y, w, h);
    /* common colour range over both methods: decades below the largest component */
    double zmax = 0;
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = meth(r, k);
        if (!m)
            continue;
        for (size_t i = 0; i < m->n_speeds; i++) {
            const double *sp = coord ? m->speeds[i].spectrum_y2 : m->speeds[i].spectrum_y1;
            for (size_t b = 0; sp && b < m->speeds[i].n_spectrum; b++)
                if (isfinite(sp[b]))
                    zmax = fmax(zmax, sp[b]);
        }
    }
    if (!(zmax > 0))
        zmax = 1;
    zmax = pow(10.0, ceil(log10(zmax)));
    double zmin = zmax * 1e-5;
    double cbw = 48;
    int nm = (meth(r, RBS_METHOD_VP) != NULL) + (meth(r, RBS_METHOD_TRAD) != NULL);
    int stack = w < 380;
    double pw = stack ? w - cbw : (w - cbw) / (nm > 0 ? nm : 1), ph = stack ? h / (nm > 0 ? nm : 1) : h;
    int slot = 0;
    static const int ORDER2[2] = {RBS_METHOD_VP, RBS_METHOD_TRAD};
    for (int k = 0; k < 2; k++) {
        int method = ORDER2[k];
        const rbs_method_result *m = meth(r, method);
        if (!m)
            continue;
        size_t ns = m->n_speeds, nb = 0;
        for (size_t i = 0; i < ns; i++)
            if (m->speeds[i].n_spectrum > nb)
                nb = m->speeds[i].n_spectrum;
        double top = fmin(spectrum_max_order(r, m), 3.0);
        size_t nbd = nb;
        while (nbd > 1 && r->spectrum_order_step * (double)(nbd - 1) > top + 1e-9)
            nbd--;
        rbs_axes ax;
        rbs_plot_axes_init(&ax, cr, stack ? x : x + slot * pw, stack ? y + slot * ph : y, pw, ph);
        slot++;
        double slo = r->start, shi = r->stop;
        if (ns > 1) {
            slo -= r->step / 2;
            shi += r->step / 2;
        } else {
            slo -= 5;
            shi += 5;
        }
        rbs_plot_axes_range(&ax, slo, shi, 0, top);
        char title[120];
        snprintf(title, sizeof title, "%s: %s", rbs_figures_method_label(method),
                 coord ? "Y<sub>2</sub> spectrum (journal)" : "Y<sub>1</sub> spectrum (disk)");
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", "f / f<sub>rot</sub>", title);
        ax.grid = 0;
        TRY(rbs_plot_axes_layout(&ax, err));
        if (ns > 0 && nbd > 0) {
            /* grid: x = speed (sweep order sorted by the stored speeds; uniform step assumed), y = order */
            double *z = malloc(ns * nbd * sizeof *z);
            if (!z)
                return rbs_error_set(err, RBS_ENOMEM, "out of memory");
            double s0 = INFINITY, s1 = -INFINITY;
            for (size_t i = 0; i < ns; i++) {
                s0 = fmin(s0, m->speeds[i].speed);
                s1 = fmax(s1, m->speeds[i].speed);
            }
            for (size_t i = 0; i < ns * nbd; i++)
                z[i] = NAN;
            for (size_t i = 0; i < ns; i++) {
                const rbs_speed_result *s = &m->speeds[i];
                size_t col = ns > 1 && s1 > s0 ? (size_t)lround((s->speed - s0) / (s1 - s0) * (double)(ns - 1)) : 0;
                const double *sp = coord ? s->spectrum_y2 : s->spectrum_y1;
                for (size_t b = 0; sp && b < nbd && b < s->n_spectrum; b++)
                    z[b * ns + col] = sp[b];
            }
            int st = rbs_plot_heatmap(&ax, z, ns, nbd, s0, s1, 0, r->spectrum_order_step * (double)(nbd - 1), zmin,
                                      zmax, 1, 0, err);
            free(z);
            if (st)
                return st;
        }
        /* order lines and the first natural frequency as an order */
        rbs_plot_clip(&ax);
        cairo_save(cr);
        cairo_set_line_width(cr, 0.5);
        double dash[2] = {2, 2};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
        static const double ORD[3] = {0.5, 1, 2};
        for (int o = 0; o < 3; o++) {
            cairo_move_to(cr, ax.plot.x, rbs_plot_py(&ax, ORD[o]));
            cairo_line_to(cr, ax.plot.x + ax.plot.w, rbs_plot_py(&ax, ORD[o]));
        }
        cairo_stroke(cr);
        cairo_restore(cr);
        if (m->modes) {
            double *sx = malloc(ns * sizeof *sx), *oy = malloc(ns * sizeof *oy);
            if (sx && oy) {
                for (size_t i = 0; i < ns; i++) {
                    sx[i] = m->speeds[i].speed;
                    oy[i] = (m->modes[i].n > 0 && sx[i] > 0) ? m->modes[i].wd[0] / sx[i] : NAN;
                }
                rbs_series_style ls = {{1, 1, 1}, 0.7, 0, RBS_MARK_NONE, 0, 0, 0.9};
                rbs_plot_line(&ax, sx, oy, ns, 1, &ls);
            }
            free(sx);
            free(oy);
        }
        rbs_plot_unclip(&ax);
        for (int o = 0; o < 3; o++) {
            static const char *const OL[3] = {"0.5×", "1×", "2×"};
            double Y = rbs_plot_py(&ax, ORD[o]);
            if (Y > ax.plot.y + 4)
                TRY(rbs_plot_text(cr, ax.plot.x + 2, Y - 1, OL[o], RBS_PLOT_TICK_PT, 0, 1, 0, (rbs_rgb){1, 1, 1}, NULL, err));
        }
        TRY(rbs_plot_axes_frame(&ax, err));
        if (slot == nm) {
            double cby = stack ? y + h * 0.25 : ax.plot.y, cbh = stack ? h * 0.5 : ax.plot.h;
            TRY(rbs_plot_colorbar(cr, x + w - cbw + 6, cby, cbw - 6, cbh, zmin, zmax, 1,
                                  coord ? "amplitude Y<sub>2</sub>/c" : "amplitude Y<sub>1</sub>/C", err));
        }
    }
    return rbs_plot_check(cr, "spectrum map", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* 4. characteristic-speed panels                                                                   */

void rbs_figures_history_role(const rbs_results *r, int method, size_t hist, char *buf, size_t len)
{
    const rbs_method_result *m = meth(r, method);
    buf[0] = '\0';
    if (!m || hist >= m->n_hist)
        return;
    double s = m->hist[hist].speed;
    char out[256] = "";
    for (size_t i = 0; i < r->n_report_speeds; i++) {
        size_t k = nearest_speed(m, r->report_speeds[i]);
        if (m->n_speeds && fabs(m->speeds[k].speed - s) < 1e-9) {
            char sp[32];
            fmt_speed(sp, sizeof sp, r->report_speeds[i]);
            if (fabs(r->report_speeds[i] - s) < 1e-9)
                snprintf(out, sizeof out, "report speed");
            else
                snprintf(out, sizeof out, "report speed %s (nearest swept)", sp);
            break;
        }
    }
    for (int e = 0; e < RBS_NEVENTS; e++) {
        double v = m->events[e].value;
        if (!isfinite(v) || !m->n_speeds)
            continue;
        size_t k = nearest_speed(m, v);
        if (fabs(m->speeds[k].speed - s) < 1e-9) {
            static const char *const NAMES[RBS_NEVENTS] = {"first critical speed", "bifurcation point",
                                                     "oil-film instability", "linear stability threshold"};
            char sp[32], add[128];
            fmt_speed(sp, sizeof sp, v);
            snprintf(add, sizeof add, "%s%s at %s rad/s", out[0] ? "; " : "", NAMES[e], sp);
            strncat(out, add, sizeof out - strlen(out) - 1);
        }
    }
    snprintf(buf, len, "%s", out[0] ? out : "stored history");
}

/* panel layout of the speed figure: columns at width w */
static int speed_cols(double w)
{
    return w >= 380 ? 4 : 2;
}

static double speed_height(double w)
{
    int cols = speed_cols(w);
    double cell = w / cols;
    if (cols == 4)
        return 0.30 * w + 2 * cell * 0.95;
    return 2 * 0.45 * w + 4 * cell * 0.95;
}

/* Equal-aspect range: the whole clearance circle when the orbit is large enough to read at that scale,
 * else a window around the orbit and the static equilibrium (the circle then shows where it crosses). */
static void orbit_range(const double *xs, const double *ys, size_t n, size_t stride, const double *eq, double *xlo,
                        double *xhi, double *ylo, double *yhi, int *full)
{
    double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double X = xs[i * stride], Y = ys[i * stride];
        if (!isfinite(X) || !isfinite(Y))
            continue;
        a = fmin(a, X);
        b = fmax(b, X);
        c = fmin(c, Y);
        d = fmax(d, Y);
    }
    double span = fmax(b - a, d - c);
    if (!isfinite(span) || span > 0.5) {
        *full = 1;
        *xlo = *ylo = -1.1;
        *xhi = *yhi = 1.1;
        return;
    }
    *full = 0;
    if (eq && isfinite(eq[0]) && isfinite(eq[1])) {
        a = fmin(a, eq[0]);
        b = fmax(b, eq[0]);
        c = fmin(c, eq[1]);
        d = fmax(d, eq[1]);
    }
    double cx = 0.5 * (a + b), cy = 0.5 * (c + d), half = 0.5 * fmax(b - a, d - c) * 1.3;
    if (!(half > 0.005))
        half = 0.005;
    *xlo = cx - half;
    *xhi = cx + half;
    *ylo = cy - half;
    *yhi = cy + half;
}

static int orbit_panel(cairo_t *cr, rbs_box bx, const rbs_results *r, const rbs_method_result *m, int method,
                       const rbs_history *H, int journal, const char *title, rbs_error *err)
{
    const double *xs = H->data + (journal ? 2 : 0), *ys = H->data + (journal ? 3 : 1);
    double xlo, xhi, ylo, yhi, eq[2] = {NAN, NAN};
    int full;
    size_t ks = nearest_speed(m, H->speed);
    if (m->modes && m->n_speeds) {
        eq[0] = m->modes[ks].equilibrium[journal ? 2 : 0];
        eq[1] = m->modes[ks].equilibrium[journal ? 3 : 1];
    }
    orbit_range(xs, ys, H->n, RBS_NPC, eq, &xlo, &xhi, &ylo, &yhi, &full);
    /* direction of precession: signed area about the mean; forward = the sense of rotation (+X to +Y) */
    double area = 0, mx = 0, my = 0;
    for (size_t i = 0; i < H->n; i++) {
        mx += xs[i * RBS_NPC];
        my += ys[i * RBS_NPC];
    }
    mx /= (double)(H->n ? H->n : 1);
    my /= (double)(H->n ? H->n : 1);
    for (size_t i = 0; i + 1 < H->n; i++)
        area += (xs[i * RBS_NPC] - mx) * (ys[(i + 1) * RBS_NPC] - my) -
                (xs[(i + 1) * RBS_NPC] - mx) * (ys[i * RBS_NPC] - my);
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cr, bx.x, bx.y, bx.w, bx.h);
    ax.equal_aspect = 1;
    rbs_plot_axes_range(&ax, xlo, xhi, ylo, yhi);
    rbs_plot_axes_labels(&ax, journal ? "x<sub>2</sub> = X<sub>2</sub>/c" : "x<sub>1</sub> = X<sub>1</sub>/C",
                         journal ? "y<sub>2</sub>" : "y<sub>1</sub>", title);
    TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    rbs_plot_clip(&ax);
    /* clearance circle */
    cairo_save(cr);
    cairo_set_line_width(cr, 0.8);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    double cxp = rbs_plot_px(&ax, 0), cyp = rbs_plot_py(&ax, 0), rad = rbs_plot_px(&ax, 1) - cxp;
    cairo_arc(cr, cxp, cyp, rad, 0, 2 * M_PI);
    cairo_stroke(cr);
    cairo_restore(cr);
    rbs_series_style st = rbs_plot_method_style(method);
    st.dashed = 0; /* orbits: a single method per panel; solid keeps the path readable */
    st.line_width = 0.6;
    rbs_plot_line(&ax, xs, ys, H->n, RBS_NPC, &st);
    /* once-per-revolution marks */
    rbs_series_style kp = {INK, 0, 0, RBS_MARK_DOT, 1, 2.0, 0.9};
    if (H->spr > 0)
        for (size_t i = 0; i < H->n; i += H->spr)
            rbs_plot_scatter(&ax, xs + i * RBS_NPC, ys + i * RBS_NPC, 1, 1, &kp);
    /* static equilibrium */
    size_t k = nearest_speed(m, H->speed);
    if (m->modes && m->n_speeds) {
        double ex = m->modes[k].equilibrium[journal ? 2 : 0], ey = m->modes[k].equilibrium[journal ? 3 : 1];
        if (isfinite(ex) && isfinite(ey)) {
            double px = rbs_plot_px(&ax, ex), py = rbs_plot_py(&ax, ey);
            cairo_save(cr);
            cairo_set_line_width(cr, 0.9);
            cairo_set_source_rgb(cr, 0.75, 0.1, 0.1);
            cairo_move_to(cr, px - 3, py);
            cairo_line_to(cr, px + 3, py);
            cairo_move_to(cr, px, py - 3);
            cairo_line_to(cr, px, py + 3);
            cairo_stroke(cr);
            cairo_restore(cr);
        }
    }
    /* direction of precession: arrow on the orbit a quarter of the record before its end */
    if (H->n > 8) {
        size_t back = H->n / 4 + H->spr / 3;
        if (back + 2 > H->n)
            back = H->n / 4;
        size_t i0 = H->n - back - 1, i1 = i0 + 1;
        double p0x = rbs_plot_px(&ax, xs[i0 * RBS_NPC]), p0y = rbs_plot_py(&ax, ys[i0 * RBS_NPC]);
        double p1x = rbs_plot_px(&ax, xs[i1 * RBS_NPC]), p1y = rbs_plot_py(&ax, ys[i1 * RBS_NPC]);
        double dx = p1x - p0x, dy = p1y - p0y, L = hypot(dx, dy);
        if (L > 1e-9) {
            dx /= L;
            dy /= L;
            double sz = 4.0;
            cairo_save(cr);
            rbs_rgb c = rbs_plot_method_color(method);
            cairo_set_source_rgb(cr, c.r, c.g, c.b);
            cairo_move_to(cr, p1x + dx * sz, p1y + dy * sz);
            cairo_line_to(cr, p1x - dx * sz * 0.6 - dy * sz * 0.6, p1y - dy * sz * 0.6 + dx * sz * 0.6);
            cairo_line_to(cr, p1x - dx * sz * 0.6 + dy * sz * 0.6, p1y - dy * sz * 0.6 - dx * sz * 0.6);
            cairo_close_path(cr);
            cairo_fill(cr);
            cairo_restore(cr);
        }
    }
    rbs_plot_unclip(&ax);
    /* precession and scale note in the top-left corner (outside the clearance circle in the full view) */
    char note[64];
    snprintf(note, sizeof note, "%s%s", area > 0 ? "forward" : "backward", full ? "" : ", zoom");
    double nw, nh;
    TRY(rbs_plot_text_size(cr, note, RBS_PLOT_TICK_PT - 1, &nw, &nh, err));
    cairo_save(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, ax.plot.x + 1, ax.plot.y + 1, fmin(nw + 2, ax.plot.w - 2), nh);
    cairo_fill(cr);
    cairo_restore(cr);
    TRY(rbs_plot_text_fit(cr, ax.plot.x + 2, ax.plot.y + 1, note, RBS_PLOT_TICK_PT - 1, ax.plot.w - 4, 0, 0, MUTED, err));
    (void)r;
    return rbs_plot_axes_frame(&ax, err);
}

static int phase_panel(cairo_t *cr, rbs_box bx, int method, const rbs_history *H, int journal, const char *title,
                       rbs_error *err)
{
    const double *ys = H->data + (journal ? 3 : 1), *vs = H->data + (journal ? 7 : 5);
    double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
    for (size_t i = 0; i < H->n; i++) {
        a = fmin(a, ys[i * RBS_NPC]);
        b = fmax(b, ys[i * RBS_NPC]);
        c = fmin(c, vs[i * RBS_NPC]);
        d = fmax(d, vs[i * RBS_NPC]);
    }
    if (!(b > a)) {
        a -= 0.01;
        b += 0.01;
    }
    if (!(d > c)) {
        c -= 0.01;
        d += 0.01;
    }
    double pa = 0.06 * (b - a), pc = 0.06 * (d - c);
    a -= pa;
    b += pa;
    c -= pc;
    d += pc;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cr, bx.x, bx.y, bx.w, bx.h);
    rbs_plot_axes_range(&ax, a, b, c, d);
    rbs_plot_axes_labels(&ax, journal ? "y<sub>2</sub>" : "y<sub>1</sub>",
                         journal ? "ẏ<sub>2</sub> = dy<sub>2</sub>/d(Ωt)" : "ẏ<sub>1</sub> = dy<sub>1</sub>/d(Ωt)", title);
    TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    rbs_plot_clip(&ax);
    rbs_series_style st = rbs_plot_method_style(method);
    st.dashed = 0;
    st.line_width = 0.5;
    rbs_plot_line(&ax, ys, vs, H->n, RBS_NPC, &st);
    rbs_plot_unclip(&ax);
    return rbs_plot_axes_frame(&ax, err);
}

static int poincare_panel(cairo_t *cr, rbs_box bx, int method, const rbs_speed_result *s, int journal,
                          const char *title, rbs_error *err)
{
    int iy = journal ? 3 : 1, iv = journal ? 7 : 5;
    double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
    for (size_t i = 0; i < s->n_poincare; i++) {
        double Y = s->poincare[i * RBS_NPC + iy], V = s->poincare[i * RBS_NPC + iv];
        if (!isfinite(Y) || !isfinite(V))
            continue;
        a = fmin(a, Y);
        b = fmax(b, Y);
        c = fmin(c, V);
        d = fmax(d, V);
    }
    if (!(a <= b)) {
        a = -1;
        b = 1;
        c = -1;
        d = 1;
    }
    /* a period-1 point needs a visible window: at least 2 % of the clearance */
    double mw = 0.02;
    if (b - a < mw) {
        double m = 0.5 * (a + b);
        a = m - mw / 2;
        b = m + mw / 2;
    }
    if (d - c < mw) {
        double m = 0.5 * (c + d);
        c = m - mw / 2;
        d = m + mw / 2;
    }
    double pa = 0.1 * (b - a), pc = 0.1 * (d - c);
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cr, bx.x, bx.y, bx.w, bx.h);
    rbs_plot_axes_range(&ax, a - pa, b + pa, c - pc, d + pc);
    rbs_plot_axes_labels(&ax, journal ? "y<sub>2</sub>" : "y<sub>1</sub>",
                         journal ? "ẏ<sub>2</sub>" : "ẏ<sub>1</sub>", title);
    TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    rbs_plot_clip(&ax);
    rbs_series_style st = rbs_plot_method_style(method);
    st.marker = RBS_MARK_DOT;
    st.marker_size = 2.0;
    st.alpha = 0.8;
    rbs_plot_scatter(&ax, s->poincare + iy, s->poincare + iv, s->n_poincare, RBS_NPC, &st);
    rbs_plot_unclip(&ax);
    char cls[96];
    if (s->motion == RBS_MOTION_PERIODN)
        snprintf(cls, sizeof cls, "period-%d (%zu points)", s->period, s->n_poincare);
    else
        snprintf(cls, sizeof cls, "%s (%zu points)", rbs_motion_name(s->motion), s->n_poincare);
    TRY(rbs_plot_text(cr, ax.plot.x + 2, ax.plot.y + ax.plot.h - 1, cls, RBS_PLOT_TICK_PT - 0.5, 0, 1, 0, INK, NULL,
                      err));
    return rbs_plot_axes_frame(&ax, err);
}

static int spectrum_panel(cairo_t *cr, rbs_box bx, const rbs_results *r, int method, const rbs_speed_result *s,
                          int journal, const char *title, rbs_error *err)
{
    const double *sp = journal ? s->spectrum_y2 : s->spectrum_y1;
    size_t n = s->n_spectrum;
    double top = fmin(r->spectrum_order_step * (double)(n ? n - 1 : 0), 3.0);
    if (!(top > 0))
        top = 3;
    double hi = 0;
    for (size_t b = 0; sp && b < n; b++)
        if (isfinite(sp[b]) && r->spectrum_order_step * (double)b <= top)
            hi = fmax(hi, sp[b]);
    double lo = 0;
    hi = hi > 0 ? hi * 1.1 : 1;
    rbs_plot_nice_range(&lo, &hi);
    lo = 0;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cr, bx.x, bx.y, bx.w, bx.h);
    rbs_plot_axes_range(&ax, 0, top, lo, hi);
    rbs_plot_axes_labels(&ax, "f / f<sub>rot</sub>", journal ? "Y<sub>2</sub>/c" : "Y<sub>1</sub>/C", title);
    TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    static const double ORD[3] = {0.5, 1, 2};
    for (int o = 0; o < 3; o++)
        TRY(rbs_plot_vline(&ax, ORD[o], NULL, MUTED, 1, 0, err));
    if (sp && n) {
        double *fx = malloc(n * sizeof *fx);
        if (!fx)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        for (size_t b = 0; b < n; b++)
            fx[b] = r->spectrum_order_step * (double)b;
        rbs_series_style st = rbs_plot_method_style(method);
        st.dashed = 0;
        st.line_width = 0.7;
        rbs_plot_clip(&ax);
        rbs_plot_line(&ax, fx, sp, n, 1, &st);
        rbs_plot_unclip(&ax);
        free(fx);
    }
    return rbs_plot_axes_frame(&ax, err);
}

static int history_panel(cairo_t *cr, rbs_box bx, int method, const rbs_history *H, int journal, const char *title,
                         rbs_error *err)
{
    size_t n = H->n;
    double *t = malloc((n ? n : 1) * sizeof *t);
    if (!t)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        t[i] = (double)H->rev0 + (double)i / (double)(H->spr ? H->spr : 1);
        double v = H->data[i * RBS_NPC + (journal ? 3 : 1)];
        if (isfinite(v)) {
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
    }
    if (!(hi > lo)) {
        lo -= 0.01;
        hi += 0.01;
    }
    double pad = 0.08 * (hi - lo);
    lo -= pad;
    hi += pad;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cr, bx.x, bx.y, bx.w, bx.h);
    double t0 = n ? t[0] : 0, t1 = n ? t[n - 1] : 1;
    if (!(t1 > t0))
        t1 = t0 + 1;
    rbs_plot_axes_range(&ax, t0, t1, lo, hi);
    rbs_plot_axes_labels(&ax, "t Ω / 2π  (revolutions)", journal ? "y<sub>2</sub> = Y<sub>2</sub>/c" : "y<sub>1</sub> = Y<sub>1</sub>/C",
                         title);
    int st = rbs_plot_axes_layout(&ax, err);
    if (st == RBS_OK) {
        rbs_plot_axes_grid(&ax);
        rbs_series_style s = rbs_plot_method_style(method);
        s.dashed = 0;
        s.line_width = 0.5;
        rbs_plot_clip(&ax);
        double *yv = malloc((n ? n : 1) * sizeof *yv);
        if (yv) {
            for (size_t i = 0; i < n; i++)
                yv[i] = H->data[i * RBS_NPC + (journal ? 3 : 1)];
            rbs_plot_line(&ax, t, yv, n, 1, &s);
            /* once-per-revolution marks */
            rbs_series_style kp = {INK, 0, 0, RBS_MARK_DOT, 1, 1.6, 0.9};
            if (H->spr > 0)
                for (size_t i = 0; i < n; i += H->spr)
                    rbs_plot_scatter(&ax, t + i, yv + i, 1, 1, &kp);
            free(yv);
        } else
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory");
        rbs_plot_unclip(&ax);
        if (st == RBS_OK)
            st = rbs_plot_axes_frame(&ax, err);
    }
    free(t);
    return st;
}

int rbs_figures_speed_panels(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int method,
                             size_t hist, rbs_error *err)
{
    const rbs_method_result *m = meth(r, method);
    if (!m || hist >= m->n_hist)
        return rbs_error_set(err, RBS_EINVAL, "speed panels: no such time history");
    const rbs_history *H = &m->hist[hist];
    if (H->n < 2 || !H->data)
        return rbs_error_set(err, RBS_EINVAL, "speed panels: empty time history at %.0f rad/s", H->speed);
    white(cr, x, y, w, h);
    const rbs_speed_result *s = &m->speeds[nearest_speed(m, H->speed)];
    int cols = speed_cols(w);
    double cell = w / cols;
    double total = speed_height(w);
    double scale = h / total;
    double th = (cols == 4 ? 0.30 * w : 0.45 * w) * scale;
    double ch = cell * 0.95 * scale;
    rbs_box b;
    char t[128], sp[32];
    fmt_speed(sp, sizeof sp, H->speed);
    if (cols == 4) {
        b = (rbs_box){x, y, w / 2, th};
        snprintf(t, sizeof t, "(a) disk Y<sub>1</sub>, Ω = %s rad/s", sp);
        TRY(history_panel(cr, b, method, H, 0, t, err));
        b = (rbs_box){x + w / 2, y, w / 2, th};
        snprintf(t, sizeof t, "(b) journal Y<sub>2</sub>, Ω = %s rad/s", sp);
        TRY(history_panel(cr, b, method, H, 1, t, err));
    } else {
        b = (rbs_box){x, y, w, th};
        snprintf(t, sizeof t, "(a) disk Y<sub>1</sub>, Ω = %s rad/s", sp);
        TRY(history_panel(cr, b, method, H, 0, t, err));
        b = (rbs_box){x, y + th, w, th};
        snprintf(t, sizeof t, "(b) journal Y<sub>2</sub>, Ω = %s rad/s", sp);
        TRY(history_panel(cr, b, method, H, 1, t, err));
    }
    double y0 = y + (cols == 4 ? th : 2 * th);
    static const char *LETTERS = "cdefghij";
    for (int part = 0; part < 2; part++) {
        const char *who = part ? "journal" : "disk";
        for (int p = 0; p < 4; p++) {
            int idx = part * 4 + p;
            int col = idx % cols, row = idx / cols;
            b = (rbs_box){x + col * cell, y0 + row * ch, cell, ch};
            static const char *const KIND[4] = {"orbit", "phase", "Poincaré", "spectrum"};
            snprintf(t, sizeof t, "(%c) %s %s", LETTERS[idx], who, KIND[p]);
            switch (p) {
            case 0: TRY(orbit_panel(cr, b, r, m, method, H, part, t, err)); break;
            case 1: TRY(phase_panel(cr, b, method, H, part, t, err)); break;
            case 2: TRY(poincare_panel(cr, b, method, s, part, t, err)); break;
            default: TRY(spectrum_panel(cr, b, r, method, s, part, t, err)); break;
            }
        }
    }
    return rbs_plot_check(cr, "speed panels", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* 5. RBF response surfaces                                                                         */

int rbs_figures_surfaces(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err)
{
    white(cr, x, y, w, h);
    if (r->n_samples < RBS_RBF_MIN_POINTS || !r->samples)
        return rbs_error_set(err, RBS_EINVAL, "surfaces: the results hold %zu samples (at least %d needed)",
                             r->n_samples, RBS_RBF_MIN_POINTS);
    double ref = rbs_figures_param(r, "vp", "reference_rpm");
    if (!(ref > 0))
        ref = 14500;
    rbs_rbf_kernel kern = rbs_rbf_kernel_parse(r->kernel);
    if (!kern)
        kern = RBS_RBF_CUBIC;
    size_t n = r->n_samples;
    double *px = malloc(n * sizeof *px), *py = malloc(n * sizeof *py), *hv = malloc(n * sizeof *hv);
    if (!px || !py || !hv) {
        free(px);
        free(py);
        free(hv);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        px[i] = r->samples[i * 5 + 0];
        py[i] = r->samples[i * 5 + 1] / ref;
    }
    static const char *const NAMES[3] = {"(a) axial velocity v<sub>z</sub>", "(b) inlet loss z",
                                         "(c) swirl ratio τ"};
    static const char *const CB[3] = {"v<sub>z</sub> [m/s]", "z", "τ"};
    int st = RBS_OK;
    int stack = w < 380; /* narrow (journal column): panels one below the other */
    double pw = stack ? w : w / 3, ph = stack ? h / 3 : h;
    for (int q = 0; q < 3 && st == RBS_OK; q++) {
        for (size_t i = 0; i < n; i++)
            hv[i] = r->samples[i * 5 + 2 + (size_t)q];
        rbs_rbf *f = NULL;
        st = rbs_rbf_new(&f, kern, n, px, py, hv, err);
        if (st) {
            rbs_error_prefix(err, "surfaces: %s", q == 0 ? "v_z" : q == 1 ? "z" : "tau");
            break;
        }
        double ex0, ex1, wy0, wy1;
        rbs_rbf_bounds(f, &ex0, &ex1, &wy0, &wy1);
        enum { NX = 121, NY = 101 };
        double *z = malloc(NX * NY * sizeof *z);
        if (!z) {
            rbs_rbf_free(f);
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory");
            break;
        }
        double zmin = INFINITY, zmax = -INFINITY;
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++) {
                double e = ex0 + (ex1 - ex0) * i / (NX - 1), o = wy0 + (wy1 - wy0) * j / (NY - 1);
                double v = rbs_rbf_eval(f, e, o);
                z[j * NX + i] = v;
                if (isfinite(v)) {
                    zmin = fmin(zmin, v);
                    zmax = fmax(zmax, v);
                }
            }
        rbs_rbf_free(f);
        if (!(zmax > zmin)) {
            zmax = zmin + 1e-9;
        }
        double cbw = 50;
        rbs_axes ax;
        double px0 = stack ? x : x + q * pw, py0 = stack ? y + q * ph : y;
        rbs_plot_axes_init(&ax, cr, px0, py0, pw - cbw, ph);
        rbs_plot_axes_range(&ax, ex0, ex1, wy0, wy1);
        rbs_plot_axes_labels(&ax, "ε", "ω = Ω/Ω<sub>ref</sub>", NAMES[q]);
        ax.grid = 0;
        st = rbs_plot_axes_layout(&ax, err);
        if (st == RBS_OK)
            st = rbs_plot_heatmap(&ax, z, NX, NY, ex0, ex1, wy0, wy1, zmin, zmax, 0, 1, err);
        if (st == RBS_OK) {
            double lev[RBS_PLOT_MAX_TICKS];
            size_t nl;
            rbs_plot_nice_ticks(zmin, zmax, 9, lev, &nl);
            rbs_plot_contours(&ax, z, NX, NY, ex0, ex1, wy0, wy1, lev, nl, (rbs_rgb){1, 1, 1}, 0.5);
            rbs_plot_clip(&ax);
            rbs_series_style sm = {{0, 0, 0}, 0, 0, RBS_MARK_CIRCLE, 0, 3.0, 1.0};
            for (size_t i = 0; i < n; i++)
                rbs_plot_scatter(&ax, &px[i], &py[i], 1, 1, &sm);
            rbs_plot_unclip(&ax);
            st = rbs_plot_axes_frame(&ax, err);
        }
        if (st == RBS_OK)
            st = rbs_plot_colorbar(cr, px0 + pw - cbw + 4, ax.plot.y, cbw - 4, ax.plot.h, zmin, zmax, 0, CB[q], err);
        free(z);
    }
    free(px);
    free(py);
    free(hv);
    return st ? st : rbs_plot_check(cr, "surfaces", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* 6. Campbell / stability                                                                          */

int rbs_figures_campbell(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err)
{
    white(cr, x, y, w, h);
    double slo, shi;
    speed_range(r, &slo, &shi);
    /* ranges */
    double wmax = 0, dlo = INFINITY, dhi = -INFINITY;
    int any = 0;
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = meth(r, k);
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
    double cbw = 52;
    double top_h = h * 0.58;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cr, x, y, w - cbw, top_h);
    double w0 = 0, w1 = wmax;
    rbs_plot_nice_range(&w0, &w1);
    w0 = 0;
    rbs_plot_axes_range(&ax, slo, shi, w0, w1);
    rbs_plot_axes_labels(&ax, "Ω [rad/s]", "ω<sub>d</sub> [rad/s]",
                         "(a) Campbell diagram: damped natural frequencies, colour = log decrement δ");
    TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    rbs_plot_ray(&ax, 1.0, MUTED, 0.6, 0);
    rbs_plot_ray(&ax, 0.5, MUTED, 0.6, 1);
    double cl = fmax(dlo, -2.0), ch = fmin(dhi, 6.0);
    if (!(ch > cl)) {
        cl -= 0.5;
        ch += 0.5;
    }
    rbs_plot_nice_range(&cl, &ch);
    rbs_plot_clip(&ax);
    for (int k = 0; k < 2; k++) {
        int method = DRAW_ORDER[k];
        const rbs_method_result *m = meth(r, method);
        if (!m || !m->modes)
            continue;
        for (size_t i = 0; i < m->n_speeds; i++)
            for (size_t j = 0; j < m->modes[i].n; j++) {
                double sp = m->modes[i].speed, wd = m->modes[i].wd[j], ld = m->modes[i].logdec[j];
                if (!isfinite(sp))
                    sp = m->speeds[i].speed;
                rbs_series_style s = rbs_plot_method_style(method);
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
        TRY(rbs_plot_text(cr, rbs_plot_px(&ax, xe) - 3, rbs_plot_py(&ax, ye) + 2, o ? "0.5×" : "1×", RBS_PLOT_TICK_PT,
                          1, 0, 0, MUTED, NULL, err));
    }
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = meth(r, DRAW_ORDER[k]);
        if (!m)
            continue;
        double v = m->events[RBS_EV_STABILITY].value;
        if (isfinite(v)) {
            char lab[64], sp[32];
            fmt_speed(sp, sizeof sp, v);
            snprintf(lab, sizeof lab, "threshold %s", sp);
            TRY(rbs_plot_vline(&ax, v, lab, rbs_plot_method_color(DRAW_ORDER[k]), 1,
                               DRAW_ORDER[k] == RBS_METHOD_VP ? 0.0 : 0.45, err));
        }
    }
    {
        const char *labels[3] = {"VP (filled circles)", "traditional (open squares)", "δ &lt; 0: unstable"};
        rbs_series_style ls[3];
        ls[0] = rbs_plot_method_style(RBS_METHOD_VP);
        ls[0].line_width = 0;
        ls[0].color = INK;
        ls[1] = rbs_plot_method_style(RBS_METHOD_TRAD);
        ls[1].line_width = 0;
        ls[1].color = INK;
        ls[2] = (rbs_series_style){{0.8, 0, 0}, 0, 0, RBS_MARK_CIRCLE, -1, 5.2, 1.0};
        TRY(rbs_plot_legend(&ax, labels, ls, 3, 1, err));
    }
    TRY(rbs_plot_axes_frame(&ax, err));
    TRY(rbs_plot_colorbar(cr, x + w - cbw + 6, ax.plot.y, cbw - 6, ax.plot.h, cl, ch, 0, "log decrement δ", err));

    /* (b) log decrement vs speed */
    rbs_axes bx;
    rbs_plot_axes_init(&bx, cr, x, y + top_h, w - cbw, h - top_h);
    double l0 = fmin(dlo, 0.0), l1 = fmax(dhi, 0.1);
    l0 = fmax(l0, -3);
    l1 = fmin(l1, 8);
    rbs_plot_nice_range(&l0, &l1);
    rbs_plot_axes_range(&bx, slo, shi, l0, l1);
    rbs_plot_axes_labels(&bx, "Ω [rad/s]", "δ [−]", "(b) log decrement of each mode; δ &lt; 0 is unstable");
    TRY(rbs_plot_axes_layout(&bx, err));
    rbs_plot_axes_grid(&bx);
    rbs_plot_ray(&bx, 0.0, INK, 0.8, 0);
    rbs_plot_clip(&bx);
    for (int k = 0; k < 2; k++) {
        int method = DRAW_ORDER[k];
        const rbs_method_result *m = meth(r, method);
        if (!m || !m->modes)
            continue;
        rbs_series_style s = rbs_plot_method_style(method);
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
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = meth(r, DRAW_ORDER[k]);
        if (!m)
            continue;
        double v = m->events[RBS_EV_STABILITY].value;
        if (isfinite(v))
            TRY(rbs_plot_vline(&bx, v, NULL, rbs_plot_method_color(DRAW_ORDER[k]), 1, 0, err));
    }
    {
        const char *labels[2] = {"VP", "traditional"};
        rbs_series_style ls[2] = {rbs_plot_method_style(RBS_METHOD_VP), rbs_plot_method_style(RBS_METHOD_TRAD)};
        ls[0].line_width = ls[1].line_width = 0;
        TRY(rbs_plot_legend(&bx, labels, ls, 2, 0, err));
    }
    TRY(rbs_plot_axes_frame(&bx, err));
    return rbs_plot_check(cr, "campbell", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* 7. event table                                                                                   */

static int paper_variant(const rbs_results *r)
{
    return !strcmp(r->variant_name, "paper-geometry");
}

int rbs_figures_events(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err)
{
    white(cr, x, y, w, h);
    int paper = paper_variant(r);
    static const char *const ROWS[RBS_NEVENTS] = {"first critical speed", "bifurcation point", "oil-film instability",
                                            "linear stability threshold"};
    const char *head[6] = {"event [rad/s]", "VP", "traditional", "VP − trad.", "paper VP", "paper trad."};
    int ncol = paper ? 6 : 4;
    double colw[6];
    colw[0] = w * (paper ? 0.32 : 0.40);
    for (int c = 1; c < ncol; c++)
        colw[c] = (w - colw[0]) / (ncol - 1);
    double rh = fmin(h / (RBS_NEVENTS + 2), 18);
    double cy = y + 4;
    cairo_save(cr);
    cairo_set_line_width(cr, 0.6);
    cairo_set_source_rgb(cr, 0.13, 0.13, 0.13);
    cairo_move_to(cr, x, cy);
    cairo_line_to(cr, x + w, cy);
    cairo_move_to(cr, x, cy + rh);
    cairo_line_to(cr, x + w, cy + rh);
    cairo_move_to(cr, x, cy + rh * (RBS_NEVENTS + 1));
    cairo_line_to(cr, x + w, cy + rh * (RBS_NEVENTS + 1));
    cairo_stroke(cr);
    cairo_restore(cr);
    double cx = x;
    for (int c = 0; c < ncol; c++) {
        rbs_rgb col = c == 1 ? rbs_plot_method_color(RBS_METHOD_VP) : c == 2 ? rbs_plot_method_color(RBS_METHOD_TRAD) : INK;
        char mk[96];
        snprintf(mk, sizeof mk, "<b>%s</b>", head[c]);
        TRY(rbs_plot_text(cr, c == 0 ? cx + 3 : cx + colw[c] - 3, cy + rh / 2, mk, RBS_PLOT_LABEL_PT, c == 0 ? 0 : 1, 0.5,
                          0, col, NULL, err));
        cx += colw[c];
    }
    const rbs_method_result *v = meth(r, RBS_METHOD_VP), *t = meth(r, RBS_METHOD_TRAD);
    for (int e = 0; e < RBS_NEVENTS; e++) {
        double ry = cy + rh * (e + 1) + rh / 2;
        double vals[6] = {0, v ? v->events[e].value : NAN, t ? t->events[e].value : NAN, NAN,
                          rbs_figures_paper_value(e, RBS_METHOD_VP), rbs_figures_paper_value(e, RBS_METHOD_TRAD)};
        vals[3] = vals[1] - vals[2];
        cx = x;
        for (int c = 0; c < ncol; c++) {
            char txt[64];
            if (c == 0)
                snprintf(txt, sizeof txt, "%s", ROWS[e]);
            else if (!isfinite(vals[c]))
                snprintf(txt, sizeof txt, c >= 4 ? "—" : (c == 3 ? "—" : "absent"));
            else if (c == 3) {
                char n[32];
                rbs_plot_format(n, sizeof n, vals[c], 1);
                snprintf(txt, sizeof txt, "%s%s", vals[c] > 0 ? "+" : "", n);
            } else
                rbs_plot_format(txt, sizeof txt, vals[c], c >= 4 ? 0 : 1);
            TRY(rbs_plot_text(cr, c == 0 ? cx + 3 : cx + colw[c] - 3, ry, txt, RBS_PLOT_LABEL_PT, c == 0 ? 0 : 1, 0.5, 0,
                              INK, NULL, err));
            cx += colw[c];
        }
    }
    return rbs_plot_check(cr, "event table", err);
}

/* ------------------------------------------------------------------------------------------------ */
/* registry                                                                                         */

static const char *const ALLOWED =
    "bifurcation bifurcation-vp bifurcation-traditional amplitude cascade cascade-y1 cascade-y2 cascade-vp "
    "cascade-traditional cascade-y1-vp cascade-y2-vp cascade-y1-traditional cascade-y2-traditional spectrum-map "
    "spectrum-map-y1 spectrum-map-y2 speed-panels speed-panels-vp speed-panels-traditional surfaces campbell events";

const char *rbs_figures_allowed(void)
{
    return ALLOWED;
}

int rbs_figures_known(const char *name)
{
    size_t L = strlen(name);
    const char *p = ALLOWED;
    while (*p) {
        const char *q = strchr(p, ' ');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        if (n == L && !strncmp(p, name, n))
            return 1;
        p += n;
        if (*p == ' ')
            p++;
    }
    if (!strncmp(name, "speed-vp-", 9) || !strncmp(name, "speed-traditional-", 18))
        return 1;
    return 0;
}

static int has_spectra(const rbs_results *r, int method)
{
    const rbs_method_result *m = meth(r, method);
    if (!m)
        return 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (m->speeds[i].n_spectrum >= 2)
            return 1;
    return 0;
}

static int add(rbs_figure *out, size_t cap, size_t *n, int kind, int method, int coord, size_t hist, const char *id,
               const char *title, rbs_error *err)
{
    if (*n >= cap)
        return rbs_error_set(err, RBS_EINVAL, "too many figures (at most %zu)", cap);
    /* no duplicates: a template naming a figure twice gets it once */
    for (size_t i = 0; i < *n; i++)
        if (!strcmp(out[i].id, id))
            return RBS_OK;
    rbs_figure *f = &out[(*n)++];
    memset(f, 0, sizeof *f);
    f->kind = kind;
    f->method = method;
    f->coord = coord;
    f->hist = hist;
    snprintf(f->id, sizeof f->id, "%s", id);
    snprintf(f->title, sizeof f->title, "%s", title);
    return RBS_OK;
}

int rbs_figures_expand(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    if (!rbs_figures_known(name))
        return rbs_error_set(err, RBS_EINVAL, "unknown figure \"%s\"; allowed: %s", name, ALLOWED);
    static const int MO[2] = {RBS_METHOD_VP, RBS_METHOD_TRAD};
    char id[64], title[200];
    if (!strncmp(name, "bifurcation", 11)) {
        for (int k = 0; k < 2; k++) {
            const char *mn = rbs_method_name(MO[k]);
            if (!meth(r, MO[k]) || !r->methods[MO[k]].n_speeds || (name[11] == '-' && strcmp(name + 12, mn)))
                continue;
            snprintf(id, sizeof id, "bifurcation-%s", mn);
            snprintf(title, sizeof title, "Bifurcation maps, %s method", rbs_figures_method_label(MO[k]));
            TRY(add(out, cap, n, RBS_FIG_BIFURCATION, MO[k], 0, 0, id, title, err));
        }
    } else if (!strcmp(name, "amplitude")) {
        TRY(add(out, cap, n, RBS_FIG_AMPLITUDE, -1, 0, 0, "amplitude", "Amplitude against speed", err));
    } else if (!strncmp(name, "cascade", 7)) {
        for (int c = 0; c < 2; c++)
            for (int k = 0; k < 2; k++) {
                const char *mn = rbs_method_name(MO[k]);
                if (!has_spectra(r, MO[k]))
                    continue;
                snprintf(id, sizeof id, "cascade-y%d-%s", c + 1, mn);
                const char *rest = name + 7;
                int ok = !*rest || (!strncmp(rest, "-y1", 3) && c == 0 && (!rest[3] || !strcmp(rest + 4, mn))) ||
                         (!strncmp(rest, "-y2", 3) && c == 1 && (!rest[3] || !strcmp(rest + 4, mn))) ||
                         (rest[0] == '-' && !strcmp(rest + 1, mn));
                if (!ok)
                    continue;
                snprintf(title, sizeof title, "Cascade of Y%d (%s), %s method", c + 1, c ? "journal" : "disk",
                         rbs_figures_method_label(MO[k]));
                TRY(add(out, cap, n, RBS_FIG_CASCADE, MO[k], c, 0, id, title, err));
            }
    } else if (!strncmp(name, "spectrum-map", 12)) {
        for (int c = 0; c < 2; c++) {
            if ((name[12] && (name[14] - '1') != c) || (!has_spectra(r, RBS_METHOD_VP) && !has_spectra(r, RBS_METHOD_TRAD)))
                continue;
            snprintf(id, sizeof id, "spectrum-map-y%d", c + 1);
            snprintf(title, sizeof title, "Spectrum map of Y%d (%s), both methods", c + 1, c ? "journal" : "disk");
            TRY(add(out, cap, n, RBS_FIG_SPECTRUM_MAP, -1, c, 0, id, title, err));
        }
    } else if (!strncmp(name, "speed-", 6)) {
        int only = -1;
        double want = NAN;
        if (!strcmp(name, "speed-panels-vp"))
            only = RBS_METHOD_VP;
        else if (!strcmp(name, "speed-panels-traditional"))
            only = RBS_METHOD_TRAD;
        else if (strcmp(name, "speed-panels")) {
            only = !strncmp(name, "speed-vp-", 9) ? RBS_METHOD_VP : RBS_METHOD_TRAD;
            const char *num = name + (only == RBS_METHOD_VP ? 9 : 18);
            char *end = NULL;
            want = strtod(num, &end);
            if (end == num || *end)
                return rbs_error_set(err, RBS_EINVAL, "figure \"%s\": expected speed-<method>-<speed>", name);
        }
        for (int k = 0; k < 2; k++) {
            const rbs_method_result *m = meth(r, MO[k]);
            if (!m || (only >= 0 && only != MO[k]))
                continue;
            /* histories in ascending speed order */
            size_t ord[64], no = 0;
            for (size_t i = 0; i < m->n_hist && no < 64; i++)
                ord[no++] = i;
            for (size_t i = 1; i < no; i++)
                for (size_t j = i; j > 0 && m->hist[ord[j - 1]].speed > m->hist[ord[j]].speed; j--) {
                    size_t tt = ord[j];
                    ord[j] = ord[j - 1];
                    ord[j - 1] = tt;
                }
            for (size_t i = 0; i < no; i++) {
                const rbs_history *H = &m->hist[ord[i]];
                if ((isfinite(want) && fabs(H->speed - want) > 0.05) || H->n < 2 || !H->data || !m->n_speeds)
                    continue;
                char sp[32], role[256];
                fmt_speed(sp, sizeof sp, H->speed);
                snprintf(id, sizeof id, "speed-%s-%s", rbs_method_name(MO[k]), sp);
                rbs_figures_history_role(r, MO[k], ord[i], role, sizeof role);
                snprintf(title, sizeof title, "Ω = %s rad/s, %s method (%s)", sp, rbs_figures_method_label(MO[k]), role);
                TRY(add(out, cap, n, RBS_FIG_SPEED, MO[k], 0, ord[i], id, title, err));
            }
        }
    } else if (!strcmp(name, "surfaces")) {
        if (r->n_samples >= RBS_RBF_MIN_POINTS && r->samples)
            TRY(add(out, cap, n, RBS_FIG_SURFACES, -1, 0, 0, "surfaces", "RBF response surfaces of the VP inputs", err));
    } else if (!strcmp(name, "campbell")) {
        int has = 0;
        for (int k = 0; k < 2; k++)
            if (meth(r, k) && r->methods[k].modes)
                has = 1;
        if (has)
            TRY(add(out, cap, n, RBS_FIG_CAMPBELL, -1, 0, 0, "campbell", "Campbell and stability diagram", err));
    } else if (!strcmp(name, "events")) {
        TRY(add(out, cap, n, RBS_FIG_EVENTS, -1, 0, 0, "events", "Event comparison table", err));
    }
    return RBS_OK;
}

int rbs_figures_all(const rbs_results *r, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    static const char *const ALL[] = {"events",  "bifurcation", "amplitude", "cascade", "spectrum-map",
                                "speed-panels", "surfaces", "campbell"};
    *n = 0;
    for (size_t i = 0; i < sizeof ALL / sizeof ALL[0]; i++)
        TRY(rbs_figures_expand(r, ALL[i], out, cap, n, err));
    return RBS_OK;
}

double rbs_figure_height(const rbs_results *r, const rbs_figure *f, double w)
{
    (void)r;
    switch (f->kind) {
    case RBS_FIG_BIFURCATION: return w * 0.78;
    case RBS_FIG_AMPLITUDE: return w * 0.80;
    case RBS_FIG_CASCADE: return w * 0.72;
    case RBS_FIG_SPECTRUM_MAP: return w < 380 ? w * 1.3 : w * 0.46;
    case RBS_FIG_SPEED: return speed_height(w);
    case RBS_FIG_SURFACES: return w < 380 ? w * 1.8 : w * 0.42;
    case RBS_FIG_CAMPBELL: return w * 0.95;
    case RBS_FIG_EVENTS: return 8 + 18 * (RBS_NEVENTS + 1) + 4;
    default: return w * 0.6;
    }
}

int rbs_figure_draw(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                    rbs_error *err)
{
    switch (f->kind) {
    case RBS_FIG_BIFURCATION: return rbs_figures_bifurcation(cr, x, y, w, h, r, f->method, err);
    case RBS_FIG_AMPLITUDE: return rbs_figures_amplitude(cr, x, y, w, h, r, err);
    case RBS_FIG_CASCADE: return rbs_figures_cascade(cr, x, y, w, h, r, f->method, f->coord, err);
    case RBS_FIG_SPECTRUM_MAP: return rbs_figures_spectrum_map(cr, x, y, w, h, r, f->coord, err);
    case RBS_FIG_SPEED: return rbs_figures_speed_panels(cr, x, y, w, h, r, f->method, f->hist, err);
    case RBS_FIG_SURFACES: return rbs_figures_surfaces(cr, x, y, w, h, r, err);
    case RBS_FIG_CAMPBELL: return rbs_figures_campbell(cr, x, y, w, h, r, err);
    case RBS_FIG_EVENTS: return rbs_figures_events(cr, x, y, w, h, r, err);
    default: return rbs_error_set(err, RBS_EINVAL, "unknown figure kind %d", f->kind);
    }
}

/* ------------------------------------------------------------------------------------------------ */
/* captions                                                                                         */

static void sim_text(const rbs_results *r, char *buf, size_t len)
{
    unsigned kept = r->revolutions > r->transient ? r->revolutions - r->transient : 0;
    char tol[32];
    snprintf(tol, sizeof tol, "%.0e", r->tolerance);
    snprintf(buf, len,
             "Variant %s; sweep %g–%g rad/s in steps of %g rad/s, %s; %u revolutions per speed, the first %u "
             "discarded as transient%s, %u sampled; Dormand–Prince 5(4), relative tolerance %s.",
             r->variant_name, r->start, r->stop, r->step, rbs_figures_mode_text(r->mode), r->revolutions, r->transient,
             r->early_exit ? " (or fewer: the transient ends early once successive Poincaré points agree to 1e-9)"
                           : "",
             kept, tol);
}

void rbs_figure_caption(const rbs_results *r, const rbs_figure *f, char *buf, size_t len)
{
    char sim[600], what[1400];
    sim_text(r, sim, sizeof sim);
    const char *ml = f->method >= 0 ? rbs_figures_method_label(f->method) : "VP and traditional";
    switch (f->kind) {
    case RBS_FIG_BIFURCATION: {
        const rbs_method_result *m = meth(r, f->method);
        char ev[400] = "";
        if (m) {
            char a[32], b[32], c[32];
            fmt_speed(a, sizeof a, m->events[RBS_EV_CRITICAL].value);
            fmt_speed(b, sizeof b, m->events[RBS_EV_BIFURCATION].value);
            fmt_speed(c, sizeof c, m->events[RBS_EV_OIL_WHIRL].value);
            snprintf(ev, sizeof ev, " Vertical lines: critical speed %s, bifurcation point %s, oil whirl %s rad/s.", a,
                     b, c);
        }
        snprintf(what, sizeof what,
                 "Bifurcation maps, %s method: Poincaré-sampled (once per revolution, t = 2πk/Ω) displacements "
                 "x1 = X1/C, y1 = Y1/C of the disk and x2 = X2/c, y2 = Y2/c of the journal against speed; one dot "
                 "per kept revolution (cf. paper Fig. %s).%s",
                 ml, f->method == RBS_METHOD_VP ? "10" : "11", ev);
        break;
    }
    case RBS_FIG_AMPLITUDE:
        snprintf(what, sizeof what,
                 "Vertical amplitude (half peak-to-peak over the kept window, clearance units) of the disk (Y1/C) "
                 "and journal (Y2/c) against speed, with the synchronous 1× component as a second curve "
                 "(triangles); VP solid blue with filled markers, traditional dashed orange with open markers; "
                 "first critical speeds marked.");
        break;
    case RBS_FIG_CASCADE:
        snprintf(what, sizeof what,
                 "Cascade (waterfall) of the %s vertical displacement %s, %s method: amplitude spectrum (Hann "
                 "window, mean removed, FFT of the kept window at %u samples per revolution) against frequency "
                 "as order f/f_rot, one trace per speed, hidden lines removed; dashed lines at 0.5×, 1× and 2× "
                 "(cf. paper Fig. %s).",
                 f->coord ? "journal" : "disk", f->coord ? "Y2/c" : "Y1/C", ml, r->spectrum_spr,
                 f->method == RBS_METHOD_VP ? "12" : "13");
        break;
    case RBS_FIG_SPECTRUM_MAP:
        snprintf(what, sizeof what,
                 "Spectrum map of %s (%s): speed × order, colour = amplitude on a log scale (five decades), both "
                 "methods on the same colour scale; dashed white lines at 0.5×, 1×, 2×; the solid white curve is "
                 "the lowest damped natural frequency of the linearised model as an order (ω_d/Ω), so a whirl "
                 "locking onto it shows as a band following that curve.",
                 f->coord ? "Y2/c" : "Y1/C", f->coord ? "journal" : "disk");
        break;
    case RBS_FIG_SPEED: {
        const rbs_method_result *m = meth(r, f->method);
        const rbs_history *H = m && f->hist < m->n_hist ? &m->hist[f->hist] : NULL;
        char role[256] = "", sp[32] = "";
        rbs_figures_history_role(r, f->method, f->hist, role, sizeof role);
        if (H)
            fmt_speed(sp, sizeof sp, H->speed);
        const char *motion = "";
        int period = 0;
        if (m && H) {
            const rbs_speed_result *s = &m->speeds[nearest_speed(m, H->speed)];
            motion = rbs_motion_name(s->motion);
            period = s->motion == RBS_MOTION_PERIODN ? s->period : 0;
        }
        char mot[64];
        if (period)
            snprintf(mot, sizeof mot, "period-%d", period);
        else
            snprintf(mot, sizeof mot, "%s", motion);
        snprintf(what, sizeof what,
                 "Ω = %s rad/s (%.0f rpm; %s), %s method, motion classified %s: (a, b) time histories of y1, y2 "
                 "over the last %zu stored revolutions (from revolution %u) with once-per-revolution marks; "
                 "(c, g) orbits with the clearance circle (r = 1), keyphasor dots, static equilibrium (red +) and "
                 "the direction of precession; (d, h) phase portraits y–ẏ (ẏ = dy/d(Ωt)); (e, i) Poincaré maps; "
                 "(f, j) amplitude spectra (cf. paper Figs 14–16).",
                 sp, H ? H->speed * 30.0 / M_PI : 0.0, role, ml, mot,
                 H && H->spr ? H->n / H->spr : (size_t)0, H ? H->rev0 : 0u);
        break;
    }
    case RBS_FIG_SURFACES: {
        char tr[200] = "";
        double vz = rbs_figures_param(r, "traditional", "v_z"), z = rbs_figures_param(r, "traditional", "z"),
               t0 = rbs_figures_param(r, "traditional", "tau0"), b = rbs_figures_param(r, "traditional", "b");
        snprintf(tr, sizeof tr, "The traditional method uses the constants v_z = %g m/s, z = %g and τ = %g (1 − ε)^%g.",
                 vz, z, t0, b);
        snprintf(what, sizeof what,
                 "RBF response surfaces (kernel %s) of (a) the axial velocity v_z, (b) the inlet loss z and (c) the "
                 "circumferential velocity ratio τ over eccentricity ε and speed ω = Ω/Ω_ref, rebuilt from the %zu "
                 "samples (circles)%s; white contour lines. Leave-one-out error (rms / max): v_z %.3g / %.3g m/s, "
                 "z %.3g / %.3g, τ %.3g / %.3g. %s (cf. paper Fig. 8).",
                 r->kernel, r->n_samples, r->samples_stand_in ? " — a stand-in, not CFD" : "", r->loo_rms[0],
                 r->loo_max[0], r->loo_rms[1], r->loo_max[1], r->loo_rms[2], r->loo_max[2], tr);
        break;
    }
    case RBS_FIG_CAMPBELL:
        snprintf(what, sizeof what,
                 "Linear stability of the model linearised at the static equilibrium at each speed: (a) damped "
                 "natural frequencies ω_d against speed coloured by log decrement δ (VP filled circles, "
                 "traditional open squares, unstable modes ringed), with the 1× and 0.5× lines; (b) log "
                 "decrement of each mode with the zero line; dashed vertical lines: the threshold speed where the "
                 "least stable mode crosses δ = 0.");
        break;
    case RBS_FIG_EVENTS:
        snprintf(what, sizeof what, "Events of both methods [rad/s]%s.",
                 paper_variant(r) ? " with the paper's Table 2 as a reference" : "");
        break;
    default: snprintf(what, sizeof what, "%s", f->title);
    }
    if (f->kind == RBS_FIG_SURFACES || f->kind == RBS_FIG_EVENTS)
        snprintf(buf, len, "%s", what);
    else
        snprintf(buf, len, "%s %s", what, sim);
}
