/* gsl_solvers.c — experiment (not built by the Makefile): RHS evaluations at equal accuracy for the stiff low
 * speeds. Compares the project's Dormand–Prince 5(4) (rbs_integrator) with GSL's gsl_odeiv2 steppers
 * rk8pd (Prince–Dormand 8(9), explicit), msbdf (variable-order BDF, stiff; Jacobian by rbs_rotor_jacobian,
 * 24 RHS evaluations each, counted) and rk4imp (implicit Gauss 4th order). Accuracy: the largest difference of
 * the Poincaré points (x1 y1 x2 y2, clearance units) over NREV revolutions from a state on the attractor,
 * against a reference by rbs_integrator at rtol 1e-13 (checked against rk8pd at 1e-13).
 * Build:  cc -O2 -Iinclude tests/experiments/gsl_solvers.c build/librbs.a $(pkg-config --cflags --libs gsl) \
 *            -linih -ljansson -llapacke -lfftw3 -lcrypto -lm -fopenmp -o /tmp/gsl_solvers
 * Run:    /tmp/gsl_solvers templates/variants/pump-default.ini [speeds...]   (Debian package libgsl-dev)
 * Instructions of one solver (RHS + solver + linear algebra), load-independent:
 *   GSL_ONLY=msbdf:1e-10 valgrind --tool=callgrind --toggle-collect=measured /tmp/gsl_solvers VARIANT 90
 *   (GSL_ONLY=dopri:1e-8, rk8pd:1e-7, ...): counts only the measured call of NREV revolutions. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_odeiv2.h>

#include "rbs/integrator.h"
#include "rbs/rotor.h"
#include "rbs/variant.h"

#define NREV 10

typedef struct {
    rbs_rotor *rot;
    unsigned long nfev;
} ctx_t;

static int f_count(double t, const double *y, double *dydt, void *p)
{
    ctx_t *c = p;
    c->nfev++;
    return rbs_rotor_rhs(t, y, dydt, c->rot);
}

static int gsl_f(double t, const double y[], double dydt[], void *p)
{
    return f_count(t, y, dydt, p) ? GSL_EBADFUNC : GSL_SUCCESS;
}

static int gsl_jac(double t, const double y[], double *dfdy, double dfdt[], void *p)
{
    ctx_t *c = p;
    if (rbs_rotor_jacobian(c->rot, y, dfdy, NULL) != RBS_OK)
        return GSL_EBADFUNC;
    c->nfev += 2 * RBS_NSTATE;
    /* ∂f/∂t: the unbalance forcing only; central difference in t (2 evaluations) */
    double fp[RBS_NSTATE], fm[RBS_NSTATE];
    const double W = rbs_rotor_speed(c->rot), ht = 1e-6 / W;
    f_count(t + ht, y, fp, p);
    f_count(t - ht, y, fm, p);
    for (int i = 0; i < RBS_NSTATE; i++)
        dfdt[i] = (fp[i] - fm[i]) / (2.0 * ht);
    return GSL_SUCCESS;
}

/* Poincaré points P[k][0..3] (k = 1..NREV) from y0 with rbs_integrator at rtol; returns RHS evaluations */
static unsigned long run_dopri(ctx_t *c, const double *y0, double rtol, double P[NREV][4], double *yend)
{
    double sc[RBS_NSTATE], atol[RBS_NSTATE];
    rbs_rotor_scales(c->rot, sc);
    for (int i = 0; i < RBS_NSTATE; i++)
        atol[i] = rtol * sc[i];
    const double W = rbs_rotor_speed(c->rot), T = 2.0 * M_PI / W;
    rbs_integrator *it = NULL;
    rbs_integrator_new(&it, RBS_NSTATE, NULL);
    rbs_ode_opts oo = {.rtol = rtol, .atol = atol, .h_init = T / 200.0, .h_max = T / 8.0};
    c->nfev = 0;
    rbs_integrator_reset(it, f_count, c, &oo, 0.0, y0, NULL);
    int k = 1;
    while (k <= NREV) {
        if (rbs_integrator_step(it, NREV * T, NULL) != RBS_OK) {
            fprintf(stderr, "dopri failed\n");
            exit(1);
        }
        while (k <= NREV && k * T <= rbs_integrator_t(it)) {
            double s[RBS_NSTATE];
            rbs_integrator_dense(it, k * T, 0, RBS_NSTATE, s);
            for (int q = 0; q < 4; q++)
                P[k - 1][q] = s[q] / sc[q];
            k++;
        }
    }
    if (yend)
        memcpy(yend, rbs_integrator_y(it), RBS_NSTATE * sizeof *yend);
    rbs_integrator_free(it);
    return c->nfev;
}

