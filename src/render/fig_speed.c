/* fig_speed.c — the characteristic-speed panels (paper Figs 14-16; rbs/fig_speed.h): time histories of
 * y1 and y2, and for disk and journal the orbit, phase portrait, Poincaré map and amplitude spectrum.
 *
 * Method: orbits use equal axes, the whole clearance circle when the orbit is large enough to read at
 * that scale, else a zoomed window around orbit and static equilibrium, marked "zoomed" in the panel
 * (the circle is then outside the window; on the operating orbits an inset in a free corner shows the clearance
 * circle, the orbit to its scale and the window); the direction of precession is the sign of the orbit's area
 * about its mean (forward = the sense of rotation, +X to +Y). Time histories of periodic motion show
 * only the last rbs_fig_speed_history_revs revolutions (5 for period-1), so the waveform can be read.
 * Panel titles that do not fit their panel fall back to a short form ("(i) Poincaré y2"); the
 * classification label of a Poincaré map goes into a band above its points (the ordinate is extended for it).
 * Four columns at page width; in a journal column two (disk left, journal right) with a row per kind,
 * about 1.6 times as high as wide. The orbits where the pump runs (issue 23) lay every panel of both methods'
 * figures out first and draw them all at one plot size (the narrowest square, as tall as the lowest room allows,
 * the window's ordinate extended at one scale), titled on one line from the cell's left edge ("(c) LM 600").
 * References: the paper Figs 14-16; doc/method.md §6.1 (orbit conventions). */
#include "rbs/fig_speed.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/sim.h"
#include "rbs/sweep.h"
#include "rbs/plot.h"

void rbs_fig_speed_history_role(const rbs_results *r, int method, size_t hist, char *buf, size_t len)
{
    const rbs_method_result *m = rbs_figkit_method(r, method);
    buf[0] = '\0';
    if (!m || hist >= m->n_hist)
        return;
    double s = m->hist[hist].speed;
    char out[256] = "";
    for (size_t i = 0; i < r->n_report_speeds; i++) {
        size_t k = rbs_figkit_nearest_speed(m, r->report_speeds[i]);
        if (m->n_speeds && fabs(m->speeds[k].speed - s) < 1e-9) {
            char sp[32];
            rbs_figkit_fmt_speed(sp, sizeof sp, r->report_speeds[i]);
            if (fabs(r->report_speeds[i] - s) < 1e-9)
                snprintf(out, sizeof out, "report speed");
            else
                snprintf(out, sizeof out, "report speed %s (nearest swept)", sp);
            break;
        }
    }
    for (int e = 0; e < RBS_NEVENTS; e++) {
        double v = m->events[e].value;
        if (!isfinite(v) || !m->n_speeds)
            continue;
        size_t k = rbs_figkit_nearest_speed(m, v);
        if (fabs(m->speeds[k].speed - s) < 1e-9) {
            static const char *const NAMES[RBS_NEVENTS] = {"first critical speed", "bifurcation point",
                                                     "oil-film instability", "linear stability threshold"};
            char sp[32], add[128];
            rbs_figkit_fmt_speed(sp, sizeof sp, v);
            snprintf(add, sizeof add, "%s%s at %s rad/s", out[0] ? "; " : "", NAMES[e], sp);
            strncat(out, add, sizeof out - strlen(out) - 1);
        }
    }
    snprintf(buf, len, "%s", out[0] ? out : "stored history");
}

/* panel layout of the speed figure: columns at width w */
static int speed_cols(double w)
{
    return w >= RBS_FIGURE_NARROW_PT ? 4 : 2;
}

/* Journal column (two columns: disk left, journal right): one row per kind — time history, orbit, phase
 * portrait, Poincaré map, spectrum — each this many cell widths high (the orbit nearly square, the
 * others wider than high), so the figure stays a column figure (about 1.6 × its width). */
static const double COL_ROW[5] = {0.68, 0.85, 0.60, 0.66, 0.55};

static double speed_height(double w)
{
    int cols = speed_cols(w);
    double cell = w / cols;
    if (cols == 4)
        return 0.30 * w + 2 * cell * 0.95;
    double t = 0;
    for (int i = 0; i < 5; i++)
        t += COL_ROW[i] * cell;
    return t;
}

/* Range [a, b] × [c, d] of the points (xs[i·stride], ys[i·stride]) with both coordinates finite (a > b
 * when there are none). */
static void finite_box(const double *xs, const double *ys, size_t n, size_t stride, double *a, double *b, double *c,
                       double *d)
{
    *a = *c = INFINITY;
    *b = *d = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double X = xs[i * stride], Y = ys[i * stride];
        if (!isfinite(X) || !isfinite(Y))
            continue;
        *a = fmin(*a, X);
        *b = fmax(*b, X);
        *c = fmin(*c, Y);
        *d = fmax(*d, Y);
    }
}

/* Equal-aspect range: the whole clearance circle when the orbit is large enough to read at that scale,
 * else a window around the orbit and the static equilibrium (the circle then shows where it crosses). */
static void orbit_range(const double *xs, const double *ys, size_t n, size_t stride, const double *eq, double room,
                        double *xlo, double *xhi, double *ylo, double *yhi, int *full)
{
    double a, b, c, d;
    finite_box(xs, ys, n, stride, &a, &b, &c, &d);
    double span = fmax(b - a, d - c);
    if (!isfinite(span) || span > 0.5) {
        *full = 1;
        *xlo = *ylo = -1.1;
        *xhi = *yhi = 1.1;
        return;
    }
    *full = 0;
    if (eq && isfinite(eq[0]) && isfinite(eq[1])) {
        a = fmin(a, eq[0]);
        b = fmax(b, eq[0]);
        c = fmin(c, eq[1]);
        d = fmax(d, eq[1]);
    }
    double cx = 0.5 * (a + b), cy = 0.5 * (c + d), half = 0.5 * fmax(b - a, d - c) * room;
    if (!(half > 0.005))
        half = 0.005;
    *xlo = cx - half;
    *xhi = cx + half;
    *ylo = cy - half;
    *yhi = cy + half;
}

/* After layout: when the title does not fit between the plot's left edge and the region's right edge,
 * use the short form (and lay out again). */
static int fit_title(rbs_axes *ax, const char *short_title, rbs_error *err)
{
    double tw, th;
    RBS_FIGKIT_TRY(rbs_plot_text_size(ax->cv, ax->title, RBS_PLOT_TITLE_PT, &tw, &th, err));
    if (!short_title || tw <= ax->outer.x + ax->outer.w - 3 - ax->plot.x)
        return RBS_OK;
    snprintf(ax->title, sizeof ax->title, "%s", short_title);
    return rbs_plot_axes_layout(ax, err); /* again, for the short title's height */
}

/* A sub-panel's axes in bx over [x0, x1] × [y0, y1] (equal: one data unit the same length on both axes),
 * laid out with its title (the short form when the full one does not fit); pw > 0: the plot region at most
 * pw × ph pt (rbs_axes.plot_max_w, _h) and the title from the region's left edge. No drawing. */
