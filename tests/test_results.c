/* test_results.c — results.json writer and reader (src/io/results.c): write -> read -> write is
 * byte-identical, NaN never becomes a number, masked timings, atomic write leaves nothing on failure,
 * and malformed or mistyped input gives an error that names the JSON path; every row of
 * RBS_SPEED_FIELDS is required by the reader and named in its messages; the CSV table has the columns
 * and number formats it had when it was written by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "testutil.h"
#include "testcriteria.h"

#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "rbs/criteria.h"
#include "rbs/hash.h"
#include "rbs/integrator.h"
#include "rbs/model.h"
#include "rbs/periodic.h"
#include "rbs/result_fields.h"
#include "rbs/results.h"
#include "rbs/sim.h"

static rbs_results *make_results(void)
{
    rbs_results *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_new(&r, &err), RBS_OK);
    snprintf(r->tool_version, sizeof r->tool_version, "0.1.0");
    snprintf(r->variant_name, sizeof r->variant_name, "unit-variant");
    snprintf(r->variant_description, sizeof r->variant_description, "Test rotor, \"quoted\", Ω ε τ");
    snprintf(r->variant_path, sizeof r->variant_path, "templates/variants/unit.ini");
    snprintf(r->samples_path, sizeof r->samples_path, "templates/variants/unit-samples.csv");
    memset(r->ini_sha256, 'a', 64);
    memset(r->samples_sha256, 'b', 64);
    snprintf(r->template_name, sizeof r->template_name, "design-review");
    r->samples_stand_in = 1;
    snprintf(r->samples_note, sizeof r->samples_note, "STAND-IN, NOT CFD");
    r->n_report_speeds = 2;
    r->report_speeds[0] = 300;
    r->report_speeds[1] = 880.5;
    r->n_params = 2;
    snprintf(r->params[0].section, sizeof r->params[0].section, "rotor");
    snprintf(r->params[0].key, sizeof r->params[0].key, "m1");
    snprintf(r->params[0].unit, sizeof r->params[0].unit, "kg");
    r->params[0].value = 23.0;
    snprintf(r->params[1].section, sizeof r->params[1].section, "seal");
    snprintf(r->params[1].key, sizeof r->params[1].key, "e_formula");
    snprintf(r->params[1].text, sizeof r->params[1].text, "childs");
    r->n_samples = 6;
    r->samples = malloc(6 * 5 * sizeof(double));
    for (int i = 0; i < 30; i++)
        r->samples[i] = 0.1 * i + 1.0 / 3.0;
    snprintf(r->kernel, sizeof r->kernel, "cubic");
    for (int k = 0; k < 3; k++) {
        r->loo_rms[k] = 1e-3 * (k + 1) / 7.0;
        r->loo_max[k] = 2e-3 * (k + 1) / 7.0;
    }
    r->seal_shaft_ratio = 0.123456789012345678;
    r->start = 90;
    r->stop = 160;
    r->step = 70;
    r->tolerance = 1e-8;
    r->revolutions = 20;
    r->transient = 10;
    snprintf(r->mode, sizeof r->mode, "continuation");
    r->spectrum_spr = 32;
    r->spectrum_order_step = 0.1;
    r->early_exit = 1;
    r->threads = 2;
    r->ranks = 1;
    r->wall_seconds = 1.25;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        assert_int_equal(rbs_results_alloc_method(r, m, 2, &err), RBS_OK);
        rbs_method_result *M = &r->methods[m];
        M->wall_seconds = 0.5 + m;
        M->cpu_seconds = 0.7 + m;
        M->rhs_evals = 123456789UL + (unsigned long)m;
        M->linear_critical = m ? NAN : 131.25; /* inside the sweep 90 .. 160 */
        M->events[RBS_EV_CRITICAL].value = 130.0 + m;
        snprintf(M->events[RBS_EV_CRITICAL].rule, 256, "largest 1x");
        snprintf(M->events[RBS_EV_CRITICAL].evidence, 512, "peak 0.5 at 130");
        snprintf(M->events[RBS_EV_BIFURCATION].reason, 256, "period-1 over the whole range");
        for (size_t i = 0; i < 2; i++) {
            rbs_speed_result *s = &M->speeds[i];
            s->speed = 90 + 70.0 * (double)i;
            s->motion = i ? RBS_MOTION_PERIODN : RBS_MOTION_PERIOD1;
            s->period = i ? 3 : 1;
            s->outcome = RBS_OUTCOME_OK;
            for (int k = 0; k < 4; k++)
                s->amplitude[k] = 0.1 / (k + 3);
            s->amplitude[3] = i ? NAN : 0.25;
            s->comp1x[0] = 0.01;
            s->comp1x[1] = 0.02;
            s->comp_half[0] = 1e-7;
            s->comp_half[1] = 2e-7;
            s->half_order[0] = 0.45;
            s->half_order[1] = 0.5;
            s->clamped_share = 0;
            s->transient_used = 9;
            s->rhs_per_rev = 210.5;
            for (int k = 0; k < 12; k++)
                s->start_state[k] = 1e-6 * k - 3.3e-5;
            s->n_poincare = 3;
            s->poincare = malloc(3 * RBS_NPC * sizeof(double));
            for (int k = 0; k < 3 * RBS_NPC; k++)
                s->poincare[k] = sin(k * 0.77) / 3.0;
            s->n_spectrum = 5;
            s->spectrum_y1 = malloc(5 * sizeof(double));
            s->spectrum_y2 = malloc(5 * sizeof(double));
            for (int k = 0; k < 5; k++) {
                s->spectrum_y1[k] = exp(-k) / 9.0;
                s->spectrum_y2[k] = k == 2 ? INFINITY : exp(-k) / 11.0;
            }
            rbs_modes *md = &M->modes[i];
            md->speed = s->speed;
            md->n = 2;
            md->wd[0] = 280.1;
            md->wd[1] = 610.7;
            md->logdec[0] = 0.3;
            md->logdec[1] = -0.01;
            md->max_re = 0.5;
            md->equilibrium[0] = 0.01;
            md->equilibrium[1] = -0.2;
            md->equilibrium[2] = 0.3;
            md->equilibrium[3] = -0.5;
        }
        assert_int_equal(rbs_results_alloc_hist(r, m, 1, &err), RBS_OK);
        rbs_history *h = &M->hist[0];
        h->speed = 90;
        h->spr = 4;
        h->rev0 = 10;
        h->n = 8;
        h->data = malloc(8 * RBS_NPC * sizeof(double));
        for (int k = 0; k < 8 * RBS_NPC; k++)
            h->data[k] = cos(k * 0.3) * 0.1;
    }
    /* a coast-down branch on the traditional method: 2 slots, 1 run (descending from the top speed) */
    r->coastdown = 1;
    rbs_method_result *T = &r->methods[RBS_METHOD_TRAD];
    assert_int_equal(rbs_results_alloc_coast(r, RBS_METHOD_TRAD, 2, &err), RBS_OK);
    assert_int_equal(T->cap_coast, 2);
    rbs_speed_result *c = &T->coast[0];
    *c = T->speeds[1];
    c->motion = RBS_MOTION_QUASI;
    c->period = 0;
    c->transient_used = 10;
    c->amplitude[3] = 0.3187;
    c->poincare = malloc(4 * RBS_NPC * sizeof(double));
    c->n_poincare = 4;
    for (int k = 0; k < 4 * RBS_NPC; k++)
        c->poincare[k] = cos(k * 1.37) / 7.0;
    c->spectrum_y1 = malloc(5 * sizeof(double));
    c->spectrum_y2 = malloc(5 * sizeof(double));
    for (int k = 0; k < 5; k++) {
        c->spectrum_y1[k] = exp(-0.5 * k) / 13.0;
        c->spectrum_y2[k] = exp(-0.25 * k) / 17.0;
    }
    T->coast[1].speed = 90.0;
    T->n_coast = 1;
    T->coastdown_return = 123.375;
    T->hysteresis_width = 36.625;
    T->coastdown_lowest = 160.0;
    return r;
}

static char *dump(const rbs_results *r, int mask)
{
    char *s = NULL;
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_results_dumps(r, mask, &s, &n, &err), RBS_OK);
    assert_int_equal(strlen(s), n);
    return s;
}

/* Dump r, parse the text back under name and dump that: the two texts must be equal byte for byte. Returns
 * the record read (caller frees); *text (when not NULL) receives the first text (caller frees). */
