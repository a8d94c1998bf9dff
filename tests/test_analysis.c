/* test_analysis.c — motion classification, spectral components and events (src/core/analysis.c) on
 * synthetic data whose answers are known by construction:
 *  - components: time signals of a pure 1× response and of a 1× + 0.47× mix over R revolutions at 64
 *    samples per revolution, through rbs_spectrum_amplitude: the 1× line exactly, the half-band line at
 *    0.47× within one bin and within the Hann scalloping bounds [8/(3π), 1] of its amplitude; the band
 *    limits 0.40 / 0.60 inclusive, found from on-bin tones whose Hann taps are exactly known;
 *  - motion: a period-1 set with noise < 1e-4, period-n sets (n = 2..8, period 3 in particular), a torus
 *    section (ellipse with an irrational rotation number, also a non-uniform circle map), chaotic sets
 *    (Hénon map, λ = 0.42; logistic map, λ = ln 2);
 *  - parabola vertex: exact for parabolas;
 *  - events on a hand-built rbs_method_result: parabola-refined critical speed, bifurcation = first disk
 *    spread > 1e-3, oil whirl needs both conditions and must lie at or above the bifurcation, stability
 *    threshold = zero crossing of max_re, absent events carry reasons. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/results.h"
#include "rbs/sim.h"
#include "rbs/spectrum.h"


static uint64_t rng_state = 0xa11a1b5e5ull;
static double urand(void) { return test_uniform(&rng_state); }
static double usym(void) { return 2.0 * urand() - 1.0; }

#define SPR 64
#define HANN_SCALLOP (8.0 / (3.0 * M_PI)) /* 0.84883: Hann amplitude half-way between bins */

/* Spectrum of y(θ) = mean + Σ A_i cos(o_i θ + φ_i) sampled at 64 per revolution over R revolutions. */
static double *tone_spectrum(unsigned R, double mean, size_t nt, const double *A, const double *order,
                             const double *phase, size_t *nbins)
{
    const size_t n = (size_t)R * SPR;
    rbs_spectrum *s = NULL;
    rbs_error err;
    assert_int_equal(rbs_spectrum_new(&s, n, &err), RBS_OK);
    double *x = test_doubles(n), *amp = test_doubles(rbs_spectrum_bins(s));
    for (size_t j = 0; j < n; j++) {
        const double th = 2.0 * M_PI * (double)j / SPR; /* rotor angle Ωt */
        x[j] = mean;
        for (size_t i = 0; i < nt; i++)
            x[j] += A[i] * cos(order[i] * th + phase[i]);
    }
    rbs_spectrum_amplitude(s, x, amp);
    *nbins = rbs_spectrum_bins(s);
    rbs_spectrum_free(s);
    free(x);
    return amp;
}

static void test_components_pure_1x(void **state)
{
    (void)state;
    const unsigned Rs[] = {60, 150, 97};
    for (size_t r = 0; r < 3; r++) {
        const unsigned R = Rs[r];
        const double A = 0.1 + 0.4 * urand(), o = 1.0, ph = 6.283 * urand();
        size_t nb;
        double *amp = tone_spectrum(R, -0.283 + 0.1 * usym(), 1, &A, &o, &ph, &nb);
        double c1, ch, ho;
        rbs_analysis_components(amp, nb, R, &c1, &ch, &ho);
        assert_double_equal(c1, A, 1e-12);
        assert_true(ch < 1e-12 * A); /* nothing in 0.40–0.60× */
        assert_true(ho >= 0.40 - 1e-12 && ho <= 0.60 + 1e-12);
        free(amp);
    }
}

/* 1× + 0.47×: the 1× is read exactly up to the (tiny) leakage of the off-bin 0.47× line, the half-band
 * component is found at 0.47× within one bin (in fact the nearest bin), with an amplitude inside the Hann
 * scalloping bounds. R = 150 puts 0.47× exactly half-way between bins (the worst case), R = 60 at +0.2. */
static void test_components_1x_plus_047(void **state)
{
    (void)state;
    const unsigned Rs[] = {60, 150, 113, 200};
    for (size_t r = 0; r < sizeof Rs / sizeof Rs[0]; r++) {
        const unsigned R = Rs[r];
        for (int trial = 0; trial < 3; trial++) {
            const double A[2] = {0.05 + 0.3 * urand(), 0.02 + 0.5 * urand()};
            const double o[2] = {1.0, 0.47}, ph[2] = {6.283 * urand(), 6.283 * urand()};
            size_t nb;
            double *amp = tone_spectrum(R, 0.31 * usym(), 2, A, o, ph, &nb);
            double c1, ch, ho;
            rbs_analysis_components(amp, nb, R, &c1, &ch, &ho);
            /* Hann sidelobes fall as 1/δ³: a line ≥ 0.4 R bins away leaks < 1e-4 of itself */
            assert_double_equal(c1, A[0], 1e-4 * A[1] + 1e-12);
            if (!(fabs(ho - 0.47) <= 0.5 / R + 1e-12))
                fail_msg("R = %u: half-band line at %.5fx, expected 0.47x within half a bin (%.5f)", R, ho, 0.5 / R);
            if (!(ch <= A[1] * (1.0 + 1e-4) && ch >= A[1] * HANN_SCALLOP * (1.0 - 1e-3)))
                fail_msg("R = %u: half-band amplitude %.6g outside [%.6g, %.6g]", R, ch, A[1] * HANN_SCALLOP, A[1]);
            /* exact expectation when 0.47 R is a whole bin (R = 100: bin 47) is covered below */
            free(amp);
        }
    }
    /* on-bin sub-synchronous line: exact */
    {
        const unsigned R = 100;
        const double A[2] = {0.2718, 0.0917}, o[2] = {1.0, 0.47}, ph[2] = {0.3, 1.9};
        size_t nb;
        double *amp = tone_spectrum(R, 0.0, 2, A, o, ph, &nb);
        double c1, ch, ho;
        rbs_analysis_components(amp, nb, R, &c1, &ch, &ho);
        assert_double_equal(c1, A[0], 1e-12);
        assert_double_equal(ch, A[1], 1e-12);
        assert_double_equal(ho, 0.47, 1e-15);
        free(amp);
    }
}

/* Band limits: on-bin tones have exactly three Hann taps (A, A/2, A/2), so what the band sees is known.
 * R = 60: the band is bins 24..36 (0.40×..0.60×) inclusive. */
static void test_components_band_limits(void **state)
{
    (void)state;
    const unsigned R = 60;
    struct { double bin, expect_amp, expect_order; } cases[] = {
        {24, 1.0, 0.40},        /* on the lower edge: inside */
        {36, 1.0, 0.60},        /* on the upper edge: inside */
        {37, 0.5, 0.60},        /* just above: only its A/2 tap at bin 36 is seen */
        {23, 0.5, 0.40},        /* just below: its A/2 tap at bin 24 */
        {22, 0.0, -1.0},        /* two bins below: nothing */
        {39, 0.0, -1.0},        /* 0.65×: nothing */
        {30.5, HANN_SCALLOP, -1.0}, /* half-way: scalloped, at bin 30 or 31 */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const double A[2] = {0.417, 0.0731}, o[2] = {1.0, cases[c].bin / R}, ph[2] = {1.0, 2.0};
        size_t nb;
        double *amp = tone_spectrum(R, 0.0, 2, A, o, ph, &nb);
        double c1, ch, ho;
        rbs_analysis_components(amp, nb, R, &c1, &ch, &ho);
        /* on-bin lines do not leak at all; the half-bin one leaks ~1.2e-5 of itself 29.5 bins away */
        const int on_bin = cases[c].bin == floor(cases[c].bin);
        assert_double_equal(c1, A[0], on_bin ? 1e-12 : 2e-5 * A[1]);
        if (cases[c].expect_amp == HANN_SCALLOP)
            assert_double_equal(ch, A[1] * HANN_SCALLOP, 2e-3 * A[1]);
        else
            assert_double_equal(ch, A[1] * cases[c].expect_amp, 1e-12);
        if (cases[c].expect_order > 0)
            assert_double_equal(ho, cases[c].expect_order, 1e-12);
        else if (cases[c].expect_amp > 0)
            assert_true(fabs(ho * R - cases[c].bin) <= 0.5 + 1e-9);
        free(amp);
    }
}

/* ---- Poincaré sets ---- */

static double own_spread(const double *P, size_t n)
{
    double s = 0.0;
    for (int q = 0; q < 4; q++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < n; i++) {
            lo = fmin(lo, P[i * RBS_NPC + q]);
            hi = fmax(hi, P[i * RBS_NPC + q]);
        }
        s = fmax(s, hi - lo);
    }
    return s;
}

