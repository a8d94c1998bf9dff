/* export.c — one figure alone as PDF, SVG or PNG (`rbsreport figures`) (rbs/export.h).
 *
 * Method: vector formats draw on a cairo PDF/SVG surface of width_mm × the figure's own height, written
 * through a stream callback into memory; PNG draws on an opaque RGB24 image surface (white to start
 * with) of round(width_mm/25.4·dpi)
 * pixels, scaled by dpi/72 so the figure code always works in points (same layout in every format).
 * The figure code draws on an rbs_canvas (rbs/canvas.h) wrapped around the cairo context.
 * The bytes are then written atomically (temporary file + rename), so a failed export leaves nothing.
 * cairo's sticky error status is checked on the context and the surface after drawing and after
 * finishing, and mapped to RBS_ELIB.
 *
 * PNG (issue 23): libpng at zlib level 1 with no row filter (png_encode); SVG (issue 23): cairo's text
 * compacted (rbs_export_svg_compact: the grid, relative and decimated path data, repeated stroke segments
 * written once, one class per style).
 * cairo's PNG writer records no resolution, so a pHYs chunk (pixels per metre = dpi / 0.0254, unit 1)
 * is inserted right after the IHDR chunk of the encoded stream, its CRC-32 computed with zlib's crc32.
 *
 * References: cairo 1.16 (cairo_pdf_surface_create_for_stream, cairo_svg_surface_create_for_stream,
 * cairo_surface_write_to_png_stream); PNG specification (ISO/IEC 15948) §11.3.5.3 pHYs. */
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <limits.h>
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <time.h>
#include <zlib.h>

#include "rbs/export.h"
#include "rbs/file.h"
#include "rbs/pdfdoc.h"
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

