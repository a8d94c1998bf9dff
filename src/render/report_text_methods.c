/* report_text_methods.c — the methods section of the PDF report (rbs/report_text.h): integration, sweep,
 * transient, analysis and linear stability as run, the motion classes and the chaos criterion, the
 * tolerance study of the located loss of synchronous stability, the sensitivity of the events to the
 * classification thresholds, the cost; the bulk-flow seal model against published measurements (the
 * validation section); the located loss of synchronous stability (Floquet analysis) in words.
 *
 * Method: each paragraph words what core decided (rbs/analysis.h, rbs/periodic.h, rbs/bulkflow.h); the
 * validation table is computed here from the seal model (it does not depend on the run). References:
 * doc/method.md §5 (sweep and analysis), §5.1 (shooting and Floquet multipliers), §3.6 (bulk-flow seal);
 * doc/validation.md. */
#include "rbs/report_text.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>

#include "rbs/analysis.h"
#include "rbs/bulkflow.h"
#include "rbs/figkit.h"
#include "rbs/integrator.h"
#include "rbs/periodic.h"
#include "rbs/warnings.h"

#include "report_text_priv.h"

/* Motion classes and the chaos criterion as analysis.c decides them, with the count of each class. */
static void methods_classification(rbs_report_ctx *c)
{
    char b[2048], e1[16], e2[16], e3[16];
    snprintf(b, sizeof b,
             "period-1 when each displacement's kept Poincaré points spread by at most %s C; period-n for the "
             "smallest n ≤ %d with every |P(k+n) − P(k)| < %s C and below %.1f ‰ of the cloud's spread, the cloud "
             "turning a whole number of times about its centroid every n revolutions (within %.2f turn: a small "
             "torus with nρ near an integer is not period-n); otherwise quasi-periodic or chaotic. Chaos "
             "criterion: the largest Lyapunov exponent from the variational equations (state and one tangent "
             "vector, renormalised every revolution, %d revolutions after %d to align, error from %d blocks): "
             "chaotic only when it is above %.0f errors and above %.3f per revolution, confirmed over %u × as many "
             "revolutions; quasi-periodic otherwise (0 on an invariant torus), and not computed where the transient "
             "ended on the settle test (the same attractor in two windows). Where it could not be computed: for "
             "each Poincaré point the nearest other point in the 8-dimensional section is followed for %d "
             "revolutions (Rosenstein et al. 1993), chaotic above %.2f per revolution. A speed whose spread still "
             "grows through the kept window while its period-1 orbit's largest Floquet multiplier is within %s of 1 "
             "is classified transient.",
             rbs_rt_e_text(e1, sizeof e1, RBS_BIF_SPREAD, 1), RBS_PERIOD_MAX, rbs_rt_e_text(e2, sizeof e2, RBS_PERIOD_TOL, 1),
             1000.0 * RBS_PERIOD_REL, RBS_PERIOD_ROT_TOL, RBS_LYAP_REVS, RBS_LYAP_ALIGN, RBS_LYAP_BLOCKS,
             RBS_LYAP_SIGMAS, RBS_LYAP_FLOOR, RBS_LYAP_CONFIRM, RBS_CHAOS_STEPS, RBS_CHAOS_DIVERGENCE,
             rbs_rt_e_text(e3, sizeof e3, RBS_TRANSIENT_MU_TOL, 1));
    rbs_pdfdoc_para_lead(&c->doc, "Motion classes:", b, 9.5, 0);
    for (int m = 0; m < rbs_figkit_nmethods(); m++) {
        const int method = rbs_figkit_report_id(m); /* report order: VP first */
        const rbs_method_result *mr = rbs_rt_method(c, method);
        if (!mr || !mr->n_speeds)
            continue;
        size_t k[RBS_MOTION_TRANSIENT + 1] = {0};
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].motion >= 0 && mr->speeds[i].motion <= RBS_MOTION_TRANSIENT)
                k[mr->speeds[i].motion]++;
        size_t L = 0;
        b[0] = '\0';
        for (int q = 0; q <= RBS_MOTION_TRANSIENT && L < sizeof b; q++)
            if (k[q])
                L += (size_t)snprintf(b + L, sizeof b - L, "%s%zu %s", L ? ", " : "", k[q], rbs_motion_name(q));
        snprintf(b + L, sizeof b - L, " of %zu speeds.", mr->n_speeds);
        char lead[48];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 10);
    }
}