static void test_motion_period1(void **state)
{
    (void)state;
    const size_t sizes[] = {150, 60, 7};
    for (size_t si = 0; si < 3; si++) {
        const size_t n = sizes[si];
        double *P = test_doubles(n * RBS_NPC), c[RBS_NPC];
        for (int q = 0; q < RBS_NPC; q++)
            c[q] = 0.4 * usym();
        for (size_t i = 0; i < n; i++)
            for (int q = 0; q < RBS_NPC; q++)
                P[i * RBS_NPC + q] = c[q] + 4.9e-5 * usym(); /* |noise| < 1e-4 */
        int period = -1;
        double spread = -1, div = -1;
        assert_int_equal(rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div), RBS_MOTION_PERIOD1);
        assert_int_equal(period, 1);
        assert_double_equal(spread, own_spread(P, n), 0.0);
        assert_true(spread < 1e-4);
        assert_true(div == 0.0);
        /* rbs_analysis_spread per coordinate */
        for (int q = 0; q < 4; q++) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = 0; i < n; i++) {
                lo = fmin(lo, P[i * RBS_NPC + q]);
                hi = fmax(hi, P[i * RBS_NPC + q]);
            }
            assert_double_equal(rbs_analysis_spread(P, n, RBS_NPC, q), hi - lo, 0.0);
        }
        /* a journal coordinate spreading 1.2e-3 ends period-1 (the four displacements count) */
        for (size_t i = 0; i < n; i++)
            P[i * RBS_NPC + 3] = c[3] + 6e-4 * (i % 2 ? 1.0 : -1.0) * (0.999 + 0.001 * urand());
        if (n >= 4)
            assert_int_not_equal(rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div), RBS_MOTION_PERIOD1);
        free(P);
    }
}

/* n distinct clusters visited in turn (noise 3e-5): period-n with the smallest n, for n = 2..8. A
 * period-3 set is also period-6: 3 must be reported. */
static void test_motion_period_n(void **state)
{
    (void)state;
    for (int m = 2; m <= 9; m++) {
        const size_t n = 150;
        double *P = test_doubles(n * RBS_NPC), c[9][RBS_NPC];
        for (int k = 0; k < m; k++)
            for (int q = 0; q < RBS_NPC; q++)
                c[k][q] = 0.5 * usym();
        for (size_t i = 0; i < n; i++)
            for (int q = 0; q < RBS_NPC; q++)
                P[i * RBS_NPC + q] = c[i % (size_t)m][q] + 3e-5 * usym();
        int period = -1;
        double spread, div;
        const int mo = rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div);
        if (m <= RBS_PERIOD_MAX) {
            assert_int_equal(mo, RBS_MOTION_PERIODN);
            assert_int_equal(period, m);
        } else {
            /* more than 8 clusters is not "period-n" */
            assert_int_equal(period, 0);
            assert_true(mo == RBS_MOTION_QUASI || mo == RBS_MOTION_CHAOTIC);
        }
        assert_double_equal(spread, own_spread(P, n), 0.0);
        free(P);
    }
    /* period 3 with larger (but < 1e-3 / 2) cluster noise; and a set whose clusters drift by 2e-3 per
     * visit is not period-3 */
    {
        const size_t n = 60;
        double *P = test_doubles(n * RBS_NPC);
        const double c[3][2] = {{0.312, -0.207}, {-0.118, 0.395}, {0.071, 0.033}};
        for (size_t i = 0; i < n; i++)
            for (int q = 0; q < RBS_NPC; q++)
                P[i * RBS_NPC + q] = c[i % 3][q % 2] * (1.0 + 0.1 * q) + 4.5e-4 * usym();
        int period;
        double spread, div;
        assert_int_equal(rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div), RBS_MOTION_PERIODN);
        assert_int_equal(period, 3);
        for (size_t i = 0; i < n; i++)
            P[i * RBS_NPC + 1] += 2e-3 * (double)(i / 3);
        rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div);
        assert_int_not_equal(period, 3);
        free(P);
    }
}

/* Section of a quasi-periodic torus: points θ_k = θ0 + 2πρk on an ellipse, all 8 coordinates smooth
 * functions of θ (velocities as derivatives along the closed curve), ρ irrational. */
static void fill_torus(double *P, size_t n, double rho, double eps_circle)
{
    const double a = 0.2 + 0.3 * urand(), b = 0.1 + 0.3 * urand(), x0 = 0.2 * usym(), y0 = -0.3 + 0.1 * usym();
    const double g = 0.3 + 0.5 * urand(), phi = 6.283 * urand();
    double th = 6.283 * urand();
    for (size_t k = 0; k < n; k++) {
        double *p = P + k * RBS_NPC;
        p[0] = x0 + a * cos(th);
        p[1] = y0 + b * sin(th);
        p[2] = 0.5 * x0 + g * a * cos(th + phi);
        p[3] = 0.5 * y0 + g * b * sin(th + phi);
        p[4] = -a * sin(th);
        p[5] = b * cos(th);
        p[6] = -g * a * sin(th + phi);
        p[7] = g * b * cos(th + phi);
        /* circle map θ → θ + 2πρ + ε sin θ: for small ε and golden ρ a smooth conjugate of a rotation */
        th = fmod(th + 2.0 * M_PI * rho + eps_circle * sin(th), 2.0 * M_PI);
    }
}

static void test_motion_quasi_periodic(void **state)
{
    (void)state;
    const double golden = (sqrt(5.0) - 1.0) / 2.0;
    const struct { size_t n; double rho, eps; } cases[] = {
        {150, golden, 0.0}, {60, golden, 0.0}, {150, sqrt(2.0) - 1.0, 0.0}, {400, 0.4187 + golden / 1000, 0.0},
        {150, golden, 0.08}, {300, 1.0 / M_PI, 0.0},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double *P = test_doubles(cases[c].n * RBS_NPC);
        fill_torus(P, cases[c].n, cases[c].rho, cases[c].eps);
        int period = -1;
        double spread, div;
        const int mo = rbs_analysis_motion(P, cases[c].n, RBS_NPC, &period, &spread, &div);
        if (mo != RBS_MOTION_QUASI)
            fail_msg("torus case %zu (n %zu, rho %.6f): motion %s, divergence %.4f", c, cases[c].n, cases[c].rho,
                     rbs_motion_name(mo), div);
        assert_int_equal(period, 0);
        assert_true(fabs(div) < 0.05);
        assert_double_equal(spread, own_spread(P, cases[c].n), 0.0);
        free(P);
    }
}

/* Hénon attractor (a = 1.4, b = 0.3: largest Lyapunov exponent 0.42 per iteration), embedded linearly in
 * the 8 coordinates (velocities = the next iterate's increments); logistic map r = 4 (λ = ln 2). */
static void fill_henon(double *P, size_t n, unsigned seed)
{
    double x = 0.1 + 0.013 * seed, y = 0.05;
    for (int i = 0; i < 1000 + 37 * (int)seed; i++) {
        const double xn = 1.0 - 1.4 * x * x + y;
        y = 0.3 * x;
        x = xn;
    }
    for (size_t k = 0; k < n; k++) {
        const double xn = 1.0 - 1.4 * x * x + y, yn = 0.3 * x;
        double *p = P + k * RBS_NPC;
        p[0] = 0.2 * x + 0.05;
        p[1] = 0.2 * y - 0.3;
        p[2] = 0.1 * x - 0.05 * y;
        p[3] = 0.07 * x + 0.1 * y;
        p[4] = 0.2 * (xn - x);
        p[5] = 0.2 * (yn - y);
        p[6] = 0.1 * (xn - x);
        p[7] = 0.1 * (yn - y);
        x = xn;
        y = yn;
    }
}

