/* periodic_sweep.c — the Floquet analysis of a sweep (the rotor sweep driver of the shooter in periodic.c):
 * the continued period-1 branch of each method, its located loss of stability, the period-n speeds, the
 * Lyapunov pass and the hysteresis and criticality of the located loss.
 *
 * Method. Along a sweep's branch each Newton start is the secant through the two previous orbits (the
 * previous orbit when that fails); a located crossing starts from the two solved grid orbits. Period-n
 * speeds of a sweep: Newton on Pⁿ from the sweep's own state there. Largest Lyapunov exponent (issue 22)
 * at the quasi-periodic and chaotic speeds that did not settle (rbs_periodic_lyapunov), block standard
 * error, the speeds as OpenMP tasks; the label follows it (chaotic only when positive beyond 3 errors,
 * above 0.005/rev, confirmed over 400 revolutions). Hysteresis and criticality of the located loss:
 * rbs_periodic_hysteresis (settled coast-down bracket, amplitude fit a² = α + β(Ω − Ωc), a settled small
 * torus that folds). References: Seydel, "Practical Bifurcation and Stability Analysis" (3rd ed., Springer
 * 2010), ch. 7; Kuznetsov, "Elements of Applied Bifurcation Theory" (3rd ed., 2004), ch. 4; Benettin et al.
 * 1980 (Lyapunov exponents). */

#include <lapacke.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rbs/analysis.h"
#include "rbs/sim.h"

#include "periodic_priv.h"

#define NM RBS_PERIODIC_NMAX

/* ------------------------------------------------------------------------------------------------ */
/* Floquet analysis of a sweep: the continued period-1 branch of each method                         */

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double disk_spread(const rbs_speed_result *s)
{
    double sp = 0.0;
    for (int q = 0; q < 4 && s->poincare; q++)
        sp = fmax(sp, rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, q));
    return sp;
}

static void store_orbit(rbs_speed_result *s, const rbs_periodic_orbit *o, int ok)
{
    s->floquet_status = ok ? RBS_FLOQ_OK : RBS_FLOQ_FAILED;
    s->floquet_iterations = o->iterations;
    s->floquet_period = o->period_n;
    s->floquet_residual = o->residual;
    s->floquet_nfev = (unsigned)(o->nfev > 0xffffffffUL ? 0xffffffffUL : o->nfev);
    s->floquet_max_abs = ok ? o->max_abs : NAN;
    s->floquet_crit_arg = ok ? o->crit_arg : NAN;
    for (int k = 0; k < 12; k++) {
        s->floquet_mu_re[k] = ok ? o->mu_re[k] : NAN;
        s->floquet_mu_im[k] = ok ? o->mu_im[k] : NAN;
    }
}

/* The sweep's own state for a Newton start at speed i: the final state of that speed (the start state of
 * the next speed of the chain, which a continuation or coast-down chain takes from it), else its start. */
static const double *sweep_state(const rbs_method_result *mr, int mode, size_t i)
{
    if (mode == RBS_MODE_CONTINUATION && i + 1 < mr->n_speeds)
        return mr->speeds[i + 1].start_state;
    if (mode == RBS_MODE_COASTDOWN && i > 0)
        return mr->speeds[i - 1].start_state;
    return mr->speeds[i].start_state;
}

/* Strongest Y1 spectral line in 0.05 .. 0.95 orders at speed s (NAN without a spectrum). */
static double sweep_line(const rbs_speed_result *s, double order_step)
{
    double best = -1.0, at = NAN;
    for (size_t k = 0; s->spectrum_y1 && k < s->n_spectrum; k++) {
        const double ord = (double)k * order_step;
        if (ord >= 0.05 && ord <= 0.95 && s->spectrum_y1[k] > best) {
            best = s->spectrum_y1[k];
            at = ord;
        }
    }
    return at;
}

/* The period-n orbit at every speed the sweep classifies period-n (2 <= n <= RBS_PERIODIC_MAXN): Newton on
 * Pⁿ from the sweep's own state there, and max|P(x0) − x0| / scale at the orbit it finds. */
