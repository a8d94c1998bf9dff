/* results_criteria.c — the design-review verdict in results.json (doc/method.md §8): methods.<m>.criteria,
 * the top-level "operating", "criteria" and "verdict" objects, written and read back.
 *
 * Method
 *   Written with the builder of results.c and read with the strict primitives of results_read.c; the
 *   checks are obj_field tables (below), so each key is named once; the derived keys (a "required"
 *   copied from the settings, verdict words) are written and read by hand around them. The reader
 *   checks the verdict against the criteria it has read (a hand-edited file cannot contradict itself).
 *
 * References: jansson 2.14 API. */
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

/* design-review criteria (methods.<m>.criteria, top-level "operating" and "criteria") */
static const obj_field OPERATING[] = {
    R_NUMREQ(rbs_operating_range, "rated_speed", rated),
    R_NUMREQ(rbs_operating_range, "min_speed", min),
    R_NUMREQ(rbs_operating_range, "max_speed", max),
    R_NUMREQ(rbs_operating_range, "trip_speed", trip),
};
/* a critical speed: after "speed" and "source" ... */
static const obj_field CRITICAL[] = {
    R_NUM(rbs_critical, "amplitude", amp),
    R_WORD(OF_TRI, rbs_critical, "edge", edge, "upper", "lower"),
    R_NUM(rbs_critical, "af", af),
    R_WORD(OF_FLAG, rbs_critical, "af_bound", af_bound, "upper", NULL),
};
/* ... and after its half-power points and "position": its margin */
static const obj_field MARGIN[] = {
    R_BOOL(rbs_margin, "critically_damped", critically_damped),
    R_NUM(rbs_margin, "sm_required", required),
    R_NUM(rbs_margin, "sm_actual", actual),
    R_BOOL(rbs_margin, "pass", pass),
};
/* stability: these, "required" (the setting), the zero crossings (rows of ZERO_CROSSING), their total
 * and "pass" */
static const obj_field STABILITY[] = {
    R_NUM(rbs_stability_check, "min_log_decrement", min_log_decrement),
    R_NUM(rbs_stability_check, "at_speed", at_speed),
    R_NUM(rbs_stability_check, "criterion_speed", criterion_speed),
};
/* issue 22: stability.mode, at_max_speed.mode, at_trip_speed.mode (the least-damped mode there) */
static const obj_field MODE_SHAPE[] = {
    R_NUM(rbs_mode_shape, "speed", speed),
    R_NUM(rbs_mode_shape, "log_decrement", logdec),
    R_NUM(rbs_mode_shape, "frequency", wd),
    R_WORD(OF_TRI, rbs_mode_shape, "whirl", whirl, "forward", "backward"),
    R_NUM(rbs_mode_shape, "disk_share", disk_share),
};
/* issue 23: after those, the journals' shares (optional on reading: files before issue 23 have none) */
static const obj_field MODE_SHAPE_J[] = {
    R_NUM(rbs_mode_shape, "journal2_share", journal2_share),
    R_NUM(rbs_mode_shape, "journal3_share", journal3_share),
};
/* issue 23: stability.modes_max_speed[], every mode at the maximum continuous speed (both tables) */
static const obj_field MODE_SHAPE_ALL[] = {
    R_NUM(rbs_mode_shape, "speed", speed),
    R_NUM(rbs_mode_shape, "log_decrement", logdec),
    R_NUM(rbs_mode_shape, "frequency", wd),
    R_WORD(OF_TRI, rbs_mode_shape, "whirl", whirl, "forward", "backward"),
    R_NUM(rbs_mode_shape, "disk_share", disk_share),
    R_NUM(rbs_mode_shape, "journal2_share", journal2_share),
    R_NUM(rbs_mode_shape, "journal3_share", journal3_share),
};
static const obj_field STAB_Q0[] = {
    R_NUM(rbs_stability_check, "log_decrement_max_speed", ld_mcs),
    R_NUM(rbs_stability_check, "log_decrement_trip_speed", ld_trip),
    R_NUM(rbs_stability_check, "q0", q0),
    R_NUM(rbs_stability_check, "q0_frequency", q0_wd),
};
/* issue 22: methods.<m>.criteria.orbit (null when the results have no Floquet analysis) */
static const obj_field ORBIT[] = {
    R_NUM(rbs_orbit_check, "min_decrement", min_decrement),
    R_NUM(rbs_orbit_check, "at_speed", at_speed),
    R_NUM(rbs_orbit_check, "mu_re", mu_re),
    R_NUM(rbs_orbit_check, "mu_im", mu_im),
    R_NUM(rbs_orbit_check, "mu_abs", mu_abs),
    R_NUM(rbs_orbit_check, "ratio", ratio),
    R_NUM(rbs_orbit_check, "max_abs", max_abs),
    R_NUM(rbs_orbit_check, "max_abs_speed", max_abs_speed),
    R_INT(OF_UINT, rbs_orbit_check, "mode", mode, 6),
    R_NUM(rbs_orbit_check, "mode_frequency", mode_wd),
    R_INT(OF_SIZE, rbs_orbit_check, "speeds", n_speeds, 1000000000),
    R_INT(OF_SIZE, rbs_orbit_check, "missing", n_missing, 1000000000),
    R_BOOL(rbs_orbit_check, "pass", pass),
};
static const char *const RES_NAMES[3] = {"none", "1:1", "1:2"}; /* RBS_RES_* */
static const obj_field ZERO_CROSSING[] = {
    R_NUMREQ(rbs_crossing, "speed", speed),
    R_NUM(rbs_crossing, "frequency", frequency),
    R_WORD(OF_SIGN, rbs_crossing, "direction", direction, "unstable", "stable"),
    /* issue 22 / 19: the crossing mode's shape there (null: not computed) */
    R_WORD(OF_TRI, rbs_crossing, "whirl", whirl, "forward", "backward"),
    R_NUM(rbs_crossing, "disk_share", disk_share),
};
/* nonlinear: the bifurcation margin and bound, "bifurcation_source" (derived), then these */
static const obj_field NONLINEAR_BIF[] = {
    R_NUM(rbs_nonlinear_check, "bifurcation_margin", bifurcation_margin),
    R_WORD(OF_FLAG, rbs_nonlinear_check, "bifurcation_bound", bifurcation_bound, "lower", NULL),
};
static const obj_field NONLINEAR_WHIRL[] = {
    R_NUM(rbs_nonlinear_check, "oil_whirl_margin", oil_whirl_margin),
    R_WORD(OF_FLAG, rbs_nonlinear_check, "oil_whirl_bound", oil_whirl_bound, "lower", NULL),
    R_NUMREQ(rbs_nonlinear_check, "required", required),
    R_BOOL(rbs_nonlinear_check, "pass", pass),
};
/* amplitude: these, then "required" (the setting), "seal_pass" and "bearing_pass" (the failed flags),
 * "pass" */
