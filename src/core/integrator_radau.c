/* integrator_radau.c — the 3-stage Radau IIA implicit Runge–Kutta method (order 5, stage order 3, L-stable,
 * stiffly accurate) as the integrator's second stiff method (rbs_ode_opts.stiff_method = RBS_STIFF_RADAU),
 * after Hairer & Wanner, Solving ODEs II, §IV.8, and their code RADAU5 (RADCOR, DECOMR/DECOMC, SLVRAD,
 * ESTRAD, CONTR5). A file of its own (private header rbs/integrator_radau.h) so that integrator.c stays
 * below 1200 lines; it shares the integrator's workspace struct, J (rbs_ode_opts.jac), the tolerances,
 * the stats and the dense-output coefficients rc.
 *
 * Method. The stage increments Z_i = Y_i − y (c = (4 − √6)/10, (4 + √6)/10, 1) solve Z = h (A ⊗ I) F(Z);
 * with T⁻¹A⁻¹T = diag(γ, [α −β; β α]) the simplified Newton iteration on W = (T⁻¹ ⊗ I) Z needs one real
 * matrix γ/h I − J and one complex (α + iβ)/h I − J, factored once per Jacobian or step-size change
 * (LAPACK dgetf2/zgetf2 and inverted by dgetri/zgetri, so the solves are m×m products; all on the
 * workspace's arrays, no allocation). For a second-order system (rbs_ode_opts.second_order, J = [0 I; A B])
 * both reduce to m×m as RADAU5's IJOB = 11 (M1 = M2 = m): (cI − B − A/c) x_v = r_v + A r_q / c,
 * x_q = (r_q + x_v) / c. Starting values from the previous step's collocation polynomial (zero after a
 * reset or a switch); Newton's contraction θ, its rate test (a predicted error above fnewt after the
 * remaining iterations shrinks the step), the stopping test faccon·‖ΔW‖ <= fnewt, at most 7 iterations.
 * fnewt = 0.01 in the norm of the user's tolerances, a third of what RADAU5's choice amounts to there (see
 * rad_fnewt: its Newton error would dominate the whip's global error). Error estimate: RADAU5's
 * (γ₀ h)⁻¹-filtered (γ/h I − J)⁻¹ (f(y) + (e₁Z₁ + e₂Z₂ + e₃Z₃)/h), filtered a second time through f on the
 * first step and after a rejection when it is >= 1; its norm against atol + rtol |y| (RADAU5's SCAL, the
 * user's tolerances untransformed: stricter than RADAU5 at the same nominal tolerance, see doc/method.md
 * §4), divided by rbs_ode_opts.stiff_tol's factor. Step control: err^(1/4) with RADAU5's safety
 * min(0.9, 0.9 (1 + 2 nit)/(newt + 2 nit)), factors 1/8 .. 5, Gustafsson's predictive controller; J kept
 * while Newton converges fast (θ <= 0.001), and h with its LU too where 1 <= hnew/h < 1.2.
 * Dense output: the collocation polynomial (a cubic through y and the three stage values), written in the
 * integrator's form r0 + θ r1 + θ(1 − θ)(r2 + θ r3) (r4 = 0). Unlike Dormand–Prince's it is not
 * Hermite: its slope at θ = 0 is not h f(y) (at θ = 1 it is h f(Y₃) of the last Newton iterate only). */
#include "rbs/integrator_radau.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* RADAU5's coefficients (its CONRA5 and RADCOR): nodes, the error estimate's e_i/γ₀, the transformation
 * T, T⁻¹ (T32 = 1, T33 = 0), and γ = 1/u1, α ± iβ the eigenvalues of A⁻¹ */
#define SQ6 2.449489742783178098197284
static const double rc1 = (4.0 - SQ6) / 10.0, rc2 = (4.0 + SQ6) / 10.0;
static const double dd1 = -(13.0 + 7.0 * SQ6) / 3.0, dd2 = (-13.0 + 7.0 * SQ6) / 3.0, dd3 = -1.0 / 3.0;
static const double t11 = 9.1232394870892942792e-02, t12 = -0.14125529502095420843,
                    t13 = -3.0029194105147424492e-02, t21 = 0.24171793270710701896, t22 = 0.20412935229379993199,
                    t23 = 0.38294211275726193779, t31 = 0.96604818261509293619;
