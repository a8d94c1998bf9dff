/* test_mpi_pack.c — the wire format of the MPI sweep (src/cli/mpi_pack.c), without MPI: the
 * slots of a real coarse sweep packed item by item and unpacked into a fresh results object give
 * byte-identical results.json; a job round-trips; truncated, mistyped or out-of-range messages are
 * errors (never a crash or a write outside the job's slots). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/mpi_sweep.h"
#include "rbs/result_fields.h"
#include "rbs/results.h"
#include "rbs/sweep.h"
#include "rbs/variant.h"
#include "testutil.h"

static const char *variant_path(void)
{
    static const char *cands[] = {"templates/variants/pump-default.ini", "../templates/variants/pump-default.ini",
                                  "../../templates/variants/pump-default.ini"};
    FILE *f;
    for (size_t i = 0; i < 3; i++)
        if ((f = fopen(cands[i], "r"))) {
            fclose(f);
            return cands[i];
        }
    return NULL;
}

typedef struct fixture {
    rbs_variant v;
    rbs_sweep_opts o;
    rbs_results *ref; /* the sweep run in one piece */
    rbs_sweep_item *items;
    size_t n_items;
} fixture;

/* New results prepared for the sweep of o on the fixture's model (the receiving side of a batch). */
static rbs_results *prepared(const fixture *fx, const rbs_sweep_opts *o)
{
    rbs_results *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    assert_int_equal(rbs_sweep_prepare(&fx->v.model, o, r, &err), RBS_OK);
    return r;
}

static void run_fixture(fixture *fx, int mode)
{
    rbs_error err;
    const char *p = variant_path();
    assert_non_null(p);
    assert_int_equal(rbs_variant_load(&fx->v, p, &err), RBS_OK);
    rbs_sweep_settings s = fx->v.sweep;
    s.start = 90;
    s.stop = 690;
    s.step = 300;
    s.revolutions = 24;
    s.transient = 12;
    s.mode = mode;
    rbs_sweep_opts_default(&fx->o, &s);
    fx->o.threads = 1;
    fx->ref = prepared(fx, &fx->o);
    fx->n_items = rbs_sweep_items(&fx->o, NULL, 0);
    fx->items = malloc(fx->n_items * sizeof *fx->items);
    rbs_sweep_items(&fx->o, fx->items, fx->n_items);
    assert_int_equal(rbs_sweep_run_items(&fx->v.model, &fx->o, fx->items, fx->n_items, fx->ref, &err), RBS_OK);
}

static void free_fixture(fixture *fx)
{
    rbs_results_free(fx->ref);
    free(fx->items);
    rbs_variant_release(&fx->v);
}

