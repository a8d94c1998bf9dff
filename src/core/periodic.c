/* periodic.c — shooting for periodic orbits of a T-periodically forced ODE and their Floquet stability
 * (the generic shooter; the rotor sweep driver that runs it along a sweep's branch: periodic_sweep.c).
 *
 * Method. The augmented state z = (x, Φ, q) with Φ' = J(t, x) Φ, Φ(0) = I and q' = tr J (n + n² + 1
 * components) is integrated over nT with the project's Dormand–Prince 5(4) integrator (integrator.c), so
 * Pⁿ(x0) = x(nT) and M = Φ(nT) come from one error-controlled integration, and q(nT) = ∫ tr J dt checks
 * Liouville's formula det M = exp q. Tolerances: the state has atol_i = tol·s_i (s = the problem's scales,
 * for the rotor the clearances and clearance × Ω), as in sim.c. Φ is kept under the same control with
 * atol_ij = tol·s_i/s_j: the scaled monodromy S⁻¹ M S is dimensionless with O(1) entries (its largest
 * eigenvalues are the ≈ 1 multipliers we need), so this asks the same relative accuracy of M as of the
 * state — which is what locating |μ| = 1 needs (an error δ in M moves the located speed by δ / (d|μ|/dΩ));
 * excluding Φ from the control would leave M's accuracy to chance on steps where the state is smooth but
 * the linearised flow is not. q has atol = tol (it enters only the Liouville check).
 * Newton works on the scaled fixed-point equation G(z) = S⁻¹Pⁿ(Sz) − z, DG = S⁻¹MS − I, solved with
 * LAPACKE_dgesv; a step that leaves the domain or does not lower max|G| is halved (up to 20 times).
 * Multipliers: LAPACKE_dgeev on M. Loss of stability: Illinois regula falsi on max|μ|(p) − 1 with a
 * bisection safeguard. Largest Lyapunov exponent (issue 22): the state and one tangent vector of the same
 * variational equations (J·w from the problem's jvp when it has one, issue 24), renormalised every period
 * (Benettin et al. 1980). References: Seydel, "Practical Bifurcation and Stability Analysis" (3rd ed.,
 * Springer 2010), ch. 7 (shooting, monodromy, Floquet multipliers); Kuznetsov, "Elements of Applied
 * Bifurcation Theory" (3rd ed., 2004), ch. 4 (fold, flip, Neimark–Sacker of maps). */
#include "rbs/periodic.h"

#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


#include "periodic_priv.h"

#define NM RBS_PERIODIC_NMAX
#define LINE_SPR 64 /* samples per forcing period for the line order */

struct rbs_periodic {
    rbs_periodic_problem prob;
    size_t n, na;               /* state and augmented dimension */
    rbs_integrator *it;
    rbs_integrator *it_tan;     /* state + one tangent vector (2n), for the Lyapunov exponent */
    double param, period;
    int have_param;
    double scale[NM];
    double z0[NM + NM * NM + 1], atol[NM + NM * NM + 1]; /* augmented start and tolerances (na used) */
    double J[NM * NM];          /* RHS scratch */
    double rows[LINE_SPR * RBS_PERIODIC_MAXN * NM]; /* line order: samples of one row of Φ */
    /* rotor client */
    rbs_rotor *rot;
    int fast;
};

void rbs_periodic_opts_default(rbs_periodic_opts *o)
{
    o->tolerance = 1e-8;
    o->newton_tol = 1e-10;
    o->max_iter = 40;
    o->period_n = 1;
}

/* dPhi = J Phi (n×n, row-major), skipping J's zeros; returns tr J. Each entry is 0.0 plus the products
 * a_ij Φ_jk in the order of j, so a vectorised loop over k gives the same bits; restrict: the three arrays
 * are disjoint (J the scratch, Phi and dPhi in the integrator's stage and derivative arrays). */
static inline double jphi(size_t n, const double *restrict J, const double *restrict Phi, double *restrict dPhi)
{
    double tr = 0.0;
    for (size_t i = 0; i < n; i++) {
        double *restrict row = dPhi + i * n;
        for (size_t k = 0; k < n; k++)
            row[k] = 0.0;
        for (size_t j = 0; j < n; j++) {
            const double a = J[i * n + j];
            if (a == 0.0)
                continue;
            const double *restrict pj = Phi + j * n;
            for (size_t k = 0; k < n; k++)
                row[k] += a * pj[k];
        }
        tr += J[i * n + i];
    }
    return tr;
}

/* augmented RHS: x' = f, Φ' = J Φ, q' = tr J (n = RBS_MAX_STATE, the threemass rotor's, as a constant: the
 * compiler unrolls and vectorises the product, issue 24; the same operations on every entry) */
