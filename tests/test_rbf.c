/* test_rbf.c — properties of the RBF interpolant (paper §4, doc/method.md §3.4) for every kernel:
 * interpolation of the samples, exact reproduction of the polynomial tail's space (linear; quadratic for
 * the quintic), leave-one-out error (checked against refits done here, and falling as samples are added),
 * clamping, and the rejections (duplicates, too few points, collinear points, samples too close: an
 * ill-conditioned system; leave-one-out naming the sample it cannot do without). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "testutil.h"

#include "rbs/rbf.h"

static uint64_t rng_state = 0x2385u;
static double urand(void) { return test_uniform(&rng_state); }
static double urange(double a, double b) { return a + (b - a) * urand(); }

static const rbs_rbf_kernel KERNELS[4] = {RBS_RBF_LINEAR, RBS_RBF_CUBIC, RBS_RBF_QUINTIC, RBS_RBF_TPS};

static double smooth(double x, double y) { return sin(2.385 * x + 0.3) * cos(1.713 * y) + 0.37 * x * y; }
static double linear_fn(double x, double y) { return 1.7371 - 0.2385 * x + 3.1419 * y; }
static double quad_fn(double x, double y)
{
    return linear_fn(x, y) + 0.913 * x * x - 1.37 * x * y + 0.4417 * y * y;
}

/* the paper's grid in (eps, omega = rpm/14500) */
static size_t paper_grid(double *x, double *y)
{
    static const double e[6] = {0, 0.1, 0.3, 0.5, 0.7, 0.9};
    static const double r[5] = {900, 4300, 7700, 11100, 14500};
    size_t n = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 5; j++) {
            x[n] = e[i];
            y[n] = r[j] / 14500.0;
            n++;
        }
    return n;
}

static size_t scattered(double *x, double *y, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        x[i] = urange(0.0, 0.9);
        y[i] = urange(0.062, 1.0);
    }
    return n;
}

/* h[i] = smooth(x[i], y[i]) for the n points; returns n */
static size_t sample_smooth(const double *x, const double *y, double *h, size_t n)
{
    for (size_t i = 0; i < n; i++)
        h[i] = smooth(x[i], y[i]);
    return n;
}

/* 1. Every kernel reproduces every sample (paper grid and a scattered set). */
static void test_interpolates_samples(void **st)
{
    (void)st;
    double x[64], y[64], h[64];
    for (int set = 0; set < 2; set++) {
        size_t n = sample_smooth(x, y, h, set == 0 ? paper_grid(x, y) : scattered(x, y, 41));
        for (int k = 0; k < 4; k++) {
            rbs_rbf *f = NULL;
            rbs_error err;
            rbs_error_clear(&err);
            if (rbs_rbf_new(&f, KERNELS[k], n, x, y, h, &err) != RBS_OK)
                fail_msg("%s fit failed: %s", rbs_rbf_kernel_name(KERNELS[k]), err.msg);
            assert_int_equal(rbs_rbf_size(f), n);
            assert_int_equal(rbs_rbf_kernel_of(f), KERNELS[k]);
            double worst = 0;
            for (size_t i = 0; i < n; i++)
                worst = fmax(worst, fabs(rbs_rbf_eval(f, x[i], y[i]) - h[i]));
            if (!(worst < 1e-10))
                fail_msg("%s (set %d): sample error %.3g", rbs_rbf_kernel_name(KERNELS[k]), set, worst);
            rbs_rbf_free(f);
        }
    }
}

