/* canvas.c — the narrow drawing interface of include/rbs/canvas.h: construction, state, paths, painting
 * and text of its three back-ends — cairo (forwarding), recording (a display list of PDF drawing
 * operations, no document needed) and libharu (a recording replayed into a page of the report as it
 * goes). Gradients, images and masks: canvas_image.c; the libharu side (font cache, ToUnicode repair,
 * ExtGStates, the replay, stream compression): canvas_hpdf.c; canvas_priv.h: what they share.
 *
 * Method (libharu and recording back-ends). The canvas keeps its own cairo-style state: a cairo_matrix_t
 * from user space (y down) to the region's PDF space (y up; one flip in the initial matrix), line width,
 * dash, cap, join, colour and alpha, with a save/restore stack mirrored by GSave/GRestore (clips live in
 * the PDF graphics state). Paths are recorded in region coordinates (so they survive transform changes and
 * fill_preserve can replay them) and written at paint time after the changed state parameters. Arcs
 * become cubic Bézier segments of at most 90° (control distance 4/3·tan(θ/4)·r). Line widths and dashes
 * are scaled by √|det M| at stroke time as cairo does for uniform scales; dashes (integers 1..100 in
 * libharu 2.3's HPDF_Page_SetDash) are written in a scaled coordinate system where the longest dash is
 * 100 units. Alpha: canvas_hpdf.c; gradients, image layers and masks: canvas_image.c. Text: laid out by pango as in the
 * cairo back-end; each pango run becomes a PDF text run (BT, Tf, Tm, Tc, Tj, ET) at its baseline (pango's
 * run y_offset carries the rise of <sub>/<sup>) in the run's DejaVu face, its character spacing chosen so
 * the run spans exactly pango's advance (pango kerns, libharu does not).
 *
 * Display list. Everything that needs no document is done while drawing: state, transforms, pango
 * layout and run iteration, and path construction operators formatted into text with libharu's own
 * number formatter (HPDF_FToA, a pure function) exactly as HPDF_Page_LineTo & co. would write them.
 * What touches the document — fonts, widths of text in the embedded font, ExtGStates, image objects,
 * the page's content stream — is deferred to the replay, which runs the operations in order through the
 * libharu API (path text is appended to the page's content stream after an HPDF_Page_MoveTo, which puts
 * libharu's page into its path state). So a recording made on any thread and replayed later writes the
 * same bytes as drawing directly, and replays in document order make identical documents whatever the
 * threads. The region is placed on the page by one Concat (scale 1/HPDF_UNITS and the translation to its
 * lower-left corner), so the recorded coordinates do not depend on where the region lands.
 *
 * References: PDF 1.7 (ISO 32000-1) §8.4 (graphics state), §8.5 (paths), §9.4 (text objects); cairo and
 * pango reference manuals. */
#include "rbs/canvas.h"

#include <hpdf_doc.h>
#include <hpdf_objects.h>
#include <hpdf_pages.h>
#include <hpdf_streams.h>
#include <hpdf_utils.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "canvas_priv.h"

/* ------------------------------------------------------------------------------------------------ */
/* errors                                                                                           */

void rbs_cv_fail(rbs_canvas *c, int status, const char *what)
{
    if (c->st != RBS_OK)
        return;
    c->st = status;
    snprintf(c->msg, sizeof c->msg, "canvas: %s", what);
}

void rbs_canvas_set_error(rbs_canvas *c, int status, const char *what)
{
    if (c)
        rbs_cv_fail(c, status, what ? what : "error");
}

