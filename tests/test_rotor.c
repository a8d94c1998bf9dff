/* test_rotor.c — the 12-state model (doc/method.md §3): the RHS against a transcription of doc/method.md §3's equations done
 * here, static equilibrium on every shipped variant (residual recomputed here from the force balance), the
 * Ocvirk attitude/load relation of the journals with a negligible seal, and the VP 1-D table vs direct
 * RBF evaluation; a vertical rotor (g = 0): equilibrium at the centre, the Jacobian there against the
 * small-eccentricity limit of the short-bearing film (derived below), linear in a small load; Capone's
 * closed form at ρ -> 0 against that limit. */
#include <glob.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "testutil.h"
#include "testvariant.h"

#include "rbs/seal_model.h"
#include "rbs/bearing.h"
#include "rbs/model.h"
#include "rbs/rotor.h"
#include "rbs/seal.h"
#include "rbs/stability.h"
#include "rbs/variant.h"

static uint64_t rng_state = 0x6131u;
static double urand(void) { return test_uniform(&rng_state); }
static double urange(double a, double b) { return a + (b - a) * urand(); }

/* ---- the shipped variants: their paths are the group state (testvariant.h) ---- */
static void load_variant(rbs_variant *v, const char *path)
{
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_variant_load(v, path, &err) != RBS_OK)
        fail_msg("cannot load %s: %s", path, err.msg);
}

/* doc/method.md §3 equations written out here: accelerations of the 12-state model. */
static void spec_rhs(const rbs_model *m, int method, double W, double t, const double *y, int unbalance, double *f)
{
    const rbs_rotor_params *p = &m->rotor;
    const double X1 = y[0], Y1 = y[1], X2 = y[2], Y2 = y[3], X3 = y[4], Y3 = y[5];
    const double U1 = y[6], V1 = y[7], U2 = y[8], V2 = y[9], U3 = y[10], V3 = y[11];
    const double eps = hypot(X1, Y1) / m->seal.clearance;
    rbs_seal_coeffs c;
    assert_int_equal(rbs_model_coeffs(m, method, W, eps, &c, NULL, NULL, NULL, NULL), RBS_OK);
    const double K = c.K, D = c.D, Mf = c.Mf, tau = c.tau, m1 = p->m1 + Mf;
    const double ub = unbalance ? p->m1 * p->e1 * W * W : 0.0;
    /* m1 Ẍ1 + (D1+D) Ẋ1 + 2 Mf Ω τ Ẏ1 + (K − Mf Ω² τ²) X1 + Ω D τ Y1 + K1 (X1−X2) + K2 (X1−X3) = M1 E1 Ω² cos Ωt */
    const double ax = ub * cos(W * t) - ((p->d1 + D) * U1 + 2 * Mf * W * tau * V1 + (K - Mf * W * W * tau * tau) * X1 +
                                        W * D * tau * Y1 + p->k1 * (X1 - X2) + p->k2 * (X1 - X3));
    /* m1 Ÿ1 + (D1+D) Ẏ1 − 2 Mf Ω τ Ẋ1 + (K − Mf Ω² τ²) Y1 − Ω D τ X1 + K1 (Y1−Y2) + K2 (Y1−Y3) = M1 E1 Ω² sin Ωt − M1 g */
    const double ay = ub * sin(W * t) - p->m1 * p->g -
                      ((p->d1 + D) * V1 - 2 * Mf * W * tau * U1 + (K - Mf * W * W * tau * tau) * Y1 - W * D * tau * X1 +
                       p->k1 * (Y1 - Y2) + p->k2 * (Y1 - Y3));
    double F2x, F2y, F3x, F3y;
    assert_int_equal(rbs_bearing_force(&m->bearing, W, X2, Y2, U2, V2, &F2x, &F2y), 0);
    assert_int_equal(rbs_bearing_force(&m->bearing, W, X3, Y3, U3, V3, &F3x, &F3y), 0);
    f[0] = U1, f[1] = V1, f[2] = U2, f[3] = V2, f[4] = U3, f[5] = V3;
    f[6] = ax / m1;
    f[7] = ay / m1;
    f[8] = (F2x - p->d2 * U2 - p->k1 * (X2 - X1)) / p->m2;
    f[9] = (F2y - p->m2 * p->g - p->d2 * V2 - p->k1 * (Y2 - Y1)) / p->m2;
    f[10] = (F3x - p->d3 * U3 - p->k2 * (X3 - X1)) / p->m3;
    f[11] = (F3y - p->m3 * p->g - p->d3 * V3 - p->k2 * (Y3 - Y1)) / p->m3;
}

static void random_state(const rbs_model *m, double W, double *y, double emax)
{
    const double C = m->seal.clearance, c = m->bearing.clearance;
    const double s[6] = {C, C, c, c, c, c};
    for (int j = 0; j < 3; j++) {
        const double r = emax * sqrt(urand()), a = urange(-M_PI, M_PI);
        y[2 * j] = r * cos(a) * s[2 * j];
        y[2 * j + 1] = r * sin(a) * s[2 * j];
        y[6 + 2 * j] = urange(-0.3, 0.3) * s[2 * j] * W;
        y[7 + 2 * j] = urange(-0.3, 0.3) * s[2 * j] * W;
    }
}

