/* test_seal.c — independent checks of the Muszynska/Childs seal model (paper Eqs. 1–3, doc/method.md §3.1).
 *
 * References used:
 *  - a hand calculation in this file of Childs' formulas (doc/method.md §3.1), written out separately from
 *    src/core/seal.c (powers through exp/log, different grouping);
 *  - literal values for one state computed with Python mpmath at 40 digits from the same formulas
 *    (R 0.0937, L 7.31e-3, C 0.347e-3, ΔP 4.23e5, ν 1.13e-6, n0 0.0817, m0 −0.2385, Ω 613.7, v_z 4.137,
 *    z 0.0834);
 *  - Childs' centred coefficients (K − MfΩ²/4, ΩD/2, D, MfΩ, Mf) which Eq. (1) must reduce to at
 *    ε = 0, τ = 1/2, read back from rbs_seal_force as a linear map. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rbs/model.h"
#include "rbs/seal.h"

#include "testutil.h"

#define CHECK_REL(got, want, tol, what)                                                                     \
    do {                                                                                                    \
        const double g_ = (got), w_ = (want);                                                               \
        if (!(fabs(g_ - w_) <= (tol) * fabs(w_)))                                                           \
            fail_msg("%s: got %.17g, expected %.17g (rel %.3g > %.1g)", what, g_, w_,                       \
                     fabs(g_ - w_) / fabs(w_), (double)(tol));                                              \
    } while (0)

static rbs_seal_params test_params(int eform)
{
    rbs_seal_params p;
    memset(&p, 0, sizeof p);
    p.radius = 0.0937;
    p.length = 7.31e-3;
    p.clearance = 0.347e-3;
    p.pressure_drop = 4.23e5;
    p.density = 1003.1;
    p.kin_viscosity = 1.13e-6;
    p.n0 = 0.0817;
    p.m0 = -0.2385;
    p.n1 = 2.7;
    p.n2 = 3.4;
    p.e_formula = eform;
    return p;
}

typedef struct { double lambda, sigma, T, B, E, mu0, mu1, mu2, mu3, K0, D0, Mf; } hand;

/* Childs' short-seal coefficients written out from doc/method.md §3.1. */
static hand hand_calc(const rbs_seal_params *p, double W, double vz, double z, int paper_E)
{
    hand h;
    const double Ra = 2.0 * vz * p->clearance / p->kin_viscosity;
    const double Rv = p->radius * W * p->clearance / p->kin_viscosity;
    const double r2 = (Rv * Rv) / (Ra * Ra);
    h.lambda = p->n0 * exp(p->m0 * log(Ra) + 0.5 * (1.0 + p->m0) * log1p(r2));
    h.sigma = h.lambda * p->length / p->clearance;
    h.T = p->length / vz;
    h.B = 2.0 - (r2 - p->m0) / (r2 + 1.0);
    const double s = h.sigma;
    h.E = paper_E ? (1.0 + z) / (2.0 + 2.0 * z + 4.0 * s) : (1.0 + z) / (2.0 + 2.0 * z + 2.0 * h.B * s);
    const double d = 1.0 + z + 2.0 * s;
    h.mu0 = 2.0 * (1.0 - p->m0) * h.E * s * s / d;
    h.mu1 = (2.0 * s * h.E + s * s * h.B * (1.0 / 6.0 + h.E)) / d;
    h.mu2 = (s / 6.0 + s * h.E) / d;
    h.mu3 = M_PI * p->radius * p->pressure_drop / h.lambda;
    h.K0 = h.mu0 * h.mu3;
    h.D0 = h.mu1 * h.mu3 * h.T;
    h.Mf = h.mu2 * h.mu3 * h.T * h.T;
    return h;
}

static void check_base(const rbs_seal_base *b, const hand *h, double tol)
{
#define CHECK_FIELD(f) CHECK_REL(b->f, h->f, tol, #f);
    CHECK_FIELD(lambda) CHECK_FIELD(sigma) CHECK_FIELD(T) CHECK_FIELD(B) CHECK_FIELD(E) CHECK_FIELD(mu0)
    CHECK_FIELD(mu1) CHECK_FIELD(mu2) CHECK_FIELD(mu3) CHECK_FIELD(K0) CHECK_FIELD(D0) CHECK_FIELD(Mf)
#undef CHECK_FIELD
}

