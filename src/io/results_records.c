/* results_records.c — the record readers of results.json (doc/method.md §8): variant, sweep, timings,
 * speeds, methods, the sidecar check, and the public rbs_results_parse / rbs_results_read.
 *
 * Method
 *   Each record is read with the strict primitives of results_read.c (every missing or mistyped field an
 *   error naming its JSON path), the fixed fields from the rows of rbs/result_fields.h and the obj_field
 *   tables of results_tables.c.
 *   Keys the reader does not know are ignored (newer writers may add fields). Keys added later are
 *   optional on reading (the sidecar, sweep.coastdown, methods.<m>.coastdown, real_opt method fields), so
 *   files of earlier versions still read; within them every field is required as usual.
 *
 * References: jansson 2.14 API (json_dumps flags, json_loadb, json_error_t); IEEE 754-2008 binary64;
 * OpenSSL EVP SHA-256 (rbs_hash_buffer); POSIX mkstemp/fsync/rename. */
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
#include "rbs/sim.h"

#include "results_priv.h"

static int read_variant(rd *c, const json_t *root, rbs_results *r)
{
    size_t o0;
    json_t *v = rbs_rj_get_obj(c, root, "variant", &o0);
    if (!v)
        return 0;
    if (!rbs_rj_read_obj(c, v, r, rbs_rj_variant, rbs_rj_variant_n))
        return 0;
    size_t o1;
    json_t *ps = rbs_rj_get_arr(c, v, "parameters", &o1);
    if (!ps)
        return 0;
    size_t np = json_array_size(ps);
    if (np > sizeof r->params / sizeof r->params[0])
        return rbs_rj_failm(c, "too many parameters (at most 64)");
    for (size_t i = 0; i < np; i++) {
        size_t o2 = rbs_rj_enter_index(c, i);
        json_t *p = json_array_get(ps, i);
        if (!json_is_object(p))
            return rbs_rj_failv(c, "an object", p);
        if (!rbs_rj_read_obj(c, p, &r->params[i], rbs_rj_parameter, rbs_rj_parameter_n))
            return 0;
        r->params[i].text[0] = '\0';
        r->params[i].value = NAN;
        if (json_object_get(p, "text")) {
            if (!rbs_rj_get_str(c, p, "text", r->params[i].text, sizeof r->params[i].text))
                return 0;
            if (!r->params[i].text[0]) {
                rbs_rj_enter_key(c, "text");
                return rbs_rj_failm(c, "empty text (use \"value\" for a number)");
            }
        } else if (!rbs_rj_get_num(c, p, "value", &r->params[i].value, 1))
            return 0;
        rbs_rj_leave(c, o2);
    }
    r->n_params = np;
    rbs_rj_leave(c, o1);

    json_t *s = rbs_rj_get_obj(c, v, "samples", &o1);
    if (!s || !rbs_rj_read_obj(c, s, r, rbs_rj_samples, rbs_rj_samples_n) ||
        !rbs_rj_get_rows(c, s, "rows", 5, &r->samples, &r->n_samples, 0))
        return 0;
    size_t o2;
    json_t *rms = rbs_rj_get_obj(c, s, "loo_rms", &o2);
    if (!rms)
        return 0;
    for (int k = 0; k < 3; k++)
        if (!rbs_rj_get_num(c, rms, rbs_rj_vp_keys[k], &r->loo_rms[k], 1))
            return 0;
    rbs_rj_leave(c, o2);
    json_t *mx = rbs_rj_get_obj(c, s, "loo_max", &o2);
    if (!mx)
        return 0;
    for (int k = 0; k < 3; k++)
        if (!rbs_rj_get_num(c, mx, rbs_rj_vp_keys[k], &r->loo_max[k], 1))
            return 0;
    rbs_rj_leave(c, o2);
    rbs_rj_leave(c, o1);
    if (!rbs_rj_get_num(c, v, "seal_shaft_ratio", &r->seal_shaft_ratio, 1))
        return 0;
    char ef[16];
    if (!rbs_rj_get_str(c, v, "e_formula", ef, sizeof ef))
        return 0;
    if (!strcmp(ef, "paper"))
        r->e_formula_paper = 1;
    else if (!strcmp(ef, "childs"))
        r->e_formula_paper = 0;
    else {
        rbs_rj_enter_key(c, "e_formula");
        return rbs_rj_failm(c, "expected \"childs\" or \"paper\"");
    }
    r->seal_notes[0] = '\0';
    if (json_object_get(v, "seal_notes") && !rbs_rj_get_str(c, v, "seal_notes", r->seal_notes, sizeof r->seal_notes))
        return 0;
    r->bearing_description[0] = '\0';
    if (json_object_get(v, "bearing_description") &&
        !rbs_rj_get_str(c, v, "bearing_description", r->bearing_description, sizeof r->bearing_description))
        return 0;
    r->bearing_data_sha256[0] = '\0';
    if (json_object_get(v, "bearing_data_sha256") &&
        !rbs_rj_get_str(c, v, "bearing_data_sha256", r->bearing_data_sha256, sizeof r->bearing_data_sha256))
        return 0;
    if (json_object_get(v, "case") && !rbs_rj_get_str(c, v, "case", r->case_name, sizeof r->case_name))
        return 0;
    if (json_object_get(v, "unbalance")) { /* optional: files written before the unbalance rules have none */
        json_t *u = rbs_rj_get_obj(c, v, "unbalance", &o1);
        if (!u || !rbs_rj_get_str(c, u, "rule", r->unbalance_rule, sizeof r->unbalance_rule) ||
            !rbs_rj_get_num(c, u, "rule_value", &r->unbalance_rule_value, 1) || !rbs_rj_get_num(c, u, "g_mm", &r->unbalance_gmm, 1) ||
            !rbs_rj_get_num(c, u, "api_level_g_mm", &r->unbalance_api_level, 1))
            return 0;
        if (strcmp(r->unbalance_rule, "e1") && strcmp(r->unbalance_rule, "api") && strcmp(r->unbalance_rule, "iso")) {
            rbs_rj_enter_key(c, "rule");
            return rbs_rj_failm(c, "expected \"e1\", \"api\" or \"iso\"");
        }
        if (!(isnan(r->unbalance_gmm) || r->unbalance_gmm >= 0) ||
            !(isnan(r->unbalance_api_level) || r->unbalance_api_level > 0)) {
            rbs_rj_enter_key(c, "g_mm");
            return rbs_rj_failm(c, "expected null or a number >= 0 (the API level > 0)");
        }
        rbs_rj_leave(c, o1);
    }
    rbs_rj_leave(c, o0);
    return 1;
}

