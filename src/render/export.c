/* export.c — one figure alone as PDF, SVG or PNG (`rbsreport figures`) (rbs/export.h).
 *
 * Method: vector formats draw on a cairo PDF/SVG surface of width_mm × the figure's own height, written
 * through a stream callback into memory; PNG draws on an ARGB image surface of round(width_mm/25.4·dpi)
 * pixels, scaled by dpi/72 so the figure code always works in points (same layout in every format).
 * The figure code draws on an rbs_canvas (rbs/canvas.h) wrapped around the cairo context.
 * The bytes are then written atomically (temporary file + rename), so a failed export leaves nothing.
 * cairo's sticky error status is checked on the context and the surface after drawing and after
 * finishing, and mapped to RBS_ELIB.
 *
 * cairo's PNG writer records no resolution, so a pHYs chunk (pixels per metre = dpi / 0.0254, unit 1)
 * is inserted right after the IHDR chunk of the encoded stream, its CRC-32 computed with zlib's crc32.
 *
 * References: cairo 1.16 (cairo_pdf_surface_create_for_stream, cairo_svg_surface_create_for_stream,
 * cairo_surface_write_to_png_stream); PNG specification (ISO/IEC 15948) §11.3.5.3 pHYs. */
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <zlib.h>

#include "rbs/export.h"
#include "rbs/file.h"
#include "rbs/plot.h"
#include "rbs/results.h"

int rbs_export_format_parse(const char *s)
{
    if (!s)
        return -1;
    if (!strcmp(s, "pdf"))
        return RBS_EXPORT_PDF;
    if (!strcmp(s, "svg"))
        return RBS_EXPORT_SVG;
    if (!strcmp(s, "png"))
        return RBS_EXPORT_PNG;
    return -1;
}

const char *rbs_export_format_ext(int fmt)
{
    return fmt == RBS_EXPORT_PDF ? "pdf" : fmt == RBS_EXPORT_SVG ? "svg" : "png";
}

/* cairo's write callback into the growable byte buffer of rbs/file.h */
static cairo_status_t mem_write(void *closure, const unsigned char *data, unsigned int length)
{
    rbs_buf *b = closure;
    rbs_buf_append(b, data, length);
    return b->failed ? CAIRO_STATUS_NO_MEMORY : CAIRO_STATUS_SUCCESS;
}

