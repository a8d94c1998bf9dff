/* report_nightly.c — the nightly summary section of the PDF report (rbs/report_nightly.h).
 *
 * Purpose: what a nightly batch reader needs in ten seconds, on one page: did anything regress, by how
 * much, against which baseline, what exit status the run gives for it, what the variant cost and whether
 * that changed, and what warnings the run raised.
 *
 * Method: everything is read off the comparison made by src/io/compare.c (rbs/compare.h: the rows, the
 * motion changes, the verdict notes and their words), so `run --baseline DIR` and `render --baseline
 * BASE/results.json` print the same table; the costs come from both results (rbs_method_result
 * cpu_seconds, wall_seconds, rhs_evals); the warnings from rbs/warnings.h. Numbers use a real minus sign.
 *
 * References: doc/method.md (the nightly job); rbs/compare.h for the regression rules. */
#include "rbs/report_nightly.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/compare.h"
#include "rbs/figkit.h"
#include "rbs/version.h"
#include "rbs/warnings.h"

/* The exit status of `rbsreport run --baseline` for a variant that ran (rbs/cli.h RBS_EXIT_REGRESSION). */
#define NIGHTLY_EXIT_REGRESSION 3

static const char *const EVENT_WORDS[RBS_NEVENTS + 1] = {"first critical speed", "bifurcation point",
                                                         "oil-film instability", "stability threshold",
                                                         "synchronous stability loss"};

/* v with `dec` decimals and a real minus sign; "—" when not finite; sign: a leading + on positives. */
static void num(char *b, size_t n, double v, int dec, int sign)
{
    if (!isfinite(v)) {
        snprintf(b, n, "—");
        return;
    }
    char t[64];
    snprintf(t, sizeof t, sign ? "%+.*f" : "%.*f", dec, v);
    if (t[0] == '-')
        snprintf(b, n, "−%s", t + 1);
    else
        snprintf(b, n, "%s", t);
}

/* Relative change now/base − 1 as "+12 %" ("—" without both). */
static void rel(char *b, size_t n, double now, double base)
{
    if (!(isfinite(now) && isfinite(base) && base > 0)) {
        snprintf(b, n, "—");
        return;
    }
    char v[48];
    num(v, sizeof v, 100.0 * (now / base - 1.0), 0, 1);
    snprintf(b, n, "%s %%", v);
}

static void title_block(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    char b[1200];
    rbs_pdfdoc_ensure(d, 120);
    rbs_report_text_outline(c, NULL, "Nightly summary", 0, NULL);
    snprintf(b, sizeof b, "%s: %s", c->t->title[0] ? c->t->title : "Nightly", c->r->variant_name);
    const int lines = rbs_pdfdoc_text_wrap(d, d->bold, 15, RBS_REPORT_MARGIN_L, d->y, RBS_REPORT_TEXT_W, 18, b);
    d->y += 22 + 18.0 * (lines > 1 ? lines - 1 : 0); /* a long variant name wraps in the column */
    snprintf(b, sizeof b, "%s · rbsreport %s (results by %s) · template %s", c->date, RBS_VERSION,
             c->r->tool_version, c->t->shown);
    rbs_pdfdoc_para(d, b, 8.5);
    rbs_pdfdoc_gap(d, 4);
}

