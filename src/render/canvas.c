/* canvas.c — the narrow drawing interface of include/rbs/canvas.h: a cairo back-end (forwarding), a
 * recording back-end (a display list of PDF drawing operations, no document needed) and a libharu
 * back-end (a recording replayed into a page of the report as it goes).
 *
 * Method (libharu and recording back-ends). The canvas keeps its own cairo-style state: a cairo_matrix_t
 * from user space (y down) to the region's PDF space (y up; one flip in the initial matrix), line width,
 * dash, cap, join, colour and alpha, with a save/restore stack mirrored by GSave/GRestore (clips live in
 * the PDF graphics state). Paths are recorded in region coordinates (so they survive transform changes and
 * fill_preserve can replay them) and written at paint time after the changed state parameters. Arcs
 * become cubic Bézier segments of at most 90° (control distance 4/3·tan(θ/4)·r). Line widths and dashes
 * are scaled by √|det M| at stroke time as cairo does for uniform scales; dashes (integers 1..100 in
 * libharu 2.3's HPDF_Page_SetDash) are written in a scaled coordinate system where the longest dash is
 * 100 units. Alpha: one ExtGState per (stroke, fill) alpha pair, cached per document. Gradients: a 256 x 1
 * RGB image strip clipped to the path. Image layers: cairo ARGB32 un-premultiplied to RGB (+ a DeviceGray
 * soft mask unless opaque); coverage masks: a 1 x 1 RGB image of the colour with the mask as its soft
 * mask (PDF 1.7 §11.6.5.3: a soft mask need not have its image's size). Text: laid out by pango as in the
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
 * ToUnicode: libharu 2.3.0 gives UTF-8 TrueType fonts a ToUnicode stream holding a code-to-CID map
 * (`1 begincidrange <0000> <ffff> 0 endcidrange`), which is not a ToUnicode map (poppler: "Invalid
 * 'begincidrange'"). The font dictionary's stream is rewritten in place with the identity bfrange map the
 * encoding implies (the UTF-8 encoder's codes are the UCS-2 values), using libharu's installed object API
 * (hpdf_objects.h, hpdf_streams.h).
 * References: PDF 1.7 (ISO 32000-1) §8.4 (graphics state), §8.5 (paths), §9.4 (text objects), §9.10.3
 * (ToUnicode CMaps), §11.6.5.3 (soft-mask images); cairo and pango reference manuals. */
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

enum { BK_CAIRO = 0, BK_HPDF = 1, BK_REC = 2 };
enum { OP_MOVE, OP_LINE, OP_CURVE, OP_CLOSE };

/* display-list operations (one libharu call each, unless noted) */
enum {
    R_GSAVE, R_GRESTORE, R_PATH /* MoveTo + the path text */, R_FILL, R_STROKE, R_CLIP /* Clip + EndPath */,
    R_RGB_STROKE, R_RGB_FILL, R_ALPHA /* ExtGState of the (stroke, fill) alpha pair */, R_CAP, R_JOIN,
    R_WIDTH, R_DASH, R_CONCAT, R_TEXT_BEGIN, R_TEXT_END, R_TEXT /* font, Tf, Tc, Tm, Tj */,
    R_IMAGE /* image object(s), GSave, Concat, DrawImage, GRestore */
};

typedef struct pstate {
    cairo_matrix_t m; /* user -> region (PDF units of 1/HPDF_UNITS pt, y up) */
    double lw;
    double dash[8];
    int ndash;
    double doff;
    int cap, join;
    double r, g, b, a;
} pstate;

typedef struct pseg {
    int op;
    double p[6]; /* region coordinates */
} pseg;

typedef struct rop {
    int op;
    int i, j;           /* integer arguments: cap, join, dash count + phase, font + characters, image size */
    int rw, rh, alpha;  /* images: RGB plane size, 1 when an alpha plane (i x j) follows it */
    double v[8];        /* real arguments */
    size_t off, len;    /* path or text bytes in the canvas's text buffer */
    unsigned char *px;  /* images: owned pixels (RGB plane, then the alpha plane) */
} rop;

#define MAX_DEPTH 64
#define MAX_ALPHA 64

struct rbs_canvas_fonts {
    HPDF_Doc pdf;
    HPDF_Font font[RBS_CANVAS_NFONTS];
    int nalpha;
    int akey[MAX_ALPHA]; /* stroke alpha * 1000 * 1001 + fill alpha * 1000 */
    HPDF_ExtGState gs[MAX_ALPHA];
};

/* where a recording is replayed, and the first failure there */
typedef struct player {
    HPDF_Doc pdf;
    HPDF_Page page;
    rbs_canvas_fonts *fonts;
    double left, bottom;
    int st;
    char msg[RBS_ERRMSG_LEN];
} player;