static void period_n_pass(rbs_periodic *p, const rbs_periodic_opts *o1, rbs_method_result *mr, int mode,
                          rbs_floquet_event *f)
{
    for (size_t i = 0; i < mr->n_speeds; i++) {
        rbs_speed_result *s = &mr->speeds[i];
        s->floquet_pn_status = RBS_FLOQ_NONE;
        s->floquet_pn_period = s->floquet_pn_iterations = s->floquet_pn_nfev = 0;
        s->floquet_pn_residual = s->floquet_pn_p1_residual = s->floquet_pn_max_abs = s->floquet_pn_crit_arg = NAN;
        for (int k = 0; k < 12; k++)
            s->floquet_pn_mu_re[k] = s->floquet_pn_mu_im[k] = NAN;
        if (s->outcome != RBS_OUTCOME_OK || s->motion != RBS_MOTION_PERIODN || s->period < 2 ||
            s->period > RBS_PERIODIC_MAXN)
            continue;
        rbs_periodic_opts o = *o1;
        o.period_n = (unsigned)s->period;
        rbs_error e;
        rbs_error_clear(&e);
        rbs_periodic_orbit orb;
        if (rbs_periodic_set_param(p, s->speed, &e) != RBS_OK)
            continue;
        const int ok = rbs_periodic_solve(p, &o, sweep_state(mr, mode, i), &orb, &e) == RBS_OK;
        double xT[NM];
        if (ok && rbs_periodic_map(p, o1, orb.x0, xT, NULL, NULL, &orb.nfev, &e) == RBS_OK)
            s->floquet_pn_p1_residual = rbs_pd_scaled_res(p, orb.x0, xT);
        f->nfev += orb.nfev;
        s->floquet_pn_status = ok ? RBS_FLOQ_OK : RBS_FLOQ_FAILED;
        s->floquet_pn_period = o.period_n;
        s->floquet_pn_iterations = orb.iterations;
        s->floquet_pn_nfev = (unsigned)(orb.nfev > 0xffffffffUL ? 0xffffffffUL : orb.nfev);
        s->floquet_pn_residual = orb.residual;
        if (!ok)
            continue;
        s->floquet_pn_max_abs = orb.max_abs;
        s->floquet_pn_crit_arg = orb.crit_arg;
        memcpy(s->floquet_pn_mu_re, orb.mu_re, sizeof s->floquet_pn_mu_re);
        memcpy(s->floquet_pn_mu_im, orb.mu_im, sizeof s->floquet_pn_mu_im);
    }
}

/* Issue 22: the largest Lyapunov exponent at every speed classified quasi-periodic or chaotic (outcome ok)
 * whose motion is neither periodic nor settled (doc/method.md §5): a speed whose transient ended on the settle
 * test (settle_window > 0: two windows of the same stationary attractor) keeps its label quasi-periodic
 * without one, unless the classifier called it chaotic, which only a positive exponent may confirm. From the
 * sweep's own state there; the label follows it: chaotic only when it is positive beyond RBS_LYAP_SIGMAS
 * standard errors and above RBS_LYAP_FLOOR, else quasi-periodic. A failed computation (contact during the
 * shot, the work cap of a stiff film) leaves the label and NAN. */
static int lyap_wanted(const rbs_speed_result *s)
{
    if (s->outcome != RBS_OUTCOME_OK || (s->motion != RBS_MOTION_QUASI && s->motion != RBS_MOTION_CHAOTIC))
        return 0;
    return !(s->settle_win > 0 && s->motion != RBS_MOTION_CHAOTIC); /* a settled torus: the exponent would only
                                                                      * restate it (and cost 120 revolutions) */
}

