/* results.c — results.json, the hand-over between the sweep stage and the rendering stage (doc/method.md §8):
 * the jansson writer and strict reader of the results data model (rbs/result.h), and the per-method
 * CSV tables.
 *
 * Method
 *   The record is two files. results.json stays the complete, documented, self-describing record (every
 *   key named, units in the keys' documentation, the verdict, the settings), so a person or a script can
 *   read it as JSON; the bulky numeric arrays (each speed's Poincare points and spectra, run-up and
 *   coast-down, and each method's histories: about 90 % of the numbers) go to the sidecar results.bin
 *   beside it as little-endian IEEE-754 binary64 after a 16-byte header ("RBSBULK" NUL, version, 0).
 *   Why: the values are genuinely 16-17 significant digits, so shortest round-trip printing saves little
 *   and text costs ~24 bytes per double against 8 (the default job: 1.0 MB + 7.7 MB instead of ~30 MB
 *   indented), and strtod of millions of numbers was the reader's main cost. In results.json such an array
 *   is {"offset": BYTES, "count": DOUBLES}; the top-level "sidecar" object names the file, its format,
 *   version, byte length and SHA-256 (libcrypto, rbs/hash.h), and the reader checks all of them before
 *   using an array, so a results.json beside the results.bin of another write is refused. Non-finite
 *   sidecar values are stored as the quiet NaN (null in JSON), so the inline form (rbs_results_dumps: every
 *   array in the JSON, as older files were) and the split form read to the same record.
 *   Writer: builds one jansson tree with keys inserted in a fixed order and dumps it on one line with
 *   JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17) (no indentation: it was a third of the bytes; jansson's
 *   ", " and ": " separators kept, so grep patterns such as "motion": "period-1" still work), so the same
 *   results give the same bytes and every double round-trips exactly (17 significant digits, strtod on
 *   the way back). Non-finite numbers are never written as numbers: they become null (events also carry a
 *   "<key>_reason" string beside the null). Both files are written atomically (rbs_file_write: a
 *   temporary file in the destination folder, fsync, rename), the sidecar first; in a results folder both
 *   are members of the set swapped as a whole (src/cli/job.c).
 *   write -> read -> write is byte-identical, both files (tests/test_results.c, tests/fuzz/fuzz_results.c).
 *   The file is split along its seams: the shared row tables (results_tables.c), the strict reader's
 *   primitives and value checks (results_read.c), the record readers and rbs_results_parse/read
 *   (results_records.c), the design-review verdict (results_criteria.c); results_priv.h declares what
 *   they share (rbs_rj_*). This file: the writer and the CSV tables.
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

/* ------------------------------------------------------------------------------------------------ */
/* writer                                                                                           */

json_t *rbs_rj_chk(builder *b, json_t *v)
{
    if (!v)
        b->failed = 1;
    return v;
}

void rbs_rj_put(builder *b, json_t *obj, const char *key, json_t *v)
{
    if (!obj || !v) {
        b->failed = 1;
        if (v)
            json_decref(v);
        return;
    }
    if (json_object_set_new(obj, key, v) != 0)
        b->failed = 1;
}

void rbs_rj_push(builder *b, json_t *arr, json_t *v)
{
    if (!arr || !v) {
        b->failed = 1;
        if (v)
            json_decref(v);
        return;
    }
    if (json_array_append_new(arr, v) != 0)
        b->failed = 1;
}

/* number, or null when not finite */
json_t *rbs_rj_num(builder *b, double v)
{
    return rbs_rj_chk(b, isfinite(v) ? json_real(v) : json_null());
}

json_t *rbs_rj_uint(builder *b, unsigned long long v)
{
    return rbs_rj_chk(b, json_integer((json_int_t)v));
}

json_t *rbs_rj_bool(builder *b, int v) { return rbs_rj_chk(b, json_boolean(v)); }

json_t *rbs_rj_str(builder *b, const char *s)
{
    /* json_string rejects invalid UTF-8: fall back to a marker rather than losing the whole file */
    json_t *v = json_string(s ? s : "");
    if (!v)
        v = json_string("(invalid UTF-8)");
    return rbs_rj_chk(b, v);
}

json_t *rbs_rj_num_array(builder *b, const double *v, size_t n)
{
    json_t *a = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < n && a; i++)
        rbs_rj_push(b, a, rbs_rj_num(b, v[i]));
    return a;
}

static json_t *rows_array(builder *b, const double *v, size_t rows, size_t cols)
{
    json_t *a = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < rows && a; i++)
        rbs_rj_push(b, a, rbs_rj_num_array(b, v + i * cols, cols));
    return a;
}

/* n doubles appended to the sidecar as little-endian binary64 (non-finite -> the quiet NaN, as null is
 * in the inline form); returns the {"offset", "count"} reference. Written in blocks (no per-value call). */
