/* results.c — results.json, the hand-over between the sweep stage and the rendering stage (SPEC §8):
 * the jansson writer and strict reader of the results data model (rbs/result.h), and the per-method
 * CSV tables.
 *
 * Method
 *   Writer: builds one jansson tree with keys inserted in a fixed order and dumps it with
 *   JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17) | JSON_INDENT(1), so the same results give the same
 *   bytes and every double round-trips exactly (17 significant digits, strtod on the way back).
 *   Non-finite numbers are never written as numbers: they become null (events also carry a
 *   "<key>_reason" string beside the null). The file is written atomically: a temporary
 *   DIR/.NAME.XXXXXX from mkstemp in the destination folder, write, fsync, rename; on any failure the
 *   temporary file is unlinked and nothing is left behind.
 *   Reader: json_loadb, then a walk that keeps the JSON path of the value being read, so every
 *   missing or mistyped field is an error naming it, e.g.
 *   "results.json: methods.vp.speeds[3].amplitude.x1: expected a number, found string".
 *   Keys the reader does not know are ignored (newer writers may add fields).
 *   write -> read -> write is byte-identical (tests/test_results.c).
 *   Floquet analysis (rbs_periodic_sweep): a speed's "floquet" object and a method's
 *   "synchronous_stability_loss" object are written by hand (nested arrays, names of the bifurcation type
 *   and criticality), only when computed, and read back optionally (files without them read as "not
 *   computed"); mistyped values are errors naming their path like the rest.
 *   The fixed fields of a speed and a method are not named here: the writer, the reader and the CSV
 *   walk the rows of RBS_SPEED_FIELDS and RBS_METHOD_FIELDS (rbs/result_fields.h, as data from
 *   rbs_speed_fields() and rbs_method_fields()).
 *
 * References: jansson 2.14 API (json_dumps flags, json_loadb, json_error_t); POSIX mkstemp/fsync/rename. */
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

#include "rbs/model.h"
#include "rbs/result_fields.h"
#include "rbs/sim.h"

static const char *const VP_KEYS[] = {"v_z", "z", "tau"};
/* order of the methods in the file */
static const int METHOD_ORDER[RBS_NMETHODS] = {RBS_METHOD_VP, RBS_METHOD_TRAD};

/* name table of a field type with names (motion, outcome), else -1 */
static int names_of(int type)
{
    return type == RBS_FT_MOTION ? RBS_NAMES_MOTION : type == RBS_FT_OUTCOME ? RBS_NAMES_OUTCOME : -1;
}

static double field_real(const void *rec, const rbs_field *f, size_t k)
{
    double v;
    memcpy(&v, (const char *)rec + f->offset + k * sizeof v, sizeof v);
    return v;
}

static unsigned field_uint(const void *rec, const rbs_field *f, size_t k)
{
    unsigned v;
    memcpy(&v, (const char *)rec + f->offset + k * sizeof v, sizeof v);
    return v;
}

static int field_int(const void *rec, const rbs_field *f, size_t k)
{
    int v;
    memcpy(&v, (const char *)rec + f->offset + k * sizeof v, sizeof v);
    return v;
}

static void *field_at(void *rec, const rbs_field *f, size_t k, size_t size)
{
    return (char *)rec + f->offset + k * size;
}

/* ------------------------------------------------------------------------------------------------ */
/* writer                                                                                           */

/* Building the tree: any allocation failure marks the builder failed; checked once at the end. */
typedef struct builder {
    int failed;
} builder;

static json_t *chk(builder *b, json_t *v)
{
    if (!v)
        b->failed = 1;
    return v;
}

static void put(builder *b, json_t *obj, const char *key, json_t *v)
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

static void push(builder *b, json_t *arr, json_t *v)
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
static json_t *num(builder *b, double v)
{
    return chk(b, isfinite(v) ? json_real(v) : json_null());
}

static json_t *uint_(builder *b, unsigned long long v)
{
    return chk(b, json_integer((json_int_t)v));
}

static json_t *str(builder *b, const char *s)
{
    /* json_string rejects invalid UTF-8: fall back to a marker rather than losing the whole file */
    json_t *v = json_string(s ? s : "");
    if (!v)
        v = json_string("(invalid UTF-8)");
    return chk(b, v);
}

static json_t *num_array(builder *b, const double *v, size_t n)
{
    json_t *a = chk(b, json_array());
    for (size_t i = 0; i < n && a; i++)
        push(b, a, num(b, v[i]));
    return a;
}

static json_t *rows_array(builder *b, const double *v, size_t rows, size_t cols)
{
    json_t *a = chk(b, json_array());
    for (size_t i = 0; i < rows && a; i++)
        push(b, a, num_array(b, v + i * cols, cols));
    return a;
}

static json_t *build_variant(builder *b, const rbs_results *r)
{
    json_t *v = chk(b, json_object());
    put(b, v, "name", str(b, r->variant_name));
    put(b, v, "description", str(b, r->variant_description));
    put(b, v, "path", str(b, r->variant_path));
    put(b, v, "samples_path", str(b, r->samples_path));
    put(b, v, "ini_sha256", str(b, r->ini_sha256));
    put(b, v, "samples_sha256", str(b, r->samples_sha256));
    json_t *params = chk(b, json_array());
    for (size_t i = 0; i < r->n_params && params; i++) {
        json_t *p = chk(b, json_object());
        put(b, p, "section", str(b, r->params[i].section));
        put(b, p, "key", str(b, r->params[i].key));
        put(b, p, "unit", str(b, r->params[i].unit));
        if (r->params[i].text[0])
            put(b, p, "text", str(b, r->params[i].text));
        else
            put(b, p, "value", num(b, r->params[i].value));
        push(b, params, p);
    }
    put(b, v, "parameters", params);
    json_t *s = chk(b, json_object());
    put(b, s, "stand_in", chk(b, json_boolean(r->samples_stand_in)));
    put(b, s, "note", str(b, r->samples_note));
    put(b, s, "kernel", str(b, r->kernel));
    put(b, s, "rows", rows_array(b, r->samples, r->samples ? r->n_samples : 0, 5));
    json_t *rms = chk(b, json_object()), *mx = chk(b, json_object());
    for (int k = 0; k < 3; k++) {
        put(b, rms, VP_KEYS[k], num(b, r->loo_rms[k]));
        put(b, mx, VP_KEYS[k], num(b, r->loo_max[k]));
    }
    put(b, s, "loo_rms", rms);
    put(b, s, "loo_max", mx);
    put(b, v, "samples", s);
    put(b, v, "seal_shaft_ratio", num(b, r->seal_shaft_ratio));
    put(b, v, "e_formula", str(b, r->e_formula_paper ? "paper" : "childs"));
    return v;
}

