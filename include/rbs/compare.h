/* rbs/compare.h — results now vs a baseline (src/io/compare.c): every event of every method with its
 * change, regressions flagged, changed input hashes and settings. Used by `rbsreport compare`,
 * `rbsreport run --baseline DIR` and the nightly report.
 *
 * Rules:
 *   - an event present in both whose value moved by more than max_shift rad/s is a regression;
 *   - an event that appears or disappears is a regression (it counts as a change beyond max_shift);
 *   - a method present in the baseline but missing from the current results is a regression (each of its
 *     events is flagged RBS_CMP_METHOD_GONE); a method only in the current results is shown, not flagged;
 *   - the located loss of synchronous stability (Floquet, rbs_method_result.floquet) is one more row per
 *     method (event RBS_EV_SYNC_LOSS), same shift rule; a baseline without Floquet analysis is "no baseline";
 *   - a change of motion type (RBS_MOTION_*) at a speed present in both results of a method is a regression
 *     (one rbs_compare_motion entry per speed);
 *   - a periodic window inside the whirl that appears, disappears or whose bounds move by more than
 *     max_shift is a regression (window_note; also when the speed grids differ and motions are not compared);
 *   - issue 23: the hysteresis window [coastdown_return_speed, bifurcation_speed] that appears, disappears or
 *     whose bounds move by more than max_shift, and an unstable range that now reaches into the operating
 *     range [min, trip], are window regressions (window_note); the input keys that differ are named
 *     (keys_note), shown, not regressions by themselves;
 *   - changed input hashes (variant.ini_sha256, samples_sha256), tool version and sweep settings are shown,
 *     they are not regressions by themselves.
 * Identical inputs always compare clean. */
#ifndef RBS_COMPARE_H
#define RBS_COMPARE_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/results.h"

#define RBS_COMPARE_DEFAULT_SHIFT 10.0 /* rad/s */

enum {
    RBS_CMP_SAME = 0,        /* present in both, |change| <= max_shift (may be 0) */
    RBS_CMP_SHIFTED = 1,     /* present in both, |change| > max_shift: regression */
    RBS_CMP_APPEARED = 2,    /* absent in the baseline, present now: regression */
    RBS_CMP_DISAPPEARED = 3, /* present in the baseline, absent now: regression */
    RBS_CMP_ABSENT = 4,      /* absent in both */
    RBS_CMP_METHOD_GONE = 5, /* the method is in the baseline but was not run now: regression */
    RBS_CMP_METHOD_NEW = 6   /* the method was run now but is not in the baseline: no reference */
};

typedef struct rbs_compare_event {
    int method;         /* RBS_METHOD_* */
    int event;          /* RBS_EV_* */
    double current;     /* [rad/s], NAN when absent (or the method was not run) */
    double baseline;    /* [rad/s], NAN when absent */
    double change;      /* current - baseline, NAN unless both present */
    int status;         /* RBS_CMP_* */
    int regression;     /* 1 for SHIFTED, APPEARED, DISAPPEARED, METHOD_GONE */
} rbs_compare_event;

/* A speed of one method where the motion type differs (always a regression). */
typedef struct rbs_compare_motion {
    int method;
    double speed;       /* [rad/s] */
    int current, baseline; /* RBS_MOTION_* */
} rbs_compare_motion;