/* 2. Linear functions are reproduced exactly at off-sample points (quadratics too for the quintic). */
static void test_polynomial_reproduction(void **st)
{
    (void)st;
    double x[64], y[64], hl[64], hq[64];
    for (int set = 0; set < 2; set++) {
        size_t n = set == 0 ? paper_grid(x, y) : scattered(x, y, 37);
        for (size_t i = 0; i < n; i++) {
            hl[i] = linear_fn(x[i], y[i]);
            hq[i] = quad_fn(x[i], y[i]);
        }
        for (int k = 0; k < 4; k++) {
            rbs_rbf *fl = NULL, *fq = NULL;
            assert_int_equal(rbs_rbf_new(&fl, KERNELS[k], n, x, y, hl, NULL), RBS_OK);
            assert_int_equal(rbs_rbf_new(&fq, KERNELS[k], n, x, y, hq, NULL), RBS_OK);
            double wl = 0, wq = 0;
            for (int t = 0; t < 200; t++) {
                const double px = urange(-0.05, 0.95), py = urange(0.03, 1.04);
                wl = fmax(wl, fabs(rbs_rbf_eval(fl, px, py) - linear_fn(px, py)));
                wq = fmax(wq, fabs(rbs_rbf_eval(fq, px, py) - quad_fn(px, py)));
            }
            if (!(wl < 1e-10))
                fail_msg("%s (set %d): linear function error %.3g", rbs_rbf_kernel_name(KERNELS[k]), set, wl);
            if (KERNELS[k] == RBS_RBF_QUINTIC && !(wq < 1e-10))
                fail_msg("quintic (set %d): quadratic function error %.3g", set, wq);
            if (KERNELS[k] != RBS_RBF_QUINTIC && !(wq > 1e-6)) /* a linear tail cannot be exact for it */
                fail_msg("%s reproduces a quadratic exactly (%.3g): tail not linear?", rbs_rbf_kernel_name(KERNELS[k]),
                         wq);
            rbs_rbf_free(fl);
            rbs_rbf_free(fq);
        }
    }
}

/* 3. LOO: equals refits done here; finite; falls as the sample grid is refined. */
static void test_loo(void **st)
{
    (void)st;
    double x[64], y[64], h[64];
    size_t n = sample_smooth(x, y, h, scattered(x, y, 24));
    for (int k = 0; k < 4; k++) {
        rbs_rbf *f = NULL;
        assert_int_equal(rbs_rbf_new(&f, KERNELS[k], n, x, y, h, NULL), RBS_OK);
        double rms = -1, mx = -1;
        assert_int_equal(rbs_rbf_loo(f, &rms, &mx, NULL), RBS_OK);
        /* independent LOO: fit n − 1 points with the public API and evaluate at the left-out one */
        double s2 = 0, m2 = 0;
        for (size_t o = 0; o < n; o++) {
            double xx[64], yy[64], hh[64];
            size_t nn = 0;
            for (size_t i = 0; i < n; i++)
                if (i != o)
                    xx[nn] = x[i], yy[nn] = y[i], hh[nn] = h[i], nn++;
            rbs_rbf *g = NULL;
            assert_int_equal(rbs_rbf_new(&g, KERNELS[k], nn, xx, yy, hh, NULL), RBS_OK);
            const double e = rbs_rbf_eval(g, x[o], y[o]) - h[o];
            s2 += e * e;
            m2 = fmax(m2, fabs(e));
            rbs_rbf_free(g);
        }
        const double rms2 = sqrt(s2 / (double)n);
        if (!(isfinite(rms) && isfinite(mx) && fabs(rms - rms2) <= 1e-9 * rms2 && fabs(mx - m2) <= 1e-9 * m2))
            fail_msg("%s LOO rms %.12g max %.12g, refits give %.12g %.12g", rbs_rbf_kernel_name(KERNELS[k]), rms, mx,
                     rms2, m2);
        assert_true(mx >= rms && rms > 0);
        rbs_rbf_free(f);
    }
    /* refinement: uniform m × m grids of a smooth function on [0, 0.9] × [0.062, 1] */
    for (int k = 0; k < 4; k++) {
        double prev = INFINITY;
        const int ms[4] = {4, 5, 6, 8};
        printf("rbf %-10s LOO rms:", rbs_rbf_kernel_name(KERNELS[k]));
        for (int g = 0; g < 4; g++) {
            const int m = ms[g];
            size_t nn = 0;
            for (int i = 0; i < m; i++)
                for (int j = 0; j < m; j++) {
                    x[nn] = 0.9 * i / (m - 1);
                    y[nn] = 0.062 + 0.938 * j / (m - 1);
                    h[nn] = smooth(x[nn], y[nn]);
                    nn++;
                }
            rbs_rbf *f = NULL;
            assert_int_equal(rbs_rbf_new(&f, KERNELS[k], nn, x, y, h, NULL), RBS_OK);
            double rms, mx;
            assert_int_equal(rbs_rbf_loo(f, &rms, &mx, NULL), RBS_OK);
            printf(" %dx%d %.3g", m, m, rms);
            if (!(isfinite(rms) && rms < prev))
                fail_msg("%s: LOO rms %.3g with %dx%d samples, not below %.3g", rbs_rbf_kernel_name(KERNELS[k]), rms, m,
                         m, prev);
            prev = rms;
            rbs_rbf_free(f);
        }
        printf("\n");
    }
}