static const double ti11 = 4.3255798900631553510, ti12 = 0.33919925181580986954, ti13 = 0.54177053993587487119,
                    ti21 = -4.1787185915519047273, ti22 = -0.32768282076106238708,
                    ti23 = 0.47662355450055045196, ti31 = -0.50287263494578687595, ti32 = 2.5719269498556054292,
                    ti33 = -0.59603920482822492497;
#define RAD_NIT 7       /* Newton iterations at most */
#define RAD_THET 0.001  /* keep J while Newton's contraction is below this */
#define RAD_SAFE 0.9
#define RAD_FACL 5.0    /* hnew/h >= 1/5 */
#define RAD_FACR 0.125  /* hnew/h <= 8 */

/* γ, α, β (RADAU5: u1 = (6 + 81^(1/3) − 9^(1/3))/30, alph, beta over cno, u1 → 1/u1) */
static void rad_eig(double *gam, double *alp, double *bet)
{
    const double c81 = cbrt(81.0), c9 = cbrt(9.0);
    const double u1 = (6.0 + c81 - c9) / 30.0;
    const double a = (12.0 - c81 + c9) / 60.0, b = (c81 + c9) * sqrt(3.0) / 60.0, cno = a * a + b * b;
    *gam = 1.0 / u1;
    *alp = a / cno;
    *bet = b / cno;
}

int rbs_integrator_radau_alloc(rbs_radau *r, size_t n)
{
    memset(r, 0, sizeof *r);
    r->blk = calloc(11 * n + 2 * n * n, sizeof *r->blk);
    r->e2 = calloc(2 * n * n, sizeof *r->e2);
    r->piv1 = calloc(2 * n, sizeof *r->piv1);
    if (!r->blk || !r->e2 || !r->piv1) {
        rbs_integrator_radau_free(r);
        return RBS_ENOMEM;
    }
    double *p = r->blk;
    double **a[] = {&r->z1, &r->z2, &r->z3, &r->f1, &r->f2, &r->f3, &r->cont, &r->c1, &r->c2, &r->c3, &r->scal};
    for (size_t k = 0; k < sizeof a / sizeof a[0]; k++, p += n)
        *a[k] = p;
    r->e1 = p; /* m×m, and dgetri's work behind it (n×n) */
    r->piv2 = r->piv1 + n;
    return RBS_OK;
}

void rbs_integrator_radau_free(rbs_radau *r)
{
    if (!r)
        return;
    free(r->blk);
    free(r->e2);
    free(r->piv1);
    r->blk = NULL, r->e2 = NULL, r->piv1 = r->piv2 = NULL;
}

/* Newton's stopping accuracy in the norm of the tolerances: 0.01 (the iteration's error 1 % of the tolerance).
 * RADAU5's own, max(10 ε / rtol', min(0.03, √rtol')) at its internal rtol' = 0.1 rtol^(2/3), is 0.03 in this
 * norm at rtol 1e-8; on paper-geometry's whip (tests/test_sim.c, 720 rad/s) the Newton error then dominates:
 * Poincaré points 5.5e-8 C from the 1e-10 answer and the period-2 orbit's points repeating only to 1.3e-8 C,
 * against 7e-9 and 2.8e-9 C at 0.01 for 14 % more work (doc/method.md §4). */
static double rad_fnewt(double rtol)
{
    const double eps = 2.220446049250313e-16;
    return fmax(10.0 * eps / rtol, 0.01);
}

void rbs_integrator_radau_start(rbs_integrator *it)
{
    rbs_radau *r = &it->rad;
    r->first = 1;
    r->reject = 0;
    r->caljac = 0;
    r->dec_ok = 0;
    r->faccon = 1.0;
    r->theta = RAD_THET;
    r->nacc = 0;
    r->hacc = r->erracc = 0.0;
    rad_eig(&r->gam, &r->alp, &r->bet);
    r->fnewt = rad_fnewt(it->o.fixed_h > 0.0 ? 1e-10 : it->o.rtol);
    r->hold = 0.0;
    it->need_jac = 1;
}

