/* plot.c — the plotting layer of rbsreport over the drawing canvas (rbs/canvas.h: cairo for exports,
 * libharu for the report's vector figures) with pango text (rbs/plot.h).
 *
 * Purpose: every figure of the report is built from these primitives, so all share one look: fonts,
 * line weights, viridis colour maps. The two method styles the figures use (VP solid dark blue with
 * filled markers, traditional dashed orange with open markers: distinguishable in colour-blind vision and
 * in grey-scale print) are built from these styles in figkit.c.
 *
 * Method
 *   - Text is pango markup laid out with hinting off (hint metrics off, absolute font sizes in user
 *     units), so a figure measures and looks the same on image, PDF and SVG surfaces and in the report.
 *   - Ticks: round steps 1, 2, 2.5, 5 × 10^k (Heckbert's "nice numbers"). Layout measures every tick
 *     label with pango, places the plot area so no label leaves the region, and thins the ticks (fewer,
 *     rounder steps) until neighbouring labels keep a gap; it iterates because the plot area and the
 *     labels depend on each other. Very small/large ranges get a common ×10^k factor in the axis label.
 *   - Series (lines, markers, dense scatter), labels and legends placed inside a plot: plot_series.c;
 *     heat maps, contours and the colour bar: plot_maps.c; the waterfall: plot_waterfall.c (each file
 *     with its method); plot_priv.h declares what they share (rbs_pl_*).
 *   - The canvas's sticky error status is checked by rbs_plot_check and mapped to RBS_ELIB.
 *
 * References: P. Heckbert, "Nice numbers for graph labels", Graphics Gems (1990). */
#include "rbs/plot.h"

#include <math.h>
#include <pango/pangocairo.h>
#include <pixman.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_priv.h"

const rbs_rgb rbs_pl_ink = {0.13, 0.13, 0.13};
static const rbs_rgb GRID = {0.88, 0.88, 0.88};

int rbs_plot_check(rbs_canvas *cv, const char *what, rbs_error *err)
{
    int st = rbs_canvas_status(cv, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "%s", what);
    return RBS_OK;
}

void rbs_pl_set_rgb(rbs_canvas *cv, rbs_rgb c, double alpha)
{
    if (alpha >= 1.0)
        rbs_canvas_set_rgb(cv, c.r, c.g, c.b);
    else
        rbs_canvas_set_rgba(cv, c.r, c.g, c.b, alpha);
}

/* text */

/* <sub> / <sup> as explicit spans with absolute size and rise (pango's own <sub> scales from the
 * context's default font, not the layout's, which gives oversized subscripts on scaled contexts). */
static char *expand_subsup(const char *m, double size)
{
    char sub_open[96], sup_open[96];
    snprintf(sub_open, sizeof sub_open, "<span size=\"%ld\" rise=\"%ld\">", lround(size * 0.72 * PANGO_SCALE),
             lround(-size * 0.18 * PANGO_SCALE));
    snprintf(sup_open, sizeof sup_open, "<span size=\"%ld\" rise=\"%ld\">", lround(size * 0.72 * PANGO_SCALE),
             lround(size * 0.38 * PANGO_SCALE));
    size_t n = strlen(m), cap = n * 4 + 64;
    char *o = malloc(cap);
    if (!o)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n;) {
        const char *rep = NULL;
        size_t skip = 0;
        if (!strncmp(m + i, "<sub>", 5)) {
            rep = sub_open;
            skip = 5;
        } else if (!strncmp(m + i, "<sup>", 5)) {
            rep = sup_open;
            skip = 5;
        } else if (!strncmp(m + i, "</sub>", 6) || !strncmp(m + i, "</sup>", 6)) {
            rep = "</span>";
            skip = 6;
        }
        if (rep) {
            size_t L = strlen(rep);
            if (k + L + 1 >= cap) {
                cap = (k + L + 1) * 2;
                char *q = realloc(o, cap);
                if (!q) {
                    free(o);
                    return NULL;
                }
                o = q;
            }
            memcpy(o + k, rep, L);
            k += L;
            i += skip;
        } else {
            if (k + 2 >= cap) {
                cap *= 2;
                char *q = realloc(o, cap);
                if (!q) {
                    free(o);
                    return NULL;
                }
                o = q;
            }
            o[k++] = m[i++];
        }
    }
    o[k] = '\0';
    return o;
}

