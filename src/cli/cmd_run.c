/* cmd_run.c — `rbsreport run VARIANT.ini... [-o DIR] [--template NAME] [--baseline DIR] [--force]`: the main
 * job. First every check that needs no sweep: the options (-o not empty, --baseline an existing folder
 * other than -o), the template, every variant and the size of its sweep, no two variants with the same
 * [variant] name, the output folders (their locks: a second run into DIR fails at once). Then for each
 * variant: sweep both methods (or reuse DIR/<name>/ when its cache-key.txt matches — the cache), compare
 * with the baseline when one is given, render the report; results.json, CSVs and report.pdf are built in a
 * temporary folder beside DIR/<name>/ and swapped into place as a whole. Then DIR/index.pdf with one row
 * per variant. A variant that fails is a row with its error and the others still run; the index is
 * written when at least one variant succeeded, so a run whose inputs are all invalid leaves the output
 * folder untouched. A variant without a baseline is a warning ("new variant, no baseline"); a baseline that
 * cannot be read is a warning too, the variant's results and report are kept and the exit code is 2. No
 * output of the run may be one of its inputs (check_not_inputs, before any work).
 * Exit code, the first that applies: 128+N interrupted by signal N; 2 a variant had an input error; 1 a
 * variant failed otherwise (runtime or write failure, folder locked); 3 a regression against the
 * baseline; 0. */
#include <getopt.h>
#include <omp.h>
#include <pthread.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rbs/cases.h"
#include "rbs/cli.h"
#include "rbs/compare.h"
#include "rbs/file.h"
#include "rbs/index.h"
#include "rbs/job.h"
#include "rbs/report.h"
#include "rbs/report_text.h"
#include "rbs/template.h"
#include "rbs/warnings.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport run VARIANT.ini... [-o DIR] [--template NAME] [--baseline DIR] [--max-shift W]\n"
               "         [--force] [sweep options: --method --mode --start --stop --step --revolutions --transient\n"
               "          --tolerance --threads --quiet --no-fast-path --no-early-exit --lyapunov-tolerance\n"
               "          --stiff-method]\n"
               "  writes DIR/<variant>/results.json, sweep-*.csv, report.pdf and DIR/index.pdf (default DIR: out);\n"
               "  each DIR/<variant>/ is replaced as a whole; a second run into DIR while one runs fails at once\n"
               "  --template NAME  design-review, nightly, paper or a .tmpl path (default: the variant's [report])\n"
               "  --baseline DIR   compare with DIR/<variant>/results.json and list each regression; exit 3 on\n"
               "                   one; a variant missing there is a warning (new variant, no baseline)\n"
               "  --max-shift W    event change that counts as a regression [rad/s] (default 10)\n"
               "  --force          sweep even when the cached results match\n"
               "exit status, the first that applies: 128+N interrupted by signal N; 2 a variant had an input\n"
               "  error or an unreadable baseline (its results and report are kept); 1 a variant failed otherwise\n"
               "  (runtime or write failure, output folder locked, standard output lost);\n"
               "  3 a regression against --baseline; 0 ok\n");
}

/* Line of `name =` in the [variant] section of ini (0 when the name is the file name's default). */
static int name_line(const char *ini)
{
    char *buf = NULL;
    size_t len = 0;
    if (rbs_file_read(ini, RBS_FILE_INPUT_MAX, &buf, &len, NULL) != RBS_OK)
        return 0;
    int line = 0, found = 0, in_variant = 0;
    for (char *p = buf; p && *p && !found;) {
        line++;
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '[')
            in_variant = !strncmp(p, "[variant]", 9);
        else if (in_variant && !strncmp(p, "name", 4)) {
            const char *q = p + 4;
            while (*q == ' ' || *q == '\t')
                q++;
            found = *q == '=';
        }
        p = nl ? nl + 1 : NULL;
    }
    free(buf);
    return found ? line : 0;
}

static int same_folder(const char *a, const char *b)
{
    char *ra = realpath(a, NULL), *rb = realpath(b, NULL);
    int same = ra && rb ? !strcmp(ra, rb) : !strcmp(a, b);
    free(ra);
    free(rb);
    return same;
}

