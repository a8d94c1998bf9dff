/* rbs/periodic.h — periodic orbits of a T-periodically forced ODE by shooting: the stroboscopic map
 * P(x0) = x(nT; x0) and its monodromy M = ∂Pⁿ/∂x0 from the variational equations Φ' = J Φ integrated with
 * the state; Newton on Pⁿ(x0) − x0 = 0; Floquet multipliers (eigenvalues of M); the parameter where the
 * orbit loses stability (max |μ| = 1) and the type of that bifurcation; super- vs subcritical from sweep
 * amplitudes. Generic (callbacks for f, ∂f/∂y and the parameter); the rotor is one client. */
#ifndef RBS_PERIODIC_H
#define RBS_PERIODIC_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/integrator.h"
#include "rbs/result.h"
#include "rbs/rotor.h"

#define RBS_PERIODIC_NMAX 12  /* largest state dimension */
#define RBS_PERIODIC_MAXN 4   /* largest n of a period-n orbit */

/* ∂f/∂y at (t, y), n×n row-major into J. Return 0, or non-zero when y is outside the domain. */
typedef int (*rbs_periodic_jac)(double t, const double *y, double *J, void *ctx);
/* J·w at (t, y) into Jw (n), optional (rbs_periodic_problem.jvp): the Lyapunov tangent uses it instead of J. */
typedef int (*rbs_periodic_jvp)(double t, const double *y, const double *w, double *Jw, void *ctx);
/* Move the problem to parameter p: fill *period (the forcing period T [s]) and scale[0..n) (positive
 * magnitudes that make the state dimensionless: residuals, tolerances and Newton work on x/scale). */
typedef int (*rbs_periodic_setp)(void *ctx, double p, double *period, double *scale, rbs_error *err);

typedef struct rbs_periodic_problem {
    size_t n;                   /* state dimension, 1 .. RBS_PERIODIC_NMAX */
    rbs_ode_rhs rhs;            /* f(t, y); T-periodic in t */
    rbs_periodic_jac jac;       /* ∂f/∂y */
    rbs_periodic_setp set_param;
    rbs_periodic_jvp jvp;       /* J·w, or NULL (then J·w from jac) */
    void *ctx;                  /* passed to all three; must outlive the rbs_periodic object */
} rbs_periodic_problem;

typedef struct rbs_periodic_opts {
    double tolerance;       /* integrator relative tolerance (default 1e-8); atol = tolerance × scale */
    double newton_tol;      /* converged when max_i |Pⁿ(x0) − x0|_i / scale_i <= newton_tol (default 1e-10) */
    unsigned max_iter;      /* Newton iterations (default 40) */
    unsigned period_n;      /* n of Pⁿ, 1 .. RBS_PERIODIC_MAXN (default 1) */
} rbs_periodic_opts;

void rbs_periodic_opts_default(rbs_periodic_opts *o);

typedef struct rbs_periodic_orbit {
    double param;                 /* parameter (the rotor: speed Ω [rad/s]) */
    double period;                /* forcing period T [s]; the orbit's period is period_n × T */
    unsigned period_n;
    double x0[RBS_PERIODIC_NMAX]; /* the orbit's point on the section t = 0 (units of the state) */
    double M[RBS_PERIODIC_NMAX * RBS_PERIODIC_NMAX]; /* monodromy ∂Pⁿ/∂x0 at x0, row-major */
    double mu_re[RBS_PERIODIC_NMAX], mu_im[RBS_PERIODIC_NMAX]; /* multipliers, by decreasing modulus */
    double max_abs;               /* max |μ| */
    double crit_arg;              /* |arg μ| of the largest multiplier, in [0, π] */
    unsigned iterations;          /* Newton iterations taken (0: the start was already converged) */
    double residual;              /* final scaled residual (see newton_tol) */
    unsigned long nfev;           /* evaluations of the augmented RHS (each one f, one ∂f/∂y and n³
                                     multiply-adds) spent in this solve, line-search trials included */
} rbs_periodic_orbit;

typedef struct rbs_periodic rbs_periodic;

/* Workspace for one problem (integrator of dimension n + n², Newton and eigen buffers), allocated once;
 * map, solve and locate never allocate. The problem struct is copied. */
