/* job.c — the sweep job of `sweep` and `run`: variant -> checks -> sweeps -> a results set (results.json,
 * sweep-<method>.csv, cache-key.txt) built in a temporary folder and swapped into place as a whole
 * (rbs_file_set_*), so a failure part-way never leaves new results beside stale CSVs.
 *
 * Checks before any work (rbs_job_check): the variant and the overrides, and the size of the sweep —
 * work = speeds x methods x revolutions, memory = speeds x methods x (per-speed structs + the stored
 * Poincare points and spectra, counted with their JSON tree and text at writing): refused above
 * RBS_JOB_MAX_REVOLUTIONS or half the physical memory, naming the estimate and the keys to change.
 *
 * Cache key: every option that changes results (tool version, SHA-256 of the INI and samples files,
 * speeds, revolutions, transient, tolerance, mode, methods, fast path, early exit) is written as text to
 * DIR/cache-key.txt inside the set; a run reuses the set only when the key is the same text. */
#include "rbs/job.h"

#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "rbs/cli.h"
#include "rbs/coeff_source.h"
#include "rbs/report_text.h"
#include "rbs/file.h"
#include "rbs/wear.h"
#include "rbs/warnings.h"
#ifdef RBS_HAVE_MPI
#include "rbs/mpi_sweep.h"
#endif

void rbs_job_args_default(rbs_job_args *a)
{
    memset(a, 0, sizeof *a);
    a->outroot = "out";
    a->method = -1;
    a->mode = -1;
    a->start = a->stop = a->step = a->tolerance = NAN;
    a->revolutions = a->transient = -1;
    a->fast = 1;
    a->early_exit = 1;
}

static volatile sig_atomic_t *g_flag_for_signal; /* the one process-wide hook a signal handler needs */

static void on_signal(int sig)
{
    if (g_flag_for_signal)
        *g_flag_for_signal = sig; /* non-zero: the sweep stops; the value gives the exit code 128 + sig */
}

void rbs_job_install_signals(volatile sig_atomic_t *flag)
{
    g_flag_for_signal = flag;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);  /* the terminal closed: the same clean stop (no temporary folder, no lock) */
    sigaction(SIGQUIT, &sa, NULL); /* likewise, instead of a core dump that leaves them behind */
}

int rbs_job_parse_option(rbs_job_args *a, const char *name, const char *value)
{
    double d;
    unsigned u;
    if (!strcmp(name, "method")) {
        if (!strcmp(value, "both"))
            a->method = -1;
        else if ((a->method = rbs_method_parse(value)) < 0) {
            char names[128];
            rbs_cli_errorf("--method \"%s\": allowed %s, both", value, rbs_cli_method_names(names, sizeof names, ", "));
            return -1;
        }
        return 1;
    }
    if (!strcmp(name, "mode")) {
        if ((a->mode = rbs_mode_parse(value)) < 0) {
            char allowed[64];
            rbs_cli_errorf("--mode \"%s\": allowed %s", value, rbs_names_join(RBS_NAMES_MODE, allowed, sizeof allowed));
            return -1;
        }
        return 1;
    }
    static const char *dn[] = {"start", "stop", "step", "tolerance"};
    double *dp[] = {&a->start, &a->stop, &a->step, &a->tolerance};
    for (int i = 0; i < 4; i++)
        if (!strcmp(name, dn[i])) {
            char opt[32];
            snprintf(opt, sizeof opt, "--%s", dn[i]);
            if ((i < 3 ? rbs_cli_speed(opt, value, &d) : rbs_cli_double(opt, value, &d)) != RBS_OK) /* speeds take units */
                return -1;
            *dp[i] = d;
            return 1;
        }
    if (!strcmp(name, "threads"))
        return rbs_cli_threads(value, &a->threads) == RBS_OK ? 1 : -1;
    if (!strcmp(name, "revolutions") || !strcmp(name, "transient")) {
        char opt[32];
        snprintf(opt, sizeof opt, "--%s", name);
        if (rbs_cli_uint(opt, value, &u) != RBS_OK)
            return -1;
        if (!strcmp(name, "revolutions"))
            a->revolutions = (int)u;
        else
            a->transient = (int)u;
        return 1;
    }
    if (!strcmp(name, "quiet")) { a->quiet = 1; return 1; }
    if (!strcmp(name, "no-fast-path")) { a->fast = 0; return 1; }
    if (!strcmp(name, "no-early-exit")) { a->early_exit = 0; return 1; }
    if (!strcmp(name, "no-coastdown")) { a->no_coastdown = 1; return 1; }
    if (!strcmp(name, "lyapunov-tolerance")) {
        if (rbs_cli_double("--lyapunov-tolerance", value, &d) != RBS_OK)
            return -1;
        if (!(d > 0.0 && d <= 1e-3)) {
            rbs_cli_errorf("--lyapunov-tolerance %g: allowed 0 < TOL <= 1e-3", d);
            return -1;
        }
        a->lyap_tolerance = d;
        return 1;
    }
    if (!strcmp(name, "stiff-method")) { /* the names of rbs/vocab.h, in the order of rbs/integrator.h */
        const int k = rbs_names_parse(RBS_NAMES_STIFF, value);
        if (k < 0) {
            char allowed[64];
            rbs_cli_errorf("--stiff-method \"%s\": allowed %s", value,
                           rbs_names_join(RBS_NAMES_STIFF, allowed, sizeof allowed));
            return -1;
        }
        a->stiff_method = k;
        return 1;
    }
    return 0;
}

