/* test_stability.c — linear stability (src/core/stability.c) and the Jacobian it uses (rotor.c).
 *
 * References, none of them the code under test:
 *  - eigenvalues of block-diagonal damped oscillators [[0, 1], [−ω², −2ζω]] (λ = −ζω ± iω√(1−ζ²), or two
 *    real roots when overdamped), hidden by an orthogonal similarity (Householder reflections);
 *  - the Jacobian against (a) the entries doc/method.md §3 fixes exactly (kinematic rows, shaft stiffness coupling,
 *    the disk's velocity terms (D1 + D), ±2 Mf Ω τ over m1 = M1 + Mf) and (b) Richardson-extrapolated
 *    one-sided differences with a different step;
 *  - the modes against eigenvalues recomputed here from that Jacobian; the static equilibrium against the
 *    force balance;
 *  - the linear unbalance response (modes.unbalance_y1) against a time-domain simulation of the full
 *    nonlinear model with the unbalance scaled down 100× (linear regime), and its peak against the
 *    Campbell diagram: it lies at or above the first synchronous crossing and that of the least-damped
 *    mode, and below each one's single-mode unbalance-resonance bound Ω_x / (√(1−ζ²) √(1−2ζ²)) with 10 %
 *    allowance for the speed-dependence of the bearing coefficients and the neighbouring modes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "testutil.h"
#include "testvariant.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/integrator.h"
#include "rbs/rotor.h"
#include "rbs/sim.h"
#include "rbs/stability.h"
#include "rbs/variant.h"


static uint64_t rng_state = 0x57ab1e7e57ull;
static double urand(void) { return test_uniform(&rng_state); }

/* sort complex numbers by (im, re) */
static int cmp_pair(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[1] != y[1])
        return x[1] < y[1] ? -1 : 1;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

/* C = A B for n × n row-major matrices (C distinct from A and B) */
static void matmul(int n, const double *A, const double *B, double *C)
{
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++) {
            double s = 0.0;
            for (int j = 0; j < n; j++)
                s += A[i * n + j] * B[j * n + k];
            C[i * n + k] = s;
        }
}

/* y = H x H for H = I − 2 v vᵀ / vᵀv (orthogonal, symmetric: a similarity transform) */
static void householder_similarity(double *A, int n, const double *v)
{
    double vv = 0.0, T[144];
    for (int i = 0; i < n; i++)
        vv += v[i] * v[i];
    double H[144];
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++)
            H[i * n + k] = (i == k ? 1.0 : 0.0) - 2.0 * v[i] * v[k] / vv;
    matmul(n, H, A, T);
    matmul(n, T, H, A);
}

static void test_eigen_damped_oscillators(void **state)
{
    (void)state;
    for (int trial = 0; trial < 20; trial++) {
        const int nb = 1 + trial % 6, n = 2 * nb;
        double A[144] = {0}, expect[12][2];
        for (int b = 0; b < nb; b++) {
            const double w = 10.0 + 2000.0 * urand();
            const double z = (b == 2) ? 1.3 + urand() : 0.01 + 0.6 * urand(); /* block 2 overdamped */
            A[(2 * b) * n + 2 * b + 1] = 1.0;
            A[(2 * b + 1) * n + 2 * b] = -w * w;
            A[(2 * b + 1) * n + 2 * b + 1] = -2.0 * z * w;
            if (z < 1.0) {
                expect[2 * b][0] = expect[2 * b + 1][0] = -z * w;
                expect[2 * b][1] = w * sqrt(1.0 - z * z);
                expect[2 * b + 1][1] = -w * sqrt(1.0 - z * z);
            } else {
                const double r = w * sqrt(z * z - 1.0);
                expect[2 * b][0] = -z * w + r;
                expect[2 * b + 1][0] = -z * w - r;
                expect[2 * b][1] = expect[2 * b + 1][1] = 0.0;
            }
        }
        for (int h = 0; h < 3; h++) {
            double v[12];
            for (int i = 0; i < n; i++)
                v[i] = urand() - 0.5;
            householder_similarity(A, n, v);
        }
        double re[12], im[12], got[12][2];
        rbs_error err;
        assert_int_equal(rbs_stability_eigen(A, n, re, im, &err), RBS_OK);
        for (int i = 0; i < n; i++) {
            got[i][0] = re[i];
            got[i][1] = im[i];
        }
        qsort(got, (size_t)n, sizeof got[0], cmp_pair);
        qsort(expect, (size_t)n, sizeof expect[0], cmp_pair);
        double scale = 0.0;
        for (int i = 0; i < n; i++)
            scale = fmax(scale, hypot(expect[i][0], expect[i][1]));
        for (int i = 0; i < n; i++) {
            if (fabs(got[i][1]) < 1e-9 * scale)
                got[i][1] = 0.0; /* real roots: LAPACK returns im = 0 exactly, keep the sort robust */
            assert_double_equal(got[i][0], expect[i][0], 1e-9 * scale);
            assert_double_equal(got[i][1], expect[i][1], 1e-9 * scale);
        }
    }
    /* input is copied, not overwritten; too large a matrix is refused */
    double A[4] = {0.0, 1.0, -4.0, -0.4}, A0[4], re[2], im[2];
    memcpy(A0, A, sizeof A);
    assert_int_equal(rbs_stability_eigen(A, 2, re, im, NULL), RBS_OK);
    assert_memory_equal(A, A0, sizeof A);
    assert_double_equal(fmax(re[0], re[1]), -0.2, 1e-14);
    assert_double_equal(fabs(im[0]), sqrt(4.0 - 0.04), 1e-14);
    double big[13 * 13] = {0}, r13[13], i13[13];
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_stability_eigen(big, 13, r13, i13, &err), RBS_EINVAL);
}

