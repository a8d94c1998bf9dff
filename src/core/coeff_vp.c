/* coeff_vp.c — the coefficient source `vp` (rbs/coeff_source.h; doc/method.md §3.3–3.4, §3.10): v_z, z and τ
 * read from the RBF response surfaces of the samples at (ε, ω = Ω/Ω_ref), clamped into the sample box, then
 * Childs' K0, D0, Mf of §3.1 (rbs_model_seal_base) with those v_z and z, K and D with the (1 − ε²) factors.
 *
 * Speed-up (doc/method.md §3.4): Ω is fixed during a run, so v_z(ε), z(ε), τ(ε) at this ω and the Childs
 * coefficients built from them are tabulated once per speed on a uniform ε grid and read with 4-point
 * Lagrange interpolation; the table is refined until it agrees with the direct evaluation to 1e-10. The
 * slopes d/dε are the derivative of the Lagrange polynomial (the exact slope of what `at` evaluates; 0
 * outside the sample box, where the inputs are clamped); on the direct path (fast = 0) a central difference
 * in ε with step 1e-6. Moved from rotor.c unchanged (every result the same bit for bit). Numbers only.
 *
 * The table cache (issue 24, rbs_vp_cache in rbs/coeff_source.h): a sweep prepares the same speed on several
 * rotors (the run-up, the coast-down on the same rotor, the Floquet pass's rotor, the Lyapunov tasks' rotors,
 * the located return): about 250 of pump-default's 400 VP tables were duplicates, 1.1 G of VP's 21.3 G
 * instructions. The table depends on the model and ω only, so the first build at a speed is stored under the
 * speed's bits and later preparations copy it (the nodes, h, 1/h and the measured error: the same bits as a
 * build). */
#include "rbs/coeff_source.h"

#include "rbs/bulkflow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TABLE_MIN 256
#define TABLE_MAX 65536
#define TABLE_TOL 1e-10

typedef struct vp_state {
    const rbs_model *m;
    double omega;
    int fast;                /* 1: the table of this speed is read; 0: direct evaluation */
    double elo, ehi, wlo, whi, wclamped; /* the sample box; wclamped: ω used (inside the box) */
    int speed_clamped;
    size_t nt;               /* intervals; nodes = nt + 1 (0: no table) */
    double h, inv_h;
    double *tab;             /* (nt+1) × 4: K0, D0, Mf, tau */
    size_t cap;
    double *mid;             /* nt × 4: direct values at the interval middles checked (the next level's odd nodes) */
    int shared;              /* the three surfaces share their points: one pass of kernel values (rbf.c) */
    double tab_err;
    rbs_seal_ecc ecc;        /* the seal's exponents n1, n2, classified once */
    rbs_vp_cache *cache;     /* the model's shared tables (NULL: none) */
} vp_state;

/* One stored table: the speed's bits, intervals, spacing and its inverse, the measured error, the nodes. */
typedef struct vp_entry {
    unsigned long long key;
    size_t nt;
    double h, inv_h, err;
    double *tab; /* (nt+1) × 4 */
} vp_entry;

struct rbs_vp_cache {
    const rbs_model *m; /* the model served */
    vp_entry *e;
    size_t n, cap, doubles, hits;
};

int rbs_vp_cache_new(rbs_vp_cache **out, const rbs_model *m, rbs_error *err)
{
    *out = calloc(1, sizeof **out);
    if (!*out)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for the VP table cache");
    (*out)->m = m;
    return RBS_OK;
}

void rbs_vp_cache_free(rbs_vp_cache *c)
{
    if (!c)
        return;
    for (size_t i = 0; i < c->n; i++)
        free(c->e[i].tab);
    free(c->e);
    free(c);
}

size_t rbs_vp_cache_size(const rbs_vp_cache *c) { return c ? c->n : 0; }
size_t rbs_vp_cache_hits(const rbs_vp_cache *c) { return c ? c->hits : 0; }

static unsigned long long speed_key(double omega)
{
    unsigned long long k;
    memcpy(&k, &omega, sizeof k);
    return k;
}

