/* fig_model.c — the rotor schematic of the model section (rbs/fig_model.h; issue 23).
 *
 * Purpose: the linear model a review board expects to see drawn: journal 2 — shaft spring k1 — disk with the
 * seal — shaft spring k2 — journal 3 (doc/method.md §3, the paper's Fig. 9), the journal bearings, the
 * dampers d1..d3 to ground, the unbalance and gravity, each labelled with the variant's value.
 * Method: the radii and axial lengths of the seal and of the bearings are drawn to one scale (the seal radius
 * fills about 22 % of the height; the scale bar says how many pt a millimetre is), the clearances enlarged
 * (named, not to scale); the spans between the stations are not to scale, because the model has none: three
 * lumped masses on two massless springs. Values come from the parameter list results.json records
 * (variant.parameters); one it does not record is drawn without a value.
 * References: doc/method.md §3 (model), §3.5 (bearings), §3.1 (seal). */
#include "rbs/fig_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/plot.h"
#include "rbs/rotor_type.h"

#define LAB_PT 7.5 /* label size [pt] */

double rbs_fig_model_height(double w)
{
    return 0.32 * w;
}

/* value with its unit into b, or "" when not finite */
static void val(char *b, size_t n, const char *name, double v, double scale, const char *unit)
{
    if (isfinite(v))
        snprintf(b, n, "%s = %.3g %s", name, v * scale, unit);
    else
        snprintf(b, n, "%s", name);
}

/* lines of text centred at x, the first with its top at y (dir > 0: downwards; dir < 0: the last line's
 * bottom at y, upwards) */
static int lines_at(rbs_canvas *cv, double x, double y, const char *const *l, int n, int dir, rbs_error *err)
{
    double tw, th;
    RBS_FIGKIT_TRY(rbs_plot_text_size(cv, "Mg", LAB_PT, &tw, &th, err));
    for (int i = 0; i < n; i++) {
        const double yy = dir > 0 ? y + i * th : y - (n - i) * th;
        RBS_FIGKIT_TRY(rbs_plot_text(cv, x, yy, l[i], LAB_PT, 0.5, 0, 0, RBS_FIGKIT_INK, NULL, err));
    }
    return RBS_OK;
}

/* a hatched block (bearing shell, seal land) */
static void hatched(rbs_canvas *cv, double x, double y, double w, double h)
{
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 0.86, 0.86, 0.86);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_fill(cv);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_clip(cv);
    rbs_canvas_set_rgb(cv, 0.35, 0.35, 0.35);
    rbs_canvas_set_line_width(cv, 0.4);
    for (double d = -h; d < w; d += 2.5) {
        rbs_canvas_move_to(cv, x + d, y + h);
        rbs_canvas_line_to(cv, x + d + h, y);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 0.2, 0.2, 0.2);
    rbs_canvas_set_line_width(cv, 0.5);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
}

/* a shaft spring (zig-zag) from x0 to x1 on the centre line y */
static void spring(rbs_canvas *cv, double x0, double x1, double y, double amp)
{
    const int teeth = 9;
    const double lead = 0.18 * (x1 - x0), a = x0 + lead, b = x1 - lead, step = (b - a) / (2 * teeth);
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 0.13, 0.13, 0.13);
    rbs_canvas_set_line_width(cv, 0.9);
    rbs_canvas_move_to(cv, x0, y);
    rbs_canvas_line_to(cv, a, y);
    for (int i = 0; i < 2 * teeth; i++)
        rbs_canvas_line_to(cv, a + (i + 0.5) * step, y + (i % 2 ? amp : -amp));
    rbs_canvas_line_to(cv, b, y);
    rbs_canvas_line_to(cv, x1, y);
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
}

