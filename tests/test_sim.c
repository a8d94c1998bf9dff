/* test_sim.c — one-speed simulation (doc/method.md §4–5):
 *  - linear Jeffcott limit of the real model: rbs_rotor with g = 0, a negligible oil film, constant seal
 *    coefficients (n1 = n2 = 0, b = 0) is a linear isotropic 3-mass system whose unbalance response has a
 *    closed form (complex amplitudes, solved here); rbs_sim_run's Poincaré points and amplitudes must match
 *    it. This checks the RHS (seal cross-coupling signs, Mf in the disk mass, shaft coupling, unbalance
 *    phase), the integrator and the amplitude/Poincaré extraction together;
 *  - convergence on every shipped variant at 90, 250, 600, 1000 rad/s, both methods, from the equilibrium:
 *    tolerance 1e-8 → 1e-9 changes the kept Poincaré points by < 1e-6 (clearance units) wherever the motion
 *    is periodic; RHS evaluations per revolution are printed;
 *  - amplitudes from the extremes of the dense polynomial (default) against a brute-force sampling of the
 *    same dense output at 65 536 points per revolution (amp_sampled), every variant, both methods, 3 speeds:
 *    1e-5 relative (and the polynomial bound is never below the samples' by more than rounding);
 *  - the settled-attractor end of the transient: on a quasi-periodic speed it fires after at least 2W
 *    revolutions and the amplitudes stay within 1e-3 C of the full transient's; a tolerance no window
 *    can meet keeps the whole transient; a period-1 speed ends early too, with the same orbit;
 *  - contact is an outcome, and option checks;
 *  - the oil whip of paper-geometry (traditional, 720 rad/s, from a coast-down's whip state: journals at
 *    0.97 c, a film eigenvalue of −2.9e6 1/s): the default run (stiffness detection switching to the
 *    Rosenbrock method) against Dormand–Prince at tolerance 1e-10 — amplitudes and Poincaré points within
 *    1e-6 C, the period-2 orbit, and under half the explicit run's work at the same tolerance; its period-2
 *    early end of the transient (two revolutions integrated and repeated) against the integrated kept window;
 *  - work that always ends: a stiff input (1e-6 m bearing clearance) is the outcome "stiff" in its first
 *    revolution with the step reached recorded; a raised stop flag ends a run with RBS_EINTR. */
#include <complex.h>
#include <glob.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "testutil.h"
#include "sim_util.h"

#include "rbs/integrator.h"
#include "rbs/periodic.h"
#include "rbs/rotor.h"
#include "rbs/sim.h"
#include "rbs/variant.h"

static glob_t variants;
static int setup_variants(void **st)
{
    (void)st;
    return test_glob_variants(&variants);
}
static int teardown_variants(void **st)
{
    (void)st;
    globfree(&variants);
    return 0;
}

/* ---------------- linear Jeffcott limit ---------------- */
static void jeffcott_model(rbs_model *m)
{
    rbs_model_default(m);
    m->rotor = (rbs_rotor_params){.m1 = 23.71, .m2 = 7.13, .m3 = 8.39, .k1 = 0.4137e6, .k2 = 0.5319e6, .d1 = 53.7,
                                  .d2 = 1371.0, .d3 = 1189.0, .e1 = 2.385e-5, .g = 0.0};
    /* an oil film of ~1e-13 N: negligible against shaft forces of ~10 N */
    m->bearing = (rbs_bearing_params){.radius = 0.025, .length = 0.020, .clearance = 1.0e-2, .viscosity = 1e-9};
    m->seal.length = 7.31e-3;
    m->seal.n1 = 0.0; /* constant K, D */
    m->seal.n2 = 0.0;
    m->trad = (rbs_seal_trad){.v_z = 4.137, .z = 0.0834, .tau0 = 0.4127, .b = 0.0}; /* constant τ */
}

/* closed-form steady state: complex amplitudes Z1, Z2, Z3 of z = X + iY = Z e^{iΩt} */
static void jeffcott_exact(const rbs_model *m, double W, double complex Z[3])
{
    rbs_seal_coeffs c;
    assert_int_equal(rbs_model_coeffs(m, RBS_METHOD_TRAD, W, 0.0, &c, NULL, NULL, NULL, NULL), RBS_OK);
    const rbs_rotor_params *p = &m->rotor;
    const double K = c.K, D = c.D, Mf = c.Mf, tau = c.tau, m1 = p->m1 + Mf;
    /* m1 z̈ + (d1 + D − 2iMfΩτ) ż + (K − MfΩ²τ² − iΩDτ + k1 + k2) z − k1 z2 − k2 z3 = M1 E1 Ω² e^{iΩt} */
    const double complex A11 = -m1 * W * W + I * W * (p->d1 + D) + 2.0 * Mf * W * W * tau + K - Mf * W * W * tau * tau -
                               I * W * D * tau + p->k1 + p->k2;
    const double complex A22 = -p->m2 * W * W + I * W * p->d2 + p->k1;
    const double complex A33 = -p->m3 * W * W + I * W * p->d3 + p->k2;
    Z[0] = p->m1 * p->e1 * W * W / (A11 - p->k1 * p->k1 / A22 - p->k2 * p->k2 / A33);
    Z[1] = p->k1 * Z[0] / A22;
    Z[2] = p->k2 * Z[0] / A33;
}

static void exact_state(const double complex Z[3], double W, double t, double *y)
{
    const double complex e = cexp(I * W * t);
    for (int j = 0; j < 3; j++) {
        const double complex z = Z[j] * e, v = I * W * z;
        y[2 * j] = creal(z);
        y[2 * j + 1] = cimag(z);
        y[6 + 2 * j] = creal(v);
        y[7 + 2 * j] = cimag(v);
    }
}

static void test_jeffcott(void **st)
{
    (void)st;
    rbs_model m;
    jeffcott_model(&m);
    rbs_rotor *r = NULL;
    rbs_integrator *it = NULL;
    rbs_sim_result *res = NULL;
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.revolutions = 120;
    o.transient = 80;
    o.early_exit = 0;
    o.tolerance = 1e-9;
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, NULL), RBS_OK);
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, NULL), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&res, &o, NULL), RBS_OK);
    const double speeds[] = {173.9, 241.3, 317.3, 613.7};
    for (int k = 0; k < 4; k++) {
        const double W = speeds[k], C = m.seal.clearance, c = m.bearing.clearance;
        assert_int_equal(rbs_rotor_set_speed(r, W, 1, NULL), RBS_OK);
        double complex Z[3];
        jeffcott_exact(&m, W, Z);
        for (int start = 0; start < 2; start++) {
            double y0[RBS_NSTATE] = {0};
            if (start == 0)
                exact_state(Z, W, 0.0, y0); /* on the periodic orbit */
            /* else: from rest at the centre, the transient must die out */
            rbs_error err;
            rbs_error_clear(&err);
            if (start == 1)
                o.revolutions = 400, o.transient = 360;
            if (rbs_sim_run(r, it, &o, y0, res, &err) != RBS_OK)
                fail_msg("jeffcott %g: %s", W, err.msg);
            assert_int_equal(res->outcome, RBS_OUTCOME_OK);
            const double want[4] = {cabs(Z[0]) / C, cabs(Z[0]) / C, cabs(Z[1]) / c, cabs(Z[1]) / c};
            double worst_a = 0, worst_p = 0;
            for (int q = 0; q < 4; q++)
                worst_a = fmax(worst_a, fabs(res->amplitude[q] - want[q]) / want[q]);
            assert_true(res->n_poincare == o.revolutions - o.transient);
            const double Pw[4] = {creal(Z[0]) / C, cimag(Z[0]) / C, creal(Z[1]) / c, cimag(Z[1]) / c};
            for (size_t i = 0; i < res->n_poincare; i++)
                for (int q = 0; q < 4; q++)
                    worst_p = fmax(worst_p, fabs(res->poincare[RBS_NPC * i + (size_t)q] - Pw[q]) / want[q]);
            printf("sim: Jeffcott limit %g rad/s (%s): |Z1|/C %.6g, |Z2|/c %.4g; amplitude rel err %.2g, Poincare rel "
                   "err %.2g\n", W, start ? "from rest" : "on the orbit", want[0], want[2], worst_a, worst_p);
            if (!(worst_a < 1e-6) || !(worst_p < 1e-6))
                fail_msg("Jeffcott %g rad/s: amplitudes (%.9g %.9g %.9g %.9g) vs closed form (%.9g %.9g %.9g %.9g), "
                         "Poincare rel error %.3g", W, res->amplitude[0], res->amplitude[1], res->amplitude[2],
                         res->amplitude[3], want[0], want[1], want[2], want[3], worst_p);
            /* mean of the orbit is the centre (no gravity) */
            assert_true(fabs(res->mean[0]) < 1e-6 * want[0] + 1e-12 && fabs(res->mean[1]) < 1e-6 * want[0] + 1e-12);
            if (start == 1)
                o.revolutions = 120, o.transient = 80;
        }
    }
    rbs_sim_result_free(res);
    rbs_integrator_free(it);
    rbs_rotor_free(r);
}

