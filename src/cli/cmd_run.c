/* cmd_run.c — `rbsreport run VARIANT.ini... [-o DIR] [--template NAME] [--baseline DIR] [--force]`: the main
 * job. For each variant: sweep both methods (or reuse DIR/<name>/results.json when its tool version, input
 * SHA-256 and settings match — the cache), compare with the baseline when one is given, render
 * DIR/<name>/report.pdf; then DIR/index.pdf with one row per variant. A variant that fails is a row with
 * its error and the others still run; the index is written when at least one variant succeeded, so a run
 * whose inputs are all invalid leaves the output folder untouched.
 * Exit code: 2 when a variant had an input error, 1 when one failed otherwise, else 3 when an event moved
 * beyond --max-shift against the baseline (or a motion type changed), else 0. */
#include <getopt.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rbs/atomic.h"
#include "rbs/cli.h"
#include "rbs/compare.h"
#include "rbs/index.h"
#include "rbs/job.h"
#include "rbs/report.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport run VARIANT.ini... [-o DIR] [--template NAME] [--baseline DIR] [--max-shift W]\n"
               "         [--force] [sweep options: --method --mode --start --stop --step --revolutions --transient\n"
               "          --tolerance --threads --quiet --no-fast-path --no-early-exit]\n"
               "  writes DIR/<variant>/results.json, sweep-*.csv, report.pdf and DIR/index.pdf (default DIR: out)\n"
               "  --template NAME  design-review, nightly, paper or a .tmpl path (default: the variant's [report])\n"
               "  --baseline DIR   compare with DIR/<variant>/results.json; exit 3 on a regression\n"
               "  --max-shift W    event change that counts as a regression [rad/s] (default 10)\n"
               "  --force          sweep even when the cached results match\n");
}

