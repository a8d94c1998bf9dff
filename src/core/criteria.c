/* criteria.c — the design-review criteria of a pump rotor against its operating range.
 * Issue 22: the log-decrement criterion judged by [criteria] stability_speeds (range | mcs | trip) with δ at
 * the maximum continuous and trip speeds, the least-damped modes and Q0 there (stability.c); the orbit's
 * own margin (beyond API): the smallest decrement per whirl cycle −ln|μ| / (arg μ / 2π) of the synchronous
 * orbit's Floquet multipliers over [min, trip], near 1:2 / 1:1 ratios named with the nearest linear mode.
 *
 * Method (API 684 Level I practice, API 610 Annex I for the amplitude):
 *  - Critical speeds are the prominent peaks of a 1× response curve. A peak is refined by the parabola
 *    through its three samples fitted to g = 1/amp²: a single-mode resonance has
 *    1/|H|² = (1 − r²)² + (2ζr)² ≈ 4(1 − r)² + 4ζ² near r = 1, a parabola in Ω, so the fit is exact for the
 *    Lorentzian and stays accurate on a grid as coarse as the half-power band (a 1-DOF unbalance response,
 *    ζ = 0.044, every 10 rad/s: worst peak error over grid offsets 0.29 rad/s, against 0.39 for a parabola
 *    on log amp and 0.46 on amp — the r² of the unbalance forcing is what remains). The half-power points are where
 *    the curve falls to amp_peak/√2 (the "0.707 of the peak" of API 684), found by the same quadratic in g
 *    through the crossing interval and its neighbour towards the peak; AF = Nc/(N2 − N1). A half-power
 *    point that the curve does not reach (the curve ends, or it rises into a neighbouring peak first) is
 *    flagged and its last speed kept as a bound, so AF is then an upper bound — never a made-up number.
 *  - Separation margins: AF < af_critically_damped needs none; otherwise below the operating range
 *    SM = min(16, 17(1 − 1/(AF − 1.5))) %, above it min(26, 10 + 17(1 − 1/(AF − 1.5))) %; the actual margin
 *    is (N_min − Nc)/Nc or (Nc − N_max)/N_max; a critical inside the range fails unless critically damped.
 *  - Stability: the smallest log decrement of the linearised model over [min, trip] against
 *    min_log_decrement; modes are followed between speeds by nearest damped frequency, and every δ = 0
 *    crossing of every mode is listed.
 *  - Nonlinear margins: the loss of synchronous stability and the oil-whirl onset relative to trip speed.
 *  - Amplitude: peak-to-peak over diametral clearance = (2a·C)/(2C) = a for a half peak-to-peak a in
 *    clearance units (doc/method.md §2), at the seal (disk, C) and the bearings (journals, c).
 *  - Linearised coefficients at the static equilibrium: Muszynska's K − Mf τ²Ω², DτΩ, D, 2MfτΩ, Mf (paper
 *    Eq. 1) at the equilibrium eccentricity, and the full 2×2 matrices of the seal and Capone bearing forces
 *    by central differences. */
#include "rbs/criteria.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/bearing.h"
#include "rbs/result.h"
#include "rbs/seal.h"
#include "rbs/stability.h"

void rbs_criteria_default(rbs_criteria_settings *c)
{
    c->min_log_decrement = 0.1;
    c->af_critically_damped = 2.5;
    c->sm_mode = RBS_SM_API684;
    c->sm_fixed = 0.15;
    c->max_amplitude_ratio = 0.35;
    c->nonlinear_margin = 0.0;
    c->stability_speeds = RBS_STAB_RANGE;
    c->min_orbit_decrement = 0.1;
}

const char *rbs_criteria_stab_rule_name(int rule)
{
    switch (rule) {
    case RBS_STAB_RANGE: return "range";
    case RBS_STAB_MCS: return "mcs";
    case RBS_STAB_TRIP: return "trip";
    default: return "unknown";
    }
}

int rbs_criteria_stab_rule_parse(const char *s)
{
    for (int k = RBS_STAB_RANGE; s && k <= RBS_STAB_TRIP; k++)
        if (!strcmp(s, rbs_criteria_stab_rule_name(k)))
            return k;
    return -1;
}

/* ---- peaks ---- */

static int valid(const double *x, const double *a, size_t i) { return isfinite(x[i]) && isfinite(a[i]); }

/* Extremum of the parabola through three points (x ascending): 1 when it lies inside [x0, x2]. */
static int parabola_extremum(const double *x, const double *y, double *xv, double *yv)
{
    const double d1 = (y[1] - y[0]) / (x[1] - x[0]), d2 = (y[2] - y[1]) / (x[2] - x[1]);
    const double A = (d2 - d1) / (x[2] - x[0]);
    if (!(A != 0.0) || !isfinite(A))
        return 0;
    const double v = 0.5 * (x[0] + x[1]) - d1 / (2.0 * A);
    if (!(v >= x[0] && v <= x[2]))
        return 0;
    *xv = v;
    *yv = y[0] + d1 * (v - x[0]) + A * (v - x[0]) * (v - x[1]);
    return 1;
}

/* Refined peak from samples i-1, i, i+1 (amp[i] the largest). */
static void refine_peak(const double *x, const double *a, size_t i, double *xs, double *as)
{
    *xs = x[i];
    *as = a[i];
    const double xx[3] = {x[i - 1], x[i], x[i + 1]};
    if (a[i - 1] > 0.0 && a[i + 1] > 0.0) {
        const double g[3] = {1.0 / (a[i - 1] * a[i - 1]), 1.0 / (a[i] * a[i]), 1.0 / (a[i + 1] * a[i + 1])};
        double xv, gv;
        if (parabola_extremum(xx, g, &xv, &gv) && gv > 0.0 && gv <= g[1]) {
            *xs = xv;
            *as = 1.0 / sqrt(gv);
            return;
        }
    }
    /* a peak too sharp for the grid (the 1/amp² parabola dips below zero): the parabola on amp */
    const double yy[3] = {a[i - 1], a[i], a[i + 1]};
    double xv, yv;
    if (parabola_extremum(xx, yy, &xv, &yv) && yv >= a[i]) {
        *xs = xv;
        *as = yv;
    }
}

