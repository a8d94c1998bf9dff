/* fig_spectra.c — FFT cascades (paper Figs 12-13) and spectrum heat maps (rbs/fig_spectra.h).
 *
 * Method: the cascade is a hidden-line waterfall (rbs_plot_waterfall) of the stored amplitude spectra,
 * one trace per speed in ascending speed order, orders up to 3× with dashed 0.5×, 1×, 2× lines. The
 * spectrum map puts speed × order on a log colour scale (five decades below the largest component of
 * both methods) with the damped natural frequency of the least-stable mode (smallest log decrement) of the
 * linearised model as an order: the mode a self-excited whirl locks onto, not merely the lowest one (which
 * drops to an overdamped pair's frequency where one appears). The cascade's height scale is common to both
 * methods, so the VP and traditional cascades of one coordinate can be compared.
 * The full-spectrum cascade (issue 23) draws the stored full spectra of x + iy (rbs_spectrum_full: forward
 * whirl at positive orders, reverse at negative) from −2.5× to +2.5× with order lines at ±0.5×, ±1×, ±2×,
 * the height scale common to both methods of one coordinate.
 * References: the paper Figs 12-13; Bently Nevada cascade (full spectrum) conventions as summarised in
 * doc/method.md §6.1. */
#include "rbs/fig_spectra.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/figkit.h"
#include "rbs/plot.h"

static double spectrum_max_order(const rbs_results *r, const rbs_method_result *m)
{
    size_t nb = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (m->speeds[i].n_spectrum > nb)
            nb = m->speeds[i].n_spectrum;
    double top = nb > 0 ? r->spectrum_order_step * (double)(nb - 1) : 3.0;
    return top > 0 ? top : 3.0;
}

/* A cascade's title over its waterfall in the box (x, y, w, h) [pt]: the cascades and the full cascades. */
static int titled_waterfall(rbs_canvas *cv, double x, double y, double w, double h, const char *title,
                            const rbs_waterfall *wf, rbs_error *err)
{
    double tw, th;
    int st = rbs_plot_text_size(cv, title, RBS_PLOT_TITLE_PT, &tw, &th, err);
    if (st == RBS_OK)
        st = rbs_plot_text_fit(cv, x + 2, y + 2, title, RBS_PLOT_TITLE_PT, w - 4, 0, 0, RBS_FIGKIT_INK, err);
    if (st == RBS_OK)
        st = rbs_plot_waterfall(cv, x, y + th + 4, w, h - th - 4, wf, err);
    return st;
}

