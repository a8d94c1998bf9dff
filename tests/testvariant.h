/* testvariant.h — shipped variants loaded for the unit tests (header only; include after testutil.h):
 * a loader, the cmocka set-up / tear-down pair that hands the pump-default variant to a test in *state,
 * the pair that hands the paths of every shipped variant, and a walk over every variant and method with
 * a new rotor. */
#ifndef RBS_TESTVARIANT_H
#define RBS_TESTVARIANT_H

#include <glob.h>
#include <stdio.h>
#include <stdlib.h>

#include "rbs/rotor.h"
#include "rbs/variant.h"
#include "testutil.h"

/* The shipped variant `name` (e.g. "pump-default.ini") in a new rbs_variant (release with
 * test_free_variant), or NULL with a message on stderr when it cannot be loaded. */
static inline rbs_variant *test_load_variant(const char *name)
{
    rbs_variant *v = calloc(1, sizeof *v);
    rbs_error err;
    const char *path = test_variant_file(name);
    if (!v || rbs_variant_load(v, path, &err) != RBS_OK) {
        fprintf(stderr, "cannot load %s: %s\n", path, v ? err.msg : "out of memory");
        free(v);
        return NULL;
    }
    return v;
}

/* Releases and frees a variant of test_load_variant (NULL is allowed). */
static inline void test_free_variant(rbs_variant *v)
{
    if (v)
        rbs_variant_release(v);
    free(v);
}

/* cmocka set-up: the pump-default variant in *state; tear-down: its release. */
static inline int test_setup_variant(void **state)
{
    rbs_variant *v = test_load_variant("pump-default.ini");
    if (!v)
        return -1;
    *state = v;
    return 0;
}

static inline int test_teardown_variant(void **state)
{
    test_free_variant(*state);
    return 0;
}

/* cmocka group set-up: the paths of every shipped variant (a glob_t, test_glob_variants) in *state;
 * tear-down: their release. */
static inline int test_setup_variants(void **state)
{
    glob_t *g = calloc(1, sizeof *g);
    if (!g || test_glob_variants(g) != 0) {
        free(g);
        return -1;
    }
    *state = g;
    return 0;
}

static inline int test_teardown_variants(void **state)
{
    glob_t *g = *state;
    if (g)
        globfree(g);
    free(g);
    return 0;
}

/* For every variant of g (loaded; the test fails when one does not load) and both methods: a new rotor on
 * it, fn(rotor, variant, method, ctx), the rotor freed. */
typedef void test_rotor_fn(rbs_rotor *r, const rbs_variant *v, int method, void *ctx);
static inline void test_each_rotor(const glob_t *g, test_rotor_fn *fn, void *ctx)
{
    for (size_t i = 0; i < g->gl_pathc; i++) {
        rbs_variant v;
        rbs_error err;
        rbs_error_clear(&err);
        if (rbs_variant_load(&v, g->gl_pathv[i], &err) != RBS_OK)
            fail_msg("cannot load %s: %s", g->gl_pathv[i], err.msg);
        for (int method = 0; method < 2; method++) {
            rbs_rotor *r = NULL;
            assert_int_equal(rbs_rotor_new(&r, &v.model, method, NULL), RBS_OK);
            fn(r, &v, method, ctx);
            rbs_rotor_free(r);
        }
        rbs_variant_release(&v);
    }
}

#endif
