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
 *   - Dense scatter: each dot composited separately with alpha, so overlapping points darken (density
 *     stays readable where thousands of Poincaré points fall on a ring). Round dots are zero-length
 *     round-capped strokes; a cloud of RBS_PLOT_CLOUD_MIN dots or more is rasterised by cairo into one
 *     8-bit coverage mask over the plot area, painted in the series colour as one image layer under the
 *     vector axes and text (far smaller in a PDF than thousands of vector dots).
 *   - Lines and waterfall traces are simplified while emitted: points within 0.03 pt of the drawn
 *     segment are left out (no visible change; dense spectra and time histories write a fraction).
 *   - Heat maps: an ARGB image of the grid as an image layer (nearest for spectra cells; smooth surfaces
 *     interpolated bilinearly by cairo to RBS_PLOT_SMOOTH_PX pixels per point first); contour lines by marching squares with the saddle cells
 *     resolved by the cell-centre average.
 *   - Waterfall: traces drawn from the back (highest depth) to the front, each trace's area under the
 *     curve filled with the background before it is stroked, so nearer traces hide what is behind them
 *     (painter's algorithm hidden-line removal). Order lines are drawn on the floor one depth slab at a
 *     time, just before the trace in front of that slab, so they are hidden the same way.
 *   - Labels and legends: every label or legend placed inside a plot records its box (ax->placed); a
 *     later one takes the free position (no intersection with a placed box) that covers the fewest of
 *     the data points registered with rbs_plot_axes_avoid, nearest its preferred place; a label with
 *     no free position is shortened to its number or left out, so they never overlap. Titles wider
 *     than their panel wrap (never cut short with an ellipsis).
 *   - Waterfall traces closer than RBS_PLOT_WATERFALL_MIN_GAP on the page are thinned (every k-th
 *     speed, the front one always), so a dense sweep at a journal-column size shows no moiré.
 *   - The canvas's sticky error status is checked by rbs_plot_check and mapped to RBS_ELIB.
 *
 * References: P. Heckbert, "Nice numbers for graph labels", Graphics Gems (1990); matplotlib's viridis
 * (van der Walt & Smith, 2015); W. Lorensen, H. Cline, marching cubes (1987) in its 2-D form. */
#include "rbs/plot.h"

#include <math.h>
#include <pango/pangocairo.h>
#include <pixman.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const rbs_rgb INK = {0.13, 0.13, 0.13};
static const rbs_rgb GRID = {0.88, 0.88, 0.88};

int rbs_plot_check(rbs_canvas *cv, const char *what, rbs_error *err)
{
    int st = rbs_canvas_status(cv, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, "%s", what);
    return RBS_OK;
}

static void set_rgb(rbs_canvas *cv, rbs_rgb c, double alpha)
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
    set_rgb(cv, color, 1.0);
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
    set_rgb(cv, color, 1.0);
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
    set_rgb(cv, color, 1.0);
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

static double axis_frac(const rbs_axis *a, double v)
{
    if (a->log) {
        double lo = log10(a->min), hi = log10(a->max);
        return v > 0 ? (log10(v) - lo) / (hi - lo) : -1e9;
    }
    return (v - a->min) / (a->max - a->min);
}

double rbs_plot_px(const rbs_axes *ax, double x)
{
    return ax->plot.x + axis_frac(&ax->x, x) * ax->plot.w;
}

double rbs_plot_py(const rbs_axes *ax, double y)
{
    return ax->plot.y + ax->plot.h - axis_frac(&ax->y, y) * ax->plot.h;
}

/* Fill the ticks of axis a for at most max_ticks ticks; texts formatted; returns step. */
static void axis_ticks(rbs_axis *a, size_t max_ticks)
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

static void axis_label_text(const rbs_axis *a, char *buf, size_t len)
{
    if (a->exp10) {
        char e[16];
        rbs_plot_format(e, sizeof e, a->exp10, 0);
        snprintf(buf, len, "%s  (×10<sup>%s</sup>)", a->label, e);
    } else
        snprintf(buf, len, "%s", a->label);
}

#define TICK_LEN 3.0
#define PAD 2.0
#define GAP_X 5.0  /* minimal horizontal gap between x tick labels */
#define GAP_Y 2.0  /* minimal vertical gap between y tick labels */

/* Ticks of one axis for plot area p, thinned from at most maxt (fewer, rounder steps) until neighbouring
 * labels keep a gap: which = 0 the x axis (labels below p), 1 the y axis (left of p), 2 the secondary x
 * axis (above p, whole numbers, at x = value / x2_scale). The widest label in *wmax (may be NULL). */
static int layout_ticks(rbs_axes *ax, int which, rbs_box p, size_t maxt, double *wmax, rbs_error *err)
{
    rbs_axis *a = which == 1 ? &ax->y : which == 2 ? &ax->x2 : &ax->x;
    for (;;) {
        axis_ticks(a, maxt);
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
    axis_label_text(&ax->x, lab, sizeof lab);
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
        if (ax->equal_aspect) {
            double sx = p.w / (ax->x.max - ax->x.min), sy = p.h / (ax->y.max - ax->y.min);
            double s = fmin(sx, sy);
            double nw = s * (ax->x.max - ax->x.min), nh = s * (ax->y.max - ax->y.min);
            p.x += (p.w - nw) / 2;
            p.y += (p.h - nh) / 2;
            p.w = nw;
            p.h = nh;
        }
        ax->plot = p;
        /* the title starts at the plot's left edge; wider than the rest of the region it wraps */
        double tavail = o.x + o.w - PAD - p.x, title_need = 0;
        if (ax->title[0]) {
            double wh = th1;
            int lines = 1;
            if (tw > tavail && (st = rbs_plot_text_wrapped_size(cv, ax->title, RBS_PLOT_TITLE_PT, tavail, &wh, &lines, err)))
                return st;
            ax->title_lines = lines;
            ax->title_box = (rbs_box){p.x, o.y + PAD, fmin(tw, tavail), wh};
            title_need = PAD + wh + PAD + x2h;
        }
        double ytw = 0;
        if ((st = layout_ticks(ax, 1, p, (size_t)fmax(2.0, floor(p.h / (digit_h * 2.2)) + 1), &ytw, err)) ||
            (st = layout_ticks(ax, 0, p, (size_t)fmax(2.0, floor(p.w / 36.0) + 1), NULL, err)))
            return st;
        /* new margins from what was measured */
        axis_label_text(&ax->y, lab, sizeof lab);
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
    set_rgb(cv, GRID, 1.0);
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
    set_rgb(cv, INK, 1.0);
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
        if ((st = rbs_plot_text(cv, b->x, b->y, ax->x2.tick_text[i], RBS_PLOT_TICK_PT, 0, 0, 0, INK, NULL, err)))
            return st;
    }
    if (ax->x2.nticks && ax->x2.label[0]) {
        /* the unit left of the secondary tick labels, on their line */
        const rbs_box *b = &ax->x2.tick_box[0];
        if ((st = rbs_plot_text(cv, ax->plot.x - TICK_LEN - PAD, b->y, ax->x2.label, RBS_PLOT_TICK_PT, 1, 0, 0, INK,
                                NULL, err)))
            return st;
    }
    for (size_t i = 0; i < ax->x.nticks; i++) {
        const rbs_box *b = &ax->x.tick_box[i];
        if ((st = rbs_plot_text(cv, b->x, b->y, ax->x.tick_text[i], RBS_PLOT_TICK_PT, 0, 0, 0, INK, NULL, err)))
            return st;
    }
    for (size_t i = 0; i < ax->y.nticks; i++) {
        const rbs_box *b = &ax->y.tick_box[i];
        if ((st = rbs_plot_text(cv, b->x + b->w, b->y, ax->y.tick_text[i], RBS_PLOT_TICK_PT, 1, 0, 0, INK, NULL, err)))
            return st;
    }
    char lab[256];
    axis_label_text(&ax->x, lab, sizeof lab);
    if (lab[0] && !ax->x.hidden) {
        double ty = ax->plot.y + ax->plot.h + TICK_LEN + PAD;
        double w, h;
        rbs_plot_text_size(cv, "0", RBS_PLOT_TICK_PT, &w, &h, NULL);
        ty += h + PAD * 0.5;
        if ((st = rbs_plot_text(cv, ax->plot.x + ax->plot.w / 2, ty, lab, RBS_PLOT_LABEL_PT, 0.5, 0, 0, INK, NULL, err)))
            return st;
    }
    axis_label_text(&ax->y, lab, sizeof lab);
    if (lab[0] && !ax->y.hidden) {
        double lx = ax->outer.x + PAD;
        if ((st = rbs_plot_text(cv, lx, ax->plot.y + ax->plot.h / 2, lab, RBS_PLOT_LABEL_PT, 0.5, 0, M_PI / 2, INK,
                                NULL, err)))
            return st;
    }
    if (ax->title[0]) {
        /* wrapped to the width the layout measured (never shortened) */
        const rbs_box *t = &ax->title_box;
        double maxw = ax->outer.x + ax->outer.w - PAD - ax->plot.x;
        if ((st = rbs_plot_text_wrapped(cv, t->x, t->y, ax->title_lines > 1 ? maxw : maxw + 1e3, ax->title,
                                        RBS_PLOT_TITLE_PT, INK, NULL, err)))
            return st;
    }
    return rbs_plot_check(cv, "axes", err);
}

void rbs_plot_axes_grid(rbs_axes *ax)
{
    if (ax->grid)
        draw_grid(ax);
}

/* series */

static void apply_line_style(rbs_canvas *cv, const rbs_series_style *st)
{
    rbs_canvas_set_line_width(cv, st->line_width);
    rbs_canvas_set_line_join(cv, RBS_CANVAS_JOIN_ROUND);
    rbs_canvas_set_line_cap(cv, RBS_CANVAS_CAP_BUTT);
    if (st->dashed) {
        double d[2] = {3.2 * st->line_width + 1.5, 1.8 * st->line_width + 1.0};
        rbs_canvas_set_dash(cv, d, 2, 0);
    } else
        rbs_canvas_set_dash(cv, NULL, 0, 0);
    set_rgb(cv, st->color, st->alpha);
}

/* Polyline simplification while emitting a path: a point is left out when the segment from the last
 * emitted point to the next one passes within POLY_TOL [user units, pt] of it and of every point left out
 * since (at most POLY_RUN in a row), so the drawn line differs from the data by less than POLY_TOL — far
 * below a line width, invisible at any zoom, but dense series (spectra with thousands of bins, long time
 * histories) write a fraction of the path. No allocation. */
#define POLY_TOL 0.03
#define POLY_RUN 64

typedef struct poly {
    rbs_canvas *cv;
    int open;
    double ax, ay;                      /* last emitted point */
    size_t k;                           /* pending points (left out so far, the last is the candidate) */
    double px[POLY_RUN], py[POLY_RUN];
} poly;

static double seg_dist2(double x, double y, double x0, double y0, double x1, double y1)
{
    double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((x - x0) * dx + (y - y0) * dy) / l2 : 0.0;
    t = fmin(fmax(t, 0.0), 1.0);
    double ex = x0 + t * dx - x, ey = y0 + t * dy - y;
    return ex * ex + ey * ey;
}

static void poly_end(poly *p)
{
    if (p->open && p->k > 0)
        rbs_canvas_line_to(p->cv, p->px[p->k - 1], p->py[p->k - 1]);
    p->open = 0;
    p->k = 0;
}

static void poly_point(poly *p, double x, double y)
{
    if (!p->open) {
        rbs_canvas_move_to(p->cv, x, y);
        p->ax = x;
        p->ay = y;
        p->open = 1;
        p->k = 0;
        return;
    }
    int ok = p->k < POLY_RUN;
    for (size_t i = 0; ok && i < p->k; i++)
        ok = seg_dist2(p->px[i], p->py[i], p->ax, p->ay, x, y) <= POLY_TOL * POLY_TOL;
    if (!ok) {
        /* the pending candidate becomes a vertex; the points before it are within POLY_TOL of the
         * segment up to it (checked when it was added) */
        p->ax = p->px[p->k - 1];
        p->ay = p->py[p->k - 1];
        rbs_canvas_line_to(p->cv, p->ax, p->ay);
        p->k = 0;
    }
    p->px[p->k] = x;
    p->py[p->k] = y;
    p->k++;
}

void rbs_plot_line(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride,
                   const rbs_series_style *st)
{
    if (st->line_width <= 0 || n == 0)
        return;
    rbs_canvas *cv = ax->cv;
    rbs_canvas_save(cv);
    apply_line_style(cv, st);
    poly pl = {.cv = cv};
    for (size_t i = 0; i < n; i++) {
        double X = x[i * stride], Y = y[i * stride];
        if (!isfinite(X) || !isfinite(Y) || (ax->x.log && X <= 0) || (ax->y.log && Y <= 0)) {
            poly_end(&pl);
            continue;
        }
        poly_point(&pl, rbs_plot_px(ax, X), rbs_plot_py(ax, Y));
    }
    poly_end(&pl);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
}

/* The outline of one marker as a sub-path of the current path. */
static void marker_path(rbs_canvas *cv, double x, double y, const rbs_series_style *st)
{
    double r = st->marker_size / 2;
    rbs_canvas_new_sub_path(cv);
    switch (st->marker) {
    case RBS_MARK_SQUARE: rbs_canvas_rectangle(cv, x - r * 0.9, y - r * 0.9, 1.8 * r, 1.8 * r); break;
    case RBS_MARK_TRIANGLE:
        rbs_canvas_move_to(cv, x, y - r * 1.1);
        rbs_canvas_line_to(cv, x + r, y + r * 0.75);
        rbs_canvas_line_to(cv, x - r, y + r * 0.75);
        rbs_canvas_close_path(cv);
        break;
    default: rbs_canvas_arc(cv, x, y, r, 0, 2 * M_PI); break;
    }
}

/* Paint the marker paths of the current path: filled, or ring (outline only, what is below stays visible). */
static void marker_paint(rbs_canvas *cv, const rbs_series_style *st)
{
    if (st->marker == RBS_MARK_DOT || st->filled > 0) {
        set_rgb(cv, st->color, st->alpha);
        rbs_canvas_fill(cv);
    } else {
        rbs_canvas_set_dash(cv, NULL, 0, 0);
        rbs_canvas_set_line_width(cv, 0.5);
        set_rgb(cv, st->color, st->alpha);
        rbs_canvas_stroke(cv);
    }
}

void rbs_plot_marker(rbs_canvas *cv, double x, double y, const rbs_series_style *st)
{
    if (st->marker == RBS_MARK_NONE)
        return;
    marker_path(cv, x, y, st);
    if (st->marker == RBS_MARK_DOT || st->filled != 0) {
        marker_paint(cv, st);
    } else {
        rbs_canvas_set_rgb(cv, 1, 1, 1);
        rbs_canvas_fill_preserve(cv);
        rbs_canvas_set_dash(cv, NULL, 0, 0);
        rbs_canvas_set_line_width(cv, st->marker_size > 4.5 ? 0.5 : 0.7);
        set_rgb(cv, st->color, st->alpha);
        rbs_canvas_stroke(cv);
    }
}

/* A dense cloud of round dots as one image layer over the plot area (RBS_PLOT_CLOUD_PX pixels per point),
 * each dot composited on its own (OVER) so that overlapping translucent dots darken as they do in vector
 * form. One cairo fill per dot costs ~35k instructions (path, tessellation, a mask the size of the dot's
 * extents cleared each time); instead the dot is drawn once by cairo at CLOUD_PHASES x CLOUD_PHASES
 * sub-pixel positions and pixman composites the stamp of the nearest phase at each dot (centre within
 * 1/(2 CLOUD_PHASES) px = 0.04 pt of the exact one at 3 px/pt): the same coverage and compositing rule. */
#define CLOUD_PHASES 4
static void scatter_cloud(rbs_axes *ax, const double *ux, const double *uy, size_t n, const rbs_series_style *st)
{
    double k = RBS_PLOT_CLOUD_PX;
    int iw = (int)ceil(ax->plot.w * k), ih = (int)ceil(ax->plot.h * k);
    if (iw < 1 || ih < 1 || iw > 30000 || ih > 30000)
        return;
    const double R = st->marker_size / 2 * k;        /* dot radius [px] */
    const int c = (int)ceil(R) + 1, sw = 2 * c + 2; /* stamp: the dot's centre at (c + qx/P, c + qy/P) */
    /* ARGB32, not A8: the same coverage, on pixman's fast path (rbs_canvas_mask_argb32) */
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, iw, ih);
    cairo_surface_t *stamp[CLOUD_PHASES * CLOUD_PHASES] = {0};
    pixman_image_t *pstamp[CLOUD_PHASES * CLOUD_PHASES] = {0}, *dst = NULL;
    int ok = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
    for (int q = 0; ok && q < CLOUD_PHASES * CLOUD_PHASES; q++) {
        stamp[q] = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, sw, sw);
        cairo_t *cr = cairo_create(stamp[q]);
        cairo_set_source_rgba(cr, 0, 0, 0, st->alpha);
        cairo_arc(cr, c + (double)(q % CLOUD_PHASES) / CLOUD_PHASES, c + (double)(q / CLOUD_PHASES) / CLOUD_PHASES, R,
                  0, 2 * M_PI);
        cairo_fill(cr);
        ok = cairo_status(cr) == CAIRO_STATUS_SUCCESS;
        cairo_destroy(cr);
        cairo_surface_flush(stamp[q]);
        ok = ok && cairo_surface_status(stamp[q]) == CAIRO_STATUS_SUCCESS;
        if (ok)
            pstamp[q] = pixman_image_create_bits(PIXMAN_a8r8g8b8, sw, sw,
                                                 (uint32_t *)(void *)cairo_image_surface_get_data(stamp[q]),
                                                 cairo_image_surface_get_stride(stamp[q]));
        ok = ok && pstamp[q];
    }
    if (ok) {
        cairo_surface_flush(s);
        dst = pixman_image_create_bits(PIXMAN_a8r8g8b8, iw, ih, (uint32_t *)(void *)cairo_image_surface_get_data(s),
                                       cairo_image_surface_get_stride(s));
        ok = dst != NULL;
    }
    for (size_t i = 0; ok && i < n; i++) {
        const double px = (ux[i] - ax->plot.x) * k, py = (uy[i] - ax->plot.y) * k;
        if (!(px > -sw && px < iw + sw && py > -sw && py < ih + sw))
            continue; /* wholly outside the layer (pixman clips the rest to the destination) */
        const double fx = floor(px * CLOUD_PHASES + 0.5) / CLOUD_PHASES, fy = floor(py * CLOUD_PHASES + 0.5) / CLOUD_PHASES;
        const int ix = (int)floor(fx), iy = (int)floor(fy);
        const int q = (int)((fx - ix) * CLOUD_PHASES + 0.5) + CLOUD_PHASES * (int)((fy - iy) * CLOUD_PHASES + 0.5);
        pixman_image_composite32(PIXMAN_OP_OVER, pstamp[q], NULL, dst, 0, 0, 0, 0, ix - c, iy - c, sw, sw);
    }
    if (dst) {
        pixman_image_unref(dst);
        cairo_surface_mark_dirty(s);
    }
    for (int q = 0; q < CLOUD_PHASES * CLOUD_PHASES; q++) {
        if (pstamp[q])
            pixman_image_unref(pstamp[q]);
        cairo_surface_destroy(stamp[q]);
    }
    if (ok) {
        rbs_canvas_save(ax->cv);
        rbs_canvas_set_rgb(ax->cv, st->color.r, st->color.g, st->color.b);
        rbs_canvas_mask_argb32(ax->cv, cairo_image_surface_get_data(s), iw, ih, cairo_image_surface_get_stride(s),
                               ax->plot.x, ax->plot.y, iw / k, ih / k);
        rbs_canvas_restore(ax->cv);
    } else
        rbs_canvas_set_error(ax->cv, RBS_ENOMEM, "out of memory for a point-cloud image layer");
    cairo_surface_destroy(s);
}

