/* test_job.c — the job's key of what a method's sweep of a review case reads (issue 24, doc/method.md §8.1,
 * src/cli/job.c rbs_job_method_key): an override of any key of the variant key table changes the key of every
 * method but for the keys of another method's coefficient source section ([vp] for traditional, [traditional]
 * for vp), which that method's sweep never reads; the order of the overrides does not matter, their values do;
 * a key too long for its buffer matches nothing. The key table is read from rbs_variant_key_reference, so a key
 * added to the table is covered without editing this test. And rbs_job_assemble's three ways of combining a
 * case's methods swept apart (src/cli/job.c): every part conclusive, every part inconclusive, and the mixed
 * case, which sweeps the case whole again; each against the whole sweep (rbs_job_sweep) of the same inputs. */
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
#include "rbs/results.h"
#include "rbs/warnings.h"

#include <math.h>
#include <unistd.h>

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

/* ---- rbs_job_assemble ---------------------------------------------------------------------------------- */

#define VARIANT "templates/variants/pump-default.ini"

/* A short sweep of pump-default (5 speeds around the bifurcation, 60 revolutions, 30 of them transient, no
 * coast-down), one thread, into a fresh folder under dir. */
static void short_args(rbs_job_args *a, char *dir, size_t n, const char *sub)
{
    rbs_job_args_default(a);
    a->start = 700.0, a->stop = 740.0, a->step = 10.0;
    a->revolutions = 60, a->transient = 30;
    a->threads = 1, a->quiet = 1, a->no_coastdown = 1;
    snprintf(dir + strlen(dir), n - strlen(dir), "/%s", sub);
    a->outdir = dir;
}

static char *masked(const rbs_results *r)
{
    char *s = NULL;
    size_t n = 0;
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_dumps(r, 1, &s, &n, &e), RBS_OK);
    return s;
}

/* Every speed of method m marked as ended in contact: that part then states too few results. */
static void spoil(rbs_results *r, int m)
{
    rbs_method_result *M = &r->methods[m];
    for (size_t i = 0; i < M->n_speeds; i++)
        M->speeds[i].outcome = RBS_OUTCOME_CONTACT;
    assert_int_equal(rbs_warnings_conclusive(r, NULL, 0, NULL, NULL), 0);
}

static void test_assemble(void **state)
{
    (void)state;
    if (access(VARIANT, R_OK) != 0)
        fail_msg("%s not readable: the unit tests run from the top of the tree", VARIANT);
    char root[] = "/tmp/rbs-test-job-XXXXXX";
    assert_non_null(mkdtemp(root));
    rbs_error e = RBS_ERROR_INIT;
    /* the whole sweep, the reference */
    char d0[256] = "";
    snprintf(d0, sizeof d0, "%s", root);
    rbs_job_args a;
    short_args(&a, d0, sizeof d0, "whole");
    rbs_results *whole = NULL;
    char od[4096];
    assert_int_equal(rbs_job_sweep(VARIANT, &a, &whole, od, sizeof od, NULL, &e), RBS_OK);
    assert_int_equal(rbs_warnings_conclusive(whole, NULL, 0, NULL, NULL), 1);
    char *ref = masked(whole);
    for (int way = 0; way < 3; way++) { /* 0 both conclusive, 1 mixed (vp spoilt), 2 both spoilt */
        char d[256] = "";
        snprintf(d, sizeof d, "%s", root);
        short_args(&a, d, sizeof d, way == 0 ? "both" : way == 1 ? "mixed" : "none");
        rbs_results *parts[RBS_NMETHODS] = {NULL};
        for (int m = 0; m < RBS_NMETHODS; m++)
            assert_int_equal(rbs_job_sweep_method(VARIANT, &a, m, &parts[m], &e), RBS_OK);
        if (way >= 1)
            spoil(parts[RBS_METHOD_VP], RBS_METHOD_VP);
        if (way == 2)
            spoil(parts[RBS_METHOD_TRAD], RBS_METHOD_TRAD);
        rbs_results *out = NULL;
        if (rbs_job_assemble(VARIANT, &a, parts, &out, &e) != RBS_OK)
            fail_msg("assemble (way %d): %s", way, e.msg);
        for (int m = 0; m < RBS_NMETHODS; m++)
            assert_null(parts[m]); /* taken over */
        char *got = masked(out);
        if (way < 2) {
            /* both conclusive: the parts combined are the whole sweep; mixed: swept whole again, so the spoilt
             * part is gone and the results are the whole sweep's */
            assert_string_equal(got, ref);
            assert_int_equal(out->methods[RBS_METHOD_VP].speeds[0].outcome, RBS_OUTCOME_OK);
        } else {
            /* every part inconclusive: not swept again, and no events stated */
            assert_int_equal(rbs_warnings_conclusive(out, NULL, 0, NULL, NULL), 0);
            assert_int_equal(out->methods[RBS_METHOD_VP].speeds[0].outcome, RBS_OUTCOME_CONTACT);
            for (int m = 0; m < RBS_NMETHODS; m++)
                for (int ev = 0; ev < RBS_NEVENTS; ev++) {
                    assert_true(isnan(out->methods[m].events[ev].value));
                    assert_string_equal(out->methods[m].events[ev].reason,
                                        "not stated: only 0 of 10 speeds produced results, too few for a conclusion");
                }
        }
        free(got);
        rbs_results_free(out);
    }
    free(ref);
    rbs_results_free(whole);
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_key_complete), cmocka_unit_test(test_key_order_values),
                                       cmocka_unit_test(test_assemble)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
