/* integrator.c — explicit Runge–Kutta of Dormand & Prince, order 5(4) with FSAL, PI step-size control and
 * the continuous extension of Hairer, Nørsett & Wanner (Solving ODEs I, §II.5–6, code DOPRI5). Dense output
 * lets Poincaré samples fall exactly on t = 2πk/Ω and spectra get uniform samples (doc/method.md §4).
 * All work arrays are allocated in rbs_integrator_new; stepping never allocates. An optional stop flag
 * (rbs_ode_opts.cancel) is read every RBS_INTEG_CANCEL_EVERY step attempts, so a run whose steps have
 * become tiny still stops promptly.
 * The arrays are padded to an even length np (the padding entries stay 0, their tolerance 1) so that the
 * stage sums run over pairs of components with restrict-qualified arrays, which the compiler turns into
 * two-wide SIMD operations at -O2: the same operations in the same order per component, so the results are
 * bit for bit those of the plain loops.
 *
 * Stiff stretches (rbs_ode_opts.stiff): where the oil film of a journal near its wall adds a fast decaying
 * mode (an eigenvalue of ∂f/∂y of −3e6 1/s on paper-geometry's oil whip, 4000 per revolution), the explicit
 * method's step is held at its stability bound h|λ| ≈ 3.3 whatever the tolerance (thousands of steps per
 * revolution, few rejected). With RBS_STIFF_AUTO, Hairer's stiffness detection of DOPRI5 (h‖f(y₇) − f(y₆)‖ /
 * ‖y₇ − y₆‖ > 3.25 on 15 accepted steps, reset after 6 below) switches — where in addition the steps are
 * shorter than stiff_h — to the L-stable, stiffly accurate Rosenbrock method RODAS of order 4(3) with its
 * order-3 continuous extension (Hairer & Wanner, Solving ODEs II, §IV.7, code RODAS, coefficients METH = 1),
 * using the caller's analytic ∂f/∂y and ∂f/∂t: (I/(hγ) − J) k_i = f(t + c_i h, y + Σ a_ij k_j) + Σ (c_ij/h)
 * k_j + h d_i ∂f/∂t, one LU per step (LAPACK dgetrf/dgetrs, column-major _work calls: no allocation), and
 * for a second-order system the m×m reduction of RODAS's IJOB = 11 ((cI − B − A/c) v = r₂ + A r₁/c, q =
 * (r₁ + v)/c, c = 1/(hγ), J = [0 I; A B]). Step control of RODAS (err^(1/4), factors 1/6 .. 5, safety 0.9,
 * Gustafsson's predictive controller). It switches back to Dormand–Prince where a power-iteration estimate
 * ρ of J's spectral radius lets the explicit step 3/ρ exceed 1.5 stiff_h, or the Rosenbrock step is below
 * 1.6 × 3/ρ (a Rosenbrock step costs about 3 explicit ones, RBS_COST_*), on 10 accepted steps. A run that never detects stiffness takes exactly the steps of RBS_STIFF_OFF
 * (the detection only reads). The dense output of both methods is the same polynomial form (RODAS's
 * r4 = 0). rbs_ode_opts.stiff_method = RBS_STIFF_RADAU replaces RODAS on the stiff stretches (and with
 * RBS_STIFF_ALWAYS) by the 3-stage Radau IIA method of src/core/integrator_radau.c (same switching, Jacobian,
 * tolerances and dense-output form); the default RBS_STIFF_RODAS runs the code above bit for bit. */
#include "rbs/integrator.h"
#include "rbs/integrator_radau.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Dormand–Prince coefficients */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                    a65 = -5103.0 / 18656;
static const double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                    a76 = 11.0 / 84;
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                    e6 = 22.0 / 525, e7 = -1.0 / 40;
static const double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                    d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                    d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

/* RODAS (Hairer's RODAS, ROCOE METH = 1) in the transformed form of the code: stages k_i, a_ij for the stage
 * states, c_ij for the stage right-hand sides, gamma, the stage times c_i and the d_i of ∂f/∂t; the new
 * solution is y + a51 k1 + a52 k2 + a53 k3 + a54 k4 + k5 + k6 (k6 the error estimate), the dense output
 * y(θ) = (1 − θ) y0 + θ (y1 + (1 − θ)(r2 + θ r3)), r2 = Σ dd2j k_j, r3 = Σ dd3j k_j. */
#ifndef RBS_RODAS_METH
#define RBS_RODAS_METH 1
#endif
#if RBS_RODAS_METH == 1
static const double rg = 0.25, rc2 = 0.386, rc3 = 0.21, rc4 = 0.63;
static const double rd1 = 0.25, rd2 = -0.1043, rd3 = 0.1035, rd4 = -0.3620000000000023e-01;
static const double ra21 = 0.1544e+01, ra31 = 0.9466785280815826, ra32 = 0.2557011698983284,
                    ra41 = 0.3314825187068521e+01, ra42 = 0.2896124015972201e+01, ra43 = 0.9986419139977817,
                    ra51 = 0.1221224509226641e+01, ra52 = 0.6019134481288629e+01, ra53 = 0.1253708332932087e+02,
                    ra54 = -0.6878860361058950;