typedef struct progress {
    double t0;
    int tty;
    double last;
} progress;

static double wall(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void on_progress(void *ud, int method, double speed, size_t done, size_t total)
{
    progress *p = ud;
#pragma omp critical(rbs_progress)
    {
        const double t = wall() - p->t0;
        if (t - p->last > 0.1 || done == total) {
            p->last = t;
            const double frac = (double)done / (double)total, eta = done ? t * (1.0 - frac) / frac : 0.0;
            char bar[31];
            int k = (int)(frac * 30.0);
            for (int i = 0; i < 30; i++)
                bar[i] = i < k ? '#' : '.';
            bar[30] = '\0';
            fprintf(stderr, "\r[%s] %3.0f%% %-11s %6.0f rad/s  ETA %4.0f s ", bar, 100.0 * frac, rbs_method_name(method),
                    speed, eta);
            if (done == total)
                fputc('\n', stderr);
            fflush(stderr);
        }
    }
}

static int write_csv(const rbs_method_result *mr, const char *path, rbs_error *err)
{
    rbs_file_out a;
    int st = rbs_file_open(&a, path, err);
    if (st != RBS_OK)
        return st;
    st = rbs_results_write_csv(a.f, mr, err);
    if (st != RBS_OK) {
        rbs_file_abort(&a);
        return st;
    }
    st = rbs_file_commit(&a, err);
    if (st != RBS_OK)
        rbs_file_abort(&a);
    return st;
}

/* The method of id m in r's list, or an empty record (present 0) when r does not list it (issue 19). */
static const rbs_method_result *method_or_none(const rbs_results *r, int m)
{
    static const rbs_method_result none;
    const rbs_method_result *x = rbs_results_method(r, m);
    return x ? x : &none;
}

static void fmt_event(const rbs_event *e, char *buf, size_t n)
{
    if (isnan(e->value))
        snprintf(buf, n, "%s", "none");
    else
        snprintf(buf, n, "%.1f", e->value);
}

void rbs_job_print_events(const rbs_results *r, FILE *f)
{
    static const char *lab[RBS_NEVENTS] = {"first critical speed", "bifurcation point", "oil-film instability",
                                           "linear stability threshold"};
    int pair[2]; /* the columns: the pair the report compares (vp, traditional) and their difference */
    rbs_method_pair_ids(0, pair);
    char dh[64];
    snprintf(dh, sizeof dh, "%s-%.4s", rbs_method_name(pair[0]), rbs_method_name(pair[1]));
    fprintf(f, "%s: events [rad/s]\n%-28s %12s %12s %10s\n", r->variant_name, "", rbs_method_name(pair[0]),
            rbs_method_name(pair[1]), dh);
    for (int e = 0; e < RBS_NEVENTS; e++) {
        char a[32] = "-", b[32] = "-", d[32] = "";
        const rbs_method_result *V = method_or_none(r, pair[0]), *T = method_or_none(r, pair[1]);
        if (V->present)
            fmt_event(&V->events[e], a, sizeof a);
        if (T->present)
            fmt_event(&T->events[e], b, sizeof b);
        if (V->present && T->present && !isnan(V->events[e].value) && !isnan(T->events[e].value))
            snprintf(d, sizeof d, "%+.1f", V->events[e].value - T->events[e].value);
        fprintf(f, "%-28s %12s %12s %10s\n", lab[e], a, b, d);
    }
    {
        char a[32] = "-", b[32] = "-";
        const rbs_method_result *V = method_or_none(r, pair[0]), *T = method_or_none(r, pair[1]);
        if (V->present && !isnan(V->linear_critical)) snprintf(a, sizeof a, "%.1f", V->linear_critical);
        if (T->present && !isnan(T->linear_critical)) snprintf(b, sizeof b, "%.1f", T->linear_critical);
        fprintf(f, "%-28s %12s %12s\n", "(linearised critical speed)", a, b);
    }
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *M = method_or_none(r, m);
        if (!M->present)
            continue;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (isnan(M->events[e].value))
                fprintf(f, "  %s %s: none (%s)\n", rbs_method_name(m), rbs_event_key(e), M->events[e].reason);
    }
    const int conclusive = rbs_warnings_conclusive(r, NULL, 0, NULL, NULL);
    if (!conclusive) /* the words of results.json, index and report */
        fprintf(f, "  verdict: none (%s)\n", r->verdict_reason[0] ? r->verdict_reason : "too few speeds produced results");
    /* the design verdict of each method, one line each (issue 23) */
    for (int m = RBS_NMETHODS - 1; m >= 0; m--) {
        char line[1024];
        rbs_job_verdict_line(r, m, conclusive, line, sizeof line);
        if (line[0])
            fprintf(f, "%s: verdict %s: %s\n", r->variant_name, rbs_method_name(m), line);
    }
}

