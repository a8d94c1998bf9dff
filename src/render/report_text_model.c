/* report_text_model.c — the model and parameters section of the PDF report (rbs/report_text.h): the
 * rotor schematic, the parameter table with units, the design unbalance against the API level, the damped
 * modes at the maximum continuous speed; and the VP samples section (provenance, RBF fit quality, the
 * samples table).
 *
 * Method: the parameters as results.json records them, units printed with Unicode superscripts; the modes
 * as core's stability analysis stored them. References: doc/method.md §3.7 (unbalance), API 610 Annex I. */
#include "rbs/report_text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/fig_model.h"
#include "rbs/figkit.h"
#include "rbs/rotor_type.h"

#include "report_text_priv.h"

/* "2×10⁻⁵" with Unicode superscripts (DejaVu has them). */
static void sci_text(char *b, size_t n, double v)
{
    static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    int e = (int)floor(log10(fabs(v)));
    double m = v / pow(10.0, e);
    if (fabs(m) >= 9.99995) { /* rounding of the mantissa */
        m /= 10;
        e++;
    }
    char mm[32], t[64] = "";
    snprintf(mm, sizeof mm, "%.4g", fabs(m));
    if (v < 0)
        strncat(t, "−", sizeof t - strlen(t) - 1);
    if (strcmp(mm, "1"))
        snprintf(t + strlen(t), sizeof t - strlen(t), "%s×", mm);
    strncat(t, "10", sizeof t - strlen(t) - 1);
    if (e < 0)
        strncat(t, "⁻", sizeof t - strlen(t) - 1);
    char digits[16];
    snprintf(digits, sizeof digits, "%d", abs(e));
    for (const char *p = digits; *p; p++)
        strncat(t, SUP[*p - '0'], sizeof t - strlen(t) - 1);
    snprintf(b, n, "%s", t);
}

static void fmt_param(char *b, size_t n, double v)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else if (v != 0 && (fabs(v) < 1e-3 || fabs(v) >= 1e6))
        sci_text(b, n, v);
    else {
        char t[48];
        snprintf(t, sizeof t, "%.6g", v);
        if (t[0] == '-')
            snprintf(b, n, "−%s", t + 1);
        else
            snprintf(b, n, "%s", t);
    }
}

/* Units as printed: "m/s^2" -> "m/s²", "kg/m^3" -> "kg/m³", "-" -> "–" (dimensionless). */
static void fmt_unit(char *b, size_t n, const char *u)
{
    if (!strcmp(u, "-")) {
        snprintf(b, n, "–");
        return;
    }
    b[0] = '\0';
    for (const char *p = u; *p; p++) {
        const char *add = NULL;
        char one[2] = {*p, 0};
        if (p[0] == '^' && p[1] == '2') {
            add = "²";
            p++;
        } else if (p[0] == '^' && p[1] == '3') {
            add = "³";
            p++;
        } else
            add = one;
        strncat(b, add, n - strlen(b) - 1);
    }
}

/* The design unbalance in g mm and as a multiple of the API level (doc/method.md §3.7). */
static void unbalance_para(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    if (!isfinite(r->unbalance_gmm))
        return;
    char b[512], src[96];
    if (!strcmp(r->unbalance_rule, "api"))
        snprintf(src, sizeof src, "rotor.unbalance = %g api", r->unbalance_rule_value);
    else if (!strcmp(r->unbalance_rule, "iso"))
        snprintf(src, sizeof src, "rotor.unbalance = G%g (ISO 21940-11)", r->unbalance_rule_value);
    else
        snprintf(src, sizeof src, "given as rotor.e1");
    if (isfinite(r->unbalance_api_level) && r->unbalance_api_level > 0)
        snprintf(b, sizeof b,
                 "%.4g g mm at the disk (%s), %.3g × the API level 6350 W/N = %.4g g mm (W the rotor mass in kg, N "
                 "the maximum continuous speed in rpm; API 610 Annex I applies 4×).",
                 r->unbalance_gmm, src, r->unbalance_gmm / r->unbalance_api_level, r->unbalance_api_level);
    else
        snprintf(b, sizeof b, "%.4g g mm at the disk (%s); no operating range, so no API level.", r->unbalance_gmm,
                 src);
    rbs_pdfdoc_para_lead(&c->doc, "Unbalance:", b, 9.5, 0);
}

