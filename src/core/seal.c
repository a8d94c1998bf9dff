/* seal.c — Muszynska's nonlinear seal force (paper Eq. 1) with the circumferential-flow model of Eq. 2
 * and Childs' short-seal coefficients (Eq. 3; Childs 1983, from Hirs' turbulent lubrication equations).
 *
 * Resolved typos (doc/method.md §3.1): E uses Bσ (Childs) unless e_formula = paper (2σ, as printed); the exponents
 * enter as (1-ε²)^-n with n1 = 3, n2 = 2 by default so stiffness and damping grow with ε (Muszynska).
 * The record of [seal] model = muszynska (rbs/seal_model.h, doc/method.md §3.9) is at the end: Eq. (1) from
 * the coefficient source's K, D, Mf, τ at the disk's ε, its Jacobian by the chain rule through ε.
 * Only numbers here: no I/O. */
#include "rbs/seal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rbs/seal_model.h"

void rbs_seal_params_default(rbs_seal_params *p)
{
    p->radius = 0.100;
    p->length = 0.5e-3;
    p->clearance = 0.4e-3;
    p->pressure_drop = 5.0e5;
    p->density = 997.0;
    p->kin_viscosity = 1.0e-6;
    p->n0 = 0.079;
    p->m0 = -0.25;
    p->n1 = 3.0;
    p->n2 = 2.0;
    p->e_formula = RBS_E_CHILDS;
    p->type = NULL;
}

