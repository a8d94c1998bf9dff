/* rotor.c — right-hand side of the 3-mass rotor-bearing-seal model (paper Eq. 9, doc/method.md §3 dimensional
 * form), its static equilibrium and Jacobian.
 *
 * Disk:     m1 Ẍ1 = M1 E1 Ω² cos Ωt − D1 Ẋ1 − K1(X1−X2) − K2(X1−X3) + Fseal_x,   m1 = M1 + Mf
 *           m1 Ÿ1 = M1 E1 Ω² sin Ωt − M1 g − D1 Ẏ1 − K1(Y1−Y2) − K2(Y1−Y3) + Fseal_y
 * Journals: M2 Ẍ2 = −D2 Ẋ2 − K1(X2−X1) + FX(2),  M2 Ÿ2 = −D2 Ẏ2 − K1(Y2−Y1) + FY(2) − M2 g  (same for 3)
 * Fseal is the seal model's force (rbs/seal_model.h: Eq. (1) without its inertia term by default, seal.c) from
 * the coefficients K, D, Mf, τ at the disk's ε of the method's coefficient source (rbs/coeff_source.h:
 * traditional, coeff_trad.c; VP, coeff_vp.c, with its per-speed table), through its type record; F(2), F(3) the
 * bearing model's force (rbs/bearing_model.h: Capone's film, bearing.c, by default; a coefficient table,
 * bearing_table.c), through its type record.
 * Symmetric rotors (issue 24): where journals 2 and 3 are in bit-identical states, as a rotor with k1 = k2,
 * d2 = d3, m2 = m3 started symmetric stays in every stage, the RHS, the Jacobian and the tangent evaluate the
 * bearing model once for both (the same function of the same bits: results unchanged bit for bit). */
#include "rbs/rotor.h"

#include "rbs/coeff_source.h"
#include "rbs/rotor_type.h"
#include "rbs/seal_model.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rbs_rotor {
    const rbs_model *m;
    int method, unbalance;      /* method: the source's registry index (RBS_METHOD_*), -1 for another source */
    double omega;
    /* the coefficient source and its evaluation state (prepared per speed); cat = src->at (the hot call) */
    const rbs_coeff_source_type *src;
    void *cs;
    int (*cat)(const void *, double, rbs_seal_coeffs *);
    /* per-speed constants of the right-hand side (rbs_rotor_set_speed) */
    const rbs_bearing_type *bt; /* the bearing model and its evaluation state (prepared per speed) */
    void *bs;
    int (*bforce)(const void *, double, double, double, double, double *, double *); /* bt->force */
    const rbs_seal_type *st;    /* the seal model and its evaluation state (prepared per speed) */
    void *ss;
    double unb_amp, inv_m2, inv_m3;
    int have_speed, have_fast; /* the state above is for (omega, have_fast) */
    /* the topology (rbs/rotor_type.h) and its state: the rotor itself for threemass (the code below), which
     * the public functions run inline; another topology's own (its alloc), to which they dispatch */
    const rbs_rotor_type *tt;
    void *ts;
};

/* 1 when r is another topology than the threemass code of this file (the public functions dispatch) */
static inline int other_topology(const rbs_rotor *r) { return r->tt != &rbs_rotor_type_threemass; }

int rbs_rotor_new(rbs_rotor **out, const rbs_model *m, int method, rbs_error *err)
{
    *out = NULL;
    const rbs_coeff_source_type *src = method >= 0 ? rbs_coeff_source_at((size_t)method) : NULL;
    if (!src)
        return rbs_error_set(err, RBS_EINVAL, "no seal-coefficient method %d", method);
    return rbs_rotor_new_source(out, m, src, err);
}

