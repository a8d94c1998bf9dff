/* test_bearing_csv.c — the reader of [bearing] model = table's coefficient table (src/io/bearing_csv.c):
 * the values as written (speed converted from rpm by π/30 when asked), comments, units in the header, a
 * byte-order mark; every refusal provoked: header, columns, numbers, ranges, speeds not increasing, too few
 * rows, binary content, an empty or missing file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "rbs/bearing_csv.h"

static const char GOOD[] = "# from a bearing code (tilting pad, load between pads)\n"
                           "speed [rpm], kxx [N/m], kxy, kyx, kyy, cxx [N s/m], cxy, cyx, cyy\n"
                           "\n"
                           "955, 4.385e6, 1.25e5, -1.25e5, 5.115e6, 3215.5, 0, 0, 3890.25\n"
                           "# a comment between rows\n"
                           "7161.9, 5.0e6, 0, 0, 6.5e6, 2000, 11.5, -11.5, 2500\n";

static void test_good(void **st)
{
    (void)st;
    rbs_bearing_table *t = NULL;
    rbs_error err;
    assert_int_equal(rbs_bearing_csv_parse(&t, GOOD, strlen(GOOD), "g.csv", RBS_BEARING_CSV_RPM, &err), RBS_OK);
    assert_int_equal(t->n, 2);
    assert_double_equal(t->speed[0], 955 * M_PI / 30.0, 1e-12);
    assert_double_equal(t->speed[1], 7161.9 * M_PI / 30.0, 1e-12);
    assert_true(t->kc[0] == 4.385e6 && t->kc[1] == 1.25e5 && t->kc[2] == -1.25e5 && t->kc[7] == 3890.25);
    assert_true(t->kc[8 + 5] == 11.5 && t->kc[8 + 6] == -11.5);
    assert_int_equal(t->line[0], 4);
    assert_int_equal(t->line[1], 6);
    assert_string_equal(t->file, "g.csv");
    rbs_bearing_table_free(t);
    /* rad/s as written; a UTF-8 byte-order mark is not content */
    char *bom = test_subst(GOOD, "# from", "\xEF\xBB\xBF# from");
    assert_int_equal(rbs_bearing_csv_parse(&t, bom, strlen(bom), "g.csv", RBS_BEARING_CSV_RAD_S, &err), RBS_OK);
    assert_true(t->speed[0] == 955.0 && t->speed[1] == 7161.9);
    rbs_bearing_table_free(t);
    free(bom);
}

static int parse_rads(const char *text, size_t len, const char *name, rbs_error *err, void *ctx)
{
    (void)ctx;
    rbs_bearing_table *t = (rbs_bearing_table *)&t; /* must be set to NULL on failure */
    const int st = rbs_bearing_csv_parse(&t, text, len, name, RBS_BEARING_CSV_RAD_S, err);
    if (st != RBS_OK)
        assert_null(t);
    rbs_bearing_table_free(t);
    return st;
}

#define H "speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy\n"
#define R1 "100, 1e6, 0, 0, 1e6, 500, 0, 0, 500\n"

static void test_refusals(void **st)
{
    (void)st;
    static const test_bad_case bad[] = {
        {"bad header", "speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx\n" R1, RBS_EPARSE, 1, {"header", "expected speed,kxx", NULL}},
        {"header in another order", "kxx,speed,kxy,kyx,kyy,cxx,cxy,cyx,cyy\n" R1, RBS_EPARSE, 1, {"header", NULL, NULL}},
        {"no header", "# only a comment\n", RBS_EPARSE, 0, {"no header line", NULL, NULL}},
        {"empty", "", RBS_EPARSE, 0, {"empty bearing table", NULL, NULL}},
        {"too few columns", H R1 "200, 1e6, 0, 0, 1e6, 500, 0, 0\n", RBS_EPARSE, 3, {"8 column(s), expected 9", NULL, NULL}},
        {"too many columns", H R1 "200, 1e6, 0, 0, 1e6, 500, 0, 0, 5, 7\n", RBS_EPARSE, 3, {"more than 9 columns", NULL, NULL}},
        {"not a number", H R1 "200, 1e6, abc, 0, 1e6, 500, 0, 0, 500\n", RBS_EPARSE, 3, {"column kxy", "abc", NULL}},
        {"not finite", H R1 "200, 1e6, 0, 0, inf, 500, 0, 0, 500\n", RBS_EPARSE, 3, {"column kyy", NULL, NULL}},
        {"hexadecimal", H R1 "200, 0x10, 0, 0, 1e6, 500, 0, 0, 500\n", RBS_EPARSE, 3, {"column kxx", NULL, NULL}},
        {"speed 0", H "0, 1e6, 0, 0, 1e6, 500, 0, 0, 500\n" R1, RBS_EINVAL, 2, {"speed", "speed > 0", NULL}},
        {"negative direct stiffness", H R1 "200, -1e6, 0, 0, 1e6, 500, 0, 0, 500\n", RBS_EINVAL, 3, {"kxx", ">= 0", NULL}},
        {"negative direct damping", H R1 "200, 1e6, 0, 0, 1e6, 500, 0, 0, -5\n", RBS_EINVAL, 3, {"cyy", ">= 0", NULL}},
        {"speed repeated", H R1 "100, 2e6, 0, 0, 2e6, 500, 0, 0, 500\n", RBS_EINVAL, 3,
         {"not above the previous row", "line 2", "increase strictly"}},
        {"speed decreasing", H R1 "300, 2e6, 0, 0, 2e6, 500, 0, 0, 500\n250, 2e6, 0, 0, 2e6, 500, 0, 0, 500\n", RBS_EINVAL,
         4, {"250", "300", "line 3"}},
        {"one row", H R1, RBS_EINVAL, 0, {"1 coefficient row", "at least 2", NULL}},
        {"binary", H "100, 1e6\x01, 0, 0, 1e6, 500, 0, 0, 500\n", RBS_EPARSE, 0, {"binary content", NULL, NULL}},
    };
    test_each_refusal(bad, sizeof bad / sizeof bad[0], "b.csv", parse_rads, NULL);
}

static void test_files(void **st)
{
    (void)st;
    char dir[64], path[128];
    assert_int_equal(test_scratch_new(dir, sizeof dir, "bearing-csv"), 0);
    snprintf(path, sizeof path, "%s/k.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(GOOD, f);
    fclose(f);
    rbs_bearing_table *t = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_bearing_csv_read(&t, path, RBS_BEARING_CSV_RPM, &err), RBS_OK);
    assert_int_equal(t->n, 2);
    assert_string_equal(t->file, path);
    rbs_bearing_table_free(t);
    remove(path);
    rbs_error_clear(&err);
    const int s = rbs_bearing_csv_read(&t, path, RBS_BEARING_CSV_RPM, &err);
    assert_int_not_equal(s, RBS_OK);
    assert_null(t);
    assert_contains(err.msg, "k.csv");
    rmdir(dir);
}

TEST_MAIN(cmocka_unit_test(test_good), cmocka_unit_test(test_refusals), cmocka_unit_test(test_files))
