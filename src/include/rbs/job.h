/* rbs/job.h — the sweep job shared by the `sweep` and `run` commands (src/cli/job.c): load a variant,
 * apply command-line overrides, check the size of the sweep, run both sweeps with a progress bar, write
 * the results set (DIR/results.json, the per-method CSV files, DIR/cache-key.txt) as a whole (rbs/file.h
 * rbs_file_set_*), print the event table. */
#ifndef RBS_JOB_H
#define RBS_JOB_H

#include <signal.h>
#include <stdio.h>
#include "rbs/error.h"
#include "rbs/file.h"
#include "rbs/results.h"
#include "rbs/sweep.h"
#include "rbs/variant.h"

typedef struct rbs_job_args {
    const char *outdir;         /* NULL: out/<variant-name>/ (for run: <root>/<name>/) */
    const char *outroot;        /* root for the default folder ("out") */
    int method;                 /* -1 both, else RBS_METHOD_* */
    int mode;                   /* -1 variant's */
    double start, stop, step, tolerance; /* NAN = variant's */
    int revolutions, transient; /* -1 = variant's */
    unsigned threads;
    int quiet, fast, early_exit;
    int no_coastdown;           /* --no-coastdown: a continuation sweep without its coast-downs */
    double lyap_tolerance;      /* --lyapunov-tolerance: the Lyapunov tangent runs' tolerance (0: the default,
                                   RBS_LYAP_TOLERANCE; issue 24; always in the cache key) */
    int stiff_method;           /* --stiff-method: RBS_STIFF_RODAS (default) or RBS_STIFF_RADAU (issue 24, opt-in;
                                   part of the cache key when not the default) */
    int use_cache;              /* run: reuse DIR/results.json when its inputs and settings match */
    int force;                  /* with use_cache: sweep anyway */
    volatile sig_atomic_t *cancel;
    rbs_file_set *set;          /* non-NULL: write the set into this folder being built (the caller commits
                                   it); NULL: rbs_job_sweep builds and swaps DIR itself */
    const char *case_name;      /* NULL: the variant as written; else the review case of that name applied
                                   (rbs_variant_load_case; part of the cache key) */
    char *defer_key;            /* with set: non-NULL = a swept set is not written; its cache key is copied
                                   here (RBS_JOB_KEY_MAX bytes) for rbs_job_write_set, which the caller runs
                                   beside the report (issue 24); NULL: written before rbs_job_sweep returns */
    /* a review case's sweeps taken from another case of the same variant and run (issue 24, doc/method.md
     * §8.1): reuse[m] non-NULL = method m's record of those results (borrowed; the caller checked that their
     * rbs_job_method_key equals this case's for m and that they are conclusive) is copied instead of sweeping
     * m; the other methods are swept as ever. Not under MPI. *reused (may be NULL) receives the mask of the
     * methods copied (bit m), 0 when the combined results would not be conclusive and every method was swept */
    const rbs_method_result *reuse[RBS_NMETHODS];
    unsigned *reused;
} rbs_job_args;

/* The key of what method m's sweep of a review case reads beyond the variant as written (issue 24): "method
 * <name>" and the case's overrides sorted by key, "key = value" one a line, without the keys of another
 * method's coefficient source (its section, rbs_coeff_source_type.section: [traditional] for vp, [vp] for
 * traditional), which no part of m's sweep reads. c NULL or without overrides: the variant as written. Two
 * cases of one variant file run with the same options whose keys for m are equal have the same inputs for m's
 * sweep, hence the same sweep bit for bit. Returns 1, or 0 when buf (len bytes) is too short for the key (it
 * then matches no other). */
int rbs_job_method_key(const rbs_variant_case *c, int m, char *buf, size_t len);

/* One method of the variant in ini (the review case a->case_name applied, the options of a) swept alone into
 * *out (caller frees; only method m present): nothing is written, no cache is read. For rbs_job_assemble: a
 * case's methods swept as separate jobs side by side (issue 24). */
int rbs_job_sweep_method(const char *ini, const rbs_job_args *a, int m, rbs_results **out, rbs_error *err);

/* The results of the case a->case_name from its methods swept apart: parts[m] (results of rbs_job_sweep_method
 * for m, taken over: freed here) and a->reuse[m] (copied) for every method of the sweep; the first part is the
 * base, the others' records are copied into it. A method's record depends on the others only through the rule
 * that an inconclusive sweep states no events (rbs/warnings.h): every part conclusive, the whole is; every part
 * inconclusive (none copied), the rule's text is written over all of them (rbs_warnings_inconclusive_apply, as
 * the whole sweep does); otherwise the case is swept whole (rbs_job_sweep without reuse). The set is written into a->set with the case's cache
 * key, as rbs_job_sweep writes it; *out the results (caller frees). */
int rbs_job_assemble(const char *ini, const rbs_job_args *a, rbs_results *parts[RBS_NMETHODS], rbs_results **out,
                     rbs_error *err);
#define RBS_JOB_METHOD_KEY_MAX 4096

#define RBS_JOB_KEY_MAX 1024

