/* rbs/bulkflow.h — bulk-flow model of a plain annular liquid seal (doc/method.md §3.6): the leakage from
 * the axial pressure balance with Hirs' friction law, Childs' short-seal coefficients with inlet swirl and
 * the Black–Jenssen finite-length correction, the Muszynska parameters (K0, D0, Mf, τ) derived from them,
 * the eccentric (strip-wise) leakage and the development of the circumferential velocity along the seal.
 *
 * A coefficient source: parameters in, leakage solution and coefficients out; no globals, no allocation,
 * no I/O. SI units throughout. */
#ifndef RBS_BULKFLOW_H
#define RBS_BULKFLOW_H

#include "rbs/error.h"
#include "rbs/seal.h"

/* The formulation of the coefficients. */
enum { RBS_BULKFLOW_CHILDS = 0, RBS_BULKFLOW_BLACK_JENSSEN = 1, RBS_BULKFLOW_NFORMS = 2 };

/* Range of the axial Reynolds number Ra = 2 C V / ν in which the Hirs/Blasius friction law is used:
 * below RBS_BULKFLOW_RE_MIN the flow is laminar and the turbulent law does not apply (an error); between
 * RBS_BULKFLOW_RE_MIN and RBS_BULKFLOW_RE_TURB it is transitional (a warning). */
#define RBS_BULKFLOW_RE_MIN 2000.0
#define RBS_BULKFLOW_RE_TURB 4000.0
/* Short-seal solution beyond this L/D: published comparisons show it off by 2–3× (a warning). */
#define RBS_BULKFLOW_SHORT_LD 0.5

typedef struct rbs_bulkflow_params {
    double radius;         /* R [m] */
    double length;         /* L [m] */
    double clearance;      /* C [m], radial, concentric */
    double pressure_drop;  /* ΔP [Pa] */
    double density;        /* ρ [kg/m³] */
    double kin_viscosity;  /* ν [m²/s] */
    double n0, m0;         /* Hirs: λ = n0 Ra^m0 (1 + b²)^((1+m0)/2), b = RΩ/(2V) */
    double inlet_loss;     /* ξ [-], 1 + ξ > 0 */
    double inlet_swirl;    /* u0 [-]: circumferential velocity at the inlet over RΩ */
    int e_formula;         /* RBS_E_CHILDS (E with Bσ) or RBS_E_PAPER (2σ), as rbs_seal_params */
} rbs_bulkflow_params;

/* The concentric leakage solution at one speed. */
typedef struct rbs_bulkflow_leakage {
    double V;        /* [m/s] mean axial velocity */
    double Q;        /* [m³/s] leakage 2π R C V */
    double Ra;       /* axial Reynolds number 2 C V / ν */
    double Rc;       /* circumferential Reynolds number R Ω C / ν */
    double b;        /* RΩ/(2V) */
    double lambda;   /* Hirs friction factor */
    double sigma;    /* λ L / C */
    int iterations;  /* of the safeguarded Newton iteration */
} rbs_bulkflow_leakage;

/* Linear coefficients of the centred seal, −(Fx, Fy) = [K k; −k K](x, y) + [C c; −c C](ẋ, ẏ) + [M m; −m M](ẍ, ÿ),
 * and the Muszynska parameters of paper Eq. (1) that reproduce K, k, C, M: K0 = K + M Ω² τ², D0 = C, Mf = M,
 * τ = k / (Ω C) (the limit at Ω → 0). At u0 = ½ the Muszynska form reproduces c as well (c = 2 M Ω τ). */
typedef struct rbs_bulkflow_coeffs {
    double K, k, C, c, M, m;  /* [N/m], [N s/m], [kg] */
    double K0, D0, Mf, tau;   /* Muszynska */
    double T;                 /* L / V [s] */
    double B, E;              /* Childs' intermediates (§3.1) */
    double alpha;             /* swirl decay rate along z = Z/L: u(z) = ½ + (u0 − ½) e^(−α z) */
    double swirl_exit;        /* u(1) */
    double swirl_mean;        /* ∫0^1 u dz */
} rbs_bulkflow_coeffs;

/* p from a seal's geometry, fluid and friction law (rbs_seal_params) and the two bulk-flow inputs. */
void rbs_bulkflow_params_from_seal(const rbs_seal_params *s, double inlet_loss, double inlet_swirl,
                                   rbs_bulkflow_params *p);

