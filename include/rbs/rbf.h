/* rbs/rbf.h — radial-basis-function interpolation of scattered 2-D samples (paper §4, SPEC §3.4). */
#ifndef RBS_RBF_H
#define RBS_RBF_H

#include <stddef.h>
#include "rbs/error.h"

typedef enum {
    RBS_RBF_LINEAR = 1,   /* φ = r      (polyharmonic k = 1), linear tail */
    RBS_RBF_CUBIC = 3,    /* φ = r³     (k = 3, default), linear tail */
    RBS_RBF_QUINTIC = 5,  /* φ = r⁵     (k = 5), quadratic tail: r⁵ is conditionally p.d. of order 3 */
    RBS_RBF_TPS = 2       /* φ = r² log r (thin plate), linear tail */
} rbs_rbf_kernel;

#define RBS_RBF_MIN_POINTS 6

typedef struct rbs_rbf rbs_rbf;

/* Fit f(p) = Σ λ_i φ(‖p − p_i‖) + polynomial tail through (px[i], py[i]) -> h[i], i < n, solving the
 * (n+m)×(n+m) saddle-point system once with LAPACK (dgesv). Rejects n < 6, duplicate points (naming
 * both indices) and a singular system. The object copies what it needs; free with rbs_rbf_free. */
int rbs_rbf_new(rbs_rbf **out, rbs_rbf_kernel kernel, size_t n, const double *px, const double *py,
                const double *h, rbs_error *err);
void rbs_rbf_free(rbs_rbf *f);

/* Interpolant at (x, y), no clamping. Thread-safe (read-only). */
double rbs_rbf_eval(const rbs_rbf *f, double x, double y);

/* Clamp (x, y) into the bounding box of the samples; returns 1 if either coordinate moved. */
int rbs_rbf_clamp(const rbs_rbf *f, double *x, double *y);

/* Interpolant at the clamped point; increments *clamp_count (if not NULL) when clamping happened. */
double rbs_rbf_eval_clamped(const rbs_rbf *f, double x, double y, unsigned long *clamp_count);

/* Leave-one-out cross validation: refit without sample i, error at p_i, for every i.
 * rms and max absolute errors (units of h). */
int rbs_rbf_loo(const rbs_rbf *f, double *rms, double *max_abs, rbs_error *err);

/* Bounding box of the samples. */
void rbs_rbf_bounds(const rbs_rbf *f, double *xmin, double *xmax, double *ymin, double *ymax);
size_t rbs_rbf_size(const rbs_rbf *f);
rbs_rbf_kernel rbs_rbf_kernel_of(const rbs_rbf *f);

/* Kernel name <-> enum ("linear", "cubic", "quintic", "thin-plate"). Returns 0 on unknown name. */
rbs_rbf_kernel rbs_rbf_kernel_parse(const char *name);
const char *rbs_rbf_kernel_name(rbs_rbf_kernel k);

#endif
