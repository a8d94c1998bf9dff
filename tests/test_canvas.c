/* test_canvas.c — the drawing interface of rbs/canvas.h with both back-ends.
 *
 * One test scene (solid and dashed lines, filled and alpha rectangles, a half-circle arc and a circle, a
 * clipped fill, a gradient bar, an image layer with a half-transparent half, rotated text, <sub>/<sup>,
 * Greek and "1×") is drawn (a) through the cairo back-end onto a 100-dpi image surface and (b) through the
 * libharu back-end into a PDF page at an offset. The PDF is checked with the tools a reader would use:
 * qpdf --check, pdftotext (every word, no poppler warning: this is what the ToUnicode repair is for),
 * pdfimages -list (only the intended image layer, its soft mask and the gradient strip), and it is
 * rasterised by pdftoppm -r 100 and compared with the cairo raster: the bounding box of every colour
 * class (each scene element has its own colour) agrees within 1.5 px, and the boxes sit where the scene's
 * geometry puts them (independent of both back-ends: y flipped, arc direction, clip, alpha blend, soft
 * mask, text baselines of sub- and superscripts). Two runs give identical bytes. The cairo back-end gives
 * exactly the pixels of the same drawing made with cairo directly. Error paths: NULL arguments, a bad
 * rectangle, restore without save, invalid markup, a bad image, a font index out of range.
 *
 * The external tools come from the Makefile's build/test-tools.stamp (poppler-utils, qpdf); without them
 * the test fails with a message naming that rule (it never skips). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <cairo.h>
#include <hpdf.h>
#include <hpdf_list.h>
#include <hpdf_objects.h>
#include <hpdf_pages.h>
#include <hpdf_streams.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rbs/canvas.h"
#include "rbs/file.h"
#include "testutil.h"

#define W 360.0 /* scene size [pt]: 500 x 400 px at 100 dpi */
#define H 288.0
#define PW 432.0 /* PDF page; the scene sits at (36, 36) from the lower-left corner */
#define PH 360.0
#define OFFX 36.0
#define OFFB 36.0
#define DPI 100.0
#define SC (DPI / 72.0)

static char tmpdir[64];

/* ------------------------------------------------------------------------------------------------ */
/* scene                                                                                            */

typedef struct klass {
    const char *name;
    double r, g, b;
} klass;

/* every element its own colour (the classes of the pixel comparison); blends computed by hand */
static const klass K[] = {
    {"red line", 1, 0, 0},          {"blue dashes", 0, 0, 1},          {"green rect", 0, 0.6, 0},
    {"magenta over white", 1, 0.5, 1}, {"magenta over green", 0.5, 0.3, 0.5}, {"orange arc", 1, 0.5, 0},
    {"cyan disc", 0, 0.8, 0.8},     {"olive clipped", 0.6, 0.6, 0},    {"pink image", 0.9, 0.1, 0.5},
    {"light pink image", 0.95, 0.55, 0.75}, {"brown rotated text", 0.45, 0.25, 0.05},
    {"navy sub text", 0.1, 0.1, 0.45}, {"teal sup text", 0, 0.45, 0.45}, {"greek text", 0.55, 0.0, 0.85},
    {"black text", 0, 0, 0},
};
enum { K_RED, K_BLUE, K_GREEN, K_MAGW, K_MAGG, K_ORANGE, K_CYAN, K_OLIVE, K_PINK, K_LPINK, K_BROWN, K_NAVY,
       K_TEAL, K_GREEK, K_BLACK, NK };

static void rgb(rbs_canvas *c, int k) { rbs_canvas_set_rgb(c, K[k].r, K[k].g, K[k].b); }

static void text(rbs_canvas *c, double x, double y, const char *markup, double size)
{
    PangoLayout *l = rbs_canvas_layout(c, "DejaVu Sans", size, markup);
    assert_non_null(l);
    rbs_canvas_move_to(c, x, y);
    rbs_canvas_show_layout(c, l);
    g_object_unref(l);
}

/* 8 x 6 ARGB32 image: left half opaque pink, right half pink at alpha 1/2 (premultiplied) */
static uint32_t img_px[6][8];
static void make_image(void)
{
    for (int j = 0; j < 6; j++)
        for (int i = 0; i < 8; i++) {
            unsigned a = i < 4 ? 255u : 128u;
            unsigned r = (unsigned)lround(0.9 * a), g = (unsigned)lround(0.1 * a), b = (unsigned)lround(0.5 * a);
            img_px[j][i] = a << 24 | r << 16 | g << 8 | b;
        }
}

static void scene(rbs_canvas *c)
{
    rbs_canvas_set_rgb(c, 1, 1, 1);
    rbs_canvas_rectangle(c, 0, 0, W, H);
    rbs_canvas_fill(c);
    /* solid line, 3 pt, y = 20 */
    rgb(c, K_RED);
    rbs_canvas_set_line_width(c, 3);
    rbs_canvas_move_to(c, 20, 20);
    rbs_canvas_line_to(c, 180, 20);
    rbs_canvas_stroke(c);
    /* dashed line: 12 on, 6 off from x = 20 to 182 (9 dashes) */
    rbs_canvas_save(c);
    rgb(c, K_BLUE);
    const double d[2] = {12, 6};
    rbs_canvas_set_dash(c, d, 2, 0);
    rbs_canvas_move_to(c, 20, 40);
    rbs_canvas_line_to(c, 182, 40);
    rbs_canvas_stroke(c);
    rbs_canvas_restore(c);
    /* green rectangle under a half-transparent magenta one */
    rgb(c, K_GREEN);
    rbs_canvas_rectangle(c, 200, 20, 60, 40);
    rbs_canvas_fill(c);
    rbs_canvas_set_rgba(c, 1, 0, 1, 0.5);
    rbs_canvas_rectangle(c, 230, 40, 60, 40);
    rbs_canvas_fill(c);
    /* arc from 0 to pi: cairo's direction goes through +y, i.e. the LOWER half on the page */
    rgb(c, K_ORANGE);
    rbs_canvas_set_line_width(c, 2);
    rbs_canvas_new_sub_path(c);
    rbs_canvas_arc(c, 80, 110, 30, 0, M_PI);
    rbs_canvas_stroke(c);
    /* full disc, filled then outlined in the same colour with fill_preserve */
    rgb(c, K_CYAN);
    rbs_canvas_new_sub_path(c);
    rbs_canvas_arc(c, 180, 110, 20, 0, 2 * M_PI);
    rbs_canvas_fill_preserve(c);
    rbs_canvas_set_line_width(c, 4);
    rbs_canvas_stroke(c);
    /* a big fill clipped to (300, 100, 40, 40) */
    rbs_canvas_save(c);
    rbs_canvas_rectangle(c, 300, 100, 40, 40);
    rbs_canvas_clip(c);
    rgb(c, K_OLIVE);
    rbs_canvas_rectangle(c, 250, 60, 110, 120);
    rbs_canvas_fill(c);
    rbs_canvas_restore(c);
    /* gradient bar: black at the bottom (y = 280) to white at the top (y = 200) */
    double off[2] = {0, 1}, col[6] = {0, 0, 0, 1, 1, 1};
    rbs_canvas_rectangle(c, 250, 200, 20, 80);
    rbs_canvas_fill_linear(c, 0, 280, 0, 200, off, col, 2);
    /* image layer: 8 x 6 pixels onto 80 x 60 pt */
    rbs_canvas_image(c, (const unsigned char *)img_px, 8, 6, 8 * 4, 280, 200, 80, 60, 0);
    /* rotated label (a y-axis title): reads bottom to top, its top-left corner at (30, 270) */
    rbs_canvas_save(c);
    rbs_canvas_translate(c, 30, 270);
    rbs_canvas_rotate(c, -M_PI / 2);
    rgb(c, K_BROWN);
    text(c, 0, 0, "Rotated label", 14);
    rbs_canvas_restore(c);
    /* sub- and superscripts as plot.c writes them for 14 pt: size 0.72 x 14 pt, rise -0.18 / +0.38 x 14 pt
     * (both in pango units, 1024 per pt) */
    rgb(c, K_NAVY);
    text(c, 60, 150, "Vk<span size=\"10322\" rise=\"-2580\">mm</span>", 14);
    rgb(c, K_TEAL);
    text(c, 60, 180, "A<span size=\"10322\" rise=\"5448\">oo</span>", 14);
    rgb(c, K_GREEK);
    text(c, 60, 215, "Ω ε δ μ", 14);
    rbs_canvas_set_rgb(c, 0, 0, 0);
    text(c, 150, 215, "1× ω<span size=\"10322\" rise=\"-2580\">n</span>", 14);
    /* a title cut to 60 pt with an ellipsis (plot.c's text_fit) and a two-line wrapped caption */
    PangoLayout *l = rbs_canvas_layout(c, "DejaVu Sans", 8, "Truncated title elidedtail");
    pango_layout_set_width(l, 60 * PANGO_SCALE);
    pango_layout_set_ellipsize(l, PANGO_ELLIPSIZE_END);
    rbs_canvas_move_to(c, 150, 240);
    rbs_canvas_show_layout(c, l);
    g_object_unref(l);
    l = rbs_canvas_layout(c, "DejaVu Sans", 8, "wrapped caption secondline");
    pango_layout_set_width(l, 70 * PANGO_SCALE);
    pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
    rbs_canvas_move_to(c, 150, 252);
    rbs_canvas_show_layout(c, l);
    g_object_unref(l);
}

