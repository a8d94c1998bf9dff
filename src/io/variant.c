/* variant.c — the pump-variant INI reader (doc/method.md §8) on top of inih: the entry points
 * (rbs_variant_parse, rbs_variant_load and their case forms), the defaults, the checks across keys (operating
 * range, design unbalance, the chosen bearing model's keys), the bearing data table of [bearing] model =
 * table, and the release. The pieces: variant_keys.c (the key table and the key reference), variant_ini.c
 * (the line reader, the speeds with units, the handler and each key's value), variant_cases.c (the review
 * cases: [case NAME] sections, the standard and sensitivity cases), variant_describe.c (the variant
 * described in the results: hashes, parameters, seal notes).
 *
 * Method: parse_text sets the defaults and builds the key table, registers the [case NAME] headers, runs
 * inih once over the text (rbs_vr_reader, rbs_vr_handler; the first error of the file is reported), adds
 * the standard and sensitivity cases, applies the wanted case's overrides, then checks what no single key
 * can. Bad input: file:line, key and allowed range (rbs_error). References: doc/method.md §8, §8.1. */
#include "rbs/variant.h"

#include <ctype.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/bearing_csv.h"
#include "rbs/bearing_model.h"
#include "rbs/bearing_table.h"
#include "rbs/file.h"
#include "rbs/rotor_type.h"
#include "rbs/samples.h"
#include "rbs/seal_model.h"
#include "rbs/unbalance.h"

#include "variant_priv.h"

/* Line of the first of up to three "section.key" names that the file gives (0 when none is given). */
static long given_line(const parse_state *ps, const char *a, const char *b, const char *c)
{
    const char *keys[3] = {a, b, c};
    for (int j = 0; j < 3; j++) {
        if (!keys[j])
            continue;
        const char *dot = strchr(keys[j], '.');
        char sec[32];
        snprintf(sec, sizeof sec, "%.*s", (int)(dot - keys[j]), keys[j]);
        long l = rbs_vr_key_line(ps, sec, dot + 1);
        if (l)
            return l;
    }
    return 0;
}

static void set_defaults(rbs_variant *v, const char *name)
{
    memset(v, 0, sizeof *v);
    rbs_model_default(&v->model);
    v->sweep = (rbs_sweep_settings){.start = 90, .stop = 1500, .step = 10, .revolutions = 450, .transient = 300,
                                    .tolerance = 1e-8, .mode = RBS_MODE_CONTINUATION};
    snprintf(v->template_name, sizeof v->template_name, "design-review");
    const double sp[5] = {300, 880, 1250, 1330, 1400};
    memcpy(v->report_speeds, sp, sizeof sp);
    v->n_report_speeds = 5;
    rbs_criteria_default(&v->criteria);
    v->operating = (rbs_operating_range){.given = 0, .rated = NAN, .min = NAN, .max = NAN, .trip = NAN};
    v->bearing_clearance_min = v->bearing_clearance_max = v->viscosity_hot = v->viscosity_cold = NAN;
    v->sens_step = 0.15;
    /* default name: file name without folder and .ini */
    const char *b = strrchr(name, '/');
    b = b ? b + 1 : name;
    snprintf(v->name, sizeof v->name, "%s", b);
    char *dot = strrchr(v->name, '.');
    if (dot && !strcmp(dot, ".ini"))
        *dot = '\0';
    for (char *c = v->name; *c; c++)
        if (!(isalnum((unsigned char)*c) || *c == '-' || *c == '_' || *c == '.'))
            *c = '_';
    snprintf(v->samples_path, sizeof v->samples_path, "%s-samples.csv", v->name);
}

/* [operating]: rated, min and max are required once the section is given; trip defaults to max;
 * min <= rated <= max <= trip, all inside the sweep. */
