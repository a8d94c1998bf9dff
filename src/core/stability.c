/* stability.c — linearised rotor-bearing-seal model at the static equilibrium: J = ∂f/∂y by central
 * differences (rotor.c), eigenvalues by LAPACKE_dgeev. A mode with λ = re ± i·im has damped natural
 * frequency |im| [rad/s] and log decrement δ = −2π·re/|im|; the system is linearly unstable when any
 * re > 0 (the oil-whirl / seal-whirl threshold of the linear theory).
 * The linear unbalance response solves (iΩ I − J) Z = F for the unbalance forcing of the disk,
 * F = (M1 E1 Ω²/m1)·(1, −i) in the disk's acceleration rows (cos Ωt, sin Ωt = Re e^{iΩt}(1, −i)), with
 * m1 = M1 + Mf at the equilibrium; its peak over speed is the linearised first critical speed.
 * Issue 22 (doc/method.md §5, stability row): the least-damped mode's shape from the right eigenvector
 * (dgeev 'V'): whirl sense from Σ Im(x_k ȳ_k) over the stations, the disk's share of the displacement;
 * Q0, the cross-coupled stiffness at the disk, (Fx, Fy) = (−Q y1, Q x1) / (M1 + Mf) in the acceleration
 * rows, that brings the largest real part of the oscillatory eigenvalues to 0 (doubling, then bisection);
 * Jeffcott on rigid supports: Q0 = c·√(k/m). */
#include "rbs/stability.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int rbs_stability_eigen(const double *A, int n, double *re, double *im, rbs_error *err)
{
    double M[RBS_MAX_STATE * RBS_MAX_STATE];
    if (n > RBS_MAX_STATE)
        return rbs_error_set(err, RBS_EINVAL, "eigen: n = %d too large", n);
    memcpy(M, A, (size_t)(n * n) * sizeof *M);
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, M, n, re, im, NULL, 1, NULL, 1);
    if (info != 0)
        return rbs_error_set(err, RBS_ENUMERIC, "LAPACKE_dgeev failed (info %d)", (int)info);
    return RBS_OK;
}

/* The rotor linearised at its static equilibrium: y the equilibrium state, J the Jacobian there (row-major
 * n x n, n = rbs_rotor_nstate: the rotor's topology's state size). */
static int linearise(const rbs_rotor *r, double *y, double *J, rbs_error *err)
{
    int st = rbs_rotor_equilibrium(r, y, NULL, err);
    if (st == RBS_OK)
        st = rbs_rotor_jacobian(r, y, J, err);
    return st;
}

/* Linear unbalance response at speed W (rad/s) about the equilibrium y with Jacobian J: solves
 * (iW I - J) Z = F, F = (M1 E1 W^2/m1)(1, -i) in the disk's acceleration rows (m1 = M1 + Mf at the
 * equilibrium's eccentricity). Returns zgesv's info (0 = solved; Z then holds the complex state amplitudes). */
static lapack_int unbalance_solve(const rbs_rotor *r, const double *y, const double *J, double W,
                                  lapack_complex_double Z[RBS_MAX_STATE])
{
    const int n = (int)rbs_rotor_nstate(r), np = n / 2; /* the disk's accelerations: rows np, np + 1 */
    double mass, unb;
    rbs_rotor_disk_linear(r, y, W, &mass, &unb);
    const double a = unb / mass;
    lapack_complex_double A[RBS_MAX_STATE * RBS_MAX_STATE];
    lapack_int piv[RBS_MAX_STATE];
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < n; k++)
            A[i * n + k] = -J[i * n + k] + (i == k ? I * W : 0.0);
        Z[i] = 0.0;
    }
    Z[np] = a;
    Z[np + 1] = -I * a;
    return LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 1, A, n, piv, Z, 1);
}

/* The rotor's stations' position indices: X of station k at 2k, Y at 2k + 1 (rbs/rotor_type.h); the count. */
static int station_indices(const rbs_rotor *r, int xi[RBS_MAX_STATE / 4], int yi[RBS_MAX_STATE / 4])
{
    const int nst = (int)rbs_rotor_nstations(r);
    for (int k = 0; k < nst; k++) {
        xi[k] = 2 * k;
        yi[k] = 2 * k + 1;
    }
    return nst;
}