/* Jacobian at the equilibrium against doc/method.md §3's exact entries and against one-sided differences. */
static void test_jacobian(void **state)
{
    rbs_variant *v = *state;
    const rbs_model *m = &v->model;
    const double speeds[] = {137.0, 455.5, 1210.0};
    double worst = 0.0;
    for (int meth = 0; meth < RBS_NMETHODS; meth++) {
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, m, meth, &err), RBS_OK);
        for (size_t si = 0; si < 3; si++) {
            const double W = speeds[si];
            assert_int_equal(rbs_rotor_set_speed(r, W, 1, &err), RBS_OK);
            double y[RBS_NSTATE], J[144], res;
            assert_int_equal(rbs_rotor_equilibrium(r, y, &res, &err), RBS_OK);
            /* equilibrium: static force balance vanishes (relative to the weight) */
            {
                double f[6];
                rbs_rotor_static_residual(r, y, f);
                const double Wt = (m->rotor.m1 + m->rotor.m2 + m->rotor.m3) * m->rotor.g;
                for (int i = 0; i < 6; i++)
                    assert_true(fabs(f[i]) < 1e-8 * Wt);
            }
            /* a point off the equilibrium too, with velocities (the Jacobian is of the full RHS) */
            double y2[RBS_NSTATE], sc[RBS_NSTATE];
            rbs_rotor_scales(r, sc);
            for (int i = 0; i < RBS_NSTATE; i++)
                y2[i] = y[i] + 0.05 * (urand() - 0.5) * sc[i];
            const double *pts[2] = {y, y2};
            for (int p = 0; p < 2; p++) {
                const double *yy = pts[p];
                assert_int_equal(rbs_rotor_jacobian(r, yy, J, &err), RBS_OK);
                /* exact entries (doc/method.md §3) */
                rbs_seal_coeffs c;
                const double eps = hypot(yy[0], yy[1]) / m->seal.clearance;
                assert_int_equal(rbs_rotor_seal_at(r, eps, &c), 0);
                const double m1 = m->rotor.m1 + c.Mf;
                for (int i = 0; i < 6; i++)
                    for (int k = 0; k < RBS_NSTATE; k++)
                        assert_double_equal(J[i * 12 + k], k == 6 + i ? 1.0 : 0.0, 1e-9);
                assert_double_equal(J[6 * 12 + 2], m->rotor.k1 / m1, 1e-7 * m->rotor.k1 / m1);
                assert_double_equal(J[6 * 12 + 4], m->rotor.k2 / m1, 1e-7 * m->rotor.k2 / m1);
                assert_double_equal(J[7 * 12 + 3], m->rotor.k1 / m1, 1e-7 * m->rotor.k1 / m1);
                assert_double_equal(J[8 * 12 + 0], m->rotor.k1 / m->rotor.m2, 1e-7 * m->rotor.k1 / m->rotor.m2);
                assert_double_equal(J[9 * 12 + 1], m->rotor.k1 / m->rotor.m2, 1e-7 * m->rotor.k1 / m->rotor.m2);
                assert_double_equal(J[10 * 12 + 0], m->rotor.k2 / m->rotor.m3, 1e-7 * m->rotor.k2 / m->rotor.m3);
                assert_double_equal(J[11 * 12 + 1], m->rotor.k2 / m->rotor.m3, 1e-7 * m->rotor.k2 / m->rotor.m3);
                assert_double_equal(J[8 * 12 + 4], 0.0, 1e-9); /* journals are coupled only through the disk */
                assert_double_equal(J[10 * 12 + 2], 0.0, 1e-9);
                const double dd = (m->rotor.d1 + c.D) / m1, cc = 2.0 * c.Mf * W * c.tau / m1;
                assert_double_equal(J[6 * 12 + 6], -dd, 1e-7 * dd);
                assert_double_equal(J[7 * 12 + 7], -dd, 1e-7 * dd);
                assert_double_equal(J[6 * 12 + 7], -cc, 1e-7 * fabs(cc) + 1e-9);
                assert_double_equal(J[7 * 12 + 6], cc, 1e-7 * fabs(cc) + 1e-9);
                /* Richardson-extrapolated forward differences, step 2e-5 of the scale (not the 6e-6
                 * central step of rotor.c): error O(h²) */
                rbs_rotor *still = NULL;
                assert_int_equal(rbs_rotor_new(&still, m, meth, &err), RBS_OK);
                assert_int_equal(rbs_rotor_set_speed(still, W, 1, &err), RBS_OK);
                rbs_rotor_set_unbalance(still, 0);
                double f0[RBS_NSTATE];
                assert_int_equal(rbs_rotor_rhs(0.0, yy, f0, still), 0);
                double R[144];
                for (int k = 0; k < RBS_NSTATE; k++) {
                    const double h = 2e-5 * sc[k];
                    double yp[RBS_NSTATE], fh[RBS_NSTATE], fh2[RBS_NSTATE];
                    memcpy(yp, yy, sizeof yp);
                    yp[k] = yy[k] + h;
                    assert_int_equal(rbs_rotor_rhs(0.0, yp, fh, still), 0);
                    yp[k] = yy[k] + 0.5 * h;
                    assert_int_equal(rbs_rotor_rhs(0.0, yp, fh2, still), 0);
                    for (int i = 0; i < RBS_NSTATE; i++)
                        R[i * 12 + k] = 2.0 * (fh2[i] - f0[i]) / (0.5 * h) - (fh[i] - f0[i]) / h;
                }
                rbs_rotor_free(still);
                /* compare in scaled units: ∂f_i/∂y_k · sc_k against the row's largest such entry */
                for (int i = 6; i < RBS_NSTATE; i++) {
                    double rowmax = 0.0;
                    for (int k = 0; k < RBS_NSTATE; k++)
                        rowmax = fmax(rowmax, fabs(R[i * 12 + k]) * sc[k]);
                    for (int k = 0; k < RBS_NSTATE; k++) {
                        const double e = fabs(J[i * 12 + k] - R[i * 12 + k]) * sc[k] / rowmax;
                        worst = fmax(worst, e);
                        if (e > 1e-5)
                            fail_msg("%s %g rad/s point %d: J[%d][%d] = %.10g vs one-sided %.10g (%.3g of the row)",
                                     rbs_method_name(meth), W, p, i, k, J[i * 12 + k], R[i * 12 + k], e);
                    }
                }
            }
        }
        rbs_rotor_free(r);
    }
    print_message("Jacobian vs Richardson one-sided differences: worst %.3g of the row scale\n", worst);
}