static int read_sweep(rd *c, const json_t *root, rbs_results *r)
{
    size_t o0;
    json_t *s = rbs_rj_get_obj(c, root, "sweep", &o0);
    if (!s || !rbs_rj_read_obj(c, s, r, rbs_rj_sweep, rbs_rj_sweep_n))
        return 0;
    if (!(r->start > 0.0 && r->start <= r->stop && r->step > 0.0)) {
        char m[160];
        snprintf(m, sizeof m, "start %g, stop %g, step %g rad/s: need 0 < start <= stop and step > 0", r->start,
                 r->stop, r->step);
        return rbs_rj_failm(c, m);
    }
    r->coastdown = 0; /* absent in files written before coast-downs existed */
    if (json_object_get(s, "coastdown") && !rbs_rj_get_bool(c, s, "coastdown", &r->coastdown))
        return 0;
    /* as run (issue 24); absent in files written before they were recorded: NAN and -1 */
    r->lyap_tolerance = NAN;
    if (json_object_get(s, "lyapunov_tolerance")) {
        if (!rbs_rj_get_num(c, s, "lyapunov_tolerance", &r->lyap_tolerance, 0))
            return 0;
        if (!(r->lyap_tolerance > 0.0 && r->lyap_tolerance <= 1e-3)) {
            rbs_rj_enter_key(c, "lyapunov_tolerance");
            return rbs_rj_failm(c, "allowed 0 < tolerance <= 1e-3");
        }
    }
    r->stiff_method = -1;
    if (json_object_get(s, "stiff_method")) {
        char name[16];
        if (!rbs_rj_get_str(c, s, "stiff_method", name, sizeof name))
            return 0;
        r->stiff_method = rbs_names_parse(RBS_NAMES_STIFF, name);
        if (r->stiff_method < 0) {
            char allowed[64], m[96];
            snprintf(m, sizeof m, "allowed %s", rbs_names_join(RBS_NAMES_STIFF, allowed, sizeof allowed));
            rbs_rj_enter_key(c, "stiff_method");
            return rbs_rj_failm(c, m);
        }
    }
    rbs_rj_leave(c, o0);

    json_t *rep = rbs_rj_get_obj(c, root, "report", &o0);
    if (!rep || !rbs_rj_get_str(c, rep, "template", r->template_name, sizeof r->template_name))
        return 0;
    if (json_object_get(rep, "reference")) {
        if (!rbs_rj_get_str(c, rep, "reference", r->reference, sizeof r->reference))
            return 0;
        if (strcmp(r->reference, "paper-table-2")) {
            rbs_rj_enter_key(c, "reference");
            return rbs_rj_failm(c, "expected \"paper-table-2\"");
        }
    }
    if ((json_object_get(rep, "revision") && !rbs_rj_get_str(c, rep, "revision", r->revision, sizeof r->revision)) ||
        (json_object_get(rep, "prepared") && !rbs_rj_get_str(c, rep, "prepared", r->prepared, sizeof r->prepared)) ||
        (json_object_get(rep, "checked") && !rbs_rj_get_str(c, rep, "checked", r->checked, sizeof r->checked)))
        return 0;
    size_t o1;
    json_t *sp = rbs_rj_get_arr(c, rep, "speeds", &o1);
    if (!sp)
        return 0;
    size_t n = json_array_size(sp);
    if (n > sizeof r->report_speeds / sizeof r->report_speeds[0])
        return rbs_rj_failm(c, "too many report speeds (at most 32)");
    if (!rbs_rj_read_fixed(c, sp, r->report_speeds, n, 0))
        return 0;
    r->n_report_speeds = n;
    rbs_rj_leave(c, o1);
    rbs_rj_leave(c, o0);
    return 1;
}