static int aug_rhs(double t, const double *z, double *dz, void *ctx)
{
    rbs_periodic *p = ctx;
    const size_t n = p->n;
    if (p->prob.rhs(t, z, dz, p->prob.ctx))
        return 1;
    double *J = p->J;
    if (p->prob.jac(t, z, J, p->prob.ctx))
        return 1;
    dz[n + n * n] = n == RBS_MAX_STATE ? jphi(RBS_MAX_STATE, J, z + n, dz + n) : jphi(n, J, z + n, dz + n);
    return 0;
}

/* state and one tangent vector in scaled coordinates: x' = f, u' = S⁻¹ J S u (J S u from prob.jvp when given:
 * the same product to rounding without forming J) */
static int tan_rhs(double t, const double *z, double *dz, void *ctx)
{
    rbs_periodic *p = ctx;
    const size_t n = p->n;
    const double *u = z + n;
    if (p->rot && p->prob.jvp == rbs_rotor_jvp) { /* the rotor's f and J (S u) in one call, bit for bit the two */
        double wr[RBS_MAX_STATE] = {0}, Jwr[RBS_MAX_STATE]; /* n = rbs_rotor_nstate (rbs_periodic_new_rotor) */
        for (size_t j = 0; j < n; j++)
            wr[j] = p->scale[j] * u[j];
        if (rbs_rotor_rhs_jvp(t, z, wr, dz, Jwr, p->rot))
            return 1;
        for (size_t i = 0; i < n; i++)
            dz[n + i] = Jwr[i] / p->scale[i];
        return 0;
    }
    if (p->prob.rhs(t, z, dz, p->prob.ctx))
        return 1;
    if (p->prob.jvp) { /* J (S u) without forming J */
        double w[NM], Jw[NM];
        for (size_t j = 0; j < n; j++)
            w[j] = p->scale[j] * u[j];
        if (p->prob.jvp(t, z, w, Jw, p->prob.ctx))
            return 1;
        for (size_t i = 0; i < n; i++)
            dz[n + i] = Jw[i] / p->scale[i];
        return 0;
    }
    double *J = p->J;
    if (p->prob.jac(t, z, J, p->prob.ctx))
        return 1;
    for (size_t i = 0; i < n; i++) {
        double a = 0.0;
        for (size_t j = 0; j < n; j++)
            a += J[i * n + j] * p->scale[j] * u[j];
        dz[n + i] = a / p->scale[i];
    }
    return 0;
}

int rbs_periodic_new(rbs_periodic **out, const rbs_periodic_problem *prob, rbs_error *err)
{
    *out = NULL;
    if (!prob || prob->n < 1 || prob->n > NM || !prob->rhs || !prob->jac || !prob->set_param)
        return rbs_error_set(err, RBS_EINVAL, "periodic: problem needs 1 <= n <= %d (n = %zu), rhs, jac, set_param",
                             NM, prob ? prob->n : (size_t)0);
    rbs_periodic *p = calloc(1, sizeof *p);
    if (!p)
        return rbs_error_set(err, RBS_ENOMEM, "periodic: out of memory");
    p->prob = *prob;
    p->n = prob->n;
    p->na = p->n + p->n * p->n + 1;
    int st = rbs_integrator_new(&p->it, p->na, err);
    if (st == RBS_OK)
        st = rbs_integrator_new(&p->it_tan, 2 * p->n, err);
    if (st != RBS_OK) {
        rbs_integrator_free(p->it);
        free(p);
        return st;
    }
    *out = p;
    return RBS_OK;
}

static int rotor_setp(void *ctx, double omega, double *period, double *scale, rbs_error *err)
{
    rbs_periodic *p = ctx;
    int st = rbs_rotor_set_speed(p->rot, omega, p->fast, err);
    if (st != RBS_OK)
        return st;
    *period = 2.0 * M_PI / omega;
    rbs_rotor_scales(p->rot, scale);
    return RBS_OK;
}

int rbs_periodic_new_rotor(rbs_periodic **out, rbs_rotor *rot, int fast, rbs_error *err)
{
    rbs_periodic_problem pr = {.n = rbs_rotor_nstate(rot), .rhs = rbs_rotor_rhs, .jac = rbs_rotor_jacobian_analytic,
                               .set_param = rotor_setp, .jvp = rbs_rotor_jvp, .ctx = rot};
    int st = rbs_periodic_new(out, &pr, err);
    if (st != RBS_OK)
        return st;
    (*out)->rot = rot;
    (*out)->fast = fast;
    (*out)->prob.ctx = rot;
    return RBS_OK;
}

void rbs_periodic_free(rbs_periodic *p)
{
    if (p) {
        rbs_integrator_free(p->it);
        rbs_integrator_free(p->it_tan);
    }
    free(p);
}