/* ------------------------------------------------------------------------------------------------ */
/* back-ends                                                                                        */

static cairo_surface_t *draw_cairo(void)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)lround(W * SC), (int)lround(H * SC));
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, SC, SC);
    rbs_canvas *c = NULL;
    rbs_error e;
    assert_int_equal(rbs_canvas_new_cairo(cr, &c, &e), RBS_OK);
    scene(c);
    if (rbs_canvas_status(c, &e) != RBS_OK)
        fail_msg("cairo back-end: %s", e.msg);
    rbs_canvas_free(c);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    return s;
}

static HPDF_Doc pdf_doc(void)
{
    HPDF_Doc pdf = HPDF_New(NULL, NULL);
    assert_non_null(pdf);
    HPDF_SetCompressionMode(pdf, HPDF_COMP_ALL);
    return pdf;
}

/* A document with one page of w x h pt and its canvas font cache. */
typedef struct pdf_fx {
    HPDF_Doc pdf;
    HPDF_Page page;
    rbs_canvas_fonts *f;
} pdf_fx;

static void pdf_open(pdf_fx *x, double w, double h)
{
    x->pdf = pdf_doc();
    x->page = HPDF_AddPage(x->pdf);
    assert_non_null(x->page);
    HPDF_Page_SetWidth(x->page, (HPDF_REAL)w);
    HPDF_Page_SetHeight(x->page, (HPDF_REAL)h);
    x->f = NULL;
    rbs_error e;
    assert_int_equal(rbs_canvas_fonts_new(x->pdf, &x->f, &e), RBS_OK);
}

/* The document's bytes (caller frees; *n of them); the document and its fonts released. */
static unsigned char *pdf_close(pdf_fx *x, size_t *n)
{
    assert_int_equal(HPDF_SaveToStream(x->pdf), HPDF_OK);
    HPDF_UINT32 sz = HPDF_GetStreamSize(x->pdf);
    unsigned char *buf = malloc(sz);
    assert_non_null(buf);
    HPDF_UINT32 got = sz;
    assert_int_equal(HPDF_ReadFromStream(x->pdf, buf, &got), HPDF_OK);
    assert_int_equal(got, sz);
    HPDF_Free(x->pdf);
    rbs_canvas_fonts_free(x->f);
    *n = sz;
    return buf;
}

/* the scene in a PDF page; returns the bytes (caller frees) */
static unsigned char *draw_pdf(size_t *n)
{
    pdf_fx x;
    pdf_open(&x, PW, PH);
    rbs_canvas *c = NULL;
    rbs_error e;
    if (rbs_canvas_new_hpdf(x.pdf, x.page, x.f, OFFX, OFFB, W, H, &c, &e) != RBS_OK)
        fail_msg("hpdf back-end: %s", e.msg);
    scene(c);
    if (rbs_canvas_status(c, &e) != RBS_OK)
        fail_msg("hpdf back-end: %s", e.msg);
    rbs_canvas_free(c);
    return pdf_close(&x, n);
}

static void write_file(const char *path, const unsigned char *b, size_t n)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(b, 1, n, fp), n);
    assert_int_equal(fclose(fp), 0);
}

/* output of a shell command (stdout and stderr together), or a failed test */
static char *run(const char *cmd)
{
    char full[2048], out[512];
    snprintf(out, sizeof out, "%s/out.txt", tmpdir);
    snprintf(full, sizeof full, "%s > %s 2>&1", cmd, out);
    int rc = system(full);
    FILE *fp = fopen(out, "rb");
    assert_non_null(fp);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    if (rc != 0)
        fail_msg("command failed (%d): %s\n%s", rc, cmd, buf);
    return buf;
}

static void need_tools(void)
{
    if (system("{ command -v pdftotext && command -v pdftoppm && command -v pdfimages && command -v qpdf; } >/dev/null 2>&1"))
        fail_msg("poppler-utils / qpdf missing: run `make build/test-tools.stamp` (the unit target does not install them)");
}

/* ------------------------------------------------------------------------------------------------ */
/* raster analysis                                                                                  */

typedef struct box {
    int x0, y0, x1, y1, n; /* inclusive; n = 0: no pixel */
} box;

static void rgb_at(cairo_surface_t *s, int x, int y, double *r, double *g, double *b)
{
    const unsigned char *d = cairo_image_surface_get_data(s);
    uint32_t v = ((const uint32_t *)(d + (size_t)cairo_image_surface_get_stride(s) * y))[x];
    unsigned a = v >> 24;
    /* both rasters are opaque (white background); un-premultiply anyway */
    double al = a ? a / 255.0 : 1;
    *r = ((v >> 16) & 255) / 255.0 / al;
    *g = ((v >> 8) & 255) / 255.0 / al;
    *b = (v & 255) / 255.0 / al;
}

/* bounding boxes of the pixels of each class colour: shapes within 0.07 in every channel (no antialiased
 * grey matches a class off the grey axis); text classes: antialiased ink of at least 40 % coverage, over the
 * region (ox, oy)..(ox + w, oy + h) of s, reported relative to (ox, oy) */
static void classify(cairo_surface_t *s, int ox, int oy, int w, int h, box *bx)
{
    for (int k = 0; k < NK; k++)
        bx[k] = (box){1 << 30, 1 << 30, -1, -1, 0};
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            /* the grey gradient bar (checked by luminance instead) would match several classes */
            if (x >= 250 * SC - 2 && x <= 270 * SC + 2 && y >= 200 * SC - 2 && y <= 280 * SC + 2)
                continue;
            double r, g, b;
            rgb_at(s, ox + x, oy + y, &r, &g, &b);
            for (int k = 0; k < NK; k++) {
                int hit;
                if (k < K_BROWN) {
                    hit = fabs(r - K[k].r) < 0.07 && fabs(g - K[k].g) < 0.07 && fabs(b - K[k].b) < 0.07;
                } else {
                    /* text: antialiased ink is white + c (colour - white); coverage c by least squares */
                    double u[3] = {K[k].r - 1, K[k].g - 1, K[k].b - 1}, v[3] = {r - 1, g - 1, b - 1};
                    double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
                    double cv = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / uu, res = 0;
                    for (int q = 0; q < 3; q++)
                        res = fmax(res, fabs(v[q] - cv * u[q]));
                    hit = cv >= 0.4 && res < 0.05;
                }
                if (hit) {
                    box *q = &bx[k];
                    q->x0 = x < q->x0 ? x : q->x0;
                    q->y0 = y < q->y0 ? y : q->y0;
                    q->x1 = x > q->x1 ? x : q->x1;
                    q->y1 = y > q->y1 ? y : q->y1;
                    q->n++;
                    break;
                }
            }
        }
}