/* Pack every item (one batch each, in reverse order), unpack into a fresh object, finish both: same bytes. */
static void roundtrip(int mode)
{
    fixture fx;
    run_fixture(&fx, mode);
    rbs_error err;
    rbs_results *got = prepared(&fx, &fx.o);
    for (size_t k = fx.n_items; k-- > 0;) {
        rbs_mpi_batch_info info = {.fail_item = -1}; /* a batch that did not fail */
        info.m_rhs[1] = 42;
        uint32_t idx = (uint32_t)k;
        rbs_buf b = {0};
        assert_int_equal(rbs_mpi_pack_batch(&b, &info, fx.ref, fx.items, fx.n_items, &idx, 1), RBS_OK);
        rbs_mpi_batch_info back;
        uint32_t out[8];
        size_t nb = 0;
        assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, got, fx.items, fx.n_items, out, &nb, &err), RBS_OK);
        assert_int_equal(nb, 1);
        assert_int_equal(out[0], idx);
        assert_int_equal(back.status, RBS_OK);
        assert_int_equal(back.fail_item, -1);
        assert_int_equal(back.m_rhs[1], 42);
        rbs_buf_release(&b);
    }
    /* slot by slot: every field and array equal, bit for bit */
    for (int m = 0; m < RBS_NMETHODS; m++)
        for (size_t i = 0; i < fx.ref->methods[m].n_speeds; i++) {
            const rbs_speed_result *a = &fx.ref->methods[m].speeds[i], *c = &got->methods[m].speeds[i];
            size_t nf;
            const rbs_field *fs = rbs_speed_fields(&nf); /* every row of RBS_SPEED_FIELDS */
            for (size_t q = 0; q < nf; q++) {
                const size_t sz = fs[q].type == RBS_FT_REAL || fs[q].type == RBS_FT_REAL_REQ || fs[q].type == RBS_FT_REAL_OPT ? sizeof(double)
                                  : fs[q].type == RBS_FT_UINT                             ? sizeof(unsigned)
                                                                                          : sizeof(int);
                assert_memory_equal((const char *)a + fs[q].offset, (const char *)c + fs[q].offset, fs[q].n * sz);
            }
            assert_memory_equal(a->amplitude, c->amplitude, sizeof a->amplitude);
            assert_memory_equal(a->start_state, c->start_state, sizeof a->start_state);
            assert_int_equal(a->n_poincare, c->n_poincare);
            if (a->n_poincare)
                assert_memory_equal(a->poincare, c->poincare, a->n_poincare * 8 * sizeof(double));
            assert_int_equal(a->n_spectrum, c->n_spectrum);
            assert_int_equal(a->spectrum_y1 != NULL, c->spectrum_y1 != NULL);
            if (a->spectrum_y1)
                assert_memory_equal(a->spectrum_y1, c->spectrum_y1, a->n_spectrum * sizeof(double));
            assert_memory_equal(&fx.ref->methods[m].modes[i], &got->methods[m].modes[i], sizeof(rbs_modes));
        }
    /* the coast-down branch of each continuation item travels with it, slot for slot */
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *a = &fx.ref->methods[m], *c = &got->methods[m];
        if (mode != RBS_MODE_CONTINUATION) {
            assert_null(a->coast);
            continue;
        }
        assert_true(a->n_coast >= 1);
        assert_int_equal(c->n_coast, a->n_coast);
        for (size_t i = 0; i < a->n_coast; i++) {
            const rbs_speed_result *x = &a->coast[i], *y = &c->coast[i];
            assert_true(x->speed == a->speeds[a->n_speeds - 1 - i].speed); /* descending */
            assert_memory_equal(x->start_state, y->start_state, sizeof x->start_state);
            assert_memory_equal(x->amplitude, y->amplitude, sizeof x->amplitude);
            assert_int_equal(x->n_poincare, y->n_poincare);
            if (x->n_poincare)
                assert_memory_equal(x->poincare, y->poincare, x->n_poincare * 8 * sizeof(double));
            assert_int_equal(x->n_spectrum, y->n_spectrum);
            if (x->spectrum_y2)
                assert_memory_equal(x->spectrum_y2, y->spectrum_y2, x->n_spectrum * sizeof(double));
        }
    }
    for (int m = 0; m < RBS_NMETHODS; m++) /* the RHS count travels in the batch info; the driver sums it */
        got->methods[m].rhs_evals = fx.ref->methods[m].rhs_evals;
    assert_int_equal(rbs_sweep_finish(&fx.v.model, &fx.o, fx.v.report_speeds, fx.v.n_report_speeds, fx.ref, &err), RBS_OK);
    assert_int_equal(rbs_sweep_finish(&fx.v.model, &fx.o, fx.v.report_speeds, fx.v.n_report_speeds, got, &err), RBS_OK);
    char *s1 = NULL, *s2 = NULL;
    size_t n1 = 0, n2 = 0;
    assert_int_equal(rbs_results_dumps(fx.ref, 1, &s1, &n1, &err), RBS_OK);
    assert_int_equal(rbs_results_dumps(got, 1, &s2, &n2, &err), RBS_OK);
    assert_int_equal(n1, n2);
    assert_memory_equal(s1, s2, n1);
    free(s1);
    free(s2);
    rbs_results_free(got);
    free_fixture(&fx);
}

static void test_roundtrip_independent(void **st) { (void)st; roundtrip(RBS_MODE_INDEPENDENT); }
static void test_roundtrip_continuation(void **st) { (void)st; roundtrip(RBS_MODE_CONTINUATION); }

