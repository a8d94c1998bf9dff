/* test_variant.c — the variant INI reader (doc/method.md §8): every error path of rbs_variant_parse and
 * rbs_variant_load names file:line, the key and what is allowed; good files give the values written and
 * the documented defaults. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "rbs/seal_model.h"
#include "rbs/bearing.h"
#include "rbs/variant.h"
#include "testutil.h"

typedef test_bad_case bad_case;

static const bad_case BAD[] = {
    {"unknown key", "[variant]\nname = x1\n\n[rotor]\nm1 = 23.85\nmass = 3\n", RBS_EINVAL, 6, {"mass", "allowed", "m1"}},
    {"unknown key in [seal]", "[seal]\nradius = 0.1\ndiameter = 0.2\n", RBS_EINVAL, 3, {"diameter", "[seal]", "radius"}},
    {"unknown section", "[rotor]\nm1 = 2.385\n[rotors]\nm2 = 4\n", RBS_EINVAL, 4, {"rotors", "allowed", "rotor"}},
    {"key before any section", "m1 = 23\n", RBS_EINVAL, 1, {"m1", "allowed", NULL}},
    {"duplicate key", "[rotor]\nm1 = 23\nm2 = 8\nm1 = 24\n", RBS_EINVAL, 4, {"rotor.m1", "line 2", NULL}},
    {"duplicate key in a reopened section", "[rotor]\nm1 = 23\n[seal]\nradius = 0.1\n[rotor]\nm1 = 24\n", RBS_EINVAL, 6,
     {"m1", "line 2", NULL}},
    {"non-number", "[bearing]\nviscosity = oily\n", RBS_EINVAL, 2, {"bearing.viscosity", "oily", "0 < x <= 10"}},
    {"number with trailing junk", "[bearing]\nlength = 0.02m\n", RBS_EINVAL, 2, {"bearing.length", "0 < x <= 10", NULL}},
    {"empty value", "[rotor]\nk1 =\n", RBS_EINVAL, 2, {"rotor.k1", "0 < x <= 1e+12", NULL}},
    {"NaN", "[seal]\nradius = nan\n", RBS_EINVAL, 2, {"seal.radius", "finite", "0 < x <= 10"}},
    {"NaN (mixed case)", "[seal]\nn1 = NaN\n", RBS_EINVAL, 2, {"seal.n1", "finite", "-10 <= x <= 10"}},
    {"inf", "[seal]\nclearance = inf\n", RBS_EINVAL, 2, {"seal.clearance", "finite", "0 < x <= 0.01"}},
    {"-Infinity", "[traditional]\nb = -Infinity\n", RBS_EINVAL, 2, {"traditional.b", "finite", "-5 <= x <= 5"}},
    {"overflow 1e400", "[rotor]\nk2 = 1e400\n", RBS_EINVAL, 2, {"rotor.k2", "overflows", "0 < x <= 1e+12"}},
    {"below an open bound", "[rotor]\nm1 = -2.385\n", RBS_EINVAL, 2, {"rotor.m1", "out of range", "0 < x <= 100000"}},
    {"zero at an open bound", "[rotor]\nm3 = 0\n", RBS_EINVAL, 2, {"rotor.m3", "out of range", "0 < x"}},
    {"below a closed bound", "[rotor]\nd1 = -0.1\n", RBS_EINVAL, 2, {"rotor.d1", "out of range", "0 <= x <= 1e+09"}},
    {"above", "[bearing]\nclearance = 0.0123\n", RBS_EINVAL, 2, {"bearing.clearance", "out of range", "0 < x <= 0.01"}},
    {"above (seal m0 > 0)", "[seal]\nm0 = 0.1\n", RBS_EINVAL, 2, {"seal.m0", "out of range", "-1 <= x <= 0"}},
    {"1 + z <= 0 (traditional z = -1)", "[traditional]\nz = -1\n", RBS_EINVAL, 2, {"traditional.z", "-1 < x", NULL}},
    {"traditional v_z = 0", "[traditional]\nv_z = 0\n", RBS_EINVAL, 2, {"traditional.v_z", "0 < x", NULL}},
    {"above (gravity)", "[rotor]\ng = 238.5\n", RBS_EINVAL, 2, {"rotor.g", "0 <= x <= 100", NULL}},
    {"tolerance above 1e-3", "[sweep]\ntolerance = 0.002385\n", RBS_EINVAL, 2, {"sweep.tolerance", "0 < x <= 0.001", NULL}},
    {"revolutions not whole", "[sweep]\nrevolutions = 300.5\n", RBS_EINVAL, 2, {"sweep.revolutions", "whole", "20 <= x <= 100000"}},
    {"revolutions too many", "[sweep]\nrevolutions = 238500\n", RBS_EINVAL, 2, {"sweep.revolutions", "20 <= x <= 100000", NULL}},
    {"revolutions negative", "[sweep]\nrevolutions = -450\n", RBS_EINVAL, 2, {"sweep.revolutions", "20 <= x", NULL}},
    {"revolutions = 2 (below the kept-window minimum)", "[sweep]\nrevolutions = 2\ntransient = 1\n", RBS_EINVAL, 2,
     {"sweep.revolutions", "20 <= x", NULL}},
    {"kept window 19 < 20", "[sweep]\nrevolutions = 20\ntransient = 1\n", RBS_EINVAL, 3,
     {"keeps 19 revolutions", "at least 20", "0.4x"}},
    {"kept window 15: the reason names the classifier", "[sweep]\ntransient = 15\nrevolutions = 30\n", RBS_EINVAL, 2,
     {"revolutions - transient >= 20", "16 Poincare points", "period-8"}},
    {"unknown speed unit", "[sweep]\nstart = 100\nstop = 6000 rps\n", RBS_EINVAL, 3, {"sweep.stop", "rps", "rad/s, rpm"}},
    {"unknown unit on a step", "[sweep]\nstep = 10 Hz\n", RBS_EINVAL, 2, {"sweep.step", "\"Hz\"", "allowed units"}},
    {"speed unit without a number", "[sweep]\nstart = rpm\n", RBS_EINVAL, 2, {"sweep.start", "not a finite number", NULL}},
    {"speed in rpm out of range", "[sweep]\nstop = 2e6 rpm\n", RBS_EINVAL, 2, {"sweep.stop", "209440 rad/s", "0 < x <= 100000"}},
    {"report speed with an unknown unit", "[report]\nspeeds = 300, 3000 rps\n", RBS_EINVAL, 2, {"report.speeds", "rps", "rad/s, rpm"}},
    {"report speed in rpm outside the sweep", "[sweep]\nstop = 1000\n[report]\nspeeds = 12000 rpm\n", RBS_EINVAL, 4,
     {"report.speeds", "1256.6", "outside"}},
    {"operating: min above rated", "[operating]\nrated_speed = 5800 rpm\nmin_speed = 5900 rpm\nmax_speed = 6000 rpm\n", RBS_EINVAL, 3,
     {"operating.min_speed", "must be <= operating.rated_speed", "allowed min_speed <= rated_speed <= max_speed <= trip_speed"}},
    {"operating: rated above max", "[operating]\nmin_speed = 400\nrated_speed = 700\nmax_speed = 650\n", RBS_EINVAL, 4,
     {"operating.rated_speed = 700 rad/s", "operating.max_speed = 650", "allowed"}},
    {"operating: trip below max", "[operating]\nmin_speed = 400\nrated_speed = 500\nmax_speed = 650\ntrip_speed = 640\n", RBS_EINVAL, 5,
     {"operating.max_speed", "operating.trip_speed = 640", "allowed"}},
    {"operating: trip above the sweep", "[sweep]\nstop = 650\n[report]\nspeeds = 300\n[operating]\nmin_speed = 400\nrated_speed = 500\nmax_speed = 600\n"
     "trip_speed = 6300 rpm\n", RBS_EINVAL, 9, {"operating.trip_speed", "659.734", "outside the sweep 90 .. 650 rad/s"}},
    {"operating: min below the sweep", "[sweep]\nstart = 100\n[operating]\nmin_speed = 900 rpm\nrated_speed = 500\nmax_speed = 600\n",
     RBS_EINVAL, 4, {"operating.min_speed", "94.2478", "sweep.start <= speed <= sweep.stop"}},
    {"operating: max_speed missing", "[operating]\nrated_speed = 500\nmin_speed = 400\n", RBS_EINVAL, 2,
     {"operating.max_speed is missing", "trip_speed defaults to max_speed", NULL}},
    {"operating: unknown key", "[operating]\nrated = 500\n", RBS_EINVAL, 2, {"rated", "rated_speed", "trip_speed"}},
    {"operating: zero speed", "[operating]\nmin_speed = 0 rpm\n", RBS_EINVAL, 2, {"operating.min_speed", "0 < x", NULL}},
    {"criteria: unknown stability_speeds", "[criteria]\nstability_speeds = max\n", RBS_EINVAL, 2,
     {"criteria.stability_speeds", "max", "range, mcs, trip"}},
    {"criteria: negative min_orbit_decrement", "[criteria]\nmin_orbit_decrement = -0.05\n", RBS_EINVAL, 2,
     {"criteria.min_orbit_decrement", "0", NULL}},
    {"criteria: bare number as a margin", "[criteria]\nseparation_margin = 15\n", RBS_EINVAL, 2,
     {"criteria.separation_margin", "api684", "15 %"}},
    {"criteria: margin above 100 %", "[criteria]\nseparation_margin = 150 %\n", RBS_EINVAL, 2,
     {"criteria.separation_margin", "0 % <= x <= 100 %", NULL}},
    {"criteria: af_critically_damped at 1.5", "[criteria]\naf_critically_damped = 1.5\n", RBS_EINVAL, 2,
     {"criteria.af_critically_damped", "1.5 < x <= 100", NULL}},
    {"criteria: amplitude ratio above 1", "[criteria]\nmax_amplitude_ratio = 1.25\n", RBS_EINVAL, 2,
     {"criteria.max_amplitude_ratio", "0 < x <= 1", NULL}},
    {"criteria: negative log decrement", "[criteria]\nmin_log_decrement = -0.05\n", RBS_EINVAL, 2,
     {"criteria.min_log_decrement", "0 <= x <= 10", NULL}},
    {"unknown section lists the new ones", "[operation]\nrated_speed = 5\n", RBS_EINVAL, 2, {"operating", "criteria", "report"}},
    {"transient >= revolutions", "[sweep]\nrevolutions = 120\ntransient = 120\n", RBS_EINVAL, 3,
     {"sweep.transient", "sweep.revolutions", "120"}},
    {"transient > revolutions (transient default)", "[sweep]\nrevolutions = 250\n", RBS_EINVAL, 2,
     {"sweep.transient", "< sweep.revolutions", NULL}},
    {"stop < start", "[sweep]\nstart = 500\nstop = 400\n", RBS_EINVAL, 3, {"sweep.stop", "sweep.start", ">="}},
    {"start above the default stop", "[sweep]\nstart = 1600\n", RBS_EINVAL, 2, {"sweep.stop", "sweep.start", NULL}},
    {"report speed outside the sweep", "[sweep]\nstart = 90\n[report]\nspeeds = 300, 2385\n", RBS_EINVAL, 4,
     {"report.speeds", "2385", "outside"}},
    {"report speed below the sweep", "[sweep]\nstart = 400\nstop = 1400\n[report]\nspeeds = 399.9\n", RBS_EINVAL, 5,
     {"report.speeds", "399.9", "400"}},
    {"report speed not a number", "[report]\nspeeds = 300, fast\n", RBS_EINVAL, 2, {"report.speeds", "fast", "allowed"}},
    {"report speed negative", "[report]\nspeeds = 300, -5\n", RBS_EINVAL, 2, {"report.speeds", "-5", "0 < x"}},
    {"report speeds with an empty entry", "[report]\nspeeds = 300,,400\n", RBS_EINVAL, 2, {"report.speeds", "not a speed", NULL}},
    {"hexadecimal number", "[rotor]\nm1 = 23\nk1 = 0x1p19\n", RBS_EINVAL, 3, {"rotor.k1", "0x1p19", "hexadecimal"}},
    /* the number rule of the samples CSV too (rbs/number.h): underflow said as such (overflow above), a
     * subnormal is a finite number (test_parse_good) */
    {"underflowing number", "[rotor]\ne1 = 1e-400\n", RBS_EINVAL, 2, {"rotor.e1", "underflows", "0 <= x"}},
    {"hexadecimal speed", "[sweep]\nstart = 0x10\n", RBS_EINVAL, 2, {"sweep.start", "hexadecimal", NULL}},
    {"infinity spelled out", "[rotor]\nm2 = infinity\n", RBS_EINVAL, 2, {"rotor.m2", "finite number", NULL}},
    {"bad mode", "[sweep]\nmode = runup\n", RBS_EINVAL, 2, {"sweep.mode", "runup", "continuation"}},
    {"bad kernel", "[vp]\nkernel = gaussian\n", RBS_EINVAL, 2, {"vp.kernel", "gaussian", "thin-plate"}},
    {"bad e_formula", "[seal]\ne_formula = Childs\n", RBS_EINVAL, 2, {"seal.e_formula", "Childs", "childs, paper"}},
    {"bad template", "[report]\ntemplate = fancy\n", RBS_EINVAL, 2, {"report.template", "fancy", "design-review"}},
    {"bad name", "[variant]\nname = my pump\n", RBS_EINVAL, 2, {"variant.name", "letters", NULL}},
    {"name starting with a dot", "[variant]\nname = .hidden\n", RBS_EINVAL, 2, {"variant.name", NULL, NULL}},
    {"empty samples path", "[vp]\nsamples =\n", RBS_EINVAL, 2, {"vp.samples", NULL, NULL}},
    {"syntax: no '='", "[rotor]\nm1 23\n", RBS_EPARSE, 2, {"syntax", NULL, NULL}},
    {"syntax: unclosed section", "; comment\n[rotor\nm1 = 23\n", RBS_EPARSE, 2, {"syntax", NULL, NULL}},
    {"line numbers count comments and blank lines", "; c\n\n# c\n[rotor]\n\nm1 = -1\n", RBS_EINVAL, 6, {"rotor.m1", NULL, NULL}},
    {"CRLF line endings", "[rotor]\r\nm1 = 23\r\nm2 = -8\r\n", RBS_EINVAL, 3, {"rotor.m2", "0 < x", NULL}},
};