/* Modes at several speeds: positive sorted frequencies, log decrements and max_re consistent with the
 * eigenvalues of the Jacobian at the reported equilibrium. */
static void test_modes_consistent(void **state)
{
    rbs_variant *v = *state;
    const double speeds[] = {90.0, 241.3, 333.3, 612.0, 888.8, 1499.0};
    for (int meth = 0; meth < RBS_NMETHODS; meth++) {
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, &v->model, meth, &err), RBS_OK);
        for (size_t si = 0; si < sizeof speeds / sizeof speeds[0]; si++) {
            assert_int_equal(rbs_rotor_set_speed(r, speeds[si], 1, &err), RBS_OK);
            rbs_modes md;
            double eq[RBS_NSTATE], J[144], re[12], im[12], sc[RBS_NSTATE];
            assert_int_equal(rbs_stability_modes(r, &md, eq, &err), RBS_OK);
            rbs_rotor_scales(r, sc);
            assert_true(md.speed == speeds[si]);
            assert_true(md.n >= 1 && md.n <= 6);
            for (int q = 0; q < 4; q++)
                assert_double_equal(md.equilibrium[q], eq[q] / sc[q], 1e-15);
            for (int q = 6; q < 12; q++)
                assert_true(eq[q] == 0.0);
            assert_int_equal(rbs_rotor_jacobian(r, eq, J, &err), RBS_OK);
            assert_int_equal(rbs_stability_eigen(J, 12, re, im, &err), RBS_OK);
            double mre = -INFINITY;
            size_t np = 0;
            for (int i = 0; i < 12; i++) {
                mre = fmax(mre, re[i]);
                if (im[i] > 0)
                    np++;
            }
            assert_double_equal(md.max_re, mre, 1e-12 * fabs(mre));
            assert_int_equal(md.n, np < 6 ? np : 6);
            for (size_t k = 0; k < md.n; k++) {
                assert_true(md.wd[k] > 0.0);
                if (k > 0)
                    assert_true(md.wd[k] >= md.wd[k - 1]);
                /* the frequency is one of the eigenvalues', and its log decrement matches that eigenvalue */
                int found = 0;
                for (int i = 0; i < 12; i++)
                    if (im[i] > 0 && fabs(im[i] - md.wd[k]) <= 1e-12 * im[i]) {
                        found = 1;
                        assert_double_equal(md.logdec[k], -2.0 * M_PI * re[i] / im[i], 1e-10 * (1.0 + fabs(md.logdec[k])));
                    }
                assert_true(found);
            }
            assert_true(isfinite(md.unbalance_y1) && md.unbalance_y1 > 0.0);
        }
        rbs_rotor_free(r);
    }
}

