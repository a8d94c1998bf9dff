/* test_export.c — the SVG compaction of `figures --format svg` (rbs/export.h rbs_export_svg_compact,
 * issue 23): every point of a path still lies within the tolerance (0.03 pt) plus the grid (0.005 pt per
 * coordinate) of the compacted polyline, collinear runs collapse to their ends, a dot path stays a dot,
 * curves keep their control points (rounded), each distinct style becomes one class, other attributes
 * (transforms) are copied unchanged, cairo's process-wide surface/image ids are numbered per file, and text without an <svg> element is an error. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/export.h"
#include "rbs/file.h"
#include "testutil.h"

/* Parse the d="..." data of the first <path> after *from: absolute points of M/L/l (C end points too),
 * into pts (at most cap); returns the count and moves *from past it. */
static size_t parse_points(const char **from, double (*pts)[2], size_t cap)
{
    const char *p = strstr(*from, " d=\"");
    assert_non_null(p);
    p += 4;
    const char *e = strchr(p, '"');
    assert_non_null(e);
    size_t n = 0;
    double cx = 0, cy = 0;
    char cmd = 0;
    while (p < e) {
        while (p < e && *p == ' ')
            p++;
        if (p >= e)
            break;
        if ((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z')) {
            cmd = *p++;
            if (cmd == 'Z')
                continue;
            continue;
        }
        char *q;
        double v[6];
        int k = cmd == 'C' ? 6 : 2;
        for (int j = 0; j < k; j++) {
            v[j] = strtod(p, &q);
            assert_true(q != p);
            p = q;
        }
        if (cmd == 'l')
            cx += v[0], cy += v[1];
        else
            cx = v[k - 2], cy = v[k - 1];
        assert_true(n < cap);
        pts[n][0] = cx, pts[n][1] = cy;
        n++;
    }
    *from = e;
    return n;
}

static double seg_distance(const double *a, const double *b, const double *p)
{
    const double dx = b[0] - a[0], dy = b[1] - a[1], L2 = dx * dx + dy * dy;
    double t = L2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
}

static char *compact(const char *svg, size_t *n)
{
    rbs_error err;
    rbs_error_clear(&err);
    char *out = NULL;
    assert_int_equal(rbs_export_svg_compact(svg, strlen(svg), &out, n, &err), RBS_OK);
    assert_non_null(out);
    assert_int_equal(strlen(out), *n);
    return out;
}

/* A wavy orbit of 1500 points (cairo's six decimals): every original point within 0.03 + 0.0071 pt of the
 * compacted polyline, its ends exact to the grid, and fewer bytes. */
static void test_polyline_within_tolerance(void **state)
{
    (void)state;
    enum { N = 1500 };
    static double orig[N][2], got[N][2];
    rbs_buf b = {0};
    rbs_buf_printf(&b, "<?xml version=\"1.0\"?>\n<svg width=\"100pt\" version=\"1.1\">\n<path style=\"fill:none;"
                       "stroke-width:0.6;\" d=\"");
    for (int i = 0; i < N; i++) {
        const double t = 2 * M_PI * i / (N - 1);
        orig[i][0] = 200.318513 + 80.2385 * cos(t) + 0.731 * cos(37 * t);
        orig[i][1] = 150.927163 + 61.7723 * sin(t) + 0.0213 * sin(211 * t);
        rbs_buf_printf(&b, "%s %f %f ", i ? "L" : "M", orig[i][0], orig[i][1]);
    }
    rbs_buf_printf(&b, "\"/>\n</svg>\n");
    char *in = rbs_buf_take(&b, NULL);
    size_t n = 0;
    char *out = compact(in, &n);
    assert_true(n < strlen(in) / 2);
    const char *from = out;
    size_t m = parse_points(&from, got, N);
    assert_true(m >= 3 && m < N);
    assert_true(fabs(got[0][0] - orig[0][0]) <= 0.005 + 1e-9 && fabs(got[m - 1][1] - orig[N - 1][1]) <= 0.005 + 1e-9);
    for (int i = 0; i < N; i++) {
        double best = 1e9;
        for (size_t k = 0; k + 1 < m; k++)
            best = fmin(best, seg_distance(got[k], got[k + 1], orig[i]));
        if (best > 0.03 + 0.0071)
            fail_msg("point %d (%.6f, %.6f) is %.4f pt from the compacted line", i, orig[i][0], orig[i][1], best);
    }
    free(in);
    free(out);
}

/* A straight run collapses to its ends; a dot "M p L p" stays a dot; a curve keeps its six numbers. */
static void test_collinear_dot_curve(void **state)
{
    (void)state;
    const char *svg = "<svg version=\"1.1\">\n"
                      "<path style=\"a:1;\" d=\"M 10.123456 20.5 L 11.123456 21.5 L 12.123456 22.5 L 13.123456 23.5 \"/>\n"
                      "<path style=\"a:1;\" d=\"M 30.333333 40.666667 L 30.333333 40.666667 \"/>\n"
                      "<path style=\"b:2;\" d=\"M 1 2 C 3.141592 4.5 5.25 6.75 7.994 8.006 Z\"/>\n"
                      "<g transform=\"matrix(0.0423611,0,0,0.0423611,12.345678,9.87654)\"></g>\n"
                      "<g id=\"surface123\"><image id=\"image77\" width=\"3\"/><use xlink:href=\"#image77\"/>"
                      "<image id=\"image9\"/><use xlink:href=\"#glyph0-12\" x=\"3.14159\" y=\"2.5\"/></g>\n</svg>\n";
    size_t n = 0;
    char *out = compact(svg, &n);
    assert_non_null(strstr(out, "d=\"M 10.12 20.5 l 3 3 \""));
    assert_non_null(strstr(out, "d=\"M 30.33 40.67 l 0 0 \""));
    assert_non_null(strstr(out, "d=\"M 1 2 C 3.14 4.5 5.25 6.75 7.99 8.01 Z\""));
    assert_non_null(strstr(out, "transform=\"matrix(0.0423611,0,0,0.0423611,12.345678,9.87654)\""));
    /* cairo's process-wide ids numbered per file, glyph references kept, glyph placements rounded */
    assert_non_null(strstr(out, "<g id=\"surface1\">"));
    assert_non_null(strstr(out, "<image id=\"image1\" width=\"3\"/><use xlink:href=\"#image1\"/>"));
    assert_non_null(strstr(out, "<image id=\"image2\"/>"));
    assert_non_null(strstr(out, "xlink:href=\"#glyph0-12\" x=\"3.14\" y=\"2.5\""));
    /* two distinct styles: two classes, in order of appearance, no style attribute left */
    assert_non_null(strstr(out, ".s0{a:1;}"));
    assert_non_null(strstr(out, ".s1{b:2;}"));
    assert_null(strstr(out, ".s2{"));
    assert_null(strstr(out, " style=\""));
    const char *p = out;
    int c0 = 0;
    while ((p = strstr(p, "class=\"s0\"")) != NULL)
        c0++, p++;
    assert_int_equal(c0, 2);
    /* the sheet right after the <svg> tag */
    const char *svg_end = strchr(strstr(out, "<svg"), '>');
    assert_true(strstr(out, "<style") > svg_end && strstr(out, "<style") < strstr(out, "<path"));
    free(out);
}

static void test_no_svg_element(void **state)
{
    (void)state;
    rbs_error err;
    rbs_error_clear(&err);
    char *out = (char *)1;
    size_t n = 7;
    const char *t = "<html><path d=\"M 1 2\"/></html>";
    assert_int_equal(rbs_export_svg_compact(t, strlen(t), &out, &n, &err), RBS_ELIB);
    assert_null(out);
    assert_int_equal(n, 0);
    assert_non_null(strstr(err.msg, "<svg>"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_polyline_within_tolerance),
        cmocka_unit_test(test_collinear_dot_curve),
        cmocka_unit_test(test_no_svg_element),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