/* 4. Clamping: 1 and counter incremented outside the box, 0 inside; value = value at the clamped point. */
static void test_clamping(void **st)
{
    (void)st;
    double x[64], y[64], h[64];
    size_t n = paper_grid(x, y);
    for (size_t i = 0; i < n; i++)
        h[i] = smooth(x[i], y[i]);
    rbs_rbf *f = NULL;
    assert_int_equal(rbs_rbf_new(&f, RBS_RBF_CUBIC, n, x, y, h, NULL), RBS_OK);
    double x0, x1, y0, y1;
    rbs_rbf_bounds(f, &x0, &x1, &y0, &y1);
    assert_true(x0 == 0.0 && x1 == 0.9 && y0 == 900.0 / 14500.0 && y1 == 1.0);
    const double inside[][2] = {{0.2385, 0.5}, {0.0, 0.062068965517241378}, {0.9, 1.0}, {0.45, 0.7713}};
    const double outside[][3] = {{0.95, 0.5, 0}, {-0.01, 0.3, 0}, {0.3, 0.03, 0}, {0.3, 1.2385, 0}, {1.3, -0.2, 0}};
    unsigned long cnt = 0;
    for (size_t i = 0; i < 4; i++) {
        double px = inside[i][0], py = inside[i][1];
        const double v = rbs_rbf_eval(f, px, py);
        assert_int_equal(rbs_rbf_clamp(f, &px, &py), 0);
        assert_true(px == inside[i][0] && py == inside[i][1]);
        assert_true(rbs_rbf_eval_clamped(f, inside[i][0], inside[i][1], &cnt) == v);
        assert_int_equal(cnt, 0);
    }
    for (size_t i = 0; i < 5; i++) {
        double px = outside[i][0], py = outside[i][1];
        assert_int_equal(rbs_rbf_clamp(f, &px, &py), 1);
        assert_true(px >= x0 && px <= x1 && py >= y0 && py <= y1);
        const double want_x = fmin(fmax(outside[i][0], x0), x1), want_y = fmin(fmax(outside[i][1], y0), y1);
        assert_true(px == want_x && py == want_y);
        const double v = rbs_rbf_eval_clamped(f, outside[i][0], outside[i][1], &cnt);
        assert_int_equal(cnt, i + 1);
        assert_true(v == rbs_rbf_eval(f, want_x, want_y));
    }
    (void)rbs_rbf_eval_clamped(f, 2.0, 2.0, NULL); /* NULL counter allowed */
    rbs_rbf_free(f);
}

