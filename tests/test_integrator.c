/* test_integrator.c — the Dormand–Prince 5(4) integrator against the closed-form solution of a damped,
 * harmonically forced oscillator  x'' + 2ζω0 x' + ω0² x = F cos ωt  (ω0 2.385, ζ 0.1371, F 1.713, ω 1.618):
 * observed order with fixed steps, error vs tolerance with error control, dense output inside steps,
 * domain refusal, non-finite solutions, step limits and the evaluation count. The Rosenbrock method (RODAS)
 * on the same oscillator: order 4 with fixed steps (n×n and second-order m×m solves), error vs tolerance,
 * its dense output; on a stiff oscillator (damping eigenvalue −2.385e5): L-stable large steps, the
 * stiffness detection switching to it and back, and bit-for-bit Dormand–Prince where nothing is stiff.
 * Radau IIA (stiff_method 1): order 5 and its dense cubic with fixed steps, Prothero–Robinson at λ = −2.385e6
 * (steps of h|λ| up to 1.4e6, order >= 3), Van der Pol at μ = 1e3 against a tight DP5 run, the second-order
 * m×m solves against the n×n ones on a 4-state chain, and the work counters' identities. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rbs/integrator.h"
#include "testutil.h"

static const double W0 = 2.385, ZETA = 0.1371, FF = 1.713, WF = 1.618, X0 = 0.4137, V0 = -0.2719;
static const double TEND = 7.31;

static int osc_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)ctx;
    f[0] = y[1];
    f[1] = FF * cos(WF * t) - 2.0 * ZETA * W0 * y[1] - W0 * W0 * y[0];
    return 0;
}

static void osc_exact(double t, double *x, double *v)
{
    const double d = (W0 * W0 - WF * WF) * (W0 * W0 - WF * WF) + (2 * ZETA * W0 * WF) * (2 * ZETA * W0 * WF);
    const double a = FF * (W0 * W0 - WF * WF) / d, b = FF * 2 * ZETA * W0 * WF / d;
    const double wd = W0 * sqrt(1 - ZETA * ZETA), s = ZETA * W0;
    const double c1 = X0 - a, c2 = (V0 - b * WF + s * c1) / wd;
    const double e = exp(-s * t), cw = cos(wd * t), sw = sin(wd * t);
    *x = a * cos(WF * t) + b * sin(WF * t) + e * (c1 * cw + c2 * sw);
    *v = -a * WF * sin(WF * t) + b * WF * cos(WF * t) + e * (-s * (c1 * cw + c2 * sw) + wd * (-c1 * sw + c2 * cw));
}

static double err_at(const double *y, double t)
{
    double x, v;
    osc_exact(t, &x, &v);
    return fmax(fabs(y[0] - x), fabs(y[1] - v));
}

/* integrate to TEND; returns status; *nsteps accepted steps */
static int run_to(rbs_integrator *it, const rbs_ode_opts *o, double tend, unsigned long *nsteps)
{
    const double y0[2] = {X0, V0};
    int s = rbs_integrator_reset(it, osc_rhs, NULL, o, 0.0, y0, NULL);
    if (s != RBS_OK)
        return s;
    unsigned long n = 0;
    while (rbs_integrator_t(it) < tend) {
        rbs_error err;
        rbs_error_clear(&err);
        s = rbs_integrator_step(it, tend, &err);
        if (s != RBS_OK) {
            printf("integrator: step failed at t = %.17g: %s\n", rbs_integrator_t(it), err.msg);
            return s;
        }
        n++;
    }
    if (nsteps)
        *nsteps = n;
    return RBS_OK;
}

/* 0. The closed form is right: it satisfies the ODE (central differences) and the initial values. */
static void test_exact_solution(void **st)
{
    (void)st;
    double x, v;
    osc_exact(0, &x, &v);
    assert_true(fabs(x - X0) < 1e-15 && fabs(v - V0) < 1e-15);
    for (double t = 0.3; t < 7; t += 1.37) {
        const double h = 1e-4;
        double xm, vm, xp, vp, x0, v0;
        osc_exact(t - h, &xm, &vm);
        osc_exact(t + h, &xp, &vp);
        osc_exact(t, &x0, &v0);
        const double acc = (xp - 2 * x0 + xm) / (h * h), vel = (xp - xm) / (2 * h);
        assert_true(fabs(vel - v0) < 1e-7);
        assert_true(fabs(acc + 2 * ZETA * W0 * v0 + W0 * W0 * x0 - FF * cos(WF * t)) < 1e-6);
    }
}

/* 1. Observed order with fixed steps (expect ~5, require >= 4). */
static void test_fixed_step_order(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const int Ns[] = {23, 46, 92, 184, 368};
    double e[5];
    for (int k = 0; k < 5; k++) {
        rbs_ode_opts o = {.rtol = 0, .atol = NULL, .h_init = 0, .h_max = 0, .fixed_h = TEND / Ns[k]};
        unsigned long n = 0;
        assert_int_equal(run_to(it, &o, TEND, &n), RBS_OK);
        assert_true(rbs_integrator_t(it) == TEND);
        if (n < (unsigned long)Ns[k] || n > (unsigned long)Ns[k] + 1)
            fail_msg("fixed step h = T/%d took %lu steps", Ns[k], n);
        e[k] = err_at(rbs_integrator_y(it), TEND);
    }
    printf("integrator: fixed-step errors");
    for (int k = 0; k < 5; k++)
        printf(" N=%d %.3g", Ns[k], e[k]);
    printf("\nintegrator: observed order");
    double min_order = 99;
    for (int k = 0; k + 1 < 5; k++) {
        if (e[k + 1] < 1e-13)
            break;
        const double p = log2(e[k] / e[k + 1]);
        printf(" %.3f", p);
        min_order = fmin(min_order, p);
    }
    printf("\n");
    if (!(min_order >= 4.0 && min_order < 6.5))
        fail_msg("observed order %.3f, expected ~5", min_order);
    rbs_integrator_free(it);
}

/* 2. Error control: the global error falls as rtol tightens and stays near the tolerance. */
static void test_tolerance(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const double tols[] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
    double prev = INFINITY;
    unsigned long prevn = 0;
    printf("integrator: adaptive global error");
    for (int k = 0; k < 5; k++) {
        const double atol[2] = {tols[k], tols[k]};
        rbs_ode_opts o = {.rtol = tols[k], .atol = atol, .h_init = 0.01, .h_max = 0, .fixed_h = 0};
        unsigned long n = 0;
        assert_int_equal(run_to(it, &o, TEND, &n), RBS_OK);
        assert_true(rbs_integrator_t(it) == TEND);
        const double e = err_at(rbs_integrator_y(it), TEND);
        printf(" rtol %.0e: %.3g (%lu steps)", tols[k], e, n);
        if (!(e < prev) || !(e < 200.0 * tols[k]))
            fail_msg("rtol %g: global error %.3g (previous %.3g)", tols[k], e, prev);
        assert_true(n > prevn);
        prev = e;
        prevn = n;
        /* evaluation count: 1 at reset + 6 per attempted step (FSAL) */
        rbs_integrator_stats s = rbs_integrator_get_stats(it);
        assert_int_equal(s.naccept, n);
        assert_int_equal(s.nfev, 1 + 6 * (s.naccept + s.nreject));
    }
    printf("\n");
    rbs_integrator_free(it);
}

