/* bearing.c — Capone's closed-form force of the short (Ocvirk) journal bearing with a half (Gümbel) film,
 * G. Capone, "Orbital motions of rigid symmetric rotor supported on journal bearings", La Meccanica
 * Italiana 199 (1986); as given in doc/method.md §3.5 with the robust α = atan2(y + 2x', x − 2y') − π.
 *
 * With r = √((x−2y')² + (y+2x')²): cos α = −(x−2y')/r, sin α = −(y+2x')/r, so no sin/cos is called; the
 * quotients share the reciprocals 1/r and 1/(1 − ρ²) (tests/test_bearing.c checks the result against the
 * textbook form with atan2, cos α, sin α and one division per quotient to ~1e-14 over a dense grid).
 * Checks (tests/test_bearing.c): quadrature of the Ocvirk pressure, static limits
 * fx = −4ε²/(1−ε²)², fy = πε/(1−ε²)^{3/2} at (x, y) = (ε, 0).
 * Centre (ρ → 0, a vertical rotor's equilibrium): w and v are bounded by ρ, so G, V, S stay finite and the
 * only 0/0 is r = 0 (squeeze and wedge cancel), whose limit is f = 0; near the centre
 * f = (−π(y + 2x'), π(x − 2y')) + O(ρ r) (checked in tests/test_rotor.c).
 * The end of the file is the model's record for the bearing interface (rbs/bearing_model.h): the force at a
 * prepared speed, its exact Jacobian, K and C by central differences, Ocvirk's static solution as the
 * equilibrium's start (as rotor.c had them before the interface). */
#include "rbs/bearing.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

int rbs_bearing_force_dimless(double x, double y, double xp, double yp, double *fx, double *fy)
{
    const double rho2 = x * x + y * y;
    if (!(rho2 < 1.0)) {
        *fx = 0.0;
        *fy = 0.0;
        return 1;
    }
    const double ax = x - 2.0 * yp, ay = y + 2.0 * xp;
    const double r2 = ax * ax + ay * ay;
    if (r2 == 0.0) { /* squeeze and wedge cancel: no pressure anywhere */
        *fx = 0.0;
        *fy = 0.0;
        return 0;
    }
    /* three divisions (1/r, 1/u, S) instead of one per quotient; 1/√u as √(1/u) */
    const double r = sqrt(r2), ir = 1.0 / r;
    const double ca = -ax * ir, sa = -ay * ir;
    const double u = 1.0 - rho2, iu = 1.0 / u, isu = sqrt(iu);
    const double w = y * ca - x * sa;      /* y cos α − x sin α */
    const double v = x * ca + y * sa;      /* x cos α + y sin α */
    const double G = 2.0 * isu * (M_PI_2 + atan(w * isu));
    const double V = (2.0 + w * G) * iu;
    const double S = v / (1.0 - v * v);
    const double pre = -r * iu;
    *fx = pre * (3.0 * x * V - sa * G - 2.0 * ca * S);
    *fy = pre * (3.0 * y * V + ca * G - 2.0 * sa * S);
    return 0;
}

double rbs_bearing_scale(const rbs_bearing_params *b, double omega)
{
    const double Rc = b->radius / b->clearance, ld = b->length / (2.0 * b->radius);
    return b->viscosity * omega * b->radius * b->length * Rc * Rc * ld * ld;
}

void rbs_bearing_prepare(const rbs_bearing_params *b, double omega, rbs_bearing_at_speed *k)
{
    k->c = b->clearance;
    k->inv_cw = 1.0 / (b->clearance * omega);
    k->scale = rbs_bearing_scale(b, omega);
}

int rbs_bearing_force_prepared(const rbs_bearing_at_speed *k, double X, double Y, double Xd, double Yd, double *Fx,
                               double *Fy)
{
    double fx, fy;
    /* positions divided (contact exactly at ρ = 1: X = c gives x = 1), velocities multiplied */
    const int contact = rbs_bearing_force_dimless(X / k->c, Y / k->c, Xd * k->inv_cw, Yd * k->inv_cw, &fx, &fy);
    *Fx = k->scale * fx;
    *Fy = k->scale * fy;
    return contact;
}

