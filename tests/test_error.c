/* test_error.c — the error context (src/core/error.c): set records status and message and returns the
 * status (with a NULL context too), the first error wins until clear, prefix prepends and returns the status it is given (with a NULL context
 * too), clear resets, a message longer than the buffer is cut with its terminator kept, every status has its
 * own name; the parse helpers (numbers, speeds, command-line values) return RBS_OK or a status. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "testutil.h"

#include "rbs/cli.h"
#include "rbs/error.h"
#include "rbs/integrator.h"
#include "rbs/number.h"
#include "rbs/variant.h"

static void test_set_prefix_clear(void **st)
{
    (void)st;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(err.status, RBS_OK);
    assert_string_equal(err.msg, "");
    assert_int_equal(rbs_error_set(&err, RBS_EPARSE, "line %d: %.3f", 17, 2.385), RBS_EPARSE);
    assert_string_equal(err.msg, "line 17: 2.385");
    assert_int_equal(rbs_error_prefix(&err, RBS_EPARSE, "%s", "pump.ini"), RBS_EPARSE);
    assert_string_equal(err.msg, "pump.ini: line 17: 2.385");
    /* the status given is the one returned, with a NULL context too (it used to turn into RBS_EINVAL) */
    assert_int_equal(rbs_error_prefix(NULL, RBS_ENUMERIC, "orbit at %g", 2.385), RBS_ENUMERIC);
    assert_int_equal(rbs_error_prefix(NULL, RBS_EIO, "%s", "samples.csv"), RBS_EIO);
    assert_int_equal(rbs_error_prefix(NULL, RBS_OK, "nothing"), RBS_OK);
    assert_int_equal(rbs_error_set(NULL, RBS_INTEG_DOMAIN, "ignored"), RBS_INTEG_DOMAIN);
    rbs_error_clear(NULL);
    char big[3 * RBS_ERRMSG_LEN];
    memset(big, 'q', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    rbs_error_clear(&err);
    rbs_error_set(&err, RBS_EINVAL, "%s", big);
    assert_int_equal(strlen(err.msg), RBS_ERRMSG_LEN - 1);
    rbs_error_prefix(&err, RBS_EINVAL, "p");
    assert_int_equal(strlen(err.msg), RBS_ERRMSG_LEN - 1);
    assert_true(strncmp(err.msg, "p: qq", 5) == 0);
}

/* First error wins (issue 19, as the canvas keeps its first failure): a second set leaves the first status and
 * message and returns its own status; prefix adds to the first message; only clear lets a new one in. */
static void test_first_error_wins(void **st)
{
    (void)st;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(err.status, RBS_OK);
    assert_string_equal(err.msg, "");
    assert_int_equal(rbs_error_set(&err, RBS_ENUMERIC, "Newton stopped at residual %.3f", 2.385), RBS_ENUMERIC);
    assert_int_equal(rbs_error_set(&err, RBS_EINVAL, "a later, more general failure at %g", 23.85), RBS_EINVAL);
    assert_int_equal(err.status, RBS_ENUMERIC);
    assert_string_equal(err.msg, "Newton stopped at residual 2.385");
    assert_int_equal(rbs_error_prefix(&err, RBS_ENUMERIC, "orbit at %.2f rad/s", 238.5), RBS_ENUMERIC);
    assert_string_equal(err.msg, "orbit at 238.50 rad/s: Newton stopped at residual 2.385");
    assert_int_equal(rbs_error_set(&err, RBS_EIO, "%s", "still kept"), RBS_EIO);
    assert_int_equal(err.status, RBS_ENUMERIC);
    assert_string_equal(err.msg, "orbit at 238.50 rad/s: Newton stopped at residual 2.385");
    /* the copy of a held message into itself changes nothing either */
    assert_int_equal(rbs_error_set(&err, RBS_EIO, "%s", err.msg), RBS_EIO);
    assert_string_equal(err.msg, "orbit at 238.50 rad/s: Newton stopped at residual 2.385");
    rbs_error_clear(&err);
    assert_int_equal(rbs_error_set(&err, RBS_EPARSE, "line %d", 2385), RBS_EPARSE);
    assert_int_equal(err.status, RBS_EPARSE);
    assert_string_equal(err.msg, "line 2385");
    /* a message set with status RBS_OK holds no failure: the next set replaces it */
    rbs_error_clear(&err);
    rbs_error_set(&err, RBS_OK, "note %d", 1);
    rbs_error_set(&err, RBS_EINVAL, "failure %d", 2);
    assert_int_equal(err.status, RBS_EINVAL);
    assert_string_equal(err.msg, "failure 2");
}

