/* compare.c — results now vs a baseline (rbs/compare.h): one row per method and event with the
 * change, regressions flagged (an event moved beyond max_shift, appeared or disappeared; a method no longer
 * run; a change of motion type at a speed both results have; a periodic window inside the whirl that
 * appeared, disappeared or moved), and what else differs (input hashes, tool
 * version, sweep settings). Also the plain-text table printed by `rbsreport compare`.
 *
 * Method: events are compared value by value (NAN = absent). Motion types are compared on the speeds the
 * two results share: both speed lists are copied with their motion, sorted by speed and merged; speeds
 * match when they differ by at most 1e-9 relative (the sweep computes them as start + i·step, so equal
 * settings give equal speeds). Cost O(n log n) per method. */
#include "rbs/compare.h"

#include "rbs/file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* order of the methods in the table (as in results.json) */
/* The method of id m in r, or an empty record (present 0) when r does not list it or it was not run. */
static const rbs_method_result *method_in(const rbs_results *r, int m)
{
    static const rbs_method_result none; /* present 0 */
    const rbs_method_result *x = rbs_results_method(r, m);
    return x ? x : &none;
}

typedef struct speed_motion {
    double speed;
    int motion;
} speed_motion;

static int cmp_speed(const void *a, const void *b)
{
    const speed_motion *x = a, *y = b; /* by speed, then motion: deterministic for duplicate speeds */
    if (x->speed != y->speed)
        return (x->speed > y->speed) - (x->speed < y->speed);
    return (x->motion > y->motion) - (x->motion < y->motion);
}

static int same_speed(double a, double b)
{
    const double m = fmax(1.0, fmax(fabs(a), fabs(b)));
    return fabs(a - b) <= 1e-9 * m;
}

static speed_motion *speed_list(const rbs_method_result *m)
{
    speed_motion *l = malloc((m->n_speeds ? m->n_speeds : 1) * sizeof *l);
    if (!l)
        return NULL;
    for (size_t i = 0; i < m->n_speeds; i++) {
        l[i].speed = m->speeds[i].speed;
        l[i].motion = m->speeds[i].motion;
    }
    qsort(l, m->n_speeds, sizeof *l, cmp_speed);
    return l;
}

/* Append the motion changes of one method to c->motion (capacity *cap). */
static int compare_motion(rbs_compare *c, size_t *cap, int method, const rbs_method_result *cur,
                          const rbs_method_result *base, rbs_error *err)
{
    speed_motion *a = speed_list(cur), *b = speed_list(base);
    int st = RBS_OK;
    if (!a || !b) {
        st = rbs_error_set(err, RBS_ENOMEM, "out of memory comparing motion types");
        goto out;
    }
    size_t i = 0, j = 0, common = 0;
    while (i < cur->n_speeds && j < base->n_speeds) {
        if (same_speed(a[i].speed, b[j].speed)) {
            common++;
            if (a[i].motion != b[j].motion) {
                if (c->n_motion == *cap) {
                    size_t nc = *cap ? 2 * *cap : 16;
                    rbs_compare_motion *m2 = realloc(c->motion, nc * sizeof *m2);
                    if (!m2) {
                        st = rbs_error_set(err, RBS_ENOMEM, "out of memory comparing motion types");
                        goto out;
                    }
                    c->motion = m2;
                    *cap = nc;
                }
                c->motion[c->n_motion++] =
                    (rbs_compare_motion){.method = method, .speed = a[i].speed, .current = a[i].motion,
                                         .baseline = b[j].motion};
            }
            i++, j++;
        } else if (a[i].speed < b[j].speed)
            i++;
        else
            j++;
    }
    c->n_common_speeds[method] = common;
out:
    free(a);
    free(b);
    return st;
}

static void compare_settings(rbs_compare *c, const rbs_results *cur, const rbs_results *base)
{
    char *p = c->settings_note;
    size_t left = sizeof c->settings_note;
#define NOTE(...)                                                                                                \
    do {                                                                                                     \
        int n_ = snprintf(p, left, "%s", p == c->settings_note ? "" : "; ");                                 \
        if (n_ > 0 && (size_t)n_ < left) p += n_, left -= (size_t)n_;                                        \
        n_ = snprintf(p, left, __VA_ARGS__);                                                                 \
        if (n_ > 0 && (size_t)n_ < left) p += n_, left -= (size_t)n_;                                        \
        c->settings_changed = 1;                                                                             \
    } while (0)
    if (base->start != cur->start) NOTE("start %g -> %g rad/s", base->start, cur->start);
    if (base->stop != cur->stop) NOTE("stop %g -> %g rad/s", base->stop, cur->stop);
    if (base->step != cur->step) NOTE("step %g -> %g rad/s", base->step, cur->step);
    if (base->revolutions != cur->revolutions) NOTE("revolutions %u -> %u", base->revolutions, cur->revolutions);
    if (base->transient != cur->transient) NOTE("transient %u -> %u", base->transient, cur->transient);
    if (base->tolerance != cur->tolerance) NOTE("tolerance %g -> %g", base->tolerance, cur->tolerance);
    if (strcmp(base->mode, cur->mode)) NOTE("mode %s -> %s", base->mode, cur->mode);
    /* issue 24: recorded in both (files before them record neither) */
    if (isfinite(base->lyap_tolerance) && isfinite(cur->lyap_tolerance) && base->lyap_tolerance != cur->lyap_tolerance)
        NOTE("Lyapunov tolerance %g -> %g", base->lyap_tolerance, cur->lyap_tolerance);
    if (base->stiff_method >= 0 && cur->stiff_method >= 0 && base->stiff_method != cur->stiff_method)
        NOTE("stiff method %s -> %s", rbs_names_name(RBS_NAMES_STIFF, base->stiff_method),
             rbs_names_name(RBS_NAMES_STIFF, cur->stiff_method));
#undef NOTE
}