/* Write results.json (+ results.bin), the CSVs and cache-key.txt of r with key into the folder being built
 * (what rbs_job_sweep writes when defer_key is NULL). Failures are RBS_EWRITE unless out of memory. Reads r
 * only, so it may run on another thread while r is rendered. */
int rbs_job_write_set(const rbs_file_set *set, const rbs_results *r, const char *key, rbs_error *err);

/* Work limit of one variant's sweeps (speeds x methods x revolutions): about 3.3 h on one core at the
 * ~17 000 revolutions per second of the default job. */
#define RBS_JOB_MAX_REVOLUTIONS 2e8

/* What a variant's job will do, known before any work. */
typedef struct rbs_job_plan {
    char name[128];            /* [variant] name */
    char template_name[64];    /* [report] template */
    char outdir[4096];         /* its results folder */
    char samples_path[4096];   /* its samples table (an input no output may be) */
    rbs_sweep_settings s;      /* after the overrides */
    size_t n_speeds;
    int n_methods;
    double revolutions_total;  /* speeds x methods x revolutions */
    double bytes, max_bytes;   /* estimated peak memory of the results and the limit (half the RAM) [bytes] */
} rbs_job_plan;

/* Every check that can be made before sweeping: the variant, the overrides, the output path (empty or "-"
 * refused) and the sweep's work and memory (RBS_EINVAL above the limits, naming the estimate and the keys
 * to change). */
int rbs_job_check(const char *ini, const rbs_job_args *a, rbs_job_plan *p, rbs_error *err);

/* The file names that make a results set (for rbs_file_set_commit); returns their number. */
size_t rbs_job_set_names(const char *const **names);

void rbs_job_args_default(rbs_job_args *a);

/* Install SIGINT/SIGTERM/SIGHUP/SIGQUIT handlers that set *flag to the signal (for prompt, clean
 * interruption: exit 128 + signal, no temporary file or folder, no lock file left). */
void rbs_job_install_signals(volatile sig_atomic_t *flag);

/* Sweep one variant; on success *out holds the results (caller frees) and outdir the folder used.
 * With a->use_cache (and not a->force), an existing DIR/results.json whose DIR/cache-key.txt equals the
 * current key (tool version, SHA-256 of the INI and samples files, sweep settings, methods, fast path,
 * early exit) is read instead of sweeping and nothing is written; *cached (may be NULL) says which
 * happened. Write failures are RBS_EWRITE. The caller holds the lock of DIR (rbs_file_lock). */
int rbs_job_sweep(const char *ini, const rbs_job_args *a, rbs_results **out, char *outdir, size_t outdir_len,
                  int *cached, rbs_error *err);

/* Name the variant in ini would get (its [variant] name, or the file name) without sweeping: for rows of
 * variants that fail. Falls back to the file name. */
void rbs_job_variant_name(const char *ini, char *name, size_t len);

/* The review cases of the variant in ini (rbs/variant.h): copies up to max of them into cases, returns how
 * many the file has (0 when it has none or cannot be read: the sweep then reports the error). */
size_t rbs_job_variant_cases(const char *ini, rbs_variant_case *cases, size_t max);

/* Print the events table of results to f, then the design verdict of each method that was run, one line
 * each: "<variant>: verdict <method>: PASS|FAIL (failed: criteria); tightest: ..." or "none (why)". */
void rbs_job_print_events(const rbs_results *r, FILE *f);

/* The verdict of method m as one line (n bytes; "" when the method was not run): PASS or FAIL with the
 * failed criteria (rbs_criteria_name) and the tightest one (rbs_report_text_tightest), or "none (reason)"
 * when conclusive is 0 or the method has no verdict. */
void rbs_job_verdict_line(const rbs_results *r, int m, int conclusive, char *buf, size_t n);

/* The common sweep options as getopt_long entries (value 1: pass name and argument to
 * rbs_job_parse_option); put them first in a command's option table. */
#define RBS_JOB_LONG_OPTIONS                                                                                \
    {"method", required_argument, 0, 1}, {"mode", required_argument, 0, 1},                                 \
        {"start", required_argument, 0, 1}, {"stop", required_argument, 0, 1},                              \
        {"step", required_argument, 0, 1}, {"revolutions", required_argument, 0, 1},                        \
        {"transient", required_argument, 0, 1}, {"tolerance", required_argument, 0, 1},                     \
        {"threads", required_argument, 0, 1}, {"quiet", no_argument, 0, 1},                                 \
        {"no-fast-path", no_argument, 0, 1}, {"no-early-exit", no_argument, 0, 1},                         \
        {"no-coastdown", no_argument, 0, 1}, {"lyapunov-tolerance", required_argument, 0, 1},             \
        {"stiff-method", required_argument, 0, 1}

/* Parse the common sweep options (--method --mode --start --stop --step --revolutions --transient
 * --tolerance --threads --quiet --no-fast-path --no-early-exit -o). Returns 1 when the option was
 * consumed, 0 when it is not a sweep option, -1 on a bad value (message printed). */
int rbs_job_parse_option(rbs_job_args *a, const char *name, const char *value);

#endif