static int panel_layout(rbs_axes *ax, rbs_canvas *cv, rbs_box bx, const double lim[4], int equal, const char *xlabel,
                        const char *ylabel, const char *title, const char *short_title, double pw, double ph,
                        rbs_error *err)
{
    for (int attempt = 0;; attempt++) {
        rbs_plot_axes_init(ax, cv, bx.x, bx.y, bx.w, bx.h);
        ax->equal_aspect = equal;
        ax->plot_max_w = pw;
        ax->plot_max_h = ph;
        ax->title_left = pw > 0;
        rbs_plot_axes_range(ax, lim[0], lim[1], lim[2], lim[3]);
        rbs_plot_axes_labels(ax, xlabel, ylabel, attempt ? short_title : title);
        const int st = rbs_plot_axes_layout(ax, err);
        if (st == RBS_OK)
            break;
        /* A narrow cell whose long title, wrapped, leaves the plot no room: laid out once more with the short
         * title. The fonts' measures differ by canvas (the export's pango against the report's libharu), so
         * a cell the report fits can fail in `figures` (five operating speeds at 170 mm). */
        if (attempt || st != RBS_EINVAL || !short_title || !short_title[0] || !strcmp(short_title, title))
            return st;
        rbs_error_clear(err);
    }
    return fit_title(ax, short_title, err);
}

/* panel_layout at the room's size, then the grid. */
static int panel_axes(rbs_axes *ax, rbs_canvas *cv, rbs_box bx, const double lim[4], int equal, const char *xlabel,
                      const char *ylabel, const char *title, const char *short_title, rbs_error *err)
{
    RBS_FIGKIT_TRY(panel_layout(ax, cv, bx, lim, equal, xlabel, ylabel, title, short_title, 0, 0, err));
    rbs_plot_axes_grid(ax);
    return RBS_OK;
}

int rbs_fig_speed_inset_place(double px0, double py0, double pw, double ph, const double *px, const double *py, size_t n,
                              double *x0, double *y0, double *s)
{
    const double m = 2.0;
    double side = 0.36 * fmin(pw, ph);
    for (int tries = 0; tries < 5; tries++, side *= 0.88) {
        if (side < 14)
            return 0;
        const double xa = px0 + pw - side - 1.5;
        for (int k = 1; k <= 2; k++) {
            const double ya = k == 1 ? py0 + 1.5 : py0 + ph - side - 1.5;
            size_t c = 0;
            for (size_t i = 0; i < n && !c; i++)
                c += isfinite(px[i]) && isfinite(py[i]) && px[i] >= xa - m && px[i] <= xa + side + m &&
                     py[i] >= ya - m && py[i] <= ya + side + m;
            if (!c) {
                *x0 = xa;
                *y0 = ya;
                *s = side;
                return k;
            }
        }
    }
    return 0;
}

/* 1 when no point (px, py) lies in the square (xa, ya, side) widened by margin m. */
static int square_free(const double *px, const double *py, size_t n, double xa, double ya, double side, double m)
{
    for (size_t i = 0; i < n; i++)
        if (isfinite(px[i]) && isfinite(py[i]) && px[i] >= xa - m && px[i] <= xa + side + m && py[i] >= ya - m &&
            py[i] <= ya + side + m)
            return 0;
    return 1;
}

int rbs_fig_speed_inset_place_any(double px0, double py0, double pw, double ph, const double *px, const double *py,
                                  size_t n, double top_note, double bottom_note, double *x0, double *y0, double *s)
{
    const int k = rbs_fig_speed_inset_place(px0, py0, pw, ph, px, py, n, x0, y0, s);
    if (k)
        return k; /* (a right-hand corner, as before) */
    double side = 0.36 * fmin(pw, ph);
    for (int tries = 0; tries < 10 && side >= 14; tries++, side *= 0.88) {
        for (int c = tries < 5 ? 3 : 1; c <= 4; c++) { /* smaller sizes: the right-hand corners again first */
            const double xa = c <= 2 ? px0 + pw - side - 1.5 : px0 + 1.5;
            const double ya = c == 1   ? py0 + 1.5
                              : c == 2 ? py0 + ph - side - 1.5
                              : c == 3 ? py0 + 1.5 + top_note
                                       : py0 + ph - side - 1.5 - bottom_note;
            if (ya < py0 + 1.5 - 1e-9 || ya + side > py0 + ph - 1.5 + 1e-9)
                continue;
            if (square_free(px, py, n, xa, ya, side, 2.0)) {
                *x0 = xa;
                *y0 = ya;
                *s = side;
                return c;
            }
        }
    }
    return 0;
}

/* The clearance locator of a zoomed orbit (issue 23: the clearance circle on the operating orbits): in the
 * right-hand corner (top or bottom) of the plot that no orbit point or equilibrium falls in, a square inset
 * with the clearance circle r = 1 about the bearing centre, the orbit to that scale in the method's colour and
 * the zoomed window as a black rectangle, so the share of the clearance used is seen as well as read (r_max).
 * Its place: rbs_fig_speed_inset_place_any (none free: no inset). *corner is set to 1 (top right), 2 (bottom
 * right), 3 (top left), 4 (bottom left) or 0 (none). */
