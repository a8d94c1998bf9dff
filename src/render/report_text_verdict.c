/* report_text_verdict.c — the design-review verdict page of the PDF report (rbs/report_text.h): the
 * administration fields, the plain-language summary of the two verdicts, the headline and the criterion
 * table (separation margin, stability, nonlinear margins, amplitudes, orbit decrement, final verdict), and
 * the tightest criterion of a method for the batch index (rbs_report_text_tightest).
 *
 * Method: core decides (rbs/criteria.h: the checks, rbs_criteria_headroom, rbs_criteria_tightest); this
 * file words and tabulates it. References: doc/method.md §5.2 (the design-review criteria, their formulas
 * and sources: API 610, API 684). */
#include "rbs/report_text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "rbs/analysis.h"
#include "rbs/report_cases.h"
#include "rbs/stability.h"

#include "report_text_priv.h"

/* ---- the design-review verdict page ---- */

#define RPM_PER_RADS (30.0 / M_PI)

/* "328.2 rad/s (3134 rpm)" on one line, or with sep = "\n" on two; "—" when not finite. */
static void fspeed2(char *b, size_t n, const char *prefix, double v, const char *sep)
{
    if (!isfinite(v)) {
        snprintf(b, n, "—");
        return;
    }
    char a[32];
    rbs_rt_fnum(a, sizeof a, v, 1);
    snprintf(b, n, "%s%s rad/s%s(%.0f rpm)", prefix ? prefix : "", a, sep, v * RPM_PER_RADS);
}

/* A fraction as a percentage: "43.6 %", "−2.1 %" (signed: "+43.6 %"). */
static void fpct(char *b, size_t n, double f, int sign)
{
    char t[32];
    if (sign)
        rbs_rt_fsigned(t, sizeof t, 100.0 * f, 1);
    else
        rbs_rt_fnum(t, sizeof t, 100.0 * f, 1);
    if (!isfinite(f))
        snprintf(b, n, "—");
    else
        snprintf(b, n, "%s %%", t);
}

/* 1 when word occurs in s, ignoring case (ASCII). */
static int has_word(const char *s, const char *word)
{
    const size_t n = strlen(word);
    for (; *s; s++)
        if (!strncasecmp(s, word, n))
            return 1;
    return 0;
}

static const char *pass_word(int pass)
{
    return pass ? "PASS" : "FAIL";
}

/* The tightest item of one criterion of one method: the headroom core decided (rbs_criteria_headroom: relative
 * to the requirement, NAN when the criterion has no data) and a phrase with the numbers. */
typedef struct crit_item {
    double head;
    double val;        /* the value in the criterion's own terms (SM or margin [%], δ, ratio) */
    int dec;           /* decimals of val */
    const char *unit;  /* " %" or "" */
    char text[320];
    char brief[96];    /* short form for the batch index */
} crit_item;

