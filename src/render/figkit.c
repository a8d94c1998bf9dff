/* figkit.c — helpers every figure family shares (rbs/figkit.h): method styles and labels from the method's
 * identity (rbs_method_info: colour, title, rank), drawing and report order by rank, the method lookup,
 * the padded speed axis, event lines and the figure-instance appender.
 *
 * Method: the speed axis is padded by half a step (at least 2 % of the span) and rounded outwards to a
 * multiple of 50 rad/s (10 rad/s for spans up to 400 rad/s); event lines carry "critical", "bifurcation",
 * "oil whirl" labels in the method's colour. References: doc/method.md §6.1 (method styles). */
#include "rbs/figkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/sim.h"

int rbs_figkit_nmethods(void) { return RBS_NMETHODS; }

int rbs_figkit_report_id(int k)
{
    int ids[RBS_NMETHODS];
    const int n = (int)rbs_method_ids_ranked(ids, RBS_NMETHODS);
    return k >= 0 && k < n ? ids[k] : -1;
}

int rbs_figkit_draw_id(int k) { return rbs_figkit_report_id(rbs_figkit_nmethods() - 1 - k); }

int rbs_figkit_rank(int method)
{
    const rbs_method_info *in = rbs_method_info_of(method);
    return in ? in->rank : RBS_NMETHODS;
}

int rbs_figkit_other_method(const char *name, const char *group, int method)
{
    const size_t g = strlen(group);
    if (strncmp(name, group, g) || name[g] != '-')
        return 0;
    const int m = rbs_method_parse(name + g + 1);
    return m >= 0 && m != method;
}

rbs_rgb rbs_figkit_method_color(int method)
{
    const rbs_method_info *in = rbs_method_info_of(method);
    const unsigned c = in ? in->colour : 0x555555u;
    return (rbs_rgb){(double)((c >> 16) & 0xffu) / 255.0, (double)((c >> 8) & 0xffu) / 255.0, (double)(c & 0xffu) / 255.0};
}

rbs_series_style rbs_figkit_method_style(int method)
{
    const int first = rbs_figkit_rank(method) == 0; /* the subject */
    rbs_series_style s;
    s.color = rbs_figkit_method_color(method);
    s.line_width = 1.0;
    s.dashed = !first;
    s.marker = first ? RBS_MARK_CIRCLE : RBS_MARK_SQUARE;
    s.filled = first;
    s.marker_size = 3.2;
    s.alpha = 1.0;
    return s;
}

const char *rbs_figkit_method_label(int method)
{
    const rbs_method_info *in = rbs_method_info_of(method);
    return in ? in->title : "unknown";
}

const char *rbs_figkit_mode_text(const char *mode)
{
    if (!strcmp(mode, "continuation"))
        return "run-up (continuation: each speed starts from the previous speed's last state)";
    if (!strcmp(mode, "coastdown"))
        return "coast-down (from the top speed down, each speed from the previous one's last state)";
    if (!strcmp(mode, "independent"))
        return "independent (each speed from its own static equilibrium)";
    return mode;
}

double rbs_figkit_param(const rbs_results *r, const char *section, const char *key)
{
    for (size_t i = 0; i < r->n_params; i++)
        if (!strcmp(r->params[i].section, section) && !strcmp(r->params[i].key, key) && !r->params[i].text[0])
            return r->params[i].value;
    return NAN;
}

const rbs_method_result *rbs_figkit_method(const rbs_results *r, int method)
{
    return rbs_results_method(r, method);
}

int rbs_figkit_any_spectra(const rbs_results *r)
{
    for (size_t k = 0; k < r->n_methods; k++)
        if (rbs_figkit_has_spectra(r, r->methods[k].method))
            return 1;
    return 0;
}

size_t rbs_figkit_nearest_speed(const rbs_method_result *m, double speed)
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

void rbs_figkit_fmt_speed(char *buf, size_t len, double v)
{
    if (!isfinite(v))
        snprintf(buf, len, "—");
    else if (fabs(v - round(v)) < 0.05)
        snprintf(buf, len, "%.0f", v);
    else
        snprintf(buf, len, "%.1f", v);
}

void rbs_figkit_white(rbs_canvas *cv, double x, double y, double w, double h)
{
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 1, 1, 1);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_fill(cv);
    rbs_canvas_restore(cv);
}

static const char *const EVENT_SHORT[RBS_NEVENTS] = {"critical", "bifurcation", "oil whirl", "linear threshold"};

int rbs_figkit_event_lines(rbs_axes *ax, const rbs_method_result *m, int method, int with_threshold, rbs_error *err)
{
    for (int e = 0; e < RBS_NEVENTS; e++) {
        if (e == RBS_EV_STABILITY && !with_threshold)
            continue;
        double v = m->events[e].value;
        if (!isfinite(v))
            continue;
        char lab[96], sp[32];
        rbs_figkit_fmt_speed(sp, sizeof sp, v);
        snprintf(lab, sizeof lab, "%s %s", EVENT_SHORT[e], sp);
        double frac = rbs_figkit_rank(method) == 0 ? 0.0 : 0.45; /* the others' labels lower */
        RBS_FIGKIT_TRY(rbs_plot_vline(ax, v, lab, rbs_figkit_method_color(method), e == RBS_EV_STABILITY, frac, err));
    }
    return RBS_OK;
}