/* runs of columns of row y with colour class k: starts written to st[], returns the count */
static int dash_starts(cairo_surface_t *s, int ox, int oy, int y, int w, int k, int *st, int max)
{
    int n = 0, in = 0;
    for (int x = 0; x < w; x++) {
        double r, g, b;
        rgb_at(s, ox + x, oy + y, &r, &g, &b);
        int on = fabs(r - K[k].r) < 0.3 && fabs(g - K[k].g) < 0.3 && fabs(b - K[k].b) < 0.3;
        if (on && !in && n < max)
            st[n++] = x;
        in = on;
    }
    return n;
}

static double luminance(cairo_surface_t *s, int x, int y)
{
    double r, g, b;
    rgb_at(s, x, y, &r, &g, &b);
    return (r + g + b) / 3;
}

/* a box expected from the scene geometry [pt] (x0, y0, x1, y1), compared within tol px */
static void expect_box(const char *what, box b, double x0, double y0, double x1, double y1, double tol)
{
    double e[4] = {x0 * SC, y0 * SC, x1 * SC - 1, y1 * SC - 1};
    int g[4] = {b.x0, b.y0, b.x1, b.y1};
    for (int i = 0; i < 4; i++)
        if (!(fabs(g[i] - e[i]) <= tol))
            fail_msg("%s: box (%d %d %d %d) px, expected (%.1f %.1f %.1f %.1f) within %.1f px", what, b.x0, b.y0,
                     b.x1, b.y1, e[0], e[1], e[2], e[3], tol);
}

/* ------------------------------------------------------------------------------------------------ */
/* tests                                                                                            */

static void test_pdf_against_cairo(void **state)
{
    (void)state;
    need_tools();
    make_image();
    size_t n = 0;
    unsigned char *b = draw_pdf(&n);
    char pdf[128], cmd[512];
    snprintf(pdf, sizeof pdf, "%s/scene.pdf", tmpdir);
    write_file(pdf, b, n);
    free(b);
    cairo_surface_t *cs = draw_cairo();
    char png[128];
    snprintf(png, sizeof png, "%s/cairo.png", tmpdir);
    assert_int_equal(cairo_surface_write_to_png(cs, png), CAIRO_STATUS_SUCCESS);

    /* rasterise: pdftoppm must not warn (the ToUnicode repair) */
    snprintf(cmd, sizeof cmd, "pdftoppm -r 100 -png -singlefile %s %s/pdf", pdf, tmpdir);
    const char *o = run(cmd);
    if (*o)
        fail_msg("pdftoppm printed: %s", o);
    snprintf(png, sizeof png, "%s/pdf.png", tmpdir);
    cairo_surface_t *ps = cairo_image_surface_create_from_png(png);
    assert_int_equal(cairo_surface_status(ps), CAIRO_STATUS_SUCCESS);
    assert_int_equal(cairo_image_surface_get_width(ps), (int)lround(PW * SC));
    assert_int_equal(cairo_image_surface_get_height(ps), (int)lround(PH * SC));

    int w = (int)lround(W * SC), h = (int)lround(H * SC);
    int ox = (int)lround(OFFX * SC), oy = (int)lround((PH - OFFB - H) * SC);
    box bc[NK], bp[NK];
    classify(cs, 0, 0, w, h, bc);
    classify(ps, ox, oy, w, h, bp);
    for (int k = 0; k < NK; k++) {
        if (bc[k].n == 0 || bp[k].n == 0)
            fail_msg("%s: no pixels (cairo %d, pdf %d)", K[k].name, bc[k].n, bp[k].n);
        int dx0 = abs(bc[k].x0 - bp[k].x0), dy0 = abs(bc[k].y0 - bp[k].y0), dx1 = abs(bc[k].x1 - bp[k].x1),
            dy1 = abs(bc[k].y1 - bp[k].y1);
        /* 1 px; text 2 px vertically: poppler's Splash puts glyph bitmaps on whole device pixels in y
         * (floor of the baseline; x keeps fractions), cairo renders at the exact baseline */
        int ty = k >= K_BROWN ? 2 : 1;
        if (dx0 > 1 || dy0 > ty || dx1 > 1 || dy1 > ty)
            fail_msg("%s: cairo box (%d %d %d %d), pdf box (%d %d %d %d) [px]", K[k].name, bc[k].x0, bc[k].y0, bc[k].x1,
                     bc[k].y1, bp[k].x0, bp[k].y0, bp[k].x1, bp[k].y1);
    }
    /* nothing of the scene outside its rectangle on the page (the canvas clips to it) */
    for (int y = 0; y < (int)lround(PH * SC); y++)
        for (int x = 0; x < (int)lround(PW * SC); x++)
            if (x < ox - 1 || x > ox + w || y < oy - 1 || y > oy + h)
                assert_true(luminance(ps, x, y) > 0.99);

    /* where the geometry puts them, in both rasters (1.5 px: antialiased edges) */
    for (int pass = 0; pass < 2; pass++) {
        box *bb = pass ? bp : bc;
        expect_box("red line", bb[K_RED], 20, 18.5, 180, 21.5, 1.5);
        expect_box("green rect", bb[K_GREEN], 200, 20, 260, 60, 1.5);
        expect_box("magenta over green", bb[K_MAGG], 230, 40, 260, 60, 1.5);
        expect_box("magenta over white", bb[K_MAGW], 230, 40, 290, 80, 1.5);
        expect_box("orange arc (lower half)", bb[K_ORANGE], 49, 110, 111, 141, 1.5);
        expect_box("cyan disc", bb[K_CYAN], 158, 88, 202, 132, 1.5);
        expect_box("olive clip", bb[K_OLIVE], 300, 100, 340, 140, 1.5);
        expect_box("pink image (opaque half)", bb[K_PINK], 280, 200, 320, 260, 1.5);
        expect_box("light pink image (alpha half)", bb[K_LPINK], 320, 200, 360, 260, 1.5);
        /* the rotated label: left of x = 30 + its height, bottom at y = 270, reading upwards */
        box r = bb[K_BROWN];
        assert_true(r.x0 >= 30 * SC - 1 && r.x1 <= (30 + 18) * SC && r.y1 <= 270 * SC + 1 && r.y1 >= 262 * SC);
        assert_true(r.y1 - r.y0 > 3 * (r.x1 - r.x0)); /* tall, narrow: rotated */
        /* DejaVu Sans: ascender 1901/2048 em, x-height 1120/2048 em. Subscript "mm" (no descender): its
         * bottom is the baseline (ascender below the top) lowered by the rise */
        const double asc = 1901.0 / 2048, xh = 1120.0 / 2048, ssz = 10322.0 / PANGO_SCALE;
        double base = 150 + asc * 14;
        double subbot = base + 2580.0 / PANGO_SCALE;
        assert_double_equal(bb[K_NAVY].y1 + 1, subbot * SC, 1.5);
        /* superscript: the raised run makes the line taller (pango's line ascent is the highest run's),
         * so the baseline is max(asc x 14, rise + asc x size) below the top; "oo" tops at x-height */
        double rise = 5448.0 / PANGO_SCALE;
        double sbase = 180 + fmax(asc * 14, rise + asc * ssz), suptop = sbase - rise - xh * ssz;
        assert_double_equal(bb[K_TEAL].y0, suptop * SC, 1.5);
    }
    /* dashes: 9 dashes starting every 18 pt, same columns in both rasters */
    int sc_[16], sp_[16];
    int nc = dash_starts(cs, 0, 0, (int)lround(40 * SC), w, K_BLUE, sc_, 16);
    int np = dash_starts(ps, ox, oy, (int)lround(40 * SC), w, K_BLUE, sp_, 16);
    assert_int_equal(nc, 9);
    assert_int_equal(np, 9);
    for (int i = 0; i < 9; i++) {
        assert_double_equal(sc_[i], (20 + 18 * i) * SC, 1.5);
        assert_double_equal(sp_[i], (20 + 18 * i) * SC, 1.5);
    }
    /* gradient: dark at the bottom, light at the top, mid-grey in the middle, in both */
    int gx = (int)lround(260 * SC);
    double fr[3] = {0.1, 0.5, 0.9};
    for (int i = 0; i < 3; i++) {
        int gy = (int)lround((280 - 80 * fr[i]) * SC);
        double lc = luminance(cs, gx, gy), lp = luminance(ps, ox + gx, oy + gy);
        assert_double_equal(lc, fr[i], 0.05);
        assert_double_equal(lp, fr[i], 0.05);
    }
    cairo_surface_destroy(cs);
    cairo_surface_destroy(ps);
}

