/* rbs/results.h — results.json (the only input of the rendering stage) and the per-method CSV files:
 * the jansson writer and strict reader of the results data model of rbs/result.h (src/io/results.c).
 * The per-speed fields are driven by RBS_SPEED_FIELDS (rbs/result_fields.h). */
#ifndef RBS_RESULTS_H
#define RBS_RESULTS_H

#include <stddef.h>
#include <stdio.h>
#include "rbs/error.h"
#include "rbs/result.h"

/* The results are two files written together: results.json, the complete self-describing record (one
 * line, numbers with 17 significant digits so every double round-trips), and beside it the sidecar
 * results.bin with the bulky numeric arrays (per-speed Poincare points and spectra of the run-up and the
 * coast-down, per-method histories) as little-endian IEEE-754 binary64 after a 16-byte header
 * ("RBSBULK" NUL, version 1 as uint32 LE, 0 as uint32 LE). results.json names the sidecar, its byte
 * length and SHA-256 ("sidecar" object) and holds each array as {"offset": BYTES, "count": DOUBLES}.
 * Non-finite sidecar values are written as the quiet NaN (null in the inline JSON form). */
#define RBS_RESULTS_SIDECAR_VERSION 1
#define RBS_RESULTS_SIDECAR_HEADER 16 /* bytes before the first double */

/* Reader flags. SKIP_BULK: the sidecar is neither read nor checked and the bulky arrays are left empty
 * (Poincare points, spectra and history data with count 0): enough for `compare`, which needs events. */
enum { RBS_RESULTS_SKIP_BULK = 1 };

/* Write results.json to path and its sidecar beside it (same folder; name: path's last component with
 * ".json" replaced by ".bin", or ".bin" appended), each atomically (temporary file in the same folder +
 * rename), the sidecar first. path "-" writes the inline form (no sidecar) to standard output. With
 * mask_timings the timing and rank/thread fields are written as 0 (for byte comparisons). */
int rbs_results_write(const rbs_results *r, const char *path, int mask_timings, rbs_error *err);

/* Read results.json written by rbs_results_write (and the sidecar it names, from the same folder; its
 * length and SHA-256 must match the record); every missing or mistyped field is an error naming the JSON
 * path. Values are checked: events, the linearised critical speed, the coast-down return and lowest speeds
 * finite and inside the sweep [start, stop] (or null), the hysteresis width at most stop - start in
 * magnitude, per-speed speeds inside the sweep and ascending (the coast-down branch: descending),
 * amplitudes, components and spectra >= 0 (or null); an error names the JSON path and the allowed range.
 * Optional (files written before they existed still read): the sidecar (arrays inline), sweep.coastdown
 * (false when absent), methods.<m>.coastdown (the coast-down branch: {"speeds": [...]}, the same per-speed
 * objects as methods.<m>.speeds, in run order, i.e. descending; absent: no branch) and the real_opt method
 * fields (NaN when absent). */
int rbs_results_read(rbs_results **out, const char *path, rbs_error *err);
int rbs_results_read_flags(rbs_results **out, const char *path, int flags, rbs_error *err);
/* Parse results.json from memory. rbs_results_parse takes the inline form only (a file that names a
 * sidecar is an error, unless flags has SKIP_BULK); rbs_results_parse_bulk also takes the sidecar's bytes
 * (bin may be NULL when the JSON names none). name is used in messages. */
int rbs_results_parse(rbs_results **out, const char *buf, size_t len, const char *name, rbs_error *err);
int rbs_results_parse_bulk(rbs_results **out, const char *buf, size_t len, const void *bin, size_t bin_len,
                           int flags, const char *name, rbs_error *err);

/* Serialise to a malloc'ed NUL-terminated buffer: the inline form (every array in the JSON, no sidecar;
 * the same record rbs_results_write splits in two). */
int rbs_results_dumps(const rbs_results *r, int mask_timings, char **out, size_t *len, rbs_error *err);
/* Serialise as rbs_results_write does: the JSON naming the sidecar file sidecar_name (a plain file name)
 * in *json, the sidecar's bytes in *bin (both malloc'ed, caller frees). */
int rbs_results_dumps_bulk(const rbs_results *r, int mask_timings, const char *sidecar_name, char **json,
                           size_t *json_len, unsigned char **bin, size_t *bin_len, rbs_error *err);

/* Write len bytes to path atomically: temporary DIR/.NAME.XXXXXX (mkstemp, same folder), fsync, rename;
 * on failure the temporary file is removed and path is untouched. Used for every output file. */
int rbs_results_write_atomic(const char *path, const void *data, size_t len, rbs_error *err);

/* The table of one method's speeds as CSV (sweep-<method>.csv): a header line of the CSV columns of
 * RBS_SPEED_FIELDS, then one line per speed. Returns RBS_OK, or RBS_EIO when a write to f failed. */
int rbs_results_write_csv(FILE *f, const rbs_method_result *mr, rbs_error *err);

#endif
