/* test_criteria.c — design-review criteria (src/core/criteria.c) and the complex linear unbalance response
 * (the block at the end of src/core/stability.c, tested here because it feeds the Bode plot of the verdict).
 *
 * References, none of them the code under test:
 *  - the unbalance response of a single-degree-of-freedom rotor, A(r) = r²/√((1 − r²)² + (2ζr)²): peak at
 *    r = 1/√(1 − 2ζ²), A_max = 1/(2ζ√(1 − ζ²)); the half-power points solve A² = A_max²/2, with s = r²:
 *    (1 − h) s² + (2h − 4hζ²) s − h = 0, h = A_max²/2 (exact, not the 1/(2ζ) approximation of AF);
 *  - the API 684 separation-margin formulas evaluated by hand (values in the comments);
 *  - linear δ(Ω) curves whose crossings are known in closed form;
 *  - the classical short-bearing (Ocvirk, π film) stiffness and damping coefficients at eccentricity ε and
 *    load W (e.g. Friswell et al., Dynamics of Rotating Machines, §5.5), compared by their rotation
 *    invariants (trace, determinant, skew part), so the frame convention does not matter;
 *  - the rotor Jacobian of rotor.c (its disk and journal rows hold the same derivatives);
 *  - a time-domain integration of the rotor with the unbalance scaled down 100× (linear regime): Fourier
 *    coefficients of X1, Y1, X2 at Ω over whole revolutions of the settled response. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "testcriteria.h"
#include "testvariant.h"

#include "rbs/criteria.h"
#include "rbs/integrator.h"
#include "rbs/result.h"
#include "rbs/sim.h"
#include "rbs/rotor.h"
#include "rbs/stability.h"
#include "rbs/variant.h"

static double sdof(double w, double wn, double z)
{
    const double r = w / wn;
    return r * r / sqrt((1 - r * r) * (1 - r * r) + 4 * z * z * r * r);
}

typedef struct { double nc, amax, n1, n2, af; } sdof_exact;

static sdof_exact sdof_reference(double wn, double z)
{
    sdof_exact e;
    e.nc = wn / sqrt(1 - 2 * z * z);
    e.amax = 1.0 / (2 * z * sqrt(1 - z * z));
    const double h = e.amax * e.amax / 2, a = 1 - h, b = 2 * h - 4 * h * z * z, c = -h;
    const double d = sqrt(b * b - 4 * a * c);
    const double s1 = (-b + d) / (2 * a), s2 = (-b - d) / (2 * a);
    e.n1 = wn * sqrt(fmin(s1, s2));
    e.n2 = wn * sqrt(fmax(s1, s2));
    e.af = e.nc / (e.n2 - e.n1);
    return e;
}

static size_t grid(double a, double b, double step, double *x, size_t cap)
{
    size_t n = 0;
    for (double w = a; w <= b + 1e-9 && n < cap; w += step)
        x[n++] = w;
    return n;
}

/* 1. AF and half-power points of a single-degree-of-freedom response on a coarse and a fine grid. */
static void test_peak_sdof(void **st)
{
    (void)st;
    static double x[20000], y[20000];
    const double wn = 517.3, zs[2] = {0.0437, 0.118};
    for (int iz = 0; iz < 2; iz++) {
        const sdof_exact e = sdof_reference(wn, zs[iz]);
        /* sanity of the reference: 1/(2ζ) is only the small-damping limit of AF */
        if (zs[iz] < 0.05)
            assert_true(fabs(e.af - 1 / (2 * zs[iz])) / e.af < 0.05);
        assert_true(fabs(sdof(e.n1, wn, zs[iz]) - e.amax * M_SQRT1_2) < 1e-9 * e.amax);
        const double steps[2] = {10.0, 0.5}, tol[2] = {3e-3, 1e-5};
        for (int g = 0; g < 2; g++) {
            const size_t n = grid(90, 1500, steps[g], x, 20000);
            for (size_t i = 0; i < n; i++)
                y[i] = sdof(x[i], wn, zs[iz]);
            rbs_critical c[4];
            const size_t k = rbs_criteria_peaks(x, y, n, INFINITY, c, 4);
            assert_int_equal(k, 1);
            print_message("zeta %.4f step %4.1f: Nc %.4f (exact %.4f), N1 %.4f (%.4f), N2 %.4f (%.4f), AF %.5f (%.5f)\n",
                          zs[iz], steps[g], c[0].speed, e.nc, c[0].n1, e.n1, c[0].n2, e.n2, c[0].af, e.af);
            assert_int_equal(c[0].edge, 0);
            assert_int_equal(c[0].n1_flag, RBS_HP_FOUND);
            assert_int_equal(c[0].n2_flag, RBS_HP_FOUND);
            assert_int_equal(c[0].af_bound, 0);
            /* tolerances: relative to the half-power bandwidth for the speeds (what AF depends on) */
            const double bw = e.n2 - e.n1;
            if (fabs(c[0].speed - e.nc) > tol[g] * bw * 10 || fabs(c[0].n1 - e.n1) > tol[g] * bw * 10 ||
                fabs(c[0].n2 - e.n2) > tol[g] * bw * 10 || fabs(c[0].af - e.af) > tol[g] * 10 * e.af)
                fail_msg("zeta %g step %g: outside the tolerance", zs[iz], steps[g]);
            assert_true(fabs(c[0].amp - e.amax) < tol[g] * 10 * e.amax);
        }
    }
}

