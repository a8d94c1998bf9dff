/* whip_probe.c — why is a speed expensive? Integrates REVS revolutions of one speed of a variant with the
 * sweep's integrator settings (DP5, tolerance TOL, atol = TOL × scale, h_max = T/8), from the static
 * equilibrium or from the final state of a run-up of PRE revolutions at the speed, and prints per block of
 * revolutions: RHS evaluations per revolution, accepted / rejected steps, the step sizes (min, median, max as
 * a fraction of T), and along the orbit the eigenvalues of the analytic Jacobian: the largest |λ|, and
 * h·|λ|max (the explicit method's stability region reaches about 3.3 on the negative real axis: a step
 * limited by stability sits there). Also Hairer's stiffness estimate h·|k7 − k6| / |y7 − y6| is not available
 * from outside the integrator, so the Jacobian's spectrum is used.
 * Build: make build/librbs.a; cc -O2 -Iinclude tests/experiments/whip_probe.c build/librbs.a -llapacke ... (see
 * the Makefile's link line). Usage: whip_probe VARIANT.ini SPEED METHOD(vp|trad) [REVS] [PRE] */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/integrator.h"
#include "rbs/rotor.h"
#include "rbs/variant.h"

static int cmpd(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: %s VARIANT.ini SPEED vp|trad [REVS] [PRE]\n", argv[0]);
        return 2;
    }
    const double W = atof(argv[2]);
    const int method = strcmp(argv[3], "vp") == 0 ? RBS_METHOD_VP : RBS_METHOD_TRAD;
    const unsigned revs = argc > 4 ? (unsigned)atoi(argv[4]) : 20, pre = argc > 5 ? (unsigned)atoi(argv[5]) : 300;
    const double tol = getenv("TOL") ? atof(getenv("TOL")) : 1e-8;
    rbs_variant v;
    rbs_error err;
    if (rbs_variant_load(&v, argv[1], &err) != RBS_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    rbs_rotor *rot;
    rbs_integrator *it;
    if (rbs_rotor_new(&rot, &v.model, method, &err) || rbs_rotor_set_speed(rot, W, 1, &err) ||
        rbs_integrator_new(&it, RBS_NSTATE, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    double y0[RBS_NSTATE], sc[RBS_NSTATE], atol[RBS_NSTATE];
    if (rbs_rotor_equilibrium(rot, y0, NULL, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    if (getenv("START")) { /* a start state, 12 comma-separated SI values (e.g. a results.json start_state) */
        char *q = getenv("START");
        for (int i = 0; i < RBS_NSTATE; i++) {
            y0[i] = strtod(q, &q);
            if (*q == ',')
                q++;
        }
    }
    rbs_rotor_scales(rot, sc);
    for (int i = 0; i < RBS_NSTATE; i++)
        atol[i] = tol * sc[i];
    const double T = 2 * M_PI / W;
    rbs_ode_opts oo = {.rtol = tol, .atol = atol, .h_init = T / 200, .h_max = T / 8};
    if (getenv("FIXED")) /* fixed steps per revolution (the order test) */
        oo.fixed_h = T / atof(getenv("FIXED"));
    if (getenv("STIFF")) { /* 1 auto (STIFF_SPR steps per revolution, default 500), 2 Rosenbrock only */
        oo.stiff = atoi(getenv("STIFF"));
        oo.jac = rbs_rotor_jacobian_ode;
        oo.second_order = getenv("FULL") ? 0 : RBS_NSTATE / 2;
        oo.stiff_h = T / (getenv("STIFF_SPR") ? atof(getenv("STIFF_SPR")) : 1000.0);
        oo.stiff_method = getenv("RADAU") ? atoi(getenv("RADAU")) : RBS_STIFF_RODAS; /* 1: Radau IIA */
        if (getenv("STIFF_TOL"))
            oo.stiff_tol = atof(getenv("STIFF_TOL"));
    }
    rbs_integrator_reset(it, rbs_rotor_rhs, rot, &oo, 0.0, y0, &err);
    const unsigned total = pre + revs;
    double *hs = malloc(2000000 * sizeof *hs);
    printf("speed %g rad/s, method %s, tol %g; revolutions %u..%u (after %u)\n", W, argv[3], tol, pre + 1, total, pre);
    printf("  rev   RHS/rev  acc  rej   h/T min    med      max   |lam|max*T/2pi  h*|lam|max(med)  eps1  e2  e3  [λ of max |λ|]\n");
    unsigned long f0 = 0, a0 = 0, r0 = 0;
    for (unsigned k = 1; k <= total; k++) {
        size_t nh = 0;
        double lam_h_sum[4096];
        size_t nl = 0;
        double lmax = 0, lre = 0, lim = 0;
        const rbs_integrator_stats s0 = rbs_integrator_get_stats(it);
        f0 = s0.nfev, a0 = s0.naccept, r0 = s0.nreject;
        const double w0 = rbs_integrator_work(&s0);
        double e1 = 0, e2 = 0, e3 = 0;
        while (rbs_integrator_t(it) < k * T * (1 - 1e-15)) {
            const int st = rbs_integrator_step(it, k * T, &err);
            if (st) {
                printf("step failed at rev %u: %s\n", k, err.msg);
                return 1;
            }
            const double h = rbs_integrator_t(it) - rbs_integrator_t_prev(it);
            if (k > pre) {
                hs[nh++] = h;
                const double *y = rbs_integrator_y(it);
                e1 = fmax(e1, hypot(y[0], y[1]) / v.model.seal.clearance);
                e2 = fmax(e2, hypot(y[2], y[3]) / v.model.bearing.clearance);
                e3 = fmax(e3, hypot(y[4], y[5]) / v.model.bearing.clearance);
                if (!getenv("NOEIG") && nh % 8 == 1 && nl < 4096) {
                    double J[144], wr[12], wi[12];
                    rbs_rotor_jacobian_analytic(rbs_integrator_t(it), y, J, rot);
                    LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 12, J, 12, wr, wi, NULL, 12, NULL, 12);
                    double m = 0;
                    int im = 0;
                    for (int i = 0; i < 12; i++)
                        if (hypot(wr[i], wi[i]) > m)
                            m = hypot(wr[i], wi[i]), im = i;
                    if (m > lmax)
                        lmax = m, lre = wr[im], lim = wi[im];
                    lam_h_sum[nl++] = m * h;
                }
            }
        }
        if (k > pre) {
            const rbs_integrator_stats s1 = rbs_integrator_get_stats(it);
            qsort(hs, nh, sizeof *hs, cmpd);
            qsort(lam_h_sum, nl, sizeof *lam_h_sum, cmpd);
            printf("%5u %8lu/%-6.0f %5lu %4lu  %.2e %.2e %.2e  %10.1f  %8.2f  %.3f %.3f %.3f  [%.3g%+.3gi]\n", k, s1.nfev - f0, rbs_integrator_work(&s1) - w0,
                   s1.naccept - a0, s1.nreject - r0, hs[0] / T, hs[nh / 2] / T, hs[nh - 1] / T, lmax * T / (2 * M_PI),
                   nl ? lam_h_sum[nl / 2] : 0.0, e1, e2, e3, lre, lim);
        }
    }
    const double *y = rbs_integrator_y(it);
    const rbs_integrator_stats sf = rbs_integrator_get_stats(it);
    printf("totals: nfev %lu, work %.0f, accepted %lu (Rosenbrock %lu), rejected %lu, jac %lu, LU %lu, solves %lu, switches %lu\n",
           sf.nfev, rbs_integrator_work(&sf), sf.naccept, sf.nros, sf.nreject, sf.njac, sf.ndec, sf.nsol, sf.nswitch);
    printf("radau: accepted %lu, Newton %lu (%.2f/step), LU real %lu complex %lu, solves real %lu complex %lu\n", sf.nrad,
           sf.nnewt, sf.nrad ? (double)sf.nnewt / (double)sf.nrad : 0.0, sf.nrdec, sf.ncdec, sf.nrsol, sf.ncsol);
    if (getenv("REF")) { /* a reference final state (12 values, e.g. DP5 at TOL=1e-11): the displacement error
                          * in clearances (seal for the first station, bearing for the journals) */
        char *q = getenv("REF");
        double e = 0.0;
        for (int i = 0; i < RBS_NSTATE; i++) {
            const double r = strtod(q, &q);
            while (*q == ',' || *q == ' ')
                q++;
            if (i < RBS_NSTATE / 2)
                e = fmax(e, fabs(y[i] - r) / (i < 2 ? v.model.seal.clearance : v.model.bearing.clearance));
        }
        printf("error vs REF: %.3e C (largest displacement difference)\n", e);
    }
    printf("final state:");
    for (int i = 0; i < RBS_NSTATE; i++)
        printf(" %.15e", y[i]);
    printf("\n");
    free(hs);
    rbs_integrator_free(it);
    rbs_rotor_free(rot);
    rbs_variant_release(&v);
    return 0;
}
