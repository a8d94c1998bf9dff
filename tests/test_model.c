/* test_model.c — fitting the VP surfaces from a samples table (model.c): messages name what failed and the
 * rows by their file lines — two samples too close (an ill-conditioned RBF system), a sample without which
 * the others lie on one line (the leave-one-out check), all samples on one line (the fit itself). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rbs/model.h"
#include "rbs/samples.h"
#include "testutil.h"

#define HDR "eps,rpm,v_z,z,tau\n"
#define GRID                                                                                                     \
    "0,900,5.4315,0.0783,0.4238\n0.1,900,5.4326,0.0778,0.4185\n0.3,900,5.4412,0.0738,0.4061\n"                  \
    "0,4300,5.2385,0.0612,0.4317\n0.1,4300,5.2419,0.0607,0.4271\n0.3,4300,5.2531,0.0588,0.4119\n"                  \
    "0.5,7700,5.0477,-0.0984,0.3225\n"

static int fit(const char *text, rbs_error *err)
{
    rbs_samples s;
    rbs_error_clear(err);
    int st = rbs_samples_parse(&s, text, strlen(text), "cfd/run-2385.csv", err);
    if (st != RBS_OK)
        fail_msg("table refused by the reader: %s", err->msg);
    rbs_model m;
    rbs_model_default(&m);
    rbs_error_clear(err);
    st = rbs_model_fit_surfaces(&m, &s, err);
    if (st == RBS_OK)
        assert_true(m.vp[0] && m.vp[1] && m.vp[2] && isfinite(m.loo_rms[0]));
    else
        assert_true(!m.vp[0] && !m.vp[1] && !m.vp[2]);
    rbs_model_release(&m);
    rbs_samples_release(&s);
    return st;
}

static void test_good_table(void **st)
{
    (void)st;
    rbs_error err;
    if (fit("# c\n" HDR GRID, &err) != RBS_OK)
        fail_msg("good table: %s", err.msg);
}

/* two samples 1e-8 apart in eps (the case: v_z = -1.36e7 m/s between them): refused, naming lines */
static void test_close_samples(void **st)
{
    (void)st;
    rbs_error err;
    const char *t = "# c\n" HDR GRID "\n0.30000001,900,5.4500,0.0738,0.4061\n";
    assert_int_equal(fit(t, &err), RBS_EINVAL);
    if (!strstr(err.msg, "line 5") || !strstr(err.msg, "line 11") || !strstr(err.msg, "ill-conditioned"))
        fail_msg("close samples: %s", err.msg);
    assert_null(strstr(err.msg, "one line"));
    /* 2e-3 apart (above the 1e-3 limit) is fine */
    const char *ok = "# c\n" HDR GRID "\n0.3018,900,5.4500,0.0738,0.4061\n";
    if (fit(ok, &err) != RBS_OK)
        fail_msg("samples 2e-3 of the box apart refused: %s", err.msg);
}

/* six samples on one line plus one off it: the fit works, the leave-one-out check cannot do without the
 * seventh — the message says that, names its line, and does not claim all points lie on one line */
static void test_loo_line(void **st)
{
    (void)st;
    rbs_error err;
    const char *t = HDR "0,900,5.40,0.07,0.40\n0.1,900,5.41,0.07,0.40\n0.2,900,5.42,0.07,0.40\n"
                        "# the one off the line\n0.5,4300,5.2,0.06,0.41\n"
                        "0.3,900,5.43,0.07,0.40\n0.4,900,5.44,0.07,0.40\n0.5,900,5.45,0.07,0.40\n";
    assert_int_equal(fit(t, &err), RBS_EINVAL);
    if (!strstr(err.msg, "leave-one-out") || !strstr(err.msg, "line 6") || !strstr(err.msg, "eps 0.5, rpm 4300"))
        fail_msg("leave-one-out failure: %s", err.msg);
    assert_non_null(strstr(err.msg, "VP surface v_z"));
    /* all on one line: the fit itself is singular (status ENUMERIC, mapped to an input error by the reader) */
    const char *line = HDR "0,900,5.40,0.07,0.40\n0.1,900,5.41,0.07,0.40\n0.2,900,5.42,0.07,0.40\n"
                           "0.3,900,5.43,0.07,0.40\n0.4,900,5.44,0.07,0.40\n0.5,900,5.45,0.07,0.40\n";
    assert_int_equal(fit(line, &err), RBS_ENUMERIC);
    assert_non_null(strstr(err.msg, "singular"));
    assert_null(strstr(err.msg, "leave-one-out"));
}

