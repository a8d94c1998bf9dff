/* results_tables.c — the tables shared by the writer and the reader of results.json (doc/method.md §8):
 * the field accessors of the rbs/result_fields.h rows and the obj_field tables of the nested objects.
 *
 * Method
 *   The fixed fields of a speed and a method are not named here: the writer, the reader and the CSV
 *   walk the rows of RBS_SPEED_FIELDS and RBS_METHOD_FIELDS (rbs/result_fields.h, as data from
 *   rbs_speed_fields() and rbs_method_fields()); the value checks pick rows by member name
 *   (METHOD_SPEED_MEMBERS, SPEED_MAGNITUDE_MEMBERS in results_read.c). The nested objects with fixed keys
 *   (variant and sweep headers, a speed's "floquet" and a method's "synchronous_stability_loss" with its
 *   crossings, the sidecar record here; the criteria checks and the operating range in results_criteria.c)
 *   are tables of obj_field rows (key, kind, offsetof) walked by rbs_rj_put_obj (results.c) and
 *   rbs_rj_read_obj (results_read.c), so each key is named once; only derived keys (a "required"
 *   copied from the settings, verdict words, reasons of absent values) are written and read by hand.
 *   The Floquet objects are written only when computed and read back optionally (files without them read
 *   as "not computed").
 *
 * References: jansson 2.14 API; rbs/result_fields.h. */
#include "rbs/results.h"

#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rbs/file.h"
#include "rbs/hash.h"
#include "rbs/result_fields.h"

#include "results_priv.h"

const char *const rbs_rj_vp_keys[] = {"v_z", "z", "tau"};
/* the methods in the file's order: rbs_results_ranked (report order), as pointers into r->methods */
size_t rbs_rj_ranked(rbs_results *r, rbs_method_result *out[RBS_MAX_METHODS])
{
    const rbs_method_result *rk[RBS_MAX_METHODS];
    const size_t n = rbs_results_ranked(r, rk, RBS_MAX_METHODS);
    for (size_t k = 0; k < n; k++)
        out[k] = &r->methods[rk[k] - r->methods];
    return n;
}

/* name table of a field type with names (motion, outcome), else -1 */
int rbs_rj_names_of(int type)
{
    return type == RBS_FT_MOTION ? RBS_NAMES_MOTION : type == RBS_FT_OUTCOME ? RBS_NAMES_OUTCOME : -1;
}

double rbs_rj_field_real(const void *rec, const rbs_field *f, size_t k)
{
    double v;
    memcpy(&v, (const char *)rec + f->offset + k * sizeof v, sizeof v);
    return v;
}

unsigned rbs_rj_field_uint(const void *rec, const rbs_field *f, size_t k)
{
    unsigned v;
    memcpy(&v, (const char *)rec + f->offset + k * sizeof v, sizeof v);
    return v;
}

int rbs_rj_field_int(const void *rec, const rbs_field *f, size_t k)
{
    int v;
    memcpy(&v, (const char *)rec + f->offset + k * sizeof v, sizeof v);
    return v;
}

void *rbs_rj_field_at(void *rec, const rbs_field *f, size_t k, size_t size)
{
    return (char *)rec + f->offset + k * size;
}

/* "variant": these, its "parameters" (rows of rbs_rj_parameter, then "text" or "value"), "samples" (rbs_rj_samples,
 * the rows, the leave-one-out errors), "seal_shaft_ratio" and "e_formula" */
const obj_field rbs_rj_variant[] = {
    R_STR(rbs_results, "name", variant_name),
    R_STR(rbs_results, "description", variant_description),
    R_STR(rbs_results, "path", variant_path),
    R_STR(rbs_results, "samples_path", samples_path),
    R_STR(rbs_results, "ini_sha256", ini_sha256),
    R_STR(rbs_results, "samples_sha256", samples_sha256),
};
/* a parameter: offsets inside one element of rbs_results.params */
#define R_PARAM(k, m)                                                                                          \
    {.key = k, .kind = OF_STR, .off = offsetof(rbs_results, params[0].m) - offsetof(rbs_results, params[0]),   \
     .n = sizeof(((rbs_results *)0)->params[0].m)}
