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
 *    kept window is integrated. Without reuse the kept window follows revolution k. When A and B do not
 *    agree, from k >= 4W the long windows k−4W+1 .. k−2W and k−2W+1 .. k (2W revolutions each) are compared
 *    by the same test: a torus's envelope over 2W revolutions is resolved about four times better than over
 *    W (its two phases line up to within 2π/2W instead of 2π/W), so a settled torus whose W-window envelopes
 *    differ by more than settle_tol only through that sampling passes there (kept_reused = min(4W, kept)).
 * Work that always ends: a revolution that needs more than max_rhs_per_rev RHS evaluations ends the run
 * with the outcome "stiff" (step size and work recorded), and the stop flag is passed to the integrator. */
#include "rbs/sim.h"

#include <math.h>
#include "rbs/periodic.h"
#include <stdlib.h>
#include <string.h>

/* Larger / smaller of two numbers that are never NaN here (extremes start at ±INFINITY, samples are finite):
 * the comparison inlines, where fmax/fmin are library calls (about 2 % of a sweep's time). */
static inline double dmax(double a, double b)
{
    return a > b ? a : b;
}

static inline double dmin(double a, double b)
{
    return a < b ? a : b;
}

/* The stiff stretches' method of the default options: RODAS until Radau IIA is validated on the sweeps
 * (doc/method.md §4); a measurement build may set it with -DRBS_SIM_STIFF_METHOD=1. */
#ifndef RBS_SIM_STIFF_METHOD
#define RBS_SIM_STIFF_METHOD RBS_STIFF_RODAS
#endif