static const double rc21 = -0.56688e+01, rc31 = -0.2430093356833875e+01, rc32 = -0.2063599157091915,
                    rc41 = -0.1073529058151375, rc42 = -0.9594562251023355e+01, rc43 = -0.2047028614809616e+02,
                    rc51 = 0.7496443313967647e+01, rc52 = -0.1024680431464352e+02, rc53 = -0.3399990352819905e+02,
                    rc54 = 0.1170890893206160e+02, rc61 = 0.8083246795921522e+01, rc62 = -0.7981132988064893e+01,
                    rc63 = -0.3152159432874371e+02, rc64 = 0.1631930543123136e+02, rc65 = -0.6058818238834054e+01;
static const double dd21 = 0.1012623508344586e+02, dd22 = -0.7487995877610167e+01, dd23 = -0.3480091861555747e+02,
                    dd24 = -0.7992771707568823e+01, dd25 = 0.1025137723295662e+01, dd31 = -0.6762803392801253,
                    dd32 = 0.6087714651680015e+01, dd33 = 0.1643084320892478e+02, dd34 = 0.2476722511418386e+02,
                    dd35 = -0.6594389125716872e+01;
#else
static const double rg = 0.25, rc2 = 0.75, rc3 = 0.21, rc4 = 0.63;
static const double rd1 = 0.25, rd2 = -0.5, rd3 = -0.23504e-01, rd4 = -0.362e-01;
static const double ra21 = 0.3e+01, ra31 = 0.1831036793486759e+01, ra32 = 0.4955183967433795,
                    ra41 = 0.2304376582692669e+01, ra42 = -0.5249275245743001e-01, ra43 = -0.1176798761832782e+01,
                    ra51 = -0.7170454962423024e+01, ra52 = -0.4741636671481785e+01, ra53 = -0.1631002631330971e+02,
                    ra54 = -0.1062004044111401e+01;
static const double rc21 = -0.12e+02, rc31 = -0.8791795173947035e+01, rc32 = -0.2207865586973518e+01,
                    rc41 = 0.1081793056857153e+02, rc42 = 0.6780270611428266e+01, rc43 = 0.1953485944642410e+02,
                    rc51 = 0.3419095006749676e+02, rc52 = 0.1549671153725963e+02, rc53 = 0.5474760875964130e+02,
                    rc54 = 0.1416005392148534e+02, rc61 = 0.3462605830930532e+02, rc62 = 0.1530084976114473e+02,
                    rc63 = 0.5699955578662667e+02, rc64 = 0.1840807009793095e+02, rc65 = -0.5714285714285717e+01;
static const double dd21 = 0.2509876703708589e+02, dd22 = 0.1162013104361867e+02, dd23 = 0.2849148307714626e+02,
                    dd24 = -0.5664021568594133e+01, dd25 = 0.0, dd31 = 0.1638054557396973e+01,
                    dd32 = -0.7373619806678748, dd33 = 0.8477918219238990e+01, dd34 = 0.1599253148779520e+02,
                    dd35 = -0.1882352941176471e+01;
#endif

int rbs_integrator_new(rbs_integrator **out, size_t n, rbs_error *err)
{
    *out = NULL;
    if (n == 0)
        return rbs_error_set(err, RBS_EINVAL, "integrator: dimension 0");
    const size_t np = n + (n & 1);
    rbs_integrator *it = calloc(1, sizeof *it);
    double *blk = calloc(17 * np, sizeof *blk);
    double *rblk = calloc(3 * n * n + 8 * n, sizeof *rblk); /* J, E (+ dgetri's work), ft, k1..k6, power vector */
    lapack_int *piv = calloc(n, sizeof *piv);
    if (!it || !blk || !rblk || !piv || rbs_integrator_radau_alloc(&it->rad, n) != RBS_OK) {
        if (it)
            rbs_integrator_radau_free(&it->rad);
        free(it);
        free(blk);
        free(rblk);
        free(piv);
        return rbs_error_set(err, RBS_ENOMEM, "integrator: out of memory");
    }
    it->rblk = rblk;
    it->piv = piv;
    it->J = rblk;
    it->E = rblk + n * n;
    it->ft = rblk + 3 * n * n;
    for (int k = 0; k < 6; k++)
        it->ak[k] = rblk + 3 * n * n + (size_t)(k + 1) * n;
    it->pv = rblk + 3 * n * n + 7 * n;
    it->n = n;
    it->np = np;
    it->blk = blk;
    double *p = blk;
    it->y = p; p += np;
    it->ynew = p; p += np;
    it->k1 = p; p += np;
    it->k2 = p; p += np;
    it->k3 = p; p += np;
    it->k4 = p; p += np;
    it->k5 = p; p += np;
    it->k6 = p; p += np;
    it->k7 = p; p += np;
    it->ys = p; p += np;
    it->atol = p; p += np;
    it->rc = p; p += 5 * np;
    it->q = p;
    for (size_t i = n; i < np; i++)
        it->atol[i] = 1.0; /* the padding's error term is 0/1 */
    *out = it;
    return RBS_OK;
}

