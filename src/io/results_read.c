/* results_read.c — the strict reader's primitives for results.json (doc/method.md §8): the JSON path
 * stack, typed getters, bulky arrays (inline or sidecar references), the value checks against the sweep,
 * and rbs_rj_read_obj over the obj_field tables.
 *
 * Method
 *   Reader: json_loadb, then a walk that keeps the JSON path of the value being read, so every
 *   missing or mistyped field is an error naming it, e.g.
 *   "results.json: methods.vp.speeds[3].amplitude.x1: expected a number, found string".
 *   Values are then checked against the sweep: events, the linearised critical speed and the coast-down
 *   speeds null or inside [start, stop], the hysteresis width at most stop - start, speeds inside and in
 *   run order, amplitudes and spectra null or >= 0 ("methods.vp.events.bifurcation_speed: -500 rad/s is
 *   outside the sweep 90 .. 1500 rad/s"): a hand-edited file cannot reach the renderer with values
 *   no table or figure can place. The checks over whole arrays (spectra, full spectra, inline rows) test the
 *   values first and build the path of an element only for the first one that fails (issue 23: the path
 *   of every element was a snprintf each, ~1.5 million for a 300-speed file); path segments are appended
 *   without format calls, truncated at the buffer as snprintf would.
 *
 * References: jansson 2.14 API (json_loadb, json_error_t); IEEE 754-2008 binary64. */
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

/* ------------------------------------------------------------------------------------------------ */
/* reader                                                                                           */

/* path stack: enter a key or an index, leave restores the previous length */
/* Append the bytes s[0 .. n-1] to the path, truncated to the buffer as snprintf would (the last byte
 * stays the terminating NUL): the path text is the one "%s%s" / "[%zu]" gave, without a format call. */
static void path_append(rd *c, const char *s, size_t n)
{
    const size_t room = sizeof c->path - 1 - c->plen;
    if (n > room)
        n = room;
    memcpy(c->path + c->plen, s, n);
    c->plen += n;
    c->path[c->plen] = '\0';
}

size_t rbs_rj_enter_key(rd *c, const char *key)
{
    size_t old = c->plen;
    if (old)
        path_append(c, ".", 1);
    path_append(c, key, strlen(key));
    return old;
}

size_t rbs_rj_enter_index(rd *c, size_t i)
{
    size_t old = c->plen;
    char d[24]; /* "[" + at most 20 digits + "]" */
    size_t k = sizeof d;
    d[--k] = ']';
    do {
        d[--k] = (char)('0' + i % 10);
        i /= 10;
    } while (i);
    d[--k] = '[';
    path_append(c, d + k, sizeof d - k);
    return old;
}

void rbs_rj_leave(rd *c, size_t old)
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

int rbs_rj_failv(rd *c, const char *what, const json_t *v)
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

int rbs_rj_failm(rd *c, const char *msg)
{
    if (c->st == RBS_OK)
        c->st = rbs_error_set(c->err, RBS_EPARSE, "%s: %s: %s", c->name, c->plen ? c->path : "(top level)", msg);
    return 0;
}

/* The value under key, entering the path; on NULL the caller reports with failv. */
json_t *rbs_rj_field(rd *c, const json_t *obj, const char *key, size_t *old)
{
    *old = rbs_rj_enter_key(c, key);
    return json_object_get(obj, key);
}

int rbs_rj_as_num(rd *c, const json_t *v, double *out, int nullable)
{
    if (v && json_is_number(v)) {
        *out = json_number_value(v);
        return 1;
    }
    if (v && nullable && json_is_null(v)) {
        *out = NAN;
        return 1;
    }
    return rbs_rj_failv(c, nullable ? "a number or null" : "a number", v);
}

int rbs_rj_get_num(rd *c, const json_t *obj, const char *key, double *out, int nullable)
{
    size_t old;
    json_t *v = rbs_rj_field(c, obj, key, &old);
    int ok = rbs_rj_as_num(c, v, out, nullable);
    if (ok)
        rbs_rj_leave(c, old);
    return ok;
}