void rbs_sim_opts_default(rbs_sim_opts *o)
{
    *o = (rbs_sim_opts){.revolutions = 450, .transient = 300, .tolerance = 1e-8, .early_exit = 1, .spectrum_spr = 64,
                        .amp_spr = 1024, .settle_revs = 50, .settle_tol = 2e-4, .settle_ks = 0.2, .settle_reuse = 1,
                        .p1_repeat = 1, .shoot_after = 30, .fast = 1, .max_rhs_per_rev = RBS_SIM_MAX_RHS_PER_REV,
                        .stiff = RBS_STIFF_AUTO, .stiff_spr = RBS_SIM_STIFF_SPR, .period_n = 1,
                        .stiff_method = RBS_SIM_STIFF_METHOD};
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
    r->spec_x1 = malloc(r->cap_spec * sizeof(double));
    r->spec_x2 = malloc(r->cap_spec * sizeof(double));
    r->hist = r->cap_hist ? malloc(r->cap_hist * RBS_NPC * sizeof(double)) : NULL;
    /* per-revolution samples of the transient that a settled kept window may reuse (3W + 1 revolutions: the
     * three windows and the revolution being sampled while the decision is taken) */
    r->cap_ring = (o->early_exit && o->settle_revs && o->settle_reuse && !o->amp_sampled)
        ? 3u * o->settle_revs + 1u : 0u;
    r->ring_spr = o->spectrum_spr;
    r->ring_hspr = o->history_spr;
    r->ring_spec = r->cap_ring ? malloc((size_t)r->cap_ring * 4u * o->spectrum_spr * sizeof(double)) : NULL;
    r->ring_hist = r->cap_ring && o->history_spr
        ? malloc((size_t)r->cap_ring * o->history_spr * RBS_NPC * sizeof(double)) : NULL;
    if (!r->poincare || !r->spec_y1 || !r->spec_y2 || !r->spec_x1 || !r->spec_x2 || (r->cap_hist && !r->hist) || (r->cap_ring && !r->ring_spec)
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
    double *const bufs[] = {r->poincare, r->spec_y1, r->spec_y2, r->spec_x1, r->spec_x2, r->hist, r->ring_spec, r->ring_hist};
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
        e->raw_max = dmax(e->raw_max, s);
        e->raw_min = dmin(e->raw_min, s);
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
        mx = dmax(mx, vertex(e->tmax));
    if (e->has_min)
        mn = dmin(mn, vertex(e->tmin));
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
        *mn = dmin(*mn, dmin(pu, pv)), *mx = dmax(*mx, dmax(pu, pv));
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
        lo = dmin(lo, pv), hi = dmax(hi, pv);
        if (i + 1 < nb) {
            const double f1 = poly_d1(a, br[i + 1]);
            if ((f0 < 0.0 && f1 > 0.0) || (f0 > 0.0 && f1 < 0.0)) {
                const double x = d1_root(a, br[i], br[i + 1], f0);
                const double px = poly_val(a, x);
                lo = dmin(lo, px), hi = dmax(hi, px);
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

/* Two-sample Kolmogorov–Smirnov statistic sup |F_a − F_b| of samples of na and nb values, both sorted. */
static double ks_sorted(const double *a, size_t na, const double *b, size_t nb)
{
    size_t i = 0, j = 0;
    double d = 0.0;
    while (i < na && j < nb) {
        const double x = dmin(a[i], b[j]);
        while (i < na && a[i] <= x)
            i++;
        while (j < nb && b[j] <= x)
            j++;
        d = dmax(d, fabs((double)i / (double)na - (double)j / (double)nb));
    }
    return d;
}

/* The same for two samples of n values each (sorted in place). */
static double ks_stat(double *a, double *b, unsigned n)
{
    qsort(a, n, sizeof *a, cmp_double);
    qsort(b, n, sizeof *b, cmp_double);
    return ks_sorted(a, n, b, n);
}

/* Per-revolution record of the transient for the settled-attractor test and the reuse of its windows
 * (ring of 4W revolutions: two windows of 2W for the long-window test; revolution r, 1-based, in slot
 * (r − 1) mod 4W). */
#define RING_REVS (4 * RBS_SIM_SETTLE_MAX)
typedef struct {
    double mx[RING_REVS][4], mn[RING_REVS][4], sum[RING_REVS][4]; /* extremes, ∫ x dt [C s] per revolution */
    double P[RING_REVS][RBS_NPC];                                 /* Poincaré point at its end */
    double r1[RING_REVS], r2[RING_REVS], ph[RING_REVS];
    unsigned long n; /* revolutions recorded */
} settle_ring;

/* Do windows a and b (window j = revolutions n−(j+1)W+1 .. n−jW) agree (criterion in the file comment)? */
/* Extremes *mx, *mn of coordinate q (x1 y1 x2 y2) over the W ring revolutions from 0-based revolution a0. */
static void window_envelope(const settle_ring *sr, unsigned L, unsigned long a0, unsigned W, int q, double *mx,
                            double *mn)
{
    double hi = -INFINITY, lo = INFINITY;
    for (unsigned i = 0; i < W; i++) {
        const unsigned ia = (unsigned)((a0 + i) % L);
        hi = dmax(hi, sr->mx[ia][q]), lo = dmin(lo, sr->mn[ia][q]);
    }
    *mx = hi, *mn = lo;
}

/* Do the disk's Poincaré points of the W ring revolutions from 0-based revolution a0 spread at least
 * RBS_SIM_SETTLE_SPREAD in x1 or y1 (both: in x1 and in y1)? (Near period-1 the window tests would also pass
 * while the motion slowly grows from an unstable orbit or decays to a stable one.) */
static int window_spread(const settle_ring *sr, unsigned L, unsigned long a0, unsigned W, int both)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (unsigned i = 0; i < W; i++) {
        const unsigned j = (unsigned)((a0 + i) % L);
        for (int q = 0; q < 2; q++)
            lo[q] = dmin(lo[q], sr->P[j][q]), hi[q] = dmax(hi[q], sr->P[j][q]);
    }
    const double d0 = hi[0] - lo[0], d1 = hi[1] - lo[1];
    return (both ? dmin(d0, d1) : dmax(d0, d1)) >= RBS_SIM_SETTLE_SPREAD;
}

static int windows_agree(const settle_ring *sr, unsigned W, unsigned L, unsigned wa, unsigned wb, double tol,
                         double ksmax)
{
    const unsigned long a0 = sr->n - (wa + 1ul) * W, b0 = sr->n - (wb + 1ul) * W; /* 0-based first revolutions */
    for (int q = 0; q < 4; q++) {
        double amx, amn, bmx, bmn;
        window_envelope(sr, L, a0, W, q, &amx, &amn);
        window_envelope(sr, L, b0, W, q, &bmx, &bmn);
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

/* The statistics the reference test compares, of one Poincaré point P (clearance units): x1 y1 x2 y2, the
 * radii |(x1, y1)|, |(x2, y2)| and the disk phase. */
static void point_stats(const double *P, double v[RBS_SIM_REF_STATS])
{
    v[0] = P[0], v[1] = P[1], v[2] = P[2], v[3] = P[3];
    v[4] = hypot(P[0], P[1]), v[5] = hypot(P[2], P[3]), v[6] = atan2(P[1], P[0]);
}

/* Does the last window of W revolutions (ending at revolution n) lie on the reference attractor? Every one of
 * the RBS_SIM_REF_STATS Poincaré statistics within a Kolmogorov–Smirnov distance ksmax of the reference's
 * (W points against nref, both sorted), the disk's points spread at least RBS_SIM_SETTLE_SPREAD in x1 and in
 * y1 (the reference's were checked once, sim_init_loop), and
 * for each of x1 y1 x2 y2 the window's half peak-to-peak within max(tol, RBS_SIM_REF_AMP_REL × ref) of the
 * reference's amplitude (the allowance for a W-revolution sample against the reference's longer window,
 * whose envelope it cannot resolve as well; an attractor of another size does not pass). */
static int on_reference(const settle_ring *sr, unsigned W, const double ref[RBS_SIM_REF_STATS][RBS_SIM_REF_MAX],
                        size_t nref, const double *ref_amp, double tol, double ksmax)
{
    const unsigned L = 4 * W;
    const unsigned long a0 = sr->n - W;
    for (int q = 0; q < 4; q++) {
        double mx, mn;
        window_envelope(sr, L, a0, W, q, &mx, &mn);
        if (!(fabs(0.5 * (mx - mn) - ref_amp[q]) <= dmax(tol, RBS_SIM_REF_AMP_REL * ref_amp[q])))
            return 0;
    }
    if (!window_spread(sr, L, a0, W, 1))
        return 0;
    double v[RBS_SIM_REF_STATS][RBS_SIM_SETTLE_MAX];
    for (unsigned i = 0; i < W; i++) {
        double st[RBS_SIM_REF_STATS];
        point_stats(sr->P[(a0 + i) % L], st);
        for (int q = 0; q < RBS_SIM_REF_STATS; q++)
            v[q][i] = st[q];
    }
    for (int q = 0; q < RBS_SIM_REF_STATS; q++) {
        qsort(v[q], W, sizeof v[q][0], cmp_double);
        if (!(ks_sorted(v[q], W, ref[q], nref) <= ksmax))
            return 0;
    }
    return 1;
}

/* The settle decision at the end of revolution n: 0 = not settled; else the number of revolutions, ending at
 * n, whose windows agree pairwise: 2W (windows A, B), 3W (C, A, B) when reuse asks for three, or 4W (the two
 * long windows of 2W). */
static unsigned settled(const settle_ring *sr, unsigned W, double tol, double ksmax, int three)
{
    const unsigned L = 4 * W;
    if (sr->n < 2ul * W)
        return 0;
    /* near period-1 (disk Poincaré spread below RBS_SIM_SETTLE_SPREAD in window A or B): not settled */
    for (unsigned w = 0; w < 2; w++)
        if (!window_spread(sr, L, sr->n - (w + 1ul) * W, W, 0))
            return 0;
    if (!windows_agree(sr, W, L, 1, 0, tol, ksmax)) {
        /* the long windows: revolutions n−4W+1 .. n−2W and n−2W+1 .. n by the same test. A torus's envelope
         * over 2W revolutions is resolved about 4 times better (its phases line up to within 2π/2W), so a
         * settled torus that the W windows cannot tell from a drift passes here; a drift must stay below
         * tol per 2W revolutions. All 4W revolutions agree pairwise in the two long windows: 4W reusable */
        if (2 * W <= RBS_SIM_SETTLE_MAX && sr->n >= 4ul * W && windows_agree(sr, 2 * W, L, 1, 0, tol, ksmax))
            return 4 * W;
        return 0;
    }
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
    double f[RBS_MAX_STATE];
    const size_t n = rbs_rotor_nstate(rot);
    const double *y = rbs_integrator_y(it);
    if (!all_finite(y, n))
        return RBS_OUTCOME_DIVERGED;
    if (rbs_rotor_rhs(rbs_integrator_t(it), y, f, (void *)rot) != 0)
        return RBS_OUTCOME_CONTACT;
    return all_finite(f, n) ? RBS_OUTCOME_CONTACT : RBS_OUTCOME_DIVERGED;
}

/* One history / Poincaré record (RBS_NPC values) from the state v of a rotor with np positions: the first two
 * stations' x y (x1 y1 x2 y2) and their velocities, scaled by inv; a rotor of one station (np = 2) records 0
 * for the second. */
static inline void record_of(const double *v, const double *inv, int np, double *hh)
{
    hh[0] = v[0] * inv[0], hh[1] = v[1] * inv[1];
    hh[4] = v[np] * inv[np], hh[5] = v[np + 1] * inv[np + 1];
    if (np >= 4) {
        hh[2] = v[2] * inv[2], hh[3] = v[3] * inv[3];
        hh[6] = v[np + 2] * inv[np + 2], hh[7] = v[np + 3] * inv[np + 3];
    } else
        hh[2] = hh[3] = hh[6] = hh[7] = 0.0;
}

/* One history / Poincaré record at t from the dense output (record_of); n = 2 np state components. */
static void hist_point(const rbs_integrator *it, double t, const double *inv, int np, double *hh)
{
    double v[RBS_MAX_STATE];
    rbs_integrator_dense(it, t, 0, (size_t)(2 * np), v);
    record_of(v, inv, np, hh);
}

/* Revolution rev0 + 1 (0-based rev0), recorded in the rings during the transient, becomes kept revolution
 * i: its Poincaré point, spectrum samples, history samples (those inside the history range), extremes and
 * integral go to the kept window's outputs. */
static void reuse_revolution(rbs_sim_result *res, const settle_ring *ring, unsigned long rev0, unsigned i,
                             unsigned W, unsigned Ls, const rbs_sim_opts *o, unsigned hist_div,
                             unsigned long hist_from, double *kmx, double *kmn, double *sum)
{
    const unsigned a = (unsigned)(rev0 % (4ul * W));
    const size_t b = (size_t)(rev0 % Ls);
    if (res->n_poincare < res->cap_poincare)
        memcpy(res->poincare + RBS_NPC * res->n_poincare++, ring->P[a], sizeof ring->P[a]);
    for (int q = 0; q < 4; q++) {
        kmx[q] = dmax(kmx[q], ring->mx[a][q]), kmn[q] = dmin(kmn[q], ring->mn[a][q]);
        sum[q] += ring->sum[a][q];
    }
    const double *rs = res->ring_spec + b * 4u * o->spectrum_spr;
    for (unsigned m = 0; m < o->spectrum_spr && res->n_spec < res->cap_spec; m++) {
        res->spec_y1[res->n_spec] = rs[m];
        res->spec_y2[res->n_spec] = rs[o->spectrum_spr + m];
        res->spec_x1[res->n_spec] = rs[2u * o->spectrum_spr + m];
        res->spec_x2[res->n_spec] = rs[3u * o->spectrum_spr + m];
        res->n_spec++;
    }
    for (unsigned m = 0; hist_div && m < o->history_spr; m++) {
        const unsigned long j = (unsigned long)i * o->amp_spr + (unsigned long)m * hist_div;
        if (j >= hist_from && res->n_hist < res->cap_hist)
            memcpy(res->hist + RBS_NPC * res->n_hist++, res->ring_hist + (b * o->history_spr + m) * RBS_NPC,
                   RBS_NPC * sizeof(double));
    }
}

/* Reverse the order of the RBS_NPC-value records [lo, hi) of a history buffer (a rotation is three). */
static void reverse_records(double *h, size_t lo, size_t hi)
{
    while (hi > lo + 1) {
        hi--;
        for (int q = 0; q < RBS_NPC; q++) {
            const double t = h[RBS_NPC * lo + q];
            h[RBS_NPC * lo + q] = h[RBS_NPC * hi + q];
            h[RBS_NPC * hi + q] = t;
        }
        lo++;
    }
}

/* The period-np kept window of np integrated revolutions, repeated (np = 1: the period-1 orbit; np > 1 a
 * period-np orbit such as the half-frequency oil whip): the Poincaré points, spectrum samples and history
 * samples of those revolutions copied cyclically over the kept window (history: its last history_revs
 * revolutions, whose first revolution is kept − history_revs: the integrated history is rotated by that
 * revolution's phase in the cycle first; for np = 1 the rotation is none). */
static void repeat_orbit(rbs_sim_result *res, const rbs_sim_opts *o, unsigned kept, unsigned np)
{
    for (size_t i = np; i < kept && res->n_poincare == i && i < res->cap_poincare; i++, res->n_poincare++)
        memcpy(res->poincare + RBS_NPC * i, res->poincare + RBS_NPC * (i % np), RBS_NPC * sizeof(double));
    const size_t ns = res->n_spec, spr_total = (size_t)kept * (ns / np);
    for (size_t i = ns; ns && i < spr_total && i < res->cap_spec; i++, res->n_spec++) {
        res->spec_y1[i] = res->spec_y1[i % ns];
        res->spec_y2[i] = res->spec_y2[i % ns];
        res->spec_x1[i] = res->spec_x1[i % ns];
        res->spec_x2[i] = res->spec_x2[i % ns];
    }
    if (o->history_spr && res->n_hist) {
        const size_t nh = res->n_hist;
        const unsigned hr = o->history_revs && o->history_revs < kept ? o->history_revs : kept;
        const size_t off = (size_t)((kept - hr) % np) * o->history_spr % nh;
        if (off) { /* left rotation by off: reverse [0, off), [off, nh), then [0, nh) */
            reverse_records(res->hist, 0, off);
            reverse_records(res->hist, off, nh);
            reverse_records(res->hist, 0, nh);
        }
        const size_t tot = (size_t)hr * o->history_spr;
        if (tot < nh)
            res->n_hist = tot;
        for (size_t i = nh; i < tot && i < res->cap_hist; i++, res->n_hist++)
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
            a = dmin(a, vn), b = dmax(b, vn), c = dmin(c, vo), d = dmax(d, vo);
        }
        s_new = dmax(s_new, b - a), s_old = dmax(s_old, d - c);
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
        dist = dmax(dist, fabs(orb.x0[q] - sv[q]) / sc[q]);
    if (!(dist <= 2.0 * s_new + 1e-9))
        return 0;
    memcpy(res->shoot_x0, orb.x0, sizeof res->shoot_x0);
    return 1;
}

/* *a += b, field by field (the work of a run restarted on a shooting orbit) */
static void stats_add(rbs_integrator_stats *a, rbs_integrator_stats b)
{
    a->nfev += b.nfev, a->naccept += b.naccept, a->nreject += b.nreject;
    a->njac += b.njac, a->ndec += b.ndec, a->nsol += b.nsol, a->nros += b.nros, a->nswitch += b.nswitch;
    a->nrad += b.nrad, a->nnewt += b.nnewt, a->nrdec += b.nrdec, a->nrsol += b.nrsol, a->ncdec += b.ncdec;
    a->ncsol += b.ncsol;
}

/* The state of one rbs_sim_run: set up once per speed, carried through the step loop (no allocation). */
typedef struct sim_state {
    const rbs_rotor *rot;
    rbs_integrator *it;
    const rbs_sim_opts *o;
    rbs_sim_result *res;
    rbs_ode_opts oo;
    double W, T, dt_fine, t_end;
    int n, np;                                  /* the rotor's state size and its positions, n / 2 */
    double sc[RBS_MAX_STATE], atol[RBS_MAX_STATE], inv[RBS_MAX_STATE];
    unsigned kept, kept_start;                  /* kept_start: first revolution index of the kept window */
    unsigned long k_next;                       /* next Poincaré index: t = k T */
    unsigned long j_next;                       /* next fine-grid index inside the kept window */
    unsigned spec_div, hist_div, j_stride;
    unsigned long nfine, hist_from;
    double prevP[RBS_NPC];
    int have_prev, agree;
    extreme ex[4];
    double sum[4], kmx[4], kmn[4];
    double rmx[4], rmn[4]; /* extremes of the current transient revolution */
    unsigned Wset;
    settle_ring *ring, ring_buf;
    int reuse;
    unsigned Ls, reused;
    unsigned long f_next; /* next transient fine-grid index (revolution f / amp_spr, point f mod amp_spr) */
    double rsum[4];
    unsigned repeat;          /* 0, or the period (revolutions) of the kept window's repeated orbit */
    double pn[RBS_SIM_PERIOD_MAX][4]; /* displacements of the last RBS_SIM_PERIOD_MAX Poincaré points (ring) */
    unsigned long npn;
    unsigned pn_agree[RBS_SIM_PERIOD_MAX + 1];
    rbs_integrator_stats done; /* the work of integrator runs before a restart from a shooting orbit */
    double recent[20][4];     /* displacements of the last 20 Poincaré points (ring) */
    unsigned long n_recent, shoot_next;
    unsigned shoot_tries;
    double clamped_time;
    unsigned long rev_cur, rev_nfev0; /* work cap bookkeeping */
    /* the reference attractor (opts->ref_poincare): its last nref points' statistics, sorted */
    size_t nref;
    double ref[RBS_SIM_REF_STATS][RBS_SIM_REF_MAX];
} sim_state;

/* The first two stations' displacements x1 y1 x2 y2 [m] at t from the dense output (SI; 0 for a second
 * station a one-station rotor lacks). */
static inline void disp4(const sim_state *S, double t, double ds[4])
{
    if (S->np >= 4) {
        rbs_integrator_dense(S->it, t, 0, 4, ds);
        return;
    }
    rbs_integrator_dense(S->it, t, 0, 2, ds);
    ds[2] = ds[3] = 0.0;
}

/* The speed, scales and tolerances of the run, and the result's fields reset. */
static void sim_begin(sim_state *S, const rbs_rotor *rot, rbs_integrator *it, const rbs_sim_opts *o,
                      const double *y0, rbs_sim_result *res)
{
    S->rot = rot, S->it = it, S->o = o, S->res = res;
    S->W = rbs_rotor_speed(S->rot), S->T = 2.0 * M_PI / S->W;
    S->n = (int)rbs_rotor_nstate(S->rot), S->np = S->n / 2;
    rbs_rotor_scales(S->rot, S->sc);
    for (int i = 0; i < S->n; i++) {
        S->atol[i] = S->o->tolerance * S->sc[i];
        S->inv[i] = 1.0 / S->sc[i];
    }
    S->res->speed = S->W;
    S->res->method = rbs_rotor_method(S->rot);
    S->res->outcome = RBS_OUTCOME_OK;
    S->res->outcome_rev = 0;
    S->res->step_reached = S->res->rhs_in_rev = 0.0;
    S->res->n_poincare = S->res->n_spec = S->res->n_hist = 0;
    S->res->kept_reused = 0;
    S->res->settle_window = 0;
    S->res->settle_ref = 0;
    S->res->clamped_share = 0.0;
    memset(S->res->start_state, 0, sizeof S->res->start_state);
    memcpy(S->res->start_state, y0, (size_t)S->n * sizeof *y0);
    memset(S->res->amplitude, 0, sizeof S->res->amplitude);
    memset(S->res->mean, 0, sizeof S->res->mean);
    S->oo = (rbs_ode_opts){.rtol = S->o->tolerance, .atol = S->atol, .h_init = S->T / 200.0, .h_max = S->T / 8.0,
                        .cancel = S->o->cancel};
    if (S->o->stiff != RBS_STIFF_OFF) {
        /* the Rosenbrock method where the film makes the explicit steps shorter than T / stiff_spr */
        S->oo.stiff = S->o->stiff;
        S->oo.jac = rbs_rotor_jacobian_ode;
        S->oo.stiff_method = S->o->stiff_method;
        S->oo.second_order = (size_t)S->np;
        S->oo.stiff_h = S->o->stiff_spr > 0 ? S->T / (double)S->o->stiff_spr : 0.0;
    }
}

/* The bookkeeping of the step loop, after the integrator's reset at t = 0. */
static void sim_init_loop(sim_state *S)
{
    S->kept = S->o->revolutions - S->o->transient;
    S->kept_start = S->o->transient;
    S->k_next = 1;
    S->j_next = 0;
    S->spec_div = S->o->amp_spr / S->o->spectrum_spr;
    S->hist_div = S->o->history_spr ? S->o->amp_spr / S->o->history_spr : 0;
    /* fine-grid indices visited: every one when sampling the amplitudes, else only those spectra or history use */
    S->j_stride = S->spec_div;
    if (S->o->amp_sampled)
        S->j_stride = 1;
    else if (S->hist_div)
        for (unsigned g = S->hist_div; g;) { /* gcd(spec_div, hist_div) */
            const unsigned r = S->j_stride % g;
            S->j_stride = g, g = r;
        }
    S->nfine = (unsigned long)S->kept * S->o->amp_spr; /* one revolution when the orbit repeats */
    S->hist_from = S->o->history_spr
        ? (unsigned long)(S->kept - (S->o->history_revs && S->o->history_revs < S->kept ? S->o->history_revs : S->kept)) * S->o->amp_spr
        : 0;
    memset(S->prevP, 0, sizeof S->prevP);
    S->have_prev = 0, S->agree = 0;
    S->npn = 0;
    memset(S->pn_agree, 0, sizeof S->pn_agree);
    memset(S->ex, 0, sizeof S->ex);
    for (int q = 0; q < 4; q++) {
        S->sum[q] = 0.0;
        S->kmx[q] = -INFINITY, S->kmn[q] = INFINITY;
        S->rmx[q] = -INFINITY, S->rmn[q] = INFINITY;
        S->rsum[q] = 0.0;
    }
    S->Wset = S->o->early_exit ? S->o->settle_revs : 0;
    S->ring = NULL;
    if (S->Wset) {
        S->ring = &S->ring_buf;
        S->ring->n = 0;
    }
    /* reuse of the settle windows as the kept window's start: the transient's uniform samples go to a ring */
    S->reuse = S->Wset && S->o->settle_reuse && !S->o->amp_sampled && S->res->cap_ring >= 3 * S->Wset + 1
        && S->res->ring_spr == S->o->spectrum_spr && (!S->hist_div || (S->res->ring_hist && S->res->ring_hspr == S->o->history_spr));
    S->Ls = 3 * S->Wset + 1; /* revolutions in the sample ring */
    S->reused = 0;
    S->f_next = 0;
    /* period-1 kept window of one integrated revolution (p1_repeat); shooting bookkeeping */
    S->repeat = 0;
    memset(&S->done, 0, sizeof S->done);
    S->n_recent = 0, S->shoot_next = S->o->shoot ? S->o->shoot_after : 0;
    S->shoot_tries = 0;
    S->res->shoot_nfev = 0;
    S->res->period_repeat = 0;
    S->res->shot = 0;
    S->clamped_time = 0.0;
    S->dt_fine = S->T / (double)S->o->amp_spr;
    S->t_end = (double)(S->kept_start + S->kept) * S->T;
    S->rev_cur = 0, S->rev_nfev0 = rbs_integrator_get_stats(S->it).nfev; /* 1: no Rosenbrock work yet */
    /* the reference attractor's statistics (its last RBS_SIM_REF_MAX points), sorted once */
    S->nref = 0;
    if (S->Wset && S->o->ref_poincare && S->o->ref_n >= S->Wset) {
        S->nref = S->o->ref_n < RBS_SIM_REF_MAX ? S->o->ref_n : RBS_SIM_REF_MAX;
        const double *P0 = S->o->ref_poincare + RBS_NPC * (S->o->ref_n - S->nref);
        for (size_t i = 0; i < S->nref; i++) {
            double st[RBS_SIM_REF_STATS];
            point_stats(P0 + RBS_NPC * i, st);
            for (int q = 0; q < RBS_SIM_REF_STATS; q++)
                S->ref[q][i] = st[q];
        }
        for (int q = 0; q < RBS_SIM_REF_STATS; q++)
            qsort(S->ref[q], S->nref, sizeof S->ref[q][0], cmp_double);
        /* a reference near period-1 (disk spread in x1 or y1 below RBS_SIM_SETTLE_SPREAD, sorted: last −
         * first) is not used: the period-1 test and shooting apply there */
        if (!(dmin(S->ref[0][S->nref - 1] - S->ref[0][0], S->ref[1][S->nref - 1] - S->ref[1][0]) >=
              RBS_SIM_SETTLE_SPREAD))
            S->nref = 0;
    }
}

/* Transient uniform samples in [t0, t1] for a later reuse (revolutions before the kept window's current
 * start) into the result's sample rings. */
static void sample_transient(sim_state *S, double t0, double t1)
{
    while (S->reuse) {
        const unsigned long rev0 = S->f_next / S->o->amp_spr, m = S->f_next % S->o->amp_spr;
        if (rev0 >= S->kept_start)
            break;
        const double tf = (double)rev0 * S->T + (double)m * S->dt_fine;
        if (tf > t1)
            break;
        if (tf >= t0) {
            const size_t slot = (size_t)(rev0 % S->Ls);
            if (m % S->spec_div == 0) {
                double ds[4];
                disp4(S, tf, ds);
                double *rs = S->res->ring_spec + slot * 4u * S->o->spectrum_spr;
                rs[m / S->spec_div] = ds[1] * S->inv[1];
                rs[S->o->spectrum_spr + m / S->spec_div] = ds[3] * S->inv[3];
                rs[2u * S->o->spectrum_spr + m / S->spec_div] = ds[0] * S->inv[0];
                rs[3u * S->o->spectrum_spr + m / S->spec_div] = ds[2] * S->inv[2];
            }
            if (S->hist_div && m % S->hist_div == 0)
                hist_point(S->it, tf, S->inv, S->np, S->res->ring_hist + (slot * S->o->history_spr + m / S->hist_div) * RBS_NPC);
        }
        S->f_next += S->j_stride;
    }
}

/* A transient Poincaré point P (state sv) at t_k: the period-1 early exit (three equal points), a shooting
 * attempt (on success the integrator restarts on the orbit at t_k: *restarted = 1, k_next advanced) and the
 * settle ring with its settled-attractor test (the kept window then starts earlier, its first revolutions
 * reused from the ring). Returns a library status. */
static int transient_point(sim_state *S, double tk, const double *sv, const double *P, int *restarted,
                           rbs_error *err)
{
    if (S->have_prev) {
        double d = 0.0;
        for (int q = 0; q < 4; q++) /* displacements, clearance units */
            d = dmax(d, fabs(P[q] - S->prevP[q]));
        S->agree = (d < 1e-9) ? S->agree + 1 : 0;
        if (S->agree >= 3 && S->k_next < S->kept_start) {
            S->kept_start = (unsigned)S->k_next;
            S->repeat = S->o->p1_repeat ? 1u : 0u;
            S->t_end = (double)(S->kept_start + (S->repeat ? 1u : S->kept)) * S->T;
            if (S->repeat)
                S->hist_from = 0, S->nfine = S->o->amp_spr;
        }
    }
    /* period n = 2 .. RBS_SIM_PERIOD_MAX: P_k agrees with P_{k−n} to 1e-9 of clearance in every displacement
     * at three successive k (the period-1 rule one period apart), the points between apart from P_k: the
     * orbit closes after n revolutions. With
     * p1_repeat its n revolutions are integrated and repeated over the kept window; else the kept window
     * starts here */
    if (S->o->period_n && S->k_next < S->kept_start) {
        for (unsigned n = 2; n <= RBS_SIM_PERIOD_MAX && S->k_next < S->kept_start; n++) {
            if (S->npn < n)
                break;
            const double *Pn = S->pn[(S->npn - n) % RBS_SIM_PERIOD_MAX];
            double d = 0.0;
            for (int q = 0; q < 4; q++)
                d = dmax(d, fabs(P[q] - Pn[q]));
            /* the points inside the period are apart (at least 1e-6 C from P_k): not period 1 or a divisor of
             * n, which the period-1 rule (or a smaller n) ends; a decaying transient near period-1 that
             * alternates (multiplier near −1) has P_k − P_{k−2} below P_k − P_{k−1} and must not end here */
            double dmin_in = INFINITY;
            for (unsigned j = 1; j < n; j++) {
                const double *Pj = S->pn[(S->npn - j) % RBS_SIM_PERIOD_MAX];
                double dj = 0.0;
                for (int q = 0; q < 4; q++)
                    dj = dmax(dj, fabs(P[q] - Pj[q]));
                dmin_in = dmin(dmin_in, dj);
            }
            S->pn_agree[n] = (d < 1e-9 && dmin_in > 1e-6) ? S->pn_agree[n] + 1 : 0;
            if (S->pn_agree[n] >= 3 && n <= S->kept) {
                S->kept_start = (unsigned)S->k_next;
                S->repeat = S->o->p1_repeat ? n : 0u;
                S->t_end = (double)(S->kept_start + (S->repeat ? n : S->kept)) * S->T;
                if (S->repeat)
                    S->hist_from = 0, S->nfine = (unsigned long)n * S->o->amp_spr;
                S->res->period_repeat = n;
            }
        }
        memcpy(S->pn[S->npn++ % RBS_SIM_PERIOD_MAX], P, 4 * sizeof(double));
    }
    memcpy(S->prevP, P, sizeof S->prevP);
    S->have_prev = 1;
    memcpy(S->recent[S->n_recent++ % 20], P, 4 * sizeof(double));
    if (S->shoot_next && S->k_next >= S->shoot_next && S->k_next < S->kept_start && S->shoot_tries < 3) {
        const int sh = try_shoot(S->o->shoot, S->o, S->W, sv, S->recent, S->n_recent, S->res);
        if (sh < 0)
            return err ? rbs_error_set(err, RBS_ENUMERIC, "shooting set-up failed at %g rad/s", S->W)
                       : RBS_ENUMERIC;
        if (sh == 0 || sh == 1)
            S->shoot_tries++, S->shoot_next = S->k_next + 50; /* 2: not near period-1 yet, try again next revolution */
        if (sh == 1) {
            /* restart on the orbit at t_k: the kept window starts there */
            stats_add(&S->done, rbs_integrator_get_stats(S->it));
            const int st = rbs_integrator_reset(S->it, rbs_rotor_rhs, (void *)S->rot, &S->oo, tk, S->res->shoot_x0, err);
            if (st == RBS_INTEG_DOMAIN) { /* the integrator's domain message is replaced (first error wins) */
                rbs_error_clear(err);
                return rbs_error_set(err, RBS_ENUMERIC, "shooting orbit refused");
            }
            if (st != RBS_OK)
                return st;
            S->kept_start = (unsigned)S->k_next;
            S->repeat = S->o->p1_repeat ? 1u : 0u;
            S->t_end = (double)(S->kept_start + (S->repeat ? 1u : S->kept)) * S->T;
            if (S->repeat)
                S->hist_from = 0, S->nfine = S->o->amp_spr;
            S->rev_nfev0 = 0;
            S->res->shot = 1;
            *restarted = 1;
            S->k_next++;
            return RBS_OK;
        }
    }
    if (S->ring && S->k_next < S->kept_start) {
        const unsigned i = (unsigned)(S->ring->n % (4ul * S->Wset));
        for (int q = 0; q < 4; q++) {
            S->ring->mx[i][q] = S->rmx[q], S->ring->mn[i][q] = S->rmn[q], S->ring->sum[i][q] = S->rsum[q];
            S->rmx[q] = -INFINITY, S->rmn[q] = INFINITY, S->rsum[q] = 0.0;
        }
        memcpy(S->ring->P[i], P, sizeof S->ring->P[i]);
        S->ring->r1[i] = hypot(P[0], P[1]);
        S->ring->r2[i] = hypot(P[2], P[3]);
        S->ring->ph[i] = atan2(P[1], P[0]);
        S->ring->n++;
        unsigned agree_revs = settled(S->ring, S->Wset, S->o->settle_tol, S->o->settle_ks, S->reuse && S->kept >= 3 * S->Wset);
        if (!agree_revs && S->nref && S->ring->n >= 2ul * S->Wset &&
            on_reference(S->ring, S->Wset, (const double(*)[RBS_SIM_REF_MAX])S->ref, S->nref, S->o->ref_amp,
                         S->o->settle_tol, S->o->settle_ks)) {
            agree_revs = S->Wset; /* the last W revolutions are on the reference attractor */
            S->res->settle_ref = 1;
        }
        if (agree_revs) {
            S->res->settle_window = agree_revs == 4 * S->Wset ? 2 * S->Wset : S->Wset;
            S->reused = S->reuse ? (agree_revs < S->kept ? agree_revs : S->kept) : 0;
            S->kept_start = (unsigned)S->k_next - S->reused;
            S->t_end = (double)(S->kept_start + S->kept) * S->T;
            S->j_next = (unsigned long)S->reused * S->o->amp_spr;
            for (unsigned r = 0; r < S->reused; r++)
                reuse_revolution(S->res, S->ring, (unsigned long)S->kept_start + r, r, S->Wset, S->Ls, S->o, S->hist_div, S->hist_from,
                                 S->kmx, S->kmn, S->sum);
        }
    }
    return RBS_OK;
}

/* The step (t0, t1] split at the revolution ends t_k = k T: extremes and mean of each piece go to the kept
 * window or (settle test) to the current transient revolution; then the Poincaré point at t_k. Returns a
 * library status; *restarted = 1 when a shooting orbit restarted the integration. */
static int step_pieces(sim_state *S, double t0, double t1, int *restarted, rbs_error *err)
{
    const double h = t1 - t0;
    const int need_poly = !S->o->amp_sampled || S->Wset;
    double pc[4][5];
    if (need_poly)
        for (int q = 0; q < 4; q++) {
            if (q >= S->np) { /* a one-station rotor: the second station's displacement is 0 */
                memset(pc[q], 0, sizeof pc[q]);
                continue;
            }
            rbs_integrator_dense_poly(S->it, (size_t)q, pc[q]);
            for (int m = 0; m < 5; m++)
                pc[q][m] *= S->inv[q];
        }
    double ta = t0;
    for (;;) {
        const double tk = (double)S->k_next * S->T;
        const double tb = dmin(tk, t1);
        const int kept_piece = S->k_next > S->kept_start;
        if (need_poly && tb > ta && h > 0.0 && (kept_piece ? !S->o->amp_sampled : S->Wset != 0)) {
            const double u = (ta - t0) / h, v = tb < t1 ? (tb - t0) / h : 1.0;
            for (int q = 0; q < 4; q++) {
                if (kept_piece) {
                    poly_range(pc[q], u, v, &S->kmx[q], &S->kmn[q]);
                    S->sum[q] += h * poly_int(pc[q], u, v);
                } else {
                    poly_range(pc[q], u, v, &S->rmx[q], &S->rmn[q]);
                    if (S->reuse)
                        S->rsum[q] += h * poly_int(pc[q], u, v);
                }
            }
        }
        if (tk > t1)
            break;
        /* Poincaré point at t_k */
        double sv[RBS_MAX_STATE], P[RBS_NPC];
        rbs_integrator_dense(S->it, tk, 0, (size_t)S->n, sv);
        record_of(sv, S->inv, S->np, P);
        if (S->k_next > S->kept_start) {
            /* points at t_k, k = kept_start+1 .. kept_start+kept: one per kept revolution */
            if (S->res->n_poincare < S->res->cap_poincare)
                memcpy(S->res->poincare + RBS_NPC * S->res->n_poincare++, P, sizeof P);
        } else if (S->o->early_exit) {
            const int st = transient_point(S, tk, sv, P, restarted, err);
            if (st != RBS_OK || *restarted)
                return st;
        }
        S->k_next++;
        ta = tk;
    }
    return RBS_OK;
}

/* Uniform grid of the kept window in (t0, t1]: spectra, history (and sampled amplitudes). */
static void kept_grid(sim_state *S, double t0, double t1)
{
    const double tw = (double)S->kept_start * S->T;
    while (S->j_next < S->nfine) {
        const double tj = tw + (double)S->j_next * S->dt_fine;
        if (tj > t1)
            break;
        if (tj >= t0) {
            double ds[4];
            disp4(S, tj, ds);
            if (S->o->amp_sampled)
                for (int q = 0; q < 4; q++) {
                    const double v = ds[q] * S->inv[q];
                    ext_push(&S->ex[q], v);
                    S->sum[q] += v;
                }
            if (S->j_next % S->spec_div == 0 && S->res->n_spec < S->res->cap_spec) {
                S->res->spec_y1[S->res->n_spec] = ds[1] * S->inv[1];
                S->res->spec_y2[S->res->n_spec] = ds[3] * S->inv[3];
                S->res->spec_x1[S->res->n_spec] = ds[0] * S->inv[0];
                S->res->spec_x2[S->res->n_spec] = ds[2] * S->inv[2];
                S->res->n_spec++;
            }
            if (S->hist_div && S->j_next >= S->hist_from && S->j_next % S->hist_div == 0 && S->res->n_hist < S->res->cap_hist)
                hist_point(S->it, tj, S->inv, S->np, S->res->hist + RBS_NPC * S->res->n_hist++);
        }
        S->j_next += S->j_stride;
    }
}

/* After the loop: final state, cost, the window's bookkeeping, amplitudes and means. */
static void sim_finish(sim_state *S)
{
    const double tnow = rbs_integrator_t(S->it);
    memset(S->res->final_state, 0, sizeof S->res->final_state);
    memcpy(S->res->final_state, rbs_integrator_y(S->it), (size_t)S->n * sizeof(double));
    S->res->stats = rbs_integrator_get_stats(S->it);
    stats_add(&S->res->stats, S->done);
    S->res->kept_revs = S->kept;
    S->res->transient_used = S->kept_start;
    S->res->revs_run = S->kept_start + (S->repeat ? S->repeat : S->kept);
    S->res->kept_reused = S->reused;
    S->res->clamped_share = tnow > 0 ? S->clamped_time / tnow : 0.0;
    if (S->res->outcome != RBS_OUTCOME_OK) {
        S->res->outcome_rev = (unsigned)floor(tnow / S->T) + 1;
        return;
    }
    if (S->repeat)
        repeat_orbit(S->res, S->o, S->kept, S->repeat);
    for (int q = 0; q < 4; q++) {
        if (S->o->amp_sampled) {
            S->res->amplitude[q] = ext_amplitude(&S->ex[q]);
            S->res->mean[q] = S->ex[q].n ? S->sum[q] / (double)S->ex[q].n : 0.0;
        } else {
            S->res->amplitude[q] = S->kmx[q] >= S->kmn[q] ? 0.5 * (S->kmx[q] - S->kmn[q]) : 0.0;
            S->res->mean[q] = S->sum[q] / ((double)(S->repeat ? S->repeat : S->kept) * S->T);
        }
    }
}

int rbs_sim_run(const rbs_rotor *rot, rbs_integrator *it, const rbs_sim_opts *o, const double *y0,
                rbs_sim_result *res, rbs_error *err)
{
    int st = rbs_sim_opts_check(o, err);
    if (st != RBS_OK)
        return st;
    sim_state state;
    sim_state *const S = &state;
    sim_begin(S, rot, it, o, y0, res);
    st = rbs_integrator_reset(S->it, rbs_rotor_rhs, (void *)S->rot, &S->oo, 0.0, y0, err);
    if (st == RBS_INTEG_DOMAIN) {
        rbs_error_clear(err);
        S->res->outcome = all_finite(y0, (size_t)S->n) ? RBS_OUTCOME_CONTACT : RBS_OUTCOME_DIVERGED;
        S->res->outcome_rev = 1;
        memcpy(S->res->final_state, y0, sizeof S->res->final_state);
        S->res->stats = rbs_integrator_get_stats(S->it);
        return RBS_OK;
    }
    if (st != RBS_OK)
        return st;
    sim_init_loop(S);
    for (;;) {
        if (rbs_integrator_t(S->it) >= S->t_end)
            break;
        st = rbs_integrator_step(S->it, S->t_end, err);
        if (st == RBS_INTEG_DOMAIN) {
            rbs_error_clear(err);
            S->res->outcome = domain_outcome(S->rot, S->it);
            break;
        }
        if (st == RBS_ENUMERIC) {
            rbs_error_clear(err);
            S->res->outcome = RBS_OUTCOME_DIVERGED;
            break;
        }
        if (st != RBS_OK)
            return st; /* RBS_EINTR included: the caller stops */
        const double t0 = rbs_integrator_t_prev(S->it), t1 = rbs_integrator_t(S->it);
        /* work cap: RHS evaluations since the current revolution began */
        if (S->o->max_rhs_per_rev > 0.0) {
            /* RHS-equivalent work: the Rosenbrock steps' Jacobians, LU decompositions and solves at their cost */
            const rbs_integrator_stats ist = rbs_integrator_get_stats(S->it);
            const unsigned long nfev = (unsigned long)rbs_integrator_work(&ist), rev = (unsigned long)floor(t0 / S->T);
            if (rev != S->rev_cur) {
                S->rev_cur = rev;
                S->rev_nfev0 = nfev;
            } else if ((double)(nfev - S->rev_nfev0) > S->o->max_rhs_per_rev) {
                S->res->outcome = RBS_OUTCOME_STIFF;
                S->res->step_reached = t1 - t0;
                S->res->rhs_in_rev = (double)(nfev - S->rev_nfev0);
                break;
            }
        }
        const double *y = rbs_integrator_y(S->it);
        if (rbs_rotor_clamped(S->rot, y))
            S->clamped_time += t1 - t0;
        /* contact on the accepted state (the RHS refuses stages outside, so this is a safety net) */
        {   /* every station inside its clearance (its scale); squared radii: no hypot per step */
            int touch = 0;
            for (int k = 0; k < S->np && !touch; k += 2)
                touch = y[k] * y[k] + y[k + 1] * y[k + 1] >= S->sc[k] * S->sc[k];
            if (touch) {
                S->res->outcome = RBS_OUTCOME_CONTACT;
                break;
            }
        }
        sample_transient(S, t0, t1);
        int restarted = 0;
        st = step_pieces(S, t0, t1, &restarted, err);
        if (st != RBS_OK)
            return st;
        if (restarted)
            continue;
        kept_grid(S, t0, t1);
    }
    sim_finish(S);
    return RBS_OK;
}
