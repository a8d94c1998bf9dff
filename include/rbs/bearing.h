/* rbs/bearing.h — Capone's nonlinear short-bearing oil-film force (doc/method.md §3.5). */
#ifndef RBS_BEARING_H
#define RBS_BEARING_H

#include "rbs/bearing_model.h"

/* rbs_bearing_params (rbs/bearing_model.h): radius, length, clearance, viscosity are this model's. */

/* The model record of [bearing] model = capone (the default): the force below at each speed, its exact
 * Jacobian, K and C by central differences of the force, Ocvirk's static solution as the equilibrium's start. */
extern const rbs_bearing_type rbs_bearing_type_capone;

/* Dimensionless Capone force f = (fx, fy) at x = X/c, y = Y/c, xp = Ẋ/(cΩ), yp = Ẏ/(cΩ).
 * Returns 0, or 1 (and f = 0) when ρ = √(x²+y²) >= 1 (contact: outside the film's range).
 * α is taken from atan2 (robust when y + 2x' = 0); the trigonometric values are formed directly from
 * the atan2 arguments, so the only transcendental calls are one atan and two square roots. */
int rbs_bearing_force_dimless(double x, double y, double xp, double yp, double *fx, double *fy);

/* Force scale sP = μ Ω Rb lb (Rb/c)² (lb/(2Rb))² [N], so F = sP·f. */
double rbs_bearing_scale(const rbs_bearing_params *b, double omega);

/* Dimensional force [N] on the journal at X, Y [m], Xd, Yd [m/s], speed omega [rad/s] > 0.
 * Returns 0, or 1 at contact (ρ >= 1). */
int rbs_bearing_force(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                      double *Fx, double *Fy);

/* The per-speed constants of the dimensional force: c [m], 1/(cΩ) [s/m] and sP [N] (rbs_bearing_prepare),
 * for a right-hand side evaluated many times at one speed (rotor.c); rbs_bearing_force_prepared(k, ...) is
 * rbs_bearing_force at the prepared speed (positions are still divided by c, so that X = c is contact). */
typedef struct rbs_bearing_at_speed {
    double c, inv_cw, scale;
} rbs_bearing_at_speed;
void rbs_bearing_prepare(const rbs_bearing_params *b, double omega, rbs_bearing_at_speed *k);
int rbs_bearing_force_prepared(const rbs_bearing_at_speed *k, double X, double Y, double Xd, double Yd, double *Fx,
                               double *Fy);

/* Force and its partial derivatives: dfx[k], dfy[k] = ∂/∂(x, y, x', y')[k] of the dimensionless force
 * (exact derivatives of the expression rbs_bearing_force_dimless evaluates). Same return values; at
 * r = 0 (no film pressure, a non-differentiable point) force and derivatives are 0. */
int rbs_bearing_force_dimless_jac(double x, double y, double xp, double yp, double *fx, double *fy,
                                  double dfx[4], double dfy[4]);

/* Dimensional force [N] and its derivatives with respect to (X, Y [m], Xd, Yd [m/s]) [N/m, N s/m]. */
int rbs_bearing_force_jac(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                          double *Fx, double *Fy, double dFx[4], double dFy[4]);

/* Directional derivative of the dimensionless force along dir = (x, y, x', y') increments: *gx, *gy = the
 * dfx, dfy of rbs_bearing_force_dimless_jac dotted with dir (to rounding), in one forward-mode pass; *fx, *fy
 * the force. Same return values. */
int rbs_bearing_force_dimless_dir(double x, double y, double xp, double yp, const double dir[4], double *fx,
                                  double *fy, double *gx, double *gy);

/* Dimensional directional derivative [N] of the force along dir = (dX, dY [m], dXd, dYd [m/s]). */
int rbs_bearing_force_dir(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                          const double dir[4], double *gFx, double *gFy);

/* Two directional derivatives at one state: g[k][0], g[k][1] (dimensionless) / gF[k][0], gF[k][1] [N] are bit
 * for bit those of rbs_bearing_force_dimless_dir / rbs_bearing_force_dir along dir0 (k = 0) and dir1 (k = 1),
 * the shared values computed once. Same return values. */
int rbs_bearing_force_dimless_dir2(double x, double y, double xp, double yp, const double dir0[4],
                                   const double dir1[4], double g[2][2]);
int rbs_bearing_force_dir2(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                           const double dir0[4], const double dir1[4], double gF[2][2]);

#endif