/* 2. Peaks at the edge of the sweep, half-power points outside it, a merged pair, and the speed limit. */
static void test_peak_bounds(void **st)
{
    (void)st;
    static double x[4000], y[4000];
    const double wn = 517.3, z = 0.0437;
    const sdof_exact e = sdof_reference(wn, z);
    /* the sweep ends below the peak: an edge peak, the critical is at or above the last speed */
    size_t n = grid(90, 500, 10, x, 4000);
    for (size_t i = 0; i < n; i++)
        y[i] = sdof(x[i], wn, z);
    rbs_critical c[4];
    assert_int_equal(rbs_criteria_peaks(x, y, n, INFINITY, c, 4), 1);
    assert_int_equal(c[0].edge, 1);
    assert_true(c[0].speed == 500.0 && isnan(c[0].af));
    assert_int_equal(c[0].n2_flag, RBS_HP_NONE);
    /* the sweep starts just below the peak: N1 lies below the sweep: flagged, AF an upper bound */
    n = grid(510, 900, 5, x, 4000);
    for (size_t i = 0; i < n; i++)
        y[i] = sdof(x[i], wn, z);
    assert_int_equal(rbs_criteria_peaks(x, y, n, INFINITY, c, 4), 1);
    assert_int_equal(c[0].edge, 0);
    assert_int_equal(c[0].n1_flag, RBS_HP_OUTSIDE);
    assert_true(c[0].n1 == 510.0 && e.n1 < 510.0);
    assert_int_equal(c[0].n2_flag, RBS_HP_FOUND);
    assert_true(c[0].af_bound == 1 && c[0].af > e.af);
    /* a missing value (NAN) inside the upper flank: N2 is a bound at the last speed before it */
    n = grid(90, 1500, 5, x, 4000);
    for (size_t i = 0; i < n; i++)
        y[i] = sdof(x[i], wn, z);
    for (size_t i = 0; i < n; i++)
        if (x[i] > 535 && x[i] < 560)
            y[i] = NAN;
    assert_int_equal(rbs_criteria_peaks(x, y, n, INFINITY, c, 4), 1);
    assert_int_equal(c[0].n2_flag, RBS_HP_OUTSIDE);
    assert_true(c[0].n2 == 535.0 && c[0].af_bound == 1 && c[0].af > e.af);
    /* two close modes whose curve does not fall to 0.707 between them: both peaks, the inner sides merged */
    for (size_t i = 0; i < n; i++)
        y[i] = sdof(x[i], 500, 0.04) + sdof(x[i], 570, 0.04);
    assert_int_equal(rbs_criteria_peaks(x, y, n, INFINITY, c, 4), 2);
    assert_true(c[0].speed < c[1].speed);
    assert_int_equal(c[0].n2_flag, RBS_HP_MERGED);
    assert_int_equal(c[1].n1_flag, RBS_HP_MERGED);
    assert_true(c[0].n2 == c[1].n1 && c[0].n2 > c[0].speed && c[0].n2 < c[1].speed); /* the valley */
    assert_true(c[0].af_bound && c[1].af_bound);
    /* the speed limit (1.25 × trip) drops the upper peak; a wiggle below 5 % is no peak */
    assert_int_equal(rbs_criteria_peaks(x, y, n, 540.0, c, 4), 1);
    for (size_t i = 0; i < n; i++)
        y[i] = sdof(x[i], wn, z) * (1.0 + 0.002 * sin(x[i] / 7.0));
    assert_int_equal(rbs_criteria_peaks(x, y, n, INFINITY, c, 4), 1);
    /* a flat or single-point curve has no peak */
    for (size_t i = 0; i < n; i++)
        y[i] = 0.2385;
    assert_int_equal(rbs_criteria_peaks(x, y, n, INFINITY, c, 4), 0);
    assert_int_equal(rbs_criteria_peaks(x, y, 1, INFINITY, c, 4), 0);
}

/* 3. API 684 separation margins by hand. 17(1 − 1/(AF − 1.5)):
 *   AF 2.4: < 2.5, critically damped: 0 / 0
 *   AF 2.5: 17(1 − 1/1) = 0        → below 0 %,         above 10 + 0 = 10 %
 *   AF 3:   17(1 − 1/1.5) = 5.667  → below 5.667 %,     above 15.667 %
 *   AF 5:   17(1 − 1/3.5) = 12.143 → below 12.143 %,    above 22.143 %
 *   AF 10:  17(1 − 1/8.5) = 15     → below 15 %,        above 25 %
 *   AF 100: 17(1 − 1/98.5) = 16.827 → below min(16, ·) = 16 %, above min(26, 26.827) = 26 % */
static void test_separation_margin(void **st)
{
    (void)st;
    rbs_criteria_settings s;
    rbs_criteria_default(&s);
    const double af[6] = {2.4, 2.5, 3, 5, 10, 100};
    const double below[6] = {0, 0, 17.0 / 3.0, 17.0 * 2.5 / 3.5, 15, 16};
    const double above[6] = {0, 10, 10 + 17.0 / 3.0, 10 + 17.0 * 2.5 / 3.5, 25, 26};
    for (int i = 0; i < 6; i++) {
        assert_double_equal(rbs_criteria_sm_required(af[i], 0, &s), below[i] / 100, 1e-12);
        assert_double_equal(rbs_criteria_sm_required(af[i], 1, &s), above[i] / 100, 1e-12);
    }
    assert_double_equal(rbs_criteria_sm_required(NAN, 0, &s), 0.16, 1e-15); /* unknown AF: the caps */
    assert_double_equal(rbs_criteria_sm_required(NAN, 1, &s), 0.26, 1e-15);
    s.sm_mode = RBS_SM_FIXED;
    s.sm_fixed = 0.15;
    assert_double_equal(rbs_criteria_sm_required(5, 0, &s), 0.15, 0);
    assert_double_equal(rbs_criteria_sm_required(100, 1, &s), 0.15, 0);
    assert_double_equal(rbs_criteria_sm_required(2.4, 1, &s), 0.0, 0);
    rbs_criteria_default(&s);

    /* margins of a critical at 400 rad/s with AF 5 (required below 12.143 %, above 22.143 %) */
    rbs_operating_range op = {1, 520, 471.24, 628.32, 659.73};
    rbs_critical c = {.speed = 400, .amp = 1, .af = 5};
    rbs_margin m;
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_int_equal(m.position, RBS_POS_BELOW);
    assert_double_equal(m.actual, (471.24 - 400) / 400, 1e-15); /* 17.81 % >= 12.14 % */
    assert_double_equal(m.required, 17.0 * 2.5 / 3.5 / 100, 1e-12);
    assert_true(m.pass && !m.critically_damped);
    op.min = 440; /* 10 % < 12.14 %: fails */
    op.rated = 500;
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_double_equal(m.actual, 0.1, 1e-15);
    assert_false(m.pass);
    c.af = 2.4; /* critically damped: passes at any margin */
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_true(m.pass && m.critically_damped && m.required == 0.0);
    /* above the range: (Nc − N_max)/N_max against 22.143 % */
    c.af = 5;
    c.speed = 780;
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_int_equal(m.position, RBS_POS_ABOVE);
    assert_double_equal(m.actual, (780 - 628.32) / 628.32, 1e-15); /* 24.14 % */
    assert_true(m.pass);
    c.speed = 760; /* 20.96 % */
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_false(m.pass);
    /* inside the range: fails unless critically damped */
    c.speed = 600;
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_int_equal(m.position, RBS_POS_INSIDE);
    assert_true(m.actual < 0 && !m.pass);
    c.af = 2.2;
    rbs_criteria_margin(&c, &op, &s, &m);
    assert_true(m.pass);
}

