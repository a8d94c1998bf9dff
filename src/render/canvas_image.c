/* canvas_image.c — gradients, image layers and coverage masks of the canvas (include/rbs/canvas.h), for
 * its three back-ends: cairo forwards them, the recording and libharu back-ends record image operations.
 *
 * Method. Gradients: a 256 x 1 RGB image strip clipped to the path. Image layers: cairo ARGB32
 * un-premultiplied to RGB (+ a DeviceGray soft mask unless opaque); coverage masks: a 1 x 1 RGB image of the
 * colour with the mask as its soft mask (PDF 1.7 §11.6.5.3: a soft mask need not have its image's size).
 * The image operation holds its pixels; the replay (canvas_hpdf.c) makes the image objects.
 *
 * References: PDF 1.7 (ISO 32000-1) §8.9 (images), §11.6.5.3 (soft-mask images); cairo reference manual. */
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
/* gradients and images                                                                             */

/* An image operation: the RGB plane px (rw x rh, owned from here on) with, when al, a soft mask of iw x ih
 * (the second plane of px), drawn on the unit square mapped by the user-space matrix u (unit square ->
 * user), PDF style. Frees px when the operation cannot be recorded. */
static void draw_unit_image(rbs_canvas *c, unsigned char *px, int rw, int rh, int al, int iw, int ih,
                            const cairo_matrix_t *u)
{
    rop *o = rbs_cv_op(c, R_IMAGE);
    if (!o) {
        free(px);
        return;
    }
    cairo_matrix_t m;
    cairo_matrix_multiply(&m, u, &rbs_cv_state(c)->m);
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
        rbs_cv_fail(c, RBS_ELIB, "gradient without colour stops");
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
        rbs_cv_fail(c, RBS_ENOMEM, "out of memory (gradient)");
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
    cairo_matrix_t inv = rbs_cv_state(c)->m;
    cairo_matrix_invert(&inv);
    double L = 0;
    for (size_t i = 0; i < c->np; i++)
        for (int k = 0; k < (c->path[i].op == OP_CURVE ? 3 : c->path[i].op == OP_CLOSE ? 0 : 1); k++) {
            double x = c->path[i].p[2 * k], y = c->path[i].p[2 * k + 1];
            cairo_matrix_transform_point(&inv, &x, &y);
            L = fmax(L, hypot(x - x0, y - y0));
        }
    double nx = -uy / len * 2 * (L + 1), ny = ux / len * 2 * (L + 1);
    rbs_cv_op(c, R_GSAVE);
    rbs_cv_emit_path(c, 1.0);
    rbs_cv_op(c, R_CLIP);
    /* pad: the end colours beyond the ends, as two long bands */
    pstate *s = rbs_cv_state(c);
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
        rbs_cv_emit_colour(c, 0, 1);
        rbs_cv_emit_path(c, 1.0);
        rbs_cv_op(c, R_FILL);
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
    rbs_cv_op(c, R_GRESTORE);
    rbs_canvas_new_path(c);
}

/* The planes of a raster layer in one block: RGB rw x rh, then alpha iw x ih; NULL (status set) when out
 * of memory. */
static unsigned char *layer_alloc(rbs_canvas *c, int rw, int rh, int iw, int ih, const char *oom)
{
    unsigned char *px = malloc(3 * (size_t)rw * (size_t)rh + (size_t)iw * (size_t)ih);
    if (!px)
        rbs_cv_fail(c, RBS_ENOMEM, oom);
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
        rbs_cv_fail(c, RBS_ELIB, "image layer: bad size or stride");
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
        rbs_cv_fail(c, RBS_ELIB, "mask layer: bad size or stride");
        return;
    }
    if (c->kind == BK_CAIRO) {
        cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_A8, iw, ih);
        if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(img);
            rbs_cv_fail(c, RBS_ENOMEM, "out of memory (mask layer)");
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
    const pstate *s = rbs_cv_state(c);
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

