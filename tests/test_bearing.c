/* test_bearing.c — independent verification of Capone's closed-form short-bearing force (doc/method.md §3.5).
 *
 * Reference: the short-bearing (Ocvirk) Reynolds equation with squeeze, half (Gümbel) film, integrated
 * numerically here. Derivation (θ from +X towards +Y, journal at X = c x, Y = c y, speed Ω, τ = Ωt):
 *   h = c H,  H = 1 − x cos θ − y sin θ
 *   ∂/∂z (h³ ∂p/∂z) = 6 μ (Ω ∂h/∂θ + 2 ∂h/∂t)   (short bearing: circumferential flow term dropped)
 *   ⇒ p = 3 μ (z² − lb²/4) (Ω ∂h/∂θ + 2 ∂h/∂t) / h³
 *   Ω ∂h/∂θ + 2 ∂h/∂t = c Ω [(x − 2y') sin θ − (y + 2x') cos θ] = −c Ω g(θ),
 *   g(θ) = (y + 2x') cos θ − (x − 2y') sin θ
 *   ∫ (z² − lb²/4) dz over [−lb/2, lb/2] = −lb³/6  ⇒  ∫ p dz = μ Ω lb³ g / (2 c² H³)
 * Half film: p kept only where p > 0, i.e. g > 0. Force on the journal F = −∫∫ p (cos θ, sin θ) Rb dθ dz
 *   = −(μ Ω Rb lb³ / (2 c²)) ∫_{g>0} g/H³ (cos θ, sin θ) dθ.
 * doc/method.md §3.5's scale sP = μ Ω Rb lb (Rb/c)² (lb/(2Rb))² = μ Ω Rb lb³ / (4 c²), so
 *   f = F/sP = −2 ∫_{g>0} g/H³ (cos θ, sin θ) dθ.
 * Static check of the constant 2 (x = ε, y = 0, x' = y' = 0 ⇒ g = −ε sin θ > 0 on (π, 2π)):
 *   fx = 2ε ∫_π^{2π} sin θ cos θ /(1 − ε cos θ)³ dθ = −2ε ∫_{−1}^{1} u/(1 − εu)³ du = −4ε²/(1−ε²)²,
 *   fy = 2ε ∫_π^{2π} sin² θ/(1 − ε cos θ)³ dθ = 2ε · π/(2(1−ε²)^{3/2}) = πε/(1−ε²)^{3/2},
 * using ∫_{−1}^{1} u/(1−εu)³ du = 2ε/(1−ε²)² and ∫_0^π sin²θ/(1−ε cos θ)³ dθ = π/(2(1−ε²)^{3/2}): exactly
 * the values of doc/method.md §3.5, so the constant is derived, not fitted.
 * The positive-pressure arc is found by root bracketing of g on a fine grid (bisection to round-off), then
 * integrated with adaptive 32-point Gauss–Legendre (nodes computed here by Newton on P_32). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "testutil.h"

#include "rbs/bearing.h"

/* ---- small deterministic RNG (splitmix64) ---- */
static uint64_t rng_state = 0x9e3779b97f4a7c15ull ^ 2385u;
static double urand(void) { return test_uniform(&rng_state); }
static double urange(double a, double b) { return a + (b - a) * urand(); }

/* ---- Gauss–Legendre nodes/weights on [−1, 1] ---- */
#define GLN 32
static double gl_x[GLN], gl_w[GLN];
static int gl_ready;
static void gl_init(void)
{
    if (gl_ready)
        return;
    for (int i = 0; i < GLN; i++) {
        double x = cos(M_PI * (i + 0.75) / (GLN + 0.5)), dp = 0.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= GLN; k++) {
                double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = GLN * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16)
                break;
        }
        gl_x[i] = x;
        gl_w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    gl_ready = 1;
}

typedef struct { double x, y, xp, yp; } state;

static double gfun(const state *s, double th)
{
    return (s->y + 2.0 * s->xp) * cos(th) - (s->x - 2.0 * s->yp) * sin(th);
}

