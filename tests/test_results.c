/* test_results.c — results.json writer and reader (src/io/results.c): write -> read -> write is
 * byte-identical, NaN never becomes a number, masked timings, atomic write leaves nothing on failure,
 * and malformed or mistyped input gives an error that names the JSON path; every row of
 * RBS_SPEED_FIELDS is required by the reader and named in its messages; the CSV table has the columns
 * and number formats it had when it was written by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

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
        M->linear_critical = m ? NAN : 301.25;
        M->events[RBS_EV_CRITICAL].value = 300.0 + m;
        snprintf(M->events[RBS_EV_CRITICAL].rule, 256, "largest 1x");
        snprintf(M->events[RBS_EV_CRITICAL].evidence, 512, "peak 0.5 at 300");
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

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long L = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)L + 1);
    assert_int_equal(fread(b, 1, (size_t)L, f), (size_t)L);
    b[L] = '\0';
    fclose(f);
    *n = (size_t)L;
    return b;
}

static void test_roundtrip_bytes(void **state)
{
    (void)state;
    char dir[] = "/tmp/rbs_test_results.XXXXXX";
    assert_non_null(mkdtemp(dir));
    char p1[256], p2[256];
    snprintf(p1, sizeof p1, "%s/a.json", dir);
    snprintf(p2, sizeof p2, "%s/b.json", dir);
    rbs_results *r = make_results();
    rbs_error err;
    assert_int_equal(rbs_results_write(r, p1, 0, &err), RBS_OK);
    rbs_results *q = NULL;
    int st = rbs_results_read(&q, p1, &err);
    if (st != RBS_OK)
        fail_msg("%s", err.msg);
    assert_int_equal(rbs_results_write(q, p2, 0, &err), RBS_OK);
    size_t n1, n2;
    char *a = slurp(p1, &n1), *b = slurp(p2, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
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
    /* the folder holds no temporary files */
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

/* Parse text made from the valid dump with one substitution; expect failure naming `expect`. */
static void expect_error(const char *from, const char *to, const char *expect)
{
    rbs_results *r = make_results();
    char *s = dump(r, 0);
    rbs_results_free(r);
    char *at = strstr(s, from);
    if (!at)
        fail_msg("pattern not in dump: %s", from);
    size_t nf = strlen(from), nt = strlen(to), n = strlen(s);
    char *t = malloc(n - nf + nt + 1);
    memcpy(t, s, (size_t)(at - s));
    memcpy(t + (at - s), to, nt);
    memcpy(t + (at - s) + nt, at + nf, n - (size_t)(at - s) - nf + 1);
    rbs_results *q = NULL;
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_results_parse(&q, t, strlen(t), "results.json", &err);
    assert_int_not_equal(st, RBS_OK);
    assert_null(q);
    if (!strstr(err.msg, expect))
        fail_msg("message \"%s\" does not contain \"%s\"", err.msg, expect);
    free(s);
    free(t);
}

static void test_errors(void **state)
{
    (void)state;
    expect_error("\"x1\": 0.033333333333333333", "\"x1\": \"big\"",
                 "results.json: methods.vp.speeds[0].amplitude.x1: expected a number or null, found string");
    expect_error("\"tool_version\": \"0.1.0\",", "", "results.json: tool_version: missing (expected a string)");
    expect_error("\"motion\": \"period-n\"", "\"motion\": \"wobbly\"", "methods.vp.speeds[1].motion: expected one of");
    expect_error("\"revolutions\": 20", "\"revolutions\": 20.5", "sweep.revolutions: expected a whole number");
    expect_error("\"revolutions\": 20", "\"revolutions\": -1", "sweep.revolutions: -1 out of range");
    expect_error("\"start\": 90.0", "\"start\": null", "sweep.start: expected a number, found null");
    expect_error("\"stand_in\": true", "\"stand_in\": 1", "variant.samples.stand_in: expected true or false");
    expect_error("\"e_formula\": \"childs\"", "\"e_formula\": \"other\"", "variant.e_formula: expected \"childs\"");
    expect_error("\"bifurcation_speed_reason\"", "\"bifurcation_speed_reasons\"",
                 "methods.vp.events.bifurcation_speed_reason: missing");
    expect_error("\"start_state\": [", "\"start_state\": [1, ", "methods.vp.speeds[0].start_state: expected 12 numbers, found 13");
    expect_error("\"tool_version\"", "\"tool_version\" 3", "results.json:2:17: malformed JSON");
    expect_error("{", "[", "results.json:");
    expect_error("\"kernel\": \"cubic\"", "\"kernel\": \"a-kernel-name-that-is-far-too-long\"",
                 "variant.samples.kernel: string too long");
    expect_error("\"data\": [\n      [", "\"data\": [\n      [1, ", "histories[0].data[0]: expected 8 numbers, found 9");
    expect_error("\"methods\": {", "\"methods\": {\"zz\": 1}, \"methods_old\": {", "methods: neither");
    expect_error("\"linear_critical_speed\": null", "\"linear_critical_speeds\": null",
                 "results.json: methods.vp.linear_critical_speed: missing (expected a number or null)");
    expect_error("\"linear_critical_speed\": 301.25", "\"linear_critical_speed\": true",
                 "results.json: methods.traditional.linear_critical_speed: expected a number or null, found boolean");
}