/* whole number 0 .. max from v (path entered) */
int rbs_rj_as_uint(rd *c, const json_t *v, unsigned long long max, unsigned long long *out)
{
    if (!v || !json_is_integer(v))
        return rbs_rj_failv(c, "a whole number", v);
    json_int_t i = json_integer_value(v);
    if (i < 0 || (unsigned long long)i > max) {
        char m[96];
        snprintf(m, sizeof m, "%lld out of range 0 .. %llu", (long long)i, max);
        return rbs_rj_failm(c, m);
    }
    *out = (unsigned long long)i;
    return 1;
}

int rbs_rj_get_uint(rd *c, const json_t *obj, const char *key, unsigned long long max, unsigned long long *out)
{
    size_t old;
    json_t *v = rbs_rj_field(c, obj, key, &old);
    if (!rbs_rj_as_uint(c, v, max, out))
        return 0;
    rbs_rj_leave(c, old);
    return 1;
}

int rbs_rj_get_unsigned(rd *c, const json_t *obj, const char *key, unsigned *out)
{
    unsigned long long v = 0; /* set on success; initialised for -O3's flow analysis */
    if (!rbs_rj_get_uint(c, obj, key, UINT_MAX, &v))
        return 0;
    *out = (unsigned)v;
    return 1;
}

int rbs_rj_get_bool(rd *c, const json_t *obj, const char *key, int *out)
{
    size_t old;
    json_t *v = rbs_rj_field(c, obj, key, &old);
    if (!v || !json_is_boolean(v))
        return rbs_rj_failv(c, "true or false", v);
    *out = json_is_true(v) ? 1 : 0;
    rbs_rj_leave(c, old);
    return 1;
}

/* string of at most cap - 1 bytes from v (path entered) */
int rbs_rj_as_str(rd *c, const json_t *v, char *buf, size_t cap)
{
    if (!v || !json_is_string(v))
        return rbs_rj_failv(c, "a string", v);
    size_t n = json_string_length(v);
    if (n >= cap) {
        char m[96];
        snprintf(m, sizeof m, "string too long (%zu bytes, at most %zu)", n, cap - 1);
        return rbs_rj_failm(c, m);
    }
    if (memchr(json_string_value(v), '\0', n))
        return rbs_rj_failm(c, "string contains a NUL character");
    memcpy(buf, json_string_value(v), n + 1);
    return 1;
}

int rbs_rj_get_str(rd *c, const json_t *obj, const char *key, char *buf, size_t cap)
{
    size_t old;
    json_t *v = rbs_rj_field(c, obj, key, &old);
    if (!rbs_rj_as_str(c, v, buf, cap))
        return 0;
    rbs_rj_leave(c, old);
    return 1;
}

json_t *rbs_rj_get_obj(rd *c, const json_t *obj, const char *key, size_t *old)
{
    json_t *v = rbs_rj_field(c, obj, key, old);
    if (!v || !json_is_object(v)) {
        rbs_rj_failv(c, "an object", v);
        return NULL;
    }
    return v;
}

json_t *rbs_rj_get_arr(rd *c, const json_t *obj, const char *key, size_t *old)
{
    json_t *v = rbs_rj_field(c, obj, key, old);
    if (!v || !json_is_array(v)) {
        rbs_rj_failv(c, "an array", v);
        return NULL;
    }
    return v;
}

/* Fixed-length numeric array already entered (path points at it). */
int rbs_rj_read_fixed(rd *c, const json_t *a, double *out, size_t n, int nullable)
{
    if (!a || !json_is_array(a))
        return rbs_rj_failv(c, "an array", a);
    if (json_array_size(a) != n) {
        char m[96];
        snprintf(m, sizeof m, "expected %zu numbers, found %zu", n, json_array_size(a));
        return rbs_rj_failm(c, m);
    }
    for (size_t i = 0; i < n; i++) {
        const json_t *e = json_array_get(a, i);
        if (e && json_is_number(e)) {
            out[i] = json_number_value(e);
            continue;
        }
        /* null or a mistyped element: the path of the element is built only now (as_num reports it) */
        size_t o = rbs_rj_enter_index(c, i);
        if (!rbs_rj_as_num(c, e, &out[i], nullable))
            return 0;
        rbs_rj_leave(c, o);
    }
    return 1;
}