static const obj_field AMPLITUDE[] = {
    R_NUM(rbs_amplitude_check, "seal_ratio", seal_ratio),
    R_NUM(rbs_amplitude_check, "bearing_ratio", bearing_ratio),
    R_NUM(rbs_amplitude_check, "seal_at", seal_at),
    R_NUM(rbs_amplitude_check, "bearing_at", bearing_at),
    R_NUM(rbs_amplitude_check, "seal_um", seal_um),
    R_NUM(rbs_amplitude_check, "bearing_um", bearing_um),
    R_INT(OF_SIZE, rbs_amplitude_check, "missing", n_missing, 100000000),
};

/* ------------------------------------------------------------------------------------------------ */
/* design-review verdict: methods.<m>.criteria, top-level "operating", "criteria" and "verdict"      */

static const char *const HP_FLAG_NAMES[] = {"found", "outside_sweep", "merged", "none"}; /* RBS_HP_* */
static const char *const POSITION_NAMES[] = {"below", "inside", "above"};               /* RBS_POS_* + 1 */
static const char *const SOURCE_NAMES[] = {"linear", "nonlinear"};                       /* RBS_SOURCE_* */

static json_t *build_operating(builder *b, const rbs_operating_range *op)
{
    json_t *o = rbs_rj_chk(b, json_object());
    rbs_rj_put_obj(b, o, op, OPERATING, OF_ROWS(OPERATING));
    return o;
}

static json_t *build_settings(builder *b, const rbs_criteria_settings *s)
{
    json_t *o = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, o, "min_log_decrement", rbs_rj_num(b, s->min_log_decrement));
    rbs_rj_put(b, o, "af_critically_damped", rbs_rj_num(b, s->af_critically_damped));
    rbs_rj_put(b, o, "separation_margin", rbs_rj_str(b, s->sm_mode == RBS_SM_FIXED ? "fixed" : "api684"));
    rbs_rj_put(b, o, "separation_margin_fixed", s->sm_mode == RBS_SM_FIXED ? rbs_rj_num(b, s->sm_fixed) : rbs_rj_chk(b, json_null()));
    rbs_rj_put(b, o, "max_amplitude_ratio", rbs_rj_num(b, s->max_amplitude_ratio));
    rbs_rj_put(b, o, "nonlinear_margin", rbs_rj_num(b, s->nonlinear_margin));
    rbs_rj_put(b, o, "stability_speeds", rbs_rj_str(b, rbs_criteria_stab_rule_name(s->stability_speeds)));
    rbs_rj_put(b, o, "min_orbit_decrement", rbs_rj_num(b, s->min_orbit_decrement));
    return o;
}

static json_t *names_of_flags(builder *b, const int *flags, int want)
{
    json_t *a = rbs_rj_chk(b, json_array());
    for (int k = 0; k < RBS_NCRIT && a; k++)
        if (!!flags[k] == want)
            rbs_rj_push(b, a, rbs_rj_str(b, rbs_criteria_name(k)));
    return a;
}