static PangoLayout *make_layout(rbs_canvas *cv, const char *markup, double size, int *bad)
{
    char *mk = expand_subsup(markup, size);
    GError *ge = NULL;
    if (!mk || !pango_parse_markup(mk, -1, 0, NULL, NULL, NULL, &ge)) {
        if (ge)
            g_error_free(ge);
        *bad = 1;
    }
    /* the canvas shows invalid markup as plain text and records the error in its status */
    PangoLayout *lay = rbs_canvas_layout(cv, RBS_PLOT_FONT, size, mk ? mk : markup);
    free(mk);
    return lay;
}

static void layout_size(PangoLayout *lay, double *w, double *h)
{
    PangoRectangle ink, log;
    pango_layout_get_extents(lay, &ink, &log);
    *w = (double)log.width / PANGO_SCALE;
    *h = (double)log.height / PANGO_SCALE;
}

int rbs_plot_text_size(rbs_canvas *cv, const char *markup, double size, double *w, double *h, rbs_error *err)
{
    int bad = 0;
    PangoLayout *lay = make_layout(cv, markup ? markup : "", size, &bad);
    layout_size(lay, w, h);
    g_object_unref(lay);
    if (bad)
        return rbs_error_set(err, RBS_ELIB, "pango: invalid markup \"%.80s\"", markup);
    return RBS_OK;
}

int rbs_plot_text(rbs_canvas *cv, double x, double y, const char *markup, double size, double ax, double ay,
                  double angle, rbs_rgb color, rbs_box *box, rbs_error *err)
{
    if (!markup || !*markup) {
        if (box)
            *box = (rbs_box){x, y, 0, 0};
        return RBS_OK;
    }
    int bad = 0;
    rbs_canvas_save(cv);
    rbs_canvas_translate(cv, x, y);
    rbs_canvas_rotate(cv, -angle);
    PangoLayout *lay = make_layout(cv, markup, size, &bad);
    double w, h;
    layout_size(lay, &w, &h);
    double ox = -ax * w, oy = -ay * h;
    rbs_canvas_move_to(cv, ox, oy);
    rbs_pl_set_rgb(cv, color, 1.0);
    rbs_canvas_show_layout(cv, lay);
    g_object_unref(lay);
    rbs_canvas_restore(cv);
    if (box) {
        /* axis-aligned bounding box of the rotated rectangle */
        double c = cos(angle), s = sin(angle);
        double xs[4] = {ox, ox + w, ox + w, ox}, ys[4] = {oy, oy, oy + h, oy + h};
        double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
        for (int k = 0; k < 4; k++) {
            double X = x + c * xs[k] + s * ys[k];
            double Y = y - s * xs[k] + c * ys[k];
            x0 = fmin(x0, X);
            x1 = fmax(x1, X);
            y0 = fmin(y0, Y);
            y1 = fmax(y1, Y);
        }
        *box = (rbs_box){x0, y0, x1 - x0, y1 - y0};
    }
    if (bad)
        return rbs_error_set(err, RBS_ELIB, "pango: invalid markup \"%.80s\"", markup);
    return rbs_plot_check(cv, "text", err);
}

int rbs_plot_text_fit(rbs_canvas *cv, double x, double y, const char *markup, double size, double maxw, double ax,
                      double ay, rbs_rgb color, rbs_error *err)
{
    if (!markup || !*markup)
        return RBS_OK;
    int bad = 0;
    PangoLayout *lay = make_layout(cv, markup, size, &bad);
    double w, h;
    layout_size(lay, &w, &h);
    if (w > maxw && maxw > 0) {
        pango_layout_set_width(lay, (int)(maxw * PANGO_SCALE));
        pango_layout_set_ellipsize(lay, PANGO_ELLIPSIZE_END);
        layout_size(lay, &w, &h);
        w = fmin(w, maxw);
    }
    rbs_canvas_save(cv);
    rbs_canvas_move_to(cv, x - ax * w, y - ay * h);
    rbs_pl_set_rgb(cv, color, 1.0);
    rbs_canvas_show_layout(cv, lay);
    rbs_canvas_restore(cv);
    g_object_unref(lay);
    if (bad)
        return rbs_error_set(err, RBS_ELIB, "pango: invalid markup \"%.80s\"", markup);
    return rbs_plot_check(cv, "text", err);
}

