/* variant.c — the pump-variant INI reader (doc/method.md §8) on top of inih (ini_parse_stream with a line-counting
 * reader, so every message can name file:line). One table below defines each key: section, name, type,
 * unit, default, allowed range and meaning; it drives parsing, validation and the key reference in the
 * README (`rbsreport help format`).
 * Long lines: Debian's libinih is built with a 200-byte line buffer, so the reader hands inih at most 199
 * characters per line. A longer line (up to RBS_VARIANT_MAX_LINE) is reduced first with inih's own rules:
 * a comment or blank line becomes an empty line; a key line loses its inline comment (";" after white
 * space) and, when the value still does not fit, inih gets "key =" while the value is kept aside and the
 * handler takes it from there for that line. Line numbers stay those of the file.
 * Speed-valued keys take an optional unit, "rad/s" (the default) or "rpm". */
#include "rbs/variant.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "rbs/analysis.h"
#include "rbs/bearing_csv.h"
#include "rbs/bearing_model.h"
#include "rbs/bearing_table.h"
#include "rbs/bulkflow.h"
#include "rbs/file.h"
#include "rbs/hash.h"
#include "rbs/number.h"
#include "rbs/samples.h"
#include "rbs/seal_model.h"
#include "rbs/unbalance.h"
#include "rbs/version.h"

enum { T_DOUBLE, T_UINT, T_NAME, T_TEXT, T_PATH, T_EFORM, T_KERNEL, T_MODE, T_SPEEDS, T_TEMPLATE, T_SPEED, T_SEPMARGIN, T_UNBALANCE, T_CASES, T_SEALMODEL, T_SENS, T_REFERENCE, T_ADMIN };
/* bulk-flow keys (doc/method.md §3.6): recorded in the results only when the file gives them, so variants
 * without them keep their results byte for byte */
enum { T_SEALFORM = 100, T_VZ = 101 };
enum { T_STABRULE = 102 }; /* [criteria] stability_speeds */
/* [bearing] model, the place of the bearing models' keys in the table (expanded from their parameter tables
 * by keys_build), a model's choice and table-file keys */
enum { T_BEARINGMODEL = 103, T_MODELKEYS = 104, T_BCHOICE = 105, T_BTABLE = 106 };
/* the place of the seal models' keys (rbs/seal_model.h, expanded from their parameter tables by keys_build) */
enum { T_SEALKEYS = 107 };

typedef struct keydef {
    const char *section, *key;
    int type;
    size_t off;
    double min, max;
    int min_open, max_open; /* 1: bound excluded */
    const char *unit, *def, *help;
} keydef;

#define V(f) offsetof(rbs_variant, f)
static const keydef BASE_KEYS[] = {
    {"variant", "name", T_NAME, V(name), 0, 0, 0, 0, "", "file name", "variant name: letters, digits, . _ - (output folder out/<name>/)"},
    {"variant", "description", T_TEXT, V(description), 0, 0, 0, 0, "", "\"\"", "one-line description for the report"},
    {"rotor", "m1", T_DOUBLE, V(model.rotor.m1), 0, 1e5, 1, 0, "kg", "23", "disk (impeller) mass M1"},
    {"rotor", "m2", T_DOUBLE, V(model.rotor.m2), 0, 1e5, 1, 0, "kg", "8", "journal 2 mass M2"},
    {"rotor", "m3", T_DOUBLE, V(model.rotor.m3), 0, 1e5, 1, 0, "kg", "8", "journal 3 mass M3"},
    {"rotor", "k1", T_DOUBLE, V(model.rotor.k1), 0, 1e12, 1, 0, "N/m", "0.45e6", "shaft stiffness disk-journal 2"},
    {"rotor", "k2", T_DOUBLE, V(model.rotor.k2), 0, 1e12, 1, 0, "N/m", "0.45e6", "shaft stiffness disk-journal 3"},
    {"rotor", "d1", T_DOUBLE, V(model.rotor.d1), 0, 1e9, 0, 0, "N s/m", "50", "disk structural damping"},
    {"rotor", "d2", T_DOUBLE, V(model.rotor.d2), 0, 1e9, 0, 0, "N s/m", "100", "journal 2 damping"},
    {"rotor", "d3", T_DOUBLE, V(model.rotor.d3), 0, 1e9, 0, 0, "N s/m", "100", "journal 3 damping"},
    {"rotor", "e1", T_DOUBLE, V(model.rotor.e1), 0, 1e-2, 0, 0, "m", "2.0e-5", "disk mass eccentricity (unbalance)"},
    {"rotor", "unbalance", T_UNBALANCE, V(unbalance), 0, 0, 0, 0, "", "e1", "unbalance by rule instead of e1: \"K api\" (K x 6350 W/N g mm, 0 < K <= 100) or an ISO 21940-11 grade \"G6.3\" (0 < G <= 4000 mm/s); W = m1 + m2 + m3, N = operating.max_speed; all of it at the disk"},
    {"rotor", "g", T_DOUBLE, V(model.rotor.g), 0, 100, 0, 0, "m/s^2", "9.81", "gravity along -Y"},
    {"bearing", "model", T_BEARINGMODEL, V(model.bearing.type), 0, 0, 0, 0, "", "capone", "bearing model"},
    {"bearing", "", T_MODELKEYS, V(model.bearing), 0, 0, 0, 0, "", "", ""}, /* each model's keys (keys_build) */
    {"bearing", "clearance_min", T_DOUBLE, V(bearing_clearance_min), 0, 1e-2, 1, 0, "m", "0.8 x clearance", "smallest radial clearance of the tolerance band (review case bearing-min)"},
    {"bearing", "clearance_max", T_DOUBLE, V(bearing_clearance_max), 0, 1e-2, 1, 0, "m", "1.2 x clearance", "largest radial clearance of the tolerance band (review case bearing-max)"},
    {"bearing", "viscosity_hot", T_DOUBLE, V(viscosity_hot), 0, 10, 1, 0, "Pa s", "none", "oil viscosity at the hottest oil temperature (review case oil-hot)"},
    {"bearing", "viscosity_cold", T_DOUBLE, V(viscosity_cold), 0, 10, 1, 0, "Pa s", "none", "oil viscosity at the coldest oil temperature (review case oil-cold)"},
    {"seal", "model", T_SEALMODEL, V(model.seal.type), 0, 0, 0, 0, "", "muszynska", "seal model"},
    {"seal", "radius", T_DOUBLE, V(model.seal.radius), 0, 10, 1, 0, "m", "0.100", "seal (impeller ring) radius R"},
    {"seal", "length", T_DOUBLE, V(model.seal.length), 0, 1, 1, 0, "m", "0.5e-3", "seal length or tooth width L"},
    {"seal", "clearance", T_DOUBLE, V(model.seal.clearance), 0, 1e-2, 1, 0, "m", "0.4e-3", "seal radial clearance C"},
    {"seal", "pressure_drop", T_DOUBLE, V(model.seal.pressure_drop), 0, 1e9, 1, 0, "Pa", "5.0e5", "pressure drop across the seal"},
    {"seal", "density", T_DOUBLE, V(model.seal.density), 0, 1e5, 1, 0, "kg/m^3", "997", "fluid density (reported; Childs' formulas use dP)"},
    {"seal", "kinematic_viscosity", T_DOUBLE, V(model.seal.kin_viscosity), 0, 1, 1, 0, "m^2/s", "1.0e-6", "fluid kinematic viscosity"},
    {"seal", "n0", T_DOUBLE, V(model.seal.n0), 0, 10, 1, 0, "-", "0.079", "Hirs friction coefficient n0"},
    {"seal", "m0", T_DOUBLE, V(model.seal.m0), -1, 0, 0, 0, "-", "-0.25", "Hirs friction exponent m0"},
    {"seal", "", T_SEALKEYS, V(model.seal), 0, 0, 0, 0, "", "", ""}, /* each seal model's keys (keys_build) */
    {"seal", "e_formula", T_EFORM, V(model.seal.e_formula), 0, 0, 0, 0, "", "childs", "childs (E with B sigma) or paper (2 sigma, as printed)"},
    {"seal", "coefficients", T_SEALFORM, V(model.seal_coefficients), 0, 0, 0, 0, "", "childs", "childs (short seal, section 3.1) or black-jenssen (K0, D0, Mf times Black-Jenssen's finite-length factors)"},
    {"seal", "inlet_loss", T_DOUBLE, V(model.seal_inlet_loss), -1, 100, 1, 0, "-", "0.1", "bulk-flow inlet loss xi of the leakage solution (v_z = leakage, rbsreport seal, samples)"},
    {"seal", "inlet_swirl", T_DOUBLE, V(model.seal_inlet_swirl), 0, 1, 0, 0, "-", "0.5", "bulk-flow inlet swirl u0 (circumferential velocity over R Omega at the inlet)"},
    {"traditional", "v_z", T_VZ, V(model.trad.v_z), 0, 1e3, 1, 0, "m/s", "5", "constant axial velocity, or leakage: the bulk-flow leakage velocity at the seal's clearance at each speed"},
    {"traditional", "z", T_DOUBLE, V(model.trad.z), -1, 100, 1, 0, "-", "-0.15", "constant inlet loss coefficient (1 + z > 0)"},
    {"traditional", "tau0", T_DOUBLE, V(model.trad.tau0), 0, 1, 0, 0, "-", "0.35", "circumferential velocity ratio at eps = 0"},
    {"traditional", "b", T_DOUBLE, V(model.trad.b), -5, 5, 0, 0, "-", "0.12", "tau = tau0 (1-eps)^b"},
    {"vp", "samples", T_PATH, V(samples_path), 0, 0, 0, 0, "", "<name>-samples.csv", "samples table, relative to the INI file"},
    {"vp", "kernel", T_KERNEL, V(model.kernel), 0, 0, 0, 0, "", "cubic", "RBF kernel: linear, cubic, quintic, thin-plate"},
    {"vp", "reference_rpm", T_DOUBLE, V(model.reference_rpm), 0, 1e6, 1, 0, "rpm", "14500", "speed that makes omega = 1"},
    {"sweep", "start", T_SPEED, V(sweep.start), 0, 1e5, 1, 0, "rad/s or rpm", "90", "first speed"},
    {"sweep", "stop", T_SPEED, V(sweep.stop), 0, 1e5, 1, 0, "rad/s or rpm", "1500", "last speed (>= start)"},
    {"sweep", "step", T_SPEED, V(sweep.step), 0, 1e5, 1, 0, "rad/s or rpm", "10", "speed step"},
    {"sweep", "revolutions", T_UINT, V(sweep.revolutions), 20, 100000, 0, 0, "-", "450", "revolutions per speed (revolutions - transient >= 20 kept)"},
    {"sweep", "transient", T_UINT, V(sweep.transient), 0, 99980, 0, 0, "-", "300", "revolutions discarded (< revolutions)"},
    {"sweep", "tolerance", T_DOUBLE, V(sweep.tolerance), 0, 1e-3, 1, 0, "-", "1e-8", "integrator relative tolerance"},
    {"sweep", "mode", T_MODE, V(sweep.mode), 0, 0, 0, 0, "", "continuation", "continuation (run-up), independent or coastdown"},
    {"report", "template", T_TEMPLATE, V(template_name), 0, 0, 0, 0, "", "design-review", "design-review, nightly or paper"},
    {"report", "cases", T_CASES, V(cases_rule), 0, 0, 0, 0, "", "none", "none, or api610: the standard review cases as-new, worn (2x seal clearance), bearing-min/max, oil-hot/cold (doc/method.md 8.1)"},
    {"report", "reference", T_REFERENCE, V(reference), 0, 0, 0, 0, "", "none", "none, or paper-table-2: the paper's Table 2 beside the events (for the paper's geometry)"},
    {"report", "revision", T_ADMIN, V(revision), 0, 63, 0, 0, "", "none", "revision of the report (e.g. B or 2.1), on the title and verdict pages; 1 to 63 printable characters"},
    {"report", "prepared", T_ADMIN, V(prepared), 0, 127, 0, 0, "", "none", "who prepared the report (name, role), on the title and verdict pages; 1 to 127 printable characters"},
    {"report", "checked", T_ADMIN, V(checked), 0, 127, 0, 0, "", "none", "who checked the report, on the title and verdict pages; 1 to 127 printable characters"},
    {"report", "sensitivity", T_SENS, V(sens_mask), 0, 0, 0, 0, "", "none", "inputs varied by +- sensitivity_step, each a pair of cases: any of tau0 pressure_drop viscosity unbalance bearing_clearance, or all (doc/method.md 8.3)"},
    {"report", "sensitivity_step", T_DOUBLE, V(sens_step), 0, 0.5, 1, 0, "-", "0.15", "relative change of each sensitivity input"},
    {"report", "speeds", T_SPEEDS, 0, 0, 1e5, 1, 0, "rad/s or rpm", "300, 880, 1250, 1330, 1400", "characteristic speeds (inside the sweep), each with an optional unit"},
    {"operating", "rated_speed", T_SPEED, V(operating.rated), 0, 1e5, 1, 0, "rad/s or rpm", "none", "rated speed (without [operating] no verdict is given)"},
    {"operating", "min_speed", T_SPEED, V(operating.min), 0, 1e5, 1, 0, "rad/s or rpm", "none", "minimum continuous speed (<= rated_speed)"},
    {"operating", "max_speed", T_SPEED, V(operating.max), 0, 1e5, 1, 0, "rad/s or rpm", "none", "maximum continuous speed (>= rated_speed)"},
    {"operating", "trip_speed", T_SPEED, V(operating.trip), 0, 1e5, 1, 0, "rad/s or rpm", "max_speed", "trip speed (>= max_speed); all four inside the sweep"},
    {"criteria", "min_log_decrement", T_DOUBLE, V(criteria.min_log_decrement), 0, 10, 0, 0, "-", "0.1", "smallest log decrement of any mode over [min_speed, trip_speed] (API 617 / API 684 Level I)"},
    {"criteria", "af_critically_damped", T_DOUBLE, V(criteria.af_critically_damped), 1.5, 100, 1, 0, "-", "2.5", "a peak with amplification factor below this needs no separation margin (API 684)"},
    {"criteria", "separation_margin", T_SEPMARGIN, 0, 0, 100, 0, 0, "", "api684", "api684 (16 % below / 26 % above at most, from AF) or a fixed percentage such as 15 %"},
    {"criteria", "max_amplitude_ratio", T_DOUBLE, V(criteria.max_amplitude_ratio), 0, 1, 1, 0, "-", "0.35", "largest peak-to-peak displacement over the diametral clearance, seal and bearings, over [min_speed, trip_speed] (API 610 Annex I)"},
    {"criteria", "nonlinear_margin", T_DOUBLE, V(criteria.nonlinear_margin), 0, 10, 0, 0, "-", "0", "loss of synchronous stability and oil-whirl onset must lie above trip_speed x (1 + margin)"},
    {"criteria", "stability_speeds", T_STABRULE, V(criteria.stability_speeds), 0, 0, 0, 0, "", "range", "where min_log_decrement is judged: range ([min_speed, trip_speed]), mcs (at max_speed) or trip (at trip_speed)"},
    {"criteria", "min_orbit_decrement", T_DOUBLE, V(criteria.min_orbit_decrement), 0, 10, 0, 0, "-", "0.1", "smallest decrement per whirl cycle, -ln|mu| / (arg mu / 2 pi), of the synchronous orbit's Floquet multipliers over [min_speed, trip_speed] (beyond API)"},
};
#undef V
#define NBASE (sizeof BASE_KEYS / sizeof BASE_KEYS[0])