/* The exponent of speed i (lyap_wanted) on p; evaluations added to *nfev. */
static void lyapunov_speed(rbs_periodic *p, const rbs_periodic_opts *o, rbs_method_result *mr, int mode, size_t i,
                           unsigned long *nfev)
{
    /* o: the pass's options with the tangent runs' tolerance (lyapunov_pass) */
    rbs_speed_result *s = &mr->speeds[i];
    rbs_error e;
    rbs_error_clear(&e);
    if (rbs_periodic_set_param(p, s->speed, &e) != RBS_OK)
        return;
    double lam, se;
    if (rbs_periodic_lyapunov(p, o, sweep_state(mr, mode, i), RBS_LYAP_ALIGN, RBS_LYAP_REVS, RBS_LYAP_BLOCKS, &lam,
                              &se, nfev, &e) != RBS_OK)
        return;
    double revs = RBS_LYAP_REVS;
    if (lam > RBS_LYAP_SIGMAS * se && lam > RBS_LYAP_FLOOR) {
        /* a chaotic candidate: confirmed (or not) by an average over RBS_LYAP_CONFIRM times as long; the
         * block error of 100 revolutions can understate a slow drift of the finite-time exponent */
        double l2, s2;
        rbs_error_clear(&e);
        if (rbs_periodic_lyapunov(p, o, sweep_state(mr, mode, i), RBS_LYAP_ALIGN, RBS_LYAP_CONFIRM * RBS_LYAP_REVS,
                                  RBS_LYAP_BLOCKS, &l2, &s2, nfev, &e) == RBS_OK) {
            lam = l2, se = s2;
            revs = RBS_LYAP_CONFIRM * RBS_LYAP_REVS;
        }
    }
    s->lyap = lam;
    s->lyap_se = se;
    s->lyap_revs = revs;
    s->motion = lam > RBS_LYAP_SIGMAS * se && lam > RBS_LYAP_FLOOR ? RBS_MOTION_CHAOTIC : RBS_MOTION_QUASI;
}

/* Work balance (issue 24): the speeds of the pass are independent (each starts from the sweep's own state
 * with a fresh tangent vector), so they run as OpenMP tasks of RBS_LYAP_CHUNK speeds, each on a rotor and
 * shooting solver of its own, and an idle thread (the other method's chain done) takes a share; a speed's
 * exponent is computed the same way whichever thread runs it (rbs_periodic_set_param rebuilds the rotor at
 * the speed), so results do not depend on the thread count. Outside a parallel region the tasks run at once,
 * one after the other. A chunk whose rotor cannot be made leaves its speeds at NAN (as a failed shot).
 * *cpu: the CPU seconds of the tasks (thread CPU time, added). One speed a task: with the sweep's VP table
 * cache (rbs/coeff_source.h) a task's rotor costs no table build, so a task of one speed costs about what
 * its speed does (pump-default VP: +7 M of 20.2 G instructions against three a task) and the threads end
 * the pass at most one speed apart. */
#define RBS_LYAP_CHUNK 1
static void lyapunov_pass(const rbs_model *m, int method, int fast, const rbs_periodic_opts *o,
                          rbs_method_result *mr, int mode, rbs_floquet_event *f, double *cpu)
{
    unsigned long nfev = 0;
    double tcpu = 0.0;
    size_t idx[RBS_LYAP_CHUNK], nidx = 0;
    /* from the top speed down: the costly speeds (a larger orbit, more evaluations per revolution) are
     * mostly the high ones, and the first tasks made are the first taken, so the short ones fill the end */
    for (size_t i = mr->n_speeds; i-- > 0;) {
        rbs_speed_result *s = &mr->speeds[i];
        s->lyap = s->lyap_se = s->lyap_revs = NAN;
        const int want = lyap_wanted(s);
        if (want)
            idx[nidx++] = i;
        if (nidx == RBS_LYAP_CHUNK || (nidx && i == 0)) {
            size_t ci[RBS_LYAP_CHUNK];
            const size_t cn = nidx;
            memcpy(ci, idx, sizeof ci);
            nidx = 0;
#pragma omp task default(none) firstprivate(ci, cn, m, method, fast, o, mr, mode) shared(nfev, tcpu)
            {
                const double c0 = cpu_now();
                unsigned long nf = 0;
                rbs_rotor *rot = NULL;
                rbs_periodic *p = NULL;
                rbs_error e;
                rbs_error_clear(&e);
                if (rbs_rotor_new(&rot, m, method, &e) == RBS_OK && rbs_periodic_new_rotor(&p, rot, fast, &e) == RBS_OK)
                    for (size_t q = 0; q < cn; q++)
                        lyapunov_speed(p, o, mr, mode, ci[q], &nf);
                rbs_periodic_free(p);
                rbs_rotor_free(rot);
                const double dc = cpu_now() - c0;
#pragma omp atomic update
                nfev += nf;
#pragma omp atomic update
                tcpu += dc;
            }
        }
    }
#pragma omp taskwait
    f->nfev += nfev;
    f->lyap_nfev += nfev;
    *cpu = tcpu;
}

/* The grid speeds right above the first loss (from index ib, at most 8 kept, 16 looked at): pv, amp = speed
 * and Poincaré spread of those whose spread has settled (*skipped: the still-growing ones); also the sweep
 * line of f when not yet set. */