static rbs_results *reparse(const rbs_results *r, const char *name, char **text)
{
    char *a = dump(r, 0);
    rbs_results *q = NULL;
    rbs_error err;
    if (rbs_results_parse(&q, a, strlen(a), name, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    char *b = dump(q, 0);
    assert_string_equal(a, b);
    free(b);
    if (text)
        *text = a;
    else
        free(a);
    return q;
}

/* The dump of r as a jansson tree, to be edited (caller releases it, or hands it to parse_tree). */
static json_t *dump_tree(const rbs_results *r)
{
    char *s = dump(r, 0);
    json_error_t je;
    json_t *root = json_loads(s, 0, &je);
    assert_non_null(root);
    free(s);
    return root;
}

/* An edited tree as text (17 significant digits; takes root's reference) parsed under name: the reader's
 * status; the record read goes to *q when q is not NULL, else it is freed. */
static int parse_tree(json_t *root, const char *name, rbs_results **q, rbs_error *err)
{
    char *t = json_dumps(root, JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17));
    json_decref(root);
    assert_non_null(t);
    rbs_results *x = NULL;
    rbs_error_clear(err);
    int st = rbs_results_parse(&x, t, strlen(t), name, err);
    free(t);
    if (q)
        *q = x;
    else
        rbs_results_free(x);
    return st;
}

/* A refused parse: RBS_EPARSE, no record, a message containing expect. */
static void assert_refused(int st, rbs_results *const *q, const rbs_error *err, const char *expect)
{
    assert_int_equal(st, RBS_EPARSE);
    assert_null(*q);
    if (!strstr(err->msg, expect))
        fail_msg("message \"%s\" does not contain \"%s\"", err->msg, expect);
}

/* Parse the dump of the fixture r (freed here) with its first `from` replaced by `to`, under name: refused
 * with a message containing expect. */
static void expect_subst_error(rbs_results *r, const char *name, const char *from, const char *to, const char *expect)
{
    char *s = dump(r, 0);
    rbs_results_free(r);
    char *t = test_subst(s, from, to);
    free(s);
    rbs_results *q = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    assert_refused(rbs_results_parse(&q, t, strlen(t), name, &err), &q, &err, expect);
    free(t);
}

static void test_roundtrip_bytes(void **state)
{
    (void)state;
    char dir[] = "/tmp/rbs_test_results.XXXXXX";
    assert_non_null(mkdtemp(dir));
    /* two folders, the same file names: results.json records its sidecar's name */
    char d1[256], d2[256], p1[300], p2[300], b1[300], b2[300];
    snprintf(d1, sizeof d1, "%s/a", dir);
    snprintf(d2, sizeof d2, "%s/b", dir);
    assert_int_equal(mkdir(d1, 0755), 0);
    assert_int_equal(mkdir(d2, 0755), 0);
    snprintf(p1, sizeof p1, "%s/results.json", d1);
    snprintf(p2, sizeof p2, "%s/results.json", d2);
    snprintf(b1, sizeof b1, "%s/results.bin", d1);
    snprintf(b2, sizeof b2, "%s/results.bin", d2);
    rbs_results *r = make_results();
    rbs_error err;
    assert_int_equal(rbs_results_write(r, p1, 0, &err), RBS_OK);
    rbs_results *q = NULL;
    int st = rbs_results_read(&q, p1, &err);
    if (st != RBS_OK)
        fail_msg("%s", err.msg);
    assert_int_equal(rbs_results_write(q, p2, 0, &err), RBS_OK);
    size_t n1, n2, m1, m2;
    char *a = test_slurp(p1, &n1), *b = test_slurp(p2, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
    char *ba = test_slurp(b1, &m1), *bb = test_slurp(b2, &m2);
    assert_int_equal(m1, m2);
    assert_memory_equal(ba, bb, m1);
    /* the sidecar: header, then the bulky arrays as little-endian binary64; results.json names it */
    assert_memory_equal(ba, "RBSBULK\0\1\0\0\0\0\0\0\0", 16);
    assert_non_null(strstr(a, "\"sidecar\": {\"file\": \"results.bin\""));
    assert_true(strchr(a, '\n') == a + n1 - 1); /* one line */
    assert_non_null(strstr(a, "\"poincare\": {\"offset\": "));
    /* the inline form reads to the same record */
    char *in = dump(q, 0), *in0 = dump(r, 0);
    assert_string_equal(in, in0);
    free(in);
    free(in0);
    free(ba);
    free(bb);
    unlink(b1);
    unlink(b2);
    /* values survive exactly */
    assert_true(q->seal_shaft_ratio == r->seal_shaft_ratio);
    assert_true(q->methods[1].speeds[1].poincare[5] == r->methods[1].speeds[1].poincare[5]);
    assert_true(isnan(q->methods[1].speeds[1].amplitude[3]));
    assert_true(isnan(q->methods[RBS_METHOD_TRAD].events[RBS_EV_BIFURCATION].value));
    assert_string_equal(q->methods[0].events[RBS_EV_BIFURCATION].reason, "period-1 over the whole range");
    assert_int_equal(q->methods[0].speeds[1].period, 3);
    assert_int_equal(q->methods[0].speeds[1].motion, RBS_MOTION_PERIODN);
    assert_int_equal(q->methods[0].n_hist, 1);
    assert_int_equal(q->methods[0].hist[0].n, 8);
    assert_string_equal(q->params[1].text, "childs");
    assert_true(q->params[0].value == 23.0);
    assert_string_equal(q->variant_description, r->variant_description);
    assert_int_equal(q->methods[1].rhs_evals, 123456790UL);
    /* the coast-down branch */
    const rbs_method_result *qt = &q->methods[RBS_METHOD_TRAD], *qv = &q->methods[RBS_METHOD_VP];
    assert_int_equal(q->coastdown, 1);
    assert_int_equal(qt->n_coast, 1);
    assert_true(qt->cap_coast >= 1);
    assert_true(qt->coast[0].speed == 160.0);
    assert_int_equal(qt->coast[0].motion, RBS_MOTION_QUASI);
    assert_int_equal(qt->coast[0].n_poincare, 4);
    assert_true(qt->coast[0].poincare[9] == cos(9 * 1.37) / 7.0);
    assert_true(qt->coast[0].spectrum_y2[3] == exp(-0.75) / 17.0);
    assert_true(qt->coastdown_return == 123.375 && qt->hysteresis_width == 36.625 && qt->coastdown_lowest == 160.0);
    assert_null(qv->coast);
    assert_int_equal(qv->n_coast, 0);
    assert_true(isnan(qv->coastdown_return) && isnan(qv->hysteresis_width) && isnan(qv->coastdown_lowest));
    assert_non_null(strstr(a, "\"coastdown\": {\"speeds\": [{"));
    assert_non_null(strstr(a, "\"hysteresis_width\": 36.625"));
    /* no NaN / Infinity tokens */
    assert_null(strstr(a, "nan"));
    assert_null(strstr(a, "NaN"));
    assert_null(strstr(a, "inf"));
    assert_non_null(strstr(a, "\"bifurcation_speed\": null"));
    assert_non_null(strstr(a, "\"bifurcation_speed_reason\""));
    /* vp before traditional */
    assert_true(strstr(a, "\"vp\": {") < strstr(a, "\"traditional\": {"));
    free(a);
    free(b);
    rbs_results_free(q);
    rbs_results_free(r);
    unlink(p1);
    unlink(p2);
    /* no temporary files left: both folders are empty again */
    assert_int_equal(rmdir(d1), 0);
    assert_int_equal(rmdir(d2), 0);
    DIR *d = opendir(dir);
    struct dirent *e;
    int count = 0;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")))
            count++;
    closedir(d);
    assert_int_equal(count, 0);
    rmdir(dir);
}

/* One substitution in the dump of a fixture and the message the reader must then give. */
typedef struct subst_case {
    const char *from, *to, *expect;
} subst_case;
#define NCASES(t) (sizeof(t) / sizeof(t)[0])

/* Every case on a fresh fixture from make, parsed under name: each is refused with its message. */
static void expect_errors(rbs_results *(*make)(void), const char *name, const subst_case *cases, size_t n)
{
    for (size_t i = 0; i < n; i++)
        expect_subst_error(make(), name, cases[i].from, cases[i].to, cases[i].expect);
}

/* A file written before coast-downs existed (no sweep.coastdown, no methods.*.coastdown, none of the
 * coast-down method fields) still reads: no branch, the fields NaN. The branch's own errors name it. */
static void test_coastdown_optional(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    json_t *root = dump_tree(r);
    rbs_results_free(r);
    assert_int_equal(json_object_del(json_object_get(root, "sweep"), "coastdown"), 0);
    json_t *ms = json_object_get(root, "methods");
    const char *keys[] = {"vp", "traditional"};
    for (int k = 0; k < 2; k++) {
        json_t *m = json_object_get(ms, keys[k]);
        assert_int_equal(json_object_del(m, "coastdown_return_speed"), 0);
        assert_int_equal(json_object_del(m, "hysteresis_width"), 0);
        assert_int_equal(json_object_del(m, "coastdown_lowest_speed"), 0);
        json_object_del(m, "coastdown");
    }
    rbs_results *q = NULL;
    rbs_error err;
    if (parse_tree(root, "old.json", &q, &err) != RBS_OK)
        fail_msg("older file refused: %s", err.msg);
    assert_int_equal(q->coastdown, 0);
    for (int m = 0; m < RBS_NMETHODS; m++) {
        assert_null(q->methods[m].coast);
        assert_int_equal(q->methods[m].n_coast, 0);
        assert_true(isnan(q->methods[m].coastdown_return));
        assert_true(isnan(q->methods[m].hysteresis_width));
        assert_true(isnan(q->methods[m].coastdown_lowest));
    }
    assert_int_equal(q->methods[RBS_METHOD_TRAD].n_speeds, 2);
    rbs_results_free(q);
    static const subst_case cases[] = {
        {"\"coastdown\": {\"speeds\"", "\"coastdown\": 7, \"x\": {\"speeds\"",
         "results.json: methods.traditional.coastdown: expected an object"},
        {"\"coastdown\": true", "\"coastdown\": 1", "results.json: sweep.coastdown: expected true or false"},
        {"\"hysteresis_width\": 36.625", "\"hysteresis_width\": \"wide\"",
         "results.json: methods.traditional.hysteresis_width: expected a number or null, found string"},
    };
    expect_errors(make_results, "results.json", cases, NCASES(cases));
}

static void test_mask_timings(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    char *a = dump(r, 1);
    r->wall_seconds = 99;
    r->threads = 7;
    r->methods[0].wall_seconds = 3;
    r->methods[1].cpu_seconds = 4;
    char *b = dump(r, 1);
    assert_string_equal(a, b);
    assert_non_null(strstr(a, "\"threads\": 0"));
    char *c = dump(r, 0);
    assert_non_null(strstr(c, "\"threads\": 7"));
    free(a);
    free(b);
    free(c);
    rbs_results_free(r);
}

static const subst_case ERRORS[] = {
    {"\"x1\": 0.033333333333333333", "\"x1\": \"big\"",
     "results.json: methods.vp.speeds[0].amplitude.x1: expected a number or null, found string"},
    {"\"tool_version\": \"0.1.0\",", "", "results.json: tool_version: missing (expected a string)"},
    {"\"motion\": \"period-n\"", "\"motion\": \"wobbly\"", "methods.vp.speeds[1].motion: expected one of"},
    {"\"revolutions\": 20", "\"revolutions\": 20.5", "sweep.revolutions: expected a whole number"},
    {"\"revolutions\": 20", "\"revolutions\": -1", "sweep.revolutions: -1 out of range"},
    {"\"start\": 90.0", "\"start\": null", "sweep.start: expected a number, found null"},
    {"\"stand_in\": true", "\"stand_in\": 1", "variant.samples.stand_in: expected true or false"},
    {"\"e_formula\": \"childs\"", "\"e_formula\": \"other\"", "variant.e_formula: expected \"childs\""},
    {"\"bifurcation_speed_reason\"", "\"bifurcation_speed_reasons\"",
     "methods.vp.events.bifurcation_speed_reason: missing"},
    {"\"start_state\": [", "\"start_state\": [1, ", "methods.vp.speeds[0].start_state: expected 12 numbers, found 13"},
    {"\"tool_version\"", "\"tool_version\" 3", "results.json:1:17: malformed JSON"},
    {"{", "[", "results.json:"},
    {"\"kernel\": \"cubic\"", "\"kernel\": \"a-kernel-name-that-is-far-too-long\"",
     "variant.samples.kernel: string too long"},
    {"\"data\": [[", "\"data\": [[1, ", "histories[0].data[0]: expected 8 numbers, found 9"},
    {"\"methods\": {", "\"methods\": {\"zz\": 1}, \"methods_old\": {", "methods: neither"},
    {"\"linear_critical_speed\": null", "\"linear_critical_speeds\": null",
     "results.json: methods.vp.linear_critical_speed: missing (expected a number or null)"},
    {"\"linear_critical_speed\": 131.25", "\"linear_critical_speed\": true",
     "results.json: methods.traditional.linear_critical_speed: expected a number or null, found boolean"},
};

static void test_errors(void **state)
{
    (void)state;
    expect_errors(make_results, "results.json", ERRORS, NCASES(ERRORS));
}

static void test_bad_inputs(void **state)
{
    (void)state;
    rbs_results *q = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_parse(&q, "", 0, "empty.json", &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "empty.json"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_parse(&q, "{}", 2, "e.json", &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "tool_version: missing"));
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_read(&q, "/nonexistent/results.json", &err), RBS_EIO);
    assert_non_null(strstr(err.msg, "/nonexistent/results.json"));
    /* cannot write into a missing folder; nothing left behind */
    rbs_results *r = make_results();
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_write(r, "/nonexistent-dir/results.json", 0, &err), RBS_EWRITE);
    rbs_results_free(r);
    rbs_results_free(NULL);
    assert_string_equal(rbs_motion_name(RBS_MOTION_QUASI), "quasi-periodic");
    assert_int_equal(rbs_motion_parse("chaotic"), RBS_MOTION_CHAOTIC);
    assert_int_equal(rbs_motion_parse("x"), -1);
    assert_string_equal(rbs_event_key(RBS_EV_OIL_WHIRL), "oil_whirl_speed");
}