/* 1. Every error path of rbs_variant_parse. */
static int parse_variant(const char *text, size_t len, const char *name, rbs_error *err, void *ctx)
{
    (void)ctx;
    rbs_variant v;
    rbs_error_clear(err);
    const int st = rbs_variant_parse(&v, text, len, name, err);
    rbs_variant_release(&v); /* harmless after a failed parse */
    return st;
}

static void test_parse_errors(void **st)
{
    (void)st;
    test_each_refusal(BAD, sizeof BAD / sizeof BAD[0], "dir/t-2385.ini", parse_variant, NULL);
}

/* 2. Binary content and over-long lines are refused, not misparsed. */
static void test_binary_and_long_lines(void **st)
{
    (void)st;
    rbs_variant v;
    rbs_error err;
    const char bin[] = "[rotor]\nm1 = 2\0\x01\x02garbage\n";
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, bin, sizeof bin - 1, "b.ini", &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "b.ini"));
    assert_non_null(strstr(err.msg, "binary"));
    /* a 1200-character line whose inline comment holds text that looks like a key: the comment is dropped,
     * never split off and parsed as a line of its own */
    char buf[2048];
    char tail[1200];
    memset(tail, ' ', sizeof tail);
    snprintf(tail + 1000, 200, "m2 = 7");
    snprintf(buf, sizeof buf, "[rotor]\nm1 = 23 ;%s\n", tail);
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, buf, strlen(buf), "long.ini", &err) != RBS_OK)
        fail_msg("a 1200-character line with an inline comment was refused: %s", err.msg);
    assert_true(v.model.rotor.m1 == 23.0 && v.model.rotor.m2 == 8.0);
}

/* 2b. Lines up to RBS_VARIANT_MAX_LINE characters: comments, values and inline comments; longer lines are an
 * error at their line. Line numbers stay those of the file. */
