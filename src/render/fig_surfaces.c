/* fig_surfaces.c — the RBF response surfaces of the VP inputs v_z, z, τ (paper Fig 8; rbs/fig_surfaces.h).
 *
 * Method: the model of core (rbs/model.h) is set to the results' reference speed and kernel and fitted
 * to the samples stored in the results (rbs_model_fit_surfaces: the same fit the sweep used), then
 * evaluated on a 121 × 101 grid over the sample box (rbs_model_vp_inputs) and drawn as a heat map with
 * white contour lines and the samples as circles. References: the paper Fig 8, Eqs for the VP inputs. */
#include "rbs/fig_surfaces.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/figkit.h"
#include "rbs/model.h"
#include "rbs/plot.h"
#include "rbs/rbf.h"

enum { NX = 121, NY = 101 }; /* evaluation grid over (ε, ω) */

/* The model's VP surfaces for these results: core's defaults, the reference speed and kernel the sweep
 * used (from the results), fitted to the samples stored in the results. */
static int fit_model(const rbs_results *r, rbs_model *m, rbs_error *err)
{
    rbs_model_default(m);
    double ref = rbs_figkit_param(r, "vp", "reference_rpm");
    if (ref > 0)
        m->reference_rpm = ref;
    rbs_rbf_kernel kern = rbs_rbf_kernel_parse(r->kernel);
    if (kern)
        m->kernel = kern;
    rbs_samples s;
    int st = rbs_samples_alloc(&s, r->n_samples, err);
    if (st != RBS_OK)
        return st;
    for (size_t i = 0; i < r->n_samples; i++) {
        const double *row = r->samples + i * 5;
        s.eps[i] = row[0];
        s.rpm[i] = row[1];
        s.v_z[i] = row[2];
        s.z[i] = row[3];
        s.tau[i] = row[4];
    }
    st = rbs_model_fit_surfaces_ex(m, &s, RBS_LOO_NONE, NULL, err); /* the errors are in the results */
    rbs_samples_release(&s);
    if (st != RBS_OK)
        rbs_error_prefix(err, st, "surfaces");
    return st;
}

/* One panel: the surface z (NX × NY over the box) as a heat map with contours, the samples (px, py) as
 * circles and a colour bar to the right. */
static int surface_panel(rbs_canvas *cv, rbs_box b, const double *z, const double box[4], const double *px,
                         const double *py, size_t n, const char *title, const char *cb, rbs_error *err)
{
    double zmin = INFINITY, zmax = -INFINITY;
    for (size_t i = 0; i < (size_t)NX * NY; i++)
        if (isfinite(z[i])) {
            zmin = fmin(zmin, z[i]);
            zmax = fmax(zmax, z[i]);
        }
    if (!(zmax > zmin))
        zmax = zmin + 1e-9;
    double cbw = 50;
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, b.x, b.y, b.w - cbw, b.h);
    rbs_plot_axes_range(&ax, box[0], box[1], box[2], box[3]);
    rbs_plot_axes_labels(&ax, "ε", "ω = Ω/Ω<sub>ref</sub>", title);
    ax.grid = 0;
    RBS_FIGKIT_TRY(rbs_plot_axes_layout(&ax, err));
    RBS_FIGKIT_TRY(rbs_plot_heatmap(&ax, z, NX, NY, box[0], box[1], box[2], box[3], zmin, zmax, 0, 1, err));
    double lev[RBS_PLOT_MAX_TICKS];
    size_t nl;
    rbs_plot_nice_ticks(zmin, zmax, 9, lev, &nl);
    rbs_plot_contours(&ax, z, NX, NY, box[0], box[1], box[2], box[3], lev, nl, (rbs_rgb){1, 1, 1}, 0.5);
    rbs_plot_clip(&ax);
    rbs_series_style sm = {{0, 0, 0}, 0, 0, RBS_MARK_CIRCLE, 0, 3.0, 1.0};
    for (size_t i = 0; i < n; i++)
        rbs_plot_scatter(&ax, &px[i], &py[i], 1, 1, &sm);
    rbs_plot_unclip(&ax);
    RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    return rbs_plot_colorbar(cv, b.x + b.w - cbw + 4, ax.plot.y, cbw - 4, ax.plot.h, zmin, zmax, 0, cb, err);
}

static int draw_surfaces(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                         const rbs_figure *f, rbs_error *err)
{
    (void)f;
    rbs_figkit_white(cv, x, y, w, h);
    if (r->n_samples < RBS_RBF_MIN_POINTS || !r->samples)
        return rbs_error_set(err, RBS_EINVAL, "surfaces: the results hold %zu samples (at least %d needed)",
                             r->n_samples, RBS_RBF_MIN_POINTS);
    rbs_model m;
    RBS_FIGKIT_TRY(fit_model(r, &m, err));
    size_t n = r->n_samples;
    double *px = malloc(n * sizeof *px), *py = malloc(n * sizeof *py), *z = malloc(3 * NX * NY * sizeof *z);
    if (!px || !py || !z) {
        free(px);
        free(py);
        free(z);
        rbs_model_release(&m);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        px[i] = r->samples[i * 5 + 0];
        py[i] = r->samples[i * 5 + 1] / m.reference_rpm;
    }
    /* the three surfaces on the grid over the sample box, ω in the surfaces' coordinate Ω/Ω_ref */
    double box[4];
    rbs_rbf_bounds(m.vp[RBS_VP_VZ], &box[0], &box[1], &box[2], &box[3]);
    double oref = rbs_model_omega_ref(&m);
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            double e = box[0] + (box[1] - box[0]) * i / (NX - 1), o = box[2] + (box[3] - box[2]) * j / (NY - 1);
            double v[3];
            rbs_model_vp_inputs(&m, e, o * oref, v, NULL);
            for (int q = 0; q < 3; q++)
                z[(size_t)q * NX * NY + (size_t)j * NX + (size_t)i] = v[q];
        }
    rbs_model_release(&m);
    static const char *const NAMES[3] = {"(a) axial velocity v<sub>z</sub>", "(b) inlet loss z",
                                         "(c) swirl ratio τ"};
    static const char *const CB[3] = {"v<sub>z</sub> [m/s]", "z", "τ"};
    int st = RBS_OK;
    int stack = w < RBS_FIGURE_NARROW_PT; /* narrow (journal column): panels one below the other */
    double pw = stack ? w : w / 3, ph = stack ? h / 3 : h;
    for (int q = 0; q < 3 && st == RBS_OK; q++) {
        rbs_box b = {stack ? x : x + q * pw, stack ? y + q * ph : y, pw, ph};
        st = surface_panel(cv, b, z + (size_t)q * NX * NY, box, px, py, n, NAMES[q], CB[q], err);
    }
    free(px);
    free(py);
    free(z);
    return st ? st : rbs_plot_check(cv, "surfaces", err);
}

static int expand_surfaces(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                           rbs_error *err)
{
    (void)name;
    if (r->n_samples >= RBS_RBF_MIN_POINTS && r->samples)
        return rbs_figkit_add(out, cap, n, RBS_FIG_SURFACES, -1, 0, 0, "surfaces",
                              "RBF response surfaces of the VP inputs", err);
    return RBS_OK;
}

const rbs_figure_kind rbs_fig_surfaces = {NULL, expand_surfaces, NULL, 0.42, draw_surfaces, 1.8};
