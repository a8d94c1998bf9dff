/* test_seal_model.c — the seal model interface (src/core/seal_model.c), its records muszynska (src/core/seal.c)
 * and none (src/core/seal_none.c), and the rotor through a record (src/core/rotor.c).
 *
 * References, none of them the code under test:
 *  - Eq. (1) as the linear map F = −[kd kc; −kc kd] q − [D cc; −cc D] q̇ (kd = K − Mf Ω² τ², kc = Ω D τ,
 *    cc = 2 Mf Ω τ) written out here, and rbs_seal_force (the function the record wraps);
 *  - the Jacobian of F(q, q̇; c(ε)) with ε = |q|/C by central differences of the composite force, the
 *    coefficients' ε-dependence taken from Childs' formulas (rbs_seal_coeffs_eval, traditional τ);
 *  - the rotor's analytic Jacobian and J·w against its central-difference Jacobian (rbs_rotor_jacobian): the
 *    default and the dry rotor (the inline rows) and a test-only model (its rows from the record's force_jac). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#include "rbs/model.h"
#include "rbs/rotor.h"
#include "rbs/samples.h"
#include "rbs/seal.h"
#include "rbs/seal_model.h"

/* 1. The registry: the default first, lookups by name and key, NULL for what is not there. */
static void test_registry(void **st)
{
    (void)st;
    assert_true(rbs_seal_type_count() >= 2);
    assert_ptr_equal(rbs_seal_type_at(0), &rbs_seal_type_muszynska);
    assert_null(rbs_seal_type_at(rbs_seal_type_count()));
    assert_ptr_equal(rbs_seal_type_find("none"), &rbs_seal_type_none);
    assert_ptr_equal(rbs_seal_type_find("muszynska"), &rbs_seal_type_muszynska);
    assert_null(rbs_seal_type_find("Muszynska"));
    assert_null(rbs_seal_type_find("bulk-flow"));
    assert_null(rbs_seal_type_find(NULL));
    rbs_seal_params p;
    rbs_seal_params_default(&p);
    assert_ptr_equal(rbs_seal_params_type(&p), &rbs_seal_type_muszynska);
    assert_ptr_equal(rbs_seal_params_type(NULL), &rbs_seal_type_muszynska);
    p.type = &rbs_seal_type_none;
    assert_ptr_equal(rbs_seal_params_type(&p), &rbs_seal_type_none);
    const rbs_model_param *n1 = rbs_seal_type_param(&rbs_seal_type_muszynska, "n1");
    assert_non_null(n1);
    assert_int_equal(n1->kind, RBS_PARAM_NUMBER);
    /* the parameter table's offsets reach the struct's fields */
    p.n1 = 2.385;
    assert_true(*(const double *)((const char *)&p + n1->off) == 2.385);
    assert_null(rbs_seal_type_param(&rbs_seal_type_muszynska, "radius")); /* the source's, not the model's */
    assert_null(rbs_seal_type_param(&rbs_seal_type_none, "n1"));
    assert_null(rbs_seal_type_param(NULL, "n1"));
    assert_null(rbs_seal_type_param(&rbs_seal_type_muszynska, NULL));
    /* every record complete (a new model that forgets a function fails here, not in a sweep) */
    for (size_t i = 0; i < rbs_seal_type_count(); i++) {
        const rbs_seal_type *t = rbs_seal_type_at(i);
        assert_non_null(t->name);
        assert_non_null(t->title);
        assert_true(t->alloc && t->free && t->prepare && t->force && t->force_jac && t->linear_coefficients &&
                    t->describe);
        assert_true(t->n_params == 0 || t->params);
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(t->name, rbs_seal_type_at(j)->name);
    }
}

/* coefficients at eps from Childs' formulas (paper seal, Ω, traditional τ) */
static void coeffs_at(const rbs_seal_params *p, const rbs_seal_base *b, const rbs_seal_trad *t, double eps,
                      rbs_seal_coeffs *c)
{
    rbs_seal_coeffs_eval(p, b, eps, rbs_seal_tau_trad(t, eps), c);
}

/* 2. Muszynska's record: its force is rbs_seal_force at the prepared speed and Eq. (1) written out; its
 * linear coefficients are that map; its Jacobian is the central difference of the composite force. */