int rbs_periodic_new(rbs_periodic **out, const rbs_periodic_problem *prob, rbs_error *err);
/* The rotor as a client: parameter = speed Ω [rad/s] (rbs_rotor_set_speed with `fast`), T = 2π/Ω, scales
 * rbs_rotor_scales, J = rbs_rotor_jacobian_analytic. The rotor is modified (speed) by set_param. */
int rbs_periodic_new_rotor(rbs_periodic **out, rbs_rotor *rot, int fast, rbs_error *err);
void rbs_periodic_free(rbs_periodic *p);

/* Set the parameter (calls the problem's set_param; nothing to do when it equals the current one, so a
 * client's ctx — e.g. the rotor's speed — must not be changed behind the shooter's back). */
int rbs_periodic_set_param(rbs_periodic *p, double param, rbs_error *err);
double rbs_periodic_param(const rbs_periodic *p);
double rbs_periodic_period(const rbs_periodic *p);
const double *rbs_periodic_scale(const rbs_periodic *p);

/* One shot at the current parameter: xT = Pⁿ(x0) (n = o->period_n) and, when M is not NULL, the monodromy
 * (n×n row-major). With trJ not NULL, ∫ tr J dt over the shot (Liouville: det M = exp of it). Returns RBS_OK,
 * RBS_INTEG_DOMAIN (the trajectory left the domain) or another integrator status. *nfev (may be NULL) is
 * increased by the augmented RHS evaluations. */
int rbs_periodic_map(rbs_periodic *p, const rbs_periodic_opts *o, const double *x0, double *xT, double *M,
                     double *trJ, unsigned long *nfev, rbs_error *err);

/* Newton (with backtracking) on Pⁿ(x0) − x0 = 0 from x_start at the current parameter; fills orb with the
 * orbit, its monodromy and multipliers. Returns RBS_ENUMERIC when it does not converge (orb holds the last
 * iterate and its residual). */
int rbs_periodic_solve(rbs_periodic *p, const rbs_periodic_opts *o, const double *x_start,
                       rbs_periodic_orbit *orb, rbs_error *err);

/* Multipliers of a monodromy matrix (dgeev), sorted by decreasing modulus; *max_abs, *crit_arg as in the
 * orbit. n <= RBS_PERIODIC_NMAX. */
int rbs_periodic_multipliers(const double *M, size_t n, double *re, double *im, double *max_abs,
                             double *crit_arg, rbs_error *err);

/* bifurcation types RBS_BIF_*: rbs/vocab.h */
const char *rbs_bif_name(int type); /* "neimark-sacker", "period-doubling", "fold", "none" */

/* Type of the crossing from the critical (largest) multiplier: complex (|arg μ| in (arg_tol, π − arg_tol))
 * → Neimark–Sacker, real negative → period doubling, real positive → fold. */
int rbs_periodic_classify(double mu_re, double mu_im, double arg_tol);

typedef struct rbs_periodic_crossing {
    double param;              /* located parameter: midpoint of the final bracket */
    double bracket;            /* width of the final bracket (<= the requested tolerance) */
    int type;                  /* RBS_BIF_* from the multiplier on the unstable side of the final bracket */
    double mu_re, mu_im;       /* that critical multiplier (imaginary part >= 0) */
    double mu_abs, ratio;      /* its modulus and arg μ / 2π in [0, 0.5] (see the note below) */
    rbs_periodic_orbit stable, unstable; /* orbits at the final bracket's ends */
    unsigned solves;           /* Newton solves inside locate */
    unsigned long nfev;        /* augmented RHS evaluations inside locate */
} rbs_periodic_crossing;