/* Speed in [x[p], x[q]] where the curve falls to level L (a[p] > L >= a[q]); r is the neighbour of p on the
 * peak's side (or p itself when there is none): quadratic in g = 1/amp² through r, p, q, else linear. */
static double crossing(const double *x, const double *a, size_t r, size_t p, size_t q, double L)
{
    const double lin = x[p] + (x[q] - x[p]) * (a[p] - L) / (a[p] - a[q]);
    if (r == p || !(a[q] > 0.0) || !(a[r] > 0.0))
        return lin;
    const double G = 1.0 / (L * L);
    /* Newton form through (x_r, g_r), (x_p, g_p), (x_q, g_q) */
    const double xr = x[r], xp = x[p], xq = x[q];
    const double gr = 1.0 / (a[r] * a[r]), gp = 1.0 / (a[p] * a[p]), gq = 1.0 / (a[q] * a[q]);
    const double d1 = (gp - gr) / (xp - xr), d2 = (gq - gp) / (xq - xp);
    const double A = (d2 - d1) / (xq - xr);
    /* g(x) = gp + d2 (x − xp) + A (x − xp)(x − xq): solve for t = x − xp in [0, xq − xp] (either order) */
    const double h = xq - xp;
    /* A t² + (d2 − A h) t + (gp − G) = 0 */
    const double bb = d2 - A * h, cc = gp - G;
    if (fabs(A) < 1e-300)
        return fabs(bb) > 0.0 ? xp - cc / bb : lin;
    const double disc = bb * bb - 4.0 * A * cc;
    if (disc < 0.0)
        return lin;
    const double sq = sqrt(disc);
    const double t1 = (-bb + sq) / (2.0 * A), t2 = (-bb - sq) / (2.0 * A);
    const double lo = fmin(0.0, h), hi = fmax(0.0, h);
    const int ok1 = t1 >= lo && t1 <= hi, ok2 = t2 >= lo && t2 <= hi;
    if (ok1 && !ok2)
        return xp + t1;
    if (ok2 && !ok1)
        return xp + t2;
    if (ok1 && ok2) /* both inside: the one nearer the linear estimate */
        return fabs(xp + t1 - lin) < fabs(xp + t2 - lin) ? xp + t1 : xp + t2;
    return lin;
}

/* Half-power point on one side (dir = +1 upwards from index j, −1 downwards from index k) of a peak of
 * amplitude ap in the valid segment [sa, sb]. */
static double half_power(const double *x, const double *a, size_t from, int dir, size_t sa, size_t sb, double ap,
                         int *flag)
{
    const double L = ap * M_SQRT1_2;
    if ((dir > 0 && from == sb) || (dir < 0 && from == sa)) {
        *flag = RBS_HP_NONE;
        return NAN;
    }
    double vmin = a[from];
    size_t vidx = from, prev = from;
    for (size_t m = dir > 0 ? from + 1 : from - 1;; m = dir > 0 ? m + 1 : m - 1) {
        if (a[m] <= L) {
            const size_t r = dir > 0 ? (prev > sa ? prev - 1 : prev) : (prev < sb ? prev + 1 : prev);
            *flag = RBS_HP_FOUND;
            return crossing(x, a, r, prev, m, L);
        }
        if (a[m] < vmin) {
            vmin = a[m];
            vidx = m;
        }
        if (a[m] - vmin > RBS_CRITERIA_PROMINENCE * ap) {
            *flag = RBS_HP_MERGED;
            return x[vidx];
        }
        prev = m;
        if ((dir > 0 && m == sb) || (dir < 0 && m == sa))
            break;
    }
    *flag = RBS_HP_OUTSIDE;
    return x[dir > 0 ? sb : sa];
}

size_t rbs_criteria_peaks(const double *speed, const double *amp, size_t n, double limit, rbs_critical *out,
                          size_t max_out)
{
    size_t count = 0;
    size_t i = 0;
    while (i < n) {
        while (i < n && !valid(speed, amp, i))
            i++;
        if (i >= n)
            break;
        const size_t sa = i;
        while (i < n && valid(speed, amp, i))
            i++;
        const size_t sb = i - 1;
        if (sb == sa)
            continue;
        for (size_t k = sa; k <= sb; k++) {
            if (k > sa && !(amp[k] > amp[k - 1]))
                continue;
            size_t j = k; /* end of a plateau */
            while (j < sb && amp[j + 1] == amp[k])
                j++;
            if (!(j == sb || amp[j + 1] < amp[k]))
                continue;
            if (k == sa && j == sb)
                break; /* a flat segment */
            /* prominence: height above the higher of the two valleys before a higher point */
            double lmin = amp[k], rmin = amp[k];
            for (size_t m = k; m-- > sa;) {
                if (amp[m] > amp[k])
                    break;
                lmin = fmin(lmin, amp[m]);
            }
            for (size_t m = j + 1; m <= sb; m++) {
                if (amp[m] > amp[k])
                    break;
                rmin = fmin(rmin, amp[m]);
            }
            /* a largest value at the end of the whole curve is an edge peak (a bound); at a gap (missing
             * values) it is not taken for a critical: the curve's peak, if any, lies in the gap */
            if ((k == sa && sa > 0) || (j == sb && sb + 1 < n))
                continue;
            const int edge = k == sa ? -1 : (j == sb ? 1 : 0);
            const double col = edge < 0 ? rmin : (edge > 0 ? lmin : fmax(lmin, rmin));
            if (!(amp[k] - col >= RBS_CRITERIA_PROMINENCE * amp[k]))
                continue;
            rbs_critical c;
            memset(&c, 0, sizeof c);
            c.edge = edge;
            if (edge == 0 && j == k)
                refine_peak(speed, amp, k, &c.speed, &c.amp);
            else {
                c.speed = edge < 0 ? speed[k] : (edge > 0 ? speed[j] : 0.5 * (speed[k] + speed[j]));
                c.amp = amp[k];
            }
            if (!(c.speed <= limit))
                continue;
            c.n1 = half_power(speed, amp, k, -1, sa, sb, c.amp, &c.n1_flag);
            c.n2 = half_power(speed, amp, j, +1, sa, sb, c.amp, &c.n2_flag);
            if (edge != 0 || !(c.n2 > c.n1)) {
                c.af = NAN;
            } else {
                c.af = c.speed / (c.n2 - c.n1);
                c.af_bound = c.n1_flag != RBS_HP_FOUND || c.n2_flag != RBS_HP_FOUND;
            }
            if (count < max_out)
                out[count] = c;
            count++;
        }
    }
    return count;
}