/* Checks of the options before any work; 0 when fine, else the exit code (message printed). */
static int check_options(const char *root, const char *baseline, const char *tmpl)
{
    if (!root[0]) {
        rbs_cli_errorf("run: -o: the output folder path is empty");
        return RBS_EXIT_USAGE;
    }
    if (!strcmp(root, "-")) {
        rbs_cli_errorf("run: -o -: a results folder cannot be standard output; give a folder");
        return RBS_EXIT_USAGE;
    }
    if (baseline) {
        struct stat sb;
        if (!baseline[0] || stat(baseline, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
            rbs_cli_errorf("run: --baseline \"%s\": no such folder (give the -o folder of an earlier run)", baseline);
            return RBS_EXIT_USAGE;
        }
        if (same_folder(baseline, root)) {
            rbs_cli_errorf("run: --baseline %s is the output folder -o %s: the run would compare with itself; give "
                           "the folder of an earlier run",
                           baseline, root);
            return RBS_EXIT_USAGE;
        }
    }
    if (tmpl) {
        rbs_template *t = malloc(sizeof *t);
        rbs_error err;
        rbs_error_clear(&err);
        int st = t ? rbs_template_load(t, tmpl, &err) : rbs_error_set(&err, RBS_ENOMEM, "out of memory");
        free(t);
        if (st != RBS_OK) {
            rbs_cli_errorf("run: --template: %s", err.msg);
            return rbs_cli_exit_code(st);
        }
    }
    return 0;
}

/* Render the report of r into the folder being built (rbs_report_render: the template of --template, else
 * the variant's [report] one, else design-review). */
static int render_report(const rbs_results *r, const char *tmpl, const rbs_file_set *set, const rbs_report_extra *ex,
                         rbs_error *err)
{
    char path[RBS_FILE_PATH_MAX + 64];
    rbs_file_set_path(set, "report.pdf", path, sizeof path);
    return rbs_report_render(r, tmpl, path, ex, err);
}

typedef struct run_state {
    const char *root, *tmpl, *baseline;
    double max_shift;
    rbs_buf warnings, regressions;
    int worst_input, worst_runtime, n_regressed, interrupted;
    /* issue 23: regressions in total and per variant / case ("pump-default: 2; pump-default/worn-seal: 1") */
    size_t n_reg_total;
    rbs_buf per_case;
} run_state;

/* Count n regressions of label (and its case, NULL for the variant as written) in the run's totals. */
static void count_regressions(run_state *rs, const char *label, const char *case_name, const char *what, size_t n)
{
    if (!n)
        return;
    rs->n_reg_total += n;
    rbs_buf_printf(&rs->per_case, "%s%s%s%s%s: %zu", rs->per_case.len ? "; " : "", label, case_name ? "/" : "",
                   case_name ? case_name : "", what, n);
}

static void case_rows_free(rbs_case_row *rows, size_t n)
{
    for (size_t i = 0; rows && i < n; i++)
        if (rows[i].res_owned)
            rbs_results_free(rows[i].res);
    free(rows);
}

/* A case row's verdict per method and tightest criterion, from its results. */
static void case_row_verdict(rbs_case_row *cr, const rbs_results *r)
{
    static const rbs_method_result none; /* a method the results do not list: present 0 */
    for (int m = 0; m < RBS_NMETHODS; m++) { /* by id */
        const rbs_method_result *mr = rbs_results_method(r, m) ? rbs_results_method(r, m) : &none;
        cr->verdict[m] = mr->present && mr->criteria.given ? (mr->criteria.pass ? 1 : 0) : -1;
        cr->headroom[m] = NAN;
        cr->tightest[m][0] = '\0';
        double head;
        char brief[128];
        if (rbs_report_text_tightest(r, m, &head, brief, sizeof brief) >= 0) {
            cr->headroom[m] = head;
            snprintf(cr->tightest[m], sizeof cr->tightest[m], "%s", brief);
        }
        cr->critical[m] = mr->present ? mr->events[RBS_EV_CRITICAL].value : NAN;
        cr->linear_critical[m] = mr->present ? mr->linear_critical : NAN;
        cr->loss[m] = mr->present && mr->floquet.computed ? mr->floquet.ev.value : NAN;
        cr->seal_k_rated[m] = NAN;
        double best = INFINITY;
        for (size_t i = 0; mr->present && r->operating.given && i < mr->n_speeds; i++) {
            const double d = fabs(mr->speeds[i].speed - r->operating.rated);
            if (d < best && isfinite(mr->speeds[i].lin_seal[0])) {
                best = d;
                cr->seal_k_rated[m] = mr->speeds[i].lin_seal[0];
            }
        }
    }
    for (size_t q = 0; q < cr->c.n; q++)
        cr->informative |= !strcmp(cr->c.over[q].key, "seal.model") && !strcmp(cr->c.over[q].value, "none");
    cr->informative |= cr->c.sens_input != 0; /* a sensitivity case informs, it is not a service case */
}

/* A case swept ahead of its report (run_cases sweeps the cases side by side, one thread each): its set being
 * built, the sweep's status, results and message. */
typedef struct presweep {
    rbs_file_set set;
    int begun, st, cached;
    unsigned reused; /* the methods whose sweep was copied (rbs_job_args.reused) */
    int rendered, render_st; /* the report made beside the other cases' sweeps (no baseline): its status */
    rbs_error render_err;
    int left;                          /* a case swept as one job per method: the jobs not done yet */
    rbs_results *parts[RBS_NMETHODS];  /* and their results until it is assembled */
    rbs_results *r;
    rbs_error err;
    char dir[4096];
} presweep;

static int run_variant(run_state *rs, const char *ini, const rbs_job_args *base_args, rbs_index_row *row,
                       const char *case_name, rbs_case_row *cases_out, presweep *pre, rbs_error *err);

/* Sweep the cases with overrides side by side (doc/method.md §8.1): each case is an independent job, so on
 * nt threads nt jobs run at once with one thread each (a sweep's two methods finish at different times; two
 * jobs keep both cores busy). Issue 24: a case whose methods are all swept runs as one job per method (the
 * smaller jobs leave less idle time at the end; a method's sweep reads nothing of the other's), assembled by
 * the job that finishes the case, which then renders its report (without a baseline) while other jobs sweep.
 * Their sets are begun here in order and committed later in order, and every file is the same whichever
 * thread makes it when, so the outputs are those of one case after the other. Not under MPI (the MPI driver
 * spreads each case's sweep over the ranks instead). */
#ifndef RBS_HAVE_MPI
/* A case is swept as one job per method (rbs_job_sweep_method, assembled by rbs_job_assemble) when two or
 * more of its methods are swept and it cannot be read from the cache (--force, or no cache key yet); else as
 * one job (rbs_job_sweep). */
static int split_case(const rbs_job_args *a, const presweep *p, const rbs_method_result *const reuse[RBS_NMETHODS])
{
    char key[4200];
    snprintf(key, sizeof key, "%s/cache-key.txt", p->dir);
    if (a->use_cache && !a->force && access(key, F_OK) == 0)
        return 0;
    int n = 0;
    for (int m = 0; m < RBS_NMETHODS; m++)
        n += (a->method < 0 || a->method == m) && !reuse[m];
    return n >= 2;
}

/* Case i's job: its whole sweep (m < 0) or method m's part; the job that completes the case assembles it
 * (when split) and, without a baseline, renders its report at once on its thread (issue 24): the cases'
 * reports fill the threads while others sweep instead of following them one by one; each is its own file,
 * its bytes do not depend on when it is made. */
static void presweep_job(const char *ini, const rbs_job_args *a, const rbs_variant_case *c, presweep *p,
                         const rbs_method_result *const reuse[RBS_NMETHODS], int m, const char *tmpl,
                         int early_report)
{
    rbs_job_args ca = *a;
    ca.threads = 1;
    ca.quiet = 1; /* no progress bars from several jobs at once */
    ca.case_name = c->name;
    ca.outdir = p->dir;
    ca.set = &p->set;
    for (int k = 0; k < RBS_NMETHODS; k++)
        ca.reuse[k] = reuse[k];
    ca.reused = &p->reused;
    if (m >= 0) {
        rbs_error e;
        rbs_error_clear(&e);
        const int s = rbs_job_sweep_method(ini, &ca, m, &p->parts[m], &e);
        int left, fail;
#pragma omp critical(rbs_presweep_case)
        {
            if (s != RBS_OK && p->st == RBS_OK) { /* the case's first failure */
                p->st = s;
                p->err = e;
            }
            left = --p->left;
            fail = p->st != RBS_OK;
        }
        if (left > 0)
            return;
        if (fail) {
            for (int k = 0; k < RBS_NMETHODS; k++) {
                rbs_results_free(p->parts[k]);
                p->parts[k] = NULL;
            }
            return;
        }
        p->st = rbs_job_assemble(ini, &ca, p->parts, &p->r, &p->err);
    } else {
        char out[4096];
        p->st = rbs_job_sweep(ini, &ca, &p->r, out, sizeof out, &p->cached, &p->err);
    }
    if (p->st == RBS_OK && early_report) {
        rbs_report_extra ex = {.cancel = (volatile const int *)a->cancel, .threads = 1};
        rbs_error_clear(&p->render_err);
        p->render_st = render_report(p->r, tmpl, &p->set, &ex, &p->render_err);
        p->rendered = 1;
    }
}

static void presweep_cases(const run_state *rs, const char *ini, const rbs_job_args *a, const char *vname,
                           const rbs_variant_case *list, size_t nc, const rbs_method_result *(*reuse)[RBS_NMETHODS],
                           presweep *pre)
{
    /* the jobs: (case, method) of each split case, traditional first (it is mostly the longer part), or
     * (case, -1) */
    size_t nj = 0;
    struct { size_t i; int m; } *jobs = malloc((nc * RBS_NMETHODS + 1) * sizeof *jobs);
    for (size_t i = 0; i < nc; i++) {
        pre[i].st = RBS_OK;
        if (list[i].n == 0)
            continue;
        snprintf(pre[i].dir, sizeof pre[i].dir, "%s/%s/cases/%s", rs->root, vname, list[i].name);
        rbs_error_clear(&pre[i].err);
        pre[i].st = rbs_file_mkdir_p(pre[i].dir, &pre[i].err);
        if (pre[i].st == RBS_OK)
            pre[i].st = rbs_file_set_begin(&pre[i].set, pre[i].dir, &pre[i].err);
        pre[i].begun = pre[i].st == RBS_OK;
        if (!pre[i].begun || !jobs)
            continue;
        if (split_case(a, &pre[i], reuse[i])) {
            for (int k = RBS_NMETHODS - 1; k >= 0; k--) /* RBS_METHOD_TRAD is 0: the last one taken first */
                if ((a->method < 0 || a->method == k) && !reuse[i][k]) {
                    jobs[nj].i = i;
                    jobs[nj++].m = k;
                    pre[i].left++;
                }
        } else {
            jobs[nj].i = i;
            jobs[nj++].m = -1;
        }
    }
    if (!jobs) {
        for (size_t i = 0; i < nc; i++)
            if (pre[i].begun) {
                rbs_file_set_abort(&pre[i].set);
                pre[i].begun = 0;
                pre[i].st = rbs_error_set(&pre[i].err, RBS_ENOMEM, "out of memory");
            }
        return;
    }
    const int nt = a->threads ? (int)a->threads : omp_get_max_threads();
    const char *tmpl = rs->tmpl;
    const int early_report = !rs->baseline; /* a case compared with a baseline is reported in order, later */
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) default(none) \
    shared(pre, list, a, ini, reuse, tmpl, early_report, jobs, nj)
    for (size_t j = 0; j < nj; j++) {
        const size_t i = jobs[j].i;
        presweep_job(ini, a, &list[i], &pre[i], reuse[i], jobs[j].m, tmpl, early_report);
    }
    free(jobs);
}
#endif