/* Variable-length numeric array under key -> malloc'ed buffer (NULL when empty). */
int rbs_rj_get_vec(rd *c, const json_t *obj, const char *key, double **out, size_t *n, int nullable)
{
    size_t old;
    json_t *a = rbs_rj_get_arr(c, obj, key, &old);
    if (!a)
        return 0;
    size_t k = json_array_size(a);
    double *v = NULL;
    if (k) {
        v = malloc(k * sizeof *v);
        if (!v)
            return rbs_rj_failm(c, "out of memory");
        if (!rbs_rj_read_fixed(c, a, v, k, nullable)) {
            free(v);
            return 0;
        }
    }
    *out = v;
    *n = k;
    rbs_rj_leave(c, old);
    return 1;
}

/* Array of rows of `cols` numbers under key -> malloc'ed rows×cols buffer. */
int rbs_rj_get_rows(rd *c, const json_t *obj, const char *key, size_t cols, double **out, size_t *rows,
                    int nullable)
{
    size_t old;
    json_t *a = rbs_rj_get_arr(c, obj, key, &old);
    if (!a)
        return 0;
    size_t k = json_array_size(a);
    double *v = NULL;
    if (k) {
        if (k > SIZE_MAX / (cols * sizeof *v))
            return rbs_rj_failm(c, "too many rows");
        v = malloc(k * cols * sizeof *v);
        if (!v)
            return rbs_rj_failm(c, "out of memory");
        for (size_t i = 0; i < k; i++) {
            size_t o = rbs_rj_enter_index(c, i);
            if (!rbs_rj_read_fixed(c, json_array_get(a, i), v + i * cols, cols, nullable)) {
                free(v);
                return 0;
            }
            rbs_rj_leave(c, o);
        }
    }
    *out = v;
    *rows = k;
    rbs_rj_leave(c, old);
    return 1;
}

/* A bulky array under key: inline (rbs_rj_get_rows / rbs_rj_get_vec), or a sidecar reference {"offset": BYTES,
 * "count": DOUBLES} decoded from the sidecar's little-endian binary64 (cols 0: a flat vector). NaN stands
 * for null; an infinity is refused (the writer never stores one). */
