/* cmd_render.c — `rbsreport render DIR/results.json [--template NAME] [-o FILE] [--baseline BASE/results.json]
 * [--max-shift W] [--list]`: re-render the PDF report from results.json alone (no sweep). With --baseline
 * the results are compared with that baseline (rbs/compare.h, as `run --baseline` does), so the regressions
 * section and the nightly template show the regressions; the exit status stays 0 (the regressions are the
 * report's content here, `run` and `compare` exit 3). Default output DIR/report.pdf, written atomically
 * (rbs_file_write; "-o -" writes the PDF to standard output). The output path is checked before any work.
 * --list prints the pages and the outline (page of every section and figure) and writes nothing.
 * A report written into the results folder is made under that folder's lock (the one sweep and run take:
 * a render racing a sweep into the folder fails at once, exit 1, instead of leaving the old report beside
 * the new results). SIGINT/SIGTERM: caught from the start (results.json is read, then the command stops);
 * the report build sees the stop flag between figures; the command exits 128 + signal with no output
 * written and the lock released. */
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "rbs/cases.h"
#include "rbs/cli.h"
#include "rbs/compare.h"
#include "rbs/file.h"
#include "rbs/job.h"
#include "rbs/report.h"
#include "rbs/results.h"
#include "rbs/template.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport render DIR/results.json [--template NAME|FILE.tmpl] [-o FILE.pdf]\n"
               "         [--baseline BASE/results.json] [--max-shift W] [--list]\n"
               "  re-renders the report from results.json (default DIR/report.pdf; -o - standard output)\n"
               "  --baseline  compare with that baseline's results (as run --baseline DIR does): the regressions\n"
               "              section and the nightly template list the regressions\n"
               "  --max-shift event change that counts as a regression [rad/s] (default 10; with --baseline)\n"
               "  an existing FILE.pdf must be a regular file (or a link to one: its target is replaced)\n"
               "  --template  design-review, nightly, paper or a .tmpl file (default: the one in results.json)\n"
               "  --list      print pages, outline entries and placed figures (page, id, design and placed\n"
               "              width and height in pt), write nothing\n"
               "  SOURCE_DATE_EPOCH set: the date printed and stored (same results give the same bytes)\n"
               "exit status: 0 ok, 1 runtime or write failure, 2 usage or input error (also an output path that\n"
               "  is empty, a folder, a device, a FIFO or a socket)\n");
}

/* What a render reads before it builds: the results, the baseline and their comparison (with --baseline),
 * the template; and the info the build fills. */
typedef struct inputs {
    rbs_results *r, *base;
    rbs_compare cmp;
    int have_cmp;
    rbs_template *t;
    rbs_report_info *info;
} inputs;

static void inputs_release(inputs *io)
{
    if (io->have_cmp)
        rbs_compare_release(&io->cmp);
    rbs_results_free(io->base);
    rbs_results_free(io->r);
    free(io->t);
    free(io->info);
    memset(io, 0, sizeof *io);
}

/* Read everything into io (released by the caller in any case); RBS_EXIT_OK or the exit code (message
 * printed). */