/* 1. rbs_rotor_rhs equals the equations of doc/method.md §3 (traditional; VP on the direct path). */
static void rhs_vs_spec(rbs_rotor *r, const rbs_variant *var, int method, void *ctx)
{
    (void)ctx;
    const double speeds[] = {91.7, 613.7, 1237.1};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(rbs_rotor_set_speed(r, speeds[k], 0, NULL), RBS_OK);
        for (int q = 0; q < 20; q++) {
            double y[RBS_NSTATE], f[RBS_NSTATE], g[RBS_NSTATE];
            random_state(&var->model, speeds[k], y, 0.85);
            const double t = urange(0, 3.0);
            assert_int_equal(rbs_rotor_rhs(t, y, f, r), 0);
            spec_rhs(&var->model, method, speeds[k], t, y, 1, g);
            for (int i = 0; i < RBS_NSTATE; i++) {
                const double sc = fmax(fabs(g[i]), 1e-6 * speeds[k] * speeds[k] * var->model.bearing.clearance);
                if (!(fabs(f[i] - g[i]) <= 1e-12 * sc))
                    fail_msg("%s %s speed %g: rhs[%d] = %.15g, doc/method.md equations %.15g", var->name,
                             rbs_method_name(method), speeds[k], i, f[i], g[i]);
            }
            /* unbalance off: the forcing term disappears */
            rbs_rotor_set_unbalance(r, 0);
            assert_int_equal(rbs_rotor_rhs(t, y, f, r), 0);
            spec_rhs(&var->model, method, speeds[k], t, y, 0, g);
            assert_true(fabs(f[6] - g[6]) <= 1e-12 * fmax(fabs(g[6]), 1.0));
            rbs_rotor_set_unbalance(r, 1);
        }
    }
    /* contact: journal at ρ >= 1, disk at ε >= 1 */
    double y[RBS_NSTATE] = {0}, f[RBS_NSTATE];
    y[2] = 1.0000001 * var->model.bearing.clearance;
    assert_int_equal(rbs_rotor_rhs(0.0, y, f, r), 1);
    y[2] = 0;
    y[5] = -var->model.bearing.clearance;
    assert_int_equal(rbs_rotor_rhs(0.0, y, f, r), 1);
    y[5] = 0;
    y[0] = 0.6 * var->model.seal.clearance;
    y[1] = -0.8 * var->model.seal.clearance;
    assert_int_equal(rbs_rotor_rhs(0.0, y, f, r), 1);
}

static void test_rhs_vs_spec(void **st) { test_each_rotor(*st, rhs_vs_spec, NULL); }

/* 1b. Journals 2 and 3 in the same state (a symmetric rotor started symmetric: the RHS evaluates the film once,
 * the Jacobian its derivatives once, the tangent Capone's two directions in one pass): the RHS still equals the
 * doc/method.md equations, the analytic Jacobian the central differences of the RHS (whose perturbed states
 * take the two-evaluation path), and J·w (rbs_rotor_jvp) the product with that Jacobian, for tangent parts
 * of the two journals that differ. */
static void symmetric_journals(rbs_rotor *r, const rbs_variant *var, int method, void *ctx)
{
    (void)ctx;
    const double speeds[] = {91.7, 613.7, 1237.1};
    double sc[RBS_NSTATE];
    for (int k = 0; k < 3; k++) {
        assert_int_equal(rbs_rotor_set_speed(r, speeds[k], 0, NULL), RBS_OK);
        rbs_rotor_scales(r, sc);
        for (int q = 0; q < 10; q++) {
            double y[RBS_NSTATE], f[RBS_NSTATE], g[RBS_NSTATE], J[RBS_NSTATE * RBS_NSTATE];
            random_state(&var->model, speeds[k], y, 0.85);
            y[4] = y[2], y[5] = y[3], y[10] = y[8], y[11] = y[9];
            const double t = urange(0, 3.0);
            assert_int_equal(rbs_rotor_rhs(t, y, f, r), 0);
            spec_rhs(&var->model, method, speeds[k], t, y, 1, g);
            for (int i = 0; i < RBS_NSTATE; i++) {
                const double s = fmax(fabs(g[i]), 1e-6 * speeds[k] * speeds[k] * var->model.bearing.clearance);
                if (!(fabs(f[i] - g[i]) <= 1e-12 * s))
                    fail_msg("%s %s speed %g, symmetric journals: rhs[%d] = %.15g, equations %.15g", var->name,
                             rbs_method_name(method), speeds[k], i, f[i], g[i]);
            }
            assert_int_equal(rbs_rotor_jacobian_analytic(t, y, J, r), 0);
            for (int c = 2; c < RBS_NSTATE; c++) {
                double yp[RBS_NSTATE], ym[RBS_NSTATE], fp[RBS_NSTATE], fm[RBS_NSTATE];
                memcpy(yp, y, sizeof y);
                memcpy(ym, y, sizeof y);
                const double h = 1e-6 * sc[c];
                yp[c] += h;
                ym[c] -= h;
                assert_int_equal(rbs_rotor_rhs(t, yp, fp, r), 0);
                assert_int_equal(rbs_rotor_rhs(t, ym, fm, r), 0);
                for (int i = 8; i < RBS_NSTATE; i++) {
                    const double fd = (fp[i] - fm[i]) / (2 * h), an = J[i * RBS_NSTATE + c];
                    double rs = 0.0;
                    for (int j = 0; j < RBS_NSTATE; j++)
                        rs = fmax(rs, fabs(J[i * RBS_NSTATE + j]) * sc[j]);
                    if (!(fabs(fd - an) * sc[c] <= 1e-5 * rs))
                        fail_msg("%s speed %g, symmetric journals: J[%d][%d] = %.10g, differences %.10g", var->name,
                                 speeds[k], i, c, an, fd);
                }
            }
            double w[RBS_NSTATE], Jw[RBS_NSTATE];
            for (int i = 0; i < RBS_NSTATE; i++)
                w[i] = urange(-1.0, 1.0) * sc[i];
            assert_int_equal(rbs_rotor_jvp(t, y, w, Jw, r), 0);
            for (int i = 0; i < RBS_NSTATE; i++) {
                double mw = 0.0, am = 0.0;
                for (int j = 0; j < RBS_NSTATE; j++) {
                    mw += J[i * RBS_NSTATE + j] * w[j];
                    am += fabs(J[i * RBS_NSTATE + j] * w[j]);
                }
                if (!(fabs(Jw[i] - mw) <= 1e-12 * am + 1e-300))
                    fail_msg("%s speed %g, symmetric journals: jvp row %d %.17g, J w %.17g", var->name, speeds[k], i,
                             Jw[i], mw);
            }
        }
    }
}