const obj_field rbs_rj_parameter[] = {R_PARAM("section", section), R_PARAM("key", key), R_PARAM("unit", unit)};
const obj_field rbs_rj_samples[] = {
    R_BOOL(rbs_results, "stand_in", samples_stand_in),
    R_STR(rbs_results, "note", samples_note),
    R_STR(rbs_results, "kernel", kernel),
};
/* "sweep": these, then "coastdown" (optional on reading: files written before coast-downs have none) */
const obj_field rbs_rj_sweep[] = {
    R_NUMREQ(rbs_results, "start", start),
    R_NUMREQ(rbs_results, "stop", stop),
    R_NUMREQ(rbs_results, "step", step),
    R_INT(OF_UINT, rbs_results, "revolutions", revolutions, UINT_MAX),
    R_INT(OF_UINT, rbs_results, "transient", transient, UINT_MAX),
    R_NUMREQ(rbs_results, "tolerance", tolerance),
    R_STR(rbs_results, "mode", mode),
    R_INT(OF_UINT, rbs_results, "spectrum_samples_per_rev", spectrum_spr, UINT_MAX),
    R_NUMREQ(rbs_results, "spectrum_order_step", spectrum_order_step),
    R_BOOL(rbs_results, "early_exit", early_exit),
};

/* Floquet analysis (rbs_periodic_sweep): a speed's "floquet" object after its "status" */
const char *const rbs_rj_floq_status[] = {"none", "converged", "failed"};
const obj_field rbs_rj_floq_speed[] = {
    R_INT(OF_UINT, rbs_speed_result, "period", floquet_period, UINT_MAX),
    R_NUM(rbs_speed_result, "max_abs", floquet_max_abs),
    R_NUM(rbs_speed_result, "critical_arg", floquet_crit_arg),
    R_INT(OF_UINT, rbs_speed_result, "newton_iterations", floquet_iterations, UINT_MAX),
    R_NUM(rbs_speed_result, "residual", floquet_residual),
    R_INT(OF_UINT, rbs_speed_result, "evaluations", floquet_nfev, UINT_MAX),
    R_NUMS(rbs_speed_result, "multipliers_re", floquet_mu_re),
    R_NUMS(rbs_speed_result, "multipliers_im", floquet_mu_im),
};

const obj_field rbs_rj_floq_pn[] = { /* floquet.period_n_orbit after its "status" */
    R_INT(OF_UINT, rbs_speed_result, "period", floquet_pn_period, UINT_MAX),
    R_INT(OF_UINT, rbs_speed_result, "newton_iterations", floquet_pn_iterations, UINT_MAX),
    R_NUM(rbs_speed_result, "residual", floquet_pn_residual),
    R_NUM(rbs_speed_result, "residual_period1", floquet_pn_p1_residual),
    R_NUM(rbs_speed_result, "max_abs", floquet_pn_max_abs),
    R_NUM(rbs_speed_result, "critical_arg", floquet_pn_crit_arg),
    R_INT(OF_UINT, rbs_speed_result, "evaluations", floquet_pn_nfev, UINT_MAX),
    R_NUMS(rbs_speed_result, "multipliers_re", floquet_pn_mu_re),
    R_NUMS(rbs_speed_result, "multipliers_im", floquet_pn_mu_im),
};

/* methods.<m>.synchronous_stability_loss: the event (rule, evidence, reason as the other events), the
 * numbers of the Floquet analysis, then its "crossings" (rows of rbs_rj_floq_crossing) */
