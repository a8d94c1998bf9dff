/* rbs/variant.h — the pump-variant INI file (doc/method.md §8): parsed with inih, every key validated against its
 * documented unit and range; errors name file:line, the key and the allowed range. */
#ifndef RBS_VARIANT_H
#define RBS_VARIANT_H

#include <stddef.h>
#include "rbs/criteria.h"
#include "rbs/error.h"
#include "rbs/model.h"
#include "rbs/results.h"
#include "rbs/sweep.h"
#include "rbs/unbalance.h"

#define RBS_PATH_LEN 4096

/* Review cases (doc/method.md §8.1): a case is a named set of overrides of the variant's own keys, from a
 * [case NAME] section or from the standard matrix of [report] cases = api610. */
#define RBS_MAX_CASES 24
#define RBS_MAX_CASE_OVERRIDES 16
typedef struct rbs_case_override {
    char key[64];     /* "section.key" */
    char value[128];  /* as written: a value of the key, or "<factor>x" (the variant's value scaled) */
    long line;        /* line in the INI file (of report.cases for a standard case) */
} rbs_case_override;
typedef struct rbs_variant_case {
    char name[64];
    long line;                    /* line of its [case NAME] header (of report.cases for a standard case) */
    int standard;                 /* 1: made by [report] cases = api610 */
    int sens_input;               /* a sensitivity case: RBS_SENS_* + 1 (0: not one), made by [report] sensitivity */
    int sens_sign;                /* -1: the input lowered by sensitivity_step, +1: raised */
    size_t n;
    rbs_case_override over[RBS_MAX_CASE_OVERRIDES];
    char note[256];               /* what the case stands for, or why a standard case is missing/limited */
} rbs_variant_case;
enum { RBS_CASES_NONE = 0, RBS_CASES_API610 = 1 };
/* The uncertain inputs of [report] sensitivity (doc/method.md §8.3), each varied by ± sensitivity_step. */
enum { RBS_SENS_TAU0 = 0, RBS_SENS_DP = 1, RBS_SENS_VISCOSITY = 2, RBS_SENS_UNBALANCE = 3, RBS_SENS_CLEARANCE = 4,
       RBS_NSENS = 5 };
const char *rbs_variant_sens_name(int input);  /* "tau0", "pressure_drop", "viscosity", "unbalance", ... */

typedef struct rbs_variant {
    char name[128];
    char description[512];
    char path[RBS_PATH_LEN];          /* the INI file as given */
    char samples_path[RBS_PATH_LEN];  /* resolved relative to the INI's folder */
    rbs_model model;                  /* surfaces fitted by rbs_variant_load */
    rbs_samples samples;
    rbs_sweep_settings sweep;
    char template_name[64];
    char reference[32];               /* [report] reference ("" none, "paper-table-2") */
    char revision[64], prepared[128], checked[128]; /* [report] revision, prepared, checked ("" not given) */
    size_t n_report_speeds;
    double report_speeds[RBS_MAX_REPORT_SPEEDS];
    rbs_operating_range operating;    /* [operating] in rad/s; given = 0 when the file has none */
    rbs_criteria_settings criteria;   /* [criteria], defaults of rbs_criteria_default */
    int bulk_keys_given;              /* 1 when the file gives seal.coefficients, inlet_loss or inlet_swirl */
    rbs_unbalance_rule unbalance;     /* [rotor] unbalance (kind RBS_UNBALANCE_E1 when e1 is used as given);
                                         model.rotor.e1 holds the eccentricity it gives */
    int cases_rule;                   /* [report] cases: RBS_CASES_NONE or RBS_CASES_API610 */
    unsigned sens_mask;               /* [report] sensitivity: bit RBS_SENS_* set for each input varied */
    double sens_step;                 /* [report] sensitivity_step: the relative change (default 0.15) */
    double bearing_clearance_min, bearing_clearance_max;  /* [bearing] clearance_min/max [m], NaN: ±20 % */
    double viscosity_hot, viscosity_cold;                 /* [bearing] viscosity_hot/cold [Pa s], NaN: none */
    size_t n_cases;                   /* the review cases (none: the variant is one case, as-new) */
    rbs_variant_case cases[RBS_MAX_CASES];
    char case_name[64];               /* the case applied to this variant ("" for the variant as written) */
    long bearing_table_line;          /* line of the bearing model's table-file key (bearing.file; 0: none) */
} rbs_variant;

