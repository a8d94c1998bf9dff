/* rbs/criteria.h — design-review acceptance criteria against the machine's operating range (API 684 /
 * API 610 practice): critical speeds with amplification factors from a 1× response curve, separation
 * margins, the log-decrement stability criterion, margins of the nonlinear events above trip speed, the
 * amplitude-to-clearance ratio, and a pass/fail verdict per method. Numbers only: every function works on
 * plain arrays (speeds in rad/s, sorted ascending), so it does not depend on the results data model.
 * The linearised seal and bearing coefficients at the static equilibrium are here too (rotor.h). */
#ifndef RBS_CRITERIA_H
#define RBS_CRITERIA_H

#include <stddef.h>
#include "rbs/error.h"
/* the physics the linearised coefficients and the verdict of a sweep take, by pointer only (rbs/rotor.h,
 * rbs/bearing_model.h, rbs/model.h): this header pulls in no physics header */
struct rbs_rotor;
struct rbs_bearing_params;
struct rbs_model;

/* The operating speed range [rad/s]. given = 0: the variant has none, so no verdict can be given. */
typedef struct rbs_operating_range {
    int given;
    double rated, min, max, trip;   /* min <= rated <= max <= trip */
} rbs_operating_range;

enum { RBS_SM_API684 = 0, RBS_SM_FIXED = 1 };

/* Acceptance criteria ([criteria] of a variant); defaults from rbs_criteria_default. */
typedef struct rbs_criteria_settings {
    double min_log_decrement;      /* 0.1: smallest log decrement allowed over [min, trip] */
    double af_critically_damped;   /* 2.5: a peak with AF below this needs no separation margin */
    int sm_mode;                   /* RBS_SM_API684 (formula of AF) or RBS_SM_FIXED */
    double sm_fixed;               /* required margin as a fraction (0.15 = 15 %) when RBS_SM_FIXED */
    double max_amplitude_ratio;    /* 0.35: peak-to-peak displacement / diametral clearance */
    double nonlinear_margin;       /* 0: events must lie above trip × (1 + margin) */
    int stability_speeds;          /* RBS_STAB_*: where the log-decrement criterion is judged (issue 22) */
    double min_orbit_decrement;    /* 0.1: smallest decrement per whirl cycle of the synchronous orbit's Floquet
                                      multipliers over [min, trip] (beyond API; issue 22) */
} rbs_criteria_settings;

/* stability_speeds: over [min, trip] (default, stricter), at the maximum continuous speed, at trip */
enum { RBS_STAB_RANGE = 0, RBS_STAB_MCS = 1, RBS_STAB_TRIP = 2 };
const char *rbs_criteria_stab_rule_name(int rule); /* "range", "mcs", "trip"; "unknown" */
int rbs_criteria_stab_rule_parse(const char *s);    /* -1 when unknown */

/* The least-damped oscillatory mode at one speed, from the eigenvectors of the linearised model (issue 22):
 * damped frequency, log decrement, whirl direction (+1 forward: the displacement orbits turn with the
 * shaft, summed over the stations; -1 backward) and the disk's share of the mode's displacement
 * |X1|² + |Y1|² over the sum of the three stations' (in metres). ok = 0: not computed. */
typedef struct rbs_mode_shape {
    int ok;
    double speed, logdec, wd, disk_share;
    int whirl;
    /* issue 23: journal 2's and journal 3's shares of the same sum (disk + journal 2 + journal 3 = 1; NAN: not
       computed, e.g. results written before issue 23) */
    double journal2_share, journal3_share;
} rbs_mode_shape;

void rbs_criteria_default(rbs_criteria_settings *c);

/* ---- (a) critical speeds from a 1× response curve ---- */

/* How a half-power point was found. */
enum {
    RBS_HP_FOUND = 0,    /* the curve crosses 0.707 × peak: interpolated speed */
    RBS_HP_OUTSIDE = 1,  /* the curve ends (sweep edge or a missing value) above 0.707 × peak: the true point
                            lies beyond the speed given, which is the last speed reached (a bound) */
    RBS_HP_MERGED = 2,   /* the curve rises into a neighbouring peak before falling to 0.707 × peak: the speed
                            given is the valley between them (a bound) */
    RBS_HP_NONE = 3      /* the peak is at the end of the curve: no point on that side */
};

#define RBS_CRITERIA_MAX_PEAKS 16
#define RBS_CRITERIA_PROMINENCE 0.05  /* a local maximum counts as a peak when it stands this fraction of its
                                         height above the higher of the two valleys around it */