/* 1. Hand calculation, both E formulas, at several high-entropy states (z of both signs). */
static void test_hand_calculation(void **st)
{
    (void)st;
    const double states[][3] = {{613.7, 4.137, 0.0834}, {91.3, 5.0, -0.15}, {1517.9, 2.385, -0.4371},
                                {338.1, 11.73, 1.219}, {1047.3, 7.77, 0.0}};
    for (int ef = 0; ef < 2; ef++) {
        rbs_seal_params p = test_params(ef ? RBS_E_PAPER : RBS_E_CHILDS);
        for (size_t i = 0; i < sizeof states / sizeof states[0]; i++) {
            rbs_seal_base b;
            rbs_error err;
            rbs_error_clear(&err);
            assert_int_equal(rbs_seal_base_compute(&p, states[i][0], states[i][1], states[i][2], &b, &err), RBS_OK);
            hand h = hand_calc(&p, states[i][0], states[i][1], states[i][2], ef);
            check_base(&b, &h, 1e-13);
            /* coefficients at eccentricity with real exponents n1 = 2.7, n2 = 3.4 */
            const double eps = 0.3719, tau = 0.4127;
            rbs_seal_coeffs c;
            rbs_seal_coeffs_eval(&p, &b, eps, tau, &c);
            const double u = 1.0 - eps * eps;
            CHECK_REL(c.K, h.K0 * exp(-2.7 * log(u)), 1e-13, "K(eps)");
            CHECK_REL(c.D, h.D0 * exp(-3.4 * log(u)), 1e-13, "D(eps)");
            CHECK_REL(c.Mf, h.Mf, 1e-13, "Mf(eps)");
            CHECK_REL(c.tau, tau, 0, "tau passed through");
        }
    }
}

/* 2. Literal values from mpmath (40 digits). */
static void test_mpmath_literals(void **st)
{
    (void)st;
    static const double want[2][7] = {
        /* lambda, sigma, B, E, K0, D0, Mf */
        {0.055551264277141939, 1.1702586220919527, 1.0154457852723979, 0.23845219368615358, 529545.95156534574,
         1297.2907610706291, 0.96903764386164769},
        {0.055551264277141939, 1.1702586220919527, 1.0154457852723979, 0.15821059954651878, 351348.34026670588,
         950.96107936295374, 0.7771010718218883}};
    for (int ef = 0; ef < 2; ef++) {
        rbs_seal_params p = test_params(ef ? RBS_E_PAPER : RBS_E_CHILDS);
        rbs_seal_base b;
        assert_int_equal(rbs_seal_base_compute(&p, 613.7, 4.137, 0.0834, &b, NULL), RBS_OK);
        CHECK_REL(b.lambda, want[ef][0], 1e-13, "lambda (mpmath)");
        CHECK_REL(b.sigma, want[ef][1], 1e-13, "sigma (mpmath)");
        CHECK_REL(b.B, want[ef][2], 1e-13, "B (mpmath)");
        CHECK_REL(b.E, want[ef][3], 1e-13, "E (mpmath)");
        CHECK_REL(b.K0, want[ef][4], 1e-13, "K0 (mpmath)");
        CHECK_REL(b.D0, want[ef][5], 1e-13, "D0 (mpmath)");
        CHECK_REL(b.Mf, want[ef][6], 1e-13, "Mf (mpmath)");
    }
}

/* Read the 2×2 stiffness and damping matrices of rbs_seal_force back as a linear map. */
static void force_matrices(const rbs_seal_coeffs *c, double W, double Kmat[2][2], double Cmat[2][2])
{
    double Fx, Fy;
    const double a = 2.385e-5, v = 3.719e-3;
    rbs_seal_force(c, W, a, 0, 0, 0, &Fx, &Fy);
    Kmat[0][0] = -Fx / a, Kmat[1][0] = -Fy / a;
    rbs_seal_force(c, W, 0, a, 0, 0, &Fx, &Fy);
    Kmat[0][1] = -Fx / a, Kmat[1][1] = -Fy / a;
    rbs_seal_force(c, W, 0, 0, v, 0, &Fx, &Fy);
    Cmat[0][0] = -Fx / v, Cmat[1][0] = -Fy / v;
    rbs_seal_force(c, W, 0, 0, 0, v, &Fx, &Fy);
    Cmat[0][1] = -Fx / v, Cmat[1][1] = -Fy / v;
}

