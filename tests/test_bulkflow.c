/* test_bulkflow.c — checks of the bulk-flow seal model (src/core/bulkflow.c, doc/method.md §3.6).
 *
 * References used (none is our own output):
 *  - today's Childs coefficients (src/core/seal.c, doc/method.md §3.1) at the leakage V: at u0 = ½ the
 *    short-seal solution with swirl must give K0, D0, Mf and K − MfΩ²/4, ΩD/2, MfΩ exactly (to rounding);
 *  - the pressure balance itself (residual at the returned V) and the analytic local exponent of the
 *    leakage law d ln Q / d ln ΔP = 1 / (2 + 2 m0 σ/(1 + ξ + 2σ)) at Ω = 0, which tends to ½ (the
 *    square-root law) as ΔP → ∞ and to 1/(2 + m0) in the friction-dominated limit;
 *  - the swirl ODE's closed form: u(1) → ½ along a long seal; the swirl moments recomputed here by
 *    composite Simpson quadrature of u(z) (independent of the series / closed forms of bulkflow.c);
 *  - Black & Jenssen's factors (L/R → 0 gives the short seal; at L/R = 1 the factors 1/1.28, 1/1.23,
 *    1/1.06 by hand);
 *  - the measurements of Kanki & Kawakami (1984) for the short seal (doc/method.md §3.6): leakage within
 *    10 %, direct stiffness within 15 % with the Childs formulation (the one that fits the short seal best).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rbs/bulkflow.h"
#include "rbs/model.h"
#include "rbs/seal.h"
#include "rbs/variant.h"

#include "testutil.h"

#define CHECK_REL(got, want, tol, what)                                                                     \
    do {                                                                                                    \
        const double g_ = (got), w_ = (want);                                                               \
        if (!(fabs(g_ - w_) <= (tol) * fabs(w_)))                                                           \
            fail_msg("%s: got %.17g, expected %.17g (rel %.3g > %.1g)", what, g_, w_,                       \
                     fabs(g_ - w_) / fabs(w_), (double)(tol));                                              \
    } while (0)

static rbs_seal_params seal_params(void)
{
    rbs_seal_params s;
    rbs_seal_params_default(&s);
    s.radius = 0.0937;
    s.length = 7.31e-3;
    s.clearance = 0.347e-3;
    s.pressure_drop = 4.23e5;
    s.density = 1003.1;
    s.kin_viscosity = 1.13e-6;
    s.n0 = 0.0817;
    s.m0 = -0.2385;
    return s;
}

/* u0 = ½: the swirl solution is today's Childs solution, for both E forms and random states */
static void test_half_swirl_is_today(void **st)
{
    (void)st;
    uint64_t seed = 0x2385;
    for (int i = 0; i < 200; i++) {
        rbs_seal_params s = seal_params();
        s.e_formula = (i & 1) ? RBS_E_PAPER : RBS_E_CHILDS;
        s.length = 1e-3 + 0.12 * test_uniform(&seed);
        s.clearance = 0.1e-3 + 0.8e-3 * test_uniform(&seed);
        s.pressure_drop = 1e5 + 3e6 * test_uniform(&seed);
        const double W = 50.0 + 1500.0 * test_uniform(&seed), xi = -0.3 + 1.1 * test_uniform(&seed);
        rbs_bulkflow_params p;
        rbs_bulkflow_params_from_seal(&s, xi, 0.5, &p);
        rbs_bulkflow_leakage l;
        assert_int_equal(rbs_bulkflow_leakage_solve(&p, W, &l, NULL), RBS_OK);
        rbs_seal_base b;
        assert_int_equal(rbs_seal_base_compute(&s, W, l.V, xi, &b, NULL), RBS_OK);
        rbs_bulkflow_coeffs c;
        assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_CHILDS, W, &l, &c, NULL), RBS_OK);
        CHECK_REL(l.lambda, b.lambda, 1e-13, "lambda");
        CHECK_REL(c.E, b.E, 1e-14, "E");
        CHECK_REL(c.K0, b.K0, 1e-12, "K0");
        CHECK_REL(c.D0, b.D0, 1e-12, "D0");
        CHECK_REL(c.Mf, b.Mf, 1e-12, "Mf");
        CHECK_REL(c.tau, 0.5, 1e-14, "tau");
        CHECK_REL(c.K, b.K0 - b.Mf * W * W / 4, 1e-11, "K");
        CHECK_REL(c.k, W * b.D0 / 2, 1e-12, "k");
        CHECK_REL(c.c, W * b.Mf, 1e-12, "c");
        CHECK_REL(c.B, b.B, 1e-14, "B");
        CHECK_REL(c.E, b.E, 1e-14, "E");
        CHECK_REL(l.lambda, b.lambda, 1e-13, "lambda");
        assert_true(c.m == 0.0);
    }
}