/* ---- separation margins ---- */

double rbs_criteria_sm_required(double af, int above, const rbs_criteria_settings *c)
{
    if (isfinite(af) && af < c->af_critically_damped)
        return 0.0;
    if (c->sm_mode == RBS_SM_FIXED)
        return c->sm_fixed;
    if (!isfinite(af))
        return above ? 0.26 : 0.16;
    if (af <= 1.5) /* only with af_critically_damped <= 1.5, which the variant reader refuses */
        return 0.0;
    const double t = 17.0 * (1.0 - 1.0 / (af - 1.5));
    const double pct = above ? fmin(26.0, 10.0 + t) : fmin(16.0, t);
    return fmax(0.0, pct) / 100.0;
}

void rbs_criteria_margin(const rbs_critical *cr, const rbs_operating_range *op, const rbs_criteria_settings *c,
                         rbs_margin *out)
{
    const double Nc = cr->speed;
    memset(out, 0, sizeof *out);
    out->critically_damped = isfinite(cr->af) && cr->af < c->af_critically_damped;
    if (Nc < op->min) {
        out->position = RBS_POS_BELOW;
        out->required = rbs_criteria_sm_required(cr->af, 0, c);
        out->actual = (op->min - Nc) / Nc;
        out->pass = out->critically_damped || out->actual >= out->required;
    } else if (Nc > op->max) {
        out->position = RBS_POS_ABOVE;
        out->required = rbs_criteria_sm_required(cr->af, 1, c);
        out->actual = (Nc - op->max) / op->max;
        out->pass = out->critically_damped || out->actual >= out->required;
    } else {
        out->position = RBS_POS_INSIDE;
        const double dlo = (Nc - op->min) / Nc, dhi = (op->max - Nc) / op->max;
        out->required = rbs_criteria_sm_required(cr->af, dhi < dlo, c);
        out->actual = -fmin(dlo, dhi);
        out->pass = out->critically_damped;
    }
}

/* ---- curves over the operating range ---- */

/* A curve given by a getter: value(ctx, i) at x[i], NAN = missing. */
typedef double (*curve_get)(const void *ctx, size_t i);
typedef struct array_curve { const double *y; } array_curve;
static double array_get(const void *ctx, size_t i) { return ((const array_curve *)ctx)->y[i]; }

/* Value of the curve at speed s by linear interpolation between the nearest valid samples around it; NAN
 * when s is not bracketed. */
static double curve_at(const double *x, curve_get get, const void *ctx, size_t n, double s)
{
    size_t lo = n, hi = n;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(get(ctx, i)))
            continue;
        if (x[i] <= s)
            lo = i;
        if (x[i] >= s) {
            hi = i;
            break;
        }
    }
    if (lo == n || hi == n)
        return NAN;
    const double ylo = get(ctx, lo), yhi = get(ctx, hi);
    if (x[hi] == x[lo])
        return ylo;
    return ylo + (yhi - ylo) * (s - x[lo]) / (x[hi] - x[lo]);
}

/* Largest (sign = +1) or smallest (sign = −1) value of the curve over [a, b]: grid points inside and the two
 * ends (interpolated). *missing (may be NULL) counts grid points inside without a value. */
static double range_extreme(const double *x, curve_get get, const void *ctx, size_t n, double a, double b, int sign,
                            double *at, size_t *missing)
{
    double best = NAN;
    *at = NAN;
    if (missing)
        *missing = 0;
    const double ends[2] = {a, b};
    for (int e = 0; e < 2; e++) {
        if (!isfinite(ends[e]))
            continue;
        const double v = curve_at(x, get, ctx, n, ends[e]);
        if (isfinite(v) && (!isfinite(best) || sign * (v - best) > 0.0)) {
            best = v;
            *at = ends[e];
        }
    }
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] >= a && x[i] <= b))
            continue;
        const double v = get(ctx, i);
        if (!isfinite(v)) {
            if (missing)
                (*missing)++;
            continue;
        }
        if (!isfinite(best) || sign * (v - best) > 0.0) {
            best = v;
            *at = x[i];
        }
    }
    return best;
}

/* ---- stability ---- */

typedef struct modes_curve {
    const size_t *n_modes;
    const double *logdec;
    size_t stride;
} modes_curve;

/* smallest log decrement of the modes at speed i (NAN when none) */
static double modes_min(const void *ctx, size_t i)
{
    const modes_curve *mc = ctx;
    const size_t nm = mc->n_modes[i] < RBS_CRITERIA_MAX_MODES ? mc->n_modes[i] : RBS_CRITERIA_MAX_MODES;
    double d = NAN;
    for (size_t k = 0; k < nm; k++) {
        const double v = mc->logdec[i * mc->stride + k];
        if (isfinite(v))
            d = isfinite(d) ? fmin(d, v) : v;
    }
    return d;
}