/* ---------------- convergence on the shipped variants ---------------- */
/* smallest n <= 8 with |P[k+n] − P[k]| small over the last points; returns the spread for that n */
static int period_of(const rbs_sim_result *r, double *spread)
{
    int best_n = 0;
    double best = INFINITY;
    /* the smallest n whose return spread is < 1e-5 (a period-1 orbit still settling has a smaller spread
     * at some n > 1 by chance; it is still period 1) */
    const size_t np = r->n_poincare;
    for (int n = 1; n <= 8; n++) {
        if ((size_t)n + 1 >= np)
            break;
        double s = 0;
        for (size_t k = (np > 60 ? np - 60 : 0); k + (size_t)n < np; k++)
            for (int q = 0; q < 4; q++)
                s = fmax(s, fabs(r->poincare[RBS_NPC * (k + (size_t)n) + (size_t)q] - r->poincare[RBS_NPC * k + (size_t)q]));
        if (s < best) {
            best = s;
            best_n = n;
        }
        if (s < 1e-5)
            break;
    }
    *spread = best;
    return best_n;
}

static void test_convergence(void **st)
{
    (void)st;
    const double speeds[] = {90, 250, 600, 1000};
    int checked = 0;
    for (size_t v = 0; v < variants.gl_pathc; v++) {
        rbs_variant var;
        rbs_error err;
        rbs_error_clear(&err);
        if (rbs_variant_load(&var, variants.gl_pathv[v], &err) != RBS_OK)
            fail_msg("%s: %s", variants.gl_pathv[v], err.msg);
        rbs_sim_opts o;
        rbs_sim_opts_default(&o);
        o.revolutions = 300;
        o.transient = 200;
        rbs_integrator *it = NULL;
        rbs_sim_result *a = NULL, *b = NULL;
        assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, NULL), RBS_OK);
        assert_int_equal(rbs_sim_result_new(&a, &o, NULL), RBS_OK);
        assert_int_equal(rbs_sim_result_new(&b, &o, NULL), RBS_OK);
        for (int method = 0; method < 2; method++) {
            rbs_rotor *r = NULL;
            assert_int_equal(rbs_rotor_new(&r, &var.model, method, NULL), RBS_OK);
            for (int k = 0; k < 4; k++) {
                double y0[RBS_NSTATE];
                sim_rotor_at(r, speeds[k], y0);
                o.tolerance = 1e-8;
                if (rbs_sim_run(r, it, &o, y0, a, &err) != RBS_OK)
                    fail_msg("%s %s %g: %s", var.name, rbs_method_name(method), speeds[k], err.msg);
                o.tolerance = 1e-9;
                if (rbs_sim_run(r, it, &o, y0, b, &err) != RBS_OK)
                    fail_msg("%s %s %g: %s", var.name, rbs_method_name(method), speeds[k], err.msg);
                const double rev_a = (double)(a->transient_used + a->kept_revs);
                const double rev_b = (double)(b->transient_used + b->kept_revs);
                if (a->outcome != RBS_OUTCOME_OK || b->outcome != RBS_OUTCOME_OK) {
                    printf("sim: %-18s %-11s %5.0f rad/s: outcome %d / %d (not ok): skipped\n", var.name,
                           rbs_method_name(method), speeds[k], a->outcome, b->outcome);
                    continue;
                }
                double sa, sb;
                const int na = period_of(a, &sa), nb = period_of(b, &sb);
                const int periodic = sa < 1e-5 && sb < 1e-5 && na == nb;
                double d = 0;
                if (periodic) {
                    /* align the windows (early exit may end the transients at different revolutions);
                     * compare the last points, phase-matched modulo the period */
                    const size_t m = a->n_poincare < b->n_poincare ? a->n_poincare : b->n_poincare;
                    const unsigned ta = a->transient_used, tb = b->transient_used;
                    for (size_t i = 0; i < m; i++) {
                        /* absolute revolution of point i of b; the point of a at the same revolution modulo n */
                        const long rb = (long)(tb + b->n_poincare - m + i);
                        long ia = rb - (long)ta;
                        while (ia >= (long)a->n_poincare)
                            ia -= na;
                        while (ia < 0)
                            ia += na;
                        for (int q = 0; q < 4; q++)
                            d = fmax(d, fabs(a->poincare[RBS_NPC * (size_t)ia + (size_t)q] -
                                             b->poincare[RBS_NPC * (b->n_poincare - m + i) + (size_t)q]));
                    }
                }
                printf("sim: %-18s %-11s %5.0f rad/s: RHS/rev %6.0f (tol 1e-8) %6.0f (tol 1e-9); transient %u/%u; "
                       "period %d spread %.2g; ", var.name, rbs_method_name(method), speeds[k],
                       (double)a->stats.nfev / rev_a, (double)b->stats.nfev / rev_b, a->transient_used,
                       b->transient_used, na, fmax(sa, sb));
                if (periodic)
                    printf("max Poincare change %.2g\n", d);
                else
                    printf("not periodic: skipped\n");
                if (periodic) {
                    checked++;
                    if (!(d < 1e-6))
                        fail_msg("%s %s %g rad/s: tolerance 1e-8 -> 1e-9 moved the Poincare points by %.3g (>= 1e-6)",
                                 var.name, rbs_method_name(method), speeds[k], d);
                }
                /* an early end of the transient must not change the result: rerun the whole transient */
                if (periodic && na == 1 && a->transient_used < o.transient) {
                    o.tolerance = 1e-8;
                    o.early_exit = 0;
                    assert_int_equal(rbs_sim_run(r, it, &o, y0, b, NULL), RBS_OK);
                    o.early_exit = 1;
                    double de = 0;
                    for (size_t i = 0; i < b->n_poincare; i++)
                        for (int q = 0; q < 4; q++)
                            de = fmax(de, fabs(b->poincare[RBS_NPC * i + (size_t)q] - a->poincare[(size_t)q]));
                    for (int q = 0; q < 4; q++)
                        de = fmax(de, fabs(b->amplitude[q] - a->amplitude[q]));
                    printf("sim: %-18s %-11s %5.0f rad/s: early exit after %u revolutions vs the full %u: max "
                           "difference %.2g\n", var.name, rbs_method_name(method), speeds[k], a->transient_used,
                           o.transient, de);
                    if (!(de < 1e-6))
                        fail_msg("%s %s %g rad/s: early exit changed the Poincare points/amplitudes by %.3g", var.name,
                                 rbs_method_name(method), speeds[k], de);
                }
            }
            rbs_rotor_free(r);
        }
        rbs_sim_result_free(a);
        rbs_sim_result_free(b);
        rbs_integrator_free(it);
        rbs_variant_release(&var);
    }
    assert_true(checked >= 12); /* most of the 24 cases are periodic */
}