/* integrand components: g/H³ cos θ, g/H³ sin θ (only called where g >= 0) */
static void integrand(const state *s, double th, double *cx, double *cy)
{
    const double H = 1.0 - s->x * cos(th) - s->y * sin(th);
    const double g = gfun(s, th);
    const double q = g / (H * H * H);
    *cx = q * cos(th);
    *cy = q * sin(th);
}

static void gl_panel(const state *s, double a, double b, double *ix, double *iy)
{
    const double m = 0.5 * (a + b), r = 0.5 * (b - a);
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < GLN; i++) {
        double cx, cy;
        integrand(s, m + r * gl_x[i], &cx, &cy);
        sx += gl_w[i] * cx;
        sy += gl_w[i] * cy;
    }
    *ix = r * sx;
    *iy = r * sy;
}

static void adapt(const state *s, double a, double b, double whole_x, double whole_y, double tol, int depth,
                  double *ix, double *iy)
{
    const double m = 0.5 * (a + b);
    double lx, ly, rx, ry;
    gl_panel(s, a, m, &lx, &ly);
    gl_panel(s, m, b, &rx, &ry);
    const double dx = lx + rx - whole_x, dy = ly + ry - whole_y;
    if ((fabs(dx) <= tol && fabs(dy) <= tol) || depth > 14) {
        *ix = lx + rx;
        *iy = ly + ry;
        return;
    }
    double ax, ay, bx, by;
    adapt(s, a, m, lx, ly, tol, depth + 1, &ax, &ay);
    adapt(s, m, b, rx, ry, tol, depth + 1, &bx, &by);
    *ix = ax + bx;
    *iy = ay + by;
}

/* Reference force by quadrature over the arc(s) where g > 0. */
static void reference_force(const state *s, double *fx, double *fy)
{
    gl_init();
    enum { NG = 720 };
    double roots[8];
    int nr = 0;
    const double off = 0.01234567; /* grid offset: no grid point on a symmetry axis */
    double t0 = off, g0 = gfun(s, t0);
    for (int k = 1; k <= NG; k++) {
        const double t1 = off + 2.0 * M_PI * k / NG, g1 = gfun(s, t1);
        if ((g0 < 0.0) != (g1 < 0.0) && nr < 8) {
            double lo = t0, hi = t1, glo = g0;
            for (int it = 0; it < 200 && hi - lo > 1e-16; it++) {
                const double mid = 0.5 * (lo + hi), gm = gfun(s, mid);
                if ((gm < 0.0) == (glo < 0.0))
                    lo = mid, glo = gm;
                else
                    hi = mid;
            }
            roots[nr++] = 0.5 * (lo + hi);
        }
        t0 = t1;
        g0 = g1;
    }
    double Ix = 0.0, Iy = 0.0;
    /* arcs between successive roots (cyclic) where g > 0 at the middle */
    for (int i = 0; i < nr; i++) {
        double a = roots[i], b = (i + 1 < nr) ? roots[i + 1] : roots[0] + 2.0 * M_PI;
        if (gfun(s, 0.5 * (a + b)) <= 0.0)
            continue;
        double wx, wy, ix, iy;
        gl_panel(s, a, b, &wx, &wy);
        adapt(s, a, b, wx, wy, 1e-14 * (fabs(wx) + fabs(wy) + 1e-300), 0, &ix, &iy);
        Ix += ix;
        Iy += iy;
    }
    *fx = -2.0 * Ix;
    *fy = -2.0 * Iy;
}

static double rel_err(double ax, double ay, double bx, double by)
{
    return hypot(ax - bx, ay - by) / fmax(hypot(bx, by), 1e-300);
}

