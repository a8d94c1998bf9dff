/* fuzz_results.c — libFuzzer harness: rbs_results_parse (the results.json reader, src/io/results.c) on
 * arbitrary bytes. An accepted file must survive the writer: dumps -> parse -> dumps gives the same bytes
 * (what the renderer and `compare` rely on), and comparing it with itself (src/io/compare.c) is clean. A
 * failed parse must set a status and a message naming the file. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/compare.h"
#include "rbs/results.h"

#include "fuzz_common.h"

/* tests/test_fuzz_regressions.c includes this file with RBS_FUZZ_ENTRY renamed to replay inputs */
#ifndef RBS_FUZZ_ENTRY
#define RBS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
int RBS_FUZZ_ENTRY(const uint8_t *data, size_t size);

int RBS_FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    rbs_results *r = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_results_parse(&r, (const char *)data, size, "fuzz.json", &err);
    if (st != RBS_OK) {
        REQUIRE(r == NULL && err.status == st, "a failed parse returns nothing and records its status");
        REQUIRE(!strncmp(err.msg, "fuzz.json", 9), "the message names the file");
        return 0;
    }
    char *a = NULL, *b = NULL;
    size_t la = 0, lb = 0;
    REQUIRE(rbs_results_dumps(r, 0, &a, &la, &err) == RBS_OK, "an accepted file can be written");
    rbs_results *r2 = NULL;
    REQUIRE(rbs_results_parse(&r2, a, la, "fuzz-rewritten.json", &err) == RBS_OK,
            "what the writer writes, the reader reads");
    REQUIRE(rbs_results_dumps(r2, 0, &b, &lb, &err) == RBS_OK && la == lb && !memcmp(a, b, la),
            "write -> read -> write is byte-identical");
    rbs_compare c;
    REQUIRE(rbs_compare_results(r, r2, 10.0, &c, &err) == RBS_OK, "results compare with themselves");
    REQUIRE(c.n_regressions == 0, "results compare clean with themselves");
    char *text = NULL;
    REQUIRE(rbs_compare_format(&c, "a", "b", &text, &err) == RBS_OK, "the comparison formats");
    free(text);
    rbs_compare_release(&c);
    free(a);
    free(b);
    rbs_results_free(r);
    rbs_results_free(r2);
    return 0;
}
