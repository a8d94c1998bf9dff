/* fuzz_variant.c — libFuzzer harness: rbs_variant_parse (the INI reader, src/io/variant.c) on arbitrary bytes.
 * Beyond "no crash, no sanitizer report, no leak" it checks the error contract: a failed parse sets a status
 * and a message that starts with the file name (and a line number >= 1 when it has one); a successful one gives values inside the documented ranges. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/variant.h"

#include "fuzz_common.h"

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
        REQUIRE(err.status == st && memchr(err.msg, '\0', sizeof err.msg), "the error records its status");
        REQUIRE(!strncmp(err.msg, "fuzz.ini", 8), "the message names the file");
        REQUIRE(strncmp(err.msg, "fuzz.ini:0:", 11) != 0, "a line number is a line of the file");
    } else {
        const rbs_sweep_settings *s = &v->sweep;
        REQUIRE(s->start > 0 && s->stop >= s->start && s->step > 0, "accepted sweep speeds are ordered");
        REQUIRE(s->transient < s->revolutions, "accepted transient < revolutions");
        REQUIRE(s->tolerance > 0 && s->tolerance <= 1e-3, "accepted 0 < tolerance <= 1e-3");
        const rbs_model *m = &v->model;
        REQUIRE(m->rotor.m1 > 0 && m->rotor.m2 > 0 && m->rotor.m3 > 0, "accepted masses > 0");
        REQUIRE(m->rotor.k1 > 0 && m->rotor.k2 > 0, "accepted stiffnesses > 0");
        REQUIRE(m->bearing.clearance > 0 && m->seal.clearance > 0, "accepted clearances > 0");
        REQUIRE(1.0 + m->trad.z > 0, "accepted 1 + z > 0");
        for (size_t i = 0; i < v->n_report_speeds; i++)
            REQUIRE(v->report_speeds[i] >= s->start - 1e-9 && v->report_speeds[i] <= s->stop + 1e-9,
                    "accepted report speeds inside the sweep");
        REQUIRE(memchr(v->name, '\0', sizeof v->name) && memchr(v->samples_path, '\0', sizeof v->samples_path),
                "names are terminated");
    }
    rbs_variant_release(v);
    free(v);
    return 0;
}
