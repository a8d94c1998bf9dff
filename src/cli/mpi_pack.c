/* mpi_pack.c — wire format of the MPI sweep driver: a sweep job and the results of a batch of
 * work items as byte buffers. Needs no MPI (compiled in every build, tested by tests/test_mpi_pack.c).
 *
 * Format: a 4-byte magic per message kind (host order, so a rank of other byte order is refused rather
 * than misread: ranks are assumed to share the binary and the architecture), then fixed-size fields:
 * u32 / i32 / u64 / f64, each memcpy'd in host order. Doubles are copied bit for bit, so a slot unpacked
 * on rank 0 holds exactly what the worker computed (NaN payloads included) and results.json has the same
 * bytes as a single-process run. Arrays are a presence flag, a u64 count and the values. The reader checks
 * every length against the remaining bytes and every count and index against the job it belongs to.
 * A speed's fixed fields are packed by walking RBS_SPEED_FIELDS (rbs/result_fields.h), so a new field
 * travels without an edit here. An item with a coast-down (rbs_sweep_item.coastdown) carries after its
 * run-up slots the number of coast-down speeds run (u64) and their slots (no modes). */
#include "rbs/mpi_sweep.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/hash.h"
#include "rbs/result_fields.h"
#include "rbs/sim.h"

enum { MAGIC_JOB = 0x52425331u /* "RBS1" */, MAGIC_BATCH = 0x52425342u /* "RBSB" */ };

/* ---- writer ------------------------------------------------------------------------------------- */

static void put(rbs_buf *b, const void *p, size_t n) { rbs_buf_append(b, p, n); }

static void put_u32(rbs_buf *b, uint32_t v) { put(b, &v, sizeof v); }
static void put_i32(rbs_buf *b, int32_t v) { put(b, &v, sizeof v); }
static void put_u64(rbs_buf *b, uint64_t v) { put(b, &v, sizeof v); }
static void put_f64(rbs_buf *b, double v) { put(b, &v, sizeof v); }
static void put_f64s(rbs_buf *b, const double *v, size_t n) { put(b, v, n * sizeof *v); }
static void put_str(rbs_buf *b, const char *s)
{
    const size_t n = strlen(s);
    put_u64(b, n);
    put(b, s, n);
}
/* optional array: flag, count, values */
static void put_arr(rbs_buf *b, const double *v, size_t n)
{
    put_u32(b, v != NULL);
    if (v) {
        put_u64(b, n);
        put_f64s(b, v, n);
    }
}

/* ---- reader ------------------------------------------------------------------------------------- */

typedef struct rd {
    const unsigned char *p;
    size_t len, pos;
    int bad;
} rd;

static int get(rd *r, void *out, size_t n)
{
    if (r->bad || n > r->len - r->pos) {
        r->bad = 1;
        memset(out, 0, n);
        return 0;
    }
    memcpy(out, r->p + r->pos, n);
    r->pos += n;
    return 1;
}
static uint32_t get_u32(rd *r) { uint32_t v; get(r, &v, sizeof v); return v; }
static int32_t get_i32(rd *r) { int32_t v; get(r, &v, sizeof v); return v; }
static uint64_t get_u64(rd *r) { uint64_t v; get(r, &v, sizeof v); return v; }
static double get_f64(rd *r) { double v; get(r, &v, sizeof v); return v; }
static void get_f64s(rd *r, double *v, size_t n) { get(r, v, n * sizeof *v); }
static void get_str(rd *r, char *s, size_t cap)
{
    const uint64_t n = get_u64(r);
    if (r->bad || n >= cap || n > r->len - r->pos) {
        r->bad = 1;
        s[0] = '\0';
        return;
    }
    get(r, s, (size_t)n);
    s[n] = '\0';
}
/* optional array of at most max values (malloc'ed, at least one element so "present" stays non-NULL) */
static double *get_arr(rd *r, size_t *n, size_t max)
{
    *n = 0;
    if (!get_u32(r))
        return NULL;
    const uint64_t k = get_u64(r);
    if (r->bad || k > max || k * sizeof(double) > r->len - r->pos) {
        r->bad = 1;
        return NULL;
    }
    double *v = malloc((k ? (size_t)k : 1) * sizeof *v);
    if (!v) {
        r->bad = 2; /* out of memory */
        return NULL;
    }
    get_f64s(r, v, (size_t)k);
    *n = (size_t)k;
    return v;
}