int rbs_periodic_set_param(rbs_periodic *p, double param, rbs_error *err)
{
    if (!isfinite(param))
        return rbs_error_set(err, RBS_EINVAL, "periodic: parameter %g is not finite", param);
    if (p->have_param && param == p->param)
        return RBS_OK; /* already there (the rotor's VP table at a speed costs about three shots) */
    double per = 0.0;
    /* the rotor client's set_param needs the rbs_periodic (for fast); generic ones get their ctx */
    int st = p->rot ? rotor_setp(p, param, &per, p->scale, err)
                    : p->prob.set_param(p->prob.ctx, param, &per, p->scale, err);
    if (st != RBS_OK)
        return st;
    if (!(per > 0.0) || !isfinite(per))
        return rbs_error_set(err, RBS_EINVAL, "periodic: period %g at parameter %g must be > 0", per, param);
    for (size_t i = 0; i < p->n; i++)
        if (!(p->scale[i] > 0.0))
            return rbs_error_set(err, RBS_EINVAL, "periodic: scale[%zu] = %g must be > 0", i, p->scale[i]);
    p->param = param;
    p->period = per;
    p->have_param = 1;
    return RBS_OK;
}

double rbs_periodic_param(const rbs_periodic *p) { return p->param; }
double rbs_periodic_period(const rbs_periodic *p) { return p->period; }
const double *rbs_periodic_scale(const rbs_periodic *p) { return p->scale; }

