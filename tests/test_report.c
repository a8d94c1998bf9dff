/* test_report.c — templates (parser, lookup, error messages with file:line) and the PDF report built in
 * memory from the committed fixture: page count from the layout, reproducible bytes under
 * SOURCE_DATE_EPOCH, absent events, a single method, the paper-geometry reference column, the nightly
 * regressions hook with a comparison, and atomic output (nothing left on failure). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rbs/compare.h"
#include "rbs/figures.h"
#include "rbs/model.h"
#include "rbs/report.h"
#include "rbs/results.h"
#include "rbs/sim.h"
#include "rbs/template.h"

#include "testresults.h"

#define FIXTURE TEST_RESULTS_SMALL

static void parse_ok(rbs_template *t, const char *text)
{
    rbs_error err;
    if (rbs_template_parse(t, text, strlen(text), "x.tmpl", &err) != RBS_OK)
        fail_msg("%s", err.msg);
}

static void parse_err(const char *text, const char *expect)
{
    rbs_template t;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_not_equal(rbs_template_parse(&t, text, strlen(text), "x.tmpl", &err), RBS_OK);
    if (!strstr(err.msg, expect))
        fail_msg("\"%s\" does not contain \"%s\"", err.msg, expect);
}

static void test_template_parse(void **state)
{
    (void)state;
    rbs_template t;
    parse_ok(&t, "# a comment\n\ntitle My report   \nsection title\nsection summary # trailing comment\n"
                 "figure bifurcation\n  figure   cascade-y2\noption figures-per-page 1\nfigure speed-vp-880\n");
    assert_string_equal(t.title, "My report");
    assert_int_equal(t.n, 5);
    assert_int_equal(t.figures_per_page, 1);
    assert_int_equal(t.items[0].type, RBS_TMPL_SECTION);
    assert_int_equal(t.items[0].section, RBS_SEC_TITLE);
    assert_int_equal(t.items[1].line, 5);
    assert_string_equal(t.items[3].name, "cascade-y2");
    assert_int_equal(t.items[3].line, 7);
    assert_string_equal(t.name, "x");
    parse_err("section summary\nsection sumary\n",
              "x.tmpl:2: unknown section \"sumary\"; allowed: title summary events regressions model samples methods warnings");
    parse_err("figure nope\n", "x.tmpl:1: unknown figure \"nope\"; allowed: bifurcation");
    parse_err("chapter one\n", "x.tmpl:1: unknown directive \"chapter\"");
    parse_err("section\n", "x.tmpl:1: section needs exactly one name");
    parse_err("figure a b\n", "x.tmpl:1: figure needs exactly one name");
    parse_err("option figures-per-page 3\n", "x.tmpl:1: unknown option");
    /* figure widths and the layout options */
    parse_ok(&t, "option captions short\noption figure-sizes journal\nfigure amplitude 85\nfigure campbell\n"
                 "figure whirl 172.5\nsection nightly\nsection regressed-figures\n");
    assert_true(t.short_captions && t.journal_sizes);
    assert_true(t.items[0].width_mm == 85.0 && t.items[1].width_mm == 0.0 && t.items[2].width_mm == 172.5);
    assert_int_equal(t.items[3].section, RBS_SEC_NIGHTLY);
    assert_int_equal(t.items[4].section, RBS_SEC_REGRESSED_FIGURES);
    parse_err("figure amplitude 39.5\n", "x.tmpl:1: figure width \"39.5\": allowed 40 to 175 (mm)");
    parse_err("figure amplitude 85 mm\n", "x.tmpl:1: figure needs exactly one name (and optionally its width in mm)");
    parse_err("section title 85\n", "x.tmpl:1: section needs exactly one name");
    parse_err("option captions tiny\n", "x.tmpl:1: unknown option \"captions tiny\"; allowed: figures-per-page 0|1, captions short|full");
    parse_err("option figure-sizes\n", "x.tmpl:1: unknown option");
    parse_err("# only comments\n\n", "x.tmpl: no sections or figures");
    char big[700];
    memset(big, 'a', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    parse_err(big, "x.tmpl:1: line too long");
    assert_int_equal(rbs_template_section_parse("warnings"), RBS_SEC_WARNINGS);
    assert_int_equal(rbs_template_section_parse("x"), -1);
}