/* 1. The quadrature reference reproduces the analytic static Ocvirk limit (so it is trustworthy). */
static void test_reference_static(void **st)
{
    (void)st;
    const double eps[] = {0.0137, 0.2385, 0.5, 0.6181, 0.8312, 0.9};
    for (size_t i = 0; i < sizeof eps / sizeof eps[0]; i++) {
        const double e = eps[i], u = 1.0 - e * e;
        state s = {e, 0.0, 0.0, 0.0};
        double fx, fy;
        reference_force(&s, &fx, &fy);
        const double ex = -4.0 * e * e / (u * u), ey = M_PI * e / pow(u, 1.5);
        if (rel_err(fx, fy, ex, ey) > 1e-12)
            fail_msg("quadrature static eps %g: (%.15g, %.15g) vs analytic (%.15g, %.15g)", e, fx, fy, ex, ey);
    }
}

/* 2. Static Ocvirk limits of the closed form, several ε, also rotated onto other axes. */
static void test_static_limits(void **st)
{
    (void)st;
    const double eps[] = {0.0137, 0.1, 0.2385, 0.5, 0.6181, 0.7713, 0.8312, 0.9, 0.97};
    for (size_t i = 0; i < sizeof eps / sizeof eps[0]; i++) {
        const double e = eps[i], u = 1.0 - e * e;
        const double ex = -4.0 * e * e / (u * u), ey = M_PI * e / pow(u, 1.5);
        double fx, fy;
        assert_int_equal(rbs_bearing_force_dimless(e, 0.0, 0.0, 0.0, &fx, &fy), 0);
        if (fabs(fx - ex) > 1e-13 * fabs(ex) || fabs(fy - ey) > 1e-13 * fabs(ey))
            fail_msg("static eps %g: (%.16g, %.16g) expected (%.16g, %.16g)", e, fx, fy, ex, ey);
        /* displaced along −Y (under a vertical load): radial −4ε²/(1−ε²)², tangential ahead in rotation */
        assert_int_equal(rbs_bearing_force_dimless(0.0, -e, 0.0, 0.0, &fx, &fy), 0);
        /* radial unit (0, −1), tangential (rotation +X→+Y) unit (1, 0) */
        if (fabs(fx - ey) > 1e-13 * fabs(ey) || fabs(fy + ex) > 1e-13 * fabs(ex) + 1e-300)
            fail_msg("static eps %g on −Y: (%.16g, %.16g) expected (%.16g, %.16g)", e, fx, fy, ey, -ex);
    }
}

/* 3. Closed form vs quadrature at >= 50 random dynamic states. */
static void test_vs_quadrature(void **st)
{
    (void)st;
    double worst = 0.0;
    int n = 0;
    for (int k = 0; k < 400; k++) {
        const double rho = (k < 200) ? 0.9 * sqrt(urand()) : urange(0.8, 0.9);
        const double ang = urange(-M_PI, M_PI);
        state s = {rho * cos(ang), rho * sin(ang), 0.0, 0.0};
        /* velocities of both signs, from slow squeeze to whirl dominated */
        const double vmag = (k % 3 == 0) ? urange(0.0, 0.05) : (k % 3 == 1) ? urange(0.0, 0.6) : urange(0.0, 3.0);
        const double vang = urange(-M_PI, M_PI);
        s.xp = vmag * cos(vang);
        s.yp = vmag * sin(vang);
        double fx, fy, rx, ry;
        assert_int_equal(rbs_bearing_force_dimless(s.x, s.y, s.xp, s.yp, &fx, &fy), 0);
        reference_force(&s, &rx, &ry);
        const double e = rel_err(fx, fy, rx, ry);
        if (!(e < 1e-8))
            fail_msg("state (%.6g, %.6g, %.6g, %.6g): closed (%.15g, %.15g) quadrature (%.15g, %.15g) rel %.3g",
                     s.x, s.y, s.xp, s.yp, fx, fy, rx, ry, e);
        worst = fmax(worst, e);
        n++;
    }
    printf("bearing: Capone closed form vs Ocvirk half-film quadrature, %d random states (rho <= 0.9): "
           "max relative error %.3g\n", n, worst);
}