/* A layout of markup wrapped at word boundaries to width w (characters only inside a word wider than w). */
static PangoLayout *wrapped_layout(rbs_canvas *cv, const char *markup, double size, double w, int *bad)
{
    PangoLayout *lay = make_layout(cv, markup ? markup : "", size, bad);
    pango_layout_set_width(lay, (int)(w * PANGO_SCALE));
    pango_layout_set_wrap(lay, PANGO_WRAP_WORD_CHAR);
    return lay;
}

int rbs_plot_text_wrapped_size(rbs_canvas *cv, const char *markup, double size, double w, double *h, int *lines,
                               rbs_error *err)
{
    int bad = 0;
    PangoLayout *lay = wrapped_layout(cv, markup, size, w, &bad);
    double lw, lh;
    layout_size(lay, &lw, &lh);
    if (h)
        *h = lh;
    if (lines)
        *lines = pango_layout_get_line_count(lay);
    g_object_unref(lay);
    if (bad)
        return rbs_error_set(err, RBS_ELIB, "pango: invalid markup \"%.80s\"", markup);
    return RBS_OK;
}

int rbs_plot_text_wrapped(rbs_canvas *cv, double x, double y, double w, const char *markup, double size,
                          rbs_rgb color, double *h, rbs_error *err)
{
    int bad = 0;
    PangoLayout *lay = wrapped_layout(cv, markup, size, w, &bad);
    double lw, lh;
    layout_size(lay, &lw, &lh);
    rbs_canvas_save(cv);
    rbs_canvas_move_to(cv, x, y);
    rbs_pl_set_rgb(cv, color, 1.0);
    rbs_canvas_show_layout(cv, lay);
    rbs_canvas_restore(cv);
    g_object_unref(lay);
    if (h)
        *h = lh;
    if (bad)
        return rbs_error_set(err, RBS_ELIB, "pango: invalid markup \"%.80s\"", markup);
    return rbs_plot_check(cv, "text", err);
}

/* numbers and ticks */

void rbs_plot_format(char *buf, size_t len, double v, int decimals)
{
    char tmp[64];
    if (decimals >= 0)
        snprintf(tmp, sizeof tmp, "%.*f", decimals, v);
    else
        snprintf(tmp, sizeof tmp, "%.3g", v);
    /* "-0" -> "0" */
    const char *p = tmp;
    int neg = tmp[0] == '-';
    if (neg) {
        int allzero = 1;
        for (const char *q = tmp + 1; *q; q++)
            if (*q >= '1' && *q <= '9')
                allzero = 0;
        if (allzero)
            neg = 0;
        p = tmp + 1;
    }
    snprintf(buf, len, "%s%s", neg ? "\xe2\x88\x92" : "", p);
}

static int decimals_for(double step)
{
    for (int d = 0; d <= 8; d++) {
        double s = step * pow(10.0, d);
        if (fabs(s - round(s)) < 1e-6 * fmax(1.0, s))
            return d;
    }
    return 8;
}

double rbs_plot_nice_ticks(double min, double max, size_t max_ticks, double *ticks, size_t *n)
{
    *n = 0;
    if (!(max > min) || !isfinite(min) || !isfinite(max)) {
        if (isfinite(min)) {
            ticks[0] = min;
            *n = 1;
        }
        return 1.0;
    }
    if (max_ticks < 2)
        max_ticks = 2;
    double span = max - min;
    double e = floor(log10(span / (double)max_ticks));
    static const double M[] = {1, 2, 2.5, 5, 10};
    double step = 0;
    for (int k = 0; k < 40; k++) {
        double base = pow(10.0, e + (double)(k / 5));
        step = M[k % 5] * base;
        double first = ceil(min / step - 1e-9) * step;
        size_t cnt = (size_t)floor((max - first) / step + 1e-9) + 1;
        if (cnt <= max_ticks)
            break;
    }
    double first = ceil(min / step - 1e-9) * step;
    for (size_t i = 0; i < RBS_PLOT_MAX_TICKS; i++) {
        double t = first + (double)i * step;
        if (t > max + 1e-9 * step)
            break;
        if (fabs(t) < 1e-12 * step)
            t = 0.0;
        ticks[(*n)++] = t;
    }
    return step;
}

