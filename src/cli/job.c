/* job.c — the sweep job of `sweep` and `run`: variant -> sweeps -> results.json + CSV (issue 3). */
#include "rbs/job.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "rbs/atomic.h"
#include "rbs/cli.h"
#include "rbs/sim.h"
#ifdef RBS_HAVE_MPI /* issue 6 */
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
}

int rbs_job_parse_option(rbs_job_args *a, const char *name, const char *value)
{
    double d;
    unsigned u;
    if (!strcmp(name, "method")) {
        if (!strcmp(value, "both"))
            a->method = -1;
        else if ((a->method = rbs_method_parse(value)) < 0) {
            rbs_cli_errorf("--method \"%s\": allowed vp, traditional, both", value);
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
            if (!rbs_cli_double(opt, value, &d))
                return -1;
            *dp[i] = d;
            return 1;
        }
    if (!strcmp(name, "revolutions") || !strcmp(name, "transient") || !strcmp(name, "threads")) {
        char opt[32];
        snprintf(opt, sizeof opt, "--%s", name);
        if (!rbs_cli_uint(opt, value, &u))
            return -1;
        if (!strcmp(name, "threads")) {
            if (u < 1 || u > 256) {
                rbs_cli_errorf("--threads %u: allowed 1 .. 256", u);
                return -1;
            }
            a->threads = u;
        } else if (!strcmp(name, "revolutions"))
            a->revolutions = (int)u;
        else
            a->transient = (int)u;
        return 1;
    }
    if (!strcmp(name, "quiet")) { a->quiet = 1; return 1; }
    if (!strcmp(name, "no-fast-path")) { a->fast = 0; return 1; }
    if (!strcmp(name, "no-early-exit")) { a->early_exit = 0; return 1; }
    if (!strcmp(name, "no-coastdown")) { a->no_coastdown = 1; return 1; }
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
    rbs_atomic a;
    int st = rbs_atomic_open(&a, path, err);
    if (st != RBS_OK)
        return st;
    st = rbs_results_write_csv(a.f, mr, err);
    if (st != RBS_OK) {
        rbs_atomic_abort(&a);
        return st;
    }
    st = rbs_atomic_commit(&a, err);
    if (st != RBS_OK)
        rbs_atomic_abort(&a);
    return st;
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
    fprintf(f, "%s: events [rad/s]\n%-28s %12s %12s %10s\n", r->variant_name, "", "vp", "traditional", "vp-trad");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        char a[32] = "-", b[32] = "-", d[32] = "";
        const rbs_method_result *V = &r->methods[RBS_METHOD_VP], *T = &r->methods[RBS_METHOD_TRAD];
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
        const rbs_method_result *V = &r->methods[RBS_METHOD_VP], *T = &r->methods[RBS_METHOD_TRAD];
        if (V->present && !isnan(V->linear_critical)) snprintf(a, sizeof a, "%.1f", V->linear_critical);
        if (T->present && !isnan(T->linear_critical)) snprintf(b, sizeof b, "%.1f", T->linear_critical);
        fprintf(f, "%-28s %12s %12s\n", "(linearised critical speed)", a, b);
    }
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *M = &r->methods[m];
        if (!M->present)
            continue;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (isnan(M->events[e].value))
                fprintf(f, "  %s %s: none (%s)\n", rbs_method_name(m), rbs_event_key(e), M->events[e].reason);
    }
}

/* Does the results file in dir hold a sweep of exactly these inputs and settings? */
static int cache_matches(const rbs_results *now, const rbs_results *old, const rbs_sweep_opts *o)
{
    if (strcmp(now->tool_version, old->tool_version) || strcmp(now->ini_sha256, old->ini_sha256) ||
        strcmp(now->samples_sha256, old->samples_sha256))
        return 0;
    const rbs_sweep_settings *s = &o->s;
    if (old->start != s->start || old->stop != s->stop || old->step != s->step || old->tolerance != s->tolerance ||
        old->revolutions != s->revolutions || old->transient != s->transient ||
        strcmp(old->mode, rbs_mode_name(s->mode)) || old->early_exit != o->early_exit ||
        old->coastdown != rbs_sweep_coastdown_on(o))
        return 0;
    for (int m = 0; m < RBS_NMETHODS; m++)
        if (!!old->methods[m].present != !!o->run_method[m])
            return 0;
    return 1;
}

void rbs_job_variant_name(const char *ini, char *name, size_t len)
{
    rbs_variant v;
    rbs_error e;
    FILE *f = fopen(ini, "rb");
    char buf[65536];
    size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
    if (f)
        fclose(f);
    if (rbs_variant_parse(&v, buf, n, ini, &e) == RBS_OK || v.name[0]) {
        snprintf(name, len, "%s", v.name);
        return;
    }
    const char *b = strrchr(ini, '/');
    snprintf(name, len, "%s", b ? b + 1 : ini);
}