static void test_muszynska(void **st)
{
    (void)st;
    rbs_seal_params p;
    rbs_seal_params_default(&p);
    const rbs_seal_trad t = {.v_z = 5.317, .z = -0.1385, .tau0 = 0.3617, .b = 0.1273};
    const double W = 731.9, C = p.clearance;
    rbs_seal_base b;
    assert_int_equal(rbs_seal_base_compute(&p, W, t.v_z, t.z, &b, NULL), RBS_OK);
    const rbs_seal_type *ty = &rbs_seal_type_muszynska;
    void *s = ty->alloc(&p);
    assert_non_null(s);
    assert_int_equal(ty->prepare(s, W, NULL), RBS_OK);
    const double X = 0.317 * C, Y = -0.2385 * C, Xd = 0.0713 * C * W, Yd = -0.1129 * C * W;
    const double eps = hypot(X, Y) / C;
    rbs_seal_coeffs c;
    coeffs_at(&p, &b, &t, eps, &c);
    double Fx, Fy, gx, gy;
    ty->force(s, &c, X, Y, Xd, Yd, &Fx, &Fy);
    rbs_seal_force(&c, W, X, Y, Xd, Yd, &gx, &gy);
    assert_true(Fx == gx && Fy == gy);
    const double kd = c.K - c.Mf * W * W * c.tau * c.tau, kc = W * c.D * c.tau, cc = 2.0 * c.Mf * W * c.tau;
    assert_double_equal(Fx, -(kd * X + kc * Y) - (c.D * Xd + cc * Yd), 1e-12 * fabs(Fx));
    assert_double_equal(Fy, -(-kc * X + kd * Y) - (-cc * Xd + c.D * Yd), 1e-12 * fabs(Fy));
    double K[4], Cm[4], M = -1;
    ty->linear_coefficients(s, &c, K, Cm, &M);
    const double wantK[4] = {kd, kc, -kc, kd}, wantC[4] = {c.D, cc, -cc, c.D};
    for (int j = 0; j < 4; j++) {
        assert_double_equal(K[j], wantK[j], 1e-12 * fabs(kd));
        assert_double_equal(Cm[j], wantC[j], 1e-12 * fabs(c.D));
    }
    assert_true(M == c.Mf);
    /* the Jacobian: slopes of the coefficients by central differences in eps (step 1e-6) */
    rbs_seal_coeffs cp, cm, dc;
    const double he = 1e-6;
    coeffs_at(&p, &b, &t, eps + he, &cp);
    coeffs_at(&p, &b, &t, eps - he, &cm);
    dc = (rbs_seal_coeffs){(cp.K - cm.K) / (2 * he), (cp.D - cm.D) / (2 * he), (cp.Mf - cm.Mf) / (2 * he),
                           (cp.tau - cm.tau) / (2 * he)};
    const double rad = hypot(X, Y), ex = X / (rad * C), ey = Y / (rad * C);
    double Jx, Jy, dFx[4], dFy[4];
    ty->force_jac(s, &c, &dc, ex, ey, X, Y, Xd, Yd, &Jx, &Jy, dFx, dFy);
    assert_true(Jx == Fx && Jy == Fy);
    const double q0[4] = {X, Y, Xd, Yd}, h[4] = {1e-6 * C, 1e-6 * C, 1e-6 * C * W, 1e-6 * C * W};
    for (int j = 0; j < 4; j++) {
        double qp[4], qm[4], fp[2], fm[2];
        memcpy(qp, q0, sizeof qp);
        memcpy(qm, q0, sizeof qm);
        qp[j] += h[j];
        qm[j] -= h[j];
        rbs_seal_coeffs a, z;
        coeffs_at(&p, &b, &t, hypot(qp[0], qp[1]) / C, &a);
        coeffs_at(&p, &b, &t, hypot(qm[0], qm[1]) / C, &z);
        ty->force(s, &a, qp[0], qp[1], qp[2], qp[3], &fp[0], &fp[1]);
        ty->force(s, &z, qm[0], qm[1], qm[2], qm[3], &fm[0], &fm[1]);
        const double nx = (fp[0] - fm[0]) / (2 * h[j]), ny = (fp[1] - fm[1]) / (2 * h[j]);
        const double scale = j < 2 ? fabs(kd) + fabs(kc) : fabs(c.D) + fabs(cc);
        if (fabs(dFx[j] - nx) > 1e-6 * scale || fabs(dFy[j] - ny) > 1e-6 * scale)
            fail_msg("column %d: force_jac (%.10g, %.10g), differences (%.10g, %.10g)", j, dFx[j], dFy[j], nx, ny);
    }
    char d[512];
    p.n1 = 2.385;
    ty->describe(&p, d, sizeof d);
    assert_non_null(strstr(d, "Muszynska"));
    assert_non_null(strstr(d, "-2.385"));
    ty->describe(&p, d, 16); /* truncates, terminated */
    assert_int_equal(strlen(d), 15);
    ty->free(s);
    ty->free(NULL);
}