static void test_pdf_tools(void **state)
{
    (void)state;
    need_tools();
    make_image();
    size_t n = 0, n2 = 0;
    unsigned char *b = draw_pdf(&n), *b2 = draw_pdf(&n2);
    /* determinism: the same drawing gives the same bytes */
    assert_int_equal(n, n2);
    assert_memory_equal(b, b2, n);
    free(b2);
    char pdf[128], cmd[512];
    snprintf(pdf, sizeof pdf, "%s/tools.pdf", tmpdir);
    write_file(pdf, b, n);
    free(b);
    snprintf(cmd, sizeof cmd, "qpdf --check %s", pdf);
    const char *o = run(cmd);
    assert_non_null(strstr(o, "No syntax or stream encoding errors"));
    snprintf(cmd, sizeof cmd, "pdftotext %s -", pdf);
    o = run(cmd);
    if (strstr(o, "Error") || strstr(o, "rror:"))
        fail_msg("pdftotext warned: %s", o);
    const char *words[] = {"Rotated label", "Vk", "mm", "A", "oo", "Ω", "ε", "δ", "μ", "1×", "ω", "n"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (!strstr(o, words[i]))
            fail_msg("pdftotext misses \"%s\" in:\n%s", words[i], o);
    /* the ellipsized title shows "…", not the elided words; the wrapped caption keeps both lines */
    assert_non_null(strstr(o, "…"));
    assert_null(strstr(o, "elidedtail"));
    const char *w1 = strstr(o, "wrapped caption"), *w2 = strstr(o, "secondline");
    assert_true(w1 && w2 && w2 > w1 && memchr(w1, '\n', (size_t)(w2 - w1)));
    /* sub/superscripts are their own text runs at the smaller size (pdftotext joins adjacent runs into one
     * word, so look at the uncompressed content stream) */
    char qdf[128];
    snprintf(qdf, sizeof qdf, "%s/tools-qdf.pdf", tmpdir);
    snprintf(cmd, sizeof cmd, "qpdf --qdf --object-streams=disable %s %s", pdf, qdf);
    run(cmd);
    snprintf(cmd, sizeof cmd, "grep -a ' Tf$' %s | awk '$2 > 9 && $2 < 12 { s++ } $2 >= 12 { b++ } END { print s + 0, b + 0 }'",
             qdf);
    o = run(cmd);
    int nsmall = 0, nbig = 0;
    assert_int_equal(sscanf(o, "%d %d", &nsmall, &nbig), 2);
    assert_int_equal(nsmall, 3); /* mm, oo, n */
    assert_true(nbig >= 5); /* Rotated label, Vk, A, the Greek line, 1× (pango may split by script) */
    /* raster content: the image layer (8x6 RGB), its soft mask, the gradient strip; nothing else */
    snprintf(cmd, sizeof cmd, "pdfimages -list %s | tail -n +3 | awk '{print $3, $4, $5, $6}' | sort", pdf);
    o = run(cmd);
    assert_string_equal(o, "image 256 1 rgb\nimage 8 6 rgb\nsmask 8 6 gray\n");
}

/* libharu alone writes the broken ToUnicode map: poppler warns. Shows the repair is what removes it. */
static void test_tounicode_bug_is_real(void **state)
{
    (void)state;
    need_tools();
    HPDF_Doc pdf = pdf_doc();
    HPDF_UseUTFEncodings(pdf);
    const char *name = HPDF_LoadTTFontFromFile(pdf, RBS_CANVAS_FONT_DIR "DejaVuSans.ttf", HPDF_TRUE);
    assert_non_null(name);
    HPDF_Font f = HPDF_GetFont(pdf, name, "UTF-8");
    HPDF_Page page = HPDF_AddPage(pdf);
    HPDF_Page_BeginText(page);
    HPDF_Page_SetFontAndSize(page, f, 12);
    HPDF_Page_TextOut(page, 50, 700, "Ω plain libharu");
    HPDF_Page_EndText(page);
    char path[128], cmd[512];
    snprintf(path, sizeof path, "%s/plain.pdf", tmpdir);
    assert_int_equal(HPDF_SaveToFile(pdf, path), HPDF_OK);
    HPDF_Free(pdf);
    snprintf(cmd, sizeof cmd, "pdftotext %s -", path);
    const char *o = run(cmd);
    assert_non_null(strstr(o, "begincidrange"));
}

/* the cairo back-end is cairo: same pixels as the same drawing made with cairo calls directly */
static void test_cairo_identical(void **state)
{
    (void)state;
    cairo_surface_t *a = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 200, 120);
    cairo_surface_t *b = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 200, 120);
    cairo_t *ca = cairo_create(a), *cb = cairo_create(b);
    /* direct */
    cairo_scale(ca, 1.37, 1.37);
    cairo_set_source_rgba(ca, 0.2, 0.4, 0.9, 0.6);
    cairo_set_line_width(ca, 1.7);
    double d[2] = {4.5, 2.25};
    cairo_set_dash(ca, d, 2, 1.1);
    cairo_set_line_cap(ca, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(ca, CAIRO_LINE_JOIN_ROUND);
    cairo_move_to(ca, 5, 5);
    cairo_curve_to(ca, 40, 80, 80, -20, 120, 60);
    cairo_stroke(ca);
    cairo_arc(ca, 60, 40, 17.3, 0.3, 2.9);
    cairo_fill(ca);
    /* the text: a plain pango layout in a context with the settings the canvas documents (72 dpi, no
     * hinting of metrics or outlines, grey antialiasing, unrounded glyph positions), checked one by one on
     * the canvas's own context */
    cairo_scale(cb, 1.37, 1.37);
    rbs_canvas *c = NULL;
    rbs_error e;
    assert_int_equal(rbs_canvas_new_cairo(cb, &c, &e), RBS_OK);
    PangoLayout *probe = rbs_canvas_layout(c, "DejaVu Sans", 9.5, "x");
    assert_non_null(probe);
    PangoContext *ctx = pango_layout_get_context(probe);
    const cairo_font_options_t *fo = pango_cairo_context_get_font_options(ctx);
    assert_non_null(fo);
    assert_int_equal(cairo_font_options_get_hint_metrics(fo), CAIRO_HINT_METRICS_OFF);
    assert_int_equal(cairo_font_options_get_hint_style(fo), CAIRO_HINT_STYLE_NONE);
    assert_int_equal(cairo_font_options_get_antialias(fo), CAIRO_ANTIALIAS_GRAY);
    assert_true(pango_cairo_context_get_resolution(ctx) == 72.0);
    assert_false(pango_context_get_round_glyph_positions(ctx));
    PangoLayout *l = pango_layout_new(ctx);
    g_object_unref(probe);
    PangoFontDescription *fd = pango_font_description_from_string("DejaVu Sans");
    pango_font_description_set_size(fd, (gint)lround(9.5 * PANGO_SCALE));
    pango_layout_set_font_description(l, fd);
    pango_font_description_free(fd);
    pango_layout_set_text(l, "Ω = 1.37×", -1);
    cairo_move_to(ca, 20, 70);
    pango_cairo_show_layout(ca, l);
    g_object_unref(l);
    /* through the canvas */
    rbs_canvas_set_rgba(c, 0.2, 0.4, 0.9, 0.6);
    rbs_canvas_set_line_width(c, 1.7);
    rbs_canvas_set_dash(c, d, 2, 1.1);
    rbs_canvas_set_line_cap(c, RBS_CANVAS_CAP_ROUND);
    rbs_canvas_set_line_join(c, RBS_CANVAS_JOIN_ROUND);
    rbs_canvas_move_to(c, 5, 5);
    rbs_canvas_curve_to(c, 40, 80, 80, -20, 120, 60);
    rbs_canvas_stroke(c);
    rbs_canvas_arc(c, 60, 40, 17.3, 0.3, 2.9);
    rbs_canvas_fill(c);
    l = rbs_canvas_layout(c, "DejaVu Sans", 9.5, "Ω = 1.37×");
    rbs_canvas_move_to(c, 20, 70);
    rbs_canvas_show_layout(c, l);
    g_object_unref(l);
    assert_int_equal(rbs_canvas_status(c, &e), RBS_OK);
    rbs_canvas_free(c);
    cairo_surface_flush(a);
    cairo_surface_flush(b);
    size_t nb = (size_t)cairo_image_surface_get_stride(a) * 120;
    assert_memory_equal(cairo_image_surface_get_data(a), cairo_image_surface_get_data(b), nb);
    /* and something was drawn */
    const uint32_t *px = (const uint32_t *)(const void *)cairo_image_surface_get_data(a);
    size_t ink = 0;
    for (size_t i = 0; i < nb / 4; i++)
        ink += px[i] != 0;
    assert_true(ink > 500);
    cairo_destroy(ca);
    cairo_destroy(cb);
    cairo_surface_destroy(a);
    cairo_surface_destroy(b);
}

