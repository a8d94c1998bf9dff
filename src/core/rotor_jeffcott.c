/* rotor_jeffcott.c — the Jeffcott rotor as a rotor topology (src/include/rbs/rotor_type.h, issue 19): one disk of
 * mass m on a massless shaft of stiffness k, on rigid supports or on massless supports of stiffness ks in
 * series (k_e = k·ks/(k + ks)), with damping c at the disk, an applied cross-coupled stiffness Q and the
 * disk's unbalance m·e:
 *     m Ẍ = m e Ω² cos Ωt − c Ẋ − k_e X − Q Y
 *     m Ÿ = m e Ω² sin Ωt − c Ẏ − k_e Y + Q X − m g
 * State (X, Y, Ẋ, Ẏ): one station, the disk. No seal or bearing force acts (the closed-form test case).
 * Closed forms (Childs, Turbomachinery Rotordynamics, 1993, §3; Vance, Rotordynamics of Turbomachinery, 1988):
 * ω_n = √(k_e/m); ζ = c/(2√(k_e m)), λ = −ζω_n ± iω_n√(1−ζ²), log decrement δ = 2πζ/√(1−ζ²); the eigenvalues
 * of m λ² + c λ + k_e ∓ iQ = 0 reach the imaginary axis at Q0 = c·ω_n; the synchronous unbalance response
 * |Z| = m e Ω² / |k_e − mΩ² + i cΩ| (Q = 0). The model is linear: its Jacobian is exact, its equilibrium the
 * solution of the 2×2 static balance [k_e Q; −Q k_e](X, Y) = (0, −m g).
 * Parameters: m1, k1, d1, e1, g of rbs_rotor_params as m, k, c, e, g; ks (0: rigid supports) and q. */
#include "rbs/rotor_type.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NJ 4 /* the state: X, Y, Ẋ, Ẏ */

typedef struct jeffcott {
    double m, ke, c, q, e, g;     /* [kg], [N/m], [N s/m], [N/m], [m], [m/s²] */
    double length;                /* the disk's length scale [m] (the seal clearance: outputs in its units) */
    double omega, unb;            /* the prepared speed [rad/s] and m e Ω² [N] */
    int unbalance;
} jeffcott;

/* k_e of shaft k in series with supports ks (0: rigid supports, k_e = k) */
static double effective_stiffness(double k, double ks) { return ks > 0.0 ? k * ks / (k + ks) : k; }

static int jeff_alloc(const rbs_model *md, void **state, rbs_error *err)
{
    *state = NULL;
    const rbs_rotor_params *p = &md->rotor;
    if (!(p->m1 > 0.0) || !(p->k1 > 0.0) || !(p->ks >= 0.0) || !(p->d1 >= 0.0) || !isfinite(p->q) ||
        !isfinite(p->ks) || !(p->e1 >= 0.0) || !isfinite(p->g))
        return rbs_error_set(err, RBS_EINVAL,
                             "jeffcott rotor: m1 %g kg and k1 %g N/m must be > 0, d1 %g N s/m, ks %g N/m, e1 %g m "
                             ">= 0, q %g N/m and g %g m/s^2 finite",
                             p->m1, p->k1, p->d1, p->ks, p->e1, p->q, p->g);
    jeffcott *s = calloc(1, sizeof *s);
    if (!s)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    s->m = p->m1;
    s->ke = effective_stiffness(p->k1, p->ks);
    s->c = p->d1;
    s->q = p->q;
    s->e = p->e1;
    s->g = p->g;
    s->length = md->seal.clearance > 0.0 ? md->seal.clearance : 1e-3;
    s->unbalance = 1;
    *state = s;
    return RBS_OK;
}

static void jeff_free(void *state) { free(state); }

static int jeff_prepare(void *state, double omega, int fast, rbs_error *err)
{
    (void)fast;
    (void)err;
    jeffcott *s = state;
    s->omega = omega;
    s->unb = s->m * s->e * omega * omega;
    return RBS_OK;
}

static void jeff_set_unbalance(void *state, int on) { ((jeffcott *)state)->unbalance = on; }

