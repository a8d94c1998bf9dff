/* cmd_seal.c — `rbsreport seal VARIANT.ini [--speed W] [--ecc E] [--json]`: the bulk-flow seal of a variant
 * (doc/method.md §3.6): leakage, Reynolds numbers, friction factor, V, swirl development, the coefficients
 * of both formulations side by side and the Muszynska parameters derived from them. SI units.
 * The variant is parsed only (its VP samples table is not read: this command does not need it). */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/bulkflow.h"
#include "rbs/cli.h"
#include "rbs/file.h"
#include "rbs/variant.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport seal VARIANT.ini [--speed W] [--ecc E] [--json]\n"
               "  --speed W   rotor speed, rad/s or with unit (\"2000 rpm\"); default: [operating] rated_speed,\n"
               "              else the middle of the sweep\n"
               "  --ecc E     disk relative eccentricity for the eccentric leakage and K(E), D(E), 0 <= E < 1\n"
               "              (default 0)\n"
               "  --json      JSON on stdout instead of a table\n");
}

int rbs_cli_variant_parse_only(const char *path, rbs_variant *v, rbs_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    int st = rbs_file_read_named(path, (size_t)16 << 20, "variant file", &buf, &len, err);
    if (st == RBS_OK)
        st = rbs_variant_parse(v, buf ? buf : "", len, path, err);
    free(buf);
    return st;
}