static json_t *build_sweep(builder *b, const rbs_results *r)
{
    json_t *s = chk(b, json_object());
    put(b, s, "start", num(b, r->start));
    put(b, s, "stop", num(b, r->stop));
    put(b, s, "step", num(b, r->step));
    put(b, s, "revolutions", uint_(b, r->revolutions));
    put(b, s, "transient", uint_(b, r->transient));
    put(b, s, "tolerance", num(b, r->tolerance));
    put(b, s, "mode", str(b, r->mode));
    put(b, s, "spectrum_samples_per_rev", uint_(b, r->spectrum_spr));
    put(b, s, "spectrum_order_step", num(b, r->spectrum_order_step));
    put(b, s, "early_exit", chk(b, json_boolean(r->early_exit)));
    return s;
}

static json_t *build_timings(builder *b, const rbs_results *r, int mask)
{
    json_t *t = chk(b, json_object());
    put(b, t, "wall_seconds", num(b, mask ? 0.0 : r->wall_seconds));
    put(b, t, "threads", uint_(b, mask ? 0u : r->threads));
    put(b, t, "ranks", uint_(b, mask ? 0u : r->ranks));
    /* MPI: per-rank busy seconds; masked, the arrays are empty (their length is the rank count) */
    const size_t nrb = mask || !r->rank_busy || !r->rank_cpu ? 0 : r->n_rank_busy;
    put(b, t, "finish_seconds", num(b, mask ? 0.0 : r->finish_seconds));
    put(b, t, "rank_busy_seconds", num_array(b, r->rank_busy, nrb));
    put(b, t, "rank_cpu_seconds", num_array(b, r->rank_cpu, nrb));
    for (int k = 0; k < RBS_NMETHODS; k++) {
        const rbs_method_result *m = &r->methods[METHOD_ORDER[k]];
        if (!m->present)
            continue;
        json_t *o = chk(b, json_object());
        put(b, o, "wall_seconds", num(b, mask ? 0.0 : m->wall_seconds));
        put(b, o, "cpu_seconds", num(b, mask ? 0.0 : m->cpu_seconds));
        put(b, o, "rhs_evals", uint_(b, m->rhs_evals));
        if (m->floquet.computed) { /* nested, so masks of "cpu_seconds" lines (tests/mpi_mask.awk) cover it */
            json_t *fq = chk(b, json_object());
            put(b, fq, "cpu_seconds", num(b, mask ? 0.0 : m->floquet.cpu_seconds));
            put(b, o, "floquet", fq);
        }
        put(b, t, rbs_method_name(METHOD_ORDER[k]), o);
    }
    return t;
}

/* one element of a field as JSON */
static json_t *field_json(builder *b, const void *rec, const rbs_field *f, size_t k)
{
    switch (f->type) {
    case RBS_FT_REAL:
    case RBS_FT_REAL_REQ: return num(b, field_real(rec, f, k));
    case RBS_FT_UINT: return uint_(b, field_uint(rec, f, k));
    case RBS_FT_COUNT: return chk(b, json_integer(field_int(rec, f, k)));
    default: return str(b, rbs_names_name(names_of(f->type), field_int(rec, f, k)));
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
            put(b, obj, f->json, field_json(b, rec, f, 0));
        } else if (!f->keys[0]) {
            json_t *a = chk(b, json_array());
            for (size_t k = 0; k < f->n && a; k++)
                push(b, a, field_json(b, rec, f, k));
            put(b, obj, f->json, a);
        } else {
            if (!group || strcmp(gname, f->json)) {
                group = chk(b, json_object());
                gname = f->json;
                put(b, obj, f->json, group);
            }
            for (size_t k = 0; k < f->n && group; k++)
                put(b, group, f->keys[k], field_json(b, rec, f, k));
            continue;
        }
        group = NULL;
    }
}

/* Floquet analysis (rbs_periodic_sweep): a speed's "floquet" object, written only when computed */
static const char *const FLOQ_STATUS[] = {"none", "converged", "failed"};

static void put_floquet_speed(builder *b, json_t *o, const rbs_speed_result *s)
{
    if (s->floquet_status != RBS_FLOQ_OK && s->floquet_status != RBS_FLOQ_FAILED)
        return;
    json_t *f = chk(b, json_object());
    put(b, f, "status", str(b, FLOQ_STATUS[s->floquet_status]));
    put(b, f, "period", uint_(b, s->floquet_period));
    put(b, f, "max_abs", num(b, s->floquet_max_abs));
    put(b, f, "critical_arg", num(b, s->floquet_crit_arg));
    put(b, f, "newton_iterations", uint_(b, s->floquet_iterations));
    put(b, f, "residual", num(b, s->floquet_residual));
    put(b, f, "evaluations", uint_(b, s->floquet_nfev));
    put(b, f, "multipliers_re", num_array(b, s->floquet_mu_re, 12));
    put(b, f, "multipliers_im", num_array(b, s->floquet_mu_im, 12));
    put(b, o, "floquet", f);
}

/* methods.<m>.synchronous_stability_loss: the event (rule, evidence, reason as the other events) and the
 * numbers of the Floquet analysis; written only when computed */
static void put_floquet_event(builder *b, json_t *o, const rbs_method_result *m)
{
    const rbs_floquet_event *F = &m->floquet;
    if (!F->computed)
        return;
    json_t *e = chk(b, json_object());
    put(b, e, "speed", num(b, F->ev.value));
    if (!isfinite(F->ev.value))
        put(b, e, "speed_reason", str(b, F->ev.reason[0] ? F->ev.reason : "not found in the speed range"));
    put(b, e, "rule", str(b, F->ev.rule));
    put(b, e, "evidence", str(b, F->ev.evidence));
    put(b, e, "type", str(b, rbs_names_name(RBS_NAMES_BIF, F->type)));
    put(b, e, "bracket", num(b, F->bracket));
    json_t *mu = chk(b, json_object());
    put(b, mu, "re", num(b, F->mu_re));
    put(b, mu, "im", num(b, F->mu_im));
    put(b, mu, "abs", num(b, F->mu_abs));
    put(b, e, "critical_multiplier", mu);
    put(b, e, "torus_ratio", num(b, F->ratio));
    put(b, e, "line_order", num(b, F->line_order));
    put(b, e, "line_share", num(b, F->line_share));
    put(b, e, "sweep_line_order", num(b, F->sweep_line_order));
    put(b, e, "sweep_line_speed", num(b, F->sweep_line_speed));
    put(b, e, "criticality", str(b, rbs_names_name(RBS_NAMES_CRIT, F->criticality)));
    put(b, e, "criticality_jump", num(b, F->crit_jump));
    put(b, e, "criticality_slope", num(b, F->crit_slope));
    put(b, e, "criticality_points", uint_(b, F->crit_used));
    put(b, e, "return_speed", num(b, F->return_speed));
    put(b, e, "hysteresis_width", num(b, F->hysteresis));
    if (!isfinite(F->hysteresis))
        put(b, e, "hysteresis_reason", str(b, F->hysteresis_reason[0] ? F->hysteresis_reason : "not computed"));
    put(b, e, "orbits", uint_(b, F->orbits));
    put(b, e, "failed_solves", uint_(b, F->failures));
    put(b, e, "newton_iterations_max", uint_(b, F->max_iterations));
    put(b, e, "residual_max", num(b, F->max_residual));
    put(b, e, "evaluations", uint_(b, F->nfev));
    put(b, e, "locate_solves", uint_(b, F->locate_solves));
    json_t *xs = chk(b, json_array());
    for (size_t i = 0; i < F->n_crossings && i < RBS_FLOQ_MAX_CROSSINGS && xs; i++) {
        const rbs_floquet_crossing *X = &F->crossings[i];
        json_t *x = chk(b, json_object());
        put(b, x, "speed", num(b, X->speed));
        put(b, x, "bracket", num(b, X->bracket));
        put(b, x, "type", str(b, rbs_names_name(RBS_NAMES_BIF, X->type)));
        put(b, x, "direction", str(b, X->direction > 0 ? "loss" : "regain"));
        put(b, x, "mu_re", num(b, X->mu_re));
        put(b, x, "mu_im", num(b, X->mu_im));
        put(b, x, "ratio", num(b, X->ratio));
        push(b, xs, x);
    }
    put(b, e, "crossings", xs);
    put(b, o, rbs_event_key(RBS_EV_SYNC_LOSS), e);
}

