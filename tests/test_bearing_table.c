/* test_bearing_table.c — [bearing] model = table (src/core/bearing_table.c) and the bearing model registry
 * (src/core/bearing_model.c).
 *
 * References, none of them the code under test:
 *  - linear interpolation written out: exact at the rows, (1 − s) a + s b between, s = (Ω − Ω_i)/(Ω_i+1 − Ω_i);
 *  - the force F = −K q − C q̇ of linear bearings, written out, and its derivatives (the coefficients);
 *  - the natural frequencies of the 3-mass rotor on constant isotropic bearings (kb, no damping, no seal,
 *    k1 = k2 = k, m2 = m3 = mj), by hand: the antisymmetric mode ω² = (k + kb)/mj and the symmetric pair,
 *    roots of λ² − λ (2k/m1 + (k + kb)/mj) + 2 k kb/(m1 mj) = 0; for mj → 0 the first is the Jeffcott
 *    rotor's √(k_eff/m1) with k_eff = 2 k kb / (k + kb) (the shaft's 2k in series with the bearings' 2kb);
 *  - Capone's record (bearing.c) against the functions it wraps (the default model, byte-identical results). */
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

#include "rbs/seal_model.h"
#include "rbs/bearing.h"
#include "rbs/bearing_model.h"
#include "rbs/bearing_table.h"
#include "rbs/criteria.h"
#include "rbs/model.h"
#include "rbs/result.h"
#include "rbs/rotor.h"
#include "rbs/stability.h"

/* A table of n rows at the given speeds whose coefficient q of row i is f(q, speed). */
static rbs_bearing_table *make_table(size_t n, const double *speed, double (*f)(int q, double w))
{
    rbs_bearing_table *t = NULL;
    assert_int_equal(rbs_bearing_table_new(&t, n, NULL), RBS_OK);
    for (size_t i = 0; i < n; i++) {
        t->speed[i] = speed[i];
        t->line[i] = (long)i + 3;
        for (int q = 0; q < 8; q++)
            t->kc[8 * i + (size_t)q] = f(q, speed[i]);
    }
    snprintf(t->file, sizeof t->file, "t.csv");
    return t;
}

static double wavy(int q, double w) { return (q + 1.385) * 1e5 * (1.0 + 0.3 * sin(0.0113 * w * (q + 1))); }

static void test_interpolation(void **st)
{
    (void)st;
    const double sp[5] = {95.3, 240.7, 512.25, 880.0, 1603.9};
    rbs_bearing_table *t = make_table(5, sp, wavy);
    double kc[8];
    for (size_t i = 0; i < 5; i++) { /* exact at every row */
        assert_int_equal(rbs_bearing_table_at(t, sp[i], kc, NULL), RBS_OK);
        for (int q = 0; q < 8; q++)
            assert_true(kc[q] == t->kc[8 * i + (size_t)q]);
    }
    for (size_t i = 0; i + 1 < 5; i++) /* linear between: the written-out interpolant */
        for (int k = 1; k < 7; k++) {
            const double s = k / 7.0 + 0.0137, w = sp[i] + s * (sp[i + 1] - sp[i]);
            const double sw = (w - sp[i]) / (sp[i + 1] - sp[i]);
            assert_int_equal(rbs_bearing_table_at(t, w, kc, NULL), RBS_OK);
            for (int q = 0; q < 8; q++) {
                const double a = t->kc[8 * i + (size_t)q], b = t->kc[8 * (i + 1) + (size_t)q];
                assert_double_equal(kc[q], a + sw * (b - a), 1e-9 * fabs(a));
            }
        }
    /* outside the range: an error naming the file, the rows' lines and the speed */
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_bearing_table_at(t, 95.2, kc, &err), RBS_EINVAL);
    assert_contains(err.msg, "t.csv:3-7:", "95.2 rad/s", "outside", "95.3 .. 1603.9 rad/s");
    rbs_error_clear(&err);
    assert_int_equal(rbs_bearing_table_at(t, 1604.0, kc, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_bearing_table_at(t, NAN, kc, &err), RBS_EINVAL);
    rbs_bearing_table_free(t);
    rbs_bearing_table_free(NULL);
}