/* Solve max |μ|(p) = 1 between pa (orbit xa, max |μ| < 1) and pb (orbit xb, max |μ| > 1) — both points of
 * the same continued branch — by the Illinois variant of regula falsi, safeguarded by bisection, until the
 * bracket is <= ptol wide. Every Newton solve starts from the orbit at the nearer end of the current bracket.
 * Fails with RBS_EINVAL when the ends do not bracket, RBS_ENUMERIC when a solve fails.
 *
 * Frequency ratio: a multiplier μ = e^{(σ + iω_s)nT} only gives ω_s modulo the forcing frequency; the motion
 * near the orbit is Re[e^{(σ+iω_s)t} p(t)] with p periodic, so a spectrum shows lines at |ratio + k|/n orders
 * of the running speed (k integer). Which one dominates depends on the Floquet vector p(t):
 * rbs_periodic_line_order computes it. When J varies little over a revolution it is the order of the
 * underlying mode ω_d/Ω: ratio itself when ω_d/Ω < 1/2, 1 − ratio when 1/2 < ω_d/Ω < 1. On pump-default
 * (both methods) the line is the ratio itself (0.425× traditional, 0.408× VP at the crossing), and a
 * time-domain spectrum 30 rad/s above shows it there (tests/test_periodic.c). */
int rbs_periodic_locate(rbs_periodic *p, const rbs_periodic_opts *o, double pa, const double *xa, double pb,
                        const double *xb, double ptol, rbs_periodic_crossing *out, rbs_error *err);

/* Tolerance convergence of a located crossing (numbers for the methods page): max |mu| = 1 re-located from
 * cr's final bracket widened by `widen` [parameter units] on either side (Newton started from cr's stable
 * and unstable orbits), to the bracket width ptol, once at the tolerance o->tolerance (tol_a) and once at
 * tol_b (e.g. tol_a / 100); speed_a, speed_b the two midpoints, bracket the wider of the two final
 * brackets (so |speed_a − speed_b| is the tolerance effect up to `bracket`), nfev the augmented RHS
 * evaluations spent. Fails like rbs_periodic_locate (e.g. RBS_EINVAL when the widened ends do not
 * bracket at tol_b). */
typedef struct rbs_periodic_tolcheck {
    double tol_a, speed_a, tol_b, speed_b, bracket;
    unsigned long nfev;
} rbs_periodic_tolcheck;
int rbs_periodic_tolerance_check(rbs_periodic *p, const rbs_periodic_opts *o, const rbs_periodic_crossing *cr,
                                 double widen, double tol_b, double ptol, rbs_periodic_tolcheck *out,
                                 rbs_error *err);

/* criticality RBS_CRIT_UNDETERMINED, _SUPERCRITICAL, _SUBCRITICAL: rbs/vocab.h */
const char *rbs_crit_name(int kind); /* "supercritical", "subcritical", "undetermined" */

typedef struct rbs_periodic_criticality {
    int kind;                  /* RBS_CRIT_* */
    double jump;               /* extrapolated a² at pc over a² at the first point above (0: grows from 0) */
    double slope;              /* d(a²)/dp of the fit (> 0 for a growing branch) */
    double hysteresis;         /* pc − p_return (0 when no return speed was given or it is >= pc) */
    size_t used;               /* points used in the fit */
} rbs_periodic_criticality;

/* Super- or subcritical from numbers: amplitudes amp[i] >= 0 of the new (sub-synchronous) motion at
 * parameters p[i] > pc just above the crossing pc (ascending, n >= 0; amplitudes below noise_amp count as
 * zero). A supercritical branch grows from zero like √(p − pc), so a² is linear in p − pc through 0: fit
 * a² = α + β (p − pc) on the first min(n, 3) points with a > noise_amp; jump = max(α, 0) / a_first² (the share of
 * the first a² that growth from zero does not explain: ≈ 0 for a √ law, ≈ 1 for a jump; curvature of the
 * branch over the fitted points adds a little, e.g. 0.12 for r² = (b + √(b² + 4δ))/2 at δ/b² ≈ 0.04 .. 0.16).
 * Subcritical when jump > 0.5 (the amplitude does not extrapolate to 0: a jump) or when a coast-down return
 * p_return (NAN if unknown) lies below pc by more than hyst_tol (hysteresis; a coast-down on a grid knows
 * its return only to a grid step, so hyst_tol must be at least that step); supercritical when jump <= 0.5
 * and β > 0 with two or more points and no hysteresis; otherwise undetermined. */
int rbs_periodic_criticality_of(double pc, const double *p, const double *amp, size_t n, double noise_amp,
                                double p_return, double hyst_tol, rbs_periodic_criticality *out,
                                rbs_error *err);