/* The damped modes at the maximum continuous speed (issue 23: the linear model a board expects): per method every
 * oscillatory mode of core's exact linear analysis at MCS (criteria.stability.modes_max_speed, sorted by frequency:
 * damped frequency, log decrement, whirl direction, the disk's and each journal's share of the mode's displacement),
 * the least-damped one marked. Results written before issue 23 have no such list: then the modes stored at the
 * swept speed nearest MCS (rbs_modes) with the one shape they keep (criteria.stability.mode_mcs, the least-damped
 * mode), the other shape cells saying so. Nothing without an operating range. */

/* the modes at MCS of one method: from the exact list (shapes of all) or the stored sweep (one shape) */
typedef struct mcs_modes {
    size_t n;
    double speed;          /* where the frequencies were computed [rad/s] */
    int exact;             /* 1: the exact list at MCS (every shape); 0: the nearest swept speed */
    double wd[RBS_CRITERIA_MAX_MODES], ld[RBS_CRITERIA_MAX_MODES];
    const rbs_mode_shape *shape[RBS_CRITERIA_MAX_MODES]; /* NULL: no shape stored */
    int least;             /* the least-damped row (-1: none) */
} mcs_modes;

static int mcs_modes_of(const rbs_report_ctx *c, int method, mcs_modes *o)
{
    memset(o, 0, sizeof *o);
    o->least = -1;
    const rbs_method_result *mr = rbs_rt_method(c, method);
    const rbs_criteria_result *x = rbs_rt_criteria(c, method);
    const rbs_stability_check *sc = x && x->evaluated[RBS_CRIT_STABILITY] ? &x->stability : NULL;
    if (sc && sc->n_modes_mcs > 0) {
        o->exact = 1;
        o->n = sc->n_modes_mcs < RBS_CRITERIA_MAX_MODES ? sc->n_modes_mcs : RBS_CRITERIA_MAX_MODES;
        o->speed = sc->modes_mcs[0].speed;
        double best = INFINITY;
        for (size_t k = 0; k < o->n; k++) {
            o->wd[k] = sc->modes_mcs[k].wd;
            o->ld[k] = sc->modes_mcs[k].logdec;
            o->shape[k] = &sc->modes_mcs[k];
            if (o->ld[k] < best) {
                best = o->ld[k];
                o->least = (int)k;
            }
        }
        return 1;
    }
    if (!mr || !mr->modes || !mr->n_speeds)
        return 0;
    const rbs_modes *md = &mr->modes[rbs_figkit_nearest_speed(mr, c->r->operating.max)];
    o->speed = md->speed;
    o->n = md->n < RBS_CRITERIA_MAX_MODES ? md->n : RBS_CRITERIA_MAX_MODES;
    for (size_t k = 0; k < o->n; k++) {
        o->wd[k] = md->wd[k];
        o->ld[k] = md->logdec[k];
    }
    /* the stored mode that is the least damped one whose shape core computed at MCS: the nearest eigenvalue
       −δωd/(2π) + iωd, as the tracker matches modes */
    const rbs_mode_shape *ms = sc ? &sc->mode_mcs : NULL;
    if (ms && ms->ok && isfinite(ms->wd) && isfinite(ms->logdec)) {
        double best = 0.25;
        for (size_t k = 0; k < o->n; k++) {
            const double re = -o->ld[k] * o->wd[k] / (2 * M_PI), tre = -ms->logdec * ms->wd / (2 * M_PI);
            const double d = hypot(re - tre, o->wd[k] - ms->wd) / fmax(hypot(tre, ms->wd), 1e-12);
            if (d < best) {
                best = d;
                o->least = (int)k;
            }
        }
        if (o->least >= 0)
            o->shape[o->least] = ms;
    }
    return o->n > 0;
}

