/* seal_none.c — [seal] model = none (doc/method.md §3.9): a dry rotor, no seal force and no fluid mass at the
 * disk, for the "dry" critical speeds a pump review puts beside the wet ones. The disk keeps the seal's
 * clearance as its range (contact at ε >= 1) and as the amplitude criterion's clearance. The model reads no
 * coefficients (uses_source = 0): the rotor hands it zeros. Checks (tests/test_seal_model.c): zero force and
 * Jacobian at any state; a dry 3-mass rotor's first critical speed equals the hand formula. */
#include "rbs/seal_model.h"

#include <stdio.h>
#include <string.h>

/* no state: a non-NULL token so that alloc's NULL keeps meaning "out of memory" */
static const char NONE_STATE = 0;

static void *none_alloc(const rbs_seal_params *p)
{
    (void)p;
    return (void *)&NONE_STATE;
}

static void none_free(void *state) { (void)state; }

static int none_prepare(void *state, double omega, rbs_error *err)
{
    (void)state, (void)omega, (void)err;
    return RBS_OK;
}

static void none_force(const void *state, const rbs_seal_coeffs *c, double X, double Y, double Xd, double Yd,
                       double *Fx, double *Fy)
{
    (void)state, (void)c, (void)X, (void)Y, (void)Xd, (void)Yd;
    *Fx = *Fy = 0.0;
}

static void none_force_jac(const void *state, const rbs_seal_coeffs *c, const rbs_seal_coeffs *dc, double ex,
                           double ey, double X, double Y, double Xd, double Yd, double *Fx, double *Fy,
                           double dFx[4], double dFy[4])
{
    (void)dc, (void)ex, (void)ey;
    none_force(state, c, X, Y, Xd, Yd, Fx, Fy);
    memset(dFx, 0, 4 * sizeof *dFx);
    memset(dFy, 0, 4 * sizeof *dFy);
}

static void none_linear(const void *state, const rbs_seal_coeffs *c, double K[4], double C[4], double *M)
{
    (void)state, (void)c;
    memset(K, 0, 4 * sizeof *K);
    memset(C, 0, 4 * sizeof *C);
    *M = 0.0;
}

static void none_describe(const rbs_seal_params *p, char *buf, size_t len)
{
    snprintf(buf, len,
             "No seal force (a dry rotor): no seal stiffness, damping or fluid mass at the disk, whose radial "
             "clearance %.4g m stays its range and the amplitude criterion's clearance.",
             p->clearance);
}

const rbs_seal_type rbs_seal_type_none = {
    .name = "none",
    .title = "no seal force: a dry rotor, for the dry critical speeds",
    .params = NULL,
    .n_params = 0,
    .uses_source = 0,
    .alloc = none_alloc,
    .free = none_free,
    .prepare = none_prepare,
    .force = none_force,
    .force_jac = none_force_jac,
    .linear_coefficients = none_linear,
    .describe = none_describe,
};