/* ---------------- amplitude resolution ---------------- */
static void test_amplitude_resolution(void **st)
{
    (void)st;
    const double speeds[] = {157.3, 613.7, 1000};
    for (size_t v = 0; v < variants.gl_pathc; v++) {
        rbs_variant var;
        assert_int_equal(rbs_variant_load(&var, variants.gl_pathv[v], NULL), RBS_OK);
        rbs_sim_opts o1, o2;
        rbs_sim_opts_default(&o1);
        o1.revolutions = 150;
        o1.transient = 120;
        o1.early_exit = 0;
        o2 = o1;
        o2.amp_sampled = 1; /* brute force: 65 536 dense-output points per revolution */
        o2.amp_spr = 65536;
        rbs_integrator *it = NULL;
        rbs_sim_result *a = NULL, *b = NULL;
        assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, NULL), RBS_OK);
        assert_int_equal(rbs_sim_result_new(&a, &o1, NULL), RBS_OK);
        assert_int_equal(rbs_sim_result_new(&b, &o2, NULL), RBS_OK);
        double worst = 0, worst_mean = 0;
        for (int method = 0; method < 2; method++) {
            rbs_rotor *r = NULL;
            assert_int_equal(rbs_rotor_new(&r, &var.model, method, NULL), RBS_OK);
            for (int k = 0; k < 3; k++) {
                double y0[RBS_NSTATE];
                sim_rotor_at(r, speeds[k], y0);
                assert_int_equal(rbs_sim_run(r, it, &o1, y0, a, NULL), RBS_OK);
                assert_int_equal(rbs_sim_run(r, it, &o2, y0, b, NULL), RBS_OK);
                if (a->outcome != RBS_OUTCOME_OK)
                    continue;
                /* the integration is identical (amplitudes only read dense output) */
                assert_int_equal(a->stats.nfev, b->stats.nfev);
                /* and so are the uniform spectra samples */
                assert_int_equal(a->n_spec, b->n_spec);
                assert_memory_equal(a->spec_y1, b->spec_y1, a->n_spec * sizeof(double));
                for (int q = 0; q < 4; q++) {
                    const double e = fabs(a->amplitude[q] - b->amplitude[q]) / b->amplitude[q];
                    worst = fmax(worst, e);
                    if (!(e < 1e-5))
                        fail_msg("%s %s %g rad/s coordinate %d: amplitude %.10g (polynomial extremes) vs %.10g "
                                 "(65536 points/rev)", var.name, rbs_method_name(method), speeds[k], q,
                                 a->amplitude[q], b->amplitude[q]);
                    /* the exact extremes of the interpolant bound any sampling of it (up to the sampled
                     * method's parabolic refinement, which may overshoot by ~1e-11 of the amplitude) */
                    assert_true(a->amplitude[q] >= b->amplitude[q] * (1.0 - 1e-9));
                    const double em = fabs(a->mean[q] - b->mean[q]) / b->amplitude[q];
                    worst_mean = fmax(worst_mean, em);
                    if (!(em < 1e-6))
                        fail_msg("%s %s %g rad/s coordinate %d: mean %.10g (integral) vs %.10g (samples)", var.name,
                                 rbs_method_name(method), speeds[k], q, a->mean[q], b->mean[q]);
                }
                /* the amplitude bounds every Poincaré point's deviation from the mean */
                for (size_t i = 0; i < a->n_poincare; i++)
                    for (int q = 0; q < 4; q++) {
                        const double p = a->poincare[RBS_NPC * i + (size_t)q];
                        assert_true(fabs(p - a->mean[q]) <= 2.0 * a->amplitude[q] * (1 + 1e-9) + 1e-12);
                    }
            }
            rbs_rotor_free(r);
        }
        printf("sim: %s amplitude polynomial extremes vs 65536 points/rev: max rel difference %.2g (mean %.2g)\n",
               var.name, worst, worst_mean);
        rbs_sim_result_free(a);
        rbs_sim_result_free(b);
        rbs_integrator_free(it);
        rbs_variant_release(&var);
    }
}

