/* rbs/result.h — the results data model produced by the sweeps (src/core/result.c): per speed, per
 * method and per job; allocation and release; the names of motions, outcomes, events, methods and
 * sweep modes (each spelled once, in src/core/result.c). Numbers only: the JSON form (results.json)
 * is rbs/results.h (src/io). Dimensionless displacements are in clearance units. */
#ifndef RBS_RESULT_H
#define RBS_RESULT_H

#include <stddef.h>
#include "rbs/criteria.h"
#include "rbs/error.h"
#include "rbs/result_fields.h"
#include "rbs/vocab.h"

/* motions (RBS_MOTION_*), sweep modes (RBS_MODE_*), events (RBS_EV_*), methods, outcomes, bifurcation types,
 * criticality, hysteresis status and their names: rbs/vocab.h */

#define RBS_MAX_REPORT_SPEEDS 32

/* One detected event; value is NAN when it does not occur in the range (reason says why). */
typedef struct rbs_event {
    double value;          /* [rad/s] */
    char rule[256];        /* the rule that produced it (printed in the report) */
    char evidence[512];    /* the numbers compared */
    char reason[256];      /* why absent, when value is NAN */
} rbs_event;

/* Time history kept for a characteristic speed: n samples of x1 y1 x2 y2 x1' y1' x2' y2' (dimensionless,
 * velocities as d/d(Ωt)), spr samples per revolution, starting at revolution rev0 of the run. */
typedef struct rbs_history {
    double speed;
    size_t n;
    unsigned spr, rev0;
    double *data;          /* n × 8 */
} rbs_history;

/* Linearised analysis at one speed: eigenvalues λ = re ± i im [1/s] of the 12-state Jacobian at the
 * static equilibrium, sorted by damped natural frequency; log decrement δ = −2π re/|im|. */
typedef struct rbs_modes {
    double speed;
    size_t n;              /* oscillatory modes (im > 0) stored */
    double wd[6];          /* damped natural frequency [rad/s] */
    double logdec[6];      /* log decrement [-] */
    double max_re;         /* largest real part of all eigenvalues [1/s] */
    double equilibrium[4]; /* static equilibrium x1 y1 x2 y2 at this speed (dimensionless; NAN if unknown):
                            * the report marks it on the orbits */
    double unbalance_y1;   /* linear steady unbalance response of the disk, |Y1|/C (not serialised:
                              the linearised critical speed derived from it is) */
} rbs_modes;

/* One speed of a sweep: the fixed fields are those of RBS_SPEED_FIELDS (rbs/result_fields.h: speed,
 * motion, period, outcome, outcome_rev, amplitude[4], comp1x[2], comp_half[2], half_order[2],
 * clamped_share, transient_used, rhs_per_rev, start_state[12]), then the variable-length arrays. */
typedef struct rbs_speed_result {
    RBS_SPEED_FIELDS(RBS_RF_DECL_S, RBS_RF_DECL_A)
    size_t n_poincare;
    double *poincare;      /* n_poincare × 8 */
    size_t n_spectrum;     /* bins 0 .. n_spectrum-1 at order k·spectrum_order_step */
    double *spectrum_y1, *spectrum_y2;
    /* full spectra (rbs_spectrum_full) of the disk x1 + i y1 and of the journal x2 + i y2 [clearance units]:
     * n_fullspec = 2 n_spectrum − 1 bins, bin j at order (j − (n_spectrum − 1))·spectrum_order_step (negative:
     * reverse whirl); NULL / 0 when not stored (results written before issue 23, the coast-down) */
    size_t n_fullspec;
    double *fullspec_disk, *fullspec_journal;
    /* in-process only (not stored): the time history of the sweep's own run of this speed (n_hist samples,
     * RBS_NPC values each: the kept window's last history_revs revolutions), kept by the run-up when the sweep
     * keeps histories; rbs_sweep_finish moves those of characteristic speeds to methods[].hist and frees the
     * rest (NULL: none, e.g. a speed computed on another MPI rank, then re-run) */
    size_t n_hist;
    double *hist;
} rbs_speed_result;

/* ------------------------------------------------------------------------------------------------ */
/* Floquet analysis of a method's continued period-1 branch (rbs_periodic_sweep, src/core/periodic.c)   */

enum { RBS_FLOQ_NONE = 0, RBS_FLOQ_OK = 1, RBS_FLOQ_FAILED = 2 }; /* rbs_speed_result.floquet_status */
#define RBS_FLOQ_MAX_CROSSINGS 8
#define RBS_FLOQ_PN_DISTINCT 1e-6 /* a period-n orbit with floquet_pn_p1_residual above this is not period-1 */