static json_t *build_speed(builder *b, const rbs_speed_result *s)
{
    json_t *o = chk(b, json_object());
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    put_fields(b, o, s, fs, nf);
    put(b, o, "poincare", rows_array(b, s->poincare, s->poincare ? s->n_poincare : 0, RBS_NPC));
    put(b, o, "spectrum_y1", num_array(b, s->spectrum_y1, s->spectrum_y1 ? s->n_spectrum : 0));
    put(b, o, "spectrum_y2", num_array(b, s->spectrum_y2, s->spectrum_y2 ? s->n_spectrum : 0));
    put_floquet_speed(b, o, s);
    return o;
}

static json_t *build_method(builder *b, const rbs_method_result *m)
{
    json_t *o = chk(b, json_object());
    json_t *ev = chk(b, json_object());
    char key[64];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        const rbs_event *E = &m->events[e];
        put(b, ev, rbs_event_key(e), num(b, E->value));
        if (!isfinite(E->value)) {
            snprintf(key, sizeof key, "%s_reason", rbs_event_key(e));
            put(b, ev, key, str(b, E->reason[0] ? E->reason : "not found in the speed range"));
        }
        snprintf(key, sizeof key, "%s_rule", rbs_event_key(e));
        put(b, ev, key, str(b, E->rule));
        snprintf(key, sizeof key, "%s_evidence", rbs_event_key(e));
        put(b, ev, key, str(b, E->evidence));
    }
    put(b, o, "events", ev);
    put_floquet_event(b, o, m);
    size_t nf;
    const rbs_field *fs = rbs_method_fields(&nf);
    put_fields(b, o, m, fs, nf);
    json_t *sp = chk(b, json_array());
    for (size_t i = 0; i < m->n_speeds && m->speeds && sp; i++)
        push(b, sp, build_speed(b, &m->speeds[i]));
    put(b, o, "speeds", sp);
    json_t *md = chk(b, json_array());
    for (size_t i = 0; i < m->n_speeds && m->modes && md; i++) {
        const rbs_modes *M = &m->modes[i];
        size_t n = M->n > 6 ? 6 : M->n;
        json_t *x = chk(b, json_object());
        put(b, x, "speed", num(b, M->speed));
        put(b, x, "wd", num_array(b, M->wd, n));
        put(b, x, "logdec", num_array(b, M->logdec, n));
        put(b, x, "max_re", num(b, M->max_re));
        put(b, x, "equilibrium", num_array(b, M->equilibrium, 4));
        push(b, md, x);
    }
    put(b, o, "modes", md);
    json_t *hs = chk(b, json_array());
    for (size_t i = 0; i < m->n_hist && m->hist && hs; i++) {
        const rbs_history *H = &m->hist[i];
        json_t *x = chk(b, json_object());
        put(b, x, "speed", num(b, H->speed));
        put(b, x, "samples_per_rev", uint_(b, H->spr));
        put(b, x, "rev0", uint_(b, H->rev0));
        put(b, x, "data", rows_array(b, H->data, H->data ? H->n : 0, RBS_NPC));
        push(b, hs, x);
    }
    put(b, o, "histories", hs);
    return o;
}

static json_t *build_root(builder *b, const rbs_results *r, int mask)
{
    json_t *root = chk(b, json_object());
    put(b, root, "tool_version", str(b, r->tool_version));
    put(b, root, "variant", build_variant(b, r));
    put(b, root, "sweep", build_sweep(b, r));
    json_t *rep = chk(b, json_object());
    put(b, rep, "template", str(b, r->template_name));
    size_t nrs = r->n_report_speeds > 32 ? 32 : r->n_report_speeds;
    put(b, rep, "speeds", num_array(b, r->report_speeds, nrs));
    put(b, root, "report", rep);
    put(b, root, "timings", build_timings(b, r, mask));
    json_t *ms = chk(b, json_object());
    for (int k = 0; k < RBS_NMETHODS; k++) {
        const rbs_method_result *m = &r->methods[METHOD_ORDER[k]];
        if (m->present)
            put(b, ms, rbs_method_name(METHOD_ORDER[k]), build_method(b, m));
    }
    put(b, root, "methods", ms);
    return root;
}

int rbs_results_dumps(const rbs_results *r, int mask_timings, char **out, size_t *len, rbs_error *err)
{
    if (!r || !out)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_dumps: bad argument");
    *out = NULL;
    builder b = {0};
    json_t *root = build_root(&b, r, mask_timings);
    if (b.failed || !root) {
        json_decref(root);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory building results.json");
    }
    char *s = json_dumps(root, JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17) | JSON_INDENT(1) | JSON_ENSURE_ASCII);
    json_decref(root);
    if (!s)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory serialising results.json");
    /* json_dumps has no trailing newline; add one (text-file convention). */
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

