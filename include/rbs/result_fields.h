/* rbs/result_fields.h — the fields of one speed's result, described once (X-macro table).
 *
 * RBS_SPEED_FIELDS(S, A) lists every fixed-size field of rbs_speed_result in the order of results.json:
 *   S(type, member, json, csv, fmt)            one value
 *   A(type, member, n, json, keys, csvs, fmt)  n values (member[n])
 * where
 *   type   real      double; NaN/inf written as null, null read back as NaN
 *          real_req  double that must be a number in the file (null refused on reading)
 *          real_opt  like real, but a missing key reads as NaN (a field added after files were written:
 *                    older results.json files stay readable)
 *          uint      unsigned; a whole number 0 .. UINT_MAX
 *          count     int; a whole number 0 .. 1000000
 *          motion    int RBS_MOTION_*, written as its name (rbs_motion_name)
 *          outcome   int RBS_OUTCOME_*, written as its name (rbs_outcome_name)
 *   json   key in the speed's JSON object (NULL: not written to results.json, only carried by MPI);
 *          for A rows the key of an object holding `keys` (consecutive A rows with the same json key
 *          share one object), or of an array when keys is (NULL)
 *   keys   (k1, k2, ...) the JSON keys of the n elements, or (NULL) for a JSON array
 *   csv    column of sweep-<method>.csv (NULL: not in the CSV); csvs: (c1, c2, ...) or (NULL)
 *   fmt    printf conversion of the CSV column ("%s" for motion/outcome)
 *
 * This one table declares the members of rbs_speed_result (rbs/result.h), and drives the JSON writer
 * and reader (src/io/results.c, reader errors name the JSON path "methods.vp.speeds[3].<json>"), the
 * MPI packing of a speed's slot (src/cli/mpi_pack.c, every field copied bit for bit) and the CSV
 * columns (rbs_results_write_csv). The variable-length arrays (Poincaré points, spectra) are written
 * after these by hand.
 *
 * How to add a field of a speed: add ONE row to RBS_SPEED_FIELDS, e.g.
 *       S(real, floquet_max, "floquet_max", "floquet_max", "%.10g")      largest |Floquet multiplier|
 *   and compute it where the speed is stored (store_speed in src/core/sweep.c). It is then a member
 *   s->floquet_max, written to results.json after the row before it, read back (missing or mistyped:
 *   an error naming its path), carried by MPI and given a CSV column. Readers of older files then
 *   refuse them (the field is required): keep new fields at the end if that matters. */
#ifndef RBS_RESULT_FIELDS_H
#define RBS_RESULT_FIELDS_H

#include <stddef.h>

