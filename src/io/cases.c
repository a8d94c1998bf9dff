/* cases.c — the review-case matrix of a variant (doc/method.md §8.1) and its file cases.json.
 *
 * A pump is judged over the cases it meets in service (API 610 Annex I practice: as-new and worn
 * clearances, the bearing tolerance band, hot and cold oil): the design verdict of a method passes only if
 * every case passes; the case that decides it is named (the failing case with the least headroom, or, when
 * all pass, the case closest to failing). cases.json is written with jansson, atomically (src/io/file.c). */
#include "rbs/cases.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/file.h"

int rbs_cases_design_verdict(const rbs_case_row *rows, size_t n, int method, int *governing)
{
    int any_fail = 0, any_none = 0, gov = -1;
    double worst = INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (rows[i].informative)
            continue;
        const int v = rows[i].ok ? rows[i].verdict[method] : -1;
        if (v < 0) {
            any_none = 1;
            continue;
        }
        const double h = isnan(rows[i].headroom[method]) ? INFINITY : rows[i].headroom[method];
        /* a failing case governs over every passing one, then the least headroom */
        const int better = gov < 0 || (v == 0 && rows[gov].verdict[method] != 0) ||
                           (v == rows[gov].verdict[method] && h < worst);
        if (better) {
            gov = (int)i;
            worst = h;
        }
        any_fail |= v == 0;
    }
    if (governing)
        *governing = gov;
    return any_fail ? 0 : any_none || gov < 0 ? -1 : 1;
}

/* ---- comparison ---- */

static const char *vword(int v)
{
    return v > 0 ? "pass" : v == 0 ? "fail" : "no verdict";
}

int rbs_cases_compare(const rbs_case_row *cur, size_t n_cur, const rbs_case_row *base, size_t n_base,
                      const char *label, char **text, size_t *n_reg, rbs_error *err)
{
    size_t cap = 4096, len = 0, reg = 0;
    char *t = malloc(cap);
    if (!t)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory comparing cases");
    t[0] = '\0';
#define ADD(...)                                                                                                  \
    do {                                                                                                          \
        int k_ = snprintf(t + len, cap - len, __VA_ARGS__);                                                      \
        while (k_ >= 0 && (size_t)k_ >= cap - len) {                                                              \
            char *nt = realloc(t, cap * 2);                                                                       \
            if (!nt) {                                                                                            \
                free(t);                                                                                          \
                return rbs_error_set(err, RBS_ENOMEM, "out of memory comparing cases");                           \
            }                                                                                                     \
            t = nt;                                                                                               \
            cap *= 2;                                                                                             \
            k_ = snprintf(t + len, cap - len, __VA_ARGS__);                                                      \
        }                                                                                                         \
        len += (size_t)k_;                                                                                        \
    } while (0)
    int ids[RBS_NMETHODS];
    const size_t nm = rbs_method_ids_ranked(ids, RBS_NMETHODS); /* report order: VP first */
    for (size_t k = 0; k < nm; k++) {
        const int m = ids[k];
        const char *mn = rbs_method_name(m);
        int gc, gb;
        const int dc = rbs_cases_design_verdict(cur, n_cur, m, &gc), db = rbs_cases_design_verdict(base, n_base, m, &gb);
        if (dc != db) {
            const int r = db == 1;
            reg += (size_t)r;
            ADD("%s: %s design verdict over the cases: %s -> %s%s\n", label, mn, vword(db), vword(dc),
                r ? ": design verdict regression" : "");
        }
        for (size_t i = 0; i < n_base; i++) {
            const rbs_case_row *b = &base[i];
            const rbs_case_row *c = NULL;
            for (size_t j = 0; j < n_cur && !c; j++)
                if (!strcmp(cur[j].c.name, b->c.name))
                    c = &cur[j];
            if (!c) {
                if (k == 0) { /* once per case, not per method */
                    const int r = !b->informative;
                    reg += (size_t)r;
                    ADD("%s: case %s: in the baseline, not now%s\n", label, b->c.name, r ? ": case regression" : "");
                }
                continue;
            }
            const int vb = b->ok ? b->verdict[m] : -1, vc = c->ok ? c->verdict[m] : -1;
            if (vb != vc) {
                const int r = vb == 1 && !c->informative;
                reg += (size_t)r;
                ADD("%s: case %s %s: %s -> %s%s\n", label, c->c.name, mn, vword(vb), vword(vc),
                    r ? ": case verdict regression" : "");
            }
        }
        for (size_t j = 0; j < n_cur && k == 0; j++) {
            int found = 0;
            for (size_t i = 0; i < n_base; i++)
                found |= !strcmp(cur[j].c.name, base[i].c.name);
            if (!found)
                ADD("%s: case %s: new, no baseline\n", label, cur[j].c.name);
        }
    }
#undef ADD
    *n_reg = reg;
    if (text)
        *text = t;
    else
        free(t);
    return RBS_OK;
}