int rbs_results_write_atomic(const char *path, const void *data, size_t len, rbs_error *err)
{
    if (!path || !*path)
        return rbs_error_set(err, RBS_EINVAL, "atomic write: empty path");
    size_t pl = strlen(path);
    const char *slash = strrchr(path, '/');
    size_t dl = slash ? (size_t)(slash - path) + 1 : 0;
    const char *base = slash ? slash + 1 : path;
    if (!*base)
        return rbs_error_set(err, RBS_EINVAL, "%s: is a directory name, not a file", path);
    char *tmp = malloc(pl + 16);
    if (!tmp)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    memcpy(tmp, path, dl);
    snprintf(tmp + dl, pl + 16 - dl, ".%s.XXXXXX", base);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        free(tmp);
        return rbs_error_set(err, RBS_EIO, "%s: cannot create a temporary file in its folder: %s", path, strerror(e));
    }
    const char *p = data;
    size_t left = len;
    int e = 0;
    while (left > 0) {
        ssize_t w = write(fd, p, left);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            e = errno;
            break;
        }
        p += w;
        left -= (size_t)w;
    }
    if (!e && fchmod(fd, 0644) != 0)
        e = errno;
    if (!e && fsync(fd) != 0)
        e = errno;
    if (close(fd) != 0 && !e)
        e = errno;
    if (!e && rename(tmp, path) != 0)
        e = errno;
    if (e) {
        unlink(tmp);
        free(tmp);
        return rbs_error_set(err, RBS_EIO, "%s: write failed: %s", path, strerror(e));
    }
    free(tmp);
    /* make the rename durable (best effort: some file systems refuse fsync on a directory) */
    char dir[4096];
    if (dl == 0)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)dl, path);
    int dfd = open(dir, O_RDONLY | O_DIRECTORY);
    if (dfd >= 0) {
        (void)fsync(dfd);
        close(dfd);
    }
    return RBS_OK;
}

int rbs_results_write(const rbs_results *r, const char *path, int mask_timings, rbs_error *err)
{
    char *s = NULL;
    size_t n = 0;
    int st = rbs_results_dumps(r, mask_timings, &s, &n, err);
    if (st != RBS_OK)
        return st;
    st = rbs_results_write_atomic(path, s, n, err);
    free(s);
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
                case RBS_FT_REAL_REQ: fprintf(f, F->fmt, field_real(s, F, k)); break;
                case RBS_FT_UINT: fprintf(f, F->fmt, field_uint(s, F, k)); break;
                case RBS_FT_COUNT: fprintf(f, F->fmt, field_int(s, F, k)); break;
                default: fprintf(f, F->fmt, rbs_names_name(names_of(F->type), field_int(s, F, k))); break;
                }
            }
        }
        fputc('\n', f);
    }
    if (ferror(f))
        return rbs_error_set(err, RBS_EIO, "writing the CSV table failed");
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* reader                                                                                           */

typedef struct rd {
    const char *name;
    rbs_error *err;
    int st;
    char path[512];
    size_t plen;
} rd;

/* path stack: enter a key or an index, leave restores the previous length */
static size_t enter_key(rd *c, const char *key)
{
    size_t old = c->plen;
    int n = snprintf(c->path + old, sizeof c->path - old, "%s%s", old ? "." : "", key);
    if (n > 0)
        c->plen = strlen(c->path);
    return old;
}

static size_t enter_index(rd *c, size_t i)
{
    size_t old = c->plen;
    int n = snprintf(c->path + old, sizeof c->path - old, "[%zu]", i);
    if (n > 0)
        c->plen = strlen(c->path);
    return old;
}

static void leave(rd *c, size_t old)
{
    c->plen = old;
    c->path[old] = '\0';
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "object";
    case JSON_ARRAY: return "array";
    case JSON_STRING: return "string";
    case JSON_INTEGER:
    case JSON_REAL: return "number";
    case JSON_TRUE:
    case JSON_FALSE: return "boolean";
    case JSON_NULL: return "null";
    }
    return "?";
}

static int failv(rd *c, const char *what, const json_t *v)
{
    if (c->st == RBS_OK) {
        if (v)
            c->st = rbs_error_set(c->err, RBS_EPARSE, "%s: %s: expected %s, found %s", c->name,
                                  c->plen ? c->path : "(top level)", what, type_name(v));
        else
            c->st = rbs_error_set(c->err, RBS_EPARSE, "%s: %s: missing (expected %s)", c->name,
                                  c->plen ? c->path : "(top level)", what);
    }
    return 0;
}

static int failm(rd *c, const char *msg)
{
    if (c->st == RBS_OK)
        c->st = rbs_error_set(c->err, RBS_EPARSE, "%s: %s: %s", c->name, c->plen ? c->path : "(top level)", msg);
    return 0;
}

/* The value under key, entering the path; on NULL the caller reports with failv. */
static json_t *field(rd *c, const json_t *obj, const char *key, size_t *old)
{
    *old = enter_key(c, key);
    return json_object_get(obj, key);
}

static int as_num(rd *c, const json_t *v, double *out, int nullable)
{
    if (v && json_is_number(v)) {
        *out = json_number_value(v);
        return 1;
    }
    if (v && nullable && json_is_null(v)) {
        *out = NAN;
        return 1;
    }
    return failv(c, nullable ? "a number or null" : "a number", v);
}

static int get_num(rd *c, const json_t *obj, const char *key, double *out, int nullable)
{
    size_t old;
    json_t *v = field(c, obj, key, &old);
    int ok = as_num(c, v, out, nullable);
    if (ok)
        leave(c, old);
    return ok;
}

/* whole number 0 .. max from v (path entered) */
static int as_uint(rd *c, const json_t *v, unsigned long long max, unsigned long long *out)
{
    if (!v || !json_is_integer(v))
        return failv(c, "a whole number", v);
    json_int_t i = json_integer_value(v);
    if (i < 0 || (unsigned long long)i > max) {
        char m[96];
        snprintf(m, sizeof m, "%lld out of range 0 .. %llu", (long long)i, max);
        return failm(c, m);
    }
    *out = (unsigned long long)i;
    return 1;
}

static int get_uint(rd *c, const json_t *obj, const char *key, unsigned long long max, unsigned long long *out)
{
    size_t old;
    json_t *v = field(c, obj, key, &old);
    if (!as_uint(c, v, max, out))
        return 0;
    leave(c, old);
    return 1;
}

static int get_unsigned(rd *c, const json_t *obj, const char *key, unsigned *out)
{
    unsigned long long v;
    if (!get_uint(c, obj, key, UINT_MAX, &v))
        return 0;
    *out = (unsigned)v;
    return 1;
}

static int get_bool(rd *c, const json_t *obj, const char *key, int *out)
{
    size_t old;
    json_t *v = field(c, obj, key, &old);
    if (!v || !json_is_boolean(v))
        return failv(c, "true or false", v);
    *out = json_is_true(v) ? 1 : 0;
    leave(c, old);
    return 1;
}

/* string of at most cap - 1 bytes from v (path entered) */
static int as_str(rd *c, const json_t *v, char *buf, size_t cap)
{
    if (!v || !json_is_string(v))
        return failv(c, "a string", v);
    size_t n = json_string_length(v);
    if (n >= cap) {
        char m[96];
        snprintf(m, sizeof m, "string too long (%zu bytes, at most %zu)", n, cap - 1);
        return failm(c, m);
    }
    if (memchr(json_string_value(v), '\0', n))
        return failm(c, "string contains a NUL character");
    memcpy(buf, json_string_value(v), n + 1);
    return 1;
}

static int get_str(rd *c, const json_t *obj, const char *key, char *buf, size_t cap)
{
    size_t old;
    json_t *v = field(c, obj, key, &old);
    if (!as_str(c, v, buf, cap))
        return 0;
    leave(c, old);
    return 1;
}

