/* example.c — one speed through librbs (doc/method.md §3-§5): load a variant, integrate its rotor at one
 * speed with the traditional seal, print the orbit's amplitudes and the linear modes. Built and run by
 * `make test` (make example); against an installed library: cc example.c $(pkg-config --cflags --libs rbs) */
#include <stdio.h>
#include <stdlib.h>
#include <rbs/rbs.h>

int main(int argc, char **argv)
{
    const double omega = argc > 2 ? atof(argv[2]) : 600.0; /* rad/s */
    rbs_variant *v = calloc(1, sizeof *v);
    rbs_rotor *rot = NULL;
    rbs_integrator *it = NULL;
    rbs_sim_result *res = NULL;
    rbs_sim_opts o;
    rbs_modes md;
    rbs_error err = RBS_ERROR_INIT; /* cleared: the first failure it records is kept (rbs/error.h) */
    double y0[RBS_NSTATE];
    rbs_sim_opts_default(&o);
    o.revolutions = 60, o.transient = 40;
    int st = !v ? RBS_ENOMEM : rbs_variant_load(v, argc > 1 ? argv[1] : "pump-default.ini", &err);
    if (st == RBS_OK && (st = rbs_rotor_new(&rot, &v->model, RBS_METHOD_TRAD, &err)) == RBS_OK &&
        (st = rbs_rotor_set_speed(rot, omega, 1, &err)) == RBS_OK &&
        (st = rbs_rotor_equilibrium(rot, y0, NULL, &err)) == RBS_OK &&
        (st = rbs_integrator_new(&it, RBS_NSTATE, &err)) == RBS_OK &&
        (st = rbs_sim_result_new(&res, &o, &err)) == RBS_OK && (st = rbs_sim_run(rot, it, &o, y0, res, &err)) == RBS_OK &&
        (st = rbs_stability_modes(rot, &md, NULL, &err)) == RBS_OK) {
        printf("%s at %.1f rad/s: disk half p-p x1 %.4f y1 %.4f C; journal x2 %.4f y2 %.4f c\n", v->name, omega,
               res->amplitude[0], res->amplitude[1], res->amplitude[2], res->amplitude[3]);
        for (size_t i = 0; i < md.n; i++)
            printf("mode %zu: %.2f rad/s, log decrement %.4f\n", i + 1, md.wd[i], md.logdec[i]);
    } else
        fprintf(stderr, "example: %s\n", v ? err.msg : "out of memory");
    rbs_sim_result_free(res), rbs_integrator_free(it), rbs_rotor_free(rot);
    if (v)
        rbs_variant_release(v);
    free(v);
    return st == RBS_OK ? 0 : 1;
}