int rbs_rotor_new_source(rbs_rotor **out, const rbs_model *m, const rbs_coeff_source_type *src, rbs_error *err)
{
    *out = NULL;
    if (!src)
        return rbs_error_set(err, RBS_EINVAL, "no seal-coefficient source");
    void *cs = NULL;
    int sst = src->alloc(m, &cs, err); /* first: a model without what the source reads fails before the rest */
    if (sst != RBS_OK)
        return sst;
    rbs_rotor *r = calloc(1, sizeof *r);
    if (!r) {
        src->free(cs);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    r->m = m;
    r->src = src;
    r->cs = cs;
    r->cat = src->at;
    r->method = rbs_coeff_source_index(src);
    r->unbalance = 1;
    r->bt = rbs_bearing_params_type(&m->bearing);
    r->bs = r->bt->alloc(&m->bearing);
    r->bforce = r->bt->force;
    if (!r->bs) {
        src->free(cs);
        free(r);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    r->st = rbs_seal_params_type(&m->seal);
    r->ss = r->st->alloc(&m->seal);
    if (!r->ss) {
        r->bt->free(r->bs);
        src->free(cs);
        free(r);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    r->inv_m2 = 1.0 / m->rotor.m2;
    r->inv_m3 = 1.0 / m->rotor.m3;
    r->tt = rbs_rotor_params_type(&m->rotor);
    r->ts = r;
    if (r->tt->alloc) {
        r->ts = NULL;
        const int tst = r->tt->alloc(m, &r->ts, err);
        if (tst != RBS_OK) {
            r->st->free(r->ss);
            r->bt->free(r->bs);
            src->free(cs);
            free(r);
            return tst;
        }
    }
    *out = r;
    return RBS_OK;
}

void rbs_rotor_free(rbs_rotor *r)
{
    if (!r)
        return;
    r->src->free(r->cs);
    r->bt->free(r->bs);
    r->st->free(r->ss);
    if (r->tt->alloc)
        r->tt->free(r->ts);
    free(r);
}

static int set_speed(rbs_rotor *r, double omega, int fast, rbs_error *err)
{
    r->omega = omega;
    if (other_topology(r)) /* its own per-speed part: no seal, bearing or source of this file's */
        return r->tt->prepare(r->ts, omega, fast, err);
    int bst = r->bt->prepare(r->bs, omega, err);
    if (bst == RBS_OK)
        bst = r->st->prepare(r->ss, omega, err);
    if (bst != RBS_OK)
        return bst;
    r->unb_amp = r->m->rotor.m1 * r->m->rotor.e1 * omega * omega;
    return r->src->prepare(r->cs, omega, fast, err);
}

int rbs_rotor_set_speed(rbs_rotor *r, double omega, int fast, rbs_error *err)
{
    if (!(omega > 0.0) || !isfinite(omega))
        return rbs_error_set(err, RBS_EINVAL, "speed %g rad/s must be > 0", omega);
    /* the same speed again (a history re-run, a repeated Floquet parameter): everything is as it was set */
    if (r->have_speed && omega == r->omega && fast == r->have_fast)
        return RBS_OK;
    r->have_speed = 0;
    const int st = set_speed(r, omega, fast, err);
    if (st == RBS_OK) {
        r->have_speed = 1;
        r->have_fast = fast;
    }
    return st;
}

/* The seal coefficients at eps (rbs_rotor_seal_at), the source's, inlined into the right-hand side. */
static inline int seal_at(const rbs_rotor *r, double eps, rbs_seal_coeffs *c)
{
    if (!r->st->uses_source) { /* a model without coefficients (none: a dry rotor): zeros, no added mass */
        *c = (rbs_seal_coeffs){0.0, 0.0, 0.0, 0.0};
        return 0;
    }
    return r->cat(r->cs, eps, c);
}

/* Another topology prepares none of this file's seal, bearing and source states: their accessors below report
 * "unavailable" (1) for it, zero coefficients, never clamped. */
int rbs_rotor_seal_at(const rbs_rotor *r, double eps, rbs_seal_coeffs *c)
{
    if (other_topology(r)) {
        *c = (rbs_seal_coeffs){0.0, 0.0, 0.0, 0.0};
        return 1;
    }
    return seal_at(r, eps, c);
}

int rbs_rotor_clamped(const rbs_rotor *r, const double *y)
{
    if (!r->src->clamped || other_topology(r))
        return 0;
    const double eps = sqrt(y[0] * y[0] + y[1] * y[1]) / r->m->seal.clearance;
    return r->src->clamped(r->cs, eps);
}

/* Unbalance force on the disk at time t (s), speed W (rad/s): M1 E1 W^2 (cos Wt, sin Wt) N, zero when the
 * rotor's unbalance is off. */
static inline void unbalance_force(const rbs_rotor *r, double W, double t, double *ux, double *uy)
{
    *ux = 0.0;
    *uy = 0.0;
    if (r->unbalance) {
        const double a = r->unb_amp; /* M1 E1 W² of this speed */
        *ux = a * cos(W * t);
        *uy = a * sin(W * t);
    }
}

/* Journals 2 and 3 in bit-identical states (X, Y, Ẋ, Ẏ): a symmetric rotor (k1 = k2, d2 = d3, m2 = m3, as every
 * shipped variant) started symmetric keeps them so through every stage of both integrators (the same
 * operations on the same bits), so the second bearing force is the first one's, exactly (issue 24: half the
 * film evaluations). Bits, not ==, so that −0 and +0 stay apart. */
static inline int same_journals(const double *y)
{
    uint64_t a[4], b[4];
    memcpy(a, y + 2, 2 * sizeof *y);
    memcpy(a + 2, y + 8, 2 * sizeof *y);
    memcpy(b, y + 4, 2 * sizeof *y);
    memcpy(b + 2, y + 10, 2 * sizeof *y);
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
}

/* The right-hand side from the seal coefficients c at the disk's ε and the unbalance (ux, uy) at t: the
 * seal and bearing forces and f (rbs_rotor_rhs and the fused rbs_rotor_rhs_jvp share it, so that their f is
 * one sequence of operations). Returns 1 when a bearing is out of range. */
__attribute__((always_inline)) /* one sequence of operations, no call in the hot RHS */
static inline int rhs_from(const rbs_rotor *r, const double *y, const rbs_seal_coeffs *cp, double ux, double uy,
                           double *f)
{
    const rbs_seal_coeffs c = *cp;
    const rbs_rotor_params *p = &r->m->rotor;
    const double X1 = y[0], Y1 = y[1], X2 = y[2], Y2 = y[3], X3 = y[4], Y3 = y[5];
    const double U1 = y[6], V1 = y[7], U2 = y[8], V2 = y[9], U3 = y[10], V3 = y[11];
    double Fsx, Fsy, F2x, F2y, F3x, F3y;
    r->st->force(r->ss, &c, X1, Y1, U1, V1, &Fsx, &Fsy);
    if (r->bforce(r->bs, X2, Y2, U2, V2, &F2x, &F2y))
        return 1;
    if (same_journals(y)) { /* the bearings' model is a function of its four inputs: the same bits out */
        F3x = F2x;
        F3y = F2y;
    } else if (r->bforce(r->bs, X3, Y3, U3, V3, &F3x, &F3y))
        return 1;
    const double im1 = 1.0 / (p->m1 + c.Mf);
    f[0] = U1;
    f[1] = V1;
    f[2] = U2;
    f[3] = V2;
    f[4] = U3;
    f[5] = V3;
    f[6] = (ux - p->d1 * U1 - p->k1 * (X1 - X2) - p->k2 * (X1 - X3) + Fsx) * im1;
    f[7] = (uy - p->m1 * p->g - p->d1 * V1 - p->k1 * (Y1 - Y2) - p->k2 * (Y1 - Y3) + Fsy) * im1;
    f[8] = (-p->d2 * U2 - p->k1 * (X2 - X1) + F2x) * r->inv_m2;
    f[9] = (-p->d2 * V2 - p->k1 * (Y2 - Y1) + F2y - p->m2 * p->g) * r->inv_m2;
    f[10] = (-p->d3 * U3 - p->k2 * (X3 - X1) + F3x) * r->inv_m3;
    f[11] = (-p->d3 * V3 - p->k2 * (Y3 - Y1) + F3y - p->m3 * p->g) * r->inv_m3;
    return 0;
}

/* the threemass right-hand side (rbs_rotor_rhs runs it inline: no call in the hot RHS) */
__attribute__((always_inline)) static inline int tm_rhs(double t, const double *y, double *f, void *ctx)
{
    const rbs_rotor *r = ctx;
    const double X1 = y[0], Y1 = y[1];
    const double eps = sqrt(X1 * X1 + Y1 * Y1) / r->m->seal.clearance; /* divided: contact exactly at ε >= 1 */
    if (!(eps < 1.0))
        return 1;
    rbs_seal_coeffs c;
    if (seal_at(r, eps, &c))
        return 1;
    double ux, uy;
    unbalance_force(r, r->omega, t, &ux, &uy);
    return rhs_from(r, y, &c, ux, uy, f);
}

/* RBS_NO_SPLIT: one function, not a test that calls the body (gcc's partial inlining split the topology test
 * from the threemass body, a call more per right-hand side: +0.7 % instructions of a simulation) */
#if defined(__GNUC__) && !defined(__clang__)
#define RBS_NO_SPLIT __attribute__((noipa))
#else
#define RBS_NO_SPLIT
#endif

RBS_NO_SPLIT int rbs_rotor_rhs(double t, const double *y, double *f, void *ctx)
{
    const rbs_rotor *r = ctx;
    if (other_topology(r))
        return r->tt->rhs(t, y, f, r->ts);
    return tm_rhs(t, y, f, ctx);
}

void rbs_rotor_static_residual(const rbs_rotor *r, const double *q, double *res)
{
    if (other_topology(r)) { /* the threemass's static balance only */
        for (size_t i = 0; i < r->tt->n_state / 2; i++)
            res[i] = NAN;
        return;
    }
    double y[RBS_NSTATE] = {0}, f[RBS_NSTATE];
    memcpy(y, q, 6 * sizeof(double));
    const rbs_rotor_params *p = &r->m->rotor;
    rbs_rotor still = *r; /* shallow copy: same tables, unbalance off */
    still.unbalance = 0;
    if (rbs_rotor_rhs(0.0, y, f, &still)) {
        for (int i = 0; i < 6; i++)
            res[i] = NAN;
        return;
    }
    /* forces = mass × acceleration (velocities are zero, no unbalance) */
    rbs_seal_coeffs c;
    const double eps = sqrt(q[0] * q[0] + q[1] * q[1]) / r->m->seal.clearance;
    rbs_rotor_seal_at(r, eps, &c);
    const double m1 = p->m1 + c.Mf;
    res[0] = m1 * f[6];
    res[1] = m1 * f[7];
    res[2] = p->m2 * f[8];
    res[3] = p->m2 * f[9];
    res[4] = p->m3 * f[10];
    res[5] = p->m3 * f[11];
}

void rbs_rotor_scales(const rbs_rotor *r, double *s)
{
    if (other_topology(r)) {
        r->tt->scales(r->ts, s);
        return;
    }
    const double C = r->m->seal.clearance, c = r->m->bearing.clearance;
    s[0] = s[1] = C;
    s[2] = s[3] = s[4] = s[5] = c;
    for (int i = 0; i < 6; i++)
        s[6 + i] = s[i] * r->omega;
}

static double max_norm(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return isfinite(m) ? m : INFINITY;
}

/* Force that measures the static residual: the weight, or for a vertical rotor (g = 0: no static load,
 * the equilibrium is the bearing centre) the film's force scale sP at this speed, so that the relative
 * residual stays defined. Below 1e-9 sP a weight is taken as no load. */
static double residual_scale(double weight, double sP)
{
    return weight > 1e-9 * sP ? weight : sP;
}

int rbs_rotor_equilibrium(const rbs_rotor *r, double *y, double *residual, rbs_error *err)
{
    if (other_topology(r))
        return r->tt->equilibrium(r->ts, y, residual, err);
    const rbs_rotor_params *p = &r->m->rotor;
    double sc[RBS_NSTATE];
    rbs_rotor_scales(r, sc);
    /* initial guess: each journal carries its share of the weight (the bearing model's static guess: an
     * Ocvirk film for Capone's) */
    const double sP = r->bt->load_scale(r->bs), ks = p->k1 + p->k2;
    const double Wt = residual_scale((p->m1 + p->m2 + p->m3) * p->g, sP);
    const double Wj[2] = {p->m2 * p->g + p->m1 * p->g * p->k1 / ks, p->m3 * p->g + p->m1 * p->g * p->k2 / ks};
    double q[6];
    for (int j = 0; j < 2; j++)
        r->bt->static_guess(r->bs, Wj[j], &q[2 + 2 * j], &q[3 + 2 * j]);
    q[0] = (p->k1 * q[2] + p->k2 * q[4]) / ks;
    q[1] = (p->k1 * q[3] + p->k2 * q[5]) / ks - p->m1 * p->g / ks;
    {   /* keep the disk guess inside the seal clearance */
        double e = hypot(q[0], q[1]) / sc[0];
        if (e > 0.5) {
            q[0] *= 0.5 / e;
            q[1] *= 0.5 / e;
        }
    }
    double res[6], rn;
    rbs_rotor_static_residual(r, q, res);
    rn = max_norm(res, 6) / Wt;
    int st = RBS_OK;
    for (int it = 0; it < 100 && rn > 1e-13; it++) {
        double J[36], dq[6];
        for (int k = 0; k < 6; k++) {
            double qp[6], qm[6], rp[6], rm[6], hk = 1e-7 * sc[k];
            memcpy(qp, q, sizeof q);
            memcpy(qm, q, sizeof q);
            qp[k] += hk;
            qm[k] -= hk;
            rbs_rotor_static_residual(r, qp, rp);
            rbs_rotor_static_residual(r, qm, rm);
            for (int i = 0; i < 6; i++)
                J[i * 6 + k] = (rp[i] - rm[i]) / (2.0 * hk);
        }
        for (int i = 0; i < 6; i++)
            dq[i] = -res[i];
        lapack_int piv[6];
        lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, J, 6, piv, dq, 1);
        if (info != 0) {
            st = rbs_error_set(err, RBS_ENUMERIC, "equilibrium at %g rad/s: singular Jacobian", r->omega);
            break;
        }
        double a = 1.0, qn[6], rnew[6], rnn = INFINITY;
        for (int ls = 0; ls < 40; ls++, a *= 0.5) {
            for (int i = 0; i < 6; i++)
                qn[i] = q[i] + a * dq[i];
            rbs_rotor_static_residual(r, qn, rnew);
            rnn = max_norm(rnew, 6) / Wt;
            if (rnn < (1.0 - 1e-4 * a) * rn)
                break;
        }
        if (!(rnn < rn)) {
            break; /* no further decrease possible: converged to round-off or stuck */
        }
        memcpy(q, qn, sizeof q);
        memcpy(res, rnew, sizeof res);
        rn = rnn;
    }
    if (st != RBS_OK)
        return st;
    if (!(rn < 1e-9))
        return rbs_error_set(err, RBS_ENUMERIC, "equilibrium at %g rad/s did not converge (residual %.3g of the weight, or of the film force scale when g = 0)",
                             r->omega, rn);
    memset(y, 0, RBS_NSTATE * sizeof *y);
    memcpy(y, q, sizeof q);
    if (residual)
        *residual = rn;
    return RBS_OK;
}

int rbs_rotor_jacobian(const rbs_rotor *rc, const double *y, double *J, rbs_error *err)
{
    if (other_topology(rc))
        return rc->tt->jacobian(rc->ts, y, J, err);
    rbs_rotor still = *rc; /* shallow copy: same tables, unbalance off (autonomous part) */
    still.unbalance = 0;
    const rbs_rotor *r = &still;
    double sc[RBS_NSTATE];
    rbs_rotor_scales(r, sc);
    int st = RBS_OK;
    for (int k = 0; k < RBS_NSTATE && st == RBS_OK; k++) {
        double yp[RBS_NSTATE], ym[RBS_NSTATE], fp[RBS_NSTATE], fm[RBS_NSTATE];
        const double hk = 6e-6 * sc[k];
        memcpy(yp, y, sizeof yp);
        memcpy(ym, y, sizeof ym);
        yp[k] += hk;
        ym[k] -= hk;
        if (rbs_rotor_rhs(0.0, yp, fp, &still) || rbs_rotor_rhs(0.0, ym, fm, &still)) {
            st = rbs_error_set(err, RBS_ENUMERIC, "Jacobian at %g rad/s: state outside the model range", r->omega);
            break;
        }
        for (int i = 0; i < RBS_NSTATE; i++)
            J[i * RBS_NSTATE + k] = (fp[i] - fm[i]) / (2.0 * hk);
    }
    return st;
}

double rbs_rotor_speed(const rbs_rotor *r) { return r->omega; }
int rbs_rotor_method(const rbs_rotor *r) { return r->method; }
const rbs_model *rbs_rotor_model(const rbs_rotor *r) { return r->m; }
const rbs_coeff_source_type *rbs_rotor_source(const rbs_rotor *r) { return r->src; }
size_t rbs_rotor_table_size(const rbs_rotor *r) { return r->src->table_size ? r->src->table_size(r->cs) : 0; }
double rbs_rotor_table_error(const rbs_rotor *r) { return r->src->table_error ? r->src->table_error(r->cs) : 0.0; }
void rbs_rotor_set_unbalance(rbs_rotor *r, int on)
{
    r->unbalance = on;
    if (other_topology(r))
        r->tt->set_unbalance(r->ts, on);
}
const rbs_rotor_type *rbs_rotor_topology(const rbs_rotor *r) { return r->tt; }
size_t rbs_rotor_nstate(const rbs_rotor *r) { return r->tt->n_state; }
size_t rbs_rotor_nstations(const rbs_rotor *r) { return r->tt->n_stations; }
const char *rbs_rotor_station_name(const rbs_rotor *r, size_t k)
{
    return k < r->tt->n_stations ? r->tt->stations[k] : NULL;
}
const char *rbs_rotor_type_name(const rbs_rotor *r) { return r->tt->name; }

int rbs_rotor_bearing_force(const rbs_rotor *r, double X, double Y, double Xd, double Yd, double *Fx, double *Fy)
{
    if (other_topology(r)) {
        *Fx = *Fy = 0.0;
        return 1;
    }
    return r->bt->force(r->bs, X, Y, Xd, Yd, Fx, Fy);
}

int rbs_rotor_bearing_coeffs(const rbs_rotor *r, double X, double Y, double K[4], double C[4])
{
    if (other_topology(r)) {
        memset(K, 0, 4 * sizeof *K);
        memset(C, 0, 4 * sizeof *C);
        return 1;
    }
    return r->bt->linear_coefficients(r->bs, X, Y, K, C);
}

int rbs_rotor_seal_force(const rbs_rotor *r, double X, double Y, double Xd, double Yd, double *Fx, double *Fy)
{
    rbs_seal_coeffs c;
    const double eps = hypot(X, Y) / r->m->seal.clearance;
    if (other_topology(r) || !(eps < 1.0) || seal_at(r, eps, &c)) /* contact, as the right-hand side */
        return 1;
    r->st->force(r->ss, &c, X, Y, Xd, Yd, Fx, Fy);
    return 0;
}

int rbs_rotor_seal_linear(const rbs_rotor *r, const rbs_seal_coeffs *c, double K[4], double C[4], double *M)
{
    r->st->linear_coefficients(r->ss, c, K, C, M);
    return 0;
}

/* ---- Analytic Jacobian ∂f/∂y of the full right-hand side (with the unbalance when it is on). ----
 * Chain rule through the seal coefficients' eccentricity dependence (ε = √(X1²+Y1²)/C), their slopes d/dε
 * from the coefficient source (at_d: traditional K0(1−ε²)^−n1, D0(1−ε²)^−n2, τ0(1−ε)^b; VP the same factors
 * times the 1-D table's interpolant and its Lagrange slope, so that the Jacobian is the exact derivative of
 * what the RHS evaluates). m1 = M1 + Mf(ε) divides the disk rows, so its slope enters them too. Bearings:
 * the model's force_jac. */

/* Seal coefficients at eps and their derivatives d/dε (K, D, Mf, τ). Returns non-zero when out of range. */
static int seal_at_d(const rbs_rotor *r, double eps, rbs_seal_coeffs *c, rbs_seal_coeffs *dc)
{
    if (!r->st->uses_source) {
        *c = *dc = (rbs_seal_coeffs){0.0, 0.0, 0.0, 0.0};
        return 0;
    }
    return r->src->at_d(r->cs, eps, c, dc);
}

/* 1 when the disk rows are formed inline (Muszynska's form, as the bearing's Capone film keeps its
 * forward-mode path): Muszynska's model, and a model that reads no coefficients (none), whose zero
 * coefficients make those rows the dry rotor's exactly — so that their Jacobians and J·w stay what they
 * were to the last bit. Any other model's rows come from its force_jac (seal_rows_model). */
static inline int seal_rows_inline(const rbs_rotor *r)
{
    return r->st == &rbs_seal_type_muszynska || !r->st->uses_source;
}

/* The disk rows 6 and 7 of the Jacobian (entries 0, 1, 2, 4, 6, 7 and 0, 1, 3, 5, 6, 7) from the seal
 * model's force_jac (a model whose rows are not inline, seal_rows_inline). */
static int seal_rows_model(const rbs_rotor *r, double t, const double *y, const rbs_seal_coeffs *c,
                           const rbs_seal_coeffs *dc, double ex, double ey, double *r6, double *r7)
{
    const rbs_rotor_params *p = &r->m->rotor;
    const double X1 = y[0], Y1 = y[1], U1 = y[6], V1 = y[7];
    double Fsx, Fsy, dFx[4], dFy[4], ux, uy;
    r->st->force_jac(r->ss, c, dc, ex, ey, X1, Y1, U1, V1, &Fsx, &Fsy, dFx, dFy);
    unbalance_force(r, r->omega, t, &ux, &uy);
    const double m1 = p->m1 + c->Mf;
    const double N6 = ux - p->d1 * U1 - p->k1 * (X1 - y[2]) - p->k2 * (X1 - y[4]) + Fsx;
    const double N7 = uy - p->m1 * p->g - p->d1 * V1 - p->k1 * (Y1 - y[3]) - p->k2 * (Y1 - y[5]) + Fsy;
    r6[0] = (-p->k1 - p->k2 + dFx[0] - N6 / m1 * dc->Mf * ex) / m1;
    r6[1] = (dFx[1] - N6 / m1 * dc->Mf * ey) / m1;
    r6[2] = p->k1 / m1;
    r6[4] = p->k2 / m1;
    r6[6] = (-p->d1 + dFx[2]) / m1;
    r6[7] = dFx[3] / m1;
    r7[0] = (dFy[0] - N7 / m1 * dc->Mf * ex) / m1;
    r7[1] = (-p->k1 - p->k2 + dFy[1] - N7 / m1 * dc->Mf * ey) / m1;
    r7[3] = p->k1 / m1;
    r7[5] = p->k2 / m1;
    r7[6] = dFy[2] / m1;
    r7[7] = (-p->d1 + dFy[3]) / m1;
    return 0;
}

int rbs_rotor_jacobian_analytic(double t, const double *y, double *J, void *ctx)
{
    const rbs_rotor *r = ctx;
    if (other_topology(r))
        return r->tt->jacobian_analytic(t, y, J, r->ts);
    const rbs_model *m = r->m;
    const rbs_rotor_params *p = &m->rotor;
    const double W = r->omega, C = m->seal.clearance;
    const double X1 = y[0], Y1 = y[1], U1 = y[6], V1 = y[7];
    const double rad = sqrt(X1 * X1 + Y1 * Y1), eps = rad / C;
    if (!(eps < 1.0))
        return 1;
    rbs_seal_coeffs c, dc;
    if (seal_at_d(r, eps, &c, &dc))
        return 1;
    double F2x, F2y, F3x, F3y, d2x[4], d2y[4], d3x[4], d3y[4];
    if (r->bt->force_jac(r->bs, y[2], y[3], y[8], y[9], &F2x, &F2y, d2x, d2y))
        return 1;
    if (same_journals(y)) {
        F3x = F2x;
        F3y = F2y;
        memcpy(d3x, d2x, sizeof d3x);
        memcpy(d3y, d2y, sizeof d3y);
    } else if (r->bt->force_jac(r->bs, y[4], y[5], y[10], y[11], &F3x, &F3y, d3x, d3y))
        return 1;
    const int n = RBS_NSTATE;
    memset(J, 0, (size_t)(n * n) * sizeof *J);
    for (int i = 0; i < 6; i++)
        J[i * n + 6 + i] = 1.0;
    /* seal: F = −[kd kc; −kc kd](X, Y) − [D cc; −cc D](U, V) */
    const double kd = c.K - c.Mf * W * W * c.tau * c.tau, kc = W * c.D * c.tau, cc = 2.0 * c.Mf * W * c.tau;
    const double dkd = dc.K - W * W * (dc.Mf * c.tau * c.tau + 2.0 * c.Mf * c.tau * dc.tau);
    const double dkc = W * (dc.D * c.tau + c.D * dc.tau), dcc = 2.0 * W * (dc.Mf * c.tau + c.Mf * dc.tau);
    const double ex = rad > 0.0 ? X1 / (rad * C) : 0.0, ey = rad > 0.0 ? Y1 / (rad * C) : 0.0; /* ∂ε/∂X1, ∂ε/∂Y1 */
    const double Fsx = -(kd * X1 + kc * Y1) - (c.D * U1 + cc * V1);
    const double Fsy = -(-kc * X1 + kd * Y1) - (-cc * U1 + c.D * V1);
    const double gx = -(dkd * X1 + dkc * Y1) - (dc.D * U1 + dcc * V1);   /* ∂Fsx/∂ε */
    const double gy = -(-dkc * X1 + dkd * Y1) - (-dcc * U1 + dc.D * V1); /* ∂Fsy/∂ε */
    double ux, uy;
    unbalance_force(r, W, t, &ux, &uy);
    const double m1 = p->m1 + c.Mf;
    const double N6 = ux - p->d1 * U1 - p->k1 * (X1 - y[2]) - p->k2 * (X1 - y[4]) + Fsx;
    const double N7 = uy - p->m1 * p->g - p->d1 * V1 - p->k1 * (Y1 - y[3]) - p->k2 * (Y1 - y[5]) + Fsy;
    double *r6 = J + 6 * n, *r7 = J + 7 * n;
    r6[0] = (-p->k1 - p->k2 - kd + gx * ex - N6 / m1 * dc.Mf * ex) / m1;
    r6[1] = (-kc + gx * ey - N6 / m1 * dc.Mf * ey) / m1;
    r6[2] = p->k1 / m1;
    r6[4] = p->k2 / m1;
    r6[6] = (-p->d1 - c.D) / m1;
    r6[7] = -cc / m1;
    r7[0] = (kc + gy * ex - N7 / m1 * dc.Mf * ex) / m1;
    r7[1] = (-p->k1 - p->k2 - kd + gy * ey - N7 / m1 * dc.Mf * ey) / m1;
    r7[3] = p->k1 / m1;
    r7[5] = p->k2 / m1;
    r7[6] = cc / m1;
    r7[7] = (-p->d1 - c.D) / m1;
    if (!seal_rows_inline(r))
        seal_rows_model(r, t, y, &c, &dc, ex, ey, r6, r7);
    /* journals: rows 8, 9 (journal 2, states 2, 3, 8, 9) and 10, 11 (journal 3, states 4, 5, 10, 11) */
    const double kj[2] = {p->k1, p->k2}, dj[2] = {p->d2, p->d3}, mj[2] = {p->m2, p->m3};
    const double *dx[2] = {d2x, d3x}, *dy[2] = {d2y, d3y};
    for (int j = 0; j < 2; j++) {
        double *rx = J + (8 + 2 * j) * n, *ry = J + (9 + 2 * j) * n;
        const int ix = 2 + 2 * j, iu = 8 + 2 * j;
        const int col[4] = {ix, ix + 1, iu, iu + 1};
        for (int k = 0; k < 4; k++) {
            rx[col[k]] = dx[j][k] / mj[j];
            ry[col[k]] = dy[j][k] / mj[j];
        }
        rx[ix] -= kj[j] / mj[j];
        ry[ix + 1] -= kj[j] / mj[j];
        rx[0] += kj[j] / mj[j];
        ry[1] += kj[j] / mj[j];
        rx[iu] -= dj[j] / mj[j];
        ry[iu + 1] -= dj[j] / mj[j];
    }
    return 0;
}

/* The bearing force's derivative along w4 = (dX, dY, dXd, dYd) of one journal: Capone's film by one
 * forward-mode direction (no Jacobian formed, the Lyapunov tangent's fast path), any other bearing model
 * from its own Jacobian (the record's force_jac), so that the tangent is the model's. */
static int bearing_dir(const rbs_rotor *r, double X, double Y, double Xd, double Yd, const double *w4, double *gx,
                       double *gy)
{
    if (r->bt == &rbs_bearing_type_capone)
        return rbs_bearing_force_dir(&r->m->bearing, r->omega, X, Y, Xd, Yd, w4, gx, gy);
    double Fx, Fy, dx[4], dy[4];
    if (r->bt->force_jac(r->bs, X, Y, Xd, Yd, &Fx, &Fy, dx, dy))
        return 1;
    *gx = dx[0] * w4[0] + dx[1] * w4[1] + dx[2] * w4[2] + dx[3] * w4[3];
    *gy = dy[0] * w4[0] + dy[1] * w4[1] + dy[2] * w4[2] + dy[3] * w4[3];
    return 0;
}

/* J·w from the seal coefficients c, their slopes dc at the disk's ε = rad / C and the unbalance (ux, uy) at t
 * (rbs_rotor_jvp and the fused rbs_rotor_rhs_jvp share it: one sequence of operations). Returns 1 when a
 * bearing is out of range. */
__attribute__((always_inline))
static inline int jvp_from(const rbs_rotor *r, double t, const double *y, const double *w, const rbs_seal_coeffs *cp,
                           const rbs_seal_coeffs *dcp, double rad, double ux, double uy, double *Jw)
{
    const rbs_seal_coeffs c = *cp, dc = *dcp;
    const rbs_model *m = r->m;
    const rbs_rotor_params *p = &m->rotor;
    const double W = r->omega, C = m->seal.clearance;
    const double X1 = y[0], Y1 = y[1], U1 = y[6], V1 = y[7];
    double g2x, g2y, g3x, g3y;
    const double w2[4] = {w[2], w[3], w[8], w[9]}, w3[4] = {w[4], w[5], w[10], w[11]};
    if (r->bt == &rbs_bearing_type_capone && same_journals(y)) { /* one film state, two tangent directions */
        double gF[2][2];
        if (rbs_bearing_force_dir2(&r->m->bearing, r->omega, y[2], y[3], y[8], y[9], w2, w3, gF))
            return 1;
        g2x = gF[0][0], g2y = gF[0][1], g3x = gF[1][0], g3y = gF[1][1];
    } else {
        if (bearing_dir(r, y[2], y[3], y[8], y[9], w2, &g2x, &g2y))
            return 1;
        if (bearing_dir(r, y[4], y[5], y[10], y[11], w3, &g3x, &g3y))
            return 1;
    }
    for (int i = 0; i < 6; i++)
        Jw[i] = w[6 + i];
    /* the disk rows as rbs_rotor_jacobian_analytic forms them, applied to w */
    const double kd = c.K - c.Mf * W * W * c.tau * c.tau, kc = W * c.D * c.tau, cc = 2.0 * c.Mf * W * c.tau;
    const double dkd = dc.K - W * W * (dc.Mf * c.tau * c.tau + 2.0 * c.Mf * c.tau * dc.tau);
    const double dkc = W * (dc.D * c.tau + c.D * dc.tau), dcc = 2.0 * W * (dc.Mf * c.tau + c.Mf * dc.tau);
    const double ex = rad > 0.0 ? X1 / (rad * C) : 0.0, ey = rad > 0.0 ? Y1 / (rad * C) : 0.0;
    const double Fsx = -(kd * X1 + kc * Y1) - (c.D * U1 + cc * V1);
    const double Fsy = -(-kc * X1 + kd * Y1) - (-cc * U1 + c.D * V1);
    const double gx = -(dkd * X1 + dkc * Y1) - (dc.D * U1 + dcc * V1);
    const double gy = -(-dkc * X1 + dkd * Y1) - (-dcc * U1 + dc.D * V1);
    const double m1 = p->m1 + c.Mf;
    const double N6 = ux - p->d1 * U1 - p->k1 * (X1 - y[2]) - p->k2 * (X1 - y[4]) + Fsx;
    const double N7 = uy - p->m1 * p->g - p->d1 * V1 - p->k1 * (Y1 - y[3]) - p->k2 * (Y1 - y[5]) + Fsy;
    Jw[6] = ((-p->k1 - p->k2 - kd + gx * ex - N6 / m1 * dc.Mf * ex) * w[0] + (-kc + gx * ey - N6 / m1 * dc.Mf * ey) * w[1] +
             p->k1 * w[2] + p->k2 * w[4] + (-p->d1 - c.D) * w[6] - cc * w[7]) / m1;
    Jw[7] = ((kc + gy * ex - N7 / m1 * dc.Mf * ex) * w[0] + (-p->k1 - p->k2 - kd + gy * ey - N7 / m1 * dc.Mf * ey) * w[1] +
             p->k1 * w[3] + p->k2 * w[5] + cc * w[6] + (-p->d1 - c.D) * w[7]) / m1;
    if (!seal_rows_inline(r)) { /* any other seal model: its rows (seal_rows_model) applied to w */
        double r6[RBS_NSTATE] = {0}, r7[RBS_NSTATE] = {0};
        seal_rows_model(r, t, y, &c, &dc, ex, ey, r6, r7);
        Jw[6] = Jw[7] = 0.0;
        for (int k = 0; k < 8; k++) {
            Jw[6] += r6[k] * w[k];
            Jw[7] += r7[k] * w[k];
        }
    }
    /* journals: F/m − k (X_j − X1)/m − d U_j/m */
    Jw[8] = (g2x - p->k1 * (w[2] - w[0]) - p->d2 * w[8]) / p->m2;
    Jw[9] = (g2y - p->k1 * (w[3] - w[1]) - p->d2 * w[9]) / p->m2;
    Jw[10] = (g3x - p->k2 * (w[4] - w[0]) - p->d3 * w[10]) / p->m3;
    Jw[11] = (g3y - p->k2 * (w[5] - w[1]) - p->d3 * w[11]) / p->m3;
    return 0;
}

/* What J·w (and the fused f) read at a state: the disk's radius, the seal coefficients and slopes at its ε, the
 * unbalance force. 1 when ε >= 1 or the source cannot give them. */
__attribute__((always_inline)) static inline int tangent_inputs(const rbs_rotor *r, double t, const double *y,
                                                                double *rad, rbs_seal_coeffs *c,
                                                                rbs_seal_coeffs *dc, double *ux, double *uy)
{
    const double X1 = y[0], Y1 = y[1];
    *rad = sqrt(X1 * X1 + Y1 * Y1);
    const double eps = *rad / r->m->seal.clearance;
    if (!(eps < 1.0))
        return 1;
    if (seal_at_d(r, eps, c, dc))
        return 1;
    unbalance_force(r, r->omega, t, ux, uy);
    return 0;
}

int rbs_rotor_jvp(double t, const double *y, const double *w, double *Jw, void *ctx)
{
    const rbs_rotor *r = ctx;
    if (other_topology(r))
        return r->tt->jvp(t, y, w, Jw, r->ts);
    double rad, ux, uy;
    rbs_seal_coeffs c, dc;
    if (tangent_inputs(r, t, y, &rad, &c, &dc, &ux, &uy))
        return 1;
    return jvp_from(r, t, y, w, &c, &dc, rad, ux, uy, Jw);
}

/* f and J·w at one state: ε, the seal coefficients (the source's at_d, whose c is its at's bit for bit: the
 * same operations, checked in tests/test_rotor.c), the symmetric-journal test and the unbalance's cos/sin once
 * for both. The bearing films stay two: the RHS's (reciprocal form, rbs_bearing_force_dimless) and the
 * tangent's forward-mode pass are different sequences of operations, and sharing one would change the bits. */
int rbs_rotor_rhs_jvp(double t, const double *y, const double *w, double *f, double *Jw, void *ctx)
{
    const rbs_rotor *r = ctx;
    if (other_topology(r))
        return r->tt->rhs_jvp(t, y, w, f, Jw, r->ts);
    double rad, ux, uy;
    rbs_seal_coeffs c, dc;
    if (tangent_inputs(r, t, y, &rad, &c, &dc, &ux, &uy))
        return 1;
    if (rhs_from(r, y, &c, ux, uy, f))
        return 1;
    return jvp_from(r, t, y, w, &c, &dc, rad, ux, uy, Jw);
}

int rbs_rotor_jacobian_ode(double t, const double *y, double *J, double *ft, void *ctx)
{
    const rbs_rotor *r = ctx;
    if (other_topology(r))
        return r->tt->jacobian_ode(t, y, J, ft, r->ts);
    if (rbs_rotor_jacobian_analytic(t, y, J, ctx))
        return 1;
    memset(ft, 0, RBS_NSTATE * sizeof *ft);
    if (r->unbalance) {
        /* d/dt of M1 E1 Ω² (cos Ωt, sin Ωt) / m1, m1 = M1 + Mf(ε) (no t dependence) */
        rbs_seal_coeffs c;
        const double eps = sqrt(y[0] * y[0] + y[1] * y[1]) / r->m->seal.clearance;
        if (seal_at(r, eps, &c))
            return 1;
        const double a = r->unb_amp * r->omega / (r->m->rotor.m1 + c.Mf);
        ft[6] = -a * sin(r->omega * t);
        ft[7] = a * cos(r->omega * t);
    }
    return 0;
}

/* ---- the threemass topology's record (rbs/rotor_type.h): the code above, its state the rotor itself ---- */

void rbs_rotor_disk_linear(const rbs_rotor *r, const double *y, double W, double *mass, double *unbalance)
{
    if (other_topology(r)) {
        r->tt->disk_linear(r->ts, y, W, mass, unbalance);
        return;
    }
    const rbs_model *m = r->m;
    rbs_seal_coeffs c;
    rbs_rotor_seal_at(r, sqrt(y[0] * y[0] + y[1] * y[1]) / m->seal.clearance, &c);
    *mass = m->rotor.m1 + c.Mf;
    *unbalance = m->rotor.m1 * m->rotor.e1 * W * W;
}

static int tm_prepare(void *state, double omega, int fast, rbs_error *err)
{
    return rbs_rotor_set_speed(state, omega, fast, err);
}
static void tm_set_unbalance(void *state, int on) { rbs_rotor_set_unbalance(state, on); }
static int tm_equilibrium(const void *state, double *y, double *residual, rbs_error *err)
{
    return rbs_rotor_equilibrium(state, y, residual, err);
}
static int tm_jacobian(const void *state, const double *y, double *J, rbs_error *err)
{
    return rbs_rotor_jacobian(state, y, J, err);
}
static void tm_scales(const void *state, double *s) { rbs_rotor_scales(state, s); }
static void tm_disk_linear(const void *state, const double *y, double W, double *mass, double *unbalance)
{
    rbs_rotor_disk_linear(state, y, W, mass, unbalance);
}
static void tm_describe(const rbs_model *m, char *buf, size_t len)
{
    const rbs_rotor_params *p = &m->rotor;
    snprintf(buf, len,
             "Three masses: the disk (M1 = %g kg, eccentricity %g m) on a shaft of stiffness k1 = %g N/m and "
             "k2 = %g N/m to two journals (M2 = %g kg, M3 = %g kg) in the bearings; damping d1 = %g, d2 = %g, "
             "d3 = %g N s/m; the seal acts on the disk.",
             p->m1, p->e1, p->k1, p->k2, p->m2, p->m3, p->d1, p->d2, p->d3);
}

static const char *const TM_STATIONS[] = {"disk", "journal 2", "journal 3"};
static const char *const TM_COORDS[] = {"x1", "y1", "x2", "y2", "x3", "y3"};
static const int TM_AXIAL[] = {1, 0, 2}; /* journal 2, disk, journal 3 */

const rbs_rotor_type rbs_rotor_type_threemass = {
    .name = "threemass",
    .title = "the disk on a flexible shaft between two journal bearings (paper Eq. 9)",
    .n_state = RBS_NSTATE,
    .n_stations = 3,
    .stations = TM_STATIONS,
    .coords = TM_COORDS,
    .axial = TM_AXIAL,
    .summary = NULL,
    .params = NULL, /* the [rotor] keys of the variant table (src/io/variant_keys.c) */
    .n_params = 0,
    .alloc = NULL,  /* the rotor context is the state */
    .free = NULL,
    .prepare = tm_prepare,
    .set_unbalance = tm_set_unbalance,
    .rhs = rbs_rotor_rhs,
    .jacobian_analytic = rbs_rotor_jacobian_analytic,
    .jacobian_ode = rbs_rotor_jacobian_ode,
    .jvp = rbs_rotor_jvp,
    .rhs_jvp = rbs_rotor_rhs_jvp,
    .equilibrium = tm_equilibrium,
    .jacobian = tm_jacobian,
    .scales = tm_scales,
    .disk_linear = tm_disk_linear,
    .describe = tm_describe,
};
