/* warnings.c — the warnings of a run read off its results (rbs/warnings.h): stand-in samples, VP
 * surface inputs clamped to the sampled box, contact, divergence, and period-1 speeds whose kept
 * Poincaré points have not settled (the transient may not have decayed); speeds classified transient
 * near the loss of synchronous stability and speeds where Newton found no period-1 orbit (Floquet); an
 * oil whirl whose dominant journal line lies outside the band its rule reads, and events that move by more
 * than one speed step when the Poincaré tolerances are halved or doubled (rbs_analysis_annotate).
 *
 * Method: one pass over each method's speeds; the Poincaré spread is analysis's (rbs_analysis_spread of
 * the disk's x1 and y1), flagged above 1e-6 clearance (far below RBS_BIF_SPREAD, the period-1 limit).
 * Numbers and strings only. References: rbs/analysis.h (motion classes, RBS_BIF_SPREAD). */
#include "rbs/warnings.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/sim.h"

/* Compact list of speeds "90, 160, 230 rad/s" (at most 24 shown). */
static void speed_list(char *b, size_t n, const double *v, size_t k)
{
    b[0] = '\0';
    for (size_t i = 0; i < k && i < 24; i++) {
        char s[32];
        snprintf(s, sizeof s, "%s%g", i ? ", " : "", v[i]);
        strncat(b, s, n - strlen(b) - 1);
    }
    if (k > 24) {
        char s[48];
        snprintf(s, sizeof s, " … (%zu in all)", k);
        strncat(b, s, n - strlen(b) - 1);
    }
    strncat(b, " rad/s", n - strlen(b) - 1);
}

/* Append one warning line to buf (lines separated by '\n'). */
static void add_line(char *buf, size_t len, size_t *count, const char *line)
{
    size_t used = strlen(buf);
    if (used + strlen(line) + 2 < len) {
        memcpy(buf + used, line, strlen(line));
        buf[used + strlen(line)] = '\n';
        buf[used + strlen(line) + 1] = '\0';
    }
    (*count)++;
}

/* Which speeds a warning lists (collect). */
enum { SEL_TRANSIENT, SEL_FLOQ_FAILED, SEL_OUTCOME_CONTACT, SEL_OUTCOME_DIVERGED, SEL_OUTCOME_STIFF };

static int selected(const rbs_speed_result *s, int sel)
{
    switch (sel) {
    case SEL_TRANSIENT: return s->motion == RBS_MOTION_TRANSIENT;
    case SEL_FLOQ_FAILED: return s->floquet_status == RBS_FLOQ_FAILED;
    case SEL_OUTCOME_CONTACT: return s->outcome == RBS_OUTCOME_CONTACT;
    case SEL_OUTCOME_DIVERGED: return s->outcome == RBS_OUTCOME_DIVERGED;
    default: return s->outcome == RBS_OUTCOME_STIFF;
    }
}

/* The speeds of mr selected by sel into sp (at most 4096); returns their count and, when k > 0, their
 * list in lst (speed_list). */
static size_t collect(const rbs_method_result *mr, int sel, double *sp, char *lst, size_t nlst)
{
    size_t k = 0;
    for (size_t i = 0; i < mr->n_speeds; i++)
        if (selected(&mr->speeds[i], sel) && k < 4096)
            sp[k++] = mr->speeds[i].speed;
    if (k)
        speed_list(lst, nlst, sp, k);
    return k;
}

/* Floquet analysis: speeds reclassified transient, and speeds where Newton found no orbit (sp: scratch
 * of 4096 speeds). */
