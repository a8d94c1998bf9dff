/* analysis.c — what the report and the nightly comparison read off a sweep (doc/method.md §5).
 *
 * Motion type from the kept Poincaré points: period-1 when every displacement's spread is <= 1e-3 of
 * clearance; period-n for the smallest n <= 8 with |P(k+n) − P(k)| below 1e-3 C and below 2e-3 of the
 * cloud's spread, whose rotation number about the cloud's centroid (disk plane) is p/n within 0.01/n (a
 * small torus just past a Neimark–Sacker point is not period-n because n·ρ is near an integer); otherwise quasi-periodic or
 * chaotic, told apart by the mean logarithmic growth per revolution of the distance between each point's
 * trajectory and its nearest neighbour's in the 8-dimensional section, as the slope over 4 revolutions
 * (a Rosenstein-style largest-Lyapunov estimate: ~0 on an invariant circle, where the section map is a
 * smooth rotation; > 0 on a strange attractor).
 * Events exactly as doc/method.md §5 defines them; each carries its rule and the numbers compared, or the
 * reason it is absent.
 * Coast-down: period-1 returns at the first speed going down whose disk spread is back within the
 * bifurcation rule's 1e-3 C after a stretch above it. Hysteresis (issue 22, rbs_analysis_regain): the
 * bracket of the return from settled coast-down speeds only (settle test passed), hysteresis when the
 * lowest settled whirl lies below the located loss; hysteresis_width is then the alias of the located
 * loss's hysteresis (its smallest width, 0 for none), the grid difference only without a Floquet loss.
 * Transient (rbs_analysis_transient): a speed classified period-n / quasi-periodic / chaotic whose kept
 * Poincaré spread still grows (second half's range > 1.01 × the first half's) while its continued
 * period-1 orbit has |max |μ| − 1| < 1e-3 (rbs_periodic_sweep) is a slow transient near the loss of
 * synchronous stability, not a settled motion.
 * Periodic windows (rbs_analysis_windows): maximal runs of period-1 / period-n grid speeds whose neighbours
 * right below and above are quasi-periodic or chaotic, with their evidence (return distance, distinct
 * Poincaré points, the journal's dominant line, the neighbours' spread). Threshold sensitivity
 * (rbs_analysis_threshold_case): a shallow copy of the speeds classified again with both Poincaré
 * tolerances scaled, the transient rule and the event rules applied to the copy — no new simulation.
 * rbs_analysis_annotate stores both and states the oil whirl's dominant journal line in its evidence. */
#include "rbs/analysis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/sim.h"

double rbs_analysis_spread(const double *P, size_t n, size_t stride, int q)
{
    if (n == 0)
        return 0.0;
    double lo = P[q], hi = P[q];
    for (size_t i = 1; i < n; i++) {
        const double v = P[i * stride + (size_t)q];
        lo = fmin(lo, v);
        hi = fmax(hi, v);
    }
    return hi - lo;
}

static double dist(const double *a, const double *b, int dim)
{
    double s = 0.0;
    for (int q = 0; q < dim; q++)
        s += (a[q] - b[q]) * (a[q] - b[q]);
    return sqrt(s);
}

/* Largest |P(k+m) - P(k)| over k and the four displacements (0 with fewer than m + 1 points). */
static double return_distance(const double *P, size_t n, size_t stride, int m)
{
    double worst = 0.0;
    for (size_t k = 0; k + (size_t)m < n; k++)
        for (int q = 0; q < 4; q++)
            worst = fmax(worst, fabs(P[(k + (size_t)m) * stride + (size_t)q] - P[k * stride + (size_t)q]));
    return worst;
}

double rbs_analysis_rotation(const double *P, size_t n, size_t stride, size_t steps)
{
    if (!P || n < 3)
        return NAN;
    double cx = 0.0, cy = 0.0;
    for (size_t i = 0; i < n; i++)
        cx += P[i * stride], cy += P[i * stride + 1];
    cx /= (double)n, cy /= (double)n;
    if (steps == 0 || steps > n - 1)
        steps = n - 1;
    double sum = 0.0, prev = atan2(P[1] - cy, P[0] - cx);
    for (size_t i = 1; i <= steps; i++) {
        const double a = atan2(P[i * stride + 1] - cy, P[i * stride] - cx);
        double d = a - prev;
        d -= 2.0 * M_PI * floor(d / (2.0 * M_PI) + 0.5); /* to (−π, π] */
        sum += d;
        prev = a;
    }
    return sum / (2.0 * M_PI * (double)steps);
}

/* 1 when the cloud turns a whole number of times about its centroid (disk plane) every m revolutions: the
 * angle advanced over each block of m consecutive steps is a multiple of 2π within RBS_PERIOD_ROT_TOL turns
 * on average over the blocks (per block, so that a period-2 set whose steps read ±π with noise still sums
 * to a multiple of 2π). A torus with rotation number ρ is off by the distance of m·ρ to an integer. */
static int rotation_locked(const double *P, size_t n, size_t stride, int m)
{
    if (n < (size_t)m + 2)
        return 1; /* too few points to tell: the return distance decides */
    double cx = 0.0, cy = 0.0;
    for (size_t i = 0; i < n; i++)
        cx += P[i * stride], cy += P[i * stride + 1];
    cx /= (double)n, cy /= (double)n;
    double off = 0.0, block = 0.0, prev = atan2(P[1] - cy, P[0] - cx);
    size_t nb = 0;
    for (size_t i = 1; i < n; i++) {
        const double a = atan2(P[i * stride + 1] - cy, P[i * stride] - cx);
        double d = a - prev;
        d -= 2.0 * M_PI * floor(d / (2.0 * M_PI) + 0.5);
        block += d;
        prev = a;
        if (i % (size_t)m == 0) {
            const double turns = block / (2.0 * M_PI);
            off += fabs(turns - round(turns));
            nb++;
            block = 0.0;
        }
    }
    return nb == 0 || off / (double)nb < RBS_PERIOD_ROT_TOL;
}