void rbs_criteria_stability(const double *speed, const size_t *n_modes, const double *wd, const double *logdec,
                            size_t stride, size_t n, const rbs_operating_range *op, const rbs_criteria_settings *c,
                            rbs_stability_check *out)
{
    memset(out, 0, sizeof *out);
    out->min_log_decrement = out->at_speed = out->criterion_speed = NAN;
    const modes_curve mc = {n_modes, logdec, stride};
    size_t prev = n;
    double dprev = NAN;
    for (size_t i = 0; i < n; i++) {
        const double d = modes_min(&mc, i);
        if (!isfinite(d) || !isfinite(speed[i]))
            continue;
        /* criterion speed: the first fall below the required δ */
        if (!isfinite(out->criterion_speed) && d < c->min_log_decrement) {
            if (prev == n)
                out->criterion_speed = speed[i];
            else
                out->criterion_speed =
                    speed[prev] + (speed[i] - speed[prev]) * (dprev - c->min_log_decrement) / (dprev - d);
        }
        prev = i;
        dprev = d;
    }
    /* δ = 0 crossings of every mode: the one tracker (rbs_stability_track), which the Campbell figure and
     * its caption use too */
    out->n_crossings = rbs_stability_track(speed, n_modes, wd, logdec, stride, n, RBS_CRITERIA_MAX_MODES,
                                           out->crossings, RBS_CRITERIA_MAX_CROSSINGS);
    /* smallest δ over [min, trip] (the whole curve without an operating range) */
    const int given = op && op->given;
    out->min_log_decrement = range_extreme(speed, modes_min, &mc, n, given ? op->min : -INFINITY,
                                           given ? op->trip : INFINITY, -1, &out->at_speed, NULL);
    /* issue 22: the smallest δ at the maximum continuous speed and at trip, and the rule applied */
    out->ld_mcs = given ? curve_at(speed, modes_min, &mc, n, op->max) : NAN;
    out->ld_trip = given ? curve_at(speed, modes_min, &mc, n, op->trip) : NAN;
    out->rule = c->stability_speeds;
    out->q0 = out->q0_wd = NAN;
    const double judged = out->rule == RBS_STAB_MCS ? out->ld_mcs : out->rule == RBS_STAB_TRIP ? out->ld_trip
                                                                                                : out->min_log_decrement;
    out->pass = given ? isfinite(judged) && judged >= c->min_log_decrement : 1;
}

double rbs_criteria_orbit_decrement(double mu_re, double mu_im, double *ratio)
{
    const double a = hypot(mu_re, mu_im), arg = fabs(atan2(mu_im, mu_re));
    if (ratio)
        *ratio = arg / (2.0 * M_PI);
    if (!(a > 0.0) || !isfinite(a) || arg <= 1e-9)
        return NAN;
    return -log(a) / (arg / (2.0 * M_PI));
}

/* The smallest decrement of the multipliers at speed i (NAN without an orbit) and which one (*kbest). */
static double orbit_speed_decrement(const double *re, const double *im, int *kbest, double *max_abs)
{
    double best = NAN, mx = NAN;
    *kbest = -1;
    if (!isfinite(re[0]))
        return NAN;
    for (int k = 0; k < 12; k++) {
        if (!isfinite(re[k]) || !isfinite(im[k]) || im[k] < 0.0)
            continue; /* one of each conjugate pair */
        const double a = hypot(re[k], im[k]);
        mx = isfinite(mx) ? fmax(mx, a) : a;
        const double d = rbs_criteria_orbit_decrement(re[k], im[k], NULL);
        if (isfinite(d) && !(d >= best)) {
            best = d;
            *kbest = k;
        }
    }
    if (max_abs)
        *max_abs = mx;
    return best;
}

typedef struct orbit_curve { const double *d, *a; } orbit_curve;
static double orbit_d_get(const void *ctx, size_t i) { return ((const orbit_curve *)ctx)->d[i]; }
static double orbit_a_get(const void *ctx, size_t i) { return ((const orbit_curve *)ctx)->a[i]; }

/* The orbit criterion over [min, trip] from the multipliers at the grid speeds (12 per speed): the smallest
 * decrement over the grid speeds inside and the two ends (interpolated between the grid speeds around them,
 * as the other criteria), its multiplier, ratio and near-resonance from the grid speed nearest to where it
 * lies; the same for the largest |μ|. */
static void orbit_check(const rbs_criteria_input *in, rbs_orbit_check *o)
{
    memset(o, 0, sizeof *o);
    o->min_decrement = o->at_speed = o->mu_re = o->mu_im = o->mu_abs = o->ratio = NAN;
    o->max_abs = o->max_abs_speed = o->mode_wd = NAN;
    const size_t n = in->n_nl;
    double *d = malloc((2 * n + 1) * sizeof *d);
    int *kb = malloc((n + 1) * sizeof *kb);
    if (!d || !kb) {
        free(d);
        free(kb);
        o->n_missing = 1; /* cannot judge: fails */
        return;
    }
    double *a = d + n;
    for (size_t i = 0; i < n; i++) {
        d[i] = orbit_speed_decrement(in->orbit_mu_re + 12 * i, in->orbit_mu_im + 12 * i, &kb[i], &a[i]);
        if (in->nl_speed[i] >= in->op.min && in->nl_speed[i] <= in->op.trip)
            o->n_speeds += isfinite(a[i]);
    }
    const orbit_curve oc = {d, a};
    size_t miss = 0;
    o->min_decrement = range_extreme(in->nl_speed, orbit_d_get, &oc, n, in->op.min, in->op.trip, -1, &o->at_speed, &miss);
    o->n_missing = miss;
    o->max_abs = range_extreme(in->nl_speed, orbit_a_get, &oc, n, in->op.min, in->op.trip, 1, &o->max_abs_speed, NULL);
    /* the multiplier at the grid speed nearest to the smallest decrement */
    size_t ib = n;
    for (size_t i = 0; isfinite(o->at_speed) && i < n; i++)
        if (kb[i] >= 0 && (ib == n || fabs(in->nl_speed[i] - o->at_speed) < fabs(in->nl_speed[ib] - o->at_speed)))
            ib = i;
    if (ib < n) {
        const int k = kb[ib];
        const double re = in->orbit_mu_re[12 * ib + (size_t)k], im = in->orbit_mu_im[12 * ib + (size_t)k];
        double ratio;
        rbs_criteria_orbit_decrement(re, im, &ratio);
        o->mu_re = re, o->mu_im = im, o->mu_abs = hypot(re, im), o->ratio = ratio;
        o->resonance = ratio > 0.5 - RBS_RES_TOL ? RBS_RES_1_2 : ratio < RBS_RES_TOL ? RBS_RES_1_1 : RBS_RES_NONE;
        /* the linear mode whose frequency the multiplier's whirl matches */
        const double w = in->nl_speed[ib];
        if (in->lin_n_modes && in->lin_wd && ib < in->n_lin) {
            double best = INFINITY;
            for (size_t m = 0; m < in->lin_n_modes[ib] && m < RBS_CRITERIA_MAX_MODES; m++) {
                const double wd = in->lin_wd[ib * RBS_CRITERIA_MAX_MODES + m];
                const double e = fmin(fabs(wd - ratio * w), fabs(wd - (1.0 - ratio) * w));
                if (e < best) {
                    best = e;
                    o->mode = (int)m + 1;
                    o->mode_wd = wd;
                }
            }
        }
    }
    free(d);
    free(kb);
    o->pass = o->n_missing == 0 && isfinite(o->min_decrement) && o->min_decrement >= in->set.min_orbit_decrement;
}