static int check_opts(const rbs_periodic *p, const rbs_periodic_opts *o, rbs_error *err)
{
    if (!p->have_param)
        return rbs_error_set(err, RBS_EINVAL, "periodic: no parameter set (call rbs_periodic_set_param)");
    if (!(o->tolerance > 0.0 && o->tolerance <= 1e-3))
        return rbs_error_set(err, RBS_EINVAL, "periodic: tolerance = %g, allowed 0 < tolerance <= 1e-3", o->tolerance);
    if (o->period_n < 1 || o->period_n > RBS_PERIODIC_MAXN)
        return rbs_error_set(err, RBS_EINVAL, "periodic: period_n = %u, allowed 1 .. %d", o->period_n,
                             RBS_PERIODIC_MAXN);
    if (!(o->newton_tol > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "periodic: newton_tol = %g must be > 0", o->newton_tol);
    return RBS_OK;
}

/* Start the augmented integration at t = 0 from (x0, I, 0) with the tolerances of the method comment; dense:
 * the run samples Φ between steps (the line order), else the steps skip the dense coefficients. */
static int start_shot(rbs_periodic *p, double tol, const double *x0, int dense, rbs_error *err)
{
    const size_t n = p->n, na = p->na;
    memset(p->z0, 0, na * sizeof *p->z0);
    memcpy(p->z0, x0, n * sizeof *x0);
    for (size_t i = 0; i < n; i++) {
        p->z0[n + i * n + i] = 1.0;
        p->atol[i] = tol * p->scale[i];
        for (size_t j = 0; j < n; j++)
            p->atol[n + i * n + j] = tol * p->scale[i] / p->scale[j];
    }
    p->atol[na - 1] = tol;
    rbs_ode_opts oo = {.rtol = tol, .atol = p->atol, .h_init = p->period / 200.0, .h_max = p->period / 8.0,
                       .no_dense = !dense};
    return rbs_integrator_reset(p->it, aug_rhs, p, &oo, 0.0, p->z0, err);
}

/* One step of the augmented integration towards tend; a work cap of RBS_PERIODIC_MAX_EVALS augmented
 * evaluations per forcing period (nper periods) ends it with RBS_ENUMERIC: the variational equations run on
 * the explicit method, which a stiff film holds at its stability bound (a 1e-6 m bearing clearance would
 * take hours); such an orbit is reported as not solved instead. */
#define RBS_PERIODIC_MAX_EVALS 200000.0
static int aug_step(rbs_periodic *p, double tend, unsigned nper, rbs_error *err)
{
    if ((double)rbs_integrator_get_stats(p->it).nfev > RBS_PERIODIC_MAX_EVALS * (double)nper)
        return rbs_error_set(err, RBS_ENUMERIC, "periodic: the variational integration needs more than %.0f "
                             "evaluations per period (stiff)", RBS_PERIODIC_MAX_EVALS);
    return rbs_integrator_step(p->it, tend, err);
}

int rbs_periodic_map(rbs_periodic *p, const rbs_periodic_opts *o, const double *x0, double *xT, double *M,
                     double *trJ, unsigned long *nfev, rbs_error *err)
{
    int st = check_opts(p, o, err);
    if (st != RBS_OK)
        return st;
    const size_t n = p->n, na = p->na;
    const double tend = (double)o->period_n * p->period;
    st = start_shot(p, o->tolerance, x0, 0, err);
    while (st == RBS_OK && rbs_integrator_t(p->it) < tend)
        st = aug_step(p, tend, o->period_n, err);
    if (nfev)
        *nfev += rbs_integrator_get_stats(p->it).nfev;
    if (st != RBS_OK)
        return st;
    const double *z = rbs_integrator_y(p->it);
    memcpy(xT, z, n * sizeof *xT);
    if (M)
        memcpy(M, z + n, n * n * sizeof *M);
    if (trJ)
        *trJ = z[na - 1];
    return RBS_OK;
}

int rbs_periodic_lyapunov(rbs_periodic *p, const rbs_periodic_opts *o, const double *x0, unsigned align,
                          unsigned revs, unsigned blocks, double *lambda, double *se, unsigned long *nfev,
                          rbs_error *err)
{
    *lambda = *se = NAN;
    int st = check_opts(p, o, err);
    if (st != RBS_OK)
        return st;
    if (blocks < 2 || revs < blocks || revs % blocks)
        return rbs_error_set(err, RBS_EINVAL, "lyapunov: %u periods in %u blocks (a multiple, at least 2 blocks)", revs,
                             blocks);
    const size_t n = p->n;
    double z[2 * NM], atol[2 * NM];
    memcpy(z, x0, n * sizeof *z);
    for (size_t i = 0; i < n; i++) {
        z[n + i] = 1.0 / sqrt((double)n);
        atol[i] = o->tolerance * p->scale[i];
        atol[n + i] = o->tolerance; /* u is renormalised to |u| = 1 every period */
    }
    const unsigned per = revs / blocks;
    double sum = 0.0, sum2 = 0.0, blk = 0.0;
    for (unsigned k = 0; k < align + revs; k++) {
        const double t0 = (double)k * p->period, t1 = (double)(k + 1) * p->period;
        rbs_ode_opts oo = {.rtol = o->tolerance, .atol = atol, .h_init = p->period / 200.0, .h_max = p->period / 8.0,
                           .no_dense = 1};
        st = rbs_integrator_reset(p->it_tan, tan_rhs, p, &oo, t0, z, err);
        while (st == RBS_OK && rbs_integrator_t(p->it_tan) < t1) {
            st = rbs_integrator_step(p->it_tan, t1, err);
            /* the explicit tangent integration of a stiff film (the state's own run may have switched to the
             * Rosenbrock method): the same work cap as the shots, no exponent rather than hours */
            if (st == RBS_OK && (double)rbs_integrator_get_stats(p->it_tan).nfev > RBS_PERIODIC_MAX_EVALS)
                st = rbs_error_set(err, RBS_ENUMERIC,
                                   "lyapunov: more than %.0f evaluations in one period (stiff): not computed",
                                   RBS_PERIODIC_MAX_EVALS);
        }
        if (nfev)
            *nfev += rbs_integrator_get_stats(p->it_tan).nfev;
        if (st != RBS_OK)
            return st;
        memcpy(z, rbs_integrator_y(p->it_tan), 2 * n * sizeof *z);
        double nrm = 0.0;
        for (size_t i = 0; i < n; i++)
            nrm += z[n + i] * z[n + i];
        nrm = sqrt(nrm);
        if (!(nrm > 0.0) || !isfinite(nrm))
            return rbs_error_set(err, RBS_ENUMERIC, "lyapunov: tangent vector %s after %u periods",
                                 nrm > 0.0 ? "overflowed" : "collapsed", k + 1);
        for (size_t i = 0; i < n; i++)
            z[n + i] /= nrm;
        if (k < align)
            continue;
        blk += log(nrm);
        if ((k - align + 1) % per == 0) {
            const double bm = blk / (double)per;
            sum += bm;
            sum2 += bm * bm;
            blk = 0.0;
        }
    }
    const double mean = sum / (double)blocks;
    const double var = fmax(sum2 / (double)blocks - mean * mean, 0.0) * (double)blocks / (double)(blocks - 1);
    *lambda = mean;
    *se = sqrt(var / (double)blocks);
    return RBS_OK;
}

double rbs_pd_scaled_res(const rbs_periodic *p, const double *x0, const double *xT)
{
    double r = 0.0;
    for (size_t i = 0; i < p->n; i++) {
        const double d = fabs(xT[i] - x0[i]) / p->scale[i];
        r = d > r || !isfinite(d) ? d : r;
    }
    return isfinite(r) ? r : INFINITY;
}

int rbs_periodic_multipliers(const double *Min, size_t n, double *re, double *im, double *max_abs,
                             double *crit_arg, rbs_error *err)
{
    if (n < 1 || n > NM)
        return rbs_error_set(err, RBS_EINVAL, "periodic: multipliers of an n = %zu matrix (1 .. %d)", n, NM);
    double A[NM * NM];
    memcpy(A, Min, n * n * sizeof *A);
    for (size_t i = 0; i < n * n; i++)
        if (!isfinite(A[i]))
            return rbs_error_set(err, RBS_ENUMERIC, "periodic: monodromy has a non-finite entry");
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)n, A, (lapack_int)n, re, im, NULL, 1,
                                    NULL, 1);
    if (info != 0)
        return rbs_error_set(err, RBS_ENUMERIC, "periodic: LAPACKE_dgeev failed (info %d)", (int)info);
    /* insertion sort by decreasing modulus; conjugate pairs keep +im first */
    for (size_t i = 1; i < n; i++) {
        const double r0 = re[i], i0 = im[i], a0 = hypot(r0, i0);
        size_t k = i;
        while (k > 0) {
            const double ak = hypot(re[k - 1], im[k - 1]);
            if (ak > a0 || (ak == a0 && im[k - 1] >= i0))
                break;
            re[k] = re[k - 1];
            im[k] = im[k - 1];
            k--;
        }
        re[k] = r0;
        im[k] = i0;
    }
    if (max_abs)
        *max_abs = hypot(re[0], im[0]);
    if (crit_arg)
        *crit_arg = fabs(atan2(im[0], re[0]));
    return RBS_OK;
}