static void floquet_warnings(const rbs_method_result *mr, const char *ml, char *buf, size_t len, size_t *count,
                             double *sp)
{
    char b[2048], lst[1200];
    size_t k = collect(mr, SEL_TRANSIENT, sp, lst, sizeof lst);
    if (k) {
        snprintf(b, sizeof b,
                 "%s: %zu speed%s classified transient, not period-n or quasi-periodic: the kept Poincaré spread is "
                 "still growing while the period-1 orbit's largest Floquet multiplier is within 1e-3 of the unit "
                 "circle (the motion there has not settled in the kept window): %s.",
                 ml, k, k == 1 ? "" : "s", lst);
        add_line(buf, len, count, b);
    }
    k = collect(mr, SEL_FLOQ_FAILED, sp, lst, sizeof lst);
    if (k) {
        snprintf(b, sizeof b,
                 "%s: Newton found no period-1 orbit at %zu speed%s (no Floquet multipliers there; the branch "
                 "restarts at the next period-1 speed): %s.",
                 ml, k, k == 1 ? "" : "s", lst);
        add_line(buf, len, count, b);
    }
}

/* The oil whirl's dominant journal line outside the band its rule reads, and events that move by more
 * than one speed step (or appear, vanish, or change the windows) when the Poincaré tolerances are halved
 * or doubled (rbs_analysis_annotate). */
static void evidence_warnings(const rbs_method_result *mr, const char *ml, double step, char *buf, size_t len,
                              size_t *count)
{
    char b[2048];
    const double wv = mr->events[RBS_EV_OIL_WHIRL].value, lo = mr->whirl_line_order;
    if (isfinite(wv) && isfinite(lo) && (lo < RBS_WHIRL_BAND_LO || lo > RBS_WHIRL_BAND_HI)) {
        snprintf(b, sizeof b,
                 "%s: at the oil-whirl speed %g rad/s the journal's strongest Y2 line (%.3g c at %.3f×) lies outside the "
                 "0.40–0.60× band the oil-whirl rule reads: the event marks a large sub-synchronous whirl, not a "
                 "half-frequency one.",
                 ml, wv, mr->whirl_line_amp, lo);
        add_line(buf, len, count, b);
    }
    if (!mr->annotated)
        return;
    static const int EV[3] = {RBS_EV_CRITICAL, RBS_EV_BIFURCATION, RBS_EV_OIL_WHIRL};
    static const char *const NAME[3] = {"first critical speed", "bifurcation point", "oil-film instability"};
    for (int k = 0; k < 2; k++) {
        const rbs_threshold_case *T = &mr->sensitivity[k];
        char moved[1024] = "";
        for (int e = 0; e < 3; e++) {
            const double a = mr->events[EV[e]].value, c = T->events[EV[e]];
            if ((isnan(a) && isnan(c)) || fabs(a - c) <= step + 1e-9 * fabs(a))
                continue;
            char one[160];
            if (isnan(c))
                snprintf(one, sizeof one, "%s%s vanishes (%g rad/s nominally)", moved[0] ? "; " : "", NAME[e], a);
            else if (isnan(a))
                snprintf(one, sizeof one, "%s%s appears at %g rad/s", moved[0] ? "; " : "", NAME[e], c);
            else
                snprintf(one, sizeof one, "%s%s moves %g -> %g rad/s", moved[0] ? "; " : "", NAME[e], a, c);
            strncat(moved, one, sizeof moved - strlen(moved) - 1);
        }
        if (T->n_windows != mr->n_windows) {
            char one[96];
            snprintf(one, sizeof one, "%speriodic windows %zu -> %zu", moved[0] ? "; " : "", mr->n_windows, T->n_windows);
            strncat(moved, one, sizeof moved - strlen(moved) - 1);
        }
        if (moved[0]) {
            snprintf(b, sizeof b,
                     "%s: with the Poincaré tolerances %s (%.2g C instead of %.2g C) %s: those results depend on the "
                     "threshold by more than one speed step (%g rad/s).",
                     ml, k ? "doubled" : "halved", T->threshold, RBS_BIF_SPREAD, moved, step);
            add_line(buf, len, count, b);
        }
    }
}