/* both back-ends measure text identically (same pango settings) */
static void test_same_metrics(void **state)
{
    (void)state;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 10, 10);
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, 2.777, 2.777); /* a device scale must not change the metrics */
    HPDF_Doc pdf = pdf_doc();
    HPDF_Page page = HPDF_AddPage(pdf);
    rbs_canvas_fonts *f = NULL;
    rbs_canvas *a = NULL, *b = NULL;
    rbs_error e;
    assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
    assert_int_equal(rbs_canvas_new_cairo(cr, &a, &e), RBS_OK);
    assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 10, 10, 100, 100, &b, &e), RBS_OK);
    const char *m[] = {"Whirl ratio ω/Ω", "k<span size=\"7056\" rise=\"-1764\">xy</span> [N/m]", "1× 2× δ = 0.385"};
    for (size_t i = 0; i < 3; i++) {
        PangoLayout *la = rbs_canvas_layout(a, "DejaVu Sans", 9.8, m[i]);
        PangoLayout *lb = rbs_canvas_layout(b, "DejaVu Sans", 9.8, m[i]);
        PangoRectangle ia, ra, ib, rb;
        pango_layout_get_extents(la, &ia, &ra);
        pango_layout_get_extents(lb, &ib, &rb);
        assert_int_equal(ra.width, rb.width);
        assert_int_equal(ra.height, rb.height);
        assert_int_equal(pango_layout_get_baseline(la), pango_layout_get_baseline(lb));
        assert_true(ra.width > 20 * PANGO_SCALE);
        g_object_unref(la);
        g_object_unref(lb);
    }
    assert_int_equal(rbs_canvas_status(a, &e), RBS_OK);
    assert_int_equal(rbs_canvas_status(b, &e), RBS_OK);
    rbs_canvas_free(a);
    rbs_canvas_free(b);
    rbs_canvas_fonts_free(f);
    HPDF_Free(pdf);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

static void test_errors(void **state)
{
    (void)state;
    rbs_error e = RBS_ERROR_INIT;
    rbs_canvas *c = NULL;
    rbs_canvas_fonts *f = NULL;
    assert_int_equal(rbs_canvas_new_cairo(NULL, &c, &e), RBS_EINVAL);
    assert_null(c);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_fonts_new(NULL, &f, &e), RBS_EINVAL);
    HPDF_Doc pdf = pdf_doc();
    HPDF_Page page = HPDF_AddPage(pdf);
    assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_new_hpdf(pdf, NULL, f, 0, 0, 10, 10, &c, &e), RBS_EINVAL);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 0, 0, -3.5, 10, &c, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "positive size"));
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 0, 0, 10, NAN, &c, &e), RBS_EINVAL);
    HPDF_Font font;
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_fonts_get(f, RBS_CANVAS_NFONTS, &font, &e), RBS_EINVAL);
    assert_null(font);
    assert_int_equal(rbs_canvas_fonts_get(f, RBS_CANVAS_FONT_SANS_BOLD, &font, &e), RBS_OK);
    assert_non_null(font);
    /* restore without save (sticky: later errors do not overwrite the first) */
    assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 0, 0, 100, 100, &c, &e), RBS_OK);
    rbs_canvas_restore(c);
    rbs_canvas_image(c, NULL, 3, 3, 12, 0, 0, 1, 1, 0);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_status(c, &e), RBS_ELIB);
    assert_non_null(strstr(e.msg, "restore without a matching save"));
    rbs_canvas_free(c);
    /* invalid markup, bad image, bad dash on each back-end */
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 10, 10);
    cairo_t *cr = cairo_create(s);
    for (int k = 0; k < 2; k++) {
        if (k == 0)
            assert_int_equal(rbs_canvas_new_cairo(cr, &c, &e), RBS_OK);
        else
            assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 0, 0, 100, 100, &c, &e), RBS_OK);
        PangoLayout *l = rbs_canvas_layout(c, "DejaVu Sans", 10, "x<sub>unclosed");
        assert_non_null(l);
        g_object_unref(l);
        rbs_error_clear(&e);
        assert_int_equal(rbs_canvas_status(c, &e), RBS_ELIB);
        assert_non_null(strstr(e.msg, "invalid markup"));
        rbs_canvas_free(c);
        if (k == 0)
            assert_int_equal(rbs_canvas_new_cairo(cr, &c, &e), RBS_OK);
        else
            assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 0, 0, 100, 100, &c, &e), RBS_OK);
        unsigned char px[64] = {0};
        rbs_canvas_image(c, px, 4, 4, 8, 0, 0, 1, 1, 0); /* stride < 4 * width */
        rbs_error_clear(&e);
        assert_int_equal(rbs_canvas_status(c, &e), RBS_ELIB);
        assert_non_null(strstr(e.msg, "stride"));
        rbs_canvas_free(c);
        if (k == 0)
            assert_int_equal(rbs_canvas_new_cairo(cr, &c, &e), RBS_OK);
        else
            assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, 0, 0, 100, 100, &c, &e), RBS_OK);
        double d[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
        rbs_canvas_set_dash(c, d, 9, 0);
        rbs_error_clear(&e);
        assert_int_equal(rbs_canvas_status(c, &e), RBS_ELIB);
        rbs_canvas_free(c);
    }
    /* a cairo error state reaches the status */
    cairo_restore(cr); /* CAIRO_STATUS_INVALID_RESTORE */
    assert_int_equal(rbs_canvas_new_cairo(cr, &c, &e), RBS_OK);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_status(c, &e), RBS_ELIB);
    assert_non_null(strstr(e.msg, "cairo") ? e.msg : NULL);
    rbs_canvas_free(c);
    rbs_canvas_free(NULL);
    rbs_canvas_fonts_free(NULL);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    rbs_canvas_fonts_free(f);
    HPDF_Free(pdf);
}

