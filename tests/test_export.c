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
    assert_non_null(strstr(out, "d=\"M10.12 20.5l3 3\""));
    assert_non_null(strstr(out, "d=\"M30.33 40.67l0 0\""));
    assert_non_null(strstr(out, "d=\"M1 2c2.14 2.5 4.25 4.75 6.99 6.01Z\"")); /* relative to (1, 2) */
    assert_non_null(strstr(out, "transform=\"matrix(0.0423611,0,0,0.0423611,12.345678,9.87654)\""));
    /* cairo's process-wide ids numbered per file, glyph ids shortened, glyph placements rounded */
    assert_non_null(strstr(out, "<g id=\"surface1\">"));
    assert_non_null(strstr(out, "<image id=\"image1\" width=\"3\"/><use xlink:href=\"#image1\"/>"));
    assert_non_null(strstr(out, "<image id=\"image2\"/>"));
    assert_non_null(strstr(out, "xlink:href=\"#g0-12\" x=\"3.14\" y=\"2.5\"")); /* glyph ids shortened */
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

/* An SVG path parser of the compacted syntax (M, l, c, Z; absolute M, relative l and c; implicit separators
 * as ".33.16" and "1-2"): every point (end and control points) as absolute coordinates, the command each
 * belongs to in cmds. */
static size_t parse_all(const char *d, double (*pts)[2], char *cmds, size_t cap)
{
    size_t n = 0;
    double cx = 0, cy = 0, sx = 0, sy = 0;
    char cmd = 0;
    int k = 0;
    double v[6];
    while (*d && *d != '"') {
        if (*d == ' ') {
            d++;
            continue;
        }
        if (strchr("MlcZ", *d)) {
            cmd = *d++;
            k = 0;
            if (cmd == 'Z')
                cx = sx, cy = sy;
            continue;
        }
        char *e;
        v[k++] = strtod(d, &e);
        assert_true(e != d);
        d = e;
        const int need = cmd == 'c' ? 6 : 2;
        if (k < need)
            continue;
        k = 0;
        assert_true(n + 3 <= cap);
        if (cmd == 'M') {
            cx = sx = v[0], cy = sy = v[1];
            pts[n][0] = cx, pts[n][1] = cy, cmds[n++] = 'M';
        } else if (cmd == 'l') {
            cx += v[0], cy += v[1];
            pts[n][0] = cx, pts[n][1] = cy, cmds[n++] = 'L';
        } else if (cmd == 'c') {
            for (int j = 0; j < 3; j++)
                pts[n][0] = cx + v[2 * j], pts[n][1] = cy + v[2 * j + 1], cmds[n++] = 'C';
            cx += v[4], cy += v[5];
        } else {
            fail_msg("numbers after command %c", cmd);
        }
    }
    return n;
}

/* A path of subpaths with curves, closes and the move cairo writes after each close: the compacted data
 * parsed back gives every point of cairo's (no line-to left out: they are not collinear) within half the
 * grid (0.005 pt) per coordinate, without the moves back to a subpath's start, with every other move. */
static void test_path_roundtrip(void **state)
{
    (void)state;
    static const double P[][2] = {{12.345678, 20.987654}, {14.5, 19.25}, {16.125, 23.75}, {18.0625, 24.3125},
                                  {21.777777, 19.111111}, {25.5, 30.25}, {-3.456789, 7.654321}, {-1.25, 9.5},
                                  {0.333333, -2.666667}, {40.5, 41.25}};
    char svg[2048];
    snprintf(svg, sizeof svg,
             "<svg version=\"1.1\"><path style=\"a:1;\" d=\"M %f %f L %f %f C %f %f %f %f %f %f Z M %f %f "
             "L %f %f M %f %f L %f %f C %f %f %f %f %f %f Z M %f %f M %f %f \"/></svg>",
             P[0][0], P[0][1], P[1][0], P[1][1], P[2][0], P[2][1], P[3][0], P[3][1], P[4][0], P[4][1], P[0][0], P[0][1],
             P[5][0], P[5][1], P[6][0], P[6][1], P[7][0], P[7][1], P[8][0], P[8][1], P[5][0], P[5][1], P[9][0], P[9][1],
             P[6][0], P[6][1], P[9][0], P[9][1]);
    size_t n = 0;
    char *out = compact(svg, &n);
    const char *d = strstr(out, " d=\"");
    assert_non_null(d);
    double got[32][2];
    char cmds[32];
    const size_t m = parse_all(d + 4, got, cmds, 32);
    /* expected: M P0, L P1, C P2 P3 P4, Z (the M back to P0 left out), L P5 (after Z from P0), M P6, L P7,
     * C P8 P5 P9, Z (the M back to P6 left out), M P9 (a real move: kept) */
    static const int E[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 5, 9, 9};
    static const char EC[] = "MLCCCLMLCCCM";
    if (m != sizeof E / sizeof E[0])
        fail_msg("%zu points parsed back, expected %zu: %s", m, sizeof E / sizeof E[0], d);
    for (size_t i = 0; i < m; i++) {
        assert_int_equal(cmds[i], EC[i]);
        if (fabs(got[i][0] - P[E[i]][0]) > 0.005 + 1e-9 || fabs(got[i][1] - P[E[i]][1]) > 0.005 + 1e-9)
            fail_msg("point %zu: (%.4f, %.4f), expected (%.6f, %.6f): %s", i, got[i][0], got[i][1], P[E[i]][0],
                     P[E[i]][1], d);
    }
    assert_null(strstr(d, "Z M")); /* the moves back are gone, no separator after a command */
    assert_null(strstr(d, " -"));  /* none before a minus sign */
    free(out);
}