void rbs_job_verdict_line(const rbs_results *r, int m, int conclusive, char *buf, size_t n)
{
    buf[0] = '\0';
    const rbs_method_result *M = method_or_none(r, m);
    if (!M->present)
        return;
    if (!conclusive || !M->criteria.given) {
        snprintf(buf, n, "none (%s)", r->verdict_reason[0] ? r->verdict_reason : "no operating range given");
        return;
    }
    double head;
    char brief[128];
    const int tight = rbs_report_text_tightest(r, m, &head, brief, sizeof brief);
    char failed[256] = "";
    size_t L = 0;
    for (int k = 0; k < RBS_NCRIT && L < sizeof failed; k++)
        if (M->criteria.failed[k]) {
            int w = snprintf(failed + L, sizeof failed - L, "%s%s", L ? ", " : "", rbs_criteria_name(k));
            if (w < 0)
                break;
            L += (size_t)w;
        }
    snprintf(buf, n, "%s%s%s%s%s%s", M->criteria.pass ? "PASS" : "FAIL", failed[0] ? " (failed: " : "", failed,
             failed[0] ? ")" : "", tight >= 0 ? "; tightest: " : "", tight >= 0 ? brief : "");
}

/* The cache key: every input and option that changes the results, as text. */
static void cache_key(const rbs_results *now, const rbs_sweep_opts *o, char *buf, size_t n)
{
    const rbs_sweep_settings *s = &o->s;
    int used = 0;
    if (now->case_name[0]) /* a case's key (the variant's own key is as before cases existed) */
        used = snprintf(buf, n, "case %s\n", now->case_name);
    buf += used;
    n -= (size_t)used;
    snprintf(buf, n,
             "rbsreport cache key 2\ntool_version %s\nini_sha256 %s\nsamples_sha256 %s\n"
             "start %.17g\nstop %.17g\nstep %.17g\nrevolutions %u\ntransient %u\ntolerance %.17g\nmode %s\n",
             now->tool_version, now->ini_sha256, now->samples_sha256, s->start, s->stop, s->step, s->revolutions,
             s->transient, s->tolerance, rbs_mode_name(s->mode));
    int ids[RBS_MAX_METHODS]; /* "<method> 0|1" per method in report order (vp, traditional: the keys as before) */
    const size_t nm = rbs_method_ids_ranked(ids, RBS_MAX_METHODS);
    for (size_t k = 0; k < nm; k++) {
        const size_t u = strlen(buf);
        snprintf(buf + u, n - u, "%s %d\n", rbs_method_name(ids[k]), !!o->run_method[ids[k]]);
    }
    {
        const size_t u = strlen(buf);
        snprintf(buf + u, n - u, "fast_path %d\nearly_exit %d\ncoastdown %d\n", !!o->fast, !!o->early_exit,
                 rbs_sweep_coastdown_on(o));
    }
    { /* as run (issue 24): the default (RBS_LYAP_TOLERANCE) is named too, since it changed from the shots' 1e-8 */
        const size_t u = strlen(buf);
        snprintf(buf + u, n - u, "lyapunov_tolerance %.17g\n", rbs_sweep_lyap_tolerance(o));
    }
    if (o->stiff_method != RBS_STIFF_RODAS) { /* opt-in (issue 24): named only when not the default */
        const size_t u = strlen(buf);
        snprintf(buf + u, n - u, "stiff_method %s\n", rbs_names_name(RBS_NAMES_STIFF, o->stiff_method));
    }
    if (now->bearing_data_sha256[0]) { /* the bearing model's table (model = table): an edited table sweeps again */
        const size_t u = strlen(buf);
        snprintf(buf + u, n - u, "bearing_data_sha256 %s\n", now->bearing_data_sha256);
    }
}

size_t rbs_job_set_names(const char *const **names)
{
    static const char *const n[] = {"results.json", "results.bin", "sweep-vp.csv", "sweep-traditional.csv",
                                    "report.pdf", "cache-key.txt"};
    *names = n;
    return sizeof n / sizeof n[0];
}

/* Is key ("section.name") in the section of another method's coefficient source than m's? */
static int foreign_key(const char *key, int m)
{
    for (size_t k = 0; k < rbs_coeff_source_count(); k++) {
        const rbs_coeff_source_type *t = rbs_coeff_source_at(k);
        const size_t n = t->section ? strlen(t->section) : 0;
        if ((int)k != m && n && !strncmp(key, t->section, n) && key[n] == '.')
            return 1;
    }
    return 0;
}