/* rbs_analysis_motion with the Poincaré tolerances given: spread_tol for period-1, period_tol and
 * period_rel (of the spread) for period-n (the threshold sensitivity scales all three). */
static int motion_tol(const double *P, size_t n, size_t stride, double spread_tol, double period_tol,
                      double period_rel, int *period, double *spread, double *divergence)
{
    double sp = 0.0;
    for (int q = 0; q < 4; q++)
        sp = fmax(sp, rbs_analysis_spread(P, n, stride, q));
    *spread = sp;
    *divergence = 0.0;
    if (sp <= spread_tol) {
        *period = 1;
        return RBS_MOTION_PERIOD1;
    }
    /* period-n: the return distance below both the absolute tolerance and RBS_PERIOD_REL of the cloud's
     * size (a torus of radius 2e-3 C returns within 1e-3 C after a few revolutions whenever n·ρ is near an
     * integer), and the cloud's rotation number n-locked (rbs_analysis_rotation: p/n within
     * RBS_PERIOD_ROT_TOL / n) */
    const double ptol = fmin(period_tol, period_rel * sp);
    for (int m = 2; m <= RBS_PERIOD_MAX; m++) {
        if (n < (size_t)(2 * m))
            break;
        if (return_distance(P, n, stride, m) < ptol && rotation_locked(P, n, stride, m)) {
            *period = m;
            return RBS_MOTION_PERIODN;
        }
    }
    *period = 0;
    /* nearest-neighbour divergence: slope over k = 0..K revolutions of the mean log distance between each
     * point's trajectory and its nearest neighbour's (Rosenstein et al. 1993). A one-step ratio alone is
     * biased low on a strange attractor: the part of the initial separation along contracting directions
     * collapses in the first step (on the Henon map, lambda = 0.42, it read 0.19-0.38 from 150 points, so
     * the 0.25 threshold was a coin toss); following the pair for K steps lets the separation align with
     * the unstable direction. On an invariant circle every distance is preserved on average: slope ~0. */
    const size_t K = n > RBS_CHAOS_STEPS + 3 ? RBS_CHAOS_STEPS : (n > 4 ? n - 4 : 0);
    if (K == 0)
        return RBS_MOTION_QUASI;
    double S[RBS_CHAOS_STEPS + 1] = {0};
    size_t cnt = 0;
    for (size_t i = 0; i + K < n; i++) {
        double best = INFINITY;
        size_t bj = 0;
        for (size_t j = 0; j + K < n; j++) {
            if (j == i || j + 1 == i || i + 1 == j)
                continue;
            const double d = dist(P + i * stride, P + j * stride, 8);
            if (d < best && d > 0.0) {
                best = d;
                bj = j;
            }
        }
        if (!isfinite(best))
            continue;
        double L[RBS_CHAOS_STEPS + 1];
        int ok = 1;
        for (size_t k = 0; k <= K && ok; k++) {
            const double dk = dist(P + (i + k) * stride, P + (bj + k) * stride, 8);
            ok = dk > 0.0;
            L[k] = ok ? log(dk) : 0.0;
        }
        if (!ok)
            continue;
        for (size_t k = 0; k <= K; k++)
            S[k] += L[k];
        cnt++;
    }
    if (cnt) {
        /* least-squares slope of the mean log distance against k */
        const double km = 0.5 * (double)K;
        double num = 0.0, den = 0.0;
        for (size_t k = 0; k <= K; k++) {
            num += ((double)k - km) * S[k] / (double)cnt;
            den += ((double)k - km) * ((double)k - km);
        }
        *divergence = num / den;
    }
    return *divergence > RBS_CHAOS_DIVERGENCE ? RBS_MOTION_CHAOTIC : RBS_MOTION_QUASI;
}

int rbs_analysis_motion(const double *P, size_t n, size_t stride, int *period, double *spread, double *divergence)
{
    return motion_tol(P, n, stride, RBS_BIF_SPREAD, RBS_PERIOD_TOL, RBS_PERIOD_REL, period, spread, divergence);
}

void rbs_analysis_components(const double *amp, size_t nbins, unsigned revs, double *c1x, double *chalf,
                             double *half_order)
{
    *c1x = revs < nbins ? amp[revs] : 0.0;
    size_t lo = (size_t)ceil(RBS_WHIRL_BAND_LO * revs - 1e-9), hi = (size_t)floor(RBS_WHIRL_BAND_HI * revs + 1e-9);
    double best = 0.0;
    size_t bk = lo;
    for (size_t k = lo; k <= hi && k < nbins; k++)
        if (amp[k] > best) {
            best = amp[k];
            bk = k;
        }
    *chalf = best;
    *half_order = revs ? (double)bk / (double)revs : 0.0;
}