size_t rbs_warnings_list(const rbs_results *r, char *buf, size_t len)
{
    size_t count = 0;
    if (!buf || len == 0)
        return 0;
    buf[0] = '\0';
    char b[2048], lst[1200];
    double *sp = malloc(sizeof(double) * 4096);
    if (!sp) {
        add_line(buf, len, &count, "out of memory while collecting the warnings");
        return count;
    }
    if (r->samples_stand_in)
        add_line(buf, len, &count, "VP samples are a stand-in, not CFD: the VP results show the method, not the pump.");
    for (const char *p = r->seal_notes; *p;) { /* the seal model's input notes, one warning each */
        const char *e = strchr(p, '\n');
        const size_t n = e ? (size_t)(e - p) : strlen(p);
        char line[1024];
        snprintf(line, sizeof line, "%.*s", (int)n, p);
        if (line[0])
            add_line(buf, len, &count, line);
        p += n + (e ? 1 : 0);
    }
    /* too few speeds with results for a conclusion (rbs_warnings_conclusive) */
    if (!rbs_warnings_conclusive(r, NULL, 0, NULL, NULL)) {
        rbs_warnings_conclusive(r, b, sizeof b, NULL, NULL);
        add_line(buf, len, &count, b);
    }
    int ids[RBS_MAX_METHODS]; /* the methods in report order (VP, traditional) */
    const size_t nids = rbs_method_ids_ranked(ids, RBS_MAX_METHODS);
    for (size_t m = 0; m < nids; m++) {
        const int method = ids[m];
        const rbs_method_result *mr = rbs_results_method(r, method); /* by id in the list */
        if (!mr)
            continue;
        const char *ml = rbs_method_info_of(method)->title;
        /* clamping */
        size_t k = 0;
        double mx = 0, at = NAN;
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].clamped_share > 0) {
                if (k < 4096)
                    sp[k++] = mr->speeds[i].speed;
                if (mr->speeds[i].clamped_share > mx) {
                    mx = mr->speeds[i].clamped_share;
                    at = mr->speeds[i].speed;
                }
            }
        if (k) {
            speed_list(lst, sizeof lst, sp, k);
            snprintf(b, sizeof b,
                     "%s: the surface inputs left the sampled box and were clamped at %zu speed%s (largest share of "
                     "integration time %.1f %% at %g rad/s): %s.",
                     ml, k, k == 1 ? "" : "s", 100 * mx, at, lst);
            add_line(buf, len, &count, b);
        }
        /* contact, divergence */
        for (int o = RBS_OUTCOME_CONTACT; o <= RBS_OUTCOME_DIVERGED; o++) {
            k = collect(mr, o == RBS_OUTCOME_CONTACT ? SEL_OUTCOME_CONTACT : SEL_OUTCOME_DIVERGED, sp, lst, sizeof lst);
            if (k) {
                snprintf(b, sizeof b,
                         o == RBS_OUTCOME_CONTACT
                             ? "%s: contact (a journal at ρ ≥ 1 or the disk at ε ≥ 1: outside the model) at %zu speed%s: "
                               "%s; the run of those speeds was stopped and the sweep went on."
                             : "%s: the integration diverged (non-finite state) at %zu speed%s: %s; those speeds carry no "
                               "amplitudes.",
                         ml, k, k == 1 ? "" : "s", lst);
                add_line(buf, len, &count, b);
            }
        }
        /* stiff: the work cap of one revolution was reached */
        double rhs = 0;
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].outcome == RBS_OUTCOME_STIFF && isfinite(mr->speeds[i].rhs_per_rev))
                rhs = fmax(rhs, mr->speeds[i].rhs_per_rev);
        k = collect(mr, SEL_OUTCOME_STIFF, sp, lst, sizeof lst);
        if (k) {
            char rs[96] = "";
            if (rhs > 0)
                snprintf(rs, sizeof rs, "; up to %.3g right-hand-side evaluations per revolution", rhs);
            snprintf(b, sizeof b,
                     "%s: %zu speed%s ended as stiff (work cap per revolution reached: the integrator's step size had "
                     "become too small to finish a revolution%s): %s; those speeds carry no amplitudes.",
                     ml, k, k == 1 ? "" : "s", rs, lst);
            add_line(buf, len, &count, b);
        }
        /* period-1 speeds whose Poincaré points have not settled */
        k = 0;
        double worst = 0;
        for (size_t i = 0; i < mr->n_speeds; i++) {
            const rbs_speed_result *s = &mr->speeds[i];
            if (s->motion != RBS_MOTION_PERIOD1 || s->n_poincare < 2 || !s->poincare)
                continue;
            double spread = fmax(rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, 0),
                                 rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, 1));
            if (spread > 1e-6 && k < 4096) {
                sp[k++] = s->speed;
                worst = fmax(worst, spread);
            }
        }
        if (k) {
            speed_list(lst, sizeof lst, sp, k);
            snprintf(b, sizeof b,
                     "%s: %zu period-1 speed%s whose kept Poincaré points still spread by up to %.2g C (more than "
                     "1e-6 C): the transient may not have fully decayed (raise the transient revolutions): %s.",
                     ml, k, k == 1 ? "" : "s", worst, lst);
            add_line(buf, len, &count, b);
        }
        floquet_warnings(mr, ml, buf, len, &count, sp);
        evidence_warnings(mr, ml, r->step, buf, len, &count);
    }
    free(sp);
    return count;
}