int rbs_bearing_force(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                      double *Fx, double *Fy)
{
    rbs_bearing_at_speed k;
    rbs_bearing_prepare(b, omega, &k);
    return rbs_bearing_force_prepared(&k, X, Y, Xd, Yd, Fx, Fy);
}

/* Derivatives of the dimensionless Capone force: forward-mode differentiation of the same expression
 * sequence as rbs_bearing_force_dimless (each intermediate carries its gradient in (x, y, x', y')). */
typedef struct { double v, d[4]; } bdual;

static bdual bd_var(double v, int k)
{
    bdual r = {v, {0, 0, 0, 0}};
    r.d[k] = 1.0;
    return r;
}
static bdual bd_lin(double a, bdual p, double b, bdual q) /* a p + b q */
{
    bdual r = {a * p.v + b * q.v, {0}};
    for (int k = 0; k < 4; k++)
        r.d[k] = a * p.d[k] + b * q.d[k];
    return r;
}
static bdual bd_mul(bdual p, bdual q)
{
    bdual r = {p.v * q.v, {0}};
    for (int k = 0; k < 4; k++)
        r.d[k] = p.d[k] * q.v + p.v * q.d[k];
    return r;
}
static bdual bd_div(bdual p, bdual q)
{
    bdual r = {p.v / q.v, {0}};
    for (int k = 0; k < 4; k++)
        r.d[k] = (p.d[k] - r.v * q.d[k]) / q.v;
    return r;
}
static bdual bd_fun(bdual p, double f, double fp) /* g(p) with g = f, g' = fp at p.v */
{
    bdual r = {f, {0}};
    for (int k = 0; k < 4; k++)
        r.d[k] = fp * p.d[k];
    return r;
}
static bdual bd_const(double v)
{
    bdual r = {v, {0, 0, 0, 0}};
    return r;
}

int rbs_bearing_force_dimless_jac(double x, double y, double xp, double yp, double *fx, double *fy,
                                  double dfx[4], double dfy[4])
{
    for (int k = 0; k < 4; k++)
        dfx[k] = dfy[k] = 0.0;
    const double rho2 = x * x + y * y;
    if (!(rho2 < 1.0)) {
        *fx = *fy = 0.0;
        return 1;
    }
    const bdual X = bd_var(x, 0), Y = bd_var(y, 1), XP = bd_var(xp, 2), YP = bd_var(yp, 3);
    const bdual ax = bd_lin(1.0, X, -2.0, YP), ay = bd_lin(1.0, Y, 2.0, XP);
    const double rv = sqrt(ax.v * ax.v + ay.v * ay.v);
    if (rv == 0.0) {
        *fx = *fy = 0.0;
        return 0;
    }
    const bdual r2 = bd_lin(1.0, bd_mul(ax, ax), 1.0, bd_mul(ay, ay));
    const bdual r = bd_fun(r2, rv, 0.5 / rv);
    const bdual ca = bd_lin(-1.0, bd_div(ax, r), 0.0, r), sa = bd_lin(-1.0, bd_div(ay, r), 0.0, r);
    const bdual u = bd_lin(1.0, bd_const(1.0), -1.0, bd_lin(1.0, bd_mul(X, X), 1.0, bd_mul(Y, Y)));
    const double suv = sqrt(u.v);
    const bdual su = bd_fun(u, suv, 0.5 / suv);
    const bdual w = bd_lin(1.0, bd_mul(Y, ca), -1.0, bd_mul(X, sa));
    const bdual v = bd_lin(1.0, bd_mul(X, ca), 1.0, bd_mul(Y, sa));
    const bdual q = bd_div(w, su);
    const bdual at = bd_fun(q, M_PI_2 + atan(q.v), 1.0 / (1.0 + q.v * q.v));
    const bdual G = bd_div(bd_lin(2.0, at, 0.0, at), su);
    const bdual V = bd_div(bd_lin(1.0, bd_const(2.0), 1.0, bd_mul(w, G)), u);
    const bdual S = bd_div(v, bd_lin(1.0, bd_const(1.0), -1.0, bd_mul(v, v)));
    const bdual pre = bd_lin(-1.0, bd_div(r, u), 0.0, r);
    const bdual bx = bd_lin(1.0, bd_lin(3.0, bd_mul(X, V), -1.0, bd_mul(sa, G)), -2.0, bd_mul(ca, S));
    const bdual by = bd_lin(1.0, bd_lin(3.0, bd_mul(Y, V), 1.0, bd_mul(ca, G)), -2.0, bd_mul(sa, S));
    const bdual Fx = bd_mul(pre, bx), Fy = bd_mul(pre, by);
    *fx = Fx.v;
    *fy = Fy.v;
    for (int k = 0; k < 4; k++) {
        dfx[k] = Fx.d[k];
        dfy[k] = Fy.d[k];
    }
    return 0;
}