/* The m×m column-major matrix a replaced by its inverse: LU with partial pivoting and the inverse from it
 * (LAPACK dgetf2 + dgetri, zgetf2 + zgetri, the _work calls on the workspace: no allocation; work holds m×m
 * entries), so that each of the step's solves is one m×m product, as in the Rosenbrock method. At m = 6
 * this is cheaper than dgetrf + dgetrs per solve (callgrind, doc/method.md §4). Returns LAPACK's info: 0, or
 * k + 1 when U(k, k) is 0. */
static int lu_real(double *a, size_t m, lapack_int *piv, double *work)
{
    const lapack_int mm = (lapack_int)m;
    lapack_int info = LAPACKE_dgetf2_work(LAPACK_COL_MAJOR, mm, mm, a, mm, piv);
    if (info == 0)
        info = LAPACKE_dgetri_work(LAPACK_COL_MAJOR, mm, a, mm, piv, work, mm * mm);
    return (int)info;
}

static int lu_complex(double complex *a, size_t m, lapack_int *piv, double complex *work)
{
    const lapack_int mm = (lapack_int)m;
    lapack_int info = LAPACKE_zgetf2_work(LAPACK_COL_MAJOR, mm, mm, a, mm, piv);
    if (info == 0)
        info = LAPACKE_zgetri_work(LAPACK_COL_MAJOR, mm, a, mm, piv, work, mm * mm);
    return (int)info;
}

/* b = a b with lu_real's inverse a */
static void lus_real(const double *a, size_t m, double *b)
{
    double w[RBS_INTEG_ROS_NMAX];
    for (size_t i = 0; i < m; i++) {
        double s = 0.0;
        for (size_t j = 0; j < m; j++)
            s += a[j * m + i] * b[j];
        w[i] = s;
    }
    memcpy(b, w, m * sizeof *b);
}

static void lus_complex(const double complex *a, size_t m, double complex *b)
{
    double complex w[RBS_INTEG_ROS_NMAX];
    for (size_t i = 0; i < m; i++) {
        double complex s = 0.0;
        for (size_t j = 0; j < m; j++)
            s += a[j * m + i] * b[j];
        w[i] = s;
    }
    memcpy(b, w, m * sizeof *b);
}

/* E1 = γ/h I − J (or the reduced γ/h I − B − A h/γ), LU-factored in place; non-zero when singular. */
static int rad_dec_real(rbs_integrator *it, double fac)
{
    const size_t n = it->n, m = it->m;
    const double *J = it->J;
    double *E = it->rad.e1;
    if (m != n) {
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < m; i++)
                E[j * m + i] = -J[(m + i) * n + m + j] - J[(m + i) * n + j] / fac + (i == j ? fac : 0.0);
    } else {
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                E[j * n + i] = -J[i * n + j] + (i == j ? fac : 0.0);
    }
    it->st.nrdec++;
    return lu_real(E, m, it->rad.piv1, E + n * n);
}

/* E2 = c I − J, c = (α + iβ)/h (or the reduced c I − B − A/c), LU-factored in place. */
static int rad_dec_complex(rbs_integrator *it, double complex c)
{
    const size_t n = it->n, m = it->m;
    const double *J = it->J;
    double complex *E = it->rad.e2;
    if (m != n) {
        const double complex ci = 1.0 / c;
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < m; i++)
                E[j * m + i] = -J[(m + i) * n + m + j] - J[(m + i) * n + j] * ci + (i == j ? c : 0.0);
    } else {
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                E[j * n + i] = -J[i * n + j] + (i == j ? c : 0.0);
    }
    it->st.ncdec++;
    return lu_complex(E, m, it->rad.piv2, E + n * n);
}