int rbs_rj_get_bulk(rd *c, const json_t *obj, const char *key, size_t cols, double **out, size_t *n, int nullable)
{
    size_t old;
    const json_t *v = rbs_rj_field(c, obj, key, &old);
    if (!v || !json_is_object(v)) {
        rbs_rj_leave(c, old);
        return cols ? rbs_rj_get_rows(c, obj, key, cols, out, n, nullable) : rbs_rj_get_vec(c, obj, key, out, n, nullable);
    }
    unsigned long long off, cnt;
    if (!rbs_rj_get_uint(c, v, "offset", (unsigned long long)LLONG_MAX, &off) ||
        !rbs_rj_get_uint(c, v, "count", (unsigned long long)LLONG_MAX, &cnt))
        return 0;
    if (!c->has_sidecar)
        return rbs_rj_failm(c, "refers to the sidecar, but the file names none (no \"sidecar\" object)");
    if (c->skip_bulk) {
        *out = NULL;
        *n = 0;
        rbs_rj_leave(c, old);
        return 1;
    }
    const size_t w = cols ? cols : 1;
    char m[160];
    if (cnt == 0 || cnt % w) {
        snprintf(m, sizeof m, "count %llu is not a positive multiple of %zu", cnt, w);
        return rbs_rj_failm(c, m);
    }
    if (off < RBS_RESULTS_SIDECAR_HEADER || off % 8 || off > c->blen || cnt > (c->blen - off) / 8) {
        snprintf(m, sizeof m, "offset %llu, count %llu: not 8-byte aligned data inside the sidecar (%zu bytes)", off,
                 cnt, c->blen);
        return rbs_rj_failm(c, m);
    }
    double *x = malloc((size_t)cnt * sizeof *x);
    if (!x)
        return rbs_rj_failm(c, "out of memory");
    const unsigned char *p = c->bin + off;
    /* little-endian binary64: on a little-endian host the bytes are the doubles (one copy), else each
     * is assembled byte by byte; then every value is checked */
    const uint16_t one = 1;
    unsigned char lo;
    memcpy(&lo, &one, 1);
    if (lo == 1)
        memcpy(x, p, (size_t)cnt * sizeof *x);
    else
        for (size_t i = 0; i < cnt; i++) {
            uint64_t u = 0;
            for (int j = 7; j >= 0; j--)
                u = (u << 8) | p[8 * i + (size_t)j];
            memcpy(&x[i], &u, sizeof u);
        }
    for (size_t i = 0; i < cnt; i++) {
        if (isinf(x[i]) || (isnan(x[i]) && !nullable)) {
            rbs_rj_enter_index(c, cols ? i / w : i);
            if (cols)
                rbs_rj_enter_index(c, i % w);
            snprintf(m, sizeof m, "%s (sidecar byte %llu)", isinf(x[i]) ? "infinite" : "not a number",
                     off + 8ull * i);
            free(x);
            return rbs_rj_failm(c, m);
        }
    }
    *out = x;
    *n = (size_t)cnt / w;
    rbs_rj_leave(c, old);
    return 1;
}

/* ---- value checks (the path of the value entered) ---- */

/* tolerance of "inside the sweep": rounding of start + i step near stop */
static double sweep_tol(const rbs_results *r) { return 1e-9 * (fabs(r->stop) + 1.0); }

/* a speed [rad/s]: null (NaN), or finite and inside the sweep */
int rbs_rj_check_in_sweep(rd *c, double v)
{
    const rbs_results *r = c->r;
    if (isnan(v))
        return 1;
    if (isfinite(v) && v >= r->start - sweep_tol(r) && v <= r->stop + sweep_tol(r))
        return 1;
    char m[160];
    snprintf(m, sizeof m, "%g rad/s is outside the sweep %g .. %g rad/s", v, r->start, r->stop);
    return rbs_rj_failm(c, m);
}

/* a magnitude: null (NaN), or finite and >= 0 */
static int magnitude_ok(double v) { return isnan(v) || (isfinite(v) && v >= 0.0); }

/* the failure of a magnitude (the path of the value entered) */
static int check_magnitude(rd *c, double v)
{
    if (magnitude_ok(v))
        return 1;
    char m[96];
    snprintf(m, sizeof m, "%g: an amplitude must be >= 0", v);
    return rbs_rj_failm(c, m);
}

/* Speed-valued and width-valued method fields (by member: the table rows stay the one description of
 * the fields). */
static const char *const METHOD_SPEED_MEMBERS[] = {"linear_critical", "coastdown_return", "coastdown_lowest"};
/* Amplitude-valued speed fields: half peak-to-peak, spectral components, linear response magnitudes. */
static const char *const SPEED_MAGNITUDE_MEMBERS[] = {"amplitude", "comp1x", "comp_half", "lin_amp"};

static int member_in(const char *m, const char *const *list, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(m, list[i]))
            return 1;
    return 0;
}

/* path of element k of field f (as the reader names it) entered */
static size_t enter_field(rd *c, const rbs_field *f, size_t k)
{
    size_t old = rbs_rj_enter_key(c, f->json);
    if (f->keys && f->keys[0])
        rbs_rj_enter_key(c, f->keys[k]);
    else if (f->keys)
        rbs_rj_enter_index(c, k);
    return old;
}