double rbs_analysis_parabola_vertex(const double *x, const double *y)
{
    const double d1 = (y[1] - y[0]) / (x[1] - x[0]), d2 = (y[2] - y[1]) / (x[2] - x[1]);
    const double a = (d2 - d1) / (x[2] - x[0]);
    if (!(a < 0.0))
        return x[1];
    /* y = y1 + d1 (x − x1)... vertex of the interpolating parabola */
    const double b = d1 - a * (x[0] + x[1]);
    const double v = -b / (2.0 * a);
    return (v >= x[0] && v <= x[2]) ? v : x[1];
}

/* disk spread of one speed (x1, y1), as the bifurcation rule measures it */
static double disk_spread(const rbs_speed_result *s)
{
    return fmax(rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, 0),
                rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, 1));
}

static void set_event(rbs_event *e, double v, const char *rule)
{
    e->value = v;
    snprintf(e->rule, sizeof e->rule, "%s", rule);
    e->evidence[0] = e->reason[0] = '\0';
}

static const char *RULE_CRIT = "speed of the largest 1× disk amplitude (Y1) among period-1 speeds, refined by a "
                               "parabola through the three speeds around the peak";
static const char *RULE_BIF = "first speed where the disk's kept Poincaré points (x1, y1) spread more than 1e-3 C "
                              "(loss of period-1)";
static const char *RULE_WHIRL = "first speed above the bifurcation point where the journal's (Y2) largest "
                                "component in 0.40–0.60× is at least 5× its 1× component and the journal's half "
                                "peak-to-peak Y2 exceeds 0.5 c";
static const char *RULE_STAB = "lowest speed where the largest real part of the eigenvalues of the model "
                               "linearised at the static equilibrium crosses zero (linear interpolation)";

/* The events with the Poincaré spread tolerance tol (RBS_BIF_SPREAD nominally): the bifurcation rule
 * compares the disk spread with it; the critical speed and the oil whirl read the motion classes and the
 * bifurcation index as classified (at the same tolerance by the caller). */
