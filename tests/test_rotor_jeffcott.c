/* test_rotor_jeffcott.c — the Jeffcott rotor topology (src/core/rotor_jeffcott.c) through the core's rotor
 * interface (rotor.c), linear stability (stability.c) and integrator (integrator.c).
 *
 * References, none of them the code under test (closed forms of the damped isotropic Jeffcott rotor: Childs,
 * Turbomachinery Rotordynamics, 1993, §3; Vance, Rotordynamics of Turbomachinery, 1988, §3):
 *  - k_e = k·ks/(k + ks) (shaft and supports in series; ks = 0: rigid, k_e = k); ω_n = √(k_e/m);
 *  - ζ = c/(2√(k_e m)): ω_d = ω_n√(1−ζ²), δ = 2πζ/√(1−ζ²);
 *  - with the cross-coupled stiffness Q the eigenvalues of m λ² + c λ + k_e ∓ iQ = 0 cross the imaginary axis
 *    at Q0 = c·ω_n (forward whirl); the forward root's real part, Re[(−c + √(c² − 4m(k_e − iQ)))/(2m)], is the
 *    growth rate a free integration shows;
 *  - the synchronous unbalance response |Z| = m e Ω²/|k_e − mΩ² + i cΩ| (Q = 0).
 * Parameters are high-entropy values (no accidental cancellations). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/integrator.h"
#include "rbs/model.h"
#include "rbs/periodic.h"
#include "rbs/rotor.h"
#include "rbs/rotor_type.h"
#include "rbs/sim.h"
#include "rbs/stability.h"

/* m, k, c, e and the support stiffness (0: rigid) of the test rotor */
static const double M = 17.37, K = 2.385e6, C = 61.3, E = 1.93e-5, KS = 4.713e6;

static void model(rbs_model *m, double ks, double c, double q, double g)
{
    rbs_model_default(m);
    m->rotor.type = &rbs_rotor_type_jeffcott;
    m->rotor.m1 = M;
    m->rotor.k1 = K;
    m->rotor.d1 = c;
    m->rotor.ks = ks;
    m->rotor.q = q;
    m->rotor.e1 = E;
    m->rotor.g = g;
}

static rbs_rotor *rotor_at(const rbs_model *m, double omega)
{
    rbs_rotor *r = NULL;
    rbs_error err = {0};
    assert_int_equal(rbs_rotor_new(&r, m, RBS_METHOD_TRAD, &err), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(r, omega, 1, &err), RBS_OK);
    return r;
}

static double ke_of(double ks) { return ks > 0.0 ? K * ks / (K + ks) : K; }

static void assert_rel(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol * fabs(want))) {
        print_error("got %.17g, want %.17g (relative %.3g > %.3g)\n", got, want, fabs(got - want) / fabs(want), tol);
        fail();
    }
}

static void test_registry(void **state)
{
    (void)state;
    const rbs_rotor_type *t = rbs_rotor_type_find("jeffcott");
    assert_ptr_equal(t, &rbs_rotor_type_jeffcott);
    assert_int_equal(t->n_state, 4);
    assert_int_equal(t->n_stations, 1);
    assert_non_null(rbs_rotor_type_param(t, "ks"));
    assert_non_null(rbs_rotor_type_param(t, "q"));
    assert_ptr_equal(rbs_rotor_type_at(0), &rbs_rotor_type_threemass);
    rbs_model m;
    rbs_model_default(&m);
    assert_ptr_equal(rbs_rotor_params_type(&m.rotor), &rbs_rotor_type_threemass);
    rbs_rotor *r = rotor_at(&m, 157.3);
    assert_int_equal(rbs_rotor_nstate(r), RBS_NSTATE);
    assert_int_equal(rbs_rotor_nstations(r), 3);
    assert_string_equal(rbs_rotor_type_name(r), "threemass");
    rbs_rotor_free(r);
    model(&m, 0.0, C, 0.0, 9.81);
    r = rotor_at(&m, 157.3);
    assert_int_equal(rbs_rotor_nstate(r), 4);
    assert_string_equal(rbs_rotor_station_name(r, 0), "disk");
    assert_null(rbs_rotor_station_name(r, 1));
    rbs_rotor_free(r);
}