static int check_operating(const parse_state *ps, rbs_variant *v)
{
    static const char *keys[4] = {"min_speed", "rated_speed", "max_speed", "trip_speed"};
    rbs_operating_range *op = &v->operating;
    double *val[4] = {&op->min, &op->rated, &op->max, &op->trip};
    long line[4], first = 0;
    for (int i = 0; i < 4; i++) {
        line[i] = rbs_vr_key_line(ps, "operating", keys[i]);
        if (line[i] && (!first || line[i] < first))
            first = line[i];
    }
    if (!first) {
        op->given = 0;
        return RBS_OK;
    }
    for (int i = 0; i < 3; i++)
        if (!line[i])
            return rbs_error_set(ps->err, RBS_EINVAL,
                                 "%s:%ld: [operating] needs rated_speed, min_speed and max_speed (operating.%s is "
                                 "missing; trip_speed defaults to max_speed)", ps->name, first, keys[i]);
    if (!line[3])
        op->trip = op->max;
    op->given = 1;
    for (int i = 0; i + 1 < 4; i++)
        if (!(*val[i] <= *val[i + 1])) {
            const int j = line[i + 1] ? i + 1 : i; /* the later key of the pair that the file gives */
            const long l = line[j] > line[i] || !line[i] ? line[j] : line[i];
            return rbs_error_set(ps->err, RBS_EINVAL,
                                 "%s:%ld: operating.%s = %.6g rad/s (%.6g rpm) must be <= operating.%s = %.6g rad/s "
                                 "(%.6g rpm)%s (allowed min_speed <= rated_speed <= max_speed <= trip_speed)",
                                 ps->name, l, keys[i], *val[i], *val[i] * 60.0 / (2.0 * M_PI), keys[i + 1],
                                 *val[i + 1], *val[i + 1] * 60.0 / (2.0 * M_PI),
                                 i + 1 == 3 && !line[3] ? " (trip_speed defaults to max_speed)" : "");
        }
    const rbs_sweep_settings *s = &v->sweep;
    for (int i = 0; i < 4; i++)
        if (*val[i] < s->start - 1e-9 || *val[i] > s->stop + 1e-9)
            return rbs_error_set(ps->err, RBS_EINVAL,
                                 "%s:%ld: operating.%s = %.6g rad/s (%.6g rpm) is outside the sweep %g .. %g rad/s "
                                 "(allowed sweep.start <= speed <= sweep.stop)",
                                 ps->name, line[i] ? line[i] : line[2], keys[i], *val[i],
                                 *val[i] * 60.0 / (2.0 * M_PI), s->start, s->stop);
    return RBS_OK;
}

/* [rotor] unbalance: not with e1, needs the maximum continuous speed; sets model.rotor.e1 (inside e1's
 * range) from the rule (doc/method.md §3.7). */
static int check_unbalance(const parse_state *ps, rbs_variant *v)
{
    const long lu = rbs_vr_key_line(ps, "rotor", "unbalance");
    if (!lu)
        return RBS_OK;
    const long le = rbs_vr_key_line(ps, "rotor", "e1");
    if (le)
        return rbs_error_set(ps->err, RBS_EINVAL,
                             "%s:%ld: rotor.unbalance (line %ld) and rotor.e1 (line %ld) both given; allowed one of "
                             "them", ps->name, lu > le ? lu : le, lu, le);
    if (!v->operating.given)
        return rbs_error_set(ps->err, RBS_EINVAL,
                             "%s:%ld: rotor.unbalance needs the maximum continuous speed N of the rule: give "
                             "[operating] rated_speed, min_speed and max_speed", ps->name, lu);
    const rbs_rotor_params *rp = &v->model.rotor;
    double e1;
    rbs_error tmp;
    rbs_error_clear(&tmp);
    if (rbs_unbalance_e1(&v->unbalance, rp->m1 + rp->m2 + rp->m3, rp->m1, v->operating.max, &e1, &tmp) != RBS_OK)
        return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: rotor.unbalance: %s", ps->name, lu, tmp.msg);
    if (!(e1 <= 1e-2))
        return rbs_error_set(ps->err, RBS_EINVAL,
                             "%s:%ld: rotor.unbalance gives e1 = %g m at the disk (allowed 0 <= e1 <= 0.01 m)", ps->name,
                             lu, e1);
    v->model.rotor.e1 = e1;
    return RBS_OK;
}

/* 1 when case c (may be NULL) overrides [section] key */
static int case_gives(const rbs_variant_case *c, const char *section, const char *key)
{
    char full[160];
    snprintf(full, sizeof full, "%s.%s", section, key);
    for (size_t q = 0; c && q < c->n; q++)
        if (!strcmp(c->over[q].key, full))
            return 1;
    return 0;
}

/* The bearing model's keys: every [bearing] key of a model the file (or the case) gives is a key of the chosen
 * model, and the model's required keys are given. A case that switches the model (bearing.model = table in
 * [case NAME]) leaves the variant's keys of its own model (base_bt, the model without the case) unused: only
 * the keys the case itself gives must be the case model's. */