/* The linear unbalance response equals the time-domain response of the nonlinear model in its linear
 * regime (unbalance / 100): half peak-to-peak of Y1 over a converged window, to 1e-4. */
static void test_unbalance_response_vs_simulation(void **state)
{
    rbs_variant *v = *state;
    rbs_model m = v->model; /* shallow copy: shares the fitted surfaces (read-only) */
    m.rotor.e1 = v->model.rotor.e1 / 100.0;
    const double speeds[] = {213.0, 331.0, 517.0};
    rbs_integrator *it = NULL;
    rbs_sim_result *res = NULL;
    rbs_sim_opts so;
    rbs_error err;
    rbs_sim_opts_default(&so);
    so.revolutions = 160;
    so.transient = 120;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, &err), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&res, &so, &err), RBS_OK);
    for (int meth = 0; meth < RBS_NMETHODS; meth++) {
        rbs_rotor *r = NULL;
        assert_int_equal(rbs_rotor_new(&r, &m, meth, &err), RBS_OK);
        for (size_t si = 0; si < 3; si++) {
            assert_int_equal(rbs_rotor_set_speed(r, speeds[si], 1, &err), RBS_OK);
            rbs_modes md;
            double eq[RBS_NSTATE];
            assert_int_equal(rbs_stability_modes(r, &md, eq, &err), RBS_OK);
            assert_int_equal(rbs_sim_run(r, it, &so, eq, res, &err), RBS_OK);
            assert_int_equal(res->outcome, RBS_OUTCOME_OK);
            const double rel = fabs(res->amplitude[1] - md.unbalance_y1) / md.unbalance_y1;
            print_message("%-11s %5.0f rad/s: linear |Y1| %.6e C, simulated %.6e C (rel. %.2e)\n", rbs_method_name(meth),
                          speeds[si], md.unbalance_y1, res->amplitude[1], rel);
            if (rel > 1e-4) /* measured ~7e-6: the orbit's nonlinearity at 1e-3 C */
                fail_msg("linear unbalance response %.6g vs simulated %.6g at %g rad/s", md.unbalance_y1,
                         res->amplitude[1], speeds[si]);
        }
        rbs_rotor_free(r);
    }
    rbs_sim_result_free(res);
    rbs_integrator_free(it);
}

/* Campbell diagram and the peak of the linear unbalance response. */
static void test_unbalance_peak_near_crossing(void **state)
{
    rbs_variant *v = *state;
    const double w0 = 150.0, h = 5.0;
    const size_t n = 91; /* 150 .. 600 rad/s */
    rbs_modes *md = calloc(n, sizeof *md);
    assert_non_null(md);
    for (int meth = 0; meth < RBS_NMETHODS; meth++) {
        rbs_rotor *r = NULL;
        rbs_error err;
        assert_int_equal(rbs_rotor_new(&r, &v->model, meth, &err), RBS_OK);
        size_t ip = 0;
        for (size_t i = 0; i < n; i++) {
            assert_int_equal(rbs_rotor_set_speed(r, w0 + (double)i * h, 1, &err), RBS_OK);
            assert_int_equal(rbs_stability_modes(r, &md[i], NULL, &err), RBS_OK);
            if (md[i].unbalance_y1 > md[ip].unbalance_y1)
                ip = i;
        }
        assert_true(ip > 0 && ip + 1 < n); /* an interior peak */
        const double wp = md[ip].speed;
        /* synchronous crossings wd_k(Ω) = Ω (from above), with the damping ratio there: the first one
         * (lowest speed) and the least-damped one */
        double best_ld = INFINITY, wx = NAN, zeta = NAN, w1 = INFINITY, zeta1 = NAN;
        for (size_t i = 1; i < n; i++)
            for (size_t k = 0; k < md[i].n && k < md[i - 1].n; k++) {
                const double a = md[i - 1].wd[k] - md[i - 1].speed, b = md[i].wd[k] - md[i].speed;
                if (a > 0 && b <= 0) {
                    const double t = a / (a - b), ws = md[i - 1].speed + t * h;
                    const double ld = md[i - 1].logdec[k] + t * (md[i].logdec[k] - md[i - 1].logdec[k]);
                    const double z = ld / sqrt(4.0 * M_PI * M_PI + ld * ld);
                    if (ld < best_ld) {
                        best_ld = ld;
                        wx = ws;
                        zeta = z;
                    }
                    if (ws < w1) {
                        w1 = ws;
                        zeta1 = z;
                    }
                }
            }
        assert_true(isfinite(wx) && isfinite(w1));
        /* single-mode unbalance resonance: |Z| ∝ Ω² / |λ − iΩ||λ̄ − iΩ| peaks at ω_n / √(1 − 2ζ²), ω_n = ω_d / √(1 − ζ²) */
        /* (no interior peak, bound infinite, when ζ >= 1/√2) */
        const double bound = 2.0 * zeta * zeta < 1.0 ? wx / (sqrt(1.0 - zeta * zeta) * sqrt(1.0 - 2.0 * zeta * zeta))
                                                     : INFINITY;
        const double bound1 = 2.0 * zeta1 * zeta1 < 1.0
                                  ? w1 / (sqrt(1.0 - zeta1 * zeta1) * sqrt(1.0 - 2.0 * zeta1 * zeta1))
                                  : INFINITY;
        print_message("%-11s: unbalance response peak %.1f rad/s; first synchronous crossing %.1f rad/s (zeta %.3f, "
                      "single-mode peak bound %.1f); least-damped crossing %.1f rad/s (zeta %.3f, bound %.1f)\n",
                      rbs_method_name(meth), wp, w1, zeta1, bound1, wx, zeta, bound);
        assert_true(wp >= w1 - h && wp <= 1.1 * bound1);
        assert_true(wp >= wx - h && wp <= 1.1 * bound);
        rbs_rotor_free(r);
    }
    free(md);
}