static void test_job_roundtrip(void **st)
{
    (void)st;
    rbs_sweep_settings s = {.start = 90, .stop = 1500, .step = 10, .revolutions = 450, .transient = 300,
                            .tolerance = 1e-8, .mode = RBS_MODE_COASTDOWN};
    rbs_mpi_job j, k;
    memset(&j, 0, sizeof j);
    rbs_sweep_opts_default(&j.opts, &s);
    j.opts.threads = 3;
    j.opts.run_method[0] = 0;
    j.opts.max_order = 2.5;
    j.opts.fast = 0;
    j.opts.early_exit = 0;
    j.opts.linear = 0;
    j.opts.spectrum_spr = 48;
    j.opts.history_revs = 17;
    j.opts.history_spr = 8;
    j.opts.coastdown = 0;
    snprintf(j.ini, sizeof j.ini, "/data/variants/pump é.ini");
    memset(j.ini_sha256, 'a', 64);
    memset(j.samples_sha256, 'b', 64);
    memset(j.model_fingerprint, 'c', 64);
    rbs_buf b = {0};
    assert_int_equal(rbs_mpi_pack_job(&b, &j), RBS_OK);
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_mpi_unpack_job(b.data, b.len, &k, &err), RBS_OK);
    assert_memory_equal(&j.opts.s, &k.opts.s, sizeof j.opts.s);
    assert_int_equal(k.opts.threads, 3);
    assert_int_equal(k.opts.run_method[0], 0);
    assert_int_equal(k.opts.run_method[1], 1);
    assert_true(k.opts.max_order == 2.5);
    assert_int_equal(k.opts.history_spr, 8);
    assert_int_equal(k.opts.history_revs, 17);
    assert_int_equal(k.opts.spectrum_spr, 48);
    assert_int_equal(k.opts.fast, 0);
    assert_int_equal(k.opts.early_exit, 0);
    assert_int_equal(k.opts.linear, 0);
    assert_int_equal(k.opts.coastdown, 0);
    assert_int_equal(k.opts.s.mode, RBS_MODE_COASTDOWN);
    assert_null(k.opts.progress);
    assert_null(k.opts.cancel);
    assert_string_equal(k.ini, j.ini);
    assert_string_equal(k.model_fingerprint, j.model_fingerprint);
    for (size_t n = 0; n < b.len; n++) /* every truncation is an error */
        assert_int_not_equal(rbs_mpi_unpack_job(b.data, n, &k, &err), RBS_OK);
    b.data[0] ^= 1;
    rbs_error_clear(&err);
    assert_int_equal(rbs_mpi_unpack_job(b.data, b.len, &k, &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "magic"));
    rbs_buf_release(&b);
}

/* Malformed batches: truncations, trailing bytes, an index out of range, another speed grid. */
static void test_batch_malformed(void **st)
{
    (void)st;
    fixture fx;
    run_fixture(&fx, RBS_MODE_INDEPENDENT);
    rbs_error err = RBS_ERROR_INIT;
    rbs_results *got = prepared(&fx, &fx.o);
    rbs_mpi_batch_info info = {.fail_item = -1}, back; /* a batch that did not fail */
    uint32_t idx[2] = {1, 4};
    size_t nb;
    rbs_buf b = {0};
    assert_int_equal(rbs_mpi_pack_batch(&b, &info, fx.ref, fx.items, fx.n_items, idx, 2), RBS_OK);
    const size_t step = b.len / 300 + 1;
    rbs_error_clear(&err);
    for (size_t n = 0; n < b.len; n += step)
        assert_int_not_equal(rbs_mpi_unpack_batch(b.data, n, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_OK);
    rbs_error_clear(&err);
    assert_int_not_equal(rbs_mpi_unpack_batch(b.data, b.len - 1, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_OK);
    /* trailing byte */
    unsigned char *big = malloc(b.len + 1);
    memcpy(big, b.data, b.len);
    big[b.len] = 0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_mpi_unpack_batch(big, b.len + 1, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_EPARSE);
    free(big);
    /* the message is from a job with fewer items: index out of range */
    rbs_error_clear(&err);
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, got, fx.items, 2, NULL, &nb, &err), RBS_EPARSE);
    /* another speed grid: the slot's speed does not match */
    rbs_sweep_opts o2 = fx.o;
    o2.s.start = 91;
    rbs_results *other = prepared(&fx, &o2);
    rbs_error_clear(&err);
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, other, fx.items, fx.n_items, NULL, &nb, &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "speed grid"));
    rbs_results_free(other);
    /* and the intact message still unpacks */
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_OK);
    assert_int_equal(nb, 2);
    rbs_buf_release(&b);
    /* a failure carries no slots but its message and item */
    memset(&info, 0, sizeof info);
    info.status = RBS_ENUMERIC;
    info.fail_item = 4;
    snprintf(info.msg, sizeof info.msg, "rank 3 (node7): speed 390: no convergence");
    assert_int_equal(rbs_mpi_pack_batch(&b, &info, fx.ref, fx.items, fx.n_items, idx, 2), RBS_OK);
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_OK);
    assert_int_equal(nb, 0);
    assert_int_equal(back.status, RBS_ENUMERIC);
    assert_int_equal(back.fail_item, 4);
    assert_string_equal(back.msg, info.msg);
    rbs_buf_release(&b);
    rbs_results_free(got);
    free_fixture(&fx);
}

