/* report_cases.c — the review-case matrix and the wear margin at the head of the verdict page
 * (doc/method.md §8.1, §8.2).
 *
 * The design verdict of a pump is over the cases it meets in service: the matrix lists each case (the variant
 * as written first) with PASS/FAIL per method and its tightest criterion; the design verdict passes only
 * when every case passes (rbs_cases_design_verdict), and the case that decides it is named. The wear margin
 * says how far the seal clearance may grow before the synchronous orbit at trip speed loses stability, and
 * before the smallest linear log decrement over the operating speeds reaches its requirement. */
#include "rbs/report_cases.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/canvas.h"
#include "rbs/cases.h"
#include "rbs/figkit.h"
#include "rbs/plot.h"

/* ---- charts: categories against speed, drawn with the figures' plotting layer and replayed into the page ---- */

typedef struct chart_row {
    char label[96];
    double lo[RBS_NMETHODS], hi[RBS_NMETHODS]; /* [RBS_METHOD_*]: a bar from lo to hi, a point when equal; NAN: none; lo = -inf: a
                            bar from the axis' start to hi */
} chart_row;

static int chart_draw(rbs_canvas *cv, double w, double h, const rbs_results *r, const chart_row *rows, size_t n,
                      const double base[RBS_NMETHODS], const char *title, rbs_error *err)
{
    rbs_figkit_white(cv, 0, 0, w, h);
    double y = 0, hh = h;
    int pair[2]; /* the legend: the pair the report compares, VP first */
    rbs_method_pair_ids(0, pair);
    const char *labels[2] = {rbs_figkit_method_label(pair[0]), rbs_figkit_method_label(pair[1])};
    rbs_series_style styles[2] = {rbs_figkit_method_style(pair[0]), rbs_figkit_method_style(pair[1])};
    RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, 0, &y, w, &hh, labels, styles, 2, err));
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        for (int m = 0; m < RBS_NMETHODS; m++) {
            if (isfinite(rows[i].lo[m]) && rows[i].lo[m] < lo) lo = rows[i].lo[m];
            if (isinf(rows[i].lo[m]) && isfinite(rows[i].hi[m]) && rows[i].hi[m] < lo) lo = rows[i].hi[m];
            if (isfinite(rows[i].hi[m]) && rows[i].hi[m] > hi) hi = rows[i].hi[m];
        }
    if (r->operating.given) {
        lo = fmin(lo, r->operating.min);
        hi = fmax(hi, r->operating.trip);
    }
    if (!(hi > lo)) {
        lo = isfinite(lo) ? lo - 10 : r->start;
        hi = isfinite(hi) ? hi + 10 : r->stop;
    }
    const double pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
    rbs_plot_nice_range(&lo, &hi);
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, 0, y, w, hh);
    rbs_plot_axes_range(&ax, lo, hi, 0, (double)n);
    ax.y.hidden = 1;
    rbs_plot_axes_labels(&ax, "Ω [rad/s]", "", title);
    RBS_FIGKIT_TRY(rbs_plot_axes_layout(&ax, err));
    rbs_plot_axes_grid(&ax);
    RBS_FIGKIT_TRY(rbs_figkit_operating(&ax, r, err));
    rbs_plot_clip(&ax);
    for (int m = 0; m < RBS_NMETHODS; m++)
        if (base && isfinite(base[m])) { /* the variant as written */
            double bx[2] = {base[m], base[m]}, by[2] = {0, (double)n};
            rbs_series_style bs = rbs_figkit_method_style(m);
            bs.marker = RBS_MARK_NONE;
            bs.line_width = 0.6;
            bs.dashed = 1;
            rbs_plot_line(&ax, bx, by, 2, 1, &bs);
        }
    for (size_t i = 0; i < n; i++) {
        const double yc = (double)(n - i) - 0.5;
        for (int k = 0; k < rbs_figkit_nmethods(); k++) {
            const int m = rbs_figkit_draw_id(k);
            const double yy = yc + (rbs_figkit_rank(m) == 0 ? 0.0 : -0.26); /* below the row's label */
            rbs_series_style st = rbs_figkit_method_style(m);
            if (!isnan(rows[i].lo[m]) && isfinite(rows[i].hi[m]) && rows[i].lo[m] != rows[i].hi[m]) {
                double bx[2] = {isinf(rows[i].lo[m]) ? ax.x.min : rows[i].lo[m], rows[i].hi[m]}, by[2] = {yy, yy};
                rbs_series_style bar = st;
                bar.marker = RBS_MARK_NONE;
                bar.line_width = 4.0;
                bar.dashed = 0;
                bar.alpha = 0.75;
                rbs_plot_line(&ax, bx, by, 2, 1, &bar);
            }
            st.marker_size = 4.0;
            for (int e = 0; e < 2; e++) {
                const double v = e ? rows[i].hi[m] : rows[i].lo[m];
                if (isfinite(v) && !(e == 0 && isinf(rows[i].lo[m])))
                    rbs_plot_scatter(&ax, &v, &yy, 1, 1, &st);
            }
        }
    }
    rbs_plot_unclip(&ax);
    for (size_t i = 0; i < n; i++)
        RBS_FIGKIT_TRY(rbs_plot_label(&ax, ax.plot.x + 3, rbs_plot_py(&ax, (double)(n - i) - 0.04), rows[i].label,
                                      RBS_PLOT_TICK_PT, 0, 0, RBS_FIGKIT_MUTED, NULL, err));
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    return rbs_plot_check(cv, "case chart", err);
}

