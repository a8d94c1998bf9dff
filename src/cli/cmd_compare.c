/* cmd_compare.c — `rbsreport compare CURRENT/results.json BASELINE/results.json [--max-shift W] [-o FILE]`:
 * every event per method now vs baseline with the change (rbs/compare.h); exit 3 when there is a
 * regression. The table goes to standard output, or atomically to FILE (-o - is standard output). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/cases.h"
#include "rbs/cli.h"
#include "rbs/compare.h"
#include "rbs/file.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rbsreport compare CURRENT/results.json BASELINE/results.json [--max-shift W] [-o FILE] [--quiet]\n"
            "  prints every event (critical_speed, bifurcation_speed, oil_whirl_speed, stability_threshold)\n"
            "  of each method now vs the baseline with the change, regressions first, and any changed\n"
            "  input hash (variant.ini_sha256, samples_sha256), tool version or sweep setting.\n"
            "  A regression is an event moved by more than W rad/s, an event that appeared or disappeared,\n"
            "  a method of the baseline that was not run now, or a change of motion type at a speed both\n"
            "  results have.\n"
            "  Two cases.json files (run of a variant with review cases): the case matrices case by case; a case\n"
            "  or design verdict that turned from pass to fail, or a judged case that is gone, is a regression.\n"
            "  --max-shift W  tolerated event shift [rad/s] (default 10, >= 0)\n"
            "  -o FILE        write the table to FILE (atomically; default and - : standard output)\n"
            "  --quiet, -q    print nothing; the exit code says it\n"
            "exit status, the first that applies: 2 bad usage, unreadable/malformed results or an output path\n"
            "  that may not be replaced; 1 other failure (a write failure); 3 regression; 0 clean\n");
}

static int is_cases(const char *path)
{
    const char *b = strrchr(path, '/');
    return !strcmp(b ? b + 1 : path, "cases.json");
}

/* compare CUR/cases.json BASE/cases.json: the review-case matrices, case by case (rbs_cases_compare). */
static int compare_cases(const char *cur, const char *base, const char *out, int quiet)
{
    rbs_error err;
    rbs_error_clear(&err);
    if (!is_cases(cur) || !is_cases(base)) {
        rbs_cli_errorf("compare: %s and %s: compare two cases.json files, or two results.json files", cur, base);
        return RBS_EXIT_USAGE;
    }
    rbs_case_row *rc = NULL, *rb = NULL;
    size_t nc = 0, nb = 0, nreg = 0;
    char vc[128], vb[128], *text = NULL;
    int st = rbs_cases_read(cur, &rc, &nc, vc, sizeof vc, &err);
    if (st == RBS_OK)
        st = rbs_cases_read(base, &rb, &nb, vb, sizeof vb, &err);
    if (st == RBS_OK)
        st = rbs_cases_compare(rc, nc, rb, nb, vc, &text, &nreg, &err);
    if (st == RBS_OK && !quiet) {
        char head[512];
        snprintf(head, sizeof head, "review cases of %s: %zu now (%s), %zu in the baseline (%s)%s\n", vc, nc, cur, nb,
                 base, text && text[0] ? "" : "; no difference in any verdict");
        const size_t lh = strlen(head), lt = text ? strlen(text) : 0;
        char *all = malloc(lh + lt + 1);
        if (!all)
            st = rbs_error_set(&err, RBS_ENOMEM, "out of memory");
        else {
            memcpy(all, head, lh);
            memcpy(all + lh, text ? text : "", lt + 1);
            st = rbs_file_write(out, all, lh + lt, &err);
            free(all);
        }
    }
    free(text);
    free(rc);
    free(rb);
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        return rbs_cli_exit_code(st);
    }
    if (nreg) {
        rbs_cli_errorf("compare: %zu case regression%s against %s", nreg, nreg == 1 ? "" : "s", base);
        return RBS_EXIT_REGRESSION;
    }
    return RBS_EXIT_OK;
}

int rbs_cmd_compare(int argc, char **argv)
{
    static const struct option lo[] = {
        {"max-shift", required_argument, 0, 's'}, {"output", required_argument, 0, 'o'}, {"quiet", no_argument, 0, 'q'}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    double max_shift = RBS_COMPARE_DEFAULT_SHIFT;
    int quiet = 0, c;
    const char *out = "-";
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":hqo:", lo, NULL)) != -1) {
        if (c == 's') {
            if (rbs_cli_double("--max-shift", optarg, &max_shift) != RBS_OK)
                return RBS_EXIT_USAGE;
            if (max_shift < 0) {
                rbs_cli_errorf("option --max-shift: %s: allowed a number >= 0 (rad/s)", optarg);
                return RBS_EXIT_USAGE;
            }
        } else if (c == 'o') {
            out = optarg;
        } else if (c == 'q') {
            quiet = 1;
        } else if (c == 'h') {
            usage(stdout);
            return RBS_EXIT_OK;
        } else {
            return rbs_cli_option_error("compare", c, rbs_cli_bad_option(c, argc, argv), usage);
        }
    }
    if (argc - optind != 2) {
        rbs_cli_errorf("compare: two results files expected (CURRENT/results.json BASELINE/results.json)");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    const char *cur = argv[optind], *base = argv[optind + 1];
    rbs_error err;
    rbs_error_clear(&err);
    char real[RBS_FILE_PATH_MAX];
    if (!quiet && rbs_file_check_output(out, 1, real, &err) != RBS_OK) {
        rbs_cli_error(&err);
        return RBS_EXIT_USAGE;
    }
    char cur_bin[RBS_FILE_PATH_MAX], base_bin[RBS_FILE_PATH_MAX];
    rbs_cli_sidecar(cur, cur_bin, sizeof cur_bin);
    rbs_cli_sidecar(base, base_bin, sizeof base_bin);
    const char *inputs[] = {cur, cur_bin, base, base_bin};
    if (!quiet && rbs_file_check_not_input(out, inputs, 4, &err) != RBS_OK) {
        rbs_cli_error(&err);
        return RBS_EXIT_USAGE;
    }
    if (is_cases(cur) || is_cases(base))
        return compare_cases(cur, base, out, quiet);
    rbs_compare cmp;
    int st = rbs_compare_files(cur, base, max_shift, &cmp, &err);
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        return rbs_cli_exit_code(st);
    }
    if (!quiet) {
        char *text = NULL;
        st = rbs_compare_format(&cmp, cur, base, &text, &err);
        if (st != RBS_OK) {
            rbs_compare_release(&cmp);
            rbs_cli_error(&err);
            return RBS_EXIT_RUNTIME;
        }
        st = rbs_file_write(out, text, strlen(text), &err);
        free(text);
        if (st != RBS_OK) {
            rbs_compare_release(&cmp);
            rbs_cli_error(&err);
            return rbs_cli_exit_code(st);
        }
    }
    const size_t nreg = cmp.n_regressions;
    rbs_compare_release(&cmp);
    if (nreg) {
        rbs_cli_errorf("compare: %zu regression%s against %s", nreg, nreg == 1 ? "" : "s", base);
        return RBS_EXIT_REGRESSION;
    }
    return RBS_EXIT_OK;
}
