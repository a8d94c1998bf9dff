/* canvas_hpdf.c — the libharu back-end of the canvas (include/rbs/canvas.h): the per-document font cache
 * and ToUnicode repair, the alpha ExtGStates, the replay of a display list into a page, and the parallel
 * compression of the pages' streams ahead of saving.
 *
 * Method. The replay runs the recorded operations in order through the libharu API (path text is
 * appended to the page's content stream after an HPDF_Page_MoveTo, which puts libharu's page into its
 * path state); everything that touches the document (fonts, widths of text in the embedded font,
 * ExtGStates, image objects, the content stream) happens here, so a recording made on any thread and
 * replayed later writes the same bytes as drawing directly (canvas.c, "Display list"). Alpha: one
 * ExtGState per (stroke, fill) alpha pair, cached per document.
 *
 * ToUnicode: libharu 2.3.0 gives UTF-8 TrueType fonts a ToUnicode stream holding a code-to-CID map
 * (`1 begincidrange <0000> <ffff> 0 endcidrange`), which is not a ToUnicode map (poppler: "Invalid
 * 'begincidrange'"). The font dictionary's stream is rewritten in place with the identity bfrange map the
 * encoding implies (the UTF-8 encoder's codes are the UCS-2 values), using libharu's installed object API
 * (hpdf_objects.h, hpdf_streams.h).
 *
 * References: PDF 1.7 (ISO 32000-1) §8.4 (graphics state), §9.4 (text objects), §9.10.3 (ToUnicode
 * CMaps); libharu 2.3 API (hpdf_objects.h, hpdf_streams.h); zlib. */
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
/* replay                                                                                           */

/* The region's clip and the PDF defaults that differ from cairo's. */
void rbs_cv_replay_open(player *p, double w, double h)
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
void rbs_cv_replay_close(player *p, int depth)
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
    rbs_error_clear(&e); /* two stores, per text operation */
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
void rbs_cv_flush(rbs_canvas *c)
{
    player *p = &c->pl;
    if (!c->opened) {
        rbs_cv_replay_open(p, c->w, c->h);
        c->opened = 1;
    }
    replay_ops(p, c->ops, c->nops, c->txt); /* after a drawing error: what came before it (as cairo) */
    rbs_cv_free_ops(c, 0);
    c->ntxt = 0;
    if (p->st == RBS_OK && HPDF_GetError(p->pdf) != HPDF_OK)
        hcheck(p, HPDF_GetError(p->pdf), "document");
    if (p->st != RBS_OK)
        rbs_cv_fail(c, p->st, p->msg + strlen("canvas: "));
}

int rbs_canvas_replay(const rbs_canvas *rec, HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left,
                      double bottom, rbs_error *err)
{
    if (!rec || rec->kind != BK_REC)
        return rbs_error_set(err, RBS_EINVAL, "canvas: replay of something that is not a recording");
    int st = rbs_cv_check_target(pdf, page, fonts, left, bottom, err);
    if (st != RBS_OK)
        return st;
    if (rec->st != RBS_OK)
        return rbs_error_set(err, rec->st, "%s", rec->msg);
    player p = {.pdf = pdf, .page = page, .fonts = fonts, .left = left, .bottom = bottom};
    rbs_cv_replay_open(&p, rec->w, rec->h);
    replay_ops(&p, rec->ops, rec->nops, rec->txt);
    rbs_cv_replay_close(&p, rec->depth);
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
