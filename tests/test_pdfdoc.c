/* test_pdfdoc.c — the libharu document layer (rbs/pdfdoc.h): SOURCE_DATE_EPOCH parsing, a libharu error
 * turned into RBS_ELIB naming what was written, the first failure kept, wrapped paragraphs and tables
 * that break pages and repeat their header, and a document saved to memory that starts as a PDF. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rbs/pdfdoc.h"
#include "testutil.h"

static void open_a4(rbs_pdfdoc *d, rbs_error *err)
{
    assert_int_equal(rbs_pdfdoc_open(d, 1, err), RBS_OK);
    assert_non_null(d->mono);
    /* A4 (210 x 297 mm), 20 mm margins left, right and top, 62 pt at the foot */
    const double mm = 72.0 / 25.4;
    d->page_w = 210 * mm;
    d->page_h = 297 * mm;
    d->margin_l = d->margin_t = 20 * mm;
    d->bottom = d->page_h - 62.0;
    d->text_w = d->page_w - 2 * d->margin_l;
}

static void test_epoch(void **state)
{
    (void)state;
    setenv("SOURCE_DATE_EPOCH", "1765600000", 1);
    assert_int_equal((long long)rbs_pdfdoc_epoch(), 1765600000LL);
    /* not a whole non-negative number: the current time */
    const char *bad[] = {"17656x", "-5", "", "1e9"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        setenv("SOURCE_DATE_EPOCH", bad[i], 1);
        time_t before = time(NULL), t = rbs_pdfdoc_epoch(), after = time(NULL);
        assert_true(t >= before && t <= after);
    }
    setenv("SOURCE_DATE_EPOCH", "86399", 1);
    rbs_pdfdoc d;
    rbs_error err;
    assert_int_equal(rbs_pdfdoc_open(&d, 0, &err), RBS_OK);
    assert_null(d.mono);
    char date[64];
    rbs_pdfdoc_dates(&d, date, sizeof date);
    assert_string_equal(date, "1970-01-01 23:59 UTC");
    rbs_pdfdoc_close(&d);
    rbs_pdfdoc_close(&d); /* closing twice is harmless */
    unsetenv("SOURCE_DATE_EPOCH");
}

static void test_errors(void **state)
{
    (void)state;
    rbs_pdfdoc d;
    rbs_error err = RBS_ERROR_INIT;
    open_a4(&d, &err);
    rbs_pdfdoc_new_page(&d);
    assert_int_equal(d.st, RBS_OK);
    /* a page 0.5 pt high is outside libharu's range: the handler records it, check reports it */
    HPDF_Page_SetHeight(d.page, 0.5f);
    assert_true(d.failed);
    assert_int_equal(rbs_pdfdoc_check(&d, "a test page"), RBS_ELIB);
    assert_non_null(strstr(err.msg, "libharu error 0x"));
    assert_non_null(strstr(err.msg, "while writing a test page"));
    /* the first failure wins */
    assert_int_equal(rbs_pdfdoc_fail(&d, RBS_ENOMEM, "later"), RBS_ELIB);
    assert_null(strstr(err.msg, "later"));
    unsigned char *pdf = (unsigned char *)"x";
    size_t len = 7;
    assert_int_equal(rbs_pdfdoc_save(&d, &pdf, &len), RBS_ELIB);
    assert_null(pdf);
    assert_int_equal(len, 0);
    rbs_pdfdoc_close(&d);
}

