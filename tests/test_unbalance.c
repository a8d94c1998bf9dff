/* test_unbalance.c — design unbalance by rule (doc/method.md §3.7): API 610's U = K x 6350 W/N g mm and ISO
 * 21940-11's grade G (e_per = 9549 G/N um), their reading from [rotor] unbalance, and every refusal.
 *
 * References: the rules' own printed forms, evaluated here in their units (rpm, g mm, um) independently of
 * src/core/unbalance.c, which works in SI: 4 api for 39 kg at 6300 rpm is 4 x 6350 x 39 / 6300 = 157.238 g mm;
 * G6.3 at 6300 rpm is 9549 x 6.3 / 6300 = 9.549 um (9549.3 = 60000 / 2π). */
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

#include "rbs/result.h"
#include "rbs/unbalance.h"
#include "rbs/variant.h"
#include "testutil.h"

static double rad_s(double rpm)
{
    return rpm * 2.0 * M_PI / 60.0;
}

static void test_rules(void **state)
{
    (void)state;
    /* the two numbers */
    const double api = 4.0 * rbs_unbalance_api_level(39.0, rad_s(6300.0));
    assert_double_equal(api, 157.238, 5e-4);
    assert_double_equal(rbs_unbalance_iso_eper(6.3, rad_s(6300.0)) * 1e6, 9.549, 5e-4);
    /* printed forms at other numbers (high entropy): 6350 W/N and 9549.3 G/N */
    assert_double_equal(rbs_unbalance_api_level(37.85, rad_s(5823.0)), 6350.0 * 37.85 / 5823.0, 1e-9);
    assert_double_equal(rbs_unbalance_iso_eper(2.5, rad_s(2385.0)) * 1e6, 60000.0 / (2.0 * M_PI) * 2.5 / 2385.0, 1e-9);
    /* e1 puts the whole U at the disk: M1 e1 = U */
    rbs_unbalance_rule r = {RBS_UNBALANCE_API, 4.0};
    double e1 = -1;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_unbalance_e1(&r, 39.0, 23.0, rad_s(6300.0), &e1, &err), RBS_OK);
    assert_double_equal(rbs_unbalance_gmm(23.0, e1), 157.238, 5e-4);
    r = (rbs_unbalance_rule){RBS_UNBALANCE_ISO, 6.3};
    assert_int_equal(rbs_unbalance_e1(&r, 39.0, 23.0, rad_s(6300.0), &e1, &err), RBS_OK);
    assert_double_equal(e1 * 23.0 / 39.0 * 1e6, 9.549, 5e-4); /* U = e_per W */
    /* refusals */
    r = (rbs_unbalance_rule){RBS_UNBALANCE_E1, 0};
    assert_int_equal(rbs_unbalance_e1(&r, 39.0, 23.0, 600.0, &e1, &err), RBS_EINVAL);
    r = (rbs_unbalance_rule){RBS_UNBALANCE_API, 4.0};
    rbs_error_clear(&err);
    assert_int_equal(rbs_unbalance_e1(&r, 39.0, 23.0, 0.0, &e1, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "rad/s"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_unbalance_e1(&r, -1.0, 23.0, 600.0, &e1, &err), RBS_EINVAL);
    rbs_error_clear(&err);
    assert_int_equal(rbs_unbalance_e1(&r, 39.0, 0.0, 600.0, &e1, &err), RBS_EINVAL);
}

/* pump-default's masses and range (23 + 8 + 8 kg; max continuous 6000 rpm) with an unbalance line */
#define OPER "[operating]\nmin_speed = 4500 rpm\nrated_speed = 5800 rpm\nmax_speed = 6000 rpm\ntrip_speed = 6300 rpm\n"
#define ROTOR "[rotor]\nm1 = 23\nm2 = 8\nm3 = 8\n"

static void test_variant_rule(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    static const struct { const char *line; double gmm; int kind; } GOOD[] = {
        {"unbalance = 4 api\n", 4.0 * 6350.0 * 39.0 / 6000.0, RBS_UNBALANCE_API},
        {"unbalance = 2.385API\n", 2.385 * 6350.0 * 39.0 / 6000.0, RBS_UNBALANCE_API},
        {"unbalance = G6.3\n", 60000.0 / (2.0 * M_PI) * 6.3 / 6000.0 * 39.0, RBS_UNBALANCE_ISO},
        {"unbalance = g 2.5\n", 60000.0 / (2.0 * M_PI) * 2.5 / 6000.0 * 39.0, RBS_UNBALANCE_ISO},
    };
    for (size_t i = 0; i < sizeof GOOD / sizeof GOOD[0]; i++) {
        char text[1024];
        snprintf(text, sizeof text, ROTOR "%s" OPER, GOOD[i].line);
        rbs_error_clear(&err);
        if (rbs_variant_parse(&v, text, strlen(text), "u.ini", &err) != RBS_OK)
            fail_msg("%s: %s", GOOD[i].line, err.msg);
        assert_int_equal(v.unbalance.kind, GOOD[i].kind);
        assert_double_equal(rbs_unbalance_gmm(v.model.rotor.m1, v.model.rotor.e1), GOOD[i].gmm, 1e-9 * GOOD[i].gmm);
    }
    /* pump-default's own e1 = 20 um on 23 kg is 460 g mm, about 11x the API level 41.3 g mm */
    const char *plain = ROTOR "e1 = 2.0e-5\n" OPER;
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, plain, strlen(plain), "u.ini", &err), RBS_OK);
    assert_int_equal(v.unbalance.kind, RBS_UNBALANCE_E1);
    assert_double_equal(v.model.rotor.e1, 2.0e-5, 0);
    assert_double_equal(rbs_unbalance_gmm(23.0, v.model.rotor.e1) / rbs_unbalance_api_level(39.0, rad_s(6000.0)),
                        460.0 / (6350.0 * 39.0 / 6000.0), 1e-9);
}

