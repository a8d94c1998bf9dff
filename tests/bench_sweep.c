/* bench_sweep.c — `make bench`: the performance figures of the README, measured on the default job
 * (pump-default, both methods, 142 speeds × 450 revolutions, tolerance 1e-8, continuation with coast-downs).
 * Prints the job's parts (sweeps per method split into run-up and coast-down and into stiff low speeds,
 * period-1 and other motion; Floquet analysis; histories; results write/read), wall and CPU time per
 * method, RHS evaluations per revolution and per second, ns per RHS evaluation inside the solver (CPU /
 * evaluations) and isolated (RHS calls alone), peak memory (getrusage), the speed-up from 1 to 2 threads,
 * how the cost grows with the number of speeds and of revolutions (two sizes each, ratio of CPU and of RHS
 * evaluations against the size ratio), and the naive path (VP surfaces evaluated directly — RBF sums and
 * Childs' formulas at every RHS call — and no early end of the transient). The end-to-end job (sweeps,
 * render, index as `rbsreport run` does them) is tests/bench_job.sh. RBS_BENCH_QUICK=1: a 5-speed grid and
 * 60 revolutions (a smoke run). Timings only: nothing is asserted; on a shared machine they are upper
 * bounds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "rbs/bearing.h"
#include "rbs/cli.h"
#include "rbs/periodic.h"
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
    rbs_error err = RBS_ERROR_INIT;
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

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* RHS evaluations of a branch, by part: [0] stiff low speeds (< 300 rad/s), [1] period-1, [2] other
 * motion; revolutions integrated in revs. */
static void parts_of(const rbs_speed_result *S, size_t n, double *part, double *revs, double *shoot)
{
    for (size_t i = 0; i < n; i++) {
        const rbs_speed_result *s = &S[i];
        const double rr = isnan(s->revs_run) ? 0.0 : s->revs_run, e = s->rhs_per_rev * rr;
        part[s->speed < 300.0 ? 0 : s->motion == RBS_MOTION_PERIOD1 ? 1 : 2] += e;
        *revs += rr;
        *shoot += isnan(s->shoot_nfev) ? 0.0 : s->shoot_nfev;
    }
}

/* One sweep as the job runs it, in its parts: the speed chains (run-up + coast-down per method), the
 * Floquet analysis (rbs_periodic_sweep, timed alone: rbs_sweep_finish then repeats it), the rest of the
 * finish (events, criteria, histories of the characteristic speeds). */