/* ---- reading ---- */

static int bad(rbs_error *err, const char *path, const char *what)
{
    return rbs_error_set(err, RBS_EPARSE, "%s: %s", path, what);
}

static int verdict_of(const json_t *v, int *out)
{
    if (json_is_null(v))
        *out = -1;
    else if (json_is_string(v) && !strcmp(json_string_value(v), "pass"))
        *out = 1;
    else if (json_is_string(v) && !strcmp(json_string_value(v), "fail"))
        *out = 0;
    else
        return 0;
    return 1;
}

static int text_of(const json_t *v, char *buf, size_t cap)
{
    if (json_is_null(v) || !v) {
        buf[0] = '\0';
        return 1;
    }
    if (!json_is_string(v) || json_string_length(v) >= cap)
        return 0;
    snprintf(buf, cap, "%s", json_string_value(v));
    return 1;
}

static int row_read(const json_t *o, rbs_case_row *r, char *what, size_t wl)
{
    memset(r, 0, sizeof *r);
    const json_t *ov = json_object_get(o, "overrides"), *vd = json_object_get(o, "verdict"),
                 *tg = json_object_get(o, "tightest"), *hr = json_object_get(o, "headroom"),
                 *er = json_object_get(o, "error");
    if (!json_is_object(o) || !text_of(json_object_get(o, "case"), r->c.name, sizeof r->c.name) || !r->c.name[0])
        return snprintf(what, wl, "case: a name of at most 63 bytes"), 0;
    if (!text_of(json_object_get(o, "note"), r->c.note, sizeof r->c.note) ||
        !text_of(json_object_get(o, "results"), r->results, sizeof r->results) || !text_of(er, r->error, sizeof r->error))
        return snprintf(what, wl, "%s: note, results and error: strings (or null) of bounded length", r->c.name), 0;
    r->c.standard = json_is_true(json_object_get(o, "standard"));
    r->informative = json_is_true(json_object_get(o, "informative"));
    const json_t *se = json_object_get(o, "sensitivity");
    if (json_is_object(se)) {
        const json_t *in = json_object_get(se, "input"), *sg = json_object_get(se, "sign");
        for (int q = 0; q < RBS_NSENS && json_is_string(in); q++)
            if (!strcmp(json_string_value(in), rbs_variant_sens_name(q)))
                r->c.sens_input = q + 1;
        r->c.sens_sign = json_is_integer(sg) && json_integer_value(sg) < 0 ? -1 : 1;
        if (!r->c.sens_input)
            return snprintf(what, wl, "%s.sensitivity.input: one of tau0 pressure_drop viscosity unbalance "
                                      "bearing_clearance", r->c.name), 0;
    }
    r->ok = !er || json_is_null(er);
    if (!json_is_array(ov) || json_array_size(ov) > RBS_MAX_CASE_OVERRIDES)
        return snprintf(what, wl, "%s.overrides: an array of at most %d", r->c.name, RBS_MAX_CASE_OVERRIDES), 0;
    for (size_t k = 0; k < json_array_size(ov); k++) {
        const json_t *e = json_array_get(ov, k), *ln = json_object_get(e, "line");
        rbs_case_override *x = &r->c.over[r->c.n++];
        if (!text_of(json_object_get(e, "key"), x->key, sizeof x->key) ||
            !text_of(json_object_get(e, "value"), x->value, sizeof x->value) || !json_is_integer(ln))
            return snprintf(what, wl, "%s.overrides[%zu]: key, value and line", r->c.name, k), 0;
        x->line = (long)json_integer_value(ln);
    }
    if (!json_is_object(vd) || !json_is_object(tg) || !json_is_object(hr))
        return snprintf(what, wl, "%s: verdict, tightest and headroom objects", r->c.name), 0;
    for (int m = 0; m < 2; m++) {
        const char *mn = rbs_method_name(m);
        const json_t *h = json_object_get(hr, mn);
        if (!verdict_of(json_object_get(vd, mn), &r->verdict[m]) ||
            !text_of(json_object_get(tg, mn), r->tightest[m], sizeof r->tightest[m]) ||
            !(json_is_null(h) || json_is_number(h)))
            return snprintf(what, wl, "%s: verdict/tightest/headroom of %s", r->c.name, mn), 0;
        r->headroom[m] = json_is_number(h) ? json_number_value(h) : NAN;
        const json_t *cs = json_object_get(json_object_get(o, "critical_speed"), mn),
                     *sk = json_object_get(json_object_get(o, "seal_K_rated"), mn);
        r->critical[m] = json_is_number(cs) ? json_number_value(cs) : NAN;
        const json_t *ls = json_object_get(json_object_get(o, "synchronous_stability_loss"), mn);
        r->loss[m] = json_is_number(ls) ? json_number_value(ls) : NAN;
        const json_t *lc = json_object_get(json_object_get(o, "linear_critical_speed"), mn);
        r->linear_critical[m] = json_is_number(lc) ? json_number_value(lc) : NAN;
        r->seal_k_rated[m] = json_is_number(sk) ? json_number_value(sk) : NAN;
    }
    return 1;
}