static json_t *bulk_ref(builder *b, const double *v, size_t n)
{
    const size_t off = b->bin->len;
    unsigned char blk[4096];
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        const double x = isfinite(v[i]) ? v[i] : NAN;
        uint64_t u;
        memcpy(&u, &x, sizeof u);
        for (int j = 0; j < 8; j++)
            blk[k++] = (unsigned char)(u >> (8 * j));
        if (k == sizeof blk) {
            rbs_buf_append(b->bin, blk, k);
            k = 0;
        }
    }
    rbs_buf_append(b->bin, blk, k);
    if (b->bin->failed)
        b->failed = 1;
    json_t *o = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, o, "offset", rbs_rj_chk(b, json_integer((json_int_t)off)));
    rbs_rj_put(b, o, "count", rbs_rj_chk(b, json_integer((json_int_t)n)));
    return o;
}

/* a bulky array (rows x cols doubles; cols 0: a flat vector): inline, or to the sidecar when building one
 * (empty arrays stay inline: []) */
static json_t *bulk(builder *b, const double *v, size_t rows, size_t cols)
{
    if (b->bin && v && rows > 0)
        return bulk_ref(b, v, rows * (cols ? cols : 1));
    return cols ? rows_array(b, v, v ? rows : 0, cols) : rbs_rj_num_array(b, v, v ? rows : 0);
}

/* value of a row in rec */
static const void *of_at(const void *rec, const obj_field *f) { return (const char *)rec + f->off; }
static int of_int(const void *rec, const obj_field *f)
{
    int v;
    memcpy(&v, of_at(rec, f), sizeof v);
    return v;
}
static double of_real(const void *rec, const obj_field *f)
{
    double v;
    memcpy(&v, of_at(rec, f), sizeof v);
    return v;
}

/* The rows fs[0 .. n-1] of rec into obj, in table order. */
void rbs_rj_put_obj(builder *b, json_t *obj, const void *rec, const obj_field *fs, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        const obj_field *f = &fs[i];
        const void *at = of_at(rec, f);
        json_t *v = NULL;
        switch (f->kind) {
        case OF_NUM:
        case OF_NUM_REQ: v = rbs_rj_num(b, of_real(rec, f)); break;
        case OF_UINT: v = rbs_rj_uint(b, *(const unsigned *)at); break;
        case OF_ULONG: v = rbs_rj_uint(b, *(const unsigned long *)at); break;
        case OF_SIZE: v = rbs_rj_uint(b, *(const size_t *)at); break;
        case OF_ULL: v = rbs_rj_uint(b, *(const unsigned long long *)at); break;
        case OF_STR: v = rbs_rj_str(b, (const char *)at); break;
        case OF_BOOL: v = rbs_rj_bool(b, of_int(rec, f)); break;
        case OF_NAME: v = rbs_rj_str(b, rbs_names_name((int)f->n, of_int(rec, f))); break;
        case OF_FLAG: v = of_int(rec, f) ? rbs_rj_str(b, f->word) : rbs_rj_chk(b, json_null()); break;
        case OF_SIGN: v = rbs_rj_str(b, of_int(rec, f) > 0 ? f->word : f->word2); break;
        case OF_TRI: v = of_int(rec, f) ? rbs_rj_str(b, of_int(rec, f) > 0 ? f->word : f->word2) : rbs_rj_chk(b, json_null()); break;
        case OF_NUMS: v = rbs_rj_num_array(b, (const double *)at, f->n); break;
        case OF_OBJ:
            v = rbs_rj_chk(b, json_object());
            if (v)
                rbs_rj_put_obj(b, v, rec, f->sub, f->n);
            break;
        default: /* OF_EVENT */
            rbs_rj_put(b, obj, f->key, rbs_rj_num(b, of_real(rec, f)));
            if (!isfinite(of_real(rec, f))) {
                const char *why = (const char *)rec + f->aux;
                rbs_rj_put(b, obj, f->word2, rbs_rj_str(b, why[0] ? why : f->word));
            }
            continue;
        }
        rbs_rj_put(b, obj, f->key, v);
    }
}

/* an array of n records of size sz (rows fs each) */
json_t *rbs_rj_obj_array(builder *b, const void *recs, size_t n, size_t sz, const obj_field *fs, size_t nf)
{
    json_t *a = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < n && a; i++) {
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, x, (const char *)recs + i * sz, fs, nf);
        rbs_rj_push(b, a, x);
    }
    return a;
}