/* 4. Stability: two modes whose frequencies cross (sort order swaps), one of them losing stability. */
static void test_stability(void **st)
{
    (void)st;
    enum { N = 141 };
    double x[N], wd[N * RBS_CRITERIA_MAX_MODES], ld[N * RBS_CRITERIA_MAX_MODES];
    size_t nm[N];
    /* mode A: wd = 300 + 0.4 (Ω − 100) (crosses B's 497.3 at Ω = 593.25), δ_A = 0.53 − 0.0008 (Ω − 100): 0 at
     * Ω = 762.5, 0.1 at Ω = 637.5; mode B: wd = 497.3, δ = 0.31 − 0.0004(Ω − 100): 0.1 at 625, 0 at 875 */
    for (int i = 0; i < N; i++) {
        x[i] = 100 + 10.0 * i;
        const double wa = 300 + 0.4 * (x[i] - 100), da = 0.53 - 0.0008 * (x[i] - 100);
        const double wb = 497.3, db = 0.31 - 0.0004 * (x[i] - 100);
        nm[i] = 2;
        const int aflip = wa > wb; /* stored sorted by frequency, as rbs_stability_modes does */
        wd[i * RBS_CRITERIA_MAX_MODES + aflip] = wa;
        ld[i * RBS_CRITERIA_MAX_MODES + aflip] = da;
        wd[i * RBS_CRITERIA_MAX_MODES + !aflip] = wb;
        ld[i * RBS_CRITERIA_MAX_MODES + !aflip] = db;
    }
    rbs_criteria_settings s;
    rbs_criteria_default(&s);
    rbs_operating_range op = {1, 500, 450, 580, 603.7};
    rbs_stability_check c;
    rbs_criteria_stability(x, nm, wd, ld, RBS_CRITERIA_MAX_MODES, N, &op, &s, &c);
    assert_int_equal(c.n_crossings, 2);
    assert_double_equal(c.crossings[0].speed, 762.5, 1e-9);
    assert_double_equal(c.crossings[0].frequency, 300 + 0.4 * 662.5, 1e-9);
    assert_int_equal(c.crossings[0].direction, 1);
    assert_double_equal(c.crossings[1].speed, 875, 1e-9);
    assert_double_equal(c.crossings[1].frequency, 497.3, 1e-9);
    /* smallest δ over [450, 603.7]: mode B at trip, 0.31 − 0.0004·503.7 = 0.10852 (A: 0.12704), interpolated */
    assert_double_equal(c.min_log_decrement, 0.31 - 0.0004 * 503.7, 1e-12);
    assert_double_equal(c.at_speed, 603.7, 0);
    assert_double_equal(c.criterion_speed, 625, 1e-9); /* B reaches 0.1 first */
    assert_true(c.pass);
    op.trip = 650; /* above the criterion speed: fails */
    rbs_criteria_stability(x, nm, wd, ld, RBS_CRITERIA_MAX_MODES, N, &op, &s, &c);
    assert_false(c.pass);
    assert_double_equal(c.min_log_decrement, 0.09, 1e-12); /* both 0.09 at 650 */
    /* a mode that restabilises, and a mode unstable from the first speed */
    for (int i = 0; i < N; i++) {
        ld[i * RBS_CRITERIA_MAX_MODES + 0] = -0.05 + 0.0001 * (x[i] - 100); /* 0 at 600 */
        ld[i * RBS_CRITERIA_MAX_MODES + 1] = 0.2;
        wd[i * RBS_CRITERIA_MAX_MODES + 0] = 310;
        wd[i * RBS_CRITERIA_MAX_MODES + 1] = 620;
    }
    rbs_criteria_stability(x, nm, wd, ld, RBS_CRITERIA_MAX_MODES, N, &op, &s, &c);
    assert_int_equal(c.n_crossings, 1);
    assert_int_equal(c.crossings[0].direction, -1);
    assert_double_equal(c.crossings[0].speed, 600, 1e-9);
    assert_double_equal(c.criterion_speed, 100, 0); /* already below 0.1 at the first speed */
}

/* Issue 22: where the log-decrement criterion is judged (stability_speeds), δ at the maximum continuous
 * speed and at trip. One mode δ = 0.4 − 0.0005 (Ω − 100): 0.1 at 700. Range [450, 720] with max 650: over
 * the range (and at trip, 0.09) it fails, at max speed (0.125) it passes. */
static void test_stability_rule(void **st)
{
    (void)st;
    enum { N = 141 };
    double x[N], wd[N * RBS_CRITERIA_MAX_MODES], ld[N * RBS_CRITERIA_MAX_MODES];
    size_t nm[N];
    for (int i = 0; i < N; i++) {
        x[i] = 100 + 10.0 * i;
        nm[i] = 1;
        wd[i * RBS_CRITERIA_MAX_MODES] = 301.7;
        ld[i * RBS_CRITERIA_MAX_MODES] = 0.4 - 0.0005 * (x[i] - 100);
    }
    rbs_criteria_settings s;
    rbs_criteria_default(&s);
    assert_int_equal(s.stability_speeds, RBS_STAB_RANGE);
    const rbs_operating_range op = {1, 600, 450, 653.7, 720};
    rbs_stability_check c;
    const int want[3] = {0, 1, 0};
    for (int rule = RBS_STAB_RANGE; rule <= RBS_STAB_TRIP; rule++) {
        s.stability_speeds = rule;
        rbs_criteria_stability(x, nm, wd, ld, RBS_CRITERIA_MAX_MODES, N, &op, &s, &c);
        assert_int_equal(c.rule, rule);
        assert_double_equal(c.ld_mcs, 0.4 - 0.0005 * 553.7, 1e-12);
        assert_double_equal(c.ld_trip, 0.4 - 0.0005 * 620, 1e-12);
        assert_double_equal(c.min_log_decrement, c.ld_trip, 1e-12); /* the range minimum is at trip */
        assert_int_equal(c.pass, want[rule]);
    }
    assert_string_equal(rbs_criteria_stab_rule_name(RBS_STAB_MCS), "mcs");
    assert_int_equal(rbs_criteria_stab_rule_parse("trip"), RBS_STAB_TRIP);
    assert_int_equal(rbs_criteria_stab_rule_parse("max"), -1);
}

/* Issue 22: the orbit's decrement per whirl cycle −ln|μ| / (arg μ / 2π). */
static void test_orbit_decrement(void **st)
{
    (void)st;
    double ratio;
    /* real negative: arg/2π = ½ */
    assert_double_equal(rbs_criteria_orbit_decrement(-0.9677967783, 0.0, &ratio), -2.0 * log(0.9677967783), 1e-14);
    assert_double_equal(ratio, 0.5, 0.0);
    /* complex: 0.9 e^{i 2π 0.3} */
    const double a = 0.9, th = 2.0 * M_PI * 0.3;
    assert_double_equal(rbs_criteria_orbit_decrement(a * cos(th), -a * sin(th), &ratio), -log(0.9) / 0.3, 1e-12);
    assert_double_equal(ratio, 0.3, 1e-14);
    /* a slowly decaying whirl of a linear mode: μ = e^{(σ + iω)T} gives the mode's own log decrement
     * −2π σ / ω when ωT < π */
    const double sg = -3.17, om = 241.3, T = 2.0 * M_PI / 628.3;
    const double d = rbs_criteria_orbit_decrement(exp(sg * T) * cos(om * T), exp(sg * T) * sin(om * T), NULL);
    assert_double_equal(d, -2.0 * M_PI * sg / om, 1e-12);
    /* real positive: no whirl */
    assert_true(isnan(rbs_criteria_orbit_decrement(0.97, 0.0, NULL)));
}

