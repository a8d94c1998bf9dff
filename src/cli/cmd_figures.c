/* cmd_figures.c — `rbsreport figures DIR/results.json --format pdf|svg|png [--dpi N] [--width MM] [-o DIR]
 * [--only NAME] [--list] [--data]`: every figure of the results as its own file (vector for pdf/svg), sized for a
 * journal column (85 mm) or the page width (170 mm). Default output folder: DIR/figures/. --data: the
 * data behind each figure as <figure>.csv beside it (rbs/figdata.h), and with the coefficients figure the
 * 8-coefficient tables coefficients-<method>-{seal,bearing2,bearing3}.csv (speed,kxx,...,cyy).
 * SIGINT/SIGTERM end it between figures (each file is written atomically: the finished ones are whole,
 * the one being drawn is not written) with exit 128 + signal; while reading they end it at once. */
#include <getopt.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/file.h"
#include "rbs/cli.h"
#include "rbs/export.h"
#include "rbs/figdata.h"
#include "rbs/job.h"
#include "rbs/report.h"
#include "rbs/results.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport figures DIR/results.json --format pdf|svg|png [--dpi N] [--width 85|170]\n"
               "         [-o OUTDIR] [--only NAME] [--list] [--data]\n"
               "  writes OUTDIR/<figure>.<format> for every figure (default OUTDIR: DIR/figures/)\n"
               "  --data    also OUTDIR/<figure>.csv, the data the figure draws (SI, clearance units as drawn);\n"
               "            with the coefficients figure also coefficients-<method>-<element>.csv, element seal,\n"
               "            bearing2, bearing3: speed [rad/s],kxx,kxy,kyx,kyy [N/m],cxx,cxy,cyx,cyy [N s/m]\n"
               "  --width   figure width in mm (85: journal column, 170: page width; default 170)\n"
               "  --dpi     PNG resolution (default 300; pdf/svg are vector)\n"
               "  --only    one figure or group (%s)\n"
               "  --list    print the figure ids and titles, write nothing\n",
            rbs_figures_allowed());
}

#define MAX_FIGS 256

/* The figdata table of a figure kind (-1: none). */
static int data_table(int kind)
{
    switch (kind) {
    case RBS_FIG_BIFURCATION: return RBS_FIGDATA_BIFURCATION;
    case RBS_FIG_AMPLITUDE: return RBS_FIGDATA_AMPLITUDE;
    case RBS_FIG_CASCADE: return RBS_FIGDATA_CASCADE;
    case RBS_FIG_FULL_CASCADE: return RBS_FIGDATA_FULL_CASCADE;
    case RBS_FIG_SPECTRUM_MAP: return RBS_FIGDATA_SPECTRUM_MAP;
    case RBS_FIG_SPEED: return RBS_FIGDATA_SPEED;
    case RBS_FIG_SURFACES: return RBS_FIGDATA_SURFACES;
    case RBS_FIG_CAMPBELL: return RBS_FIGDATA_CAMPBELL;
    case RBS_FIG_EVENTS: return RBS_FIGDATA_EVENTS;
    case RBS_FIG_BODE: return RBS_FIGDATA_BODE;
    case RBS_FIG_COEFFICIENTS: return RBS_FIGDATA_COEFFICIENTS;
    case RBS_FIG_WHIRL: return RBS_FIGDATA_WHIRL;
    case RBS_FIG_FLOQUET: return RBS_FIGDATA_FLOQUET;
    case RBS_FIG_OPERATING: return RBS_FIGDATA_OPERATING;
    case RBS_FIG_COEFF_TABLE: return RBS_FIGDATA_COEFF_TABLE;
    case RBS_FIG_SCHEMATIC: return RBS_FIGDATA_SCHEMATIC;
    default: return -1;
    }
}

/* One CSV at dir/name (atomic), not one of the inputs. */
static int write_csv(const char *dir, const char *name, rbs_buf *b, const char *const *inputs, rbs_error *err)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int st = b->failed ? rbs_error_set(err, RBS_ENOMEM, "out of memory for %s", name) : RBS_OK;
    char real[RBS_FILE_PATH_MAX];
    if (st == RBS_OK)
        st = rbs_file_check_not_input(path, inputs, 2, err);
    if (st == RBS_OK)
        st = rbs_file_check_output(path, 0, real, err);
    if (st == RBS_OK)
        st = rbs_file_write(path, b->data ? (const void *)b->data : (const void *)"", b->len, err);
    rbs_buf_release(b);
    return st;
}