/* The tolerance study of the located loss of synchronous stability (rbs_periodic_tolerance_check: the
 * speed re-located to a 1e-6 rad/s bracket at the run's tolerance tol_a and at tol_b = tol_a/100; tol_a = 0
 * when not computed, e.g. results written before it). */

static void methods_convergence(rbs_report_ctx *c)
{
    char b[1024];
    for (int m = 0; m < rbs_figkit_nmethods(); m++) {
        const int method = rbs_figkit_report_id(m); /* report order: VP first */
        const rbs_method_result *mr = rbs_rt_method(c, method);
        if (!mr || !mr->floquet.computed || !isfinite(mr->floquet.ev.value))
            continue;
        const double ta = mr->floquet.tol_a, sa = mr->floquet.speed_a, tb = mr->floquet.tol_b,
                     sb = mr->floquet.speed_b;
        char e1[16], e2[16], e3[16], e4[16];
        if (ta > 0 && isfinite(sa) && isfinite(tb) && isfinite(sb))
            snprintf(b, sizeof b,
                     "the loss of synchronous stability located at integrator tolerance %s is %.4f rad/s, at %s "
                     "%.4f rad/s: it moves by %s rad/s (%s of the speed step).",
                     rbs_rt_e_text(e1, sizeof e1, ta, 2), sa, rbs_rt_e_text(e2, sizeof e2, tb, 2), sb,
                     rbs_rt_e_text(e3, sizeof e3, fabs(sa - sb), 2), rbs_rt_e_text(e4, sizeof e4, fabs(sa - sb) / c->r->step, 2));
        else
            snprintf(b, sizeof b,
                     "no tolerance study is stored in these results: the loss of synchronous stability (%.2f rad/s) "
                     "was located at the run's integrator tolerance %s only (Newton residual at most %s).",
                     mr->floquet.ev.value, rbs_rt_e_text(e1, sizeof e1, c->r->tolerance, 2),
                     rbs_rt_e_text(e2, sizeof e2, mr->floquet.max_residual, 2));
        char lead[48];
        snprintf(lead, sizeof lead, "Convergence (%s):", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 0);
    }
}

/* One cell of the sensitivity table: a speed, or the windows ("none", "1050–1080 (P3)"). */
static void sens_cell(char *b, size_t n, int row, const double *ev, double coast, const rbs_periodic_window *w,
                      size_t nw)
{
    static const int EV[3] = {RBS_EV_CRITICAL, RBS_EV_BIFURCATION, RBS_EV_OIL_WHIRL};
    if (row < 3)
        rbs_rt_fnum(b, n, ev[EV[row]], 1);
    else if (row == 3)
        rbs_rt_fnum(b, n, coast, 1);
    else if (!nw)
        snprintf(b, n, "none");
    else if (w[0].stop > w[0].start) /* compact: the columns are narrow */
        snprintf(b, n, "%g–%g P%d%s", w[0].start, w[0].stop, w[0].period, nw > 1 ? " …" : "");
    else
        snprintf(b, n, "%g P%d%s", w[0].start, w[0].period, nw > 1 ? " …" : "");
}