static int draw_cascade(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f, rbs_error *err)
{
    int method = f->method, coord = f->coord;
    const rbs_method_result *m = rbs_figkit_method(r, method);
    if (!m)
        return rbs_error_set(err, RBS_EINVAL, "cascade: method %s not in the results", rbs_method_name(method));
    rbs_figkit_white(cv, x, y, w, h);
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
    /* height scale common to both methods (the largest component up to the drawn order) */
    double xmax = fmin(spectrum_max_order(r, m), 3.0), vmax = 0;
    double ostep = r->spectrum_order_step > 0 ? r->spectrum_order_step : 1.0 / (double)nb;
    for (int mk = 0; mk < 2; mk++) {
        const rbs_method_result *mm = rbs_figkit_method(r, mk);
        for (size_t i = 0; mm && i < mm->n_speeds; i++) {
            const double *sp = coord ? mm->speeds[i].spectrum_y2 : mm->speeds[i].spectrum_y1;
            for (size_t b = 0; sp && b < mm->speeds[i].n_spectrum && ostep * (double)b <= xmax + 1e-9; b++)
                if (isfinite(sp[b]))
                    vmax = fmax(vmax, sp[b]);
        }
    }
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
        .dx = ostep,
        .xmax = xmax,
        .vmax = vmax,
        .xlabel = "f / f<sub>rot</sub>  (order)",
        .dlabel = "Ω [rad/s]",
        .vlabel = vlabel,
        .order_x = ORD,
        .order_label = OL,
        .n_orders = 3,
        .color = rbs_figkit_method_color(method),
        .depth_dx = 0.22,
        .depth_dy = 0.6,
    };
    /* issue 23: the nightly's regressed cascade against the baseline (f->overlay): the baseline's dominant
     * sub-synchronous line at each of its speeds, on the floor over the current traces, so the onset speed
     * and the whirl ratio of the baseline are read at the current cascade's scale */
    double *tr = NULL;
    const rbs_method_result *bm = f->overlay ? rbs_figkit_method(f->overlay, method) : NULL;
    if (bm && bm->n_speeds) {
        tr = malloc(2 * bm->n_speeds * sizeof *tr);
        if (!tr) {
            free(d);
            free(v);
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        }
        size_t k = 0;
        double bstep = f->overlay->spectrum_order_step > 0 ? f->overlay->spectrum_order_step : ostep;
        for (const rbs_speed_result *s = rbs_analysis_next_speed(bm, -INFINITY); s; s = rbs_analysis_next_speed(bm, s->speed)) {
            tr[k] = rbs_analysis_subsync_line(s, coord, bstep, NULL);
            tr[bm->n_speeds + k] = s->speed;
            k++;
        }
        wf.n_track = k;
        wf.track_x = tr;
        wf.track_d = tr + bm->n_speeds;
        wf.track_color = RBS_FIGKIT_BASELINE.color;
    }
    char title[240];
    snprintf(title, sizeof title, "%s method: cascade of %s%s", rbs_figkit_method_label(method),
             coord ? "Y<sub>2</sub> (journal)" : "Y<sub>1</sub> (disk)",
             tr ? "; grey ○ on the floor: the baseline's sub-synchronous line" : "");
    int st = titled_waterfall(cv, x, y, w, h, title, &wf, err);
    free(tr);
    free(d);
    free(v);
    return st ? st : rbs_plot_check(cv, "cascade", err);
}

/* The spectra of method m as a heat map on ax (x = speed, y = order, nbd bins), colour range zmin..zmax. */
static int map_heat(rbs_axes *ax, const rbs_results *r, const rbs_method_result *m, int coord, size_t nbd,
                    double zmin, double zmax, rbs_error *err)
{
    size_t ns = m->n_speeds;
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
        int st = rbs_plot_heatmap(ax, z, ns, nbd, s0, s1, 0, r->spectrum_order_step * (double)(nbd - 1), zmin,
                                  zmax, 1, 0, err);
        free(z);
        if (st)
            return st;
    }
    return RBS_OK;
}

double rbs_fig_spectra_least_stable_wd(const rbs_modes *md)
{
    if (!md)
        return NAN;
    size_t n = md->n < 6 ? md->n : 6, best = n;
    for (size_t j = 0; j < n; j++)
        if (isfinite(md->wd[j]) && isfinite(md->logdec[j]) && (best == n || md->logdec[j] < md->logdec[best]))
            best = j;
    return best < n ? md->wd[best] : NAN;
}

/* Dashed order lines at 0.5×, 1×, 2× and the least-stable mode's damped natural frequency as an order
 * (ω_d/Ω of the mode with the smallest log decrement); the caller clips to the plot area. */
