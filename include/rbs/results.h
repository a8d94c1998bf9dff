/* rbs/results.h — results.json (the only input of the rendering stage) and the per-method CSV files:
 * the jansson writer and strict reader of the results data model of rbs/result.h (src/io/results.c).
 * The per-speed fields are driven by RBS_SPEED_FIELDS (rbs/result_fields.h). */
#ifndef RBS_RESULTS_H
#define RBS_RESULTS_H

#include <stddef.h>
#include <stdio.h>
#include "rbs/error.h"
#include "rbs/result.h"

/* Write results.json to path atomically (temporary file in the same folder + rename). With
 * mask_timings the timing and rank/thread fields are written as 0 (for byte comparisons). */
int rbs_results_write(const rbs_results *r, const char *path, int mask_timings, rbs_error *err);

/* Read results.json written by rbs_results_write; every missing or mistyped field is an error naming
 * the JSON path. Optional (files written before they existed still read): sweep.coastdown (false when
 * absent), methods.<m>.coastdown (the coast-down branch: {"speeds": [...]}, the same per-speed objects as
 * methods.<m>.speeds, in run order, i.e. descending; absent: no branch) and the real_opt method fields
 * (NaN when absent). */
int rbs_results_read(rbs_results **out, const char *path, rbs_error *err);
int rbs_results_parse(rbs_results **out, const char *buf, size_t len, const char *name, rbs_error *err);

/* Serialise to a malloc'ed NUL-terminated buffer (the exact bytes rbs_results_write puts in the file). */
int rbs_results_dumps(const rbs_results *r, int mask_timings, char **out, size_t *len, rbs_error *err);

/* Write len bytes to path atomically: temporary DIR/.NAME.XXXXXX (mkstemp, same folder), fsync, rename;
 * on failure the temporary file is removed and path is untouched. Used for every output file. */
int rbs_results_write_atomic(const char *path, const void *data, size_t len, rbs_error *err);

/* The table of one method's speeds as CSV (sweep-<method>.csv): a header line of the CSV columns of
 * RBS_SPEED_FIELDS, then one line per speed. Returns RBS_OK, or RBS_EIO when a write to f failed. */
int rbs_results_write_csv(FILE *f, const rbs_method_result *mr, rbs_error *err);

#endif