static void test_long_lines(void **st)
{
    (void)st;
    rbs_variant v;
    rbs_error err;
    const size_t big = 20000;
    char *buf = malloc(big), *pad = malloc(big);
    assert_non_null(buf);
    assert_non_null(pad);
    /* a 4000-character comment line, then an error on line 4: the line is counted once */
    memset(pad, 'c', 3999);
    pad[3999] = '\0';
    snprintf(buf, big, "[rotor]\n;%s\nm1 = 23.85\nm2 = -7\n", pad);
    assert_int_equal(strlen(buf), 8 + 4001 + 11 + 8);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "c.ini", &err), RBS_EINVAL);
    if (!test_names_line(err.msg, "c.ini", 4) || !strstr(err.msg, "rotor.m2"))
        fail_msg("after a 4000-character comment: %s", err.msg);
    /* the same comment with '#', indented, and CRLF: accepted */
    snprintf(buf, big, "[rotor]\r\n   #%s\r\nm1 = 23.85\r\n", pad);
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, buf, strlen(buf), "c.ini", &err) != RBS_OK)
        fail_msg("indented 4000-character # comment refused: %s", err.msg);
    assert_true(v.model.rotor.m1 == 23.85);
    /* a value of 3500 characters: 30 report speeds padded with spaces (the value is kept aside for inih) */
    {
        size_t o = (size_t)snprintf(buf, big, "[report]\nspeeds = ");
        for (int i = 0; i < 30; i++)
            o += (size_t)snprintf(buf + o, big - o, "%s%*s%.1f rpm", i ? "," : "", 110, "", 1000.0 + 371.0 * i);
        o += (size_t)snprintf(buf + o, big - o, " ; and a comment\n[rotor]\nm1 = 31.7\n");
        assert_true(o > 3400 && o < 4096 + 30);
        rbs_error_clear(&err);
        if (rbs_variant_parse(&v, buf, strlen(buf), "s.ini", &err) != RBS_OK)
            fail_msg("a 3500-character report.speeds line refused: %s", err.msg);
        assert_int_equal(v.n_report_speeds, 30);
        for (int i = 0; i < 30; i++)
            assert_true(v.report_speeds[i] == (1000.0 + 371.0 * i) * 2.0 * M_PI / 60.0);
        assert_true(v.model.rotor.m1 == 31.7);
    }
    /* a long value that is wrong names its line and key */
    memset(pad, ' ', 3000);
    pad[3000] = '\0';
    snprintf(buf, big, "[rotor]\nm1 = 23\nk1 = %sstiff ; %s\n", pad, pad);
    assert_true(strlen(buf) > 4096); /* the line with its comment: 6042 characters... */
    rbs_error_clear(&err);
    {
        const int s = rbs_variant_parse(&v, buf, strlen(buf), "k.ini", &err);
        assert_int_equal(s, RBS_EINVAL);
        if (!test_names_line(err.msg, "k.ini", 3))
            fail_msg("over-long line 3: %s", err.msg);
        assert_non_null(strstr(err.msg, "too long"));
    }
    snprintf(buf, big, "[rotor]\nm1 = 23\nk1 = %sstiff\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "k.ini", &err), RBS_EINVAL);
    if (!test_names_line(err.msg, "k.ini", 3) || !strstr(err.msg, "rotor.k1") || !strstr(err.msg, "stiff"))
        fail_msg("long bad value: %s", err.msg);
    /* a long inline comment after a value: the value counts */
    snprintf(buf, big, "[rotor]\nk2 = 0.6137e6 ;%s\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "k.ini", &err), RBS_OK);
    assert_true(v.model.rotor.k2 == 0.6137e6);
    /* a section header with a long inline comment opens its section */
    snprintf(buf, big, "[seal] ;%s\nlength = 7.31e-3\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "h.ini", &err), RBS_OK);
    assert_true(v.model.seal.length == 7.31e-3);
    /* an indented long line after a key is inih's continuation of that key: refused as given twice */
    snprintf(buf, big, "[rotor]\nm1 = 23\n   m2 = 7 ;%s\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "i.ini", &err), RBS_EINVAL);
    assert_true(test_names_line(err.msg, "i.ini", 3) && strstr(err.msg, "rotor.m1") && strstr(err.msg, "twice"));
    /* a 5000-character line: an error naming the line, its length and the limit */
    memset(pad, ';', 5000);
    pad[5000] = '\0';
    snprintf(buf, big, "[rotor]\nm1 = 23\n%s\nm2 = 7\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "l.ini", &err), RBS_EINVAL);
    if (!test_names_line(err.msg, "l.ini", 3) || !strstr(err.msg, "5000 characters") || !strstr(err.msg, "4096"))
        fail_msg("5000-character line: %s", err.msg);
    /* exactly 4096 characters is allowed, 4097 is not */
    memset(pad, '#', 4096);
    pad[4096] = '\0';
    snprintf(buf, big, "%s\n", pad);
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, buf, strlen(buf), "e.ini", &err) != RBS_OK)
        fail_msg("a 4096-character comment refused: %s", err.msg);
    snprintf(buf, big, "#%s\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "e.ini", &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "4097 characters"));
    /* a description longer than the 511 characters it can hold is an error, not cut silently */
    memset(pad, 'd', 600);
    pad[600] = '\0';
    snprintf(buf, big, "[variant]\ndescription = %s\n", pad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, buf, strlen(buf), "d.ini", &err), RBS_EINVAL);
    assert_true(test_names_line(err.msg, "d.ini", 2) && strstr(err.msg, "variant.description") && strstr(err.msg, "511"));
    free(buf);
    free(pad);
}

/* 2c. Speed units, [operating] and [criteria]. */
static void test_units_operating_criteria(void **st)
{
    (void)st;
    rbs_variant v;
    rbs_error err;
    const char *text = "[sweep]\nstart = 900 rpm\nstop = 1500 RAD/S\nstep = 95.493 rpm\n"
                       "[report]\nspeeds = 6000 rpm, 628.3 rad/s,700\n"
                       "[operating]\nrated_speed = 5800 rpm\nmin_speed = 4500 rpm\nmax_speed = 6000 rpm\n";
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, text, strlen(text), "u.ini", &err) != RBS_OK)
        fail_msg("units refused: %s", err.msg);
    /* 6000 rpm = 6000 · 2π / 60 rad/s, to the last bit of that expression */
    assert_true(v.report_speeds[0] == 6000.0 * 2.0 * M_PI / 60.0);
    assert_true(fabs(v.report_speeds[0] - 628.3185307179587) < 1e-12);
    assert_true(v.report_speeds[1] == 628.3 && v.report_speeds[2] == 700.0);
    assert_true(v.sweep.start == 900.0 * 2.0 * M_PI / 60.0 && v.sweep.stop == 1500.0);
    assert_true(v.sweep.step == 95.493 * 2.0 * M_PI / 60.0);
    assert_int_equal(v.operating.given, 1);
    assert_true(v.operating.rated == 5800.0 * 2.0 * M_PI / 60.0 && v.operating.min == 4500.0 * 2.0 * M_PI / 60.0);
    assert_true(v.operating.max == 6000.0 * 2.0 * M_PI / 60.0);
    assert_true(v.operating.trip == v.operating.max); /* trip defaults to max */
    /* criteria defaults */
    assert_true(v.criteria.min_log_decrement == 0.1 && v.criteria.af_critically_damped == 2.5);
    assert_int_equal(v.criteria.sm_mode, RBS_SM_API684);
    assert_true(v.criteria.max_amplitude_ratio == 0.35 && v.criteria.nonlinear_margin == 0.0);
    assert_true(v.criteria.stability_speeds == RBS_STAB_RANGE && v.criteria.min_orbit_decrement == 0.1);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, "[criteria]\nstability_speeds = mcs\nmin_orbit_decrement = 0.137\n", 62,
                                       "s.ini", &err), RBS_OK);
    assert_true(v.criteria.stability_speeds == RBS_STAB_MCS && v.criteria.min_orbit_decrement == 0.137);
    /* no [operating]: valid, recorded as "no operating range" */
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, "[rotor]\nm1 = 23\n", 16, "n.ini", &err), RBS_OK);
    assert_int_equal(v.operating.given, 0);
    assert_true(isnan(v.operating.rated) && isnan(v.operating.trip));
    /* criteria given: a fixed margin with and without a space, api684 in capitals */
    const char *c1 = "[criteria]\nmin_log_decrement = 0.237\naf_critically_damped = 3.15\nseparation_margin = 17.5 %\n"
                     "max_amplitude_ratio = 0.285\nnonlinear_margin = 0.0625\n";
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, c1, strlen(c1), "c.ini", &err) != RBS_OK)
        fail_msg("criteria refused: %s", err.msg);
    assert_true(v.criteria.min_log_decrement == 0.237 && v.criteria.af_critically_damped == 3.15);
    assert_int_equal(v.criteria.sm_mode, RBS_SM_FIXED);
    assert_true(fabs(v.criteria.sm_fixed - 0.175) < 1e-15);
    assert_true(v.criteria.max_amplitude_ratio == 0.285 && v.criteria.nonlinear_margin == 0.0625);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, "[criteria]\nseparation_margin = 12%\n", 34, "c.ini", &err), RBS_OK);
    assert_true(v.criteria.sm_mode == RBS_SM_FIXED && fabs(v.criteria.sm_fixed - 0.12) < 1e-15);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, "[criteria]\nseparation_margin = API684\n", 37, "c.ini", &err), RBS_OK);
    assert_int_equal(v.criteria.sm_mode, RBS_SM_API684);
    /* a fixed-speed machine: all four equal */
    const char *fx = "[operating]\nrated_speed = 2980 rpm\nmin_speed = 2980 rpm\nmax_speed = 2980 rpm\ntrip_speed = 2980 rpm\n";
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, fx, strlen(fx), "f.ini", &err), RBS_OK);
    assert_true(v.operating.min == v.operating.trip && v.operating.rated == 2980.0 * 2.0 * M_PI / 60.0);
    /* the speed parser for command-line options */
    double w = 0;
    assert_int_equal(rbs_variant_parse_speed(" 6000 rpm ", &w), RBS_OK);
    assert_true(w == 6000.0 * 2.0 * M_PI / 60.0);
    assert_int_equal(rbs_variant_parse_speed("317.3", &w), RBS_OK);
    assert_true(w == 317.3);
    assert_int_equal(rbs_variant_parse_speed("6000 rps", &w), RBS_EINVAL);
    assert_int_equal(rbs_variant_parse_speed("fast", &w), RBS_EPARSE);
    /* the window check for settings from the command line */
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_window(40, 20, "--revolutions/--transient", &err), RBS_OK);
    assert_int_equal(rbs_variant_check_window(2, 1, "--revolutions/--transient", &err), RBS_EINVAL);
    assert_true(strstr(err.msg, "--revolutions/--transient") && strstr(err.msg, "keeps 1 revolutions"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_window(10, 10, "x", &err), RBS_EINVAL);
}