static void test_status_names(void **st)
{
    (void)st;
    const int all[] = {RBS_OK,      RBS_EINVAL, RBS_ENOMEM, RBS_EIO,  RBS_EPARSE,      RBS_ENUMERIC,
                       RBS_ELIB,    RBS_EINTR,  RBS_EWRITE, RBS_EBUSY, RBS_INTEG_DOMAIN};
    const size_t n = sizeof all / sizeof all[0];
    for (size_t i = 0; i < n; i++) {
        const char *a = rbs_status_name(all[i]);
        assert_string_not_equal(a, "unknown error");
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(a, rbs_status_name(all[j])); /* one name per status, one value each */
    }
    assert_string_equal(rbs_status_name(RBS_INTEG_DOMAIN), "state outside the model's domain");
    assert_string_equal(rbs_status_name(-3), "unknown error");
    assert_string_equal(rbs_status_name(RBS_INTEG_DOMAIN + 1), "unknown error");
}

/* One return polarity for the parse helpers: RBS_OK (0) on success, a nonzero status otherwise (the command
 * line's and the speed reader's returned 1 on success before). */
static void test_parse_polarity(void **st)
{
    (void)st;
    double d = 0.0;
    unsigned u = 0;
    assert_int_equal(RBS_NUMBER_OK, RBS_OK);
    assert_int_equal(rbs_number_parse(" 2.385 ", &d), RBS_OK);
    assert_true(d == 2.385);
    assert_int_not_equal(rbs_number_parse("0x1p3", &d), RBS_OK);
    assert_int_equal(rbs_variant_parse_speed("2385 rpm", &d), RBS_OK);
    assert_double_equal(d, 2385.0 * 2.0 * 3.141592653589793 / 60.0, 1e-12);
    assert_int_equal(rbs_variant_parse_speed("fast", &d), RBS_EPARSE);
    assert_int_equal(rbs_variant_parse_speed("2385 furlong", &d), RBS_EINVAL);
    assert_int_equal(rbs_cli_double("--x", "2.385", &d), RBS_OK);
    assert_int_equal(rbs_cli_double("--x", "2.385q", &d), RBS_EINVAL);
    assert_int_equal(rbs_cli_speed("--speed", "238.5 rad/s", &d), RBS_OK);
    assert_true(d == 238.5);
    assert_int_equal(rbs_cli_speed("--speed", "238.5 rps", &d), RBS_EINVAL);
    assert_int_equal(rbs_cli_uint("--n", "2385", &u), RBS_OK);
    assert_int_equal(u, 2385);
    assert_int_equal(rbs_cli_uint("--n", "-3", &u), RBS_EINVAL);
    assert_int_equal(rbs_cli_threads("7", &u), RBS_OK);
    assert_int_equal(u, 7);
    assert_int_equal(rbs_cli_threads("0", &u), RBS_EINVAL);
}

/* The command line's list of methods comes from the registry, in report order, and is cut with its terminator. */
static void test_cli_method_names(void **st)
{
    (void)st;
    char b[64];
    assert_string_equal(rbs_cli_method_names(b, sizeof b, "|"), "vp|traditional");
    assert_string_equal(rbs_cli_method_names(b, sizeof b, ", "), "vp, traditional");
    assert_string_equal(rbs_cli_method_names(b, 6, ", "), "vp, t");
    assert_string_equal(rbs_cli_method_names(b, 1, "|"), "");
}

TEST_MAIN(cmocka_unit_test(test_set_prefix_clear), cmocka_unit_test(test_first_error_wins),
          cmocka_unit_test(test_cli_method_names), cmocka_unit_test(test_status_names),
          cmocka_unit_test(test_parse_polarity))
