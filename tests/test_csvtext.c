/* test_csvtext.c — the text layer of the CSV readers (src/io/csvtext.c): line numbers exact across empty
 * lines and CRLF, a byte-order mark dropped, blanks trimmed, units cut from a header, the row store grown
 * with its contents kept; refusals provoked: an empty buffer, a control byte (named with its offset). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "rbs/csvtext.h"

static void test_walk(void **st)
{
    (void)st;
    static const char text[] = "\xEF\xBB\xBF  eps [-], rpm (1/min)\r\n\n  \t 0.385, 2385 \r\n# last\n7.25";
    rbs_csvtext t;
    rbs_error err;
    assert_int_equal(rbs_csvtext_open(&t, text, sizeof text - 1, "w.csv", "table", "eps,rpm", &err), RBS_OK);
    char *l = rbs_csvtext_next(&t);
    assert_non_null(l);
    assert_int_equal(t.line, 1);
    char hdr[64];
    rbs_csvtext_header(l, hdr, sizeof hdr);
    assert_string_equal(hdr, "eps,rpm");
    l = rbs_csvtext_next(&t);
    assert_string_equal(l, "");
    assert_int_equal(t.line, 2);
    l = rbs_csvtext_next(&t);
    assert_string_equal(l, "0.385, 2385");
    assert_int_equal(t.line, 3);
    assert_string_equal(rbs_csvtext_next(&t), "# last");
    assert_string_equal(rbs_csvtext_next(&t), "7.25");
    assert_int_equal(t.line, 5);
    assert_null(rbs_csvtext_next(&t));
    assert_null(rbs_csvtext_next(&t));
    rbs_csvtext_close(&t);
    rbs_csvtext_close(&t); /* closing twice is harmless */
    rbs_csvtext_close(NULL);
}

static void test_header_cut(void **st)
{
    (void)st;
    char hdr[5];
    rbs_csvtext_header("speed [rad/s], kxx", hdr, sizeof hdr);
    assert_string_equal(hdr, "spee");
    char s[] = " \t x y \n";
    assert_string_equal(rbs_csvtext_trim(s), "x y");
}

static void test_refusals(void **st)
{
    (void)st;
    rbs_csvtext t;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_csvtext_open(&t, "", 0, "e.csv", "bearing table", "speed,kxx", &err), RBS_EPARSE);
    assert_string_equal(err.msg, "e.csv: empty bearing table (expected header speed,kxx)");
    assert_null(t.copy);
    static const char bin[] = "eps,rpm\n0.5,\x02" "100\n";
    rbs_error_clear(&err);
    assert_int_equal(rbs_csvtext_open(&t, bin, sizeof bin - 1, "b.csv", "table", "eps,rpm", &err), RBS_EPARSE);
    assert_contains(err.msg, "b.csv: binary content (byte 0x02 at offset 12)");
    assert_null(t.copy);
    static const char nul[] = "eps\0rpm";
    rbs_error_clear(&err);
    assert_int_equal(rbs_csvtext_open(&t, nul, sizeof nul - 1, "n.csv", "table", "eps,rpm", &err), RBS_EPARSE);
    assert_contains(err.msg, "byte 0x00 at offset 3");
}

static void test_grow(void **st)
{
    (void)st;
    size_t cap = 3;
    double *rows = malloc(cap * 2 * sizeof *rows);
    long *lines = malloc(cap * sizeof *lines);
    assert_non_null(rows);
    assert_non_null(lines);
    for (size_t i = 0; i < cap; i++) {
        rows[2 * i] = 2.385 * (double)i;
        rows[2 * i + 1] = -0.715 * (double)i;
        lines[i] = 10 + (long)i;
    }
    rbs_error err;
    assert_int_equal(rbs_csvtext_grow(&rows, &lines, &cap, 2, &err), RBS_OK);
    assert_int_equal(cap, 6);
    for (size_t i = 0; i < 3; i++) {
        assert_true(rows[2 * i] == 2.385 * (double)i && rows[2 * i + 1] == -0.715 * (double)i);
        assert_int_equal(lines[i], 10 + (long)i);
    }
    rows[2 * 5 + 1] = 4.5; /* the new rows are there to write (ASan would see an overflow) */
    lines[5] = 99;
    free(rows);
    free(lines);
}

TEST_MAIN(cmocka_unit_test(test_walk), cmocka_unit_test(test_header_cut), cmocka_unit_test(test_refusals),
          cmocka_unit_test(test_grow))