int rbs_stability_modes(const rbs_rotor *r, rbs_modes *out, double *eq, rbs_error *err)
{
    const int n = (int)rbs_rotor_nstate(r);
    double y[RBS_MAX_STATE], J[RBS_MAX_STATE * RBS_MAX_STATE], re[RBS_MAX_STATE], im[RBS_MAX_STATE];
    memset(out, 0, sizeof *out);
    out->speed = rbs_rotor_speed(r);
    int st = linearise(r, y, J, err);
    if (st == RBS_OK)
        st = rbs_stability_eigen(J, n, re, im, err);
    if (st != RBS_OK)
        return st;
    if (eq)
        memcpy(eq, y, (size_t)n * sizeof *y);
    double sc[RBS_MAX_STATE];
    rbs_rotor_scales(r, sc);
    for (int q = 0; q < 4; q++) /* the first two stations' positions, in their scales (NaN: no such station) */
        out->equilibrium[q] = q < n / 2 ? y[q] / sc[q] : NAN;
    {
        lapack_complex_double Z[RBS_MAX_STATE];
        out->unbalance_y1 = NAN;
        if (unbalance_solve(r, y, J, out->speed, Z) == 0)
            out->unbalance_y1 = cabs(Z[1]) / sc[1]; /* the disk's Y in its scale (threemass: the seal clearance) */
    }
    out->max_re = -INFINITY;
    for (int i = 0; i < n; i++)
        out->max_re = fmax(out->max_re, re[i]);
    /* oscillatory modes: one of each conjugate pair, sorted by frequency (insertion sort, n <= 6) */
    for (int i = 0; i < n; i++) {
        if (!(im[i] > 0.0) || out->n >= 6)
            continue;
        size_t k = out->n++;
        const double wd = im[i], ld = -2.0 * M_PI * re[i] / im[i];
        while (k > 0 && out->wd[k - 1] > wd) {
            out->wd[k] = out->wd[k - 1];
            out->logdec[k] = out->logdec[k - 1];
            k--;
        }
        out->wd[k] = wd;
        out->logdec[k] = ld;
    }
    return RBS_OK;
}

/* ---- issue 22: least-damped mode shape, Q0 ---- */

/* The shape of eigenvalue i of dgeev's right eigenvectors vr (n×n row-major; the pair (i, i+1) with
 * wi[i] > 0 has the vector vr[:, i] + i vr[:, i+1]): whirl sense, the stations' shares of Σ_k |x_k|² + |y_k|². */
static void fill_shape(const double *vr, int n, int i, double wr, double wi, const int *xi, const int *yi, int nst,
                       rbs_mode_shape *out)
{
    double cross = 0.0, tot = 0.0, e3[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < nst; k++) {
        const double complex x = vr[xi[k] * n + i] + I * vr[xi[k] * n + i + 1];
        const double complex y = vr[yi[k] * n + i] + I * vr[yi[k] * n + i + 1];
        cross += cimag(x * conj(y));
        const double e = creal(x * conj(x)) + creal(y * conj(y));
        tot += e;
        if (k < 3)
            e3[k] = e;
    }
    out->ok = 1;
    out->logdec = -2.0 * M_PI * wr / wi;
    out->wd = wi;
    out->whirl = cross > 0.0 ? 1 : -1;
    out->disk_share = tot > 0.0 ? e3[0] / tot : NAN;
    out->journal2_share = tot > 0.0 && nst >= 3 ? e3[1] / tot : NAN;
    out->journal3_share = tot > 0.0 && nst >= 3 ? e3[2] / tot : NAN;
}

static void shape_clear(rbs_mode_shape *out)
{
    memset(out, 0, sizeof *out);
    out->speed = out->logdec = out->wd = out->disk_share = out->journal2_share = out->journal3_share = NAN;
}

/* The shape of one oscillatory eigenvalue of J: the least damped (near = 0) or the one nearest to
 * −δ ωd/(2π) + i ωd relative to its size (near = 1). */
