/* canvas.c — the narrow drawing interface of include/rbs/canvas.h: a cairo back-end (forwarding) and a
 * libharu back-end (vector output into a page of the report).
 *
 * Method (libharu back-end). The canvas keeps its own cairo-style state: a cairo_matrix_t from user space
 * (y down) to PDF page space (y up; one flip in the initial matrix), line width, dash, cap, join, colour
 * and alpha, with a save/restore stack mirrored by GSave/GRestore (clips live in the PDF graphics state).
 * Paths are recorded in page coordinates (so they survive transform changes and fill_preserve can replay
 * them) and written at paint time after the changed state parameters. Arcs become cubic Bézier segments of
 * at most 90° (control distance 4/3·tan(θ/4)·r). Line widths and dashes are scaled by √|det M| at stroke
 * time as cairo does for uniform scales; dashes (integers 1..100 in libharu 2.3's HPDF_Page_SetDash) are
 * written in a scaled coordinate system where the longest dash is 100 units. Alpha: one ExtGState per (stroke,
 * fill) alpha pair, cached per document. Gradients: a 256 x 1 RGB image strip clipped to the path. Image
 * layers: cairo ARGB32 un-premultiplied to RGB (+ a DeviceGray soft mask unless opaque). Text: laid out by
 * pango as in the cairo back-end; each pango run becomes a PDF text run (BT, Tf, Tm, Tc, Tj, ET) at its
 * baseline (pango's run y_offset carries the rise of <sub>/<sup>) in the run's DejaVu face, its character
 * spacing chosen so the run spans exactly pango's advance (pango kerns, libharu does not).
 * ToUnicode: libharu 2.3.0 gives UTF-8 TrueType fonts a ToUnicode stream holding a code-to-CID map
 * (`1 begincidrange <0000> <ffff> 0 endcidrange`), which is not a ToUnicode map (poppler: "Invalid
 * 'begincidrange'"). The font dictionary's stream is rewritten in place with the identity bfrange map the
 * encoding implies (the UTF-8 encoder's codes are the UCS-2 values), using libharu's installed object API
 * (hpdf_objects.h, hpdf_streams.h).
 * References: PDF 1.7 (ISO 32000-1) §8.4 (graphics state), §8.5 (paths), §9.4 (text objects), §9.10.3
 * (ToUnicode CMaps); cairo and pango reference manuals. */
#include "rbs/canvas.h"

#include <hpdf_doc.h>
#include <hpdf_objects.h>
#include <hpdf_streams.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { BK_CAIRO = 0, BK_HPDF = 1 };
enum { OP_MOVE, OP_LINE, OP_CURVE, OP_CLOSE };

typedef struct pstate {
    cairo_matrix_t m; /* user -> page */
    double lw;
    double dash[8];
    int ndash;
    double doff;
    int cap, join;
    double r, g, b, a;
} pstate;

typedef struct pseg {
    int op;
    double p[6]; /* page coordinates */
} pseg;

#define MAX_DEPTH 64
#define MAX_ALPHA 64

struct rbs_canvas_fonts {
    HPDF_Doc pdf;
    HPDF_Font font[RBS_CANVAS_NFONTS];
    int nalpha;
    int akey[MAX_ALPHA]; /* stroke alpha * 1000 * 1001 + fill alpha * 1000 */
    HPDF_ExtGState gs[MAX_ALPHA];
};

struct rbs_canvas {
    int kind;
    int st;
    char msg[RBS_ERRMSG_LEN];
    /* cairo */
    cairo_t *cr;
    /* libharu */
    HPDF_Doc pdf;
    HPDF_Page page;
    rbs_canvas_fonts *fonts;
    pstate s[MAX_DEPTH];
    int depth;
    pseg *path;
    size_t np, cap;
    int has_cur;
    double cx, cy;   /* current point, user space */
    double sx0, sy0; /* start of the current sub-path, user space */
};

/* ------------------------------------------------------------------------------------------------ */
/* errors                                                                                           */

/* The libharu back-end writes page space in units of 1/HPDF_UNITS pt (one Concat at the start of each
 * canvas) so that path coordinates are short integers (exact in libharu's single-precision reals;
 * resolution 0.04 pt = 14 um). Page coordinates times HPDF_UNITS must stay below libharu's largest real,
 * 32767 (HPDF_LIMIT_MAX_REAL; larger values are clamped): pages up to 1310 pt, A3 (1191 pt) included. */
#define HPDF_UNITS 25.0

static void fail(rbs_canvas *c, int status, const char *what)
{
    if (c->st != RBS_OK)
        return;
    c->st = status;
    snprintf(c->msg, sizeof c->msg, "canvas: %s", what);
}

void rbs_canvas_set_error(rbs_canvas *c, int status, const char *what)
{
    if (c)
        fail(c, status, what ? what : "error");
}

static void hcheck(rbs_canvas *c, HPDF_STATUS s, const char *what)
{
    if (s != HPDF_OK && c->st == RBS_OK) {
        char buf[200];
        snprintf(buf, sizeof buf, "libharu error 0x%04X (detail %u) in %s", (unsigned)s,
                 (unsigned)HPDF_GetErrorDetail(c->pdf), what);
        fail(c, RBS_ELIB, buf);
    }
}