/* the returned V satisfies the pressure balance; Q = 2πRCV; Re as defined */
static void test_pressure_balance(void **st)
{
    (void)st;
    rbs_seal_params s = seal_params();
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&s, 0.237, 0.31, &p);
    const double Ws[4] = {0.0, 117.3, 613.7, 2411.9};
    for (int i = 0; i < 4; i++) {
        rbs_bulkflow_leakage l;
        assert_int_equal(rbs_bulkflow_leakage_solve(&p, Ws[i], &l, NULL), RBS_OK);
        const double Ra = 2 * p.clearance * l.V / p.kin_viscosity, b = p.radius * Ws[i] / (2 * l.V);
        const double lam = p.n0 * exp(p.m0 * log(Ra) + 0.5 * (1 + p.m0) * log1p(b * b));
        const double dp = (1 + p.inlet_loss + 2 * lam * p.length / p.clearance) * p.density * l.V * l.V / 2;
        CHECK_REL(dp, p.pressure_drop, 1e-12, "pressure balance");
        CHECK_REL(l.Q, 2 * M_PI * p.radius * p.clearance * l.V, 1e-15, "Q");
        CHECK_REL(l.Ra, Ra, 1e-15, "Ra");
        assert_true(l.iterations < 40);
    }
}

static double exponent_fd(rbs_bulkflow_params p, double dp, double *sigma)
{
    rbs_bulkflow_leakage a, b;
    const double h = 1e-4;
    p.pressure_drop = dp * (1 - h);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 0.0, &a, NULL), RBS_OK);
    p.pressure_drop = dp * (1 + h);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 0.0, &b, NULL), RBS_OK);
    p.pressure_drop = dp;
    rbs_bulkflow_leakage c;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 0.0, &c, NULL), RBS_OK);
    *sigma = c.sigma;
    return (log(b.Q) - log(a.Q)) / (log1p(h) - log1p(-h));
}

/* d ln Q / d ln ΔP = 1/(2 + 2 m0 σ/(1+ξ+2σ)) at Ω = 0: → ½ as ΔP → ∞ (σ ∝ Ra^m0 → 0), → 1/(2+m0) when friction
 * dominates */
static void test_leakage_law(void **st)
{
    (void)st;
    rbs_seal_params s = seal_params();
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&s, 0.173, 0.5, &p);
    double prev = 1.0;
    for (double dp = 1e4; dp <= 1e13; dp *= 100) {
        double sig;
        const double n = exponent_fd(p, dp, &sig);
        const double want = 1.0 / (2.0 + 2.0 * p.m0 * sig / (1.0 + p.inlet_loss + 2.0 * sig));
        CHECK_REL(n, want, 1e-6, "local exponent");
        assert_true(n < prev); /* falls towards ½ */
        prev = n;
    }
    double sig;
    const double n_inf = exponent_fd(p, 1e15, &sig);
    assert_true(fabs(n_inf - 0.5) < 2e-3); /* the square-root law */
    p.length = 2000 * p.clearance * 50; /* friction-dominated: 2σ >> 1 + ξ */
    const double n_long = exponent_fd(p, 4.1e5, &sig);
    assert_true(sig > 100);
    assert_true(fabs(n_long - 1.0 / (2.0 + p.m0)) < 5e-3 * (1.0 / (2.0 + p.m0)));
}

/* composite Simpson moments of U(z) = ∫0^z u from rbs_bulkflow_swirl */
static void simpson_moments(double u0, double al, double out[5])
{
    const int n = 4000; /* even */
    double U[4001];
    U[0] = 0;
    /* U by Simpson on each pair of sub-intervals is not needed: integrate u exactly piecewise with
     * high-resolution trapezoid plus Richardson (u is smooth) */
    const double h = 1.0 / n;
    for (int i = 1; i <= n; i++) {
        const double z0 = (i - 1) * h, z1 = i * h, zm = 0.5 * (z0 + z1);
        U[i] = U[i - 1] + h / 6 * (rbs_bulkflow_swirl(u0, al, z0) + 4 * rbs_bulkflow_swirl(u0, al, zm) +
                                  rbs_bulkflow_swirl(u0, al, z1));
    }
    double s[4] = {0, 0, 0, 0};
    for (int i = 0; i <= n; i++) {
        const double z = i * h, wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        s[0] += wgt * U[i];
        s[1] += wgt * (1 - z) * U[i];
        s[2] += wgt * z * U[i];
        s[3] += wgt * U[i] * U[i];
    }
    out[0] = U[n];
    for (int k = 0; k < 4; k++)
        out[k + 1] = s[k] * h / 3;
}