/* ---- nonlinear margins ---- */

void rbs_criteria_nonlinear(double bifurcation, double oil_whirl, double sweep_stop, const rbs_operating_range *op,
                            const rbs_criteria_settings *c, rbs_nonlinear_check *out)
{
    memset(out, 0, sizeof *out);
    const double trip = op->trip;
    out->required = c->nonlinear_margin;
    out->bifurcation_bound = !isfinite(bifurcation);
    out->bifurcation_margin = ((out->bifurcation_bound ? sweep_stop : bifurcation) - trip) / trip;
    out->oil_whirl_bound = !isfinite(oil_whirl);
    out->oil_whirl_margin = ((out->oil_whirl_bound ? sweep_stop : oil_whirl) - trip) / trip;
    /* an event found must lie strictly above trip × (1 + margin); none up to the sweep's end passes when the
     * sweep reaches that speed (the event, if any, lies above the end) */
    const int pb = out->bifurcation_bound ? out->bifurcation_margin >= out->required
                                          : out->bifurcation_margin > out->required;
    const int pw = out->oil_whirl_bound ? out->oil_whirl_margin >= out->required : out->oil_whirl_margin > out->required;
    out->pass = pb && pw;
}

/* ---- amplitude ---- */

void rbs_criteria_amplitude(const double *speed, const double *seal_half, const double *bearing_half, size_t n,
                            double seal_c, double bearing_c, const rbs_operating_range *op,
                            const rbs_criteria_settings *c, rbs_amplitude_check *out)
{
    memset(out, 0, sizeof *out);
    size_t m1 = 0, m2 = 0;
    const array_curve sc = {seal_half}, bc = {bearing_half};
    out->seal_ratio = range_extreme(speed, array_get, &sc, n, op->min, op->trip, 1, &out->seal_at, &m1);
    out->bearing_ratio = range_extreme(speed, array_get, &bc, n, op->min, op->trip, 1, &out->bearing_at, &m2);
    out->n_missing = m1 > m2 ? m1 : m2;
    out->seal_um = 2.0 * out->seal_ratio * seal_c * 1e6;
    out->bearing_um = 2.0 * out->bearing_ratio * bearing_c * 1e6;
    /* a speed of the range without a value (contact, divergence) cannot be shown to be acceptable */
    out->pass = out->n_missing == 0 && out->seal_ratio <= c->max_amplitude_ratio &&
                out->bearing_ratio <= c->max_amplitude_ratio;
}

/* ---- verdict ---- */

const char *rbs_criteria_name(int criterion)
{
    switch (criterion) {
    case RBS_CRIT_SEPARATION: return "separation_margin";
    case RBS_CRIT_STABILITY: return "stability";
    case RBS_CRIT_NONLINEAR: return "nonlinear";
    case RBS_CRIT_SEAL_AMPLITUDE: return "seal_amplitude";
    case RBS_CRIT_BEARING_AMPLITUDE: return "bearing_amplitude";
    case RBS_CRIT_ORBIT: return "orbit_decrement";
    default: return "unknown";
    }
}

int rbs_criteria_evaluate(const rbs_criteria_input *in, rbs_criteria_result *out, rbs_error *err)
{
    memset(out, 0, sizeof *out);
    const rbs_operating_range *op = &in->op;
    out->given = op->given;
    if (op->given && !(op->min <= op->rated && op->rated <= op->max && op->max <= op->trip && op->min > 0.0))
        return rbs_error_set(err, RBS_EINVAL,
                             "operating range out of order: min %g, rated %g, max %g, trip %g rad/s (allowed "
                             "0 < min <= rated <= max <= trip)", op->min, op->rated, op->max, op->trip);
    if ((in->n_lin && (!in->lin_speed)) || (in->n_nl && !in->nl_speed))
        return rbs_error_set(err, RBS_EINVAL, "criteria: a curve has a length but no speeds");
    const double limit = op->given ? 1.25 * op->trip : INFINITY;
    /* criticals: linear response, then the nonlinear 1× component */
    const double *cs[2] = {in->lin_amp, in->nl_amp1x}, *cx[2] = {in->lin_speed, in->nl_speed};
    const size_t cn[2] = {in->n_lin, in->n_nl};
    for (int s = 0; s < 2; s++) {
        if (!cs[s] || !cn[s])
            continue;
        rbs_critical tmp[RBS_CRITERIA_MAX_PEAKS];
        size_t k = rbs_criteria_peaks(cx[s], cs[s], cn[s], limit, tmp, RBS_CRITERIA_MAX_PEAKS);
        if (k > RBS_CRITERIA_MAX_PEAKS)
            k = RBS_CRITERIA_MAX_PEAKS;
        for (size_t j = 0; j < k; j++) {
            out->criticals[out->n_criticals] = tmp[j];
            out->source[out->n_criticals] = s == 0 ? RBS_SOURCE_LINEAR : RBS_SOURCE_NONLINEAR;
            out->n_criticals++;
        }
    }
    if (in->n_lin && in->lin_n_modes && in->lin_wd && in->lin_logdec) {
        rbs_criteria_stability(in->lin_speed, in->lin_n_modes, in->lin_wd, in->lin_logdec, RBS_CRITERIA_MAX_MODES,
                               in->n_lin, op, &in->set, &out->stability);
        out->evaluated[RBS_CRIT_STABILITY] = 1;
    } else {
        out->stability.min_log_decrement = out->stability.at_speed = out->stability.criterion_speed = NAN;
    }
    if (!op->given) {
        out->evaluated[RBS_CRIT_STABILITY] = 0;
        out->pass = 0;
        return RBS_OK;
    }
    /* separation margins */
    int sep_ok = 1;
    for (size_t j = 0; j < out->n_criticals; j++) {
        rbs_criteria_margin(&out->criticals[j], op, &in->set, &out->margins[j]);
        sep_ok &= out->margins[j].pass;
    }
    out->evaluated[RBS_CRIT_SEPARATION] = (in->lin_amp && in->n_lin) || (in->nl_amp1x && in->n_nl);
    if (in->n_nl) {
        rbs_criteria_nonlinear(in->bifurcation, in->oil_whirl, in->sweep_stop, op, &in->set, &out->nonlinear);
        out->evaluated[RBS_CRIT_NONLINEAR] = 1;
    }
    if (in->n_nl && in->nl_seal_half && in->nl_bearing_half) {
        rbs_criteria_amplitude(in->nl_speed, in->nl_seal_half, in->nl_bearing_half, in->n_nl, in->seal_clearance,
                               in->bearing_clearance, op, &in->set, &out->amplitude);
        out->evaluated[RBS_CRIT_SEAL_AMPLITUDE] = out->evaluated[RBS_CRIT_BEARING_AMPLITUDE] = 1;
    }
    const int orbit_data = in->n_nl && in->orbit_mu_re && in->orbit_mu_im;
    if (orbit_data) {
        orbit_check(in, &out->orbit);
        out->evaluated[RBS_CRIT_ORBIT] = 1;
    } else {
        memset(&out->orbit, 0, sizeof out->orbit);
        out->orbit.min_decrement = out->orbit.at_speed = out->orbit.max_abs = NAN;
    }
    const int passed[RBS_NCRIT] = {
        sep_ok, out->stability.pass, out->nonlinear.pass,
        out->amplitude.n_missing == 0 && out->amplitude.seal_ratio <= in->set.max_amplitude_ratio,
        out->amplitude.n_missing == 0 && out->amplitude.bearing_ratio <= in->set.max_amplitude_ratio,
        out->orbit.pass};
    for (int k = 0; k < RBS_NCRIT; k++) {
        /* without a Floquet analysis the orbit criterion does not apply (not evaluated, not failed) */
        out->failed[k] = k == RBS_CRIT_ORBIT && !orbit_data ? 0 : !out->evaluated[k] || !passed[k];
        out->n_failed += (size_t)out->failed[k];
    }
    out->pass = out->n_failed == 0;
    return RBS_OK;
}

