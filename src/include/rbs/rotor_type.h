/* rbs/rotor_type.h — the rotor topology interface (issue 19, doc/method.md §3.11): each rotor topology is a const
 * type record in the style of GSL's step types (gsl_odeiv2_step_type), as the seal and bearing models and the
 * coefficient sources are (rbs/seal_model.h, rbs/bearing_model.h, rbs/coeff_source.h): a name, its state size,
 * its stations and their names, its parameter table, and the operations the analyses read (right-hand side,
 * Jacobians, static equilibrium, scales, the disk's linear data). The topologies are registered in one table
 * (rotor_type.c); the first, "threemass" (rotor.c: the disk on a shaft between two journal bearings, paper
 * Eq. 9), is the default; "jeffcott" (rotor_jeffcott.c) is one disk on a massless shaft.
 *
 * State layout of every topology: the positions of the stations, (X, Y) of station k at 2k, 2k+1 [m], then
 * their time derivatives at npos + 2k, npos + 2k + 1 [m/s], npos = 2·n_stations = n_state/2. Station 0 is
 * the disk: the seal, the unbalance and an applied cross-coupling act there. */
#ifndef RBS_ROTOR_TYPE_H
#define RBS_ROTOR_TYPE_H

#include <stddef.h>

#include "rbs/bearing_model.h" /* rbs_model_param */
#include "rbs/error.h"
#include "rbs/model.h"
#include "rbs/rotor.h" /* RBS_MAX_STATE */

/* A rotor topology. The state (alloc) belongs to one rotor context (one thread); the model must outlive it. */
typedef struct rbs_rotor_type {
    const char *name;                 /* the value of [rotor] model */
    const char *title;                /* one line: what the topology is */
    size_t n_state;                   /* the state's size, even, <= RBS_MAX_STATE */
    size_t n_stations;                /* n_state / 4 stations of (X, Y) */
    const char *const *stations;      /* n_stations names ("disk", "journal 2", ...) */
    const char *const *coords;        /* n_state / 2 position labels ("x1", "y1", ...) */
    const int *axial;                 /* the stations in axial order along the shaft (the drawings' order) */
    const char *summary;              /* one sentence for the report's model section (NULL: the report's own text
                                       * of the default topology) */
    const rbs_model_param *params;    /* its keys in [rotor]: offsets into rbs_rotor_params */
    size_t n_params;
    /* the state for model m (RBS_OK; RBS_ENOMEM, RBS_EINVAL for parameters outside the topology's range);
     * *state NULL on failure. alloc NULL: the topology is the rotor context's own (threemass), whose state
     * is the rbs_rotor itself. */
    int (*alloc)(const rbs_model *m, void **state, rbs_error *err);
    void (*free)(void *state); /* accepts NULL */
    /* the per-speed part at omega [rad/s] > 0 */
    int (*prepare)(void *state, double omega, int fast, rbs_error *err);
    void (*set_unbalance)(void *state, int on);
    /* dy/dt at (t [s], y): 0, or 1 outside the topology's range (contact). Never allocates. */
    int (*rhs)(double t, const double *y, double *f, void *state);
    /* the full right-hand side's ∂f/∂y (n_state², row-major) at (t, y), as rhs returns */
    int (*jacobian_analytic)(double t, const double *y, double *J, void *state);
    /* the same and ∂f/∂t (the integrator's Rosenbrock callback) */
    int (*jacobian_ode)(double t, const double *y, double *J, double *ft, void *state);
    /* J·w without forming J, and f with J·w in one call */
    int (*jvp)(double t, const double *y, const double *w, double *Jw, void *state);
    int (*rhs_jvp)(double t, const double *y, const double *w, double *f, double *Jw, void *state);
    /* the static equilibrium at the prepared speed (no unbalance, velocities 0): y (n_state), *residual (may
     * be NULL) its relative force residual */
    int (*equilibrium)(const void *state, double *y, double *residual, rbs_error *err);
    /* ∂f/∂y of the autonomous part (unbalance off) at y, as the linear analyses read it */
    int (*jacobian)(const void *state, const double *y, double *J, rbs_error *err);
    /* the state's scales (n_state): lengths [m], then lengths × Ω [m/s] */
    void (*scales)(const void *state, double *s);
    /* the disk's effective mass [kg] at state y (with a seal's added mass) and the unbalance force's
     * amplitude [N] at speed W [rad/s] (the linear unbalance response and Q0) */
    void (*disk_linear)(const void *state, const double *y, double W, double *mass, double *unbalance);
    /* one paragraph for the report (never fails; truncates) */
    void (*describe)(const rbs_model *m, char *buf, size_t len);
} rbs_rotor_type;

/* The registered topologies: rbs_rotor_type_at(i) for i < rbs_rotor_type_count(); the first is the default. */
size_t rbs_rotor_type_count(void);
const rbs_rotor_type *rbs_rotor_type_at(size_t i);
/* The topology named name, or NULL. */
const rbs_rotor_type *rbs_rotor_type_find(const char *name);
/* p->type, or the default when it is NULL. */
const rbs_rotor_type *rbs_rotor_params_type(const rbs_rotor_params *p);
/* The parameter of topology t keyed key, or NULL. */
const rbs_model_param *rbs_rotor_type_param(const rbs_rotor_type *t, const char *key);

/* The rotor context's topology (rotor.c). */
const rbs_rotor_type *rbs_rotor_topology(const rbs_rotor *r);

/* The records (rotor.c, rotor_jeffcott.c). */
extern const rbs_rotor_type rbs_rotor_type_threemass;
extern const rbs_rotor_type rbs_rotor_type_jeffcott;

#endif