static json_t *build_variant(builder *b, const rbs_results *r)
{
    json_t *v = rbs_rj_chk(b, json_object());
    rbs_rj_put_obj(b, v, r, rbs_rj_variant, rbs_rj_variant_n);
    json_t *params = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < r->n_params && params; i++) {
        json_t *p = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, p, &r->params[i], rbs_rj_parameter, rbs_rj_parameter_n);
        if (r->params[i].text[0])
            rbs_rj_put(b, p, "text", rbs_rj_str(b, r->params[i].text));
        else
            rbs_rj_put(b, p, "value", rbs_rj_num(b, r->params[i].value));
        rbs_rj_push(b, params, p);
    }
    rbs_rj_put(b, v, "parameters", params);
    json_t *s = rbs_rj_chk(b, json_object());
    rbs_rj_put_obj(b, s, r, rbs_rj_samples, rbs_rj_samples_n);
    rbs_rj_put(b, s, "rows", rows_array(b, r->samples, r->samples ? r->n_samples : 0, 5));
    json_t *rms = rbs_rj_chk(b, json_object()), *mx = rbs_rj_chk(b, json_object());
    for (int k = 0; k < 3; k++) {
        rbs_rj_put(b, rms, rbs_rj_vp_keys[k], rbs_rj_num(b, r->loo_rms[k]));
        rbs_rj_put(b, mx, rbs_rj_vp_keys[k], rbs_rj_num(b, r->loo_max[k]));
    }
    rbs_rj_put(b, s, "loo_rms", rms);
    rbs_rj_put(b, s, "loo_max", mx);
    rbs_rj_put(b, v, "samples", s);
    rbs_rj_put(b, v, "seal_shaft_ratio", rbs_rj_num(b, r->seal_shaft_ratio));
    rbs_rj_put(b, v, "e_formula", rbs_rj_str(b, r->e_formula_paper ? "paper" : "childs"));
    if (r->seal_notes[0]) /* only when there are any: results without them stay as they were */
        rbs_rj_put(b, v, "seal_notes", rbs_rj_str(b, r->seal_notes));
    if (r->bearing_description[0]) /* another bearing model than the default: what it is */
        rbs_rj_put(b, v, "bearing_description", rbs_rj_str(b, r->bearing_description));
    if (r->bearing_data_sha256[0]) /* the file the bearing model read */
        rbs_rj_put(b, v, "bearing_data_sha256", rbs_rj_str(b, r->bearing_data_sha256));
    json_t *u = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, u, "rule", rbs_rj_str(b, r->unbalance_rule));
    rbs_rj_put(b, u, "rule_value", rbs_rj_num(b, r->unbalance_rule_value));
    rbs_rj_put(b, u, "g_mm", rbs_rj_num(b, r->unbalance_gmm));
    rbs_rj_put(b, u, "api_level_g_mm", rbs_rj_num(b, r->unbalance_api_level));
    rbs_rj_put(b, v, "unbalance", u);
    if (r->case_name[0]) /* only a case's results name one */
        rbs_rj_put(b, v, "case", rbs_rj_str(b, r->case_name));
    return v;
}

static json_t *build_sweep(builder *b, const rbs_results *r)
{
    json_t *s = rbs_rj_chk(b, json_object());
    rbs_rj_put_obj(b, s, r, rbs_rj_sweep, rbs_rj_sweep_n);
    rbs_rj_put(b, s, "coastdown", rbs_rj_chk(b, json_boolean(r->coastdown)));
    /* as run (issue 24; absent when not recorded, as in files written before) */
    if (isfinite(r->lyap_tolerance))
        rbs_rj_put(b, s, "lyapunov_tolerance", rbs_rj_num(b, r->lyap_tolerance));
    if (r->stiff_method >= 0)
        rbs_rj_put(b, s, "stiff_method", rbs_rj_str(b, rbs_names_name(RBS_NAMES_STIFF, r->stiff_method)));
    return s;
}

static json_t *build_timings(builder *b, const rbs_results *r, int mask)
{
    json_t *t = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, t, "wall_seconds", rbs_rj_num(b, mask ? 0.0 : r->wall_seconds));
    rbs_rj_put(b, t, "threads", rbs_rj_uint(b, mask ? 0u : r->threads));
    rbs_rj_put(b, t, "ranks", rbs_rj_uint(b, mask ? 0u : r->ranks));
    /* MPI: per-rank busy seconds; masked, the arrays are empty (their length is the rank count) */
    const size_t nrb = mask || !r->rank_busy || !r->rank_cpu ? 0 : r->n_rank_busy;
    rbs_rj_put(b, t, "finish_seconds", rbs_rj_num(b, mask ? 0.0 : r->finish_seconds));
    rbs_rj_put(b, t, "rank_busy_seconds", rbs_rj_num_array(b, r->rank_busy, nrb));
    rbs_rj_put(b, t, "rank_cpu_seconds", rbs_rj_num_array(b, r->rank_cpu, nrb));
    /* the coefficient-table cache's builds and hits (make bench): a timing, since which thread builds a
     * table first decides them; masked, the object is left out */
    if (!mask && (r->cache_tables || r->cache_hits)) {
        json_t *c = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, c, "tables", rbs_rj_uint(b, r->cache_tables));
        rbs_rj_put(b, c, "hits", rbs_rj_uint(b, r->cache_hits));
        rbs_rj_put(b, t, "table_cache", c);
    }
    const rbs_method_result *ms[RBS_MAX_METHODS];
    const size_t nm = rbs_results_ranked(r, ms, RBS_MAX_METHODS);
    for (size_t k = 0; k < nm; k++) {
        const rbs_method_result *m = ms[k];
        json_t *o = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, o, "wall_seconds", rbs_rj_num(b, mask ? 0.0 : m->wall_seconds));
        rbs_rj_put(b, o, "cpu_seconds", rbs_rj_num(b, mask ? 0.0 : m->cpu_seconds));
        rbs_rj_put(b, o, "rhs_evals", rbs_rj_uint(b, m->rhs_evals));
        if (m->floquet.computed) { /* nested, so masks of "cpu_seconds" lines (tests/mpi_mask.awk) cover it */
            json_t *fq = rbs_rj_chk(b, json_object());
            rbs_rj_put(b, fq, "cpu_seconds", rbs_rj_num(b, mask ? 0.0 : m->floquet.cpu_seconds));
            rbs_rj_put(b, fq, "lyapunov_evaluations", rbs_rj_uint(b, m->floquet.lyap_nfev));
            rbs_rj_put(b, o, "floquet", fq);
        }
        rbs_rj_put(b, t, m->name, o);
    }
    return t;
}