static int jeff_rhs(double t, const double *y, double *f, void *state)
{
    const jeffcott *s = state;
    double ux = 0.0, uy = 0.0;
    if (s->unbalance) {
        ux = s->unb * cos(s->omega * t);
        uy = s->unb * sin(s->omega * t);
    }
    f[0] = y[2];
    f[1] = y[3];
    f[2] = (ux - s->c * y[2] - s->ke * y[0] - s->q * y[1]) / s->m;
    f[3] = (uy - s->m * s->g - s->c * y[3] - s->ke * y[1] + s->q * y[0]) / s->m;
    return 0;
}

/* ∂f/∂y: constant (the model is linear) */
static void jeff_matrix(const jeffcott *s, double *J)
{
    memset(J, 0, NJ * NJ * sizeof *J);
    J[0 * NJ + 2] = 1.0;
    J[1 * NJ + 3] = 1.0;
    J[2 * NJ + 0] = -s->ke / s->m;
    J[2 * NJ + 1] = -s->q / s->m;
    J[2 * NJ + 2] = -s->c / s->m;
    J[3 * NJ + 0] = s->q / s->m;
    J[3 * NJ + 1] = -s->ke / s->m;
    J[3 * NJ + 3] = -s->c / s->m;
}

static int jeff_jacobian_analytic(double t, const double *y, double *J, void *state)
{
    (void)t;
    (void)y;
    jeff_matrix(state, J);
    return 0;
}

static int jeff_jacobian_ode(double t, const double *y, double *J, double *ft, void *state)
{
    const jeffcott *s = state;
    jeff_jacobian_analytic(t, y, J, state);
    memset(ft, 0, NJ * sizeof *ft);
    if (s->unbalance) { /* d/dt of e Ω² (cos Ωt, sin Ωt) */
        const double a = s->unb * s->omega / s->m;
        ft[2] = -a * sin(s->omega * t);
        ft[3] = a * cos(s->omega * t);
    }
    return 0;
}

static int jeff_jvp(double t, const double *y, const double *w, double *Jw, void *state)
{
    (void)t;
    (void)y;
    const jeffcott *s = state;
    Jw[0] = w[2];
    Jw[1] = w[3];
    Jw[2] = (-s->c * w[2] - s->ke * w[0] - s->q * w[1]) / s->m;
    Jw[3] = (-s->c * w[3] - s->ke * w[1] + s->q * w[0]) / s->m;
    return 0;
}

static int jeff_rhs_jvp(double t, const double *y, const double *w, double *f, double *Jw, void *state)
{
    jeff_rhs(t, y, f, state);
    return jeff_jvp(t, y, w, Jw, state);
}

static int jeff_equilibrium(const void *state, double *y, double *residual, rbs_error *err)
{
    (void)err;
    const jeffcott *s = state;
    const double W = s->m * s->g, det = s->ke * s->ke + s->q * s->q;
    memset(y, 0, NJ * sizeof *y);
    y[0] = s->q * W / det;
    y[1] = -s->ke * W / det;
    if (residual) { /* the static balance's residual relative to the weight (to the stiffness force when g = 0) */
        const double rx = -s->ke * y[0] - s->q * y[1], ry = -W - s->ke * y[1] + s->q * y[0];
        const double scale = W > 0.0 ? W : s->ke * s->length;
        *residual = fmax(fabs(rx), fabs(ry)) / scale;
    }
    return RBS_OK;
}

static int jeff_jacobian(const void *state, const double *y, double *J, rbs_error *err)
{
    (void)y;
    (void)err;
    jeff_matrix(state, J);
    return RBS_OK;
}

static void jeff_scales(const void *state, double *sc)
{
    const jeffcott *s = state;
    sc[0] = sc[1] = s->length;
    sc[2] = sc[3] = s->length * s->omega;
}

static void jeff_disk_linear(const void *state, const double *y, double W, double *mass, double *unbalance)
{
    (void)y;
    const jeffcott *s = state;
    *mass = s->m;
    *unbalance = s->m * s->e * W * W;
}