static json_t *build_criteria(builder *b, const rbs_results *r, const rbs_criteria_result *cr)
{
    if (!cr->given)
        return rbs_rj_chk(b, json_null());
    json_t *o = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, o, "operating", build_operating(b, &r->operating));
    json_t *cs = rbs_rj_chk(b, json_array());
    for (size_t j = 0; j < cr->n_criticals && cs; j++) {
        const rbs_critical *k = &cr->criticals[j];
        const rbs_margin *g = &cr->margins[j];
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, x, "speed", rbs_rj_num(b, k->speed));
        rbs_rj_put(b, x, "source", rbs_rj_str(b, SOURCE_NAMES[cr->source[j] == RBS_SOURCE_NONLINEAR]));
        rbs_rj_put_obj(b, x, k, CRITICAL, OF_ROWS(CRITICAL));
        const double hp[2] = {k->n1, k->n2};
        rbs_rj_put(b, x, "half_power", rbs_rj_num_array(b, hp, 2));
        json_t *hf = rbs_rj_chk(b, json_array());
        rbs_rj_push(b, hf, rbs_rj_str(b, HP_FLAG_NAMES[k->n1_flag & 3]));
        rbs_rj_push(b, hf, rbs_rj_str(b, HP_FLAG_NAMES[k->n2_flag & 3]));
        rbs_rj_put(b, x, "half_power_bound", hf);
        rbs_rj_put(b, x, "position", rbs_rj_str(b, POSITION_NAMES[(g->position + 1) % 3]));
        rbs_rj_put_obj(b, x, g, MARGIN, OF_ROWS(MARGIN));
        rbs_rj_push(b, cs, x);
    }
    rbs_rj_put(b, o, "criticals", cs);
    if (cr->evaluated[RBS_CRIT_STABILITY]) {
        const rbs_stability_check *s = &cr->stability;
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, x, s, STABILITY, OF_ROWS(STABILITY));
        rbs_rj_put(b, x, "required", rbs_rj_num(b, r->criteria.min_log_decrement));
        const size_t nz = s->n_crossings < RBS_CRITERIA_MAX_CROSSINGS ? s->n_crossings : RBS_CRITERIA_MAX_CROSSINGS;
        rbs_rj_put(b, x, "zero_crossings",
            rbs_rj_obj_array(b, s->crossings, nz, sizeof s->crossings[0], ZERO_CROSSING, OF_ROWS(ZERO_CROSSING)));
        rbs_rj_put(b, x, "zero_crossings_total", rbs_rj_uint(b, s->n_crossings));
        rbs_rj_put(b, x, "pass", rbs_rj_bool(b, s->pass));
        /* issue 22: the rule, δ at max and trip speed, the least-damped modes, Q0 */
        rbs_rj_put(b, x, "rule", rbs_rj_str(b, rbs_criteria_stab_rule_name(s->rule)));
        rbs_rj_put_obj(b, x, s, STAB_Q0, OF_ROWS(STAB_Q0));
        const rbs_mode_shape *ms3[3] = {&s->mode_min, &s->mode_mcs, &s->mode_trip};
        static const char *const MK[3] = {"mode", "mode_max_speed", "mode_trip_speed"};
        for (int q = 0; q < 3; q++) {
            json_t *mo = rbs_rj_chk(b, json_object());
            rbs_rj_put_obj(b, mo, ms3[q], MODE_SHAPE, OF_ROWS(MODE_SHAPE));
            rbs_rj_put_obj(b, mo, ms3[q], MODE_SHAPE_J, OF_ROWS(MODE_SHAPE_J));
            rbs_rj_put(b, x, MK[q], ms3[q]->ok ? mo : (json_decref(mo), rbs_rj_chk(b, json_null())));
        }
        const size_t nmm = s->n_modes_mcs < RBS_CRITERIA_MAX_MODES ? s->n_modes_mcs : RBS_CRITERIA_MAX_MODES;
        rbs_rj_put(b, x, "modes_max_speed",
                   rbs_rj_obj_array(b, s->modes_mcs, nmm, sizeof s->modes_mcs[0], MODE_SHAPE_ALL,
                                    OF_ROWS(MODE_SHAPE_ALL)));
        rbs_rj_put(b, o, "stability", x);
    } else {
        rbs_rj_put(b, o, "stability", rbs_rj_chk(b, json_null()));
    }
    if (cr->evaluated[RBS_CRIT_NONLINEAR]) {
        const rbs_nonlinear_check *n = &cr->nonlinear;
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, x, n, NONLINEAR_BIF, OF_ROWS(NONLINEAR_BIF));
        const char *src_name = "sweep"; /* the located Floquet speed when the analysis found one */
        for (size_t k = 0; k < r->n_methods; k++)
            if (&r->methods[k].criteria == cr && r->methods[k].floquet.computed &&
                isfinite(r->methods[k].floquet.ev.value))
                src_name = "floquet";
        rbs_rj_put(b, x, "bifurcation_source", rbs_rj_str(b, src_name));
        rbs_rj_put_obj(b, x, n, NONLINEAR_WHIRL, OF_ROWS(NONLINEAR_WHIRL));
        rbs_rj_put(b, o, "nonlinear", x);
    } else {
        rbs_rj_put(b, o, "nonlinear", rbs_rj_chk(b, json_null()));
    }
    if (cr->evaluated[RBS_CRIT_SEAL_AMPLITUDE]) {
        const rbs_amplitude_check *a = &cr->amplitude;
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, x, a, AMPLITUDE, OF_ROWS(AMPLITUDE));
        rbs_rj_put(b, x, "required", rbs_rj_num(b, r->criteria.max_amplitude_ratio));
        rbs_rj_put(b, x, "seal_pass", rbs_rj_bool(b, !cr->failed[RBS_CRIT_SEAL_AMPLITUDE]));
        rbs_rj_put(b, x, "bearing_pass", rbs_rj_bool(b, !cr->failed[RBS_CRIT_BEARING_AMPLITUDE]));
        rbs_rj_put(b, x, "pass", rbs_rj_bool(b, a->pass));
        rbs_rj_put(b, o, "amplitude", x);
    } else {
        rbs_rj_put(b, o, "amplitude", rbs_rj_chk(b, json_null()));
    }
    if (cr->evaluated[RBS_CRIT_ORBIT]) { /* issue 22 */
        const rbs_orbit_check *ob = &cr->orbit;
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, x, ob, ORBIT, OF_ROWS(ORBIT));
        rbs_rj_put(b, x, "near_ratio", ob->resonance ? rbs_rj_str(b, RES_NAMES[ob->resonance % 3]) : rbs_rj_chk(b, json_null()));
        rbs_rj_put(b, x, "required", rbs_rj_num(b, r->criteria.min_orbit_decrement));
        rbs_rj_put(b, o, "orbit", x);
    } else {
        rbs_rj_put(b, o, "orbit", rbs_rj_chk(b, json_null()));
    }
    rbs_rj_put(b, o, "verdict", rbs_rj_str(b, cr->pass ? "pass" : "fail"));
    rbs_rj_put(b, o, "failed", names_of_flags(b, cr->failed, 1));
    rbs_rj_put(b, o, "not_evaluated", names_of_flags(b, cr->evaluated, 0));
    return o;
}