static const obj_field FLOQ_MU[] = {
    R_NUM(rbs_floquet_event, "re", mu_re),
    R_NUM(rbs_floquet_event, "im", mu_im),
    R_NUM(rbs_floquet_event, "abs", mu_abs),
};
const obj_field rbs_rj_floq_event[] = {
    /* the located speed lies between two swept speeds */
    R_EVENT(rbs_floquet_event, "speed", ev.value, "speed_reason", ev.reason, "not found in the speed range", 1),
    R_STR(rbs_floquet_event, "rule", ev.rule),
    R_STR(rbs_floquet_event, "evidence", ev.evidence),
    R_NAME(rbs_floquet_event, "type", type, RBS_NAMES_BIF),
    R_NUM(rbs_floquet_event, "bracket", bracket),
    R_OBJ("critical_multiplier", FLOQ_MU),
    R_NUM(rbs_floquet_event, "torus_ratio", ratio),
    R_NUM(rbs_floquet_event, "line_order", line_order),
    R_NUM(rbs_floquet_event, "line_share", line_share),
    R_NUM(rbs_floquet_event, "sweep_line_order", sweep_line_order),
    R_NUM(rbs_floquet_event, "sweep_line_speed", sweep_line_speed),
    R_NAME(rbs_floquet_event, "criticality", criticality, RBS_NAMES_CRIT),
    R_NUM(rbs_floquet_event, "criticality_jump", crit_jump),
    R_NUM(rbs_floquet_event, "criticality_slope", crit_slope),
    R_INT(OF_UINT, rbs_floquet_event, "criticality_points", crit_used, UINT_MAX),
    R_NUM(rbs_floquet_event, "return_speed", return_speed),
    R_EVENT(rbs_floquet_event, "hysteresis_width", hysteresis, "hysteresis_reason", hysteresis_reason, "not computed",
            0),
    R_INT(OF_UINT, rbs_floquet_event, "orbits", orbits, UINT_MAX),
    R_INT(OF_UINT, rbs_floquet_event, "failed_solves", failures, UINT_MAX),
    R_INT(OF_UINT, rbs_floquet_event, "newton_iterations_max", max_iterations, UINT_MAX),
    R_NUM(rbs_floquet_event, "residual_max", max_residual),
    R_INT(OF_ULONG, rbs_floquet_event, "evaluations", nfev, ULONG_MAX),
    R_INT(OF_UINT, rbs_floquet_event, "locate_solves", locate_solves, UINT_MAX),
};
/* synchronous_stability_loss.hysteresis (issue 22; optional on reading): the one hysteresis result —
 * status "none" (supercritical: period-1 regained within the grid step holding the loss), "bracket"
 * (regains period-1 between regain_low and regain_high below the loss; width_min .. width_max), or
 * "not determined"; excluded_unsettled: coast-down speeds left out (transient never settled). Also the
 * criticality fit and the fold of a small torus. */
const obj_field rbs_rj_floq_hyst[] = {
    R_NAME(rbs_floquet_event, "status", hyst_status, RBS_NAMES_HYST),
    R_NUM(rbs_floquet_event, "regain_low", regain_lo),
    R_NUM(rbs_floquet_event, "regain_high", regain_hi),
    R_INT(OF_UINT, rbs_floquet_event, "excluded_unsettled", hyst_excluded, UINT_MAX),
};
/* synchronous_stability_loss.hysteresis.located_return (issue 22; optional on reading, absent when not
 * located): the return to period-1 located inside the grid bracket (status bracket or none) by coast-down
 * runs at bisection speeds */