static int read_timings(rd *c, const json_t *root, rbs_results *r)
{
    size_t o0;
    json_t *t = rbs_rj_get_obj(c, root, "timings", &o0);
    if (!t || !rbs_rj_get_num(c, t, "wall_seconds", &r->wall_seconds, 1) || !rbs_rj_get_unsigned(c, t, "threads", &r->threads) ||
        !rbs_rj_get_unsigned(c, t, "ranks", &r->ranks))
        return 0;
    /* MPI: optional (files written before the MPI driver have none) */
    if (json_object_get(t, "rank_busy_seconds")) {
        size_t n1 = 0, n2 = 0;
        if (!rbs_rj_get_num(c, t, "finish_seconds", &r->finish_seconds, 1) ||
            !rbs_rj_get_vec(c, t, "rank_busy_seconds", &r->rank_busy, &n1, 0) ||
            !rbs_rj_get_vec(c, t, "rank_cpu_seconds", &r->rank_cpu, &n2, 0))
            return 0;
        if (n1 != n2)
            return rbs_rj_failm(c, "rank_busy_seconds and rank_cpu_seconds differ in length");
        r->n_rank_busy = n1;
    }
    if (json_object_get(t, "table_cache")) { /* optional: only a sweep with a coefficient-table cache */
        size_t oc;
        unsigned long long tb, hi;
        json_t *tc = rbs_rj_get_obj(c, t, "table_cache", &oc);
        if (!tc || !rbs_rj_get_uint(c, tc, "tables", ULONG_MAX, &tb) || !rbs_rj_get_uint(c, tc, "hits", ULONG_MAX, &hi))
            return 0;
        r->cache_tables = (unsigned long)tb;
        r->cache_hits = (unsigned long)hi;
        rbs_rj_leave(c, oc);
    }
    rbs_method_result *ms[RBS_MAX_METHODS];
    const size_t nm = rbs_rj_ranked(r, ms);
    for (size_t k = 0; k < nm; k++) {
        rbs_method_result *m = ms[k];
        size_t o1;
        json_t *x = rbs_rj_get_obj(c, t, m->name, &o1);
        unsigned long long ev;
        if (!x || !rbs_rj_get_num(c, x, "wall_seconds", &m->wall_seconds, 1) ||
            !rbs_rj_get_num(c, x, "cpu_seconds", &m->cpu_seconds, 1) || !rbs_rj_get_uint(c, x, "rhs_evals", ULONG_MAX, &ev))
            return 0;
        m->rhs_evals = (unsigned long)ev;
        if (m->floquet.computed && json_object_get(x, "floquet")) {
            size_t o2;
            json_t *fq = rbs_rj_get_obj(c, x, "floquet", &o2);
            if (!fq || !rbs_rj_get_num(c, fq, "cpu_seconds", &m->floquet.cpu_seconds, 1))
                return 0;
            if (json_object_get(fq, "lyapunov_evaluations")) { /* optional: files before issue 24's bench */
                unsigned long long lv;
                if (!rbs_rj_get_uint(c, fq, "lyapunov_evaluations", ULONG_MAX, &lv))
                    return 0;
                m->floquet.lyap_nfev = (unsigned long)lv;
            }
            rbs_rj_leave(c, o2);
        }
        rbs_rj_leave(c, o1);
    }
    rbs_rj_leave(c, o0);
    return 1;
}

/* One element of a field from v (its path entered); on failure the path stays for the message. */
static int read_value(rd *c, const json_t *v, void *rec, const rbs_field *f, size_t k)
{
    switch (f->type) {
    case RBS_FT_REAL:
    case RBS_FT_REAL_OPT:
    case RBS_FT_REAL_REQ:
        return rbs_rj_as_num(c, v, rbs_rj_field_at(rec, f, k, sizeof(double)), f->type != RBS_FT_REAL_REQ);
    case RBS_FT_UINT:
    case RBS_FT_COUNT: {
        unsigned long long u;
        if (!rbs_rj_as_uint(c, v, f->type == RBS_FT_UINT ? UINT_MAX : 1000000u, &u))
            return 0;
        if (f->type == RBS_FT_UINT) {
            const unsigned x = (unsigned)u;
            memcpy(rbs_rj_field_at(rec, f, k, sizeof x), &x, sizeof x);
        } else {
            const int x = (int)u;
            memcpy(rbs_rj_field_at(rec, f, k, sizeof x), &x, sizeof x);
        }
        return 1;
    }
    default: {
        char name[32], allowed[160];
        if (!rbs_rj_as_str(c, v, name, sizeof name))
            return 0;
        const int x = rbs_names_parse(rbs_rj_names_of(f->type), name);
        if (x < 0) {
            char m[200];
            snprintf(m, sizeof m, "expected one of %s", rbs_names_join(rbs_rj_names_of(f->type), allowed, sizeof allowed));
            return rbs_rj_failm(c, m);
        }
        memcpy(rbs_rj_field_at(rec, f, k, sizeof x), &x, sizeof x);
        return 1;
    }
    }
}

/* The rows of a field table from obj (the inverse of put_fields); rows without a JSON key are left. */
static int read_fields(rd *c, const json_t *obj, void *rec, const rbs_field *fs, size_t nf)
{
    for (size_t i = 0; i < nf; i++) {
        const rbs_field *f = &fs[i];
        if (!f->json)
            continue;
        size_t old;
        if (f->type == RBS_FT_REAL_OPT && !json_object_get(obj, f->json)) {
            /* a field newer than the file: NaN for every element */
            for (size_t k = 0; k < f->n; k++) {
                const double nan = NAN;
                memcpy(rbs_rj_field_at(rec, f, k, sizeof nan), &nan, sizeof nan);
            }
            continue;
        }
        if (!f->keys) {
            const json_t *v = rbs_rj_field(c, obj, f->json, &old);
            if (!read_value(c, v, rec, f, 0))
                return 0;
        } else if (!f->keys[0]) {
            const json_t *a = rbs_rj_field(c, obj, f->json, &old);
            if (!a || !json_is_array(a))
                return rbs_rj_failv(c, "an array", a);
            if (json_array_size(a) != f->n) {
                char m[96];
                snprintf(m, sizeof m, "expected %zu numbers, found %zu", f->n, json_array_size(a));
                return rbs_rj_failm(c, m);
            }
            for (size_t k = 0; k < f->n; k++) {
                size_t o = rbs_rj_enter_index(c, k);
                if (!read_value(c, json_array_get(a, k), rec, f, k))
                    return 0;
                rbs_rj_leave(c, o);
            }
        } else {
            const json_t *g = rbs_rj_get_obj(c, obj, f->json, &old);
            if (!g)
                return 0;
            for (size_t k = 0; k < f->n; k++) {
                size_t o;
                if (!read_value(c, rbs_rj_field(c, g, f->keys[k], &o), rec, f, k))
                    return 0;
                rbs_rj_leave(c, o);
            }
        }
        rbs_rj_leave(c, old);
    }
    return 1;
}