int rbs_periodic_solve(rbs_periodic *p, const rbs_periodic_opts *o, const double *x_start,
                       rbs_periodic_orbit *orb, rbs_error *err)
{
    int st = check_opts(p, o, err);
    if (st != RBS_OK)
        return st;
    const size_t n = p->n;
    const double *s = p->scale;
    double x[NM], xT[NM], M[NM * NM], xt[NM], xTt[NM], Mt[NM * NM];
    memset(orb, 0, sizeof *orb);
    orb->param = p->param;
    orb->period = p->period;
    orb->period_n = o->period_n;
    memcpy(x, x_start, n * sizeof *x);
    st = rbs_periodic_map(p, o, x, xT, M, NULL, &orb->nfev, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "periodic orbit at parameter %g: start state", p->param);
    double res = rbs_pd_scaled_res(p, x, xT);
    unsigned it = 0;
    int ok = res <= o->newton_tol;
    while (!ok && it < o->max_iter) {
        /* (S⁻¹ M S − I) δ = −S⁻¹ (Pⁿ(x) − x), δ scaled */
        double A[NM * NM], b[NM];
        lapack_int piv[NM];
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < n; j++)
                A[i * n + j] = M[i * n + j] * s[j] / s[i] - (i == j ? 1.0 : 0.0);
            b[i] = -(xT[i] - x[i]) / s[i];
        }
        lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, 1, A, (lapack_int)n, piv, b, 1);
        if (info != 0) {
            st = rbs_error_set(err, RBS_ENUMERIC, "periodic orbit at parameter %g: singular Newton matrix "
                               "(a multiplier at +1)", p->param);
            break;
        }
        it++;
        double a = 1.0, rt = INFINITY;
        int accepted = 0;
        for (int ls = 0; ls < 20; ls++, a *= 0.5) {
            for (size_t i = 0; i < n; i++)
                xt[i] = x[i] + a * b[i] * s[i];
            int sm = rbs_periodic_map(p, o, xt, xTt, Mt, NULL, &orb->nfev, err);
            if (sm == RBS_INTEG_DOMAIN || sm == RBS_ENUMERIC) {
                rbs_error_clear(err);
                continue;
            }
            if (sm != RBS_OK)
                return sm;
            rt = rbs_pd_scaled_res(p, xt, xTt);
            if (rt < res) {
                accepted = 1;
                break;
            }
        }
        if (!accepted)
            break; /* no decrease: converged to the map's noise or stuck */
        memcpy(x, xt, n * sizeof *x);
        memcpy(xT, xTt, n * sizeof *x);
        memcpy(M, Mt, n * n * sizeof *M);
        res = rt;
        ok = res <= o->newton_tol;
    }
    memcpy(orb->x0, x, n * sizeof *x);
    memcpy(orb->M, M, n * n * sizeof *M);
    orb->iterations = it;
    orb->residual = res;
    if (st != RBS_OK)
        return st;
    st = rbs_periodic_multipliers(M, n, orb->mu_re, orb->mu_im, &orb->max_abs, &orb->crit_arg, err);
    if (st != RBS_OK)
        return st;
    if (!ok)
        return rbs_error_set(err, RBS_ENUMERIC, "periodic orbit at parameter %g: Newton stopped at residual %.3g "
                             "after %u iterations (target %.3g)", p->param, res, it, o->newton_tol);
    return RBS_OK;
}