/* a damper to ground below (x, y0): rod, cup, piston, rod, ground hatch at yg */
static void dashpot(rbs_canvas *cv, double x, double y0, double yg)
{
    const double mid = 0.5 * (y0 + yg), cw = 7, ch = 8;
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 0.13, 0.13, 0.13);
    rbs_canvas_set_line_width(cv, 0.7);
    rbs_canvas_move_to(cv, x, y0);
    rbs_canvas_line_to(cv, x, mid - ch / 2 + 2.5); /* rod to the piston */
    rbs_canvas_move_to(cv, x - cw / 2 + 1.2, mid - ch / 2 + 2.5);
    rbs_canvas_line_to(cv, x + cw / 2 - 1.2, mid - ch / 2 + 2.5);
    rbs_canvas_move_to(cv, x - cw / 2, mid - ch / 2); /* the cup, open at the top */
    rbs_canvas_line_to(cv, x - cw / 2, mid + ch / 2);
    rbs_canvas_line_to(cv, x + cw / 2, mid + ch / 2);
    rbs_canvas_line_to(cv, x + cw / 2, mid - ch / 2);
    rbs_canvas_move_to(cv, x, mid + ch / 2);
    rbs_canvas_line_to(cv, x, yg);
    rbs_canvas_move_to(cv, x - 7, yg);
    rbs_canvas_line_to(cv, x + 7, yg);
    for (double d = -7; d < 7; d += 2.5) {
        rbs_canvas_move_to(cv, x + d, yg + 3);
        rbs_canvas_line_to(cv, x + d + 3, yg);
    }
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
}

const rbs_rotor_type *rbs_fig_model_topology(const rbs_results *r)
{
    for (size_t i = 0; r && i < r->n_params; i++)
        if (!strcmp(r->params[i].section, "rotor") && !strcmp(r->params[i].key, "model")) {
            const rbs_rotor_type *t = rbs_rotor_type_find(r->params[i].text);
            return t ? t : rbs_rotor_type_at(0);
        }
    return rbs_rotor_type_at(0);
}