static void test_one_method(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    /* drop traditional: only vp written and read back */
    r->methods[RBS_METHOD_TRAD].present = 0;
    char *a = NULL;
    rbs_results *q = reparse(r, "x.json", &a);
    assert_null(strstr(a, "\"traditional\""));
    /* issue 19: the list read back holds the one method of the file, with its identity */
    assert_int_equal(q->n_methods, 1);
    assert_int_equal(q->methods[0].method, RBS_METHOD_VP);
    assert_int_equal(q->methods[0].present, 1);
    assert_string_equal(q->methods[0].name, "vp");
    assert_string_equal(q->methods[0].title, "VP");
    assert_int_equal(q->methods[0].rank, 0);
    assert_ptr_equal(rbs_results_method(q, RBS_METHOD_VP), &q->methods[0]);
    assert_null(rbs_results_method(q, RBS_METHOD_TRAD));
    assert_int_equal(q->methods[0].n_speeds, r->methods[RBS_METHOD_VP].n_speeds);
    assert_true(q->methods[0].speeds[1].speed == r->methods[RBS_METHOD_VP].speeds[1].speed);
    rbs_method_pair p;
    assert_int_equal(rbs_results_pair(q, 0, &p), 1);
    assert_ptr_equal(p.m[0], &q->methods[0]);
    assert_null(p.m[1]);
    free(a);
    rbs_results_free(q);
    /* the other one alone: traditional */
    r->methods[RBS_METHOD_TRAD].present = 1;
    r->methods[RBS_METHOD_VP].present = 0;
    q = reparse(r, "y.json", &a);
    assert_null(strstr(a, "\"vp\""));
    assert_int_equal(q->n_methods, 1);
    assert_int_equal(q->methods[0].method, RBS_METHOD_TRAD);
    assert_string_equal(q->methods[0].short_title, "trad.");
    assert_int_equal(q->methods[0].n_speeds, r->methods[RBS_METHOD_TRAD].n_speeds);
    assert_null(rbs_results_method(q, RBS_METHOD_VP));
    free(a);
    rbs_results_free(q);
    rbs_results_free(r);
}

