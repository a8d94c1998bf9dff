/* rbs/stability.h — linear stability at the static equilibrium (doc/method.md §5, beyond the paper): eigenvalues
 * of the 12-state Jacobian with LAPACK dgeev, damped natural frequencies and log decrements. */
#ifndef RBS_STABILITY_H
#define RBS_STABILITY_H

#include "rbs/error.h"
#include "rbs/result.h"
#include "rbs/rotor.h"

/* Modes of the rotor at its current speed. eq (may be NULL) receives the equilibrium state used.
 * For VP the surfaces are read at the equilibrium eccentricity (the Jacobian includes their slope). */
int rbs_stability_modes(const rbs_rotor *r, rbs_modes *out, double *eq, rbs_error *err);

/* Eigenvalues of a real n×n row-major matrix A (copied): re, im of length n. */
int rbs_stability_eigen(const double *A, int n, double *re, double *im, rbs_error *err);

/* ---- issue 22: the least-damped mode's shape and the Level I style margin Q0 ---- */

/* The least-damped oscillatory mode (smallest log decrement among eigenvalues with im > 0) of the real
 * n×n state matrix J: its shape from the right eigenvector (LAPACK dgeev). Stations k = 0 .. nst-1 have
 * their x, y displacements at state indices xi[k], yi[k]; the whirl is forward (+1) when
 * Σ_k Im(x_k conj(y_k)) > 0 (x = cos, y = sin: the orbit turns from +x to +y, the shaft's sense), else
 * backward (−1); disk_share is station 0's share of Σ_k |x_k|² + |y_k|². speed is left to the caller.
 * Returns RBS_ENUMERIC without an oscillatory mode. */
int rbs_stability_least_damped(const double *J, int n, const int *xi, const int *yi, int nst, rbs_mode_shape *out,
                               rbs_error *err);
/* The same for the rotor at its current speed, linearised at its static equilibrium (stations disk, journal
 * 2, journal 3). */
int rbs_stability_mode_shape(const rbs_rotor *r, rbs_mode_shape *out, rbs_error *err);

/* Issue 23: the shape of every oscillatory mode of J (eigenvalues with im > 0), sorted by ascending damped
 * frequency (the order of rbs_modes), as rbs_stability_least_damped describes one: whirl, and the stations'
 * shares disk_share (station 0), journal2_share (station 1), journal3_share (station 2; NAN when nst < 3),
 * which sum to 1. Writes at most cap into out (caller-owned) and their count to *n_out. */
int rbs_stability_shapes(const double *J, int n, const int *xi, const int *yi, int nst, rbs_mode_shape *out,
                         size_t cap, size_t *n_out, rbs_error *err);
/* The same for the rotor at its current speed (stations disk, journal 2, journal 3; out[k].speed set). */
int rbs_stability_rotor_shapes(const rbs_rotor *r, rbs_mode_shape *out, size_t cap, size_t *n_out, rbs_error *err);

/* Q0 (API 684 Level I style): add a destabilising cross-coupled stiffness Q at one station, force
 * (Fx, Fy) = (−Q y, Q x) (it pushes a forward whirl along), i.e. J[ax][iy] −= Q/mass, J[ay][ix] += Q/mass,
 * and find the smallest Q >= 0 that brings the largest real part of the oscillatory eigenvalues to 0
 * (smallest log decrement 0): bracketed by doubling from 1e-6 × mass × (the largest |im|)², then bisection
 * to 1e-10 relative. *q0 [N/m] (0 when already unstable at Q = 0), *wd the damped frequency of the mode
 * at Q0 [rad/s]. For a Jeffcott rotor (m, c, k, rigid supports) Q0 = c·√(k/m). */
int rbs_stability_q0(const double *J, int n, int ix, int iy, int ax, int ay, double mass, double *q0, double *wd,
                     rbs_error *err);
/* Q0 of the rotor at its current speed, at the disk (mass M1 + the seal's added mass at the equilibrium). */
int rbs_stability_rotor_q0(const rbs_rotor *r, double *q0, double *wd, rbs_error *err);

/* The same for the oscillatory eigenvalue of J nearest to λ = −δ ωd/(2π) + i ωd (relative distance), the
 * mode a tracker followed to (wd [rad/s], logdec [-]); out->speed is left NAN. */
int rbs_stability_mode_near(const double *J, int n, const int *xi, const int *yi, int nst, double wd, double logdec,
                            rbs_mode_shape *out, rbs_error *err);
/* rbs_stability_mode_near for the rotor at its current speed (stations disk, journal 2, journal 3). */
int rbs_stability_rotor_mode_near(const rbs_rotor *r, double wd, double logdec, rbs_mode_shape *out, rbs_error *err);

/* ---- one tracker of modes and their δ = 0 crossings (issue 19: used by the verdict, the Campbell figure
 * and its caption alike) ---- */

/* Modes per speed: n_modes[i] (at most max_modes are used) oscillatory modes at speed[i] with damped
 * natural frequency wd[i*stride + k] [rad/s] and log decrement logdec[i*stride + k]; a speed with no finite
 * log decrement (or a non-finite speed) is skipped. Each mode is followed from one kept speed to the next
 * by the nearest eigenvalue λ = −δ ωd/(2π) + i ωd relative to its size, pairs matched greedily nearest
 * first, each mode used once; pairs further apart than 50 % are not the same mode (so a frequency sort that
 * swaps two modes is not taken for a crossing, and two modes of nearly equal frequency are told apart by
 * their damping). A sign change of δ along a pair is a crossing, interpolated linearly (speed and ωd);
 * direction +1 when δ goes from >= 0 to < 0. Writes the first cap crossings found (whirl 0, disk_share NAN: no shape) into out,
 * sorted by ascending speed, and returns how many there are (may exceed cap). */
size_t rbs_stability_track(const double *speed, const size_t *n_modes, const double *wd, const double *logdec,
                           size_t stride, size_t n, size_t max_modes, rbs_crossing *out, size_t cap);
/* 1 when the crossing mode is a journal mode (the oil film's own: the disk's share of its displacement below
 * RBS_JOURNAL_MODE_SHARE), 0 when a disk mode, -1 when its shape was not computed. */
#define RBS_JOURNAL_MODE_SHARE 0.5
int rbs_stability_journal_mode(const rbs_crossing *x);
/* rbs_stability_track on a method's stored modes (mr->modes[i] at mr->speeds[i].speed, at most 6 each):
 * 0 when mr or its modes are NULL or memory runs out (then *oom = 1; oom may be NULL). */
size_t rbs_stability_method_crossings(const rbs_method_result *mr, rbs_crossing *out, size_t cap, int *oom);

/* ---- linear unbalance response with phase (Bode plot) ---- */

/* Complex linear unbalance response at the rotor's current speed Ω, linearised at its static equilibrium:
 * displacement j (X1 Y1 X2 Y2 X3 Y3) is q_j(t) = q_eq,j + Re(Z_j e^{iΩt}) [m], with Z = zre + i·zim, for the
 * unbalance force M1 E1 Ω² (cos Ωt, sin Ωt) of doc/method.md §2. The phase lag of X behind its force is −arg Z_X, of Y
 * behind its force (sin Ωt = Re(−i e^{iΩt})) −arg Z_Y − π/2. |Z_Y1| / C equals rbs_modes.unbalance_y1.
 * eq (may be NULL) receives the 12-value equilibrium state. */
int rbs_stability_unbalance_response(const rbs_rotor *r, double zre[6], double zim[6], double *eq, rbs_error *err);

#endif