const char *rbs_bif_name(int type)
{
    const char *s = rbs_names_name(RBS_NAMES_BIF, type);
    return strcmp(s, "unknown") ? s : rbs_names_name(RBS_NAMES_BIF, RBS_BIF_NONE);
}

int rbs_periodic_classify(double mu_re, double mu_im, double arg_tol)
{
    const double a = fabs(atan2(mu_im, mu_re));
    if (!isfinite(a))
        return RBS_BIF_NONE;
    if (a > arg_tol && a < M_PI - arg_tol)
        return RBS_BIF_NEIMARK_SACKER;
    return mu_re < 0.0 ? RBS_BIF_PERIOD_DOUBLING : RBS_BIF_FOLD;
}

int rbs_periodic_locate(rbs_periodic *p, const rbs_periodic_opts *o, double pa, const double *xa, double pb,
                        const double *xb, double ptol, rbs_periodic_crossing *out, rbs_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(ptol > 0.0) || !isfinite(pa) || !isfinite(pb) || pa == pb)
        return rbs_error_set(err, RBS_EINVAL, "locate: need distinct finite ends (%g, %g) and tolerance %g > 0",
                             pa, pb, ptol);
    int st = rbs_periodic_set_param(p, pa, err);
    if (st == RBS_OK)
        st = rbs_periodic_solve(p, o, xa, &out->stable, err);
    out->nfev += out->stable.nfev;
    if (st == RBS_OK)
        st = rbs_periodic_set_param(p, pb, err);
    if (st == RBS_OK)
        st = rbs_periodic_solve(p, o, xb, &out->unstable, err);
    out->nfev += out->unstable.nfev;
    out->solves = 2;
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "locate");
    return rbs_pd_locate_between(p, o, ptol, out, err);
}

/* The bracketing loop of rbs_periodic_locate from the solved orbits out->stable, out->unstable (at o's
 * tolerance); adds to out->nfev and out->solves. */
int rbs_pd_locate_between(rbs_periodic *p, const rbs_periodic_opts *o, double ptol, rbs_periodic_crossing *out,
                          rbs_error *err)
{
    rbs_periodic_orbit *oa = &out->stable, *ob = &out->unstable, cur;
    int st;
    double ga = oa->max_abs - 1.0, gb = ob->max_abs - 1.0;
    if (!(ga < 0.0 && gb > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "locate: max |mu| = %.9g at %g and %.9g at %g do not bracket 1",
                             oa->max_abs, oa->param, ob->max_abs, ob->param);
    int side = 0;
    double width_before = fabs(ob->param - oa->param);
    for (unsigned k = 0; fabs(ob->param - oa->param) > ptol; k++) {
        if (k >= 200)
            return rbs_error_set(err, RBS_ENUMERIC, "locate: no convergence in 200 steps (bracket %g)",
                                 fabs(ob->param - oa->param));
        const double a = oa->param, b = ob->param, w = fabs(b - a);
        double c = (a * gb - b * ga) / (gb - ga);
        if (k % 3 == 2) { /* safeguard: the bracket must halve every three steps */
            if (w > 0.5 * width_before)
                c = 0.5 * (a + b);
            width_before = w;
        }
        /* keep c at least 0.45 ptol inside the bracket, so a one-sided approach still closes it */
        const double lo = fmin(a, b), hi = fmax(a, b), d = fmin(0.45 * ptol, 0.25 * w);
        c = fmin(fmax(c, lo + d), hi - d);
        if (!isfinite(c))
            c = 0.5 * (a + b);
        const rbs_periodic_orbit *near = fabs(c - a) <= fabs(c - b) ? oa : ob;
        st = rbs_periodic_set_param(p, c, err);
        if (st == RBS_OK)
            st = rbs_periodic_solve(p, o, near->x0, &cur, err);
        out->nfev += cur.nfev;
        out->solves++;
        if (st != RBS_OK)
            return rbs_error_prefix(err, st, "locate at %g", c);
        const double gc = cur.max_abs - 1.0;
        if (gc > 0.0) {
            *ob = cur;
            gb = gc;
            if (side == -1)
                ga *= 0.5;
            side = -1;
        } else {
            *oa = cur;
            ga = gc;
            if (side == +1)
                gb *= 0.5;
            side = +1;
        }
    }
    out->param = 0.5 * (oa->param + ob->param);
    out->bracket = fabs(ob->param - oa->param);
    out->mu_re = ob->mu_re[0];
    out->mu_im = fabs(ob->mu_im[0]);
    out->mu_abs = ob->max_abs;
    out->ratio = fabs(atan2(out->mu_im, out->mu_re)) / (2.0 * M_PI);
    out->type = rbs_periodic_classify(out->mu_re, out->mu_im, 1e-6);
    return RBS_OK;
}

int rbs_periodic_tolerance_check(rbs_periodic *p, const rbs_periodic_opts *o, const rbs_periodic_crossing *cr,
                                 double widen, double tol_b, double ptol, rbs_periodic_tolcheck *out, rbs_error *err)
{
    memset(out, 0, sizeof *out);
    out->speed_a = out->speed_b = out->bracket = NAN;
    if (!(widen > 0.0) || !(tol_b > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "tolerance check: widen %g and tol_b %g must be > 0", widen, tol_b);
    const rbs_periodic_orbit *a = &cr->stable, *b = &cr->unstable;
    const double dir = b->param > a->param ? 1.0 : -1.0;
    const double pa = a->param - dir * widen, pb = b->param + dir * widen;
    rbs_periodic_opts ob = *o;
    ob.tolerance = tol_b;
    out->tol_a = o->tolerance;
    out->tol_b = tol_b;
    /* at tol_a cr's final bracket (solved at o's tolerance) brackets: narrow it on; at tol_b from the widened
     * ends (the crossing moves with the tolerance, so cr's ends need not bracket there) */
    rbs_periodic_crossing ca, cb;
    memset(&ca, 0, sizeof ca);
    ca.stable = *a;
    ca.unstable = *b;
    int st = rbs_pd_locate_between(p, o, ptol, &ca, err);
    out->nfev += ca.nfev;
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "tolerance check at tolerance %g", o->tolerance);
    st = rbs_periodic_locate(p, &ob, pa, a->x0, pb, b->x0, ptol, &cb, err);
    out->nfev += cb.nfev;
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "tolerance check at tolerance %g", tol_b);
    out->speed_a = ca.param;
    out->speed_b = cb.param;
    out->bracket = fmax(ca.bracket, cb.bracket);
    return RBS_OK;
}