/* The exit status line: what the run's exit code is for this comparison. */
static void status_line(rbs_report_ctx *c, const rbs_compare *cmp, const char *base)
{
    rbs_pdfdoc *d = &c->doc;
    char b[3200];
    if (!cmp && c->x && c->x->baseline_error)
        snprintf(b, sizeof b, "Exit status 2 — the baseline %s could not be read (%s), nothing was compared.",
                 c->x->baseline_label ? c->x->baseline_label : "given", c->x->baseline_error);
    else if (!cmp)
        snprintf(b, sizeof b, "Exit status 0 — no baseline was supplied, nothing was compared (rbsreport run "
                              "--baseline DIR, or rbsreport render --baseline BASE/results.json).");
    else if (cmp->n_regressions)
        snprintf(b, sizeof b, "Exit status %d — %zu regression%s against %s.", NIGHTLY_EXIT_REGRESSION,
                 cmp->n_regressions, cmp->n_regressions == 1 ? "" : "s", base);
    else
        snprintf(b, sizeof b, "Exit status 0 — no regression against %s.", base);
    if (cmp && cmp->n_regressions)
        rbs_pdfdoc_rgb(d, 0.70, 0.05, 0.05);
    rbs_pdfdoc_para_lead(d, NULL, b, 11.5, 0);
    rbs_pdfdoc_rgb(d, 0, 0, 0);
    if (cmp) {
        snprintf(b, sizeof b, "an event counts as moved when it shifts by more than %g rad/s, appears or "
                              "disappears; a changed motion type at a common speed and a verdict that no longer "
                              "passes count too.", cmp->max_shift);
        rbs_pdfdoc_para_lead(d, "Rule:", b, 8.5, 0);
    }
    {
        int pair[2]; /* the pair the report compares: v VP, t traditional */
        rbs_method_pair_ids(0, pair);
        const rbs_method_result *v = rbs_figkit_method(c->r, pair[0]), *t = rbs_figkit_method(c->r, pair[1]);
        const char *wv = v && v->criteria.given ? (v->criteria.pass ? "PASS" : "FAIL") : "not given";
        const char *wt = t && t->criteria.given ? (t->criteria.pass ? "PASS" : "FAIL") : "not given";
        if (!rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL)) /* why, in the words of results.json */
            snprintf(b, sizeof b, "none — %s.", c->r->verdict_reason[0] ? c->r->verdict_reason
                                                                          : "too few speeds produced results");
        else
            snprintf(b, sizeof b, "%s %s, %s %s%s", rbs_figkit_method_label(pair[0]), wv, rbs_figkit_method_label(pair[1]), wt,
                     (v && !v->criteria.given) || (t && !t->criteria.given) ? " (see the design-review template)"
                                                                            : ".");
        rbs_pdfdoc_para_lead(d, "Design-review verdict:", b, 8.5, 0);
    }
    if (cmp && (cmp->ini_changed || cmp->samples_changed || cmp->version_changed || cmp->settings_changed ||
                cmp->n_keys)) {
        snprintf(b, sizeof b, "%s%s%s%s%s%s%s", cmp->ini_changed ? "variant file changed; " : "",
                 cmp->samples_changed ? "samples file changed; " : "",
                 cmp->version_changed ? "tool version changed; " : "",
                 cmp->settings_changed ? "sweep settings changed: " : "", cmp->settings_changed ? cmp->settings_note : "",
                 cmp->n_keys ? (cmp->settings_changed ? "; keys changed: " : "keys changed: ") : "",
                 cmp->n_keys ? cmp->keys_note : "");
        rbs_pdfdoc_para_lead(d, "Inputs:", b, 8.5, 0);
    }
    rbs_pdfdoc_gap(d, 4);
}

/* The regression table: the regressed rows, then the motion changes per method and the verdict notes;
 * the events that did not regress in one line under it. */