int rbs_fig_model_schematic(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                            rbs_error *err)
{
    rbs_figkit_white(cv, x, y, w, h);
    const rbs_rotor_type *rt = rbs_fig_model_topology(r);
    if (rt->n_stations != 3) { /* the drawing below is of three stations: another topology is named only */
        char note[160];
        snprintf(note, sizeof note, "rotor topology %s: %s", rt->name, rt->title);
        RBS_FIGKIT_TRY(rbs_plot_text(cv, x + 0.5 * w, y + 0.5 * h, note, LAB_PT, 0.5, 0.5, 0, RBS_FIGKIT_MUTED,
                                     NULL, err));
        return rbs_plot_check(cv, "rotor schematic", err);
    }
    const double m1 = rbs_figkit_param(r, "rotor", "m1"), m2 = rbs_figkit_param(r, "rotor", "m2"),
                 m3 = rbs_figkit_param(r, "rotor", "m3"), k1 = rbs_figkit_param(r, "rotor", "k1"),
                 k2 = rbs_figkit_param(r, "rotor", "k2"), d1 = rbs_figkit_param(r, "rotor", "d1"),
                 d2 = rbs_figkit_param(r, "rotor", "d2"), d3 = rbs_figkit_param(r, "rotor", "d3"),
                 e1 = rbs_figkit_param(r, "rotor", "e1"), g = rbs_figkit_param(r, "rotor", "g");
    const double Rb = rbs_figkit_param(r, "bearing", "radius"), Lb = rbs_figkit_param(r, "bearing", "length"),
                 cb = rbs_figkit_param(r, "bearing", "clearance"), mu = rbs_figkit_param(r, "bearing", "viscosity");
    const double Rs = rbs_figkit_param(r, "seal", "radius"), Ls = rbs_figkit_param(r, "seal", "length"),
                 Cs = rbs_figkit_param(r, "seal", "clearance");
    const double yc = y + 0.50 * h, xj2 = x + 0.13 * w, xd = x + 0.5 * w, xj3 = x + 0.87 * w;
    /* one scale for the seal's and the bearings' radii and lengths [pt/m] */
    double sc = isfinite(Rs) && Rs > 0 ? 0.22 * h / Rs : NAN;
    const int to_scale = isfinite(sc) && isfinite(Rb) && Rb > 0 && Rb * sc >= 5;
    const double rb = to_scale ? Rb * sc : 0.07 * h, lb = to_scale && isfinite(Lb) && Lb > 0 ? fmax(Lb * sc, 3) : 10;
    const double rs = to_scale ? Rs * sc : 0.22 * h, ls = to_scale && isfinite(Ls) && Ls > 0 ? fmax(Ls * sc, 3) : 6;
    const double gap_b = 1.6, gap_s = 2.0, shell = 5.0;
    /* shaft springs between the stations (journal and disk faces) */
    spring(cv, xj2 + lb / 2, xd - 6, yc, 4.0);
    spring(cv, xd + 6, xj3 - lb / 2, yc, 4.0);
    /* journals and their bearing shells; the disk and the seal lands */
    const double xs[3] = {xj2, xd, xj3};
    for (int k = 0; k < 3; k += 2) {
        rbs_canvas_save(cv);
        rbs_canvas_set_rgb(cv, 0.55, 0.55, 0.55);
        rbs_canvas_rectangle(cv, xs[k] - lb / 2, yc - rb, lb, 2 * rb);
        rbs_canvas_fill(cv);
        rbs_canvas_restore(cv);
        hatched(cv, xs[k] - lb / 2, yc - rb - gap_b - shell, lb, shell);
        hatched(cv, xs[k] - lb / 2, yc + rb + gap_b, lb, shell);
    }
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 0.30, 0.30, 0.30);
    rbs_canvas_rectangle(cv, xd - 6, yc - rs, 12, 2 * rs);
    rbs_canvas_fill(cv);
    rbs_canvas_restore(cv);
    hatched(cv, xd - ls / 2, yc - rs - gap_s - shell, ls, shell);
    hatched(cv, xd - ls / 2, yc + rs + gap_s, ls, shell);
    /* the unbalance: a dot off the disk's centre */
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 0.75, 0.1, 0.1);
    rbs_canvas_arc(cv, xd, yc - 0.75 * rs, 2.2, 0, 2 * M_PI);
    rbs_canvas_fill(cv);
    rbs_canvas_restore(cv);
    /* dampers to ground */
    const double yg = y + h - 16;
    dashpot(cv, xj2, yc + rb + gap_b + shell, yg);
    dashpot(cv, xd, yc + rs, yg);
    dashpot(cv, xj3, yc + rb + gap_b + shell, yg);
    /* labels: above each station its bearing or seal, below it its mass and damper */
    char a[3][96], b[3][96], c3[3][96];
    const char *top[3];
    const int own = r->bearing_description[0] != '\0';
    for (int k = 0; k < 3; k += 2) {
        snprintf(a[k], sizeof a[k], "bearing %d%s", k == 0 ? 2 : 3, own ? " (the variant's model)" : " (short-bearing film)");
        char rr[40], ll[40], cc[40];
        val(rr, sizeof rr, "R", Rb, 1e3, "mm");
        val(ll, sizeof ll, "L", Lb, 1e3, "mm");
        snprintf(b[k], sizeof b[k], "%s, %s", rr, ll);
        val(cc, sizeof cc, "c", cb, 1e6, "µm");
        if (isfinite(mu))
            snprintf(c3[k], sizeof c3[k], "%s, µ = %.3g Pa s", cc, mu);
        else
            snprintf(c3[k], sizeof c3[k], "%s", cc);
    }
    {
        char rr[40], ll[40], cc[40];
        val(rr, sizeof rr, "R", Rs, 1e3, "mm");
        val(ll, sizeof ll, "L", Ls, 1e3, "mm");
        val(cc, sizeof cc, "C", Cs, 1e3, "mm");
        snprintf(a[1], sizeof a[1], "seal at the disk: %s,", rr);
        snprintf(b[1], sizeof b[1], "%s, %s", ll, cc);
        c3[1][0] = '\0';
    }
    for (int k = 0; k < 3; k++) {
        top[0] = a[k];
        top[1] = b[k];
        top[2] = c3[k];
        const double ytop = yc - (k == 1 ? rs + gap_s : rb + gap_b) - shell - 3;
        RBS_FIGKIT_TRY(lines_at(cv, xs[k], ytop, top, k == 1 ? 2 : 3, -1, err));
    }
    /* masses and dampers: beside the dashpots */
    const double ms[3] = {m2, m1, m3}, ds[3] = {d2, d1, d3};
    static const char *const MN[3] = {"m<sub>2</sub>", "m<sub>1</sub>", "m<sub>3</sub>"};
    static const char *const DN[3] = {"d<sub>2</sub>", "d<sub>1</sub>", "d<sub>3</sub>"};
    /* the stations' names in the drawing's (axial) order, the topology's */
    const char *const WHO[3] = {rt->stations[rt->axial[0]], rt->stations[rt->axial[1]], rt->stations[rt->axial[2]]};
    for (int k = 0; k < 3; k++) {
        char l1[96], l2[64], l3[64];
        val(l2, sizeof l2, MN[k], ms[k], 1, "kg");
        snprintf(l1, sizeof l1, "%s, %s", WHO[k], l2);
        val(l3, sizeof l3, DN[k], ds[k], 1, "N s/m");
        const double ymid = 0.5 * ((k == 1 ? yc + rs : yc + rb + gap_b + shell) + yg);
        /* right of the damper, journal 3's to its left (the figure's edge) */
        const double lx = k == 2 ? xs[k] - 7 : xs[k] + 7, ax = k == 2 ? 1 : 0;
        RBS_FIGKIT_TRY(rbs_plot_text(cv, lx, ymid - 1, l1, LAB_PT, ax, 1, 0, RBS_FIGKIT_INK, NULL, err));
        RBS_FIGKIT_TRY(rbs_plot_text(cv, lx, ymid + 1, l3, LAB_PT, ax, 0, 0, RBS_FIGKIT_INK, NULL, err));
    }
    /* shaft springs */
    char s1[64], s2[64];
    val(s1, sizeof s1, "k<sub>1</sub>", k1, 1e-3, "kN/m");
    val(s2, sizeof s2, "k<sub>2</sub>", k2, 1e-3, "kN/m");
    RBS_FIGKIT_TRY(rbs_plot_text(cv, 0.5 * (xj2 + xd), yc - 7, s1, LAB_PT, 0.5, 1, 0, RBS_FIGKIT_INK, NULL, err));
    RBS_FIGKIT_TRY(rbs_plot_text(cv, 0.5 * (xd + xj3), yc - 7, s2, LAB_PT, 0.5, 1, 0, RBS_FIGKIT_INK, NULL, err));
    RBS_FIGKIT_TRY(rbs_plot_text(cv, 0.5 * (xj2 + xd), yc + 7, "shaft (massless)", LAB_PT - 0.5, 0.5, 0, 0,
                                 RBS_FIGKIT_MUTED, NULL, err));
    /* the unbalance, next to its dot */
    char u[64];
    val(u, sizeof u, "unbalance e<sub>1</sub>", e1, 1e6, "µm");
    RBS_FIGKIT_TRY(rbs_plot_text(cv, xd + 9, yc - 0.75 * rs, u, LAB_PT, 0, 0.5, 0, (rbs_rgb){0.75, 0.1, 0.1}, NULL,
                                 err));
    /* gravity, in the top-right corner */
    {
        const double gx = x + w - 8, gy0 = y + 6, gy1 = y + 26;
        rbs_canvas_save(cv);
        rbs_canvas_set_rgb(cv, 0.13, 0.13, 0.13);
        rbs_canvas_set_line_width(cv, 0.8);
        rbs_canvas_move_to(cv, gx, gy0);
        rbs_canvas_line_to(cv, gx, gy1 - 3);
        rbs_canvas_stroke(cv);
        rbs_canvas_move_to(cv, gx, gy1);
        rbs_canvas_line_to(cv, gx - 2.5, gy1 - 5);
        rbs_canvas_line_to(cv, gx + 2.5, gy1 - 5);
        rbs_canvas_close_path(cv);
        rbs_canvas_fill(cv);
        rbs_canvas_restore(cv);
        char gl[64];
        if (isfinite(g) && g == 0)
            snprintf(gl, sizeof gl, "g = 0 (vertical shaft)");
        else
            val(gl, sizeof gl, "g", g, 1, "m/s²");
        RBS_FIGKIT_TRY(rbs_plot_text(cv, gx - 4, 0.5 * (gy0 + gy1), gl, LAB_PT, 1, 0.5, 0, RBS_FIGKIT_INK, NULL, err));
    }
    /* the scale (bottom left): a 10 mm bar when the radii and lengths are to scale */
    char sn[160];
    if (to_scale) {
        const double bar = 0.01 * sc, bx = x + 6, by = y + h - 5;
        rbs_canvas_save(cv);
        rbs_canvas_set_rgb(cv, 0.13, 0.13, 0.13);
        rbs_canvas_set_line_width(cv, 0.8);
        rbs_canvas_move_to(cv, bx, by - 2);
        rbs_canvas_line_to(cv, bx, by);
        rbs_canvas_line_to(cv, bx + bar, by);
        rbs_canvas_line_to(cv, bx + bar, by - 2);
        rbs_canvas_stroke(cv);
        rbs_canvas_restore(cv);
        snprintf(sn, sizeof sn, "10 mm: radii and lengths of seal and bearings to this scale; clearances enlarged, "
                                "spans not to scale");
        RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, bx + bar + 4, by, sn, LAB_PT - 0.5, w - bar - 16, 0, 1, RBS_FIGKIT_MUTED,
                                         err));
    } else {
        snprintf(sn, sizeof sn, "schematic: not to scale (the variant records no seal or bearing radius)");
        RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, x + 6, y + h - 5, sn, LAB_PT - 0.5, w - 12, 0, 1, RBS_FIGKIT_MUTED, err));
    }
    return rbs_plot_check(cv, "rotor schematic", err);
}