/* ---------------- settled attractor ---------------- */
static void test_settle(void **st)
{
    (void)st;
    size_t vi = variants.gl_pathc;
    for (size_t v = 0; v < variants.gl_pathc; v++)
        if (strstr(variants.gl_pathv[v], "pump-default.ini"))
            vi = v;
    assert_true(vi < variants.gl_pathc);
    rbs_variant var;
    assert_int_equal(rbs_variant_load(&var, variants.gl_pathv[vi], NULL), RBS_OK);
    rbs_sim_opts o, full, never;
    rbs_sim_opts_default(&o);
    assert_true(o.early_exit && o.settle_revs == 50);
    full = o, full.early_exit = 0;
    never = o, never.settle_tol = 1e-12;
    rbs_integrator *it = NULL;
    rbs_sim_result *a = NULL, *b = NULL;
    rbs_rotor *r = NULL;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, NULL), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&a, &o, NULL), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&b, &o, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_new(&r, &var.model, RBS_METHOD_VP, NULL), RBS_OK);
    /* 1307.3 rad/s: quasi-periodic on pump-default (the period-1 test cannot fire) */
    double y0[RBS_NSTATE];
    assert_int_equal(rbs_rotor_set_speed(r, 1307.3, 1, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(r, y0, NULL, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(r, it, &full, y0, b, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(r, it, &o, y0, a, NULL), RBS_OK);
    assert_int_equal(b->transient_used, 300);
    /* the decision at revolution transient_used + kept_reused >= 2W; the agreeing windows start the kept window */
    assert_true(a->transient_used + a->kept_reused >= 2 * o.settle_revs && a->transient_used < 300);
    assert_true(a->kept_reused == 2 * o.settle_revs || a->kept_reused == 3 * o.settle_revs);
    assert_int_equal(a->revs_run, a->transient_used + 150);
    assert_int_equal(a->kept_revs, 150);
    assert_int_equal(a->n_poincare, 150);
    assert_true(a->stats.nfev < b->stats.nfev);
    double d = 0;
    for (int q = 0; q < 4; q++)
        d = fmax(d, fabs(a->amplitude[q] - b->amplitude[q]));
    printf("sim: settle at 1307.3 rad/s: transient %u of 300, amplitude difference to the full transient %.2g C\n",
           a->transient_used, d);
    assert_true(d < 1e-3);
    /* the kept window of the accelerated run is quasi-periodic too: its Poincaré points spread */
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < a->n_poincare; i++)
        lo = fmin(lo, a->poincare[RBS_NPC * i]), hi = fmax(hi, a->poincare[RBS_NPC * i]);
    assert_true(hi - lo > 0.1);
    /* no window agrees to 1e-12: the whole transient */
    assert_int_equal(rbs_sim_run(r, it, &never, y0, a, NULL), RBS_OK);
    assert_int_equal(a->transient_used, 300);
    assert_int_equal(a->stats.nfev, b->stats.nfev);
    /* 613.7 rad/s: period 1; an early end keeps the orbit (Poincaré points and amplitudes) */
    assert_int_equal(rbs_rotor_set_speed(r, 613.7, 1, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(r, y0, NULL, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(r, it, &full, y0, b, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(r, it, &o, y0, a, NULL), RBS_OK);
    assert_true(a->transient_used < 300);
    assert_int_equal(a->kept_reused, 0);
    assert_int_equal(a->revs_run, a->transient_used + 1); /* one revolution of the orbit, repeated */
    assert_int_equal(a->n_poincare, 150);
    d = 0;
    for (int q = 0; q < 4; q++)
        d = fmax(d, fabs(a->amplitude[q] - b->amplitude[q]) + fabs(a->poincare[q] - b->poincare[q]));
    printf("sim: settle at 613.7 rad/s (period 1): transient %u of 300, difference %.2g C\n", a->transient_used, d);
    assert_true(d < 1e-4);
    rbs_rotor_free(r);
    rbs_sim_result_free(a);
    rbs_sim_result_free(b);
    rbs_integrator_free(it);
    rbs_variant_release(&var);
}

/* The settle tests' rig on pump-default VP at speed: default options in *o, a second result *b, and the
 * default run from the equilibrium done into the rig's own result, which is returned. */
static rbs_sim_result *settle_rig(sim_rig *g, rbs_sim_result **b, rbs_variant *var, rbs_sim_opts *o, double speed)
{
    rbs_sim_opts_default(o);
    sim_pair_open(g, b, var, RBS_METHOD_VP, o, speed);
    assert_int_equal(rbs_sim_run(g->r, g->it, o, g->y0, g->res, NULL), RBS_OK);
    return g->res;
}

/* The long settle windows: a settled torus whose 50-revolution envelopes differ by more than settle_tol only
 * through the sampling of its second phase ends on the 100-revolution windows (settle_window 2W) after 4W
 * revolutions, with the last 150 of them as the kept window; that run is the full-transient run whose
 * transient is transient_used (Poincaré points bit for bit), and its amplitudes are within
 * 1e-3 C of the full 300-revolution transient's. A tolerance no window can meet runs the whole transient. */
static void test_settle_long_windows(void **st)
{
    (void)st;
    rbs_variant var;
    rbs_sim_opts o, ex, never;
    sim_rig g;
    rbs_sim_result *b;
    rbs_sim_result *a = settle_rig(&g, &b, &var, &o, 888.6);
    assert_int_equal(a->settle_window, 2 * o.settle_revs);
    assert_int_equal(a->kept_reused, 150);
    assert_true(a->transient_used + a->kept_reused >= 4 * o.settle_revs && a->transient_used < 300);
    assert_int_equal(a->revs_run, a->transient_used + 150);
    /* the reference runs one revolution longer: a run that ends exactly at t_k takes its last Poincaré point
     * from a step clipped there, the early-ended run from the dense output of the step across it */
    ex = o, ex.early_exit = 0, ex.transient = a->transient_used, ex.revolutions = a->transient_used + 151;
    assert_int_equal(rbs_sim_run(g.r, g.it, &ex, g.y0, b, NULL), RBS_OK);
    assert_int_equal(b->n_poincare, a->n_poincare + 1);
    assert_memory_equal(b->poincare, a->poincare, a->n_poincare * RBS_NPC * sizeof(double));
    ex = o, ex.early_exit = 0;
    assert_int_equal(rbs_sim_run(g.r, g.it, &ex, g.y0, b, NULL), RBS_OK);
    double d = 0.0;
    for (int q = 0; q < 4; q++)
        d = fmax(d, fabs(a->amplitude[q] - b->amplitude[q]));
    print_message("sim: long windows at 888.6 rad/s: transient %u of 300, %u revolutions run, amplitude difference "
                  "to the full transient %.2g C\n", a->transient_used, a->revs_run, d);
    assert_true(d < 1e-3);
    assert_true(a->stats.nfev < b->stats.nfev);
    never = o, never.settle_tol = 1e-12;
    assert_int_equal(rbs_sim_run(g.r, g.it, &never, g.y0, a, NULL), RBS_OK);
    assert_int_equal(a->settle_window, 0);
    assert_int_equal(a->transient_used, 300);
    sim_pair_close(&g, b, &var);
}

/* The reference attractor (the coast-down's test, rbs_sim_opts.ref_poincare): a run started on the
 * attractor of a settled run at the same speed ends after 2W revolutions when its last W agree with that
 * run's kept window (settle_ref 1, settle_window W, the window is the kept window, and it is the run without
 * early end whose transient is transient_used, bit for bit); a reference of another size (its amplitudes 2 %
 * larger) or of another speed's attractor is not matched, and the whole transient runs (the W-window test
 * is switched off here by a tolerance no window meets, so that only the reference can end it). */
static void test_settle_reference(void **st)
{
    (void)st;
    rbs_variant var;
    rbs_sim_opts o, c, ex;
    sim_rig g;
    rbs_sim_result *a;
    const rbs_sim_result *ref = settle_rig(&g, &a, &var, &o, 1307.3);
    assert_true(ref->transient_used < 300 && ref->n_poincare == 150);
    double y1[RBS_NSTATE];
    memcpy(y1, ref->final_state, sizeof y1);
    c = o;
    c.revolutions = c.transient + 50; /* a coast-down speed's kept window */
    c.settle_tol = 1e-12;
    c.ref_poincare = ref->poincare;
    c.ref_n = ref->n_poincare;
    memcpy(c.ref_amp, ref->amplitude, sizeof c.ref_amp);
    rbs_sim_result *b = NULL;
    assert_int_equal(rbs_sim_result_new(&b, &o, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &c, y1, a, NULL), RBS_OK);
    assert_int_equal(a->settle_ref, 1);
    assert_int_equal(a->settle_window, o.settle_revs);
    assert_int_equal(a->transient_used, o.settle_revs);
    assert_int_equal(a->kept_reused, 50);
    assert_int_equal(a->revs_run, 2 * o.settle_revs);
    ex = c, ex.early_exit = 0, ex.transient = a->transient_used, ex.revolutions = a->transient_used + 51;
    ex.ref_poincare = NULL;
    assert_int_equal(rbs_sim_run(g.r, g.it, &ex, y1, b, NULL), RBS_OK);
    assert_int_equal(b->n_poincare, a->n_poincare + 1);
    assert_memory_equal(b->poincare, a->poincare, a->n_poincare * RBS_NPC * sizeof(double));
    double d = 0.0;
    for (int q = 0; q < 4; q++)
        d = fmax(d, fabs(a->amplitude[q] - ref->amplitude[q]) / ref->amplitude[q]);
    print_message("sim: reference attractor at 1307.3 rad/s: ended after %u revolutions, amplitudes within %.2g "
                  "of the reference's\n", a->revs_run, d);
    assert_true(d <= RBS_SIM_REF_AMP_REL);
    /* a reference 2 % larger: not this attractor */
    for (int q = 0; q < 4; q++)
        c.ref_amp[q] = 1.02 * ref->amplitude[q];
    assert_int_equal(rbs_sim_run(g.r, g.it, &c, y1, a, NULL), RBS_OK);
    assert_int_equal(a->settle_ref, 0);
    assert_int_equal(a->transient_used, 300);
    /* the attractor of another speed (1104.9 rad/s) as the reference */
    rbs_sim_result *other = NULL;
    assert_int_equal(rbs_sim_result_new(&other, &o, NULL), RBS_OK);
    double y2[RBS_NSTATE];
    assert_int_equal(rbs_rotor_set_speed(g.r, 1104.9, 1, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(g.r, y2, NULL, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &o, y2, other, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(g.r, 1307.3, 1, NULL), RBS_OK);
    c.ref_poincare = other->poincare;
    c.ref_n = other->n_poincare;
    memcpy(c.ref_amp, other->amplitude, sizeof c.ref_amp);
    assert_int_equal(rbs_sim_run(g.r, g.it, &c, y1, a, NULL), RBS_OK);
    assert_int_equal(a->settle_ref, 0);
    assert_int_equal(a->transient_used, 300);
    rbs_sim_result_free(other);
    rbs_sim_result_free(b);
    sim_pair_close(&g, a, &var);
}

/* The reused settle windows: a run whose kept window starts with the agreeing windows is the run without
 * early end whose transient is exactly transient_used revolutions (the stepping does not depend on where the
 * kept window starts): the same Poincaré points and extremes bit for bit, means and spectrum samples (taken
 * at the same phases, times computed differently) to rounding. Without reuse the decision revolution is
 * the same and the kept window follows it. */
static void test_settle_reuse_exact(void **st)
{
    (void)st;
    rbs_variant var;
    rbs_sim_opts o, ex, noreuse;
    sim_rig g;
    rbs_sim_result *b;
    rbs_sim_result *a = settle_rig(&g, &b, &var, &o, 1307.3);
    assert_true(a->kept_reused >= 2 * o.settle_revs);
    ex = o, ex.early_exit = 0, ex.transient = a->transient_used, ex.revolutions = a->transient_used + 150;
    if (ex.transient == 0) /* the kept window is the whole run: one revolution more of both (same stepping) */
        ex.revolutions = 151, ex.transient = 1, a->transient_used = 0;
    if (a->transient_used > 0) {
        assert_int_equal(rbs_sim_run(g.r, g.it, &ex, g.y0, b, NULL), RBS_OK);
        assert_int_equal(b->n_poincare, a->n_poincare);
        assert_memory_equal(b->poincare, a->poincare, a->n_poincare * RBS_NPC * sizeof(double));
        assert_memory_equal(b->amplitude, a->amplitude, sizeof a->amplitude);
        assert_int_equal(b->n_spec, a->n_spec);
        double ds = 0.0, dm = 0.0;
        for (size_t i = 0; i < a->n_spec; i++)
            ds = fmax(ds, fmax(fabs(a->spec_y1[i] - b->spec_y1[i]), fabs(a->spec_y2[i] - b->spec_y2[i])));
        for (int q = 0; q < 4; q++)
            dm = fmax(dm, fabs(a->mean[q] - b->mean[q]));
        print_message("sim: reuse at 1307.3 rad/s: %u revolutions reused, transient %u; spectrum samples %.2g, "
                      "means %.2g from the run with that transient\n", a->kept_reused, a->transient_used, ds, dm);
        assert_true(ds < 1e-9 && dm < 1e-12);
        assert_int_equal(b->stats.nfev, a->stats.nfev);
    }
    noreuse = o, noreuse.settle_reuse = 0;
    assert_int_equal(rbs_sim_run(g.r, g.it, &noreuse, g.y0, b, NULL), RBS_OK);
    assert_int_equal(b->kept_reused, 0);
    assert_int_equal(b->transient_used, a->transient_used + a->kept_reused);
    assert_true(b->stats.nfev > a->stats.nfev);
    sim_pair_close(&g, b, &var);
}

/* A period-1 kept window of one integrated revolution repeated, against all 150 integrated (p1_repeat 0):
 * Poincaré points, amplitudes, means, spectrum and history samples within 1e-8 C. */
static void test_p1_repeat(void **st)
{
    (void)st;
    rbs_variant var;
    rbs_sim_opts o, full;
    rbs_sim_opts_default(&o);
    o.history_spr = 32, o.history_revs = 40;
    full = o, full.p1_repeat = 0;
    sim_rig g;
    rbs_sim_result *b;
    sim_pair_open(&g, &b, &var, RBS_METHOD_TRAD, &o, 483.1);
    rbs_sim_result *a = g.res;
    assert_int_equal(rbs_sim_run(g.r, g.it, &o, g.y0, a, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &full, g.y0, b, NULL), RBS_OK);
    assert_int_equal(a->transient_used, b->transient_used);
    assert_true(a->transient_used < o.transient);
    assert_int_equal(a->revs_run, a->transient_used + 1);
    assert_int_equal(b->revs_run, b->transient_used + 150);
    assert_int_equal(a->n_poincare, b->n_poincare);
    assert_int_equal(a->n_spec, b->n_spec);
    assert_int_equal(a->n_hist, b->n_hist);
    assert_int_equal(a->n_hist, 40 * 32);
    double d = 0.0;
    for (size_t i = 0; i < a->n_poincare * RBS_NPC; i++)
        d = fmax(d, fabs(a->poincare[i] - b->poincare[i]) / (i % RBS_NPC < 4 ? 1.0 : 100.0));
    for (size_t i = 0; i < a->n_spec; i++)
        d = fmax(d, fmax(fabs(a->spec_y1[i] - b->spec_y1[i]), fabs(a->spec_y2[i] - b->spec_y2[i])));
    for (size_t i = 0; i < a->n_hist * RBS_NPC; i++)
        if (i % RBS_NPC < 4)
            d = fmax(d, fabs(a->hist[i] - b->hist[i]));
    for (int q = 0; q < 4; q++)
        d = fmax(d, fmax(fabs(a->amplitude[q] - b->amplitude[q]), fabs(a->mean[q] - b->mean[q])));
    print_message("sim: period-1 at 483.1 rad/s: one kept revolution repeated vs 150 integrated: %.2g C; RHS %lu vs %lu\n",
                  d, a->stats.nfev, b->stats.nfev);
    assert_true(d < 1e-8);
    assert_true(a->stats.nfev * 3 < b->stats.nfev);
    sim_pair_close(&g, b, &var);
}

/* Shooting: just below the loss of synchronous stability (pump-default VP, max |mu| -> 1 at 746 rad/s) a
 * transient from the orbit of a lower speed decays slowly; the shooting solution ends it: the kept
 * window is the stable orbit (rbs_periodic_solve at that speed: within 1e-8 C), and the full transient
 * agrees within 1e-3 C. Above the loss (the orbit is unstable) no shooting solution is accepted. */
static void test_shooting(void **st)
{
    (void)st;
    rbs_variant var;
    rbs_rotor *sr = NULL;
    rbs_periodic *p = NULL;
    rbs_sim_opts o, full;
    rbs_sim_opts_default(&o);
    sim_rig g;
    rbs_sim_result *b;
    sim_pair_open(&g, &b, &var, RBS_METHOD_VP, &o, 703.9);
    assert_int_equal(rbs_rotor_new(&sr, &var.model, RBS_METHOD_VP, NULL), RBS_OK);
    assert_int_equal(rbs_periodic_new_rotor(&p, sr, 1, NULL), RBS_OK);
    o.shoot = p;
    full = o, full.early_exit = 0;
    rbs_periodic_opts po;
    rbs_periodic_opts_default(&po);
    rbs_periodic_orbit lo, at;
    assert_int_equal(rbs_periodic_set_param(p, 683.9, NULL), RBS_OK);
    assert_int_equal(rbs_periodic_solve(p, &po, g.y0, &lo, NULL), RBS_OK);
    rbs_sim_result *a = g.res;
    assert_int_equal(rbs_sim_run(g.r, g.it, &o, lo.x0, a, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &full, lo.x0, b, NULL), RBS_OK);
    assert_int_equal(a->shot, 1);
    assert_true(a->shoot_nfev > 0 && a->transient_used >= o.shoot_after && a->transient_used < 300);
    assert_int_equal(a->revs_run, a->transient_used + 1);
    assert_int_equal(rbs_periodic_solve(p, &po, lo.x0, &at, NULL), RBS_OK); /* param is 703.9 now */
    assert_true(rbs_periodic_param(p) == 703.9 && at.max_abs < 1.0);
    double sc[RBS_NSTATE], d = 0.0, dfull = 0.0;
    rbs_rotor_scales(g.r, sc);
    for (int q = 0; q < 4; q++) {
        d = fmax(d, fabs(a->poincare[q] - at.x0[q] / sc[q]));
        dfull = fmax(dfull, fabs(a->amplitude[q] - b->amplitude[q]));
    }
    print_message("sim: shooting at 703.9 rad/s: transient %u (full 300), max |mu| %.6f, kept point %.2g C from the "
                  "orbit, amplitudes %.2g C from the full transient; RHS %lu + %lu augmented vs %lu\n",
                  a->transient_used, at.max_abs, d, dfull, a->stats.nfev, a->shoot_nfev, b->stats.nfev);
    assert_true(d < 1e-8 && dfull < 1e-3);
    /* above the loss: started from the stable orbit below, no accepted shooting solution */
    assert_int_equal(rbs_rotor_set_speed(g.r, 771.3, 1, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &o, at.x0, a, NULL), RBS_OK);
    assert_int_equal(a->shot, 0);
    /* shooting needs a transient of at least 20 revolutions before it */
    o.shoot_after = 19;
    assert_int_equal(rbs_sim_opts_check(&o, NULL), RBS_EINVAL);
    rbs_periodic_free(p);
    rbs_rotor_free(sr);
    sim_pair_close(&g, b, &var);
}

/* ---------------- contact and options ---------------- */
static void test_contact_outcome(void **st)
{
    (void)st;
    rbs_variant var;
    assert_int_equal(rbs_variant_load(&var, variants.gl_pathv[0], NULL), RBS_OK);
    /* a huge unbalance with the paper's literal exponents n1 = −3, n2 = −2 (seal stiffness falling with ε)
     * throws the disk into the seal wall (with n1 > 0 the (1−ε²)^−n1 stiffness keeps it off) */
    var.model.rotor.e1 = 2.385e-3;
    var.model.seal.n1 = -3;
    var.model.seal.n2 = -2;
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.revolutions = 50;
    o.transient = 20;
    sim_rig g;
    sim_rig_open(&g, &var.model, RBS_METHOD_TRAD, &o, 613.7);
    rbs_rotor *r = g.r;
    rbs_integrator *it = g.it;
    rbs_sim_result *res = g.res;
    double *y0 = g.y0;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_run(r, it, &o, y0, res, &err), RBS_OK);
    if (res->outcome != RBS_OUTCOME_CONTACT)
        fail_msg("huge unbalance: outcome %d at revolution %u (amplitudes %g %g %g %g), expected contact (%d)",
                 res->outcome, res->outcome_rev, res->amplitude[0], res->amplitude[1], res->amplitude[2],
                 res->amplitude[3], RBS_OUTCOME_CONTACT);
    assert_true(res->outcome_rev >= 1 && res->outcome_rev <= 50);
    /* the final state is inside (the RHS refuses stages outside) */
    const double C = var.model.seal.clearance, c = var.model.bearing.clearance;
    assert_true(hypot(res->final_state[0], res->final_state[1]) <= C);
    assert_true(hypot(res->final_state[2], res->final_state[3]) <= c && hypot(res->final_state[4], res->final_state[5]) <= c);
    /* starting in contact */
    y0[2] = 1.2 * c;
    assert_int_equal(rbs_sim_run(r, it, &o, y0, res, &err), RBS_OK);
    assert_int_equal(res->outcome, RBS_OUTCOME_CONTACT);
    assert_int_equal(res->outcome_rev, 1);
    sim_rig_close(&g);
    rbs_variant_release(&var);
}

static void test_options(void **st)
{
    (void)st;
    rbs_sim_opts o;
    rbs_error err;
    rbs_sim_opts_default(&o);
    assert_int_equal(rbs_sim_opts_check(&o, NULL), RBS_OK);
    assert_true(o.revolutions == 450 && o.transient == 300 && o.tolerance == 1e-8 && o.amp_spr >= 1024);
    rbs_sim_opts b = o;
    b.transient = b.revolutions;
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_opts_check(&b, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "transient"));
    b = o, b.tolerance = 0;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.tolerance = 2.385e-3;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.tolerance = NAN;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.spectrum_spr = 16;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.spectrum_spr = 96; /* does not divide 1024 */
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.revolutions = 1, b.transient = 0;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.settle_revs = RBS_SIM_SETTLE_MAX + 1;
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_opts_check(&b, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "settle window"));
    b = o, b.settle_tol = 0;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.settle_tol = NAN;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.settle_ks = 1.5;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.settle_ks = 0;
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_EINVAL);
    b = o, b.settle_revs = 0; /* only the period-1 test */
    assert_int_equal(rbs_sim_opts_check(&b, NULL), RBS_OK);
    rbs_sim_result *res = NULL;
    b = o, b.transient = 500;
    assert_int_equal(rbs_sim_result_new(&res, &b, NULL), RBS_EINVAL);
    assert_null(res);
}

/* ---------------- work that always ends ---------------- */
/* A 1e-6 m bearing clearance (80x below pump-default's) makes the film so stiff that the explicit step
 * falls to ~1e-9 s: one revolution at 613.7 rad/s would need ~1e7 RHS evaluations. With the default cap
 * the run ends in its first revolution as "stiff", with the step size reached recorded. The same variant
 * at the shipped clearance stays far below the cap (normal work is 200-13 000 per revolution). */
static void test_stiff_outcome(void **st)
{
    (void)st;
    rbs_variant var;
    assert_int_equal(rbs_variant_load(&var, variants.gl_pathv[0], NULL), RBS_OK);
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.revolutions = 12;
    o.transient = 6;
    o.stiff = RBS_STIFF_OFF; /* the explicit method's cap; with the default Rosenbrock switch, see below */
    assert_true(o.max_rhs_per_rev == RBS_SIM_MAX_RHS_PER_REV);
    rbs_rotor *r = NULL;
    rbs_integrator *it = NULL;
    rbs_sim_result *res = NULL;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, NULL), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&res, &o, NULL), RBS_OK);
    const double W = 613.7, T = 2.0 * M_PI / W;
    double y0[RBS_NSTATE];
    rbs_error err;
    /* shipped clearance: ok, with work per revolution far below the cap */
    assert_int_equal(rbs_rotor_new(&r, &var.model, RBS_METHOD_TRAD, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(r, W, 1, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(r, y0, NULL, NULL), RBS_OK);
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_run(r, it, &o, y0, res, &err), RBS_OK);
    assert_int_equal(res->outcome, RBS_OUTCOME_OK);
    assert_true(res->step_reached == 0.0);
    const double per_rev = (double)res->stats.nfev / (double)(res->transient_used + res->kept_revs);
    printf("sim: shipped clearance %.0f RHS/rev, cap %.0f\n", per_rev, o.max_rhs_per_rev);
    assert_true(per_rev < 0.1 * o.max_rhs_per_rev);
    rbs_rotor_free(r);
    /* 1e-6 m clearance: stiff in revolution 1 */
    var.model.bearing.clearance = 1.0e-6;
    assert_int_equal(rbs_rotor_new(&r, &var.model, RBS_METHOD_TRAD, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(r, W, 1, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_equilibrium(r, y0, NULL, NULL), RBS_OK);
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_run(r, it, &o, y0, res, &err), RBS_OK);
    if (res->outcome != RBS_OUTCOME_STIFF)
        fail_msg("1e-6 m clearance: outcome %d, expected stiff (%d)", res->outcome, RBS_OUTCOME_STIFF);
    assert_int_equal(res->outcome_rev, 1);
    assert_true(res->rhs_in_rev > o.max_rhs_per_rev && res->rhs_in_rev <= o.max_rhs_per_rev + 7.0);
    assert_true(res->step_reached > 0.0 && res->step_reached < 1e-4 * T);
    /* the work spent is the cap plus at most one step: the run did stop there */
    assert_true((double)res->stats.nfev <= o.max_rhs_per_rev + 13.0);
    printf("sim: 1e-6 m clearance: stiff at revolution %u, step %.3g s = %.3g of a revolution\n", res->outcome_rev,
           res->step_reached, res->step_reached / T);
    /* a larger cap lets the same run go further into the revolution (the cap, not something else, ended it) */
    rbs_sim_opts o2 = o;
    o2.max_rhs_per_rev = 2.0 * o.max_rhs_per_rev;
    assert_int_equal(rbs_sim_run(r, it, &o2, y0, res, &err), RBS_OK);
    assert_int_equal(res->outcome, RBS_OUTCOME_STIFF);
    assert_true(res->rhs_in_rev > o2.max_rhs_per_rev);
    /* a negative cap is an option error */
    o2.max_rhs_per_rev = -2.385;
    assert_int_equal(rbs_sim_opts_check(&o2, NULL), RBS_EINVAL);
    /* with the default stiffness switch the Rosenbrock method integrates the same input: it ends ok, its
     * RHS-equivalent work per revolution far below the cap */
    rbs_sim_opts o3 = o;
    o3.stiff = RBS_STIFF_AUTO;
    assert_int_equal(rbs_sim_run(r, it, &o3, y0, res, &err), RBS_OK);
    const double w3 = rbs_integrator_work(&res->stats) / (double)res->revs_run;
    printf("sim: 1e-6 m clearance with the stiffness switch: outcome %d, %lu Rosenbrock / %lu Radau steps, %.0f "
           "RHS-equivalent per revolution\n", res->outcome, res->stats.nros, res->stats.nrad, w3);
    assert_int_equal(res->outcome, RBS_OUTCOME_OK);
    /* the default's stiff method (RODAS; Radau IIA in a -DRBS_SIM_STIFF_METHOD=1 build) took the steps */
    assert_true((o3.stiff_method == RBS_STIFF_RADAU ? res->stats.nrad : res->stats.nros) > 0 &&
                w3 < 0.1 * o.max_rhs_per_rev);
    rbs_rotor_free(r);
    rbs_sim_result_free(res);
    rbs_integrator_free(it);
    rbs_variant_release(&var);
}

/* The stop flag is read inside the integration: with the cap off, the stiff run would take minutes;
 * a raised flag makes rbs_sim_run return RBS_EINTR before doing any real work. */
static void test_cancel_inside_run(void **st)
{
    (void)st;
    rbs_variant var;
    assert_int_equal(rbs_variant_load(&var, variants.gl_pathv[0], NULL), RBS_OK);
    var.model.bearing.clearance = 1.0e-6;
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.revolutions = 20;
    o.transient = 10;
    o.max_rhs_per_rev = 0.0; /* no cap */
    o.stiff = RBS_STIFF_OFF;  /* the explicit method, whose steps this input makes tiny */
    volatile int flag = 2;
    o.cancel = (volatile const int *)&flag;
    sim_rig g;
    sim_rig_open(&g, &var.model, RBS_METHOD_VP, &o, 241.3);
    rbs_integrator *it = g.it;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_run(g.r, it, &o, g.y0, g.res, &err), RBS_EINTR);
    assert_non_null(strstr(err.msg, "interrupted"));
    assert_true(rbs_integrator_get_stats(it).nfev <= 6u * RBS_INTEG_CANCEL_EVERY + 1u);
    /* flag down: the same options run (a short cap keeps this test quick) */
    flag = 0;
    o.max_rhs_per_rev = 5000.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_sim_run(g.r, it, &o, g.y0, g.res, &err), RBS_OK);
    assert_int_equal(g.res->outcome, RBS_OUTCOME_STIFF);
    sim_rig_close(&g);
    rbs_variant_release(&var);
}

