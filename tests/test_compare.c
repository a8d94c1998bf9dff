/* test_compare.c — results now vs baseline (src/io/compare.c): identical results compare clean; a shift
 * up to max_shift is not a regression, beyond it is; an event appearing or disappearing, a method no
 * longer run and a motion-type change at a common speed are regressions; changed hashes and settings are
 * reported but not flagged; the text lists regressions first; files are read with their names in errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rbs/compare.h"
#include "rbs/results.h"
#include "testutil.h"

/* A small results object: both methods, n speeds from 100 step 10 (reversed order for coastdown),
 * critical speed and bifurcation present, oil whirl and stability absent. */
static rbs_results *make(size_t n, int reversed)
{
    rbs_results *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    snprintf(r->tool_version, sizeof r->tool_version, "0.1.0");
    snprintf(r->variant_name, sizeof r->variant_name, "unit");
    memset(r->ini_sha256, 'a', 64);
    memset(r->samples_sha256, 'b', 64);
    snprintf(r->mode, sizeof r->mode, "continuation");
    snprintf(r->kernel, sizeof r->kernel, "cubic");
    snprintf(r->template_name, sizeof r->template_name, "nightly");
    r->start = 100;
    r->stop = 100 + 10.0 * (double)(n - 1);
    r->step = 10;
    r->revolutions = 40;
    r->transient = 20;
    r->tolerance = 1e-8;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        assert_int_equal(rbs_results_alloc_method(r, m, n, &err), RBS_OK);
        rbs_method_result *M = &r->methods[m];
        M->events[RBS_EV_CRITICAL].value = 330.0 + m;
        M->events[RBS_EV_BIFURCATION].value = 750.0 - 20 * m;
        for (size_t i = 0; i < n; i++) {
            const size_t k = reversed ? n - 1 - i : i;
            M->speeds[i].speed = 100 + 10.0 * (double)k;
            M->speeds[i].motion = k < n / 2 ? RBS_MOTION_PERIOD1 : RBS_MOTION_QUASI;
            M->speeds[i].period = k < n / 2;
        }
    }
    return r;
}

/* A comparison under test: current a and baseline b (freed with it), their comparison c, its text. */
typedef struct pair {
    rbs_results *a, *b;
    rbs_compare c;
    char *text;
} pair;

/* a and b are make(12, 0) unless given */
static void pair_init(pair *p, rbs_results *a, rbs_results *b)
{
    memset(p, 0, sizeof *p);
    p->a = a ? a : make(12, 0);
    p->b = b ? b : make(12, 0);
}

/* a compared with b at max_shift (it must succeed; the previous comparison released): the regressions */
static size_t pair_compare(pair *p, double max_shift)
{
    rbs_compare_release(&p->c);
    rbs_error err;
    assert_int_equal(rbs_compare_results(p->a, p->b, max_shift, &p->c, &err), RBS_OK);
    return p->c.n_regressions;
}

/* compare's table of the comparison, the files named cur and base */
static const char *pair_text(pair *p, const char *cur, const char *base)
{
    free(p->text);
    p->text = NULL;
    rbs_error err;
    assert_int_equal(rbs_compare_format(&p->c, cur, base, &p->text, &err), RBS_OK);
    return p->text;
}

static void pair_free(pair *p)
{
    free(p->text);
    rbs_compare_release(&p->c);
    rbs_results_free(p->a);
    rbs_results_free(p->b);
}

static void test_identical_is_clean(void **state)
{
    (void)state;
    pair p;
    pair_init(&p, NULL, NULL);
    assert_int_equal(pair_compare(&p, 10), 0);
    const rbs_compare *c = &p.c;
    assert_int_equal(c->n_rows, RBS_NMETHODS * RBS_NEVENTS);
    assert_int_equal(c->n_motion, 0);
    assert_int_equal(c->n_common_speeds[RBS_METHOD_VP], 12);
    assert_false(c->ini_changed || c->samples_changed || c->settings_changed || c->version_changed);
    /* canonical order: vp first, then traditional, events in RBS_EV_* order */
    assert_int_equal(c->rows[0].method, RBS_METHOD_VP);
    assert_int_equal(c->rows[RBS_NEVENTS].method, RBS_METHOD_TRAD);
    for (size_t i = 0; i < c->n_rows; i++) {
        assert_int_equal(c->rows[i].event, (int)(i % RBS_NEVENTS));
        const int ev = c->rows[i].event;
        if (ev == RBS_EV_CRITICAL || ev == RBS_EV_BIFURCATION) {
            assert_int_equal(c->rows[i].status, RBS_CMP_SAME);
            assert_true(c->rows[i].change == 0.0);
        } else {
            assert_int_equal(c->rows[i].status, RBS_CMP_ABSENT);
            assert_true(isnan(c->rows[i].change));
        }
    }
    const char *text = pair_text(&p, "cur.json", "base.json");
    assert_contains(text, "result: clean");
    assert_null(strstr(text, "REGRESSION"));
    assert_null(strstr(text, "CHANGED"));
    pair_free(&p);
}