int rbs_canvas_status(rbs_canvas *c, rbs_error *err)
{
    if (!c)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL canvas");
    if (c->kind == BK_HPDF)
        rbs_cv_flush(c);
    if (c->st == RBS_OK && c->kind == BK_CAIRO) {
        cairo_status_t s = cairo_status(c->cr);
        if (s == CAIRO_STATUS_SUCCESS)
            s = cairo_surface_status(cairo_get_target(c->cr));
        if (s != CAIRO_STATUS_SUCCESS)
            rbs_cv_fail(c, RBS_ELIB, cairo_status_to_string(s));
    }
    if (c->st != RBS_OK)
        return rbs_error_set(err, c->st, "%s", c->msg);
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* the display list                                                                                 */

/* Room for one more element of size sz in the array *v of *n used, *capn allocated (doubling); 0 and the
 * canvas's status set when out of memory. */
static int grow(rbs_canvas *c, void **v, size_t *capn, size_t n, size_t more, size_t sz, const char *what)
{
    if (n + more <= *capn)
        return 1;
    size_t nc = *capn ? *capn : 64;
    while (nc < n + more)
        nc *= 2;
    void *q = realloc(*v, nc * sz);
    if (!q) {
        rbs_cv_fail(c, RBS_ENOMEM, what);
        return 0;
    }
    *v = q;
    *capn = nc;
    return 1;
}

/* A new operation (zeroed) at the end of the list, or NULL (status set). */
rop *rbs_cv_op(rbs_canvas *c, int code)
{
    if (c->st != RBS_OK || !grow(c, (void **)&c->ops, &c->capops, c->nops, 1, sizeof *c->ops, "out of memory (display list)"))
        return NULL;
    rop *o = &c->ops[c->nops++];
    memset(o, 0, sizeof *o);
    o->op = code;
    return o;
}

static void op_real(rbs_canvas *c, int code, int n, const double *v)
{
    rop *o = rbs_cv_op(c, code);
    if (o)
        memcpy(o->v, v, (size_t)n * sizeof *v);
}

static void op_int(rbs_canvas *c, int code, int i)
{
    rop *o = rbs_cv_op(c, code);
    if (o)
        o->i = i;
}

void rbs_cv_free_ops(rbs_canvas *c, size_t from)
{
    for (size_t k = from; k < c->nops; k++)
        free(c->ops[k].px);
    c->nops = from;
}

/* ------------------------------------------------------------------------------------------------ */
/* construction                                                                                     */

static rbs_canvas *canvas_alloc(int kind, rbs_error *err)
{
    rbs_canvas *c = calloc(1, sizeof *c);
    if (!c)
        rbs_error_set(err, RBS_ENOMEM, "canvas: out of memory");
    else
        c->kind = kind;
    return c;
}

int rbs_canvas_new_cairo(cairo_t *cr, rbs_canvas **out, rbs_error *err)
{
    *out = NULL;
    if (!cr)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL cairo context");
    rbs_canvas *c = canvas_alloc(BK_CAIRO, err);
    if (!c)
        return RBS_ENOMEM;
    c->cr = cr;
    *out = c;
    return RBS_OK;
}

int rbs_canvas_new_record(double w, double h, rbs_canvas **out, rbs_error *err)
{
    *out = NULL;
    if (!(w > 0) || !(h > 0) || !isfinite(w) || !isfinite(h))
        return rbs_error_set(err, RBS_EINVAL, "canvas: rectangle %g x %g must have a finite positive size", w, h);
    if (w > MAX_PT || h > MAX_PT)
        return rbs_error_set(err, RBS_EINVAL, "canvas: rectangle %g x %g reaches beyond %.0f pt (page too large)", w,
                             h, MAX_PT);
    rbs_canvas *c = canvas_alloc(BK_REC, err);
    if (!c)
        return RBS_ENOMEM;
    c->w = w;
    c->h = h;
    pstate *s = &c->s[0];
    /* the one flip (y down -> y up), into region space in units of 1/HPDF_UNITS pt (see rbs_cv_emit_path) */
    cairo_matrix_init(&s->m, HPDF_UNITS, 0, 0, -HPDF_UNITS, 0, h * HPDF_UNITS);
    s->lw = 2.0; /* cairo's defaults */
    s->cap = RBS_CANVAS_CAP_BUTT;
    s->join = RBS_CANVAS_JOIN_MITER;
    s->a = 1.0;
    *out = c;
    return RBS_OK;
}

int rbs_cv_check_target(HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left, double bottom,
                        rbs_error *err)
{
    if (!pdf || !page || !fonts)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL document, page or font cache");
    if (!isfinite(left) || !isfinite(bottom))
        return rbs_error_set(err, RBS_EINVAL, "canvas: corner (%g, %g) must be finite", left, bottom);
    return RBS_OK;
}

int rbs_canvas_new_hpdf(HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left, double bottom,
                        double w, double h, rbs_canvas **out, rbs_error *err)
{
    *out = NULL;
    int st = rbs_cv_check_target(pdf, page, fonts, left, bottom, err);
    if (st == RBS_OK && (fabs(left) + w > MAX_PT || fabs(bottom) + h > MAX_PT))
        st = rbs_error_set(err, RBS_EINVAL, "canvas: rectangle reaches beyond %.0f pt (page too large)", MAX_PT);
    if (st == RBS_OK)
        st = rbs_canvas_new_record(w, h, out, err);
    if (st != RBS_OK)
        return st;
    rbs_canvas *c = *out;
    c->kind = BK_HPDF;
    c->pl = (player){.pdf = pdf, .page = page, .fonts = fonts, .left = left, .bottom = bottom};
    rbs_cv_flush(c); /* the region's clip and initial state go to the page now */
    if (c->st != RBS_OK) {
        st = rbs_error_set(err, c->st, "%s", c->msg);
        rbs_canvas_free(c);
        *out = NULL;
    }
    return st;
}

void rbs_canvas_free(rbs_canvas *c)
{
    if (!c)
        return;
    if (c->kind == BK_HPDF) {
        rbs_cv_flush(c);
        rbs_cv_replay_close(&c->pl, c->depth);
    }
    rbs_cv_free_ops(c, 0);
    free(c->ops);
    free(c->txt);
    free(c->path);
    free(c);
}

/* ------------------------------------------------------------------------------------------------ */
/* state                                                                                            */

pstate *rbs_cv_state(rbs_canvas *c) { return &c->s[c->depth]; }

void rbs_canvas_save(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_save(c->cr);
        return;
    }
    if (c->depth + 1 >= MAX_DEPTH) {
        rbs_cv_fail(c, RBS_ELIB, "save nested deeper than 63 levels");
        return;
    }
    c->s[c->depth + 1] = c->s[c->depth];
    c->depth++;
    rbs_cv_op(c, R_GSAVE);
}