void rbs_integrator_free(rbs_integrator *it)
{
    if (!it)
        return;
    free(it->blk);
    free(it->rblk);
    free(it->piv);
    rbs_integrator_radau_free(&it->rad);
    free(it);
}

int rbs_integrator_reset(rbs_integrator *it, rbs_ode_rhs f, void *ctx, const rbs_ode_opts *o, double t0,
                         const double *y0, rbs_error *err)
{
    if (!(o->fixed_h > 0.0) && !(o->rtol > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "integrator: tolerance %g must be > 0", o->rtol);
    if (!(o->h_init > 0.0) && !(o->fixed_h > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "integrator: initial step must be > 0");
    if (o->stiff != RBS_STIFF_OFF && (!o->jac || (o->stiff != RBS_STIFF_AUTO && o->stiff != RBS_STIFF_ALWAYS)))
        return rbs_error_set(err, RBS_EINVAL, "integrator: stiff mode %d needs a Jacobian", o->stiff);
    if (o->stiff != RBS_STIFF_OFF && it->n > RBS_INTEG_ROS_NMAX)
        return rbs_error_set(err, RBS_EINVAL, "integrator: the Rosenbrock method takes at most %d components",
                             RBS_INTEG_ROS_NMAX);
    if (!(o->stiff_tol == 0.0 || (o->stiff_tol >= 1.0 && isfinite(o->stiff_tol))))
        return rbs_error_set(err, RBS_EINVAL, "integrator: Rosenbrock tolerance factor %g, allowed 0 or 1 .. inf",
                             o->stiff_tol);
    if (o->stiff_method != RBS_STIFF_RODAS && o->stiff_method != RBS_STIFF_RADAU)
        return rbs_error_set(err, RBS_EINVAL, "integrator: stiff method %d, allowed 0 (RODAS) or 1 (Radau IIA)",
                             o->stiff_method);
    if (o->second_order && 2 * o->second_order != it->n)
        return rbs_error_set(err, RBS_EINVAL, "integrator: second-order half %zu of dimension %zu", o->second_order,
                             it->n);
    it->f = f;
    it->ctx = ctx;
    it->o = *o;
    for (size_t i = 0; i < it->n; i++)
        it->atol[i] = o->atol ? o->atol[i] : o->rtol;
    it->o.atol = it->atol;
    it->t = it->tprev = t0;
    it->h = o->fixed_h > 0.0 ? o->fixed_h : o->h_init;
    it->lfacold = log(1e-4);
    memset(&it->st, 0, sizeof it->st);
    it->meth = it->last_meth = o->stiff == RBS_STIFF_ALWAYS;
    it->iasti = it->nonsti = it->nback = 0;
    it->hsti = 0.0;
    it->need_jac = 1, it->ros_rej = 0, it->ros_nacc = 0;
    it->hacc = it->erracc = 0.0;
    it->rho = 0.0;
    it->ros_tolfac = o->stiff_tol > 1.0 ? o->stiff_tol : 1.0;
    it->m = o->second_order ? o->second_order : it->n;
    for (size_t i = 0; i < it->n; i++)
        it->pv[i] = 1.0 / sqrt((double)it->n);
    rbs_integrator_radau_start(it);
    memcpy(it->y, y0, it->n * sizeof *y0);
    if (f(t0, it->y, it->k1, ctx))
        return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: initial state outside the model's range");
    it->st.nfev = 1;
    /* dense output of a "zero-length step" at t0 */
    const size_t np = it->np;
    for (size_t i = 0; i < it->n; i++) {
        it->rc[i] = it->y[i];
        it->rc[np + i] = it->rc[2 * np + i] = it->rc[3 * np + i] = it->rc[4 * np + i] = 0.0;
    }
    return RBS_OK;
}

/* OUT[j] = EXPR for every component j < np (even), two at a time (see the opening comment). */
#define PAIRWISE(NP, OUT, EXPR)                                                                                    \
    for (size_t i_ = 0; i_ < (NP); i_ += 2) {                                                                      \
        {                                                                                                          \
            const size_t j = i_;                                                                                   \
            (OUT)[j] = (EXPR);                                                                                     \
        }                                                                                                          \
        {                                                                                                          \
            const size_t j = i_ + 1;                                                                               \
            (OUT)[j] = (EXPR);                                                                                     \
        }                                                                                                          \
    }

/* Stages 2..7 from y, k1 with step h (the arrays are the workspace's: disjoint, length np); returns non-zero
 * if the RHS refused a stage. */
static int stage_sums(const rbs_integrator *it, double t, double h, const double *restrict y, double *restrict ys,
                      double *restrict k1, double *restrict k2, double *restrict k3, double *restrict k4,
                      double *restrict k5, double *restrict k6, double *restrict k7, double *restrict ynew)
{
    const size_t np = it->np;
    const rbs_ode_rhs f = it->f;
    void *ctx = it->ctx;
    PAIRWISE(np, ys, y[j] + h * a21 * k1[j]);
    if (f(t + c2 * h, ys, k2, ctx)) return 1;
    PAIRWISE(np, ys, y[j] + h * (a31 * k1[j] + a32 * k2[j]));
    if (f(t + c3 * h, ys, k3, ctx)) return 1;
    PAIRWISE(np, ys, y[j] + h * (a41 * k1[j] + a42 * k2[j] + a43 * k3[j]));
    if (f(t + c4 * h, ys, k4, ctx)) return 1;
    PAIRWISE(np, ys, y[j] + h * (a51 * k1[j] + a52 * k2[j] + a53 * k3[j] + a54 * k4[j]));
    if (f(t + c5 * h, ys, k5, ctx)) return 1;
    PAIRWISE(np, ys, y[j] + h * (a61 * k1[j] + a62 * k2[j] + a63 * k3[j] + a64 * k4[j] + a65 * k5[j]));
    if (f(t + h, ys, k6, ctx)) return 1;
    PAIRWISE(np, ynew, y[j] + h * (a71 * k1[j] + a73 * k3[j] + a74 * k4[j] + a75 * k5[j] + a76 * k6[j]));
    if (f(t + h, ynew, k7, ctx)) return 1;
    return 0;
}

static int stages(rbs_integrator *it, double h)
{
    return stage_sums(it, it->t, h, it->y, it->ys, it->k1, it->k2, it->k3, it->k4, it->k5, it->k6, it->k7,
                      it->ynew);
}

/* The squared scaled error terms of the step into q (pairwise), then their sum in component order. */
static double error_sum(size_t n, size_t np, double h, double rtol, const double *restrict y,
                        const double *restrict ynew, const double *restrict atol, const double *restrict k1,
                        const double *restrict k3, const double *restrict k4, const double *restrict k5,
                        const double *restrict k6, const double *restrict k7, double *restrict q)
{
    /* e / sc with sc = atol + rtol max(|y|, |ynew|) (the ternary instead of an fmax call: no NaN reaches
     * here that would not make the norm non-finite anyway); the padding gives 0 / 1 */
#define ERR_TERM                                                                                                   \
    (h * (e1 * k1[j] + e3 * k3[j] + e4 * k4[j] + e5 * k5[j] + e6 * k6[j] + e7 * k7[j]) /                          \
     (atol[j] + rtol * (fabs(y[j]) > fabs(ynew[j]) ? fabs(y[j]) : fabs(ynew[j]))))
    PAIRWISE(np, q, ERR_TERM * ERR_TERM);
#undef ERR_TERM
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += q[i];
    return s;
}

static double error_norm(rbs_integrator *it, double h)
{
    /* q: scratch (ys, the sixth stage's state, is kept for the stiffness detection) */
    const double s = error_sum(it->n, it->np, h, it->o.rtol, it->y, it->ynew, it->atol, it->k1, it->k3, it->k4,
                               it->k5, it->k6, it->k7, it->q);
    return sqrt(s / (double)it->n);
}

/* The dense-output coefficients of the step just taken (Hairer's CONTD5 form). */
static void dense_coeffs(size_t np, double h, const double *restrict y, const double *restrict ynew,
                         const double *restrict k1, const double *restrict k3, const double *restrict k4,
                         const double *restrict k5, const double *restrict k6, const double *restrict k7,
                         double *restrict r0, double *restrict r1, double *restrict r2, double *restrict r3,
                         double *restrict r4)
{
    PAIRWISE(np, r0, y[j]);
    PAIRWISE(np, r1, ynew[j] - y[j]);
    PAIRWISE(np, r2, h * k1[j] - r1[j]);
    PAIRWISE(np, r3, r1[j] - h * k7[j] - r2[j]);
    PAIRWISE(np, r4, h * (d1 * k1[j] + d3 * k3[j] + d4 * k4[j] + d5 * k5[j] + d6 * k6[j] + d7 * k7[j]));
}

static void accept(rbs_integrator *it, double h)
{
    const size_t np = it->np;
    double *rc = it->rc;
    if (!it->o.no_dense) /* a run that never samples between steps needs no coefficients (no_dense) */
        dense_coeffs(np, h, it->y, it->ynew, it->k1, it->k3, it->k4, it->k5, it->k6, it->k7, rc, rc + np,
                     rc + 2 * np, rc + 3 * np, rc + 4 * np);
    rbs_integrator_advance(it, it->t + h);
}

/* ---- the Rosenbrock method ---- */

/* E = I/(hγ) − J, or for a second-order system the reduced cI − B − A/c (column-major m×m), LU-factored
 * (dgetf2: the unblocked LAPACK code; at m = 6 the blocked dgetrf's recursion costs 2.5× as much) and
 * inverted in place (dgetri): the six stage solves are then m×m products, where dgetrs' row swaps and
 * triangular solves cost 1.3 RHS evaluations each. Returns the LAPACK info (> 0: singular). */
static lapack_int ros_decompose(rbs_integrator *it, double fac)
{
    const size_t n = it->n, m = it->m;
    const double *J = it->J;
    double *E = it->E;
    if (m != n) {
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < m; i++)
                E[j * m + i] = -J[(m + i) * n + m + j] - J[(m + i) * n + j] / fac + (i == j ? fac : 0.0);
    } else {
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                E[j * n + i] = -J[i * n + j] + (i == j ? fac : 0.0);
    }
    it->st.ndec++;
    const lapack_int mm = (lapack_int)m;
    lapack_int info = LAPACKE_dgetf2_work(LAPACK_COL_MAJOR, mm, mm, E, mm, it->piv);
    if (info == 0)
        info = LAPACKE_dgetri_work(LAPACK_COL_MAJOR, mm, E, mm, it->piv, it->E + m * m, (lapack_int)(n * n));
    return info;
}

/* x = (I/(hγ) − J)⁻¹ x in place, with the inverse of ros_decompose. */
static void ros_solve(rbs_integrator *it, double fac, double *x)
{
    const size_t n = it->n, m = it->m;
    const double *Ei = it->E;
    double w[RBS_INTEG_ROS_NMAX];
    it->st.nsol++;
    if (m == n) {
        for (size_t i = 0; i < n; i++) {
            double s = 0.0;
            for (size_t j = 0; j < n; j++)
                s += Ei[j * n + i] * x[j];
            w[i] = s;
        }
        memcpy(x, w, n * sizeof *x);
        return;
    }
    /* v-part: r2 + A r1 / c, times the inverse; then q = (r1 + v) / c */
    const double *J = it->J;
    double b[RBS_INTEG_ROS_NMAX];
    for (size_t i = 0; i < m; i++) {
        double s = 0.0;
        for (size_t j = 0; j < m; j++)
            s += J[(m + i) * n + j] * x[j];
        b[i] = x[m + i] + s / fac;
    }
    for (size_t i = 0; i < m; i++) {
        double s = 0.0;
        for (size_t j = 0; j < m; j++)
            s += Ei[j * m + i] * b[j];
        x[m + i] = s;
    }
    for (size_t i = 0; i < m; i++)
        x[i] = (x[i] + x[m + i]) / fac;
}

/* ρ ≈ spectral radius of J: three power iterations from the last vector (J's dominant eigenvalue on the
 * stiff stretches is real and well apart from the rest). */
static double spectral_estimate(rbs_integrator *it)
{
    const size_t n = it->n;
    double *v = it->pv, w[RBS_INTEG_ROS_NMAX], r = 0.0;
    for (int k = 0; k < 3; k++) {
        double nw = 0.0, nv = 0.0;
        /* a second-order system's rows i < m are [0 I]: their product is v[m + i] (the full sum's value for
         * finite v; at most the sign of a zero differs, which no later quantity reads) */
        const size_t i0 = it->m != n ? it->m : 0;
        for (size_t i = 0; i < i0; i++) {
            const double s = v[i0 + i];
            w[i] = s;
            nw += s * s;
            nv += v[i] * v[i];
        }
        for (size_t i = i0; i < n; i++) {
            double s = 0.0;
            for (size_t j = 0; j < n; j++)
                s += it->J[i * n + j] * v[j];
            w[i] = s;
            nw += s * s;
            nv += v[i] * v[i];
        }
        if (!(nw > 0.0) || !isfinite(nw)) {
            for (size_t i = 0; i < n; i++)
                v[i] = 1.0 / sqrt((double)n);
            return r;
        }
        r = sqrt(nw / nv);
        const double inv = 1.0 / sqrt(nw);
        for (size_t i = 0; i < n; i++)
            v[i] = w[i] * inv;
    }
    return r;
}

/* The six stages of a Rosenbrock step of size h from (t, y), k1 = f(t, y): ak[0..5], the new solution in
 * ynew, the error estimate ak[5]. Returns 1 when the RHS refused a stage, 2 when the matrix is singular. */
static int ros_stages(rbs_integrator *it, double h)
{
    const size_t n = it->n;
    const double t = it->t, fac = 1.0 / (h * rg);
    const double *y = it->y, *ft = it->ft;
    double *const *k = it->ak, *ys = it->ys, *dy = it->k2, *ynew = it->ynew;
    const rbs_ode_rhs f = it->f;
    void *ctx = it->ctx;
    if (ros_decompose(it, fac) != 0)
        return 2;
    const double h21 = rc21 / h, h31 = rc31 / h, h32 = rc32 / h, h41 = rc41 / h, h42 = rc42 / h, h43 = rc43 / h,
                 h51 = rc51 / h, h52 = rc52 / h, h53 = rc53 / h, h54 = rc54 / h, h61 = rc61 / h, h62 = rc62 / h,
                 h63 = rc63 / h, h64 = rc64 / h, h65 = rc65 / h;
    for (size_t i = 0; i < n; i++)
        k[0][i] = it->k1[i] + h * rd1 * ft[i];
    ros_solve(it, fac, k[0]);
    for (size_t i = 0; i < n; i++)
        ys[i] = y[i] + ra21 * k[0][i];
    it->st.nfev++;
    if (f(t + rc2 * h, ys, dy, ctx)) return 1;
    for (size_t i = 0; i < n; i++)
        k[1][i] = dy[i] + h21 * k[0][i] + h * rd2 * ft[i];
    ros_solve(it, fac, k[1]);
    for (size_t i = 0; i < n; i++)
        ys[i] = y[i] + ra31 * k[0][i] + ra32 * k[1][i];
    it->st.nfev++;
    if (f(t + rc3 * h, ys, dy, ctx)) return 1;
    for (size_t i = 0; i < n; i++)
        k[2][i] = dy[i] + h31 * k[0][i] + h32 * k[1][i] + h * rd3 * ft[i];
    ros_solve(it, fac, k[2]);
    for (size_t i = 0; i < n; i++)
        ys[i] = y[i] + ra41 * k[0][i] + ra42 * k[1][i] + ra43 * k[2][i];
    it->st.nfev++;
    if (f(t + rc4 * h, ys, dy, ctx)) return 1;
    for (size_t i = 0; i < n; i++)
        k[3][i] = dy[i] + h41 * k[0][i] + h42 * k[1][i] + h43 * k[2][i] + h * rd4 * ft[i];
    ros_solve(it, fac, k[3]);
    for (size_t i = 0; i < n; i++)
        ys[i] = y[i] + ra51 * k[0][i] + ra52 * k[1][i] + ra53 * k[2][i] + ra54 * k[3][i];
    it->st.nfev++;
    if (f(t + h, ys, dy, ctx)) return 1;
    for (size_t i = 0; i < n; i++)
        k[4][i] = dy[i] + h51 * k[0][i] + h52 * k[1][i] + h53 * k[2][i] + h54 * k[3][i];
    ros_solve(it, fac, k[4]);
    for (size_t i = 0; i < n; i++)
        ys[i] += k[4][i]; /* the embedded solution */
    it->st.nfev++;
    if (f(t + h, ys, dy, ctx)) return 1;
    for (size_t i = 0; i < n; i++)
        k[5][i] = dy[i] + h61 * k[0][i] + h62 * k[1][i] + h63 * k[2][i] + h64 * k[3][i] + h65 * k[4][i];
    ros_solve(it, fac, k[5]);
    for (size_t i = 0; i < n; i++)
        ynew[i] = ys[i] + k[5][i];
    return 0;
}

/* Back to the explicit method where it is stable at a step that is not short (the estimate of ρ uses the
 * stiff method's J: of the state its step started from), after an accepted stiff step of size h. */
static void switch_back(rbs_integrator *it, double h)
{
    it->rho = spectral_estimate(it);
    const double hex = it->rho > 0.0 ? 3.0 / it->rho : INFINITY;
    const int cheap = (it->o.stiff_h > 0.0 && hex > 1.5 * it->o.stiff_h) || h < 1.6 * hex;
    it->nback = cheap ? it->nback + 1 : 0;
    if (it->nback >= 10) {
        it->meth = 0;
        it->st.nswitch++;
        it->iasti = it->nonsti = it->nback = 0;
        it->hsti = 0.0;
        it->lfacold = log(1e-4);
        const double h0 = 0.8 * hex;
        it->h = it->h < h0 ? it->h : h0;
    }
}

/* One accepted Rosenbrock step (or an error), never past t_limit. */
static int ros_step(rbs_integrator *it, double t_limit, rbs_error *err)
{
    const size_t n = it->n, np = it->np;
    int domain_fail = 0, nan_fail = 0;
    for (;;) {
        if (it->o.cancel && (it->st.naccept + it->st.nreject) % RBS_INTEG_CANCEL_EVERY == 0 && *it->o.cancel)
            return rbs_error_set(err, RBS_EINTR, "interrupted at t = %.6g s", it->t);
        if (it->need_jac) {
            if (it->o.jac(it->t, it->y, it->J, it->ft, it->ctx))
                return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: Jacobian refused the state at t = %.6g s",
                                     it->t);
            it->st.njac++;
            it->need_jac = 0;
        }
        double h;
        int last;
        const int hs = rbs_integrator_step_size(it, t_limit, domain_fail, &h, &last, err);
        if (hs != RBS_OK)
            return hs;
        const int bad = ros_stages(it, h);
        if (bad == 2) { /* singular: a shorter step moves I/(hγ) away from J's spectrum */
            it->st.nreject++;
            it->h = 0.5 * h;
            if (++nan_fail >= 30)
                return rbs_error_set(err, RBS_ENUMERIC, "integrator: singular Rosenbrock matrix at t = %.6g s", it->t);
            continue;
        }
        double en = 0.0;
        if (bad == 0 && !(it->o.fixed_h > 0.0)) { /* fixed steps: no error control */
            for (size_t i = 0; i < n; i++) {
                const double a = fabs(it->y[i]), b = fabs(it->ynew[i]);
                const double e = it->ak[5][i] / (it->atol[i] + it->o.rtol * (a > b ? a : b));
                en += e * e;
            }
            en = sqrt(en / (double)n) / it->ros_tolfac; /* x / 1.0 is x: the default's bits are kept */
        }
        /* the new state's f (the next step's k1 and the switch back's FSAL), part of the step */
        const int accept_err = bad == 0 && (it->o.fixed_h > 0.0 || en <= 1.0) && isfinite(en);
        if (accept_err)
            it->st.nfev++;
        if (bad == 1 || (accept_err && it->f(it->t + h, it->ynew, it->k7, it->ctx))) {
            it->st.nreject++;
            if (++domain_fail >= 30)
                return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: state left the model's range at t = %.6g s",
                                     it->t);
            it->h = 0.25 * h;
            it->ros_rej = 1;
            continue;
        }
        if (!isfinite(en)) {
            it->st.nreject++;
            if (++nan_fail >= 30)
                return rbs_error_set(err, RBS_ENUMERIC, "integrator: non-finite solution at t = %.6g s", it->t);
            it->h = 0.1 * h;
            it->ros_rej = 1;
            continue;
        }
        double fac = pow(en, 0.25) / 0.9;
        fac = fac < 1.0 / 6.0 ? 1.0 / 6.0 : fac > 5.0 ? 5.0 : fac;
        double hn = h / fac;
        if (!accept_err) {
            it->st.nreject++;
            it->ros_rej = 1;
            it->h = hn;
            continue;
        }
        if (it->ros_nacc > 0) { /* Gustafsson's predictive controller */
            double fg = (it->hacc / h) * pow(en * en / it->erracc, 0.25) / 0.9;
            fg = fg < 1.0 / 6.0 ? 1.0 / 6.0 : fg > 5.0 ? 5.0 : fg;
            if (fg > fac)
                hn = h / fg;
        }
        it->hacc = h;
        it->erracc = en > 1e-2 ? en : 1e-2;
        if (it->ros_rej && hn > h)
            hn = h;
        it->ros_rej = 0;
        it->ros_nacc++;
        /* the dense output y0 + θ (y1 − y0) + θ(1 − θ)(r2 + θ r3) */
        double *rc = it->rc;
        double *const *k = it->ak;
        for (size_t i = 0; i < n; i++) {
            rc[i] = it->y[i];
            rc[np + i] = it->ynew[i] - it->y[i];
            rc[2 * np + i] = dd21 * k[0][i] + dd22 * k[1][i] + dd23 * k[2][i] + dd24 * k[3][i] + dd25 * k[4][i];
            rc[3 * np + i] = dd31 * k[0][i] + dd32 * k[1][i] + dd33 * k[2][i] + dd34 * k[3][i] + dd35 * k[4][i];
            rc[4 * np + i] = 0.0;
        }
        rbs_integrator_advance(it, last ? t_limit : it->t + h);
        it->st.nros++;
        it->last_meth = 1;
        it->need_jac = 1;
        if (last && hn < it->h)
            hn = it->h;
        it->h = it->o.fixed_h > 0.0 ? it->o.fixed_h : hn;
        if (it->o.stiff == RBS_STIFF_AUTO)
            switch_back(it, h);
        return RBS_OK;
    }
}