/* Geometry and fluid check: R, L, C, ΔP, ρ, ν > 0 and finite, C < R, 1 + ξ > 0, 0 <= u0 <= 1, −1 < m0 < 0,
 * n0 > 0. RBS_EINVAL with a message naming the value and its range. */
int rbs_bulkflow_check(const rbs_bulkflow_params *p, rbs_error *err);

/* The leakage at speed omega [rad/s] (>= 0) with the concentric clearance p->clearance: V from
 * ΔP = (1 + ξ + 2σ(V)) ρ V²/2, solved by Newton's method safeguarded by bisection on the bracket
 * (0, √(2ΔP/(ρ(1+ξ)))], which holds the one root (the left side grows monotonically with V for −1 < m0 < 0).
 * Fails (RBS_EINVAL) when rbs_bulkflow_check does, and RBS_ENUMERIC if the iteration does not converge to
 * 1e-13 relative in 200 steps (not seen). The Reynolds-number range is checked by rbs_bulkflow_check_re. */
int rbs_bulkflow_leakage_solve(const rbs_bulkflow_params *p, double omega, rbs_bulkflow_leakage *out, rbs_error *err);

/* Ra against the friction law's range: RBS_EINVAL when Ra < RBS_BULKFLOW_RE_MIN (laminar), else RBS_OK;
 * warn (may be NULL) receives a sentence when Ra is transitional (< RBS_BULKFLOW_RE_TURB), else "". */
int rbs_bulkflow_check_re(const rbs_bulkflow_leakage *l, char *warn, size_t wlen, rbs_error *err);

/* Swirl development: u(z) at z = Z/L in [0, 1] for decay rate alpha (rbs_bulkflow_coeffs.alpha). */
double rbs_bulkflow_swirl(double u0, double alpha, double z);

/* Coefficients of formulation (RBS_BULKFLOW_CHILDS: short seal with inlet swirl u0;
 * RBS_BULKFLOW_BLACK_JENSSEN: the short-seal μ0, μ1, μ2 at u0 = ½ with Black & Jenssen's factors
 * 1/(1 + 0.28 (L/R)²), 1/(1 + 0.23 (L/R)²), 1/(1 + 0.06 (L/R)²)) at speed omega for the leakage l of
 * rbs_bulkflow_leakage_solve. RBS_EINVAL for an unknown formulation or a denominator <= 0. */
int rbs_bulkflow_coeffs_eval(const rbs_bulkflow_params *p, int formulation, double omega,
                             const rbs_bulkflow_leakage *l, rbs_bulkflow_coeffs *out, rbs_error *err);

/* Eccentric leakage: with the rotor displaced by eps C (0 <= eps < 1), the local clearance
 * h(θ) = C (1 + eps cos θ); each circumferential strip obeys the pressure balance with its own h (no
 * circumferential redistribution), and the strips are summed with the n-point trapezoidal rule in θ
 * (spectrally accurate for the periodic integrand; n >= 8). Returns the mean axial velocity
 * v_mean = Q / (2π R C) [m/s] and the flow-weighted mean swirl over the seal (tau_mean, ∫ u dz of each
 * strip weighted by its flow), and the smallest strip Reynolds number (re_min). Any may be NULL. */
int rbs_bulkflow_eccentric(const rbs_bulkflow_params *p, double omega, double eps, int n, double *v_mean,
                           double *Q, double *tau_mean, double *re_min, rbs_error *err);

/* Published measurements the model is compared with (doc/validation.md): the Kanki & Kawakami (1984) short
 * and long seals. Measured leakage Q [m³/s], direct/cross-coupled stiffness K, k [N/m], damping C, c
 * [N s/m], added mass M [kg]; NAN where not published. */
typedef struct rbs_bulkflow_case {
    const char *name;
    rbs_bulkflow_params p;
    double omega;                 /* [rad/s] */
    double Q, K, k, C, c, M;      /* measured */
} rbs_bulkflow_case;

/* The cases (static, read-only) and their number. */
size_t rbs_bulkflow_cases(const rbs_bulkflow_case **cases);

const char *rbs_bulkflow_name(int formulation);   /* "childs", "black-jenssen" */
const char *rbs_bulkflow_title(int formulation);  /* "Childs short-seal", "Black-Jenssen finite-length" */
int rbs_bulkflow_parse(const char *name);         /* -1 when unknown */

#endif
