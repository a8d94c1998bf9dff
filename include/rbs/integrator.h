/* rbs/integrator.h — error-controlled Dormand–Prince 5(4) with 4th-order dense output (doc/method.md §4).
 * One workspace per thread; nothing is allocated after rbs_integrator_new. */
#ifndef RBS_INTEGRATOR_H
#define RBS_INTEGRATOR_H

#include <stddef.h>
#include "rbs/error.h"

/* ODE right-hand side: dydt = f(t, y). Return 0, or non-zero when y is outside the problem's domain
 * (the step is then rejected and retried smaller; persistent failure ends with RBS_INTEG_DOMAIN). */
typedef int (*rbs_ode_rhs)(double t, const double *y, double *dydt, void *ctx);

typedef struct rbs_ode_opts {
    double rtol;         /* relative tolerance (> 0) */
    const double *atol;  /* absolute tolerance per component (length n), or NULL for rtol × 1 */
    double h_init;       /* first step guess [s] (> 0) */
    double h_max;        /* largest step [s], 0 = unlimited */
    double fixed_h;      /* > 0: fixed steps of this size, no error control (tests, naive reference) */
    volatile const int *cancel; /* NULL, or a stop flag read every RBS_INTEG_CANCEL_EVERY step attempts:
                                 * when non-zero, rbs_integrator_step returns RBS_EINTR */
} rbs_ode_opts;

#define RBS_INTEG_CANCEL_EVERY 1024u

enum { RBS_INTEG_DOMAIN = 100 };  /* status: the RHS kept reporting "outside the domain" */

typedef struct rbs_integrator rbs_integrator;

int rbs_integrator_new(rbs_integrator **out, size_t n, rbs_error *err);
void rbs_integrator_free(rbs_integrator *it);

/* Start at (t0, y0). f and ctx are kept until the next reset. */
int rbs_integrator_reset(rbs_integrator *it, rbs_ode_rhs f, void *ctx, const rbs_ode_opts *o, double t0,
                         const double *y0, rbs_error *err);

/* Take one accepted step, never past t_limit. Returns RBS_OK, RBS_INTEG_DOMAIN (the RHS reported
 * "outside" through 30 successive step reductions), RBS_ENUMERIC (non-finite error estimate or the
 * step underflowed), or RBS_EINTR (the options' cancel flag was set; the state is the last accepted one). */
int rbs_integrator_step(rbs_integrator *it, double t_limit, rbs_error *err);

/* Dense output of components [i0, i0+count) at t in [t_prev, t] of the last step (4th order). */
void rbs_integrator_dense(const rbs_integrator *it, double t, size_t i0, size_t count, double *out);

/* The same dense polynomial of component i in the power basis: y_i(t_prev + θ h) = Σ_k a[k] θ^k, θ in [0, 1],
 * h = t − t_prev (a[1] = h f_i(t_prev), and its θ-derivative at 1 is h f_i(t)). */
void rbs_integrator_dense_poly(const rbs_integrator *it, size_t i, double a[5]);

double rbs_integrator_t(const rbs_integrator *it);
double rbs_integrator_t_prev(const rbs_integrator *it);
const double *rbs_integrator_y(const rbs_integrator *it);
double rbs_integrator_h(const rbs_integrator *it);   /* next step size proposal */

typedef struct rbs_integrator_stats {
    unsigned long nfev, naccept, nreject;
} rbs_integrator_stats;
rbs_integrator_stats rbs_integrator_get_stats(const rbs_integrator *it);

#endif
