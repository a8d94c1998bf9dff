/* rbs/model.h — the physical model of one pump variant: rotor, bearings, seal, the traditional seal
 * constants and the VP response surfaces (doc/method.md §3). Immutable once built; shared read-only by threads. */
#ifndef RBS_MODEL_H
#define RBS_MODEL_H

#include <stddef.h>
#include "rbs/bearing.h"
#include "rbs/error.h"
#include "rbs/rbf.h"
#include "rbs/seal.h"
#include "rbs/vocab.h" /* RBS_METHOD_*, rbs_method_name */

typedef struct rbs_rotor_params {
    double m1, m2, m3;   /* [kg] disk (impeller, without the seal's added mass), journals 2 and 3 */
    double k1, k2;       /* [N/m] shaft stiffness disk–journal 2, disk–journal 3 */
    double d1, d2, d3;   /* [N s/m] structural damping */
    double e1;           /* [m] disk mass eccentricity (unbalance) */
    double g;            /* [m/s²] gravity, along −Y */
    /* the Jeffcott topology's own (rotor_jeffcott.c; m1, k1, d1, e1, g are its disk mass, shaft stiffness,
     * damping, eccentricity and gravity): support stiffness ks [N/m] (0: rigid supports) in series with k1,
     * applied cross-coupled stiffness q [N/m] at the disk (force −q·Y on X, +q·X on Y) */
    double ks, q;
    const struct rbs_rotor_type *type; /* the rotor topology (src/include/rbs/rotor_type.h; NULL: threemass) */
} rbs_rotor_params;

/* CFD (or stand-in) samples of the seal flow: one row per (eps, rpm). */
typedef struct rbs_samples {
    size_t n;
    double *eps, *rpm, *v_z, *z, *tau;   /* each of length n */
    long *line;                          /* line of each row in its file (n entries; 0 = unknown) */
    int stand_in;                        /* 1 when the file says it is a stand-in, not CFD */
    char note[512];                      /* first comment line of the file (provenance) */
} rbs_samples;

typedef struct rbs_model {
    rbs_rotor_params rotor;
    rbs_bearing_params bearing;
    rbs_seal_params seal;        /* the seal and its model (seal.type, rbs/seal_model.h: muszynska or none) */
    rbs_seal_trad trad;
    double reference_rpm;        /* Ω_ref in rpm: ω = Ω/Ω_ref is the surfaces' speed coordinate */
    rbs_rbf_kernel kernel;
    rbs_rbf *vp[3];              /* v_z, z, τ over (ε, ω); owned; NULL before rbs_model_fit_surfaces */
    double loo_rms[3], loo_max[3];
    /* bulk-flow seal inputs (doc/method.md §3.6): inlet loss ξ and inlet swirl u0 of the leakage solution,
     * and the coefficient formulation (RBS_BULKFLOW_CHILDS: §3.1 unchanged; RBS_BULKFLOW_BLACK_JENSSEN: K0,
     * D0, Mf of §3.1 times Black & Jenssen's finite-length factors, both methods) */
    double seal_inlet_loss, seal_inlet_swirl;
    int seal_coefficients;
    /* the VP source's per-speed ε-tables shared by the rotors of one sweep (issue 24; src/include/rbs/
     * coeff_source.h, rbs_vp_cache): NULL (rbs_model_default) but on the shallow copy of the model that
     * rbs_sweep_run makes for itself; not owned. A cache serves only the model it was made for (its
     * address), so a copy of a model that carries the pointer (a worn seal, a case) never reads it. */
    struct rbs_vp_cache *vp_cache;
} rbs_model;

enum { RBS_VP_VZ = 0, RBS_VP_Z = 1, RBS_VP_TAU = 2 };

/* Defaults of doc/method.md (pump-default values for the rotor/bearing, paper seal, cubic kernel). */
void rbs_model_default(rbs_model *m);

/* Fit the three VP surfaces to the samples (ω_i = rpm_i / reference_rpm) and compute their LOO errors.
 * Replaces surfaces fitted before. Two samples closer than RBS_RBF_MIN_SEPARATION of the box diagonal, a
 * singular system, or a sample without which the others cannot be interpolated (leave-one-out) are
 * RBS_EINVAL with a message naming the rows (by their file lines when s->line is known). */
