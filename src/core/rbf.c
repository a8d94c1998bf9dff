/* rbf.c — polyharmonic / thin-plate RBF interpolation with a polynomial tail (paper Eqs. 7–8, §4).
 *
 * r^k with odd k is only conditionally positive definite, so the interpolant carries a polynomial tail
 * (linear for k = 1, 3 and thin plate; quadratic for k = 5) with the side conditions Σ λ_i p(p_i) = 0.
 * The saddle-point system is solved once with LAPACKE_dgesv; evaluation is a sum over the samples.
 * Leave-one-out errors by Rippa's closed form (S. Rippa, "An algorithm for selecting a good value for the
 * parameter c in radial basis function interpolation", Adv. Comput. Math. 11 (1999) 193–210; doc/method.md
 * §3.4): with M the saddle-point matrix and λ the fit's weights, the error of the interpolant built
 * without sample i, at p_i, is h_i − s⁽ⁱ⁾(p_i) = λ_i / (M⁻¹)_ii — one LU factorisation of M and n
 * solves, O(n³), instead of n refits, O(n⁴); the three VP surfaces share M, so one M⁻¹ diagonal serves all
 * three. The refit without p_i is possible exactly when its tail stays unisolvent and (M⁻¹)_ii ≠ 0
 * (det M⁽ⁱ⁾ = det M · (M⁻¹)_ii), which is checked sample by sample. Samples closer than RBS_RBF_MIN_SEPARATION of the box diagonal (box-scaled coordinates) are
 * refused before solving: the system would be ill-conditioned. No I/O. */
#include "rbs/rbf.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct rbs_rbf {
    rbs_rbf_kernel kernel;
    size_t n, m;           /* samples, tail terms */
    double *px, *py, *h;   /* copies of the samples */
    double *lam;           /* n weights followed by m tail coefficients */
    double xmin, xmax, ymin, ymax;
};

static double phi(rbs_rbf_kernel k, double r)
{
    switch (k) {
    case RBS_RBF_LINEAR: return r;
    case RBS_RBF_CUBIC: return r * r * r;
    case RBS_RBF_QUINTIC: return r * r * r * r * r;
    case RBS_RBF_TPS: return r > 0.0 ? r * r * log(r) : 0.0;
    }
    return 0.0;
}

static size_t tail_terms(rbs_rbf_kernel k) { return k == RBS_RBF_QUINTIC ? 6 : 3; }

static void tail_row(size_t m, double x, double y, double *row)
{
    row[0] = 1.0;
    row[1] = x;
    row[2] = y;
    if (m == 6) {
        row[3] = x * x;
        row[4] = x * y;
        row[5] = y * y;
    }
}

/* The points must determine the polynomial tail (unisolvent): the nn × m matrix of tail terms, in
 * coordinates scaled to the points' box, needs full column rank. Collinear points (or, for the quadratic
 * tail, points on one conic) make the saddle-point system singular, but rounding usually hides that from
 * dgesv's exact-zero pivot test, so the rank is checked from the singular values. Returns 1 when full. */
static int tail_unisolvent(size_t m, size_t nn, const size_t *idx, const double *px, const double *py)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t a = 0; a < nn; a++) {
        const size_t i = idx ? idx[a] : a;
        x0 = fmin(x0, px[i]), x1 = fmax(x1, px[i]);
        y0 = fmin(y0, py[i]), y1 = fmax(y1, py[i]);
    }
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double sx = x1 > x0 ? 0.5 * (x1 - x0) : 1.0, sy = y1 > y0 ? 0.5 * (y1 - y0) : 1.0;
    double *P = malloc(nn * m * sizeof *P), sv[6], sup[6];
    if (!P)
        return 0;
    for (size_t a = 0; a < nn; a++) {
        const size_t i = idx ? idx[a] : a;
        tail_row(m, (px[i] - cx) / sx, (py[i] - cy) / sy, P + a * m);
    }
    lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)nn, (lapack_int)m, P, (lapack_int)m,
                                     sv, NULL, 1, NULL, 1, sup);
    free(P);
    return info == 0 && sv[m - 1] > 1e-10 * sv[0];
}