void rbs_plot_nice_range(double *min, double *max)
{
    double a = *min, b = *max;
    if (!isfinite(a) || !isfinite(b)) {
        *min = 0;
        *max = 1;
        return;
    }
    if (b < a) {
        double t = a;
        a = b;
        b = t;
    }
    if (b - a < 1e-12 * fmax(1.0, fabs(a))) {
        double d = fabs(a) > 0 ? 0.1 * fabs(a) : 1.0;
        a -= d;
        b += d;
    }
    double t[RBS_PLOT_MAX_TICKS];
    size_t n;
    double step = rbs_plot_nice_ticks(a, b, 6, t, &n);
    *min = floor(a / step + 1e-9) * step;
    *max = ceil(b / step - 1e-9) * step;
}

/* axes */

void rbs_plot_axes_init(rbs_axes *ax, rbs_canvas *cv, double x, double y, double w, double h)
{
    memset(ax, 0, sizeof *ax);
    ax->cv = cv;
    ax->outer = (rbs_box){x, y, w, h};
    ax->plot = ax->outer;
    ax->x.min = ax->y.min = 0;
    ax->x.max = ax->y.max = 1;
    ax->grid = 1;
}

void rbs_plot_axes_range(rbs_axes *ax, double xmin, double xmax, double ymin, double ymax)
{
    ax->x.min = xmin;
    ax->x.max = xmax;
    ax->y.min = ymin;
    ax->y.max = ymax;
}

void rbs_plot_axes_secondary_x(rbs_axes *ax, double scale, const char *label)
{
    ax->x2_scale = scale;
    snprintf(ax->x2.label, sizeof ax->x2.label, "%s", label ? label : "");
}

/* The rpm axis of a speed axis: an x label starting with "Ω [rad/s]" and no secondary axis chosen. */
#define SPEED_LABEL "Ω [rad/s]"
static void auto_secondary(rbs_axes *ax)
{
    if (ax->x2_scale == 0 && !ax->x.hidden && !ax->x.log && !strncmp(ax->x.label, SPEED_LABEL, strlen(SPEED_LABEL)))
        rbs_plot_axes_secondary_x(ax, 30.0 / M_PI, "rpm");
}

/* Ticks of the secondary axis for plot area p: round numbers in its own unit, thinned until the labels keep
 * a gap; label boxes above the frame. */
static int layout_x2ticks(rbs_axes *ax, rbs_box p, rbs_error *err);

void rbs_plot_axes_labels(rbs_axes *ax, const char *xlabel, const char *ylabel, const char *title)
{
    snprintf(ax->x.label, sizeof ax->x.label, "%s", xlabel ? xlabel : "");
    snprintf(ax->y.label, sizeof ax->y.label, "%s", ylabel ? ylabel : "");
    snprintf(ax->title, sizeof ax->title, "%s", title ? title : "");
}

double rbs_pl_axis_frac(const rbs_axis *a, double v)
{
    if (a->log) {
        double lo = log10(a->min), hi = log10(a->max);
        return v > 0 ? (log10(v) - lo) / (hi - lo) : -1e9;
    }
    return (v - a->min) / (a->max - a->min);
}

double rbs_plot_px(const rbs_axes *ax, double x)
{
    return ax->plot.x + rbs_pl_axis_frac(&ax->x, x) * ax->plot.w;
}

double rbs_plot_py(const rbs_axes *ax, double y)
{
    return ax->plot.y + ax->plot.h - rbs_pl_axis_frac(&ax->y, y) * ax->plot.h;
}

/* Fill the ticks of axis a for at most max_ticks ticks; texts formatted; returns step. */
void rbs_pl_axis_ticks(rbs_axis *a, size_t max_ticks)
{
    a->nticks = 0;
    a->exp10 = 0;
    if (a->hidden)
        return;
    if (a->log) {
        double lo = ceil(log10(a->min) - 1e-9), hi = floor(log10(a->max) + 1e-9);
        double every = 1;
        while ((hi - lo) / every + 1 > (double)max_ticks && every < 100)
            every += 1;
        for (double e = lo; e <= hi + 1e-9 && a->nticks < RBS_PLOT_MAX_TICKS; e += every) {
            a->ticks[a->nticks] = pow(10.0, e);
            char num[32];
            rbs_plot_format(num, sizeof num, e, 0);
            if (e == 0)
                snprintf(a->tick_text[a->nticks], sizeof a->tick_text[0], "1");
            else
                snprintf(a->tick_text[a->nticks], sizeof a->tick_text[0], "10<sup>%s</sup>", num);
            a->nticks++;
        }
        return;
    }
    double step = rbs_plot_nice_ticks(a->min, a->max, max_ticks, a->ticks, &a->nticks);
    double big = fmax(fabs(a->min), fabs(a->max));
    if (big > 0 && (big < 1e-2 || big >= 1e5))
        a->exp10 = (int)floor(log10(big));
    double scale = pow(10.0, -a->exp10);
    int dec = decimals_for(step * scale);
    for (size_t i = 0; i < a->nticks; i++)
        rbs_plot_format(a->tick_text[i], sizeof a->tick_text[0], a->ticks[i] * scale, dec);
}