/* One directional derivative (issue 24: the Lyapunov tangent needs J·w, not J): forward mode with a single
 * derivative component through the same expression sequence as rbs_bearing_force_dimless_jac, about half
 * its cost. */
typedef struct { double v, d; } bdir;

static bdir dr_lin(double a, bdir p, double b, bdir q) { return (bdir){a * p.v + b * q.v, a * p.d + b * q.d}; }
static bdir dr_mul(bdir p, bdir q) { return (bdir){p.v * q.v, p.d * q.v + p.v * q.d}; }
static bdir dr_div(bdir p, bdir q)
{
    const double v = p.v / q.v;
    return (bdir){v, (p.d - v * q.d) / q.v};
}
static bdir dr_fun(bdir p, double f, double fp) { return (bdir){f, fp * p.d}; }

int rbs_bearing_force_dimless_dir(double x, double y, double xp, double yp, const double dir[4], double *fx,
                                  double *fy, double *gx, double *gy)
{
    *gx = *gy = 0.0;
    const double rho2 = x * x + y * y;
    if (!(rho2 < 1.0)) {
        *fx = *fy = 0.0;
        return 1;
    }
    const bdir X = {x, dir[0]}, Y = {y, dir[1]}, XP = {xp, dir[2]}, YP = {yp, dir[3]};
    const bdir ax = dr_lin(1.0, X, -2.0, YP), ay = dr_lin(1.0, Y, 2.0, XP);
    const double rv = sqrt(ax.v * ax.v + ay.v * ay.v);
    if (rv == 0.0) {
        *fx = *fy = 0.0;
        return 0;
    }
    const bdir one = {1.0, 0.0}, two = {2.0, 0.0};
    const bdir r2 = dr_lin(1.0, dr_mul(ax, ax), 1.0, dr_mul(ay, ay));
    const bdir r = dr_fun(r2, rv, 0.5 / rv);
    const bdir ca = dr_lin(-1.0, dr_div(ax, r), 0.0, r), sa = dr_lin(-1.0, dr_div(ay, r), 0.0, r);
    const bdir u = dr_lin(1.0, one, -1.0, dr_lin(1.0, dr_mul(X, X), 1.0, dr_mul(Y, Y)));
    const double suv = sqrt(u.v);
    const bdir su = dr_fun(u, suv, 0.5 / suv);
    const bdir w = dr_lin(1.0, dr_mul(Y, ca), -1.0, dr_mul(X, sa));
    const bdir v = dr_lin(1.0, dr_mul(X, ca), 1.0, dr_mul(Y, sa));
    const bdir q = dr_div(w, su);
    const bdir at = dr_fun(q, M_PI_2 + atan(q.v), 1.0 / (1.0 + q.v * q.v));
    const bdir G = dr_div(dr_lin(2.0, at, 0.0, at), su);
    const bdir V = dr_div(dr_lin(1.0, two, 1.0, dr_mul(w, G)), u);
    const bdir S = dr_div(v, dr_lin(1.0, one, -1.0, dr_mul(v, v)));
    const bdir pre = dr_lin(-1.0, dr_div(r, u), 0.0, r);
    const bdir bx = dr_lin(1.0, dr_lin(3.0, dr_mul(X, V), -1.0, dr_mul(sa, G)), -2.0, dr_mul(ca, S));
    const bdir by = dr_lin(1.0, dr_lin(3.0, dr_mul(Y, V), 1.0, dr_mul(ca, G)), -2.0, dr_mul(sa, S));
    const bdir Fx = dr_mul(pre, bx), Fy = dr_mul(pre, by);
    *fx = Fx.v;
    *fy = Fy.v;
    *gx = Fx.d;
    *gy = Fy.d;
    return 0;
}