static void test_motion_chaotic(void **state)
{
    (void)state;
    const size_t sizes[] = {150, 100, 300};
    double lo = INFINITY, hi = -INFINITY;
    for (size_t si = 0; si < 3; si++)
        for (unsigned seed = 0; seed < 12; seed++) {
            const size_t n = sizes[si];
            double *P = test_doubles(n * RBS_NPC);
            fill_henon(P, n, seed);
            int period = -1;
            double spread, div;
            const int mo = rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div);
            if (mo != RBS_MOTION_CHAOTIC)
                fail_msg("Henon n = %zu seed %u: motion %s, divergence %.4f", n, seed, rbs_motion_name(mo), div);
            assert_int_equal(period, 0);
            assert_true(div < 0.6); /* an estimate of 0.42, not an arbitrary number */
            lo = fmin(lo, div);
            hi = fmax(hi, div);
            free(P);
        }
    print_message("Henon (lambda = 0.42): divergence estimates %.3f .. %.3f\n", lo, hi);
    /* logistic map r = 4 driving all eight coordinates */
    {
        const size_t n = 150;
        double *P = test_doubles(n * RBS_NPC), u = 0.3141;
        for (int i = 0; i < 500; i++)
            u = 4.0 * u * (1.0 - u);
        for (size_t k = 0; k < n; k++) {
            const double un = 4.0 * u * (1.0 - u);
            const double w[RBS_NPC] = {0.3, -0.2, 0.1, 0.15, 0.5, -0.4, 0.05, 0.02};
            for (int q = 0; q < RBS_NPC; q++)
                P[k * RBS_NPC + q] = w[q] * (q < 4 ? u : un - u);
            u = un;
        }
        int period;
        double spread, div;
        assert_int_equal(rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div), RBS_MOTION_CHAOTIC);
        assert_true(div > 0.3 && div < 0.9);
        print_message("logistic r = 4 (lambda = ln 2 = 0.693): divergence %.3f\n", div);
        free(P);
    }
}

/* A small torus just past a Neimark–Sacker point (issue 22): Poincaré points on a circle of radius 2e-3 C
 * with the rotation numbers of the shipped tori (0.4251, 0.4085, 0.3410, 0.3383) and two irrational ones:
 * with the absolute return tolerance (1e-3 C) these read period-7, -5 or -3 (n·ρ near an integer); they
 * are not period-n. A genuine period-3 and period-5 set on a circle of the same radius (noise 1e-8 C) is. */
static void fill_small_circle(double *P, size_t n, double rho, double r, double noise)
{
    const double x0 = 0.137, y0 = -0.291;
    for (size_t k = 0; k < n; k++) {
        const double th = 0.731 + 2.0 * M_PI * rho * (double)k;
        double *p = P + k * RBS_NPC;
        p[0] = x0 + r * cos(th) + noise * usym();
        p[1] = y0 + r * sin(th) + noise * usym();
        p[2] = 0.4 * x0 + 0.62 * r * cos(th + 0.4) + noise * usym();
        p[3] = 0.4 * y0 + 0.62 * r * sin(th + 0.4) + noise * usym();
        p[4] = -r * sin(th), p[5] = r * cos(th);
        p[6] = -0.62 * r * sin(th + 0.4), p[7] = 0.62 * r * cos(th + 0.4);
    }
}

static void test_motion_small_torus_not_period_n(void **state)
{
    (void)state;
    const double golden = (sqrt(5.0) - 1.0) / 2.0;
    const double rhos[] = {0.4251035, 0.4084672, 0.3410278, 0.3383, golden, sqrt(2.0) - 1.0};
    int old_rule_period_n = 0;
    for (size_t c = 0; c < sizeof rhos / sizeof rhos[0]; c++) {
        const size_t n = 150;
        double *P = test_doubles(n * RBS_NPC);
        fill_small_circle(P, n, rhos[c], 2e-3, 0.0);
        int period = -1;
        double spread, div;
        const int mo = rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div);
        if (mo == RBS_MOTION_PERIODN)
            fail_msg("torus of radius 2e-3 C, rho %.7f: period-%d", rhos[c], period);
        assert_int_equal(period, 0);
        assert_true(spread > RBS_BIF_SPREAD); /* not period-1 either */
        /* the rotation number reads back (mod 1, up to sign) */
        const double rho = rbs_analysis_rotation(P, n, RBS_NPC, 0);
        const double r1 = rhos[c] > 0.5 ? rhos[c] - 1.0 : rhos[c];
        assert_true(fabs(rho - r1) < 2e-3); /* the centroid is the circle's centre up to O(r/n) */
        /* the old absolute rule would have called most of them period-n: the case is a real one */
        for (int m = 2; m <= RBS_PERIOD_MAX; m++) {
            double worst = 0.0;
            for (size_t k = 0; k + (size_t)m < n; k++)
                for (int q = 0; q < 4; q++)
                    worst = fmax(worst, fabs(P[(k + (size_t)m) * RBS_NPC + (size_t)q] - P[k * RBS_NPC + (size_t)q]));
            if (worst < RBS_PERIOD_TOL) {
                old_rule_period_n++;
                break;
            }
        }
        free(P);
    }
    assert_true(old_rule_period_n >= 4);
    /* genuine period-3 (ρ = 1/3) and period-5 (ρ = 2/5) on the same small circle */
    const struct { double rho; int m; } locked[] = {{1.0 / 3.0, 3}, {2.0 / 5.0, 5}, {3.0 / 7.0, 7}, {0.5, 2}};
    for (size_t c = 0; c < sizeof locked / sizeof locked[0]; c++) {
        const size_t n = 150;
        double *P = test_doubles(n * RBS_NPC);
        fill_small_circle(P, n, locked[c].rho, 2e-3, 1e-8);
        int period = -1;
        double spread, div;
        assert_int_equal(rbs_analysis_motion(P, n, RBS_NPC, &period, &spread, &div), RBS_MOTION_PERIODN);
        assert_int_equal(period, locked[c].m);
        free(P);
    }
}

/* rbs_analysis_regain on a hand-built coast-down (descending 900 .. 800 by 10): whirl (settled), then
 * speeds whose transient never settled (settle_win 0), then period-1. The bracket is between the first
 * settled period-1 speed and the lowest settled whirl above it; below the loss that is hysteresis, across
 * it none; a coast-down that never regains period-1 is not determined. */
static void coast_speed(rbs_speed_result *s, double w, double spread, double settle)
{
    memset(s, 0, sizeof *s);
    s->speed = w;
    s->outcome = RBS_OUTCOME_OK;
    s->settle_win = settle;
    s->n_poincare = 50;
    s->poincare = test_doubles(50 * RBS_NPC);
    for (size_t k = 0; k < 50; k++)
        for (int q = 0; q < RBS_NPC; q++)
            s->poincare[k * RBS_NPC + q] = 0.113 + 0.5 * spread * cos(2.399 * (double)k + 0.3 * q);
}

static void test_regain_bracket(void **state)
{
    (void)state;
    rbs_speed_result S[11];
    /* 900..850 settled whirl (0.3 C), 840 unsettled whirl, 830 settled small whirl, 820 unsettled, 810 p1 */
    for (int k = 0; k < 11; k++) {
        const double w = 900.0 - 10.0 * k;
        if (k <= 5)
            coast_speed(&S[k], w, 0.3, 50.0);
        else if (k == 6 || k == 8)
            coast_speed(&S[k], w, 0.05, 0.0);
        else if (k == 7)
            coast_speed(&S[k], w, 0.02, 100.0);
        else
            coast_speed(&S[k], w, 2e-4, 0.0); /* period-1: settled whatever settle_win says */
    }
    double lo, hi;
    unsigned ex;
    /* loss at 861.65: the settled whirl at 830 coexists with the stable orbit: regains between 810 and 830 */
    assert_int_equal(rbs_analysis_regain(S, 11, 861.65, &lo, &hi, &ex), RBS_HYST_BRACKET);
    assert_double_equal(lo, 810.0, 0.0);
    assert_double_equal(hi, 830.0, 0.0);
    assert_int_equal(ex, 2);
    /* a loss at 826.3, below the lowest settled whirl: no hysteresis, the return bracket holds the loss */
    assert_int_equal(rbs_analysis_regain(S, 11, 826.3, &lo, &hi, &ex), RBS_HYST_NONE);
    assert_double_equal(lo, 810.0, 0.0);
    assert_double_equal(hi, 830.0, 0.0);
    /* never regains period-1: not determined */
    assert_int_equal(rbs_analysis_regain(S, 8, 861.65, &lo, &hi, &ex), RBS_HYST_UNKNOWN);
    assert_true(isnan(lo) && isnan(hi));
    /* files without settle_window (NaN): a spread that shrinks by 30 % between the halves is unsettled */
    S[7].settle_win = NAN;
    for (size_t k = 25; k < 50; k++)
        for (int q = 0; q < 4; q++)
            S[7].poincare[k * RBS_NPC + q] = 0.113 + 0.7 * (S[7].poincare[k * RBS_NPC + q] - 0.113);
    assert_int_equal(rbs_analysis_regain(S, 11, 861.65, &lo, &hi, &ex), RBS_HYST_BRACKET);
    assert_double_equal(hi, 850.0, 0.0); /* 830 left out: the lowest settled whirl is 850 */
    assert_int_equal(ex, 3);
    for (int k = 0; k < 11; k++)
        free(S[k].poincare);
}