/* A Floquet status name into *out ("none" only with the period-n orbit beside it, see put_floquet_speed). */
static int read_floq_status(rd *c, const char *st, unsigned *out)
{
    for (unsigned k = 0; k < 3; k++)
        if (!strcmp(st, rbs_rj_floq_status[k])) {
            *out = k;
            return 1;
        }
    rbs_rj_enter_key(c, "status");
    return rbs_rj_failm(c, "expected \"none\", \"converged\" or \"failed\"");
}

/* floquet.period_n_orbit (optional) */
static int read_floquet_pn(rd *c, const json_t *f, rbs_speed_result *s)
{
    size_t old;
    json_t *g = rbs_rj_get_obj(c, f, "period_n_orbit", &old);
    char st[16];
    int distinct = 0;
    if (!g || !rbs_rj_get_str(c, g, "status", st, sizeof st) || !read_floq_status(c, st, &s->floquet_pn_status) ||
        !rbs_rj_read_obj(c, g, s, rbs_rj_floq_pn, rbs_rj_floq_pn_n) || !rbs_rj_get_bool(c, g, "distinct_from_period1", &distinct))
        return 0;
    if (distinct != (s->floquet_pn_p1_residual > RBS_FLOQ_PN_DISTINCT)) { /* derived from residual_period1 */
        rbs_rj_enter_key(c, "distinct_from_period1");
        return rbs_rj_failm(c, "disagrees with residual_period1 (distinct above 1e-6)");
    }
    if (s->floquet_pn_period < 2 || s->floquet_pn_period > 4) {
        rbs_rj_enter_key(c, "period");
        return rbs_rj_failm(c, "expected 2 .. 4");
    }
    rbs_rj_leave(c, old);
    return 1;
}

/* A speed's "floquet" object (optional: files without the Floquet analysis have none). */
static int read_floquet_speed(rd *c, const json_t *o, rbs_speed_result *s)
{
    rbs_results_floquet_clear(s);
    s->floquet_pn_status = RBS_FLOQ_NONE;
    if (!json_object_get(o, "floquet"))
        return 1;
    size_t old;
    json_t *f = rbs_rj_get_obj(c, o, "floquet", &old);
    if (!f)
        return 0;
    char st[16];
    if (!rbs_rj_get_str(c, f, "status", st, sizeof st))
        return 0;
    if (!read_floq_status(c, st, &s->floquet_status) || !rbs_rj_read_obj(c, f, s, rbs_rj_floq_speed, rbs_rj_floq_speed_n))
        return 0;
    if (json_object_get(f, "period_n_orbit") && !read_floquet_pn(c, f, s))
        return 0;
    rbs_rj_leave(c, old);
    return 1;
}

/* methods.<m>.synchronous_stability_loss (optional, as above). */
static int read_floquet_event(rd *c, const json_t *o, rbs_method_result *m)
{
    rbs_floquet_event *F = &m->floquet;
    rbs_floquet_event_clear(F);
    const char *key = rbs_event_key(RBS_EV_SYNC_LOSS);
    if (!json_object_get(o, key))
        return 1;
    size_t old;
    json_t *e = rbs_rj_get_obj(c, o, key, &old);
    if (!e)
        return 0;
    F->computed = 1;
    if (!rbs_rj_read_obj(c, e, F, rbs_rj_floq_event, rbs_rj_floq_event_n) ||
        !rbs_rj_read_obj_array(c, e, "crossings", F->crossings, RBS_FLOQ_MAX_CROSSINGS, sizeof F->crossings[0], rbs_rj_floq_crossing,
                        rbs_rj_floq_crossing_n, &F->n_crossings, "too many crossings (at most 8)"))
        return 0;
    if (json_object_get(e, "hysteresis")) { /* optional (files before issue 22 have none) */
        size_t o2;
        json_t *h = rbs_rj_get_obj(c, e, "hysteresis", &o2);
        if (!h || !rbs_rj_read_obj(c, h, F, rbs_rj_floq_hyst, rbs_rj_floq_hyst_n))
            return 0;
        if (json_object_get(h, "located_return")) { /* optional: only a located subcritical return */
            size_t o3;
            json_t *lr = rbs_rj_get_obj(c, h, "located_return", &o3);
            if (!lr || !rbs_rj_read_obj(c, lr, F, rbs_rj_floq_return, rbs_rj_floq_return_n))
                return 0;
            rbs_rj_leave(c, o3);
        }
        rbs_rj_leave(c, o2);
    }
    if (json_object_get(e, "criticality_fit")) {
        size_t o2;
        json_t *h = rbs_rj_get_obj(c, e, "criticality_fit", &o2);
        if (!h || !rbs_rj_read_obj(c, h, F, rbs_rj_floq_fit, rbs_rj_floq_fit_n))
            return 0;
        rbs_rj_leave(c, o2);
    }
    if (json_object_get(e, "tolerance_check")) { /* optional (files before it have none: tol_a stays 0) */
        size_t o2;
        json_t *tc = rbs_rj_get_obj(c, e, "tolerance_check", &o2);
        if (!tc || !rbs_rj_read_obj(c, tc, F, rbs_rj_floq_tolcheck, rbs_rj_floq_tolcheck_n))
            return 0;
        if (!(F->tol_a > 0.0) || !(F->tol_b > 0.0)) {
            rbs_rj_enter_key(c, "tol_a");
            return rbs_rj_failm(c, "tolerances must be > 0");
        }
        rbs_rj_leave(c, o2);
    }
    rbs_rj_leave(c, old);
    return 1;
}