int rbs_job_method_key(const rbs_variant_case *c, int m, char *buf, size_t len)
{
    const rbs_case_override *ov[RBS_MAX_CASE_OVERRIDES];
    size_t n = 0;
    for (size_t i = 0; c && i < c->n && n < RBS_MAX_CASE_OVERRIDES; i++)
        if (!foreign_key(c->over[i].key, m))
            ov[n++] = &c->over[i];
    for (size_t i = 1; i < n; i++) /* by key, then value: the order they are written in does not matter */
        for (size_t j = i; j > 0; j--) {
            const int d = strcmp(ov[j - 1]->key, ov[j]->key);
            if (d < 0 || (d == 0 && strcmp(ov[j - 1]->value, ov[j]->value) <= 0))
                break;
            const rbs_case_override *t = ov[j];
            ov[j] = ov[j - 1];
            ov[j - 1] = t;
        }
    size_t used = 0;
    int w = snprintf(buf, len, "method %s\n", rbs_method_name(m));
    for (size_t i = 0; w >= 0 && (size_t)w < len - used && i < n; i++) {
        used += (size_t)w;
        w = snprintf(buf + used, len - used, "%s = %s\n", ov[i]->key, ov[i]->value);
    }
    return w >= 0 && (size_t)w < len - used;
}

size_t rbs_job_variant_cases(const char *ini, rbs_variant_case *cases, size_t max)
{
    rbs_variant *v = calloc(1, sizeof *v);
    rbs_error e = RBS_ERROR_INIT;
    char *buf = NULL;
    size_t n = 0, nc = 0;
    if (v && rbs_file_read(ini, RBS_FILE_INPUT_MAX, &buf, &n, &e) == RBS_OK &&
        rbs_variant_parse(v, buf, n, ini, &e) == RBS_OK) {
        nc = v->n_cases;
        for (size_t i = 0; i < nc && i < max; i++)
            cases[i] = v->cases[i];
    }
    free(buf);
    free(v);
    return nc;
}

void rbs_job_variant_name(const char *ini, char *name, size_t len)
{
    rbs_variant v;
    rbs_error e = RBS_ERROR_INIT;
    char *buf = NULL;
    size_t n = 0;
    memset(&v, 0, sizeof v);
    if (rbs_file_read(ini, RBS_FILE_INPUT_MAX, &buf, &n, &e) == RBS_OK &&
        (rbs_variant_parse(&v, buf, n, ini, &e) == RBS_OK || v.name[0])) {
        free(buf);
        snprintf(name, len, "%s", v.name);
        return;
    }
    free(buf);
    const char *b = strrchr(ini, '/');
    snprintf(name, len, "%s", b ? b + 1 : ini);
}

/* The seal wear margins of a variant with review cases (doc/method.md §8.2), per method run: the orbit at trip
 * speed, and the linear criterion over min_speed, the swept speeds between, and trip_speed. */
static int wear_margins(const rbs_variant *v, rbs_results *r, rbs_error *err)
{
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_method_result *mr = &r->methods[m];
        if (!mr->present)
            continue;
        double *sp = malloc((mr->n_speeds + 2) * sizeof *sp);
        if (!sp)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory for the wear margin");
        size_t n = 0;
        sp[n++] = v->operating.min;
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].speed > v->operating.min && mr->speeds[i].speed < v->operating.trip)
                sp[n++] = mr->speeds[i].speed;
        sp[n++] = v->operating.trip;
        rbs_wear_opts o;
        rbs_wear_opts_default(&o);
        o.trip = v->operating.trip;
        o.speeds = sp;
        o.n_speeds = n;
        o.required = v->criteria.min_log_decrement;
        o.tolerance = v->sweep.tolerance;
        rbs_wear_result w;
        const int st = rbs_wear_margin(&v->model, m, &o, &w, err);
        free(sp);
        if (st != RBS_OK)
            return st;
        mr->wear_computed = 1;
        mr->wear_orbit_factor = w.orbit_factor;
        mr->wear_orbit_mu_new = w.orbit_mu_new;
        mr->wear_linear_factor = w.linear_factor;
        mr->wear_logdec_new = w.logdec_new;
        snprintf(mr->wear_orbit_kind, sizeof mr->wear_orbit_kind, "%s", rbs_wear_kind_name(w.orbit_kind));
        snprintf(mr->wear_linear_kind, sizeof mr->wear_linear_kind, "%s", rbs_wear_kind_name(w.linear_kind));
        snprintf(mr->wear_reason, sizeof mr->wear_reason, "%s", w.reason);
    }
    return RBS_OK;
}