static void map_overlays(rbs_canvas *cv, rbs_axes *ax, const rbs_method_result *m)
{
    size_t ns = m->n_speeds;
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.5);
    double dash[2] = {2, 2};
    rbs_canvas_set_dash(cv, dash, 2, 0);
    rbs_canvas_set_rgba(cv, 1, 1, 1, 0.8);
    static const double ORD[3] = {0.5, 1, 2};
    for (int o = 0; o < 3; o++) {
        rbs_canvas_move_to(cv, ax->plot.x, rbs_plot_py(ax, ORD[o]));
        rbs_canvas_line_to(cv, ax->plot.x + ax->plot.w, rbs_plot_py(ax, ORD[o]));
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    if (m->modes) {
        double *sx = malloc(ns * sizeof *sx), *oy = malloc(ns * sizeof *oy);
        if (sx && oy) {
            for (size_t i = 0; i < ns; i++) {
                sx[i] = m->speeds[i].speed;
                oy[i] = sx[i] > 0 ? rbs_fig_spectra_least_stable_wd(&m->modes[i]) / sx[i] : NAN;
            }
            rbs_series_style ls = {{1, 1, 1}, 0.7, 0, RBS_MARK_NONE, 0, 0, 0.9};
            rbs_plot_line(ax, sx, oy, ns, 1, &ls);
        }
        free(sx);
        free(oy);
    }
}

static int draw_map(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f, rbs_error *err)
{
    int coord = f->coord;
    rbs_figkit_white(cv, x, y, w, h);
    /* common colour range over both methods: decades below the largest component */
    double zmax = 0;
    for (int k = 0; k < 2; k++) {
        const rbs_method_result *m = rbs_figkit_method(r, k);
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
    const rbs_method_result *present[RBS_MAX_METHODS];
    int nm = (int)rbs_results_ranked(r, present, RBS_MAX_METHODS); /* a panel per method present */
    int stack = w < RBS_FIGURE_NARROW_PT;
    double pw = stack ? w - cbw : (w - cbw) / (nm > 0 ? nm : 1), ph = stack ? h / (nm > 0 ? nm : 1) : h;
    int slot = 0;
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_report_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, method);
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
        rbs_plot_axes_init(&ax, cv, stack ? x : x + slot * pw, stack ? y + slot * ph : y, pw, ph);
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
        snprintf(title, sizeof title, "%s: %s", rbs_figkit_method_label(method),
                 coord ? "Y<sub>2</sub> spectrum (journal)" : "Y<sub>1</sub> spectrum (disk)");
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", "f / f<sub>rot</sub>", title);
        ax.grid = 0;
        RBS_FIGKIT_TRY(rbs_plot_axes_layout(&ax, err));
        RBS_FIGKIT_TRY(map_heat(&ax, r, m, coord, nbd, zmin, zmax, err));
        rbs_plot_clip(&ax);
        map_overlays(cv, &ax, m);
        rbs_plot_unclip(&ax);
        RBS_FIGKIT_TRY(rbs_figkit_operating_dark(&ax, r, err)); /* operating range, trip speed (on the dark map) */
        static const double ORD[3] = {0.5, 1, 2};
        for (int o = 0; o < 3; o++) {
            static const char *const OL[3] = {"0.5×", "1×", "2×"};
            double Y = rbs_plot_py(&ax, ORD[o]);
            if (Y > ax.plot.y + 4)
                RBS_FIGKIT_TRY(rbs_plot_text(cv, ax.plot.x + 2, Y - 1, OL[o], RBS_PLOT_TICK_PT, 0, 1, 0, (rbs_rgb){1, 1, 1}, NULL, err));
        }
        RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
        if (slot == nm) {
            double cby = stack ? y + h * 0.25 : ax.plot.y, cbh = stack ? h * 0.5 : ax.plot.h;
            RBS_FIGKIT_TRY(rbs_plot_colorbar(cv, x + w - cbw + 6, cby, cbw - 6, cbh, zmin, zmax, 1,
                                  coord ? "amplitude Y<sub>2</sub>/c" : "amplitude Y<sub>1</sub>/C", err));
        }
    }
    return rbs_plot_check(cv, "spectrum map", err);
}