struct rbs_canvas {
    int kind;
    int st;
    char msg[RBS_ERRMSG_LEN];
    /* cairo */
    cairo_t *cr;
    /* recording (BK_REC, BK_HPDF) */
    double w, h; /* region [pt] */
    pstate s[MAX_DEPTH];
    int depth;
    pseg *path;
    size_t np, cap;
    int has_cur;
    double cx, cy;   /* current point, user space */
    double sx0, sy0; /* start of the current sub-path, user space */
    rop *ops;
    size_t nops, capops;
    char *txt;
    size_t ntxt, captxt;
    /* BK_HPDF: the page the recording goes to, how much of it has gone */
    player pl;
    size_t done;
    int opened;
};

/* ------------------------------------------------------------------------------------------------ */
/* errors                                                                                           */

/* The libharu back-end writes region space in units of 1/HPDF_UNITS pt (one Concat at the start of each
 * canvas) so that path coordinates are short integers (exact in libharu's single-precision reals;
 * resolution 0.04 pt = 14 um). Region coordinates times HPDF_UNITS must stay below libharu's largest real,
 * 32767 (HPDF_LIMIT_MAX_REAL; larger values are clamped): regions up to 1310 pt, A3 (1191 pt) included. */
#define HPDF_UNITS 25.0
#define MAX_PT (32767.0 / HPDF_UNITS)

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

static void pfail(player *p, int status, const char *what)
{
    if (p->st != RBS_OK)
        return;
    p->st = status;
    snprintf(p->msg, sizeof p->msg, "canvas: %s", what);
}

static void hcheck(player *p, HPDF_STATUS s, const char *what)
{
    if (s != HPDF_OK && p->st == RBS_OK) {
        char buf[200];
        snprintf(buf, sizeof buf, "libharu error 0x%04X (detail %u) in %s", (unsigned)s,
                 (unsigned)HPDF_GetErrorDetail(p->pdf), what);
        pfail(p, RBS_ELIB, buf);
    }
}

static void flush(rbs_canvas *c);

int rbs_canvas_status(rbs_canvas *c, rbs_error *err)
{
    if (!c)
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL canvas");
    if (c->kind == BK_HPDF)
        flush(c);
    if (c->st == RBS_OK && c->kind == BK_CAIRO) {
        cairo_status_t s = cairo_status(c->cr);
        if (s == CAIRO_STATUS_SUCCESS)
            s = cairo_surface_status(cairo_get_target(c->cr));
        if (s != CAIRO_STATUS_SUCCESS)
            fail(c, RBS_ELIB, cairo_status_to_string(s));
    }
    if (c->st != RBS_OK)
        return rbs_error_set(err, c->st, "%s", c->msg);
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* font cache and the ToUnicode repair                                                              */

int rbs_canvas_fonts_new(HPDF_Doc pdf, rbs_canvas_fonts **out, rbs_error *err)
{
    *out = pdf ? calloc(1, sizeof **out) : NULL;
    if (*out) {
        (*out)->pdf = pdf;
        return RBS_OK;
    }
    return pdf ? rbs_error_set(err, RBS_ENOMEM, "canvas fonts: out of memory")
               : rbs_error_set(err, RBS_EINVAL, "canvas fonts: NULL document");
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

static HPDF_ExtGState alpha_state(player *p, double as, double af)
{
    rbs_canvas_fonts *f = p->fonts;
    int ks = (int)lround(fmin(fmax(as, 0), 1) * 1000), kf = (int)lround(fmin(fmax(af, 0), 1) * 1000);
    int key = ks * 1001 + kf;
    for (int i = 0; i < f->nalpha; i++)
        if (f->akey[i] == key)
            return f->gs[i];
    if (f->nalpha == MAX_ALPHA) {
        pfail(p, RBS_ELIB, "more than 64 distinct alpha values in one document");
        return NULL;
    }
    HPDF_ExtGState g = HPDF_CreateExtGState(p->pdf);
    if (!g) {
        hcheck(p, HPDF_GetError(p->pdf), "HPDF_CreateExtGState");
        return NULL;
    }
    hcheck(p, HPDF_ExtGState_SetAlphaStroke(g, (HPDF_REAL)(ks / 1000.0)), "SetAlphaStroke");
    hcheck(p, HPDF_ExtGState_SetAlphaFill(g, (HPDF_REAL)(kf / 1000.0)), "SetAlphaFill");
    f->akey[f->nalpha] = key;
    f->gs[f->nalpha++] = g;
    return g;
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
        fail(c, RBS_ENOMEM, what);
        return 0;
    }
    *v = q;
    *capn = nc;
    return 1;
}

/* A new operation (zeroed) at the end of the list, or NULL (status set). */
static rop *op(rbs_canvas *c, int code)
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
    rop *o = op(c, code);
    if (o)
        memcpy(o->v, v, (size_t)n * sizeof *v);
}