static void test_template_lookup(void **state)
{
    (void)state;
    char path[4096];
    rbs_error err = RBS_ERROR_INIT;
    /* the shipped templates parse */
    static const char *const SHIPPED[] = {"design-review", "nightly", "paper"};
    for (int i = 0; i < 3; i++) {
        rbs_template t;
        if (rbs_template_load(&t, SHIPPED[i], &err) != RBS_OK)
            fail_msg("%s", err.msg);
        assert_string_equal(t.name, SHIPPED[i]);
    }
    assert_int_equal(rbs_template_resolve("nightly", path, sizeof path, &err), RBS_OK);
    assert_string_equal(path, "templates/nightly.tmpl");
    /* $RBS_TEMPLATE_DIR first */
    char dir[] = "/tmp/rbs_test_tmpl.XXXXXX";
    assert_non_null(mkdtemp(dir));
    char f[256];
    snprintf(f, sizeof f, "%s/nightly.tmpl", dir);
    FILE *fp = fopen(f, "w");
    assert_non_null(fp);
    fputs("section summary\n", fp);
    fclose(fp);
    setenv("RBS_TEMPLATE_DIR", dir, 1);
    assert_int_equal(rbs_template_resolve("nightly", path, sizeof path, &err), RBS_OK);
    assert_string_equal(path, f);
    unsetenv("RBS_TEMPLATE_DIR");
    /* a path ending in .tmpl is used as is */
    assert_int_equal(rbs_template_resolve(f, path, sizeof path, &err), RBS_OK);
    assert_string_equal(path, f);
    unlink(f);
    rmdir(dir);
    assert_int_not_equal(rbs_template_resolve("/no/such.tmpl", path, sizeof path, &err), RBS_OK);
    assert_non_null(strstr(err.msg, "/no/such.tmpl: no such file"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_template_resolve("nosuch", path, sizeof path, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "template \"nosuch\" not found (tried templates/nosuch.tmpl"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_template_resolve("../etc/passwd", path, sizeof path, &err), RBS_EINVAL);
}

static rbs_results *fixture(void) { return test_read_results(FIXTURE); }

static void build(const rbs_results *r, const char *tmpl, const rbs_report_extra *x, unsigned char **pdf, size_t *len,
                  rbs_report_info *info)
{
    rbs_template t;
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_template_load(&t, tmpl, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    if (rbs_report_build(r, &t, x, pdf, len, info, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_true(*len > 1000);
    assert_memory_equal(*pdf, "%PDF-", 5);
}

/* number of /Type /Page objects in the file (pages are not in object streams with libharu) */
static size_t count_pages(const unsigned char *p, size_t n)
{
    size_t c = 0;
    for (size_t i = 0; i + 11 < n; i++)
        if (!memcmp(p + i, "/Type /Page", 11) && p[i + 11] != 's')
            c++;
    return c;
}

static void test_report_design_review(void **state)
{
    (void)state;
    setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
    rbs_results *r = fixture();
    unsigned char *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    rbs_report_info *info = malloc(sizeof *info);
    build(r, "design-review", NULL, &a, &na, info);
    assert_int_equal(count_pages(a, na), info->pages);
    /* every figure of the template's groups is in the document, each with an outline entry */
    rbs_figure figs[256];
    size_t nf = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_all(r, figs, 256, &nf, &err), RBS_OK);
    /* all but the event table, which is the summary's table, and the rotor schematic (a registry figure for
     * `figures` since issue 23; the report draws it in its model section, not as a template figure) */
    size_t nt = 0;
    for (size_t i = 0; i < nf; i++)
        nt += figs[i].kind != RBS_FIG_EVENTS && figs[i].kind != RBS_FIG_SCHEMATIC;
    assert_int_equal(nf - nt, 2);
    assert_int_equal(info->n_figures, nt);
    size_t lvl1 = 0;
    for (size_t i = 0; i < info->n_outline; i++) {
        assert_true(info->outline[i].page >= 1 && info->outline[i].page <= info->pages);
        lvl1 += info->outline[i].level == 1;
    }
    assert_int_equal(lvl1, info->n_figures);
    /* same inputs, same date: same bytes */
    build(r, "design-review", NULL, &b, &nb, NULL);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    free(b);
    free(a);
    /* another date: other bytes */
    setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
    build(r, "nightly", NULL, &a, &na, NULL);
    setenv("SOURCE_DATE_EPOCH", "1800000000", 1);
    build(r, "nightly", NULL, &b, &nb, NULL);
    assert_true(na != nb || memcmp(a, b, na) != 0);
    free(a);
    free(b);
    free(info);
    rbs_results_free(r);
    unsetenv("SOURCE_DATE_EPOCH");
}

static void test_report_variants(void **state)
{
    (void)state;
    setenv("SOURCE_DATE_EPOCH", "0", 1);
    rbs_results *r = fixture();
    unsigned char *p = NULL;
    size_t n = 0;
    rbs_report_info *info = malloc(sizeof *info);
    /* absent events with reasons, paper-geometry name, a contact speed, clamping */
    r->methods[RBS_METHOD_TRAD].events[RBS_EV_OIL_WHIRL].value = NAN;
    snprintf(r->methods[RBS_METHOD_TRAD].events[RBS_EV_OIL_WHIRL].reason, 256, "no journal whirl above 0.5 c");
    snprintf(r->variant_name, sizeof r->variant_name, "paper-geometry");
    r->methods[RBS_METHOD_VP].speeds[3].outcome = RBS_OUTCOME_CONTACT;
    r->methods[RBS_METHOD_VP].speeds[4].clamped_share = 0.25;
    build(r, "design-review", NULL, &p, &n, info);
    assert_true(info->pages > 5);
    free(p);
    /* one method only */
    r->methods[RBS_METHOD_TRAD].present = 0;
    build(r, "nightly", NULL, &p, &n, info);
    free(p);
    build(r, "paper", NULL, &p, &n, info);
    assert_true(info->pages < info->n_figures); /* journal sizes: several figures to a page */
    free(p);
    r->methods[RBS_METHOD_TRAD].present = 1;
    /* no histories, no modes, no samples: sections still render, figures that need them are left out */
    for (int m = 0; m < 2; m++) {
        rbs_error err;
        rbs_results_alloc_hist(r, m, 0, &err);
        free(r->methods[m].modes);
        r->methods[m].modes = NULL;
    }
    /* and no spectra, no samples: the figures that need them are left out, the report still builds */
    for (int m = 0; m < 2; m++)
        for (size_t i = 0; i < r->methods[m].n_speeds; i++)
            r->methods[m].speeds[i].n_spectrum = 0;
    r->n_samples = 0;
    build(r, "nightly", NULL, &p, &n, info);
    assert_int_equal(info->n_figures, 0); /* no comparison: the nightly shows no figure */
    free(p);
    build(r, "design-review", NULL, &p, &n, info);
    assert_true(info->n_figures >= 2); /* the bifurcation maps, still drawn without spectra and histories */
    free(p);
    free(info);
    rbs_results_free(r);
    unsetenv("SOURCE_DATE_EPOCH");
}

static void test_report_regressions(void **state)
{
    (void)state;
    rbs_results *cur = fixture(), *base = fixture();
    base->methods[RBS_METHOD_VP].events[RBS_EV_BIFURCATION].value -= 100;
    base->methods[RBS_METHOD_TRAD].speeds[5].motion = RBS_MOTION_CHAOTIC;
    rbs_compare cmp;
    rbs_error err;
    assert_int_equal(rbs_compare_results(cur, base, 10.0, &cmp, &err), RBS_OK);
    assert_true(cmp.n_regressions >= 2);
    rbs_report_extra x = {.compare = &cmp, .baseline_label = "out/baseline/pump-default/results.json", .baseline = base};
    unsigned char *p = NULL;
    size_t n = 0;
    rbs_report_info info;
    build(cur, "nightly", &x, &p, &n, &info);
    assert_true(info.n_outline >= 3);
    assert_string_equal(info.outline[0].title, "Nightly summary");
    assert_string_equal(info.outline[1].title, "Figures"); /* the figures of the regressed events */
    /* issue 23: a stability event moved (the bifurcation point): the Floquet and Campbell figures join the
     * bifurcation map, at most four figures, two to a page after the summary */
    assert_true(info.n_figures >= 1 && info.n_figures <= 4 && info.pages <= 3);
    free(p);
    rbs_compare_release(&cmp);
    rbs_results_free(cur);
    rbs_results_free(base);
}

static void test_report_render_atomic(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    rbs_error err = RBS_ERROR_INIT;
    char dir[] = "/tmp/rbs_test_report.XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256];
    snprintf(path, sizeof path, "%s/r.pdf", dir);
    assert_int_equal(rbs_report_render(r, "nightly", path, NULL, &err), RBS_OK);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(st.st_size > 1000);
    unlink(path);
    /* unknown template: error, nothing written */
    assert_int_equal(rbs_report_render(r, "no-such-template", path, NULL, &err), RBS_EINVAL);
    assert_int_not_equal(stat(path, &st), 0);
    /* unwritable place: error, nothing left */
    snprintf(path, sizeof path, "%s/missing/r.pdf", dir);
    rbs_error_clear(&err);
    assert_int_equal(rbs_report_render(r, "nightly", path, NULL, &err), RBS_EWRITE);
    assert_int_equal(rmdir(dir), 0); /* empty: no temporary files */
    rbs_results_free(r);
}

/* The stop flag: set before the build, the build ends with RBS_EINTR and no document; clear, the same
 * extra builds normally. */
static void test_report_cancel(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    rbs_template t;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_template_load(&t, "design-review", &err), RBS_OK);
    int stop = 2;
    rbs_report_extra x = {.cancel = &stop};
    unsigned char *p = (unsigned char *)&stop;
    size_t n = 7;
    assert_int_equal(rbs_report_build(r, &t, &x, &p, &n, NULL, &err), RBS_EINTR);
    assert_null(p);
    assert_int_equal(n, 0);
    assert_non_null(strstr(err.msg, "interrupted"));
    stop = 0;
    assert_int_equal(rbs_report_build(r, &t, &x, &p, &n, NULL, &err), RBS_OK);
    assert_true(n > 1000);
    free(p);
    rbs_results_free(r);
}

/* A figure item the results cannot draw: stated when there is other content, an error naming file:line
 * when there is none. */
static void test_report_omission(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    for (int m = 0; m < 2; m++)
        for (size_t i = 0; i < r->methods[m].n_speeds; i++)
            r->methods[m].speeds[i].n_spectrum = 0; /* no spectra (the arrays stay owned and freed) */
    rbs_template t;
    rbs_error err = RBS_ERROR_INIT;
    const char *only = "# nothing else\nfigure spectrum-map\n";
    assert_int_equal(rbs_template_parse(&t, only, strlen(only), "x.tmpl", &err), RBS_OK);
    unsigned char *p = NULL;
    size_t n = 0;
    assert_int_equal(rbs_report_build(r, &t, NULL, &p, &n, NULL, &err), RBS_EINVAL);
    assert_null(p);
    assert_non_null(strstr(err.msg, "x.tmpl:2: figure \"spectrum-map\" cannot be drawn: the results have no spectra"));
    const char *mixed = "section events\nfigure spectrum-map\nfigure bifurcation\n";
    assert_int_equal(rbs_template_parse(&t, mixed, strlen(mixed), "y.tmpl", &err), RBS_OK);
    rbs_report_info info;
    assert_int_equal(rbs_report_build(r, &t, NULL, &p, &n, &info, &err), RBS_OK);
    assert_int_equal(info.n_figures, 2); /* bifurcation-vp and -traditional; the map is stated, not drawn */
    free(p);
    char why[300];
    rbs_report_omission_reason(r, "cascade-y1-vp", why, sizeof why);
    assert_non_null(strstr(why, "the results have no spectra"));
    r->methods[RBS_METHOD_VP].present = 0;
    rbs_report_omission_reason(r, "speed-panels-vp", why, sizeof why);
    assert_string_equal(why, "the VP method was not run");
    r->methods[RBS_METHOD_VP].present = 1;
    rbs_results_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_report_cancel),       cmocka_unit_test(test_report_omission),
        cmocka_unit_test(test_template_parse),      cmocka_unit_test(test_template_lookup),
        cmocka_unit_test(test_report_design_review), cmocka_unit_test(test_report_variants),
        cmocka_unit_test(test_report_regressions),  cmocka_unit_test(test_report_render_atomic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
