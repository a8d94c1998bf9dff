/* test_warnings.c — the warnings read off a run's results (rbs/warnings.h), on the committed fixture:
 * stand-in samples, clamping, contact, divergence and period-1 speeds whose Poincaré points still spread,
 * a clean run without warnings, the threshold of the spread, long speed lists and a buffer too small. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/model.h"
#include "rbs/results.h"
#include "rbs/sim.h"
#include "rbs/warnings.h"

#define FIXTURE "tests/data/results-small.json"

static rbs_results *fixture(void)
{
    rbs_results *r = NULL;
    rbs_error err;
    if (rbs_results_read(&r, FIXTURE, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    return r;
}

/* The fixture made clean: no stand-in, no clamping, no contact, every Poincaré point the first one. */
static void make_clean(rbs_results *r)
{
    r->samples_stand_in = 0;
    for (int m = 0; m < 2; m++)
        for (size_t i = 0; i < r->methods[m].n_speeds; i++) {
            rbs_speed_result *s = &r->methods[m].speeds[i];
            s->clamped_share = 0;
            s->outcome = RBS_OUTCOME_OK;
            for (size_t p = 1; p < s->n_poincare; p++)
                memcpy(s->poincare + p * RBS_NPC, s->poincare, RBS_NPC * sizeof(double));
        }
}

/* The first period-1 speed of the method with at least 2 Poincaré points (fails the test if none). */
static rbs_speed_result *period1(rbs_results *r, int method)
{
    for (size_t i = 0; i < r->methods[method].n_speeds; i++) {
        rbs_speed_result *s = &r->methods[method].speeds[i];
        if (s->motion == RBS_MOTION_PERIOD1 && s->n_poincare >= 2)
            return s;
    }
    fail_msg("no period-1 speed in the fixture");
    return NULL;
}

static void test_warnings_kinds(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    char buf[8192];
    size_t n = rbs_warnings_list(r, buf, sizeof buf);
    assert_true(n >= 1);
    assert_non_null(strstr(buf, "stand-in, not CFD"));
    /* a clean run: no stand-in, no clamping, settled period-1 speeds, no contact */
    r->samples_stand_in = 0;
    for (int m = 0; m < 2; m++)
        for (size_t i = 0; i < r->methods[m].n_speeds; i++) {
            rbs_speed_result *s = &r->methods[m].speeds[i];
            s->clamped_share = 0;
            s->outcome = RBS_OUTCOME_OK;
            for (size_t p = 1; p < s->n_poincare; p++)
                memcpy(s->poincare + p * 8, s->poincare, 8 * sizeof(double));
        }
    n = rbs_warnings_list(r, buf, sizeof buf);
    assert_int_equal(n, 0);
    assert_string_equal(buf, "");
    r->methods[RBS_METHOD_TRAD].speeds[2].outcome = RBS_OUTCOME_CONTACT;
    r->methods[RBS_METHOD_VP].speeds[1].outcome = RBS_OUTCOME_DIVERGED;
    r->methods[RBS_METHOD_VP].speeds[0].clamped_share = 0.5;
    n = rbs_warnings_list(r, buf, sizeof buf);
    assert_int_equal(n, 3);
    assert_non_null(strstr(buf, "traditional: contact"));
    assert_non_null(strstr(buf, "VP: the integration diverged"));
    assert_non_null(strstr(buf, "clamped at 1 speed (largest share of integration time 50.0 %"));
    rbs_results_free(r);
}

static void test_warnings_unsettled(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    make_clean(r);
    char buf[8192];
    rbs_speed_result *s = period1(r, RBS_METHOD_VP);
    /* a spread of the disk's y1 above 1e-6 C is flagged with its size; x2, y2 (journal) are not read */
    s->poincare[RBS_NPC + 1] += 2.385e-5;
    s->poincare[RBS_NPC + 3] += 0.25;
    size_t n = rbs_warnings_list(r, buf, sizeof buf);
    assert_int_equal(n, 1);
    assert_non_null(strstr(buf, "VP: 1 period-1 speed whose kept Poincaré points still spread by up to 2.4e-05 C"));
    char sp[64];
    snprintf(sp, sizeof sp, ": %g rad/s.", s->speed);
    assert_non_null(strstr(buf, sp));
    /* below the threshold: nothing */
    s->poincare[RBS_NPC + 1] = s->poincare[1] + 0.7e-6;
    assert_int_equal(rbs_warnings_list(r, buf, sizeof buf), 0);
    /* a period-2 speed with spread points is not a period-1 speed that has not settled */
    s->poincare[RBS_NPC + 1] = s->poincare[1] + 0.5;
    s->motion = RBS_MOTION_PERIODN;
    assert_int_equal(rbs_warnings_list(r, buf, sizeof buf), 0);
    rbs_results_free(r);
}

static void test_warnings_long_list_and_truncation(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    make_clean(r);
    rbs_method_result *m = &r->methods[RBS_METHOD_TRAD];
    for (size_t i = 0; i < m->n_speeds; i++)
        m->speeds[i].outcome = RBS_OUTCOME_CONTACT;
    char buf[8192];
    size_t n = rbs_warnings_list(r, buf, sizeof buf);
    assert_int_equal(n, 1);
    char want[64];
    snprintf(want, sizeof want, "contact (a journal at ρ ≥ 1 or the disk at ε ≥ 1: outside the model) at %zu speed",
             m->n_speeds);
    assert_non_null(strstr(buf, want));
    if (m->n_speeds > 24) {
        snprintf(want, sizeof want, " … (%zu in all) rad/s", m->n_speeds);
        assert_non_null(strstr(buf, want));
    }
    /* a buffer too small for the line: counted, left out */
    char tiny[16];
    assert_int_equal(rbs_warnings_list(r, tiny, sizeof tiny), 1);
    assert_string_equal(tiny, "");
    /* no buffer: nothing counted */
    assert_int_equal(rbs_warnings_list(r, NULL, 0), 0);
    assert_int_equal(rbs_warnings_list(r, buf, 0), 0);
    rbs_results_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_warnings_kinds),
        cmocka_unit_test(test_warnings_unsettled),
        cmocka_unit_test(test_warnings_long_list_and_truncation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