/* The order (multiple of the running speed 2π/T) of the spectral line that the motion near the orbit
 * shows for its critical multiplier μ (the largest; for a complex pair the member with arg μ > 0), from
 * the Floquet vector: δx(t) = Φ(t) v = e^{λt} p(t), λ = (ln|μ| + i arg μ)/(nT), p nT-periodic, so the
 * component `comp` of the motion has lines at |arg μ/2π + k| / n orders with weights |p̂_k|; *order is the
 * line of the largest weight, *share its weight over the sum of all (k in −32n .. 32n). One more shot over
 * nT (64n dense samples of row comp of Φ). n = orb->period_n. */
int rbs_periodic_line_order(rbs_periodic *p, const rbs_periodic_opts *o, const rbs_periodic_orbit *orb,
                            size_t comp, double *order, double *share, rbs_error *err);

/* Largest Lyapunov exponent of the forced system from x0 at the current parameter (issue 22), from the
 * variational equations: the state and one tangent vector u in scaled coordinates (u' = S⁻¹ J S u, start
 * (1, 1, …)/√n; the Floquet shots carry the whole Φ, 12 times the work) are integrated together with the
 * same integrator, the time running on (the forcing phase is t mod T); each forcing period T u is
 * renormalised and the log of its growth summed. The first `align` periods only turn v into the most
 * expanding direction; the next `revs` (a multiple of `blocks`, >= 2 blocks) are averaged. *lambda is the
 * mean log growth per period [1/rev] (divide by T for 1/s), *se its standard error from the spread of the
 * `blocks` block means (sd / √blocks). For a periodic orbit it tends to ln max|μ| (negative when stable); 0 on
 * a torus; > 0 on a strange attractor. Returns the map's status (e.g. RBS_INTEG_DOMAIN on contact). */
int rbs_periodic_lyapunov(rbs_periodic *p, const rbs_periodic_opts *o, const double *x0, unsigned align,
                          unsigned revs, unsigned blocks, double *lambda, double *se, unsigned long *nfev,
                          rbs_error *err);

#define RBS_LYAP_ALIGN 20     /* periods to align the tangent vector before averaging */
#define RBS_LYAP_REVS 100     /* periods averaged for a sweep speed */
#define RBS_LYAP_BLOCKS 10    /* blocks for the standard error */
#define RBS_LYAP_CONFIRM 4u   /* a chaotic candidate is averaged again over 4 × RBS_LYAP_REVS periods, which decide */
#define RBS_LYAP_SIGMAS 3.0   /* chaotic when lambda > 3 standard errors ... */
#define RBS_LYAP_FLOOR 0.005  /* ... and above 0.005 per revolution (an e-folding in 200 revolutions: below it,
                               * 100 revolutions cannot tell a strange attractor from a torus) */
/* The tangent runs' integrator tolerance when none is given (issue 24; the shots keep 1e-8). The estimate's
 * error is statistical (the block standard error), and loosening the tangent runs from 1e-8 to 1e-6 moved
 * the exponents of the seven shipped sweeps by at most 2.9e-4 per revolution, at most 0.7 % of their
 * standard errors, and changed no motion (doc/method.md §9). */
#define RBS_LYAP_TOLERANCE 1e-6

/* ------------------------------------------------------------------------------------------------ */
/* Floquet analysis of a sweep (called from rbs_sweep_finish, before the events)                    */

#define RBS_FLOQ_LOCATE_TOL 0.01   /* [rad/s] width of the final bracket of a located crossing */
#define RBS_FLOQ_CRIT_STEPS 5.0   /* criticality only from settled amplitudes starting within 5 grid steps */
#define RBS_FLOQ_TOLCHECK_FACTOR 0.01 /* tolerance check of the located loss: at tol × 0.01 ... */
#define RBS_FLOQ_TOLCHECK_PTOL 1e-6   /* ... both re-located to this bracket [rad/s] */

