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

enum { RBS_MOTION_PERIOD1 = 0, RBS_MOTION_PERIODN = 1, RBS_MOTION_QUASI = 2, RBS_MOTION_CHAOTIC = 3,
       RBS_MOTION_CONTACT = 4, RBS_MOTION_DIVERGED = 5 };

/* Sweep modes: run-up from the previous speed, each speed from its own equilibrium, top speed down. */
enum { RBS_MODE_CONTINUATION = 0, RBS_MODE_INDEPENDENT = 1, RBS_MODE_COASTDOWN = 2 };

#define RBS_MAX_REPORT_SPEEDS 32

/* One detected event; value is NAN when it does not occur in the range (reason says why). */
typedef struct rbs_event {
    double value;          /* [rad/s] */
    char rule[256];        /* the rule that produced it (printed in the report) */
    char evidence[512];    /* the numbers compared */
    char reason[256];      /* why absent, when value is NAN */
} rbs_event;

enum { RBS_EV_CRITICAL = 0, RBS_EV_BIFURCATION = 1, RBS_EV_OIL_WHIRL = 2, RBS_EV_STABILITY = 3, RBS_NEVENTS = 4 };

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
} rbs_speed_result;

typedef struct rbs_method_result {
    int method;                 /* RBS_METHOD_* */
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
    /* sweep settings */
    double start, stop, step, tolerance;
    unsigned revolutions, transient;
    char mode[16];
    unsigned spectrum_spr;
    double spectrum_order_step; /* order spacing of spectrum bins (1 / kept revolutions) */
    int early_exit;
    int coastdown;              /* 1: the continuation sweep also ran coast-downs (methods[].coast) */
    unsigned threads, ranks;
    double wall_seconds;
    /* MPI timings (masked in comparisons): per rank, the seconds spent computing work items (wall, and
     * the CPU of its threads), n_rank_busy entries (0 when not recorded); rank 0's rbs_sweep_finish
     * seconds. rank_busy and rank_cpu are malloc'ed and freed by rbs_results_free. */
    size_t n_rank_busy;
    double *rank_busy, *rank_cpu;
    double finish_seconds;
    rbs_method_result methods[2]; /* index RBS_METHOD_TRAD, RBS_METHOD_VP */
    /* design-review inputs ([operating] in rad/s, given = 0 without it; [criteria]) copied from the variant
     * by rbs_variant_describe, and why no verdict could be given ("" when one was) */
    rbs_operating_range operating;
    rbs_criteria_settings criteria;
    char verdict_reason[256];
} rbs_results;

/* Allocate an empty results object (zeroed, events NAN). */
int rbs_results_new(rbs_results **out, rbs_error *err);
void rbs_results_free(rbs_results *r);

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

/* Ownership: every pointer inside rbs_results (samples, speeds[i].poincare / spectrum_y1 / spectrum_y2,
 * coast and its slots' arrays, modes, hist, hist[i].data, rank_busy, rank_cpu) is malloc'ed and freed by rbs_results_free. */

/* Names (the spelling used in results.json, the CSV files and on the command line). The *_name
 * functions return "unknown" for an out-of-range value; the *_parse functions -1 for an unknown name. */
const char *rbs_motion_name(int motion);   /* "period-1", "period-n", "quasi-periodic", "chaotic", "contact", "diverged" */
int rbs_motion_parse(const char *s);
const char *rbs_event_key(int ev);         /* "critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold" */
const char *rbs_outcome_name(int outcome); /* "ok", "contact", "diverged" (RBS_OUTCOME_* of sim.h) */
int rbs_outcome_parse(const char *s);
const char *rbs_mode_name(int mode);       /* "continuation", "independent", "coastdown" */
int rbs_mode_parse(const char *s);
/* rbs_method_name / rbs_method_parse ("traditional", "vp") are declared in rbs/model.h. */

/* The same tables by kind, for generic code (the results reader, the CSV writer, messages). */
enum { RBS_NAMES_MOTION, RBS_NAMES_OUTCOME, RBS_NAMES_EVENT, RBS_NAMES_MODE, RBS_NAMES_METHOD };
const char *rbs_names_name(int kind, int value);      /* "unknown" when out of range */
int rbs_names_parse(int kind, const char *s);          /* -1 when unknown */
/* Write the allowed names as "a, b, c" to buf (truncated to len); returns buf. */
char *rbs_names_join(int kind, char *buf, size_t len);

#endif
