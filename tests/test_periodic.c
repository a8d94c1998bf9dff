/* test_periodic.c — analytic Jacobians (rotor.c, bearing.c) and the shooting / Floquet module (periodic.c).
 *
 * References, none of them the code under test:
 *  - Jacobians against central differences of the right-hand sides they differentiate, at random states;
 *  - a linear forced damped oscillator pair: the periodic solution in closed form (complex amplitude
 *    F/(ω² − Ω² + 2iζωΩ)) and the multipliers exp(λ_i T), λ = −ζω ± iω√(1−ζ²), also for Pⁿ (exp(nλT));
 *  - Liouville's formula det M = exp(∫₀ᵀ tr J dt) on the rotor (det by LU, the integral by quadrature);
 *  - the monodromy against central differences of the stroboscopic map computed by a separate plain
 *    integration of the state (no variational equations);
 *  - a forced system with a known Neimark–Sacker point: a linear oscillator whose damping c0 − c1Ω crosses
 *    zero at Ω* = c0/c1, driven one-way into a forced oscillator (block-triangular Jacobian on the orbit, so
 *    the multipliers are exp(λ T) of the oscillator: |μ| = 1 exactly at Ω*, arg μ = 2π ω0/Ω* mod 2π);
 *    a scalar one whose multiplier crosses +1 (fold type);
 *  - a Hopf normal form with quintic saturation, z' = (c1(Ω − Ω*) + iω0) z + (b|z|² − |z|⁴) z, driven
 *    one-way into a forced oscillator: b < 0 is supercritical (cycle r² = (b + √(b² + 4δ))/2 from zero),
 *    b > 0 subcritical with the large cycle down to δ = −b²/4, i.e. an analytic hysteresis width
 *    b²/(4 c1); time-domain run-up / coast-down sweeps here measure the amplitudes;
 *  - the rotor's period-3 orbit (pump-default, traditional, 1061.37 rad/s): a fixed point of P³ but not of P,
 *    its monodromy against central differences of P³ and the chain rule over the three points, Liouville
 *    over 3T; the period-n pass of a sweep on it (and on a speed where P² only has the period-1 orbit);
 *  - pump-default: the located loss of synchronous stability converged in the integrator tolerance
 *    (1e-8 against 1e-10) and below the time-domain grid events (which are biased upward);
 *  - the Floquet pass of a sweep (rbs_periodic_sweep) on a hand-made pump-default sweep: every orbit of the
 *    continued branch equals a fresh Newton solve from the static equilibrium, the located speed is
 *    bracketed by fresh solves 0.006 rad/s either side (stable below, unstable above), 1 and 2 threads
 *    give the same bits; the transient class on synthetic growing / settled / decaying spirals. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "testutil.h"
#include "testvariant.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/bearing.h"
#include "rbs/integrator.h"
#include "rbs/periodic.h"
#include "rbs/results.h"
#include "rbs/rotor.h"
#include "rbs/sim.h"
#include "rbs/spectrum.h"
#include "rbs/stability.h"
#include "rbs/variant.h"
#include "rbs/warnings.h"

static uint64_t rng_state = 0x9e710d1cull;
static double urand(void) { return test_uniform(&rng_state); }
static double urange(double a, double b) { return a + (b - a) * urand(); }

/* ---------------------------------------------------------------------------------------------------- */
/* Jacobians */

static void test_bearing_jacobian(void **state)
{
    (void)state;
    double worst = 0.0;
    for (int trial = 0; trial < 400; trial++) {
        const double rho = 0.93 * sqrt(urand()), th = urange(-M_PI, M_PI);
        const double q[4] = {rho * cos(th), rho * sin(th), urange(-0.8, 0.8), urange(-0.8, 0.8)};
        double fx, fy, dfx[4], dfy[4], gx, gy;
        assert_int_equal(rbs_bearing_force_dimless_jac(q[0], q[1], q[2], q[3], &fx, &fy, dfx, dfy), 0);
        assert_int_equal(rbs_bearing_force_dimless(q[0], q[1], q[2], q[3], &gx, &gy), 0);
        assert_double_equal(fx, gx, 1e-13 * fmax(fabs(gx), fabs(gy))); /* the force function's value */
        assert_double_equal(fy, gy, 1e-13 * fmax(fabs(gx), fabs(gy)));
        double fmag = fmax(fabs(fx), fabs(fy));
        for (int k = 0; k < 4; k++) {
            double qp[4], qm[4], pxp, pyp, pxm, pym;
            memcpy(qp, q, sizeof q);
            memcpy(qm, q, sizeof q);
            const double h = 1e-6 * (k < 2 ? 1.0 - rho : 1.0);
            qp[k] += h;
            qm[k] -= h;
            rbs_bearing_force_dimless(qp[0], qp[1], qp[2], qp[3], &pxp, &pyp);
            rbs_bearing_force_dimless(qm[0], qm[1], qm[2], qm[3], &pxm, &pym);
            const double ex = (pxp - pxm) / (2 * h), ey = (pyp - pym) / (2 * h);
            const double sc = fmax(fmax(fabs(ex), fabs(ey)), fmag);
            worst = fmax(worst, fmax(fabs(ex - dfx[k]), fabs(ey - dfy[k])) / sc);
        }
    }
    print_message("bearing Jacobian vs central differences: worst relative %.3g\n", worst);
    assert_true(worst < 1e-6);
    /* contact and the r = 0 point */
    double fx, fy, d1[4], d2[4];
    assert_int_equal(rbs_bearing_force_dimless_jac(0.8, 0.6, 0.1, 0.2, &fx, &fy, d1, d2), 1);
    assert_true(fx == 0.0 && d1[0] == 0.0 && d2[3] == 0.0);
    assert_int_equal(rbs_bearing_force_dimless_jac(0.2, 0.3, -0.15, 0.1, &fx, &fy, d1, d2), 0);
    assert_true(fx == 0.0 && fy == 0.0);
    /* dimensional form: chain rule with the scales */
    rbs_bearing_params b = {.radius = 0.025, .length = 0.02, .clearance = 8e-5, .viscosity = 0.018};
    double Fx, Fy, dX[4], dY[4], gx2, gy2, dgx[4], dgy[4];
    const double W = 523.7, c = b.clearance;
    assert_int_equal(rbs_bearing_force_jac(&b, W, 0.31 * c, -0.42 * c, 0.05 * c * W, 0.11 * c * W, &Fx, &Fy, dX, dY), 0);
    rbs_bearing_force_dimless_jac(0.31, -0.42, 0.05, 0.11, &gx2, &gy2, dgx, dgy);
    const double s = rbs_bearing_scale(&b, W);
    assert_double_equal(Fx, s * gx2, 1e-12 * fabs(Fx));
    assert_double_equal(dX[0], s / c * dgx[0], 1e-12 * fabs(dX[0]));
    assert_double_equal(dY[3], s / (c * W) * dgy[3], 1e-12 * fabs(dY[3]));
}

/* analytic rotor Jacobian vs central differences of rbs_rotor_rhs at (t, y), rows compared in scaled
 * units (entry error over the row's largest entry of S⁻¹ J S) */
static double rotor_jac_check(rbs_rotor *r, int trials, double step)
{
    double sc[RBS_NSTATE], worst = 0.0;
    rbs_rotor_scales(r, sc);
    const double W = rbs_rotor_speed(r);
    for (int trial = 0; trial < trials; trial++) {
        double y[RBS_NSTATE], J[144];
        for (int b = 0; b < 3; b++) {
            const double rr = (b == 0 ? 0.85 : 0.8) * sqrt(urand()), th = urange(-M_PI, M_PI);
            y[2 * b] = rr * cos(th) * sc[2 * b];
            y[2 * b + 1] = rr * sin(th) * sc[2 * b + 1];
        }
        for (int i = 6; i < 12; i++)
            y[i] = urange(-0.6, 0.6) * sc[i];
        const double t = urange(0.0, 2 * M_PI / W);
        assert_int_equal(rbs_rotor_jacobian_analytic(t, y, J, r), 0);
        for (int k = 0; k < RBS_NSTATE; k++) {
            double yp[RBS_NSTATE], ym[RBS_NSTATE], fp[RBS_NSTATE], fm[RBS_NSTATE];
            memcpy(yp, y, sizeof y);
            memcpy(ym, y, sizeof y);
            const double h = step * sc[k];
            yp[k] += h;
            ym[k] -= h;
            assert_int_equal(rbs_rotor_rhs(t, yp, fp, r), 0);
            assert_int_equal(rbs_rotor_rhs(t, ym, fm, r), 0);
            for (int i = 0; i < RBS_NSTATE; i++)
                J[i * RBS_NSTATE + k] -= (fp[i] - fm[i]) / (2 * h); /* J now holds analytic − FD */
        }
        /* row scale from the analytic matrix recomputed */
        double Ja[144];
        rbs_rotor_jacobian_analytic(t, y, Ja, r);
        /* J·w without J (rbs_rotor_jvp, the Lyapunov tangent's) equals the matrix product to rounding, in
         * scaled units (w = S u, compared as S⁻¹ J S u against the row's |S⁻¹ J S| |u|) */
        double u[RBS_NSTATE], w[RBS_NSTATE], Jw[RBS_NSTATE];
        for (int k = 0; k < RBS_NSTATE; k++) {
            u[k] = urange(-1.0, 1.0);
            w[k] = sc[k] * u[k];
        }
        assert_int_equal(rbs_rotor_jvp(t, y, w, Jw, r), 0);
        for (int i = 0; i < RBS_NSTATE; i++) {
            double mw = 0.0, am = 0.0;
            for (int k = 0; k < RBS_NSTATE; k++) {
                mw += Ja[i * RBS_NSTATE + k] * w[k];
                am += fabs(Ja[i * RBS_NSTATE + k] * w[k]);
            }
            if (!(fabs(Jw[i] - mw) <= 1e-12 * am + 1e-300))
                fail_msg("jvp row %d: %.17g, J w %.17g (|J||w| %.3g)", i, Jw[i], mw, am);
        }
        for (int i = 0; i < RBS_NSTATE; i++) {
            double rs = 0.0, re = 0.0;
            for (int k = 0; k < RBS_NSTATE; k++) {
                rs = fmax(rs, fabs(Ja[i * RBS_NSTATE + k]) * sc[k] / sc[i]);
                re = fmax(re, fabs(J[i * RBS_NSTATE + k]) * sc[k] / sc[i]);
            }
            worst = fmax(worst, re / rs);
        }
    }
    return worst;
}