static void test_parabola_vertex(void **state)
{
    (void)state;
    for (int t = 0; t < 200; t++) {
        const double v = 100.0 + 1400.0 * urand(), a = -(1e-7 + 1e-3 * urand()), c = urand();
        const double h0 = 1.0 + 60.0 * urand(), h1 = 1.0 + 60.0 * urand();
        const double off = (usym() * 0.9) * fmin(h0, h1); /* vertex between x0 and x2 */
        const double x[3] = {v + off - h0, v + off, v + off + h1};
        double y[3];
        for (int i = 0; i < 3; i++)
            y[i] = a * (x[i] - v) * (x[i] - v) + c;
        const double got = rbs_analysis_parabola_vertex(x, y);
        assert_double_equal(got, v, 1e-7 * (h0 + h1));
    }
    /* degenerate: straight line, convex, vertex outside the bracket -> the middle abscissa */
    const double x[3] = {290.0, 340.0, 390.0};
    const double line[3] = {0.1, 0.2, 0.3}, convex[3] = {0.3, 0.1, 0.3};
    assert_true(rbs_analysis_parabola_vertex(x, line) == 340.0);
    assert_true(rbs_analysis_parabola_vertex(x, convex) == 340.0);
    double out[3];
    for (int i = 0; i < 3; i++)
        out[i] = -(x[i] - 500.0) * (x[i] - 500.0); /* concave, vertex at 500 > 390 */
    assert_true(rbs_analysis_parabola_vertex(x, out) == 340.0);
}

/* ---- events on a hand-built method result ---- */

typedef struct synth {
    rbs_method_result mr;
} synth;

static void set_points(rbs_speed_result *s, size_t np, const double *center, const double *spread)
{
    free(s->poincare);
    s->n_poincare = np;
    s->poincare = calloc(np * RBS_NPC, sizeof(double));
    assert_non_null(s->poincare);
    for (size_t k = 0; k < np; k++)
        for (int q = 0; q < RBS_NPC; q++) {
            /* alternate between ±spread/2 so the range is exactly spread[q] */
            const double sgn = (k % 2) ? 0.5 : -0.5;
            s->poincare[k * RBS_NPC + q] = center[q] + (q < 4 ? sgn * spread[q] : 0.0);
        }
}

static void synth_free(rbs_method_result *mr)
{
    for (size_t i = 0; i < mr->n_speeds; i++)
        free(mr->speeds[i].poincare);
    free(mr->speeds);
    free(mr->modes);
    memset(mr, 0, sizeof *mr);
}

/* n speeds w_i = w0 + i·h; disk 1× amplitude on a concave parabola with vertex vc (exact refinement);
 * the disk's Poincaré spread per speed from sp_disk[i] (x1 or y1), journals from sp_jour[i]. */
static void synth_make(rbs_method_result *mr, size_t n, double w0, double h)
{
    memset(mr, 0, sizeof *mr);
    mr->method = RBS_METHOD_VP;
    mr->present = 1;
    mr->n_speeds = n;
    mr->speeds = calloc(n, sizeof *mr->speeds);
    assert_non_null(mr->speeds);
    for (size_t i = 0; i < n; i++) {
        rbs_speed_result *s = &mr->speeds[i];
        s->speed = w0 + (double)i * h;
        s->outcome = RBS_OUTCOME_OK;
        const double c[RBS_NPC] = {0.1, -0.28, 0.4, -0.24, 0.01, 0.02, 0.03, 0.04}, z[RBS_NPC] = {0};
        set_points(s, 40, c, z);
        s->motion = RBS_MOTION_PERIOD1;
        s->period = 1;
        s->amplitude[3] = 0.05;
        s->comp1x[1] = 0.05;
        s->comp_half[1] = 1e-6;
        s->half_order[1] = 0.47;
    }
}

/* Reclassify every speed from its points, as the sweep does. */
static void synth_classify(rbs_method_result *mr)
{
    for (size_t i = 0; i < mr->n_speeds; i++) {
        rbs_speed_result *s = &mr->speeds[i];
        if (s->outcome != RBS_OUTCOME_OK)
            continue;
        double sp, dv;
        s->motion = rbs_analysis_motion(s->poincare, s->n_poincare, RBS_NPC, &s->period, &sp, &dv);
    }
}

static void test_events_hand_built(void **state)
{
    (void)state;
    rbs_method_result mr;
    const size_t n = 16;
    const double w0 = 103.7, h = 41.3;
    synth_make(&mr, n, w0, h);
    /* critical: 1× disk amplitude = parabola with vertex vc between grid speeds 5 and 6 */
    const double vc = w0 + 5.37 * h;
    for (size_t i = 0; i < n; i++) {
        const double d = mr.speeds[i].speed - vc;
        mr.speeds[i].comp1x[0] = fmax(0.01, 0.2461 - 1.9e-6 * d * d);
    }
    /* bifurcation: speed 9 spreads 0.95e-3 in x1 (below) and 2e-3 in x2 (a journal: does not count for
     * the bifurcation), speed 10 spreads 1.07e-3 in y1 -> the bifurcation point is speed 10 */
    const double c[RBS_NPC] = {0.1, -0.28, 0.4, -0.24, 0.01, 0.02, 0.03, 0.04};
    {
        const double sp9[4] = {0.95e-3, 0.0, 2e-3, 0.0}, sp10[4] = {0.0, 1.07e-3, 0.0, 0.0};
        set_points(&mr.speeds[9], 40, c, sp9);
        set_points(&mr.speeds[10], 40, c, sp10);
        const double big[4] = {0.3, 0.41, 0.2, 0.2};
        for (size_t i = 11; i < n; i++)
            set_points(&mr.speeds[i], 40, c, big);
    }
    /* oil whirl candidates (journal Y2: comp_half / comp1x ratio, half peak-to-peak amplitude[3]):
     *   4 (below the bifurcation): ratio 8,  Y2 0.71  -> must not count
     *  11: ratio 6.3, Y2 0.47 (ratio ok, orbit too small)
     *  12: ratio 4.9, Y2 0.83 (orbit ok, ratio too small)
     *  13: contact (garbage values must be ignored)
     *  14: ratio 5.3, Y2 0.61 -> oil whirl
     *  15: ratio 9,   Y2 0.9  (later: must not replace 14) */
    struct { size_t i; double c1, ratio, y2; } W[] = {
        {4, 0.02, 8.0, 0.71}, {11, 0.0311, 6.3, 0.47}, {12, 0.047, 4.9, 0.83}, {14, 0.0123, 5.3, 0.61},
        {15, 0.008, 9.0, 0.9}};
    for (size_t k = 0; k < sizeof W / sizeof W[0]; k++) {
        rbs_speed_result *s = &mr.speeds[W[k].i];
        s->comp1x[1] = W[k].c1;
        s->comp_half[1] = W[k].c1 * W[k].ratio;
        s->half_order[1] = 0.43;
        s->amplitude[3] = W[k].y2;
    }
    {
        rbs_speed_result *s = &mr.speeds[13];
        free(s->poincare);
        s->poincare = NULL;
        s->n_poincare = 0;
        s->outcome = RBS_OUTCOME_CONTACT;
        s->motion = RBS_MOTION_CONTACT;
        s->comp1x[0] = 5.0; /* would be the "critical" peak if contact speeds were not excluded */
        s->comp1x[1] = 0.001;
        s->comp_half[1] = 1.0;
        s->amplitude[3] = 0.99;
    }
    synth_classify(&mr);
    assert_int_equal(mr.speeds[9].motion == RBS_MOTION_PERIOD1, 0); /* journal spread: not period-1 */
    /* stability: max_re linear in speed, zero at ws exactly (between grid speeds 7 and 8) */
    mr.modes = calloc(n, sizeof *mr.modes);
    assert_non_null(mr.modes);
    const double ws = w0 + 7.61 * h, vl = w0 + 5.83 * h;
    for (size_t i = 0; i < n; i++) {
        mr.modes[i].speed = mr.speeds[i].speed;
        mr.modes[i].max_re = 0.0731 * (mr.modes[i].speed - ws);
        const double d = mr.modes[i].speed - vl;
        mr.modes[i].unbalance_y1 = fmax(0.02, 0.3 - 2.2e-6 * d * d); /* parabola near its vertex vl */
    }
    rbs_analysis_events(&mr);
    const rbs_event *E = mr.events;
    /* the speed 9 spread in x2 makes it non-period-1, and the parabola's three points 4, 5, 6 are
     * period-1: the refinement is exact */
    assert_double_equal(E[RBS_EV_CRITICAL].value, vc, 1e-9 * h);
    assert_true(strlen(E[RBS_EV_CRITICAL].rule) > 20);
    assert_true(strlen(E[RBS_EV_CRITICAL].evidence) > 0);
    assert_true(E[RBS_EV_BIFURCATION].value == mr.speeds[10].speed);
    assert_non_null(strstr(E[RBS_EV_BIFURCATION].evidence, "0.00107"));
    assert_true(E[RBS_EV_OIL_WHIRL].value == mr.speeds[14].speed);
    assert_non_null(strstr(E[RBS_EV_OIL_WHIRL].evidence, "0.61"));
    assert_double_equal(E[RBS_EV_STABILITY].value, ws, 1e-9 * h);
    assert_double_equal(mr.linear_critical, vl, 1e-9 * h);
    for (int e = 0; e < RBS_NEVENTS; e++) {
        assert_true(strlen(E[e].rule) > 20);
        assert_true(E[e].reason[0] == '\0');
    }

    /* the orbit condition alone: with speed 14 at exactly 0.5 c (not "exceeds") and 15 removed, no whirl */
    mr.speeds[14].amplitude[3] = 0.5;
    mr.speeds[15].comp_half[1] = 4.99 * mr.speeds[15].comp1x[1];
    rbs_analysis_events(&mr);
    assert_true(isnan(E[RBS_EV_OIL_WHIRL].value));
    assert_true(strlen(E[RBS_EV_OIL_WHIRL].reason) > 10);
    assert_true(E[RBS_EV_BIFURCATION].value == mr.speeds[10].speed);

    /* move the bifurcation above every whirl-like speed: the one at speed 4 (ratio 8, 0.71 c) lies below it
     * and must not be reported */
    mr.speeds[14].amplitude[3] = 0.61;
    mr.speeds[15].comp_half[1] = 9.0 * mr.speeds[15].comp1x[1];
    {
        const double z[4] = {0, 0, 0, 0}, sp15[4] = {0.0, 1.2e-3, 0.0, 0.0};
        for (size_t i = 10; i < 15; i++)
            if (mr.speeds[i].outcome == RBS_OUTCOME_OK)
                set_points(&mr.speeds[i], 40, c, z);
        set_points(&mr.speeds[15], 40, c, sp15);
        mr.speeds[15].comp_half[1] = 4.0 * mr.speeds[15].comp1x[1];
    }
    synth_classify(&mr);
    rbs_analysis_events(&mr);
    assert_true(E[RBS_EV_BIFURCATION].value == mr.speeds[15].speed);
    assert_true(isnan(E[RBS_EV_OIL_WHIRL].value));
    assert_true(strlen(E[RBS_EV_OIL_WHIRL].reason) > 10);
    synth_free(&mr);
}