/* The events recomputed with the Poincaré tolerances halved and doubled (rbs_analysis_threshold_case). */
static void methods_sensitivity(rbs_report_ctx *c)
{
    int any = 0;
    for (size_t m = 0; m < c->r->n_methods; m++)
        any |= c->r->methods[m].present && c->r->methods[m].annotated;
    if (!any || !rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL))
        return;
    rbs_pdfdoc_table t = {.ncol = 7, .size = 8};
    int pair[2]; /* the column groups: the pair the report compares, its subject (VP) first */
    rbs_method_pair_ids(0, pair);
    static const char *const TOL[3] = {"½×", "1×", "2×"};
    char hb[6][32];
    const char *H[7] = {"[rad/s]"};
    for (int k = 0; k < 6; k++) {
        snprintf(hb[k], sizeof hb[k], "%s %s", rbs_method_info_of(pair[k / 3])->short_title, TOL[k % 3]);
        H[1 + k] = hb[k];
    }
    t.w[0] = 100;
    for (int k = 0; k < 7; k++) {
        t.head[k] = H[k];
        t.right[k] = k > 0;
        if (k)
            t.w[k] = (RBS_REPORT_TEXT_W - t.w[0]) / 6;
    }
    char cap[256], e1[16];
    snprintf(cap, sizeof cap,
             "Threshold sensitivity: the events recomputed from the stored Poincaré points with both tolerances "
             "(%s C) halved (½×) and doubled (2×); 1× as reported. Windows: speeds, P = period.",
             rbs_rt_e_text(e1, sizeof e1, RBS_BIF_SPREAD, 1));
    rbs_rt_table_begin(c, &t, cap);
    static const char *const ROW[5] = {"first critical speed", "bifurcation point", "oil-film instability",
                                       "coast-down return", "periodic windows"};
    const int cols = 1 + 3 * 2;
    for (int row = 0; row < 5; row++) {
        char cell[7][64];
        const char *cells[7] = {ROW[row]};
        for (int q = 1; q < cols; q++) {
            const int method = pair[(q - 1) / 3], f = (q - 1) % 3;
            const rbs_method_result *mr = rbs_rt_method(c, method);
            cell[q][0] = '\0';
            if (mr && mr->annotated) {
                double ev[RBS_NEVENTS];
                for (int e = 0; e < RBS_NEVENTS; e++)
                    ev[e] = f == 1 ? mr->events[e].value : mr->sensitivity[f / 2].events[e];
                const rbs_threshold_case *T = f == 1 ? NULL : &mr->sensitivity[f / 2];
                sens_cell(cell[q], sizeof cell[q], row, ev, T ? T->coastdown_return : mr->coastdown_return,
                          T ? T->windows : mr->windows, T ? T->n_windows : mr->n_windows);
            }
            cells[q] = cell[q];
        }
        int wrap = 0; /* a window cell wider than its column (paper-geometry: "1380–1400 P5 …") wraps */
        for (int q = 1; q < cols && row == 4; q++) {
            const char *next;
            wrap |= rbs_pdfdoc_table_wrap(&c->doc, &t, cells[q], t.w[q] - 6, &next) < strlen(cells[q]);
        }
        if (wrap)
            rbs_pdfdoc_table_row_wrap(&c->doc, &t, cells);
        else
            rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    rbs_pdfdoc_para(&c->doc,
                    "The linear stability threshold and the located loss of synchronous stability do not read the "
                    "Poincaré points and are the same at every threshold. A move of one speed step is the sweep's "
                    "resolution; larger moves are listed under Warnings.",
                    8.5);
}