static void test_symmetric_journals(void **st) { test_each_rotor(*st, symmetric_journals, NULL); }

/* 1c. The Lyapunov tangent's fused call (rbs_rotor_rhs_jvp, issue 24) returns f and J·w bit for bit those of
 * rbs_rotor_rhs and rbs_rotor_jvp: every variant, both methods (VP on the direct path and on its table),
 * unbalance on and off, journals apart and in the same state, and states near and past contact (then the
 * fused call fails exactly when one of the two does). */
static void fused_rhs_jvp(rbs_rotor *r, const rbs_variant *var, int method, void *ctx)
{
    (void)ctx;
    const double speeds[] = {173.3, 742.9, 1391.7};
    double sc[RBS_NSTATE];
    int compared = 0;
    for (int fast = 0; fast < 2; fast++)
        for (int k = 0; k < 3; k++) {
            assert_int_equal(rbs_rotor_set_speed(r, speeds[k], fast, NULL), RBS_OK);
            rbs_rotor_scales(r, sc);
            for (int q = 0; q < 60; q++) {
                double y[RBS_NSTATE], w[RBS_NSTATE], f[RBS_NSTATE], Jw[RBS_NSTATE], f2[RBS_NSTATE], Jw2[RBS_NSTATE];
                random_state(&var->model, speeds[k], y, q % 10 == 9 ? 1.02 : 0.97);
                if (q % 3 == 1) /* a symmetric rotor's journals */
                    y[4] = y[2], y[5] = y[3], y[10] = y[8], y[11] = y[9];
                for (int i = 0; i < RBS_NSTATE; i++)
                    w[i] = urange(-1.0, 1.0) * sc[i];
                rbs_rotor_set_unbalance(r, q % 4 != 3);
                const double t = urange(0, 3.0);
                const int a = rbs_rotor_rhs(t, y, f, r), b = rbs_rotor_jvp(t, y, w, Jw, r);
                const int c = rbs_rotor_rhs_jvp(t, y, w, f2, Jw2, r);
                if ((c != 0) != (a != 0 || b != 0))
                    fail_msg("%s %s speed %g state %d: fused call returns %d, rhs %d, jvp %d", var->name,
                             rbs_method_name(method), speeds[k], q, c, a, b);
                if (c)
                    continue;
                compared++;
                for (int i = 0; i < RBS_NSTATE; i++) {
                    if (memcmp(&f[i], &f2[i], sizeof f[i]) != 0)
                        fail_msg("%s %s speed %g fast %d state %d: fused f[%d] = %.17g, rhs %.17g", var->name,
                                 rbs_method_name(method), speeds[k], fast, q, i, f2[i], f[i]);
                    if (memcmp(&Jw[i], &Jw2[i], sizeof Jw[i]) != 0)
                        fail_msg("%s %s speed %g fast %d state %d: fused Jw[%d] = %.17g, jvp %.17g", var->name,
                                 rbs_method_name(method), speeds[k], fast, q, i, Jw2[i], Jw[i]);
                }
            }
        }
    rbs_rotor_set_unbalance(r, 1);
    assert_true(compared > 200); /* most states are inside the clearances */
}

static void test_fused_rhs_jvp(void **st) { test_each_rotor(*st, fused_rhs_jvp, NULL); }


/* static balance recomputed here: max |force| / total weight */
static double own_residual(const rbs_model *m, int method, double W, const double *q)
{
    const rbs_rotor_params *p = &m->rotor;
    const double eps = hypot(q[0], q[1]) / m->seal.clearance;
    rbs_seal_coeffs c;
    if (rbs_model_coeffs(m, method, W, eps, &c, NULL, NULL, NULL, NULL) != RBS_OK)
        return INFINITY;
    double Fsx, Fsy, F2x, F2y, F3x, F3y;
    rbs_seal_force(&c, W, q[0], q[1], 0, 0, &Fsx, &Fsy);
    if (rbs_bearing_force(&m->bearing, W, q[2], q[3], 0, 0, &F2x, &F2y) ||
        rbs_bearing_force(&m->bearing, W, q[4], q[5], 0, 0, &F3x, &F3y))
        return INFINITY;
    double r[6];
    r[0] = Fsx - p->k1 * (q[0] - q[2]) - p->k2 * (q[0] - q[4]);
    r[1] = Fsy - p->k1 * (q[1] - q[3]) - p->k2 * (q[1] - q[5]) - p->m1 * p->g;
    r[2] = F2x - p->k1 * (q[2] - q[0]);
    r[3] = F2y - p->k1 * (q[3] - q[1]) - p->m2 * p->g;
    r[4] = F3x - p->k2 * (q[4] - q[0]);
    r[5] = F3y - p->k2 * (q[5] - q[1]) - p->m3 * p->g;
    double mx = 0;
    for (int i = 0; i < 6; i++)
        mx = fmax(mx, fabs(r[i]));
    const double wt = (p->m1 + p->m2 + p->m3) * p->g;
    /* a vertical rotor (g = 0) has no weight: measure against the film's force scale instead */
    return mx / (wt > 0.0 ? wt : rbs_bearing_scale(&m->bearing, W));
}

