/* rbs/samples.h — reader of the VP samples table (CSV: eps,rpm,v_z,z,tau; '#' comment lines). */
#ifndef RBS_SAMPLES_H
#define RBS_SAMPLES_H

#include "rbs/error.h"
#include "rbs/model.h"

/* Read path into s (released by rbs_samples_release). Errors name path:line and the column; rows are
 * checked: 0 <= eps < 1, rpm > 0, v_z > 0, 1 + z > 0, 0 <= tau <= 2, finite numbers, no duplicate
 * (eps, rpm), at least 6 rows, a header line `eps,rpm,v_z,z,tau`, no binary content. */
int rbs_samples_read(rbs_samples *s, const char *path, rbs_error *err);

/* The same from a memory buffer (fuzzing, tests); name is used in messages. */
int rbs_samples_parse(rbs_samples *s, const char *buf, size_t len, const char *name, rbs_error *err);

#endif
