/* rbs/rotor.h — the 3-mass rotor-bearing-seal model at one speed (doc/method.md §3, paper Eq. 9): the 12-state
 * right-hand side, static equilibrium and Jacobian. */
#ifndef RBS_ROTOR_H
#define RBS_ROTOR_H

#include <stddef.h>

#include "rbs/error.h"
#include "rbs/model.h"

#define RBS_NSTATE 12   /* the state size of the default topology, threemass */
#define RBS_MAX_STATE 12 /* the largest state of any rotor topology (stack arrays; src/include/rbs/rotor_type.h) */
/* State layout: X1 Y1 X2 Y2 X3 Y3 [m], then their time derivatives [m/s]. Index 1 = disk, 2/3 = journals. */

typedef struct rbs_rotor rbs_rotor;

/* A seal-coefficient source (src/include/rbs/coeff_source.h: traditional, vp, or a caller's own record). */
struct rbs_coeff_source_type;

/* Per-thread evaluation context for one model and method (RBS_METHOD_*: the index of its coefficient source
 * in the registry; RBS_EINVAL for another number, or for VP without fitted surfaces). The model must outlive
 * the context; *out is NULL on failure. */
int rbs_rotor_new(rbs_rotor **out, const rbs_model *m, int method, rbs_error *err);
/* The same with the coefficient source src (a registered record or the caller's own, which must outlive the
 * context); rbs_rotor_method is then src's registry index, -1 for an unregistered one. */
int rbs_rotor_new_source(rbs_rotor **out, const rbs_model *m, const struct rbs_coeff_source_type *src,
                         rbs_error *err);
void rbs_rotor_free(rbs_rotor *r); /* accepts NULL */

/* Prepare speed omega [rad/s] > 0: the bearing and seal models' and the coefficient source's per-speed part
 * (traditional: Childs' ε-independent numbers once per speed; VP: the surfaces reduced to a 1-D table in ε
 * of (K0, D0, Mf, τ) at this ω, refined until it matches the direct RBF evaluation to 1e-10 (relative) at
 * test points between nodes). fast = 0 keeps direct evaluation (for VP: RBF + Childs' formulas at every RHS
 * call, the reference path). */
int rbs_rotor_set_speed(rbs_rotor *r, double omega, int fast, rbs_error *err);

/* Right-hand side dy/dt at time t [s] (ODE callback: ctx is the rbs_rotor). Returns 0, or 1 when the state
 * is outside the model's range (a journal at ρ >= 1 or the disk at ε >= 1: contact). Never allocates. */
int rbs_rotor_rhs(double t, const double *y, double *dydt, void *ctx);

/* Seal coefficients K, D, Mf, τ the RHS uses at disk eccentricity eps: the coefficient source's (its table
 * when prepared fast), zeros for a seal model that reads none. 0, or 1 when unavailable at eps. */
int rbs_rotor_seal_at(const rbs_rotor *r, double eps, rbs_seal_coeffs *c);

/* 1 when the source's data are clamped at state y (VP: ε or ω outside the sample box); 0 for traditional. */
int rbs_rotor_clamped(const rbs_rotor *r, const double *y);

/* Static equilibrium at the current speed (no unbalance, zero velocities): Newton with a backtracking
 * line search on the scaled static balance, journals kept inside the clearance. y receives the full state
 * (velocities 0); *residual the final max |force| / total weight. */
int rbs_rotor_equilibrium(const rbs_rotor *r, double *y, double *residual, rbs_error *err);

/* Static force balance residual [N] (6 values) at positions q (6 values): threemass; NaN for another topology. */
void rbs_rotor_static_residual(const rbs_rotor *r, const double *q, double *res);

/* Jacobian ∂f/∂y (12×12, row-major) of the autonomous part of the RHS at y by central differences with
 * steps h_i = 6e-6 × (clearance or clearance·Ω) — about ∛(machine ε), balancing truncation and round-off. */
int rbs_rotor_jacobian(const rbs_rotor *r, const double *y, double *J, rbs_error *err);

/* Accessors. */
double rbs_rotor_speed(const rbs_rotor *r);
int rbs_rotor_method(const rbs_rotor *r);          /* RBS_METHOD_* of the source; -1: an unregistered source */
const struct rbs_coeff_source_type *rbs_rotor_source(const rbs_rotor *r);
const rbs_model *rbs_rotor_model(const rbs_rotor *r);
size_t rbs_rotor_table_size(const rbs_rotor *r);   /* the source's table nodes at this speed (0: direct, none) */
double rbs_rotor_table_error(const rbs_rotor *r);  /* its measured max relative error (0 without a table) */

/* Scales that make the state dimensionless (doc/method.md §2): C, C, c, c, c, c, then the same × Ω. */
void rbs_rotor_scales(const rbs_rotor *r, double *scale);