/* One crossing of max |mu| = 1 between two grid speeds of the continued branch, located. */
typedef struct rbs_floquet_crossing {
    double speed, bracket;     /* located speed [rad/s], final bracket width [rad/s] */
    int type;                  /* RBS_BIF_* (rbs/periodic.h; names: RBS_NAMES_BIF) */
    int direction;             /* +1 the orbit loses stability with rising speed, -1 regains it */
    double mu_re, mu_im;       /* critical multiplier on the unstable side (im >= 0) */
    double ratio;              /* arg mu / 2 pi in [0, 0.5] */
} rbs_floquet_crossing;

typedef struct rbs_floquet_event {
    int computed;              /* 0: no Floquet analysis in these results (then everything else is empty) */
    rbs_event ev;              /* value: the first loss of stability [rad/s] (NAN + reason when none) */
    int type;                  /* RBS_BIF_* of that crossing */
    double bracket;            /* [rad/s] */
    double mu_re, mu_im, mu_abs; /* critical multiplier at the unstable end of the bracket */
    double ratio;              /* torus frequency ratio arg mu / 2 pi */
    double line_order, line_share; /* spectral line of the critical mode in Y1 (rbs_periodic_line_order) */
    double sweep_line_order, sweep_line_speed; /* strongest sub-synchronous Y1 line the sweep shows at the
                                                  first non-period-1 grid speed above (NAN if none) */
    int criticality;           /* RBS_CRIT_* (names: RBS_NAMES_CRIT) */
    double crit_jump, crit_slope; /* rbs_periodic_criticality */
    unsigned crit_used;        /* points used in that fit */
    double return_speed;       /* coast-down return to period-1 [rad/s] (NAN: no coast-down branch) */
    double hysteresis;         /* located speed - return speed [rad/s] (NAN when not computed) */
    char hysteresis_reason[256]; /* why hysteresis is NAN */
    /* issue 22: the one hysteresis result (results.json synchronous_stability_loss.hysteresis; the scalars
     * "hysteresis_width" here and methods.<m>.hysteresis_width are deprecated aliases of width_min) */
    int hyst_status;           /* RBS_HYST_* */
    double regain_lo, regain_hi; /* the coast-down regains period-1 between these grid speeds [rad/s] */
    unsigned hyst_excluded;    /* coast-down speeds left out: their transient never settled */
    /* issue 22: the return located between the grid bracket (rbs_sweep_finish, hysteresis status bracket or
     * none; a located return below the loss with status none turns the status to RBS_HYST_LOCATED, a hysteresis
     * narrower than the grid step):
     * coast-down runs at the bisection speeds from the settled whirl at regain_hi; period-1 regained
     * between return_lo and return_hi [rad/s] (NAN: not located); return_runs simulation runs made
     * (a bisection speed whose whirl had not settled is run on, RBS_SWEEP_RETURN_HOLD); return_stop why
     * the bisection stopped early ("" when it ran all RBS_SWEEP_RETURN_RUNS) */
    double return_lo, return_hi;
    unsigned return_runs;
    char return_stop[96];
    int return_done;           /* issue 24: the hysteresis and the located return were made in the sweep's chain as
                                  soon as the method's Floquet pass and coast-down were both done (rbs_sweep_run_items);
                                  rbs_periodic_finish and rbs_sweep_finish skip them (not in results.json) */
    double crit_alpha;         /* intercept of the criticality fit a² = alpha + beta (p - pc) [C²] */
    double fold_lo, fold_hi;   /* "soft, then folds": a small torus at fold_lo jumps to a large whirl by
                                  fold_hi (NAN: none) */
    unsigned orbits, failures; /* speeds with an orbit found / with a failed Newton solve */
    unsigned max_iterations;   /* over the speeds with an orbit */
    double max_residual;
    unsigned long nfev;        /* augmented RHS evaluations of the whole pass (solves + locate + line) */
    unsigned locate_solves;
    double cpu_seconds;        /* CPU of the pass (a timing: masked like the others) */
    unsigned long lyap_nfev;   /* of nfev, the Lyapunov tangent runs' evaluations (results.json
                                  timings.<method>.floquet.lyapunov_evaluations, for `make bench`) */
    /* tolerance convergence of the located loss (rbs_periodic_tolerance_check): re-located at the run's
     * integrator tolerance tol_a and at tol_b; tol_a = 0: not computed */
    double tol_a, speed_a, tol_b, speed_b, tol_bracket;
    unsigned long tol_nfev;
    size_t n_crossings;        /* all crossings in the sweep, ascending; the event is the first loss */
    rbs_floquet_crossing crossings[RBS_FLOQ_MAX_CROSSINGS];
    /* in-process only (not stored): the grid index right above the first loss, for rbs_periodic_hysteresis
     * (which runs once the coast-down is there); SIZE_MAX: no loss */
    size_t loss_index;
} rbs_floquet_event;