/* 2. Equilibrium on every shipped variant, several speeds, both methods. */
static void equilibrium_at_speeds(rbs_rotor *r, const rbs_variant *var, int method, void *ctx)
{
    (void)ctx;
    double worst = 0, worst_own = 0;
    const double speeds[] = {90, 157.3, 250, 600, 1000, 1500};
    for (int k = 0; k < 6; k++) {
        for (int fast = 0; fast < 2; fast++) {
            rbs_error err;
            rbs_error_clear(&err);
            assert_int_equal(rbs_rotor_set_speed(r, speeds[k], fast, &err), RBS_OK);
            double y[RBS_NSTATE], res = -1;
            if (rbs_rotor_equilibrium(r, y, &res, &err) != RBS_OK)
                fail_msg("%s %s %g rad/s: %s", var->name, rbs_method_name(method), speeds[k], err.msg);
            const double own = own_residual(&var->model, method, speeds[k], y);
            if (!(res < 1e-10) || !(own < 1e-10))
                fail_msg("%s %s %g rad/s fast %d: residual %.3g (recomputed here %.3g) of the weight",
                         var->name, rbs_method_name(method), speeds[k], fast, res, own);
            worst = fmax(worst, res);
            worst_own = fmax(worst_own, own);
            const double C = var->model.seal.clearance, c = var->model.bearing.clearance;
            assert_true(hypot(y[0], y[1]) < C);
            assert_true(hypot(y[2], y[3]) < c && hypot(y[4], y[5]) < c);
            for (int i = 6; i < 12; i++)
                assert_true(y[i] == 0.0);
            /* (the journals need not hang below the centre: at high speed a strong seal's
             * cross-coupled force can carry more than the disk's weight) */
        }
    }
    printf("rotor: %s %s equilibrium residual max %.3g (recomputed here %.3g) of the weight\n", var->name,
           rbs_method_name(method), worst, worst_own);
}

static void test_equilibrium_variants(void **st) { test_each_rotor(*st, equilibrium_at_speeds, NULL); }

/* 3. Short-bearing static solution: with a negligible seal each journal sits at ε, ψ from its load line with
 *    tan ψ = π√(1−ε²)/(4ε) and W/sP = ε/(1−ε²)² √(16ε² + π²(1−ε²)). */
static void test_ocvirk_attitude(void **st)
{
    (void)st;
    rbs_model m;
    rbs_model_default(&m);
    m.rotor = (rbs_rotor_params){.m1 = 27.13, .m2 = 6.31, .m3 = 9.17, .k1 = 0.713e6, .k2 = 0.389e6, .d1 = 51.3,
                                 .d2 = 87.1, .d3 = 113.9, .e1 = 2.385e-5, .g = 9.81};
    m.bearing = (rbs_bearing_params){.radius = 0.02385, .length = 0.01713, .clearance = 0.913e-4, .viscosity = 0.0197};
    m.seal.pressure_drop = 1e-6; /* K0, D0, Mf ~ 1e-12 of the paper's: negligible */
    const double speeds[] = {63.7, 157.3, 613.7, 1413.9};
    rbs_rotor *r = NULL;
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_TRAD, NULL), RBS_OK);
    for (int k = 0; k < 4; k++) {
        const double W = speeds[k];
        assert_int_equal(rbs_rotor_set_speed(r, W, 1, NULL), RBS_OK);
        double y[RBS_NSTATE], res;
        rbs_error err;
        rbs_error_clear(&err);
        if (rbs_rotor_equilibrium(r, y, &res, &err) != RBS_OK)
            fail_msg("equilibrium at %g: %s", W, err.msg);
        const double sP = m.bearing.viscosity * W * m.bearing.radius * pow(m.bearing.length, 3) /
                          (4 * m.bearing.clearance * m.bearing.clearance);
        const double Mj[2] = {m.rotor.m2, m.rotor.m3}, Kj[2] = {m.rotor.k1, m.rotor.k2};
        double FYsum = 0;
        for (int j = 0; j < 2; j++) {
            const double X = y[2 + 2 * j], Y = y[3 + 2 * j];
            /* film force = what holds the journal against shaft and gravity */
            const double Fx = Kj[j] * (X - y[0]), Fy = Kj[j] * (Y - y[1]) + Mj[j] * m.rotor.g;
            FYsum += Fy;
            const double e = hypot(X, Y) / m.bearing.clearance, u = 1 - e * e;
            const double load = hypot(Fx, Fy) / sP;
            const double want_load = e / (u * u) * sqrt(16 * e * e + M_PI * M_PI * u);
            /* ψ: from the load direction (−F) to the displacement, positive in the sense of rotation */
            double psi = atan2(Y, X) - atan2(-Fy, -Fx);
            psi = remainder(psi, 2 * M_PI);
            const double want_psi = atan2(M_PI * sqrt(u), 4 * e);
            if (!(fabs(load - want_load) < 1e-9 * want_load) || !(fabs(psi - want_psi) < 1e-9))
                fail_msg("speed %g journal %d: eps %.9f, W/sP %.12g (Ocvirk %.12g), psi %.12f (Ocvirk %.12f)", W, j + 2,
                         e, load, want_load, psi, want_psi);
            printf("rotor: Ocvirk check %g rad/s journal %d: eps %.6f psi %.4f deg, |dW|/W %.2g, |dpsi| %.2g\n", W,
                   j + 2, e, psi * 180 / M_PI, fabs(load - want_load) / want_load, fabs(psi - want_psi));
        }
        /* the films carry the whole weight */
        const double Wt = (m.rotor.m1 + m.rotor.m2 + m.rotor.m3) * m.rotor.g;
        assert_true(fabs(FYsum - Wt) < 1e-9 * Wt);
    }
    rbs_rotor_free(r);
}