static int read_inputs(const char *path, const char *base_path, double max_shift, const char *tmpl, inputs *io,
                       rbs_error *err)
{
    memset(io, 0, sizeof *io);
    int st = rbs_results_read(&io->r, path, err);
    if (st == RBS_OK && base_path) {
        st = rbs_results_read(&io->base, base_path, err);
        if (st == RBS_OK)
            st = rbs_compare_results(io->r, io->base, max_shift, &io->cmp, err);
        io->have_cmp = st == RBS_OK;
    }
    if (st != RBS_OK) {
        rbs_cli_error(err);
        return rbs_cli_exit_code(st);
    }
    io->t = malloc(sizeof *io->t);
    io->info = malloc(sizeof *io->info);
    if (!io->t || !io->info) {
        rbs_cli_errorf("render: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    const char *name = tmpl ? tmpl : io->r->template_name[0] ? io->r->template_name : "design-review";
    if (rbs_template_load(io->t, name, err) != RBS_OK) {
        rbs_cli_error(err);
        return RBS_EXIT_USAGE;
    }
    return RBS_EXIT_OK;
}

/* The results folder's lock (rbs_file_lock, the one sweep and run take) when the report goes into that
 * folder, so a render racing a sweep into it cannot leave the old report beside the new results: the
 * folder as named (the folder part of the results.json path, as `sweep -o` names it) and, when a link makes
 * its real path another lock file, that one too. A folder beside which no lock file can be created (a
 * read-only parent) cannot be a sweep's output either: nothing to exclude, no lock. */
typedef struct render_lock {
    char dir[2][RBS_FILE_PATH_MAX];
    int fd[2];
} render_lock;

static void render_unlock(render_lock *l)
{
    for (int i = 1; i >= 0; i--)
        rbs_file_unlock(l->dir[i], l->fd[i]);
    l->fd[0] = l->fd[1] = -1;
}

/* rbs_file_lock, where "no lock file possible there" (RBS_EINVAL) is no lock */
static int lock_if_possible(const char *dir, int *fd, rbs_error *err)
{
    const int st = rbs_file_lock(dir, fd, err);
    if (st != RBS_EINVAL)
        return st;
    rbs_error_clear(err);
    return RBS_OK;
}

static int render_lock_take(const char *in, const char *out_real, render_lock *l, rbs_error *err)
{
    l->fd[0] = l->fd[1] = -1;
    char named[RBS_FILE_PATH_MAX], odir[RBS_FILE_PATH_MAX];
    snprintf(named, sizeof named, "%s", in);
    char *sl = strrchr(named, '/');
    if (sl)
        sl[sl == named] = '\0'; /* "/results.json": the root */
    else
        named[0] = '\0';
    snprintf(odir, sizeof odir, "%s", out_real);
    sl = strrchr(odir, '/');
    if (sl)
        sl[sl == odir] = '\0';
    char *rin = realpath(named[0] ? named : ".", NULL), *rout = realpath(sl ? odir : ".", NULL);
    int st = RBS_OK;
    if (rin && rout && !strcmp(rin, rout) && strcmp(rin, "/")) {
        const char *b = strrchr(named, '/');
        b = b ? b + 1 : named;
        const int by_name = b[0] && strcmp(b, ".") && strcmp(b, "..");
        snprintf(l->dir[0], sizeof l->dir[0], "%s", by_name ? named : rin);
        snprintf(l->dir[1], sizeof l->dir[1], "%s", rin);
        st = lock_if_possible(l->dir[0], &l->fd[0], err);
        if (st == RBS_OK && by_name) {
            /* the real path's lock file (PARENT/.NAME.lock of the canonical path): another file? */
            char rl[RBS_FILE_PATH_MAX + 16];
            const char *rb = strrchr(rin, '/');
            snprintf(rl, sizeof rl, "%.*s/.%s.lock", (int)(rb - rin), rin, rb + 1);
            struct stat s0, s1;
            const int same_file = l->fd[0] >= 0 && fstat(l->fd[0], &s0) == 0 && stat(rl, &s1) == 0 &&
                                  s0.st_dev == s1.st_dev && s0.st_ino == s1.st_ino;
            if (!same_file)
                st = lock_if_possible(l->dir[1], &l->fd[1], err);
        }
    }
    free(rin);
    free(rout);
    if (st != RBS_OK)
        render_unlock(l);
    return st;
}

int rbs_cmd_render(int argc, char **argv)
{
    static const struct option lo[] = {{"template", required_argument, 0, 't'}, {"list", no_argument, 0, 'l'},
                                       {"baseline", required_argument, 0, 'b'}, {"max-shift", required_argument, 0, 'm'},
                                       {"help", no_argument, 0, 'h'},           {"threads", required_argument, 0, 'j'},
                                       {0, 0, 0, 0}};
    const char *tmpl = NULL, *out = NULL, *base_path = NULL;
    unsigned threads = 0;
    double max_shift = RBS_COMPARE_DEFAULT_SHIFT;
    int list = 0, c, idx;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":ho:t:", lo, &idx)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return RBS_EXIT_OK;
        }
        if (c == 'm' && (rbs_cli_double("--max-shift", optarg, &max_shift) != RBS_OK || !(max_shift >= 0.0))) {
            if (!(max_shift >= 0.0))
                rbs_cli_errorf("render: --max-shift %g: allowed >= 0 rad/s", max_shift);
            return RBS_EXIT_USAGE;
        }
        if (c == 'j') {
            if (rbs_cli_threads(optarg, &threads) != RBS_OK)
                return RBS_EXIT_USAGE;
            continue;
        }
        if (c == 't')
            tmpl = optarg;
        else if (c == 'o')
            out = optarg;
        else if (c == 'l')
            list = 1;
        else if (c == 'b')
            base_path = optarg;
        else if (c != 'm')
            return rbs_cli_option_error("render", c, rbs_cli_bad_option(c, argc, argv), usage);
    }
    const char *in = argc - optind == 1 ? argv[optind] : NULL;
    if (!in) {
        rbs_cli_errorf("render: exactly one results.json expected (given %d)", argc - optind);
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    rbs_error err;
    rbs_error_clear(&err);
    char path[RBS_FILE_PATH_MAX];
    if (out)
        snprintf(path, sizeof path, "%s", out);
    else
        rbs_cli_sibling(in, "report.pdf", path, sizeof path);
    char real[RBS_FILE_PATH_MAX];
    if (!list && rbs_file_check_output(path, 1, real, &err) != RBS_OK) {
        rbs_cli_error(&err);
        return RBS_EXIT_USAGE;
    }
    /* a report written into the results folder: its lock, taken before results.json is read (a sweep
     * swapping the folder in between would get the old report beside its new results). Reading writes
     * nothing, but the lock file must not be left: a signal is caught from here on (read, then exit) */
    volatile sig_atomic_t stop = 0;
    rbs_job_install_signals(&stop);
    render_lock lk = {.fd = {-1, -1}};
    if (!list && strcmp(real, "-") && render_lock_take(in, real, &lk, &err) != RBS_OK) {
        rbs_cli_error(&err);
        return rbs_cli_exit_code(err.status);
    }
    inputs io;
    int code = read_inputs(in, base_path, max_shift, tmpl, &io, &err);
    if (code == RBS_EXIT_OK && stop)
        rbs_cli_errorf("render: interrupted; nothing was written"), code = 128 + (int)stop;
    if (code != RBS_EXIT_OK) {
        inputs_release(&io);
        render_unlock(&lk);
        return code;
    }
    if (!list) { /* the report may not replace what it is made from */
        char in_bin[RBS_FILE_PATH_MAX], base_bin[RBS_FILE_PATH_MAX] = "";
        rbs_cli_sidecar(in, in_bin, sizeof in_bin);
        if (base_path)
            rbs_cli_sidecar(base_path, base_bin, sizeof base_bin);
        const char *ins[] = {in, in_bin, base_path, base_bin, io.t->path};
        if (rbs_file_check_not_input(path, ins, 5, &err) != RBS_OK) {
            rbs_cli_error(&err);
            inputs_release(&io);
            render_unlock(&lk);
            return RBS_EXIT_USAGE;
        }
    }
    rbs_results *r = io.r;
    rbs_template *t = io.t;
    rbs_report_info *info = io.info;
    int st;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    unsigned char *pdf = NULL;
    size_t len = 0;
    rbs_report_extra ex = {.cancel = (volatile const int *)&stop, .compare = io.have_cmp ? &io.cmp : NULL,
                           .baseline = io.base, .baseline_label = base_path, .threads = threads};
    /* a variant's review cases: cases.json beside its results.json (as run wrote them) */
    rbs_case_row *cases = NULL;
    {
        char cp[4200], cv[128];
        const char *slash = strrchr(in, '/');
        snprintf(cp, sizeof cp, "%.*scases.json", slash ? (int)(slash - in + 1) : 0, in);
        rbs_error ce;
        rbs_error_clear(&ce);
        if (!r->case_name[0] && access(cp, F_OK) == 0) {
            if (rbs_cases_read(cp, &cases, &ex.n_cases, cv, sizeof cv, &ce) != RBS_OK)
                rbs_cli_errorf("render: warning: %s (the report shows no case matrix)", ce.msg);
            else if (strcmp(cv, r->variant_name)) {
                rbs_cli_errorf("render: warning: %s is of variant %s, not %s (the report shows no case matrix)", cp, cv,
                               r->variant_name);
                free(cases);
                cases = NULL;
                ex.n_cases = 0;
            }
            ex.cases = cases;
            /* each case's results, for the overlays and its criterion table (row 0 is these results) */
            for (size_t i = 0; cases && i < ex.n_cases; i++) {
                if (i == 0 || !cases[i].ok || !cases[i].results[0]) {
                    cases[i].res = i == 0 ? r : NULL;
                    continue;
                }
                char rp[4800];
                snprintf(rp, sizeof rp, "%.*s%s", slash ? (int)(slash - in + 1) : 0, in, cases[i].results);
                rbs_error_clear(&ce);
                if (rbs_results_read(&cases[i].res, rp, &ce) != RBS_OK) {
                    rbs_cli_errorf("render: warning: case %s: %s (left out of the overlays)", cases[i].c.name, ce.msg);
                    cases[i].res = NULL;
                } else
                    cases[i].res_owned = 1;
            }
        }
    }
    st = rbs_report_build(r, t, &ex, &pdf, &len, info, &err);
    for (size_t i = 0; cases && i < ex.n_cases; i++)
        if (cases[i].res_owned)
            rbs_results_free(cases[i].res);
    free(cases);
    if (st == RBS_OK && stop)
        st = rbs_error_set(&err, RBS_EINTR, "interrupted");
    if (st == RBS_OK && !list)
        st = rbs_file_write(path, pdf, len, &err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    free(pdf);
    if (st == RBS_EINTR) {
        rbs_cli_errorf("render: interrupted; nothing was written");
        inputs_release(&io);
        render_unlock(&lk);
        return 128 + (stop ? (int)stop : SIGINT);
    }
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        inputs_release(&io);
        render_unlock(&lk);
        return st == RBS_EINVAL || st == RBS_EPARSE ? RBS_EXIT_USAGE : RBS_EXIT_RUNTIME; /* write failures: 1 */
    }
    double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (list) {
        printf("pages\t%zu\nfigures\t%zu\n", info->pages, info->n_figures);
        for (size_t i = 0; i < info->n_outline; i++)
            printf("outline\t%zu\t%d\t%s\n", info->outline[i].page, info->outline[i].level, info->outline[i].title);
        for (size_t i = 0; i < info->n_placed; i++)
            printf("figure\t%zu\t%s\t%.1f\t%.1f\t%.1f\t%.1f\n", info->placed[i].page, info->placed[i].id,
                   info->placed[i].design_w, info->placed[i].design_h, info->placed[i].w, info->placed[i].h);
        /* issue 23: text blocks wider than their box (0: every one fits) and the first */
        printf("text_overflow\t%zu\t%s\n", info->text_overflow, info->text_overflow_first);
    } else
        fprintf(strcmp(path, "-") ? stdout : stderr, "wrote %s (%zu pages, %zu figures, %.1f MB, template %s, %.1f s)\n", path, info->pages,
               info->n_figures, (double)len / 1e6, t->name, secs);
    if (info->text_overflow && !list)
        fprintf(stderr, "render: warning: %zu text block%s wider than %s box; the first: %s\n", info->text_overflow,
                info->text_overflow == 1 ? "" : "s", info->text_overflow == 1 ? "its" : "their",
                info->text_overflow_first);
    inputs_release(&io);
    render_unlock(&lk);
    return RBS_EXIT_OK;
}