/* Load the variant and apply the command-line overrides (settings checked). loo: the surfaces'
 * leave-one-out pass (RBS_LOO_CHECK for the checks before the sweep, O(n²); RBS_LOO_VALUES, Rippa's
 * O(n³), once per run: for the results, stopped by the job's stop flag). */
static int prepare(const char *ini, const rbs_job_args *a, int loo, rbs_variant *v, rbs_sweep_opts *o,
                   rbs_error *err)
{
    int st = rbs_variant_load_case_ex(v, ini, a->case_name, loo,
                                      loo == RBS_LOO_VALUES ? (volatile const int *)a->cancel : NULL, err);
    if (st != RBS_OK)
        return st;
    rbs_sweep_settings s = v->sweep;
    if (!isnan(a->start)) s.start = a->start;
    if (!isnan(a->stop)) s.stop = a->stop;
    if (!isnan(a->step)) s.step = a->step;
    if (!isnan(a->tolerance)) s.tolerance = a->tolerance;
    if (a->revolutions >= 0) s.revolutions = (unsigned)a->revolutions;
    if (a->transient >= 0) s.transient = (unsigned)a->transient;
    if (a->mode >= 0) s.mode = a->mode;
    if (!isnan(a->start) || !isnan(a->stop) || !isnan(a->step)) { /* the INI's rules, checked in one place */
        rbs_error se;
        rbs_error_clear(&se);
        if (rbs_variant_check_speeds(&s, "--", &se) != RBS_OK) {
            rbs_variant_release(v);
            return rbs_error_set(err, RBS_EINVAL, "%s: with the command-line speeds: %s", ini, se.msg);
        }
    }
    if (!(s.tolerance > 0 && s.tolerance <= 1e-3) || s.revolutions < 2 || s.transient >= s.revolutions) {
        rbs_variant_release(v);
        return rbs_error_set(err, RBS_EINVAL,
                             "sweep settings: need 0 < tolerance <= 1e-3 (got %g) and transient < revolutions (got %u, %u)",
                             s.tolerance, s.transient, s.revolutions);
    }
    if ((a->revolutions >= 0 || a->transient >= 0) &&
        rbs_variant_check_window(s.revolutions, s.transient, "--revolutions/--transient", err) != RBS_OK) {
        rbs_variant_release(v); /* the same minimum kept window as the INI's [sweep] keys */
        return err ? err->status : RBS_EINVAL;
    }
    rbs_sweep_opts_default(o, &s);
    if (a->method >= 0) /* --method M: that method alone */
        for (int m = 0; m < RBS_NMETHODS; m++)
            o->run_method[m] = a->method == m;
    o->threads = a->threads;
    o->fast = a->fast;
    o->early_exit = a->early_exit;
    o->coastdown = !a->no_coastdown;
    o->lyap_tolerance = a->lyap_tolerance;
    o->stiff_method = a->stiff_method;
    o->cancel = (volatile const int *)a->cancel;
    return RBS_OK;
}

static int outdir_of(const rbs_job_args *a, const char *name, char *outdir, size_t len, rbs_error *err)
{
    if (a->outdir && !a->outdir[0])
        return rbs_error_set(err, RBS_EINVAL, "-o: the output folder path is empty");
    if (a->outdir && !strcmp(a->outdir, "-"))
        return rbs_error_set(err, RBS_EINVAL, "-o -: a results folder cannot be standard output; give a folder");
    if (!a->outdir && a->outroot && !a->outroot[0])
        return rbs_error_set(err, RBS_EINVAL, "-o: the output folder path is empty");
    if (!a->outdir && a->outroot && !strcmp(a->outroot, "-"))
        return rbs_error_set(err, RBS_EINVAL, "-o -: a results folder cannot be standard output; give a folder");
    if (a->outdir)
        snprintf(outdir, len, "%s", a->outdir);
    else
        snprintf(outdir, len, "%s/%s", a->outroot ? a->outroot : "out", name);
    return RBS_OK;
}

/* Peak memory of the results: per speed and method the structs, plus the stored doubles (Poincare points
 * 8 per kept revolution, spectra of Y1 and Y2 up to order max_order at 1/kept resolution) at 8 bytes in
 * memory and about 72 more in jansson's tree and the text while results.json is written. */
static void estimate(const rbs_sweep_opts *o, rbs_job_plan *p)
{
    p->n_speeds = rbs_sweep_count(&o->s);
    p->n_methods = 0;
    for (int m = 0; m < RBS_NMETHODS; m++)
        p->n_methods += !!o->run_method[m];
    const double kept = (double)(o->s.revolutions - o->s.transient);
    const double doubles = 8.0 * kept + 2.0 * (floor(o->max_order * kept) + 1.0);
    const double per = (double)(sizeof(rbs_speed_result) + sizeof(rbs_modes)) + doubles * (8.0 + 72.0);
    p->revolutions_total = (double)p->n_speeds * p->n_methods * (double)o->s.revolutions;
    p->bytes = (double)p->n_speeds * p->n_methods * per;
    const long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
    p->max_bytes = pages > 0 && psize > 0 ? 0.5 * (double)pages * (double)psize : 8e9;
}