void rbs_plot_scatter(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride,
                      const rbs_series_style *st)
{
    rbs_canvas *cv = ax->cv;
    int round_dot = st->marker == RBS_MARK_DOT || (st->marker == RBS_MARK_CIRCLE && st->filled > 0);
    if (!round_dot || n < 2) {
        /* opaque filled markers and rings: all in one path, painted once (compact vector output); open
         * markers with a white inside and translucent ones: one at a time (each covers what is below) */
        int one_path = st->marker != RBS_MARK_NONE && st->filled != 0 && st->alpha >= 1.0;
        rbs_canvas_save(cv);
        for (size_t i = 0; i < n; i++) {
            double X = x[i * stride], Y = y[i * stride];
            if (!isfinite(X) || !isfinite(Y) || (ax->x.log && X <= 0) || (ax->y.log && Y <= 0))
                continue;
            if (one_path)
                marker_path(cv, rbs_plot_px(ax, X), rbs_plot_py(ax, Y), st);
            else
                rbs_plot_marker(cv, rbs_plot_px(ax, X), rbs_plot_py(ax, Y), st);
        }
        if (one_path)
            marker_paint(cv, st);
        rbs_canvas_restore(cv);
        return;
    }
    double *u = malloc(2 * n * sizeof *u);
    if (!u) {
        rbs_canvas_set_error(cv, RBS_ENOMEM, "out of memory for a scatter series");
        return;
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        double X = x[i * stride], Y = y[i * stride];
        if (!isfinite(X) || !isfinite(Y) || (ax->x.log && X <= 0) || (ax->y.log && Y <= 0))
            continue;
        u[m] = rbs_plot_px(ax, X);
        u[n + m] = rbs_plot_py(ax, Y);
        m++;
    }
    if (st->marker == RBS_MARK_DOT && m >= RBS_PLOT_CLOUD_MIN) {
        scatter_cloud(ax, u, u + n, m, st);
    } else {
        /* round dots as zero-length round-capped strokes: one path (opaque) or one stroke per dot
         * (translucent, so overlaps darken) */
        rbs_canvas_save(cv);
        rbs_canvas_set_dash(cv, NULL, 0, 0);
        rbs_canvas_set_line_cap(cv, RBS_CANVAS_CAP_ROUND);
        rbs_canvas_set_line_width(cv, st->marker_size);
        set_rgb(cv, st->color, st->alpha);
        for (size_t i = 0; i < m; i++) {
            rbs_canvas_move_to(cv, u[i], u[n + i]);
            rbs_canvas_line_to(cv, u[i], u[n + i]);
            if (st->alpha < 1.0)
                rbs_canvas_stroke(cv);
        }
        if (st->alpha >= 1.0)
            rbs_canvas_stroke(cv);
        rbs_canvas_restore(cv);
    }
    free(u);
}

