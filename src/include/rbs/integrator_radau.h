/* rbs/integrator_radau.h (private) — the integrator's workspace, shared by src/core/integrator.c (the
 * Dormand–Prince and Rosenbrock methods, the switching, the public calls) and src/core/integrator_radau.c (the
 * implicit Runge–Kutta method Radau IIA of order 5, rbs_ode_opts.stiff_method = RBS_STIFF_RADAU), which is a
 * file of its own so that integrator.c stays below 1200 lines (house rule); nothing here is public. */
#ifndef RBS_INTEGRATOR_RADAU_H
#define RBS_INTEGRATOR_RADAU_H

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stddef.h>

#include "rbs/error.h"
#include "rbs/integrator.h"

/* The Radau IIA method's state between steps and its work arrays (allocated in rbs_integrator_new). */
typedef struct rbs_radau {
    int first;          /* no collocation polynomial yet (a switch or reset): zero starting values and the
                         * second filtering of the error estimate (RADAU5's FIRST) */
    int reject;         /* the last attempt was rejected (RADAU5's REJECT) */
    int caljac;         /* J is of the current state y (a rejection then only refactors) */
    int dec_ok;         /* E1, E2 are factored for J and step dec_h */
    double dec_h, hold; /* the factored step; the last accepted step (starting values) */
    double faccon, theta; /* Newton's contraction bookkeeping (RADAU5's FACCON, THETA) */
    double hacc, erracc; /* Gustafsson's controller: the previous accepted step and its error */
    unsigned long nacc; /* accepted Radau steps since the switch */
    double gam, alp, bet, fnewt; /* γ, α, β of A⁻¹'s eigenvalues; Newton's stopping accuracy */
    double *blk, *z1, *z2, *z3, *f1, *f2, *f3, *cont, *c1, *c2, *c3, *scal;
    double *e1;                 /* (γ/h I − J)⁻¹ (m×m, column-major), then dgetri's work */
    double complex *e2;         /* ((α + iβ)/h I − J)⁻¹ (m×m, column-major), then zgetri's work */
    lapack_int *piv1, *piv2;    /* LAPACK's pivots of e1 and e2 */
} rbs_radau;

struct rbs_integrator;

/* The Radau arrays for dimension n (calloc'ed; free with rbs_integrator_radau_free, NULL-safe). */
int rbs_integrator_radau_alloc(rbs_radau *r, size_t n);
void rbs_integrator_radau_free(rbs_radau *r);
/* A fresh start (reset, or a switch from Dormand–Prince): no collocation polynomial, J to be evaluated. */
void rbs_integrator_radau_start(struct rbs_integrator *it);
/* One accepted Radau step (or an error), never past t_limit; *h_taken = the step's size. */
int rbs_integrator_radau_step(struct rbs_integrator *it, double t_limit, double *h_taken, rbs_error *err);

struct rbs_integrator {
    size_t n, np; /* dimension, and it rounded up to even (the arrays' length) */
    rbs_ode_rhs f;
    void *ctx;
    rbs_ode_opts o;
    double t, tprev, h, lfacold; /* lfacold: log of the previous accepted step's error norm (>= 1e-4) */
    double *blk; /* one allocation for all arrays (y/ynew and k1/k7 swap) */
    double *y, *ynew, *k1, *k2, *k3, *k4, *k5, *k6, *k7, *ys, *atol, *rc; /* rc: 5 × np dense coefficients */
    double *q; /* the error terms' scratch */
    rbs_integrator_stats st;
    /* the Rosenbrock method and the switching (stiff != RBS_STIFF_OFF) */
    int meth;               /* method of the next step: 0 Dormand–Prince, 1 Rosenbrock */
    int last_meth;          /* of the last accepted step */
    int iasti, nonsti;      /* Hairer's stiffness detection counters */
    double hsti;            /* sum of the step sizes of the current run of stiff-flagged steps */
    int nback;              /* accepted Rosenbrock steps in a row that would be cheaper explicit */
    int need_jac, ros_rej;  /* J is of an earlier state; the last Rosenbrock attempt was rejected */
    unsigned long ros_nacc; /* accepted Rosenbrock steps since the switch (Gustafsson's controller) */
    double hacc, erracc, rho;
    double ros_tolfac;      /* the Rosenbrock error test's tolerance factor (rbs_ode_opts.stiff_tol, >= 1) */
    size_t m;               /* order of the linear systems: n, or n/2 for a second-order system */
    double *rblk, *J, *E, *ft, *ak[6], *pv;
    lapack_int *piv;
    rbs_radau rad;          /* the Radau IIA method's state and work arrays (stiff_method RBS_STIFF_RADAU) */
};

/* The size h of the next attempt: the proposal it->h, at most h_max, stretched to end on t_limit when it
 * would end within 1 % of it (Hairer's DOPRI5: otherwise rounding leaves a sliver of ~1e-16 t that fails
 * the underflow test; h_max is kept to 1e-6 relative, so that what remains after an h_max step is never a
 * rounding sliver either; *last = 1 then). A step below 1e-15 |t| ends the run: RBS_INTEG_DOMAIN when it
 * was shrunk by the RHS's refusals (domain_fail: the state is at the domain's edge), else RBS_ENUMERIC. All
 * three methods; inline here, since Dormand–Prince calls it at every step. */
static inline int rbs_integrator_step_size(const struct rbs_integrator *it, double t_limit, int domain_fail,
                                           double *h_out, int *last, rbs_error *err)
{
    double h = it->h;
    if (it->o.h_max > 0.0 && h > it->o.h_max)
        h = it->o.h_max;
    *last = 0;
    if (it->t + 1.01 * h >= t_limit) {
        const double rest = t_limit - it->t;
        if (!(it->o.h_max > 0.0) || rest <= it->o.h_max * (1.0 + 1e-6)) {
            h = rest;
            *last = 1;
        }
    }
    *h_out = h;
    if (!(h > 0.0) || h < 1e-15 * fmax(fabs(it->t), 1e-300)) {
        if (domain_fail)
            return rbs_error_set(err, RBS_INTEG_DOMAIN, "integrator: state left the model's range at t = %.6g s",
                                 it->t);
        return rbs_error_set(err, RBS_ENUMERIC, "integrator: step size underflow at t = %.6g s", it->t);
    }
    return RBS_OK;
}

/* An accepted step of any method ends at t_new: the previous time kept for the dense output, ynew becomes y
 * and k7 (f at the new state) k1 of the next step (FSAL), by swapping the arrays. */
static inline void rbs_integrator_advance(struct rbs_integrator *it, double t_new)
{
    it->tprev = it->t;
    it->t = t_new;
    double *tmp = it->k1;
    it->k1 = it->k7;
    it->k7 = tmp;
    tmp = it->y;
    it->y = it->ynew;
    it->ynew = tmp;
    it->st.naccept++;
}

#endif