/* Jeffcott rotor on rigid supports, state (x, y, x', y'): m x'' + c x' + k x = 0 (and y). A cross-coupled
 * stiffness Q, force (−Q y, Q x), gives m z'' + c z' + (k − iQ) z = 0 for z = x + iy; z = e^{iωt} at the
 * threshold needs k = mω² and Q = cω: Q0 = c·√(k/m) exactly, the forward mode at ω_n. Below Q0 the
 * least-damped mode whirls forward, with −Q (pushing backward) backward. */
static void jeffcott(double m, double c, double k, double Q, double *J)
{
    memset(J, 0, 16 * sizeof *J);
    J[0 * 4 + 2] = J[1 * 4 + 3] = 1.0;
    J[2 * 4 + 0] = J[3 * 4 + 1] = -k / m;
    J[2 * 4 + 2] = J[3 * 4 + 3] = -c / m;
    J[2 * 4 + 1] = -Q / m;
    J[3 * 4 + 0] = Q / m;
}

static void test_q0_jeffcott(void **state)
{
    (void)state;
    const struct { double m, c, k; } cases[] = {{23.85, 412.7, 3.917e7}, {7.31, 96.2, 8.45e6}, {131.0, 2.07e3, 2.2e8}};
    for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++) {
        double J[16], q0, wd;
        rbs_error err;
        jeffcott(cases[q].m, cases[q].c, cases[q].k, 0.0, J);
        assert_int_equal(rbs_stability_q0(J, 4, 0, 1, 2, 3, cases[q].m, &q0, &wd, &err), RBS_OK);
        const double wn = sqrt(cases[q].k / cases[q].m), exact = cases[q].c * wn;
        print_message("Jeffcott %zu: Q0 %.10g N/m, c wn %.10g, mode %.6g rad/s (wn %.6g)\n", q, q0, exact, wd, wn);
        assert_true(fabs(q0 - exact) < 1e-8 * exact);
        assert_true(fabs(wd - wn) < 1e-6 * wn);
        /* mode shapes */
        const int xi[2] = {0, 0}, yi[2] = {1, 1};
        rbs_mode_shape ms;
        jeffcott(cases[q].m, cases[q].c, cases[q].k, 0.5 * exact, J);
        assert_int_equal(rbs_stability_least_damped(J, 4, xi, yi, 1, &ms, &err), RBS_OK);
        assert_int_equal(ms.whirl, 1);
        assert_true(ms.logdec > 0.0 && fabs(ms.disk_share - 1.0) < 1e-12);
        jeffcott(cases[q].m, cases[q].c, cases[q].k, -0.5 * exact, J);
        assert_int_equal(rbs_stability_least_damped(J, 4, xi, yi, 1, &ms, &err), RBS_OK);
        assert_int_equal(ms.whirl, -1);
        (void)xi[1], (void)yi[1];
        /* already unstable at Q = 0 (negative damping): Q0 = 0 */
        jeffcott(cases[q].m, -cases[q].c, cases[q].k, 0.0, J);
        assert_int_equal(rbs_stability_q0(J, 4, 0, 1, 2, 3, cases[q].m, &q0, &wd, &err), RBS_OK);
        assert_double_equal(q0, 0.0, 0.0);
    }
    /* the same station listed twice: station 0's share is 1/2; the log decrement is the Jeffcott one */
    {
        double J[16];
        rbs_error err;
        rbs_mode_shape ms;
        jeffcott(23.85, 412.7, 3.917e7, 0.0, J);
        const int xi[2] = {0, 0}, yi[2] = {1, 1};
        assert_int_equal(rbs_stability_least_damped(J, 4, xi, yi, 2, &ms, &err), RBS_OK);
        assert_true(fabs(ms.disk_share - 0.5) < 1e-12);
        const double ld = 2.0 * M_PI * (412.7 / (2.0 * 23.85)) / sqrt(3.917e7 / 23.85 - pow(412.7 / (2.0 * 23.85), 2));
        assert_true(fabs(ms.logdec - ld) < 1e-9 * ld);
    }
    /* argument errors */
    double J[16], q0, wd;
    rbs_error err = RBS_ERROR_INIT;
    jeffcott(23.85, 412.7, 3.917e7, 0.0, J);
    assert_int_equal(rbs_stability_q0(J, 4, 0, 1, 2, 3, 0.0, &q0, &wd, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_stability_q0(J, 4, 0, 1, 2, 7, 1.0, &q0, &wd, &err), RBS_EINVAL);
}

