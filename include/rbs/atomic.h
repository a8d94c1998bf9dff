/* rbs/atomic.h — outputs that appear only complete: write to a temporary file in the target's folder,
 * then fsync and rename into place; on any failure (or rbs_atomic_abort) the temporary file is removed. */
#ifndef RBS_ATOMIC_H
#define RBS_ATOMIC_H

#include <stdio.h>
#include "rbs/error.h"

typedef struct rbs_atomic {
    FILE *f;
    char path[4096], tmp[4160];
} rbs_atomic;

/* Open a temporary sibling of path for writing (binary). */
int rbs_atomic_open(rbs_atomic *a, const char *path, rbs_error *err);
/* Flush, fsync, close and rename into place. */
int rbs_atomic_commit(rbs_atomic *a, rbs_error *err);
/* Close and remove the temporary file (safe to call twice, or after commit). */
void rbs_atomic_abort(rbs_atomic *a);

/* Create a directory and its parents (like mkdir -p). */
int rbs_mkdir_p(const char *dir, rbs_error *err);

#endif