static int shape_select(const double *J, int n, const int *xi, const int *yi, int nst, int near, double twd,
                        double tld, rbs_mode_shape *out, rbs_error *err)
{
    shape_clear(out);
    if (n < 2 || n > RBS_MAX_STATE || nst < 1)
        return rbs_error_set(err, RBS_EINVAL, "mode shape: n = %d, %d stations", n, nst);
    if (near && !(isfinite(twd) && twd > 0.0 && isfinite(tld)))
        return rbs_error_set(err, RBS_EINVAL, "mode shape: target ωd %g rad/s, δ %g (allowed ωd > 0, finite)", twd,
                             tld);
    double A[RBS_MAX_STATE * RBS_MAX_STATE], wr[RBS_MAX_STATE], wi[RBS_MAX_STATE], vr[RBS_MAX_STATE * RBS_MAX_STATE];
    memcpy(A, J, (size_t)(n * n) * sizeof *A);
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, A, n, wr, wi, NULL, 1, vr, n);
    if (info != 0)
        return rbs_error_set(err, RBS_ENUMERIC, "LAPACKE_dgeev failed (info %d)", (int)info);
    const double tre = -tld * twd / (2.0 * M_PI);
    int best = -1;
    double bkey = INFINITY;
    for (int i = 0; i < n; i++)
        if (wi[i] > 0.0) {
            const double d = -2.0 * M_PI * wr[i] / wi[i];
            const double key = near ? hypot(wr[i] - tre, wi[i] - twd) / fmax(hypot(wr[i], wi[i]), hypot(tre, twd)) : d;
            if (key < bkey) {
                bkey = key;
                best = i;
            }
        }
    if (best < 0)
        return rbs_error_set(err, RBS_ENUMERIC, "mode shape: no oscillatory eigenvalue");
    fill_shape(vr, n, best, wr[best], wi[best], xi, yi, nst, out);
    return RBS_OK;
}

int rbs_stability_least_damped(const double *J, int n, const int *xi, const int *yi, int nst, rbs_mode_shape *out,
                               rbs_error *err)
{
    return shape_select(J, n, xi, yi, nst, 0, NAN, NAN, out, err);
}

int rbs_stability_mode_near(const double *J, int n, const int *xi, const int *yi, int nst, double wd, double logdec,
                            rbs_mode_shape *out, rbs_error *err)
{
    return shape_select(J, n, xi, yi, nst, 1, wd, logdec, out, err);
}

int rbs_stability_rotor_mode_near(const rbs_rotor *r, double wd, double logdec, rbs_mode_shape *out, rbs_error *err)
{
    double y[RBS_MAX_STATE], J[RBS_MAX_STATE * RBS_MAX_STATE];
    int st = linearise(r, y, J, err);
    if (st != RBS_OK) {
        shape_clear(out);
        return st;
    }
    int xi[RBS_MAX_STATE / 4], yi[RBS_MAX_STATE / 4];
    const int nst = station_indices(r, xi, yi);
    return rbs_stability_mode_near(J, (int)rbs_rotor_nstate(r), xi, yi, nst, wd, logdec, out, err);
}

/* ---- one tracker of modes and their δ = 0 crossings ---- */

#define TRACK_MAX 16 /* modes per speed the tracker follows at most */

