/* testvariant.h — a shipped variant loaded for the unit tests (header only; include after testutil.h):
 * a loader and the cmocka set-up / tear-down pair that hands the pump-default variant to a test in *state. */
#ifndef RBS_TESTVARIANT_H
#define RBS_TESTVARIANT_H

#include <stdio.h>
#include <stdlib.h>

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

#endif