static int run(const rbs_variant *v, const rbs_sweep_settings *ss, unsigned threads, int fast, int early,
               const char *label, double *wall_out, double *cpu_out, double *rhs_out, int results)
{
    rbs_sweep_opts o;
    rbs_sweep_opts_default(&o, ss);
    o.threads = threads;
    o.fast = fast;
    o.early_exit = early;
    rbs_results *r = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_results_new(&r, &err) != RBS_OK)
        return 1;
    const size_t cap = rbs_sweep_items(&o, NULL, 0);
    rbs_sweep_item items[2 * RBS_NMETHODS];
    if (cap > sizeof items / sizeof items[0]) {
        fprintf(stderr, "bench: %zu work items\n", cap);
        rbs_results_free(r);
        return 1;
    }
    rbs_sweep_items(&o, items, cap);
    const double t0 = wall(), c0 = cpu_now();
    int st = rbs_sweep_prepare(&v->model, &o, r, &err);
    if (st == RBS_OK)
        st = rbs_sweep_run_items(&v->model, &o, items, cap, r, &err);
    const double t1 = wall(), c1 = cpu_now();
    if (st == RBS_OK)
        st = rbs_periodic_sweep(&v->model, o.fast, o.threads, r, &err);
    const double t2 = wall(), c2 = cpu_now();
    if (st == RBS_OK)
        st = rbs_sweep_finish(&v->model, &o, v->report_speeds, v->n_report_speeds, r, &err);
    const double t3 = wall(), c3 = cpu_now();
    if (st != RBS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        rbs_results_free(r);
        return 1;
    }
    const double dt = (t1 - t0) + (t3 - t2); /* the job's sweep: chains + finish (Floquet inside) */
    printf("\n%s: %zu speeds, %u revolutions (%u transient), %u thread(s), %s path, early transient exit %s\n", label,
           rbs_sweep_count(ss), ss->revolutions, ss->transient, threads,
           fast ? "fast (VP 1-D tables)" : "naive (direct RBF + Childs per RHS)", early ? "on" : "off");
    printf("  parts: speed chains %.2f s wall / %.2f s CPU; Floquet %.2f / %.2f; events, criteria, histories %.2f / "
           "%.2f (finish minus Floquet); sweep total %.2f s wall\n",
           t1 - t0, c1 - c0, t2 - t1, c2 - c1, (t3 - t2) - (t2 - t1), (c3 - c2) - (c2 - c1), dt);
    printf("  %-12s %8s %8s %11s %9s %9s %8s %7s | %-44s | %s\n", "method", "wall s", "CPU s", "RHS evals", "RHS/rev",
           "RHS/s", "ns/RHS", "Floq s", "run-up M RHS: stiff<300 / period-1 / other", "coast-down M RHS (shooting M)");
    double cpu[2] = {0, 0}, rhs = 0.0;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *M = &r->methods[m];
        if (!M->present)
            continue;
        double up[3] = {0, 0, 0}, dn[3] = {0, 0, 0}, revs = 0.0, sh = 0.0;
        parts_of(M->speeds, M->n_speeds, up, &revs, &sh);
        parts_of(M->coast, M->n_coast, dn, &revs, &sh);
        cpu[m] = M->cpu_seconds;
        rhs += (double)M->rhs_evals;
        printf("  %-12s %8.2f %8.2f %11lu %9.0f %9.3g %8.0f %7.2f | %6.2f / %6.2f / %6.2f (sum %6.2f)        | %6.2f "
               "(%.2f)\n",
               rbs_method_name(m), M->wall_seconds, M->cpu_seconds, M->rhs_evals, (double)M->rhs_evals / revs,
               (double)M->rhs_evals / M->cpu_seconds, 1e9 * M->cpu_seconds / (double)M->rhs_evals,
               M->floquet.cpu_seconds, up[0] / 1e6, up[1] / 1e6, up[2] / 1e6, (up[0] + up[1] + up[2]) / 1e6,
               (dn[0] + dn[1] + dn[2]) / 1e6, sh / 1e6);
    }
    if (cpu[RBS_METHOD_TRAD] > 0.0)
        printf("  VP / traditional CPU time: %.2f\n", cpu[RBS_METHOD_VP] / cpu[RBS_METHOD_TRAD]);
    if (results)
        results_io(r); /* the default job's results */
    printf("  events vp: critical %.1f bifurcation %.1f oil whirl %.1f threshold %.1f; traditional: %.1f %.1f %.1f %.1f\n",
           r->methods[1].events[0].value, r->methods[1].events[1].value, r->methods[1].events[2].value,
           r->methods[1].events[3].value, r->methods[0].events[0].value, r->methods[0].events[1].value,
           r->methods[0].events[2].value, r->methods[0].events[3].value);
    *wall_out = dt;
    if (cpu_out)
        *cpu_out = (c1 - c0) + (c3 - c2);
    if (rhs_out)
        *rhs_out = rhs;
    rbs_results_free(r);
    return 0;
}

/* Cost growth: the same sweep at two sizes (grid step halved: twice the speeds; revolutions and transient
 * doubled), VP only, one thread, early exits on as in the job. Linear when the cost ratio is within 20 % of
 * the size ratio. */
static int scaling(const rbs_variant *v, const rbs_sweep_settings *base)
{
    printf("\ncost growth (VP, 1 thread):\n");
    int bad = 0;
    for (int dim = 0; dim < 2; dim++) {
        rbs_sweep_settings a = *base, b = *base;
        if (dim == 0) {
            a.step = 2.0 * base->step; /* N speeds */
        } else {
            b.revolutions = 2 * base->revolutions, b.transient = 2 * base->transient;
        }
        double wa, wb, ca, cb, ra, rb;
        bad |= run(v, &a, 1, 1, 1, dim ? "scaling: revolutions x1" : "scaling: speeds x1", &wa, &ca, &ra, 0);
        bad |= run(v, &b, 1, 1, 1, dim ? "scaling: revolutions x2" : "scaling: speeds x2", &wb, &cb, &rb, 0);
        if (bad)
            break;
        const double size = dim ? 2.0 : (double)rbs_sweep_count(&b) / (double)rbs_sweep_count(&a);
        const double q = cb / ca;
        /* more revolutions per speed with the same early-end rules: a transient that ends early does not grow
         * with the transient budget, so the cost may grow less than linearly (never more) */
        printf("  %s x%.2f: CPU x%.2f, RHS evaluations x%.2f: %s\n", dim ? "revolutions" : "speeds", size, q, rb / ra,
               fabs(q / size - 1.0) <= 0.2 ? "linear"
               : q < size ? "less than linear (early ends do not grow with the transient budget)"
                          : "MORE than linear (beyond 20 %)");
    }
    return bad;
}