/* Status of a row whose current and baseline values are filled in (NaN = no event): cur_has / base_has say
 * whether the method (and, for Floquet rows, its analysis) is in the current / baseline results. Sets the
 * change, the status and the regression flag, and counts the regression. */
static void classify_row(rbs_compare *c, rbs_compare_event *r, int cur_has, int base_has, double max_shift)
{
    r->change = NAN;
    const int hc = !isnan(r->current), hb = !isnan(r->baseline);
    if (!cur_has)
        r->status = RBS_CMP_METHOD_GONE;
    else if (!base_has)
        r->status = RBS_CMP_METHOD_NEW;
    else if (hc && hb) {
        r->change = r->current - r->baseline;
        r->status = fabs(r->change) > max_shift ? RBS_CMP_SHIFTED : RBS_CMP_SAME;
    } else if (hc)
        r->status = RBS_CMP_APPEARED;
    else if (hb)
        r->status = RBS_CMP_DISAPPEARED;
    else
        r->status = RBS_CMP_ABSENT;
    r->regression = r->status == RBS_CMP_SHIFTED || r->status == RBS_CMP_APPEARED ||
                    r->status == RBS_CMP_DISAPPEARED || r->status == RBS_CMP_METHOD_GONE;
    c->n_regressions += (size_t)r->regression;
}

static void compare_verdict(rbs_compare *c, const rbs_results *cur, const rbs_results *base);

/* One window regression: its note (kept while there is room) and the counts. */
static void window_regression(rbs_compare *c, int kind, const char *note)
{
    const size_t cap = sizeof c->window_note / sizeof c->window_note[0];
    if (c->n_window < cap) {
        snprintf(c->window_note[c->n_window], sizeof c->window_note[0], "%s", note);
        c->window_kind[c->n_window] = kind;
    }
    c->n_window++;
    c->n_regressions++;
}

/* Periodic windows (rbs/compare.h): windows match when their smallest periods agree and their speed ranges
 * overlap; an unmatched window appeared or disappeared, a matched one whose start or stop moved by more than
 * max_shift moved. Only where both results carry the window analysis (annotated). */
static void compare_windows(rbs_compare *c, int m, const rbs_method_result *C, const rbs_method_result *B)
{
    if (!C->present || !B->present || !C->annotated || !B->annotated)
        return;
    for (int side = 0; side < 2; side++) {
        const rbs_method_result *X = side ? B : C, *Y = side ? C : B;
        for (size_t i = 0; i < X->n_windows; i++) {
            const rbs_periodic_window *w = &X->windows[i], *match = NULL;
            for (size_t j = 0; j < Y->n_windows && !match; j++)
                if (Y->windows[j].period == w->period && Y->windows[j].start <= w->stop && w->start <= Y->windows[j].stop)
                    match = &Y->windows[j];
            char note[200] = "";
            if (!match)
                snprintf(note, sizeof note, "%s: period-%d window %g..%g rad/s %s", rbs_method_name(m), w->period,
                         w->start, w->stop, side ? "disappeared (none now)" : "appeared (none in the baseline)");
            else if (!side && (fabs(w->start - match->start) > c->max_shift || fabs(w->stop - match->stop) > c->max_shift))
                snprintf(note, sizeof note, "%s: period-%d window moved from %g..%g to %g..%g rad/s (more than %g rad/s)",
                         rbs_method_name(m), w->period, match->start, match->stop, w->start, w->stop, c->max_shift);
            if (!note[0])
                continue;
            window_regression(c, RBS_CMP_WINDOW_PERIODIC, note);
        }
    }
}

/* The hysteresis window [coastdown_return_speed, bifurcation_speed] of a method (NAN bounds: none; a
 * window of zero width is still a window: the return is at the loss). */
static int hysteresis_window(const rbs_method_result *m, double *lo, double *hi)
{
    *lo = m->coastdown_return;
    *hi = m->events[RBS_EV_BIFURCATION].value;
    return m->present && isfinite(*lo) && isfinite(*hi);
}

/* The lowest speed of the method's unstable range: the least of stability threshold, bifurcation point and
 * coast-down return (NAN when none is found). */
static double unstable_from(const rbs_method_result *m)
{
    const double v[3] = {m->events[RBS_EV_STABILITY].value, m->events[RBS_EV_BIFURCATION].value, m->coastdown_return};
    double lo = NAN;
    for (int k = 0; k < 3; k++)
        if (isfinite(v[k]) && !(v[k] >= lo))
            lo = v[k];
    return lo;
}