/* 5. Rejections. */
static void test_rejections(void **st)
{
    (void)st;
    double x[64], y[64], h[64];
    size_t n = sample_smooth(x, y, h, scattered(x, y, 12));
    rbs_rbf *f = (rbs_rbf *)&f;
    rbs_error err;
    for (int k = 0; k < 4; k++) {
        /* duplicate: sample 8 (index 7) repeats sample 3 (index 2) */
        double xd[64], yd[64];
        memcpy(xd, x, sizeof x);
        memcpy(yd, y, sizeof y);
        xd[7] = xd[2];
        yd[7] = yd[2];
        rbs_error_clear(&err);
        assert_int_equal(rbs_rbf_new(&f, KERNELS[k], n, xd, yd, h, &err), RBS_EINVAL);
        assert_null(f);
        if (!strstr(err.msg, "3 and 8"))
            fail_msg("duplicate message does not name samples 3 and 8: %s", err.msg);
        /* fewer than 6 points */
        rbs_error_clear(&err);
        assert_int_equal(rbs_rbf_new(&f, KERNELS[k], 5, x, y, h, &err), RBS_EINVAL);
        assert_non_null(strstr(err.msg, "6"));
        assert_int_equal(rbs_rbf_new(&f, KERNELS[k], 0, x, y, h, NULL), RBS_EINVAL);
        /* collinear points (a line with irrational slope: not exactly collinear in binary) */
        double xc[16], yc[16], hc[16];
        for (int i = 0; i < 9; i++) {
            xc[i] = 0.137 + 0.0913 * i + 0.0071 * i * i;
            yc[i] = 0.4 - 0.7319 * xc[i];
            hc[i] = smooth(xc[i], yc[i]);
        }
        rbs_error_clear(&err);
        int s = rbs_rbf_new(&f, KERNELS[k], 9, xc, yc, hc, &err);
        if (s != RBS_ENUMERIC)
            fail_msg("%s: collinear points gave status %d (%s), expected RBS_ENUMERIC (singular)",
                     rbs_rbf_kernel_name(KERNELS[k]), s, err.msg);
        assert_null(f);
        /* collinear along an axis (exactly representable) */
        for (int i = 0; i < 9; i++) {
            xc[i] = 0.5;
            yc[i] = 0.1 + 0.1 * i;
        }
        rbs_error_clear(&err);
        assert_int_equal(rbs_rbf_new(&f, KERNELS[k], 9, xc, yc, hc, &err), RBS_ENUMERIC);
        assert_non_null(strstr(err.msg, "singular"));
        /* non-finite sample */
        double hn[64];
        memcpy(hn, h, sizeof h);
        hn[4] = NAN;
        assert_int_equal(rbs_rbf_new(&f, KERNELS[k], n, x, y, hn, NULL), RBS_EINVAL);
    }
    /* quintic: 6 points on a conic cannot carry the quadratic tail */
    {
        double xq[8], yq[8], hq[8];
        for (int i = 0; i < 8; i++) {
            const double t = 0.3719 + 0.7853 * i;
            xq[i] = 0.45 + 0.4 * cos(t);
            yq[i] = 0.5 + 0.4 * sin(t);
            hq[i] = smooth(xq[i], yq[i]);
        }
        rbs_error_clear(&err);
        int s = rbs_rbf_new(&f, RBS_RBF_QUINTIC, 6, xq, yq, hq, &err);
        if (s != RBS_ENUMERIC)
            fail_msg("quintic with 6 points on a circle gave status %d (%s), expected singular", s, err.msg);
    }
    assert_int_equal(rbs_rbf_new(&f, (rbs_rbf_kernel)4, n, x, y, h, NULL), RBS_EINVAL);
}

static void test_kernel_names(void **st)
{
    (void)st;
    for (int k = 0; k < 4; k++)
        assert_int_equal(rbs_rbf_kernel_parse(rbs_rbf_kernel_name(KERNELS[k])), KERNELS[k]);
    assert_int_equal(rbs_rbf_kernel_parse("gaussian"), 0);
    assert_int_equal(rbs_rbf_kernel_parse("Cubic"), 0);
    assert_string_equal(rbs_rbf_kernel_name(RBS_RBF_TPS), "thin-plate");
}