/* 3. none: no force, no Jacobian, no coefficients, whatever the state and the coefficients handed to it. */
static void test_none(void **st)
{
    (void)st;
    rbs_seal_params p;
    rbs_seal_params_default(&p);
    p.clearance = 0.3917e-3;
    const rbs_seal_type *ty = &rbs_seal_type_none;
    assert_int_equal(ty->uses_source, 0);
    assert_int_equal(rbs_seal_type_muszynska.uses_source, 1);
    void *s = ty->alloc(&p);
    assert_non_null(s);
    assert_int_equal(ty->prepare(s, 613.7, NULL), RBS_OK);
    const rbs_seal_coeffs c = {4.13e6, 2.9e3, 1.7, 0.41}, dc = {1e6, 1e3, 0.3, -0.2};
    double Fx = 1, Fy = 1, dFx[4] = {1, 1, 1, 1}, dFy[4] = {1, 1, 1, 1}, K[4] = {1, 1, 1, 1}, C[4] = {1, 1, 1, 1},
           M = 1;
    ty->force(s, &c, 1.3e-4, -0.7e-4, 0.05, 0.02, &Fx, &Fy);
    assert_true(Fx == 0.0 && Fy == 0.0);
    Fx = Fy = 1;
    ty->force_jac(s, &c, &dc, 3.1e3, -1.2e3, 1.3e-4, -0.7e-4, 0.05, 0.02, &Fx, &Fy, dFx, dFy);
    assert_true(Fx == 0.0 && Fy == 0.0);
    ty->linear_coefficients(s, &c, K, C, &M);
    for (int j = 0; j < 4; j++)
        assert_true(dFx[j] == 0.0 && dFy[j] == 0.0 && K[j] == 0.0 && C[j] == 0.0);
    assert_true(M == 0.0);
    char d[512];
    ty->describe(&p, d, sizeof d);
    assert_non_null(strstr(d, "dry rotor"));
    assert_non_null(strstr(d, "0.0003917"));
    ty->free(s);
}

/* the analytic Jacobian against the central-difference one, and J·w against J w, at state y */
static void check_jacobians(rbs_rotor *r, const double *y, double tol)
{
    double Ja[RBS_NSTATE * RBS_NSTATE], Jd[RBS_NSTATE * RBS_NSTATE], w[RBS_NSTATE], Jw[RBS_NSTATE];
    rbs_error err;
    rbs_rotor_set_unbalance(r, 0);
    assert_int_equal(rbs_rotor_jacobian_analytic(0.0, y, Ja, r), 0);
    assert_int_equal(rbs_rotor_jacobian(r, y, Jd, &err), RBS_OK);
    double scale = 0.0;
    for (int i = 0; i < RBS_NSTATE * RBS_NSTATE; i++)
        scale = fmax(scale, fabs(Jd[i]));
    for (int i = 0; i < RBS_NSTATE * RBS_NSTATE; i++)
        if (fabs(Ja[i] - Jd[i]) > tol * fabs(Jd[i]) + 1e-9 * scale)
            fail_msg("J[%d][%d]: analytic %.10g, differences %.10g", i / RBS_NSTATE, i % RBS_NSTATE, Ja[i], Jd[i]);
    for (int k = 0; k < RBS_NSTATE; k++)
        w[k] = sin(1.7 * k + 0.3);
    assert_int_equal(rbs_rotor_jvp(0.0, y, w, Jw, r), 0);
    for (int i = 0; i < RBS_NSTATE; i++) {
        double s = 0.0, a = 0.0;
        for (int k = 0; k < RBS_NSTATE; k++) {
            s += Ja[i * RBS_NSTATE + k] * w[k];
            a += fabs(Ja[i * RBS_NSTATE + k] * w[k]);
        }
        if (fabs(Jw[i] - s) > 1e-12 * (a + 1e-300))
            fail_msg("J w[%d]: jvp %.17g, J w %.17g", i, Jw[i], s);
    }
}

/* 4. The rotor through the record: a dry rotor's seal force is zero and its Jacobians (the record's path)
 * agree with differences; the default's (the inline path) too; the dry disk carries no fluid mass. */