size_t rbs_stability_track(const double *speed, const size_t *n_modes, const double *wd, const double *logdec,
                           size_t stride, size_t n, size_t max_modes, rbs_crossing *out, size_t cap)
{
    if (!speed || !n_modes || !wd || !logdec)
        return 0;
    if (max_modes > TRACK_MAX)
        max_modes = TRACK_MAX;
    if (max_modes > stride)
        max_modes = stride;
    size_t total = 0, prev = n;
    for (size_t i = 0; i < n; i++) {
        const size_t nm = n_modes[i] < max_modes ? n_modes[i] : max_modes;
        int any = 0;
        for (size_t k = 0; k < nm; k++)
            any |= isfinite(logdec[i * stride + k]);
        if (!any || !isfinite(speed[i]))
            continue;
        if (prev != n) {
            const size_t np = n_modes[prev] < max_modes ? n_modes[prev] : max_modes;
            int used_p[TRACK_MAX] = {0}, used_i[TRACK_MAX] = {0};
            for (size_t round = 0; round < nm && round < np; round++) {
                double best = INFINITY;
                size_t bp = 0, bi = 0;
                for (size_t p = 0; p < np; p++)
                    for (size_t k = 0; k < nm; k++) {
                        if (used_p[p] || used_i[k])
                            continue;
                        /* distance of the eigenvalues λ = −δ ωd/(2π) + i ωd, relative to their size */
                        const double a = wd[prev * stride + p], b = wd[i * stride + k];
                        const double ra = -logdec[prev * stride + p] * a / (2.0 * M_PI);
                        const double rb = -logdec[i * stride + k] * b / (2.0 * M_PI);
                        const double dist = hypot(a - b, ra - rb) / fmax(fmax(hypot(a, ra), hypot(b, rb)), 1e-300);
                        if (dist < best) {
                            best = dist;
                            bp = p;
                            bi = k;
                        }
                    }
                if (!(best < 0.5))
                    break;
                used_p[bp] = used_i[bi] = 1;
                const double d0 = logdec[prev * stride + bp], d1 = logdec[i * stride + bi];
                const int dir = (d0 >= 0.0 && d1 < 0.0) ? 1 : ((d0 < 0.0 && d1 >= 0.0) ? -1 : 0);
                if (dir && isfinite(d0) && isfinite(d1)) {
                    const double f = d0 / (d0 - d1);
                    if (out && total < cap) {
                        rbs_crossing *x = &out[total];
                        memset(x, 0, sizeof *x);
                        x->speed = speed[prev] + (speed[i] - speed[prev]) * f;
                        x->frequency = wd[prev * stride + bp] + (wd[i * stride + bi] - wd[prev * stride + bp]) * f;
                        x->direction = dir;
                        x->mode = (int)bp + 1;
                        x->disk_share = NAN;
                    }
                    total++;
                }
            }
        }
        prev = i;
    }
    /* ascending speed (the pairs of one speed interval are found nearest first) */
    const size_t nx = out ? (total < cap ? total : cap) : 0;
    for (size_t a = 1; a < nx; a++)
        for (size_t b = a; b > 0 && out[b - 1].speed > out[b].speed; b--) {
            const rbs_crossing t = out[b];
            out[b] = out[b - 1];
            out[b - 1] = t;
        }
    return total;
}

int rbs_stability_journal_mode(const rbs_crossing *x)
{
    if (!x || !isfinite(x->disk_share))
        return -1;
    return x->disk_share < RBS_JOURNAL_MODE_SHARE;
}

size_t rbs_stability_method_crossings(const rbs_method_result *mr, rbs_crossing *out, size_t cap, int *oom)
{
    if (oom)
        *oom = 0;
    if (!mr || !mr->modes || !mr->n_speeds)
        return 0;
    const size_t n = mr->n_speeds, S = 6;
    double *buf = malloc((n * (1 + 2 * S)) * sizeof *buf);
    size_t *nm = malloc(n * sizeof *nm);
    if (!buf || !nm) {
        free(buf);
        free(nm);
        if (oom)
            *oom = 1;
        return 0;
    }
    double *sp = buf, *wd = buf + n, *ld = buf + n + n * S;
    for (size_t i = 0; i < n; i++) {
        const rbs_modes *md = &mr->modes[i];
        sp[i] = mr->speeds[i].speed;
        nm[i] = md->n < S ? md->n : S;
        for (size_t k = 0; k < S; k++) {
            wd[i * S + k] = k < nm[i] ? md->wd[k] : NAN;
            ld[i * S + k] = k < nm[i] ? md->logdec[k] : NAN;
        }
    }
    const size_t c = rbs_stability_track(sp, nm, wd, ld, S, n, S, out, cap);
    free(buf);
    free(nm);
    return c;
}

int rbs_stability_mode_shape(const rbs_rotor *r, rbs_mode_shape *out, rbs_error *err)
{
    double y[RBS_MAX_STATE], J[RBS_MAX_STATE * RBS_MAX_STATE];
    int st = linearise(r, y, J, err);
    if (st != RBS_OK) {
        shape_clear(out);
        return st;
    }
    int xi[RBS_MAX_STATE / 4], yi[RBS_MAX_STATE / 4];
    const int nst = station_indices(r, xi, yi);
    st = rbs_stability_least_damped(J, (int)rbs_rotor_nstate(r), xi, yi, nst, out, err);
    out->speed = rbs_rotor_speed(r);
    return st;
}