/* Conclusiveness (rbs/warnings.h): per method at least RBS_WARNINGS_MIN_OK speeds with outcome ok and at
 * least half of its speeds; stiff speeds (the work cap per revolution reached) are warned about above
 * with contact and divergence. */
int rbs_warnings_method_conclusive(size_t n_ok, size_t n_speeds)
{
    return n_ok >= RBS_WARNINGS_MIN_OK && 2 * n_ok >= n_speeds;
}

enum { N_OUTCOMES = RBS_OUTCOME_STIFF + 1 }; /* the outcomes of rbs/sim.h */

void rbs_warnings_null_failed(rbs_results *r)
{
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_method_result *mr = &r->methods[m];
        if (!mr->present)
            continue;
        for (int branch = 0; branch < 2; branch++) {
            rbs_speed_result *sp = branch ? mr->coast : mr->speeds;
            const size_t n = branch ? mr->n_coast : mr->n_speeds;
            for (size_t i = 0; sp && i < n; i++) {
                if (sp[i].outcome == RBS_OUTCOME_OK)
                    continue;
                for (int k = 0; k < 4; k++)
                    sp[i].amplitude[k] = NAN;
                for (int k = 0; k < 2; k++)
                    sp[i].comp1x[k] = sp[i].comp_half[k] = NAN;
            }
        }
    }
}

int rbs_warnings_inconclusive_apply(rbs_results *r)
{
    size_t ok = 0, all = 0;
    if (rbs_warnings_conclusive(r, NULL, 0, &ok, &all))
        return 0;
    /* how the speeds without a result ended */
    size_t count[N_OUTCOMES] = {0};
    for (int m = 0; m < RBS_NMETHODS; m++)
        for (size_t i = 0; r->methods[m].present && i < r->methods[m].n_speeds; i++) {
            const int o = r->methods[m].speeds[i].outcome;
            if (o > RBS_OUTCOME_OK && o < N_OUTCOMES)
                count[o]++;
        }
    char how[160] = "";
    for (int o = RBS_OUTCOME_OK + 1; o < N_OUTCOMES; o++)
        if (count[o]) {
            char one[48];
            snprintf(one, sizeof one, "%s%zu %s", how[0] ? ", " : "", count[o], rbs_outcome_name(o));
            strncat(how, one, sizeof how - strlen(how) - 1);
        }
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_method_result *mr = &r->methods[m];
        for (int e = 0; e < RBS_NEVENTS; e++) {
            mr->events[e].value = NAN;
            mr->events[e].evidence[0] = '\0';
            snprintf(mr->events[e].reason, sizeof mr->events[e].reason,
                     "not stated: only %zu of %zu speeds produced results, too few for a conclusion", ok, all);
        }
        /* linear_critical stays: it is the model linearised at the static equilibrium, which the failed runs
         * do not touch (a dry rotor's critical speed, doc/method.md §8.1, is read from it) */
        mr->criteria.given = 0;
    }
    snprintf(r->verdict_reason, sizeof r->verdict_reason,
             "no conclusion can be drawn: only %zu of %zu speeds produced results%s%s%s", ok, all,
             how[0] ? " (the others: " : "", how, how[0] ? ")" : "");
    return 1;
}