/* The rotor's topology (m->rotor.type, src/include/rbs/rotor_type.h: threemass by default, jeffcott): its
 * state size (<= RBS_MAX_STATE; positions of station k at 2k, 2k+1, velocities from n/2 on), its station count
 * and the name of station k ("disk", "journal 2", ...; NULL out of range), its name. */
size_t rbs_rotor_nstate(const rbs_rotor *r);
size_t rbs_rotor_nstations(const rbs_rotor *r);
const char *rbs_rotor_station_name(const rbs_rotor *r, size_t k);
const char *rbs_rotor_type_name(const rbs_rotor *r);

/* The disk's (station 0's) effective mass [kg] at state y (threemass: M1 + Mf at the disk's ε) and the
 * unbalance force's amplitude [N] at speed W [rad/s] (M1 E1 W²): the linear unbalance response and Q0. */
void rbs_rotor_disk_linear(const rbs_rotor *r, const double *y, double W, double *mass, double *unbalance);

/* Unbalance on/off (default on); the linear-stability analysis and tests switch it off. */
void rbs_rotor_set_unbalance(rbs_rotor *r, int on);

/* The seal and bearing accessors below (and rbs_rotor_seal_at, rbs_rotor_clamped) are the threemass topology's:
 * for another topology (no seal or bearing forces: jeffcott) they return 1 (unavailable) with zero values, and
 * rbs_rotor_clamped 0. */
/* The bearing model's force [N] on a journal at X, Y [m], Xd, Yd [m/s] at the current speed (both journals
 * share the model); 1 at contact, else 0. */
int rbs_rotor_bearing_force(const rbs_rotor *r, double X, double Y, double Xd, double Yd, double *Fx, double *Fy);
/* The bearing model's K [N/m] and C [N s/m] (row-major 2x2, F = -K q - C q') at journal position (X, Y) [m],
 * zero velocity, at the current speed; non-zero when the force is unavailable there. */
int rbs_rotor_bearing_coeffs(const rbs_rotor *r, double X, double Y, double K[4], double C[4]);
/* The seal model's force [N] on the disk at X, Y [m], Xd, Yd [m/s] at the current speed, from the method's
 * coefficients at the position's ε (rbs/seal_model.h); 1 at contact (ε >= 1) or when they are unavailable
 * there, else 0. */
int rbs_rotor_seal_force(const rbs_rotor *r, double X, double Y, double Xd, double Yd, double *Fx, double *Fy);
/* The seal model's linearised K [N/m], C [N s/m] (row-major 2x2) and added mass M [kg] at the current speed
 * for the coefficients c (rbs_rotor_seal_at). Returns 0. */
int rbs_rotor_seal_linear(const rbs_rotor *r, const rbs_seal_coeffs *c, double K[4], double C[4], double *M);

/* Analytic Jacobian ∂f/∂y (12×12, row-major) of the full right-hand side at (t [s], y) — with the
 * unbalance when it is on (the disk rows depend on t through it, since m1 = M1 + Mf(ε) divides the
 * forcing). Exact derivative of what rbs_rotor_rhs evaluates (for VP with tables: of the table's
 * interpolant); ctx is the rbs_rotor, so it serves as a variational-equation callback. Returns 0, or 1
 * when y is outside the model's range (as the RHS). Never allocates. */
int rbs_rotor_jacobian_analytic(double t, const double *y, double *J, void *ctx);

/* Jw = J·w (12 components) of rbs_rotor_jacobian_analytic's J at (t, y) without forming J (the bearings'
 * directional derivative in one forward-mode pass, rbs_bearing_force_dir): equal to J·w to rounding, about
 * half the cost; the Lyapunov tangent's right-hand side (issue 24). Returns as rbs_rotor_jacobian_analytic. */
int rbs_rotor_jvp(double t, const double *y, const double *w, double *Jw, void *ctx);

/* f = rbs_rotor_rhs (12) and Jw = rbs_rotor_jvp (12) at one (t [s], y) in one call, bit for bit the two calls'
 * (they share ε, the seal coefficients and their slopes, and the unbalance's cos/sin); the Lyapunov tangent's
 * right-hand side (issue 24). f, Jw caller-owned. Returns 0, or non-zero when either call would (y outside the
 * model's range); f, Jw are then unspecified. Never allocates. */
int rbs_rotor_rhs_jvp(double t, const double *y, const double *w, double *f, double *Jw, void *ctx);

/* The same J and the right-hand side's time derivative ft = ∂f/∂t (the unbalance's: disk rows only), the
 * rbs_ode_jac callback of the integrator's Rosenbrock method. Returns as rbs_rotor_jacobian_analytic. */
int rbs_rotor_jacobian_ode(double t, const double *y, double *J, double *ft, void *ctx);

#endif