/* 5. Nonlinear margins and the amplitude criterion. */
static void test_nonlinear_amplitude(void **st)
{
    (void)st;
    rbs_criteria_settings s;
    rbs_criteria_default(&s);
    rbs_operating_range op = {1, 6000 * M_PI / 30, 4500 * M_PI / 30, 6000 * M_PI / 30, 6300 * M_PI / 30};
    rbs_nonlinear_check n;
    rbs_criteria_nonlinear(700, NAN, 1500, &op, &s, &n);
    assert_double_equal(n.bifurcation_margin, (700 - op.trip) / op.trip, 1e-15); /* 6.1 % */
    assert_true(!n.bifurcation_bound && n.oil_whirl_bound);
    assert_double_equal(n.oil_whirl_margin, (1500 - op.trip) / op.trip, 1e-15);
    assert_true(n.pass);
    s.nonlinear_margin = 0.0625;
    rbs_criteria_nonlinear(700, NAN, 1500, &op, &s, &n);
    assert_false(n.pass);
    s.nonlinear_margin = 0;
    rbs_criteria_nonlinear(650, 900, 1500, &op, &s, &n); /* below trip */
    assert_true(n.bifurcation_margin < 0 && !n.pass);
    /* amplitude: a = 0.1 + 0.0005 (Ω − 400) at the seal, 0.05 + 0.001 (Ω − 400) at the bearings */
    enum { N = 120 };
    double x[N], a1[N], a2[N];
    for (int i = 0; i < N; i++) {
        x[i] = 100 + 10.0 * i;
        a1[i] = 0.1 + 0.0005 * (x[i] - 400);
        a2[i] = 0.05 + 0.001 * (x[i] - 400);
    }
    rbs_amplitude_check a;
    rbs_criteria_amplitude(x, a1, a2, N, 0.4e-3, 0.8e-4, &op, &s, &a);
    const double sr = 0.1 + 0.0005 * (op.trip - 400), br = 0.05 + 0.001 * (op.trip - 400);
    assert_double_equal(a.seal_ratio, sr, 1e-12); /* 0.2299: largest at trip (interpolated) */
    assert_double_equal(a.bearing_ratio, br, 1e-12);
    assert_double_equal(a.seal_at, op.trip, 0);
    /* p-p [µm] = 2 · a · C */
    assert_double_equal(a.seal_um, 2 * sr * 0.4e-3 * 1e6, 1e-9);
    assert_double_equal(a.bearing_um, 2 * br * 0.8e-4 * 1e6, 1e-9);
    assert_true(a.pass && a.n_missing == 0); /* 0.2299 and 0.3097 <= 0.35 */
    s.max_amplitude_ratio = 0.3;
    rbs_criteria_amplitude(x, a1, a2, N, 0.4e-3, 0.8e-4, &op, &s, &a);
    assert_false(a.pass);
    s.max_amplitude_ratio = 0.35;
    a1[40] = NAN; /* 500 rad/s, inside [471, 660]: a speed without a result */
    rbs_criteria_amplitude(x, a1, a2, N, 0.4e-3, 0.8e-4, &op, &s, &a);
    assert_int_equal(a.n_missing, 1);
    assert_false(a.pass);
}

/* 6. The verdict flips when the operating range is moved onto the critical speed or above the stability
 * limit; the comparison flags methods that differ. */