void rbs_canvas_restore(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_restore(c->cr);
        return;
    }
    if (c->depth == 0) {
        rbs_cv_fail(c, RBS_ELIB, "restore without a matching save");
        return;
    }
    c->depth--;
    rbs_cv_op(c, R_GRESTORE);
}

void rbs_canvas_translate(rbs_canvas *c, double tx, double ty)
{
    if (c->kind == BK_CAIRO)
        cairo_translate(c->cr, tx, ty);
    else
        cairo_matrix_translate(&rbs_cv_state(c)->m, tx, ty);
}

void rbs_canvas_scale(rbs_canvas *c, double sx, double sy)
{
    if (c->kind == BK_CAIRO)
        cairo_scale(c->cr, sx, sy);
    else
        cairo_matrix_scale(&rbs_cv_state(c)->m, sx, sy);
}

void rbs_canvas_rotate(rbs_canvas *c, double angle)
{
    if (c->kind == BK_CAIRO)
        cairo_rotate(c->cr, angle);
    else
        cairo_matrix_rotate(&rbs_cv_state(c)->m, angle);
}

void rbs_canvas_set_rgba(rbs_canvas *c, double r, double g, double b, double a)
{
    if (c->kind == BK_CAIRO) {
        if (a >= 1.0)
            cairo_set_source_rgb(c->cr, r, g, b);
        else
            cairo_set_source_rgba(c->cr, r, g, b, a);
        return;
    }
    pstate *s = rbs_cv_state(c);
    s->r = fmin(fmax(r, 0), 1);
    s->g = fmin(fmax(g, 0), 1);
    s->b = fmin(fmax(b, 0), 1);
    s->a = fmin(fmax(a, 0), 1);
}