/* Two directional derivatives at one state (issue 24: the Lyapunov tangent of a symmetric rotor, whose two
 * journals share their state but not their tangent): the values once, each derivative component through the
 * very operations of rbs_bearing_force_dimless_dir, so that g[k] is bit for bit that function's along
 * dir[k] (tests/test_bearing.c). */
typedef struct { double v, d[2]; } bdir2;

static bdir2 d2_lin(double a, bdir2 p, double b, bdir2 q)
{
    return (bdir2){a * p.v + b * q.v, {a * p.d[0] + b * q.d[0], a * p.d[1] + b * q.d[1]}};
}
static bdir2 d2_mul(bdir2 p, bdir2 q)
{
    return (bdir2){p.v * q.v, {p.d[0] * q.v + p.v * q.d[0], p.d[1] * q.v + p.v * q.d[1]}};
}
static bdir2 d2_div(bdir2 p, bdir2 q)
{
    const double v = p.v / q.v;
    return (bdir2){v, {(p.d[0] - v * q.d[0]) / q.v, (p.d[1] - v * q.d[1]) / q.v}};
}
static bdir2 d2_fun(bdir2 p, double f, double fp) { return (bdir2){f, {fp * p.d[0], fp * p.d[1]}}; }

int rbs_bearing_force_dimless_dir2(double x, double y, double xp, double yp, const double dir0[4],
                                   const double dir1[4], double g[2][2])
{
    g[0][0] = g[0][1] = g[1][0] = g[1][1] = 0.0;
    const double rho2 = x * x + y * y;
    if (!(rho2 < 1.0))
        return 1;
    const bdir2 X = {x, {dir0[0], dir1[0]}}, Y = {y, {dir0[1], dir1[1]}}, XP = {xp, {dir0[2], dir1[2]}},
                YP = {yp, {dir0[3], dir1[3]}};
    const bdir2 ax = d2_lin(1.0, X, -2.0, YP), ay = d2_lin(1.0, Y, 2.0, XP);
    const double rv = sqrt(ax.v * ax.v + ay.v * ay.v);
    if (rv == 0.0)
        return 0;
    const bdir2 one = {1.0, {0.0, 0.0}}, two = {2.0, {0.0, 0.0}};
    const bdir2 r2 = d2_lin(1.0, d2_mul(ax, ax), 1.0, d2_mul(ay, ay));
    const bdir2 r = d2_fun(r2, rv, 0.5 / rv);
    const bdir2 ca = d2_lin(-1.0, d2_div(ax, r), 0.0, r), sa = d2_lin(-1.0, d2_div(ay, r), 0.0, r);
    const bdir2 u = d2_lin(1.0, one, -1.0, d2_lin(1.0, d2_mul(X, X), 1.0, d2_mul(Y, Y)));
    const double suv = sqrt(u.v);
    const bdir2 su = d2_fun(u, suv, 0.5 / suv);
    const bdir2 w = d2_lin(1.0, d2_mul(Y, ca), -1.0, d2_mul(X, sa));
    const bdir2 v = d2_lin(1.0, d2_mul(X, ca), 1.0, d2_mul(Y, sa));
    const bdir2 q = d2_div(w, su);
    const bdir2 at = d2_fun(q, M_PI_2 + atan(q.v), 1.0 / (1.0 + q.v * q.v));
    const bdir2 G = d2_div(d2_lin(2.0, at, 0.0, at), su);
    const bdir2 V = d2_div(d2_lin(1.0, two, 1.0, d2_mul(w, G)), u);
    const bdir2 S = d2_div(v, d2_lin(1.0, one, -1.0, d2_mul(v, v)));
    const bdir2 pre = d2_lin(-1.0, d2_div(r, u), 0.0, r);
    const bdir2 bx = d2_lin(1.0, d2_lin(3.0, d2_mul(X, V), -1.0, d2_mul(sa, G)), -2.0, d2_mul(ca, S));
    const bdir2 by = d2_lin(1.0, d2_lin(3.0, d2_mul(Y, V), 1.0, d2_mul(ca, G)), -2.0, d2_mul(sa, S));
    const bdir2 Fx = d2_mul(pre, bx), Fy = d2_mul(pre, by);
    for (int k = 0; k < 2; k++) {
        g[k][0] = Fx.d[k];
        g[k][1] = Fy.d[k];
    }
    return 0;
}