static int clearance_inset(rbs_canvas *cv, const rbs_axes *ax, const double *xs, const double *ys, size_t n,
                           const double *eq, int method, int *corner, rbs_error *err)
{
    double *px = malloc((n + 1) * sizeof *px), *py = malloc((n + 1) * sizeof *py);
    if (!px || !py) {
        free(px);
        free(py);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i <= n; i++) {
        const double X = i < n ? xs[i * RBS_NPC] : eq[0], Y = i < n ? ys[i * RBS_NPC] : eq[1];
        px[i] = isfinite(X) && isfinite(Y) ? rbs_plot_px(ax, X) : NAN;
        py[i] = isfinite(X) && isfinite(Y) ? rbs_plot_py(ax, Y) : NAN;
    }
    double x0, y0, s, nw, nh;
    /* issue 23: no right-hand corner free: a left one below the precession note / above the r_max note, or a
     * smaller square (the notes' heights: one line of RBS_PLOT_TICK_PT - 1) */
    int st = rbs_plot_text_size(cv, "forward, zoomed", RBS_PLOT_TICK_PT - 1, &nw, &nh, err);
    if (st != RBS_OK) {
        free(px);
        free(py);
        return st;
    }
    *corner = rbs_fig_speed_inset_place_any(ax->plot.x, ax->plot.y, ax->plot.w, ax->plot.h, px, py, n + 1, nh + 1.5,
                                            nh + 1.5, &x0, &y0, &s);
    free(px);
    free(py);
    if (!*corner)
        return RBS_OK;
    const double cx = x0 + s / 2, cy = y0 + s / 2, R = s / 2 - 1.5;
    rbs_canvas_save(cv);
    rbs_canvas_set_rgba(cv, 1, 1, 1, 0.92);
    rbs_canvas_rectangle(cv, x0, y0, s, s);
    rbs_canvas_fill(cv);
    rbs_canvas_set_line_width(cv, 0.4);
    rbs_canvas_set_rgb(cv, 0.6, 0.6, 0.6);
    rbs_canvas_rectangle(cv, x0, y0, s, s);
    rbs_canvas_stroke(cv);
    /* the clearance circle and the bearing centre */
    rbs_canvas_set_line_width(cv, 0.6);
    rbs_canvas_set_rgb(cv, 0.3, 0.3, 0.3);
    rbs_canvas_arc(cv, cx, cy, R, 0, 2 * M_PI);
    rbs_canvas_stroke(cv);
    rbs_canvas_move_to(cv, cx - 1.5, cy);
    rbs_canvas_line_to(cv, cx + 1.5, cy);
    rbs_canvas_move_to(cv, cx, cy - 1.5);
    rbs_canvas_line_to(cv, cx, cy + 1.5);
    rbs_canvas_stroke(cv);
    /* the orbit to scale (about 400 points) */
    const rbs_rgb c = rbs_figkit_method_color(method);
    rbs_canvas_set_rgb(cv, c.r, c.g, c.b);
    rbs_canvas_set_line_width(cv, 0.5);
    const size_t step = n / 400 + 1;
    int pen = 0;
    for (size_t i = 0; i < n; i += step) {
        const double X = xs[i * RBS_NPC], Y = ys[i * RBS_NPC];
        if (!isfinite(X) || !isfinite(Y) || hypot(X, Y) > 1.05) {
            pen = 0;
            continue;
        }
        if (pen)
            rbs_canvas_line_to(cv, cx + X * R, cy - Y * R);
        else
            rbs_canvas_move_to(cv, cx + X * R, cy - Y * R);
        pen = 1;
    }
    rbs_canvas_stroke(cv);
    /* the zoomed window */
    rbs_canvas_set_rgb(cv, 0, 0, 0);
    rbs_canvas_set_line_width(cv, 0.4);
    const double wx0 = fmax(-1.05, ax->x.min), wx1 = fmin(1.05, ax->x.max);
    const double wy0 = fmax(-1.05, ax->y.min), wy1 = fmin(1.05, ax->y.max);
    if (wx1 > wx0 && wy1 > wy0) {
        rbs_canvas_rectangle(cv, cx + wx0 * R, cy - wy1 * R, fmax((wx1 - wx0) * R, 0.8), fmax((wy1 - wy0) * R, 0.8));
        rbs_canvas_stroke(cv);
    }
    rbs_canvas_restore(cv);
    return RBS_OK;
}

typedef rbs_fig_speed_size op_size;

/* The equal-aspect axes of an orbit panel in bx (disk or journal of history H), laid out (no drawing). sz: NULL,
 * or the operating figure's one plot size: at most sz->w pt wide and sz->tall × sz->w high, the window's
 * ordinate span sz->tall times its abscissa span (one scale on both axes). *full: the whole clearance circle is
 * in view; eq: the static equilibrium (NAN when unknown). */
static int orbit_axes(rbs_axes *ax, rbs_canvas *cv, rbs_box bx, const rbs_method_result *m, const rbs_history *H,
                      int journal, const char *title, const char *short_title, int rmax_note, const op_size *sz,
                      int *full, double eq[2], rbs_error *err)
{
    const double *xs = H->data + (journal ? 2 : 0), *ys = H->data + (journal ? 3 : 1);
    double xlo, xhi, ylo, yhi;
    eq[0] = eq[1] = NAN;
    size_t ks = rbs_figkit_nearest_speed(m, H->speed);
    if (m->modes && m->n_speeds) {
        eq[0] = m->modes[ks].equilibrium[journal ? 2 : 0];
        eq[1] = m->modes[ks].equilibrium[journal ? 3 : 1];
    }
    /* (the operating orbits' window leaves its corners free for the clearance inset) */
    orbit_range(xs, ys, H->n, RBS_NPC, eq, rmax_note ? 1.6 : 1.3, &xlo, &xhi, &ylo, &yhi, full);
    const double tall = sz && sz->tall > 1 ? sz->tall : 1, yc = 0.5 * (ylo + yhi), yh = 0.5 * (xhi - xlo) * tall;
    const double lim[4] = {xlo, xhi, tall > 1 ? yc - yh : ylo, tall > 1 ? yc + yh : yhi};
    return panel_layout(ax, cv, bx, lim, 1, journal ? "x<sub>2</sub> = X<sub>2</sub>/c" : "x<sub>1</sub> = X<sub>1</sub>/C",
                        journal ? "y<sub>2</sub>" : "y<sub>1</sub>", title, short_title, sz ? sz->w : 0,
                        sz ? sz->w * tall : 0, err);
}

/* rmax_note: the note also gives the orbit's largest radius from the bearing centre in clearances (how much
 * of the clearance the orbit uses, readable when the view is zoomed and the circle outside it); sz: as in
 * orbit_axes */
