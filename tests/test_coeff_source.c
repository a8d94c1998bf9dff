/* test_coeff_source.c — the seal-coefficient sources (src/core/coeff_source.c registry, coeff_trad.c,
 * coeff_vp.c; rbs/coeff_source.h) and the rotor through a source's record (src/core/rotor.c).
 *
 * References, none of them the code under test:
 *  - the registry's order against the method names of rbs/vocab.h (rbs_method_name), index = RBS_METHOD_*;
 *  - the traditional coefficients written out: Childs' K0, D0, Mf (rbs_seal_base_compute) times
 *    (1 − ε²)^−n, τ = τ0 (1 − ε)^b by pow(); their slopes by central differences of the record's own `at`;
 *  - the VP record's table against its direct evaluation (rbs_model_coeffs' path: the RBF surfaces);
 *  - a test-only third source (constant coefficients, K = 2.385 × the traditional K0 at the speed) built as a
 *    user would add one: the rotor accepts it, and its right-hand side and analytic Jacobian equal the
 *    3-mass equations with constant seal coefficients written out here (doc/method.md §3, Eq. 1). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "testvariant.h"

#include "rbs/coeff_source.h"
#include "rbs/model.h"
#include "rbs/rotor.h"
#include "rbs/seal.h"
#include "rbs/seal_model.h"
#include "rbs/vocab.h"

/* 1. The registry: one source per method, in the order of RBS_METHOD_*, named as rbs_method_name; lookups by
 * name; NULL and -1 for what is not there; every record complete. */
static void test_registry(void **st)
{
    (void)st;
    assert_int_equal(rbs_coeff_source_count(), RBS_NMETHODS);
    assert_ptr_equal(rbs_coeff_source_at(RBS_METHOD_TRAD), &rbs_coeff_source_traditional);
    assert_ptr_equal(rbs_coeff_source_at(RBS_METHOD_VP), &rbs_coeff_source_vp);
    assert_null(rbs_coeff_source_at(rbs_coeff_source_count()));
    for (size_t i = 0; i < rbs_coeff_source_count(); i++) {
        const rbs_coeff_source_type *t = rbs_coeff_source_at(i);
        assert_string_equal(t->name, rbs_method_name((int)i));
        assert_ptr_equal(rbs_coeff_source_find(t->name), t);
        assert_int_equal(rbs_coeff_source_index(t), (int)i);
        assert_int_equal(rbs_method_parse(t->name), (int)i);
        assert_non_null(t->title);
        assert_true(t->alloc && t->free && t->prepare && t->at && t->at_d && t->direct && t->describe);
        assert_true(!t->table_size == !t->table_error);
    }
    assert_ptr_equal(rbs_coeff_source_find("traditional"), &rbs_coeff_source_traditional);
    assert_ptr_equal(rbs_coeff_source_find("vp"), &rbs_coeff_source_vp);
}

/* 2. Unknown names and numbers: NULL from the lookups, RBS_EINVAL from the rotor and rbs_model_coeffs with
 * a message naming the number; VP without surfaces fails in the record's alloc with its message. */
