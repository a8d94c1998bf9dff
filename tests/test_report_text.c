/* test_report_text.c — the generated words of the report (rbs/report_text.h), issue 23: "why the methods
 * differ", one sentence per result (critical speed, located loss of synchronous stability, oil-whirl onset, δ at
 * MCS, seal amplitude), from two synthetic comparisons that differ in known ways (each driver going the way that
 * explains the result, then against it) and from one where they agree (no "differ" at all); and gathered from
 * the committed results fixture (values read back from its events and criteria). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/model.h"
#include "rbs/report_text.h"
#include "rbs/results.h"

#include "testresults.h"

enum { V = RBS_METHOD_VP, T = RBS_METHOD_TRAD };

static void set(rbs_report_why_item *it, double v, double t, double at, double Kv, double Kt, double kv, double kt,
                double Cv, double Ct)
{
    it->value[V] = v;
    it->value[T] = t;
    it->at = at;
    it->K[V] = Kv;
    it->K[T] = Kt;
    it->k[V] = kv;
    it->k[T] = kt;
    it->C[V] = Cv;
    it->C[T] = Ct;
    it->wfr[V] = kv / (Cv * at);
    it->wfr[T] = kt / (Ct * at);
}

/* the sentence of one result: from its name to the next result's name (or the end) */
static const char *sentence(const char *all, const char *name, char *buf, size_t n)
{
    static const char *const NAMES[] = {"First critical speed:", "Located loss of synchronous stability:",
                                        "Oil-whirl onset:", "Smallest log decrement at MCS:", "Largest seal amplitude"};
    const char *a = strstr(all, name);
    if (!a)
        return NULL;
    const char *e = a + strlen(all + (a - all));
    for (size_t q = 0; q < sizeof NAMES / sizeof NAMES[0]; q++) {
        const char *b = strstr(a + 1, NAMES[q]);
        if (b && b < e)
            e = b;
    }
    size_t len = (size_t)(e - a) < n - 1 ? (size_t)(e - a) : n - 1;
    memcpy(buf, a, len);
    buf[len] = '\0';
    return buf;
}

/* Known differences, each driver going the explaining way: the VP critical speed 12.7 rad/s higher with K 8 %
 * higher; the loss of stability 31 rad/s later with a lower whirl-frequency ratio; oil whirl with VP only; δ at
 * MCS higher with a lower ratio; the seal amplitude 9 % larger with less damping. Then the same differences
 * with every driver turned against them: "does not explain". */
static void test_why_differ(void **state)
{
    (void)state;
    rbs_report_why w;
    memset(&w, 0, sizeof w);
    w.both = 1;
    w.step = 10.0;
    set(&w.item[RBS_WHY_CRITICAL], 348.7, 336.0, 336.0, 5.83e6, 5.4e6, 4.1e5, 4.3e5, 3.2e3, 3.2e3);
    set(&w.item[RBS_WHY_LOSS], 746.2, 715.3, 715.3, 6.1e6, 6.2e6, 7.32e5, 7.74e5, 3.21e3, 3.21e3);
    set(&w.item[RBS_WHY_WHIRL], 1351.7, NAN, 1351.7, 7.7e6, 7.9e6, 1.05e6, 1.09e6, 2.4e3, 2.4e3);
    set(&w.item[RBS_WHY_LD_MCS], 0.2783, 0.1631, 628.3, 6.0e6, 6.1e6, 6.62e5, 7.23e5, 3.41e3, 3.42e3);
    set(&w.item[RBS_WHY_AMPLITUDE], 0.0905, 0.0830, 336.0, 5.8e6, 5.4e6, 4.1e5, 4.3e5, 2.9e3, 3.2e3);
    char out[8192], s[2048];
    int na = -1;
    int nd = rbs_report_text_why_sentences(&w, 0, out, sizeof out, &na);
    print_message("%s\n", out);
    assert_int_equal(nd, 5);
    assert_int_equal(na, 0);
    assert_non_null(sentence(out, "First critical speed:", s, sizeof s));
    assert_non_null(strstr(s, "VP 349, traditional 336 rad/s (+3.8 %)"));
    assert_non_null(strstr(s, "direct stiffness K at 336 rad/s is 5830 kN/m with VP against 5400"));
    assert_non_null(strstr(s, "a stiffer seal that raises"));
    assert_non_null(sentence(out, "Located loss of synchronous stability:", s, sizeof s));
    assert_non_null(strstr(s, "the methods differ"));
    assert_non_null(strstr(s, "so it comes later"));
    assert_non_null(strstr(s, "0.319 with VP against 0.337"));
    assert_non_null(sentence(out, "Oil-whirl onset:", s, sizeof s));
    assert_non_null(strstr(s, "VP 1352 rad/s, the traditional model none in its sweep"));
    /* VP alone reaches it (earlier), with the lower ratio: the swirl does not explain that */
    assert_non_null(strstr(s, "that alone would bring it later with VP, so the seal's swirl does not explain"));
    assert_non_null(sentence(out, "Smallest log decrement at MCS:", s, sizeof s));
    assert_non_null(strstr(s, "VP 0.278, traditional 0.163"));
    assert_non_null(strstr(s, "so the higher log decrement"));
    assert_non_null(sentence(out, "Largest seal amplitude", s, sizeof s));
    assert_non_null(strstr(s, "less damping, so the larger orbit"));
    assert_non_null(strstr(s, "(−9.4 %)"));
    assert_null(strstr(out, "agree"));
    /* every driver against its result: the critical speed higher with a softer seal, the loss later with a higher
       ratio, δ higher with a higher ratio, the amplitude larger with more damping */
    set(&w.item[RBS_WHY_CRITICAL], 348.7, 336.0, 336.0, 5.1e6, 5.4e6, 4.1e5, 4.3e5, 3.2e3, 3.2e3);
    set(&w.item[RBS_WHY_LOSS], 746.2, 715.3, 715.3, 6.1e6, 6.2e6, 8.32e5, 7.74e5, 3.21e3, 3.21e3);
    set(&w.item[RBS_WHY_LD_MCS], 0.2783, 0.1631, 628.3, 6.0e6, 6.1e6, 7.62e5, 7.23e5, 3.41e3, 3.42e3);
    set(&w.item[RBS_WHY_AMPLITUDE], 0.0905, 0.0830, 336.0, 5.8e6, 5.4e6, 4.1e5, 4.3e5, 3.5e3, 3.2e3);
    nd = rbs_report_text_why_sentences(&w, 0, out, sizeof out, &na);
    print_message("%s\n", out);
    assert_int_equal(nd, 5);
    static const char *const AGAINST[4] = {"First critical speed:", "Located loss of synchronous stability:",
                                           "Smallest log decrement at MCS:", "Largest seal amplitude"};
    for (int q = 0; q < 4; q++) {
        assert_non_null(sentence(out, AGAINST[q], s, sizeof s));
        assert_non_null(strstr(s, "does not explain the difference"));
        assert_null(strstr(s, "so it comes later"));
        assert_null(strstr(s, "so the higher"));
        assert_null(strstr(s, "so the larger"));
        assert_null(strstr(s, "raises the rotor"));
    }
    /* one method only: nothing compared */
    w.both = 0;
    assert_int_equal(rbs_report_text_why_sentences(&w, 0, out, sizeof out, &na), 0);
    assert_string_equal(out, "");
    /* a short buffer: whole sentences only, NUL-terminated */
    w.both = 1;
    char small[200];
    nd = rbs_report_text_why_sentences(&w, 0, small, sizeof small, &na);
    assert_true(strlen(small) < sizeof small);
    assert_true(nd <= 1);
}

