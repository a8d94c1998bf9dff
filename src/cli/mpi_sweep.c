/* mpi_sweep.c — sweeps over MPI ranks (OpenMPI), identical to one process (doc/method.md §9).
 * Compiled to nothing unless RBS_HAVE_MPI (`make MPI=1`).
 *
 * Roles. Started by an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE; PMIx/PMI launchers PMIX_RANK or
 * PMI_RANK), the program calls MPI_Init_thread(FUNNELED) before main() (a constructor below). Rank 0
 * returns to main() and runs the command line exactly as a single process: it parses, loads, validates,
 * prints, and is the only rank that writes files. Every other rank never enters main(): it serves sweep
 * jobs until rank 0 exits (an atexit handler sends the shutdown), so an input error found by rank 0 is
 * printed once, and workers print nothing. Not started by a launcher, the MPI build is the plain program
 * (no MPI_Init: it costs half a second and nothing is gained).
 *
 * A job (rbs_mpi_sweep_run, called by src/cli/job.c where the single-process build calls
 * rbs_sweep_run): rank 0 sends the sweep settings and the variant's absolute path and SHA-256s; each
 * worker loads the same variant itself (a shared file system, or the same files at the same path on
 * every host; other bytes are refused), prepares its own results object and reports ready with its
 * thread count. The work items are rbs_sweep_items() in its fixed order (one (method, speed) in
 * independent mode, one whole speed chain per method in continuation/coastdown mode: a chain is never
 * cut; with coast-down on, a continuation item is the run-up and its coast-down, which starts from the
 * run-up's final state, so the dependency never crosses ranks).
 *
 * Dealing: dynamic, rank 0 is the dispenser. Speeds near an instability cost several times more than
 * settled ones (no early end of the transient), and no estimate is needed if the work is handed out as
 * ranks become free. A rank is given a batch of as many items as it has OpenMP threads (so
 * rbs_sweep_run_items keeps its threads busy), but never more than its fair share of what is left
 * (so the two chains of a continuation sweep go to two ranks). Each worker is kept two batches ahead
 * (prefetch) so it never waits for rank 0 between batches. Up to ROOT_COMPUTES_MAX_RANKS ranks, rank 0
 * computes batches too and serves requests between them and after each of its own speeds (from the
 * sweep's progress hook, on the main thread only: MPI_THREAD_FUNNELED): with 2 ranks on a 2-core machine
 * a pure dispenser would leave half of it idle. With more ranks it only deals (waiting for requests,
 * so every request is served at once): one worker fewer matters less than a prompt dispenser. Workers send each batch's slots (rbs_speed_result and rbs_modes,
 * fixed fields and arrays, src/cli/mpi_pack.c) with MPI_Isend and go on with the next batch.
 *
 * Identical results: each item writes only its own slots and is computed the same way on any rank or
 * thread (the engine's guarantee for threads); slots travel bit for bit; the only reduction is an
 * integer sum (RHS evaluations) and timings. rbs_sweep_finish (events, characteristic speeds re-run with
 * time histories) then runs on rank 0 on the complete results, as in one process.
 *
 * Failure: a worker that cannot load the variant or fails an item sends its error to rank 0 instead of
 * results. Rank 0 stops dealing, tells every worker to abort its current batch (checked after each
 * speed), waits for every outstanding batch, ends the job on every rank, and rbs_mpi_sweep_run returns
 * the error (the lowest failed item's, as one process would report), prefixed with the rank and host:
 * job.c then writes nothing and the command prints one message and exits non-zero. Workers go back to
 * waiting and exit 0 at shutdown. MPI errors themselves stay fatal (MPI_ERRORS_ARE_FATAL: the launcher
 * ends the job) as a last resort. RBS_MPI_FAULT=load:R or item:R injects a failure on rank R (tests). */
#ifdef RBS_HAVE_MPI
#define _GNU_SOURCE /* cpu_set_t, sched_getaffinity */

#include "rbs/mpi_sweep.h"

#include <limits.h>
#include <math.h>
#include <mpi.h>
#include <omp.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rbs/cli.h"
#include "rbs/hash.h"
#include "rbs/variant.h"

enum { TAG_JOB = 11, TAG_READY = 12, TAG_WORK = 13, TAG_RESULT = 14, TAG_ABORT = 15, TAG_SHUTDOWN = 16 };
enum { PREFETCH = 2 };
/* Rank 0 computes items itself only up to this many ranks: on a small machine a pure dispenser would leave
 * a core idle; beyond it, serving promptly matters more than one more worker (see tests/mpi_projection.c). */
enum { ROOT_COMPUTES_MAX_RANKS = 8 };

static int g_size = 1, g_rank = 0, g_inited = 0;
static int g_node_size = 1;       /* ranks on rank 0's node (the ranks idle while rank 0 runs the finish) */
static cpu_set_t g_node_cpus;     /* the cores those ranks may run on (union of their affinity masks) */
static int g_node_cpus_ok = 0;
static pthread_t g_main;
static char g_host[MPI_MAX_PROCESSOR_NAME + 1] = "?";