/* x = (fac I − J)⁻¹ x in place (with rad_dec_real's factors). */
static void rad_sol_real(rbs_integrator *it, double fac, double *x)
{
    const size_t n = it->n, m = it->m;
    const double *J = it->J;
    it->st.nrsol++;
    if (m == n) {
        lus_real(it->rad.e1, n, x);
        return;
    }
    /* v-part: r_v + A r_q / c, solved; then q = (r_q + v) / c */
    for (size_t i = 0; i < m; i++) {
        double s = 0.0;
        for (size_t j = 0; j < m; j++)
            s += J[(m + i) * n + j] * x[j];
        x[m + i] += s / fac;
    }
    lus_real(it->rad.e1, m, x + m);
    for (size_t i = 0; i < m; i++)
        x[i] = (x[i] + x[m + i]) / fac;
}

/* (xr + i xi) = (c I − J)⁻¹ (xr + i xi) in place (with rad_dec_complex's factors). */
static void rad_sol_complex(rbs_integrator *it, double complex c, double *xr, double *xi)
{
    const size_t n = it->n, m = it->m;
    const double *J = it->J;
    double complex b[RBS_INTEG_ROS_NMAX];
    it->st.ncsol++;
    if (m == n) {
        for (size_t i = 0; i < n; i++)
            b[i] = xr[i] + I * xi[i];
        lus_complex(it->rad.e2, n, b);
        for (size_t i = 0; i < n; i++)
            xr[i] = creal(b[i]), xi[i] = cimag(b[i]);
        return;
    }
    const double complex ci = 1.0 / c;
    for (size_t i = 0; i < m; i++) {
        double sr = 0.0, si = 0.0;
        for (size_t j = 0; j < m; j++) {
            sr += J[(m + i) * n + j] * xr[j];
            si += J[(m + i) * n + j] * xi[j];
        }
        b[i] = xr[m + i] + I * xi[m + i] + (sr + I * si) * ci;
    }
    lus_complex(it->rad.e2, m, b);
    for (size_t i = 0; i < m; i++) {
        xr[m + i] = creal(b[i]), xi[m + i] = cimag(b[i]);
        const double complex q = (xr[i] + I * xi[i] + b[i]) * ci;
        xr[i] = creal(q), xi[i] = cimag(q);
    }
}

static double rad_norm(size_t n, const double *x, const double *scal)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double e = x[i] / scal[i];
        s += e * e;
    }
    return s;
}

/* The three stage right-hand sides at y + Z_i into z1..z3 (overwritten); non-zero when the RHS refused. */
static int rad_rhs(rbs_integrator *it, double h)
{
    rbs_radau *r = &it->rad;
    const size_t n = it->n;
    double *zz[3] = {r->z1, r->z2, r->z3};
    const double cc[3] = {rc1, rc2, 1.0};
    it->st.nfev += 3;
    for (int k = 0; k < 3; k++) {
        for (size_t i = 0; i < n; i++)
            r->cont[i] = it->y[i] + zz[k][i];
        if (it->f(it->t + cc[k] * h, r->cont, zz[k], it->ctx))
            return 1;
    }
    return 0;
}

/* A rejected attempt: counted, the next attempt's step hnext, the rejection remembered (the next error
 * estimate is filtered again) and a fresh Jacobian unless this one was just computed. */
static void rad_reject(rbs_integrator *it, double hnext)
{
    it->st.nreject++;
    it->h = hnext;
    it->rad.reject = 1;
    if (!it->rad.caljac)
        it->need_jac = 1;
}

/* The RHS refused 30 states in a row: the run ends as RBS_INTEG_DOMAIN. */
static int rad_refused(rbs_integrator *it, rbs_error *err)
{
    it->st.nreject++;
    return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: state left the model's range at t = %.6g s", it->t);
}

/* The error estimate of the converged stages (RADAU5's ESTRAD, full or second-order); -1 when the RHS
 * refused the filtering's state. fac = γ/h. */