int rbs_job_check(const char *ini, const rbs_job_args *a, rbs_job_plan *p, rbs_error *err)
{
    memset(p, 0, sizeof *p);
    rbs_variant v;
    rbs_sweep_opts o;
    int st = prepare(ini, a, RBS_LOO_CHECK, &v, &o, err);
    if (st != RBS_OK)
        return st;
    snprintf(p->name, sizeof p->name, "%s", v.name);
    snprintf(p->template_name, sizeof p->template_name, "%s", v.template_name);
    snprintf(p->samples_path, sizeof p->samples_path, "%s", v.samples_path);
    p->s = o.s;
    st = outdir_of(a, v.name, p->outdir, sizeof p->outdir, err);
    rbs_variant_release(&v);
    if (st != RBS_OK)
        return st;
    estimate(&o, p);
    if (p->revolutions_total > RBS_JOB_MAX_REVOLUTIONS || p->bytes > p->max_bytes)
        return rbs_error_set(err, RBS_EINVAL,
                             "%s: sweep too large: %zu speeds x %d method%s x %u revolutions = %.3g revolutions "
                             "(limit %.3g) and about %.3g GB of results (limit %.3g GB, half the memory): raise "
                             "[sweep] step (--step, now %g rad/s), narrow [sweep] start/stop (--start/--stop) or "
                             "lower [sweep] revolutions (--revolutions, now %u)",
                             ini, p->n_speeds, p->n_methods, p->n_methods == 1 ? "" : "s", p->s.revolutions,
                             p->revolutions_total, RBS_JOB_MAX_REVOLUTIONS, p->bytes / 1e9, p->max_bytes / 1e9,
                             p->s.step, p->s.revolutions);
    return RBS_OK;
}

/* Write results.json, the CSVs and the cache key into the folder being built. Failures are write errors
 * (exit 1) unless out of memory. */
int rbs_job_write_set(const rbs_file_set *set, const rbs_results *r, const char *key, rbs_error *err)
{
    char path[RBS_FILE_PATH_MAX + 128];
    rbs_file_set_path(set, "results.json", path, sizeof path);
    int st = rbs_results_write(r, path, 0, err);
    if (st == RBS_OK && getenv("RBS_TEST_FAULT") && !strcmp(getenv("RBS_TEST_FAULT"), "write:results.json"))
        st = rbs_error_set(err, RBS_EWRITE, "%s: write failed: %s", path, strerror(ENOSPC));
    for (size_t m = 0; m < r->n_methods && st == RBS_OK; m++)
        if (r->methods[m].present) {
            char name[64];
            snprintf(name, sizeof name, "sweep-%s.csv", r->methods[m].name);
            rbs_file_set_path(set, name, path, sizeof path);
            st = write_csv(&r->methods[m], path, err);
        }
    if (st == RBS_OK) {
        rbs_file_set_path(set, "cache-key.txt", path, sizeof path);
        st = rbs_file_write(path, key, strlen(key), err);
    }
    if (st != RBS_OK && st != RBS_ENOMEM)
        err->status = st = RBS_EWRITE;
    return st;
}

#ifndef RBS_HAVE_MPI
/* The method's wear margin as a sweep leaves it: not computed (wear_margins makes it for the variant as
 * written only, and a copied record may come from there). */
static void wear_clear(rbs_method_result *mr)
{
    mr->wear_computed = 0;
    mr->wear_orbit_factor = mr->wear_orbit_mu_new = mr->wear_linear_factor = mr->wear_logdec_new = 0.0;
    mr->wear_orbit_kind[0] = mr->wear_linear_kind[0] = mr->wear_reason[0] = '\0';
}

/* rbs_sweep_run of v into *r, the methods of a->reuse copied instead of swept (issue 24). A method's record
 * depends on the other methods of its sweep in one place only: an inconclusive sweep (rbs/warnings.h) clears
 * every method's events and verdict. The caller's records are of conclusive results; when the combined
 * results are not conclusive, everything is swept again into fresh results, as without reuse. */