/* 4. α edge cases: y + 2x' = 0 with x − 2y' of both signs; x − 2y' = 0; both zero. */
static void test_alpha_edges(void **st)
{
    (void)st;
    const state cases[] = {
        {0.4137, 0.2385, -0.11925, 0.0713},   /* y + 2x' = 0, x − 2y' > 0 */
        {-0.3571, 0.2385, -0.11925, 0.0713},  /* y + 2x' = 0, x − 2y' < 0 */
        {0.6213, -0.4417, 0.22085, -0.1931},  /* y + 2x' = 0, x − 2y' > 0 */
        {0.2385, 0.3719, 0.0531, 0.11925},    /* x − 2y' = 0, y + 2x' > 0 */
        {0.2385, -0.5719, 0.0531, 0.11925},   /* x − 2y' = 0, y + 2x' < 0 */
        {0.0, 0.6131, -0.30655 + 0.4, 0.0},   /* x − 2y' = 0 with x = 0 */
        {0.5, 0.0, 0.0, 0.0},                 /* static: y + 2x' = 0 */
        {-0.7123, 0.0, 0.0, 0.0},             /* static, negative x */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const state s = cases[i];
        double fx, fy, rx, ry;
        assert_int_equal(rbs_bearing_force_dimless(s.x, s.y, s.xp, s.yp, &fx, &fy), 0);
        reference_force(&s, &rx, &ry);
        if (!(rel_err(fx, fy, rx, ry) < 1e-10) || !isfinite(fx) || !isfinite(fy))
            fail_msg("edge case %zu (%g, %g, %g, %g): closed (%.15g, %.15g) quadrature (%.15g, %.15g)", i, s.x, s.y,
                     s.xp, s.yp, fx, fy, rx, ry);
        /* continuity across the edge: a tiny perturbation of y + 2x' does not jump */
        double gx, gy;
        rbs_bearing_force_dimless(s.x, s.y, s.xp + 1e-12, s.yp, &gx, &gy);
        if (rel_err(gx, gy, fx, fy) > 1e-9)
            fail_msg("edge case %zu discontinuous: (%.15g, %.15g) vs (%.15g, %.15g)", i, gx, gy, fx, fy);
        rbs_bearing_force_dimless(s.x, s.y, s.xp - 1e-12, s.yp, &gx, &gy);
        if (rel_err(gx, gy, fx, fy) > 1e-9)
            fail_msg("edge case %zu discontinuous (−): (%.15g, %.15g) vs (%.15g, %.15g)", i, gx, gy, fx, fy);
    }
    /* both zero: wedge and squeeze cancel, no pressure, no force */
    double fx = 1, fy = 1;
    assert_int_equal(rbs_bearing_force_dimless(0.3127, -0.2385, 0.11925, 0.15635, &fx, &fy), 0);
    assert_true(fabs(fx) < 1e-12 && fabs(fy) < 1e-12);
}

/* 5. Rotational covariance: rotating position and velocity by β rotates the force by β. */
static void test_rotation(void **st)
{
    (void)st;
    for (int k = 0; k < 60; k++) {
        const double rho = 0.88 * sqrt(urand()), a = urange(-M_PI, M_PI);
        const double x = rho * cos(a), y = rho * sin(a), xp = urange(-0.7, 0.7), yp = urange(-0.7, 0.7);
        double fx, fy;
        rbs_bearing_force_dimless(x, y, xp, yp, &fx, &fy);
        const double betas[] = {0.3719, -1.2385, 2.7183, M_PI / 2, M_PI};
        for (size_t b = 0; b < sizeof betas / sizeof betas[0]; b++) {
            const double cb = cos(betas[b]), sb = sin(betas[b]);
            double gx, gy;
            rbs_bearing_force_dimless(cb * x - sb * y, sb * x + cb * y, cb * xp - sb * yp, sb * xp + cb * yp, &gx, &gy);
            const double ex = cb * fx - sb * fy, ey = sb * fx + cb * fy;
            if (rel_err(gx, gy, ex, ey) > 1e-12)
                fail_msg("rotation by %g at (%g, %g, %g, %g): (%.15g, %.15g) expected (%.15g, %.15g)", betas[b], x, y,
                         xp, yp, gx, gy, ex, ey);
        }
    }
}