int rbs_model_fit_surfaces(rbs_model *m, const rbs_samples *s, rbs_error *err);
/* What rbs_model_fit_surfaces_ex does about leave-one-out: nothing (loo_* NaN: a refit of surfaces whose
 * errors are known, the report's surface figure), only check that every sample is dispensable (loo_* NaN:
 * the checks made before a sweep), or check and compute the errors (Rippa's form, rbs_rbf_loo_shared). */
enum { RBS_LOO_NONE = 0, RBS_LOO_CHECK = 1, RBS_LOO_VALUES = 2 };
/* rbs_model_fit_surfaces (which is RBS_LOO_VALUES without a stop flag) with loo one of RBS_LOO_*; cancel
 * (may be NULL): a non-zero *cancel stops the leave-one-out pass with RBS_EINTR. */
int rbs_model_fit_surfaces_ex(rbs_model *m, const rbs_samples *s, int loo, volatile const int *cancel,
                              rbs_error *err);

/* Free the surfaces and the bearing model's data (the struct itself is caller-owned). Accepts NULL. */
void rbs_model_release(rbs_model *m);

/* Ω_ref [rad/s]. */
double rbs_model_omega_ref(const rbs_model *m);

/* VP inputs v_z, z, τ at (eps, omega [rad/s]), clamped into the sample box; *clamped set to 1 if so. */
void rbs_model_vp_inputs(const rbs_model *m, double eps, double omega, double out[3], int *clamped);

/* Seal coefficients of method (RBS_METHOD_*) at speed omega [rad/s] and eccentricity eps (0 <= eps < 1),
 * evaluated directly (no tables) by the method's coefficient source (src/include/rbs/coeff_source.h, its
 * direct). inputs (may be NULL) receives (v_z, z, τ) used; base (may be NULL) Childs' intermediates; clamped
 * (may be NULL) 1 when the VP inputs were clamped. RBS_EINVAL for eps outside [0, 1), an unknown method, VP
 * without surfaces; nothing is written on failure. */
int rbs_model_coeffs(const rbs_model *m, int method, double omega, double eps, rbs_seal_coeffs *out,
                     rbs_seal_base *base, double inputs[3], int *clamped, rbs_error *err);

/* Childs' K0, D0, Mf of §3.1 (rbs_seal_base_compute) for the model's coefficient formulation: with
 * Black–Jenssen the three are multiplied by 1/(1 + 0.28 (L/R)²), 1/(1 + 0.23 (L/R)²), 1/(1 + 0.06 (L/R)²). */
int rbs_model_seal_base(const rbs_model *m, double omega, double v_z, double z, rbs_seal_base *out, rbs_error *err);

/* The traditional method's v_z [m/s] at speed omega: the constant m->trad.v_z, or with m->trad.v_z_leakage
 * the bulk-flow leakage velocity at the seal's clearance (rbs_bulkflow_leakage_solve with the model's
 * inlet loss and swirl). Fails when the pressure balance or the friction law's range fails. */
int rbs_model_trad_vz(const rbs_model *m, double omega, double *v_z, rbs_error *err);

/* The seal-to-shaft stiffness ratio at speed omega [rad/s]: the traditional seal's direct stiffness at ε = 0,
 * K0 (rbs_model_seal_base with rbs_model_trad_vz and trad.z), over the shaft's k1 + k2 [-]; NAN when the
 * coefficients are unavailable at omega. */
double rbs_model_seal_shaft_ratio(const rbs_model *m, double omega);
/* What a ratio means (doc/method.md §8): below 0.05 the seal is a small part of the shaft's restoring force
 * (RBS_SEAL_WEAK: the seal models are expected to nearly coincide), below 0.2 a second-order part, else a
 * first-order part of the dynamics; RBS_SEAL_UNKNOWN for NAN. */
enum { RBS_SEAL_UNKNOWN = -1, RBS_SEAL_WEAK = 0, RBS_SEAL_SECOND_ORDER = 1, RBS_SEAL_FIRST_ORDER = 2 };
int rbs_model_seal_shaft_class(double ratio);

/* Sample table helpers (the table is filled by the CSV reader in src/io). */
int rbs_samples_alloc(rbs_samples *s, size_t n, rbs_error *err);
void rbs_samples_release(rbs_samples *s);

#endif