/* 3. Childs' centred limit: at ε = 0, τ = 1/2, Eq. (1) is Childs' K − MfΩ²/4, k = ΩD/2, C = D, c = MfΩ. */
static void test_childs_centred(void **st)
{
    (void)st;
    for (int ef = 0; ef < 2; ef++) {
        rbs_seal_params p = test_params(ef ? RBS_E_PAPER : RBS_E_CHILDS);
        const double W = 713.9, vz = 4.137, z = 0.0834;
        rbs_seal_base b;
        assert_int_equal(rbs_seal_base_compute(&p, W, vz, z, &b, NULL), RBS_OK);
        rbs_seal_coeffs c;
        rbs_seal_coeffs_eval(&p, &b, 0.0, 0.5, &c);
        hand h = hand_calc(&p, W, vz, z, ef);
        /* Childs (1983): K = μ3(μ0 − μ2 T² Ω²/4), k = μ3 μ1 T Ω/2, C = μ3 μ1 T, c = μ3 μ2 T² Ω, M = μ3 μ2 T² */
        const double Kc = h.mu3 * (h.mu0 - h.mu2 * h.T * h.T * W * W / 4.0);
        const double kc = h.mu3 * h.mu1 * h.T * W / 2.0;
        const double Cc = h.mu3 * h.mu1 * h.T, cc = h.mu3 * h.mu2 * h.T * h.T * W;
        double Km[2][2], Cm[2][2];
        force_matrices(&c, W, Km, Cm);
        CHECK_REL(Km[0][0], Kc, 1e-12, "Kxx = K - Mf W^2/4");
        CHECK_REL(Km[1][1], Kc, 1e-12, "Kyy");
        CHECK_REL(Km[0][1], kc, 1e-12, "Kxy = W D/2");
        CHECK_REL(Km[1][0], -kc, 1e-12, "Kyx = -W D/2");
        CHECK_REL(Cm[0][0], Cc, 1e-12, "Cxx = D");
        CHECK_REL(Cm[1][1], Cc, 1e-12, "Cyy");
        CHECK_REL(Cm[0][1], cc, 1e-12, "Cxy = Mf W");
        CHECK_REL(Cm[1][0], -cc, 1e-12, "Cyx = -Mf W");
        CHECK_REL(c.Mf, h.mu3 * h.mu2 * h.T * h.T, 1e-12, "M = Mf");
    }
}

/* 4. Eq. (1) at a general state, transcribed from the paper's matrices. */
static void test_force_general(void **st)
{
    (void)st;
    const rbs_seal_coeffs c = {.K = 1.7371e6, .D = 2385.3, .Mf = 1.4179, .tau = 0.3719};
    const double W = 917.3, X = 4.137e-5, Y = -7.713e-5, Xd = 0.02385, Yd = 0.0512;
    double Fx, Fy;
    rbs_seal_force(&c, W, X, Y, Xd, Yd, &Fx, &Fy);
    const double kd = c.K - c.Mf * W * W * c.tau * c.tau, kx = W * c.D * c.tau, cx = 2.0 * c.Mf * W * c.tau;
    const double ex = -(kd * X + kx * Y) - (c.D * Xd + cx * Yd);
    const double ey = -(-kx * X + kd * Y) - (-cx * Xd + c.D * Yd);
    CHECK_REL(Fx, ex, 1e-13, "Fx");
    CHECK_REL(Fy, ey, 1e-13, "Fy");
    /* the cross-coupled terms feed forward whirl: a radial displacement gets a tangential force along
     * the rotation (+X → +Y) when τ > 0 */
    rbs_seal_force(&c, W, X, 0, 0, 0, &Fx, &Fy);
    assert_true(Fy > 0.0);
}

/* 5. The e_formula switch changes E (and what depends on it) as documented, nothing else. */
static void test_e_formula_switch(void **st)
{
    (void)st;
    rbs_seal_params pc = test_params(RBS_E_CHILDS), pp = test_params(RBS_E_PAPER);
    const double W = 1213.7, vz = 3.917, z = -0.2385;
    rbs_seal_base bc, bp;
    assert_int_equal(rbs_seal_base_compute(&pc, W, vz, z, &bc, NULL), RBS_OK);
    assert_int_equal(rbs_seal_base_compute(&pp, W, vz, z, &bp, NULL), RBS_OK);
    CHECK_REL(bc.E, (1 + z) / (2 * (1 + z + bc.B * bc.sigma)), 1e-14, "Childs E = (1+z)/(2(1+z+B sigma))");
    CHECK_REL(bp.E, (1 + z) / (2 * (1 + z + 2 * bp.sigma)), 1e-14, "paper E = (1+z)/(2(1+z+2 sigma))");
    assert_true(fabs(bc.E - bp.E) > 1e-3 * bc.E); /* B != 2, so the two differ */
    assert_true(bc.B < 2.0 && bc.E > bp.E);       /* B < 2 always (m0 < 0) ⇒ Childs' E is larger */
    CHECK_REL(bp.lambda, bc.lambda, 0, "lambda unchanged");
    CHECK_REL(bp.sigma, bc.sigma, 0, "sigma unchanged");
    CHECK_REL(bp.B, bc.B, 0, "B unchanged");
    CHECK_REL(bp.T, bc.T, 0, "T unchanged");
    CHECK_REL(bp.mu3, bc.mu3, 0, "mu3 unchanged");
    assert_true(bp.K0 != bc.K0 && bp.D0 != bc.D0 && bp.Mf != bc.Mf);
}