/* 3. A good file: values as written, the rest defaults; names and defaults. */
static void test_parse_good(void **st)
{
    (void)st;
    const char *text = "; a test variant\n"
                       "[variant]\nname = hx-2385\ndescription = A high-entropy test rotor\n"
                       "[rotor]\nm1 = 23.71 ; kg\nk2 = 0.5319e6\ne1 = 2.385e-5\ng = 9.8066\nd1 = 4.9e-321\n"
                       "[bearing]\nviscosity = 0.0197\n"
                       "[seal]\nlength = 7.31e-3\nn1 = 2.7\nn2 = -1.35\ne_formula = paper\n"
                       "[traditional]\nz = -0.1713\n"
                       "[vp]\nsamples = ../data/s.csv\nkernel = quintic\nreference_rpm = 13700\n"
                       "[sweep]\nstart = 123.4\nstop = 1234.5\nstep = 7.5\nrevolutions = 321\ntransient = 123\n"
                       "tolerance = 2.385e-9\nmode = coastdown\n"
                       "[report]\ntemplate = nightly\nspeeds = 300, 617.3,1200\n";
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, text, strlen(text), "x/y.ini", &err) != RBS_OK)
        fail_msg("good file refused: %s", err.msg);
    assert_string_equal(v.name, "hx-2385");
    assert_string_equal(v.description, "A high-entropy test rotor");
    assert_true(v.model.rotor.m1 == 23.71 && v.model.rotor.k2 == 0.5319e6 && v.model.rotor.e1 == 2.385e-5);
    assert_true(v.model.rotor.g == 9.8066);
    assert_true(v.model.rotor.d1 == 4.9e-321 && fpclassify(v.model.rotor.d1) == FP_SUBNORMAL); /* finite */
    assert_true(v.model.rotor.m2 == 8 && v.model.rotor.k1 == 0.45e6 && v.model.rotor.d3 == 100); /* defaults */
    assert_true(v.model.bearing.viscosity == 0.0197 && v.model.bearing.clearance == 0.8e-4);
    assert_true(v.model.seal.length == 7.31e-3 && v.model.seal.n1 == 2.7 && v.model.seal.n2 == -1.35);
    assert_int_equal(v.model.seal.e_formula, RBS_E_PAPER);
    assert_true(v.model.seal.radius == 0.100 && v.model.seal.clearance == 0.4e-3 && v.model.seal.m0 == -0.25);
    assert_true(v.model.trad.z == -0.1713 && v.model.trad.v_z == 5.0 && v.model.trad.tau0 == 0.35);
    assert_int_equal(v.model.kernel, RBS_RBF_QUINTIC);
    assert_true(v.model.reference_rpm == 13700);
    assert_string_equal(v.samples_path, "../data/s.csv");
    assert_true(v.sweep.start == 123.4 && v.sweep.stop == 1234.5 && v.sweep.step == 7.5);
    assert_true(v.sweep.revolutions == 321 && v.sweep.transient == 123 && v.sweep.tolerance == 2.385e-9);
    assert_int_equal(v.sweep.mode, RBS_MODE_COASTDOWN);
    assert_string_equal(v.template_name, "nightly");
    assert_int_equal(v.n_report_speeds, 3);
    assert_true(v.report_speeds[0] == 300 && v.report_speeds[1] == 617.3 && v.report_speeds[2] == 1200);
    /* an empty file: every default; the name comes from the file name */
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, "", 0, "some/dir/my-pump.ini", &err), RBS_OK);
    assert_string_equal(v.name, "my-pump");
    assert_string_equal(v.samples_path, "my-pump-samples.csv");
    assert_true(v.sweep.start == 90 && v.sweep.stop == 1500 && v.sweep.step == 10);
    assert_true(v.sweep.revolutions == 450 && v.sweep.transient == 300 && v.sweep.tolerance == 1e-8);
    assert_int_equal(v.sweep.mode, RBS_MODE_CONTINUATION);
    assert_int_equal(v.model.kernel, RBS_RBF_CUBIC);
    assert_int_equal(v.model.seal.e_formula, RBS_E_CHILDS);
    assert_true(v.model.seal.n1 == 3 && v.model.seal.n2 == 2);
    assert_string_equal(v.template_name, "design-review");
    assert_int_equal(v.n_report_speeds, 5);
    /* boundary values that are allowed */
    const char *edge = "[rotor]\nd1 = 0\ng = 0\n[bearing]\nclearance = 0.01\n[seal]\nm0 = -1\nn1 = -10\n"
                       "[traditional]\nz = -0.999\n[sweep]\nrevolutions = 21\ntransient = 1\nstart = 300\nstop = 300\n"
                       "[report]\nspeeds = 300\n";
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, edge, strlen(edge), "edge.ini", &err) != RBS_OK)
        fail_msg("boundary values refused: %s", err.msg);
    /* modes and their names */
    for (int m = 0; m < 3; m++)
        assert_int_equal(rbs_mode_parse(rbs_mode_name(m)), m);
    assert_int_equal(rbs_mode_parse("run-up"), -1);
}