/* 4. VP: the per-speed 1-D table (fast = 1) vs direct RBF + Childs evaluation (fast = 0). */
static void test_vp_table(void **st)
{
    const glob_t *variants = *st;
    for (size_t v = 0; v < variants->gl_pathc; v++) {
        rbs_variant var;
        load_variant(&var, variants->gl_pathv[v]);
        rbs_rotor *fast = NULL, *direct = NULL;
        assert_int_equal(rbs_rotor_new(&fast, &var.model, RBS_METHOD_VP, NULL), RBS_OK);
        assert_int_equal(rbs_rotor_new(&direct, &var.model, RBS_METHOD_VP, NULL), RBS_OK);
        const double speeds[] = {90, 327.1, 871.3, 1518.4, 1613.7};
        double worst_c = 0, worst_f = 0;
        for (int k = 0; k < 5; k++) {
            rbs_error err;
            rbs_error_clear(&err);
            if (rbs_rotor_set_speed(fast, speeds[k], 1, &err) != RBS_OK)
                fail_msg("%s: VP table at %g: %s", var.name, speeds[k], err.msg);
            assert_int_equal(rbs_rotor_set_speed(direct, speeds[k], 0, NULL), RBS_OK);
            assert_true(rbs_rotor_table_size(fast) > 0 && rbs_rotor_table_size(direct) == 0);
            assert_true(rbs_rotor_table_error(fast) < 1e-10);
            /* random ε, plus a dense scan next to the sampled ε values (the cubic RBF's third derivative
             * jumps there, the hardest place for a table) */
            for (int q = 0; q < 1500; q++) {
                const double eps = q == 0 ? 0.0 : q == 1 ? 0.9 : q < 500 ? urange(0.0, 0.97)
                                                            : 0.1 * (double)(1 + 2 * (q % 5)) + urange(-0.01, 0.01);
                rbs_seal_coeffs a, b, c;
                assert_int_equal(rbs_rotor_seal_at(fast, eps, &a), 0);
                assert_int_equal(rbs_rotor_seal_at(direct, eps, &b), 0);
                /* the direct path equals the model's own coefficient function */
                assert_int_equal(rbs_model_coeffs(&var.model, RBS_METHOD_VP, speeds[k], eps, &c, NULL, NULL, NULL, NULL),
                                 RBS_OK);
                const double av[4] = {a.K, a.D, a.Mf, a.tau}, bv[4] = {b.K, b.D, b.Mf, b.tau}, cv[4] = {c.K, c.D, c.Mf, c.tau};
                for (int i = 0; i < 4; i++) {
                    const double e = fabs(av[i] - bv[i]) / fabs(bv[i]);
                    worst_c = fmax(worst_c, e);
                    if (!(e < 1e-10))
                        fail_msg("%s %g rad/s eps %.6f: coefficient %d table %.15g direct %.15g (rel %.3g)", var.name,
                                 speeds[k], eps, i, av[i], bv[i], e);
                    if (!(fabs(cv[i] - bv[i]) <= 1e-13 * fabs(bv[i])))
                        fail_msg("%s %g rad/s eps %.6f: coefficient %d direct %.15g model %.15g", var.name, speeds[k],
                                 eps, i, bv[i], cv[i]);
                }
            }
            for (int q = 0; q < 100; q++) {
                double y[RBS_NSTATE], f1[RBS_NSTATE], f2[RBS_NSTATE];
                random_state(&var.model, speeds[k], y, 0.95);
                const double t = urange(0, 1);
                assert_int_equal(rbs_rotor_rhs(t, y, f1, fast), 0);
                assert_int_equal(rbs_rotor_rhs(t, y, f2, direct), 0);
                /* scale: the seal force terms over the disk mass */
                rbs_seal_coeffs b;
                rbs_rotor_seal_at(direct, hypot(y[0], y[1]) / var.model.seal.clearance, &b);
                const double W = speeds[k], r1 = hypot(y[0], y[1]), v1 = hypot(y[6], y[7]);
                const double sc = (fabs(b.K - b.Mf * W * W * b.tau * b.tau) * r1 + W * b.D * b.tau * r1 + b.D * v1 +
                                   2 * b.Mf * W * b.tau * v1) / (var.model.rotor.m1 + b.Mf) +
                                  fabs(f2[6]) + fabs(f2[7]);
                for (int i = 0; i < RBS_NSTATE; i++) {
                    const double e = fabs(f1[i] - f2[i]) / sc;
                    worst_f = fmax(worst_f, e);
                    if (!(e < 1e-10))
                        fail_msg("%s %g rad/s: rhs[%d] table %.15g direct %.15g (rel to seal terms %.3g)", var.name,
                                 speeds[k], i, f1[i], f2[i], e);
                }
            }
        }
        printf("rotor: %s VP table vs direct: coefficients max rel %.3g, rhs max rel %.3g (table %zu nodes at "
               "1613.7 rad/s)\n", var.name, worst_c, worst_f, rbs_rotor_table_size(fast));
        /* clamping: 90 rad/s is below the sampled 900 rpm */
        assert_int_equal(rbs_rotor_set_speed(fast, 90, 1, NULL), RBS_OK);
        double y[RBS_NSTATE] = {0};
        y[0] = 0.2385 * var.model.seal.clearance;
        assert_int_equal(rbs_rotor_clamped(fast, y), 1);
        assert_int_equal(rbs_rotor_set_speed(fast, 613.7, 1, NULL), RBS_OK);
        assert_int_equal(rbs_rotor_clamped(fast, y), 0);
        y[0] = 0.95 * var.model.seal.clearance; /* eps beyond the sampled 0.9 */
        assert_int_equal(rbs_rotor_clamped(fast, y), 1);
        rbs_rotor_free(fast);
        rbs_rotor_free(direct);
        rbs_variant_release(&var);
    }
}

/* 4b. The VP table depends on the speed alone: a rotor that went through other speeds (and the same speed
 * twice in a row) gives bit for bit the coefficients, table size and error of a fresh rotor at that speed. */