/* 6. Rejections: 1 + z <= 0 and v_z <= 0 (and NaN), with a clear message. */
static void test_rejections(void **st)
{
    (void)st;
    rbs_seal_params p = test_params(RBS_E_CHILDS);
    rbs_seal_base b;
    rbs_error err;
    const double bad_z[] = {-1.0, -1.2385, -7.0};
    for (size_t i = 0; i < 3; i++) {
        rbs_error_clear(&err);
        assert_int_equal(rbs_seal_base_compute(&p, 417.3, 4.137, bad_z[i], &b, &err), RBS_EINVAL);
        assert_int_equal(err.status, RBS_EINVAL);
        assert_non_null(strstr(err.msg, "1 + z"));
    }
    const double bad_v[] = {0.0, -2.385, NAN, -0.0};
    for (size_t i = 0; i < 4; i++) {
        rbs_error_clear(&err);
        assert_int_equal(rbs_seal_base_compute(&p, 417.3, bad_v[i], 0.0834, &b, &err), RBS_EINVAL);
        assert_non_null(strstr(err.msg, "v_z"));
    }
    rbs_error_clear(&err);
    assert_int_equal(rbs_seal_base_compute(&p, 417.3, 4.137, NAN, &b, &err), RBS_EINVAL);
    /* just inside the range works: 1 + z small but positive */
    assert_int_equal(rbs_seal_base_compute(&p, 417.3, 4.137, -0.9713, &b, NULL), RBS_OK);
    assert_true(isfinite(b.K0) && b.K0 > 0);
    /* NULL error context is allowed */
    assert_int_equal(rbs_seal_base_compute(&p, 417.3, -1.0, 0.0, &b, NULL), RBS_EINVAL);
}

/* 7. rbs_seal_ecc_factor for integer and real exponents vs pow. */
static void test_ecc_factor(void **st)
{
    (void)st;
    const double ns[] = {0, 1, 2, 3, 4, 5, 7, 8, -1, -2, -3, -8, 9, 12, -10, 2.7, -1.35, 0.5, 8.5, 3.0000001, -0.2385};
    const double es[] = {0.0, 0.02385, 0.2385, 0.5, 0.7713, 0.9, 0.95, 0.999};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (size_t j = 0; j < sizeof es / sizeof es[0]; j++) {
            const double want = pow(1.0 - es[j] * es[j], -ns[i]);
            const double got = rbs_seal_ecc_factor(es[j], ns[i]);
            if (!(fabs(got - want) <= 4e-15 * fabs(want) * fmax(1.0, fabs(ns[i]))))
                fail_msg("ecc factor eps %g n %g: %.17g vs pow %.17g", es[j], ns[i], got, want);
        }
    /* stiffness grows with eccentricity for the default n1 = 3 (Muszynska) */
    assert_true(rbs_seal_ecc_factor(0.6, 3.0) > rbs_seal_ecc_factor(0.3, 3.0));
    assert_true(rbs_seal_ecc_factor(0.6, -3.0) < 1.0); /* the paper's literal print makes it fall */
}

/* 7b. rbs_seal_ecc_factors: both factors of a model vs pow, for integer pairs (one reciprocal, powers of it),
 * mixed and real pairs (each by rbs_seal_ecc_factor); the exponents are classified once. */