/* issue 23: the hysteresis window and the unstable range against the operating range (rbs/compare.h). */
static void compare_other_windows(rbs_compare *c, int m, const rbs_results *cur, const rbs_results *base)
{
    const rbs_method_result *C = method_in(cur, m), *B = method_in(base, m);
    if (!C->present || !B->present)
        return;
    char note[200] = "";
    double cl, ch, bl, bh;
    const int hc = hysteresis_window(C, &cl, &ch), hb = hysteresis_window(B, &bl, &bh);
    if (hc && !hb)
        snprintf(note, sizeof note, "%s: hysteresis window %g..%g rad/s (coast-down return..bifurcation point) "
                                    "appeared (none in the baseline)", rbs_method_name(m), cl, ch);
    else if (!hc && hb)
        snprintf(note, sizeof note, "%s: hysteresis window %g..%g rad/s (coast-down return..bifurcation point) "
                                    "disappeared (none now)", rbs_method_name(m), bl, bh);
    else if (hc && hb && (fabs(cl - bl) > c->max_shift || fabs(ch - bh) > c->max_shift))
        snprintf(note, sizeof note, "%s: hysteresis window (coast-down return..bifurcation point) moved from "
                                    "%g..%g to %g..%g rad/s (more than %g rad/s)", rbs_method_name(m), bl, bh, cl, ch,
                 c->max_shift);
    if (note[0])
        window_regression(c, RBS_CMP_WINDOW_HYSTERESIS, note);
    const rbs_operating_range *oc = &cur->operating, *ob = &base->operating;
    if (!oc->given)
        return;
    const double uc = unstable_from(C), ub = unstable_from(B);
    const int in_c = isfinite(uc) && uc <= oc->trip;
    const int in_b = isfinite(ub) && ob->given && ub <= ob->trip;
    if (in_c && !in_b) {
        snprintf(note, sizeof note, "%s: unstable range from %g rad/s now reaches into the operating range "
                                    "%g..%g rad/s (baseline: from %s)", rbs_method_name(m), uc, oc->min, oc->trip,
                 isfinite(ub) ? "above the trip speed" : "none");
        window_regression(c, RBS_CMP_WINDOW_UNSTABLE, note);
    }
}

/* "300, 880, 1250" (the first 8, then "…") into buf */
static void speed_list_text(const double *v, size_t n, char *buf, size_t len)
{
    size_t l = 0;
    buf[0] = '\0';
    if (!n)
        snprintf(buf, len, "(none)");
    for (size_t i = 0; i < n && i < 8 && l + 24 < len; i++)
        l += (size_t)snprintf(buf + l, len - l, "%s%.6g", i ? ", " : "", v[i]);
    if (n > 8 && l + 8 < len)
        snprintf(buf + l, len - l, ", …");
}