/* 6. Ill-conditioning: two samples closer than RBS_RBF_MIN_SEPARATION of the box diagonal (box-scaled) are
 *    refused naming both; just above the limit they are accepted and the surface stays bounded. The measure
 *    itself is checked on configurations with a known answer. */
static void test_ill_conditioned(void **st)
{
    (void)st;
    size_t i = 9, j = 9;
    /* unit square corners and centre plus a point 3e-4 (in x) from the centre: 3e-4 / sqrt(2) of the diagonal */
    const double ux[6] = {0, 1, 0, 1, 0.5, 0.5003}, uy[6] = {0, 0, 1, 1, 0.5, 0.5};
    assert_true(fabs(rbs_rbf_min_separation(6, ux, uy, &i, &j) - 3e-4 / sqrt(2.0)) < 1e-12);
    assert_true(i == 4 && j == 5);
    /* anisotropic box: x spans 2.385, y spans 0.1371; the closest pair in scaled coordinates is the one
     * 0.01 apart in x (0.01/2.385 = 4.2e-3 of the x extent), not the one 0.005 apart in y (3.6e-2 of y) */
    const double ax[5] = {0, 2.385, 1.0, 1.01, 2.0}, ay[5] = {0, 0.1371, 0.05, 0.05, 0.1};
    const double ay2[5] = {0, 0.1371, 0.05, 0.12, 0.125};
    const double ax2[5] = {0, 2.385, 1.0, 1.6, 1.6};
    assert_true(fabs(rbs_rbf_min_separation(5, ax, ay, &i, &j) - (0.01 / 2.385) / sqrt(2.0)) < 1e-12);
    assert_true(i == 2 && j == 3);
    assert_true(fabs(rbs_rbf_min_separation(5, ax2, ay2, &i, &j) - (0.005 / 0.1371) / sqrt(2.0)) < 1e-12);
    assert_true(i == 3 && j == 4);
    /* all on one horizontal line: only x is scaled, the diagonal is the x extent */
    const double lx[3] = {0.2, 0.7, 0.2385}, ly[3] = {0.3, 0.3, 0.3};
    assert_true(fabs(rbs_rbf_min_separation(3, lx, ly, &i, &j) - 0.0385 / 0.5) < 1e-12);
    assert_true(isinf(rbs_rbf_min_separation(1, lx, ly, &i, &j)));

    /* the paper grid plus a sample beside (0.3, 900 rpm), with a value 0.1 % off the smooth function */
    double x[40], y[40], h[40];
    const size_t n0 = paper_grid(x, y);
    const double ex = 0.9, ey = 1.0 - 900.0 / 14500.0; /* box extents */
    const double fr[4] = {1e-8 / M_SQRT2, 5e-4, 2.2e-3, 2e-2};   /* separations, fraction of the diagonal */
    for (int k = 0; k < 4; k++) {
        const size_t n = n0 + 1;
        for (size_t q = 0; q < n0; q++)
            h[q] = smooth(x[q], y[q]);
        /* a displacement along the diagonal direction of the scaled box: fraction fr of the diagonal */
        x[n0] = 0.3 + fr[k] * ex;
        y[n0] = 900.0 / 14500.0 + fr[k] * ey;
        h[n0] = smooth(x[n0], y[n0]) * 1.001;
        for (int kk = 0; kk < 4; kk++) {
            rbs_rbf *f = NULL;
            rbs_error err;
            rbs_error_clear(&err);
            const int s2 = rbs_rbf_new(&f, KERNELS[kk], n, x, y, h, &err);
            if (fr[k] < RBS_RBF_MIN_SEPARATION) {
                if (s2 != RBS_EINVAL)
                    fail_msg("%s: separation %g accepted (status %d)", rbs_rbf_kernel_name(KERNELS[kk]), fr[k], s2);
                assert_null(f);
                /* the paper grid's (0.3, 900) is sample 11 (eps-major order); the added one is 31 */
                if (!strstr(err.msg, "samples 11 and 31") || !strstr(err.msg, "ill-conditioned"))
                    fail_msg("message does not name samples 11 and 31 as ill-conditioned: %s", err.msg);
                continue;
            }
            if (s2 != RBS_OK)
                fail_msg("%s: separation %g refused: %s", rbs_rbf_kernel_name(KERNELS[kk]), fr[k], err.msg);
            /* accepted: the surface stays within a few percent of the data's range (here ~[-1, 1]) */
            double worst = 0.0;
            for (int a = 0; a <= 60; a++)
                for (int b = 0; b <= 60; b++) {
                    const double xx = ex * a / 60.0, yy = 900.0 / 14500.0 + ey * b / 60.0;
                    worst = fmax(worst, fabs(rbs_rbf_eval(f, xx, yy) - smooth(xx, yy)));
                }
            if (!(worst < 0.2))
                fail_msg("%s: separation %g: surface error %.3g", rbs_rbf_kernel_name(KERNELS[kk]), fr[k], worst);
            rbs_rbf_free(f);
        }
    }
}