/* Hairer's stiffness detection on the Dormand–Prince step of size h just computed (before its acceptance
 * swaps the arrays): h‖k7 − k6‖ / ‖ynew − ys‖ estimates h|λ| of the dominant eigenvalue. 15 stiff steps
 * (6 below reset the count) whose mean size is below stiff_h switch the next step to the Rosenbrock method.
 * "Stiff": the estimate above RBS_INTEG_STIFF_HL = 2.5, not DOPRI5's 3.25: on paper-geometry's run-up at
 * 850 rad/s the controller holds h|λ| at 2.7–3.2 (the estimate, from two stage states, lies below |λ|h of
 * the Jacobian), 2000 steps per revolution that never count as stiff at 3.25. */
#define RBS_INTEG_STIFF_HL 2.5
static void detect_stiff(rbs_integrator *it, double h)
{
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < it->n; i++) {
        const double a = it->k7[i] - it->k6[i], b = it->ynew[i] - it->ys[i];
        num += a * a;
        den += b * b;
    }
    const double hl = den > 0.0 ? h * sqrt(num / den) : 0.0;
    if (hl > RBS_INTEG_STIFF_HL) {
        it->nonsti = 0;
        it->iasti++;
        it->hsti += h;
        if (it->iasti >= 15) {
            if (!(it->o.stiff_h > 0.0) || it->hsti / it->iasti < it->o.stiff_h) {
                it->meth = 1;
                it->st.nswitch++;
                it->need_jac = 1;
                it->ros_rej = 0;
                it->ros_nacc = 0;
                it->nback = 0;
                rbs_integrator_radau_start(it);
            }
            it->iasti = 0;
            it->hsti = 0.0;
        }
    } else if (++it->nonsti == 6) {
        it->iasti = 0;
        it->hsti = 0.0;
    }
}