/* Split a CSV line (without its newline) into at most cap cells, in place; returns the count. */
static size_t split_csv(char *line, char **cells, size_t cap)
{
    size_t n = 0;
    for (char *p = line; n < cap;) {
        cells[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    return n;
}

/* The CSV table, against the header and row format of the hand-written writer it replaced: those 16
 * columns keep their names, relative order and number formats (a column added later may sit anywhere). */
static void test_csv(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    rbs_method_result *M = &r->methods[RBS_METHOD_VP];
    M->speeds[1].outcome = RBS_OUTCOME_CONTACT;
    M->speeds[1].clamped_share = 0.0123456789;
    M->speeds[1].half_order[1] = 0.48766;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_write_csv(f, M, &err), RBS_OK);
    fclose(f);
    char old_head[] = "speed,motion,period,outcome,x1,y1,x2,y2,y1_1x,y2_1x,y1_half,y2_half,y1_half_order,"
                      "y2_half_order,clamped_share,transient_used";
    char *oh[32], *nh[64], *line[64], *cell[64], *ocell[32];
    const size_t n_old = split_csv(old_head, oh, 32);
    assert_int_equal(n_old, 16);
    char *save = NULL, *ln = strtok_r(buf, "\n", &save);
    size_t n_lines = 0;
    while (ln && n_lines < 64) {
        line[n_lines++] = ln;
        ln = strtok_r(NULL, "\n", &save);
    }
    assert_int_equal(n_lines, 1 + M->n_speeds);
    const size_t n_new = split_csv(line[0], nh, 64);
    size_t col[32], last = 0;
    for (size_t j = 0; j < n_old; j++) {
        col[j] = n_new;
        for (size_t q = 0; q < n_new; q++)
            if (!strcmp(nh[q], oh[j]))
                col[j] = q;
        if (col[j] == n_new)
            fail_msg("CSV column %s missing", oh[j]);
        assert_true(j == 0 || col[j] > last);
        last = col[j];
    }
    static const char *const outcome[] = {"ok", "contact", "diverged"};
    for (size_t i = 0; i < M->n_speeds; i++) {
        const rbs_speed_result *sp = &M->speeds[i];
        char want[1024];
        snprintf(want, sizeof want, "%.10g,%s,%d,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.4f,%.4f,%.6g,%u",
                 sp->speed, i ? "period-n" : "period-1", sp->period, outcome[sp->outcome], sp->amplitude[0],
                 sp->amplitude[1], sp->amplitude[2], sp->amplitude[3], sp->comp1x[0], sp->comp1x[1], sp->comp_half[0],
                 sp->comp_half[1], sp->half_order[0], sp->half_order[1], sp->clamped_share, sp->transient_used);
        assert_int_equal(split_csv(want, ocell, 32), n_old);
        assert_int_equal(split_csv(line[1 + i], cell, 64), n_new);
        for (size_t j = 0; j < n_old; j++)
            if (strcmp(cell[col[j]], ocell[j]))
                fail_msg("speed %zu, column %s: \"%s\", expected \"%s\"", i, oh[j], cell[col[j]], ocell[j]);
    }
    assert_string_equal(cell[col[3]], "contact");
    assert_string_equal(cell[col[13]], "0.4877"); /* %.4f */
    assert_string_equal(cell[col[14]], "0.0123457"); /* %.6g */
    free(buf);
    assert_int_equal(rbs_results_write_csv(NULL, M, &err), RBS_EINVAL);
    rbs_results_free(r);
}

/* Parse the dump with the value at speeds[1].<path> of vp replaced by v (NULL: removed); return the
 * reader's status and message. */
static int parse_with(const rbs_field *f, size_t k, json_t *v, rbs_error *err)
{
    rbs_results *r = make_results();
    json_t *root = dump_tree(r);
    rbs_results_free(r);
    json_t *sp = json_array_get(json_object_get(json_object_get(json_object_get(root, "methods"), "vp"), "speeds"), 1);
    assert_non_null(sp);
    json_t *parent = sp;
    const char *key = f->json;
    if (f->keys && f->keys[0]) {
        parent = json_object_get(sp, f->json);
        key = f->keys[k];
    }
    assert_non_null(json_object_get(parent, key));
    if (f->keys && !f->keys[0] && v) {
        assert_int_equal(json_array_set_new(json_object_get(sp, f->json), k, v), 0);
    } else if (v) {
        assert_int_equal(json_object_set_new(parent, key, v), 0);
    } else {
        assert_int_equal(json_object_del(parent, key), 0);
    }
    return parse_tree(root, "r.json", NULL, err);
}

/* Every row of the field table: removing it, or giving it the wrong type, is an error naming its path. */
static void test_every_field_required(void **state)
{
    (void)state;
    size_t nf;
    const rbs_field *fs = rbs_speed_fields(&nf);
    size_t checked = 0;
    for (size_t i = 0; i < nf; i++) {
        const rbs_field *f = &fs[i];
        if (!f->json)
            continue;
        for (size_t k = 0; k < f->n; k++) {
            char path[128], want[192];
            if (f->keys && f->keys[0])
                snprintf(path, sizeof path, "r.json: methods.vp.speeds[1].%s.%s: ", f->json, f->keys[k]);
            else if (f->keys)
                snprintf(path, sizeof path, "r.json: methods.vp.speeds[1].%s[%zu]: ", f->json, k);
            else
                snprintf(path, sizeof path, "r.json: methods.vp.speeds[1].%s: ", f->json);
            rbs_error err;
            if (f->type == RBS_FT_REAL_OPT) /* optional row (added later): a missing key reads as NaN */
                assert_int_equal(parse_with(f, k, NULL, &err), RBS_OK);
            else if (!(f->keys && !f->keys[0])) { /* an element of a JSON array cannot go missing alone */
                assert_int_equal(parse_with(f, k, NULL, &err), RBS_EPARSE);
                snprintf(want, sizeof want, "%smissing", path);
                if (!strstr(err.msg, want))
                    fail_msg("row %s: message \"%s\" does not contain \"%s\"", f->member, err.msg, want);
            }
            const int named = f->type == RBS_FT_MOTION || f->type == RBS_FT_OUTCOME;
            assert_int_equal(parse_with(f, k, named ? json_integer(2) : json_string("2.385"), &err), RBS_EPARSE);
            snprintf(want, sizeof want, "%sexpected %s", path, named ? "a string" : "");
            if (!strstr(err.msg, want))
                fail_msg("row %s: message \"%s\" does not contain \"%s\"", f->member, err.msg, want);
            checked++;
        }
    }
    assert_true(checked >= 28); /* 5 scalars + 4 + 2 + 2 + 2 elements + 3 scalars + 12 state values */
    /* range of a count, and of an enum name */
    rbs_error err;
    for (size_t i = 0; i < nf; i++) {
        if (fs[i].type == RBS_FT_COUNT) {
            assert_int_equal(parse_with(&fs[i], 0, json_integer(1000001), &err), RBS_EPARSE);
            assert_non_null(strstr(err.msg, "1000001 out of range 0 .. 1000000"));
        }
        if (fs[i].type == RBS_FT_OUTCOME) {
            assert_int_equal(parse_with(&fs[i], 0, json_string("exploded"), &err), RBS_EPARSE);
            assert_non_null(strstr(err.msg, "outcome: expected one of ok, contact, diverged"));
        }
        if (fs[i].type == RBS_FT_REAL_REQ) {
            assert_int_equal(parse_with(&fs[i], 0, json_null(), &err), RBS_EPARSE);
            assert_non_null(strstr(err.msg, "expected a number, found null"));
        }
    }
}

/* ---- design-review verdict: methods.<m>.criteria and the top-level keys ---- */

/* Criteria of a synthetic method over 100..400 rad/s: a 1-DOF resonance (ζ = 0.0613) at 383.5 rad/s whose
 * upper half-power point lies beyond the sweep (a bound), a mode whose log decrement falls linearly,
 * the given half peak-to-peak amplitudes (seal_half for the disk). */
static void synth_criteria(rbs_results *r, int method, double seal_half)
{
    enum { N = 31 };
    double sp[N], amp[N], nl[N], seal[N], brg[N], wd[N * RBS_CRITERIA_MAX_MODES], ld[N * RBS_CRITERIA_MAX_MODES];
    size_t nm[N];
    const double wn = 383.5, z = 0.0613;
    for (int i = 0; i < N; i++) {
        sp[i] = 100.0 + 10.0 * i;
        const double q = sp[i] / wn;
        amp[i] = q * q / sqrt((1 - q * q) * (1 - q * q) + (2 * z * q) * (2 * z * q)) * 0.0123;
        nl[i] = 0.917 * amp[i];
        seal[i] = seal_half;
        brg[i] = 0.0587;
        nm[i] = 1;
        wd[i * RBS_CRITERIA_MAX_MODES] = 301.7;
        ld[i * RBS_CRITERIA_MAX_MODES] = 0.3485 - 0.00097 * (sp[i] - 100.0);
    }
    rbs_criteria_input in;
    const test_curves cv = {.n = N, .sp = sp, .lin_amp = amp, .wd = wd, .ld = ld, .nl_amp1x = nl, .seal_half = seal,
                            .bearing_half = brg, .n_modes = nm};
    test_criteria_input(&in, &cv, 100, 400);
    in.op = r->operating;
    in.set = r->criteria;
    in.oil_whirl = 391.25;
    rbs_error err;
    assert_int_equal(rbs_criteria_evaluate(&in, &r->methods[method].criteria, &err), RBS_OK);
}

static rbs_results *make_verdict_results(void)
{
    rbs_results *r = make_results();
    r->operating = (rbs_operating_range){.given = 1, .rated = 251.3, .min = 205.7, .max = 262.9, .trip = 320.5};
    r->criteria.max_amplitude_ratio = 0.2875;
    synth_criteria(r, RBS_METHOD_VP, 0.1137);
    synth_criteria(r, RBS_METHOD_TRAD, 0.3121); /* above 0.2875: fails seal_amplitude */
    return r;
}

static void test_criteria_roundtrip(void **state)
{
    (void)state;
    rbs_results *r = make_verdict_results();
    const rbs_criteria_result *cv = &r->methods[RBS_METHOD_VP].criteria;
    /* the synthetic case has what it is meant to have */
    assert_true(cv->n_criticals == 2);
    assert_int_equal(cv->criticals[0].n2_flag, RBS_HP_OUTSIDE);
    assert_int_equal(cv->nonlinear.bifurcation_bound, 1);
    assert_true(cv->pass);
    assert_false(r->methods[RBS_METHOD_TRAD].criteria.pass);
    char *a = NULL;
    rbs_results *q = reparse(r, "x.json", &a);
    /* the JSON says what the numbers are: bounds named, never a made-up number */
    assert_non_null(strstr(a, "\"outside_sweep\""));
    assert_non_null(strstr(a, "\"half_power\": [363."));
    assert_non_null(strstr(a, "\"bifurcation_bound\": \"lower\""));
    assert_non_null(strstr(a, "\"af_bound\": \"upper\""));
    assert_non_null(strstr(a, "\"failed\": [\"seal_amplitude\"]"));
    assert_non_null(strstr(a, "\"verdict\": {\"vp\": \"pass\", \"traditional\": \"fail\", \"agree\": false, \"reason\": null}"));
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_criteria_result *x = &r->methods[m].criteria, *y = &q->methods[m].criteria;
        assert_int_equal(y->given, 1);
        assert_int_equal(y->n_criticals, x->n_criticals);
        for (size_t j = 0; j < x->n_criticals; j++) {
            assert_true(y->criticals[j].speed == x->criticals[j].speed);
            assert_true(y->criticals[j].n1 == x->criticals[j].n1);
            assert_true(y->criticals[j].n2 == x->criticals[j].n2);
            assert_int_equal(y->criticals[j].n1_flag, x->criticals[j].n1_flag);
            assert_int_equal(y->criticals[j].n2_flag, x->criticals[j].n2_flag);
            assert_int_equal(y->criticals[j].af_bound, x->criticals[j].af_bound);
            assert_int_equal(y->source[j], x->source[j]);
            assert_int_equal(y->margins[j].position, x->margins[j].position);
            assert_true(y->margins[j].required == x->margins[j].required);
            assert_true(y->margins[j].actual == x->margins[j].actual);
            assert_int_equal(y->margins[j].pass, x->margins[j].pass);
        }
        assert_true(y->stability.min_log_decrement == x->stability.min_log_decrement);
        assert_true(y->stability.criterion_speed == x->stability.criterion_speed);
        assert_int_equal(y->stability.n_crossings, x->stability.n_crossings);
        assert_true(y->nonlinear.oil_whirl_margin == x->nonlinear.oil_whirl_margin);
        assert_true(y->amplitude.seal_um == x->amplitude.seal_um);
        for (int k = 0; k < RBS_NCRIT; k++) {
            assert_int_equal(y->failed[k], x->failed[k]);
            assert_int_equal(y->evaluated[k], x->evaluated[k]);
        }
        assert_int_equal(y->pass, x->pass);
        assert_int_equal(rbs_criteria_compare(x, y), 0);
    }
    assert_true(q->operating.trip == 320.5);
    assert_true(q->criteria.max_amplitude_ratio == 0.2875);
    free(a);
    rbs_results_free(q);
    rbs_results_free(r);
}

static const subst_case VERDICT_ERRORS[] = {
    {"\"source\": \"linear\"", "\"source\": \"guess\"",
     "results.json: methods.vp.criteria.criticals[0].source: unknown value \"guess\" (allowed: linear nonlinear)"},
    {"\"outside_sweep\"", "\"beyond\"", "methods.vp.criteria.criticals[0].half_power_bound[1]: unknown value"},
    {"\"bifurcation_bound\": \"lower\"", "\"bifurcation_bound\": \"upper\"",
     "methods.vp.criteria.nonlinear.bifurcation_bound: unknown value \"upper\""},
    {"\"af_critically_damped\": 2.5", "\"af_critically_damped\": \"x\"",
     "results.json: criteria.af_critically_damped: expected a number"},
    {"\"verdict\": \"pass\"", "\"verdict\": \"fail\"", "methods.vp.criteria.verdict: contradicts"},
    {"\"failed\": [\"seal_amplitude\"", "\"failed\": [\"leaks\"",
     "methods.traditional.criteria.failed[0]: unknown value \"leaks\""},
    {"\"vp\": \"pass\"", "\"vp\": \"fail\"", "verdict.vp: does not match the method's criteria"},
    {"\"trip_speed\": 320.5", "\"trip\": 1",
     "methods.vp.criteria.operating.trip_speed: missing"},
    {"\"seal_pass\": true", "\"seal_pass\": 1", "methods.vp.criteria.amplitude.seal_pass: expected true or false"},
};