static void events_tol(rbs_method_result *mr, double tol)
{
    const size_t n = mr->n_speeds;
    rbs_speed_result *S = mr->speeds;
    rbs_event *ev = mr->events;
    set_event(&ev[RBS_EV_CRITICAL], NAN, RULE_CRIT);
    set_event(&ev[RBS_EV_BIFURCATION], NAN, RULE_BIF);
    set_event(&ev[RBS_EV_OIL_WHIRL], NAN, RULE_WHIRL);
    set_event(&ev[RBS_EV_STABILITY], NAN, RULE_STAB);
    mr->linear_critical = NAN;

    /* bifurcation: disk spread */
    size_t ib = n;
    for (size_t i = 0; i < n; i++) {
        if (S[i].outcome != RBS_OUTCOME_OK)
            continue;
        const double sp = disk_spread(&S[i]);
        if (sp > tol) {
            ib = i;
            ev[RBS_EV_BIFURCATION].value = S[i].speed;
            snprintf(ev[RBS_EV_BIFURCATION].evidence, sizeof ev[0].evidence,
                     "disk Poincaré spread %.3g C at %g rad/s%s", sp, S[i].speed, "");
            if (i > 0) {
                const double sp0 = disk_spread(&S[i - 1]);
                size_t L = strlen(ev[RBS_EV_BIFURCATION].evidence);
                snprintf(ev[RBS_EV_BIFURCATION].evidence + L, sizeof ev[0].evidence - L,
                         "; %.3g C at %g rad/s", sp0, S[i - 1].speed);
            }
            break;
        }
    }
    if (ib == n)
        snprintf(ev[RBS_EV_BIFURCATION].reason, sizeof ev[0].reason,
                 "the disk stays period-1 (Poincaré spread ≤ %.2g C) at every speed without contact in %g..%g rad/s",
                 tol, n ? S[0].speed : 0.0, n ? S[n - 1].speed : 0.0);

    /* critical speed: largest 1x disk amplitude among period-1 speeds */
    size_t ic = n;
    double best = -1.0;
    for (size_t i = 0; i < n; i++)
        if (S[i].outcome == RBS_OUTCOME_OK && S[i].motion == RBS_MOTION_PERIOD1 && S[i].comp1x[0] > best) {
            best = S[i].comp1x[0];
            ic = i;
        }
    if (ic == n) {
        snprintf(ev[RBS_EV_CRITICAL].reason, sizeof ev[0].reason, "no period-1 speed in the sweep");
    } else if (ic == 0 || ic == n - 1 || S[ic - 1].motion != RBS_MOTION_PERIOD1 ||
               S[ic + 1].motion != RBS_MOTION_PERIOD1) {
        /* peak at the end of the period-1 range: no interior maximum */
        snprintf(ev[RBS_EV_CRITICAL].reason, sizeof ev[0].reason,
                 "the largest 1× disk amplitude (%.4g C) is at the edge of the period-1 range (%g rad/s): no "
                 "interior peak", best, S[ic].speed);
    } else {
        const double x[3] = {S[ic - 1].speed, S[ic].speed, S[ic + 1].speed};
        const double y[3] = {S[ic - 1].comp1x[0], S[ic].comp1x[0], S[ic + 1].comp1x[0]};
        ev[RBS_EV_CRITICAL].value = rbs_analysis_parabola_vertex(x, y);
        snprintf(ev[RBS_EV_CRITICAL].evidence, sizeof ev[0].evidence,
                 "1× Y1 amplitude %.5g / %.5g / %.5g C at %g / %g / %g rad/s", y[0], y[1], y[2], x[0], x[1], x[2]);
    }

    /* oil whirl above the bifurcation */
    if (ib == n) {
        snprintf(ev[RBS_EV_OIL_WHIRL].reason, sizeof ev[0].reason, "no bifurcation point, so no oil whirl above it");
    } else {
        size_t iw = n;
        double maxratio = 0.0, maxratio_speed = 0.0, amp_at = 0.0;
        for (size_t i = ib + 1; i < n; i++) { /* strictly above the bifurcation point (doc/method.md §5) */
            if (S[i].outcome != RBS_OUTCOME_OK)
                continue;
            const double ratio = S[i].comp1x[1] > 0 ? S[i].comp_half[1] / S[i].comp1x[1] : INFINITY;
            if (ratio > maxratio) {
                maxratio = ratio;
                maxratio_speed = S[i].speed;
                amp_at = S[i].amplitude[3];
            }
            if (ratio >= RBS_WHIRL_RATIO && S[i].amplitude[3] > RBS_WHIRL_AMP) {
                iw = i;
                break;
            }
        }
        if (iw < n) {
            ev[RBS_EV_OIL_WHIRL].value = S[iw].speed;
            snprintf(ev[RBS_EV_OIL_WHIRL].evidence, sizeof ev[0].evidence,
                     "journal Y2: %.4g c at %.3f× vs 1× %.4g c (ratio %.3g ≥ 5); half peak-to-peak %.3g c > 0.5",
                     S[iw].comp_half[1], S[iw].half_order[1], S[iw].comp1x[1],
                     S[iw].comp1x[1] > 0 ? S[iw].comp_half[1] / S[iw].comp1x[1] : INFINITY, S[iw].amplitude[3]);
        } else {
            snprintf(ev[RBS_EV_OIL_WHIRL].reason, sizeof ev[0].reason,
                     "above the bifurcation no speed has both a 0.40–0.60× journal component ≥ 5× its 1× and Y2 > 0.5 c "
                     "(largest ratio %.3g at %g rad/s, Y2 %.3g c there)", maxratio, maxratio_speed, amp_at);
        }
    }

    /* linear stability threshold and linearised critical speed */
    if (mr->modes) {
        size_t is = n;
        for (size_t i = 1; i < n; i++)
            if (mr->modes[i - 1].max_re < 0.0 && mr->modes[i].max_re >= 0.0) {
                is = i;
                break;
            }
        if (n && mr->modes[0].max_re >= 0.0) {
            ev[RBS_EV_STABILITY].value = S[0].speed;
            snprintf(ev[RBS_EV_STABILITY].evidence, sizeof ev[0].evidence,
                     "already unstable at the first speed: max Re(λ) = %.4g 1/s", mr->modes[0].max_re);
        } else if (is < n) {
            const double a = mr->modes[is - 1].max_re, b = mr->modes[is].max_re;
            const double w0 = mr->modes[is - 1].speed, w1 = mr->modes[is].speed;
            ev[RBS_EV_STABILITY].value = w0 + (w1 - w0) * (-a) / (b - a);
            snprintf(ev[RBS_EV_STABILITY].evidence, sizeof ev[0].evidence,
                     "max Re(λ) = %.4g 1/s at %g rad/s, %.4g 1/s at %g rad/s", a, w0, b, w1);
        } else {
            /* the largest real part over the speeds that had a linear analysis (a speed without a static
             * equilibrium has max_re = NAN and says nothing about stability) */
            double largest = -INFINITY;
            size_t analysed = 0;
            for (size_t i = 0; i < n; i++)
                if (isfinite(mr->modes[i].max_re)) {
                    analysed++;
                    if (mr->modes[i].max_re > largest)
                        largest = mr->modes[i].max_re;
                }
            if (analysed)
                snprintf(ev[RBS_EV_STABILITY].reason, sizeof ev[0].reason,
                         "every eigenvalue keeps a negative real part over the %zu analysed speeds (largest %.4g 1/s)",
                         analysed, largest);
            else
                snprintf(ev[RBS_EV_STABILITY].reason, sizeof ev[0].reason,
                         "no linear analysis was possible: no speed of the sweep has a static equilibrium");
        }
        /* linearised critical speed: interior peak of the linear unbalance response, parabola-refined */
        size_t ip = n;
        double best_u = -1.0;
        for (size_t i = 0; i < n; i++)
            if (isfinite(mr->modes[i].unbalance_y1) && mr->modes[i].unbalance_y1 > best_u) {
                best_u = mr->modes[i].unbalance_y1;
                ip = i;
            }
        if (ip > 0 && ip + 1 < n && isfinite(mr->modes[ip - 1].unbalance_y1) && isfinite(mr->modes[ip + 1].unbalance_y1)) {
            const double x[3] = {mr->modes[ip - 1].speed, mr->modes[ip].speed, mr->modes[ip + 1].speed};
            const double y[3] = {mr->modes[ip - 1].unbalance_y1, mr->modes[ip].unbalance_y1, mr->modes[ip + 1].unbalance_y1};
            mr->linear_critical = rbs_analysis_parabola_vertex(x, y);
        }
    } else {
        snprintf(ev[RBS_EV_STABILITY].reason, sizeof ev[0].reason, "linear analysis not run");
    }
}

void rbs_analysis_events(rbs_method_result *mr)
{
    events_tol(mr, RBS_BIF_SPREAD);
}

static size_t coastdown_return_tol(const rbs_speed_result *S, size_t n, double tol)
{
    int left = 0;
    for (size_t k = 0; k < n; k++) {
        if (S[k].outcome != RBS_OUTCOME_OK)
            continue;
        if (disk_spread(&S[k]) > tol)
            left = 1;
        else if (left)
            return k;
    }
    return n;
}