/* A numbered figure at the cursor: drawn by draw(cv, w, h, ctx) into a recording, replayed into the page,
 * with its outline entry under "Figures" and its caption (the report's figures do the same, report.c). */
typedef int (*figure_draw_fn)(rbs_canvas *cv, double w, double h, const void *ctx, rbs_error *err);

static void figure_at_cursor(rbs_report_ctx *c, double h, figure_draw_fn draw, const void *ctx, const char *outline,
                             const char *caption)
{
    rbs_pdfdoc *d = &c->doc;
    if (d->st)
        return;
    const double w = RBS_REPORT_TEXT_W;
    rbs_pdfdoc_ensure(d, h + 40);
    rbs_canvas *rec = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    int st = rbs_canvas_new_record(w, h, &rec, &e);
    if (st == RBS_OK)
        st = draw(rec, w, h, ctx, &e);
    if (st == RBS_OK)
        st = rbs_canvas_replay(rec, d->pdf, d->page, d->fonts, RBS_REPORT_MARGIN_L, d->page_h - d->y - h, &e);
    rbs_canvas_free(rec);
    if (st != RBS_OK) {
        d->st = rbs_error_set(d->err, st, "%s: %s", outline, e.msg);
        return;
    }
    if (rbs_report_text_figure_outline(c, outline))
        return;
    char lead[32];
    d->y += h + 4;
    snprintf(lead, sizeof lead, "Figure %d.", c->fig_no);
    rbs_pdfdoc_para_box(d, RBS_REPORT_MARGIN_L, RBS_REPORT_TEXT_W, lead, caption, 8.5);
    rbs_pdfdoc_gap(d, 4);
    if (c->info)
        c->info->n_figures++;
}

typedef struct chart_ctx {
    const rbs_results *r;
    const chart_row *rows;
    size_t n;
    const double *base;
    const char *title;
} chart_ctx;

static int chart_cb(rbs_canvas *cv, double w, double h, const void *ctx, rbs_error *err)
{
    const chart_ctx *k = ctx;
    return chart_draw(cv, w, h, k->r, k->rows, k->n, k->base, k->title, err);
}

/* A chart of rows against speed as a numbered figure at the cursor. */
static void chart(rbs_report_ctx *c, const chart_row *rows, size_t n, const double base[RBS_NMETHODS], const char *title,
                  const char *outline, const char *caption)
{
    if (n == 0)
        return;
    const chart_ctx k = {c->r, rows, n, base, title};
    figure_at_cursor(c, 52.0 + 22.0 * (double)n, chart_cb, &k, outline, caption);
}

static const char *word(int v)
{
    return v > 0 ? "PASS" : v == 0 ? "FAIL" : "—";
}

/* "PASS — log dec. 0.080 (≥ 0.100)" */
static void cell(char *b, size_t n, const rbs_case_row *r, int m)
{
    if (!r->ok) {
        snprintf(b, n, "error");
        return;
    }
    snprintf(b, n, "%s%s%s", word(r->verdict[m]), r->tightest[m][0] ? ": " : "", r->tightest[m]);
}

