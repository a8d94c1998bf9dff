/* test_error.c — the error context (src/core/error.c): set records status and message and returns the
 * status (with a NULL context too), prefix prepends and returns the status it is given (with a NULL context
 * too), clear resets, a message longer than the buffer is cut with its terminator kept, every status has its
 * own name. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "testutil.h"

#include "rbs/error.h"
#include "rbs/integrator.h"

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
    rbs_error_set(&err, RBS_EINVAL, "%s", big);
    assert_int_equal(strlen(err.msg), RBS_ERRMSG_LEN - 1);
    rbs_error_prefix(&err, RBS_EINVAL, "p");
    assert_int_equal(strlen(err.msg), RBS_ERRMSG_LEN - 1);
    assert_true(strncmp(err.msg, "p: qq", 5) == 0);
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

TEST_MAIN(cmocka_unit_test(test_set_prefix_clear), cmocka_unit_test(test_status_names))