int rbs_criteria_compare(const rbs_criteria_result *a, const rbs_criteria_result *b)
{
    if (a->pass != b->pass)
        return 1;
    for (int k = 0; k < RBS_NCRIT; k++)
        if (a->failed[k] != b->failed[k])
            return 2;
    return 0;
}

/* ---- headroom over the requirements (doc/method.md §8.4): the tightest criterion ---- */

double rbs_criteria_headroom(const rbs_criteria_settings *s, const rbs_criteria_result *cr, int crit, size_t *which)
{
    double head = NAN;
    size_t w = 0;
    switch (crit) {
    case RBS_CRIT_SEPARATION:
        for (size_t i = 0; i < cr->n_criticals; i++) {
            const double h = cr->margins[i].actual - cr->margins[i].required;
            if (isfinite(head) && !(h < head))
                continue;
            head = h;
            w = i;
        }
        if (!cr->n_criticals)
            head = INFINITY;
        break;
    case RBS_CRIT_STABILITY: {
        const double dl = cr->stability.min_log_decrement, rq = s->min_log_decrement;
        if (cr->evaluated[crit] && isfinite(dl))
            head = rq > 0 ? dl / rq - 1 : dl;
        break;
    }
    case RBS_CRIT_NONLINEAR: {
        const rbs_nonlinear_check *nl = &cr->nonlinear;
        if (!cr->evaluated[crit])
            break;
        const int whirl = !(nl->bifurcation_margin <= nl->oil_whirl_margin) && isfinite(nl->oil_whirl_margin);
        head = (whirl ? nl->oil_whirl_margin : nl->bifurcation_margin) - nl->required;
        w = (size_t)whirl;
        break;
    }
    case RBS_CRIT_SEAL_AMPLITUDE:
    case RBS_CRIT_BEARING_AMPLITUDE: {
        const double q = crit == RBS_CRIT_SEAL_AMPLITUDE ? cr->amplitude.seal_ratio : cr->amplitude.bearing_ratio;
        if (cr->evaluated[crit] && isfinite(q))
            head = s->max_amplitude_ratio > 0 ? 1 - q / s->max_amplitude_ratio : -q;
        break;
    }
    case RBS_CRIT_ORBIT: {
        const double d = cr->orbit.min_decrement, rq = s->min_orbit_decrement;
        if (cr->evaluated[crit] && isfinite(d))
            head = rq > 0 ? d / rq - 1 : d;
        break;
    }
    default: break;
    }
    if (which)
        *which = w;
    return head;
}

int rbs_criteria_tightest(const rbs_criteria_settings *s, const rbs_criteria_result *cr, double *head)
{
    int best = -1;
    double hb = NAN;
    for (int k = 0; k < RBS_NCRIT; k++) {
        const double h = rbs_criteria_headroom(s, cr, k, NULL);
        if (isfinite(h) && (best < 0 || h < hb)) {
            best = k;
            hb = h;
        }
    }
    if (head)
        *head = hb;
    return best;
}

/* ---- linearised coefficients ---- */

/* K = -dF/d(X,Y) and C = -dF/d(U,V) of the bearing film and of the seal come from one central-difference
 * rule, the bearing models' (rbs_bearing_coeffs_by_differences, rbs/bearing_model.h). */

/* Capone's film at one speed, as that rule's force of (X, Y, U, V) */
typedef struct {
    const rbs_bearing_params *b;
    double omega;
} capone_at;

static int capone_force_xy(const void *ctx, double X, double Y, double U, double V, double *Fx, double *Fy)
{
    const capone_at *c = ctx;
    return rbs_bearing_force(c->b, c->omega, X, Y, U, V, Fx, Fy);
}