static void matrix(rbs_report_ctx *c)
{
    const rbs_case_row *rows = c->x->cases;
    const size_t n = c->x->n_cases;
    char b[640];
    int gv = -1, gt = -1, pair[2]; /* the pair the report compares: VP, traditional */
    rbs_method_pair_ids(0, pair);
    const int dv = rbs_cases_design_verdict(rows, n, pair[0], &gv), dt = rbs_cases_design_verdict(rows, n, pair[1], &gt);
    snprintf(b, sizeof b,
             "over %zu review cases: %s %s%s%s%s, %s %s%s%s%s. It passes only if every case passes; the "
             "governing case is the failing case with the least headroom or, when all pass, the case closest to "
             "failing. The criterion table below is the variant's as written (%s); each further case's table follows "
             "on a page of its own, the governing case's first (and in cases/<case>/report.pdf).",
             n, rbs_figkit_method_label(pair[0]), word(dv), gv >= 0 ? " (governing case " : "",
             gv >= 0 ? rows[gv].c.name : "", gv >= 0 ? ")" : "", rbs_figkit_method_label(pair[1]), word(dt), gt >= 0 ? " (governing case " : "", gt >= 0 ? rows[gt].c.name : "", gt >= 0 ? ")" : "",
             rows[0].c.name);
    rbs_pdfdoc_para_lead(&c->doc, "Design verdict", b, 9.5, 0);
    rbs_pdfdoc_gap(&c->doc, 2);
    rbs_pdfdoc_table t = {.ncol = 4, .size = 8};
    const char *const H[4] = {"case", "what it stands for", rbs_figkit_method_label(pair[0]),
                              rbs_figkit_method_label(pair[1])};
    for (int k = 0; k < 4; k++)
        t.head[k] = H[k];
    t.w[0] = 64;
    t.w[1] = 170;
    t.w[2] = 124;
    t.w[3] = RBS_REPORT_TEXT_W - 358;
    char lead[32];
    snprintf(lead, sizeof lead, "Table %d.", ++c->tab_no);
    rbs_pdfdoc_table_begin(&c->doc, &t, lead, "Review cases: verdict and tightest criterion per method.");
    for (size_t i = 0; i < n; i++) {
        char what[320] = "", v[200], tr[200];
        const rbs_variant_case *k = &rows[i].c;
        if (k->sens_input)
            continue; /* the sensitivity pairs have their own table */
        if (k->note[0])
            snprintf(what, sizeof what, "%s", k->note);
        for (size_t q = 0; q < k->n && !k->note[0]; q++) {
            const size_t L = strlen(what);
            snprintf(what + L, sizeof what - L, "%s%s = %s", q ? ", " : "", k->over[q].key, k->over[q].value);
        }
        if (!rows[i].ok)
            snprintf(what, sizeof what, "failed: %.200s", rows[i].error);
        else if (rows[i].informative) {
            const size_t L = strlen(what);
            snprintf(what + L, sizeof what - L, "%s", strstr(what, "informative") ? "" : " (informative, not judged)");
        }
        cell(v, sizeof v, &rows[i], pair[0]);
        cell(tr, sizeof tr, &rows[i], pair[1]);
        const char *cells[4] = {k->name, what, v, tr};
        rbs_pdfdoc_table_row_wrap(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    /* the located loss of synchronous stability per case against the operating range */
    chart_row *cr = calloc(n, sizeof *cr);
    size_t nc = 0;
    for (size_t i = 0; cr && i < n; i++) {
        if (rows[i].c.sens_input)
            continue;
        snprintf(cr[nc].label, sizeof cr[nc].label, "%s%s", rows[i].c.name, rows[i].ok ? "" : " (failed)");
        for (int m = 0; m < RBS_NMETHODS; m++) { /* a bar from the axis' start to the loss */
            cr[nc].hi[m] = rows[i].ok ? rows[i].loss[m] : NAN;
            cr[nc].lo[m] = isfinite(cr[nc].hi[m]) ? -INFINITY : NAN;
        }
        nc++;
    }
    if (cr)
        chart(c, cr, nc, NULL, "located loss of synchronous stability per case", "Loss of synchronous stability per case",
              "The located loss of synchronous stability (Floquet: max |μ| = 1 of the synchronous orbit) of each review "
              "case and method against the operating range (shaded: minimum to maximum continuous speed; dashed: trip "
              "speed). A case without a marker keeps its synchronous orbit over the whole sweep.");
    free(cr);
}

static void wear_text(char *b, size_t n, const char *kind, double f, const char *what)
{
    if (!strcmp(kind, "found"))
        snprintf(b, n, "%s at %.2f× the as-new clearance", what, f);
    else if (!strcmp(kind, "above"))
        snprintf(b, n, "%s beyond %.2f× (not reached up to there)", what, f);
    else if (!strcmp(kind, "as-new"))
        snprintf(b, n, "%s already as new", what);
    else
        snprintf(b, n, "%s: not determined", what);
}

static void wear(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    int any = 0;
    for (size_t m = 0; m < r->n_methods; m++)
        any |= r->methods[m].present && r->methods[m].wear_computed;
    if (!any)
        return;
    rbs_pdfdoc_gap(&c->doc, 3);
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* report order: VP first */
        const rbs_method_result *mr = rbs_figkit_method(r, rbs_figkit_report_id(k));
        if (!mr || !mr->wear_computed)
            continue;
        char a[200], l[200], b[700], mu[64] = "";
        wear_text(a, sizeof a, mr->wear_orbit_kind, mr->wear_orbit_factor,
                  "the synchronous orbit at trip speed loses stability (max |μ| = 1)");
        wear_text(l, sizeof l, mr->wear_linear_kind, mr->wear_linear_factor,
                  "the smallest log decrement over the operating speeds reaches its requirement");
        if (isfinite(mr->wear_orbit_mu_new))
            snprintf(mu, sizeof mu, " (max |μ| %.3f as new)", mr->wear_orbit_mu_new);
        snprintf(b, sizeof b, "%s%s; %s.%s%s", a, mu, l, mr->wear_reason[0] ? " " : "", mr->wear_reason);
        char lead[64];
        snprintf(lead, sizeof lead, "Seal wear margin, %s:", mr->title);
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 0);
    }
    rbs_pdfdoc_para(&c->doc,
                    "Wear margin: the seal clearance grown by a factor with everything else as written (the VP "
                    "samples and the traditional constants kept), the orbit found by shooting at each factor and the "
                    "factor bisected to 0.001 (doc/method.md §8.2).",
                    8.5);
    rbs_pdfdoc_gap(&c->doc, 4);
}