/* Which method sweeps of the cases are those of the variant as written (issue 24, doc/method.md §8.1): case i's
 * method m is reuse[i][m] = &r->methods[m] when the variant as written was swept in this run (not read from
 * the cache), its results are conclusive, and the case's rbs_job_method_key for m is the variant's (the case
 * overrides only keys m does not read: sens-tau0-lo/-hi for vp); NULL otherwise (swept). Not under MPI. */
static void reuse_plan(const rbs_job_args *a, const rbs_index_row *base_row, const rbs_results *r,
                       const rbs_variant_case *list, size_t nc, const rbs_method_result *(*reuse)[RBS_NMETHODS])
{
#ifdef RBS_HAVE_MPI
    (void)a, (void)base_row, (void)r, (void)list, (void)nc, (void)reuse;
#else
    if (base_row->cached || !rbs_warnings_conclusive(r, NULL, 0, NULL, NULL))
        return;
    char *k0 = malloc(2 * RBS_JOB_METHOD_KEY_MAX), *k1 = k0 ? k0 + RBS_JOB_METHOD_KEY_MAX : NULL;
    for (int m = 0; k0 && m < RBS_NMETHODS; m++) {
        if (!r->methods[m].present || (a->method >= 0 && a->method != m) ||
            !rbs_job_method_key(NULL, m, k0, RBS_JOB_METHOD_KEY_MAX))
            continue;
        for (size_t i = 0; i < nc; i++)
            if (list[i].n > 0 && rbs_job_method_key(&list[i], m, k1, RBS_JOB_METHOD_KEY_MAX) && !strcmp(k0, k1))
                reuse[i][m] = &r->methods[m];
    }
    free(k0);
#endif
}

/* The review cases of a variant whose sweep r is done (doc/method.md §8.1): the variant as written is row 0
 * (named by a case without overrides, such as api610's as-new, else "as-written"); every case with overrides
 * is swept and reported into DIR/<name>/cases/<case>/; a case that fails is a row with its error and the
 * others still run. *rows (malloc'ed, caller frees) and *n: none when the variant has no cases. Returns
 * RBS_OK, RBS_EINTR when interrupted, RBS_ENOMEM. */