/* The key table: BASE_KEYS with the T_MODELKEYS row replaced by the keys of every registered bearing model
 * (rbs/bearing_model.h), each key once (a key two models share, such as clearance, names both). Rows
 * [model_lo, model_hi) are the models' keys. */
#define MAX_KEYS 128
#define MAX_MODEL_KEYS 32
typedef struct keytab {
    keydef k[MAX_KEYS];
    size_t n, model_lo, model_hi;
    char help[MAX_MODEL_KEYS][384];
    char model_help[512];
    size_t seal_lo, seal_hi;       /* rows of the seal models' keys (numbers: RBS_PARAM_NUMBER only) */
    char seal_model_help[512];
} keytab;

/* The T_SEALMODEL row's help and the T_SEALKEYS rows: the seal models of rbs/seal_model.h, each key once with
 * the models that have it; *nh counts t->help's rows used. */
static void keys_build_seal(keytab *t, const keydef *row, size_t *nh)
{
    if (row->type == T_SEALMODEL) {
        t->k[t->n] = *row;
        char *h = t->seal_model_help;
        snprintf(h, sizeof t->seal_model_help, "seal model:");
        for (size_t m = 0; m < rbs_seal_type_count(); m++) {
            const rbs_seal_type *st = rbs_seal_type_at(m);
            const size_t u = strlen(h);
            snprintf(h + u, sizeof t->seal_model_help - u, "%s %s (%s)", m ? "," : "", st->name, st->title);
        }
        t->k[t->n++].help = h;
        return;
    }
    t->seal_lo = t->n;
    for (size_t m = 0; m < rbs_seal_type_count(); m++) {
        const rbs_seal_type *st = rbs_seal_type_at(m);
        for (size_t j = 0; j < st->n_params && t->n < MAX_KEYS && *nh < MAX_MODEL_KEYS; j++) {
            const rbs_model_param *p = &st->params[j];
            int seen = 0;
            for (size_t q = t->seal_lo; q < t->n; q++)
                seen |= !strcmp(t->k[q].key, p->key);
            if (seen || p->kind != RBS_PARAM_NUMBER)
                continue;
            char *h = t->help[(*nh)++], names[160] = "";
            int nm = 0;
            for (size_t o = 0; o < rbs_seal_type_count(); o++)
                if (rbs_seal_type_param(rbs_seal_type_at(o), p->key)) {
                    const size_t u = strlen(names);
                    snprintf(names + u, sizeof names - u, "%s%s", nm++ ? ", " : "", rbs_seal_type_at(o)->name);
                }
            snprintf(h, sizeof t->help[0], "%s (model%s %s)", p->help, nm > 1 ? "s" : "", names);
            t->k[t->n++] = (keydef){"seal", p->key, T_DOUBLE, row->off + p->off, p->min, p->max, p->min_open,
                                    p->max_open, p->unit, p->def, h};
        }
    }
    t->seal_hi = t->n;
}

static void keys_build(keytab *t)
{
    t->n = t->model_lo = t->model_hi = t->seal_lo = t->seal_hi = 0;
    size_t nh = 0;
    for (size_t i = 0; i < NBASE && t->n < MAX_KEYS; i++) {
        if (BASE_KEYS[i].type == T_SEALMODEL || BASE_KEYS[i].type == T_SEALKEYS) {
            keys_build_seal(t, &BASE_KEYS[i], &nh);
            continue;
        }
        if (BASE_KEYS[i].type == T_BEARINGMODEL) {
            t->k[t->n] = BASE_KEYS[i];
            char *h = t->model_help;
            snprintf(h, sizeof t->model_help, "bearing model:");
            for (size_t m = 0; m < rbs_bearing_type_count(); m++) {
                const rbs_bearing_type *bt = rbs_bearing_type_at(m);
                const size_t u = strlen(h);
                snprintf(h + u, sizeof t->model_help - u, "%s %s (%s)", m ? "," : "", bt->name, bt->title);
            }
            t->k[t->n++].help = h;
            continue;
        }
        if (BASE_KEYS[i].type != T_MODELKEYS) {
            t->k[t->n++] = BASE_KEYS[i];
            continue;
        }
        t->model_lo = t->n;
        for (size_t m = 0; m < rbs_bearing_type_count(); m++) {
            const rbs_bearing_type *bt = rbs_bearing_type_at(m);
            for (size_t j = 0; j < bt->n_params && t->n < MAX_KEYS && nh < MAX_MODEL_KEYS; j++) {
                const rbs_model_param *p = &bt->params[j];
                int seen = 0;
                for (size_t q = t->model_lo; q < t->n; q++)
                    seen |= !strcmp(t->k[q].key, p->key);
                if (seen)
                    continue;
                /* the models that have this key */
                char *h = t->help[nh++], names[160] = "";
                int nm = 0;
                for (size_t o = 0; o < rbs_bearing_type_count(); o++)
                    if (rbs_bearing_type_param(rbs_bearing_type_at(o), p->key)) {
                        const size_t u = strlen(names);
                        snprintf(names + u, sizeof names - u, "%s%s", nm++ ? ", " : "", rbs_bearing_type_at(o)->name);
                    }
                snprintf(h, sizeof t->help[0], "%s (model%s %s)", p->help, nm > 1 ? "s" : "", names);
                keydef *k = &t->k[t->n++];
                *k = (keydef){"bearing", p->key, p->kind == RBS_PARAM_NUMBER ? T_DOUBLE
                                                 : p->kind == RBS_PARAM_CHOICE ? T_BCHOICE : T_BTABLE,
                              BASE_KEYS[i].off + p->off, p->min, p->max, p->min_open, p->max_open, p->unit, p->def, h};
            }
        }
        t->model_hi = t->n;
    }
}