static int check_model_keys(parse_state *ps, rbs_variant *v, const rbs_bearing_type *base_bt,
                            const rbs_variant_case *c)
{
    const rbs_bearing_type *bt = rbs_bearing_params_type(&v->model.bearing);
    const long lm = rbs_vr_key_line(ps, "bearing", "model");
    char own[256] = "";
    for (size_t j = 0; j < bt->n_params; j++) {
        const size_t u = strlen(own);
        snprintf(own + u, sizeof own - u, " %s", bt->params[j].key);
    }
    for (size_t i = ps->kt.model_lo; i < ps->kt.model_hi; i++) {
        const rbs_model_param *p = rbs_vr_row_param(&ps->kt, i, bt);
        if (ps->key_line[i] && !p && base_bt && base_bt != bt && rbs_vr_row_param(&ps->kt, i, base_bt) &&
            !case_gives(c, "bearing", ps->kt.k[i].key))
            continue; /* the variant's key of its own model, which the case replaced */
        if (ps->key_line[i] && !p)
            return rbs_error_set(ps->err, RBS_EINVAL,
                                 "%s:%ld: bearing.%s is not a key of [bearing] model = %s (its keys:%s)", ps->name,
                                 ps->key_line[i], ps->kt.k[i].key, bt->name, own);
        if (p && p->required && !ps->key_line[i])
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: [bearing] model = %s needs bearing.%s (%s)", ps->name,
                                 lm, bt->name, p->key, p->help);
    }
    return RBS_OK;
}

/* The rotor topology's keys: a [rotor] key the file gives is one of the chosen topology's: a key of another
 * topology (rows [rotor_lo, rotor_hi): jeffcott's ks, q) is refused for one without it, and a topology with its
 * own parameter table (jeffcott) refuses the default topology's keys it does not read (m2, k2, ...). model and
 * unbalance are every topology's. */
static int check_rotor_keys(parse_state *ps, rbs_variant *v)
{
    const rbs_rotor_type *rt = rbs_rotor_params_type(&v->model.rotor);
    for (size_t i = 0; i < ps->kt.n; i++) {
        const keydef *k = &ps->kt.k[i];
        if (!ps->key_line[i] || strcmp(k->section, "rotor") || k->type == T_ROTORMODEL || k->type == T_UNBALANCE)
            continue;
        const int own = i >= ps->kt.rotor_lo && i < ps->kt.rotor_hi;
        if ((own || rt->params) && !rbs_rotor_type_param(rt, k->key)) {
            char keys[256] = "";
            for (size_t j = 0; j < rt->n_params; j++) {
                const size_t u = strlen(keys);
                snprintf(keys + u, sizeof keys - u, " %s", rt->params[j].key);
            }
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: rotor.%s is not a key of [rotor] model = %s%s%s%s",
                                 ps->name, ps->key_line[i], k->key, rt->name, rt->params ? " (its keys:" : "",
                                 keys, rt->params ? ")" : "");
        }
    }
    return RBS_OK;
}