/* ---- job ---------------------------------------------------------------------------------------- */

/* The fields of rbs_sweep_opts a job carries, in wire order (progress, progress_ud and cancel stay
 * behind): a new sweep option is one row here. J_I32_METHODS: one int32 per registered coefficient source,
 * in registry order (run_method). */
enum { J_F64, J_U32, J_I32, J_I32_METHODS };
static const struct {
    int type;
    size_t offset;
} JOB_FIELDS[] = {
    {J_F64, offsetof(rbs_sweep_opts, s.start)},         {J_F64, offsetof(rbs_sweep_opts, s.stop)},
    {J_F64, offsetof(rbs_sweep_opts, s.step)},          {J_U32, offsetof(rbs_sweep_opts, s.revolutions)},
    {J_U32, offsetof(rbs_sweep_opts, s.transient)},     {J_F64, offsetof(rbs_sweep_opts, s.tolerance)},
    {J_I32, offsetof(rbs_sweep_opts, s.mode)},          {J_I32_METHODS, offsetof(rbs_sweep_opts, run_method)},
    {J_U32, offsetof(rbs_sweep_opts, threads)},         {J_I32, offsetof(rbs_sweep_opts, fast)},
    {J_I32, offsetof(rbs_sweep_opts, early_exit)},      {J_I32, offsetof(rbs_sweep_opts, linear)},
    {J_U32, offsetof(rbs_sweep_opts, spectrum_spr)},    {J_F64, offsetof(rbs_sweep_opts, max_order)},
    {J_U32, offsetof(rbs_sweep_opts, history_revs)},    {J_U32, offsetof(rbs_sweep_opts, history_spr)},
    {J_I32, offsetof(rbs_sweep_opts, coastdown)},      {J_I32, offsetof(rbs_sweep_opts, shooting)},
    {J_I32, offsetof(rbs_sweep_opts, stiff_method)},
};
/* bytes of JOB_FIELDS[i] */
static size_t job_field_size(size_t i)
{
    return JOB_FIELDS[i].type == J_F64 ? sizeof(double)
           : JOB_FIELDS[i].type == J_I32_METHODS ? RBS_NMETHODS * sizeof(int32_t)
                                                 : sizeof(uint32_t);
}
_Static_assert(sizeof(int) == 4 && sizeof(unsigned) == 4, "J_U32 / J_I32 fields are 4 bytes");

int rbs_mpi_pack_job(rbs_buf *b, const rbs_mpi_job *j)
{
    const unsigned char *o = (const unsigned char *)&j->opts;
    put_u32(b, MAGIC_JOB);
    for (size_t i = 0; i < sizeof JOB_FIELDS / sizeof JOB_FIELDS[0]; i++)
        put(b, o + JOB_FIELDS[i].offset, job_field_size(i));
    put_str(b, j->ini);
    put_str(b, j->ini_sha256);
    put_str(b, j->samples_sha256);
    put_str(b, j->model_fingerprint);
    return b->failed ? RBS_ENOMEM : RBS_OK;
}

int rbs_mpi_unpack_job(const void *buf, size_t len, rbs_mpi_job *j, rbs_error *err)
{
    rd r = {buf, len, 0, 0};
    memset(j, 0, sizeof *j);
    unsigned char *o = (unsigned char *)&j->opts;
    if (get_u32(&r) != MAGIC_JOB)
        return rbs_error_set(err, RBS_EPARSE, "MPI job message: bad magic (ranks of different builds or byte order?)");
    for (size_t i = 0; i < sizeof JOB_FIELDS / sizeof JOB_FIELDS[0]; i++)
        get(&r, o + JOB_FIELDS[i].offset, job_field_size(i));
    get_str(&r, j->ini, sizeof j->ini);
    get_str(&r, j->ini_sha256, sizeof j->ini_sha256);
    get_str(&r, j->samples_sha256, sizeof j->samples_sha256);
    get_str(&r, j->model_fingerprint, sizeof j->model_fingerprint);
    if (r.bad || r.pos != len)
        return rbs_error_set(err, RBS_EPARSE, "MPI job message: truncated or malformed (%zu bytes)", len);
    return RBS_OK;
}