/* Periodic windows inside the whirl and the sensitivity of the events to the Poincaré tolerances
 * (rbs_analysis_annotate, src/core/analysis.c; results.json methods.<m>.periodic_windows and
 * methods.<m>.threshold_sensitivity). A window: a run of grid speeds classified period-n (n >= 2) or
 * period-1 with a quasi-periodic or chaotic grid speed right below and right above it. */
#define RBS_MAX_WINDOWS 16
typedef struct rbs_periodic_window {
    double start, stop;        /* first and last grid speed of the run [rad/s] */
    int period, period_max;    /* smallest and largest n over its speeds (1: period-1 re-entry) */
    unsigned n_speeds;         /* grid speeds in the run */
    double below, above;       /* the bounding quasi-periodic/chaotic grid speeds [rad/s] */
    double spread_below, spread_above; /* their Poincaré spread [C] */
    double return_max;         /* largest |P(k+n) - P(k)| over the run's speeds [C] */
    unsigned distinct;         /* distinct Poincaré points at start (clusters RBS_PERIOD_TOL apart) */
    double line_order, line_amp; /* dominant line of the journal's Y2 spectrum at start: order, amplitude [c] */
} rbs_periodic_window;
typedef struct rbs_threshold_case {
    double threshold;          /* both Poincaré tolerances (RBS_BIF_SPREAD, RBS_PERIOD_TOL) set to this [C] */
    double events[RBS_NEVENTS]; /* recomputed events [rad/s] (the stability threshold does not depend) */
    double coastdown_return;   /* [rad/s] (NAN without a coast-down) */
    size_t n_windows;
    rbs_periodic_window windows[RBS_MAX_WINDOWS]; /* start, stop, period, period_max, n_speeds set */
} rbs_threshold_case;

typedef struct rbs_method_result {
    int method;                 /* RBS_METHOD_* */
    /* its identity (issue 19; rbs_method_info of method, copied by rbs_results_new and the results reader):
     * name (results.json key, figure ids), title (legends, text), short_title (narrow cells), rank (report
     * order: 0 first, drawn on top, first figure style), colour (0xRRGGBB) */
    char name[24], title[32], short_title[16];
    int rank;
    unsigned colour;
    int present;                /* 0 when the method was not run */
    size_t n_speeds;
    rbs_speed_result *speeds;
    /* The coast-down branch (continuation sweeps with coast-down on): the same per-speed records, in run
     * order, i.e. descending from the top speed (coast[0].speed = speeds[n_speeds-1].speed, started from
     * the run-up's final state there), n_coast of them actually run (the chain may stop early, see
     * rbs_sweep_run); cap_coast slots allocated (n_speeds, or 0 when there is no coast-down). */
    size_t n_coast, cap_coast;
    rbs_speed_result *coast;
    rbs_event events[RBS_NEVENTS];
    /* RBS_METHOD_FIELDS (rbs/result_fields.h): linear_critical, the linearised estimate of the first
     * critical speed [rad/s] (NAN if none): peak of the linear unbalance response of the disk (Y1);
     * coastdown_return, hysteresis_width, coastdown_lowest (rbs_analysis_coastdown; NAN without a
     * coast-down) */
    RBS_METHOD_FIELDS(RBS_RF_DECL_S, RBS_RF_DECL_A)
    rbs_modes *modes;           /* n_speeds entries */
    size_t n_hist;
    rbs_history *hist;
    double wall_seconds, cpu_seconds;
    unsigned long rhs_evals;
    /* design-review verdict of this method (rbs_criteria_results, in rbs_sweep_finish): criteria.given = 0
     * when no verdict can be given (results.json "criteria": null; the reason is rbs_results.verdict_reason) */
    rbs_criteria_result criteria;
    struct rbs_floquet_event floquet; /* synchronous_stability_loss (rbs_periodic_sweep) */
    /* rbs_analysis_annotate: annotated = 0 when not computed (files written before it) */
    int annotated;
    size_t n_windows;
    rbs_periodic_window windows[RBS_MAX_WINDOWS];
    rbs_threshold_case sensitivity[2]; /* tolerances halved, doubled */
    /* the seal wear margin (doc/method.md §8.2; computed for a variant with review cases): factors of the seal
     * clearance, kinds "found", "above" (a lower bound: the factor looked at last), "as-new" or "unknown" */
    int wear_computed;
    double wear_orbit_factor, wear_orbit_mu_new, wear_linear_factor, wear_logdec_new;
    char wear_orbit_kind[8], wear_linear_kind[8], wear_reason[256];
} rbs_method_result;