static void test_rotor_through_record(void **st)
{
    (void)st;
    for (int dry = 0; dry < 2; dry++) {
        rbs_model m;
        rbs_model_default(&m);
        if (dry)
            m.seal.type = &rbs_seal_type_none;
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, &err), RBS_OK);
        assert_int_equal(rbs_rotor_set_speed(r, 817.3, 1, &err), RBS_OK);
        double y[RBS_NSTATE];
        assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, &err), RBS_OK);
        const double C = m.seal.clearance, c = m.bearing.clearance, W = 817.3;
        const double d[RBS_NSTATE] = {0.11 * C, -0.07 * C, 0.05 * c, 0.03 * c, -0.04 * c, 0.02 * c,
                                      0.03 * C * W, 0.05 * C * W, 0.01 * c * W, -0.02 * c * W, 0.02 * c * W, 0.01 * c * W};
        for (int k = 0; k < RBS_NSTATE; k++)
            y[k] += d[k];
        double Fx, Fy;
        assert_int_equal(rbs_rotor_seal_force(r, y[0], y[1], y[6], y[7], &Fx, &Fy), 0);
        rbs_seal_coeffs sc;
        assert_int_equal(rbs_rotor_seal_at(r, hypot(y[0], y[1]) / C, &sc), 0);
        if (dry) {
            assert_true(Fx == 0.0 && Fy == 0.0);
            assert_true(sc.Mf == 0.0 && sc.K == 0.0);
        } else {
            double gx, gy;
            rbs_seal_force(&sc, W, y[0], y[1], y[6], y[7], &gx, &gy);
            assert_true(Fx == gx && Fy == gy && fabs(Fx) > 0.0);
            assert_true(sc.Mf > 0.0);
        }
        double K[4], Cm[4], M = -1.0;
        assert_int_equal(rbs_rotor_seal_linear(r, &sc, K, Cm, &M), 0);
        assert_true(dry ? K[0] == 0.0 && M == 0.0 : K[0] != 0.0 && M == sc.Mf);
        /* contact: outside the clearance the force is unavailable */
        assert_int_equal(rbs_rotor_seal_force(r, 1.01 * C, 0.0, 0.0, 0.0, &Fx, &Fy), 1);
        assert_int_equal(rbs_rotor_seal_force(r, 0.0, -C, 0.0, 0.0, &Fx, &Fy), 1);
        check_jacobians(r, y, 2e-5);
        rbs_rotor_free(r);
        rbs_model_release(&m);
    }
}

/* ---- a test-only seal model (a new model as a user would add it): the source's K and D with a constant
 * cross-coupled stiffness Q, F = −[K Q; −Q K] q − D q̇, and the source's Mf at the disk. Its Jacobian is
 * written out here; the rotor reads its rows through force_jac (not inline). ---- */
typedef struct probe_state {
    double omega;
} probe_state;
static const double PROBE_Q = 2.385e5;
static probe_state probe_one;
static void *probe_alloc(const rbs_seal_params *p)
{
    (void)p;
    return &probe_one;
}
static void probe_free(void *s) { (void)s; }
static int probe_prepare(void *s, double omega, rbs_error *err)
{
    (void)err;
    ((probe_state *)s)->omega = omega;
    return RBS_OK;
}
static void probe_force(const void *s, const rbs_seal_coeffs *c, double X, double Y, double Xd, double Yd, double *Fx,
                        double *Fy)
{
    (void)s;
    *Fx = -c->K * X - PROBE_Q * Y - c->D * Xd;
    *Fy = PROBE_Q * X - c->K * Y - c->D * Yd;
}
static void probe_force_jac(const void *s, const rbs_seal_coeffs *c, const rbs_seal_coeffs *dc, double ex, double ey,
                            double X, double Y, double Xd, double Yd, double *Fx, double *Fy, double dFx[4],
                            double dFy[4])
{
    probe_force(s, c, X, Y, Xd, Yd, Fx, Fy);
    const double gx = -dc->K * X - dc->D * Xd, gy = -dc->K * Y - dc->D * Yd; /* ∂F/∂ε */
    dFx[0] = -c->K + gx * ex, dFx[1] = -PROBE_Q + gx * ey, dFx[2] = -c->D, dFx[3] = 0.0;
    dFy[0] = PROBE_Q + gy * ex, dFy[1] = -c->K + gy * ey, dFy[2] = 0.0, dFy[3] = -c->D;
}
static void probe_linear(const void *s, const rbs_seal_coeffs *c, double K[4], double C[4], double *M)
{
    (void)s;
    K[0] = c->K, K[1] = PROBE_Q, K[2] = -PROBE_Q, K[3] = c->K;
    C[0] = c->D, C[1] = 0.0, C[2] = 0.0, C[3] = c->D;
    *M = c->Mf;
}
static void probe_describe(const rbs_seal_params *p, char *buf, size_t len)
{
    (void)p;
    snprintf(buf, len, "probe");
}
static const rbs_seal_type PROBE = {
    .name = "probe", .title = "test", .params = NULL, .n_params = 0, .uses_source = 1, .alloc = probe_alloc,
    .free = probe_free, .prepare = probe_prepare, .force = probe_force, .force_jac = probe_force_jac,
    .linear_coefficients = probe_linear, .describe = probe_describe,
};