static void test_verdict(void **st)
{
    (void)st;
    enum { N = 142 };
    static double x[N], amp[N], wd[N * RBS_CRITERIA_MAX_MODES], ld[N * RBS_CRITERIA_MAX_MODES], sh[N], bh[N];
    static size_t nm[N];
    const double wn = 520, z = 0.05;
    for (int i = 0; i < N; i++) {
        x[i] = 90 + 10.0 * i;
        amp[i] = 0.02 * sdof(x[i], wn, z);
        nm[i] = 1;
        wd[i * RBS_CRITERIA_MAX_MODES] = wn * sqrt(1 - z * z);
        ld[i * RBS_CRITERIA_MAX_MODES] = 0.314 * (1000 - x[i]) / 910; /* 0.1 at 710.2, 0 at 1000 */
        sh[i] = amp[i];
        bh[i] = 0.5 * amp[i];
    }
    rbs_criteria_input in;
    const test_curves cv = {.n = N, .sp = x, .lin_amp = amp, .wd = wd, .ld = ld, .nl_amp1x = amp, .seal_half = sh,
                            .bearing_half = bh, .n_modes = nm};
    test_criteria_input(&in, &cv, 90, 1500);
    /* range well above the critical (AF ≈ 10: 15 % required; (600 − 520)/520 = 15.4 %) and below the δ limit */
    in.op = (rbs_operating_range){1, 640, 600, 660, 690};
    rbs_criteria_result ok, bad;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_criteria_evaluate(&in, &ok, &err), RBS_OK);
    assert_int_equal(ok.n_criticals, 2); /* the linear and the nonlinear curve */
    assert_true(ok.source[0] == RBS_SOURCE_LINEAR && ok.source[1] == RBS_SOURCE_NONLINEAR);
    assert_true(fabs(ok.criticals[0].speed - wn / sqrt(1 - 2 * z * z)) < 1.0);
    if (!ok.pass)
        fail_msg("expected pass; failed %zu criteria (sep %d stab %d nl %d seal %d brg %d), SM %.4f/%.4f", ok.n_failed,
                 ok.failed[0], ok.failed[1], ok.failed[2], ok.failed[3], ok.failed[4], ok.margins[0].actual,
                 ok.margins[0].required);
    /* moved onto the critical speed: separation fails (and the 1× amplitude there is large) */
    in.op = (rbs_operating_range){1, 520, 480, 560, 580};
    assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
    assert_false(bad.pass);
    assert_true(bad.failed[RBS_CRIT_SEPARATION] && bad.margins[0].position == RBS_POS_INSIDE);
    assert_int_equal(rbs_criteria_compare(&ok, &bad), 1);
    /* moved above the stability limit (δ < 0.1 from 710 rad/s): only stability fails */
    in.op = (rbs_operating_range){1, 800, 760, 820, 850};
    assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
    assert_false(bad.pass);
    assert_true(bad.failed[RBS_CRIT_STABILITY] && !bad.failed[RBS_CRIT_SEPARATION] && bad.n_failed == 1);
    assert_double_equal(bad.stability.criterion_speed, 1000 - 0.1 * 910 / 0.314, 1e-9);
    rbs_criteria_result bad2;
    in.op = (rbs_operating_range){1, 520, 480, 560, 580};
    assert_int_equal(rbs_criteria_evaluate(&in, &bad2, &err), RBS_OK);
    assert_int_equal(rbs_criteria_compare(&bad, &bad2), 2); /* both fail, on different criteria */
    assert_int_equal(rbs_criteria_compare(&bad2, &bad2), 0);
    assert_string_equal(rbs_criteria_name(RBS_CRIT_STABILITY), "stability");
    /* a missing curve is not judged and cannot pass; no operating range gives no verdict */
    in.op = (rbs_operating_range){1, 640, 600, 660, 690};
    in.nl_seal_half = NULL;
    assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
    assert_true(!bad.pass && !bad.evaluated[RBS_CRIT_SEAL_AMPLITUDE] && bad.failed[RBS_CRIT_SEAL_AMPLITUDE]);
    in.op.given = 0;
    assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
    assert_true(!bad.given && !bad.pass && bad.n_criticals == 2);
    /* issue 22: the orbit criterion from the Floquet multipliers (one conjugate pair per speed): without
     * them it is not evaluated and does not fail; 0.95 e^{±i 2π 0.45} passes (0.114); a real −0.97 at one
     * speed inside the range fails (0.0609), named a 1:2 near-resonance with the linear mode there */
    {
        static double mre[N * 12], mim[N * 12];
        for (int i = 0; i < N * 12; i++)
            mre[i] = mim[i] = 0.0;
        for (int i = 0; i < N; i++) {
            mre[12 * i] = mre[12 * i + 1] = 0.95 * cos(2 * M_PI * 0.45);
            mim[12 * i] = 0.95 * sin(2 * M_PI * 0.45);
            mim[12 * i + 1] = -mim[12 * i];
        }
        in.nl_seal_half = sh;
        in.op = (rbs_operating_range){1, 640, 600, 660, 690};
        assert_int_equal(rbs_criteria_evaluate(&in, &ok, &err), RBS_OK);
        assert_true(!ok.evaluated[RBS_CRIT_ORBIT] && !ok.failed[RBS_CRIT_ORBIT] && ok.pass);
        in.orbit_mu_re = mre;
        in.orbit_mu_im = mim;
        assert_int_equal(rbs_criteria_evaluate(&in, &ok, &err), RBS_OK);
        assert_true(ok.evaluated[RBS_CRIT_ORBIT] && ok.pass);
        assert_double_equal(ok.orbit.min_decrement, -log(0.95) / 0.45, 1e-9);
        assert_int_equal(ok.orbit.n_speeds, 10); /* 600, 610, .., 690 */
        const int k = (650 - 90) / 10;
        mre[12 * k] = -0.97, mim[12 * k] = 0.0;
        mre[12 * k + 1] = 0.2, mim[12 * k + 1] = 0.0;
        assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
        assert_true(bad.failed[RBS_CRIT_ORBIT] && !bad.pass && bad.n_failed == 1);
        assert_double_equal(bad.orbit.min_decrement, -2.0 * log(0.97), 1e-12);
        assert_double_equal(bad.orbit.at_speed, 650.0, 0.0);
        assert_int_equal(bad.orbit.resonance, RBS_RES_1_2);
        assert_int_equal(bad.orbit.mode, 1);
        assert_string_equal(rbs_criteria_name(RBS_CRIT_ORBIT), "orbit_decrement");
        /* a fixed-speed machine between two grid speeds (655 rad/s): judged from the two around it,
         * interpolated (no grid speed inside is not "no data") */
        in.op = (rbs_operating_range){1, 655, 655, 655, 655};
        assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
        assert_true(bad.evaluated[RBS_CRIT_ORBIT] && bad.orbit.n_speeds == 0 && bad.orbit.n_missing == 0);
        assert_double_equal(bad.orbit.min_decrement, 0.5 * (-2.0 * log(0.97) + -log(0.95) / 0.45), 1e-9);
        assert_double_equal(bad.orbit.at_speed, 655.0, 0.0);
        in.op = (rbs_operating_range){1, 640, 600, 660, 690};
        /* a speed without an orbit inside the range fails too */
        mre[12 * k] = NAN;
        assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_OK);
        assert_true(bad.failed[RBS_CRIT_ORBIT] && bad.orbit.n_missing == 1);
        in.orbit_mu_re = in.orbit_mu_im = NULL;
    }
    /* an operating range out of order is refused */
    in.op = (rbs_operating_range){1, 700, 600, 660, 690};
    assert_int_equal(rbs_criteria_evaluate(&in, &bad, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "min <= rated <= max <= trip"));
}

/* ---- coefficients and the complex unbalance response on the shipped pump ---- */

/* Ocvirk short-bearing coefficients (load W, eccentricity e, clearance c, speed W0) in the load frame. */
static void ocvirk(double Wl, double e, double c, double w, double K[4], double C[4])
{
    const double pi2 = M_PI * M_PI, e2 = e * e, s = sqrt(1 - e2);
    const double h0 = 1.0 / pow(pi2 * (1 - e2) + 16 * e2, 1.5);
    const double a = Wl / c, b = Wl / (c * w);
    K[0] = a * h0 * 4 * (pi2 * (2 - e2) + 16 * e2);
    K[1] = a * h0 * M_PI * (pi2 * (1 - e2) * (1 - e2) - 16 * e2 * e2) / (e * s);
    K[2] = -a * h0 * M_PI * (pi2 * (1 - e2) * (1 + 2 * e2) + 32 * e2 * (1 + e2)) / (e * s);
    K[3] = a * h0 * 4 * (pi2 * (1 + 2 * e2) + 32 * e2 * (1 + e2) / (1 - e2));
    C[0] = b * h0 * 2 * M_PI * s * (pi2 * (1 + 2 * e2) - 16 * e2) / e;
    C[1] = C[2] = -b * h0 * 8 * (pi2 * (1 + 2 * e2) - 16 * e2);
    C[3] = b * h0 * 2 * M_PI * (pi2 * (1 - e2) * (1 - e2) + 48 * e2) / (e * s);
}