static int read_speed(rd *c, const json_t *o, rbs_speed_result *s)
{
    if (!json_is_object(o))
        return rbs_rj_failv(c, "an object", o);
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    if (!read_fields(c, o, s, fs, nf))
        return 0;
    if (!rbs_rj_get_bulk(c, o, "poincare", RBS_NPC, &s->poincare, &s->n_poincare, 1))
        return 0;
    size_t n1 = 0, n2 = 0;
    if (!rbs_rj_get_bulk(c, o, "spectrum_y1", 0, &s->spectrum_y1, &n1, 1) ||
        !rbs_rj_get_bulk(c, o, "spectrum_y2", 0, &s->spectrum_y2, &n2, 1))
        return 0;
    if (n1 != n2) {
        rbs_rj_enter_key(c, "spectrum_y2");
        char m[96];
        snprintf(m, sizeof m, "%zu bins, but spectrum_y1 has %zu", n2, n1);
        return rbs_rj_failm(c, m);
    }
    s->n_spectrum = n1;
    /* full spectra (issue 23; optional: results written before have none) */
    if (json_object_get(o, "full_spectrum_disk") || json_object_get(o, "full_spectrum_journal")) {
        size_t f1 = 0, f2 = 0;
        if (!rbs_rj_get_bulk(c, o, "full_spectrum_disk", 0, &s->fullspec_disk, &f1, 1) ||
            !rbs_rj_get_bulk(c, o, "full_spectrum_journal", 0, &s->fullspec_journal, &f2, 1))
            return 0;
        if (f1 != f2 || (!c->skip_bulk && n1 && f1 != 2 * n1 - 1)) {
            rbs_rj_enter_key(c, "full_spectrum_journal");
            char m[128];
            snprintf(m, sizeof m, "%zu bins and full_spectrum_disk %zu: both must be 2 x %zu - 1", f2, f1, n1);
            return rbs_rj_failm(c, m);
        }
        s->n_fullspec = f1;
    }
    if (!rbs_rj_check_speed_values(c, s))
        return 0;
    return read_floquet_speed(c, o, s);
}

/* methods.<m>.periodic_windows and threshold_sensitivity (put_annotations; optional: without them the
 * method reads as not annotated). Speeds inside the sweep, 1 <= period <= period_max, start <= stop. */
static int read_annotations(rd *c, const json_t *o, rbs_method_result *m)
{
    m->annotated = 0;
    m->n_windows = 0;
    memset(m->sensitivity, 0, sizeof m->sensitivity);
    if (!json_object_get(o, "periodic_windows"))
        return 1;
    json_t *sens = NULL;
    size_t os = 0;
    for (int k = -1; k < 2; k++) {
        rbs_threshold_case *T = k >= 0 ? &m->sensitivity[k] : NULL;
        const json_t *par = o;
        size_t ot = 0;
        if (k == 0 && !(sens = rbs_rj_get_obj(c, o, "threshold_sensitivity", &os)))
            return 0;
        if (T) {
            json_t *t = rbs_rj_get_obj(c, sens, rbs_rj_sens_case[k], &ot);
            if (!t || !rbs_rj_get_num(c, t, "threshold", &T->threshold, 1))
                return 0;
            for (int e = 0; e < RBS_NEVENTS; e++)
                T->events[e] = NAN;
            for (int e = 0; e < 4; e++) {
                const char *key = e < 3 ? rbs_event_key(rbs_rj_sens_events[e]) : "coastdown_return_speed";
                double *v = e < 3 ? &T->events[rbs_rj_sens_events[e]] : &T->coastdown_return;
                if (!rbs_rj_get_num(c, t, key, v, 1))
                    return 0;
                const size_t oe = rbs_rj_enter_key(c, key);
                if (!rbs_rj_check_in_sweep(c, *v))
                    return 0;
                rbs_rj_leave(c, oe);
            }
            par = t;
        }
        size_t oa;
        json_t *arr = rbs_rj_get_arr(c, par, "periodic_windows", &oa);
        if (!arr)
            return 0;
        const size_t nw = json_array_size(arr);
        if (nw > RBS_MAX_WINDOWS)
            return rbs_rj_failm(c, "too many windows (at most 16)");
        rbs_periodic_window *W = T ? T->windows : m->windows;
        for (size_t i = 0; i < nw; i++) {
            const size_t oi = rbs_rj_enter_index(c, i);
            json_t *x = json_array_get(arr, i);
            rbs_periodic_window *w = &W[i];
            unsigned p, pm;
            memset(w, 0, sizeof *w);
            if (!json_is_object(x))
                return rbs_rj_failv(c, "an object", x);
            if (!rbs_rj_get_num(c, x, "start", &w->start, 0) || !rbs_rj_get_num(c, x, "stop", &w->stop, 0) ||
                !rbs_rj_get_unsigned(c, x, "period", &p) || !rbs_rj_get_unsigned(c, x, "period_max", &pm) ||
                !rbs_rj_get_unsigned(c, x, "speeds", &w->n_speeds))
                return 0;
            if (!rbs_rj_check_in_sweep(c, w->start) || !rbs_rj_check_in_sweep(c, w->stop))
                return 0;
            if (!(w->start <= w->stop) || p < 1 || pm < p || pm > 64)
                return rbs_rj_failm(c, "expected start <= stop and 1 <= period <= period_max <= 64");
            w->period = (int)p;
            w->period_max = (int)pm;
            w->line_order = w->line_amp = w->below = w->above = w->spread_below = w->spread_above = NAN;
            w->return_max = NAN;
            if (!T && (!rbs_rj_get_num(c, x, "below", &w->below, 1) || !rbs_rj_get_num(c, x, "above", &w->above, 1) ||
                       !rbs_rj_get_num(c, x, "spread_below", &w->spread_below, 1) ||
                       !rbs_rj_get_num(c, x, "spread_above", &w->spread_above, 1) ||
                       !rbs_rj_get_num(c, x, "return_max", &w->return_max, 1) ||
                       !rbs_rj_get_unsigned(c, x, "distinct_points", &w->distinct) ||
                       !rbs_rj_get_num(c, x, "line_order", &w->line_order, 1) ||
                       !rbs_rj_get_num(c, x, "line_amplitude", &w->line_amp, 1)))
                return 0;
            rbs_rj_leave(c, oi);
        }
        rbs_rj_leave(c, oa);
        if (T) {
            T->n_windows = nw;
            rbs_rj_leave(c, ot);
        } else
            m->n_windows = nw;
    }
    rbs_rj_leave(c, os);
    m->annotated = 1;
    return 1;
}