static void test_shift_threshold(void **state)
{
    (void)state;
    pair p;
    pair_init(&p, NULL, NULL);
    p.a->methods[RBS_METHOD_VP].events[RBS_EV_CRITICAL].value += 10.0; /* exactly max_shift: tolerated */
    p.a->methods[RBS_METHOD_TRAD].events[RBS_EV_BIFURCATION].value -= 10.5; /* beyond */
    assert_int_equal(pair_compare(&p, 10), 1);
    const rbs_compare_event *vc = &p.c.rows[RBS_EV_CRITICAL], *tb = &p.c.rows[RBS_NEVENTS + RBS_EV_BIFURCATION];
    assert_int_equal(vc->status, RBS_CMP_SAME);
    assert_false(vc->regression);
    assert_true(fabs(vc->change - 10.0) < 1e-12);
    assert_int_equal(tb->status, RBS_CMP_SHIFTED);
    assert_true(tb->regression);
    assert_true(fabs(tb->change + 10.5) < 1e-12);
    /* max shift 0: any change is a regression */
    assert_int_equal(pair_compare(&p, 0), 2);
    /* bad max shift */
    rbs_compare c;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_compare_results(p.a, p.b, -1, &c, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_compare_results(p.a, p.b, NAN, &c, &err), RBS_EINVAL);
    pair_free(&p);
}

static void test_appear_disappear(void **state)
{
    (void)state;
    pair p;
    pair_init(&p, NULL, NULL);
    p.a->methods[RBS_METHOD_VP].events[RBS_EV_OIL_WHIRL].value = 1370; /* appeared */
    p.a->methods[RBS_METHOD_TRAD].events[RBS_EV_CRITICAL].value = NAN; /* disappeared */
    assert_int_equal(pair_compare(&p, 1e6), 2);
    const rbs_compare_event *ow = &p.c.rows[RBS_EV_OIL_WHIRL], *cr = &p.c.rows[RBS_NEVENTS + RBS_EV_CRITICAL];
    assert_int_equal(ow->status, RBS_CMP_APPEARED);
    assert_int_equal(cr->status, RBS_CMP_DISAPPEARED);
    assert_true(ow->regression && cr->regression);
    pair_free(&p);
}

static void test_motion_change_at_common_speed(void **state)
{
    (void)state;
    /* current is a coastdown (speeds descending) over a longer range; baseline ascending */
    pair p;
    pair_init(&p, make(16, 1), NULL);
    rbs_results *a = p.a, *b = p.b;
    /* the ranges differ, so the motion split point differs: recompute baseline so speeds < 180 are
     * period-1 in both, then flip one common speed (150 rad/s) and one speed only the current has */
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_method_result *A = &a->methods[m], *B = &b->methods[m];
        for (size_t i = 0; i < A->n_speeds; i++)
            A->speeds[i].motion = A->speeds[i].speed < 180 ? RBS_MOTION_PERIOD1 : RBS_MOTION_QUASI;
        for (size_t i = 0; i < B->n_speeds; i++)
            B->speeds[i].motion = B->speeds[i].speed < 180 ? RBS_MOTION_PERIOD1 : RBS_MOTION_QUASI;
    }
    rbs_method_result *A = &a->methods[RBS_METHOD_TRAD];
    for (size_t i = 0; i < A->n_speeds; i++) {
        if (A->speeds[i].speed == 150)
            A->speeds[i].motion = RBS_MOTION_CHAOTIC;
        if (A->speeds[i].speed == 240) /* not in the baseline (100..210) */
            A->speeds[i].motion = RBS_MOTION_CONTACT;
    }
    assert_int_equal(pair_compare(&p, 10), 1);
    const rbs_compare *c = &p.c;
    assert_int_equal(c->n_common_speeds[RBS_METHOD_TRAD], 12);
    assert_int_equal(c->n_motion, 1);
    assert_int_equal(c->motion[0].method, RBS_METHOD_TRAD);
    assert_true(c->motion[0].speed == 150);
    assert_int_equal(c->motion[0].current, RBS_MOTION_CHAOTIC);
    assert_int_equal(c->motion[0].baseline, RBS_MOTION_PERIOD1);
    assert_true(c->settings_changed);
    assert_non_null(strstr(c->settings_note, "stop 210 -> 250"));
    assert_contains(pair_text(&p, "cur", "base"), "motion at 150.0", "chaotic", "motion type changed");
    pair_free(&p);
}