/* undamped: the two oscillatory pairs (forward and backward whirl, isotropic: one double root) at
 * ω_n = √(k_e/m), δ = 0; rigid and flexible supports */
static void test_natural_frequency(void **state)
{
    (void)state;
    const double ks[2] = {0.0, KS};
    for (int s = 0; s < 2; s++) {
        rbs_model m;
        model(&m, ks[s], 0.0, 0.0, 9.81);
        rbs_rotor *r = rotor_at(&m, 211.7);
        rbs_modes md;
        rbs_error err = {0};
        assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
        assert_int_equal(md.n, 2);
        for (int k = 0; k < 2; k++) {
            assert_rel(md.wd[k], sqrt(ke_of(ks[s]) / M), 1e-9);
            assert_true(fabs(md.logdec[k]) < 1e-9);
        }
        rbs_rotor_free(r);
    }
}

/* damped: ω_d = ω_n √(1−ζ²), δ = 2πζ/√(1−ζ²); the equilibrium sags by m g / k_e */
static void test_damped_pair(void **state)
{
    (void)state;
    const double ks[2] = {0.0, KS};
    const double c = 2.0 * 0.0837 * sqrt(ke_of(KS) * M); /* ζ = 0.0837 on flexible supports */
    for (int s = 0; s < 2; s++) {
        rbs_model m;
        model(&m, ks[s], c, 0.0, 9.81);
        rbs_rotor *r = rotor_at(&m, 211.7);
        rbs_modes md;
        double eq[RBS_MAX_STATE];
        rbs_error err = {0};
        assert_int_equal(rbs_stability_modes(r, &md, eq, &err), RBS_OK);
        const double ke = ke_of(ks[s]), wn = sqrt(ke / M), z = c / (2.0 * sqrt(ke * M));
        assert_int_equal(md.n, 2);
        for (int k = 0; k < 2; k++) {
            assert_rel(md.wd[k], wn * sqrt(1.0 - z * z), 1e-9);
            assert_rel(md.logdec[k], 2.0 * M_PI * z / sqrt(1.0 - z * z), 1e-9);
        }
        assert_rel(md.max_re, -z * wn, 1e-9);
        assert_rel(eq[1], -M * 9.81 / ke, 1e-12);
        assert_true(fabs(eq[0]) < 1e-18);
        rbs_rotor_free(r);
    }
}

/* Q0 = c ω_n: stable at Q0 (1 − 1e-6), unstable at Q0 (1 + 1e-6); the core's Q0 search finds it */
static void test_q0_onset(void **state)
{
    (void)state;
    const double ks[2] = {0.0, KS};
    for (int s = 0; s < 2; s++) {
        const double q0 = C * sqrt(ke_of(ks[s]) / M);
        const double f[2] = {1.0 - 1e-6, 1.0 + 1e-6};
        for (int i = 0; i < 2; i++) {
            rbs_model m;
            model(&m, ks[s], C, q0 * f[i], 9.81);
            rbs_rotor *r = rotor_at(&m, 94.1);
            rbs_modes md;
            rbs_error err = {0};
            assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
            if (i == 0)
                assert_true(md.max_re < 0.0);
            else
                assert_true(md.max_re > 0.0);
            rbs_rotor_free(r);
        }
        rbs_model m;
        model(&m, ks[s], C, 0.0, 9.81);
        rbs_rotor *r = rotor_at(&m, 94.1);
        double q, wd;
        rbs_error err = {0};
        assert_int_equal(rbs_stability_rotor_q0(r, &q, &wd, &err), RBS_OK);
        assert_rel(q, q0, 1e-8);
        assert_rel(wd, sqrt(ke_of(ks[s]) / M), 1e-8);
        rbs_rotor_free(r);
    }
}

