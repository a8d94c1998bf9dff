/* sim.c — one-speed simulation (doc/method.md §4–5).
 *
 * Time t = 0 at the start of the run; revolution k ends at t = 2πk/Ω. The Poincaré section is sampled at
 * t_k = 2πk/Ω from the integrator's dense output (no step is forced onto t_k). Amplitudes: the half
 * peak-to-peak of x1 y1 x2 y2 over the kept window is taken from the extremes of the dense polynomial of
 * every accepted step (its values at the step's ends and at the roots of its derivative, a cubic whose
 * monotone pieces are split at the roots of the second derivative and solved by bracketed Newton), so it is
 * the exact extreme of the 4th-order interpolant; the mean is the exact time average of that interpolant.
 * (amp_sampled = 1 restores the former estimate from amp_spr uniform dense-output points per revolution with
 * parabolic refinement: the brute-force reference of the tests.) Spectra get spectrum_spr uniform samples per
 * revolution and the history history_spr, both on the uniform grid of amp_spr points per revolution.
 * Ending the transient early (early_exit); transient_used = revolutions before the kept window, revs_run =
 * revolutions integrated:
 *  - period 1: three successive Poincaré points agree to 1e-9 (of clearance, in each displacement;
 *    velocities carry integration noise of ~1e-8 at the default tolerance): the kept window is the same orbit.
 *    With p1_repeat (default) one revolution of it is integrated and repeated kept times (Poincaré point,
 *    spectrum and history samples copied; amplitudes and mean of that revolution);
 *  - shooting (opts->shoot, from revolution shoot_after on): when the last 10 Poincaré points spread less
 *    than 0.05 C and less than the 10 before (near period-1, decaying slowly), Newton on the stroboscopic
 *    map from the state at t_k (rbs_periodic_solve); a converged, stable (max |mu| < 1) orbit within twice
 *    that spread of the state restarts the integration on the orbit at t_k, and the kept window is that
 *    orbit (as for period 1). At most 3 attempts, 50 revolutions apart;
 *  - settled attractor (settle_revs = W > 0): at the end of transient revolution k >= 2W the windows
 *    A = revolutions k−2W+1 .. k−W and B = k−W+1 .. k agree: for each of x1 y1 x2 y2 the half peak-to-peak
 *    and the centre (max+min)/2 over the window differ by at most settle_tol (clearance units), and the
 *    two-sample Kolmogorov–Smirnov statistics of the Poincaré points' radii |(x1,y1)|, |(x2,y2)| and of the
 *    disk's phase atan2(y1,x1) are at most settle_ks; and the disk's Poincaré points spread at least
 *    RBS_SIM_SETTLE_SPREAD in A and in B. A still drifting transient moves the radii of all points of B away
 *    from those of A (KS near 1) or changes the envelope; a torus or chaotic attractor being re-sampled does
 *    neither. With settle_reuse the windows that passed start the kept window: A and B, or C = k−3W+1 .. k−2W,
 *    A and B when C agrees with A and with B by the same test (kept_reused = 2W or 3W, at most the kept
 *    window); their samples were recorded per revolution during the transient (rings), and the rest of the
 *    kept window is integrated. Without reuse the kept window follows revolution k.
 * Work that always ends: a revolution that needs more than max_rhs_per_rev RHS evaluations ends the run
 * with the outcome "stiff" (step size and work recorded), and the stop flag is passed to the integrator. */
#include "rbs/sim.h"

#include <math.h>
#include "rbs/periodic.h"
#include <stdlib.h>
#include <string.h>

void rbs_sim_opts_default(rbs_sim_opts *o)
{
    *o = (rbs_sim_opts){.revolutions = 450, .transient = 300, .tolerance = 1e-8, .early_exit = 1, .spectrum_spr = 64,
                        .amp_spr = 1024, .settle_revs = 50, .settle_tol = 2e-4, .settle_ks = 0.2, .settle_reuse = 1,
                        .p1_repeat = 1, .shoot_after = 30, .fast = 1, .max_rhs_per_rev = RBS_SIM_MAX_RHS_PER_REV};
}

int rbs_sim_opts_check(const rbs_sim_opts *o, rbs_error *err)
{
    if (o->revolutions < 2 || o->revolutions > 100000)
        return rbs_error_set(err, RBS_EINVAL, "revolutions = %u, allowed 2 .. 100000", o->revolutions);
    if (o->transient >= o->revolutions)
        return rbs_error_set(err, RBS_EINVAL, "transient = %u must be < revolutions = %u", o->transient,
                             o->revolutions);
    if (!(o->tolerance > 0.0 && o->tolerance <= 1e-3))
        return rbs_error_set(err, RBS_EINVAL, "tolerance = %g, allowed 0 < tolerance <= 1e-3", o->tolerance);
    if (o->spectrum_spr < 32 || o->amp_spr % o->spectrum_spr)
        return rbs_error_set(err, RBS_EINVAL, "spectrum samples per revolution %u: >= 32 and dividing %u",
                             o->spectrum_spr, o->amp_spr);
    if (!(o->max_rhs_per_rev >= 0.0))
        return rbs_error_set(err, RBS_EINVAL, "work cap %g RHS evaluations per revolution must be >= 0 (0: none)",
                             o->max_rhs_per_rev);
    if (o->settle_revs > RBS_SIM_SETTLE_MAX)
        return rbs_error_set(err, RBS_EINVAL, "settle window %u revolutions, allowed 0 .. %d", o->settle_revs,
                             RBS_SIM_SETTLE_MAX);
    if (!(o->settle_tol > 0.0) || !(o->settle_ks > 0.0 && o->settle_ks <= 1.0))
        return rbs_error_set(err, RBS_EINVAL, "settle tolerances %g (> 0) and %g (0 < ks <= 1)", o->settle_tol,
                             o->settle_ks);
    if (o->shoot && o->shoot_after < 20)
        return rbs_error_set(err, RBS_EINVAL, "shooting after %u revolutions, allowed >= 20", o->shoot_after);
    if (o->history_spr && (o->amp_spr % o->history_spr))
        return rbs_error_set(err, RBS_EINVAL, "history samples per revolution %u must divide %u", o->history_spr,
                             o->amp_spr);
    return RBS_OK;
}