static void crit_tightest(const rbs_results *r, const rbs_criteria_result *cr, int crit, crit_item *out)
{
    const rbs_criteria_settings *s = &r->criteria;
    char a[64], b[64], d[64];
    out->head = out->val = NAN;
    out->dec = 1;
    out->unit = " %";
    snprintf(out->text, sizeof out->text, "no data");
    snprintf(out->brief, sizeof out->brief, "%s: no data", rbs_criteria_name(crit));
    size_t which = 0;
    const double head = rbs_criteria_headroom(s, cr, crit, &which);
    switch (crit) {
    case RBS_CRIT_SEPARATION:
        if (which < cr->n_criticals) { /* the tightest critical, core's */
            const size_t i = which;
            const rbs_margin *mg = &cr->margins[i];
            out->head = head;
            out->val = 100 * mg->actual;
            fspeed2(a, sizeof a, NULL, cr->criticals[i].speed, " ");
            fpct(b, sizeof b, mg->actual, 0);
            fpct(d, sizeof d, mg->required, 0);
            snprintf(out->text, sizeof out->text, "separation margin %s, required ≥ %s, of the %s critical speed %s",
                     b, d, cr->source[i] == RBS_SOURCE_LINEAR ? "linearised" : "nonlinear-sweep", a);
            snprintf(out->brief, sizeof out->brief, "SM %s (≥ %s)", b, d);
        }
        if (!cr->n_criticals) {
            out->head = INFINITY;
            snprintf(out->text, sizeof out->text, "no critical speed below 1.25 × trip speed");
            snprintf(out->brief, sizeof out->brief, "no critical");
        }
        break;
    case RBS_CRIT_STABILITY: {
        double dl = cr->stability.min_log_decrement, rq = s->min_log_decrement;
        if (!cr->evaluated[crit] || !isfinite(dl))
            break;
        out->head = head;
        out->val = dl;
        out->dec = 3;
        out->unit = "";
        rbs_rt_fnum(a, sizeof a, dl, 3);
        rbs_rt_fnum(b, sizeof b, rq, 3);
        fspeed2(d, sizeof d, NULL, cr->stability.at_speed, " ");
        snprintf(out->text, sizeof out->text, "smallest log decrement %s, required ≥ %s, at %s", a, b, d);
        snprintf(out->brief, sizeof out->brief, "log dec. %s (≥ %s)", a, b);
        break;
    }
    case RBS_CRIT_NONLINEAR: {
        const rbs_nonlinear_check *nl = &cr->nonlinear;
        if (!cr->evaluated[crit])
            break;
        const int whirl = which == 1; /* core's: the oil-whirl onset binds */
        double mg = whirl ? nl->oil_whirl_margin : nl->bifurcation_margin;
        int bound = whirl ? nl->oil_whirl_bound : nl->bifurcation_bound;
        out->head = head;
        out->val = 100 * mg;
        fpct(a, sizeof a, mg, 0);
        fpct(b, sizeof b, nl->required, 0);
        snprintf(out->text, sizeof out->text, "%s %s%s above trip speed, required ≥ %s",
                 whirl ? "oil-whirl onset" : "located loss of synchronous stability", bound ? "≥ " : "", a, b);
        snprintf(out->brief, sizeof out->brief, "%s %s%s over trip", whirl ? "oil whirl" : "bifurcation",
                 bound ? "≥ " : "", a);
        break;
    }
    case RBS_CRIT_SEAL_AMPLITUDE:
    case RBS_CRIT_BEARING_AMPLITUDE: {
        int seal = crit == RBS_CRIT_SEAL_AMPLITUDE;
        double q = seal ? cr->amplitude.seal_ratio : cr->amplitude.bearing_ratio;
        if (!cr->evaluated[crit] || !isfinite(q))
            break;
        out->head = head;
        out->val = q;
        out->dec = 3;
        out->unit = "";
        rbs_rt_fnum(a, sizeof a, q, 3);
        rbs_rt_fnum(b, sizeof b, s->max_amplitude_ratio, 2);
        snprintf(out->text, sizeof out->text, "%s peak-to-peak amplitude %s of the diametral clearance, limit ≤ %s",
                 seal ? "seal" : "bearing", a, b);
        snprintf(out->brief, sizeof out->brief, "%s p-p/2C %s (≤ %s)", seal ? "seal" : "bearing", a, b);
        break;
    }
    case RBS_CRIT_ORBIT: { /* issue 22: the synchronous orbit's own margin */
        const rbs_orbit_check *ob = &cr->orbit;
        const double rq = s->min_orbit_decrement;
        if (!cr->evaluated[crit] || !isfinite(ob->min_decrement))
            break;
        out->head = head;
        out->val = ob->min_decrement;
        out->dec = 3;
        out->unit = "";
        rbs_rt_fnum(a, sizeof a, ob->min_decrement, 3);
        rbs_rt_fnum(b, sizeof b, rq, 3);
        fspeed2(d, sizeof d, NULL, ob->at_speed, " ");
        snprintf(out->text, sizeof out->text, "smallest decrement per whirl cycle of the synchronous orbit's Floquet "
                 "multipliers %s, required ≥ %s, at %s (|μ| = %.4f, arg μ / 2π = %.3f%s)",
                 a, b, d, ob->mu_abs, ob->ratio,
                 ob->resonance == RBS_RES_1_2 ? ": near 1:2, period doubling" : ob->resonance == RBS_RES_1_1 ? ": near 1:1" : "");
        snprintf(out->brief, sizeof out->brief, "orbit dec. %s (≥ %s)", a, b);
        break;
    }
    default: break;
    }
}

static const char *const CRIT_TITLE[RBS_NCRIT] = {"separation margin", "stability criterion", "nonlinear margin",
                                                  "seal amplitude", "bearing amplitude", "orbit decrement"};

/* "stability, seal amplitude" (failed criteria of a verdict) */
static void failed_list(const rbs_criteria_result *cr, char *b, size_t n)
{
    b[0] = '\0';
    for (int k = 0; k < RBS_NCRIT; k++)
        if (cr->failed[k])
            snprintf(b + strlen(b), n - strlen(b), "%s%s%s", b[0] ? ", " : "", CRIT_TITLE[k],
                     cr->evaluated[k] ? "" : " (no data)");
}

/* The tightest criterion of a method (core's rbs_criteria_tightest: smallest relative headroom) and each
 * criterion's item; -1 when none has data. */
static int tightest(const rbs_results *r, const rbs_criteria_result *cr, crit_item *it)
{
    for (int k = 0; k < RBS_NCRIT; k++)
        crit_tightest(r, cr, k, &it[k]);
    return rbs_criteria_tightest(&r->criteria, cr, NULL);
}

int rbs_report_text_tightest(const rbs_results *r, int method, double *head, char *brief, size_t n)
{
    *head = NAN;
    if (n)
        brief[0] = '\0';
    const rbs_method_result *mr = rbs_results_method(r, method);
    if (!mr || !mr->criteria.given)
        return -1;
    crit_item it[RBS_NCRIT];
    int k = tightest(r, &mr->criteria, it);
    if (k >= 0) {
        *head = it[k].head;
        snprintf(brief, n, "%s", it[k].brief);
    }
    return k;
}