void rbs_plot_axes_avoid(rbs_axes *ax, const double *x, const double *y, size_t n, size_t stride)
{
    ax->avoid_x = x;
    ax->avoid_y = y;
    ax->avoid_n = x && y ? n : 0;
    ax->avoid_stride = stride ? stride : 1;
}

int rbs_plot_box_overlap(rbs_box a, rbs_box b)
{
    return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

size_t rbs_plot_avoid_count(const rbs_axes *ax, rbs_box b)
{
    size_t cnt = 0;
    for (size_t i = 0; i < ax->avoid_n; i++) {
        double X = ax->avoid_x[i * ax->avoid_stride], Y = ax->avoid_y[i * ax->avoid_stride];
        if (!isfinite(X) || !isfinite(Y))
            continue;
        double px = rbs_plot_px(ax, X), py = rbs_plot_py(ax, Y);
        cnt += px >= b.x && px <= b.x + b.w && py >= b.y && py <= b.y + b.h;
    }
    return cnt;
}

static int collides_placed(const rbs_axes *ax, rbs_box b, double gap)
{
    rbs_box g = {b.x - gap, b.y - gap, b.w + 2 * gap, b.h + 2 * gap};
    for (size_t i = 0; i < ax->nplaced; i++)
        if (rbs_plot_box_overlap(g, ax->placed[i]))
            return 1;
    return 0;
}

static void add_placed(rbs_axes *ax, rbs_box b)
{
    if (ax->nplaced < sizeof ax->placed / sizeof ax->placed[0])
        ax->placed[ax->nplaced++] = b;
}

/* The best free box of a rotated label (extent across the line tw, along it tl) beside the line at X:
 * no collision with placed boxes, fewest avoided points, then nearest the preferred top ypref. Candidate
 * tops in 1.5 pt steps on both sides (the right side first). Returns 0 when none is free. */
static int free_label_box(const rbs_axes *ax, double X, double tw, double tl, double ypref, rbs_box *out,
                          size_t *covered)
{
    const rbs_box p = ax->plot;
    double y0 = p.y + 2, y1 = p.y + p.h - 1 - tl;
    if (y1 < y0)
        return 0;
    /* the avoided points near the line, as page coordinates (a narrow strip: cheap to count) */
    size_t ns = 0;
    double *sx = NULL, *sy = NULL;
    if (ax->avoid_n) {
        sx = malloc(2 * ax->avoid_n * sizeof *sx);
        sy = sx ? sx + ax->avoid_n : NULL;
        for (size_t i = 0; sx && i < ax->avoid_n; i++) {
            double DX = ax->avoid_x[i * ax->avoid_stride], DY = ax->avoid_y[i * ax->avoid_stride];
            if (!isfinite(DX) || !isfinite(DY))
                continue;
            double px = rbs_plot_px(ax, DX);
            if (fabs(px - X) > tw + 3)
                continue;
            sx[ns] = px;
            sy[ns++] = rbs_plot_py(ax, DY);
        }
    }
    int found = 0;
    size_t best_cnt = 0;
    double best_d = 0;
    for (int side = 0; side < 2; side++) {
        double xl = side == 0 ? X + 1.0 : X - 1.0 - tw;
        if (xl < p.x + 0.5 || xl + tw > p.x + p.w - 0.5)
            continue;
        for (double yt = y0; yt <= y1 + 1e-9; yt += 1.5) {
            rbs_box b = {xl, yt, tw, tl};
            if (collides_placed(ax, b, 1.0))
                continue;
            size_t cnt = 0;
            /* (off the data: a marker's radius and more clear of the box, not just its centre) */
            const double mg = ax->labels_off_data ? 2.5 : 0.5;
            for (size_t i = 0; i < ns; i++)
                cnt += sx[i] >= b.x - mg && sx[i] <= b.x + b.w + mg && sy[i] >= b.y - mg && sy[i] <= b.y + b.h + mg;
            double d = fabs(yt - ypref) + (side ? 0.5 : 0.0);
            if (!found || cnt < best_cnt || (cnt == best_cnt && d < best_d)) {
                found = 1;
                best_cnt = cnt;
                best_d = d;
                *out = b;
            }
        }
    }
    free(sx);
    *covered = best_cnt;
    return found;
}

int rbs_plot_vline(rbs_axes *ax, double x, const char *label, rbs_rgb color, int dashed, double label_frac,
                   rbs_error *err)
{
    if (!isfinite(x) || x < fmin(ax->x.min, ax->x.max) || x > fmax(ax->x.min, ax->x.max))
        return RBS_OK;
    rbs_canvas *cv = ax->cv;
    double X = rbs_plot_px(ax, x);
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.55);
    if (dashed) {
        double d[2] = {2.5, 1.5};
        rbs_canvas_set_dash(cv, d, 2, 0);
    }
    set_rgb(cv, color, 1.0);
    rbs_canvas_move_to(cv, X, ax->plot.y);
    rbs_canvas_line_to(cv, X, ax->plot.y + ax->plot.h);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    if (label && *label) {
        /* rotated label along the line, inside the plot, where no other label is and fewest data are;
         * else its last word (the number); else none */
        const char *num = label;
        while (*num && !((*num >= '0' && *num <= '9') || (num[0] == '\xe2' && num[1] == '\x88' && num[2] == '\x92')))
            num = (num = strchr(num, ' ')) ? num + 1 : label + strlen(label);
        const char *tries[2] = {label, *num && num != label ? num : NULL};
        for (int t = 0; t < 2 && tries[t]; t++) {
            double w, h;
            int st = rbs_plot_text_size(cv, tries[t], RBS_PLOT_TICK_PT, &w, &h, err);
            if (st)
                return st;
            double free_h = fmax(0.0, ax->plot.h - w - 4);
            double ypref = ax->plot.y + 2 + fmin(fmax(label_frac, 0.0), 1.0) * free_h;
            rbs_box b = {0, 0, 0, 0};
            size_t covered = 0;
            if (!free_label_box(ax, X, h, w, ypref, &b, &covered))
                continue;
            if (ax->labels_off_data && covered > 0)
                continue; /* (issue 23: a label that would sit on the data is left out; the caption names it) */
            add_placed(ax, b);
            rbs_canvas_save(cv);
            rbs_canvas_set_rgba(cv, 1, 1, 1, 0.8);
            rbs_canvas_rectangle(cv, b.x, b.y, b.w, b.h);
            rbs_canvas_fill(cv);
            rbs_canvas_restore(cv);
            /* angle π/2: text runs upwards; anchor (1, 0) puts the end of the text at the top */
            st = rbs_plot_text(cv, b.x, b.y, tries[t], RBS_PLOT_TICK_PT, 1, 0, M_PI / 2, color, NULL, err);
            if (st)
                return st;
            break;
        }
    }
    return rbs_plot_check(cv, "vline", err);
}