/* 4. The key reference lists every key with its range. */
static void test_key_reference(void **st)
{
    (void)st;
    const size_t n = rbs_variant_key_reference(NULL, 0);
    assert_true(n > 1000);
    char *buf = malloc(n + 1);
    assert_non_null(buf);
    assert_int_equal(rbs_variant_key_reference(buf, n + 1), n);
    assert_int_equal(strlen(buf), n);
    const char *keys[] = {"| [rotor] | m1 | kg |", "| [seal] | e_formula |", "| [vp] | kernel |", "| [sweep] | tolerance |",
                          "| [report] | speeds |", "0 < x <= 100000", "| [traditional] | z |",
                          "| [operating] | trip_speed | rad/s or rpm | max_speed |", "| [criteria] | separation_margin |  | api684 |",
                          "| [criteria] | min_log_decrement | - | 0.1 |", "| [sweep] | start | rad/s or rpm |"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (!strstr(buf, keys[i]))
            fail_msg("key reference lacks \"%s\"", keys[i]);
    /* truncated output stays a terminated prefix */
    char small[64];
    assert_int_equal(rbs_variant_key_reference(small, sizeof small), n);
    assert_int_equal(strlen(small), sizeof small - 1);
    assert_memory_equal(small, buf, sizeof small - 1);
    free(buf);
}

/* ---- files ---- */
static char tmpdir[256];
static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static const char *GOOD_SAMPLES =
    "# STAND-IN, NOT CFD: test table\neps,rpm,v_z,z,tau\n"
    "0,900,5.43,0.078,0.42\n0.3,900,5.44,0.074,0.41\n0.7,900,5.5,0.06,0.38\n"
    "0,7700,5.0,0.05,0.43\n0.3,7700,5.1,0.049,0.40\n0.7,7700,5.2,0.04,0.37\n"
    "0,14500,4.6,0.03,0.44\n0.3,14500,4.7,0.029,0.41\n0.7,14500,4.8,0.02,0.36\n";

static const char *find_shipped(void)
{
    static const char *c[] = {"templates/variants/pump-default.ini", "../templates/variants/pump-default.ini",
                              "../../templates/variants/pump-default.ini"};
    for (int i = 0; i < 3; i++)
        if (access(c[i], R_OK) == 0)
            return c[i];
    return NULL;
}

static void test_load(void **st)
{
    (void)st;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/rbs-test-variant-XXXXXX");
    assert_non_null(mkdtemp(tmpdir));
    char p[512], q[512], sub[300];
    snprintf(sub, sizeof sub, "%s/sub", tmpdir);
    assert_int_equal(mkdir(sub, 0700), 0);
    rbs_variant v;
    rbs_error err;

    /* shipped variant */
    const char *shipped = find_shipped();
    assert_non_null(shipped);
    rbs_error_clear(&err);
    if (rbs_variant_load(&v, shipped, &err) != RBS_OK)
        fail_msg("%s: %s", shipped, err.msg);
    assert_string_equal(v.name, "pump-default");
    assert_true(v.samples.n == 30 && v.samples.stand_in == 1);
    assert_non_null(v.model.vp[0]);
    assert_true(v.model.seal.length == 10.0e-3 && v.model.seal.n2 == 4);
    for (int i = 0; i < 3; i++)
        assert_true(isfinite(v.model.loo_rms[i]) && v.model.loo_max[i] >= v.model.loo_rms[i]);
    assert_non_null(strstr(v.samples_path, "templates/variants/pump-default-samples.csv"));
    /* its operating range: 4500 / 5800 / 6000 / 6300 rpm, inside the sweep 90 .. 1500 rad/s */
    assert_int_equal(v.operating.given, 1);
    assert_true(v.operating.min == 4500.0 * 2.0 * M_PI / 60.0 && v.operating.rated == 5800.0 * 2.0 * M_PI / 60.0);
    assert_true(v.operating.max == 6000.0 * 2.0 * M_PI / 60.0 && v.operating.trip == 6300.0 * 2.0 * M_PI / 60.0);
    assert_true(fabs(v.operating.trip - 659.734) < 1e-3 && v.operating.trip <= v.sweep.stop);
    rbs_variant_release(&v);
    /* the other shipped variants: pump-short-bearing 5500 / 7000 / 7200 / 7560 rpm, paper-geometry 2980 rpm */
    {
        static const struct { const char *name; double rpm[4]; } ship[2] = {
            {"pump-short-bearing", {5500, 7000, 7200, 7560}}, {"paper-geometry", {2980, 2980, 2980, 2980}}};
        for (int k = 0; k < 2; k++) {
            char path[600];
            snprintf(path, sizeof path, "%.*s%s.ini", (int)(strrchr(shipped, '/') + 1 - shipped), shipped, ship[k].name);
            rbs_error_clear(&err);
            if (rbs_variant_load(&v, path, &err) != RBS_OK)
                fail_msg("%s: %s", path, err.msg);
            const double got[4] = {v.operating.min, v.operating.rated, v.operating.max, v.operating.trip};
            assert_int_equal(v.operating.given, 1);
            for (int i = 0; i < 4; i++) {
                assert_true(got[i] == ship[k].rpm[i] * 2.0 * M_PI / 60.0);
                assert_true(got[i] >= v.sweep.start && 1.25 * got[i] <= v.sweep.stop);
            }
            rbs_variant_release(&v);
        }
    }

    /* samples relative to the INI's folder */
    snprintf(p, sizeof p, "%s/sub/a.ini", tmpdir);
    snprintf(q, sizeof q, "%s/sub/data.csv", tmpdir);
    write_file(p, "[vp]\nsamples = data.csv\n");
    write_file(q, GOOD_SAMPLES);
    rbs_error_clear(&err);
    if (rbs_variant_load(&v, p, &err) != RBS_OK)
        fail_msg("relative samples: %s", err.msg);
    assert_string_equal(v.samples_path, q);
    assert_int_equal(v.samples.n, 9);
    rbs_variant_release(&v);

    /* missing samples file: names the INI, the samples path and the reason */
    write_file(p, "[variant]\nname = miss\n[vp]\nsamples = nowhere-2385.csv\n");
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_load(&v, p, &err), RBS_EIO);
    assert_non_null(strstr(err.msg, p));
    assert_non_null(strstr(err.msg, "nowhere-2385.csv"));
    assert_non_null(strstr(err.msg, "No such file"));
    /* without an error context the status is the same (rbs_error_prefix(NULL, st, ...) keeps it) */
    assert_int_equal(rbs_variant_load(&v, p, NULL), RBS_EIO);
    /* the default samples name (<name>-samples.csv) when [vp] samples is not given */
    write_file(p, "[variant]\nname = dflt\n");
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_load(&v, p, &err), RBS_EIO);
    assert_non_null(strstr(err.msg, "sub/dflt-samples.csv"));

    /* a bad row in the samples: names the samples file and its line */
    write_file(p, "[vp]\nsamples = data.csv\n");
    write_file(q, "eps,rpm,v_z,z,tau\n0,900,5,0.1,0.4\n0.1,900,5,-1.5,0.4\n");
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_load(&v, p, &err), RBS_EINVAL);
    {
        char want[600];
        snprintf(want, sizeof want, "%s:3:", q);
        if (!strstr(err.msg, want) || !strstr(err.msg, "z"))
            fail_msg("bad samples row: \"%s\" does not name %s", err.msg, want);
    }
    /* samples that make a singular RBF system (all at one eps): the samples file is named */
    write_file(q, "eps,rpm,v_z,z,tau\n0.3,900,5,0.1,0.4\n0.3,2385,5,0.1,0.4\n0.3,4300,5,0.1,0.4\n"
                  "0.3,7700,5,0.1,0.4\n0.3,11100,5,0.1,0.4\n0.3,14500,5,0.1,0.4\n0.3,13000,5,0.1,0.4\n");
    rbs_error_clear(&err);
    const int s = rbs_variant_load(&v, p, &err);
    if (s == RBS_OK)
        fail_msg("samples at a single eps (collinear) were accepted");
    assert_non_null(strstr(err.msg, "data.csv"));
    assert_non_null(strstr(err.msg, "singular"));

    /* a variant error inside a file names file:line */
    write_file(p, "[variant]\nname = bad\n\n[rotor]\nm1 = -23.85\n");
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_load(&v, p, &err), RBS_EINVAL);
    if (!test_names_line(err.msg, p, 5))
        fail_msg("load: \"%s\" does not start with %s:5:", err.msg, p);

    /* missing INI, a folder instead of a file */
    snprintf(q, sizeof q, "%s/none-2385.ini", tmpdir);
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_load(&v, q, &err), RBS_EIO);
    assert_non_null(strstr(err.msg, q));
    rbs_error_clear(&err);
    int sd = rbs_variant_load(&v, sub, &err);
    assert_true(sd != RBS_OK);
    assert_non_null(strstr(err.msg, sub));

    /* clean up */
    snprintf(q, sizeof q, "%s/sub/data.csv", tmpdir);
    unlink(q);
    unlink(p);
    rmdir(sub);
    rmdir(tmpdir);
}

/* Review cases (doc/method.md §8.1): [case NAME] sections override the variant's keys ("2x" scales); every
 * override is checked like the key itself, errors name file:line; [report] cases = api610 makes the standard
 * matrix. */
#define CASE_BASE "[seal]\nclearance = 0.385e-3\n[bearing]\nclearance = 0.85e-4\nviscosity = 0.0185\n"