static int setup(void **state)
{
    (void)state;
    return test_scratch_new(tmpdir, sizeof tmpdir, "rbs-canvas");
}

static int teardown(void **state)
{
    (void)state;
    if (getenv("RBS_KEEP_CANVAS"))
        return 0;
    return rbs_file_remove_tree(tmpdir, NULL) == RBS_OK ? 0 : -1;
}

/* A canvas over a whole A3 page (842 x 1191 pt): a square near the far corner lands where it should
 * (page space is written in integer units, which must stay inside libharu's largest real), and a
 * coverage-mask layer paints the current colour where the mask is set and nothing elsewhere. */
static void test_large_page_and_mask(void **state)
{
    (void)state;
    need_tools();
    const double PWA = 842, PHA = 1191;
    pdf_fx x;
    pdf_open(&x, PWA, PHA);
    rbs_canvas *c = NULL;
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_canvas_new_hpdf(x.pdf, x.page, x.f, 0, 0, 1400, PHA, &c, &e), RBS_EINVAL); /* too large */
    assert_null(c);
    assert_int_equal(rbs_canvas_new_hpdf(x.pdf, x.page, x.f, 0, 0, PWA, PHA, &c, &e), RBS_OK);
    rbs_canvas_set_rgb(c, 0.9, 0.1, 0.1);
    rbs_canvas_rectangle(c, 781.5, 1127.25, 40, 40); /* y down: near the bottom right corner */
    rbs_canvas_fill(c);
    /* mask 4 x 2: left half set, right half clear, onto (100, 100, 80, 40) */
    unsigned char m[2][8] = {{255, 255, 0, 0, 0, 0, 0, 0}, {255, 255, 0, 0, 0, 0, 0, 0}};
    rbs_canvas_set_rgb(c, 0.1, 0.2, 0.9);
    rbs_canvas_mask(c, &m[0][0], 4, 2, 8, 100, 100, 80, 40);
    rbs_canvas_mask(c, NULL, 4, 2, 8, 0, 0, 1, 1);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_status(c, &e), RBS_ELIB); /* the bad mask is an error */
    rbs_canvas_free(c);
    size_t sz = 0;
    unsigned char *buf = pdf_close(&x, &sz);
    char path[128], cmd[512], png[128];
    snprintf(path, sizeof path, "%s/a3.pdf", tmpdir);
    write_file(path, buf, sz);
    free(buf);
    snprintf(cmd, sizeof cmd, "pdftoppm -r 36 -png -singlefile %s %s/a3", path, tmpdir);
    const char *o = run(cmd);
    if (*o)
        fail_msg("pdftoppm printed: %s", o);
    snprintf(png, sizeof png, "%s/a3.png", tmpdir);
    cairo_surface_t *ps = cairo_image_surface_create_from_png(png);
    assert_int_equal(cairo_surface_status(ps), CAIRO_STATUS_SUCCESS);
    cairo_surface_flush(ps);
    double r, g, b;
    /* 36 dpi: half a pixel per point */
    rgb_at(ps, (int)(801.5 / 2), (int)(1147.25 / 2), &r, &g, &b); /* inside the square */
    assert_true(r > 0.8 && g < 0.25 && b < 0.25);
    rgb_at(ps, (int)(770.0 / 2), (int)(1147.25 / 2), &r, &g, &b); /* left of it: white */
    assert_true(r > 0.95 && g > 0.95 && b > 0.95);
    rgb_at(ps, (int)(115.0 / 2), (int)(120.0 / 2), &r, &g, &b); /* mask set */
    if (!(b > 0.8 && r < 0.25))
        fail_msg("mask: %.2f %.2f %.2f (kept in %s)", r, g, b, path);
    rgb_at(ps, (int)(165.0 / 2), (int)(120.0 / 2), &r, &g, &b); /* mask clear */
    assert_true(r > 0.95 && g > 0.95 && b > 0.95);
    cairo_surface_destroy(ps);
}

/* ------------------------------------------------------------------------------------------------ */
/* recording canvases                                                                               */

/* Saves pdf into memory and frees it with its font cache f: the bytes (NUL-terminated; caller frees), *n
 * their count. */
static unsigned char *saved(HPDF_Doc pdf, rbs_canvas_fonts *f, size_t *n)
{
    assert_int_equal(HPDF_SaveToStream(pdf), HPDF_OK);
    HPDF_UINT32 sz = HPDF_GetStreamSize(pdf), got = sz;
    unsigned char *buf = malloc((size_t)sz + 1);
    assert_non_null(buf);
    assert_int_equal(HPDF_ReadFromStream(pdf, buf, &got), HPDF_OK);
    assert_int_equal(got, sz);
    buf[sz] = '\0';
    HPDF_Free(pdf);
    rbs_canvas_fonts_free(f);
    *n = sz;
    return buf;
}

/* pdftoppm's raster of the PDF bytes (first page, dpi), kept under tmpdir as name.pdf / name.png */
static cairo_surface_t *raster_of(const unsigned char *b, size_t n, const char *name, int dpi)
{
    char pdfp[128], png[128], cmd[512];
    snprintf(pdfp, sizeof pdfp, "%s/%s.pdf", tmpdir, name);
    write_file(pdfp, b, n);
    snprintf(cmd, sizeof cmd, "pdftoppm -r %d -png -singlefile %s %s/%s", dpi, pdfp, tmpdir, name);
    const char *o = run(cmd);
    if (*o)
        fail_msg("pdftoppm printed: %s", o);
    snprintf(png, sizeof png, "%s/%s.png", tmpdir, name);
    cairo_surface_t *ps = cairo_image_surface_create_from_png(png);
    assert_int_equal(cairo_surface_status(ps), CAIRO_STATUS_SUCCESS);
    cairo_surface_flush(ps);
    return ps;
}

/* the PDF bytes of a document whose one page holds the scene at (OFFX, OFFB): drawn directly (rec NULL)
 * or by replaying rec there; a second page with the scene replayed again when twice */
static unsigned char *doc_bytes(const rbs_canvas *rec, int twice, size_t *n)
{
    HPDF_Doc pdf = pdf_doc();
    rbs_canvas_fonts *f = NULL;
    rbs_error e;
    assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
    for (int pg = 0; pg < 1 + twice; pg++) {
        HPDF_Page page = HPDF_AddPage(pdf);
        HPDF_Page_SetWidth(page, (HPDF_REAL)PW);
        HPDF_Page_SetHeight(page, (HPDF_REAL)PH);
        if (rec) {
            if (rbs_canvas_replay(rec, pdf, page, f, OFFX, OFFB, &e) != RBS_OK)
                fail_msg("replay: %s", e.msg);
            continue;
        }
        rbs_canvas *c = NULL;
        assert_int_equal(rbs_canvas_new_hpdf(pdf, page, f, OFFX, OFFB, W, H, &c, &e), RBS_OK);
        scene(c);
        assert_int_equal(rbs_canvas_status(c, &e), RBS_OK);
        rbs_canvas_free(c);
    }
    return saved(pdf, f, n);
}