static int orbit_panel(rbs_canvas *cv, rbs_box bx, const rbs_results *r, const rbs_method_result *m, int method,
                       const rbs_history *H, int journal, const char *title, const char *short_title, int rmax_note,
                       const op_size *sz, rbs_error *err)
{
    const double *xs = H->data + (journal ? 2 : 0), *ys = H->data + (journal ? 3 : 1);
    double eq[2];
    int full;
    rbs_axes ax;
    RBS_FIGKIT_TRY(orbit_axes(&ax, cv, bx, m, H, journal, title, short_title, rmax_note, sz, &full, eq, err));
    rbs_plot_axes_grid(&ax);
    /* direction of precession: signed area about the mean; forward = the sense of rotation (+X to +Y) */
    double area = 0, mx = 0, my = 0;
    for (size_t i = 0; i < H->n; i++) {
        mx += xs[i * RBS_NPC];
        my += ys[i * RBS_NPC];
    }
    mx /= (double)(H->n ? H->n : 1);
    my /= (double)(H->n ? H->n : 1);
    for (size_t i = 0; i + 1 < H->n; i++)
        area += (xs[i * RBS_NPC] - mx) * (ys[(i + 1) * RBS_NPC] - my) -
                (xs[(i + 1) * RBS_NPC] - mx) * (ys[i * RBS_NPC] - my);
    rbs_plot_clip(&ax);
    /* clearance circle */
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.8);
    rbs_canvas_set_rgb(cv, 0.3, 0.3, 0.3);
    double cxp = rbs_plot_px(&ax, 0), cyp = rbs_plot_py(&ax, 0), rad = rbs_plot_px(&ax, 1) - cxp;
    rbs_canvas_arc(cv, cxp, cyp, rad, 0, 2 * M_PI);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    rbs_series_style st = rbs_figkit_method_style(method);
    st.dashed = 0; /* orbits: a single method per panel; solid keeps the path readable */
    st.line_width = 0.6;
    rbs_plot_line(&ax, xs, ys, H->n, RBS_NPC, &st);
    /* once-per-revolution marks */
    rbs_series_style kp = {RBS_FIGKIT_INK, 0, 0, RBS_MARK_DOT, 1, 2.0, 0.9};
    if (H->spr > 0)
        for (size_t i = 0; i < H->n; i += H->spr)
            rbs_plot_scatter(&ax, xs + i * RBS_NPC, ys + i * RBS_NPC, 1, 1, &kp);
    /* static equilibrium */
    size_t k = rbs_figkit_nearest_speed(m, H->speed);
    if (m->modes && m->n_speeds) {
        double ex = m->modes[k].equilibrium[journal ? 2 : 0], ey = m->modes[k].equilibrium[journal ? 3 : 1];
        if (isfinite(ex) && isfinite(ey)) {
            double px = rbs_plot_px(&ax, ex), py = rbs_plot_py(&ax, ey);
            rbs_canvas_save(cv);
            rbs_canvas_set_line_width(cv, 0.9);
            rbs_canvas_set_rgb(cv, 0.75, 0.1, 0.1);
            rbs_canvas_move_to(cv, px - 3, py);
            rbs_canvas_line_to(cv, px + 3, py);
            rbs_canvas_move_to(cv, px, py - 3);
            rbs_canvas_line_to(cv, px, py + 3);
            rbs_canvas_stroke(cv);
            rbs_canvas_restore(cv);
        }
    }
    /* direction of precession: arrow on the orbit a quarter of the record before its end */
    if (H->n > 8) {
        size_t back = H->n / 4 + H->spr / 3;
        if (back + 2 > H->n)
            back = H->n / 4;
        size_t i0 = H->n - back - 1, i1 = i0 + 1;
        double p0x = rbs_plot_px(&ax, xs[i0 * RBS_NPC]), p0y = rbs_plot_py(&ax, ys[i0 * RBS_NPC]);
        double p1x = rbs_plot_px(&ax, xs[i1 * RBS_NPC]), p1y = rbs_plot_py(&ax, ys[i1 * RBS_NPC]);
        double dx = p1x - p0x, dy = p1y - p0y, L = hypot(dx, dy);
        if (L > 1e-9) {
            dx /= L;
            dy /= L;
            double ah = 4.0;
            rbs_canvas_save(cv);
            rbs_rgb c = rbs_figkit_method_color(method);
            rbs_canvas_set_rgb(cv, c.r, c.g, c.b);
            rbs_canvas_move_to(cv, p1x + dx * ah, p1y + dy * ah);
            rbs_canvas_line_to(cv, p1x - dx * ah * 0.6 - dy * ah * 0.6, p1y - dy * ah * 0.6 + dx * ah * 0.6);
            rbs_canvas_line_to(cv, p1x - dx * ah * 0.6 + dy * ah * 0.6, p1y - dy * ah * 0.6 - dx * ah * 0.6);
            rbs_canvas_close_path(cv);
            rbs_canvas_fill(cv);
            rbs_canvas_restore(cv);
        }
    }
    rbs_plot_unclip(&ax);
    if (!full && rmax_note) {
        int corner;
        RBS_FIGKIT_TRY(clearance_inset(cv, &ax, xs, ys, H->n, eq, method, &corner, err));
    }
    /* precession and scale note in the top-left corner (outside the clearance circle in the full view) */
    char note[96];
    snprintf(note, sizeof note, "%s%s", area > 0 ? "forward" : "backward", full ? "" : ", zoomed");
    if (rmax_note) { /* in the bottom-left corner (the orbit sits in the window's middle) */
        double rm = 0;
        for (size_t i = 0; i < H->n; i++)
            if (isfinite(xs[i * RBS_NPC]) && isfinite(ys[i * RBS_NPC]))
                rm = fmax(rm, hypot(xs[i * RBS_NPC], ys[i * RBS_NPC]));
        char rn[48];
        snprintf(rn, sizeof rn, "r<sub>max</sub> = %.2f", rm);
        double rw, rh;
        RBS_FIGKIT_TRY(rbs_plot_text_size(cv, rn, RBS_PLOT_TICK_PT - 1, &rw, &rh, err));
        rbs_canvas_save(cv);
        rbs_canvas_set_rgba(cv, 1, 1, 1, 0.85);
        rbs_canvas_rectangle(cv, ax.plot.x + 1, ax.plot.y + ax.plot.h - 1 - rh, fmin(rw + 2, ax.plot.w - 2), rh);
        rbs_canvas_fill(cv);
        rbs_canvas_restore(cv);
        RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, ax.plot.x + 2, ax.plot.y + ax.plot.h - 1, rn, RBS_PLOT_TICK_PT - 1,
                                         ax.plot.w - 4, 0, 1, RBS_FIGKIT_MUTED, err));
    }
    double nw, nh;
    RBS_FIGKIT_TRY(rbs_plot_text_size(cv, note, RBS_PLOT_TICK_PT - 1, &nw, &nh, err));
    if (nw > ax.plot.w - 4) { /* a narrow panel (five operating speeds): "fwd"/"bwd" (the captions say so)
                               * rather than the note cut to "forward, zo…" */
        snprintf(note, sizeof note, "%s%s", area > 0 ? "fwd" : "bwd", full ? "" : ", zoomed");
        RBS_FIGKIT_TRY(rbs_plot_text_size(cv, note, RBS_PLOT_TICK_PT - 1, &nw, &nh, err));
    }
    rbs_canvas_save(cv);
    rbs_canvas_set_rgba(cv, 1, 1, 1, 0.85);
    rbs_canvas_rectangle(cv, ax.plot.x + 1, ax.plot.y + 1, fmin(nw + 2, ax.plot.w - 2), nh);
    rbs_canvas_fill(cv);
    rbs_canvas_restore(cv);
    RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, ax.plot.x + 2, ax.plot.y + 1, note, RBS_PLOT_TICK_PT - 1, ax.plot.w - 4, 0, 0, RBS_FIGKIT_MUTED, err));
    (void)r;
    return rbs_plot_axes_frame(&ax, err);
}