/* The variant in buf with case want applied (NULL: none). */
static int parse_text(rbs_variant *v, const char *buf, size_t len, const char *name, const char *want, rbs_error *err)
{
    set_defaults(v, name);
    snprintf(v->path, sizeof v->path, "%s", name);
    parse_state ps = {.v = v, .name = name, .err = err, .st = RBS_OK, .buf = buf, .len = len, .want_case = want};
    rbs_vr_keys_build(&ps.kt);
    for (size_t i = 0; i < len; i++)
        if (buf[i] == '\0')
            return rbs_error_set(err, RBS_EPARSE, "%s: binary content (NUL byte at offset %zu); expected an INI text file",
                                 name, i);
    int st = rbs_vr_scan_cases(&ps);
    if (st != RBS_OK)
        return st;
    int r = ini_parse_stream(rbs_vr_reader, &ps, rbs_vr_handler, &ps);
    /* inih goes on after a syntax error, so a value error on a later line (e.g. a key of the section whose
     * header was malformed) must not hide it: report the first error of the file */
    if (r > 0 && (ps.st == RBS_OK || r < ps.err_line)) {
        rbs_error_clear(err); /* the syntax error is the file's first: it replaces a later line's value error */
        return rbs_error_set(err, RBS_EPARSE, "%s:%d: syntax error (expected [section] or key = value)", name, r);
    }
    if (ps.st != RBS_OK)
        return ps.st;
    if (r < 0)
        return rbs_error_set(err, RBS_EIO, "%s: cannot parse (inih error %d)", name, r);
    st = rbs_vr_check_bands(&ps, v);
    if (st == RBS_OK)
        st = rbs_vr_standard_cases(&ps);
    if (st == RBS_OK)
        st = rbs_vr_sensitivity_cases(&ps);
    if (st != RBS_OK)
        return st;
    const rbs_bearing_type *base_bt = rbs_bearing_params_type(&v->model.bearing); /* before the case */
    const rbs_variant_case *applied = NULL;
    if (want && *want) {
        const int j = rbs_vr_find_case(v, want, strlen(want));
        if (j < 0) {
            char list[1024] = "";
            for (size_t q = 0; q < v->n_cases; q++) {
                strncat(list, q ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, v->cases[q].name, sizeof list - strlen(list) - 1);
            }
            return rbs_error_set(err, RBS_EINVAL, "%s: no case \"%.60s\" (the file has %s%s)", name, want,
                                 v->n_cases ? "the cases " : "no cases", list);
        }
        snprintf(v->case_name, sizeof v->case_name, "%s", v->cases[j].name);
        st = rbs_vr_apply_case(&ps, &v->cases[j]);
        if (st != RBS_OK)
            return st;
        applied = &v->cases[j];
    }
    st = check_model_keys(&ps, v, base_bt, applied);
    if (st == RBS_OK)
        st = check_rotor_keys(&ps, v);
    if (st != RBS_OK)
        return st;
    for (size_t i = ps.kt.model_lo; i < ps.kt.model_hi; i++)
        if (ps.kt.k[i].type == T_BTABLE && ps.key_line[i] && rbs_vr_row_param(&ps.kt, i, rbs_bearing_params_type(&v->model.bearing)))
            v->bearing_table_line = ps.key_line[i];
    /* the default samples table follows the variant's name (as documented: <name>-samples.csv), which the
     * file may have set */
    if (!rbs_vr_key_line(&ps, "vp", "samples"))
        snprintf(v->samples_path, sizeof v->samples_path, "%s-samples.csv", v->name);
    /* cross-key rules */
    const rbs_sweep_settings *s = &v->sweep;
    /* a rule between keys names the line of a key the file gives (a default has no line) */
    if (s->stop < s->start)
        return rbs_error_set(err, RBS_EINVAL, "%s:%ld: sweep.stop = %g must be >= sweep.start = %g", name,
                             given_line(&ps, "sweep.stop", "sweep.start", NULL), s->stop, s->start);
    if (s->transient >= s->revolutions)
        return rbs_error_set(err, RBS_EINVAL, "%s:%ld: sweep.transient = %u must be < sweep.revolutions = %u", name,
                             given_line(&ps, "sweep.transient", "sweep.revolutions", NULL), s->transient,
                             s->revolutions);
    {
        rbs_error we;
        rbs_error_clear(&we);
        if (rbs_variant_check_window(s->revolutions, s->transient, "sweep", &we) != RBS_OK)
            return rbs_error_set(err, RBS_EINVAL, "%s:%ld: sweep.revolutions - sweep.transient: %s", name,
                                 given_line(&ps, "sweep.transient", "sweep.revolutions", NULL), we.msg + strlen("sweep: "));
    }
    {
        rbs_error we;
        rbs_error_clear(&we);
        if (rbs_variant_check_speeds(s, "sweep.", &we) != RBS_OK)
            return rbs_error_set(err, RBS_EINVAL, "%s:%ld: %s", name,
                                 given_line(&ps, "sweep.step", "sweep.stop", "sweep.start"), we.msg);
    }
    for (size_t i = 0; i < v->n_report_speeds; i++)
        if (v->report_speeds[i] < s->start - 1e-9 || v->report_speeds[i] > s->stop + 1e-9)
            return rbs_error_set(err, RBS_EINVAL,
                                 "%s:%ld: report.speeds: %g rad/s%s is outside the sweep %g .. %g rad/s "
                                 "(allowed sweep.start <= speed <= sweep.stop)",
                                 name, given_line(&ps, "report.speeds", "sweep.start", "sweep.stop"),
                                 v->report_speeds[i], rbs_vr_key_line(&ps, "report", "speeds") ? "" : " (default)", s->start,
                                 s->stop);
    st = check_operating(&ps, v);
    if (st != RBS_OK)
        return st;
    st = check_unbalance(&ps, v);
    if (st != RBS_OK)
        return st;
    /* the traditional seal must be inside Childs' range over the whole sweep (a dry rotor has no seal force) */
    const double ends[2] = {s->start, s->stop};
    for (int e = 0; e < 2 && rbs_seal_params_type(&v->model.seal)->uses_source; e++) {
        rbs_seal_base b;
        rbs_error tmp;
        rbs_error_clear(&tmp);
        double vz = v->model.trad.v_z;
        if (v->model.trad.v_z_leakage && rbs_model_trad_vz(&v->model, ends[e], &vz, &tmp) != RBS_OK)
            return rbs_error_set(err, RBS_EINVAL, "%s:%ld: %s (seal.inlet_loss = %g, seal.inlet_swirl = %g)", name,
                                 given_line(&ps, "traditional.v_z", "seal.clearance", "seal.inlet_loss"), tmp.msg,
                                 v->model.seal_inlet_loss, v->model.seal_inlet_swirl);
        if (rbs_model_seal_base(&v->model, ends[e], vz, v->model.trad.z, &b, &tmp) != RBS_OK)
            return rbs_error_set(err, RBS_EINVAL, "%s:%ld: [traditional] at %g rad/s: %s", name,
                                 given_line(&ps, "traditional.z", "traditional.v_z", "seal.pressure_drop"), ends[e], tmp.msg);
    }
    return RBS_OK;
}

