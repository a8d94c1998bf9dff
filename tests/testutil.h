/* testutil.h — small helpers shared by the unit tests (header only; include after <cmocka.h>):
 * a seeded splitmix64 uniform generator (each test file keeps its own seed, so its draws do not depend on
 * the other files), a tolerance assertion that prints both values in full, and the shipped variants' paths. */
#ifndef RBS_TESTUTIL_H
#define RBS_TESTUTIL_H

#include <glob.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* Uniform double in [0, 1) from the splitmix64 sequence whose state is *s (Steele, Lea & Flood 2014). */
static inline double test_uniform(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-53;
}

#define assert_double_equal(a, b, tol)                                                                      \
    do {                                                                                                   \
        const double a_ = (a), b_ = (b), t_ = (tol);                                                       \
        if (!(fabs(a_ - b_) <= t_))                                                                        \
            fail_msg("%s = %.17g, expected %s = %.17g (tolerance %.3g, off by %.3g)", #a, a_, #b, b_, t_,  \
                     fabs(a_ - b_));                                                                        \
    } while (0)

/* The shipped variants (templates/variants/ *.ini), found from the repository root or a build folder (or
 * $RBS_VARIANTS). Returns 0, or -1 with a message when there are none. */
static inline int test_glob_variants(glob_t *g)
{
    const char *cands[] = {getenv("RBS_VARIANTS"), "templates/variants", "../templates/variants",
                           "../../templates/variants"};
    for (size_t i = 0; i < 4; i++) {
        if (!cands[i])
            continue;
        char pat[4096];
        snprintf(pat, sizeof pat, "%s/*.ini", cands[i]);
        if (glob(pat, 0, NULL, g) == 0 && g->gl_pathc > 0)
            return 0;
        globfree(g);
    }
    fprintf(stderr, "no templates/variants/*.ini found (run from the repository root or set RBS_VARIANTS)\n");
    return -1;
}

#endif