static json_t *get_obj(rd *c, const json_t *obj, const char *key, size_t *old)
{
    json_t *v = field(c, obj, key, old);
    if (!v || !json_is_object(v)) {
        failv(c, "an object", v);
        return NULL;
    }
    return v;
}

static json_t *get_arr(rd *c, const json_t *obj, const char *key, size_t *old)
{
    json_t *v = field(c, obj, key, old);
    if (!v || !json_is_array(v)) {
        failv(c, "an array", v);
        return NULL;
    }
    return v;
}

/* Fixed-length numeric array already entered (path points at it). */
static int read_fixed(rd *c, const json_t *a, double *out, size_t n, int nullable)
{
    if (!a || !json_is_array(a))
        return failv(c, "an array", a);
    if (json_array_size(a) != n) {
        char m[96];
        snprintf(m, sizeof m, "expected %zu numbers, found %zu", n, json_array_size(a));
        return failm(c, m);
    }
    for (size_t i = 0; i < n; i++) {
        size_t o = enter_index(c, i);
        if (!as_num(c, json_array_get(a, i), &out[i], nullable))
            return 0;
        leave(c, o);
    }
    return 1;
}

/* Variable-length numeric array under key -> malloc'ed buffer (NULL when empty). */
static int get_vec(rd *c, const json_t *obj, const char *key, double **out, size_t *n, int nullable)
{
    size_t old;
    json_t *a = get_arr(c, obj, key, &old);
    if (!a)
        return 0;
    size_t k = json_array_size(a);
    double *v = NULL;
    if (k) {
        v = malloc(k * sizeof *v);
        if (!v)
            return failm(c, "out of memory");
        if (!read_fixed(c, a, v, k, nullable)) {
            free(v);
            return 0;
        }
    }
    *out = v;
    *n = k;
    leave(c, old);
    return 1;
}

/* Array of rows of `cols` numbers under key -> malloc'ed rows×cols buffer. */
static int get_rows(rd *c, const json_t *obj, const char *key, size_t cols, double **out, size_t *rows,
                    int nullable)
{
    size_t old;
    json_t *a = get_arr(c, obj, key, &old);
    if (!a)
        return 0;
    size_t k = json_array_size(a);
    double *v = NULL;
    if (k) {
        if (k > SIZE_MAX / (cols * sizeof *v))
            return failm(c, "too many rows");
        v = malloc(k * cols * sizeof *v);
        if (!v)
            return failm(c, "out of memory");
        for (size_t i = 0; i < k; i++) {
            size_t o = enter_index(c, i);
            if (!read_fixed(c, json_array_get(a, i), v + i * cols, cols, nullable)) {
                free(v);
                return 0;
            }
            leave(c, o);
        }
    }
    *out = v;
    *rows = k;
    leave(c, old);
    return 1;
}

static int read_variant(rd *c, const json_t *root, rbs_results *r)
{
    size_t o0;
    json_t *v = get_obj(c, root, "variant", &o0);
    if (!v)
        return 0;
    if (!get_str(c, v, "name", r->variant_name, sizeof r->variant_name) ||
        !get_str(c, v, "description", r->variant_description, sizeof r->variant_description) ||
        !get_str(c, v, "path", r->variant_path, sizeof r->variant_path) ||
        !get_str(c, v, "samples_path", r->samples_path, sizeof r->samples_path) ||
        !get_str(c, v, "ini_sha256", r->ini_sha256, sizeof r->ini_sha256) ||
        !get_str(c, v, "samples_sha256", r->samples_sha256, sizeof r->samples_sha256))
        return 0;
    size_t o1;
    json_t *ps = get_arr(c, v, "parameters", &o1);
    if (!ps)
        return 0;
    size_t np = json_array_size(ps);
    if (np > sizeof r->params / sizeof r->params[0])
        return failm(c, "too many parameters (at most 64)");
    for (size_t i = 0; i < np; i++) {
        size_t o2 = enter_index(c, i);
        json_t *p = json_array_get(ps, i);
        if (!json_is_object(p))
            return failv(c, "an object", p);
        if (!get_str(c, p, "section", r->params[i].section, sizeof r->params[i].section) ||
            !get_str(c, p, "key", r->params[i].key, sizeof r->params[i].key) ||
            !get_str(c, p, "unit", r->params[i].unit, sizeof r->params[i].unit))
            return 0;
        r->params[i].text[0] = '\0';
        r->params[i].value = NAN;
        if (json_object_get(p, "text")) {
            if (!get_str(c, p, "text", r->params[i].text, sizeof r->params[i].text))
                return 0;
            if (!r->params[i].text[0]) {
                enter_key(c, "text");
                return failm(c, "empty text (use \"value\" for a number)");
            }
        } else if (!get_num(c, p, "value", &r->params[i].value, 1))
            return 0;
        leave(c, o2);
    }
    r->n_params = np;
    leave(c, o1);

    json_t *s = get_obj(c, v, "samples", &o1);
    if (!s || !get_bool(c, s, "stand_in", &r->samples_stand_in) ||
        !get_str(c, s, "note", r->samples_note, sizeof r->samples_note) ||
        !get_str(c, s, "kernel", r->kernel, sizeof r->kernel) ||
        !get_rows(c, s, "rows", 5, &r->samples, &r->n_samples, 0))
        return 0;
    size_t o2;
    json_t *rms = get_obj(c, s, "loo_rms", &o2);
    if (!rms)
        return 0;
    for (int k = 0; k < 3; k++)
        if (!get_num(c, rms, VP_KEYS[k], &r->loo_rms[k], 1))
            return 0;
    leave(c, o2);
    json_t *mx = get_obj(c, s, "loo_max", &o2);
    if (!mx)
        return 0;
    for (int k = 0; k < 3; k++)
        if (!get_num(c, mx, VP_KEYS[k], &r->loo_max[k], 1))
            return 0;
    leave(c, o2);
    leave(c, o1);
    if (!get_num(c, v, "seal_shaft_ratio", &r->seal_shaft_ratio, 1))
        return 0;
    char ef[16];
    if (!get_str(c, v, "e_formula", ef, sizeof ef))
        return 0;
    if (!strcmp(ef, "paper"))
        r->e_formula_paper = 1;
    else if (!strcmp(ef, "childs"))
        r->e_formula_paper = 0;
    else {
        enter_key(c, "e_formula");
        return failm(c, "expected \"childs\" or \"paper\"");
    }
    leave(c, o0);
    return 1;
}