static void above_loss(const rbs_results *r, const rbs_method_result *mr, double loss, size_t ib,
                       rbs_floquet_event *f, double pv[8], double amp[8], size_t *np, size_t *skippedp)
{
    /* the sweep above the crossing: Poincaré spread growth and the sub-synchronous line. A speed whose
     * spread still grows through the kept window shows how far a slow transient got, not the amplitude of
     * the new motion (near the threshold the growth rate ln|mu| per revolution is tiny): left out of the fit. */
    size_t n = 0, skipped = 0;
    for (size_t i = ib; i < mr->n_speeds && n < 8 && i < ib + 16; i++) {
        const rbs_speed_result *s = &mr->speeds[i];
        if (s->outcome != RBS_OUTCOME_OK || !(s->speed > loss))
            break;
        if (isnan(f->sweep_line_speed) && s->motion != RBS_MOTION_PERIOD1) {
            f->sweep_line_speed = s->speed;
            f->sweep_line_order = sweep_line(s, r->spectrum_order_step);
        }
        if (rbs_analysis_spread_growing(s->poincare, s->n_poincare, RBS_NPC)) {
            skipped++;
            continue;
        }
        pv[n] = s->speed;
        amp[n] = disk_spread(s);
        n++;
    }
    *np = n, *skippedp = skipped;
}

/* Describe the first loss of stability (cr, located between grid indices ia < ib) in f. */
static void describe_loss(rbs_periodic *p, const rbs_periodic_opts *o, const rbs_results *r,
                          const rbs_method_result *mr, const rbs_periodic_crossing *cr, size_t ib,
                          rbs_floquet_event *f)
{
    f->ev.value = cr->param;
    f->type = cr->type;
    f->bracket = cr->bracket;
    f->mu_re = cr->mu_re;
    f->mu_im = cr->mu_im;
    f->mu_abs = cr->mu_abs;
    f->ratio = cr->ratio;
    rbs_error e;
    rbs_error_clear(&e);
    double line = NAN, share = NAN;
    unsigned long nf = 0;
    (void)nf;
    if (rbs_periodic_set_param(p, cr->unstable.param, &e) == RBS_OK &&
        rbs_periodic_line_order(p, o, &cr->unstable, 1 /* Y1 */, &line, &share, &e) == RBS_OK) {
        f->line_order = line;
        f->line_share = share;
    }
    f->loss_index = ib;
    double pv[8], amp[8];
    size_t n, skipped;
    above_loss(r, mr, cr->param, ib, f, pv, amp, &n, &skipped);
    snprintf(f->ev.rule, sizeof f->ev.rule,
             "first speed where the continued period-1 orbit's largest Floquet multiplier leaves the unit circle "
             "(max |mu| = 1 located to %g rad/s between grid speeds; type from the critical multiplier)",
             RBS_FLOQ_LOCATE_TOL);
    snprintf(f->ev.evidence, sizeof f->ev.evidence,
             "max |mu| = %.6f at %.4f rad/s, %.6f at %.4f rad/s; critical mu = %.6f %+.6fi (arg/2pi %.4f); "
             "mode line %.4fx (share %.2f), sweep line %.4fx at %g rad/s",
             cr->stable.max_abs, cr->stable.param, cr->unstable.max_abs, cr->unstable.param, cr->mu_re, cr->mu_im,
             cr->ratio, f->line_order, f->line_share, f->sweep_line_order, f->sweep_line_speed);
}

/* The intercept alpha of the criticality fit a² = alpha + beta (p − pc) (the same points as
 * rbs_periodic_criticality_of: the first three above the noise), for the report's "fit shown". */
static double crit_intercept(double pc, const double *pv, const double *amp, size_t n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t m = 0;
    for (size_t i = 0; i < n && m < 3; i++) {
        if (!(amp[i] > RBS_BIF_SPREAD))
            continue;
        const double x = pv[i] - pc, y = amp[i] * amp[i];
        sx += x, sy += y, sxx += x * x, sxy += x * y;
        m++;
    }
    if (m < 2)
        return NAN;
    const double den = (double)m * sxx - sx * sx;
    const double beta = den != 0.0 ? ((double)m * sxy - sx * sy) / den : NAN;
    return (sy - beta * sx) / (double)m;
}