/* Longest INI line accepted [characters, line end excluded]. */
#define RBS_VARIANT_MAX_LINE 4096

/* Shortest kept window (revolutions − transient) that the analysis can use: (1) the spectrum over N kept
 * revolutions has bins 1/N apart in order; a Hann-windowed line is 2 bins wide, so telling a 0.4× line from
 * 0.5× (the oil-whirl band starts at 0.40×) needs 0.1 N >= 2, N >= 20; (2) the motion classifier looks for
 * period-n up to n = 8 (RBS_PERIOD_MAX), which needs 2n = 16 Poincaré points, one per kept revolution. */
#define RBS_MIN_KEPT_REVOLUTIONS 20

/* The kept-window rule above for settings given elsewhere (command line): RBS_EINVAL with a message naming
 * both numbers, the minimum and why. what names the source (e.g. "--revolutions/--transient"). */
int rbs_variant_check_window(unsigned revolutions, unsigned transient, const char *what, rbs_error *err);

/* Most speeds in one sweep ((stop - start) / step, counted in double so no step can overflow it). */
#define RBS_VARIANT_MAX_SPEEDS 100000

/* The speed rules of a sweep, the same for the INI's [sweep] and the command line's --start/--stop/--step:
 * 0 < start <= stop <= 1e5, 0 < step <= 1e5 rad/s and at most RBS_VARIANT_MAX_SPEEDS speeds. RBS_EINVAL
 * with a message naming the value ("<prefix>step = ..."; prefix "sweep." or "--"). */
int rbs_variant_check_speeds(const rbs_sweep_settings *s, const char *prefix, rbs_error *err);

/* Speed [rad/s] of "<number> [rad/s|rpm]" (bare number: rad/s). Returns RBS_OK, RBS_EPARSE when there is no
 * number, RBS_EINVAL for a number with an unknown unit. For command-line options that take a speed. */
int rbs_variant_parse_speed(const char *text, double *omega);

/* Load, validate and prepare (read samples, fit VP surfaces). On failure v holds nothing to release. */
int rbs_variant_load(rbs_variant *v, const char *path, rbs_error *err);
/* The same with the surfaces' leave-one-out pass chosen (loo: RBS_LOO_* of rbs/model.h; rbs_variant_load
 * is RBS_LOO_VALUES) and a stop flag for it (cancel, may be NULL: RBS_EINTR when *cancel is set). */
int rbs_variant_load_ex(rbs_variant *v, const char *path, int loo, volatile const int *cancel, rbs_error *err);
/* Both: the case case_name applied (NULL or "": none) and the leave-one-out pass chosen. */
int rbs_variant_load_case_ex(rbs_variant *v, const char *path, const char *case_name, int loo,
                             volatile const int *cancel, rbs_error *err);

/* Parse only (no samples read): for fuzzing and tests. buf need not be NUL-terminated. Every case the file
 * lists is checked too (each override like the key itself, then the cross-key rules with the case applied). */
int rbs_variant_parse(rbs_variant *v, const char *buf, size_t len, const char *name, rbs_error *err);

/* Parse with the overrides of case case_name applied (NULL or "": as rbs_variant_parse). An unknown case
 * is RBS_EINVAL naming the cases the file has. v->case_name is set. */
int rbs_variant_parse_case(rbs_variant *v, const char *buf, size_t len, const char *name, const char *case_name,
                           rbs_error *err);

/* rbs_variant_load with the overrides of case case_name applied (NULL or "": rbs_variant_load). */
int rbs_variant_load_case(rbs_variant *v, const char *path, const char *case_name, rbs_error *err);

/* Index of case name in v (-1 when v has none of that name). */
int rbs_variant_case_index(const rbs_variant *v, const char *name);

void rbs_variant_release(rbs_variant *v);

/* Record the variant in results: name, description, paths, SHA-256 of the INI and samples files, every
 * parameter with its unit, the samples table, the RBF kernel and LOO errors, the seal-to-shaft stiffness
 * ratio (traditional K0 at ε = 0, mid-sweep speed, over k1 + k2), the report template and speeds. */
int rbs_variant_describe(const rbs_variant *v, rbs_results *r, rbs_error *err);

/* Print the key reference (section, key, unit, default, range, meaning) as Markdown rows to a buffer;
 * used for --help-format and the README. Returns the number of bytes needed. */
size_t rbs_variant_key_reference(char *buf, size_t len);

#endif