/* 3. Dense output inside steps, fixed and adaptive steps. */
/* Integrate the oscillator from t = 0 to TEND with the options o; the largest error against the closed form
 * at the step ends (*end_err) and at three interior points of every step (*dense_err, dense output). Also
 * checks that the interpolant ends at each step's state. */
static void dense_errors(rbs_integrator *it, const rbs_ode_opts *o, double *end_err, double *dense_err)
{
    static const double thetas[] = {0.1713, 0.5, 0.7385};
    const double y0[2] = {X0, V0};
    assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, o, 0.0, y0, NULL), RBS_OK);
    *end_err = *dense_err = 0;
    while (rbs_integrator_t(it) < TEND) {
        assert_int_equal(rbs_integrator_step(it, TEND, NULL), RBS_OK);
        const double t0 = rbs_integrator_t_prev(it), t1 = rbs_integrator_t(it);
        *end_err = fmax(*end_err, err_at(rbs_integrator_y(it), t1));
        for (int k = 0; k < 3; k++) {
            double d[2];
            const double t = t0 + thetas[k] * (t1 - t0);
            rbs_integrator_dense(it, t, 0, 2, d);
            *dense_err = fmax(*dense_err, err_at(d, t));
        }
        /* the ends of the interpolant are the step's states */
        double a[2], b[1];
        rbs_integrator_dense(it, t1, 0, 2, a);
        rbs_integrator_dense(it, t1, 1, 1, b);
        assert_true(fabs(a[0] - rbs_integrator_y(it)[0]) < 1e-14 && fabs(a[1] - rbs_integrator_y(it)[1]) < 1e-14);
        assert_true(b[0] == a[1]);
    }
}

static void test_dense_output(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    double dense_prev = 0;
    for (int pass = 0; pass < 3; pass++) {
        const int N = 40 << pass;
        rbs_ode_opts o = {.fixed_h = TEND / N};
        double end_err, dense_err;
        dense_errors(it, &o, &end_err, &dense_err);
        printf("integrator: fixed h = T/%d: max step-end error %.3g, max mid-step dense error %.3g\n", N, end_err,
               dense_err);
        if (!(dense_err < 10.0 * end_err + 1e-14))
            fail_msg("dense output error %.3g not comparable to the step error %.3g", dense_err, end_err);
        if (pass > 0 && !(dense_err < dense_prev / 12.0)) /* 4th-order interpolant: ~1/16 per halving */
            fail_msg("dense error %.3g did not fall like h^4 (previous %.3g)", dense_err, dense_prev);
        dense_prev = dense_err;
    }
    /* adaptive */
    const double atol[2] = {1e-9, 1e-9};
    rbs_ode_opts o = {.rtol = 1e-9, .atol = atol, .h_init = 1e-3};
    double end_err, dense_err;
    dense_errors(it, &o, &end_err, &dense_err);
    printf("integrator: adaptive rtol 1e-9: max step-end error %.3g, max mid-step dense error %.3g\n", end_err,
           dense_err);
    if (!(dense_err < 10.0 * end_err + 1e-13))
        fail_msg("adaptive dense error %.3g vs step error %.3g", dense_err, end_err);
    rbs_integrator_free(it);
}

/* 4. Domain refusal: the RHS refuses y > 1.2385 for y' = 1 (and x > 0.5 for the oscillator). */
typedef struct { double limit; int calls; } dom_ctx;
static int ramp_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)t;
    dom_ctx *c = ctx;
    c->calls++;
    if (y[0] > c->limit)
        return 1;
    f[0] = 1.0;
    return 0;
}
static int osc_limited(double t, const double *y, double *f, void *ctx)
{
    if (y[0] > *(const double *)ctx)
        return 1;
    return osc_rhs(t, y, f, NULL);
}

static void test_domain(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 1, NULL), RBS_OK);
    for (int fixed = 0; fixed < 2; fixed++) {
        dom_ctx c = {1.2385, 0};
        const double atol[1] = {1e-8};
        rbs_ode_opts o = {.rtol = 1e-8, .atol = atol, .h_init = 0.01, .fixed_h = fixed ? 0.0137 : 0};
        const double y0[1] = {0.0};
        assert_int_equal(rbs_integrator_reset(it, ramp_rhs, &c, &o, 0.0, y0, NULL), RBS_OK);
        int s = RBS_OK;
        rbs_error err;
        rbs_error_clear(&err);
        for (int k = 0; k < 100000 && s == RBS_OK && rbs_integrator_t(it) < 10.0; k++)
            s = rbs_integrator_step(it, 10.0, &err);
        if (s != RBS_INTEG_DOMAIN)
            fail_msg("%s steps: refusing RHS gave status %d (%s) at t = %.17g, expected RBS_INTEG_DOMAIN",
                     fixed ? "fixed" : "adaptive", s, err.msg, rbs_integrator_t(it));
        assert_int_equal(err.status, RBS_INTEG_DOMAIN);
        assert_true(rbs_integrator_y(it)[0] <= 1.2385 && rbs_integrator_t(it) <= 1.2385 + 1e-12);
        assert_true(rbs_integrator_t(it) > 1.2385 - 0.02);
    }
    /* an initial state outside the domain is refused at reset */
    {
        dom_ctx c = {1.2385, 0};
        rbs_ode_opts o = {.rtol = 1e-8, .h_init = 0.01};
        const double y0[1] = {1.5};
        rbs_error err;
        rbs_error_clear(&err);
        assert_int_equal(rbs_integrator_reset(it, ramp_rhs, &c, &o, 0.0, y0, &err), RBS_INTEG_DOMAIN);
    }
    rbs_integrator_free(it);
    /* oscillator whose orbit crosses the refused region x > 0.5 */
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    double lim = 0.5;
    const double atol[2] = {1e-9, 1e-9};
    rbs_ode_opts o = {.rtol = 1e-9, .atol = atol, .h_init = 0.01};
    const double y0[2] = {X0, V0 + 1.0};
    assert_int_equal(rbs_integrator_reset(it, osc_limited, &lim, &o, 0.0, y0, NULL), RBS_OK);
    int s = RBS_OK;
    while (s == RBS_OK && rbs_integrator_t(it) < TEND)
        s = rbs_integrator_step(it, TEND, NULL);
    assert_int_equal(s, RBS_INTEG_DOMAIN);
    assert_true(rbs_integrator_y(it)[0] <= 0.5);
    rbs_integrator_free(it);
}

/* 5. Blow-up (y' = y², singular at t = 1/2.385) ends with RBS_ENUMERIC, not a hang. */
static int blow_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)t, (void)ctx;
    f[0] = y[0] * y[0];
    return 0;
}
static void test_blowup(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 1, NULL), RBS_OK);
    rbs_ode_opts o = {.rtol = 1e-8, .h_init = 0.01};
    const double y0[1] = {2.385};
    assert_int_equal(rbs_integrator_reset(it, blow_rhs, NULL, &o, 0.0, y0, NULL), RBS_OK);
    int s = RBS_OK;
    for (int k = 0; k < 1000000 && s == RBS_OK && rbs_integrator_t(it) < 1.0; k++)
        s = rbs_integrator_step(it, 1.0, NULL);
    assert_int_equal(s, RBS_ENUMERIC);
    assert_true(rbs_integrator_t(it) < 1.0 / 2.385 + 1e-6); /* stops at the pole (to the tolerance) */
    rbs_integrator_free(it);
}

