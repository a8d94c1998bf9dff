/* variant_describe.c — a variant described in its results (rbs_variant_describe, rbs/variant.h): the tool
 * version, names and paths, the SHA-256 of the INI file, the samples and the bearing table, the model
 * parameters with their units (one per row of the key table of variant_keys.c, those of the chosen bearing
 * model; [operating] and [criteria] go with the verdict), the design unbalance against the API level, the
 * seal-to-shaft stiffness ratio (core's, rbs/model.h), and the seal notes (a clearance other than the
 * paper's with a constant v_z, a transitional Reynolds number, L/D beyond the short-seal solution).
 *
 * Method: the seal notes from the bulk-flow model (rbs/bulkflow.h). References: doc/method.md §3.1, §3.6,
 * §3.7. */
#include "rbs/variant.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/bearing_model.h"
#include "rbs/bearing_table.h"
#include "rbs/rotor_type.h"
#include "rbs/bulkflow.h"
#include "rbs/hash.h"
#include "rbs/seal_model.h"
#include "rbs/unbalance.h"
#include "rbs/version.h"

#include "variant_priv.h"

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
    rbs_vr_keys_build(kt);
    const rbs_bearing_type *bt = rbs_bearing_params_type(&v->model.bearing);
    const rbs_rotor_type *rt = rbs_rotor_params_type(&v->model.rotor);
    for (size_t i = 0; i < kt->n && r->n_params < sizeof r->params / sizeof r->params[0]; i++) {
        const keydef *k = &kt->k[i];
        if (k->type == T_BEARINGMODEL && bt == rbs_bearing_type_at(0))
            continue; /* the default model: recorded only when another is chosen */
        if (i >= kt->model_lo && i < kt->model_hi && !rbs_vr_row_param(kt, i, bt))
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
        if (k->type == T_ROTORMODEL && rt == rbs_rotor_type_at(0))
            continue; /* the default topology: recorded only when another is chosen */
        if (i >= kt->rotor_lo && i < kt->rotor_hi && !rbs_rotor_type_param(rt, k->key))
            continue; /* a key of another rotor topology */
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
        case T_ROTORMODEL: snprintf(p->text, sizeof p->text, "%s", rt->name); break;
        case T_BEARINGMODEL: snprintf(p->text, sizeof p->text, "%s", bt->name); break;
        case T_BCHOICE: {
            const rbs_model_param *mp = rbs_vr_row_param(kt, i, bt);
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