const char *rbs_crit_name(int kind)
{
    const char *s = rbs_names_name(RBS_NAMES_CRIT, kind);
    return strcmp(s, "unknown") ? s : rbs_names_name(RBS_NAMES_CRIT, RBS_CRIT_UNDETERMINED);
}

int rbs_periodic_criticality_of(double pc, const double *pv, const double *amp, size_t n, double noise_amp,
                                double p_return, double hyst_tol, rbs_periodic_criticality *out,
                                rbs_error *err)
{
    memset(out, 0, sizeof *out);
    out->kind = RBS_CRIT_UNDETERMINED;
    out->jump = NAN;
    out->slope = NAN;
    if (!isfinite(pc) || !(noise_amp >= 0.0) || !(hyst_tol >= 0.0))
        return rbs_error_set(err, RBS_EINVAL, "criticality: pc = %g, noise %g, hysteresis tolerance %g", pc,
                             noise_amp, hyst_tol);
    for (size_t i = 0; i < n; i++) {
        if (!(pv[i] > pc) || !isfinite(pv[i]) || !(amp[i] >= 0.0) || !isfinite(amp[i]))
            return rbs_error_set(err, RBS_EINVAL, "criticality: point %zu (p = %g, amplitude %g) must have p > pc "
                                 "= %g and a finite amplitude >= 0", i, pv[i], amp[i], pc);
        if (i > 0 && !(pv[i] > pv[i - 1]))
            return rbs_error_set(err, RBS_EINVAL, "criticality: parameters must ascend (point %zu)", i);
    }
    /* least squares a² = α + β (p − pc) on the first (up to) three points above the noise */
    double sx = 0, sy = 0, sxx = 0, sxy = 0, a_first = 0.0;
    size_t m = 0;
    for (size_t i = 0; i < n && m < 3; i++) {
        if (!(amp[i] > noise_amp))
            continue;
        const double x = pv[i] - pc, y = amp[i] * amp[i];
        if (m == 0)
            a_first = amp[i];
        sx += x, sy += y, sxx += x * x, sxy += x * y;
        m++;
    }
    out->used = m;
    int hyst = 0;
    if (isfinite(p_return) && p_return < pc) {
        out->hysteresis = pc - p_return;
        hyst = out->hysteresis > hyst_tol;
    }
    if (m >= 2) {
        const double den = (double)m * sxx - sx * sx;
        const double beta = den != 0.0 ? ((double)m * sxy - sx * sy) / den : NAN;
        const double alpha = (sy - beta * sx) / (double)m;
        out->slope = beta;
        out->jump = fmax(alpha, 0.0) / (a_first * a_first);
    } else if (m == 1) {
        out->jump = NAN; /* one point cannot tell a √ law from a jump */
    }
    if (hyst || (isfinite(out->jump) && out->jump > 0.5))
        out->kind = RBS_CRIT_SUBCRITICAL;
    else if (m >= 2 && isfinite(out->jump) && out->slope > 0.0)
        out->kind = RBS_CRIT_SUPERCRITICAL;
    return RBS_OK;
}