static int expand_cascade(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                          rbs_error *err)
{
    char id[64], title[200];
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < rbs_figkit_nmethods(); k++) {
            const char *mn = rbs_method_name(rbs_figkit_report_id(k));
            if (!rbs_figkit_has_spectra(r, rbs_figkit_report_id(k)))
                continue;
            snprintf(id, sizeof id, "cascade-y%d-%s", c + 1, mn);
            const char *rest = name + 7;
            int ok = !*rest || (!strncmp(rest, "-y1", 3) && c == 0 && (!rest[3] || !strcmp(rest + 4, mn))) ||
                     (!strncmp(rest, "-y2", 3) && c == 1 && (!rest[3] || !strcmp(rest + 4, mn))) ||
                     (rest[0] == '-' && !strcmp(rest + 1, mn));
            if (!ok)
                continue;
            snprintf(title, sizeof title, "Cascade of Y%d (%s), %s method", c + 1, c ? "journal" : "disk",
                     rbs_figkit_method_label(rbs_figkit_report_id(k)));
            RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_CASCADE, rbs_figkit_report_id(k), c, 0, id, title, err));
        }
    return RBS_OK;
}

static int expand_map(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    char id[64], title[200];
    for (int c = 0; c < 2; c++) {
        if ((name[12] && (name[14] - '1') != c) ||
            !rbs_figkit_any_spectra(r))
            continue;
        snprintf(id, sizeof id, "spectrum-map-y%d", c + 1);
        snprintf(title, sizeof title, "Spectrum map of Y%d (%s), both methods", c + 1, c ? "journal" : "disk");
        RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_SPECTRUM_MAP, -1, c, 0, id, title, err));
    }
    return RBS_OK;
}

#define FULL_XMAX 2.5 /* the full cascade's orders: −FULL_XMAX .. FULL_XMAX */

static int draw_full_cascade(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                             const rbs_figure *f, rbs_error *err)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    if (!m)
        return rbs_error_set(err, RBS_EINVAL, "full cascade: method %s not in the results", rbs_method_name(f->method));
    rbs_figkit_white(cv, x, y, w, h);
    const double ostep = r->spectrum_order_step;
    if (!(ostep > 0))
        return rbs_error_set(err, RBS_EINVAL, "full cascade: no spectrum order step in the results");
    /* bins drawn: |order| <= FULL_XMAX, i.e. half = floor(FULL_XMAX / ostep) on each side of 0× */
    const size_t half = (size_t)floor(FULL_XMAX / ostep + 1e-9), nb = 2 * half + 1;
    size_t ns = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        ns += m->speeds[i].n_fullspec > 0 && isfinite(m->speeds[i].speed);
    if (ns == 0)
        return rbs_error_set(err, RBS_EINVAL, "full cascade: no full spectra in the results");
    double *d = malloc(ns * sizeof *d), *v = malloc(ns * nb * sizeof *v);
    if (!d || !v) {
        free(d);
        free(v);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    /* one trace per speed with a full spectrum, ascending (selection of the next larger speed) */
    size_t n = 0;
    double last = -INFINITY;
    for (;;) {
        const rbs_speed_result *s = NULL;
        for (size_t i = 0; i < m->n_speeds; i++) {
            const rbs_speed_result *c = &m->speeds[i];
            if (c->n_fullspec && isfinite(c->speed) && c->speed > last && (!s || c->speed < s->speed))
                s = c;
        }
        if (!s)
            break;
        last = s->speed;
        const double *fs = f->coord ? s->fullspec_journal : s->fullspec_disk;
        const long mid = (long)s->n_spectrum - 1;
        d[n] = s->speed;
        for (size_t b = 0; b < nb; b++) {
            const long j = mid + (long)b - (long)half;
            v[n * nb + b] = fs && j >= 0 && j < (long)s->n_fullspec ? fs[j] : NAN;
        }
        n++;
    }
    /* height scale common to both methods of this coordinate */
    double vmax = 0;
    for (int mk = 0; mk < 2; mk++) {
        const rbs_method_result *mm = rbs_figkit_method(r, mk);
        for (size_t i = 0; mm && i < mm->n_speeds; i++) {
            const rbs_speed_result *s = &mm->speeds[i];
            const double *fs = f->coord ? s->fullspec_journal : s->fullspec_disk;
            const long mid = (long)s->n_spectrum - 1;
            for (size_t j = 0; fs && j < s->n_fullspec; j++)
                if (labs((long)j - mid) <= (long)half && isfinite(fs[j]))
                    vmax = fmax(vmax, fs[j]);
        }
    }
    static const double ORD[6] = {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0};
    static const char *const OL[6] = {"−2×", "−1×", "−0.5×", "0.5×", "1×", "2×"};
    rbs_waterfall wf = {
        .n = n,
        .nb = nb,
        .d = d,
        .v = v,
        .x0 = -(double)half * ostep,
        .dx = ostep,
        .xmax = (double)half * ostep,
        .vmax = vmax,
        .xlabel = "f / f<sub>rot</sub>  (reverse &lt; 0 &lt; forward)",
        .dlabel = "Ω [rad/s]",
        .vlabel = f->coord ? "|x<sub>2</sub>+iy<sub>2</sub>|/c" : "|x<sub>1</sub>+iy<sub>1</sub>|/C",
        .order_x = ORD,
        .order_label = OL,
        .n_orders = 6,
        .color = rbs_figkit_method_color(f->method),
        .depth_dx = 0.22,
        .depth_dy = 0.6,
    };
    char title[160];
    snprintf(title, sizeof title, "%s method: full spectrum of %s", rbs_figkit_method_label(f->method),
             f->coord ? "x<sub>2</sub> + iy<sub>2</sub> (journal)" : "x<sub>1</sub> + iy<sub>1</sub> (disk)");
    int st = titled_waterfall(cv, x, y, w, h, title, &wf, err);
    free(d);
    free(v);
    return st ? st : rbs_plot_check(cv, "full cascade", err);
}

