/* atomic.c — the former atomic-output API as thin wrappers over file.c (rbs/file.h). */
#include "rbs/atomic.h"

int rbs_atomic_open(rbs_atomic *a, const char *path, rbs_error *err) { return rbs_file_open(a, path, err); }

int rbs_atomic_commit(rbs_atomic *a, rbs_error *err) { return rbs_file_commit(a, err); }

void rbs_atomic_abort(rbs_atomic *a) { rbs_file_abort(a); }

int rbs_mkdir_p(const char *dir, rbs_error *err) { return rbs_file_mkdir_p(dir, err); }