void rbs_rt_sec_methods(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    snprintf(b, sizeof b,
             "the dimensional equations of motion (doc/method.md §3) are integrated with the embedded Dormand–Prince 5(4) "
             "Runge–Kutta pair with error control (relative tolerance %.0e) and dense output, so the Poincaré "
             "samples fall exactly on t = 2πk/Ω and the spectra get uniform samples; the step follows the stiff oil "
             "film rather than a fixed number of steps per revolution.%s%s%s",
             r->tolerance,
             /* the stiff stretches' method as recorded (issue 24; -1: an older file, which does not say) */
             r->stiff_method >= 0 ? " Where the film turns the equations stiff (a journal near its wall, as in an "
                                    "oil whip) and the explicit step falls below T/1000, the steps run on the L-stable "
                                  : "",
             r->stiff_method == RBS_STIFF_RADAU   ? "Radau IIA method of order 5 (RADAU5's scheme)"
             : r->stiff_method == RBS_STIFF_RODAS ? "Rosenbrock method RODAS of order 4"
                                                  : "",
             r->stiff_method >= 0 ? " with the analytic Jacobian, back to Dormand–Prince where the film relaxes "
                                    "(doc/method.md §4)."
                                  : "");
    rbs_pdfdoc_para_lead(&c->doc, "Integration:", b, 9.5, 0);
    snprintf(b, sizeof b,
             "%g to %g rad/s in steps of %g rad/s, %s. The first speed starts from the static equilibrium (Newton "
             "solve of the static balance). These settings, the revolutions and the integrator below hold for every "
             "figure of the sweeps; the captions do not repeat them.",
             r->start, r->stop, r->step, rbs_figkit_mode_text(r->mode));
    rbs_pdfdoc_para_lead(&c->doc, "Sweep:", b, 9.5, 0);
    snprintf(b, sizeof b,
             "%u revolutions per speed, of which the first %u are discarded as transient%s; the remaining "
             "revolutions are sampled.",
             r->revolutions, r->transient,
             r->early_exit
                 ? " or fewer (doc/method.md §5): a period-1 transient ends once three successive Poincaré points "
                   "agree to 1e-9 of the clearance, and its kept window is that orbit, integrated once and repeated; "
                   "near the threshold, where it converges slowly, the period-1 orbit is found by shooting (Newton "
                   "on the stroboscopic map) and accepted only when stable and next to the current state; a "
                   "quasi-periodic or chaotic transient ends when two consecutive 50-revolution windows match, or "
                   "from revolution 200 on two consecutive 100-revolution windows (amplitude envelope and centre "
                   "within 2e-4 C, Poincaré radius and phase distributions within a Kolmogorov–Smirnov distance "
                   "of 0.2), and the matching windows count as the start of the kept window. Coast-down speeds "
                   "keep 50 revolutions; the first of them, the run-up's top speed again, starts on the attractor "
                   "the run-up ended on there and has no transient; the others may end on the run-up's attractor "
                   "at the same speed (from revolution 100, their last 50 revolutions within the distribution "
                   "tests and 1 % of its amplitudes)"
                 : " (no early exit)");
    rbs_pdfdoc_para_lead(&c->doc, "Transient:", b, 9.5, 0);
    for (int m = 0; m < rbs_figkit_nmethods(); m++) {
        int method = rbs_figkit_report_id(m); /* report order: VP first */
        const rbs_method_result *mr = rbs_rt_method(c, method);
        if (!mr || !mr->n_speeds)
            continue;
        size_t early = 0, shot = 0, reused = 0, longw = 0, on_ref = 0;
        unsigned lo = UINT_MAX, hi = 0;
        for (size_t i = 0; i < mr->n_speeds; i++) {
            const rbs_speed_result *sp = &mr->speeds[i];
            unsigned u = sp->transient_used;
            early += u < r->transient;
            shot += sp->shoot_nfev > 0;
            reused += sp->kept_reused > 0;
            longw += sp->settle_win > 50.0; /* NaN (files without the key) counts as none */
            lo = u < lo ? u : lo;
            hi = u > hi ? u : hi;
        }
        for (size_t i = 0; i < mr->n_coast; i++)
            on_ref += mr->coast[i].settle_ref > 0.0;
        size_t L = (size_t)snprintf(b, sizeof b,
                                    "the transient ended early at %zu of %zu speeds (%u to %u revolutions discarded); "
                                    "shooting was used at %zu, settled windows were reused at %zu (the long windows "
                                    "at %zu).",
                                    early, mr->n_speeds, lo, hi, shot, reused, longw);
        if (mr->n_coast && L < sizeof b)
            snprintf(b + L, sizeof b - L, " Coast-down: %zu of %zu speeds ended on the run-up's attractor.", on_ref,
                     mr->n_coast);
        char lead[48];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 10);
    }
    snprintf(b, sizeof b,
             "amplitude = half peak-to-peak over the kept window from dense output; Poincaré section stroboscopic "
             "at t = 2πk/Ω; spectra of Y1 and Y2 over the kept window, mean removed, Hann window, FFTW real-to-complex "
             "at %u samples per revolution, amplitude in clearance units, bins every %.4g order.",
             r->spectrum_spr, r->spectrum_order_step);
    rbs_pdfdoc_para_lead(&c->doc, "Analysis:", b, 9.5, 0);
    rbs_pdfdoc_para_lead(&c->doc, "Linear stability:",
              "Jacobian of the model at the static equilibrium per speed, eigenvalues with LAPACK: damped natural "
              "frequencies, log decrements δ = −2π Re λ / |Im λ|, and the threshold speed where the largest real "
              "part crosses zero.",
              9.5, 0);
    methods_classification(c);
    methods_convergence(c);
    methods_sensitivity(c);
    rbs_pdfdoc_gap(&c->doc, 4);
    int pair[2]; /* the pair the report compares: VP, traditional */
    rbs_method_pair_ids(0, pair);
    unsigned long rv = rbs_rt_method(c, pair[0]) ? rbs_rt_method(c, pair[0])->rhs_evals : 0,
                  rt = rbs_rt_method(c, pair[1]) ? rbs_rt_method(c, pair[1])->rhs_evals : 0;
    snprintf(b, sizeof b, "right-hand-side evaluations: %s %lu, %s %lu; sweeps %.2f s wall on %u thread(s)%s.",
             rbs_figkit_method_label(pair[0]), rv, rbs_figkit_method_label(pair[1]), rt, r->wall_seconds, r->threads,
             r->threads == 0 ? " (timings masked)" : "");
    rbs_pdfdoc_para_lead(&c->doc, "Cost:", b, 9.5, 0);
}

