/* bench_sweep.c — `make bench`: the performance figures of the README, measured on the default job
 * (pump-default, both methods, 142 speeds × 450 revolutions, tolerance 1e-8, continuation).
 * Prints wall and CPU time per method, RHS evaluations per revolution and per second, ns per RHS
 * evaluation (whole-solver and isolated RHS calls), peak memory (getrusage), the speed-up from 1 to 2
 * threads, and the same figures for the naive path (VP surfaces evaluated directly — RBF sums and Childs'
 * formulas at every RHS call — and no early end of the transient), and the time to write and read the
 * default job's results (results.json + results.bin, best of 3; the sizes of both files and of the inline
 * form). Timings only: nothing is asserted; on a shared machine they are upper bounds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "rbs/cli.h"
#include "rbs/results.h"
#include "rbs/rotor.h"
#include "rbs/sweep.h"
#include "rbs/variant.h"

static double wall(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double file_mb(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (double)st.st_size / 1e6 : NAN;
}

/* Write and read the results as the job does (rbs_results_write / rbs_results_read into a temporary
 * folder), best of 3 each; and the inline form's size (every array in results.json) for comparison. */
static void results_io(const rbs_results *r)
{
    char dir[] = "/tmp/rbs_bench_results.XXXXXX", path[64], bin[64];
    if (!mkdtemp(dir))
        return;
    snprintf(path, sizeof path, "%s/results.json", dir);
    snprintf(bin, sizeof bin, "%s/results.bin", dir);
    rbs_error err;
    double tw = INFINITY, tr = INFINITY, ti = INFINITY;
    size_t inl = 0;
    for (int k = 0; k < 3; k++) {
        double t0 = wall();
        if (rbs_results_write(r, path, 0, &err) != RBS_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            break;
        }
        double t1 = wall();
        rbs_results *q = NULL;
        if (rbs_results_read(&q, path, &err) != RBS_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            break;
        }
        double t2 = wall();
        rbs_results_free(q);
        char *s = NULL;
        double t3 = wall();
        if (rbs_results_dumps(r, 0, &s, &inl, &err) == RBS_OK)
            ti = fmin(ti, wall() - t3);
        free(s);
        tw = fmin(tw, t1 - t0);
        tr = fmin(tr, t2 - t1);
    }
    printf("  results: write %.3f s, read %.3f s (best of 3): results.json %.2f MB + results.bin %.2f MB; the inline "
           "form (all in results.json) would be %.2f MB, serialised in %.3f s\n",
           tw, tr, file_mb(path), file_mb(bin), (double)inl / 1e6, ti);
    unlink(path);
    unlink(bin);
    rmdir(dir);
}

static int run(const rbs_variant *v, unsigned threads, int fast, int early, const char *label, double *wall_out)
{
    rbs_sweep_opts o;
    rbs_sweep_opts_default(&o, &v->sweep);
    o.threads = threads;
    o.fast = fast;
    o.early_exit = early;
    rbs_results *r = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_results_new(&r, &err) != RBS_OK)
        return 1;
    const double t0 = wall();
    int st = rbs_sweep_run(&v->model, &o, v->report_speeds, v->n_report_speeds, r, &err);
    const double dt = wall() - t0;
    if (st != RBS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        rbs_results_free(r);
        return 1;
    }
    printf("\n%s: %u thread(s), %s path, early transient exit %s: %.2f s wall (sweeps incl. histories)\n", label,
           threads, fast ? "fast (VP 1-D tables)" : "naive (direct RBF + Childs per RHS)", early ? "on" : "off", dt);
    printf("  %-12s %8s %8s %12s %10s %12s %9s\n", "method", "wall s", "CPU s", "RHS evals", "RHS/rev", "RHS/s", "ns/RHS");
    double cpu[2] = {0, 0};
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *M = &r->methods[m];
        double revs = 0.0;
        for (size_t i = 0; i < M->n_speeds; i++) {
            const rbs_speed_result *s = &M->speeds[i];
            revs += (double)(s->transient_used + (r->revolutions - r->transient));
        }
        cpu[m] = M->cpu_seconds;
        printf("  %-12s %8.2f %8.2f %12lu %10.0f %12.3g %9.0f\n", rbs_method_name(m), M->wall_seconds, M->cpu_seconds,
               M->rhs_evals, (double)M->rhs_evals / revs, (double)M->rhs_evals / M->cpu_seconds,
               1e9 * M->cpu_seconds / (double)M->rhs_evals);
    }
    printf("  VP / traditional CPU time: %.2f\n", cpu[RBS_METHOD_VP] / cpu[RBS_METHOD_TRAD]);
    if (threads == 2 && fast && early)
        results_io(r); /* the default job's results */
    printf("  events vp: critical %.1f bifurcation %.1f oil whirl %.1f threshold %.1f; traditional: %.1f %.1f %.1f %.1f\n",
           r->methods[1].events[0].value, r->methods[1].events[1].value, r->methods[1].events[2].value,
           r->methods[1].events[3].value, r->methods[0].events[0].value, r->methods[0].events[1].value,
           r->methods[0].events[2].value, r->methods[0].events[3].value);
    *wall_out = dt;
    rbs_results_free(r);
    return 0;
}

