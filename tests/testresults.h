/* testresults.h — a results.json fixture read for the unit tests (header only; include after <cmocka.h>). */
#ifndef RBS_TESTRESULTS_H
#define RBS_TESTRESULTS_H

#include "rbs/results.h"

/* the small results of tests/data (a short sweep of both methods, with its sidecar) */
#define TEST_RESULTS_SMALL "tests/data/results-small.json"

/* The results at path; the test fails with the reader's message when they do not read. Free with
 * rbs_results_free. */
static inline rbs_results *test_read_results(const char *path)
{
    rbs_results *r = NULL;
    rbs_error err;
    if (rbs_results_read(&r, path, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    return r;
}

#endif