static int sweep_reusing(const rbs_variant *v, const rbs_sweep_opts *o, const rbs_job_args *a, rbs_results **r,
                         rbs_error *err)
{
    unsigned mask = 0;
    int left = 0;
    rbs_sweep_opts os = *o;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        if (o->run_method[m] && a->reuse[m] && a->reuse[m]->present)
            mask |= 1u << m;
        else
            left += !!o->run_method[m];
    }
    if (a->reused)
        *a->reused = 0;
    if (!mask || !left) /* nothing to copy, or nothing left to sweep: the sweep as ever */
        return rbs_sweep_run(&v->model, o, v->report_speeds, v->n_report_speeds, *r, err);
    for (int m = 0; m < RBS_NMETHODS; m++)
        if (mask & (1u << m))
            os.run_method[m] = 0;
    int st = rbs_sweep_run(&v->model, &os, v->report_speeds, v->n_report_speeds, *r, err);
    for (int m = 0; m < RBS_NMETHODS && st == RBS_OK; m++)
        if (mask & (1u << m)) {
            st = rbs_results_copy_method(*r, m, a->reuse[m], err);
            if (st == RBS_OK)
                wear_clear(&(*r)->methods[m]);
        }
    if (st != RBS_OK || rbs_warnings_conclusive(*r, NULL, 0, NULL, NULL)) {
        if (st == RBS_OK && a->reused)
            *a->reused = mask;
        return st;
    }
    rbs_results_free(*r); /* not conclusive together: sweep every method */
    *r = NULL;
    st = rbs_results_new(r, err);
    if (st == RBS_OK)
        st = rbs_variant_describe(v, *r, err);
    if (st == RBS_OK)
        st = rbs_sweep_run(&v->model, o, v->report_speeds, v->n_report_speeds, *r, err);
    return st;
}
#endif

int rbs_job_sweep(const char *ini, const rbs_job_args *a, rbs_results **out, char *outdir, size_t outdir_len,
                  int *cached, rbs_error *err)
{
    *out = NULL;
    if (cached)
        *cached = 0;
    rbs_variant v;
    rbs_sweep_opts o;
    int st = prepare(ini, a, RBS_LOO_VALUES, &v, &o, err);
    if (st != RBS_OK)
        return st;
    progress p = {.t0 = wall(), .tty = isatty(2), .last = -1.0};
    if (!a->quiet && p.tty) {
        o.progress = on_progress;
        o.progress_ud = &p;
    }
    st = outdir_of(a, v.name, outdir, outdir_len, err);
    rbs_results *r = NULL;
    if (st == RBS_OK)
        st = rbs_results_new(&r, err);
    if (st == RBS_OK)
        st = rbs_variant_describe(&v, r, err);
    char key[RBS_JOB_KEY_MAX] = "";
    if (st == RBS_OK)
        cache_key(r, &o, key, sizeof key);
    if (st == RBS_OK && a->use_cache && !a->force) {
        char path[4200], *old_key = NULL;
        size_t klen = 0;
        snprintf(path, sizeof path, "%s/cache-key.txt", outdir);
        rbs_results *old = NULL;
        rbs_error e2;
        rbs_error_clear(&e2);
        if (access(path, R_OK) == 0 && rbs_file_read(path, 65536, &old_key, &klen, &e2) == RBS_OK &&
            !strcmp(old_key, key)) {
            snprintf(path, sizeof path, "%s/results.json", outdir);
            if (rbs_results_read(&old, path, &e2) == RBS_OK) {
                free(old_key);
                rbs_results_free(r);
                rbs_variant_release(&v);
                if (cached)
                    *cached = 1;
                *out = old;
                return RBS_OK;
            }
        }
        free(old_key);
        rbs_results_free(old);
    }
#ifdef RBS_HAVE_MPI /* under mpirun the items are spread over the ranks (src/cli/mpi_sweep.c) */
    if (st == RBS_OK)
        st = rbs_mpi_sweep_run(ini, &v.model, &o, v.report_speeds, v.n_report_speeds, r, err);
#else
    if (st == RBS_OK)
        st = sweep_reusing(&v, &o, a, &r, err);
#endif
    if (st == RBS_OK && v.n_cases > 0 && !(a->case_name && *a->case_name) && v.operating.given)
        st = wear_margins(&v, r, err);
    rbs_variant_release(&v);
    if (st == RBS_OK) {
        if (a->set && a->defer_key) {
            snprintf(a->defer_key, RBS_JOB_KEY_MAX, "%s", key); /* the caller writes (rbs_job_write_set) */
        } else if (a->set) {
            st = rbs_job_write_set(a->set, r, key, err);
        } else {
            rbs_file_set set;
            st = rbs_file_set_begin(&set, outdir, err);
            if (st == RBS_OK)
                st = rbs_job_write_set(&set, r, key, err);
            if (st == RBS_OK) {
                const char *const *names;
                size_t nn = rbs_job_set_names(&names);
                st = rbs_file_set_commit(&set, names, nn, err);
            } else
                rbs_file_set_abort(&set);
        }
    }
    if (st != RBS_OK) {
        rbs_results_free(r);
        return st;
    }
    *out = r;
    return RBS_OK;
}