void rbs_pl_axis_label_text(const rbs_axis *a, char *buf, size_t len)
{
    if (a->exp10) {
        char e[16];
        rbs_plot_format(e, sizeof e, a->exp10, 0);
        snprintf(buf, len, "%s  (×10<sup>%s</sup>)", a->label, e);
    } else
        snprintf(buf, len, "%s", a->label);
}

/* Ticks of one axis for plot area p, thinned from at most maxt (fewer, rounder steps) until neighbouring
 * labels keep a gap: which = 0 the x axis (labels below p), 1 the y axis (left of p), 2 the secondary x
 * axis (above p, whole numbers, at x = value / x2_scale). The widest label in *wmax (may be NULL). */
static int layout_ticks(rbs_axes *ax, int which, rbs_box p, size_t maxt, double *wmax, rbs_error *err)
{
    rbs_axis *a = which == 1 ? &ax->y : which == 2 ? &ax->x2 : &ax->x;
    for (;;) {
        rbs_pl_axis_ticks(a, maxt);
        if (which == 2)
            a->exp10 = 0; /* whole numbers (rpm): no ×10^k */
        int overlap = 0;
        double wm = 0;
        for (size_t i = 0; i < a->nticks; i++) {
            if (which == 2) {
                char num[48];
                rbs_plot_format(num, sizeof num, a->ticks[i], 0);
                snprintf(a->tick_text[i], sizeof a->tick_text[0], "%s", num);
            }
            double w, h;
            int st = rbs_plot_text_size(ax->cv, a->tick_text[i], RBS_PLOT_TICK_PT, &w, &h, err);
            if (st)
                return st;
            wm = fmax(wm, w);
            rbs_box *b = &a->tick_box[i];
            if (which == 1) {
                *b = (rbs_box){p.x - TICK_LEN - PAD - w, rbs_plot_py(ax, a->ticks[i]) - h / 2, w, h};
            } else {
                double xc = rbs_plot_px(ax, which == 2 ? a->ticks[i] / ax->x2_scale : a->ticks[i]);
                double yb = which == 2 ? p.y - TICK_LEN - PAD * 0.5 - h : p.y + p.h + TICK_LEN + PAD * 0.5;
                *b = (rbs_box){xc - w / 2, yb, w, h};
            }
            const rbs_box *q = b - 1; /* the previous label (below, or to the left) */
            if (i > 0 && (which == 1 ? q->y < b->y + b->h + GAP_Y : q->x + q->w + GAP_X > b->x))
                overlap = 1;
        }
        if (wmax)
            *wmax = wm;
        if (!overlap || maxt <= 2)
            break;
        maxt--;
    }
    return RBS_OK;
}

/* Keep only the ticks of A whose label box lies inside o. */
static void drop_ticks(rbs_axis *A, rbs_box o)
{
    size_t k = 0;
    for (size_t i = 0; i < A->nticks; i++) {
        const rbs_box *b = &A->tick_box[i];
        if (b->x < o.x || b->y < o.y || b->x + b->w > o.x + o.w || b->y + b->h > o.y + o.h)
            continue;
        if (k != i) {
            A->ticks[k] = A->ticks[i];
            A->tick_box[k] = A->tick_box[i];
            memcpy(A->tick_text[k], A->tick_text[i], sizeof A->tick_text[0]);
        }
        k++;
    }
    A->nticks = k;
}