typedef struct rec_job {
    rbs_canvas *c;
    int st;
} rec_job;

static void *record_scene(void *arg)
{
    rec_job *j = arg;
    rbs_error e;
    j->st = rbs_canvas_new_record(W, H, &j->c, &e);
    if (j->st == RBS_OK) {
        scene(j->c);
        j->st = rbs_canvas_status(j->c, &e);
    }
    return NULL;
}

/* The scene recorded (on other threads, two at once, each with its own pango font map) and replayed gives
 * exactly the bytes of drawing it straight into the page; a recording can be replayed more than once, and
 * the replayed page is the scene (the raster comparison of test_pdf_against_cairo holds for the direct
 * drawing, and the bytes are the same). The document does not depend on which thread recorded. */
static void test_record_replay_identical(void **state)
{
    (void)state;
    size_t nd = 0, nr = 0, nd2 = 0, nr2 = 0;
    unsigned char *direct = doc_bytes(NULL, 0, &nd);
    rec_job j[2] = {{0}, {0}};
    pthread_t th[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&th[k], NULL, record_scene, &j[k]), 0);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(pthread_join(th[k], NULL), 0);
        assert_int_equal(j[k].st, RBS_OK);
    }
    unsigned char *replayed = doc_bytes(j[0].c, 0, &nr);
    assert_true(nd > 20000); /* fonts, image layer, text: a real page */
    assert_int_equal(nr, nd);
    assert_memory_equal(replayed, direct, nd);
    unsigned char *other = doc_bytes(j[1].c, 0, &nr);
    assert_int_equal(nr, nd);
    assert_memory_equal(other, direct, nd);
    /* replayed twice (two pages) = drawn twice */
    unsigned char *d2 = doc_bytes(NULL, 1, &nd2), *r2 = doc_bytes(j[0].c, 1, &nr2);
    assert_true(nd2 > nd);
    assert_int_equal(nr2, nd2);
    assert_memory_equal(r2, d2, nd2);
    for (int k = 0; k < 2; k++)
        rbs_canvas_free(j[k].c);
    free(direct);
    free(replayed);
    free(other);
    free(d2);
    free(r2);
}

/* A recording does not depend on where it is replayed: the same recording at two corners of a page gives
 * two content blocks that differ only in the region's clip rectangle and placing Concat (page coordinates
 * of the corner), and the shapes land at the corner + scene geometry (pdftoppm). */
static void test_record_placement(void **state)
{
    (void)state;
    need_tools();
    rbs_canvas *rec = NULL;
    rbs_error e;
    assert_int_equal(rbs_canvas_new_record(120, 80, &rec, &e), RBS_OK);
    rbs_canvas_set_rgb(rec, 0.85, 0.15, 0.1);
    rbs_canvas_rectangle(rec, 10.5, 20.25, 30, 15); /* y down from the region's top-left corner */
    rbs_canvas_fill(rec);
    assert_int_equal(rbs_canvas_status(rec, &e), RBS_OK);
    HPDF_Doc pdf = pdf_doc();
    HPDF_SetCompressionMode(pdf, HPDF_COMP_NONE);
    HPDF_Page page = HPDF_AddPage(pdf);
    HPDF_Page_SetWidth(page, 400);
    HPDF_Page_SetHeight(page, 300);
    rbs_canvas_fonts *f = NULL;
    assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
    const double L[2] = {23.5, 251.75}, B[2] = {187.25, 41.5};
    for (int k = 0; k < 2; k++)
        assert_int_equal(rbs_canvas_replay(rec, pdf, page, f, L[k], B[k], &e), RBS_OK);
    size_t sz = 0;
    unsigned char *buf = saved(pdf, f, &sz);
    /* the path text (integer units of 1/25 pt in the region, y up: x = 10.5 * 25, y = (80 - 20.25) * 25)
     * rounded to 263 1494) occurs twice, once per placement */
    const char *p1 = strstr((const char *)buf, "263 1494 m");
    assert_non_null(p1);
    assert_non_null(strstr(p1 + 1, "263 1494 m"));
    cairo_surface_t *ps = raster_of(buf, sz, "place", 72);
    free(buf);
    for (int k = 0; k < 2; k++) {
        /* 72 dpi: 1 px per pt; page y down from the top = 300 - (bottom + 80) + 20.25 .. + 15 */
        double top = 300 - (B[k] + 80) + 20.25, left = L[k] + 10.5;
        double r, g, b;
        rgb_at(ps, (int)(left + 15), (int)(top + 7.5), &r, &g, &b); /* centre: red */
        if (!(r > 0.75 && g < 0.3 && b < 0.3))
            fail_msg("placement %d: centre %.2f %.2f %.2f", k, r, g, b);
        rgb_at(ps, (int)(left - 3), (int)(top + 7.5), &r, &g, &b); /* left of it: white */
        assert_true(r > 0.95 && g > 0.95 && b > 0.95);
        rgb_at(ps, (int)(left + 15), (int)(top + 18), &r, &g, &b); /* below: white */
        assert_true(r > 0.95 && g > 0.95 && b > 0.95);
    }
    cairo_surface_destroy(ps);
    rbs_canvas_free(rec);
}

/* Errors of a recording: a failure while drawing (invalid markup, restore without save) is kept and
 * returned by the replay, which then draws nothing; bad sizes and targets are RBS_EINVAL; a canvas that
 * is not a recording cannot be replayed; an ARGB32 mask with a short stride is an error. */
static void test_record_errors(void **state)
{
    (void)state;
    rbs_canvas *rec = NULL;
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_canvas_new_record(-2.385, 10, &rec, &e), RBS_EINVAL);
    assert_null(rec);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_new_record(10, INFINITY, &rec, &e), RBS_EINVAL);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_new_record(1400, 10, &rec, &e), RBS_EINVAL); /* beyond 1310 pt */
    assert_non_null(strstr(e.msg, "too large"));
    HPDF_Doc pdf = pdf_doc();
    HPDF_Page page = HPDF_AddPage(pdf);
    rbs_canvas_fonts *f = NULL;
    assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
    assert_int_equal(rbs_canvas_new_record(100, 60, &rec, &e), RBS_OK);
    rbs_canvas_set_rgb(rec, 0.2, 0.3, 0.4);
    rbs_canvas_rectangle(rec, 1, 2, 3, 4);
    rbs_canvas_fill(rec);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_replay(rec, NULL, page, f, 0, 0, &e), RBS_EINVAL);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_replay(rec, pdf, page, f, NAN, 0, &e), RBS_EINVAL);
    PangoLayout *l = rbs_canvas_layout(rec, "DejaVu Sans", 9, "ω<sup>broken");
    g_object_unref(l);
    rbs_canvas_restore(rec); /* a second error: the first one stays */
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_status(rec, &e), RBS_ELIB);
    assert_non_null(strstr(e.msg, "invalid markup"));
    HPDF_Page_SetRGBFill(page, 0.5, 0.5, 0.5); /* something on the page before */
    HPDF_UINT32 before = HPDF_Stream_Size(((HPDF_PageAttr)page->attr)->stream);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_replay(rec, pdf, page, f, 10, 10, &e), RBS_ELIB);
    assert_non_null(strstr(e.msg, "invalid markup"));
    assert_int_equal(HPDF_Stream_Size(((HPDF_PageAttr)page->attr)->stream), before); /* nothing drawn */
    rbs_canvas_free(rec);
    /* only recordings replay */
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
    cairo_t *cr = cairo_create(s);
    rbs_canvas *cc = NULL;
    assert_int_equal(rbs_canvas_new_cairo(cr, &cc, &e), RBS_OK);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_replay(cc, pdf, page, f, 0, 0, &e), RBS_EINVAL);
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_replay(NULL, pdf, page, f, 0, 0, &e), RBS_EINVAL);
    uint32_t px[4] = {0};
    rbs_canvas_mask_argb32(cc, (const unsigned char *)px, 2, 2, 4, 0, 0, 1, 1); /* stride < 4 * width */
    rbs_error_clear(&e);
    assert_int_equal(rbs_canvas_status(cc, &e), RBS_ELIB);
    rbs_canvas_free(cc);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    rbs_canvas_fonts_free(f);
    HPDF_Free(pdf);
}