/* The rows of RBS_SPEED_FIELDS / RBS_METHOD_FIELDS as data (offsets into rbs_speed_result /
 * rbs_method_result), *n (may be NULL) set to their count. */
const rbs_field *rbs_speed_fields(size_t *n);
const rbs_field *rbs_method_fields(size_t *n);

typedef struct rbs_results {
    char tool_version[32];
    char variant_name[128], variant_description[512];
    char variant_path[4096], samples_path[4096];
    char ini_sha256[65], samples_sha256[65];
    char template_name[64];
    char reference[32];         /* [report] reference: a published table the report sets beside the events
                                   ("paper-table-2"; "" for none) */
    /* [report] revision, prepared, checked: the administration fields of a signed report (title and verdict
       pages; "" when not given; results.json report.revision/prepared/checked only when given) */
    char revision[64], prepared[128], checked[128];
    int samples_stand_in;
    char samples_note[512];
    double report_speeds[RBS_MAX_REPORT_SPEEDS];
    size_t n_report_speeds;
    /* parameters (SI) for the report's tables, as name/value/unit triples */
    size_t n_params;
    struct { char section[24], key[32], unit[16]; double value; char text[64]; } params[64];
    /* samples table and RBF quality */
    size_t n_samples;
    double *samples;            /* n_samples × 5: eps rpm v_z z tau */
    char kernel[16];
    double loo_rms[3], loo_max[3];
    double seal_shaft_ratio;    /* K0 at mid-sweep (traditional, ε = 0) / (k1 + k2) */
    int e_formula_paper;
    /* notes on the seal model's inputs ('\n'-separated sentences; "" when none): a clearance changed while
     * v_z stays a constant, the short-seal solution beyond L/D 0.5 (rbs_variant_describe); shown as warnings */
    char seal_notes[1024];
    /* the bearing model's own description (its type record's describe) when the variant chooses another than
     * the default (capone); "" otherwise (results of the default stay as they were) */
    char bearing_description[512];
    /* SHA-256 (hex) of the file the bearing model read (the coefficient table of model = table); "" when it
     * reads none. In the run's cache key, so an edited table is swept again. */
    char bearing_data_sha256[65];
    /* the design unbalance (doc/method.md §3.7): unbalance_rule "e1" (given as [rotor] e1), "api" (K x the
     * API level, K in unbalance_rule_value) or "iso" (grade G [mm/s] in unbalance_rule_value); unbalance_gmm
     * M1 e1 [g mm] at the disk; unbalance_api_level 6350 W/N [g mm] at the maximum continuous speed (NaN
     * without an operating range) */
    char case_name[64];         /* the review case these results are of ("" for the variant as written) */
    char unbalance_rule[8];
    double unbalance_rule_value, unbalance_gmm, unbalance_api_level;
    /* sweep settings */
    double start, stop, step, tolerance;
    unsigned revolutions, transient;
    char mode[16];
    unsigned spectrum_spr;
    double spectrum_order_step; /* order spacing of spectrum bins (1 / kept revolutions) */
    int early_exit;
    int coastdown;              /* 1: the continuation sweep also ran coast-downs (methods[].coast) */
    /* the Lyapunov tangent runs' integrator tolerance as run (rbs_sweep_opts.lyap_tolerance resolved: the
     * default is RBS_LYAP_TOLERANCE) and the stiff stretches' method (RBS_STIFF_RODAS or RBS_STIFF_RADAU of
     * rbs/integrator.h), both set by the sweep; NAN and -1 (rbs_results_new, files written before they were
     * recorded): not recorded */
    double lyap_tolerance;
    int stiff_method;
    unsigned threads, ranks;
    double wall_seconds;
    /* MPI timings (masked in comparisons): per rank, the seconds spent computing work items (wall, and
     * the CPU of its threads), n_rank_busy entries (0 when not recorded); rank 0's rbs_sweep_finish
     * seconds. rank_busy and rank_cpu are malloc'ed and freed by rbs_results_free. */
    size_t n_rank_busy;
    double *rank_busy, *rank_cpu;
    double finish_seconds;
    /* the sweep's coefficient-table cache (rbs/coeff_source.h; results.json timings.table_cache, for
     * `make bench`): tables stored and lookups that found one; both 0 when the sweep had no cache */
    unsigned long cache_tables, cache_hits;
    /* the methods, a list of n_methods (1 .. RBS_MAX_METHODS) in the vocabulary's order (traditional, vp):
     * results made by a sweep (rbs_results_new) list every method (methods[k].method == k; present = 0 for
     * one that was not run); results read from results.json list the methods the file holds. Find one by id
     * with rbs_results_method, walk them in report order with rbs_results_ranked, the pairs the report
     * compares with rbs_results_pair. */
    size_t n_methods;
    rbs_method_result methods[RBS_MAX_METHODS];
    /* design-review inputs ([operating] in rad/s, given = 0 without it; [criteria]) copied from the variant
     * by rbs_variant_describe, and why no verdict could be given ("" when one was) */
    rbs_operating_range operating;
    rbs_criteria_settings criteria;
    char verdict_reason[256];
} rbs_results;