static void test_rotor_jacobian(void **state)
{
    rbs_variant *v = *state;
    rbs_error err;
    const double speeds[] = {143.7, 387.3, 726.9, 1187.4};
    for (int method = 0; method < 2; method++) {
        rbs_rotor *r = NULL;
        assert_int_equal(rbs_rotor_new(&r, &v->model, method, &err), RBS_OK);
        for (int fast = 1; fast >= 0; fast--) {
            if (!fast && method == RBS_METHOD_TRAD)
                continue;
            for (size_t s = 0; s < 4; s++) {
                if (!fast && s % 2) /* the direct path is slow: two speeds */
                    continue;
                assert_int_equal(rbs_rotor_set_speed(r, speeds[s], fast, &err), RBS_OK);
                const double w = rotor_jac_check(r, fast ? 40 : 8, 1e-6);
                print_message("rotor Jacobian %s%s at %g rad/s: worst scaled relative error %.3g\n",
                              rbs_method_name(method), fast ? "" : " (direct)", speeds[s], w);
                assert_true(w < (fast ? 1e-6 : 1e-5));
                /* the autonomous part agrees with the finite-difference rbs_rotor_jacobian */
                double y[RBS_NSTATE], Jfd[144], Ja[144];
                assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, &err), RBS_OK);
                assert_int_equal(rbs_rotor_jacobian(r, y, Jfd, &err), RBS_OK);
                rbs_rotor_set_unbalance(r, 0);
                assert_int_equal(rbs_rotor_jacobian_analytic(0.37, y, Ja, r), 0);
                rbs_rotor_set_unbalance(r, 1);
                double sc[RBS_NSTATE], d = 0.0, mx = 0.0;
                rbs_rotor_scales(r, sc);
                for (int i = 0; i < 144; i++) {
                    const double f = sc[i % 12] / sc[i / 12];
                    d = fmax(d, fabs(Ja[i] - Jfd[i]) * f);
                    mx = fmax(mx, fabs(Ja[i]) * f);
                }
                assert_true(d < 1e-6 * mx);
            }
        }
        /* outside the range */
        double y[RBS_NSTATE] = {0}, J[144];
        y[0] = 1.01 * v->model.seal.clearance;
        assert_int_equal(rbs_rotor_jacobian_analytic(0.0, y, J, r), 1);
        assert_int_equal(rbs_rotor_jvp(0.0, y, y, J, r), 1);
        y[0] = 0.0;
        y[2] = 1.01 * v->model.bearing.clearance;
        assert_int_equal(rbs_rotor_jacobian_analytic(0.0, y, J, r), 1);
        assert_int_equal(rbs_rotor_jvp(0.0, y, y, J, r), 1);
        rbs_rotor_free(r);
    }
}

/* ---------------------------------------------------------------------------------------------------- */
/* Generic test systems */

/* Two oscillators A (y0, y1) and B (y2, y3), both forced at Ω, A driving B one way:
 *   y0'' + (c_A − c_slope Ω) y0' + k_A y0 = F_A cos Ωt,
 *   y2'' + c_B y2' + k_B y2 + β y2³ = F_B cos Ωt + γ y0².
 * With γ = β = 0 two linear damped oscillators (closed-form orbit and multipliers); with F_A = 0, γ, β != 0
 * a forced oscillator B driven by an autonomous A whose damping crosses zero at Ω* = c_A / c_slope (a known
 * Neimark–Sacker point). Scales: 1 for displacements, Ω for velocities. */
typedef struct osc2 {
    double k[2], c[2], F[2]; /* stiffness, damping and forcing of A and B */
    double c_slope, gam, beta, W;
} osc2;

static int osc2_rhs(double t, const double *y, double *f, void *ctx)
{
    const osc2 *s = ctx;
    const double cw = cos(s->W * t);
    f[0] = y[1];
    f[1] = s->F[0] * cw - (s->c[0] - s->c_slope * s->W) * y[1] - s->k[0] * y[0];
    f[2] = y[3];
    f[3] = s->F[1] * cw + s->gam * y[0] * y[0] - s->c[1] * y[3] - s->k[1] * y[2] - s->beta * y[2] * y[2] * y[2];
    return 0;
}

static int osc2_jac(double t, const double *y, double *J, void *ctx)
{
    (void)t;
    const osc2 *s = ctx;
    memset(J, 0, 16 * sizeof *J);
    J[1] = 1;
    J[4] = -s->k[0];
    J[5] = -(s->c[0] - s->c_slope * s->W);
    J[11] = 1;
    J[12] = 2 * s->gam * y[0];
    J[14] = -s->k[1] - 3 * s->beta * y[2] * y[2];
    J[15] = -s->c[1];
    return 0;
}

static int osc2_setp(void *ctx, double p, double *period, double *scale, rbs_error *err)
{
    (void)err;
    osc2 *s = ctx;
    s->W = p;
    *period = 2 * M_PI / p;
    scale[0] = scale[2] = 1.0;
    scale[1] = scale[3] = p;
    return RBS_OK;
}

/* A shooter for the osc2 system s, with options at tolerance 1e-11 in *o; the caller frees it. */
static rbs_periodic *osc2_shooter(osc2 *s, rbs_periodic_opts *o)
{
    rbs_periodic_problem pr = {.n = 4, .rhs = osc2_rhs, .jac = osc2_jac, .set_param = osc2_setp, .ctx = s};
    rbs_periodic *p = NULL;
    rbs_error err;
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_OK);
    rbs_periodic_opts_default(o);
    o->tolerance = 1e-11;
    return p;
}

static int cmp_c(const void *a, const void *b)
{
    const double complex x = *(const double complex *)a, y = *(const double complex *)b;
    if (cimag(x) != cimag(y))
        return cimag(x) < cimag(y) ? -1 : 1;
    return (creal(x) > creal(y)) - (creal(x) < creal(y));
}

/* Largest Lyapunov exponent from the variational equations (rbs_periodic_lyapunov).
 * Periodic: two damped linear oscillators (osc2 with γ = β = 0): every solution approaches the forced orbit
 * and the exponents are −ζω (underdamped), so the largest is −min(ζ1ω1, ζ2ω2) per unit time, exactly
 * −min(ζω)·T per period. Chaotic: Ueda's forced Duffing oscillator x'' + 0.05 x' + x³ = 7.5 cos t (B of osc2,
 * A at rest), a classical strange attractor: the exponent must be positive beyond 3 standard errors and
 * agree with an independent estimate, Benettin's two nearby trajectories renormalised every period (plain
 * shots, no variational equations). */
static void test_lyapunov(void **state)
{
    (void)state;
    {
        const double w1 = 3.17, z1 = 0.083, w2 = 5.41, z2 = 0.0371, F = 2.385;
        osc2 s = {.k = {w1 * w1, w2 * w2}, .c = {2 * z1 * w1, 2 * z2 * w2}, .F = {F, 0.7}};
        rbs_periodic_opts o;
        rbs_periodic *p = osc2_shooter(&s, &o);
        rbs_error err = RBS_ERROR_INIT;
        const double W = 2.9137, T = 2 * M_PI / W;
        assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
        const double x0[4] = {0.3, -0.2, 0.1, 0.05};
        double lam, se;
        unsigned long nf = 0;
        assert_int_equal(rbs_periodic_lyapunov(p, &o, x0, 20, 200, 10, &lam, &se, &nf, &err), RBS_OK);
        const double exact = -fmin(z1 * w1, z2 * w2) * T;
        print_message("linear: lambda %.6f per period (exact %.6f), se %.2g\n", lam, exact, se);
        assert_true(fabs(lam - exact) < 0.02 * fabs(exact));
        assert_true(lam + RBS_LYAP_SIGMAS * se < 0.0); /* negative beyond its error */
        assert_true(nf > 0);
        /* argument errors */
        assert_int_equal(rbs_periodic_lyapunov(p, &o, x0, 0, 15, 10, &lam, &se, NULL, &err), RBS_EINVAL);
        rbs_error_clear(&err);
        assert_int_equal(rbs_periodic_lyapunov(p, &o, x0, 0, 10, 1, &lam, &se, NULL, &err), RBS_EINVAL);
        rbs_periodic_free(p);
    }
    {
        osc2 s = {.k = {1.0, 0.0}, .c = {0.3, 0.05}, .F = {0.0, 7.5}, .beta = 1.0};
        rbs_periodic_opts o;
        rbs_periodic *p = osc2_shooter(&s, &o);
        o.tolerance = 1e-10;
        rbs_error err;
        assert_int_equal(rbs_periodic_set_param(p, 1.0, &err), RBS_OK);
        double x[4] = {0.0, 0.0, 2.385, 0.0}, xT[4];
        for (int k = 0; k < 300; k++) { /* onto the attractor */
            assert_int_equal(rbs_periodic_map(p, &o, x, xT, NULL, NULL, NULL, &err), RBS_OK);
            memcpy(x, xT, sizeof x);
        }
        double lam, se;
        const unsigned N = 1000;
        assert_int_equal(rbs_periodic_lyapunov(p, &o, x, 0, N, 10, &lam, &se, NULL, &err), RBS_OK);
        /* Benettin: a second trajectory 1e-8 away (scaled), renormalised every period, same N periods */
        double y[4], yT[4], sum = 0.0;
        const double d0 = 1e-8, sc[4] = {1, 1, 1, 1}; /* osc2 scales at Ω = 1 */
        for (int q = 0; q < 4; q++)
            y[q] = x[q] + d0 * sc[q] * 0.5;
        for (unsigned k = 0; k < N; k++) {
            assert_int_equal(rbs_periodic_map(p, &o, x, xT, NULL, NULL, NULL, &err), RBS_OK);
            assert_int_equal(rbs_periodic_map(p, &o, y, yT, NULL, NULL, NULL, &err), RBS_OK);
            double d = 0.0;
            for (int q = 0; q < 4; q++)
                d += (yT[q] - xT[q]) * (yT[q] - xT[q]) / (sc[q] * sc[q]);
            d = sqrt(d);
            sum += log(d / d0);
            for (int q = 0; q < 4; q++) {
                x[q] = xT[q];
                y[q] = xT[q] + (yT[q] - xT[q]) * d0 / d;
            }
        }
        const double ben = sum / N;
        print_message("Ueda: lambda %.4f ± %.4f per period (%.4f per unit time); Benettin %.4f\n", lam, se,
                      lam / (2 * M_PI), ben);
        assert_true(lam > RBS_LYAP_SIGMAS * se);
        assert_true(lam > RBS_LYAP_FLOOR);
        assert_true(fabs(lam - ben) < 3.0 * se + 0.02 * lam);
        /* of the order of 0.1 per unit time, as reported for Ueda's attractor */
        assert_true(lam / (2 * M_PI) > 0.05 && lam / (2 * M_PI) < 0.2);
        rbs_periodic_free(p);
    }
}