/* one element of a field as JSON */
static json_t *field_json(builder *b, const void *rec, const rbs_field *f, size_t k)
{
    switch (f->type) {
    case RBS_FT_REAL:
    case RBS_FT_REAL_OPT:
    case RBS_FT_REAL_REQ: return rbs_rj_num(b, rbs_rj_field_real(rec, f, k));
    case RBS_FT_UINT: return rbs_rj_uint(b, rbs_rj_field_uint(rec, f, k));
    case RBS_FT_COUNT: return rbs_rj_chk(b, json_integer(rbs_rj_field_int(rec, f, k)));
    default: return rbs_rj_str(b, rbs_names_name(rbs_rj_names_of(f->type), rbs_rj_field_int(rec, f, k)));
    }
}

/* The rows of a field table into obj, in table order: a scalar under its key, an A row as an array or
 * as an object of its element keys (consecutive rows with the same key share the object). */
static void put_fields(builder *b, json_t *obj, const void *rec, const rbs_field *fs, size_t nf)
{
    json_t *group = NULL;
    const char *gname = NULL;
    for (size_t i = 0; i < nf; i++) {
        const rbs_field *f = &fs[i];
        if (!f->json)
            continue;
        if (!f->keys) {
            rbs_rj_put(b, obj, f->json, field_json(b, rec, f, 0));
        } else if (!f->keys[0]) {
            json_t *a = rbs_rj_chk(b, json_array());
            for (size_t k = 0; k < f->n && a; k++)
                rbs_rj_push(b, a, field_json(b, rec, f, k));
            rbs_rj_put(b, obj, f->json, a);
        } else {
            if (!group || strcmp(gname, f->json)) {
                group = rbs_rj_chk(b, json_object());
                gname = f->json;
                rbs_rj_put(b, obj, f->json, group);
            }
            for (size_t k = 0; k < f->n && group; k++)
                rbs_rj_put(b, group, f->keys[k], field_json(b, rec, f, k));
            continue;
        }
        group = NULL;
    }
}

/* Floquet analysis (rbs_periodic_sweep): a speed's "floquet" object, written only when computed */
static void put_floquet_speed(builder *b, json_t *o, const rbs_speed_result *s)
{
    const int pn = s->floquet_pn_status == RBS_FLOQ_OK || s->floquet_pn_status == RBS_FLOQ_FAILED;
    if (s->floquet_status != RBS_FLOQ_OK && s->floquet_status != RBS_FLOQ_FAILED && !pn)
        return;
    json_t *f = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, f, "status", rbs_rj_str(b, rbs_rj_floq_status[s->floquet_status]));
    rbs_rj_put_obj(b, f, s, rbs_rj_floq_speed, rbs_rj_floq_speed_n);
    if (pn) { /* the period-n orbit at a speed the sweep classifies period-n */
        json_t *g = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, g, "status", rbs_rj_str(b, rbs_rj_floq_status[s->floquet_pn_status]));
        rbs_rj_put_obj(b, g, s, rbs_rj_floq_pn, rbs_rj_floq_pn_n);
        rbs_rj_put(b, g, "distinct_from_period1", rbs_rj_chk(b, json_boolean(s->floquet_pn_p1_residual > RBS_FLOQ_PN_DISTINCT)));
        rbs_rj_put(b, f, "period_n_orbit", g);
    }
    rbs_rj_put(b, o, "floquet", f);
}

