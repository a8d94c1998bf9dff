/* test_variant.c — the variant INI reader (SPEC §8): every error path of rbs_variant_parse and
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

#include "rbs/variant.h"

typedef struct {
    const char *what, *text;
    int status;         /* expected status */
    long line;          /* expected line in "name:LINE:" (0: no line expected) */
    const char *frag[3];/* fragments the message must contain */
} bad_case;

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
    {"overflow 1e400", "[rotor]\nk2 = 1e400\n", RBS_EINVAL, 2, {"rotor.k2", "finite", NULL}},
    {"below an open bound", "[rotor]\nm1 = -2.385\n", RBS_EINVAL, 2, {"rotor.m1", "out of range", "0 < x <= 100000"}},
    {"zero at an open bound", "[rotor]\nm3 = 0\n", RBS_EINVAL, 2, {"rotor.m3", "out of range", "0 < x"}},
    {"below a closed bound", "[rotor]\nd1 = -0.1\n", RBS_EINVAL, 2, {"rotor.d1", "out of range", "0 <= x <= 1e+09"}},
    {"above", "[bearing]\nclearance = 0.0123\n", RBS_EINVAL, 2, {"bearing.clearance", "out of range", "0 < x <= 0.01"}},
    {"above (seal m0 > 0)", "[seal]\nm0 = 0.1\n", RBS_EINVAL, 2, {"seal.m0", "out of range", "-1 <= x <= 0"}},
    {"1 + z <= 0 (traditional z = -1)", "[traditional]\nz = -1\n", RBS_EINVAL, 2, {"traditional.z", "-1 < x", NULL}},
    {"traditional v_z = 0", "[traditional]\nv_z = 0\n", RBS_EINVAL, 2, {"traditional.v_z", "0 < x", NULL}},
    {"above (gravity)", "[rotor]\ng = 238.5\n", RBS_EINVAL, 2, {"rotor.g", "0 <= x <= 100", NULL}},
    {"tolerance above 1e-3", "[sweep]\ntolerance = 0.002385\n", RBS_EINVAL, 2, {"sweep.tolerance", "0 < x <= 0.001", NULL}},
    {"revolutions not whole", "[sweep]\nrevolutions = 300.5\n", RBS_EINVAL, 2, {"sweep.revolutions", "whole", "2 <= x <= 100000"}},
    {"revolutions too many", "[sweep]\nrevolutions = 238500\n", RBS_EINVAL, 2, {"sweep.revolutions", "2 <= x <= 100000", NULL}},
    {"revolutions negative", "[sweep]\nrevolutions = -450\n", RBS_EINVAL, 2, {"sweep.revolutions", "2 <= x", NULL}},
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
    {"hexadecimal number", "[rotor]\nm1 = 23\nk1 = 0x1p19\n", RBS_EINVAL, 3, {"rotor.k1", "0x1p19", "finite number"}},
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

static int has_line(const char *msg, const char *name, long line)
{
    char want[300];
    snprintf(want, sizeof want, "%s:%ld:", name, line);
    return strncmp(msg, want, strlen(want)) == 0;
}

/* 1. Every error path of rbs_variant_parse. */
static void test_parse_errors(void **st)
{
    (void)st;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        const bad_case *c = &BAD[i];
        rbs_variant v;
        rbs_error err;
        rbs_error_clear(&err);
        const int s = rbs_variant_parse(&v, c->text, strlen(c->text), "dir/t-2385.ini", &err);
        if (s != c->status)
            fail_msg("%s: status %d (%s), expected %d", c->what, s, err.msg, c->status);
        assert_int_equal(err.status, s);
        if (c->line && !has_line(err.msg, "dir/t-2385.ini", c->line))
            fail_msg("%s: message does not start with dir/t-2385.ini:%ld: — \"%s\"", c->what, c->line, err.msg);
        for (int f = 0; f < 3; f++)
            if (c->frag[f] && !strstr(err.msg, c->frag[f]))
                fail_msg("%s: message lacks \"%s\": \"%s\"", c->what, c->frag[f], err.msg);
        rbs_variant_release(&v); /* harmless after a failed parse */
    }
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
    /* a line longer than the parser's buffer: an error at that line, never a silent split into two lines */
    char buf[2048];
    char tail[1200];
    memset(tail, ' ', sizeof tail);
    snprintf(tail + 1000, 200, "m2 = 7");
    snprintf(buf, sizeof buf, "[rotor]\nm1 = 23 ;%s\n", tail);
    rbs_error_clear(&err);
    int s = rbs_variant_parse(&v, buf, strlen(buf), "long.ini", &err);
    if (s == RBS_OK && v.model.rotor.m2 == 7.0)
        fail_msg("an over-long line was split and its tail parsed as a key");
    if (s != RBS_OK && !has_line(err.msg, "long.ini", 2))
        fail_msg("over-long line: error does not name line 2: %s", err.msg);
}

/* 3. A good file: values as written, the rest defaults; names and defaults. */
static void test_parse_good(void **st)
{
    (void)st;
    const char *text = "; a test variant\n"
                       "[variant]\nname = hx-2385\ndescription = A high-entropy test rotor\n"
                       "[rotor]\nm1 = 23.71 ; kg\nk2 = 0.5319e6\ne1 = 2.385e-5\ng = 9.8066\n"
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
                       "[traditional]\nz = -0.999\n[sweep]\nrevolutions = 2\ntransient = 1\nstart = 300\nstop = 300\n"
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
                          "| [report] | speeds |", "0 < x <= 100000", "| [traditional] | z |"};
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
    rbs_variant_release(&v);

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
    if (!has_line(err.msg, p, 5))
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_errors), cmocka_unit_test(test_binary_and_long_lines),
        cmocka_unit_test(test_parse_good),   cmocka_unit_test(test_key_reference),
        cmocka_unit_test(test_load),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