static int read_method(rd *c, const json_t *o, rbs_results *r, rbs_method_result *m)
{
    const int method = m->method;
    if (!json_is_object(o))
        return rbs_rj_failv(c, "an object", o);
    size_t old;
    json_t *ev = rbs_rj_get_obj(c, o, "events", &old);
    if (!ev)
        return 0;
    char key[64];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        rbs_event *E = &m->events[e];
        if (!rbs_rj_get_num(c, ev, rbs_event_key(e), &E->value, 1))
            return 0;
        size_t oe = rbs_rj_enter_key(c, rbs_event_key(e));
        if (!rbs_rj_check_in_sweep(c, E->value))
            return 0;
        rbs_rj_leave(c, oe);
        E->reason[0] = '\0';
        if (!isfinite(E->value)) {
            snprintf(key, sizeof key, "%s_reason", rbs_event_key(e));
            if (!rbs_rj_get_str(c, ev, key, E->reason, sizeof E->reason))
                return 0;
        }
        snprintf(key, sizeof key, "%s_rule", rbs_event_key(e));
        if (!rbs_rj_get_str(c, ev, key, E->rule, sizeof E->rule))
            return 0;
        snprintf(key, sizeof key, "%s_evidence", rbs_event_key(e));
        if (!rbs_rj_get_str(c, ev, key, E->evidence, sizeof E->evidence))
            return 0;
    }
    rbs_rj_leave(c, old);
    if (!read_floquet_event(c, o, m))
        return 0;

    json_t *sp = rbs_rj_get_arr(c, o, "speeds", &old);
    if (!sp)
        return 0;
    size_t n = json_array_size(sp);
    rbs_error e2 = RBS_ERROR_INIT;
    if (rbs_results_alloc_method(r, method, n, &e2) != RBS_OK)
        return rbs_rj_failm(c, e2.msg);
    rbs_rj_leave(c, old);
    /* the method's fields after the allocation (which resets them to NaN) */
    size_t nf;
    const rbs_field *fs = rbs_method_fields(&nf);
    if (!read_fields(c, o, m, fs, nf) || !rbs_rj_check_method_values(c, m) || !read_annotations(c, o, m))
        return 0;
    sp = rbs_rj_get_arr(c, o, "speeds", &old);
    for (size_t i = 0; i < n; i++) {
        size_t oi = rbs_rj_enter_index(c, i);
        if (!read_speed(c, json_array_get(sp, i), &m->speeds[i]))
            return 0;
        rbs_rj_leave(c, oi);
    }
    if (!rbs_rj_check_order(c, m->speeds, n, 0))
        return 0;
    rbs_rj_leave(c, old);

    json_t *md = rbs_rj_get_arr(c, o, "modes", &old);
    if (!md)
        return 0;
    size_t nm = json_array_size(md);
    if (nm == 0) {
        free(m->modes);
        m->modes = NULL;
    } else if (nm != n) {
        char msg[128];
        snprintf(msg, sizeof msg, "%zu entries, expected one per speed (%zu) or none", nm, n);
        return rbs_rj_failm(c, msg);
    }
    for (size_t i = 0; i < nm; i++) {
        size_t oi = rbs_rj_enter_index(c, i);
        json_t *x = json_array_get(md, i);
        rbs_modes *M = &m->modes[i];
        if (!json_is_object(x))
            return rbs_rj_failv(c, "an object", x);
        if (!rbs_rj_get_num(c, x, "speed", &M->speed, 1) || !rbs_rj_get_num(c, x, "max_re", &M->max_re, 1))
            return 0;
        size_t o2;
        json_t *wd = rbs_rj_get_arr(c, x, "wd", &o2);
        if (!wd)
            return 0;
        size_t k = json_array_size(wd);
        if (k > 6)
            return rbs_rj_failm(c, "more than 6 modes");
        if (!rbs_rj_read_fixed(c, wd, M->wd, k, 1))
            return 0;
        rbs_rj_leave(c, o2);
        json_t *ld = rbs_rj_get_arr(c, x, "logdec", &o2);
        if (!ld)
            return 0;
        if (json_array_size(ld) != k) {
            char msg[96];
            snprintf(msg, sizeof msg, "%zu values, but wd has %zu", json_array_size(ld), k);
            return rbs_rj_failm(c, msg);
        }
        if (!rbs_rj_read_fixed(c, ld, M->logdec, k, 1))
            return 0;
        rbs_rj_leave(c, o2);
        M->n = k;
        json_t *eq = rbs_rj_field(c, x, "equilibrium", &o2);
        if (!rbs_rj_read_fixed(c, eq, M->equilibrium, 4, 1))
            return 0;
        rbs_rj_leave(c, o2);
        rbs_rj_leave(c, oi);
    }
    rbs_rj_leave(c, old);

    json_t *hs = rbs_rj_get_arr(c, o, "histories", &old);
    if (!hs)
        return 0;
    size_t nh = json_array_size(hs);
    if (rbs_results_alloc_hist(r, method, nh, &e2) != RBS_OK)
        return rbs_rj_failm(c, e2.msg);
    for (size_t i = 0; i < nh; i++) {
        size_t oi = rbs_rj_enter_index(c, i);
        json_t *x = json_array_get(hs, i);
        rbs_history *H = &m->hist[i];
        if (!json_is_object(x))
            return rbs_rj_failv(c, "an object", x);
        if (!rbs_rj_get_num(c, x, "speed", &H->speed, 0) || !rbs_rj_get_unsigned(c, x, "samples_per_rev", &H->spr) ||
            !rbs_rj_get_unsigned(c, x, "rev0", &H->rev0) || !rbs_rj_get_bulk(c, x, "data", RBS_NPC, &H->data, &H->n, 1))
            return 0;
        if (H->spr == 0 && H->n > 0) {
            rbs_rj_enter_key(c, "samples_per_rev");
            return rbs_rj_failm(c, "must be positive when data is present");
        }
        rbs_rj_leave(c, oi);
    }
    rbs_rj_leave(c, old);

    /* the coast-down branch (optional: files without coast-down, or older files, have none) */
    if (json_object_get(o, "coastdown")) {
        json_t *cd = rbs_rj_get_obj(c, o, "coastdown", &old);
        if (!cd)
            return 0;
        size_t o2;
        json_t *cs = rbs_rj_get_arr(c, cd, "speeds", &o2);
        if (!cs)
            return 0;
        const size_t nc = json_array_size(cs);
        if (nc > n) {
            char msg[128];
            snprintf(msg, sizeof msg, "%zu speeds, more than the run-up's %zu", nc, n);
            return rbs_rj_failm(c, msg);
        }
        if (rbs_results_alloc_coast(r, method, n, &e2) != RBS_OK)
            return rbs_rj_failm(c, e2.msg);
        for (size_t i = 0; i < nc; i++) {
            size_t oi = rbs_rj_enter_index(c, i);
            if (!read_speed(c, json_array_get(cs, i), &m->coast[i]))
                return 0;
            rbs_rj_leave(c, oi);
        }
        m->n_coast = nc;
        if (!rbs_rj_check_order(c, m->coast, nc, 1))
            return 0;
        rbs_rj_leave(c, o2);
        rbs_rj_leave(c, old);
    }
    return 1;
}