/* Room for tables of nt intervals in s (tab and the build's middles). RBS_OK or RBS_ENOMEM. */
static int ensure_cap(vp_state *s, size_t nt, rbs_error *err)
{
    if (nt + 1 <= s->cap)
        return RBS_OK;
    double *t = realloc(s->tab, 4 * (nt + 1) * sizeof *t), *mid = NULL;
    if (t)
        s->tab = t;
    if (t)
        mid = realloc(s->mid, 4 * nt * sizeof *mid);
    if (!t || !mid)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory for the VP table");
    s->mid = mid;
    s->cap = nt + 1;
    return RBS_OK;
}

/* The stored table at s->omega copied into s: 1 when found, 0 when not (or no room to copy it: built). */
static int cache_get(vp_state *s)
{
    rbs_vp_cache *c = s->cache;
    const unsigned long long key = speed_key(s->omega);
    int found = 0;
#pragma omp critical(rbs_vp_cache)
    for (size_t i = 0; i < c->n; i++)
        if (c->e[i].key == key) {
            const vp_entry *e = &c->e[i];
            if (ensure_cap(s, e->nt, NULL) == RBS_OK) {
                memcpy(s->tab, e->tab, 4 * (e->nt + 1) * sizeof *s->tab);
                s->nt = e->nt;
                s->h = e->h;
                s->inv_h = e->inv_h;
                s->tab_err = e->err;
                c->hits++;
                found = 1;
            }
            break;
        }
    return found;
}

/* Store s's table (just built at s->omega), unless the speed is stored already or the cache is full; a
 * failed allocation only skips the store. */
static void cache_put(const vp_state *s)
{
    rbs_vp_cache *c = s->cache;
    const unsigned long long key = speed_key(s->omega);
    const size_t nd = 4 * (s->nt + 1);
#pragma omp critical(rbs_vp_cache)
    {
        int have = 0;
        for (size_t i = 0; i < c->n && !have; i++)
            have = c->e[i].key == key;
        if (!have && c->doubles + nd <= RBS_VP_CACHE_MAX_DOUBLES) {
            if (c->n == c->cap) {
                const size_t nc = c->cap ? 2 * c->cap : 64;
                vp_entry *ne = realloc(c->e, nc * sizeof *ne);
                if (ne) {
                    c->e = ne;
                    c->cap = nc;
                }
            }
            double *t = c->n < c->cap ? malloc(nd * sizeof *t) : NULL;
            if (t) {
                memcpy(t, s->tab, nd * sizeof *t);
                c->e[c->n++] = (vp_entry){.key = key, .nt = s->nt, .h = s->h, .inv_h = s->inv_h, .err = s->tab_err,
                                          .tab = t};
                c->doubles += nd;
            }
        }
    }
}

static int vp_alloc(const rbs_model *m, void **state, rbs_error *err)
{
    *state = NULL;
    if (!m->vp[0])
        return rbs_error_set(err, RBS_EINVAL, "VP method needs fitted response surfaces");
    vp_state *s = calloc(1, sizeof *s);
    if (!s)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    s->m = m;
    rbs_seal_ecc_prepare(&m->seal, &s->ecc);
    rbs_rbf_bounds(m->vp[0], &s->elo, &s->ehi, &s->wlo, &s->whi);
    s->shared = rbs_rbf_same_points(m->vp[0], m->vp[1]) && rbs_rbf_same_points(m->vp[0], m->vp[2]);
    s->cache = m->vp_cache && m->vp_cache->m == m ? m->vp_cache : NULL; /* only the model it was made for */
    *state = s;
    return RBS_OK;
}

static void vp_free(void *state)
{
    vp_state *s = state;
    if (!s)
        return;
    free(s->tab);
    free(s->mid);
    free(s);
}

/* Direct VP coefficients at eps (clamped into the box) for the current speed. */
static int vp_direct_at(const vp_state *s, double eps, double out[4], rbs_error *err)
{
    const rbs_model *m = s->m;
    double x = eps, y = s->wclamped, in[3];
    rbs_rbf_clamp(m->vp[0], &x, &y);
    if (s->shared) {
        const rbs_rbf *const f[3] = {m->vp[0], m->vp[1], m->vp[2]};
        rbs_rbf_eval_shared(f, 3, x, y, in);
    } else {
        for (int q = 0; q < 3; q++)
            in[q] = rbs_rbf_eval(m->vp[q], x, y);
    }
    rbs_seal_base b;
    int st = rbs_model_seal_base(m, s->omega, in[0], in[1], &b, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "VP seal coefficients at eps %.4g, speed %g rad/s", x, s->omega);
    out[0] = b.K0;
    out[1] = b.D0;
    out[2] = b.Mf;
    out[3] = in[2];
    return RBS_OK;
}

