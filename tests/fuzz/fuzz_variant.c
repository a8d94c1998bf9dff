/* fuzz_variant.c — libFuzzer harness: rbs_variant_parse (the INI reader, src/io/variant.c) on arbitrary bytes.
 * Beyond "no crash, no sanitizer report, no leak" it checks the error contract: a failed parse sets a status
 * and a message that starts with the file name; a successful one gives values inside the documented ranges. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/variant.h"

/* tests/test_fuzz_regressions.c includes this file with RBS_FUZZ_ENTRY renamed to replay inputs */
#ifndef RBS_FUZZ_ENTRY
#define RBS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
int RBS_FUZZ_ENTRY(const uint8_t *data, size_t size);

int RBS_FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    rbs_variant *v = malloc(sizeof *v);
    if (!v)
        return 0;
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_variant_parse(v, (const char *)data, size, "fuzz.ini", &err);
    if (st != RBS_OK) {
        if (err.status != st || strncmp(err.msg, "fuzz.ini", 8) != 0 || !memchr(err.msg, '\0', sizeof err.msg))
            abort(); /* every error names the file */
    } else {
        const rbs_sweep_settings *s = &v->sweep;
        if (!(s->start > 0 && s->stop >= s->start && s->step > 0 && s->transient < s->revolutions &&
              s->tolerance > 0 && s->tolerance <= 1e-3))
            abort();
        const rbs_model *m = &v->model;
        if (!(m->rotor.m1 > 0 && m->rotor.m2 > 0 && m->rotor.m3 > 0 && m->rotor.k1 > 0 && m->rotor.k2 > 0 &&
              m->bearing.clearance > 0 && m->seal.clearance > 0 && 1.0 + m->trad.z > 0))
            abort();
        for (size_t i = 0; i < v->n_report_speeds; i++)
            if (!(v->report_speeds[i] >= s->start - 1e-9 && v->report_speeds[i] <= s->stop + 1e-9))
                abort();
        if (!memchr(v->name, '\0', sizeof v->name) || !memchr(v->samples_path, '\0', sizeof v->samples_path))
            abort();
    }
    rbs_variant_release(v);
    free(v);
    return 0;
}
