/* rbs/integrator.h — error-controlled Dormand–Prince 5(4) with 4th-order dense output, and for stiff stretches
 * the Rosenbrock method RODAS or the implicit Radau IIA (doc/method.md §4).
 * One workspace per thread; nothing is allocated after rbs_integrator_new. */
#ifndef RBS_INTEGRATOR_H
#define RBS_INTEGRATOR_H

#include <stddef.h>
#include "rbs/error.h"

/* ODE right-hand side: dydt = f(t, y). Return 0, or non-zero when y is outside the problem's domain
 * (the step is then rejected and retried smaller; persistent failure ends with RBS_INTEG_DOMAIN). */
typedef int (*rbs_ode_rhs)(double t, const double *y, double *dydt, void *ctx);

/* ∂f/∂y at (t, y) into J (n×n, row-major) and ∂f/∂t into ft (length n) for the linearly implicit method.
 * Return 0, or non-zero when y is outside the problem's domain (the step is then retried smaller). */
typedef int (*rbs_ode_jac)(double t, const double *y, double *J, double *ft, void *ctx);

/* Which method steps (rbs_ode_opts.stiff): Dormand–Prince only (the default); Dormand–Prince with Hairer's
 * stiffness detection switching to the L-stable Rosenbrock method RODAS where the step is held by stability
 * below stiff_h, and back where the explicit method is the cheaper (see integrator.c); the Rosenbrock
 * method only (tests, references). "Rosenbrock" below stands for the stiff method of stiff_method. */
enum { RBS_STIFF_OFF = 0, RBS_STIFF_AUTO = 1, RBS_STIFF_ALWAYS = 2 };
/* The stiff method (rbs_ode_opts.stiff_method) of RBS_STIFF_AUTO's stiff stretches and of RBS_STIFF_ALWAYS:
 * the Rosenbrock method RODAS 4(3) (the default), or the 3-stage Radau IIA collocation method of order 5
 * (stage order 3, L-stable, stiffly accurate; Hairer & Wanner's RADAU5: simplified Newton on the transformed
 * stage system, its error estimate and step control; src/core/integrator_radau.c). */
enum { RBS_STIFF_RODAS = 0, RBS_STIFF_RADAU = 1 };

typedef struct rbs_ode_opts {
    double rtol;         /* relative tolerance (> 0) */
    const double *atol;  /* absolute tolerance per component (length n), or NULL for rtol × 1 */
    double h_init;       /* first step guess [s] (> 0) */
    double h_max;        /* largest step [s], 0 = unlimited */
    double fixed_h;      /* > 0: fixed steps of this size, no error control (tests, naive reference) */
    volatile const int *cancel; /* NULL, or a stop flag read every RBS_INTEG_CANCEL_EVERY step attempts:
                                 * when non-zero, rbs_integrator_step returns RBS_EINTR */
    int stiff;           /* RBS_STIFF_OFF (0), RBS_STIFF_AUTO or RBS_STIFF_ALWAYS; the last two need jac */
    rbs_ode_jac jac;     /* ∂f/∂y and ∂f/∂t (NULL with RBS_STIFF_OFF) */
    size_t second_order; /* m > 0 when n = 2m and f_i(t, y) = y_{m+i} exactly for i < m (a second-order
                          * system in positions and velocities): the Rosenbrock solves reduce to m×m; 0: n×n */
    double stiff_h;      /* RBS_STIFF_AUTO: switch only where the Dormand–Prince step is held below this
                          * [s] by stability (e.g. a fraction of the forcing period), and back where its
                          * stable step would exceed 1.5× it; 0: switch on stiffness alone */
    double stiff_tol;    /* the Rosenbrock method's error test at rtol and atol times this factor (>= 1; 0: 1,
                          * the same test as the explicit method's). Off in the sweeps: see integrator.c for
                          * what a factor of 10–100 breaks there */
    int stiff_method;    /* RBS_STIFF_RODAS (0, the default) or RBS_STIFF_RADAU (1) */
    int no_dense;        /* 1: the run never asks for dense output (rbs_integrator_dense, _dense_poly), so the
                          * accepted steps skip its coefficients; the steps and solution are the same bits
                          * (the Floquet shots and the Lyapunov tangent, issue 24); 0: dense output */
} rbs_ode_opts;