static void jeff_describe(const rbs_model *md, char *buf, size_t len)
{
    const rbs_rotor_params *p = &md->rotor;
    const double ke = effective_stiffness(p->k1, p->ks);
    snprintf(buf, len,
             "Jeffcott rotor: one disk (m = %g kg, eccentricity %g m) on a massless shaft (k = %g N/m) on %s "
             "(k_e = %g N/m, natural frequency %g rad/s), damping c = %g N s/m at the disk, applied cross-coupled "
             "stiffness Q = %g N/m (onset of instability at Q0 = c*sqrt(k_e/m) = %g N/m).",
             p->m1, p->e1, p->k1, p->ks > 0.0 ? "flexible supports" : "rigid supports", ke, sqrt(ke / p->m1),
             p->d1, p->q, p->d1 * sqrt(ke / p->m1));
}

static const char *const STATIONS[] = {"disk"};
static const char *const COORDS[] = {"x1", "y1"};
static const int AXIAL[] = {0};

#define P(f) offsetof(rbs_rotor_params, f)
static const rbs_model_param PARAMS[] = {
    {"m1", RBS_PARAM_NUMBER, P(m1), 0, 1e5, 1, 0, "kg", "23", "disk mass m", NULL, 0, NULL},
    {"k1", RBS_PARAM_NUMBER, P(k1), 0, 1e12, 1, 0, "N/m", "0.45e6", "shaft stiffness k", NULL, 0, NULL},
    {"d1", RBS_PARAM_NUMBER, P(d1), 0, 1e9, 0, 0, "N s/m", "50", "damping c at the disk", NULL, 0, NULL},
    {"ks", RBS_PARAM_NUMBER, P(ks), 0, 1e12, 0, 0, "N/m", "0",
     "support stiffness in series with k (0: rigid supports)", NULL, 0, NULL},
    {"q", RBS_PARAM_NUMBER, P(q), -1e12, 1e12, 0, 0, "N/m", "0",
     "applied cross-coupled stiffness Q at the disk (force -Q*Y on X, +Q*X on Y)", NULL, 0, NULL},
    {"e1", RBS_PARAM_NUMBER, P(e1), 0, 1e-2, 0, 0, "m", "2.0e-5", "disk mass eccentricity (unbalance)", NULL, 0,
     NULL},
    {"g", RBS_PARAM_NUMBER, P(g), 0, 100, 0, 0, "m/s^2", "9.81", "gravity along -Y", NULL, 0, NULL},
};
#undef P

const rbs_rotor_type rbs_rotor_type_jeffcott = {
    .name = "jeffcott",
    .title = "one disk on a massless shaft, rigid or flexible supports (Jeffcott rotor)",
    .n_state = NJ,
    .n_stations = 1,
    .stations = STATIONS,
    .coords = COORDS,
    .axial = AXIAL,
    .summary = "A Jeffcott rotor: one disk of mass m1 on a massless shaft of stiffness k1, on rigid supports or on "
               "supports of stiffness ks in series with it, damping d1 at the disk, an applied cross-coupled "
               "stiffness q at the disk (force -q Y on X, +q X on Y) and the disk's unbalance m1 e1; no seal or "
               "bearing force acts, and the seal clearance is only the disk's length scale (results in its units). "
               "Closed forms: natural frequency sqrt(k_e/m1) with k_e = k1 ks/(k1 + ks), onset of instability at "
               "q0 = d1 sqrt(k_e/m1) (src/core/rotor_jeffcott.c).",
    .params = PARAMS,
    .n_params = sizeof PARAMS / sizeof PARAMS[0],
    .alloc = jeff_alloc,
    .free = jeff_free,
    .prepare = jeff_prepare,
    .set_unbalance = jeff_set_unbalance,
    .rhs = jeff_rhs,
    .jacobian_analytic = jeff_jacobian_analytic,
    .jacobian_ode = jeff_jacobian_ode,
    .jvp = jeff_jvp,
    .rhs_jvp = jeff_rhs_jvp,
    .equilibrium = jeff_equilibrium,
    .jacobian = jeff_jacobian,
    .scales = jeff_scales,
    .disk_linear = jeff_disk_linear,
    .describe = jeff_describe,
};