int rbs_job_sweep(const char *ini, const rbs_job_args *a, rbs_results **out, char *outdir, size_t outdir_len,
                  int *cached, rbs_error *err)
{
    *out = NULL;
    if (cached)
        *cached = 0;
    rbs_variant v;
    int st = rbs_variant_load(&v, ini, err);
    if (st != RBS_OK)
        return st;
    rbs_sweep_settings s = v.sweep;
    if (!isnan(a->start)) s.start = a->start;
    if (!isnan(a->stop)) s.stop = a->stop;
    if (!isnan(a->step)) s.step = a->step;
    if (!isnan(a->tolerance)) s.tolerance = a->tolerance;
    if (a->revolutions >= 0) s.revolutions = (unsigned)a->revolutions;
    if (a->transient >= 0) s.transient = (unsigned)a->transient;
    if (a->mode >= 0) s.mode = a->mode;
    if (!(s.start > 0 && s.start <= 1e5) || !(s.stop >= s.start && s.stop <= 1e5) || !(s.step > 0)) {
        rbs_variant_release(&v);
        return rbs_error_set(err, RBS_EINVAL, "sweep speeds %g:%g:%g: need 0 < start <= stop <= 1e5 and step > 0", s.start,
                             s.step, s.stop);
    }
    if (!(s.tolerance > 0 && s.tolerance <= 1e-3) || s.revolutions < 2 || s.transient >= s.revolutions) {
        rbs_variant_release(&v);
        return rbs_error_set(err, RBS_EINVAL,
                             "sweep settings: need 0 < tolerance <= 1e-3 (got %g) and transient < revolutions (got %u, %u)",
                             s.tolerance, s.transient, s.revolutions);
    }
    rbs_sweep_opts o;
    rbs_sweep_opts_default(&o, &s);
    if (a->method >= 0) {
        o.run_method[RBS_METHOD_TRAD] = a->method == RBS_METHOD_TRAD;
        o.run_method[RBS_METHOD_VP] = a->method == RBS_METHOD_VP;
    }
    o.threads = a->threads;
    o.fast = a->fast;
    o.early_exit = a->early_exit;
    o.coastdown = !a->no_coastdown;
    o.cancel = (volatile const int *)a->cancel;
    progress p = {.t0 = wall(), .tty = isatty(2), .last = -1.0};
    if (!a->quiet && p.tty) {
        o.progress = on_progress;
        o.progress_ud = &p;
    }
    if (a->outdir)
        snprintf(outdir, outdir_len, "%s", a->outdir);
    else
        snprintf(outdir, outdir_len, "%s/%s", a->outroot ? a->outroot : "out", v.name);
    rbs_results *r = NULL;
    st = rbs_results_new(&r, err);
    if (st == RBS_OK)
        st = rbs_variant_describe(&v, r, err);
    if (st == RBS_OK && a->use_cache && !a->force) {
        char path[4200];
        snprintf(path, sizeof path, "%s/results.json", outdir);
        rbs_results *old = NULL;
        rbs_error e2;
        rbs_error_clear(&e2);
        if (access(path, R_OK) == 0 && rbs_results_read(&old, path, &e2) == RBS_OK && cache_matches(r, old, &o)) {
            rbs_results_free(r);
            rbs_variant_release(&v);
            if (cached)
                *cached = 1;
            *out = old;
            return RBS_OK;
        }
        rbs_results_free(old);
    }
#ifdef RBS_HAVE_MPI /* issue 6: under mpirun the items are spread over the ranks (src/cli/mpi_sweep.c) */
    if (st == RBS_OK)
        st = rbs_mpi_sweep_run(ini, &v.model, &o, v.report_speeds, v.n_report_speeds, r, err);
#else
    if (st == RBS_OK)
        st = rbs_sweep_run(&v.model, &o, v.report_speeds, v.n_report_speeds, r, err);
#endif
    if (st == RBS_OK)
        st = rbs_mkdir_p(outdir, err);
    if (st == RBS_OK) {
        char path[4200];
        snprintf(path, sizeof path, "%s/results.json", outdir);
        st = rbs_results_write(r, path, 0, err);
        for (int m = 0; m < RBS_NMETHODS && st == RBS_OK; m++)
            if (r->methods[m].present) {
                snprintf(path, sizeof path, "%s/sweep-%s.csv", outdir, rbs_method_name(m));
                st = write_csv(&r->methods[m], path, err);
            }
    }
    rbs_variant_release(&v);
    if (st != RBS_OK) {
        rbs_results_free(r);
        return st;
    }
    *out = r;
    return RBS_OK;
}
