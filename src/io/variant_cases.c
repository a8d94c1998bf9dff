/* variant_cases.c — the review cases of a variant file (rbs/variant.h): the [case NAME] headers registered
 * with their lines, each key line of a case section checked against the key table (some keys a case may
 * not override), a case's overrides applied over the variant, the standard review matrix of [report]
 * cases = api610, the sensitivity cases of [report] sensitivity (sens-<input>-lo and -hi), and the check of
 * the bearing clearance and viscosity bands.
 *
 * Method: each override is checked like the key itself (a factor "1.25x" scales the value the variant has,
 * and the result must be inside the key's range); the key's line becomes the override's, so the cross-key
 * rules name it. References: doc/method.md §8.1 (review cases), §8.3 (sensitivity). */
#include "rbs/variant.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/unbalance.h"

#include "variant_priv.h"

/* The case name of a section "case NAME" (white space around and between allowed), or NULL. */
const char *rbs_vr_case_of_section(const char *section)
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

int rbs_vr_find_case(const rbs_variant *v, const char *name, size_t len)
{
    for (size_t j = 0; j < v->n_cases; j++)
        if (strlen(v->cases[j].name) == len && !strncmp(v->cases[j].name, name, len))
            return (int)j;
    return -1;
}

int rbs_variant_case_index(const rbs_variant *v, const char *name)
{
    return rbs_vr_find_case(v, name, strlen(name));
}

/* Register every [case NAME] header of the text with its line (inih calls the handler only for keys, so an
 * empty case section is found here). */
int rbs_vr_scan_cases(parse_state *ps)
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
        rbs_vr_rstrip(sec);
        const char *t = rbs_vr_lskip(sec);
        if (!strcmp(t, "case"))
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: [case] needs a name: [case NAME] (letters, digits, . _ -)",
                                 ps->name, line);
        const char *cn = rbs_vr_case_of_section(t);
        if (!cn)
            continue;
        if (!case_name_ok(cn, strlen(cn)))
            return rbs_error_set(ps->err, RBS_EINVAL,
                                 "%s:%ld: case name \"%.60s\": 1 to 63 letters, digits, '.', '_' or '-' allowed (not "
                                 "first '.')", ps->name, line, cn);
        const int j = rbs_vr_find_case(ps->v, cn, strlen(cn));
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
int rbs_vr_case_line(parse_state *ps, const char *section, const char *name, const char *value)
{
    char cn[RBS_VARIANT_MAX_LINE + 1];
    snprintf(cn, sizeof cn, "%s", rbs_vr_case_of_section(section));
    rbs_vr_rstrip(cn);
    const int j = rbs_vr_find_case(ps->v, cn, strlen(cn));
    if (j < 0) /* rbs_vr_scan_cases registered every header it could read */
        return rbs_vr_fail(ps, RBS_EINVAL, "key %s in an unreadable case section [%.60s]%s", name, section, "");
    rbs_variant_case *c = &ps->v->cases[j];
    const int i = key_index(ps, name);
    if (i < 0)
        return rbs_vr_fail(ps, RBS_EINVAL,
                    "unknown key %.80s in [case %s]; a case overrides a variant key as section.key = value (e.g. "
                    "seal.clearance = 2x), see rbsreport --help-format%s", name, c->name, "");
    if (case_forbidden(&ps->kt.k[i]))
        return rbs_vr_fail(ps, RBS_EINVAL,
                    "%s in [case %s]: a case may override any key except variant.name, the sweep range "
                    "(sweep.start, sweep.stop, sweep.step) and report.cases%s", name, c->name, "");
    for (size_t q = 0; q < c->n; q++)
        if (!strcmp(c->over[q].key, name)) {
            char l[32];
            snprintf(l, sizeof l, "%ld", c->over[q].line);
            return rbs_vr_fail(ps, RBS_EINVAL, "key %s given twice in [case %s] (first on line %s)", name, c->name, l);
        }
    if (c->n >= RBS_MAX_CASE_OVERRIDES)
        return rbs_vr_fail(ps, RBS_EINVAL, "[case %s]: more than 16 overrides%s%s", c->name, "", "");
    if (strlen(value) >= sizeof c->over[0].value)
        return rbs_vr_fail(ps, RBS_EINVAL, "%s in [case %s]: value longer than 127 characters%s", name, c->name, "");
    rbs_case_override *o = &c->over[c->n++];
    snprintf(o->key, sizeof o->key, "%s", name);
    snprintf(o->value, sizeof o->value, "%s", value);
    o->line = ps->line;
    return 1;
}

/* "<factor>x" (white space allowed before x): RBS_OK with the factor, else RBS_EINVAL. */
static int scale_factor(const char *value, double *f)
{
    char t[128];
    snprintf(t, sizeof t, "%s", value);
    rbs_vr_rstrip(t);
    const size_t n = strlen(t);
    if (n < 2 || (t[n - 1] != 'x' && t[n - 1] != 'X'))
        return RBS_EINVAL;
    t[n - 1] = '\0';
    return rbs_vr_parse_double(t, f);
}

