/* cmd_sweep.c — `rbsreport sweep VARIANT.ini [-o DIR] [options]`: both sweeps, results.json and CSV.
 * Before any work: the variant, the overrides, the sweep's size (rbs_job_check) and the output folder
 * (its lock, which also shows it can be written). The set replaces DIR as a whole (rbs_file_set_*). */
#include <getopt.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/cli.h"
#include "rbs/file.h"
#include "rbs/job.h"

static void usage(FILE *f)
{
    char bar[128], comma[128]; /* the registered methods, in report order */
    rbs_cli_method_names(bar, sizeof bar, "|");
    rbs_cli_method_names(comma, sizeof comma, ", ");
    fprintf(f, "usage: rbsreport sweep VARIANT.ini [-o DIR] [--method %s|both]\n"
               "         [--mode continuation|independent|coastdown] [--start W] [--stop W] [--step W]\n"
               "         [--revolutions N] [--transient N] [--tolerance TOL] [--threads N] [--quiet]\n"
               "         [--no-fast-path] [--no-early-exit] [--lyapunov-tolerance TOL]\n"
               "         [--stiff-method rodas|radau]\n"
               "  writes DIR/results.json, DIR/sweep-vp.csv, DIR/sweep-traditional.csv (default DIR out/<name>/)\n"
               "  -o DIR              output folder\n"
               "  --method M          %s or both (default both)\n"
               "  --mode M            continuation (run-up, default), independent (each speed from its equilibrium,\n"
               "                      parallel over speeds) or coastdown (top speed down)\n"
               "  --start/--stop/--step W   speeds [rad/s, or 4500rpm] (default: the variant's [sweep]; the file's\n"
               "                      rules: 0 < start <= stop <= 1e5, at most 100000 speeds)\n"
               "  --revolutions N, --transient N   revolutions per speed and how many are discarded\n"
               "  --tolerance TOL     integrator relative tolerance, 0 < TOL <= 1e-3\n"
               "  --threads N         OpenMP threads (results do not depend on N)\n"
               "  --quiet             no progress bar (it is shown only on a terminal anyway)\n"
               "  --no-fast-path      VP surfaces evaluated directly at every RHS call (reference, slower)\n"
               "  --no-early-exit     always discard the whole transient\n"
               "  --lyapunov-tolerance TOL   relative tolerance of the Lyapunov tangent runs only, 0 < TOL <= 1e-3\n"
               "                      (default 1e-6; the Floquet shots keep 1e-8; doc/method.md section 9)\n"
               "  --stiff-method M    the integrator of the stiff stretches (the oil whip): rodas (default) or radau\n"
               "                      (Radau IIA: more accurate there, opt-in; doc/method.md section 4)\n"
               "  DIR is replaced as a whole (built beside it, then swapped); a second run into DIR while one is\n"
               "  writing it fails at once (lock .NAME.lock beside DIR)\n"
               "exit status: 0 ok, 1 runtime or write failure (or DIR locked by another run), 2 usage or input\n"
               "  error (also a sweep too large for the work or memory limit), 128+N on signal N\n",
            bar, comma);
}

int rbs_cmd_sweep(int argc, char **argv)
{
    static const struct option lo[] = {RBS_JOB_LONG_OPTIONS, {"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    rbs_job_args a;
    rbs_job_args_default(&a);
    int c, idx;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":ho:q", lo, &idx)) != -1) {
        if (c == 1) {
            if (rbs_job_parse_option(&a, lo[idx].name, optarg ? optarg : "") < 0)
                return RBS_EXIT_USAGE;
        } else if (c == 'o') {
            a.outdir = optarg;
        } else if (c == 'q') {
            a.quiet = 1;
        } else if (c == 'h') {
            usage(stdout);
            return RBS_EXIT_OK;
        } else {
            return rbs_cli_option_error("sweep", c, rbs_cli_bad_option(c, argc, argv), usage);
        }
    }
    if (optind != argc - 1) {
        rbs_cli_errorf("sweep: exactly one VARIANT.ini expected");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    volatile sig_atomic_t stop = 0;
    a.cancel = &stop;
    rbs_job_install_signals(&stop);
    rbs_error err;
    rbs_error_clear(&err);
    rbs_job_plan *plan = malloc(sizeof *plan);
    if (!plan) {
        rbs_cli_errorf("sweep: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    int lock = -1;
    int st = rbs_job_check(argv[optind], &a, plan, &err);
    if (st == RBS_OK) { /* no file of the set (nor the lock) may be the INI or the samples table */
        const char *inputs[] = {argv[optind], plan->samples_path};
        const char *const *names;
        const size_t nn = rbs_job_set_names(&names);
        st = rbs_file_set_check_not_input(plan->outdir, names, nn, inputs, 2, &err);
    }
    if (st == RBS_OK)
        st = rbs_file_lock(plan->outdir, &lock, &err);
    if (st == RBS_OK)
        st = rbs_file_set_check(plan->outdir, &err);
    if (st != RBS_OK) {
        rbs_file_unlock(plan->outdir, lock);
        free(plan);
        rbs_cli_error(&err);
        return rbs_cli_exit_code(st);
    }
    rbs_results *r = NULL;
    char dir[4096];
    st = rbs_job_sweep(argv[optind], &a, &r, dir, sizeof dir, NULL, &err);
    rbs_file_unlock(plan->outdir, lock);
    free(plan);
    if (st != RBS_OK) {
        if (st == RBS_EINTR)
            rbs_cli_errorf("sweep: interrupted; no results written");
        else
            rbs_cli_error(&err);
        return st == RBS_EINTR ? 128 + (stop ? (int)stop : SIGINT) : rbs_cli_exit_code(st);
    }
    rbs_job_print_events(r, stdout);
    printf("wrote %s/results.json (sweeps %.1f s wall, %u threads)\n", dir, r->wall_seconds, r->threads);
    rbs_results_free(r);
    return RBS_EXIT_OK;
}