/* ---- the registry figure (issue 23: `figures` exports the schematic) ---- */

#define MIN_W 420.0 /* [pt] the narrowest width the schematic's labels fit (narrower: scaled down) */

static double kind_height(const rbs_results *r, const rbs_figure *f, double w)
{
    (void)r;
    (void)f;
    return rbs_fig_model_height(w);
}

static int kind_draw(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                     rbs_error *err)
{
    (void)f;
    if (w >= MIN_W)
        return rbs_fig_model_schematic(cv, x, y, w, h, r, err);
    /* narrower (a journal column): drawn at MIN_W and scaled down, so that its labels stay inside */
    const double s = w / MIN_W;
    rbs_canvas_save(cv);
    rbs_canvas_translate(cv, x, y);
    rbs_canvas_scale(cv, s, s);
    const int st = rbs_fig_model_schematic(cv, 0, 0, MIN_W, h / s, r, err);
    rbs_canvas_restore(cv);
    return st;
}

static int kind_expand(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    (void)name;
    if (rbs_fig_model_topology(r)->n_stations != 3)
        return RBS_OK; /* the schematic draws a three-station topology */
    return rbs_figkit_add(out, cap, n, RBS_FIG_SCHEMATIC, -1, 0, 0, "rotor-schematic", "Rotor schematic of the model",
                          err);
}

