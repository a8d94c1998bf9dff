/* cmd_samples.c — `rbsreport samples VARIANT.ini -o TABLE.csv [--eps A:STEP:B] [--rpm LIST]`: a VP samples
 * table (eps,rpm,v_z,z,tau; doc/method.md §3.3) from the bulk-flow seal model instead of CFD
 * (doc/method.md §3.6): v_z the mean axial velocity of the eccentric leakage (local clearance
 * C(1 + eps cos θ), 64 strips), z the inlet loss ξ, tau the flow-weighted mean circumferential velocity
 * ratio from the swirl development along the seal from u0. The first comment line says "bulk-flow estimate,
 * not CFD" (so the samples reader marks the table a stand-in and every report says so) and names the model.
 * Written atomically (temp file + rename). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/bulkflow.h"
#include "rbs/cli.h"
#include "rbs/file.h"
#include "rbs/variant.h"

#define MAX_VALUES 256

static void usage(FILE *f)
{
    fprintf(f, "usage: rbsreport samples VARIANT.ini -o TABLE.csv [--eps A:STEP:B] [--rpm LIST]\n"
               "  -o, --output TABLE.csv  the samples table to write (eps,rpm,v_z,z,tau), replaced atomically\n"
               "  --eps A:STEP:B          eccentricities, 0 <= A <= B < 1, STEP > 0 (default 0:0.1:0.9)\n"
               "  --rpm LIST              speeds in rpm, comma-separated, each > 0 (default 900,4300,7700,11100,14500)\n");
}

/* "A:STEP:B" -> values; RBS_OK, RBS_EINVAL on a malformed or out-of-range range */
static int parse_eps(const char *s, double *out, int *n)
{
    double a, st, b;
    char tail;
    if (sscanf(s, "%lf:%lf:%lf%c", &a, &st, &b, &tail) != 3)
        return RBS_EINVAL;
    if (!(a >= 0.0 && b < 1.0 && a <= b && st > 0.0) || !isfinite(a + st + b))
        return RBS_EINVAL;
    int k = 0;
    for (int i = 0;; i++) {
        const double e = a + i * st;
        if (e > b + 1e-9 * (1.0 + b))
            break;
        if (k >= MAX_VALUES)
            return RBS_EINVAL;
        out[k++] = fmin(e, b);
    }
    *n = k;
    return k > 0 ? RBS_OK : RBS_EINVAL;
}

static int parse_rpm(const char *s, double *out, int *n)
{
    int k = 0;
    const char *p = s;
    while (*p) {
        char *end;
        const double v = strtod(p, &end);
        if (end == p || !(v > 0.0 && v <= 1e6) || !isfinite(v) || k >= MAX_VALUES)
            return RBS_EINVAL;
        out[k++] = v;
        while (*end == ' ')
            end++;
        if (*end == ',')
            end++;
        else if (*end)
            return RBS_EINVAL;
        p = end;
    }
    *n = k;
    return k > 0 ? RBS_OK : RBS_EINVAL;
}

