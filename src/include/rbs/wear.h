/* rbs/wear.h — the wear margin of a seal (doc/method.md §8.2): the seal clearance factor (× as-new) at which
 * the synchronous orbit at trip speed loses stability (max |μ| = 1, shooting and bisection on the factor, no
 * sweep), and the factor at which the smallest linear log decrement over the operating speeds falls to the
 * requirement. Numbers only; the model is not modified. */
#ifndef RBS_WEAR_H
#define RBS_WEAR_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/model.h"

typedef struct rbs_wear_opts {
    double trip;              /* trip speed [rad/s] (the orbit's speed) */
    const double *speeds;     /* the speeds of the linear criterion [rad/s] (e.g. the sweep's in [min, trip]) */
    size_t n_speeds;
    double required;          /* required smallest log decrement (criteria.min_log_decrement) */
    double f_max;             /* largest factor looked at (default 4; at most what keeps C <= 0.01 m) */
    double ftol;              /* bracket width of the located factors (default 1e-3) */
    double tolerance;         /* integrator relative tolerance of the shooting (default 1e-8) */
} rbs_wear_opts;

void rbs_wear_opts_default(rbs_wear_opts *o);

enum {
    RBS_WEAR_FOUND = 0,       /* the factor is located (within ftol) */
    RBS_WEAR_ABOVE = 1,       /* still stable / above the requirement at f_max: the factor is > f_max */
    RBS_WEAR_AS_NEW = 2,      /* already unstable / below the requirement as new (factor 1) */
    RBS_WEAR_UNKNOWN = 3      /* no answer (the orbit could not be found: reason says why) */
};

typedef struct rbs_wear_result {
    int method;
    double orbit_factor;      /* factor of max |μ| = 1 at trip (a bound for ABOVE: f_max; NAN otherwise) */
    int orbit_kind;           /* RBS_WEAR_* */
    double orbit_mu_new;      /* max |μ| of the as-new orbit at trip (NAN when not found) */
    double linear_factor;     /* factor where the smallest log decrement over the speeds = required */
    int linear_kind;
    double logdec_new;        /* smallest log decrement of the as-new rotor over the speeds */
    unsigned solves;          /* shooting solves made */
    char reason[256];         /* why a factor is UNKNOWN ("" otherwise) */
} rbs_wear_result;

/* The wear margins of method (RBS_METHOD_*) of model m. RBS_OK with kinds saying what was found (an orbit
 * that cannot be found is RBS_WEAR_UNKNOWN with its reason, not an error); RBS_EINVAL for bad options,
 * RBS_ENOMEM. */
int rbs_wear_margin(const rbs_model *m, int method, const rbs_wear_opts *o, rbs_wear_result *out, rbs_error *err);

/* The kind as a word: "found", "above", "as-new", "unknown". */
const char *rbs_wear_kind_name(int kind);

#endif
