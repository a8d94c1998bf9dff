/* rbs/sweep.h — speed sweeps of both seal methods (doc/method.md §4–5): per speed a one-speed simulation, motion
 * type, spectra, linear modes; per method the events; time histories at the characteristic speeds.
 * Parallel with OpenMP over methods and (independent mode) speeds; results do not depend on the thread
 * count, since every work item is computed the same way whichever thread runs it. */
#ifndef RBS_SWEEP_H
#define RBS_SWEEP_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/model.h"
#include "rbs/result.h"
#include "rbs/sim.h"

/* The speeds and integration settings of a sweep (the [sweep] section of a variant). */
typedef struct rbs_sweep_settings {
    double start, stop, step;   /* [rad/s] */
    unsigned revolutions, transient;
    double tolerance;           /* integrator relative tolerance */
    int mode;                   /* RBS_MODE_* (rbs/result.h) */
} rbs_sweep_settings;

/* Progress callback: called after each finished speed (from worker threads: must be thread-safe). */
typedef void (*rbs_progress_fn)(void *ud, int method, double speed, size_t done, size_t total);

typedef struct rbs_sweep_opts {
    rbs_sweep_settings s;      /* speeds, revolutions, transient, tolerance, mode */
    int run_method[RBS_NMETHODS]; /* 1 = run this method */
    unsigned threads;          /* 0 = OpenMP default */
    int fast;                  /* VP tables (1) or direct RBF evaluation in the RHS (0: reference path) */
    int early_exit;            /* transient may end early once period-1 is reached or the attractor settled */
    int shooting;              /* with early_exit: a slowly decaying near-period-1 transient is ended by the
                                  shooting solution (rbs/sim.h shoot; default 1) */
    int linear;                /* run the linear stability analysis per speed */
    int coastdown;             /* continuation mode: after each run-up, a coast-down from its final state at
                                  the top speed down the grid (default 1; ignored in the other modes) */
    unsigned spectrum_spr;     /* samples per revolution for spectra (default 64) */
    double max_order;          /* spectra stored up to this order (default 3) */
    unsigned history_revs, history_spr; /* time histories at characteristic speeds: the last history_revs
                                            revolutions at history_spr samples/rev (defaults 40, 32) */
    int floquet_in_chain;      /* 1: a continuation item starts the method's Floquet pass (rbs_periodic_method)
                                  as an OpenMP task once its run-up is done, beside its coast-down; the
                                  hysteresis part and methods not done that way follow in rbs_sweep_finish.
                                  rbs_sweep_run sets it; 0 (default): all of it in rbs_sweep_finish */
    double lyap_tolerance;     /* the integrator tolerance of the Lyapunov tangent runs (rbs_periodic_lyapunov);
                                  0 (default): RBS_LYAP_TOLERANCE (1e-6; the Floquet shots keep 1e-8), which
                                  needs about half the pass's evaluations of 1e-8 (doc/method.md §9) */
    int stiff_method;          /* the stiff stretches' method (rbs/integrator.h): RBS_STIFF_RODAS (0, default)
                                  or RBS_STIFF_RADAU; opt-in (issue 24, doc/method.md §4) */
    rbs_progress_fn progress;
    void *progress_ud;
    volatile const int *cancel; /* when it becomes non-zero the sweep stops with RBS_EINTR */
} rbs_sweep_opts;

void rbs_sweep_opts_default(rbs_sweep_opts *o, const rbs_sweep_settings *s);

/* Does this sweep run coast-downs (continuation mode with o->coastdown)? */
int rbs_sweep_coastdown_on(const rbs_sweep_opts *o);
/* The Lyapunov tangent runs' tolerance this sweep uses: o->lyap_tolerance, or RBS_LYAP_TOLERANCE when it
 * is 0 (rbs/periodic.h). */
double rbs_sweep_lyap_tolerance(const rbs_sweep_opts *o);

/* The coast-down may stop once it has run this many grid steps below the speed where period-1 returns
 * (rbs_analysis_coastdown_return); otherwise it runs down to the first speed. */
#define RBS_COAST_BELOW 5

/* Kept revolutions per coast-down speed (the run-up keeps revolutions − transient): the coast-down feeds the
 * return of period-1 (Poincaré spread), the bifurcation map's overlay (50 points per speed) and the coast-down
 * table (amplitudes, 1x and sub-synchronous components: bins of 1/50 order). */
#define RBS_SWEEP_COAST_KEPT 50u