int rbs_criteria_bearing_coeffs(const rbs_bearing_params *b, double omega, double X, double Y, double K[4],
                                double C[4])
{
    const capone_at c = {b, omega};
    return rbs_bearing_coeffs_by_differences(capone_force_xy, &c, b->clearance, omega, X, Y, K, C) ? RBS_EINVAL
                                                                                                   : RBS_OK;
}

/* The seal model's force at disk position (X, Y) and velocity (U, V), coefficients read at the position's ε
 * (rbs/seal_model.h through the rotor). */
static int seal_force_xy(const void *ctx, double X, double Y, double U, double V, double *Fx, double *Fy)
{
    return rbs_rotor_seal_force((const rbs_rotor *)ctx, X, Y, U, V, Fx, Fy);
}

int rbs_criteria_linear_coeffs(const rbs_rotor *r, rbs_linear_coeffs *out, rbs_error *err)
{
    memset(out, 0, sizeof *out);
    double y[RBS_NSTATE];
    int st = rbs_rotor_equilibrium(r, y, NULL, err);
    if (st != RBS_OK)
        return st;
    const rbs_model *m = rbs_rotor_model(r);
    const double W = rbs_rotor_speed(r), Cs = m->seal.clearance;
    out->speed = W;
    out->seal_ecc = hypot(y[0], y[1]) / Cs;
    rbs_seal_coeffs c;
    if (rbs_rotor_seal_at(r, out->seal_ecc, &c))
        return rbs_error_set(err, RBS_ENUMERIC, "linear coefficients: seal coefficients unavailable at eps = %g",
                             out->seal_ecc);
    {   /* the seal model's linear coefficients (Muszynska's: K − Mf τ²Ω², DτΩ, D, 2MfτΩ, Mf) */
        double K[4], C[4];
        rbs_rotor_seal_linear(r, &c, K, C, &out->seal_M);
        out->seal_K = K[0];
        out->seal_k = K[1];
        out->seal_C = C[0];
        out->seal_c = C[1];
    }
    out->seal_wfr = out->seal_C > 0.0 ? out->seal_k / (out->seal_C * W) : NAN;
    if (rbs_bearing_coeffs_by_differences(seal_force_xy, r, Cs, W, y[0], y[1], out->seal_Kxy, out->seal_Cxy))
        return rbs_error_set(err, RBS_ENUMERIC, "linear coefficients: seal force unavailable near eps = %g",
                             out->seal_ecc);
    for (int b = 0; b < 2; b++) {
        const double X = y[2 + 2 * b], Y = y[3 + 2 * b];
        double Fx, Fy;
        out->brg_ecc[b] = hypot(X, Y) / m->bearing.clearance;
        if (rbs_rotor_bearing_force(r, X, Y, 0.0, 0.0, &Fx, &Fy) ||
            rbs_rotor_bearing_coeffs(r, X, Y, out->brg_K[b], out->brg_C[b]) != RBS_OK)
            return rbs_error_set(err, RBS_ENUMERIC, "linear coefficients: journal %d at eccentricity %g is outside "
                                 "the film", 2 + b, out->brg_ecc[b]);
        out->brg_load[b] = hypot(Fx, Fy);
    }
    return RBS_OK;
}

/* ---- the verdict of a finished sweep ---- */

/* The speed [rad/s] where the synchronous (period-1) orbit loses stability, for the nonlinear margin.
 * Today the sweep's bifurcation event (the first speed whose motion is no longer period-1). The Floquet
 * analysis of the periodic orbit, once it exists, locates this speed more precisely: plug it in HERE. */
/* The loss of synchronous stability the nonlinear margin is judged on: the Floquet-located speed when the
 * analysis found one (exact, not biased upward by a finite window), else the sweep's bifurcation event. */
static double loss_of_synchronous_stability(const rbs_method_result *mr)
{
    if (mr->floquet.computed && isfinite(mr->floquet.ev.value))
        return mr->floquet.ev.value;
    return mr->events[RBS_EV_BIFURCATION].value;
}

/* Issue 22: the least-damped mode's shape at the smallest δ's speed, at the maximum continuous speed and at
 * trip, and Q0 at the maximum continuous speed, from an exact linear analysis at those speeds (a rotor of the
 * method, VP surfaces evaluated directly). A failure leaves the entry not computed (ok 0, NAN). */
static void stability_extras(const rbs_model *m, const rbs_results *r, rbs_method_result *mr)
{
    rbs_stability_check *sc = &mr->criteria.stability;
    rbs_rotor *rot = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    if (rbs_rotor_new(&rot, m, mr->method, &e) != RBS_OK)
        return;
    const double at[3] = {sc->at_speed, r->operating.max, r->operating.trip};
    rbs_mode_shape *dst[3] = {&sc->mode_min, &sc->mode_mcs, &sc->mode_trip};
    for (int k = 0; k < 3; k++) {
        memset(dst[k], 0, sizeof *dst[k]);
        dst[k]->speed = at[k];
        dst[k]->logdec = dst[k]->wd = dst[k]->disk_share = dst[k]->journal2_share = dst[k]->journal3_share = NAN;
        rbs_error_clear(&e);
        if (!isfinite(at[k]) || rbs_rotor_set_speed(rot, at[k], 0, &e) != RBS_OK)
            continue;
        if (rbs_stability_mode_shape(rot, dst[k], &e) != RBS_OK)
            dst[k]->ok = 0;
        if (k == 1) {
            rbs_error_clear(&e);
            if (rbs_stability_rotor_q0(rot, &sc->q0, &sc->q0_wd, &e) != RBS_OK)
                sc->q0 = sc->q0_wd = NAN;
            /* issue 23: every mode's shape at the maximum continuous speed (none when it fails) */
            rbs_error_clear(&e);
            if (rbs_stability_rotor_shapes(rot, sc->modes_mcs, RBS_CRITERIA_MAX_MODES, &sc->n_modes_mcs, &e) !=
                RBS_OK)
                sc->n_modes_mcs = 0;
        }
    }
    /* the shape of each crossing mode at its crossing speed (is it a journal mode, the film's own?) */
    const size_t nx = sc->n_crossings < RBS_CRITERIA_MAX_CROSSINGS ? sc->n_crossings : RBS_CRITERIA_MAX_CROSSINGS;
    for (size_t k = 0; k < nx; k++) {
        rbs_crossing *x = &sc->crossings[k];
        rbs_mode_shape ms;
        rbs_error_clear(&e);
        if (rbs_rotor_set_speed(rot, x->speed, 0, &e) == RBS_OK &&
            rbs_stability_rotor_mode_near(rot, x->frequency, 0.0, &ms, &e) == RBS_OK) {
            x->whirl = ms.whirl;
            x->disk_share = ms.disk_share;
        }
    }
    rbs_rotor_free(rot);
}