/* methods.<m>.criteria (appended to each method object already in ms) and the top-level keys */
void rbs_rj_build_verdict(builder *b, json_t *root, json_t *ms, const rbs_results *r)
{
    const rbs_method_result *mr[RBS_MAX_METHODS];
    const size_t nm = rbs_results_ranked(r, mr, RBS_MAX_METHODS);
    for (size_t k = 0; k < nm; k++) {
        const rbs_method_result *m = mr[k];
        json_t *mo = json_object_get(ms, m->name);
        if (!mo)
            continue;
        rbs_rj_put(b, mo, "criteria", build_criteria(b, r, &m->criteria));
        if (m->wear_computed) { /* only for a variant with review cases (doc/method.md §8.2) */
            json_t *w = rbs_rj_chk(b, json_object());
            rbs_rj_put(b, w, "orbit_factor", rbs_rj_num(b, m->wear_orbit_factor));
            rbs_rj_put(b, w, "orbit_kind", rbs_rj_str(b, m->wear_orbit_kind));
            rbs_rj_put(b, w, "orbit_mu_as_new", rbs_rj_num(b, m->wear_orbit_mu_new));
            rbs_rj_put(b, w, "linear_factor", rbs_rj_num(b, m->wear_linear_factor));
            rbs_rj_put(b, w, "linear_kind", rbs_rj_str(b, m->wear_linear_kind));
            rbs_rj_put(b, w, "logdec_as_new", rbs_rj_num(b, m->wear_logdec_new));
            rbs_rj_put(b, w, "reason", m->wear_reason[0] ? rbs_rj_str(b, m->wear_reason) : rbs_rj_chk(b, json_null()));
            rbs_rj_put(b, mo, "wear", w);
        }
    }
    rbs_rj_put(b, root, "operating", r->operating.given ? build_operating(b, &r->operating) : rbs_rj_chk(b, json_null()));
    rbs_rj_put(b, root, "criteria", build_settings(b, &r->criteria));
    json_t *v = rbs_rj_chk(b, json_object());
    /* a key per method run: "pass", "fail" or null (no verdict) */
    for (size_t k = 0; k < nm; k++)
        rbs_rj_put(b, v, mr[k]->name, mr[k]->criteria.given ? rbs_rj_str(b, mr[k]->criteria.pass ? "pass" : "fail")
                                                             : rbs_rj_chk(b, json_null()));
    /* agree: same pass/fail and the same failed criteria (rbs_criteria_compare) of the pair the report compares
     * (the first: VP against traditional); null without two verdicts */
    rbs_method_pair pr;
    const rbs_criteria_result *cv = NULL, *ct = NULL;
    if (rbs_results_pair(r, 0, &pr)) {
        cv = pr.m[0] && pr.m[0]->criteria.given ? &pr.m[0]->criteria : NULL;
        ct = pr.m[1] && pr.m[1]->criteria.given ? &pr.m[1]->criteria : NULL;
    }
    rbs_rj_put(b, v, "agree", cv && ct ? rbs_rj_bool(b, rbs_criteria_compare(cv, ct) == 0) : rbs_rj_chk(b, json_null()));
    rbs_rj_put(b, v, "reason", r->verdict_reason[0] ? rbs_rj_str(b, r->verdict_reason) : rbs_rj_chk(b, json_null()));
    rbs_rj_put(b, root, "verdict", v);
}