typedef struct rbs_critical {
    double speed;       /* refined peak speed Nc [rad/s] */
    double amp;         /* refined peak amplitude (units of the input curve) */
    int edge;           /* 0 interior; -1 / +1: the largest value is at the lower / upper end of the curve, so the
                           critical lies at or beyond `speed` (a bound); then af = NAN */
    double n1, n2;      /* half-power speeds [rad/s] (bounds when n1_flag / n2_flag != RBS_HP_FOUND) */
    int n1_flag, n2_flag;
    double af;          /* amplification factor Nc / (N2 − N1); an upper bound when af_bound = 1 */
    int af_bound;
} rbs_critical;

/* Every peak of the curve amp(speed) (n points, ascending speeds; NAN entries split the curve; a largest
 * value next to a gap is not taken for a peak, one at an end of the whole curve is an edge peak) whose
 * refined speed is <= limit (1.25 × trip speed in API practice; INFINITY for all). The peak is refined by the
 * parabola through the three samples around it fitted to 1/amp² (for a resonance 1/|H|² is a quadratic in Ω
 * near the peak, so this is exact for the single-mode Lorentzian; on a 1-DOF unbalance response with
 * ζ = 0.044 sampled every 10 rad/s the worst peak-speed error over grid offsets is 0.29 rad/s, against 0.39
 * for a parabola on log amp and 0.46 on amp); the half-power points are where the curve crosses amp_peak/√2, interpolated
 * the same way (quadratic in 1/amp² through the crossing interval and its neighbour towards the peak).
 * Writes up to max_out peaks (ascending speed) and returns how many were found (may exceed max_out). */
size_t rbs_criteria_peaks(const double *speed, const double *amp, size_t n, double limit, rbs_critical *out,
                          size_t max_out);

/* ---- (b) separation margins (API 684) ---- */

enum { RBS_POS_BELOW = -1, RBS_POS_INSIDE = 0, RBS_POS_ABOVE = 1 };

/* Required separation margin [fraction] of a critical with amplification factor af below (above = 0) or
 * above (above = 1) the operating range: API 684: 0 when af < af_critically_damped; else below
 * min(16, 17 (1 − 1/(AF − 1.5))) %, above min(26, 10 + 17 (1 − 1/(AF − 1.5))) % (never below 0); a fixed
 * margin in RBS_SM_FIXED mode (still 0 when critically damped). af = NAN (unknown): the largest requirement
 * (16 % / 26 %, or the fixed margin). */
double rbs_criteria_sm_required(double af, int above, const rbs_criteria_settings *c);

typedef struct rbs_margin {
    int position;            /* RBS_POS_* of Nc against [min, max] */
    int critically_damped;   /* AF (or its upper bound) < af_critically_damped */
    double required;         /* [fraction] */
    double actual;           /* [fraction]: (N_min − Nc)/Nc below, (Nc − N_max)/N_max above; inside: minus the
                                smaller of (Nc − N_min)/Nc and (N_max − Nc)/N_max */
    int pass;
} rbs_margin;

/* Margin of one critical against the operating range (op->given must be 1). An upper bound of AF is used as
 * AF (conservative: the requirement grows with AF); a peak at the sweep's edge counts with AF unknown. */
void rbs_criteria_margin(const rbs_critical *cr, const rbs_operating_range *op, const rbs_criteria_settings *c,
                         rbs_margin *out);

/* ---- (c) stability: log decrements of the linearised model ---- */

#define RBS_CRITERIA_MAX_MODES 6
#define RBS_CRITERIA_MAX_CROSSINGS 32

typedef struct rbs_crossing {
    double speed;       /* [rad/s] where a mode's log decrement crosses 0 (linear interpolation) */
    double frequency;   /* its damped natural frequency there [rad/s] */
    int direction;      /* +1: becomes unstable with rising speed; −1: becomes stable again */
    int mode;           /* 1-based index of the mode at the lower speed (frequency order of the stored modes) */
    /* the crossing mode's shape at the crossing speed (rbs_criteria_results: the eigenvector of the exact
       linear analysis there, the eigenvalue nearest to i·frequency): whirl +1 forward, −1 backward, 0 not
       computed; disk_share the disk's share of its displacement (NAN: not computed; low: a journal mode) */
    int whirl;
    double disk_share;
} rbs_crossing;