static rbs_model table_model(rbs_bearing_table *t, double clearance)
{
    rbs_model m;
    rbs_model_default(&m);
    m.bearing.type = rbs_bearing_type_find("table");
    assert_non_null(m.bearing.type);
    m.bearing.clearance = clearance;
    m.bearing.data = t;
    snprintf(m.bearing.text, sizeof m.bearing.text, "%s", t->file);
    return m;
}

/* The record's force, Jacobian and coefficients against F = −K q − C q̇ written out. */
static void test_record(void **st)
{
    (void)st;
    const double sp[3] = {100.0, 700.0, 1500.0};
    rbs_model m = table_model(make_table(3, sp, wavy), 1.385e-4);
    const rbs_bearing_type *bt = m.bearing.type;
    assert_string_equal(bt->name, "table");
    void *s = bt->alloc(&m.bearing);
    assert_non_null(s);
    const double w = 612.4;
    assert_int_equal(bt->prepare(s, w, NULL), RBS_OK);
    double kc[8];
    assert_int_equal(rbs_bearing_table_at(m.bearing.data, w, kc, NULL), RBS_OK);
    const double X = 2.3e-5, Y = -4.1e-5, U = 1.7e-3, V = -0.9e-3;
    double Fx, Fy, dx[4], dy[4], K[4], C[4];
    assert_int_equal(bt->force(s, X, Y, U, V, &Fx, &Fy), 0);
    assert_double_equal(Fx, -(kc[0] * X + kc[1] * Y) - (kc[4] * U + kc[5] * V), 1e-12 * fabs(Fx));
    assert_double_equal(Fy, -(kc[2] * X + kc[3] * Y) - (kc[6] * U + kc[7] * V), 1e-12 * fabs(Fy));
    assert_int_equal(bt->force_jac(s, X, Y, U, V, &Fx, &Fy, dx, dy), 0);
    assert_int_equal(bt->linear_coefficients(s, X, Y, K, C), RBS_OK);
    for (int j = 0; j < 2; j++) {
        assert_true(dx[j] == -kc[j] && dy[j] == -kc[2 + j] && dx[2 + j] == -kc[4 + j] && dy[2 + j] == -kc[6 + j]);
        assert_true(K[j] == kc[j] && K[2 + j] == kc[2 + j] && C[j] == kc[4 + j] && C[2 + j] == kc[6 + j]);
    }
    /* the central differences of the shared helper agree with the exact coefficients of a linear force */
    double Kd[4], Cd[4];
    assert_int_equal(rbs_bearing_coeffs_by_differences(bt->force, s, m.bearing.clearance, w, X, Y, Kd, Cd), RBS_OK);
    for (int j = 0; j < 4; j++) {
        assert_double_equal(Kd[j], K[j], 1e-7 * fabs(K[j]));
        assert_double_equal(Cd[j], C[j], 1e-7 * fabs(C[j]));
    }
    /* the static guess carries the load: −K q = (0, W) */
    double gx, gy;
    bt->static_guess(s, 2.25, &gx, &gy);
    assert_double_equal(-(kc[0] * gx + kc[1] * gy), 0.0, 1e-9);
    assert_double_equal(-(kc[2] * gx + kc[3] * gy), 2.25, 1e-9);
    bt->static_guess(s, 2250.0, &gx, &gy); /* a load the clearance cannot take: kept at half of it */
    assert_double_equal(hypot(gx, gy), 0.5 * 1.385e-4, 1e-15);
    /* contact at the clearance, as the film model */
    assert_int_equal(bt->force(s, 1.385e-4, 0.0, 0.0, 0.0, &Fx, &Fy), 1);
    assert_true(Fx == 0.0 && Fy == 0.0);
    assert_int_not_equal(bt->linear_coefficients(s, 0.0, -1.4e-4, K, C), RBS_OK);
    /* outside the table: prepare fails naming the file */
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(bt->prepare(s, 1500.5, &err), RBS_EINVAL);
    assert_contains(err.msg, "t.csv", "1500.5 rad/s");
    char d[512];
    bt->describe(&m.bearing, d, sizeof d);
    assert_contains(d, "t.csv", "3 rows", "100 .. 1500 rad/s");
    double lo, hi;
    bt->speed_range(&m.bearing, &lo, &hi);
    assert_true(lo == 100.0 && hi == 1500.0);
    bt->free(s);
    bt->free(NULL);
    rbs_model_release(&m);
    assert_null(m.bearing.data);
}