int rbs_plot_label(rbs_axes *ax, double x, double y, const char *markup, double size, double ax_, double ay_,
                   rbs_rgb color, rbs_box *box, rbs_error *err)
{
    double w, h;
    int st = rbs_plot_text_size(ax->cv, markup, size, &w, &h, err);
    if (box)
        *box = (rbs_box){x, y, 0, 0};
    if (st)
        return st;
    const rbs_box p = ax->plot;
    double x0 = x - ax_ * w, y0 = y - ay_ * h;
    if (x0 < p.x + 0.5)
        x0 = p.x + 0.5;
    if (x0 + w > p.x + p.w - 0.5)
        x0 = p.x + p.w - 0.5 - w;
    int found = 0;
    size_t best_cnt = 0;
    double best_d = 0;
    rbs_box best = {0, 0, 0, 0};
    static const double DX[7] = {0, -0.25, 0.25, -0.5, 0.5, -1, 1}; /* shifts along x, as shares of the width */
    for (int i = 0; i < 7; i++)
        for (double d = 0; d <= p.h; d += 1.0)
            for (int sgn = 0; sgn < (d > 0 ? 2 : 1); sgn++) {
                rbs_box b = {x0 + DX[i] * w, y0 + (sgn ? -d : d), w, h};
                double dist = d + fabs(DX[i]) * w;
                if (found && (dist >= best_d && best_cnt == 0))
                    continue;
                if (b.y < p.y + 0.5 || b.y + b.h > p.y + p.h - 0.5 || b.x < p.x + 0.5 || b.x + b.w > p.x + p.w - 0.5 ||
                    collides_placed(ax, b, 0.5))
                    continue;
                size_t cnt = rbs_plot_avoid_count(ax, b);
                if (!found || cnt < best_cnt || (cnt == best_cnt && dist < best_d)) {
                    found = 1;
                    best_cnt = cnt;
                    best_d = dist;
                    best = b;
                }
            }
    if (!found)
        return RBS_OK;
    add_placed(ax, best);
    if (box)
        *box = best;
    return rbs_plot_text(ax->cv, best.x, best.y, markup, size, 0, 0, 0, color, NULL, err);
}

