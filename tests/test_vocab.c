/* test_vocab.c — the vocabulary of the results (src/core/vocab.c): every name of every table parses back to
 * its value, out-of-range values and unknown names are refused, the helpers by kind and by value are the same
 * tables, the joined list is truncated and terminated. Includes rbs/vocab.h and (testutil.h) rbs/error.h only:
 * it compiles only while that header stays free of physics and of the results data model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "rbs/integrator.h"
#include "rbs/vocab.h"
#include "testutil.h"

static void check_names(int kind, int n, const char *const *want)
{
    for (int i = 0; i < n; i++) {
        assert_string_equal(rbs_names_name(kind, i), want[i]);
        assert_int_equal(rbs_names_parse(kind, want[i]), i);
    }
    assert_string_equal(rbs_names_name(kind, n), "unknown");
    assert_string_equal(rbs_names_name(kind, -1), "unknown");
    assert_int_equal(rbs_names_parse(kind, "Period-1"), -1);
    assert_int_equal(rbs_names_parse(kind, NULL), -1);
}

static void test_names(void **state)
{
    (void)state;
    static const char *const motion[] = {"period-1", "period-n", "quasi-periodic", "chaotic", "contact", "diverged",
                                                 "transient"};
    static const char *const outcome[] = {"ok", "contact", "diverged", "stiff"};
    static const char *const event[] = {"critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold"};
    static const char *const mode[] = {"continuation", "independent", "coastdown"};
    static const char *const method[] = {"traditional", "vp"};
    check_names(RBS_NAMES_MOTION, RBS_MOTION_TRANSIENT + 1, motion);
    check_names(RBS_NAMES_OUTCOME, RBS_OUTCOME_STIFF + 1, outcome);
    check_names(RBS_NAMES_EVENT, RBS_NEVENTS, event);
    check_names(RBS_NAMES_MODE, 3, mode);
    check_names(RBS_NAMES_METHOD, RBS_NMETHODS, method);
    /* the public helpers are the same tables */
    assert_string_equal(rbs_motion_name(RBS_MOTION_CHAOTIC), "chaotic");
    assert_int_equal(rbs_outcome_parse("contact"), RBS_OUTCOME_CONTACT);
    assert_string_equal(rbs_event_key(RBS_EV_STABILITY), "stability_threshold");
    assert_string_equal(rbs_mode_name(RBS_MODE_COASTDOWN), "coastdown");
    assert_int_equal(rbs_mode_parse("independent"), RBS_MODE_INDEPENDENT);
    assert_string_equal(rbs_method_name(RBS_METHOD_VP), "vp");
    assert_int_equal(rbs_method_parse("traditional"), RBS_METHOD_TRAD);
    assert_int_equal(rbs_method_parse("both"), -1);
    assert_string_equal(rbs_names_name(99, 0), "unknown");
    char buf[64];
    assert_string_equal(rbs_names_join(RBS_NAMES_MODE, buf, sizeof buf), "continuation, independent, coastdown");
    assert_string_equal(rbs_names_join(RBS_NAMES_OUTCOME, buf, 8), "ok, con"); /* truncated, terminated */
    assert_string_equal(rbs_names_join(99, buf, sizeof buf), "");
}

static void test_floquet_names(void **state)
{
    (void)state;
    static const char *const bif[] = {"none", "neimark-sacker", "period-doubling", "fold"};
    static const char *const crit[] = {"undetermined", "supercritical", "subcritical"};
    static const char *const hyst[] = {"not determined", "none", "bracket", "located"};
    check_names(RBS_NAMES_BIF, RBS_BIF_FOLD + 1, bif);
    check_names(RBS_NAMES_CRIT, RBS_CRIT_SUBCRITICAL + 1, crit);
    check_names(RBS_NAMES_HYST, RBS_HYST_LOCATED + 1, hyst);
    assert_string_equal(rbs_event_key(RBS_EV_SYNC_LOSS), "synchronous_stability_loss");
    assert_string_equal(rbs_outcome_name(RBS_OUTCOME_STIFF), "stiff");
    assert_int_equal(rbs_motion_parse("quasi-periodic"), RBS_MOTION_QUASI);
}

/* The stiff stretches' methods (issue 24): the names of results.json's sweep.stiff_method, the cache key and
 * --stiff-method, indexed by rbs/integrator.h's enum */
static void test_stiff_names(void **state)
{
    (void)state;
    static const char *const stiff[] = {"rodas", "radau"};
    check_names(RBS_NAMES_STIFF, RBS_STIFF_RADAU + 1, stiff);
    assert_int_equal(rbs_names_parse(RBS_NAMES_STIFF, "radau"), RBS_STIFF_RADAU);
    assert_int_equal(rbs_names_parse(RBS_NAMES_STIFF, "rodas"), RBS_STIFF_RODAS);
    assert_int_equal(rbs_names_parse(RBS_NAMES_STIFF, "ros3p"), -1);
    char b[64];
    assert_string_equal(rbs_names_join(RBS_NAMES_STIFF, b, sizeof b), "rodas, radau");
}

TEST_MAIN(
          cmocka_unit_test(test_names),
          cmocka_unit_test(test_floquet_names),
          cmocka_unit_test(test_stiff_names))