int rbs_warnings_conclusive(const rbs_results *r, char *buf, size_t len, size_t *n_ok, size_t *n_speeds)
{
    int order[RBS_MAX_METHODS]; /* report order: VP, traditional */
    const size_t nm = rbs_method_ids_ranked(order, RBS_MAX_METHODS);
    size_t ok[RBS_MAX_METHODS] = {0}, all[RBS_MAX_METHODS] = {0}, tot_ok = 0, tot = 0;
    int present[RBS_MAX_METHODS] = {0}, n_present = 0, conclusive = 1;
    for (size_t k = 0; k < nm; k++) {
        const rbs_method_result *mr = rbs_results_method(r, order[k]); /* by id in the list (NULL r: none) */
        if (!mr)
            continue;
        present[k] = 1;
        n_present++;
        all[k] = mr->n_speeds;
        for (size_t i = 0; i < mr->n_speeds; i++)
            ok[k] += mr->speeds[i].outcome == RBS_OUTCOME_OK;
        tot_ok += ok[k];
        tot += all[k];
        if (!rbs_warnings_method_conclusive(ok[k], all[k]))
            conclusive = 0;
    }
    if (!n_present)
        conclusive = 0;
    if (n_ok)
        *n_ok = tot_ok;
    if (n_speeds)
        *n_speeds = tot;
    if (!buf || len == 0)
        return conclusive;
    if (!n_present) {
        snprintf(buf, len, "No method was run: no speed produced results and no conclusion can be drawn.");
        return 0;
    }
    char per[160] = "";
    if (n_present > 1) { /* " (VP 12 of 12, traditional 11 of 12)" */
        for (size_t k = 0; k < nm; k++)
            if (present[k]) {
                const size_t u = strlen(per);
                snprintf(per + u, sizeof per - u, "%s%s %zu of %zu", u ? ", " : " (",
                         rbs_method_info_of(order[k])->title, ok[k], all[k]);
            }
        strncat(per, ")", sizeof per - strlen(per) - 1);
    } else
        for (size_t k = 0; k < nm; k++)
            if (present[k])
                snprintf(per, sizeof per, " (%s method only)", rbs_method_info_of(order[k])->title);
    int w = snprintf(buf, len, "%zu of %zu speeds produced results%s.", tot_ok, tot, per);
    if (conclusive || w < 0 || (size_t)w >= len)
        return conclusive;
    char few[200] = "";
    for (size_t k = 0; k < nm; k++)
        if (present[k] && !rbs_warnings_method_conclusive(ok[k], all[k])) {
            char one[96];
            snprintf(one, sizeof one, "%s%s %zu of %zu", few[0] ? ", " : "", rbs_method_info_of(order[k])->title,
                     ok[k], all[k]);
            strncat(few, one, sizeof few - strlen(few) - 1);
        }
    snprintf(buf + w, len - (size_t)w,
             " Too few speeds produced results (%s; at least %d and at least half of a method's speeds are needed): no "
             "conclusion can be drawn, so no event and no comparison of the models is stated from this sweep.",
             few, RBS_WARNINGS_MIN_OK);
    return conclusive;
}
