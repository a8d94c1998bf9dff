/* fig_coefftab.c — the full 8-coefficient tables a review board reads (issue 23; rbs/fig_coefftab.h): per
 * method, the linearised seal (isotropic Muszynska form) and bearing 2 and 3 oil-film (Capone short bearing)
 * stiffness and damping matrices, F = −K q − C q̇, at the operating range's min, rated, maximum continuous and
 * trip speeds. Method: the stored coefficients of the swept speeds (static equilibrium of each speed),
 * linearly interpolated to each operating speed between the swept speeds around it (rbs_analysis_coeffs_at);
 * the caption names those speeds. Drawn as a table (the layout of the event table, fig_events.c); numbers
 * shortened with an ellipsis where a narrow column cannot hold them. References: doc/method.md §3 (seal, bearing);
 * API 684 (coefficient tables). */
#include "rbs/fig_coefftab.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/figkit.h"
#include "rbs/plot.h"

size_t rbs_fig_coefftab_speeds(const rbs_results *r, double v[4], const char *names[4])
{
    static const char *const N[4] = {"min", "rated", "MCS", "trip"};
    if (!r || !r->operating.given)
        return 0;
    const double s[4] = {r->operating.min, r->operating.rated, r->operating.max, r->operating.trip};
    for (int i = 0; i < 4; i++) {
        v[i] = s[i];
        names[i] = N[i];
    }
    return 4;
}

static int expand_tab(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    double v[4];
    const char *nm[4];
    if (!rbs_fig_coefftab_speeds(r, v, nm))
        return RBS_OK;
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* report order: VP first */
        const int mo = rbs_figkit_report_id(k);
        const rbs_method_result *m = rbs_figkit_method(r, mo);
        if (!m || rbs_figkit_other_method(name, "coefficient-table", mo))
            continue;
        double kk[4], cc[4], lo, hi;
        if (!rbs_analysis_coeffs_at(m, v[0], 1, kk, cc, &lo, &hi))
            continue; /* no linear coefficients stored */
        char id[64], title[200];
        snprintf(id, sizeof id, "coefficient-table-%s", rbs_method_name(mo));
        snprintf(title, sizeof title, "Seal and bearing coefficients at the operating speeds, %s method",
                 rbs_figkit_method_label(mo));
        RBS_FIGKIT_TRY(rbs_figkit_add(out, cap, n, RBS_FIG_COEFF_TABLE, mo, 0, 0, id, title, err));
    }
    return RBS_OK;
}

#define TAB_ROWS (4 * 3)
#define TAB_RH 11.5

static double height_tab(const rbs_results *r, const rbs_figure *f, double w)
{
    (void)r;
    (void)f;
    (void)w;
    return 6 + TAB_RH * (TAB_ROWS + 2) + 6;
}

/* value v / scale in 4 significant digits ("—" when not finite) */
static void fmt(char *buf, size_t n, double v, double scale)
{
    if (!isfinite(v))
        snprintf(buf, n, "—");
    else {
        double x = v / scale;
        if (fabs(x) < 5e-5)
            x = 0.0;
        snprintf(buf, n, "%.4g", x);
    }
}

static int draw_tab(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                    rbs_error *err)
{
    (void)h;
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    double v[4];
    const char *nm[4];
    if (!m || !rbs_fig_coefftab_speeds(r, v, nm))
        return rbs_error_set(err, RBS_EINVAL, "coefficient table: no operating range");
    rbs_figkit_white(cv, x, y, w, h);
    static const char *const HEAD[10] = {"speed [rad/s]", "element", "k<sub>xx</sub>", "k<sub>xy</sub>",
                                         "k<sub>yx</sub>", "k<sub>yy</sub>", "c<sub>xx</sub>", "c<sub>xy</sub>",
                                         "c<sub>yx</sub>", "c<sub>yy</sub>"};
    static const char *const EL[3] = {"seal", "bearing 2", "bearing 3"};
    double colw[10];
    colw[0] = w * 0.15;
    colw[1] = w * 0.13;
    for (int c = 2; c < 10; c++)
        colw[c] = (w - colw[0] - colw[1]) / 8;
    const double pt = w >= RBS_FIGURE_NARROW_PT ? RBS_PLOT_LABEL_PT : RBS_PLOT_TICK_PT - 1;
    double cy = y + 6;
    /* two header lines: the units over the k and c blocks, then the names */
    double cx = x + colw[0] + colw[1];
    RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, cx + 2 * colw[2], cy + TAB_RH / 2, "<b>stiffness [MN/m]</b>", pt, 4 * colw[2] - 4, 0.5,
                                     0.5, RBS_FIGKIT_INK, err));
    RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, cx + 6 * colw[2], cy + TAB_RH / 2, "<b>damping [kN s/m]</b>", pt, 4 * colw[2] - 4, 0.5,
                                     0.5, RBS_FIGKIT_INK, err));
    cy += TAB_RH;
    cx = x;
    for (int c = 0; c < 10; c++) {
        char mk[96];
        snprintf(mk, sizeof mk, "<b>%s</b>", HEAD[c]);
        RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, c < 2 ? cx + 3 : cx + colw[c] - 3, cy + TAB_RH / 2, mk, pt, colw[c] - 4,
                                         c < 2 ? 0 : 1, 0.5, RBS_FIGKIT_INK, err));
        cx += colw[c];
    }
    cy += TAB_RH;
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.6);
    rbs_canvas_set_rgb(cv, 0.13, 0.13, 0.13);
    rbs_canvas_move_to(cv, x, y + 6);
    rbs_canvas_line_to(cv, x + w, y + 6);
    for (int g = 0; g <= 4; g++) {
        rbs_canvas_set_line_width(cv, g == 0 || g == 4 ? 0.6 : 0.3);
        rbs_canvas_move_to(cv, x, cy + g * 3 * TAB_RH);
        rbs_canvas_line_to(cv, x + w, cy + g * 3 * TAB_RH);
        rbs_canvas_stroke(cv);
    }
    rbs_canvas_restore(cv);
    const rbs_rgb col = rbs_figkit_method_color(f->method);
    for (int s = 0; s < 4; s++)
        for (int e = 0; e < 3; e++) {
            double kk[4], cc[4], lo, hi;
            rbs_analysis_coeffs_at(m, v[s], e, kk, cc, &lo, &hi);
            const double ry = cy + (s * 3 + e) * TAB_RH + TAB_RH / 2;
            cx = x;
            for (int c = 0; c < 10; c++) {
                char txt[64] = "";
                if (c == 0 && e == 0) {
                    char sp[32];
                    rbs_figkit_fmt_speed(sp, sizeof sp, v[s]);
                    snprintf(txt, sizeof txt, "%s %s", nm[s], sp);
                } else if (c == 1)
                    snprintf(txt, sizeof txt, "%s", EL[e]);
                else if (c >= 2 && c < 6)
                    fmt(txt, sizeof txt, kk[c - 2], 1e6);
                else if (c >= 6)
                    fmt(txt, sizeof txt, cc[c - 6], 1e3);
                if (txt[0])
                    RBS_FIGKIT_TRY(rbs_plot_text_fit(cv, c < 2 ? cx + 3 : cx + colw[c] - 3, ry, txt, pt, colw[c] - 4,
                                                     c < 2 ? 0 : 1, 0.5, c == 0 ? col : RBS_FIGKIT_INK, err));
                cx += colw[c];
            }
        }
    return rbs_plot_check(cv, "coefficient table", err);
}

const rbs_figure_kind rbs_fig_coefftab_table = {NULL, expand_tab, height_tab, 0, draw_tab, 0};