void rbs_plot_ray(rbs_axes *ax, double slope, rbs_rgb color, double lw, int dashed)
{
    rbs_canvas *cv = ax->cv;
    rbs_plot_clip(ax);
    rbs_canvas_set_line_width(cv, lw);
    if (dashed) {
        double d[2] = {3, 2};
        rbs_canvas_set_dash(cv, d, 2, 0);
    }
    set_rgb(cv, color, 1.0);
    double x0 = ax->x.min, x1 = ax->x.max;
    rbs_canvas_move_to(cv, rbs_plot_px(ax, x0), rbs_plot_py(ax, slope * x0));
    rbs_canvas_line_to(cv, rbs_plot_px(ax, x1), rbs_plot_py(ax, slope * x1));
    rbs_canvas_stroke(cv);
    rbs_plot_unclip(ax);
}

/* colour */

rbs_rgb rbs_plot_viridis(double t)
{
    static const unsigned char V[11][3] = {{0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87},
                                           {0x35, 0x5f, 0x8d}, {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c},
                                           {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70}, {0x7a, 0xd1, 0x51},
                                           {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25}};
    if (!(t > 0))
        t = 0;
    if (t > 1)
        t = 1;
    double p = t * 10;
    int i = (int)floor(p);
    if (i >= 10)
        i = 9;
    double f = p - i;
    rbs_rgb c;
    c.r = ((1 - f) * V[i][0] + f * V[i + 1][0]) / 255.0;
    c.g = ((1 - f) * V[i][1] + f * V[i + 1][1]) / 255.0;
    c.b = ((1 - f) * V[i][2] + f * V[i + 1][2]) / 255.0;
    return c;
}

static double map_t(double v, double zmin, double zmax, int log)
{
    if (log) {
        if (!(v > 0))
            return 0;
        return (log10(v) - log10(zmin)) / (log10(zmax) - log10(zmin));
    }
    return (v - zmin) / (zmax - zmin);
}

/* Image cells of a too-fine heat map along a plot side of len points: one per point (a cell narrower than
 * a device pixel could be skipped when the image is scaled down, and with it a line), within
 * 16 .. RBS_PLOT_HEATMAP_MAX_CELLS. */
static size_t heat_cells(double len)
{
    const double c = ceil(fabs(len));
    return !(c >= 16) ? 16 : c > RBS_PLOT_HEATMAP_MAX_CELLS ? RBS_PLOT_HEATMAP_MAX_CELLS : (size_t)c;
}