/* ---- issue 23: every mode's shape ---- */

int rbs_stability_shapes(const double *J, int n, const int *xi, const int *yi, int nst, rbs_mode_shape *out,
                         size_t cap, size_t *n_out, rbs_error *err)
{
    *n_out = 0;
    if (n < 2 || n > RBS_MAX_STATE || nst < 1 || nst > n / 2)
        return rbs_error_set(err, RBS_EINVAL, "mode shapes: n = %d, %d stations", n, nst);
    double A[RBS_MAX_STATE * RBS_MAX_STATE], wr[RBS_MAX_STATE], wi[RBS_MAX_STATE], vr[RBS_MAX_STATE * RBS_MAX_STATE];
    memcpy(A, J, (size_t)(n * n) * sizeof *A);
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, A, n, wr, wi, NULL, 1, vr, n);
    if (info != 0)
        return rbs_error_set(err, RBS_ENUMERIC, "LAPACKE_dgeev failed (info %d)", (int)info);
    /* the oscillatory eigenvalues by ascending frequency (insertion sort of their indices; n <= RBS_MAX_STATE) */
    int idx[RBS_MAX_STATE];
    size_t m = 0;
    for (int i = 0; i < n; i++) {
        if (!(wi[i] > 0.0))
            continue;
        size_t k = m++;
        while (k > 0 && wi[idx[k - 1]] > wi[i]) {
            idx[k] = idx[k - 1];
            k--;
        }
        idx[k] = i;
    }
    for (size_t k = 0; k < m && k < cap; k++) {
        shape_clear(&out[k]);
        fill_shape(vr, n, idx[k], wr[idx[k]], wi[idx[k]], xi, yi, nst, &out[k]);
    }
    *n_out = m < cap ? m : cap;
    return RBS_OK;
}

int rbs_stability_rotor_shapes(const rbs_rotor *r, rbs_mode_shape *out, size_t cap, size_t *n_out, rbs_error *err)
{
    double y[RBS_MAX_STATE], J[RBS_MAX_STATE * RBS_MAX_STATE];
    *n_out = 0;
    int st = linearise(r, y, J, err);
    if (st != RBS_OK)
        return st;
    int xi[RBS_MAX_STATE / 4], yi[RBS_MAX_STATE / 4];
    const int nst = station_indices(r, xi, yi);
    st = rbs_stability_shapes(J, (int)rbs_rotor_nstate(r), xi, yi, nst, out, cap, n_out, err);
    for (size_t k = 0; k < *n_out; k++)
        out[k].speed = rbs_rotor_speed(r);
    return st;
}

/* largest real part of the oscillatory eigenvalues of J with Q added; *wd the frequency of that one */
static int q_growth(const double *J, int n, int ix, int iy, int ax, int ay, double mass, double Q, double *g,
                    double *wd, rbs_error *err)
{
    double A[RBS_MAX_STATE * RBS_MAX_STATE], re[RBS_MAX_STATE], im[RBS_MAX_STATE];
    memcpy(A, J, (size_t)(n * n) * sizeof *A);
    A[ax * n + iy] -= Q / mass;
    A[ay * n + ix] += Q / mass;
    const int st = rbs_stability_eigen(A, n, re, im, err);
    if (st != RBS_OK)
        return st;
    *g = -INFINITY;
    *wd = NAN;
    for (int i = 0; i < n; i++)
        if (im[i] > 0.0 && re[i] > *g) {
            *g = re[i];
            *wd = im[i];
        }
    if (!isfinite(*g))
        return rbs_error_set(err, RBS_ENUMERIC, "Q0: no oscillatory eigenvalue at Q = %g N/m", Q);
    return RBS_OK;
}