/* The rotor's Q0 and least-damped mode at 628.3 rad/s (pump-default's maximum continuous speed): a finite
 * positive Q0 with the mode it destabilises, a forward-whirling disk mode with a positive log decrement. */
static void test_q0_rotor(void **state)
{
    const rbs_variant *v = *state;
    rbs_rotor *rot = NULL;
    rbs_error err;
    assert_int_equal(rbs_rotor_new(&rot, &v->model, RBS_METHOD_TRAD, &err), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(rot, 628.3, 0, &err), RBS_OK);
    double q0, wd;
    assert_int_equal(rbs_stability_rotor_q0(rot, &q0, &wd, &err), RBS_OK);
    rbs_mode_shape ms;
    assert_int_equal(rbs_stability_mode_shape(rot, &ms, &err), RBS_OK);
    print_message("rotor 628.3 rad/s: Q0 %.6g N/m at %.5g rad/s; least damped %.4g at %.5g rad/s, %s, disk %.3f\n",
                  q0, wd, ms.logdec, ms.wd, ms.whirl > 0 ? "forward" : "backward", ms.disk_share);
    assert_true(q0 > 0.0 && isfinite(q0));
    assert_true(ms.logdec > 0.0 && ms.disk_share > 0.5 && ms.disk_share <= 1.0);
    assert_int_equal(ms.whirl, 1);
    assert_true(fabs(wd - ms.wd) < 0.05 * ms.wd); /* Q0 destabilises that mode */
    rbs_rotor_free(rot);
}

/* The one mode tracker (rbs_stability_track, issue 19/22). (a) Two journal modes of nearly equal frequency,
 * the pump-default values at 1260 and 1270 rad/s: mode A (639.8 rad/s, δ 0.0225) → (642.5, −0.0015), mode B
 * (642.1, 0.0469) → (644.8, 0.0227): the nearest eigenvalue follows A to A, one crossing at
 * 1260 + 10·0.0225/0.0240 rad/s (the old figure rule, relative frequency plus absolute δ, took A to B and
 * found none). (b) Two modes whose frequencies cross (the stored order swaps) with δ = 1.9 and −0.8 on
 * either side: no crossing (the damping tells them apart). (c) A mode crossing back: direction −1; the
 * count beyond cap; a speed without modes skipped; NULL arguments. */
static void test_track_crossings(void **state)
{
    (void)state;
    {
        const double sp[2] = {1260.0, 1270.0};
        const size_t nm[2] = {2, 2};
        const double wd[4] = {639.8, 642.1, 642.5, 644.8}, ld[4] = {0.0225, 0.0469, -0.0015, 0.0227};
        rbs_crossing x[4];
        assert_int_equal(rbs_stability_track(sp, nm, wd, ld, 2, 2, 6, x, 4), 1);
        const double exact = 1260.0 + 10.0 * 0.0225 / (0.0225 + 0.0015);
        print_message("journal pair: crossing at %.6f rad/s (exact %.6f), mode %d, %.4f rad/s\n", x[0].speed, exact,
                      x[0].mode, x[0].frequency);
        assert_true(fabs(x[0].speed - exact) < 1e-9);
        assert_true(fabs(x[0].frequency - (639.8 + (642.5 - 639.8) * 0.0225 / 0.0240)) < 1e-9);
        assert_int_equal(x[0].direction, 1);
        assert_int_equal(x[0].mode, 1);
        assert_int_equal(rbs_stability_journal_mode(&x[0]), -1); /* no shape yet */
        x[0].disk_share = 0.0069;
        assert_int_equal(rbs_stability_journal_mode(&x[0]), 1);
        x[0].disk_share = 0.9489;
        assert_int_equal(rbs_stability_journal_mode(&x[0]), 0);
    }
    {
        /* frequencies 300 / 310 at speed 1, 310.5 / 299.2 (sorted: 299.2 first) at speed 2 */
        const double sp[2] = {500.0, 510.0};
        const size_t nm[2] = {2, 2};
        const double wd[4] = {300.0, 310.0, 299.2, 310.5}, ld[4] = {1.9, -0.8, -0.81, 1.88};
        rbs_crossing x[4];
        assert_int_equal(rbs_stability_track(sp, nm, wd, ld, 2, 2, 6, x, 4), 0);
    }
    {
        const double sp[4] = {100.0, 110.0, 120.0, 130.0};
        const size_t nm[4] = {1, 0, 1, 1};
        const double wd[4] = {50.0, NAN, 50.5, 51.0}, ld[4] = {-0.2385, NAN, 0.1172, 0.2};
        rbs_crossing x[1];
        assert_int_equal(rbs_stability_track(sp, nm, wd, ld, 1, 4, 6, x, 1), 1);
        assert_int_equal(x[0].direction, -1);
        assert_true(fabs(x[0].speed - (100.0 + 20.0 * 0.2385 / (0.2385 + 0.1172))) < 1e-9);
        assert_int_equal(rbs_stability_track(sp, nm, wd, ld, 1, 4, 6, x, 0), 1); /* counted, none written */
        assert_int_equal(rbs_stability_track(NULL, nm, wd, ld, 1, 4, 6, x, 1), 0);
        assert_int_equal(rbs_stability_method_crossings(NULL, x, 1, NULL), 0);
    }
}

