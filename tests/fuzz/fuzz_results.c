/* fuzz_results.c — libFuzzer harness: rbs_results_parse (the results.json reader, src/io/results.c) on
 * arbitrary bytes. An accepted file must survive the writer: dumps -> parse -> dumps gives the same bytes
 * (what the renderer and `compare` rely on), the split form (results.json + results.bin sidecar, as
 * rbs_results_write stores it) reads back to the same record and re-splits to the same bytes, and comparing
 * it with itself (src/io/compare.c) is clean. A failed parse must set a status and a message naming the
 * file. */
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
    /* the split form: JSON naming the sidecar + the sidecar's bytes */
    char *sj = NULL, *c2 = NULL, *sj2 = NULL;
    unsigned char *sb = NULL, *sb2 = NULL;
    size_t lj = 0, lbin = 0, lc2 = 0, lj2 = 0, lbin2 = 0;
    REQUIRE(rbs_results_dumps_bulk(r, 0, "results.bin", &sj, &lj, &sb, &lbin, &err) == RBS_OK,
            "an accepted file can be written with its sidecar");
    rbs_results *r3 = NULL;
    REQUIRE(rbs_results_parse_bulk(&r3, sj, lj, sb, lbin, 0, "fuzz-split.json", &err) == RBS_OK,
            "the split form reads back");
    REQUIRE(rbs_results_dumps(r3, 0, &c2, &lc2, &err) == RBS_OK && lc2 == la && !memcmp(a, c2, la),
            "the split form holds the same record as the inline one");
    REQUIRE(rbs_results_dumps_bulk(r3, 0, "results.bin", &sj2, &lj2, &sb2, &lbin2, &err) == RBS_OK &&
                lj2 == lj && !memcmp(sj, sj2, lj) && lbin2 == lbin && !memcmp(sb, sb2, lbin),
            "split -> read -> split is byte-identical (both files)");
    rbs_results *r4 = NULL;
    REQUIRE(rbs_results_parse(&r4, sj, lj, "fuzz-split.json", &err) != RBS_OK && r4 == NULL,
            "the split JSON alone is refused (its sidecar is needed)");
    free(sj);
    free(sj2);
    free(sb);
    free(sb2);
    free(c2);
    rbs_results_free(r3);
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