static int read_operating(rd *c, const json_t *o, rbs_operating_range *op)
{
    if (!json_is_object(o))
        return rbs_rj_failv(c, "an object", o);
    op->given = 1;
    return rbs_rj_read_obj(c, o, op, OPERATING, OF_ROWS(OPERATING));
}

static int read_crit_names(rd *c, const json_t *o, const char *key, int *flags)
{
    size_t old;
    json_t *a = rbs_rj_get_arr(c, o, key, &old);
    if (!a)
        return 0;
    const char *names[RBS_NCRIT];
    for (int k = 0; k < RBS_NCRIT; k++)
        names[k] = rbs_criteria_name(k);
    for (int k = 0; k < RBS_NCRIT; k++)
        flags[k] = 0;
    for (size_t i = 0; i < json_array_size(a); i++) {
        size_t oi = rbs_rj_enter_index(c, i);
        int k;
        if (!rbs_rj_name_index(c, json_array_get(a, i), names, RBS_NCRIT, &k))
            return 0;
        flags[k] = 1;
        rbs_rj_leave(c, oi);
    }
    rbs_rj_leave(c, old);
    return 1;
}

static int read_criteria(rd *c, const json_t *o, rbs_results *r, rbs_criteria_result *cr)
{
    memset(cr, 0, sizeof *cr);
    if (o && json_is_null(o))
        return 1;
    if (!o || !json_is_object(o))
        return rbs_rj_failv(c, "an object or null", o);
    cr->given = 1;
    size_t old, o2;
    json_t *x = rbs_rj_field(c, o, "operating", &old);
    if (!read_operating(c, x, &r->operating))
        return 0;
    rbs_rj_leave(c, old);
    json_t *cs = rbs_rj_get_arr(c, o, "criticals", &old);
    if (!cs)
        return 0;
    if (json_array_size(cs) > 2 * RBS_CRITERIA_MAX_PEAKS)
        return rbs_rj_failm(c, "too many critical speeds");
    cr->n_criticals = json_array_size(cs);
    for (size_t j = 0; j < cr->n_criticals; j++) {
        size_t oi = rbs_rj_enter_index(c, j);
        json_t *y = json_array_get(cs, j);
        rbs_critical *k = &cr->criticals[j];
        rbs_margin *g = &cr->margins[j];
        if (!json_is_object(y))
            return rbs_rj_failv(c, "an object", y);
        int pos = 1;
        double hp[2];
        json_t *hf;
        if (!rbs_rj_get_num(c, y, "speed", &k->speed, 0) || !rbs_rj_get_name_in(c, y, "source", SOURCE_NAMES, 2, &cr->source[j]) ||
            !rbs_rj_read_obj(c, y, k, CRITICAL, OF_ROWS(CRITICAL)))
            return 0;
        hf = rbs_rj_field(c, y, "half_power", &o2);
        if (!rbs_rj_read_fixed(c, hf, hp, 2, 1))
            return 0;
        rbs_rj_leave(c, o2);
        k->n1 = hp[0];
        k->n2 = hp[1];
        hf = rbs_rj_get_arr(c, y, "half_power_bound", &o2);
        if (!hf)
            return 0;
        if (json_array_size(hf) != 2)
            return rbs_rj_failm(c, "expected 2 names");
        int fl[2];
        for (size_t q = 0; q < 2; q++) {
            size_t oq = rbs_rj_enter_index(c, q);
            if (!rbs_rj_name_index(c, json_array_get(hf, q), HP_FLAG_NAMES, 4, &fl[q]))
                return 0;
            rbs_rj_leave(c, oq);
        }
        rbs_rj_leave(c, o2);
        k->n1_flag = fl[0];
        k->n2_flag = fl[1];
        if (!rbs_rj_get_name_in(c, y, "position", POSITION_NAMES, 3, &pos) || !rbs_rj_read_obj(c, y, g, MARGIN, OF_ROWS(MARGIN)))
            return 0;
        g->position = pos - 1;
        rbs_rj_leave(c, oi);
    }
    rbs_rj_leave(c, old);
    int ev[RBS_NCRIT];
    if (!read_crit_names(c, o, "not_evaluated", ev) || !read_crit_names(c, o, "failed", cr->failed))
        return 0;
    for (int k = 0; k < RBS_NCRIT; k++) {
        cr->evaluated[k] = !ev[k];
        cr->n_failed += (size_t)cr->failed[k];
    }
    /* stability */
    x = rbs_rj_field(c, o, "stability", &old);
    if (cr->evaluated[RBS_CRIT_STABILITY]) {
        rbs_stability_check *s = &cr->stability;
        if (!x || !json_is_object(x))
            return rbs_rj_failv(c, "an object (stability is evaluated)", x);
        double req;
        unsigned long long tot;
        if (!rbs_rj_read_obj(c, x, s, STABILITY, OF_ROWS(STABILITY)) || !rbs_rj_get_num(c, x, "required", &req, 0) ||
            !rbs_rj_get_uint(c, x, "zero_crossings_total", 1000000, &tot) || !rbs_rj_get_bool(c, x, "pass", &s->pass))
            return 0;
        s->n_crossings = (size_t)tot;
        size_t nz = 0;
        const size_t want = tot < RBS_CRITERIA_MAX_CROSSINGS ? (size_t)tot : RBS_CRITERIA_MAX_CROSSINGS;
        if (!rbs_rj_read_obj_array(c, x, "zero_crossings", s->crossings, want, sizeof s->crossings[0], ZERO_CROSSING,
                            OF_ROWS(ZERO_CROSSING), &nz, "length does not match zero_crossings_total"))
            return 0;
        if (nz != want) {
            rbs_rj_enter_key(c, "zero_crossings");
            return rbs_rj_failm(c, "length does not match zero_crossings_total");
        }
        /* issue 22 (optional: files before it have none) */
        s->rule = RBS_STAB_RANGE;
        s->ld_mcs = s->ld_trip = s->q0 = s->q0_wd = NAN;
        if (json_object_get(x, "rule")) {
            char rule[16];
            if (!rbs_rj_get_str(c, x, "rule", rule, sizeof rule))
                return 0;
            if ((s->rule = rbs_criteria_stab_rule_parse(rule)) < 0) {
                rbs_rj_enter_key(c, "rule");
                return rbs_rj_failm(c, "expected \"range\", \"mcs\" or \"trip\"");
            }
            if (!rbs_rj_read_obj(c, x, s, STAB_Q0, OF_ROWS(STAB_Q0)))
                return 0;
            rbs_mode_shape *ms3[3] = {&s->mode_min, &s->mode_mcs, &s->mode_trip};
            static const char *const MK[3] = {"mode", "mode_max_speed", "mode_trip_speed"};
            for (int q = 0; q < 3; q++) {
                size_t o3;
                json_t *mo = rbs_rj_field(c, x, MK[q], &o3);
                memset(ms3[q], 0, sizeof *ms3[q]);
                ms3[q]->speed = ms3[q]->logdec = ms3[q]->wd = ms3[q]->disk_share = NAN;
                ms3[q]->journal2_share = ms3[q]->journal3_share = NAN;
                if (mo && !json_is_null(mo)) {
                    if (!json_is_object(mo))
                        return rbs_rj_failv(c, "an object or null", mo);
                    if (!rbs_rj_read_obj(c, mo, ms3[q], MODE_SHAPE, OF_ROWS(MODE_SHAPE)))
                        return 0;
                    if (json_object_get(mo, "journal2_share") &&
                        !rbs_rj_read_obj(c, mo, ms3[q], MODE_SHAPE_J, OF_ROWS(MODE_SHAPE_J)))
                        return 0;
                    ms3[q]->ok = 1;
                }
                rbs_rj_leave(c, o3);
            }
            /* issue 23 (optional: files before it have none) */
            s->n_modes_mcs = 0;
            if (json_object_get(x, "modes_max_speed")) {
                size_t nmm = 0;
                if (!rbs_rj_read_obj_array(c, x, "modes_max_speed", s->modes_mcs, RBS_CRITERIA_MAX_MODES,
                                           sizeof s->modes_mcs[0], MODE_SHAPE_ALL, OF_ROWS(MODE_SHAPE_ALL), &nmm,
                                           "more modes than the 6 a method stores"))
                    return 0;
                s->n_modes_mcs = nmm;
                for (size_t q = 0; q < nmm; q++)
                    s->modes_mcs[q].ok = 1;
            }
        }
    } else {
        if (!x || !json_is_null(x))
            return rbs_rj_failv(c, "null (stability is not evaluated)", x);
        cr->stability.min_log_decrement = cr->stability.at_speed = cr->stability.criterion_speed = NAN;
    }
    rbs_rj_leave(c, old);
    /* nonlinear */
    x = rbs_rj_field(c, o, "nonlinear", &old);
    if (cr->evaluated[RBS_CRIT_NONLINEAR]) {
        rbs_nonlinear_check *n = &cr->nonlinear;
        char src[32];
        if (!x || !json_is_object(x))
            return rbs_rj_failv(c, "an object (nonlinear is evaluated)", x);
        if (!rbs_rj_read_obj(c, x, n, NONLINEAR_BIF, OF_ROWS(NONLINEAR_BIF)) ||
            !rbs_rj_get_str(c, x, "bifurcation_source", src, sizeof src) ||
            !rbs_rj_read_obj(c, x, n, NONLINEAR_WHIRL, OF_ROWS(NONLINEAR_WHIRL)))
            return 0;
    } else if (!x || !json_is_null(x))
        return rbs_rj_failv(c, "null (nonlinear is not evaluated)", x);
    rbs_rj_leave(c, old);
    /* amplitude */
    x = rbs_rj_field(c, o, "amplitude", &old);
    if (cr->evaluated[RBS_CRIT_SEAL_AMPLITUDE]) {
        rbs_amplitude_check *a = &cr->amplitude;
        double req;
        int sp, bp;
        if (!x || !json_is_object(x))
            return rbs_rj_failv(c, "an object (amplitude is evaluated)", x);
        if (!rbs_rj_read_obj(c, x, a, AMPLITUDE, OF_ROWS(AMPLITUDE)) || !rbs_rj_get_num(c, x, "required", &req, 0) ||
            !rbs_rj_get_bool(c, x, "seal_pass", &sp) || !rbs_rj_get_bool(c, x, "bearing_pass", &bp) ||
            !rbs_rj_get_bool(c, x, "pass", &a->pass))
            return 0;
    } else if (!x || !json_is_null(x))
        return rbs_rj_failv(c, "null (amplitude is not evaluated)", x);
    rbs_rj_leave(c, old);
    /* orbit (issue 22; optional: files before it have none, then it was not evaluated) */
    cr->orbit.min_decrement = cr->orbit.at_speed = cr->orbit.max_abs = NAN;
    if (json_object_get(o, "orbit")) {
        x = rbs_rj_field(c, o, "orbit", &old);
        if (cr->evaluated[RBS_CRIT_ORBIT]) {
            if (!x || !json_is_object(x))
                return rbs_rj_failv(c, "an object (orbit_decrement is evaluated)", x);
            int res;
            if (!rbs_rj_read_obj(c, x, &cr->orbit, ORBIT, OF_ROWS(ORBIT)))
                return 0;
            json_t *rs = json_object_get(x, "near_ratio");
            if (rs && !json_is_null(rs)) {
                if (!rbs_rj_get_name_in(c, x, "near_ratio", RES_NAMES, 3, &res))
                    return 0;
                cr->orbit.resonance = res;
            }
        } else if (!x || !json_is_null(x))
            return rbs_rj_failv(c, "null (orbit_decrement is not evaluated)", x);
        rbs_rj_leave(c, old);
    } else {
        cr->evaluated[RBS_CRIT_ORBIT] = 0;
    }
    char vd[8];
    if (!rbs_rj_get_str(c, o, "verdict", vd, sizeof vd))
        return 0;
    if (strcmp(vd, "pass") && strcmp(vd, "fail")) {
        rbs_rj_enter_key(c, "verdict");
        return rbs_rj_failm(c, "expected \"pass\" or \"fail\"");
    }
    cr->pass = !strcmp(vd, "pass");
    if (cr->pass != (cr->n_failed == 0)) {
        rbs_rj_enter_key(c, "verdict");
        return rbs_rj_failm(c, "contradicts the list \"failed\"");
    }
    return 1;
}