/* A periodic orbit traced three times (the same 7 points each revolution, as a period-1 time history is):
 * a plain stroke writes the loop once (its coverage is the union of its segments), a fill or a dashed stroke
 * keeps all three (winding and dash phase count there); a later new segment is reached by a move. */
static void test_repeated_loop(void **state)
{
    (void)state;
    static const double L[7][2] = {{50.125, 20.5}, {61.75, 24.25}, {66.5, 33.875}, {60.25, 44.5},
                                   {48.625, 41.125}, {43.375, 30.75}, {50.125, 20.5}};
    const char *const style[3] = {"fill:none;stroke-width:0.5;stroke:rgb(12%,31%,61%);",
                                  "stroke:none;fill-rule:evenodd;fill:rgb(12%,31%,61%);",
                                  "fill:none;stroke-width:0.5;stroke-dasharray:2.5,1.5;"};
    for (int k = 0; k < 3; k++) {
        rbs_buf b = {0};
        rbs_buf_printf(&b, "<svg version=\"1.1\"><path style=\"%s\" d=\"M %f %f ", style[k], L[0][0], L[0][1]);
        for (int rev = 0; rev < 3; rev++) /* the third revolution stops at L[3] */
            for (int i = 1; i < (rev < 2 ? 7 : 4); i++)
                rbs_buf_printf(&b, "L %f %f ", L[i][0], L[i][1]);
        rbs_buf_printf(&b, "L 70.5 50.25 \"/></svg>");
        char *in = rbs_buf_take(&b, NULL);
        size_t n = 0;
        char *out = compact(in, &n);
        double got[64][2];
        char cmds[64];
        const size_t m = parse_all(strstr(out, " d=\"") + 4, got, cmds, 64);
        if (k == 0) { /* the loop once, then a move to where the pen stopped (L[3]) and the new segment */
            assert_int_equal(m, 7 + 2);
            assert_int_equal(cmds[7], 'M');
            assert_int_equal(cmds[8], 'L');
            assert_true(fabs(got[7][0] - L[3][0]) < 0.006 && fabs(got[7][1] - L[3][1]) < 0.006);
            assert_true(fabs(got[8][0] - 70.5) < 0.006 && fabs(got[8][1] - 50.25) < 0.006);
        } else {
            assert_int_equal(m, 1 + 6 + 6 + 3 + 1);
        }
        for (size_t i = 0; i < 7 && i < m; i++)
            assert_true(fabs(got[i][0] - L[i][0]) <= 0.005 + 1e-9 && fabs(got[i][1] - L[i][1]) <= 0.005 + 1e-9);
        free(in);
        free(out);
    }
}

/* issue 23, the second pass: a glyph symbol becomes its path (id kept), a text run on one baseline a group
 * translated to it with uses without y, three or more sibling paths of one class outside <defs> a group of
 * that class; a run of two, paths inside a <clipPath>, a text run of two baselines and a symbol of two
 * elements are left as they were. */