/* The model parameter of key row k (a row in [model_lo, model_hi)) in model bt, or NULL when bt has none. */
static const rbs_model_param *row_param(const keytab *t, size_t i, const rbs_bearing_type *bt)
{
    return i >= t->model_lo && i < t->model_hi ? rbs_bearing_type_param(bt, t->k[i].key) : NULL;
}

typedef struct parse_state {
    keytab kt;
    rbs_variant *v;
    const char *name;
    rbs_error *err;
    int st;
    long line, err_line;   /* err_line: line of the error in st */
    long key_line[MAX_KEYS];
    const char *buf;
    size_t len, pos;
    long stash_line;                      /* line whose value inih did not get (too long): see reader */
    char stash[RBS_VARIANT_MAX_LINE + 1];
    char scratch[RBS_VARIANT_MAX_LINE + 1];
    const char *want_case;                /* the case to apply (NULL: none) */
} parse_state;

/* inih's tokenizer rules (ini.c): white space, and a ';' after white space starts an inline comment */
static char *rstrip(char *t)
{
    char *e = t + strlen(t);
    while (e > t && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return t;
}
static char *lskip(char *t)
{
    while (*t && isspace((unsigned char)*t))
        t++;
    return t;
}
static char *find_chars_or_comment(char *t, const char *chars)
{
    int was_space = 0;
    while (*t && (!chars || !strchr(chars, *t)) && !(was_space && *t == ';')) {
        was_space = isspace((unsigned char)*t);
        t++;
    }
    return t;
}

static char *reader(char *str, int num, void *stream)
{
    parse_state *ps = stream;
    if (ps->pos >= ps->len || num <= 2)
        return NULL;
    const size_t start = ps->pos;
    size_t end = start;
    while (end < ps->len && ps->buf[end] != '\n')
        end++;
    ps->pos = end < ps->len ? end + 1 : end;
    ps->line++;
    size_t L = end - start; /* characters without the line end */
    if (L > 0 && ps->buf[start + L - 1] == '\r')
        L--;
    if (L > RBS_VARIANT_MAX_LINE) {
        if (ps->st == RBS_OK) {
            ps->st = rbs_error_set(ps->err, RBS_EINVAL,
                                   "%s:%ld: line too long (%zu characters; allowed at most %d per line)", ps->name,
                                   ps->line, L, RBS_VARIANT_MAX_LINE);
            ps->err_line = ps->line;
        }
        return NULL;
    }
    const size_t cap = (size_t)num - 2; /* characters inih's buffer takes besides the newline */
    if (L <= cap) {
        memcpy(str, ps->buf + start, L);
        str[L] = '\n';
        str[L + 1] = '\0';
        return str;
    }
    /* a long line: reduce it as inih would read it */
    memcpy(ps->scratch, ps->buf + start, L);
    ps->scratch[L] = '\0';
    char *p = ps->scratch;
    if (ps->line == 1 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB && (unsigned char)p[2] == 0xBF)
        p += 3;
    rstrip(p);
    char *t = lskip(p);
    const char *indent = t > p ? " " : ""; /* inih reads an indented line as a continuation: keep that */
    if (!*t || *t == ';' || *t == '#') {
        snprintf(str, (size_t)num, "\n");
        return str;
    }
    char *e = *t == '[' ? NULL : find_chars_or_comment(t, "=:");
    if (!e || (*e != '=' && *e != ':')) {
        /* a section header or a line without '=': too long to be valid, inih reports what remains */
        snprintf(str, (size_t)num, "%s%.*s\n", indent, (int)(cap - 1), t);
        return str;
    }
    *e = '\0';
    char *key = rstrip(t), *value = e + 1;
    *find_chars_or_comment(value, NULL) = '\0';
    value = rstrip(lskip(value));
    const size_t nk = strlen(key), nv = strlen(value);
    if (strlen(indent) + nk + 3 + nv <= cap) {
        snprintf(str, (size_t)num, "%s%s = %s\n", indent, key, value);
        return str;
    }
    snprintf(ps->stash, sizeof ps->stash, "%s", value);
    ps->stash_line = ps->line;
    snprintf(str, (size_t)num, "%s%.*s =\n", indent, (int)(cap - 3 - strlen(indent)), key);
    return str;
}

/* "<number> [unit]": unit rad/s (default) or rpm, case-insensitive. 1 ok, 0 no number, -1 unknown unit (the
 * unit, at most ulen - 1 characters, goes to unit). */
static int parse_double(const char *s, double *out);
static int speed_with_unit(const char *s, double *out, char *unit, size_t ulen)
{
    while (isspace((unsigned char)*s))
        s++;
    const char *e = s;
    while (*e && (isdigit((unsigned char)*e) || *e == '.' || *e == 'e' || *e == 'E' || *e == '+' || *e == '-'))
        e++;
    char num[64];
    if (e == s || (size_t)(e - s) >= sizeof num)
        return 0;
    snprintf(num, sizeof num, "%.*s", (int)(e - s), s);
    double v;
    if (!parse_double(num, &v))
        return 0;
    while (isspace((unsigned char)*e))
        e++;
    char u[64];
    snprintf(u, sizeof u, "%s", e);
    rstrip(u);
    if (!*u || !strcasecmp(u, "rad/s")) {
        *out = v;
        return 1;
    }
    if (!strcasecmp(u, "rpm")) {
        *out = v * 2.0 * M_PI / 60.0;
        return 1;
    }
    if (unit && ulen)
        snprintf(unit, ulen, "%s", u);
    return -1;
}

int rbs_variant_parse_speed(const char *text, double *omega)
{
    return speed_with_unit(text, omega, NULL, 0);
}

int rbs_variant_check_speeds(const rbs_sweep_settings *s, const char *prefix, rbs_error *err)
{
    const double lo = 0.0, hi = 1e5;
    if (!(s->start > lo && s->start <= hi))
        return rbs_error_set(err, RBS_EINVAL, "%sstart = %g rad/s: allowed 0 < start <= 1e5 rad/s", prefix, s->start);
    if (!(s->stop >= s->start && s->stop <= hi))
        return rbs_error_set(err, RBS_EINVAL, "%sstop = %g rad/s: allowed start (%g) <= stop <= 1e5 rad/s", prefix,
                             s->stop, s->start);
    if (!(s->step > lo && s->step <= hi))
        return rbs_error_set(err, RBS_EINVAL, "%sstep = %g rad/s: allowed 0 < step <= 1e5 rad/s", prefix, s->step);
    /* the count in double: a tiny step must not overflow the whole number of speeds */
    const double n = (s->stop - s->start) / s->step;
    if (!(n <= RBS_VARIANT_MAX_SPEEDS))
        return rbs_error_set(err, RBS_EINVAL,
                             "%sstep = %g gives more than %d speeds (%.3g from %g to %g rad/s): raise the step or "
                             "narrow start/stop",
                             prefix, s->step, RBS_VARIANT_MAX_SPEEDS, n + 1.0, s->start, s->stop);
    return RBS_OK;
}

int rbs_variant_check_window(unsigned revolutions, unsigned transient, const char *what, rbs_error *err)
{
    if (transient < revolutions && revolutions - transient >= RBS_MIN_KEPT_REVOLUTIONS)
        return RBS_OK;
    return rbs_error_set(err, RBS_EINVAL,
                         "%s: revolutions = %u, transient = %u keeps %d revolutions; at least %d are needed "
                         "(allowed revolutions - transient >= %d): the spectrum's order resolution 1/kept must "
                         "separate a 0.4x line from 0.5x (a Hann-windowed line is 2 bins wide: 0.1 x kept >= 2) "
                         "and the motion classifier needs %d Poincare points to tell period-%d motion",
                         what, revolutions, transient, (int)revolutions - (int)transient, RBS_MIN_KEPT_REVOLUTIONS,
                         RBS_MIN_KEPT_REVOLUTIONS, 2 * RBS_PERIOD_MAX, RBS_PERIOD_MAX);
}

static const char *range_text(const keydef *k, char *buf, size_t n)
{
    char lo[32], hi[32];
    snprintf(lo, sizeof lo, "%g", k->min);
    snprintf(hi, sizeof hi, "%g", k->max);
    snprintf(buf, n, "%s %s x %s %s", lo, k->min_open ? "<" : "<=", k->max_open ? "<" : "<=", hi);
    return buf;
}

static int fail(parse_state *ps, int status, const char *fmt, const char *a, const char *b, const char *c)
{
    if (ps->st == RBS_OK) {
        char m[RBS_ERRMSG_LEN];
        snprintf(m, sizeof m, fmt, a, b, c);
        ps->st = rbs_error_set(ps->err, status, "%s:%ld: %s", ps->name, ps->line, m);
        ps->err_line = ps->line;
    }
    return 0;
}

/* the number rule of every input file (rbs/number.h: decimal only, subnormals finite) */
static int parse_double(const char *s, double *out) { return rbs_number_parse(s, out) == RBS_NUMBER_OK; }

static int in_range(const keydef *k, double v)
{
    if (k->min_open ? !(v > k->min) : !(v >= k->min))
        return 0;
    if (k->max_open ? !(v < k->max) : !(v <= k->max))
        return 0;
    return 1;
}

/* The number of key k (full = "section.key") from its text: a finite number (a whole one when whole) inside
 * the key's range, else the error naming the allowed range. */
static int number_value(parse_state *ps, const keydef *k, const char *full, const char *value, int whole, double *d)
{
    char rng[128];
    /* fail() returns inih's 0 ("stop"), not a status: return RBS_EINVAL here, or the caller would store an
     * out-of-range value (found by the fuzzer: 7.8e74 converted to unsigned) */
    const int nc = rbs_number_parse(value, d);
    if (nc != RBS_NUMBER_OK || (whole && *d != floor(*d))) {
        if (nc == RBS_NUMBER_OK || (whole && nc == RBS_NUMBER_SYNTAX))
            fail(ps, RBS_EINVAL, whole ? "%s = \"%.60s\" is not a whole number (allowed %s)"
                                       : "%s = \"%.60s\" is not a finite number (allowed %s)",
                 full, value, range_text(k, rng, sizeof rng));
        else
        {
            char said[256];
            snprintf(said, sizeof said, "\"%.60s\" %s", value, rbs_number_problem(nc));
            fail(ps, RBS_EINVAL, "%s = %s (allowed %s)", full, said, range_text(k, rng, sizeof rng));
        }
        return RBS_EINVAL;
    }
    if (!in_range(k, *d)) {
        fail(ps, RBS_EINVAL, "%s = %s out of range (allowed %s)", full, value, range_text(k, rng, sizeof rng));
        return RBS_EINVAL;
    }
    return RBS_OK;
}

_Static_assert(RBS_MIN_KEPT_REVOLUTIONS >= 2 * RBS_PERIOD_MAX, "the kept window must hold 2 x RBS_PERIOD_MAX points");

static void section_list(const parse_state *ps, char *out, size_t n)
{
    const keydef *const KEYS = ps->kt.k;
    const size_t NKEYS = ps->kt.n;
    out[0] = '\0';
    for (size_t i = 0; i < NKEYS; i++)
        if (i == 0 || strcmp(KEYS[i].section, KEYS[i - 1].section)) {
            strncat(out, " ", n - strlen(out) - 1);
            strncat(out, KEYS[i].section, n - strlen(out) - 1);
        }
}

static int set_value(parse_state *ps, size_t i, const char *value);
static long key_line(const parse_state *ps, const char *section, const char *key);

/* The case name of a section "case NAME" (white space around and between allowed), or NULL. */
static const char *case_of_section(const char *section)
{
    while (isspace((unsigned char)*section))
        section++;
    if (strncmp(section, "case", 4) || !isspace((unsigned char)section[4]))
        return NULL;
    section += 4;
    while (isspace((unsigned char)*section))
        section++;
    return section;
}

/* A case name: 1 to 63 letters, digits, '.', '_', '-' (a folder name DIR/<variant>/cases/<case>/). */
static int case_name_ok(const char *n, size_t len)
{
    if (len == 0 || len > 63 || n[0] == '.')
        return 0;
    for (size_t j = 0; j < len; j++)
        if (!(isalnum((unsigned char)n[j]) || n[j] == '-' || n[j] == '_' || n[j] == '.'))
            return 0;
    return 1;
}

static int find_case(const rbs_variant *v, const char *name, size_t len)
{
    for (size_t j = 0; j < v->n_cases; j++)
        if (strlen(v->cases[j].name) == len && !strncmp(v->cases[j].name, name, len))
            return (int)j;
    return -1;
}

int rbs_variant_case_index(const rbs_variant *v, const char *name)
{
    return find_case(v, name, strlen(name));
}

/* Register every [case NAME] header of the text with its line (inih calls the handler only for keys, so an
 * empty case section is found here). */
static int scan_cases(parse_state *ps)
{
    long line = 0;
    for (size_t pos = 0; pos < ps->len;) {
        size_t end = pos;
        while (end < ps->len && ps->buf[end] != '\n')
            end++;
        line++;
        const char *p = ps->buf + pos, *e = ps->buf + end;
        pos = end < ps->len ? end + 1 : end;
        while (p < e && isspace((unsigned char)*p))
            p++;
        if (p == e || *p != '[')
            continue;
        const char *close = memchr(p, ']', (size_t)(e - p));
        if (!close)
            continue; /* inih reports the syntax error */
        char sec[RBS_VARIANT_MAX_LINE + 1];
        snprintf(sec, sizeof sec, "%.*s", (int)(close - p - 1), p + 1);
        rstrip(sec);
        const char *t = lskip(sec);
        if (!strcmp(t, "case"))
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: [case] needs a name: [case NAME] (letters, digits, . _ -)",
                                 ps->name, line);
        const char *cn = case_of_section(t);
        if (!cn)
            continue;
        if (!case_name_ok(cn, strlen(cn)))
            return rbs_error_set(ps->err, RBS_EINVAL,
                                 "%s:%ld: case name \"%.60s\": 1 to 63 letters, digits, '.', '_' or '-' allowed (not "
                                 "first '.')", ps->name, line, cn);
        const int j = find_case(ps->v, cn, strlen(cn));
        if (j >= 0)
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: case %s given twice (first on line %ld)", ps->name, line,
                                 cn, ps->v->cases[j].line);
        if (ps->v->n_cases >= RBS_MAX_CASES)
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: more than %d cases (allowed at most %d)", ps->name, line,
                                 RBS_MAX_CASES, RBS_MAX_CASES);
        rbs_variant_case *c = &ps->v->cases[ps->v->n_cases++];
        memset(c, 0, sizeof *c);
        snprintf(c->name, sizeof c->name, "%s", cn);
        c->line = line;
    }
    return RBS_OK;
}