/* 6. Contact at ρ >= 1; finite, growing force as ρ → 1. */
static void test_contact(void **st)
{
    (void)st;
    double fx = 7, fy = 7;
    assert_int_equal(rbs_bearing_force_dimless(1.0, 0.0, 0.0, 0.0, &fx, &fy), 1);
    assert_true(fx == 0.0 && fy == 0.0);
    assert_int_equal(rbs_bearing_force_dimless(0.6, -0.8, 0.01, 0.02, &fx, &fy), 1); /* exactly ρ = 1 */
    assert_int_equal(rbs_bearing_force_dimless(0.9, 0.5, 0.0, 0.0, &fx, &fy), 1);
    assert_int_equal(rbs_bearing_force_dimless(-1.2385, 0.1, -0.3, 0.2, &fx, &fy), 1);
    assert_int_equal(rbs_bearing_force_dimless(NAN, 0.1, 0.0, 0.0, &fx, &fy), 1); /* not a film state */
    const double dir = 0.7319;
    double prev = 0.0;
    for (int k = 1; k <= 14; k++) {
        const double rho = 1.0 - pow(10.0, -0.5 * k);
        assert_int_equal(rbs_bearing_force_dimless(rho * cos(dir), rho * sin(dir), 0.0123, -0.0071, &fx, &fy), 0);
        const double m = hypot(fx, fy);
        if (!isfinite(m) || !(m > prev))
            fail_msg("rho %.15g: |f| = %g not finite or not growing (previous %g)", rho, m, prev);
        prev = m;
    }
}

/* 7. Dimensional wrapper: F = sP f with sP = μ Ω Rb lb³/(4c²) and the scaled arguments. */
static void test_dimensional(void **st)
{
    (void)st;
    const rbs_bearing_params b = {.radius = 0.02385, .length = 0.01713, .clearance = 0.873e-4, .viscosity = 0.0217};
    const double W = 417.3;
    const double sP = 0.0217 * W * 0.02385 * pow(0.01713, 3) / (4.0 * 0.873e-4 * 0.873e-4);
    assert_true(fabs(rbs_bearing_scale(&b, W) - sP) < 1e-13 * sP);
    const double X = 0.3713 * 0.873e-4, Y = -0.5119 * 0.873e-4, Xd = 0.0731 * 0.873e-4 * W, Yd = -0.1917 * 0.873e-4 * W;
    double Fx, Fy, fx, fy;
    assert_int_equal(rbs_bearing_force(&b, W, X, Y, Xd, Yd, &Fx, &Fy), 0);
    state s = {0.3713, -0.5119, 0.0731, -0.1917};
    reference_force(&s, &fx, &fy);
    if (rel_err(Fx, Fy, sP * fx, sP * fy) > 1e-10)
        fail_msg("dimensional force (%.12g, %.12g) vs sP*reference (%.12g, %.12g)", Fx, Fy, sP * fx, sP * fy);
    assert_int_equal(rbs_bearing_force(&b, W, 0.873e-4 * 1.0001, 0.0, 0.0, 0.0, &Fx, &Fy), 1);
}

/* 8. The closed form against its textbook transcription (doc/method.md §3.5 as printed: α from atan2, cos α
 * and sin α by the trigonometric functions, one division per quotient), written independently here: the
 * implementation's shared reciprocals change only the rounding. Where the bracket's three terms cancel
 * (|f| down to 1/60 of them at large |x'|, |y'|) any two roundings of the formula differ by more than
 * 1e-14 of |f|, so the difference is measured against the size of the terms,
 *   T = r/(1 − ρ²) · (3ρ (2 + |wG|)/(1 − ρ²) + |G| + 2|S|)   (|Δf| <= T · 1e-14; measured ~1e-15),
 * on a dense grid of positions (ρ up to 0.97) and velocities (|x'|, |y'| up to 2); the largest plain
 * |Δf|/|f| is printed as well. */