void rbs_canvas_set_rgb(rbs_canvas *c, double r, double g, double b)
{
    rbs_canvas_set_rgba(c, r, g, b, 1.0);
}

void rbs_canvas_set_line_width(rbs_canvas *c, double w)
{
    if (c->kind == BK_CAIRO)
        cairo_set_line_width(c->cr, w);
    else
        rbs_cv_state(c)->lw = w;
}

void rbs_canvas_set_dash(rbs_canvas *c, const double *dashes, int n, double offset)
{
    if (n < 0 || n > 8) {
        rbs_cv_fail(c, RBS_ELIB, "dash pattern must have 0..8 lengths");
        return;
    }
    if (c->kind == BK_CAIRO) {
        cairo_set_dash(c->cr, dashes, n, offset);
        return;
    }
    pstate *s = rbs_cv_state(c);
    s->ndash = n;
    for (int i = 0; i < n; i++)
        s->dash[i] = dashes[i];
    s->doff = offset;
}

/* cap (which = 0) or join (1): the canvas's constant v as cairo's enum value, else kept in the state */
static void set_cap_join(rbs_canvas *c, int which, int v)
{
    static const cairo_line_cap_t caps[3] = {CAIRO_LINE_CAP_BUTT, CAIRO_LINE_CAP_ROUND, CAIRO_LINE_CAP_SQUARE};
    static const cairo_line_join_t joins[3] = {CAIRO_LINE_JOIN_MITER, CAIRO_LINE_JOIN_ROUND, CAIRO_LINE_JOIN_BEVEL};
    int k = v == 1 || v == 2 ? v : 0;
    if (c->kind == BK_CAIRO) {
        if (which)
            cairo_set_line_join(c->cr, joins[k]);
        else
            cairo_set_line_cap(c->cr, caps[k]);
    } else if (which) {
        rbs_cv_state(c)->join = v;
    } else {
        rbs_cv_state(c)->cap = v;
    }
}

void rbs_canvas_set_line_cap(rbs_canvas *c, int cap) { set_cap_join(c, 0, cap); }
void rbs_canvas_set_line_join(rbs_canvas *c, int join) { set_cap_join(c, 1, join); }

/* ------------------------------------------------------------------------------------------------ */
/* paths                                                                                            */

static void push(rbs_canvas *c, int op_code, const double *p, int n)
{
    if (!grow(c, (void **)&c->path, &c->cap, c->np, 1, sizeof *c->path, "out of memory (path)"))
        return;
    pseg *g = &c->path[c->np++];
    g->op = op_code;
    memset(g->p, 0, sizeof g->p);
    const cairo_matrix_t *m = &rbs_cv_state(c)->m;
    for (int i = 0; i < n; i++) {
        double x = p[2 * i], y = p[2 * i + 1];
        cairo_matrix_transform_point(m, &x, &y);
        g->p[2 * i] = x;
        g->p[2 * i + 1] = y;
    }
}

void rbs_canvas_move_to(rbs_canvas *c, double x, double y)
{
    if (c->kind == BK_CAIRO) {
        cairo_move_to(c->cr, x, y);
        return;
    }
    double p[2] = {x, y};
    push(c, OP_MOVE, p, 1);
    c->has_cur = 1;
    c->cx = c->sx0 = x;
    c->cy = c->sy0 = y;
}

void rbs_canvas_line_to(rbs_canvas *c, double x, double y)
{
    if (c->kind == BK_CAIRO) {
        cairo_line_to(c->cr, x, y);
        return;
    }
    if (!c->has_cur) { /* cairo: line_to without a current point is a move_to */
        rbs_canvas_move_to(c, x, y);
        return;
    }
    double p[2] = {x, y};
    push(c, OP_LINE, p, 1);
    c->cx = x;
    c->cy = y;
}

void rbs_canvas_curve_to(rbs_canvas *c, double x1, double y1, double x2, double y2, double x3, double y3)
{
    if (c->kind == BK_CAIRO) {
        cairo_curve_to(c->cr, x1, y1, x2, y2, x3, y3);
        return;
    }
    if (!c->has_cur)
        rbs_canvas_move_to(c, x1, y1);
    double p[6] = {x1, y1, x2, y2, x3, y3};
    push(c, OP_CURVE, p, 3);
    c->cx = x3;
    c->cy = y3;
}