typedef struct rbs_stability_check {
    double min_log_decrement;   /* smallest δ of any mode over [min, trip] (NAN when no data there) */
    double at_speed;            /* where [rad/s] */
    double criterion_speed;     /* first speed where the smallest δ falls below the required one (NAN: never
                                   in the sweep; the first speed when it is already below there) */
    size_t n_crossings;         /* every δ = 0 crossing of every mode over the sweep (may exceed the array) */
    rbs_crossing crossings[RBS_CRITERIA_MAX_CROSSINGS];
    int pass;                   /* by the rule: min_log_decrement (range), ld_mcs or ld_trip >= required */
    /* issue 22 */
    int rule;                   /* RBS_STAB_* applied */
    double ld_mcs, ld_trip;     /* smallest δ at the maximum continuous speed and at trip (interpolated) */
    rbs_mode_shape mode_min, mode_mcs, mode_trip; /* the least-damped mode at at_speed, max, trip (exact linear
                                                     analysis at those speeds, rbs_criteria_results) */
    double q0, q0_wd;           /* Level I style margin: cross-coupled stiffness at the disk [N/m] that brings
                                   the smallest δ at the maximum continuous speed to 0, and the frequency of
                                   that mode there [rad/s] (NAN: not computed) */
    /* issue 23: every oscillatory mode of the exact linear analysis at the maximum continuous speed, sorted by
       ascending damped frequency (as rbs_modes), with its shape (0: not computed, or results before issue 23) */
    size_t n_modes_mcs;
    rbs_mode_shape modes_mcs[RBS_CRITERIA_MAX_MODES];
} rbs_stability_check;

/* Modes per speed: n_modes[i] (<= RBS_CRITERIA_MAX_MODES) oscillatory modes at speed[i] with damped natural
 * frequency wd[i*stride + k] [rad/s] and log decrement logdec[i*stride + k]; a speed with n_modes[i] = 0 is
 * skipped. Modes are followed from speed to speed by the nearest eigenvalue −δωd/(2π) + iωd (not by sort
 * order, so a crossing of two frequencies does not swap them); crossings are listed by ascending speed. The range [min, trip] is evaluated at the grid speeds inside it and
 * at its ends (linear interpolation of the smallest δ). op may have given = 0 (then pass = 1 and only the
 * curve-wide numbers are filled). */
void rbs_criteria_stability(const double *speed, const size_t *n_modes, const double *wd, const double *logdec,
                            size_t stride, size_t n, const rbs_operating_range *op, const rbs_criteria_settings *c,
                            rbs_stability_check *out);

/* ---- (d) nonlinear margins ---- */

typedef struct rbs_nonlinear_check {
    double bifurcation_margin;  /* (N_bif − trip)/trip [fraction] */
    int bifurcation_bound;      /* 1: no bifurcation in the sweep: the margin is a lower bound (stop − trip)/trip */
    double oil_whirl_margin;    /* the same for the oil-whirl onset */
    int oil_whirl_bound;
    double required;            /* nonlinear_margin */
    int pass;                   /* both margins (or their lower bounds) >= required */
} rbs_nonlinear_check;

/* bifurcation, oil_whirl: event speeds [rad/s] or NAN when none in the sweep that ends at sweep_stop. */
void rbs_criteria_nonlinear(double bifurcation, double oil_whirl, double sweep_stop, const rbs_operating_range *op,
                            const rbs_criteria_settings *c, rbs_nonlinear_check *out);

/* ---- (d') the orbit's own margin (issue 22, beyond API) ---- */

/* Decrement per whirl cycle of a Floquet multiplier μ: −ln|μ| / (arg μ / 2π), with |arg μ| in (0, π]; a real
 * negative μ (period doubling side) has arg μ / 2π = ½; a real positive one (|arg| <= 1e-9: no whirl) gives
 * NAN. Its arg μ / 2π in [0, ½] goes to *ratio (may be NULL). */
double rbs_criteria_orbit_decrement(double mu_re, double mu_im, double *ratio);

enum { RBS_RES_NONE = 0, RBS_RES_1_1 = 1, RBS_RES_1_2 = 2 };
#define RBS_RES_TOL 0.05   /* arg μ / 2π within this of 0 (1:1) or of ½ (1:2) is a near-resonance */

typedef struct rbs_orbit_check {
    double min_decrement;       /* smallest decrement per whirl cycle of any multiplier over [min, trip] */
    double at_speed;            /* where [rad/s]: a grid speed inside or an end (interpolated between grid speeds) */
    double mu_re, mu_im, mu_abs, ratio; /* that multiplier, arg/2π */
    double max_abs, max_abs_speed;      /* the largest |μ| over [min, trip] and where */
    int resonance;              /* RBS_RES_* of that multiplier */
    int mode;                   /* 1-based linear mode (by frequency) nearest the multiplier's whirl
                                   frequency ratio·Ω or (1 − ratio)·Ω at that speed; 0: unknown */
    double mode_wd;             /* its damped frequency there [rad/s] */
    size_t n_speeds, n_missing; /* grid speeds in the range with / without an orbit */
    int pass;                   /* min_decrement >= required and no speed missing */
} rbs_orbit_check;