static void test_cases_apply(void **state)
{
    (void)state;
    const char *text = CASE_BASE "[case worn]   ; API 610: 2x as-new\nseal.clearance = 2x\n"
                                 "[ case  bearing-max ]\nbearing.clearance = 1.2x\nbearing.viscosity = 0.6 x\n"
                                 "[case hot]\nbearing.viscosity = 0.0105\nsweep.revolutions = 2x\n[case plain]\n";
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    if (rbs_variant_parse(&v, text, strlen(text), "c.ini", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_int_equal(v.n_cases, 4);
    assert_string_equal(v.cases[0].name, "worn");
    assert_int_equal(v.cases[0].line, 6);
    assert_string_equal(v.cases[1].name, "bearing-max");
    assert_string_equal(v.cases[3].name, "plain");
    assert_int_equal(v.cases[3].n, 0);
    assert_string_equal(v.case_name, "");
    /* the variant as written is untouched by its cases */
    assert_true(v.model.seal.clearance == 0.385e-3);
    assert_true(v.model.bearing.viscosity == 0.0185);
    assert_int_equal(rbs_variant_parse_case(&v, text, strlen(text), "c.ini", "worn", &err), RBS_OK);
    assert_string_equal(v.case_name, "worn");
    assert_true(v.model.seal.clearance == 2.0 * 0.385e-3);
    assert_true(v.model.bearing.clearance == 0.85e-4);
    assert_int_equal(rbs_variant_parse_case(&v, text, strlen(text), "c.ini", "bearing-max", &err), RBS_OK);
    assert_true(v.model.bearing.clearance == 1.2 * 0.85e-4);
    assert_true(v.model.bearing.viscosity == 0.6 * 0.0185);
    assert_true(v.model.seal.clearance == 0.385e-3);
    assert_int_equal(rbs_variant_parse_case(&v, text, strlen(text), "c.ini", "hot", &err), RBS_OK);
    assert_true(v.model.bearing.viscosity == 0.0105);
    assert_int_equal(v.sweep.revolutions, 900);
    assert_int_equal(rbs_variant_case_index(&v, "hot"), 2);
    assert_int_equal(rbs_variant_case_index(&v, "cold"), -1);
    /* an unknown case names the ones there are */
    assert_int_equal(rbs_variant_parse_case(&v, text, strlen(text), "c.ini", "cold", &err), RBS_EINVAL);
    assert_contains(err.msg, "cold", "worn", "bearing-max");
}

static void test_cases_api610(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    const char *t1 = CASE_BASE "[report]\ncases = api610\n";
    assert_int_equal(rbs_variant_parse(&v, t1, strlen(t1), "a.ini", &err), RBS_OK);
    assert_int_equal(v.cases_rule, RBS_CASES_API610);
    static const char *const want1[] = {"as-new", "worn", "bearing-min", "bearing-max", "dry"};
    assert_int_equal(v.n_cases, 5);
    for (size_t i = 0; i < 5; i++) {
        assert_string_equal(v.cases[i].name, want1[i]);
        assert_int_equal(v.cases[i].line, 7);
        assert_int_equal(v.cases[i].standard, 1);
    }
    assert_int_equal(rbs_variant_parse_case(&v, t1, strlen(t1), "a.ini", "bearing-min", &err), RBS_OK);
    assert_true(v.model.bearing.clearance == 0.8 * 0.85e-4);
    /* stated bands and oil temperatures; the file's own worn case wins over the standard one */
    const char *t2 = CASE_BASE "clearance_min = 0.7e-4\nclearance_max = 1.05e-4\nviscosity_hot = 0.0091\n"
                               "viscosity_cold = 0.0473\n[report]\ncases = api610\n[case worn]\nseal.clearance = 2.5x\n";
    assert_int_equal(rbs_variant_parse(&v, t2, strlen(t2), "a.ini", &err), RBS_OK);
    assert_int_equal(v.n_cases, 7);
    assert_string_equal(v.cases[0].name, "worn");
    assert_int_equal(v.cases[0].standard, 0);
    static const char *const want2[] = {"worn", "as-new", "bearing-min", "bearing-max", "dry", "oil-hot", "oil-cold"};
    for (size_t i = 0; i < 7; i++)
        assert_string_equal(v.cases[i].name, want2[i]);
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "a.ini", "bearing-max", &err), RBS_OK);
    assert_true(v.model.bearing.clearance == 1.05e-4);
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "a.ini", "oil-cold", &err), RBS_OK);
    assert_true(v.model.bearing.viscosity == 0.0473);
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "a.ini", "worn", &err), RBS_OK);
    assert_true(v.model.seal.clearance == 2.5 * 0.385e-3);
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "a.ini", "dry", &err), RBS_OK);
    assert_ptr_equal(rbs_seal_params_type(&v.model.seal), &rbs_seal_type_none);
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "a.ini", "as-new", &err), RBS_OK);
    assert_ptr_equal(rbs_seal_params_type(&v.model.seal), &rbs_seal_type_muszynska);
}

static void test_cases_sensitivity(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    const char *t1 = CASE_BASE "[report]\nsensitivity = viscosity, bearing_clearance\nsensitivity_step = 0.2385\n";
    assert_int_equal(rbs_variant_parse(&v, t1, strlen(t1), "s.ini", &err), RBS_OK);
    assert_int_equal(v.n_cases, 4);
    static const char *const want[] = {"sens-viscosity-lo", "sens-viscosity-hi", "sens-bearing_clearance-lo",
                                       "sens-bearing_clearance-hi"};
    for (size_t i = 0; i < 4; i++) {
        assert_string_equal(v.cases[i].name, want[i]);
        assert_int_equal(v.cases[i].sens_sign, i % 2 ? 1 : -1);
    }
    assert_int_equal(v.cases[0].sens_input, RBS_SENS_VISCOSITY + 1);
    assert_int_equal(rbs_variant_parse_case(&v, t1, strlen(t1), "s.ini", "sens-viscosity-lo", &err), RBS_OK);
    assert_true(fabs(v.model.bearing.viscosity - (1 - 0.2385) * 0.0185) <= 1e-17);
    assert_int_equal(rbs_variant_parse_case(&v, t1, strlen(t1), "s.ini", "sens-bearing_clearance-hi", &err), RBS_OK);
    assert_true(fabs(v.model.bearing.clearance - (1 + 0.2385) * 0.85e-4) <= 1e-19);
    /* all five; the unbalance pair scales the e1 of the variant's rule (which the case's e1 replaces) */
    const char *t2 = "[rotor]\nm1 = 23\nm2 = 8\nm3 = 8\nunbalance = 4 api\n[operating]\nmin_speed = 400\n"
                     "rated_speed = 600\nmax_speed = 628.3185307179587\n[report]\nsensitivity = all\n";
    assert_int_equal(rbs_variant_parse(&v, t2, strlen(t2), "s.ini", &err), RBS_OK);
    assert_int_equal(v.n_cases, 10);
    const double e1 = 4 * 6350.0 * 39.0 / 6000.0 * 1e-6 / 23.0;
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "s.ini", "sens-unbalance-hi", &err), RBS_OK);
    assert_true(fabs(v.model.rotor.e1 - 1.15 * e1) <= 1e-12 * e1);
    assert_int_equal(v.unbalance.kind, RBS_UNBALANCE_E1);
    assert_int_equal(rbs_variant_parse_case(&v, t2, strlen(t2), "s.ini", "sens-tau0-lo", &err), RBS_OK);
    assert_true(fabs(v.model.trad.tau0 - 0.85 * 0.35) <= 1e-15);
    assert_true(fabs(v.model.rotor.e1 - e1) <= 1e-12 * e1); /* the rule as written */
    assert_string_equal(rbs_variant_sens_name(RBS_SENS_DP), "pressure_drop");
}