static void test_vp_table_history(void **st)
{
    const glob_t *variants = *st;
    for (size_t v = 0; v < variants->gl_pathc; v++) {
        rbs_variant var;
        load_variant(&var, variants->gl_pathv[v]);
        rbs_rotor *walk = NULL;
        assert_int_equal(rbs_rotor_new(&walk, &var.model, RBS_METHOD_VP, NULL), RBS_OK);
        const double speeds[] = {1613.7, 90, 871.3, 871.3, 327.1, 1518.4, 871.3, 871.3};
        for (int k = 0; k < 8; k++) {
            assert_int_equal(rbs_rotor_set_speed(walk, speeds[k], 1, NULL), RBS_OK);
            rbs_rotor *fresh = NULL;
            assert_int_equal(rbs_rotor_new(&fresh, &var.model, RBS_METHOD_VP, NULL), RBS_OK);
            assert_int_equal(rbs_rotor_set_speed(fresh, speeds[k], 1, NULL), RBS_OK);
            assert_int_equal(rbs_rotor_table_size(walk), rbs_rotor_table_size(fresh));
            const double ew = rbs_rotor_table_error(walk), ef = rbs_rotor_table_error(fresh);
            assert_memory_equal(&ew, &ef, sizeof ew);
            for (int q = 0; q < 400; q++) {
                const double eps = 0.97 * (q + 0.2385) / 400.0;
                rbs_seal_coeffs a, b;
                assert_int_equal(rbs_rotor_seal_at(walk, eps, &a), 0);
                assert_int_equal(rbs_rotor_seal_at(fresh, eps, &b), 0);
                const double av[4] = {a.K, a.D, a.Mf, a.tau}, bv[4] = {b.K, b.D, b.Mf, b.tau};
                if (memcmp(av, bv, sizeof av))
                    fail_msg("%s %g rad/s (step %d) eps %.6f: table after other speeds differs from a fresh one",
                             var.name, speeds[k], k, eps);
            }
            rbs_rotor_free(fresh);
        }
        /* direct and table paths at one speed: switching fast also rebuilds (not mistaken for the same state) */
        assert_int_equal(rbs_rotor_set_speed(walk, 871.3, 0, NULL), RBS_OK);
        assert_int_equal(rbs_rotor_table_size(walk), 0);
        assert_int_equal(rbs_rotor_set_speed(walk, 871.3, 1, NULL), RBS_OK);
        assert_true(rbs_rotor_table_size(walk) > 0);
        rbs_rotor_free(walk);
        rbs_variant_release(&var);
    }
}

/* 5. Jacobian: the linear entries are known exactly; scales as doc/method.md §2. */
static void test_jacobian_and_scales(void **st)
{
    const glob_t *variants = *st;
    rbs_variant var;
    load_variant(&var, variants->gl_pathv[0]);
    rbs_rotor *r = NULL;
    assert_int_equal(rbs_rotor_new(&r, &var.model, RBS_METHOD_TRAD, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_set_speed(r, 417.3, 1, NULL), RBS_OK);
    double y[RBS_NSTATE], J[RBS_NSTATE * RBS_NSTATE];
    assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, NULL), RBS_OK);
    assert_int_equal(rbs_rotor_jacobian(r, y, J, NULL), RBS_OK);
    const rbs_rotor_params *p = &var.model.rotor;
    rbs_seal_coeffs c;
    rbs_rotor_seal_at(r, hypot(y[0], y[1]) / var.model.seal.clearance, &c);
    const double m1 = p->m1 + c.Mf;
#define JJ(i, k) J[(i) * RBS_NSTATE + (k)]
    for (int i = 0; i < 6; i++)
        for (int k = 0; k < RBS_NSTATE; k++)
            assert_true(fabs(JJ(i, k) - (k == i + 6 ? 1.0 : 0.0)) < 1e-9);
    assert_true(fabs(JJ(6, 2) - p->k1 / m1) < 1e-7 * p->k1 / m1);
    assert_true(fabs(JJ(6, 4) - p->k2 / m1) < 1e-7 * p->k2 / m1);
    assert_true(fabs(JJ(8, 0) - p->k1 / p->m2) < 1e-7 * p->k1 / p->m2);
    assert_true(fabs(JJ(11, 1) - p->k2 / p->m3) < 1e-7 * p->k2 / p->m3);
    assert_true(fabs(JJ(8, 4)) < 1e-9 && fabs(JJ(10, 2)) < 1e-9); /* journals are not coupled directly */
    /* cross-coupled seal damping −2MfΩτ/m1 in ∂Ẍ1/∂Ẏ1 */
    const double W = 417.3;
    assert_true(fabs(JJ(6, 7) + 2 * c.Mf * W * c.tau / m1) < 1e-6 * fabs(2 * c.Mf * W * c.tau / m1));
#undef JJ
    double s[RBS_NSTATE];
    rbs_rotor_scales(r, s);
    assert_true(s[0] == var.model.seal.clearance && s[1] == s[0] && s[2] == var.model.bearing.clearance);
    assert_true(s[5] == s[2] && fabs(s[6] - s[0] * W) < 1e-18 && fabs(s[11] - s[2] * W) < 1e-18);
    assert_true(rbs_rotor_speed(r) == W && rbs_rotor_method(r) == RBS_METHOD_TRAD && rbs_rotor_model(r) == &var.model);
    /* invalid speeds */
    assert_int_equal(rbs_rotor_set_speed(r, 0.0, 1, NULL), RBS_EINVAL);
    assert_int_equal(rbs_rotor_set_speed(r, -3.0, 1, NULL), RBS_EINVAL);
    assert_int_equal(rbs_rotor_set_speed(r, NAN, 1, NULL), RBS_EINVAL);
    rbs_rotor_free(r);
    /* VP without fitted surfaces is refused */
    rbs_model m;
    rbs_model_default(&m);
    assert_int_equal(rbs_rotor_new(&r, &m, RBS_METHOD_VP, NULL), RBS_EINVAL);
    rbs_variant_release(&var);
}

/* Short-bearing film near the centre. From the Ocvirk pressure (see test_bearing.c): f = −2 ∫_{g>0} g/H³
 * (cos θ, sin θ) dθ with g = A cos θ − B sin θ, A = y + 2x', B = x − 2y', H = 1 − x cos θ − y sin θ. With
 * g = R cos(θ + φ), R cos φ = A, R sin φ = B, and H = 1 + O(ρ): over the half period where g > 0,
 * ∫ g cos θ dθ = (π/2) A and ∫ g sin θ dθ = −(π/2) B, so f = (−π A, π B) + O(ρ R). */
static void centre_limit(double x, double y, double xp, double yp, double *fx, double *fy)
{
    *fx = -M_PI * (y + 2.0 * xp);
    *fy = M_PI * (x - 2.0 * yp);
}