static const test_bad_case BAD[] = {
    {"unknown word", ROTOR "unbalance = 4 apo\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", "4 api", "G6.3"}},
    {"no number", ROTOR "unbalance = api\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", "0 < K <= 100", NULL}},
    {"K above 100", ROTOR "unbalance = 238.5 api\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", "0 < K <= 100", NULL}},
    {"K zero", ROTOR "unbalance = 0 api\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", NULL, NULL}},
    {"grade zero", ROTOR "unbalance = G0\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", "0 < G <= 4000", NULL}},
    {"grade negative", ROTOR "unbalance = G-6.3\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", "0 < G <= 4000", NULL}},
    {"grade not a number", ROTOR "unbalance = Gx\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", NULL, NULL}},
    {"G alone", ROTOR "unbalance = G\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", NULL, NULL}},
    {"hex", ROTOR "unbalance = 0x4 api\n" OPER, RBS_EINVAL, 5, {"rotor.unbalance", NULL, NULL}},
    {"both e1 and the rule", ROTOR "e1 = 2e-5\nunbalance = 4 api\n" OPER, RBS_EINVAL, 6, {"rotor.e1", "line 5", "one of them"}},
    {"the rule before e1", ROTOR "unbalance = 4 api\ne1 = 2e-5\n" OPER, RBS_EINVAL, 6, {"rotor.e1", "line 5", NULL}},
    {"no operating range", ROTOR "unbalance = 4 api\n", RBS_EINVAL, 5, {"rotor.unbalance", "max_speed", "[operating]"}},
    {"e1 beyond its range", "[rotor]\nm1 = 0.5\nm2 = 80\nm3 = 80\nunbalance = G4000\n"
     "[sweep]\nstart = 10\n[operating]\nmin_speed = 10\nrated_speed = 10\nmax_speed = 10.5\n", RBS_EINVAL, 5,
     {"rotor.unbalance", "e1 =", "0.01 m"}},
};

static int parse_bad(const char *text, size_t len, const char *name, rbs_error *err, void *ctx)
{
    (void)ctx;
    rbs_variant v;
    return rbs_variant_parse(&v, text, len, name, err);
}

static void test_refusals(void **state)
{
    (void)state;
    test_each_refusal(BAD, sizeof BAD / sizeof BAD[0], "bad.ini", parse_bad, NULL);
}

/* the variant's record: rule, g mm and API level, as the report states them */
static void test_describe(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    const char *text = ROTOR "unbalance = 4 api\n" OPER;
    assert_int_equal(rbs_variant_parse(&v, text, strlen(text), "u.ini", &err), RBS_OK);
    rbs_results *r = NULL;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    assert_string_equal(r->unbalance_rule, "e1");
    assert_true(isnan(r->unbalance_gmm));
    /* rbs_variant_describe hashes the files: here the INI only exists in memory, so fill what it records
     * through a load of a real file instead */
    char dir[256], ini[300], csv[300];
    assert_int_equal(test_scratch_new(dir, sizeof dir, "unbalance"), 0);
    snprintf(ini, sizeof ini, "%s/u.ini", dir);
    snprintf(csv, sizeof csv, "%s/u-samples.csv", dir);
    size_t n = 0;
    char *samples = test_slurp(test_variant_file("pump-default-samples.csv"), &n);
    assert_non_null(samples);
    FILE *f = fopen(csv, "w");
    assert_non_null(f);
    fwrite(samples, 1, n, f);
    fclose(f);
    free(samples);
    f = fopen(ini, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    rbs_error_clear(&err);
    if (rbs_variant_load(&v, ini, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_int_equal(rbs_variant_describe(&v, r, &err), RBS_OK);
    assert_string_equal(r->unbalance_rule, "api");
    assert_double_equal(r->unbalance_rule_value, 4.0, 0);
    assert_double_equal(r->unbalance_gmm, 4.0 * 6350.0 * 39.0 / 6000.0, 1e-9);
    assert_double_equal(r->unbalance_api_level, 6350.0 * 39.0 / 6000.0, 1e-9);
    int found = 0;
    for (size_t i = 0; i < r->n_params; i++)
        if (!strcmp(r->params[i].key, "unbalance")) {
            found = 1;
            assert_string_equal(r->params[i].text, "4 api");
        }
    assert_true(found);
    rbs_variant_release(&v);
    rbs_results_free(r);
    unlink(ini);
    unlink(csv);
    rmdir(dir);
}

TEST_MAIN(cmocka_unit_test(test_rules), cmocka_unit_test(test_variant_rule), cmocka_unit_test(test_refusals),
          cmocka_unit_test(test_describe))