int rbs_rj_check_method_values(rd *c, const rbs_method_result *m)
{
    size_t nf;
    const rbs_field *fs = rbs_method_fields(&nf);
    for (size_t i = 0; i < nf; i++) {
        const rbs_field *f = &fs[i];
        if (!f->json || (f->type != RBS_FT_REAL && f->type != RBS_FT_REAL_OPT && f->type != RBS_FT_REAL_REQ))
            continue;
        for (size_t k = 0; k < f->n; k++) {
            const double v = rbs_rj_field_real(m, f, k);
            size_t old = enter_field(c, f, k);
            if (member_in(f->member, METHOD_SPEED_MEMBERS, sizeof METHOD_SPEED_MEMBERS / sizeof *METHOD_SPEED_MEMBERS)) {
                if (!rbs_rj_check_in_sweep(c, v))
                    return 0;
            } else if (!strcmp(f->member, "hysteresis_width")) {
                /* bifurcation - coast-down return: both inside the sweep */
                const double w = c->r->stop - c->r->start + sweep_tol(c->r);
                if (!isnan(v) && !(isfinite(v) && fabs(v) <= w)) {
                    char msg[160];
                    snprintf(msg, sizeof msg, "%g rad/s: a width between two speeds of the sweep %g .. %g rad/s is at "
                             "most %g rad/s", v, c->r->start, c->r->stop, c->r->stop - c->r->start);
                    return rbs_rj_failm(c, msg);
                }
            }
            rbs_rj_leave(c, old);
        }
    }
    return 1;
}

/* one speed's values (the speed itself is checked against its neighbour by the caller) */
int rbs_rj_check_speed_values(rd *c, const rbs_speed_result *s)
{
    size_t nf, old;
    const rbs_field *fs = rbs_speed_fields(&nf);
    old = rbs_rj_enter_key(c, "speed");
    if (!rbs_rj_check_in_sweep(c, s->speed))
        return 0;
    rbs_rj_leave(c, old);
    for (size_t i = 0; i < nf; i++) {
        const rbs_field *f = &fs[i];
        if (!f->json || !member_in(f->member, SPEED_MAGNITUDE_MEMBERS,
                                   sizeof SPEED_MAGNITUDE_MEMBERS / sizeof *SPEED_MAGNITUDE_MEMBERS))
            continue;
        /* the path of an element is built only for the first one that fails (same message) */
        for (size_t k = 0; k < f->n; k++) {
            const double v = rbs_rj_field_real(s, f, k);
            if (magnitude_ok(v))
                continue;
            enter_field(c, f, k);
            return check_magnitude(c, v);
        }
    }
    const double *sp[2] = {s->spectrum_y1, s->spectrum_y2};
    for (int q = 0; q < 2; q++)
        for (size_t k = 0; sp[q] && k < s->n_spectrum; k++) {
            if (magnitude_ok(sp[q][k]))
                continue;
            rbs_rj_enter_key(c, q ? "spectrum_y2" : "spectrum_y1");
            rbs_rj_enter_index(c, k);
            return check_magnitude(c, sp[q][k]);
        }
    const double *fsp[2] = {s->fullspec_disk, s->fullspec_journal};
    for (int q = 0; q < 2; q++)
        for (size_t k = 0; fsp[q] && k < s->n_fullspec; k++) {
            if (magnitude_ok(fsp[q][k]))
                continue;
            rbs_rj_enter_key(c, q ? "full_spectrum_journal" : "full_spectrum_disk");
            rbs_rj_enter_index(c, k);
            return check_magnitude(c, fsp[q][k]);
        }
    return 1;
}