/* A state on the oil whip of paper-geometry, traditional, 720 rad/s: the final state (SI) of that speed in a
 * coast-down from 1500 rad/s after its 350 revolutions (stored as the next speed's start state), on the
 * converged period-2 whip orbit; an input of the tests below. */
static const double WHIP_Y0[RBS_NSTATE] = {
    -0.00013835286235887263, 0.000306671861265414, -3.0055254765628437e-05, 9.201791278712889e-05,
    -3.0055254765628437e-05, 9.201791278712889e-05, -0.07157315072971403, -0.05323721338536678,
    -0.03342102879796995, -0.010912351238738498, -0.03342102879796995, -0.010912351238738498};

static void whip_rig(sim_rig *g, rbs_variant *var, const rbs_sim_opts *o)
{
    assert_int_equal(rbs_variant_load(var, test_variant_file("paper-geometry.ini"), NULL), RBS_OK);
    sim_rig_open(g, &var->model, RBS_METHOD_TRAD, o, 720.0);
}

static double max_amp_diff(const rbs_sim_result *a, const rbs_sim_result *b)
{
    double d = 0.0;
    for (int q = 0; q < 4; q++)
        d = fmax(d, fabs(a->amplitude[q] - b->amplitude[q]));
    return d;
}

/* The stiff whip held to the tight-tolerance answer (see the file comment), with the stiff method meth
 * (RODAS, the default, or Radau IIA: rbs_sim_opts.stiff_method). */