/* The alpha channel of ARGB32 pixels as a mask paints like the same coverage as an 8-bit plane: on cairo
 * the two give identical pixels, in the PDF identical bytes. */
static void test_mask_argb32(void **state)
{
    (void)state;
    enum { MW = 7, MH = 5 };
    unsigned char a8[MH][8];
    uint32_t argb[MH][MW];
    for (int j = 0; j < MH; j++)
        for (int i = 0; i < MW; i++) {
            unsigned v = (unsigned)((37 * i + 91 * j + 13) % 256);
            a8[j][i] = (unsigned char)v;
            argb[j][i] = v << 24 | (v / 3) << 16 | (v / 5) << 8 | (v / 7); /* premultiplied black-ish */
        }
    cairo_surface_t *sa = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 60, 40);
    cairo_surface_t *sb = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 60, 40);
    cairo_t *ca = cairo_create(sa), *cb = cairo_create(sb);
    rbs_canvas *cv[4] = {NULL, NULL, NULL, NULL}; /* cairo 8-bit, cairo ARGB32, recorded 8-bit, ARGB32 */
    rbs_error e;
    assert_int_equal(rbs_canvas_new_cairo(ca, &cv[0], &e), RBS_OK);
    assert_int_equal(rbs_canvas_new_cairo(cb, &cv[1], &e), RBS_OK);
    assert_int_equal(rbs_canvas_new_record(60, 40, &cv[2], &e), RBS_OK);
    assert_int_equal(rbs_canvas_new_record(60, 40, &cv[3], &e), RBS_OK);
    for (int k = 0; k < 4; k++) {
        rbs_canvas_set_rgba(cv[k], 0.1, 0.6, 0.3, 0.8);
        if (k % 2)
            rbs_canvas_mask_argb32(cv[k], (const unsigned char *)argb, MW, MH, MW * 4, 3.5, 2.25, 50, 30);
        else
            rbs_canvas_mask(cv[k], &a8[0][0], MW, MH, 8, 3.5, 2.25, 50, 30);
        assert_int_equal(rbs_canvas_status(cv[k], &e), RBS_OK);
    }
    rbs_canvas_free(cv[0]);
    rbs_canvas_free(cv[1]);
    cairo_surface_flush(sa);
    cairo_surface_flush(sb);
    size_t nb = (size_t)cairo_image_surface_get_stride(sa) * 40;
    assert_memory_equal(cairo_image_surface_get_data(sa), cairo_image_surface_get_data(sb), nb);
    size_t ink = 0;
    for (size_t i = 0; i < nb; i++)
        ink += cairo_image_surface_get_data(sa)[i] != 0;
    assert_true(ink > 1000);
    cairo_destroy(ca);
    cairo_destroy(cb);
    cairo_surface_destroy(sa);
    cairo_surface_destroy(sb);
    /* PDF: the two recordings replayed */
    unsigned char *bytes[2];
    size_t n[2];
    for (int k = 0; k < 2; k++) {
        HPDF_Doc pdf = pdf_doc();
        HPDF_Page page = HPDF_AddPage(pdf);
        rbs_canvas_fonts *f = NULL;
        assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
        assert_int_equal(rbs_canvas_replay(cv[2 + k], pdf, page, f, 20, 30, &e), RBS_OK);
        bytes[k] = saved(pdf, f, &n[k]);
    }
    assert_int_equal(n[0], n[1]);
    assert_memory_equal(bytes[0], bytes[1], n[0]);
    free(bytes[0]);
    free(bytes[1]);
    rbs_canvas_free(cv[2]);
    rbs_canvas_free(cv[3]);
}

/* Deflating the streams ahead of saving (on 1 and 2 threads) leaves the saved bytes as libharu's own
 * deflating makes them: a page with the scene (content stream, image layer with soft mask, gradient
 * strip) and a second page; the streams were really taken over (their filter is no longer libharu's);
 * a NULL document is an error. */
static void test_precompress_same_bytes(void **state)
{
    (void)state;
    unsigned char *b[3];
    size_t n[3];
    for (int k = 0; k < 3; k++) {
        HPDF_Doc pdf = pdf_doc();
        rbs_canvas_fonts *f = NULL;
        rbs_error e;
        assert_int_equal(rbs_canvas_fonts_new(pdf, &f, &e), RBS_OK);
        HPDF_Page pages[2];
        for (int pg = 0; pg < 2; pg++) {
            pages[pg] = HPDF_AddPage(pdf);
            rbs_canvas *c = NULL;
            assert_int_equal(rbs_canvas_new_hpdf(pdf, pages[pg], f, OFFX, OFFB + 7.25 * pg, W, H, &c, &e), RBS_OK);
            scene(c);
            assert_int_equal(rbs_canvas_status(c, &e), RBS_OK);
            rbs_canvas_free(c);
        }
        if (k > 0) {
            assert_int_equal(rbs_canvas_precompress(pdf, pages, 2, (unsigned)k, &e), RBS_OK);
            HPDF_Dict cs = ((HPDF_PageAttr)pages[0]->attr)->contents;
            assert_int_equal(cs->filter, HPDF_STREAM_FILTER_NONE);
            assert_non_null(cs->write_fn);
            /* and the images: every XObject of the page with its soft mask */
            HPDF_Dict xo = ((HPDF_PageAttr)pages[0]->attr)->xobjects;
            assert_non_null(xo);
            assert_true(xo->list->count >= 2); /* image layer, gradient strip */
            for (HPDF_UINT q = 0; q < xo->list->count; q++) {
                HPDF_DictElement el = (HPDF_DictElement)HPDF_List_ItemAt(xo->list, q);
                HPDF_Dict img = HPDF_Dict_GetItem(xo, el->key, HPDF_OCLASS_DICT);
                assert_non_null(img);
                assert_int_equal(img->filter, HPDF_STREAM_FILTER_NONE);
                HPDF_Dict sm = HPDF_Dict_GetItem(img, "SMask", HPDF_OCLASS_DICT);
                if (sm)
                    assert_int_equal(sm->filter, HPDF_STREAM_FILTER_NONE);
            }
            /* a second call finds nothing left to do */
            assert_int_equal(rbs_canvas_precompress(pdf, pages, 2, 1, &e), RBS_OK);
        }
        b[k] = saved(pdf, f, &n[k]);
    }
    assert_true(n[0] > 20000);
    for (int k = 1; k < 3; k++) {
        assert_int_equal(n[k], n[0]);
        assert_memory_equal(b[k], b[0], n[0]);
    }
    for (int k = 0; k < 3; k++)
        free(b[k]);
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_canvas_precompress(NULL, NULL, 0, 1, &e), RBS_EINVAL);
}

TEST_MAIN_SETUP(setup, teardown, cmocka_unit_test(test_cairo_identical), cmocka_unit_test(test_same_metrics),
                cmocka_unit_test(test_errors), cmocka_unit_test(test_tounicode_bug_is_real),
                cmocka_unit_test(test_pdf_tools), cmocka_unit_test(test_pdf_against_cairo),
                cmocka_unit_test(test_large_page_and_mask), cmocka_unit_test(test_record_replay_identical),
                cmocka_unit_test(test_record_placement), cmocka_unit_test(test_record_errors),
                cmocka_unit_test(test_mask_argb32), cmocka_unit_test(test_precompress_same_bytes))