static const bad_case BAD_CASES[] = {
    {"unknown sensitivity input", "[report]\nsensitivity = viscosity, swirl\n", RBS_EINVAL, 2,
     {"report.sensitivity", "swirl", "bearing_clearance"}},
    {"sensitivity step 0", "[report]\nsensitivity_step = 0\n", RBS_EINVAL, 2, {"report.sensitivity_step", "0 < x <= 0.5", NULL}},
    {"case without a name", CASE_BASE "[case]\nseal.clearance = 2x\n", RBS_EINVAL, 6, {"[case NAME]", NULL, NULL}},
    {"case name with a slash", CASE_BASE "[case wo/rn]\nseal.clearance = 2x\n", RBS_EINVAL, 6, {"wo/rn", "letters", NULL}},
    {"case given twice", CASE_BASE "[case worn]\nseal.clearance = 2x\n[case worn]\n", RBS_EINVAL, 8,
     {"case worn given twice", "line 6", NULL}},
    {"unknown key in a case", CASE_BASE "[case worn]\nseal.clearence = 2x\n", RBS_EINVAL, 7,
     {"seal.clearence", "[case worn]", "section.key"}},
    {"key without its section", CASE_BASE "[case worn]\nclearance = 2x\n", RBS_EINVAL, 7, {"clearance", "section.key", NULL}},
    {"the variant name", CASE_BASE "[case worn]\nvariant.name = other\n", RBS_EINVAL, 7, {"variant.name", "except", NULL}},
    {"the sweep range", CASE_BASE "[case fast]\nsweep.start = 200\n", RBS_EINVAL, 7, {"sweep.start", "sweep range", NULL}},
    {"the case list", CASE_BASE "[case x]\nreport.cases = api610\n", RBS_EINVAL, 7, {"report.cases", NULL, NULL}},
    {"override given twice", CASE_BASE "[case worn]\nseal.clearance = 2x\nseal.clearance = 3x\n", RBS_EINVAL, 8,
     {"seal.clearance", "twice", "line 7"}},
    {"plain value out of range", CASE_BASE "[case worn]\nseal.clearance = 0.0238\n", RBS_EINVAL, 7,
     {"[case worn]", "seal.clearance", "0 < x <= 0.01"}},
    {"factor out of range", CASE_BASE "[case worn]\nseal.clearance = 30x\n", RBS_EINVAL, 7,
     {"gives 0.01155", "out of range", "0 < x <= 0.01"}},
    {"factor on a word", CASE_BASE "[case k]\nvp.kernel = 2x\n", RBS_EINVAL, 7, {"vp.kernel", "number-valued", NULL}},
    {"negative factor", CASE_BASE "[case worn]\nseal.clearance = -2x\n", RBS_EINVAL, 7, {"factor must be > 0", NULL, NULL}},
    {"not a factor, not a value", CASE_BASE "[case worn]\nseal.clearance = twice\n", RBS_EINVAL, 7,
     {"seal.clearance", "not a finite number", NULL}},
    {"a whole-number key scaled to a fraction", CASE_BASE "[case r]\nsweep.revolutions = 1.385x\n", RBS_EINVAL, 7,
     {"gives 623.25", "whole number", NULL}},
    {"a case breaks a cross-key rule", "[operating]\nmin_speed = 400\nrated_speed = 600\nmax_speed = 630\n"
     "[case slow]\noperating.max_speed = 500\n", RBS_EINVAL, 6, {"[case slow]", "operating.", "max_speed"}},
    {"bearing band inverted", CASE_BASE "clearance_min = 0.9e-4\n", RBS_EINVAL, 6, {"bearing.clearance_min", "<=", NULL}},
    {"hot oil thicker than nominal", CASE_BASE "viscosity_hot = 0.02\n", RBS_EINVAL, 6, {"bearing.viscosity_hot", NULL, NULL}},
    {"unknown matrix", "[report]\ncases = api617\n", RBS_EINVAL, 2, {"report.cases", "none, api610", NULL}},
};

static int parse_cases_bad(const char *text, size_t len, const char *name, rbs_error *err, void *ctx)
{
    (void)ctx;
    rbs_variant v;
    return rbs_variant_parse(&v, text, len, name, err);
}

static void test_cases_errors(void **state)
{
    (void)state;
    test_each_refusal(BAD_CASES, sizeof BAD_CASES / sizeof BAD_CASES[0], "bad.ini", parse_cases_bad, NULL);
}

/* The speed rules shared by the INI and the command line: ranges, and a step whose speed count would
 * overflow a whole number (1e-19 over 90..1500 rad/s: 1.4e22 speeds) refused without computing it. */
static void test_check_speeds(void **state)
{
    (void)state;
    rbs_error err = RBS_ERROR_INIT;
    rbs_sweep_settings s = {.start = 90.0, .stop = 1500.0, .step = 10.0, .revolutions = 450, .transient = 300};
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_OK);
    s.step = 1e-19;
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "--step = 1e-19 gives more than 100000 speeds"));
    s.step = 1410.0 / 100000.0; /* exactly the largest count allowed */
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_OK);
    s.step = 1410.0 / 100001.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_speeds(&s, "sweep.", &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "sweep.step ="));
    s.step = 2.385;
    s.stop = 80.0; /* below start */
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "--stop = 80"));
    s.stop = 1500.0;
    s.step = 0.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_EINVAL);
    s.step = 2e5;
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_EINVAL);
    s.step = 2.385;
    s.start = -1.0;
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_check_speeds(&s, "--", &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "--start = -1"));
    /* the INI gives the same rule with its line */
    rbs_variant v;
    const char ini[] = "[variant]\nname = t\n[sweep]\nstart = 90\nstop = 1500\nstep = 1e-19\n";
    rbs_error_clear(&err);
    assert_int_equal(rbs_variant_parse(&v, ini, sizeof ini - 1, "t.ini", &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "t.ini:6: sweep.step = 1e-19 gives more than 100000 speeds"));
    /* speeds with units, as the command line takes them */
    double w = 0.0;
    assert_int_equal(rbs_variant_parse_speed("4500rpm", &w), RBS_OK);
    assert_true(fabs(w - 4500.0 * 2.0 * M_PI / 60.0) < 1e-12);
    assert_int_equal(rbs_variant_parse_speed("4500 rpm", &w), RBS_OK);
    assert_true(fabs(w - 471.238898038469) < 1e-9);
    assert_int_equal(rbs_variant_parse_speed("523.6 rad/s", &w), RBS_OK);
    assert_true(w == 523.6);
    assert_int_equal(rbs_variant_parse_speed("4500 furlong", &w), RBS_EINVAL);
}

/* [bearing] model (rbs/bearing_model.h): the model's keys from its parameter table, stored where its table
 * says; a key of another model, a missing required key, an unknown model or choice refused with the line. */
#define TABLE_BEARING "[bearing]\nmodel = table\nfile = k-2385.csv\nspeed_unit = rpm\nclearance = 0.93e-4\n"
static const test_bad_case BAD_MODEL[] = {
    {"unknown model", "[bearing]\nmodel = tilting-pad\n", RBS_EINVAL, 2, {"bearing.model", "allowed capone, table", NULL}},
    {"a Capone key with table", TABLE_BEARING "radius = 0.03\n", RBS_EINVAL, 6,
     {"bearing.radius is not a key of [bearing] model = table", "file speed_unit clearance", NULL}},
    {"a table key with the default", "[bearing]\nclearance = 1e-4\nfile = k.csv\n", RBS_EINVAL, 3,
     {"bearing.file is not a key of [bearing] model = capone", "radius length clearance viscosity", NULL}},
    {"table without its file", "[bearing]\nmodel = table\nclearance = 1e-4\n", RBS_EINVAL, 2,
     {"model = table needs bearing.file", NULL, NULL}},
    {"bad speed unit", "[bearing]\nmodel = table\nfile = k.csv\nspeed_unit = Hz\n", RBS_EINVAL, 4,
     {"bearing.speed_unit = \"Hz\": allowed rad/s, rpm", NULL, NULL}},
    {"empty file name", "[bearing]\nmodel = table\nfile =\n", RBS_EINVAL, 3, {"bearing.file", "a file name", NULL}},
    {"a case sets a Capone key on table", TABLE_BEARING "[case c]\nbearing.viscosity = 0.02\n", RBS_EINVAL, 7,
     {"[case c]", "bearing.viscosity is not a key of [bearing] model = table", NULL}},
    {"clearance out of range", TABLE_BEARING "[case c]\nbearing.clearance = 2x\n[case d]\nbearing.clearance = 200x\n",
     RBS_EINVAL, 9, {"[case d]", "bearing.clearance", "out of range"}},
    /* a case that switches the model: its own keys must be the new model's, and its required ones given */
    {"a case switches to table without its file", "[bearing]\nviscosity = 0.0185\n[case tp]\nbearing.model = table\n",
     RBS_EINVAL, 4, {"[case tp]", "model = table needs bearing.file", NULL}},
    {"a case switches to table and sets a Capone key",
     "[bearing]\nviscosity = 0.0185\n[case tp]\nbearing.model = table\nbearing.file = k.csv\nbearing.viscosity = 0.02\n",
     RBS_EINVAL, 6, {"[case tp]", "bearing.viscosity is not a key of [bearing] model = table", NULL}},
    {"a case switches to capone and sets a table key", TABLE_BEARING "[case c]\nbearing.model = capone\nbearing.file = j.csv\n",
     RBS_EINVAL, 8, {"[case c]", "bearing.file is not a key of [bearing] model = capone", NULL}},
    {"a case with an unknown model", "[case tp]\nbearing.model = tilting-pad\n", RBS_EINVAL, 2,
     {"bearing.model", "allowed capone, table", NULL}},
};

/* A case that switches bearing.model: the variant's keys of its own model stay unused in the case, the
 * case's keys are the case model's; the variant without the case keeps its model. */