static void test_linear_oscillator(void **state)
{
    (void)state;
    const double w1 = 3.17, z1 = 0.083, w2 = 5.41, z2 = 0.0371, F = 2.385; /* A forced, B free */
    osc2 s = {.k = {w1 * w1, w2 * w2}, .c = {2 * z1 * w1, 2 * z2 * w2}, .F = {F, 0.0}};
    rbs_periodic_opts o;
    rbs_periodic *p = osc2_shooter(&s, &o);
    rbs_error err = RBS_ERROR_INIT;
    const double W = 2.9137;
    assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
    const double T = 2 * M_PI / W;
    for (unsigned nper = 1; nper <= 3; nper++) {
        o.period_n = nper;
        rbs_periodic_orbit orb;
        const double x0[4] = {0.3, -0.2, 0.1, 0.05};
        assert_int_equal(rbs_periodic_solve(p, &o, x0, &orb, &err), RBS_OK);
        assert_true(orb.residual <= 1e-10);
        assert_true(orb.iterations <= 2); /* a linear map: one Newton step (plus one for round-off) */
        /* closed-form periodic solution at t = 0: x = Re(A), x' = Re(iΩA), A = F/(ω² − Ω² + 2iζωΩ) */
        const double complex A = F / (w1 * w1 - W * W + 2 * I * z1 * w1 * W);
        assert_double_equal(orb.x0[0], creal(A), 1e-8 * cabs(A));
        assert_double_equal(orb.x0[1], creal(I * W * A), 1e-8 * W * cabs(A));
        assert_double_equal(orb.x0[2], 0.0, 1e-12);
        /* multipliers exp(nλT) */
        double complex ex[4], got[4];
        const double wz[2][2] = {{w1, z1}, {w2, z2}};
        for (int b = 0; b < 2; b++) {
            const double complex lam = -wz[b][1] * wz[b][0] + I * wz[b][0] * sqrt(1 - wz[b][1] * wz[b][1]);
            ex[2 * b] = cexp(lam * (double)nper * T);
            ex[2 * b + 1] = conj(ex[2 * b]);
        }
        for (int i = 0; i < 4; i++)
            got[i] = orb.mu_re[i] + I * orb.mu_im[i];
        qsort(ex, 4, sizeof ex[0], cmp_c);
        qsort(got, 4, sizeof got[0], cmp_c);
        double worst = 0.0;
        for (int i = 0; i < 4; i++)
            worst = fmax(worst, cabs(got[i] - ex[i]));
        print_message("linear oscillators, P^%u: multipliers off exp(n lambda T) by %.3g\n", nper, worst);
        assert_true(worst < 1e-9);
        /* sorted by decreasing modulus; max_abs and crit_arg consistent */
        for (int i = 1; i < 4; i++)
            assert_true(hypot(orb.mu_re[i], orb.mu_im[i]) <= hypot(orb.mu_re[i - 1], orb.mu_im[i - 1]) * (1 + 1e-15));
        assert_double_equal(orb.max_abs, hypot(orb.mu_re[0], orb.mu_im[0]), 0.0);
        const double lead = exp(-z2 * w2 * (double)nper * T); /* oscillator 2 is the least damped */
        assert_double_equal(orb.max_abs, lead, 1e-9);
        double ea = fmod(w2 * sqrt(1 - z2 * z2) * (double)nper * T, 2 * M_PI);
        if (ea > M_PI)
            ea = 2 * M_PI - ea;
        assert_double_equal(orb.crit_arg, ea, 1e-8);
    }
    /* the line the critical mode (oscillator 2, seen in component 2) shows: ω_d/Ω, whatever the folding of
     * arg μ — 1.857 (arg/2π = 0.143), 0.58 (arg/2π = 0.42: the 1 − arg/2π line) and 0.42 */
    {
        const double wd = w2 * sqrt(1 - z2 * z2), want[3] = {wd / W, 0.58, 0.42};
        for (int c = 0; c < 3; c++) {
            assert_int_equal(rbs_periodic_set_param(p, wd / want[c], &err), RBS_OK);
            rbs_periodic_orbit orb;
            const double x0[4] = {0.3, -0.2, 0.1, 0.05};
            double order = 0.0, share = 0.0;
            o.period_n = 1;
            assert_int_equal(rbs_periodic_solve(p, &o, x0, &orb, &err), RBS_OK);
            assert_int_equal(rbs_periodic_line_order(p, &o, &orb, 2, &order, &share, &err), RBS_OK);
            print_message("linear oscillators: line order %.6f (share %.3f), arg/2pi %.4f, expected %.6f\n", order,
                          share, orb.crit_arg / (2 * M_PI), want[c]);
            assert_double_equal(order, want[c], 1e-9);
            assert_true(share > 0.99);
        }
        assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
        double order;
        rbs_periodic_orbit orb;
        const double x0[4] = {0.3, -0.2, 0.1, 0.05};
        assert_int_equal(rbs_periodic_solve(p, &o, x0, &orb, &err), RBS_OK);
        assert_int_equal(rbs_periodic_line_order(p, &o, &orb, 4, &order, NULL, &err), RBS_EINVAL);
    }
    /* Liouville on this system: ∫ tr J = −(2ζ1ω1 + 2ζ2ω2) T */
    o.period_n = 1;
    double x0[4] = {0.1, 0.2, 0.3, 0.4}, xT[4], M[16], trJ = 0;
    assert_int_equal(rbs_periodic_map(p, &o, x0, xT, M, &trJ, NULL, &err), RBS_OK);
    assert_double_equal(trJ, -2 * (z1 * w1 + z2 * w2) * T, 1e-10);
    rbs_periodic_free(p);
}

/* ---------------------------------------------------------------------------------------------------- */
/* Rotor: Liouville and the monodromy against differences of the map */

static double log_abs_det(const double *A, int n)
{
    double B[144];
    lapack_int piv[12];
    memcpy(B, A, (size_t)(n * n) * sizeof *B);
    if (LAPACKE_dgetrf(LAPACK_ROW_MAJOR, n, n, B, n, piv) != 0)
        return NAN;
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += log(fabs(B[i * n + i]));
    return s;
}

/* Pⁿ by a plain state integration (no variational equations) */
static int plain_map(const rbs_rotor *r, rbs_integrator *it, double tol, const double *x0, double *xT, unsigned nper)
{
    double sc[RBS_NSTATE], atol[RBS_NSTATE];
    rbs_rotor_scales(r, sc);
    for (int i = 0; i < RBS_NSTATE; i++)
        atol[i] = tol * sc[i];
    const double T = nper * 2 * M_PI / rbs_rotor_speed(r);
    rbs_ode_opts oo = {.rtol = tol, .atol = atol, .h_init = T / 200, .h_max = T / 8};
    rbs_error err;
    int st = rbs_integrator_reset(it, rbs_rotor_rhs, (void *)r, &oo, 0.0, x0, &err);
    while (st == RBS_OK && rbs_integrator_t(it) < T)
        st = rbs_integrator_step(it, T, &err);
    memcpy(xT, rbs_integrator_y(it), RBS_NSTATE * sizeof *xT);
    return st;
}

/* Scaled deviation of A from M (both n×n monodromies at the same point, scales sc), and M's largest scaled
 * entry in *mx; a NULL A means: against central differences of a plain-integration Pⁿ from x0 (tolerance
 * 1e-13, steps 1e-4 of the scales). */
static double monodromy_dev(const rbs_rotor *r, rbs_integrator *it, const double *sc, const double *x0,
                            const double *M, const double *A, unsigned nper, double *mx)
{
    double worst = 0.0;
    *mx = 0.0;
    for (int j = 0; j < RBS_NSTATE; j++) {
        double xp[RBS_NSTATE], xm[RBS_NSTATE], fp[RBS_NSTATE], fm[RBS_NSTATE];
        const double h = 1e-4 * sc[j];
        if (!A) {
            memcpy(xp, x0, sizeof xp);
            memcpy(xm, x0, sizeof xm);
            xp[j] += h;
            xm[j] -= h;
            assert_int_equal(plain_map(r, it, 1e-13, xp, fp, nper), RBS_OK);
            assert_int_equal(plain_map(r, it, 1e-13, xm, fm, nper), RBS_OK);
        }
        for (int i = 0; i < RBS_NSTATE; i++) {
            const double va = M[i * RBS_NSTATE + j] * sc[j] / sc[i];
            const double other = A ? A[i * RBS_NSTATE + j] : (fp[i] - fm[i]) / (2 * h);
            worst = fmax(worst, fabs(other * sc[j] / sc[i] - va));
            *mx = fmax(*mx, fabs(va));
        }
    }
    return worst;
}

/* A pump-default rotor (method) with its shooter at speed w, options at the tolerance tol, and the static
 * equilibrium there in y; the caller frees *p and *r. */
static void rotor_shooter(const rbs_variant *v, int method, double w, double tol, rbs_rotor **r, rbs_periodic **p,
                          rbs_periodic_opts *o, double *y)
{
    rbs_error err;
    assert_int_equal(rbs_rotor_new(r, &v->model, method, &err), RBS_OK);
    assert_int_equal(rbs_periodic_new_rotor(p, *r, 1, &err), RBS_OK);
    rbs_periodic_opts_default(o);
    o->tolerance = tol;
    assert_int_equal(rbs_periodic_set_param(*p, w, &err), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(*r, y, NULL, &err), RBS_OK);
}

static void test_rotor_liouville_and_fd(void **state)
{
    rbs_variant *v = *state;
    rbs_error err;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, &err), RBS_OK);
    const double speeds[] = {412.9, 738.3, 1003.7, 1377.1};
    for (int method = 0; method < 2; method++) {
        rbs_rotor *r = NULL;
        rbs_periodic *p = NULL;
        rbs_periodic_opts o;
        double y[RBS_NSTATE];
        rotor_shooter(v, method, speeds[0], 1e-11, &r, &p, &o, y);
        int checked = 0;
        for (size_t k = 0; k < 4; k++) {
            assert_int_equal(rbs_periodic_set_param(p, speeds[k], &err), RBS_OK);
            rbs_periodic_orbit orb;
            int st = rbs_periodic_solve(p, &o, y, &orb, &err);
            if (st != RBS_OK)
                fail_msg("%s", err.msg);
            memcpy(y, orb.x0, sizeof y);
            double xT[RBS_NSTATE], M[144], trJ = 0.0;
            assert_int_equal(rbs_periodic_map(p, &o, orb.x0, xT, M, &trJ, NULL, &err), RBS_OK);
            /* Liouville. The multipliers span many decades (the oil film damps fast), and the smallest are
             * resolved only to the absolute tolerance, so compare log|det| with a tolerance set by the
             * smallest multiplier it would take to move it: a relative error e of μ_min moves it by e. */
            const double ld = log_abs_det(M, RBS_NSTATE);
            const double mu_min = hypot(orb.mu_re[11], orb.mu_im[11]);
            print_message("%s %g rad/s: log|det M| = %.9g, int tr J = %.9g, |mu| %.6g .. %.3g, Newton %u its, "
                          "residual %.2g\n", rbs_method_name(method), speeds[k], ld, trJ, orb.max_abs, mu_min,
                          orb.iterations, orb.residual);
            assert_true(orb.residual <= 1e-10);
            checked += mu_min > 1e-10;
            if (mu_min > 1e-10)
                assert_true(fabs(ld - trJ) < 1e-7 * fabs(trJ));
            else /* multipliers below the absolute tolerance are not resolved: no claim on det M */
                print_message("  (smallest multiplier below the tolerance: Liouville not checked here)\n");
            /* monodromy against central differences of a plain-integration map, scaled units */
            double mx;
            const double worst = monodromy_dev(r, it, rbs_periodic_scale(p), orb.x0, M, NULL, 1, &mx);
            print_message("  monodromy vs differences of the map: %.3g of max |entry| %.3g\n", worst / mx, mx);
            assert_true(worst <= 1e-6 * mx);
        }
        assert_true(checked >= 2);
        rbs_periodic_free(p);
        rbs_rotor_free(r);
    }
    rbs_integrator_free(it);
}

/* The rotor's period-3 orbit: pump-default, traditional seal, inside the window the sweeps classify
 * period-3 (1050 .. 1080 rad/s), reached by a plain transient from the static equilibrium. Properties: a
 * fixed point of P³ but not of P, whose images under P return to it after three periods; the monodromy of
 * P³ against central differences of P³ by a plain integration, and against the product of the three
 * one-period monodromies at the orbit's points (chain rule); Liouville over 3T: log|det M(P³)| =
 * Σ_k log|det M(x_k)| = ∫₀³ᵀ tr J dt. The product of the multipliers of P³ itself is not resolved in double
 * precision (the smallest are ~1e-17, below round-off of the O(1) entries), so det M(P³) is checked as the
 * product of the three one-period determinants (loosely, see there). */
#define P3_SPEED 1061.37

/* The state after 300 revolutions from the static equilibrium at P3_SPEED (traditional), on t = 0 of the
 * forcing: a point near the period-3 orbit. */
static void period3_state(rbs_rotor *r, rbs_integrator *it, double *y)
{
    rbs_error err;
    assert_int_equal(rbs_rotor_set_speed(r, P3_SPEED, 1, &err), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, &err), RBS_OK);
    for (int k = 0; k < 300; k++)
        assert_int_equal(plain_map(r, it, 1e-8, y, y, 1), RBS_OK);
}

