/* rbs/coeff_source.h — where the seal's coefficients come from (doc/method.md §3.10): each coefficient source
 * is a const type record in the style of GSL's step types (gsl_odeiv2_step_type), as the seal and bearing
 * models are (rbs/seal_model.h, rbs/bearing_model.h): a name, alloc/free of a per-thread state, a per-speed
 * prepare, the seal's coefficients (K, D, Mf, τ) at the disk's eccentricity ε and their slopes d/dε as the
 * rotor's right-hand side and Jacobian read them, a direct evaluation of the coefficients and of the flow
 * inputs (v_z, z, τ) they are built from, and describe. The sources are registered in one table
 * (coeff_source.c) in the order of RBS_METHOD_TRAD, RBS_METHOD_VP (rbs/vocab.h), so that a method index is
 * the index of its source: traditional (coeff_trad.c: the constants of §3.2, v_z constant or the bulk-flow
 * leakage velocity of §3.6) and vp (coeff_vp.c: the RBF surfaces of §3.3–3.4, tabulated per speed).
 * The seal model (rbs/seal_model.h) turns the coefficients into a force; the rotor (rbs/rotor.h) passes them. */
#ifndef RBS_COEFF_SOURCE_H
#define RBS_COEFF_SOURCE_H

#include <stddef.h>

#include "rbs/error.h"
#include "rbs/model.h"
#include "rbs/seal.h"

/* A coefficient source. A state (alloc) belongs to one thread; the model must outlive it. */
typedef struct rbs_coeff_source_type {
    const char *name;   /* the method's name (rbs_method_name of its registry index): "traditional", "vp" */
    const char *title;  /* one line: where the coefficients come from */
    /* the variant section of the source's own inputs ("traditional", "vp": rbs_model.trad; the samples, kernel
     * and reference_rpm of the surfaces). Only this source reads it: a sweep of another method reads none of
     * its keys, so a review case that overrides only keys of this section leaves every other method's sweep
     * as it is (src/cli/job.c rbs_job_method_key, doc/method.md §8.1) */
    const char *section;
    /* *state for model m: RBS_OK; RBS_EINVAL when m lacks what the source reads (vp: fitted surfaces),
     * RBS_ENOMEM. *state is NULL on failure. */
    int (*alloc)(const rbs_model *m, void **state, rbs_error *err);
    void (*free)(void *state); /* accepts NULL */
    /* the per-speed part at omega [rad/s] > 0. fast = 1 lets the source tabulate what depends on ε alone
     * (vp: a 1-D table refined to 1e-10); fast = 0 evaluates directly at every call (the reference path). */
    int (*prepare)(void *state, double omega, int fast, rbs_error *err);
    /* K [N/m], D [N s/m], Mf [kg], τ [-] at eccentricity eps (0 <= eps < 1) at the prepared speed: 0, or
     * non-zero when unavailable there. The right-hand side's hot path: never allocates. */
    int (*at)(const void *state, double eps, rbs_seal_coeffs *c);
    /* the same and their slopes dc = d/dε (dK [N/m], dD [N s/m], dMf [kg], dτ [-], per unit ε) of exactly
     * what at evaluates (for the analytic Jacobian); c must be at's bits exactly, since rbs_rotor_rhs_jvp
     * takes the right-hand side's coefficients from at_d (tests/test_rotor.c test_fused_rhs_jvp holds it) */
    int (*at_d)(const void *state, double eps, rbs_seal_coeffs *c, rbs_seal_coeffs *dc);
    /* 1 when the value at eps is clamped (its data do not reach eps or the prepared speed); NULL: never */
    int (*clamped)(const void *state, double eps);
    /* nodes of the prepared speed's table (0: direct evaluation) and its measured relative error; NULL: no
     * table (0 and 0) */
    size_t (*table_size)(const void *state);
    double (*table_error)(const void *state);
    /* direct evaluation, no state or table: the coefficients c at (omega [rad/s], eps); in (may be NULL) the
     * flow inputs (v_z [m/s], z [-], τ [-]) they come from, b (may be NULL) Childs' intermediates of §3.1
     * (a source that gives coefficients without flow inputs: in NaN, b zero), *clamped (may be NULL) 1 when
     * its data were clamped. Messages name the source, the speed and eps. */
    int (*direct)(const rbs_model *m, double omega, double eps, rbs_seal_coeffs *c, rbs_seal_base *b,
                  double in[3], int *clamped, rbs_error *err);
    /* one paragraph for the report: the source and its inputs (never fails; truncates) */
    void (*describe)(const rbs_model *m, char *buf, size_t len);
} rbs_coeff_source_type;