/* For each method present in r (OpenMP over the methods, at most `threads` threads, 0 = default; results
 * do not depend on the thread count): the period-1 orbit at every speed of the continued branch, in
 * ascending speed — the first from the sweep's own state at the first period-1 speed (its final state,
 * i.e. the next chained speed's start state, else its start state), each next one from the previous
 * speed's orbit, so the branch is followed past the loss of stability (unstable orbits too); where Newton
 * fails the branch restarts at the next period-1 speed. Per speed: the speed's floquet_* fields. Every
 * sign change of max |mu| - 1 between consecutive speeds of one branch is located to RBS_FLOQ_LOCATE_TOL
 * and classified; the first loss becomes mr->floquet (type, critical multiplier, torus ratio, the spectral
 * line of the critical mode vs the sweep's sub-synchronous line above, super/subcritical from the
 * Poincaré spread of the grid speeds above it — rbs_periodic_criticality_of on the speeds whose spread
 * has settled (rbs_analysis_spread_growing 0), undetermined when the first settled amplitude above the
 * noise is more than RBS_FLOQ_CRIT_STEPS grid steps above the crossing —, hysteresis NAN without a
 * coast-down branch), and its tolerance check (rbs_periodic_tolerance_check with tol_b = tolerance ×
 * RBS_FLOQ_TOLCHECK_FACTOR, ptol RBS_FLOQ_TOLCHECK_PTOL, into mr->floquet.tol_*). Then
 * rbs_analysis_transient reclassifies speeds near the threshold, and every speed still classified period-n
 * with 2 <= n <= RBS_PERIODIC_MAXN gets its period-n orbit: Newton on Pⁿ from the sweep's own state at
 * that speed (as above), into the speed's floquet_pn_* fields, with max|P(x0) − x0| / scale at the orbit
 * (floquet_pn_p1_residual: a genuine period-n orbit is not a fixed point of P; above RBS_FLOQ_PN_DISTINCT
 * it is distinct, below it Newton on Pⁿ converged to the period-1 orbit, i.e. the sweep's period-n was a
 * slow transient or a sampling of the period-1 motion). Uses its own rotor per method (model m,
 * VP tables when fast). Returns RBS_OK unless set-up fails (a failed solve is a result, not an error). */
int rbs_periodic_sweep(const rbs_model *m, int fast, unsigned threads, rbs_results *r, rbs_error *err);

/* The two parts of rbs_periodic_sweep for one method: rbs_periodic_method is everything that reads only the
 * run-up (continuation, location, tolerance check, transient class, period-n orbits; it may run while the
 * method's coast-down is still being computed, it does not touch mr->coast), rbs_periodic_hysteresis the
 * criticality and hysteresis of the located loss, which read the coast-down (no-op without a loss or
 * before rbs_periodic_method). rbs_periodic_sweep = both, for every present method. */
int rbs_periodic_method(const rbs_model *m, int fast, rbs_results *r, int method, rbs_error *err);
/* rbs_periodic_method with a hook: branch_done(ud) is called once the branch, its located loss and the
 * transient class are stored (before the period-n orbits and the Lyapunov pass, which write only the
 * speeds' floquet_pn_* and lyap_* fields, the motion of quasi-periodic and chaotic speeds and floquet.nfev),
 * so what reads only those stored parts and the coast-down (rbs_periodic_hysteresis, the located return)
 * may run beside the rest of the pass (issue 24). Not called when the pass fails before its branch. */
int rbs_periodic_method_hook(const rbs_model *m, int fast, rbs_results *r, int method, void (*branch_done)(void *ud),
                             void *ud, double lyap_tol, rbs_error *err);
/* rbs_periodic_sweep / rbs_periodic_finish with the Lyapunov tangent runs at tolerance lyap_tol (0:
 * RBS_LYAP_TOLERANCE, as those two; rbs_sweep_opts.lyap_tolerance) */
int rbs_periodic_sweep_tol(const rbs_model *m, int fast, unsigned threads, double lyap_tol, int pending,
                           rbs_results *r, rbs_error *err);
void rbs_periodic_hysteresis(rbs_results *r, int method);
/* rbs_periodic_sweep for the methods whose pass has not run yet (floquet.computed 0; the others were done
 * by rbs_periodic_method beside their coast-down), then the hysteresis of every method. */
int rbs_periodic_finish(const rbs_model *m, int fast, unsigned threads, rbs_results *r, rbs_error *err);

#endif
