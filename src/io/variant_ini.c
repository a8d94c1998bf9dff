/* variant_ini.c — the INI reading of a variant file (rbs/variant.h) on top of inih (ini_parse_stream with a
 * line-counting reader, so every message can name file:line): the line reader, the speeds with units, the
 * error of a line, the number values inside a key's range, the handler and each key's value by its type.
 * Long lines: Debian's libinih is built with a 200-byte line buffer, so the reader hands inih at most 199
 * characters per line. A longer line (up to RBS_VARIANT_MAX_LINE) is reduced first with inih's own rules:
 * a comment or blank line becomes an empty line; a key line loses its inline comment (";" after white
 * space) and, when the value still does not fit, inih gets "key =" while the value is kept aside and the
 * handler takes it from there for that line. Line numbers stay those of the file.
 * Speed-valued keys take an optional unit, "rad/s" (the default) or "rpm". Numbers: rbs/number.h.
 * References: doc/method.md §8. */
#include "rbs/variant.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "rbs/analysis.h"
#include "rbs/bearing_model.h"
#include "rbs/bulkflow.h"
#include "rbs/number.h"
#include "rbs/seal_model.h"
#include "rbs/rotor_type.h"
#include "rbs/unbalance.h"

#include "variant_priv.h"

/* inih's tokenizer rules (ini.c): white space, and a ';' after white space starts an inline comment */
char *rbs_vr_rstrip(char *t)
{
    char *e = t + strlen(t);
    while (e > t && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return t;
}
char *rbs_vr_lskip(char *t)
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

char *rbs_vr_reader(char *str, int num, void *stream)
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
    rbs_vr_rstrip(p);
    char *t = rbs_vr_lskip(p);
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
    char *key = rbs_vr_rstrip(t), *value = e + 1;
    *find_chars_or_comment(value, NULL) = '\0';
    value = rbs_vr_rstrip(rbs_vr_lskip(value));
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

/* the number rule of every input file (rbs/number.h: decimal only, subnormals finite) */
int rbs_vr_parse_double(const char *s, double *out)
{
    return rbs_number_parse(s, out) == RBS_NUMBER_OK ? RBS_OK : RBS_EINVAL;
}

/* "<number> [unit]": unit rad/s (default) or rpm, case-insensitive. RBS_OK, RBS_EPARSE no number, RBS_EINVAL
 * a number with an unknown unit (the unit, at most ulen - 1 characters, goes to unit). */

static int speed_with_unit(const char *s, double *out, char *unit, size_t ulen)
{
    while (isspace((unsigned char)*s))
        s++;
    const char *e = s;
    while (*e && (isdigit((unsigned char)*e) || *e == '.' || *e == 'e' || *e == 'E' || *e == '+' || *e == '-'))
        e++;
    char num[64];
    if (e == s || (size_t)(e - s) >= sizeof num)
        return RBS_EPARSE;
    snprintf(num, sizeof num, "%.*s", (int)(e - s), s);
    double v;
    if (rbs_vr_parse_double(num, &v) != RBS_OK)
        return RBS_EPARSE;
    while (isspace((unsigned char)*e))
        e++;
    char u[64];
    snprintf(u, sizeof u, "%s", e);
    rbs_vr_rstrip(u);
    if (!*u || !strcasecmp(u, "rad/s")) {
        *out = v;
        return RBS_OK;
    }
    if (!strcasecmp(u, "rpm")) {
        *out = v * 2.0 * M_PI / 60.0;
        return RBS_OK;
    }
    if (unit && ulen)
        snprintf(unit, ulen, "%s", u);
    return RBS_EINVAL;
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

_Static_assert(RBS_MIN_KEPT_REVOLUTIONS >= 2 * RBS_PERIOD_MAX, "the kept window must hold 2 x RBS_PERIOD_MAX points");

int rbs_vr_fail(parse_state *ps, int status, const char *fmt, const char *a, const char *b, const char *c)
{
    if (ps->st == RBS_OK) {
        char m[RBS_ERRMSG_LEN];
        snprintf(m, sizeof m, fmt, a, b, c);
        ps->st = rbs_error_set(ps->err, status, "%s:%ld: %s", ps->name, ps->line, m);
        ps->err_line = ps->line;
    }
    return 0;
}

/* The number of key k (full = "section.key") from its text: a finite number (a whole one when whole) inside
 * the key's range, else the error naming the allowed range. */
static int number_value(parse_state *ps, const keydef *k, const char *full, const char *value, int whole, double *d)
{
    char rng[128];
    /* rbs_vr_fail() returns inih's 0 ("stop"), not a status: return RBS_EINVAL here, or the caller would store an
     * out-of-range value (found by the fuzzer: 7.8e74 converted to unsigned) */
    const int nc = rbs_number_parse(value, d);
    if (nc != RBS_NUMBER_OK || (whole && *d != floor(*d))) {
        if (nc == RBS_NUMBER_OK || (whole && nc == RBS_NUMBER_SYNTAX))
            rbs_vr_fail(ps, RBS_EINVAL, whole ? "%s = \"%.60s\" is not a whole number (allowed %s)"
                                       : "%s = \"%.60s\" is not a finite number (allowed %s)",
                 full, value, rbs_vr_range_text(k, rng, sizeof rng));
        else
        {
            char said[256];
            snprintf(said, sizeof said, "\"%.60s\" %s", value, rbs_number_problem(nc));
            rbs_vr_fail(ps, RBS_EINVAL, "%s = %s (allowed %s)", full, said, rbs_vr_range_text(k, rng, sizeof rng));
        }
        return RBS_EINVAL;
    }
    if (!rbs_vr_in_range(k, *d)) {
        rbs_vr_fail(ps, RBS_EINVAL, "%s = %s out of range (allowed %s)", full, value, rbs_vr_range_text(k, rng, sizeof rng));
        return RBS_EINVAL;
    }
    return RBS_OK;
}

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

int rbs_vr_handler(void *user, const char *section, const char *name, const char *value)
{
    parse_state *ps = user;
    if (ps->st != RBS_OK)
        return 0;
    if (ps->stash_line && ps->stash_line == ps->line)
        value = ps->stash; /* the value of a long line (see rbs_vr_reader) */
    if (rbs_vr_case_of_section(section))
        return rbs_vr_case_line(ps, section, name, value);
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
            return rbs_vr_fail(ps, RBS_EINVAL, "unknown section [%s] (key %s); allowed sections:%s, case NAME", section, name, secs);
        }
        char allowed[512] = "";
        for (size_t j = 0; j < NKEYS; j++)
            if (!strcmp(KEYS[j].section, section)) {
                strncat(allowed, " ", sizeof allowed - strlen(allowed) - 1);
                strncat(allowed, KEYS[j].key, sizeof allowed - strlen(allowed) - 1);
            }
        return rbs_vr_fail(ps, RBS_EINVAL, "unknown key %s in [%s]; allowed:%s", name, section, allowed);
    }
    if (ps->key_line[i]) {
        char l[32];
        snprintf(l, sizeof l, "%ld", ps->key_line[i]);
        return rbs_vr_fail(ps, RBS_EINVAL, "key %s.%s given twice (first on line %s)", section, name, l);
    }
    ps->key_line[i] = ps->line;
    return rbs_vr_set_value(ps, i, value);
}