void rbs_periodic_hysteresis(rbs_results *r, int method)
{
    rbs_method_result *mr = &r->methods[method];
    rbs_floquet_event *f = &mr->floquet;
    if (!f->computed || f->loss_index == SIZE_MAX || !isfinite(f->ev.value))
        return;
    const double loss = f->ev.value;
    double pv[8], amp[8];
    size_t n, skipped;
    above_loss(r, mr, loss, f->loss_index, f, pv, amp, &n, &skipped);
    rbs_error e;
    rbs_error_clear(&e);
    rbs_periodic_criticality c;
    /* issue 22: the coast-down's regain of period-1, from settled speeds only (rbs_analysis_regain). A
     * settled whirl below the loss, where the orbit is stable, is hysteresis (subcritical); period-1
     * regained with no settled whirl below the loss is none. */
    f->return_speed = NAN;
    f->hyst_status = RBS_HYST_UNKNOWN;
    f->regain_lo = f->regain_hi = NAN;
    f->hyst_excluded = 0;
    if (mr->coast && mr->n_coast) {
        f->hyst_status = rbs_analysis_regain(mr->coast, mr->n_coast, loss, &f->regain_lo, &f->regain_hi,
                                             &f->hyst_excluded);
        f->return_speed = f->regain_lo;
    }
    /* criticality: the amplitude fit (√ law against a jump), overruled by a settled hysteresis */
    if (rbs_periodic_criticality_of(loss, pv, amp, n, RBS_BIF_SPREAD, NAN, 2.0 * r->step, &c, &e) == RBS_OK) {
        f->criticality = c.kind;
        f->crit_jump = c.jump;
        f->crit_slope = c.slope;
        f->crit_used = (unsigned)c.used;
        f->crit_alpha = isfinite(c.jump) && c.used ? crit_intercept(loss, pv, amp, n) : NAN;
    }
    /* a jump or a √ law is only told from amplitudes near the onset: when the first settled amplitude
     * above the noise lies more than RBS_FLOQ_CRIT_STEPS grid steps above the crossing, say undetermined */
    size_t first = 0;
    while (first < n && !(amp[first] > RBS_BIF_SPREAD))
        first++;
    const int far = first == n || pv[first] - loss > RBS_FLOQ_CRIT_STEPS * r->step;
    if (far && f->criticality != RBS_CRIT_UNDETERMINED)
        f->criticality = RBS_CRIT_UNDETERMINED;
    if (f->hyst_status == RBS_HYST_BRACKET)
        f->criticality = RBS_CRIT_SUBCRITICAL;
    /* "soft, then folds": the first grid speeds above the loss hold a small torus (disk spread <= 10 ×
     * the period-1 tolerance) and a later one a whirl ten times larger */
    f->fold_lo = f->fold_hi = NAN;
    for (size_t i = f->loss_index; i + 1 < mr->n_speeds && i < f->loss_index + 8; i++) {
        const rbs_speed_result *a = &mr->speeds[i], *b = &mr->speeds[i + 1];
        if (a->outcome != RBS_OUTCOME_OK || b->outcome != RBS_OUTCOME_OK)
            break;
        const double sa = disk_spread(a), sb = disk_spread(b);
        if (!(sa > RBS_BIF_SPREAD && sa <= 10.0 * RBS_BIF_SPREAD) ||
            rbs_analysis_spread_growing(a->poincare, a->n_poincare, RBS_NPC))
            break; /* a settled small torus only (a growing spread is a transient, not a soft onset) */
        if (sb > 10.0 * sa) {
            f->fold_lo = a->speed;
            f->fold_hi = b->speed;
            break;
        }
    }
    /* the deprecated scalar (synchronous_stability_loss.hysteresis_width and methods.<m>.hysteresis_width):
     * the smallest width the bracket allows, 0 for none, NAN when not determined */
    f->hysteresis = NAN;
    f->hysteresis_reason[0] = '\0';
    if (f->hyst_status == RBS_HYST_BRACKET)
        f->hysteresis = loss - f->regain_hi;
    else if (f->hyst_status == RBS_HYST_NONE)
        f->hysteresis = 0.0;
    else if (mr->coast && mr->n_coast)
        snprintf(f->hysteresis_reason, sizeof f->hysteresis_reason,
                 "the coast-down did not regain a settled period-1 down to %g rad/s", mr->coast[mr->n_coast - 1].speed);
    else
        snprintf(f->hysteresis_reason, sizeof f->hysteresis_reason,
                 "no coast-down branch in these results (independent sweep, or --no-coastdown)");
    mr->hysteresis_width = f->hysteresis;
    char extra[260] = "";
    if (n) {
        size_t L = (size_t)snprintf(extra, sizeof extra, "; settled Poincaré spread above:");
        for (size_t k = 0; k < n && k < 3 && L < sizeof extra; k++)
            L += (size_t)snprintf(extra + L, sizeof extra - L, " %.3g C at %g rad/s%s", amp[k], pv[k],
                                  k + 1 < n && k < 2 ? "," : "");
        if (L < sizeof extra)
            L += (size_t)snprintf(extra + L, sizeof extra - L, " (%zu still-growing speed%s left out)", skipped,
                                  skipped == 1 ? "" : "s");
        if (far && L < sizeof extra)
            snprintf(extra + L, sizeof extra - L, "; the first settled amplitude is more than %g grid steps above: "
                     "criticality undetermined", RBS_FLOQ_CRIT_STEPS);
    }
    const size_t L0 = strlen(f->ev.evidence);
    if (L0 + 1 < sizeof f->ev.evidence)
        snprintf(f->ev.evidence + L0, sizeof f->ev.evidence - L0, "%s", extra);
}

