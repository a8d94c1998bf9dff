/* cmd_simulate.c — `rbsreport simulate VARIANT.ini --speed OMEGA --method vp|traditional [...]`: one speed
 * from the static equilibrium; prints amplitudes, the equilibrium and the kept Poincaré points
 * (dimensionless, doc/method.md §2), or with --csv the kept time history. SIGINT/SIGTERM stop the integration
 * within about a millisecond (exit 128 + signal); a revolution over the work cap ends with outcome "stiff". */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/cli.h"
#include "rbs/integrator.h"
#include "rbs/job.h"
#include "rbs/results.h"
#include "rbs/rotor.h"
#include "rbs/sim.h"
#include "rbs/variant.h"

static void usage(FILE *f)
{
    char names[128];
    fprintf(f, "usage: rbsreport simulate VARIANT.ini --speed OMEGA --method %s\n"
               "                         [--revolutions N] [--transient N] [--tolerance TOL] [--json | --csv]\n"
               "  defaults for N, N, TOL come from the variant's [sweep] section\n"
               "  --no-early-exit  always discard the whole transient\n",
            rbs_cli_method_names(names, sizeof names, "|"));
}

/* the options after parsing */
typedef struct sim_args {
    double speed, tol;         /* NAN: not given */
    unsigned revs, trans;
    int have_revs, have_trans, json, csv, method, early;
} sim_args;

/* the options' ranges and combinations (after --speed and the variant count) */
static int check_args(const void *ctx)
{
    const sim_args *a = ctx;
    if (!isnan(a->tol) && !(a->tol > 0.0 && a->tol <= 1e-3)) {
        rbs_cli_errorf("simulate: --tolerance %g out of range, allowed 0 < TOL <= 1e-3", a->tol);
        return RBS_EXIT_USAGE;
    }
    if (a->have_revs && (a->revs < 2 || a->revs > 100000)) {
        rbs_cli_errorf("simulate: --revolutions %u out of range, allowed 2 .. 100000", a->revs);
        return RBS_EXIT_USAGE;
    }
    if (a->method < 0) {
        rbs_cli_errorf("simulate: --method is required (vp or traditional)");
        return RBS_EXIT_USAGE;
    }
    if (a->json && a->csv) {
        rbs_cli_errorf("simulate: --json and --csv exclude each other");
        return RBS_EXIT_USAGE;
    }
    return RBS_EXIT_OK;
}