/* issue 23: the input keys that differ, named (variant.parameters by section and key; the operating range). */
static void compare_keys(rbs_compare *c, const rbs_results *cur, const rbs_results *base)
{
    char *p = c->keys_note;
    size_t left = sizeof c->keys_note;
#define KEY(...)                                                                                                  \
    do {                                                                                                      \
        int n_ = snprintf(p, left, "%s", c->n_keys ? "; " : "");                                              \
        if (n_ > 0 && (size_t)n_ < left) p += n_, left -= (size_t)n_;                                         \
        n_ = snprintf(p, left, __VA_ARGS__);                                                                  \
        if (n_ > 0 && (size_t)n_ < left) p += n_, left -= (size_t)n_;                                         \
        c->n_keys++;                                                                                          \
    } while (0)
    for (size_t i = 0; i < cur->n_params; i++) {
        const size_t j0 = i < base->n_params ? i : 0; /* the same order in both files: look there first */
        size_t j = base->n_params;
        for (size_t q = 0; q < base->n_params && j == base->n_params; q++) {
            const size_t k = (j0 + q) % base->n_params;
            if (!strcmp(cur->params[i].section, base->params[k].section) && !strcmp(cur->params[i].key, base->params[k].key))
                j = k;
        }
        if (j == base->n_params) {
            if (cur->params[i].text[0])
                KEY("[%s] %s new (%s)", cur->params[i].section, cur->params[i].key, cur->params[i].text);
            else
                KEY("[%s] %s new (%.6g %s)", cur->params[i].section, cur->params[i].key, cur->params[i].value,
                    cur->params[i].unit);
            continue;
        }
        const int same_v = cur->params[i].value == base->params[j].value ||
                           (isnan(cur->params[i].value) && isnan(base->params[j].value));
        if (!same_v || strcmp(cur->params[i].text, base->params[j].text)) {
            if (cur->params[i].text[0] || base->params[j].text[0])
                KEY("[%s] %s %s -> %s", cur->params[i].section, cur->params[i].key, base->params[j].text,
                    cur->params[i].text);
            else
                KEY("[%s] %s %.6g -> %.6g %s", cur->params[i].section, cur->params[i].key, base->params[j].value,
                    cur->params[i].value, cur->params[i].unit);
        }
    }
    for (size_t j = 0; j < base->n_params; j++) {
        size_t i = 0;
        while (i < cur->n_params && (strcmp(cur->params[i].section, base->params[j].section) ||
                                     strcmp(cur->params[i].key, base->params[j].key)))
            i++;
        if (i == cur->n_params)
            KEY("[%s] %s removed", base->params[j].section, base->params[j].key);
    }
    const rbs_operating_range *oc = &cur->operating, *ob = &base->operating;
    if (oc->given != ob->given)
        KEY("[operating] %s", oc->given ? "given now (none in the baseline)" : "no longer given");
    else if (oc->given) {
        static const char *const NM[4] = {"min", "rated", "max", "trip"};
        const double vc[4] = {oc->min, oc->rated, oc->max, oc->trip}, vb[4] = {ob->min, ob->rated, ob->max, ob->trip};
        for (int k = 0; k < 4; k++)
            if (vc[k] != vb[k])
                KEY("[operating] %s %.6g -> %.6g rad/s", NM[k], vb[k], vc[k]);
    }
    /* [criteria]: the design-review settings the verdict is judged by */
    const rbs_criteria_settings *kc = &cur->criteria, *kb = &base->criteria;
    {
        static const char *const CN[6] = {"min_log_decrement", "af_critically_damped", "max_amplitude_ratio",
                                          "nonlinear_margin", "min_orbit_decrement", NULL};
        const double vc[5] = {kc->min_log_decrement, kc->af_critically_damped, kc->max_amplitude_ratio,
                              kc->nonlinear_margin, kc->min_orbit_decrement};
        const double vb[5] = {kb->min_log_decrement, kb->af_critically_damped, kb->max_amplitude_ratio,
                              kb->nonlinear_margin, kb->min_orbit_decrement};
        for (int k = 0; CN[k]; k++)
            if (!(vc[k] == vb[k] || (isnan(vc[k]) && isnan(vb[k]))))
                KEY("[criteria] %s %.6g -> %.6g", CN[k], vb[k], vc[k]);
        if (kc->sm_mode != kb->sm_mode || (kc->sm_mode == RBS_SM_FIXED && kc->sm_fixed != kb->sm_fixed)) {
            char a[32], z[32];
            snprintf(a, sizeof a, kb->sm_mode == RBS_SM_FIXED ? "%.6g %%" : "api684", 100.0 * kb->sm_fixed);
            snprintf(z, sizeof z, kc->sm_mode == RBS_SM_FIXED ? "%.6g %%" : "api684", 100.0 * kc->sm_fixed);
            KEY("[criteria] separation_margin %s -> %s", a, z);
        }
        if (kc->stability_speeds != kb->stability_speeds)
            KEY("[criteria] stability_speeds %s -> %s", rbs_criteria_stab_rule_name(kb->stability_speeds),
                rbs_criteria_stab_rule_name(kc->stability_speeds));
    }
    /* [report]: the keys results.json records */
    {
        static const char *const RN[5] = {"template", "reference", "revision", "prepared", "checked"};
        const char *const rc[5] = {cur->template_name, cur->reference, cur->revision, cur->prepared, cur->checked};
        const char *const rb[5] = {base->template_name, base->reference, base->revision, base->prepared, base->checked};
        for (int k = 0; k < 5; k++)
            if (strcmp(rc[k], rb[k]))
                KEY("[report] %s \"%s\" -> \"%s\"", RN[k], rb[k][0] ? rb[k] : "(none)", rc[k][0] ? rc[k] : "(none)");
        int same = cur->n_report_speeds == base->n_report_speeds;
        for (size_t i = 0; same && i < cur->n_report_speeds; i++)
            same = cur->report_speeds[i] == base->report_speeds[i];
        if (!same) {
            char a[160], z[160];
            speed_list_text(base->report_speeds, base->n_report_speeds, a, sizeof a);
            speed_list_text(cur->report_speeds, cur->n_report_speeds, z, sizeof z);
            KEY("[report] speeds %s -> %s rad/s", a, z);
        }
    }
    /* the samples table: the rows and columns that differ when both results carry the table, else the hash */
    if (cur->n_samples && base->n_samples) {
        static const char *const SC[5] = {"eps", "rpm", "v_z", "z", "tau"};
        size_t nd = 0, shown = 0;
        char rows[600] = "";
        size_t rl = 0;
        const size_t nmin = cur->n_samples < base->n_samples ? cur->n_samples : base->n_samples;
        for (size_t i = 0; i < nmin; i++) {
            const double *a = base->samples + 5 * i, *z = cur->samples + 5 * i;
            int diff = 0;
            for (int k = 0; k < 5; k++)
                diff |= a[k] != z[k];
            if (!diff)
                continue;
            nd++;
            if (shown >= 4 || rl + 120 >= sizeof rows)
                continue;
            int w = snprintf(rows + rl, sizeof rows - rl, "%srow %zu (eps %.6g, %.6g rpm):", shown ? "; " : "", i + 1,
                             z[0], z[1]);
            for (int k = 0; k < 5 && w > 0 && rl + (size_t)w + 40 < sizeof rows; k++)
                if (a[k] != z[k])
                    w += snprintf(rows + rl + (size_t)w, sizeof rows - rl - (size_t)w, " %s %.6g -> %.6g", SC[k], a[k], z[k]);
            if (w > 0)
                rl += (size_t)w;
            shown++;
        }
        if (nd || cur->n_samples != base->n_samples) {
            char more[120] = "";
            if (nd > shown)
                snprintf(more, sizeof more, "; %zu more row%s differ", nd - shown, nd - shown == 1 ? "" : "s");
            if (cur->n_samples != base->n_samples)
                snprintf(more + strlen(more), sizeof more - strlen(more), "%s%zu -> %zu rows", rl || more[0] ? "; " : "",
                         base->n_samples, cur->n_samples);
            KEY("samples table: %s%s", rows, more);
        } else if (c->samples_changed) {
            KEY("samples table: the same rows and values (the file differs in comments or layout only)");
        }
    } else if (c->samples_changed) {
        KEY("samples table: changed (SHA-256 only: %s carries no rows)",
            !base->n_samples && !cur->n_samples ? "neither result" : !base->n_samples ? "the baseline" : "the current result");
    }
#undef KEY
}