static double kb_iso, cb_iso;
static double isotropic(int q, double w)
{
    (void)w;
    return q == 0 || q == 3 ? kb_iso : q == 4 || q == 7 ? cb_iso : 0.0;
}

/* The linear analysis of a dry rotor on constant isotropic table bearings: its natural frequencies are the
 * 3-mass rotor's by hand; the lowest tends to the Jeffcott √(k_eff/m1) as the journals get light. */
static void test_jeffcott_critical(void **st)
{
    (void)st;
    const double sp[2] = {50.0, 2000.0};
    const double mjs[2] = {2.385, 0.002385};
    for (int c = 0; c < 2; c++) {
        kb_iso = 3.117e6;
        cb_iso = 0.0;
        rbs_model m = table_model(make_table(2, sp, isotropic), 1.2e-4);
        m.seal.type = &rbs_seal_type_none;
        m.rotor.m1 = 23.7;
        m.rotor.m2 = m.rotor.m3 = mjs[c];
        m.rotor.k1 = m.rotor.k2 = 0.4517e6;
        m.rotor.d1 = m.rotor.d2 = m.rotor.d3 = 0.0;
        m.rotor.e1 = 0.0;
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, &err), RBS_OK);
        assert_int_equal(rbs_rotor_set_speed(r, 431.9, 1, &err), RBS_OK);
        rbs_modes md;
        assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
        const double k = m.rotor.k1, kb = kb_iso, m1 = m.rotor.m1, mj = mjs[c];
        const double b = 2 * k / m1 + (k + kb) / mj, q = 2 * k * kb / (m1 * mj);
        const double l1 = (b - sqrt(b * b - 4 * q)) / 2, l2 = (b + sqrt(b * b - 4 * q)) / 2;
        const double want[3] = {sqrt(l1), sqrt((k + kb) / mj), sqrt(l2)};
        /* each mode twice (x and y); the stored frequencies ascend */
        double lo = INFINITY;
        for (size_t i = 0; i < md.n; i++)
            lo = fmin(lo, md.wd[i]);
        assert_double_equal(lo, want[0], 1e-6 * want[0]);
        for (int w = 0; w < 3 && c == 0; w++) {
            int found = 0;
            for (size_t i = 0; i < md.n; i++)
                found += fabs(md.wd[i] - want[w]) <= 1e-6 * want[w];
            if (found < 1 || md.n < 6)
                fail_msg("mode %.10g rad/s not found (%zu modes)", want[w], md.n);
        }
        if (c == 1) { /* the Jeffcott limit */
            const double keff = 2 * k * kb / (k + kb);
            assert_double_equal(lo, sqrt(keff / m1), 1e-3 * sqrt(keff / m1));
        }
        /* the linear coefficients of the criteria are the table's */
        rbs_linear_coeffs lc;
        assert_int_equal(rbs_criteria_linear_coeffs(r, &lc, &err), RBS_OK);
        assert_true(lc.brg_K[0][0] == kb && lc.brg_K[1][3] == kb && lc.brg_K[0][1] == 0.0 && lc.brg_C[0][0] == 0.0);
        /* the equilibrium carries the weight: each journal sits where kb·Y carries its share */
        double eq[12], res;
        assert_int_equal(rbs_rotor_equilibrium(r, eq, &res, &err), RBS_OK);
        const double Wj = (mj + m1 / 2) * m.rotor.g;
        assert_double_equal(eq[3], -Wj / kb, 1e-9 * Wj / kb);
        rbs_rotor_free(r);
        rbs_model_release(&m);
    }
}

/* The onset of instability under the table's cross-coupling: a Jeffcott rotor (light journals) whose
 * bearings add kxy = −kyx = Q loses stability at Q0 ≈ c ω_n (rbs/stability.h: Q0 = c √(k/m)); here the
 * least-damped mode's decrement changes sign between 0.9 and 1.1 of the estimate in series. */