/* Cell of the 1-D table for eccentricity eps: the index i of the second of the four nodes i-1..i+2 of the
 * Lagrange stencil (clamped to 1..nt-2), and *t, the position from node i in units of the spacing. */
static inline long table_cell(const vp_state *s, double eps, double *t)
{
    const double u = (eps - s->elo) * s->inv_h;
    long i = (long)u; /* = floor(u): eps >= elo (the callers clamp it) */
    if (i < 1)
        i = 1;
    if (i > (long)s->nt - 2)
        i = (long)s->nt - 2;
    *t = u - (double)i;
    return i;
}

static inline void table_lookup(const vp_state *s, double eps, double out[4])
{
    double t;
    const long i = table_cell(s, eps, &t);
    const double tm = t - 1.0, tp = t + 1.0, t2 = t - 2.0;
    const double w0 = -t * tm * t2 / 6.0, w1 = tp * tm * t2 / 2.0, w2 = -tp * t * t2 / 2.0,
                 w3 = tp * t * tm / 6.0;
    const double *a = s->tab + 4 * (size_t)(i - 1);
    for (int q = 0; q < 4; q++)
        out[q] = w0 * a[q] + w1 * a[4 + q] + w2 * a[8 + q] + w3 * a[12 + q];
}

/* The lookup and the slope of its Lagrange polynomial d/dε. */
static inline void table_lookup_d(const vp_state *s, double eps, double out[4], double dout[4])
{
    double t;
    const long i = table_cell(s, eps, &t);
    const double tm = t - 1.0, tp = t + 1.0, t2 = t - 2.0;
    const double w0 = -t * tm * t2 / 6.0, w1 = tp * tm * t2 / 2.0, w2 = -tp * t * t2 / 2.0,
                 w3 = tp * t * tm / 6.0;
    const double tt = t * t, ih = s->inv_h;
    const double d0 = -(3.0 * tt - 6.0 * t + 2.0) / 6.0 * ih, d1 = (3.0 * tt - 4.0 * t - 1.0) / 2.0 * ih,
                 d2 = -(3.0 * tt - 2.0 * t - 2.0) / 2.0 * ih, d3 = (3.0 * tt - 1.0) / 6.0 * ih;
    const double *a = s->tab + 4 * (size_t)(i - 1);
    for (int q = 0; q < 4; q++) {
        out[q] = w0 * a[q] + w1 * a[4 + q] + w2 * a[8 + q] + w3 * a[12 + q];
        dout[q] = d0 * a[q] + d1 * a[4 + q] + d2 * a[8 + q] + d3 * a[12 + q];
    }
}

/* Largest relative difference (per column, against the column scale sc) between the table and the direct
 * values d at eps. */
static double table_diff(const vp_state *s, double eps, const double d[4], const double sc[4])
{
    double t[4], worst = 0.0;
    table_lookup(s, eps, t);
    for (int q = 0; q < 4; q++)
        if (sc[q] > 0)
            worst = fmax(worst, fabs(t[q] - d[q]) / sc[q]);
    return worst;
}

/* The table at this speed: nt = 256, 512, ... intervals until the interpolant matches the direct values to
 * TABLE_TOL at the middle of every interval (the cubic RBF's third derivative jumps at the samples' ε, so the
 * error is not smooth across the range and a sparse check can miss it) and at 97 points at irrational
 * offsets. The result depends on ω alone. No value is evaluated twice: the nodes of level 2nt are those of
 * level nt (even) and its interval middles (odd; elo + (2j+1)(h/2) and elo + (j+½)h are the same double,
 * as h/2 is exact), and a level's check stops at its first miss — the middles checked so far become nodes,
 * the rest are evaluated then. */