int rbs_cases_read(const char *path, rbs_case_row **rows, size_t *n, char *variant, size_t len, rbs_error *err)
{
    *rows = NULL;
    *n = 0;
    char *buf = NULL;
    size_t bl = 0;
    int st = rbs_file_read(path, (size_t)4 << 20, &buf, &bl, err);
    if (st != RBS_OK)
        return st;
    json_error_t je;
    json_t *root = json_loadb(buf, bl, 0, &je);
    free(buf);
    if (!root)
        return rbs_error_set(err, RBS_EPARSE, "%s:%d: not JSON (%s)", path, je.line, je.text);
    const json_t *fmt = json_object_get(root, "format"), *ver = json_object_get(root, "version"),
                 *cs = json_object_get(root, "cases");
    if (!json_is_string(fmt) || strcmp(json_string_value(fmt), "rbsreport-cases") || !json_is_integer(ver) ||
        json_integer_value(ver) != 1)
        st = bad(err, path, "format: expected \"rbsreport-cases\" version 1");
    else if (!text_of(json_object_get(root, "variant"), variant, len))
        st = bad(err, path, "variant: a name");
    else if (!json_is_array(cs) || json_array_size(cs) == 0 || json_array_size(cs) > RBS_MAX_CASES + 1)
        st = rbs_error_set(err, RBS_EPARSE, "%s: cases: an array of 1 to %d rows", path, RBS_MAX_CASES + 1);
    rbs_case_row *r = st == RBS_OK ? calloc(json_array_size(cs), sizeof *r) : NULL;
    if (st == RBS_OK && !r)
        st = rbs_error_set(err, RBS_ENOMEM, "out of memory reading %s", path);
    for (size_t i = 0; st == RBS_OK && i < json_array_size(cs); i++) {
        char what[200];
        if (!row_read(json_array_get(cs, i), &r[i], what, sizeof what))
            st = rbs_error_set(err, RBS_EPARSE, "%s: cases[%zu]: %s", path, i, what);
    }
    if (st == RBS_OK) {
        *rows = r;
        *n = json_array_size(cs);
    } else
        free(r);
    json_decref(root);
    return st;
}

static const char *verdict_text(int v)
{
    return v > 0 ? "pass" : v == 0 ? "fail" : NULL;
}

static json_t *str_or_null(const char *s)
{
    return s && *s ? json_string(s) : json_null();
}