static void textbook_force(double x, double y, double xp, double yp, double *fx, double *fy, double *terms)
{
    const double al = atan2(y + 2.0 * xp, x - 2.0 * yp) - M_PI, ca = cos(al), sa = sin(al);
    const double rho2 = x * x + y * y, mag = sqrt((x - 2.0 * yp) * (x - 2.0 * yp) + (y + 2.0 * xp) * (y + 2.0 * xp));
    const double w = y * ca - x * sa, v = x * ca + y * sa;
    const double G = 2.0 / sqrt(1.0 - rho2) * (M_PI / 2.0 + atan(w / sqrt(1.0 - rho2)));
    const double V = (2.0 + w * G) / (1.0 - rho2);
    const double S = v / (1.0 - v * v);
    *fx = -mag / (1.0 - rho2) * (3.0 * x * V - sa * G - 2.0 * ca * S);
    *fy = -mag / (1.0 - rho2) * (3.0 * y * V + ca * G - 2.0 * sa * S);
    *terms = mag / (1.0 - rho2) * (3.0 * sqrt(rho2) * (2.0 + fabs(w * G)) / (1.0 - rho2) + fabs(G) + 2.0 * fabs(S));
}

static void test_vs_textbook(void **st)
{
    (void)st;
    double worst = 0.0, worst_rel = 0.0;
    long n = 0;
    const int NR = 23, NA = 29, NV = 13, NB = 17;
    for (int ir = 0; ir < NR; ir++) {
        const double rho = 0.97 * (ir + 0.2385) / NR;
        for (int ia = 0; ia < NA; ia++) {
            const double a = -M_PI + 2.0 * M_PI * (ia + 0.3719) / NA;
            const double x = rho * cos(a), y = rho * sin(a);
            for (int iv = 0; iv < NV; iv++) {
                const double vm = 2.0 * pow((iv + 0.5) / NV, 2.0);
                for (int ib = 0; ib < NB; ib++) {
                    const double b = -M_PI + 2.0 * M_PI * (ib + 0.6181) / NB;
                    const double xp = vm * cos(b), yp = vm * sin(b);
                    double fx, fy, tx, ty, T;
                    assert_int_equal(rbs_bearing_force_dimless(x, y, xp, yp, &fx, &fy), 0);
                    textbook_force(x, y, xp, yp, &tx, &ty, &T);
                    const double e = hypot(fx - tx, fy - ty) / T;
                    if (!(e < 1e-14))
                        fail_msg("state (%.17g, %.17g, %.17g, %.17g): (%.17g, %.17g) textbook (%.17g, %.17g), "
                                 "difference %.3g of the terms' size %.6g", x, y, xp, yp, fx, fy, tx, ty, e, T);
                    worst = fmax(worst, e);
                    worst_rel = fmax(worst_rel, rel_err(fx, fy, tx, ty));
                    n++;
                }
            }
        }
    }
    printf("bearing: closed form vs its textbook transcription, %ld states (rho <= 0.97, |x'|, |y'| <= 2): max "
           "difference %.3g of the terms' size (%.3g of |f|)\n", n, worst, worst_rel);
}

/* 9. Two directions at one state (the Lyapunov tangent of a symmetric rotor): bit for bit the one-direction
 * function along each (the same operations per derivative component), dimensionless and dimensional; the
 * contact and centre returns too. */