static void test_bad_inputs(void **state)
{
    (void)state;
    rbs_results *q = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_parse(&q, "", 0, "empty.json", &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "empty.json"));
    assert_int_equal(rbs_results_parse(&q, "{}", 2, "e.json", &err), RBS_EPARSE);
    assert_non_null(strstr(err.msg, "tool_version: missing"));
    assert_int_equal(rbs_results_read(&q, "/nonexistent/results.json", &err), RBS_EIO);
    assert_non_null(strstr(err.msg, "/nonexistent/results.json"));
    /* cannot write into a missing folder; nothing left behind */
    rbs_results *r = make_results();
    assert_int_equal(rbs_results_write(r, "/nonexistent-dir/results.json", 0, &err), RBS_EIO);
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
    char *a = dump(r, 0);
    assert_null(strstr(a, "\"traditional\""));
    rbs_results *q = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_parse(&q, a, strlen(a), "x.json", &err), RBS_OK);
    assert_int_equal(q->methods[RBS_METHOD_TRAD].present, 0);
    assert_int_equal(q->methods[RBS_METHOD_VP].present, 1);
    char *b = dump(q, 0);
    assert_string_equal(a, b);
    free(a);
    free(b);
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
    rbs_error err;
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
    char *s = dump(r, 0);
    rbs_results_free(r);
    json_error_t je;
    json_t *root = json_loads(s, 0, &je);
    assert_non_null(root);
    free(s);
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
    char *t = json_dumps(root, JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17));
    json_decref(root);
    rbs_results *q = NULL;
    rbs_error_clear(err);
    int st = rbs_results_parse(&q, t, strlen(t), "r.json", err);
    free(t);
    rbs_results_free(q);
    return st;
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
            if (!(f->keys && !f->keys[0])) { /* an element of a JSON array cannot go missing alone */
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
    rbs_floquet_event *F = &M->floquet;
    F->computed = 1;
    F->ev.value = 746.16287724;
    snprintf(F->ev.rule, sizeof F->ev.rule, "first |mu| = 1");
    snprintf(F->ev.evidence, sizeof F->ev.evidence, "max |mu| = 0.999996 at 746.1606");
    F->type = RBS_BIF_NEIMARK_SACKER;
    F->bracket = 0.0045;
    F->mu_re = -0.8391280763528908;
    F->mu_im = 0.5439349640806146;
    F->mu_abs = 1.000000586836369;
    F->ratio = 0.40846696939097965;
    F->line_order = 0.40846696939097965;
    F->line_share = 0.9124338895898105;
    F->sweep_line_order = 0.4;
    F->sweep_line_speed = 760.0;
    F->criticality = RBS_CRIT_SUPERCRITICAL;
    F->crit_jump = 0.0;
    F->crit_slope = 0.00527;
    F->crit_used = 3;
    snprintf(F->hysteresis_reason, sizeof F->hysteresis_reason, "no coast-down branch");
    F->orbits = 10;
    F->failures = 1;
    F->max_iterations = 3;
    F->max_residual = 7.85e-12;
    F->nfev = 14312;
    F->locate_solves = 5;
    F->cpu_seconds = 0.0371;
    F->n_crossings = 2;
    F->crossings[0] = (rbs_floquet_crossing){746.16287724, 0.0045, RBS_BIF_NEIMARK_SACKER, 1, -0.839, 0.544, 0.408};
    F->crossings[1] = (rbs_floquet_crossing){1187.25, 0.0071, RBS_BIF_PERIOD_DOUBLING, -1, -1.0, 0.0, 0.5};
    /* traditional: computed, no loss */
    rbs_floquet_event *G = &r->methods[RBS_METHOD_TRAD].floquet;
    G->computed = 1;
    snprintf(G->ev.reason, sizeof G->ev.reason, "max |mu| stays below 1");
    snprintf(G->hysteresis_reason, sizeof G->hysteresis_reason, "no loss of synchronous stability");
}