/* Issue 24: the Lyapunov tangent runs' tolerance and the stiff method are noted as changed settings when both
 * files record them and they differ; a file that records neither (written before them) notes nothing. */
static void test_recorded_settings(void **state)
{
    (void)state;
    pair p;
    pair_init(&p, NULL, NULL);
    p.a->lyap_tolerance = 1e-6, p.b->lyap_tolerance = 1e-8;
    p.a->stiff_method = 1, p.b->stiff_method = 0;
    pair_compare(&p, 10);
    assert_true(p.c.settings_changed);
    assert_non_null(strstr(p.c.settings_note, "Lyapunov tolerance 1e-08 -> 1e-06"));
    assert_non_null(strstr(p.c.settings_note, "stiff method rodas -> radau"));
    p.b->lyap_tolerance = NAN, p.b->stiff_method = -1; /* the baseline records neither */
    pair_compare(&p, 10);
    assert_false(p.c.settings_changed);
    p.b->lyap_tolerance = 1e-6, p.b->stiff_method = 1; /* the same */
    pair_compare(&p, 10);
    assert_false(p.c.settings_changed);
    pair_free(&p);
}

static void test_method_gone_and_new(void **state)
{
    (void)state;
    rbs_results *a = make(12, 0);
    rbs_error err;
    /* current lacks vp; baseline lacks traditional */
    rbs_results *a2 = NULL;
    assert_int_equal(rbs_results_new(&a2, &err), RBS_OK);
    memcpy(a2->ini_sha256, a->ini_sha256, sizeof a2->ini_sha256);
    memcpy(a2->samples_sha256, a->samples_sha256, sizeof a2->samples_sha256);
    assert_int_equal(rbs_results_alloc_method(a2, RBS_METHOD_TRAD, 1, &err), RBS_OK);
    a2->methods[RBS_METHOD_TRAD].speeds[0].speed = 100;
    rbs_results *b2 = NULL;
    assert_int_equal(rbs_results_new(&b2, &err), RBS_OK);
    assert_int_equal(rbs_results_alloc_method(b2, RBS_METHOD_VP, 1, &err), RBS_OK);
    b2->methods[RBS_METHOD_VP].events[RBS_EV_CRITICAL].value = 330;
    b2->methods[RBS_METHOD_VP].speeds[0].speed = 100;
    pair p;
    pair_init(&p, a2, b2);
    assert_int_equal(pair_compare(&p, 10), RBS_NEVENTS);
    const rbs_compare *c = &p.c;
    assert_int_equal(c->n_rows, 2 * RBS_NEVENTS);
    for (int e = 0; e < RBS_NEVENTS; e++) {
        assert_int_equal(c->rows[e].status, RBS_CMP_METHOD_GONE);
        assert_true(c->rows[e].regression);
        assert_int_equal(c->rows[RBS_NEVENTS + e].status, RBS_CMP_METHOD_NEW);
        assert_false(c->rows[RBS_NEVENTS + e].regression);
    }
    assert_contains(pair_text(&p, "cur", "base"), "method not run now", "no baseline for this method");
    pair_free(&p);
    rbs_results_free(a);
}

static void test_hash_change_shown_not_flagged(void **state)
{
    (void)state;
    pair p;
    pair_init(&p, NULL, NULL);
    memset(p.a->samples_sha256, 'c', 64);
    p.a->methods[RBS_METHOD_VP].events[RBS_EV_STABILITY].value = 700; /* appeared: a regression */
    assert_int_equal(pair_compare(&p, 10), 1);
    assert_true(p.c.samples_changed);
    assert_false(p.c.ini_changed);
    const char *text = pair_text(&p, "cur", "base");
    char cc[65], bb[65];
    memset(cc, 'c', 64), cc[64] = '\0';
    memset(bb, 'b', 64), bb[64] = '\0';
    assert_contains(text, "samples_sha256      CHANGED", cc, bb);
    /* regressions first: the flagged row comes before every unflagged one */
    const char *reg = strstr(text, "REGRESSION: appeared"), *other = strstr(text, "other events");
    assert_non_null(reg);
    assert_non_null(other);
    assert_true(reg < other);
    assert_true(strstr(text, "vp           critical_speed") > other);
    pair_free(&p);
}