int rbs_sim_result_new(rbs_sim_result **out, const rbs_sim_opts *o, rbs_error *err)
{
    *out = NULL;
    int st = rbs_sim_opts_check(o, err);
    if (st != RBS_OK)
        return st;
    rbs_sim_result *r = calloc(1, sizeof *r);
    if (!r)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    /* the kept window never exceeds revolutions − 1 (early exit needs >= 1 transient revolution) */
    const size_t kept_max = o->revolutions;
    r->cap_poincare = kept_max + 1;
    r->cap_spec = kept_max * o->spectrum_spr;
    r->cap_hist = o->history_spr ? (size_t)(o->history_revs ? o->history_revs : o->revolutions) * o->history_spr
                                 : 0;
    r->poincare = malloc(r->cap_poincare * RBS_NPC * sizeof(double));
    r->spec_y1 = malloc(r->cap_spec * sizeof(double));
    r->spec_y2 = malloc(r->cap_spec * sizeof(double));
    r->hist = r->cap_hist ? malloc(r->cap_hist * RBS_NPC * sizeof(double)) : NULL;
    /* per-revolution samples of the transient that a settled kept window may reuse (3W + 1 revolutions: the
     * three windows and the revolution being sampled while the decision is taken) */
    r->cap_ring = (o->early_exit && o->settle_revs && o->settle_reuse && !o->amp_sampled)
        ? 3u * o->settle_revs + 1u : 0u;
    r->ring_spr = o->spectrum_spr;
    r->ring_hspr = o->history_spr;
    r->ring_spec = r->cap_ring ? malloc((size_t)r->cap_ring * 2u * o->spectrum_spr * sizeof(double)) : NULL;
    r->ring_hist = r->cap_ring && o->history_spr
        ? malloc((size_t)r->cap_ring * o->history_spr * RBS_NPC * sizeof(double)) : NULL;
    if (!r->poincare || !r->spec_y1 || !r->spec_y2 || (r->cap_hist && !r->hist) || (r->cap_ring && !r->ring_spec)
        || (r->cap_ring && o->history_spr && !r->ring_hist)) {
        rbs_sim_result_free(r);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for a %u-revolution run", o->revolutions);
    }
    *out = r;
    return RBS_OK;
}

void rbs_sim_result_free(rbs_sim_result *r)
{
    if (!r)
        return;
    double *const bufs[] = {r->poincare, r->spec_y1, r->spec_y2, r->hist, r->ring_spec, r->ring_hist};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++)
        free(bufs[i]);
    free(r);
}

/* Running extreme of one coordinate on a uniform grid, with the neighbours for parabolic refinement. */
typedef struct {
    double p2, p1;        /* two previous samples */
    long n;               /* samples seen */
    double raw_max, raw_min;
    double tmax[3], tmin[3];
    int has_max, has_min;
} extreme;

static void ext_push(extreme *e, double s)
{
    if (e->n == 0) {
        e->raw_max = e->raw_min = s;
    } else {
        e->raw_max = fmax(e->raw_max, s);
        e->raw_min = fmin(e->raw_min, s);
    }
    if (e->n >= 2) {
        if (e->p1 >= e->p2 && e->p1 > s && (!e->has_max || e->p1 > e->tmax[1])) {
            e->tmax[0] = e->p2, e->tmax[1] = e->p1, e->tmax[2] = s;
            e->has_max = 1;
        }
        if (e->p1 <= e->p2 && e->p1 < s && (!e->has_min || e->p1 < e->tmin[1])) {
            e->tmin[0] = e->p2, e->tmin[1] = e->p1, e->tmin[2] = s;
            e->has_min = 1;
        }
    }
    e->p2 = e->p1;
    e->p1 = s;
    e->n++;
}

static double vertex(const double *t)
{
    const double den = t[0] - 2.0 * t[1] + t[2];
    if (den == 0.0)
        return t[1];
    return t[1] - (t[0] - t[2]) * (t[0] - t[2]) / (8.0 * den);
}

static double ext_amplitude(const extreme *e)
{
    double mx = e->raw_max, mn = e->raw_min;
    if (e->has_max)
        mx = fmax(mx, vertex(e->tmax));
    if (e->has_min)
        mn = fmin(mn, vertex(e->tmin));
    return 0.5 * (mx - mn);
}

/* The dense polynomial p(θ) = Σ a[k] θ^k of one component over a step (θ in [0, 1]). */
static double poly_val(const double *a, double th)
{
    return a[0] + th * (a[1] + th * (a[2] + th * (a[3] + th * a[4])));
}