int rbs_canvas_status(rbs_canvas *c, rbs_error *err)
{
    if (!c)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL canvas");
    if (c->st == RBS_OK) {
        if (c->kind == BK_CAIRO) {
            cairo_status_t s = cairo_status(c->cr);
            if (s == CAIRO_STATUS_SUCCESS)
                s = cairo_surface_status(cairo_get_target(c->cr));
            if (s != CAIRO_STATUS_SUCCESS)
                fail(c, RBS_ELIB, cairo_status_to_string(s));
        } else if (HPDF_GetError(c->pdf) != HPDF_OK) {
            hcheck(c, HPDF_GetError(c->pdf), "document");
        }
    }
    if (c->st != RBS_OK)
        return rbs_error_set(err, c->st, "%s", c->msg);
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* font cache and the ToUnicode repair                                                              */

int rbs_canvas_fonts_new(HPDF_Doc pdf, rbs_canvas_fonts **out, rbs_error *err)
{
    *out = NULL;
    if (!pdf)
        return rbs_error_set(err, RBS_EINVAL, "canvas fonts: NULL document");
    rbs_canvas_fonts *f = calloc(1, sizeof *f);
    if (!f)
        return rbs_error_set(err, RBS_ENOMEM, "canvas fonts: out of memory");
    f->pdf = pdf;
    *out = f;
    return RBS_OK;
}

void rbs_canvas_fonts_free(rbs_canvas_fonts *f)
{
    free(f);
}

/* Identity ToUnicode CMap for 2-byte codes equal to UCS-2 values: 255 bfranges of 256 codes (one per high
 * byte, surrogates D8..DF left out), at most 100 per block as the CMap specification requires. */
static HPDF_STATUS write_tounicode(HPDF_Stream s)
{
    HPDF_STATUS r = HPDF_OK;
    r |= HPDF_Stream_WriteStr(s, "/CIDInit /ProcSet findresource begin\n12 dict begin\nbegincmap\n"
                                 "/CIDSystemInfo << /Registry (Adobe) /Ordering (UCS) /Supplement 0 >> def\n"
                                 "/CMapName /Adobe-Identity-UCS def\n/CMapType 2 def\n"
                                 "1 begincodespacerange\n<0000> <FFFF>\nendcodespacerange\n");
    int hi[256], n = 0;
    for (int h = 0; h < 256; h++)
        if (h < 0xD8 || h > 0xDF)
            hi[n++] = h;
    for (int k = 0; k < n; k += 100) {
        int m = n - k < 100 ? n - k : 100;
        char buf[64];
        snprintf(buf, sizeof buf, "%d beginbfrange\n", m);
        r |= HPDF_Stream_WriteStr(s, buf);
        for (int j = 0; j < m; j++) {
            snprintf(buf, sizeof buf, "<%02X00> <%02XFF> <%02X00>\n", hi[k + j], hi[k + j], hi[k + j]);
            r |= HPDF_Stream_WriteStr(s, buf);
        }
        r |= HPDF_Stream_WriteStr(s, "endbfrange\n");
    }
    r |= HPDF_Stream_WriteStr(s, "endcmap\nCMapName currentdict /CMap defineresource pop\nend\nend\n");
    return r;
}

static HPDF_STATUS repair_tounicode(HPDF_Font font)
{
    HPDF_Dict fd = (HPDF_Dict)font;
    HPDF_Dict tu = HPDF_Dict_GetItem(fd, "ToUnicode", HPDF_OCLASS_DICT);
    if (!tu || !tu->stream)
        return HPDF_OK; /* nothing to repair (another libharu version) */
    /* the broken stream carries CMap keys in its dictionary; a ToUnicode stream needs none */
    HPDF_Dict_RemoveElement(tu, "Type");
    HPDF_Dict_RemoveElement(tu, "CMapName");
    HPDF_Dict_RemoveElement(tu, "CIDSystemInfo");
    HPDF_Dict_RemoveElement(tu, "WMode");
    HPDF_MemStream_FreeData(tu->stream);
    tu->filter = HPDF_STREAM_FILTER_FLATE_DECODE;
    return write_tounicode(tu->stream);
}

static const char *const font_file[RBS_CANVAS_NFONTS] = {
    "DejaVuSans.ttf",         "DejaVuSans-Bold.ttf", "DejaVuSans-Oblique.ttf", "DejaVuSans-BoldOblique.ttf",
    "DejaVuSansMono.ttf",     "DejaVuSansMono-Bold.ttf"};

int rbs_canvas_fonts_get(rbs_canvas_fonts *f, int which, HPDF_Font *font, rbs_error *err)
{
    *font = NULL;
    if (!f || which < 0 || which >= RBS_CANVAS_NFONTS)
        return rbs_error_set(err, RBS_EINVAL, "canvas fonts: font %d outside 0..%d", which, RBS_CANVAS_NFONTS - 1);
    if (f->font[which]) {
        *font = f->font[which];
        return RBS_OK;
    }
    char path[512];
    snprintf(path, sizeof path, "%s%s", RBS_CANVAS_FONT_DIR, font_file[which]);
    /* HPDF_UseUTFEncodings fails when called twice (report.c calls it): register only when missing */
    if (!HPDF_Doc_FindEncoder(f->pdf, "UTF-8")) /* looks up without raising an error */
        HPDF_UseUTFEncodings(f->pdf);
    const char *name = HPDF_LoadTTFontFromFile(f->pdf, path, HPDF_TRUE);
    HPDF_Font h = name ? HPDF_GetFont(f->pdf, name, "UTF-8") : NULL;
    if (!h || HPDF_GetError(f->pdf) != HPDF_OK)
        return rbs_error_set(err, RBS_ELIB, "canvas: cannot load font %s (Debian package fonts-dejavu-core): libharu error 0x%04X",
                             path, (unsigned)HPDF_GetError(f->pdf));
    if (repair_tounicode(h) != HPDF_OK)
        return rbs_error_set(err, RBS_ELIB, "canvas: cannot rewrite the ToUnicode map of %s", path);
    f->font[which] = h;
    *font = h;
    return RBS_OK;
}

static HPDF_ExtGState alpha_state(rbs_canvas *c, double as, double af)
{
    rbs_canvas_fonts *f = c->fonts;
    int ks = (int)lround(fmin(fmax(as, 0), 1) * 1000), kf = (int)lround(fmin(fmax(af, 0), 1) * 1000);
    int key = ks * 1001 + kf;
    for (int i = 0; i < f->nalpha; i++)
        if (f->akey[i] == key)
            return f->gs[i];
    if (f->nalpha == MAX_ALPHA) {
        fail(c, RBS_ELIB, "more than 64 distinct alpha values in one document");
        return NULL;
    }
    HPDF_ExtGState g = HPDF_CreateExtGState(c->pdf);
    if (!g) {
        hcheck(c, HPDF_GetError(c->pdf), "HPDF_CreateExtGState");
        return NULL;
    }
    hcheck(c, HPDF_ExtGState_SetAlphaStroke(g, (HPDF_REAL)(ks / 1000.0)), "SetAlphaStroke");
    hcheck(c, HPDF_ExtGState_SetAlphaFill(g, (HPDF_REAL)(kf / 1000.0)), "SetAlphaFill");
    f->akey[f->nalpha] = key;
    f->gs[f->nalpha++] = g;
    return g;
}

/* ------------------------------------------------------------------------------------------------ */
/* construction                                                                                     */

int rbs_canvas_new_cairo(cairo_t *cr, rbs_canvas **out, rbs_error *err)
{
    *out = NULL;
    if (!cr)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL cairo context");
    rbs_canvas *c = calloc(1, sizeof *c);
    if (!c)
        return rbs_error_set(err, RBS_ENOMEM, "canvas: out of memory");
    c->kind = BK_CAIRO;
    c->cr = cr;
    *out = c;
    return RBS_OK;
}

int rbs_canvas_new_hpdf(HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left, double bottom,
                        double w, double h, rbs_canvas **out, rbs_error *err)
{
    *out = NULL;
    if (!pdf || !page || !fonts)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL document, page or font cache");
    if (!(w > 0) || !(h > 0) || !isfinite(left) || !isfinite(bottom) || !isfinite(w) || !isfinite(h))
        return rbs_error_set(err, RBS_EINVAL, "canvas: rectangle %g x %g at (%g, %g) must have a finite positive size",
                             w, h, left, bottom);
    if (fabs(left) + w > 32767.0 / HPDF_UNITS || fabs(bottom) + h > 32767.0 / HPDF_UNITS)
        return rbs_error_set(err, RBS_EINVAL, "canvas: rectangle reaches beyond %.0f pt (page too large)",
                             32767.0 / HPDF_UNITS);
    rbs_canvas *c = calloc(1, sizeof *c);
    if (!c)
        return rbs_error_set(err, RBS_ENOMEM, "canvas: out of memory");
    c->kind = BK_HPDF;
    c->pdf = pdf;
    c->page = page;
    c->fonts = fonts;
    pstate *s = &c->s[0];
    /* the one flip (y down -> y up), into page space in units of 1/HPDF_UNITS pt (see emit_path) */
    cairo_matrix_init(&s->m, HPDF_UNITS, 0, 0, -HPDF_UNITS, left * HPDF_UNITS, (bottom + h) * HPDF_UNITS);
    s->lw = 2.0;                                              /* cairo's defaults */
    s->cap = RBS_CANVAS_CAP_BUTT;
    s->join = RBS_CANVAS_JOIN_MITER;
    s->a = 1.0;
    hcheck(c, HPDF_Page_GSave(page), "GSave");
    hcheck(c, HPDF_Page_Rectangle(page, (HPDF_REAL)left, (HPDF_REAL)bottom, (HPDF_REAL)w, (HPDF_REAL)h), "clip");
    hcheck(c, HPDF_Page_Clip(page), "clip");
    hcheck(c, HPDF_Page_EndPath(page), "clip");
    hcheck(c, HPDF_Page_Concat(page, (HPDF_REAL)(1.0 / HPDF_UNITS), 0, 0, (HPDF_REAL)(1.0 / HPDF_UNITS), 0, 0), "Concat");
    /* PDF defaults differ from cairo's: set width, cap, join, colours explicitly */
    hcheck(c, HPDF_Page_SetLineWidth(page, (HPDF_REAL)(2.0 * HPDF_UNITS)), "SetLineWidth");
    hcheck(c, HPDF_Page_SetLineCap(page, HPDF_BUTT_END), "SetLineCap");
    hcheck(c, HPDF_Page_SetLineJoin(page, HPDF_MITER_JOIN), "SetLineJoin");
    hcheck(c, HPDF_Page_SetRGBStroke(page, 0, 0, 0), "SetRGBStroke");
    hcheck(c, HPDF_Page_SetRGBFill(page, 0, 0, 0), "SetRGBFill");
    *out = c;
    if (c->st != RBS_OK) {
        int st = rbs_error_set(err, c->st, "%s", c->msg);
        rbs_canvas_free(c);
        *out = NULL;
        return st;
    }
    return RBS_OK;
}

void rbs_canvas_free(rbs_canvas *c)
{
    if (!c)
        return;
    if (c->kind == BK_HPDF) {
        while (c->depth > 0) {
            HPDF_Page_GRestore(c->page);
            c->depth--;
        }
        HPDF_Page_GRestore(c->page);
    }
    free(c->path);
    free(c);
}

/* ------------------------------------------------------------------------------------------------ */
/* state                                                                                            */

static pstate *S(rbs_canvas *c) { return &c->s[c->depth]; }

void rbs_canvas_save(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_save(c->cr);
        return;
    }
    if (c->depth + 1 >= MAX_DEPTH) {
        fail(c, RBS_ELIB, "save nested deeper than 63 levels");
        return;
    }
    c->s[c->depth + 1] = c->s[c->depth];
    c->depth++;
    hcheck(c, HPDF_Page_GSave(c->page), "GSave");
}