static void test_criteria_errors(void **state)
{
    (void)state;
    expect_errors(make_verdict_results, "results.json", VERDICT_ERRORS, NCASES(VERDICT_ERRORS));
}

/* Without an operating range the criteria are null and the top-level verdict gives the reason. */
static void test_criteria_none(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    rbs_model m;
    rbs_model_default(&m);
    rbs_error err;
    assert_int_equal(rbs_criteria_results(&m, r, &err), RBS_OK);
    char *a = dump(r, 0);
    assert_non_null(strstr(a, "\"criteria\": null"));
    assert_non_null(strstr(a, "\"operating\": null"));
    assert_non_null(strstr(a, "\"reason\": \"no operating range given"));
    rbs_results *q = NULL;
    assert_int_equal(rbs_results_parse(&q, a, strlen(a), "x.json", &err), RBS_OK);
    assert_int_equal(q->methods[RBS_METHOD_VP].criteria.given, 0);
    assert_int_equal(q->operating.given, 0);
    assert_non_null(strstr(q->verdict_reason, "no operating range given"));
    /* an operating range outside the swept speeds (90 .. 160 rad/s): no verdict either, reason stated */
    r->operating = (rbs_operating_range){.given = 1, .rated = 300, .min = 250, .max = 320, .trip = 330};
    assert_int_equal(rbs_criteria_results(&m, r, &err), RBS_OK);
    assert_int_equal(r->methods[RBS_METHOD_VP].criteria.given, 0);
    assert_non_null(strstr(r->verdict_reason, "is not inside the sweep 90 .. 160 rad/s"));
    free(a);
    rbs_results_free(q);
    rbs_results_free(r);
}

/* ------------------------------------------------------------------------------------------------ */
/* Floquet analysis: a speed's "floquet" object and methods.<m>.synchronous_stability_loss            */

static void set_floquet(rbs_results *r)
{
    rbs_method_result *M = &r->methods[RBS_METHOD_VP];
    rbs_speed_result *s = &M->speeds[0];
    s->floquet_status = RBS_FLOQ_OK;
    s->floquet_period = 1;
    s->floquet_max_abs = 0.9731827;
    s->floquet_crit_arg = 2.6718;
    s->floquet_iterations = 3;
    s->floquet_residual = 2.385e-13;
    s->floquet_nfev = 4417;
    for (int k = 0; k < 12; k++) {
        s->floquet_mu_re[k] = 0.9731827 * cos(2.6718 + 0.1 * k) / (1.0 + 0.37 * k);
        s->floquet_mu_im[k] = k == 11 ? NAN : 0.9731827 * sin(2.6718 + 0.1 * k) / (1.0 + 0.37 * k);
    }
    M->speeds[1].floquet_status = RBS_FLOQ_FAILED;
    M->speeds[1].floquet_iterations = 40;
    M->speeds[1].floquet_residual = 3.71e-4;
    M->floquet = (rbs_floquet_event){
        .computed = 1,
        .ev = {.value = 131.16287724, .rule = "first |mu| = 1", .evidence = "max |mu| = 0.999996 at 746.1606"},
        .type = RBS_BIF_NEIMARK_SACKER, .bracket = 0.0045,
        .mu_re = -0.8391280763528908, .mu_im = 0.5439349640806146, .mu_abs = 1.000000586836369,
        .ratio = 0.40846696939097965, .line_order = 0.40846696939097965, .line_share = 0.9124338895898105,
        .sweep_line_order = 0.4, .sweep_line_speed = 760.0,
        .criticality = RBS_CRIT_SUPERCRITICAL, .crit_jump = 0.0, .crit_slope = 0.00527, .crit_used = 3,
        .return_speed = NAN, .hysteresis = NAN, .hysteresis_reason = "no coast-down branch",
        .orbits = 10, .failures = 1, .max_iterations = 3, .max_residual = 7.85e-12, .nfev = 14312, .locate_solves = 5,
        .cpu_seconds = 0.0371, .lyap_nfev = 9173,
        .n_crossings = 2,
        .crossings = {{131.16287724, 0.0045, RBS_BIF_NEIMARK_SACKER, 1, -0.839, 0.544, 0.408},
                      {151.25, 0.0071, RBS_BIF_PERIOD_DOUBLING, -1, -1.0, 0.0, 0.5}},
    };
    r->cache_tables = 153, r->cache_hits = 2385; /* the sweep's coefficient-table cache (timings, make bench) */
    /* traditional: computed, no loss */
    rbs_floquet_event *G = &r->methods[RBS_METHOD_TRAD].floquet;
    G->computed = 1;
    snprintf(G->ev.reason, sizeof G->ev.reason, "max |mu| stays below 1");
    snprintf(G->hysteresis_reason, sizeof G->hysteresis_reason, "no loss of synchronous stability");
}

static rbs_results *make_floquet_results(void)
{
    rbs_results *r = make_results();
    set_floquet(r);
    return r;
}

static void test_floquet_roundtrip(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    set_floquet(r);
    /* issue 22: a speed's Lyapunov exponent (read after the speed's fields, and not reset by the optional
     * "floquet" object that follows), the hysteresis bracket and the criticality fit */
    r->methods[RBS_METHOD_VP].speeds[0].lyap = 0.01732;
    r->methods[RBS_METHOD_VP].speeds[0].lyap_se = 0.00415;
    r->methods[RBS_METHOD_VP].speeds[0].lyap_revs = 400.0;
    rbs_floquet_event *H = &r->methods[RBS_METHOD_VP].floquet;
    H->hyst_status = RBS_HYST_BRACKET;
    H->regain_lo = 820.0, H->regain_hi = 840.0, H->hyst_excluded = 13;
    H->crit_alpha = 1.37015, H->fold_lo = 870.0, H->fold_hi = 880.0;
    H->return_lo = 833.75, H->return_hi = 835.0, H->return_runs = 11; /* the located return (issue 22) */
    snprintf(H->return_stop, sizeof H->return_stop, "the whirl at 883.75 rad/s did not settle in 4 runs");
    char *a = NULL;
    rbs_results *q = reparse(r, "f.json", &a);
    const rbs_speed_result *s = &q->methods[RBS_METHOD_VP].speeds[0], *s0 = &r->methods[RBS_METHOD_VP].speeds[0];
    assert_int_equal(s->floquet_status, RBS_FLOQ_OK);
    assert_int_equal(s->floquet_period, 1);
    assert_true(s->floquet_max_abs == s0->floquet_max_abs && s->floquet_residual == s0->floquet_residual);
    assert_true(s->floquet_crit_arg == s0->floquet_crit_arg);
    assert_int_equal(s->floquet_iterations, 3);
    assert_int_equal(s->floquet_nfev, 4417);
    for (int k = 0; k < 12; k++)
        assert_true(s->floquet_mu_re[k] == s0->floquet_mu_re[k]);
    assert_true(isnan(s->floquet_mu_im[11]) && s->floquet_mu_im[3] == s0->floquet_mu_im[3]);
    assert_int_equal(q->methods[RBS_METHOD_VP].speeds[1].floquet_status, RBS_FLOQ_FAILED);
    assert_true(isnan(q->methods[RBS_METHOD_VP].speeds[1].floquet_max_abs));
    /* a speed without Floquet data has no "floquet" object and reads back as not computed */
    assert_int_equal(q->methods[RBS_METHOD_TRAD].speeds[0].floquet_status, RBS_FLOQ_NONE);
    assert_true(isnan(q->methods[RBS_METHOD_TRAD].speeds[0].floquet_max_abs));
    const rbs_floquet_event *F = &q->methods[RBS_METHOD_VP].floquet, *F0 = &r->methods[RBS_METHOD_VP].floquet;
    assert_int_equal(F->computed, 1);
    assert_true(F->ev.value == F0->ev.value && F->mu_re == F0->mu_re && F->ratio == F0->ratio);
    assert_true(s->lyap == 0.01732 && s->lyap_se == 0.00415 && s->lyap_revs == 400.0);
    assert_true(isnan(q->methods[RBS_METHOD_VP].speeds[1].lyap));
    if (isfinite(F0->ev.value)) { /* the hysteresis object is written with a located loss */
        assert_int_equal(F->hyst_status, RBS_HYST_BRACKET);
        assert_true(F->regain_lo == 820.0 && F->regain_hi == 840.0 && F->hyst_excluded == 13);
        assert_true(F->crit_alpha == 1.37015 && F->fold_lo == 870.0 && F->fold_hi == 880.0);
        assert_true(F->return_lo == 833.75 && F->return_hi == 835.0 && F->return_runs == 11);
        assert_string_equal(F->return_stop, "the whirl at 883.75 rad/s did not settle in 4 runs");
        assert_non_null(strstr(a, "\"located_return\": {"));
    }
    /* without a located return (the traditional method here) the key is absent and reads back NAN */
    assert_true(isnan(q->methods[RBS_METHOD_TRAD].floquet.return_lo));
    assert_int_equal(F->type, RBS_BIF_NEIMARK_SACKER);
    assert_int_equal(F->criticality, RBS_CRIT_SUPERCRITICAL);
    assert_true(isnan(F->hysteresis) && isnan(F->return_speed));
    assert_string_equal(F->hysteresis_reason, "no coast-down branch");
    assert_int_equal(F->n_crossings, 2);
    assert_int_equal(F->crossings[1].type, RBS_BIF_PERIOD_DOUBLING);
    assert_int_equal(F->crossings[1].direction, -1);
    assert_true(F->crossings[1].speed == 151.25);
    assert_int_equal(F->nfev, 14312UL);
    assert_true(F->cpu_seconds == 0.0371);
    assert_int_equal(F->lyap_nfev, 9173UL);
    assert_int_equal(q->cache_tables, 153UL);
    assert_int_equal(q->cache_hits, 2385UL);
    assert_non_null(strstr(a, "\"table_cache\": {"));
    assert_non_null(strstr(a, "\"lyapunov_evaluations\": 9173"));
    const rbs_floquet_event *G = &q->methods[RBS_METHOD_TRAD].floquet;
    assert_int_equal(G->computed, 1);
    assert_true(isnan(G->ev.value));
    assert_string_equal(G->ev.reason, "max |mu| stays below 1");
    assert_int_equal(G->type, RBS_BIF_NONE);
    assert_int_equal(G->criticality, RBS_CRIT_UNDETERMINED);
    /* the JSON spelling */
    assert_non_null(strstr(a, "\"synchronous_stability_loss\": {"));
    assert_non_null(strstr(a, "\"type\": \"neimark-sacker\""));
    assert_non_null(strstr(a, "\"criticality\": \"supercritical\""));
    assert_non_null(strstr(a, "\"direction\": \"regain\""));
    assert_non_null(strstr(a, "\"speed_reason\": \"max |mu| stays below 1\""));
    assert_non_null(strstr(a, "\"status\": \"failed\""));
    assert_null(strstr(a, "nan"));
    /* masked timings: the pass's CPU seconds are a timing */
    char *b = dump(r, 1);
    assert_non_null(strstr(b, "\"floquet\": {\"cpu_seconds\": 0.0"));
    assert_null(strstr(b, "0.0371"));
    free(b);
    rbs_results_free(q);
    /* a file written before the bench's work counts (no lyapunov_evaluations, no table_cache) reads with 0 */
    {
        char *old = strdup(a);
        assert_non_null(old);
        char *at = strstr(old, ", \"lyapunov_evaluations\": 9173");
        assert_non_null(at);
        memmove(at, at + strlen(", \"lyapunov_evaluations\": 9173"), strlen(at + strlen(", \"lyapunov_evaluations\": 9173")) + 1);
        at = strstr(old, "\"table_cache\": {");
        assert_non_null(at);
        char *end = strchr(at, '}');
        assert_non_null(end);
        memmove(at, end + 3, strlen(end + 3) + 1); /* the object and its ", " */
        assert_null(strstr(old, "table_cache"));
        rbs_error e0 = RBS_ERROR_INIT;
        assert_int_equal(rbs_results_parse(&q, old, strlen(old), "old.json", &e0), RBS_OK);
        assert_int_equal(q->methods[RBS_METHOD_VP].floquet.lyap_nfev, 0UL);
        assert_int_equal(q->cache_tables, 0UL);
        assert_int_equal(q->cache_hits, 0UL);
        assert_int_equal(q->methods[RBS_METHOD_VP].floquet.nfev, 14312UL);
        rbs_results_free(q);
        free(old);
    }
    /* results without the Floquet analysis (older files) read back as not computed */
    rbs_results *plain = make_results();
    char *c = dump(plain, 0);
    assert_null(strstr(c, "floquet"));
    rbs_error err;
    assert_int_equal(rbs_results_parse(&q, c, strlen(c), "p.json", &err), RBS_OK);
    assert_int_equal(q->methods[RBS_METHOD_VP].floquet.computed, 0);
    assert_true(isnan(q->methods[RBS_METHOD_VP].floquet.ev.value));
    rbs_results_free(q);
    rbs_results_free(plain);
    free(c);
    free(a);
    rbs_results_free(r);
}