/* a table built in memory has no line numbers: rows are named by their index */
static void test_rows_without_lines(void **st)
{
    (void)st;
    rbs_samples s;
    assert_int_equal(rbs_samples_alloc(&s, 7, NULL), RBS_OK);
    const double e[7] = {0, 0.1, 0.3, 0, 0.1, 0.3, 0.3 + 1e-9}, r[7] = {900, 900, 900, 4300, 4300, 4300, 4300};
    for (int i = 0; i < 7; i++) {
        s.eps[i] = e[i], s.rpm[i] = r[i], s.v_z[i] = 5.2 + 0.01 * i, s.z[i] = 0.06, s.tau[i] = 0.41;
        s.line[i] = 0;
    }
    rbs_model m;
    rbs_model_default(&m);
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_model_fit_surfaces(&m, &s, &err), RBS_EINVAL);
    if (!strstr(err.msg, "row 6") || !strstr(err.msg, "row 7"))
        fail_msg("rows without lines: %s", err.msg);
    rbs_model_release(&m);
    rbs_samples_release(&s);
}

/* The seal-to-shaft stiffness ratio (rbs_model_seal_shaft_ratio): Childs' K0 of §3.1 at ε = 0 with the
 * traditional v_z, z (rbs_seal_base_compute, the formula itself) over k1 + k2; NAN where Childs' formula has
 * no value (1 + z <= 0); its reading (rbs_model_seal_shaft_class) at and around the thresholds 0.05 and 0.2. */
static void test_seal_shaft_ratio(void **st)
{
    (void)st;
    rbs_model m;
    rbs_model_default(&m);
    m.rotor.k1 = 0.4517e6;
    m.rotor.k2 = 0.3853e6;
    m.trad.v_z = 4.817;
    const double w = 713.9;
    rbs_seal_base b;
    assert_int_equal(rbs_seal_base_compute(&m.seal, w, m.trad.v_z, m.trad.z, &b, NULL), RBS_OK);
    const double q = rbs_model_seal_shaft_ratio(&m, w);
    assert_double_equal(q, b.K0 / (0.4517e6 + 0.3853e6), 1e-14 * q);
    assert_true(q > 0.0);
    m.trad.z = -1.0; /* 1 + z = 0: outside Childs' range */
    assert_true(isnan(rbs_model_seal_shaft_ratio(&m, w)));
    assert_int_equal(rbs_model_seal_shaft_class(NAN), RBS_SEAL_UNKNOWN);
    assert_int_equal(rbs_model_seal_shaft_class(INFINITY), RBS_SEAL_UNKNOWN);
    assert_int_equal(rbs_model_seal_shaft_class(0.0), RBS_SEAL_WEAK);
    assert_int_equal(rbs_model_seal_shaft_class(0.0499), RBS_SEAL_WEAK);
    assert_int_equal(rbs_model_seal_shaft_class(0.05), RBS_SEAL_SECOND_ORDER);
    assert_int_equal(rbs_model_seal_shaft_class(0.1999), RBS_SEAL_SECOND_ORDER);
    assert_int_equal(rbs_model_seal_shaft_class(0.2), RBS_SEAL_FIRST_ORDER);
    assert_int_equal(rbs_model_seal_shaft_class(3.17), RBS_SEAL_FIRST_ORDER);
}

TEST_MAIN(
          cmocka_unit_test(test_good_table),
          cmocka_unit_test(test_close_samples),
          cmocka_unit_test(test_loo_line),
          cmocka_unit_test(test_rows_without_lines),
          cmocka_unit_test(test_seal_shaft_ratio))