void rbs_canvas_close_path(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_close_path(c->cr);
        return;
    }
    if (!c->has_cur)
        return;
    push(c, OP_CLOSE, NULL, 0);
    c->cx = c->sx0;
    c->cy = c->sy0;
}

void rbs_canvas_new_sub_path(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO)
        cairo_new_sub_path(c->cr);
    else
        c->has_cur = 0;
}

void rbs_canvas_new_path(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_new_path(c->cr);
        return;
    }
    c->np = 0;
    c->has_cur = 0;
}

void rbs_canvas_rectangle(rbs_canvas *c, double x, double y, double w, double h)
{
    if (c->kind == BK_CAIRO) {
        cairo_rectangle(c->cr, x, y, w, h);
        return;
    }
    rbs_canvas_move_to(c, x, y);
    rbs_canvas_line_to(c, x + w, y);
    rbs_canvas_line_to(c, x + w, y + h);
    rbs_canvas_line_to(c, x, y + h);
    rbs_canvas_close_path(c);
}

void rbs_canvas_arc(rbs_canvas *c, double xc, double yc, double r, double a1, double a2)
{
    if (c->kind == BK_CAIRO) {
        cairo_arc(c->cr, xc, yc, r, a1, a2);
        return;
    }
    while (a2 < a1)
        a2 += 2 * M_PI;
    double x0 = xc + r * cos(a1), y0 = yc + r * sin(a1);
    if (c->has_cur)
        rbs_canvas_line_to(c, x0, y0);
    else
        rbs_canvas_move_to(c, x0, y0);
    int nseg = (int)ceil((a2 - a1) / (M_PI / 2) - 1e-9);
    if (nseg < 1)
        nseg = 1;
    double da = (a2 - a1) / nseg, k = 4.0 / 3.0 * tan(da / 4) * r;
    for (int i = 0; i < nseg; i++) {
        double t0 = a1 + i * da, t1 = t0 + da;
        double c0 = cos(t0), s0 = sin(t0), c1 = cos(t1), s1 = sin(t1);
        rbs_canvas_curve_to(c, xc + r * c0 - k * s0, yc + r * s0 + k * c0, xc + r * c1 + k * s1, yc + r * s1 - k * c1,
                            xc + r * c1, yc + r * s1);
    }
}

/* Appends the path construction text of segment g (its coordinates q, whole units) at the end of the
 * text buffer, as libharu's HPDF_Page_MoveTo/LineTo/CurveTo/ClosePath write it. */
static void format_seg(rbs_canvas *c, const pseg *g, const double *q)
{
    static const char *const tail[4] = {" m\012", " l\012", " c\012", "h\012"};
    int npt = g->op == OP_CURVE ? 3 : g->op == OP_CLOSE ? 0 : 1;
    if (!grow(c, (void **)&c->txt, &c->captxt, c->ntxt, 6 * (HPDF_REAL_LEN + 2) + 4, 1, "out of memory (path)"))
        return;
    char *s = c->txt + c->ntxt, *e = s + 6 * (HPDF_REAL_LEN + 2) + 3;
    for (int k = 0; k < 2 * npt; k++) {
        if (k)
            *s++ = ' ';
        s = HPDF_FToA(s, (HPDF_REAL)q[k], e);
    }
    const char *t = tail[g->op];
    size_t n = strlen(t);
    memcpy(s, t, n);
    c->ntxt = (size_t)(s + n - c->txt);
}