size_t rbs_analysis_coastdown_return(const rbs_speed_result *S, size_t n)
{
    return coastdown_return_tol(S, n, RBS_BIF_SPREAD);
}

/* The largest Poincaré spread of the first (*a) and the last (*b) half of n points; 0 when there are too few
 * points (< 8) to tell. */
static int half_spreads(const double *P, size_t n, size_t stride, double *a, double *b)
{
    *a = *b = 0.0;
    if (!P || n < 8)
        return 0;
    const size_t h = n / 2;
    for (int q = 0; q < 4; q++) {
        *a = fmax(*a, rbs_analysis_spread(P, h, stride, q));
        *b = fmax(*b, rbs_analysis_spread(P + (n - h) * stride, h, stride, q));
    }
    return 1;
}

/* 1 when the kept spread differs by more than RBS_SPREAD_GROWTH between the two halves (either way) */
static int spread_changing(const double *P, size_t n, size_t stride)
{
    double a, b;
    if (!half_spreads(P, n, stride, &a, &b))
        return 0;
    return fabs(b - a) > RBS_SPREAD_GROWTH * fmax(a, b);
}

int rbs_analysis_regain(const rbs_speed_result *S, size_t n, double loss, double *lo, double *hi,
                        unsigned *excluded)
{
    *lo = *hi = NAN;
    *excluded = 0;
    double last_off = NAN;
    for (size_t k = 0; S && k < n; k++) {
        const rbs_speed_result *s = &S[k];
        if (s->outcome != RBS_OUTCOME_OK)
            continue;
        const int p1 = disk_spread(s) <= RBS_BIF_SPREAD;
        const int unsettled = s->settle_win == 0.0 ||
                              (isnan(s->settle_win) && spread_changing(s->poincare, s->n_poincare, RBS_NPC));
        if (!p1 && unsettled) {
            (*excluded)++;
            continue;
        }
        if (!p1) {
            last_off = s->speed;
            continue;
        }
        if (isnan(last_off))
            continue; /* period-1 before any counted whirl (the top of the branch) */
        *lo = s->speed;
        *hi = last_off;
        return last_off < loss ? RBS_HYST_BRACKET : RBS_HYST_NONE;
    }
    return RBS_HYST_UNKNOWN;
}

void rbs_analysis_coastdown(rbs_method_result *mr)
{
    mr->coastdown_return = mr->hysteresis_width = mr->coastdown_lowest = NAN;
    if (!mr->coast || !mr->n_coast)
        return;
    mr->coastdown_lowest = mr->coast[mr->n_coast - 1].speed;
    const size_t k = rbs_analysis_coastdown_return(mr->coast, mr->n_coast);
    if (k == mr->n_coast) {
        if (mr->floquet.computed && isfinite(mr->floquet.ev.value))
            mr->hysteresis_width = mr->floquet.hysteresis;
        return;
    }
    mr->coastdown_return = mr->coast[k].speed;
    /* deprecated alias (issue 22): with the Floquet analysis, the located loss's hysteresis
     * (synchronous_stability_loss.hysteresis: the smallest width its bracket allows, 0 for none), so the two
     * keys agree; without it the old grid difference */
    mr->hysteresis_width = mr->floquet.computed && isfinite(mr->floquet.ev.value)
                               ? mr->floquet.hysteresis
                               : mr->events[RBS_EV_BIFURCATION].value - mr->coastdown_return; /* NAN if no bifurcation */
}

/* ------------------------------------------------------------------------------------------------ */
/* transients near the loss of synchronous stability                                                */

int rbs_analysis_spread_growing(const double *P, size_t n, size_t stride)
{
    double a, b;
    if (!half_spreads(P, n, stride, &a, &b))
        return 0;
    return b > 0.1 * RBS_PERIOD_TOL && b > (1.0 + RBS_SPREAD_GROWTH) * a;
}

size_t rbs_analysis_transient(rbs_method_result *mr)
{
    size_t k = 0;
    for (size_t i = 0; mr && i < mr->n_speeds; i++) {
        rbs_speed_result *s = &mr->speeds[i];
        if (s->outcome != RBS_OUTCOME_OK || s->floquet_status != RBS_FLOQ_OK ||
            !(fabs(s->floquet_max_abs - 1.0) < RBS_TRANSIENT_MU_TOL))
            continue;
        if (s->motion != RBS_MOTION_PERIODN && s->motion != RBS_MOTION_QUASI && s->motion != RBS_MOTION_CHAOTIC)
            continue;
        if (!rbs_analysis_spread_growing(s->poincare, s->n_poincare, RBS_NPC))
            continue;
        s->motion = RBS_MOTION_TRANSIENT;
        s->period = 0;
        k++;
    }
    return k;
}

/* ------------------------------------------------------------------------------------------------ */
/* the dominant journal line, periodic windows inside the whirl, threshold sensitivity               */

double rbs_analysis_dominant_line(const rbs_speed_result *s, int coord, double order_step, double *amp)
{
    if (amp)
        *amp = NAN;
    const double *sp = s ? (coord ? s->spectrum_y2 : s->spectrum_y1) : NULL;
    if (!sp || !(order_step > 0))
        return NAN;
    size_t best = s->n_spectrum;
    for (size_t k = 0; k < s->n_spectrum; k++)
        if ((double)k * order_step >= RBS_LINE_MIN_ORDER && isfinite(sp[k]) &&
            (best == s->n_spectrum || sp[k] > sp[best]))
            best = k;
    if (best == s->n_spectrum)
        return NAN;
    if (amp)
        *amp = sp[best];
    return (double)best * order_step;
}