static int judge_method(const rbs_model *m, const rbs_results *r, rbs_method_result *mr, rbs_error *err)
{
    const size_t n = mr->n_speeds;
    double *buf = malloc((6 * n + 2 * n * RBS_CRITERIA_MAX_MODES + 1) * sizeof *buf);
    size_t *nm = malloc((n ? n : 1) * sizeof *nm);
    if (!buf || !nm) {
        free(buf);
        free(nm);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory judging the design-review criteria");
    }
    double *speed = buf, *lamp = buf + n, *a1x = buf + 2 * n, *seal = buf + 3 * n, *brg = buf + 4 * n,
           *lspeed = buf + 5 * n, *wd = buf + 6 * n, *ld = wd + n * RBS_CRITERIA_MAX_MODES;
    int have_lin = 0, have_modes = 0;
    for (size_t i = 0; i < n; i++) {
        const rbs_speed_result *s = &mr->speeds[i];
        const int ok = s->outcome == RBS_OUTCOME_OK;
        speed[i] = s->speed;
        lspeed[i] = s->speed;
        lamp[i] = s->lin_amp[1];
        have_lin |= isfinite(lamp[i]);
        a1x[i] = ok && s->motion == RBS_MOTION_PERIOD1 ? s->comp1x[0] : NAN;
        seal[i] = ok ? fmax(s->amplitude[0], s->amplitude[1]) : NAN;
        brg[i] = ok ? fmax(s->amplitude[2], s->amplitude[3]) : NAN;
        nm[i] = 0;
        if (mr->modes) {
            const rbs_modes *md = &mr->modes[i];
            nm[i] = md->n > RBS_CRITERIA_MAX_MODES ? RBS_CRITERIA_MAX_MODES : md->n;
            for (size_t k = 0; k < nm[i]; k++) {
                wd[i * RBS_CRITERIA_MAX_MODES + k] = md->wd[k];
                ld[i * RBS_CRITERIA_MAX_MODES + k] = md->logdec[k];
            }
            have_modes |= nm[i] > 0;
        }
    }
    rbs_criteria_input in;
    memset(&in, 0, sizeof in);
    in.op = r->operating;
    in.set = r->criteria;
    in.sweep_start = r->start;
    in.sweep_stop = r->stop;
    if (have_lin || have_modes) {
        in.n_lin = n;
        in.lin_speed = lspeed;
        in.lin_amp = have_lin ? lamp : NULL;
        in.lin_n_modes = have_modes ? nm : NULL;
        in.lin_wd = have_modes ? wd : NULL;
        in.lin_logdec = have_modes ? ld : NULL;
    }
    in.n_nl = n;
    in.nl_speed = speed;
    in.nl_amp1x = a1x;
    in.nl_seal_half = seal;
    in.nl_bearing_half = brg;
    in.seal_clearance = m->seal.clearance;
    in.bearing_clearance = m->bearing.clearance;
    in.bifurcation = loss_of_synchronous_stability(mr);
    in.oil_whirl = mr->events[RBS_EV_OIL_WHIRL].value;
    double *mu = NULL;
    if (mr->floquet.computed) {
        mu = malloc((24 * n + 1) * sizeof *mu);
        if (!mu) {
            free(buf);
            free(nm);
            return rbs_error_set(err, RBS_ENOMEM, "out of memory judging the design-review criteria");
        }
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < 12; k++) {
                const rbs_speed_result *sp = &mr->speeds[i];
                const int ok = sp->floquet_status == RBS_FLOQ_OK;
                mu[12 * i + (size_t)k] = ok ? sp->floquet_mu_re[k] : NAN;
                mu[12 * n + 12 * i + (size_t)k] = ok ? sp->floquet_mu_im[k] : NAN;
            }
        in.orbit_mu_re = mu;
        in.orbit_mu_im = mu + 12 * n;
    }
    int st = rbs_criteria_evaluate(&in, &mr->criteria, err);
    free(mu);
    free(buf);
    free(nm);
    if (st == RBS_OK && r->operating.given && have_modes)
        stability_extras(m, r, mr);
    return st;
}

int rbs_criteria_results(const rbs_model *m, rbs_results *r, rbs_error *err)
{
    if (!m || !r)
        return rbs_error_set(err, RBS_EINVAL, "rbs_criteria_results: bad argument");
    r->verdict_reason[0] = '\0';
    for (int k = 0; k < RBS_NMETHODS; k++) {
        memset(&r->methods[k].criteria, 0, sizeof r->methods[k].criteria);
        r->methods[k].criteria.given = 0;
    }
    const rbs_operating_range *op = &r->operating;
    if (!op->given) {
        snprintf(r->verdict_reason, sizeof r->verdict_reason,
                 "no operating range given (the variant has no [operating] section)");
        return RBS_OK;
    }
    const double tol = 1e-9 * fmax(1.0, fabs(r->stop));
    if (op->min < r->start - tol || op->trip > r->stop + tol) {
        snprintf(r->verdict_reason, sizeof r->verdict_reason,
                 "the operating range %.6g .. %.6g rad/s (min .. trip) is not inside the sweep %.6g .. %.6g rad/s",
                 op->min, op->trip, r->start, r->stop);
        return RBS_OK;
    }
    for (int k = 0; k < RBS_NMETHODS; k++) {
        if (!r->methods[k].present || !r->methods[k].n_speeds)
            continue;
        const int st = judge_method(m, r, &r->methods[k], err);
        if (st != RBS_OK)
            return st;
    }
    return RBS_OK;
}