int rbs_mpi_size(void) { return g_size; }
int rbs_mpi_rank(void) { return g_rank; }

static double wall(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int on_main_thread(void) { return pthread_equal(pthread_self(), g_main); }

/* Waiting without spinning. OpenMPI's blocking calls poll on a core; an idle rank (a worker with no
 * item left, rank 0 waiting for results, every worker while rank 0 runs the finish or renders a report)
 * would take a core from the ranks that compute when they share a node. So waits poll with a sleep in
 * between, 20 us growing to 2 ms: small beside an item (tens of ms), and prefetch hides it anyway. */
static void nap(long *ns)
{
    struct timespec t = {0, *ns};
    nanosleep(&t, NULL);
    if (*ns < 2000000)
        *ns *= 2;
}

static void probe_wait(int src, int tag, MPI_Status *st)
{
    long ns = 20000;
    for (;;) {
        int flag = 0;
        MPI_Iprobe(src, tag, MPI_COMM_WORLD, &flag, st);
        if (flag)
            return;
        nap(&ns);
    }
}

static void request_wait(MPI_Request *req)
{
    long ns = 20000;
    for (;;) {
        int flag = 0;
        MPI_Test(req, &flag, MPI_STATUS_IGNORE);
        if (flag)
            return;
        nap(&ns);
    }
}

static unsigned threads_of(const rbs_sweep_opts *o)
{
    return o->threads ? o->threads : (unsigned)omp_get_max_threads();
}

/* RBS_MPI_FAULT=load:R | item:R — inject a failure on rank R; R = '*': on every worker rank (rank > 0), for
 * a test that must not depend on which worker the dynamic dealing hands an item to (tests of the failure
 * path). */
static int fault_here(const char *kind)
{
    const char *f = getenv("RBS_MPI_FAULT");
    const size_t n = strlen(kind);
    if (!f || strncmp(f, kind, n) || f[n] != ':')
        return 0;
    return f[n + 1] == '*' ? g_rank > 0 : atoi(f + n + 1) == g_rank;
}

static int send_bytes(const rbs_buf *b, int dest, int tag)
{
    if (b->len > (size_t)INT_MAX)
        return RBS_ENOMEM;
    MPI_Send(b->data, (int)b->len, MPI_BYTE, dest, tag, MPI_COMM_WORLD);
    return RBS_OK;
}

/* Receive the probed message into *buf (grown as needed); returns its length. */
static size_t recv_bytes(MPI_Status *st, unsigned char **buf, size_t *cap)
{
    int n = 0;
    MPI_Get_count(st, MPI_BYTE, &n);
    if ((size_t)n > *cap) {
        unsigned char *b = realloc(*buf, (size_t)n);
        if (!b) {
            fprintf(stderr, "rbsreport: rank %d: out of memory receiving %d bytes\n", g_rank, n);
            MPI_Abort(MPI_COMM_WORLD, 1); /* last resort: the message cannot be consumed otherwise */
        }
        *buf = b;
        *cap = (size_t)n;
    }
    MPI_Recv(*buf, n, MPI_BYTE, st->MPI_SOURCE, st->MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return (size_t)n;
}

/* ================================================================================================ */
/* worker ranks                                                                                     */

typedef struct wctx {
    volatile int cancel;
} wctx;

/* Progress hook of a worker's sweep: after each speed, the main thread checks for an abort. */
static void worker_hook(void *ud, int method, double speed, size_t done, size_t total)
{
    (void)method, (void)speed, (void)done, (void)total;
    wctx *c = ud;
    if (!on_main_thread() || c->cancel)
        return;
    int flag = 0;
    MPI_Iprobe(0, TAG_ABORT, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    if (flag)
        c->cancel = 1; /* the message itself is received when the job ends */
}

typedef struct wbatch {
    uint32_t n;
    uint32_t *idx;
} wbatch;

/* Prefix a worker's message with its rank and host, so rank 0 prints where it happened. */
static void worker_msg(char *dst, size_t n, const char *msg)
{
    snprintf(dst, n, "rank %d (%s): %s", g_rank, g_host, msg);
}

/* One job on a worker: the variant it sweeps, the results it fills, the sweep's items. */
typedef struct wjob {
    rbs_mpi_job j;
    rbs_variant v;
    int have_v;
    rbs_results *r;
    rbs_sweep_item *items;
    size_t n_items;
    wctx c;
} wjob;

/* The batches dealt to a worker and not yet run (a ring), and the receive buffer. */
enum { QCAP = PREFETCH + 2 };
typedef struct wqueue {
    wbatch q[QCAP];
    size_t qh, qn;
    int ended;
    unsigned char *in;
    size_t in_cap;
} wqueue;

/* The job message unpacked, the variant loaded and checked against rank 0's (files and fitted surfaces), the
 * sweep prepared and its items listed. Returns a library status (the worker still answers READY). */
static int job_setup(wjob *w, const unsigned char *msg, size_t len, rbs_error *err)
{
    int st = rbs_mpi_unpack_job(msg, len, &w->j, err);
    if (st == RBS_OK && fault_here("load"))
        st = rbs_error_set(err, RBS_EINVAL, "%s: injected fault (RBS_MPI_FAULT=load)", w->j.ini);
    if (st == RBS_OK && (st = rbs_variant_load(&w->v, w->j.ini, err)) == RBS_OK)
        w->have_v = 1;
    if (st == RBS_OK) {
        char h[65];
        if ((st = rbs_hash_file(w->v.path, h, err)) == RBS_OK && strcmp(h, w->j.ini_sha256))
            st = rbs_error_set(err, RBS_EINVAL, "%s differs from rank 0's file (SHA-256 %.12s..., rank 0 %.12s...)",
                               w->v.path, h, w->j.ini_sha256);
        if (st == RBS_OK && (st = rbs_hash_file(w->v.samples_path, h, err)) == RBS_OK &&
            strcmp(h, w->j.samples_sha256))
            st = rbs_error_set(err, RBS_EINVAL, "%s differs from rank 0's file (SHA-256 %.12s..., rank 0 %.12s...)",
                               w->v.samples_path, h, w->j.samples_sha256);
        if (st == RBS_OK && (st = rbs_mpi_model_fingerprint(&w->v.model, &w->j.opts, h, err)) == RBS_OK &&
            strcmp(h, w->j.model_fingerprint))
            st = rbs_error_set(err, RBS_ENUMERIC,
                               "the VP surfaces fitted here differ from rank 0's in the last bits (another CPU "
                               "kernel of BLAS/LAPACK?): results would not be identical; run every rank on the "
                               "same CPU type or pin the kernel (e.g. OPENBLAS_CORETYPE) on every host");
    }
    if (st == RBS_OK)
        st = rbs_results_new(&w->r, err);
    if (st == RBS_OK)
        st = rbs_sweep_prepare(&w->v.model, &w->j.opts, w->r, err);
    if (st == RBS_OK) {
        w->n_items = rbs_sweep_items(&w->j.opts, NULL, 0);
        w->items = malloc((w->n_items ? w->n_items : 1) * sizeof *w->items);
        if (!w->items)
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory");
        else
            rbs_sweep_items(&w->j.opts, w->items, w->n_items);
    }
    return st;
}

/* ready (or not): status, threads, message */
static void send_ready(const wjob *w, int st, const rbs_error *err)
{
    rbs_mpi_batch_info ready;
    memset(&ready, 0, sizeof ready);
    ready.status = st;
    ready.fail_item = -1;
    ready.threads = threads_of(&w->j.opts);
    if (st != RBS_OK)
        worker_msg(ready.msg, sizeof ready.msg, err->msg);
    rbs_buf b = {0};
    rbs_mpi_pack_batch(&b, &ready, NULL, NULL, 0, NULL, 0);
    if (b.failed || send_bytes(&b, 0, TAG_READY) != RBS_OK) {
        fprintf(stderr, "rbsreport: rank %d: out of memory\n", g_rank);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    rbs_buf_release(&b);
}

/* Take every WORK message already here into the queue; block only when the queue is empty. The end of
 * the job (an empty batch) sets wq->ended. */
static void take_work(wjob *w, wqueue *wq)
{
    while (!wq->ended) {
        MPI_Status ms;
        int flag = 1;
        if (wq->qn)
            MPI_Iprobe(0, TAG_WORK, MPI_COMM_WORLD, &flag, &ms);
        else
            probe_wait(0, TAG_WORK, &ms);
        if (!flag)
            return;
        const size_t n = recv_bytes(&ms, &wq->in, &wq->in_cap);
        const unsigned char *in = wq->in;
        uint32_t k = 0;
        if (n >= 8)
            memcpy(&k, in, 4);
        if (n < 8 || n != 8 + 4 * (size_t)k || (k && (k > w->n_items || wq->qn >= QCAP))) {
            fprintf(stderr, "rbsreport: rank %d: malformed work message\n", g_rank);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        if (k == 0) { /* end of job; in[4..8) says whether an abort was sent to us before it */
            uint32_t ab;
            memcpy(&ab, in + 4, 4);
            if (ab) {
                MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_ABORT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                w->c.cancel = 1;
            }
            wq->ended = 1;
            return;
        }
        wbatch *wb = &wq->q[(wq->qh + wq->qn) % QCAP];
        wb->n = k;
        wb->idx = malloc(k * sizeof *wb->idx);
        if (!wb->idx) {
            fprintf(stderr, "rbsreport: rank %d: out of memory\n", g_rank);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        memcpy(wb->idx, in + 8, 4 * (size_t)k);
        for (uint32_t i = 0; i < k; i++)
            if (wb->idx[i] >= w->n_items) {
                fprintf(stderr, "rbsreport: rank %d: work item %u out of range\n", g_rank, (unsigned)wb->idx[i]);
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
        wq->qn++;
    }
}

/* Sweep the items of one batch (or refuse it: the job failed here or was aborted; an injected fault),
 * the cost it took into info. Returns a library status, message in e. */
static int run_batch(wjob *w, const wbatch *wb, int failed_here, int first_batch, rbs_mpi_batch_info *info,
                     rbs_error *e)
{
    rbs_results *r = w->r;
    if (failed_here || w->c.cancel)
        return rbs_error_set(e, RBS_EINTR, "aborted");
    if (first_batch && fault_here("item")) {
        const rbs_sweep_item *it = &w->items[wb->idx[0]];
        return rbs_error_set(e, RBS_ENUMERIC, "%s speed %g rad/s: injected fault (RBS_MPI_FAULT=item)",
                             rbs_method_name(it->method), r->methods[it->method].speeds[it->first].speed);
    }
    int s;
    rbs_sweep_item *bi = malloc(wb->n * sizeof *bi);
    double w0[RBS_NMETHODS], c0[RBS_NMETHODS];
    unsigned long h0[RBS_NMETHODS];
    for (int m = 0; m < RBS_NMETHODS; m++) {
        w0[m] = r->methods[m].wall_seconds;
        c0[m] = r->methods[m].cpu_seconds;
        h0[m] = r->methods[m].rhs_evals;
    }
    const double t0 = wall();
    if (!bi)
        s = rbs_error_set(e, RBS_ENOMEM, "out of memory");
    else {
        for (uint32_t k = 0; k < wb->n; k++)
            bi[k] = w->items[wb->idx[k]];
        s = rbs_sweep_run_items(&w->v.model, &w->j.opts, bi, wb->n, r, e);
    }
    free(bi);
    info->busy_wall = wall() - t0;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        info->m_wall[m] = r->methods[m].wall_seconds - w0[m];
        info->m_cpu[m] = r->methods[m].cpu_seconds - c0[m];
        info->m_rhs[m] = r->methods[m].rhs_evals - h0[m];
        info->busy_cpu += info->m_cpu[m];
    }
    return s;
}

/* Pack the batch's results into out (when they do not fit: the failure alone) and start sending them to
 * rank 0 once the previous result has gone; the batch's item results released. */
static void send_result(wjob *w, rbs_mpi_batch_info *info, wbatch *wb, rbs_buf *out, MPI_Request *req,
                        int *failed_here)
{
    rbs_results *r = w->r;
    request_wait(req); /* the previous result has gone: its buffer may be reused */
    out->len = 0;
    out->failed = 0;
    if (rbs_mpi_pack_batch(out, info, r, w->items, w->n_items, wb->idx, wb->n) != RBS_OK ||
        out->len > (size_t)INT_MAX) {
        out->len = 0;
        out->failed = 0;
        info->status = RBS_ENOMEM;
        worker_msg(info->msg, sizeof info->msg, "out of memory packing results");
        rbs_mpi_pack_batch(out, info, r, w->items, w->n_items, wb->idx, 0);
        *failed_here = 1;
        if (out->failed) {
            fprintf(stderr, "rbsreport: rank %d: out of memory\n", g_rank);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
    if (r)
        for (uint32_t k = 0; k < wb->n; k++)
            rbs_mpi_release_item(r, &w->items[wb->idx[k]]);
    free(wb->idx);
    MPI_Isend(out->data, (int)out->len, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD, req);
}

static void worker_job(const unsigned char *msg, size_t len)
{
    rbs_error err;
    rbs_error_clear(&err);
    wjob w = {.have_v = 0, .r = NULL, .items = NULL, .n_items = 0};
    const int st = job_setup(&w, msg, len, &err);
    w.j.opts.progress = worker_hook;
    w.j.opts.progress_ud = &w.c;
    w.j.opts.cancel = &w.c.cancel;
    send_ready(&w, st, &err);
    /* work loop: queue of dealt batches; results go with MPI_Isend while the next batch runs */
    wqueue wq = {.qh = 0, .qn = 0, .ended = 0, .in = NULL, .in_cap = 0};
    rbs_buf out = {0};
    MPI_Request req = MPI_REQUEST_NULL;
    int failed_here = st != RBS_OK, first_batch = 1;
    while (!wq.ended || wq.qn) {
        take_work(&w, &wq);
        if (!wq.qn)
            continue;
        wbatch wb = wq.q[wq.qh];
        wq.qh = (wq.qh + 1) % QCAP;
        wq.qn--;
        rbs_mpi_batch_info info;
        memset(&info, 0, sizeof info);
        info.fail_item = -1;
        rbs_error e;
        rbs_error_clear(&e);
        const int s = run_batch(&w, &wb, failed_here, first_batch, &info, &e);
        first_batch = 0;
        info.status = s;
        if (s != RBS_OK) {
            info.fail_item = (long)wb.idx[0];
            worker_msg(info.msg, sizeof info.msg, e.msg);
            failed_here = 1;
        }
        send_result(&w, &info, &wb, &out, &req, &failed_here);
    }
    request_wait(&req);
    rbs_buf_release(&out);
    free(wq.in);
    free(w.items);
    rbs_results_free(w.r);
    if (w.have_v)
        rbs_variant_release(&w.v);
}

static void worker_main(void)
{
    unsigned char *buf = NULL;
    size_t cap = 0;
    for (;;) {
        MPI_Status st;
        probe_wait(0, MPI_ANY_TAG, &st);
        const size_t n = recv_bytes(&st, &buf, &cap);
        if (st.MPI_TAG == TAG_SHUTDOWN)
            break;
        if (st.MPI_TAG == TAG_JOB)
            worker_job(buf, n);
        else {
            fprintf(stderr, "rbsreport: rank %d: unexpected message (tag %d) between jobs\n", g_rank, st.MPI_TAG);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
    free(buf);
    MPI_Finalize();
    exit(0);
}

/* ================================================================================================ */
/* start and end                                                                                    */

static void root_exit(void)
{
    for (int w = 1; w < g_size; w++)
        MPI_Send(NULL, 0, MPI_BYTE, w, TAG_SHUTDOWN, MPI_COMM_WORLD);
    MPI_Finalize();
}

static int launched_by_mpi(void)
{
    static const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++)
        if (getenv(vars[i]))
            return 1;
    return 0;
}

/* One BLAS thread on every rank, set before MPI starts (rbs_cli_pin_blas_threads, src/cli/common.c):
 * each rank, and the same binary run without mpirun, then fits bit-identical VP surfaces whatever the
 * binding mpirun chose. */
__attribute__((constructor)) static void rbs_mpi_boot(void)
{
    rbs_cli_pin_blas_threads();
    if (!launched_by_mpi())
        return;
    int provided = 0;
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "rbsreport: MPI_Init_thread failed\n");
        exit(1);
    }
    g_inited = 1;
    g_main = pthread_self();
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    int hl = 0;
    MPI_Get_processor_name(g_host, &hl);
    { /* ranks sharing a node with rank 0, and the union of their cores (for rank 0's finish) */
        MPI_Comm node;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
        int nr = 0, zero_here = g_rank == 0, any_zero = 0;
        MPI_Comm_size(node, &nr);
        MPI_Allreduce(&zero_here, &any_zero, 1, MPI_INT, MPI_MAX, node);
        CPU_ZERO(&g_node_cpus);
        int ok = sched_getaffinity(0, sizeof g_node_cpus, &g_node_cpus) == 0, all_ok = 0;
        MPI_Allreduce(MPI_IN_PLACE, &g_node_cpus, (int)(sizeof g_node_cpus / sizeof(unsigned long)), MPI_UNSIGNED_LONG,
                      MPI_BOR, node);
        MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, node);
        if (any_zero) {
            g_node_size = nr;
            g_node_cpus_ok = all_ok;
        }
        MPI_Comm_free(&node);
    }
    if (provided < MPI_THREAD_FUNNELED && g_rank == 0)
        fprintf(stderr, "rbsreport: warning: MPI gives thread level %d < FUNNELED\n", provided);
    if (g_rank == 0) {
        atexit(root_exit);
        return;
    }
    worker_main(); /* never returns */
}

/* ================================================================================================ */
/* rank 0                                                                                           */

typedef struct wstate {
    int ready, stopped, aborted;
    unsigned threads;
    int outstanding;
} wstate;

typedef struct rctx {
    const rbs_sweep_opts *o;   /* the caller's options (progress, cancel) */
    rbs_results *r;
    const rbs_sweep_item *items;
    size_t n_items, next;      /* items [next, n_items) are still to deal */
    size_t total_speeds, done; /* for the progress bar */
    wstate *w;
    double *busy, *cpu;        /* per rank */
    double serve_seconds;      /* rank 0's time in serve() during its own batches */
    double m_wall[RBS_NMETHODS], m_cpu[RBS_NMETHODS];
    unsigned long m_rhs[RBS_NMETHODS];
    int failed;
    long fail_item;            /* -1: a failure before any item (loading) */
    rbs_error first;
    volatile int cancel;       /* stops rank 0's own batch */
    unsigned char *in;
    size_t in_cap;
    uint32_t *scratch, *got;
} rctx;

/* Record a failure. The kept message is the one of the lowest failed item (setup failures first), as
 * one process keeps the lowest item's; an EINTR (our own stop, or an interrupt) never replaces another. */
static void fail(rctx *c, int status, long item, const char *msg)
{
    int replace = !c->failed;
    if (c->failed && status != RBS_EINTR)
        replace = c->first.status == RBS_EINTR || item < c->fail_item;
    if (replace) {
        rbs_error_clear(&c->first); /* the lowest item's message replaces the one kept (first error wins otherwise) */
        rbs_error_set(&c->first, status, "%s", msg);
        c->fail_item = item;
    }
    c->failed = 1;
    c->cancel = 1;
    for (int w = 1; w < g_size; w++) /* abort the current batch of every worker still in the job */
        if (!c->w[w].aborted && !c->w[w].stopped) {
            MPI_Send(NULL, 0, MPI_BYTE, w, TAG_ABORT, MPI_COMM_WORLD);
            c->w[w].aborted = 1;
        }
}

/* Next batch for a rank with t threads: up to t items, at most its fair share of what is left. */
static size_t take(rctx *c, unsigned t, uint32_t *idx)
{
    if (c->failed || c->next >= c->n_items)
        return 0;
    const size_t left = c->n_items - c->next;
    const size_t share = (left + (size_t)g_size - 1) / (size_t)g_size;
    size_t n = t < share ? t : share;
    if (n < 1)
        n = 1;
    for (size_t k = 0; k < n; k++)
        idx[k] = (uint32_t)(c->next + k);
    c->next += n;
    return n;
}

/* Keep worker w PREFETCH batches ahead; when nothing is left, end its job. */
static void send_work(rctx *c, int w)
{
    wstate *s = &c->w[w];
    while (s->ready && !s->stopped && s->outstanding < PREFETCH) {
        const size_t n = take(c, s->threads, c->scratch + 2);
        if (n == 0) {
            uint32_t m[2] = {0, (uint32_t)s->aborted};
            MPI_Send(m, 8, MPI_BYTE, w, TAG_WORK, MPI_COMM_WORLD);
            s->stopped = 1;
            break;
        }
        c->scratch[0] = (uint32_t)n;
        c->scratch[1] = 0;
        MPI_Send(c->scratch, (int)(8 + 4 * n), MPI_BYTE, w, TAG_WORK, MPI_COMM_WORLD);
        s->outstanding++;
    }
}

/* Handle every message that has arrived (block: wait for at least one). Main thread only. */
static void serve(rctx *c, int block)
{
    for (;;) {
        MPI_Status st;
        int flag = 1;
        if (block)
            probe_wait(MPI_ANY_SOURCE, MPI_ANY_TAG, &st);
        else
            MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag)
            return;
        block = 0;
        const int w = st.MPI_SOURCE;
        const size_t n = recv_bytes(&st, &c->in, &c->in_cap);
        if (w <= 0 || w >= g_size || (st.MPI_TAG != TAG_READY && st.MPI_TAG != TAG_RESULT)) {
            fprintf(stderr, "rbsreport: unexpected message from rank %d (tag %d)\n", w, st.MPI_TAG);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        rbs_mpi_batch_info info;
        rbs_error e;
        rbs_error_clear(&e);
        size_t nb = 0;
        const int s = rbs_mpi_unpack_batch(c->in, n, &info, c->r, c->items, c->n_items, c->got, &nb, &e);
        char m2[RBS_ERRMSG_LEN + 32];
        if (s != RBS_OK)
            snprintf(m2, sizeof m2, "rank %d: %s", w, e.msg);
        if (st.MPI_TAG == TAG_READY) {
            c->w[w].ready = 1;
            c->w[w].threads = info.threads >= 1 && info.threads <= 4096 ? info.threads : 1u;
            if (s != RBS_OK)
                fail(c, s, -1, m2);
            else if (info.status != RBS_OK)
                fail(c, info.status, -1, info.msg);
        } else {
            c->w[w].outstanding--;
            if (s != RBS_OK)
                fail(c, s, -1, m2);
            else if (info.status != RBS_OK)
                fail(c, info.status, info.fail_item, info.msg);
            c->busy[w] += info.busy_wall;
            c->cpu[w] += info.busy_cpu;
            for (int m = 0; m < RBS_NMETHODS; m++) {
                c->m_wall[m] += info.m_wall[m];
                c->m_cpu[m] += info.m_cpu[m];
                c->m_rhs[m] += info.m_rhs[m];
            }
            for (size_t k = 0; s == RBS_OK && k < nb; k++) {
                const rbs_sweep_item *it = &c->items[c->got[k]];
                size_t d;
#pragma omp atomic capture
                d = c->done += it->count * (it->coastdown ? 2 : 1);
                if (c->o->progress)
                    c->o->progress(c->o->progress_ud, it->method,
                                   c->r->methods[it->method].speeds[it->first + it->count - 1].speed, d,
                                   c->total_speeds);
            }
        }
        send_work(c, w);
    }
}

/* Progress hook of rank 0's own batches: count, serve the workers (main thread only), pass on. */
static void root_hook(void *ud, int method, double speed, size_t done, size_t total)
{
    (void)done, (void)total;
    rctx *c = ud;
    size_t d;
#pragma omp atomic capture
    d = ++c->done;
    if (c->o->cancel && *c->o->cancel) {
        /* several sweep threads may pass here at once; the main thread's fail() writes it too */
#pragma omp atomic write
        c->cancel = 1;
    }
    if (on_main_thread()) {
        const double t0 = wall();
        serve(c, 0);
        c->serve_seconds += wall() - t0;
    }
    if (c->o->progress)
        c->o->progress(c->o->progress_ud, method, speed, d, c->total_speeds);
}

static int run_single(const rbs_sweep_opts *o, const rbs_model *m, const double *char_speeds, size_t n_char,
                      rbs_results *r, rbs_error *err)
{
    /* the same calls as rbs_sweep_run, timed for the per-rank busy figure */
    const double t0 = wall();
    int st = rbs_sweep_prepare(m, o, r, err);
    rbs_sweep_item *items = NULL;
    size_t n = 0;
    if (st == RBS_OK) {
        n = rbs_sweep_items(o, NULL, 0);
        items = malloc((n ? n : 1) * sizeof *items);
        if (!items)
            st = rbs_error_set(err, RBS_ENOMEM, "out of memory");
        else
            rbs_sweep_items(o, items, n);
    }
    double c0 = 0;
    for (int k = 0; k < RBS_NMETHODS; k++)
        c0 += r->methods[k].cpu_seconds;
    const double t1 = wall();
    if (st == RBS_OK)
        st = rbs_sweep_run_items(m, o, items, n, r, err);
    const double t2 = wall();
    free(items);
    if (st == RBS_OK)
        st = rbs_sweep_finish(m, o, char_speeds, n_char, r, err);
    r->finish_seconds = wall() - t2;
    r->threads = threads_of(o);
    r->ranks = 1;
    free(r->rank_busy);
    free(r->rank_cpu);
    r->rank_busy = malloc(sizeof(double));
    r->rank_cpu = malloc(sizeof(double));
    r->n_rank_busy = r->rank_busy && r->rank_cpu ? 1 : 0;
    if (r->n_rank_busy) {
        r->rank_busy[0] = t2 - t1;
        double c1 = 0;
        for (int k = 0; k < RBS_NMETHODS; k++)
            c1 += r->methods[k].cpu_seconds;
        r->rank_cpu[0] = c1 - c0;
    }
    r->wall_seconds = wall() - t0;
    return st;
}

int rbs_mpi_sweep_run(const char *ini, const rbs_model *m, const rbs_sweep_opts *o, const double *char_speeds,
                      size_t n_char, rbs_results *r, rbs_error *err)
{
    if (!g_inited || g_size <= 1)
        return run_single(o, m, char_speeds, n_char, r, err);
    const double t0 = wall();
    int st = rbs_sweep_prepare(m, o, r, err);
    if (st != RBS_OK)
        return st; /* before any message: the workers were not involved */
    rctx c;
    memset(&c, 0, sizeof c);
    c.o = o;
    c.r = r;
    c.fail_item = -1;
    rbs_error_clear(&c.first);
    const unsigned t_root = threads_of(o);
    c.n_items = rbs_sweep_items(o, NULL, 0);
    rbs_sweep_item *items = malloc((c.n_items ? c.n_items : 1) * sizeof *items);
    rbs_sweep_item *bi = malloc((t_root + 1) * sizeof *bi);
    uint32_t *own = malloc((t_root + 1) * sizeof *own);
    c.w = calloc((size_t)g_size, sizeof *c.w);
    c.busy = calloc((size_t)g_size, sizeof *c.busy);
    c.cpu = calloc((size_t)g_size, sizeof *c.cpu);
    c.scratch = malloc((c.n_items + 2) * sizeof *c.scratch);
    c.got = malloc((c.n_items + 1) * sizeof *c.got);
    rbs_mpi_job j;
    memset(&j, 0, sizeof j);
    j.opts = *o;
    if (!realpath(ini, j.ini))
        snprintf(j.ini, sizeof j.ini, "%s", ini);
    snprintf(j.ini_sha256, sizeof j.ini_sha256, "%s", r->ini_sha256);
    snprintf(j.samples_sha256, sizeof j.samples_sha256, "%s", r->samples_sha256);
    rbs_buf jb = {0};
    st = rbs_mpi_model_fingerprint(m, o, j.model_fingerprint, err);
    if (st != RBS_OK) {
        free(items), free(bi), free(own), free(c.w), free(c.busy), free(c.cpu), free(c.scratch), free(c.got);
        return st;
    }
    if (!items || !bi || !own || !c.w || !c.busy || !c.cpu || !c.scratch || !c.got ||
        rbs_mpi_pack_job(&jb, &j) != RBS_OK || jb.len > (size_t)INT_MAX) {
        rbs_buf_release(&jb);
        free(items), free(bi), free(own), free(c.w), free(c.busy), free(c.cpu), free(c.scratch), free(c.got);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    rbs_sweep_items(o, items, c.n_items);
    c.items = items;
    for (size_t i = 0; i < c.n_items; i++)
        c.total_speeds += items[i].count * (items[i].coastdown ? 2 : 1); /* a coast-down counts its whole grid */
    for (int w = 1; w < g_size; w++) /* the job, to every worker */
        send_bytes(&jb, w, TAG_JOB);
    rbs_buf_release(&jb);

    /* rank 0's own batches, serving the workers between them and after each of its speeds */
    rbs_sweep_opts o0 = *o;
    o0.progress = root_hook;
    o0.progress_ud = &c;
    o0.cancel = &c.cancel;
    for (;;) {
        serve(&c, 0);
        if (o->cancel && *o->cancel)
            fail(&c, RBS_EINTR, -1, "interrupted");
        const size_t n = g_size <= ROOT_COMPUTES_MAX_RANKS ? take(&c, t_root, own) : 0;
        if (n == 0)
            break;
        for (size_t k = 0; k < n; k++)
            bi[k] = items[own[k]];
        double c0 = 0.0;
        for (int k = 0; k < RBS_NMETHODS; k++)
            c0 += r->methods[k].cpu_seconds;
        const double b0 = wall(), s0 = c.serve_seconds;
        rbs_error e;
        rbs_error_clear(&e);
        const int s = rbs_sweep_run_items(m, &o0, bi, n, r, &e);
        c.busy[0] += (wall() - b0) - (c.serve_seconds - s0);
        for (int k = 0; k < RBS_NMETHODS; k++)
            c.cpu[0] += r->methods[k].cpu_seconds;
        c.cpu[0] -= c0;
        if (s != RBS_OK)
            fail(&c, s, s == RBS_EINTR ? -1 : (long)own[0], s == RBS_EINTR ? "interrupted" : e.msg);
    }
    free(own);
    free(bi);
    /* nothing left to take (or a failure, or rank 0 only deals): end the job on every worker once its
     * batches are back */
    for (;;) {
        if (o->cancel && *o->cancel && !c.failed)
            fail(&c, RBS_EINTR, -1, "interrupted");
        int waiting = 0;
        for (int w = 1; w < g_size; w++) {
            send_work(&c, w);
            if (!c.w[w].ready || !c.w[w].stopped || c.w[w].outstanding > 0)
                waiting = 1;
        }
        if (!waiting)
            break;
        serve(&c, 1);
    }
    /* the workers' timing and RHS counts (an integer sum: the same whatever the deal) */
    for (int k = 0; k < RBS_NMETHODS; k++) {
        r->methods[k].wall_seconds += c.m_wall[k];
        r->methods[k].cpu_seconds += c.m_cpu[k];
        r->methods[k].rhs_evals += c.m_rhs[k];
    }
    free(items);
    free(c.w);
    free(c.scratch);
    free(c.got);
    free(c.in);
    free(r->rank_busy);
    free(r->rank_cpu);
    r->rank_busy = c.busy;
    r->rank_cpu = c.cpu;
    r->n_rank_busy = (size_t)g_size;
    r->ranks = (unsigned)g_size;
    r->threads = t_root;
    if (c.failed) {
        if (err)
            *err = c.first;
        st = c.first.status ? c.first.status : RBS_ELIB;
    } else {
        /* the finish (events, characteristic speeds re-run with histories) is serial work on rank 0 while
         * every worker waits (sleeping): run it with the threads of all ranks on rank 0's node, on their
         * cores (mpirun may have bound rank 0 to one). Results do not depend on the thread count. */
        rbs_sweep_opts of = *o;
        const unsigned tf = t_root * (unsigned)g_node_size;
        cpu_set_t mine;
        int widened = 0;
        if (g_node_cpus_ok && g_node_size > 1 && sched_getaffinity(0, sizeof mine, &mine) == 0 &&
            sched_setaffinity(0, sizeof g_node_cpus, &g_node_cpus) == 0)
            widened = 1;
        of.threads = !widened ? t_root : tf > 256 ? 256 : tf;
        const double f0 = wall();
        st = rbs_sweep_finish(m, &of, char_speeds, n_char, r, err);
        r->finish_seconds = wall() - f0;
        if (widened)
            sched_setaffinity(0, sizeof mine, &mine);
    }
    r->wall_seconds = wall() - t0;
    return st;
}

#else
typedef int rbs_mpi_sweep_empty; /* ISO C wants at least one declaration in a translation unit */
#endif