/* The registered sources: rbs_coeff_source_at(i) for i < rbs_coeff_source_count() (= RBS_NMETHODS), index i
 * the method RBS_METHOD_* i; NULL out of range. */
size_t rbs_coeff_source_count(void);
const rbs_coeff_source_type *rbs_coeff_source_at(size_t i);
/* The source named name ("traditional", "vp"), or NULL. */
const rbs_coeff_source_type *rbs_coeff_source_find(const char *name);
/* The registry index of t (its method), or -1 when t is not registered (a caller's own source). */
int rbs_coeff_source_index(const rbs_coeff_source_type *t);

/* The common end of a source's `direct`: Childs' base values at (omega, v_z = v[0], z = v[1]), the coefficients
 * at eps with tau = v[2]; fills what the caller asked for (b, in, clamped = cl may be NULL). A failure of the base
 * values is prefixed "<name> seal at speed ... rad/s, eps ...". */
int rbs_coeff_source_direct_end(const rbs_model *m, double omega, double eps, const double v[3], int cl,
                                const char *name, rbs_seal_coeffs *c, rbs_seal_base *b, double in[3], int *clamped,
                                rbs_error *err);

/* The records (coeff_trad.c, coeff_vp.c). */
extern const rbs_coeff_source_type rbs_coeff_source_traditional;
extern const rbs_coeff_source_type rbs_coeff_source_vp;

/* The VP tables of one model shared between rotors (issue 24): the table at a speed is a pure function of
 * the model and the speed (coeff_vp.c build_table), so a rotor whose `vp` state is prepared (fast = 1) at a
 * speed some rotor of the same model prepared before copies that table (nodes, spacing, measured error)
 * instead of building it again — the same bits. Keyed by the speed's bits; thread-safe (an OpenMP critical
 * section around the lookup and the insertion; two threads that build the same speed at once insert it
 * once). At most RBS_VP_CACHE_MAX_DOUBLES doubles are kept (then a build is not stored). The sources read
 * it through rbs_model.vp_cache when its model is the one the cache was made for. */
typedef struct rbs_vp_cache rbs_vp_cache;
#define RBS_VP_CACHE_MAX_DOUBLES ((size_t)4 << 20) /* 32 MB (pump-default stores about 0.6 M doubles) */
/* A cache for model m (which must outlive it): RBS_OK or RBS_ENOMEM (*out NULL). */
int rbs_vp_cache_new(rbs_vp_cache **out, const rbs_model *m, rbs_error *err);
void rbs_vp_cache_free(rbs_vp_cache *c); /* accepts NULL */
/* Tables stored, and lookups that found one (for tests and the bench). */
size_t rbs_vp_cache_size(const rbs_vp_cache *c);
size_t rbs_vp_cache_hits(const rbs_vp_cache *c);

/* For sources: the slopes d/dε of the (1 − ε²) factors f1 = (1 − ε²)^−n1, f2 = (1 − ε²)^−n2 of the seal p
 * (rbs_seal_ecc_factors gives f1, f2), 2 n ε f / (1 − ε²). eps < 1. */
static inline void rbs_coeff_source_ecc_slopes(const rbs_seal_params *p, double eps, double f1, double f2,
                                               double *df1, double *df2)
{
    const double u = 1.0 - eps * eps;
    *df1 = 2.0 * p->n1 * eps * f1 / u;
    *df2 = 2.0 * p->n2 * eps * f2 / u;
}

#endif