/* ---- (e) amplitude against clearance ---- */

typedef struct rbs_amplitude_check {
    double seal_ratio, bearing_ratio;   /* largest peak-to-peak / diametral clearance over [min, trip] */
    double seal_at, bearing_at;         /* where [rad/s] */
    double seal_um, bearing_um;         /* the same peak-to-peak displacements [µm] */
    size_t n_missing;                   /* speeds inside the range without a value (NAN) */
    int pass;
} rbs_amplitude_check;

/* seal_half[i], bearing_half[i]: half peak-to-peak displacement in clearance units at speed[i] (doc/method.md §2: disk
 * over the seal's radial clearance C, journal over the bearing's c; pass the larger of X and Y, and of the
 * two journals). Peak-to-peak over the diametral clearance is (2·a·C)/(2·C) = a: the half peak-to-peak in
 * clearance units is already the ratio. seal_c, bearing_c [m] give the µm values 2·a·C·1e6. Evaluated at the
 * grid speeds inside [min, trip] and at its ends (linear interpolation). */
void rbs_criteria_amplitude(const double *speed, const double *seal_half, const double *bearing_half, size_t n,
                            double seal_c, double bearing_c, const rbs_operating_range *op,
                            const rbs_criteria_settings *c, rbs_amplitude_check *out);

/* ---- (f) verdict ---- */

enum {
    RBS_CRIT_SEPARATION = 0,   /* every critical below 1.25 × trip has its separation margin */
    RBS_CRIT_STABILITY = 1,    /* log decrement over [min, trip] */
    RBS_CRIT_NONLINEAR = 2,    /* loss of synchronous stability and oil whirl above trip × (1 + margin) */
    RBS_CRIT_SEAL_AMPLITUDE = 3,
    RBS_CRIT_BEARING_AMPLITUDE = 4,
    RBS_CRIT_ORBIT = 5,        /* decrement of the synchronous orbit's Floquet multipliers over [min, trip]
                                  (issue 22; not evaluated — and not failed — when the results have no Floquet
                                  analysis, e.g. an independent sweep) */
    RBS_NCRIT = 6
};

const char *rbs_criteria_name(int criterion);   /* "separation_margin", "stability", "nonlinear", ... */

/* Everything one method provides; NULL arrays mean "not available" (the criterion is then not evaluated and
 * the verdict cannot pass). All arrays over ascending speeds. */
typedef struct rbs_criteria_input {
    rbs_operating_range op;
    rbs_criteria_settings set;
    double sweep_start, sweep_stop;
    /* linear model at the static equilibrium */
    size_t n_lin;
    const double *lin_speed, *lin_amp;          /* 1× unbalance response (e.g. |Y1|/C) */
    const size_t *lin_n_modes;
    const double *lin_wd, *lin_logdec;          /* stride RBS_CRITERIA_MAX_MODES */
    /* nonlinear sweep */
    size_t n_nl;
    const double *nl_speed, *nl_amp1x;          /* 1× component (NAN at speeds that are not period-1) */
    const double *nl_seal_half, *nl_bearing_half;
    double seal_clearance, bearing_clearance;   /* [m] */
    double bifurcation, oil_whirl;              /* event speeds or NAN */
    /* the synchronous orbit's Floquet multipliers per nonlinear speed (issue 22): orbit_mu_re/im[i*12 + k],
     * NAN where there is no orbit; NULL: no Floquet analysis (the orbit criterion is then not evaluated and
     * does not fail) */
    const double *orbit_mu_re, *orbit_mu_im;
} rbs_criteria_input;

enum { RBS_SOURCE_LINEAR = 0, RBS_SOURCE_NONLINEAR = 1 };

typedef struct rbs_criteria_result {
    int given;                      /* 0: no operating range: nothing judged, verdict "none" */
    size_t n_criticals;
    rbs_critical criticals[2 * RBS_CRITERIA_MAX_PEAKS];
    int source[2 * RBS_CRITERIA_MAX_PEAKS];       /* RBS_SOURCE_* */
    rbs_margin margins[2 * RBS_CRITERIA_MAX_PEAKS];
    rbs_stability_check stability;
    rbs_nonlinear_check nonlinear;
    rbs_amplitude_check amplitude;
    rbs_orbit_check orbit;          /* issue 22 */
    int evaluated[RBS_NCRIT];       /* 1 when the data for the criterion was there */
    int failed[RBS_NCRIT];          /* 1 when evaluated and failed, or not evaluated */
    size_t n_failed;
    int pass;                       /* every criterion evaluated and passed */
} rbs_criteria_result;