static void test_dir2_bits(void **st)
{
    (void)st;
    const rbs_bearing_params b = {.radius = 0.02385, .length = 0.01713, .clearance = 0.873e-4, .viscosity = 0.0217};
    const double W = 613.7, c = b.clearance;
    for (int q = 0; q < 4000; q++) {
        const double rho = 0.985 * sqrt(urand()), a = urange(-M_PI, M_PI);
        const double x = rho * cos(a), y = rho * sin(a), xp = urange(-0.4, 0.4), yp = urange(-0.4, 0.4);
        double d0[4], d1[4];
        for (int k = 0; k < 4; k++) {
            d0[k] = urange(-2.385, 2.385);
            d1[k] = urange(-1.713, 1.713);
        }
        double g[2][2], fx, fy, gx0, gy0, gx1, gy1;
        const int rc = rbs_bearing_force_dimless_dir2(x, y, xp, yp, d0, d1, g);
        assert_int_equal(rbs_bearing_force_dimless_dir(x, y, xp, yp, d0, &fx, &fy, &gx0, &gy0), rc);
        assert_int_equal(rbs_bearing_force_dimless_dir(x, y, xp, yp, d1, &fx, &fy, &gx1, &gy1), rc);
        if (memcmp(&g[0][0], &gx0, sizeof gx0) || memcmp(&g[0][1], &gy0, sizeof gy0) ||
            memcmp(&g[1][0], &gx1, sizeof gx1) || memcmp(&g[1][1], &gy1, sizeof gy1))
            fail_msg("state (%.17g, %.17g, %.17g, %.17g): dir2 (%.17g %.17g | %.17g %.17g), dir (%.17g %.17g | "
                     "%.17g %.17g)", x, y, xp, yp, g[0][0], g[0][1], g[1][0], g[1][1], gx0, gy0, gx1, gy1);
        const double D0[4] = {d0[0] * c, d0[1] * c, d0[2] * c * W, d0[3] * c * W};
        const double D1[4] = {d1[0] * c, d1[1] * c, d1[2] * c * W, d1[3] * c * W};
        double gF[2][2], Gx0, Gy0, Gx1, Gy1;
        const int rF = rbs_bearing_force_dir2(&b, W, x * c, y * c, xp * c * W, yp * c * W, D0, D1, gF);
        assert_int_equal(rbs_bearing_force_dir(&b, W, x * c, y * c, xp * c * W, yp * c * W, D0, &Gx0, &Gy0), rF);
        assert_int_equal(rbs_bearing_force_dir(&b, W, x * c, y * c, xp * c * W, yp * c * W, D1, &Gx1, &Gy1), rF);
        assert_true(!memcmp(&gF[0][0], &Gx0, sizeof Gx0) && !memcmp(&gF[0][1], &Gy0, sizeof Gy0) &&
                    !memcmp(&gF[1][0], &Gx1, sizeof Gx1) && !memcmp(&gF[1][1], &Gy1, sizeof Gy1));
    }
    const double d0[4] = {0.31, -0.72, 0.113, 0.9}, d1[4] = {-1.1, 0.27, 0.6, -0.05};
    double g[2][2] = {{7, 7}, {7, 7}};
    assert_int_equal(rbs_bearing_force_dimless_dir2(0.6, -0.8, 0.01, 0.02, d0, d1, g), 1); /* ρ = 1: contact */
    assert_true(g[0][0] == 0.0 && g[0][1] == 0.0 && g[1][0] == 0.0 && g[1][1] == 0.0);
    g[0][0] = g[1][1] = 7;
    assert_int_equal(rbs_bearing_force_dimless_dir2(0.2, 0.1, -0.05, 0.1, d0, d1, g), 0); /* r = 0: no film */
    assert_true(g[0][0] == 0.0 && g[0][1] == 0.0 && g[1][0] == 0.0 && g[1][1] == 0.0);
}

TEST_MAIN(cmocka_unit_test(test_reference_static), cmocka_unit_test(test_static_limits),
          cmocka_unit_test(test_vs_quadrature), cmocka_unit_test(test_alpha_edges), cmocka_unit_test(test_rotation),
          cmocka_unit_test(test_contact), cmocka_unit_test(test_dimensional), cmocka_unit_test(test_vs_textbook),
          cmocka_unit_test(test_dir2_bits))