int rbs_periodic_line_order(rbs_periodic *p, const rbs_periodic_opts *o, const rbs_periodic_orbit *orb,
                            size_t comp, double *order, double *share, rbs_error *err)
{
    int st = check_opts(p, o, err);
    if (st != RBS_OK)
        return st;
    const size_t n = p->n;
    if (comp >= n)
        return rbs_error_set(err, RBS_EINVAL, "line order: component %zu, allowed 0 .. %zu", comp, n - 1);
    if (orb->period_n < 1 || orb->period_n > RBS_PERIODIC_MAXN)
        return rbs_error_set(err, RBS_EINVAL, "line order: period_n = %u", orb->period_n);
    /* right eigenvectors of M; the critical eigenvalue: largest modulus, imaginary part >= 0 */
    double A[NM * NM], wr[NM], wi[NM], vr[NM * NM];
    memcpy(A, orb->M, n * n * sizeof *A);
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', (lapack_int)n, A, (lapack_int)n, wr, wi, NULL, 1,
                                    vr, (lapack_int)n);
    if (info != 0)
        return rbs_error_set(err, RBS_ENUMERIC, "line order: LAPACKE_dgeev failed (info %d)", (int)info);
    size_t c = 0;
    for (size_t i = 1; i < n; i++) {
        const double ai = hypot(wr[i], wi[i]), ac = hypot(wr[c], wi[c]);
        if (ai > ac * (1.0 + 1e-12) || (fabs(ai - ac) <= 1e-12 * ac && wi[i] > wi[c]))
            c = i;
    }
    /* eigenvector: column c (real) or columns c, c+1 = re, im (LAPACK stores the +im member first) */
    double vre[NM], vim[NM];
    for (size_t k = 0; k < n; k++) {
        vre[k] = vr[k * n + c];
        vim[k] = 0.0;
    }
    if (wi[c] != 0.0) {
        const int first = c + 1 < n && wi[c] > 0.0; /* (c, c+1) pair with +im first */
        const size_t c0 = first ? c : c - 1;
        for (size_t k = 0; k < n; k++) {
            vre[k] = vr[k * n + c0];
            vim[k] = vr[k * n + c0 + 1] * (first ? 1.0 : -1.0);
        }
    }
    const unsigned nper = orb->period_n;
    const size_t N = (size_t)LINE_SPR * nper;
    const double tend = (double)nper * p->period, dt = tend / (double)N;
    /* one shot from the orbit, sampling row comp of Φ at t_j = j dt, j = 0 .. N−1 */
    st = start_shot(p, o->tolerance, orb->x0, 1, err);
    size_t j = 0;
    while (st == RBS_OK) {
        while (j < N && (double)j * dt <= rbs_integrator_t(p->it)) {
            rbs_integrator_dense(p->it, (double)j * dt, n + comp * n, n, p->rows + j * n);
            j++;
        }
        if (j >= N || rbs_integrator_t(p->it) >= tend)
            break;
        st = aug_step(p, tend, nper, err);
    }
    if (st != RBS_OK)
        return st;
    /* p(t) = e^{−λt} Φ_comp(t) v; Fourier weights over k */
    const double mu_abs = hypot(wr[c], wi[c]), arg = atan2(wi[c], wr[c]);
    const double sig = log(mu_abs) / tend, om = arg / tend;
    const long K = (long)N / 2;
    double best = -1.0, total = 0.0, best_order = 0.0;
    for (long k = -K; k < K; k++) {
        double sr = 0.0, si = 0.0;
        for (size_t q = 0; q < N; q++) {
            const double t = (double)q * dt;
            const double *row = p->rows + q * n;
            double dr = 0.0, di = 0.0;
            for (size_t m = 0; m < n; m++) {
                dr += row[m] * vre[m];
                di += row[m] * vim[m];
            }
            /* multiply by e^{−σt} e^{−i(ω + 2πk/(nT)) t} */
            const double ph = -(om + 2.0 * M_PI * (double)k / tend) * t, e = exp(-sig * t);
            const double cr = cos(ph) * e, ci = sin(ph) * e;
            sr += dr * cr - di * ci;
            si += dr * ci + di * cr;
        }
        const double wgt = hypot(sr, si);
        total += wgt;
        if (wgt > best) {
            best = wgt;
            best_order = fabs(arg / (2.0 * M_PI) + (double)k) / (double)nper;
        }
    }
    *order = best_order;
    if (share)
        *share = total > 0.0 ? best / total : 0.0;
    return RBS_OK;
}

