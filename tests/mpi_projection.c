/* mpi_projection.c — makespan projection of the MPI sweep, run by `make bench-mpi`.
 *
 *   mpi_projection RESULTS.json [RESULTS_N2.json] [--variants 50] [--step 1] [--ranks 8,64,512]
 *
 * Per-item costs come from a real single-rank run's results.json (independent mode, --threads 1): the
 * cost of a speed is its RHS evaluations (rhs_per_rev × revolutions integrated) times its method's CPU
 * seconds per RHS evaluation (timings.<method>.cpu_seconds / rhs_evals), so the costs add up to the
 * measured CPU time and keep the measured profile (settled speeds end their transient early; speeds
 * near and past the instability run it in full and cost several times more). rank 0's serial part per
 * sweep is the measured timings.finish_seconds (events, and the characteristic speeds re-run with time
 * histories, run with one thread), and each worker starts a job after loading the variant (timed here
 * with rbs_variant_load).
 *
 * The nightly batch: V variants × 2 methods × the speeds start:step:stop (1411 at 1 rad/s over
 * 90..1500), independent mode. Variant v's cost profile is the measured one, linearly interpolated onto
 * the finer grid and stretched along the speed axis by a factor in [0.85, 1.15] (deterministic), since
 * instabilities set in at other speeds on other pumps.
 *
 * Dealing simulated as src/cli/mpi_sweep.c does it with one thread per rank: one item at a time, in the
 * fixed item order; up to 8 ranks rank 0 computes too and takes an item whenever it is free, beyond it
 * only deals; every worker is kept PREFETCH = 2 items ahead (so the tail can leave items queued on a busy
 * rank); rank 0 serves the results one at a time, each costing the pack + unpack time measured here on
 * the real slots plus 10 us of transfer. Policies:
 *   per-variant  what `sweep`/`run` do now: one job per variant, one after the other; rank 0 runs each
 *                job's finish while the workers wait, with the threads of the ranks on its node
 *                (--node-ranks, 32), the history re-runs spread evenly over them;
 *   pooled       one queue over the whole batch, each variant's finish a task queued when its last item
 *                is done (what a batch-level driver would give; not implemented);
 *   bound        max(total work / N, longest task).
 * With a second results.json (the same job on 2 ranks) the simulator is checked against the
 * measured wall time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rbs/mpi_sweep.h"
#include "rbs/results.h"
#include "rbs/sweep.h"
#include "rbs/variant.h"

enum { PREFETCH = 2, ROOT_COMPUTES_MAX_RANKS = 8 };

typedef struct profile {
    size_t n;
    double *speed, *cost[2]; /* per method (index RBS_METHOD_*) */
    int present[2];
} profile;