static int phase_panel(rbs_canvas *cv, rbs_box bx, int method, const rbs_history *H, int journal, const char *title,
                       const char *short_title, rbs_error *err)
{
    const double *ys = H->data + (journal ? 3 : 1), *vs = H->data + (journal ? 7 : 5);
    double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
    for (size_t i = 0; i < H->n; i++) {
        a = fmin(a, ys[i * RBS_NPC]);
        b = fmax(b, ys[i * RBS_NPC]);
        c = fmin(c, vs[i * RBS_NPC]);
        d = fmax(d, vs[i * RBS_NPC]);
    }
    if (!(b > a)) {
        a -= 0.01;
        b += 0.01;
    }
    if (!(d > c)) {
        c -= 0.01;
        d += 0.01;
    }
    double pa = 0.06 * (b - a), pc = 0.06 * (d - c);
    a -= pa;
    b += pa;
    c -= pc;
    d += pc;
    rbs_axes ax;
    const double lim[4] = {a, b, c, d};
    RBS_FIGKIT_TRY(panel_axes(&ax, cv, bx, lim, 0, journal ? "y<sub>2</sub>" : "y<sub>1</sub>",
                              journal ? "ẏ<sub>2</sub> = dy<sub>2</sub>/d(Ωt)" : "ẏ<sub>1</sub> = dy<sub>1</sub>/d(Ωt)",
                              title, short_title, err));
    rbs_plot_clip(&ax);
    rbs_series_style st = rbs_figkit_method_style(method);
    st.dashed = 0;
    st.line_width = 0.5;
    rbs_plot_line(&ax, ys, vs, H->n, RBS_NPC, &st);
    rbs_plot_unclip(&ax);
    return rbs_plot_axes_frame(&ax, err);
}

static int poincare_panel(rbs_canvas *cv, rbs_box bx, int method, const rbs_speed_result *s, int journal,
                          const char *title, const char *short_title, rbs_error *err)
{
    int iy = journal ? 3 : 1, iv = journal ? 7 : 5;
    double a, b, c, d;
    finite_box(s->poincare + iy, s->poincare + iv, s->n_poincare, RBS_NPC, &a, &b, &c, &d);
    if (!(a <= b)) {
        a = -1;
        b = 1;
        c = -1;
        d = 1;
    }
    /* a period-1 point needs a visible window: at least 2 % of the clearance */
    double mw = 0.02;
    if (b - a < mw) {
        double m = 0.5 * (a + b);
        a = m - mw / 2;
        b = m + mw / 2;
    }
    if (d - c < mw) {
        double m = 0.5 * (c + d);
        c = m - mw / 2;
        d = m + mw / 2;
    }
    double pa = 0.1 * (b - a), pc = 0.1 * (d - c);
    char cls[96];
    if (s->motion == RBS_MOTION_PERIODN)
        snprintf(cls, sizeof cls, "period-%d (%zu points)", s->period, s->n_poincare);
    else
        snprintf(cls, sizeof cls, "%s (%zu points)", rbs_motion_name(s->motion), s->n_poincare);
    double lw, lh;
    RBS_FIGKIT_TRY(rbs_plot_text_size(cv, cls, RBS_PLOT_TICK_PT - 0.5, &lw, &lh, err));
    /* the classification goes into a band above the points, so it covers none of them: the ordinate is
     * extended until the band is one label high */
    rbs_axes ax;
    double top = d + pc;
    for (int pass = 0; pass < 2; pass++) {
        rbs_plot_axes_init(&ax, cv, bx.x, bx.y, bx.w, bx.h);
        rbs_plot_axes_range(&ax, a - pa, b + pa, c - pc, top);
        rbs_plot_axes_labels(&ax, journal ? "y<sub>2</sub>" : "y<sub>1</sub>",
                             journal ? "ẏ<sub>2</sub>" : "ẏ<sub>1</sub>", title);
        RBS_FIGKIT_TRY(rbs_plot_axes_layout(&ax, err));
        double frac = fmin(0.45, (lh + 2) / ax.plot.h); /* share of the plot height the band needs */
        top = (d + pc) + frac / (1 - frac) * ((d + pc) - (c - pc));
    }
    RBS_FIGKIT_TRY(fit_title(&ax, short_title, err));
    if (lw > ax.plot.w - 4) { /* too narrow: the class without the count */
        if (s->motion == RBS_MOTION_PERIODN)
            snprintf(cls, sizeof cls, "period-%d", s->period);
        else
            snprintf(cls, sizeof cls, "%s", rbs_motion_name(s->motion));
    }
    rbs_plot_axes_grid(&ax);
    rbs_plot_clip(&ax);
    rbs_series_style st = rbs_figkit_method_style(method);
    st.marker = RBS_MARK_DOT;
    st.marker_size = 2.0;
    st.alpha = 0.8;
    rbs_plot_scatter(&ax, s->poincare + iy, s->poincare + iv, s->n_poincare, RBS_NPC, &st);
    rbs_plot_unclip(&ax);
    RBS_FIGKIT_TRY(rbs_plot_text(cv, ax.plot.x + 2, ax.plot.y + 1, cls, RBS_PLOT_TICK_PT - 0.5, 0, 0, 0,
                                 RBS_FIGKIT_INK, NULL, err));
    return rbs_plot_axes_frame(&ax, err);
}

static int spectrum_panel(rbs_canvas *cv, rbs_box bx, const rbs_results *r, int method, const rbs_speed_result *s,
                          int journal, const char *title, const char *short_title, rbs_error *err)
{
    const double *sp = journal ? s->spectrum_y2 : s->spectrum_y1;
    size_t n = s->n_spectrum;
    double top = fmin(r->spectrum_order_step * (double)(n ? n - 1 : 0), 3.0);
    if (!(top > 0))
        top = 3;
    double hi = 0;
    for (size_t b = 0; sp && b < n; b++)
        if (isfinite(sp[b]) && r->spectrum_order_step * (double)b <= top)
            hi = fmax(hi, sp[b]);
    double lo = 0;
    hi = hi > 0 ? hi * 1.1 : 1;
    rbs_plot_nice_range(&lo, &hi);
    lo = 0;
    rbs_axes ax;
    const double lim[4] = {0, top, lo, hi};
    RBS_FIGKIT_TRY(panel_axes(&ax, cv, bx, lim, 0, "f / f<sub>rot</sub>", journal ? "Y<sub>2</sub>/c" : "Y<sub>1</sub>/C",
                              title, short_title, err));
    static const double ORD[3] = {0.5, 1, 2};
    for (int o = 0; o < 3; o++)
        RBS_FIGKIT_TRY(rbs_plot_vline(&ax, ORD[o], NULL, RBS_FIGKIT_MUTED, 1, 0, err));
    if (sp && n) {
        double *fx = malloc(n * sizeof *fx);
        if (!fx)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        for (size_t b = 0; b < n; b++)
            fx[b] = r->spectrum_order_step * (double)b;
        rbs_series_style st = rbs_figkit_method_style(method);
        st.dashed = 0;
        st.line_width = 0.7;
        rbs_plot_clip(&ax);
        rbs_plot_line(&ax, fx, sp, n, 1, &st);
        rbs_plot_unclip(&ax);
        free(fx);
    }
    return rbs_plot_axes_frame(&ax, err);
}

size_t rbs_fig_speed_history_revs(const rbs_history *H, const rbs_speed_result *s)
{
    if (!H || !H->spr)
        return 0;
    size_t stored = H->n / H->spr;
    size_t want = stored;
    if (s && s->motion == RBS_MOTION_PERIOD1)
        want = 5;
    else if (s && s->motion == RBS_MOTION_PERIODN && s->period > 0)
        want = (size_t)(4 * s->period) > 5 ? (size_t)(4 * s->period) : 5;
    return want < stored ? want : stored;
}