/* 6. Steps never exceed h_max nor pass t_limit; bad options are refused. */
static void test_limits(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    rbs_ode_opts o = {.rtol = 1e-6, .h_init = 0.5, .h_max = 0.0713};
    const double y0[2] = {X0, V0};
    assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &o, 0.0, y0, NULL), RBS_OK);
    const double lims[] = {0.2385, 1.0, 3.3, TEND};
    for (int k = 0; k < 4; k++) {
        while (rbs_integrator_t(it) < lims[k]) {
            assert_int_equal(rbs_integrator_step(it, lims[k], NULL), RBS_OK);
            assert_true(rbs_integrator_t(it) - rbs_integrator_t_prev(it) <= 0.0713 * (1 + 1e-6));
            assert_true(rbs_integrator_t(it) <= lims[k]);
        }
        assert_true(rbs_integrator_t(it) == lims[k]);
    }
    assert_true(err_at(rbs_integrator_y(it), TEND) < 1e-4);
    /* fixed-size steps of h_max with limits a hair above, a little above and exactly at multiples of it */
    for (int k = 0; k < 3; k++) {
        rbs_ode_opts oh = {.rtol = 1e-3, .h_init = 1.0, .h_max = 0.0713};
        assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &oh, 0.0, y0, NULL), RBS_OK);
        const double lim = 37 * 0.0713 * (k == 0 ? 1.0 : k == 1 ? 1.0 + 1e-14 : 1.0 + 3e-4);
        rbs_error e2;
        rbs_error_clear(&e2);
        while (rbs_integrator_t(it) < lim) {
            if (rbs_integrator_step(it, lim, &e2) != RBS_OK)
                fail_msg("h_max steps to %.17g: %s", lim, e2.msg);
            assert_true(rbs_integrator_t(it) - rbs_integrator_t_prev(it) <= 0.0713 * (1 + 1e-6));
        }
        assert_true(rbs_integrator_t(it) == lim);
    }
    rbs_ode_opts bad = {.rtol = 0, .h_init = 0.1};
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &bad, 0.0, y0, &err), RBS_EINVAL);
    bad = (rbs_ode_opts){.rtol = 1e-6, .h_init = 0};
    assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &bad, 0.0, y0, NULL), RBS_EINVAL);
    rbs_integrator_free(it);
    assert_int_equal(rbs_integrator_new(&it, 0, NULL), RBS_EINVAL);
    assert_null(it);
}

/* 7. Fixed steps that do not divide the interval exactly end at t_limit without a spurious failure. */
static void test_fixed_step_end(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    int failures = 0;
    for (int N = 7; N < 400; N += 3) {
        for (int r = 0; r < 3; r++) {
            const double tend = (r == 0) ? TEND : (r == 1) ? 2.0 * M_PI / 1.2385 * 3 : 0.1 * N;
            rbs_ode_opts o = {.fixed_h = tend / N};
            unsigned long n = 0;
            if (run_to(it, &o, tend, &n) != RBS_OK) {
                failures++;
                continue;
            }
            assert_true(rbs_integrator_t(it) == tend);
        }
    }
    if (failures)
        fail_msg("%d fixed-step runs failed before reaching t_limit", failures);
    rbs_integrator_free(it);
}

/* The stop flag: an RHS that raises it after 5000 evaluations (a signal arriving mid-run) ends the
 * stepping with RBS_EINTR within RBS_INTEG_CANCEL_EVERY attempts (6 evaluations each), and the state kept
 * is the last accepted one (t advanced, finite). Without the flag the same run reaches its end. */
typedef struct { volatile int flag; unsigned long calls, raise_at; } cancel_ctx;
static int cancel_rhs(double t, const double *y, double *f, void *ctx)
{
    cancel_ctx *c = ctx;
    if (++c->calls == c->raise_at)
        c->flag = 15;
    return osc_rhs(t, y, f, NULL);
}

static void test_cancel_flag(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const double y0[2] = {X0, V0};
    for (int with_flag = 0; with_flag < 2; with_flag++) {
        cancel_ctx c = {.flag = 0, .calls = 0, .raise_at = 5000};
        /* fixed tiny steps: 1e6 steps to the end, so the flag is raised long before it */
        rbs_ode_opts o = {.fixed_h = TEND / 1e6, .cancel = with_flag ? (volatile const int *)&c.flag : NULL};
        rbs_error err;
        rbs_error_clear(&err);
        assert_int_equal(rbs_integrator_reset(it, cancel_rhs, &c, &o, 0.0, y0, &err), RBS_OK);
        int s = RBS_OK;
        unsigned long steps = 0;
        while (s == RBS_OK && rbs_integrator_t(it) < TEND && steps < 2000000) {
            s = rbs_integrator_step(it, TEND, &err);
            steps++;
        }
        if (!with_flag) {
            assert_int_equal(s, RBS_OK);
            assert_true(rbs_integrator_t(it) == TEND);
            continue;
        }
        assert_int_equal(s, RBS_EINTR);
        assert_int_equal(err.status, RBS_EINTR);
        assert_non_null(strstr(err.msg, "interrupted"));
        const unsigned long after = c.calls - c.raise_at;
        assert_true(after <= 6ul * RBS_INTEG_CANCEL_EVERY);
        assert_true(rbs_integrator_t(it) > 0.0 && rbs_integrator_t(it) < TEND);
        assert_true(isfinite(rbs_integrator_y(it)[0]) && isfinite(rbs_integrator_y(it)[1]));
        /* stopping again: every further call returns at once while the flag stays up */
        const unsigned long n0 = rbs_integrator_get_stats(it).nfev;
        rbs_error_clear(&err);
        assert_int_equal(rbs_integrator_step(it, TEND, &err), RBS_EINTR);
        assert_true(rbs_integrator_get_stats(it).nfev == n0);
    }
    rbs_integrator_free(it);
}

/* 10. An odd dimension (the workspace pads its arrays to an even length): the oscillator plus a decay
 * z' = −0.7319 z, z(0) = 1.2385. With fixed steps the oscillator's components are bit for bit those of the
 * two-component run (the components' stage sums are independent, the padding adds nothing); with error
 * control z follows its closed form, and the dense output of every component (value and power-basis
 * polynomial) matches the closed forms inside the steps. */
static const double LAM = 0.7319, Z0 = 1.2385;
static int osc_decay_rhs(double t, const double *y, double *f, void *ctx)
{
    osc_rhs(t, y, f, ctx);
    f[2] = -LAM * y[2];
    return 0;
}