static int has_full_spectra(const rbs_results *r, int method)
{
    const rbs_method_result *m = rbs_figkit_method(r, method);
    for (size_t i = 0; m && i < m->n_speeds; i++)
        if (m->speeds[i].n_fullspec >= 3)
            return 1;
    return 0;
}

/* full-cascade[-disk|-journal][-vp|-traditional] */
static int expand_full_cascade(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                               rbs_error *err)
{
    static const char *const CN[2] = {"disk", "journal"};
    const char *rest = name + strlen("full-cascade");
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < rbs_figkit_nmethods(); k++) {
            if (!has_full_spectra(r, rbs_figkit_report_id(k)))
                continue;
            const char *mn = rbs_method_name(rbs_figkit_report_id(k));
            char want_c[64], want_m[64], want_cm[128];
            snprintf(want_c, sizeof want_c, "-%s", CN[c]);
            snprintf(want_m, sizeof want_m, "-%s", mn);
            snprintf(want_cm, sizeof want_cm, "-%s-%s", CN[c], mn);
            if (*rest && strcmp(rest, want_c) && strcmp(rest, want_m) && strcmp(rest, want_cm))
                continue;
            char id[64], title[200];
            snprintf(id, sizeof id, "full-cascade-%s-%s", CN[c], mn);
            snprintf(title, sizeof title, "Full-spectrum cascade of the %s, %s method", CN[c],
                     rbs_figkit_method_label(rbs_figkit_report_id(k)));
            RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_FULL_CASCADE, rbs_figkit_report_id(k), c, 0, id, title, err));
        }
    return RBS_OK;
}

const rbs_figure_kind rbs_fig_spectra_full_cascade = {NULL, expand_full_cascade, NULL, 0.72, draw_full_cascade, 0.80};
const rbs_figure_kind rbs_fig_spectra_cascade = {NULL, expand_cascade, NULL, 0.72, draw_cascade, 0.80};
const rbs_figure_kind rbs_fig_spectra_map = {NULL, expand_map, NULL, 0.46, draw_map, 1.3};