static int read_sweep(rd *c, const json_t *root, rbs_results *r)
{
    size_t o0;
    json_t *s = get_obj(c, root, "sweep", &o0);
    if (!s || !get_num(c, s, "start", &r->start, 0) || !get_num(c, s, "stop", &r->stop, 0) ||
        !get_num(c, s, "step", &r->step, 0) || !get_unsigned(c, s, "revolutions", &r->revolutions) ||
        !get_unsigned(c, s, "transient", &r->transient) || !get_num(c, s, "tolerance", &r->tolerance, 0) ||
        !get_str(c, s, "mode", r->mode, sizeof r->mode) ||
        !get_unsigned(c, s, "spectrum_samples_per_rev", &r->spectrum_spr) ||
        !get_num(c, s, "spectrum_order_step", &r->spectrum_order_step, 0) ||
        !get_bool(c, s, "early_exit", &r->early_exit))
        return 0;
    leave(c, o0);

    json_t *rep = get_obj(c, root, "report", &o0);
    if (!rep || !get_str(c, rep, "template", r->template_name, sizeof r->template_name))
        return 0;
    size_t o1;
    json_t *sp = get_arr(c, rep, "speeds", &o1);
    if (!sp)
        return 0;
    size_t n = json_array_size(sp);
    if (n > sizeof r->report_speeds / sizeof r->report_speeds[0])
        return failm(c, "too many report speeds (at most 32)");
    if (!read_fixed(c, sp, r->report_speeds, n, 0))
        return 0;
    r->n_report_speeds = n;
    leave(c, o1);
    leave(c, o0);
    return 1;
}

static int read_timings(rd *c, const json_t *root, rbs_results *r)
{
    size_t o0;
    json_t *t = get_obj(c, root, "timings", &o0);
    if (!t || !get_num(c, t, "wall_seconds", &r->wall_seconds, 1) || !get_unsigned(c, t, "threads", &r->threads) ||
        !get_unsigned(c, t, "ranks", &r->ranks))
        return 0;
    /* MPI: optional (files written before the MPI driver have none) */
    if (json_object_get(t, "rank_busy_seconds")) {
        size_t n1 = 0, n2 = 0;
        if (!get_num(c, t, "finish_seconds", &r->finish_seconds, 1) ||
            !get_vec(c, t, "rank_busy_seconds", &r->rank_busy, &n1, 0) ||
            !get_vec(c, t, "rank_cpu_seconds", &r->rank_cpu, &n2, 0))
            return 0;
        if (n1 != n2)
            return failm(c, "rank_busy_seconds and rank_cpu_seconds differ in length");
        r->n_rank_busy = n1;
    }
    for (int k = 0; k < RBS_NMETHODS; k++) {
        rbs_method_result *m = &r->methods[METHOD_ORDER[k]];
        if (!m->present)
            continue;
        size_t o1;
        json_t *x = get_obj(c, t, rbs_method_name(METHOD_ORDER[k]), &o1);
        unsigned long long ev;
        if (!x || !get_num(c, x, "wall_seconds", &m->wall_seconds, 1) ||
            !get_num(c, x, "cpu_seconds", &m->cpu_seconds, 1) || !get_uint(c, x, "rhs_evals", ULONG_MAX, &ev))
            return 0;
        m->rhs_evals = (unsigned long)ev;
        if (m->floquet.computed && json_object_get(x, "floquet")) {
            size_t o2;
            json_t *fq = get_obj(c, x, "floquet", &o2);
            if (!fq || !get_num(c, fq, "cpu_seconds", &m->floquet.cpu_seconds, 1))
                return 0;
            leave(c, o2);
        }
        leave(c, o1);
    }
    leave(c, o0);
    return 1;
}