static void op_int(rbs_canvas *c, int code, int i)
{
    rop *o = op(c, code);
    if (o)
        o->i = i;
}

static void free_ops(rbs_canvas *c, size_t from)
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
    /* the one flip (y down -> y up), into region space in units of 1/HPDF_UNITS pt (see emit_path) */
    cairo_matrix_init(&s->m, HPDF_UNITS, 0, 0, -HPDF_UNITS, 0, h * HPDF_UNITS);
    s->lw = 2.0; /* cairo's defaults */
    s->cap = RBS_CANVAS_CAP_BUTT;
    s->join = RBS_CANVAS_JOIN_MITER;
    s->a = 1.0;
    *out = c;
    return RBS_OK;
}

static int check_target(HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left, double bottom,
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
    int st = check_target(pdf, page, fonts, left, bottom, err);
    if (st == RBS_OK && (fabs(left) + w > MAX_PT || fabs(bottom) + h > MAX_PT))
        st = rbs_error_set(err, RBS_EINVAL, "canvas: rectangle reaches beyond %.0f pt (page too large)", MAX_PT);
    if (st == RBS_OK)
        st = rbs_canvas_new_record(w, h, out, err);
    if (st != RBS_OK)
        return st;
    rbs_canvas *c = *out;
    c->kind = BK_HPDF;
    c->pl = (player){.pdf = pdf, .page = page, .fonts = fonts, .left = left, .bottom = bottom};
    flush(c); /* the region's clip and initial state go to the page now */
    if (c->st != RBS_OK) {
        st = rbs_error_set(err, c->st, "%s", c->msg);
        rbs_canvas_free(c);
        *out = NULL;
    }
    return st;
}

static void replay_open(player *p, double w, double h);
static void replay_close(player *p, int depth);

