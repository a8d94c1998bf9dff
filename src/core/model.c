/* model.c — the variant's physical model and the VP response surfaces (paper §3–4, doc/method.md §3.3–3.4).
 * The surfaces interpolate the sampled v_z, z and τ over (ε, ω = Ω/Ω_ref) with rbs_rbf; outside the
 * sampled box the arguments are clamped. rbs_model_coeffs evaluates a method's coefficients directly through its
 * coefficient source's record (rbs/coeff_source.h). No I/O. */
#include "rbs/model.h"

#include "rbs/bulkflow.h"
#include "rbs/coeff_source.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rbs_model_default(rbs_model *m)
{
    memset(m, 0, sizeof *m);
    m->rotor = (rbs_rotor_params){.m1 = 23, .m2 = 8, .m3 = 8, .k1 = 0.45e6, .k2 = 0.45e6, .d1 = 50,
                                  .d2 = 100, .d3 = 100, .e1 = 2.0e-5, .g = 9.81};
    m->bearing = (rbs_bearing_params){.radius = 0.025, .length = 0.020, .clearance = 0.8e-4,
                                      .viscosity = 0.018, .type = &rbs_bearing_type_capone};
    rbs_seal_params_default(&m->seal);
    m->trad = (rbs_seal_trad){.v_z = 5.0, .z = -0.15, .tau0 = 0.35, .b = 0.12};
    m->reference_rpm = 14500.0;
    m->kernel = RBS_RBF_CUBIC;
    m->seal_inlet_loss = 0.1;
    m->seal_inlet_swirl = 0.5;
    m->seal_coefficients = RBS_BULKFLOW_CHILDS;
}

int rbs_model_seal_base(const rbs_model *m, double omega, double v_z, double z, rbs_seal_base *b, rbs_error *err)
{
    const int st = rbs_seal_base_compute(&m->seal, omega, v_z, z, b, err);
    if (st != RBS_OK || m->seal_coefficients != RBS_BULKFLOW_BLACK_JENSSEN)
        return st;
    const double lr = (m->seal.length / m->seal.radius) * (m->seal.length / m->seal.radius);
    b->K0 /= 1.0 + 0.28 * lr;
    b->D0 /= 1.0 + 0.23 * lr;
    b->Mf /= 1.0 + 0.06 * lr;
    return RBS_OK;
}

int rbs_model_trad_vz(const rbs_model *m, double omega, double *v_z, rbs_error *err)
{
    if (!m->trad.v_z_leakage) {
        *v_z = m->trad.v_z;
        return RBS_OK;
    }
    rbs_bulkflow_params p;
    rbs_bulkflow_params_from_seal(&m->seal, m->seal_inlet_loss, m->seal_inlet_swirl, &p);
    rbs_bulkflow_leakage l;
    int st = rbs_bulkflow_leakage_solve(&p, fabs(omega), &l, err);
    if (st == RBS_OK)
        st = rbs_bulkflow_check_re(&l, NULL, 0, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "traditional.v_z = leakage at speed %g rad/s", omega);
    *v_z = l.V;
    return RBS_OK;
}

double rbs_model_seal_shaft_ratio(const rbs_model *m, double omega)
{
    double vz = m->trad.v_z;
    rbs_seal_base b;
    if (rbs_model_trad_vz(m, omega, &vz, NULL) == RBS_OK &&
        rbs_model_seal_base(m, omega, vz, m->trad.z, &b, NULL) == RBS_OK)
        return b.K0 / (m->rotor.k1 + m->rotor.k2);
    return NAN;
}

int rbs_model_seal_shaft_class(double q)
{
    return !isfinite(q) ? RBS_SEAL_UNKNOWN : q < 0.05 ? RBS_SEAL_WEAK : q < 0.2 ? RBS_SEAL_SECOND_ORDER
                                                                         : RBS_SEAL_FIRST_ORDER;
}

double rbs_model_omega_ref(const rbs_model *m) { return m->reference_rpm * 2.0 * M_PI / 60.0; }

/* The VP surfaces only (a refit replaces them; the bearing model's data stay). */
static void release_surfaces(rbs_model *m)
{
    for (int i = 0; i < 3; i++) {
        rbs_rbf_free(m->vp[i]);
        m->vp[i] = NULL;
    }
}

void rbs_model_release(rbs_model *m)
{
    if (!m)
        return;
    release_surfaces(m);
    rbs_bearing_params_release(&m->bearing);
}

/* Sample i for a message: "line 7 (eps 0.3, rpm 900)" when its file line is known, else "row 7 (...)"
 * (1-based). */
static void sample_name(const rbs_samples *s, size_t i, char *buf, size_t len)
{
    const int known = s->line && s->line[i] > 0;
    snprintf(buf, len, "%s %ld (eps %.10g, rpm %.10g)", known ? "line" : "row", known ? s->line[i] : (long)(i + 1),
             s->eps[i], s->rpm[i]);
}

int rbs_model_fit_surfaces(rbs_model *m, const rbs_samples *s, rbs_error *err)
{
    return rbs_model_fit_surfaces_ex(m, s, RBS_LOO_VALUES, NULL, err);
}