/* Allocate an empty results object (zeroed, events NAN; every method listed, none present). */
int rbs_results_new(rbs_results **out, rbs_error *err);
void rbs_results_free(rbs_results *r);

/* The list of methods (issue 19). Set the list to the methods ids[0..n-1] (each RBS_METHOD_*, no repeats, in
 * any order; listed in the vocabulary's order), each emptied (events NAN, identity from rbs_method_info,
 * present 0); frees the per-speed data of the methods listed before. RBS_EINVAL for a bad id, n = 0 or
 * n > RBS_MAX_METHODS. */
int rbs_results_set_methods(rbs_results *r, const int *ids, size_t n, rbs_error *err);
/* The method with id method (RBS_METHOD_*) when it is listed and present, NULL otherwise. */
const rbs_method_result *rbs_results_method(const rbs_results *r, int method);
/* The present methods in report order (rank ascending: VP first), at most cap of them into out; returns how
 * many. Figures draw them in the reverse order, so that rank 0 is on top. */
size_t rbs_results_ranked(const rbs_results *r, const rbs_method_result **out, size_t cap);
/* Pair k of the methods the report compares (rbs_method_pair_ids: today VP against traditional): ids[0] the
 * subject, ids[1] the reference, m[i] its results or NULL when not present. Returns 0 when k is out of range
 * or neither method of the pair is present. */
typedef struct rbs_method_pair {
    int ids[2];
    const rbs_method_result *m[2];
} rbs_method_pair;
int rbs_results_pair(const rbs_results *r, size_t k, rbs_method_pair *out);

/* Allocate per-speed storage of one method (frees earlier storage, the coast-down branch included):
 * speeds and modes, n_speeds each, zeroed with speed, max_re and equilibrium set to NAN; every real
 * field of RBS_METHOD_FIELDS set to NAN; sets present = 1. */
int rbs_results_alloc_method(rbs_results *r, int method, size_t n_speeds, rbs_error *err);

/* Allocate n zeroed coast-down slots of one method (frees earlier ones; n_coast = 0, cap_coast = n, speeds
 * NAN). n = 0 releases the branch. */
int rbs_results_alloc_coast(rbs_results *r, int method, size_t n, rbs_error *err);

/* Allocate n_hist zeroed histories of one method (frees earlier ones). Each hist[i].data must then be
 * malloc'ed (n × 8 doubles); rbs_results_free frees it. */
int rbs_results_alloc_hist(rbs_results *r, int method, size_t n_hist, rbs_error *err);

/* Copy the record src of one method (of other results: its speeds, coast-down, modes and histories with
 * every array they own, its events, Floquet, criteria and derived fields) into the method `method` of r,
 * releasing that method's old records; the identity of r's method (method, name, title, short_title,
 * rank, colour) stays r's. A review case's sweep reused from another case's (doc/method.md §8.1).
 * RBS_OK; RBS_EINVAL when r does not list method; RBS_ENOMEM (r's method is then not present). */
int rbs_results_copy_method(rbs_results *r, int method, const rbs_method_result *src, rbs_error *err);

/* Ownership: every pointer inside rbs_results (samples, speeds[i].poincare / spectrum_y1 / spectrum_y2,
 * coast and its slots' arrays, modes, hist, hist[i].data, rank_busy, rank_cpu) is malloc'ed and freed by rbs_results_free. */

/* Names of motions, outcomes, events, modes, methods, bifurcation types, criticality and hysteresis
 * status (rbs_motion_name, rbs_names_name, ...): rbs/vocab.h (src/core/vocab.c). */

/* Floquet fields of a speed to "not computed" (NAN, status RBS_FLOQ_NONE); a Floquet event to empty
 * (computed 0, every number NAN). rbs_results_alloc_method and rbs_results_new call them. */
void rbs_results_floquet_clear(rbs_speed_result *s);
void rbs_floquet_event_clear(rbs_floquet_event *f);

#endif