/* the swirl solution's coefficients against the same formulas with quadrature moments; u(1) → ½ */
static void test_swirl(void **st)
{
    (void)st;
    const double lengths[3] = {2.1e-3, 0.0413, 0.311}; /* α below 1, above 1, large */
    for (int i = 0; i < 3; i++) {
        rbs_seal_params s = seal_params();
        s.length = lengths[i];
        rbs_bulkflow_params p;
        rbs_bulkflow_params_from_seal(&s, 0.137, 0.083, &p);
        const double W = 377.7;
        rbs_bulkflow_leakage l;
        rbs_bulkflow_coeffs c;
        assert_int_equal(rbs_bulkflow_leakage_solve(&p, W, &l, NULL), RBS_OK);
        assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_CHILDS, W, &l, &c, NULL), RBS_OK);
        double mo[5];
        simpson_moments(p.inlet_swirl, c.alpha, mo);
        const double U1 = mo[0], IU = mo[1], J = mo[2], IzU = mo[3], IU2 = mo[4];
        const double s_ = l.sigma, a = 1 + p.inlet_loss, beta = c.B * s_, E = c.E, w = E + 0.5;
        const double mu3p = 2 * s_ * (M_PI * p.radius * p.pressure_drop / l.lambda) / (a + 2 * s_);
        const double T = p.length / l.V, Ob = W * T;
        const double K = mu3p * (s_ * (1 - p.m0) * E - 0.5 * Ob * Ob * (w * U1 * U1 - IU2));
        const double k = mu3p * Ob * (w * (U1 + beta * IU) - IU - beta * J);
        const double cc = mu3p * T * Ob * (w * U1 - IzU);
        CHECK_REL(c.K, K, 1e-9, "K (quadrature moments)");
        CHECK_REL(c.k, k, 1e-9, "k (quadrature moments)");
        CHECK_REL(c.c, cc, 1e-9, "c (quadrature moments)");
        CHECK_REL(c.swirl_mean, U1, 1e-10, "mean swirl");
        /* the Muszynska form reproduces K, k, C, M */
        CHECK_REL(c.K0 - c.Mf * W * W * c.tau * c.tau, c.K, 1e-12, "K from Muszynska");
        CHECK_REL(W * c.D0 * c.tau, c.k, 1e-12, "k from Muszynska");
        /* preswirl below ½ lowers the cross-coupled stiffness */
        rbs_bulkflow_params ph = p;
        ph.inlet_swirl = 0.5;
        rbs_bulkflow_coeffs ch;
        assert_int_equal(rbs_bulkflow_coeffs_eval(&ph, RBS_BULKFLOW_CHILDS, W, &l, &ch, NULL), RBS_OK);
        assert_true(c.k < ch.k);
        if (i == 2) {
            assert_true(c.alpha > 20);
            assert_true(fabs(c.swirl_exit - 0.5) < 1e-8);
        } else {
            assert_true(fabs(c.swirl_exit - 0.5) > 1e-3);
        }
    }
    /* u(z) → ½ monotonically from u0 */
    double prev = 0.083;
    for (double z = 0.1; z <= 30; z += 0.1) {
        const double u = rbs_bulkflow_swirl(0.083, 1.7, z);
        assert_true(u >= prev && u <= 0.5);
        prev = u;
    }
    assert_true(fabs(rbs_bulkflow_swirl(0.083, 1.7, 30) - 0.5) < 1e-15 + 1e-20);
}