/* Keys a case may not override: the variant's name and the sweep range (every case is swept alike), and
 * the case list itself. */
static int case_forbidden(const keydef *k)
{
    return (!strcmp(k->section, "variant") && !strcmp(k->key, "name")) ||
           (!strcmp(k->section, "sweep") &&
            (!strcmp(k->key, "start") || !strcmp(k->key, "stop") || !strcmp(k->key, "step"))) ||
           k->type == T_CASES;
}

static int key_index(const parse_state *ps, const char *full)
{
    const keydef *const KEYS = ps->kt.k;
    const size_t NKEYS = ps->kt.n;
    const char *dot = strchr(full, '.');
    if (!dot)
        return -1;
    for (size_t i = 0; i < NKEYS; i++)
        if (strlen(KEYS[i].section) == (size_t)(dot - full) && !strncmp(KEYS[i].section, full, (size_t)(dot - full)) &&
            !strcmp(KEYS[i].key, dot + 1))
            return (int)i;
    return -1;
}

/* A key line of a [case NAME] section: "section.key = value", stored for rbs_variant_parse_case. */
static int case_line(parse_state *ps, const char *section, const char *name, const char *value)
{
    char cn[RBS_VARIANT_MAX_LINE + 1];
    snprintf(cn, sizeof cn, "%s", case_of_section(section));
    rstrip(cn);
    const int j = find_case(ps->v, cn, strlen(cn));
    if (j < 0) /* scan_cases registered every header it could read */
        return fail(ps, RBS_EINVAL, "key %s in an unreadable case section [%.60s]%s", name, section, "");
    rbs_variant_case *c = &ps->v->cases[j];
    const int i = key_index(ps, name);
    if (i < 0)
        return fail(ps, RBS_EINVAL,
                    "unknown key %.80s in [case %s]; a case overrides a variant key as section.key = value (e.g. "
                    "seal.clearance = 2x), see rbsreport --help-format%s", name, c->name, "");
    if (case_forbidden(&ps->kt.k[i]))
        return fail(ps, RBS_EINVAL,
                    "%s in [case %s]: a case may override any key except variant.name, the sweep range "
                    "(sweep.start, sweep.stop, sweep.step) and report.cases%s", name, c->name, "");
    for (size_t q = 0; q < c->n; q++)
        if (!strcmp(c->over[q].key, name)) {
            char l[32];
            snprintf(l, sizeof l, "%ld", c->over[q].line);
            return fail(ps, RBS_EINVAL, "key %s given twice in [case %s] (first on line %s)", name, c->name, l);
        }
    if (c->n >= RBS_MAX_CASE_OVERRIDES)
        return fail(ps, RBS_EINVAL, "[case %s]: more than 16 overrides%s%s", c->name, "", "");
    if (strlen(value) >= sizeof c->over[0].value)
        return fail(ps, RBS_EINVAL, "%s in [case %s]: value longer than 127 characters%s", name, c->name, "");
    rbs_case_override *o = &c->over[c->n++];
    snprintf(o->key, sizeof o->key, "%s", name);
    snprintf(o->value, sizeof o->value, "%s", value);
    o->line = ps->line;
    return 1;
}

/* "<factor>x" (white space allowed before x): 1 with the factor, else 0. */
static int scale_factor(const char *value, double *f)
{
    char t[128];
    snprintf(t, sizeof t, "%s", value);
    rstrip(t);
    const size_t n = strlen(t);
    if (n < 2 || (t[n - 1] != 'x' && t[n - 1] != 'X'))
        return 0;
    t[n - 1] = '\0';
    return parse_double(t, f);
}

/* Apply the overrides of case c: each checked like the key itself (a factor scales the value the variant
 * has, and the result must be inside the key's range); the key's line becomes the override's, so the
 * cross-key rules name it. */
static int apply_case(parse_state *ps, const rbs_variant_case *c)
{
    char *base = (char *)ps->v;
    for (size_t q = 0; q < c->n && ps->st == RBS_OK; q++) {
        const rbs_case_override *o = &c->over[q];
        const int i = key_index(ps, o->key);
        const keydef *k = &ps->kt.k[i];
        ps->line = o->line;
        ps->key_line[i] = o->line;
        if (!strcmp(o->key, "rotor.e1") && ps->v->unbalance.kind != RBS_UNBALANCE_E1) {
            /* an e1 of the case replaces the variant's unbalance rule: a factor scales the rule's e1 */
            const rbs_rotor_params *rp = &ps->v->model.rotor;
            double e1r;
            if (rbs_unbalance_e1(&ps->v->unbalance, rp->m1 + rp->m2 + rp->m3, rp->m1, ps->v->operating.max, &e1r,
                                 NULL) == RBS_OK)
                ps->v->model.rotor.e1 = e1r;
            ps->v->unbalance.kind = RBS_UNBALANCE_E1;
            ps->key_line[key_index(ps, "rotor.unbalance")] = 0;
        }
        double f;
        if (scale_factor(o->value, &f)) {
            char rng[128], num[64];
            double cur;
            if (k->type == T_DOUBLE || k->type == T_SPEED || (k->type == T_VZ && !ps->v->model.trad.v_z_leakage))
                cur = *(double *)(base + k->off);
            else if (k->type == T_UINT)
                cur = (double)*(unsigned *)(base + k->off);
            else {
                fail(ps, RBS_EINVAL, "[case %s]: %s = %.60s: only a number-valued key can be scaled by a factor",
                     c->name, o->key, o->value);
                return ps->st;
            }
            if (!(f > 0.0) || !isfinite(cur)) {
                fail(ps, RBS_EINVAL, "[case %s]: %s = %.60s: the factor must be > 0 and the variant's value a number",
                     c->name, o->key, o->value);
                return ps->st;
            }
            const double nv = cur * f;
            if (!in_range(k, nv) || (k->type == T_UINT && nv != floor(nv))) {
                snprintf(num, sizeof num, "%.6g", nv);
                char what[200];
                snprintf(what, sizeof what, "%s = %.40s gives %s", o->key, o->value, num);
                fail(ps, RBS_EINVAL, "[case %s]: %s, out of range (allowed %s)", c->name, what,
                     k->type == T_UINT && nv != floor(nv) ? "a whole number" : range_text(k, rng, sizeof rng));
                return ps->st;
            }
            if (k->type == T_UINT)
                *(unsigned *)(base + k->off) = (unsigned)nv;
            else
                *(double *)(base + k->off) = nv;
        } else if (!set_value(ps, (size_t)i, o->value))
            return ps->st;
    }
    return ps->st;
}

