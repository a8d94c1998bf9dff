/* rbs/seal_model.h — the seal model interface (doc/method.md §3.1, §3.9): each seal model is a const type record
 * in the style of GSL's step types (gsl_odeiv2_step_type), as the bearing models are (rbs/bearing_model.h): a
 * name, its parameter table, and alloc/free, per-speed prepare, force (with its Jacobian), linear_coefficients
 * and describe. The models are registered in one table (seal_model.c) and chosen by [seal] model = NAME
 * (default muszynska). The variant reader and --help-format list a model's keys from its parameter table.
 *
 * The coefficient source. Where the seal's coefficients come from — the traditional constants (with a
 * constant v_z or the bulk-flow leakage velocity, bulkflow.c) or the VP surfaces (RBF of the samples) — is not
 * the model's: it is the rotor's coefficient source (rbs/coeff_source.h, the record of its method,
 * doc/method.md §3.10), which hands the model through the rotor (rbs/rotor.h), at each state, the
 * coefficients K, D, Mf, τ at the disk's eccentricity ε (and their slopes d/dε for the Jacobian). A model with
 * uses_source = 0 (none) reads no coefficients: the rotor passes zeros and adds no fluid mass. */
#ifndef RBS_SEAL_MODEL_H
#define RBS_SEAL_MODEL_H

#include <stddef.h>
#include "rbs/bearing_model.h" /* rbs_model_param: the one parameter-table row of every model family */
#include "rbs/error.h"
#include "rbs/seal.h"

/* A seal model. An evaluation state (alloc) belongs to one thread; the params must outlive it. The keys of
 * its parameter table live in rbs_seal_params (offsets into it; numbers only). */
typedef struct rbs_seal_type {
    const char *name;                  /* the value of [seal] model */
    const char *title;                 /* one line: what the model is */
    const rbs_model_param *params;     /* its own keys in [seal] (the geometry and fluid keys are the source's) */
    size_t n_params;
    int uses_source;                   /* 1: the force is built from the source's K, D, Mf, τ; 0: reads none */
    /* the state for params p (NULL: out of memory) and its release (accepts NULL) */
    void *(*alloc)(const rbs_seal_params *p);
    void (*free)(void *state);
    /* the per-speed constants at omega [rad/s] > 0; RBS_EINVAL when the model has no value at this speed */
    int (*prepare)(void *state, double omega, rbs_error *err);
    /* force [N] on the disk at X, Y [m], Xd, Yd [m/s] at the prepared speed from the source's coefficients c
     * at this state's ε, without the inertia term −Mf·(Ẍ, Ÿ) (c->Mf is added to the disk's mass). Never
     * allocates, never fails. */
    void (*force)(const void *state, const rbs_seal_coeffs *c, double X, double Y, double Xd, double Yd,
                  double *Fx, double *Fy);
    /* the same and its derivatives with respect to (X, Y, Xd, Yd) [N/m, N s/m], given the coefficients' slopes
     * dc = dc/dε and ε's gradient (ex, ey) = (∂ε/∂X, ∂ε/∂Y) [1/m] */
    void (*force_jac)(const void *state, const rbs_seal_coeffs *c, const rbs_seal_coeffs *dc, double ex, double ey,
                      double X, double Y, double Xd, double Yd, double *Fx, double *Fy, double dFx[4],
                      double dFy[4]);
    /* the linearised force about a position whose coefficients are c: F = −K q − C q̇ − M q̈ with K [N/m], C
     * [N s/m] (row-major 2×2) and the added mass M [kg] (the coefficients held at their values: ε's slope is
     * the analyses' central differences of force) */
    void (*linear_coefficients)(const void *state, const rbs_seal_coeffs *c, double K[4], double C[4], double *M);
    /* one paragraph for the report: the model and its inputs (never fails; truncates) */
    void (*describe)(const rbs_seal_params *p, char *buf, size_t len);
} rbs_seal_type;

/* The registered models: rbs_seal_type_at(i) for i < rbs_seal_type_count(); the first is the default
 * (muszynska). */
size_t rbs_seal_type_count(void);
const rbs_seal_type *rbs_seal_type_at(size_t i);
/* The model named name, or NULL. */
const rbs_seal_type *rbs_seal_type_find(const char *name);
/* p->type, or the default when it is NULL. */
const rbs_seal_type *rbs_seal_params_type(const rbs_seal_params *p);
/* The parameter of model t keyed key, or NULL. */
const rbs_model_param *rbs_seal_type_param(const rbs_seal_type *t, const char *key);

/* The records (seal.c: Muszynska's force; seal_none.c: no seal). */
extern const rbs_seal_type rbs_seal_type_muszynska;
extern const rbs_seal_type rbs_seal_type_none;

#endif