int rbs_bearing_force_dir2(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                           const double dir0[4], const double dir1[4], double gF[2][2])
{
    const double c = b->clearance, cw = c * omega;
    const double d0[4] = {dir0[0] / c, dir0[1] / c, dir0[2] / cw, dir0[3] / cw};
    const double d1[4] = {dir1[0] / c, dir1[1] / c, dir1[2] / cw, dir1[3] / cw};
    double g[2][2];
    const int contact = rbs_bearing_force_dimless_dir2(X / c, Y / c, Xd / cw, Yd / cw, d0, d1, g);
    const double s = rbs_bearing_scale(b, omega);
    for (int k = 0; k < 2; k++) {
        gF[k][0] = s * g[k][0];
        gF[k][1] = s * g[k][1];
    }
    return contact;
}

int rbs_bearing_force_dir(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                          const double dir[4], double *gFx, double *gFy)
{
    const double c = b->clearance, cw = c * omega;
    const double dd[4] = {dir[0] / c, dir[1] / c, dir[2] / cw, dir[3] / cw};
    double fx, fy, gx, gy;
    const int contact = rbs_bearing_force_dimless_dir(X / c, Y / c, Xd / cw, Yd / cw, dd, &fx, &fy, &gx, &gy);
    const double s = rbs_bearing_scale(b, omega);
    *gFx = s * gx;
    *gFy = s * gy;
    return contact;
}

int rbs_bearing_force_jac(const rbs_bearing_params *b, double omega, double X, double Y, double Xd, double Yd,
                          double *Fx, double *Fy, double dFx[4], double dFy[4])
{
    const double c = b->clearance, cw = c * omega;
    double fx, fy, gx[4], gy[4];
    int contact = rbs_bearing_force_dimless_jac(X / c, Y / c, Xd / cw, Yd / cw, &fx, &fy, gx, gy);
    const double s = rbs_bearing_scale(b, omega);
    const double ch[4] = {s / c, s / c, s / cw, s / cw};
    *Fx = s * fx;
    *Fy = s * fy;
    for (int k = 0; k < 4; k++) {
        dFx[k] = ch[k] * gx[k];
        dFy[k] = ch[k] * gy[k];
    }
    return contact;
}

/* ---- the model record (rbs/bearing_model.h): [bearing] model = capone ---- */

typedef struct capone_state {
    const rbs_bearing_params *b;
    double omega;
    rbs_bearing_at_speed k;
} capone_state;

static void *capone_alloc(const rbs_bearing_params *b)
{
    capone_state *s = calloc(1, sizeof *s);
    if (s)
        s->b = b;
    return s;
}

static void capone_free(void *state) { free(state); }

static int capone_prepare(void *state, double omega, rbs_error *err)
{
    (void)err;
    capone_state *s = state;
    s->omega = omega;
    rbs_bearing_prepare(s->b, omega, &s->k);
    return RBS_OK;
}

/* rbs_bearing_force_prepared's body (the same operations: results byte-identical), one call less in the RHS */
static int capone_force(const void *state, double X, double Y, double Xd, double Yd, double *Fx, double *Fy)
{
    const rbs_bearing_at_speed *k = &((const capone_state *)state)->k;
    double fx, fy;
    const int contact = rbs_bearing_force_dimless(X / k->c, Y / k->c, Xd * k->inv_cw, Yd * k->inv_cw, &fx, &fy);
    *Fx = k->scale * fx;
    *Fy = k->scale * fy;
    return contact;
}