/* The bulk-flow seal model against the published measurements (rbs_bulkflow_cases; doc/validation.md):
 * measured, Childs short-seal, Black–Jenssen and the relative errors, per seal. Computed here from the
 * model (it does not depend on the run). */
void rbs_rt_sec_validation(rbs_report_ctx *c)
{
    rbs_pdfdoc_para(&c->doc,
                    "The bulk-flow seal model (doc/method.md §3.6) against measured plain annular seals, with the "
                    "published inputs only (Hirs' n0 = 0.079, m0 = −0.25; the measured inlet loss and swirl): leakage "
                    "from the pressure balance, coefficients of Childs' short-seal solution with inlet swirl and of "
                    "the Black–Jenssen finite-length correction. Every number is shown, including the misses.",
                    9.5);
    const rbs_bulkflow_case *cs;
    const size_t n = rbs_bulkflow_cases(&cs);
    static const char *const Q[6] = {"leakage Q [l/s]", "K [MN/m]", "k [MN/m]", "C [kN s/m]", "c [kN s/m]", "M [kg]"};
    static const double S[6] = {1e-3, 1e6, 1e6, 1e3, 1e3, 1.0};
    for (size_t i = 0; i < n; i++) {
        const rbs_bulkflow_case *k = &cs[i];
        rbs_bulkflow_leakage l;
        rbs_bulkflow_coeffs co[2];
        if (rbs_bulkflow_leakage_solve(&k->p, k->omega, &l, NULL) != RBS_OK ||
            rbs_bulkflow_coeffs_eval(&k->p, RBS_BULKFLOW_CHILDS, k->omega, &l, &co[0], NULL) != RBS_OK ||
            rbs_bulkflow_coeffs_eval(&k->p, RBS_BULKFLOW_BLACK_JENSSEN, k->omega, &l, &co[1], NULL) != RBS_OK)
            continue;
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_table t = {.ncol = 6, .size = 8.5};
        static const char *const H[6] = {"quantity", "measured", "Childs", "error", "Black–Jenssen", "error"};
        for (int q = 0; q < 6; q++) {
            t.head[q] = H[q];
            t.right[q] = q > 0;
            t.w[q] = q ? RBS_REPORT_TEXT_W * 0.15 : RBS_REPORT_TEXT_W * 0.25;
        }
        rbs_rt_table_begin(c, &t, k->name);
        const double meas[6] = {k->Q, k->K, k->k, k->C, k->c, k->M};
        for (int q = 0; q < 6; q++) {
            if (!isfinite(meas[q]))
                continue;
            const double a = q == 0 ? l.Q : (double[]){0, co[0].K, co[0].k, co[0].C, co[0].c, co[0].M}[q];
            const double b = q == 0 ? l.Q : (double[]){0, co[1].K, co[1].k, co[1].C, co[1].c, co[1].M}[q];
            char v[5][32];
            snprintf(v[0], sizeof v[0], "%.4g", meas[q] / S[q]);
            snprintf(v[1], sizeof v[1], "%.4g", a / S[q]);
            snprintf(v[2], sizeof v[2], "%+.1f %%", 100.0 * (a / meas[q] - 1.0));
            snprintf(v[3], sizeof v[3], "%.4g", b / S[q]);
            snprintf(v[4], sizeof v[4], "%+.1f %%", 100.0 * (b / meas[q] - 1.0));
            const char *cells[6] = {Q[q], v[0], v[1], v[2], v[3], v[4]};
            rbs_pdfdoc_table_row(&c->doc, &t, cells);
        }
        rbs_pdfdoc_table_end(&c->doc);
    }
}

/* ------------------------------------------------------------------------------------------------ */
/* Synchronous stability loss: per method, the located loss of the period-1 orbit (Floquet analysis of
 * the continued branch) in the field's words — type, speed, critical multipliers, torus frequency
 * ratio against the sweep's sub-synchronous line, criticality, the coast-down return and hysteresis —
 * related to the linear threshold at the static equilibrium and the grid bifurcation point; absent
 * events with their reasons; speeds classified transient. */