static void test_unknown(void **st)
{
    (void)st;
    assert_null(rbs_coeff_source_find("VP"));
    assert_null(rbs_coeff_source_find("bulk-flow"));
    assert_null(rbs_coeff_source_find(""));
    assert_null(rbs_coeff_source_find(NULL));
    assert_int_equal(rbs_coeff_source_index(NULL), -1);
    rbs_model m;
    rbs_model_default(&m);
    rbs_rotor *r = (rbs_rotor *)&m; /* not NULL: the constructor must clear it */
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_NMETHODS, &err), RBS_EINVAL);
    assert_null(r);
    assert_non_null(strstr(err.msg, "method 2"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_rotor_new(&r, &m, -1, &err), RBS_EINVAL);
    assert_null(r);
    r = (rbs_rotor *)&m;
    rbs_error_clear(&err);
    assert_int_equal(rbs_rotor_new_source(&r, &m, NULL, &err), RBS_EINVAL);
    assert_null(r);
    rbs_seal_coeffs c = {2.385, 2.385, 2.385, 2.385};
    rbs_error_clear(&err);
    assert_int_equal(rbs_model_coeffs(&m, 7, 613.7, 0.3, &c, NULL, NULL, NULL, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "method 7"));
    assert_true(c.K == 2.385); /* nothing written on failure */
    /* the default model has no surfaces: vp fails in its record, by the rotor and directly */
    rbs_error_clear(&err);
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_VP, &err), RBS_EINVAL);
    assert_null(r);
    assert_non_null(strstr(err.msg, "fitted response surfaces"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_model_coeffs(&m, RBS_METHOD_VP, 613.7, 0.3, &c, NULL, NULL, NULL, &err), RBS_EINVAL);
    void *s = (void *)&m;
    rbs_error_clear(&err);
    assert_int_equal(rbs_coeff_source_vp.alloc(&m, &s, &err), RBS_EINVAL);
    assert_null(s);
    rbs_coeff_source_vp.free(NULL);
    rbs_coeff_source_traditional.free(NULL);
    rbs_rotor_free(NULL);
}

/* 3. traditional: at the prepared speed its `at` is Childs' K0, D0, Mf with the (1 − ε²) factors and
 * τ0 (1 − ε)^b, written out here; `direct` (rbs_model_coeffs) the same with its inputs (v_z, z, τ); the slopes
 * of at_d are the central differences of at; no table, never clamped. */
static void test_traditional(void **st)
{
    (void)st;
    rbs_model m;
    rbs_model_default(&m);
    m.trad.v_z = 4.7;
    m.trad.z = -0.11;
    m.trad.tau0 = 0.38;
    m.trad.b = 0.17;
    m.seal.length = 10.0e-3;
    const double W = 613.7;
    const rbs_coeff_source_type *t = &rbs_coeff_source_traditional;
    void *s = NULL;
    rbs_error err;
    assert_int_equal(t->alloc(&m, &s, &err), RBS_OK);
    assert_int_equal(t->prepare(s, W, 1, &err), RBS_OK);
    rbs_seal_base b;
    assert_int_equal(rbs_seal_base_compute(&m.seal, W, 4.7, -0.11, &b, NULL), RBS_OK);
    for (int k = 0; k < 5; k++) {
        const double eps = 0.05 + 0.2 * k + 0.0173;
        const double u = 1.0 - eps * eps;
        rbs_seal_coeffs c, d, dc, cp, cm, cd;
        assert_int_equal(t->at(s, eps, &c), 0);
        assert_double_equal(c.K, b.K0 * pow(u, -m.seal.n1), 1e-13 * c.K);
        assert_double_equal(c.D, b.D0 * pow(u, -m.seal.n2), 1e-13 * c.D);
        assert_double_equal(c.Mf, b.Mf, 1e-15 * c.Mf);
        assert_double_equal(c.tau, 0.38 * pow(1.0 - eps, 0.17), 1e-14);
        assert_int_equal(t->at_d(s, eps, &d, &dc), 0);
        assert_true(d.K == c.K && d.D == c.D && d.Mf == c.Mf && d.tau == c.tau);
        const double h = 1e-6;
        assert_int_equal(t->at(s, eps + h, &cp), 0);
        assert_int_equal(t->at(s, eps - h, &cm), 0);
        assert_double_equal(dc.K, (cp.K - cm.K) / (2 * h), 1e-7 * fabs(dc.K));
        assert_double_equal(dc.D, (cp.D - cm.D) / (2 * h), 1e-7 * fabs(dc.D));
        assert_double_equal(dc.tau, (cp.tau - cm.tau) / (2 * h), 1e-7 * fabs(dc.tau));
        assert_true(dc.Mf == 0.0);
        double in[3];
        int cl = 1;
        rbs_seal_base db;
        assert_int_equal(rbs_model_coeffs(&m, RBS_METHOD_TRAD, W, eps, &cd, &db, in, &cl, &err), RBS_OK);
        assert_true(in[0] == 4.7 && in[1] == -0.11 && cl == 0 && db.K0 == b.K0);
        assert_double_equal(cd.K, c.K, 1e-14 * c.K);
        assert_double_equal(cd.tau, c.tau, 1e-15);
    }
    char buf[512];
    t->describe(&m, buf, sizeof buf);
    assert_non_null(strstr(buf, "v_z = 4.7 m/s"));
    assert_non_null(strstr(buf, "0.38"));
    t->free(s);
}