void rbs_canvas_free(rbs_canvas *c)
{
    if (!c)
        return;
    if (c->kind == BK_HPDF) {
        flush(c);
        replay_close(&c->pl, c->depth);
    }
    free_ops(c, 0);
    free(c->ops);
    free(c->txt);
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
    op(c, R_GSAVE);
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
    op(c, R_GRESTORE);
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
        S(c)->join = v;
    } else {
        S(c)->cap = v;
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
static void emit_path(rbs_canvas *c, double scale)
{
    rop *o = op(c, R_PATH);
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

static void emit_colour(rbs_canvas *c, int stroke, int fill)
{
    const pstate *s = S(c);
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
    if (c->np > 0 && c->st == RBS_OK && S(c)->lw > 0) { /* PDF's width 0 is a hairline, cairo's nothing */
        const pstate *s = S(c);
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
        op(c, R_GSAVE);
        emit_colour(c, 1, 0);
        op_int(c, R_CAP, s->cap);
        op_int(c, R_JOIN, s->join);
        if (s->ndash > 0) {
            double cm[6] = {1 / f, 0, 0, 1 / f, 0, 0};
            op_real(c, R_CONCAT, 6, cm);
            rop *o = op(c, R_DASH);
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
        emit_path(c, f);
        op(c, R_STROKE);
        op(c, R_GRESTORE);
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
        op(c, R_GSAVE);
        emit_colour(c, 0, 1);
        emit_path(c, 1.0);
        op(c, R_FILL);
        op(c, R_GRESTORE);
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
        op(c, R_CLIP);
    }
    rbs_canvas_new_path(c);
}

/* ------------------------------------------------------------------------------------------------ */
/* gradients and images                                                                             */

/* An image operation: the RGB plane px (rw x rh, owned from here on) with, when al, a soft mask of iw x ih
 * (the second plane of px), drawn on the unit square mapped by the user-space matrix u (unit square ->
 * user), PDF style. Frees px when the operation cannot be recorded. */
static void draw_unit_image(rbs_canvas *c, unsigned char *px, int rw, int rh, int al, int iw, int ih,
                            const cairo_matrix_t *u)
{
    rop *o = op(c, R_IMAGE);
    if (!o) {
        free(px);
        return;
    }
    cairo_matrix_t m;
    cairo_matrix_multiply(&m, u, &S(c)->m);
    double v[6] = {m.xx, m.yx, m.xy, m.yy, m.x0, m.y0};
    memcpy(o->v, v, sizeof v);
    o->px = px;
    o->rw = rw;
    o->rh = rh;
    o->alpha = al;
    o->i = iw;
    o->j = ih;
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
    double ux = x1 - x0, uy = y1 - y0, len = hypot(ux, uy);
    if (c->np == 0 || c->st != RBS_OK || !(len > 0)) {
        rbs_canvas_new_path(c);
        return;
    }
    enum { NS = 256 };
    unsigned char *px = malloc(3 * NS);
    if (!px) {
        fail(c, RBS_ENOMEM, "out of memory (gradient)");
        return;
    }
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
    double nx = -uy / len * 2 * (L + 1), ny = ux / len * 2 * (L + 1);
    op(c, R_GSAVE);
    emit_path(c, 1.0);
    op(c, R_CLIP);
    /* pad: the end colours beyond the ends, as two long bands */
    pstate *s = S(c);
    double sr = s->r, sg = s->g, sb = s->b, sa = s->a;
    pseg *keep = c->path;
    size_t save = c->np, savecap = c->cap;
    int hc = c->has_cur;
    c->path = NULL;
    c->np = c->cap = 0;
    for (int e = 0; e < 2; e++) {
        const double *col = &rgb[3 * (e ? n - 1 : 0)];
        double bx = e ? x1 : x0, by = e ? y1 : y0, dir = e ? 1 : -1;
        double ex = ux / len * (L + len + 1) * dir, ey = uy / len * (L + len + 1) * dir;
        rbs_canvas_set_rgb(c, col[0], col[1], col[2]);
        c->np = 0;
        rbs_canvas_move_to(c, bx - nx / 2, by - ny / 2);
        rbs_canvas_line_to(c, bx + nx / 2, by + ny / 2);
        rbs_canvas_line_to(c, bx + nx / 2 + ex, by + ny / 2 + ey);
        rbs_canvas_line_to(c, bx - nx / 2 + ex, by - ny / 2 + ey);
        rbs_canvas_close_path(c);
        emit_colour(c, 0, 1);
        emit_path(c, 1.0);
        op(c, R_FILL);
    }
    free(c->path);
    c->path = keep;
    c->np = save;
    c->cap = savecap;
    c->has_cur = hc;
    rbs_canvas_set_rgba(c, sr, sg, sb, sa);
    /* image x axis along (x0,y0)->(x1,y1), image y across; image space (0,0)-(1,1), row 0 at t = 1 */
    cairo_matrix_t u;
    cairo_matrix_init(&u, ux, uy, nx, ny, x0 - nx / 2, y0 - ny / 2);
    draw_unit_image(c, px, NS, 1, 0, 0, 0, &u);
    op(c, R_GRESTORE);
    rbs_canvas_new_path(c);
}

/* The planes of a raster layer in one block: RGB rw x rh, then alpha iw x ih; NULL (status set) when out
 * of memory. */
static unsigned char *layer_alloc(rbs_canvas *c, int rw, int rh, int iw, int ih, const char *oom)
{
    unsigned char *px = malloc(3 * (size_t)rw * (size_t)rh + (size_t)iw * (size_t)ih);
    if (!px)
        fail(c, RBS_ENOMEM, oom);
    return px;
}

/* the layer's image drawn into the user rectangle (x, y, w, h), image row 0 on top */
static void layer_place(rbs_canvas *c, unsigned char *px, int rw, int rh, int al, int iw, int ih, double x,
                        double y, double w, double h)
{
    cairo_matrix_t u;
    cairo_matrix_init(&u, w, 0, 0, -h, x, y + h); /* unit square -> user rectangle, image row 0 on top */
    draw_unit_image(c, px, rw, rh, al, iw, ih, &u);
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
    unsigned char *px = layer_alloc(c, iw, ih, iw, ih, "out of memory (image layer)");
    if (!px)
        return;
    unsigned char *rgb = px, *al = px + 3 * (size_t)iw * (size_t)ih;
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
    layer_place(c, px, iw, ih, !opaque, iw, ih, x, y, w, h);
}

/* the coverage of pixel (i, j): an 8-bit plane (step 1) or the alpha of cairo ARGB32 pixels (step 4) */
static unsigned mask_at(const unsigned char *m, int stride, int step, int i, int j)
{
    const unsigned char *row = m + (size_t)stride * j;
    if (step == 4)
        return ((const uint32_t *)(const void *)row)[i] >> 24;
    return row[i];
}

static void do_mask(rbs_canvas *c, const unsigned char *alpha, int step, int iw, int ih, int stride, double x,
                    double y, double w, double h)
{
    if (iw <= 0 || ih <= 0 || stride < step * iw || !alpha) {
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
            for (int i = 0; i < iw; i++)
                d[(size_t)ds * j + i] = (unsigned char)mask_at(alpha, stride, step, i, j);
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
    /* one colour: a 1 x 1 RGB image, the coverage as its soft mask (mapped onto the same unit square) */
    unsigned char *px = layer_alloc(c, 1, 1, iw, ih, "out of memory (mask layer)");
    if (!px)
        return;
    const pstate *s = S(c);
    px[0] = (unsigned char)lround(s->r * 255);
    px[1] = (unsigned char)lround(s->g * 255);
    px[2] = (unsigned char)lround(s->b * 255);
    unsigned char *al = px + 3;
    for (int j = 0; j < ih; j++)
        for (int i = 0; i < iw; i++)
            al[(size_t)j * iw + i] = (unsigned char)lround(mask_at(alpha, stride, step, i, j) * s->a);
    layer_place(c, px, 1, 1, 1, iw, ih, x, y, w, h);
}

void rbs_canvas_mask(rbs_canvas *c, const unsigned char *alpha, int iw, int ih, int stride, double x, double y,
                     double w, double h)
{
    do_mask(c, alpha, 1, iw, ih, stride, x, y, w, h);
}

void rbs_canvas_mask_argb32(rbs_canvas *c, const unsigned char *data, int iw, int ih, int stride, double x,
                            double y, double w, double h)
{
    do_mask(c, data, 4, iw, ih, stride, x, y, w, h);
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
            op(c, R_GSAVE);
            emit_colour(c, 0, 1);
            op(c, R_TEXT_BEGIN);
            began = 1;
        }
        /* text matrix: user matrix at the baseline, y flipped back up so glyphs stand upright */
        cairo_matrix_t tm, fl;
        cairo_matrix_init(&fl, 1, 0, 0, -1, bx, by);
        cairo_matrix_multiply(&tm, &fl, &s->m);
        rop *o = op(c, R_TEXT);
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
        op(c, R_TEXT_END);
        op(c, R_GRESTORE);
    }
}

/* ------------------------------------------------------------------------------------------------ */
/* replay                                                                                           */

/* The region's clip and the PDF defaults that differ from cairo's. */
static void replay_open(player *p, double w, double h)
{
    HPDF_Page page = p->page;
    hcheck(p, HPDF_Page_GSave(page), "GSave");
    hcheck(p, HPDF_Page_Rectangle(page, (HPDF_REAL)p->left, (HPDF_REAL)p->bottom, (HPDF_REAL)w, (HPDF_REAL)h), "clip");
    hcheck(p, HPDF_Page_Clip(page), "clip");
    hcheck(p, HPDF_Page_EndPath(page), "clip");
    hcheck(p, HPDF_Page_Concat(page, (HPDF_REAL)(1.0 / HPDF_UNITS), 0, 0, (HPDF_REAL)(1.0 / HPDF_UNITS),
                               (HPDF_REAL)p->left, (HPDF_REAL)p->bottom),
           "Concat");
    hcheck(p, HPDF_Page_SetLineWidth(page, (HPDF_REAL)(2.0 * HPDF_UNITS)), "SetLineWidth");
    hcheck(p, HPDF_Page_SetLineCap(page, HPDF_BUTT_END), "SetLineCap");
    hcheck(p, HPDF_Page_SetLineJoin(page, HPDF_MITER_JOIN), "SetLineJoin");
    hcheck(p, HPDF_Page_SetRGBStroke(page, 0, 0, 0), "SetRGBStroke");
    hcheck(p, HPDF_Page_SetRGBFill(page, 0, 0, 0), "SetRGBFill");
}

/* Balances the save stack (depth saves left open by the drawing, and the region's own). */
static void replay_close(player *p, int depth)
{
    for (int k = 0; k <= depth; k++)
        HPDF_Page_GRestore(p->page);
}

static void replay_image(player *p, const rop *o)
{
    HPDF_Image img = HPDF_LoadRawImageFromMem(p->pdf, o->px, (HPDF_UINT)o->rw, (HPDF_UINT)o->rh, HPDF_CS_DEVICE_RGB, 8);
    if (img && o->alpha) {
        HPDF_Image m = HPDF_LoadRawImageFromMem(p->pdf, o->px + 3 * (size_t)o->rw * (size_t)o->rh, (HPDF_UINT)o->i,
                                                (HPDF_UINT)o->j, HPDF_CS_DEVICE_GRAY, 8);
        if (m)
            hcheck(p, HPDF_Image_AddSMask(img, m), "AddSMask");
    }
    if (!img || HPDF_GetError(p->pdf) != HPDF_OK) {
        hcheck(p, HPDF_GetError(p->pdf), "image layer");
        return;
    }
    HPDF_Page page = p->page;
    const double *v = o->v;
    hcheck(p, HPDF_Page_GSave(page), "GSave");
    hcheck(p, HPDF_Page_Concat(page, (HPDF_REAL)v[0], (HPDF_REAL)v[1], (HPDF_REAL)v[2], (HPDF_REAL)v[3],
                               (HPDF_REAL)v[4], (HPDF_REAL)v[5]),
           "Concat");
    hcheck(p, HPDF_Page_DrawImage(page, img, 0, 0, 1, 1), "DrawImage");
    hcheck(p, HPDF_Page_GRestore(page), "GRestore");
}

static void replay_text(player *p, const rop *o, const char *t)
{
    HPDF_Font font;
    rbs_error e;
    if (rbs_canvas_fonts_get(p->fonts, o->i, &font, &e) != RBS_OK) {
        pfail(p, e.status, e.msg);
        return;
    }
    HPDF_Page page = p->page;
    const double *v = o->v;
    double size = v[0];
    HPDF_TextWidth tw = HPDF_Font_TextWidth(font, (const HPDF_BYTE *)t, (HPDF_UINT)o->len);
    double hw = tw.width * size / 1000.0;
    double tc = o->j > 0 ? (v[1] - hw) / (double)o->j : 0;
    hcheck(p, HPDF_Page_SetFontAndSize(page, font, (HPDF_REAL)size), "SetFontAndSize");
    hcheck(p, HPDF_Page_SetCharSpace(page, (HPDF_REAL)tc), "SetCharSpace");
    hcheck(p, HPDF_Page_SetTextMatrix(page, (HPDF_REAL)v[2], (HPDF_REAL)v[3], (HPDF_REAL)v[4], (HPDF_REAL)v[5],
                                      (HPDF_REAL)v[6], (HPDF_REAL)v[7]),
           "SetTextMatrix");
    hcheck(p, HPDF_Page_ShowText(page, t), "ShowText");
}

static HPDF_LineCap pdf_cap(int cap)
{
    return cap == RBS_CANVAS_CAP_ROUND ? HPDF_ROUND_END : cap == RBS_CANVAS_CAP_SQUARE ? HPDF_PROJECTING_SCUARE_END : HPDF_BUTT_END;
}

static HPDF_LineJoin pdf_join(int join)
{
    return join == RBS_CANVAS_JOIN_ROUND ? HPDF_ROUND_JOIN : join == RBS_CANVAS_JOIN_BEVEL ? HPDF_BEVEL_JOIN : HPDF_MITER_JOIN;
}

/* Runs ops[0 .. n) against the player's page, stopping at the first failure. */
static void replay_ops(player *p, const rop *ops, size_t n, const char *txt)
{
    HPDF_Page page = p->page;
    for (size_t k = 0; k < n && p->st == RBS_OK; k++) {
        const rop *o = &ops[k];
        const double *v = o->v;
        switch (o->op) {
        case R_GSAVE: hcheck(p, HPDF_Page_GSave(page), "GSave"); break;
        case R_GRESTORE: hcheck(p, HPDF_Page_GRestore(page), "GRestore"); break;
        case R_PATH:
            /* the move through libharu (it enters its path state), the rest as libharu would write it */
            hcheck(p, HPDF_Page_MoveTo(page, (HPDF_REAL)v[0], (HPDF_REAL)v[1]), "MoveTo");
            if (o->len && p->st == RBS_OK)
                hcheck(p, HPDF_Stream_Write(((HPDF_PageAttr)page->attr)->stream, (const HPDF_BYTE *)txt + o->off,
                                            (HPDF_UINT)o->len),
                       "path");
            break;
        case R_FILL: hcheck(p, HPDF_Page_Fill(page), "Fill"); break;
        case R_STROKE: hcheck(p, HPDF_Page_Stroke(page), "Stroke"); break;
        case R_CLIP:
            hcheck(p, HPDF_Page_Clip(page), "Clip");
            hcheck(p, HPDF_Page_EndPath(page), "EndPath");
            break;
        case R_RGB_STROKE:
            hcheck(p, HPDF_Page_SetRGBStroke(page, (HPDF_REAL)v[0], (HPDF_REAL)v[1], (HPDF_REAL)v[2]), "SetRGBStroke");
            break;
        case R_RGB_FILL:
            hcheck(p, HPDF_Page_SetRGBFill(page, (HPDF_REAL)v[0], (HPDF_REAL)v[1], (HPDF_REAL)v[2]), "SetRGBFill");
            break;
        case R_ALPHA: {
            HPDF_ExtGState g = alpha_state(p, v[0], v[1]);
            if (g)
                hcheck(p, HPDF_Page_SetExtGState(page, g), "SetExtGState");
            break;
        }
        case R_CAP: hcheck(p, HPDF_Page_SetLineCap(page, pdf_cap(o->i)), "SetLineCap"); break;
        case R_JOIN: hcheck(p, HPDF_Page_SetLineJoin(page, pdf_join(o->i)), "SetLineJoin"); break;
        case R_WIDTH: hcheck(p, HPDF_Page_SetLineWidth(page, (HPDF_REAL)v[0]), "SetLineWidth"); break;
        case R_DASH: {
            HPDF_UINT16 d[8];
            for (int i = 0; i < o->i; i++)
                d[i] = (HPDF_UINT16)v[i];
            hcheck(p, HPDF_Page_SetDash(page, d, (HPDF_UINT)o->i, (HPDF_UINT)o->j), "SetDash");
            break;
        }
        case R_CONCAT:
            hcheck(p, HPDF_Page_Concat(page, (HPDF_REAL)v[0], (HPDF_REAL)v[1], (HPDF_REAL)v[2], (HPDF_REAL)v[3],
                                       (HPDF_REAL)v[4], (HPDF_REAL)v[5]),
                   "Concat");
            break;
        case R_TEXT_BEGIN: hcheck(p, HPDF_Page_BeginText(page), "BeginText"); break;
        case R_TEXT_END: hcheck(p, HPDF_Page_EndText(page), "EndText"); break;
        case R_TEXT: replay_text(p, o, txt + o->off); break;
        default: replay_image(p, o); break;
        }
    }
}

/* BK_HPDF: what was drawn since the last flush goes to the page (the first flush opens the region); a
 * failure there becomes the canvas's status. */
static void flush(rbs_canvas *c)
{
    player *p = &c->pl;
    if (!c->opened) {
        replay_open(p, c->w, c->h);
        c->opened = 1;
    }
    replay_ops(p, c->ops, c->nops, c->txt); /* after a drawing error: what came before it (as cairo) */
    free_ops(c, 0);
    c->ntxt = 0;
    if (p->st == RBS_OK && HPDF_GetError(p->pdf) != HPDF_OK)
        hcheck(p, HPDF_GetError(p->pdf), "document");
    if (p->st != RBS_OK)
        fail(c, p->st, p->msg + strlen("canvas: "));
}

int rbs_canvas_replay(const rbs_canvas *rec, HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left,
                      double bottom, rbs_error *err)
{
    if (!rec || rec->kind != BK_REC)
        return rbs_error_set(err, RBS_EINVAL, "canvas: replay of something that is not a recording");
    int st = check_target(pdf, page, fonts, left, bottom, err);
    if (st != RBS_OK)
        return st;
    if (rec->st != RBS_OK)
        return rbs_error_set(err, rec->st, "%s", rec->msg);
    player p = {.pdf = pdf, .page = page, .fonts = fonts, .left = left, .bottom = bottom};
    replay_open(&p, rec->w, rec->h);
    replay_ops(&p, rec->ops, rec->nops, rec->txt);
    replay_close(&p, rec->depth);
    if (p.st == RBS_OK && HPDF_GetError(pdf) != HPDF_OK)
        hcheck(&p, HPDF_GetError(pdf), "document");
    return p.st == RBS_OK ? RBS_OK : rbs_error_set(err, p.st, "%s", p.msg);
}

/* ------------------------------------------------------------------------------------------------ */
/* stream compression ahead of saving                                                               */

/* What libharu writes for a Flate stream's filter (the last element of its dictionary): a stream whose
 * bytes were deflated here is written with filter NONE (as it is) and this element added. */
static HPDF_STATUS write_flate_filter(HPDF_Dict d, HPDF_Stream s)
{
    (void)d;
    return HPDF_Stream_WriteStr(s, "/Filter [ /FlateDecode ]\012");
}

/* The dictionary behind a dictionary element's value (libharu stores indirect objects through a proxy),
 * or NULL when it is not a dictionary. */
static HPDF_Dict dict_of(void *value)
{
    const HPDF_Obj_Header *h = value;
    if (h && (h->obj_class & HPDF_OCLASS_ANY) == HPDF_OCLASS_PROXY)
        h = ((HPDF_Proxy)value)->obj;
    return h && (h->obj_class & HPDF_OCLASS_ANY) == HPDF_OCLASS_DICT ? (HPDF_Dict)(uintptr_t)h : NULL;
}

/* d when it is a stream libharu would deflate when saving (and not taken yet), else NULL */
static HPDF_Dict flate_stream(HPDF_Dict d)
{
    return d && d->stream && d->filter == HPDF_STREAM_FILTER_FLATE_DECODE && !d->write_fn &&
                   d->stream->type == HPDF_STREAM_MEMORY
               ? d
               : NULL;
}

typedef struct zjob {
    HPDF_Dict d;
    unsigned char *in, *out;
    uLong nin;
    uLongf nout;
    int zst;
} zjob;

/* the streams to compress: each page's content stream and its image XObjects with their soft masks */
static size_t collect(const HPDF_Page *pages, size_t n, zjob *z, size_t cap)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        HPDF_PageAttr a = (HPDF_PageAttr)pages[i]->attr;
        HPDF_Dict c = flate_stream(a->contents);
        if (c && m < cap)
            z[m++].d = c;
        for (HPDF_UINT k = 0; a->xobjects && k < a->xobjects->list->count; k++) {
            HPDF_DictElement el = (HPDF_DictElement)HPDF_List_ItemAt(a->xobjects->list, k);
            HPDF_Dict img = el ? flate_stream(dict_of(el->value)) : NULL;
            if (!img)
                continue;
            HPDF_Dict sm = flate_stream(HPDF_Dict_GetItem(img, "SMask", HPDF_OCLASS_DICT));
            for (int t = 0; t < 2; t++) {
                HPDF_Dict x = t ? sm : img;
                int seen = 0;
                for (size_t q = 0; x && q < m && !seen; q++)
                    seen = z[q].d == x;
                if (x && !seen && m < cap)
                    z[m++].d = x;
            }
        }
    }
    return m;
}