static int run_cases(run_state *rs, const char *ini, const rbs_job_args *a, const rbs_index_row *base_row,
                     const rbs_results *r, rbs_case_row **rows_out, size_t *n_out, rbs_error *err)
{
    *rows_out = NULL;
    *n_out = 0;
    rbs_variant_case *list = calloc(RBS_MAX_CASES, sizeof *list);
    if (!list)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for the cases of %s", ini);
    const size_t nc = rbs_job_variant_cases(ini, list, RBS_MAX_CASES);
    if (nc == 0) {
        free(list);
        return RBS_OK;
    }
    rbs_case_row *rows = calloc(nc + 1, sizeof *rows);
    if (!rows) {
        free(list);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for the cases of %s", ini);
    }
    size_t n = 0;
    int st = RBS_OK;
    rows[0].ok = 1;
    snprintf(rows[0].c.name, sizeof rows[0].c.name, "as-written");
    snprintf(rows[0].c.note, sizeof rows[0].c.note, "the variant as written");
    for (size_t i = 0; i < nc; i++)
        if (list[i].n == 0) { /* the variant as written under the case's name */
            rows[0].c = list[i];
            break;
        }
    snprintf(rows[0].results, sizeof rows[0].results, "results.json");
    case_row_verdict(&rows[0], r);
    rows[0].res = (rbs_results *)r; /* borrowed: the variant's own results */
    n++;
    size_t k = 0, nk = 0;
    for (size_t i = 0; i < nc; i++)
        nk += list[i].n > 0;
    const rbs_method_result *(*reuse)[RBS_NMETHODS] = calloc(nc, sizeof *reuse);
    if (!reuse) {
        free(list);
        free(rows);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for the cases of %s", ini);
    }
    reuse_plan(a, base_row, r, list, nc, reuse);
    presweep *pre = NULL;
#ifndef RBS_HAVE_MPI
    if (nk > 1 && (a->threads ? a->threads : (unsigned)omp_get_max_threads()) > 1) {
        pre = calloc(nc, sizeof *pre);
        if (pre) {
            if (!a->quiet)
                fprintf(stderr, "rbsreport: %s: sweeping %zu cases side by side\n", base_row->name, nk);
            presweep_cases(rs, ini, a, base_row->name, list, nc, reuse, pre);
        }
    }
#endif
    for (size_t i = 0; i < nc && st != RBS_EINTR; i++) {
        if (list[i].n == 0)
            continue;
        rbs_case_row *cr = &rows[n++];
        cr->c = list[i];
        if (!a->quiet)
            fprintf(stderr, "rbsreport: %s: case %s (%zu of %zu)\n", base_row->name, list[i].name, ++k, nk);
        rbs_index_row crow = *base_row;
        rbs_error e2;
        rbs_error_clear(&e2);
        rbs_job_args ca = *a; /* a case swept here (not side by side): its reused sweeps as well */
        for (int m = 0; m < RBS_NMETHODS; m++)
            ca.reuse[m] = reuse[i][m];
        const int cs = run_variant(rs, ini, &ca, &crow, list[i].name, cr, pre ? &pre[i] : NULL, &e2);
        if (cs == RBS_OK) {
            cr->ok = 1;
            snprintf(cr->results, sizeof cr->results, "cases/%s/results.json", list[i].name);
        } else {
            snprintf(cr->error, sizeof cr->error, "%s", e2.msg);
            if (cs == RBS_EINTR)
                st = rbs_error_set(err, RBS_EINTR, "interrupted");
            else {
                rbs_cli_errorf("%s: case %s: %s", ini, list[i].name, e2.msg);
                if (rbs_cli_exit_code(cs) == RBS_EXIT_USAGE)
                    rs->worst_input = 1;
                else
                    rs->worst_runtime = 1;
            }
        }
    }
    for (size_t i = 0; pre && i < nc; i++) { /* what an interruption left unreported */
        rbs_results_free(pre[i].r);
        if (pre[i].begun)
            rbs_file_set_abort(&pre[i].set);
    }
    free(pre);
    free(reuse);
    free(list);
    if (st != RBS_OK) {
        case_rows_free(rows, n);
        return st;
    }
    *rows_out = rows;
    *n_out = n;
    return RBS_OK;
}

/* After the variant's set is in place: DIR/<name>/cases.json and the design verdict per method on the
 * terminal. */
static int cases_finish(run_state *rs, rbs_index_row *row, const rbs_case_row *rows, size_t n, rbs_error *err)
{
    char path[4300];
    snprintf(path, sizeof path, "%s/%s/cases.json", rs->root, row->name);
    const int st = rbs_cases_write(path, row->name, rows, n, err);
    if (st != RBS_OK)
        return st;
    printf("%s\n", path);
    if (rs->baseline) { /* the baseline's case matrix, case by case */
        char bp[4300];
        snprintf(bp, sizeof bp, "%s/%s/cases.json", rs->baseline, row->name);
        rbs_case_row *base = NULL;
        size_t nb = 0, nreg = 0;
        char bv[128], *text = NULL;
        rbs_error e2;
        rbs_error_clear(&e2);
        if (access(bp, F_OK) != 0) {
            rbs_buf_printf(&rs->warnings, "rbsreport: warning: %s: no case matrix in the baseline (%s)\n", row->name, bp);
        } else if (rbs_cases_read(bp, &base, &nb, bv, sizeof bv, &e2) != RBS_OK) {
            rbs_buf_printf(&rs->warnings, "rbsreport: warning: %s: baseline cases not compared: %s\n", row->name, e2.msg);
            fprintf(stderr, "rbsreport: warning: %s: baseline cases not compared: %s\n", row->name, e2.msg);
        } else if (rbs_cases_compare(rows, n, base, nb, row->name, &text, &nreg, &e2) == RBS_OK) {
            if (nreg) {
                count_regressions(rs, row->name, NULL, " case matrix", nreg);
                rbs_buf_printf(&rs->regressions, "%s", text);
                if (!row->regression) /* counted once per variant */
                    rs->n_regressed++;
                row->regression = 1;
            }
            free(text);
        }
        free(base);
    }
    int gv = -1, gt = -1, pair[2]; /* the pair the report compares: vp, traditional */
    rbs_method_pair_ids(0, pair);
    const int dv = rbs_cases_design_verdict(rows, n, pair[0], &gv), dt = rbs_cases_design_verdict(rows, n, pair[1], &gt);
    snprintf(row->cases, sizeof row->cases, "design over %zu cases: %s %s%s%s%s, %s %s%s%s%s", n,
             rbs_method_info_of(pair[0])->short_title, dv > 0 ? "PASS" : dv == 0 ? "FAIL" : "—", gv >= 0 ? " (governing " : "", gv >= 0 ? rows[gv].c.name : "",
             gv >= 0 ? ")" : "", rbs_method_info_of(pair[1])->short_title, dt > 0 ? "PASS" : dt == 0 ? "FAIL" : "—", gt >= 0 ? " (governing " : "",
             gt >= 0 ? rows[gt].c.name : "", gt >= 0 ? ")" : "");
    for (size_t i = 0; i < n; i++) { /* each case's verdict, one line each (issue 23) */
        char vv[256], vt[256];
        const char *w[3] = {"FAIL", "PASS", "none"};
        for (int p = 0; p < 2; p++) {
            const int m = pair[p], v = rows[i].verdict[m];
            snprintf(p == 0 ? vv : vt, sizeof vv, "%s%s%s%s", rows[i].ok ? w[v > 0 ? 1 : v == 0 ? 0 : 2] : "not run",
                     rows[i].ok && rows[i].tightest[m][0] ? " (tightest: " : "", rows[i].ok ? rows[i].tightest[m] : "",
                     rows[i].ok && rows[i].tightest[m][0] ? ")" : "");
        }
        printf("%s: case %s%s: verdict %s %s, %s %s\n", row->name, rows[i].c.name,
               rows[i].informative ? " (informative)" : "", rbs_method_name(pair[0]), vv, rbs_method_name(pair[1]), vt);
    }
    for (int p = 0; p < 2; p++) {
        const int m = pair[p];
        int g = -1;
        const int v = rbs_cases_design_verdict(rows, n, m, &g);
        printf("%s: design verdict %s over %zu cases: %s%s%s\n", row->name, rbs_method_name(m), n,
               v > 0 ? "PASS" : v == 0 ? "FAIL" : "no verdict", g >= 0 ? ", governing case " : "",
               g >= 0 ? rows[g].c.name : "");
    }
    return RBS_OK;
}