/* 4. vp (pump-default's surfaces): the per-speed table agrees with the direct evaluation (rbs_model_coeffs)
 * to 1e-9; at_d's slopes are the central differences of at; clamped outside the sample box; a direct
 * prepare (fast = 0) has no table and gives the direct values. */
static void test_vp(void **st)
{
    (void)st;
    rbs_variant *v = test_load_variant("pump-default.ini");
    assert_non_null(v);
    const rbs_model *m = &v->model;
    assert_non_null(m->vp[0]);
    const rbs_coeff_source_type *t = &rbs_coeff_source_vp;
    void *s = NULL;
    rbs_error err;
    assert_int_equal(t->alloc(m, &s, &err), RBS_OK);
    const double W = 817.3;
    assert_int_equal(t->prepare(s, W, 1, &err), RBS_OK);
    assert_true(t->table_size(s) > 256 && t->table_error(s) < 1e-10);
    double elo, ehi, wlo, whi;
    rbs_rbf_bounds(m->vp[0], &elo, &ehi, &wlo, &whi);
    for (int k = 0; k < 7; k++) {
        const double eps = elo + (ehi - elo) * (0.0617 + 0.137 * k);
        rbs_seal_coeffs c, d, dc, cp, cm;
        assert_int_equal(t->at(s, eps, &c), 0);
        assert_int_equal(rbs_model_coeffs(m, RBS_METHOD_VP, W, eps, &d, NULL, NULL, NULL, &err), RBS_OK);
        assert_double_equal(c.K, d.K, 1e-9 * fabs(d.K));
        assert_double_equal(c.D, d.D, 1e-9 * fabs(d.D));
        assert_double_equal(c.Mf, d.Mf, 1e-9 * fabs(d.Mf));
        assert_double_equal(c.tau, d.tau, 1e-9 * fabs(d.tau));
        assert_int_equal(t->at_d(s, eps, &d, &dc), 0);
        assert_true(d.K == c.K && d.tau == c.tau);
        const double h = 1e-5;
        assert_int_equal(t->at(s, eps + h, &cp), 0);
        assert_int_equal(t->at(s, eps - h, &cm), 0);
        assert_double_equal(dc.K, (cp.K - cm.K) / (2 * h), 1e-4 * fabs(dc.K) + 1e-6 * fabs(c.K));
        assert_double_equal(dc.tau, (cp.tau - cm.tau) / (2 * h), 1e-4 * fabs(dc.tau) + 1e-8);
        assert_int_equal(t->clamped(s, eps), W / rbs_model_omega_ref(m) < wlo || W / rbs_model_omega_ref(m) > whi);
    }
    if (ehi < 0.99)
        assert_int_equal(t->clamped(s, 0.5 * (ehi + 1.0)), 1);
    /* a speed above the box: clamped at every ε */
    assert_int_equal(t->prepare(s, 1.7 * whi * rbs_model_omega_ref(m), 1, &err), RBS_OK);
    assert_int_equal(t->clamped(s, 0.5 * (elo + ehi)), 1);
    /* direct: no table, the direct values exactly */
    assert_int_equal(t->prepare(s, W, 0, &err), RBS_OK);
    assert_int_equal(t->table_size(s), 0);
    rbs_seal_coeffs c, d;
    const double eps = elo + 0.3917 * (ehi - elo);
    assert_int_equal(t->at(s, eps, &c), 0);
    assert_int_equal(rbs_model_coeffs(m, RBS_METHOD_VP, W, eps, &d, NULL, NULL, NULL, &err), RBS_OK);
    assert_double_equal(c.K, d.K, 1e-13 * fabs(d.K));
    char buf[512];
    t->describe(m, buf, sizeof buf);
    assert_non_null(strstr(buf, "RBF surfaces"));
    t->free(s);
    test_free_variant(v);
}