/* The plain-language executive summary (three to six sentences) from the two verdicts. */
static void verdict_summary(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    int pair[2]; /* the pair the report compares: v its subject (VP), t its reference (traditional) */
    rbs_method_pair_ids(0, pair);
    const rbs_criteria_result *v = rbs_rt_criteria(c, pair[0]), *t = rbs_rt_criteria(c, pair[1]);
    char b[4096] = "", rng[96], fv[256] = "", ft[256] = "";
    if (r->operating.trip - r->operating.min < 1e-9 * r->operating.trip)
        snprintf(rng, sizeof rng, "at the fixed speed of %.0f rpm", r->operating.trip * RPM_PER_RADS);
    else
        snprintf(rng, sizeof rng, "from minimum continuous to trip speed, %.0f–%.0f rpm",
                 r->operating.min * RPM_PER_RADS, r->operating.trip * RPM_PER_RADS);
    crit_item iv[RBS_NCRIT], it[RBS_NCRIT];
    int kv = v ? tightest(r, v, iv) : -1, kt = t ? tightest(r, t, it) : -1;
    if (v)
        failed_list(v, fv, sizeof fv);
    if (t)
        failed_list(t, ft, sizeof ft);
#define ADD(...) snprintf(b + strlen(b), sizeof b - strlen(b), __VA_ARGS__)
    if (v && t) {
        /* 1. is the design acceptable */
        if (v->pass && t->pass)
            ADD("The design is acceptable: it meets every criterion %s with both seal models. ", rng);
        else if (!v->pass && !t->pass)
            ADD("The design is not acceptable: %s it fails with both seal models (VP: %s; traditional: %s). ", rng,
                fv, ft);
        else
            ADD("The verdict depends on the seal model: %s the design passes with the %s model and fails with the "
                "%s model (%s). ",
                rng, v->pass ? "VP" : "traditional", v->pass ? "traditional" : "VP", v->pass ? ft : fv);
        /* 2. the tightest criterion */
        if (kv >= 0 && kv == kt)
            ADD("The tightest criterion for both models is the %s. ", CRIT_TITLE[kv]);
        else {
            if (kv >= 0)
                ADD("The tightest criterion with the VP model is the %s (%s)", CRIT_TITLE[kv], iv[kv].text);
            if (kt >= 0)
                ADD("%s the %s (%s)", kv >= 0 ? "; with the traditional model it is" :
                                                "The tightest criterion with the traditional model is",
                    CRIT_TITLE[kt], it[kt].text);
            if (kv >= 0 || kt >= 0)
                ADD(". ");
        }
        /* 3. does the seal model change the decision, and by how much */
        int diff = rbs_criteria_compare(v, t);
        int key = -1; /* the criterion that decides (failed by one only), else the VP model's tightest */
        for (int k = 0; k < RBS_NCRIT && key < 0; k++)
            if (v->failed[k] != t->failed[k])
                key = k;
        if (key < 0)
            key = kv >= 0 ? kv : kt;
        /* (the headline above states whether the seal model changes the decision: not said again here) */
        if (diff == 1)
            ADD("What decides: ");
        else if (diff == 2)
            ADD("Both reject, for different reasons: ");
        else
            ADD("How close the models are: ");
        if (key >= 0 && isfinite(iv[key].val) && isfinite(it[key].val)) {
            char dd[32], a1[32], a2[32];
            /* the difference of the printed (rounded) values, so the sentence adds up */
            double q = pow(10.0, iv[key].dec);
            rbs_rt_fsigned(dd, sizeof dd, (round(iv[key].val * q) - round(it[key].val * q)) / q, iv[key].dec);
            rbs_rt_fnum(a1, sizeof a1, iv[key].val, iv[key].dec);
            rbs_rt_fnum(a2, sizeof a2, it[key].val, it[key].dec);
            ADD("on the %s the value is %s%s with VP and %s%s with traditional, a difference of %s%s. ",
                CRIT_TITLE[key], a1, iv[key].unit, a2, it[key].unit, dd,
                iv[key].unit[0] ? " percentage points" : "");
        } else if (key >= 0)
            ADD("the %s could not be compared (no data for one model). ", CRIT_TITLE[key]);
        else
            ADD("no criterion has data for both models. ");
        if (r->samples_stand_in) {
            /* issue 23: say whether the decision rests on a table that is not CFD (a stand-in, a bulk-flow
               estimate: rbs_samples' "STAND-IN" / "NOT CFD" note) */
            const char *what = has_word(r->samples_note, "stand-in") ? "a stand-in, not CFD"
                               : has_word(r->samples_note, "bulk-flow") ? "a bulk-flow estimate, not CFD"
                                                                        : "not CFD";
            if (diff == 1)
                ADD("The decision rests on the VP samples table, and that table is %s: the VP verdict, and with it "
                    "the decision, is provisional until CFD samples replace it.", what);
            else
                ADD("The VP samples table is %s; the decision does not rest on it (both models reach it), but the "
                    "VP margins do, and are provisional until CFD samples replace it.", what);
        } else if (diff == 1 || (!v->pass && !t->pass))
            ADD("%s", "The VP verdict rests on the CFD-based seal samples and is the one to sign off.");
    } else {
        const rbs_criteria_result *o = v ? v : t;
        int k = v ? kv : kt;
        ADD("Only the %s model was run; %s the design %s", v ? "VP" : "traditional", rng,
            o->pass ? "passes every criterion" : "fails: ");
        if (!o->pass)
            ADD("%s", v ? fv : ft);
        ADD(". ");
        if (k >= 0)
            ADD("The tightest criterion is the %s (%s). ", CRIT_TITLE[k], (v ? iv : it)[k].text);
        ADD("Whether the seal model changes the decision is not known without the other model.");
    }
#undef ADD
    rbs_pdfdoc_para(&c->doc, b, 10);
}