static unsigned long run_gsl(ctx_t *c, const gsl_odeiv2_step_type *type, const double *y0, double eps,
                             double P[NREV][4])
{
    double sc[RBS_NSTATE];
    rbs_rotor_scales(c->rot, sc);
    const double W = rbs_rotor_speed(c->rot), T = 2.0 * M_PI / W;
    gsl_odeiv2_system sys = {gsl_f, gsl_jac, RBS_NSTATE, c};
    /* per-component absolute tolerance eps × scale (as rbs_sim), relative eps; steps <= T/8 */
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_scaled_new(&sys, type, T / 200.0, eps, eps, 1.0, 0.0, sc);
    gsl_odeiv2_driver_set_hmax(d, T / 8.0);
    double y[RBS_NSTATE];
    memcpy(y, y0, sizeof y);
    double t = 0.0;
    c->nfev = 0;
    for (int k = 1; k <= NREV; k++) {
        int st = gsl_odeiv2_driver_apply(d, &t, k * T, y);
        if (st != GSL_SUCCESS) {
            fprintf(stderr, "gsl %s failed: %s\n", type->name, gsl_strerror(st));
            exit(1);
        }
        for (int q = 0; q < 4; q++)
            P[k - 1][q] = y[q] / sc[q];
    }
    gsl_odeiv2_driver_free(d);
    return c->nfev;
}

/* the one call that callgrind's --toggle-collect=measured counts */
__attribute__((noinline)) static unsigned long measured(ctx_t *c, const char *name, const double *y0, double eps,
                                                          double P[NREV][4])
{
    if (!strcmp(name, "dopri"))
        return run_dopri(c, y0, eps, P, NULL);
    if (!strcmp(name, "rk8pd"))
        return run_gsl(c, gsl_odeiv2_step_rk8pd, y0, eps, P);
    if (!strcmp(name, "msbdf"))
        return run_gsl(c, gsl_odeiv2_step_msbdf, y0, eps, P);
    return run_gsl(c, gsl_odeiv2_step_rkf45, y0, eps, P);
}

static double perr(double A[NREV][4], double B[NREV][4])
{
    double d = 0;
    for (int k = 0; k < NREV; k++)
        for (int q = 0; q < 4; q++)
            d = fmax(d, fabs(A[k][q] - B[k][q]));
    return d;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s VARIANT.ini [speeds]\n", argv[0]);
        return 2;
    }
    rbs_variant var;
    rbs_error err;
    if (rbs_variant_load(&var, argv[1], &err) != RBS_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    double speeds[16] = {90, 250, 600};
    int ns = 3;
    if (argc > 2) {
        ns = 0;
        for (int i = 2; i < argc && ns < 16; i++)
            speeds[ns++] = atof(argv[i]);
    }
    gsl_set_error_handler_off();
    ctx_t c = {0};
    rbs_rotor_new(&c.rot, &var.model, RBS_METHOD_VP, NULL);
    for (int si = 0; si < ns; si++) {
        const double W = speeds[si];
        rbs_rotor_set_speed(c.rot, W, 1, NULL);
        double y0[RBS_NSTATE], ya[RBS_NSTATE];
        rbs_rotor_equilibrium(c.rot, y0, NULL, NULL);
        double Pref[NREV][4], P[NREV][4], Pchk[NREV][4];
        /* onto the attractor: 3 x NREV revolutions */
        for (int r = 0; r < 3; r++) {
            run_dopri(&c, y0, 1e-10, P, ya);
            memcpy(y0, ya, sizeof y0);
        }
        run_dopri(&c, y0, 1e-13, Pref, NULL);
        const char *only = getenv("GSL_ONLY");
        if (only) {
            char name[32];
            double eps = 1e-8;
            if (sscanf(only, "%31[^:]:%lf", name, &eps) != 2)
                return 2;
            const unsigned long n = measured(&c, name, y0, eps, P);
            printf("%s %g at %g rad/s: error %.3g C, %.1f RHS/rev\n", name, eps, W, perr(P, Pref), (double)n / NREV);
            continue;
        }
        run_gsl(&c, gsl_odeiv2_step_rk8pd, y0, 1e-13, Pchk);
        printf("\n%s VP %g rad/s, %d revolutions from the attractor; reference DOPRI5 rtol 1e-13 vs rk8pd 1e-13: "
               "%.2g C\n", var.name, W, NREV, perr(Pref, Pchk));
        printf("  %-22s %10s %14s %14s\n", "solver", "tolerance", "Poincare err C", "RHS/rev");
        const double tols[] = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11};
        for (int i = 0; i < 6; i++) {
            unsigned long n = run_dopri(&c, y0, tols[i], P, NULL);
            printf("  %-22s %10.0e %14.3g %14.1f\n", "rbs DOPRI5 (dense)", tols[i], perr(P, Pref), (double)n / NREV);
        }
        for (int i = 0; i < 6; i++) {
            unsigned long n = run_gsl(&c, gsl_odeiv2_step_rk8pd, y0, tols[i], P);
            printf("  %-22s %10.0e %14.3g %14.1f\n", "gsl rk8pd", tols[i], perr(P, Pref), (double)n / NREV);
        }
        for (int i = 0; i < 6; i++) {
            unsigned long n = run_gsl(&c, gsl_odeiv2_step_rkf45, y0, tols[i], P);
            printf("  %-22s %10.0e %14.3g %14.1f\n", "gsl rkf45", tols[i], perr(P, Pref), (double)n / NREV);
        }
        for (int i = 0; i < 6; i++) {
            unsigned long n = run_gsl(&c, gsl_odeiv2_step_msbdf, y0, tols[i], P);
            printf("  %-22s %10.0e %14.3g %14.1f\n", "gsl msbdf (J: 26 RHS)", tols[i], perr(P, Pref), (double)n / NREV);
        }
        fflush(stdout);
    }
    rbs_rotor_free(c.rot);
    rbs_variant_release(&var);
    return 0;
}
