/* test_cases.c — the review-case matrix (doc/method.md §8.1): the design verdict passes only if every case
 * passes and names the governing case; cases.json writes and reads back the same rows; every malformed file
 * is refused naming the path and what is wrong. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "rbs/cases.h"
#include "rbs/model.h"
#include "testutil.h"

static rbs_case_row row(const char *name, int vp, double hvp, int tr, double htr)
{
    rbs_case_row r;
    memset(&r, 0, sizeof r);
    snprintf(r.c.name, sizeof r.c.name, "%s", name);
    r.ok = 1;
    r.verdict[RBS_METHOD_VP] = vp;
    r.headroom[RBS_METHOD_VP] = hvp;
    r.verdict[RBS_METHOD_TRAD] = tr;
    r.headroom[RBS_METHOD_TRAD] = htr;
    return r;
}

static void test_design_verdict(void **state)
{
    (void)state;
    rbs_case_row rows[4] = {row("as-new", 1, 0.2385, 1, 0.41), row("worn", 1, 0.0713, 0, -1.61),
                            row("hot", 1, 0.1137, 0, -0.09), row("cold", 1, 0.305, 1, 0.02)};
    int g = -9;
    /* every case passes: pass, the case with the least headroom governs */
    assert_int_equal(rbs_cases_design_verdict(rows, 4, RBS_METHOD_VP, &g), 1);
    assert_int_equal(g, 1);
    /* one fails: fail, the failing case with the least headroom governs, not the passing one with less */
    assert_int_equal(rbs_cases_design_verdict(rows, 4, RBS_METHOD_TRAD, &g), 0);
    assert_int_equal(g, 1);
    rows[1].verdict[RBS_METHOD_TRAD] = 1;
    rows[1].headroom[RBS_METHOD_TRAD] = 0.5;
    assert_int_equal(rbs_cases_design_verdict(rows, 4, RBS_METHOD_TRAD, &g), 0);
    assert_int_equal(g, 2); /* hot now fails alone, although cold has less headroom than worn */
    /* moving the one failing case out of the matrix flips the verdict */
    assert_int_equal(rbs_cases_design_verdict(rows, 2, RBS_METHOD_TRAD, &g), 1);
    assert_int_equal(g, 0);
    /* a case that failed to run, with no failure elsewhere: no verdict; a failure still decides */
    rows[3].ok = 0;
    assert_int_equal(rbs_cases_design_verdict(rows, 4, RBS_METHOD_VP, &g), -1);
    assert_int_equal(rbs_cases_design_verdict(rows, 4, RBS_METHOD_TRAD, &g), 0);
    rows[0].verdict[RBS_METHOD_VP] = -1; /* no operating range */
    assert_int_equal(rbs_cases_design_verdict(rows, 1, RBS_METHOD_VP, &g), -1);
    assert_int_equal(g, -1);
    assert_int_equal(rbs_cases_design_verdict(rows, 0, RBS_METHOD_VP, &g), -1);
}