void rbs_canvas_restore(rbs_canvas *c)
{
    if (c->kind == BK_CAIRO) {
        cairo_restore(c->cr);
        return;
    }
    if (c->depth == 0) {
        fail(c, RBS_ELIB, "restore without a matching save");
        return;
    }
    c->depth--;
    hcheck(c, HPDF_Page_GRestore(c->page), "GRestore");
}

void rbs_canvas_translate(rbs_canvas *c, double tx, double ty)
{
    if (c->kind == BK_CAIRO)
        cairo_translate(c->cr, tx, ty);
    else
        cairo_matrix_translate(&S(c)->m, tx, ty);
}

void rbs_canvas_scale(rbs_canvas *c, double sx, double sy)
{
    if (c->kind == BK_CAIRO)
        cairo_scale(c->cr, sx, sy);
    else
        cairo_matrix_scale(&S(c)->m, sx, sy);
}

void rbs_canvas_rotate(rbs_canvas *c, double angle)
{
    if (c->kind == BK_CAIRO)
        cairo_rotate(c->cr, angle);
    else
        cairo_matrix_rotate(&S(c)->m, angle);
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
    pstate *s = S(c);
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
        S(c)->lw = w;
}

void rbs_canvas_set_dash(rbs_canvas *c, const double *dashes, int n, double offset)
{
    if (n < 0 || n > 8) {
        fail(c, RBS_ELIB, "dash pattern must have 0..8 lengths");
        return;
    }
    if (c->kind == BK_CAIRO) {
        cairo_set_dash(c->cr, dashes, n, offset);
        return;
    }
    pstate *s = S(c);
    s->ndash = n;
    for (int i = 0; i < n; i++)
        s->dash[i] = dashes[i];
    s->doff = offset;
}