/* The located loss of synchronous stability (Floquet analysis) as one more row: the same shift rule. A
 * baseline without Floquet analysis gives no reference (status "no baseline"), not a regression. */
static void compare_floquet(rbs_compare *c, int m, const rbs_method_result *C, const rbs_method_result *B,
                            double max_shift)
{
    if (!C->present && !B->present)
        return;
    if (!C->floquet.computed && !B->floquet.computed)
        return;
    rbs_compare_event *r = &c->rows[c->n_rows++];
    r->method = m;
    r->event = RBS_EV_SYNC_LOSS;
    r->current = C->present && C->floquet.computed ? C->floquet.ev.value : NAN;
    r->baseline = B->present && B->floquet.computed ? B->floquet.ev.value : NAN;
    classify_row(c, r, C->present, B->present && B->floquet.computed, max_shift);
}

int rbs_compare_results(const rbs_results *cur, const rbs_results *base, double max_shift, rbs_compare *c,
                        rbs_error *err)
{
    if (!c)
        return rbs_error_set(err, RBS_EINVAL, "rbs_compare_results: no output");
    memset(c, 0, sizeof *c);
    if (!cur || !base)
        return rbs_error_set(err, RBS_EINVAL, "rbs_compare_results: missing results");
    if (!isfinite(max_shift) || max_shift < 0)
        return rbs_error_set(err, RBS_EINVAL, "max shift %g rad/s: allowed a finite number >= 0", max_shift);
    c->max_shift = max_shift;
    snprintf(c->cur_variant, sizeof c->cur_variant, "%s", cur->variant_name);
    snprintf(c->base_variant, sizeof c->base_variant, "%s", base->variant_name);
    snprintf(c->cur_version, sizeof c->cur_version, "%s", cur->tool_version);
    snprintf(c->base_version, sizeof c->base_version, "%s", base->tool_version);
    snprintf(c->cur_ini_sha256, sizeof c->cur_ini_sha256, "%s", cur->ini_sha256);
    snprintf(c->base_ini_sha256, sizeof c->base_ini_sha256, "%s", base->ini_sha256);
    snprintf(c->cur_samples_sha256, sizeof c->cur_samples_sha256, "%s", cur->samples_sha256);
    snprintf(c->base_samples_sha256, sizeof c->base_samples_sha256, "%s", base->samples_sha256);
    c->variant_changed = strcmp(cur->variant_name, base->variant_name) != 0;
    c->version_changed = strcmp(cur->tool_version, base->tool_version) != 0;
    c->ini_changed = strcmp(cur->ini_sha256, base->ini_sha256) != 0;
    c->samples_changed = strcmp(cur->samples_sha256, base->samples_sha256) != 0;
    compare_settings(c, cur, base);
    compare_keys(c, cur, base);

    size_t cap = 0;
    int ids[RBS_NMETHODS]; /* report order: VP first */
    const int nm_ = (int)rbs_method_ids_ranked(ids, RBS_NMETHODS);
    for (int k = 0; k < nm_; k++) {
        const int m = ids[k];
        const rbs_method_result *C = method_in(cur, m), *B = method_in(base, m);
        c->in_current[m] = C->present;
        c->in_baseline[m] = B->present;
        if (!C->present && !B->present)
            continue;
        for (int e = 0; e < RBS_NEVENTS; e++) {
            rbs_compare_event *r = &c->rows[c->n_rows++];
            r->method = m;
            r->event = e;
            r->current = C->present ? C->events[e].value : NAN;
            r->baseline = B->present ? B->events[e].value : NAN;
            classify_row(c, r, C->present, B->present, max_shift);
        }
        compare_floquet(c, m, C, B, max_shift);
        compare_windows(c, m, C, B);
        compare_other_windows(c, m, cur, base);
        if (C->present && B->present) {
            int st = compare_motion(c, &cap, m, C, B, err);
            if (st != RBS_OK) {
                rbs_compare_release(c);
                return st;
            }
        }
    }
    c->n_regressions += c->n_motion;
    compare_verdict(c, cur, base);
    return RBS_OK;
}