/* "FILE:LINE: message" -> "FILE:LINE: [case NAME] message" (the case whose overrides broke a rule) */
static void case_prefix(rbs_error *err, const char *name, const char *cname)
{
    if (!err)
        return;
    char m[RBS_ERRMSG_LEN];
    const size_t n = strlen(name);
    const char *p = err->msg;
    size_t at = 0;
    if (!strncmp(p, name, n) && p[n] == ':') {
        const char *q = p + n + 1;
        while (isdigit((unsigned char)*q))
            q++;
        if (*q == ':')
            at = (size_t)(q - p) + 1 + (q[1] == ' ');
    }
    if (at && strstr(p + at, "[case ") == p + at)
        return; /* already names it */
    snprintf(m, sizeof m, "%.*s%s[case %s] %s", (int)at, p, at ? "" : "", cname, p + at);
    snprintf(err->msg, sizeof err->msg, "%s", m);
}

int rbs_variant_parse_case(rbs_variant *v, const char *buf, size_t len, const char *name, const char *case_name,
                           rbs_error *err)
{
    int st = parse_text(v, buf, len, name, case_name, err);
    if (st != RBS_OK || (case_name && *case_name) || v->n_cases == 0)
        return st;
    /* every case is checked now, so that a run of the cases cannot fail on input after the first is swept */
    rbs_variant *t = malloc(sizeof *t);
    if (!t)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory checking the cases of %s", name);
    for (size_t j = 0; j < v->n_cases && st == RBS_OK; j++) {
        st = parse_text(t, buf, len, name, v->cases[j].name, err);
        if (st != RBS_OK)
            case_prefix(err, name, v->cases[j].name);
    }
    free(t);
    return st;
}

int rbs_variant_parse(rbs_variant *v, const char *buf, size_t len, const char *name, rbs_error *err)
{
    return rbs_variant_parse_case(v, buf, len, name, NULL, err);
}

int rbs_variant_load(rbs_variant *v, const char *path, rbs_error *err)
{
    return rbs_variant_load_case_ex(v, path, NULL, RBS_LOO_VALUES, NULL, err);
}

int rbs_variant_load_case(rbs_variant *v, const char *path, const char *case_name, rbs_error *err)
{
    return rbs_variant_load_case_ex(v, path, case_name, RBS_LOO_VALUES, NULL, err);
}

int rbs_variant_load_ex(rbs_variant *v, const char *path, int loo, volatile const int *cancel, rbs_error *err)
{
    return rbs_variant_load_case_ex(v, path, NULL, loo, cancel, err);
}

/* The bearing model's data (rbs/bearing_model.h): each table-file key of the chosen model read by the io
 * layer (rbs_bearing_csv_read; the path relative to the INI file's folder; the speed column's unit from the
 * choice key its parameter names, "rpm" or rad/s), then the sweep must lie inside the model's speeds. */
