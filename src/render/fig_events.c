/* fig_events.c — the event comparison table drawn as a figure, with the paper's Table 2 as a reference
 * for a variant that names it ([report] reference = paper-table-2; rbs/fig_events.h). References: the paper, Table 2. */
#include "rbs/fig_events.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/plot.h"

double rbs_fig_events_paper_value(int event, int method)
{
    /* Table 2 of the paper [rad/s]: first critical speed, bifurcation point, oil-film instability */
    static const struct {
        const char *method;
        double v[3];
    } TABLE2[] = {{"vp", {300, 880, 1400}}, {"traditional", {300, 710, 1360}}};
    if (event < 0 || event > RBS_EV_OIL_WHIRL)
        return NAN;
    for (size_t k = 0; k < sizeof TABLE2 / sizeof TABLE2[0]; k++)
        if (!strcmp(TABLE2[k].method, rbs_method_name(method)))
            return TABLE2[k].v[event];
    return NAN;
}

int rbs_fig_events_paper_variant(const rbs_results *r)
{
    return !strcmp(r->reference, "paper-table-2"); /* [report] reference of the variant */
}

static int draw_table(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                      rbs_error *err)
{
    (void)f;
    rbs_figkit_white(cv, x, y, w, h);
    int paper = rbs_fig_events_paper_variant(r);
    static const char *const ROWS[RBS_NEVENTS] = {"first critical speed", "bifurcation point", "oil-film instability",
                                            "linear stability threshold"};
    /* the columns: the pair the report compares (subject VP, reference traditional), their difference, the paper's */
    int pair[2];
    rbs_method_pair_ids(0, pair);
    const rbs_method_info *ia = rbs_method_info_of(pair[0]), *ib = rbs_method_info_of(pair[1]);
    char hd[3][64];
    snprintf(hd[0], sizeof hd[0], "%s − %s", ia->title, ib->short_title);
    snprintf(hd[1], sizeof hd[1], "paper %s", ia->title);
    snprintf(hd[2], sizeof hd[2], "paper %s", ib->short_title);
    const char *head[6] = {"event [rad/s]", ia->title, ib->title, hd[0], hd[1], hd[2]};
    int ncol = paper ? 6 : 4;
    double colw[6];
    colw[0] = w * (paper ? 0.32 : 0.40);
    for (int c = 1; c < ncol; c++)
        colw[c] = (w - colw[0]) / (ncol - 1);
    double rh = fmin(h / (RBS_NEVENTS + 2), 18);
    double cy = y + 4;
    rbs_canvas_save(cv);
    rbs_canvas_set_line_width(cv, 0.6);
    rbs_canvas_set_rgb(cv, 0.13, 0.13, 0.13);
    rbs_canvas_move_to(cv, x, cy);
    rbs_canvas_line_to(cv, x + w, cy);
    rbs_canvas_move_to(cv, x, cy + rh);
    rbs_canvas_line_to(cv, x + w, cy + rh);
    rbs_canvas_move_to(cv, x, cy + rh * (RBS_NEVENTS + 1));
    rbs_canvas_line_to(cv, x + w, cy + rh * (RBS_NEVENTS + 1));
    rbs_canvas_stroke(cv);
    rbs_canvas_restore(cv);
    double cx = x;
    for (int c = 0; c < ncol; c++) {
        rbs_rgb col = c == 1 || c == 2 ? rbs_figkit_method_color(pair[c - 1]) : RBS_FIGKIT_INK;
        char mk[96];
        snprintf(mk, sizeof mk, "<b>%s</b>", head[c]);
        RBS_FIGKIT_TRY(rbs_plot_text(cv, c == 0 ? cx + 3 : cx + colw[c] - 3, cy + rh / 2, mk, RBS_PLOT_LABEL_PT, c == 0 ? 0 : 1, 0.5,
                          0, col, NULL, err));
        cx += colw[c];
    }
    const rbs_method_result *v = rbs_figkit_method(r, pair[0]), *t = rbs_figkit_method(r, pair[1]);
    for (int e = 0; e < RBS_NEVENTS; e++) {
        double ry = cy + rh * (e + 1) + rh / 2;
        double vals[6] = {0, v ? v->events[e].value : NAN, t ? t->events[e].value : NAN, NAN,
                          rbs_fig_events_paper_value(e, pair[0]), rbs_fig_events_paper_value(e, pair[1])};
        vals[3] = vals[1] - vals[2];
        cx = x;
        for (int c = 0; c < ncol; c++) {
            char txt[64];
            if (c == 0)
                snprintf(txt, sizeof txt, "%s", ROWS[e]);
            else if (!isfinite(vals[c]))
                snprintf(txt, sizeof txt, c >= 4 ? "—" : (c == 3 ? "—" : "absent"));
            else if (c == 3) {
                char n[32];
                rbs_plot_format(n, sizeof n, vals[c], 1);
                snprintf(txt, sizeof txt, "%s%s", vals[c] > 0 ? "+" : "", n);
            } else
                rbs_plot_format(txt, sizeof txt, vals[c], c >= 4 ? 0 : 1);
            RBS_FIGKIT_TRY(rbs_plot_text(cv, c == 0 ? cx + 3 : cx + colw[c] - 3, ry, txt, RBS_PLOT_LABEL_PT, c == 0 ? 0 : 1, 0.5, 0,
                              RBS_FIGKIT_INK, NULL, err));
            cx += colw[c];
        }
    }
    return rbs_plot_check(cv, "event table", err);
}

static int expand_table(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    (void)r;
    (void)name;
    return rbs_figkit_add(out, cap, n, RBS_FIG_EVENTS, -1, 0, 0, "events", "Event comparison table", err);
}

static double height_table(const rbs_results *r, const rbs_figure *f, double w)
{
    (void)r;
    (void)f;
    (void)w;
    return 8 + 18 * (RBS_NEVENTS + 1) + 4;
}

const rbs_figure_kind rbs_fig_events_table = {NULL, expand_table, height_table, 0, draw_table, 0};