/* 7. Leave-one-out names the sample it could not do without: six collinear samples plus one off the line
 *    fit, but leaving out the seventh leaves a line. */
static void test_loo_failure_index(void **st)
{
    (void)st;
    double x[7], y[7], h[7];
    for (int i = 0; i < 6; i++) {
        x[i] = 0.1371 * i;
        y[i] = 0.0621;
        h[i] = smooth(x[i], y[i]);
    }
    x[6] = 0.5;
    y[6] = 0.2966;
    h[6] = smooth(x[6], y[6]);
    /* put the off-line sample in the middle of the list: index 3 */
    double t;
    t = x[3], x[3] = x[6], x[6] = t;
    t = y[3], y[3] = y[6], y[6] = t;
    t = h[3], h[3] = h[6], h[6] = t;
    for (int k = 0; k < 4; k++) {
        if (KERNELS[k] == RBS_RBF_QUINTIC)
            continue; /* 7 points cannot carry a quadratic tail through 6 collinear ones anyway */
        rbs_rbf *f = NULL;
        rbs_error err;
        rbs_error_clear(&err);
        if (rbs_rbf_new(&f, KERNELS[k], 7, x, y, h, &err) != RBS_OK)
            fail_msg("%s: 6 collinear + 1 refused at the fit: %s", rbs_rbf_kernel_name(KERNELS[k]), err.msg);
        double rms = -1, mx = -1;
        size_t bad = 99;
        rbs_error_clear(&err);
        assert_int_equal(rbs_rbf_loo_ex(f, &rms, &mx, &bad, &err), RBS_ENUMERIC);
        assert_int_equal(bad, 3);
        if (!strstr(err.msg, "without sample 4") || !strstr(err.msg, "leave-one-out"))
            fail_msg("LOO message: %s", err.msg);
        rbs_rbf_free(f);
    }
}

/* 9. Shared evaluation: three interpolants on the same points (one kernel, different data) give, in one
 * pass, exactly (bit for bit) what each gives alone; every kernel, on and off the samples. Interpolants on
 * other points, of another kernel or another size are told apart by rbs_rbf_same_points. */