#ifndef RBS_HAVE_MPI
int rbs_job_sweep_method(const char *ini, const rbs_job_args *a, int m, rbs_results **out, rbs_error *err)
{
    *out = NULL;
    rbs_variant v;
    rbs_sweep_opts o;
    int st = prepare(ini, a, RBS_LOO_VALUES, &v, &o, err);
    if (st != RBS_OK)
        return st;
    if (m < 0 || m >= RBS_NMETHODS || !o.run_method[m]) {
        rbs_variant_release(&v);
        return rbs_error_set(err, RBS_EINVAL, "rbs_job_sweep_method: method %d is not swept", m);
    }
    for (int k = 0; k < RBS_NMETHODS; k++)
        o.run_method[k] = k == m;
    rbs_results *r = NULL;
    st = rbs_results_new(&r, err);
    if (st == RBS_OK)
        st = rbs_variant_describe(&v, r, err);
    if (st == RBS_OK)
        st = rbs_sweep_run(&v.model, &o, v.report_speeds, v.n_report_speeds, r, err);
    rbs_variant_release(&v);
    if (st != RBS_OK) {
        rbs_results_free(r);
        return st;
    }
    *out = r;
    return RBS_OK;
}

int rbs_job_assemble(const char *ini, const rbs_job_args *a, rbs_results *parts[RBS_NMETHODS], rbs_results **out,
                     rbs_error *err)
{
    *out = NULL;
    rbs_variant v;
    rbs_sweep_opts o;
    char key[RBS_JOB_KEY_MAX] = "";
    int st = prepare(ini, a, RBS_LOO_CHECK, &v, &o, err); /* the options' methods and the cache key */
    if (st == RBS_OK) {
        rbs_results *kr = NULL;
        st = rbs_results_new(&kr, err);
        if (st == RBS_OK)
            st = rbs_variant_describe(&v, kr, err);
        if (st == RBS_OK)
            cache_key(kr, &o, key, sizeof key);
        rbs_results_free(kr);
        rbs_variant_release(&v);
    }
    int b = -1;
    for (int m = 0; m < RBS_NMETHODS && st == RBS_OK; m++) {
        if (!o.run_method[m])
            continue;
        if (!parts[m] && !a->reuse[m])
            st = rbs_error_set(err, RBS_EINVAL, "rbs_job_assemble: method %s has no sweep", rbs_method_name(m));
        else if (parts[m] && b < 0)
            b = m;
    }
    if (st == RBS_OK && b < 0)
        st = rbs_error_set(err, RBS_EINVAL, "rbs_job_assemble: no method swept");
    rbs_results *base = NULL;
    if (st == RBS_OK) {
        base = parts[b];
        parts[b] = NULL;
    }
    /* each part's own conclusiveness (its one method's; the base's before the others are copied in) */
    int n_parts = 0, n_inconclusive = 0, n_copied = 0;
    for (int m = 0; m < RBS_NMETHODS && st == RBS_OK; m++) {
        const rbs_results *pr = m == b ? base : parts[m];
        if (!o.run_method[m])
            continue;
        if (!pr) {
            n_copied++; /* a->reuse: conclusive results (the caller's rule) */
            continue;
        }
        n_parts++;
        n_inconclusive += !rbs_warnings_conclusive(pr, NULL, 0, NULL, NULL);
    }
    unsigned reused = 0;
    for (int m = 0; m < RBS_NMETHODS && st == RBS_OK; m++) {
        if (!o.run_method[m] || m == b)
            continue;
        st = rbs_results_copy_method(base, m, parts[m] ? &parts[m]->methods[m] : a->reuse[m], err);
        if (st == RBS_OK && !parts[m]) {
            wear_clear(&base->methods[m]);
            reused |= 1u << m;
        }
    }
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_results_free(parts[m]);
        parts[m] = NULL;
    }
    /* Every part conclusive: so is the whole, and no part stated less than the whole sweep would. Every part
     * inconclusive (and none copied): the whole sweep is inconclusive too, and each part already cleared what
     * it clears before anything that reads it (rbs_sweep_finish: the histories); what remains is the rule's
     * text over all the methods' speeds, which rbs_warnings_inconclusive_apply writes as the whole sweep does
     * (the dry case: most of its speeds end in contact). Otherwise the case is swept whole. */
    if (st == RBS_OK && n_inconclusive == n_parts && n_parts && !n_copied)
        rbs_warnings_inconclusive_apply(base);
    else if (st == RBS_OK && (n_inconclusive || !rbs_warnings_conclusive(base, NULL, 0, NULL, NULL))) {
        rbs_results_free(base);
        rbs_job_args wa = *a;
        for (int m = 0; m < RBS_NMETHODS; m++)
            wa.reuse[m] = NULL;
        char outdir[4096];
        return rbs_job_sweep(ini, &wa, out, outdir, sizeof outdir, NULL, err);
    }
    if (st == RBS_OK && a->reused)
        *a->reused = reused;
    if (st == RBS_OK && a->set)
        st = rbs_job_write_set(a->set, base, key, err);
    if (st != RBS_OK) {
        rbs_results_free(base);
        return st;
    }
    *out = base;
    return RBS_OK;
}
#endif