/* Judge one method. Returns RBS_EINVAL for an inconsistent input (operating range out of order, arrays
 * missing their lengths). With op.given = 0 only the criticals and the stability curve are filled. */
int rbs_criteria_evaluate(const rbs_criteria_input *in, rbs_criteria_result *out, rbs_error *err);

/* 0: the two verdicts agree (same pass/fail and the same failed criteria); 1: pass/fail differs;
 * 2: both fail, on different criteria. */
int rbs_criteria_compare(const rbs_criteria_result *a, const rbs_criteria_result *b);

/* The headroom of criterion crit (RBS_CRIT_*) of verdict cr over its requirement in s, relative: speed margins
 * as fractions of speed (separation SM − SM_req of the tightest critical; nonlinear: the binding margin above
 * trip − required), δ/δ_req − 1 (stability; δ itself when δ_req = 0), 1 − ratio/limit (amplitudes; −ratio when
 * the limit is 0), d/d_req − 1 (orbit decrement). NAN when the criterion has no data; INFINITY for the
 * separation margin when there is no critical speed. *which (may be NULL) receives, for the separation margin,
 * the index of the tightest critical (cr->criticals, cr->margins; the first of equal ones) and for the
 * nonlinear margin 1 when the oil-whirl onset binds (0: the loss of synchronous stability); 0 otherwise. */
double rbs_criteria_headroom(const rbs_criteria_settings *s, const rbs_criteria_result *cr, int crit, size_t *which);

/* The tightest criterion of a verdict: the smallest finite headroom (rbs_criteria_headroom; the first of
 * equal ones), -1 when none has data; *head (may be NULL) receives its headroom (NAN then). */
int rbs_criteria_tightest(const rbs_criteria_settings *s, const rbs_criteria_result *cr, double *head);

/* ---- linearised coefficients at the static equilibrium ---- */

typedef struct rbs_linear_coeffs {
    double speed;          /* [rad/s] */
    double seal_ecc;       /* disk eccentricity ε at the equilibrium */
    /* Muszynska's linear seal coefficients at ε: direct stiffness K − Mf τ² Ω², cross-coupled stiffness
       D τ Ω, direct damping D, cross-coupled damping 2 Mf τ Ω, added mass Mf; whirl-frequency ratio
       k/(C Ω) (= τ for this model) */
    double seal_K, seal_k, seal_C, seal_c, seal_M, seal_wfr;
    /* the seal force's full 2×2 stiffness and damping matrices at the equilibrium by central differences
       (include the slope of K, D, τ with ε): row-major xx, xy, yx, yy; F = −K q − C q̇ */
    double seal_Kxy[4], seal_Cxy[4];
    /* bearings (journal 2, journal 3): the same matrices of Capone's film force at the journal's
       equilibrium position (zero velocity), central differences; eccentricity and static load */
    double brg_K[2][4], brg_C[2][4], brg_ecc[2], brg_load[2];
} rbs_linear_coeffs;

/* Coefficients at the rotor's current speed (rbs_rotor_set_speed) and its static equilibrium. */
int rbs_criteria_linear_coeffs(const struct rbs_rotor *r, rbs_linear_coeffs *out, rbs_error *err);

/* Capone-film stiffness and damping matrices [N/m, N s/m] (row-major xx xy yx yy, F = −K q − C q̇) at the
 * journal position X, Y [m] with zero velocity, by central differences of rbs_bearing_force. */
int rbs_criteria_bearing_coeffs(const struct rbs_bearing_params *b, double omega, double X, double Y, double K[4],
                                double C[4]);

/* ---- the verdict of a finished sweep (the results data model, rbs/result.h) ---- */

struct rbs_results;

/* Judge every method of a finished sweep (events already found, rbs_analysis_events) against
 * r->operating and r->criteria and store methods[k].criteria; m gives the clearances. Without an operating
 * range, or with one outside the swept speeds (a narrower command-line sweep), no verdict is given:
 * criteria.given = 0 for every method and r->verdict_reason says why. Curves fed to the criteria: linear
 * 1x response |Y1|/C (speeds[i].lin_amp[1]) and the modes (modes[i]); nonlinear 1x component of Y1
 * (comp1x[0], NAN where the motion is not period-1), half peak-to-peak of the disk max(x1, y1) and of the
 * journal max(x2, y2) (NAN where the run ended in contact or divergence); the bifurcation and oil-whirl
 * events. Returns RBS_ENOMEM or RBS_EINVAL (inconsistent operating range). */
int rbs_criteria_results(const struct rbs_model *m, struct rbs_results *r, rbs_error *err);

#endif