/* The standard review matrix of [report] cases = api610 (doc/method.md §8.1), for every case the file does
 * not define itself. */
static int add_standard_case(rbs_variant *v, const char *name, long line, const char *note, const char *key,
                             const char *value)
{
    if (find_case(v, name, strlen(name)) >= 0)
        return RBS_OK; /* the file's own case of that name wins */
    if (v->n_cases >= RBS_MAX_CASES)
        return RBS_EINVAL;
    rbs_variant_case *c = &v->cases[v->n_cases++];
    memset(c, 0, sizeof *c);
    snprintf(c->name, sizeof c->name, "%s", name);
    c->line = line;
    c->standard = 1;
    snprintf(c->note, sizeof c->note, "%s", note);
    if (key) {
        c->n = 1;
        snprintf(c->over[0].key, sizeof c->over[0].key, "%s", key);
        snprintf(c->over[0].value, sizeof c->over[0].value, "%s", value);
        c->over[0].line = line;
    }
    return RBS_OK;
}

/* A bearing clearance case of the standard matrix: the stated bound of the band, else the default factor. */
static int band_case(rbs_variant *v, const char *name, long line, double bound, const char *word, const char *key,
                     const char *factor)
{
    char val[64], note[128];
    if (isfinite(bound)) {
        snprintf(val, sizeof val, "%.17g", bound);
        snprintf(note, sizeof note, "%s bearing clearance (bearing.%s)", word, key);
    } else
        snprintf(note, sizeof note, "%s bearing clearance: %s (no bearing.%s)", word, factor, key);
    return add_standard_case(v, name, line, note, "bearing.clearance", isfinite(bound) ? val : factor);
}

static int standard_cases(parse_state *ps)
{
    rbs_variant *v = ps->v;
    if (v->cases_rule != RBS_CASES_API610)
        return RBS_OK;
    const long line = key_line(ps, "report", "cases");
    char val[64];
    int st = add_standard_case(v, "as-new", line, "as-new clearances, the variant as written", NULL, NULL);
    if (st == RBS_OK) {
        char note[256];
        if (v->model.trad.v_z_leakage)
            snprintf(note, sizeof note, "API 610: 2x the as-new seal clearances (traditional v_z re-solved from the leakage)");
        else
            snprintf(note, sizeof note,
                     "API 610: 2x the as-new seal clearances; traditional.v_z stays %g m/s, so the traditional seal keeps "
                     "most of its new stiffness (traditional.v_z = leakage re-solves it)", v->model.trad.v_z);
        st = add_standard_case(v, "worn", line, note, "seal.clearance", "2x");
    }
    if (st == RBS_OK)
        st = band_case(v, "bearing-min", line, v->bearing_clearance_min, "smallest", "clearance_min", "0.8x");
    if (st == RBS_OK)
        st = band_case(v, "bearing-max", line, v->bearing_clearance_max, "largest", "clearance_max", "1.2x");
    if (st == RBS_OK)
        st = add_standard_case(v, "dry", line, "dry: no seal force, for the dry critical speeds (informative, not judged)",
                               "seal.model", "none");
    if (st == RBS_OK && isfinite(v->viscosity_hot)) {
        snprintf(val, sizeof val, "%.17g", v->viscosity_hot);
        st = add_standard_case(v, "oil-hot", line, "oil viscosity at the hottest oil temperature (bearing.viscosity_hot)",
                               "bearing.viscosity", val);
    }
    if (st == RBS_OK && isfinite(v->viscosity_cold)) {
        snprintf(val, sizeof val, "%.17g", v->viscosity_cold);
        st = add_standard_case(v, "oil-cold", line, "oil viscosity at the coldest oil temperature (bearing.viscosity_cold)",
                               "bearing.viscosity", val);
    }
    if (st != RBS_OK)
        return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: report.cases = api610 and the file's own cases make more than %d "
                             "cases (allowed at most %d)", ps->name, line, RBS_MAX_CASES, RBS_MAX_CASES);
    return RBS_OK;
}

const char *rbs_variant_sens_name(int input)
{
    static const char *const N[RBS_NSENS] = {"tau0", "pressure_drop", "viscosity", "unbalance", "bearing_clearance"};
    return input >= 0 && input < RBS_NSENS ? N[input] : "?";
}

/* The sensitivity cases of [report] sensitivity: sens-<input>-lo and -hi, the input scaled by 1 ∓ step. */
static int sensitivity_cases(parse_state *ps)
{
    rbs_variant *v = ps->v;
    static const char *const KEY[RBS_NSENS] = {"traditional.tau0", "seal.pressure_drop", "bearing.viscosity",
                                                "rotor.e1", "bearing.clearance"};
    const long line = key_line(ps, "report", "sensitivity");
    for (int q = 0; q < RBS_NSENS; q++) {
        if (!(v->sens_mask & (1u << q)))
            continue;
        for (int s = -1; s <= 1; s += 2) {
            char name[64], val[64], note[256];
            snprintf(name, sizeof name, "sens-%s-%s", rbs_variant_sens_name(q), s < 0 ? "lo" : "hi");
            snprintf(val, sizeof val, "%.17gx", 1.0 + s * v->sens_step);
            snprintf(note, sizeof note, "sensitivity: %s %s by %g %% (informative)", rbs_variant_sens_name(q),
                     s < 0 ? "lowered" : "raised", 100.0 * v->sens_step);
            if (find_case(v, name, strlen(name)) >= 0)
                continue;
            if (add_standard_case(v, name, line, note, KEY[q], val) != RBS_OK)
                return rbs_error_set(ps->err, RBS_EINVAL,
                                     "%s:%ld: report.sensitivity and the other cases make more than %d cases (allowed "
                                     "at most %d)", ps->name, line, RBS_MAX_CASES, RBS_MAX_CASES);
            v->cases[v->n_cases - 1].standard = 0;
            v->cases[v->n_cases - 1].sens_input = q + 1;
            v->cases[v->n_cases - 1].sens_sign = s;
        }
    }
    return RBS_OK;
}

/* [bearing] clearance_min <= clearance <= clearance_max and viscosity_hot <= viscosity <= viscosity_cold
 * (of the variant as written: a case may move the nominal values). */
static int check_bands(const parse_state *ps, const rbs_variant *v)
{
    const double c = v->model.bearing.clearance, mu = v->model.bearing.viscosity;
    const struct { double lo, hi; const char *klo, *khi, *kmid; } B[2] = {
        {v->bearing_clearance_min, v->bearing_clearance_max, "clearance_min", "clearance_max", "clearance"},
        {v->viscosity_hot, v->viscosity_cold, "viscosity_hot", "viscosity_cold", "viscosity"}};
    const double mid[2] = {c, mu};
    for (int b = 0; b < 2; b++) {
        if (isfinite(B[b].lo) && !(B[b].lo <= mid[b]))
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: bearing.%s = %g must be <= bearing.%s = %g", ps->name,
                                 key_line(ps, "bearing", B[b].klo), B[b].klo, B[b].lo, B[b].kmid, mid[b]);
        if (isfinite(B[b].hi) && !(B[b].hi >= mid[b]))
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: bearing.%s = %g must be >= bearing.%s = %g", ps->name,
                                 key_line(ps, "bearing", B[b].khi), B[b].khi, B[b].hi, B[b].kmid, mid[b]);
    }
    return RBS_OK;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    parse_state *ps = user;
    if (ps->st != RBS_OK)
        return 0;
    if (ps->stash_line && ps->stash_line == ps->line)
        value = ps->stash; /* the value of a long line (see reader) */
    if (case_of_section(section))
        return case_line(ps, section, name, value);
    const keydef *const KEYS = ps->kt.k;
    const size_t NKEYS = ps->kt.n;
    size_t i = 0;
    int section_known = 0;
    for (; i < NKEYS; i++) {
        if (!strcmp(KEYS[i].section, section)) {
            section_known = 1;
            if (!strcmp(KEYS[i].key, name))
                break;
        }
    }
    if (i == NKEYS) {
        if (!section_known) {
            char secs[256];
            section_list(ps, secs, sizeof secs);
            return fail(ps, RBS_EINVAL, "unknown section [%s] (key %s); allowed sections:%s, case NAME", section, name, secs);
        }
        char allowed[512] = "";
        for (size_t j = 0; j < NKEYS; j++)
            if (!strcmp(KEYS[j].section, section)) {
                strncat(allowed, " ", sizeof allowed - strlen(allowed) - 1);
                strncat(allowed, KEYS[j].key, sizeof allowed - strlen(allowed) - 1);
            }
        return fail(ps, RBS_EINVAL, "unknown key %s in [%s]; allowed:%s", name, section, allowed);
    }
    if (ps->key_line[i]) {
        char l[32];
        snprintf(l, sizeof l, "%ld", ps->key_line[i]);
        return fail(ps, RBS_EINVAL, "key %s.%s given twice (first on line %s)", section, name, l);
    }
    ps->key_line[i] = ps->line;
    return set_value(ps, i, value);
}

/* Store value as key KEYS[i] after checking it like the key's type and range; inih's 1 (go on) or 0 (stop,
 * the error in ps). */