/* Solve for weights of the points listed in idx (nn of them); lam gets nn + m values. */
static int solve(rbs_rbf_kernel k, size_t m, size_t nn, const size_t *idx, const double *px,
                 const double *py, const double *h, double *lam, rbs_error *err)
{
    const size_t N = nn + m;
    if (!tail_unisolvent(m, nn, idx, px, py))
        return rbs_error_set(err, RBS_ENUMERIC,
                             "rbf: singular interpolation system (samples on a line, or too few for the "
                             "%s tail)", m == 6 ? "quadratic" : "linear");
    double *A = calloc(N * N, sizeof *A);
    lapack_int *piv = malloc(N * sizeof *piv);
    if (!A || !piv) {
        free(A);
        free(piv);
        return rbs_error_set(err, RBS_ENOMEM, "rbf: out of memory (%zu x %zu system)", N, N);
    }
    for (size_t a = 0; a < nn; a++) {
        const size_t i = idx ? idx[a] : a;
        for (size_t b = 0; b < nn; b++) {
            const size_t j = idx ? idx[b] : b;
            A[a * N + b] = phi(k, hypot(px[i] - px[j], py[i] - py[j]));
        }
        double row[6];
        tail_row(m, px[i], py[i], row);
        for (size_t c = 0; c < m; c++) {
            A[a * N + nn + c] = row[c];
            A[(nn + c) * N + a] = row[c];
        }
        lam[a] = h[i];
    }
    for (size_t c = 0; c < m; c++)
        lam[nn + c] = 0.0;
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)N, 1, A, (lapack_int)N, piv, lam, 1);
    free(A);
    free(piv);
    if (info < 0)
        return rbs_error_set(err, RBS_ELIB, "rbf: LAPACKE_dgesv argument %d invalid", (int)-info);
    if (info > 0)
        return rbs_error_set(err, RBS_ENUMERIC,
                             "rbf: singular interpolation system (samples on a line, or too few for the "
                             "%s tail)", m == 6 ? "quadratic" : "linear");
    return RBS_OK;
}

static double eval_with(rbs_rbf_kernel k, size_t m, size_t nn, const size_t *idx, const double *px,
                        const double *py, const double *lam, double x, double y)
{
    double s = 0.0;
    for (size_t a = 0; a < nn; a++) {
        const size_t i = idx ? idx[a] : a;
        const double dx = x - px[i], dy = y - py[i];
        s += lam[a] * phi(k, sqrt(dx * dx + dy * dy));
    }
    double row[6];
    tail_row(m, x, y, row);
    for (size_t c = 0; c < m; c++)
        s += lam[nn + c] * row[c];
    return s;
}

void rbs_rbf_free(rbs_rbf *f)
{
    if (!f)
        return;
    free(f->px);
    free(f->py);
    free(f->h);
    free(f->lam);
    free(f);
}