static int read_root(rd *c, const json_t *root, rbs_results *r)
{
    if (!json_is_object(root))
        return rbs_rj_failv(c, "an object", root);
    if (!rbs_rj_get_str(c, root, "tool_version", r->tool_version, sizeof r->tool_version) || !read_variant(c, root, r) ||
        !read_sweep(c, root, r))
        return 0;
    size_t old;
    json_t *ms = rbs_rj_get_obj(c, root, "methods", &old);
    if (!ms)
        return 0;
    /* the list of methods: those the file's methods object names (issue 19), one or more */
    int all[RBS_NMETHODS], ids[RBS_MAX_METHODS];
    const size_t na = rbs_method_ids_ranked(all, RBS_NMETHODS);
    size_t n = 0;
    for (size_t k = 0; k < na; k++)
        if (json_object_get(ms, rbs_method_name(all[k])) && n < RBS_MAX_METHODS)
            ids[n++] = all[k];
    if (!n)
        return rbs_rj_failm(c, "neither \"vp\" nor \"traditional\" present");
    rbs_error e2 = RBS_ERROR_INIT;
    if (rbs_results_set_methods(r, ids, n, &e2) != RBS_OK)
        return rbs_rj_failm(c, e2.msg);
    /* read in report order (the file's), each marked present by its allocation */
    for (size_t k = 0; k < n; k++) {
        rbs_method_result *m = &r->methods[0];
        for (size_t j = 0; j < r->n_methods; j++)
            if (r->methods[j].method == ids[k])
                m = &r->methods[j];
        size_t o1 = rbs_rj_enter_key(c, m->name);
        if (!read_method(c, json_object_get(ms, m->name), r, m))
            return 0;
        rbs_rj_leave(c, o1);
    }
    rbs_rj_leave(c, old);
    if (!rbs_rj_read_verdict(c, root, r))
        return 0;
    /* timings last: it has one entry per method present */
    return read_timings(c, root, r);
}

/* The "sidecar" object: which file, its format and version, byte length and SHA-256; with the sidecar's
 * bytes given, they must match (and its header). Without the object: the inline form. */
static int read_sidecar(rd *c, const json_t *root)
{
    const json_t *sc = json_object_get(root, "sidecar");
    if (!sc)
        return 1;
    size_t o0;
    sc = rbs_rj_get_obj(c, root, "sidecar", &o0);
    if (!sc)
        return 0;
    sidecar_rec h;
    if (!rbs_rj_read_obj(c, sc, &h, rbs_rj_sidecar_head, rbs_rj_sidecar_head_n) ||
        !rbs_rj_read_obj(c, sc, &h, rbs_rj_sidecar_tail, rbs_rj_sidecar_tail_n))
        return 0;
    const char *file = h.file, *format = h.format, *hex = h.sha256;
    const unsigned version = h.version;
    const unsigned long long bytes = h.bytes;
    char m[320];
    if (!rbs_rj_plain_name(file)) {
        rbs_rj_enter_key(c, "file");
        return rbs_rj_failm(c, "must be a plain file name (the sidecar lies beside results.json)");
    }
    if (strcmp(format, rbs_rj_sidecar_format)) {
        rbs_rj_enter_key(c, "format");
        snprintf(m, sizeof m, "\"%.60s\": expected \"%s\"", format, rbs_rj_sidecar_format);
        return rbs_rj_failm(c, m);
    }
    if (version != RBS_RESULTS_SIDECAR_VERSION) {
        rbs_rj_enter_key(c, "version");
        snprintf(m, sizeof m, "%u: this reader knows version %d", version, RBS_RESULTS_SIDECAR_VERSION);
        return rbs_rj_failm(c, m);
    }
    if (strlen(hex) != 64 || strspn(hex, "0123456789abcdef") != 64) {
        rbs_rj_enter_key(c, "sha256");
        return rbs_rj_failm(c, "expected 64 lower-case hexadecimal digits");
    }
    c->has_sidecar = 1;
    if (c->skip_bulk) {
        rbs_rj_leave(c, o0);
        return 1;
    }
    if (!c->bin) {
        snprintf(m, sizeof m, "names the sidecar %s: read results.json with rbs_results_read (from its folder)", file);
        return rbs_rj_failm(c, m);
    }
    if (c->blen != bytes) {
        rbs_rj_enter_key(c, "bytes");
        snprintf(m, sizeof m, "%s is %zu bytes, results.json records %llu: the two files are not from one write", file,
                 c->blen, bytes);
        return rbs_rj_failm(c, m);
    }
    char got[65];
    rbs_error e2 = RBS_ERROR_INIT;
    if (rbs_hash_buffer(c->bin, c->blen, got, &e2) != RBS_OK)
        return rbs_rj_failm(c, e2.msg);
    if (strcmp(got, hex)) {
        rbs_rj_enter_key(c, "sha256");
        snprintf(m, sizeof m, "%s has SHA-256 %s, results.json records %s: the two files are not from one write", file,
                 got, hex);
        return rbs_rj_failm(c, m);
    }
    if (c->blen < RBS_RESULTS_SIDECAR_HEADER || memcmp(c->bin, rbs_rj_sidecar_magic, sizeof rbs_rj_sidecar_magic) ||
        c->bin[8] != RBS_RESULTS_SIDECAR_VERSION || c->bin[9] || c->bin[10] || c->bin[11]) {
        snprintf(m, sizeof m, "%s: not a version %d sidecar (header)", file, RBS_RESULTS_SIDECAR_VERSION);
        return rbs_rj_failm(c, m);
    }
    rbs_rj_leave(c, o0);
    return 1;
}

