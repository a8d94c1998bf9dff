/* rbs/sim.h — one-speed simulation: integrate `revolutions` revolutions from a given state, drop the
 * transient, collect Poincaré points, amplitudes, uniform samples for spectra and (optionally) the time
 * history of the kept window (doc/method.md §4–5). Dimensionless outputs as in doc/method.md §2. */
#ifndef RBS_SIM_H
#define RBS_SIM_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/integrator.h"
#include "rbs/rotor.h"
#include "rbs/vocab.h" /* the outcomes of one speed, RBS_OUTCOME_* */

/* Default work cap [RHS evaluations per revolution]. Measured normal values: 200-350 above 600 rad/s and
 * about 2000 at 90 rad/s on pump-default, up to 13 000 on paper-geometry (journals at 0.96 c); the stiff
 * inputs of a 1e-6 m bearing clearance need 2.7e7. 200 000 is 15x the largest normal value and 135x below
 * the stiff one; a capped revolution costs about 200 000 x 180 ns = 36 ms. */
#define RBS_SIM_MAX_RHS_PER_REV 200000.0

/* Default stiff_spr: the Rosenbrock method takes over where the explicit steps are held by stability below
 * T/1000 (6000 RHS evaluations per revolution; pump-default's stiffest speed, 90 rad/s, takes about 2000):
 * a Rosenbrock step costs about three explicit ones and takes 300-400 per revolution on paper-geometry's
 * whip (doc/method.md §4), so shorter explicit steps than T/1000 are where it pays. */
#ifndef RBS_SIM_STIFF_SPR /* a measurement build may set it (-DRBS_SIM_STIFF_SPR=500u) */
#define RBS_SIM_STIFF_SPR 1000u
#endif

#define RBS_SIM_PERIOD_MAX 4 /* largest period of the period-n early end [revolutions] */

#define RBS_SIM_SETTLE_MAX 100 /* largest settle window [revolutions] */
/* The settled-attractor test applies only to motion whose disk Poincaré points spread at least this much
 * [clearance units] in both windows (10x the bifurcation rule's 1e-3): near period-1, slow growth or decay
 * passes a window comparison; there the period-1 test or the shooting solution ends the transient. */
#define RBS_SIM_SETTLE_SPREAD 1e-2
/* The reference-attractor test (rbs_sim_opts.ref_poincare): statistics compared (x1 y1 x2 y2, both radii, the
 * disk phase), the reference's points used (its last ones), and the relative envelope agreement. */
#define RBS_SIM_REF_STATS 7
#define RBS_SIM_REF_MAX 300
#define RBS_SIM_REF_AMP_REL 0.01

#define RBS_NPC 8  /* values per Poincaré point / history sample: x1 y1 x2 y2 x1' y1' x2' y2' */

struct rbs_periodic; /* rbs/periodic.h */

typedef struct rbs_sim_opts {
    unsigned revolutions;   /* total revolutions (default 450) */
    unsigned transient;     /* discarded revolutions (default 300), < revolutions */
    double tolerance;       /* integrator relative tolerance (default 1e-8) */
    int early_exit;         /* end the transient once 3 successive Poincaré points agree to 1e-9, or (settle_revs
                             * > 0) once the attractor has settled; 0 = always the whole transient */
    unsigned spectrum_spr;  /* uniform samples per revolution of Y1, Y2 for spectra (>= 32; default 64) */
    unsigned amp_spr;       /* uniform grid per revolution that spectra and history subsample (default 1024);
                             * with amp_sampled also the points whose extremes give the amplitudes */
    int amp_sampled;        /* 0 (default): amplitudes from the exact extremes of the dense polynomial of
                             * each step; 1: from amp_spr sampled points (the former method; test reference) */
    unsigned settle_revs;   /* W: with early_exit, end the transient when two consecutive W-revolution windows
                             * agree (see sim.c); 0 = only the period-1 test (default 50, <= RBS_SIM_SETTLE_MAX) */
    double settle_tol;      /* window amplitude and centre agreement [clearance units] (default 2e-4) */
    double settle_ks;       /* largest KS statistic of the Poincaré radii / phase (default 0.2) */
    int settle_reuse;       /* 1 (default): when the attractor has settled, the agreeing settle windows (2W or
                             * 3W revolutions already integrated, see sim.c) are the start of the kept window;
                             * 0: the kept window follows the settle decision. Needs amp_sampled = 0 */
    int p1_repeat;          /* 1 (default): a period-1 kept window (the early end by agreeing Poincaré points, or
                             * a shooting solution) integrates one revolution of the orbit and repeats it
                             * kept_revs times; 0: integrates every kept revolution */
    struct rbs_periodic *shoot; /* NULL (default), or the shooting workspace of the same rotor model and method
                             * (rbs_periodic_new_rotor on a rotor of its own): with early_exit, a transient
                             * that is near period-1 and still decaying after shoot_after revolutions is
                             * ended by Newton on the stroboscopic map (see sim.c) */
    unsigned shoot_after;   /* first revolution of a shooting attempt (default 30, >= 20) */
    const double *ref_poincare; /* NULL (default), or a settled attractor of the same rotor at this speed:
                             * ref_n Poincaré points (RBS_NPC values each, clearance units, as in the result)
                             * and its amplitudes ref_amp (half peak-to-peak x1 y1 x2 y2). With early_exit,
                             * from revolution 2W on, a W-revolution window that agrees with it in
                             * distribution and envelope ends the transient (see sim.c): the coast-down passes
                             * the run-up's kept window at the same speed */
    size_t ref_n;
    double ref_amp[4];
    unsigned history_spr;   /* time-history samples per revolution (divides amp_spr); 0 = no history */
    unsigned history_revs;  /* keep the last history_revs revolutions of the kept window */
    int fast;               /* VP 1-D tables (1, default) or direct RBF evaluation (0) */
    double max_rhs_per_rev; /* work cap per revolution (default RBS_SIM_MAX_RHS_PER_REV; RHS-equivalent work,
                             * rbs_integrator_work); 0 = none */
    int stiff;              /* RBS_STIFF_AUTO (default): Dormand–Prince with stiffness detection switching to
                             * the Rosenbrock method (rbs/integrator.h) with the rotor's analytic Jacobian;
                             * RBS_STIFF_OFF: Dormand–Prince only; RBS_STIFF_ALWAYS: Rosenbrock only */
    int period_n;           /* 1 (default): with early_exit, a transient whose Poincaré displacements repeat
                             * with period n = 2 .. RBS_SIM_PERIOD_MAX to 1e-9 of clearance at three
                             * successive revolutions ends (as period 1 does; with p1_repeat its n revolutions
                             * are integrated and repeated); 0: off */
    int stiff_method;       /* the stiff stretches' method: RBS_STIFF_RODAS (0, default) or RBS_STIFF_RADAU (1,
                             * Radau IIA; rbs/integrator.h) */
    unsigned stiff_spr;     /* with RBS_STIFF_AUTO: switch only where the explicit steps are shorter than
                             * T / stiff_spr (default RBS_SIM_STIFF_SPR); 0: on stiffness alone */
    volatile const int *cancel; /* NULL, or a flag (set by a signal handler): when non-zero, rbs_sim_run
                                 * returns RBS_EINTR within about 1000 integrator steps (~1 ms) */
} rbs_sim_opts;