int rbs_stability_q0(const double *J, int n, int ix, int iy, int ax, int ay, double mass, double *q0, double *wd,
                     rbs_error *err)
{
    *q0 = *wd = NAN;
    if (n < 2 || n > RBS_MAX_STATE || !(mass > 0.0) || ix < 0 || iy < 0 || ax < 0 || ay < 0 || ix >= n || iy >= n ||
        ax >= n || ay >= n)
        return rbs_error_set(err, RBS_EINVAL, "Q0: n = %d, indices %d %d %d %d, mass %g", n, ix, iy, ax, ay, mass);
    double g, w;
    int st = q_growth(J, n, ix, iy, ax, ay, mass, 0.0, &g, &w, err);
    if (st != RBS_OK)
        return st;
    if (g >= 0.0) {
        *q0 = 0.0;
        *wd = w;
        return RBS_OK;
    }
    double wmax = 0.0, re[RBS_MAX_STATE], im[RBS_MAX_STATE];
    if ((st = rbs_stability_eigen(J, n, re, im, err)) != RBS_OK)
        return st;
    for (int i = 0; i < n; i++)
        wmax = fmax(wmax, fabs(im[i]));
    double lo = 0.0, hi = 1e-6 * mass * wmax * wmax;
    for (int k = 0;; k++) {
        if ((st = q_growth(J, n, ix, iy, ax, ay, mass, hi, &g, &w, err)) != RBS_OK)
            return st;
        if (g >= 0.0)
            break;
        lo = hi;
        hi *= 2.0;
        if (k > 200)
            return rbs_error_set(err, RBS_ENUMERIC, "Q0: still stable at Q = %g N/m", hi);
    }
    while (hi - lo > 1e-10 * hi) {
        const double mid = 0.5 * (lo + hi);
        if ((st = q_growth(J, n, ix, iy, ax, ay, mass, mid, &g, &w, err)) != RBS_OK)
            return st;
        if (g >= 0.0)
            hi = mid;
        else
            lo = mid;
    }
    *q0 = 0.5 * (lo + hi);
    if ((st = q_growth(J, n, ix, iy, ax, ay, mass, *q0, &g, &w, err)) != RBS_OK)
        return st;
    *wd = w;
    return RBS_OK;
}

int rbs_stability_rotor_q0(const rbs_rotor *r, double *q0, double *wd, rbs_error *err)
{
    double y[RBS_MAX_STATE], J[RBS_MAX_STATE * RBS_MAX_STATE];
    *q0 = *wd = NAN;
    int st = linearise(r, y, J, err);
    if (st != RBS_OK)
        return st;
    const int n = (int)rbs_rotor_nstate(r);
    double mass, unb;
    rbs_rotor_disk_linear(r, y, rbs_rotor_speed(r), &mass, &unb);
    return rbs_stability_q0(J, n, 0, 1, n / 2, n / 2 + 1, mass, q0, wd, err);
}

/* ---- linear unbalance response with phase (Bode plot) ----
 * The same linear system as the unbalance response in rbs_stability_modes, (iΩ I − J) Z = F with
 * F = (M1 E1 Ω²/m1)·(1, −i) in the disk's acceleration rows, returning the complex displacements of the disk
 * and both journals instead of |Y1|/C. */
int rbs_stability_unbalance_response(const rbs_rotor *r, double zre[6], double zim[6], double *eq, rbs_error *err)
{
    double y[RBS_MAX_STATE], J[RBS_MAX_STATE * RBS_MAX_STATE];
    int st = linearise(r, y, J, err);
    if (st != RBS_OK)
        return st;
    const int n = (int)rbs_rotor_nstate(r);
    if (eq)
        memcpy(eq, y, (size_t)n * sizeof *y);
    const double W = rbs_rotor_speed(r);
    lapack_complex_double Z[RBS_MAX_STATE];
    const lapack_int info = unbalance_solve(r, y, J, W, Z);
    if (info != 0)
        return rbs_error_set(err, RBS_ENUMERIC, "linear unbalance response at %g rad/s: singular system (zgesv info %d)",
                             W, (int)info);
    for (int j = 0; j < 6; j++) { /* the first three stations' positions; NaN beyond the rotor's */
        zre[j] = j < n / 2 ? creal(Z[j]) : NAN;
        zim[j] = j < n / 2 ? cimag(Z[j]) : NAN;
    }
    return RBS_OK;
}