#define RBS_SPEED_FIELDS(S, A)                                                                                     \
    S(real_req, speed, "speed", "speed", "%.10g")                  /* [rad/s] */                                   \
    S(motion, motion, "motion", "motion", "%s")                    /* RBS_MOTION_* */                              \
    S(count, period, "period", "period", "%d")                     /* n for period-n, 1 for period-1, else 0 */    \
    S(outcome, outcome, "outcome", "outcome", "%s")                /* RBS_OUTCOME_* (sim.h) */                     \
    S(uint, outcome_rev, "outcome_revolution", NULL, NULL)         /* revolution of contact/divergence */          \
    A(real, amplitude, 4, "amplitude", ("x1", "y1", "x2", "y2"), ("x1", "y1", "x2", "y2"), "%.10g")               \
                                                                   /* half peak-to-peak x1 y1 x2 y2 */             \
    A(real, comp1x, 2, "component_1x", ("y1", "y2"), ("y1_1x", "y2_1x"), "%.10g")                                  \
                                                                   /* 1x component of Y1, Y2 (clearances) */       \
    A(real, comp_half, 2, "component_half", ("y1", "y2"), ("y1_half", "y2_half"), "%.10g")                         \
                                                                   /* largest component in 0.40-0.60x */           \
    A(real, half_order, 2, "component_half", ("order_y1", "order_y2"), ("y1_half_order", "y2_half_order"), "%.4f") \
                                                                   /* its order */                                 \
    S(real, clamped_share, "clamped_share", "clamped_share", "%.6g") /* VP: share of time clamped */               \
    S(uint, transient_used, "transient_used", "transient_used", "%u") /* revolutions of transient run */           \
    S(real, rhs_per_rev, "rhs_per_rev", NULL, NULL)                /* RHS evaluations per revolution */            \
    A(real, start_state, 12, "start_state", (NULL), (NULL), NULL)  /* SI state the speed started from */        \
    /* linearised model at the static equilibrium (NAN when not computed): complex 1x unbalance response */       \
    /* X1 Y1 (disk, over the seal clearance C) X2 Y2 X3 Y3 (journals, over the bearing clearance c): */            \
    /* amplitude |Z| in clearance units and phase lag behind the unbalance force [rad] (rbs/stability.h) */       \
    A(real, lin_amp, 6, "linear_response", ("x1", "y1", "x2", "y2", "x3", "y3"), (NULL), NULL)                   \
    A(real, lin_phase, 6, "linear_response", ("phase_x1", "phase_y1", "phase_x2", "phase_y2", "phase_x3",         \
      "phase_y3"), (NULL), NULL)                                                                                   \
    /* seal: Muszynska K k C c M [N/m, N/m, N s/m, N s/m, kg], whirl-frequency ratio k/(C Omega) */                \
    A(real, lin_seal, 6, "linear_coefficients", ("seal_K", "seal_k", "seal_C", "seal_c", "seal_M",               \
      "seal_whirl_ratio"), (NULL), NULL)                                                                           \
    /* bearings 2 and 3: film stiffness [N/m] and damping [N s/m] matrices, F = -K q - C qdot */                   \
    A(real, lin_brg2_k, 4, "linear_coefficients", ("bearing2_kxx", "bearing2_kxy", "bearing2_kyx",               \
      "bearing2_kyy"), (NULL), NULL)                                                                               \
    A(real, lin_brg2_c, 4, "linear_coefficients", ("bearing2_cxx", "bearing2_cxy", "bearing2_cyx",               \
      "bearing2_cyy"), (NULL), NULL)                                                                               \
    A(real, lin_brg3_k, 4, "linear_coefficients", ("bearing3_kxx", "bearing3_kxy", "bearing3_kyx",               \
      "bearing3_kyy"), (NULL), NULL)                                                                               \
    A(real, lin_brg3_c, 4, "linear_coefficients", ("bearing3_cxx", "bearing3_cxy", "bearing3_cyx",               \
      "bearing3_cyy"), (NULL), NULL)                                                                               \
    RBS_SPEED_FIELDS_FLOQUET(S, A)                                                                                 \
    /* the kept window's make-up (src/core/sim.c): revolutions kept (run-up: revolutions − transient; */          \
    /* coast-down: RBS_SWEEP_COAST_KEPT), how many of them passed the settle test before the kept window */       \
    /* was declared (reused), the settle windows that ended the transient (50, the long 100, 0: not */           \
    /* ended by the settle test), whether they matched the run-up's attractor at the same speed (1: a */          \
    /* coast-down speed), how many the run integrated (transient_used + kept, less when a period-1 */              \
    /* kept window repeats its one integrated orbit), and the shooting solve's augmented evaluations */           \
    S(real_opt, kept_revs, "kept_revolutions", NULL, NULL)                                                         \
    S(real_opt, kept_reused, "kept_reused", NULL, NULL)                                                            \
    S(real_opt, settle_win, "settle_window", NULL, NULL)                                                           \
    S(real_opt, settle_ref, "settle_reference", NULL, NULL)                                                        \
    S(real_opt, revs_run, "revolutions_run", NULL, NULL)                                                           \
    S(real_opt, shoot_nfev, "shooting_evaluations", NULL, NULL)                                                   \
    /* issue 22: the largest Lyapunov exponent of a quasi-periodic or chaotic speed from the variational */      \
    /* equations (rbs_periodic_lyapunov from the sweep's own state there): per revolution, its standard */       \
    /* error, the revolutions averaged (NAN: not computed; the motion is chaotic only when it is positive */      \
    /* beyond RBS_LYAP_SIGMAS errors and above RBS_LYAP_FLOOR) */                                                  \
    S(real_opt, lyap, "lyapunov_exponent", NULL, NULL)                                                             \
    S(real_opt, lyap_se, "lyapunov_error", NULL, NULL)                                                             \
    S(real_opt, lyap_revs, "lyapunov_revolutions", NULL, NULL)

/* Floquet analysis of the continued period-1 branch at this speed (rbs_periodic_sweep, src/core/periodic.c).
 * Not walked by the generic JSON code (json NULL): src/io/results.c writes them as one nested object
 * "floquet" {status, period, max_abs, critical_arg, newton_iterations, residual, evaluations, multipliers_re[12],
 * multipliers_im[12]} and reads it back optionally (older files have none: status 0). Carried by MPI. */