const rbs_figure_kind rbs_fig_model_rotor = {NULL, kind_expand, kind_height, 0.32, kind_draw, 0};

/* ---- issue 23: the mode shapes at the maximum continuous speed ---- */

#define SHAPE_ROW 22.0  /* [pt] one mode's row */
#define SHAPE_HEAD 14.0 /* [pt] a panel's title */
#define SHAPE_FOOT 11.0 /* [pt] the station names */

static size_t shapes_rows(const rbs_results *r)
{
    size_t n = 0;
    for (size_t m = 0; m < r->n_methods; m++) {
        const rbs_method_result *mr = &r->methods[m];
        if (mr->present && mr->criteria.given && mr->criteria.evaluated[RBS_CRIT_STABILITY] &&
            mr->criteria.stability.n_modes_mcs > n)
            n = mr->criteria.stability.n_modes_mcs;
    }
    return n > RBS_CRITERIA_MAX_MODES ? RBS_CRITERIA_MAX_MODES : n;
}

double rbs_fig_model_shapes_height(const rbs_results *r, double w)
{
    (void)w;
    const size_t n = shapes_rows(r);
    return n ? SHAPE_HEAD + (double)n * SHAPE_ROW + SHAPE_FOOT + 4.0 : 0.0;
}

/* one method's panel at (x, y, w): a row per mode, its label at the left, then a bar per station (journal 2, disk,
 * journal 3, in the schematic's order) whose height is the station's relative orbit size √share / max √share */
/* station i's share of a mode's displacement (the stations of rbs_mode_shape: 0 disk, 1 journal 2, 2 journal 3) */
static double share_of(const rbs_mode_shape *ms, int i)
{
    return i == 0 ? ms->disk_share : i == 1 ? ms->journal2_share : i == 2 ? ms->journal3_share : NAN;
}