/* The writing of a swept set beside its report (issue 24): rbs_job_write_set on a thread of its own, joined
 * before the set is committed or aborted; both only read the results. */
typedef struct set_writer {
    const rbs_file_set *set;
    const rbs_results *r;
    const char *key;
    int st, started;
    pthread_t th;
    rbs_error err;
} set_writer;

static void *set_writer_main(void *p)
{
    set_writer *w = p;
    w->st = rbs_job_write_set(w->set, w->r, w->key, &w->err);
    return NULL;
}

/* Start writing (on this thread when no thread can be made: the same files, in sequence). */
static void set_writer_start(set_writer *w, const rbs_file_set *set, const rbs_results *r, const char *key)
{
    w->set = set, w->r = r, w->key = key;
    w->st = RBS_OK;
    rbs_error_clear(&w->err);
    w->started = pthread_create(&w->th, NULL, set_writer_main, w) == 0;
    if (!w->started)
        set_writer_main(w);
}

/* Wait for the writer; its failure is the variant's unless one came first (*st already an error). */
static void set_writer_join(set_writer *w, int *st, rbs_error *err)
{
    if (w->started)
        pthread_join(w->th, NULL);
    w->started = 0;
    if (w->st != RBS_OK && *st == RBS_OK) {
        *st = w->st;
        if (err)
            *err = w->err;
    }
}

/* One variant, or one of its review cases (case_name non-NULL: into DIR/<variant>/cases/<case>/, compared
 * with the baseline's same case): sweep (or cache), compare, report, swap the set. Returns a library
 * status. */