/* "327.7 rad/s (3129 rpm)", "—" */
static void speed_text(char *b, size_t n, double w)
{
    if (isfinite(w))
        snprintf(b, n, "%.1f rad/s (%.0f rpm)", w, w * 60.0 / (2.0 * M_PI));
    else
        snprintf(b, n, "—");
}

/* Wet (as written, worn) against dry critical speeds, and the seal's Lomakin stiffness as new and worn. */
static void wet_dry(rbs_report_ctx *c)
{
    const rbs_case_row *rows = c->x->cases;
    const size_t n = c->x->n_cases;
    const rbs_case_row *dry = NULL, *worn = NULL;
    for (size_t i = 1; i < n; i++) {
        if (rows[i].informative && rows[i].ok && !dry)
            dry = &rows[i];
        if (!strcmp(rows[i].c.name, "worn") && rows[i].ok)
            worn = &rows[i];
    }
    if (!dry && !worn)
        return;
    rbs_pdfdoc_table t = {.ncol = 5, .size = 8};
    int pair[2]; /* the column pairs: the pair the report compares, VP first */
    rbs_method_pair_ids(0, pair);
    char hb[4][48];
    for (int k = 0; k < 4; k++)
        snprintf(hb[k], sizeof hb[k], "%s, %s", rbs_method_info_of(pair[k / 2])->short_title, k % 2 ? "linearised" : "sweep");
    const char *const H[5] = {"case", hb[0], hb[1], hb[2], hb[3]};
    for (int k = 0; k < 5; k++)
        t.head[k] = H[k];
    t.w[0] = 110;
    for (int k = 1; k < 5; k++)
        t.w[k] = (RBS_REPORT_TEXT_W - 110) / 4;
    char lead[32];
    snprintf(lead, sizeof lead, "Table %d.", ++c->tab_no);
    rbs_pdfdoc_table_begin(&c->doc, &t, lead,
                           "Wet and dry first critical speeds: from the sweep (peak of the 1× response) and from the "
                           "model linearised at the static equilibrium; dry: no seal force; — none in the sweep.");
    const rbs_case_row *list[3] = {&rows[0], worn, dry};
    static const char *const what[3] = {"wet, as written", "wet, worn", "dry (no seal)"};
    for (int i = 0; i < 3; i++) {
        if (!list[i])
            continue;
        char name[128], a[64], al[64], b[64], bl[64];
        snprintf(name, sizeof name, "%s: %s", list[i]->c.name, what[i]);
        speed_text(a, sizeof a, list[i]->critical[pair[0]]);
        speed_text(al, sizeof al, list[i]->linear_critical[pair[0]]);
        speed_text(b, sizeof b, list[i]->critical[pair[1]]);
        speed_text(bl, sizeof bl, list[i]->linear_critical[pair[1]]);
        const char *cells[5] = {name, a, al, b, bl};
        rbs_pdfdoc_table_row_wrap(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    /* the Lomakin stiffness the seal adds at rated speed, and what the worn case keeps of it */
    char s[600] = "";
    for (int o = 0; o < rbs_figkit_nmethods(); o++) { /* report order: VP first */
        const int m = rbs_figkit_report_id(o);
        const double k0 = rows[0].seal_k_rated[m], kw = worn ? worn->seal_k_rated[m] : NAN;
        if (!isfinite(k0))
            continue;
        const size_t L = strlen(s);
        if (isfinite(kw) && k0 > 0)
            snprintf(s + L, sizeof s - L, "%s%s %.3g MN/m as written, the worn case keeps %.0f %% (%.3g MN/m)",
                     L ? "; " : "", rbs_figkit_method_label(m), k0 * 1e-6, 100.0 * kw / k0, kw * 1e-6);
        else
            snprintf(s + L, sizeof s - L, "%s%s %.3g MN/m as written", L ? "; " : "",
                     rbs_figkit_method_label(m), k0 * 1e-6);
    }
    if (s[0]) {
        char b[700];
        snprintf(b, sizeof b, "the seal's direct stiffness K at the swept speed nearest the rated speed: %s.", s);
        rbs_pdfdoc_para_lead(&c->doc, "Lomakin stiffness:", b, 9.5, 0);
    }
}

/* The sensitivity pairs: per input and method, the located loss of synchronous stability and the tightest
 * headroom at −step and +step against the variant as written, inputs ordered by the larger swing of the
 * loss (a tornado in numbers). */
static void sensitivity(rbs_report_ctx *c)
{
    const rbs_case_row *rows = c->x->cases;
    const size_t n = c->x->n_cases;
    const rbs_case_row *lo[RBS_NSENS] = {0}, *hi[RBS_NSENS] = {0};
    int any = 0;
    for (size_t i = 1; i < n; i++) {
        const int q = rows[i].c.sens_input - 1;
        if (q < 0 || q >= RBS_NSENS || !rows[i].ok)
            continue;
        *(rows[i].c.sens_sign < 0 ? &lo[q] : &hi[q]) = &rows[i];
        any = 1;
    }
    if (!any)
        return;
    int order[RBS_NSENS];
    double swing[RBS_NSENS];
    int no = 0;
    for (int q = 0; q < RBS_NSENS; q++) {
        if (!lo[q] && !hi[q])
            continue;
        double s = 0;
        for (int m = 0; m < 2; m++) {
            const double a = lo[q] ? lo[q]->loss[m] : NAN, b = hi[q] ? hi[q]->loss[m] : NAN;
            const double w = fabs((isfinite(b) ? b : rows[0].loss[m]) - (isfinite(a) ? a : rows[0].loss[m]));
            if (isfinite(w) && w > s)
                s = w;
        }
        int k = no++;
        while (k > 0 && swing[k - 1] < s) { /* by swing, largest first */
            swing[k] = swing[k - 1];
            order[k] = order[k - 1];
            k--;
        }
        swing[k] = s;
        order[k] = q;
    }
    rbs_pdfdoc_table t = {.ncol = 5, .size = 8};
    int pair[2]; /* the column pairs: the pair the report compares, VP first */
    rbs_method_pair_ids(0, pair);
    char hd[4][48];
    for (int k = 0; k < 4; k++)
        snprintf(hd[k], sizeof hd[k], k % 2 ? "%s tightest −/+" : "%s loss −/+ [rad/s]",
                 rbs_method_info_of(pair[k / 2])->short_title);
    const char *const H[5] = {"input", hd[0], hd[1], hd[2], hd[3]};
    for (int k = 0; k < 5; k++)
        t.head[k] = H[k];
    t.w[0] = 78; /* the others 101 pt: "trad. loss −/+ [rad/s]" fits (issue 23: no text outside its box) */
    for (int k = 1; k < 5; k++)
        t.w[k] = (RBS_REPORT_TEXT_W - 78) / 4;
    char lead[32], cap[400];
    snprintf(lead, sizeof lead, "Table %d.", ++c->tab_no);
    snprintf(cap, sizeof cap,
             "Sensitivity (a tornado, largest swing first): the located loss of synchronous stability and the "
             "headroom of the tightest criterion with each input lowered / raised (as written: %s %.1f, "
             "%s %.1f rad/s; trip %.1f rad/s).",
             rbs_figkit_method_label(pair[0]), rows[0].loss[pair[0]], rbs_figkit_method_label(pair[1]),
             rows[0].loss[pair[1]], c->r->operating.trip);
    rbs_pdfdoc_table_begin(&c->doc, &t, lead, cap);
    for (int k = 0; k < no; k++) {
        const int q = order[k];
        char cell[4][96];
        for (int p = 0, j = 0; p < 2; p++, j += 2) {
            const int m = pair[p];
            char a[32] = "—", b[32] = "—", ha[32] = "—", hb[32] = "—";
            if (lo[q] && isfinite(lo[q]->loss[m]))
                snprintf(a, sizeof a, "%.1f", lo[q]->loss[m]);
            if (hi[q] && isfinite(hi[q]->loss[m]))
                snprintf(b, sizeof b, "%.1f", hi[q]->loss[m]);
            if (lo[q] && isfinite(lo[q]->headroom[m]))
                snprintf(ha, sizeof ha, "%+.3f", lo[q]->headroom[m]);
            if (hi[q] && isfinite(hi[q]->headroom[m]))
                snprintf(hb, sizeof hb, "%+.3f", hi[q]->headroom[m]);
            snprintf(cell[j], sizeof cell[j], "%s / %s", a, b);
            snprintf(cell[j + 1], sizeof cell[j + 1], "%s / %s", ha, hb);
        }
        const char *cells[5] = {rbs_variant_sens_name(q), cell[0], cell[1], cell[2], cell[3]};
        rbs_pdfdoc_table_row_wrap(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    chart_row tr[RBS_NSENS];
    for (int k = 0; k < no; k++) {
        const int q = order[k];
        snprintf(tr[k].label, sizeof tr[k].label, "%s (lowered / raised)", rbs_variant_sens_name(q));
        for (int m = 0; m < RBS_NMETHODS; m++) {
            tr[k].lo[m] = lo[q] ? lo[q]->loss[m] : NAN;
            tr[k].hi[m] = hi[q] ? hi[q]->loss[m] : NAN;
        }
    }
    double base[RBS_NMETHODS];
    for (int m = 0; m < RBS_NMETHODS; m++)
        base[m] = rows[0].loss[m];
    chart(c, tr, (size_t)no, base, "sensitivity of the located loss of synchronous stability", "Sensitivity (tornado)",
          "Tornado: the located loss of synchronous stability with each input lowered and raised (the bar spans the two "
          "speeds), largest swing on top; dashed: the variant as written; shaded: the operating range.");
}

/* ---- overlays: one curve per case against speed, a panel per method ---- */

enum { OV_LOGDEC = 0, OV_MU = 1, OV_AMP = 2, OV_BODE = 3, NOV = 4 };

/* the value of overlay k at speed i of method result mr (NAN where there is none) */
static double ov_value(int k, const rbs_method_result *mr, size_t i)
{
    const rbs_speed_result *s = &mr->speeds[i];
    switch (k) {
    case OV_LOGDEC: {
        if (!mr->modes || mr->modes[i].n == 0)
            return NAN;
        double lo = INFINITY;
        for (size_t q = 0; q < mr->modes[i].n; q++)
            lo = fmin(lo, mr->modes[i].logdec[q]);
        return lo;
    }
    case OV_MU: return s->floquet_status == RBS_FLOQ_OK && s->floquet_period == 1 ? s->floquet_max_abs : NAN;
    case OV_AMP: return s->outcome == RBS_OUTCOME_OK ? fmax(s->amplitude[0], s->amplitude[1]) : NAN;
    default: return s->lin_amp[1];
    }
}

static int overlay_draw(rbs_canvas *cv, double w, double h, const rbs_results *r, const rbs_case_row *rows,
                        const size_t *use, size_t nu, int k, rbs_error *err)
{
    static const char *const YL[NOV] = {"smallest δ", "max |μ|", "p-p / diametral clearance", "|Y<sub>1</sub>| / C"};
    rbs_figkit_white(cv, 0, 0, w, h);
    const char *labels[RBS_MAX_CASES + 1];
    rbs_series_style styles[RBS_MAX_CASES + 1];
    for (size_t j = 0; j < nu; j++) {
        labels[j] = rows[use[j]].c.name;
        styles[j] = (rbs_series_style){rbs_plot_viridis(nu > 1 ? 0.9 * (double)j / (double)(nu - 1) : 0.0), 1.0,
                                       0, RBS_MARK_NONE, 0, 0, 1.0};
    }
    double y = 0, hh = h;
    RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, 0, &y, w, &hh, labels, styles, nu, err));
    const double req = k == OV_LOGDEC ? r->criteria.min_log_decrement
                       : k == OV_MU   ? 1.0
                       : k == OV_AMP  ? r->criteria.max_amplitude_ratio
                                      : NAN;
    for (int p = 0; p < rbs_figkit_nmethods(); p++) {
        const int m = rbs_figkit_report_id(p); /* report order: VP first */
        double lo = INFINITY, hi = -INFINITY;
        for (size_t j = 0; j < nu; j++) {
            const rbs_method_result *mr = rbs_results_method(rows[use[j]].res, m);
            for (size_t i = 0; mr && i < mr->n_speeds; i++) {
                const double v = ov_value(k, mr, i);
                if (isfinite(v)) {
                    lo = fmin(lo, v);
                    hi = fmax(hi, v);
                }
            }
        }
        if (isfinite(req)) {
            lo = fmin(lo, req);
            hi = fmax(hi, req);
        }
        if (!(hi > lo)) {
            lo = isfinite(lo) ? lo - 1 : 0;
            hi = isfinite(hi) ? hi + 1 : 1;
        }
        if (k == OV_LOGDEC && lo < -0.5) /* the decrements fall steeply past the threshold: keep 0.08 vs 0.19 apart */
            lo = -0.5;
        if (k == OV_LOGDEC && hi > 1.5)
            hi = 1.5;
        char title[120];
        snprintf(title, sizeof title, "(%c) %s", 'a' + p, p ? "traditional" : "VP");
        rbs_axes ax;
        const double ph = 0.5 * hh;
        RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, (rbs_box){0, y + p * ph, w, ph}, r, lo, hi, YL[k], title, err));
        rbs_plot_clip(&ax);
        if (isfinite(req)) {
            double rx[2] = {ax.x.min, ax.x.max}, ry[2] = {req, req};
            rbs_series_style rs = {{0.75, 0.1, 0.1}, 0.8, 1, RBS_MARK_NONE, 0, 0, 1.0};
            rbs_plot_line(&ax, rx, ry, 2, 1, &rs);
        }
        for (size_t j = 0; j < nu; j++) {
            const rbs_method_result *mr = rbs_results_method(rows[use[j]].res, m);
            if (!mr || !mr->n_speeds)
                continue;
            double *xy = malloc(2 * mr->n_speeds * sizeof *xy);
            if (!xy) {
                rbs_plot_unclip(&ax);
                return rbs_error_set(err, RBS_ENOMEM, "out of memory drawing the case overlays");
            }
            for (size_t i = 0; i < mr->n_speeds; i++) {
                xy[2 * i] = mr->speeds[i].speed;
                double v = ov_value(k, mr, i);
                if (k == OV_BODE && mr->floquet.computed && isfinite(mr->floquet.ev.value) &&
                    mr->speeds[i].speed > mr->floquet.ev.value)
                    v = NAN; /* no smooth response drawn past the loss of the synchronous orbit */
                xy[2 * i + 1] = v;
            }
            rbs_plot_line(&ax, xy, xy + 1, mr->n_speeds, 2, &styles[j]);
            free(xy);
        }
        rbs_plot_unclip(&ax);
        RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    }
    return rbs_plot_check(cv, "case overlay", err);
}

