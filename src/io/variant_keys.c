/* variant_keys.c — the key table of the variant INI file (rbs/variant.h): one row per key (section, name,
 * type, unit, default, allowed range and meaning) that drives parsing, validation and the key reference in
 * the README (`rbsreport --help-format`); the rows of the bearing and seal models' and the rotor topologies'
 * keys expanded from their parameter tables (rbs/bearing_model.h, rbs/seal_model.h, rbs/rotor_type.h).
 *
 * Method: BASE_KEYS with its T_MODELKEYS, T_SEALKEYS and T_ROTORKEYS rows replaced by each registered
 * model's keys, each key once (a key two models share names both), by one expansion over a family record
 * (the registry's count and its models' names, titles and parameter tables). References: doc/method.md §8,
 * §3.8, §3.9, §3.11. */
#include "rbs/variant.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/bearing_model.h"
#include "rbs/rotor_type.h"
#include "rbs/seal_model.h"

#include "variant_priv.h"

#define V(f) offsetof(rbs_variant, f)
static const keydef BASE_KEYS[] = {
    {"variant", "name", T_NAME, V(name), 0, 0, 0, 0, "", "file name", "variant name: letters, digits, . _ - (output folder out/<name>/)"},
    {"variant", "description", T_TEXT, V(description), 0, 0, 0, 0, "", "\"\"", "one-line description for the report"},
    {"rotor", "model", T_ROTORMODEL, V(model.rotor.type), 0, 0, 0, 0, "", "threemass", "rotor topology"},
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
    {"rotor", "", T_ROTORKEYS, V(model.rotor), 0, 0, 0, 0, "", "", ""}, /* the topologies' own keys (rbs_vr_keys_build) */
    {"bearing", "model", T_BEARINGMODEL, V(model.bearing.type), 0, 0, 0, 0, "", "capone", "bearing model"},
    {"bearing", "", T_MODELKEYS, V(model.bearing), 0, 0, 0, 0, "", "", ""}, /* each model's keys (rbs_vr_keys_build) */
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
    {"seal", "", T_SEALKEYS, V(model.seal), 0, 0, 0, 0, "", "", ""}, /* each seal model's keys (rbs_vr_keys_build) */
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

/* One registry of models (bearing, seal, rotor topology) as the key table sees it: model m's name, title and
 * parameter table. */
typedef struct fam_view {
    const char *name, *title;
    const rbs_model_param *params;
    size_t n_params;
} fam_view;

static fam_view bearing_view(size_t m)
{
    const rbs_bearing_type *b = rbs_bearing_type_at(m);
    return (fam_view){b->name, b->title, b->params, b->n_params};
}
static fam_view seal_view(size_t m)
{
    const rbs_seal_type *b = rbs_seal_type_at(m);
    return (fam_view){b->name, b->title, b->params, b->n_params};
}
static fam_view rotor_view(size_t m)
{
    const rbs_rotor_type *b = rbs_rotor_type_at(m);
    return (fam_view){b->name, b->title, b->params, b->n_params};
}

typedef struct family {
    const char *section, *lead; /* its INI section; the first words of its model row's help */
    size_t (*count)(void);
    fam_view (*at)(size_t);
    int numbers_only;  /* only RBS_PARAM_NUMBER rows (seal, rotor) */
    int whole_section; /* a key any row of the section has is not added again (rotor: m1, k1, ... are base
                        * rows), else only the family's own rows count */
} family;

static const family BEARINGS = {"bearing", "bearing model:", rbs_bearing_type_count, bearing_view, 0, 0};
static const family SEALS = {"seal", "seal model:", rbs_seal_type_count, seal_view, 1, 0};
static const family ROTORS = {"rotor", "rotor topology:", rbs_rotor_type_count, rotor_view, 1, 1};

/* The model row's help, in h[0..n): the lead and every model with its title. */
static const char *family_help(const family *f, char *h, size_t n)
{
    snprintf(h, n, "%s", f->lead);
    for (size_t m = 0; m < f->count(); m++) {
        const fam_view v = f->at(m);
        const size_t u = strlen(h);
        snprintf(h + u, n - u, "%s %s (%s)", m ? "," : "", v.name, v.title);
    }
    return h;
}

/* The rows of a family's keys at offset off (rows [*lo, *hi)): each key once, its help naming the models
 * that have it; *nh counts t->help's rows used. */
static void family_keys(keytab *t, const family *f, size_t off, size_t *nh, size_t *lo, size_t *hi)
{
    *lo = t->n;
    for (size_t m = 0; m < f->count(); m++) {
        const fam_view v = f->at(m);
        for (size_t j = 0; j < v.n_params && t->n < MAX_KEYS && *nh < MAX_MODEL_KEYS; j++) {
            const rbs_model_param *p = &v.params[j];
            int seen = 0;
            for (size_t q = f->whole_section ? 0 : *lo; q < t->n; q++)
                seen |= !strcmp(t->k[q].section, f->section) && !strcmp(t->k[q].key, p->key);
            if (seen || (f->numbers_only && p->kind != RBS_PARAM_NUMBER))
                continue;
            char *h = t->help[(*nh)++], names[160] = "";
            int nm = 0;
            for (size_t o = 0; o < f->count(); o++) {
                const fam_view w = f->at(o);
                for (size_t q = 0; q < w.n_params; q++)
                    if (!strcmp(w.params[q].key, p->key)) {
                        const size_t u = strlen(names);
                        snprintf(names + u, sizeof names - u, "%s%s", nm++ ? ", " : "", w.name);
                        break;
                    }
            }
            snprintf(h, sizeof t->help[0], "%s (model%s %s)", p->help, nm > 1 ? "s" : "", names);
            t->k[t->n++] = (keydef){f->section, p->key, p->kind == RBS_PARAM_NUMBER ? T_DOUBLE
                                                        : p->kind == RBS_PARAM_CHOICE ? T_BCHOICE : T_BTABLE,
                                    off + p->off, p->min, p->max, p->min_open, p->max_open, p->unit, p->def, h};
        }
    }
    *hi = t->n;
}

void rbs_vr_keys_build(keytab *t)
{
    t->n = t->model_lo = t->model_hi = t->seal_lo = t->seal_hi = t->rotor_lo = t->rotor_hi = 0;
    size_t nh = 0;
    for (size_t i = 0; i < NBASE && t->n < MAX_KEYS; i++) {
        const keydef *row = &BASE_KEYS[i];
        switch (row->type) {
        case T_ROTORMODEL:
            t->k[t->n] = *row;
            t->k[t->n++].help = family_help(&ROTORS, t->rotor_model_help, sizeof t->rotor_model_help);
            break;
        case T_SEALMODEL:
            t->k[t->n] = *row;
            t->k[t->n++].help = family_help(&SEALS, t->seal_model_help, sizeof t->seal_model_help);
            break;
        case T_BEARINGMODEL:
            t->k[t->n] = *row;
            t->k[t->n++].help = family_help(&BEARINGS, t->model_help, sizeof t->model_help);
            break;
        case T_ROTORKEYS:
            family_keys(t, &ROTORS, row->off, &nh, &t->rotor_lo, &t->rotor_hi);
            break;
        case T_SEALKEYS:
            family_keys(t, &SEALS, row->off, &nh, &t->seal_lo, &t->seal_hi);
            break;
        case T_MODELKEYS:
            family_keys(t, &BEARINGS, row->off, &nh, &t->model_lo, &t->model_hi);
            break;
        default:
            t->k[t->n++] = *row;
        }
    }
}

/* The model parameter of key row k (a row in [model_lo, model_hi)) in model bt, or NULL when bt has none. */
const rbs_model_param *rbs_vr_row_param(const keytab *t, size_t i, const rbs_bearing_type *bt)
{
    return i >= t->model_lo && i < t->model_hi ? rbs_bearing_type_param(bt, t->k[i].key) : NULL;
}

const char *rbs_vr_range_text(const keydef *k, char *buf, size_t n)
{
    char lo[32], hi[32];
    snprintf(lo, sizeof lo, "%g", k->min);
    snprintf(hi, sizeof hi, "%g", k->max);
    snprintf(buf, n, "%s %s x %s %s", lo, k->min_open ? "<" : "<=", k->max_open ? "<" : "<=", hi);
    return buf;
}

int rbs_vr_in_range(const keydef *k, double v)
{
    if (k->min_open ? !(v > k->min) : !(v >= k->min))
        return 0;
    if (k->max_open ? !(v < k->max) : !(v <= k->max))
        return 0;
    return 1;
}

size_t rbs_variant_key_reference(char *buf, size_t len)
{
    size_t used = 0;
    char rng[128];
    used += (size_t)snprintf(buf, len, "| section | key | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n");
    keytab *kt = malloc(sizeof *kt);
    if (!kt)
        return 0;
    rbs_vr_keys_build(kt);
    for (size_t i = 0; i < kt->n; i++) {
        const keydef *k = &kt->k[i];
        const char *r = (k->type == T_DOUBLE || k->type == T_UINT || k->type == T_SPEEDS || k->type == T_SPEED ||
                         k->type == T_VZ)
                            ? rbs_vr_range_text(k, rng, sizeof rng) : "see meaning";
        int n = snprintf(used < len ? buf + used : NULL, used < len ? len - used : 0, "| [%s] | %s | %s | %s | %s | %s |\n",
                         k->section, k->key, k->unit, k->def, r, k->help);
        used += (size_t)n;
    }
    free(kt);
    return used;
}