static int build_table(vp_state *s, rbs_error *err)
{
    size_t nmid = 0; /* middles of the previous level evaluated (a prefix: they are checked in order) */
    for (size_t nt = TABLE_MIN; nt <= TABLE_MAX; nt *= 2) {
        const int cst = ensure_cap(s, nt, err);
        if (cst != RBS_OK)
            return cst;
        const size_t prev = nt == TABLE_MIN ? 0 : nt / 2; /* intervals of the previous level (0: none) */
        s->nt = nt;
        s->h = (s->ehi - s->elo) / (double)nt;
        s->inv_h = 1.0 / s->h;
        if (prev) { /* spread the previous nodes to the even places (from the top: no overwrite) */
            for (size_t j = prev + 1; j-- > 0;)
                memmove(s->tab + 8 * j, s->tab + 4 * j, 4 * sizeof *s->tab);
        }
        for (size_t i = prev ? 1 : 0; i <= nt; i += prev ? 2 : 1) {
            const size_t j = i / 2; /* odd node i = middle j of the previous level */
            if (prev && j < nmid) {
                memcpy(s->tab + 4 * i, s->mid + 4 * j, 4 * sizeof *s->tab);
                continue;
            }
            int st = vp_direct_at(s, s->elo + (double)i * s->h, s->tab + 4 * i, err);
            if (st != RBS_OK)
                return st;
        }
        /* scale of each column for the relative check */
        double sc[4] = {0, 0, 0, 0};
        for (size_t i = 0; i <= nt; i++)
            for (int q = 0; q < 4; q++)
                sc[q] = fmax(sc[q], fabs(s->tab[4 * i + q]));
        double worst = 0.0;
        nmid = 0;
        for (size_t k = 0; k < nt + 97 && worst < TABLE_TOL; k++) {
            double d[4], *dk = k < nt ? s->mid + 4 * k : d;
            const double e = k < nt ? s->elo + ((double)k + 0.5) * s->h
                                    : s->elo + (s->ehi - s->elo) *
                                                   fmod(0.5 + (double)(k - nt) * 0.6180339887498949, 1.0);
            int st = vp_direct_at(s, e, dk, err);
            if (st != RBS_OK)
                return st;
            if (k < nt)
                nmid = k + 1;
            worst = fmax(worst, table_diff(s, e, dk, sc));
        }
        s->tab_err = worst; /* at a miss: the first difference above the tolerance */
        if (worst < TABLE_TOL)
            return RBS_OK;
    }
    return rbs_error_set(err, RBS_ENUMERIC,
                         "VP table at speed %g rad/s did not reach %g relative error with %d nodes (%.3g at the first "
                         "miss)", s->omega, TABLE_TOL, TABLE_MAX, s->tab_err);
}

static int vp_prepare(void *state, double omega, int fast, rbs_error *err)
{
    vp_state *s = state;
    s->omega = omega;
    s->fast = fast;
    double w = omega / rbs_model_omega_ref(s->m);
    s->speed_clamped = (w < s->wlo || w > s->whi);
    s->wclamped = fmin(fmax(w, s->wlo), s->whi);
    if (!fast) {
        s->nt = 0;
        double tmp[4];
        return vp_direct_at(s, 0.5 * (s->elo + s->ehi), tmp, err); /* validates the formula's range */
    }
    if (s->cache && cache_get(s))
        return RBS_OK;
    int st = build_table(s, err);
    if (st == RBS_OK && s->cache)
        cache_put(s);
    if (st == RBS_ENUMERIC) {
        /* A surface too rough for the 1-D table at the tolerance (seen with some fitted surfaces whose
         * kernel has a jumping derivative at many sample eccentricities): this speed evaluates the RBF
         * directly at every RHS call instead — slower, exactly the reference path, never a failed sweep. */
        rbs_error_clear(err);
        s->fast = 0;
        s->nt = 0;
        double tmp[4];
        return vp_direct_at(s, 0.5 * (s->elo + s->ehi), tmp, err);
    }
    return st;
}

static int vp_at(const void *state, double eps, rbs_seal_coeffs *c)
{
    const vp_state *s = state;
    double f1, f2;
    rbs_seal_ecc_factors(&s->ecc, eps, &f1, &f2);
    double v[4];
    const double ec = eps < s->elo ? s->elo : eps > s->ehi ? s->ehi : eps; /* eps is finite: no fmin/fmax call */
    if (s->fast) {
        table_lookup(s, ec, v);
    } else if (vp_direct_at(s, ec, v, NULL) != RBS_OK) {
        return 1;
    }
    c->K = v[0] * f1;
    c->D = v[1] * f2;
    c->Mf = v[2];
    c->tau = v[3];
    return 0;
}