static void test_ecc_factors(void **st)
{
    (void)st;
    const double pairs[][2] = {{3, 2}, {3, 4}, {0, 8}, {1, 0}, {2.7, 3.4}, {3, -2}, {-1.35, 4}, {9, 2}, {3.0000001, 2}};
    const double es[] = {0.0, 0.02385, 0.2385, 0.5, 0.7713, 0.9, 0.95, 0.999};
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        rbs_seal_params p = test_params(RBS_E_CHILDS);
        p.n1 = pairs[i][0];
        p.n2 = pairs[i][1];
        rbs_seal_ecc e;
        rbs_seal_ecc_prepare(&p, &e);
        assert_true((e.k1 >= 0) == (p.n1 >= 0 && p.n1 <= 8 && p.n1 == floor(p.n1)));
        for (size_t j = 0; j < sizeof es / sizeof es[0]; j++) {
            double f1 = 0, f2 = 0;
            rbs_seal_ecc_factors(&e, es[j], &f1, &f2);
            const double u = 1.0 - es[j] * es[j], w1 = pow(u, -p.n1), w2 = pow(u, -p.n2);
            if (!(fabs(f1 - w1) <= 4e-15 * w1 * fmax(1.0, fabs(p.n1))) ||
                !(fabs(f2 - w2) <= 4e-15 * w2 * fmax(1.0, fabs(p.n2))))
                fail_msg("ecc factors eps %g n (%g, %g): (%.17g, %.17g) vs pow (%.17g, %.17g)", es[j], p.n1, p.n2, f1,
                         f2, w1, w2);
        }
    }
}

/* 8. Traditional τ = τ0 (1 − ε)^b and the model's traditional path. */
static void test_traditional(void **st)
{
    (void)st;
    const rbs_seal_trad t = {.v_z = 4.137, .z = -0.1713, .tau0 = 0.3719, .b = 0.2385};
    const double es[] = {0.0, 0.1137, 0.5, 0.8713};
    for (size_t i = 0; i < 4; i++)
        CHECK_REL(rbs_seal_tau_trad(&t, es[i]), 0.3719 * exp(0.2385 * log1p(-es[i])), 1e-14, "tau trad");
    /* a dense ε grid and exponents of both signs (and b = 0: τ0 exactly) against pow */
    const double bs[] = {0.12, 0.2385, -0.3719, 0.0, 1.713};
    for (size_t k = 0; k < sizeof bs / sizeof bs[0]; k++) {
        rbs_seal_trad tk = t;
        tk.b = bs[k];
        for (int q = 0; q <= 2000; q++) {
            const double e = 0.999 * q / 2000.0, want = tk.tau0 * pow(1.0 - e, tk.b), got = rbs_seal_tau_trad(&tk, e);
            if (!(fabs(got - want) <= 4e-16 * fabs(want) * (4.0 + fabs(tk.b * log(1.0 - e)))))
                fail_msg("tau trad b %g eps %.17g: %.17g vs pow %.17g", tk.b, e, got, want);
        }
    }
    rbs_model m;
    rbs_model_default(&m);
    m.seal = test_params(RBS_E_CHILDS);
    m.trad = t;
    rbs_seal_coeffs c;
    rbs_seal_base b;
    double in[3];
    int cl = 7;
    assert_int_equal(rbs_model_coeffs(&m, RBS_METHOD_TRAD, 529.1, 0.4417, &c, &b, in, &cl, NULL), RBS_OK);
    hand h = hand_calc(&m.seal, 529.1, t.v_z, t.z, 0);
    const double u = 1.0 - 0.4417 * 0.4417;
    CHECK_REL(c.K, h.K0 * pow(u, -2.7), 1e-13, "model trad K");
    CHECK_REL(c.D, h.D0 * pow(u, -3.4), 1e-13, "model trad D");
    CHECK_REL(c.Mf, h.Mf, 1e-13, "model trad Mf");
    CHECK_REL(c.tau, 0.3719 * pow(1 - 0.4417, 0.2385), 1e-14, "model trad tau");
    assert_true(in[0] == t.v_z && in[1] == t.z);
    assert_int_equal(cl, 0);
    /* ε outside [0, 1) is refused */
    assert_int_equal(rbs_model_coeffs(&m, RBS_METHOD_TRAD, 529.1, 1.0, &c, NULL, NULL, NULL, NULL), RBS_EINVAL);
    assert_int_equal(rbs_model_coeffs(&m, RBS_METHOD_TRAD, 529.1, -0.1, &c, NULL, NULL, NULL, NULL), RBS_EINVAL);
}

TEST_MAIN(cmocka_unit_test(test_hand_calculation), cmocka_unit_test(test_mpmath_literals),
          cmocka_unit_test(test_childs_centred), cmocka_unit_test(test_force_general),
          cmocka_unit_test(test_e_formula_switch), cmocka_unit_test(test_rejections),
          cmocka_unit_test(test_ecc_factor), cmocka_unit_test(test_ecc_factors),
          cmocka_unit_test(test_traditional))
