/* coeff_trad.c — the coefficient source `traditional` (rbs/coeff_source.h; doc/method.md §3.2, §3.10):
 * Childs' K0, D0, Mf of §3.1 (times Black & Jenssen's factors when the model asks for them,
 * rbs_model_seal_base) from the constants v_z and z, or with [traditional] v_z = leakage the bulk-flow
 * leakage velocity of §3.6 at each speed (rbs_model_trad_vz), computed once per speed; at each state
 * K = K0 (1 − ε²)^−n1, D = D0 (1 − ε²)^−n2 and the empirical τ = τ0 (1 − ε)^b (Eq. 2).
 * Slopes: dK = K0 · 2 n1 ε (1 − ε²)^−n1 / (1 − ε²) (the same for D), dMf = 0, dτ = −b τ / (1 − ε).
 * The right-hand side's most called path: the per-speed numbers are in the state, a call is two
 * multiplications, the factors and one exp/log. Numbers only, no I/O. */
#include "rbs/coeff_source.h"

#include "rbs/bulkflow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct trad_state {
    const rbs_model *m;
    rbs_seal_base base;  /* Childs' numbers at the prepared speed */
    rbs_seal_ecc ecc;    /* the seal's exponents n1, n2, classified once */
} trad_state;

static int trad_alloc(const rbs_model *m, void **state, rbs_error *err)
{
    trad_state *s = calloc(1, sizeof *s);
    *state = s;
    if (!s)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    s->m = m;
    rbs_seal_ecc_prepare(&m->seal, &s->ecc);
    return RBS_OK;
}

static void trad_free(void *state) { free(state); }

static int trad_prepare(void *state, double omega, int fast, rbs_error *err)
{
    (void)fast; /* nothing to tabulate: the ε dependence is in closed form */
    trad_state *s = state;
    double vz;
    int st = rbs_model_trad_vz(s->m, omega, &vz, err);
    if (st == RBS_OK)
        st = rbs_model_seal_base(s->m, omega, vz, s->m->trad.z, &s->base, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "traditional seal at speed %g rad/s", omega);
    return RBS_OK;
}

static int trad_at(const void *state, double eps, rbs_seal_coeffs *c)
{
    const trad_state *s = state;
    double f1, f2;
    rbs_seal_ecc_factors(&s->ecc, eps, &f1, &f2);
    c->K = s->base.K0 * f1;
    c->D = s->base.D0 * f2;
    c->Mf = s->base.Mf;
    c->tau = rbs_seal_tau_trad(&s->m->trad, eps);
    return 0;
}

static int trad_at_d(const void *state, double eps, rbs_seal_coeffs *c, rbs_seal_coeffs *dc)
{
    const trad_state *s = state;
    double f1, f2, df1, df2;
    rbs_seal_ecc_factors(&s->ecc, eps, &f1, &f2); /* as trad_at */
    rbs_coeff_source_ecc_slopes(&s->m->seal, eps, f1, f2, &df1, &df2);
    c->K = s->base.K0 * f1;
    c->D = s->base.D0 * f2;
    c->Mf = s->base.Mf;
    c->tau = rbs_seal_tau_trad(&s->m->trad, eps);
    dc->K = s->base.K0 * df1;
    dc->D = s->base.D0 * df2;
    dc->Mf = 0.0;
    dc->tau = -s->m->trad.b * c->tau / (1.0 - eps);
    return 0;
}

static int trad_direct(const rbs_model *m, double omega, double eps, rbs_seal_coeffs *c, rbs_seal_base *b,
                       double in[3], int *clamped, rbs_error *err)
{
    double v[3];
    int st = rbs_model_trad_vz(m, omega, &v[0], err);
    if (st != RBS_OK)
        return st;
    v[1] = m->trad.z;
    v[2] = rbs_seal_tau_trad(&m->trad, eps);
    return rbs_coeff_source_direct_end(m, omega, eps, v, 0, "traditional", c, b, in, clamped, err);
}

static void trad_describe(const rbs_model *m, char *buf, size_t len)
{
    char vz[96];
    if (m->trad.v_z_leakage)
        snprintf(vz, sizeof vz, "the bulk-flow leakage velocity at each speed (inlet loss %.4g, swirl %.4g)",
                 m->seal_inlet_loss, m->seal_inlet_swirl);
    else
        snprintf(vz, sizeof vz, "v_z = %.4g m/s", m->trad.v_z);
    snprintf(buf, len,
             "Traditional coefficients: K0, D0, Mf from Childs' short-seal formulas%s with %s and z = %.4g, once "
             "per speed; K and D carry the (1 - eps^2) factors and tau = %.4g (1 - eps)^%.4g.",
             m->seal_coefficients == RBS_BULKFLOW_BLACK_JENSSEN ? " with Black & Jenssen's finite-length factors" : "",
             vz, m->trad.z, m->trad.tau0, m->trad.b);
}

const rbs_coeff_source_type rbs_coeff_source_traditional = {
    .name = "traditional",
    .title = "constant v_z (or the bulk-flow leakage velocity), z and tau0 (1 - eps)^b",
    .section = "traditional",
    .alloc = trad_alloc,
    .free = trad_free,
    .prepare = trad_prepare,
    .at = trad_at,
    .at_d = trad_at_d,
    .clamped = NULL,
    .table_size = NULL,
    .table_error = NULL,
    .direct = trad_direct,
    .describe = trad_describe,
};