static double poly_d1(const double *a, double th)
{
    return a[1] + th * (2.0 * a[2] + th * (3.0 * a[3] + th * 4.0 * a[4]));
}

static double poly_d2(const double *a, double th)
{
    return 2.0 * a[2] + th * (6.0 * a[3] + th * 12.0 * a[4]);
}

/* ∫_u^v p(θ) dθ */
static double poly_int(const double *a, double u, double v)
{
    double s = 0.0, pu = u, pv = v;
    for (int k = 0; k < 5; k++) {
        s += a[k] * (pv - pu) / (double)(k + 1);
        pu *= u;
        pv *= v;
    }
    return s;
}

/* Root of p' in [lo, hi] where p'(lo) and p'(hi) have opposite signs: Newton kept inside the bracket
 * (bisection when it would leave it), to 1e-15 in θ. p'(θ*) = 0, so an error δ in θ* costs only p''δ²/2. */
static double d1_root(const double *a, double lo, double hi, double flo)
{
    double x = 0.5 * (lo + hi);
    for (int it = 0; it < 60 && hi - lo > 1e-15; it++) {
        const double f = poly_d1(a, x), g = poly_d2(a, x);
        if (f == 0.0)
            return x;
        if ((f < 0.0) == (flo < 0.0))
            lo = x, flo = f;
        else
            hi = x;
        double xn = g != 0.0 ? x - f / g : 0.5 * (lo + hi);
        if (!(xn > lo && xn < hi))
            xn = 0.5 * (lo + hi);
        if (fabs(xn - x) < 1e-16)
            return xn;
        x = xn;
    }
    return x;
}

/* Extend [*mn, *mx] by the range of p over [u, v]: the ends, and the roots of p' (the cubic p' is monotone
 * between the roots of p'', a quadratic, so each piece holds at most one root, bracketed by a sign change). */
static void poly_range(const double *a, double u, double v, double *mx, double *mn)
{
    /* monotone on [0, 1] when |p'(θ) − a1| <= 2|a2| + 3|a3| + 4|a4| < |a1|: the range is that of the ends
     * (what the root search below finds too); most steps away from a turning point end here */
    if (fabs(a[1]) > 2.0 * fabs(a[2]) + 3.0 * fabs(a[3]) + 4.0 * fabs(a[4])) {
        const double pu = poly_val(a, u), pv = poly_val(a, v);
        *mn = fmin(*mn, fmin(pu, pv)), *mx = fmax(*mx, fmax(pu, pv));
        return;
    }
    double br[4];
    int nb = 0;
    br[nb++] = u;
    const double A = 12.0 * a[4], B = 6.0 * a[3], Cq = 2.0 * a[2]; /* p'' = A θ² + B θ + Cq */
    double r[2];
    int nr = 0;
    if (A != 0.0) {
        const double disc = B * B - 4.0 * A * Cq;
        if (disc >= 0.0) {
            const double q = -0.5 * (B + copysign(sqrt(disc), B));
            if (q != 0.0) {
                r[nr++] = q / A;
                r[nr++] = Cq / q;
            } else {
                r[nr++] = 0.0;
            }
        }
    } else if (B != 0.0) {
        r[nr++] = -Cq / B;
    }
    if (nr == 2 && r[0] > r[1]) {
        const double t = r[0];
        r[0] = r[1], r[1] = t;
    }
    for (int i = 0; i < nr; i++)
        if (r[i] > u && r[i] < v)
            br[nb++] = r[i];
    br[nb++] = v;
    double lo = *mn, hi = *mx;
    double f0 = poly_d1(a, br[0]);
    for (int i = 0; i < nb; i++) {
        const double pv = poly_val(a, br[i]);
        lo = fmin(lo, pv), hi = fmax(hi, pv);
        if (i + 1 < nb) {
            const double f1 = poly_d1(a, br[i + 1]);
            if ((f0 < 0.0 && f1 > 0.0) || (f0 > 0.0 && f1 < 0.0)) {
                const double x = d1_root(a, br[i], br[i + 1], f0);
                const double px = poly_val(a, x);
                lo = fmin(lo, px), hi = fmax(hi, px);
            }
            f0 = f1;
        }
    }
    *mn = lo, *mx = hi;
}

static int cmp_double(const void *pa, const void *pb)
{
    const double x = *(const double *)pa, y = *(const double *)pb;
    return (x > y) - (x < y);
}

/* Two-sample Kolmogorov–Smirnov statistic sup |F_a − F_b| of two samples of n values (sorted in place). */
static double ks_stat(double *a, double *b, unsigned n)
{
    qsort(a, n, sizeof *a, cmp_double);
    qsort(b, n, sizeof *b, cmp_double);
    unsigned i = 0, j = 0;
    double d = 0.0;
    while (i < n && j < n) {
        const double x = fmin(a[i], b[j]);
        while (i < n && a[i] <= x)
            i++;
        while (j < n && b[j] <= x)
            j++;
        d = fmax(d, fabs((double)i - (double)j) / (double)n);
    }
    return d;
}

/* Per-revolution record of the transient for the settled-attractor test and the reuse of its windows
 * (ring of 3W revolutions; revolution r, 1-based, in slot (r − 1) mod 3W). */
#define RING_REVS (3 * RBS_SIM_SETTLE_MAX)
typedef struct {
    double mx[RING_REVS][4], mn[RING_REVS][4], sum[RING_REVS][4]; /* extremes, ∫ x dt [C s] per revolution */
    double P[RING_REVS][RBS_NPC];                                 /* Poincaré point at its end */
    double r1[RING_REVS], r2[RING_REVS], ph[RING_REVS];
    unsigned long n; /* revolutions recorded */
} settle_ring;