typedef struct rbs_compare {
    double max_shift;                     /* [rad/s] */
    /* rows in canonical order: methods vp, traditional; events as RBS_EV_* (rbs_event_key) */
    size_t n_rows;
    rbs_compare_event rows[RBS_NMETHODS * (RBS_NEVENTS + 1)]; /* + RBS_EV_SYNC_LOSS (Floquet) per method */
    size_t n_motion;
    rbs_compare_motion *motion;           /* malloc'ed, ascending method then speed */
    size_t n_common_speeds[RBS_NMETHODS]; /* speeds present in both (motion compared there) */
    int in_current[RBS_NMETHODS], in_baseline[RBS_NMETHODS];
    size_t n_regressions;                 /* flagged rows + motion changes */
    /* what else differs (shown, not a regression) */
    char cur_variant[128], base_variant[128];
    char cur_version[32], base_version[32];
    char cur_ini_sha256[65], base_ini_sha256[65], cur_samples_sha256[65], base_samples_sha256[65];
    int ini_changed, samples_changed, version_changed, variant_changed;
    int settings_changed;                 /* sweep start/stop/step/revolutions/transient/tolerance/mode */
    char settings_note[512];              /* "step 10 -> 20; revolutions 450 -> 200" when settings_changed */
    /* design-review verdict (methods.<m>.criteria): a verdict that turns from pass to fail, a criterion that
     * passed and now fails (its margin fell below its requirement) or a verdict that is no longer given is a
     * regression; one note each (counted in n_regressions) */
    size_t n_verdict;
    char verdict_note[RBS_NMETHODS * 8][200];
    /* periodic windows inside the whirl (methods.<m>.periodic_windows, both results annotated): a window
     * that disappeared (no window of the same smallest period overlapping it now), appeared, or whose start
     * or stop moved by more than max_shift is a regression; one note each (counted in n_regressions) */
    size_t n_window;
    char window_note[RBS_NMETHODS * 8][200];
    int window_kind[RBS_NMETHODS * 8]; /* RBS_CMP_WINDOW_* of each window_note (issue 23) */
    /* issue 23: the other windows, each a regression counted in n_window (one window_note each): the
     * hysteresis window [coastdown_return_speed, bifurcation_speed] of a method that appeared, disappeared or
     * whose bounds moved by more than max_shift; the unstable range (from the lowest of stability threshold,
     * bifurcation point and coast-down return) that now reaches into the operating range [min, trip] and did
     * not in the baseline. */
    /* issue 23: the input keys that differ (variant.parameters by section and key, operating range, the
     * [criteria] settings, the [report] keys results.json records: template, reference, revision, prepared,
     * checked, speeds), named with both values: "[rotor] k1 450000 -> 460000 N/m; ..." ("" when none), and
     * the samples table: its differing rows and columns ("samples table: row 3 (eps 0.3, 900 rpm): tau
     * 0.4061 -> 0.4123"; the first 4 rows, then a count) when both results carry the rows, else that only
     * its SHA-256 differs; n_keys of them */
    size_t n_keys;
    char keys_note[2048];
} rbs_compare;

/* Compare cur against base. max_shift must be finite and >= 0. On success c owns its memory (release
 * with rbs_compare_release); on failure c holds nothing to release. */
int rbs_compare_results(const rbs_results *cur, const rbs_results *base, double max_shift, rbs_compare *c,
                        rbs_error *err);

/* Read both results.json files (rbs_results_read) and compare them. Errors name the file. */
int rbs_compare_files(const char *cur_path, const char *base_path, double max_shift, rbs_compare *c,
                      rbs_error *err);

void rbs_compare_release(rbs_compare *c);

/* The comparison as plain text (what `rbsreport compare` prints): a header with the inputs and any changed
 * hash or setting, then a table of regressions first (events, then motion changes), then every other
 * event. *out is malloc'ed and NUL-terminated (caller frees). */
int rbs_compare_format(const rbs_compare *c, const char *cur_name, const char *base_name, char **out,
                       rbs_error *err);

/* The words of a row's status, the same in `compare`, `run --baseline` and the reports: "moved more than
 * 10 rad/s", "within max shift", "same", "appeared (none in the baseline)", "disappeared (none now)",
 * "method not run now", "no baseline for this method", "none in both". Writes buf (n bytes), returns it. */
const char *rbs_compare_row_words(const rbs_compare *c, const rbs_compare_event *r, char *buf, size_t n);
/* The words of a motion-type change: "motion type changed". */
const char *rbs_compare_motion_words(void);

/* Every regression of c, one line each (what `run --baseline` prints):
 *   LABEL: METHOD EVENT [rad/s]: OLD -> NEW (CHANGE): WORDS     (OLD, NEW: a value, "none" or "-")
 *   LABEL: METHOD motion at SPEED rad/s: OLD_TYPE -> NEW_TYPE: motion type changed
 * LABEL defaults to the current variant's name. *out is malloc'ed ("" when clean; caller frees). */
int rbs_compare_regressions_text(const rbs_compare *c, const char *label, char **out, rbs_error *err);

/* issue 23: the kind of a window regression (rbs_compare.window_kind) and the heading its notes stand under:
 * "Periodic window changes", "Hysteresis window changes", "Unstable range reaching into the operating
 * range" ("Window changes" for any other value). */
enum { RBS_CMP_WINDOW_PERIODIC = 0, RBS_CMP_WINDOW_HYSTERESIS = 1, RBS_CMP_WINDOW_UNSTABLE = 2, RBS_CMP_NWINDOW_KINDS = 3 };
const char *rbs_compare_window_heading(int kind);

/* Short name of an RBS_CMP_* status: "same", "shifted", "appeared", "disappeared", "absent",
 * "method not run", "no baseline". */
const char *rbs_compare_status_name(int status);

#endif