int rbs_rbf_new(rbs_rbf **out, rbs_rbf_kernel kernel, size_t n, const double *px, const double *py,
                const double *h, rbs_error *err)
{
    *out = NULL;
    if (kernel != RBS_RBF_LINEAR && kernel != RBS_RBF_CUBIC && kernel != RBS_RBF_QUINTIC &&
        kernel != RBS_RBF_TPS)
        return rbs_error_set(err, RBS_EINVAL, "rbf: unknown kernel %d", (int)kernel);
    if (n < RBS_RBF_MIN_POINTS)
        return rbs_error_set(err, RBS_EINVAL, "rbf: %zu sample points, at least %d distinct are needed", n,
                             RBS_RBF_MIN_POINTS);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(px[i]) || !isfinite(py[i]) || !isfinite(h[i]))
            return rbs_error_set(err, RBS_EINVAL, "rbf: sample %zu is not a finite number", i + 1);
    }
    {
        size_t a = 0, b = 0;
        const double sep = rbs_rbf_min_separation(n, px, py, &a, &b);
        if (px[a] == px[b] && py[a] == py[b])
            return rbs_error_set(err, RBS_EINVAL, "rbf: samples %zu and %zu are the same point (%g, %g)", a + 1,
                                 b + 1, px[a], py[a]);
        if (sep < RBS_RBF_MIN_SEPARATION)
            return rbs_error_set(err, RBS_EINVAL,
                                 "rbf: samples %zu and %zu, (%.10g, %.10g) and (%.10g, %.10g), are %.3g of the "
                                 "sample box's diagonal apart (at least %g is needed): the interpolation system is "
                                 "ill-conditioned and the surface would swing far outside the sampled values; "
                                 "merge or remove one of them",
                                 a + 1, b + 1, px[a], py[a], px[b], py[b], sep, RBS_RBF_MIN_SEPARATION);
    }
    rbs_rbf *f = calloc(1, sizeof *f);
    if (!f)
        return rbs_error_set(err, RBS_ENOMEM, "rbf: out of memory");
    f->kernel = kernel;
    f->n = n;
    f->m = tail_terms(kernel);
    f->px = malloc(n * sizeof(double));
    f->py = malloc(n * sizeof(double));
    f->h = malloc(n * sizeof(double));
    f->lam = malloc((n + f->m) * sizeof(double));
    if (!f->px || !f->py || !f->h || !f->lam) {
        rbs_rbf_free(f);
        return rbs_error_set(err, RBS_ENOMEM, "rbf: out of memory");
    }
    memcpy(f->px, px, n * sizeof(double));
    memcpy(f->py, py, n * sizeof(double));
    memcpy(f->h, h, n * sizeof(double));
    f->xmin = f->xmax = px[0];
    f->ymin = f->ymax = py[0];
    for (size_t i = 1; i < n; i++) {
        f->xmin = fmin(f->xmin, px[i]);
        f->xmax = fmax(f->xmax, px[i]);
        f->ymin = fmin(f->ymin, py[i]);
        f->ymax = fmax(f->ymax, py[i]);
    }
    int st = solve(kernel, f->m, n, NULL, f->px, f->py, f->h, f->lam, err);
    if (st != RBS_OK) {
        rbs_rbf_free(f);
        return st;
    }
    *out = f;
    return RBS_OK;
}

double rbs_rbf_eval(const rbs_rbf *f, double x, double y)
{
    return eval_with(f->kernel, f->m, f->n, NULL, f->px, f->py, f->lam, x, y);
}

int rbs_rbf_same_points(const rbs_rbf *a, const rbs_rbf *b)
{
    return a->kernel == b->kernel && a->n == b->n && !memcmp(a->px, b->px, a->n * sizeof *a->px) &&
           !memcmp(a->py, b->py, a->n * sizeof *a->py);
}

void rbs_rbf_eval_shared(const rbs_rbf *const *f, size_t nf, double x, double y, double *out)
{
    const rbs_rbf *a = f[0];
    for (size_t q = 0; q < nf; q++)
        out[q] = 0.0;
    /* the same sums as eval_with, term by term, with each kernel value computed once for all nf */
    for (size_t i = 0; i < a->n; i++) {
        const double dx = x - a->px[i], dy = y - a->py[i];
        const double ph = phi(a->kernel, sqrt(dx * dx + dy * dy));
        for (size_t q = 0; q < nf; q++)
            out[q] += f[q]->lam[i] * ph;
    }
    double row[6];
    tail_row(a->m, x, y, row);
    for (size_t q = 0; q < nf; q++)
        for (size_t c = 0; c < a->m; c++)
            out[q] += f[q]->lam[a->n + c] * row[c];
}

int rbs_rbf_clamp(const rbs_rbf *f, double *x, double *y)
{
    int c = 0;
    if (*x < f->xmin) { *x = f->xmin; c = 1; }
    if (*x > f->xmax) { *x = f->xmax; c = 1; }
    if (*y < f->ymin) { *y = f->ymin; c = 1; }
    if (*y > f->ymax) { *y = f->ymax; c = 1; }
    return c;
}

double rbs_rbf_eval_clamped(const rbs_rbf *f, double x, double y, unsigned long *clamp_count)
{
    if (rbs_rbf_clamp(f, &x, &y) && clamp_count)
        (*clamp_count)++;
    return rbs_rbf_eval(f, x, y);
}