#define RBS_SPEED_FIELDS_FLOQUET(S, A)                                                                             \
    S(uint, floquet_status, NULL, NULL, NULL)      /* RBS_FLOQ_*: 0 not computed, 1 orbit found, 2 Newton failed */\
    S(uint, floquet_period, NULL, NULL, NULL)      /* n of the orbit (P^n); 1: period-1 branch */                  \
    S(uint, floquet_iterations, NULL, NULL, NULL)  /* Newton iterations */                                         \
    S(uint, floquet_nfev, NULL, NULL, NULL)        /* augmented RHS evaluations of this speed's solve */          \
    S(real, floquet_max_abs, NULL, NULL, NULL)     /* max |mu| */                                                  \
    S(real, floquet_crit_arg, NULL, NULL, NULL)    /* |arg mu| of the largest multiplier [rad], in [0, pi] */     \
    S(real, floquet_residual, NULL, NULL, NULL)    /* final scaled residual max|P(x0) - x0| / scale */            \
    A(real, floquet_mu_re, 12, NULL, (NULL), (NULL), NULL) /* multipliers by decreasing modulus: real parts */    \
    A(real, floquet_mu_im, 12, NULL, (NULL), (NULL), NULL) /* imaginary parts */                             \
    /* the period-n orbit (Newton on P^n, n = the sweep's period 2..4) at a speed the sweep classifies period-n: */\
    /* written inside "floquet" as "period_n_orbit" {period, status, newton_iterations, residual, */               \
    /* residual_period1, distinct_from_period1, max_abs, critical_arg, evaluations, multipliers_re[12], multipliers_im[12]} */           \
    S(uint, floquet_pn_status, NULL, NULL, NULL)   /* RBS_FLOQ_* as floquet_status */                              \
    S(uint, floquet_pn_period, NULL, NULL, NULL)   /* n */                                                         \
    S(uint, floquet_pn_iterations, NULL, NULL, NULL) /* Newton iterations on P^n */                                \
    S(uint, floquet_pn_nfev, NULL, NULL, NULL)     /* augmented RHS evaluations (solve + the P check) */          \
    S(real, floquet_pn_residual, NULL, NULL, NULL) /* max|P^n(x0) - x0| / scale */                                 \
    S(real, floquet_pn_p1_residual, NULL, NULL, NULL) /* max|P(x0) - x0| / scale: > 0 unless it is period-1 */   \
                                     /* (JSON distinct_from_period1: above RBS_FLOQ_PN_DISTINCT, rbs/periodic.h) */ \
    S(real, floquet_pn_max_abs, NULL, NULL, NULL)  /* max |mu| of the period-n orbit (multipliers of P^n) */       \
    S(real, floquet_pn_crit_arg, NULL, NULL, NULL) /* |arg mu| of its largest multiplier [rad] */                 \
    A(real, floquet_pn_mu_re, 12, NULL, (NULL), (NULL), NULL) /* multipliers of P^n: real parts */                \
    A(real, floquet_pn_mu_im, 12, NULL, (NULL), (NULL), NULL) /* imaginary parts */

/* RBS_METHOD_FIELDS(S, A): the scalar fields of one method's results (rbs_method_result), written to
 * results.json after its "events" object (csv and fmt unused: a method has no CSV row; not carried by
 * MPI: rank 0 computes them in rbs_sweep_finish). Same row syntax and one-edit rule as above (real rows
 * start as NaN: rbs_results_new and rbs_results_alloc_method walk the table); the value is computed in
 * rbs_sweep_finish (e.g. in rbs_analysis_events, rbs_analysis_coastdown). A row added
 * later uses real_opt, so that files written before it still read (the value is then NaN). */
#define RBS_METHOD_FIELDS(S, A)                                                                                    \
    S(real, linear_critical, "linear_critical_speed", NULL, NULL) /* linearised first critical speed [rad/s] */   \
    S(real_opt, coastdown_return, "coastdown_return_speed", NULL, NULL) /* coast-down: period-1 returns [rad/s] */ \
    S(real_opt, hysteresis_width, "hysteresis_width", NULL, NULL) /* bifurcation − coastdown_return [rad/s] */    \
    S(real_opt, coastdown_lowest, "coastdown_lowest_speed", NULL, NULL) /* lowest coast-down speed run [rad/s] */ \
    /* the journal's dominant Y2 line at the oil-whirl speed (rbs_analysis_annotate; NAN without one) */        \
    S(real_opt, whirl_line_order, "oil_whirl_line_order", NULL, NULL) /* its order [-] */                       \
    S(real_opt, whirl_line_amp, "oil_whirl_line_amplitude", NULL, NULL) /* its amplitude [c] */

/* C type of each field type */
#define RBS_RF_CTYPE_real double
#define RBS_RF_CTYPE_real_req double
#define RBS_RF_CTYPE_real_opt double
#define RBS_RF_CTYPE_uint unsigned
#define RBS_RF_CTYPE_count int
#define RBS_RF_CTYPE_motion int
#define RBS_RF_CTYPE_outcome int

/* member declarations (used inside struct rbs_speed_result) */
#define RBS_RF_DECL_S(type, member, json, csv, fmt) RBS_RF_CTYPE_##type member;
#define RBS_RF_DECL_A(type, member, n, json, keys, csvs, fmt) RBS_RF_CTYPE_##type member[n];

/* Run-time description of one row (the table is rbs_speed_fields(), src/core/result.c). */
enum { RBS_FT_REAL, RBS_FT_REAL_REQ, RBS_FT_REAL_OPT, RBS_FT_UINT, RBS_FT_COUNT, RBS_FT_MOTION, RBS_FT_OUTCOME };

typedef struct rbs_field {
    int type;                 /* RBS_FT_* */
    const char *member;       /* C member name (for messages and tests) */
    size_t offset, n;         /* offsetof in the record; element count (1 for S rows) */
    const char *json;         /* JSON key (NULL: not in results.json) */
    const char *const *keys;  /* S rows: NULL; A rows: n element keys, or {NULL} for a JSON array */
    const char *const *csv;   /* CSV columns (1 for S rows, n for A rows), or {NULL}: not in the CSV */
    const char *fmt;          /* CSV printf conversion */
} rbs_field;

#endif