static double q_cc;
static double cross(int q, double w)
{
    (void)w;
    return q == 0 || q == 3 ? kb_iso : q == 1 ? q_cc : q == 2 ? -q_cc : q == 4 || q == 7 ? cb_iso : 0.0;
}

static void test_cross_coupling_onset(void **st)
{
    (void)st;
    const double sp[2] = {50.0, 2000.0};
    /* rigid-ish shaft, the bearings carry stiffness, damping and the cross-coupling: the rotor is a Jeffcott
     * rotor of mass m1 + 2 mj on 2 kb, 2 cb, 2 Q: onset at 2Q = 2cb ω_n */
    kb_iso = 2.3e6;
    cb_iso = 412.5;
    const double m1 = 23.7, mj = 1e-3, ktot = 2 * kb_iso, mt = m1 + 2 * mj;
    const double q0 = cb_iso * sqrt(ktot / mt);
    for (int side = -1; side <= 1; side += 2) {
        q_cc = q0 * (1.0 + 0.1 * side);
        rbs_model m = table_model(make_table(2, sp, cross), 1.2e-4);
        m.seal.type = &rbs_seal_type_none;
        m.rotor.m1 = m1;
        m.rotor.m2 = m.rotor.m3 = mj;
        m.rotor.k1 = m.rotor.k2 = 4.5e9; /* rigid shaft */
        m.rotor.d1 = m.rotor.d2 = m.rotor.d3 = 0.0;
        m.rotor.g = 0.0;
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, &err), RBS_OK);
        assert_int_equal(rbs_rotor_set_speed(r, 500.0, 1, &err), RBS_OK);
        rbs_modes md;
        assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
        if (side < 0)
            assert_true(md.max_re < 0.0);
        else
            assert_true(md.max_re > 0.0);
        rbs_rotor_free(r);
        rbs_model_release(&m);
    }
}

/* The Lyapunov tangent's J·w (rbs_rotor_jvp) on a table bearing is the table's: equal to the analytic
 * Jacobian's product (which goes through the record's force_jac) to rounding, with every coefficient
 * non-zero and speed-dependent, the seal on; a JVP that took Capone's film instead differs at O(1). */
static void test_jvp_table(void **st)
{
    (void)st;
    const double sp[3] = {50.0, 700.0, 2000.0};
    rbs_model m = table_model(make_table(3, sp, wavy), 1.2e-4);
    rbs_rotor *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, &err), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(r, 777.7, 1, &err), RBS_OK);
    const double C = m.seal.clearance, Cb = m.bearing.clearance;
    const double y[12] = {0.213 * C, -0.117 * C, 0.31 * Cb, -0.27 * Cb, -0.19 * Cb, 0.23 * Cb,
                          0.0413 * C * 777.7, -0.037 * C * 777.7, 0.051 * Cb * 777.7, 0.029 * Cb * 777.7,
                          -0.044 * Cb * 777.7, 0.018 * Cb * 777.7};
    double w[12], J[144], Jw[12];
    for (int k = 0; k < 12; k++)
        w[k] = (k < 6 ? (k < 2 ? C : Cb) : (k < 8 ? C : Cb) * 777.7) * (0.385 + 0.1 * k) * (k % 2 ? -1.0 : 1.0);
    const double t = 0.00271;
    assert_int_equal(rbs_rotor_jacobian_analytic(t, y, J, r), 0);
    assert_int_equal(rbs_rotor_jvp(t, y, w, Jw, r), 0);
    for (int i = 0; i < 12; i++) {
        double mw = 0.0, am = 0.0;
        for (int k = 0; k < 12; k++) {
            mw += J[i * 12 + k] * w[k];
            am += fabs(J[i * 12 + k] * w[k]);
        }
        if (!(fabs(Jw[i] - mw) <= 1e-12 * am + 1e-300))
            fail_msg("jvp row %d: %.17g, J w %.17g (|J||w| %.3g)", i, Jw[i], mw, am);
    }
    rbs_rotor_free(r);
    rbs_model_release(&m);
}