int rbs_integrator_step(rbs_integrator *it, double t_limit, rbs_error *err)
{
    if (it->meth == 1) {
        if (it->o.stiff_method == RBS_STIFF_RODAS)
            return ros_step(it, t_limit, err);
        double h = 0.0;
        const int s = rbs_integrator_radau_step(it, t_limit, &h, err);
        if (s == RBS_OK && it->o.stiff == RBS_STIFF_AUTO)
            switch_back(it, h);
        return s;
    }
    int domain_fail = 0, nan_fail = 0;
    for (;;) {
        /* the stop flag, every RBS_INTEG_CANCEL_EVERY attempts (each attempt adds one to naccept or
         * nreject, so no run of attempts escapes it; ~1 ms apart on the rotor model) */
        if (it->o.cancel && (it->st.naccept + it->st.nreject) % RBS_INTEG_CANCEL_EVERY == 0 && *it->o.cancel)
            return rbs_error_set(err, RBS_EINTR, "interrupted at t = %.6g s", it->t);
        double h;
        int last;
        const int hs = rbs_integrator_step_size(it, t_limit, domain_fail, &h, &last, err);
        if (hs != RBS_OK)
            return hs;
        int bad = stages(it, h);
        it->st.nfev += 6;
        if (bad) {
            it->st.nreject++;
            if (++domain_fail >= 30)
                return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: state left the model's range at t = %.6g s",
                                     it->t);
            it->h = 0.25 * h;
            continue;
        }
        if (it->o.fixed_h > 0.0) {
            accept(it, h);
            if (last)
                it->t = t_limit; /* t + (t_limit − t) may differ from t_limit in the last bit */
            it->h = it->o.fixed_h; /* back to the fixed size after refusals shortened this one */
            return RBS_OK;
        }
        double en = error_norm(it, h);
        if (!isfinite(en)) {
            it->st.nreject++;
            if (++nan_fail >= 30)
                return rbs_error_set(err, RBS_ENUMERIC, "integrator: non-finite solution at t = %.6g s", it->t);
            it->h = 0.1 * h;
            continue;
        }
        /* PI controller (Hairer's DOPRI5: beta = 0.04, safety 0.9, factor bounds 0.2 .. 10); the powers
         * en^0.17 / facold^0.04 as one exp of logs (the two pow calls cost about 10 % of a step) */
        const double len = log(en); /* -inf for en = 0: the factors become 0 as with pow */
        if (en <= 1.0) {
            /* ternaries, not fmax/fmin (library calls): en is finite and >= 0 here, len is -inf or finite */
            const double q = exp(0.17 * len - 0.04 * it->lfacold) / 0.9;
            const double fac = q > 5.0 ? 5.0 : q < 0.1 ? 0.1 : q;
            it->lfacold = len > log(1e-4) ? len : log(1e-4);
            if (it->o.stiff == RBS_STIFF_AUTO)
                detect_stiff(it, h);
            accept(it, h);
            it->last_meth = 0;
            if (last)
                it->t = t_limit;
            double hn = h / fac;
            /* a step shortened to hit t_limit should not shrink the next proposal */
            if (last && hn < it->h)
                hn = it->h;
            it->h = hn;
            return RBS_OK;
        }
        it->st.nreject++;
        const double qr = exp(0.17 * len) / 0.9;
        it->h = h / (qr < 5.0 ? qr : 5.0);
    }
}