/* 7. Bearing coefficients by finite differences against the closed form, by rotation invariants. */
static void test_bearing_coeffs(void **st)
{
    (void)st;
    rbs_bearing_params b = {.radius = 0.025, .length = 0.020, .clearance = 0.8e-4, .viscosity = 0.018};
    const double w = 617.3, eps[3] = {0.2385, 0.4137, 0.7129};
    for (int i = 0; i < 3; i++) {
        /* a position at that eccentricity, at an arbitrary angle; its film force is the load it carries */
        const double ang = -1.1 + 0.37 * i, X = eps[i] * b.clearance * cos(ang), Y = eps[i] * b.clearance * sin(ang);
        double K[4], C[4], Kr[4], Cr[4], Fx, Fy;
        assert_int_equal(rbs_criteria_bearing_coeffs(&b, w, X, Y, K, C), RBS_OK);
        assert_int_equal(rbs_bearing_force(&b, w, X, Y, 0, 0, &Fx, &Fy), 0);
        ocvirk(hypot(Fx, Fy), eps[i], b.clearance, w, Kr, Cr);
        const double inv[6] = {K[0] + K[3], K[0] * K[3] - K[1] * K[2], K[1] - K[2], C[0] + C[3], C[0] * C[3] - C[1] * C[2],
                               C[1] - C[2]};
        const double ref[6] = {Kr[0] + Kr[3], Kr[0] * Kr[3] - Kr[1] * Kr[2], Kr[1] - Kr[2], Cr[0] + Cr[3],
                               Cr[0] * Cr[3] - Cr[1] * Cr[2], Cr[1] - Cr[2]};
        print_message("eps %.4f: tr K %.6e (closed form %.6e), det K %.6e (%.6e), skew K %.6e (%.6e)\n", eps[i], inv[0],
                      ref[0], inv[1], ref[1], inv[2], ref[2]);
        for (int k = 0; k < 6; k++) {
            const double scale = k == 1 ? fabs(ref[0]) * fabs(ref[0]) : (k == 4 ? ref[3] * ref[3] : (k < 3 ? fabs(ref[0]) : fabs(ref[3])));
            if (!(fabs(fabs(inv[k]) - fabs(ref[k])) <= 1e-6 * scale))
                fail_msg("eps %g invariant %d: %.9e vs closed form %.9e", eps[i], k, inv[k], ref[k]);
        }
    }
    /* outside the film: refused */
    double K[4], C[4];
    assert_int_equal(rbs_criteria_bearing_coeffs(&b, w, 0.9999999 * b.clearance, 0, K, C), RBS_EINVAL);
}

/* 8. Seal and bearing coefficients at the equilibrium against the rotor's own Jacobian rows; Muszynska's
 * coefficients against their definitions; the whirl-frequency ratio equals τ. */
static void test_linear_coeffs(void **st)
{
    (void)st;
    rbs_variant *v = test_load_variant("pump-default.ini");
    assert_non_null(v);
    const rbs_rotor_params *p = &v->model.rotor;
    rbs_error err;
    for (int meth = 0; meth < RBS_NMETHODS; meth++) {
        rbs_rotor *r = NULL;
        assert_int_equal(rbs_rotor_new(&r, &v->model, meth, &err), RBS_OK);
        const double speeds[3] = {213.7, 517.3, 903.1};
        for (int si = 0; si < 3; si++) {
            assert_int_equal(rbs_rotor_set_speed(r, speeds[si], 1, &err), RBS_OK);
            rbs_linear_coeffs lc;
            if (rbs_criteria_linear_coeffs(r, &lc, &err) != RBS_OK)
                fail_msg("%s", err.msg);
            double y[RBS_NSTATE], J[RBS_NSTATE * RBS_NSTATE];
            assert_int_equal(rbs_rotor_equilibrium(r, y, NULL, &err), RBS_OK);
            assert_int_equal(rbs_rotor_jacobian(r, y, J, &err), RBS_OK);
            rbs_seal_coeffs c;
            rbs_rotor_seal_at(r, lc.seal_ecc, &c);
            const double W = speeds[si], m1 = p->m1 + c.Mf;
            assert_double_equal(lc.seal_K, c.K - c.Mf * c.tau * c.tau * W * W, 1e-9 * fabs(c.K));
            assert_double_equal(lc.seal_k, c.D * c.tau * W, 1e-12 * lc.seal_k);
            assert_double_equal(lc.seal_wfr, c.tau, 1e-14);
            assert_double_equal(lc.seal_M, c.Mf, 0);
            /* J row ẍ1: (−(Kxx_seal + k1 + k2) X1 ...)/m1, −(d1 + Cxx_seal)/m1 on Ẋ1 */
            const double Kxx = -J[6 * RBS_NSTATE + 0] * m1 - p->k1 - p->k2, Kyx = -J[7 * RBS_NSTATE + 0] * m1;
            const double Cxx = -J[6 * RBS_NSTATE + 6] * m1 - p->d1, Cxy = -J[6 * RBS_NSTATE + 7] * m1;
            assert_double_equal(lc.seal_Kxy[0], Kxx, 1e-5 * (p->k1 + p->k2));
            assert_double_equal(lc.seal_Kxy[2], Kyx, 1e-5 * (p->k1 + p->k2));
            assert_double_equal(lc.seal_Cxy[0], Cxx, 1e-6 * lc.seal_C);
            assert_double_equal(lc.seal_Cxy[1], Cxy, 1e-6 * lc.seal_C + 1e-9);
            print_message("%-11s %6.1f rad/s: seal eps %.4f K %.5g k %.5g C %.5g c %.5g M %.4g wfr %.4f; FD Kxx %.5g Kxy %.5g\n",
                          rbs_method_name(meth), W, lc.seal_ecc, lc.seal_K, lc.seal_k, lc.seal_C, lc.seal_c, lc.seal_M,
                          lc.seal_wfr, lc.seal_Kxy[0], lc.seal_Kxy[1]);
            /* damping is linear in the velocity: the differenced matrix is Muszynska's exactly */
            assert_double_equal(lc.seal_Cxy[0], lc.seal_C, 1e-6 * lc.seal_C);
            assert_double_equal(lc.seal_Cxy[1], lc.seal_c, 1e-6 * lc.seal_C);
            assert_double_equal(lc.seal_Cxy[2], -lc.seal_c, 1e-6 * lc.seal_C);
            /* journal 2: row ẍ2 = (−k1 (X2 − X1) + F)/m2 */
            for (int b = 0; b < 2; b++) {
                const int row = 8 + 2 * b, col = 2 + 2 * b;
                const double mj = b ? p->m3 : p->m2, kj = b ? p->k2 : p->k1, dj = b ? p->d3 : p->d2;
                const double Kb = -J[row * RBS_NSTATE + col] * mj - kj, Cb = -J[row * RBS_NSTATE + col + 6] * mj - dj;
                assert_double_equal(lc.brg_K[b][0], Kb, 1e-5 * fabs(Kb) + 1e-3 * kj * 1e-3);
                assert_double_equal(lc.brg_C[b][0], Cb, 1e-5 * fabs(Cb));
                assert_true(lc.brg_ecc[b] > 0 && lc.brg_ecc[b] < 1 && lc.brg_load[b] > 0);
            }
        }
        rbs_rotor_free(r);
    }
    test_free_variant(v);
}

/* 9. The complex unbalance response: |Y1|/C as rbs_modes.unbalance_y1, and amplitude and phase of X1, Y1, X2
 * against the Fourier coefficients of a time-domain run in the linear regime (unbalance / 100). */
