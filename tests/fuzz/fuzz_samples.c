/* fuzz_samples.c — libFuzzer harness: rbs_samples_parse (the samples CSV reader, src/io/samples.c) on arbitrary
 * bytes. A successful parse must give at least RBS_RBF_MIN_POINTS rows inside the documented ranges with no
 * duplicate (eps, rpm); small accepted tables are also fitted (rbs_model_fit_surfaces), which must succeed or
 * fail with a message, never crash. A failed parse must set a status and a message naming the file. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/model.h"
#include "rbs/rbf.h"
#include "rbs/samples.h"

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
        if (err.status != st || strncmp(err.msg, "fuzz.csv", 8) != 0)
            abort();
        return 0;
    }
    if (s.n < RBS_RBF_MIN_POINTS)
        abort();
    for (size_t i = 0; i < s.n; i++) {
        if (!(s.eps[i] >= 0 && s.eps[i] < 1 && s.rpm[i] > 0 && s.v_z[i] > 0 && 1.0 + s.z[i] > 0 && s.tau[i] >= 0 &&
              s.tau[i] <= 2))
            abort();
        for (size_t j = 0; j < i; j++)
            if (s.eps[i] == s.eps[j] && s.rpm[i] == s.rpm[j])
                abort();
    }
    if (s.n <= 48) {
        rbs_model m;
        rbs_model_default(&m);
        rbs_error e2;
        rbs_error_clear(&e2);
        if (rbs_model_fit_surfaces(&m, &s, &e2) != RBS_OK && !e2.msg[0])
            abort();
        rbs_model_release(&m);
    }
    rbs_samples_release(&s);
    return 0;
}
