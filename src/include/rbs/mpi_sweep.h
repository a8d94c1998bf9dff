/* rbs/mpi_sweep.h — sweeps spread over MPI ranks (OpenMPI), identical to one process (doc/method.md §9).
 *
 * Two parts:
 *  - the wire format (src/cli/mpi_pack.c, always compiled, no MPI needed, unit-tested): a sweep job
 *    (settings, the variant's path and SHA-256s) and the results of a batch of work items (the
 *    rbs_speed_result slots, their fixed fields by walking RBS_SPEED_FIELDS, and the rbs_modes slots of
 *    each item, every double copied bit for bit), packed into a byte buffer with explicit fixed-size
 *    fields, read back with bounds checks;
 *  - the driver (src/cli/mpi_sweep.c, compiled only with -DRBS_HAVE_MPI, i.e. `make MPI=1`): rank 0 runs
 *    the command line as a single process does and deals the work items of each sweep to the other ranks
 *    (which serve as workers from before main() until rank 0 exits), computing items itself between
 *    dispatches; it gathers the slots, runs rbs_sweep_finish and writes everything. See mpi_sweep.c. */
#ifndef RBS_MPI_SWEEP_H
#define RBS_MPI_SWEEP_H

#include <stddef.h>
#include <stdint.h>
#include "rbs/error.h"
#include "rbs/model.h"
#include "rbs/result.h"
#include "rbs/sweep.h"

/* ---- growable byte buffer ---------------------------------------------------------------------- */
#include "rbs/file.h" /* rbs_buf: the messages are built in it (free with rbs_buf_release) */

/* ---- a sweep job, sent by rank 0 to every worker --------------------------------------------------- */
typedef struct rbs_mpi_job {
    rbs_sweep_opts opts;          /* progress, progress_ud and cancel are not sent (NULL on arrival) */
    char ini[4096];               /* variant INI as an absolute path (workers load it themselves) */
    char ini_sha256[65], samples_sha256[65]; /* rank 0's hashes: a worker with other files refuses */
    char model_fingerprint[65];   /* rank 0's rbs_mpi_model_fingerprint: a worker whose fit differs refuses */
} rbs_mpi_job;
int rbs_mpi_pack_job(rbs_buf *b, const rbs_mpi_job *j);
int rbs_mpi_unpack_job(const void *buf, size_t len, rbs_mpi_job *j, rbs_error *err);

/* SHA-256 of the fitted model as the sweep sees it: the VP inputs on a grid of eccentricities and the
 * sweep's speeds, and the LOO errors (bit patterns). Equal on two ranks = the same surfaces. */
int rbs_mpi_model_fingerprint(const rbs_model *m, const rbs_sweep_opts *o, char hex[65], rbs_error *err);

/* ---- results of one batch of work items, worker -> rank 0 ------------------------------------------ */
typedef struct rbs_mpi_batch_info {
    int status;                   /* RBS_OK, or the failure of the batch */
    long fail_item;               /* index (in the job's item list) of the failed item, -1 if none */
    char msg[RBS_ERRMSG_LEN];     /* the failure's message */
    unsigned threads;             /* OpenMP threads of the sending rank (in its ready message) */
    double busy_wall, busy_cpu;   /* time this rank spent computing the batch [s] */
    double m_wall[RBS_NMETHODS], m_cpu[RBS_NMETHODS]; /* per-method timing added by the batch */
    unsigned long m_rhs[RBS_NMETHODS];                /* per-method RHS evaluations added by the batch */
} rbs_mpi_batch_info;

/* Pack info and, when info->status == RBS_OK, the slots of items[batch[0..n_batch-1]] of r. */
int rbs_mpi_pack_batch(rbs_buf *b, const rbs_mpi_batch_info *info, const rbs_results *r,
                       const rbs_sweep_item *items, size_t n_items, const uint32_t *batch, size_t n_batch);
/* Unpack into info and the slots of r (prepared with rbs_sweep_prepare for the same job). Every count,
 * index and length is checked against the job: a malformed message is an error, never a crash. On
 * success *n_batch_out is the number of items unpacked (their indices go to batch_out if not NULL, room
 * for n_items). */
int rbs_mpi_unpack_batch(const void *buf, size_t len, rbs_mpi_batch_info *info, rbs_results *r,
                         const rbs_sweep_item *items, size_t n_items, uint32_t *batch_out, size_t *n_batch_out,
                         rbs_error *err);

/* Free the arrays of the slots of one item in r (a worker keeps memory bounded by one batch). */
void rbs_mpi_release_item(rbs_results *r, const rbs_sweep_item *it);

/* ---- the driver (MPI builds only) ------------------------------------------------------------------ */
#ifdef RBS_HAVE_MPI
/* Number of ranks and this rank (1 and 0 when the program was not started by an MPI launcher). */
int rbs_mpi_size(void);
int rbs_mpi_rank(void);

/* Drop-in for rbs_sweep_run, called on rank 0 (the only rank that runs the command line): with one rank
 * it is rbs_sweep_run; with more, the items are dealt to all ranks and gathered here, then
 * rbs_sweep_finish runs here. ini is the variant file m was loaded from (workers load it too). Fills
 * r->ranks, r->rank_busy/rank_cpu (per rank) and r->finish_seconds. */
int rbs_mpi_sweep_run(const char *ini, const rbs_model *m, const rbs_sweep_opts *o, const double *char_speeds,
                      size_t n_char, rbs_results *r, rbs_error *err);
#endif

#endif
