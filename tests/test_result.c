/* test_result.c — the core results data model (src/core/result.c): allocation and release (NaN
 * markers, re-allocation frees the earlier storage, free accepts NULL) and the field table
 * generated from RBS_SPEED_FIELDS (rows tile the fixed part of rbs_speed_result without overlap, each
 * row's offset is its member's). The name tables: test_vocab.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/model.h"
#include "rbs/result.h"
#include "rbs/sim.h"
#include "testutil.h"

static void test_alloc(void **state)
{
    (void)state;
    rbs_results *r = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_new(NULL, &err), RBS_EINVAL);
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    for (int m = 0; m < RBS_NMETHODS; m++) {
        assert_int_equal(r->methods[m].method, m);
        assert_int_equal(r->methods[m].present, 0);
        for (int e = 0; e < RBS_NEVENTS; e++)
            assert_true(isnan(r->methods[m].events[e].value));
        assert_true(isnan(r->methods[m].linear_critical));
        assert_true(isnan(r->methods[m].coastdown_return) && isnan(r->methods[m].hysteresis_width) &&
                    isnan(r->methods[m].coastdown_lowest));
        assert_null(r->methods[m].coast);
    }
    assert_true(isnan(r->seal_shaft_ratio));
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_method(r, 2, 3, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_method(NULL, 0, 3, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, (size_t)-1, &err), RBS_ENOMEM);
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, 7, &err), RBS_OK);
    /* the coast-down branch: its own allocation, errors, release by n = 0 and by alloc_method */
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_coast(r, 2, 3, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_coast(NULL, 0, 3, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_coast(r, RBS_METHOD_VP, (size_t)-1, &err), RBS_ENOMEM);
    assert_int_equal(rbs_results_alloc_coast(r, RBS_METHOD_VP, 7, &err), RBS_OK);
    assert_int_equal(r->methods[RBS_METHOD_VP].cap_coast, 7);
    assert_int_equal(r->methods[RBS_METHOD_VP].n_coast, 0);
    assert_true(isnan(r->methods[RBS_METHOD_VP].coast[6].speed));
    r->methods[RBS_METHOD_VP].coast[2].poincare = malloc(8 * sizeof(double)); /* freed by the release */
    assert_int_equal(rbs_results_alloc_coast(r, RBS_METHOD_VP, 0, &err), RBS_OK);
    assert_null(r->methods[RBS_METHOD_VP].coast);
    assert_int_equal(r->methods[RBS_METHOD_VP].cap_coast, 0);
    assert_int_equal(rbs_results_alloc_coast(r, RBS_METHOD_VP, 2, &err), RBS_OK);
    r->methods[RBS_METHOD_VP].coast[1].spectrum_y1 = malloc(8 * sizeof(double));
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, 7, &err), RBS_OK); /* releases the branch */
    assert_null(r->methods[RBS_METHOD_VP].coast);
    rbs_method_result *M = &r->methods[RBS_METHOD_VP];
    assert_int_equal(M->present, 1);
    assert_int_equal(M->n_speeds, 7);
    for (size_t i = 0; i < 7; i++) {
        assert_true(isnan(M->speeds[i].speed));
        assert_true(isnan(M->modes[i].speed) && isnan(M->modes[i].max_re) && isnan(M->modes[i].equilibrium[3]));
        assert_null(M->speeds[i].poincare);
    }
    /* the results own their arrays: re-allocating frees them (valgrind/ASan would see a leak otherwise) */
    M->speeds[2].poincare = malloc(3 * sizeof(double));
    M->speeds[2].spectrum_y1 = malloc(5 * sizeof(double));
    assert_int_equal(rbs_results_alloc_hist(r, RBS_METHOD_VP, 2, &err), RBS_OK);
    assert_int_equal(M->n_hist, 2);
    M->hist[1].data = malloc(8 * sizeof(double));
    assert_int_equal(rbs_results_alloc_hist(r, RBS_METHOD_VP, 0, &err), RBS_OK);
    assert_null(M->hist);
    assert_int_equal(M->n_hist, 0);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_hist(r, 5, 1, &err), RBS_EINVAL);
    assert_int_equal(rbs_results_alloc_hist(r, RBS_METHOD_VP, 1, &err), RBS_OK);
    M->hist[0].data = malloc(8 * sizeof(double));
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, 2, &err), RBS_OK);
    assert_int_equal(M->n_speeds, 2);
    assert_int_equal(M->n_hist, 0);
    r->rank_busy = malloc(sizeof(double));
    rbs_results_free(r);
    rbs_results_free(NULL);
}