/* The requirement column of the separation-margin rows. */
static void sm_requirement(const rbs_report_ctx *c, char *b, size_t n)
{
    const rbs_criteria_settings *s = &c->r->criteria;
    char af[32];
    rbs_rt_fnum(af, sizeof af, s->af_critically_damped, 2);
    if (s->sm_mode == RBS_SM_FIXED) {
        char p[32];
        fpct(p, sizeof p, s->sm_fixed, 0);
        snprintf(b, n, "SM ≥ %s\n(none if AF < %s)", p, af);
    } else
        snprintf(b, n, "SM ≥ SM_req(AF)\n(API 684; none\nif AF < %s)", af);
}

/* Value and margin cells of one critical. */
static void critical_cells(const rbs_criteria_result *cr, size_t i, char *val, size_t nv, char *mar, size_t nm,
                           const char **res)
{
    const rbs_critical *k = &cr->criticals[i];
    const rbs_margin *g = &cr->margins[i];
    char sp[64], af[48], a[32], q[32];
    /* an edge peak: the critical lies at or beyond the end of the curve */
    fspeed2(sp, sizeof sp, k->edge < 0 ? "≤ " : k->edge > 0 ? "≥ " : NULL, k->speed, "\n");
    rbs_rt_fnum(a, sizeof a, k->af, 2);
    if (!isfinite(k->af))
        snprintf(af, sizeof af, "AF unknown");
    else
        snprintf(af, sizeof af, "AF %s%s", k->af_bound ? "≤ " : "", a);
    snprintf(val, nv, "%s\n%s, %s", sp, af,
             g->position == RBS_POS_BELOW ? "below" : g->position == RBS_POS_ABOVE ? "above" : "inside");
    fpct(a, sizeof a, g->actual, 0);
    fpct(q, sizeof q, g->required, 0);
    if (g->critically_damped)
        snprintf(mar, nm, "SM %s\ncrit. damped", a);
    else
        snprintf(mar, nm, "SM %s\nneeds ≥ %s", a, q);
    *res = pass_word(g->pass);
}

/* A method's cells of one criterion row start empty; without the method they stay so, without the
 * criterion's data (have = 0) they read "no data" and FAIL. Returns 1 when the caller fills them. */
static int crit_cells_begin(const rbs_criteria_result *x, int have, char *val, size_t nv, char *mar, const char **res)
{
    val[0] = mar[0] = '\0';
    if (!x)
        return 0;
    if (!have) {
        snprintf(val, nv, "no data");
        *res = "FAIL";
        return 0;
    }
    return 1;
}

/* No criteria for either method: why, and what the variant needs for a verdict. */
static void verdict_none(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    rbs_pdfdoc_text(&c->doc, c->doc.bold, 12, RBS_REPORT_MARGIN_L, c->doc.y, "No verdict can be given.");
    c->doc.y += 20;
    snprintf(b, sizeof b,
             "%s. The design-review criteria (critical-speed separation margins, log decrement, nonlinear margins "
             "above trip speed, amplitude against clearance) are judged against the machine's operating range; "
             "add an [operating] section (rated_speed, min_speed, max_speed, trip_speed, e.g. 5800 rpm) to the "
             "variant and sweep over it to get a verdict. The rest of this report (events, figures) does not depend "
             "on it.",
             r->verdict_reason[0] ? r->verdict_reason : "no verdict was computed for these results");
    rbs_pdfdoc_para_lead(&c->doc, "Why:", b, 9.5, 0);
}

/* The headline (each method's verdict and whether the seal model changes it), the summary and the
 * operating range. */
static void verdict_headline(rbs_report_ctx *c, const rbs_criteria_result *cv, const rbs_criteria_result *ct)
{
    const rbs_results *r = c->r;
    char b[2048];
    /* headline */
    if (cv && ct)
        snprintf(b, sizeof b, "VP: %s   ·   traditional: %s   —   the seal model %s the decision",
                 pass_word(cv->pass), pass_word(ct->pass),
                 cv->pass != ct->pass ? "changes" : "does not change");
    else
        snprintf(b, sizeof b, "%s: %s (one method only)", cv ? "VP" : "traditional", pass_word((cv ? cv : ct)->pass));
    {   /* 12 pt, or smaller when it would pass the right margin (issue 23: no text outside its box) */
        const double bw = rbs_pdfdoc_text_width(c->doc.bold, 12, b, strlen(b));
        const double size = bw > RBS_REPORT_TEXT_W ? 12 * RBS_REPORT_TEXT_W / bw * 0.999 : 12;
        rbs_pdfdoc_text(&c->doc, c->doc.bold, size, RBS_REPORT_MARGIN_L, c->doc.y + 0.8 * (12 - size), b);
    }
    c->doc.y += 20;
    verdict_summary(c);
    rbs_pdfdoc_gap(&c->doc, 4);
    {
        const rbs_operating_range *op = &r->operating;
        char a1[64], a2[64], a3[64], a4[64];
        fspeed2(a1, sizeof a1, NULL, op->min, " ");
        fspeed2(a2, sizeof a2, NULL, op->rated, " ");
        fspeed2(a3, sizeof a3, NULL, op->max, " ");
        fspeed2(a4, sizeof a4, NULL, op->trip, " ");
        snprintf(b, sizeof b, "minimum to maximum continuous %s to %s; rated %s; trip %s. Criteria are judged "
                              "from minimum continuous to trip speed; critical speeds count up to 1.25 × trip speed.",
                 a1, a3, a2, a4);
        rbs_pdfdoc_para_lead(&c->doc, "Operating range:", b, 9, 0);
    }
}