/* rbs_stability_mode_near picks the eigenvalue the tracker followed, not the least damped one: two
 * decoupled damped oscillators (ω 3.17, ζ 0.083 and ω 5.41, ζ 0.0371); a target near the first gives
 * ωd = ω√(1−ζ²), δ = 2πζ/√(1−ζ²) of the first, the least-damped mode is the second. Bad targets: EINVAL. */
static void test_mode_near(void **state)
{
    (void)state;
    const double w1 = 3.17, z1 = 0.083, w2 = 5.41, z2 = 0.0371;
    /* state (a, b, a', b') */
    const double J[16] = {0, 0, 1, 0, 0, 0, 0, 1, -w1 * w1, 0, -2 * z1 * w1, 0, 0, -w2 * w2, 0, -2 * z2 * w2};
    const int xi[1] = {0}, yi[1] = {1};
    rbs_mode_shape ms;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_stability_mode_near(J, 4, xi, yi, 1, 3.1, 0.4, &ms, &err), RBS_OK);
    assert_true(fabs(ms.wd - w1 * sqrt(1 - z1 * z1)) < 1e-9 * w1);
    assert_true(fabs(ms.logdec - 2 * M_PI * z1 / sqrt(1 - z1 * z1)) < 1e-9);
    assert_int_equal(rbs_stability_least_damped(J, 4, xi, yi, 1, &ms, &err), RBS_OK);
    assert_true(fabs(ms.wd - w2 * sqrt(1 - z2 * z2)) < 1e-9 * w2);
    assert_int_equal(rbs_stability_mode_near(J, 4, xi, yi, 1, -3.1, 0.4, &ms, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_stability_mode_near(J, 4, xi, yi, 1, 3.1, NAN, &ms, &err), RBS_EINVAL);
}


/* Issue 23, every mode's shape (rbs_stability_shapes). (a) A Jeffcott rotor on rigid supports with a cross-coupled
 * stiffness Q (m z'' + c z' + (k − iQ) z = 0 for z = x + iy): its two oscillatory modes are a forward one,
 * the root of m λ² + c λ + k − iQ = 0 with Im λ > 0, and a backward one, the root of m λ² + c λ + k + iQ = 0
 * with Im λ > 0 (z̄ whirls against the shaft); both have the same frequency, and Q > 0 takes damping from the
 * forward mode and gives it to the backward one. Both found, sorted by
 * frequency, with the exact ωd, δ and whirl. (b) Argument errors. */