int rbs_cmd_seal(int argc, char **argv)
{
    static const struct option lo[] = {{"speed", required_argument, 0, 's'}, {"ecc", required_argument, 0, 'e'},
                                       {"json", no_argument, 0, 'j'},         {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
    double speed = NAN, ecc = 0.0;
    int json = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", lo, NULL)) != -1) {
        switch (c) {
        case 's': {
            const int r = rbs_variant_parse_speed(optarg, &speed);
            if (r != RBS_OK || !(speed > 0.0 && speed <= 1e5)) {
                rbs_cli_errorf("seal: --speed \"%s\": allowed 0 < W <= 1e5 rad/s, a unit rad/s or rpm may follow", optarg);
                return RBS_EXIT_USAGE;
            }
            break;
        }
        case 'e':
            if (rbs_cli_double("--ecc", optarg, &ecc) != RBS_OK)
                return RBS_EXIT_USAGE;
            if (!(ecc >= 0.0 && ecc < 1.0)) {
                rbs_cli_errorf("seal: --ecc %g out of range, allowed 0 <= E < 1", ecc);
                return RBS_EXIT_USAGE;
            }
            break;
        case 'j': json = 1; break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("seal", c, argv[optind - 1], usage);
        }
    }
    if (argc - optind != 1) {
        rbs_cli_errorf("seal: exactly one VARIANT.ini expected");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    rbs_variant *v = calloc(1, sizeof *v);
    if (!v) {
        rbs_cli_errorf("seal: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_cli_variant_parse_only(argv[optind], v, &err);
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        free(v);
        return rbs_cli_exit_code(st);
    }
    if (isnan(speed))
        speed = v->operating.given ? v->operating.rated : 0.5 * (v->sweep.start + v->sweep.stop);
    const rbs_model *m = &v->model;
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&m->seal, m->seal_inlet_loss, m->seal_inlet_swirl, &p);
    rbs_bulkflow_leakage l;
    rbs_bulkflow_coeffs co[RBS_BULKFLOW_NFORMS];
    char rewarn[320] = "";
    double ve = NAN, Qe = NAN, te = NAN, remin = NAN;
    st = rbs_bulkflow_leakage_solve(&p, speed, &l, &err);
    if (st == RBS_OK)
        st = rbs_bulkflow_check_re(&l, rewarn, sizeof rewarn, &err);
    for (int f = 0; f < RBS_BULKFLOW_NFORMS && st == RBS_OK; f++)
        st = rbs_bulkflow_coeffs_eval(&p, f, speed, &l, &co[f], &err);
    if (st == RBS_OK)
        st = rbs_bulkflow_eccentric(&p, speed, ecc, 64, &ve, &Qe, &te, &remin, &err);
    if (st != RBS_OK) {
        rbs_cli_errorf("%s: seal at %g rad/s: %s", argv[optind], speed, err.msg);
        free(v);
        return rbs_cli_exit_code(st);
    }
    const double LD = p.length / (2.0 * p.radius);
    char ldwarn[256] = "";
    if (LD > RBS_BULKFLOW_SHORT_LD)
        snprintf(ldwarn, sizeof ldwarn,
                 "short-seal solution beyond L/D = %g (here %.3g): published comparisons show it off by 2-3x; prefer "
                 "black-jenssen or a finite-length solution", RBS_BULKFLOW_SHORT_LD, LD);
    const double f1 = rbs_seal_ecc_factor(ecc, m->seal.n1), f2 = rbs_seal_ecc_factor(ecc, m->seal.n2);
    static const char *keys[14] = {"K", "k", "C", "c", "M", "m", "K0", "D0", "Mf", "tau", "tau_c", "K_eps", "D_eps",
                                   "2MfWtau"};
    double val[RBS_BULKFLOW_NFORMS][14];
    for (int f = 0; f < RBS_BULKFLOW_NFORMS; f++) {
        const rbs_bulkflow_coeffs *b = &co[f];
        const double row[14] = {b->K,  b->k,   b->C,   b->c,   b->M,       b->m,       b->K0,
                                b->D0, b->Mf,  b->tau, b->M > 0 && speed > 0 ? b->c / (2.0 * b->M * speed) : NAN,
                                b->K0 * f1, b->D0 * f2, 2.0 * b->Mf * speed * b->tau};
        memcpy(val[f], row, sizeof row);
    }
    const int sel = m->seal_coefficients;
    if (json) {
        json_t *root = json_object();
        json_object_set_new(root, "variant", json_string(v->name));
        json_object_set_new(root, "speed", json_real(speed));
        json_object_set_new(root, "ecc", json_real(ecc));
        json_object_set_new(root, "selected", json_string(rbs_bulkflow_name(sel)));
        json_t *lk = json_object();
        const struct { const char *k; double x; } lv[] = {
            {"Q", l.Q},           {"V", l.V},          {"Ra", l.Ra},     {"Rc", l.Rc},        {"b", l.b},
            {"lambda", l.lambda}, {"sigma", l.sigma},  {"L_over_D", LD}, {"inlet_loss", p.inlet_loss},
            {"inlet_swirl", p.inlet_swirl}, {"Q_ecc", Qe}, {"v_z_ecc", ve}, {"tau_ecc", te}, {"Ra_min_ecc", remin},
            {"swirl_alpha", co[0].alpha}, {"swirl_exit", co[0].swirl_exit}, {"swirl_mean", co[0].swirl_mean},
        };
        for (size_t i = 0; i < sizeof lv / sizeof lv[0]; i++)
            json_object_set_new(lk, lv[i].k, json_real(lv[i].x));
        json_object_set_new(root, "leakage", lk);
        for (int f = 0; f < RBS_BULKFLOW_NFORMS; f++) {
            json_t *o = json_object();
            for (int k = 0; k < 14; k++)
                json_object_set_new(o, keys[k], isfinite(val[f][k]) ? json_real(val[f][k]) : json_null());
            json_object_set_new(root, rbs_bulkflow_name(f), o);
        }
        json_t *w = json_array();
        if (rewarn[0])
            json_array_append_new(w, json_string(rewarn));
        if (ldwarn[0])
            json_array_append_new(w, json_string(ldwarn));
        json_object_set_new(root, "warnings", w);
        char *s = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
        if (s)
            puts(s);
        free(s);
        json_decref(root);
    } else {
        printf("bulk-flow seal of %s at %g rad/s (%.6g rpm), eps %g (SI units; doc/method.md section 3.6)\n", v->name,
               speed, speed * 60.0 / (2.0 * M_PI), ecc);
        printf("geometry      R %g m, L %g m (L/D %.3g), C %g m; dP %g Pa; rho %g kg/m^3, nu %g m^2/s\n", p.radius,
               p.length, LD, p.clearance, p.pressure_drop, p.density, p.kin_viscosity);
        printf("inputs        inlet loss xi %g, inlet swirl u0 %g, Hirs n0 %g m0 %g\n", p.inlet_loss, p.inlet_swirl,
               p.n0, p.m0);
        printf("leakage       Q %.6g m^3/s (%.5g cm^3/s), V %.6g m/s (%d iterations)\n", l.Q, l.Q * 1e6, l.V,
               l.iterations);
        printf("friction      Ra %.6g, Rc %.6g, b = R W/(2V) %.4g, lambda %.6g, sigma %.6g\n", l.Ra, l.Rc, l.b,
               l.lambda, l.sigma);
        printf("swirl         u(z) = 1/2 + (u0 - 1/2) exp(-%.4g z): exit %.4g, mean %.4g\n", co[0].alpha,
               co[0].swirl_exit, co[0].swirl_mean);
        printf("eccentric     at eps %g: Q %.6g m^3/s, v_z %.6g m/s, tau %.4g, smallest strip Ra %.4g\n", ecc, Qe, ve,
               te, remin);
        static const char *lab[14] = {"K [N/m]",    "k [N/m]",     "C [N s/m]",  "c [N s/m]",  "M [kg]",
                                      "m [kg]",     "K0 [N/m]",    "D0 [N s/m]", "Mf [kg]",    "tau=k/(WC)",
                                      "tau=c/(2MW)", "K(eps)",     "D(eps)",     "2MfWtau"};
        printf("%-14s %16s %16s\n", "", "childs", "black-jenssen");
        for (int k = 0; k < 14; k++) {
            if (k == 6)
                printf("Muszynska parameters (K0 = K + Mf W^2 tau^2, D0 = C, Mf = M, tau = k/(W C)):\n");
            printf("%-14s %16.6g %16.6g\n", lab[k], val[0][k], val[1][k]);
        }
        printf("selected      %s ([seal] coefficients)\n", rbs_bulkflow_name(sel));
        if (rewarn[0])
            printf("warning: %s\n", rewarn);
        if (ldwarn[0])
            printf("warning: %s\n", ldwarn);
    }
    rbs_variant_release(v);
    free(v);
    return RBS_EXIT_OK;
}