/* Do windows a and b (window j = revolutions n−(j+1)W+1 .. n−jW) agree (criterion in the file comment)? */
static int windows_agree(const settle_ring *sr, unsigned W, unsigned L, unsigned wa, unsigned wb, double tol,
                         double ksmax)
{
    const unsigned long a0 = sr->n - (wa + 1ul) * W, b0 = sr->n - (wb + 1ul) * W; /* 0-based first revolutions */
    for (int q = 0; q < 4; q++) {
        double amx = -INFINITY, amn = INFINITY, bmx = -INFINITY, bmn = INFINITY;
        for (unsigned i = 0; i < W; i++) {
            const unsigned ia = (unsigned)((a0 + i) % L), ib = (unsigned)((b0 + i) % L);
            amx = fmax(amx, sr->mx[ia][q]), amn = fmin(amn, sr->mn[ia][q]);
            bmx = fmax(bmx, sr->mx[ib][q]), bmn = fmin(bmn, sr->mn[ib][q]);
        }
        if (!(fabs((amx - amn) - (bmx - bmn)) <= 2.0 * tol && fabs((amx + amn) - (bmx + bmn)) <= 2.0 * tol))
            return 0;
    }
    const double *src[3] = {sr->r1, sr->r2, sr->ph};
    for (int v = 0; v < 3; v++) {
        double a[RBS_SIM_SETTLE_MAX], b[RBS_SIM_SETTLE_MAX];
        for (unsigned i = 0; i < W; i++) {
            a[i] = src[v][(a0 + i) % L];
            b[i] = src[v][(b0 + i) % L];
        }
        if (!(ks_stat(a, b, W) <= ksmax))
            return 0;
    }
    return 1;
}

/* The settle decision at the end of revolution n: 0 = not settled; else the number of revolutions, ending at
 * n, whose windows agree pairwise: 2W (windows A, B) or 3W (C, A, B) when reuse asks for three. */
static unsigned settled(const settle_ring *sr, unsigned W, double tol, double ksmax, int three)
{
    const unsigned L = 3 * W;
    if (sr->n < 2ul * W)
        return 0;
    /* near period-1 (disk Poincaré spread below RBS_SIM_SETTLE_SPREAD in window A or B) two windows agree
     * also while the motion slowly grows from an unstable orbit or decays to a stable one: not settled */
    for (unsigned w = 0; w < 2; w++) {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (unsigned i = 0; i < W; i++) {
            const unsigned j = (unsigned)((sr->n - (w + 1ul) * W + i) % L);
            for (int q = 0; q < 2; q++)
                lo[q] = fmin(lo[q], sr->P[j][q]), hi[q] = fmax(hi[q], sr->P[j][q]);
        }
        if (!(fmax(hi[0] - lo[0], hi[1] - lo[1]) >= RBS_SIM_SETTLE_SPREAD))
            return 0;
    }
    if (!windows_agree(sr, W, L, 1, 0, tol, ksmax))
        return 0;
    if (three && sr->n >= 3ul * W && windows_agree(sr, W, L, 2, 1, tol, ksmax)
        && windows_agree(sr, W, L, 2, 0, tol, ksmax))
        return 3 * W;
    return 2 * W;
}

static int all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* The integrator reports "outside the domain" whenever the RHS refuses a stage state. A NaN or inf in the
 * RHS output (a NaN-producing parameter, an overflow) reaches the next stage's state, where ε = NaN is
 * refused too: that is divergence, not contact. Tell them apart at the last accepted state: contact when
 * the RHS there is finite (the trajectory ran into the wall), divergence when the RHS itself is not. */
static int domain_outcome(const rbs_rotor *rot, const rbs_integrator *it)
{
    double f[RBS_NSTATE];
    const double *y = rbs_integrator_y(it);
    if (!all_finite(y, RBS_NSTATE))
        return RBS_OUTCOME_DIVERGED;
    if (rbs_rotor_rhs(rbs_integrator_t(it), y, f, (void *)rot) != 0)
        return RBS_OUTCOME_CONTACT;
    return all_finite(f, RBS_NSTATE) ? RBS_OUTCOME_CONTACT : RBS_OUTCOME_DIVERGED;
}

/* One history / Poincaré record at t from the dense output: x1 y1 x2 y2 and their velocities, scaled. */
static void hist_point(const rbs_integrator *it, double t, const double *inv, double *hh)
{
    double v[RBS_NSTATE];
    rbs_integrator_dense(it, t, 0, RBS_NSTATE, v);
    hh[0] = v[0] * inv[0], hh[1] = v[1] * inv[1], hh[2] = v[2] * inv[2], hh[3] = v[3] * inv[3];
    hh[4] = v[6] * inv[6], hh[5] = v[7] * inv[7], hh[6] = v[8] * inv[8], hh[7] = v[9] * inv[9];
}

/* Revolution rev0 + 1 (0-based rev0), recorded in the rings during the transient, becomes kept revolution
 * i: its Poincaré point, spectrum samples, history samples (those inside the history range), extremes and
 * integral go to the kept window's outputs. */