static void test_case_switches_bearing_model(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    const char *text = "[bearing]\nradius = 0.0265\nlength = 0.0213\nclearance = 0.87e-4\nviscosity = 0.0185\n"
                       "[case tilting-pad]\nbearing.model = table\nbearing.file = tp-2385.csv\nbearing.speed_unit = rpm\n"
                       "[case hot]\nbearing.viscosity = 0.6x\n";
    if (rbs_variant_parse(&v, text, strlen(text), "s.ini", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_int_equal(v.n_cases, 2);
    assert_ptr_equal(rbs_bearing_params_type(&v.model.bearing), &rbs_bearing_type_capone);
    assert_true(v.model.bearing.viscosity == 0.0185 && v.model.bearing.radius == 0.0265);
    assert_int_equal(v.bearing_table_line, 0);
    if (rbs_variant_parse_case(&v, text, strlen(text), "s.ini", "tilting-pad", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_ptr_equal(v.model.bearing.type, rbs_bearing_type_find("table"));
    assert_string_equal(v.model.bearing.text, "tp-2385.csv");
    assert_int_equal(v.model.bearing.choice[0], 1); /* rpm */
    assert_true(v.model.bearing.clearance == 0.87e-4); /* shared by both models: the variant's */
    assert_int_equal(v.bearing_table_line, 8);        /* the case's file line */
    assert_string_equal(v.case_name, "tilting-pad");
    /* the other case keeps the variant's model */
    assert_int_equal(rbs_variant_parse_case(&v, text, strlen(text), "s.ini", "hot", &err), RBS_OK);
    assert_ptr_equal(rbs_bearing_params_type(&v.model.bearing), &rbs_bearing_type_capone);
    assert_true(v.model.bearing.viscosity == 0.6 * 0.0185);
    /* and back: a table variant whose case switches to Capone's film (its file key unused there) */
    const char *back = TABLE_BEARING "[case film]\nbearing.model = capone\nbearing.viscosity = 0.0213\n";
    if (rbs_variant_parse_case(&v, back, strlen(back), "b.ini", "film", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_ptr_equal(v.model.bearing.type, &rbs_bearing_type_capone);
    assert_true(v.model.bearing.viscosity == 0.0213);
    assert_int_equal(v.bearing_table_line, 0);
}

static void test_bearing_model_keys(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    const char *text = TABLE_BEARING "[report]\ncases = api610\n";
    if (rbs_variant_parse(&v, text, strlen(text), "t.ini", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_ptr_equal(v.model.bearing.type, rbs_bearing_type_find("table"));
    assert_string_equal(v.model.bearing.text, "k-2385.csv");
    assert_int_equal(v.model.bearing.choice[0], 1); /* rpm */
    assert_true(v.model.bearing.clearance == 0.93e-4);
    assert_int_equal(v.bearing_table_line, 3);
    assert_null(v.model.bearing.data); /* parse only: nothing read */
    /* the standard bearing-min case scales the table model's clearance too */
    assert_int_equal(rbs_variant_parse_case(&v, text, strlen(text), "t.ini", "bearing-min", &err), RBS_OK);
    assert_true(v.model.bearing.clearance == 0.8 * 0.93e-4);
    /* the default model, as before */
    const char *d1 = "[bearing]\nviscosity = 0.0213\n", *d2 = "[bearing]\nmodel = capone\n";
    assert_int_equal(rbs_variant_parse(&v, d1, strlen(d1), "d.ini", &err), RBS_OK);
    assert_ptr_equal(rbs_bearing_params_type(&v.model.bearing), &rbs_bearing_type_capone);
    assert_true(v.model.bearing.viscosity == 0.0213);
    assert_int_equal(rbs_variant_parse(&v, d2, strlen(d2), "d.ini", &err), RBS_OK);
    assert_ptr_equal(v.model.bearing.type, &rbs_bearing_type_capone);
    test_each_refusal(BAD_MODEL, sizeof BAD_MODEL / sizeof BAD_MODEL[0], "m-2385.ini", parse_variant, NULL);
    /* the key reference lists every model's keys, each once */
    const size_t n = rbs_variant_key_reference(NULL, 0);
    char *buf = malloc(n + 1);
    assert_non_null(buf);
    rbs_variant_key_reference(buf, n + 1);
    assert_contains(buf, "| [bearing] | model |", "| [bearing] | file |", "| [bearing] | speed_unit |",
                    "| [bearing] | radius |", "(models capone, table)");
    const char *c = strstr(buf, "| [bearing] | clearance |");
    assert_non_null(c);
    assert_null(strstr(c + 1, "| [bearing] | clearance |"));
    free(buf);
}

static const test_bad_case BAD_SEAL_MODEL[] = {
    {"unknown seal model", "[seal]\nmodel = labyrinth\n", RBS_EINVAL, 2, {"seal.model", "allowed muszynska, none", NULL}},
    {"a muszynska key out of its table's range", "[seal]\nmodel = muszynska\nn2 = 10.5\n", RBS_EINVAL, 3,
     {"seal.n2", "out of range", "-10 <= x <= 10"}},
    {"a case with an unknown seal model", "[case c]\nseal.model = bulk-flow\n", RBS_EINVAL, 2,
     {"seal.model", "allowed muszynska, none", NULL}},
};

/* [seal] model from the seal models' registry (rbs/seal_model.h): the default, none, the model's keys from its
 * parameter table (n1, n2: muszynska's; readable, unused with none, so a case can switch a variant dry), the
 * key reference listing them with their model. */
static void test_seal_model_keys(void **state)
{
    (void)state;
    rbs_variant v;
    rbs_error err;
    rbs_error_clear(&err);
    const char *d = "[seal]\nclearance = 0.385e-3\n";
    assert_int_equal(rbs_variant_parse(&v, d, strlen(d), "d.ini", &err), RBS_OK);
    assert_ptr_equal(rbs_seal_params_type(&v.model.seal), &rbs_seal_type_muszynska);
    assert_true(v.model.seal.n1 == 3 && v.model.seal.n2 == 2);
    const char *dry = "[seal]\nmodel = none\nn1 = 2.385\n";
    if (rbs_variant_parse(&v, dry, strlen(dry), "n.ini", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_ptr_equal(v.model.seal.type, &rbs_seal_type_none);
    assert_true(v.model.seal.n1 == 2.385);
    const char *wet = "[seal]\nmodel = muszynska\nn1 = 2.7\n[case dry]\nseal.model = none\n";
    assert_int_equal(rbs_variant_parse_case(&v, wet, strlen(wet), "w.ini", "dry", &err), RBS_OK);
    assert_ptr_equal(v.model.seal.type, &rbs_seal_type_none);
    assert_int_equal(rbs_variant_parse(&v, wet, strlen(wet), "w.ini", &err), RBS_OK);
    assert_ptr_equal(v.model.seal.type, &rbs_seal_type_muszynska);
    assert_true(v.model.seal.n1 == 2.7);
    test_each_refusal(BAD_SEAL_MODEL, sizeof BAD_SEAL_MODEL / sizeof BAD_SEAL_MODEL[0], "m-2385.ini", parse_variant,
                      NULL);
    const size_t n = rbs_variant_key_reference(NULL, 0);
    char *buf = malloc(n + 1);
    assert_non_null(buf);
    rbs_variant_key_reference(buf, n + 1);
    assert_contains(buf, "| [seal] | model |", "seal model: muszynska (", ", none (no seal force",
                    "| [seal] | n1 | - | 3 | -10 <= x <= 10 | K = K0 (1-eps^2)^-n1 (model muszynska) |",
                    "| [seal] | n2 | - | 2 |");
    /* the model's keys sit where the seal's exponents always were: after m0, before e_formula */
    const char *m0 = strstr(buf, "| [seal] | m0 |"), *n1 = strstr(buf, "| [seal] | n1 |"),
               *ef = strstr(buf, "| [seal] | e_formula |");
    assert_true(m0 && n1 && ef && m0 < n1 && n1 < ef);
    assert_null(strstr(n1 + 1, "| [seal] | n1 |"));
    free(buf);
}

TEST_MAIN(
          cmocka_unit_test(test_cases_apply), cmocka_unit_test(test_bearing_model_keys), cmocka_unit_test(test_cases_api610), cmocka_unit_test(test_cases_errors),
          cmocka_unit_test(test_case_switches_bearing_model),
          cmocka_unit_test(test_seal_model_keys),
          cmocka_unit_test(test_cases_sensitivity),
          cmocka_unit_test(test_parse_errors), cmocka_unit_test(test_binary_and_long_lines),
          cmocka_unit_test(test_long_lines),   cmocka_unit_test(test_units_operating_criteria),
          cmocka_unit_test(test_parse_good),   cmocka_unit_test(test_key_reference),
          cmocka_unit_test(test_load), cmocka_unit_test(test_check_speeds))
