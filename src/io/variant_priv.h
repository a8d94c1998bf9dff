/* variant_priv.h — private to src/io/variant*.c: what the pieces of the variant INI reader share (the key
 * types and the key table, the parse state, the rbs_vr_* helpers). Not installed; see rbs/variant.h for the
 * interface. */
#ifndef RBS_VARIANT_PRIV_H
#define RBS_VARIANT_PRIV_H

#include <stddef.h>

#include "rbs/bearing_model.h"
#include "rbs/variant.h"

enum { T_DOUBLE, T_UINT, T_NAME, T_TEXT, T_PATH, T_EFORM, T_KERNEL, T_MODE, T_SPEEDS, T_TEMPLATE, T_SPEED, T_SEPMARGIN, T_UNBALANCE, T_CASES, T_SEALMODEL, T_SENS, T_REFERENCE, T_ADMIN };
/* bulk-flow keys (doc/method.md §3.6): recorded in the results only when the file gives them, so variants
 * without them keep their results byte for byte */
enum { T_SEALFORM = 100, T_VZ = 101 };
enum { T_STABRULE = 102 }; /* [criteria] stability_speeds */
/* [bearing] model, the place of the bearing models' keys in the table (expanded from their parameter tables
 * by rbs_vr_keys_build), a model's choice and table-file keys */
enum { T_BEARINGMODEL = 103, T_MODELKEYS = 104, T_BCHOICE = 105, T_BTABLE = 106 };
/* the place of the seal models' keys (rbs/seal_model.h, expanded from their parameter tables by rbs_vr_keys_build) */
enum { T_SEALKEYS = 107 };
/* [rotor] model (the rotor topologies of src/include/rbs/rotor_type.h) and the place of their own keys (those
 * the [rotor] rows above do not have, expanded from their parameter tables by rbs_vr_keys_build) */
enum { T_ROTORMODEL = 108, T_ROTORKEYS = 109 };

typedef struct keydef {
    const char *section, *key;
    int type;
    size_t off;
    double min, max;
    int min_open, max_open; /* 1: bound excluded */
    const char *unit, *def, *help;
} keydef;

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
    size_t rotor_lo, rotor_hi;     /* rows of the rotor topologies' own keys (numbers) */
    char rotor_model_help[512];
} keytab;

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
    long stash_line;                      /* line whose value inih did not get (too long): see rbs_vr_reader */
    char stash[RBS_VARIANT_MAX_LINE + 1];
    char scratch[RBS_VARIANT_MAX_LINE + 1];
    const char *want_case;                /* the case to apply (NULL: none) */
} parse_state;

/* variant_keys.c */
/* the key table: BASE_KEYS with the models' rows expanded */
void rbs_vr_keys_build(keytab *t);
/* 1 when v is inside the range of key k */
int rbs_vr_in_range(const keydef *k, double v);
/* "0 < x <= 1e12": the range of key k in buf (n bytes); returns buf */
const char *rbs_vr_range_text(const keydef *k, char *buf, size_t n);
/* the model parameter of key row i (a row in [model_lo, model_hi)) in model bt, or NULL when bt has none */
const rbs_model_param *rbs_vr_row_param(const keytab *t, size_t i, const rbs_bearing_type *bt);

/* variant_ini.c */
/* the error of the current line (the first error wins); returns inih's 0 (stop), not a status */
int rbs_vr_fail(parse_state *ps, int status, const char *fmt, const char *a, const char *b, const char *c);
/* inih's key handler (user: the parse_state) and its line reader (stream: the parse_state) */
int rbs_vr_handler(void *user, const char *section, const char *name, const char *value);
/* the line of [section] key in the file (or the applied case), 0 when not given */
long rbs_vr_key_line(const parse_state *ps, const char *section, const char *key);
/* inih's white space rules: t without leading (lskip) or trailing (rstrip, in place) white space */
char *rbs_vr_lskip(char *t);
/* the number rule of every input file (rbs/number.h): RBS_OK, RBS_EINVAL when not a number */
int rbs_vr_parse_double(const char *s, double *out);
char *rbs_vr_reader(char *str, int num, void *stream);
char *rbs_vr_rstrip(char *t);
/* store value as key ps->kt.k[i] after checking it: inih's 1 (go on) or 0 (stop, the error in ps) */
int rbs_vr_set_value(parse_state *ps, size_t i, const char *value);

/* variant_cases.c */
/* the overrides of case c applied over the variant, each checked like the key itself: RBS_OK or the status
 * (the error in ps); the same for the checks and cases below */
int rbs_vr_apply_case(parse_state *ps, const rbs_variant_case *c);
/* the clearance and viscosity bands of [bearing] */
int rbs_vr_check_bands(const parse_state *ps, const rbs_variant *v);
/* a key line of a [case NAME] section (inih's 1 or 0) */
int rbs_vr_case_line(parse_state *ps, const char *section, const char *name, const char *value);
/* the case name of a section "case NAME", or NULL */
const char *rbs_vr_case_of_section(const char *section);
/* the index of case name[0 .. len) in v, -1 when none */
int rbs_vr_find_case(const rbs_variant *v, const char *name, size_t len);
/* every [case NAME] header of the text registered with its line */
int rbs_vr_scan_cases(parse_state *ps);
/* the cases of [report] sensitivity, and the standard review matrix of [report] cases = api610 */
int rbs_vr_sensitivity_cases(parse_state *ps);
int rbs_vr_standard_cases(parse_state *ps);

#endif