static void test_layout(void **state)
{
    (void)state;
    rbs_pdfdoc d;
    rbs_error err;
    open_a4(&d, &err);
    /* a paragraph of 400 words at 9.5 pt wraps into many lines of 9.5 · 1.32 pt */
    char text[4000] = "";
    for (int i = 0; i < 400; i++)
        strcat(text, i % 7 ? "rotor " : "Ω-whirl ");
    rbs_pdfdoc_para_lead(&d, "Lead:", text, 9.5, 0);
    assert_int_equal(d.npages, 1);
    double lines = (d.y - d.margin_t) / (9.5 * 1.32);
    assert_true(lines > 20.0 && lines < 60.0);
    assert_true(fabs(lines - (double)(long)(lines + 0.5)) < 1e-9);
    /* a table longer than a page continues on the next one with its header again */
    rbs_pdfdoc_table t = {.ncol = 2, .w = {200, 281.89}, .right = {0, 1}, .head = {"key", "value"}, .size = 8.5};
    rbs_pdfdoc_table_begin(&d, &t, "Table 1.", "A long table.");
    for (int i = 0; i < 120; i++) {
        const char *cells[2] = {"k", "2.385"};
        rbs_pdfdoc_table_row(&d, &t, cells);
        assert_true(d.y <= d.bottom + 1e-9);
    }
    rbs_pdfdoc_table_end(&d);
    assert_true(d.npages >= 3);
    assert_int_equal(rbs_pdfdoc_check(&d, "the layout"), RBS_OK);
    HPDF_Outline o = rbs_pdfdoc_outline(&d, NULL, "Τίτλος");
    assert_non_null(o);
    unsigned char *pdf = NULL;
    size_t len = 0;
    assert_int_equal(rbs_pdfdoc_save(&d, &pdf, &len), RBS_OK);
    assert_true(len > 1000);
    assert_memory_equal(pdf, "%PDF-", 5);
    free(pdf);
    rbs_pdfdoc_close(&d);
}

/* Issue 23, no text outside its box: text wider than its box is counted (d.overflow, the first one named in
 * d.overflow_first) — a table cell wider than its column less 6 pt, text past the right margin — and what
 * fits is not: a cell that fits, a paragraph of ordinary words, and a paragraph with one 180-character word
 * (cut where it fits, every line inside the text width). */
static void test_overflow(void **state)
{
    (void)state;
    rbs_pdfdoc d;
    rbs_error err;
    open_a4(&d, &err);
    rbs_pdfdoc_new_page(&d);
    rbs_pdfdoc_table t = {.ncol = 2, .w = {60, 421.89}, .head = {"key", "value"}, .size = 8.5};
    rbs_pdfdoc_table_begin(&d, &t, "Table 1.", "Cells.");
    assert_int_equal(d.overflow, 0);
    const char *fits[2] = {"k1", "2.385"};
    rbs_pdfdoc_table_row(&d, &t, fits);
    assert_int_equal(d.overflow, 0);
    const char *wide[2] = {"a-key-far-wider-than-its-column", "2.385"};
    rbs_pdfdoc_table_row(&d, &t, wide);
    assert_int_equal(d.overflow, 1);
    assert_non_null(strstr(d.overflow_first, "a table cell on page 1"));
    assert_non_null(strstr(d.overflow_first, "in 54.0 pt: \"a-key-far-wider-than-its-column\""));
    rbs_pdfdoc_table_end(&d);
    char word[200];
    memset(word, 'W', 180);
    word[180] = '\0';
    char text[400];
    snprintf(text, sizeof text, "Ordinary words first, then %s and more words.", word);
    const double y0 = d.y;
    rbs_pdfdoc_para_lead(&d, "Lead:", text, 9.5, 0);
    assert_int_equal(d.overflow, 1); /* the long word is cut, not drawn past the margin */
    assert_true(d.y - y0 >= 3 * 9.5 * 1.32 - 1e-9);
    rbs_pdfdoc_text(&d, d.font, 12, d.margin_l + d.text_w - 20, d.y, "past the right margin");
    assert_int_equal(d.overflow, 2);
    rbs_pdfdoc_close(&d);
}

TEST_MAIN(
          cmocka_unit_test(test_epoch),
          cmocka_unit_test(test_errors),
          cmocka_unit_test(test_layout),
          cmocka_unit_test(test_overflow))