static void test_black_jenssen(void **st)
{
    (void)st;
    rbs_seal_params s = seal_params();
    s.length = 1e-7; /* L/R -> 0: the factors -> 1 */
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&s, 0.21, 0.5, &p);
    rbs_bulkflow_leakage l;
    rbs_bulkflow_coeffs a, b;
    const double W = 811.3;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, W, &l, NULL), RBS_OK);
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_CHILDS, W, &l, &a, NULL), RBS_OK);
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_BLACK_JENSSEN, W, &l, &b, NULL), RBS_OK);
    CHECK_REL(b.K0, a.K0, 1e-11, "BJ K0 short");
    CHECK_REL(b.C, a.C, 1e-11, "BJ C short");
    CHECK_REL(b.M, a.M, 1e-11, "BJ M short");
    s.length = s.radius; /* L/R = 1 */
    rbs_bulkflow_params_from_seal(&s, 0.21, 0.5, &p);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, W, &l, NULL), RBS_OK);
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_CHILDS, W, &l, &a, NULL), RBS_OK);
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_BLACK_JENSSEN, W, &l, &b, NULL), RBS_OK);
    CHECK_REL(b.K0, a.K0 / 1.28, 1e-12, "BJ K0");
    CHECK_REL(b.D0, a.D0 / 1.23, 1e-12, "BJ D0");
    CHECK_REL(b.Mf, a.Mf / 1.06, 1e-12, "BJ Mf");
    CHECK_REL(b.K, b.K0 - b.Mf * W * W / 4, 1e-12, "BJ K");
    CHECK_REL(b.k, W * b.D0 / 2, 1e-12, "BJ k");
    CHECK_REL(b.c, W * b.Mf, 1e-12, "BJ c");
    /* Black-Jenssen ignores the inlet swirl (u0 = ½) */
    p.inlet_swirl = 0.117;
    rbs_bulkflow_coeffs b2;
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_BLACK_JENSSEN, W, &l, &b2, NULL), RBS_OK);
    assert_true(b2.k == b.k && b2.K == b.K);
    assert_int_equal(rbs_bulkflow_parse("black-jenssen"), RBS_BULKFLOW_BLACK_JENSSEN);
    assert_int_equal(rbs_bulkflow_parse("childs"), RBS_BULKFLOW_CHILDS);
    assert_int_equal(rbs_bulkflow_parse("Childs"), -1);
    assert_string_equal(rbs_bulkflow_name(RBS_BULKFLOW_BLACK_JENSSEN), "black-jenssen");
}

static void test_eccentric(void **st)
{
    (void)st;
    rbs_seal_params s = seal_params();
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&s, 0.173, 0.27, &p);
    const double W = 641.9;
    rbs_bulkflow_leakage l;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, W, &l, NULL), RBS_OK);
    double v, Q, tau, re;
    assert_int_equal(rbs_bulkflow_eccentric(&p, W, 0.0, 16, &v, &Q, &tau, &re, NULL), RBS_OK);
    CHECK_REL(v, l.V, 1e-13, "eps 0 velocity");
    CHECK_REL(Q, l.Q, 1e-13, "eps 0 leakage");
    CHECK_REL(re, l.Ra, 1e-13, "eps 0 Re");
    rbs_bulkflow_coeffs c;
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_CHILDS, W, &l, &c, NULL), RBS_OK);
    CHECK_REL(tau, c.swirl_mean, 1e-13, "eps 0 swirl");
    double prev = Q;
    for (double e = 0.1; e < 0.95; e += 0.1) {
        double v64, v128;
        assert_int_equal(rbs_bulkflow_eccentric(&p, W, e, 64, &v64, &Q, NULL, &re, NULL), RBS_OK);
        assert_int_equal(rbs_bulkflow_eccentric(&p, W, e, 128, &v128, NULL, NULL, NULL, NULL), RBS_OK);
        CHECK_REL(v64, v128, 1e-11, "strip count convergence");
        assert_true(Q > prev); /* an eccentric seal leaks more */
        assert_true(re < l.Ra);
        prev = Q;
    }
    assert_int_equal(rbs_bulkflow_eccentric(&p, W, 1.0, 64, &v, NULL, NULL, NULL, NULL), RBS_EINVAL);
    assert_int_equal(rbs_bulkflow_eccentric(&p, W, 0.3, 4, &v, NULL, NULL, NULL, NULL), RBS_EINVAL);
}