/* the speeds of a branch in run order: strictly ascending (run-up) or descending (coast-down) */
int rbs_rj_check_order(rd *c, const rbs_speed_result *s, size_t n, int descending)
{
    for (size_t i = 1; i < n; i++) {
        const double a = s[i - 1].speed, b = s[i].speed;
        if (descending ? b < a : b > a)
            continue;
        size_t old = rbs_rj_enter_index(c, i);
        rbs_rj_enter_key(c, "speed");
        char m[160];
        snprintf(m, sizeof m, "%.10g rad/s after %.10g rad/s: the speeds must %s", b, a,
                 descending ? "descend (coast-down, in run order)" : "ascend");
        rbs_rj_failm(c, m);
        rbs_rj_leave(c, old);
        return 0;
    }
    return 1;
}

int rbs_rj_name_index(rd *c, const json_t *v, const char *const *names, int n, int *out)
{
    if (!v || !json_is_string(v))
        return rbs_rj_failv(c, "a string", v);
    for (int i = 0; i < n; i++)
        if (!strcmp(json_string_value(v), names[i])) {
            *out = i;
            return 1;
        }
    char m[160];
    size_t k = (size_t)snprintf(m, sizeof m, "unknown value \"%.40s\" (allowed:", json_string_value(v));
    for (int i = 0; i < n && k < sizeof m; i++)
        k += (size_t)snprintf(m + k, sizeof m - k, " %s", names[i]);
    if (k < sizeof m)
        snprintf(m + k, sizeof m - k, ")");
    return rbs_rj_failm(c, m);
}

int rbs_rj_get_name_in(rd *c, const json_t *obj, const char *key, const char *const *names, int n, int *out)
{
    size_t old;
    json_t *v = rbs_rj_field(c, obj, key, &old);
    if (!rbs_rj_name_index(c, v, names, n, out))
        return 0;
    rbs_rj_leave(c, old);
    return 1;
}

/* null -> 0, or the one allowed string -> 1 */
static int get_flag(rd *c, const json_t *obj, const char *key, const char *word, int *out)
{
    size_t old;
    json_t *v = rbs_rj_field(c, obj, key, &old);
    if (v && json_is_null(v)) {
        *out = 0;
    } else {
        int i;
        const char *const names[1] = {word};
        if (!rbs_rj_name_index(c, v, names, 1, &i))
            return 0;
        *out = 1;
    }
    rbs_rj_leave(c, old);
    return 1;
}

/* a name of table kind under key (path entered on failure) */
static int get_name(rd *c, const json_t *obj, const char *key, int kind, int *out)
{
    char name[64], allowed[200];
    if (!rbs_rj_get_str(c, obj, key, name, sizeof name))
        return 0;
    const int x = rbs_names_parse(kind, name);
    if (x < 0) {
        rbs_rj_enter_key(c, key);
        char m[260];
        snprintf(m, sizeof m, "expected one of %s", rbs_names_join(kind, allowed, sizeof allowed));
        return rbs_rj_failm(c, m);
    }
    *out = x;
    return 1;
}

/* value of a row in rec, for writing */
static void *of_mut(void *rec, const obj_field *f) { return (char *)rec + f->off; }
static void of_set_int(void *rec, const obj_field *f, int v) { memcpy(of_mut(rec, f), &v, sizeof v); }

/* One of two words under key: +1 for w1, -1 for w2 (path entered on failure). */
static int get_sign(rd *c, const json_t *obj, const char *key, const char *w1, const char *w2, int *out)
{
    char w[32];
    if (!rbs_rj_get_str(c, obj, key, w, sizeof w))
        return 0;
    if (strcmp(w, w1) && strcmp(w, w2)) {
        rbs_rj_enter_key(c, key);
        char m[96];
        snprintf(m, sizeof m, "expected \"%s\" or \"%s\"", w1, w2);
        return rbs_rj_failm(c, m);
    }
    *out = strcmp(w, w1) ? -1 : 1;
    return 1;
}