/* issue 19: the list of methods, their identities, report order and the pair the report compares */
static void test_method_list(void **state)
{
    (void)state;
    rbs_results *r = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    assert_int_equal(r->n_methods, RBS_NMETHODS);
    assert_string_equal(r->methods[RBS_METHOD_VP].name, "vp");
    assert_string_equal(r->methods[RBS_METHOD_VP].title, "VP");
    assert_string_equal(r->methods[RBS_METHOD_TRAD].name, "traditional");
    assert_string_equal(r->methods[RBS_METHOD_TRAD].short_title, "trad.");
    assert_int_equal(r->methods[RBS_METHOD_VP].rank, 0);
    assert_int_equal(r->methods[RBS_METHOD_TRAD].rank, 1);
    assert_int_equal(r->methods[RBS_METHOD_VP].colour, 0x1f4e9cu);
    assert_int_equal(r->methods[RBS_METHOD_TRAD].colour, 0xe08214u);
    const rbs_method_result *rk[RBS_MAX_METHODS];
    assert_int_equal(rbs_results_ranked(r, rk, RBS_MAX_METHODS), 0); /* none present yet */
    rbs_method_pair p;
    assert_int_equal(rbs_results_pair(r, 0, &p), 0);
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_TRAD, 3, &err), RBS_OK);
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, 2, &err), RBS_OK);
    assert_int_equal(rbs_results_ranked(r, rk, RBS_MAX_METHODS), 2);
    assert_ptr_equal(rk[0], &r->methods[RBS_METHOD_VP]); /* VP first in report order */
    assert_ptr_equal(rk[1], &r->methods[RBS_METHOD_TRAD]);
    assert_int_equal(rbs_results_ranked(r, rk, 1), 1);
    assert_ptr_equal(rk[0], &r->methods[RBS_METHOD_VP]);
    assert_int_equal(rbs_results_pair(r, 0, &p), 1);
    assert_int_equal(p.ids[0], RBS_METHOD_VP);
    assert_int_equal(p.ids[1], RBS_METHOD_TRAD);
    assert_ptr_equal(p.m[0], &r->methods[RBS_METHOD_VP]);
    assert_ptr_equal(p.m[1], &r->methods[RBS_METHOD_TRAD]);
    assert_int_equal(rbs_results_pair(r, rbs_method_npairs(), &p), 0);
    /* a list of one: the per-speed data of the old list freed (ASan would see a leak), the slot past it empty */
    r->methods[RBS_METHOD_TRAD].speeds[1].poincare = malloc(4 * sizeof(double));
    const int vp = RBS_METHOD_VP, two[2] = {RBS_METHOD_VP, RBS_METHOD_VP}, bad = 7;
    assert_int_equal(rbs_results_set_methods(r, two, 2, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_set_methods(r, &bad, 1, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_set_methods(r, &vp, 0, &err), RBS_EINVAL);
    assert_int_equal(rbs_results_set_methods(r, &vp, 1, &err), RBS_OK);
    assert_int_equal(r->n_methods, 1);
    assert_int_equal(r->methods[0].method, RBS_METHOD_VP);
    assert_int_equal(r->methods[0].present, 0);
    assert_int_equal(r->methods[1].method, -1);
    assert_null(rbs_results_method(r, RBS_METHOD_VP));
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_TRAD, 3, &err), RBS_EINVAL); /* not listed */
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, 4, &err), RBS_OK);
    assert_ptr_equal(rbs_results_method(r, RBS_METHOD_VP), &r->methods[0]);
    assert_int_equal(r->methods[0].n_speeds, 4);
    assert_int_equal(rbs_results_ranked(r, rk, RBS_MAX_METHODS), 1);
    assert_int_equal(rbs_results_pair(r, 0, &p), 1);
    assert_null(p.m[1]);
    rbs_results_free(r);
    /* the vocabulary */
    int ids[RBS_NMETHODS];
    assert_int_equal(rbs_method_ids_ranked(ids, RBS_NMETHODS), 2);
    assert_int_equal(ids[0], RBS_METHOD_VP);
    assert_int_equal(ids[1], RBS_METHOD_TRAD);
    assert_null(rbs_method_info_of(RBS_NMETHODS));
    assert_string_equal(rbs_method_info_of(RBS_METHOD_VP)->name, rbs_method_name(RBS_METHOD_VP));
}

static size_t type_size(int t)
{
    return t == RBS_FT_REAL || t == RBS_FT_REAL_REQ || t == RBS_FT_REAL_OPT ? sizeof(double) : t == RBS_FT_UINT ? sizeof(unsigned) : sizeof(int);
}