/* The walk over a loaded tree (takes the reference of root). */
static int parse_tree(rbs_results **out, json_t *root, const void *bin, size_t bin_len, int flags, const char *name,
                      rbs_error *err)
{
    rbs_results *r = NULL;
    int st = rbs_results_new(&r, err);
    if (st != RBS_OK) {
        json_decref(root);
        return st;
    }
    rd c = {.name = name, .err = err, .st = RBS_OK, .bin = bin, .blen = bin ? bin_len : 0,
            .skip_bulk = !!(flags & RBS_RESULTS_SKIP_BULK), .r = r};
    c.path[0] = '\0';
    if (json_is_object(root) && !read_sidecar(&c, root) && c.st == RBS_OK)
        c.st = rbs_error_set(err, RBS_EPARSE, "%s: invalid results", name);
    if (c.st == RBS_OK && !read_root(&c, root, r) && c.st == RBS_OK)
        c.st = rbs_error_set(err, RBS_EPARSE, "%s: invalid results", name);
    json_decref(root);
    if (c.st != RBS_OK) {
        rbs_results_free(r);
        return c.st;
    }
    *out = r;
    return RBS_OK;
}

static json_t *load_json(const char *buf, size_t len, const char *name, rbs_error *err)
{
    json_error_t je;
    json_t *root = json_loadb(buf ? buf : "", len, JSON_REJECT_DUPLICATES, &je);
    if (!root)
        rbs_error_set(err, RBS_EPARSE, "%s:%d:%d: malformed JSON: %s", name, je.line, je.column, je.text);
    return root;
}

int rbs_results_parse_bulk(rbs_results **out, const char *buf, size_t len, const void *bin, size_t bin_len,
                           int flags, const char *name, rbs_error *err)
{
    if (!out || (!buf && len))
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_parse: bad argument");
    *out = NULL;
    if (!name)
        name = "results.json";
    json_t *root = load_json(buf, len, name, err);
    if (!root)
        return RBS_EPARSE;
    return parse_tree(out, root, bin, bin_len, flags, name, err);
}

int rbs_results_parse(rbs_results **out, const char *buf, size_t len, const char *name, rbs_error *err)
{
    return rbs_results_parse_bulk(out, buf, len, NULL, 0, 0, name, err);
}

int rbs_results_read_flags(rbs_results **out, const char *path, int flags, rbs_error *err)
{
    if (!out || !path)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_read: bad argument");
    *out = NULL;
    char *buf = NULL;
    size_t n = 0;
    /* results of very long sweeps are large: up to 4 GiB (the io helper names the path and the cause:
     * a folder, a size over the limit, a read error) */
    int st = rbs_file_read(path, (size_t)1 << 32, &buf, &n, err);
    if (st != RBS_OK)
        return st;
    json_t *root = load_json(buf, n, path, err);
    free(buf);
    if (!root)
        return RBS_EPARSE;
    /* the sidecar named by the file, from the same folder (a bad name is reported by the walk) */
    char *bin = NULL;
    size_t bl = 0;
    const json_t *sc = json_object_get(root, "sidecar");
    const char *file = sc ? json_string_value(json_object_get(sc, "file")) : NULL;
    if (file && rbs_rj_plain_name(file) && !(flags & RBS_RESULTS_SKIP_BULK)) {
        const char *slash = strrchr(path, '/');
        char bp[RBS_FILE_PATH_MAX + 256];
        snprintf(bp, sizeof bp, "%.*s%s", slash ? (int)(slash - path + 1) : 0, path, file);
        rbs_error e2 = RBS_ERROR_INIT;
        st = rbs_file_read(bp, (size_t)1 << 34, &bin, &bl, &e2);
        if (st != RBS_OK) {
            json_decref(root);
            return rbs_error_set(err, st, "%s: sidecar.file: %s (the sidecar with the arrays must lie beside it)",
                                 path, e2.msg);
        }
    }
    st = parse_tree(out, root, bin, bl, flags, path, err);
    free(bin);
    return st;
}

int rbs_results_read(rbs_results **out, const char *path, rbs_error *err)
{
    return rbs_results_read_flags(out, path, 0, err);
}