/* 4b. The VP table cache (issue 24): a state of a model carrying a cache copies the table another state of
 * that model built at the same speed (hits counted) instead of building it, and gives the same bits as a
 * state without the cache (at and at_d memcmp-equal at 23 ε across the box, the ends included; the table's
 * size and measured error equal); two speeds, the second state visiting them in the other order; a copy of
 * the model that carries the pointer is not served (its own build, no hit). */
static void expect_same_vp(const rbs_coeff_source_type *t, void *a, void *b, double elo, double ehi)
{
    assert_int_equal(t->table_size(a), t->table_size(b));
    assert_true(t->table_error(a) == t->table_error(b));
    for (int k = 0; k <= 22; k++) {
        const double eps = k == 22 ? ehi : elo + (ehi - elo) * (0.0437 * k);
        rbs_seal_coeffs ca, cb, da, db, ea, eb;
        assert_int_equal(t->at(a, eps, &ca), 0);
        assert_int_equal(t->at(b, eps, &cb), 0);
        assert_memory_equal(&ca, &cb, sizeof ca);
        assert_int_equal(t->at_d(a, eps, &da, &ea), 0);
        assert_int_equal(t->at_d(b, eps, &db, &eb), 0);
        assert_memory_equal(&da, &db, sizeof da);
        assert_memory_equal(&ea, &eb, sizeof ea);
    }
}

static void test_vp_cache(void **st)
{
    (void)st;
    rbs_variant *v = test_load_variant("pump-default.ini");
    assert_non_null(v);
    assert_null(v->model.vp_cache);
    rbs_model mc = v->model, other;
    rbs_error err;
    assert_int_equal(rbs_vp_cache_new(&mc.vp_cache, &mc, &err), RBS_OK);
    other = mc; /* carries the pointer, but is not the model the cache serves */
    const rbs_coeff_source_type *t = &rbs_coeff_source_vp;
    double elo, ehi, wlo, whi;
    rbs_rbf_bounds(mc.vp[0], &elo, &ehi, &wlo, &whi);
    void *ref = NULL, *a = NULL, *b = NULL, *o = NULL;
    assert_int_equal(t->alloc(&v->model, &ref, &err), RBS_OK);
    assert_int_equal(t->alloc(&mc, &a, &err), RBS_OK);
    assert_int_equal(t->alloc(&mc, &b, &err), RBS_OK);
    assert_int_equal(t->alloc(&other, &o, &err), RBS_OK);
    const double W1 = 817.3, W2 = 1387.65;
    assert_int_equal(t->prepare(a, W1, 1, &err), RBS_OK);
    assert_int_equal(t->prepare(a, W2, 1, &err), RBS_OK);
    assert_int_equal(rbs_vp_cache_size(mc.vp_cache), 2);
    assert_int_equal(rbs_vp_cache_hits(mc.vp_cache), 0);
    assert_int_equal(t->prepare(b, W2, 1, &err), RBS_OK); /* hit */
    assert_int_equal(t->prepare(ref, W2, 1, &err), RBS_OK);
    assert_int_equal(rbs_vp_cache_hits(mc.vp_cache), 1);
    expect_same_vp(t, b, ref, elo, ehi);
    expect_same_vp(t, a, ref, elo, ehi); /* the builder's own table as well */
    assert_int_equal(t->prepare(b, W1, 1, &err), RBS_OK); /* hit, from a state holding another speed's table */
    assert_int_equal(t->prepare(ref, W1, 1, &err), RBS_OK);
    assert_int_equal(rbs_vp_cache_hits(mc.vp_cache), 2);
    expect_same_vp(t, b, ref, elo, ehi);
    assert_int_equal(t->prepare(o, W1, 1, &err), RBS_OK); /* not served: built */
    assert_int_equal(rbs_vp_cache_hits(mc.vp_cache), 2);
    assert_int_equal(rbs_vp_cache_size(mc.vp_cache), 2);
    expect_same_vp(t, o, ref, elo, ehi);
    assert_int_equal(t->prepare(b, W1, 0, &err), RBS_OK); /* direct: no table, the cache not read */
    assert_int_equal(t->table_size(b), 0);
    assert_int_equal(rbs_vp_cache_hits(mc.vp_cache), 2);
    t->free(ref), t->free(a), t->free(b), t->free(o);
    rbs_vp_cache_free(mc.vp_cache);
    rbs_vp_cache_free(NULL);
    test_free_variant(v);
}