void rbs_integrator_dense(const rbs_integrator *it, double t, size_t i0, size_t count, double *out)
{
    const size_t n = it->np; /* the coefficient blocks' stride */
    const double h = it->t - it->tprev;
    const double th = h > 0.0 ? (t - it->tprev) / h : 0.0, th1 = 1.0 - th;
    const double *rc = it->rc;
    for (size_t k = 0; k < count; k++) {
        const size_t i = i0 + k;
        out[k] = rc[i] + th * (rc[n + i] + th1 * (rc[2 * n + i] + th * (rc[3 * n + i] + th1 * rc[4 * n + i])));
    }
}

void rbs_integrator_dense_poly(const rbs_integrator *it, size_t i, double a[5])
{
    /* r0 + θ r1 + θ(1−θ) r2 + θ²(1−θ) r3 + θ²(1−θ)² r4 expanded in powers of θ */
    const size_t n = it->np; /* the coefficient blocks' stride */
    const double *rc = it->rc;
    const double r0 = rc[i], r1 = rc[n + i], r2 = rc[2 * n + i], r3 = rc[3 * n + i], r4 = rc[4 * n + i];
    a[0] = r0;
    a[1] = r1 + r2;
    a[2] = -r2 + r3 + r4;
    a[3] = -r3 - 2.0 * r4;
    a[4] = r4;
}