static double wallclock(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Costs [s] of each speed of each method of r. */
static int make_profile(const rbs_results *r, profile *p)
{
    memset(p, 0, sizeof *p);
    for (int m = 0; m < 2; m++) {
        const rbs_method_result *M = &r->methods[m];
        if (!M->present)
            continue;
        if (p->n && p->n != M->n_speeds)
            return 0;
        p->n = M->n_speeds;
        p->present[m] = 1;
        p->cost[m] = calloc(p->n, sizeof(double));
        p->speed = p->speed ? p->speed : calloc(p->n, sizeof(double));
        double tot = 0;
        for (size_t i = 0; i < p->n; i++) {
            const rbs_speed_result *s = &M->speeds[i];
            const double kept = (double)(r->revolutions - r->transient);
            const double revs = isfinite(s->revs_run) ? s->revs_run /* integrated revolutions (older files: none) */
                                : s->outcome == 0 ? (double)s->transient_used + kept : fmax(1.0, (double)s->outcome_rev);
            p->cost[m][i] = s->rhs_per_rev * revs;
            p->speed[i] = s->speed;
            tot += p->cost[m][i];
        }
        const double per_eval = M->cpu_seconds / (tot > 0 ? tot : 1.0);
        for (size_t i = 0; i < p->n; i++)
            p->cost[m][i] *= per_eval;
    }
    return p->n > 0;
}

/* cost of method m at speed w on the measured profile (linear interpolation, clamped) */
static double cost_at(const profile *p, int m, double w)
{
    if (w <= p->speed[0])
        return p->cost[m][0];
    if (w >= p->speed[p->n - 1])
        return p->cost[m][p->n - 1];
    size_t i = 0;
    while (i + 1 < p->n && p->speed[i + 1] < w)
        i++;
    const double f = (w - p->speed[i]) / (p->speed[i + 1] - p->speed[i]);
    return p->cost[m][i] * (1 - f) + p->cost[m][i + 1] * f;
}

/* ---- simulation ----------------------------------------------------------------------------------- */

typedef struct task {
    double cost;
    int job;    /* variant */
    int finish; /* 1: the variant's finish (pooled policy) */
} task;

/* Deal the tasks of one job [t0 ...] over N ranks; rank 0 free from t0, workers from t0 + load.
 * Returns the time the last item ends. Plain O(tasks × N) scan: fine for N <= 512. */
static double deal(int N, const task *tasks, size_t nt, double t0, double load, double service)
{
    /* src/cli/mpi_sweep.c: rank 0 computes only up to ROOT_COMPUTES_MAX_RANKS ranks; it serves one
     * result (receive + unpack, then the next assignment) in `service` seconds, one at a time */
    const int root_computes = N <= ROOT_COMPUTES_MAX_RANKS;
    double r0_free = t0; /* rank 0's dispatching is busy until then */
    double *busy_until = malloc((size_t)N * sizeof(double)); /* when each rank's queue drains */
    double *next_slot = malloc((size_t)N * sizeof(double));  /* when a worker can take one more item */
    double **ring = malloc((size_t)N * sizeof(double *));
    for (int r = 0; r < N; r++) {
        busy_until[r] = r == 0 ? t0 : t0 + load;
        next_slot[r] = busy_until[r];
        ring[r] = calloc(PREFETCH, sizeof(double));
        for (int k = 0; k < PREFETCH; k++)
            ring[r][k] = busy_until[r];
    }
    double end = t0;
    for (size_t i = 0; i < nt; i++) {
        /* the rank that asks first: rank 0 when it is free, a worker when a prefetch slot frees */
        int best = root_computes ? 0 : -1;
        double bt = root_computes ? busy_until[0] : INFINITY;
        for (int r = 1; r < N; r++)
            if (next_slot[r] < bt) {
                bt = next_slot[r];
                best = r;
            }
        double start = busy_until[best];
        if (best) { /* the assignment leaves rank 0 once it has served the request */
            r0_free = fmax(r0_free, bt) + service;
            start = fmax(start, r0_free);
        }
        const double fin = start + tasks[i].cost;
        busy_until[best] = fin;
        if (fin > end)
            end = fin;
        if (best) { /* ring of the end times of its last PREFETCH items: a slot frees when the oldest ends */
            memmove(ring[best], ring[best] + 1, (PREFETCH - 1) * sizeof(double));
            ring[best][PREFETCH - 1] = fin;
            next_slot[best] = ring[best][0];
        }
    }
    for (int r = 0; r < N; r++)
        free(ring[r]);
    free(ring);
    free(busy_until);
    free(next_slot);
    return end;
}

/* Pooled: one queue; a variant's finish is queued when its last item ends (placed before later items). */
static double deal_pooled(int N, const task *items, size_t ni, int jobs, double finish, double service)
{
    const int first = N <= ROOT_COMPUTES_MAX_RANKS ? 0 : 1; /* the ranks that compute: [first, N) */
    /* simplified: every rank takes the next task when free (prefetch hides latency); the finish task of
     * job v becomes available when the items of v are done and goes first in the queue */
    double *fr = calloc((size_t)N, sizeof(double));
    double *job_done = calloc((size_t)jobs, sizeof(double));
    int *left = calloc((size_t)jobs, sizeof(int));
    for (size_t i = 0; i < ni; i++)
        left[items[i].job]++;
    double *pend = malloc((size_t)jobs * sizeof(double)); /* availability time of pending finishes */
    int np = 0;
    size_t next = 0;
    double end = 0;
    while (next < ni || np > 0) {
        int r = first;
        for (int k = first + 1; k < N; k++)
            if (fr[k] < fr[r])
                r = k;
        const double t = fr[r];
        /* a finish whose variant is done by t goes first */
        int pick = -1;
        for (int k = 0; k < np; k++)
            if (pend[k] <= t && (pick < 0 || pend[k] < pend[pick]))
                pick = k;
        if (pick >= 0 || next >= ni) {
            if (pick < 0) { /* only finishes left: wait for the earliest */
                pick = 0;
                for (int k = 1; k < np; k++)
                    if (pend[k] < pend[pick])
                        pick = k;
            }
            const double s = fmax(t, pend[pick]);
            fr[r] = s + finish;
            pend[pick] = pend[--np];
        } else {
            const task *it = &items[next++];
            fr[r] = t + it->cost;
            if (fr[r] > job_done[it->job])
                job_done[it->job] = fr[r];
            if (--left[it->job] == 0)
                pend[np++] = job_done[it->job];
        }
        if (fr[r] > end)
            end = fr[r];
    }
    free(fr);
    free(job_done);
    free(left);
    free(pend);
    return N > 1 ? fmax(end, (double)ni * service) : end; /* rank 0 serves every result, one at a time */
}

static void parse_ranks(const char *s, int *out, int *n)
{
    *n = 0;
    while (*s && *n < 16) {
        out[(*n)++] = atoi(s);
        const char *c = strchr(s, ',');
        if (!c)
            break;
        s = c + 1;
    }
}

int main(int argc, char **argv)
{
    const char *path = NULL, *path2 = NULL;
    int V = 50, ranks[16] = {8, 64, 512}, nr = 3, node_ranks = 32;
    double step = 1.0, start = 90.0, stop = 1500.0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--variants") && i + 1 < argc)
            V = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--step") && i + 1 < argc)
            step = atof(argv[++i]);
        else if (!strcmp(argv[i], "--node-ranks") && i + 1 < argc)
            node_ranks = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--ranks") && i + 1 < argc)
            parse_ranks(argv[++i], ranks, &nr);
        else if (!path)
            path = argv[i];
        else
            path2 = argv[i];
    }
    if (!path) {
        fprintf(stderr, "usage: mpi_projection RESULTS.json [RESULTS_N2.json] [--variants 50] [--step 1] [--ranks 8,64,512]\n");
        return 2;
    }
    rbs_error err = RBS_ERROR_INIT;
    rbs_results *r = NULL;
    if (rbs_results_read(&r, path, &err) != RBS_OK) {
        fprintf(stderr, "mpi_projection: %s\n", err.msg);
        return 1;
    }
    profile p;
    if (!make_profile(r, &p) || !p.present[0] || !p.present[1]) {
        fprintf(stderr, "mpi_projection: %s: need both methods\n", path);
        return 1;
    }
    if (strcmp(r->mode, "independent"))
        fprintf(stderr, "mpi_projection: warning: %s is a %s sweep; the costs are meant to come from independent mode\n",
                path, r->mode);
    /* variant load time, as each worker pays it per job */
    double load = 0.0;
    {
        rbs_variant v;
        const double t0 = wallclock();
        if (rbs_variant_load(&v, r->variant_path, &err) == RBS_OK) {
            load = wallclock() - t0;
            rbs_variant_release(&v);
        }
    }
    /* rank 0's cost to serve one result: pack + unpack of one item's slots, measured here on the real slots,
     * plus 10 us for the MPI transfer and the next assignment (shared memory or a fast network) */
    double service = 10e-6;
    {
        rbs_results *dst = NULL;
        rbs_sweep_opts so;
        rbs_sweep_settings ss = {r->start, r->stop, r->step, r->revolutions, r->transient, r->tolerance,
                                 rbs_mode_parse(r->mode)};
        rbs_sweep_opts_default(&so, &ss);
        const size_t nit = rbs_sweep_items(&so, NULL, 0);
        rbs_sweep_item *its = malloc((nit ? nit : 1) * sizeof *its);
        rbs_sweep_items(&so, its, nit);
        if (its && rbs_results_new(&dst, &err) == RBS_OK && rbs_sweep_prepare(NULL, &so, dst, &err) == RBS_OK) {
            rbs_mpi_batch_info info, back;
            memset(&info, 0, sizeof info);
            rbs_buf b = {0};
            size_t nb, done = 0;
            const double t0 = wallclock();
            for (int rep = 0; rep < 3; rep++)
                for (uint32_t k = 0; k < nit; k++) {
                    b.len = 0;
                    if (rbs_mpi_pack_batch(&b, &info, r, its, nit, &k, 1) == RBS_OK &&
                        rbs_mpi_unpack_batch(b.data, b.len, &back, dst, its, nit, NULL, &nb, &err) == RBS_OK)
                        done++;
                }
            if (done)
                service += (wallclock() - t0) / (double)done;
            rbs_buf_release(&b);
        }
        rbs_results_free(dst);
        free(its);
    }
    const double finish = r->finish_seconds; /* measured with r->threads threads (1 in bench-mpi) */
    size_t nh = 0;
    for (int m = 0; m < 2; m++)
        nh += r->methods[m].n_hist;
    if (!nh)
        nh = 1;
    double tot_meas = 0, maxc = 0;
    for (int m = 0; m < 2; m++)
        for (size_t i = 0; i < p.n; i++) {
            tot_meas += p.cost[m][i];
            maxc = fmax(maxc, p.cost[m][i]);
        }
    printf("per-item costs from %s: %zu speeds x 2 methods, %u revolutions, %s mode, threads %u\n", path, p.n,
           r->revolutions, r->mode, r->threads);
    printf("  item cost: mean %.4f s, max %.4f s (max/mean %.1f); finish (rank 0) %.3f s for %zu history re-runs; variant load %.4f s;\n"
           "  rank 0 serves a result in %.1f us (pack + unpack measured + 10 us transfer)\n",
           tot_meas / (2.0 * (double)p.n), maxc, maxc / (tot_meas / (2.0 * (double)p.n)), finish, nh, load, 1e6 * service);

    /* check against the measured job */
    {
        task *t = malloc(2 * p.n * sizeof *t);
        size_t k = 0;
        for (int m = 0; m < 2; m++) /* item order of rbs_sweep_items: traditional speeds, then vp */
            for (size_t i = 0; i < p.n; i++)
                t[k++] = (task){p.cost[m][i], 0, 0};
        const double s1 = deal(1, t, k, 0, load, service) + finish,
                     s2 = deal(2, t, k, 0, load, service) + finish * (double)((nh + 1) / 2) / (double)nh;
        printf("  measured job simulated: 1 rank %.2f s, 2 ranks %.2f s (speed-up %.2f)", s1, s2, s1 / s2);
        rbs_results *r2 = NULL;
        if (path2 && rbs_results_read(&r2, path2, &err) == RBS_OK) {
            printf("; measured on %u ranks: %.2f s (busy", r2->ranks, r2->wall_seconds);
            for (size_t q = 0; q < r2->n_rank_busy; q++)
                printf(" %.2f", r2->rank_busy[q]);
            printf(" s)");
            rbs_results_free(r2);
        }
        printf("\n");
        free(t);
    }

    /* the nightly batch */
    const size_t ns = (size_t)floor((stop - start) / step + 1e-9) + 1;
    const size_t ni = (size_t)V * 2 * ns;
    task *items = malloc(ni * sizeof *items);
    if (!items)
        return 1;
    double total = 0, longest = finish;
    unsigned long long lcg = 12345;
    double *stretch = malloc((size_t)V * sizeof(double));
    for (int v = 0; v < V; v++) {
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        stretch[v] = V == 1 ? 1.0 : 0.85 + 0.30 * (double)(lcg >> 11) / 9007199254740992.0;
        for (int m = 0; m < 2; m++)
            for (size_t i = 0; i < ns; i++) {
                const double c = cost_at(&p, m, (start + (double)i * step) / stretch[v]);
                items[((size_t)v * 2 + (size_t)m) * ns + i] = (task){c, v, 0};
                total += c;
                longest = fmax(longest, c);
            }
    }
    /* rank 0 runs the finish with the threads of all ranks on its node (their cores are idle then): the
     * nh history re-runs spread over k threads */
#define FINISH_ON(N, K) (finish * (double)((nh + (size_t)(K) - 1) / (size_t)(K)) / (double)nh)
    printf("nightly batch: %d variants x 2 methods x %zu speeds (%g:%g:%g rad/s), independent mode = %zu items, "
           "%.0f s of work (%.1f h on one rank) + %d x %.2f s finish; %d ranks per node\n",
           V, ns, start, step, stop, ni, total, (total + V * finish) / 3600.0, V, finish, node_ranks);
    printf("%8s %14s %14s %14s %12s %12s\n", "ranks", "per-variant[s]", "pooled[s]", "bound[s]", "eff.per-var", "eff.pooled");
    int all[20];
    int na = 0;
    all[na++] = 1;
    all[na++] = 2;
    for (int i = 0; i < nr; i++)
        all[na++] = ranks[i];
    for (int a = 0; a < na; a++) {
        const int N = all[a];
        double t = 0;
        const int k = N < node_ranks ? N : node_ranks;
        for (int v = 0; v < V; v++) {
            t = deal(N, items + (size_t)v * 2 * ns, 2 * ns, t, N > 1 ? load : 0.0, service);
            t += FINISH_ON(N, k);
        }
        const double pooled = deal_pooled(N, items, ni, V, finish, service);
        const double bound = fmax((total + V * finish) / N, longest);
        const double one = total + V * finish;
        printf("%8d %14.1f %14.1f %14.1f %11.0f%% %11.0f%%\n", N, t, pooled, bound, 100.0 * one / (N * t),
               100.0 * one / (N * pooled));
    }
    free(stretch);
    free(items);
    for (int m = 0; m < 2; m++)
        free(p.cost[m]);
    free(p.speed);
    rbs_results_free(r);
    return 0;
}
