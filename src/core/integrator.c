/* integrator.c — explicit Runge–Kutta of Dormand & Prince, order 5(4) with FSAL, PI step-size control and
 * the continuous extension of Hairer, Nørsett & Wanner (Solving ODEs I, §II.5–6, code DOPRI5). Dense output
 * lets Poincaré samples fall exactly on t = 2πk/Ω and spectra get uniform samples (doc/method.md §4).
 * All work arrays are allocated in rbs_integrator_new; stepping never allocates. An optional stop flag
 * (rbs_ode_opts.cancel) is read every RBS_INTEG_CANCEL_EVERY step attempts, so a run whose steps have
 * become tiny still stops promptly.
 * The arrays are padded to an even length np (the padding entries stay 0, their tolerance 1) so that the
 * stage sums run over pairs of components with restrict-qualified arrays, which the compiler turns into
 * two-wide SIMD operations at -O2: the same operations in the same order per component, so the results are
 * bit for bit those of the plain loops. */
#include "rbs/integrator.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct rbs_integrator {
    size_t n, np; /* dimension, and it rounded up to even (the arrays' length) */
    rbs_ode_rhs f;
    void *ctx;
    rbs_ode_opts o;
    double t, tprev, h, lfacold; /* lfacold: log of the previous accepted step's error norm (>= 1e-4) */
    double *blk; /* one allocation for all arrays (y/ynew and k1/k7 swap) */
    double *y, *ynew, *k1, *k2, *k3, *k4, *k5, *k6, *k7, *ys, *atol, *rc; /* rc: 5 × np dense coefficients */
    rbs_integrator_stats st;
};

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

int rbs_integrator_new(rbs_integrator **out, size_t n, rbs_error *err)
{
    *out = NULL;
    if (n == 0)
        return rbs_error_set(err, RBS_EINVAL, "integrator: dimension 0");
    const size_t np = n + (n & 1);
    rbs_integrator *it = calloc(1, sizeof *it);
    double *blk = calloc(16 * np, sizeof *blk);
    if (!it || !blk) {
        free(it);
        free(blk);
        return rbs_error_set(err, RBS_ENOMEM, "integrator: out of memory");
    }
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
    it->rc = p; /* 5 np */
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
    free(it);
}

int rbs_integrator_reset(rbs_integrator *it, rbs_ode_rhs f, void *ctx, const rbs_ode_opts *o, double t0,
                         const double *y0, rbs_error *err)
{
    if (!(o->fixed_h > 0.0) && !(o->rtol > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "integrator: tolerance %g must be > 0", o->rtol);
    if (!(o->h_init > 0.0) && !(o->fixed_h > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "integrator: initial step must be > 0");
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
    /* ys is free once the stages are done */
    const double s = error_sum(it->n, it->np, h, it->o.rtol, it->y, it->ynew, it->atol, it->k1, it->k3, it->k4,
                               it->k5, it->k6, it->k7, it->ys);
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
    dense_coeffs(np, h, it->y, it->ynew, it->k1, it->k3, it->k4, it->k5, it->k6, it->k7, rc, rc + np, rc + 2 * np,
                 rc + 3 * np, rc + 4 * np);
    it->tprev = it->t;
    it->t += h;
    /* FSAL: k7 of this step is k1 of the next */
    double *tmp = it->k1;
    it->k1 = it->k7;
    it->k7 = tmp;
    tmp = it->y;
    it->y = it->ynew;
    it->ynew = tmp;
    it->st.naccept++;
}

int rbs_integrator_step(rbs_integrator *it, double t_limit, rbs_error *err)
{
    int domain_fail = 0, nan_fail = 0;
    for (;;) {
        /* the stop flag, every RBS_INTEG_CANCEL_EVERY attempts (each attempt adds one to naccept or
         * nreject, so no run of attempts escapes it; ~1 ms apart on the rotor model) */
        if (it->o.cancel && (it->st.naccept + it->st.nreject) % RBS_INTEG_CANCEL_EVERY == 0 && *it->o.cancel)
            return rbs_error_set(err, RBS_EINTR, "interrupted at t = %.6g s", it->t);
        double h = it->h;
        if (it->o.h_max > 0.0 && h > it->o.h_max)
            h = it->o.h_max;
        int last = 0;
        /* stretch a step that would end within 1 % of t_limit (Hairer's DOPRI5): otherwise rounding leaves
         * a sliver of ~1e-16 t that fails the underflow test below. h_max is kept (to 1e-6 relative, so that
         * what remains after an h_max step is never a rounding sliver either). */
        if (it->t + 1.01 * h >= t_limit) {
            const double rest = t_limit - it->t;
            if (!(it->o.h_max > 0.0) || rest <= it->o.h_max * (1.0 + 1e-6)) {
                h = rest;
                last = 1;
            }
        }
        if (!(h > 0.0) || h < 1e-15 * fmax(fabs(it->t), 1e-300)) {
            if (domain_fail) /* shrunk by the RHS's refusals: the state is at the domain's edge */
                return rbs_error_set(err, RBS_INTEG_DOMAIN,
                                     "integrator: state left the model's range at t = %.6g s", it->t);
            return rbs_error_set(err, RBS_ENUMERIC, "integrator: step size underflow at t = %.6g s", it->t);
        }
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
            accept(it, h);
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