/* the forward root's real part Re[(−c + √(c² − 4m(k_e − iQ)))/(2m)] */
static double growth_rate(double ke, double c, double q)
{
    const double complex d = csqrt(c * c - 4.0 * M * (ke - I * q));
    const double a = creal((-c + d) / (2.0 * M)), b = creal((-c - d) / (2.0 * M));
    return fmax(a, b);
}

/* r = |(X, Y)| about the equilibrium after a free integration from a displaced disk: at 1.1 Q0 it grows, at
 * 0.9 Q0 it decays, at the forward root's rate (measured over the last half, where the other roots have died
 * away) */
static void test_integration_growth(void **state)
{
    (void)state;
    const double ke = ke_of(KS), q0 = C * sqrt(ke / M), f[2] = {0.9, 1.1};
    for (int i = 0; i < 2; i++) {
        rbs_model m;
        model(&m, KS, C, q0 * f[i], 0.0);
        rbs_rotor *r = rotor_at(&m, 94.1);
        rbs_rotor_set_unbalance(r, 0);
        rbs_integrator *it = NULL;
        rbs_error err = {0};
        assert_int_equal(rbs_integrator_new(&it, rbs_rotor_nstate(r), &err), RBS_OK);
        const double y0[4] = {3.17e-5, 0.0, 0.0, 0.0};
        const double atol[4] = {1e-22, 1e-22, 1e-20, 1e-20}; /* far below the smallest |r| (~1e-10 m) */
        rbs_ode_opts o = {.rtol = 1e-11, .atol = atol, .h_init = 1e-5};
        assert_int_equal(rbs_integrator_reset(it, rbs_rotor_rhs, r, &o, 0.0, y0, &err), RBS_OK);
        const double lam = growth_rate(ke, C, q0 * f[i]);
        const double T = 12.0 / fabs(lam), t1 = 0.5 * T;
        double r1 = NAN, r2 = NAN;
        while (rbs_integrator_t(it) < T) {
            const double tp = rbs_integrator_t(it);
            assert_int_equal(rbs_integrator_step(it, T, &err), RBS_OK);
            if (tp < t1 && rbs_integrator_t(it) >= t1) {
                double v[2];
                rbs_integrator_dense(it, t1, 0, 2, v);
                r1 = hypot(v[0], v[1]);
            }
        }
        const double *y = rbs_integrator_y(it);
        r2 = hypot(y[0], y[1]);
        const double rate = log(r2 / r1) / (rbs_integrator_t(it) - t1);
        if (i == 0)
            assert_true(r2 < 1e-2 * r1);
        else
            assert_true(r2 > 1e2 * r1);
        assert_rel(rate, lam, 1e-3);
        rbs_integrator_free(it);
        rbs_rotor_free(r);
    }
}

/* the linear unbalance response at three speeds (below, near, above ω_n) against m e Ω²/|k_e − mΩ² + icΩ| */
static void test_unbalance_response(void **state)
{
    (void)state;
    const double ks[2] = {0.0, KS};
    for (int s = 0; s < 2; s++) {
        const double ke = ke_of(ks[s]), wn = sqrt(ke / M), W[3] = {0.613 * wn, 1.0071 * wn, 2.37 * wn};
        for (int j = 0; j < 3; j++) {
            rbs_model m;
            model(&m, ks[s], C, 0.0, 9.81);
            rbs_rotor *r = rotor_at(&m, W[j]);
            double zre[6], zim[6];
            rbs_error err = {0};
            assert_int_equal(rbs_stability_unbalance_response(r, zre, zim, NULL, &err), RBS_OK);
            const double want = M * E * W[j] * W[j] / cabs(ke - M * W[j] * W[j] + I * C * W[j]);
            assert_rel(hypot(zre[0], zim[0]), want, 1e-9);
            assert_rel(hypot(zre[1], zim[1]), want, 1e-9); /* circular: |Y| = |X| */
            assert_true(isnan(zre[2]));
            rbs_modes md;
            assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
            assert_rel(md.unbalance_y1 * m.seal.clearance, want, 1e-9);
            rbs_rotor_free(r);
        }
    }
}