/* Everything absent: every event NAN with a reason (not a number, not an empty string). */
static void test_events_absent(void **state)
{
    (void)state;
    rbs_method_result mr;
    const size_t n = 9;
    synth_make(&mr, n, 90.0, 10.0);
    for (size_t i = 0; i < n; i++)
        mr.speeds[i].comp1x[0] = 0.01 + 0.003 * (double)i; /* rising: peak at the end of the range */
    synth_classify(&mr);
    rbs_analysis_events(&mr); /* no modes: linear analysis not run */
    for (int e = 0; e < RBS_NEVENTS; e++) {
        if (!isnan(mr.events[e].value))
            fail_msg("event %s = %g, expected absent", rbs_event_key(e), mr.events[e].value);
        assert_true(strlen(mr.events[e].reason) > 10);
        assert_true(strlen(mr.events[e].rule) > 20);
    }
    assert_true(isnan(mr.linear_critical));
    assert_non_null(strstr(mr.events[RBS_EV_CRITICAL].reason, "edge"));
    /* modes that stay stable, then modes unstable from the first speed */
    mr.modes = calloc(n, sizeof *mr.modes);
    assert_non_null(mr.modes);
    for (size_t i = 0; i < n; i++) {
        mr.modes[i].speed = mr.speeds[i].speed;
        mr.modes[i].max_re = -50.0 + 3.0 * (double)i;
        mr.modes[i].unbalance_y1 = 0.1 * (double)i; /* monotonic: no interior peak */
    }
    rbs_analysis_events(&mr);
    assert_true(isnan(mr.events[RBS_EV_STABILITY].value));
    assert_true(strlen(mr.events[RBS_EV_STABILITY].reason) > 10);
    assert_true(isnan(mr.linear_critical));
    for (size_t i = 0; i < n; i++)
        mr.modes[i].max_re = 2.5 - 0.1 * (double)i;
    rbs_analysis_events(&mr);
    assert_true(mr.events[RBS_EV_STABILITY].value == mr.speeds[0].speed);
    /* no period-1 speed at all */
    for (size_t i = 0; i < n; i++) {
        mr.speeds[i].outcome = RBS_OUTCOME_CONTACT;
        mr.speeds[i].motion = RBS_MOTION_CONTACT;
    }
    rbs_analysis_events(&mr);
    assert_true(isnan(mr.events[RBS_EV_CRITICAL].value));
    assert_true(isnan(mr.events[RBS_EV_BIFURCATION].value));
    assert_true(strlen(mr.events[RBS_EV_CRITICAL].reason) > 10);
    synth_free(&mr);
}

/* ---- periodic windows, dominant line, threshold sensitivity (rbs_analysis_windows / _threshold_case) ---- */

/* Speed s gets m clusters visited in turn (m = 1: one point), cluster j at c_j, each visit v offset in
 * x1 by drift·v and by a deterministic ±noise in y1 (so |P(k+m) − P(k)| = max(drift, 2 noise) exactly). */
static void set_clusters(rbs_speed_result *s, size_t np, int m, double drift, double noise)
{
    free(s->poincare);
    s->n_poincare = np;
    s->poincare = test_doubles(np * RBS_NPC);
    for (size_t k = 0; k < np; k++) {
        const size_t j = k % (size_t)m, v = k / (size_t)m;
        double *p = s->poincare + k * RBS_NPC;
        for (int q = 0; q < RBS_NPC; q++)
            p[q] = 0.31 * cos(2.1 * (double)j + 0.7 * q) + 0.02 * q;
        p[0] += drift * (double)v;
        p[1] += (v % 2 ? noise : -noise);
    }
}

static void set_torus(rbs_speed_result *s, size_t np)
{
    free(s->poincare);
    s->n_poincare = np;
    s->poincare = test_doubles(np * RBS_NPC);
    fill_torus(s->poincare, np, (sqrt(5.0) - 1.0) / 2.0, 0.0);
}

/* A line spectrum: order step 1/150, 451 bins, lines (order bin, amplitude). */
static void set_spectrum(rbs_speed_result *s, const size_t *bin, const double *amp, size_t nl)
{
    free(s->spectrum_y2);
    s->n_spectrum = 451;
    s->spectrum_y2 = test_doubles(451);
    for (size_t k = 0; k < 451; k++)
        s->spectrum_y2[k] = 1e-4 / (1.0 + (double)k);
    for (size_t i = 0; i < nl; i++)
        s->spectrum_y2[bin[i]] = amp[i];
}

static void free_spectra(rbs_method_result *mr)
{
    for (size_t i = 0; i < mr->n_speeds; i++)
        free(mr->speeds[i].spectrum_y2);
}

/* Grid (classes by construction): 0-3 period-1, 4-7 torus, 8-10 period-3, 11-13 torus, 14 period-1,
 * 15 torus, 16 period-2, 17 contact, 18 torus, 19 period-3 (at the end). Windows: 8-10 (period 3, strictly
 * inside the torus stretch) and 14 (period-1 re-entry); 16 is next to a contact, 19 at the sweep's end,
 * 0-3 below the first irregular speed: none of them is a window. */