static int history_panel(rbs_canvas *cv, rbs_box bx, int method, const rbs_history *H, const rbs_speed_result *sr,
                         int journal, const char *title, rbs_error *err)
{
    /* the last revs revolutions (all of them unless the motion is periodic) */
    size_t revs = rbs_fig_speed_history_revs(H, sr);
    size_t first = H->spr && revs * H->spr < H->n ? H->n - revs * H->spr - 1 : 0;
    size_t n = H->n - first;
    double *t = malloc((n ? n : 1) * sizeof *t);
    if (!t)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        t[i] = (double)H->rev0 + (double)(first + i) / (double)(H->spr ? H->spr : 1);
        double v = H->data[(first + i) * RBS_NPC + (journal ? 3 : 1)];
        if (isfinite(v)) {
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
    }
    if (!(hi > lo)) {
        lo -= 0.01;
        hi += 0.01;
    }
    double pad = 0.08 * (hi - lo);
    lo -= pad;
    hi += pad;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, bx.x, bx.y, bx.w, bx.h);
    double t0 = n ? t[0] : 0, t1 = n ? t[n - 1] : 1;
    if (!(t1 > t0))
        t1 = t0 + 1;
    rbs_plot_axes_range(&ax, t0, t1, lo, hi);
    rbs_plot_axes_labels(&ax, "t Ω / 2π  (revolutions)", journal ? "y<sub>2</sub> = Y<sub>2</sub>/c" : "y<sub>1</sub> = Y<sub>1</sub>/C",
                         title);
    int st = rbs_plot_axes_layout(&ax, err);
    if (st == RBS_OK) {
        rbs_plot_axes_grid(&ax);
        rbs_series_style s = rbs_figkit_method_style(method);
        s.dashed = 0;
        s.line_width = 0.5;
        rbs_plot_clip(&ax);
        double *yv = malloc((n ? n : 1) * sizeof *yv);
        if (yv) {
            for (size_t i = 0; i < n; i++)
                yv[i] = H->data[(first + i) * RBS_NPC + (journal ? 3 : 1)];
            rbs_plot_line(&ax, t, yv, n, 1, &s);
            /* once-per-revolution marks (at the same samples as before the window was cut) */
            rbs_series_style kp = {RBS_FIGKIT_INK, 0, 0, RBS_MARK_DOT, 1, 1.6, 0.9};
            if (H->spr > 0)
                for (size_t i = (H->spr - first % H->spr) % H->spr; i < n; i += H->spr)
                    rbs_plot_scatter(&ax, t + i, yv + i, 1, 1, &kp);
            free(yv);
        } else
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory");
        rbs_plot_unclip(&ax);
        if (st == RBS_OK)
            st = rbs_plot_axes_frame(&ax, err);
    }
    free(t);
    return st;
}

static int draw_panels(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f, rbs_error *err)
{
    int method = f->method;
    size_t hist = f->hist;
    const rbs_method_result *m = rbs_figkit_method(r, method);
    if (!m || hist >= m->n_hist)
        return rbs_error_set(err, RBS_EINVAL, "speed panels: no such time history");
    const rbs_history *H = &m->hist[hist];
    if (H->n < 2 || !H->data)
        return rbs_error_set(err, RBS_EINVAL, "speed panels: empty time history at %.0f rad/s", H->speed);
    rbs_figkit_white(cv, x, y, w, h);
    const rbs_speed_result *s = &m->speeds[rbs_figkit_nearest_speed(m, H->speed)];
    int cols = speed_cols(w);
    double cell = w / cols;
    double total = speed_height(w);
    double scale = h / total;
    double th = 0.30 * w * scale;
    double ch = cell * 0.95 * scale;
    rbs_box b;
    char t[128], sp[32];
    rbs_figkit_fmt_speed(sp, sizeof sp, H->speed);
    /* row tops and heights: page width: histories side by side, then two rows of four; column: disk left,
     * journal right, a row per kind */
    double rowy[5], rowh[5];
    if (cols == 4) {
        rowy[0] = y;
        rowh[0] = th;
    } else {
        double yy = y;
        for (int i = 0; i < 5; i++) {
            rowy[i] = yy;
            rowh[i] = COL_ROW[i] * cell * scale;
            yy += rowh[i];
        }
    }
    for (int part = 0; part < 2; part++) {
        b = (rbs_box){x + part * w / 2, rowy[0], w / 2, rowh[0]};
        snprintf(t, sizeof t, part ? "(b) journal Y<sub>2</sub>, Ω = %s rad/s" : "(a) disk Y<sub>1</sub>, Ω = %s rad/s", sp);
        if (cols == 2)
            snprintf(t, sizeof t, part ? "(b) journal Y<sub>2</sub>" : "(a) disk Y<sub>1</sub>");
        RBS_FIGKIT_TRY(history_panel(cv, b, method, H, s, part, t, err));
    }
    double y0 = y + th;
    static const char *LETTERS = "cdefghij";
    for (int part = 0; part < 2; part++) {
        const char *who = part ? "journal" : "disk";
        for (int p = 0; p < 4; p++) {
            int idx = part * 4 + p;
            if (cols == 4)
                b = (rbs_box){x + (idx % 4) * cell, y0 + (idx / 4) * ch, cell, ch};
            else
                b = (rbs_box){x + part * cell, rowy[p + 1], cell, rowh[p + 1]};
            static const char *const KIND[4] = {"orbit", "phase", "Poincaré", "spectrum"};
            char ts[96];
            snprintf(t, sizeof t, "(%c) %s %s", LETTERS[idx], who, KIND[p]);
            snprintf(ts, sizeof ts, "(%c) %s %s<sub>%d</sub>", LETTERS[idx], KIND[p], p == 3 ? "Y" : "y", part + 1);
            switch (p) {
            case 0: RBS_FIGKIT_TRY(orbit_panel(cv, b, r, m, method, H, part, t, ts, 0, NULL, err)); break;
            case 1: RBS_FIGKIT_TRY(phase_panel(cv, b, method, H, part, t, ts, err)); break;
            case 2: RBS_FIGKIT_TRY(poincare_panel(cv, b, method, s, part, t, ts, err)); break;
            default: RBS_FIGKIT_TRY(spectrum_panel(cv, b, r, method, s, part, t, ts, err)); break;
            }
        }
    }
    return rbs_plot_check(cv, "speed panels", err);
}

static int known_speed(const char *name)
{
    return !strncmp(name, "speed-vp-", 9) || !strncmp(name, "speed-traditional-", 18);
}

/* Is history h kept only for the operating speeds (rbs_sweep_operating_histories), i.e. not at the grid speed
 * nearest a report speed or one of the events the sweep keeps a history for (rbs_sweep_finish: all but the
 * linear stability threshold)? */
