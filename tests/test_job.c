/* test_job.c — the job's key of what a method's sweep of a review case reads (issue 24, doc/method.md §8.1,
 * src/cli/job.c rbs_job_method_key): an override of any key of the variant key table changes the key of every
 * method but for the keys of another method's coefficient source section ([vp] for traditional, [traditional]
 * for vp), which that method's sweep never reads; the order of the overrides does not matter, their values do;
 * a key too long for its buffer matches nothing. The key table is read from rbs_variant_key_reference, so a key
 * added to the table is covered without editing this test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "rbs/coeff_source.h"
#include "rbs/job.h"

static void add(rbs_variant_case *c, const char *key, const char *value)
{
    snprintf(c->over[c->n].key, sizeof c->over[c->n].key, "%s", key);
    snprintf(c->over[c->n].value, sizeof c->over[c->n].value, "%s", value);
    c->over[c->n].line = 17 + (long)c->n;
    c->n++;
}

/* Every "section.key" of the key table into keys (cap of them); returns the count. */
static size_t table_keys(char (*keys)[96], size_t cap)
{
    const size_t len = rbs_variant_key_reference(NULL, 0) + 1;
    char *buf = malloc(len);
    assert_non_null(buf);
    rbs_variant_key_reference(buf, len);
    size_t n = 0;
    for (char *p = buf; p && *p && n < cap;) {
        char *nl = strchr(p, '\n');
        char sec[40], key[48];
        if (sscanf(p, "| [%39[^]]] | %47[^ |] |", sec, key) == 2)
            snprintf(keys[n++], sizeof keys[0], "%s.%s", sec, key);
        p = nl ? nl + 1 : NULL;
    }
    free(buf);
    return n;
}

static void test_key_complete(void **state)
{
    (void)state;
    static char keys[512][96];
    const size_t nk = table_keys(keys, 512);
    assert_true(nk > 60); /* the table was read */
    char k0[RBS_JOB_METHOD_KEY_MAX], k1[RBS_JOB_METHOD_KEY_MAX];
    for (int m = 0; m < RBS_NMETHODS; m++) {
        assert_int_equal(rbs_job_method_key(NULL, m, k0, sizeof k0), 1);
        rbs_variant_case none;
        memset(&none, 0, sizeof none);
        assert_int_equal(rbs_job_method_key(&none, m, k1, sizeof k1), 1);
        assert_string_equal(k0, k1); /* no overrides: the variant as written */
        size_t same = 0;
        for (size_t i = 0; i < nk; i++) {
            rbs_variant_case c;
            memset(&c, 0, sizeof c);
            add(&c, keys[i], "1.385x");
            assert_int_equal(rbs_job_method_key(&c, m, k1, sizeof k1), 1);
            /* the one key a method's sweep does not read: the other source's section */
            const char *other = rbs_coeff_source_at((size_t)(1 - m))->section;
            const int foreign = !strncmp(keys[i], other, strlen(other)) && keys[i][strlen(other)] == '.';
            if (foreign) {
                assert_string_equal(k0, k1);
                same++;
            } else if (!strcmp(k0, k1))
                fail_msg("%s: an override of %s leaves the key as written", rbs_method_name(m), keys[i]);
        }
        /* [vp] samples, kernel, reference_rpm for traditional; [traditional] v_z, z, tau0, b for vp */
        assert_int_equal(same, m == RBS_METHOD_TRAD ? 3 : 4);
    }
}

static void test_key_order_values(void **state)
{
    (void)state;
    char a[RBS_JOB_METHOD_KEY_MAX], b[RBS_JOB_METHOD_KEY_MAX];
    rbs_variant_case c1, c2;
    memset(&c1, 0, sizeof c1);
    memset(&c2, 0, sizeof c2);
    add(&c1, "seal.clearance", "2x");
    add(&c1, "bearing.viscosity", "0.0115");
    add(&c1, "traditional.tau0", "0.85x");
    add(&c2, "traditional.tau0", "0.3");
    add(&c2, "bearing.viscosity", "0.0115");
    add(&c2, "seal.clearance", "2x");
    /* vp: the same (order and tau0 do not matter) */
    rbs_job_method_key(&c1, RBS_METHOD_VP, a, sizeof a);
    rbs_job_method_key(&c2, RBS_METHOD_VP, b, sizeof b);
    assert_string_equal(a, b);
    /* traditional: tau0's value differs */
    rbs_job_method_key(&c1, RBS_METHOD_TRAD, a, sizeof a);
    rbs_job_method_key(&c2, RBS_METHOD_TRAD, b, sizeof b);
    assert_string_not_equal(a, b);
    snprintf(c2.over[0].value, sizeof c2.over[0].value, "0.85x");
    rbs_job_method_key(&c2, RBS_METHOD_TRAD, b, sizeof b);
    assert_string_equal(a, b);
    /* the methods' keys differ by the method's name */
    rbs_job_method_key(NULL, RBS_METHOD_VP, a, sizeof a);
    rbs_job_method_key(NULL, RBS_METHOD_TRAD, b, sizeof b);
    assert_string_not_equal(a, b);
    /* seal.model = none (the dry case) is an input of both methods: no sharing with the variant as written */
    rbs_variant_case dry;
    memset(&dry, 0, sizeof dry);
    add(&dry, "seal.model", "none");
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_job_method_key(NULL, m, a, sizeof a);
        rbs_job_method_key(&dry, m, b, sizeof b);
        assert_string_not_equal(a, b);
    }
    /* too short a buffer: 0 (the caller reuses nothing) */
    assert_int_equal(rbs_job_method_key(&c1, RBS_METHOD_TRAD, a, 24), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_key_complete), cmocka_unit_test(test_key_order_values)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