/* a shape cell: whirl (and "least damped"), then the stations' shares in per cent (one_station: a topology of
 * the disk alone, whose share is all of it) */
static void shape_cell(char *sh, size_t n, const rbs_mode_shape *ms, int least, int one_station)
{
    if (!ms) {
        snprintf(sh, n, "not stored");
        return;
    }
    const char *wh = ms->whirl > 0 ? "forward" : ms->whirl < 0 ? "backward" : "—";
    if (one_station)
        snprintf(sh, n, "%s%s\ndisk %.0f %%", wh, least ? ", least damped" : "", 100.0 * ms->disk_share);
    else if (isfinite(ms->journal2_share) && isfinite(ms->journal3_share))
        snprintf(sh, n, "%s%s\ndisk %.0f, J2 %.0f, J3 %.0f %%", wh, least ? ", least damped" : "",
                 100.0 * ms->disk_share, 100.0 * ms->journal2_share, 100.0 * ms->journal3_share);
    else
        snprintf(sh, n, "%s%s\ndisk %.0f %%, journals %.0f %%", least ? "least damped, " : "", wh,
                 100.0 * ms->disk_share, 100.0 * (1.0 - ms->disk_share));
}

static void model_modes(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    if (!r->operating.given || !isfinite(r->operating.max))
        return;
    mcs_modes md[2];
    int have[2], exact = 1;
    size_t rows = 0;
    int pair[2]; /* the columns: the pair the report compares, its subject (VP) first */
    rbs_method_pair_ids(0, pair);
    for (int m = 0; m < 2; m++) {
        have[m] = mcs_modes_of(c, pair[m], &md[m]);
        if (have[m]) {
            rows = md[m].n > rows ? md[m].n : rows;
            exact &= md[m].exact;
        }
    }
    if (!rows)
        return;
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_table t = {.ncol = 7, .size = 8.5};
    char h1[48], h4[48];
    snprintf(h1, sizeof h1, "%s ωd [rad/s]", rbs_method_info_of(pair[0])->short_title);
    snprintf(h4, sizeof h4, "%s ωd [rad/s]", rbs_method_info_of(pair[1])->short_title);
    const char *const H[7] = {"mode", h1, "δ", "shape", h4, "δ", "shape"};
    static const double W[7] = {33, 71, 34, 116, 81, 34, 0}; /* the bold headers fit their columns */
    double used = 0;
    for (int k = 0; k < 7; k++) {
        t.head[k] = H[k];
        t.right[k] = k == 1 || k == 2 || k == 4 || k == 5;
        t.w[k] = W[k];
        used += W[k];
    }
    t.w[6] = RBS_REPORT_TEXT_W - used;
    char cap[700], sp[2][48];
    for (int m = 0; m < 2; m++) {
        if (have[m])
            snprintf(sp[m], sizeof sp[m], "%.0f rad/s", md[m].speed);
        else
            snprintf(sp[m], sizeof sp[m], "not run");
    }
    if (exact)
        snprintf(cap, sizeof cap,
                 "Damped modes of the linearised rotor at the maximum continuous speed %.0f rad/s (%.0f rpm), every "
                 "oscillatory mode of the linear analysis at that speed, sorted by frequency: damped natural "
                 "frequency ωd (and its ratio to the running speed), log decrement δ, and the shape: whirl direction "
                 "(forward: with the shaft's rotation) and the shares of the disk and of journals 2 and 3 (J2, J3) in "
                 "the mode's displacement Σ|x|² + |y|² (they add up to 100 %%).",
                 r->operating.max, r->operating.max * 30.0 / M_PI);
    else
        snprintf(cap, sizeof cap,
                 "Damped modes of the linearised rotor at the maximum continuous speed %.0f rad/s (%.0f rpm), from "
                 "the stability analysis at the nearest swept speed (%s %s, %s %s), sorted by frequency: "
                 "damped natural frequency ωd (and its ratio to the running speed), log decrement δ. Shape (whirl "
                 "direction, the disk's share of the mode's displacement, the two journals' the rest): of the "
                 "least-damped mode, computed at MCS itself; these results (written before the shapes of all modes "
                 "were stored) hold no shape of the other modes.",
                 r->operating.max, r->operating.max * 30.0 / M_PI, rbs_method_info_of(pair[0])->title, sp[0],
                 rbs_method_info_of(pair[1])->title, sp[1]);
    rbs_rt_table_begin(c, &t, cap);
    for (size_t k = 0; k < rows && !c->doc.st; k++) {
        char cell[7][96];
        snprintf(cell[0], sizeof cell[0], "%zu", k + 1);
        for (int m = 0; m < 2; m++) {
            char *f = cell[1 + 3 * m], *d = cell[2 + 3 * m], *sh = cell[3 + 3 * m];
            f[0] = d[0] = sh[0] = '\0';
            if (!have[m] || k >= md[m].n)
                continue;
            snprintf(f, 96, "%.1f (%.2f×)", md[m].wd[k], md[m].speed > 0 ? md[m].wd[k] / md[m].speed : NAN);
            rbs_rt_fnum(d, 96, md[m].ld[k], 3);
            shape_cell(sh, 96, md[m].shape[k], (int)k == md[m].least, rbs_fig_model_topology(r)->n_stations == 1);
        }
        const char *cells[7] = {cell[0], cell[1], cell[2], cell[3], cell[4], cell[5], cell[6]};
        rbs_rt_row_lines(c, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
}

/* A drawing of the model section (w x h pt) with its caption kept on one page: recorded, replayed at the
 * current position, then the caption; a failure is named `name` in the report's error, `check` names the
 * drawing for the text-box check. */
typedef int (*model_drawing)(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                             rbs_error *err);
static void place_drawing(rbs_report_ctx *c, double w, double h, const char *lead, const char *cap, model_drawing draw,
                          const char *name, const char *check)
{
    rbs_pdfdoc *d = &c->doc;
    const double cap_h = rbs_pdfdoc_para_height(d, w, lead, cap, 8.5);
    rbs_pdfdoc_gap(d, 4);
    rbs_pdfdoc_ensure(d, h + 5 + cap_h);
    rbs_canvas *cv = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    int st = rbs_canvas_new_record(w, h, &cv, &e);
    if (st == RBS_OK)
        st = draw(cv, 0, 0, w, h, c->r, &e);
    if (st == RBS_OK)
        st = rbs_canvas_status(cv, &e);
    if (st == RBS_OK)
        st = rbs_canvas_replay(cv, d->pdf, d->page, d->fonts, RBS_REPORT_MARGIN_L, d->page_h - d->y - h, &e);
    rbs_canvas_free(cv);
    if (st != RBS_OK) {
        d->st = rbs_error_set(d->err, st, "%s: %s", name, e.msg);
        return;
    }
    d->y += h + 5;
    rbs_pdfdoc_para_lead(d, lead, cap, 8.5, 0);
    rbs_pdfdoc_check(d, check);
}

/* The rotor schematic (rbs_fig_model_schematic; issue 23), across the text width with its caption, kept on one
 * page: drawn into a recording canvas and replayed at the cursor. */
static void model_schematic(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    if (d->st || rbs_fig_model_topology(c->r)->n_stations != 3) /* the schematic draws three stations */
        return;
    const double w = RBS_REPORT_TEXT_W, h = rbs_fig_model_height(w);
    const char *lead = "Rotor schematic.";
    const char *cap = "Journal 2 — shaft spring k1 — disk with the seal — shaft spring k2 — journal 3, as the sweeps "
                      "model it (doc/method.md §3): three lumped masses on a massless shaft, the journals in their "
                      "bearings, the seal acting on the disk, a viscous damper from each mass to ground, the "
                      "unbalance at the disk. Radii and axial lengths of seal and bearings to the scale of the bar; "
                      "the clearances are enlarged, and the spans between the stations are not to scale (the model "
                      "has no axial positions).";
    place_drawing(c, w, h, lead, cap, rbs_fig_model_schematic, "rotor schematic", "the rotor schematic");
}

/* The mode shapes at MCS (rbs_fig_model_shapes; issue 23) under the modes table, every mode of both methods (at
 * most 6 each, all the linear analysis finds: nothing is left out), kept on one page with its caption. Nothing
 * for results without the list (written before it). */
static void model_shapes(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    if (d->st || !c->r->operating.given)
        return;
    const double w = RBS_REPORT_TEXT_W, h = rbs_fig_model_shapes_height(c->r, w);
    if (!(h > 0))
        return;
    const char *lead = "Mode shapes at the maximum continuous speed.";
    const char *cap = "Every mode of the table above, per method: the bars are the size of each station's orbit in "
                      "the mode (√ of its share of the displacement), relative to the largest station; whirl "
                      "direction and log decrement δ beside them. The linear analysis gives magnitudes and the whirl "
                      "sense; the relative phase of the stations is not drawn.";
    place_drawing(c, w, h, lead, cap, rbs_fig_model_shapes, "mode shapes", "the mode shapes");
}

void rbs_rt_sec_model(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    /* a [bearing] model other than capone is named by its own paragraph below, not as the short-bearing film */
    const int own_bearing = r->bearing_description[0] != '\0';
    char b[512];
    const rbs_rotor_type *rt = rbs_fig_model_topology(r);
    if (rt->summary) /* another rotor topology than the default: its own sentence */
        snprintf(b, sizeof b, "%s", rt->summary);
    else
        snprintf(b, sizeof b, "Three concentrated masses (disk with the seal, two journals) on a massless shaft of stiffness k1, "
                 "k2, %s and the seal force of Childs' short-seal solution of Hirs' equations (doc/method.md §3). The "
                 "traditional method keeps v_z and z constant and τ = τ0 (1 − ε)^b; the VP method reads v_z, z and τ at "
                 "every step from RBF surfaces over (ε, ω).",
                 own_bearing ? "the bearings named below" : "plain short journal bearings (Capone's closed-form force)");
    rbs_pdfdoc_para(&c->doc, b, 9.5);
    snprintf(b, sizeof b, "E = (1 + z) / (2 (1 + z + %s)) — %s.", r->e_formula_paper ? "2σ" : "Bσ",
             r->e_formula_paper ? "as printed in the paper (seal.e_formula = paper)"
                                : "Childs' form (the paper prints 2σ; seal.e_formula = childs)");
    rbs_pdfdoc_para_lead(&c->doc, "Seal E factor:", b, 9.5, 0);
    if (r->bearing_description[0]) /* [bearing] model other than capone: it replaces the short-bearing film */
        rbs_pdfdoc_para_lead(&c->doc, "Bearings (instead of the short-bearing film):", r->bearing_description, 9.5, 0);
    rbs_pdfdoc_para_lead(&c->doc, "Engineering choices:",
              own_bearing ? "the paper publishes no rotor or bearing values; those below are engineering choices, "
                            "not data from the paper (doc/method.md §10)."
                          : "the paper publishes no rotor or bearing values; those below are engineering choices for a 37–39 kg "
                            "pump rotor on plain short journal bearings (doc/method.md §10), not data from the paper.",
              9.5, 0);
    unbalance_para(c);
    model_schematic(c);
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_table t = {.ncol = 4, .size = 8.5};
    static const char *const H[4] = {"section", "key", "value", "unit"};
    for (int k = 0; k < 4; k++) {
        t.head[k] = H[k];
        t.right[k] = k == 2;
    }
    t.w[0] = 110;
    t.w[1] = 150;
    t.w[2] = 130;
    t.w[3] = RBS_REPORT_TEXT_W - 390;
    rbs_rt_table_begin(c, &t, "Parameters of the variant as used by the sweeps (SI units).");
    for (size_t i = 0; i < r->n_params; i++) {
        char v[96];
        if (r->params[i].text[0])
            snprintf(v, sizeof v, "%s", r->params[i].text);
        else
            fmt_param(v, sizeof v, r->params[i].value);
        char u[48];
        fmt_unit(u, sizeof u, r->params[i].unit);
        /* a value wider than its column (a long file name) goes on in the rows below (issue 23: no text
           outside its box) */
        const char *p = v;
        int first = 1;
        do {
            char line[96];
            const char *next = p + strlen(p);
            size_t L = *p ? rbs_pdfdoc_table_wrap(&c->doc, &t, p, t.w[2] - 6, &next) : 0;
            if (L >= sizeof line)
                L = sizeof line - 1;
            memcpy(line, p, L);
            line[L] = '\0';
            const char *cells[4] = {first ? r->params[i].section : "", first ? r->params[i].key : "", line,
                                    first ? u : ""};
            rbs_pdfdoc_table_row(&c->doc, &t, cells);
            p = next;
            first = 0;
        } while (*p && !c->doc.st);
    }
    if (r->n_params == 0) {
        const char *cells[4] = {"(none recorded)", "", "", ""};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    model_modes(c);
    model_shapes(c);
}

void rbs_rt_sec_samples(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[1024];
    if (r->samples_stand_in) {
        snprintf(b, sizeof b, "these samples are a STAND-IN, NOT CFD. %s",
                 rbs_rt_note_tail(r)[0] ? rbs_rt_note_tail(r) : "(no provenance note)");
        rbs_pdfdoc_para_lead(&c->doc, "Notice:", b, 9.5, 0);
    } else if (r->samples_note[0])
        rbs_pdfdoc_para_lead(&c->doc, "Provenance:", r->samples_note, 9.5, 0);
    snprintf(b, sizeof b,
             "%zu samples from %s, interpolated with a %s radial-basis-function kernel and a polynomial tail over "
             "(ε, ω = Ω/Ω_ref). Leave-one-out cross-validation (each sample predicted by the fit without it): "
             "v_z rms %.3g, max %.3g m/s; z rms %.3g, max %.3g; τ rms %.3g, max %.3g. Outside the sampled box the "
             "inputs are clamped (see Warnings).",
             r->n_samples, r->samples_path, r->kernel, r->loo_rms[0], r->loo_max[0], r->loo_rms[1], r->loo_max[1],
             r->loo_rms[2], r->loo_max[2]);
    rbs_pdfdoc_para(&c->doc, b, 9.5);
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_table t = {.ncol = 5, .size = 8.5};
    static const char *const H[5] = {"ε [−]", "speed [rpm]", "v_z [m/s]", "z [−]", "τ [−]"};
    for (int k = 0; k < 5; k++) {
        t.head[k] = H[k];
        t.right[k] = 1;
        t.w[k] = RBS_REPORT_TEXT_W / 5;
    }
    rbs_rt_table_begin(c, &t, r->samples_stand_in ? "VP samples (stand-in, not CFD)." : "VP samples.");
    for (size_t i = 0; i < r->n_samples; i++) {
        char v[5][32];
        const double *s = r->samples + i * 5;
        rbs_rt_fnum(v[0], sizeof v[0], s[0], 2);
        rbs_rt_fnum(v[1], sizeof v[1], s[1], 0);
        rbs_rt_fnum(v[2], sizeof v[2], s[2], 4);
        rbs_rt_fnum(v[3], sizeof v[3], s[3], 4);
        rbs_rt_fnum(v[4], sizeof v[4], s[4], 4);
        const char *cells[5] = {v[0], v[1], v[2], v[3], v[4]};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
}