static void stiff_whip_check(int meth)
{
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.stiff_method = meth;
    o.revolutions = 24;
    o.transient = 16;
    o.early_exit = 0;
    sim_rig g;
    rbs_variant var;
    whip_rig(&g, &var, &o);
    rbs_sim_result *ref = NULL, *dp = NULL;
    assert_int_equal(rbs_sim_result_new(&ref, &o, NULL), RBS_OK);
    assert_int_equal(rbs_sim_result_new(&dp, &o, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &o, WHIP_Y0, g.res, NULL), RBS_OK);
    rbs_sim_opts ot = o;
    ot.stiff = RBS_STIFF_OFF;
    assert_int_equal(rbs_sim_run(g.r, g.it, &ot, WHIP_Y0, dp, NULL), RBS_OK); /* today's method, same tolerance */
    ot.tolerance = 1e-10;
    assert_int_equal(rbs_sim_run(g.r, g.it, &ot, WHIP_Y0, ref, NULL), RBS_OK);
    assert_int_equal(g.res->outcome, RBS_OUTCOME_OK);
    assert_int_equal(ref->outcome, RBS_OUTCOME_OK);
    const double da = max_amp_diff(g.res, ref), dd = max_amp_diff(dp, ref);
    double dP = 0.0;
    assert_int_equal(g.res->n_poincare, ref->n_poincare);
    for (size_t i = 0; i < ref->n_poincare; i++)
        for (int q = 0; q < 4; q++)
            dP = fmax(dP, fabs(g.res->poincare[RBS_NPC * i + q] - ref->poincare[RBS_NPC * i + q]));
    const double w = rbs_integrator_work(&g.res->stats), wd = rbs_integrator_work(&dp->stats);
    printf("sim: whip 720 rad/s: %lu %s steps, %lu switches, %.0f RHS-equivalent per revolution (DP5 %.0f, "
           "DP5 at 1e-10 %.0f); against 1e-10: amplitudes %.2e C (DP5 %.2e), Poincare points %.2e C\n",
           meth ? g.res->stats.nrad : g.res->stats.nros, meth ? "Radau" : "Rosenbrock", g.res->stats.nswitch,
           w / o.revolutions, wd / o.revolutions, rbs_integrator_work(&ref->stats) / o.revolutions, da, dd, dP);
    assert_true((meth ? g.res->stats.nrad : g.res->stats.nros) > 0 && g.res->stats.nswitch >= 1);
    assert_true((meth ? g.res->stats.nros : g.res->stats.nrad) == 0);
    assert_true(dp->stats.nros == 0 && dp->stats.nswitch == 0);
    assert_true(da < 1e-6 && dP < 1e-6);
    assert_true(w < 0.5 * wd);
    /* the whip is a period-2 orbit: P_k = P_{k−2}, P_k far from P_{k−1} */
    const double *P = g.res->poincare;
    const size_t n = g.res->n_poincare;
    assert_true(n >= 4);
    double d2 = 0.0, d1 = INFINITY;
    for (size_t i = 2; i < n; i++) {
        double a = 0.0, b = 0.0;
        for (int q = 0; q < 4; q++) {
            a = fmax(a, fabs(P[RBS_NPC * i + q] - P[RBS_NPC * (i - 2) + q]));
            b = fmax(b, fabs(P[RBS_NPC * i + q] - P[RBS_NPC * (i - 1) + q]));
        }
        d2 = fmax(d2, a), d1 = fmin(d1, b);
    }
    printf("sim: whip kept Poincare points: |P_k - P_k-2| <= %.2e C, |P_k - P_k-1| >= %.2e C\n", d2, d1);
    assert_true(d2 < 1e-8 && d1 > 1e-2);
    rbs_sim_result_free(ref);
    rbs_sim_result_free(dp);
    sim_rig_close(&g);
    rbs_variant_release(&var);
}