/* A continuation item's coast-down count is checked against the job: more speeds than the branch holds,
 * or a coast-down sent to a sweep without one, is an error. */
static void test_batch_coast_malformed(void **st)
{
    (void)st;
    fixture fx;
    run_fixture(&fx, RBS_MODE_CONTINUATION);
    rbs_error err = RBS_ERROR_INIT;
    rbs_mpi_batch_info info = {.fail_item = -1}, back; /* a batch that did not fail */
    uint32_t idx = 1;
    size_t nb;
    const rbs_method_result *mr = &fx.ref->methods[fx.items[1].method];
    assert_true(fx.items[1].coastdown);
    rbs_buf b = {0};
    assert_int_equal(rbs_mpi_pack_batch(&b, &info, fx.ref, fx.items, fx.n_items, &idx, 1), RBS_OK);
    /* the receiver's job has no coast-down: the item description disagrees, the bytes are left over */
    rbs_sweep_opts o2 = fx.o;
    o2.coastdown = 0;
    rbs_results *other = prepared(&fx, &o2);
    assert_null(other->methods[0].coast);
    rbs_sweep_item it2[2];
    assert_int_equal(rbs_sweep_items(&o2, it2, 2), 2);
    assert_false(it2[1].coastdown);
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, other, it2, 2, NULL, &nb, &err), RBS_EPARSE);
    /* a receiver that expects a coast-down but whose results hold no branch */
    rbs_error_clear(&err);
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, other, fx.items, fx.n_items, NULL, &nb, &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "coast-down"));
    rbs_results_free(other);
    /* a count beyond the branch: find the count (u64 after the run-up slots) by packing with n_coast + 1000 */
    rbs_results *got = prepared(&fx, &fx.o);
    rbs_method_result *mw = &fx.ref->methods[fx.items[1].method];
    const size_t keep = mw->n_coast;
    mw->n_coast = 0;
    rbs_buf b0 = {0};
    assert_int_equal(rbs_mpi_pack_batch(&b0, &info, fx.ref, fx.items, fx.n_items, &idx, 1), RBS_OK);
    mw->n_coast = keep;
    uint64_t huge = (uint64_t)mr->cap_coast + 1;
    memcpy(b0.data + b0.len - sizeof huge, &huge, sizeof huge);
    rbs_error_clear(&err);
    assert_int_equal(rbs_mpi_unpack_batch(b0.data, b0.len, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "coast-down count"));
    /* every truncation of the real message is an error */
    rbs_error_clear(&err);
    for (size_t n = 0; n < b.len; n += b.len / 200 + 1)
        assert_int_not_equal(rbs_mpi_unpack_batch(b.data, n, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_OK);
    assert_int_equal(rbs_mpi_unpack_batch(b.data, b.len, &back, got, fx.items, fx.n_items, NULL, &nb, &err), RBS_OK);
    assert_int_equal(got->methods[fx.items[1].method].n_coast, keep);
    rbs_buf_release(&b);
    rbs_buf_release(&b0);
    rbs_results_free(got);
    free_fixture(&fx);
}

/* The model fingerprint: the same for the same fit, another for another variant. */
static void test_fingerprint(void **st)
{
    (void)st;
    rbs_error err;
    const char *p = variant_path();
    assert_non_null(p);
    rbs_variant a, b;
    assert_int_equal(rbs_variant_load(&a, p, &err), RBS_OK);
    assert_int_equal(rbs_variant_load(&b, p, &err), RBS_OK);
    rbs_sweep_opts o;
    rbs_sweep_opts_default(&o, &a.sweep);
    char h1[65], h2[65];
    assert_int_equal(rbs_mpi_model_fingerprint(&a.model, &o, h1, &err), RBS_OK);
    assert_int_equal(rbs_mpi_model_fingerprint(&b.model, &o, h2, &err), RBS_OK);
    assert_string_equal(h1, h2);
    b.model.loo_rms[0] = nextafter(b.model.loo_rms[0], 1.0);
    assert_int_equal(rbs_mpi_model_fingerprint(&b.model, &o, h2, &err), RBS_OK);
    assert_string_not_equal(h1, h2);
    rbs_variant_release(&a);
    rbs_variant_release(&b);
}

TEST_MAIN(
          cmocka_unit_test(test_roundtrip_independent), cmocka_unit_test(test_roundtrip_continuation),
          cmocka_unit_test(test_job_roundtrip),         cmocka_unit_test(test_batch_malformed),
          cmocka_unit_test(test_fingerprint),           cmocka_unit_test(test_batch_coast_malformed))