static void test_rotor_period3(void **state)
{
    rbs_variant *v = *state;
    rbs_error err;
    rbs_integrator *it = NULL;
    rbs_rotor *r = NULL;
    rbs_periodic *p = NULL;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, &err), RBS_OK);
    assert_int_equal(rbs_rotor_new(&r, &v->model, RBS_METHOD_TRAD, &err), RBS_OK);
    assert_int_equal(rbs_periodic_new_rotor(&p, r, 1, &err), RBS_OK);
    const double W = P3_SPEED;
    double y[RBS_NSTATE];
    period3_state(r, it, y);
    assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
    rbs_periodic_opts o, o1;
    rbs_periodic_opts_default(&o);
    o.tolerance = 1e-11;
    o.period_n = 3;
    o1 = o;
    o1.period_n = 1;
    rbs_periodic_orbit orb;
    if (rbs_periodic_solve(p, &o, y, &orb, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_true(orb.residual <= 1e-10);
    assert_int_equal(orb.period_n, 3);
    const double *sc = rbs_periodic_scale(p);
    /* the three points of the orbit and the one-period monodromies there */
    double x[4][RBS_NSTATE], M1[3][144], tr1[3], ldet = 0.0;
    memcpy(x[0], orb.x0, sizeof x[0]);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(rbs_periodic_map(p, &o1, x[k], x[k + 1], M1[k], &tr1[k], NULL, &err), RBS_OK);
        ldet += log_abs_det(M1[k], RBS_NSTATE);
    }
    double d1 = 0.0, d3 = 0.0;
    for (int i = 0; i < RBS_NSTATE; i++) {
        d1 = fmax(d1, fabs(x[1][i] - x[0][i]) / sc[i]);
        d3 = fmax(d3, fabs(x[3][i] - x[0][i]) / sc[i]);
    }
    print_message("period-3 orbit at %g rad/s: Newton %u its, residual %.2g; |P(x) - x| = %.3g, |P^3(x) - x| = "
                  "%.2g (scaled); max |mu| = %.6f\n", W, orb.iterations, orb.residual, d1, d3, orb.max_abs);
    assert_true(d1 > 0.05);  /* not period-1 */
    assert_true(d3 < 1e-9);  /* three single periods close the orbit */
    /* chain rule: M(P³) = M(x2) M(x1) M(x0) */
    double A[144], B[144], mx;
    memcpy(A, M1[0], sizeof A);
    for (int k = 1; k < 3; k++) {
        for (int i = 0; i < RBS_NSTATE; i++)
            for (int j = 0; j < RBS_NSTATE; j++) {
                double acc = 0.0;
                for (int q = 0; q < RBS_NSTATE; q++)
                    acc += M1[k][i * RBS_NSTATE + q] * A[q * RBS_NSTATE + j];
                B[i * RBS_NSTATE + j] = acc;
            }
        memcpy(A, B, sizeof A);
    }
    const double worst = monodromy_dev(r, it, sc, orb.x0, orb.M, A, 3, &mx);
    /* and central differences of P³ by a plain integration, in scaled units */
    const double wfd = monodromy_dev(r, it, sc, orb.x0, orb.M, NULL, 3, &mx);
    print_message("  monodromy of P^3 vs central differences %.3g, vs the product of three periods %.3g "
                  "(of max |entry| %.3g)\n", wfd / mx, worst / mx, mx);
    assert_true(wfd <= 1e-6 * mx);
    assert_true(worst <= 1e-8 * mx);
    /* Liouville over 3T: the multipliers' product against exp ∫ tr J */
    double xT[RBS_NSTATE], M[144], trJ = 0.0, slog = 0.0;
    assert_int_equal(rbs_periodic_map(p, &o, orb.x0, xT, M, &trJ, NULL, &err), RBS_OK);
    for (int i = 0; i < RBS_NSTATE; i++)
        slog += log(hypot(orb.mu_re[i], orb.mu_im[i]));
    print_message("  int_0^3T tr J = %.9g (three periods %.9g), sum of the one-period log|det M| %.9g; "
                  "(unresolved: sum log|mu| of P^3 %.6g, smallest |mu| %.3g)\n", trJ, tr1[0] + tr1[1] + tr1[2], ldet,
                  slog, hypot(orb.mu_re[11], orb.mu_im[11]));
    assert_true(fabs(tr1[0] + tr1[1] + tr1[2] - trJ) < 1e-9 * fabs(trJ));
    /* not a derived bound: the smallest one-period multipliers (~1e-12) sit near the absolute tolerance, so
     * only a loose agreement is claimed (seen: 2e-7 relative); a wrong trace or Φ term would miss it by far */
    assert_true(fabs(ldet - trJ) < 1e-6 * fabs(trJ));
    assert_true(slog > trJ); /* unresolved multipliers sit at round-off, above their true size */
    rbs_periodic_free(p);
    rbs_rotor_free(r);
    rbs_integrator_free(it);
}

/* ---------------------------------------------------------------------------------------------------- */
/* Known Neimark–Sacker point: osc2 with A autonomous, its damping c_A − c_slope Ω crossing zero at Ω* */
static void test_known_neimark_sacker(void **state)
{
    (void)state;
    /* ω0/Ω* = 0.58 and 0.42: the ratio is frac(ω0/Ω*) folded into [0, 1/2], so 0.42 both times */
    const double ratios[2] = {0.58, 0.42};
    for (int c = 0; c < 2; c++) {
        osc2 s = {.c = {0.1731, 2 * 0.21}, .c_slope = 0.0957, .k = {0.0, 1.0}, .F = {0.0, 1.0}, .gam = 0.37,
                  .beta = 0.3};
        const double Wstar = s.c[0] / s.c_slope, w0 = ratios[c] * Wstar;
        s.k[0] = w0 * w0;
        rbs_periodic_opts o;
        rbs_periodic *p = osc2_shooter(&s, &o);
        rbs_error err;
        /* continued branch from a stable point below to one above */
        const double pa = 0.93 * Wstar, pb = 1.08 * Wstar;
        double x[4] = {0.01, 0.0, 0.2, 0.1};
        rbs_periodic_orbit oa, ob;
        assert_int_equal(rbs_periodic_set_param(p, pa, &err), RBS_OK);
        assert_int_equal(rbs_periodic_solve(p, &o, x, &oa, &err), RBS_OK);
        assert_true(oa.max_abs < 1.0);
        assert_double_equal(oa.x0[0], 0.0, 1e-10); /* the orbit has z = 0 */
        for (double q = pa + 0.01 * Wstar; q <= pb + 1e-9; q += 0.01 * Wstar) {
            assert_int_equal(rbs_periodic_set_param(p, q, &err), RBS_OK);
            assert_int_equal(rbs_periodic_solve(p, &o, q == pa + 0.01 * Wstar ? oa.x0 : ob.x0, &ob, &err), RBS_OK);
        }
        assert_true(ob.max_abs > 1.0);
        rbs_periodic_crossing cr;
        int st = rbs_periodic_locate(p, &o, pa, oa.x0, ob.param, ob.x0, 1e-7 * Wstar, &cr, &err);
        if (st != RBS_OK)
            fail_msg("%s", err.msg);
        print_message("known NS at %.10g: located %.10g (%.2g relative), ratio %.6f, %u solves, %lu evaluations\n",
                      Wstar, cr.param, fabs(cr.param / Wstar - 1), cr.ratio, cr.solves, cr.nfev);
        assert_true(fabs(cr.param / Wstar - 1) < 1e-6);
        assert_true(cr.bracket <= 1e-7 * Wstar);
        assert_int_equal(cr.type, RBS_BIF_NEIMARK_SACKER);
        assert_string_equal(rbs_bif_name(cr.type), "neimark-sacker");
        assert_double_equal(cr.ratio, 0.42, 1e-6);
        assert_double_equal(cr.mu_abs, 1.0, 1e-6);
        assert_true(cr.stable.max_abs < 1.0 && cr.unstable.max_abs > 1.0);
        rbs_periodic_free(p);
    }
}

/* Fold type: x' = a(Ω) x + sin Ωt with a = κ(Ω − Ω*): μ = exp(a T) crosses +1 at Ω* */
typedef struct fold1 {
    double kappa, Wstar, W;
} fold1;
static int fold1_rhs(double t, const double *y, double *f, void *ctx)
{
    const fold1 *s = ctx;
    f[0] = s->kappa * (s->W - s->Wstar) * y[0] + sin(s->W * t);
    return 0;
}
static int fold1_jac(double t, const double *y, double *J, void *ctx)
{
    (void)t, (void)y;
    const fold1 *s = ctx;
    J[0] = s->kappa * (s->W - s->Wstar);
    return 0;
}
static int fold1_setp(void *ctx, double p, double *period, double *scale, rbs_error *err)
{
    (void)err;
    fold1 *s = ctx;
    s->W = p;
    *period = 2 * M_PI / p;
    scale[0] = 1.0;
    return RBS_OK;
}

static void test_fold_and_classify(void **state)
{
    (void)state;
    fold1 s = {.kappa = 0.731, .Wstar = 3.385};
    rbs_periodic_problem pr = {.n = 1, .rhs = fold1_rhs, .jac = fold1_jac, .set_param = fold1_setp, .ctx = &s};
    rbs_periodic *p = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_OK);
    rbs_periodic_opts o;
    rbs_periodic_opts_default(&o);
    o.tolerance = 1e-11;
    const double xa = 0.1, xb = 0.1;
    rbs_periodic_crossing cr;
    assert_int_equal(rbs_periodic_locate(p, &o, 3.1, &xa, 3.6, &xb, 1e-8, &cr, &err), RBS_OK);
    assert_double_equal(cr.param, s.Wstar, 1e-8);
    assert_int_equal(cr.type, RBS_BIF_FOLD);
    assert_double_equal(cr.ratio, 0.0, 0.0);
    /* ends that do not bracket */
    assert_int_equal(rbs_periodic_locate(p, &o, 3.1, &xa, 3.2, &xb, 1e-8, &cr, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_locate(p, &o, 3.1, &xa, 3.6, &xb, 0.0, &cr, &err), RBS_EINVAL);
    rbs_periodic_free(p);
    /* the type from the critical multiplier */
    assert_int_equal(rbs_periodic_classify(-1.0003, 0.0, 1e-6), RBS_BIF_PERIOD_DOUBLING);
    assert_int_equal(rbs_periodic_classify(1.0002, 0.0, 1e-6), RBS_BIF_FOLD);
    assert_int_equal(rbs_periodic_classify(cos(2.1), sin(2.1), 1e-6), RBS_BIF_NEIMARK_SACKER);
    assert_int_equal(rbs_periodic_classify(-cos(1e-7), sin(1e-7), 1e-6), RBS_BIF_PERIOD_DOUBLING);
    assert_string_equal(rbs_bif_name(RBS_BIF_PERIOD_DOUBLING), "period-doubling");
    assert_string_equal(rbs_bif_name(RBS_BIF_FOLD), "fold");
    assert_string_equal(rbs_bif_name(RBS_BIF_NONE), "none");
}

/* ---------------------------------------------------------------------------------------------------- */
/* Hopf normal form with quintic saturation, one-way into a forced oscillator (see the file comment) */
typedef struct hopf {
    double c1, Wstar, w0, b, W;
} hopf;

static int hopf_rhs(double t, const double *y, double *f, void *ctx)
{
    const hopf *s = ctx;
    const double r2 = y[0] * y[0] + y[1] * y[1];
    const double g = s->c1 * (s->W - s->Wstar) + s->b * r2 - r2 * r2;
    f[0] = g * y[0] - s->w0 * y[1];
    f[1] = g * y[1] + s->w0 * y[0];
    f[2] = y[3];
    f[3] = 900.0 * cos(s->W * t) + 50.0 * r2 - 6.0 * y[3] - 900.0 * y[2];
    return 0;
}

static int hopf_jac(double t, const double *y, double *J, void *ctx)
{
    (void)t;
    const hopf *s = ctx;
    const double r2 = y[0] * y[0] + y[1] * y[1];
    const double g = s->c1 * (s->W - s->Wstar) + s->b * r2 - r2 * r2;
    const double gr = s->b - 2 * r2; /* ∂g/∂(r²) */
    memset(J, 0, 16 * sizeof *J);
    J[0] = g + 2 * gr * y[0] * y[0];
    J[1] = 2 * gr * y[0] * y[1] - s->w0;
    J[4] = 2 * gr * y[0] * y[1] + s->w0;
    J[5] = g + 2 * gr * y[1] * y[1];
    J[11] = 1;
    J[12] = 100.0 * y[0];
    J[13] = 100.0 * y[1];
    J[14] = -900.0;
    J[15] = -6.0;
    return 0;
}