#define RBS_INTEG_CANCEL_EVERY 1024u
#define RBS_INTEG_ROS_NMAX 64 /* largest dimension of the Rosenbrock method (stack work vectors) */

/* a state the RHS kept refusing ends the step with RBS_INTEG_DOMAIN (rbs/error.h) */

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
 * h = t − t_prev; a[0] = y_i(t_prev), Σ a[k] = y_i(t) (to rounding). After a Dormand–Prince step a[1] = h f_i(t_prev)
 * and the θ-derivative at 1 is h f_i(t) (Hermite ends); after a Rosenbrock or Radau step (a[4] = 0) not: RODAS's
 * order-3 extension and Radau's collocation cubic only interpolate. */
void rbs_integrator_dense_poly(const rbs_integrator *it, size_t i, double a[5]);

double rbs_integrator_t(const rbs_integrator *it);
double rbs_integrator_t_prev(const rbs_integrator *it);
const double *rbs_integrator_y(const rbs_integrator *it);
double rbs_integrator_h(const rbs_integrator *it);   /* next step size proposal */

typedef struct rbs_integrator_stats {
    unsigned long nfev, naccept, nreject;
    /* the Rosenbrock method's work: Jacobians (jac calls), LU decompositions, linear solves, its accepted
     * steps, and the switches between the methods (RBS_STIFF_AUTO); nfev counts its RHS calls too */
    unsigned long njac, ndec, nsol, nros, nswitch;
    /* the Radau method's work: its accepted steps, simplified Newton iterations (3 RHS calls each, counted
     * in nfev too), real (γ) and complex (α ± iβ) decompositions and solves (the error estimate's solve is a
     * real one); njac counts its Jacobians */
    unsigned long nrad, nnewt, nrdec, nrsol, ncdec, ncsol;
} rbs_integrator_stats;

/* What the Rosenbrock method's extra work costs in RHS evaluations: the RHS-equivalent work of a run is
 * nfev + RBS_COST_JAC njac + RBS_COST_DEC ndec + RBS_COST_SOL nsol. Unit: the CPU instructions of one RHS
 * evaluation inside a Dormand–Prince step (its stage arithmetic included: 1330 instructions on
 * paper-geometry, traditional, 720 rad/s; valgrind --tool=callgrind of tests/experiments/whip_probe.c). The
 * analytic 12×12 Jacobian with ∂f/∂t costs 3000 (2.3), a 6×6 solve 650 (0.5); RBS_COST_DEC is the matrix,
 * its LU and inverse (7500) and the rest of the step's vector arithmetic (1300) per attempt: 6.6. A whole
 * Rosenbrock step (6 RHS, 1 Jacobian, 1 decomposition, 6 solves) is 17.9, three explicit steps. */
#define RBS_COST_JAC 2.3
#define RBS_COST_DEC 6.6
#define RBS_COST_SOL 0.5
/* The Radau method's (same unit; callgrind of whip_probe, paper-geometry, traditional, 720 rad/s from its
 * coast-down state, Radau only, 10 revolutions, integrator_radau.c built with -fno-inline so that each
 * operation is a function of its own): a real decomposition (the reduced 6×6 matrix, LAPACK's dgetf2 and
 * dgetri: 7680 instructions), a complex one (zgetf2 and zgetri: 11 450), a real solve (the reduction and
 * the 6×6 product with the inverse: 690), a complex one (2090); per Newton iteration the rest of the step's
 * arithmetic (stage states, transformations, norms, starting values, dense output, step control) beyond
 * its 3 RHS calls and 2 solves, fitted so that the formula gives the run's 78.8 M instructions: 0.6. The
 * LAPACK calls are most of a decomposition at this size (dgetri alone 5000 instructions); a written-out
 * 6×6 LU took 1680 and 3790 (doc/method.md §4), but linear algebra stays with LAPACK here. */
#define RBS_COST_NEWT 0.6
#define RBS_COST_RDEC 5.8
#define RBS_COST_RSOL 0.52
#define RBS_COST_CDEC 8.6
#define RBS_COST_CSOL 1.57
double rbs_integrator_work(const rbs_integrator_stats *s);

/* The method of the last accepted step: 0 Dormand–Prince, 1 the stiff method (Rosenbrock or Radau). */
int rbs_integrator_method(const rbs_integrator *it);
rbs_integrator_stats rbs_integrator_get_stats(const rbs_integrator *it);

#endif