static int read_settings(rd *c, const json_t *o, rbs_criteria_settings *s)
{
    if (!o || !json_is_object(o))
        return rbs_rj_failv(c, "an object", o);
    static const char *const SM[2] = {"api684", "fixed"};
    int mode;
    if (!rbs_rj_get_num(c, o, "min_log_decrement", &s->min_log_decrement, 0) ||
        !rbs_rj_get_num(c, o, "af_critically_damped", &s->af_critically_damped, 0) ||
        !rbs_rj_get_name_in(c, o, "separation_margin", SM, 2, &mode) ||
        !rbs_rj_get_num(c, o, "separation_margin_fixed", &s->sm_fixed, mode == 0) ||
        !rbs_rj_get_num(c, o, "max_amplitude_ratio", &s->max_amplitude_ratio, 0) ||
        !rbs_rj_get_num(c, o, "nonlinear_margin", &s->nonlinear_margin, 0))
        return 0;
    s->sm_mode = mode == 1 ? RBS_SM_FIXED : RBS_SM_API684;
    if (mode == 0)
        s->sm_fixed = 0.15;
    /* issue 22 (optional: the defaults for files before it) */
    s->stability_speeds = RBS_STAB_RANGE;
    s->min_orbit_decrement = 0.1;
    if (json_object_get(o, "stability_speeds")) {
        static const char *const SR[3] = {"range", "mcs", "trip"};
        if (!rbs_rj_get_name_in(c, o, "stability_speeds", SR, 3, &s->stability_speeds))
            return 0;
    }
    if (json_object_get(o, "min_orbit_decrement") && !rbs_rj_get_num(c, o, "min_orbit_decrement", &s->min_orbit_decrement, 0))
        return 0;
    return 1;
}