static void test_bad_input(void **st)
{
    (void)st;
    rbs_seal_params s = seal_params();
    rbs_bulkflow_params p0, p;
    rbs_bulkflow_params_from_seal(&s, 0.173, 0.27, &p0);
    rbs_bulkflow_leakage l;
    rbs_error e = RBS_ERROR_INIT;
    p = p0;
    p.clearance = p.radius;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 100, &l, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "0 < C < R"));
    p = p0;
    p.length = 0;
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 100, &l, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "seal length L = 0"));
    p = p0;
    p.inlet_loss = -1.0;
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 100, &l, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "no solution"));
    p = p0;
    p.inlet_swirl = 1.2;
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 100, &l, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "0 <= u0 <= 1"));
    p = p0;
    p.kin_viscosity = NAN;
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 100, &l, &e), RBS_EINVAL);
    p = p0;
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, -3, &l, &e), RBS_EINVAL);
    /* laminar: a tiny pressure drop through a thin gap */
    p = p0;
    p.pressure_drop = 50.0;
    p.clearance = 0.05e-3;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 100, &l, NULL), RBS_OK);
    char w[256];
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_check_re(&l, w, sizeof w, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "laminar"));
    /* transitional: a warning */
    rbs_bulkflow_leakage t = l;
    t.Ra = 3123.4;
    assert_int_equal(rbs_bulkflow_check_re(&t, w, sizeof w, &e), RBS_OK);
    assert_non_null(strstr(w, "transitional"));
    t.Ra = 4.5e4;
    assert_int_equal(rbs_bulkflow_check_re(&t, w, sizeof w, &e), RBS_OK);
    assert_int_equal(w[0], '\0');
    rbs_bulkflow_coeffs c;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p0, 100, &l, NULL), RBS_OK);
    rbs_error_clear(&e);
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p0, 7, 100, &l, &c, &e), RBS_EINVAL);
}

/* Kanki & Kawakami (1984), short seal (doc/method.md §3.6): leakage within 10 %, K within 15 % (Childs) */
static void test_kanki_short(void **st)
{
    (void)st;
    rbs_bulkflow_params p = {.radius = 0.100, .length = 0.040, .clearance = 0.5e-3, .pressure_drop = 0.98e6,
                             .density = 995.5, .kin_viscosity = 0.789e-3 / 995.5, .n0 = 0.079, .m0 = -0.25,
                             .inlet_loss = 0.6, .inlet_swirl = 0.2, .e_formula = RBS_E_CHILDS};
    const double W = 2000 * 2 * M_PI / 60;
    rbs_bulkflow_leakage l;
    rbs_bulkflow_coeffs c;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, W, &l, NULL), RBS_OK);
    assert_int_equal(rbs_bulkflow_coeffs_eval(&p, RBS_BULKFLOW_CHILDS, W, &l, &c, NULL), RBS_OK);
    const double Qm = 9047e-6, Km = 0.5 * (3.96e6 + 4.01e6);
    if (!(fabs(l.Q - Qm) <= 0.10 * Qm))
        fail_msg("leakage %.6g m^3/s vs measured %.6g (%.1f %%)", l.Q, Qm, 100 * (l.Q / Qm - 1));
    if (!(fabs(c.K - Km) <= 0.15 * Km))
        fail_msg("K %.6g N/m vs measured %.6g (%.1f %%)", c.K, Km, 100 * (c.K / Km - 1));
}

/* the model hooks: v_z = leakage gives the leakage velocity per speed; Black-Jenssen scales K0, D0, Mf */
static void test_model_hooks(void **st)
{
    (void)st;
    rbs_model m;
    rbs_model_default(&m);
    m.seal = seal_params();
    m.seal_inlet_loss = 0.213;
    m.seal_inlet_swirl = 0.37;
    double v;
    assert_int_equal(rbs_model_trad_vz(&m, 613.7, &v, NULL), RBS_OK);
    assert_true(v == m.trad.v_z); /* a number keeps its meaning */
    m.trad.v_z_leakage = 1;
    assert_int_equal(rbs_model_trad_vz(&m, 613.7, &v, NULL), RBS_OK);
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&m.seal, 0.213, 0.37, &p);
    rbs_bulkflow_leakage l;
    assert_int_equal(rbs_bulkflow_leakage_solve(&p, 613.7, &l, NULL), RBS_OK);
    assert_true(v == l.V);
    rbs_seal_base a, b;
    assert_int_equal(rbs_model_seal_base(&m, 613.7, v, m.trad.z, &a, NULL), RBS_OK);
    m.seal_coefficients = RBS_BULKFLOW_BLACK_JENSSEN;
    assert_int_equal(rbs_model_seal_base(&m, 613.7, v, m.trad.z, &b, NULL), RBS_OK);
    const double lr = (m.seal.length / m.seal.radius) * (m.seal.length / m.seal.radius);
    CHECK_REL(b.K0, a.K0 / (1 + 0.28 * lr), 1e-15, "BJ K0 in the model");
    CHECK_REL(b.D0, a.D0 / (1 + 0.23 * lr), 1e-15, "BJ D0 in the model");
    CHECK_REL(b.Mf, a.Mf / (1 + 0.06 * lr), 1e-15, "BJ Mf in the model");
    /* a laminar seal is refused with the speed named */
    m.seal.pressure_drop = 30.0;
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_model_trad_vz(&m, 613.7, &v, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "traditional.v_z = leakage at speed 613.7"));
}