static int set_value(parse_state *ps, size_t i, const char *value)
{
    const keydef *k = &ps->kt.k[i];
    if (!strcmp(k->section, "seal") && (!strcmp(k->key, "coefficients") || !strcmp(k->key, "inlet_loss") ||
                                        !strcmp(k->key, "inlet_swirl")))
        ps->v->bulk_keys_given = 1; /* a file's or a case's: recorded in the results */
    char *base = (char *)ps->v;
    char rng[128], full[160];
    snprintf(full, sizeof full, "%s.%s", k->section, k->key);
    switch (k->type) {
    case T_SEALFORM: {
        const int f = rbs_bulkflow_parse(value);
        if (f < 0)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed childs, black-jenssen%s", full, value, "");
        ps->v->model.seal_coefficients = f;
        break;
    }
    case T_VZ:
        if (!strcmp(value, "leakage")) {
            ps->v->model.trad.v_z_leakage = 1;
            break;
        }
        {
            double d;
            if (!parse_double(value, &d))
                return fail(ps, RBS_EINVAL, "%s = \"%.60s\" is neither leakage nor a finite number (allowed leakage or %s)",
                            full, value, range_text(k, rng, sizeof rng));
        }
        /* a number keeps its meaning */
        __attribute__((fallthrough));
    case T_DOUBLE:
    case T_UINT: {
        double d;
        if (number_value(ps, k, full, value, k->type == T_UINT, &d) != RBS_OK)
            return 0; /* inih: stop (the error is in ps) */
        if (k->type == T_UINT)
            *(unsigned *)(base + k->off) = (unsigned)d;
        else
            *(double *)(base + k->off) = d;
        if (k->type == T_VZ)
            ps->v->model.trad.v_z_leakage = 0;
        break;
    }
    case T_NAME: {
        size_t n = strlen(value);
        if (n == 0 || n >= 128)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": 1 to 127 characters required%s", full, value, "");
        for (size_t j = 0; j < n; j++) {
            unsigned char c = (unsigned char)value[j];
            if (!(isalnum(c) || c == '-' || c == '_' || c == '.') || (j == 0 && c == '.'))
                return fail(ps, RBS_EINVAL, "%s = \"%.60s\": only letters, digits, '.', '_' and '-' allowed (not first '.')%s",
                            full, value, "");
        }
        memcpy(base + k->off, value, n + 1);
        break;
    }
    case T_ADMIN: { /* one line of printable text, 1 .. hi characters (bytes; UTF-8 allowed) */
        const size_t n = strlen(value), cap = (size_t)k->max;
        if (n == 0 || n > cap) {
            char nc[32], cc[32];
            snprintf(nc, sizeof nc, "%zu", n);
            snprintf(cc, sizeof cc, "%zu", cap);
            return fail(ps, RBS_EINVAL, "%s: %s characters (allowed 1 to %s)", full, nc, cc);
        }
        for (size_t j = 0; j < n; j++)
            if ((unsigned char)value[j] < 0x20 || value[j] == 0x7f) {
                char pc[32];
                snprintf(pc, sizeof pc, "%zu", j + 1);
                return fail(ps, RBS_EINVAL, "%s: a control character at position %s (allowed: printable text)%s",
                            full, pc, "");
            }
        memcpy(base + k->off, value, n + 1);
        break;
    }
    case T_TEXT:
        if (strlen(value) >= sizeof ps->v->description) {
            char nc[32];
            snprintf(nc, sizeof nc, "%zu", strlen(value));
            return fail(ps, RBS_EINVAL, "%s: %s characters (allowed at most 511)%s", full, nc, "");
        }
        snprintf(base + k->off, sizeof ps->v->description, "%s", value);
        break;
    case T_SPEED: {
        double d;
        char unit[64] = "";
        const int nc = rbs_number_parse(value, &d); /* a bare number the rule refuses: say why */
        if (nc == RBS_NUMBER_HEX || nc == RBS_NUMBER_NONFINITE || nc == RBS_NUMBER_OVERFLOW || nc == RBS_NUMBER_UNDERFLOW)
        {
            char said[256];
            snprintf(said, sizeof said, "\"%.60s\" %s", value, rbs_number_problem(nc));
            return fail(ps, RBS_EINVAL, "%s = %s (allowed %s rad/s)", full, said, range_text(k, rng, sizeof rng));
        }
        const int r = speed_with_unit(value, &d, unit, sizeof unit);
        if (r < 0)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": unknown unit \"%s\" (allowed units: rad/s, rpm; a bare number is rad/s)",
                        full, value, unit);
        if (r == 0)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\" is not a finite number with an optional unit rad/s or rpm (allowed %s rad/s)",
                        full, value, range_text(k, rng, sizeof rng));
        if (!in_range(k, d)) {
            char conv[160];
            snprintf(conv, sizeof conv, "%.60s (%.6g rad/s)", value, d);
            return fail(ps, RBS_EINVAL, "%s = %s out of range (allowed %s rad/s)", full, conv,
                        range_text(k, rng, sizeof rng));
        }
        *(double *)(base + k->off) = d;
        break;
    }
    case T_SEALMODEL: {
        const rbs_seal_type *st = rbs_seal_type_find(value);
        if (!st) {
            char names[256] = "";
            for (size_t m = 0; m < rbs_seal_type_count(); m++) {
                const size_t u = strlen(names);
                snprintf(names + u, sizeof names - u, "%s%s", m ? ", " : "", rbs_seal_type_at(m)->name);
            }
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value, names);
        }
        ps->v->model.seal.type = st;
        break;
    }
    case T_BEARINGMODEL: {
        const rbs_bearing_type *bt = rbs_bearing_type_find(value);
        if (!bt) {
            char names[256] = "";
            for (size_t m = 0; m < rbs_bearing_type_count(); m++) {
                const size_t u = strlen(names);
                snprintf(names + u, sizeof names - u, "%s%s", m ? ", " : "", rbs_bearing_type_at(m)->name);
            }
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value, names);
        }
        ps->v->model.bearing.type = bt;
        break;
    }
    case T_BCHOICE: {
        /* the choices of the key in the model that has it */
        const rbs_model_param *p = NULL;
        for (size_t m = 0; m < rbs_bearing_type_count() && !p; m++)
            p = row_param(&ps->kt, i, rbs_bearing_type_at(m));
        char names[256] = "";
        for (size_t c = 0; p && p->choices[c]; c++) {
            if (!strcmp(p->choices[c], value)) {
                *(int *)(base + k->off) = (int)c;
                return 1;
            }
            const size_t u = strlen(names);
            snprintf(names + u, sizeof names - u, "%s%s", c ? ", " : "", p->choices[c]);
        }
        return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value, names);
    }
    case T_BTABLE:
        if (!*value || strlen(value) >= RBS_BEARING_TEXT_LEN / 2)
            return fail(ps, RBS_EINVAL, "%s: a file name is required (at most 511 characters)%s%s", full, "", "");
        snprintf(base + k->off, RBS_BEARING_TEXT_LEN, "%s", value);
        break;
    case T_REFERENCE:
        if (!strcmp(value, "none"))
            ps->v->reference[0] = '\0';
        else if (!strcmp(value, "paper-table-2"))
            snprintf(ps->v->reference, sizeof ps->v->reference, "%s", value);
        else
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed none, paper-table-2%s", full, value, "");
        break;
    case T_SENS: {
        /* white-space or comma separated names, "all", or "none" */
        char tmp[512];
        snprintf(tmp, sizeof tmp, "%s", value);
        unsigned mask = 0;
        for (char *tok = strtok(tmp, " ,\t"); tok; tok = strtok(NULL, " ,\t")) {
            int found = -1;
            for (int q = 0; q < RBS_NSENS; q++)
                if (!strcmp(tok, rbs_variant_sens_name(q)))
                    found = q;
            if (!strcmp(tok, "all"))
                mask |= (1u << RBS_NSENS) - 1;
            else if (!strcmp(tok, "none"))
                ;
            else if (found < 0)
                return fail(ps, RBS_EINVAL,
                            "%s: \"%.40s\": allowed none, all or any of tau0 pressure_drop viscosity unbalance "
                            "bearing_clearance%s", full, tok, "");
            else
                mask |= 1u << found;
        }
        ps->v->sens_mask = mask;
        break;
    }
    case T_CASES:
        if (!strcmp(value, "none"))
            ps->v->cases_rule = RBS_CASES_NONE;
        else if (!strcmp(value, "api610"))
            ps->v->cases_rule = RBS_CASES_API610;
        else
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed none, api610%s", full, value, "");
        break;
    case T_SEPMARGIN: {
        if (!strcasecmp(value, "api684")) {
            ps->v->criteria.sm_mode = RBS_SM_API684;
            break;
        }
        char num[64];
        const char *pc = strchr(value, '%');
        double d;
        if (!pc || pc[1] != '\0' || (size_t)(pc - value) >= sizeof num ||
            (snprintf(num, sizeof num, "%.*s", (int)(pc - value), value), !parse_double(num, &d)))
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed api684 or a percentage 0 %% <= x <= 100 %% such as \"15 %%\"%s",
                        full, value, "");
        if (!(d >= 0.0 && d <= 100.0))
            return fail(ps, RBS_EINVAL, "%s = %s out of range (allowed api684 or 0 %% <= x <= 100 %%)%s", full, value, "");
        ps->v->criteria.sm_mode = RBS_SM_FIXED;
        ps->v->criteria.sm_fixed = d / 100.0;
        break;
    }
    case T_PATH:
        if (!*value || strlen(value) >= RBS_PATH_LEN / 2)
            return fail(ps, RBS_EINVAL, "%s: a file name is required%s%s", full, "", "");
        snprintf(base + k->off, RBS_PATH_LEN, "%s", value);
        break;
    case T_TEMPLATE:
        if (strcmp(value, "design-review") && strcmp(value, "nightly") && strcmp(value, "paper"))
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed design-review, nightly, paper%s", full, value, "");
        snprintf(base + k->off, 64, "%s", value);
        break;
    case T_UNBALANCE: {
        /* "K api" or "G<grade>" (a space after G allowed); case-insensitive words */
        char num[64];
        const char *s = value, *e;
        double d;
        int kind;
        if ((s[0] == 'G' || s[0] == 'g') && s[1]) {
            kind = RBS_UNBALANCE_ISO;
            snprintf(num, sizeof num, "%.63s", s + 1);
        } else {
            kind = RBS_UNBALANCE_API;
            e = s + strlen(s);
            while (e > s && isalpha((unsigned char)e[-1]))
                e--;
            if (strcasecmp(e, "api") || (size_t)(e - s) >= sizeof num)
                kind = -1;
            else
                snprintf(num, sizeof num, "%.*s", (int)(e - s), s);
        }
        const double hi = kind == RBS_UNBALANCE_ISO ? 4000.0 : 100.0;
        if (kind < 0 || !parse_double(num, &d) || !(d > 0.0 && d <= hi))
            return fail(ps, RBS_EINVAL,
                        "%s = \"%.60s\": allowed \"K api\" with 0 < K <= 100 (K x the API level 6350 W/N g mm, e.g. "
                        "\"4 api\") or an ISO 21940-11 grade \"G\" with 0 < G <= 4000 mm/s (e.g. \"G6.3\")%s",
                        full, value, "");
        ps->v->unbalance.kind = kind;
        ps->v->unbalance.value = d;
        break;
    }
    case T_EFORM:
        if (!strcmp(value, "childs"))
            ps->v->model.seal.e_formula = RBS_E_CHILDS;
        else if (!strcmp(value, "paper"))
            ps->v->model.seal.e_formula = RBS_E_PAPER;
        else
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed childs, paper%s", full, value, "");
        break;
    case T_KERNEL: {
        rbs_rbf_kernel kk = rbs_rbf_kernel_parse(value);
        if (!kk)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed linear, cubic, quintic, thin-plate%s", full, value, "");
        ps->v->model.kernel = kk;
        break;
    }
    case T_STABRULE: {
        const int m = rbs_criteria_stab_rule_parse(value);
        if (m < 0)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed range, mcs, trip%s", full, value, "");
        ps->v->criteria.stability_speeds = m;
        break;
    }
    case T_MODE: {
        int m = rbs_mode_parse(value);
        char allowed[64];
        if (m < 0)
            return fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value,
                        rbs_names_join(RBS_NAMES_MODE, allowed, sizeof allowed));
        ps->v->sweep.mode = m;
        break;
    }
    case T_SPEEDS: {
        size_t n = 0;
        char tmp[RBS_VARIANT_MAX_LINE + 1];
        snprintf(tmp, sizeof tmp, "%s", value);
        /* walk the commas by hand: strtok would silently merge "300,,400"; an empty value = no speeds */
        char *tok = tmp;
        while (isspace((unsigned char)*tok))
            tok++;
        if (!*tok)
            tok = NULL;
        for (char *next; tok; tok = next) {
            next = strchr(tok, ',');
            if (next)
                *next++ = '\0';
            double d;
            char unit[64] = "";
            if (n >= RBS_MAX_REPORT_SPEEDS)
                return fail(ps, RBS_EINVAL, "%s: more than 32 speeds%s%s", full, "", "");
            while (isspace((unsigned char)*tok))
                tok++;
            const int r = speed_with_unit(tok, &d, unit, sizeof unit);
            if (r < 0)
                return fail(ps, RBS_EINVAL, "%s: \"%.40s\": unknown unit \"%s\" (allowed units: rad/s, rpm; a bare number is rad/s)",
                            full, tok, unit);
            if (r == 0 || !in_range(k, d))
                return fail(ps, RBS_EINVAL, "%s: \"%.40s\" is not a speed (allowed %s rad/s; a unit rad/s or rpm may follow the number)", full, tok,
                            range_text(k, rng, sizeof rng));
            ps->v->report_speeds[n++] = d;
        }
        ps->v->n_report_speeds = n;
        break;
    }
    }
    return 1;
}