static void regression_table(rbs_report_ctx *c, const rbs_compare *cmp, const char *base)
{
    rbs_pdfdoc *d = &c->doc;
    char b[2048];
    snprintf(b, sizeof b, "Regressions against %s [rad/s]", base);
    rbs_pdfdoc_text(d, d->bold, 10.5, RBS_REPORT_MARGIN_L, d->y, b);
    d->y += 15;
    rbs_pdfdoc_table t = {.ncol = 5, .size = 8.5};
    static const char *const H[5] = {"what moved", "baseline", "now", "change", "why it counts"};
    static const double W[5] = {170, 62, 62, 58, 129.89};
    for (int k = 0; k < 5; k++) {
        t.head[k] = H[k];
        t.w[k] = W[k];
        t.right[k] = k >= 1 && k <= 3;
    }
    rbs_pdfdoc_table_begin(d, &t, NULL, NULL);
    size_t shown = 0;
    for (size_t i = 0; i < cmp->n_rows; i++) {
        const rbs_compare_event *e = &cmp->rows[i];
        if (!e->regression)
            continue;
        char what[96], now[32], was[32], ch[32], why[96];
        snprintf(what, sizeof what, "%s: %s", rbs_figkit_method_label(e->method),
                 EVENT_WORDS[e->event <= RBS_NEVENTS ? e->event : RBS_NEVENTS]);
        num(now, sizeof now, e->current, 1, 0);
        num(was, sizeof was, e->baseline, 1, 0);
        num(ch, sizeof ch, e->change, 1, 1);
        rbs_compare_row_words(cmp, e, why, sizeof why);
        const char *cells[5] = {what, was, now, ch, why};
        rbs_pdfdoc_table_row_wrap(d, &t, cells);
        shown++;
    }
    for (int o = 0; o < rbs_figkit_nmethods(); o++) {
        const int m = rbs_figkit_draw_id(o); /* traditional, then VP, as before */
        size_t k = 0, first = 0;
        for (size_t i = 0; i < cmp->n_motion; i++)
            if (cmp->motion[i].method == m && k++ == 0)
                first = i;
        if (!k)
            continue;
        const rbs_compare_motion *mo = &cmp->motion[first];
        char what[96], at[64], why[600];
        snprintf(what, sizeof what, "%s: motion type", rbs_figkit_method_label(m));
        snprintf(at, sizeof at, "%s", rbs_motion_name(mo->baseline));
        /* issue 23: every speed listed (the first 40; baseline and now of the first in the columns) */
        int len = snprintf(why, sizeof why, "%s at %zu speed%s:", rbs_compare_motion_words(), k, k == 1 ? "" : "s");
        size_t listed = 0;
        for (size_t i = first; i < cmp->n_motion && listed < 40 && len > 0 && (size_t)len + 16 < sizeof why; i++)
            if (cmp->motion[i].method == m) {
                len += snprintf(why + len, sizeof why - (size_t)len, "%s %.0f", listed ? "," : "", cmp->motion[i].speed);
                listed++;
            }
        if (listed < k && len > 0 && (size_t)len + 24 < sizeof why)
            snprintf(why + len, sizeof why - (size_t)len, " and %zu more", k - listed);
        const char *cells[5] = {what, at, rbs_motion_name(mo->current), "", why};
        rbs_pdfdoc_table_row_wrap(d, &t, cells);
        shown++;
    }
    if (!shown && !cmp->n_verdict && !cmp->n_window) {
        const char *cells[5] = {"(none)", "", "", "", ""};
        rbs_pdfdoc_table_row_wrap(d, &t, cells);
    }
    rbs_pdfdoc_table_end(d);
    const size_t vcap = sizeof cmp->verdict_note / sizeof cmp->verdict_note[0];
    for (size_t i = 0; i < cmp->n_verdict && i < vcap; i++)
        rbs_pdfdoc_para_lead(d, "Verdict:", cmp->verdict_note[i], 8.5, 0);
    /* issue 23: every window regression (periodic windows, hysteresis window, unstable range in the
     * operating range), one paragraph each */
    const size_t wcap = sizeof cmp->window_note / sizeof cmp->window_note[0];
    for (size_t i = 0; i < cmp->n_window && i < wcap; i++)
        rbs_pdfdoc_para_lead(d, "Window:", cmp->window_note[i], 8.5, 0);
    if (cmp->n_window > wcap || cmp->n_verdict > vcap) {
        snprintf(b, sizeof b, "%zu more window and verdict regressions (rbsreport compare lists them all).",
                 (cmp->n_window > wcap ? cmp->n_window - wcap : 0) + (cmp->n_verdict > vcap ? cmp->n_verdict - vcap : 0));
        rbs_pdfdoc_para(d, b, 8.5);
    }
    /* the rest, in one paragraph */
    size_t len = 0, nrest = 0;
    b[0] = '\0';
    for (size_t i = 0; i < cmp->n_rows && len + 100 < sizeof b; i++) {
        const rbs_compare_event *e = &cmp->rows[i];
        if (e->regression || e->status == RBS_CMP_ABSENT)
            continue;
        char v[32], ch[32];
        num(v, sizeof v, e->current, 1, 0);
        num(ch, sizeof ch, e->change, 1, 1);
        len += (size_t)snprintf(b + len, sizeof b - len, "%s%s %s %s (%s)", nrest ? "; " : "",
                                rbs_method_info_of(e->method) ? rbs_method_info_of(e->method)->short_title : "?",
                                EVENT_WORDS[e->event <= RBS_NEVENTS ? e->event : RBS_NEVENTS], v, ch);
        nrest++;
    }
    if (nrest) {
        rbs_pdfdoc_gap(d, 2);
        rbs_pdfdoc_para_lead(d, "Not regressed:", b, 8, 0);
    }
    rbs_pdfdoc_gap(d, 6);
}