/* issue 23: the image surface s as an 8-bit RGBA PNG into mb (RGB when every pixel is opaque, as a figure
 * on its white background is), through libpng with the fast settings: zlib level RBS_EXPORT_PNG_LEVEL and no
 * row filter (PNG_FILTER_NONE). The pixels are those cairo's own writer writes (un-premultiplied ARGB32).
 * Measured on pump-default's 40 figures at 300 dpi (callgrind, one thread): the Up filter cost 2.1e9
 * instructions and made deflate slower and the files 4 % larger than no filter (figures are mostly flat areas
 * and antialiased lines, where Up's differences are no more compressible than the pixels); the adaptive
 * filter search and level-6 deflate were 3/4 of `figures --format png` before that. The opaque rows are
 * converted by a branch-free loop. row is a caller-owned buffer of 4·width bytes. */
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
    /* an RGB24 surface (what rbs_export_figure draws on) is opaque by its format; an ARGB32 one when the AND
     * of its pixels has alpha 255 (a figure on its white background) */
    uint32_t all = 0xffffffffu;
    const int rgb24 = cairo_image_surface_get_format(s) == CAIRO_FORMAT_RGB24;
    for (int y = 0; y < h && !rgb24 && all >> 24 == 255; y++) {
        const uint32_t *src = (const uint32_t *)(const void *)(px + (size_t)y * (size_t)stride);
        for (int x = 0; x < w; x++)
            all &= src[x];
    }
    const int opaque = rgb24 || all >> 24 == 255; /* RGB: a quarter less to deflate */
    const int ch = opaque ? 3 : 4;
    png_set_write_fn(png, mb, png_mem_write, png_no_flush);
    png_set_compression_level(png, RBS_EXPORT_PNG_LEVEL);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA,
                 PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        const uint32_t *src = (const uint32_t *)(const void *)(px + (size_t)y * (size_t)stride);
        unsigned char *q = row;
        if (opaque) { /* native xRGB (alpha 255 or unused): premultiplied is straight */
            int x = 0;
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
            /* one word per pixel: xRGB byte-swapped and shifted is R G B 0 in memory, the 0 overwritten by the
             * next pixel (8 instructions a pixel against 14 for three byte stores) */
            for (; x + 1 < w; x++, q += 3) {
                const uint32_t t = __builtin_bswap32(src[x]) >> 8;
                memcpy(q, &t, 4);
            }
#endif
            for (; x < w; x++, q += 3) {
                const uint32_t v = src[x];
                q[0] = (unsigned char)(v >> 16);
                q[1] = (unsigned char)(v >> 8);
                q[2] = (unsigned char)v;
            }
            png_write_row(png, row);
            continue;
        }
        for (int x = 0; x < w; x++, q += ch) { /* premultiplied native ARGB -> straight RGBA, as cairo does */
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

/* ---- SVG compaction (issue 23) ----
 * cairo's SVG surface writes every coordinate with six decimals and every element's whole style inline
 * (a Poincaré dot: ~180 bytes of style for a 20-byte path). The figures need neither: the coordinates of
 * path data and of glyph placements (<use x= y=>) are rounded to RBS_EXPORT_SVG_DECIMALS decimals of a
 * point (0.01 pt = 3.5 µm, a twentieth of a 300-dpi pixel), and each distinct style string becomes one CSS
 * class of a <style> sheet after the <svg> tag (SVG 1.1 §6.2; an element's class rule applies exactly
 * what its style attribute did: the sheet has no other rule); cairo's process-wide surface and image ids
 * are numbered per file (the same file whatever was exported before it, on whichever thread). Transforms,
 * image data and everything else are copied unchanged. */
#define RBS_EXPORT_SVG_DECIMALS 2

/* Copy the attribute value v[0..n) to out with each decimal number rounded to RBS_EXPORT_SVG_DECIMALS
 * decimals (trailing zeros and a bare point dropped; "-0" written as "0"). */
static void svg_round_numbers(rbs_buf *out, const char *v, size_t n)
{
    size_t i = 0;
    while (i < n) {
        size_t j = i;
        if (v[j] == '-')
            j++;
        const size_t d0 = j;
        while (j < n && v[j] >= '0' && v[j] <= '9')
            j++;
        if (j > d0 && j < n && v[j] == '.' && (d0 == i || d0 == i + 1) &&
            (i == 0 || !((v[i - 1] >= '0' && v[i - 1] <= '9') || v[i - 1] == '.' || v[i - 1] == 'e'))) {
            size_t k = j + 1;
            while (k < n && v[k] >= '0' && v[k] <= '9')
                k++;
            if (k < n && (v[k] == 'e' || v[k] == 'E')) { /* an exponent: copied as it is */
                rbs_buf_append(out, v + i, k - i);
                i = k;
                continue;
            }
            char num[64], t[64];
            const size_t len = k - i < sizeof num - 1 ? k - i : sizeof num - 1;
            memcpy(num, v + i, len);
            num[len] = '\0';
            snprintf(t, sizeof t, "%.*f", RBS_EXPORT_SVG_DECIMALS, strtod(num, NULL));
            char *dot = strchr(t, '.');
            if (dot) {
                char *e = t + strlen(t) - 1;
                while (e > dot && *e == '0')
                    *e-- = '\0';
                if (e == dot)
                    *e = '\0';
            }
            rbs_buf_append(out, !strcmp(t, "-0") ? "0" : t, strlen(!strcmp(t, "-0") ? "0" : t));
            i = k;
            continue;
        }
        rbs_buf_append(out, v + i, j > i ? j - i : 1);
        i = j > i ? j : i + 1;
    }
}

/* v [pt] in hundredths (the grid the compacted SVG writes on). */
static long svg_h(double v) { return lround(v * 100.0); }

/* A number of hundredths as the shortest decimal: 150 -> "1.5", -13 -> "-.13" when short, 0 -> "0". */
static void svg_hnum(rbs_buf *out, long h, int short_form)
{
    char t[48];
    const long a = h < 0 ? -h : h;
    int n = snprintf(t, sizeof t, "%s%ld", h < 0 ? "-" : "", a / 100);
    if (a % 100) {
        if (short_form && a < 100)
            n = snprintf(t, sizeof t, "%s", h < 0 ? "-" : ""); /* "-.13", ".52" */
        n += snprintf(t + n, sizeof t - (size_t)n, a % 10 ? ".%02ld" : ".%ld", a % 10 ? a % 100 : (a % 100) / 10);
    }
    rbs_buf_append(out, t, (size_t)n);
}

/* The path-data writer of the compacted SVG: commands and numbers with a separator only where the SVG path
 * grammar needs one (SVG 1.1 §8.3.9: none after a command letter, none before a minus sign, none before a
 * number starting with its point after a number with a point), every number on
 * the 0.01-pt grid in its shortest form (".5", "-.13"). at: the point written last [hundredths]. */
typedef struct svg_pw {
    rbs_buf *b;
    int num;      /* the last thing written was a number */
    int dot;      /* ... with a decimal point */
    long at[2];   /* current point, as written [hundredths] */
    long start[2]; /* the current subpath's start [hundredths] */
    /* issue 23: the segments of a plain stroke written so far (dedup set), so a segment drawn again is left
     * out: a periodic orbit traced over 40 revolutions is one loop on the grid, written once (a stroke's
     * coverage is the union of its segments'; not done for fills, whose winding counts, or dashes, whose
     * phase runs on). pos: the logical current point, where the pen would be [hundredths]. */
    int dedup;
    long pos[2];
    long (*seg)[4];
    size_t nseg, capseg; /* hash table of capseg (a power of 2) undirected segments, nseg used */
} svg_pw;

/* 1 when the segment a-b (either direction) was written in this path; else it is added (0). A table that
 * cannot grow turns dedup off (the rest is written as it is). */
static int seg_seen(svg_pw *w, const long *a, const long *b)
{
    long k[4];
    const int sw = a[0] > b[0] || (a[0] == b[0] && a[1] > b[1]);
    k[0] = sw ? b[0] : a[0], k[1] = sw ? b[1] : a[1], k[2] = sw ? a[0] : b[0], k[3] = sw ? a[1] : b[1];
    if (2 * (w->nseg + 1) > w->capseg) {
        const size_t nc = w->capseg ? 2 * w->capseg : 1024;
        long (*t)[4] = malloc(nc * sizeof *t);
        if (!t) {
            w->dedup = 0;
            return 0;
        }
        for (size_t i = 0; i < nc; i++)
            t[i][0] = LONG_MIN;
        for (size_t i = 0; i < w->capseg; i++)
            if (w->seg[i][0] != LONG_MIN) {
                unsigned long h = 1469598103934665603ul;
                for (int j = 0; j < 4; j++)
                    h = (h ^ (unsigned long)w->seg[i][j]) * 1099511628211ul;
                size_t q = h & (nc - 1);
                while (t[q][0] != LONG_MIN)
                    q = (q + 1) & (nc - 1);
                memcpy(t[q], w->seg[i], sizeof t[q]);
            }
        free(w->seg);
        w->seg = t;
        w->capseg = nc;
    }
    unsigned long h = 1469598103934665603ul;
    for (int j = 0; j < 4; j++)
        h = (h ^ (unsigned long)k[j]) * 1099511628211ul;
    size_t q = h & (w->capseg - 1);
    while (w->seg[q][0] != LONG_MIN) {
        if (!memcmp(w->seg[q], k, sizeof k))
            return 1;
        q = (q + 1) & (w->capseg - 1);
    }
    memcpy(w->seg[q], k, sizeof k);
    w->nseg++;
    return 0;
}

static void pw_cmd(svg_pw *w, char c)
{
    rbs_buf_append(w->b, &c, 1);
    w->num = 0;
}

static void pw_num(svg_pw *w, long h)
{
    const long ah = h < 0 ? -h : h;
    /* a number starting with "." after one with a point needs no separator either (".33.16": .33, .16) */
    if (w->num && h >= 0 && !(ah < 100 && ah % 100 && w->dot))
        rbs_buf_append(w->b, " ", 1);
    svg_hnum(w->b, h, 1);
    w->num = 1;
    w->dot = ah % 100 != 0;
}

/* Distance [pt] of p from the segment a-b. */
static double seg_dist(const double *a, const double *b, const double *p)
{
    const double dx = b[0] - a[0], dy = b[1] - a[1], L2 = dx * dx + dy * dy;
    double t = L2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const double ex = a[0] + t * dx - p[0], ey = a[1] + t * dy - p[1];
    return sqrt(ex * ex + ey * ey);
}

/* Emit the line-to points q[1..m) of a polyline that starts at q[0] (already drawn) as one relative "l"
 * command on the 0.01-pt grid, leaving out each point
 * whose removal moves no left-out point farther than RBS_EXPORT_SVG_TOL from the drawn line (greedy, at
 * most 64 points left out in a row); the last point is always kept (a dot "M p L p" stays a dot). */
#define RBS_EXPORT_SVG_TOL 0.03 /* [pt]: 10 µm, an eighth of a 300-dpi pixel */
static void svg_polyline(svg_pw *w, const double (*q)[2], size_t m)
{
    size_t anchor = 0;
    int opened = 0;
    for (size_t i = 1; i < m; i++) {
        if (i + 1 < m && i - anchor < 64) {
            int ok = 1;
            for (size_t k = anchor + 1; k <= i && ok; k++)
                ok = seg_dist(q[anchor], q[i + 1], q[k]) <= RBS_EXPORT_SVG_TOL;
            if (ok)
                continue;
        }
        /* relative line-tos on the written grid: "l dx dy dx dy ..." (no rounding drift) */
        const long hx = svg_h(q[i][0]), hy = svg_h(q[i][1]), h[2] = {hx, hy};
        anchor = i;
        if (w->dedup) {
            if (seg_seen(w, w->pos, h)) { /* drawn already: left out, the pen moves on unseen */
                w->pos[0] = hx, w->pos[1] = hy;
                continue;
            }
            if (w->pos[0] != w->at[0] || w->pos[1] != w->at[1]) { /* after left-out segments: move there */
                pw_cmd(w, 'M');
                pw_num(w, w->pos[0]);
                pw_num(w, w->pos[1]);
                w->at[0] = w->pos[0], w->at[1] = w->pos[1];
                opened = 0;
            }
        }
        if (!opened)
            pw_cmd(w, 'l');
        pw_num(w, hx - w->at[0]);
        pw_num(w, hy - w->at[1]);
        w->at[0] = w->pos[0] = hx, w->at[1] = w->pos[1] = hy;
        opened = 1;
    }
}

/* A path's data (cairo writes "M x y L x y C x y x y x y Z", space-separated) rewritten: moves absolute,
 * line-to runs decimated (svg_polyline) and curves as relative "l" / "c" on the 0.01-pt grid, the move cairo
 * writes after each close path to the subpath's start left out (after "Z" the current point is that start
 * already, SVG 1.1 §8.3.3), separators only where needed (svg_pw). Data of any other form is copied with
 * rounding only. */
static void svg_path_data(rbs_buf *out, const char *v, size_t n, int plain_stroke)
{
    double (*q)[2] = NULL;
    size_t nq = 0, cap = 0;
    double cur[2] = {0, 0};
    rbs_buf o = {0};
    /* segments written twice left out only in a plain stroke of moves and line-tos */
    svg_pw w = {.b = &o, .dedup = plain_stroke && !memchr(v, 'C', n) && !memchr(v, 'Z', n)};
    const char *p = v, *end = v + n;
    int bad = 0, closed = 0;
    while (p < end && !bad) {
        while (p < end && *p == ' ')
            p++;
        if (p >= end)
            break;
        const char c = *p++;
        const int np = c == 'M' || c == 'L' ? 2 : c == 'C' ? 6 : c == 'Z' ? 0 : -1;
        if (np < 0) {
            bad = 1;
            break;
        }
        double a[6];
        for (int k = 0; k < np && !bad; k++) {
            char *e;
            a[k] = strtod(p, &e);
            bad = e == p;
            p = e;
        }
        if (bad)
            break;
        if (c == 'L') {
            if (nq + 2 > cap) {
                cap = cap ? 2 * cap : 256;
                double (*q2)[2] = realloc(q, cap * sizeof *q2);
                if (!q2) {
                    bad = 1;
                    break;
                }
                q = q2;
            }
            if (nq == 0) {
                q[0][0] = cur[0], q[0][1] = cur[1];
                nq = 1;
            }
            q[nq][0] = a[0], q[nq][1] = a[1];
            nq++;
            cur[0] = a[0], cur[1] = a[1];
            closed = 0;
            continue;
        }
        if (nq) {
            svg_polyline(&w, (const double (*)[2])q, nq);
            nq = 0;
        }
        if (c == 'M') {
            const long hx = svg_h(a[0]), hy = svg_h(a[1]);
            if (!(closed && hx == w.start[0] && hy == w.start[1])) { /* not the move back to the start */
                pw_cmd(&w, 'M');
                pw_num(&w, hx);
                pw_num(&w, hy);
            }
            w.at[0] = w.start[0] = w.pos[0] = hx, w.at[1] = w.start[1] = w.pos[1] = hy;
        } else if (c == 'C') {
            pw_cmd(&w, 'c');
            for (int k = 0; k < 6; k += 2) {
                pw_num(&w, svg_h(a[k]) - w.at[0]);
                pw_num(&w, svg_h(a[k + 1]) - w.at[1]);
            }
            w.at[0] = svg_h(a[4]), w.at[1] = svg_h(a[5]);
        } else { /* Z: back at the subpath's start */
            pw_cmd(&w, 'Z');
            w.at[0] = w.start[0], w.at[1] = w.start[1];
        }
        closed = c == 'Z';
        if (np)
            cur[0] = a[np - 2], cur[1] = a[np - 1];
    }
    if (!bad && nq)
        svg_polyline(&w, (const double (*)[2])q, nq);
    if (!bad && !o.failed)
        rbs_buf_append(out, o.data ? (const void *)o.data : (const void *)"", o.len);
    else
        svg_round_numbers(out, v, n);
    rbs_buf_release(&o);
    free(q);
    free(w.seg);
}

/* The attribute name ending right before p[0] == '=' (p at '='), whole-word match. */
static int attr_is(const char *start, const char *p, const char *name)
{
    const size_t n = strlen(name);
    return (size_t)(p - start) >= n + 1 && !strncmp(p - n, name, n) && p[-(long)n - 1] == ' ';
}

/* The attribute value [v, ve) is "name<digits>" or "#name<digits>" (nothing else). */
static int global_id(const char *v, const char *ve, const char *name)
{
    const size_t k = strlen(name);
    v += *v == '#';
    if ((size_t)(ve - v) <= k || strncmp(v, name, k))
        return 0;
    for (v += k; v < ve; v++)
        if (*v < '0' || *v > '9')
            return 0;
    return 1;
}

/* The attribute value [v, ve) is cairo's glyph id "glyph<digits>-<digits>" (or a reference "#glyph...");
 * no other id of cairo's SVG starts with "g" followed by a digit. */
static int glyph_id(const char *v, const char *ve)
{
    v += *v == '#';
    if (ve - v < 8 || strncmp(v, "glyph", 5))
        return 0;
    const char *p = v + 5;
    int d1 = 0, dash = 0, d2 = 0;
    for (; p < ve; p++) {
        if (*p >= '0' && *p <= '9')
            dash ? d2++ : d1++;
        else if (*p == '-' && !dash && d1)
            dash = 1;
        else
            return 0;
    }
    return d1 && d2;
}

/* The first occurrence of the NUL-terminated s in [p, end), or NULL. */
static const char *find_str(const char *p, const char *end, const char *s)
{
    const size_t k = strlen(s);
    for (; p && (size_t)(end - p) >= k; p++) {
        p = memchr(p, s[0], (size_t)(end - p) - k + 1);
        if (!p)
            return NULL;
        if (!memcmp(p, s, k))
            return p;
    }
    return NULL;
}

/* ---- SVG tightening (issue 23, second pass over the compacted text) ----
 * Three rewrites of the markup around cairo's elements, each rendering exactly what it replaces:
 *  - a glyph "<symbol overflow="visible" id="g0-1"><path class=... d=.../></symbol>" becomes the path itself,
 *    "<path id="g0-1" class=... d=.../>" (a <use> may reference any graphics element, SVG 1.1 §5.6; a symbol
 *    without viewBox, width and height 100 %, overflow visible, adds no transform and no clip);
 *  - a text run "<g class="sK"> <use xlink:href=.. x=X y=Y/> ... </g>" whose glyphs share one y becomes
 *    "<g class="sK" transform="translate(0 Y)"><use xlink:href=.. x=X/>...</g>" (a use's x, y are a
 *    translate(x, y) appended to its transform, §5.6: translate(0, Y) translate(X, 0) = translate(X, Y));
 *  - three or more consecutive sibling paths "<path class="sK" d=.../>" of one class outside <defs> become
 *    "<g class="sK"><path d=.../>...</g>": every property of the sheet's rules (fill*, stroke*) is
 *    inherited (SVG 1.1 Appendix N), so each path gets what its class gave it; each is still painted on its
 *    own (overlaps blend as before). Anything of another form is copied unchanged. */

/* [p, end) starts with the NUL-terminated s */
static int starts(const char *p, const char *end, const char *s)
{
    const size_t k = strlen(s);
    return (size_t)(end - p) >= k && !memcmp(p, s, k);
}

static const char *skip_ws(const char *p, const char *end)
{
    while (p < end && (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r'))
        p++;
    return p;
}

/* A self-closing "<path class="sK" d="..."/>" at p (nothing else in the tag): its end (after "/>") and
 * the class value [*c0, *c1) and the d value [*d0, *d1); NULL when p is not one. */
static const char *plain_path(const char *p, const char *end, const char **c0, const char **c1, const char **d0,
                              const char **d1)
{
    if (!starts(p, end, "<path class=\""))
        return NULL;
    *c0 = p + 13;
    *c1 = memchr(*c0, '"', (size_t)(end - *c0));
    if (!*c1 || !starts(*c1, end, "\" d=\""))
        return NULL;
    *d0 = *c1 + 5;
    *d1 = memchr(*d0, '"', (size_t)(end - *d0));
    if (!*d1 || !starts(*d1, end, "\"/>"))
        return NULL;
    return *d1 + 3;
}

/* "<symbol overflow="visible" id="ID">" ws "<path ATTRS/>" ws "</symbol>" at p -> "<path id="ID" ATTRS/>";
 * returns the end of the symbol, or NULL (nothing written) when p is not of that form. */
static const char *tighten_symbol(rbs_buf *o, const char *p, const char *end)
{
    static const char OPEN[] = "<symbol overflow=\"visible\" id=\"";
    if (!starts(p, end, OPEN))
        return NULL;
    const char *id0 = p + sizeof OPEN - 1, *id1 = memchr(id0, '"', (size_t)(end - id0));
    if (!id1 || !starts(id1, end, "\">"))
        return NULL;
    const char *q = skip_ws(id1 + 2, end);
    if (!starts(q, end, "<path "))
        return NULL;
    const char *pe = memchr(q, '>', (size_t)(end - q));
    if (!pe || pe[-1] != '/' || memchr(q + 1, '<', (size_t)(pe - q - 1)))
        return NULL;
    const char *r = skip_ws(pe + 1, end);
    if (!starts(r, end, "</symbol>"))
        return NULL;
    rbs_buf_append(o, "<path id=\"", 10);
    rbs_buf_append(o, id0, (size_t)(id1 - id0));
    rbs_buf_append(o, "\" ", 2);
    rbs_buf_append(o, q + 6, (size_t)(pe + 1 - (q + 6)));
    return r + 9;
}

/* "<g class="sK">" (ws "<use xlink:href="H" x="X" y="Y"/>")+ ws "</g>" with one Y at p -> the group with
 * transform="translate(0 Y)" and uses without y; returns its end, or NULL (nothing written). */
static const char *tighten_text(rbs_buf *o, const char *p, const char *end)
{
    if (!starts(p, end, "<g class=\""))
        return NULL;
    const char *ge = memchr(p + 10, '"', (size_t)(end - p - 10));
    if (!ge || !starts(ge, end, "\">"))
        return NULL;
    const char *y0 = NULL, *y1 = NULL, *q = ge + 2;
    int nu = 0;
    for (;;) { /* check the whole group first */
        q = skip_ws(q, end);
        if (starts(q, end, "</g>"))
            break;
        if (!starts(q, end, "<use xlink:href=\""))
            return NULL;
        const char *h1 = memchr(q + 17, '"', (size_t)(end - q - 17));
        if (!h1 || !starts(h1, end, "\" x=\""))
            return NULL;
        const char *x1 = memchr(h1 + 5, '"', (size_t)(end - h1 - 5));
        if (!x1 || !starts(x1, end, "\" y=\""))
            return NULL;
        const char *a = x1 + 5, *b = memchr(a, '"', (size_t)(end - a));
        if (!b || !starts(b, end, "\"/>") || b == a)
            return NULL;
        if (y0 && !(b - a == y1 - y0 && !memcmp(a, y0, (size_t)(b - a))))
            return NULL;
        y0 = a, y1 = b;
        nu++;
        q = b + 3;
    }
    if (nu == 0)
        return NULL;
    rbs_buf_append(o, p, (size_t)(ge + 1 - p));
    rbs_buf_append(o, " transform=\"translate(0 ", 24);
    rbs_buf_append(o, y0, (size_t)(y1 - y0));
    rbs_buf_append(o, ")\">", 3);
    q = ge + 2;
    for (;;) {
        q = skip_ws(q, end);
        if (starts(q, end, "</g>"))
            break;
        const char *x1 = find_str(q + 17, end, "\" y=\""); /* the form was checked above */
        rbs_buf_append(o, q, (size_t)(x1 + 1 - q));
        rbs_buf_append(o, "/>", 2);
        q = memchr(x1 + 5, '"', (size_t)(end - x1 - 5)) + 3;
    }
    rbs_buf_append(o, "</g>", 4);
    return q + 4;
}

/* The compacted SVG in[0..n) tightened into o (see above). */
static void svg_tighten(rbs_buf *o, const char *in, size_t n)
{
    const char *p = in, *end = in + n;
    int body = 0, clip = 0; /* after </defs>; inside a <clipPath> (whose children may not be groups) */
    while (p < end) {
        const char *q = memchr(p, '<', (size_t)(end - p));
        if (!q) {
            rbs_buf_append(o, p, (size_t)(end - p));
            break;
        }
        rbs_buf_append(o, p, (size_t)(q - p));
        p = q;
        const char *e;
        if ((e = tighten_symbol(o, p, end)) != NULL || (body && (e = tighten_text(o, p, end)) != NULL)) {
            p = e;
            continue;
        }
        const char *c0, *c1, *d0, *d1;
        if (body && !clip && (e = plain_path(p, end, &c0, &c1, &d0, &d1)) != NULL) {
            /* the run of sibling paths of this class, separated by white space only */
            const char *r = e, *last = e;
            int k = 1;
            for (;;) {
                const char *s = skip_ws(r, end), *a0, *a1, *b0, *b1;
                const char *f = plain_path(s, end, &a0, &a1, &b0, &b1);
                if (!f || a1 - a0 != c1 - c0 || memcmp(a0, c0, (size_t)(c1 - c0)))
                    break;
                k++;
                r = last = f;
            }
            if (k < 3) {
                rbs_buf_append(o, p, (size_t)(e - p));
                p = e;
                continue;
            }
            rbs_buf_append(o, "<g class=\"", 10);
            rbs_buf_append(o, c0, (size_t)(c1 - c0));
            rbs_buf_append(o, "\">\n", 3);
            for (const char *s = p; s < last;) {
                s = skip_ws(s, end);
                const char *a0, *a1, *b0, *b1, *f = plain_path(s, end, &a0, &a1, &b0, &b1);
                rbs_buf_append(o, "<path d=\"", 9);
                rbs_buf_append(o, b0, (size_t)(b1 + 3 - b0));
                rbs_buf_append(o, "\n", 1);
                s = f;
            }
            rbs_buf_append(o, "</g>", 4);
            p = last;
            continue;
        }
        if (starts(p, end, "</defs>"))
            body = 1;
        else if (starts(p, end, "<clipPath"))
            clip = 1;
        else if (starts(p, end, "</clipPath>"))
            clip = 0;
        const char *gt = memchr(p, '>', (size_t)(end - p));
        e = gt ? gt + 1 : end;
        rbs_buf_append(o, p, (size_t)(e - p));
        p = e;
    }
}

int rbs_export_svg_compact(const char *in, size_t n, char **out, size_t *out_len, rbs_error *err)
{
    *out = NULL;
    *out_len = 0;
    /* the distinct style strings, in order of appearance */
    size_t ns = 0, cap = 0;
    const char **sv = NULL;
    size_t *sl = NULL;
    rbs_buf o = {0}, sheet = {0};
    int st = RBS_OK;
    for (const char *p = in; (p = find_str(p, in + n, " style=\"")) != NULL;) {
        const char *v = p + 8, *e = memchr(v, '"', n - (size_t)(v - in));
        if (!e)
            break;
        size_t k = 0;
        while (k < ns && !(sl[k] == (size_t)(e - v) && !memcmp(sv[k], v, sl[k])))
            k++;
        if (k == ns) {
            if (ns == cap) {
                cap = cap ? 2 * cap : 64;
                const char **a = realloc(sv, cap * sizeof *a);
                size_t *b = a ? realloc(sl, cap * sizeof *b) : NULL;
                if (a)
                    sv = a;
                if (!a || !b) {
                    st = rbs_error_set(err, RBS_ENOMEM, "SVG: out of memory");
                    goto done;
                }
                sl = b;
            }
            sv[ns] = v;
            sl[ns++] = (size_t)(e - v);
        }
        p = e;
    }
    rbs_buf_printf(&sheet, "<style type=\"text/css\"><![CDATA[\n");
    for (size_t k = 0; k < ns; k++) {
        rbs_buf_printf(&sheet, ".s%zu{", k);
        rbs_buf_append(&sheet, sv[k], sl[k]);
        rbs_buf_printf(&sheet, "}\n");
    }
    rbs_buf_printf(&sheet, "]]></style>\n");
    const char *p = in, *end = in + n;
    int sheet_done = 0;
    long surf[2][256];
    size_t nsurf[2] = {0, 0};
    while (p < end) {
        const char *q = memchr(p, '<', (size_t)(end - p));
        if (!q) {
            rbs_buf_append(&o, p, (size_t)(end - p));
            break;
        }
        rbs_buf_append(&o, p, (size_t)(q - p));
        const char *gt = memchr(q, '>', (size_t)(end - q));
        if (!gt)
            gt = end - 1;
        const char *tag_end = gt + 1;
        /* attributes of this tag: style -> class, d / x / y values rounded */
        const char *a = q;
        int plain = 0; /* the tag's style (before its d) is a plain stroke */
        while (a < tag_end) {
            const char *eq = memchr(a, '=', (size_t)(tag_end - a));
            if (!eq || eq + 1 >= tag_end || eq[1] != '"') {
                rbs_buf_append(&o, a, (size_t)(tag_end - a));
                break;
            }
            const char *v = eq + 2, *ve = memchr(v, '"', (size_t)(end - v));
            if (!ve) {
                rbs_buf_append(&o, a, (size_t)(end - a));
                a = end;
                break;
            }
            if (attr_is(q, eq, "style")) {
                size_t k = 0;
                while (k < ns && !(sl[k] == (size_t)(ve - v) && !memcmp(sv[k], v, sl[k])))
                    k++;
                /* a plain stroke: no fill, no dashes (the d after it may leave out repeated segments) */
                plain = find_str(v, ve, "fill:none") && !find_str(v, ve, "stroke-dasharray");
                rbs_buf_append(&o, a, (size_t)(eq - 5 - a));
                rbs_buf_printf(&o, "class=\"s%zu\"", k);
            } else if (attr_is(q, eq, "d")) {
                rbs_buf_append(&o, a, (size_t)(v - a));
                svg_path_data(&o, v, (size_t)(ve - v), plain);
                rbs_buf_append(&o, "\"", 1);
            } else if (starts(q, end, "<use") && (attr_is(q, eq, "x") || attr_is(q, eq, "y"))) {
                rbs_buf_append(&o, a, (size_t)(v - a));
                char *e2 = NULL;
                const double xv = strtod(v, &e2);
                if (e2 == ve && isfinite(xv)) /* one number: its shortest form on the grid */
                    svg_hnum(&o, svg_h(xv), 1);
                else
                    svg_round_numbers(&o, v, (size_t)(ve - v));
                rbs_buf_append(&o, "\"", 1);
            } else if ((attr_is(q, eq, "id") || attr_is(q, eq, "xlink:href")) && glyph_id(v, ve)) {
                /* cairo's glyph ids "glyph<font>-<glyph>" as "g<font>-<glyph>" (every <use> names one) */
                rbs_buf_append(&o, a, (size_t)(v - a));
                if (*v == '#')
                    rbs_buf_append(&o, "#", 1);
                rbs_buf_append(&o, "g", 1);
                const char *g = v + (*v == '#') + 5;
                rbs_buf_append(&o, g, (size_t)(ve + 1 - g));
            } else if ((attr_is(q, eq, "id") || attr_is(q, eq, "xlink:href")) &&
                       (global_id(v, ve, "surface") || global_id(v, ve, "image"))) {
                /* cairo numbers its surfaces and images per process: "surface15" depends on how many
                 * figures were drawn before (and on which thread); renumbered per file in order of
                 * appearance */
                const int im = global_id(v, ve, "image");
                const char *nm = im ? "image" : "surface";
                const long id = strtol(v + (*v == '#') + strlen(nm), NULL, 10);
                long *tab = surf[im];
                size_t *nt = &nsurf[im], k = 0;
                while (k < *nt && tab[k] != id)
                    k++;
                if (k == *nt && *nt < sizeof surf[0] / sizeof surf[0][0])
                    tab[(*nt)++] = id;
                rbs_buf_append(&o, a, (size_t)(v - a));
                rbs_buf_printf(&o, "%s%s%zu\"", *v == '#' ? "#" : "", nm, k + 1);
            } else {
                rbs_buf_append(&o, a, (size_t)(ve + 1 - a));
            }
            a = ve + 1;
            if (a > gt) { /* a '>' inside a value: the tag ends after it */
                gt = memchr(a, '>', (size_t)(end - a));
                tag_end = gt ? gt + 1 : end;
            }
        }
        if (!sheet_done && starts(q, end, "<svg")) {
            rbs_buf_append(&o, "\n", 1);
            rbs_buf_append(&o, sheet.data ? (const void *)sheet.data : (const void *)"", sheet.len);
            sheet_done = 1;
        }
        p = tag_end;
    }
    if (o.failed || sheet.failed)
        st = rbs_error_set(err, RBS_ENOMEM, "SVG: out of memory");
    if (st == RBS_OK && !sheet_done)
        st = rbs_error_set(err, RBS_ELIB, "SVG: no <svg> element in cairo's output");
    if (st == RBS_OK) {
        rbs_buf t = {0};
        svg_tighten(&t, o.data ? (const char *)o.data : "", o.len);
        rbs_buf_release(&o);
        o = t;
        if (o.failed)
            st = rbs_error_set(err, RBS_ENOMEM, "SVG: out of memory");
    }
    if (st == RBS_OK) {
        *out = rbs_buf_take(&o, out_len);
        if (!*out)
            st = rbs_error_set(err, RBS_ENOMEM, "SVG: out of memory");
    }
done:
    free(sv);
    free(sl);
    rbs_buf_release(&o);
    rbs_buf_release(&sheet);
    return st;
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
    unsigned char *pixels = NULL; /* the PNG's pixels (the image surface's data) */
    if (fmt == RBS_EXPORT_PDF) {
        s = cairo_pdf_surface_create_for_stream(mem_write, &mb, wpt, hpt);
        if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
            /* the creation date of the design review's (SOURCE_DATE_EPOCH when set, else now): cairo writes
             * the clock's otherwise, so two exports of one results.json differed. cairo 1.16 writes a set
             * date without PDF's optional "D:" prefix; pdfinfo and poppler read it. */
            const time_t t = rbs_pdfdoc_epoch();
            struct tm tm;
            char iso[32];
            gmtime_r(&t, &tm);
            strftime(iso, sizeof iso, "%Y-%m-%dT%H:%M:%SZ", &tm);
            cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, iso);
        }
    } else if (fmt == RBS_EXPORT_SVG) {
        s = cairo_svg_surface_create_for_stream(mem_write, &mb, wpt, hpt);
        if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS)
            cairo_svg_surface_restrict_to_version(s, CAIRO_SVG_VERSION_1_1);
    } else {
        scale = dpi / 72.0;
        long pw = lround(width_mm / 25.4 * dpi), ph = lround(hpt * scale);
        if (pw < 1 || ph < 1 || pw > 30000 || ph > 30000)
            return rbs_error_set(err, RBS_EINVAL, "export: %ld x %ld pixels out of range", pw, ph);
        /* issue 23: drawn on opaque RGB24 pixels that start white (a memset instead of cairo's zeroed ARGB32
         * surface painted white; the same pixels, and no opacity scan of every pixel before encoding) */
        const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, (int)pw);
        pixels = stride > 0 ? malloc((size_t)stride * (size_t)ph) : NULL;
        if (!pixels)
            return rbs_error_set(err, RBS_ENOMEM, "%s: out of memory for %ld x %ld pixels", f->id, pw, ph);
        memset(pixels, 0xff, (size_t)stride * (size_t)ph);
        s = cairo_image_surface_create_for_data(pixels, CAIRO_FORMAT_RGB24, (int)pw, (int)ph, stride);
    }
    int st = surface_status(s, f->id, err);
    cairo_t *cr = NULL;
    if (st == RBS_OK) {
        cr = cairo_create(s); /* PNG: white under the figure, also in the last pixel column and row the
        rounded pixel size adds (issue 23: they were left partly transparent) */
        cairo_scale(cr, scale, scale);
        st = draw_on_cairo(cr, r, f, wpt, hpt, err);
        cairo_destroy(cr);
    }
    if (st == RBS_OK && fmt == RBS_EXPORT_PNG) {
        unsigned char *row = malloc(4 * (size_t)cairo_image_surface_get_width(s));
        st = row ? png_encode(s, &mb, row, err) : rbs_error_set(err, RBS_ENOMEM, "%s: out of memory", f->id);
        free(row);
        if (st != RBS_OK)
            rbs_error_prefix(err, st, "%s", f->id);
    }
    cairo_surface_finish(s);
    if (st == RBS_OK)
        st = surface_status(s, f->id, err);
    cairo_surface_destroy(s);
    free(pixels);
    if (st == RBS_OK && mb.failed)
        st = rbs_error_set(err, RBS_ENOMEM, "%s: out of memory", f->id);
    if (st == RBS_OK && fmt == RBS_EXPORT_PNG)
        st = rbs_export_png_set_dpi(&mb.data, &mb.len, dpi, err);
    if (st == RBS_OK && fmt == RBS_EXPORT_SVG) {
        char *c = NULL;
        size_t cl = 0;
        st = rbs_export_svg_compact((const char *)mb.data, mb.len, &c, &cl, err);
        if (st == RBS_OK) {
            rbs_buf_release(&mb);
            mb.data = (unsigned char *)c;
            mb.len = cl;
        }
    }
    if (st == RBS_OK)
        st = rbs_results_write_atomic(path, mb.data, mb.len, err);
    rbs_buf_release(&mb);
    return st;
}