static const char *floquet_type_phrase(int type)
{
    switch (type) {
    case RBS_BIF_NEIMARK_SACKER: return "Neimark–Sacker bifurcation (secondary Hopf: a complex pair of Floquet multipliers leaves the unit circle)";
    case RBS_BIF_PERIOD_DOUBLING: return "period-doubling bifurcation (a Floquet multiplier leaves the unit circle through −1)";
    case RBS_BIF_FOLD: return "fold (saddle-node) of the orbit (a Floquet multiplier leaves the unit circle through +1: a jump)";
    default: return "bifurcation of undetermined type";
    }
}

static void floquet_method_text(rbs_report_ctx *c, int method, char *b, size_t n)
{
    const rbs_method_result *m = rbs_rt_method(c, method);
    const rbs_floquet_event *F = &m->floquet;
    size_t L = 0;
#define FQ_ADD(...)                                                                                                  \
    do {                                                                                                          \
        if (L < n)                                                                                                \
            L += (size_t)snprintf(b + L, n - L, __VA_ARGS__);                                                     \
    } while (0)
    if (!F->computed) {
        FQ_ADD("no Floquet analysis in these results (an independent sweep, or results written before it existed).");
        return;
    }
    double v = F->ev.value, thr = m->events[RBS_EV_STABILITY].value, grid = m->events[RBS_EV_BIFURCATION].value;
    if (!isfinite(v)) {
        FQ_ADD("no loss of synchronous stability located: %s.", F->ev.reason[0] ? F->ev.reason : "not found in the speed range");
    } else {
        char re[32], im[32];
        rbs_rt_fnum(re, sizeof re, F->mu_re, 4);
        rbs_rt_fnum(im, sizeof im, fabs(F->mu_im), 4);
        const char *crit = F->criticality == RBS_CRIT_SUPERCRITICAL ? "supercritical "
                           : F->criticality == RBS_CRIT_SUBCRITICAL  ? "subcritical "
                                                                     : "";
        FQ_ADD("the synchronous orbit loses stability in a %s%s at %.2f rad/s (located to %.2g rad/s; critical "
               "multipliers μ = %s ± %si, |μ| = %.6f).",
               crit, floquet_type_phrase(F->type), v, F->bracket, re, im, F->mu_abs);
        if (F->type == RBS_BIF_NEIMARK_SACKER) {
            FQ_ADD(" The emerging whirl is at %.3f× (arg μ / 2π)", F->ratio);
            if (isfinite(F->sweep_line_order))
                FQ_ADD("; the sweep sees %.3f× at %g rad/s just above.", F->sweep_line_order, F->sweep_line_speed);
            else
                FQ_ADD("; the sweep shows no sub-synchronous line just above.");
        } else if (F->type == RBS_BIF_PERIOD_DOUBLING)
            FQ_ADD(" The emerging motion is period-2 (a 0.5× line).");
        if (F->criticality == RBS_CRIT_SUPERCRITICAL)
            FQ_ADD(" Supercritical: the sub-synchronous amplitude grows from zero above the loss (fit of a² = α + β (Ω − Ωc) "
                   "on %u settled speeds: α = %.3g C², β = %.3g C²/(rad/s), jump share %.2f against ≈ 1 for a jump).",
                   F->crit_used, F->crit_alpha, F->crit_slope, F->crit_jump);
        else if (F->criticality == RBS_CRIT_SUBCRITICAL)
            FQ_ADD(" Subcritical: %s (fit of a² = α + β (Ω − Ωc) on %u settled speeds: jump share %.2f of the first "
                   "amplitude above) — the dangerous kind, a jump with hysteresis.",
                   F->hyst_status == RBS_HYST_BRACKET ? "a settled whirl on the coast-down coexists with the stable orbit below the loss"
                                                      : "the amplitude jumps at onset",
                   F->crit_used, F->crit_jump);
        else
            FQ_ADD(" Super- or subcritical could not be told from the sweep (criticality undetermined).");
        if (isfinite(F->fold_lo))
            FQ_ADD(" Soft, then folds: the small torus at %g rad/s jumps to a large whirl by %g rad/s.", F->fold_lo,
                   F->fold_hi);
        if (F->hyst_status == RBS_HYST_BRACKET) {
            FQ_ADD(" Hysteresis: going down, the coast-down regains period-1 between %g and %g rad/s (a width of %.1f to "
                   "%.1f rad/s below the loss; %u unsettled coast-down speed%s left out).",
                   F->regain_lo, F->regain_hi, v - F->regain_hi, v - F->regain_lo, F->hyst_excluded,
                   F->hyst_excluded == 1 ? "" : "s");
            /* issue 22: located between the grid speeds where the coast-down allows it (rbs_sweep_finish) */
            if (isfinite(F->return_lo))
                FQ_ADD(" Located between the grid speeds by %u coast-down run%s at bisection speeds: period-1 returns "
                       "between %.2f and %.2f rad/s (hysteresis %.1f to %.1f rad/s)%s%s.",
                       F->return_runs, F->return_runs == 1 ? "" : "s", F->return_lo, F->return_hi, v - F->return_hi,
                       v - F->return_lo, F->return_stop[0] ? "; stopped: " : "", F->return_stop);
        } else if (F->hyst_status == RBS_HYST_NONE || F->hyst_status == RBS_HYST_LOCATED) {
            FQ_ADD(" %s: the coast-down regains period-1 between %g and %g rad/s, the grid step that holds the "
                   "loss (%u unsettled coast-down speed%s left out).",
                   F->hyst_status == RBS_HYST_LOCATED ? "Hysteresis narrower than the grid step" : "No hysteresis",
                   F->regain_lo, F->regain_hi, F->hyst_excluded, F->hyst_excluded == 1 ? "" : "s");
            /* issue 22: located inside that step; a return below the loss is a hysteresis narrower than the grid */
            if (isfinite(F->return_lo))
                FQ_ADD(" Located between the grid speeds by %u coast-down run%s at bisection speeds: period-1 returns "
                       "between %.2f and %.2f rad/s%s%s%s.",
                       F->return_runs, F->return_runs == 1 ? "" : "s", F->return_lo, F->return_hi,
                       F->return_hi < v ? ", below the loss: a hysteresis narrower than the grid step" : "",
                       F->return_stop[0] ? "; stopped: " : "", F->return_stop);
        } else
            FQ_ADD(" Hysteresis not determined: %s.", F->hysteresis_reason[0] ? F->hysteresis_reason : "not computed");
        if (isfinite(thr)) {
            char d[32];
            rbs_rt_fsigned(d, sizeof d, v - thr, 1);
            FQ_ADD(" The linear stability threshold at the static equilibrium (eigenvalues of the model linearised "
                   "there, a linear estimate that ignores the unbalance orbit) is %.1f rad/s: the located loss of synchronous stability differs "
                   "by %s rad/s (%.1f %%).",
                   thr, d, 100.0 * (v - thr) / thr);
        } else
            FQ_ADD(" The linear estimate at the static equilibrium finds no threshold in the range (%s).",
                   m->events[RBS_EV_STABILITY].reason[0] ? m->events[RBS_EV_STABILITY].reason : "not found");
        if (isfinite(grid)) {
            char d[32];
            rbs_rt_fsigned(d, sizeof d, grid - v, 1);
            FQ_ADD(" The bifurcation point (the first grid speed whose Poincaré spread exceeds 1e-3 C) is %g rad/s (%s rad/s from the located loss of synchronous stability).",
                   grid, d);
        }
        for (size_t k = 1; k < F->n_crossings && k < RBS_FLOQ_MAX_CROSSINGS; k++)
            FQ_ADD(" Further crossing: the orbit %s stability at %.2f rad/s (%s, arg μ / 2π %.3f).",
                   F->crossings[k].direction < 0 ? "regains" : "loses", F->crossings[k].speed,
                   rbs_names_name(RBS_NAMES_BIF, F->crossings[k].type), F->crossings[k].ratio);
    }
    if (F->orbits && isfinite(F->max_residual))
        FQ_ADD(" Newton: orbits at %u speeds (%u failed), at most %u iterations, residual at most %.2g.", F->orbits,
               F->failures, F->max_iterations, F->max_residual);
    else if (F->orbits) /* never "nan" in a report */
        FQ_ADD(" Newton: orbits at %u speeds (%u failed), at most %u iterations, residual not finite.", F->orbits,
               F->failures, F->max_iterations);
    else
        FQ_ADD(" Newton: no period-1 orbit was computed (%u failed).", F->failures);
    size_t nt = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        nt += m->speeds[i].motion == RBS_MOTION_TRANSIENT;
    if (nt) {
        FQ_ADD(" %zu speed%s classified transient (Poincaré spread still growing through the kept window while max "
               "|μ| is within 1e-3 of 1):",
               nt, nt == 1 ? "" : "s");
        for (size_t i = 0, k = 0; i < m->n_speeds && k < 12; i++)
            if (m->speeds[i].motion == RBS_MOTION_TRANSIENT)
                FQ_ADD("%s %g", k++ ? "," : "", m->speeds[i].speed);
        FQ_ADD(" rad/s.");
    }
    /* issue 22: the largest Lyapunov exponent of the quasi-periodic and chaotic speeds */
    size_t nl = 0, nc = 0, imax = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (isfinite(m->speeds[i].lyap)) {
            if (!nl || m->speeds[i].lyap > m->speeds[imax].lyap)
                imax = i;
            nl++;
            nc += m->speeds[i].motion == RBS_MOTION_CHAOTIC;
        }
    if (nl) {
        const rbs_speed_result *sm = &m->speeds[imax];
        /* the exponent to the decimal of its standard error's second digit: its error is statistical
         * (issue 24: the tangent runs' tolerance moves it by a small fraction of it), so more digits would
         * print noise */
        const double se = sm->lyap_se;
        int dp = se > 0.0 && isfinite(se) ? (int)fmin(fmax(1.0 - floor(log10(se)), 1.0), 8.0) : 4;
        if (dp > 1 && isfinite(se) && round(se * pow(10.0, dp)) >= 100.0)
            dp--; /* 0.0996 rounds to 0.100: two digits are 0.10 */
        char pm[64] = ""; /* "± se" (no error: nothing, never "nan") */
        if (isfinite(se))
            snprintf(pm, sizeof pm, " ± %.*f", dp, se);
        char tol[48] = "";
        if (isfinite(c->r->lyap_tolerance))
            snprintf(tol, sizeof tol, " at tolerance %g", c->r->lyap_tolerance);
        /* "unsettled": a settled torus keeps its label without an exponent (Methods, motion classes) */
        FQ_ADD(" Largest Lyapunov exponent (variational equations%s, over %d revolutions after %d to align, "
               "%u × as many for a chaotic candidate, error from %d blocks) at the %zu unsettled quasi-periodic or "
               "chaotic speeds: at most %.*f%s per revolution (%g rad/s, averaged over %.0f); %zu chaotic "
               "(positive beyond %.0f errors and above %.3f), the others quasi-periodic.",
               tol, RBS_LYAP_REVS, RBS_LYAP_ALIGN, RBS_LYAP_CONFIRM, RBS_LYAP_BLOCKS, nl, dp, sm->lyap, pm,
               sm->speed, sm->lyap_revs, nc, RBS_LYAP_SIGMAS, RBS_LYAP_FLOOR);
    }
#undef FQ_ADD
}