double rbs_rbf_min_separation(size_t n, const double *px, const double *py, size_t *i, size_t *j)
{
    *i = 0;
    *j = n > 1 ? 1 : 0;
    if (n < 2)
        return INFINITY;
    double x0 = px[0], x1 = px[0], y0 = py[0], y1 = py[0];
    for (size_t k = 1; k < n; k++) {
        x0 = fmin(x0, px[k]), x1 = fmax(x1, px[k]);
        y0 = fmin(y0, py[k]), y1 = fmax(y1, py[k]);
    }
    const double sx = x1 > x0 ? x1 - x0 : 1.0, sy = y1 > y0 ? y1 - y0 : 1.0;
    const double diag = hypot(x1 > x0 ? 1.0 : 0.0, y1 > y0 ? 1.0 : 0.0);
    double best = INFINITY;
    for (size_t a = 0; a < n; a++)
        for (size_t b = a + 1; b < n; b++) {
            const double d = hypot((px[a] - px[b]) / sx, (py[a] - py[b]) / sy);
            if (d < best) {
                best = d;
                *i = a;
                *j = b;
            }
        }
    return diag > 0.0 ? best / diag : best;
}

/* A failed leave-one-out: without sample i the rest cannot carry the interpolant. */
static int loo_singular(const rbs_rbf *f, size_t i, size_t *failed, rbs_error *err)
{
    if (failed)
        *failed = i;
    rbs_error_set(err, RBS_ENUMERIC,
                  "rbf: singular interpolation system (samples on a line, or too few for the %s tail)",
                  f->m == 6 ? "quadratic" : "linear");
    rbs_error_prefix(err, RBS_ENUMERIC, "without sample %zu", i + 1);
    rbs_error_prefix(err, RBS_ENUMERIC, "leave-one-out");
    return RBS_ENUMERIC;
}

static int loo_cancelled(volatile const int *cancel, rbs_error *err)
{
    return cancel && *cancel ? rbs_error_set(err, RBS_EINTR, "interrupted") : RBS_OK;
}

int rbs_rbf_loo_check(const rbs_rbf *f, volatile const int *cancel, size_t *failed, rbs_error *err)
{
    const size_t n = f->n;
    size_t *idx = malloc(n * sizeof *idx);
    if (!idx)
        return rbs_error_set(err, RBS_ENOMEM, "rbf: out of memory");
    int st = RBS_OK;
    for (size_t out = 0; out < n && st == RBS_OK; out++) {
        if ((st = loo_cancelled(cancel, err)) != RBS_OK)
            break;
        size_t nn = 0;
        for (size_t i = 0; i < n; i++)
            if (i != out)
                idx[nn++] = i;
        if (!tail_unisolvent(f->m, nn, idx, f->px, f->py))
            st = loo_singular(f, out, failed, err);
    }
    free(idx);
    return st;
}

/* Columns of M⁻¹ solved per block (the stop flag is looked at between blocks). */
#define LOO_BLOCK 16

