/* rbs/stability.h — linear stability at the static equilibrium (SPEC §5, beyond the paper): eigenvalues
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

#endif