/* Apply the overrides of case c: each checked like the key itself (a factor scales the value the variant
 * has, and the result must be inside the key's range); the key's line becomes the override's, so the
 * cross-key rules name it. */
int rbs_vr_apply_case(parse_state *ps, const rbs_variant_case *c)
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
        if (scale_factor(o->value, &f) == RBS_OK) {
            char rng[128], num[64];
            double cur;
            if (k->type == T_DOUBLE || k->type == T_SPEED || (k->type == T_VZ && !ps->v->model.trad.v_z_leakage))
                cur = *(double *)(base + k->off);
            else if (k->type == T_UINT)
                cur = (double)*(unsigned *)(base + k->off);
            else {
                rbs_vr_fail(ps, RBS_EINVAL, "[case %s]: %s = %.60s: only a number-valued key can be scaled by a factor",
                     c->name, o->key, o->value);
                return ps->st;
            }
            if (!(f > 0.0) || !isfinite(cur)) {
                rbs_vr_fail(ps, RBS_EINVAL, "[case %s]: %s = %.60s: the factor must be > 0 and the variant's value a number",
                     c->name, o->key, o->value);
                return ps->st;
            }
            const double nv = cur * f;
            if (!rbs_vr_in_range(k, nv) || (k->type == T_UINT && nv != floor(nv))) {
                snprintf(num, sizeof num, "%.6g", nv);
                char what[200];
                snprintf(what, sizeof what, "%s = %.40s gives %s", o->key, o->value, num);
                rbs_vr_fail(ps, RBS_EINVAL, "[case %s]: %s, out of range (allowed %s)", c->name, what,
                     k->type == T_UINT && nv != floor(nv) ? "a whole number" : rbs_vr_range_text(k, rng, sizeof rng));
                return ps->st;
            }
            if (k->type == T_UINT)
                *(unsigned *)(base + k->off) = (unsigned)nv;
            else
                *(double *)(base + k->off) = nv;
        } else if (!rbs_vr_set_value(ps, (size_t)i, o->value))
            return ps->st;
    }
    return ps->st;
}

/* The standard review matrix of [report] cases = api610 (doc/method.md §8.1), for every case the file does
 * not define itself. */
static int add_standard_case(rbs_variant *v, const char *name, long line, const char *note, const char *key,
                             const char *value)
{
    if (rbs_vr_find_case(v, name, strlen(name)) >= 0)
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

int rbs_vr_standard_cases(parse_state *ps)
{
    rbs_variant *v = ps->v;
    if (v->cases_rule != RBS_CASES_API610)
        return RBS_OK;
    const long line = rbs_vr_key_line(ps, "report", "cases");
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
int rbs_vr_sensitivity_cases(parse_state *ps)
{
    rbs_variant *v = ps->v;
    static const char *const KEY[RBS_NSENS] = {"traditional.tau0", "seal.pressure_drop", "bearing.viscosity",
                                                "rotor.e1", "bearing.clearance"};
    const long line = rbs_vr_key_line(ps, "report", "sensitivity");
    for (int q = 0; q < RBS_NSENS; q++) {
        if (!(v->sens_mask & (1u << q)))
            continue;
        for (int s = -1; s <= 1; s += 2) {
            char name[64], val[64], note[256];
            snprintf(name, sizeof name, "sens-%s-%s", rbs_variant_sens_name(q), s < 0 ? "lo" : "hi");
            snprintf(val, sizeof val, "%.17gx", 1.0 + s * v->sens_step);
            snprintf(note, sizeof note, "sensitivity: %s %s by %g %% (informative)", rbs_variant_sens_name(q),
                     s < 0 ? "lowered" : "raised", 100.0 * v->sens_step);
            if (rbs_vr_find_case(v, name, strlen(name)) >= 0)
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
int rbs_vr_check_bands(const parse_state *ps, const rbs_variant *v)
{
    const double c = v->model.bearing.clearance, mu = v->model.bearing.viscosity;
    const struct { double lo, hi; const char *klo, *khi, *kmid; } B[2] = {
        {v->bearing_clearance_min, v->bearing_clearance_max, "clearance_min", "clearance_max", "clearance"},
        {v->viscosity_hot, v->viscosity_cold, "viscosity_hot", "viscosity_cold", "viscosity"}};
    const double mid[2] = {c, mu};
    for (int b = 0; b < 2; b++) {
        if (isfinite(B[b].lo) && !(B[b].lo <= mid[b]))
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: bearing.%s = %g must be <= bearing.%s = %g", ps->name,
                                 rbs_vr_key_line(ps, "bearing", B[b].klo), B[b].klo, B[b].lo, B[b].kmid, mid[b]);
        if (isfinite(B[b].hi) && !(B[b].hi >= mid[b]))
            return rbs_error_set(ps->err, RBS_EINVAL, "%s:%ld: bearing.%s = %g must be >= bearing.%s = %g", ps->name,
                                 rbs_vr_key_line(ps, "bearing", B[b].khi), B[b].khi, B[b].hi, B[b].kmid, mid[b]);
    }
    return RBS_OK;
}