void rbs_canvas_set_line_cap(rbs_canvas *c, int cap)
{
    if (c->kind == BK_CAIRO) {
        cairo_set_line_cap(c->cr, cap == RBS_CANVAS_CAP_ROUND    ? CAIRO_LINE_CAP_ROUND
                                  : cap == RBS_CANVAS_CAP_SQUARE ? CAIRO_LINE_CAP_SQUARE
                                                                 : CAIRO_LINE_CAP_BUTT);
        return;
    }
    S(c)->cap = cap;
}

void rbs_canvas_set_line_join(rbs_canvas *c, int join)
{
    if (c->kind == BK_CAIRO) {
        cairo_set_line_join(c->cr, join == RBS_CANVAS_JOIN_ROUND   ? CAIRO_LINE_JOIN_ROUND
                                   : join == RBS_CANVAS_JOIN_BEVEL ? CAIRO_LINE_JOIN_BEVEL
                                                                   : CAIRO_LINE_JOIN_MITER);
        return;
    }
    S(c)->join = join;
}

/* ------------------------------------------------------------------------------------------------ */
/* paths                                                                                            */

static void push(rbs_canvas *c, int op, const double *p, int n)
{
    if (c->np == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 64;
        pseg *q = realloc(c->path, cap * sizeof *q);
        if (!q) {
            fail(c, RBS_ENOMEM, "out of memory (path)");
            return;
        }
        c->path = q;
        c->cap = cap;
    }
    pseg *g = &c->path[c->np++];
    g->op = op;
    memset(g->p, 0, sizeof g->p);
    const cairo_matrix_t *m = &S(c)->m;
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

static void emit_path(rbs_canvas *c, double scale)
{
    HPDF_Page p = c->page;
    for (size_t i = 0; i < c->np; i++) {
        const pseg *g = &c->path[i];
        double q[6];
        /* whole units of 1/HPDF_UNITS pt (far below what any device resolves): short integers, exact in
         * libharu's single-precision reals (a real such as 305.07 would print as 305.07001) */
        for (int k = 0; k < 6; k++)
            q[k] = round(g->p[k] * scale);
        switch (g->op) {
        case OP_MOVE: hcheck(c, HPDF_Page_MoveTo(p, (HPDF_REAL)q[0], (HPDF_REAL)q[1]), "MoveTo"); break;
        case OP_LINE: hcheck(c, HPDF_Page_LineTo(p, (HPDF_REAL)q[0], (HPDF_REAL)q[1]), "LineTo"); break;
        case OP_CURVE:
            hcheck(c, HPDF_Page_CurveTo(p, (HPDF_REAL)q[0], (HPDF_REAL)q[1], (HPDF_REAL)q[2], (HPDF_REAL)q[3],
                                        (HPDF_REAL)q[4], (HPDF_REAL)q[5]),
                   "CurveTo");
            break;
        default: hcheck(c, HPDF_Page_ClosePath(p), "ClosePath"); break;
        }
    }
}

/* the linear scale of the current matrix (exact for uniform scales and rotations) */
static double mscale(const cairo_matrix_t *m)
{
    return sqrt(fabs(m->xx * m->yy - m->xy * m->yx));
}

static void emit_colour(rbs_canvas *c, int stroke, int fill)
{
    const pstate *s = S(c);
    if (stroke)
        hcheck(c, HPDF_Page_SetRGBStroke(c->page, (HPDF_REAL)s->r, (HPDF_REAL)s->g, (HPDF_REAL)s->b), "SetRGBStroke");
    if (fill)
        hcheck(c, HPDF_Page_SetRGBFill(c->page, (HPDF_REAL)s->r, (HPDF_REAL)s->g, (HPDF_REAL)s->b), "SetRGBFill");
    HPDF_ExtGState g = alpha_state(c, stroke ? s->a : 1.0, fill ? s->a : 1.0);
    if (g)
        hcheck(c, HPDF_Page_SetExtGState(c->page, g), "SetExtGState");
}

static void do_stroke(rbs_canvas *c, int preserve)
{
    if (c->kind == BK_CAIRO) {
        if (preserve)
            cairo_stroke_preserve(c->cr);
        else
            cairo_stroke(c->cr);
        return;
    }
    if (c->np > 0 && c->st == RBS_OK && S(c)->lw > 0) { /* PDF's width 0 is a hairline, cairo's nothing */
        const pstate *s = S(c);
        HPDF_Page p = c->page;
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
        hcheck(c, HPDF_Page_GSave(p), "GSave");
        emit_colour(c, 1, 0);
        hcheck(c, HPDF_Page_SetLineCap(p, s->cap == RBS_CANVAS_CAP_ROUND    ? HPDF_ROUND_END
                                          : s->cap == RBS_CANVAS_CAP_SQUARE ? HPDF_PROJECTING_SCUARE_END
                                                                            : HPDF_BUTT_END),
               "SetLineCap");
        hcheck(c, HPDF_Page_SetLineJoin(p, s->join == RBS_CANVAS_JOIN_ROUND   ? HPDF_ROUND_JOIN
                                           : s->join == RBS_CANVAS_JOIN_BEVEL ? HPDF_BEVEL_JOIN
                                                                              : HPDF_MITER_JOIN),
               "SetLineJoin");
        if (s->ndash > 0) {
            hcheck(c, HPDF_Page_Concat(p, (HPDF_REAL)(1 / f), 0, 0, (HPDF_REAL)(1 / f), 0, 0), "Concat");
            HPDF_UINT16 d[8];
            double tot = 0;
            for (int i = 0; i < s->ndash; i++) {
                double v = round(s->dash[i] * k * f);
                d[i] = (HPDF_UINT16)fmin(fmax(v, 1), 100);
                tot += d[i];
            }
            double ph = fmod(s->doff * k * f, tot);
            hcheck(c, HPDF_Page_SetDash(p, d, (HPDF_UINT)s->ndash, (HPDF_UINT)lround(ph < 0 ? ph + tot : ph)), "SetDash");
        }
        hcheck(c, HPDF_Page_SetLineWidth(p, (HPDF_REAL)(s->lw * k * f)), "SetLineWidth");
        emit_path(c, f);
        hcheck(c, HPDF_Page_Stroke(p), "Stroke");
        hcheck(c, HPDF_Page_GRestore(p), "GRestore");
    }
    if (!preserve)
        rbs_canvas_new_path(c);
}

void rbs_canvas_stroke(rbs_canvas *c) { do_stroke(c, 0); }
void rbs_canvas_stroke_preserve(rbs_canvas *c) { do_stroke(c, 1); }

static void do_fill(rbs_canvas *c, int preserve)
{
    if (c->kind == BK_CAIRO) {
        if (preserve)
            cairo_fill_preserve(c->cr);
        else
            cairo_fill(c->cr);
        return;
    }
    if (c->np > 0 && c->st == RBS_OK) {
        hcheck(c, HPDF_Page_GSave(c->page), "GSave");
        emit_colour(c, 0, 1);
        emit_path(c, 1.0);
        hcheck(c, HPDF_Page_Fill(c->page), "Fill");
        hcheck(c, HPDF_Page_GRestore(c->page), "GRestore");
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
        emit_path(c, 1.0);
        hcheck(c, HPDF_Page_Clip(c->page), "Clip");
        hcheck(c, HPDF_Page_EndPath(c->page), "EndPath");
    }
    rbs_canvas_new_path(c);
}

/* ------------------------------------------------------------------------------------------------ */
/* gradients and images                                                                             */

/* Draws img on the unit square mapped by the user-space matrix u (unit square -> user), PDF style. */
static void draw_unit_image(rbs_canvas *c, HPDF_Image img, const cairo_matrix_t *u)
{
    cairo_matrix_t m;
    cairo_matrix_multiply(&m, u, &S(c)->m);
    HPDF_Page p = c->page;
    hcheck(c, HPDF_Page_GSave(p), "GSave");
    hcheck(c, HPDF_Page_Concat(p, (HPDF_REAL)m.xx, (HPDF_REAL)m.yx, (HPDF_REAL)m.xy, (HPDF_REAL)m.yy, (HPDF_REAL)m.x0,
                               (HPDF_REAL)m.y0),
           "Concat");
    hcheck(c, HPDF_Page_DrawImage(p, img, 0, 0, 1, 1), "DrawImage");
    hcheck(c, HPDF_Page_GRestore(p), "GRestore");
}

void rbs_canvas_fill_linear(rbs_canvas *c, double x0, double y0, double x1, double y1, const double *off,
                            const double *rgb, int n)
{
    if (n < 1) {
        fail(c, RBS_ELIB, "gradient without colour stops");
        return;
    }
    if (c->kind == BK_CAIRO) {
        cairo_pattern_t *g = cairo_pattern_create_linear(x0, y0, x1, y1);
        for (int k = 0; k < n; k++)
            cairo_pattern_add_color_stop_rgb(g, off[k], rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]);
        cairo_pattern_set_extend(g, CAIRO_EXTEND_PAD);
        cairo_save(c->cr);
        cairo_set_source(c->cr, g);
        cairo_fill(c->cr);
        cairo_restore(c->cr);
        cairo_pattern_destroy(g);
        return;
    }
    if (c->np == 0 || c->st != RBS_OK) {
        rbs_canvas_new_path(c);
        return;
    }
    enum { NS = 256 };
    unsigned char px[3 * NS];
    for (int i = 0; i < NS; i++) {
        double t = (i + 0.5) / NS;
        int k = 0;
        while (k + 1 < n && off[k + 1] < t)
            k++;
        double w = 0;
        int k2 = k;
        if (t > off[k] && k + 1 < n) {
            k2 = k + 1;
            w = off[k2] > off[k] ? (t - off[k]) / (off[k2] - off[k]) : 1;
        }
        for (int ch = 0; ch < 3; ch++) {
            double v = (1 - w) * rgb[3 * k + ch] + w * rgb[3 * k2 + ch];
            px[3 * i + ch] = (unsigned char)lround(fmin(fmax(v, 0), 1) * 255);
        }
    }
    HPDF_Image img = HPDF_LoadRawImageFromMem(c->pdf, px, NS, 1, HPDF_CS_DEVICE_RGB, 8);
    if (!img) {
        hcheck(c, HPDF_GetError(c->pdf), "gradient image");
        return;
    }
    /* the path's extent in user space bounds how far the strip must reach across the axis */
    cairo_matrix_t inv = S(c)->m;
    cairo_matrix_invert(&inv);
    double L = 0;
    for (size_t i = 0; i < c->np; i++)
        for (int k = 0; k < (c->path[i].op == OP_CURVE ? 3 : c->path[i].op == OP_CLOSE ? 0 : 1); k++) {
            double x = c->path[i].p[2 * k], y = c->path[i].p[2 * k + 1];
            cairo_matrix_transform_point(&inv, &x, &y);
            L = fmax(L, hypot(x - x0, y - y0));
        }
    double ux = x1 - x0, uy = y1 - y0, len = hypot(ux, uy);
    if (!(len > 0)) {
        rbs_canvas_new_path(c);
        return;
    }
    double nx = -uy / len * 2 * (L + 1), ny = ux / len * 2 * (L + 1);
    hcheck(c, HPDF_Page_GSave(c->page), "GSave");
    emit_path(c, 1.0);
    hcheck(c, HPDF_Page_Clip(c->page), "Clip");
    hcheck(c, HPDF_Page_EndPath(c->page), "EndPath");
    /* pad: the end colours beyond the ends, as two long bands */
    pstate *s = S(c);
    double sr = s->r, sg = s->g, sb = s->b, sa = s->a;
    for (int e = 0; e < 2; e++) {
        const double *col = &rgb[3 * (e ? n - 1 : 0)];
        double bx = e ? x1 : x0, by = e ? y1 : y0, dir = e ? 1 : -1;
        double ex = ux / len * (L + len + 1) * dir, ey = uy / len * (L + len + 1) * dir;
        rbs_canvas_set_rgb(c, col[0], col[1], col[2]);
        size_t save = c->np, savecap = c->cap;
        pseg *keep = c->path;
        c->path = NULL;
        c->np = c->cap = 0;
        int hc = c->has_cur;
        rbs_canvas_move_to(c, bx - nx / 2, by - ny / 2);
        rbs_canvas_line_to(c, bx + nx / 2, by + ny / 2);
        rbs_canvas_line_to(c, bx + nx / 2 + ex, by + ny / 2 + ey);
        rbs_canvas_line_to(c, bx - nx / 2 + ex, by - ny / 2 + ey);
        rbs_canvas_close_path(c);
        emit_colour(c, 0, 1);
        emit_path(c, 1.0);
        hcheck(c, HPDF_Page_Fill(c->page), "Fill");
        free(c->path);
        c->path = keep;
        c->np = save;
        c->cap = savecap;
        c->has_cur = hc;
    }
    rbs_canvas_set_rgba(c, sr, sg, sb, sa);
    /* image x axis along (x0,y0)->(x1,y1), image y across; image space (0,0)-(1,1), row 0 at t = 1 */
    cairo_matrix_t u;
    cairo_matrix_init(&u, ux, uy, nx, ny, x0 - nx / 2, y0 - ny / 2);
    draw_unit_image(c, img, &u);
    hcheck(c, HPDF_Page_GRestore(c->page), "GRestore");
    rbs_canvas_new_path(c);
}