/* The verdict table's columns and caption (the bound legend only when a value is a bound), begun. */
static void verdict_table_begin(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *cv,
                                const rbs_criteria_result *ct)
{
    *t = (rbs_pdfdoc_table){.ncol = 8, .size = 7.0};
    /* issue 23, no text outside its box: the cells wrap to these widths; the margin columns are named by the
       value column before them */
    static const char *const H[8] = {"criterion", "requirement", "VP value", "margin", "VP",
                                     "trad. value", "margin", "trad."};
    static const double W[8] = {88, 82, 84, 44, 26, 84, 44, 29.89};
    for (int k = 0; k < 8; k++) {
        t->head[k] = H[k];
        t->w[k] = W[k];
        t->right[k] = 0;
    }
    /* the bound legend only when a value is a bound */
    int bounded = 0;
    for (int m = 0; m < 2; m++) {
        const rbs_criteria_result *x = m ? ct : cv;
        for (size_t i = 0; x && i < x->n_criticals; i++)
            bounded |= x->criticals[i].edge != 0 || x->criticals[i].af_bound;
        bounded |= x && (x->nonlinear.oil_whirl_bound || x->nonlinear.bifurcation_bound);
    }
    char vcap[512];
    snprintf(vcap, sizeof vcap,
             "Design-review verdict, a row per criterion. Speeds in rad/s (rpm). Margin: the separation margin SM "
             "with what it needs, the log decrement above its requirement, the margin above trip speed, or the "
             "amplitude ratio's distance below its limit; a negative margin fails.%s",
             bounded ? " ≤ / ≥ before a value: a bound (the event or half-power point lies outside the sweep)." : "");
    rbs_rt_table_begin(c, t, vcap);
}

/* separation margins: criticals paired by source and order */
static void verdict_rows_separation(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *const cr2[2])
{
    const rbs_criteria_result *cv = cr2[0], *ct = cr2[1];
    char req[128];
    sm_requirement(c, req, sizeof req);
    for (int src = RBS_SOURCE_LINEAR; src <= RBS_SOURCE_NONLINEAR; src++) {
        size_t idx[2][2 * RBS_CRITERIA_MAX_PEAKS], cnt[2] = {0, 0};
        for (int m = 0; m < 2; m++)
            for (size_t i = 0; cr2[m] && i < cr2[m]->n_criticals; i++)
                if (cr2[m]->source[i] == src)
                    idx[m][cnt[m]++] = i;
        size_t nrow = cnt[0] > cnt[1] ? cnt[0] : cnt[1];
        for (size_t k = 0; k < nrow; k++) {
            char name[128], val[2][160], mar[2][96];
            const char *res[2] = {"", ""};
            snprintf(name, sizeof name, "Separation margin,\ncritical %zu\n(%s)", k + 1,
                     src == RBS_SOURCE_LINEAR ? "linearised" : "nonlinear sweep");
            for (int m = 0; m < 2; m++) {
                val[m][0] = mar[m][0] = '\0';
                if (k < cnt[m])
                    critical_cells(cr2[m], idx[m][k], val[m], sizeof val[m], mar[m], sizeof mar[m], &res[m]);
                else if (cr2[m])
                    snprintf(val[m], sizeof val[m], "(none)");
            }
            const char *cells[8] = {name, k == 0 ? req : "", val[0], mar[0], res[0], val[1], mar[1], res[1]};
            rbs_rt_row_lines(c, t, cells);
        }
        if (nrow == 0) {
            char name[128];
            snprintf(name, sizeof name, "Separation margin,\ncritical (%s)",
                     src == RBS_SOURCE_LINEAR ? "linearised" : "nonlinear sweep");
            const char *cells[8] = {name, req, cv ? "none below\n1.25 × trip" : "", "", cv ? "PASS" : "",
                                    ct ? "none below\n1.25 × trip" : "", "", ct ? "PASS" : ""};
            rbs_rt_row_lines(c, t, cells);
        }
    }
}

/* stability: the smallest log decrement (issue 22: by the rule of [criteria] stability_speeds, with the values at
 * the maximum continuous and trip speeds and the least-damped mode), then Q0 and the orbit decrement */
static void mode_words(const rbs_mode_shape *ms, char *b, size_t n)
{
    if (!ms->ok) {
        snprintf(b, n, "mode n/a");
        return;
    }
    snprintf(b, n, "%.0f rad/s %s,\ndisk %.0f %%", ms->wd, ms->whirl > 0 ? "fwd" : "bwd", 100.0 * ms->disk_share);
}

