/* sweep.c — speed sweeps (doc/method.md §4–5).
 *
 * Modes: continuation (run-up; each speed starts from the previous speed's final state, the first from
 * the static equilibrium), independent (each speed from its own equilibrium), coastdown (top speed down).
 * After a contact or divergence a chain restarts the next speed from its equilibrium.
 * Coast-down beside the run-up (continuation mode, on by default): after a method's run-up, the same
 * chain continues downward from the run-up's final state at the top speed (the top speed is run again
 * from the attractor the run-up ended on), storing the same per-speed records in methods[].coast. It
 * stops once it has run RBS_COAST_BELOW grid steps below the speed where period-1 returns
 * (rbs_analysis_coastdown_return), else at the first speed. No linear modes (the run-up's are the same
 * speeds), no histories and no spectrum arrays are kept on the coast-down (its 1x and sub-synchronous
 * components are; the spectra would add about 3.5 MB to results.json of pump-default for no figure), and its
 * kept window is RBS_SWEEP_COAST_KEPT = 50 revolutions (the return of period-1, the bifurcation map's overlay
 * and the coast-down table need no more; a spectrum plan of its own length).
 * With early_exit and shooting on, each workspace has a shooting solver per method (rbs_periodic_new_rotor on
 * the workspace's rotor of that method, which it finds at the simulated speed): a slowly decaying near-period-1 transient ends on the converged, stable orbit
 * (rbs/sim.h); a history re-run uses it too, so it follows the same trajectory.
 * Coast-down speeds pass the run-up's kept window at the same speed to the simulation as a reference
 * attractor (rbs/sim.h ref_poincare): the transient may end once the last 50 revolutions lie on it.
 * Work items (one chain per method, run-up + coast-down, or one (method, speed) in independent mode) run
 * as OpenMP tasks (whichever thread is free takes the next). The coast-down depends on its run-up's final
 * state, so a method's up and down stay in one item on one thread; the method's Floquet pass needs only the
 * run-up, so in rbs_sweep_run (floquet_in_chain) the item starts it as a task of its own once the run-up is
 * done, and the thread whose chain ends first takes one, preferring the pass of a method whose chain still
 * runs its coast-down (start_floquet; on 2 threads: the thread that ends its chain first runs the other
 * method's branch beside that method's coast-down; the Lyapunov passes are tasks of one speed each,
 * rbs_periodic_method, so both threads share them at the end); the hysteresis part and the
 * located return, which read the coast-down and the pass's branch, are a task of their own once both are
 * done (part_done, from the pass's hook before its Lyapunov speeds: issue 24). Every item and task writes only its own slots of the results,
 * and each is computed the same way on any thread, so results do not depend on the thread count.
 * Per-thread workspaces (rotor contexts, integrator, simulation buffers, FFTW plan) are made once; no
 * allocation happens inside a run except the per-speed result arrays, which are the output.
 * Characteristic speeds (report speeds and events): the run-up keeps every speed's time history while it
 * runs (history capture does not change the stepping), rbs_sweep_finish moves those of the characteristic
 * speeds to methods[].hist and frees the rest; a speed without one (computed on another MPI rank) is re-run
 * from its stored start state, on the same trajectory. */
#include "rbs/sweep.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rbs/analysis.h"
#include "rbs/coeff_source.h"
#include "rbs/criteria.h"
#include "rbs/integrator.h"
#include "rbs/periodic.h"
#include "rbs/rotor.h"
#include "rbs/rotor_type.h"
#include "rbs/sim.h"
#include "rbs/spectrum.h"
#include "rbs/stability.h"
#include "rbs/warnings.h"

void rbs_sweep_opts_default(rbs_sweep_opts *o, const rbs_sweep_settings *s)
{
    *o = (rbs_sweep_opts){.s = *s, .fast = 1, .early_exit = 1, .linear = 1, .coastdown = 1, .shooting = 1,
                          .spectrum_spr = 64, .max_order = 3.0, .history_revs = 40, .history_spr = 32};
    for (int m = 0; m < RBS_NMETHODS; m++) /* every registered coefficient source */
        o->run_method[m] = 1;
}

int rbs_sweep_coastdown_on(const rbs_sweep_opts *o)
{
    return o->coastdown && o->s.mode == RBS_MODE_CONTINUATION;
}

double rbs_sweep_lyap_tolerance(const rbs_sweep_opts *o)
{
    return o->lyap_tolerance > 0.0 ? o->lyap_tolerance : RBS_LYAP_TOLERANCE;
}

size_t rbs_sweep_count(const rbs_sweep_settings *s)
{
    if (!(s->step > 0.0) || s->stop < s->start)
        return s->stop == s->start ? 1 : 0;
    return (size_t)floor((s->stop - s->start) / s->step + 1e-9) + 1;
}

static double speed_at(const rbs_sweep_settings *s, size_t i) { return s->start + (double)i * s->step; }

size_t rbs_sweep_items(const rbs_sweep_opts *o, rbs_sweep_item *items, size_t cap)
{
    const size_t n = rbs_sweep_count(&o->s);
    size_t k = 0;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        if (!o->run_method[m])
            continue;
        if (o->s.mode == RBS_MODE_INDEPENDENT) {
            for (size_t i = 0; i < n; i++, k++)
                if (k < cap)
                    items[k] = (rbs_sweep_item){.method = m, .first = i, .count = 1};
        } else {
            if (k < cap)
                items[k] = (rbs_sweep_item){.method = m, .first = 0, .count = n, .coastdown = rbs_sweep_coastdown_on(o)};
            k++;
        }
    }
    return k;
}

typedef struct workspace {
    rbs_rotor *rot[RBS_NMETHODS];
    rbs_periodic *shoot[RBS_NMETHODS];
    rbs_integrator *it;
    rbs_sim_result *res, *hres;
    rbs_spectrum *spec, *spec_coast;     /* kept window of the run-up / of the coast-down */
    double *amp, *famp;                  /* amplitude spectrum, full spectrum (2 bins - 1) */
} workspace;

static void ws_free(workspace *w)
{
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_rotor_free(w->rot[m]);
        rbs_periodic_free(w->shoot[m]);
    }
    rbs_integrator_free(w->it);
    rbs_sim_result_free(w->res);
    rbs_sim_result_free(w->hres);
    rbs_spectrum_free(w->spec);
    rbs_spectrum_free(w->spec_coast);
    free(w->amp);
    free(w->famp);
    memset(w, 0, sizeof *w);
}

/* Kept revolutions of the coast-down: RBS_SWEEP_COAST_KEPT, or the run-up's when that is shorter. */
static unsigned coast_kept(const rbs_sweep_opts *o)
{
    const unsigned k = o->s.revolutions - o->s.transient;
    return k < RBS_SWEEP_COAST_KEPT ? k : RBS_SWEEP_COAST_KEPT;
}