/* PDF back end of the raster layers: an RGB plane and an alpha plane of iw x ih pixels each. */
static int pdf_layer_alloc(rbs_canvas *c, int iw, int ih, unsigned char **rgb, unsigned char **al, const char *oom)
{
    size_t npx = (size_t)iw * (size_t)ih;
    *rgb = malloc(3 * npx);
    *al = malloc(npx);
    if (!*rgb || !*al) {
        free(*rgb);
        free(*al);
        *rgb = *al = NULL;
        fail(c, RBS_ENOMEM, oom);
        return RBS_ENOMEM;
    }
    return RBS_OK;
}

/* Loads the planes as an image (with the alpha plane as soft mask when with_alpha), frees both planes, and
 * paints the image into the user rectangle (x, y, w, h), image row 0 on top. */
static void pdf_layer_place(rbs_canvas *c, unsigned char *rgb, unsigned char *al, int iw, int ih, int with_alpha,
                            const char *what, double x, double y, double w, double h)
{
    HPDF_Image img = HPDF_LoadRawImageFromMem(c->pdf, rgb, (HPDF_UINT)iw, (HPDF_UINT)ih, HPDF_CS_DEVICE_RGB, 8);
    if (img && with_alpha) {
        HPDF_Image m = HPDF_LoadRawImageFromMem(c->pdf, al, (HPDF_UINT)iw, (HPDF_UINT)ih, HPDF_CS_DEVICE_GRAY, 8);
        if (m)
            hcheck(c, HPDF_Image_AddSMask(img, m), "AddSMask");
    }
    free(rgb);
    free(al);
    if (!img || HPDF_GetError(c->pdf) != HPDF_OK) {
        hcheck(c, HPDF_GetError(c->pdf), what);
        return;
    }
    cairo_matrix_t u;
    cairo_matrix_init(&u, w, 0, 0, -h, x, y + h); /* unit square -> user rectangle, image row 0 on top */
    draw_unit_image(c, img, &u);
}