static json_t *num_or_null(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static json_t *row_json(const rbs_case_row *r)
{
    json_t *o = json_object(), *ov = json_array(), *vd = json_object(), *tg = json_object(), *hr = json_object();
    if (!o || !ov || !vd || !tg || !hr) {
        json_decref(o), json_decref(ov), json_decref(vd), json_decref(tg), json_decref(hr);
        return NULL;
    }
    json_object_set_new(o, "case", json_string(r->c.name));
    json_object_set_new(o, "standard", json_boolean(r->c.standard));
    json_object_set_new(o, "informative", json_boolean(r->informative));
    json_object_set_new(o, "note", str_or_null(r->c.note));
    for (size_t k = 0; k < r->c.n; k++) {
        json_t *e = json_object();
        if (!e)
            continue;
        json_object_set_new(e, "key", json_string(r->c.over[k].key));
        json_object_set_new(e, "value", json_string(r->c.over[k].value));
        json_object_set_new(e, "line", json_integer(r->c.over[k].line));
        json_array_append_new(ov, e);
    }
    json_object_set_new(o, "overrides", ov);
    json_object_set_new(o, "results", r->ok ? str_or_null(r->results) : json_null());
    json_object_set_new(o, "error", r->ok ? json_null() : json_string(r->error));
    for (int m = 0; m < 2; m++) {
        const char *mn = rbs_method_name(m);
        json_object_set_new(vd, mn, r->ok ? str_or_null(verdict_text(r->verdict[m])) : json_null());
        json_object_set_new(tg, mn, r->ok ? str_or_null(r->tightest[m]) : json_null());
        json_object_set_new(hr, mn, r->ok ? num_or_null(r->headroom[m]) : json_null());
    }
    json_object_set_new(o, "verdict", vd);
    json_object_set_new(o, "tightest", tg);
    json_object_set_new(o, "headroom", hr);
    json_t *cs = json_object(), *sk = json_object(), *lc = json_object();
    for (int m = 0; m < 2 && cs && sk && lc; m++) {
        json_object_set_new(cs, rbs_method_name(m), r->ok ? num_or_null(r->critical[m]) : json_null());
        json_object_set_new(lc, rbs_method_name(m), r->ok ? num_or_null(r->linear_critical[m]) : json_null());
        json_object_set_new(sk, rbs_method_name(m), r->ok ? num_or_null(r->seal_k_rated[m]) : json_null());
    }
    json_t *ls = json_object();
    for (int m = 0; m < 2 && ls; m++)
        json_object_set_new(ls, rbs_method_name(m), r->ok ? num_or_null(r->loss[m]) : json_null());
    json_object_set_new(o, "synchronous_stability_loss", ls ? ls : json_null());
    if (r->c.sens_input) {
        json_t *se = json_object();
        if (se) {
            json_object_set_new(se, "input", json_string(rbs_variant_sens_name(r->c.sens_input - 1)));
            json_object_set_new(se, "sign", json_integer(r->c.sens_sign));
        }
        json_object_set_new(o, "sensitivity", se ? se : json_null());
    }
    json_object_set_new(o, "critical_speed", cs ? cs : json_null());
    json_object_set_new(o, "linear_critical_speed", lc ? lc : json_null());
    json_object_set_new(o, "seal_K_rated", sk ? sk : json_null());
    return o;
}

int rbs_cases_write(const char *path, const char *variant, const rbs_case_row *rows, size_t n, rbs_error *err)
{
    json_t *root = json_object(), *arr = json_array(), *dv = json_object(), *gc = json_object();
    int st = RBS_OK;
    if (!root || !arr || !dv || !gc) {
        json_decref(root), json_decref(arr), json_decref(dv), json_decref(gc);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory writing %s", path);
    }
    json_object_set_new(root, "format", json_string("rbsreport-cases"));
    json_object_set_new(root, "version", json_integer(1));
    json_object_set_new(root, "variant", json_string(variant));
    for (size_t i = 0; i < n; i++) {
        json_t *o = row_json(&rows[i]);
        if (!o || json_array_append_new(arr, o)) {
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory writing %s", path);
            break;
        }
    }
    json_object_set_new(root, "cases", arr);
    for (int m = 0; m < 2 && st == RBS_OK; m++) {
        int g = -1;
        const int v = rbs_cases_design_verdict(rows, n, m, &g);
        json_object_set_new(dv, rbs_method_name(m), str_or_null(verdict_text(v)));
        json_object_set_new(gc, rbs_method_name(m), g >= 0 ? json_string(rows[g].c.name) : json_null());
    }
    json_object_set_new(root, "design_verdict", dv);
    json_object_set_new(root, "governing_case", gc);
    char *text = st == RBS_OK ? json_dumps(root, JSON_PRESERVE_ORDER | JSON_INDENT(1) | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(root);
    if (st != RBS_OK)
        return st;
    if (!text)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory writing %s", path);
    const size_t len = strlen(text);
    text[len] = '\0';
    st = rbs_file_write(path, text, len, err);
    free(text);
    return st;
}