static int hopf_setp(void *ctx, double p, double *period, double *scale, rbs_error *err)
{
    (void)err;
    hopf *s = ctx;
    s->W = p;
    *period = 2 * M_PI / p;
    scale[0] = scale[1] = scale[2] = 1.0;
    scale[3] = p;
    return RBS_OK;
}

/* time-domain sweep: each speed `revs` periods from the previous state; amplitude = max |z| over the last
 * `kept` periods (sampled at 64 points a period) */
static void hopf_sweep(hopf *s, rbs_integrator *it, const double *grid, size_t ng, double *y, double *amp)
{
    rbs_error err;
    for (size_t g = 0; g < ng; g++) {
        s->W = grid[g];
        const double T = 2 * M_PI / s->W;
        const unsigned revs = 400, kept = 40;
        double atol[4] = {1e-9, 1e-9, 1e-9, 1e-9 * s->W};
        rbs_ode_opts oo = {.rtol = 1e-9, .atol = atol, .h_init = T / 100, .h_max = T / 16};
        y[1] += 1e-4; /* a small kick, as noise would give: lets an unstable orbit leave */
        assert_int_equal(rbs_integrator_reset(it, hopf_rhs, s, &oo, 0.0, y, &err), RBS_OK);
        double a = 0.0;
        unsigned long j = 0;
        const double tk = (revs - kept) * T, tend = revs * T, dt = T / 64;
        while (rbs_integrator_t(it) < tend) {
            assert_int_equal(rbs_integrator_step(it, tend, &err), RBS_OK);
            for (;;) {
                const double tj = tk + (double)j * dt;
                if (tj > rbs_integrator_t(it) || tj > tend)
                    break;
                if (tj >= rbs_integrator_t_prev(it)) {
                    double z[2];
                    rbs_integrator_dense(it, tj, 0, 2, z);
                    a = fmax(a, hypot(z[0], z[1]));
                }
                j++;
            }
        }
        amp[g] = a;
        memcpy(y, rbs_integrator_y(it), 4 * sizeof *y);
    }
}

static void test_criticality_hysteresis(void **state)
{
    (void)state;
    rbs_integrator *it = NULL;
    rbs_error err;
    assert_int_equal(rbs_integrator_new(&it, 4, &err), RBS_OK);
    const double bs[2] = {-4.0, 4.0}; /* supercritical, subcritical */
    for (int c = 0; c < 2; c++) {
        hopf s = {.c1 = 1.0, .Wstar = 100.37, .w0 = 41.3, .b = bs[c]};
        rbs_periodic_problem pr = {.n = 4, .rhs = hopf_rhs, .jac = hopf_jac, .set_param = hopf_setp, .ctx = &s};
        rbs_periodic *p = NULL;
        assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_OK);
        rbs_periodic_opts o;
        rbs_periodic_opts_default(&o);
        o.tolerance = 1e-10;
        /* Floquet location on the synchronous branch (z = 0) */
        const double x0[4] = {0.0, 0.0, 0.1, 0.0};
        rbs_periodic_crossing cr;
        int st = rbs_periodic_locate(p, &o, 99.0, x0, 102.0, x0, 1e-6, &cr, &err);
        if (st != RBS_OK)
            fail_msg("%s", err.msg);
        assert_double_equal(cr.param, s.Wstar, 1e-6);
        assert_int_equal(cr.type, RBS_BIF_NEIMARK_SACKER);
        /* run-up 95 .. 106, then coast-down 106 .. 92 (grid step 1) */
        double up[12], aup[12], down[15], adown[15], y[4];
        for (int g = 0; g < 12; g++)
            up[g] = 95.0 + g;
        for (int g = 0; g < 15; g++)
            down[g] = 106.0 - g;
        memcpy(y, cr.stable.x0, sizeof y);
        hopf_sweep(&s, it, up, 12, y, aup);
        hopf_sweep(&s, it, down, 15, y, adown);
        /* points above the crossing */
        double pv[12], av[12];
        size_t n = 0;
        for (int g = 0; g < 12; g++)
            if (up[g] > cr.param) {
                pv[n] = up[g];
                av[n++] = aup[g];
            }
        /* return: the highest coast-down speed whose amplitude is back at the noise level */
        double p_ret = NAN;
        for (int g = 0; g < 15; g++)
            if (adown[g] < 1e-3) {
                p_ret = down[g];
                break;
            }
        rbs_periodic_criticality crit;
        assert_int_equal(rbs_periodic_criticality_of(cr.param, pv, av, n, 1e-3, p_ret, 0.5, &crit, &err), RBS_OK);
        print_message("b = %g: located %.7f; amplitudes above %.3g %.3g %.3g; coast-down return %g; %s, "
                      "jump %.3g, slope %.3g, hysteresis %.3g (analytic %.3g)\n", s.b, cr.param, av[0], av[1],
                      av[2], p_ret, rbs_crit_name(crit.kind), crit.jump, crit.slope, crit.hysteresis,
                      s.b > 0 ? s.b * s.b / (4 * s.c1) : 0.0);
        if (s.b < 0) {
            assert_int_equal(crit.kind, RBS_CRIT_SUPERCRITICAL);
            assert_true(crit.hysteresis < 0.5);
            /* and the amplitudes follow the analytic cycle r² = (b + √(b² + 4δ))/2 */
            for (size_t i = 0; i < n; i++) {
                const double d = s.c1 * (pv[i] - s.Wstar), r = sqrt(0.5 * (s.b + sqrt(s.b * s.b + 4 * d)));
                assert_double_equal(av[i], r, 1e-3 * r);
            }
        } else {
            assert_int_equal(crit.kind, RBS_CRIT_SUBCRITICAL);
            const double w = s.b * s.b / (4 * s.c1); /* the big cycle exists down to Ω* − w */
            assert_true(crit.hysteresis >= w && crit.hysteresis < w + 1.0); /* grid step 1 */
            assert_true(crit.jump > 0.5);
        }
        rbs_periodic_free(p);
    }
    rbs_integrator_free(it);
}

static void test_criticality_numbers(void **state)
{
    (void)state;
    rbs_periodic_criticality c;
    rbs_error err = RBS_ERROR_INIT;
    const double pc = 717.38;
    double p[4], a[4];
    for (int i = 0; i < 4; i++) {
        p[i] = 720.0 + 10.0 * i;
        a[i] = 0.0123 * sqrt(p[i] - pc);  /* √ law */
    }
    assert_int_equal(rbs_periodic_criticality_of(pc, p, a, 4, 1e-6, NAN, 1.0, &c, &err), RBS_OK);
    assert_int_equal(c.kind, RBS_CRIT_SUPERCRITICAL);
    assert_true(c.jump < 1e-6);
    assert_double_equal(c.slope, 0.0123 * 0.0123, 1e-12);
    assert_int_equal(c.used, 3);
    for (int i = 0; i < 4; i++)
        a[i] = 0.31 + 0.002 * (p[i] - pc); /* a jump to a finite amplitude */
    assert_int_equal(rbs_periodic_criticality_of(pc, p, a, 4, 1e-6, NAN, 1.0, &c, &err), RBS_OK);
    assert_int_equal(c.kind, RBS_CRIT_SUBCRITICAL);
    assert_true(c.jump > 0.9);
    /* √ law but a coast-down return 23 below: hysteresis decides */
    for (int i = 0; i < 4; i++)
        a[i] = 0.0123 * sqrt(p[i] - pc);
    assert_int_equal(rbs_periodic_criticality_of(pc, p, a, 4, 1e-6, pc - 23.0, 1.0, &c, &err), RBS_OK);
    assert_int_equal(c.kind, RBS_CRIT_SUBCRITICAL);
    assert_double_equal(c.hysteresis, 23.0, 1e-9);
    /* one point: undetermined; none: undetermined */
    assert_int_equal(rbs_periodic_criticality_of(pc, p, a, 1, 1e-6, NAN, 1.0, &c, &err), RBS_OK);
    assert_int_equal(c.kind, RBS_CRIT_UNDETERMINED);
    assert_int_equal(rbs_periodic_criticality_of(pc, p, a, 0, 1e-6, NAN, 1.0, &c, &err), RBS_OK);
    assert_int_equal(c.kind, RBS_CRIT_UNDETERMINED);
    assert_string_equal(rbs_crit_name(RBS_CRIT_SUBCRITICAL), "subcritical");
    assert_string_equal(rbs_crit_name(RBS_CRIT_SUPERCRITICAL), "supercritical");
    assert_string_equal(rbs_crit_name(RBS_CRIT_UNDETERMINED), "undetermined");
    /* errors */
    assert_int_equal(rbs_periodic_criticality_of(730.0, p, a, 4, 1e-6, NAN, 1.0, &c, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "p > pc"));
    double pd[2] = {740.0, 730.0}, ad[2] = {0.1, 0.2};
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_criticality_of(pc, pd, ad, 2, 1e-6, NAN, 1.0, &c, &err), RBS_EINVAL);
    ad[0] = NAN;
    pd[0] = 725.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_criticality_of(pc, pd, ad, 2, 1e-6, NAN, 1.0, &c, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_criticality_of(NAN, p, a, 4, 1e-6, NAN, 1.0, &c, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_criticality_of(pc, p, a, 4, -1.0, NAN, 1.0, &c, &err), RBS_EINVAL);
}

/* ---------------------------------------------------------------------------------------------------- */
/* pump-default: the located loss of synchronous stability, converged in the integrator tolerance */

static void locate_pump(const rbs_variant *v, int method, double tol, rbs_periodic_crossing *cr,
                        unsigned long *chain_nfev)
{
    rbs_error err;
    rbs_rotor *r = NULL;
    rbs_periodic *p = NULL;
    rbs_periodic_opts o;
    double y[RBS_NSTATE];
    rotor_shooter(v, method, 680.0, tol, &r, &p, &o, y);
    rbs_periodic_orbit prev, orb;
    int have = 0, found = 0;
    *chain_nfev = 0;
    for (double W = 680.0; W <= 800.0 && !found; W += 10.0) {
        assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
        int st = rbs_periodic_solve(p, &o, have ? prev.x0 : y, &orb, &err);
        if (st != RBS_OK)
            fail_msg("%s", err.msg);
        *chain_nfev += orb.nfev;
        if (have && prev.max_abs < 1.0 && orb.max_abs > 1.0) {
            st = rbs_periodic_locate(p, &o, prev.param, prev.x0, W, orb.x0, 1e-4, cr, &err);
            if (st != RBS_OK)
                fail_msg("%s", err.msg);
            found = 1;
        }
        prev = orb;
        have = 1;
    }
    assert_true(found);
    rbs_periodic_free(p);
    rbs_rotor_free(r);
}