static int branch_method(const rbs_model *m, int fast, rbs_results *r, int method, void (*branch_done)(void *ud),
                         void *ud, double lyap_tol, rbs_error *err)
{
    const double c0 = cpu_now();
    rbs_method_result *mr = &r->methods[method];
    rbs_floquet_event *f = &mr->floquet;
    rbs_floquet_event_clear(f);
    f->loss_index = SIZE_MAX;
    for (size_t i = 0; i < mr->n_speeds; i++)
        rbs_results_floquet_clear(&mr->speeds[i]);
    rbs_rotor *rot = NULL;
    rbs_periodic *p = NULL;
    int st = rbs_rotor_new(&rot, m, method, err);
    if (st == RBS_OK)
        st = rbs_periodic_new_rotor(&p, rot, fast, err);
    if (st != RBS_OK) {
        rbs_periodic_free(p);
        rbs_rotor_free(rot);
        return st;
    }
    f->computed = 1;
    rbs_periodic_opts o;
    rbs_periodic_opts_default(&o);
    const int mode = rbs_mode_parse(r->mode);
    rbs_periodic_orbit prev, cur;
    double xpp[NM], wpp = NAN; /* the orbit before prev on the branch (NAN: none), for the secant predictor */
    size_t iprev = 0;
    int have = 0, found_loss = 0, any_p1 = 0, first_unstable = 0;
    double first_speed = NAN, first_abs = NAN;
    for (size_t i = 0; i < mr->n_speeds; i++) {
        rbs_speed_result *s = &mr->speeds[i];
        const int p1 = s->outcome == RBS_OUTCOME_OK && s->motion == RBS_MOTION_PERIOD1;
        any_p1 |= p1;
        if (!have && !p1)
            continue;
        rbs_error e;
        rbs_error_clear(&e);
        int ok = rbs_periodic_set_param(p, s->speed, &e) == RBS_OK;
        /* start: the secant through the two previous orbits of the branch, else the previous orbit */
        double xs[NM];
        const int secant = have && isfinite(wpp);
        for (size_t q = 0; secant && q < rbs_rotor_nstate(rot); q++)
            xs[q] = prev.x0[q] + (prev.x0[q] - xpp[q]) * (s->speed - prev.param) / (prev.param - wpp);
        int solved = ok && rbs_periodic_solve(p, &o, secant ? xs : have ? prev.x0 : sweep_state(mr, mode, i), &cur,
                                              &e) == RBS_OK;
        if (!solved && secant) { /* the predictor overshot (e.g. near a fold): the previous orbit as before */
            f->nfev += ok ? cur.nfev : 0;
            rbs_error_clear(&e);
            solved = ok && rbs_periodic_solve(p, &o, prev.x0, &cur, &e) == RBS_OK;
        }
        f->nfev += ok ? cur.nfev : 0;
        if (!solved && have && p1) { /* the branch was lost: restart from this speed's own state */
            have = 0;
            solved = ok && rbs_periodic_solve(p, &o, sweep_state(mr, mode, i), &cur, &e) == RBS_OK;
            f->nfev += ok ? cur.nfev : 0;
        }
        if (!ok) {
            have = 0;
            wpp = NAN;
            continue;
        }
        store_orbit(s, &cur, solved);
        if (!solved) {
            f->failures++;
            have = 0;
            wpp = NAN;
            continue;
        }
        f->orbits++;
        f->max_iterations = cur.iterations > f->max_iterations ? cur.iterations : f->max_iterations;
        f->max_residual = isnan(f->max_residual) ? cur.residual : fmax(f->max_residual, cur.residual);
        if (isnan(first_speed)) {
            first_speed = s->speed;
            first_abs = cur.max_abs;
            first_unstable = cur.max_abs > 1.0;
        }
        if (have && (prev.max_abs - 1.0) * (cur.max_abs - 1.0) < 0.0 && f->n_crossings < RBS_FLOQ_MAX_CROSSINGS) {
            const int loss = cur.max_abs > 1.0;
            rbs_periodic_crossing cr; /* from the two solved orbits (re-solving them would give the same bits) */
            memset(&cr, 0, sizeof cr);
            cr.stable = loss ? prev : cur;
            cr.unstable = loss ? cur : prev;
            rbs_error_clear(&e);
            if (rbs_pd_locate_between(p, &o, RBS_FLOQ_LOCATE_TOL, &cr, &e) == RBS_OK) {
                f->nfev += cr.nfev;
                f->locate_solves += cr.solves;
                rbs_floquet_crossing *x = &f->crossings[f->n_crossings++];
                x->speed = cr.param;
                x->bracket = cr.bracket;
                x->type = cr.type;
                x->direction = loss ? 1 : -1;
                x->mu_re = cr.mu_re;
                x->mu_im = cr.mu_im;
                x->ratio = cr.ratio;
                if (loss && !found_loss) {
                    found_loss = 1;
                    describe_loss(p, &o, r, mr, &cr, i, f);
                    rbs_periodic_tolcheck tc;
                    const int tst = rbs_periodic_tolerance_check(p, &o, &cr, fmax(cr.bracket, RBS_FLOQ_LOCATE_TOL),
                                                                 o.tolerance * RBS_FLOQ_TOLCHECK_FACTOR,
                                                                 RBS_FLOQ_TOLCHECK_PTOL, &tc, &e);
                    f->nfev += tc.nfev;
                    f->tol_nfev = tc.nfev;
                    f->tol_a = tc.tol_a;
                    f->tol_b = tc.tol_b;
                    f->speed_a = tst == RBS_OK ? tc.speed_a : NAN;
                    f->speed_b = tst == RBS_OK ? tc.speed_b : NAN;
                    f->tol_bracket = tst == RBS_OK ? tc.bracket : NAN;
                }
            } else {
                f->nfev += cr.nfev;
                f->locate_solves += cr.solves;
            }
        }
        (void)iprev;
        iprev = i;
        if (have) {
            memcpy(xpp, prev.x0, sizeof xpp);
            wpp = prev.param;
        } else {
            wpp = NAN;
        }
        prev = cur;
        have = 1;
    }
    if (!found_loss) {
        snprintf(f->ev.rule, sizeof f->ev.rule,
                 "first speed where the continued period-1 orbit's largest Floquet multiplier leaves the unit circle "
                 "(max |mu| = 1 located to %g rad/s between grid speeds)", RBS_FLOQ_LOCATE_TOL);
        if (!any_p1)
            snprintf(f->ev.reason, sizeof f->ev.reason, "no period-1 speed in the sweep: no orbit to continue");
        else if (f->orbits == 0)
            snprintf(f->ev.reason, sizeof f->ev.reason, "Newton found no period-1 orbit at any speed (%u failed)",
                     f->failures);
        else if (first_unstable && f->n_crossings == 0)
            snprintf(f->ev.reason, sizeof f->ev.reason,
                     "the orbit is already unstable at the first speed with an orbit (max |mu| = %.6f at %g rad/s)",
                     first_abs, first_speed);
        else
            snprintf(f->ev.reason, sizeof f->ev.reason,
                     "max |mu| stays below 1 on the continued branch (%u speeds with an orbit, %u failed solves)",
                     f->orbits, f->failures);
        snprintf(f->hysteresis_reason, sizeof f->hysteresis_reason, "no loss of synchronous stability");
    }
    rbs_analysis_transient(mr);
    if (branch_done) /* the branch, the loss and the motions hysteresis reads are final: see rbs/periodic.h */
        branch_done(ud);
    period_n_pass(p, &o, mr, mode, f);
    rbs_periodic_free(p);
    rbs_rotor_free(rot);
    const double c1 = cpu_now();
    double lcpu = 0.0;
    rbs_periodic_opts ol = o; /* the tangent runs: RBS_LYAP_TOLERANCE unless lyap_tol is given */
    ol.tolerance = lyap_tol > 0.0 ? lyap_tol : RBS_LYAP_TOLERANCE;
    lyapunov_pass(m, method, fast, &ol, mr, mode, f, &lcpu);
    f->cpu_seconds = c1 - c0 + lcpu; /* the thread's own share and the Lyapunov tasks' (any thread) */
    return RBS_OK;
}