void rbs_canvas_image(rbs_canvas *c, const unsigned char *data, int iw, int ih, int stride, double x, double y,
                      double w, double h, int smooth)
{
    if (iw <= 0 || ih <= 0 || stride < 4 * iw || !data) {
        fail(c, RBS_ELIB, "image layer: bad size or stride");
        return;
    }
    if (c->kind == BK_CAIRO) {
        cairo_surface_t *img = cairo_image_surface_create_for_data((unsigned char *)data, CAIRO_FORMAT_ARGB32, iw, ih,
                                                                   stride);
        cairo_save(c->cr);
        cairo_rectangle(c->cr, x, y, w, h);
        cairo_clip(c->cr);
        cairo_translate(c->cr, x, y);
        cairo_scale(c->cr, w / iw, h / ih);
        cairo_set_source_surface(c->cr, img, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(c->cr), smooth ? CAIRO_FILTER_GOOD : CAIRO_FILTER_NEAREST);
        cairo_pattern_set_extend(cairo_get_source(c->cr), CAIRO_EXTEND_PAD);
        cairo_paint(c->cr);
        cairo_restore(c->cr);
        cairo_surface_destroy(img);
        return;
    }
    if (c->st != RBS_OK)
        return;
    unsigned char *rgb, *al;
    if (pdf_layer_alloc(c, iw, ih, &rgb, &al, "out of memory (image layer)") != RBS_OK)
        return;
    int opaque = 1;
    for (int j = 0; j < ih; j++) {
        const uint32_t *row = (const uint32_t *)(const void *)(data + (size_t)stride * j);
        for (int i = 0; i < iw; i++) {
            uint32_t v = row[i];
            unsigned a = v >> 24, ch[3] = {(v >> 16) & 255u, (v >> 8) & 255u, v & 255u};
            size_t q = (size_t)j * iw + i;
            al[q] = (unsigned char)a;
            if (a != 255)
                opaque = 0;
            for (int k = 0; k < 3; k++)
                rgb[3 * q + k] = (unsigned char)(a ? (ch[k] * 255u + a / 2) / a : 255u);
        }
    }
    (void)smooth; /* PDF viewers choose; libharu 2.3 cannot set /Interpolate */
    pdf_layer_place(c, rgb, al, iw, ih, !opaque, "image layer", x, y, w, h);
}