static int layout_x2ticks(rbs_axes *ax, rbs_box p, rbs_error *err)
{
    rbs_axis *a = &ax->x2;
    a->nticks = 0;
    if (!(ax->x2_scale > 0))
        return RBS_OK;
    a->min = ax->x.min * ax->x2_scale;
    a->max = ax->x.max * ax->x2_scale;
    int st = layout_ticks(ax, 2, p, (size_t)fmax(2.0, floor(p.w / 36.0) + 1), NULL, err);
    if (st)
        return st;
    /* labels that would leave the plot's width are dropped (the axis label sits left of them) */
    drop_ticks(a, (rbs_box){p.x - 0.01, -1e9, ax->outer.x + ax->outer.w - PAD - p.x + 0.02, 2e9});
    return RBS_OK;
}

/* Safety net: a tick label that would still leave the region o is dropped rather than clipped. */
static void drop_outside(rbs_axes *ax, rbs_box o)
{
    rbs_box g = {o.x - 0.01, o.y - 0.01, o.w + 0.02, o.h + 0.02};
    drop_ticks(&ax->x, g);
    drop_ticks(&ax->y, g);
}

int rbs_plot_axes_layout(rbs_axes *ax, rbs_error *err)
{
    rbs_canvas *cv = ax->cv;
    int st;
    double th = 0, tw = 0, xlh = 0, ylh = 0, w;
    char lab[256];
    if (ax->title[0] && (st = rbs_plot_text_size(cv, ax->title, RBS_PLOT_TITLE_PT, &tw, &th, err)))
        return st;
    double th1 = th; /* one line of the title */
    ax->title_lines = ax->title[0] ? 1 : 0;
    rbs_pl_axis_label_text(&ax->x, lab, sizeof lab);
    if (lab[0] && !ax->x.hidden && (st = rbs_plot_text_size(cv, lab, RBS_PLOT_LABEL_PT, &w, &xlh, err)))
        return st;
    double digit_h;
    if ((st = rbs_plot_text_size(cv, "0123456789", RBS_PLOT_TICK_PT, &w, &digit_h, err)))
        return st;

    rbs_box o = ax->outer;
    auto_secondary(ax);
    double x2h = ax->x2_scale > 0 ? digit_h + TICK_LEN + PAD : 0; /* the secondary axis' tick labels */
    if (x2h > 0 && o.h - x2h < 8 * digit_h + 2 * PAD + th + xlh) {
        x2h = 0; /* too low a region for a second row of tick labels: the secondary axis is left out */
        ax->x2.nticks = 0;
        ax->x2_scale = -1;
    }
    /* margins, refined iteratively */
    double left = PAD + digit_h * 2, right = PAD + 8, top = PAD + (th > 0 ? th + PAD : digit_h * 0.5) + x2h,
           bottom = PAD + (ax->x.hidden ? 0 : digit_h + TICK_LEN + PAD) + (xlh > 0 ? xlh + PAD : 0);
    for (int iter = 0; iter < 8; iter++) {
        rbs_box p = {o.x + left, o.y + top, o.w - left - right, o.h - top - bottom};
        if (p.w < 10 || p.h < 10)
            return rbs_error_set(err, RBS_EINVAL, "plot region %.0f x %.0f pt too small for its labels", o.w, o.h);
        ax->room = p;
        if (ax->equal_aspect) {
            double sx = p.w / (ax->x.max - ax->x.min), sy = p.h / (ax->y.max - ax->y.min);
            double s = fmin(sx, sy);
            double nw = s * (ax->x.max - ax->x.min), nh = s * (ax->y.max - ax->y.min);
            p.x += (p.w - nw) / 2;
            p.y += (p.h - nh) / 2;
            p.w = nw;
            p.h = nh;
        }
        if (ax->plot_max_w > 0 && p.w > ax->plot_max_w) {
            p.x += (p.w - ax->plot_max_w) / 2;
            p.w = ax->plot_max_w;
        }
        if (ax->plot_max_h > 0 && p.h > ax->plot_max_h) {
            p.y += (p.h - ax->plot_max_h) / 2;
            p.h = ax->plot_max_h;
        }
        ax->plot = p;
        /* the title starts at the plot's left edge (the region's with title_left); wider than the rest of the
         * region it wraps */
        const double tx = ax->title_left ? o.x + PAD : p.x;
        double tavail = o.x + o.w - PAD - tx, title_need = 0;
        if (ax->title[0]) {
            double wh = th1;
            int lines = 1;
            if (tw > tavail && (st = rbs_plot_text_wrapped_size(cv, ax->title, RBS_PLOT_TITLE_PT, tavail, &wh, &lines, err)))
                return st;
            ax->title_lines = lines;
            ax->title_box = (rbs_box){tx, o.y + PAD, fmin(tw, tavail), wh};
            title_need = PAD + wh + PAD + x2h;
        }
        double ytw = 0;
        if ((st = layout_ticks(ax, 1, p, (size_t)fmax(2.0, floor(p.h / (digit_h * 2.2)) + 1), &ytw, err)) ||
            (st = layout_ticks(ax, 0, p, (size_t)fmax(2.0, floor(p.w / 36.0) + 1), NULL, err)))
            return st;
        /* new margins from what was measured */
        rbs_pl_axis_label_text(&ax->y, lab, sizeof lab);
        ylh = 0;
        if (lab[0] && !ax->y.hidden && (st = rbs_plot_text_size(cv, lab, RBS_PLOT_LABEL_PT, &w, &ylh, err)))
            return st;
        /* margins only grow (monotone, so the iteration settles) */
        double nleft = fmax(left, PAD + (ylh > 0 ? ylh + PAD : 0) + (ax->y.hidden ? 0 : ytw + TICK_LEN + PAD));
        double nright = right, ntop = fmax(top, title_need), nbottom = bottom;
        /* x labels must stay inside the region */
        if (ax->x.nticks) {
            const rbs_box *l = &ax->x.tick_box[0], *r = &ax->x.tick_box[ax->x.nticks - 1];
            double over_l = (o.x + PAD) - l->x, over_r = (r->x + r->w) - (o.x + o.w - PAD);
            if (over_l > 0)
                nleft = fmax(nleft, left + over_l);
            if (over_r > 0)
                nright = right + over_r;
        }
        /* y labels at the top / bottom must stay inside */
        if (ax->y.nticks) {
            const rbs_box *b = &ax->y.tick_box[0], *t = &ax->y.tick_box[ax->y.nticks - 1];
            double over_t = (o.y + PAD) - t->y;
            if (over_t > 0)
                ntop = fmax(ntop, top + over_t);
            double over_b = (b->y + b->h) - (o.y + o.h - PAD);
            if (over_b > 0)
                nbottom = bottom + over_b;
        }
        int same = fabs(nleft - left) < 0.01 && fabs(nright - right) < 0.01 && fabs(ntop - top) < 0.01 &&
                   fabs(nbottom - bottom) < 0.01;
        if (same || iter == 7)
            break; /* boxes were computed with these margins */
        left = nleft;
        right = nright;
        top = ntop;
        bottom = nbottom;
    }
    drop_outside(ax, o);
    if ((st = layout_x2ticks(ax, ax->plot, err)))
        return st;
    ax->laid_out = 1;
    return RBS_OK;
}

