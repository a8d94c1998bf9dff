/* rbs/variant.h — the pump-variant INI file (SPEC §8): parsed with inih, every key validated against its
 * documented unit and range; errors name file:line, the key and the allowed range. */
#ifndef RBS_VARIANT_H
#define RBS_VARIANT_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/model.h"
#include "rbs/results.h"
#include "rbs/sweep.h"

#define RBS_PATH_LEN 4096

typedef struct rbs_variant {
    char name[128];
    char description[512];
    char path[RBS_PATH_LEN];          /* the INI file as given */
    char samples_path[RBS_PATH_LEN];  /* resolved relative to the INI's folder */
    rbs_model model;                  /* surfaces fitted by rbs_variant_load */
    rbs_samples samples;
    rbs_sweep_settings sweep;
    char template_name[64];
    size_t n_report_speeds;
    double report_speeds[RBS_MAX_REPORT_SPEEDS];
} rbs_variant;

/* Load, validate and prepare (read samples, fit VP surfaces). On failure v holds nothing to release. */
int rbs_variant_load(rbs_variant *v, const char *path, rbs_error *err);

/* Parse only (no samples read): for fuzzing and tests. buf need not be NUL-terminated. */
int rbs_variant_parse(rbs_variant *v, const char *buf, size_t len, const char *name, rbs_error *err);

void rbs_variant_release(rbs_variant *v);

/* Record the variant in results: name, description, paths, SHA-256 of the INI and samples files, every
 * parameter with its unit, the samples table, the RBF kernel and LOO errors, the seal-to-shaft stiffness
 * ratio (traditional K0 at ε = 0, mid-sweep speed, over k1 + k2), the report template and speeds. */
int rbs_variant_describe(const rbs_variant *v, rbs_results *r, rbs_error *err);

/* Print the key reference (section, key, unit, default, range, meaning) as Markdown rows to a buffer;
 * used for --help-format and the README. Returns the number of bytes needed. */
size_t rbs_variant_key_reference(char *buf, size_t len);

#endif