int rbs_compare_files(const char *cur_path, const char *base_path, double max_shift, rbs_compare *c,
                      rbs_error *err)
{
    if (c)
        memset(c, 0, sizeof *c);
    rbs_results *cur = NULL, *base = NULL;
    /* events, motion types and hashes only: the sidecar's arrays are not needed */
    int st = rbs_results_read_flags(&cur, cur_path, RBS_RESULTS_SKIP_BULK, err);
    if (st == RBS_OK)
        st = rbs_results_read_flags(&base, base_path, RBS_RESULTS_SKIP_BULK, err);
    if (st == RBS_OK)
        st = rbs_compare_results(cur, base, max_shift, c, err);
    rbs_results_free(cur);
    rbs_results_free(base);
    return st;
}

void rbs_compare_release(rbs_compare *c)
{
    if (!c)
        return;
    free(c->motion);
    c->motion = NULL;
    c->n_motion = 0;
}

const char *rbs_compare_window_heading(int kind)
{
    switch (kind) {
    case RBS_CMP_WINDOW_PERIODIC: return "Periodic window changes";
    case RBS_CMP_WINDOW_HYSTERESIS: return "Hysteresis window changes";
    case RBS_CMP_WINDOW_UNSTABLE: return "Unstable range reaching into the operating range";
    }
    return "Window changes";
}

const char *rbs_compare_status_name(int status)
{
    switch (status) {
    case RBS_CMP_SAME: return "same";
    case RBS_CMP_SHIFTED: return "shifted";
    case RBS_CMP_APPEARED: return "appeared";
    case RBS_CMP_DISAPPEARED: return "disappeared";
    case RBS_CMP_ABSENT: return "absent";
    case RBS_CMP_METHOD_GONE: return "method not run";
    case RBS_CMP_METHOD_NEW: return "no baseline";
    }
    return "unknown";
}

/* ------------------------------------------------------------------------------------------------ */
/* text                                                                                             */

static void fmt_value(double v, int present, char *buf, size_t n)
{
    if (!present)
        snprintf(buf, n, "-");
    else if (isnan(v))
        snprintf(buf, n, "none");
    else
        snprintf(buf, n, "%.1f", v);
}

const char *rbs_compare_row_words(const rbs_compare *c, const rbs_compare_event *r, char *buf, size_t n)
{
    switch (r->status) {
    case RBS_CMP_SHIFTED: snprintf(buf, n, "moved more than %g rad/s", c->max_shift); break;
    case RBS_CMP_APPEARED: snprintf(buf, n, "appeared (none in the baseline)"); break;
    case RBS_CMP_DISAPPEARED: snprintf(buf, n, "disappeared (none now)"); break;
    case RBS_CMP_METHOD_GONE: snprintf(buf, n, "method not run now"); break;
    case RBS_CMP_METHOD_NEW: snprintf(buf, n, "no baseline for this method"); break;
    case RBS_CMP_ABSENT: snprintf(buf, n, "none in both"); break;
    default: snprintf(buf, n, "%s", r->change == 0.0 ? "same" : "within max shift"); break;
    }
    return buf;
}

const char *rbs_compare_motion_words(void) { return "motion type changed"; }

static void row_text(rbs_buf *b, const rbs_compare *c, const rbs_compare_event *r)
{
    char cu[32], ba[32], ch[32], what[96];
    fmt_value(r->current, c->in_current[r->method], cu, sizeof cu);
    fmt_value(r->baseline, c->in_baseline[r->method], ba, sizeof ba);
    if (isnan(r->change))
        snprintf(ch, sizeof ch, "-");
    else
        snprintf(ch, sizeof ch, "%+.1f", r->change);
    rbs_compare_row_words(c, r, what, sizeof what);
    rbs_buf_printf(b, "%-12s %-20s %12s %12s %10s  %s%s\n", rbs_method_name(r->method), rbs_event_key(r->event), cu,
                   ba, ch, r->regression ? "REGRESSION: " : "", what);
}

static void hash_text(rbs_buf *b, const char *key, int changed, const char *cur, const char *base)
{
    if (changed)
        rbs_buf_printf(b, "  %-27s CHANGED: baseline %s\n  %-27s          now      %s\n", key, base[0] ? base : "(none)", "",
                  cur[0] ? cur : "(none)");
    else
        rbs_buf_printf(b, "  %-27s unchanged (%.12s)\n", key, cur);
}

static void verdict_text(rbs_buf *b, const rbs_compare *c);