void rbs_plot_clip(rbs_axes *ax)
{
    rbs_canvas_save(ax->cv);
    rbs_canvas_rectangle(ax->cv, ax->plot.x, ax->plot.y, ax->plot.w, ax->plot.h);
    rbs_canvas_clip(ax->cv);
}

void rbs_plot_unclip(rbs_axes *ax)
{
    rbs_canvas_restore(ax->cv);
}

static void draw_grid(rbs_axes *ax)
{
    rbs_canvas *cv = ax->cv;
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.3);
    rbs_pl_set_rgb(cv, GRID, 1.0);
    for (size_t i = 0; i < ax->x.nticks; i++) {
        double X = rbs_plot_px(ax, ax->x.ticks[i]);
        rbs_canvas_move_to(cv, X, ax->plot.y);
        rbs_canvas_line_to(cv, X, ax->plot.y + ax->plot.h);
    }
    for (size_t i = 0; i < ax->y.nticks; i++) {
        double Y = rbs_plot_py(ax, ax->y.ticks[i]);
        rbs_canvas_move_to(cv, ax->plot.x, Y);
        rbs_canvas_line_to(cv, ax->plot.x + ax->plot.w, Y);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
}

int rbs_plot_axes_frame(rbs_axes *ax, rbs_error *err)
{
    rbs_canvas *cv = ax->cv;
    int st;
    if (!ax->laid_out && (st = rbs_plot_axes_layout(ax, err)))
        return st;
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    rbs_pl_set_rgb(cv, rbs_pl_ink, 1.0);
    rbs_canvas_set_line_cap(cv, RBS_CANVAS_CAP_SQUARE);
    rbs_canvas_rectangle(cv, ax->plot.x, ax->plot.y, ax->plot.w, ax->plot.h);
    rbs_canvas_stroke(cv);
    rbs_canvas_set_line_cap(cv, RBS_CANVAS_CAP_BUTT);
    for (size_t i = 0; i < ax->x.nticks; i++) {
        double X = rbs_plot_px(ax, ax->x.ticks[i]);
        rbs_canvas_move_to(cv, X, ax->plot.y + ax->plot.h);
        rbs_canvas_line_to(cv, X, ax->plot.y + ax->plot.h + TICK_LEN);
    }
    for (size_t i = 0; i < ax->y.nticks; i++) {
        double Y = rbs_plot_py(ax, ax->y.ticks[i]);
        rbs_canvas_move_to(cv, ax->plot.x, Y);
        rbs_canvas_line_to(cv, ax->plot.x - TICK_LEN, Y);
    }
    for (size_t i = 0; i < ax->x2.nticks; i++) { /* secondary axis: ticks up from the top edge */
        double X = rbs_plot_px(ax, ax->x2.ticks[i] / ax->x2_scale);
        rbs_canvas_move_to(cv, X, ax->plot.y);
        rbs_canvas_line_to(cv, X, ax->plot.y - TICK_LEN);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t i = 0; i < ax->x2.nticks; i++) {
        const rbs_box *b = &ax->x2.tick_box[i];
        if ((st = rbs_plot_text(cv, b->x, b->y, ax->x2.tick_text[i], RBS_PLOT_TICK_PT, 0, 0, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    if (ax->x2.nticks && ax->x2.label[0]) {
        /* the unit left of the secondary tick labels, on their line */
        const rbs_box *b = &ax->x2.tick_box[0];
        if ((st = rbs_plot_text(cv, ax->plot.x - TICK_LEN - PAD, b->y, ax->x2.label, RBS_PLOT_TICK_PT, 1, 0, 0, rbs_pl_ink,
                                NULL, err)))
            return st;
    }
    for (size_t i = 0; i < ax->x.nticks; i++) {
        const rbs_box *b = &ax->x.tick_box[i];
        if ((st = rbs_plot_text(cv, b->x, b->y, ax->x.tick_text[i], RBS_PLOT_TICK_PT, 0, 0, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    for (size_t i = 0; i < ax->y.nticks; i++) {
        const rbs_box *b = &ax->y.tick_box[i];
        if ((st = rbs_plot_text(cv, b->x + b->w, b->y, ax->y.tick_text[i], RBS_PLOT_TICK_PT, 1, 0, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    char lab[256];
    rbs_pl_axis_label_text(&ax->x, lab, sizeof lab);
    if (lab[0] && !ax->x.hidden) {
        double ty = ax->plot.y + ax->plot.h + TICK_LEN + PAD;
        double w, h;
        rbs_plot_text_size(cv, "0", RBS_PLOT_TICK_PT, &w, &h, NULL);
        ty += h + PAD * 0.5;
        if ((st = rbs_plot_text(cv, ax->plot.x + ax->plot.w / 2, ty, lab, RBS_PLOT_LABEL_PT, 0.5, 0, 0, rbs_pl_ink, NULL, err)))
            return st;
    }
    rbs_pl_axis_label_text(&ax->y, lab, sizeof lab);
    if (lab[0] && !ax->y.hidden) {
        double lx = ax->outer.x + PAD;
        if ((st = rbs_plot_text(cv, lx, ax->plot.y + ax->plot.h / 2, lab, RBS_PLOT_LABEL_PT, 0.5, 0, M_PI / 2, rbs_pl_ink,
                                NULL, err)))
            return st;
    }
    if (ax->title[0]) {
        /* wrapped to the width the layout measured (never shortened) */
        const rbs_box *t = &ax->title_box;
        double maxw = ax->outer.x + ax->outer.w - PAD - t->x; /* t->x: the plot's left edge, or the region's */
        if ((st = rbs_plot_text_wrapped(cv, t->x, t->y, ax->title_lines > 1 ? maxw : maxw + 1e3, ax->title,
                                        RBS_PLOT_TITLE_PT, rbs_pl_ink, NULL, err)))
            return st;
    }
    return rbs_plot_check(cv, "axes", err);
}

void rbs_plot_axes_grid(rbs_axes *ax)
{
    if (ax->grid)
        draw_grid(ax);
}