static void test_capone_small_rho(void **st)
{
    (void)st;
    double worst_ratio = 0.0;
    for (int k = 0; k < 200; k++) {
        const double a = urange(-M_PI, M_PI), b = urange(-M_PI, M_PI), q = urange(0.2, 1.7);
        double e_prev = -1.0;
        for (int level = 0; level < 3; level++) {
            const double rho = 1e-3 * pow(0.1, level);
            const double x = rho * cos(a), y = rho * sin(a), xp = q * rho * cos(b), yp = q * rho * sin(b);
            double fx, fy, lx, ly;
            assert_int_equal(rbs_bearing_force_dimless(x, y, xp, yp, &fx, &fy), 0);
            centre_limit(x, y, xp, yp, &lx, &ly);
            const double e = hypot(fx - lx, fy - ly), n = hypot(lx, ly);
            assert_true(isfinite(fx) && isfinite(fy));
            /* the limit's error is O(ρ) relative: at most a few ρ, and falls 10x with ρ */
            if (n > 0 && !(e <= 8.0 * rho * n))
                fail_msg("rho %g: |f - limit| %.3g of |limit| %.3g", rho, e / n, n);
            if (e_prev > 0 && n > 1e-3 * rho)
                worst_ratio = fmax(worst_ratio, e / e_prev);
            e_prev = e;
        }
    }
    /* second order in ρ overall (the force itself is O(ρ)): 100x smaller per decade */
    printf("rotor: Capone vs centre limit, error ratio per decade of rho <= %.3g\n", worst_ratio);
    assert_true(worst_ratio < 0.0125);
    /* at the centre itself, with the journal moving: the limit is exact (no 0/0) */
    for (int k = 0; k < 20; k++) {
        const double xp = urange(-0.9, 0.9), yp = urange(-0.9, 0.9);
        double fx, fy, lx, ly;
        assert_int_equal(rbs_bearing_force_dimless(0.0, 0.0, xp, yp, &fx, &fy), 0);
        centre_limit(0.0, 0.0, xp, yp, &lx, &ly);
        assert_true(fabs(fx - lx) <= 1e-14 * hypot(lx, ly) && fabs(fy - ly) <= 1e-14 * hypot(lx, ly));
    }
    /* at rest at the centre, and where squeeze and wedge cancel (A = B = 0): no force */
    double fx = 1, fy = 1;
    assert_int_equal(rbs_bearing_force_dimless(0.0, 0.0, 0.0, 0.0, &fx, &fy), 0);
    assert_true(fx == 0.0 && fy == 0.0);
    assert_int_equal(rbs_bearing_force_dimless(0.2385, -0.1371, 0.06855, 0.11925, &fx, &fy), 0);
    assert_true(fabs(fx) < 1e-15 && fabs(fy) < 1e-15);
}

/* A vertical rotor (g = 0): the static equilibrium is the centre of seal and bearings for both methods at
 * every speed, the Jacobian there carries the centre limit of the film (no direct film stiffness,
 * cross-coupled ±π sP/c, direct damping 2π sP/(cΩ)), the linear modes are finite, and a small transverse
 * load moves the journals linearly in it (continuity with g > 0). */
static void test_vertical_equilibrium(void **st)
{
    const glob_t *variants = *st;
    rbs_variant var;
    load_variant(&var, variants->gl_pathv[0]);
    var.model.rotor.g = 0.0;
    const double C = var.model.seal.clearance, c = var.model.bearing.clearance;
    const rbs_rotor_params *p = &var.model.rotor;
    for (int method = 0; method < 2; method++) {
        rbs_rotor *r = NULL;
        assert_int_equal(rbs_rotor_new(&r, &var.model, method, NULL), RBS_OK);
        const double speeds[] = {90.0, 241.3, 613.7, 1500.0};
        for (int k = 0; k < 4; k++) {
            const double W = speeds[k];
            rbs_error err;
            rbs_error_clear(&err);
            assert_int_equal(rbs_rotor_set_speed(r, W, 1, NULL), RBS_OK);
            double y[RBS_NSTATE], res = -1.0;
            if (rbs_rotor_equilibrium(r, y, &res, &err) != RBS_OK)
                fail_msg("g = 0, %s at %g rad/s: %s", rbs_method_name(method), W, err.msg);
            assert_true(isfinite(res) && res < 1e-10);
            assert_true(hypot(y[0], y[1]) <= 1e-12 * C);
            for (int j = 1; j < 3; j++)
                assert_true(hypot(y[2 * j], y[2 * j + 1]) <= 1e-12 * c);
            assert_true(own_residual(&var.model, method, W, y) < 1e-10);
            double J[RBS_NSTATE * RBS_NSTATE];
            assert_int_equal(rbs_rotor_jacobian(r, y, J, NULL), RBS_OK);
            const double sP = rbs_bearing_scale(&var.model.bearing, W);
            const double kxy = M_PI * sP / c, dxx = 2.0 * M_PI * sP / (c * W);
#define JJ(i, q) J[(i) * RBS_NSTATE + (q)]
            /* journal 2: rows 8 (x2'') and 9 (y2''); columns 2, 3 (x2, y2) and 8, 9 (x2', y2') */
            /* shaft only, no direct film stiffness: the film's radial force is −4ρ², whose central difference
             * with the Jacobian's step 6e-6 c leaves 4 · 6e-6 = 2.4e-5 (7.6e-6 of π) */
            assert_true(fabs(JJ(8, 2) + p->k1 / p->m2) < 1e-5 * kxy / p->m2);
            assert_true(fabs(JJ(8, 3) + kxy / p->m2) < 1e-5 * kxy / p->m2);
            assert_true(fabs(JJ(9, 2) - kxy / p->m2) < 1e-5 * kxy / p->m2);
            assert_true(fabs(JJ(8, 8) + (p->d2 + dxx) / p->m2) < 1e-5 * (p->d2 + dxx) / p->m2);
            assert_true(fabs(JJ(11, 11) + (p->d3 + dxx) / p->m3) < 1e-5 * (p->d3 + dxx) / p->m3);
#undef JJ
            rbs_modes md;
            rbs_error_clear(&err);
            if (rbs_stability_modes(r, &md, NULL, &err) != RBS_OK)
                fail_msg("g = 0 modes at %g: %s", W, err.msg);
            assert_true(isfinite(md.max_re) && md.n > 0);
            for (int q = 0; q < 4; q++)
                assert_true(md.equilibrium[q] == md.equilibrium[q] && fabs(md.equilibrium[q]) < 1e-12);
        }
        /* a small transverse load: journal displacement linear in it (to 1e-3), and tending to the centre */
        double d[2];
        for (int s2 = 0; s2 < 2; s2++) {
            var.model.rotor.g = 2.385e-4 * (s2 + 1);
            assert_int_equal(rbs_rotor_set_speed(r, 613.7, 1, NULL), RBS_OK);
            double y[RBS_NSTATE];
            assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, NULL), RBS_OK);
            d[s2] = hypot(y[2], y[3]);
        }
        var.model.rotor.g = 0.0;
        assert_true(d[0] > 0 && d[0] < 1e-3 * c);
        if (!(fabs(d[1] / d[0] - 2.0) < 2e-3))
            fail_msg("small load: displacement ratio %.6g for a load ratio 2", d[1] / d[0]);
        rbs_rotor_free(r);
    }
    rbs_variant_release(&var);
}