static int run_variant(run_state *rs, const char *ini, const rbs_job_args *base_args, rbs_index_row *row,
                       const char *case_name, rbs_case_row *cases_out, presweep *pre, rbs_error *err)
{
    rbs_job_args a = *base_args;
    rbs_file_set set;
    char dir[4096], case_dir[4096], sub[200] = "";
    if (case_name)
        snprintf(sub, sizeof sub, "/cases/%s", case_name);
    a.case_name = case_name;
    snprintf(dir, sizeof dir, "%s/%s%s", rs->root, row->name, sub);
    snprintf(case_dir, sizeof case_dir, "%s", dir);
    if (case_name)
        a.outdir = case_dir; /* the case's folder: its cache key and results, not the variant's */
    rbs_results *r = NULL;
    int cached = 0, st;
    char dkey[RBS_JOB_KEY_MAX] = "";
    set_writer writer = {.started = 0, .st = RBS_OK};
    unsigned reused = 0;
    if (pre) { /* swept already (presweep_cases): take over its set and results */
        if (!pre->begun) {
            if (err)
                *err = pre->err;
            return pre->st;
        }
        set = pre->set;
        pre->begun = 0;
        r = pre->r;
        pre->r = NULL;
        cached = pre->cached;
        reused = pre->reused;
        st = pre->st;
        if (st != RBS_OK && err)
            *err = pre->err;
    } else {
        st = case_name ? rbs_file_mkdir_p(dir, err) : RBS_OK;
        if (st == RBS_OK)
            st = rbs_file_set_begin(&set, dir, err);
        if (st != RBS_OK)
            return st;
        a.set = &set;
        rbs_job_args sa = a; /* the set's writing deferred to beside the report (not the cases' sweeps) */
        sa.defer_key = dkey;
        sa.reused = &reused;
        st = rbs_job_sweep(ini, &sa, &r, dir, sizeof dir, &cached, err);
        if (st == RBS_OK && !cached)
            set_writer_start(&writer, &set, r, dkey);
    }
    rbs_compare cmp;
    int have_cmp = 0;
    rbs_results *old = NULL;
    char bp[4300] = "", base_error[sizeof err->msg] = "";
    if (st == RBS_OK) {
        snprintf(row->name, sizeof row->name, "%s", r->variant_name);
        row->cached = cached;
        if (!a.quiet)
            fprintf(stderr, "rbsreport: %s%s%s: %s\n", r->variant_name, case_name ? ": case " : "",
                    case_name ? case_name : "", cached ? "inputs unchanged, cached sweeps reused" : "swept");
        for (int m = 0; m < RBS_NMETHODS && !a.quiet; m++) /* issue 24: a method sweep copied, not swept */
            if (reused & (1u << m))
                fprintf(stderr, "rbsreport: %s: case %s: %s sweep reused from the variant as written (the case "
                                "overrides no input that method reads)\n",
                        r->variant_name, case_name ? case_name : "", rbs_method_name(m));
        if (rs->baseline) {
            snprintf(bp, sizeof bp, "%s/%s%s/results.json", rs->baseline, r->variant_name, sub);
            if (access(bp, F_OK) != 0) {
                rbs_buf_printf(&rs->warnings, "rbsreport: warning: %s: new variant, no baseline (%s does not exist)\n",
                               r->variant_name, bp);
                fprintf(stderr, "rbsreport: warning: %s: new variant, no baseline (%s does not exist)\n",
                        r->variant_name, bp);
            } else {
                st = rbs_results_read(&old, bp, err);
                if (st == RBS_OK)
                    st = rbs_compare_results(r, old, rs->max_shift, &cmp, err);
                if (st != RBS_OK && st != RBS_ENOMEM) {
                    /* the sweep is kept: a warning, the report without the comparison, exit 2 */
                    snprintf(base_error, sizeof base_error, "%s", err->msg);
                    rbs_buf_printf(&rs->warnings, "rbsreport: warning: %s: baseline not compared: %s\n",
                                   r->variant_name, base_error);
                    fprintf(stderr, "rbsreport: warning: %s: baseline not compared: %s\n", r->variant_name,
                            base_error);
                    rs->worst_input = 1;
                    rbs_results_free(old);
                    old = NULL;
                    rbs_error_clear(err);
                    st = RBS_OK;
                } else if (st == RBS_OK) {
                    have_cmp = 1;
                    row->regression = cmp.n_regressions > 0;
                    rs->n_regressed += row->regression;
                    count_regressions(rs, r->variant_name, case_name, "", cmp.n_regressions);
                    char *text = NULL;
                    if (rbs_compare_regressions_text(&cmp, r->variant_name, &text, NULL) == RBS_OK) {
                        rbs_buf_printf(&rs->regressions, "%s", text);
                        free(text);
                    }
                }
            }
        }
    }
    rbs_case_row *cases = NULL;
    size_t n_cases = 0;
    if (st == RBS_OK && !case_name) /* the review cases, before the variant's report that shows their matrix */
        st = run_cases(rs, ini, &a, row, r, &cases, &n_cases, err);
    if (st == RBS_OK && pre && pre->rendered) { /* made beside the sweeps (presweep_cases) */
        st = pre->render_st;
        if (st != RBS_OK && err)
            *err = pre->render_err;
    } else if (st == RBS_OK) {
        /* the baseline named by its results.json, as `render --baseline BASE/results.json` names it */
        rbs_report_extra ex = {.compare = have_cmp ? &cmp : NULL,
                               .baseline_label = have_cmp || base_error[0] ? bp : NULL,
                               .baseline_error = base_error[0] ? base_error : NULL,
                               .baseline = have_cmp ? old : NULL, .cancel = (volatile const int *)a.cancel,
                               .threads = a.threads, .cases = cases, .n_cases = n_cases};
        st = render_report(r, rs->tmpl, &set, &ex, err);
    }
    if (have_cmp)
        rbs_compare_release(&cmp);
    rbs_results_free(old);
    set_writer_join(&writer, &st, err); /* the set's files are whole before it is committed or aborted */
    if (st == RBS_OK) {
        /* a cached set keeps its results and CSVs (carried over); a new one replaces them all */
        const char *const *names;
        static const char *const report_only[] = {"report.pdf"};
        size_t nn = rbs_job_set_names(&names);
        st = cached ? rbs_file_set_commit(&set, report_only, 1, err) : rbs_file_set_commit(&set, names, nn, err);
    } else
        rbs_file_set_abort(&set);
    if (st == RBS_OK) {
        snprintf(row->report, sizeof row->report, "%s%s/report.pdf", r->variant_name, sub);
        printf("%s/report.pdf\n", dir);
        row->ok = 1;
        for (int m = 0; m < RBS_NMETHODS; m++) /* by id */
            for (int e = 0; e < RBS_NEVENTS; e++)
                row->events[m][e] = rbs_results_method(r, m) ? rbs_results_method(r, m)->events[e].value : NAN;
        rbs_index_row_verdict(row, r); /* the index needs no second read of results.json */
        if (!a.quiet && !case_name)
            rbs_job_print_events(r, stdout);
        if (n_cases)
            st = cases_finish(rs, row, cases, n_cases, err);
        fflush(stdout); /* each variant's lines as it finishes; a lost reader (EPIPE) stops nothing */
    }
    case_rows_free(cases, n_cases);
    if (st == RBS_OK && cases_out) {
        case_row_verdict(cases_out, r);
        cases_out->res = r; /* for the variant's report: overlays and the case's criterion table */
        cases_out->res_owned = 1;
        r = NULL;
    }
    rbs_results_free(r);
    return st;
}


static void fail_row(run_state *rs, rbs_index_row *row, const char *ini, int st, const char *msg)
{
    /* a variant error already starts with the file's name: do not print it twice */
    const size_t il = strlen(ini);
    if (!strncmp(msg, ini, il) && msg[il] == ':')
        rbs_cli_errorf("%s", msg);
    else
        rbs_cli_errorf("%s: %s", ini, msg);
    snprintf(row->error, sizeof row->error, "%s", msg);
    if (rbs_cli_exit_code(st) == RBS_EXIT_USAGE)
        rs->worst_input = 1;
    else
        rs->worst_runtime = 1;
}