/* The current path as one R_PATH operation: its first point (a move) and the text of the others. */
void rbs_cv_emit_path(rbs_canvas *c, double scale)
{
    rop *o = rbs_cv_op(c, R_PATH);
    if (!o)
        return;
    o->off = c->ntxt;
    for (size_t i = 0; i < c->np; i++) {
        const pseg *g = &c->path[i];
        double q[6];
        /* whole units of 1/HPDF_UNITS pt (far below what any device resolves): short integers, exact in
         * libharu's single-precision reals (a real such as 305.07 would print as 305.07001) */
        for (int k = 0; k < 6; k++)
            q[k] = round(g->p[k] * scale);
        if (i == 0) { /* a path always starts with a move (line_to, curve_to and arc insert one) */
            o->v[0] = q[0];
            o->v[1] = q[1];
            continue;
        }
        format_seg(c, g, q);
    }
    o->len = c->ntxt - o->off;
}

/* the linear scale of the current matrix (exact for uniform scales and rotations) */
static double mscale(const cairo_matrix_t *m)
{
    return sqrt(fabs(m->xx * m->yy - m->xy * m->yx));
}

void rbs_cv_emit_colour(rbs_canvas *c, int stroke, int fill)
{
    const pstate *s = rbs_cv_state(c);
    double rgb[3] = {s->r, s->g, s->b}, al[2] = {stroke ? s->a : 1.0, fill ? s->a : 1.0};
    if (stroke)
        op_real(c, R_RGB_STROKE, 3, rgb);
    if (fill)
        op_real(c, R_RGB_FILL, 3, rgb);
    op_real(c, R_ALPHA, 2, al);
}

/* cairo back-end of stroke (stroke = 1) and fill (0), with or without preserving the path: 1 when done */
static int cairo_paint_path(rbs_canvas *c, int stroke, int preserve)
{
    static void (*const paint[2][2])(cairo_t *) = {{cairo_fill, cairo_fill_preserve},
                                                   {cairo_stroke, cairo_stroke_preserve}};
    if (c->kind != BK_CAIRO)
        return 0;
    paint[stroke][preserve](c->cr);
    return 1;
}

static void do_stroke(rbs_canvas *c, int preserve)
{
    if (cairo_paint_path(c, 1, preserve))
        return;
    if (c->np > 0 && c->st == RBS_OK && rbs_cv_state(c)->lw > 0) { /* PDF's width 0 is a hairline, cairo's nothing */
        const pstate *s = rbs_cv_state(c);
        double k = mscale(&s->m);
        /* dashed: libharu 2.3's dash lengths are integers in 1..100, so the stroke is written in a scaled
         * coordinate system where the longest dash is 100 units (resolution: 1 % of the longest dash) */
        double f = 1.0;
        if (s->ndash > 0) {
            double mx = 0;
            for (int i = 0; i < s->ndash; i++)
                mx = fmax(mx, s->dash[i] * k);
            f = mx > 0 ? 100.0 / mx : 1.0;
        }
        rbs_cv_op(c, R_GSAVE);
        rbs_cv_emit_colour(c, 1, 0);
        op_int(c, R_CAP, s->cap);
        op_int(c, R_JOIN, s->join);
        if (s->ndash > 0) {
            double cm[6] = {1 / f, 0, 0, 1 / f, 0, 0};
            op_real(c, R_CONCAT, 6, cm);
            rop *o = rbs_cv_op(c, R_DASH);
            if (o) {
                double tot = 0;
                for (int i = 0; i < s->ndash; i++) {
                    double v = round(s->dash[i] * k * f);
                    o->v[i] = fmin(fmax(v, 1), 100);
                    tot += (HPDF_UINT16)o->v[i];
                }
                double ph = fmod(s->doff * k * f, tot);
                o->i = s->ndash;
                o->j = (int)lround(ph < 0 ? ph + tot : ph);
            }
        }
        double lw = s->lw * k * f;
        op_real(c, R_WIDTH, 1, &lw);
        rbs_cv_emit_path(c, f);
        rbs_cv_op(c, R_STROKE);
        rbs_cv_op(c, R_GRESTORE);
    }
    if (!preserve)
        rbs_canvas_new_path(c);
}

void rbs_canvas_stroke(rbs_canvas *c) { do_stroke(c, 0); }
void rbs_canvas_stroke_preserve(rbs_canvas *c) { do_stroke(c, 1); }