/* rbs_periodic_sweep and rbs_periodic_finish: the methods' passes in parallel (pending: only those not yet
 * computed), then the hysteresis of every method. */
static int sweep_methods(const rbs_model *m, int fast, unsigned threads, rbs_results *r, int pending,
                         double lyap_tol, rbs_error *err)
{
    if (!m || !r)
        return rbs_error_set(err, RBS_EINVAL, "rbs_periodic_sweep: bad argument");
    int st[RBS_NMETHODS] = {RBS_OK, RBS_OK};
    rbs_error e[RBS_NMETHODS];
    const int nt = threads ? (int)(threads < RBS_NMETHODS ? threads : RBS_NMETHODS) : RBS_NMETHODS;
#pragma omp parallel for schedule(static, 1) num_threads(nt)
    for (int k = 0; k < RBS_NMETHODS; k++) {
        rbs_error_clear(&e[k]);
        if (r->methods[k].present && r->methods[k].n_speeds && !(pending && r->methods[k].floquet.computed))
            st[k] = branch_method(m, fast, r, k, NULL, NULL, lyap_tol, &e[k]);
    }
    for (int k = 0; k < RBS_NMETHODS; k++)
        if (st[k] != RBS_OK) {
            if (err)
                *err = e[k];
            return st[k];
        }
    for (int k = 0; k < RBS_NMETHODS; k++) /* return_done: made in the sweep's chain already (issue 24) */
        if (r->methods[k].present && r->methods[k].n_speeds && !(pending && r->methods[k].floquet.return_done))
            rbs_periodic_hysteresis(r, k);
    return RBS_OK;
}