static const subst_case FLOQUET_ERRORS[] = {
    {"\"lyapunov_evaluations\": 9173", "\"lyapunov_evaluations\": -9173", "timings.vp.floquet.lyapunov_evaluations"},
    {"\"hits\": 2385", "\"hits\": \"many\"", "timings.table_cache.hits"},
    {"\"type\": \"neimark-sacker\"", "\"type\": \"hopf\"",
     "methods.vp.synchronous_stability_loss.type: expected one of none, neimark-sacker, period-doubling, fold"},
    {"\"criticality\": \"supercritical\"", "\"criticality\": 2",
     "methods.vp.synchronous_stability_loss.criticality: expected a string"},
    {"\"direction\": \"regain\"", "\"direction\": \"up\"",
     "synchronous_stability_loss.crossings[1].direction: expected \"loss\" or \"regain\""},
    {"\"status\": \"failed\"", "\"status\": \"maybe\"", "methods.vp.speeds[1].floquet.status"},
    {"\"newton_iterations\": 3,", "\"newton_iterations\": -3,",
     "methods.vp.speeds[0].floquet.newton_iterations: -3 out of range"},
    {"\"multipliers_re\": [", "\"multipliers_re\": [1.5, ",
     "methods.vp.speeds[0].floquet.multipliers_re: expected 12 numbers, found 13"},
    {"\"speed_reason\": \"max |mu| stays below 1\",", "",
     "methods.traditional.synchronous_stability_loss.speed_reason: missing"},
};

static void test_floquet_errors(void **state)
{
    (void)state;
    expect_errors(make_floquet_results, "f.json", FLOQUET_ERRORS, NCASES(FLOQUET_ERRORS));
}

/* Issue 24: the Lyapunov tangent runs' tolerance and the stiff method as run, in "sweep"; absent (results
 * not made by a sweep, files written before) they read back as not recorded; refused values name the key. */
static rbs_results *make_recorded_results(void)
{
    rbs_results *r = make_results();
    r->lyap_tolerance = 0.000244140625; /* 2^-12: printed exactly */
    r->stiff_method = RBS_STIFF_RADAU;
    return r;
}

static void test_sweep_recorded(void **state)
{
    (void)state;
    rbs_results *r = make_recorded_results();
    char *a = NULL;
    rbs_results *q = reparse(r, "s.json", &a);
    assert_true(q->lyap_tolerance == 0.000244140625);
    assert_int_equal(q->stiff_method, RBS_STIFF_RADAU);
    assert_non_null(strstr(a, "\"lyapunov_tolerance\": 0.000244140625"));
    assert_non_null(strstr(a, "\"stiff_method\": \"radau\""));
    rbs_results_free(q);
    free(a);
    rbs_results_free(r);
    r = make_recorded_results(); /* the bound itself is allowed */
    r->lyap_tolerance = 1e-3;
    q = reparse(r, "s.json", NULL);
    assert_true(q->lyap_tolerance == 1e-3);
    rbs_results_free(q);
    rbs_results_free(r);
    r = make_results(); /* not recorded: neither key written, read back as not recorded */
    assert_true(isnan(r->lyap_tolerance));
    assert_int_equal(r->stiff_method, -1);
    q = reparse(r, "s.json", &a);
    assert_null(strstr(a, "lyapunov_tolerance"));
    assert_null(strstr(a, "stiff_method"));
    assert_true(isnan(q->lyap_tolerance));
    assert_int_equal(q->stiff_method, -1);
    rbs_results_free(q);
    free(a);
    rbs_results_free(r);
}

static const subst_case RECORDED_ERRORS[] = {
    {"\"lyapunov_tolerance\": 0.000244140625", "\"lyapunov_tolerance\": 0.0172",
     "sweep.lyapunov_tolerance: allowed 0 < tolerance <= 1e-3"},
    {"\"lyapunov_tolerance\": 0.000244140625", "\"lyapunov_tolerance\": 0", "sweep.lyapunov_tolerance: allowed"},
    {"\"lyapunov_tolerance\": 0.000244140625", "\"lyapunov_tolerance\": \"tight\"", "sweep.lyapunov_tolerance"},
    {"\"lyapunov_tolerance\": 0.000244140625", "\"lyapunov_tolerance\": null", "sweep.lyapunov_tolerance"},
    {"\"stiff_method\": \"radau\"", "\"stiff_method\": \"euler\"",
     "sweep.stiff_method: allowed rodas, radau"},
    {"\"stiff_method\": \"radau\"", "\"stiff_method\": 1", "sweep.stiff_method"},
};

static void test_sweep_recorded_errors(void **state)
{
    (void)state;
    expect_errors(make_recorded_results, "s.json", RECORDED_ERRORS, NCASES(RECORDED_ERRORS));
}