static void test_eval_shared(void **st)
{
    (void)st;
    double x[64], y[64], h[3][64];
    const size_t n = scattered(x, y, 33);
    for (size_t i = 0; i < n; i++) {
        h[0][i] = smooth(x[i], y[i]);
        h[1][i] = quad_fn(x[i], y[i]);
        h[2][i] = exp(-1.713 * x[i]) * (0.2385 + y[i] * y[i]);
    }
    for (int k = 0; k < 4; k++) {
        rbs_rbf *f[3] = {NULL, NULL, NULL}, *other = NULL, *fewer = NULL, *kern = NULL;
        for (int q = 0; q < 3; q++)
            assert_int_equal(rbs_rbf_new(&f[q], KERNELS[k], n, x, y, h[q], NULL), RBS_OK);
        for (int q = 0; q < 3; q++)
            assert_true(rbs_rbf_same_points(f[0], f[q]));
        double x2[64];
        memcpy(x2, x, n * sizeof *x);
        x2[17] += 1e-3;
        assert_int_equal(rbs_rbf_new(&other, KERNELS[k], n, x2, y, h[0], NULL), RBS_OK);
        assert_int_equal(rbs_rbf_new(&fewer, KERNELS[k], n - 1, x, y, h[0], NULL), RBS_OK);
        assert_int_equal(rbs_rbf_new(&kern, KERNELS[(k + 1) % 4], n, x, y, h[0], NULL), RBS_OK);
        assert_false(rbs_rbf_same_points(f[0], other));
        assert_false(rbs_rbf_same_points(f[0], fewer));
        assert_false(rbs_rbf_same_points(f[0], kern));
        const rbs_rbf *const cf[3] = {f[0], f[1], f[2]};
        for (int t = 0; t < 300; t++) {
            const double px = t < 33 ? x[t] : urange(-0.05, 0.95), py = t < 33 ? y[t] : urange(0.03, 1.04);
            double out[3];
            rbs_rbf_eval_shared(cf, 3, px, py, out);
            for (int q = 0; q < 3; q++) {
                const double one = rbs_rbf_eval(f[q], px, py);
                if (memcmp(&one, &out[q], sizeof one))
                    fail_msg("%s surface %d at (%.17g, %.17g): shared %.17g alone %.17g", rbs_rbf_kernel_name(KERNELS[k]),
                             q, px, py, out[q], one);
            }
        }
        for (int q = 0; q < 3; q++)
            rbs_rbf_free(f[q]);
        rbs_rbf_free(other);
        rbs_rbf_free(fewer);
        rbs_rbf_free(kern);
    }
}

/* brute-force leave-one-out of the n samples (refits with the public API): rms and max |error| */
static void loo_refits(rbs_rbf_kernel k, size_t n, const double *x, const double *y, const double *h, double *rms,
                       double *mx)
{
    double *xx = malloc(n * sizeof *xx), *yy = malloc(n * sizeof *yy), *hh = malloc(n * sizeof *hh);
    assert_non_null(xx), assert_non_null(yy), assert_non_null(hh);
    double s2 = 0, m2 = 0;
    for (size_t o = 0; o < n; o++) {
        size_t nn = 0;
        for (size_t i = 0; i < n; i++)
            if (i != o)
                xx[nn] = x[i], yy[nn] = y[i], hh[nn] = h[i], nn++;
        rbs_rbf *g = NULL;
        assert_int_equal(rbs_rbf_new(&g, k, nn, xx, yy, hh, NULL), RBS_OK);
        const double e = rbs_rbf_eval(g, x[o], y[o]) - h[o];
        s2 += e * e;
        m2 = fmax(m2, fabs(e));
        rbs_rbf_free(g);
    }
    *rms = sqrt(s2 / (double)n);
    *mx = m2;
    free(xx), free(yy), free(hh);
}

/* 10. Rippa's closed form for three surfaces sharing their points: each surface's rms and max equal the
 * refits (1e-9 relative) on tables of 30 (the paper grid) and 97 scattered samples with more than one block
 * of 16 columns, and equal bit for bit what rbs_rbf_loo gives for the surface alone; surfaces on different
 * points are refused. A stop flag already set stops both the full pass and the dispensability check
 * (RBS_EINTR) before any result is written. */