static void test_odd_dimension(void **st)
{
    (void)st;
    rbs_integrator *i2 = NULL, *i3 = NULL;
    assert_int_equal(rbs_integrator_new(&i2, 2, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_new(&i3, 3, NULL), RBS_OK);
    const double y2[2] = {X0, V0}, y3[3] = {X0, V0, Z0};
    rbs_ode_opts o = {.fixed_h = TEND / 97};
    assert_int_equal(rbs_integrator_reset(i2, osc_rhs, NULL, &o, 0.0, y2, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_reset(i3, osc_decay_rhs, NULL, &o, 0.0, y3, NULL), RBS_OK);
    while (rbs_integrator_t(i2) < TEND) {
        assert_int_equal(rbs_integrator_step(i2, TEND, NULL), RBS_OK);
        assert_int_equal(rbs_integrator_step(i3, TEND, NULL), RBS_OK);
        const double tm = 0.5 * (rbs_integrator_t_prev(i2) + rbs_integrator_t(i2));
        double d2[2], d3[3];
        rbs_integrator_dense(i2, tm, 0, 2, d2);
        rbs_integrator_dense(i3, tm, 0, 3, d3);
        assert_memory_equal(rbs_integrator_y(i2), rbs_integrator_y(i3), 2 * sizeof(double));
        assert_memory_equal(d2, d3, 2 * sizeof(double));
    }
    const double zexact = Z0 * exp(-LAM * TEND);
    if (!(fabs(rbs_integrator_y(i3)[2] - zexact) < 1e-9 * Z0))
        fail_msg("fixed steps: z(T) = %.15g, exact %.15g", rbs_integrator_y(i3)[2], zexact);
    /* error control */
    const double atol[3] = {1e-10, 1e-10, 1e-10};
    rbs_ode_opts oa = {.rtol = 1e-10, .atol = atol, .h_init = 1e-3};
    assert_int_equal(rbs_integrator_reset(i3, osc_decay_rhs, NULL, &oa, 0.0, y3, NULL), RBS_OK);
    double worst = 0.0;
    while (rbs_integrator_t(i3) < TEND) {
        assert_int_equal(rbs_integrator_step(i3, TEND, NULL), RBS_OK);
        const double t0 = rbs_integrator_t_prev(i3), h = rbs_integrator_t(i3) - t0;
        const double th = 0.3719, tm = t0 + th * h;
        double d[3], x, v, a[5];
        rbs_integrator_dense(i3, tm, 0, 3, d);
        osc_exact(tm, &x, &v);
        const double z = Z0 * exp(-LAM * tm);
        worst = fmax(worst, fmax(fmax(fabs(d[0] - x), fabs(d[1] - v)), fabs(d[2] - z)));
        for (size_t c = 0; c < 3; c++) {
            rbs_integrator_dense_poly(i3, c, a);
            const double p = a[0] + th * (a[1] + th * (a[2] + th * (a[3] + th * a[4])));
            if (!(fabs(p - d[c]) <= 1e-13 * (fabs(d[c]) + 1.0)))
                fail_msg("component %zu at t %.6g: power basis %.17g, dense %.17g", c, tm, p, d[c]);
        }
    }
    if (!(worst < 1e-7))
        fail_msg("odd dimension, rtol 1e-10: dense error %.3g", worst);
    printf("integrator: 3 components (odd): fixed steps bitwise as 2; adaptive dense error %.3g\n", worst);
    rbs_integrator_free(i2);
    rbs_integrator_free(i3);
}

/* ---- the Rosenbrock method ---- */
static int osc_jac(double t, const double *y, double *J, double *ft, void *ctx)
{
    (void)y, (void)ctx;
    J[0] = 0.0, J[1] = 1.0, J[2] = -W0 * W0, J[3] = -2.0 * ZETA * W0;
    ft[0] = 0.0, ft[1] = -FF * WF * sin(WF * t);
    return 0;
}

/* 10. RODAS with fixed steps: the error at TEND falls like h^4 (1/16 per halving), the same with the
 * second-order reduction of the linear solves (m = 1) as with the 2×2 solve. */
static void test_rosenbrock_order(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    for (size_t so = 0; so < 2; so++) {
        double prev = 0.0;
        for (int pass = 0; pass < 4; pass++) {
            const int N = 40 << pass;
            rbs_ode_opts o = {.fixed_h = TEND / N, .stiff = RBS_STIFF_ALWAYS, .jac = osc_jac, .second_order = so};
            assert_int_equal(run_to(it, &o, TEND, NULL), RBS_OK);
            const double e = err_at(rbs_integrator_y(it), TEND);
            const rbs_integrator_stats s = rbs_integrator_get_stats(it);
            assert_int_equal(s.nros, (unsigned long)N);
            assert_int_equal(s.njac, (unsigned long)N);
            assert_int_equal(s.nsol, 6ul * (unsigned long)N);
            assert_int_equal(s.nfev, 1ul + 6ul * (unsigned long)N);
            printf("integrator: RODAS %s, h = T/%d: error %.3g%s\n", so ? "m×m" : "n×n", N, e,
                   pass ? "" : " (ratio per halving follows)");
            if (pass > 0 && !(prev / e > 12.0 && prev / e < 22.0))
                fail_msg("RODAS error ratio %.3g per halving, order 4 gives ~16", prev / e);
            prev = e;
        }
    }
    rbs_integrator_free(it);
}

/* 11. RODAS adaptive: the error follows the tolerance (within 30× of rtol, shrinking with it) and its dense
 * output (order 3) inside the steps is of the size of the step errors. */
static void test_rosenbrock_tolerance(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    double prev = 1.0;
    for (int k = 0; k < 3; k++) {
        const double tol = 1e-6 * pow(0.01, k);
        const double atol[2] = {tol, tol};
        rbs_ode_opts o = {.rtol = tol, .atol = atol, .h_init = 1e-3, .stiff = RBS_STIFF_ALWAYS, .jac = osc_jac,
                          .second_order = 1};
        double end_err, dense_err;
        dense_errors(it, &o, &end_err, &dense_err);
        const rbs_integrator_stats s = rbs_integrator_get_stats(it);
        printf("integrator: RODAS rtol %.0e: %lu steps (%lu rejected), max step-end error %.3g, mid-step dense %.3g\n",
               tol, s.naccept, s.nreject, end_err, dense_err);
        if (!(end_err < 30.0 * tol) || !(end_err < prev))
            fail_msg("RODAS rtol %g: error %.3g", tol, end_err);
        if (!(dense_err < 10.0 * end_err + 1e-12))
            fail_msg("RODAS dense error %.3g vs step error %.3g", dense_err, end_err);
        prev = end_err;
    }
    rbs_integrator_free(it);
}

/* A stiff damped oscillator x'' + C x' + K x = F cos ωt (C 2.385e5, K 4.137): eigenvalues −C and −K/C. */
static const double SC = 2.385e5, SK = 4.137;
static int stiff_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)ctx;
    f[0] = y[1];
    f[1] = FF * cos(WF * t) - SC * y[1] - SK * y[0];
    return 0;
}
static int stiff_jac(double t, const double *y, double *J, double *ft, void *ctx)
{
    (void)y, (void)ctx;
    J[0] = 0.0, J[1] = 1.0, J[2] = -SK, J[3] = -SC;
    ft[0] = 0.0, ft[1] = -FF * WF * sin(WF * t);
    return 0;
}
static int run_stiff(rbs_integrator *it, const rbs_ode_opts *o, double tend, double *y)
{
    const double y0[2] = {0.2385, -0.1371};
    int s = rbs_integrator_reset(it, stiff_rhs, NULL, o, 0.0, y0, NULL);
    while (s == RBS_OK && rbs_integrator_t(it) < tend)
        s = rbs_integrator_step(it, tend, NULL);
    memcpy(y, rbs_integrator_y(it), 2 * sizeof *y);
    return s;
}