void rbs_sweep_sim_opts(const rbs_sweep_opts *o, int history, int coast, rbs_sim_opts *so)
{
    rbs_sim_opts_default(so);
    so->revolutions = o->s.revolutions;
    so->transient = o->s.transient;
    so->tolerance = o->s.tolerance;
    so->stiff_method = o->stiff_method;
    so->early_exit = o->early_exit;
    so->spectrum_spr = o->spectrum_spr;
    so->fast = o->fast;
    so->cancel = o->cancel;  /* a stop request is seen inside a speed, not only between speeds */
    if (history) {
        so->history_spr = o->history_spr;
        so->history_revs = o->history_revs;
    }
    if (coast)
        so->revolutions = so->transient + coast_kept(o); /* a shorter kept window on the coast-down */
}

static int ws_new(workspace *w, const rbs_model *m, const rbs_sweep_opts *o, rbs_error *err)
{
    memset(w, 0, sizeof *w);
    rbs_sim_opts so, sh;
    rbs_sweep_sim_opts(o, o->history_spr ? 1 : 0, 0, &so); /* the run-up keeps each speed's history */
    rbs_sweep_sim_opts(o, 1, 0, &sh);
    int st = RBS_OK;
    for (int k = 0; k < RBS_NMETHODS && st == RBS_OK; k++)
        if (o->run_method[k]) {
            st = rbs_rotor_new(&w->rot[k], m, k, err);
            /* the shooting solver on the simulation's own rotor: it shoots only at the speed the simulation
             * runs (rbs/sim.h), where rbs_periodic_set_param finds the rotor set already, so a VP speed's
             * table is built once instead of twice (issue 24); the rotor's state depends on the speed only,
             * so the orbits are the same bits */
            if (st == RBS_OK && o->early_exit && o->shooting)
                st = rbs_periodic_new_rotor(&w->shoot[k], w->rot[k], o->fast, err);
        }
    /* the rotor topology's state size (rbs/rotor_type.h; threemass: RBS_NSTATE) */
    if (st == RBS_OK) st = rbs_integrator_new(&w->it, rbs_rotor_params_type(&m->rotor)->n_state, err);
    if (st == RBS_OK) st = rbs_sim_result_new(&w->res, &so, err);
    if (st == RBS_OK && o->history_spr) st = rbs_sim_result_new(&w->hres, &sh, err);
    const size_t nspec = (size_t)(o->s.revolutions - o->s.transient) * o->spectrum_spr;
    if (st == RBS_OK) st = rbs_spectrum_new(&w->spec, nspec, err);
    if (st == RBS_OK && rbs_sweep_coastdown_on(o))
        st = rbs_spectrum_new(&w->spec_coast, (size_t)coast_kept(o) * o->spectrum_spr, err);
    if (st == RBS_OK) {
        w->amp = malloc(rbs_spectrum_bins(w->spec) * sizeof *w->amp);
        w->famp = malloc(2u * rbs_spectrum_bins(w->spec) * sizeof *w->famp);
        if (!w->amp || !w->famp)
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    if (st != RBS_OK)
        ws_free(w);
    return st;
}

/* One workspace per thread; on failure the ones made are kept for ws_array_free (which the callers
 * always call). */
static int ws_array_new(workspace **out, unsigned nt, const rbs_model *m, const rbs_sweep_opts *o, rbs_error *err)
{
    *out = calloc(nt, sizeof **out);
    if (!*out)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    int st = RBS_OK;
    for (unsigned t = 0; t < nt && st == RBS_OK; t++)
        st = ws_new(&(*out)[t], m, o, err);
    return st;
}

static void ws_array_free(workspace *W, unsigned nt)
{
    if (!W)
        return;
    for (unsigned t = 0; t < nt; t++)
        ws_free(&W[t]);
    free(W);
}

static double now_wall(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double now_cpu(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int rbs_sweep_prepare(const rbs_model *m, const rbs_sweep_opts *o, rbs_results *r, rbs_error *err)
{
    (void)m;
    if (o->s.transient >= o->s.revolutions)
        return rbs_error_set(err, RBS_EINVAL, "transient %u must be < revolutions %u", o->s.transient, o->s.revolutions);
    const size_t n = rbs_sweep_count(&o->s);
    if (n == 0)
        return rbs_error_set(err, RBS_EINVAL, "sweep %g:%g:%g has no speeds", o->s.start, o->s.step, o->s.stop);
    r->start = o->s.start;
    r->stop = o->s.stop;
    r->step = o->s.step;
    r->tolerance = o->s.tolerance;
    r->revolutions = o->s.revolutions;
    r->transient = o->s.transient;
    snprintf(r->mode, sizeof r->mode, "%s", rbs_mode_name(o->s.mode));
    r->spectrum_spr = o->spectrum_spr;
    r->spectrum_order_step = 1.0 / (double)(o->s.revolutions - o->s.transient);
    r->early_exit = o->early_exit;
    r->coastdown = rbs_sweep_coastdown_on(o);
    r->lyap_tolerance = rbs_sweep_lyap_tolerance(o);
    r->stiff_method = o->stiff_method;
    for (int k = 0; k < RBS_NMETHODS; k++) {
        rbs_method_result *mr = &r->methods[k];
        mr->present = 0;
        if (!o->run_method[k])
            continue;
        const int st = rbs_results_alloc_method(r, k, n, err);
        if (st != RBS_OK)
            return st;
        for (size_t i = 0; i < n; i++) {
            mr->speeds[i].speed = speed_at(&o->s, i);
            mr->modes[i].speed = mr->speeds[i].speed;
        }
        if (r->coastdown) {
            const int s2 = rbs_results_alloc_coast(r, k, n, err);
            if (s2 != RBS_OK)
                return s2;
            for (size_t i = 0; i < n; i++)
                mr->coast[i].speed = speed_at(&o->s, n - 1 - i);
        }
        for (int e = 0; e < RBS_NEVENTS; e++)
            mr->events[e].value = NAN;
    }
    return RBS_OK;
}

/* Store one finished simulation into its slot; spectra: keep the spectrum arrays (the components read
 * from them are stored either way). */
static int store_speed(workspace *w, const rbs_sweep_opts *o, const rbs_sim_result *res, rbs_speed_result *sr,
                       int spectra, rbs_error *err)
{
    sr->outcome = res->outcome;
    sr->outcome_rev = res->outcome_rev;
    memcpy(sr->amplitude, res->amplitude, sizeof sr->amplitude);
    memcpy(sr->start_state, res->start_state, sizeof sr->start_state);
    sr->clamped_share = res->clamped_share;
    sr->transient_used = res->transient_used;
    sr->kept_revs = res->kept_revs;
    sr->kept_reused = res->kept_reused;
    sr->settle_win = res->settle_window;
    sr->settle_ref = res->settle_ref;
    sr->revs_run = res->outcome == RBS_OUTCOME_OK ? res->revs_run : fmax(1.0, (double)res->outcome_rev);
    sr->shoot_nfev = (double)res->shoot_nfev;
    sr->rhs_per_rev = rbs_integrator_work(&res->stats) / sr->revs_run; /* RHS-equivalent: = nfev without Rosenbrock steps */
    free(sr->poincare);
    free(sr->spectrum_y1);
    free(sr->spectrum_y2);
    free(sr->fullspec_disk);
    free(sr->fullspec_journal);
    free(sr->hist);
    sr->poincare = NULL;
    sr->spectrum_y1 = sr->spectrum_y2 = NULL;
    sr->fullspec_disk = sr->fullspec_journal = NULL;
    sr->hist = NULL;
    sr->n_poincare = sr->n_spectrum = sr->n_hist = sr->n_fullspec = 0;
    if (res->outcome != RBS_OUTCOME_OK) {
        sr->motion = res->outcome == RBS_OUTCOME_CONTACT ? RBS_MOTION_CONTACT : RBS_MOTION_DIVERGED;
        sr->period = 0;
        return RBS_OK;
    }
    sr->poincare = malloc(res->n_poincare * RBS_NPC * sizeof(double));
    const size_t kept = res->kept_revs;
    rbs_spectrum *spec = w->spec_coast && res->n_spec == rbs_spectrum_length(w->spec_coast) ? w->spec_coast : w->spec;
    size_t nb = (size_t)floor(o->max_order * (double)kept) + 1;
    if (nb > rbs_spectrum_bins(spec))
        nb = rbs_spectrum_bins(spec);
    if (spectra) {
        sr->spectrum_y1 = malloc(nb * sizeof(double));
        sr->spectrum_y2 = malloc(nb * sizeof(double));
        sr->fullspec_disk = malloc((2 * nb - 1) * sizeof(double));
        sr->fullspec_journal = malloc((2 * nb - 1) * sizeof(double));
    }
    if (!sr->poincare || (spectra && (!sr->spectrum_y1 || !sr->spectrum_y2 || !sr->fullspec_disk || !sr->fullspec_journal)))
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    memcpy(sr->poincare, res->poincare, res->n_poincare * RBS_NPC * sizeof(double));
    sr->n_poincare = res->n_poincare;
    if (spectra && res->n_hist) {
        sr->hist = malloc(res->n_hist * RBS_NPC * sizeof(double));
        if (!sr->hist)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        memcpy(sr->hist, res->hist, res->n_hist * RBS_NPC * sizeof(double));
        sr->n_hist = res->n_hist;
    }
    double spread, div;
    sr->motion = rbs_analysis_motion(sr->poincare, sr->n_poincare, RBS_NPC, &sr->period, &spread, &div);
    sr->n_spectrum = spectra ? nb : 0;
    const double *sig[2] = {res->spec_y1, res->spec_y2};
    for (int c = 0; c < 2; c++) {
        if (res->n_spec != rbs_spectrum_length(spec))
            return rbs_error_set(err, RBS_ENUMERIC, "spectrum: %zu samples, expected %zu", res->n_spec,
                                 rbs_spectrum_length(spec));
        rbs_spectrum_amplitude(spec, sig[c], w->amp);
        if (spectra)
            memcpy(c == 0 ? sr->spectrum_y1 : sr->spectrum_y2, w->amp, nb * sizeof(double));
        rbs_analysis_components(w->amp, rbs_spectrum_bins(spec), (unsigned)kept, &sr->comp1x[c], &sr->comp_half[c],
                                &sr->half_order[c]);
    }
    if (spectra) { /* full spectra of x + iy, the same orders on both sides (rbs_spectrum_full clamps nb − 1) */
        const size_t m = nb - 1 < rbs_spectrum_length(spec) / 2 - 1 ? nb - 1 : rbs_spectrum_length(spec) / 2 - 1;
        for (int c = 0; c < 2; c++) {
            double *dst = c ? sr->fullspec_journal : sr->fullspec_disk;
            for (size_t j = 0; j < 2 * nb - 1; j++)
                dst[j] = 0.0;
            rbs_spectrum_full(spec, c ? res->spec_x2 : res->spec_x1, c ? res->spec_y2 : res->spec_y1, m, w->famp);
            memcpy(dst + (nb - 1 - m), w->famp, (2 * m + 1) * sizeof(double));
        }
        sr->n_fullspec = 2 * nb - 1;
    }
    return RBS_OK;
}

/* Linearised extras of one speed at the rotor's current speed (the static equilibrium): the complex 1x
 * unbalance response (amplitude in clearance units, phase lag behind the force in [-pi/2, 3pi/2)) and the seal
 * and bearing coefficients (rbs/criteria.h). NAN where unavailable or when the linear analysis is off. */
static void store_linear(const rbs_rotor *rot, int linear, rbs_speed_result *sr)
{
    for (int j = 0; j < 6; j++)
        sr->lin_amp[j] = sr->lin_phase[j] = sr->lin_seal[j] = NAN;
    for (int j = 0; j < 4; j++)
        sr->lin_brg2_k[j] = sr->lin_brg2_c[j] = sr->lin_brg3_k[j] = sr->lin_brg3_c[j] = NAN;
    if (!linear)
        return;
    const rbs_model *m = rbs_rotor_model(rot);
    rbs_error e;
    rbs_error_clear(&e);
    double zre[6], zim[6];
    if (rbs_stability_unbalance_response(rot, zre, zim, NULL, &e) == RBS_OK)
        for (int j = 0; j < 6; j++) {
            const double cl = j < 2 ? m->seal.clearance : m->bearing.clearance;
            double lag = -atan2(zim[j], zre[j]) - (j % 2 ? 0.5 * M_PI : 0.0);
            while (lag < -0.5 * M_PI)
                lag += 2.0 * M_PI;
            while (lag >= 1.5 * M_PI)
                lag -= 2.0 * M_PI;
            sr->lin_amp[j] = hypot(zre[j], zim[j]) / cl;
            sr->lin_phase[j] = lag;
        }
    rbs_linear_coeffs lc;
    rbs_error_clear(&e);
    if (rbs_criteria_linear_coeffs(rot, &lc, &e) == RBS_OK) {
        const double sc[6] = {lc.seal_K, lc.seal_k, lc.seal_C, lc.seal_c, lc.seal_M, lc.seal_wfr};
        memcpy(sr->lin_seal, sc, sizeof sc);
        memcpy(sr->lin_brg2_k, lc.brg_K[0], sizeof sr->lin_brg2_k);
        memcpy(sr->lin_brg2_c, lc.brg_C[0], sizeof sr->lin_brg2_c);
        memcpy(sr->lin_brg3_k, lc.brg_K[1], sizeof sr->lin_brg3_k);
        memcpy(sr->lin_brg3_c, lc.brg_C[1], sizeof sr->lin_brg3_c);
    }
}

/* Count one finished speed for the progress callback. */
static void tick(const rbs_sweep_opts *o, int method, double speed, size_t *done, size_t total)
{
    size_t d;
#pragma omp atomic capture
    d = ++*done;
    if (o->progress)
        o->progress(o->progress_ud, method, speed, d, total);
}

/* One chain of speeds: slots S[i0 + dir·k], k = 0..count-1, in run order (dir = +1 or -1); M: the modes of
 * the same slots to compute (NULL: none). y / *have_prev: the state carried along the chain (in: where the
 * first speed starts when *have_prev; out: the final state of the last speed run). coast (with dir = +1,
 * i0 = 0): stop by the coast-down rule; *ran gets the number of slots run. */
static int run_chain(workspace *w, const rbs_sweep_opts *o, int method, rbs_speed_result *S, rbs_modes *M, size_t i0,
                     size_t count, int dir, int coast, const rbs_speed_result *up, size_t n_up, double *y,
                     int *have_prev, size_t *ran, unsigned long *nfev, size_t *done, size_t total, rbs_error *err)
{
    rbs_rotor *rot = w->rot[method];
    rbs_sim_opts so;
    /* the run-up keeps every speed's time history (history capture does not change the stepping): the
     * characteristic speeds' histories then need no re-run */
    rbs_sweep_sim_opts(o, !coast && o->history_spr, coast, &so);
    so.shoot = w->shoot[method];
    int st = RBS_OK;
    size_t k = 0;
    for (; k < count && st == RBS_OK; k++) {
        if (o->cancel && *o->cancel) {
            st = rbs_error_set(err, RBS_EINTR, "interrupted");
            break;
        }
        const size_t i = dir > 0 ? i0 + k : i0 - k;
        rbs_speed_result *sr = &S[i];
        st = rbs_rotor_set_speed(rot, sr->speed, o->fast, err);
        if (st != RBS_OK)
            break;
        if (M) {
            rbs_modes *md = &M[i];
            rbs_error e2;
            rbs_error_clear(&e2);
            if (rbs_stability_modes(rot, md, NULL, &e2) != RBS_OK) {
                md->n = 0;
                md->max_re = NAN;
                md->unbalance_y1 = NAN;
                for (int q = 0; q < 4; q++)
                    md->equilibrium[q] = NAN;
            }
        }
        store_linear(rot, M != NULL, sr); /* modes are computed for the run-up only: so are these */
        const int continue_chain = *have_prev && o->s.mode != RBS_MODE_INDEPENDENT;
        if (!continue_chain) {
            rbs_error e2;
            rbs_error_clear(&e2);
            if (rbs_rotor_equilibrium(rot, y, NULL, &e2) != RBS_OK) {
                /* no static equilibrium at this speed: a result of that speed (reported as diverged, with
                 * nothing simulated), not the end of the sweep; the chain restarts at the next speed */
                memset(sr->start_state, 0, sizeof sr->start_state);
                sr->outcome = RBS_OUTCOME_DIVERGED;
                sr->outcome_rev = 0;
                sr->motion = RBS_MOTION_DIVERGED;
                *have_prev = 0;
                tick(o, method, sr->speed, done, total);
                continue;
            }
        }
        rbs_sim_opts top = so;
        if (coast && k == 0 && continue_chain && o->early_exit) {
            /* the coast-down's first speed is the run-up's top speed, started on the attractor the run-up
             * ended on after its whole transient and kept window at this same speed: no transient */
            top.transient = 0;
            top.revolutions = coast_kept(o);
        }
        /* a coast-down speed may end its transient on the run-up's attractor at the same speed (its kept
         * window, after the run-up's own transient rules): rbs/sim.h ref_poincare */
        const rbs_speed_result *ru = coast && up && k < n_up ? &up[n_up - 1 - k] : NULL;
        if (ru && ru->speed == sr->speed && ru->outcome == RBS_OUTCOME_OK && ru->poincare) {
            top.ref_poincare = ru->poincare;
            top.ref_n = ru->n_poincare;
            memcpy(top.ref_amp, ru->amplitude, sizeof top.ref_amp);
        }
        st = rbs_sim_run(rot, w->it, &top, y, w->res, err);
        if (st != RBS_OK)
            break;
        *nfev += (unsigned long)llround(rbs_integrator_work(&w->res->stats)); /* nfev unless Rosenbrock steps ran */
        st = store_speed(w, o, w->res, sr, !coast, err);
        if (w->res->outcome == RBS_OUTCOME_OK) {
            memcpy(y, w->res->final_state, RBS_NSTATE * sizeof *y);
            *have_prev = 1;
        } else {
            *have_prev = 0;
        }
        tick(o, method, sr->speed, done, total);
        if (coast && st == RBS_OK) {
            /* the coast-down rule: RBS_COAST_BELOW grid steps below the return of period-1 */
            const size_t ret = rbs_analysis_coastdown_return(S, k + 1);
            if (ret <= k && k - ret >= RBS_COAST_BELOW) {
                k++;
                break;
            }
        }
    }
    *ran = k;
    for (size_t j = k; coast && st == RBS_OK && j < count; j++)
        tick(o, method, S[k - 1].speed, done, total); /* the speeds it did not need, one call each */
    return st;
}

/* Status of the Floquet tasks started by the items (rbs_sweep_opts.floquet_in_chain), per method; left: the
 * parts of the method still running (its Floquet task and its coast-down), the last one done makes the
 * method's hysteresis and located return (lst, le: that step's status). */
typedef struct {
    int st[RBS_NMETHODS], lst[RBS_NMETHODS];
    int left[RBS_NMETHODS], cfail[RBS_NMETHODS]; /* cfail: the chain's coast-down failed */
    int fok[RBS_NMETHODS]; /* the Floquet part succeeded (its branch stored; written before its count) */
    rbs_error e[RBS_NMETHODS], le[RBS_NMETHODS];
    int queue[RBS_NMETHODS], nq; /* the methods whose pass is queued and not yet taken, in run-up order */
    int coasting[RBS_NMETHODS];  /* the method's chain still runs its coast-down (under rbs_floquet_queue) */
} floquet_tasks;

static int locate_return(const rbs_model *m, const rbs_sweep_opts *o, rbs_method_result *mr, rbs_error *err);

/* Issue 24 (work balance): one part of method k done (its Floquet task or its chain's coast-down); the last
 * of the two makes the method's hysteresis (rbs_periodic_hysteresis) and located return (locate_return) at
 * once, while the other method may still run, instead of in rbs_sweep_finish after both. Both read and
 * write only method k's slots, the same steps in the same order as rbs_sweep_finish takes them: the same
 * results. The seq_cst capture orders the other part's writes before this thread's reads. */
static void part_done(const rbs_model *m, const rbs_sweep_opts *o, rbs_results *r, floquet_tasks *ft, int k)
{
    int left;
#pragma omp atomic capture seq_cst
    left = --ft->left[k];
    if (left != 0 || !ft->fok[k] || ft->cfail[k])
        return;
    /* a task of its own: when the Floquet part is the last, it comes from the pass's hook with the period-n
     * orbits and the Lyapunov pass still to run, and an idle thread takes the located return beside them
     * (issue 24; they write none of the fields it reads, rbs/periodic.h) */
#pragma omp task default(none) firstprivate(k, m, o, r, ft)
    {
        rbs_method_result *mr = &r->methods[k];
        rbs_periodic_hysteresis(r, k);
        ft->lst[k] = mr->floquet.computed ? locate_return(m, o, mr, &ft->le[k]) : RBS_OK;
        mr->floquet.return_done = ft->lst[k] == RBS_OK;
    }
}

/* The Floquet task's part of method k is done once its branch is (rbs_periodic_method_hook); hooked is set
 * so that a pass that fails before its branch still counts its part once. */
typedef struct {
    const rbs_model *m;
    const rbs_sweep_opts *o;
    rbs_results *r;
    floquet_tasks *ft;
    int k, hooked;
} branch_hook;

static void on_branch_done(void *ud)
{
    branch_hook *h = ud;
    h->hooked = 1;
    h->ft->fok[h->k] = 1; /* the pass returns RBS_OK once its branch is stored */
    part_done(h->m, h->o, h->r, h->ft, h->k);
}

/* After a whole continuation run-up: its Floquet pass as an OpenMP task (any idle thread takes it while
 * this one goes on with the coast-down). It reads only the run-up's slots and writes their floquet fields
 * and methods[k].floquet; the coast-down writes methods[k].coast: no slot is shared. */
static int start_floquet(const rbs_model *m, const rbs_sweep_opts *o, const rbs_sweep_item *it, rbs_results *r,
                         floquet_tasks *ft)
{
    if (!ft || !o->floquet_in_chain || o->s.mode != RBS_MODE_CONTINUATION || it->first != 0 ||
        it->count != r->methods[it->method].n_speeds)
        return 0;
    const int k0 = it->method;
    ft->left[k0] = 2; /* the task and this chain's coast-down (part_done) */
#pragma omp critical(rbs_floquet_queue)
    {
        ft->queue[ft->nq++] = k0;
        ft->coasting[k0] = it->coastdown && r->methods[k0].coast != NULL;
    }
    /* every variable by value: the task outlives this frame (it runs after start_floquet has returned), so
     * the pointers are copied, never shared; what they point to (the caller's floquet_tasks, the results,
     * the model and options) lives until the end of rbs_sweep_run_items' parallel region, which waits for
     * the task */
#pragma omp task default(none) firstprivate(m, o, r, ft)
    {
        /* the pass this task runs (issue 24, work balance): a queued method whose chain still runs its
         * coast-down, else the one queued last. A thread whose chain is done takes a task while the other
         * chain may still run; that chain's pass (its branch, then Lyapunov tasks both threads share) is on
         * the critical path, since its own thread cannot start it, so it goes first (on 2 threads: the
         * thread that ends its chain first runs the other method's branch beside that method's coast-down,
         * then the remaining pass is shared). Each pass is computed the same way whichever task or thread
         * runs it: the same results. */
        int k;
#pragma omp critical(rbs_floquet_queue)
        {
            int q = ft->nq - 1;
            for (int j = ft->nq - 1; j >= 0; j--)
                if (ft->coasting[ft->queue[j]]) {
                    q = j;
                    break;
                }
            k = ft->queue[q];
            for (int j = q; j + 1 < ft->nq; j++)
                ft->queue[j] = ft->queue[j + 1];
            ft->nq--;
        }
        branch_hook h = {.m = m, .o = o, .r = r, .ft = ft, .k = k, .hooked = 0};
        ft->st[k] = rbs_periodic_method_hook(m, o->fast, r, k, on_branch_done, &h, o->lyap_tolerance, &ft->e[k]);
        if (!h.hooked) {
            ft->fok[k] = ft->st[k] == RBS_OK;
            part_done(m, o, r, ft, k);
        }
    }
    return 1;
}

static int run_item(workspace *w, const rbs_model *m, const rbs_sweep_opts *o, const rbs_sweep_item *it,
                    rbs_results *r, size_t *done, size_t total, floquet_tasks *ft, rbs_error *err)
{
    rbs_method_result *mr = &r->methods[it->method];
    double y[RBS_NSTATE];
    int have_prev = 0;
    const int down = (o->s.mode == RBS_MODE_COASTDOWN);
    const double c0 = now_cpu(), w0 = now_wall();
    unsigned long nfev = 0;
    size_t ran = 0;
    int st = run_chain(w, o, it->method, mr->speeds, o->linear ? mr->modes : NULL,
                       down ? it->first + it->count - 1 : it->first, it->count, down ? -1 : 1, 0, NULL, 0, y,
                       &have_prev, &ran, &nfev, done, total, err);
    const int started = st == RBS_OK && start_floquet(m, o, it, r, ft);
    if (st == RBS_OK && it->coastdown && mr->coast) {
        /* coast-down: from the run-up's final state at the top speed (have_prev and y carry it) */
        st = run_chain(w, o, it->method, mr->coast, NULL, 0, mr->cap_coast, 1, 1, mr->speeds, mr->n_speeds, y,
                       &have_prev, &ran, &nfev, done, total, err);
        mr->n_coast = ran;
    }
    const double dc = now_cpu() - c0, dw = now_wall() - w0;
#pragma omp critical(rbs_sweep_timing)
    {
        mr->cpu_seconds += dc;
        mr->wall_seconds += dw;
        mr->rhs_evals += nfev;
    }
    if (started) {
#pragma omp critical(rbs_floquet_queue)
        ft->coasting[it->method] = 0;
        ft->cfail[it->method] = st != RBS_OK;
        part_done(m, o, r, ft, it->method); /* after a failed chain as well: the task's count */
    }
    return st;
}

static unsigned thread_count(const rbs_sweep_opts *o)
{
    return o->threads ? o->threads : (unsigned)omp_get_max_threads();
}

int rbs_sweep_run_items(const rbs_model *m, const rbs_sweep_opts *o, const rbs_sweep_item *items, size_t n_items,
                        rbs_results *r, rbs_error *err)
{
    const unsigned nt = thread_count(o);
    workspace *W = NULL;
    int st = ws_array_new(&W, nt, m, o, err);
    size_t total = 0, done = 0;
    for (size_t i = 0; i < n_items; i++)
        total += items[i].count * (items[i].coastdown ? 2 : 1);
    int fail = 0;
    size_t fail_idx = n_items;
    rbs_error first;
    rbs_error_clear(&first);
    floquet_tasks ft;
    ft.nq = 0;
    for (int k = 0; k < RBS_NMETHODS; k++) {
        ft.st[k] = ft.lst[k] = RBS_OK;
        ft.left[k] = ft.cfail[k] = ft.fok[k] = ft.queue[k] = ft.coasting[k] = 0;
        rbs_error_clear(&ft.e[k]);
        rbs_error_clear(&ft.le[k]);
    }
    if (st == RBS_OK) {
        /* one task per item (dynamic: whichever thread is free takes the next); an item may add its Floquet
         * task; the end of the parallel region waits for all of them */
#pragma omp parallel num_threads(nt)
#pragma omp single
        for (size_t i = 0; i < n_items; i++)
#pragma omp task firstprivate(i) shared(fail, fail_idx, first, done, ft)
        {
            int f;
#pragma omp atomic read
            f = fail;
            rbs_error e;
            rbs_error_clear(&e);
            int s = f ? RBS_OK : run_item(&W[omp_get_thread_num()], m, o, &items[i], r, &done, total, &ft, &e);
            if (s != RBS_OK) {
#pragma omp critical(rbs_sweep_fail)
                {
                    /* keep the failure of the lowest item index: the same message whatever the threads */
                    if (i < fail_idx) {
                        fail_idx = i;
                        first = e;
                        first.status = s;
                    }
#pragma omp atomic write
                    fail = 1; /* atomic as well: the other tasks read it outside the critical section */
                }
            }
        }
        if (fail) {
            st = first.status;
            if (err)
                *err = first;
        }
        for (int k = 0; k < RBS_NMETHODS && st == RBS_OK; k++)
            if (ft.st[k] != RBS_OK) {
                st = ft.st[k];
                if (err)
                    *err = ft.e[k];
            }
        for (int k = 0; k < RBS_NMETHODS && st == RBS_OK; k++)
            if (ft.lst[k] != RBS_OK) {
                st = ft.lst[k];
                if (err)
                    *err = ft.le[k];
            }
    }
    ws_array_free(W, nt);
    return st;
}

/* Speed index nearest to v. */
static size_t nearest(const rbs_method_result *mr, double v)
{
    size_t b = 0;
    for (size_t i = 1; i < mr->n_speeds; i++)
        if (fabs(mr->speeds[i].speed - v) < fabs(mr->speeds[b].speed - v))
            b = i;
    return b;
}

/* Issue 22: locate the coast-down's return to period-1 between the grid speeds of its bracket (regain_lo
 * period-1, regain_hi the lowest settled whirl; hysteresis status bracket or none, the latter a grid step
 * that holds the loss, where a return below the loss is a hysteresis narrower than the grid step) the
 * way a coast-down finds it: from the
 * whirl's final state at regain_hi (the next coast-down speed's start state), one coast-down run (its
 * transient and kept window, the same settle test) at the middle speed; period-1 there (disk Poincaré
 * spread <= RBS_BIF_SPREAD) moves the low end up, a settled whirl moves the high end down and hands its
 * final state on; a whirl not settled after one run is run on from where it ended (the coast-down held at
 * that speed), up to RBS_SWEEP_RETURN_HOLD runs; a whirl that still did not settle, contact or divergence
 * ends the bisection with the bracket reached (return_stop says why). Not an error of the sweep when a run fails (only an interrupt is). */
static int locate_return(const rbs_model *m, const rbs_sweep_opts *o, rbs_method_result *mr, rbs_error *err)
{
    rbs_floquet_event *f = &mr->floquet;
    f->return_lo = f->return_hi = NAN;
    f->return_runs = 0;
    f->return_stop[0] = '\0';
    if (!mr->coast || !mr->n_coast || (f->hyst_status != RBS_HYST_BRACKET && f->hyst_status != RBS_HYST_NONE))
        return RBS_OK;
    size_t jh = mr->n_coast;
    for (size_t j = 0; j < mr->n_coast; j++)
        if (mr->coast[j].speed == f->regain_hi)
            jh = j;
    if (jh + 1 >= mr->n_coast || mr->coast[jh].outcome != RBS_OUTCOME_OK) {
        snprintf(f->return_stop, sizeof f->return_stop, "no coast-down state after the whirl at %g rad/s",
                 f->regain_hi);
        return RBS_OK;
    }
    double y[RBS_NSTATE];
    memcpy(y, mr->coast[jh + 1].start_state, sizeof y);
    rbs_rotor *rot = NULL;
    rbs_integrator *it = NULL;
    rbs_sim_result *res = NULL;
    rbs_sim_opts so;
    rbs_sweep_sim_opts(o, 0, 1, &so);
    rbs_error e;
    rbs_error_clear(&e);
    int st = rbs_rotor_new(&rot, m, mr->method, &e);
    if (st == RBS_OK)
        st = rbs_integrator_new(&it, rbs_rotor_nstate(rot), &e);
    if (st == RBS_OK)
        st = rbs_sim_result_new(&res, &so, &e);
    double lo = f->regain_lo, hi = f->regain_hi;
    double ym[RBS_NSTATE];
    for (unsigned k = 0; st == RBS_OK && k < RBS_SWEEP_RETURN_RUNS; k++) {
        const double mid = 0.5 * (lo + hi);
        st = rbs_rotor_set_speed(rot, mid, o->fast, &e);
        memcpy(ym, y, sizeof ym);
        int verdict = 0; /* +1 whirl, -1 period-1, 0 not settled */
        /* a whirl that has not settled is run on from where it ended (the coast-down held at this speed
         * longer), up to RBS_SWEEP_RETURN_HOLD runs */
        for (unsigned h = 0; st == RBS_OK && h < RBS_SWEEP_RETURN_HOLD && !verdict; h++) {
            st = rbs_sim_run(rot, it, &so, ym, res, &e);
            if (st != RBS_OK)
                break;
            f->return_runs++;
            if (res->outcome != RBS_OUTCOME_OK)
                break;
            const double sp = fmax(rbs_analysis_spread(res->poincare, res->n_poincare, RBS_NPC, 0),
                                   rbs_analysis_spread(res->poincare, res->n_poincare, RBS_NPC, 1));
            verdict = sp <= RBS_BIF_SPREAD ? -1 : res->settle_window != 0 ? 1 : 0;
            memcpy(ym, res->final_state, sizeof ym);
        }
        if (st != RBS_OK)
            break;
        if (res->outcome != RBS_OUTCOME_OK) {
            snprintf(f->return_stop, sizeof f->return_stop, "the run at %.5g rad/s ended in %s", mid,
                     res->outcome == RBS_OUTCOME_CONTACT ? "contact" : "divergence or a stiff stop");
            break;
        }
        if (!verdict) {
            snprintf(f->return_stop, sizeof f->return_stop, "the whirl at %.5g rad/s did not settle in %u runs",
                     mid, RBS_SWEEP_RETURN_HOLD);
            break;
        }
        if (verdict < 0) {
            lo = mid;
        } else {
            hi = mid;
            memcpy(y, ym, sizeof y);
        }
    }
    rbs_sim_result_free(res);
    rbs_integrator_free(it);
    rbs_rotor_free(rot);
    if (st == RBS_EINTR) {
        if (err)
            *err = e;
        return st;
    }
    if (st != RBS_OK)
        snprintf(f->return_stop, sizeof f->return_stop, "a run failed: %.70s", e.msg);
    if (f->return_runs) {
        f->return_lo = lo;
        f->return_hi = hi;
        /* the grid step held the loss, but period-1 returns below it: a hysteresis narrower than the grid
         * step; the status and the deprecated scalar say so too (one answer in results.json) */
        if (f->hyst_status == RBS_HYST_NONE && hi < f->ev.value) {
            f->hyst_status = RBS_HYST_LOCATED;
            f->hysteresis = f->ev.value - hi;
        }
    }
    return RBS_OK;
}

size_t rbs_sweep_operating_speeds(const rbs_results *r, const rbs_method_result *mr, double out[RBS_SWEEP_OP_SPEEDS])
{
    if (!r || !mr || !r->operating.given || !mr->n_speeds)
        return 0;
    const rbs_operating_range *op = &r->operating;
    const double v[RBS_SWEEP_OP_SPEEDS] = {op->min, op->rated, op->max, op->trip,
                                           mr->criteria.given && mr->criteria.evaluated[RBS_CRIT_ORBIT]
                                               ? mr->criteria.orbit.at_speed : NAN};
    size_t n = 0;
    for (int i = 0; i < RBS_SWEEP_OP_SPEEDS; i++)
        if (isfinite(v[i]) && v[i] >= r->start - 0.5 * r->step && v[i] <= r->stop + 0.5 * r->step)
            out[n++] = v[i];
    return n;
}

size_t rbs_sweep_operating_histories(const rbs_results *r, const rbs_method_result *mr, size_t hist[RBS_SWEEP_OP_SPEEDS],
                                     unsigned roles[RBS_SWEEP_OP_SPEEDS])
{
    if (!r || !mr || !r->operating.given || !mr->n_speeds || !mr->hist)
        return 0;
    const rbs_operating_range *op = &r->operating;
    const double v[RBS_SWEEP_OP_SPEEDS] = {op->min, op->rated, op->max, op->trip,
                                           mr->criteria.given && mr->criteria.evaluated[RBS_CRIT_ORBIT]
                                               ? mr->criteria.orbit.at_speed : NAN};
    size_t n = 0;
    for (int i = 0; i < RBS_SWEEP_OP_SPEEDS; i++) {
        if (!isfinite(v[i]) || v[i] < r->start - 0.5 * r->step || v[i] > r->stop + 0.5 * r->step)
            continue;
        const double g = mr->speeds[nearest(mr, v[i])].speed;
        size_t h = mr->n_hist;
        for (size_t j = 0; j < mr->n_hist; j++)
            if (mr->hist[j].n >= 2 && mr->hist[j].data && fabs(mr->hist[j].speed - g) <= 1e-9 * fmax(1.0, g))
                h = j;
        if (h == mr->n_hist)
            continue;
        size_t c = 0;
        while (c < n && hist[c] != h)
            c++;
        if (c == n) {
            hist[n] = h;
            roles[n++] = 0;
        }
        roles[c] |= 1u << i;
    }
    /* ascending speed (the roles' order already is, except the orbit margin's speed) */
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && mr->hist[hist[j - 1]].speed > mr->hist[hist[j]].speed; j--) {
            const size_t th = hist[j];
            const unsigned tr = roles[j];
            hist[j] = hist[j - 1];
            roles[j] = roles[j - 1];
            hist[j - 1] = th;
            roles[j - 1] = tr;
        }
    return n;
}

int rbs_sweep_finish(const rbs_model *m, const rbs_sweep_opts *o, const double *char_speeds, size_t n_char,
                     rbs_results *r, rbs_error *err)
{
    /* with floquet_in_chain the continuation items ran their methods' passes already (independent mode: not) */
    const int fst = rbs_periodic_sweep_tol(m, o->fast, o->threads, o->lyap_tolerance, o->floquet_in_chain, r, err);
    if (fst != RBS_OK)
        return fst;
    /* the methods' returns are independent (each run owns its rotor, solver and result): one thread each */
    int lst[RBS_NMETHODS];
    rbs_error le[RBS_NMETHODS];
#pragma omp parallel for num_threads(o->threads > 1 ? 2 : 1) schedule(static, 1) default(none) \
    shared(m, o, r, lst, le)
    for (int k = 0; k < RBS_NMETHODS; k++) {
        rbs_error_clear(&le[k]);
        lst[k] = r->methods[k].present && r->methods[k].floquet.computed && !r->methods[k].floquet.return_done
                     ? locate_return(m, o, &r->methods[k], &le[k])
                     : RBS_OK;
    }
    for (int k = 0; k < RBS_NMETHODS; k++)
        if (lst[k] != RBS_OK) {
            if (err)
                *err = le[k];
            return lst[k];
        }
    /* events, coast-down and annotations (the threshold sensitivity: about 0.2 G instructions a method) read
     * and write only their method: one thread each (issue 24) */
    int ast[RBS_NMETHODS] = {RBS_OK, RBS_OK};
#pragma omp parallel for num_threads(o->threads > 1 ? 2 : 1) schedule(static, 1) default(none) shared(r, ast)
    for (int k = 0; k < RBS_NMETHODS; k++)
        if (r->methods[k].present) {
            rbs_analysis_events(&r->methods[k]);
            rbs_analysis_coastdown(&r->methods[k]);
            ast[k] = rbs_analysis_annotate(&r->methods[k], r->spectrum_order_step);
        }
    for (int k = 0; k < RBS_NMETHODS; k++)
        if (ast[k] != RBS_OK)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    int cst = rbs_criteria_results(m, r, err);
    if (cst != RBS_OK)
        return cst;
    /* failed speeds carry no amplitude; an inconclusive sweep states no event and no verdict, the same in
     * results.json, the terminal, the index and the report (rbs/warnings.h) */
    rbs_warnings_null_failed(r);
    rbs_warnings_inconclusive_apply(r);
    if (!o->history_spr)
        return RBS_OK;
    /* characteristic speeds per method: report speeds + events, snapped to the grid, unique, ascending */
    typedef struct { int method; size_t idx; } hitem;
    hitem items[2 * (RBS_MAX_REPORT_SPEEDS + RBS_NEVENTS + RBS_SWEEP_OP_SPEEDS)];
    size_t ni = 0;
    for (int k = 0; k < RBS_NMETHODS; k++) {
        rbs_method_result *mr = &r->methods[k];
        if (!mr->present || !mr->n_speeds)
            continue;
        unsigned char *mark = calloc(mr->n_speeds, 1);
        if (!mark)
            return rbs_error_set(err, RBS_ENOMEM, "out of memory");
        for (size_t i = 0; i < n_char; i++)
            if (char_speeds[i] >= r->start - 0.5 * r->step && char_speeds[i] <= r->stop + 0.5 * r->step)
                mark[nearest(mr, char_speeds[i])] = 1;
        for (int e = 0; e < RBS_EV_STABILITY; e++)
            if (!isnan(mr->events[e].value))
                mark[nearest(mr, mr->events[e].value)] = 1;
        /* where the pump runs (issue 23): min, rated, maximum continuous and trip speed and the speed of the
         * smallest orbit margin, when the variant has an operating range inside the sweep */
        double opsp[RBS_SWEEP_OP_SPEEDS];
        const size_t nop = rbs_sweep_operating_speeds(r, mr, opsp);
        for (size_t i = 0; i < nop; i++)
            mark[nearest(mr, opsp[i])] = 1;
        size_t cnt = 0;
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mark[i] && mr->speeds[i].outcome == RBS_OUTCOME_OK && ni < sizeof items / sizeof items[0]) {
                items[ni++] = (hitem){k, i};
                cnt++;
            }
        free(mark);
        const int st = rbs_results_alloc_hist(r, k, cnt, err);
        if (st != RBS_OK)
            return st;
    }
    const unsigned nt = thread_count(o);
    workspace *W = NULL;
    int st = ws_array_new(&W, nt, m, o, err);
    /* slot of each item inside its method's history array (in item order = ascending speed) */
    size_t slot[sizeof items / sizeof items[0]];
    {
        size_t cnt[RBS_NMETHODS] = {0, 0};
        for (size_t i = 0; i < ni; i++)
            slot[i] = cnt[items[i].method]++;
    }
    int fail = 0;
    if (st == RBS_OK) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
        for (size_t i = 0; i < ni; i++) {
            workspace *w = &W[omp_get_thread_num()];
            rbs_method_result *mr = &r->methods[items[i].method];
            rbs_speed_result *sr = &mr->speeds[items[i].idx];
            rbs_history *h = &mr->hist[slot[i]];
            if (sr->hist) { /* the sweep's own run kept it: the same trajectory, no re-run */
                h->speed = sr->speed;
                h->spr = o->history_spr;
                h->n = sr->n_hist;
                h->rev0 = sr->transient_used + (unsigned)sr->kept_revs - (unsigned)(h->n / h->spr);
                h->data = sr->hist;
                sr->hist = NULL;
                sr->n_hist = 0;
                continue;
            }
            rbs_sim_opts sh;
            rbs_sweep_sim_opts(o, 1, 0, &sh);
            sh.shoot = w->shoot[items[i].method]; /* the same trajectory as the sweep's run */
            rbs_error e;
            rbs_error_clear(&e);
            int s = rbs_rotor_set_speed(w->rot[items[i].method], sr->speed, o->fast, &e);
            if (s == RBS_OK)
                s = rbs_sim_run(w->rot[items[i].method], w->it, &sh, sr->start_state, w->hres, &e);
            h->speed = sr->speed;
            h->spr = o->history_spr;
            if (s == RBS_OK && w->hres->n_hist) {
                h->n = w->hres->n_hist;
                h->rev0 = w->hres->transient_used + w->hres->kept_revs - (unsigned)(h->n / h->spr);
                h->data = malloc(h->n * RBS_NPC * sizeof(double));
                if (h->data)
                    memcpy(h->data, w->hres->hist, h->n * RBS_NPC * sizeof(double));
                else
                    s = RBS_ENOMEM;
            }
            if (s != RBS_OK) {
#pragma omp atomic write
                fail = s;
            }
        }
    }
    ws_array_free(W, nt);
    for (int k = 0; k < RBS_NMETHODS; k++) /* the other speeds' histories are not needed */
        for (size_t i = 0; i < r->methods[k].n_speeds; i++) {
            free(r->methods[k].speeds[i].hist);
            r->methods[k].speeds[i].hist = NULL;
            r->methods[k].speeds[i].n_hist = 0;
        }
    if (st == RBS_OK && fail)
        st = rbs_error_set(err, fail, "re-running a characteristic speed with its time history failed");
    return st;
}