typedef struct overlay_ctx {
    const rbs_results *r;
    const rbs_case_row *rows;
    const size_t *use;
    size_t nu;
    int k;
} overlay_ctx;

static int overlay_cb(rbs_canvas *cv, double w, double h, const void *ctx, rbs_error *err)
{
    const overlay_ctx *o = ctx;
    return overlay_draw(cv, w, h, o->r, o->rows, o->use, o->nu, o->k, err);
}

/* The four overlays of the cases with results (sensitivity pairs left out). */
static void overlays(rbs_report_ctx *c)
{
    const rbs_case_row *rows = c->x->cases;
    size_t use[RBS_MAX_CASES + 1], nu = 0;
    for (size_t i = 0; i < c->x->n_cases && nu < RBS_MAX_CASES + 1; i++)
        if (rows[i].ok && rows[i].res && !rows[i].c.sens_input)
            use[nu++] = i;
    if (nu < 2)
        return;
    static const char *const OUT[NOV] = {"Cases: smallest log decrement", "Cases: max |μ| of the synchronous orbit",
                                         "Cases: amplitude over clearance", "Cases: unbalance response"};
    static const char *const CAP[NOV] = {
        "Smallest log decrement of the linearised model against speed, one curve per review case, with the "
        "requirement (red dashed); the axis is cut at −0.5 and 1.5.",
        "Largest Floquet multiplier modulus of the synchronous (period-1) orbit against speed, one curve per case, "
        "with |μ| = 1 (red dashed): the orbit is stable below the line.",
        "Largest peak-to-peak disk displacement over the diametral seal clearance against speed, one curve per case, "
        "with the amplitude limit (red dashed).",
        "Linear 1× unbalance response of the disk |Y1|/C against speed, one curve per case, drawn up to each case's "
        "located loss of synchronous stability (past it the rotor does not run on that response)."};
    for (int k = 0; k < NOV && !c->doc.st; k++) {
        const overlay_ctx oc = {c->r, rows, use, nu, k};
        figure_at_cursor(c, 292, overlay_cb, &oc, OUT[k], CAP[k]);
    }
}