int rbs_figkit_baseline_lines(rbs_axes *ax, const rbs_method_result *m, int with_threshold, rbs_error *err)
{
    for (int e = 0; m && e < RBS_NEVENTS; e++)
        if ((e != RBS_EV_STABILITY || with_threshold) && isfinite(m->events[e].value))
            RBS_FIGKIT_TRY(rbs_plot_vline(ax, m->events[e].value, NULL, RBS_FIGKIT_BASELINE.color, 1, 0.0, err));
    return RBS_OK;
}

void rbs_figkit_band(rbs_axes *ax, double x0, double x1, rbs_rgb c, double alpha)
{
    double a = rbs_plot_px(ax, fmax(x0, ax->x.min)), b = rbs_plot_px(ax, fmin(x1, ax->x.max));
    if (!(b >= a))
        return;
    if (b - a < 1.5) { /* a single speed (fixed-speed machine): a thin band */
        double m = 0.5 * (a + b);
        a = m - 0.75;
        b = m + 0.75;
    }
    rbs_canvas *cv = ax->cv;
    rbs_canvas_save(cv);
    rbs_canvas_set_rgba(cv, c.r, c.g, c.b, alpha);
    rbs_canvas_rectangle(cv, a, ax->plot.y, b - a, ax->plot.h);
    rbs_canvas_fill(cv);
    rbs_canvas_restore(cv);
}

void rbs_figkit_operating_band(rbs_axes *ax, const rbs_results *r)
{
    const rbs_operating_range *op = &r->operating;
    if (!op->given || !ax->laid_out)
        return;
    static const rbs_rgb BAND = {0.20, 0.55, 0.25};
    if (op->max >= ax->x.min && op->min <= ax->x.max)
        rbs_figkit_band(ax, op->min, op->max, BAND, 0.14);
}

int rbs_figkit_trip_line(rbs_axes *ax, const rbs_results *r, rbs_error *err)
{
    const rbs_operating_range *op = &r->operating;
    if (!op->given || !ax->laid_out)
        return RBS_OK;
    static const rbs_rgb TRIP = {0.40, 0.40, 0.40};
    if (op->trip >= ax->x.min && op->trip <= ax->x.max) {
        char lab[64];
        snprintf(lab, sizeof lab, "trip %.0f rpm", op->trip * 30.0 / M_PI);
        return rbs_plot_vline(ax, op->trip, lab, TRIP, 1, 0.0, err);
    }
    return RBS_OK;
}

int rbs_figkit_operating(rbs_axes *ax, const rbs_results *r, rbs_error *err)
{
    rbs_figkit_operating_band(ax, r);
    return rbs_figkit_trip_line(ax, r, err);
}

int rbs_figkit_operating_dark(rbs_axes *ax, const rbs_results *r, rbs_error *err)
{
    const rbs_operating_range *op = &r->operating;
    if (!op->given || !ax->laid_out)
        return RBS_OK;
    static const rbs_rgb EDGE = {0.80, 1.00, 0.80}, TRIP = {0.92, 0.92, 0.92};
    if (op->max >= ax->x.min && op->min <= ax->x.max) {
        rbs_figkit_band(ax, op->min, op->max, (rbs_rgb){1, 1, 1}, 0.10);
        rbs_canvas *cv = ax->cv;
        rbs_canvas_save(cv);
        rbs_canvas_set_line_width(cv, 0.7);
        rbs_canvas_set_rgb(cv, EDGE.r, EDGE.g, EDGE.b);
        const double e[2] = {op->min, op->max};
        for (int k = 0; k < 2; k++)
            if (e[k] >= ax->x.min && e[k] <= ax->x.max) {
                const double X = rbs_plot_px(ax, e[k]);
                rbs_canvas_move_to(cv, X, ax->plot.y);
                rbs_canvas_line_to(cv, X, ax->plot.y + ax->plot.h);
            }
        rbs_canvas_stroke(cv);
        rbs_canvas_restore(cv);
        /* "operating" along the band's top, when it is wide enough */
        const double a = rbs_plot_px(ax, fmax(op->min, ax->x.min)), b = rbs_plot_px(ax, fmin(op->max, ax->x.max));
        double tw, th;
        RBS_FIGKIT_TRY(rbs_plot_text_size(cv, "operating", RBS_PLOT_TICK_PT - 1, &tw, &th, err));
        if (b - a >= th + 2)
            RBS_FIGKIT_TRY(rbs_plot_text(cv, 0.5 * (a + b), ax->plot.y + 3, "operating", RBS_PLOT_TICK_PT - 1, 1, 0.5,
                                         M_PI / 2, EDGE, NULL, err));
    }
    if (op->trip >= ax->x.min && op->trip <= ax->x.max) {
        char lab[64];
        snprintf(lab, sizeof lab, "trip %.0f rpm", op->trip * 30.0 / M_PI);
        return rbs_plot_vline(ax, op->trip, lab, TRIP, 1, 0.0, err);
    }
    return RBS_OK;
}