int rbs_model_fit_surfaces_ex(rbs_model *m, const rbs_samples *s, int loo, volatile const int *cancel,
                              rbs_error *err)
{
    static const char *names[3] = {"v_z", "z", "tau"};
    release_surfaces(m);
    double *w = malloc((s->n ? s->n : 1) * sizeof *w);
    if (!w)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    for (size_t i = 0; i < s->n; i++)
        w[i] = s->rpm[i] / m->reference_rpm;
    const double *h[3] = {s->v_z, s->z, s->tau};
    int st = RBS_OK;
    {   /* samples so close that the system is ill-conditioned: name both rows */
        size_t a = 0, b = 0;
        const double sep = rbs_rbf_min_separation(s->n, s->eps, w, &a, &b);
        if (sep < RBS_RBF_MIN_SEPARATION) {
            char ra[96], rb[96];
            sample_name(s, a, ra, sizeof ra);
            sample_name(s, b, rb, sizeof rb);
            st = rbs_error_set(err, RBS_EINVAL,
                               "the samples on %s and %s are %.3g of the sample box's diagonal apart, closer than "
                               "the %g allowed: the RBF system would be ill-conditioned and the surfaces would swing "
                               "far outside the sampled values; merge or remove one of them",
                               ra, rb, sep, RBS_RBF_MIN_SEPARATION);
        }
    }
    for (int q = 0; q < 3 && st == RBS_OK; q++) {
        st = rbs_rbf_new(&m->vp[q], m->kernel, s->n, s->eps, w, h[q], err);
        if (st != RBS_OK)
            rbs_error_prefix(err, st, "VP surface %s", names[q]);
    }
    for (int q = 0; q < 3; q++)
        m->loo_rms[q] = m->loo_max[q] = NAN;
    if (st == RBS_OK && loo != RBS_LOO_NONE) {
        /* the three surfaces share their points: one leave-one-out pass (Rippa's form) for all three */
        size_t bad = 0;
        const int q = 0; /* the surface named in a message: the first, as each fails alike */
        st = loo == RBS_LOO_CHECK ? rbs_rbf_loo_check(m->vp[0], cancel, &bad, err)
                                  : rbs_rbf_loo_shared((const rbs_rbf *const *)m->vp, 3, cancel, m->loo_rms,
                                                       m->loo_max, &bad, err);
        if (st == RBS_ENUMERIC) {
            char rb[96];
            sample_name(s, bad, rb, sizeof rb);
            rbs_error_clear(err); /* the check's own message worded for the samples (first error wins otherwise) */
            st = rbs_error_set(err, RBS_EINVAL,
                               "VP surface %s: the leave-one-out check failed: without the sample on %s the other %zu "
                               "samples give a singular interpolation system (they lie on one line, or are too few "
                               "for the %s tail); every sample must be dispensable: add samples off the line the "
                               "others lie on",
                               names[q], rb, s->n - 1, m->kernel == RBS_RBF_QUINTIC ? "quadratic" : "linear");
        } else if (st != RBS_OK && st != RBS_EINTR) {
            rbs_error_prefix(err, st, "VP surface %s", names[q]);
        }
    }
    free(w);
    if (st != RBS_OK)
        release_surfaces(m);
    return st;
}

void rbs_model_vp_inputs(const rbs_model *m, double eps, double omega, double out[3], int *clamped)
{
    double x = eps, y = omega / rbs_model_omega_ref(m);
    int c = rbs_rbf_clamp(m->vp[0], &x, &y);
    for (int q = 0; q < 3; q++)
        out[q] = rbs_rbf_eval(m->vp[q], x, y);
    if (clamped)
        *clamped = c;
}

int rbs_model_coeffs(const rbs_model *m, int method, double omega, double eps, rbs_seal_coeffs *out,
                     rbs_seal_base *base, double inputs[3], int *clamped, rbs_error *err)
{
    if (!(eps >= 0.0 && eps < 1.0))
        return rbs_error_set(err, RBS_EINVAL, "eccentricity %g outside [0, 1)", eps);
    const rbs_coeff_source_type *src = method >= 0 ? rbs_coeff_source_at((size_t)method) : NULL;
    if (!src)
        return rbs_error_set(err, RBS_EINVAL, "no seal-coefficient method %d", method);
    rbs_seal_coeffs c;
    rbs_seal_base b;
    double in[3];
    int cl = 0;
    const int st = src->direct(m, omega, eps, &c, &b, in, &cl, err);
    if (st != RBS_OK)
        return st;
    *out = c;
    if (base)
        *base = b;
    if (inputs)
        memcpy(inputs, in, sizeof in);
    if (clamped)
        *clamped = cl;
    return RBS_OK;
}

int rbs_samples_alloc(rbs_samples *s, size_t n, rbs_error *err)
{
    memset(s, 0, sizeof *s);
    const size_t m = n ? n : 1;
    /* one block: the five columns, then the file lines (a long is no wider than a double) */
    double *blk = m <= SIZE_MAX / (6 * sizeof(double)) ? calloc(6 * m, sizeof *blk) : NULL;
    if (!blk)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for %zu samples", n);
    s->line = (long *)(void *)(blk + 5 * m);
    s->n = n;
    s->eps = blk;
    s->rpm = blk + n;
    s->v_z = blk + 2 * n;
    s->z = blk + 3 * n;
    s->tau = blk + 4 * n;
    return RBS_OK;
}

void rbs_samples_release(rbs_samples *s)
{
    if (!s)
        return;
    free(s->eps); /* the one block of rbs_samples_alloc */
    memset(s, 0, sizeof *s);
}

/* rbs_method_name / rbs_method_parse: declared in rbs/vocab.h, with the other name tables in vocab.c */