static double rad_error(rbs_integrator *it, double h, double fac)
{
    rbs_radau *r = &it->rad;
    const size_t n = it->n;
    const double hee1 = dd1 / h, hee2 = dd2 / h, hee3 = dd3 / h;
    for (size_t i = 0; i < n; i++) {
        r->f2[i] = hee1 * r->z1[i] + hee2 * r->z2[i] + hee3 * r->z3[i];
        r->cont[i] = r->f2[i] + it->k1[i];
    }
    rad_sol_real(it, fac, r->cont);
    double err = fmax(sqrt(rad_norm(n, r->cont, r->scal) / (double)n), 1e-10);
    if (err < 1.0 || !(r->first || r->reject))
        return err;
    for (size_t i = 0; i < n; i++)
        r->cont[i] += it->y[i];
    it->st.nfev++;
    if (it->f(it->t, r->cont, r->f1, it->ctx))
        return -1.0;
    for (size_t i = 0; i < n; i++)
        r->cont[i] = r->f1[i] + r->f2[i];
    rad_sol_real(it, fac, r->cont);
    return fmax(sqrt(rad_norm(n, r->cont, r->scal) / (double)n), 1e-10);
}

int rbs_integrator_radau_step(rbs_integrator *it, double t_limit, double *h_taken, rbs_error *err)
{
    rbs_radau *r = &it->rad;
    const size_t n = it->n, np = it->np;
    const int fixed = it->o.fixed_h > 0.0;
    const double gam = r->gam, alp = r->alp, bet = r->bet, fnewt = r->fnewt, cfac = RAD_SAFE * (1 + 2 * RAD_NIT);
    const double c1m1 = rc1 - 1.0, c2m1 = rc2 - 1.0, c1mc2 = rc1 - rc2;
    int domain_fail = 0, nan_fail = 0, nsing = 0;
    /* Newton's (and the error test's) scale; fixed steps, which have no tolerances, iterate to 1e-10 */
    for (size_t i = 0; i < n; i++)
        r->scal[i] = fixed ? 1e-10 * (1.0 + fabs(it->y[i])) : it->atol[i] + it->o.rtol * fabs(it->y[i]);
    for (;;) {
        if (it->o.cancel && (it->st.naccept + it->st.nreject) % RBS_INTEG_CANCEL_EVERY == 0 && *it->o.cancel)
            return rbs_error_set(err, RBS_EINTR, "interrupted at t = %.6g s", it->t);
        if (it->need_jac) {
            double *ft = it->ft; /* ∂f/∂t: not used by the collocation method */
            if (it->o.jac(it->t, it->y, it->J, ft, it->ctx))
                return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: Jacobian refused the state at t = %.6g s",
                                     it->t);
            it->st.njac++;
            it->need_jac = 0;
            r->caljac = 1;
            r->dec_ok = 0;
        }
        double h;
        int last;
        const int hs = rbs_integrator_step_size(it, t_limit, domain_fail, &h, &last, err);
        if (hs != RBS_OK)
            return hs;
        const double fac1 = gam / h;
        const double complex cn = (alp + I * bet) / h;
        if (!r->dec_ok || h != r->dec_h) {
            if (rad_dec_real(it, fac1) != 0 || rad_dec_complex(it, cn) != 0) {
                /* singular: a shorter step moves the shifts away from J's spectrum */
                it->st.nreject++;
                r->dec_ok = 0;
                if (++nsing >= 5)
                    return rbs_error_set(err, RBS_ENUMERIC, "integrator: singular Radau matrix at t = %.6g s", it->t);
                it->h = 0.5 * h;
                r->reject = 1;
                if (!r->caljac)
                    it->need_jac = 1;
                continue;
            }
            r->dec_ok = 1;
            r->dec_h = h;
        }
        /* starting values: the last step's collocation polynomial, extrapolated */
        if (r->first) {
            memset(r->z1, 0, n * sizeof *r->z1), memset(r->z2, 0, n * sizeof *r->z2);
            memset(r->z3, 0, n * sizeof *r->z3), memset(r->f1, 0, n * sizeof *r->f1);
            memset(r->f2, 0, n * sizeof *r->f2), memset(r->f3, 0, n * sizeof *r->f3);
        } else {
            const double c3q = h / r->hold, c1q = rc1 * c3q, c2q = rc2 * c3q;
            for (size_t i = 0; i < n; i++) {
                const double ak1 = r->c1[i], ak2 = r->c2[i], ak3 = r->c3[i];
                const double z1i = c1q * (ak1 + (c1q - c2m1) * (ak2 + (c1q - c1m1) * ak3));
                const double z2i = c2q * (ak1 + (c2q - c2m1) * (ak2 + (c2q - c1m1) * ak3));
                const double z3i = c3q * (ak1 + (c3q - c2m1) * (ak2 + (c3q - c1m1) * ak3));
                r->z1[i] = z1i, r->z2[i] = z2i, r->z3[i] = z3i;
                r->f1[i] = ti11 * z1i + ti12 * z2i + ti13 * z3i;
                r->f2[i] = ti21 * z1i + ti22 * z2i + ti23 * z3i;
                r->f3[i] = ti31 * z1i + ti32 * z2i + ti33 * z3i;
            }
        }
        /* the simplified Newton iteration */
        int newt = 0, refused = 0, redo = 0; /* redo: 1 shrink h (slow Newton), 2 halve h (diverged) */
        double dynold = 0.0, thqold = 0.0;
        r->faccon = pow(fmax(r->faccon, 2.220446049250313e-16), 0.8);
        r->theta = RAD_THET;
        for (;;) {
            if (newt >= RAD_NIT) {
                redo = 2;
                break;
            }
            if (rad_rhs(it, h)) {
                refused = 1;
                break;
            }
            for (size_t i = 0; i < n; i++) {
                const double a1 = r->z1[i], a2 = r->z2[i], a3 = r->z3[i];
                /* the transformed right-hand side minus the shifted current W (RADAU5's SLVRAD) */
                r->z1[i] = ti11 * a1 + ti12 * a2 + ti13 * a3 - r->f1[i] * fac1;
                const double s2 = ti21 * a1 + ti22 * a2 + ti23 * a3, s3 = ti31 * a1 + ti32 * a2 + ti33 * a3;
                const double an = creal(cn), bn = cimag(cn);
                r->z2[i] = s2 - r->f2[i] * an + r->f3[i] * bn;
                r->z3[i] = s3 - r->f3[i] * an - r->f2[i] * bn;
            }
            rad_sol_real(it, fac1, r->z1);
            rad_sol_complex(it, cn, r->z2, r->z3);
            newt++;
            it->st.nnewt++;
            const double dyno =
                sqrt((rad_norm(n, r->z1, r->scal) + rad_norm(n, r->z2, r->scal) + rad_norm(n, r->z3, r->scal)) /
                     (double)(3 * n));
            if (!isfinite(dyno)) {
                redo = 2;
                break;
            }
            if (newt > 1 && newt < RAD_NIT) {
                const double thq = dyno / dynold;
                r->theta = newt == 2 ? thq : sqrt(thq * thqold);
                thqold = thq;
                if (r->theta < 0.99) {
                    r->faccon = r->theta / (1.0 - r->theta);
                    const double dyth = r->faccon * dyno * pow(r->theta, (double)(RAD_NIT - 1 - newt)) / fnewt;
                    if (dyth >= 1.0) { /* would not converge in the iterations left: a shorter step */
                        const double qnewt = fmax(1e-4, fmin(20.0, dyth));
                        it->h = 0.8 * pow(qnewt, -1.0 / (4.0 + RAD_NIT - 1 - newt)) * h;
                        redo = 1;
                        break;
                    }
                } else {
                    redo = 2;
                    break;
                }
            }
            dynold = fmax(dyno, 2.220446049250313e-16);
            for (size_t i = 0; i < n; i++) {
                const double f1i = r->f1[i] + r->z1[i], f2i = r->f2[i] + r->z2[i], f3i = r->f3[i] + r->z3[i];
                r->f1[i] = f1i, r->f2[i] = f2i, r->f3[i] = f3i;
                r->z1[i] = t11 * f1i + t12 * f2i + t13 * f3i;
                r->z2[i] = t21 * f1i + t22 * f2i + t23 * f3i;
                r->z3[i] = t31 * f1i + f2i;
            }
            if (r->faccon * dyno <= fnewt)
                break;
        }
        double er = 0.0;
        if (!refused && !redo && !fixed) {
            er = rad_error(it, h, fac1);
            if (er < 0.0)
                refused = 1;
            else
                er /= it->ros_tolfac;
        }
        if (refused) {
            if (++domain_fail >= 30)
                return rad_refused(it, err);
            rad_reject(it, 0.25 * h);
            continue;
        }
        if (redo) { /* Newton too slow or diverging (RADAU5's label 78 / the rate test) */
            if (++nan_fail >= 30) {
                it->st.nreject++;
                return rbs_error_set(err, RBS_ENUMERIC, "integrator: Radau Newton iteration failed at t = %.6g s",
                                     it->t);
            }
            rad_reject(it, redo == 2 ? 0.5 * h : it->h);
            continue;
        }
        const double fac = fmin(RAD_SAFE, cfac / (double)(newt + 2 * RAD_NIT));
        double quot = fmax(RAD_FACR, fmin(RAD_FACL, pow(er, 0.25) / fac));
        double hnew = h / quot;
        if (!fixed && !(er < 1.0)) { /* rejected by the error test */
            rad_reject(it, r->first ? 0.1 * h : hnew);
            continue;
        }
        /* accepted: the new state, its f (the next step's f(y) and the switch back's FSAL) */
        for (size_t i = 0; i < n; i++)
            it->ynew[i] = it->y[i] + r->z3[i];
        it->st.nfev++;
        if (it->f(it->t + h, it->ynew, it->k7, it->ctx)) {
            if (++domain_fail >= 30)
                return rad_refused(it, err);
            rad_reject(it, 0.25 * h);
            continue;
        }
        r->nacc++;
        if (!fixed && r->nacc > 1) { /* Gustafsson's predictive controller */
            const double fg = fmax(RAD_FACR, fmin(RAD_FACL, (r->hacc / h) * pow(er * er / r->erracc, 0.25) / RAD_SAFE));
            quot = fmax(quot, fg);
            hnew = h / quot;
        }
        r->hacc = h;
        r->erracc = fmax(1e-2, er);
        /* the collocation polynomial (RADAU5's CONT) and the dense output r0 + θ r1 + θ(1 − θ)(r2 + θ r3) */
        double *rc = it->rc;
        for (size_t i = 0; i < n; i++) {
            const double z1i = r->z1[i], z2i = r->z2[i], z3i = r->z3[i];
            const double ak1 = (z2i - z3i) / c2m1, ak = (z1i - z2i) / c1mc2, acont3 = (ak - z1i / rc1) / rc2;
            const double ak2 = (ak - ak1) / c1m1, ak3 = ak2 - acont3;
            r->c1[i] = ak1, r->c2[i] = ak2, r->c3[i] = ak3;
            if (!it->o.no_dense) {
                rc[i] = it->y[i];
                rc[np + i] = it->ynew[i] - it->y[i];
                rc[2 * np + i] = -ak2 + (rc1 + rc2) * ak3;
                rc[3 * np + i] = -ak3;
                rc[4 * np + i] = 0.0;
            }
        }
        r->hold = h;
        r->first = 0;
        r->caljac = 0; /* J is now of the previous state */
        rbs_integrator_advance(it, last ? t_limit : it->t + h);
        it->st.nrad++;
        it->last_meth = 1;
        *h_taken = h;
        if (fixed) {
            it->h = it->o.fixed_h;
            it->need_jac = 1;
            return RBS_OK;
        }
        if (r->reject && hnew > h)
            hnew = h;
        r->reject = 0;
        const double qt = hnew / h;
        if (last) {
            it->h = hnew < it->h ? it->h : hnew;
            if (r->theta > RAD_THET)
                it->need_jac = 1;
        } else if (r->theta <= RAD_THET && qt >= 1.0 && qt < 1.2) {
            it->h = h; /* keep h, its LU and J */
        } else {
            it->h = hnew;
            if (r->theta > RAD_THET)
                it->need_jac = 1;
        }
        return RBS_OK;
    }
}