static void test_floquet_roundtrip(void **state)
{
    (void)state;
    rbs_results *r = make_results();
    set_floquet(r);
    char *a = dump(r, 0);
    rbs_results *q = NULL;
    rbs_error err;
    if (rbs_results_parse(&q, a, strlen(a), "f.json", &err) != RBS_OK)
        fail_msg("%s", err.msg);
    char *b = dump(q, 0);
    assert_string_equal(a, b);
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
    assert_int_equal(F->type, RBS_BIF_NEIMARK_SACKER);
    assert_int_equal(F->criticality, RBS_CRIT_SUPERCRITICAL);
    assert_true(isnan(F->hysteresis) && isnan(F->return_speed));
    assert_string_equal(F->hysteresis_reason, "no coast-down branch");
    assert_int_equal(F->n_crossings, 2);
    assert_int_equal(F->crossings[1].type, RBS_BIF_PERIOD_DOUBLING);
    assert_int_equal(F->crossings[1].direction, -1);
    assert_true(F->crossings[1].speed == 1187.25);
    assert_int_equal(F->nfev, 14312UL);
    assert_true(F->cpu_seconds == 0.0371);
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
    free(b);
    /* masked timings: the pass's CPU seconds are a timing */
    b = dump(r, 1);
    assert_non_null(strstr(b, "\"floquet\": {\n    \"cpu_seconds\": 0.0"));
    assert_null(strstr(b, "0.0371"));
    free(b);
    rbs_results_free(q);
    /* results without the Floquet analysis (older files) read back as not computed */
    rbs_results *plain = make_results();
    char *c = dump(plain, 0);
    assert_null(strstr(c, "floquet"));
    assert_int_equal(rbs_results_parse(&q, c, strlen(c), "p.json", &err), RBS_OK);
    assert_int_equal(q->methods[RBS_METHOD_VP].floquet.computed, 0);
    assert_true(isnan(q->methods[RBS_METHOD_VP].floquet.ev.value));
    rbs_results_free(q);
    rbs_results_free(plain);
    free(c);
    free(a);
    rbs_results_free(r);
}

/* Mistyped Floquet values are errors naming their path. */
static void floquet_bad(const char *from, const char *to, const char *want)
{
    rbs_results *r = make_results();
    set_floquet(r);
    char *a = dump(r, 0);
    rbs_results_free(r);
    char *at = strstr(a, from);
    assert_non_null(at);
    size_t nf = strlen(from), nt = strlen(to), n = strlen(a);
    char *t = malloc(n - nf + nt + 1);
    memcpy(t, a, (size_t)(at - a));
    memcpy(t + (at - a), to, nt);
    memcpy(t + (at - a) + nt, at + nf, n - (size_t)(at - a) - nf + 1);
    rbs_results *q = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_parse(&q, t, strlen(t), "f.json", &err), RBS_EPARSE);
    if (!strstr(err.msg, want))
        fail_msg("message \"%s\" does not contain \"%s\"", err.msg, want);
    assert_null(q);
    free(t);
    free(a);
}

static void test_floquet_errors(void **state)
{
    (void)state;
    floquet_bad("\"type\": \"neimark-sacker\"", "\"type\": \"hopf\"",
                "methods.vp.synchronous_stability_loss.type: expected one of none, neimark-sacker, period-doubling, fold");
    floquet_bad("\"criticality\": \"supercritical\"", "\"criticality\": 2",
                "methods.vp.synchronous_stability_loss.criticality: expected a string");
    floquet_bad("\"direction\": \"regain\"", "\"direction\": \"up\"",
                "synchronous_stability_loss.crossings[1].direction: expected \"loss\" or \"regain\"");
    floquet_bad("\"status\": \"failed\"", "\"status\": \"maybe\"", "methods.vp.speeds[1].floquet.status");
    floquet_bad("\"newton_iterations\": 3,", "\"newton_iterations\": -3,",
                "methods.vp.speeds[0].floquet.newton_iterations: -3 out of range");
    floquet_bad("\"multipliers_re\": [", "\"multipliers_re\": [1.5, ",
                "methods.vp.speeds[0].floquet.multipliers_re: expected 12 numbers, found 13");
    floquet_bad("\"speed_reason\": \"max |mu| stays below 1\",", "",
                "methods.traditional.synchronous_stability_loss.speed_reason: missing");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip_bytes), cmocka_unit_test(test_mask_timings),
        cmocka_unit_test(test_errors),          cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_one_method),      cmocka_unit_test(test_csv),
        cmocka_unit_test(test_every_field_required),
        cmocka_unit_test(test_floquet_roundtrip),   cmocka_unit_test(test_floquet_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