static void verdict_row_stability(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *const cr2[2])
{
    const rbs_results *r = c->r;
    char rq[64], val[2][320], mar[2][64];
    const char *res[2] = {"", ""};
    rbs_rt_fnum(rq, sizeof rq, r->criteria.min_log_decrement, 3);
    char rqs[96];
    const int rule = r->criteria.stability_speeds;
    snprintf(rqs, sizeof rqs, "δ ≥ %s\n%s", rq,
             rule == RBS_STAB_MCS ? "at max. continuous" : rule == RBS_STAB_TRIP ? "at trip" : "over min–trip\n(stricter than at MCS)");
    for (int m = 0; m < 2; m++) {
        const rbs_criteria_result *x = cr2[m];
        if (!crit_cells_begin(x, x && x->evaluated[RBS_CRIT_STABILITY], val[m], sizeof val[m], mar[m], &res[m]))
            continue;
        const rbs_stability_check *sc = &x->stability;
        char d[32], sp[64], d1[32], d2[32], mw[96];
        rbs_rt_fnum(d, sizeof d, sc->min_log_decrement, 3);
        fspeed2(sp, sizeof sp, NULL, sc->at_speed, "\n");
        rbs_rt_fnum(d1, sizeof d1, sc->ld_mcs, 3);
        rbs_rt_fnum(d2, sizeof d2, sc->ld_trip, 3);
        mode_words(&sc->mode_min, mw, sizeof mw);
        snprintf(val[m], sizeof val[m], "δ = %s at\n%s\nMCS %s, trip %s\n%s", d, sp, d1, d2, mw);
        if (isfinite(sc->criterion_speed))
            snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "\n< %s from %.0f", rq, sc->criterion_speed);
        const double judged = rule == RBS_STAB_MCS ? sc->ld_mcs : rule == RBS_STAB_TRIP ? sc->ld_trip : sc->min_log_decrement;
        rbs_rt_fsigned(mar[m], sizeof mar[m], judged - r->criteria.min_log_decrement, 3);
        res[m] = pass_word(!x->failed[RBS_CRIT_STABILITY]);
    }
    const char *cells[8] = {"Stability: smallest log\ndecrement (linearised\nmodel)", rqs, val[0],
                            mar[0], res[0], val[1], mar[1], res[1]};
    rbs_rt_row_lines(c, t, cells);
    /* Q0: information, no requirement */
    char qv[2][160];
    for (int m = 0; m < 2; m++) {
        qv[m][0] = '\0';
        const rbs_criteria_result *x = cr2[m];
        if (x && x->evaluated[RBS_CRIT_STABILITY] && isfinite(x->stability.q0))
            snprintf(qv[m], sizeof qv[m], "Q0 = %.3g N/m\n(mode %.0f rad/s)", x->stability.q0, x->stability.q0_wd);
        else if (x)
            snprintf(qv[m], sizeof qv[m], "not computed");
    }
    const char *qc[8] = {"Level I style margin:\ncross-coupling at the\ndisk for δ = 0 at MCS", "(information)",
                         qv[0], "", "", qv[1], "", ""};
    rbs_rt_row_lines(c, t, qc);
}

/* issue 22: the synchronous orbit's own margin (Floquet multipliers), near-resonances named */
static void verdict_row_orbit(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *const cr2[2])
{
    const rbs_results *r = c->r;
    char rqs[96], val[2][320], mar[2][64];
    const char *res[2] = {"", ""};
    int any = 0;
    for (int m = 0; m < 2; m++)
        any |= cr2[m] && cr2[m]->evaluated[RBS_CRIT_ORBIT];
    if (!any)
        return;
    snprintf(rqs, sizeof rqs, "−ln|μ| / (arg μ / 2π)\n≥ %g over min–trip\n(beyond API)", r->criteria.min_orbit_decrement);
    for (int m = 0; m < 2; m++) {
        const rbs_criteria_result *x = cr2[m];
        val[m][0] = mar[m][0] = '\0';
        if (!x)
            continue;
        if (!x->evaluated[RBS_CRIT_ORBIT]) {
            snprintf(val[m], sizeof val[m], "no Floquet data");
            continue;
        }
        const rbs_orbit_check *ob = &x->orbit;
        char d[32], sp[64];
        rbs_rt_fnum(d, sizeof d, ob->min_decrement, 3);
        fspeed2(sp, sizeof sp, NULL, ob->at_speed, "\n");
        snprintf(val[m], sizeof val[m], "%s at\n%s\n|μ| = %.3f%s", d, sp, ob->mu_abs,
                 ob->resonance == RBS_RES_1_2 ? "\nnear 1:2 (period\ndoubling)" : ob->resonance == RBS_RES_1_1 ? "\nnear 1:1" : "");
        if (ob->resonance && ob->mode)
            snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), ",\nmode %d (%.0f rad/s)", ob->mode,
                     ob->mode_wd);
        if (ob->n_missing)
            snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "\n%zu speeds without\nan orbit", ob->n_missing);
        rbs_rt_fsigned(mar[m], sizeof mar[m], ob->min_decrement - r->criteria.min_orbit_decrement, 3);
        res[m] = pass_word(!x->failed[RBS_CRIT_ORBIT]);
    }
    const char *cells[8] = {"Synchronous orbit:\nsmallest decrement\nper whirl cycle (Floquet)", rqs, val[0],
                            mar[0], res[0], val[1], mar[1], res[1]};
    rbs_rt_row_lines(c, t, cells);
}