/* One element of a field from v (its path entered); on failure the path stays for the message. */
static int read_value(rd *c, const json_t *v, void *rec, const rbs_field *f, size_t k)
{
    switch (f->type) {
    case RBS_FT_REAL:
    case RBS_FT_REAL_REQ:
        return as_num(c, v, field_at(rec, f, k, sizeof(double)), f->type == RBS_FT_REAL);
    case RBS_FT_UINT:
    case RBS_FT_COUNT: {
        unsigned long long u;
        if (!as_uint(c, v, f->type == RBS_FT_UINT ? UINT_MAX : 1000000u, &u))
            return 0;
        if (f->type == RBS_FT_UINT) {
            const unsigned x = (unsigned)u;
            memcpy(field_at(rec, f, k, sizeof x), &x, sizeof x);
        } else {
            const int x = (int)u;
            memcpy(field_at(rec, f, k, sizeof x), &x, sizeof x);
        }
        return 1;
    }
    default: {
        char name[32], allowed[160];
        if (!as_str(c, v, name, sizeof name))
            return 0;
        const int x = rbs_names_parse(names_of(f->type), name);
        if (x < 0) {
            char m[200];
            snprintf(m, sizeof m, "expected one of %s", rbs_names_join(names_of(f->type), allowed, sizeof allowed));
            return failm(c, m);
        }
        memcpy(field_at(rec, f, k, sizeof x), &x, sizeof x);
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
        if (!f->keys) {
            const json_t *v = field(c, obj, f->json, &old);
            if (!read_value(c, v, rec, f, 0))
                return 0;
        } else if (!f->keys[0]) {
            const json_t *a = field(c, obj, f->json, &old);
            if (!a || !json_is_array(a))
                return failv(c, "an array", a);
            if (json_array_size(a) != f->n) {
                char m[96];
                snprintf(m, sizeof m, "expected %zu numbers, found %zu", f->n, json_array_size(a));
                return failm(c, m);
            }
            for (size_t k = 0; k < f->n; k++) {
                size_t o = enter_index(c, k);
                if (!read_value(c, json_array_get(a, k), rec, f, k))
                    return 0;
                leave(c, o);
            }
        } else {
            const json_t *g = get_obj(c, obj, f->json, &old);
            if (!g)
                return 0;
            for (size_t k = 0; k < f->n; k++) {
                size_t o;
                if (!read_value(c, field(c, g, f->keys[k], &o), rec, f, k))
                    return 0;
                leave(c, o);
            }
        }
        leave(c, old);
    }
    return 1;
}

/* a name of table kind under key (path entered on failure) */
static int get_name(rd *c, const json_t *obj, const char *key, int kind, int *out)
{
    char name[64], allowed[200];
    if (!get_str(c, obj, key, name, sizeof name))
        return 0;
    const int x = rbs_names_parse(kind, name);
    if (x < 0) {
        enter_key(c, key);
        char m[260];
        snprintf(m, sizeof m, "expected one of %s", rbs_names_join(kind, allowed, sizeof allowed));
        return failm(c, m);
    }
    *out = x;
    return 1;
}

/* A speed's "floquet" object (optional: files without the Floquet analysis have none). */
static int read_floquet_speed(rd *c, const json_t *o, rbs_speed_result *s)
{
    rbs_results_floquet_clear(s);
    if (!json_object_get(o, "floquet"))
        return 1;
    size_t old;
    json_t *f = get_obj(c, o, "floquet", &old);
    if (!f)
        return 0;
    char st[16];
    if (!get_str(c, f, "status", st, sizeof st))
        return 0;
    if (!strcmp(st, FLOQ_STATUS[RBS_FLOQ_OK]))
        s->floquet_status = RBS_FLOQ_OK;
    else if (!strcmp(st, FLOQ_STATUS[RBS_FLOQ_FAILED]))
        s->floquet_status = RBS_FLOQ_FAILED;
    else {
        enter_key(c, "status");
        return failm(c, "expected \"converged\" or \"failed\"");
    }
    unsigned long long ev;
    if (!get_unsigned(c, f, "period", &s->floquet_period))
        return 0;
    if (!get_num(c, f, "max_abs", &s->floquet_max_abs, 1) || !get_num(c, f, "critical_arg", &s->floquet_crit_arg, 1) ||
        !get_unsigned(c, f, "newton_iterations", &s->floquet_iterations) ||
        !get_num(c, f, "residual", &s->floquet_residual, 1) || !get_uint(c, f, "evaluations", UINT_MAX, &ev))
        return 0;
    s->floquet_nfev = (unsigned)ev;
    size_t o2;
    if (!read_fixed(c, field(c, f, "multipliers_re", &o2), s->floquet_mu_re, 12, 1))
        return 0;
    leave(c, o2);
    if (!read_fixed(c, field(c, f, "multipliers_im", &o2), s->floquet_mu_im, 12, 1))
        return 0;
    leave(c, o2);
    leave(c, old);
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
    size_t old, o2;
    json_t *e = get_obj(c, o, key, &old);
    if (!e)
        return 0;
    F->computed = 1;
    unsigned long long u;
    if (!get_num(c, e, "speed", &F->ev.value, 1))
        return 0;
    if (!isfinite(F->ev.value) && !get_str(c, e, "speed_reason", F->ev.reason, sizeof F->ev.reason))
        return 0;
    if (!get_str(c, e, "rule", F->ev.rule, sizeof F->ev.rule) ||
        !get_str(c, e, "evidence", F->ev.evidence, sizeof F->ev.evidence) ||
        !get_name(c, e, "type", RBS_NAMES_BIF, &F->type) || !get_num(c, e, "bracket", &F->bracket, 1))
        return 0;
    json_t *mu = get_obj(c, e, "critical_multiplier", &o2);
    if (!mu || !get_num(c, mu, "re", &F->mu_re, 1) || !get_num(c, mu, "im", &F->mu_im, 1) ||
        !get_num(c, mu, "abs", &F->mu_abs, 1))
        return 0;
    leave(c, o2);
    if (!get_num(c, e, "torus_ratio", &F->ratio, 1) || !get_num(c, e, "line_order", &F->line_order, 1) ||
        !get_num(c, e, "line_share", &F->line_share, 1) ||
        !get_num(c, e, "sweep_line_order", &F->sweep_line_order, 1) ||
        !get_num(c, e, "sweep_line_speed", &F->sweep_line_speed, 1) ||
        !get_name(c, e, "criticality", RBS_NAMES_CRIT, &F->criticality) ||
        !get_num(c, e, "criticality_jump", &F->crit_jump, 1) ||
        !get_num(c, e, "criticality_slope", &F->crit_slope, 1) ||
        !get_unsigned(c, e, "criticality_points", &F->crit_used) ||
        !get_num(c, e, "return_speed", &F->return_speed, 1) || !get_num(c, e, "hysteresis_width", &F->hysteresis, 1))
        return 0;
    if (!isfinite(F->hysteresis) &&
        !get_str(c, e, "hysteresis_reason", F->hysteresis_reason, sizeof F->hysteresis_reason))
        return 0;
    if (!get_unsigned(c, e, "orbits", &F->orbits) || !get_unsigned(c, e, "failed_solves", &F->failures) ||
        !get_unsigned(c, e, "newton_iterations_max", &F->max_iterations) ||
        !get_num(c, e, "residual_max", &F->max_residual, 1) || !get_uint(c, e, "evaluations", ULONG_MAX, &u))
        return 0;
    F->nfev = (unsigned long)u;
    if (!get_unsigned(c, e, "locate_solves", &F->locate_solves))
        return 0;
    json_t *xs = get_arr(c, e, "crossings", &o2);
    if (!xs)
        return 0;
    if (json_array_size(xs) > RBS_FLOQ_MAX_CROSSINGS)
        return failm(c, "too many crossings (at most 8)");
    F->n_crossings = json_array_size(xs);
    for (size_t i = 0; i < F->n_crossings; i++) {
        size_t oi = enter_index(c, i);
        json_t *x = json_array_get(xs, i);
        rbs_floquet_crossing *X = &F->crossings[i];
        char dir[16];
        if (!json_is_object(x))
            return failv(c, "an object", x);
        if (!get_num(c, x, "speed", &X->speed, 1) || !get_num(c, x, "bracket", &X->bracket, 1) ||
            !get_name(c, x, "type", RBS_NAMES_BIF, &X->type) || !get_str(c, x, "direction", dir, sizeof dir) ||
            !get_num(c, x, "mu_re", &X->mu_re, 1) || !get_num(c, x, "mu_im", &X->mu_im, 1) ||
            !get_num(c, x, "ratio", &X->ratio, 1))
            return 0;
        if (strcmp(dir, "loss") && strcmp(dir, "regain")) {
            enter_key(c, "direction");
            return failm(c, "expected \"loss\" or \"regain\"");
        }
        X->direction = strcmp(dir, "loss") ? -1 : 1;
        leave(c, oi);
    }
    leave(c, o2);
    leave(c, old);
    return 1;
}

static int read_speed(rd *c, const json_t *o, rbs_speed_result *s)
{
    if (!json_is_object(o))
        return failv(c, "an object", o);
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    if (!read_fields(c, o, s, fs, nf))
        return 0;
    if (!get_rows(c, o, "poincare", RBS_NPC, &s->poincare, &s->n_poincare, 1))
        return 0;
    size_t n1 = 0, n2 = 0;
    if (!get_vec(c, o, "spectrum_y1", &s->spectrum_y1, &n1, 1) ||
        !get_vec(c, o, "spectrum_y2", &s->spectrum_y2, &n2, 1))
        return 0;
    if (n1 != n2) {
        enter_key(c, "spectrum_y2");
        char m[96];
        snprintf(m, sizeof m, "%zu bins, but spectrum_y1 has %zu", n2, n1);
        return failm(c, m);
    }
    s->n_spectrum = n1;
    return read_floquet_speed(c, o, s);
}

static int read_method(rd *c, const json_t *o, rbs_results *r, int method)
{
    rbs_method_result *m = &r->methods[method];
    if (!json_is_object(o))
        return failv(c, "an object", o);
    size_t old;
    json_t *ev = get_obj(c, o, "events", &old);
    if (!ev)
        return 0;
    char key[64];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        rbs_event *E = &m->events[e];
        if (!get_num(c, ev, rbs_event_key(e), &E->value, 1))
            return 0;
        E->reason[0] = '\0';
        if (!isfinite(E->value)) {
            snprintf(key, sizeof key, "%s_reason", rbs_event_key(e));
            if (!get_str(c, ev, key, E->reason, sizeof E->reason))
                return 0;
        }
        snprintf(key, sizeof key, "%s_rule", rbs_event_key(e));
        if (!get_str(c, ev, key, E->rule, sizeof E->rule))
            return 0;
        snprintf(key, sizeof key, "%s_evidence", rbs_event_key(e));
        if (!get_str(c, ev, key, E->evidence, sizeof E->evidence))
            return 0;
    }
    leave(c, old);
    if (!read_floquet_event(c, o, m))
        return 0;
    size_t nf;
    const rbs_field *fs = rbs_method_fields(&nf);
    if (!read_fields(c, o, m, fs, nf))
        return 0;

    json_t *sp = get_arr(c, o, "speeds", &old);
    if (!sp)
        return 0;
    size_t n = json_array_size(sp);
    rbs_error e2;
    if (rbs_results_alloc_method(r, method, n, &e2) != RBS_OK)
        return failm(c, e2.msg);
    for (size_t i = 0; i < n; i++) {
        size_t oi = enter_index(c, i);
        if (!read_speed(c, json_array_get(sp, i), &m->speeds[i]))
            return 0;
        leave(c, oi);
    }
    leave(c, old);

    json_t *md = get_arr(c, o, "modes", &old);
    if (!md)
        return 0;
    size_t nm = json_array_size(md);
    if (nm == 0) {
        free(m->modes);
        m->modes = NULL;
    } else if (nm != n) {
        char msg[128];
        snprintf(msg, sizeof msg, "%zu entries, expected one per speed (%zu) or none", nm, n);
        return failm(c, msg);
    }
    for (size_t i = 0; i < nm; i++) {
        size_t oi = enter_index(c, i);
        json_t *x = json_array_get(md, i);
        rbs_modes *M = &m->modes[i];
        if (!json_is_object(x))
            return failv(c, "an object", x);
        if (!get_num(c, x, "speed", &M->speed, 1) || !get_num(c, x, "max_re", &M->max_re, 1))
            return 0;
        size_t o2;
        json_t *wd = get_arr(c, x, "wd", &o2);
        if (!wd)
            return 0;
        size_t k = json_array_size(wd);
        if (k > 6)
            return failm(c, "more than 6 modes");
        if (!read_fixed(c, wd, M->wd, k, 1))
            return 0;
        leave(c, o2);
        json_t *ld = get_arr(c, x, "logdec", &o2);
        if (!ld)
            return 0;
        if (json_array_size(ld) != k) {
            char msg[96];
            snprintf(msg, sizeof msg, "%zu values, but wd has %zu", json_array_size(ld), k);
            return failm(c, msg);
        }
        if (!read_fixed(c, ld, M->logdec, k, 1))
            return 0;
        leave(c, o2);
        M->n = k;
        json_t *eq = field(c, x, "equilibrium", &o2);
        if (!read_fixed(c, eq, M->equilibrium, 4, 1))
            return 0;
        leave(c, o2);
        leave(c, oi);
    }
    leave(c, old);

    json_t *hs = get_arr(c, o, "histories", &old);
    if (!hs)
        return 0;
    size_t nh = json_array_size(hs);
    if (rbs_results_alloc_hist(r, method, nh, &e2) != RBS_OK)
        return failm(c, e2.msg);
    for (size_t i = 0; i < nh; i++) {
        size_t oi = enter_index(c, i);
        json_t *x = json_array_get(hs, i);
        rbs_history *H = &m->hist[i];
        if (!json_is_object(x))
            return failv(c, "an object", x);
        if (!get_num(c, x, "speed", &H->speed, 0) || !get_unsigned(c, x, "samples_per_rev", &H->spr) ||
            !get_unsigned(c, x, "rev0", &H->rev0) || !get_rows(c, x, "data", RBS_NPC, &H->data, &H->n, 1))
            return 0;
        if (H->spr == 0 && H->n > 0) {
            enter_key(c, "samples_per_rev");
            return failm(c, "must be positive when data is present");
        }
        leave(c, oi);
    }
    leave(c, old);
    return 1;
}