/* ---- values checked on reading: events and speeds inside the sweep (90 .. 160 rad/s), amplitudes >= 0 ---- */
static const subst_case VALUE_ERRORS[] = {
    {"\"critical_speed\": 131.0", "\"critical_speed\": -500",
     "results.json: methods.vp.events.critical_speed: -500 rad/s is outside the sweep 90 .. 160 rad/s"},
    {"\"critical_speed\": 131.0", "\"critical_speed\": 1e300",
     "results.json: methods.vp.events.critical_speed: 1e+300 rad/s is outside the sweep 90 .. 160 rad/s"},
    {"\"critical_speed\": 130.0", "\"critical_speed\": 160.5",
     "results.json: methods.traditional.events.critical_speed: 160.5 rad/s is outside the sweep"},
    {"\"linear_critical_speed\": 131.25", "\"linear_critical_speed\": 1000",
     "results.json: methods.traditional.linear_critical_speed: 1000 rad/s is outside the sweep 90 .. 160 rad/s"},
    {"\"coastdown_return_speed\": 123.375", "\"coastdown_return_speed\": 80",
     "methods.traditional.coastdown_return_speed: 80 rad/s is outside the sweep 90 .. 160 rad/s"},
    {"\"coastdown_lowest_speed\": 160.0", "\"coastdown_lowest_speed\": 161.5",
     "methods.traditional.coastdown_lowest_speed: 161.5 rad/s is outside the sweep"},
    {"\"hysteresis_width\": 36.625", "\"hysteresis_width\": 70.5",
     "methods.traditional.hysteresis_width: 70.5 rad/s: a width between two speeds of the sweep 90 .. 160 "
     "rad/s is at most 70 rad/s"},
    {"\"hysteresis_width\": 36.625", "\"hysteresis_width\": -1e300", "hysteresis_width: -1e+300 rad/s"},
    {"\"speed\": 160.0", "\"speed\": 170.5",
     "results.json: methods.vp.speeds[1].speed: 170.5 rad/s is outside the sweep 90 .. 160 rad/s"},
    {"\"speed\": 160.0", "\"speed\": 90.0",
     "results.json: methods.vp.speeds[1].speed: 90 rad/s after 90 rad/s: the speeds must ascend"},
    {"\"speed\": 90.0", "\"speed\": -3", "methods.vp.speeds[0].speed: -3 rad/s is outside the sweep"},
    {"\"amplitude\": {\"x1\": ", "\"amplitude\": {\"x1\": -1, \"x1_was\": ",
     "results.json: methods.vp.speeds[0].amplitude.x1: -1: an amplitude must be >= 0"},
    {"\"component_1x\": {\"y1\": 0.01", "\"component_1x\": {\"y1\": -0.01",
     "methods.vp.speeds[0].component_1x.y1: -0.01: an amplitude must be >= 0"},
    {"\"component_half\": {\"y1\": ", "\"component_half\": {\"y1\": -2, \"was\": ",
     "methods.vp.speeds[0].component_half.y1: -2: an amplitude must be >= 0"},
    {"\"spectrum_y1\": [0.", "\"spectrum_y1\": [-0.",
     "methods.vp.speeds[0].spectrum_y1[0]: -0.1111"},
    {"\"start\": 90.0", "\"start\": 170.0", "results.json: sweep: start 170, stop 160, step 70 rad/s: need "
     "0 < start <= stop and step > 0"},
    {"\"step\": 70.0", "\"step\": 0", "sweep: start 90, stop 160, step 0 rad/s"},
};

static void test_value_checks(void **state)
{
    (void)state;
    expect_errors(make_results, "results.json", VALUE_ERRORS, NCASES(VALUE_ERRORS));
    /* null stays allowed for events and amplitudes (NaN): the fixture has both, and a value at either end
     * of the sweep is inside it */
    rbs_results *r = make_results();
    r->methods[RBS_METHOD_VP].events[RBS_EV_OIL_WHIRL].value = 160.0;
    r->methods[RBS_METHOD_VP].events[RBS_EV_STABILITY].value = 90.0;
    r->methods[RBS_METHOD_TRAD].hysteresis_width = -70.0;
    rbs_results *q = reparse(r, "ends.json", NULL);
    assert_true(q->methods[RBS_METHOD_VP].events[RBS_EV_OIL_WHIRL].value == 160.0);
    rbs_results_free(q);
    rbs_error err;
    /* the coast-down branch descends */
    json_t *root = dump_tree(r);
    json_t *cs = json_object_get(json_object_get(json_object_get(json_object_get(root, "methods"), "traditional"),
                                                 "coastdown"), "speeds");
    assert_int_equal(json_array_size(cs), 1);
    assert_int_equal(json_array_append_new(cs, json_deep_copy(json_array_get(cs, 0))), 0);
    assert_refused(parse_tree(root, "results.json", &q, &err), &q, &err,
                   "results.json: methods.traditional.coastdown.speeds[1].speed: 160 rad/s after 160 rad/s: the speeds "
                   "must descend");
    rbs_results_free(r);
}

/* the split form in memory: the sidecar must match its record; references must lie inside it */
static void expect_bulk_error(const char *json, size_t jl, const unsigned char *bin, size_t bl, const char *expect)
{
    rbs_results *q = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    assert_refused(rbs_results_parse_bulk(&q, json, jl, bin, bl, 0, "results.json", &err), &q, &err, expect);
}