/* nonlinear margins: loss of synchronous stability, oil whirl */
static void verdict_rows_nonlinear(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *const cr2[2])
{
    const rbs_results *r = c->r;
    for (int w = 0; w < 2; w++) {
        char rq[128], val[2][256], mar[2][64];
        const char *res[2] = {"", ""};
        char sp[64];
        fspeed2(sp, sizeof sp, "≥ ", r->operating.trip * (1 + r->criteria.nonlinear_margin), "\n");
        snprintf(rq, sizeof rq, "%s\n(trip × (1 + %g))", sp, r->criteria.nonlinear_margin);
        for (int m = 0; m < 2; m++) {
            const rbs_criteria_result *x = cr2[m];
            if (!crit_cells_begin(x, x && x->evaluated[RBS_CRIT_NONLINEAR], val[m], sizeof val[m], mar[m], &res[m]))
                continue;
            double mg = w ? x->nonlinear.oil_whirl_margin : x->nonlinear.bifurcation_margin;
            int bound = w ? x->nonlinear.oil_whirl_bound : x->nonlinear.bifurcation_bound;
            double n = r->operating.trip * (1 + mg);
            char s[64], p[32];
            fspeed2(s, sizeof s, bound ? "≥ " : NULL, n, "\n");
            snprintf(val[m], sizeof val[m], "%s%s", s, bound ? "\n(none in sweep)" : "");
            /* issue 22: what the oil-whirl event found, named by its frequency */
            int pair[2]; /* the columns: pair 0, VP then traditional */
            rbs_method_pair_ids(0, pair);
            const rbs_method_result *mr = rbs_rt_method(c, pair[m]);
            if (w && !bound && mr && isfinite(mr->whirl_line_order)) {
                const double o = mr->whirl_line_order;
                snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "\n%.2f×: %s", o,
                         o >= RBS_WHIRL_BAND_LO && o <= RBS_WHIRL_BAND_HI ? "half-frequency\noil whirl"
                                                                          : "large sub-sync.\nwhirl, not ½×");
            }
            /* issue 22: the journal modes' own linear δ = 0 crossings (core's mode tracker), as such */
            if (w && mr) {
                const rbs_stability_check *sc = &mr->criteria.stability;
                const size_t nx = sc->n_crossings < RBS_CRITERIA_MAX_CROSSINGS ? sc->n_crossings
                                                                                : RBS_CRITERIA_MAX_CROSSINGS;
                int nj = 0;
                for (size_t k = 0; k < nx && nj < 3; k++) {
                    const rbs_crossing *zx = &sc->crossings[k];
                    if (zx->direction <= 0 || rbs_stability_journal_mode(zx) != 1)
                        continue;
                    snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "%s%.0f", nj ? ", " : "\njournal δ = 0: ",
                             zx->speed);
                    nj++;
                }
            }
            /* beside it: the first speed where the amplitude limit is exceeded (disk or journal) */
            for (size_t i = 0; w && mr && i < mr->n_speeds; i++) {
                const rbs_speed_result *sp2 = &mr->speeds[i];
                const double q = fmax(fmax(sp2->amplitude[0], sp2->amplitude[1]), fmax(sp2->amplitude[2], sp2->amplitude[3]));
                if (sp2->outcome == RBS_OUTCOME_OK && q > r->criteria.max_amplitude_ratio) {
                    snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "\np-p/2C > %g\nfrom %g rad/s",
                             r->criteria.max_amplitude_ratio, sp2->speed);
                    break;
                }
            }
            fpct(p, sizeof p, mg, 1);
            snprintf(mar[m], sizeof mar[m], "%s%s\nabove trip", bound ? "≥ " : "", p);
            res[m] = pass_word(mg >= x->nonlinear.required);
        }
        const char *cells[8] = {w ? "Oil-whirl onset\n(nonlinear sweep)" : "Loss of synchronous\nstability (bifurcation,\nnonlinear sweep)",
                                rq, val[0], mar[0], res[0], val[1], mar[1], res[1]};
        rbs_rt_row_lines(c, t, cells);
    }
}

/* amplitudes: seal and bearing against the clearance */
static void verdict_rows_amplitude(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *const cr2[2])
{
    const rbs_results *r = c->r;
    for (int a = 0; a < 2; a++) {
        int crit = a ? RBS_CRIT_BEARING_AMPLITUDE : RBS_CRIT_SEAL_AMPLITUDE;
        char rq[64], lim[32], val[2][160], mar[2][64];
        const char *res[2] = {"", ""};
        rbs_rt_fnum(lim, sizeof lim, r->criteria.max_amplitude_ratio, 2);
        snprintf(rq, sizeof rq, "p-p / 2C ≤ %s\n(API 610)", lim);
        for (int m = 0; m < 2; m++) {
            const rbs_criteria_result *x = cr2[m];
            const double q = !x ? NAN : a ? x->amplitude.bearing_ratio : x->amplitude.seal_ratio;
            if (!crit_cells_begin(x, x && x->evaluated[crit] && isfinite(q), val[m], sizeof val[m], mar[m], &res[m]))
                continue;
            double um = a ? x->amplitude.bearing_um : x->amplitude.seal_um;
            double at = a ? x->amplitude.bearing_at : x->amplitude.seal_at;
            char qs[32], sp[64];
            rbs_rt_fnum(qs, sizeof qs, q, 3);
            fspeed2(sp, sizeof sp, NULL, at, "\n");
            snprintf(val[m], sizeof val[m], "%s (%.0f µm)\nat %s", qs, um, sp);
            rbs_rt_fsigned(mar[m], sizeof mar[m], r->criteria.max_amplitude_ratio - q, 3);
            if (x->amplitude.n_missing)
                snprintf(mar[m] + strlen(mar[m]), sizeof mar[m] - strlen(mar[m]), "\n%zu speeds\nmissing",
                         x->amplitude.n_missing);
            res[m] = pass_word(!x->failed[crit]);
        }
        const char *cells[8] = {a ? "Bearing amplitude\n(journal, p-p over\ndiametral clearance)"
                                  : "Seal amplitude (disk,\np-p over diametral\nclearance)",
                                rq, val[0], mar[0], res[0], val[1], mar[1], res[1]};
        rbs_rt_row_lines(c, t, cells);
    }
}