static void test_pump_default_convergence(void **state)
{
    rbs_variant *v = *state;
    const double grid_event[2] = {720.0, 750.0}; /* time-domain bifurcation events on the 10 rad/s grid */
    for (int method = 0; method < 2; method++) {
        rbs_periodic_crossing c8, c10;
        unsigned long n8, n10;
        locate_pump(v, method, 1e-8, &c8, &n8);
        locate_pump(v, method, 1e-10, &c10, &n10);
        print_message("%s: loss of synchronous stability at %.6f rad/s (tol 1e-8) / %.6f (1e-10), %s, mu = "
                      "%.6f%+.6fi, |mu| %.8f, ratio arg/2pi %.5f; Newton %u its, residual %.2g; locate %u solves "
                      "%lu evaluations (1e-8), %lu (1e-10)\n", rbs_method_name(method), c8.param, c10.param,
                      rbs_bif_name(c8.type), c8.mu_re, c8.mu_im, c8.mu_abs, c8.ratio, c8.unstable.iterations,
                      c8.unstable.residual, c8.solves, c8.nfev, c10.nfev);
        print_message("  change 1e-8 -> 1e-10: %.3g rad/s\n", fabs(c8.param - c10.param));
        assert_true(fabs(c8.param - c10.param) < 0.01);
        assert_int_equal(c8.type, RBS_BIF_NEIMARK_SACKER);
        assert_int_equal(c10.type, RBS_BIF_NEIMARK_SACKER);
        /* the grid event is the first grid speed past the loss, and it cannot come earlier than it */
        assert_true(c10.param < grid_event[method] && c10.param > grid_event[method] - 10.0);
        assert_true(c8.unstable.residual <= 1e-10 && c8.stable.residual <= 1e-10);
        /* the torus ratio against the order of the mode that goes unstable at the static equilibrium
         * (its frequency barely changes with the small forced orbit): the ratio itself, not 1 − ratio */
        rbs_rotor *r = NULL;
        rbs_error err;
        rbs_modes md;
        assert_int_equal(rbs_rotor_new(&r, &v->model, method, &err), RBS_OK);
        assert_int_equal(rbs_rotor_set_speed(r, c10.param, 1, &err), RBS_OK);
        assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
        double order = NAN, ld = INFINITY;
        for (size_t i = 0; i < md.n; i++)
            if (md.logdec[i] < ld) {
                ld = md.logdec[i];
                order = md.wd[i] / c10.param;
            }
        print_message("  least-damped mode at the static equilibrium: %.4f x (log dec %.4f)\n", order, ld);
        assert_true(fabs(order - c10.ratio) < 0.05 && fabs(order - (1 - c10.ratio)) > 0.1);
        /* the line a time-domain spectrum sees 30 rad/s above: start on the (unstable) orbit with a kick,
         * 400 revolutions, the last 100 kept; the largest sub-synchronous line of Y1 against the ratio of
         * the orbit's critical multiplier at that speed (the torus is born at that frequency; its amplitude
         * bends it a little) */
        {
            rbs_periodic *p = NULL;
            rbs_periodic_opts o;
            rbs_periodic_opts_default(&o);
            rbs_periodic_orbit orb;
            const double W = c10.param + 30.0;
            assert_int_equal(rbs_periodic_new_rotor(&p, r, 1, &err), RBS_OK);
            assert_int_equal(rbs_periodic_set_param(p, W, &err), RBS_OK);
            assert_int_equal(rbs_periodic_solve(p, &o, c10.unstable.x0, &orb, &err), RBS_OK);
            assert_true(orb.max_abs > 1.0);
            rbs_sim_opts so;
            rbs_sim_opts_default(&so);
            so.revolutions = 400;
            so.transient = 300;
            so.early_exit = 0;
            rbs_sim_result *res = NULL;
            rbs_integrator *it = NULL;
            assert_int_equal(rbs_sim_result_new(&res, &so, &err), RBS_OK);
            assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, &err), RBS_OK);
            double y0[RBS_NSTATE];
            memcpy(y0, orb.x0, sizeof y0);
            y0[1] += 1e-3 * v->model.seal.clearance;
            assert_int_equal(rbs_sim_run(r, it, &so, y0, res, &err), RBS_OK);
            assert_int_equal(res->outcome, RBS_OUTCOME_OK);
            rbs_spectrum *sp = NULL;
            assert_int_equal(rbs_spectrum_new(&sp, res->n_spec, &err), RBS_OK);
            double *amp = malloc(rbs_spectrum_bins(sp) * sizeof *amp);
            assert_non_null(amp);
            rbs_spectrum_amplitude(sp, res->spec_y1, amp);
            size_t best = 0;
            const double kept = (double)res->kept_revs;
            for (size_t k = 1; k < rbs_spectrum_bins(sp); k++) {
                const double ord = (double)k / kept;
                if (ord > 0.05 && ord < 0.95 && (best == 0 || amp[k] > amp[best]))
                    best = k;
            }
            const double seen = (double)best / kept, ratio = orb.crit_arg / (2 * M_PI);
            double line = 0.0, share = 0.0, line_c = 0.0;
            assert_int_equal(rbs_periodic_line_order(p, &o, &orb, 1, &line, &share, &err), RBS_OK);
            assert_int_equal(rbs_periodic_set_param(p, c10.unstable.param, &err), RBS_OK);
            assert_int_equal(rbs_periodic_line_order(p, &o, &c10.unstable, 1, &line_c, NULL, &err), RBS_OK);
            print_message("  at %.2f rad/s: spectrum line %.3f x (amplitude %.3g C), arg/2pi %.4f, 1 - arg/2pi %.4f, "
                          "Floquet-vector line %.4f (share %.2f); at the crossing: line %.4f, arg/2pi %.4f\n",
                          W, seen, amp[best], ratio, 1 - ratio, line, share, line_c, c10.ratio);
            assert_true(fabs(seen - ratio) < 0.03);
            assert_double_equal(line, ratio, 1e-9);
            assert_double_equal(line_c, c10.ratio, 1e-9);
            free(amp);
            rbs_spectrum_free(sp);
            rbs_integrator_free(it);
            rbs_sim_result_free(res);
            rbs_periodic_free(p);
        }
        rbs_rotor_free(r);
    }
}

/* ---------------------------------------------------------------------------------------------------- */
/* error paths */

static int bad_setp(void *ctx, double p, double *period, double *scale, rbs_error *err)
{
    (void)ctx, (void)err;
    *period = p > 0 ? 1.0 : -1.0;
    scale[0] = p > 1 ? 1.0 : 0.0;
    return RBS_OK;
}
static int wall_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)t, (void)ctx;
    f[0] = 1.0;
    return y[0] > 0.5;
}
static int wall_jac(double t, const double *y, double *J, void *ctx)
{
    (void)t, (void)ctx;
    J[0] = 0.0;
    return y[0] > 0.5;
}

static void test_errors(void **state)
{
    (void)state;
    rbs_error err = RBS_ERROR_INIT;
    rbs_periodic *p = (rbs_periodic *)&err;
    rbs_periodic_problem pr = {.n = 0, .rhs = fold1_rhs, .jac = fold1_jac, .set_param = bad_setp, .ctx = NULL};
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_EINVAL);
    assert_null(p);
    pr.n = 13;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_EINVAL);
    pr.n = 1;
    pr.jac = NULL;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_new(&p, NULL, &err), RBS_EINVAL);
    pr.jac = wall_jac;
    pr.rhs = wall_rhs;
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_OK);
    rbs_periodic_opts o;
    rbs_periodic_opts_default(&o);
    double x = 0.0, xT, M;
    rbs_periodic_orbit orb;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_map(p, &o, &x, &xT, &M, NULL, NULL, &err), RBS_EINVAL); /* no parameter */
    assert_non_null(strstr(err.msg, "no parameter"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_set_param(p, NAN, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_set_param(p, -2.0, &err), RBS_EINVAL);   /* period < 0 */
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_set_param(p, 0.5, &err), RBS_EINVAL);    /* scale 0 */
    assert_non_null(strstr(err.msg, "scale[0]"));
    assert_int_equal(rbs_periodic_set_param(p, 2.0, &err), RBS_OK);
    o.period_n = 5;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_solve(p, &o, &x, &orb, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "period_n"));
    o.period_n = 1;
    o.tolerance = 0.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_map(p, &o, &x, &xT, NULL, NULL, NULL, &err), RBS_EINVAL);
    o.tolerance = 1e-8;
    o.newton_tol = 0.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_solve(p, &o, &x, &orb, &err), RBS_EINVAL);
    o.newton_tol = 1e-10;
    /* x' = 1 runs into the wall at x = 0.5 within the period (1 s) */
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_map(p, &o, &x, &xT, NULL, NULL, NULL, &err), RBS_INTEG_DOMAIN);
    rbs_error_clear(&err);
    assert_int_not_equal(rbs_periodic_solve(p, &o, &x, &orb, &err), RBS_OK);
    rbs_periodic_free(p);
    rbs_periodic_free(NULL);
    /* multipliers */
    double A[4] = {1, 2, NAN, 4}, re[2], im[2], ma, ca;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_multipliers(A, 2, re, im, &ma, &ca, &err), RBS_ENUMERIC);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_multipliers(A, 0, re, im, &ma, &ca, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_multipliers(A, 13, re, im, &ma, &ca, &err), RBS_EINVAL);
    /* a Newton that cannot converge: x' = 1 has no periodic orbit (P(x) = x + T); singular Newton matrix */
    pr.rhs = fold1_rhs;
    pr.jac = fold1_jac;
    fold1 s = {.kappa = 0.0, .Wstar = 0.0};
    pr.ctx = &s;
    pr.set_param = fold1_setp;
    assert_int_equal(rbs_periodic_new(&p, &pr, &err), RBS_OK);
    assert_int_equal(rbs_periodic_set_param(p, 2.0, &err), RBS_OK);
    s.kappa = 0.0; /* J = 0: μ = 1 exactly, M − I singular */
    x = 0.2;
    rbs_error_clear(&err);
    int st = rbs_periodic_solve(p, &o, &x, &orb, &err);
    /* sin forcing over a whole period returns to the start: already converged, or singular */
    assert_true(st == RBS_OK || st == RBS_ENUMERIC);
    /* tolerance check: widen and tol_b must be > 0; ends that do not bracket max |mu| = 1 */
    rbs_periodic_crossing cr;
    memset(&cr, 0, sizeof cr);
    cr.stable.param = 2.0;
    cr.unstable.param = 2.01;
    cr.stable.max_abs = 1.2;
    cr.unstable.max_abs = 1.3;
    rbs_periodic_tolcheck tc;
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_tolerance_check(p, &o, &cr, 0.0, 1e-10, 1e-6, &tc, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_tolerance_check(p, &o, &cr, 0.01, -1.0, 1e-6, &tc, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_periodic_tolerance_check(p, &o, &cr, 0.01, 1e-10, 1e-6, &tc, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "do not bracket"));
    assert_true(isnan(tc.speed_a) && isnan(tc.speed_b));
    rbs_periodic_free(p);
}

/* ---------------------------------------------------------------------------------------------------- */
/* the Floquet pass of a sweep (rbs_periodic_sweep) and the transient class                              */

/* A continuation sweep result of pump-default by hand: speeds w0, w0+dw, ... with the static equilibrium
 * as every speed's start state (only the Newton starts come from it), motion period-1 below `p1_until`,
 * quasi-periodic above. */
static rbs_results *fake_sweep(const rbs_variant *v, double w0, double dw, size_t n, double p1_until)
{
    rbs_results *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    snprintf(r->mode, sizeof r->mode, "continuation");
    r->start = w0;
    r->step = dw;
    r->stop = w0 + dw * (double)(n - 1);
    r->spectrum_order_step = 0.01;
    rbs_rotor *rot = NULL;
    for (int m = 0; m < 2; m++) {
        assert_int_equal(rbs_results_alloc_method(r, m, n, &err), RBS_OK);
        assert_int_equal(rbs_rotor_new(&rot, &v->model, m, &err), RBS_OK);
        for (size_t i = 0; i < n; i++) {
            rbs_speed_result *s = &r->methods[m].speeds[i];
            s->speed = w0 + dw * (double)i;
            s->outcome = RBS_OUTCOME_OK;
            s->motion = s->speed < p1_until ? RBS_MOTION_PERIOD1 : RBS_MOTION_QUASI;
            s->period = s->motion == RBS_MOTION_PERIOD1;
            assert_int_equal(rbs_rotor_set_speed(rot, s->speed, 1, &err), RBS_OK);
            assert_int_equal(rbs_rotor_equilibrium(rot, s->start_state, NULL, &err), RBS_OK);
        }
        rbs_rotor_free(rot);
        rot = NULL;
    }
    return r;
}

