/* rbs/seal.h — Muszynska nonlinear seal force with Childs' short-seal coefficients (paper Eqs. 1–3,
 * doc/method.md §3.1–3.3). SI units throughout. */
#ifndef RBS_SEAL_H
#define RBS_SEAL_H

#include "rbs/error.h"

enum { RBS_E_CHILDS = 0, RBS_E_PAPER = 1 };

typedef struct rbs_seal_params {
    double radius;          /* R [m], seal (impeller ring) radius */
    double length;          /* L [m], seal length or tooth width */
    double clearance;       /* C [m], radial clearance */
    double pressure_drop;   /* ΔP [Pa] */
    double density;         /* ρ [kg/m³]; not used by Childs' formulas (ΔP is given), kept for reports */
    double kin_viscosity;   /* ν [m²/s] */
    double n0, m0;          /* Hirs' friction law λ = n0 Ra^m0 [...], defaults 0.079, -0.25 */
    double n1, n2;          /* K = K0 (1-ε²)^-n1, D = D0 (1-ε²)^-n2 (real exponents) */
    int e_formula;          /* RBS_E_CHILDS: E = (1+z)/(2(1+z+Bσ)); RBS_E_PAPER: 2σ as printed */
    const struct rbs_seal_type *type; /* the seal model (rbs/seal_model.h; NULL: the default, muszynska) */
} rbs_seal_params;

/* Traditional constants (doc/method.md §3.2). */
typedef struct rbs_seal_trad {
    double v_z;   /* [m/s] axial velocity */
    double z;     /* inlet loss coefficient [-] */
    double tau0;  /* circumferential velocity ratio at ε = 0 [-] */
    double b;     /* τ = τ0 (1-ε)^b */
    int v_z_leakage; /* 1: v_z is the bulk-flow leakage velocity at each speed (rbs_model_trad_vz), not v_z */
} rbs_seal_trad;

/* The ε-independent part of the coefficients for one (Ω, v_z, z): Childs' intermediate numbers and
 * K0 [N/m], D0 [N s/m], Mf [kg]. */
typedef struct rbs_seal_base {
    double Ra, Rv, lambda, sigma, T, B, E;
    double mu0, mu1, mu2, mu3;
    double K0, D0, Mf;
} rbs_seal_base;

/* Coefficients at a state: K [N/m], D [N s/m], Mf [kg], τ [-]. */
typedef struct rbs_seal_coeffs {
    double K, D, Mf, tau;
} rbs_seal_coeffs;

/* Set p to the defaults: the paper's seal (R 0.1 m, L 0.5 mm, C 0.4 mm, ΔP 0.5 MPa), water, Hirs' n0 and m0,
 * n1 = 3, n2 = 2 and Childs' E (doc/method.md §3.1). */
void rbs_seal_params_default(rbs_seal_params *p);

/* Childs' K0, D0, Mf at speed omega [rad/s] with axial velocity v_z [m/s] and inlet loss z.
 * Fails with RBS_EINVAL when v_z <= 0, 1+z <= 0 or 1+z+2σ <= 0 (outside the formula's range). */
int rbs_seal_base_compute(const rbs_seal_params *p, double omega, double v_z, double z,
                          rbs_seal_base *out, rbs_error *err);

/* (1-ε²)^-n, with repeated multiplication when n is a small integer (hot path). eps must be < 1. */
double rbs_seal_ecc_factor(double eps, double n);

/* Both factors (1-ε²)^-n1, (1-ε²)^-n2 of one model, its exponents classified once (rbs_seal_ecc_prepare):
 * when both are integers in 0..8 they are powers of the one reciprocal 1/(1-ε²) (equal to
 * rbs_seal_ecc_factor up to rounding), otherwise rbs_seal_ecc_factor each. eps must be < 1. */
typedef struct rbs_seal_ecc {
    double n1, n2;
    int k1, k2;   /* n1, n2 as integers 0..8, or -1 */
} rbs_seal_ecc;
void rbs_seal_ecc_prepare(const rbs_seal_params *p, rbs_seal_ecc *e);
void rbs_seal_ecc_factors(const rbs_seal_ecc *e, double eps, double *f1, double *f2);

/* K, D (with their (1-ε²) factors), Mf and the given τ, at eccentricity eps (< 1). */
void rbs_seal_coeffs_eval(const rbs_seal_params *p, const rbs_seal_base *b, double eps, double tau,
                          rbs_seal_coeffs *out);

/* Traditional τ = τ0 (1-ε)^b (to a few ulp; eps < 1). */
double rbs_seal_tau_trad(const rbs_seal_trad *t, double eps);

/* Seal force of Eq. (1) without its inertia term −Mf·(Ẍ, Ÿ) (that term is moved into the disk mass,
 * m1 = M1 + Mf). X, Y [m], Xd, Yd [m/s]; forces [N]. */
void rbs_seal_force(const rbs_seal_coeffs *c, double omega, double X, double Y, double Xd, double Yd,
                    double *Fx, double *Fy);

#endif