/* 12. Stiff: Dormand–Prince is held at its stability bound (h C ≈ 3.3: ~6e5 RHS evaluations to t = 8.3);
 * RBS_STIFF_AUTO detects it within tens of steps and switches to RODAS, whose steps follow the slow
 * solution; the answers agree (against RODAS at rtol 1e-11) to the tolerance. With stiff_h below the
 * explicit step no switch happens and the run is bit for bit Dormand–Prince's. */
static void test_stiff_switch(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const double tend = 8.3, tol = 1e-8, atol[2] = {tol, tol}, atol_t[2] = {1e-11, 1e-11};
    double yd[2], ya[2], yt[2], yh[2];
    rbs_ode_opts o = {.rtol = tol, .atol = atol, .h_init = 1e-3};
    assert_int_equal(run_stiff(it, &o, tend, yd), RBS_OK);
    const rbs_integrator_stats sd = rbs_integrator_get_stats(it);
    o.stiff = RBS_STIFF_AUTO, o.jac = stiff_jac, o.second_order = 1;
    assert_int_equal(run_stiff(it, &o, tend, ya), RBS_OK);
    const rbs_integrator_stats sa = rbs_integrator_get_stats(it);
    rbs_ode_opts ot = {.rtol = 1e-11, .atol = atol_t, .h_init = 1e-3, .stiff = RBS_STIFF_ALWAYS, .jac = stiff_jac};
    assert_int_equal(run_stiff(it, &ot, tend, yt), RBS_OK);
    const double ed = fmax(fabs(yd[0] - yt[0]), fabs(yd[1] - yt[1])), ea = fmax(fabs(ya[0] - yt[0]), fabs(ya[1] - yt[1]));
    printf("integrator: stiff C = %.4g: DP5 %lu RHS (%lu steps), auto %lu RHS + %lu Jacobians (%lu Rosenbrock steps, "
           "%lu switches), errors %.3g / %.3g\n", SC, sd.nfev, sd.naccept, sa.nfev, sa.njac, sa.nros, sa.nswitch, ed, ea);
    assert_true(sd.naccept > 100000); /* held by stability: 3.3 / C per step */
    assert_true(sa.nswitch >= 1 && sa.nros > 0);
    assert_true(rbs_integrator_work(&sa) < 0.01 * (double)sd.nfev);
    assert_true(ea < 100.0 * tol && ed < 100.0 * tol);
    /* switching only where the explicit steps are shorter than stiff_h: here they are not (stiff_h tiny) */
    o.stiff_h = 1e-7;
    assert_int_equal(run_stiff(it, &o, tend, yh), RBS_OK);
    const rbs_integrator_stats sh = rbs_integrator_get_stats(it);
    assert_int_equal(sh.nswitch, 0);
    assert_int_equal(sh.nfev, sd.nfev);
    assert_memory_equal(yh, yd, sizeof yd);
    rbs_integrator_free(it);
}

/* 13. A non-stiff problem under RBS_STIFF_AUTO takes exactly Dormand–Prince's steps (the detection only reads),
 * and the stiff modes need a Jacobian. */
static void test_stiff_auto_nonstiff(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const double atol[2] = {1e-9, 1e-9};
    rbs_ode_opts o = {.rtol = 1e-9, .atol = atol, .h_init = 1e-3};
    assert_int_equal(run_to(it, &o, TEND, NULL), RBS_OK);
    double y0[2];
    memcpy(y0, rbs_integrator_y(it), sizeof y0);
    const rbs_integrator_stats s0 = rbs_integrator_get_stats(it);
    o.stiff = RBS_STIFF_AUTO, o.jac = osc_jac;
    assert_int_equal(run_to(it, &o, TEND, NULL), RBS_OK);
    const rbs_integrator_stats s1 = rbs_integrator_get_stats(it);
    assert_memory_equal(rbs_integrator_y(it), y0, sizeof y0);
    assert_int_equal(s1.nfev, s0.nfev);
    assert_int_equal(s1.nswitch, 0);
    assert_int_equal(rbs_integrator_method(it), 0);
    assert_true(rbs_integrator_work(&s1) == (double)s1.nfev);
    rbs_error err = RBS_ERROR_INIT;
    o.jac = NULL;
    const double yy[2] = {X0, V0};
    assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &o, 0.0, yy, &err), RBS_EINVAL);
    o.jac = osc_jac, o.second_order = 3;
    rbs_error_clear(&err);
    assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &o, 0.0, yy, &err), RBS_EINVAL);
    rbs_integrator_free(it);
}

/* 14. The Rosenbrock error test's tolerance factor (rbs_ode_opts.stiff_tol): 0 and 1 are the plain test, bit
 * for bit; 100 at rtol 1e-9 takes the steps of about rtol 1e-7 (fewer than at factor 1, an error above the
 * factor-1 run's and within 30× of 1e-7, as test 11 asks of rtol 1e-7); below 1, negative or not finite is
 * refused. */
static void test_rosenbrock_tol_factor(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const double tol = 1e-9, atol[2] = {tol, tol};
    rbs_ode_opts o = {.rtol = tol, .atol = atol, .h_init = 1e-3, .stiff = RBS_STIFF_ALWAYS, .jac = osc_jac,
                      .second_order = 1};
    double y0[2], y1[2], e[3];
    rbs_integrator_stats s[3];
    const double fac[3] = {0.0, 1.0, 100.0};
    for (int k = 0; k < 3; k++) {
        o.stiff_tol = fac[k];
        assert_int_equal(run_to(it, &o, TEND, NULL), RBS_OK);
        s[k] = rbs_integrator_get_stats(it);
        e[k] = err_at(rbs_integrator_y(it), TEND);
        memcpy(k == 0 ? y0 : y1, rbs_integrator_y(it), sizeof y0);
        if (k == 1) {
            assert_memory_equal(y0, y1, sizeof y0);
            assert_int_equal(s[1].naccept, s[0].naccept);
            assert_int_equal(s[1].nreject, s[0].nreject);
            assert_int_equal(s[1].nfev, s[0].nfev);
        }
        printf("integrator: RODAS rtol %.0e, error test x %g: %lu steps (%lu rejected), error at TEND %.3g\n", tol,
               fac[k], s[k].naccept, s[k].nreject, e[k]);
    }
    if (!(s[2].naccept < s[1].naccept / 2) || !(e[2] > e[1]) || !(e[2] < 30.0 * 100.0 * tol))
        fail_msg("factor 100: %lu steps (factor 1: %lu), error %.3g (factor 1: %.3g)", s[2].naccept, s[1].naccept,
                 e[2], e[1]);
    rbs_error err = RBS_ERROR_INIT;
    const double yy[2] = {X0, V0}, bad[4] = {0.5, -1.0, NAN, INFINITY};
    for (int k = 0; k < 4; k++) {
        o.stiff_tol = bad[k];
        rbs_error_clear(&err);
        assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &o, 0.0, yy, &err), RBS_EINVAL);
        assert_non_null(strstr(err.msg, "tolerance factor"));
    }
    rbs_integrator_free(it);
}