int rbs_plot_heatmap(rbs_axes *ax, const double *z, size_t nx, size_t ny, double x0, double x1, double y0,
                     double y1, double zmin, double zmax, int log, int smooth, rbs_error *err)
{
    if (nx == 0 || ny == 0)
        return RBS_OK;
    /* A grid finer than RBS_PLOT_HEATMAP_MAX_CELLS along an axis (the spectra of a long kept window: 3 x
     * kept orders bins) is drawn as at most that many image cells, each the largest finite value of the
     * grid cells it covers (a spectral line stays visible); the extent is the grid's. A grid within the
     * limit is drawn cell for cell, as before. */
    const size_t gx = nx, gy = ny;
    const size_t mx = nx > RBS_PLOT_HEATMAP_MAX_CELLS ? heat_cells(ax->plot.w) : nx;
    const size_t my = ny > RBS_PLOT_HEATMAP_MAX_CELLS ? heat_cells(ax->plot.h) : ny;
    uint32_t *img = malloc(mx * my * sizeof *img);
    if (!img)
        return rbs_error_set(err, RBS_ENOMEM, "heat map: out of memory for %zu x %zu cells", mx, my);
    for (size_t j = 0; j < my; j++) {
        uint32_t *row = img + mx * (my - 1 - j);
        const size_t j0 = j * gy / my, j1 = (j + 1) * gy / my;
        for (size_t i = 0; i < mx; i++) {
            const size_t i0 = i * gx / mx, i1 = (i + 1) * gx / mx;
            double v = NAN;
            for (size_t jj = j0; jj < j1; jj++)
                for (size_t ii = i0; ii < i1; ii++) {
                    const double c = z[jj * gx + ii];
                    if (isfinite(c) && !(c <= v))
                        v = c;
                }
            if (!isfinite(v)) {
                row[i] = 0;
                continue;
            }
            rbs_rgb c = rbs_plot_viridis(map_t(v, zmin, zmax, log));
            uint32_t R = (uint32_t)lround(c.r * 255), G = (uint32_t)lround(c.g * 255), B = (uint32_t)lround(c.b * 255);
            row[i] = 0xff000000u | (R << 16) | (G << 8) | B;
        }
    }
    rbs_canvas *cv = ax->cv;
    double dx = gx > 1 ? (x1 - x0) / (double)(gx - 1) : 1.0, dy = gy > 1 ? (y1 - y0) / (double)(gy - 1) : 1.0;
    nx = mx; /* from here the image's size */
    ny = my;
    /* image pixel i covers data [x0 + (i - 0.5) dx, x0 + (i + 0.5) dx]; row 0 is the top (y1) */
    double ux0 = rbs_plot_px(ax, x0 - dx / 2), ux1 = rbs_plot_px(ax, x1 + dx / 2);
    double uy0 = rbs_plot_py(ax, y1 + dy / 2), uy1 = rbs_plot_py(ax, y0 - dy / 2);
    rbs_plot_clip(ax);
    /* smooth: interpolated by cairo (bilinear) to RBS_PLOT_SMOOTH_PX pixels per point, since a PDF image
     * layer is shown with its own pixels (libharu 2.3 cannot ask viewers to interpolate) */
    cairo_surface_t *up = NULL;
    long uw = lround(fabs(ux1 - ux0) * RBS_PLOT_SMOOTH_PX), uh = lround(fabs(uy1 - uy0) * RBS_PLOT_SMOOTH_PX);
    if (smooth && uw > (long)nx && uh > (long)ny && uw <= 4000 && uh <= 4000) {
        cairo_surface_t *src = cairo_image_surface_create_for_data((unsigned char *)img, CAIRO_FORMAT_ARGB32, (int)nx,
                                                                   (int)ny, (int)(nx * sizeof *img));
        up = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)uw, (int)uh);
        cairo_t *cr = cairo_create(up);
        cairo_scale(cr, (double)uw / (double)nx, (double)uh / (double)ny);
        cairo_set_source_surface(cr, src, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
        cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
        cairo_paint(cr);
        cairo_destroy(cr);
        cairo_surface_destroy(src);
        cairo_surface_flush(up);
        if (cairo_surface_status(up) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(up);
            up = NULL;
        }
    }
    if (up)
        rbs_canvas_image(cv, cairo_image_surface_get_data(up), (int)uw, (int)uh, cairo_image_surface_get_stride(up), ux0,
                         uy0, ux1 - ux0, uy1 - uy0, 1);
    else
        rbs_canvas_image(cv, (const unsigned char *)img, (int)nx, (int)ny, (int)(nx * sizeof *img), ux0, uy0, ux1 - ux0,
                         uy1 - uy0, smooth);
    rbs_plot_unclip(ax);
    cairo_surface_destroy(up);
    free(img);
    return rbs_plot_check(cv, "heat map", err);
}

void rbs_plot_contours(rbs_axes *ax, const double *z, size_t nx, size_t ny, double x0, double x1, double y0,
                       double y1, const double *levels, size_t nlev, rbs_rgb color, double lw)
{
    if (nx < 2 || ny < 2)
        return;
    rbs_canvas *cv = ax->cv;
    double dx = (x1 - x0) / (double)(nx - 1), dy = (y1 - y0) / (double)(ny - 1);
    rbs_plot_clip(ax);
    rbs_canvas_set_line_width(cv, lw);
    set_rgb(cv, color, 0.85);
    for (size_t L = 0; L < nlev; L++) {
        double c = levels[L];
        for (size_t j = 0; j + 1 < ny; j++)
            for (size_t i = 0; i + 1 < nx; i++) {
                double v[4] = {z[j * nx + i], z[j * nx + i + 1], z[(j + 1) * nx + i + 1], z[(j + 1) * nx + i]};
                if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]) || !isfinite(v[3]))
                    continue;
                /* corners 0 (i,j) 1 (i+1,j) 2 (i+1,j+1) 3 (i,j+1); edges e_k between corner k and k+1 */
                double cx[4] = {x0 + dx * (double)i, x0 + dx * (double)(i + 1), x0 + dx * (double)(i + 1), x0 + dx * (double)i};
                double cy[4] = {y0 + dy * (double)j, y0 + dy * (double)j, y0 + dy * (double)(j + 1), y0 + dy * (double)(j + 1)};
                int code = 0;
                for (int k = 0; k < 4; k++)
                    if (v[k] >= c)
                        code |= 1 << k;
                if (code == 0 || code == 15)
                    continue;
                double ex[4], ey[4];
                int has[4] = {0, 0, 0, 0};
                for (int k = 0; k < 4; k++) {
                    int a = k, b = (k + 1) & 3;
                    if (((code >> a) & 1) != ((code >> b) & 1)) {
                        double t = (c - v[a]) / (v[b] - v[a]);
                        ex[k] = cx[a] + t * (cx[b] - cx[a]);
                        ey[k] = cy[a] + t * (cy[b] - cy[a]);
                        has[k] = 1;
                    }
                }
                int e[4], ne = 0;
                for (int k = 0; k < 4; k++)
                    if (has[k])
                        e[ne++] = k;
                if (ne == 2) {
                    rbs_canvas_move_to(cv, rbs_plot_px(ax, ex[e[0]]), rbs_plot_py(ax, ey[e[0]]));
                    rbs_canvas_line_to(cv, rbs_plot_px(ax, ex[e[1]]), rbs_plot_py(ax, ey[e[1]]));
                } else if (ne == 4) {
                    /* saddle: decide with the centre value */
                    double mid = 0.25 * (v[0] + v[1] + v[2] + v[3]);
                    int pair = ((mid >= c) == ((code & 1) != 0)) ? 1 : 0;
                    int a1 = pair ? 0 : 0, b1 = pair ? 1 : 3, a2 = pair ? 2 : 1, b2 = pair ? 3 : 2;
                    rbs_canvas_move_to(cv, rbs_plot_px(ax, ex[a1]), rbs_plot_py(ax, ey[a1]));
                    rbs_canvas_line_to(cv, rbs_plot_px(ax, ex[b1]), rbs_plot_py(ax, ey[b1]));
                    rbs_canvas_move_to(cv, rbs_plot_px(ax, ex[a2]), rbs_plot_py(ax, ey[a2]));
                    rbs_canvas_line_to(cv, rbs_plot_px(ax, ex[b2]), rbs_plot_py(ax, ey[b2]));
                }
            }
        rbs_canvas_stroke(cv);
    }
    rbs_plot_unclip(ax);
}