/* methods.<m>.synchronous_stability_loss: written only when computed */
static void put_floquet_event(builder *b, json_t *o, const rbs_method_result *m)
{
    const rbs_floquet_event *F = &m->floquet;
    if (!F->computed)
        return;
    json_t *e = rbs_rj_chk(b, json_object());
    rbs_rj_put_obj(b, e, F, rbs_rj_floq_event, rbs_rj_floq_event_n);
    if (F->tol_a > 0.0) { /* the located speed at the run's tolerance and at a tighter one */
        json_t *tc = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, tc, F, rbs_rj_floq_tolcheck, rbs_rj_floq_tolcheck_n);
        rbs_rj_put(b, tc, "difference", rbs_rj_num(b, F->speed_b - F->speed_a));
        rbs_rj_put(b, e, "tolerance_check", tc);
    }
    if (isfinite(F->ev.value)) { /* issue 22: hysteresis bracket, criticality fit */
        json_t *h = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, h, F, rbs_rj_floq_hyst, rbs_rj_floq_hyst_n);
        const int br = F->hyst_status == RBS_HYST_BRACKET, lc = F->hyst_status == RBS_HYST_LOCATED;
        rbs_rj_put(b, h, "width_min", rbs_rj_num(b, br ? F->ev.value - F->regain_hi : lc ? F->ev.value - F->return_hi
                                       : F->hyst_status == RBS_HYST_NONE ? 0.0 : NAN));
        rbs_rj_put(b, h, "width_max", rbs_rj_num(b, br ? F->ev.value - F->regain_lo : lc ? F->ev.value - F->return_lo
                                       : F->hyst_status == RBS_HYST_NONE ? 0.0 : NAN));
        if (isfinite(F->return_lo)) {
            json_t *lr = rbs_rj_chk(b, json_object());
            rbs_rj_put_obj(b, lr, F, rbs_rj_floq_return, rbs_rj_floq_return_n);
            rbs_rj_put(b, lr, "speed", rbs_rj_num(b, 0.5 * (F->return_lo + F->return_hi)));
            rbs_rj_put(b, h, "located_return", lr);
        }
        rbs_rj_put(b, e, "hysteresis", h);
        json_t *fit = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, fit, F, rbs_rj_floq_fit, rbs_rj_floq_fit_n);
        rbs_rj_put(b, e, "criticality_fit", fit);
    }
    const size_t nx = F->n_crossings < RBS_FLOQ_MAX_CROSSINGS ? F->n_crossings : RBS_FLOQ_MAX_CROSSINGS;
    rbs_rj_put(b, e, "crossings",
        rbs_rj_obj_array(b, F->crossings, nx, sizeof F->crossings[0], rbs_rj_floq_crossing, rbs_rj_floq_crossing_n));
    rbs_rj_put(b, o, rbs_event_key(RBS_EV_SYNC_LOSS), e);
}

/* methods.<m>.periodic_windows [{start, stop, period, period_max, speeds, below, above, spread_below,
 * spread_above, return_max, distinct_points, line_order, line_amplitude}] and
 * methods.<m>.threshold_sensitivity {half, double: {threshold, critical_speed, bifurcation_speed,
 * oil_whirl_speed, coastdown_return_speed, periodic_windows [{start, stop, period, period_max, speeds}]}}
 * (rbs_analysis_annotate): written only when computed, read back optionally (read_annotations). */
const char *const rbs_rj_sens_case[2] = {"half", "double"};
const int rbs_rj_sens_events[3] = {RBS_EV_CRITICAL, RBS_EV_BIFURCATION, RBS_EV_OIL_WHIRL};
static void put_annotations(builder *b, json_t *o, const rbs_method_result *m)
{
    if (!m->annotated)
        return;
    json_t *sens = rbs_rj_chk(b, json_object());
    for (int k = -1; k < 2; k++) {
        const rbs_periodic_window *W = k < 0 ? m->windows : m->sensitivity[k].windows;
        const size_t nw = k < 0 ? m->n_windows : m->sensitivity[k].n_windows;
        json_t *arr = rbs_rj_chk(b, json_array());
        for (size_t i = 0; i < nw && i < RBS_MAX_WINDOWS && arr; i++) {
            json_t *x = rbs_rj_chk(b, json_object());
            rbs_rj_put(b, x, "start", rbs_rj_num(b, W[i].start));
            rbs_rj_put(b, x, "stop", rbs_rj_num(b, W[i].stop));
            rbs_rj_put(b, x, "period", rbs_rj_uint(b, (unsigned)W[i].period));
            rbs_rj_put(b, x, "period_max", rbs_rj_uint(b, (unsigned)W[i].period_max));
            rbs_rj_put(b, x, "speeds", rbs_rj_uint(b, W[i].n_speeds));
            if (k < 0) {
                rbs_rj_put(b, x, "below", rbs_rj_num(b, W[i].below));
                rbs_rj_put(b, x, "above", rbs_rj_num(b, W[i].above));
                rbs_rj_put(b, x, "spread_below", rbs_rj_num(b, W[i].spread_below));
                rbs_rj_put(b, x, "spread_above", rbs_rj_num(b, W[i].spread_above));
                rbs_rj_put(b, x, "return_max", rbs_rj_num(b, W[i].return_max));
                rbs_rj_put(b, x, "distinct_points", rbs_rj_uint(b, W[i].distinct));
                rbs_rj_put(b, x, "line_order", rbs_rj_num(b, W[i].line_order));
                rbs_rj_put(b, x, "line_amplitude", rbs_rj_num(b, W[i].line_amp));
            }
            rbs_rj_push(b, arr, x);
        }
        if (k < 0) {
            rbs_rj_put(b, o, "periodic_windows", arr);
            continue;
        }
        const rbs_threshold_case *T = &m->sensitivity[k];
        json_t *t = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, t, "threshold", rbs_rj_num(b, T->threshold));
        for (int e = 0; e < 3; e++)
            rbs_rj_put(b, t, rbs_event_key(rbs_rj_sens_events[e]), rbs_rj_num(b, T->events[rbs_rj_sens_events[e]]));
        rbs_rj_put(b, t, "coastdown_return_speed", rbs_rj_num(b, T->coastdown_return));
        rbs_rj_put(b, t, "periodic_windows", arr);
        rbs_rj_put(b, sens, rbs_rj_sens_case[k], t);
    }
    rbs_rj_put(b, o, "threshold_sensitivity", sens);
}