/* ---- a test-only third source, as a user would add one (one file with this record; one registry line to
 * name it in a variant): constant coefficients at each speed, K = 2.385 K0 of the traditional constants at
 * that speed, D = D0, Mf, τ = τ0, whatever ε; slopes zero. ---- */
#define CONST_FACTOR 2.385
typedef struct const_state {
    const rbs_model *m;
    rbs_seal_coeffs c;
} const_state;
static int const_alloc(const rbs_model *m, void **state, rbs_error *err)
{
    const_state *s = calloc(1, sizeof *s);
    *state = s;
    if (!s)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    s->m = m;
    return RBS_OK;
}
static void const_free(void *state) { free(state); }
static int const_coeffs(const rbs_model *m, double omega, rbs_seal_coeffs *c, rbs_seal_base *b, rbs_error *err)
{
    int st = rbs_model_seal_base(m, omega, m->trad.v_z, m->trad.z, b, err);
    if (st != RBS_OK)
        return st;
    *c = (rbs_seal_coeffs){CONST_FACTOR * b->K0, b->D0, b->Mf, m->trad.tau0};
    return RBS_OK;
}
static int const_prepare(void *state, double omega, int fast, rbs_error *err)
{
    (void)fast;
    const_state *s = state;
    rbs_seal_base b;
    return const_coeffs(s->m, omega, &s->c, &b, err);
}
static int const_at(const void *state, double eps, rbs_seal_coeffs *c)
{
    (void)eps;
    *c = ((const const_state *)state)->c;
    return 0;
}
static int const_at_d(const void *state, double eps, rbs_seal_coeffs *c, rbs_seal_coeffs *dc)
{
    *dc = (rbs_seal_coeffs){0.0, 0.0, 0.0, 0.0};
    return const_at(state, eps, c);
}
static int const_direct(const rbs_model *m, double omega, double eps, rbs_seal_coeffs *c, rbs_seal_base *b,
                        double in[3], int *clamped, rbs_error *err)
{
    (void)eps;
    rbs_seal_base bb;
    int st = const_coeffs(m, omega, c, &bb, err);
    if (b)
        memset(b, 0, sizeof *b);
    if (in)
        in[0] = in[1] = in[2] = NAN;
    if (clamped)
        *clamped = 0;
    return st;
}
static void const_describe(const rbs_model *m, char *buf, size_t len)
{
    (void)m;
    snprintf(buf, len, "constant coefficients, K = %g K0", CONST_FACTOR);
}
static const rbs_coeff_source_type CONST_SOURCE = {
    .name = "constant", .title = "test: constant coefficients", .alloc = const_alloc, .free = const_free,
    .prepare = const_prepare, .at = const_at, .at_d = const_at_d, .clamped = NULL, .table_size = NULL,
    .table_error = NULL, .direct = const_direct, .describe = const_describe,
};