/* The options of run into a and rs. Returns -1 to go on, else the exit code (help printed, usage error). */
static int parse_options(int argc, char **argv, rbs_job_args *a, run_state *rs)
{
    static const struct option lo[] = {
        RBS_JOB_LONG_OPTIONS,
        {"template", required_argument, 0, 't'}, {"baseline", required_argument, 0, 'b'},
        {"max-shift", required_argument, 0, 'm'}, {"force", no_argument, 0, 'f'},
        {"help", no_argument, 0, 'h'},         {0, 0, 0, 0}};
    int c, idx;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":ho:q", lo, &idx)) != -1) {
        switch (c) {
        case 1:
            if (rbs_job_parse_option(a, lo[idx].name, optarg ? optarg : "") < 0)
                return RBS_EXIT_USAGE;
            break;
        case 'o': rs->root = optarg; break;
        case 'q': a->quiet = 1; break;
        case 't': rs->tmpl = optarg; break;
        case 'b': rs->baseline = optarg; break;
        case 'f': a->force = 1; break;
        case 'm':
            if (rbs_cli_double("--max-shift", optarg, &rs->max_shift) != RBS_OK)
                return RBS_EXIT_USAGE;
            if (!(rs->max_shift >= 0.0)) {
                rbs_cli_errorf("run: --max-shift %g: allowed >= 0 rad/s", rs->max_shift);
                return RBS_EXIT_USAGE;
            }
            break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("run", c, rbs_cli_bad_option(c, argc, argv), usage);
        }
    }
    if (optind >= argc) {
        rbs_cli_errorf("run: at least one VARIANT.ini expected");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    return -1;
}

/* The variants of one run: their index rows, plans and folder locks. */
typedef struct run_batch {
    char **inis;
    size_t nv, n_planned;
    rbs_index_row *rows;
    rbs_job_plan *plans;
    int *locks, *planned;
    int root_lock;
} run_batch;

static int batch_alloc(run_batch *b, char **inis, size_t nv)
{
    *b = (run_batch){.inis = inis, .nv = nv, .root_lock = -1};
    b->rows = calloc(nv, sizeof *b->rows);
    b->plans = calloc(nv, sizeof *b->plans);
    b->locks = malloc(nv * sizeof *b->locks);
    b->planned = calloc(nv, sizeof *b->planned);
    return b->rows && b->plans && b->locks && b->planned;
}

static void batch_free(run_batch *b)
{
    free(b->rows), free(b->plans), free(b->locks), free(b->planned);
}

/* The folder locks taken so far released. */
static void batch_unlock(run_batch *b)
{
    for (size_t i = 0; i < b->nv; i++)
        if (b->planned[i])
            rbs_file_unlock(b->plans[i].outdir, b->locks[i]);
    rbs_file_unlock(NULL, b->root_lock);
}

/* Every variant checked before any sweep (a failing one is a row with its error), then no two with the same
 * [variant] name. Returns 0, or the exit code when two variants share a name. */
static int plan_variants(run_state *rs, run_batch *b, const rbs_job_args *a)
{
    for (size_t i = 0; i < b->nv; i++) {
        const char *ini = b->inis[i];
        rbs_index_row *row = &b->rows[i];
        b->locks[i] = -1;
        rbs_job_variant_name(ini, row->name, sizeof row->name);
        for (int m = 0; m < 2; m++)
            for (int e = 0; e < 4; e++)
                row->events[m][e] = NAN;
        rbs_error err;
        rbs_error_clear(&err);
        int st = rbs_job_check(ini, a, &b->plans[i], &err);
        if (st == RBS_OK && !rs->tmpl && b->plans[i].template_name[0]) {
            rbs_template *t = malloc(sizeof *t);
            st = t ? rbs_template_load(t, b->plans[i].template_name, &err)
                   : rbs_error_set(&err, RBS_ENOMEM, "out of memory");
            free(t);
        }
        if (st != RBS_OK) {
            fail_row(rs, row, ini, st, err.msg);
            continue;
        }
        snprintf(row->name, sizeof row->name, "%s", b->plans[i].name);
        b->planned[i] = 1;
        b->n_planned++;
    }
    for (size_t i = 0; i < b->nv; i++)
        for (size_t j = i + 1; j < b->nv; j++)
            if (b->planned[i] && b->planned[j] && !strcmp(b->plans[i].name, b->plans[j].name)) {
                const char *fi = b->inis[i], *fj = b->inis[j];
                const int li = name_line(fi), lj = name_line(fj);
                char a_at[64] = "", b_at[64] = "";
                if (li) snprintf(a_at, sizeof a_at, ":%d", li);
                if (lj) snprintf(b_at, sizeof b_at, ":%d", lj);
                rbs_cli_errorf("run: %s%s and %s%s have the same [variant] name \"%s\" (both would write %s/%s/): "
                               "give each variant its own name; nothing was run",
                               fi, a_at, fj, b_at, b->plans[i].name, rs->root, b->plans[i].name);
                return RBS_EXIT_USAGE;
            }
    return 0;
}

/* The file a template name resolves to ("" when it does not load). */
static void template_file(const char *name, char *out, size_t len)
{
    out[0] = '\0';
    rbs_template *t = name && name[0] ? malloc(sizeof *t) : NULL;
    if (t && rbs_template_load(t, name, NULL) == RBS_OK)
        snprintf(out, len, "%s", t->path);
    free(t);
}

/* Outputs never destroy inputs: no file the run writes (DIR/index.pdf, each DIR/<name>/ set and its lock)
 * is one of its inputs (every INI, samples table, template, baseline results.json and results.bin).
 * RBS_OK or RBS_EINVAL with the message naming both. */