static void test_field_table(void **state)
{
    (void)state;
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    assert_true(nf >= 13);
    /* rows in table order tile [0, offsetof(n_poincare)) apart from alignment padding, without overlap */
    size_t end = 0, bytes = 0;
    for (size_t i = 0; i < nf; i++) {
        const size_t sz = type_size(fs[i].type);
        assert_true(fs[i].offset >= end);
        assert_int_equal(fs[i].offset % sz, 0);
        assert_true(fs[i].n >= 1);
        end = fs[i].offset + fs[i].n * sz;
        bytes += fs[i].n * sz;
        if (fs[i].keys && fs[i].keys[0])
            for (size_t k = 0; k < fs[i].n; k++)
                assert_non_null(fs[i].keys[k]);
        if (fs[i].csv[0]) {
            assert_non_null(fs[i].fmt);
            for (size_t k = 0; k < fs[i].n; k++)
                assert_non_null(fs[i].csv[k]);
        }
    }
    assert_true(end <= offsetof(rbs_speed_result, n_poincare));
    assert_true(offsetof(rbs_speed_result, n_poincare) - bytes < sizeof(double)); /* at most padding */
    /* a few rows against their members (the offsets come from the same X-macro that declares them) */
    int seen = 0;
    for (size_t i = 0; i < nf; i++) {
        if (!strcmp(fs[i].member, "speed")) {
            assert_int_equal(fs[i].offset, offsetof(rbs_speed_result, speed));
            assert_int_equal(fs[i].type, RBS_FT_REAL_REQ);
            seen++;
        } else if (!strcmp(fs[i].member, "half_order")) {
            assert_int_equal(fs[i].offset, offsetof(rbs_speed_result, half_order));
            assert_string_equal(fs[i].json, "component_half");
            assert_string_equal(fs[i].keys[1], "order_y2");
            assert_string_equal(fs[i].csv[0], "y1_half_order");
            seen++;
        } else if (!strcmp(fs[i].member, "start_state")) {
            assert_int_equal(fs[i].n, 12);
            assert_null(fs[i].keys[0]);
            assert_null(fs[i].csv[0]);
            seen++;
        } else if (!strcmp(fs[i].member, "outcome_rev")) {
            assert_string_equal(fs[i].json, "outcome_revolution");
            assert_null(fs[i].csv[0]);
            seen++;
        }
    }
    assert_int_equal(seen, 4);
    size_t nm;
    const rbs_field *mf = rbs_method_fields(&nm);
    assert_true(nm >= 1);
    assert_string_equal(mf[0].member, "linear_critical");
    assert_int_equal(mf[0].offset, offsetof(rbs_method_result, linear_critical));
    assert_string_equal(mf[0].json, "linear_critical_speed");
    /* the coast-down's rows: optional on reading (real_opt), after linear_critical */
    const char *cm[] = {"coastdown_return", "hysteresis_width", "coastdown_lowest"};
    const char *cj[] = {"coastdown_return_speed", "hysteresis_width", "coastdown_lowest_speed"};
    const size_t co[] = {offsetof(rbs_method_result, coastdown_return), offsetof(rbs_method_result, hysteresis_width),
                         offsetof(rbs_method_result, coastdown_lowest)};
    assert_true(nm >= 4);
    for (int i = 0; i < 3; i++) {
        assert_string_equal(mf[1 + i].member, cm[i]);
        assert_string_equal(mf[1 + i].json, cj[i]);
        assert_int_equal(mf[1 + i].offset, co[i]);
        assert_int_equal(mf[1 + i].type, RBS_FT_REAL_OPT);
        assert_int_equal(mf[1 + i].n, 1);
    }
    size_t n2;
    assert_ptr_equal(rbs_speed_fields(&n2), fs);
    assert_int_equal(n2, nf);
    assert_ptr_equal(rbs_speed_fields(NULL), fs);
}

/* rbs_results_copy_method (issue 24: a review case's sweep reused): every array is copied (equal content, its
 * own memory), the identity of the destination method stays, the source is untouched. */
static double *filled(size_t n, double base)
{
    double *p = malloc(n * sizeof *p);
    assert_non_null(p);
    for (size_t i = 0; i < n; i++)
        p[i] = base + 0.0137 * (double)i;
    return p;
}