static json_t *build_speed(builder *b, const rbs_speed_result *s)
{
    json_t *o = rbs_rj_chk(b, json_object());
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    put_fields(b, o, s, fs, nf);
    rbs_rj_put(b, o, "poincare", bulk(b, s->poincare, s->n_poincare, RBS_NPC));
    rbs_rj_put(b, o, "spectrum_y1", bulk(b, s->spectrum_y1, s->n_spectrum, 0));
    rbs_rj_put(b, o, "spectrum_y2", bulk(b, s->spectrum_y2, s->n_spectrum, 0));
    if (s->n_fullspec) {
        rbs_rj_put(b, o, "full_spectrum_disk", bulk(b, s->fullspec_disk, s->n_fullspec, 0));
        rbs_rj_put(b, o, "full_spectrum_journal", bulk(b, s->fullspec_journal, s->n_fullspec, 0));
    }
    put_floquet_speed(b, o, s);
    return o;
}

static json_t *build_method(builder *b, const rbs_method_result *m)
{
    json_t *o = rbs_rj_chk(b, json_object());
    json_t *ev = rbs_rj_chk(b, json_object());
    char key[64];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        const rbs_event *E = &m->events[e];
        rbs_rj_put(b, ev, rbs_event_key(e), rbs_rj_num(b, E->value));
        if (!isfinite(E->value)) {
            snprintf(key, sizeof key, "%s_reason", rbs_event_key(e));
            rbs_rj_put(b, ev, key, rbs_rj_str(b, E->reason[0] ? E->reason : "not found in the speed range"));
        }
        snprintf(key, sizeof key, "%s_rule", rbs_event_key(e));
        rbs_rj_put(b, ev, key, rbs_rj_str(b, E->rule));
        snprintf(key, sizeof key, "%s_evidence", rbs_event_key(e));
        rbs_rj_put(b, ev, key, rbs_rj_str(b, E->evidence));
    }
    rbs_rj_put(b, o, "events", ev);
    put_floquet_event(b, o, m);
    size_t nf;
    const rbs_field *fs = rbs_method_fields(&nf);
    put_fields(b, o, m, fs, nf);
    put_annotations(b, o, m);
    json_t *sp = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < m->n_speeds && m->speeds && sp; i++)
        rbs_rj_push(b, sp, build_speed(b, &m->speeds[i]));
    rbs_rj_put(b, o, "speeds", sp);
    json_t *md = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < m->n_speeds && m->modes && md; i++) {
        const rbs_modes *M = &m->modes[i];
        size_t n = M->n > 6 ? 6 : M->n;
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, x, "speed", rbs_rj_num(b, M->speed));
        rbs_rj_put(b, x, "wd", rbs_rj_num_array(b, M->wd, n));
        rbs_rj_put(b, x, "logdec", rbs_rj_num_array(b, M->logdec, n));
        rbs_rj_put(b, x, "max_re", rbs_rj_num(b, M->max_re));
        rbs_rj_put(b, x, "equilibrium", rbs_rj_num_array(b, M->equilibrium, 4));
        rbs_rj_push(b, md, x);
    }
    rbs_rj_put(b, o, "modes", md);
    json_t *hs = rbs_rj_chk(b, json_array());
    for (size_t i = 0; i < m->n_hist && m->hist && hs; i++) {
        const rbs_history *H = &m->hist[i];
        json_t *x = rbs_rj_chk(b, json_object());
        rbs_rj_put(b, x, "speed", rbs_rj_num(b, H->speed));
        rbs_rj_put(b, x, "samples_per_rev", rbs_rj_uint(b, H->spr));
        rbs_rj_put(b, x, "rev0", rbs_rj_uint(b, H->rev0));
        rbs_rj_put(b, x, "data", bulk(b, H->data, H->n, RBS_NPC));
        rbs_rj_push(b, hs, x);
    }
    rbs_rj_put(b, o, "histories", hs);
    if (m->coast) {
        /* the coast-down branch: speeds in run order (descending), the same records as "speeds" */
        json_t *cd = rbs_rj_chk(b, json_object());
        json_t *cs = rbs_rj_chk(b, json_array());
        for (size_t i = 0; i < m->n_coast && cs; i++)
            rbs_rj_push(b, cs, build_speed(b, &m->coast[i]));
        rbs_rj_put(b, cd, "speeds", cs);
        rbs_rj_put(b, o, "coastdown", cd);
    }
    return o;
}