static void reuse_revolution(rbs_sim_result *res, const settle_ring *ring, unsigned long rev0, unsigned i,
                             unsigned W, unsigned Ls, const rbs_sim_opts *o, unsigned hist_div,
                             unsigned long hist_from, double *kmx, double *kmn, double *sum)
{
    const unsigned a = (unsigned)(rev0 % (3ul * W));
    const size_t b = (size_t)(rev0 % Ls);
    if (res->n_poincare < res->cap_poincare)
        memcpy(res->poincare + RBS_NPC * res->n_poincare++, ring->P[a], sizeof ring->P[a]);
    for (int q = 0; q < 4; q++) {
        kmx[q] = fmax(kmx[q], ring->mx[a][q]), kmn[q] = fmin(kmn[q], ring->mn[a][q]);
        sum[q] += ring->sum[a][q];
    }
    const double *rs = res->ring_spec + b * 2u * o->spectrum_spr;
    for (unsigned m = 0; m < o->spectrum_spr && res->n_spec < res->cap_spec; m++) {
        res->spec_y1[res->n_spec] = rs[m];
        res->spec_y2[res->n_spec] = rs[o->spectrum_spr + m];
        res->n_spec++;
    }
    for (unsigned m = 0; hist_div && m < o->history_spr; m++) {
        const unsigned long j = (unsigned long)i * o->amp_spr + (unsigned long)m * hist_div;
        if (j >= hist_from && res->n_hist < res->cap_hist)
            memcpy(res->hist + RBS_NPC * res->n_hist++, res->ring_hist + (b * o->history_spr + m) * RBS_NPC,
                   RBS_NPC * sizeof(double));
    }
}

/* The period-1 kept window of one integrated revolution, repeated: the Poincaré point, spectrum samples and
 * history samples of that revolution copied kept times (history: its last history_revs revolutions). */
static void repeat_orbit(rbs_sim_result *res, const rbs_sim_opts *o, unsigned kept)
{
    for (size_t i = 1; i < kept && res->n_poincare == i && i < res->cap_poincare; i++, res->n_poincare++)
        memcpy(res->poincare + RBS_NPC * i, res->poincare, RBS_NPC * sizeof(double));
    const size_t ns = res->n_spec;
    for (size_t i = ns; ns && i < (size_t)kept * ns && i < res->cap_spec; i++, res->n_spec++) {
        res->spec_y1[i] = res->spec_y1[i % ns];
        res->spec_y2[i] = res->spec_y2[i % ns];
    }
    if (o->history_spr && res->n_hist) {
        const size_t nh = res->n_hist;
        const unsigned hr = o->history_revs && o->history_revs < kept ? o->history_revs : kept;
        for (size_t i = nh; i < (size_t)hr * nh && i < res->cap_hist; i++, res->n_hist++)
            memcpy(res->hist + RBS_NPC * i, res->hist + RBS_NPC * (i % nh), RBS_NPC * sizeof(double));
    }
}

/* Shooting attempt at the end of a transient revolution (state sv at t_k, the last n Poincaré displacements
 * in the ring rec): when the last 10 points spread less than 0.05 C and less than the 10 before (near period-1,
 * still decaying), Newton on the stroboscopic map from sv; accepted when it converges (rbs_periodic_solve's
 * 1e-10 residual), the orbit is stable (max |mu| < 1) and sv lies within twice the recent spread of it (the
 * orbit the trajectory approaches). Returns 1 (accepted, res->shoot_x0 holds the orbit's state), 0 (tried, not
 * accepted), 2 (not near period-1: not tried), -1 (set-up failed). */
static int try_shoot(struct rbs_periodic *p, const rbs_sim_opts *o, double W, const double *sv,
                     double (*rec)[4], unsigned long n, rbs_sim_result *res)
{
    if (n < 20)
        return 2;
    double s_new = 0.0, s_old = 0.0;
    for (int q = 0; q < 4; q++) {
        double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
        for (unsigned long i = 0; i < 10; i++) {
            const double vn = rec[(n - 1 - i) % 20][q], vo = rec[(n - 11 - i) % 20][q];
            a = fmin(a, vn), b = fmax(b, vn), c = fmin(c, vo), d = fmax(d, vo);
        }
        s_new = fmax(s_new, b - a), s_old = fmax(s_old, d - c);
    }
    if (!(s_new < 0.05 && s_new < s_old))
        return 2;
    rbs_error e;
    rbs_error_clear(&e);
    if (rbs_periodic_param(p) != W && rbs_periodic_set_param(p, W, &e) != RBS_OK)
        return -1;
    rbs_periodic_opts po;
    rbs_periodic_opts_default(&po);
    po.tolerance = o->tolerance;
    rbs_periodic_orbit orb;
    const int st = rbs_periodic_solve(p, &po, sv, &orb, &e);
    res->shoot_nfev += orb.nfev;
    if (st != RBS_OK || !(orb.max_abs < 1.0))
        return 0;
    const double *sc = rbs_periodic_scale(p);
    double dist = 0.0;
    for (int q = 0; q < 4; q++)
        dist = fmax(dist, fabs(orb.x0[q] - sv[q]) / sc[q]);
    if (!(dist <= 2.0 * s_new + 1e-9))
        return 0;
    memcpy(res->shoot_x0, orb.x0, sizeof res->shoot_x0);
    return 1;
}