int rbs_mpi_model_fingerprint(const rbs_model *m, const rbs_sweep_opts *o, char hex[65], rbs_error *err)
{
    rbs_buf b = {0};
    put_f64s(&b, m->loo_rms, 3);
    put_f64s(&b, m->loo_max, 3);
    const double w0 = o->s.start, w1 = o->s.stop > o->s.start ? o->s.stop : o->s.start + 1.0;
    for (int i = 0; i <= 16; i++)
        for (int k = 0; k <= 8; k++) {
            double in[3];
            int clamped = 0;
            rbs_model_vp_inputs(m, 0.1 * k, w0 + (w1 - w0) * i / 16.0, in, &clamped);
            put_f64s(&b, in, 3);
        }
    if (b.failed) {
        rbs_buf_release(&b);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    const int st = rbs_hash_buffer(b.data, b.len, hex, err);
    rbs_buf_release(&b);
    return st;
}

/* ---- batch -------------------------------------------------------------------------------------- */

/* The fixed fields of a speed, in the order of RBS_SPEED_FIELDS (rbs/result_fields.h): doubles as f64,
 * unsigned as u32, int (counts, enum values) as i32. */
static void put_fields(rbs_buf *b, const void *rec, const rbs_field *fs, size_t nf)
{
    for (size_t i = 0; i < nf; i++) {
        const unsigned char *p = (const unsigned char *)rec + fs[i].offset;
        for (size_t k = 0; k < fs[i].n; k++)
            switch (fs[i].type) {
            case RBS_FT_REAL:
            case RBS_FT_REAL_OPT:
            case RBS_FT_REAL_REQ: {
                double v;
                memcpy(&v, p + k * sizeof v, sizeof v);
                put_f64(b, v);
                break;
            }
            case RBS_FT_UINT: {
                unsigned v;
                memcpy(&v, p + k * sizeof v, sizeof v);
                put_u32(b, v);
                break;
            }
            default: {
                int v;
                memcpy(&v, p + k * sizeof v, sizeof v);
                put_i32(b, v);
                break;
            }
            }
    }
}

static void put_speed(rbs_buf *b, const rbs_speed_result *s)
{
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    put_fields(b, s, fs, nf);
    put_arr(b, s->poincare, s->n_poincare * RBS_NPC);
    put_u64(b, s->n_spectrum);
    put_arr(b, s->spectrum_y1, s->spectrum_y1 ? s->n_spectrum : 0);
    put_arr(b, s->spectrum_y2, s->spectrum_y2 ? s->n_spectrum : 0);
    put_arr(b, s->fullspec_disk, s->fullspec_disk ? s->n_fullspec : 0);
    put_arr(b, s->fullspec_journal, s->fullspec_journal ? s->n_fullspec : 0);
}

static void put_modes(rbs_buf *b, const rbs_modes *m)
{
    put_f64(b, m->speed);
    put_u64(b, m->n);
    put_f64s(b, m->wd, 6);
    put_f64s(b, m->logdec, 6);
    put_f64(b, m->max_re);
    put_f64s(b, m->equilibrium, 4);
    put_f64(b, m->unbalance_y1);
}

int rbs_mpi_pack_batch(rbs_buf *b, const rbs_mpi_batch_info *info, const rbs_results *r,
                       const rbs_sweep_item *items, size_t n_items, const uint32_t *batch, size_t n_batch)
{
    put_u32(b, MAGIC_BATCH);
    put_i32(b, info->status);
    put_u64(b, (uint64_t)(int64_t)info->fail_item);
    put_str(b, info->msg);
    put_u32(b, info->threads);
    put_f64(b, info->busy_wall);
    put_f64(b, info->busy_cpu);
    for (int m = 0; m < RBS_NMETHODS; m++) {
        put_f64(b, info->m_wall[m]);
        put_f64(b, info->m_cpu[m]);
        put_u64(b, info->m_rhs[m]);
    }
    const size_t nb = info->status == RBS_OK ? n_batch : 0;
    put_u64(b, nb);
    for (size_t k = 0; k < nb; k++) {
        if (batch[k] >= n_items) {
            b->failed = 1;
            return RBS_EINVAL;
        }
        const rbs_sweep_item *it = &items[batch[k]];
        const rbs_method_result *mr = &r->methods[it->method];
        put_u32(b, batch[k]);
        for (size_t i = it->first; i < it->first + it->count; i++) {
            put_speed(b, &mr->speeds[i]);
            put_modes(b, &mr->modes[i]);
        }
        if (it->coastdown) {
            /* the item's coast-down: the number of speeds it ran, then their slots */
            const size_t nc = mr->coast ? mr->n_coast : 0;
            put_u64(b, nc);
            for (size_t i = 0; i < nc; i++)
                put_speed(b, &mr->coast[i]);
        }
    }
    return b->failed ? RBS_ENOMEM : RBS_OK;
}

static void free_slot_arrays(rbs_speed_result *s)
{
    free(s->poincare);
    free(s->spectrum_y1);
    free(s->spectrum_y2);
    free(s->fullspec_disk);
    free(s->fullspec_journal);
    free(s->hist); /* the sweep's own history of the speed (in-process only: never packed) */
    s->poincare = s->spectrum_y1 = s->spectrum_y2 = NULL;
    s->fullspec_disk = s->fullspec_journal = NULL;
    s->n_fullspec = 0;
    s->hist = NULL;
    s->n_poincare = s->n_hist = 0;
}

void rbs_mpi_release_item(rbs_results *r, const rbs_sweep_item *it)
{
    rbs_method_result *mr = &r->methods[it->method];
    if (!mr->speeds)
        return;
    for (size_t i = it->first; i < it->first + it->count && i < mr->n_speeds; i++)
        free_slot_arrays(&mr->speeds[i]);
    if (it->coastdown && mr->coast)
        for (size_t i = 0; i < mr->cap_coast; i++)
            free_slot_arrays(&mr->coast[i]);
}

/* the largest array a slot can hold: the job's revolutions bound both the Poincare points (one per kept
 * revolution) and the spectrum bins; a generous bound that still refuses absurd counts */
static size_t max_values(const rbs_results *r)
{
    return ((size_t)r->revolutions + 1) * (size_t)(r->spectrum_spr ? r->spectrum_spr : 64) * RBS_NPC + 64;
}

static void get_fields(rd *d, void *rec, const rbs_field *fs, size_t nf)
{
    for (size_t i = 0; i < nf; i++) {
        unsigned char *p = (unsigned char *)rec + fs[i].offset;
        for (size_t k = 0; k < fs[i].n; k++)
            switch (fs[i].type) {
            case RBS_FT_REAL:
            case RBS_FT_REAL_OPT:
            case RBS_FT_REAL_REQ: {
                const double v = get_f64(d);
                memcpy(p + k * sizeof v, &v, sizeof v);
                break;
            }
            case RBS_FT_UINT: {
                const unsigned v = get_u32(d);
                memcpy(p + k * sizeof v, &v, sizeof v);
                break;
            }
            default: {
                const int v = get_i32(d);
                memcpy(p + k * sizeof v, &v, sizeof v);
                break;
            }
            }
    }
}

static int get_speed(rd *d, rbs_speed_result *s, size_t maxv)
{
    rbs_speed_result t;
    memset(&t, 0, sizeof t);
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    get_fields(d, &t, fs, nf);
    size_t n;
    t.poincare = get_arr(d, &n, maxv);
    if (n % RBS_NPC)
        d->bad = 1;
    t.n_poincare = n / RBS_NPC;
    const uint64_t ns = get_u64(d);
    size_t n1, n2;
    t.spectrum_y1 = get_arr(d, &n1, maxv);
    t.spectrum_y2 = get_arr(d, &n2, maxv);
    if (ns > maxv || (t.spectrum_y1 && n1 != ns) || (t.spectrum_y2 && n2 != ns))
        d->bad = d->bad ? d->bad : 1;
    t.n_spectrum = (size_t)ns;
    size_t nf1, nf2;
    t.fullspec_disk = get_arr(d, &nf1, maxv);
    t.fullspec_journal = get_arr(d, &nf2, maxv);
    if (nf1 != nf2 || (nf1 && ns && nf1 != 2 * ns - 1))
        d->bad = d->bad ? d->bad : 1;
    t.n_fullspec = nf1;
    if (d->bad) {
        free_slot_arrays(&t);
        return 0;
    }
    if (t.speed != s->speed && !(isnan(t.speed) && isnan(s->speed))) {
        free_slot_arrays(&t);
        d->bad = 3; /* slot of another speed: the job differs */
        return 0;
    }
    free_slot_arrays(s);
    *s = t;
    return 1;
}

static int get_modes(rd *d, rbs_modes *m)
{
    rbs_modes t;
    memset(&t, 0, sizeof t);
    t.speed = get_f64(d);
    const uint64_t n = get_u64(d);
    if (n > 6)
        d->bad = 1;
    t.n = (size_t)n;
    get_f64s(d, t.wd, 6);
    get_f64s(d, t.logdec, 6);
    t.max_re = get_f64(d);
    get_f64s(d, t.equilibrium, 4);
    t.unbalance_y1 = get_f64(d);
    if (d->bad)
        return 0;
    *m = t;
    return 1;
}

int rbs_mpi_unpack_batch(const void *buf, size_t len, rbs_mpi_batch_info *info, rbs_results *r,
                         const rbs_sweep_item *items, size_t n_items, uint32_t *batch_out, size_t *n_batch_out,
                         rbs_error *err)
{
    rd d = {buf, len, 0, 0};
    memset(info, 0, sizeof *info);
    *n_batch_out = 0;
    if (get_u32(&d) != MAGIC_BATCH)
        return rbs_error_set(err, RBS_EPARSE, "MPI batch message: bad magic (ranks of different builds or byte order?)");
    info->status = get_i32(&d);
    info->fail_item = (long)(int64_t)get_u64(&d);
    get_str(&d, info->msg, sizeof info->msg);
    info->threads = get_u32(&d);
    info->busy_wall = get_f64(&d);
    info->busy_cpu = get_f64(&d);
    for (int m = 0; m < RBS_NMETHODS; m++) {
        info->m_wall[m] = get_f64(&d);
        info->m_cpu[m] = get_f64(&d);
        info->m_rhs[m] = (unsigned long)get_u64(&d);
    }
    const uint64_t nb = get_u64(&d);
    if (d.bad || nb > n_items)
        return rbs_error_set(err, RBS_EPARSE, "MPI batch message: malformed header (%zu bytes)", len);
    const size_t maxv = max_values(r);
    for (uint64_t k = 0; k < nb; k++) {
        const uint32_t idx = get_u32(&d);
        if (d.bad || idx >= n_items)
            return rbs_error_set(err, RBS_EPARSE, "MPI batch message: item index %u out of range", (unsigned)idx);
        const rbs_sweep_item *it = &items[idx];
        rbs_method_result *mr = &r->methods[it->method];
        if (!mr->present || it->first + it->count > mr->n_speeds)
            return rbs_error_set(err, RBS_EPARSE, "MPI batch message: item %u does not fit this sweep", (unsigned)idx);
        for (size_t i = it->first; i < it->first + it->count; i++)
            if (!get_speed(&d, &mr->speeds[i], maxv) || !get_modes(&d, &mr->modes[i]))
                return d.bad == 2 ? rbs_error_set(err, RBS_ENOMEM, "out of memory unpacking MPI results")
                                  : rbs_error_set(err, RBS_EPARSE,
                                                  "MPI batch message: malformed slot of speed %g (item %u)%s",
                                                  mr->speeds[i].speed, (unsigned)idx,
                                                  d.bad == 3 ? ": another speed grid (ranks disagree on the job)" : "");
        if (it->coastdown) {
            const uint64_t nc = get_u64(&d);
            if (d.bad || !mr->coast || nc > mr->cap_coast)
                return rbs_error_set(err, RBS_EPARSE, "MPI batch message: item %u: bad coast-down count", (unsigned)idx);
            for (size_t i = 0; i < (size_t)nc; i++)
                if (!get_speed(&d, &mr->coast[i], maxv))
                    return d.bad == 2 ? rbs_error_set(err, RBS_ENOMEM, "out of memory unpacking MPI results")
                                      : rbs_error_set(err, RBS_EPARSE,
                                                      "MPI batch message: malformed coast-down slot of speed %g (item %u)%s",
                                                      mr->coast[i].speed, (unsigned)idx,
                                                      d.bad == 3 ? ": another speed grid (ranks disagree on the job)" : "");
            mr->n_coast = (size_t)nc;
        }
        if (batch_out)
            batch_out[k] = idx;
        (*n_batch_out)++;
    }
    if (d.pos != len)
        return rbs_error_set(err, RBS_EPARSE, "MPI batch message: %zu trailing bytes", len - d.pos);
    return RBS_OK;
}