void rbs_canvas_mask(rbs_canvas *c, const unsigned char *alpha, int iw, int ih, int stride, double x, double y,
                     double w, double h)
{
    if (iw <= 0 || ih <= 0 || stride < iw || !alpha) {
        fail(c, RBS_ELIB, "mask layer: bad size or stride");
        return;
    }
    if (c->kind == BK_CAIRO) {
        cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_A8, iw, ih);
        if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(img);
            fail(c, RBS_ENOMEM, "out of memory (mask layer)");
            return;
        }
        cairo_surface_flush(img);
        unsigned char *d = cairo_image_surface_get_data(img);
        int ds = cairo_image_surface_get_stride(img);
        for (int j = 0; j < ih; j++)
            memcpy(d + (size_t)ds * j, alpha + (size_t)stride * j, (size_t)iw);
        cairo_surface_mark_dirty(img);
        cairo_pattern_t *pat = cairo_pattern_create_for_surface(img);
        cairo_pattern_set_filter(pat, CAIRO_FILTER_GOOD);
        cairo_pattern_set_extend(pat, CAIRO_EXTEND_PAD);
        cairo_matrix_t pm;
        cairo_matrix_init(&pm, iw / w, 0, 0, ih / h, -x * iw / w, -y * ih / h); /* user -> mask pixels */
        cairo_pattern_set_matrix(pat, &pm);
        cairo_save(c->cr);
        cairo_rectangle(c->cr, x, y, w, h);
        cairo_clip(c->cr);
        cairo_mask(c->cr, pat);
        cairo_restore(c->cr);
        cairo_pattern_destroy(pat);
        cairo_surface_destroy(img);
        return;
    }
    if (c->st != RBS_OK)
        return;
    unsigned char *rgb, *al;
    if (pdf_layer_alloc(c, iw, ih, &rgb, &al, "out of memory (mask layer)") != RBS_OK)
        return;
    const pstate *s = S(c);
    unsigned char col[3] = {(unsigned char)lround(s->r * 255), (unsigned char)lround(s->g * 255),
                            (unsigned char)lround(s->b * 255)};
    for (int j = 0; j < ih; j++)
        for (int i = 0; i < iw; i++) {
            size_t q = (size_t)j * iw + i;
            memcpy(rgb + 3 * q, col, 3); /* one colour: compresses to almost nothing */
            al[q] = (unsigned char)lround(alpha[(size_t)stride * j + i] * s->a);
        }
    pdf_layer_place(c, rgb, al, iw, ih, 1, "mask layer", x, y, w, h);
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
        fail(c, RBS_ENOMEM, "out of memory (pango context)");
        return NULL;
    }
    font_options(ctx);
    PangoLayout *lay = pango_layout_new(ctx);
    g_object_unref(ctx);
    if (!lay) {
        fail(c, RBS_ENOMEM, "out of memory (pango layout)");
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
            fail(c, RBS_ELIB, buf);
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
    const pstate *s = S(c);
    HPDF_Page p = c->page;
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
        double size = font_size_of(item->analysis.font);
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
        double pw = (double)pw_units / PANGO_SCALE;
        HPDF_Font font;
        rbs_error e;
        if (rbs_canvas_fonts_get(c->fonts, face_of(item->analysis.font), &font, &e) != RBS_OK) {
            fail(c, e.status, e.msg);
            break;
        }
        if (!began) {
            hcheck(c, HPDF_Page_GSave(p), "GSave");
            emit_colour(c, 0, 1);
            hcheck(c, HPDF_Page_BeginText(p), "BeginText");
            began = 1;
        }
        HPDF_TextWidth tw = HPDF_Font_TextWidth(font, (const HPDF_BYTE *)t, (HPDF_UINT)len);
        double hw = tw.width * size / 1000.0;
        long nch = g_utf8_strlen(t, len);
        double tc = nch > 0 ? (pw - hw) / (double)nch : 0;
        /* text matrix: user matrix at the baseline, y flipped back up so glyphs stand upright */
        cairo_matrix_t tm, fl;
        cairo_matrix_init(&fl, 1, 0, 0, -1, bx, by);
        cairo_matrix_multiply(&tm, &fl, &s->m);
        hcheck(c, HPDF_Page_SetFontAndSize(p, font, (HPDF_REAL)size), "SetFontAndSize");
        hcheck(c, HPDF_Page_SetCharSpace(p, (HPDF_REAL)tc), "SetCharSpace");
        hcheck(c, HPDF_Page_SetTextMatrix(p, (HPDF_REAL)tm.xx, (HPDF_REAL)tm.yx, (HPDF_REAL)tm.xy, (HPDF_REAL)tm.yy,
                                          (HPDF_REAL)tm.x0, (HPDF_REAL)tm.y0),
               "SetTextMatrix");
        char *dup = g_strndup(t, (gsize)len);
        hcheck(c, HPDF_Page_ShowText(p, dup), "ShowText");
        g_free(dup);
    } while (c->st == RBS_OK && pango_layout_iter_next_run(it));
    pango_layout_iter_free(it);
    if (began) {
        hcheck(c, HPDF_Page_EndText(p), "EndText");
        hcheck(c, HPDF_Page_GRestore(p), "GRestore");
    }
}