/* 5. A model that is not Muszynska's: the rotor's right-hand side, seal force and linear coefficients go
 * through its record, and the analytic Jacobian and J·w (its rows from force_jac, the source's Mf slope
 * included: VP) agree with the central-difference Jacobian of that right-hand side. */
static void test_rotor_other_model(void **st)
{
    (void)st;
    for (int method = 0; method < 2; method++) {
        rbs_model m;
        rbs_model_default(&m);
        m.seal.type = &PROBE;
        m.seal.length = 10.0e-3; /* pump-default's 10 mm seal: a fluid mass that matters */
        rbs_samples smp;
        if (method == RBS_METHOD_VP) { /* a small sample table: v_z, z, τ varying with ε and speed */
            assert_int_equal(rbs_samples_alloc(&smp, 12, NULL), RBS_OK);
            for (size_t i = 0; i < 12; i++) {
                smp.eps[i] = 0.05 + 0.2 * (double)(i % 4) + 0.013 * (double)(i / 4);
                smp.rpm[i] = 4000.0 + 4000.0 * (double)(i / 4) + 170.0 * (double)(i % 4);
                smp.v_z[i] = 2.0 + 6.0 * smp.eps[i] + 1e-4 * smp.rpm[i]; /* Mf ∝ 1/v_z²: a strong slope */
                smp.z[i] = -0.12 + 0.05 * smp.eps[i] * smp.eps[i];
                smp.tau[i] = 0.33 + 0.1 * smp.eps[i] - 2e-6 * smp.rpm[i];
            }
            assert_int_equal(rbs_model_fit_surfaces(&m, &smp, NULL), RBS_OK);
        }
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, &m, method, &err), RBS_OK);
        const double W = 917.3;
        assert_int_equal(rbs_rotor_set_speed(r, W, 1, &err), RBS_OK);
        double y[RBS_NSTATE];
        assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, &err), RBS_OK);
        const double C = m.seal.clearance, c = m.bearing.clearance;
        const double d[RBS_NSTATE] = {0.21 * C, -0.13 * C, 0.05 * c, 0.03 * c, -0.04 * c, 0.02 * c,
                                      0.03 * C * W, 0.05 * C * W, 0.01 * c * W, -0.02 * c * W, 0.02 * c * W, 0.01 * c * W};
        for (int k = 0; k < RBS_NSTATE; k++)
            y[k] += d[k];
        rbs_seal_coeffs sc;
        assert_int_equal(rbs_rotor_seal_at(r, hypot(y[0], y[1]) / C, &sc), 0);
        double Fx, Fy;
        assert_int_equal(rbs_rotor_seal_force(r, y[0], y[1], y[6], y[7], &Fx, &Fy), 0);
        assert_double_equal(Fx, -sc.K * y[0] - PROBE_Q * y[1] - sc.D * y[6], 1e-12 * fabs(Fx));
        assert_double_equal(Fy, PROBE_Q * y[0] - sc.K * y[1] - sc.D * y[7], 1e-12 * fabs(Fy));
        double K[4], Cm[4], M;
        assert_int_equal(rbs_rotor_seal_linear(r, &sc, K, Cm, &M), 0);
        assert_true(K[1] == PROBE_Q && K[2] == -PROBE_Q && M == sc.Mf && M > 0.0);
        check_jacobians(r, y, 2e-5);
        rbs_rotor_free(r);
        rbs_model_release(&m);
        if (method == RBS_METHOD_VP)
            rbs_samples_release(&smp);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_registry),
        cmocka_unit_test(test_muszynska),
        cmocka_unit_test(test_none),
        cmocka_unit_test(test_rotor_through_record),
        cmocka_unit_test(test_rotor_other_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