/* the variant keys: parsed, defaults, errors with file:line */
static void test_variant_keys(void **st)
{
    (void)st;
    rbs_variant v;
    const char *good = "[seal]\ncoefficients = black-jenssen\ninlet_loss = 0.237\ninlet_swirl = 0.183\n"
                       "[traditional]\nv_z = leakage\n";
    assert_int_equal(rbs_variant_parse(&v, good, strlen(good), "g.ini", NULL), RBS_OK);
    assert_int_equal(v.model.seal_coefficients, RBS_BULKFLOW_BLACK_JENSSEN);
    assert_true(v.model.seal_inlet_loss == 0.237 && v.model.seal_inlet_swirl == 0.183);
    assert_int_equal(v.model.trad.v_z_leakage, 1);
    assert_int_equal(v.bulk_keys_given, 1);
    const char *plain = "[traditional]\nv_z = 4.37\n";
    assert_int_equal(rbs_variant_parse(&v, plain, strlen(plain), "p.ini", NULL), RBS_OK);
    assert_int_equal(v.model.trad.v_z_leakage, 0);
    assert_true(v.model.trad.v_z == 4.37);
    assert_int_equal(v.bulk_keys_given, 0);
    assert_int_equal(v.model.seal_coefficients, RBS_BULKFLOW_CHILDS);
    static const struct { const char *text, *frag; } bad[] = {
        {"[seal]\ncoefficients = childs2\n", "b.ini:2: seal.coefficients = \"childs2\": allowed childs, black-jenssen"},
        {"[seal]\n\ninlet_loss = -1\n", "b.ini:3: seal.inlet_loss = -1 out of range (allowed -1 < x <= 100)"},
        {"[seal]\ninlet_swirl = 1.01\n", "b.ini:2: seal.inlet_swirl = 1.01 out of range (allowed 0 <= x <= 1)"},
        {"[traditional]\nv_z = Leakage\n", "b.ini:2: traditional.v_z = \"Leakage\" is neither leakage nor a finite number"},
        {"[traditional]\nv_z = 0\n", "b.ini:2: traditional.v_z = 0 out of range (allowed 0 < x <= 1000)"},
        {"[seal]\npressure_drop = 25\n[traditional]\nv_z = leakage\n", "laminar"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        rbs_error e;
        rbs_error_clear(&e);
        assert_int_equal(rbs_variant_parse(&v, bad[i].text, strlen(bad[i].text), "b.ini", &e), RBS_EINVAL);
        if (!strstr(e.msg, bad[i].frag))
            fail_msg("case %zu: \"%s\" lacks \"%s\"", i, e.msg, bad[i].frag);
    }
}

/* the validation cases hold the published numbers (doc/validation.md) */
static void test_cases(void **st)
{
    (void)st;
    const rbs_bulkflow_case *c;
    assert_int_equal(rbs_bulkflow_cases(&c), 2);
    CHECK_REL(c[0].Q, 9047e-6, 1e-15, "short Q");
    CHECK_REL(c[0].K, 3.985e6, 1e-15, "short K");
    CHECK_REL(c[0].C, 24.64e3, 1e-15, "short C");
    assert_true(isnan(c[0].M));
    CHECK_REL(c[1].Q, 4634e-6, 1e-15, "long Q");
    CHECK_REL(c[1].M, 221.5, 1e-15, "long M");
    CHECK_REL(c[1].p.length, 0.2, 1e-15, "long L");
    assert_true(c[1].p.inlet_swirl == 0.0 && c[0].p.inlet_swirl == 0.2);
    for (int i = 0; i < 2; i++)
        assert_int_equal(rbs_bulkflow_check(&c[i].p, NULL), RBS_OK);
}

TEST_MAIN(cmocka_unit_test(test_model_hooks), cmocka_unit_test(test_variant_keys), cmocka_unit_test(test_cases),
          cmocka_unit_test(test_half_swirl_is_today), cmocka_unit_test(test_pressure_balance),
          cmocka_unit_test(test_leakage_law), cmocka_unit_test(test_swirl), cmocka_unit_test(test_black_jenssen),
          cmocka_unit_test(test_eccentric), cmocka_unit_test(test_bad_input), cmocka_unit_test(test_kanki_short))