int rbs_seal_base_compute(const rbs_seal_params *p, double omega, double v_z, double z,
                          rbs_seal_base *o, rbs_error *err)
{
    if (!(v_z > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "seal axial velocity v_z = %g m/s must be > 0", v_z);
    if (!(1.0 + z > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "seal inlet loss z = %g: 1 + z must be > 0", z);
    const double nu = p->kin_viscosity, C = p->clearance, m0 = p->m0;
    o->Ra = 2.0 * v_z * C / nu;
    o->Rv = p->radius * fabs(omega) * C / nu;
    const double q = (o->Rv / o->Ra) * (o->Rv / o->Ra);
    o->lambda = p->n0 * pow(o->Ra, m0) * pow(1.0 + q, 0.5 * (1.0 + m0));
    o->sigma = o->lambda * p->length / C;
    o->T = p->length / v_z;
    o->B = 2.0 - (q - m0) / (q + 1.0);
    const double s = o->sigma, den = 1.0 + z + 2.0 * s;
    if (!(den > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "seal: 1 + z + 2 sigma = %g must be > 0 (z = %g, sigma = %g)",
                             den, z, s);
    const double eden = (p->e_formula == RBS_E_PAPER) ? (1.0 + z + 2.0 * s) : (1.0 + z + o->B * s);
    if (!(eden > 0.0))
        return rbs_error_set(err, RBS_EINVAL, "seal: denominator of E (1 + z + %s sigma) = %g must be > 0",
                             p->e_formula == RBS_E_PAPER ? "2" : "B", eden);
    o->E = (1.0 + z) / (2.0 * eden);
    o->mu0 = 2.0 * s * s * o->E * (1.0 - m0) / den;
    o->mu1 = 2.0 * s * s * (o->E / s + o->B * (1.0 / 6.0 + o->E) / 2.0) / den;
    o->mu2 = s * (1.0 / 6.0 + o->E) / den;
    o->mu3 = M_PI * p->radius * p->pressure_drop / o->lambda;
    o->K0 = o->mu0 * o->mu3;
    o->D0 = o->mu1 * o->mu3 * o->T;
    o->Mf = o->mu2 * o->mu3 * o->T * o->T;
    return RBS_OK;
}

/* u^k for a small k >= 0 by repeated multiplication */
static double small_power(double u, int k)
{
    double r = 1.0;
    for (int i = 0; i < k; i++)
        r *= u;
    return r;
}

/* n as a small integer power (0..8), or -1 */
static int small_exponent(double n)
{
    return (n >= 0.0 && n <= 8.0 && n == floor(n)) ? (int)n : -1;
}

double rbs_seal_ecc_factor(double eps, double n)
{
    const double u = 1.0 - eps * eps;
    /* Integer exponents (the defaults 3, 2 and the shipped 4) avoid pow() in the hot loop. */
    if (n == 0.0)
        return 1.0;
    if (n == floor(n) && fabs(n) <= 8.0) {
        const double r = small_power(u, (int)fabs(n));
        return n > 0 ? 1.0 / r : r;
    }
    return pow(u, -n);
}

void rbs_seal_ecc_prepare(const rbs_seal_params *p, rbs_seal_ecc *e)
{
    e->n1 = p->n1;
    e->n2 = p->n2;
    e->k1 = small_exponent(p->n1);
    e->k2 = small_exponent(p->n2);
}

void rbs_seal_ecc_factors(const rbs_seal_ecc *e, double eps, double *f1, double *f2)
{
    if (e->k1 >= 0 && e->k2 >= 0) { /* one division for both: (1/u)^k */
        const double iu = 1.0 / (1.0 - eps * eps);
        *f1 = small_power(iu, e->k1);
        *f2 = small_power(iu, e->k2);
        return;
    }
    *f1 = rbs_seal_ecc_factor(eps, e->n1);
    *f2 = rbs_seal_ecc_factor(eps, e->n2);
}

void rbs_seal_coeffs_eval(const rbs_seal_params *p, const rbs_seal_base *b, double eps, double tau,
                          rbs_seal_coeffs *o)
{
    o->K = b->K0 * rbs_seal_ecc_factor(eps, p->n1);
    o->D = b->D0 * rbs_seal_ecc_factor(eps, p->n2);
    o->Mf = b->Mf;
    o->tau = tau;
}

double rbs_seal_tau_trad(const rbs_seal_trad *t, double eps)
{
    /* (1-ε)^b as exp(b log(1-ε)): a few ulp from pow, about a quarter cheaper (it is called at every
     * right-hand side of the traditional method); b = 0 is exact */
    return t->b == 0.0 ? t->tau0 : t->tau0 * exp(t->b * log(1.0 - eps));
}

void rbs_seal_force(const rbs_seal_coeffs *c, double omega, double X, double Y, double Xd, double Yd,
                    double *Fx, double *Fy)
{
    const double kd = c->K - c->Mf * omega * omega * c->tau * c->tau; /* direct stiffness */
    const double kc = omega * c->D * c->tau;                          /* cross-coupled stiffness */
    const double cc = 2.0 * c->Mf * omega * c->tau;                   /* cross-coupled damping */
    *Fx = -(kd * X + kc * Y) - (c->D * Xd + cc * Yd);
    *Fy = -(-kc * X + kd * Y) - (-cc * Xd + c->D * Yd);
}

/* ---- the model record: [seal] model = muszynska ---- */

typedef struct muszynska_state {
    const rbs_seal_params *p;
    double omega;
} muszynska_state;

static void *muszynska_alloc(const rbs_seal_params *p)
{
    muszynska_state *s = calloc(1, sizeof *s);
    if (s)
        s->p = p;
    return s;
}

static void muszynska_free(void *state) { free(state); }

static int muszynska_prepare(void *state, double omega, rbs_error *err)
{
    (void)err;
    ((muszynska_state *)state)->omega = omega;
    return RBS_OK;
}

static void muszynska_force(const void *state, const rbs_seal_coeffs *c, double X, double Y, double Xd, double Yd,
                            double *Fx, double *Fy)
{
    rbs_seal_force(c, ((const muszynska_state *)state)->omega, X, Y, Xd, Yd, Fx, Fy);
}

/* F = −[kd kc; −kc kd](X, Y) − [D cc; −cc D](Xd, Yd) with kd = K − Mf Ω² τ², kc = Ω D τ, cc = 2 Mf Ω τ, each
 * a function of ε: ∂F/∂X = the matrix's column plus ∂F/∂ε ∂ε/∂X (the rotor's disk rows, rotor.c, are this) */
static void muszynska_force_jac(const void *state, const rbs_seal_coeffs *c, const rbs_seal_coeffs *dc, double ex,
                                double ey, double X, double Y, double Xd, double Yd, double *Fx, double *Fy,
                                double dFx[4], double dFy[4])
{
    const double W = ((const muszynska_state *)state)->omega;
    const double kd = c->K - c->Mf * W * W * c->tau * c->tau, kc = W * c->D * c->tau, cc = 2.0 * c->Mf * W * c->tau;
    const double dkd = dc->K - W * W * (dc->Mf * c->tau * c->tau + 2.0 * c->Mf * c->tau * dc->tau);
    const double dkc = W * (dc->D * c->tau + c->D * dc->tau), dcc = 2.0 * W * (dc->Mf * c->tau + c->Mf * dc->tau);
    rbs_seal_force(c, W, X, Y, Xd, Yd, Fx, Fy);
    const double gx = -(dkd * X + dkc * Y) - (dc->D * Xd + dcc * Yd);   /* ∂Fx/∂ε */
    const double gy = -(-dkc * X + dkd * Y) - (-dcc * Xd + dc->D * Yd); /* ∂Fy/∂ε */
    dFx[0] = -kd + gx * ex;
    dFx[1] = -kc + gx * ey;
    dFx[2] = -c->D;
    dFx[3] = -cc;
    dFy[0] = kc + gy * ex;
    dFy[1] = -kd + gy * ey;
    dFy[2] = cc;
    dFy[3] = -c->D;
}

static void muszynska_linear(const void *state, const rbs_seal_coeffs *c, double K[4], double C[4], double *M)
{
    const double W = ((const muszynska_state *)state)->omega;
    const double kd = c->K - c->Mf * c->tau * c->tau * W * W, kc = c->D * c->tau * W, cc = 2.0 * c->Mf * c->tau * W;
    K[0] = kd, K[1] = kc, K[2] = -kc, K[3] = kd;
    C[0] = c->D, C[1] = cc, C[2] = -cc, C[3] = c->D;
    *M = c->Mf;
}

static void muszynska_describe(const rbs_seal_params *p, char *buf, size_t len)
{
    snprintf(buf, len,
             "Muszynska's nonlinear seal force (paper Eq. 1) with K = K0 (1 - eps^2)^-%g, D = D0 (1 - eps^2)^-%g and "
             "the fluid's inertia Mf at the disk; K0, D0, Mf from Childs' short-seal coefficients (E with %s) of the "
             "method's v_z, z, tau; seal radius %.4g m, length %.4g m, radial clearance %.4g m, pressure drop %.4g Pa.",
             p->n1, p->n2, p->e_formula == RBS_E_PAPER ? "2 sigma, as printed" : "B sigma", p->radius, p->length,
             p->clearance, p->pressure_drop);
}

#define P(f) offsetof(rbs_seal_params, f)
static const rbs_model_param MUSZYNSKA_PARAMS[] = {
    {"n1", RBS_PARAM_NUMBER, P(n1), -10, 10, 0, 0, "-", "3", "K = K0 (1-eps^2)^-n1", NULL, 0, NULL},
    {"n2", RBS_PARAM_NUMBER, P(n2), -10, 10, 0, 0, "-", "2", "D = D0 (1-eps^2)^-n2", NULL, 0, NULL},
};
#undef P

const rbs_seal_type rbs_seal_type_muszynska = {
    .name = "muszynska",
    .title = "Childs' coefficients in Muszynska's force",
    .params = MUSZYNSKA_PARAMS,
    .n_params = sizeof MUSZYNSKA_PARAMS / sizeof MUSZYNSKA_PARAMS[0],
    .uses_source = 1,
    .alloc = muszynska_alloc,
    .free = muszynska_free,
    .prepare = muszynska_prepare,
    .force = muszynska_force,
    .force_jac = muszynska_force_jac,
    .linear_coefficients = muszynska_linear,
    .describe = muszynska_describe,
};