/* Ticks of a, at most maxt and fewer until they fit: consecutive labels, centred at p0 + frac · scale
 * along a line, keep gap between them; a label's extent along the line is `extent` when > 0, else its
 * measured width. */
static void thin_ticks(rbs_canvas *cv, rbs_axis *a, size_t maxt, double p0, double scale, double extent, double gap)
{
    for (;;) {
        axis_ticks(a, maxt);
        int overlap = 0;
        double prev = 0, prev_half = 0;
        for (size_t i = 0; i < a->nticks; i++) {
            double half = extent / 2;
            if (!(extent > 0)) {
                double tw, th;
                rbs_plot_text_size(cv, a->tick_text[i], RBS_PLOT_TICK_PT, &tw, &th, NULL);
                half = tw / 2;
            }
            double c = p0 + axis_frac(a, a->ticks[i]) * scale;
            if (i > 0 && fabs(c - prev) < prev_half + half + gap)
                overlap = 1;
            prev = c;
            prev_half = half;
        }
        if (!overlap || maxt <= 2)
            break;
        maxt--;
    }
}

int rbs_plot_colorbar(rbs_canvas *cv, double x, double y, double w, double h, double zmin, double zmax, int log,
                      const char *label, rbs_error *err)
{
    int st;
    double lw = 0, lh = 0, dh = 0, dw;
    if (label && *label && (st = rbs_plot_text_size(cv, label, RBS_PLOT_LABEL_PT, &lw, &lh, err)))
        return st;
    if ((st = rbs_plot_text_size(cv, "0", RBS_PLOT_TICK_PT, &dw, &dh, err)))
        return st;
    double barw = fmin(8.0, w * 0.3);
    double by = y + dh / 2 + PAD, bh = h - dh - 2 * PAD;
    if (bh < 10)
        return RBS_OK;
    double off[21], rgb[63];
    for (int k = 0; k <= 20; k++) {
        rbs_rgb c = rbs_plot_viridis(k / 20.0);
        off[k] = k / 20.0;
        rgb[3 * k] = c.r;
        rgb[3 * k + 1] = c.g;
        rgb[3 * k + 2] = c.b;
    }
    rbs_canvas_save(cv);
    rbs_canvas_rectangle(cv, x, by, barw, bh);
    rbs_canvas_fill_linear(cv, 0, by + bh, 0, by, off, rgb, 21);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    set_rgb(cv, INK, 1.0);
    rbs_canvas_rectangle(cv, x, by, barw, bh);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    /* ticks via an axis object for the numbers */
    rbs_axis a;
    memset(&a, 0, sizeof a);
    a.min = zmin;
    a.max = zmax;
    a.log = log;
    size_t maxt = (size_t)fmax(2.0, floor(bh / (dh * 2.0)));
    double tw = 0;
    thin_ticks(cv, &a, maxt, by + bh, -bh, dh, GAP_Y);
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    set_rgb(cv, INK, 1.0);
    for (size_t i = 0; i < a.nticks; i++) {
        double Y = by + bh - axis_frac(&a, a.ticks[i]) * bh;
        rbs_canvas_move_to(cv, x + barw, Y);
        rbs_canvas_line_to(cv, x + barw + 2, Y);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t i = 0; i < a.nticks; i++) {
        double Y = by + bh - axis_frac(&a, a.ticks[i]) * bh;
        rbs_box b;
        if ((st = rbs_plot_text(cv, x + barw + 3, Y, a.tick_text[i], RBS_PLOT_TICK_PT, 0, 0.5, 0, INK, &b, err)))
            return st;
        tw = fmax(tw, b.w);
    }
    char lab[256];
    axis_label_text(&a, lab, sizeof lab);
    if (label && *label) {
        char full[320];
        snprintf(full, sizeof full, "%s%s", label, lab);
        if ((st = rbs_plot_text(cv, x + barw + 3 + tw + PAD, by + bh / 2, full, RBS_PLOT_LABEL_PT, 0.5, 0,
                                M_PI / 2, INK, NULL, err)))
            return st;
    }
    return rbs_plot_check(cv, "colour bar", err);
}

/* A legend entry's sample at (x0, yc): the line over [x0, x0 + sample] and the marker in its middle. */
static void legend_sample(rbs_canvas *cv, const rbs_series_style *style, double x0, double yc, double sample)
{
    rbs_canvas_save(cv);
    if (style->line_width > 0) {
        apply_line_style(cv, style);
        rbs_canvas_set_rgb(cv, style->color.r, style->color.g, style->color.b);
        rbs_canvas_move_to(cv, x0, yc);
        rbs_canvas_line_to(cv, x0 + sample, yc);
        rbs_canvas_stroke(cv);
    }
    if (style->marker != RBS_MARK_NONE) {
        rbs_series_style m = *style;
        m.alpha = 1.0;
        if (m.marker == RBS_MARK_DOT)
            m.marker_size = fmax(m.marker_size, 2.5);
        rbs_plot_marker(cv, x0 + sample / 2, yc, &m);
    }
    rbs_canvas_restore(cv);
}

int rbs_plot_legend(rbs_axes *ax, const char *const *labels, const rbs_series_style *styles, size_t n, int corner,
                    rbs_error *err)
{
    return rbs_plot_legend_box(ax, labels, styles, n, corner, NULL, err);
}

int rbs_plot_legend_box(rbs_axes *ax, const char *const *labels, const rbs_series_style *styles, size_t n,
                        int corner, rbs_box *box, rbs_error *err)
{
    rbs_canvas *cv = ax->cv;
    int st;
    double maxw = 0, lh = 0;
    for (size_t i = 0; i < n; i++) {
        double w, h;
        if ((st = rbs_plot_text_size(cv, labels[i], RBS_PLOT_TICK_PT, &w, &h, err)))
            return st;
        maxw = fmax(maxw, w);
        lh = fmax(lh, h);
    }
    double sample = 16, pad = 3;
    double bw = pad * 3 + sample + maxw, bh = pad * 2 + lh * (double)n;
    /* the preferred corner first; another one only when it collides with fewer labels or covers fewer
     * data points */
    double bx = 0, by = 0;
    int bestc = -1;
    size_t best_hit = 0, best_cnt = 0;
    for (int k = 0; k < 4; k++) {
        int c = (corner + k) % 4;
        double cx = (c == 1 || c == 3) ? ax->plot.x + 4 : ax->plot.x + ax->plot.w - bw - 4;
        double cy = (c >= 2) ? ax->plot.y + ax->plot.h - bh - 4 : ax->plot.y + 4;
        rbs_box b = {cx, cy, bw, bh};
        size_t hit = (size_t)collides_placed(ax, b, 1.0), cnt = rbs_plot_avoid_count(ax, b);
        if (bestc < 0 || hit < best_hit || (hit == best_hit && cnt < best_cnt)) {
            bestc = c;
            best_hit = hit;
            best_cnt = cnt;
            bx = cx;
            by = cy;
        }
    }
    add_placed(ax, (rbs_box){bx, by, bw, bh});
    if (box)
        *box = (rbs_box){bx, by, bw, bh};
    rbs_canvas_save(cv);
    rbs_canvas_set_rgba(cv, 1, 1, 1, 0.88);
    rbs_canvas_rectangle(cv, bx, by, bw, bh);
    rbs_canvas_fill_preserve(cv);
    rbs_canvas_set_line_width(cv, 0.4);
    set_rgb(cv, (rbs_rgb){0.6, 0.6, 0.6}, 1.0);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t i = 0; i < n; i++) {
        double yc = by + pad + lh * ((double)i + 0.5);
        legend_sample(cv, &styles[i], bx + pad, yc, sample);
        if ((st = rbs_plot_text(cv, bx + pad * 2 + sample, yc, labels[i], RBS_PLOT_TICK_PT, 0, 0.5, 0, INK, NULL, err)))
            return st;
    }
    return rbs_plot_check(cv, "legend", err);
}