static void test_sidecar(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    char *js = NULL;
    unsigned char *bin = NULL;
    size_t jl = 0, bl = 0;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_dumps_bulk(r, 0, "results.bin", &js, &jl, &bin, &bl, &err), RBS_OK);
    /* 2 methods x 2 speeds x (3 x 8 Poincare + 2 x 5 spectrum), 2 histories x 8 x 8, the coast-down speed
     * (4 x 8 + 2 x 5): every bulky double once, after the 16-byte header */
    assert_int_equal(bl, 16 + 8 * (4 * (24 + 10) + 2 * 64 + (32 + 10)));
    /* the first double (vp speed 90, Poincare point 0, x1) little-endian */
    const double p0 = r->methods[RBS_METHOD_VP].speeds[0].poincare[0];
    uint64_t u;
    memcpy(&u, &p0, sizeof u);
    for (int j = 0; j < 8; j++)
        assert_int_equal(bin[16 + j], (unsigned char)(u >> (8 * j)));
    /* the infinity in the fixture's spectrum_y2 is stored as NaN (null in the inline form) */
    rbs_results *q = NULL;
    if (rbs_results_parse_bulk(&q, js, jl, bin, bl, 0, "results.json", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    assert_true(isnan(q->methods[0].speeds[0].spectrum_y2[2]));
    assert_true(q->methods[1].hist[0].data[63] == r->methods[1].hist[0].data[63]);
    rbs_results_free(q);
    /* SKIP_BULK: no sidecar needed, the arrays are empty, the rest is there */
    assert_int_equal(rbs_results_parse_bulk(&q, js, jl, NULL, 0, RBS_RESULTS_SKIP_BULK, "results.json", &err), RBS_OK);
    assert_int_equal(q->methods[0].speeds[1].n_poincare, 0);
    assert_null(q->methods[0].speeds[1].poincare);
    assert_int_equal(q->methods[0].speeds[1].n_spectrum, 0);
    assert_int_equal(q->methods[1].hist[0].n, 0);
    assert_true(q->methods[0].events[RBS_EV_CRITICAL].value == 130.0);
    assert_int_equal(q->methods[0].speeds[1].period, 3);
    rbs_results_free(q);
    /* without the sidecar's bytes */
    expect_bulk_error(js, jl, NULL, 0, "results.json: sidecar: names the sidecar results.bin");
    assert_int_equal(rbs_results_parse(&q, js, jl, "results.json", &err), RBS_EPARSE);
    /* a sidecar of another length, or with other bytes */
    expect_bulk_error(js, jl, bin, bl - 8, "results.json: sidecar.bytes: results.bin is");
    unsigned char *b2 = malloc(bl);
    memcpy(b2, bin, bl);
    b2[bl / 2] ^= 0x10;
    expect_bulk_error(js, jl, b2, bl, "results.json: sidecar.sha256: results.bin has SHA-256 ");
    /* a damaged header or an infinity, with a matching hash: still refused */
    char hex[65], oldhex[65];
    assert_int_equal(rbs_hash_buffer(bin, bl, oldhex, &err), RBS_OK);
    memcpy(b2, bin, bl);
    b2[3] = 'X';
    assert_int_equal(rbs_hash_buffer(b2, bl, hex, &err), RBS_OK);
    char *t = test_subst(js, oldhex, hex);
    expect_bulk_error(t, strlen(t), b2, bl, "sidecar: results.bin: not a version 1 sidecar (header)");
    free(t);
    memcpy(b2, bin, bl);
    const double inf = INFINITY;
    memcpy(&u, &inf, sizeof u);
    for (int j = 0; j < 8; j++)
        b2[16 + 8 + j] = (unsigned char)(u >> (8 * j));
    assert_int_equal(rbs_hash_buffer(b2, bl, hex, &err), RBS_OK);
    t = test_subst(js, oldhex, hex);
    expect_bulk_error(t, strlen(t), b2, bl, "methods.vp.speeds[0].poincare[0][1]: infinite (sidecar byte 24)");
    free(t);
    free(b2);
    /* references outside the sidecar, misaligned, or not whole rows; a bad sidecar record; a reference in a
     * file that names no sidecar */
    static const subst_case cases[] = {
        {"\"offset\": 16,", "\"offset\": 99999999,",
         "methods.vp.speeds[0].poincare: offset 99999999, count 24: not 8-byte aligned data inside the sidecar"},
        {"\"offset\": 16,", "\"offset\": 20,", "offset 20, count 24: not 8-byte aligned"},
        {"\"offset\": 16, \"count\": 24", "\"offset\": 16, \"count\": 23",
         "methods.vp.speeds[0].poincare: count 23 is not a positive multiple of 8"},
        {"\"file\": \"results.bin\"", "\"file\": \"../results.bin\"", "sidecar.file: must be a plain file name"},
        {"\"version\": 1", "\"version\": 2", "sidecar.version: 2: this reader knows version 1"},
        {"\"sidecar\": {", "\"sidecar_was\": {",
         "methods.vp.speeds[0].poincare: refers to the sidecar, but the file names none"},
    };
    for (size_t i = 0; i < NCASES(cases); i++) {
        t = test_subst(js, cases[i].from, cases[i].to);
        expect_bulk_error(t, strlen(t), bin, bl, cases[i].expect);
        free(t);
    }
    free(js);
    free(bin);
    rbs_results_free(r);
}

/* Full spectra (issue 23): written when a speed has them, read back value for value (NaN as null), optional
 * (a file without them reads with none), refused when the two arrays differ in length or are not
 * 2 n_spectrum - 1 long, and a negative amplitude is refused with its path. */
static void add_fullspec(rbs_speed_result *s)
{
    s->n_fullspec = 2 * s->n_spectrum - 1;
    s->fullspec_disk = malloc(s->n_fullspec * sizeof(double));
    s->fullspec_journal = malloc(s->n_fullspec * sizeof(double));
    assert_non_null(s->fullspec_disk);
    assert_non_null(s->fullspec_journal);
    for (size_t k = 0; k < s->n_fullspec; k++) {
        s->fullspec_disk[k] = 0.0125 * (double)(k + 1) / 3.0;
        s->fullspec_journal[k] = k == 3 ? NAN : exp(-0.37 * (double)k) / 7.0;
    }
}

static void test_fullspec_roundtrip(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    rbs_speed_result *s = &r->methods[RBS_METHOD_VP].speeds[0];
    add_fullspec(s);
    rbs_results *q = reparse(r, "fs.json", NULL);
    const rbs_speed_result *t = &q->methods[RBS_METHOD_VP].speeds[0];
    assert_int_equal(t->n_fullspec, 2 * s->n_spectrum - 1);
    for (size_t k = 0; k < t->n_fullspec; k++) {
        assert_true(t->fullspec_disk[k] == s->fullspec_disk[k]);
        if (k == 3)
            assert_true(isnan(t->fullspec_journal[k]));
        else
            assert_true(t->fullspec_journal[k] == s->fullspec_journal[k]);
    }
    assert_int_equal(q->methods[RBS_METHOD_VP].speeds[1].n_fullspec, 0); /* the other speed has none */
    assert_null(q->methods[RBS_METHOD_VP].speeds[1].fullspec_disk);
    rbs_results_free(q);
    /* the journal's array one bin short: refused, naming both lengths */
    char *txt = dump(r, 0);
    rbs_results_free(r);
    const char *key = "\"full_spectrum_journal\": [";
    char *p = strstr(txt, key);
    assert_non_null(p);
    char *comma = strchr(p + strlen(key), ',');
    assert_non_null(comma);
    memmove(p + strlen(key), comma + 1, strlen(comma + 1) + 1); /* drop the first value */
    rbs_results *bad = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    assert_refused(rbs_results_parse(&bad, txt, strlen(txt), "fs.json", &err), &bad, &err,
                   "full_spectrum_journal: 8 bins and full_spectrum_disk 9: both must be 2 x 5 - 1");
    free(txt);
    /* both arrays equally long but not 2 n - 1 */
    r = make_results();
    s = &r->methods[RBS_METHOD_VP].speeds[0];
    add_fullspec(s);
    s->n_fullspec = 7;
    txt = dump(r, 0);
    rbs_results_free(r);
    rbs_error_clear(&err);
    assert_refused(rbs_results_parse(&bad, txt, strlen(txt), "fs.json", &err), &bad, &err,
                   "7 bins and full_spectrum_disk 7: both must be 2 x 5 - 1");
    free(txt);
    /* a negative amplitude */
    r = make_results();
    s = &r->methods[RBS_METHOD_VP].speeds[0];
    add_fullspec(s);
    s->fullspec_disk[2] = -0.0417;
    txt = dump(r, 0);
    rbs_results_free(r);
    rbs_error_clear(&err);
    assert_refused(rbs_results_parse(&bad, txt, strlen(txt), "fs.json", &err), &bad, &err,
                   "methods.vp.speeds[0].full_spectrum_disk[2]: -0.0417: an amplitude must be >= 0");
    free(txt);
}

/* A bad element deep in a long array still names its exact path (the reader builds the path of an element
 * only once it fails; issue 23): a negative bin far into spectrum_y2 and full_spectrum_journal of the second
 * method's second speed, and a mistyped Poincare coordinate in the inline form. */
static void long_spectra(rbs_speed_result *s, size_t n)
{
    free(s->spectrum_y1);
    free(s->spectrum_y2);
    s->n_spectrum = n;
    s->spectrum_y1 = malloc(n * sizeof(double));
    s->spectrum_y2 = malloc(n * sizeof(double));
    assert_non_null(s->spectrum_y1);
    assert_non_null(s->spectrum_y2);
    for (size_t k = 0; k < n; k++) {
        s->spectrum_y1[k] = 0.0213 / (double)(k + 1);
        s->spectrum_y2[k] = k == 517 ? NAN : 0.0371 / (double)(k + 2);
    }
    add_fullspec(s);
}

static void expect_dump_refused(rbs_results *r, const char *expect)
{
    char *txt = dump(r, 0);
    rbs_results_free(r);
    rbs_results *bad = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    assert_refused(rbs_results_parse(&bad, txt, strlen(txt), "deep.json", &err), &bad, &err, expect);
    free(txt);
}

static void test_deep_paths(void **state)
{
    (void)state;
    /* the long arrays read back as they are (NaN in spectrum_y2 and full_spectrum_journal is allowed) */
    rbs_results *r = make_results();
    long_spectra(&r->methods[RBS_METHOD_TRAD].speeds[1], 1237);
    rbs_results *q = reparse(r, "deep.json", NULL);
    assert_int_equal(q->methods[RBS_METHOD_TRAD].speeds[1].n_spectrum, 1237);
    assert_int_equal(q->methods[RBS_METHOD_TRAD].speeds[1].n_fullspec, 2473);
    rbs_results_free(q);
    rbs_results_free(r);
    /* a negative bin far into spectrum_y2 (the message in full, byte for byte) */
    r = make_results();
    long_spectra(&r->methods[RBS_METHOD_TRAD].speeds[1], 1237);
    r->methods[RBS_METHOD_TRAD].speeds[1].spectrum_y2[1093] = -0.0385;
    char *txt = dump(r, 0);
    rbs_results *bad = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    assert_int_equal(rbs_results_parse(&bad, txt, strlen(txt), "deep.json", &err), RBS_EPARSE);
    assert_null(bad);
    assert_string_equal(err.msg,
                        "deep.json: methods.traditional.speeds[1].spectrum_y2[1093]: -0.0385: an amplitude must be >= 0");
    free(txt);
    rbs_results_free(r);
    /* the first bad element is the one named, not a later one */
    r = make_results();
    long_spectra(&r->methods[RBS_METHOD_TRAD].speeds[1], 1237);
    r->methods[RBS_METHOD_TRAD].speeds[1].spectrum_y1[1236] = -7.25;
    r->methods[RBS_METHOD_TRAD].speeds[1].spectrum_y2[20] = -1.5;
    expect_dump_refused(r, "deep.json: methods.traditional.speeds[1].spectrum_y1[1236]: -7.25: an amplitude must be >= 0");
    /* a negative bin deep in the full spectrum of the journal */
    r = make_results();
    long_spectra(&r->methods[RBS_METHOD_TRAD].speeds[1], 1237);
    r->methods[RBS_METHOD_TRAD].speeds[1].fullspec_journal[2468] = -0.00919;
    expect_dump_refused(r, "deep.json: methods.traditional.speeds[1].full_spectrum_journal[2468]: -0.00919: an amplitude "
                           "must be >= 0");
    /* an amplitude member after good ones */
    r = make_results();
    r->methods[RBS_METHOD_TRAD].speeds[1].comp_half[1] = -3.75e-7;
    expect_dump_refused(r, "deep.json: methods.traditional.speeds[1].component_half.y2: -3.75e-07: an amplitude must be "
                           ">= 0");
    /* a mistyped coordinate in an inline row */
    r = make_results();
    json_t *root = dump_tree(r);
    json_t *pc = json_object_get(
        json_array_get(json_object_get(json_object_get(json_object_get(root, "methods"), "traditional"), "speeds"), 1),
        "poincare");
    assert_true(json_is_array(pc));
    assert_int_equal(json_array_set_new(json_array_get(pc, 2), 5, json_string("0.3x")), 0);
    assert_refused(parse_tree(root, "deep.json", &q, &err), &q, &err,
                   "deep.json: methods.traditional.speeds[1].poincare[2][5]: expected a number or null, found string");
    assert_string_equal(err.msg, "deep.json: methods.traditional.speeds[1].poincare[2][5]: expected a number or null, found string");
    /* a row one short: the missing coordinate's path */
    root = dump_tree(r);
    pc = json_object_get(
        json_array_get(json_object_get(json_object_get(json_object_get(root, "methods"), "traditional"), "speeds"), 1),
        "poincare");
    assert_int_equal(json_array_remove(json_array_get(pc, 1), 7), 0);
    assert_refused(parse_tree(root, "deep.json", &q, &err), &q, &err, "x");
    assert_string_equal(err.msg, "deep.json: methods.traditional.speeds[1].poincare[1]: expected 8 numbers, found 7");
    rbs_results_free(r);
}

TEST_MAIN(cmocka_unit_test(test_deep_paths), cmocka_unit_test(test_fullspec_roundtrip), cmocka_unit_test(test_roundtrip_bytes), cmocka_unit_test(test_mask_timings), cmocka_unit_test(test_errors),
          cmocka_unit_test(test_bad_inputs), cmocka_unit_test(test_one_method), cmocka_unit_test(test_csv),
          cmocka_unit_test(test_every_field_required), cmocka_unit_test(test_criteria_roundtrip),
          cmocka_unit_test(test_criteria_errors), cmocka_unit_test(test_criteria_none),
          cmocka_unit_test(test_coastdown_optional), cmocka_unit_test(test_floquet_roundtrip),
          cmocka_unit_test(test_floquet_errors), cmocka_unit_test(test_sweep_recorded),
          cmocka_unit_test(test_sweep_recorded_errors), cmocka_unit_test(test_value_checks), cmocka_unit_test(test_sidecar))