int rbs_sim_run(const rbs_rotor *rot, rbs_integrator *it, const rbs_sim_opts *o, const double *y0,
                rbs_sim_result *res, rbs_error *err)
{
    int st = rbs_sim_opts_check(o, err);
    if (st != RBS_OK)
        return st;
    const double W = rbs_rotor_speed(rot), T = 2.0 * M_PI / W;
    double sc[RBS_NSTATE], atol[RBS_NSTATE], inv[RBS_NSTATE];
    rbs_rotor_scales(rot, sc);
    for (int i = 0; i < RBS_NSTATE; i++) {
        atol[i] = o->tolerance * sc[i];
        inv[i] = 1.0 / sc[i];
    }
    res->speed = W;
    res->method = rbs_rotor_method(rot);
    res->outcome = RBS_OUTCOME_OK;
    res->outcome_rev = 0;
    res->step_reached = res->rhs_in_rev = 0.0;
    res->n_poincare = res->n_spec = res->n_hist = 0;
    res->kept_reused = 0;
    res->clamped_share = 0.0;
    memcpy(res->start_state, y0, sizeof res->start_state);
    memset(res->amplitude, 0, sizeof res->amplitude);
    memset(res->mean, 0, sizeof res->mean);

    rbs_ode_opts oo = {.rtol = o->tolerance, .atol = atol, .h_init = T / 200.0, .h_max = T / 8.0,
                       .cancel = o->cancel};
    st = rbs_integrator_reset(it, rbs_rotor_rhs, (void *)rot, &oo, 0.0, y0, err);
    if (st == RBS_INTEG_DOMAIN) {
        rbs_error_clear(err);
        res->outcome = all_finite(y0, RBS_NSTATE) ? RBS_OUTCOME_CONTACT : RBS_OUTCOME_DIVERGED;
        res->outcome_rev = 1;
        memcpy(res->final_state, y0, sizeof res->final_state);
        res->stats = rbs_integrator_get_stats(it);
        return RBS_OK;
    }
    if (st != RBS_OK)
        return st;

    const unsigned kept = o->revolutions - o->transient;
    unsigned kept_start = o->transient;          /* first revolution index of the kept window */
    unsigned long k_next = 1;                    /* next Poincaré index: t = k T */
    unsigned long j_next = 0;                    /* next fine-grid index inside the kept window */
    const unsigned spec_div = o->amp_spr / o->spectrum_spr;
    const unsigned hist_div = o->history_spr ? o->amp_spr / o->history_spr : 0;
    /* fine-grid indices visited: every one when sampling the amplitudes, else only those spectra or history use */
    unsigned j_stride = spec_div;
    if (o->amp_sampled)
        j_stride = 1;
    else if (hist_div)
        for (unsigned g = hist_div; g;) { /* gcd(spec_div, hist_div) */
            const unsigned r = j_stride % g;
            j_stride = g, g = r;
        }
    unsigned long nfine = (unsigned long)kept * o->amp_spr; /* one revolution when the orbit repeats */
    unsigned long hist_from = o->history_spr
        ? (unsigned long)(kept - (o->history_revs && o->history_revs < kept ? o->history_revs : kept)) * o->amp_spr
        : 0;
    double prevP[RBS_NPC] = {0};
    int have_prev = 0, agree = 0;
    extreme ex[4];
    memset(ex, 0, sizeof ex);
    double sum[4] = {0, 0, 0, 0};
    double kmx[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY}, kmn[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    double rmx[4], rmn[4]; /* extremes of the current transient revolution */
    for (int q = 0; q < 4; q++)
        rmx[q] = -INFINITY, rmn[q] = INFINITY;
    const unsigned Wset = o->early_exit ? o->settle_revs : 0;
    settle_ring *ring = NULL, ring_buf;
    if (Wset) {
        ring = &ring_buf;
        ring->n = 0;
    }
    /* reuse of the settle windows as the kept window's start: the transient's uniform samples go to a ring */
    const int reuse = Wset && o->settle_reuse && !o->amp_sampled && res->cap_ring >= 3 * Wset + 1
        && res->ring_spr == o->spectrum_spr && (!hist_div || (res->ring_hist && res->ring_hspr == o->history_spr));
    const unsigned Ls = 3 * Wset + 1; /* revolutions in the sample ring */
    unsigned reused = 0;
    unsigned long f_next = 0; /* next transient fine-grid index (revolution f / amp_spr, point f mod amp_spr) */
    double rsum[4] = {0, 0, 0, 0};
    /* period-1 kept window of one integrated revolution (p1_repeat); shooting bookkeeping */
    int repeat = 0;
    unsigned long nfev_done = 0;  /* RHS evaluations of integrator runs before a restart from a shooting orbit */
    double recent[20][4];         /* displacements of the last 20 Poincaré points (ring) */
    unsigned long n_recent = 0, shoot_next = o->shoot ? o->shoot_after : 0;
    unsigned shoot_tries = 0;
    res->shoot_nfev = 0;
    res->shot = 0;
    double clamped_time = 0.0;
    const double dt_fine = T / (double)o->amp_spr;
    double t_end = (double)(kept_start + kept) * T;
    unsigned long rev_cur = 0, rev_nfev0 = rbs_integrator_get_stats(it).nfev; /* work cap bookkeeping */

    for (;;) {
        if (rbs_integrator_t(it) >= t_end)
            break;
        st = rbs_integrator_step(it, t_end, err);
        if (st == RBS_INTEG_DOMAIN) {
            rbs_error_clear(err);
            res->outcome = domain_outcome(rot, it);
            break;
        }
        if (st == RBS_ENUMERIC) {
            rbs_error_clear(err);
            res->outcome = RBS_OUTCOME_DIVERGED;
            break;
        }
        if (st != RBS_OK)
            return st; /* RBS_EINTR included: the caller stops */
        const double t0 = rbs_integrator_t_prev(it), t1 = rbs_integrator_t(it);
        /* work cap: RHS evaluations since the current revolution began */
        if (o->max_rhs_per_rev > 0.0) {
            const unsigned long nfev = rbs_integrator_get_stats(it).nfev, rev = (unsigned long)floor(t0 / T);
            if (rev != rev_cur) {
                rev_cur = rev;
                rev_nfev0 = nfev;
            } else if ((double)(nfev - rev_nfev0) > o->max_rhs_per_rev) {
                res->outcome = RBS_OUTCOME_STIFF;
                res->step_reached = t1 - t0;
                res->rhs_in_rev = (double)(nfev - rev_nfev0);
                break;
            }
        }
        const double *y = rbs_integrator_y(it);
        if (rbs_rotor_clamped(rot, y))
            clamped_time += t1 - t0;
        /* contact on the accepted state (the RHS refuses stages outside, so this is a safety net) */
        {
            const double C2 = sc[0] * sc[0], c2 = sc[2] * sc[2]; /* squared radii: no hypot per step */
            if (y[0] * y[0] + y[1] * y[1] >= C2 || y[2] * y[2] + y[3] * y[3] >= c2 || y[4] * y[4] + y[5] * y[5] >= c2) {
                res->outcome = RBS_OUTCOME_CONTACT;
                break;
            }
        }
        /* the step split at the revolution ends t_k = k T in (t0, t1]: extremes and mean of each piece go to
         * the kept window or (settle test) to the current transient revolution; then the Poincaré point */
        const double h = t1 - t0;
        /* transient uniform samples for a later reuse (revolutions before the kept window's current start) */
        while (reuse) {
            const unsigned long rev0 = f_next / o->amp_spr, m = f_next % o->amp_spr;
            if (rev0 >= kept_start)
                break;
            const double tf = (double)rev0 * T + (double)m * dt_fine;
            if (tf > t1)
                break;
            if (tf >= t0) {
                const size_t slot = (size_t)(rev0 % Ls);
                if (m % spec_div == 0) {
                    double s[3];
                    rbs_integrator_dense(it, tf, 1, 3, s);
                    double *rs = res->ring_spec + slot * 2u * o->spectrum_spr;
                    rs[m / spec_div] = s[0] * inv[1];
                    rs[o->spectrum_spr + m / spec_div] = s[2] * inv[3];
                }
                if (hist_div && m % hist_div == 0)
                    hist_point(it, tf, inv, res->ring_hist + (slot * o->history_spr + m / hist_div) * RBS_NPC);
            }
            f_next += j_stride;
        }
        const int need_poly = !o->amp_sampled || Wset;
        double pc[4][5];
        if (need_poly)
            for (int q = 0; q < 4; q++) {
                rbs_integrator_dense_poly(it, (size_t)q, pc[q]);
                for (int m = 0; m < 5; m++)
                    pc[q][m] *= inv[q];
            }
        double ta = t0;
        int restarted = 0;
        for (;;) {
            const double tk = (double)k_next * T;
            const double tb = fmin(tk, t1);
            const int kept_piece = k_next > kept_start;
            if (need_poly && tb > ta && h > 0.0 && (kept_piece ? !o->amp_sampled : Wset != 0)) {
                const double u = (ta - t0) / h, v = tb < t1 ? (tb - t0) / h : 1.0;
                for (int q = 0; q < 4; q++) {
                    if (kept_piece) {
                        poly_range(pc[q], u, v, &kmx[q], &kmn[q]);
                        sum[q] += h * poly_int(pc[q], u, v);
                    } else {
                        poly_range(pc[q], u, v, &rmx[q], &rmn[q]);
                        if (reuse)
                            rsum[q] += h * poly_int(pc[q], u, v);
                    }
                }
            }
            if (tk > t1)
                break;
            /* Poincaré point at t_k */
            double sv[RBS_NSTATE], P[RBS_NPC];
            rbs_integrator_dense(it, tk, 0, RBS_NSTATE, sv);
            P[0] = sv[0] * inv[0], P[1] = sv[1] * inv[1], P[2] = sv[2] * inv[2], P[3] = sv[3] * inv[3];
            P[4] = sv[6] * inv[6], P[5] = sv[7] * inv[7], P[6] = sv[8] * inv[8], P[7] = sv[9] * inv[9];
            if (k_next > kept_start) {
                /* points at t_k, k = kept_start+1 .. kept_start+kept: one per kept revolution */
                if (res->n_poincare < res->cap_poincare)
                    memcpy(res->poincare + RBS_NPC * res->n_poincare++, P, sizeof P);
            } else if (o->early_exit) {
                if (have_prev) {
                    double d = 0.0;
                    for (int q = 0; q < 4; q++) /* displacements, clearance units */
                        d = fmax(d, fabs(P[q] - prevP[q]));
                    agree = (d < 1e-9) ? agree + 1 : 0;
                    if (agree >= 3 && k_next < kept_start) {
                        kept_start = (unsigned)k_next;
                        repeat = o->p1_repeat;
                        t_end = (double)(kept_start + (repeat ? 1u : kept)) * T;
                        if (repeat)
                            hist_from = 0, nfine = o->amp_spr;
                    }
                }
                memcpy(prevP, P, sizeof P);
                have_prev = 1;
                memcpy(recent[n_recent++ % 20], P, 4 * sizeof(double));
                if (shoot_next && k_next >= shoot_next && k_next < kept_start && shoot_tries < 3) {
                    const int sh = try_shoot(o->shoot, o, W, sv, recent, n_recent, res);
                    if (sh < 0)
                        return err ? rbs_error_set(err, RBS_ENUMERIC, "shooting set-up failed at %g rad/s", W)
                                   : RBS_ENUMERIC;
                    if (sh == 0 || sh == 1)
                        shoot_tries++, shoot_next = k_next + 50; /* 2: not near period-1 yet, try again next revolution */
                    if (sh == 1) {
                        /* restart on the orbit at t_k: the kept window starts there */
                        nfev_done += rbs_integrator_get_stats(it).nfev;
                        st = rbs_integrator_reset(it, rbs_rotor_rhs, (void *)rot, &oo, tk, res->shoot_x0, err);
                        if (st != RBS_OK)
                            return st == RBS_INTEG_DOMAIN ? rbs_error_set(err, RBS_ENUMERIC, "shooting orbit refused")
                                                          : st;
                        kept_start = (unsigned)k_next;
                        repeat = o->p1_repeat;
                        t_end = (double)(kept_start + (repeat ? 1u : kept)) * T;
                        if (repeat)
                            hist_from = 0, nfine = o->amp_spr;
                        rev_nfev0 = 0;
                        res->shot = 1;
                        restarted = 1;
                        k_next++;
                        break;
                    }
                }
                if (ring && k_next < kept_start) {
                    const unsigned i = (unsigned)(ring->n % (3ul * Wset));
                    for (int q = 0; q < 4; q++) {
                        ring->mx[i][q] = rmx[q], ring->mn[i][q] = rmn[q], ring->sum[i][q] = rsum[q];
                        rmx[q] = -INFINITY, rmn[q] = INFINITY, rsum[q] = 0.0;
                    }
                    memcpy(ring->P[i], P, sizeof P);
                    ring->r1[i] = hypot(P[0], P[1]);
                    ring->r2[i] = hypot(P[2], P[3]);
                    ring->ph[i] = atan2(P[1], P[0]);
                    ring->n++;
                    const unsigned agree_revs =
                        settled(ring, Wset, o->settle_tol, o->settle_ks, reuse && kept >= 3 * Wset);
                    if (agree_revs) {
                        reused = reuse ? (agree_revs < kept ? agree_revs : kept) : 0;
                        kept_start = (unsigned)k_next - reused;
                        t_end = (double)(kept_start + kept) * T;
                        j_next = (unsigned long)reused * o->amp_spr;
                        for (unsigned r = 0; r < reused; r++)
                            reuse_revolution(res, ring, (unsigned long)kept_start + r, r, Wset, Ls, o, hist_div,
                                             hist_from, kmx, kmn, sum);
                    }
                }
            }
            k_next++;
            ta = tk;
        }
        if (restarted)
            continue;
        /* uniform grid of the kept window in (t0, t1]: spectra, history (and sampled amplitudes) */
        const double tw = (double)kept_start * T;
        while (j_next < nfine) {
            const double tj = tw + (double)j_next * dt_fine;
            if (tj > t1)
                break;
            if (tj >= t0) {
                double s[4];
                rbs_integrator_dense(it, tj, 0, 4, s);
                if (o->amp_sampled)
                    for (int q = 0; q < 4; q++) {
                        const double v = s[q] * inv[q];
                        ext_push(&ex[q], v);
                        sum[q] += v;
                    }
                if (j_next % spec_div == 0 && res->n_spec < res->cap_spec) {
                    res->spec_y1[res->n_spec] = s[1] * inv[1];
                    res->spec_y2[res->n_spec] = s[3] * inv[3];
                    res->n_spec++;
                }
                if (hist_div && j_next >= hist_from && j_next % hist_div == 0 && res->n_hist < res->cap_hist)
                    hist_point(it, tj, inv, res->hist + RBS_NPC * res->n_hist++);
            }
            j_next += j_stride;
        }
    }
    const double tnow = rbs_integrator_t(it);
    memcpy(res->final_state, rbs_integrator_y(it), sizeof res->final_state);
    res->stats = rbs_integrator_get_stats(it);
    res->stats.nfev += nfev_done;
    res->kept_revs = kept;
    res->transient_used = kept_start;
    res->revs_run = kept_start + (repeat ? 1u : kept);
    res->kept_reused = reused;
    res->clamped_share = tnow > 0 ? clamped_time / tnow : 0.0;
    if (res->outcome != RBS_OUTCOME_OK) {
        res->outcome_rev = (unsigned)floor(tnow / T) + 1;
        return RBS_OK;
    }
    if (repeat)
        repeat_orbit(res, o, kept);
    for (int q = 0; q < 4; q++) {
        if (o->amp_sampled) {
            res->amplitude[q] = ext_amplitude(&ex[q]);
            res->mean[q] = ex[q].n ? sum[q] / (double)ex[q].n : 0.0;
        } else {
            res->amplitude[q] = kmx[q] >= kmn[q] ? 0.5 * (kmx[q] - kmn[q]) : 0.0;
            res->mean[q] = sum[q] / ((double)(repeat ? 1u : kept) * T);
        }
    }
    return RBS_OK;
}