int rbs_plot_legend_row(rbs_canvas *cv, double x, double y, double w, const char *const *labels,
                        const rbs_series_style *styles, size_t n, double *h, rbs_error *err)
{
    int st;
    double sample = 16, gap = 12, cx = x, lh = 0;
    for (size_t i = 0; i < n; i++) {
        double tw, th;
        if ((st = rbs_plot_text_size(cv, labels[i], RBS_PLOT_TICK_PT, &tw, &th, err)))
            return st;
        lh = fmax(lh, th);
    }
    double cy = y + lh / 2;
    for (size_t i = 0; i < n; i++) {
        double tw, th;
        rbs_plot_text_size(cv, labels[i], RBS_PLOT_TICK_PT, &tw, &th, NULL);
        double ew = sample + 3 + tw;
        if (cx > x && cx + ew > x + w) {
            cx = x;
            cy += lh + 1;
        }
        legend_sample(cv, &styles[i], cx, cy, sample);
        if ((st = rbs_plot_text_fit(cv, cx + sample + 3, cy, labels[i], RBS_PLOT_TICK_PT, x + w - (cx + sample + 3), 0,
                                    0.5, INK, err)))
            return st;
        cx += ew + gap;
    }
    if (h)
        *h = cy + lh / 2 - y;
    return rbs_plot_check(cv, "legend", err);
}

/* waterfall */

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
    axis_ticks(&da, 6);
    double dtw = 0;
    for (size_t i = 0; i < da.nticks; i++) {
        double tw, th;
        if ((st = rbs_plot_text_size(cv, da.tick_text[i], RBS_PLOT_TICK_PT, &tw, &th, err)))
            return st;
        dtw = fmax(dtw, tw);
    }
    if (wf->dlabel && (st = rbs_plot_text_size(cv, wf->dlabel, RBS_PLOT_LABEL_PT, &dlw, &dlh, err)))
        return st;
    axis_ticks(&va, 4);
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
    set_rgb(cv, (rbs_rgb){0.7, 0.7, 0.7}, 1.0);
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
        poly_point(&pl, bx, by);
        for (size_t b = 0; b < g->nb_draw; b++) {
            double val = isfinite(v[b]) ? fmin(fmax(v[b], 0.0), vmax) : 0.0;
            poly_point(&pl, bx + (wf->dx * (double)b) / xspan * W, by - val / vmax * H);
        }
        poly_point(&pl, bx + (wf->dx * (double)(g->nb_draw - 1)) / xspan * W, by);
        poly_end(&pl);
        rbs_canvas_close_path(cv);
        rbs_canvas_set_rgb(cv, 1, 1, 1);
        rbs_canvas_fill(cv);
        /* the trace */
        for (size_t b = 0; b < g->nb_draw; b++) {
            double val = isfinite(v[b]) ? fmin(fmax(v[b], 0.0), vmax) : 0.0;
            poly_point(&pl, bx + (wf->dx * (double)b) / xspan * W, by - val / vmax * H);
        }
        poly_end(&pl);
        rbs_canvas_set_line_width(cv, lw);
        set_rgb(cv, wf->color, 1.0);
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
    set_rgb(cv, INK, 1.0);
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
    thin_ticks(cv, &xa, mx, X0, W, 0, GAP_X);
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    set_rgb(cv, INK, 1.0);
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
        if ((st = rbs_plot_text(cv, xc, Y0 + TICK_LEN + PAD * 0.5, xa.tick_text[i], RBS_PLOT_TICK_PT, 0.5, 0, 0, INK,
                                NULL, err)))
            return st;
    }
    if (wf->xlabel && (st = rbs_plot_text(cv, X0 + W / 2, Y0 + TICK_LEN + PAD + g->dh + PAD * 0.5, wf->xlabel,
                                          RBS_PLOT_LABEL_PT, 0.5, 0, 0, INK, NULL, err)))
        return st;
    /* depth labels: skip ticks whose labels would collide along the oblique edge */
    double last_y = INFINITY;
    for (size_t i = 0; i < g->da.nticks; i++) {
        double t = (g->da.ticks[i] - dmin) / (g->da.max - g->da.min);
        double xr = X0 + W + t * ox, yr = Y0 - t * oy;
        if (last_y - yr < g->dh + GAP_Y)
            continue;
        last_y = yr;
        if ((st = rbs_plot_text(cv, xr + TICK_LEN + 1, yr, g->da.tick_text[i], RBS_PLOT_TICK_PT, 0, 0.5, 0, INK, NULL, err)))
            return st;
    }
    if (wf->dlabel) {
        /* right of the rightmost (back) tick labels, at mid depth, so it meets none of them */
        double xr = X0 + W + ox + TICK_LEN + 1 + g->dtw + PAD, yr = Y0 - 0.5 * oy;
        if ((st = rbs_plot_text(cv, xr, yr, wf->dlabel, RBS_PLOT_LABEL_PT, 0.5, 0, M_PI / 2, INK, NULL, err)))
            return st;
    }
    for (size_t i = 0; i < g->va.nticks; i++) {
        double yv = Y0 - g->va.ticks[i] / vmax * H;
        if ((st = rbs_plot_text(cv, X0 - TICK_LEN - 1, yv, g->va.tick_text[i], RBS_PLOT_TICK_PT, 1, 0.5, 0, INK, NULL, err)))
            return st;
    }
    if (wf->vlabel) {
        char lab[256];
        axis_label_text(&g->va, lab, sizeof lab);
        char full[320];
        snprintf(full, sizeof full, "%s%s", wf->vlabel, lab + strlen(g->va.label));
        if ((st = rbs_plot_text(cv, x + PAD, Y0 - H / 2, full, RBS_PLOT_LABEL_PT, 0.5, 0, M_PI / 2, INK, NULL, err)))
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
    set_rgb(cv, oc, 1.0);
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
    if ((st = wf_axes(cv, x, wf, &g, err)))
        return st;
    return rbs_plot_check(cv, "waterfall", err);
}