static void do_fill(rbs_canvas *c, int preserve)
{
    if (cairo_paint_path(c, 0, preserve))
        return;
    if (c->np > 0 && c->st == RBS_OK) {
        rbs_cv_op(c, R_GSAVE);
        rbs_cv_emit_colour(c, 0, 1);
        rbs_cv_emit_path(c, 1.0);
        rbs_cv_op(c, R_FILL);
        rbs_cv_op(c, R_GRESTORE);
    }
    if (!preserve)
        rbs_canvas_new_path(c);
}

void rbs_canvas_fill(rbs_canvas *c) { do_fill(c, 0); }
void rbs_canvas_fill_preserve(rbs_canvas *c) { do_fill(c, 1); }

void rbs_canvas_clip(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_clip(c->cr);
        return;
    }
    if (c->np > 0 && c->st == RBS_OK) {
        rbs_cv_emit_path(c, 1.0);
        rbs_cv_op(c, R_CLIP);
    }
    rbs_canvas_new_path(c);
}

/* ------------------------------------------------------------------------------------------------ */
/* text                                                                                             */

static void font_options(PangoContext *ctx)
{
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    pango_cairo_context_set_font_options(ctx, fo);
    cairo_font_options_destroy(fo);
    pango_cairo_context_set_resolution(ctx, 72.0);
    pango_context_set_round_glyph_positions(ctx, FALSE);
}

PangoLayout *rbs_canvas_layout(rbs_canvas *c, const char *font_desc, double size, const char *markup)
{
    /* the same context in both back-ends, independent of any device transform: positions not rounded to
     * device pixels (pango rounds by default, which at 72 dpi would quantise letter spacing to 1 pt) */
    PangoContext *ctx = pango_font_map_create_context(pango_cairo_font_map_get_default());
    if (!ctx) {
        rbs_cv_fail(c, RBS_ENOMEM, "out of memory (pango context)");
        return NULL;
    }
    font_options(ctx);
    PangoLayout *lay = pango_layout_new(ctx);
    g_object_unref(ctx);
    if (!lay) {
        rbs_cv_fail(c, RBS_ENOMEM, "out of memory (pango layout)");
        return NULL;
    }
    PangoFontDescription *fd = pango_font_description_from_string(font_desc ? font_desc : "DejaVu Sans");
    pango_font_description_set_size(fd, (gint)lround(size * PANGO_SCALE));
    pango_layout_set_font_description(lay, fd);
    pango_font_description_free(fd);
    PangoAttrList *attrs = NULL;
    char *text = NULL;
    GError *ge = NULL;
    if (markup && pango_parse_markup(markup, -1, 0, &attrs, &text, NULL, &ge)) {
        pango_layout_set_text(lay, text, -1);
        pango_layout_set_attributes(lay, attrs);
        pango_attr_list_unref(attrs);
        g_free(text);
    } else {
        if (ge)
            g_error_free(ge);
        pango_layout_set_text(lay, markup ? markup : "", -1);
        if (markup) {
            char buf[160];
            snprintf(buf, sizeof buf, "pango: invalid markup \"%.80s\"", markup);
            rbs_cv_fail(c, RBS_ELIB, buf);
        }
    }
    return lay;
}

static int face_of(PangoFont *font)
{
    PangoFontDescription *d = pango_font_describe(font);
    const char *fam = pango_font_description_get_family(d);
    int mono = fam && strstr(fam, "Mono");
    int bold = pango_font_description_get_weight(d) >= PANGO_WEIGHT_SEMIBOLD;
    int obl = pango_font_description_get_style(d) != PANGO_STYLE_NORMAL;
    pango_font_description_free(d);
    if (mono)
        return bold ? RBS_CANVAS_FONT_MONO_BOLD : RBS_CANVAS_FONT_MONO;
    return bold ? (obl ? RBS_CANVAS_FONT_SANS_BOLD_OBLIQUE : RBS_CANVAS_FONT_SANS_BOLD)
                : (obl ? RBS_CANVAS_FONT_SANS_OBLIQUE : RBS_CANVAS_FONT_SANS);
}