static void test_files(void **state)
{
    (void)state;
    char dir[] = "/tmp/rbs-test-compare-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char pa[256], pb[256];
    snprintf(pa, sizeof pa, "%s/a.json", dir);
    snprintf(pb, sizeof pb, "%s/missing.json", dir);
    rbs_results *a = make(70, 0); /* 100 .. 790 rad/s: the events (330, 750) inside the sweep, as the reader checks */
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_write(a, pa, 1, &err), RBS_OK);
    rbs_compare c;
    assert_int_equal(rbs_compare_files(pa, pa, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 0);
    rbs_compare_release(&c);
    assert_int_equal(rbs_compare_files(pa, pb, 10, &c, &err), RBS_EIO);
    assert_non_null(strstr(err.msg, "missing.json"));
    rbs_compare_release(&c); /* safe after a failure */
    FILE *f = fopen(pb, "w");
    fputs("{\"tool_version\": 1}", f);
    fclose(f);
    rbs_error_clear(&err);
    assert_int_equal(rbs_compare_files(pa, pb, 10, &c, &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "missing.json"));
    assert_non_null(strstr(err.msg, "tool_version"));
    unlink(pa);
    unlink(pb);
    snprintf(pa, sizeof pa, "%s/a.bin", dir); /* results.json's sidecar */
    unlink(pa);
    assert_int_equal(rmdir(dir), 0);
    rbs_results_free(a);
}

/* ---- design-review verdict regressions ---- */

/* A judged method: every criterion evaluated, passing, one critical with the given margin. */
static void judged(rbs_results *r, int m, double sm_actual)
{
    rbs_criteria_result *c = &r->methods[m].criteria;
    memset(c, 0, sizeof *c);
    c->given = 1;
    for (int k = 0; k < RBS_NCRIT; k++)
        c->evaluated[k] = 1;
    c->n_criticals = 1;
    c->criticals[0].speed = 312.35;
    c->margins[0].required = 0.1587;
    c->margins[0].actual = sm_actual;
    c->margins[0].pass = sm_actual >= c->margins[0].required;
    c->stability.min_log_decrement = 0.1834;
    c->stability.pass = 1;
    c->failed[RBS_CRIT_SEPARATION] = !c->margins[0].pass;
    c->n_failed = (size_t)c->failed[RBS_CRIT_SEPARATION];
    c->pass = c->n_failed == 0;
}

static void fail_stability(rbs_results *r, int m, double logdec)
{
    rbs_criteria_result *c = &r->methods[m].criteria;
    c->stability.min_log_decrement = logdec;
    c->stability.at_speed = 659.73;
    c->stability.pass = 0;
    c->failed[RBS_CRIT_STABILITY] = 1;
    c->n_failed++;
    c->pass = 0;
}

static int has_note(const rbs_compare *c, const char *text)
{
    for (size_t i = 0; i < c->n_verdict; i++)
        if (strstr(c->verdict_note[i], text))
            return 1;
    return 0;
}