/* The options of simulate into opt. Returns -1 to go on, else the exit code (help printed, usage error). */
static int parse_options(int argc, char **argv, sim_args *opt)
{
    static const struct option lo[] = {
        {"speed", required_argument, 0, 's'},     {"method", required_argument, 0, 'm'},
        {"revolutions", required_argument, 0, 'r'}, {"transient", required_argument, 0, 't'},
        {"tolerance", required_argument, 0, 'o'}, {"json", no_argument, 0, 'j'},
        {"csv", no_argument, 0, 'c'},             {"no-early-exit", no_argument, 0, 'E'},
        {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", lo, NULL)) != -1) {
        switch (c) {
        case 's': if (rbs_cli_speed("--speed", optarg, &opt->speed) != RBS_OK) return RBS_EXIT_USAGE; break;
        case 'o': if (rbs_cli_double("--tolerance", optarg, &opt->tol) != RBS_OK) return RBS_EXIT_USAGE; break;
        case 'r':
            if (rbs_cli_uint("--revolutions", optarg, &opt->revs) != RBS_OK) return RBS_EXIT_USAGE;
            opt->have_revs = 1;
            break;
        case 't':
            if (rbs_cli_uint("--transient", optarg, &opt->trans) != RBS_OK) return RBS_EXIT_USAGE;
            opt->have_trans = 1;
            break;
        case 'm':
            opt->method = rbs_method_parse(optarg);
            if (opt->method < 0) {
                char names[128];
                rbs_cli_errorf("simulate: --method \"%s\": allowed %s", optarg, rbs_cli_method_names(names, sizeof names, ", "));
                return RBS_EXIT_USAGE;
            }
            break;
        case 'j': opt->json = 1; break;
        case 'c': opt->csv = 1; break;
        case 'E': opt->early = 0; break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("simulate", c, rbs_cli_bad_option(c, argc, argv), usage);
        }
    }
    return -1;
}

/* What one simulated speed prints, in each of the three forms. */
typedef struct sim_out {
    const char *name;            /* the variant's */
    const rbs_sim_opts *o;
    const rbs_sim_result *res;
    const double *y0, *sc;       /* the equilibrium [SI] and the state scales */
    double speed, resid;         /* rad/s; equilibrium residual (share of the weight) */
    int method;
} sim_out;

/* --csv: the kept time history, one line per sample */
static void print_csv(const sim_out *so)
{
    const rbs_sim_result *res = so->res;
    printf("revolution,x1,y1,x2,y2,x1_dot,y1_dot,x2_dot,y2_dot\n");
    for (size_t i = 0; i < res->n_hist; i++) {
        const double *h = res->hist + RBS_NPC * i;
        printf("%.6f", (double)res->transient_used + (double)i / (double)so->o->history_spr);
        for (int q = 0; q < RBS_NPC; q++)
            printf(",%.10g", h[q]);
        printf("\n");
    }
}

/* --json: one object */
static void print_json(const sim_out *so)
{
    const rbs_sim_result *res = so->res;
    const double T = 2.0 * M_PI / so->speed;
    json_t *root = json_object();
    json_object_set_new(root, "speed", json_real(so->speed));
    json_object_set_new(root, "method", json_string(rbs_method_name(so->method)));
    json_object_set_new(root, "outcome", json_string(rbs_outcome_name(res->outcome)));
    if (res->outcome != RBS_OUTCOME_OK)
        json_object_set_new(root, "outcome_revolution", json_integer(res->outcome_rev));
    if (res->outcome == RBS_OUTCOME_STIFF) {
        json_object_set_new(root, "step_reached", json_real(res->step_reached));
        json_object_set_new(root, "step_reached_per_revolution", json_real(res->step_reached / T));
        json_object_set_new(root, "rhs_evaluations_in_revolution", json_real(res->rhs_in_rev));
    }
    static const char *nm[4] = {"x1", "y1", "x2", "y2"};
    json_t *a = json_object(), *e = json_object();
    for (int q = 0; q < 4; q++) {
        json_object_set_new(a, nm[q], json_real(res->amplitude[q]));
        json_object_set_new(e, nm[q], json_real(so->y0[q] / so->sc[q]));
    }
    json_object_set_new(root, "amplitude", a);
    json_object_set_new(root, "equilibrium", e);
    json_object_set_new(root, "equilibrium_residual", json_real(so->resid));
    json_t *p = json_array();
    for (size_t i = 0; i < res->n_poincare; i++) {
        json_t *pt = json_array();
        for (int q = 0; q < 4; q++)
            json_array_append_new(pt, json_real(res->poincare[RBS_NPC * i + (size_t)q]));
        json_array_append_new(p, pt);
    }
    json_object_set_new(root, "poincare", p);
    json_object_set_new(root, "transient_used", json_integer(res->transient_used));
    json_object_set_new(root, "clamped_share", json_real(res->clamped_share));
    json_object_set_new(root, "rhs_evaluations", json_integer((json_int_t)res->stats.nfev));
    json_object_set_new(root, "steps", json_integer((json_int_t)res->stats.naccept));
    char *s = json_dumps(root, JSON_INDENT(1) | JSON_REAL_PRECISION(12));
    if (s)
        puts(s);
    free(s);
    json_decref(root);
}

/* the default: a few lines of text */
static void print_text(const sim_out *so)
{
    const rbs_sim_result *res = so->res;
    const double *y0 = so->y0, *sc = so->sc;
    const double T = 2.0 * M_PI / so->speed;
    printf("%s, %s method, speed %g rad/s: outcome %s", so->name, rbs_method_name(so->method), so->speed,
           rbs_outcome_name(res->outcome));
    if (res->outcome != RBS_OUTCOME_OK)
        printf(" at revolution %u", res->outcome_rev);
    if (res->outcome == RBS_OUTCOME_STIFF)
        printf(" (step %.3g s = %.3g of a revolution after %.0f RHS evaluations in that revolution; the cap "
               "is %.0f)",
               res->step_reached, res->step_reached / T, res->rhs_in_rev, so->o->max_rhs_per_rev);
    printf("\nequilibrium x1 %.6f y1 %.6f x2 %.6f y2 %.6f (residual %.2g of weight)\n", y0[0] / sc[0], y0[1] / sc[1],
           y0[2] / sc[2], y0[3] / sc[3], so->resid);
    printf("amplitude   x1 %.6f y1 %.6f x2 %.6f y2 %.6f (half peak-to-peak, clearance units)\n", res->amplitude[0],
           res->amplitude[1], res->amplitude[2], res->amplitude[3]);
    double revs_run = res->outcome == RBS_OUTCOME_OK ? (double)res->revs_run /* integrated revolutions */
                                                     : fmax(1.0, (double)res->outcome_rev);
    printf("transient %u revolutions, kept %zu Poincare points, %lu steps, %.0f RHS evaluations per revolution\n",
           res->transient_used, res->n_poincare, res->stats.naccept, (double)res->stats.nfev / revs_run);
}

int rbs_cmd_simulate(int argc, char **argv)
{
    sim_args opt = {.speed = NAN, .tol = NAN, .method = -1, .early = 1};
    const int pe = parse_options(argc, argv, &opt);
    if (pe >= 0)
        return pe;
    rbs_variant v;
    const int ex = rbs_cli_speed_variant("simulate", argc, argv, optind, opt.speed, usage, check_args, &opt, &v);
    if (ex != RBS_EXIT_OK)
        return ex;
    rbs_error err;
    rbs_error_clear(&err);
    const double speed = opt.speed;
    const int method = opt.method;
    int st;
    rbs_sim_opts o;
    rbs_sim_opts_default(&o);
    o.revolutions = opt.have_revs ? opt.revs : v.sweep.revolutions;
    o.transient = opt.have_trans ? opt.trans : v.sweep.transient;
    o.tolerance = isnan(opt.tol) ? v.sweep.tolerance : opt.tol;
    o.early_exit = opt.early;
    if (opt.csv) {
        o.history_spr = 64;
        o.history_revs = 0;
    }
    volatile sig_atomic_t stop = 0;
    o.cancel = (volatile const int *)&stop;
    rbs_job_install_signals(&stop);
    rbs_rotor *rot = NULL;
    rbs_integrator *it = NULL;
    rbs_sim_result *res = NULL;
    double y0[RBS_MAX_STATE] = {0}, resid = 0.0;
    st = rbs_sim_opts_check(&o, &err);
    if (st == RBS_OK) st = rbs_rotor_new(&rot, &v.model, method, &err);
    if (st == RBS_OK) st = rbs_rotor_set_speed(rot, speed, 1, &err);
    if (st == RBS_OK) st = rbs_integrator_new(&it, rbs_rotor_nstate(rot), &err); /* the topology's state */
    if (st == RBS_OK) st = rbs_sim_result_new(&res, &o, &err);
    if (st == RBS_OK) st = rbs_rotor_equilibrium(rot, y0, &resid, &err);
    if (st == RBS_OK) st = rbs_sim_run(rot, it, &o, y0, res, &err);
    if (st != RBS_OK) {
        if (st == RBS_EINTR)
            rbs_cli_errorf("simulate: interrupted at %g rad/s; nothing printed", speed);
        else
            rbs_cli_error(&err);
    } else {
        double sc[RBS_MAX_STATE] = {0};
        rbs_rotor_scales(rot, sc);
        const sim_out so = {.name = v.name, .o = &o, .res = res, .y0 = y0, .sc = sc, .speed = speed,
                            .resid = resid, .method = method};
        if (opt.csv)
            print_csv(&so);
        else if (opt.json)
            print_json(&so);
        else
            print_text(&so);
    }
    rbs_sim_result_free(res);
    rbs_integrator_free(it);
    rbs_rotor_free(rot);
    rbs_variant_release(&v);
    if (st == RBS_EINTR)
        return 128 + (stop ? (int)stop : SIGINT);
    return rbs_cli_exit_code(st);
}