static void test_copy_method(void **state)
{
    (void)state;
    rbs_results *a = NULL, *b = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_new(&a, &err), RBS_OK);
    assert_int_equal(rbs_results_new(&b, &err), RBS_OK);
    const int S = RBS_METHOD_TRAD, D = RBS_METHOD_VP;
    assert_int_equal(rbs_results_alloc_method(a, S, 3, &err), RBS_OK);
    assert_int_equal(rbs_results_alloc_coast(a, S, 3, &err), RBS_OK);
    assert_int_equal(rbs_results_alloc_hist(a, S, 2, &err), RBS_OK);
    rbs_method_result *s = &a->methods[S];
    for (size_t i = 0; i < 3; i++) {
        s->speeds[i].speed = 100.0 + 7.25 * (double)i;
        s->speeds[i].n_poincare = 2 + i;
        s->speeds[i].poincare = filled(8 * (2 + i), 1.0 + (double)i);
        s->speeds[i].n_spectrum = 5;
        s->speeds[i].spectrum_y1 = filled(5, 2.385);
        s->speeds[i].spectrum_y2 = filled(5, 3.385);
        s->speeds[i].n_fullspec = 9;
        s->speeds[i].fullspec_disk = filled(9, 4.385);
        s->speeds[i].fullspec_journal = filled(9, 5.385);
        s->modes[i].logdec[0] = 0.0713 * (double)(i + 1);
    }
    s->n_coast = 2;
    s->coast[0].n_poincare = 1;
    s->coast[0].poincare = filled(8, 6.385);
    for (size_t h = 0; h < 2; h++) {
        s->hist[h].n = 4;
        s->hist[h].data = filled(4 * 8, 7.385 + (double)h);
    }
    s->events[RBS_EV_CRITICAL].value = 331.0;
    s->rhs_evals = 11627979;
    assert_int_equal(rbs_results_alloc_method(b, D, 1, &err), RBS_OK); /* old records, released by the copy */
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_copy_method(b, 7, s, &err), RBS_EINVAL);
    assert_int_equal(rbs_results_copy_method(b, D, NULL, &err), RBS_EINVAL);
    assert_int_equal(rbs_results_copy_method(b, D, s, &err), RBS_OK);
    const rbs_method_result *d = &b->methods[D];
    assert_int_equal(d->method, D);
    assert_string_equal(d->name, rbs_method_name(D));
    assert_int_equal(d->present, 1);
    assert_int_equal(d->n_speeds, 3);
    assert_int_equal(d->n_coast, 2);
    assert_int_equal(d->cap_coast, 3);
    assert_int_equal(d->n_hist, 2);
    assert_int_equal(d->rhs_evals, 11627979);
    assert_true(d->events[RBS_EV_CRITICAL].value == 331.0);
    for (size_t i = 0; i < 3; i++) {
        const rbs_speed_result *x = &s->speeds[i], *y = &d->speeds[i];
        assert_true(y->poincare != x->poincare && y->spectrum_y1 != x->spectrum_y1 && y->fullspec_disk != x->fullspec_disk);
        assert_memory_equal(y->poincare, x->poincare, 8 * x->n_poincare * sizeof(double));
        assert_memory_equal(y->spectrum_y1, x->spectrum_y1, 5 * sizeof(double));
        assert_memory_equal(y->spectrum_y2, x->spectrum_y2, 5 * sizeof(double));
        assert_memory_equal(y->fullspec_disk, x->fullspec_disk, 9 * sizeof(double));
        assert_memory_equal(y->fullspec_journal, x->fullspec_journal, 9 * sizeof(double));
        assert_true(y->speed == x->speed && d->modes[i].logdec[0] == s->modes[i].logdec[0]);
    }
    assert_true(d->modes != s->modes && d->coast != s->coast && d->hist != s->hist);
    assert_memory_equal(d->coast[0].poincare, s->coast[0].poincare, 8 * sizeof(double));
    assert_null(d->coast[1].poincare);
    for (size_t h = 0; h < 2; h++) {
        assert_true(d->hist[h].data != s->hist[h].data);
        assert_memory_equal(d->hist[h].data, s->hist[h].data, 32 * sizeof(double));
    }
    assert_string_equal(s->name, rbs_method_name(S)); /* the source keeps its own */
    rbs_results_free(a); /* the copy owns its memory: still readable after the source is gone */
    assert_true(d->hist[1].data[31] == 7.385 + 1.0 + 0.0137 * 31.0);
    rbs_results_free(b);
}

TEST_MAIN(
          cmocka_unit_test(test_alloc), cmocka_unit_test(test_method_list),
          cmocka_unit_test(test_field_table), cmocka_unit_test(test_copy_method))