/* 5. The rotor accepts the third source: not registered (method -1), its coefficients are what the rotor's
 * seal sees at any ε, and at a displaced state (unbalance off) the right-hand side and the analytic
 * Jacobian's disk rows are the 3-mass equations with constant coefficients written out here:
 *   m1' ẍ1 = −d1 ẋ1 − k1 (x1 − x2) − k2 (x1 − x3) − (kd x1 + kc y1) − (D ẋ1 + cc ẏ1),  m1' = m1 + Mf
 *   m1' ÿ1 = −m1 g − d1 ẏ1 − k1 (y1 − y2) − k2 (y1 − y3) − (−kc x1 + kd y1) − (−cc ẋ1 + D ẏ1)
 *   kd = K − Mf Ω² τ², kc = Ω D τ, cc = 2 Mf Ω τ, with K = 2.385 × the traditional rotor's K at ε = 0. */
static void test_third_source(void **st)
{
    (void)st;
    rbs_model m;
    rbs_model_default(&m);
    m.seal.length = 10.0e-3;
    rbs_rotor *r = NULL, *tr = NULL;
    rbs_error err;
    const double W = 917.3;
    assert_int_equal(rbs_rotor_new_source(&r, &m, &CONST_SOURCE, &err), RBS_OK);
    assert_int_equal(rbs_rotor_method(r), -1);
    assert_ptr_equal(rbs_rotor_source(r), &CONST_SOURCE);
    assert_int_equal(rbs_rotor_set_speed(r, W, 1, &err), RBS_OK);
    assert_int_equal(rbs_rotor_new(&tr, &m, RBS_METHOD_TRAD, &err), RBS_OK);
    assert_ptr_equal(rbs_rotor_source(tr), &rbs_coeff_source_traditional);
    assert_int_equal(rbs_rotor_method(tr), RBS_METHOD_TRAD);
    assert_int_equal(rbs_rotor_set_speed(tr, W, 1, &err), RBS_OK);
    rbs_seal_coeffs c0, ct, c;
    assert_int_equal(rbs_rotor_seal_at(tr, 0.0, &ct), 0);
    assert_int_equal(rbs_rotor_seal_at(r, 0.0, &c0), 0);
    assert_double_equal(c0.K, CONST_FACTOR * ct.K, 1e-15 * c0.K);
    assert_true(c0.D == ct.D && c0.Mf == ct.Mf && c0.tau == m.trad.tau0 && c0.Mf > 0.0);
    assert_int_equal(rbs_rotor_seal_at(r, 0.61, &c), 0);
    assert_true(c.K == c0.K && c.D == c0.D && c.Mf == c0.Mf && c.tau == c0.tau);
    assert_int_equal(rbs_rotor_table_size(r), 0);
    assert_true(rbs_rotor_table_error(r) == 0.0);
    /* the direct evaluation of the record agrees */
    rbs_seal_coeffs cd;
    assert_int_equal(CONST_SOURCE.direct(&m, W, 0.61, &cd, NULL, NULL, NULL, &err), RBS_OK);
    assert_true(cd.K == c0.K);

    const rbs_rotor_params *p = &m.rotor;
    const double C = m.seal.clearance, cb = m.bearing.clearance;
    const double y[RBS_NSTATE] = {0.213 * C, -0.131 * C, 0.05 * cb, -0.32 * cb, 0.04 * cb, -0.29 * cb,
                                  0.03 * C * W, 0.05 * C * W, 0.01 * cb * W, -0.02 * cb * W, 0.02 * cb * W,
                                  0.011 * cb * W};
    assert_int_equal(rbs_rotor_clamped(r, y), 0);
    rbs_rotor_set_unbalance(r, 0);
    double f[RBS_NSTATE];
    assert_int_equal(rbs_rotor_rhs(0.0, y, f, r), 0);
    const double K = c0.K, D = c0.D, Mf = c0.Mf, tau = c0.tau;
    const double kd = K - Mf * W * W * tau * tau, kc = W * D * tau, cc = 2.0 * Mf * W * tau, m1 = p->m1 + Mf;
    const double X1 = y[0], Y1 = y[1], U1 = y[6], V1 = y[7];
    const double a6 = (-p->d1 * U1 - p->k1 * (X1 - y[2]) - p->k2 * (X1 - y[4]) - (kd * X1 + kc * Y1) -
                       (D * U1 + cc * V1)) / m1;
    const double a7 = (-p->m1 * p->g - p->d1 * V1 - p->k1 * (Y1 - y[3]) - p->k2 * (Y1 - y[5]) -
                       (-kc * X1 + kd * Y1) - (-cc * U1 + D * V1)) / m1;
    assert_double_equal(f[6], a6, 1e-12 * fabs(a6));
    assert_double_equal(f[7], a7, 1e-12 * fabs(a7));
    for (int i = 0; i < 6; i++)
        assert_true(f[i] == y[6 + i]);
    /* the seal force through the rotor: the constant-coefficient Eq. (1) */
    double Fx, Fy;
    assert_int_equal(rbs_rotor_seal_force(r, X1, Y1, U1, V1, &Fx, &Fy), 0);
    assert_double_equal(Fx, -(kd * X1 + kc * Y1) - (D * U1 + cc * V1), 1e-12 * fabs(Fx));
    assert_double_equal(Fy, -(-kc * X1 + kd * Y1) - (-cc * U1 + D * V1), 1e-12 * fabs(Fy));
    /* analytic Jacobian: the disk rows with no ε slope */
    double J[RBS_NSTATE * RBS_NSTATE], Jd[RBS_NSTATE * RBS_NSTATE];
    assert_int_equal(rbs_rotor_jacobian_analytic(0.0, y, J, r), 0);
    const double *r6 = J + 6 * RBS_NSTATE, *r7 = J + 7 * RBS_NSTATE;
    const double e6[8] = {(-p->k1 - p->k2 - kd) / m1, -kc / m1, p->k1 / m1, 0.0, p->k2 / m1, 0.0,
                          (-p->d1 - D) / m1, -cc / m1};
    const double e7[8] = {kc / m1, (-p->k1 - p->k2 - kd) / m1, 0.0, p->k1 / m1, 0.0, p->k2 / m1, cc / m1,
                          (-p->d1 - D) / m1};
    for (int k = 0; k < 8; k++) {
        assert_double_equal(r6[k], e6[k], 1e-12 * fabs(e6[k]));
        assert_double_equal(r7[k], e7[k], 1e-12 * fabs(e7[k]));
    }
    /* and the whole of it against the rotor's central differences of the same right-hand side */
    assert_int_equal(rbs_rotor_jacobian(r, y, Jd, &err), RBS_OK);
    double scale = 0.0;
    for (int i = 0; i < RBS_NSTATE * RBS_NSTATE; i++)
        scale = fmax(scale, fabs(Jd[i]));
    for (int i = 0; i < RBS_NSTATE * RBS_NSTATE; i++)
        if (fabs(J[i] - Jd[i]) > 2e-5 * fabs(Jd[i]) + 1e-9 * scale)
            fail_msg("J[%d][%d]: analytic %.10g, differences %.10g", i / RBS_NSTATE, i % RBS_NSTATE, J[i], Jd[i]);
    /* the traditional rotor at the same state differs (K(ε) and τ(ε), not the constants) */
    double ft[RBS_NSTATE];
    rbs_rotor_set_unbalance(tr, 0);
    assert_int_equal(rbs_rotor_rhs(0.0, y, ft, tr), 0);
    assert_true(fabs(ft[6] - f[6]) > 1e-3 * fabs(f[6]));
    rbs_rotor_free(r);
    rbs_rotor_free(tr);
    rbs_model_release(&m);
}

TEST_MAIN(cmocka_unit_test(test_registry), cmocka_unit_test(test_unknown), cmocka_unit_test(test_traditional),
          cmocka_unit_test(test_vp), cmocka_unit_test(test_vp_cache), cmocka_unit_test(test_third_source))