/* Isolated RHS cost at a representative state (equilibrium + a 0.3-clearance offset). */
static void rhs_cost(const rbs_variant *v, int method, int fast)
{
    rbs_rotor *r = NULL;
    rbs_error err = RBS_ERROR_INIT;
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

/* Isolated cost of the Capone film force (dimensionless, at a moving state) and of preparing a VP speed (the
 * 1-D table of rbs_rotor_set_speed) over the sweep's grid. */
static void model_parts_cost(const rbs_variant *v, const rbs_sweep_settings *ss)
{
    const long n = 4000000;
    double sink = 0.0, x = 0.3127, t0 = wall();
    for (long i = 0; i < n; i++) {
        double fx, fy;
        x += 1e-14; /* defeat hoisting */
        rbs_bearing_force_dimless(x, -0.4417, 0.0713, 0.1193, &fx, &fy);
        sink += fx;
    }
    printf("  isolated Capone force (dimensionless): %6.1f ns per call (checksum %.3g)\n", 1e9 * (wall() - t0) / (double)n,
           sink);
    rbs_rotor *r = NULL;
    rbs_error err = RBS_ERROR_INIT;
    if (rbs_rotor_new(&r, &v->model, RBS_METHOD_VP, &err) != RBS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return;
    }
    const size_t ns = rbs_sweep_count(ss);
    size_t nodes = 0;
    t0 = wall();
    for (size_t k = 0; k < ns; k++) {
        if (rbs_rotor_set_speed(r, ss->start + (double)k * ss->step, 1, &err) != RBS_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            break;
        }
        nodes += rbs_rotor_table_size(r);
    }
    printf("  VP speed set-up (1-D table): %.3f ms per speed over the %zu grid speeds, %.0f nodes on average\n",
           1e3 * (wall() - t0) / (double)ns, ns, (double)nodes / (double)ns);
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
    rbs_sweep_settings ss = v.sweep;
    const int quick = getenv("RBS_BENCH_QUICK") && atoi(getenv("RBS_BENCH_QUICK")) > 0;
    if (quick) { /* smoke run: 5 speeds across the loss of stability, 60 revolutions */
        ss.start = 700.0, ss.step = 20.0, ss.stop = 780.0, ss.revolutions = 60, ss.transient = 40;
        printf("RBS_BENCH_QUICK: %zu speeds %g..%g, %u revolutions (%u transient)\n", rbs_sweep_count(&ss), ss.start,
               ss.stop, ss.revolutions, ss.transient);
    }
    double w2 = 0, w1 = 0, wn = 0, c2 = 0, r2 = 0;
    int bad = run(&v, &ss, 2, 1, 1, "default job", &w2, &c2, &r2, 1);
    bad |= run(&v, &ss, 1, 1, 1, "default job", &w1, NULL, NULL, 0);
    if (!bad)
        printf("\nspeed-up 1 -> 2 threads: %.2f; inside the solver (whole job, 2 threads): %.0f ns CPU per RHS "
               "evaluation (chains + Floquet + histories over the chains' evaluations)\n", w1 / w2, 1e9 * c2 / r2);
    bad |= scaling(&v, &ss);
    if (!quick) {
        bad |= run(&v, &ss, 2, 0, 0, "naive job", &wn, NULL, NULL, 0);
        if (!bad)
            printf("\nfast path vs naive path (2 threads): %.2f x faster\n", wn / w2);
    }
    printf("\nisolated right-hand-side cost at 880 rad/s:\n");
    rhs_cost(&v, RBS_METHOD_TRAD, 1);
    rhs_cost(&v, RBS_METHOD_VP, 1);
    rhs_cost(&v, RBS_METHOD_VP, 0);
    model_parts_cost(&v, &ss);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("\npeak memory (max RSS): %.1f MiB\n", (double)ru.ru_maxrss / 1024.0);
    rbs_variant_release(&v);
    return bad;
}