double rbs_integrator_t(const rbs_integrator *it) { return it->t; }
double rbs_integrator_t_prev(const rbs_integrator *it) { return it->tprev; }
const double *rbs_integrator_y(const rbs_integrator *it) { return it->y; }
double rbs_integrator_h(const rbs_integrator *it) { return it->h; }
rbs_integrator_stats rbs_integrator_get_stats(const rbs_integrator *it) { return it->st; }
int rbs_integrator_method(const rbs_integrator *it) { return it->last_meth; }

double rbs_integrator_work(const rbs_integrator_stats *s)
{
    double w = (double)s->nfev + RBS_COST_JAC * (double)s->njac + RBS_COST_DEC * (double)s->ndec +
               RBS_COST_SOL * (double)s->nsol;
    /* the Radau terms only after a Radau step was tried (the work cap calls this at every step; without them
     * the sum is the same: they are + 0.0 then); the same left-to-right sum otherwise */
    if (s->nnewt | s->nrdec | s->ncdec)
        w = w + RBS_COST_NEWT * (double)s->nnewt + RBS_COST_RDEC * (double)s->nrdec + RBS_COST_RSOL * (double)s->nrsol +
            RBS_COST_CDEC * (double)s->ncdec + RBS_COST_CSOL * (double)s->ncsol;
    return w;
}