static void test_verdict_regressions(void **state)
{
    (void)state;
    rbs_results *a = make(12, 0), *b = make(12, 0);
    rbs_compare c;
    rbs_error err;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        judged(a, m, 0.4265);
        judged(b, m, 0.4265);
    }
    /* same verdicts: clean */
    assert_int_equal(rbs_compare_results(a, b, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 0);
    assert_int_equal(c.n_verdict, 0);
    rbs_compare_release(&c);
    /* vp turns from pass to fail on stability: the flip and the criterion, 2 regressions */
    fail_stability(a, RBS_METHOD_VP, 0.0834);
    assert_int_equal(rbs_compare_results(a, b, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 2);
    assert_int_equal(c.n_verdict, 2);
    assert_true(has_note(&c, "vp: verdict pass -> fail"));
    assert_true(has_note(&c, "vp: stability passed, now fails: min log decrement 0.0834 at 659.7 rad/s"));
    assert_false(has_note(&c, "traditional"));
    char *txt = NULL;
    assert_int_equal(rbs_compare_format(&c, "now", "base", &txt, &err), RBS_OK);
    assert_non_null(strstr(txt, "design-review verdict regressions"));
    assert_non_null(strstr(txt, "REGRESSION: vp: verdict pass -> fail"));
    assert_non_null(strstr(txt, "result: 2 regressions"));
    free(txt);
    rbs_compare_release(&c);
    /* the other way round (fail -> pass) is an improvement, not a regression */
    assert_int_equal(rbs_compare_results(b, a, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 0);
    rbs_compare_release(&c);
    /* both fail on stability, and now the separation margin falls below its requirement too: 1 regression */
    fail_stability(b, RBS_METHOD_VP, 0.0912);
    judged(a, RBS_METHOD_VP, 0.0321);
    fail_stability(a, RBS_METHOD_VP, 0.0834);
    assert_int_equal(rbs_compare_results(a, b, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 1);
    assert_true(has_note(&c, "vp: separation_margin passed, now fails: critical 312.4 rad/s: margin 3.21 % < required 15.9 %"));
    rbs_compare_release(&c);
    /* a verdict no longer given (operating range dropped) is a regression; one that appears is not */
    memset(&a->methods[RBS_METHOD_TRAD].criteria, 0, sizeof a->methods[RBS_METHOD_TRAD].criteria);
    snprintf(a->verdict_reason, sizeof a->verdict_reason, "no operating range given");
    assert_int_equal(rbs_compare_results(a, b, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 2);
    assert_true(has_note(&c, "traditional: verdict no longer given (no operating range given)"));
    rbs_compare_release(&c);
    assert_int_equal(rbs_compare_results(b, a, 10, &c, &err), RBS_OK);
    assert_false(has_note(&c, "traditional"));
    rbs_compare_release(&c);
    rbs_results_free(a);
    rbs_results_free(b);
}

/* The regressions as `run --baseline` lists them: one line per regression with the variant, what changed,
 * old -> new and the words of `compare` (rbs_compare_row_words), motion flips shown with both types. */
static void test_regression_lines(void **state)
{
    (void)state;
    rbs_results *a = make(12, 0), *b = make(12, 0);
    const double bif = b->methods[RBS_METHOD_VP].events[RBS_EV_BIFURCATION].value;
    a->methods[RBS_METHOD_VP].events[RBS_EV_BIFURCATION].value = bif + 23.85; /* beyond 10 rad/s */
    a->methods[RBS_METHOD_VP].events[RBS_EV_CRITICAL].value += 4.15;          /* within */
    a->methods[RBS_METHOD_TRAD].speeds[3].motion = RBS_MOTION_CHAOTIC;         /* 130 rad/s, was period-1 */
    rbs_compare c;
    rbs_error err;
    assert_int_equal(rbs_compare_results(a, b, 10, &c, &err), RBS_OK);
    assert_int_equal(c.n_regressions, 2);
    char *text = NULL;
    assert_int_equal(rbs_compare_regressions_text(&c, "pump-x", &text, &err), RBS_OK);
    char expect[400];
    snprintf(expect, sizeof expect,
             "pump-x: vp bifurcation_speed [rad/s]: %.1f -> %.1f (+23.9): moved more than 10 rad/s\n"
             "pump-x: traditional motion at 130.0 rad/s: period-1 -> chaotic: motion type changed\n",
             bif, bif + 23.85);
    assert_string_equal(text, expect);
    free(text);
    /* the same words in compare's table */
    char *table = NULL, words[96];
    assert_int_equal(rbs_compare_format(&c, "cur", "base", &table, &err), RBS_OK);
    assert_non_null(strstr(table, rbs_compare_row_words(&c, &c.rows[RBS_EV_BIFURCATION], words, sizeof words)));
    assert_string_equal(words, "moved more than 10 rad/s");
    assert_string_equal(rbs_compare_row_words(&c, &c.rows[RBS_EV_CRITICAL], words, sizeof words), "within max shift");
    assert_non_null(strstr(table, "within max shift"));
    free(table);
    rbs_compare_release(&c);
    /* clean: an empty list */
    assert_int_equal(rbs_compare_results(b, b, 10, &c, &err), RBS_OK);
    assert_int_equal(rbs_compare_regressions_text(&c, NULL, &text, &err), RBS_OK);
    assert_string_equal(text, "");
    free(text);
    rbs_compare_release(&c);
    rbs_results_free(a);
    rbs_results_free(b);
}

TEST_MAIN(
          cmocka_unit_test(test_identical_is_clean),   cmocka_unit_test(test_shift_threshold),
          cmocka_unit_test(test_appear_disappear),     cmocka_unit_test(test_motion_change_at_common_speed),
          cmocka_unit_test(test_method_gone_and_new),  cmocka_unit_test(test_recorded_settings),  cmocka_unit_test(test_hash_change_shown_not_flagged),
          cmocka_unit_test(test_files),
          cmocka_unit_test(test_verdict_regressions),   cmocka_unit_test(test_regression_lines))
