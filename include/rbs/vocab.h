/* rbs/vocab.h — the vocabulary of the results, light (src/core/vocab.c): seal-coefficient methods, outcomes of
 * one speed, motion types, events, sweep modes, bifurcation types, criticality and hysteresis status, as
 * enums and as name tables (the spelling used in results.json, the CSV files and on the command line; each
 * name spelled once, in vocab.c). Includes no physics header: a file that only names these includes this. */
#ifndef RBS_VOCAB_H
#define RBS_VOCAB_H

#include <stddef.h>

/* Where the seal's coefficients come from: the traditional constants or the VP response surfaces. */
enum { RBS_METHOD_TRAD = 0, RBS_METHOD_VP = 1, RBS_NMETHODS = 2 };
/* The most methods one results object lists (rbs_results.methods, n_methods of them). */
enum { RBS_MAX_METHODS = RBS_NMETHODS };

/* The identity of a method as results.json and the report show it (issue 19): name, the key in results.json,
 * figure ids and CSV names ("traditional", "vp"); title, its name in figure legends and the text ("traditional",
 * "VP"); short_title, in narrow table cells ("trad.", "VP"); rank, the report's order: rank 0 (VP, the
 * subject) is listed first, drawn last (on top of the others) and gets the first figure style (solid line,
 * filled circles), rank 1 (traditional) the second (dashed, open squares); colour, of its curves and labels,
 * 0xRRGGBB. */
typedef struct rbs_method_info {
    const char *name, *title, *short_title;
    int rank;
    unsigned colour;
} rbs_method_info;
/* The identity of method (RBS_METHOD_*); NULL when out of range. */
const rbs_method_info *rbs_method_info_of(int method);
/* Every method id in report order (rank ascending: vp, traditional), at most cap; returns how many. */
size_t rbs_method_ids_ranked(int *ids, size_t cap);
/* The pairs the report compares, as method ids: pair k (k < rbs_method_npairs()) is {subject, reference};
 * today one pair, VP against traditional. Returns 0 and leaves pair alone when k is out of range. */
size_t rbs_method_npairs(void);
int rbs_method_pair_ids(size_t k, int pair[2]);

/* Outcomes of one speed (rbs_sim_run, rbs/sim.h). STIFF: one revolution needed more than max_rhs_per_rev
 * right-hand-side evaluations (the oil film drove the explicit integrator's step to a tiny fraction of a
 * revolution); the run is stopped there and recorded, not waited for. */
enum { RBS_OUTCOME_OK = 0, RBS_OUTCOME_CONTACT = 1, RBS_OUTCOME_DIVERGED = 2, RBS_OUTCOME_STIFF = 3 };

/* Motion types of a speed's steady state. */
enum { RBS_MOTION_PERIOD1 = 0, RBS_MOTION_PERIODN = 1, RBS_MOTION_QUASI = 2, RBS_MOTION_CHAOTIC = 3,
       RBS_MOTION_CONTACT = 4, RBS_MOTION_DIVERGED = 5 };
enum { RBS_MOTION_TRANSIENT = 6 }; /* growing spread with max |mu| within RBS_TRANSIENT_MU_TOL of 1 */

/* Sweep modes: run-up from the previous speed, each speed from its own equilibrium, top speed down. */
enum { RBS_MODE_CONTINUATION = 0, RBS_MODE_INDEPENDENT = 1, RBS_MODE_COASTDOWN = 2 };

/* The events of a method (rbs_method_result.events[]). */
enum { RBS_EV_CRITICAL = 0, RBS_EV_BIFURCATION = 1, RBS_EV_OIL_WHIRL = 2, RBS_EV_STABILITY = 3, RBS_NEVENTS = 4 };
/* key of the event in results.json and compare (rbs_event_key(RBS_EV_SYNC_LOSS)); not one of the
 * RBS_NEVENTS events[] (it has more fields): rbs_method_result.floquet */
#define RBS_EV_SYNC_LOSS RBS_NEVENTS

/* Bifurcation type of a Floquet crossing (rbs/periodic.h). */
enum {
    RBS_BIF_NONE = 0,
    RBS_BIF_NEIMARK_SACKER = 1, /* complex pair leaves the unit circle: secondary Hopf, a torus emerges */
    RBS_BIF_PERIOD_DOUBLING = 2,/* μ = −1 */
    RBS_BIF_FOLD = 3            /* μ = +1: saddle-node of the orbit (a jump) */
};

/* Criticality of a loss of synchronous stability (rbs_periodic_criticality, rbs/periodic.h). */
enum { RBS_CRIT_UNDETERMINED = 0, RBS_CRIT_SUPERCRITICAL = 1, RBS_CRIT_SUBCRITICAL = 2 };

/* Hysteresis of the located loss (rbs_analysis_regain): not determined (no coast-down, or it never
 * regains period-1), none (the coast-down regains period-1 within the grid step that holds the loss: a
 * supercritical loss), a bracket (a settled non-period-1 motion coexists with the stable orbit below the
 * loss: subcritical). */
/* located (issue 22): the grid said none, but the return located between the grid speeds of that step
 * (rbs_sweep_finish) lies below the loss: a hysteresis narrower than the grid step, its width from the
 * located return (return_lo, return_hi), so that the status and the widths say the same. */
enum { RBS_HYST_UNKNOWN = 0, RBS_HYST_NONE = 1, RBS_HYST_BRACKET = 2, RBS_HYST_LOCATED = 3 };

/* Names. The *_name functions return "unknown" for an out-of-range value; the *_parse functions -1 for an
 * unknown name. */
const char *rbs_motion_name(int motion);   /* "period-1", "period-n", "quasi-periodic", "chaotic", "contact", "diverged" */
int rbs_motion_parse(const char *s);
const char *rbs_event_key(int ev);         /* "critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold";
                                              RBS_EV_SYNC_LOSS: "synchronous_stability_loss" */
const char *rbs_outcome_name(int outcome); /* "ok", "contact", "diverged", "stiff" */
int rbs_outcome_parse(const char *s);
const char *rbs_mode_name(int mode);       /* "continuation", "independent", "coastdown" */
int rbs_mode_parse(const char *s);
const char *rbs_method_name(int method);   /* "traditional", "vp" */
int rbs_method_parse(const char *name);    /* -1 when unknown */

/* The same tables by kind, for generic code (the results reader, the CSV writer, messages). */
enum { RBS_NAMES_MOTION, RBS_NAMES_OUTCOME, RBS_NAMES_EVENT, RBS_NAMES_MODE, RBS_NAMES_METHOD };
/* bifurcation types (index RBS_BIF_*: "none", "neimark-sacker", "period-doubling", "fold") and
 * criticality (RBS_CRIT_*: "undetermined", "supercritical", "subcritical") of the Floquet analysis */
enum { RBS_NAMES_BIF = RBS_NAMES_METHOD + 1, RBS_NAMES_CRIT };
enum { RBS_NAMES_HYST = RBS_NAMES_CRIT + 1 }; /* RBS_HYST_*: "not determined", "none", "bracket", "located" */
/* the stiff stretches' method (RBS_STIFF_RODAS, RBS_STIFF_RADAU of rbs/integrator.h): "rodas", "radau" */
enum { RBS_NAMES_STIFF = RBS_NAMES_HYST + 1 };
const char *rbs_names_name(int kind, int value);      /* "unknown" when out of range */
int rbs_names_parse(int kind, const char *s);          /* -1 when unknown */
/* Write the allowed names as "a, b, c" to buf (truncated to len); returns buf. */
char *rbs_names_join(int kind, char *buf, size_t len);

#endif