static int operating_only(const rbs_results *r, const rbs_method_result *m, size_t h)
{
    const double s = m->hist[h].speed;
    for (size_t i = 0; i < r->n_report_speeds; i++)
        if (r->report_speeds[i] >= r->start - 0.5 * r->step && r->report_speeds[i] <= r->stop + 0.5 * r->step &&
            fabs(m->speeds[rbs_figkit_nearest_speed(m, r->report_speeds[i])].speed - s) < 1e-9)
            return 0;
    for (int e = 0; e < RBS_EV_STABILITY; e++)
        if (isfinite(m->events[e].value) && fabs(m->speeds[rbs_figkit_nearest_speed(m, m->events[e].value)].speed - s) < 1e-9)
            return 0;
    size_t hi[RBS_SWEEP_OP_SPEEDS];
    unsigned ro[RBS_SWEEP_OP_SPEEDS];
    const size_t n = rbs_sweep_operating_histories(r, m, hi, ro);
    for (size_t i = 0; i < n; i++)
        if (hi[i] == h)
            return 1;
    return 0;
}

static int expand_panels(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                         rbs_error *err)
{
    char id[64], title[200];
    int only = -1;
    double want = NAN;
    if (!strncmp(name, "speed-panels-", 13))
        only = rbs_method_parse(name + 13); /* the group of one method */
    else if (strcmp(name, "speed-panels")) { /* one panel: speed-<method>-<speed> */
        const char *num = NULL;
        for (int k = 0; k < rbs_figkit_nmethods() && !num; k++) {
            const char *mn = rbs_method_name(rbs_figkit_report_id(k));
            const size_t l = strlen(mn);
            if (!strncmp(name, "speed-", 6) && !strncmp(name + 6, mn, l) && name[6 + l] == '-') {
                only = rbs_figkit_report_id(k);
                num = name + 7 + l;
            }
        }
        char *end = NULL;
        want = num ? strtod(num, &end) : NAN;
        if (!num || end == num || *end)
            return rbs_error_set(err, RBS_EINVAL, "figure \"%s\": expected speed-<method>-<speed>", name);
    }
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* report order: VP first */
        const int mo = rbs_figkit_report_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, mo);
        if (!m || (only >= 0 && only != mo))
            continue;
        /* histories in ascending speed order */
        size_t ord[64], no = 0;
        for (size_t i = 0; i < m->n_hist && no < 64; i++)
            ord[no++] = i;
        for (size_t i = 1; i < no; i++)
            for (size_t j = i; j > 0 && m->hist[ord[j - 1]].speed > m->hist[ord[j]].speed; j--) {
                size_t tt = ord[j];
                ord[j] = ord[j - 1];
                ord[j - 1] = tt;
            }
        for (size_t i = 0; i < no; i++) {
            const rbs_history *H = &m->hist[ord[i]];
            if ((isfinite(want) && fabs(H->speed - want) > 0.05) || H->n < 2 || !H->data || !m->n_speeds)
                continue;
            char sp[32], role[256];
            rbs_figkit_fmt_speed(sp, sizeof sp, H->speed);
            snprintf(id, sizeof id, "speed-%s-%s", rbs_method_name(mo), sp);
            rbs_fig_speed_history_role(r, mo, ord[i], role, sizeof role);
            /* a history kept only for the operating speeds goes to the operating-orbits figure, so the
             * paper's characteristic-speed panels stay as they were (issue 23) */
            if (!isfinite(want) && operating_only(r, m, ord[i]))
                continue;
            snprintf(title, sizeof title, "Ω = %s rad/s, %s method (%s)", sp, rbs_figkit_method_label(mo), role);
            RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_SPEED, mo, 0, ord[i], id, title, err));
        }
    }
    return RBS_OK;
}

static double height_panels(const rbs_results *r, const rbs_figure *f, double w)
{
    (void)r;
    (void)f;
    return speed_height(w);
}

const rbs_figure_kind rbs_fig_speed_panels = {known_speed, expand_panels, height_panels, 0, draw_panels, 0};

/* ------------------------------------------------------------------------------------------------ */
/* Orbits where the pump runs (issue 23): one column per operating speed (min, rated, MCS, trip, the   */
/* smallest orbit margin; speeds sharing a grid speed share a column), disk above, journal below.      */

void rbs_fig_speed_operating_label(unsigned roles, char *buf, size_t len)
{
    static const char *const NAMES[RBS_SWEEP_OP_SPEEDS] = {"min", "rated", "MCS", "trip", "least orbit margin"};
    buf[0] = '\0';
    for (int i = 0; i < RBS_SWEEP_OP_SPEEDS; i++)
        if (roles & (1u << i)) {
            size_t L = strlen(buf);
            snprintf(buf + L, len - L, "%s%s", L ? ", " : "", NAMES[i]);
        }
}

static int known_operating(const char *name)
{
    (void)name;
    return 0;
}

static int expand_operating(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                            rbs_error *err)
{
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* report order: VP first */
        const int mo = rbs_figkit_report_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, mo);
        if (!m || rbs_figkit_other_method(name, "operating-orbits", mo))
            continue;
        size_t hi[RBS_SWEEP_OP_SPEEDS];
        unsigned ro[RBS_SWEEP_OP_SPEEDS];
        if (!rbs_sweep_operating_histories(r, m, hi, ro))
            continue; /* no operating range (or no history there): no figure */
        char id[64], title[200];
        snprintf(id, sizeof id, "operating-orbits-%s", rbs_method_name(mo));
        snprintf(title, sizeof title, "Orbits at the operating speeds, %s method", rbs_figkit_method_label(mo));
        RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_OPERATING, mo, 0, 0, id, title, err));
    }
    return RBS_OK;
}

/* Layout at width w for n speeds: few speeds (two at page width, one in a column) put each speed's disk and
 * journal side by side in one row; otherwise a disk row above a journal row, all speeds in a row at page width,
 * at most two per row in a column. */
typedef struct { int side, cols; size_t rows; double cell; /* row height / 0.95 */ } op_layout;

static op_layout operating_layout(double w, size_t n)
{
    op_layout L;
    const int wide = w >= RBS_FIGURE_NARROW_PT;
    if (!n)
        n = 1;
    L.side = wide ? n <= 2 : n == 1;
    if (L.side) {
        L.cols = (int)(2 * n);
        L.rows = 1;
    } else {
        /* in a column at most two per row: three leave a cell (80 pt at 85 mm) too small for an orbit's tick
         * labels and title */
        L.cols = wide ? (int)n : (n < 2 ? (int)n : 2);
        L.rows = 2 * ((n + (size_t)L.cols - 1) / (size_t)L.cols);
    }
    /* cell height: the column width, but at most a quarter of a page-wide figure (half of a column one), so
     * two of these figures share a page whatever the number of speeds */
    L.cell = fmin(w / L.cols, wide ? w / 4 : w / 2);
    return L;
}