static void test_windows_constructed(void **state)
{
    (void)state;
    rbs_method_result mr;
    const size_t n = 20;
    const double w0 = 611.3, h = 13.7, step = 1.0 / 150.0;
    synth_make(&mr, n, w0, h);
    for (size_t i = 0; i < n; i++) {
        rbs_speed_result *s = &mr.speeds[i];
        if ((i >= 4 && i <= 7) || (i >= 11 && i <= 13) || i == 15 || i == 18)
            set_torus(s, 150);
        else if ((i >= 8 && i <= 10) || i == 19)
            set_clusters(s, 150, 3, 0.0, 1.7e-4 + 1e-5 * (double)i);
        else if (i == 16)
            set_clusters(s, 150, 2, 0.0, 1e-4);
        else
            set_clusters(s, 150, 1, 0.0, 2.3e-5);
    }
    mr.speeds[17].outcome = RBS_OUTCOME_CONTACT;
    const size_t lb[3] = {2, 50, 150};
    const double la[3] = {0.93, 0.357, 0.21}; /* bin 2 is order 0.013 < RBS_LINE_MIN_ORDER: not a line */
    set_spectrum(&mr.speeds[8], lb, la, 3);
    synth_classify(&mr);
    mr.speeds[17].motion = RBS_MOTION_CONTACT;
    for (size_t i = 8; i <= 10; i++)
        assert_int_equal(mr.speeds[i].period, 3);
    assert_int_equal(mr.speeds[4].motion, RBS_MOTION_QUASI);
    rbs_periodic_window w[4];
    assert_int_equal(rbs_analysis_windows(&mr, RBS_PERIOD_TOL, step, w, 4), 2);
    assert_true(w[0].start == mr.speeds[8].speed && w[0].stop == mr.speeds[10].speed);
    assert_int_equal(w[0].period, 3);
    assert_int_equal(w[0].period_max, 3);
    assert_int_equal(w[0].n_speeds, 3);
    assert_true(w[0].below == mr.speeds[7].speed && w[0].above == mr.speeds[11].speed);
    assert_int_equal(w[0].distinct, 3);
    /* return distance: 2 × the largest noise of the three speeds (speed 10: 1.8e-4) */
    assert_double_equal(w[0].return_max, 2.0 * (1.7e-4 + 1e-4), 1e-15);
    assert_double_equal(w[0].spread_below, own_spread(mr.speeds[7].poincare, 150), 0.0);
    assert_double_equal(w[0].line_order, 50.0 * step, 1e-15);
    assert_double_equal(w[0].line_amp, 0.357, 0.0);
    assert_true(w[1].start == mr.speeds[14].speed && w[1].stop == w[1].start);
    assert_int_equal(w[1].period, 1);
    assert_int_equal(w[1].distinct, 1);
    assert_true(isnan(w[1].line_order)); /* no spectrum stored at that speed */
    /* cap: the count is still the number of windows */
    assert_int_equal(rbs_analysis_windows(&mr, RBS_PERIOD_TOL, step, w, 1), 2);
    /* the contact speed turned into a torus speed: 16 (period-2) becomes a window too */
    mr.speeds[17].outcome = RBS_OUTCOME_OK;
    set_torus(&mr.speeds[17], 150);
    synth_classify(&mr);
    assert_int_equal(rbs_analysis_windows(&mr, RBS_PERIOD_TOL, step, w, 4), 3);
    assert_int_equal(w[2].period, 2);
    assert_true(w[2].start == mr.speeds[16].speed);
    /* two adjacent periodic speeds of different periods make one window with period 2..3 */
    set_clusters(&mr.speeds[15], 150, 2, 0.0, 1e-4);
    synth_classify(&mr);
    assert_int_equal(rbs_analysis_windows(&mr, RBS_PERIOD_TOL, step, w, 4), 2);
    assert_true(w[1].start == mr.speeds[14].speed && w[1].stop == mr.speeds[16].speed);
    assert_int_equal(w[1].period, 1);
    assert_int_equal(w[1].period_max, 2);
    /* nothing to find: no speeds, all period-1 */
    assert_int_equal(rbs_analysis_windows(NULL, RBS_PERIOD_TOL, step, w, 4), 0);
    free_spectra(&mr);
    synth_free(&mr);
}

static void test_dominant_line_and_distinct(void **state)
{
    (void)state;
    rbs_speed_result s;
    memset(&s, 0, sizeof s);
    double a = 0.0;
    assert_true(isnan(rbs_analysis_dominant_line(&s, 1, 0.01, &a)) && isnan(a));
    const size_t lb[2] = {56, 150};
    const double la[2] = {0.467, 0.0056}; /* the VP whirl of pump-default: 0.373× dominates the 1× */
    set_spectrum(&s, lb, la, 2);
    assert_double_equal(rbs_analysis_dominant_line(&s, 1, 1.0 / 150.0, &a), 56.0 / 150.0, 1e-15);
    assert_double_equal(a, 0.467, 0.0);
    assert_true(isnan(rbs_analysis_dominant_line(&s, 1, 0.0, &a)));
    assert_true(isnan(rbs_analysis_dominant_line(&s, 0, 1.0 / 150.0, NULL))); /* no Y1 spectrum */
    free(s.spectrum_y2);
    /* distinct points: 5 clusters 0.2 apart, each 3e-4 wide */
    double P[40 * RBS_NPC];
    for (size_t k = 0; k < 40; k++)
        for (int q = 0; q < RBS_NPC; q++)
            P[k * RBS_NPC + q] = 0.2 * (double)(k % 5) + (q == 1 ? 3e-4 * (double)(k % 2) : 0.0);
    assert_int_equal(rbs_analysis_distinct_points(P, 40, RBS_NPC, 1e-3), 5);
    assert_int_equal(rbs_analysis_distinct_points(P, 40, RBS_NPC, 1e-4), 10); /* tol below the width */
    assert_int_equal(rbs_analysis_distinct_points(P, 0, RBS_NPC, 1e-3), 0);
}

/* Sensitivity on a constructed sweep. Disk spreads: 0-5 period-1 (2.3e-5), 6: 0.7e-3, 7: 1.5e-3, 8-14 a
 * torus; speeds 10-12 are period-3 clusters drifting 1.4e-3 per visit (period-3 only when the return
 * tolerance exceeds 1.4e-3), bounded by torus speeds 9 and 13. Oil-whirl candidates at 7 and 11.
 * Expected by construction:
 *   factor   bifurcation  oil whirl  windows
 *   0.5      6            7          none
 *   1        7            11         none
 *   2        8            11         10-12 (period 3) */
static void test_threshold_sensitivity(void **state)
{
    (void)state;
    rbs_method_result mr;
    synth_make(&mr, 15, 402.9, 10.3);
    const size_t n = mr.n_speeds;
    const double w0 = mr.speeds[0].speed, h = mr.speeds[1].speed - w0;
    for (size_t i = 0; i < n; i++) {
        const double d = mr.speeds[i].speed - (w0 + 2.4 * h);
        mr.speeds[i].comp1x[0] = 0.3 - 1e-4 * d * d; /* interior peak among period-1 speeds 0..5 */
    }
    set_clusters(&mr.speeds[6], 40, 1, 0.0, 0.35e-3);
    set_clusters(&mr.speeds[7], 40, 1, 0.0, 0.75e-3);
    for (size_t i = 8; i < n; i++)
        if (i >= 10 && i <= 12)
            set_clusters(&mr.speeds[i], 150, 3, 1.4e-3, 0.0);
        else
            set_torus(&mr.speeds[i], 150);
    const size_t wi[2] = {7, 11};
    for (size_t k = 0; k < 2; k++) {
        mr.speeds[wi[k]].comp1x[1] = 0.01;
        mr.speeds[wi[k]].comp_half[1] = 0.07;
        mr.speeds[wi[k]].amplitude[3] = 0.61;
    }
    synth_classify(&mr);
    rbs_analysis_events(&mr);
    const rbs_event *E = mr.events;
    assert_true(E[RBS_EV_BIFURCATION].value == mr.speeds[7].speed);
    assert_true(E[RBS_EV_OIL_WHIRL].value == mr.speeds[11].speed);
    const double crit = E[RBS_EV_CRITICAL].value;
    assert_true(crit > mr.speeds[1].speed && crit < mr.speeds[4].speed);
    int motion[15];
    for (size_t i = 0; i < n; i++)
        motion[i] = mr.speeds[i].motion;
    rbs_threshold_case T;
    /* factor 1 reproduces the events */
    assert_int_equal(rbs_analysis_threshold_case(&mr, 1.0 / 150.0, 1.0, &T), RBS_OK);
    for (int e = 0; e < RBS_NEVENTS; e++)
        if (!(T.events[e] == E[e].value || (isnan(T.events[e]) && isnan(E[e].value))))
            fail_msg("event %d: factor 1 gives %g, the events %g", e, T.events[e], E[e].value);
    assert_int_equal(T.n_windows, 0);
    assert_double_equal(T.threshold, RBS_BIF_SPREAD, 0.0);
    assert_true(isnan(T.coastdown_return)); /* no coast-down */
    /* halved */
    assert_int_equal(rbs_analysis_threshold_case(&mr, 1.0 / 150.0, 0.5, &T), RBS_OK);
    assert_double_equal(T.threshold, 0.5e-3, 0.0);
    assert_true(T.events[RBS_EV_BIFURCATION] == mr.speeds[6].speed);
    assert_true(T.events[RBS_EV_OIL_WHIRL] == mr.speeds[7].speed);
    assert_true(T.events[RBS_EV_CRITICAL] == crit); /* speeds 0..5 stay period-1 */
    assert_int_equal(T.n_windows, 0);
    /* doubled */
    assert_int_equal(rbs_analysis_threshold_case(&mr, 1.0 / 150.0, 2.0, &T), RBS_OK);
    assert_true(T.events[RBS_EV_BIFURCATION] == mr.speeds[8].speed);
    assert_true(T.events[RBS_EV_OIL_WHIRL] == mr.speeds[11].speed);
    assert_int_equal(T.n_windows, 1);
    assert_true(T.windows[0].start == mr.speeds[10].speed && T.windows[0].stop == mr.speeds[12].speed);
    assert_int_equal(T.windows[0].period, 3);
    /* the method's own classification is untouched */
    for (size_t i = 0; i < n; i++)
        assert_int_equal(mr.speeds[i].motion, motion[i]);
    /* annotate: both cases stored, the windows at the nominal tolerance */
    assert_int_equal(rbs_analysis_annotate(&mr, 1.0 / 150.0), RBS_OK);
    assert_int_equal(mr.annotated, 1);
    assert_int_equal(mr.n_windows, 0);
    assert_double_equal(mr.sensitivity[0].threshold, 0.5e-3, 0.0);
    assert_double_equal(mr.sensitivity[1].threshold, 2e-3, 0.0);
    assert_int_equal(mr.sensitivity[1].n_windows, 1);
    assert_true(isnan(mr.whirl_line_order)); /* no spectrum at the whirl speed */
    /* with a spectrum at the whirl speed the evidence states the dominant line */
    const size_t lb[2] = {56, 77};
    const double la[2] = {0.467, 0.1485};
    set_spectrum(&mr.speeds[11], lb, la, 2);
    rbs_analysis_events(&mr);
    assert_int_equal(rbs_analysis_annotate(&mr, 1.0 / 150.0), RBS_OK);
    assert_double_equal(mr.whirl_line_order, 56.0 / 150.0, 1e-15);
    assert_double_equal(mr.whirl_line_amp, 0.467, 0.0);
    assert_non_null(strstr(mr.events[RBS_EV_OIL_WHIRL].evidence, "strongest journal Y2 line 0.467 c at 0.373×"));
    assert_non_null(strstr(mr.events[RBS_EV_OIL_WHIRL].evidence, "outside the 0.40–0.60× band"));
    free_spectra(&mr);
    synth_free(&mr);
}