double rbs_analysis_subsync_line(const rbs_speed_result *s, int coord, double order_step, double *amp)
{
    if (amp)
        *amp = NAN;
    if (!s || !(order_step > 0) || s->n_spectrum < 2)
        return NAN;
    const double *sp = coord ? s->spectrum_y2 : s->spectrum_y1;
    if (!sp)
        return NAN;
    size_t best = s->n_spectrum;
    for (size_t b = 1; b < s->n_spectrum; b++) {
        double o = order_step * (double)b;
        if (o >= RBS_FULLWHIRL_MAX_ORDER)
            break;
        if (o > RBS_FULLWHIRL_MIN_ORDER && isfinite(sp[b]) && (best == s->n_spectrum || sp[b] > sp[best]))
            best = b;
    }
    if (best == s->n_spectrum)
        return NAN;
    double a1 = s->comp1x[coord ? 1 : 0];
    if (!isfinite(a1)) {
        size_t b1 = (size_t)lround(1.0 / order_step);
        a1 = b1 < s->n_spectrum && isfinite(sp[b1]) ? sp[b1] : 0.0;
    }
    double a = sp[best];
    if (!(a >= RBS_FULLWHIRL_MIN_AMP && a >= RBS_FULLWHIRL_REL_1X * fabs(a1)))
        return NAN;
    if (amp)
        *amp = a;
    return order_step * (double)best;
}

double rbs_analysis_full_whirl(const rbs_speed_result *s, int coord, double order_step, double *amp)
{
    if (amp)
        *amp = NAN;
    const double *fs = s ? (coord ? s->fullspec_journal : s->fullspec_disk) : NULL;
    if (!fs || !(order_step > 0) || s->n_spectrum < 2 || s->n_fullspec != 2 * s->n_spectrum - 1)
        return NAN;
    const size_t mid = s->n_spectrum - 1;
    size_t best = s->n_fullspec;
    for (size_t j = 0; j < s->n_fullspec; j++) {
        const double o = fabs(((double)j - (double)mid) * order_step);
        if (o > RBS_FULLWHIRL_MIN_ORDER && o < RBS_FULLWHIRL_MAX_ORDER && isfinite(fs[j]) &&
            (best == s->n_fullspec || fs[j] > fs[best]))
            best = j;
    }
    if (best == s->n_fullspec)
        return NAN;
    const size_t b1 = mid + (size_t)lround(1.0 / order_step);
    const double a1 = b1 < s->n_fullspec && isfinite(fs[b1]) ? fs[b1] : 0.0;
    if (!(fs[best] >= RBS_FULLWHIRL_MIN_AMP && fs[best] >= RBS_FULLWHIRL_REL_1X * a1))
        return NAN;
    if (amp)
        *amp = fs[best];
    return ((double)best - (double)mid) * order_step;
}

double rbs_analysis_seal_wfr_mean(const rbs_method_result *m, double lo, double hi, unsigned *n)
{
    double sum = 0.0;
    unsigned k = 0;
    for (size_t i = 0; m && i < m->n_speeds; i++) {
        const rbs_speed_result *s = &m->speeds[i];
        if (s->speed >= lo && s->speed <= hi && isfinite(s->lin_seal[5])) {
            sum += s->lin_seal[5];
            k++;
        }
    }
    if (n)
        *n = k;
    return k ? sum / (double)k : NAN;
}

static int unstable_at(const rbs_method_result *m, size_t i)
{
    return m->modes && isfinite(m->modes[i].max_re) && m->modes[i].max_re > 0;
}

/* the zero of max_re between speeds i and j (one stable with finite max_re, one unstable); the midpoint when
 * the stable one has no finite value */
static double zero_between(const rbs_method_result *m, size_t i, size_t j)
{
    const double a = m->modes[i].max_re, b = m->modes[j].max_re, si = m->speeds[i].speed, sj = m->speeds[j].speed;
    if (!isfinite(a) || !isfinite(b) || a == b)
        return 0.5 * (si + sj);
    return si + (sj - si) * (0.0 - a) / (b - a);
}

size_t rbs_analysis_unstable_ranges(const rbs_method_result *m, double *lo, double *hi, size_t cap)
{
    size_t n = 0;
    if (!m || !m->modes)
        return 0;
    for (size_t i = 0; i < m->n_speeds;) {
        if (!unstable_at(m, i)) {
            i++;
            continue;
        }
        size_t j = i;
        while (j + 1 < m->n_speeds && unstable_at(m, j + 1))
            j++;
        if (n < cap) {
            lo[n] = i > 0 ? zero_between(m, i - 1, i) : m->speeds[i].speed;
            hi[n] = j + 1 < m->n_speeds ? zero_between(m, j, j + 1) : m->speeds[j].speed;
        }
        n++;
        i = j + 1;
    }
    return n;
}

