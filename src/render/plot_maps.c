/* plot_maps.c — colour maps of the plotting layer (rbs/plot.h): viridis, heat maps, contour lines and the
 * colour bar.
 *
 * Method
 *   - Heat maps: an ARGB image of the grid as an image layer (nearest for spectra cells; smooth surfaces
 *     interpolated bilinearly by cairo to RBS_PLOT_SMOOTH_PX pixels per point first); contour lines by marching squares with the saddle cells
 *     resolved by the cell-centre average.
 *
 * References: matplotlib's viridis (van der Walt & Smith, 2015); W. Lorensen, H. Cline, marching cubes
 * (1987) in its 2-D form. */
#include "rbs/plot.h"

#include <math.h>
#include <pango/pangocairo.h>
#include <pixman.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_priv.h"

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
    rbs_pl_set_rgb(cv, color, 0.85);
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
void rbs_pl_thin_ticks(rbs_canvas *cv, rbs_axis *a, size_t maxt, double p0, double scale, double extent, double gap)
{
    for (;;) {
        rbs_pl_axis_ticks(a, maxt);
        int overlap = 0;
        double prev = 0, prev_half = 0;
        for (size_t i = 0; i < a->nticks; i++) {
            double half = extent / 2;
            if (!(extent > 0)) {
                double tw, th;
                rbs_plot_text_size(cv, a->tick_text[i], RBS_PLOT_TICK_PT, &tw, &th, NULL);
                half = tw / 2;
            }
            double c = p0 + rbs_pl_axis_frac(a, a->ticks[i]) * scale;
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
    rbs_pl_set_rgb(cv, rbs_pl_ink, 1.0);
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
    rbs_pl_thin_ticks(cv, &a, maxt, by + bh, -bh, dh, GAP_Y);
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, RBS_PLOT_AXIS_LW);
    rbs_pl_set_rgb(cv, rbs_pl_ink, 1.0);
    for (size_t i = 0; i < a.nticks; i++) {
        double Y = by + bh - rbs_pl_axis_frac(&a, a.ticks[i]) * bh;
        rbs_canvas_move_to(cv, x + barw, Y);
        rbs_canvas_line_to(cv, x + barw + 2, Y);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    for (size_t i = 0; i < a.nticks; i++) {
        double Y = by + bh - rbs_pl_axis_frac(&a, a.ticks[i]) * bh;
        rbs_box b;
        if ((st = rbs_plot_text(cv, x + barw + 3, Y, a.tick_text[i], RBS_PLOT_TICK_PT, 0, 0.5, 0, rbs_pl_ink, &b, err)))
            return st;
        tw = fmax(tw, b.w);
    }
    char lab[256];
    rbs_pl_axis_label_text(&a, lab, sizeof lab);
    if (label && *label) {
        char full[320];
        snprintf(full, sizeof full, "%s%s", label, lab);
        if ((st = rbs_plot_text(cv, x + barw + 3 + tw + PAD, by + bh / 2, full, RBS_PLOT_LABEL_PT, 0.5, 0,
                                M_PI / 2, rbs_pl_ink, NULL, err)))
            return st;
    }
    return rbs_plot_check(cv, "colour bar", err);
}