int rbs_periodic_sweep(const rbs_model *m, int fast, unsigned threads, rbs_results *r, rbs_error *err)
{
    return sweep_methods(m, fast, threads, r, 0, 0.0, err);
}

int rbs_periodic_sweep_tol(const rbs_model *m, int fast, unsigned threads, double lyap_tol, int pending,
                           rbs_results *r, rbs_error *err)
{
    return sweep_methods(m, fast, threads, r, !!pending, lyap_tol, err);
}

int rbs_periodic_finish(const rbs_model *m, int fast, unsigned threads, rbs_results *r, rbs_error *err)
{
    return sweep_methods(m, fast, threads, r, 1, 0.0, err);
}

int rbs_periodic_method(const rbs_model *m, int fast, rbs_results *r, int method, rbs_error *err)
{
    if (!m || !r || method < 0 || method >= RBS_NMETHODS)
        return rbs_error_set(err, RBS_EINVAL, "rbs_periodic_method: bad argument");
    if (!r->methods[method].present || !r->methods[method].n_speeds)
        return RBS_OK;
    return branch_method(m, fast, r, method, NULL, NULL, 0.0, err);
}

int rbs_periodic_method_hook(const rbs_model *m, int fast, rbs_results *r, int method, void (*branch_done)(void *ud),
                             void *ud, double lyap_tol, rbs_error *err)
{
    if (!m || !r || method < 0 || method >= RBS_NMETHODS)
        return rbs_error_set(err, RBS_EINVAL, "rbs_periodic_method: bad argument");
    if (!r->methods[method].present || !r->methods[method].n_speeds)
        return RBS_OK;
    return branch_method(m, fast, r, method, branch_done, ud, lyap_tol, err);
}