/* the 8 coefficients of element at speed record s; 1 when all are finite */
static int coeffs_of(const rbs_speed_result *s, int element, double k[4], double c[4])
{
    if (element == 0) {
        const double K = s->lin_seal[0], kc = s->lin_seal[1], C = s->lin_seal[2], cc = s->lin_seal[3];
        k[0] = K, k[1] = kc, k[2] = -kc, k[3] = K;
        c[0] = C, c[1] = cc, c[2] = -cc, c[3] = C;
    } else {
        memcpy(k, element == 1 ? s->lin_brg2_k : s->lin_brg3_k, 4 * sizeof(double));
        memcpy(c, element == 1 ? s->lin_brg2_c : s->lin_brg3_c, 4 * sizeof(double));
    }
    for (int q = 0; q < 4; q++)
        if (!isfinite(k[q]) || !isfinite(c[q]))
            return 0;
    return isfinite(s->speed);
}

int rbs_analysis_coeffs_at(const rbs_method_result *m, double v, int element, double k[4], double c[4], double *lo,
                           double *hi)
{
    for (int q = 0; q < 4; q++)
        k[q] = c[q] = NAN;
    *lo = *hi = NAN;
    if (!m || element < 0 || element > 2 || !isfinite(v))
        return 0;
    const rbs_speed_result *a = NULL, *b = NULL; /* nearest with values at or below v, at or above v */
    double tk[4], tc[4];
    for (size_t i = 0; i < m->n_speeds; i++) {
        const rbs_speed_result *s = &m->speeds[i];
        if (!coeffs_of(s, element, tk, tc))
            continue;
        if (s->speed <= v && (!a || s->speed > a->speed))
            a = s;
        if (s->speed >= v && (!b || s->speed < b->speed))
            b = s;
    }
    if (!a && !b)
        return 0;
    if (!a)
        a = b;
    if (!b)
        b = a;
    double ka[4], ca[4], kb[4], cb[4];
    coeffs_of(a, element, ka, ca);
    coeffs_of(b, element, kb, cb);
    const double t = b->speed > a->speed ? (v - a->speed) / (b->speed - a->speed) : 0.0;
    for (int q = 0; q < 4; q++) {
        k[q] = ka[q] + t * (kb[q] - ka[q]);
        c[q] = ca[q] + t * (cb[q] - ca[q]);
    }
    *lo = a->speed;
    *hi = b->speed;
    return 1;
}

const rbs_speed_result *rbs_analysis_next_speed(const rbs_method_result *m, double last)
{
    const rbs_speed_result *s = NULL;
    for (size_t i = 0; m && i < m->n_speeds; i++)
        if (isfinite(m->speeds[i].speed) && m->speeds[i].speed > last && (!s || m->speeds[i].speed < s->speed))
            s = &m->speeds[i];
    return s;
}

void rbs_analysis_whirl_track(const rbs_method_result *m, int coord, double order_step, rbs_whirl_track *t)
{
    *t = (rbs_whirl_track){0, 0, 0, NAN, NAN, NAN, NAN, 0, 0, NAN, NAN, NAN, NAN};
    if (!m)
        return;
    for (const rbs_speed_result *s = rbs_analysis_next_speed(m, -INFINITY); s;
         s = rbs_analysis_next_speed(m, s->speed)) {
        if (!s->n_fullspec)
            continue;
        t->n_speeds++;
        const double o = rbs_analysis_full_whirl(s, coord, order_step, NULL);
        if (!isfinite(o))
            continue;
        const int dir = o > 0 ? 1 : -1;
        const double q = fabs(o);
        if (dir > 0) {
            t->n_forward++;
            t->fwd_min = isfinite(t->fwd_min) ? fmin(t->fwd_min, q) : q;
            t->fwd_max = isfinite(t->fwd_max) ? fmax(t->fwd_max, q) : q;
        } else {
            t->n_backward++;
            t->bwd_min = isfinite(t->bwd_min) ? fmin(t->bwd_min, q) : q;
            t->bwd_max = isfinite(t->bwd_max) ? fmax(t->bwd_max, q) : q;
        }
        if (!isfinite(t->first_speed)) {
            t->first_speed = s->speed;
            t->first_ratio = q;
            t->first_dir = dir;
        }
        t->last_speed = s->speed;
        t->last_ratio = q;
        t->last_dir = dir;
    }
}

unsigned rbs_analysis_distinct_points(const double *P, size_t n, size_t stride, double tol)
{
    unsigned d = 0;
    for (size_t i = 0; P && i < n; i++) {
        int seen = 0;
        for (size_t j = 0; j < i && !seen; j++) {
            double m = 0.0;
            for (int q = 0; q < 4; q++)
                m = fmax(m, fabs(P[i * stride + (size_t)q] - P[j * stride + (size_t)q]));
            seen = m < tol;
        }
        d += !seen;
    }
    return d;
}

/* 1: period-1 or period-n; 2: quasi-periodic or chaotic; 0: anything else (contact, diverged, stiff,
 * transient): a window must be bounded by settled irregular motion on both sides. */
static int window_class(const rbs_speed_result *s)
{
    if (s->outcome != RBS_OUTCOME_OK)
        return 0;
    if (s->motion == RBS_MOTION_PERIOD1 || s->motion == RBS_MOTION_PERIODN)
        return 1;
    return s->motion == RBS_MOTION_QUASI || s->motion == RBS_MOTION_CHAOTIC ? 2 : 0;
}

static double motion_spread(const rbs_speed_result *s)
{
    double sp = 0.0;
    for (int q = 0; q < 4; q++)
        sp = fmax(sp, rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, q));
    return sp;
}

