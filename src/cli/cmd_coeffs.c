/* cmd_coeffs.c — `rbsreport coeffs VARIANT.ini --speed OMEGA --ecc EPS [--json]`: the seal coefficients of
 * every registered coefficient source (traditional, vp) at one (Ω, ε), SI units (doc/method.md §3.1–3.3,
 * §3.10). */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/cli.h"
#include "rbs/variant.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport coeffs VARIANT.ini --speed OMEGA --ecc EPS [--json]\n"
               "  --speed OMEGA  rotor speed [rad/s] (> 0)\n"
               "  --ecc EPS      disk relative eccentricity, 0 <= EPS < 1\n"
               "  --json         JSON on stdout instead of a table\n");
}

/* --ecc given and 0 <= EPS < 1 */
static int check_ecc(const void *ctx)
{
    const double ecc = *(const double *)ctx;
    if (isnan(ecc)) {
        rbs_cli_errorf("coeffs: --ecc is required, allowed 0 <= EPS < 1");
        return RBS_EXIT_USAGE;
    }
    if (!(ecc >= 0.0 && ecc < 1.0)) {
        rbs_cli_errorf("coeffs: --ecc %g out of range, allowed 0 <= EPS < 1", ecc);
        return RBS_EXIT_USAGE;
    }
    return RBS_EXIT_OK;
}

int rbs_cmd_coeffs(int argc, char **argv)
{
    static const struct option lo[] = {{"speed", required_argument, 0, 's'}, {"ecc", required_argument, 0, 'e'},
                                       {"json", no_argument, 0, 'j'},         {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
    double speed = NAN, ecc = NAN;
    int json = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", lo, NULL)) != -1) {
        switch (c) {
        case 's': if (rbs_cli_speed("--speed", optarg, &speed) != RBS_OK) return RBS_EXIT_USAGE; break;
        case 'e': if (rbs_cli_double("--ecc", optarg, &ecc) != RBS_OK) return RBS_EXIT_USAGE; break;
        case 'j': json = 1; break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("coeffs", c, rbs_cli_bad_option(c, argc, argv), usage);
        }
    }
    rbs_variant v;
    const int ex = rbs_cli_speed_variant("coeffs", argc, argv, optind, speed, usage, check_ecc, &ecc, &v);
    if (ex != RBS_EXIT_OK)
        return ex;
    rbs_error err = RBS_ERROR_INIT;
    int st = RBS_OK;
    json_t *root = json_object();
    json_object_set_new(root, "speed", json_real(speed));
    json_object_set_new(root, "ecc", json_real(ecc));
    if (!json) { /* one column per coefficient source, in registry order (traditional, vp) */
        printf("seal coefficients of %s at speed %g rad/s, eps %g (SI units)\n%-12s", v.name, speed, ecc, "");
        for (int m = 0; m < RBS_NMETHODS; m++)
            printf(" %14s", rbs_method_name(m));
        printf("\n");
    }
    double vals[RBS_NMETHODS][12];
    int clamped[RBS_NMETHODS] = {0};
    for (int m = 0; m < RBS_NMETHODS && st == RBS_OK; m++) {
        const int method = m; /* the method of registry index m */
        rbs_seal_coeffs co;
        rbs_seal_base b;
        double in[3];
        st = rbs_model_coeffs(&v.model, method, speed, ecc, &co, &b, in, &clamped[m], &err);
        if (st != RBS_OK)
            break;
        const double row[12] = {in[0], in[1], co.tau, b.lambda, b.sigma, b.K0, b.D0, co.Mf, co.K, co.D,
                                speed * co.D * co.tau, co.K - co.Mf * speed * speed * co.tau * co.tau};
        memcpy(vals[m], row, sizeof row);
        json_t *o = json_object();
        static const char *keys[12] = {"v_z", "z", "tau", "lambda", "sigma", "K0", "D0", "Mf", "K", "D", "kxy", "kxx"};
        for (int k = 0; k < 12; k++)
            json_object_set_new(o, keys[k], json_real(row[k]));
        json_object_set_new(o, "clamped", json_boolean(clamped[m]));
        json_object_set_new(root, rbs_method_name(method), o);
    }
    if (st == RBS_OK) {
        if (json) {
            char *s = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
            if (s)
                puts(s);
            free(s);
        } else {
            static const char *lab[12] = {"v_z [m/s]", "z [-]", "tau [-]", "lambda [-]", "sigma [-]", "K0 [N/m]",
                                          "D0 [N s/m]", "Mf [kg]", "K [N/m]", "D [N s/m]", "kxy=WDtau", "K-MfW2t2"};
            for (int k = 0; k < 12; k++) {
                printf("%-12s", lab[k]);
                for (int m = 0; m < RBS_NMETHODS; m++)
                    printf(" %14.6g", vals[m][k]);
                printf("\n");
            }
            for (int m = 0; m < RBS_NMETHODS; m++) /* a source whose data do not reach (speed, eps) */
                if (clamped[m])
                    printf("note: %s inputs clamped to the sample box\n", rbs_method_info_of(m)->title);
        }
    } else {
        rbs_cli_error(&err);
    }
    json_decref(root);
    rbs_variant_release(&v);
    return rbs_cli_exit_code(st);
}