/* no_dense (issue 24): a run that asks for no dense output takes the same steps to the same bits (the
 * coefficients are only skipped, the FSAL swap and the error control untouched): the accepted states, step
 * sizes and counts of the two runs agree exactly at every step. */
static void test_no_dense(void **state)
{
    (void)state;
    const double atol[2] = {2.385e-9, 2.385e-9};
    rbs_integrator *a = NULL, *b = NULL;
    assert_int_equal(rbs_integrator_new(&a, 2, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_new(&b, 2, NULL), RBS_OK);
    rbs_ode_opts oa = {.rtol = 1e-9, .atol = atol, .h_init = 1e-3, .h_max = 0.0713};
    rbs_ode_opts ob = oa;
    ob.no_dense = 1;
    const double y0[2] = {X0, V0};
    assert_int_equal(rbs_integrator_reset(a, osc_rhs, NULL, &oa, 0.0, y0, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_reset(b, osc_rhs, NULL, &ob, 0.0, y0, NULL), RBS_OK);
    unsigned long n = 0;
    while (rbs_integrator_t(a) < TEND) {
        assert_int_equal(rbs_integrator_step(a, TEND, NULL), RBS_OK);
        assert_int_equal(rbs_integrator_step(b, TEND, NULL), RBS_OK);
        assert_memory_equal(rbs_integrator_y(a), rbs_integrator_y(b), 2 * sizeof(double));
        const double ta = rbs_integrator_t(a), tb = rbs_integrator_t(b), ha = rbs_integrator_h(a),
                     hb = rbs_integrator_h(b);
        assert_memory_equal(&ta, &tb, sizeof ta);
        assert_memory_equal(&ha, &hb, sizeof ha);
        n++;
    }
    assert_true(n > 20);
    const rbs_integrator_stats sa = rbs_integrator_get_stats(a), sb = rbs_integrator_get_stats(b);
    assert_int_equal(sa.nfev, sb.nfev);
    assert_int_equal(sa.naccept, sb.naccept);
    assert_int_equal(sa.nreject, sb.nreject);
    assert_true(err_at(rbs_integrator_y(b), TEND) < 1e-7);
    rbs_integrator_free(a);
    rbs_integrator_free(b);
}

/* ---- Radau IIA (rbs_ode_opts.stiff_method = RBS_STIFF_RADAU) ---- */

/* The work formula by hand from the counters (RBS_COST_*), and the counters' identities of a run whose steps
 * are all Radau steps: one real and one complex solve per Newton iteration (plus the error estimates' real
 * ones), 3 RHS calls per iteration plus one per accepted step (the new state's f) plus the first f. */
static void radau_counters(const rbs_integrator_stats *s, int fixed)
{
    const double w = (double)s->nfev + RBS_COST_JAC * (double)s->njac + RBS_COST_DEC * (double)s->ndec +
                     RBS_COST_SOL * (double)s->nsol + RBS_COST_NEWT * (double)s->nnewt +
                     RBS_COST_RDEC * (double)s->nrdec + RBS_COST_RSOL * (double)s->nrsol +
                     RBS_COST_CDEC * (double)s->ncdec + RBS_COST_CSOL * (double)s->ncsol;
    assert_true(rbs_integrator_work(s) == w);
    assert_int_equal(s->nros, 0);
    assert_int_equal(s->ndec, 0);
    assert_int_equal(s->nsol, 0);
    assert_int_equal(s->nrad, s->naccept);
    assert_int_equal(s->ncsol, s->nnewt);
    assert_int_equal(s->nrdec, s->ncdec);
    assert_true(s->nnewt >= s->nrad && s->njac >= 1 && s->ncdec >= s->njac);
    if (fixed) {
        assert_int_equal(s->nrsol, s->nnewt);
        assert_int_equal(s->nfev, 1ul + 3ul * s->nnewt + s->nrad);
    } else {
        /* one error estimate (a real solve) per converged attempt, accepted or rejected, and a second one with
         * an RHS call where a first or post-rejection step's estimate is >= 1 (the filtering) */
        assert_true(s->nrsol >= s->nnewt + s->nrad && s->nfev >= 1ul + 3ul * s->nnewt + s->nrad);
        const unsigned long xfev = s->nfev - (1ul + 3ul * s->nnewt + s->nrad), xsol = s->nrsol - (s->nnewt + s->nrad);
        assert_true(xfev <= xsol && xsol - xfev <= s->nreject);
    }
}

/* 16. Radau IIA with fixed steps on the forced oscillator (smooth, non-stiff): the error at TEND falls like h^5
 * (ratio ≈ 32 per halving), the same with the second-order m×m reduction as with the 2×2 solves; the
 * counters of test 17's identities; and the dense output (the collocation cubic, order 4 inside the steps:
 * ratio ≈ 16) is continuous: at t_prev it is the previous state, at t the new one. */
static void test_radau_order(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    double yfull[4][2];
    for (size_t so = 0; so < 2; so++) {
        double prev = 0.0, dprev = 0.0;
        for (int pass = 0; pass < 4; pass++) {
            const int N = 20 << pass;
            rbs_ode_opts o = {.fixed_h = TEND / N, .stiff = RBS_STIFF_ALWAYS, .jac = osc_jac, .second_order = so,
                              .stiff_method = RBS_STIFF_RADAU};
            const double y0[2] = {X0, V0};
            assert_int_equal(rbs_integrator_reset(it, osc_rhs, NULL, &o, 0.0, y0, NULL), RBS_OK);
            double dense = 0.0, yprev[2] = {X0, V0};
            while (rbs_integrator_t(it) < TEND) {
                assert_int_equal(rbs_integrator_step(it, TEND, NULL), RBS_OK);
                const double t0 = rbs_integrator_t_prev(it), t1 = rbs_integrator_t(it);
                double d0[2], d1[2], dm[2];
                rbs_integrator_dense(it, t0, 0, 2, d0);
                rbs_integrator_dense(it, t1, 0, 2, d1);
                assert_memory_equal(d0, yprev, sizeof d0);
                for (int c = 0; c < 2; c++)
                    assert_true(fabs(d1[c] - rbs_integrator_y(it)[c]) <= 1e-15 * (1.0 + fabs(d1[c])));
                const double tm = t0 + 0.3719 * (t1 - t0);
                rbs_integrator_dense(it, tm, 0, 2, dm);
                dense = fmax(dense, err_at(dm, tm));
                for (size_t c = 0; c < 2; c++) {
                    double a[5];
                    rbs_integrator_dense_poly(it, c, a);
                    assert_true(a[4] == 0.0);
                    const double th = 0.3719, pv = a[0] + th * (a[1] + th * (a[2] + th * a[3]));
                    assert_true(fabs(pv - dm[c]) <= 1e-13 * (fabs(dm[c]) + 1.0));
                }
                memcpy(yprev, rbs_integrator_y(it), sizeof yprev);
            }
            const double e = err_at(rbs_integrator_y(it), TEND);
            const rbs_integrator_stats s = rbs_integrator_get_stats(it);
            radau_counters(&s, 1);
            assert_int_equal(s.nrad, (unsigned long)N);
            assert_int_equal(s.njac, (unsigned long)N);
            if (so == 0)
                memcpy(yfull[pass], rbs_integrator_y(it), sizeof yfull[pass]);
            else /* the reduced solves give the full ones' states (to rounding) */
                for (int c = 0; c < 2; c++)
                    if (!(fabs(yfull[pass][c] - rbs_integrator_y(it)[c]) <= 1e-13))
                        fail_msg("Radau m×m vs n×n, h = T/%d: %.17g vs %.17g", N, rbs_integrator_y(it)[c],
                                 yfull[pass][c]);
            printf("integrator: Radau %s, h = T/%d: error %.3g, mid-step dense %.3g, Newton %.2f/step%s\n",
                   so ? "m×m" : "n×n", N, e, dense, (double)s.nnewt / (double)s.nrad,
                   pass ? "" : " (ratios per halving follow)");
            if (pass > 0 && !(prev / e > 25.0 && prev / e < 40.0))
                fail_msg("Radau error ratio %.3g per halving, order 5 gives ~32", prev / e);
            if (pass > 0 && !(dprev / dense > 12.0 && dprev / dense < 40.0))
                fail_msg("Radau dense error ratio %.3g per halving, the cubic gives ~16", dprev / dense);
            prev = e, dprev = dense;
        }
    }
    rbs_integrator_free(it);
}

/* Prothero–Robinson y' = λ(y − g) + g', g(t) = sin(ωt) + 0.4137 t, λ = −2.385e6: y = g from y(0) = g(0). */
static const double PR_LAM = -2.385e6;
static double pr_g(double t) { return sin(WF * t) + 0.4137 * t; }
static int pr_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)ctx;
    f[0] = PR_LAM * (y[0] - pr_g(t)) + WF * cos(WF * t) + 0.4137;
    return 0;
}
static int pr_jac(double t, const double *y, double *J, double *ft, void *ctx)
{
    (void)y, (void)ctx;
    J[0] = PR_LAM;
    ft[0] = -PR_LAM * (WF * cos(WF * t) + 0.4137) - WF * WF * sin(WF * t);
    return 0;
}