static void test_tighten(void **state)
{
    (void)state;
    const char *in =
        "<svg version=\"1.1\">\n<defs>\n<g>\n"
        "<symbol overflow=\"visible\" id=\"glyph0-1\">\n<path style=\"stroke:none;\" d=\"M 0.5 1.25 L 2.5 1.25 Z\"/>\n</symbol>\n"
        "<symbol overflow=\"visible\" id=\"glyph0-2\">\n<path style=\"stroke:none;\" d=\"M 0 0 L 1 1\"/>\n"
        "<path style=\"stroke:none;\" d=\"M 2 2 L 3 3\"/>\n</symbol>\n</g>\n"
        "<clipPath id=\"clip1\">\n<path style=\"fill:red;\" d=\"M 1 1 L 2 2\"/>\n<path style=\"fill:red;\" d=\"M 3 3 L 4 "
        "4\"/>\n<path style=\"fill:red;\" d=\"M 5 5 L 6 6\"/>\n</clipPath>\n</defs>\n"
        "<g style=\"fill:rgb(13%,13%,13%);\">\n  <use xlink:href=\"#glyph0-1\" x=\"29.541\" y=\"128.6\"/>\n"
        "  <use xlink:href=\"#glyph0-2\" x=\"34\" y=\"128.6\"/>\n</g>\n"
        "<g style=\"fill:rgb(13%,13%,13%);\">\n  <use xlink:href=\"#glyph0-1\" x=\"1\" y=\"2\"/>\n"
        "  <use xlink:href=\"#glyph0-1\" x=\"1\" y=\"3\"/>\n</g>\n"
        "<path style=\"fill:blue;\" d=\"M 10 10 L 11 11\"/>\n<path style=\"fill:blue;\" d=\"M 12 12 L 13 13\"/>\n"
        "<path style=\"fill:blue;\" d=\"M 14 14 L 15 15\"/>\n<path style=\"fill:green;\" d=\"M 1 1 L 2 2\"/>\n"
        "<path style=\"fill:green;\" d=\"M 3 3 L 4 4\"/>\n</svg>\n";
    size_t n = 0;
    char *out = compact(in, &n);
    /* the classes in order of appearance: s0 stroke:none, s1 red, s2 the text fill, s3 blue, s4 green */
    if (!strstr(out, "<path id=\"g0-1\" class=\"s0\" d=\"M.5 1.25l2 0Z\"/>") ||
        !strstr(out, "<symbol overflow=\"visible\" id=\"g0-2\">") ||
        !strstr(out, "<clipPath id=\"clip1\">\n<path class=\"s1\" d=\"M1 1l1 1\"/>\n<path class=\"s1\"") ||
        !strstr(out, "<g class=\"s2\" transform=\"translate(0 128.6)\"><use xlink:href=\"#g0-1\" x=\"29.54\"/>"
                     "<use xlink:href=\"#g0-2\" x=\"34\"/></g>") ||
        !strstr(out, "<g class=\"s2\">\n  <use xlink:href=\"#g0-1\" x=\"1\" y=\"2\"/>") ||
        !strstr(out, "<g class=\"s3\">\n<path d=\"M10 10l1 1\"/>\n<path d=\"M12 12l1 1\"/>\n<path d=\"M14 14l1 1\"/>\n"
                     "</g>\n<path class=\"s4\" d=\"M1 1l1 1\"/>\n<path class=\"s4\" d=\"M3 3l1 1\"/>\n</svg>"))
        fail_msg("tightened SVG not as expected:\n%s", out);
    free(out);
}

/* Every prefix of an SVG (in a buffer of exactly that size, no terminating NUL) is compacted or refused
 * without reading past its end: the tag tests at the end of the text ("<sv", "<us") once read 4 bytes
 * whatever was left (a heap-buffer-overflow in the SANITIZE=address build before the fix). */
static void test_truncated_input(void **state)
{
    (void)state;
    const char *svg = "<svg version=\"1.1\">\n<defs>\n<g>\n<symbol overflow=\"visible\" id=\"glyph0-1\">\n"
                      "<path style=\"stroke:none;\" d=\"M 0.5 1.25 L 2.5 1.25 Z\"/>\n</symbol>\n</g>\n</defs>\n"
                      "<g style=\"fill:rgb(13%,13%,13%);\">\n  <use xlink:href=\"#glyph0-1\" x=\"29.541\" y=\"128.6\"/>\n"
                      "</g>\n<path style=\"fill:blue;\" d=\"M 10 10 L 11 11\"/>\n<us";
    const size_t n = strlen(svg);
    size_t done = 0;
    for (size_t k = 1; k <= n; k++) {
        char *b = malloc(k);
        assert_non_null(b);
        memcpy(b, svg, k);
        rbs_error err;
        rbs_error_clear(&err);
        char *out = NULL;
        size_t ol = 0;
        const int st = rbs_export_svg_compact(b, k, &out, &ol, &err);
        assert_true(st == RBS_OK || st == RBS_ELIB);
        done += st == RBS_OK;
        free(out);
        free(b);
    }
    assert_true(done > n / 2); /* the prefixes from "<svg" on are compacted */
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
        cmocka_unit_test(test_path_roundtrip),
        cmocka_unit_test(test_repeated_loop),
        cmocka_unit_test(test_tighten),
        cmocka_unit_test(test_truncated_input),
        cmocka_unit_test(test_no_svg_element),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