/* max |mu| of a fresh solve at speed w from the static equilibrium (independent of the branch), at the
 * integrator tolerance tol */
static double fresh_max_abs_tol(const rbs_variant *v, int method, double w, double tol)
{
    rbs_error err;
    rbs_rotor *r = NULL;
    rbs_periodic *p = NULL;
    rbs_periodic_opts o;
    double y[RBS_NSTATE];
    rotor_shooter(v, method, w, tol, &r, &p, &o, y);
    rbs_periodic_orbit orb;
    if (rbs_periodic_solve(p, &o, y, &orb, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    rbs_periodic_free(p);
    rbs_rotor_free(r);
    return orb.max_abs;
}

static double fresh_max_abs(const rbs_variant *v, int method, double w) { return fresh_max_abs_tol(v, method, w, 1e-8); }

static void test_sweep_pass(void **state)
{
    rbs_variant *v = *state;
    /* 680 .. 780 step 20: traditional loses stability near 715, VP near 746 (both inside) */
    rbs_results *r1 = fake_sweep(v, 680.0, 20.0, 6, 730.0), *r2 = fake_sweep(v, 680.0, 20.0, 6, 730.0);
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_periodic_sweep(&v->model, 1, 1, r1, &err), RBS_OK);
    assert_int_equal(rbs_periodic_sweep(&v->model, 1, 2, r2, &err), RBS_OK);
    for (int m = 0; m < 2; m++) {
        const rbs_method_result *M = &r1->methods[m], *M2 = &r2->methods[m];
        const rbs_floquet_event *F = &M->floquet;
        assert_int_equal(F->computed, 1);
        assert_int_equal(F->orbits, 6); /* the branch continues past the loss point (unstable orbits) */
        assert_int_equal(F->failures, 0);
        for (size_t i = 0; i < M->n_speeds; i++) {
            const rbs_speed_result *s = &M->speeds[i];
            assert_int_equal(s->floquet_status, RBS_FLOQ_OK);
            assert_true(s->floquet_residual <= 1e-10);
            /* the continued orbit is the orbit a fresh Newton solve from the equilibrium finds */
            const double fm = fresh_max_abs(v, m, s->speed);
            if (fabs(fm - s->floquet_max_abs) > 1e-7)
                fail_msg("method %d at %g: branch max|mu| %.10f, fresh solve %.10f", m, s->speed, s->floquet_max_abs, fm);
            assert_true(fabs(hypot(s->floquet_mu_re[0], s->floquet_mu_im[0]) - s->floquet_max_abs) < 1e-12);
            /* thread count does not change a bit */
            assert_memory_equal(&s->floquet_status, &M2->speeds[i].floquet_status,
                                offsetof(rbs_speed_result, floquet_pn_mu_im) + sizeof s->floquet_pn_mu_im -
                                    offsetof(rbs_speed_result, floquet_status));
        }
        assert_true(F->ev.value == M2->floquet.ev.value);
        /* the located speed: a fresh solve 0.006 rad/s below is stable, 0.006 above unstable (bracket 0.01) */
        assert_true(isfinite(F->ev.value));
        assert_true(F->bracket <= RBS_FLOQ_LOCATE_TOL);
        assert_true(fresh_max_abs(v, m, F->ev.value - 0.006) < 1.0);
        assert_true(fresh_max_abs(v, m, F->ev.value + 0.006) > 1.0);
        assert_in_range((long)F->ev.value, m == RBS_METHOD_TRAD ? 700 : 740, m == RBS_METHOD_TRAD ? 720 : 760);
        assert_int_equal(F->type, RBS_BIF_NEIMARK_SACKER);
        assert_true(fabs(F->ratio - atan2(F->mu_im, F->mu_re) / (2.0 * M_PI)) < 1e-12);
        assert_true(F->ratio > 0.3 && F->ratio < 0.5);
        assert_true(fabs(F->line_order - F->ratio) < 1e-9); /* pump-default: the line is the ratio itself */
        assert_int_equal(F->n_crossings, 1);
        assert_int_equal(F->crossings[0].direction, 1);
        /* tolerance check: re-located at 1e-8 and 1e-10 (fresh solves at 1e-10 bracket speed_b), moving less
         * than the 0.01 rad/s the located speed is given to */
        assert_true(F->tol_a == 1e-8 && F->tol_b == 1e-10 && F->tol_bracket <= RBS_FLOQ_TOLCHECK_PTOL);
        assert_true(fabs(F->speed_a - F->ev.value) <= 0.5 * F->bracket + F->tol_bracket);
        assert_true(fabs(F->speed_b - F->speed_a) < 0.01);
        assert_true(fresh_max_abs_tol(v, m, F->speed_b - 2e-6, 1e-10) < 1.0);
        assert_true(fresh_max_abs_tol(v, m, F->speed_b + 2e-6, 1e-10) > 1.0);
        assert_true(F->tol_nfev > 0 && F->tol_nfev < F->nfev);
        print_message("method %d: tolerance check %.9f (1e-8) %.9f (1e-10), bracket %.2g, %lu of %lu evaluations\n", m,
                      F->speed_a, F->speed_b, F->tol_bracket, F->tol_nfev, F->nfev);
        /* no Poincaré points in this fake sweep: nothing to fit, so undetermined; no coast-down */
        assert_int_equal(F->criticality, RBS_CRIT_UNDETERMINED);
        assert_true(isnan(F->hysteresis));
        assert_non_null(strstr(F->hysteresis_reason, "no coast-down branch"));
        assert_true(F->max_iterations >= 1 && F->max_residual <= 1e-10);
        assert_true(F->nfev > 1000);
    }
    rbs_results_free(r1);
    rbs_results_free(r2);

    /* no period-1 speed: nothing to continue, the reason says so */
    rbs_results *r3 = fake_sweep(v, 760.0, 20.0, 2, 0.0);
    assert_int_equal(rbs_periodic_sweep(&v->model, 1, 0, r3, &err), RBS_OK);
    assert_true(isnan(r3->methods[0].floquet.ev.value));
    assert_string_equal(r3->methods[0].floquet.ev.reason, "no period-1 speed in the sweep: no orbit to continue");
    assert_int_equal(r3->methods[0].speeds[0].floquet_status, RBS_FLOQ_NONE);
    rbs_results_free(r3);
    /* stable everywhere: below 1 on the whole branch */
    rbs_results *r4 = fake_sweep(v, 600.0, 30.0, 3, 1e9);
    assert_int_equal(rbs_periodic_sweep(&v->model, 1, 0, r4, &err), RBS_OK);
    assert_true(isnan(r4->methods[1].floquet.ev.value));
    assert_non_null(strstr(r4->methods[1].floquet.ev.reason, "stays below 1"));
    rbs_results_free(r4);
    assert_int_equal(rbs_periodic_sweep(NULL, 1, 0, NULL, &err), RBS_EINVAL);
}

/* The period-n pass of rbs_periodic_sweep on a hand-made traditional sweep: 1041.37 .. 1101.37 rad/s, none
 * period-1; the second speed classified period-3 with the state a plain transient reaches there as the
 * sweep's state (the next speed's start), the last classified period-2 with only the static equilibrium as
 * its state. Expected: at P3_SPEED the period-3 orbit of test_rotor_period3 (not a fixed point of P, same
 * max |mu| as a direct solve at a tighter tolerance); at the last speed Newton on P² finds the (unstable)
 * period-1 orbit, so distinct_from_period1 is 0 and its multipliers are the squares of a fresh P solve's;
 * the JSON round trip keeps every period-n field. */
static void test_sweep_period_n(void **state)
{
    rbs_variant *v = *state;
    rbs_error err;
    rbs_results *r = fake_sweep(v, P3_SPEED - 20.0, 20.0, 4, 0.0);
    rbs_method_result *M = &r->methods[RBS_METHOD_TRAD];
    M->speeds[1].motion = M->speeds[3].motion = RBS_MOTION_PERIODN;
    M->speeds[1].period = 3;
    M->speeds[3].period = 2;
    rbs_integrator *it = NULL;
    rbs_rotor *rot = NULL;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, &err), RBS_OK);
    assert_int_equal(rbs_rotor_new(&rot, &v->model, RBS_METHOD_TRAD, &err), RBS_OK);
    period3_state(rot, it, M->speeds[2].start_state);
    rbs_rotor_free(rot);
    rbs_integrator_free(it);
    assert_int_equal(rbs_periodic_sweep(&v->model, 1, 1, r, &err), RBS_OK);
    const rbs_speed_result *s1 = &M->speeds[1], *s2 = &M->speeds[3];
    assert_int_equal(M->speeds[0].floquet_pn_status, RBS_FLOQ_NONE); /* not period-n */
    assert_int_equal(M->speeds[2].floquet_pn_status, RBS_FLOQ_NONE);
    assert_int_equal(s1->floquet_pn_status, RBS_FLOQ_OK);
    assert_int_equal(s1->floquet_pn_period, 3);
    assert_true(s1->floquet_pn_residual <= 1e-10);
    assert_true(s1->floquet_pn_p1_residual > 0.05);
    assert_true(fabs(hypot(s1->floquet_pn_mu_re[0], s1->floquet_pn_mu_im[0]) - s1->floquet_pn_max_abs) < 1e-12);
    {   /* the same orbit by a direct solve at tolerance 1e-11 */
        rbs_rotor *r3 = NULL;
        rbs_periodic *p = NULL;
        rbs_periodic_opts o;
        double y[RBS_NSTATE];
        rotor_shooter(v, RBS_METHOD_TRAD, P3_SPEED, 1e-11, &r3, &p, &o, y);
        o.period_n = 3;
        rbs_periodic_orbit orb;
        assert_int_equal(rbs_periodic_solve(p, &o, M->speeds[2].start_state, &orb, &err), RBS_OK);
        print_message("period-n pass at %g: P^3 orbit, %u its, residual %.2g, |P(x)-x| %.3g, max|mu| %.9f (direct "
                      "solve at 1e-11: %.9f)\n", s1->speed, s1->floquet_pn_iterations, s1->floquet_pn_residual,
                      s1->floquet_pn_p1_residual, s1->floquet_pn_max_abs, orb.max_abs);
        assert_true(fabs(orb.max_abs - s1->floquet_pn_max_abs) < 1e-6);
        rbs_periodic_free(p);
        rbs_rotor_free(r3);
    }
    assert_int_equal(s2->floquet_pn_status, RBS_FLOQ_OK);
    assert_int_equal(s2->floquet_pn_period, 2);
    assert_true(s2->floquet_pn_p1_residual < RBS_FLOQ_PN_DISTINCT);
    const double p1 = fresh_max_abs(v, RBS_METHOD_TRAD, s2->speed);
    print_message("period-n pass at %g: P^2 from the equilibrium finds the period-1 orbit (|P(x)-x| %.2g): max|mu| "
                  "%.9f, fresh P solve squared %.9f\n", s2->speed, s2->floquet_pn_p1_residual, s2->floquet_pn_max_abs,
                  p1 * p1);
    assert_true(p1 > 1.0 && fabs(s2->floquet_pn_max_abs - p1 * p1) < 1e-6);
    /* VP speeds are not period-n here */
    for (size_t i = 0; i < 4; i++)
        assert_int_equal(r->methods[RBS_METHOD_VP].speeds[i].floquet_pn_status, RBS_FLOQ_NONE);
    /* JSON round trip */
    char *buf = NULL;
    size_t len = 0;
    assert_int_equal(rbs_results_dumps(r, 1, &buf, &len, &err), RBS_OK);
    rbs_results *back = NULL;
    if (rbs_results_parse(&back, buf, len, "period-n", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    for (size_t i = 0; i < 4; i++) {
        const rbs_speed_result *a = &M->speeds[i], *b = &back->methods[RBS_METHOD_TRAD].speeds[i];
        assert_int_equal(a->floquet_pn_status, b->floquet_pn_status);
        if (!a->floquet_pn_status)
            continue;
        assert_memory_equal(&a->floquet_pn_status, &b->floquet_pn_status,
                            offsetof(rbs_speed_result, floquet_pn_mu_im) + sizeof a->floquet_pn_mu_im -
                                offsetof(rbs_speed_result, floquet_pn_status));
    }
    free(buf);
    rbs_results_free(back);
    rbs_results_free(r);
}

/* Poincaré points of a slowly growing (g > 1) or settled (g = 1) spiral: x1 y1 rotate by 2π·0.41 per
 * revolution with radius r0 g^k; x2 y2 follow at a third of it; velocities zero. */
static double *spiral(size_t n, double r0, double g)
{
    double *P = calloc(n * RBS_NPC, sizeof *P);
    for (size_t k = 0; k < n; k++) {
        const double rk = r0 * pow(g, (double)k), a = 2.0 * M_PI * 0.41 * (double)k;
        P[k * RBS_NPC + 0] = rk * cos(a) + 0.1385;
        P[k * RBS_NPC + 1] = rk * sin(a) - 0.2417;
        P[k * RBS_NPC + 2] = rk * cos(a) / 3.0;
        P[k * RBS_NPC + 3] = rk * sin(a) / 3.0;
    }
    return P;
}

static void test_transient_class(void **state)
{
    (void)state;
    rbs_results *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    assert_int_equal(rbs_results_alloc_method(r, RBS_METHOD_VP, 6, &err), RBS_OK);
    rbs_method_result *M = &r->methods[RBS_METHOD_VP];
    /* speed: motion, max|mu|, spiral growth per revolution */
    const struct { int motion; double mu, g; int want; } c[6] = {
        {RBS_MOTION_PERIODN, 1.0004, 1.003, RBS_MOTION_TRANSIENT},  /* growing, |mu| within 1e-3: transient */
        {RBS_MOTION_QUASI, 0.99931, 1.003, RBS_MOTION_TRANSIENT},   /* within 1e-3 below 1 too */
        {RBS_MOTION_PERIODN, 1.0023, 1.003, RBS_MOTION_PERIODN},    /* |mu| too far from 1 */
        {RBS_MOTION_QUASI, 1.0004, 1.0, RBS_MOTION_QUASI},          /* settled torus: not growing */
        {RBS_MOTION_QUASI, 1.0004, 0.997, RBS_MOTION_QUASI},        /* decaying */
        {RBS_MOTION_PERIOD1, 1.0004, 1.003, RBS_MOTION_PERIOD1},    /* period-1 stays period-1 */
    };
    for (int i = 0; i < 6; i++) {
        rbs_speed_result *s = &M->speeds[i];
        s->speed = 700.0 + 10.0 * i;
        s->outcome = RBS_OUTCOME_OK;
        s->motion = c[i].motion;
        s->period = c[i].motion == RBS_MOTION_PERIODN ? 5 : 0;
        s->floquet_status = RBS_FLOQ_OK;
        s->floquet_max_abs = c[i].mu;
        s->n_poincare = 150;
        s->poincare = spiral(150, 0.0123, c[i].g);
    }
    assert_int_equal(rbs_analysis_transient(M), 2);
    for (int i = 0; i < 6; i++)
        assert_int_equal(M->speeds[i].motion, c[i].want);
    assert_int_equal(M->speeds[0].period, 0);
    assert_string_equal(rbs_motion_name(RBS_MOTION_TRANSIENT), "transient");
    assert_int_equal(rbs_motion_parse("transient"), RBS_MOTION_TRANSIENT);
    /* without converged Floquet data nothing is reclassified */
    M->speeds[2].floquet_status = RBS_FLOQ_FAILED;
    M->speeds[2].floquet_max_abs = 1.0;
    assert_int_equal(rbs_analysis_transient(M), 0);
    /* the warnings say so, and list failed solves */
    char buf[8192];
    rbs_warnings_list(r, buf, sizeof buf);
    if (!strstr(buf, "VP: 2 speeds classified transient, not period-n or quasi-periodic") ||
        !strstr(buf, "700, 710 rad/s"))
        fail_msg("warnings: %s", buf);
    if (!strstr(buf, "VP: Newton found no period-1 orbit at 1 speed") || !strstr(buf, ": 720 rad/s"))
        fail_msg("warnings: %s", buf);
    assert_int_equal(rbs_analysis_spread_growing(M->speeds[0].poincare, 7, RBS_NPC), 0); /* too few points */
    rbs_results_free(r);
}

/* Criticality from the sweep above the located crossing (traditional, Ωc ≈ 715 on 680 .. 860 step 20):
 * settled tori with spread ∝ √(Ω − 715) → supercritical; the same size at every speed (a jump) →
 * subcritical; growing spirals (transients) are left out, and when the settled ones (same size: a jump)
 * start at 820 (105 rad/s > 5 steps above) → undetermined. */
static rbs_results *crit_case(const rbs_variant *v, int kind)
{
    rbs_results *r = fake_sweep(v, 680.0, 20.0, 10, 715.0);
    rbs_method_result *M = &r->methods[RBS_METHOD_TRAD];
    r->methods[RBS_METHOD_VP].present = 0;
    for (size_t i = 0; i < M->n_speeds; i++) {
        rbs_speed_result *s = &M->speeds[i];
        if (s->speed < 715.0)
            continue;
        const double rad = kind == 0 ? 0.0413 * sqrt(s->speed - 715.0) : 0.2385;
        const int growing = kind == 2 && s->speed < 810.0;
        s->n_poincare = 150;
        s->poincare = spiral(150, growing ? 0.002 : rad, growing ? 1.01 : 1.0);
    }
    rbs_error err;
    assert_int_equal(rbs_periodic_sweep(&v->model, 1, 1, r, &err), RBS_OK);
    return r;
}

static void test_sweep_criticality(void **state)
{
    rbs_variant *v = *state;
    const int want[3] = {RBS_CRIT_SUPERCRITICAL, RBS_CRIT_SUBCRITICAL, RBS_CRIT_UNDETERMINED};
    for (int kind = 0; kind < 3; kind++) {
        rbs_results *r = crit_case(v, kind);
        const rbs_floquet_event *F = &r->methods[RBS_METHOD_TRAD].floquet;
        assert_true(F->ev.value > 714.0 && F->ev.value < 716.0);
        if (F->criticality != want[kind])
            fail_msg("case %d: criticality %s, expected %s (jump %g, %u points; %s)", kind,
                     rbs_crit_name(F->criticality), rbs_crit_name(want[kind]), F->crit_jump, F->crit_used,
                     F->ev.evidence);
        if (kind == 0)
            assert_true(F->crit_jump < 0.1 && F->crit_used == 3);
        if (kind == 1)
            assert_true(F->crit_jump > 0.9);
        if (kind == 2) {
            assert_non_null(strstr(F->ev.evidence, "5 still-growing speeds left out"));
            assert_true(F->crit_jump > 0.9 && F->crit_used == 3); /* the jump rule alone would say subcritical */
            assert_non_null(strstr(F->ev.evidence, "criticality undetermined"));
        }
        assert_false(r->methods[RBS_METHOD_VP].floquet.computed);
        rbs_results_free(r);
    }
}

/* The Lyapunov pass of rbs_periodic_method (issue 24): its speeds run as OpenMP tasks (chunks of 3, each on a
 * rotor of its own); the exponents are those of the one-thread run bit for bit whichever thread takes a chunk;
 * a settled quasi-periodic speed (settle_win > 0) gets none and keeps its label, a settled one the classifier
 * called chaotic is still computed; a period-1 speed gets none. Traditional, 760 .. 900 rad/s (8 speeds: three
 * chunks, the last one short), from the static equilibrium. */
static void test_sweep_lyapunov_tasks(void **state)
{
    rbs_variant *v = *state;
    rbs_results *r[2];
    rbs_error err;
    for (int k = 0; k < 2; k++) {
        r[k] = fake_sweep(v, 760.0, 20.0, 8, 770.0); /* 760: period-1, the others quasi-periodic */
        rbs_method_result *M = &r[k]->methods[RBS_METHOD_TRAD];
        M->speeds[2].settle_win = 50;  /* a settled torus */
        M->speeds[5].settle_win = 100; /* settled, but called chaotic: only an exponent may confirm it */
        M->speeds[5].motion = RBS_MOTION_CHAOTIC;
    }
    int st1 = rbs_periodic_method(&v->model, 1, r[0], RBS_METHOD_TRAD, &err); /* no parallel region */
    int st2 = RBS_EINVAL;
#pragma omp parallel num_threads(2) default(none) shared(v, r, st2, err)
#pragma omp single
    st2 = rbs_periodic_method(&v->model, 1, r[1], RBS_METHOD_TRAD, &err);
    assert_int_equal(st1, RBS_OK);
    assert_int_equal(st2, RBS_OK);
    const rbs_method_result *A = &r[0]->methods[RBS_METHOD_TRAD], *B = &r[1]->methods[RBS_METHOD_TRAD];
    size_t computed = 0;
    for (size_t i = 0; i < A->n_speeds; i++) {
        const rbs_speed_result *a = &A->speeds[i], *b = &B->speeds[i];
        const int want = i != 0 && i != 2;
        if (want != (isfinite(a->lyap) && isfinite(a->lyap_se)))
            fail_msg("speed %g: exponent %g (wanted %s)", a->speed, a->lyap, want ? "one" : "none");
        computed += want;
        /* bit for bit (NAN compares by its bits too) */
        assert_memory_equal(&a->lyap, &b->lyap, sizeof a->lyap);
        assert_memory_equal(&a->lyap_se, &b->lyap_se, sizeof a->lyap_se);
        assert_memory_equal(&a->lyap_revs, &b->lyap_revs, sizeof a->lyap_revs);
        assert_int_equal(a->motion, b->motion);
    }
    assert_int_equal(computed, 6);
    assert_int_equal(A->speeds[2].motion, RBS_MOTION_QUASI); /* the settled torus keeps its label */
    assert_int_equal(A->speeds[0].motion, RBS_MOTION_PERIOD1);
    assert_true(A->floquet.nfev == B->floquet.nfev && A->floquet.nfev > 0);
    rbs_results_free(r[0]);
    rbs_results_free(r[1]);
}

/* a test that gets the pump-default variant in *state */
#define WITH_VARIANT(f) cmocka_unit_test_setup_teardown(f, test_setup_variant, test_teardown_variant)

TEST_MAIN(cmocka_unit_test(test_bearing_jacobian), WITH_VARIANT(test_rotor_jacobian),
          cmocka_unit_test(test_linear_oscillator), WITH_VARIANT(test_rotor_liouville_and_fd),
          WITH_VARIANT(test_rotor_period3), cmocka_unit_test(test_known_neimark_sacker),
          cmocka_unit_test(test_fold_and_classify), cmocka_unit_test(test_criticality_numbers),
          cmocka_unit_test(test_criticality_hysteresis), WITH_VARIANT(test_pump_default_convergence),
          cmocka_unit_test(test_errors), WITH_VARIANT(test_sweep_pass), WITH_VARIANT(test_sweep_period_n),
          cmocka_unit_test(test_transient_class), WITH_VARIANT(test_sweep_criticality),
          cmocka_unit_test(test_lyapunov), WITH_VARIANT(test_sweep_lyapunov_tasks))