/* 17. Prothero–Robinson, stiff: fixed steps of h|λ| = 1.7e5 .. 1.4e6 (L-stability: no blow-up, and the
 * stiffly accurate last stage follows g) with an error falling at least like h^3 per halving (Radau IIA's
 * stage order 3; RODAS printed for comparison); adaptive at rtol 1e-8: a few dozen steps, error within 10 rtol. */
static void test_radau_prothero(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 1, NULL), RBS_OK);
    const double tend = 1.713, y0[1] = {0.0};
    for (int meth = 1; meth >= 0; meth--) {
        double prev = 0.0;
        for (int pass = 0; pass < 4; pass++) {
            const int N = 3 << pass;
            rbs_ode_opts o = {.fixed_h = tend / N, .stiff = RBS_STIFF_ALWAYS, .jac = pr_jac, .stiff_method = meth};
            assert_int_equal(rbs_integrator_reset(it, pr_rhs, NULL, &o, 0.0, y0, NULL), RBS_OK);
            while (rbs_integrator_t(it) < tend)
                assert_int_equal(rbs_integrator_step(it, tend, NULL), RBS_OK);
            const double e = fabs(rbs_integrator_y(it)[0] - pr_g(tend));
            printf("integrator: Prothero–Robinson %s, h|λ| = %.3g: error %.3g%s\n", meth ? "Radau" : "RODAS",
                   tend / N * -PR_LAM, e, pass ? "" : " (ratios per halving follow)");
            if (meth == 1) {
                if (!(e < 1e-4))
                    fail_msg("Radau on Prothero–Robinson, h = %.3g: error %.3g", tend / N, e);
                if (pass > 0 && !(prev / e > 7.0))
                    fail_msg("Radau Prothero–Robinson error ratio %.3g per halving, stage order 3 gives >= 8", prev / e);
            }
            prev = e;
        }
    }
    const double atol[1] = {1e-8};
    rbs_ode_opts oa = {.rtol = 1e-8, .atol = atol, .h_init = 1e-6, .stiff = RBS_STIFF_ALWAYS, .jac = pr_jac,
                       .stiff_method = RBS_STIFF_RADAU};
    assert_int_equal(rbs_integrator_reset(it, pr_rhs, NULL, &oa, 0.0, y0, NULL), RBS_OK);
    while (rbs_integrator_t(it) < tend)
        assert_int_equal(rbs_integrator_step(it, tend, NULL), RBS_OK);
    const rbs_integrator_stats s = rbs_integrator_get_stats(it);
    const double e = fabs(rbs_integrator_y(it)[0] - pr_g(tend));
    printf("integrator: Prothero–Robinson Radau rtol 1e-8: %lu steps (%lu rejected), %lu Newton, error %.3g\n",
           s.naccept, s.nreject, s.nnewt, e);
    radau_counters(&s, 0);
    assert_true(s.naccept < 200 && e < 1e-7);
    rbs_integrator_free(it);
}

/* Van der Pol in Hairer's scaled form, ε = 1e-6 (μ = 1e3): y1' = y2, y2' = ((1 − y1²) y2 − y1)/ε. */
static const double VDP_EPS = 1e-6;
static int vdp_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)t, (void)ctx;
    f[0] = y[1];
    f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / VDP_EPS;
    return 0;
}
static int vdp_jac(double t, const double *y, double *J, double *ft, void *ctx)
{
    (void)t, (void)ctx;
    J[0] = 0.0, J[1] = 1.0;
    J[2] = (-2.0 * y[0] * y[1] - 1.0) / VDP_EPS, J[3] = (1.0 - y[0] * y[0]) / VDP_EPS;
    ft[0] = ft[1] = 0.0;
    return 0;
}
static void vdp_run(rbs_integrator *it, const rbs_ode_opts *o, double tend, double *y)
{
    const double y0[2] = {2.0, -0.66};
    assert_int_equal(rbs_integrator_reset(it, vdp_rhs, NULL, o, 0.0, y0, NULL), RBS_OK);
    while (rbs_integrator_t(it) < tend)
        assert_int_equal(rbs_integrator_step(it, tend, NULL), RBS_OK);
    memcpy(y, rbs_integrator_y(it), 2 * sizeof *y);
}

/* 18. Van der Pol μ = 1e3 through its first fast jump (t = 0 .. 0.9385) against Dormand–Prince at rtol 1e-12:
 * Radau at rtol 1e-7 within 100 rtol (y1) with far fewer RHS-equivalents than the explicit method's;
 * the m×m reduction and the n×n solves take the same steps to within rounding; RBS_STIFF_AUTO with Radau
 * switches to it and agrees too. */