static int vp_at_d(const void *state, double eps, rbs_seal_coeffs *c, rbs_seal_coeffs *dc)
{
    const vp_state *s = state;
    double f1, f2, df1, df2;
    rbs_seal_ecc_factors(&s->ecc, eps, &f1, &f2); /* as vp_at */
    rbs_coeff_source_ecc_slopes(&s->m->seal, eps, f1, f2, &df1, &df2);
    double v[4], dv[4] = {0, 0, 0, 0};
    const int inside = eps >= s->elo && eps <= s->ehi;
    const double ec = fmin(fmax(eps, s->elo), s->ehi);
    if (s->fast) {
        table_lookup_d(s, ec, v, dv);
        if (!inside)
            dv[0] = dv[1] = dv[2] = dv[3] = 0.0;
    } else {
        if (vp_direct_at(s, ec, v, NULL) != RBS_OK)
            return 1;
        if (inside) {
            const double h = 1e-6;
            const double ep = fmin(ec + h, s->ehi), em = fmax(ec - h, s->elo);
            double vp[4], vm[4];
            if (ep > em && vp_direct_at(s, ep, vp, NULL) == RBS_OK && vp_direct_at(s, em, vm, NULL) == RBS_OK)
                for (int q = 0; q < 4; q++)
                    dv[q] = (vp[q] - vm[q]) / (ep - em);
        }
    }
    c->K = v[0] * f1;
    c->D = v[1] * f2;
    c->Mf = v[2];
    c->tau = v[3];
    dc->K = dv[0] * f1 + v[0] * df1;
    dc->D = dv[1] * f2 + v[1] * df2;
    dc->Mf = dv[2];
    dc->tau = dv[3];
    return 0;
}

static int vp_clamped(const void *state, double eps)
{
    const vp_state *s = state;
    if (s->speed_clamped)
        return 1;
    return eps < s->elo || eps > s->ehi;
}

static size_t vp_table_size(const void *state)
{
    const vp_state *s = state;
    return s->nt ? s->nt + 1 : 0;
}

static double vp_table_error(const void *state) { return ((const vp_state *)state)->tab_err; }

static int vp_direct(const rbs_model *m, double omega, double eps, rbs_seal_coeffs *c, rbs_seal_base *b,
                     double in[3], int *clamped, rbs_error *err)
{
    if (!m->vp[0])
        return rbs_error_set(err, RBS_EINVAL, "VP surfaces not fitted");
    double v[3];
    int cl = 0;
    rbs_model_vp_inputs(m, eps, omega, v, &cl);
    return rbs_coeff_source_direct_end(m, omega, eps, v, cl, "vp", c, b, in, clamped, err);
}

static void vp_describe(const rbs_model *m, char *buf, size_t len)
{
    if (!m->vp[0]) {
        snprintf(buf, len, "VP coefficients: response surfaces of v_z, z and tau over (eps, speed), not fitted.");
        return;
    }
    double elo, ehi, wlo, whi;
    rbs_rbf_bounds(m->vp[0], &elo, &ehi, &wlo, &whi);
    snprintf(buf, len,
             "VP coefficients: v_z, z and tau from %s RBF surfaces of %zu samples over eps %.4g to %.4g and %.4g to "
             "%.4g rpm (clamped outside), tabulated in eps once per speed; K0, D0, Mf from Childs' short-seal "
             "formulas%s with those v_z and z, K and D with the (1 - eps^2) factors.",
             rbs_rbf_kernel_name(rbs_rbf_kernel_of(m->vp[0])), rbs_rbf_size(m->vp[0]), elo, ehi,
             wlo * m->reference_rpm, whi * m->reference_rpm,
             m->seal_coefficients == RBS_BULKFLOW_BLACK_JENSSEN ? " with Black & Jenssen's finite-length factors" : "");
}

const rbs_coeff_source_type rbs_coeff_source_vp = {
    .name = "vp",
    .title = "v_z, z and tau from the RBF response surfaces of the samples",
    .section = "vp",
    .alloc = vp_alloc,
    .free = vp_free,
    .prepare = vp_prepare,
    .at = vp_at,
    .at_d = vp_at_d,
    .clamped = vp_clamped,
    .table_size = vp_table_size,
    .table_error = vp_table_error,
    .direct = vp_direct,
    .describe = vp_describe,
};