/* The registry and the default: capone first, both found by name, an unknown name NULL; Capone's record
 * gives exactly what the functions it wraps give (so the default's results stay byte-identical). */
static void test_registry_and_capone(void **st)
{
    (void)st;
    assert_true(rbs_bearing_type_count() >= 2);
    assert_ptr_equal(rbs_bearing_type_at(0), &rbs_bearing_type_capone);
    assert_ptr_equal(rbs_bearing_type_find("capone"), &rbs_bearing_type_capone);
    assert_ptr_equal(rbs_bearing_type_find("table"), &rbs_bearing_type_table);
    assert_null(rbs_bearing_type_find("tilting-pad"));
    assert_null(rbs_bearing_type_find(NULL));
    assert_null(rbs_bearing_type_at(rbs_bearing_type_count()));
    assert_ptr_equal(rbs_bearing_params_type(NULL), &rbs_bearing_type_capone);
    for (size_t i = 0; i < rbs_bearing_type_count(); i++) {
        const rbs_bearing_type *t = rbs_bearing_type_at(i);
        assert_non_null(rbs_bearing_type_param(t, "clearance")); /* every model's: scales, contact, amplitude */
        assert_null(rbs_bearing_type_param(t, "no-such-key"));
        assert_true(t->alloc && t->free && t->prepare && t->force && t->force_jac && t->linear_coefficients &&
                    t->load_scale && t->static_guess && t->describe && t->speed_range);
    }
    rbs_model m;
    rbs_model_default(&m);
    const rbs_bearing_type *bt = rbs_bearing_params_type(&m.bearing);
    assert_ptr_equal(bt, &rbs_bearing_type_capone);
    void *s = bt->alloc(&m.bearing);
    const double w = 733.3, X = 1.9e-5, Y = -3.4e-5, U = 2.1e-3, V = 0.7e-3;
    assert_int_equal(bt->prepare(s, w, NULL), RBS_OK);
    double Fx, Fy, Gx, Gy, dx[4], dy[4], ex[4], ey[4], K[4], C[4], K2[4], C2[4];
    assert_int_equal(bt->force(s, X, Y, U, V, &Fx, &Fy), 0);
    assert_int_equal(rbs_bearing_force(&m.bearing, w, X, Y, U, V, &Gx, &Gy), 0);
    assert_true(Fx == Gx && Fy == Gy);
    assert_int_equal(bt->force_jac(s, X, Y, U, V, &Fx, &Fy, dx, dy), 0);
    assert_int_equal(rbs_bearing_force_jac(&m.bearing, w, X, Y, U, V, &Gx, &Gy, ex, ey), 0);
    assert_true(memcmp(dx, ex, sizeof dx) == 0 && memcmp(dy, ey, sizeof dy) == 0);
    assert_int_equal(bt->linear_coefficients(s, X, Y, K, C), RBS_OK);
    assert_int_equal(rbs_criteria_bearing_coeffs(&m.bearing, w, X, Y, K2, C2), RBS_OK);
    assert_true(memcmp(K, K2, sizeof K) == 0 && memcmp(C, C2, sizeof C) == 0);
    assert_true(bt->load_scale(s) == rbs_bearing_scale(&m.bearing, w));
    /* the Ocvirk start carries the load on the static film: its vertical force matches it to the
     * short-bearing formula's accuracy (the full film force at zero velocity) */
    double gx, gy;
    bt->static_guess(s, 97.5, &gx, &gy);
    assert_int_equal(bt->force(s, gx, gy, 0, 0, &Fx, &Fy), 0);
    assert_double_equal(Fy, 97.5, 0.2 * 97.5);
    char d[512];
    bt->describe(&m.bearing, d, sizeof d);
    assert_contains(d, "Capone", "0.025 m", "0.018 Pa s");
    bt->free(s);
    rbs_model_release(&m);
}

TEST_MAIN(cmocka_unit_test(test_interpolation), cmocka_unit_test(test_record),
          cmocka_unit_test(test_jeffcott_critical), cmocka_unit_test(test_cross_coupling_onset), cmocka_unit_test(test_jvp_table),
          cmocka_unit_test(test_registry_and_capone))