static void test_radau_vdp(void **st)
{
    (void)st;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, 2, NULL), RBS_OK);
    const double tend = 0.9385, at_r[2] = {1e-12, 1e-12}, tol = 1e-7, atol[2] = {tol, tol};
    double yr[2], yf[2], ym[2], ya[2];
    rbs_ode_opts orf = {.rtol = 1e-12, .atol = at_r, .h_init = 1e-9};
    vdp_run(it, &orf, tend, yr);
    const rbs_integrator_stats sr = rbs_integrator_get_stats(it);
    rbs_ode_opts o = {.rtol = tol, .atol = atol, .h_init = 1e-6, .stiff = RBS_STIFF_ALWAYS, .jac = vdp_jac,
                      .stiff_method = RBS_STIFF_RADAU};
    vdp_run(it, &o, tend, yf);
    const rbs_integrator_stats sf = rbs_integrator_get_stats(it);
    radau_counters(&sf, 0);
    o.second_order = 1;
    vdp_run(it, &o, tend, ym);
    const rbs_integrator_stats sm = rbs_integrator_get_stats(it);
    o.stiff = RBS_STIFF_AUTO;
    vdp_run(it, &o, tend, ya);
    const rbs_integrator_stats sa = rbs_integrator_get_stats(it);
    const double ef = fabs(yf[0] - yr[0]), em = fabs(ym[0] - yr[0]), ea = fabs(ya[0] - yr[0]);
    printf("integrator: Van der Pol μ = 1e3 to t = %.4g: DP5 rtol 1e-12 %lu RHS; Radau rtol %.0e n×n %lu steps "
           "(%lu rejected, %.2f Newton/step, work %.0f) error %.3g, m×m %lu steps error %.3g; auto %lu switches, "
           "%lu Radau steps, error %.3g (y1 = %.15g)\n",
           tend, sr.nfev, tol, sf.naccept, sf.nreject, (double)sf.nnewt / (double)sf.nrad, rbs_integrator_work(&sf), ef,
           sm.naccept, em, sa.nswitch, sa.nrad, ea, yr[0]);
    assert_true(ef < 100.0 * tol && em < 100.0 * tol && ea < 100.0 * tol);
    assert_true(fabs(yf[0] - ym[0]) < 1e-3 * tol || sf.naccept != sm.naccept);
    assert_true((sm.naccept > sf.naccept ? sm.naccept - sf.naccept : sf.naccept - sm.naccept) <= sf.naccept / 50 + 2);
    assert_true(rbs_integrator_work(&sf) < 0.05 * (double)sr.nfev);
    assert_true(sa.nswitch >= 1 && sa.nrad > 0 && sa.nros == 0);
    /* stiff_method outside 0, 1 is refused */
    rbs_error err = RBS_ERROR_INIT;
    o.stiff_method = 2;
    const double y0[2] = {2.0, -0.66};
    assert_int_equal(rbs_integrator_reset(it, vdp_rhs, NULL, &o, 0.0, y0, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "stiff method"));
    rbs_integrator_free(it);
}

/* A 2-mass chain with a stiff damper and a cubic spring (m = 2: the reduction's index loops over a 2×2 A, B):
 * x1'' = F cos ωt − k x1 + κ (x2 − x1) − c x1' − α x1³, x2'' = −κ (x2 − x1) − C x2' (C = 2.385e4). */
static int chain_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)ctx;
    f[0] = y[2], f[1] = y[3];
    f[2] = FF * cos(WF * t) - 4.137 * y[0] + 1.713 * (y[1] - y[0]) - 0.1371 * y[2] - 2.385 * y[0] * y[0] * y[0];
    f[3] = -1.713 * (y[1] - y[0]) - 2.385e4 * y[3];
    return 0;
}
static int chain_jac(double t, const double *y, double *J, double *ft, void *ctx)
{
    (void)ctx;
    memset(J, 0, 16 * sizeof *J);
    J[0 * 4 + 2] = 1.0, J[1 * 4 + 3] = 1.0;
    J[2 * 4 + 0] = -4.137 - 1.713 - 3.0 * 2.385 * y[0] * y[0], J[2 * 4 + 1] = 1.713, J[2 * 4 + 2] = -0.1371;
    J[3 * 4 + 0] = 1.713, J[3 * 4 + 1] = -1.713, J[3 * 4 + 3] = -2.385e4;
    ft[0] = ft[1] = ft[3] = 0.0, ft[2] = -FF * WF * sin(WF * t);
    return 0;
}

/* 19. The second-order reduction (m = 2) against the full 4×4 solves, Newton and all: fixed steps give the
 * same states to rounding at every step, adaptive runs the same step count and states within 10 rtol. */
static void test_radau_reduced(void **st)
{
    (void)st;
    rbs_integrator *a = NULL, *b = NULL;
    assert_int_equal(rbs_integrator_new(&a, 4, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_new(&b, 4, NULL), RBS_OK);
    const double y0[4] = {0.4137, -0.2385, 0.1713, 0.0}, atol[4] = {1e-9, 1e-9, 1e-9, 1e-9};
    for (int adaptive = 0; adaptive < 2; adaptive++) {
        rbs_ode_opts oa = {.stiff = RBS_STIFF_ALWAYS, .jac = chain_jac, .stiff_method = RBS_STIFF_RADAU};
        if (adaptive)
            oa.rtol = 1e-9, oa.atol = atol, oa.h_init = 1e-4;
        else
            oa.fixed_h = 0.0713;
        rbs_ode_opts ob = oa;
        ob.second_order = 2;
        assert_int_equal(rbs_integrator_reset(a, chain_rhs, NULL, &oa, 0.0, y0, NULL), RBS_OK);
        assert_int_equal(rbs_integrator_reset(b, chain_rhs, NULL, &ob, 0.0, y0, NULL), RBS_OK);
        double worst = 0.0;
        while (rbs_integrator_t(a) < TEND) {
            assert_int_equal(rbs_integrator_step(a, TEND, NULL), RBS_OK);
            assert_int_equal(rbs_integrator_step(b, TEND, NULL), RBS_OK);
            for (int c = 0; c < 4; c++)
                worst = fmax(worst, fabs(rbs_integrator_y(a)[c] - rbs_integrator_y(b)[c]));
        }
        const rbs_integrator_stats sa = rbs_integrator_get_stats(a), sb = rbs_integrator_get_stats(b);
        printf("integrator: Radau 4-state chain %s: full %lu steps %lu Newton, reduced %lu steps %lu Newton, "
               "largest state difference %.3g\n", adaptive ? "rtol 1e-9" : "fixed", sa.naccept, sa.nnewt, sb.naccept,
               sb.nnewt, worst);
        assert_true(rbs_integrator_t(b) == TEND);
        assert_int_equal(sa.naccept, sb.naccept);
        assert_true(worst < (adaptive ? 1e-8 : 1e-12)); /* adaptive: rounding through the controller, 10 rtol */
        radau_counters(&sb, !adaptive);
    }
    rbs_integrator_free(a);
    rbs_integrator_free(b);
}

TEST_MAIN(
          cmocka_unit_test(test_exact_solution), cmocka_unit_test(test_fixed_step_order),
          cmocka_unit_test(test_tolerance),      cmocka_unit_test(test_dense_output),
          cmocka_unit_test(test_domain),         cmocka_unit_test(test_blowup),
          cmocka_unit_test(test_limits),         cmocka_unit_test(test_fixed_step_end),
          cmocka_unit_test(test_cancel_flag),    cmocka_unit_test(test_odd_dimension),
          cmocka_unit_test(test_rosenbrock_order), cmocka_unit_test(test_rosenbrock_tolerance),
          cmocka_unit_test(test_stiff_switch),   cmocka_unit_test(test_stiff_auto_nonstiff),
          cmocka_unit_test(test_rosenbrock_tol_factor), cmocka_unit_test(test_no_dense),
          cmocka_unit_test(test_radau_order),    cmocka_unit_test(test_radau_prothero),
          cmocka_unit_test(test_radau_vdp),      cmocka_unit_test(test_radau_reduced))