size_t rbs_analysis_windows(const rbs_method_result *mr, double period_tol, double order_step, rbs_periodic_window *w,
                            size_t cap)
{
    const size_t n = mr ? mr->n_speeds : 0;
    const rbs_speed_result *S = n ? mr->speeds : NULL;
    size_t found = 0;
    for (size_t a = 1; a + 1 < n; a++) {
        if (window_class(&S[a]) != 1 || window_class(&S[a - 1]) != 2)
            continue;
        size_t b = a;
        while (b + 1 < n && window_class(&S[b + 1]) == 1)
            b++;
        if (b + 1 < n && window_class(&S[b + 1]) == 2) {
            if (found < cap) {
                rbs_periodic_window *x = &w[found];
                x->start = S[a].speed;
                x->stop = S[b].speed;
                x->n_speeds = (unsigned)(b - a + 1);
                x->period = RBS_PERIOD_MAX;
                x->period_max = 1;
                x->return_max = 0.0;
                for (size_t k = a; k <= b; k++) {
                    const int p = S[k].period > 0 ? S[k].period : 1;
                    x->period = p < x->period ? p : x->period;
                    x->period_max = p > x->period_max ? p : x->period_max;
                    x->return_max = fmax(x->return_max, return_distance(S[k].poincare, S[k].n_poincare, RBS_NPC, p));
                }
                x->below = S[a - 1].speed;
                x->above = S[b + 1].speed;
                x->spread_below = motion_spread(&S[a - 1]);
                x->spread_above = motion_spread(&S[b + 1]);
                x->distinct = rbs_analysis_distinct_points(S[a].poincare, S[a].n_poincare, RBS_NPC, period_tol);
                x->line_order = rbs_analysis_dominant_line(&S[a], 1, order_step, &x->line_amp);
            }
            found++;
        }
        a = b;
    }
    return found;
}

int rbs_analysis_threshold_case(const rbs_method_result *mr, double order_step, double factor, rbs_threshold_case *out)
{
    memset(out, 0, sizeof *out);
    out->threshold = factor * RBS_BIF_SPREAD;
    for (int e = 0; e < RBS_NEVENTS; e++)
        out->events[e] = NAN;
    out->coastdown_return = NAN;
    const size_t n = mr->n_speeds;
    rbs_method_result *T = malloc(sizeof *T);
    rbs_speed_result *S = malloc((n ? n : 1) * sizeof *S);
    if (!T || !S) {
        free(T);
        free(S);
        return RBS_ENOMEM;
    }
    *T = *mr; /* shallow: the copy shares the Poincaré points, spectra and modes, and writes only its own fields */
    if (n)
        memcpy(S, mr->speeds, n * sizeof *S);
    T->speeds = S;
    const double period_tol = factor * RBS_PERIOD_TOL;
    for (size_t i = 0; i < n; i++) {
        if (S[i].outcome != RBS_OUTCOME_OK || !S[i].poincare || !S[i].n_poincare)
            continue;
        double sp, dv;
        S[i].motion = motion_tol(S[i].poincare, S[i].n_poincare, RBS_NPC, out->threshold, period_tol,
                                 factor * RBS_PERIOD_REL, &S[i].period, &sp, &dv);
    }
    rbs_analysis_transient(T); /* the same transient rule as the sweep's classification */
    events_tol(T, out->threshold);
    for (int e = 0; e < RBS_NEVENTS; e++)
        out->events[e] = T->events[e].value;
    if (mr->coast && mr->n_coast) {
        const size_t k = coastdown_return_tol(mr->coast, mr->n_coast, out->threshold);
        out->coastdown_return = k < mr->n_coast ? mr->coast[k].speed : NAN;
    }
    const size_t nw = rbs_analysis_windows(T, period_tol, order_step, out->windows, RBS_MAX_WINDOWS);
    out->n_windows = nw < RBS_MAX_WINDOWS ? nw : RBS_MAX_WINDOWS;
    free(S);
    free(T);
    return RBS_OK;
}

int rbs_analysis_annotate(rbs_method_result *mr, double order_step)
{
    mr->annotated = 0;
    mr->whirl_line_order = mr->whirl_line_amp = NAN;
    mr->n_windows = 0;
    rbs_event *w = &mr->events[RBS_EV_OIL_WHIRL];
    for (size_t i = 0; isfinite(w->value) && i < mr->n_speeds; i++) {
        if (mr->speeds[i].speed != w->value)
            continue;
        mr->whirl_line_order = rbs_analysis_dominant_line(&mr->speeds[i], 1, order_step, &mr->whirl_line_amp);
        if (isfinite(mr->whirl_line_order)) {
            const size_t L = strlen(w->evidence);
            const int in_band = mr->whirl_line_order >= RBS_WHIRL_BAND_LO && mr->whirl_line_order <= RBS_WHIRL_BAND_HI;
            snprintf(w->evidence + L, sizeof w->evidence - L, "; strongest journal Y2 line %.3g c at %.3f×%s",
                     mr->whirl_line_amp, mr->whirl_line_order,
                     in_band ? "" : " (outside the 0.40–0.60× band the rule reads)");
        }
        break;
    }
    const size_t nw = rbs_analysis_windows(mr, RBS_PERIOD_TOL, order_step, mr->windows, RBS_MAX_WINDOWS);
    mr->n_windows = nw < RBS_MAX_WINDOWS ? nw : RBS_MAX_WINDOWS;
    static const double FACTOR[2] = {0.5, 2.0};
    for (int k = 0; k < 2; k++) {
        const int st = rbs_analysis_threshold_case(mr, order_step, FACTOR[k], &mr->sensitivity[k]);
        if (st != RBS_OK)
            return st;
    }
    mr->annotated = 1;
    return RBS_OK;
}