static json_t *build_root(builder *b, const rbs_results *r, int mask, const char *sidecar, json_t **sc)
{
    json_t *root = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, root, "tool_version", rbs_rj_str(b, r->tool_version));
    if (sidecar) {
        /* bytes and sha256 are added once the sidecar is complete (rbs_results_dumps_bulk) */
        sidecar_rec h = {.version = RBS_RESULTS_SIDECAR_VERSION};
        snprintf(h.file, sizeof h.file, "%s", sidecar);
        snprintf(h.format, sizeof h.format, "%s", rbs_rj_sidecar_format);
        snprintf(h.byte_order, sizeof h.byte_order, "%s", rbs_rj_sidecar_order);
        *sc = rbs_rj_chk(b, json_object());
        rbs_rj_put_obj(b, *sc, &h, rbs_rj_sidecar_head, rbs_rj_sidecar_head_n);
        rbs_rj_put_obj(b, *sc, &h, rbs_rj_sidecar_order_row, 1);
        rbs_rj_put(b, root, "sidecar", *sc);
    }
    rbs_rj_put(b, root, "variant", build_variant(b, r));
    rbs_rj_put(b, root, "sweep", build_sweep(b, r));
    json_t *rep = rbs_rj_chk(b, json_object());
    rbs_rj_put(b, rep, "template", rbs_rj_str(b, r->template_name));
    size_t nrs = r->n_report_speeds > 32 ? 32 : r->n_report_speeds;
    rbs_rj_put(b, rep, "speeds", rbs_rj_num_array(b, r->report_speeds, nrs));
    if (r->reference[0]) /* only when the variant names one */
        rbs_rj_put(b, rep, "reference", rbs_rj_str(b, r->reference));
    if (r->revision[0]) /* the administration fields, only when given */
        rbs_rj_put(b, rep, "revision", rbs_rj_str(b, r->revision));
    if (r->prepared[0])
        rbs_rj_put(b, rep, "prepared", rbs_rj_str(b, r->prepared));
    if (r->checked[0])
        rbs_rj_put(b, rep, "checked", rbs_rj_str(b, r->checked));
    rbs_rj_put(b, root, "report", rep);
    rbs_rj_put(b, root, "timings", build_timings(b, r, mask));
    json_t *ms = rbs_rj_chk(b, json_object());
    const rbs_method_result *mr[RBS_MAX_METHODS];
    const size_t nm = rbs_results_ranked(r, mr, RBS_MAX_METHODS);
    for (size_t k = 0; k < nm; k++)
        rbs_rj_put(b, ms, mr[k]->name, build_method(b, mr[k]));
    rbs_rj_put(b, root, "methods", ms);
    rbs_rj_build_verdict(b, root, ms, r);
    return root;
}

/* One line: no indentation (it was a third of the indented file), jansson's ", " and ": " separators
 * kept (2 bytes per value, and the file stays readable by grep/awk patterns such as "motion": "period-1"),
 * 17 significant digits (shortest round-trip printing saves little: the values are genuinely 16-17 digits). */
#define DUMP_FLAGS (JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17) | JSON_ENSURE_ASCII)

/* The tree as text with a trailing newline (text-file convention); takes the reference of root. */
static int dump_tree(json_t *root, char **out, size_t *len, rbs_error *err)
{
    char *s = json_dumps(root, DUMP_FLAGS);
    json_decref(root);
    if (!s)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory serialising results.json");
    size_t n = strlen(s);
    char *t = realloc(s, n + 2);
    if (!t) {
        free(s);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory serialising results.json");
    }
    t[n] = '\n';
    t[n + 1] = '\0';
    *out = t;
    if (len)
        *len = n + 1;
    return RBS_OK;
}

int rbs_results_dumps(const rbs_results *r, int mask_timings, char **out, size_t *len, rbs_error *err)
{
    if (!r || !out)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_dumps: bad argument");
    *out = NULL;
    builder b = {0};
    json_t *root = build_root(&b, r, mask_timings, NULL, NULL);
    if (b.failed || !root) {
        json_decref(root);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory building results.json");
    }
    return dump_tree(root, out, len, err);
}

/* a plain file name (the sidecar lives beside results.json) */
int rbs_rj_plain_name(const char *s)
{
    return s && s[0] && !strchr(s, '/') && strcmp(s, ".") && strcmp(s, "..") && strlen(s) < 256;
}