static int capone_force_jac(const void *state, double X, double Y, double Xd, double Yd, double *Fx, double *Fy,
                            double dFx[4], double dFy[4])
{
    const capone_state *s = state;
    return rbs_bearing_force_jac(s->b, s->omega, X, Y, Xd, Yd, Fx, Fy, dFx, dFy);
}

static int capone_linear(const void *state, double X, double Y, double K[4], double C[4])
{
    const capone_state *s = state;
    return rbs_bearing_coeffs_by_differences(capone_force, state, s->b->clearance, s->omega, X, Y, K, C);
}

static double capone_load_scale(const void *state) { return ((const capone_state *)state)->k.scale; }

/* Ocvirk short-bearing static solution: eccentricity ratio for the dimensionless load W / sP. */
static double ocvirk_eps(double load)
{
    double lo = 0.0, hi = 1.0 - 1e-12;
    for (int it = 0; it < 200; it++) {
        double e = 0.5 * (lo + hi), u = 1.0 - e * e;
        double f = e / (u * u) * sqrt(16.0 * e * e + M_PI * M_PI * u);
        if (f < load)
            lo = e;
        else
            hi = e;
    }
    return 0.5 * (lo + hi);
}

static void capone_static_guess(const void *state, double load, double *X, double *Y)
{
    const capone_state *s = state;
    double e = ocvirk_eps(load / s->k.scale), u = 1.0 - e * e;
    double Fr = 4.0 * e * e / (u * u), Ft = M_PI * e / pow(u, 1.5);
    double phi = atan2(-Fr, Ft);
    *X = e * cos(phi) * s->b->clearance;
    *Y = e * sin(phi) * s->b->clearance;
}

static void capone_describe(const rbs_bearing_params *b, char *buf, size_t len)
{
    snprintf(buf, len,
             "Capone's closed-form short (Ocvirk) journal bearing with a half film: radius %.4g m, length %.4g m "
             "(L/D = %.3g), radial clearance %.4g m, oil viscosity %.4g Pa s.",
             b->radius, b->length, b->length / (2.0 * b->radius), b->clearance, b->viscosity);
}

static void capone_speed_range(const rbs_bearing_params *b, double *lo, double *hi)
{
    (void)b;
    *lo = 0.0;
    *hi = INFINITY;
}

#define P(f) offsetof(rbs_bearing_params, f)
static const rbs_model_param CAPONE_PARAMS[] = {
    {"radius", RBS_PARAM_NUMBER, P(radius), 0, 10, 1, 0, "m", "0.025", "journal radius Rb", NULL, 0, NULL},
    {"length", RBS_PARAM_NUMBER, P(length), 0, 10, 1, 0, "m", "0.020", "bearing length lb", NULL, 0, NULL},
    {"clearance", RBS_PARAM_NUMBER, P(clearance), 0, 1e-2, 1, 0, "m", "0.8e-4", "radial clearance c", NULL, 0, NULL},
    {"viscosity", RBS_PARAM_NUMBER, P(viscosity), 0, 10, 1, 0, "Pa s", "0.018", "oil dynamic viscosity", NULL, 0, NULL},
};
#undef P

const rbs_bearing_type rbs_bearing_type_capone = {
    .name = "capone",
    .title = "Capone's short journal bearing (nonlinear oil film)",
    .params = CAPONE_PARAMS,
    .n_params = sizeof CAPONE_PARAMS / sizeof CAPONE_PARAMS[0],
    .alloc = capone_alloc,
    .free = capone_free,
    .prepare = capone_prepare,
    .force = capone_force,
    .force_jac = capone_force_jac,
    .linear_coefficients = capone_linear,
    .load_scale = capone_load_scale,
    .static_guess = capone_static_guess,
    .describe = capone_describe,
    .speed_range = capone_speed_range,
    .release = NULL,
};