const obj_field rbs_rj_floq_return[] = {
    R_NUM(rbs_floquet_event, "low", return_lo),
    R_NUM(rbs_floquet_event, "high", return_hi),
    R_INT(OF_UINT, rbs_floquet_event, "runs", return_runs, UINT_MAX),
    R_STR(rbs_floquet_event, "stopped", return_stop),
};
const obj_field rbs_rj_floq_fit[] = {
    R_NUM(rbs_floquet_event, "intercept", crit_alpha),
    R_NUM(rbs_floquet_event, "slope", crit_slope),
    R_NUM(rbs_floquet_event, "jump", crit_jump),
    R_INT(OF_UINT, rbs_floquet_event, "points", crit_used, UINT_MAX),
    R_NUM(rbs_floquet_event, "folds_from", fold_lo),
    R_NUM(rbs_floquet_event, "folds_to", fold_hi),
};
/* synchronous_stability_loss.tolerance_check: the located speed at two tolerances (+ "difference") */
const obj_field rbs_rj_floq_tolcheck[] = {
    R_NUM(rbs_floquet_event, "tol_a", tol_a),
    R_NUM(rbs_floquet_event, "speed_a", speed_a),
    R_NUM(rbs_floquet_event, "tol_b", tol_b),
    R_NUM(rbs_floquet_event, "speed_b", speed_b),
    R_NUM(rbs_floquet_event, "bracket", tol_bracket),
    R_INT(OF_ULONG, rbs_floquet_event, "evaluations", tol_nfev, ULONG_MAX),
};
const obj_field rbs_rj_floq_crossing[] = {
    R_NUM(rbs_floquet_crossing, "speed", speed),
    R_NUM(rbs_floquet_crossing, "bracket", bracket),
    R_NAME(rbs_floquet_crossing, "type", type, RBS_NAMES_BIF),
    R_WORD(OF_SIGN, rbs_floquet_crossing, "direction", direction, "loss", "regain"),
    R_NUM(rbs_floquet_crossing, "mu_re", mu_re),
    R_NUM(rbs_floquet_crossing, "mu_im", mu_im),
    R_NUM(rbs_floquet_crossing, "ratio", ratio),
};

const obj_field rbs_rj_sidecar_head[] = {
    R_STR(sidecar_rec, "file", file),
    R_STR(sidecar_rec, "format", format),
    R_INT(OF_UINT, sidecar_rec, "version", version, UINT_MAX),
};
const obj_field rbs_rj_sidecar_order_row[] = {R_STR(sidecar_rec, "byte_order", byte_order)};
const obj_field rbs_rj_sidecar_tail[] = {
    R_INT(OF_ULL, sidecar_rec, "bytes", bytes, (unsigned long long)LLONG_MAX),
    R_STR(sidecar_rec, "sha256", sha256),
};

/* The sidecar's fixed header: magic (8 bytes), version and a zero word (uint32 LE each). */
const unsigned char rbs_rj_sidecar_magic[8] = {'R', 'B', 'S', 'B', 'U', 'L', 'K', 0};
const char rbs_rj_sidecar_format[] = "rbsreport-results-bin";
const char rbs_rj_sidecar_order[] = "little-endian IEEE-754 binary64";

/* row counts of the shared tables */
const size_t rbs_rj_variant_n = OF_ROWS(rbs_rj_variant);
const size_t rbs_rj_parameter_n = OF_ROWS(rbs_rj_parameter);
const size_t rbs_rj_samples_n = OF_ROWS(rbs_rj_samples);
const size_t rbs_rj_sweep_n = OF_ROWS(rbs_rj_sweep);
const size_t rbs_rj_floq_speed_n = OF_ROWS(rbs_rj_floq_speed);
const size_t rbs_rj_floq_pn_n = OF_ROWS(rbs_rj_floq_pn);
const size_t rbs_rj_floq_event_n = OF_ROWS(rbs_rj_floq_event);
const size_t rbs_rj_floq_hyst_n = OF_ROWS(rbs_rj_floq_hyst);
const size_t rbs_rj_floq_return_n = OF_ROWS(rbs_rj_floq_return);
const size_t rbs_rj_floq_fit_n = OF_ROWS(rbs_rj_floq_fit);
const size_t rbs_rj_floq_tolcheck_n = OF_ROWS(rbs_rj_floq_tolcheck);
const size_t rbs_rj_floq_crossing_n = OF_ROWS(rbs_rj_floq_crossing);
const size_t rbs_rj_sidecar_head_n = OF_ROWS(rbs_rj_sidecar_head);
const size_t rbs_rj_sidecar_order_row_n = OF_ROWS(rbs_rj_sidecar_order_row);
const size_t rbs_rj_sidecar_tail_n = OF_ROWS(rbs_rj_sidecar_tail);