/* Cost of each method now, in the baseline and the change. */
static void cost_table(rbs_report_ctx *c, const rbs_results *base)
{
    rbs_pdfdoc *d = &c->doc;
    rbs_pdfdoc_text(d, d->bold, 10.5, RBS_REPORT_MARGIN_L, d->y, "Cost");
    d->y += 15;
    rbs_pdfdoc_table t = {.ncol = 7, .size = 8.5};
    static const char *const H[7] = {"method", "CPU [s]", "change", "wall [s]", "change", "RHS evaluations", "change"};
    static const double W[7] = {90, 64, 56, 64, 56, 95, 56.89};
    for (int k = 0; k < 7; k++) {
        t.head[k] = H[k];
        t.w[k] = W[k];
        t.right[k] = k > 0;
    }
    rbs_pdfdoc_table_begin(d, &t, NULL, NULL);
    for (int o = 0; o < rbs_figkit_nmethods(); o++) {
        const int m = rbs_figkit_report_id(o);
        const rbs_method_result *mr = rbs_figkit_method(c->r, m);
        if (!mr)
            continue;
        const rbs_method_result *mb = base ? rbs_figkit_method(base, m) : NULL;
        char cpu[32], dcpu[32], wall[32], dwall[32], rhs[32], drhs[32];
        num(cpu, sizeof cpu, mr->cpu_seconds, 1, 0);
        num(wall, sizeof wall, mr->wall_seconds, 1, 0);
        snprintf(rhs, sizeof rhs, "%lu", mr->rhs_evals);
        rel(dcpu, sizeof dcpu, mr->cpu_seconds, mb ? mb->cpu_seconds : NAN);
        rel(dwall, sizeof dwall, mr->wall_seconds, mb ? mb->wall_seconds : NAN);
        rel(drhs, sizeof drhs, (double)mr->rhs_evals, mb ? (double)mb->rhs_evals : NAN);
        const char *cells[7] = {rbs_figkit_method_label(m), cpu, dcpu, wall, dwall, rhs, drhs};
        rbs_pdfdoc_table_row_wrap(d, &t, cells);
    }
    rbs_pdfdoc_table_end(d);
    rbs_pdfdoc_para(d, base ? "Change: now against the baseline. CPU and wall times depend on the machine and its load; "
                              "RHS evaluations do not."
                            : "No baseline: no change to show.",
                    8);
    rbs_pdfdoc_gap(d, 6);
}

static void warnings_block(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    char buf[8192];
    size_t n = rbs_warnings_list(c->r, buf, sizeof buf);
    char head[64];
    snprintf(head, sizeof head, "Warnings (%zu)", n);
    rbs_pdfdoc_text(d, d->bold, 10.5, RBS_REPORT_MARGIN_L, d->y, head);
    d->y += 15;
    if (!n) {
        rbs_pdfdoc_para(d, "none.", 8.5);
        return;
    }
    size_t k = 0;
    for (char *p = buf; *p && k < 8; k++) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        rbs_pdfdoc_para_lead(d, "•", p, 8.5, 0);
        p = nl ? nl + 1 : p + strlen(p);
    }
    if (n > k) {
        char more[96];
        snprintf(more, sizeof more, "… and %zu more (the design-review template lists them all).", n - k);
        rbs_pdfdoc_para(d, more, 8.5);
    }
}

void rbs_report_nightly_section(rbs_report_ctx *c)
{
    const rbs_compare *cmp = c->x ? c->x->compare : NULL;
    const rbs_results *base = c->x && cmp ? c->x->baseline : NULL;
    const char *label = c->x && c->x->baseline_label ? c->x->baseline_label : "the baseline";
    title_block(c);
    status_line(c, cmp, label);
    if (cmp)
        regression_table(c, cmp, label);
    cost_table(c, base);
    warnings_block(c);
    rbs_pdfdoc_check(&c->doc, "the nightly summary");
}
