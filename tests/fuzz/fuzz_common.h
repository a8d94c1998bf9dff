/* fuzz_common.h — shared by the libFuzzer harnesses tests/fuzz/fuzz_*.c (and, through them, by
 * tests/test_fuzz_regressions.c, which includes every harness in one translation unit). */
#ifndef RBS_FUZZ_COMMON_H
#define RBS_FUZZ_COMMON_H

#include <stdio.h>
#include <stdlib.h>

/* a broken contract: say which and stop (libFuzzer keeps the input; test_fuzz_regressions fails).
 * Expects an rbs_error named err in scope. */
#define REQUIRE(cond, what)                                                                                  \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            fprintf(stderr, "%s: contract broken: %s (error: \"%s\")\n", __FILE__, what, err.msg);             \
            abort();                                                                                         \
        }                                                                                                    \
    } while (0)

#endif