static void test_stiff_whip(void **st)
{
    (void)st;
    stiff_whip_check(RBS_STIFF_RODAS);
}

/* The same whip with Radau IIA as the stiff method: the same tight-tolerance bounds, less work than DP5. */
static void test_stiff_whip_radau(void **st)
{
    (void)st;
    stiff_whip_check(RBS_STIFF_RADAU);
}

/* The period-2 end of the transient on the whip: it fires (period_repeat 2, few revolutions integrated) and
 * its kept window — two revolutions repeated — equals the integrated kept window after the same transient:
 * amplitudes, Poincaré points, spectrum samples and the history of the last 5 revolutions (an odd count: the
 * repeated history starts at the orbit's second revolution) within 1e-7 C. */
static void test_period_n_end(void **st)
{
    (void)st;
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.revolutions = 60;
    o.transient = 40;
    o.history_spr = 32;
    o.history_revs = 5;
    sim_rig g;
    rbs_variant var;
    whip_rig(&g, &var, &o);
    assert_int_equal(rbs_sim_run(g.r, g.it, &o, WHIP_Y0, g.res, NULL), RBS_OK);
    assert_int_equal(g.res->outcome, RBS_OUTCOME_OK);
    printf("sim: whip from the coast-down state: transient %u, period_repeat %u, settle window %u, run %u\n",
           g.res->transient_used, g.res->period_repeat, g.res->settle_window, g.res->revs_run);
    assert_int_equal(g.res->period_repeat, 2);
    const unsigned tr = g.res->transient_used;
    assert_true(tr < o.transient && g.res->revs_run == tr + 2);
    /* the reference: the same trajectory with the transient fixed at tr and every kept revolution integrated */
    rbs_sim_opts o2 = o;
    o2.early_exit = 0;
    o2.transient = tr;
    o2.revolutions = tr + (o.revolutions - o.transient);
    rbs_sim_result *b = NULL;
    assert_int_equal(rbs_sim_result_new(&b, &o2, NULL), RBS_OK);
    assert_int_equal(rbs_sim_run(g.r, g.it, &o2, WHIP_Y0, b, NULL), RBS_OK);
    assert_int_equal(b->n_poincare, g.res->n_poincare);
    assert_int_equal(b->n_spec, g.res->n_spec);
    assert_int_equal(b->n_hist, g.res->n_hist);
    double dP = 0.0, dS = 0.0, dH = 0.0;
    for (size_t i = 0; i < RBS_NPC * b->n_poincare; i++)
        dP = fmax(dP, fabs(b->poincare[i] - g.res->poincare[i]) * (i % RBS_NPC < 4 ? 1.0 : 0.0));
    for (size_t i = 0; i < b->n_spec; i++)
        dS = fmax(dS, fmax(fabs(b->spec_y1[i] - g.res->spec_y1[i]), fabs(b->spec_y2[i] - g.res->spec_y2[i])));
    for (size_t i = 0; i < b->n_hist; i++)
        for (int q = 0; q < 4; q++)
            dH = fmax(dH, fabs(b->hist[RBS_NPC * i + q] - g.res->hist[RBS_NPC * i + q]));
    const double dA = max_amp_diff(b, g.res);
    printf("sim: whip period-2 end after %u revolutions (%u run instead of %u): amplitude %.2e, Poincare %.2e, "
           "spectrum %.2e, history %.2e C\n", tr, g.res->revs_run, o2.revolutions, dA, dP, dS, dH);
    assert_true(dA < 1e-7 && dP < 1e-7 && dS < 1e-7 && dH < 1e-7);
    /* off: the transient runs on */
    rbs_sim_opts o3 = o;
    o3.period_n = 0;
    o3.settle_revs = 0;
    assert_int_equal(rbs_sim_run(g.r, g.it, &o3, WHIP_Y0, b, NULL), RBS_OK);
    assert_int_equal(b->period_repeat, 0);
    assert_int_equal(b->transient_used, o.transient);
    rbs_sim_result_free(b);
    sim_rig_close(&g);
    rbs_variant_release(&var);
}

TEST_MAIN_SETUP(setup_variants, teardown_variants,
          cmocka_unit_test(test_jeffcott),        cmocka_unit_test(test_convergence),
          cmocka_unit_test(test_amplitude_resolution), cmocka_unit_test(test_settle),
          cmocka_unit_test(test_settle_reuse_exact), cmocka_unit_test(test_settle_long_windows), cmocka_unit_test(test_settle_reference), cmocka_unit_test(test_p1_repeat), cmocka_unit_test(test_shooting),
          cmocka_unit_test(test_contact_outcome),
          cmocka_unit_test(test_options),         cmocka_unit_test(test_stiff_outcome),
          cmocka_unit_test(test_cancel_inside_run), cmocka_unit_test(test_stiff_whip), cmocka_unit_test(test_stiff_whip_radau),
          cmocka_unit_test(test_period_n_end))