void rbs_rt_sec_floquet(rbs_report_ctx *c)
{
    char b[3000];
    rbs_pdfdoc_para(&c->doc,
                    "The period-1 (synchronous) orbit is found at every speed by Newton shooting on the stroboscopic "
                    "map, continued from the previous speed; its Floquet multipliers μ are the eigenvalues of the "
                    "monodromy matrix. The orbit is stable while every |μ| < 1; the loss is located where max |μ| = 1 "
                    "between grid speeds.",
                    9.5);
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        int method = rbs_figkit_report_id(k); /* report order: VP first */
        if (!rbs_rt_method(c, method))
            continue;
        floquet_method_text(c, method, b, sizeof b);
        char lead[32];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 0);
    }
    int pair[2]; /* the pair the report compares: v VP, t traditional */
    rbs_method_pair_ids(0, pair);
    const rbs_method_result *v = rbs_rt_method(c, pair[0]), *t = rbs_rt_method(c, pair[1]);
    if (v && t && isfinite(v->floquet.ev.value) && isfinite(t->floquet.ev.value)) {
        char d[32];
        rbs_rt_fsigned(d, sizeof d, v->floquet.ev.value - t->floquet.ev.value, 2);
        snprintf(b, sizeof b, "the VP model moves the located loss of synchronous stability by %s rad/s (%.2f against %.2f rad/s).",
                 d, v->floquet.ev.value, t->floquet.ev.value);
        rbs_pdfdoc_para_lead(&c->doc, "VP − traditional:", b, 9.5, 0);
    }
}