int rbs_cmd_samples(int argc, char **argv)
{
    static const struct option lo[] = {{"output", required_argument, 0, 'o'}, {"eps", required_argument, 0, 'e'},
                                       {"rpm", required_argument, 0, 'r'},    {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
    double eps[MAX_VALUES], rpm[MAX_VALUES];
    int ne = 0, nr = 0, c;
    const char *out = NULL;
    parse_eps("0:0.1:0.9", eps, &ne);
    parse_rpm("900,4300,7700,11100,14500", rpm, &nr);
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":ho:", lo, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'e':
            if (parse_eps(optarg, eps, &ne) != RBS_OK) {
                rbs_cli_errorf("samples: --eps \"%s\": allowed A:STEP:B with 0 <= A <= B < 1, STEP > 0, at most %d values",
                               optarg, MAX_VALUES);
                return RBS_EXIT_USAGE;
            }
            break;
        case 'r':
            if (parse_rpm(optarg, rpm, &nr) != RBS_OK) {
                rbs_cli_errorf("samples: --rpm \"%s\": allowed a comma-separated list of speeds in rpm, each 0 < rpm <= 1e6, "
                               "at most %d", optarg, MAX_VALUES);
                return RBS_EXIT_USAGE;
            }
            break;
        case 'h': usage(stdout); return RBS_EXIT_OK;
        default: return rbs_cli_option_error("samples", c, argv[optind - 1], usage);
        }
    }
    if (argc - optind != 1) {
        rbs_cli_errorf("samples: exactly one VARIANT.ini expected");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    if (!out) {
        rbs_cli_errorf("samples: -o TABLE.csv is required");
        usage(stderr);
        return RBS_EXIT_USAGE;
    }
    const char *path = argv[optind];
    rbs_variant *v = calloc(1, sizeof *v);
    if (!v) {
        rbs_cli_errorf("samples: out of memory");
        return RBS_EXIT_RUNTIME;
    }
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_cli_variant_parse_only(path, v, &err);
    if (st != RBS_OK) {
        rbs_cli_error(&err);
        free(v);
        return rbs_cli_exit_code(st);
    }
    const rbs_model *m = &v->model;
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&m->seal, m->seal_inlet_loss, m->seal_inlet_swirl, &p);
    double *row = malloc((size_t)ne * (size_t)nr * 3 * sizeof *row);
    if (!row) {
        rbs_cli_errorf("samples: out of memory");
        free(v);
        return RBS_EXIT_RUNTIME;
    }
    double remin = INFINITY, remin_eps = 0, remin_rpm = 0;
    for (int j = 0; j < nr && st == RBS_OK; j++) {
        const double W = rpm[j] * 2.0 * M_PI / 60.0;
        rbs_bulkflow_leakage l;
        st = rbs_bulkflow_leakage_solve(&p, W, &l, &err);
        if (st == RBS_OK)
            st = rbs_bulkflow_check_re(&l, NULL, 0, &err); /* the concentric seal must be turbulent */
        for (int i = 0; i < ne && st == RBS_OK; i++) {
            double vz, tau, re;
            st = rbs_bulkflow_eccentric(&p, W, eps[i], 64, &vz, NULL, &tau, &re, &err);
            double *r = row + 3 * ((size_t)j * (size_t)ne + (size_t)i);
            r[0] = vz;
            r[1] = p.inlet_loss;
            r[2] = tau;
            if (re < remin) {
                remin = re;
                remin_eps = eps[i];
                remin_rpm = rpm[j];
            }
        }
        if (st != RBS_OK)
            rbs_error_prefix(&err, st, "at %g rpm", rpm[j]);
    }
    if (st != RBS_OK) {
        rbs_cli_errorf("%s: samples: %s", path, err.msg);
        free(row);
        free(v);
        return rbs_cli_exit_code(st);
    }
    rbs_file_out fo;
    st = rbs_file_open(&fo, out, &err);
    if (st == RBS_OK) {
        const char *b = strrchr(path, '/');
        fprintf(fo.f,
                "# bulk-flow estimate, not CFD: generated by rbsreport samples from %s with the bulk-flow seal model "
                "(Hirs leakage, eccentric strips, swirl from u0 = %g; inlet loss xi = %g; coefficients %s; "
                "doc/method.md 3.6)\n",
                b ? b + 1 : path, p.inlet_swirl, p.inlet_loss, rbs_bulkflow_title(m->seal_coefficients));
        fprintf(fo.f, "# rbsreport %s; R %g m, L %g m, C %g m, dP %g Pa, rho %g kg/m^3, nu %g m^2/s, n0 %g, m0 %g\n",
                RBS_VERSION, p.radius, p.length, p.clearance, p.pressure_drop, p.density, p.kin_viscosity, p.n0, p.m0);
        fprintf(fo.f, "# v_z: mean axial velocity Q/(2 pi R C) of the eccentric leakage; z: inlet loss; tau: flow-weighted "
                      "mean swirl; smallest strip Reynolds number %.4g (eps %g, %g rpm)\n", remin, remin_eps, remin_rpm);
        fprintf(fo.f, "eps,rpm,v_z [m/s],z [-],tau [-]\n");
        for (int j = 0; j < nr; j++)
            for (int i = 0; i < ne; i++) {
                const double *r = row + 3 * ((size_t)j * (size_t)ne + (size_t)i);
                fprintf(fo.f, "%.6g,%.10g,%.10g,%.10g,%.10g\n", eps[i], rpm[j], r[0], r[1], r[2]);
            }
        st = rbs_file_commit(&fo, &err);
    }
    if (st != RBS_OK) {
        rbs_cli_error(&err);
    } else if (remin < RBS_BULKFLOW_RE_MIN) {
        fprintf(stderr,
                "rbsreport: warning: %s: samples: the narrowest strip's Reynolds number falls to %.4g (eps %g, %g rpm), "
                "below %g: Hirs' turbulent friction law is used outside its range there (valid Ra >= %g)\n",
                path, remin, remin_eps, remin_rpm, RBS_BULKFLOW_RE_MIN, RBS_BULKFLOW_RE_MIN);
    }
    free(row);
    rbs_variant_release(v);
    free(v);
    return rbs_cli_exit_code(st);
}