static void test_unbalance_phase(void **st)
{
    (void)st;
    rbs_variant *v = test_load_variant("pump-default.ini");
    assert_non_null(v);
    rbs_model m = v->model;
    m.rotor.e1 = v->model.rotor.e1 / 100.0;
    rbs_error err;
    rbs_integrator *it = NULL;
    assert_int_equal(rbs_integrator_new(&it, RBS_NSTATE, &err), RBS_OK);
    for (int meth = 0; meth < RBS_NMETHODS; meth++) {
        rbs_rotor *r = NULL;
        assert_int_equal(rbs_rotor_new(&r, &m, meth, &err), RBS_OK);
        const double speeds[3] = {231.7, 441.3, 611.9};
        for (int si = 0; si < 3; si++) {
            const double W = speeds[si], T = 2 * M_PI / W;
            assert_int_equal(rbs_rotor_set_speed(r, W, 1, &err), RBS_OK);
            double zr[6], zi[6], eq[RBS_NSTATE];
            assert_int_equal(rbs_stability_unbalance_response(r, zr, zi, eq, &err), RBS_OK);
            rbs_modes md;
            assert_int_equal(rbs_stability_modes(r, &md, NULL, &err), RBS_OK);
            assert_double_equal(hypot(zr[1], zi[1]) / m.seal.clearance, md.unbalance_y1, 1e-12 * md.unbalance_y1);
            /* time domain: start at the equilibrium, settle, then Fourier coefficients over 20 revolutions */
            double atol[RBS_NSTATE];
            for (int q = 0; q < RBS_NSTATE; q++)
                atol[q] = 1e-10 * (q < 2 || (q >= 6 && q < 8) ? m.seal.clearance : m.bearing.clearance) * (q >= 6 ? W : 1);
            rbs_ode_opts o = {.rtol = 1e-10, .atol = atol, .h_init = T / 1000, .h_max = T / 20};
            assert_int_equal(rbs_integrator_reset(it, rbs_rotor_rhs, r, &o, 0.0, eq, &err), RBS_OK);
            const double t0 = 160 * T, t1 = 180 * T;
            const int ns = 20 * 256;
            double complex F[3] = {0, 0, 0};
            int k = 0;
            while (k < ns) {
                assert_int_equal(rbs_integrator_step(it, t1, &err), RBS_OK);
                for (; k < ns; k++) {
                    const double t = t0 + (t1 - t0) * k / ns;
                    if (t > rbs_integrator_t(it))
                        break;
                    if (t < rbs_integrator_t_prev(it))
                        continue;
                    double q[3];
                    rbs_integrator_dense(it, t, 0, 3, q);
                    for (int j = 0; j < 3; j++)
                        F[j] += (q[j] - eq[j]) * cexp(-I * W * t);
                }
            }
            for (int j = 0; j < 3; j++) {
                F[j] *= 2.0 / ns;
                const double complex Z = zr[j] + I * zi[j];
                const double rel = cabs(F[j] - Z) / cabs(Z);
                print_message("%-11s %5.1f rad/s q%d: linear |Z| %.6e phase %.5f, simulated %.6e %.5f (rel %.1e)\n",
                              rbs_method_name(meth), W, j, cabs(Z), carg(Z), cabs(F[j]), carg(F[j]), rel);
                if (rel > 1e-3)
                    fail_msg("complex response q%d at %g rad/s: %g%+gi vs simulated %g%+gi", j, W, creal(Z), cimag(Z),
                             creal(F[j]), cimag(F[j]));
            }
        }
        rbs_rotor_free(r);
    }
    rbs_integrator_free(it);
    test_free_variant(v);
}

/* rbs_criteria_results on a results object: the curves it takes from the data model. A 1-DOF resonance at
 * 353.3 rad/s in the nonlinear 1x component and (10 % higher) in the linear response; a quasi-periodic speed
 * with a huge 1x value that must be ignored; a contact speed inside the operating range (its amplitude is
 * missing: the amplitude criteria fail for that method only); the bifurcation event gives the margin. */
static void test_results_judge(void **st)
{
    (void)st;
    rbs_results *r = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    enum { N = 41 };
    r->start = 100;
    r->stop = 900;
    r->step = 20;
    r->operating = (rbs_operating_range){.given = 1, .rated = 560.5, .min = 520.25, .max = 600.75, .trip = 640.5};
    const double wn = 353.3, z = 0.071;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        assert_int_equal(rbs_results_alloc_method(r, m, N, &err), RBS_OK);
        rbs_method_result *M = &r->methods[m];
        M->events[RBS_EV_BIFURCATION].value = 731.4;
        M->events[RBS_EV_OIL_WHIRL].value = NAN;
        for (int i = 0; i < N; i++) {
            rbs_speed_result *s = &M->speeds[i];
            s->speed = 100.0 + 20.0 * i;
            const double q = s->speed / wn;
            const double a = 0.0213 * q * q / sqrt((1 - q * q) * (1 - q * q) + (2 * z * q) * (2 * z * q));
            s->outcome = RBS_OUTCOME_OK;
            s->motion = s->speed < 731.4 ? RBS_MOTION_PERIOD1 : RBS_MOTION_QUASI;
            s->comp1x[0] = s->motion == RBS_MOTION_PERIOD1 ? a : 10.0; /* 10: ignored (not period-1) */
            s->lin_amp[1] = 1.1 * a;
            s->amplitude[0] = 0.9 * a;
            s->amplitude[1] = a;
            s->amplitude[2] = s->amplitude[3] = 0.37 * a;
            M->modes[i].n = 1;
            M->modes[i].wd[0] = 297.1;
            M->modes[i].logdec[0] = 0.4125 - 0.0005 * s->speed;
        }
        if (m == RBS_METHOD_TRAD)
            M->speeds[23].outcome = RBS_OUTCOME_CONTACT; /* 560 rad/s, inside [min, trip] */
    }
    rbs_model mdl;
    rbs_model_default(&mdl);
    assert_int_equal(rbs_criteria_results(&mdl, r, &err), RBS_OK);
    assert_string_equal(r->verdict_reason, "");
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_criteria_result *c = &r->methods[m].criteria;
        assert_int_equal(c->given, 1);
        assert_int_equal(c->n_criticals, 2);
        assert_int_equal(c->source[0], RBS_SOURCE_LINEAR);
        assert_int_equal(c->source[1], RBS_SOURCE_NONLINEAR);
        for (int j = 0; j < 2; j++) /* the resonance (peak of q²|H| slightly above wn), not the ignored 10.0 */
            assert_true(fabs(c->criticals[j].speed - wn / sqrt(1 - 2 * z * z)) < 3.0);
        assert_true(c->nonlinear.bifurcation_margin == (731.4 - 640.5) / 640.5);
        assert_int_equal(c->nonlinear.bifurcation_bound, 0);
        assert_int_equal(c->nonlinear.oil_whirl_bound, 1);
        assert_true(c->nonlinear.oil_whirl_margin == (900.0 - 640.5) / 640.5);
        /* smallest log decrement over [min, trip] is at trip: 0.4125 − 0.0005·640.5 */
        assert_true(fabs(c->stability.min_log_decrement - (0.4125 - 0.0005 * 640.5)) < 1e-12);
        assert_true(fabs(c->stability.criterion_speed - (0.4125 - 0.1) / 0.0005) < 1e-9);
        assert_int_equal(c->stability.pass, 0);
        assert_true(c->failed[RBS_CRIT_STABILITY]);
    }
    const rbs_criteria_result *cv = &r->methods[RBS_METHOD_VP].criteria, *ct = &r->methods[RBS_METHOD_TRAD].criteria;
    assert_int_equal(cv->amplitude.n_missing, 0);
    assert_false(cv->failed[RBS_CRIT_SEAL_AMPLITUDE]);
    assert_int_equal(ct->amplitude.n_missing, 1);
    assert_true(ct->failed[RBS_CRIT_SEAL_AMPLITUDE] && ct->failed[RBS_CRIT_BEARING_AMPLITUDE]);
    assert_int_equal(rbs_criteria_compare(cv, ct), 2); /* both fail, on different criteria */
    /* no operating range: nothing judged, the reason stated */
    r->operating.given = 0;
    assert_int_equal(rbs_criteria_results(&mdl, r, &err), RBS_OK);
    assert_int_equal(r->methods[RBS_METHOD_VP].criteria.given, 0);
    assert_non_null(strstr(r->verdict_reason, "no operating range given"));
    /* a range out of order is an input error */
    r->operating = (rbs_operating_range){.given = 1, .rated = 500, .min = 520.25, .max = 600.75, .trip = 640.5};
    assert_int_equal(rbs_criteria_results(&mdl, r, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "operating range out of order"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_criteria_results(NULL, r, &err), RBS_EINVAL);
    rbs_results_free(r);
}