int rbs_cmd_run(int argc, char **argv)
{
    static const struct option lo[] = {
        RBS_JOB_LONG_OPTIONS,
        {"template", required_argument, 0, 't'}, {"baseline", required_argument, 0, 'b'},
        {"max-shift", required_argument, 0, 'm'}, {"force", no_argument, 0, 'f'},
        {"help", no_argument, 0, 'h'},         {0, 0, 0, 0}};
    rbs_job_args a;
    rbs_job_args_default(&a);
    a.use_cache = 1;
    const char *root = "out", *tmpl = NULL, *baseline = NULL;
    double max_shift = RBS_COMPARE_DEFAULT_SHIFT;
    int c, idx;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":ho:q", lo, &idx)) != -1) {
        switch (c) {
        case 1:
            if (rbs_job_parse_option(&a, lo[idx].name, optarg ? optarg : "") < 0)
                return RBS_EXIT_USAGE;
            break;
        case 'o': root = optarg; break;
        case 'q': a.quiet = 1; break;
        case 't': tmpl = optarg; break;
        case 'b': baseline = optarg; break;
        case 'f': a.force = 1; break;
        case 'm':
            if (!rbs_cli_double("--max-shift", optarg, &max_shift))
                return RBS_EXIT_USAGE;
            if (!(max_shift >= 0.0)) {
                rbs_cli_errorf("run: --max-shift %g: allowed >= 0 rad/s", max_shift);
                return RBS_EXIT_USAGE;
            }
            break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("run", c, argv[optind - 1], usage);
        }
    }
    if (optind >= argc) {
        rbs_cli_errorf("run: at least one VARIANT.ini expected");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    const size_t nv = (size_t)(argc - optind);
    rbs_index_row *rows = calloc(nv, sizeof *rows);
    if (!rows) {
        rbs_cli_errorf("run: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    volatile sig_atomic_t stop = 0;
    a.cancel = &stop;
    a.outroot = root;
    rbs_job_install_signals(&stop);
    int worst_input = 0, worst_runtime = 0, regressions = 0, interrupted = 0;
    for (size_t i = 0; i < nv && !interrupted; i++) {
        const char *ini = argv[optind + (int)i];
        rbs_index_row *row = &rows[i];
        rbs_job_variant_name(ini, row->name, sizeof row->name);
        for (int m = 0; m < 2; m++)
            for (int e = 0; e < 4; e++)
                row->events[m][e] = NAN;
        rbs_error err;
        rbs_error_clear(&err);
        rbs_results *r = NULL;
        char dir[4096];
        int cached = 0;
        int st = rbs_job_sweep(ini, &a, &r, dir, sizeof dir, &cached, &err);
        rbs_compare cmp;
        int have_cmp = 0;
        if (st == RBS_OK) {
            snprintf(row->name, sizeof row->name, "%s", r->variant_name);
            row->cached = cached;
            if (!a.quiet)
                fprintf(stderr, "rbsreport: %s: %s\n", r->variant_name, cached ? "inputs unchanged, cached sweeps reused"
                                                                              : "swept");
            if (baseline) {
                char bp[4300], cp[4300];
                snprintf(bp, sizeof bp, "%s/%s/results.json", baseline, r->variant_name);
                snprintf(cp, sizeof cp, "%s/results.json", dir);
                st = rbs_compare_files(cp, bp, max_shift, &cmp, &err);
                if (st == RBS_OK) {
                    have_cmp = 1;
                    row->regression = cmp.n_regressions > 0;
                    regressions += row->regression;
                }
            }
        }
        if (st == RBS_OK) {
            char pdf[4300];
            snprintf(pdf, sizeof pdf, "%s/report.pdf", dir);
            rbs_report_extra ex = {.compare = have_cmp ? &cmp : NULL, .baseline_label = baseline};
            st = rbs_report_render(r, tmpl, pdf, &ex, &err);
            if (st == RBS_OK) {
                snprintf(row->report, sizeof row->report, "%s/report.pdf", r->variant_name);
                printf("%s/report.pdf\n", dir);
            }
        }
        if (have_cmp)
            rbs_compare_release(&cmp);
        if (st == RBS_OK) {
            row->ok = 1;
            for (int m = 0; m < 2; m++)
                for (int e = 0; e < 4; e++)
                    row->events[m][e] = r->methods[m].present ? r->methods[m].events[e].value : NAN;
            if (!a.quiet)
                rbs_job_print_events(r, stdout);
        } else {
            if (st == RBS_EINTR) {
                interrupted = 1;
                snprintf(err.msg, sizeof err.msg, "interrupted");
            }
            /* a variant error already starts with the file's name: do not print it twice */
            const size_t il = strlen(ini);
            if (!strncmp(err.msg, ini, il) && err.msg[il] == ':')
                rbs_cli_errorf("%s", err.msg);
            else
                rbs_cli_errorf("%s: %s", ini, err.msg);
            snprintf(row->error, sizeof row->error, "%s", err.msg);
            if (rbs_cli_exit_code(st) == RBS_EXIT_USAGE)
                worst_input = 1;
            else
                worst_runtime = 1;
        }
        rbs_results_free(r);
    }
    if (interrupted) {
        free(rows);
        rbs_cli_errorf("run: interrupted; finished reports were kept, no partial file was left");
        return 128 + (stop ? (int)stop : SIGINT);
    }
    /* the index is written when at least one variant produced a report: a run whose every input is
     * invalid writes nothing at all */
    size_t n_ok = 0;
    for (size_t i = 0; i < nv; i++)
        n_ok += (size_t)rows[i].ok;
    if (n_ok > 0) {
        rbs_error err;
        rbs_error_clear(&err);
        char ip[4200];
        snprintf(ip, sizeof ip, "%s/index.pdf", root);
        int st = rbs_mkdir_p(root, &err);
        if (st == RBS_OK)
            st = rbs_index_render(rows, nv, ip, &err);
        if (st != RBS_OK) {
            rbs_cli_error(&err);
            worst_runtime = 1;
        } else {
            printf("%s\n", ip);
        }
    }
    free(rows);
    if (worst_input)
        return RBS_EXIT_USAGE;
    if (worst_runtime)
        return RBS_EXIT_RUNTIME;
    if (regressions) {
        rbs_cli_errorf("run: %d variant(s) regressed against the baseline %s", regressions, baseline);
        return RBS_EXIT_REGRESSION;
    }
    return RBS_EXIT_OK;
}