/* Store value as key KEYS[i] after checking it like the key's type and range; inih's 1 (go on) or 0 (stop,
 * the error in ps). */
/* The registered names of a model table, for the message of an unknown [rotor|seal|bearing] model. */
static const char *rotor_name_at(size_t m)
{
    return rbs_rotor_type_at(m)->name;
}
static const char *seal_name_at(size_t m)
{
    return rbs_seal_type_at(m)->name;
}
static const char *bearing_name_at(size_t m)
{
    return rbs_bearing_type_at(m)->name;
}
static int model_unknown(parse_state *ps, const char *full, const char *value, size_t n,
                         const char *(*name_at)(size_t))
{
    char names[256] = "";
    for (size_t m = 0; m < n; m++) {
        const size_t u = strlen(names);
        snprintf(names + u, sizeof names - u, "%s%s", m ? ", " : "", name_at(m));
    }
    return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value, names);
}

int rbs_vr_set_value(parse_state *ps, size_t i, const char *value)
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
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed childs, black-jenssen%s", full, value, "");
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
            if (rbs_vr_parse_double(value, &d) != RBS_OK)
                return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\" is neither leakage nor a finite number (allowed leakage or %s)",
                            full, value, rbs_vr_range_text(k, rng, sizeof rng));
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
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": 1 to 127 characters required%s", full, value, "");
        for (size_t j = 0; j < n; j++) {
            unsigned char c = (unsigned char)value[j];
            if (!(isalnum(c) || c == '-' || c == '_' || c == '.') || (j == 0 && c == '.'))
                return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": only letters, digits, '.', '_' and '-' allowed (not first '.')%s",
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
            return rbs_vr_fail(ps, RBS_EINVAL, "%s: %s characters (allowed 1 to %s)", full, nc, cc);
        }
        for (size_t j = 0; j < n; j++)
            if ((unsigned char)value[j] < 0x20 || value[j] == 0x7f) {
                char pc[32];
                snprintf(pc, sizeof pc, "%zu", j + 1);
                return rbs_vr_fail(ps, RBS_EINVAL, "%s: a control character at position %s (allowed: printable text)%s",
                            full, pc, "");
            }
        memcpy(base + k->off, value, n + 1);
        break;
    }
    case T_TEXT:
        if (strlen(value) >= sizeof ps->v->description) {
            char nc[32];
            snprintf(nc, sizeof nc, "%zu", strlen(value));
            return rbs_vr_fail(ps, RBS_EINVAL, "%s: %s characters (allowed at most 511)%s", full, nc, "");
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
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = %s (allowed %s rad/s)", full, said, rbs_vr_range_text(k, rng, sizeof rng));
        }
        const int r = speed_with_unit(value, &d, unit, sizeof unit);
        if (r == RBS_EINVAL)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": unknown unit \"%s\" (allowed units: rad/s, rpm; a bare number is rad/s)",
                        full, value, unit);
        if (r != RBS_OK)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\" is not a finite number with an optional unit rad/s or rpm (allowed %s rad/s)",
                        full, value, rbs_vr_range_text(k, rng, sizeof rng));
        if (!rbs_vr_in_range(k, d)) {
            char conv[160];
            snprintf(conv, sizeof conv, "%.60s (%.6g rad/s)", value, d);
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = %s out of range (allowed %s rad/s)", full, conv,
                        rbs_vr_range_text(k, rng, sizeof rng));
        }
        *(double *)(base + k->off) = d;
        break;
    }
    case T_ROTORMODEL: {
        const rbs_rotor_type *rt = rbs_rotor_type_find(value);
        if (!rt)
            return model_unknown(ps, full, value, rbs_rotor_type_count(), rotor_name_at);
        ps->v->model.rotor.type = rt;
        break;
    }
    case T_SEALMODEL: {
        const rbs_seal_type *st = rbs_seal_type_find(value);
        if (!st)
            return model_unknown(ps, full, value, rbs_seal_type_count(), seal_name_at);
        ps->v->model.seal.type = st;
        break;
    }
    case T_BEARINGMODEL: {
        const rbs_bearing_type *bt = rbs_bearing_type_find(value);
        if (!bt)
            return model_unknown(ps, full, value, rbs_bearing_type_count(), bearing_name_at);
        ps->v->model.bearing.type = bt;
        break;
    }
    case T_BCHOICE: {
        /* the choices of the key in the model that has it */
        const rbs_model_param *p = NULL;
        for (size_t m = 0; m < rbs_bearing_type_count() && !p; m++)
            p = rbs_vr_row_param(&ps->kt, i, rbs_bearing_type_at(m));
        char names[256] = "";
        for (size_t c = 0; p && p->choices[c]; c++) {
            if (!strcmp(p->choices[c], value)) {
                *(int *)(base + k->off) = (int)c;
                return 1;
            }
            const size_t u = strlen(names);
            snprintf(names + u, sizeof names - u, "%s%s", c ? ", " : "", p->choices[c]);
        }
        return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value, names);
    }
    case T_BTABLE:
        if (!*value || strlen(value) >= RBS_BEARING_TEXT_LEN / 2)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s: a file name is required (at most 511 characters)%s%s", full, "", "");
        snprintf(base + k->off, RBS_BEARING_TEXT_LEN, "%s", value);
        break;
    case T_REFERENCE:
        if (!strcmp(value, "none"))
            ps->v->reference[0] = '\0';
        else if (!strcmp(value, "paper-table-2"))
            snprintf(ps->v->reference, sizeof ps->v->reference, "%s", value);
        else
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed none, paper-table-2%s", full, value, "");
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
                return rbs_vr_fail(ps, RBS_EINVAL,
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
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed none, api610%s", full, value, "");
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
            (snprintf(num, sizeof num, "%.*s", (int)(pc - value), value), rbs_vr_parse_double(num, &d) != RBS_OK))
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed api684 or a percentage 0 %% <= x <= 100 %% such as \"15 %%\"%s",
                        full, value, "");
        if (!(d >= 0.0 && d <= 100.0))
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = %s out of range (allowed api684 or 0 %% <= x <= 100 %%)%s", full, value, "");
        ps->v->criteria.sm_mode = RBS_SM_FIXED;
        ps->v->criteria.sm_fixed = d / 100.0;
        break;
    }
    case T_PATH:
        if (!*value || strlen(value) >= RBS_PATH_LEN / 2)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s: a file name is required%s%s", full, "", "");
        snprintf(base + k->off, RBS_PATH_LEN, "%s", value);
        break;
    case T_TEMPLATE:
        if (strcmp(value, "design-review") && strcmp(value, "nightly") && strcmp(value, "paper"))
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed design-review, nightly, paper%s", full, value, "");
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
        if (kind < 0 || rbs_vr_parse_double(num, &d) != RBS_OK || !(d > 0.0 && d <= hi))
            return rbs_vr_fail(ps, RBS_EINVAL,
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
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed childs, paper%s", full, value, "");
        break;
    case T_KERNEL: {
        rbs_rbf_kernel kk = rbs_rbf_kernel_parse(value);
        if (!kk)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed linear, cubic, quintic, thin-plate%s", full, value, "");
        ps->v->model.kernel = kk;
        break;
    }
    case T_STABRULE: {
        const int m = rbs_criteria_stab_rule_parse(value);
        if (m < 0)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed range, mcs, trip%s", full, value, "");
        ps->v->criteria.stability_speeds = m;
        break;
    }
    case T_MODE: {
        int m = rbs_mode_parse(value);
        char allowed[64];
        if (m < 0)
            return rbs_vr_fail(ps, RBS_EINVAL, "%s = \"%.60s\": allowed %s", full, value,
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
                return rbs_vr_fail(ps, RBS_EINVAL, "%s: more than 32 speeds%s%s", full, "", "");
            while (isspace((unsigned char)*tok))
                tok++;
            const int r = speed_with_unit(tok, &d, unit, sizeof unit);
            if (r == RBS_EINVAL)
                return rbs_vr_fail(ps, RBS_EINVAL, "%s: \"%.40s\": unknown unit \"%s\" (allowed units: rad/s, rpm; a bare number is rad/s)",
                            full, tok, unit);
            if (r != RBS_OK || !rbs_vr_in_range(k, d))
                return rbs_vr_fail(ps, RBS_EINVAL, "%s: \"%.40s\" is not a speed (allowed %s rad/s; a unit rad/s or rpm may follow the number)", full, tok,
                            rbs_vr_range_text(k, rng, sizeof rng));
            ps->v->report_speeds[n++] = d;
        }
        ps->v->n_report_speeds = n;
        break;
    }
    }
    return 1;
}

long rbs_vr_key_line(const parse_state *ps, const char *section, const char *key)
{
    const keydef *const KEYS = ps->kt.k;
    const size_t NKEYS = ps->kt.n;
    for (size_t i = 0; i < NKEYS; i++)
        if (!strcmp(KEYS[i].section, section) && !strcmp(KEYS[i].key, key))
            return ps->key_line[i];
    return 0;
}