static int check_not_inputs(const run_state *rs, const run_batch *b, rbs_error *err)
{
    enum { PER = 6, LEN = RBS_FILE_PATH_MAX + 300 };
    const size_t cap = PER * b->nv + 1;
    char (*paths)[LEN] = calloc(cap, sizeof *paths);
    const char **in = calloc(cap, sizeof *in);
    if (!paths || !in) {
        free(paths), free(in);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    size_t n = 0;
    template_file(rs->tmpl, paths[n++], LEN);
    for (size_t i = 0; i < b->nv; i++) {
        snprintf(paths[n++], LEN, "%s", b->inis[i]);
        if (!b->planned[i])
            continue;
        const rbs_job_plan *p = &b->plans[i];
        snprintf(paths[n++], LEN, "%s", p->samples_path);
        if (!rs->tmpl)
            template_file(p->template_name, paths[n++], LEN);
        if (rs->baseline) {
            snprintf(paths[n], LEN, "%s/%s/results.json", rs->baseline, p->name);
            rbs_cli_sidecar(paths[n], paths[n + 1], LEN);
            n += 2;
        }
    }
    for (size_t k = 0; k < n; k++)
        in[k] = paths[k];
    char ip[LEN];
    snprintf(ip, sizeof ip, "%s/index.pdf", rs->root);
    int st = rbs_file_check_not_input(ip, in, n, err);
    const char *const *names;
    const size_t nn = rbs_job_set_names(&names);
    for (size_t i = 0; i < b->nv && st == RBS_OK; i++)
        if (b->planned[i])
            st = rbs_file_set_check_not_input(b->plans[i].outdir, names, nn, in, n, err);
    free(paths);
    free(in);
    return st;
}

/* The output folders: they can be written and no other run holds them. Returns 0 or the exit code (the
 * locks taken released). */
static int lock_outputs(const run_state *rs, run_batch *b)
{
    rbs_error err;
    rbs_error_clear(&err);
    char ip[4200];
    snprintf(ip, sizeof ip, "%s/index.pdf", rs->root);
    char real[RBS_FILE_PATH_MAX];
    int st = check_not_inputs(rs, b, &err);
    if (st == RBS_OK)
        st = rbs_file_mkdir_p(rs->root, &err);
    if (st == RBS_OK)
        st = rbs_file_check_output(ip, 0, real, &err);
    if (st == RBS_OK)
        st = rbs_file_lock_folder(rs->root, &b->root_lock, &err);
    for (size_t i = 0; i < b->nv && st == RBS_OK; i++)
        if (b->planned[i]) {
            st = rbs_file_lock(b->plans[i].outdir, &b->locks[i], &err);
            if (st == RBS_OK)
                st = rbs_file_set_check(b->plans[i].outdir, &err);
        }
    if (st != RBS_OK) {
        rbs_cli_errorf("run: %s", err.msg);
        batch_unlock(b);
        return rbs_cli_exit_code(st);
    }
    return 0;
}

/* After the variants of an uninterrupted run: the index (when at least one variant produced a report: a run
 * whose every input is invalid writes nothing at all), the batch's warnings and regressions repeated, and
 * the exit code. */
static int finish_run(run_state *rs, const run_batch *b)
{
    size_t n_ok = 0;
    for (size_t i = 0; i < b->nv; i++)
        n_ok += (size_t)b->rows[i].ok;
    if (n_ok > 0) {
        rbs_error err;
        rbs_error_clear(&err);
        char ip[4200];
        snprintf(ip, sizeof ip, "%s/index.pdf", rs->root);
        int st = rbs_index_render(b->rows, b->nv, ip, &err);
        if (st != RBS_OK) {
            rbs_cli_error(&err);
            rs->worst_runtime = 1;
        } else {
            printf("%s\n", ip);
        }
    }
    char *w = rbs_buf_take(&rs->warnings, NULL), *g = rbs_buf_take(&rs->regressions, NULL);
    if (w && w[0] && b->nv > 1)
        fputs(w, stderr); /* repeated at the end of a batch, where it is read */
    if (g && g[0]) {
        fprintf(stderr, "rbsreport: regressions against the baseline %s (max shift %g rad/s):\n", rs->baseline,
                rs->max_shift);
        fputs(g, stderr);
    }
    free(w);
    free(g);
    if (rs->n_reg_total) { /* issue 23: the count per variant and case, and the total */
        char *pc = rbs_buf_take(&rs->per_case, NULL);
        rbs_cli_errorf("run: %zu regression%s in total (per variant and case: %s)", rs->n_reg_total,
                       rs->n_reg_total == 1 ? "" : "s", pc ? pc : "");
        free(pc);
    }
    int code = rs->worst_input ? RBS_EXIT_USAGE : rs->worst_runtime ? RBS_EXIT_RUNTIME : RBS_EXIT_OK;
    if (rs->n_regressed) {
        rbs_cli_errorf("run: %d variant(s) or case(s) regressed against the baseline %s", rs->n_regressed,
                       rs->baseline);
        if (code == RBS_EXIT_OK)
            code = RBS_EXIT_REGRESSION;
    }
    return code;
}

int rbs_cmd_run(int argc, char **argv)
{
    rbs_job_args a;
    rbs_job_args_default(&a);
    a.use_cache = 1;
    run_state rs = {.root = "out", .max_shift = RBS_COMPARE_DEFAULT_SHIFT};
    int code = parse_options(argc, argv, &a, &rs);
    if (code >= 0)
        return code;
    code = check_options(rs.root, rs.baseline, rs.tmpl);
    if (code)
        return code;
    run_batch b;
    if (!batch_alloc(&b, argv + optind, (size_t)(argc - optind))) {
        batch_free(&b);
        rbs_cli_errorf("run: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    a.outroot = rs.root;
    code = plan_variants(&rs, &b, &a);
    if (!code && b.n_planned)
        code = lock_outputs(&rs, &b);
    if (code) {
        batch_free(&b);
        return code;
    }
    volatile sig_atomic_t stop = 0;
    a.cancel = &stop;
    rbs_job_install_signals(&stop);
    for (size_t i = 0; i < b.nv && !rs.interrupted; i++) {
        if (!b.planned[i])
            continue;
        rbs_error err;
        rbs_error_clear(&err);
        int st = run_variant(&rs, b.inis[i], &a, &b.rows[i], NULL, NULL, NULL, &err);
        if (st != RBS_OK) {
            if (st == RBS_EINTR) {
                rs.interrupted = 1;
                snprintf(err.msg, sizeof err.msg, "interrupted");
            }
            fail_row(&rs, &b.rows[i], b.inis[i], st, err.msg);
        }
    }
    if (stop)
        rs.interrupted = 1; /* a signal after the last variant's checks: no index, exit 128 + signal */
    if (rs.interrupted) {
        rbs_cli_errorf("run: interrupted; finished reports were kept, no partial file was left");
        code = 128 + (stop ? (int)stop : SIGINT);
    } else {
        code = finish_run(&rs, &b);
    }
    if (stop && !rs.interrupted)
        code = 128 + (int)stop; /* a signal while the index was written: it is whole, the exit says so */
    rbs_buf_release(&rs.warnings);
    rbs_buf_release(&rs.regressions);
    rbs_buf_release(&rs.per_case);
    batch_unlock(&b);
    batch_free(&b);
    return code;
}