int rbs_results_dumps_bulk(const rbs_results *r, int mask_timings, const char *sidecar_name, char **json,
                           size_t *json_len, unsigned char **bin, size_t *bin_len, rbs_error *err)
{
    if (!r || !json || !bin || !bin_len || !rbs_rj_plain_name(sidecar_name))
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_dumps_bulk: bad argument");
    *json = NULL;
    *bin = NULL;
    *bin_len = 0;
    rbs_buf sb = {0};
    unsigned char hdr[RBS_RESULTS_SIDECAR_HEADER] = {0};
    memcpy(hdr, rbs_rj_sidecar_magic, sizeof rbs_rj_sidecar_magic);
    hdr[8] = (unsigned char)RBS_RESULTS_SIDECAR_VERSION; /* uint32 LE; bytes 9..15 stay 0 */
    rbs_buf_append(&sb, hdr, sizeof hdr);
    builder b = {.bin = &sb};
    json_t *sc = NULL;
    json_t *root = build_root(&b, r, mask_timings, sidecar_name, &sc);
    if (!b.failed && root && sc) {
        sidecar_rec t = {.bytes = sb.len};
        if (rbs_hash_buffer(sb.data, sb.len, t.sha256, err) != RBS_OK) {
            json_decref(root);
            rbs_buf_release(&sb);
            return err ? err->status : RBS_EIO;
        }
        rbs_rj_put_obj(&b, sc, &t, rbs_rj_sidecar_tail, rbs_rj_sidecar_tail_n);
    }
    if (b.failed || !root || sb.failed) {
        json_decref(root);
        rbs_buf_release(&sb);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory building results.json");
    }
    int st = dump_tree(root, json, json_len, err);
    if (st != RBS_OK) {
        rbs_buf_release(&sb);
        return st;
    }
    size_t n = 0;
    *bin = (unsigned char *)rbs_buf_take(&sb, &n);
    *bin_len = n;
    return RBS_OK;
}

int rbs_results_write_atomic(const char *path, const void *data, size_t len, rbs_error *err)
{
    return rbs_file_write(path, data, len, err); /* the one atomic writer (output-path checks, fsyncs) */
}

/* The sidecar's name for results path: its last component with ".json" replaced by ".bin" (or ".bin"
 * appended); dir receives the folder part including the final '/' ("" for none). */
static int sidecar_of(const char *path, char *dir, size_t dlen, char *name, size_t nlen)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const size_t dl = (size_t)(base - path), bl = strlen(base);
    if (dl >= dlen || !bl)
        return 0;
    memcpy(dir, path, dl);
    dir[dl] = '\0';
    const size_t stem = bl > 5 && !strcmp(base + bl - 5, ".json") ? bl - 5 : bl;
    if (stem + 5 > nlen)
        return 0;
    memcpy(name, base, stem);
    memcpy(name + stem, ".bin", 5);
    return rbs_rj_plain_name(name);
}

int rbs_results_write(const rbs_results *r, const char *path, int mask_timings, rbs_error *err)
{
    if (!r || !path)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_write: bad argument");
    char *s = NULL;
    size_t n = 0;
    int st;
    char dir[RBS_FILE_PATH_MAX], name[256];
    if (!strcmp(path, "-") || !sidecar_of(path, dir, sizeof dir, name, sizeof name)) {
        /* standard output (or a name no sidecar can be derived from): the inline form, one file */
        st = rbs_results_dumps(r, mask_timings, &s, &n, err);
        if (st == RBS_OK)
            st = rbs_results_write_atomic(path, s, n, err);
        free(s);
        return st;
    }
    unsigned char *bin = NULL;
    size_t bl = 0;
    st = rbs_results_dumps_bulk(r, mask_timings, name, &s, &n, &bin, &bl, err);
    if (st == RBS_OK) {
        /* the sidecar first: a results.json is never left naming a sidecar that was not written */
        char bp[RBS_FILE_PATH_MAX + 256];
        snprintf(bp, sizeof bp, "%s%s", dir, name);
        st = rbs_results_write_atomic(bp, bin, bl, err);
    }
    if (st == RBS_OK)
        st = rbs_results_write_atomic(path, s, n, err);
    free(s);
    free(bin);
    return st;
}

/* ------------------------------------------------------------------------------------------------ */
/* CSV                                                                                              */

int rbs_results_write_csv(FILE *f, const rbs_method_result *mr, rbs_error *err)
{
    if (!f || !mr)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_write_csv: bad argument");
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    int first = 1;
    for (size_t i = 0; i < nf; i++)
        for (size_t k = 0; k < fs[i].n && fs[i].csv[0]; k++, first = 0)
            fprintf(f, "%s%s", first ? "" : ",", fs[i].csv[k]);
    fputc('\n', f);
    for (size_t j = 0; j < mr->n_speeds; j++) {
        const rbs_speed_result *s = &mr->speeds[j];
        first = 1;
        for (size_t i = 0; i < nf; i++) {
            const rbs_field *F = &fs[i];
            for (size_t k = 0; k < F->n && F->csv[0]; k++, first = 0) {
                if (!first)
                    fputc(',', f);
                switch (F->type) {
                case RBS_FT_REAL:
                case RBS_FT_REAL_OPT:
                case RBS_FT_REAL_REQ: fprintf(f, F->fmt, rbs_rj_field_real(s, F, k)); break;
                case RBS_FT_UINT: fprintf(f, F->fmt, rbs_rj_field_uint(s, F, k)); break;
                case RBS_FT_COUNT: fprintf(f, F->fmt, rbs_rj_field_int(s, F, k)); break;
                default: fprintf(f, F->fmt, rbs_names_name(rbs_rj_names_of(F->type), rbs_rj_field_int(s, F, k))); break;
                }
            }
        }
        fputc('\n', f);
    }
    if (ferror(f))
        return rbs_error_set(err, RBS_EIO, "writing the CSV table failed");
    return RBS_OK;
}