int rbs_compare_format(const rbs_compare *c, const char *cur_name, const char *base_name, char **out,
                       rbs_error *err)
{
    if (!c || !out)
        return rbs_error_set(err, RBS_EINVAL, "rbs_compare_format: bad argument");
    *out = NULL;
    rbs_buf b = {0};
    rbs_buf_printf(&b, "current:  %s (variant %s, rbsreport %s)\n", cur_name ? cur_name : "current", c->cur_variant,
              c->cur_version);
    rbs_buf_printf(&b, "baseline: %s (variant %s, rbsreport %s)\n", base_name ? base_name : "baseline", c->base_variant,
              c->base_version);
    rbs_buf_printf(&b, "max shift %g rad/s\n", c->max_shift);
    rbs_buf_printf(&b, "inputs:\n");
    if (c->variant_changed)
        rbs_buf_printf(&b, "  %-27s CHANGED: %s -> %s\n", "variant name", c->base_variant, c->cur_variant);
    hash_text(&b, "variant.ini_sha256", c->ini_changed, c->cur_ini_sha256, c->base_ini_sha256);
    hash_text(&b, "variant.samples_sha256", c->samples_changed, c->cur_samples_sha256, c->base_samples_sha256);
    if (c->version_changed)
        rbs_buf_printf(&b, "  %-27s CHANGED: %s -> %s\n", "tool version", c->base_version, c->cur_version);
    if (c->settings_changed)
        rbs_buf_printf(&b, "  %-27s CHANGED: %s\n", "sweep settings", c->settings_note);
    if (c->n_keys)
        rbs_buf_printf(&b, "  %-27s CHANGED: %s\n", "input keys", c->keys_note);
    int ids[RBS_NMETHODS]; /* report order: VP first */
    const int nm_ = (int)rbs_method_ids_ranked(ids, RBS_NMETHODS);
    for (int k = 0; k < nm_; k++) {
        const int m = ids[k];
        if (c->in_current[m] && c->in_baseline[m])
            rbs_buf_printf(&b, "  %-27s %zu speeds in both\n", rbs_method_name(m), c->n_common_speeds[m]);
    }
    if (c->n_regressions)
        rbs_buf_printf(&b, "result: %zu regression%s\n", c->n_regressions, c->n_regressions == 1 ? "" : "s");
    else
        rbs_buf_printf(&b, "result: clean (no regression)\n");
    verdict_text(&b, c);
    if (c->n_window) {
        rbs_buf_printf(&b, "\nwindow regressions (periodic, hysteresis, operating range)\n");
        for (size_t i = 0; i < c->n_window && i < sizeof c->window_note / sizeof c->window_note[0]; i++)
            rbs_buf_printf(&b, "  REGRESSION: %s\n", c->window_note[i]);
    }
    const char *hdr = "%-12s %-20s %12s %12s %10s  %s\n";
    if (c->n_regressions > c->n_verdict + c->n_window) {
        rbs_buf_printf(&b, "\nregressions [rad/s]\n");
        rbs_buf_printf(&b, hdr, "method", "event", "now", "baseline", "change", "status");
        for (size_t i = 0; i < c->n_rows; i++)
            if (c->rows[i].regression)
                row_text(&b, c, &c->rows[i]);
        for (size_t i = 0; i < c->n_motion; i++) {
            const rbs_compare_motion *m = &c->motion[i];
            char ev[40];
            snprintf(ev, sizeof ev, "motion at %.1f", m->speed);
            rbs_buf_printf(&b, "%-12s %-20s %12s %12s %10s  REGRESSION: %s\n", rbs_method_name(m->method),
                      ev, rbs_motion_name(m->current), rbs_motion_name(m->baseline), "-", rbs_compare_motion_words());
        }
    }
    size_t others = 0;
    for (size_t i = 0; i < c->n_rows; i++)
        others += !c->rows[i].regression;
    if (others) {
        rbs_buf_printf(&b, "\n%s [rad/s]\n", c->n_regressions ? "other events" : "events");
        rbs_buf_printf(&b, hdr, "method", "event", "now", "baseline", "change", "status");
        for (size_t i = 0; i < c->n_rows; i++)
            if (!c->rows[i].regression)
                row_text(&b, c, &c->rows[i]);
    }
    *out = rbs_buf_take(&b, NULL);
    if (!*out)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory formatting the comparison");
    return RBS_OK;
}

int rbs_compare_regressions_text(const rbs_compare *c, const char *label, char **out, rbs_error *err)
{
    if (!c || !out)
        return rbs_error_set(err, RBS_EINVAL, "rbs_compare_regressions_text: bad argument");
    *out = NULL;
    rbs_buf b = {0};
    rbs_buf_append(&b, "", 0);
    const char *lab = label ? label : c->cur_variant;
    for (size_t i = 0; i < c->n_rows; i++) {
        const rbs_compare_event *r = &c->rows[i];
        if (!r->regression)
            continue;
        char cu[32], ba[32], what[96];
        fmt_value(r->current, c->in_current[r->method], cu, sizeof cu);
        fmt_value(r->baseline, c->in_baseline[r->method], ba, sizeof ba);
        rbs_compare_row_words(c, r, what, sizeof what);
        rbs_buf_printf(&b, "%s: %s %s [rad/s]: %s -> %s", lab, rbs_method_name(r->method), rbs_event_key(r->event),
                       ba, cu);
        if (!isnan(r->change))
            rbs_buf_printf(&b, " (%+.1f)", r->change);
        rbs_buf_printf(&b, ": %s\n", what);
    }
    for (size_t i = 0; i < c->n_motion; i++) {
        const rbs_compare_motion *m = &c->motion[i];
        rbs_buf_printf(&b, "%s: %s motion at %.1f rad/s: %s -> %s: %s\n", lab, rbs_method_name(m->method), m->speed,
                       rbs_motion_name(m->baseline), rbs_motion_name(m->current), rbs_compare_motion_words());
    }
    for (size_t i = 0; i < c->n_window && i < sizeof c->window_note / sizeof c->window_note[0]; i++)
        rbs_buf_printf(&b, "%s: %s\n", lab, c->window_note[i]);
    *out = rbs_buf_take(&b, NULL);
    if (!*out)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory listing the regressions");
    return RBS_OK;
}