/* the time-domain steady state of the unbalance (after the free response has died away) against the same
 * closed form, on flexible supports near ω_n */
static void test_unbalance_integration(void **state)
{
    (void)state;
    const double ke = ke_of(KS), wn = sqrt(ke / M), W = 0.917 * wn, c = 2.0 * 0.113 * sqrt(ke * M);
    rbs_model m;
    model(&m, KS, c, 0.0, 0.0);
    rbs_rotor *r = rotor_at(&m, W);
    rbs_integrator *it = NULL;
    rbs_error err = {0};
    assert_int_equal(rbs_integrator_new(&it, 4, &err), RBS_OK);
    const double y0[4] = {0.0, 0.0, 0.0, 0.0};
    rbs_ode_opts o = {.rtol = 1e-11, .h_init = 1e-5};
    assert_int_equal(rbs_integrator_reset(it, rbs_rotor_rhs, r, &o, 0.0, y0, &err), RBS_OK);
    const double T = 40.0 / (0.113 * wn); /* e^-40 of the free response left */
    while (rbs_integrator_t(it) < T)
        assert_int_equal(rbs_integrator_step(it, T, &err), RBS_OK);
    const double *y = rbs_integrator_y(it);
    const double want = M * E * W * W / cabs(ke - M * W * W + I * c * W);
    assert_rel(hypot(y[0], y[1]), want, 1e-7);
    rbs_integrator_free(it);
    rbs_rotor_free(r);
}

/* the shooting solver (periodic.c) on the Jeffcott rotor: the unbalance orbit's radius is the closed form and
 * its Floquet multipliers are e^{λT} of the eigenvalues, the largest e^{Re λ_f T}: below 1 at 0.9 Q0, above
 * at 1.1 Q0 */
static void test_periodic_orbit(void **state)
{
    (void)state;
    const double ke = ke_of(KS), wn = sqrt(ke / M), W = 0.731 * wn, q0 = C * wn, f[3] = {0.0, 0.9, 1.1};
    for (int i = 0; i < 3; i++) {
        rbs_model m;
        model(&m, KS, C, f[i] * q0, 0.0);
        rbs_rotor *r = rotor_at(&m, W);
        rbs_periodic *p = NULL;
        rbs_error err = {0};
        assert_int_equal(rbs_periodic_new_rotor(&p, r, 1, &err), RBS_OK);
        assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
        rbs_periodic_opts o;
        rbs_periodic_opts_default(&o);
        o.tolerance = 1e-11;
        const double x[4] = {0.0, 0.0, 0.0, 0.0};
        rbs_periodic_orbit orb;
        assert_int_equal(rbs_periodic_solve(p, &o, x, &orb, &err), RBS_OK);
        const double T = 2.0 * M_PI / W;
        assert_rel(orb.max_abs, exp(growth_rate(ke, C, f[i] * q0) * T), 1e-6);
        if (i == 0) { /* Q = 0: the orbit is the synchronous response, radius m e Ω²/|k_e − mΩ² + icΩ| */
            const double want = M * E * W * W / cabs(ke - M * W * W + I * C * W);
            assert_rel(hypot(orb.x0[0], orb.x0[1]), want, 1e-7);
        }
        if (i == 1)
            assert_true(orb.max_abs < 1.0);
        if (i == 2)
            assert_true(orb.max_abs > 1.0);
        rbs_periodic_free(p);
        rbs_rotor_free(r);
    }
}

/* a simulation (sim.c) of the Jeffcott rotor: its kept window's amplitude of x1 and y1 is the closed form
 * (clearance units of the disk's scale), the second station's record 0 */
