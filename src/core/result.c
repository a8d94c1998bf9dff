/* result.c — the results data model (rbs/result.h): allocation and release of rbs_results, its list of
 * methods (set, looked up by id, walked in report order by rank, the pairs the report compares) and the
 * run-time tables of a speed's and a method's fields generated from RBS_SPEED_FIELDS and
 * RBS_METHOD_FIELDS (rbs/result_fields.h), which the JSON, CSV and MPI code walk instead of naming
 * each field.
 *
 * Method: plain calloc/free; a constructor that fails frees what it made. The field table holds
 * offsetof() of each member, so generic code reads and writes a field through (char *)rec + offset
 * with the C type of its field type. No references (bookkeeping only). */
#include "rbs/result.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* ------------------------------------------------------------------------------------------------ */
/* the speed's fields as data                                                                       */

#define FT_real RBS_FT_REAL
#define FT_real_req RBS_FT_REAL_REQ
#define FT_real_opt RBS_FT_REAL_OPT
#define FT_uint RBS_FT_UINT
#define FT_count RBS_FT_COUNT
#define FT_motion RBS_FT_MOTION
#define FT_outcome RBS_FT_OUTCOME
#define LIST(...) {__VA_ARGS__}
#define ROW_S(type, member, json, csv, fmt)                                                                        \
    {FT_##type, #member, offsetof(REC, member), 1, json, NULL, (const char *const[]){csv}, fmt},
#define ROW_A(type, member, n, json, keys, csvs, fmt)                                                              \
    {FT_##type, #member, offsetof(REC, member), n, json, (const char *const[])LIST keys,                          \
     (const char *const[])LIST csvs, fmt},

#define REC rbs_speed_result
static const rbs_field SPEED_FIELDS[] = {RBS_SPEED_FIELDS(ROW_S, ROW_A)};
#undef REC
#define REC rbs_method_result
static const rbs_field METHOD_FIELDS[] = {RBS_METHOD_FIELDS(ROW_S, ROW_A)};
#undef REC

#undef ROW_S
#undef ROW_A
#undef LIST

const rbs_field *rbs_speed_fields(size_t *n)
{
    if (n)
        *n = sizeof SPEED_FIELDS / sizeof SPEED_FIELDS[0];
    return SPEED_FIELDS;
}

const rbs_field *rbs_method_fields(size_t *n)
{
    if (n)
        *n = sizeof METHOD_FIELDS / sizeof METHOD_FIELDS[0];
    return METHOD_FIELDS;
}

/* ------------------------------------------------------------------------------------------------ */
/* object lifetime                                                                                  */

static void free_hist(rbs_method_result *m)
{
    if (m->hist)
        for (size_t i = 0; i < m->n_hist; i++)
            free(m->hist[i].data);
    free(m->hist);
    m->hist = NULL;
    m->n_hist = 0;
}

static void slots_release(rbs_speed_result *s, size_t n)
{
    for (size_t i = 0; s && i < n; i++) {
        free(s[i].poincare);
        free(s[i].spectrum_y1);
        free(s[i].spectrum_y2);
        free(s[i].fullspec_disk);
        free(s[i].fullspec_journal);
        free(s[i].hist);
    }
    free(s);
}

static void coast_release(rbs_method_result *m)
{
    slots_release(m->coast, m->cap_coast);
    m->coast = NULL;
    m->n_coast = m->cap_coast = 0;
}

static void method_release(rbs_method_result *m)
{
    coast_release(m);
    slots_release(m->speeds, m->n_speeds); /* the slots' arrays (histories included) and the array */
    free(m->modes);
    free_hist(m);
    m->speeds = NULL;
    m->modes = NULL;
    m->n_speeds = 0;
}

/* Every real row of RBS_METHOD_FIELDS to NaN ("not computed"), by walking the table. */
static void method_fields_nan(rbs_method_result *m)
{
    for (size_t i = 0; i < sizeof METHOD_FIELDS / sizeof METHOD_FIELDS[0]; i++) {
        const rbs_field *f = &METHOD_FIELDS[i];
        if (f->type != RBS_FT_REAL && f->type != RBS_FT_REAL_REQ && f->type != RBS_FT_REAL_OPT)
            continue;
        for (size_t k = 0; k < f->n; k++) {
            const double nan = NAN;
            memcpy((char *)m + f->offset + k * sizeof nan, &nan, sizeof nan);
        }
    }
}

void rbs_results_floquet_clear(rbs_speed_result *s)
{
    s->floquet_status = RBS_FLOQ_NONE;
    s->floquet_max_abs = s->floquet_crit_arg = s->floquet_residual = NAN;
    s->floquet_iterations = 0;
    s->floquet_period = 0;
    s->floquet_nfev = 0;
    for (int k = 0; k < 12; k++)
        s->floquet_mu_re[k] = s->floquet_mu_im[k] = NAN;
}

void rbs_floquet_event_clear(rbs_floquet_event *f)
{
    memset(f, 0, sizeof *f);
    f->ev.value = NAN;
    f->bracket = f->mu_re = f->mu_im = f->mu_abs = f->ratio = NAN;
    f->line_order = f->line_share = f->sweep_line_order = f->sweep_line_speed = NAN;
    f->crit_jump = f->crit_slope = NAN;
    f->return_speed = f->hysteresis = NAN;
    f->max_residual = NAN;
    f->regain_lo = f->regain_hi = f->crit_alpha = f->fold_lo = f->fold_hi = NAN;
    f->return_lo = f->return_hi = NAN;
}

static void method_init(rbs_method_result *m, int method)
{
    memset(m, 0, sizeof *m);
    m->method = method;
    const rbs_method_info *in = rbs_method_info_of(method);
    snprintf(m->name, sizeof m->name, "%s", in->name);
    snprintf(m->title, sizeof m->title, "%s", in->title);
    snprintf(m->short_title, sizeof m->short_title, "%s", in->short_title);
    m->rank = in->rank;
    m->colour = in->colour;
    for (int e = 0; e < RBS_NEVENTS; e++)
        m->events[e].value = NAN;
    method_fields_nan(m);
    m->linear_critical = NAN;
    rbs_floquet_event_clear(&m->floquet);
}

int rbs_results_new(rbs_results **out, rbs_error *err)
{
    if (!out)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_new: out is NULL");
    *out = NULL;
    rbs_results *r = calloc(1, sizeof *r);
    if (!r)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory allocating results");
    r->seal_shaft_ratio = NAN;
    r->lyap_tolerance = NAN; /* not recorded until a sweep sets them */
    r->stiff_method = -1;
    snprintf(r->unbalance_rule, sizeof r->unbalance_rule, "e1");
    r->unbalance_rule_value = r->unbalance_gmm = r->unbalance_api_level = NAN;
    for (int k = 0; k < 3; k++)
        r->loo_rms[k] = r->loo_max[k] = NAN;
    for (int m = 0; m < RBS_NMETHODS; m++) /* every method, at its id (the sweeps index them by id) */
        method_init(&r->methods[m], m);
    r->n_methods = RBS_NMETHODS;
    r->operating = (rbs_operating_range){.given = 0, .rated = NAN, .min = NAN, .max = NAN, .trip = NAN};
    rbs_criteria_default(&r->criteria);
    *out = r;
    return RBS_OK;
}

void rbs_results_free(rbs_results *r)
{
    if (!r)
        return;
    for (size_t m = 0; m < r->n_methods && m < RBS_MAX_METHODS; m++)
        method_release(&r->methods[m]);
    free(r->samples);
    free(r->rank_busy);
    free(r->rank_cpu);
    free(r);
}

int rbs_results_set_methods(rbs_results *r, const int *ids, size_t n, rbs_error *err)
{
    if (!r || !ids || !n || n > RBS_MAX_METHODS)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_set_methods: bad argument (%zu methods)", n);
    int seen[RBS_NMETHODS] = {0};
    for (size_t k = 0; k < n; k++) {
        if (ids[k] < 0 || ids[k] >= RBS_NMETHODS || seen[ids[k]])
            return rbs_error_set(err, RBS_EINVAL, "rbs_results_set_methods: bad or repeated method %d", ids[k]);
        seen[ids[k]] = 1;
    }
    for (size_t m = 0; m < r->n_methods && m < RBS_MAX_METHODS; m++)
        method_release(&r->methods[m]);
    r->n_methods = 0;
    for (int m = 0; m < RBS_NMETHODS; m++)
        if (seen[m])
            method_init(&r->methods[r->n_methods++], m);
    for (size_t k = r->n_methods; k < RBS_MAX_METHODS; k++) { /* slots past the list: empty, no id */
        memset(&r->methods[k], 0, sizeof r->methods[k]);
        r->methods[k].method = -1;
    }
    return RBS_OK;
}

const rbs_method_result *rbs_results_method(const rbs_results *r, int method)
{
    for (size_t k = 0; r && k < r->n_methods && k < RBS_MAX_METHODS; k++)
        if (r->methods[k].method == method)
            return r->methods[k].present ? &r->methods[k] : NULL;
    return NULL;
}

size_t rbs_results_ranked(const rbs_results *r, const rbs_method_result **out, size_t cap)
{
    const rbs_method_result *all[RBS_MAX_METHODS];
    size_t n = 0;
    for (size_t k = 0; r && k < r->n_methods && k < RBS_MAX_METHODS; k++) {
        const rbs_method_result *m = &r->methods[k];
        if (!m->present)
            continue;
        size_t j = n++; /* insertion by rank, stable */
        for (; j > 0 && all[j - 1]->rank > m->rank; j--)
            all[j] = all[j - 1];
        all[j] = m;
    }
    for (size_t k = 0; k < n && k < cap; k++)
        out[k] = all[k];
    return n < cap ? n : cap;
}

int rbs_results_pair(const rbs_results *r, size_t k, rbs_method_pair *out)
{
    int ids[2];
    if (!out || !rbs_method_pair_ids(k, ids))
        return 0;
    for (int i = 0; i < 2; i++) {
        out->ids[i] = ids[i];
        out->m[i] = rbs_results_method(r, ids[i]);
    }
    return out->m[0] || out->m[1];
}

/* The checks of the allocators: *m = the method's record, for n records of size sz (fn: the function's
 * name, what: the records', for the messages). */
static int method_for(rbs_results *r, int method, size_t n, size_t sz, const char *fn, const char *what,
                      rbs_method_result **m, rbs_error *err)
{
    size_t k = 0;
    while (r && k < r->n_methods && k < RBS_MAX_METHODS && r->methods[k].method != method)
        k++;
    if (!r || method < 0 || method >= RBS_NMETHODS || k >= r->n_methods || k >= RBS_MAX_METHODS)
        return rbs_error_set(err, RBS_EINVAL, "%s: bad argument", fn);
    if (n > SIZE_MAX / sz / 2)
        return rbs_error_set(err, RBS_ENOMEM, "too many %s (%zu)", what, n);
    *m = &r->methods[k]; /* the listed method of that id (at index method in the results of a sweep) */
    return RBS_OK;
}

int rbs_results_alloc_method(rbs_results *r, int method, size_t n_speeds, rbs_error *err)
{
    rbs_method_result *m = NULL;
    const int st =
        method_for(r, method, n_speeds, sizeof(rbs_speed_result), "rbs_results_alloc_method", "speeds", &m, err);
    if (st != RBS_OK)
        return st;
    method_release(m);
    rbs_speed_result *sp = calloc(n_speeds ? n_speeds : 1, sizeof *sp);
    rbs_modes *md = calloc(n_speeds ? n_speeds : 1, sizeof *md);
    if (!sp || !md) {
        free(sp);
        free(md);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory allocating %zu speeds", n_speeds);
    }
    for (size_t i = 0; i < n_speeds; i++) {
        md[i].max_re = NAN;
        md[i].speed = NAN;
        for (int k = 0; k < 4; k++)
            md[i].equilibrium[k] = NAN;
        sp[i].speed = NAN;
        rbs_results_floquet_clear(&sp[i]);
        sp[i].lyap = sp[i].lyap_se = sp[i].lyap_revs = NAN; /* issue 22: not computed */
    }
    m->speeds = sp;
    m->modes = md;
    m->n_speeds = n_speeds;
    m->present = 1;
    method_fields_nan(m); /* new per-speed data: the method's derived fields are not computed yet */
    return RBS_OK;
}

/* The method's old records released (release) and n new zeroed ones of size sz in *out (NULL for n = 0);
 * fn and what name the function and the records in the messages. */
static int method_records(rbs_results *r, int method, size_t n, size_t sz, const char *fn, const char *what,
                          void (*release)(rbs_method_result *), rbs_method_result **m, void **out, rbs_error *err)
{
    *out = NULL;
    const int st = method_for(r, method, n, sz, fn, what, m, err);
    if (st != RBS_OK)
        return st;
    release(*m);
    *out = n ? calloc(n, sz) : NULL;
    if (n && !*out)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory allocating %zu %s", n, what);
    return RBS_OK;
}

int rbs_results_alloc_coast(rbs_results *r, int method, size_t n, rbs_error *err)
{
    rbs_method_result *m = NULL;
    void *p = NULL;
    const int st = method_records(r, method, n, sizeof(rbs_speed_result), "rbs_results_alloc_coast",
                                  "coast-down speeds", coast_release, &m, &p, err);
    if (st != RBS_OK)
        return st;
    m->coast = p;
    for (size_t i = 0; i < n; i++)
        m->coast[i].speed = m->coast[i].lyap = m->coast[i].lyap_se = m->coast[i].lyap_revs = NAN;
    m->cap_coast = n;
    return RBS_OK;
}

/* A copy of the bytes bytes at p (NULL for none); *fail set when out of memory. */
static void *dup_mem(const void *p, size_t bytes, int *fail)
{
    if (!p || !bytes)
        return NULL;
    void *q = malloc(bytes);
    if (!q) {
        *fail = 1;
        return NULL;
    }
    memcpy(q, p, bytes);
    return q;
}

/* A copy of n doubles at p (NULL for none); *fail set when out of memory. */
static double *dup_doubles(const double *p, size_t n, int *fail) { return dup_mem(p, n * sizeof *p, fail); }

/* n speed slots copied with their arrays (NULL for n = 0); *fail set when out of memory (the slots made so
 * far are returned, for slots_release). */
static rbs_speed_result *dup_slots(const rbs_speed_result *s, size_t n, int *fail)
{
    rbs_speed_result *d = dup_mem(s, n * sizeof *s, fail);
    for (size_t i = 0; d && i < n; i++) {
        d[i].poincare = dup_doubles(s[i].poincare, s[i].n_poincare * 8, fail); /* RBS_NPC values a point */
        d[i].spectrum_y1 = dup_doubles(s[i].spectrum_y1, s[i].n_spectrum, fail);
        d[i].spectrum_y2 = dup_doubles(s[i].spectrum_y2, s[i].n_spectrum, fail);
        d[i].fullspec_disk = dup_doubles(s[i].fullspec_disk, s[i].n_fullspec, fail);
        d[i].fullspec_journal = dup_doubles(s[i].fullspec_journal, s[i].n_fullspec, fail);
        d[i].hist = dup_doubles(s[i].hist, s[i].n_hist * 8, fail);
    }
    return d;
}

int rbs_results_copy_method(rbs_results *r, int method, const rbs_method_result *src, rbs_error *err)
{
    rbs_method_result *m = NULL;
    if (!src)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_copy_method: bad argument");
    int st = method_for(r, method, src->n_speeds, sizeof(rbs_speed_result), "rbs_results_copy_method", "speeds", &m,
                        err);
    if (st != RBS_OK)
        return st;
    method_release(m);
    const rbs_method_result id = *m; /* the identity kept */
    *m = *src;
    m->method = id.method;
    memcpy(m->name, id.name, sizeof m->name);
    memcpy(m->title, id.title, sizeof m->title);
    memcpy(m->short_title, id.short_title, sizeof m->short_title);
    m->rank = id.rank;
    m->colour = id.colour;
    int fail = 0;
    m->speeds = dup_slots(src->speeds, src->n_speeds, &fail);
    m->coast = dup_slots(src->coast, src->cap_coast, &fail);
    m->modes = NULL;
    if (src->modes && src->n_speeds) {
        m->modes = malloc(src->n_speeds * sizeof *m->modes);
        if (m->modes)
            memcpy(m->modes, src->modes, src->n_speeds * sizeof *m->modes);
        else
            fail = 1;
    }
    m->hist = NULL;
    if (src->hist && src->n_hist) {
        m->hist = malloc(src->n_hist * sizeof *m->hist);
        if (m->hist) {
            memcpy(m->hist, src->hist, src->n_hist * sizeof *m->hist);
            for (size_t i = 0; i < src->n_hist; i++)
                m->hist[i].data = dup_doubles(src->hist[i].data, src->hist[i].n * 8, &fail);
        } else
            fail = 1;
    }
    if (!m->speeds && src->n_speeds)
        fail = 1;
    if (!m->coast && src->cap_coast)
        fail = 1;
    if (fail) {
        if (!m->hist)
            m->n_hist = 0;
        if (!m->coast)
            m->cap_coast = m->n_coast = 0;
        if (!m->speeds)
            m->n_speeds = 0;
        method_release(m);
        m->present = 0;
        return rbs_error_set(err, RBS_ENOMEM, "out of memory copying the %s sweep", m->name);
    }
    return RBS_OK;
}

int rbs_results_alloc_hist(rbs_results *r, int method, size_t n_hist, rbs_error *err)
{
    rbs_method_result *m = NULL;
    void *p = NULL;
    const int st = method_records(r, method, n_hist, sizeof(rbs_history), "rbs_results_alloc_hist", "histories",
                                  free_hist, &m, &p, err);
    if (st == RBS_OK) {
        m->hist = p;
        m->n_hist = n_hist;
    }
    return st;
}