/* Isolated RHS cost at a representative state (equilibrium + a 0.3-clearance offset). */
static void rhs_cost(const rbs_variant *v, int method, int fast)
{
    rbs_rotor *r = NULL;
    rbs_error err;
    if (rbs_rotor_new(&r, &v->model, method, &err) != RBS_OK || rbs_rotor_set_speed(r, 880.0, fast, &err) != RBS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        rbs_rotor_free(r);
        return;
    }
    double y[RBS_NSTATE], f[RBS_NSTATE];
    rbs_rotor_equilibrium(r, y, NULL, &err);
    y[0] += 0.2 * v->model.seal.clearance;
    y[7] += 0.1 * v->model.seal.clearance * 880.0;
    const long n = 2000000;
    double sink = 0.0;
    const double t0 = wall();
    for (long i = 0; i < n; i++) {
        y[1] += 1e-12; /* defeat hoisting */
        rbs_rotor_rhs(1e-4 * (double)i, y, f, r);
        sink += f[7];
    }
    const double dt = wall() - t0;
    printf("  isolated RHS, %-11s %-6s: %6.1f ns per call (checksum %.3g)\n", rbs_method_name(method),
           fast ? "fast" : "direct", 1e9 * dt / (double)n, sink);
    rbs_rotor_free(r);
}

int main(int argc, char **argv)
{
    rbs_cli_pin_blas_threads(); /* as the command line does: one BLAS thread */
    const char *ini = argc > 1 ? argv[1] : "templates/variants/pump-default.ini";
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_variant_load(&v, ini, &err) != RBS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    printf("rbsreport benchmark: %s, %zu speeds %g..%g rad/s, %u revolutions (%u transient), tolerance %g, %s\n", v.name,
           rbs_sweep_count(&v.sweep), v.sweep.start, v.sweep.stop, v.sweep.revolutions, v.sweep.transient,
           v.sweep.tolerance, rbs_mode_name(v.sweep.mode));
    double w2 = 0, w1 = 0, wn = 0;
    int bad = run(&v, 2, 1, 1, "default job", &w2);
    bad |= run(&v, 1, 1, 1, "default job", &w1);
    if (!bad)
        printf("\nspeed-up 1 -> 2 threads: %.2f\n", w1 / w2);
    bad |= run(&v, 2, 0, 0, "naive job", &wn);
    if (!bad)
        printf("\nfast path vs naive path (2 threads): %.2f x faster\n", wn / w2);
    printf("\nisolated right-hand-side cost at 880 rad/s:\n");
    rhs_cost(&v, RBS_METHOD_TRAD, 1);
    rhs_cost(&v, RBS_METHOD_VP, 1);
    rhs_cost(&v, RBS_METHOD_VP, 0);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("\npeak memory (max RSS): %.1f MiB\n", (double)ru.ru_maxrss / 1024.0);
    rbs_variant_release(&v);
    return bad;
}