/* The rows fs[0 .. n-1] from obj into rec (the inverse of rbs_rj_put_obj). */
int rbs_rj_read_obj(rd *c, const json_t *obj, void *rec, const obj_field *fs, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        const obj_field *f = &fs[i];
        void *at = of_mut(rec, f);
        unsigned long long u = 0;
        int v = 0, ok = 1;
        size_t old;
        switch (f->kind) {
        case OF_NUM:
        case OF_NUM_REQ: ok = rbs_rj_get_num(c, obj, f->key, (double *)at, f->kind == OF_NUM); break;
        case OF_UINT:
        case OF_ULONG:
        case OF_SIZE:
        case OF_ULL:
            ok = rbs_rj_get_uint(c, obj, f->key, f->max, &u);
            if (f->kind == OF_UINT)
                *(unsigned *)at = (unsigned)u;
            else if (f->kind == OF_ULONG)
                *(unsigned long *)at = (unsigned long)u;
            else if (f->kind == OF_SIZE)
                *(size_t *)at = (size_t)u;
            else
                *(unsigned long long *)at = u;
            break;
        case OF_STR: ok = rbs_rj_get_str(c, obj, f->key, (char *)at, f->n); break;
        case OF_BOOL:
            ok = rbs_rj_get_bool(c, obj, f->key, &v);
            of_set_int(rec, f, v);
            break;
        case OF_NAME:
            ok = get_name(c, obj, f->key, (int)f->n, &v);
            of_set_int(rec, f, v);
            break;
        case OF_FLAG:
            ok = get_flag(c, obj, f->key, f->word, &v);
            of_set_int(rec, f, v);
            break;
        case OF_SIGN:
            ok = get_sign(c, obj, f->key, f->word, f->word2, &v);
            of_set_int(rec, f, v);
            break;
        case OF_TRI: {
            const json_t *x = json_object_get(obj, f->key);
            if (x && json_is_null(x))
                v = 0;
            else
                ok = get_sign(c, obj, f->key, f->word, f->word2, &v);
            of_set_int(rec, f, v);
            break;
        }
        case OF_NUMS:
            ok = rbs_rj_read_fixed(c, rbs_rj_field(c, obj, f->key, &old), (double *)at, f->n, 1);
            if (ok)
                rbs_rj_leave(c, old);
            break;
        case OF_OBJ: {
            const json_t *x = rbs_rj_get_obj(c, obj, f->key, &old);
            ok = x && rbs_rj_read_obj(c, x, rec, f->sub, f->n);
            if (ok)
                rbs_rj_leave(c, old);
            break;
        }
        default: /* OF_EVENT */
            ok = rbs_rj_get_num(c, obj, f->key, (double *)at, 1);
            if (ok && f->in_sweep) {
                old = rbs_rj_enter_key(c, f->key);
                ok = rbs_rj_check_in_sweep(c, *(double *)at);
                if (ok)
                    rbs_rj_leave(c, old);
            }
            if (ok && !isfinite(*(double *)at))
                ok = rbs_rj_get_str(c, obj, f->word2, (char *)rec + f->aux, f->n);
            break;
        }
        if (!ok)
            return 0;
    }
    return 1;
}

/* An array of at most cap objects of rows fs under key into recs (records of size sz); *n their count. */
int rbs_rj_read_obj_array(rd *c, const json_t *obj, const char *key, void *recs, size_t cap, size_t sz,
                          const obj_field *fs, size_t nf, size_t *n, const char *too_many)
{
    size_t old;
    json_t *a = rbs_rj_get_arr(c, obj, key, &old);
    if (!a)
        return 0;
    if (json_array_size(a) > cap)
        return rbs_rj_failm(c, too_many);
    *n = json_array_size(a);
    for (size_t i = 0; i < *n; i++) {
        size_t oi = rbs_rj_enter_index(c, i);
        json_t *x = json_array_get(a, i);
        if (!json_is_object(x))
            return rbs_rj_failv(c, "an object", x);
        if (!rbs_rj_read_obj(c, x, (char *)recs + i * sz, fs, nf))
            return 0;
        rbs_rj_leave(c, oi);
    }
    rbs_rj_leave(c, old);
    return 1;
}