/* [seal] model = none (a dry rotor): the right-hand side is doc/method.md §3 with K = D = Mf = τ = 0 (m1 = M1),
 * written out here, for both methods and both paths; the analytic Jacobian matches central differences of
 * that right-hand side; the disk keeps its contact check at ε >= 1. */
static void test_dry_rotor(void **st)
{
    (void)st;
    rbs_variant var;
    load_variant(&var, test_variant_file("pump-default.ini"));
    var.model.seal.type = &rbs_seal_type_none;
    const rbs_rotor_params *p = &var.model.rotor;
    for (int method = 0; method < 2; method++)
        for (int fast = 0; fast < 2; fast++) {
            rbs_rotor *r = NULL;
            assert_int_equal(rbs_rotor_new(&r, &var.model, method, NULL), RBS_OK);
            const double W = 613.7;
            assert_int_equal(rbs_rotor_set_speed(r, W, fast, NULL), RBS_OK);
            rbs_seal_coeffs c;
            assert_int_equal(rbs_rotor_seal_at(r, 0.4137, &c), 0);
            assert_true(c.K == 0.0 && c.D == 0.0 && c.Mf == 0.0 && c.tau == 0.0);
            for (int q = 0; q < 10; q++) {
                double y[RBS_NSTATE], f[RBS_NSTATE];
                random_state(&var.model, W, y, 0.85);
                const double t = urange(0, 3.0);
                assert_int_equal(rbs_rotor_rhs(t, y, f, r), 0);
                const double ub = p->m1 * p->e1 * W * W;
                const double ax = (ub * cos(W * t) - p->d1 * y[6] - p->k1 * (y[0] - y[2]) - p->k2 * (y[0] - y[4])) / p->m1;
                const double ay =
                    (ub * sin(W * t) - p->m1 * p->g - p->d1 * y[7] - p->k1 * (y[1] - y[3]) - p->k2 * (y[1] - y[5])) / p->m1;
                if (!(fabs(f[6] - ax) <= 1e-12 * fabs(ax) && fabs(f[7] - ay) <= 1e-12 * fabs(ay)))
                    fail_msg("dry %s: disk acceleration (%.15g, %.15g), expected (%.15g, %.15g)", rbs_method_name(method),
                             f[6], f[7], ax, ay);
                /* the analytic Jacobian of the dry right-hand side against central differences */
                double J[RBS_NSTATE * RBS_NSTATE], sc[RBS_NSTATE];
                assert_int_equal(rbs_rotor_jacobian_analytic(t, y, J, r), 0);
                rbs_rotor_scales(r, sc);
                for (int k = 6; k < 8; k++) {
                    double yp[RBS_NSTATE], ym[RBS_NSTATE], fp[RBS_NSTATE], fm[RBS_NSTATE];
                    memcpy(yp, y, sizeof yp);
                    memcpy(ym, y, sizeof ym);
                    const double h = 1e-6 * sc[k - 6];
                    yp[k - 6] += h;
                    ym[k - 6] -= h;
                    assert_int_equal(rbs_rotor_rhs(t, yp, fp, r), 0);
                    assert_int_equal(rbs_rotor_rhs(t, ym, fm, r), 0);
                    const double d = (fp[k] - fm[k]) / (2 * h), a = J[k * RBS_NSTATE + (k - 6)];
                    assert_true(fabs(d - a) <= 1e-6 * fmax(fabs(a), 1.0));
                }
            }
            double y[RBS_NSTATE] = {0}, f[RBS_NSTATE];
            y[0] = 0.6 * var.model.seal.clearance;
            y[1] = -0.8 * var.model.seal.clearance;
            assert_int_equal(rbs_rotor_rhs(0.0, y, f, r), 1);
            rbs_rotor_free(r);
        }
    rbs_variant_release(&var);
}

TEST_MAIN_SETUP(test_setup_variants, test_teardown_variants,
          cmocka_unit_test(test_dry_rotor),
          cmocka_unit_test(test_rhs_vs_spec),     cmocka_unit_test(test_equilibrium_variants),
          cmocka_unit_test(test_symmetric_journals), cmocka_unit_test(test_fused_rhs_jvp),
          cmocka_unit_test(test_ocvirk_attitude), cmocka_unit_test(test_vp_table),
          cmocka_unit_test(test_vp_table_history), cmocka_unit_test(test_jacobian_and_scales),
          cmocka_unit_test(test_capone_small_rho), cmocka_unit_test(test_vertical_equilibrium))