static int read_root(rd *c, const json_t *root, rbs_results *r)
{
    if (!json_is_object(root))
        return failv(c, "an object", root);
    if (!get_str(c, root, "tool_version", r->tool_version, sizeof r->tool_version) || !read_variant(c, root, r) ||
        !read_sweep(c, root, r))
        return 0;
    size_t old;
    json_t *ms = get_obj(c, root, "methods", &old);
    if (!ms)
        return 0;
    int any = 0;
    for (int k = 0; k < RBS_NMETHODS; k++) {
        const char *nm = rbs_method_name(METHOD_ORDER[k]);
        json_t *x = json_object_get(ms, nm);
        if (!x)
            continue;
        size_t o1 = enter_key(c, nm);
        if (!read_method(c, x, r, METHOD_ORDER[k]))
            return 0;
        leave(c, o1);
        any = 1;
    }
    if (!any)
        return failm(c, "neither \"vp\" nor \"traditional\" present");
    leave(c, old);
    /* timings last: it has one entry per method present */
    return read_timings(c, root, r);
}

int rbs_results_parse(rbs_results **out, const char *buf, size_t len, const char *name, rbs_error *err)
{
    if (!out || (!buf && len))
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_parse: bad argument");
    *out = NULL;
    if (!name)
        name = "results.json";
    json_error_t je;
    json_t *root = json_loadb(buf ? buf : "", len, JSON_REJECT_DUPLICATES, &je);
    if (!root)
        return rbs_error_set(err, RBS_EPARSE, "%s:%d:%d: malformed JSON: %s", name, je.line, je.column, je.text);
    rbs_results *r = NULL;
    int st = rbs_results_new(&r, err);
    if (st != RBS_OK) {
        json_decref(root);
        return st;
    }
    rd c = {.name = name, .err = err, .st = RBS_OK};
    c.path[0] = '\0';
    if (!read_root(&c, root, r) && c.st == RBS_OK)
        c.st = rbs_error_set(err, RBS_EPARSE, "%s: invalid results", name);
    json_decref(root);
    if (c.st != RBS_OK) {
        rbs_results_free(r);
        return c.st;
    }
    *out = r;
    return RBS_OK;
}

int rbs_results_read(rbs_results **out, const char *path, rbs_error *err)
{
    if (!out || !path)
        return rbs_error_set(err, RBS_EINVAL, "rbs_results_read: bad argument");
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return rbs_error_set(err, RBS_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        fclose(f);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory reading %s", path);
    }
    for (;;) {
        if (n == cap) {
            if (cap > ((size_t)1 << 34)) {
                free(buf);
                fclose(f);
                return rbs_error_set(err, RBS_EIO, "%s: file too large", path);
            }
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                fclose(f);
                return rbs_error_set(err, RBS_ENOMEM, "out of memory reading %s", path);
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return rbs_error_set(err, RBS_EIO, "%s: read error", path);
    }
    int st = rbs_results_parse(out, buf, n, path, err);
    free(buf);
    return st;
}