int rbs_sweep_run(const rbs_model *model, const rbs_sweep_opts *o, const double *char_speeds, size_t n_char,
                  rbs_results *r, rbs_error *err)
{
    const double t0 = now_wall();
    int st = rbs_sweep_prepare(model, o, r, err);
    if (st != RBS_OK)
        return st;
    /* the VP tables shared by every rotor of this sweep (issue 24): on a shallow copy of the model, the
     * only one the cache serves (rbs/coeff_source.h) */
    rbs_model mc = *model;
    const rbs_model *m = &mc;
    mc.vp_cache = NULL;
    if (o->fast && o->run_method[RBS_METHOD_VP] && model->vp[0] &&
        (st = rbs_vp_cache_new(&mc.vp_cache, m, err)) != RBS_OK)
        return st;
    const size_t cap = rbs_sweep_items(o, NULL, 0);
    rbs_sweep_item *items = malloc((cap ? cap : 1) * sizeof *items);
    if (!items) {
        rbs_vp_cache_free(mc.vp_cache);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    rbs_sweep_items(o, items, cap);
    rbs_sweep_opts oc = *o;
    oc.floquet_in_chain = 1;
    st = rbs_sweep_run_items(m, &oc, items, cap, r, err);
    free(items);
    if (st == RBS_OK)
        st = rbs_sweep_finish(m, &oc, char_speeds, n_char, r, err);
    r->cache_tables = (unsigned long)rbs_vp_cache_size(mc.vp_cache);
    r->cache_hits = (unsigned long)rbs_vp_cache_hits(mc.vp_cache);
    rbs_vp_cache_free(mc.vp_cache);
    r->threads = thread_count(o);
    r->ranks = 1;
    r->wall_seconds = now_wall() - t0;
    return st;
}