/* Full-spectrum whirl: signals x + iy built from a forward 1x circle, a sub-synchronous ellipse at 0.42x
 * (forward) or one traversed backward (y = -b sin: the larger line at -0.42x), through rbs_spectrum_full;
 * the tracker orders the speeds (stored descending), counts directions and ranges, and drops a line that is
 * not significant (below 5 % of 1x) and speeds without a full spectrum. */
static void fill_full(rbs_spectrum *sp, rbs_speed_result *s, double r1, double a, double b, unsigned k)
{
    const size_t R = 150, n = R * SPR, nb = 3 * R + 1;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    assert_non_null(x);
    assert_non_null(y);
    for (size_t j = 0; j < n; j++) {
        const double t1 = 2.0 * M_PI * (double)(R * j % n) / (double)n, t2 = 2.0 * M_PI * (double)(k * j % n) / (double)n;
        x[j] = r1 * cos(t1) + a * cos(t2 + 0.3);
        y[j] = r1 * sin(t1) + b * sin(t2 + 0.3);
    }
    s->n_spectrum = nb;
    s->n_fullspec = 2 * nb - 1;
    s->fullspec_disk = calloc(s->n_fullspec, sizeof(double));
    s->fullspec_journal = calloc(s->n_fullspec, sizeof(double));
    assert_non_null(s->fullspec_disk);
    rbs_spectrum_full(sp, x, y, nb - 1, s->fullspec_journal);
    free(x);
    free(y);
}

static void test_full_whirl_track(void **state)
{
    (void)state;
    rbs_spectrum *sp = NULL;
    assert_int_equal(rbs_spectrum_new(&sp, 150 * SPR, NULL), RBS_OK);
    rbs_speed_result S[5];
    memset(S, 0, sizeof S);
    const double step = 1.0 / 150.0;
    /* stored descending, as a coast-down would be: 1490 backward 0.42x, 1290 forward 0.45x, 1090 forward
     * 0.40x, 890 a 0.42x line below 5 % of 1x, 690 no full spectrum */
    S[0].speed = 1490; fill_full(sp, &S[0], 0.2385, 0.0731, -0.3127, 63); /* y = -b sin: backward */
    S[1].speed = 1290; fill_full(sp, &S[1], 0.2385, 0.4127, 0.1906, 68);
    S[2].speed = 1090; fill_full(sp, &S[2], 0.2385, 0.2210, 0.1030, 60);
    S[3].speed = 890;  fill_full(sp, &S[3], 0.2385, 0.0081, 0.0040, 63);
    S[4].speed = 690;
    double a;
    const double o0 = rbs_analysis_full_whirl(&S[0], 1, step, &a);
    assert_double_equal(o0, -63.0 * step, 1e-12);
    assert_double_equal(a, (0.3127 + 0.0731) / 2, 1e-12);
    assert_double_equal(rbs_analysis_full_whirl(&S[1], 1, step, &a), 68.0 * step, 1e-12);
    assert_double_equal(a, (0.4127 + 0.1906) / 2, 1e-12);
    assert_true(isnan(rbs_analysis_full_whirl(&S[3], 1, step, &a)) && isnan(a)); /* 0.0061 < 5 % of 0.2385 */
    assert_true(isnan(rbs_analysis_full_whirl(&S[4], 1, step, &a)));
    assert_true(isnan(rbs_analysis_full_whirl(&S[1], 1, 0.0, &a)));
    assert_true(isnan(rbs_analysis_full_whirl(&S[1], 0, step, &a))); /* the disk's spectrum is all zero */
    rbs_method_result m;
    memset(&m, 0, sizeof m);
    m.speeds = S;
    m.n_speeds = 5;
    rbs_whirl_track t;
    rbs_analysis_whirl_track(&m, 1, step, &t);
    assert_int_equal(t.n_speeds, 4);
    assert_int_equal(t.n_forward, 2);
    assert_int_equal(t.n_backward, 1);
    assert_double_equal(t.first_speed, 1090, 0);
    assert_double_equal(t.first_ratio, 60.0 * step, 1e-12);
    assert_int_equal(t.first_dir, 1);
    assert_double_equal(t.last_speed, 1490, 0);
    assert_int_equal(t.last_dir, -1);
    assert_double_equal(t.fwd_min, 60.0 * step, 1e-12);
    assert_double_equal(t.fwd_max, 68.0 * step, 1e-12);
    assert_double_equal(t.bwd_min, 63.0 * step, 1e-12);
    rbs_analysis_whirl_track(NULL, 1, step, &t);
    assert_int_equal(t.n_speeds, 0);
    assert_true(isnan(t.first_speed));
    for (int i = 0; i < 4; i++) {
        free(S[i].fullspec_disk);
        free(S[i].fullspec_journal);
    }
    rbs_spectrum_free(sp);
}

/* The seal's mean whirl-frequency ratio over a speed range: the finite values inside [lo, hi] only (ends
 * included), NAN and 0 speeds when none. */
static void test_seal_wfr_mean(void **state)
{
    (void)state;
    rbs_speed_result S[5];
    memset(S, 0, sizeof S);
    const double sp[5] = {400, 471.2, 550, 628.3, 700}, w[5] = {0.9, 0.3127, 0.2981, NAN, 0.1};
    for (int i = 0; i < 5; i++) {
        S[i].speed = sp[i];
        S[i].lin_seal[5] = w[i];
    }
    rbs_method_result m;
    memset(&m, 0, sizeof m);
    m.speeds = S;
    m.n_speeds = 5;
    unsigned n = 99;
    assert_double_equal(rbs_analysis_seal_wfr_mean(&m, 471.2, 628.3, &n), (0.3127 + 0.2981) / 2, 1e-15);
    assert_int_equal(n, 2);
    assert_true(isnan(rbs_analysis_seal_wfr_mean(&m, 800, 900, &n)));
    assert_int_equal(n, 0);
    assert_true(isnan(rbs_analysis_seal_wfr_mean(NULL, 0, 1e5, NULL)));
}