static size_t count_streams(const HPDF_Page *pages, size_t n)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        HPDF_PageAttr a = (HPDF_PageAttr)pages[i]->attr;
        m += 1 + 2 * (a->xobjects ? a->xobjects->list->count : 0);
    }
    return m;
}

int rbs_canvas_precompress(HPDF_Doc pdf, const HPDF_Page *pages, size_t n, unsigned threads, rbs_error *err)
{
    if (!pdf || (n && !pages))
        return rbs_error_set(err, RBS_EINVAL, "canvas: NULL document or pages");
    size_t cap = count_streams(pages, n);
    zjob *z = cap ? calloc(cap, sizeof *z) : NULL;
    if (cap && !z)
        return rbs_error_set(err, RBS_ENOMEM, "canvas: out of memory (stream compression)");
    size_t m = collect(pages, n, z, cap);
    int st = RBS_OK;
    /* read out (libharu's memory streams: serially) */
    for (size_t k = 0; k < m && st == RBS_OK; k++) {
        HPDF_Stream s = z[k].d->stream;
        HPDF_UINT sz = HPDF_Stream_Size(s);
        z[k].nin = sz;
        z[k].nout = compressBound(sz);
        z[k].in = malloc(sz ? sz : 1);
        z[k].out = malloc(z[k].nout);
        if (!z[k].in || !z[k].out) {
            st = rbs_error_set(err, RBS_ENOMEM, "canvas: out of memory (stream compression)");
            break;
        }
        HPDF_UINT got = sz;
        if (HPDF_Stream_Seek(s, 0, HPDF_SEEK_SET) != HPDF_OK || (sz && HPDF_Stream_Read(s, z[k].in, &got) != HPDF_OK) ||
            got != sz)
            st = rbs_error_set(err, RBS_ELIB, "canvas: cannot read back a stream of the document (libharu error 0x%04X)",
                               (unsigned)HPDF_GetError(pdf));
    }
    /* deflate as libharu would (zlib's default level and parameters), concurrently */
    int nt = threads ? (int)threads : omp_get_max_threads();
    if (st == RBS_OK) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
        for (size_t k = 0; k < m; k++)
            z[k].zst = compress2(z[k].out, &z[k].nout, z[k].in, z[k].nin, Z_DEFAULT_COMPRESSION);
    }
    /* write back: the deflated bytes as they are, the filter named by write_flate_filter */
    for (size_t k = 0; k < m && st == RBS_OK; k++) {
        if (z[k].zst != Z_OK) {
            st = rbs_error_set(err, RBS_ENOMEM, "canvas: zlib error %d compressing a stream", z[k].zst);
            break;
        }
        HPDF_Dict d = z[k].d;
        HPDF_MemStream_FreeData(d->stream);
        if (HPDF_Stream_Write(d->stream, z[k].out, (HPDF_UINT)z[k].nout) != HPDF_OK) {
            st = rbs_error_set(err, RBS_ELIB, "canvas: cannot write a compressed stream (libharu error 0x%04X)",
                               (unsigned)HPDF_GetError(pdf));
            break;
        }
        d->filter = HPDF_STREAM_FILTER_NONE;
        d->write_fn = write_flate_filter;
    }
    for (size_t k = 0; k < m; k++) {
        free(z[k].in);
        free(z[k].out);
    }
    free(z);
    return st;
}
