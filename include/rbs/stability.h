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

/* ---- linear unbalance response with phase (Bode plot) ---- */

/* Complex linear unbalance response at the rotor's current speed Ω, linearised at its static equilibrium:
 * displacement j (X1 Y1 X2 Y2 X3 Y3) is q_j(t) = q_eq,j + Re(Z_j e^{iΩt}) [m], with Z = zre + i·zim, for the
 * unbalance force M1 E1 Ω² (cos Ωt, sin Ωt) of doc/method.md §2. The phase lag of X behind its force is −arg Z_X, of Y
 * behind its force (sin Ωt = Re(−i e^{iΩt})) −arg Z_Y − π/2. |Z_Y1| / C equals rbs_modes.unbalance_y1.
 * eq (may be NULL) receives the 12-value equilibrium state. */
int rbs_stability_unbalance_response(const rbs_rotor *r, double zre[6], double zim[6], double *eq, rbs_error *err);

#endif