int rbs_figkit_speed_axes(rbs_axes *ax, rbs_canvas *cv, rbs_box b, const rbs_results *r, double lo, double hi,
                          const char *ylabel, const char *title, rbs_error *err)
{
    /* the band variant's axes, then the trip line (rbs_figkit_operating: band + trip line) */
    RBS_FIGKIT_TRY(rbs_figkit_speed_axes_band(ax, cv, b, r, lo, hi, ylabel, title, err));
    return rbs_figkit_trip_line(ax, r, err);
}

int rbs_figkit_speed_axes_band(rbs_axes *ax, rbs_canvas *cv, rbs_box b, const rbs_results *r, double lo, double hi,
                               const char *ylabel, const char *title, rbs_error *err)
{
    double slo, shi;
    rbs_figkit_speed_range(r, &slo, &shi);
    rbs_plot_axes_init(ax, cv, b.x, b.y, b.w, b.h);
    rbs_plot_axes_range(ax, slo, shi, lo, hi);
    rbs_plot_axes_labels(ax, "Ω [rad/s]", ylabel, title);
    RBS_FIGKIT_TRY(rbs_plot_axes_layout(ax, err));
    rbs_plot_axes_grid(ax);
    rbs_figkit_operating_band(ax, r);
    return RBS_OK;
}

int rbs_figkit_legend_top(rbs_canvas *cv, double x, double *y, double w, double *h, const char *const *labels,
                          const rbs_series_style *styles, size_t n, rbs_error *err)
{
    double lh = 0;
    RBS_FIGKIT_TRY(rbs_plot_legend_row(cv, x + 40, *y + 2, w - 44, labels, styles, n, &lh, err));
    *y += lh + 4;
    *h -= lh + 4;
    return RBS_OK;
}

void rbs_figkit_speed_range(const rbs_results *r, double *lo, double *hi)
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

int rbs_figkit_has_spectra(const rbs_results *r, int method)
{
    const rbs_method_result *m = rbs_figkit_method(r, method);
    if (!m)
        return 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (m->speeds[i].n_spectrum >= 2)
            return 1;
    return 0;
}

/* Number of Poincaré points of n speed records. */
static size_t count_points(const rbs_speed_result *s, size_t n)
{
    size_t np = 0;
    for (size_t i = 0; s && i < n; i++)
        np += s[i].n_poincare;
    return np;
}

/* Append the Poincaré points of coordinate k of n speed records at xy[q], values at xy[N + q]. */
static size_t put_points(const rbs_speed_result *s, size_t n, int k, double *xy, size_t N, size_t q)
{
    for (size_t i = 0; s && i < n; i++)
        for (size_t p = 0; p < s[i].n_poincare; p++) {
            xy[q] = s[i].speed;
            xy[N + q] = s[i].poincare[p * RBS_NPC + (size_t)k];
            q++;
        }
    return q;
}

int rbs_figkit_poincare_points(const rbs_method_result *m, int k, double **xy, size_t *n_coast, size_t *n_up,
                               rbs_error *err)
{
    size_t nc = count_points(m->coast, m->n_coast), nu = count_points(m->speeds, m->n_speeds), N = nc + nu;
    *xy = malloc((2 * N + 1) * sizeof **xy);
    if (!*xy)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for %zu Poincaré points", N);
    put_points(m->speeds, m->n_speeds, k, *xy, N, put_points(m->coast, m->n_coast, k, *xy, N, 0));
    *n_coast = nc;
    *n_up = nu;
    return RBS_OK;
}

void rbs_figkit_poincare_range(const rbs_results *r, int k, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t mk = 0; mk < r->n_methods; mk++) {
        const rbs_method_result *m = r->methods[mk].present ? &r->methods[mk] : NULL;
        for (int branch = 0; m && branch < 2; branch++) {
            const rbs_speed_result *s = branch ? m->coast : m->speeds;
            size_t n = branch ? m->n_coast : m->n_speeds;
            for (size_t i = 0; s && i < n; i++)
                for (size_t p = 0; p < s[i].n_poincare; p++) {
                    double v = s[i].poincare[p * RBS_NPC + (size_t)k];
                    if (isfinite(v)) {
                        *lo = fmin(*lo, v);
                        *hi = fmax(*hi, v);
                    }
                }
        }
    }
}

void rbs_figkit_method_legend(const rbs_results *r, double marker_size, const char *suffix, char (*text)[64],
                              const char **labels, rbs_series_style *styles, int *ids, size_t *n)
{
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_report_id(k);
        if (!rbs_figkit_method(r, method))
            continue;
        rbs_series_style st = rbs_figkit_method_style(method);
        st.marker_size = marker_size;
        snprintf(text[*n], sizeof text[*n], "%s%s", rbs_figkit_method_label(method), suffix);
        labels[*n] = text[*n];
        if (ids)
            ids[*n] = method;
        styles[(*n)++] = st;
    }
}

int rbs_figkit_add(rbs_figure *out, size_t cap, size_t *n, int kind, int method, int coord, size_t hist,
                   const char *id, const char *title, rbs_error *err)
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