static void test_sim_run(void **state)
{
    (void)state;
    const double ke = ke_of(0.0), wn = sqrt(ke / M), W = 1.173 * wn, c = 2.0 * 0.0613 * sqrt(ke * M);
    rbs_model m;
    model(&m, 0.0, c, 0.0, 9.81);
    rbs_rotor *r = rotor_at(&m, W);
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.tolerance = 1e-10;
    rbs_sim_result *res = NULL;
    rbs_integrator *it = NULL;
    rbs_error err = {0};
    assert_int_equal(rbs_sim_result_new(&res, &o, &err), RBS_OK);
    assert_int_equal(rbs_integrator_new(&it, rbs_rotor_nstate(r), &err), RBS_OK);
    double y0[RBS_MAX_STATE];
    assert_int_equal(rbs_rotor_equilibrium(r, y0, NULL, &err), RBS_OK);
    assert_int_equal(rbs_sim_run(r, it, &o, y0, res, &err), RBS_OK);
    assert_int_equal(res->outcome, RBS_OUTCOME_OK);
    const double want = M * E * W * W / cabs(ke - M * W * W + I * c * W) / m.seal.clearance;
    assert_rel(res->amplitude[0], want, 1e-6);
    assert_rel(res->amplitude[1], want, 1e-6);
    assert_rel(res->mean[1], -M * 9.81 / ke / m.seal.clearance, 1e-6);
    assert_true(res->amplitude[2] == 0.0 && res->amplitude[3] == 0.0);
    rbs_integrator_free(it);
    rbs_sim_result_free(res);
    rbs_rotor_free(r);
}

/* the threemass topology's seal and bearing accessors are unavailable for the Jeffcott rotor (it has neither):
 * 1 with zero values, never clamped; its static residual (the threemass's balance) NaN */
static void test_accessors(void **state)
{
    (void)state;
    rbs_model m;
    model(&m, KS, C, 0.0, 9.81);
    rbs_rotor *r = rotor_at(&m, 173.9);
    rbs_seal_coeffs c = {1.0, 1.0, 1.0, 1.0};
    assert_int_equal(rbs_rotor_seal_at(r, 0.137, &c), 1);
    assert_true(c.K == 0.0 && c.D == 0.0 && c.Mf == 0.0 && c.tau == 0.0);
    double Fx = 1.0, Fy = 1.0, Kb[4] = {1, 1, 1, 1}, Cb[4] = {1, 1, 1, 1};
    assert_int_equal(rbs_rotor_bearing_force(r, 1e-6, -2e-6, 0.0, 0.0, &Fx, &Fy), 1);
    assert_true(Fx == 0.0 && Fy == 0.0);
    assert_int_equal(rbs_rotor_bearing_coeffs(r, 1e-6, -2e-6, Kb, Cb), 1);
    for (int i = 0; i < 4; i++)
        assert_true(Kb[i] == 0.0 && Cb[i] == 0.0);
    assert_int_equal(rbs_rotor_seal_force(r, 1e-6, -2e-6, 0.0, 0.0, &Fx, &Fy), 1);
    const double y[4] = {3.1e-5, -7.3e-5, 0.0, 0.0};
    assert_int_equal(rbs_rotor_clamped(r, y), 0);
    double res[2];
    rbs_rotor_static_residual(r, y, res);
    assert_true(isnan(res[0]) && isnan(res[1]));
    double mass, unb;
    rbs_rotor_disk_linear(r, y, 173.9, &mass, &unb);
    assert_true(mass == M);
    assert_rel(unb, M * E * 173.9 * 173.9, 1e-15);
    rbs_rotor_free(r);
}

/* parameters outside the topology's range are refused by name */
static void test_invalid(void **state)
{
    (void)state;
    rbs_model m;
    model(&m, 0.0, C, 0.0, 9.81);
    m.rotor.ks = -1.0;
    rbs_rotor *r = NULL;
    rbs_error err = {0};
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, &err), RBS_EINVAL);
    assert_null(r);
    assert_non_null(strstr(err.msg, "jeffcott"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_registry),           cmocka_unit_test(test_natural_frequency),
        cmocka_unit_test(test_damped_pair),        cmocka_unit_test(test_q0_onset),
        cmocka_unit_test(test_integration_growth), cmocka_unit_test(test_unbalance_response),
        cmocka_unit_test(test_unbalance_integration), cmocka_unit_test(test_periodic_orbit),
        cmocka_unit_test(test_sim_run),            cmocka_unit_test(test_accessors),
        cmocka_unit_test(test_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