/* ---- design-review verdict regressions ---- */

/* The criterion's value against its requirement, as text: "min log decrement 0.08 < 0.1" */
static void criterion_value(const rbs_criteria_result *r, int k, char *buf, size_t n)
{
    buf[0] = '\0';
    if (!r->evaluated[k]) {
        snprintf(buf, n, "not evaluated");
        return;
    }
    switch (k) {
    case RBS_CRIT_SEPARATION:
        for (size_t j = 0; j < r->n_criticals; j++)
            if (!r->margins[j].pass) {
                snprintf(buf, n, "critical %.4g rad/s: margin %.3g %% < required %.3g %%", r->criticals[j].speed,
                         100.0 * r->margins[j].actual, 100.0 * r->margins[j].required);
                return;
            }
        break;
    case RBS_CRIT_STABILITY:
        snprintf(buf, n, "min log decrement %.4g at %.4g rad/s", r->stability.min_log_decrement, r->stability.at_speed);
        break;
    case RBS_CRIT_NONLINEAR:
        snprintf(buf, n, "bifurcation margin %.3g %%, oil-whirl margin %.3g %%, required %.3g %%",
                 100.0 * r->nonlinear.bifurcation_margin, 100.0 * r->nonlinear.oil_whirl_margin,
                 100.0 * r->nonlinear.required);
        break;
    case RBS_CRIT_SEAL_AMPLITUDE:
        snprintf(buf, n, "seal amplitude ratio %.4g (%zu speeds missing)", r->amplitude.seal_ratio, r->amplitude.n_missing);
        break;
    case RBS_CRIT_BEARING_AMPLITUDE:
        snprintf(buf, n, "bearing amplitude ratio %.4g (%zu speeds missing)", r->amplitude.bearing_ratio,
                 r->amplitude.n_missing);
        break;
    case RBS_CRIT_ORBIT:
        snprintf(buf, n, "orbit decrement %.4g at %.4g rad/s (%zu speeds without an orbit)", r->orbit.min_decrement,
                 r->orbit.at_speed, r->orbit.n_missing);
        break;
    default: break;
    }
}

static void verdict_note(rbs_compare *c, const char *fmt, const char *a, const char *b2, const char *d)
{
    const size_t cap = sizeof c->verdict_note / sizeof c->verdict_note[0];
    if (c->n_verdict < cap)
        snprintf(c->verdict_note[c->n_verdict], sizeof c->verdict_note[0], fmt, a, b2, d);
    c->n_verdict++;
    c->n_regressions++;
}

/* Rule: per method in both results, a verdict given in the baseline and now not given, a verdict pass in the
 * baseline and fail now, and every criterion that passed in the baseline and fails now are regressions. A
 * verdict that appears, or a criterion that now passes, is not. */
static void compare_verdict(rbs_compare *c, const rbs_results *cur, const rbs_results *base)
{
    c->n_verdict = 0;
    int ids[RBS_NMETHODS]; /* report order: VP first */
    const int nm_ = (int)rbs_method_ids_ranked(ids, RBS_NMETHODS);
    for (int q = 0; q < nm_; q++) {
        const int m = ids[q];
        const rbs_method_result *C = method_in(cur, m), *B = method_in(base, m);
        if (!C->present || !B->present || !B->criteria.given)
            continue;
        const char *nm = rbs_method_name(m);
        if (!C->criteria.given) {
            verdict_note(c, "%s: verdict no longer given (%s%s)", nm, cur->verdict_reason[0] ? cur->verdict_reason : "no reason recorded", "");
            continue;
        }
        if (B->criteria.pass && !C->criteria.pass)
            verdict_note(c, "%s: verdict pass -> fail%s%s", nm, "", "");
        for (int k = 0; k < RBS_NCRIT; k++)
            if (!B->criteria.failed[k] && C->criteria.failed[k]) {
                char v[160];
                criterion_value(&C->criteria, k, v, sizeof v);
                verdict_note(c, "%s: %s passed, now fails: %s", nm, rbs_criteria_name(k), v);
            }
    }
}

static void verdict_text(rbs_buf *b, const rbs_compare *c)
{
    if (!c->n_verdict)
        return;
    const size_t cap = sizeof c->verdict_note / sizeof c->verdict_note[0];
    rbs_buf_printf(b, "\ndesign-review verdict regressions\n");
    for (size_t i = 0; i < c->n_verdict && i < cap; i++)
        rbs_buf_printf(b, "  REGRESSION: %s\n", c->verdict_note[i]);
}