void rbs_report_cases_tables(rbs_report_ctx *c)
{
    if (!c->x || !c->x->cases || !c->x->n_cases)
        return;
    overlays(c);
    const rbs_results *r0 = c->r;
    const rbs_report_extra *x0 = c->x;
    /* the governing cases' tables first (VP's, then traditional's), then the others in the matrix's order */
    size_t order[RBS_MAX_CASES + 1], no = 0;
    int gv = -1, gt = -1, pair[2]; /* the pair the report compares: VP's governing case first */
    rbs_method_pair_ids(0, pair);
    rbs_cases_design_verdict(x0->cases, x0->n_cases, pair[0], &gv);
    rbs_cases_design_verdict(x0->cases, x0->n_cases, pair[1], &gt);
    if (gv > 0)
        order[no++] = (size_t)gv;
    if (gt > 0 && gt != gv)
        order[no++] = (size_t)gt;
    for (size_t i = 1; i < x0->n_cases && no < RBS_MAX_CASES + 1; i++)
        if ((int)i != gv && (int)i != gt)
            order[no++] = i;
    for (size_t k = 0; k < no && !c->doc.st; k++) {
        const size_t i = order[k];
        const rbs_case_row *row = &x0->cases[i];
        if (!row->ok || !row->res || row->c.sens_input)
            continue;
        rbs_pdfdoc_new_page(&c->doc);
        char t[160];
        snprintf(t, sizeof t, "Case %s: design-review verdict%s", row->c.name,
                 (int)i == gv && (int)i == gt ? " (governing case)"
                 : (int)i == gv               ? " (governing case of VP)"
                 : (int)i == gt               ? " (governing case of the traditional method)"
                                              : "");
        rbs_report_text_outline(c, NULL, t, 0, NULL);
        rbs_pdfdoc_text(&c->doc, c->doc.bold, 12, RBS_REPORT_MARGIN_L, c->doc.y, t);
        c->doc.y += 18;
        if (row->c.note[0])
            rbs_pdfdoc_para(&c->doc, row->c.note, 9.5);
        c->r = row->res;
        c->x = NULL; /* the case's own verdict: no matrix inside it */
        rbs_report_text_verdict_body(c);
        c->r = r0;
        c->x = x0;
    }
}

void rbs_report_cases_matrix(rbs_report_ctx *c)
{
    if (c->x && c->x->cases && c->x->n_cases) {
        matrix(c);
        wet_dry(c);
        sensitivity(c);
    }
    wear(c);
}