/* Two comparisons that agree: events within half a speed step (or found by neither), δ within 0.005, the
 * amplitude within 2 %: every sentence says they agree, none says "differ"; with skip_agreeing_events only δ and
 * the amplitude are written. */
static void test_why_agree(void **state)
{
    (void)state;
    rbs_report_why w;
    memset(&w, 0, sizeof w);
    w.both = 1;
    w.step = 10.0;
    set(&w.item[RBS_WHY_CRITICAL], 333.2, 336.0, 333.2, 5.83e6, 5.4e6, 4.1e5, 4.3e5, 3.2e3, 3.2e3);
    set(&w.item[RBS_WHY_LOSS], 716.1, 715.3, 715.3, 6.1e6, 6.2e6, 7.32e5, 7.74e5, 3.21e3, 3.21e3);
    set(&w.item[RBS_WHY_WHIRL], NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN);
    set(&w.item[RBS_WHY_LD_MCS], 0.1652, 0.1631, 628.3, 6.0e6, 6.1e6, 6.62e5, 7.23e5, 3.41e3, 3.42e3);
    set(&w.item[RBS_WHY_AMPLITUDE], 0.0838, 0.0830, 336.0, 5.8e6, 5.4e6, 4.1e5, 4.3e5, 2.9e3, 3.2e3);
    char out[8192];
    int na = -1;
    const int nd = rbs_report_text_why_sentences(&w, 0, out, sizeof out, &na);
    print_message("%s\n", out);
    assert_int_equal(nd, 0);
    assert_int_equal(na, 5);
    assert_null(strstr(out, "differ"));
    assert_non_null(strstr(out, "Oil-whirl onset: the methods agree, neither finds one in its sweep."));
    assert_non_null(strstr(out, "Smallest log decrement at MCS: the methods agree (VP 0.165, traditional 0.163)."));
    assert_int_equal(rbs_report_text_why_sentences(&w, 1, out, sizeof out, &na), 0);
    assert_int_equal(na, 2);
    assert_null(strstr(out, "First critical speed"));
    assert_null(strstr(out, "differ"));
}

/* Gathered from the committed fixture: each item's values are the fixture's own events and criteria, the
 * coefficients those of the nearest swept speed to the item's speed, the same speed for both methods. */
static void test_why_gather(void **state)
{
    (void)state;
    rbs_results *r = test_read_results(TEST_RESULTS_SMALL);
    assert_non_null(r);
    rbs_report_why w;
    rbs_report_text_why_gather(r, &w);
    assert_int_equal(w.both, r->methods[V].present && r->methods[T].present);
    for (int m = 0; m < 2; m++) {
        const rbs_method_result *mr = &r->methods[m];
        if (!mr->present)
            continue;
        const double crit = mr->events[RBS_EV_CRITICAL].value;
        assert_true(isnan(crit) ? isnan(w.item[RBS_WHY_CRITICAL].value[m]) : w.item[RBS_WHY_CRITICAL].value[m] == crit);
        const double wh = mr->events[RBS_EV_OIL_WHIRL].value;
        assert_true(isnan(wh) ? isnan(w.item[RBS_WHY_WHIRL].value[m]) : w.item[RBS_WHY_WHIRL].value[m] == wh);
    }
    const rbs_report_why_item *it = &w.item[RBS_WHY_CRITICAL];
    if (isfinite(it->at))
        assert_true(it->at == fmin(it->value[0], it->value[1]) || !isfinite(it->value[0]) || !isfinite(it->value[1]));
    char out[8192];
    int na = 0;
    const int nd = rbs_report_text_why_sentences(&w, 0, out, sizeof out, &na);
    print_message("fixture: %d differ, %d agree: %s\n", nd, na, out);
    assert_true(!w.both || nd + na > 0);
    rbs_results_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_why_differ), cmocka_unit_test(test_why_agree),
                                       cmocka_unit_test(test_why_gather)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