/* The linearised rotor's unstable ranges (issue 23): runs of max_re > 0 widened to the interpolated zero of
 * max_re; a run to the sweep's end stops there; speeds without a finite max_re are stable; no modes: none. */
static void test_unstable_ranges(void **state)
{
    (void)state;
    enum { N = 9 };
    rbs_speed_result S[N];
    rbs_modes M[N];
    memset(S, 0, sizeof S);
    memset(M, 0, sizeof M);
    const double re[N] = {-3.1, -1.2, 0.6, 2.2, -0.4, NAN, -2.0, 0.7, 1.9};
    for (int i = 0; i < N; i++) {
        S[i].speed = 300.0 + 20.0 * i;
        M[i].max_re = re[i];
    }
    rbs_method_result m;
    memset(&m, 0, sizeof m);
    m.speeds = S;
    m.modes = M;
    m.n_speeds = N;
    double lo[4], hi[4];
    assert_int_equal(rbs_analysis_unstable_ranges(&m, lo, hi, 4), 2);
    assert_double_equal(lo[0], 320.0 + 20.0 * 1.2 / 1.8, 1e-12);   /* -1.2 at 320, 0.6 at 340 */
    assert_double_equal(hi[0], 360.0 + 20.0 * 2.2 / 2.6, 1e-12);   /* 2.2 at 360, -0.4 at 380 */
    assert_double_equal(lo[1], 420.0 + 20.0 * 2.0 / 2.7, 1e-12);   /* -2.0 at 420, 0.7 at 440 */
    assert_double_equal(hi[1], 460.0, 0);                          /* to the sweep's end */
    assert_int_equal(rbs_analysis_unstable_ranges(&m, lo, hi, 1), 2); /* counted beyond cap */
    M[0].max_re = 0.25; /* unstable from the first speed */
    assert_int_equal(rbs_analysis_unstable_ranges(&m, lo, hi, 4), 3);
    assert_double_equal(lo[0], 300.0, 0);
    assert_double_equal(hi[0], 300.0 + 20.0 * 0.25 / 1.45, 1e-12);
    m.modes = NULL;
    assert_int_equal(rbs_analysis_unstable_ranges(&m, lo, hi, 4), 0);
    assert_int_equal(rbs_analysis_unstable_ranges(NULL, lo, hi, 4), 0);
}

/* The 8 coefficients at an operating speed (issue 23): coefficients linear in speed are reproduced exactly
 * between swept speeds (out of order, one speed without values skipped), a swept speed is taken as is, a speed
 * beyond the values takes the nearest side; the seal's isotropic form; nothing stored: 0 and NAN. */
static void test_coeffs_at(void **state)
{
    (void)state;
    rbs_speed_result S[5];
    memset(S, 0, sizeof S);
    const double sp[5] = {610.0, 470.0, 540.0, 680.0, 750.0};
    for (int i = 0; i < 5; i++) {
        const double w = sp[i];
        S[i].speed = w;
        for (int q = 0; q < 4; q++) {
            S[i].lin_brg2_k[q] = 2.385e6 + 1.173e4 * (q + 1) * w;
            S[i].lin_brg2_c[q] = 4.417e4 - 13.9 * (q + 2) * w;
            S[i].lin_brg3_k[q] = NAN;
            S[i].lin_brg3_c[q] = NAN;
        }
        S[i].lin_seal[0] = 9.871e5 - 77.3 * w;
        S[i].lin_seal[1] = 3.1e2 * w;
        S[i].lin_seal[2] = 3.93e3;
        S[i].lin_seal[3] = 1.37 * w;
    }
    for (int q = 0; q < 4; q++) /* 680 rad/s has no bearing-2 values: 610..750 bracket 659.7 */
        S[3].lin_brg2_k[q] = NAN;
    rbs_method_result m;
    memset(&m, 0, sizeof m);
    m.speeds = S;
    m.n_speeds = 5;
    double k[4], c[4], lo, hi;
    const double v = 659.7;
    assert_int_equal(rbs_analysis_coeffs_at(&m, v, 1, k, c, &lo, &hi), 1);
    assert_double_equal(lo, 610.0, 0);
    assert_double_equal(hi, 750.0, 0);
    for (int q = 0; q < 4; q++) {
        assert_double_equal(k[q], 2.385e6 + 1.173e4 * (q + 1) * v, 1e-6);
        assert_double_equal(c[q], 4.417e4 - 13.9 * (q + 2) * v, 1e-8);
    }
    assert_int_equal(rbs_analysis_coeffs_at(&m, 540.0, 1, k, c, &lo, &hi), 1); /* a swept speed */
    assert_true(lo == 540.0 && hi == 540.0);
    assert_double_equal(k[2], 2.385e6 + 1.173e4 * 3 * 540.0, 0);
    assert_int_equal(rbs_analysis_coeffs_at(&m, 900.0, 1, k, c, &lo, &hi), 1); /* beyond: the nearest side */
    assert_true(lo == 750.0 && hi == 750.0);
    assert_int_equal(rbs_analysis_coeffs_at(&m, 500.0, 0, k, c, &lo, &hi), 1); /* the seal, isotropic */
    assert_double_equal(k[0], 9.871e5 - 77.3 * 500.0, 1e-6);
    assert_double_equal(k[3], k[0], 0);
    assert_double_equal(k[1], 3.1e2 * 500.0, 1e-8);
    assert_double_equal(k[2], -k[1], 0);
    assert_double_equal(c[0], 3.93e3, 1e-9);
    assert_double_equal(c[2], -c[1], 0);
    assert_double_equal(c[1], 1.37 * 500.0, 1e-9);
    assert_int_equal(rbs_analysis_coeffs_at(&m, 500.0, 2, k, c, &lo, &hi), 0); /* bearing 3: none stored */
    assert_true(isnan(k[0]) && isnan(c[3]) && isnan(lo) && isnan(hi));
    assert_int_equal(rbs_analysis_coeffs_at(&m, 500.0, 3, k, c, &lo, &hi), 0);
    assert_int_equal(rbs_analysis_coeffs_at(NULL, 500.0, 1, k, c, &lo, &hi), 0);
}

/* the speeds walked in ascending order whatever their storage order; NaN speeds and repeats skipped */
static void test_next_speed(void **st)
{
    (void)st;
    rbs_speed_result sp[6];
    memset(sp, 0, sizeof sp);
    const double v[6] = {352.75, NAN, 101.25, 238.5, 101.25, -INFINITY};
    for (int i = 0; i < 6; i++)
        sp[i].speed = v[i];
    rbs_method_result m;
    memset(&m, 0, sizeof m);
    m.speeds = sp;
    m.n_speeds = 6;
    const rbs_speed_result *s = rbs_analysis_next_speed(&m, -INFINITY);
    assert_ptr_equal(s, &sp[2]); /* the first of two equal speeds */
    s = rbs_analysis_next_speed(&m, s->speed);
    assert_ptr_equal(s, &sp[3]);
    s = rbs_analysis_next_speed(&m, s->speed);
    assert_ptr_equal(s, &sp[0]);
    assert_null(rbs_analysis_next_speed(&m, s->speed));
    assert_ptr_equal(rbs_analysis_next_speed(&m, 200.0), &sp[3]);
    assert_null(rbs_analysis_next_speed(NULL, -INFINITY));
    m.n_speeds = 0;
    assert_null(rbs_analysis_next_speed(&m, -INFINITY));
}

TEST_MAIN(
          cmocka_unit_test(test_next_speed),
          cmocka_unit_test(test_unstable_ranges),
          cmocka_unit_test(test_coeffs_at),
          cmocka_unit_test(test_seal_wfr_mean),
          cmocka_unit_test(test_full_whirl_track),
          cmocka_unit_test(test_components_pure_1x),
          cmocka_unit_test(test_components_1x_plus_047),
          cmocka_unit_test(test_components_band_limits),
          cmocka_unit_test(test_motion_period1),
          cmocka_unit_test(test_motion_period_n),
          cmocka_unit_test(test_motion_quasi_periodic),
          cmocka_unit_test(test_motion_chaotic),
          cmocka_unit_test(test_motion_small_torus_not_period_n),
          cmocka_unit_test(test_regain_bracket),
          cmocka_unit_test(test_parabola_vertex),
          cmocka_unit_test(test_events_hand_built),
          cmocka_unit_test(test_events_absent),
          cmocka_unit_test(test_windows_constructed),
          cmocka_unit_test(test_dominant_line_and_distinct),
          cmocka_unit_test(test_threshold_sensitivity))
