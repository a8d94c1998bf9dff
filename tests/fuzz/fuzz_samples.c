/* fuzz_samples.c — libFuzzer harness: rbs_samples_parse (the samples CSV reader, src/io/samples.c) on arbitrary
 * bytes. A successful parse must give at least RBS_RBF_MIN_POINTS rows inside the documented ranges with no
 * duplicate (eps, rpm); small accepted tables are also fitted (rbs_model_fit_surfaces), which must succeed or
 * fail with a message, never crash. A failed parse must set a status and a message naming the file. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/model.h"
#include "rbs/rbf.h"
#include "rbs/samples.h"

#include "fuzz_common.h"

/* tests/test_fuzz_regressions.c includes this file with RBS_FUZZ_ENTRY renamed to replay inputs */
#ifndef RBS_FUZZ_ENTRY
#define RBS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
int RBS_FUZZ_ENTRY(const uint8_t *data, size_t size);

int RBS_FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    rbs_samples s;
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_samples_parse(&s, (const char *)data, size, "fuzz.csv", &err);
    if (st != RBS_OK) {
        REQUIRE(err.status == st, "the error records its status");
        REQUIRE(!strncmp(err.msg, "fuzz.csv", 8), "the message names the file");
        REQUIRE(strncmp(err.msg, "fuzz.csv:0:", 11) != 0, "a line number is a line of the file");
        return 0;
    }
    REQUIRE(s.n >= RBS_RBF_MIN_POINTS, "an accepted table has enough rows");
    for (size_t i = 0; i < s.n; i++) {
        REQUIRE(s.eps[i] >= 0 && s.eps[i] < 1, "accepted 0 <= eps < 1");
        REQUIRE(s.rpm[i] > 0 && s.v_z[i] > 0, "accepted rpm > 0 and v_z > 0");
        REQUIRE(1.0 + s.z[i] > 0, "accepted 1 + z > 0");
        REQUIRE(s.tau[i] >= 0 && s.tau[i] <= 2, "accepted 0 <= tau <= 2");
        for (size_t j = 0; j < i; j++)
            REQUIRE(s.eps[i] != s.eps[j] || s.rpm[i] != s.rpm[j], "no duplicate (eps, rpm) accepted");
    }
    if (s.n <= 48) { /* the fit is O(n^3) per left-out point: keep the fuzzer fast */
        rbs_model m;
        rbs_model_default(&m);
        rbs_error_clear(&err);
        if (rbs_model_fit_surfaces(&m, &s, &err) != RBS_OK)
            REQUIRE(err.msg[0] != '\0', "a table the fit rejects gets a message");
        rbs_model_release(&m);
    }
    rbs_samples_release(&s);
    return 0;
}