static int shapes_panel(rbs_canvas *cv, double x, double y, double w, int method, const rbs_stability_check *sc,
                        size_t rows, const rbs_rotor_type *rt, rbs_error *err)
{
    const int ns = rt->n_stations < 3 ? (int)rt->n_stations : 3; /* the stations drawn, in axial order */
    const rbs_rgb col = rbs_figkit_method_color(method);
    char head[64];
    snprintf(head, sizeof head, "%s seal coefficients", rbs_figkit_method_label(method));
    RBS_FIGKIT_TRY(rbs_plot_text(cv, x, y + 2, head, LAB_PT + 0.5, 0, 0, 0, RBS_FIGKIT_INK, NULL, err));
    const double lab_w = 0.46 * w, x0 = x + lab_w, bw = w - lab_w;
    double xs[3] = {x0 + bw / 6, x0 + bw / 2, x0 + 5 * bw / 6}; /* three stations (threemass: J2, disk, J3) */
    if (ns != 3)
        for (int a = 0; a < ns; a++)
            xs[a] = x0 + bw * (double)(2 * a + 1) / (double)(2 * ns);
    const size_t n = sc->n_modes_mcs < rows ? sc->n_modes_mcs : rows;
    for (size_t k = 0; k < n; k++) {
        const rbs_mode_shape *ms = &sc->modes_mcs[k];
        const double ry = y + SHAPE_HEAD + (double)k * SHAPE_ROW, base = ry + SHAPE_ROW - 4, top = ry + 3;
        char l1[96], l2[96];
        snprintf(l1, sizeof l1, "mode %zu: ω<sub>d</sub> %.1f rad/s", k + 1, ms->wd);
        snprintf(l2, sizeof l2, "%s, δ %.3f", ms->whirl > 0 ? "forward" : ms->whirl < 0 ? "backward" : "whirl unknown",
                 ms->logdec);
        RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, x, ry + 0.5 * SHAPE_ROW - 1, l1, LAB_PT, lab_w - 4, 0, 1, RBS_FIGKIT_INK,
                                         err));
        RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, x, ry + 0.5 * SHAPE_ROW + 1, l2, LAB_PT, lab_w - 4, 0, 0,
                                         ms->whirl < 0 ? (rbs_rgb){0.75, 0.35, 0.05} : RBS_FIGKIT_INK, err));
        double sh[3] = {NAN, NAN, NAN};
        for (int a = 0; a < ns; a++)
            sh[a] = share_of(ms, rt->axial[a]);
        double amax = 0.0;
        for (int s = 0; s < ns; s++)
            if (isfinite(sh[s]) && sh[s] > 0)
                amax = fmax(amax, sqrt(sh[s]));
        rbs_canvas_save(cv);
        rbs_canvas_set_rgb(cv, 0.6, 0.6, 0.6);
        rbs_canvas_set_line_width(cv, 0.5);
        rbs_canvas_move_to(cv, x0 + 2, base);
        rbs_canvas_line_to(cv, x + w - 2, base);
        rbs_canvas_stroke(cv);
        rbs_canvas_set_rgb(cv, col.r, col.g, col.b);
        for (int s = 0; s < ns; s++) {
            if (!(amax > 0) || !isfinite(sh[s]))
                continue;
            const double hgt = (base - top) * sqrt(fmax(sh[s], 0.0)) / amax;
            rbs_canvas_rectangle(cv, xs[s] - 5, base - hgt, 10, hgt);
            rbs_canvas_fill(cv);
        }
        rbs_canvas_restore(cv);
    }
    const double fy = y + SHAPE_HEAD + (double)rows * SHAPE_ROW + 1;
    for (int s = 0; s < ns; s++) /* the topology's station names */
        RBS_FIGKIT_TRY(rbs_plot_text(cv, xs[s], fy, rt->stations[rt->axial[s]], LAB_PT - 0.5, 0.5, 0, 0,
                                     RBS_FIGKIT_MUTED, NULL, err));
    return RBS_OK;
}

int rbs_fig_model_shapes(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, rbs_error *err)
{
    const size_t rows = shapes_rows(r);
    rbs_canvas_save(cv);
    rbs_canvas_set_rgb(cv, 1, 1, 1);
    rbs_canvas_rectangle(cv, x, y, w, h);
    rbs_canvas_fill(cv);
    rbs_canvas_restore(cv);
    if (!rows)
        return rbs_plot_check(cv, "mode shapes", err);
    const double gap = 18, pw = 0.5 * (w - gap); /* two panels: the pair the report compares, VP left */
    int pair[2];
    rbs_method_pair_ids(0, pair);
    for (int p = 0; p < 2; p++) {
        const rbs_method_result *mr = rbs_figkit_method(r, pair[p]);
        if (!mr || !mr->criteria.given || !mr->criteria.evaluated[RBS_CRIT_STABILITY])
            continue;
        RBS_FIGKIT_TRY(shapes_panel(cv, x + p * (pw + gap), y, pw, pair[p], &mr->criteria.stability, rows,
                                    rbs_fig_model_topology(r), err));
    }
    return rbs_plot_check(cv, "mode shapes", err);
}