/* The headroom of each criterion and the tightest (rbs_criteria_headroom, rbs_criteria_tightest), by hand:
 * SM − SM_req of the tightest critical, δ/δ_req − 1, the binding nonlinear margin − required, 1 − ratio/limit,
 * d/d_req − 1; NAN without data, INFINITY without a critical, the first of equal ones. */
static void test_headroom(void **state)
{
    (void)state;
    rbs_criteria_settings s;
    memset(&s, 0, sizeof s);
    s.min_log_decrement = 0.1385;
    s.max_amplitude_ratio = 0.35;
    s.min_orbit_decrement = 0.117;
    static rbs_criteria_result cr;
    memset(&cr, 0, sizeof cr);
    size_t w = 99;
    /* nothing evaluated: separation without criticals is INFINITY, the rest NAN; no tightest */
    assert_true(isinf(rbs_criteria_headroom(&s, &cr, RBS_CRIT_SEPARATION, &w)) && w == 0);
    for (int k = 1; k < RBS_NCRIT; k++)
        assert_true(isnan(rbs_criteria_headroom(&s, &cr, k, NULL)));
    w = 99;
    assert_true(isnan(rbs_criteria_headroom(&s, &cr, RBS_NCRIT, &w)) && w == 0);
    double h = 0;
    assert_int_equal(rbs_criteria_tightest(&s, &cr, &h), -1); /* INFINITY is no finite headroom */
    assert_true(isnan(h));
    /* three criticals: the second the tightest; a later equal one does not replace it */
    cr.n_criticals = 3;
    cr.margins[0] = (rbs_margin){.required = 0.16, .actual = 0.4217};
    cr.margins[1] = (rbs_margin){.required = 0.26, .actual = 0.3117};
    cr.margins[2] = (rbs_margin){.required = 0.26, .actual = 0.3117};
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_SEPARATION, &w), 0.3117 - 0.26, 1e-15);
    assert_int_equal(w, 1);
    cr.evaluated[RBS_CRIT_STABILITY] = 1;
    cr.stability.min_log_decrement = 0.1712;
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_STABILITY, NULL), 0.1712 / 0.1385 - 1, 1e-15);
    cr.evaluated[RBS_CRIT_NONLINEAR] = 1;
    cr.nonlinear = (rbs_nonlinear_check){.bifurcation_margin = 0.2385, .oil_whirl_margin = 0.1917, .required = 0.05};
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_NONLINEAR, &w), 0.1917 - 0.05, 1e-15);
    assert_int_equal(w, 1); /* the oil whirl binds */
    cr.nonlinear.oil_whirl_margin = NAN;
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_NONLINEAR, &w), 0.2385 - 0.05, 1e-15);
    assert_int_equal(w, 0);
    cr.evaluated[RBS_CRIT_SEAL_AMPLITUDE] = cr.evaluated[RBS_CRIT_BEARING_AMPLITUDE] = 1;
    cr.amplitude.seal_ratio = 0.2117;
    cr.amplitude.bearing_ratio = NAN;
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_SEAL_AMPLITUDE, NULL), 1 - 0.2117 / 0.35, 1e-15);
    assert_true(isnan(rbs_criteria_headroom(&s, &cr, RBS_CRIT_BEARING_AMPLITUDE, NULL)));
    cr.evaluated[RBS_CRIT_ORBIT] = 1;
    cr.orbit.min_decrement = 0.1013;
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_ORBIT, NULL), 0.1013 / 0.117 - 1, 1e-15);
    /* the tightest: the orbit (−0.134) */
    assert_int_equal(rbs_criteria_tightest(&s, &cr, &h), RBS_CRIT_ORBIT);
    assert_double_equal(h, 0.1013 / 0.117 - 1, 1e-15);
    assert_int_equal(rbs_criteria_tightest(&s, &cr, NULL), RBS_CRIT_ORBIT);
    /* zero requirements: the value itself (δ, d), −ratio */
    s.min_log_decrement = s.min_orbit_decrement = s.max_amplitude_ratio = 0.0;
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_STABILITY, NULL), 0.1712, 1e-15);
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_ORBIT, NULL), 0.1013, 1e-15);
    assert_double_equal(rbs_criteria_headroom(&s, &cr, RBS_CRIT_SEAL_AMPLITUDE, NULL), -0.2117, 1e-15);
    assert_int_equal(rbs_criteria_tightest(&s, &cr, &h), RBS_CRIT_SEAL_AMPLITUDE);
    /* an evaluated criterion whose value is NAN, or one not evaluated, has no data */
    cr.stability.min_log_decrement = NAN;
    assert_true(isnan(rbs_criteria_headroom(&s, &cr, RBS_CRIT_STABILITY, NULL)));
    cr.evaluated[RBS_CRIT_SEAL_AMPLITUDE] = 0;
    assert_true(isnan(rbs_criteria_headroom(&s, &cr, RBS_CRIT_SEAL_AMPLITUDE, NULL)));
}

TEST_MAIN(
          cmocka_unit_test(test_peak_sdof),        cmocka_unit_test(test_peak_bounds),
          cmocka_unit_test(test_separation_margin), cmocka_unit_test(test_stability),
          cmocka_unit_test(test_nonlinear_amplitude), cmocka_unit_test(test_verdict),
          cmocka_unit_test(test_bearing_coeffs),   cmocka_unit_test(test_linear_coeffs),
          cmocka_unit_test(test_unbalance_phase),
          cmocka_unit_test(test_results_judge), cmocka_unit_test(test_stability_rule),
          cmocka_unit_test(test_orbit_decrement), cmocka_unit_test(test_headroom))