static void test_loo_shared(void **st)
{
    (void)st;
    double x[128], y[128], h[3][128];
    for (int t = 0; t < 2; t++) {
        const size_t n = t == 0 ? paper_grid(x, y) : scattered(x, y, 97);
        for (size_t i = 0; i < n; i++) {
            h[0][i] = smooth(x[i], y[i]);
            h[1][i] = quad_fn(x[i], y[i]) + 0.0713 * sin(9.1 * x[i] * y[i]);
            h[2][i] = 0.35 + 0.12 * x[i] * x[i] * x[i] - 0.2385 * cos(3.3 * y[i]);
        }
        for (int k = 0; k < 4; k++) {
            rbs_rbf *f[3] = {NULL, NULL, NULL};
            for (int q = 0; q < 3; q++)
                assert_int_equal(rbs_rbf_new(&f[q], KERNELS[k], n, x, y, h[q], NULL), RBS_OK);
            double rms[3] = {-1, -1, -1}, mx[3] = {-1, -1, -1};
            assert_int_equal(rbs_rbf_loo_shared((const rbs_rbf *const *)f, 3, NULL, rms, mx, NULL, NULL), RBS_OK);
            for (int q = 0; q < 3; q++) {
                double r1, m1, r2, m2;
                assert_int_equal(rbs_rbf_loo(f[q], &r1, &m1, NULL), RBS_OK);
                if (memcmp(&r1, &rms[q], sizeof r1) || memcmp(&m1, &mx[q], sizeof m1))
                    fail_msg("%s n %zu surface %d: shared %.17g %.17g alone %.17g %.17g", rbs_rbf_kernel_name(KERNELS[k]),
                             n, q, rms[q], mx[q], r1, m1);
                loo_refits(KERNELS[k], n, x, y, h[q], &r2, &m2);
                if (!(fabs(rms[q] - r2) <= 1e-9 * r2 && fabs(mx[q] - m2) <= 1e-9 * m2))
                    fail_msg("%s n %zu surface %d: Rippa rms %.15g max %.15g, refits %.15g %.15g (rel %.2g %.2g)",
                             rbs_rbf_kernel_name(KERNELS[k]), n, q, rms[q], mx[q], r2, m2, fabs(rms[q] - r2) / r2,
                             fabs(mx[q] - m2) / m2);
            }
            /* the stop flag */
            volatile int stop = 1;
            double keep[3] = {2.385, 2.385, 2.385}, keep2[3] = {2.385, 2.385, 2.385};
            rbs_error err;
            rbs_error_clear(&err);
            assert_int_equal(rbs_rbf_loo_shared((const rbs_rbf *const *)f, 3, &stop, keep, keep2, NULL, &err), RBS_EINTR);
            assert_true(keep[0] == 2.385 && keep2[2] == 2.385);
            rbs_error_clear(&err);
            assert_int_equal(rbs_rbf_loo_check(f[0], &stop, NULL, &err), RBS_EINTR);
            stop = 0;
            assert_int_equal(rbs_rbf_loo_check(f[0], &stop, NULL, &err), RBS_OK);
            for (int q = 0; q < 3; q++)
                rbs_rbf_free(f[q]);
        }
    }
    /* different points: refused */
    const size_t n = scattered(x, y, 20);
    rbs_rbf *a = NULL, *b = NULL;
    assert_int_equal(rbs_rbf_new(&a, RBS_RBF_CUBIC, n, x, y, h[0], NULL), RBS_OK);
    x[3] += 0.01;
    assert_int_equal(rbs_rbf_new(&b, RBS_RBF_CUBIC, n, x, y, h[0], NULL), RBS_OK);
    const rbs_rbf *ab[2] = {a, b};
    double r[2], m[2];
    assert_int_equal(rbs_rbf_loo_shared(ab, 2, NULL, r, m, NULL, NULL), RBS_EINVAL);
    rbs_rbf_free(a);
    rbs_rbf_free(b);
}

TEST_MAIN(
          cmocka_unit_test(test_loo_shared),
          cmocka_unit_test(test_interpolates_samples), cmocka_unit_test(test_polynomial_reproduction),
          cmocka_unit_test(test_loo),                  cmocka_unit_test(test_clamping),
          cmocka_unit_test(test_rejections),           cmocka_unit_test(test_kernel_names),
          cmocka_unit_test(test_ill_conditioned),      cmocka_unit_test(test_loo_failure_index),
          cmocka_unit_test(test_eval_shared))