static void test_shapes_jeffcott(void **state)
{
    (void)state;
    const double m = 23.85, c = 412.7, k = 3.917e7, Q = 1.173e5;
    double J[16];
    jeffcott(m, c, k, Q, J);
    const int xi[1] = {0}, yi[1] = {1};
    rbs_mode_shape ms[6];
    size_t n = 0;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_stability_shapes(J, 4, xi, yi, 1, ms, 6, &n, &err), RBS_OK);
    assert_int_equal(n, 2);
    int seen_f = 0, seen_b = 0;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        /* λ = (−c ± √(c² − 4m(k ∓ iQ)))/(2m), the root with Im λ > 0; sgn +1: forward (k − iQ) */
        const double complex disc = csqrt(c * c - 4.0 * m * (k - (double)sgn * I * Q));
        double complex l = (-c + disc) / (2.0 * m);
        if (cimag(l) <= 0)
            l = (-c - disc) / (2.0 * m);
        const double wd = cimag(l), ld = -2.0 * M_PI * creal(l) / cimag(l);
        /* the two modes have the same |Im λ| (the roots of one quadratic: −c/2m ± (p + iq)): told apart by δ */
        size_t hit = 0;
        for (size_t q = 0; q < n; q++)
            if (fabs(ms[q].wd - wd) < 1e-9 * wd && fabs(ms[q].logdec - ld) < 1e-3 * fabs(ld)) {
                hit = q + 1;
                assert_int_equal(ms[q].whirl, sgn);
                assert_true(fabs(ms[q].logdec - ld) < 1e-8 * fabs(ld));
                assert_true(fabs(ms[q].disk_share - 1.0) < 1e-12);
                assert_true(isnan(ms[q].journal2_share) && isnan(ms[q].journal3_share));
            }
        print_message("Jeffcott with Q: %s mode %.6f rad/s, δ %.6f, found as mode %zu\n", sgn > 0 ? "forward" : "backward",
                      wd, ld, hit);
        assert_true(hit > 0);
        if (sgn > 0)
            seen_f = 1;
        else
            seen_b = 1;
    }
    assert_true(seen_f && seen_b);
    assert_true(ms[0].wd <= ms[1].wd * (1.0 + 1e-12));
    /* the forward mode is the less damped one (Q > 0) and is the least-damped of rbs_stability_least_damped */
    rbs_mode_shape ld;
    assert_int_equal(rbs_stability_least_damped(J, 4, xi, yi, 1, &ld, &err), RBS_OK);
    assert_int_equal(ld.whirl, 1);
    /* cap: only the first (lowest) mode written */
    assert_int_equal(rbs_stability_shapes(J, 4, xi, yi, 1, ms, 1, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    assert_int_equal(rbs_stability_shapes(J, 4, xi, yi, 3, ms, 6, &n, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_stability_shapes(J, 1, xi, yi, 1, ms, 6, &n, &err), RBS_EINVAL);
}

/* Every mode of pump-default's rotor at 628.3 rad/s (its MCS), both methods: the stations' shares add up to 1;
 * the rotor is symmetric (m2 = m3, k1 = k2, d2 = d3, equal bearings), so the journals' shares are equal in
 * every mode; the least-damped of them is rbs_stability_mode_shape's. With m3 raised to 11.37 kg they are not
 * (the check can fail). */
static void test_shapes_rotor_symmetric(void **state)
{
    const rbs_variant *v = *state;
    for (int asym = 0; asym < 2; asym++)
        for (int method = 0; method < RBS_NMETHODS; method++) {
            rbs_model mdl = v->model;
            if (asym)
                mdl.rotor.m3 = 11.37;
            rbs_rotor *rot = NULL;
            rbs_error err;
            assert_int_equal(rbs_rotor_new(&rot, &mdl, method, &err), RBS_OK);
            assert_int_equal(rbs_rotor_set_speed(rot, 628.3, 0, &err), RBS_OK);
            rbs_mode_shape ms[6], least;
            size_t n = 0;
            assert_int_equal(rbs_stability_rotor_shapes(rot, ms, 6, &n, &err), RBS_OK);
            assert_int_equal(rbs_stability_mode_shape(rot, &least, &err), RBS_OK);
            assert_true(n >= 3);
            double worst = 0.0;
            int found_least = 0;
            for (size_t q = 0; q < n; q++) {
                const double sum = ms[q].disk_share + ms[q].journal2_share + ms[q].journal3_share;
                print_message("%s %s mode %zu: %.2f rad/s δ %.4f %s disk %.4f J2 %.4f J3 %.4f\n",
                              asym ? "m3 11.37" : "symmetric", method == RBS_METHOD_VP ? "VP" : "trad", q + 1, ms[q].wd, ms[q].logdec,
                              ms[q].whirl > 0 ? "forward" : "backward", ms[q].disk_share, ms[q].journal2_share,
                              ms[q].journal3_share);
                assert_true(fabs(sum - 1.0) < 1e-12);
                assert_true(ms[q].whirl == 1 || ms[q].whirl == -1);
                assert_true(ms[q].speed == 628.3);
                assert_true(q == 0 || ms[q].wd >= ms[q - 1].wd);
                worst = fmax(worst, fabs(ms[q].journal2_share - ms[q].journal3_share));
                if (ms[q].wd == least.wd && ms[q].logdec == least.logdec && ms[q].disk_share == least.disk_share)
                    found_least = 1;
            }
            assert_true(found_least);
            if (asym)
                assert_true(worst > 1e-3);
            else
                assert_true(worst < 1e-6);
            rbs_rotor_free(rot);
        }
}

#define WITH_VARIANT(t) cmocka_unit_test_setup_teardown(t, test_setup_variant, test_teardown_variant)
TEST_MAIN(cmocka_unit_test(test_eigen_damped_oscillators), WITH_VARIANT(test_jacobian),
          WITH_VARIANT(test_modes_consistent), WITH_VARIANT(test_unbalance_response_vs_simulation),
          WITH_VARIANT(test_unbalance_peak_near_crossing), cmocka_unit_test(test_q0_jeffcott),
          WITH_VARIANT(test_q0_rotor), cmocka_unit_test(test_track_crossings), cmocka_unit_test(test_mode_near),
          cmocka_unit_test(test_shapes_jeffcott), WITH_VARIANT(test_shapes_rotor_symmetric))