int rbs_rbf_loo_shared(const rbs_rbf *const *f, size_t nf, volatile const int *cancel, double *rms,
                       double *max_abs, size_t *failed, rbs_error *err)
{
    const rbs_rbf *a = f[0];
    for (size_t q = 1; q < nf; q++)
        if (!rbs_rbf_same_points(a, f[q]))
            return rbs_error_set(err, RBS_EINVAL, "rbf: leave-one-out of surfaces on different points");
    int st = rbs_rbf_loo_check(a, cancel, failed, err);
    if (st != RBS_OK)
        return st;
    const size_t n = a->n, m = a->m, N = n + m;
    double *A = calloc(N * N, sizeof *A), *X = malloc(N * LOO_BLOCK * sizeof *X), *d = malloc(n * sizeof *d);
    lapack_int *piv = malloc(N * sizeof *piv);
    if (!A || !X || !d || !piv) {
        st = rbs_error_set(err, RBS_ENOMEM, "rbf: out of memory (%zu x %zu system)", N, N);
        goto done;
    }
    /* M as solve() builds it */
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++)
            A[i * N + j] = phi(a->kernel, hypot(a->px[i] - a->px[j], a->py[i] - a->py[j]));
        double row[6];
        tail_row(m, a->px[i], a->py[i], row);
        for (size_t c = 0; c < m; c++) {
            A[i * N + n + c] = row[c];
            A[(n + c) * N + i] = row[c];
        }
    }
    lapack_int info = LAPACKE_dgetrf(LAPACK_ROW_MAJOR, (lapack_int)N, (lapack_int)N, A, (lapack_int)N, piv);
    if (info < 0) {
        st = rbs_error_set(err, RBS_ELIB, "rbf: LAPACKE_dgetrf argument %d invalid", (int)-info);
        goto done;
    }
    if (info > 0) {
        st = rbs_error_set(err, RBS_ENUMERIC, "rbf: singular interpolation system (leave-one-out)");
        goto done;
    }
    /* the diagonal of M⁻¹ over the samples: M X = the unit columns j0 .. j0 + nb, block by block */
    for (size_t j0 = 0; j0 < n && st == RBS_OK; j0 += LOO_BLOCK) {
        if ((st = loo_cancelled(cancel, err)) != RBS_OK)
            break;
        const size_t nb = n - j0 < LOO_BLOCK ? n - j0 : LOO_BLOCK;
        memset(X, 0, N * nb * sizeof *X);
        for (size_t c = 0; c < nb; c++)
            X[(j0 + c) * nb + c] = 1.0;
        info = LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)N, (lapack_int)nb, A, (lapack_int)N, piv, X,
                              (lapack_int)nb);
        if (info != 0) {
            st = rbs_error_set(err, RBS_ELIB, "rbf: LAPACKE_dgetrs argument %d invalid", (int)-info);
            break;
        }
        for (size_t c = 0; c < nb; c++)
            d[j0 + c] = X[(j0 + c) * nb + c];
    }
    for (size_t i = 0; i < n && st == RBS_OK; i++)
        if (!(fabs(d[i]) > 0.0) || !isfinite(d[i]))
            st = loo_singular(a, i, failed, err);
    for (size_t q = 0; q < nf && st == RBS_OK; q++) {
        double s2 = 0.0, mx = 0.0;
        for (size_t i = 0; i < n; i++) {
            const double e = f[q]->lam[i] / d[i]; /* h_i - s^(i)(p_i) */
            s2 += e * e;
            mx = fmax(mx, fabs(e));
        }
        rms[q] = sqrt(s2 / (double)n);
        max_abs[q] = mx;
    }
done:
    free(A);
    free(X);
    free(d);
    free(piv);
    return st;
}

int rbs_rbf_loo(const rbs_rbf *f, double *rms, double *max_abs, rbs_error *err)
{
    return rbs_rbf_loo_ex(f, rms, max_abs, NULL, err);
}

int rbs_rbf_loo_ex(const rbs_rbf *f, double *rms, double *max_abs, size_t *failed, rbs_error *err)
{
    return rbs_rbf_loo_shared(&f, 1, NULL, rms, max_abs, failed, err);
}

void rbs_rbf_bounds(const rbs_rbf *f, double *xmin, double *xmax, double *ymin, double *ymax)
{
    *xmin = f->xmin;
    *xmax = f->xmax;
    *ymin = f->ymin;
    *ymax = f->ymax;
}

size_t rbs_rbf_size(const rbs_rbf *f) { return f->n; }
rbs_rbf_kernel rbs_rbf_kernel_of(const rbs_rbf *f) { return f->kernel; }

rbs_rbf_kernel rbs_rbf_kernel_parse(const char *name)
{
    if (!strcmp(name, "linear")) return RBS_RBF_LINEAR;
    if (!strcmp(name, "cubic")) return RBS_RBF_CUBIC;
    if (!strcmp(name, "quintic")) return RBS_RBF_QUINTIC;
    if (!strcmp(name, "thin-plate")) return RBS_RBF_TPS;
    return (rbs_rbf_kernel)0;
}

const char *rbs_rbf_kernel_name(rbs_rbf_kernel k)
{
    switch (k) {
    case RBS_RBF_LINEAR: return "linear";
    case RBS_RBF_CUBIC: return "cubic";
    case RBS_RBF_QUINTIC: return "quintic";
    case RBS_RBF_TPS: return "thin-plate";
    }
    return "?";
}