/* methods.<m>.criteria of every method read, then the top-level operating, criteria and verdict */
int rbs_rj_read_verdict(rd *c, const json_t *root, rbs_results *r)
{
    size_t old, o1, o2;
    json_t *ms = rbs_rj_get_obj(c, root, "methods", &old);
    if (!ms)
        return 0;
    for (size_t k = 0; k < r->n_methods; k++) /* criteria of the methods not read: none */
        memset(&r->methods[k].criteria, 0, sizeof r->methods[k].criteria);
    rbs_method_result *mr[RBS_MAX_METHODS];
    const size_t nm = rbs_rj_ranked(r, mr);
    for (size_t k = 0; k < nm; k++) {
        rbs_method_result *m = mr[k];
        const char *nm_ = m->name;
        json_t *mo = json_object_get(ms, nm_);
        if (!mo)
            continue;
        o1 = rbs_rj_enter_key(c, nm_);
        json_t *x = rbs_rj_field(c, mo, "criteria", &o2);
        if (!read_criteria(c, x, r, &m->criteria))
            return 0;
        rbs_rj_leave(c, o2);
        m->wear_computed = 0;
        if (json_object_get(mo, "wear")) { /* optional: variants without review cases have none */
            json_t *w = rbs_rj_get_obj(c, mo, "wear", &o2);
            if (!w || !rbs_rj_get_num(c, w, "orbit_factor", &m->wear_orbit_factor, 1) ||
                !rbs_rj_get_str(c, w, "orbit_kind", m->wear_orbit_kind, sizeof m->wear_orbit_kind) ||
                !rbs_rj_get_num(c, w, "orbit_mu_as_new", &m->wear_orbit_mu_new, 1) ||
                !rbs_rj_get_num(c, w, "linear_factor", &m->wear_linear_factor, 1) ||
                !rbs_rj_get_str(c, w, "linear_kind", m->wear_linear_kind, sizeof m->wear_linear_kind) ||
                !rbs_rj_get_num(c, w, "logdec_as_new", &m->wear_logdec_new, 1))
                return 0;
            json_t *rs = json_object_get(w, "reason");
            m->wear_reason[0] = '\0';
            if (rs && !json_is_null(rs) && !rbs_rj_get_str(c, w, "reason", m->wear_reason, sizeof m->wear_reason))
                return 0;
            rbs_rj_leave(c, o2);
            m->wear_computed = 1;
        }
        rbs_rj_leave(c, o1);
    }
    rbs_rj_leave(c, old);
    json_t *x = rbs_rj_field(c, root, "operating", &old);
    if (x && json_is_null(x))
        r->operating = (rbs_operating_range){.given = 0, .rated = NAN, .min = NAN, .max = NAN, .trip = NAN};
    else if (!read_operating(c, x, &r->operating))
        return 0;
    rbs_rj_leave(c, old);
    x = rbs_rj_field(c, root, "criteria", &old);
    if (!read_settings(c, x, &r->criteria))
        return 0;
    rbs_rj_leave(c, old);
    json_t *v = rbs_rj_get_obj(c, root, "verdict", &old);
    if (!v)
        return 0;
    x = rbs_rj_field(c, v, "reason", &o1);
    r->verdict_reason[0] = '\0';
    if (!x || !json_is_null(x)) {
        if (!rbs_rj_as_str(c, x, r->verdict_reason, sizeof r->verdict_reason))
            return 0;
    }
    rbs_rj_leave(c, o1);
    static const char *const PF[2] = {"fail", "pass"};
    for (size_t k = 0; k < nm; k++) {
        const rbs_criteria_result *cr = &mr[k]->criteria;
        x = rbs_rj_field(c, v, mr[k]->name, &o1);
        if (!x)
            return rbs_rj_failv(c, "\"pass\", \"fail\" or null", x);
        if (x && json_is_null(x)) {
            if (cr->given)
                return rbs_rj_failm(c, "null, but the method has criteria");
        } else {
            int p;
            if (!rbs_rj_name_index(c, x, PF, 2, &p))
                return 0;
            if (!cr->given || p != cr->pass)
                return rbs_rj_failm(c, "does not match the method's criteria");
        }
        rbs_rj_leave(c, o1);
    }
    x = rbs_rj_field(c, v, "agree", &o1);
    if (!x || !(json_is_null(x) || json_is_boolean(x)))
        return rbs_rj_failv(c, "true, false or null", x);
    rbs_rj_leave(c, o1);
    rbs_rj_leave(c, old);
    return 1;
}