static void test_round_trip(void **state)
{
    (void)state;
    char dir[256], path[300], variant[128];
    assert_int_equal(test_scratch_new(dir, sizeof dir, "cases"), 0);
    snprintf(path, sizeof path, "%s/cases.json", dir);
    rbs_case_row rows[3] = {row("as-new", 1, 0.2385, 0, -0.2), row("worn", 0, -0.68, 0, -1.61), row("oil-hot", 1, NAN, -1, NAN)};
    snprintf(rows[1].c.over[0].key, sizeof rows[1].c.over[0].key, "seal.clearance");
    snprintf(rows[1].c.over[0].value, sizeof rows[1].c.over[0].value, "2x");
    rows[1].c.over[0].line = 73;
    rows[1].c.n = 1;
    rows[1].c.standard = 1;
    snprintf(rows[1].c.note, sizeof rows[1].c.note, "API 610: 2x");
    snprintf(rows[1].tightest[RBS_METHOD_VP], sizeof rows[1].tightest[0], "log dec. −0.068 (≥ 0.100)");
    snprintf(rows[1].results, sizeof rows[1].results, "cases/worn/results.json");
    rows[2].ok = 0;
    snprintf(rows[2].error, sizeof rows[2].error, "contact at every speed");
    rbs_error e;
    rbs_error_clear(&e);
    assert_int_equal(rbs_cases_write(path, "pump-x", rows, 3, &e), RBS_OK);
    rbs_case_row *back = NULL;
    size_t n = 0;
    assert_int_equal(rbs_cases_read(path, &back, &n, variant, sizeof variant, &e), RBS_OK);
    assert_int_equal(n, 3);
    assert_string_equal(variant, "pump-x");
    assert_string_equal(back[1].c.name, "worn");
    assert_int_equal(back[1].c.n, 1);
    assert_string_equal(back[1].c.over[0].key, "seal.clearance");
    assert_string_equal(back[1].c.over[0].value, "2x");
    assert_int_equal(back[1].c.over[0].line, 73);
    assert_true(back[1].c.standard);
    assert_string_equal(back[1].tightest[RBS_METHOD_VP], "log dec. −0.068 (≥ 0.100)");
    assert_true(back[1].headroom[RBS_METHOD_VP] == -0.68);
    assert_int_equal(back[1].verdict[RBS_METHOD_VP], 0);
    assert_int_equal(back[0].verdict[RBS_METHOD_VP], 1);
    assert_false(back[2].ok);
    assert_string_equal(back[2].error, "contact at every speed");
    assert_true(isnan(back[2].headroom[RBS_METHOD_VP])); /* a failed case's numbers read back as none */
    int g;
    assert_int_equal(rbs_cases_design_verdict(back, n, RBS_METHOD_VP, &g), 0);
    assert_int_equal(g, 1);
    free(back);
    /* the file states the design verdict and the governing case */
    size_t len = 0;
    char *text = test_slurp(path, &len);
    assert_non_null(strstr(text, "\"design_verdict\""));
    assert_non_null(strstr(text, "\"governing_case\""));
    free(text);

    /* refusals */
    static const struct { const char *text, *frag; } BAD[] = {
        {"not json", "not JSON"},
        {"{\"format\": \"rbsreport-results\", \"version\": 1}", "rbsreport-cases"},
        {"{\"format\": \"rbsreport-cases\", \"version\": 2, \"variant\": \"v\", \"cases\": []}", "version 1"},
        {"{\"format\": \"rbsreport-cases\", \"version\": 1, \"variant\": \"v\", \"cases\": []}", "1 to 25"},
        {"{\"format\": \"rbsreport-cases\", \"version\": 1, \"variant\": \"v\", \"cases\": [{\"case\": \"a\", "
         "\"overrides\": [], \"verdict\": {\"vp\": \"maybe\"}, \"tightest\": {}, \"headroom\": {}}]}", "cases[0]"},
        {"{\"format\": \"rbsreport-cases\", \"version\": 1, \"variant\": \"v\", \"cases\": [{\"case\": \"\"}]}", "case: a name"},
    };
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        fputs(BAD[i].text, f);
        fclose(f);
        rbs_error_clear(&e);
        back = NULL;
        assert_int_equal(rbs_cases_read(path, &back, &n, variant, sizeof variant, &e), RBS_EPARSE);
        assert_null(back);
        if (!strstr(e.msg, path) || !strstr(e.msg, BAD[i].frag))
            fail_msg("case %zu: \"%s\" lacks the path or \"%s\"", i, e.msg, BAD[i].frag);
    }
    unlink(path);
    rbs_error_clear(&e);
    assert_int_equal(rbs_cases_read(path, &back, &n, variant, sizeof variant, &e), RBS_EIO);
    rmdir(dir);
}

TEST_MAIN(cmocka_unit_test(test_design_verdict), cmocka_unit_test(test_round_trip))