/* --data: <id>.csv beside the figure; the coefficients figure also writes the 8-coefficient tables. */
static int write_data(const rbs_results *r, const rbs_figure *f, const char *dir, const char *const *inputs,
                      rbs_error *err)
{
    const int t = data_table(f->kind);
    if (t < 0)
        return rbs_error_set(err, RBS_EINVAL, "no data table for figure %s", f->id);
    rbs_buf b = {0};
    char name[128];
    int st = rbs_figdata_csv(r, t, f->method, f->coord, f->hist, &b, err);
    snprintf(name, sizeof name, "%s.csv", f->id);
    st = st == RBS_OK ? write_csv(dir, name, &b, inputs, err) : (rbs_buf_release(&b), st);
    for (int m = 0; f->kind == RBS_FIG_COEFFICIENTS && m < RBS_NMETHODS && st == RBS_OK; m++)
        for (int e = 0; e < 3 && st == RBS_OK && rbs_results_method(r, m); e++) {
            rbs_buf cb = {0};
            st = rbs_figdata_coeff_table(r, m, e, &cb, err);
            snprintf(name, sizeof name, "coefficients-%s-%s.csv", rbs_method_name(m), RBS_FIGDATA_ELEMENTS[e]);
            st = st == RBS_OK ? write_csv(dir, name, &cb, inputs, err) : (rbs_buf_release(&cb), st);
        }
    return st;
}

