/* rbs/atomic.h — the former atomic-output API, kept as thin wrappers over rbs/file.h (rbs_file_open,
 * rbs_file_commit, rbs_file_abort, rbs_file_mkdir_p) until every caller uses rbs/file.h directly. */
#ifndef RBS_ATOMIC_H
#define RBS_ATOMIC_H

#include <stdio.h>
#include "rbs/error.h"
#include "rbs/file.h"

typedef rbs_file_out rbs_atomic; /* fields f, path, tmp as before */

/* Open a temporary sibling of path for writing (binary); path is checked as rbs_file_check_output does. */
int rbs_atomic_open(rbs_atomic *a, const char *path, rbs_error *err);
/* Flush, fsync, close, rename into place, fsync the folder. */
int rbs_atomic_commit(rbs_atomic *a, rbs_error *err);
/* Close and remove the temporary file (safe to call twice, or after commit). */
void rbs_atomic_abort(rbs_atomic *a);

/* Create a directory and its parents (like mkdir -p). */
int rbs_mkdir_p(const char *dir, rbs_error *err);

#endif