/* The closing verdict row (what failed) and the table ended. */
static void verdict_row_final(rbs_report_ctx *c, rbs_pdfdoc_table *t, const rbs_criteria_result *cv,
                              const rbs_criteria_result *ct)
{
    char sv[300] = "", st2[300] = "";
    const rbs_criteria_result *x2[2] = {cv, ct};
    char *out2[2] = {sv, st2};
    for (int m = 0; m < 2; m++) {
        if (!x2[m])
            continue;
        if (x2[m]->pass) {
            snprintf(out2[m], 300, "all met");
            continue;
        }
        snprintf(out2[m], 300, "failed:");
        for (int k = 0; k < RBS_NCRIT; k++)
            if (x2[m]->failed[k])
                snprintf(out2[m] + strlen(out2[m]), 300 - strlen(out2[m]), "\n%s", CRIT_TITLE[k]);
    }
    const char *cells[8] = {"Verdict", "every criterion", sv, "", cv ? pass_word(cv->pass) : "", st2, "",
                            ct ? pass_word(ct->pass) : ""};
    rbs_pdfdoc_hline(&c->doc, RBS_REPORT_MARGIN_L, RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W, c->doc.y, 0.4);
    c->doc.y += 2;
    rbs_rt_row_lines(c, t, cells);
    rbs_pdfdoc_table_end(&c->doc);
    /* (the failed criteria are the verdict row's and the headline paragraph's: not listed a third time) */
}

void rbs_rt_sec_verdict(rbs_report_ctx *c)
{
    { /* the administration fields right of the heading (no extra line: the verdict table keeps its page),
       * on a line of their own when they do not fit there */
        const rbs_results *r = c->r;
        char b[640];
        snprintf(b, sizeof b, "Revision %s · prepared by %s · checked by %s", r->revision[0] ? r->revision : "—",
                 r->prepared[0] ? r->prepared : "—", r->checked[0] ? r->checked : "—");
        const double hw = rbs_pdfdoc_text_width(c->doc.bold, 14, "Design-review verdict", strlen("Design-review verdict")),
                     aw = rbs_pdfdoc_text_width(c->doc.font, 8, b, strlen(b)), room = RBS_REPORT_TEXT_W - hw - 16,
                     xr = RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W;
        char l1[400], l2[200];
        snprintf(l1, sizeof l1, "Revision %s · prepared by %s", r->revision[0] ? r->revision : "—",
                 r->prepared[0] ? r->prepared : "—");
        snprintf(l2, sizeof l2, "checked by %s", r->checked[0] ? r->checked : "—");
        if (aw <= room)
            rbs_pdfdoc_text_right(&c->doc, c->doc.font, 8, xr, c->doc.y - 15, b);
        else if (rbs_pdfdoc_text_width(c->doc.font, 8, l1, strlen(l1)) <= room &&
                 rbs_pdfdoc_text_width(c->doc.font, 8, l2, strlen(l2)) <= room) { /* two lines beside the heading */
            rbs_pdfdoc_text_right(&c->doc, c->doc.font, 8, xr, c->doc.y - 21, l1);
            rbs_pdfdoc_text_right(&c->doc, c->doc.font, 8, xr, c->doc.y - 11, l2);
        } else {
            rbs_rt_admin_line(r, b, sizeof b);
            rbs_pdfdoc_para_lead(&c->doc, "Report:", b, 9, 0);
            rbs_pdfdoc_gap(&c->doc, 2);
        }
    }
    rbs_report_cases_matrix(c); /* the review cases and the wear margin lead (only a variant with cases) */
    rbs_report_text_verdict_body(c);
    rbs_report_cases_tables(c); /* then each case's own criterion table */
}

void rbs_report_text_verdict_body(rbs_report_ctx *c)
{
    int pair[2]; /* the two columns: the pair the report compares, its subject (VP) first */
    rbs_method_pair_ids(0, pair);
    const rbs_criteria_result *cv = rbs_rt_criteria(c, pair[0]), *ct = rbs_rt_criteria(c, pair[1]);
    if (!cv && !ct) {
        verdict_none(c);
        return;
    }
    verdict_headline(c, cv, ct);
    rbs_pdfdoc_gap(&c->doc, 2);
    rbs_pdfdoc_table t;
    verdict_table_begin(c, &t, cv, ct);
    const rbs_criteria_result *const cr2[2] = {cv, ct};
    verdict_rows_separation(c, &t, cr2);
    verdict_row_stability(c, &t, cr2);
    verdict_rows_nonlinear(c, &t, cr2);
    verdict_rows_amplitude(c, &t, cr2);
    verdict_row_orbit(c, &t, cr2);
    verdict_row_final(c, &t, cv, ct);
    rbs_pdfdoc_para(&c->doc,
                    "The log decrement comes from the model linearised at the static equilibrium at each speed (an "
                    "estimate); the nonlinear margins from the time-domain sweep: above the loss of synchronous "
                    "stability the unbalance-forced rotor no longer runs on its synchronous orbit.",
                    8.5);
}