static double height_operating(const rbs_results *r, const rbs_figure *f, double w)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    size_t hi[RBS_SWEEP_OP_SPEEDS];
    unsigned ro[RBS_SWEEP_OP_SPEEDS];
    const op_layout L = operating_layout(w, m ? rbs_sweep_operating_histories(r, m, hi, ro) : 0);
    return (double)L.rows * L.cell * 0.95;
}

/* Panel i (speed) / part (0 disk, 1 journal) of an operating-orbits figure of n speeds in (x, y, w, h): its cell
 * and its title. Titles are short so they fit on one line: the panel letter, the roles (min, rated, MCS, trip,
 * LM = least orbit margin; "/" between roles sharing a speed) and the speed [rad/s]; the caption gives the
 * full wording per column, and the ordinate (y1 disk, y2 journal) the part. */
static rbs_box operating_cell(const op_layout *L, double x, double y, double w, double h, size_t i, int part)
{
    const double cw = w / L->cols, chh = h / (double)L->rows; /* cells wider than high: the orbit centred */
    size_t c, rw;
    if (L->side) {
        c = 2 * i + (size_t)part;
        rw = 0;
    } else {
        c = i % (size_t)L->cols;
        rw = 2 * (i / (size_t)L->cols) + (size_t)part;
    }
    return (rbs_box){x + (double)c * cw, y + (double)rw * chh, cw, chh};
}

void rbs_fig_speed_operating_short(unsigned roles, double speed, char letter, char *buf, size_t len)
{
    static const char *const ABBR[RBS_SWEEP_OP_SPEEDS] = {"min", "rated", "MCS", "trip", "LM"};
    char sp[32];
    rbs_figkit_fmt_speed(sp, sizeof sp, speed);
    snprintf(buf, len, "(%c) ", letter);
    int any = 0;
    for (int k = 0; k < RBS_SWEEP_OP_SPEEDS; k++)
        if (roles & (1u << k)) {
            const size_t L = strlen(buf);
            snprintf(buf + L, len - L, "%s%s", any ? "/" : "", ABBR[k]);
            any = 1;
        }
    const size_t L = strlen(buf);
    snprintf(buf + L, len - L, " %s", sp);
}

/* The smallest plot width and height [pt] of method mo's operating orbits laid out in (x, y, w, h) at size sz
 * (NULL: natural, square) and the smallest room their labels leave (*room_h); INFINITY when mo has none, or another
 * number of columns than n. */
static int operating_least(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, int mo,
                           size_t n, const op_size *sz, double *pw, double *ph, double *room_h, rbs_error *err)
{
    *pw = *ph = *room_h = INFINITY;
    const rbs_method_result *m = rbs_figkit_method(r, mo);
    size_t hi[RBS_SWEEP_OP_SPEEDS];
    unsigned ro[RBS_SWEEP_OP_SPEEDS];
    if (!m || rbs_sweep_operating_histories(r, m, hi, ro) != n)
        return RBS_OK;
    const op_layout L = operating_layout(w, n);
    for (size_t i = 0; i < n; i++)
        for (int part = 0; part < 2; part++) {
            char t[96];
            rbs_fig_speed_operating_short(ro[i], m->hist[hi[i]].speed, (char)('a' + (int)i * 2 + part), t, sizeof t);
            rbs_axes ax;
            int full;
            double eq[2];
            RBS_FIGKIT_TRY(orbit_axes(&ax, cv, operating_cell(&L, x, y, w, h, i, part), m, &m->hist[hi[i]], part, t,
                                      NULL, 1, sz, &full, eq, err));
            *pw = fmin(*pw, ax.plot.w);
            *ph = fmin(*ph, ax.plot.h);
            *room_h = fmin(*room_h, ax.room.h);
        }
    return RBS_OK;
}

/* operating_least over both methods */
static int operating_least2(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, size_t n,
                            const op_size *sz, double *pw, double *ph, double *room_h, rbs_error *err)
{
    *pw = *ph = *room_h = INFINITY;
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        double a, b, c;
        RBS_FIGKIT_TRY(operating_least(cv, x, y, w, h, r, rbs_figkit_report_id(k), n, sz, &a, &b, &c, err));
        *pw = fmin(*pw, a);
        *ph = fmin(*ph, b);
        *room_h = fmin(*room_h, c);
    }
    if (!isfinite(*pw) || !isfinite(*ph))
        return rbs_error_set(err, RBS_EINVAL, "operating orbits: no panel to lay out");
    return RBS_OK;
}

int rbs_fig_speed_operating_size(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                                 size_t n, rbs_fig_speed_size *out, rbs_error *err)
{
    /* the narrowest square plot of both methods' panels (a pair at one size), as tall as the lowest room allows
     * (the window's ordinate extended), laid out again at that size until no panel comes out smaller (its labels
     * can need more room at another size) */
    double pw, ph, room_h;
    RBS_FIGKIT_TRY(operating_least2(cv, x, y, w, h, r, n, NULL, &pw, &ph, &room_h, err));
    op_size sz = {fmin(pw, ph), 1};
    sz.tall = fmax(1.0, room_h / sz.w);
    for (int pass = 0; pass < 4; pass++) {
        RBS_FIGKIT_TRY(operating_least2(cv, x, y, w, h, r, n, &sz, &pw, &ph, &room_h, err));
        const double nw = fmin(pw, ph / sz.tall);
        if (nw >= sz.w - 1e-9)
            break;
        sz.w = nw;
    }
    *out = sz;
    return RBS_OK;
}

static int draw_operating(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                          const rbs_figure *f, rbs_error *err)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    size_t hi[RBS_SWEEP_OP_SPEEDS];
    unsigned ro[RBS_SWEEP_OP_SPEEDS];
    const size_t n = m ? rbs_sweep_operating_histories(r, m, hi, ro) : 0;
    if (!n)
        return rbs_error_set(err, RBS_EINVAL, "operating orbits: no operating range or no time history there");
    rbs_figkit_white(cv, x, y, w, h);
    const op_layout L = operating_layout(w, n);
    op_size sz;
    RBS_FIGKIT_TRY(rbs_fig_speed_operating_size(cv, x, y, w, h, r, n, &sz, err));
    for (size_t i = 0; i < n; i++) {
        const rbs_history *H = &m->hist[hi[i]];
        for (int part = 0; part < 2; part++) {
            char t[96];
            rbs_fig_speed_operating_short(ro[i], H->speed, (char)('a' + (int)i * 2 + part), t, sizeof t);
            RBS_FIGKIT_TRY(orbit_panel(cv, operating_cell(&L, x, y, w, h, i, part), r, m, f->method, H, part, t, NULL,
                                       1, &sz, err));
        }
    }
    return rbs_plot_check(cv, "operating orbits", err);
}

const rbs_figure_kind rbs_fig_speed_operating = {known_operating, expand_operating, height_operating, 0,
                                                 draw_operating, 0};