static long key_line(const parse_state *ps, const char *section, const char *key)
{
    const keydef *const KEYS = ps->kt.k;
    const size_t NKEYS = ps->kt.n;
    for (size_t i = 0; i < NKEYS; i++)
        if (!strcmp(KEYS[i].section, section) && !strcmp(KEYS[i].key, key))
            return ps->key_line[i];
    return 0;
}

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
        long l = key_line(ps, sec, dot + 1);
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
        line[i] = key_line(ps, "operating", keys[i]);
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
    const long lu = key_line(ps, "rotor", "unbalance");
    if (!lu)
        return RBS_OK;
    const long le = key_line(ps, "rotor", "e1");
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
    const long lm = key_line(ps, "bearing", "model");
    char own[256] = "";
    for (size_t j = 0; j < bt->n_params; j++) {
        const size_t u = strlen(own);
        snprintf(own + u, sizeof own - u, " %s", bt->params[j].key);
    }
    for (size_t i = ps->kt.model_lo; i < ps->kt.model_hi; i++) {
        const rbs_model_param *p = row_param(&ps->kt, i, bt);
        if (ps->key_line[i] && !p && base_bt && base_bt != bt && row_param(&ps->kt, i, base_bt) &&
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

/* The variant in buf with case want applied (NULL: none). */
static int parse_text(rbs_variant *v, const char *buf, size_t len, const char *name, const char *want, rbs_error *err)
{
    set_defaults(v, name);
    snprintf(v->path, sizeof v->path, "%s", name);
    parse_state ps = {.v = v, .name = name, .err = err, .st = RBS_OK, .buf = buf, .len = len, .want_case = want};
    keys_build(&ps.kt);
    for (size_t i = 0; i < len; i++)
        if (buf[i] == '\0')
            return rbs_error_set(err, RBS_EPARSE, "%s: binary content (NUL byte at offset %zu); expected an INI text file",
                                 name, i);
    int st = scan_cases(&ps);
    if (st != RBS_OK)
        return st;
    int r = ini_parse_stream(reader, &ps, handler, &ps);
    /* inih goes on after a syntax error, so a value error on a later line (e.g. a key of the section whose
     * header was malformed) must not hide it: report the first error of the file */
    if (r > 0 && (ps.st == RBS_OK || r < ps.err_line))
        return rbs_error_set(err, RBS_EPARSE, "%s:%d: syntax error (expected [section] or key = value)", name, r);
    if (ps.st != RBS_OK)
        return ps.st;
    if (r < 0)
        return rbs_error_set(err, RBS_EIO, "%s: cannot parse (inih error %d)", name, r);
    st = check_bands(&ps, v);
    if (st == RBS_OK)
        st = standard_cases(&ps);
    if (st == RBS_OK)
        st = sensitivity_cases(&ps);
    if (st != RBS_OK)
        return st;
    const rbs_bearing_type *base_bt = rbs_bearing_params_type(&v->model.bearing); /* before the case */
    const rbs_variant_case *applied = NULL;
    if (want && *want) {
        const int j = find_case(v, want, strlen(want));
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
        st = apply_case(&ps, &v->cases[j]);
        if (st != RBS_OK)
            return st;
        applied = &v->cases[j];
    }
    st = check_model_keys(&ps, v, base_bt, applied);
    if (st != RBS_OK)
        return st;
    for (size_t i = ps.kt.model_lo; i < ps.kt.model_hi; i++)
        if (ps.kt.k[i].type == T_BTABLE && ps.key_line[i] && row_param(&ps.kt, i, rbs_bearing_params_type(&v->model.bearing)))
            v->bearing_table_line = ps.key_line[i];
    /* the default samples table follows the variant's name (as documented: <name>-samples.csv), which the
     * file may have set */
    if (!key_line(&ps, "vp", "samples"))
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
                                 v->report_speeds[i], key_line(&ps, "report", "speeds") ? "" : " (default)", s->start,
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
            return rbs_error_prefix(err, "%s:%ld: bearing.%s", path, line, p->key);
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
        return rbs_error_prefix(err, "%s: [vp] samples", path);
    st = rbs_model_fit_surfaces_ex(&v->model, &v->samples, loo, cancel, err);
    if (st != RBS_OK) {
        /* samples the surfaces cannot interpolate (all on one line, ...) are an input error of the table */
        if (st == RBS_ENUMERIC || st == RBS_EINVAL) {
            char m[RBS_ERRMSG_LEN];
            snprintf(m, sizeof m, "%s", err ? err->msg : "");
            st = rbs_error_set(err, RBS_EINVAL,
                               "%s: [vp] samples: %s: %s", path,
                               v->samples_path, m);
        } else
            rbs_error_prefix(err, "%s: [vp] samples: %s", path, v->samples_path);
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

size_t rbs_variant_key_reference(char *buf, size_t len)
{
    size_t used = 0;
    char rng[128];
    used += (size_t)snprintf(buf, len, "| section | key | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n");
    keytab *kt = malloc(sizeof *kt);
    if (!kt)
        return 0;
    keys_build(kt);
    for (size_t i = 0; i < kt->n; i++) {
        const keydef *k = &kt->k[i];
        const char *r = (k->type == T_DOUBLE || k->type == T_UINT || k->type == T_SPEEDS || k->type == T_SPEED ||
                         k->type == T_VZ)
                            ? range_text(k, rng, sizeof rng) : "see meaning";
        int n = snprintf(used < len ? buf + used : NULL, used < len ? len - used : 0, "| [%s] | %s | %s | %s | %s | %s |\n",
                         k->section, k->key, k->unit, k->def, r, k->help);
        used += (size_t)n;
    }
    free(kt);
    return used;
}

/* The notes of rbs_results.seal_notes: (1) a seal clearance other than the paper's 0.4 mm (the clearance
 * at which the paper's constant v_z was set) while [traditional] v_z stays a constant, with the leakage
 * velocity of the bulk-flow model at both clearances (speed omega); (2) with v_z = leakage, a transitional
 * Reynolds number at omega; (3) the short-seal solution (§3.1, and [seal] coefficients = childs) beyond
 * L/D = 0.5. */
static void seal_notes(const rbs_variant *v, double omega, char *buf, size_t len)
{
    buf[0] = '\0';
    const rbs_model *m = &v->model;
    rbs_seal_params ref;
    rbs_seal_params_default(&ref);
    if (!m->trad.v_z_leakage && fabs(m->seal.clearance - ref.clearance) > 1e-9 * ref.clearance) {
        rbs_bulkflow_params p, p0;
        rbs_bulkflow_params_from_seal(&m->seal, m->seal_inlet_loss, m->seal_inlet_swirl, &p);
        p0 = p;
        p0.clearance = ref.clearance;
        rbs_bulkflow_leakage l, l0;
        char vs[160] = "";
        if (rbs_bulkflow_leakage_solve(&p, omega, &l, NULL) == RBS_OK &&
            rbs_bulkflow_leakage_solve(&p0, omega, &l0, NULL) == RBS_OK)
            snprintf(vs, sizeof vs, " (the bulk-flow leakage velocity at %.4g rad/s: %.3g m/s at this clearance, %.3g m/s at "
                     "0.4 mm)", omega, l.V, l0.V);
        snprintf(buf, len,
                 "Seal clearance %.4g mm differs from the paper's 0.4 mm while the traditional axial velocity stays the "
                 "constant v_z = %g m/s%s: the traditional seal coefficients do not follow the clearance (set "
                 "[traditional] v_z = leakage).", 1e3 * m->seal.clearance, m->trad.v_z, vs);
    }
    if (m->trad.v_z_leakage) { /* a transitional leakage flow (a laminar one is refused by the parser) */
        rbs_bulkflow_params p;
        rbs_bulkflow_params_from_seal(&m->seal, m->seal_inlet_loss, m->seal_inlet_swirl, &p);
        rbs_bulkflow_leakage l;
        char w[320] = "";
        if (rbs_bulkflow_leakage_solve(&p, omega, &l, NULL) == RBS_OK &&
            rbs_bulkflow_check_re(&l, w, sizeof w, NULL) == RBS_OK && w[0]) {
            const size_t u = strlen(buf);
            snprintf(buf + u, len - u, "%s%s (v_z = leakage at %.4g rad/s).", u ? "\n" : "", w, omega);
        }
    }
    const double LD = m->seal.length / (2.0 * m->seal.radius);
    if (m->seal_coefficients == RBS_BULKFLOW_CHILDS && LD > RBS_BULKFLOW_SHORT_LD) {
        const size_t u = strlen(buf);
        snprintf(buf + u, len - u,
                 "%sSeal L/D = %.3g is beyond the short-seal solution's range (L/D <= %g): published comparisons show its "
                 "coefficients off by 2-3x ([seal] coefficients = black-jenssen corrects for length).",
                 u ? "\n" : "", LD, RBS_BULKFLOW_SHORT_LD);
    }
}

int rbs_variant_describe(const rbs_variant *v, rbs_results *r, rbs_error *err)
{
    snprintf(r->tool_version, sizeof r->tool_version, "%s", RBS_VERSION);
    snprintf(r->variant_name, sizeof r->variant_name, "%s", v->name);
    snprintf(r->variant_description, sizeof r->variant_description, "%s", v->description);
    snprintf(r->variant_path, sizeof r->variant_path, "%s", v->path);
    snprintf(r->samples_path, sizeof r->samples_path, "%s", v->samples_path);
    int st = rbs_hash_file(v->path, r->ini_sha256, err);
    if (st == RBS_OK)
        st = rbs_hash_file(v->samples_path, r->samples_sha256, err);
    if (st != RBS_OK)
        return st;
    snprintf(r->template_name, sizeof r->template_name, "%s", v->template_name);
    snprintf(r->reference, sizeof r->reference, "%s", v->reference);
    snprintf(r->revision, sizeof r->revision, "%s", v->revision);
    snprintf(r->prepared, sizeof r->prepared, "%s", v->prepared);
    snprintf(r->checked, sizeof r->checked, "%s", v->checked);
    r->n_report_speeds = v->n_report_speeds;
    memcpy(r->report_speeds, v->report_speeds, v->n_report_speeds * sizeof(double));
    r->operating = v->operating;
    r->criteria = v->criteria;
    r->n_params = 0;
    const char *base = (const char *)v;
    keytab *kt = malloc(sizeof *kt);
    if (!kt)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    keys_build(kt);
    const rbs_bearing_type *bt = rbs_bearing_params_type(&v->model.bearing);
    for (size_t i = 0; i < kt->n && r->n_params < sizeof r->params / sizeof r->params[0]; i++) {
        const keydef *k = &kt->k[i];
        if (k->type == T_BEARINGMODEL && bt == rbs_bearing_type_at(0))
            continue; /* the default model: recorded only when another is chosen */
        if (i >= kt->model_lo && i < kt->model_hi && !row_param(kt, i, bt))
            continue; /* a key of another bearing model */
        /* [operating] and [criteria] are recorded with the verdict (methods.<m>.criteria), not here */
        if (!strcmp(k->section, "variant") || !strcmp(k->section, "report") || !strcmp(k->section, "operating") ||
            !strcmp(k->section, "criteria"))
            continue;
        if (!v->bulk_keys_given && !strcmp(k->section, "seal") &&
            (k->type == T_SEALFORM || !strcmp(k->key, "inlet_loss") || !strcmp(k->key, "inlet_swirl")))
            continue;
        if (k->type == T_UNBALANCE && v->unbalance.kind == RBS_UNBALANCE_E1)
            continue; /* e1 as given: its row is e1's */
        if (k->type == T_SEALMODEL && rbs_seal_params_type(&v->model.seal) == rbs_seal_type_at(0))
            continue; /* the default model: recorded only when another is chosen */
        /* the seal models' keys are all recorded, whichever model is chosen (a dry case keeps the wet seal's
         * n1, n2 in its results, as before the seal models had records) */
        if (k->type == T_DOUBLE && isnan(*(const double *)(base + k->off)))
            continue; /* an optional key the file does not give (bearing.clearance_min, ...) */
        __typeof__(r->params[0]) *p = &r->params[r->n_params++];
        memset(p, 0, sizeof *p);
        snprintf(p->section, sizeof p->section, "%s", k->section);
        snprintf(p->key, sizeof p->key, "%s", k->key);
        snprintf(p->unit, sizeof p->unit, "%s", k->unit);
        p->value = NAN;
        switch (k->type) {
        case T_VZ:
            if (v->model.trad.v_z_leakage)
                snprintf(p->text, sizeof p->text, "leakage");
            else
                p->value = v->model.trad.v_z;
            break;
        case T_SEALFORM: snprintf(p->text, sizeof p->text, "%s", rbs_bulkflow_name(v->model.seal_coefficients)); break;
        case T_DOUBLE:
        case T_SPEED: p->value = *(const double *)(base + k->off); break;
        case T_UINT: p->value = (double)*(const unsigned *)(base + k->off); break;
        case T_EFORM: snprintf(p->text, sizeof p->text, "%s", v->model.seal.e_formula == RBS_E_PAPER ? "paper" : "childs"); break;
        case T_KERNEL: snprintf(p->text, sizeof p->text, "%s", rbs_rbf_kernel_name(v->model.kernel)); break;
        case T_MODE: snprintf(p->text, sizeof p->text, "%s", rbs_mode_name(v->sweep.mode)); break;
        case T_SEALMODEL: snprintf(p->text, sizeof p->text, "%s", rbs_seal_params_type(&v->model.seal)->name); break;
        case T_BEARINGMODEL: snprintf(p->text, sizeof p->text, "%s", bt->name); break;
        case T_BCHOICE: {
            const rbs_model_param *mp = row_param(kt, i, bt);
            snprintf(p->text, sizeof p->text, "%s", mp->choices[*(const int *)(base + k->off)]);
            break;
        }
        case T_BTABLE: snprintf(p->text, sizeof p->text, "%s", base + k->off); break;
        case T_UNBALANCE:
            snprintf(p->text, sizeof p->text, v->unbalance.kind == RBS_UNBALANCE_ISO ? "G%g" : "%g api",
                     v->unbalance.value);
            break;
        case T_PATH: {
            const char *b = strrchr(v->samples_path, '/');
            snprintf(p->text, sizeof p->text, "%s", b ? b + 1 : v->samples_path);
            break;
        }
        default: break;
        }
    }
    free(kt);
    free(r->samples);
    r->n_samples = v->samples.n;
    r->samples = malloc(5 * (v->samples.n ? v->samples.n : 1) * sizeof(double));
    if (!r->samples)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    for (size_t i = 0; i < v->samples.n; i++) {
        r->samples[5 * i] = v->samples.eps[i];
        r->samples[5 * i + 1] = v->samples.rpm[i];
        r->samples[5 * i + 2] = v->samples.v_z[i];
        r->samples[5 * i + 3] = v->samples.z[i];
        r->samples[5 * i + 4] = v->samples.tau[i];
    }
    r->samples_stand_in = v->samples.stand_in;
    snprintf(r->samples_note, sizeof r->samples_note, "%s", v->samples.note);
    snprintf(r->kernel, sizeof r->kernel, "%s", rbs_rbf_kernel_name(v->model.kernel));
    memcpy(r->loo_rms, v->model.loo_rms, sizeof r->loo_rms);
    memcpy(r->loo_max, v->model.loo_max, sizeof r->loo_max);
    r->e_formula_paper = v->model.seal.e_formula == RBS_E_PAPER;
    const double mid = 0.5 * (v->sweep.start + v->sweep.stop);
    snprintf(r->case_name, sizeof r->case_name, "%s", v->case_name);
    const rbs_rotor_params *rp = &v->model.rotor;
    snprintf(r->unbalance_rule, sizeof r->unbalance_rule, "%s",
             v->unbalance.kind == RBS_UNBALANCE_API ? "api" : v->unbalance.kind == RBS_UNBALANCE_ISO ? "iso" : "e1");
    r->unbalance_rule_value = v->unbalance.kind == RBS_UNBALANCE_E1 ? NAN : v->unbalance.value;
    r->unbalance_gmm = rbs_unbalance_gmm(rp->m1, rp->e1);
    r->unbalance_api_level =
        v->operating.given ? rbs_unbalance_api_level(rp->m1 + rp->m2 + rp->m3, v->operating.max) : NAN;
    r->seal_shaft_ratio = NAN;
    seal_notes(v, mid, r->seal_notes, sizeof r->seal_notes);
    r->bearing_description[0] = '\0';
    if (bt != rbs_bearing_type_at(0))
        bt->describe(&v->model.bearing, r->bearing_description, sizeof r->bearing_description);
    r->bearing_data_sha256[0] = '\0';
    if (v->model.bearing.data) { /* the table's file (bearing_table.h: its resolved path) */
        const rbs_bearing_table *t = v->model.bearing.data;
        st = rbs_hash_file(t->file, r->bearing_data_sha256, err);
        if (st != RBS_OK)
            return st;
    }
    r->seal_shaft_ratio = rbs_model_seal_shaft_ratio(&v->model, mid); /* core's (model.c) */
    return RBS_OK;
}