static int load_bearing_data(rbs_variant *v, const char *path, rbs_error *err)
{
    rbs_bearing_params *b = &v->model.bearing;
    const rbs_bearing_type *bt = rbs_bearing_params_type(b);
    const long line = v->bearing_table_line;
    for (size_t j = 0; j < bt->n_params; j++) {
        const rbs_model_param *p = &bt->params[j];
        if (p->kind != RBS_PARAM_TABLE)
            continue;
        const char *text = (const char *)b + p->off;
        char full[RBS_PATH_LEN];
        const char *slash = strrchr(path, '/');
        if (text[0] != '/' && slash)
            snprintf(full, sizeof full, "%.*s/%s", (int)(slash - path), path, text);
        else
            snprintf(full, sizeof full, "%s", text);
        int unit = RBS_BEARING_CSV_RAD_S;
        const rbs_model_param *u = p->unit_key ? rbs_bearing_type_param(bt, p->unit_key) : NULL;
        if (u && u->kind == RBS_PARAM_CHOICE && !strcmp(u->choices[*(const int *)((const char *)b + u->off)], "rpm"))
            unit = RBS_BEARING_CSV_RPM;
        rbs_bearing_table *t = NULL;
        const int st = rbs_bearing_csv_read(&t, full, unit, err);
        if (st != RBS_OK)
            return rbs_error_prefix(err, st, "%s:%ld: bearing.%s", path, line, p->key);
        rbs_bearing_params_release(b);
        b->data = t;
    }
    double lo, hi;
    bt->speed_range(b, &lo, &hi);
    const rbs_sweep_settings *s = &v->sweep;
    if (!(s->start >= lo && s->stop <= hi)) {
        const rbs_bearing_table *t = b->data;
        return rbs_error_set(err, RBS_EINVAL,
                             "%s:%ld: bearing.file: the sweep %.6g .. %.6g rad/s (sweep.start, sweep.stop) is outside "
                             "the speeds of %s, %.6g .. %.6g rad/s (rows on lines %ld-%ld); allowed a sweep inside them",
                             path, line, s->start, s->stop, t ? t->file : bt->name, lo, hi, t ? t->line[0] : 0L,
                             t ? t->line[t->n - 1] : 0L);
    }
    return RBS_OK;
}

int rbs_variant_load_case_ex(rbs_variant *v, const char *path, const char *case_name, int loo,
                             volatile const int *cancel, rbs_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    int st = rbs_file_read_named(path, (size_t)16 << 20, "variant file", &buf, &len, err);
    if (st != RBS_OK) {
        set_defaults(v, path);
        return st;
    }
    if (st == RBS_OK)
        st = rbs_variant_parse_case(v, buf ? buf : "", len, path, case_name, err);
    free(buf);
    if (st != RBS_OK)
        return st;
    /* samples path relative to the INI file's folder */
    if (v->samples_path[0] != '/') {
        char tmp[RBS_PATH_LEN];
        const char *slash = strrchr(path, '/');
        if (slash) {
            int dl = (int)(slash - path);
            snprintf(tmp, sizeof tmp, "%.*s/%s", dl, path, v->samples_path);
            snprintf(v->samples_path, sizeof v->samples_path, "%s", tmp);
        }
    }
    st = rbs_samples_read(&v->samples, v->samples_path, err);
    if (st != RBS_OK)
        return rbs_error_prefix(err, st, "%s: [vp] samples", path);
    st = rbs_model_fit_surfaces_ex(&v->model, &v->samples, loo, cancel, err);
    if (st != RBS_OK) {
        /* samples the surfaces cannot interpolate (all on one line, ...) are an input error of the table */
        if (st == RBS_ENUMERIC || st == RBS_EINVAL) {
            char m[RBS_ERRMSG_LEN];
            snprintf(m, sizeof m, "%s", err ? err->msg : "");
            rbs_error_clear(err); /* the same failure, now an input error (first error wins otherwise) */
            st = rbs_error_set(err, RBS_EINVAL,
                               "%s: [vp] samples: %s: %s", path,
                               v->samples_path, m);
        } else
            rbs_error_prefix(err, st, "%s: [vp] samples: %s", path, v->samples_path);
        rbs_variant_release(v);
        return st;
    }
    st = load_bearing_data(v, path, err);
    if (st != RBS_OK) {
        rbs_variant_release(v);
        return st;
    }
    return RBS_OK;
}

void rbs_variant_release(rbs_variant *v)
{
    if (!v)
        return;
    rbs_model_release(&v->model);
    rbs_samples_release(&v->samples);
}