static void put_be32(unsigned char *p, unsigned long v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

int rbs_export_png_set_dpi(unsigned char **png, size_t *n, double dpi, rbs_error *err)
{
    static const unsigned char SIG[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    const size_t ihdr_end = 8 + 4 + 4 + 13 + 4;
    if (!png || !*png || !n || *n < ihdr_end || memcmp(*png, SIG, 8) || memcmp(*png + 12, "IHDR", 4))
        return rbs_error_set(err, RBS_EINVAL, "PNG resolution: not a PNG stream starting with IHDR");
    if (!(dpi >= 1 && dpi <= 1e6))
        return rbs_error_set(err, RBS_EINVAL, "PNG resolution: %g dpi outside 1 .. 1e6", dpi);
    unsigned char chunk[4 + 4 + 9 + 4];
    unsigned long ppm = (unsigned long)lround(dpi / 0.0254);
    put_be32(chunk, 9);
    memcpy(chunk + 4, "pHYs", 4);
    put_be32(chunk + 8, ppm);
    put_be32(chunk + 12, ppm);
    chunk[16] = 1; /* unit: metre */
    put_be32(chunk + 17, crc32(crc32(0L, Z_NULL, 0), chunk + 4, 4 + 9));
    unsigned char *q = realloc(*png, *n + sizeof chunk);
    if (!q)
        return rbs_error_set(err, RBS_ENOMEM, "PNG resolution: out of memory");
    memmove(q + ihdr_end + sizeof chunk, q + ihdr_end, *n - ihdr_end);
    memcpy(q + ihdr_end, chunk, sizeof chunk);
    *png = q;
    *n += sizeof chunk;
    return RBS_OK;
}

/* libpng's error callback: the message kept, then back to png_encode's setjmp. */
static void png_fail(png_structp png, png_const_charp msg)
{
    rbs_error *err = png_get_error_ptr(png);
    if (err)
        rbs_error_set(err, RBS_ELIB, "PNG encoding: libpng: %s", msg);
    png_longjmp(png, 1);
}

static void png_mem_write(png_structp png, png_bytep data, png_size_t n)
{
    rbs_buf *b = png_get_io_ptr(png);
    rbs_buf_append(b, data, n);
    if (b->failed)
        png_error(png, "out of memory");
}

static void png_no_flush(png_structp png) { (void)png; }

/* issue 23: the image surface s as an 8-bit RGBA PNG into mb, through libpng with the fast settings
 * (zlib level RBS_EXPORT_PNG_LEVEL, the Up filter only): the pixels are those cairo's own writer
 * writes (un-premultiplied ARGB32), the file a little larger, written in a fraction of the time (the
 * adaptive filter search and level-6 deflate were 3/4 of `figures --format png`). row is a caller-owned
 * buffer of 4·width bytes. */
#define RBS_EXPORT_PNG_LEVEL 1
static int png_encode(cairo_surface_t *s, rbs_buf *mb, unsigned char *row, rbs_error *err)
{
    cairo_surface_flush(s);
    const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char *px = cairo_image_surface_get_data(s);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, png_fail, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        return rbs_error_set(err, RBS_ENOMEM, "PNG encoding: out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return err && err->status ? err->status : RBS_ELIB;
    }
    png_set_write_fn(png, mb, png_mem_write, png_no_flush);
    png_set_compression_level(png, RBS_EXPORT_PNG_LEVEL);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        const uint32_t *src = (const uint32_t *)(const void *)(px + (size_t)y * (size_t)stride);
        unsigned char *q = row;
        for (int x = 0; x < w; x++, q += 4) { /* premultiplied native ARGB -> straight RGBA, as cairo does */
            const uint32_t v = src[x];
            const unsigned a = v >> 24;
            if (a == 0) {
                q[0] = q[1] = q[2] = q[3] = 0;
            } else {
                const unsigned r = (v >> 16) & 0xffu, g = (v >> 8) & 0xffu, b = v & 0xffu;
                q[0] = (unsigned char)((r * 255u + a / 2) / a);
                q[1] = (unsigned char)((g * 255u + a / 2) / a);
                q[2] = (unsigned char)((b * 255u + a / 2) / a);
                q[3] = (unsigned char)a;
            }
        }
        png_write_row(png, row);
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return RBS_OK;
}

/* Draw figure f on cr (its current transform in points) through a cairo canvas. */
static int draw_on_cairo(cairo_t *cr, const rbs_results *r, const rbs_figure *f, double wpt, double hpt,
                         rbs_error *err)
{
    rbs_canvas *cv = NULL;
    int st = rbs_canvas_new_cairo(cr, &cv, err);
    if (st != RBS_OK)
        return st;
    st = rbs_figure_draw(cv, 0, 0, wpt, hpt, r, f, err);
    if (st == RBS_OK)
        st = rbs_plot_check(cv, f->id, err);
    rbs_canvas_free(cv);
    return st;
}

static int surface_status(cairo_surface_t *s, const char *what, rbs_error *err)
{
    cairo_status_t st = cairo_surface_status(s);
    if (st != CAIRO_STATUS_SUCCESS)
        return rbs_error_set(err, RBS_ELIB, "%s: cairo: %s", what, cairo_status_to_string(st));
    return RBS_OK;
}

int rbs_export_figure(const rbs_results *r, const rbs_figure *f, int fmt, double width_mm, double dpi,
                      const char *path, rbs_error *err)
{
    if (!r || !f || !path)
        return rbs_error_set(err, RBS_EINVAL, "export: bad argument");
    if (!(width_mm >= 20 && width_mm <= 1000))
        return rbs_error_set(err, RBS_EINVAL, "export: width %g mm outside 20 .. 1000", width_mm);
    if (fmt == RBS_EXPORT_PNG && !(dpi >= 30 && dpi <= 2400))
        return rbs_error_set(err, RBS_EINVAL, "export: %g dpi outside 30 .. 2400", dpi);
    double wpt = width_mm / 25.4 * 72.0;
    double hpt = rbs_figure_height(r, f, wpt);
    rbs_buf mb = {0};
    cairo_surface_t *s = NULL;
    double scale = 1.0;
    if (fmt == RBS_EXPORT_PDF) {
        s = cairo_pdf_surface_create_for_stream(mem_write, &mb, wpt, hpt);
    } else if (fmt == RBS_EXPORT_SVG) {
        s = cairo_svg_surface_create_for_stream(mem_write, &mb, wpt, hpt);
        if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS)
            cairo_svg_surface_restrict_to_version(s, CAIRO_SVG_VERSION_1_1);
    } else {
        scale = dpi / 72.0;
        long pw = lround(width_mm / 25.4 * dpi), ph = lround(hpt * scale);
        if (pw < 1 || ph < 1 || pw > 30000 || ph > 30000)
            return rbs_error_set(err, RBS_EINVAL, "export: %ld x %ld pixels out of range", pw, ph);
        s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)pw, (int)ph);
    }
    int st = surface_status(s, f->id, err);
    cairo_t *cr = NULL;
    if (st == RBS_OK) {
        cr = cairo_create(s);
        cairo_scale(cr, scale, scale);
        st = draw_on_cairo(cr, r, f, wpt, hpt, err);
        cairo_destroy(cr);
    }
    if (st == RBS_OK && fmt == RBS_EXPORT_PNG) {
        unsigned char *row = malloc(4 * (size_t)cairo_image_surface_get_width(s));
        st = row ? png_encode(s, &mb, row, err) : rbs_error_set(err, RBS_ENOMEM, "%s: out of memory", f->id);
        free(row);
        if (st != RBS_OK)
            rbs_error_prefix(err, "%s", f->id);
    }
    cairo_surface_finish(s);
    if (st == RBS_OK)
        st = surface_status(s, f->id, err);
    cairo_surface_destroy(s);
    if (st == RBS_OK && mb.failed)
        st = rbs_error_set(err, RBS_ENOMEM, "%s: out of memory", f->id);
    if (st == RBS_OK && fmt == RBS_EXPORT_PNG)
        st = rbs_export_png_set_dpi(&mb.data, &mb.len, dpi, err);
    if (st == RBS_OK)
        st = rbs_results_write_atomic(path, mb.data, mb.len, err);
    rbs_buf_release(&mb);
    return st;
}