static double font_size_of(PangoFont *font)
{
    PangoFontDescription *d = pango_font_describe(font);
    double sz = (double)pango_font_description_get_size(d) / PANGO_SCALE;
    pango_font_description_free(d);
    return sz;
}

void rbs_canvas_show_layout(rbs_canvas *c, PangoLayout *layout)
{
    if (!layout)
        return;
    if (c->kind == BK_CAIRO) {
        pango_cairo_show_layout(c->cr, layout);
        cairo_new_path(c->cr); /* the same path state as the libharu back-end leaves */
        return;
    }
    if (c->st != RBS_OK)
        return;
    double ox = c->has_cur ? c->cx : 0, oy = c->has_cur ? c->cy : 0;
    rbs_canvas_new_path(c);
    const char *text = pango_layout_get_text(layout);
    const pstate *s = rbs_cv_state(c);
    int began = 0;
    PangoLayoutIter *it = pango_layout_get_iter(layout);
    do {
        PangoLayoutRun *run = pango_layout_iter_get_run_readonly(it);
        if (!run)
            continue;
        PangoItem *item = run->item;
        PangoGlyphString *gs = run->glyphs;
        if (item->length <= 0 || gs->num_glyphs <= 0)
            continue;
        PangoRectangle log;
        pango_layout_iter_get_run_extents(it, NULL, &log);
        double bx = ox + (double)log.x / PANGO_SCALE;
        double by = oy + (double)(pango_layout_iter_get_baseline(it) - run->y_offset) / PANGO_SCALE;
        const char *t = text + item->offset;
        int len = item->length;
        /* an ellipsized run keeps the elided text's range but shows one "…" */
        if (item->analysis.flags & PANGO_ANALYSIS_FLAG_IS_ELLIPSIS) {
            t = "\xe2\x80\xa6";
            len = 3;
        }
        /* trailing white space is not written: pango gives it no width at a line break, and a reader
         * separates words by position anyway; the run's target width is that of the glyphs before it */
        int pw_units = 0;
        if (!(item->analysis.flags & PANGO_ANALYSIS_FLAG_IS_ELLIPSIS)) {
            while (len > 0 && (t[len - 1] == ' ' || t[len - 1] == '\t' || t[len - 1] == '\n'))
                len--;
            for (int i = 0; i < gs->num_glyphs; i++)
                if (gs->log_clusters[i] < len)
                    pw_units += gs->glyphs[i].geometry.width;
        } else {
            pw_units = pango_glyph_string_get_width(gs);
        }
        if (len == 0)
            continue;
        if (!began) {
            rbs_cv_op(c, R_GSAVE);
            rbs_cv_emit_colour(c, 0, 1);
            rbs_cv_op(c, R_TEXT_BEGIN);
            began = 1;
        }
        /* text matrix: user matrix at the baseline, y flipped back up so glyphs stand upright */
        cairo_matrix_t tm, fl;
        cairo_matrix_init(&fl, 1, 0, 0, -1, bx, by);
        cairo_matrix_multiply(&tm, &fl, &s->m);
        rop *o = rbs_cv_op(c, R_TEXT);
        if (!o || !grow(c, (void **)&c->txt, &c->captxt, c->ntxt, (size_t)len + 1, 1, "out of memory (text)"))
            break;
        o->i = face_of(item->analysis.font);
        o->j = (int)g_utf8_strlen(t, len);
        double v[8] = {font_size_of(item->analysis.font), (double)pw_units / PANGO_SCALE, tm.xx, tm.yx, tm.xy, tm.yy,
                       tm.x0, tm.y0};
        memcpy(o->v, v, sizeof v);
        o->off = c->ntxt;
        o->len = (size_t)len;
        memcpy(c->txt + c->ntxt, t, (size_t)len);
        c->txt[c->ntxt + (size_t)len] = '\0';
        c->ntxt += (size_t)len + 1;
    } while (c->st == RBS_OK && pango_layout_iter_next_run(it));
    pango_layout_iter_free(it);
    if (began) {
        rbs_cv_op(c, R_TEXT_END);
        rbs_cv_op(c, R_GRESTORE);
    }
}