int rbs_cmd_figures(int argc, char **argv)
{
    static const struct option lo[] = {{"format", required_argument, 0, 'f'}, {"dpi", required_argument, 0, 'd'},
                                       {"width", required_argument, 0, 'w'},  {"only", required_argument, 0, 'n'},
                                       {"list", no_argument, 0, 'l'},          {"help", no_argument, 0, 'h'},
                                       {"data", no_argument, 0, 'D'},          {0, 0, 0, 0}};
    const char *format = NULL, *outdir = NULL, *only = NULL;
    double dpi = 300, width = 170;
    int list = 0, data = 0, c, idx;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":ho:", lo, &idx)) != -1) {
        switch (c) {
        case 'f': format = optarg; break;
        case 'd':
            if (rbs_cli_double("--dpi", optarg, &dpi) != RBS_OK)
                return RBS_EXIT_USAGE;
            break;
        case 'w':
            if (rbs_cli_double("--width", optarg, &width) != RBS_OK)
                return RBS_EXIT_USAGE;
            break;
        case 'n': only = optarg; break;
        case 'l': list = 1; break;
        case 'D': data = 1; break;
        case 'o': outdir = optarg; break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("figures", c, rbs_cli_bad_option(c, argc, argv), usage);
        }
    }
    if (optind != argc - 1) {
        rbs_cli_errorf("figures: exactly one results.json expected");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    int fmt = RBS_EXPORT_PDF;
    if (!list) {
        if (!format) {
            rbs_cli_errorf("figures: --format pdf|svg|png is required");
            return RBS_EXIT_USAGE;
        }
        if ((fmt = rbs_export_format_parse(format)) < 0) {
            rbs_cli_errorf("figures: --format \"%s\": expected pdf, svg or png", format);
            return RBS_EXIT_USAGE;
        }
    }
    if (!(width >= 20 && width <= 1000)) {
        rbs_cli_errorf("figures: --width %g mm: expected 20 .. 1000 (85 = journal column, 170 = page width)", width);
        return RBS_EXIT_USAGE;
    }
    if (!(dpi >= 30 && dpi <= 2400)) {
        rbs_cli_errorf("figures: --dpi %g: expected 30 .. 2400", dpi);
        return RBS_EXIT_USAGE;
    }
    const char *in = argv[optind];
    rbs_error err;
    rbs_error_clear(&err);
    signal(SIGINT, SIG_DFL); /* reading writes nothing: a signal ends it as by default */
    signal(SIGTERM, SIG_DFL);
    rbs_results *r = NULL;
    int st = rbs_results_read(&r, in, &err);
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        return rbs_cli_exit_code(st);
    }
    rbs_figure *figs = calloc(MAX_FIGS, sizeof *figs);
    if (!figs) {
        rbs_results_free(r);
        rbs_cli_errorf("figures: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    size_t n = 0;
    if (only)
        st = rbs_figures_expand(r, only, figs, MAX_FIGS, &n, &err);
    else
        st = rbs_figures_all(r, figs, MAX_FIGS, &n, &err);
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        free(figs);
        rbs_results_free(r);
        return RBS_EXIT_USAGE;
    }
    if (n == 0) {
        char why[300];
        rbs_report_omission_reason(r, only ? only : "", why, sizeof why);
        rbs_cli_errorf("figures: --only %s cannot be drawn: %s; nothing was written", only ? only : "(all)", why);
        free(figs);
        rbs_results_free(r);
        return RBS_EXIT_USAGE;
    }
    if (list) {
        for (size_t i = 0; i < n; i++)
            printf("%s\t%s\n", figs[i].id, figs[i].title);
        free(figs);
        rbs_results_free(r);
        return RBS_EXIT_OK;
    }
    if (outdir && !strcmp(outdir, "-")) {
        rbs_cli_errorf("figures: -o -: figures are written as files into a folder, not to standard output");
        free(figs);
        rbs_results_free(r);
        return RBS_EXIT_USAGE;
    }
    char dir[4096];
    if (outdir)
        snprintf(dir, sizeof dir, "%s", outdir);
    else
        rbs_cli_sibling(in, "figures", dir, sizeof dir);
    char in_bin[RBS_FILE_PATH_MAX];
    rbs_cli_sidecar(in, in_bin, sizeof in_bin);
    const char *inputs[] = {in, in_bin};
    for (size_t i = 0; i < n && st == RBS_OK; i++) { /* no figure file may be the results it is drawn from */
        char path[4400];
        snprintf(path, sizeof path, "%s/%s.%s", dir, figs[i].id, rbs_export_format_ext(fmt));
        st = rbs_file_check_not_input(path, inputs, 2, &err);
    }
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        free(figs);
        rbs_results_free(r);
        return RBS_EXIT_USAGE;
    }
    volatile sig_atomic_t stop = 0;
    rbs_job_install_signals(&stop);
    st = rbs_file_mkdir_p(dir, &err);
    /* issue 23: the figures on the OpenMP threads (each draws on its own surface from the shared, read-only
     * results; each file is written atomically); the first failure in figure order is the one reported, the
     * figures after a failure or a signal are not started */
    int *fst = st == RBS_OK ? calloc(n, sizeof *fst) : NULL;
    rbs_error *ferr = fst ? calloc(n, sizeof *ferr) : NULL;
    if (st == RBS_OK && !ferr)
        st = rbs_error_set(&err, RBS_ENOMEM, "figures: out of memory");
    size_t done = 0;
    if (st == RBS_OK) {
        volatile int failed = 0;
        const int nt = omp_get_max_threads() < (int)n ? omp_get_max_threads() : (int)n;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
        for (size_t i = 0; i < n; i++) {
            rbs_error_clear(&ferr[i]);
            if (stop || failed) {
                fst[i] = RBS_EINTR;
                continue;
            }
            char path[4400];
            snprintf(path, sizeof path, "%s/%s.%s", dir, figs[i].id, rbs_export_format_ext(fmt));
            char real[RBS_FILE_PATH_MAX];
            int s1 = rbs_file_check_output(path, 0, real, &ferr[i]);
            if (s1 == RBS_OK)
                s1 = rbs_export_figure(r, &figs[i], fmt, width, dpi, path, &ferr[i]);
            if (s1 == RBS_OK && data)
                s1 = write_data(r, &figs[i], dir, inputs, &ferr[i]);
            if (s1 != RBS_OK) {
                rbs_error_prefix(&ferr[i], s1, "figure %s", figs[i].id);
                failed = 1;
            }
            fst[i] = s1;
        }
        for (size_t i = 0; i < n; i++) /* the first failure (not an unstarted figure) wins */
            if (fst[i] == RBS_OK)
                done++;
            else if (st == RBS_OK && fst[i] != RBS_EINTR) {
                st = fst[i];
                err = ferr[i];
            }
        if (st == RBS_OK && done < n)
            st = RBS_EINTR;
    }
    free(fst);
    free(ferr);
    free(figs);
    rbs_results_free(r);
    if (st == RBS_EINTR || (st == RBS_OK && stop)) {
        rbs_cli_errorf("figures: interrupted after %zu of %zu figures (those are complete; no partial file)", done, n);
        return 128 + (stop ? (int)stop : SIGINT);
    }
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        return rbs_cli_exit_code(st) == RBS_EXIT_USAGE && st != RBS_EIO ? RBS_EXIT_USAGE : RBS_EXIT_RUNTIME;
    }
    printf("wrote %zu figures to %s/\n", n, dir);
    return RBS_EXIT_OK;
}