typedef struct rbs_sim_result {
    double speed;
    int method;
    int outcome;               /* RBS_OUTCOME_* */
    unsigned outcome_rev;      /* revolution of contact / divergence / stiff (1-based), 0 when ok */
    double step_reached;       /* stiff: the integrator's step size when the cap was hit [s]; else 0 */
    double rhs_in_rev;         /* stiff: RHS evaluations spent in that revolution; else 0 */
    double amplitude[4];       /* half peak-to-peak of x1, y1, x2, y2 over the kept window */
    double mean[4];            /* mean of x1, y1, x2, y2 over the kept window */
    size_t n_poincare;         /* kept Poincaré points, RBS_NPC values each */
    double *poincare;
    size_t n_spec;             /* uniform samples over the kept window (spectrum_spr per revolution) */
    double *spec_y1, *spec_y2;
    double *spec_x1, *spec_x2; /* the horizontal displacements at the same samples (full spectrum of x + iy) */
    size_t n_hist;             /* history samples (RBS_NPC values each), history_spr per revolution */
    double *hist;
    unsigned kept_revs;        /* revolutions in the kept window (= revolutions − transient) */
    unsigned transient_used;   /* revolutions before the kept window (< transient when ended early); the run
                                * integrated transient_used + kept_revs revolutions */
    unsigned revs_run;         /* revolutions integrated (transient_used + kept_revs, or transient_used + 1 when
                                * the period-1 kept window repeats its orbit) */
    unsigned long shoot_nfev;  /* augmented RHS evaluations of shooting solves (not in stats.nfev) */
    int shot;                  /* 1: the kept window starts from a converged, stable shooting orbit */
    unsigned period_repeat;    /* n >= 2: the transient ended on a period-n orbit (opts.period_n); else 0 */
    double shoot_x0[RBS_MAX_STATE]; /* that orbit's state at the kept window's start (SI; rbs_rotor_nstate used) */
    unsigned settle_window;    /* the settle windows that ended the transient [revolutions]: W, the long
                                * windows 2W, or 0 (not ended by the settle test) */
    int settle_ref;            /* 1: the transient ended because its last W revolutions agree with
                                * opts->ref_poincare (settle_window W) */
    unsigned kept_reused;      /* revolutions at the kept window's start that were integrated before the
                                * settle decision and passed it (0 .. 3 settle_revs; 0 without reuse) */
    double clamped_share;      /* VP: share of integration time with clamped surface inputs */
    rbs_integrator_stats stats;
    double start_state[RBS_MAX_STATE], final_state[RBS_MAX_STATE]; /* SI; rbs_rotor_nstate used, the rest 0 */
    /* capacities (from the options the result was made for) */
    size_t cap_poincare, cap_spec, cap_hist;
    /* private: ring of per-revolution samples of the transient (spectrum, history) for settle_reuse */
    unsigned cap_ring, ring_spr, ring_hspr;
    double *ring_spec, *ring_hist;
} rbs_sim_result;

void rbs_sim_opts_default(rbs_sim_opts *o);
int rbs_sim_opts_check(const rbs_sim_opts *o, rbs_error *err);

/* Allocate a result able to hold a run with options o (buffers reused by every run). */
int rbs_sim_result_new(rbs_sim_result **out, const rbs_sim_opts *o, rbs_error *err);
void rbs_sim_result_free(rbs_sim_result *r);

/* Run at the rotor's current speed from y0 (SI state). Contact, divergence and stiff are outcomes (RBS_OK
 * is returned); RBS_EINTR when o->cancel became non-zero; other failures are errors. it must have been
 * made for rbs_rotor_nstate(rot) components (the topology's; threemass: RBS_NSTATE). The records (Poincaré
 * points, histories, amplitudes) hold the first two stations (x1 y1 x2 y2); a one-station rotor (jeffcott)
 * has 0 in the second's. */
int rbs_sim_run(const rbs_rotor *rot, rbs_integrator *it, const rbs_sim_opts *o, const double *y0,
                rbs_sim_result *res, rbs_error *err);

#endif