/* The one-speed options a sweep uses: history (the re-runs of characteristic speeds keep a time history),
 * coast (a coast-down speed: kept window RBS_SWEEP_COAST_KEPT). so->shoot is left NULL: the sweep sets it
 * to its workspace's shooting solver (rbs_periodic_new_rotor on a rotor of the method) when o->shooting. */
void rbs_sweep_sim_opts(const rbs_sweep_opts *o, int history, int coast, rbs_sim_opts *so);

/* Number of speeds start, start+step, ..., <= stop (1 when start == stop). */
size_t rbs_sweep_count(const rbs_sweep_settings *s);

/* Run the sweep of model m and fill r->methods[] (per-speed arrays are malloc'ed and released by
 * rbs_results_free) and the sweep fields of r. char_speeds: the report's characteristic speeds (histories
 * are kept there and at each event, snapped to the nearest swept speed). */
int rbs_sweep_run(const rbs_model *m, const rbs_sweep_opts *o, const double *char_speeds, size_t n_char,
                  rbs_results *r, rbs_error *err);

/* Work items of a sweep, in a fixed order (for distributing over processes): a continuation/coastdown
 * sweep has one item per method (a whole speed chain), an independent sweep one per (method, speed).
 * With coast-down on, a continuation item is the run-up followed by its coast-down (which starts from the
 * run-up's final state, so the two never part: the dependency is inside the item), filling
 * methods[method].coast. */
typedef struct rbs_sweep_item {
    int method;
    size_t first, count;  /* speed indices [first, first+count) in ascending order */
    int coastdown;        /* 1: the coast-down follows the run-up */
} rbs_sweep_item;
size_t rbs_sweep_items(const rbs_sweep_opts *o, rbs_sweep_item *items, size_t cap);

/* Bisection runs that locate the coast-down's return to period-1 inside its grid bracket (issue 22): the
 * bracket shrinks to 1/2^RBS_SWEEP_RETURN_RUNS of the grid step pair (20 rad/s -> 1.25 rad/s). */
#define RBS_SWEEP_RETURN_RUNS 4
/* runs at one bisection speed at most while its whirl has not settled (each from the last one's end) */
#define RBS_SWEEP_RETURN_HOLD 4

/* Low-level parts used by rbs_sweep_run (and by the MPI driver, which runs items on several ranks):
 * run one item into r (methods must be allocated with rbs_sweep_prepare), then finish (events, histories). */
int rbs_sweep_prepare(const rbs_model *m, const rbs_sweep_opts *o, rbs_results *r, rbs_error *err);
int rbs_sweep_run_items(const rbs_model *m, const rbs_sweep_opts *o, const rbs_sweep_item *items, size_t n_items,
                        rbs_results *r, rbs_error *err);
/* The speeds where the pump runs (issue 23), whose time histories rbs_sweep_finish keeps beside the report's
 * characteristic speeds: [operating] min, rated, max (MCS), trip and the speed of the smallest orbit margin
 * (criteria orbit.at_speed, when judged), those inside the sweep (half a step beyond its ends allowed), in
 * that order (not unique); none without an operating range. Returns their count (<= RBS_SWEEP_OP_SPEEDS). */
#define RBS_SWEEP_OP_SPEEDS 5
size_t rbs_sweep_operating_speeds(const rbs_results *r, const rbs_method_result *mr, double out[RBS_SWEEP_OP_SPEEDS]);
/* The stored time histories at those speeds (each the grid speed nearest): hist[i] indexes mr->hist, roles[i]
 * has bit j set for each speed j of rbs_sweep_operating_speeds's order (RBS_OPSPEED_*) it stands for; unique,
 * ascending speed. Returns their count (0 without an operating range or histories). */
enum { RBS_OPSPEED_MIN = 0, RBS_OPSPEED_RATED = 1, RBS_OPSPEED_MCS = 2, RBS_OPSPEED_TRIP = 3, RBS_OPSPEED_ORBIT = 4 };
size_t rbs_sweep_operating_histories(const rbs_results *r, const rbs_method_result *mr, size_t hist[RBS_SWEEP_OP_SPEEDS],
                                     unsigned roles[RBS_SWEEP_OP_SPEEDS]);
int rbs_sweep_finish(const rbs_model *m, const rbs_sweep_opts *o, const double *char_speeds, size_t n_char,
                     rbs_results *r, rbs_error *err);

#endif
