/* report_text.c — the sections of the PDF report (rbs/report_text.h): title page, summary with the
 * generated "what moved / why it matters" text, events with their rules and evidence, regressions
 * against a baseline, model and parameter tables, samples and RBF quality, methods, warnings.
 *
 * Method: each section writes at the cursor of the shared document layer (rbs/pdfdoc.h); numbers are
 * printed with a real minus sign, "—" for absent values and Unicode superscripts for powers of ten.
 * The warnings are core's (rbs/warnings.h). References: the paper (Machines 2022, 10, 1238) Table 2;
 * rbs/analysis.h for the event rules printed. */
#include "rbs/report_text.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "rbs/analysis.h"
#include "rbs/bulkflow.h"
#include "rbs/report_cases.h"
#include "rbs/fig_events.h"
#include "rbs/fig_model.h"
#include "rbs/figkit.h"
#include "rbs/model.h"
#include "rbs/periodic.h"
#include "rbs/sim.h"
#include "rbs/stability.h"
#include "rbs/version.h"
#include "rbs/warnings.h"

void rbs_report_text_outline(rbs_report_ctx *c, HPDF_Outline parent, const char *title, int level, HPDF_Outline *made)
{
    if (c->doc.st)
        return;
    HPDF_Outline o = rbs_pdfdoc_outline(&c->doc, parent, title);
    if (made)
        *made = o;
    if (c->doc.st)
        return;
    if (c->info && c->info->n_outline < RBS_REPORT_MAX_OUTLINE) {
        size_t k = c->info->n_outline++;
        snprintf(c->info->outline[k].title, sizeof c->info->outline[k].title, "%s", title);
        c->info->outline[k].page = c->doc.npages;
        c->info->outline[k].level = level;
    }
}

int rbs_report_text_figure_outline(rbs_report_ctx *c, const char *title)
{
    c->fig_no++;
    if (!c->fig_parent) {
        rbs_report_text_outline(c, NULL, "Figures", 0, &c->fig_parent);
        if (c->doc.st)
            return c->doc.st;
        if (c->fig_parent)
            HPDF_Outline_SetOpened(c->fig_parent, HPDF_FALSE);
    }
    char ot[260];
    snprintf(ot, sizeof ot, "Figure %d: %s", c->fig_no, title);
    rbs_report_text_outline(c, c->fig_parent, ot, 1, NULL);
    return 0;
}

static void heading(rbs_report_ctx *c, const char *title, int outline)
{
    rbs_pdfdoc_ensure(&c->doc, 70);
    if (c->doc.y > RBS_REPORT_MARGIN_T + 1)
        rbs_pdfdoc_gap(&c->doc, 10);
    if (outline)
        rbs_report_text_outline(c, NULL, title, 0, NULL);
    rbs_pdfdoc_text(&c->doc, c->doc.bold, 14, RBS_REPORT_MARGIN_L, c->doc.y, title);
    c->doc.y += 20;
}

static void subheading(rbs_report_ctx *c, const char *title)
{
    rbs_pdfdoc_ensure(&c->doc, 50);
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_text(&c->doc, c->doc.bold, 10.5, RBS_REPORT_MARGIN_L, c->doc.y, title);
    c->doc.y += 15;
}

/* A numbered table ("Table n." before its caption). */
static void table_begin(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *caption)
{
    char lead[32] = "";
    if (caption)
        snprintf(lead, sizeof lead, "Table %d.", ++c->tab_no);
    rbs_pdfdoc_table_begin(&c->doc, t, lead, caption);
}

static void fnum(char *b, size_t n, double v, int dec)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else {
        snprintf(b, n, "%.*f", dec, v);
        if (!strncmp(b, "-", 1)) {
            char t[64];
            snprintf(t, sizeof t, "−%s", b + 1);
            snprintf(b, n, "%s", t);
        }
    }
}

static void fsigned(char *b, size_t n, double v, int dec)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else if (v > 0) {
        char t[64];
        snprintf(t, sizeof t, "%.*f", dec, v);
        snprintf(b, n, "+%s", t);
    } else
        fnum(b, n, v, dec);
}

static const rbs_method_result *M(const rbs_report_ctx *c, int method)
{
    return c->r->methods[method].present ? &c->r->methods[method] : NULL;
}

/* 1 when both methods have a verdict and pass/fail differs. */
static int verdicts_differ(const rbs_report_ctx *c)
{
    const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
    return v && t && v->criteria.given && t->criteria.given && v->criteria.pass != t->criteria.pass;
}

static double ev(const rbs_report_ctx *c, int method, int e)
{
    const rbs_method_result *m = M(c, method);
    return m ? m->events[e].value : NAN;
}

static const char *const EVENT_NAME[RBS_NEVENTS] = {"First critical speed", "Bifurcation point (loss of period-1)",
                                              "Oil-film instability (oil whirl)", "Linear stability threshold"};
static const char *const EVENT_LOWER[RBS_NEVENTS] = {"first critical speed", "bifurcation point", "oil-film instability",
                                               "linear stability threshold"};

/* 1 when word occurs in s, ignoring case (ASCII). */
static int has_word(const char *s, const char *word)
{
    const size_t n = strlen(word);
    for (; *s; s++)
        if (!strncasecmp(s, word, n))
            return 1;
    return 0;
}

/* The samples' provenance note without a leading "STAND-IN, NOT CFD." (the report prints that itself). */
static const char *note_tail(const rbs_results *r)
{
    const char *p = r->samples_note;
    static const char PFX[] = "stand-in, not cfd";
    if (!strncasecmp(p, PFX, sizeof PFX - 1)) {
        p += sizeof PFX - 1;
        while (*p == '.' || *p == ' ' || *p == ':' || *p == ';')
            p++;
    }
    return p;
}

/* sections */

/* The administration fields of a signed report ([report] revision, prepared, checked; issue 23): the value,
 * or "—" and the key that gives it. */
static void admin_field(char *buf, size_t n, const char *value, const char *key)
{
    if (value[0])
        snprintf(buf, n, "%s", value);
    else
        snprintf(buf, n, "— (not given: [report] %s)", key);
}

static void admin_line(const rbs_results *r, char *buf, size_t n)
{
    char a[160], p[200], k[200];
    admin_field(a, sizeof a, r->revision, "revision");
    admin_field(p, sizeof p, r->prepared, "prepared");
    admin_field(k, sizeof k, r->checked, "checked");
    snprintf(buf, n, "revision %s · prepared by %s · checked by %s", a, p, k);
}

static void sec_title(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    rbs_pdfdoc_new_page(&c->doc);
    rbs_report_text_outline(c, NULL, "Title page", 0, NULL);
    c->doc.y = 150;
    const char *kind = c->t->title[0] ? c->t->title : "Rotor–bearing–seal report";
    rbs_pdfdoc_text(&c->doc, c->doc.font, 13, RBS_REPORT_MARGIN_L, c->doc.y, kind);
    c->doc.y += 26;
    /* a long name wraps inside the text column (after a '-', '_' or '.' where it can) */
    const int name_lines = rbs_pdfdoc_text_wrap(&c->doc, c->doc.bold, 26, RBS_REPORT_MARGIN_L, c->doc.y,
                                                RBS_REPORT_TEXT_W, 31, r->variant_name);
    c->doc.y += 40 + 31.0 * (name_lines > 1 ? name_lines - 1 : 0);
    rbs_pdfdoc_para(&c->doc, r->variant_description[0] ? r->variant_description : "(no description)", 12);
    if (r->case_name[0]) { /* a review case of the variant (doc/method.md §8.1) */
        char cb[160];
        snprintf(cb, sizeof cb, "review case %s (the variant with the case's overrides; cases.json lists them)",
                 r->case_name);
        rbs_pdfdoc_para_lead(&c->doc, "Case:", cb, 12, 0);
    }
    rbs_pdfdoc_gap(&c->doc, 16);
    rbs_pdfdoc_hline(&c->doc, RBS_REPORT_MARGIN_L, RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W, c->doc.y, 0.6);
    rbs_pdfdoc_gap(&c->doc, 10);
    char b[1024];
    snprintf(b, sizeof b, "Comparison of the varying-parameter (VP) seal model with the traditional "
                          "constant-coefficient model: first critical speed, bifurcation point, oil-film instability "
                          "and linear stability threshold (after Machines 2022, 10(12), 1238).");
    rbs_pdfdoc_para(&c->doc, b, 10);
    rbs_pdfdoc_gap(&c->doc, 10);
    snprintf(b, sizeof b, "%s", c->date);
    rbs_pdfdoc_para_lead(&c->doc, "Date:", b, 10, 0);
    snprintf(b, sizeof b, "rbsreport %s (results written by rbsreport %s)", RBS_VERSION, r->tool_version);
    rbs_pdfdoc_para_lead(&c->doc, "Tool:", b, 10, 0);
    snprintf(b, sizeof b, "%s (%s)", c->t->name, c->t->shown);
    rbs_pdfdoc_para_lead(&c->doc, "Template:", b, 10, 0);
    admin_field(b, sizeof b, r->revision, "revision");
    rbs_pdfdoc_para_lead(&c->doc, "Revision:", b, 10, 0);
    admin_field(b, sizeof b, r->prepared, "prepared");
    rbs_pdfdoc_para_lead(&c->doc, "Prepared by:", b, 10, 0);
    admin_field(b, sizeof b, r->checked, "checked");
    rbs_pdfdoc_para_lead(&c->doc, "Checked by:", b, 10, 0);
    rbs_pdfdoc_gap(&c->doc, 8);
    rbs_pdfdoc_text(&c->doc, c->doc.bold, 10, RBS_REPORT_MARGIN_L, c->doc.y, "Inputs (SHA-256)");
    c->doc.y += 15;
    rbs_pdfdoc_para_lead(&c->doc, "Variant:", r->variant_path, 9.5, 0);
    rbs_pdfdoc_text(&c->doc, c->doc.mono, 8.5, RBS_REPORT_MARGIN_L + 12, c->doc.y, r->ini_sha256[0] ? r->ini_sha256 : "(not recorded)");
    c->doc.y += 14;
    rbs_pdfdoc_para_lead(&c->doc, "Samples:", r->samples_path, 9.5, 0);
    rbs_pdfdoc_text(&c->doc, c->doc.mono, 8.5, RBS_REPORT_MARGIN_L + 12, c->doc.y, r->samples_sha256[0] ? r->samples_sha256 : "(not recorded)");
    c->doc.y += 18;
    snprintf(b, sizeof b, "%g–%g rad/s in steps of %g rad/s, %s; %u revolutions per speed, %u discarded as transient; "
                          "relative tolerance %.0e.",
             r->start, r->stop, r->step, rbs_figkit_mode_text(r->mode), r->revolutions, r->transient, r->tolerance);
    rbs_pdfdoc_para_lead(&c->doc, "Sweep:", b, 9.5, 0);
    rbs_pdfdoc_gap(&c->doc, 14);
    if (r->samples_stand_in) {
        snprintf(b, sizeof b, "the VP seal samples used here are a STAND-IN, NOT CFD results. %s",
                 note_tail(r)[0] ? note_tail(r) : "(no provenance note in the samples file)");
        rbs_pdfdoc_para_lead(&c->doc, "Notice:", b, 9.5, 0);
        rbs_pdfdoc_gap(&c->doc, 4);
    }
    rbs_pdfdoc_para_lead(&c->doc, "Note:",
              "the rotor and bearing values of the shipped variants are engineering choices for a 37–39 kg pump "
              "rotor on plain short journal bearings; the paper publishes none (doc/method.md §10).",
              9.5, 0);
    rbs_pdfdoc_check(&c->doc, "the title page");
}

/* "333.5 (3185)": rad/s with rpm in brackets ("—" when not finite); sign = 1: signed (differences). */
static void with_rpm(char *b, size_t n, double v, int sign)
{
    char a[32], q[32];
    if (!isfinite(v)) {
        snprintf(b, n, "—");
        return;
    }
    if (sign) {
        fsigned(a, sizeof a, v, 1);
        fsigned(q, sizeof q, v * 30.0 / M_PI, 0);
    } else {
        fnum(a, sizeof a, v, 1);
        fnum(q, sizeof q, v * 30.0 / M_PI, 0);
    }
    snprintf(b, n, "%s (%s)", a, q);
}

/* v in the report's short exponent form with at most sig significant digits: 1e-3, 1.5e-6, 2e4. */
static const char *e_text(char *b, size_t n, double v, int sig)
{
    char t[48];
    snprintf(t, sizeof t, "%.*e", sig > 1 ? sig - 1 : 0, v);
    char *e = strchr(t, 'e');
    if (!e) {
        snprintf(b, n, "%s", t);
        return b;
    }
    char *z = e; /* trailing zeros of the mantissa: 1.0e-8 -> 1e-8 */
    while (z > t + 1 && z[-1] == '0')
        z--;
    if (z > t + 1 && z[-1] == '.')
        z--;
    memmove(z, e, strlen(e) + 1);
    e = z;
    char *p = e + 1, *q = e + 1;
    if (*p == '+')
        p++;
    else if (*p == '-')
        *q++ = *p++;
    while (*p == '0' && p[1])
        p++;
    memmove(q, p, strlen(p) + 1);
    snprintf(b, n, "%s", t);
    return b;
}

/* A method's periodic windows in a table cell: "none", "1050–1080 (P3)", "2: 1050–1080 (P3), …". */
static void windows_cell(char *b, size_t n, const rbs_periodic_window *w, size_t nw)
{
    if (!nw) {
        snprintf(b, n, "none");
        return;
    }
    char p[16];
    if (w[0].period_max > w[0].period)
        snprintf(p, sizeof p, "P%d–%d", w[0].period, w[0].period_max);
    else
        snprintf(p, sizeof p, "P%d", w[0].period);
    if (w[0].stop > w[0].start)
        snprintf(b, n, "%g–%g (%s)%s", w[0].start, w[0].stop, p, nw > 1 ? ", …" : "");
    else
        snprintf(b, n, "%g (%s)%s", w[0].start, p, nw > 1 ? ", …" : "");
}

/* 1 when some event of a run method (or its linearised critical speed) is absent: the table's "—". */
static int any_event_absent(const rbs_report_ctx *c)
{
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *mr = M(c, m);
        if (!mr)
            return 1;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (!isfinite(mr->events[e].value))
                return 1;
        if (!isfinite(mr->linear_critical))
            return 1;
    }
    return 0;
}

static void event_table(rbs_report_ctx *c)
{
    int paper = rbs_fig_events_paper_variant(c->r);
    rbs_pdfdoc_table t = {.ncol = paper ? 6 : 4, .size = paper ? 8.5 : 9};
    static const char *const H6[6] = {"event [rad/s (rpm)]", "VP", "traditional", "VP − trad.", "paper VP",
                                      "paper trad."};
    for (int k = 0; k < t.ncol; k++) {
        t.head[k] = H6[k];
        t.right[k] = k > 0;
    }
    t.w[0] = paper ? 130 : 220;
    for (int k = 1; k < t.ncol; k++)
        t.w[k] = (RBS_REPORT_TEXT_W - t.w[0]) / (t.ncol - 1);
    table_begin(c, &t,
                paper ? "Events of both methods; the last two columns are the paper's Table 2 (its CFD-based VP "
                        "and constant-coefficient results)."
                      : any_event_absent(c) ? "Events of both methods ( — : not in the swept range; the reason is "
                                              "given below)."
                                            : "Events of both methods.");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        char a[32], b[32], d[32], p1[32], p2[32];
        double v = ev(c, RBS_METHOD_VP, e), tr = ev(c, RBS_METHOD_TRAD, e);
        with_rpm(a, sizeof a, v, 0);
        with_rpm(b, sizeof b, tr, 0);
        with_rpm(d, sizeof d, v - tr, 1);
        with_rpm(p1, sizeof p1, rbs_fig_events_paper_value(e, RBS_METHOD_VP), 0);
        with_rpm(p2, sizeof p2, rbs_fig_events_paper_value(e, RBS_METHOD_TRAD), 0);
        const char *cells[6] = {EVENT_LOWER[e], a, b, d, p1, p2};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    {
        char a[32], b[32], d[32];
        double v = M(c, RBS_METHOD_VP) ? M(c, RBS_METHOD_VP)->linear_critical : NAN;
        double tr = M(c, RBS_METHOD_TRAD) ? M(c, RBS_METHOD_TRAD)->linear_critical : NAN;
        with_rpm(a, sizeof a, v, 0);
        with_rpm(b, sizeof b, tr, 0);
        with_rpm(d, sizeof d, v - tr, 1);
        const char *cells[6] = {"(linearised critical speed)", a, b, d, "—", "—"};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    {
        /* periodic windows inside the whirl (rbs_analysis_windows), when computed and stated */
        const rbs_method_result *v = M(c, RBS_METHOD_VP), *tr = M(c, RBS_METHOD_TRAD);
        if ((v && v->annotated) || (tr && tr->annotated)) {
            char a[64] = "", b[64] = "";
            if (v && v->annotated)
                windows_cell(a, sizeof a, v->windows, v->n_windows);
            if (tr && tr->annotated)
                windows_cell(b, sizeof b, tr->windows, tr->n_windows);
            const char *cells[6] = {"periodic windows in the whirl", a, b, "", "", ""};
            if (rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL))
                rbs_pdfdoc_table_row(&c->doc, &t, cells);
        }
    }
    rbs_pdfdoc_table_end(&c->doc);
    rbs_pdfdoc_para(&c->doc,
                    "First critical speed: the peak of the nonlinear sweep's 1× component of the disk (Y1/C) over the "
                    "period-1 speeds. (Linearised critical speed): the peak of the 1× unbalance response |Y1|/C of "
                    "the model linearised at the static equilibrium at each speed (the same rotor, seal and bearing "
                    "coefficients at zero orbit), parabola-refined — an estimate, shown for comparison.",
                    8.5);
}

static void moved_sentence(rbs_report_ctx *c, int e, char *out, size_t len)
{
    double v = ev(c, RBS_METHOD_VP, e), t = ev(c, RBS_METHOD_TRAD, e);
    char a[32], b[32];
    fnum(a, sizeof a, v, 0);
    fnum(b, sizeof b, t, 0);
    if (!M(c, RBS_METHOD_VP) || !M(c, RBS_METHOD_TRAD)) {
        snprintf(out, len, "%s: %s rad/s (one method only).", EVENT_NAME[e],
                 M(c, RBS_METHOD_VP) ? a : b);
        return;
    }
    if (isfinite(v) && isfinite(t)) {
        double d = v - t, rel = t != 0 ? 100.0 * d / t : NAN;
        char rs[32];
        fsigned(rs, sizeof rs, rel, 1);
        if (fabs(d) < 0.5 * c->r->step)
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — the methods agree to within half a speed "
                               "step (%g rad/s).",
                     EVENT_NAME[e], a, b, c->r->step);
        else if (fabs(d) <= c->r->step + 1e-9 && e != RBS_EV_CRITICAL && e != RBS_EV_STABILITY)
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — one speed step apart (%g rad/s), the "
                               "resolution of this sweep: a finer step is needed to tell whether it moved.",
                     EVENT_NAME[e], a, b, c->r->step);
        else
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — the VP model moves it %s by %.0f rad/s "
                               "(%s %%).",
                     EVENT_NAME[e], a, b, d > 0 ? "up" : "down", fabs(d), rs);
    } else if (isfinite(v))
        snprintf(out, len, "%s: VP %s rad/s; the traditional model shows none in the swept range.", EVENT_NAME[e], a);
    else if (isfinite(t))
        snprintf(out, len, "%s: traditional %s rad/s; the VP model shows none in the swept range.", EVENT_NAME[e], b);
    else
        snprintf(out, len, "%s: neither model shows one in the swept range.", EVENT_NAME[e]);
}

/* "Why it matters": what the moved bifurcation and oil whirl mean for a design, events only one model
 * finds, agreement, and the linear threshold against the time-domain bifurcation. */
static void summary_why(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    subheading(c, "Why it matters");
    double bv = ev(c, RBS_METHOD_VP, RBS_EV_BIFURCATION), bt = ev(c, RBS_METHOD_TRAD, RBS_EV_BIFURCATION);
    double wv = ev(c, RBS_METHOD_VP, RBS_EV_OIL_WHIRL), wt = ev(c, RBS_METHOD_TRAD, RBS_EV_OIL_WHIRL);
    /* issue 23: words from the data — the whirl named by the journal line the oil-whirl event found, and
     * whether the seal model moves the events here */
    int moved = 0;
    for (int e = 0; e < RBS_NEVENTS; e++) {
        double v = ev(c, RBS_METHOD_VP, e), t = ev(c, RBS_METHOD_TRAD, e);
        if (isfinite(v) != isfinite(t) || (isfinite(v) && fabs(v - t) >= 0.5 * r->step))
            moved = 1;
    }
    const int both = M(c, RBS_METHOD_VP) && M(c, RBS_METHOD_TRAD);
    {
        char lines[256] = "";
        int n_half = 0, n_lines = 0;
        for (int k = 0; k < 2; k++) {
            const int m = k ? RBS_METHOD_TRAD : RBS_METHOD_VP;
            const rbs_method_result *mr = M(c, m);
            if (!mr || !isfinite(ev(c, m, RBS_EV_OIL_WHIRL)) || !isfinite(mr->whirl_line_order))
                continue;
            const double o = mr->whirl_line_order;
            n_lines++;
            n_half += o >= RBS_WHIRL_BAND_LO && o <= RBS_WHIRL_BAND_HI;
            const size_t L = strlen(lines);
            snprintf(lines + L, sizeof lines - L, "%s%.2f× with %s", L ? " and " : "", o, k ? "traditional" : "VP");
        }
        const char *kind = n_lines == 0 ? ""
                           : n_half == n_lines ? ": half-frequency whirl (0.40–0.60×)"
                           : n_half == 0 ? ": sub-synchronous, not at half speed (outside 0.40–0.60×)"
                                         : ": at half speed (0.40–0.60×) with one model only";
        char lead[768];
        snprintf(lead, sizeof lead,
                 "The bifurcation point ends the speed range with a synchronous, period-1 orbit: above it the rotor "
                 "whirls sub-synchronously. The oil-film instability marks the onset of a large journal whirl that "
                 "limits continuous operation%s%s%s. %s",
                 n_lines ? "; the journal's dominant line there is at " : "", lines, kind,
                 !both ? "The seal's stiffness, damping and swirl (τ) feed the rotor's first mode, so the seal model "
                         "can move both."
                 : moved ? "The seal model moves the events here, because the seal's stiffness, damping and swirl "
                           "(τ) feed the rotor's first mode."
                         : "The seal's stiffness, damping and swirl (τ) feed the rotor's first mode, so the seal model "
                           "could move both; here it does not (below).");
        rbs_pdfdoc_para(&c->doc, lead, 9.5);
    }
    if (moved && both && r->operating.given) { /* why the methods differ: the seal's swirl over the range */
        unsigned nv = 0, nt = 0;
        const double fv = rbs_analysis_seal_wfr_mean(M(c, RBS_METHOD_VP), r->operating.min, r->operating.max, &nv),
                     ft = rbs_analysis_seal_wfr_mean(M(c, RBS_METHOD_TRAD), r->operating.min, r->operating.max, &nt);
        if (isfinite(fv) && isfinite(ft)) {
            snprintf(b, sizeof b,
                     "Why they differ: over the operating range (minimum to maximum continuous speed) the seal's "
                     "whirl-frequency ratio k/(CΩ) — the swirl τ of this seal model — averages %.3f with VP against "
                     "%.3f with the traditional constant (%u and %u speeds): %s.",
                     fv, ft, nv, nt,
                     fabs(fv - ft) < 0.005 ? "nearly the same, so the difference comes from the seal's stiffness and "
                                             "damping rather than its swirl"
                     : fv < ft ? "the VP table's lower swirl gives less destabilising cross-coupled stiffness per unit "
                                 "of damping"
                               : "the VP table's higher swirl gives more destabilising cross-coupled stiffness per unit "
                                 "of damping");
            rbs_pdfdoc_para(&c->doc, b, 9.5);
        }
    }
    if (isfinite(bv) && isfinite(bt) && fabs(bv - bt) > r->step + 1e-9) {
        snprintf(b, sizeof b,
                 "Designed with the constant-coefficient model, the period-1 range would be taken to end at %.0f "
                 "rad/s instead of %.0f rad/s: the traditional model %s the margin to the bifurcation by %.0f rad/s.",
                 bt, bv, bv > bt ? "understates (is conservative about)" : "overstates", fabs(bv - bt));
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
    if (isfinite(wv) && isfinite(wt) && fabs(wv - wt) > r->step + 1e-9) {
        snprintf(b, sizeof b,
                 "For oil whirl the traditional model predicts %.0f rad/s against %.0f rad/s with VP: it %s the "
                 "speed range below the onset of the large journal whirl by %.0f rad/s (%.1f %%). "
                 "That range is not free of whirl: above the bifurcation point the rotor already whirls "
                 "sub-synchronously.",
                 wt, wv, wv > wt ? "understates" : "overstates", fabs(wv - wt), 100.0 * fabs(wv - wt) / wt);
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
    for (int e = RBS_EV_BIFURCATION; e <= RBS_EV_OIL_WHIRL; e++) {
        double v = ev(c, RBS_METHOD_VP, e), t = ev(c, RBS_METHOD_TRAD, e);
        if (!M(c, RBS_METHOD_VP) || !M(c, RBS_METHOD_TRAD) || isfinite(v) == isfinite(t))
            continue;
        snprintf(b, sizeof b,
                 isfinite(v) ? "The VP model finds the %s at %.0f rad/s where the traditional model finds none in the "
                               "swept range: a design checked with the constant-coefficient model alone would miss it."
                             : "The traditional model finds the %s at %.0f rad/s where the VP model finds none in the "
                               "swept range: the constant-coefficient model is conservative here.",
                 EVENT_LOWER[e], isfinite(v) ? v : t);
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
    {
        if (!moved && both) {
            snprintf(b, sizeof b,
                     "Here the two seal models agree on every event to within half a speed step (%g rad/s)%s.", r->step,
                     verdicts_differ(c)
                         ? ", yet their design-review verdicts differ: the criteria judge margins (log decrement, "
                           "separation, amplitude) that change although the events do not (see the verdict page)"
                     : rbs_model_seal_shaft_class(r->seal_shaft_ratio) == RBS_SEAL_WEAK
                         ? ": the seal is too weak against the shaft for its model to matter (see the stiffness ratio below)"
                         : "");
            rbs_pdfdoc_para(&c->doc, b, 9.5);
        }
    }
    double lv = ev(c, RBS_METHOD_VP, RBS_EV_STABILITY), lt = ev(c, RBS_METHOD_TRAD, RBS_EV_STABILITY);
    if (isfinite(lv) || isfinite(lt)) {
        char a1[32], a2[32];
        fnum(a1, sizeof a1, lv, 0);
        fnum(a2, sizeof a2, lt, 0);
        snprintf(b, sizeof b,
                 "The models linearised at the static equilibrium lose stability at %s rad/s (VP) and %s rad/s "
                 "(traditional). That is a linear estimate: the unbalance-forced rotor has no static equilibrium "
                 "to lose, it runs on a synchronous orbit, and the time-domain bifurcation is where that orbit "
                 "loses its stability. A bifurcation near the linear threshold means the small synchronous orbit "
                 "loses stability as the linearised model predicts; one far from it points at an "
                 "amplitude-dependent (nonlinear) mechanism.",
                 a1, a2);
        /* issue 23: conclude the comparison with this variant's numbers (near: within 10 % of the threshold) */
        size_t L = strlen(b);
        for (int k = 0; k < 2 && L < sizeof b; k++) {
            const int m = k ? RBS_METHOD_TRAD : RBS_METHOD_VP;
            const double lin = ev(c, m, RBS_EV_STABILITY), bif = ev(c, m, RBS_EV_BIFURCATION);
            if (!M(c, m) || !isfinite(lin) || !(lin > 0))
                continue;
            int w;
            if (isfinite(bif)) {
                const double d = bif - lin, rel = fabs(d) / lin;
                w = snprintf(b + L, sizeof b - L,
                             " %s: the bifurcation (%.0f rad/s) lies %.0f rad/s (%.0f %%) %s the linear threshold, %s.",
                             k ? "Traditional" : "VP", bif, fabs(d), 100.0 * rel, d >= 0 ? "above" : "below",
                             rel <= 0.10 ? "near it (within 10 %): the linear mechanism" : "far from it (more than 10 %): "
                                                                                          "a nonlinear mechanism");
            } else
                w = snprintf(b + L, sizeof b - L, " %s: no bifurcation in the swept range, so the comparison is open.",
                             k ? "Traditional" : "VP");
            if (w < 0)
                break;
            L += (size_t)w;
        }
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
}

/* The seal-to-shaft stiffness ratio with its reading. */
static void summary_stiffness(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    rbs_pdfdoc_gap(&c->doc, 4);
    subheading(c, "Seal-to-shaft stiffness ratio");
    double q = r->seal_shaft_ratio;
    const int cls = rbs_model_seal_shaft_class(q); /* core's reading */
    if (cls != RBS_SEAL_UNKNOWN) {
        const char *verdict = cls == RBS_SEAL_WEAK ? "the seal force is only a small part of the shaft's restoring force, so the VP "
                                         "and traditional models are expected to nearly coincide"
                              : cls == RBS_SEAL_SECOND_ORDER ? "the seal is a noticeable, second-order part of the dynamics"
                                        : "the seal is a first-order part of the dynamics, so the choice of seal model "
                                          "matters";
        snprintf(b, sizeof b,
                 "K0 (traditional, ε = 0, mid-sweep speed) / (k1 + k2) = %.3g (%.1f %%): %s%s.", q, 100 * q, verdict,
                 cls == RBS_SEAL_WEAK && verdicts_differ(c) ? "; here the design-review verdicts differ nevertheless (see the "
                                                  "verdict page)"
                                                : "");
    } else
        snprintf(b, sizeof b, "not recorded in the results.");
    rbs_pdfdoc_para(&c->doc, b, 9.5);
}

/* Absent events with their reasons, a single method, stand-in samples, the paper reference. */
static void summary_notes(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    /* absent events */
    int any = 0;
    for (int m = 0; m < 2; m++) {
        int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr)
            continue;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (!isfinite(mr->events[e].value)) {
                if (!any) {
                    rbs_pdfdoc_gap(&c->doc, 4);
                    subheading(c, "Absent events");
                }
                any = 1;
                snprintf(b, sizeof b, "%s, %s method: %s.", EVENT_NAME[e], rbs_figkit_method_label(method),
                         mr->events[e].reason[0] ? mr->events[e].reason : "not found in the swept range");
                rbs_pdfdoc_para_lead(&c->doc, "•", b, 9.5, 0);
            }
    }
    if (!M(c, RBS_METHOD_VP) || !M(c, RBS_METHOD_TRAD)) {
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_para(&c->doc, M(c, RBS_METHOD_VP) ? "Only the VP method was run; the comparison columns are empty."
                                    : "Only the traditional method was run; the comparison columns are empty.",
             9.5);
    }
    if (r->samples_stand_in) {
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_para_lead(&c->doc, "Stand-in samples:",
                  "the VP results rest on a stand-in samples table, not on CFD (its provenance is on the title page "
                  "and in the samples section). Replace it with CFD results in the same columns before drawing "
                  "design conclusions from the VP column.",
                  9.5, 0);
    }
    if (rbs_fig_events_paper_variant(c->r)) {
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_para_lead(&c->doc, "Paper reference:",
                  "the paper's Table 2 gives VP 300 / 880 / 1400 rad/s and traditional 300 / 710 / 1360 rad/s for the "
                  "critical speed, bifurcation point and oil-film instability. Its rotor and bearing data are not "
                  "published, so the numbers here come from engineering choices and are not expected to match.",
                  9.5, 0);
    }
}

/* One line that repeats the verdict page's decision (so the summary cannot read otherwise). */
static void summary_verdict_line(rbs_report_ctx *c)
{
    const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
    int gv = v && v->criteria.given, gt = t && t->criteria.given;
    char b[600];
    /* the verdict is stated once (issue 23): with the design-review verdict section in the template, the
       summary points to it */
    int has_verdict = 0;
    for (size_t i = 0; i < c->t->n; i++)
        has_verdict |= c->t->items[i].type == RBS_TMPL_SECTION && c->t->items[i].section == RBS_SEC_VERDICT;
    if (has_verdict && (gv || gt)) {
        rbs_pdfdoc_para_lead(&c->doc, "Verdict:", "stated on the design-review verdict page (after the title page).",
                             9.5, 0);
        rbs_pdfdoc_gap(&c->doc, 2);
        return;
    }
    if (!gv && !gt)
        snprintf(b, sizeof b, "none given — %s.", c->r->verdict_reason[0] ? c->r->verdict_reason : "no verdict in the results");
    else if (gv && gt)
        snprintf(b, sizeof b, "VP %s, traditional %s: the seal model %s the decision (design-review verdict page).",
                 v->criteria.pass ? "PASS" : "FAIL", t->criteria.pass ? "PASS" : "FAIL",
                 v->criteria.pass != t->criteria.pass ? "changes" : "does not change");
    else
        snprintf(b, sizeof b, "%s %s (one method only; design-review verdict page).", gv ? "VP" : "traditional",
                 (gv ? v : t)->criteria.pass ? "PASS" : "FAIL");
    rbs_pdfdoc_para_lead(&c->doc, "Verdict:", b, 9.5, 0);
    rbs_pdfdoc_gap(&c->doc, 2);
}

static void sec_summary(rbs_report_ctx *c)
{
    summary_verdict_line(c);
    char b[2048];
    /* how many speeds produced results; too few: no events, no comparison (rbs_warnings_conclusive) */
    int conclusive = rbs_warnings_conclusive(c->r, b, sizeof b, NULL, NULL);
    rbs_pdfdoc_para(&c->doc, b, 9.5);
    if (!conclusive) {
        summary_notes(c);
        return;
    }
    event_table(c);
    /* what moved */
    subheading(c, "What moved");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        moved_sentence(c, e, b, sizeof b);
        rbs_pdfdoc_para_lead(&c->doc, "•", b, 9.5, 0);
    }
    const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
    if (v && t && v->annotated && t->annotated && (v->n_windows || t->n_windows)) {
        char a[64], d[64];
        windows_cell(a, sizeof a, v->windows, v->n_windows);
        windows_cell(d, sizeof d, t->windows, t->n_windows);
        snprintf(b, sizeof b, "Periodic windows inside the whirl [rad/s]: VP %s, traditional %s%s.", a, d,
                 !v->n_windows ? " — only the traditional model shows one"
                 : !t->n_windows ? " — only the VP model shows one"
                                 : "");
        rbs_pdfdoc_para_lead(&c->doc, "•", b, 9.5, 0);
    }
    rbs_pdfdoc_gap(&c->doc, 4);
    summary_why(c);
    summary_stiffness(c);
    summary_notes(c);
}

/* The motion name of the grid speed v of mr ("" when not on the grid). */
static const char *motion_at(const rbs_method_result *mr, double v)
{
    for (size_t i = 0; i < mr->n_speeds; i++)
        if (mr->speeds[i].speed == v)
            return rbs_motion_name(mr->speeds[i].motion);
    return "";
}

/* Periodic windows inside the whirl: the rule once, then per method each window with its evidence. */
static void sec_windows(rbs_report_ctx *c)
{
    const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
    if (!(v && v->annotated) && !(t && t->annotated))
        return;
    subheading(c, "Periodic windows inside the whirl");
    rbs_pdfdoc_para_lead(&c->doc, "Rule:",
                         "a run of one or more grid speeds classified period-n (n ≥ 2) or period-1, with a "
                         "quasi-periodic or chaotic grid speed right below and right above it (doc/method.md §5).",
                         9, 0);
    const int conclusive = rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL);
    char b[1600];
    for (int m = 0; m < 2; m++) {
        const int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr || !mr->annotated)
            continue;
        size_t L = 0;
        b[0] = '\0';
        if (!conclusive)
            L += (size_t)snprintf(b, sizeof b, "not stated: too few speeds produced results for a conclusion.");
        else if (!mr->n_windows)
            L += (size_t)snprintf(b, sizeof b, "none: no periodic run lies between quasi-periodic or chaotic grid "
                                               "speeds.");
        for (size_t k = 0; conclusive && k < mr->n_windows && L < sizeof b; k++) {
            const rbs_periodic_window *w = &mr->windows[k];
            char range[64], per[32], line[96] = "";
            if (w->stop > w->start)
                snprintf(range, sizeof range, "%g–%g rad/s (%u speeds)", w->start, w->stop, w->n_speeds);
            else
                snprintf(range, sizeof range, "%g rad/s (1 speed)", w->start);
            if (w->period_max > w->period)
                snprintf(per, sizeof per, "period-%d to period-%d", w->period, w->period_max);
            else
                snprintf(per, sizeof per, w->period == 1 ? "period-1 re-entry" : "period-%d", w->period);
            if (isfinite(w->line_order))
                snprintf(line, sizeof line, "; strongest journal Y2 line %.3g c at %.3f×", w->line_amp, w->line_order);
            char rm[16];
            L += (size_t)snprintf(b + L, sizeof b - L,
                                  "%s%s, %s: %u distinct Poincaré point%s, |P(k+n) − P(k)| ≤ %s C; %s at %g rad/s "
                                  "(spread %.3g C) and %s at %g rad/s (%.3g C)%s.",
                                  k ? " " : "", range, per, w->distinct, w->distinct == 1 ? "" : "s",
                                  e_text(rm, sizeof rm, w->return_max, 2),
                                  motion_at(mr, w->below), w->below, w->spread_below, motion_at(mr, w->above),
                                  w->above, w->spread_above, line);
        }
        char lead[32];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9, 10);
    }
    rbs_pdfdoc_gap(&c->doc, 3);
}

static void sec_events(rbs_report_ctx *c)
{
    char b[1200];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        subheading(c, EVENT_NAME[e]);
        const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
        const char *rv = v ? v->events[e].rule : "", *rt = t ? t->events[e].rule : "";
        if (v && t && strcmp(rv, rt)) {
            rbs_pdfdoc_para_lead(&c->doc, "Rule (VP):", rv[0] ? rv : "(not recorded)", 9, 0);
            rbs_pdfdoc_para_lead(&c->doc, "Rule (traditional):", rt[0] ? rt : "(not recorded)", 9, 0);
        } else
            rbs_pdfdoc_para_lead(&c->doc, "Rule:", (v ? rv : rt)[0] ? (v ? rv : rt) : "(not recorded)", 9, 0);
        for (int m = 0; m < 2; m++) {
            int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
            const rbs_method_result *mr = M(c, method);
            if (!mr)
                continue;
            char val[32];
            fnum(val, sizeof val, mr->events[e].value, 1);
            if (isfinite(mr->events[e].value))
                snprintf(b, sizeof b, "%s rad/s. Evidence: %s", val,
                         mr->events[e].evidence[0] ? mr->events[e].evidence : "(not recorded)");
            else
                snprintf(b, sizeof b, "absent: %s. %s", mr->events[e].reason[0] ? mr->events[e].reason : "not found",
                         mr->events[e].evidence);
            char lead[32];
            snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
            rbs_pdfdoc_para_lead(&c->doc, lead, b, 9, 10);
        }
        rbs_pdfdoc_gap(&c->doc, 3);
    }
    sec_windows(c);
}

static void sec_regressions(rbs_report_ctx *c)
{
    const rbs_compare *cmp = c->x ? c->x->compare : NULL;
    char b[1024];
    if (!cmp && c->x && c->x->baseline_error) {
        snprintf(b, sizeof b, "The baseline %s could not be read (%s), so nothing was compared; rbsreport run "
                              "lists it as a warning and exits 2 for it.",
                 c->x->baseline_label ? c->x->baseline_label : "given", c->x->baseline_error);
        rbs_pdfdoc_para(&c->doc, b, 9.5);
        rbs_pdfdoc_check(&c->doc, "the regressions section");
        return;
    }
    if (!cmp) {
        rbs_pdfdoc_para(&c->doc, "No baseline comparison was supplied, so nothing is flagged here (compare a run against a baseline "
             "with rbsreport run --baseline DIR or rbsreport compare CUR.json BASE.json).",
             9.5);
        rbs_pdfdoc_check(&c->doc, "the regressions section");
        return;
    }
    snprintf(b, sizeof b, "%s; an event counts as moved when it shifts by more than %g rad/s, appears or disappears.",
             c->x->baseline_label ? c->x->baseline_label : "baseline results", cmp->max_shift);
    rbs_pdfdoc_para_lead(&c->doc, "Baseline:", b, 9.5, 0);
    if (cmp->ini_changed || cmp->samples_changed || cmp->version_changed || cmp->settings_changed) {
        snprintf(b, sizeof b, "%s%s%s%s%s", cmp->ini_changed ? "variant file changed; " : "",
                 cmp->samples_changed ? "samples file changed; " : "",
                 cmp->version_changed ? "tool version changed; " : "",
                 cmp->settings_changed ? "sweep settings changed: " : "", cmp->settings_changed ? cmp->settings_note : "");
        rbs_pdfdoc_para_lead(&c->doc, "Inputs:", b, 9.5, 0);
    }
    snprintf(b, sizeof b, "%zu regression%s.", cmp->n_regressions, cmp->n_regressions == 1 ? "" : "s");
    rbs_pdfdoc_para_lead(&c->doc, "Result:", b, 9.5, 0);
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_table t = {.ncol = 6, .size = 8.5};
    static const char *const H[6] = {"method / event", "now", "baseline", "change", "status", ""};
    for (int k = 0; k < 6; k++) {
        t.head[k] = H[k];
        t.right[k] = k >= 1 && k <= 3;
    }
    t.w[0] = 180;
    t.w[1] = t.w[2] = t.w[3] = 62;
    t.w[4] = 115;
    t.w[5] = RBS_REPORT_TEXT_W - 180 - 3 * 62 - 115;
    table_begin(c, &t, "Events now and in the baseline [rad/s]; regressions first.");
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < cmp->n_rows; i++) {
            const rbs_compare_event *e = &cmp->rows[i];
            if ((pass == 0) != (e->regression != 0))
                continue;
            char name[96], a[32], bb[32], d[32];
            snprintf(name, sizeof name, "%s: %s", rbs_figkit_method_label(e->method),
                     e->event < RBS_NEVENTS ? EVENT_LOWER[e->event] : "synchronous stability loss (Floquet)");
            fnum(a, sizeof a, e->current, 1);
            fnum(bb, sizeof bb, e->baseline, 1);
            fsigned(d, sizeof d, e->change, 1);
            const char *cells[6] = {name, a, bb, d, rbs_compare_status_name(e->status), e->regression ? "REGRESSION" : ""};
            rbs_pdfdoc_table_row(&c->doc, &t, cells);
        }
    rbs_pdfdoc_table_end(&c->doc);
    if (cmp->n_motion) {
        subheading(c, "Motion type changes (regressions)");
        for (size_t i = 0; i < cmp->n_motion && i < 60; i++) {
            const rbs_compare_motion *mo = &cmp->motion[i];
            snprintf(b, sizeof b, "%s at %.0f rad/s: %s (baseline %s)", rbs_figkit_method_label(mo->method), mo->speed,
                     rbs_motion_name(mo->current), rbs_motion_name(mo->baseline));
            rbs_pdfdoc_para_lead(&c->doc, "•", b, 9, 0);
        }
        if (cmp->n_motion > 60) {
            snprintf(b, sizeof b, "… and %zu more.", cmp->n_motion - 60);
            rbs_pdfdoc_para(&c->doc, b, 9);
        }
    }
    if (cmp->n_window) {
        subheading(c, "Periodic window changes (regressions)");
        for (size_t i = 0; i < cmp->n_window && i < sizeof cmp->window_note / sizeof cmp->window_note[0]; i++)
            rbs_pdfdoc_para_lead(&c->doc, "•", cmp->window_note[i], 9, 0);
    }
}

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

/* The damped modes at the maximum continuous speed (issue 23: the linear model a board expects): per method the
 * oscillatory modes core's stability analysis stored at the swept speed nearest MCS (rbs_modes: damped frequency,
 * log decrement; sorted by frequency), and for the least-damped of them the shape core computed at MCS itself
 * (criteria.stability.mode_mcs: whirl direction, the disk's share of the displacement, the journals' the rest).
 * The results store no shape of the other modes: their cells say so. Nothing without an operating range. */
static const rbs_criteria_result *CR(const rbs_report_ctx *c, int method);
static void row_lines(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *const *cells);

static void model_modes(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    if (!r->operating.given || !isfinite(r->operating.max))
        return;
    const rbs_method_result *mm[2] = {M(c, RBS_METHOD_VP), M(c, RBS_METHOD_TRAD)};
    const rbs_modes *md[2] = {NULL, NULL};
    int least[2] = {-1, -1};
    size_t rows = 0;
    for (int m = 0; m < 2; m++) {
        if (!mm[m] || !mm[m]->modes || !mm[m]->n_speeds)
            continue;
        md[m] = &mm[m]->modes[rbs_figkit_nearest_speed(mm[m], r->operating.max)];
        if (md[m]->n > rows)
            rows = md[m]->n;
        /* the stored mode that is the least damped one whose shape core computed at MCS: the nearest
           eigenvalue −δωd/(2π) + iωd, as the tracker matches modes */
        const rbs_criteria_result *x = CR(c, m == 0 ? RBS_METHOD_VP : RBS_METHOD_TRAD);
        const rbs_mode_shape *ms = x && x->evaluated[RBS_CRIT_STABILITY] ? &x->stability.mode_mcs : NULL;
        if (ms && ms->ok && isfinite(ms->wd) && isfinite(ms->logdec)) {
            double best = 0.25;
            for (size_t k = 0; k < md[m]->n; k++) {
                const double re = -md[m]->logdec[k] * md[m]->wd[k] / (2 * M_PI), tre = -ms->logdec * ms->wd / (2 * M_PI);
                const double d = hypot(re - tre, md[m]->wd[k] - ms->wd) / fmax(hypot(tre, ms->wd), 1e-12);
                if (d < best) {
                    best = d;
                    least[m] = (int)k;
                }
            }
        }
    }
    if (!rows)
        return;
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_table t = {.ncol = 7, .size = 8.5};
    static const char *const H[7] = {"mode", "VP ωd [rad/s]", "δ", "shape", "trad. ωd [rad/s]", "δ", "shape"};
    static const double W[7] = {30, 72, 36, 110, 76, 36, 0};
    double used = 0;
    for (int k = 0; k < 7; k++) {
        t.head[k] = H[k];
        t.right[k] = k == 1 || k == 2 || k == 4 || k == 5;
        t.w[k] = W[k];
        used += W[k];
    }
    t.w[6] = RBS_REPORT_TEXT_W - used;
    char cap[600], sp[2][48];
    for (int m = 0; m < 2; m++) {
        if (md[m])
            snprintf(sp[m], sizeof sp[m], "%.0f rad/s", md[m]->speed);
        else
            snprintf(sp[m], sizeof sp[m], "not run");
    }
    snprintf(cap, sizeof cap,
             "Damped modes of the linearised rotor at the maximum continuous speed %.0f rad/s (%.0f rpm), from the "
             "stability analysis at the nearest swept speed (VP %s, traditional %s), sorted by frequency: damped "
             "natural frequency ωd (and its ratio to the running speed), log decrement δ. Shape (whirl direction, "
             "the disk's share of the mode's displacement, the two journals' the rest): of the least-damped mode, "
             "computed at MCS itself; the results store no shape of the other modes.",
             r->operating.max, r->operating.max * 30.0 / M_PI, sp[0], sp[1]);
    table_begin(c, &t, cap);
    for (size_t k = 0; k < rows && !c->doc.st; k++) {
        char cell[7][96];
        snprintf(cell[0], sizeof cell[0], "%zu", k + 1);
        for (int m = 0; m < 2; m++) {
            char *f = cell[1 + 3 * m], *d = cell[2 + 3 * m], *sh = cell[3 + 3 * m];
            f[0] = d[0] = sh[0] = '\0';
            if (!md[m] || k >= md[m]->n)
                continue;
            snprintf(f, 96, "%.1f (%.2f×)", md[m]->wd[k], md[m]->speed > 0 ? md[m]->wd[k] / md[m]->speed : NAN);
            fnum(d, 96, md[m]->logdec[k], 3);
            if ((int)k == least[m]) {
                const rbs_criteria_result *x = CR(c, m == 0 ? RBS_METHOD_VP : RBS_METHOD_TRAD);
                const rbs_mode_shape *ms = &x->stability.mode_mcs;
                snprintf(sh, 96, "least damped, %s\ndisk %.0f %%, journals %.0f %%",
                         ms->whirl > 0 ? "forward" : "backward", 100.0 * ms->disk_share,
                         100.0 * (1.0 - ms->disk_share));
            } else
                snprintf(sh, 96, "not stored");
        }
        const char *cells[7] = {cell[0], cell[1], cell[2], cell[3], cell[4], cell[5], cell[6]};
        row_lines(c, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
}

/* The rotor schematic (rbs_fig_model_schematic; issue 23), across the text width with its caption, kept on one
 * page: drawn into a recording canvas and replayed at the cursor. */
static void model_schematic(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    if (d->st)
        return;
    const double w = RBS_REPORT_TEXT_W, h = rbs_fig_model_height(w);
    const char *lead = "Rotor schematic.";
    const char *cap = "Journal 2 — shaft spring k1 — disk with the seal — shaft spring k2 — journal 3, as the sweeps "
                      "model it (doc/method.md §3): three lumped masses on a massless shaft, the journals in their "
                      "bearings, the seal acting on the disk, a viscous damper from each mass to ground, the "
                      "unbalance at the disk. Radii and axial lengths of seal and bearings to the scale of the bar; "
                      "the clearances are enlarged, and the spans between the stations are not to scale (the model "
                      "has no axial positions).";
    const double cap_h = rbs_pdfdoc_para_height(d, w, lead, cap, 8.5);
    rbs_pdfdoc_gap(d, 4);
    rbs_pdfdoc_ensure(d, h + 5 + cap_h);
    rbs_canvas *cv = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    int st = rbs_canvas_new_record(w, h, &cv, &e);
    if (st == RBS_OK)
        st = rbs_fig_model_schematic(cv, 0, 0, w, h, c->r, &e);
    if (st == RBS_OK)
        st = rbs_canvas_status(cv, &e);
    if (st == RBS_OK)
        st = rbs_canvas_replay(cv, d->pdf, d->page, d->fonts, RBS_REPORT_MARGIN_L, d->page_h - d->y - h, &e);
    rbs_canvas_free(cv);
    if (st != RBS_OK) {
        d->st = rbs_error_set(d->err, st, "rotor schematic: %s", e.msg);
        return;
    }
    d->y += h + 5;
    rbs_pdfdoc_para_lead(d, lead, cap, 8.5, 0);
    rbs_pdfdoc_check(d, "the rotor schematic");
}

static void sec_model(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    /* a [bearing] model other than capone is named by its own paragraph below, not as the short-bearing film */
    const int own_bearing = r->bearing_description[0] != '\0';
    char b[512];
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
    table_begin(c, &t, "Parameters of the variant as used by the sweeps (SI units).");
    for (size_t i = 0; i < r->n_params; i++) {
        char v[96];
        if (r->params[i].text[0])
            snprintf(v, sizeof v, "%s", r->params[i].text);
        else
            fmt_param(v, sizeof v, r->params[i].value);
        char u[48];
        fmt_unit(u, sizeof u, r->params[i].unit);
        const char *cells[4] = {r->params[i].section, r->params[i].key, v, u};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    if (r->n_params == 0) {
        const char *cells[4] = {"(none recorded)", "", "", ""};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    model_modes(c);
}

static void sec_samples(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[1024];
    if (r->samples_stand_in) {
        snprintf(b, sizeof b, "these samples are a STAND-IN, NOT CFD. %s",
                 note_tail(r)[0] ? note_tail(r) : "(no provenance note)");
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
    table_begin(c, &t, r->samples_stand_in ? "VP samples (stand-in, not CFD)." : "VP samples.");
    for (size_t i = 0; i < r->n_samples; i++) {
        char v[5][32];
        const double *s = r->samples + i * 5;
        fnum(v[0], sizeof v[0], s[0], 2);
        fnum(v[1], sizeof v[1], s[1], 0);
        fnum(v[2], sizeof v[2], s[2], 4);
        fnum(v[3], sizeof v[3], s[3], 4);
        fnum(v[4], sizeof v[4], s[4], 4);
        const char *cells[5] = {v[0], v[1], v[2], v[3], v[4]};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
}

/* Motion classes and the chaos criterion as analysis.c decides them, with the count of each class. */
static void methods_classification(rbs_report_ctx *c)
{
    char b[2048], e1[16], e2[16], e3[16];
    snprintf(b, sizeof b,
             "period-1 when each displacement's kept Poincaré points spread by at most %s C; period-n for the "
             "smallest n ≤ %d with every |P(k+n) − P(k)| < %s C and below %.1f ‰ of the cloud's spread, the cloud "
             "turning a whole number of times about its centroid every n revolutions (within %.2f turn: a small "
             "torus with nρ near an integer is not period-n); otherwise quasi-periodic or chaotic. Chaos "
             "criterion: the largest Lyapunov exponent from the variational equations (state and one tangent "
             "vector, renormalised every revolution, %d revolutions after %d to align, error from %d blocks): "
             "chaotic only when it is above %.0f errors and above %.3f per revolution, confirmed over %u × as many "
             "revolutions; quasi-periodic otherwise (0 on an invariant torus), and not computed where the transient "
             "ended on the settle test (the same attractor in two windows). Where it could not be computed: for "
             "each Poincaré point the nearest other point in the 8-dimensional section is followed for %d "
             "revolutions (Rosenstein et al. 1993), chaotic above %.2f per revolution. A speed whose spread still "
             "grows through the kept window while its period-1 orbit's largest Floquet multiplier is within %s of 1 "
             "is classified transient.",
             e_text(e1, sizeof e1, RBS_BIF_SPREAD, 1), RBS_PERIOD_MAX, e_text(e2, sizeof e2, RBS_PERIOD_TOL, 1),
             1000.0 * RBS_PERIOD_REL, RBS_PERIOD_ROT_TOL, RBS_LYAP_REVS, RBS_LYAP_ALIGN, RBS_LYAP_BLOCKS,
             RBS_LYAP_SIGMAS, RBS_LYAP_FLOOR, RBS_LYAP_CONFIRM, RBS_CHAOS_STEPS, RBS_CHAOS_DIVERGENCE,
             e_text(e3, sizeof e3, RBS_TRANSIENT_MU_TOL, 1));
    rbs_pdfdoc_para_lead(&c->doc, "Motion classes:", b, 9.5, 0);
    for (int m = 0; m < 2; m++) {
        const int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr || !mr->n_speeds)
            continue;
        size_t k[RBS_MOTION_TRANSIENT + 1] = {0};
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].motion >= 0 && mr->speeds[i].motion <= RBS_MOTION_TRANSIENT)
                k[mr->speeds[i].motion]++;
        size_t L = 0;
        b[0] = '\0';
        for (int q = 0; q <= RBS_MOTION_TRANSIENT && L < sizeof b; q++)
            if (k[q])
                L += (size_t)snprintf(b + L, sizeof b - L, "%s%zu %s", L ? ", " : "", k[q], rbs_motion_name(q));
        snprintf(b + L, sizeof b - L, " of %zu speeds.", mr->n_speeds);
        char lead[48];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 10);
    }
}

/* The tolerance study of the located loss of synchronous stability (rbs_periodic_tolerance_check: the
 * speed re-located to a 1e-6 rad/s bracket at the run's tolerance tol_a and at tol_b = tol_a/100; tol_a = 0
 * when not computed, e.g. results written before it). */

static void methods_convergence(rbs_report_ctx *c)
{
    char b[1024];
    for (int m = 0; m < 2; m++) {
        const int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr || !mr->floquet.computed || !isfinite(mr->floquet.ev.value))
            continue;
        const double ta = mr->floquet.tol_a, sa = mr->floquet.speed_a, tb = mr->floquet.tol_b,
                     sb = mr->floquet.speed_b;
        char e1[16], e2[16], e3[16], e4[16];
        if (ta > 0 && isfinite(sa) && isfinite(tb) && isfinite(sb))
            snprintf(b, sizeof b,
                     "the loss of synchronous stability located at integrator tolerance %s is %.4f rad/s, at %s "
                     "%.4f rad/s: it moves by %s rad/s (%s of the speed step).",
                     e_text(e1, sizeof e1, ta, 2), sa, e_text(e2, sizeof e2, tb, 2), sb,
                     e_text(e3, sizeof e3, fabs(sa - sb), 2), e_text(e4, sizeof e4, fabs(sa - sb) / c->r->step, 2));
        else
            snprintf(b, sizeof b,
                     "no tolerance study is stored in these results: the loss of synchronous stability (%.2f rad/s) "
                     "was located at the run's integrator tolerance %s only (Newton residual at most %s).",
                     mr->floquet.ev.value, e_text(e1, sizeof e1, c->r->tolerance, 2),
                     e_text(e2, sizeof e2, mr->floquet.max_residual, 2));
        char lead[48];
        snprintf(lead, sizeof lead, "Convergence (%s):", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 0);
    }
}

/* One cell of the sensitivity table: a speed, or the windows ("none", "1050–1080 (P3)"). */
static void sens_cell(char *b, size_t n, int row, const double *ev, double coast, const rbs_periodic_window *w,
                      size_t nw)
{
    static const int EV[3] = {RBS_EV_CRITICAL, RBS_EV_BIFURCATION, RBS_EV_OIL_WHIRL};
    if (row < 3)
        fnum(b, n, ev[EV[row]], 1);
    else if (row == 3)
        fnum(b, n, coast, 1);
    else if (!nw)
        snprintf(b, n, "none");
    else if (w[0].stop > w[0].start) /* compact: the columns are narrow */
        snprintf(b, n, "%g–%g P%d%s", w[0].start, w[0].stop, w[0].period, nw > 1 ? " …" : "");
    else
        snprintf(b, n, "%g P%d%s", w[0].start, w[0].period, nw > 1 ? " …" : "");
}

/* The events recomputed with the Poincaré tolerances halved and doubled (rbs_analysis_threshold_case). */
static void methods_sensitivity(rbs_report_ctx *c)
{
    int any = 0;
    for (int m = 0; m < RBS_NMETHODS; m++)
        any |= M(c, m) && M(c, m)->annotated;
    if (!any || !rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL))
        return;
    rbs_pdfdoc_table t = {.ncol = 7, .size = 8};
    static const char *const H[7] = {"[rad/s]", "VP ½×", "VP 1×", "VP 2×", "trad. ½×", "trad. 1×", "trad. 2×"};
    t.w[0] = 100;
    for (int k = 0; k < 7; k++) {
        t.head[k] = H[k];
        t.right[k] = k > 0;
        if (k)
            t.w[k] = (RBS_REPORT_TEXT_W - t.w[0]) / 6;
    }
    char cap[256], e1[16];
    snprintf(cap, sizeof cap,
             "Threshold sensitivity: the events recomputed from the stored Poincaré points with both tolerances "
             "(%s C) halved (½×) and doubled (2×); 1× as reported. Windows: speeds, P = period.",
             e_text(e1, sizeof e1, RBS_BIF_SPREAD, 1));
    table_begin(c, &t, cap);
    static const char *const ROW[5] = {"first critical speed", "bifurcation point", "oil-film instability",
                                       "coast-down return", "periodic windows"};
    const int cols = 1 + 3 * RBS_NMETHODS;
    for (int row = 0; row < 5; row++) {
        char cell[7][64];
        const char *cells[7] = {ROW[row]};
        for (int q = 1; q < cols; q++) {
            const int method = q <= 3 ? RBS_METHOD_VP : RBS_METHOD_TRAD, f = (q - 1) % 3;
            const rbs_method_result *mr = M(c, method);
            cell[q][0] = '\0';
            if (mr && mr->annotated) {
                double ev[RBS_NEVENTS];
                for (int e = 0; e < RBS_NEVENTS; e++)
                    ev[e] = f == 1 ? mr->events[e].value : mr->sensitivity[f / 2].events[e];
                const rbs_threshold_case *T = f == 1 ? NULL : &mr->sensitivity[f / 2];
                sens_cell(cell[q], sizeof cell[q], row, ev, T ? T->coastdown_return : mr->coastdown_return,
                          T ? T->windows : mr->windows, T ? T->n_windows : mr->n_windows);
            }
            cells[q] = cell[q];
        }
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    rbs_pdfdoc_table_end(&c->doc);
    rbs_pdfdoc_para(&c->doc,
                    "The linear stability threshold and the located loss of synchronous stability do not read the "
                    "Poincaré points and are the same at every threshold. A move of one speed step is the sweep's "
                    "resolution; larger moves are listed under Warnings.",
                    8.5);
}

static void sec_methods(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    snprintf(b, sizeof b,
             "the dimensional equations of motion (doc/method.md §3) are integrated with the embedded Dormand–Prince 5(4) "
             "Runge–Kutta pair with error control (relative tolerance %.0e) and dense output, so the Poincaré "
             "samples fall exactly on t = 2πk/Ω and the spectra get uniform samples; the step follows the stiff oil "
             "film rather than a fixed number of steps per revolution.",
             r->tolerance);
    rbs_pdfdoc_para_lead(&c->doc, "Integration:", b, 9.5, 0);
    snprintf(b, sizeof b,
             "%g to %g rad/s in steps of %g rad/s, %s. The first speed starts from the static equilibrium (Newton "
             "solve of the static balance). These settings, the revolutions and the integrator below hold for every "
             "figure of the sweeps; the captions do not repeat them.",
             r->start, r->stop, r->step, rbs_figkit_mode_text(r->mode));
    rbs_pdfdoc_para_lead(&c->doc, "Sweep:", b, 9.5, 0);
    snprintf(b, sizeof b,
             "%u revolutions per speed, of which the first %u are discarded as transient%s; the remaining "
             "revolutions are sampled.",
             r->revolutions, r->transient,
             r->early_exit
                 ? " or fewer (doc/method.md §5): a period-1 transient ends once three successive Poincaré points "
                   "agree to 1e-9 of the clearance, and its kept window is that orbit, integrated once and repeated; "
                   "near the threshold, where it converges slowly, the period-1 orbit is found by shooting (Newton "
                   "on the stroboscopic map) and accepted only when stable and next to the current state; a "
                   "quasi-periodic or chaotic transient ends when two consecutive 50-revolution windows match, or "
                   "from revolution 200 on two consecutive 100-revolution windows (amplitude envelope and centre "
                   "within 2e-4 C, Poincaré radius and phase distributions within a Kolmogorov–Smirnov distance "
                   "of 0.2), and the matching windows count as the start of the kept window. Coast-down speeds "
                   "keep 50 revolutions; the first of them, the run-up's top speed again, starts on the attractor "
                   "the run-up ended on there and has no transient; the others may end on the run-up's attractor "
                   "at the same speed (from revolution 100, their last 50 revolutions within the distribution "
                   "tests and 1 % of its amplitudes)"
                 : " (no early exit)");
    rbs_pdfdoc_para_lead(&c->doc, "Transient:", b, 9.5, 0);
    for (int m = 0; m < 2; m++) {
        int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr || !mr->n_speeds)
            continue;
        size_t early = 0, shot = 0, reused = 0, longw = 0, on_ref = 0;
        unsigned lo = UINT_MAX, hi = 0;
        for (size_t i = 0; i < mr->n_speeds; i++) {
            const rbs_speed_result *sp = &mr->speeds[i];
            unsigned u = sp->transient_used;
            early += u < r->transient;
            shot += sp->shoot_nfev > 0;
            reused += sp->kept_reused > 0;
            longw += sp->settle_win > 50.0; /* NaN (files without the key) counts as none */
            lo = u < lo ? u : lo;
            hi = u > hi ? u : hi;
        }
        for (size_t i = 0; i < mr->n_coast; i++)
            on_ref += mr->coast[i].settle_ref > 0.0;
        size_t L = (size_t)snprintf(b, sizeof b,
                                    "the transient ended early at %zu of %zu speeds (%u to %u revolutions discarded); "
                                    "shooting was used at %zu, settled windows were reused at %zu (the long windows "
                                    "at %zu).",
                                    early, mr->n_speeds, lo, hi, shot, reused, longw);
        if (mr->n_coast && L < sizeof b)
            snprintf(b + L, sizeof b - L, " Coast-down: %zu of %zu speeds ended on the run-up's attractor.", on_ref,
                     mr->n_coast);
        char lead[48];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 10);
    }
    snprintf(b, sizeof b,
             "amplitude = half peak-to-peak over the kept window from dense output; Poincaré section stroboscopic "
             "at t = 2πk/Ω; spectra of Y1 and Y2 over the kept window, mean removed, Hann window, FFTW real-to-complex "
             "at %u samples per revolution, amplitude in clearance units, bins every %.4g order.",
             r->spectrum_spr, r->spectrum_order_step);
    rbs_pdfdoc_para_lead(&c->doc, "Analysis:", b, 9.5, 0);
    rbs_pdfdoc_para_lead(&c->doc, "Linear stability:",
              "Jacobian of the model at the static equilibrium per speed, eigenvalues with LAPACK: damped natural "
              "frequencies, log decrements δ = −2π Re λ / |Im λ|, and the threshold speed where the largest real "
              "part crosses zero.",
              9.5, 0);
    methods_classification(c);
    methods_convergence(c);
    methods_sensitivity(c);
    rbs_pdfdoc_gap(&c->doc, 4);
    unsigned long rv = M(c, RBS_METHOD_VP) ? M(c, RBS_METHOD_VP)->rhs_evals : 0,
                  rt = M(c, RBS_METHOD_TRAD) ? M(c, RBS_METHOD_TRAD)->rhs_evals : 0;
    snprintf(b, sizeof b, "right-hand-side evaluations: VP %lu, traditional %lu; sweeps %.2f s wall on %u thread(s)%s.",
             rv, rt, r->wall_seconds, r->threads, r->threads == 0 ? " (timings masked)" : "");
    rbs_pdfdoc_para_lead(&c->doc, "Cost:", b, 9.5, 0);
}

static void sec_warnings(rbs_report_ctx *c)
{
    size_t cap = 1 << 16;
    char *buf = malloc(cap);
    if (!buf) {
        rbs_pdfdoc_fail(&c->doc, RBS_ENOMEM, "out of memory");
        return;
    }
    size_t n = rbs_warnings_list(c->r, buf, cap);
    if (n == 0)
        rbs_pdfdoc_para(&c->doc, "No warnings.", 9.5);
    for (char *p = buf; *p && !c->doc.st;) {
        char *e = strchr(p, '\n');
        if (e)
            *e = '\0';
        rbs_pdfdoc_para_lead(&c->doc, "•", p, 9.5, 0);
        if (!e)
            break;
        p = e + 1;
    }
    free(buf);
}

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
    fnum(a, sizeof a, v, 1);
    snprintf(b, n, "%s%s rad/s%s(%.0f rpm)", prefix ? prefix : "", a, sep, v * RPM_PER_RADS);
}

/* A fraction as a percentage: "43.6 %", "−2.1 %" (signed: "+43.6 %"). */
static void fpct(char *b, size_t n, double f, int sign)
{
    char t[32];
    if (sign)
        fsigned(t, sizeof t, 100.0 * f, 1);
    else
        fnum(t, sizeof t, 100.0 * f, 1);
    if (!isfinite(f))
        snprintf(b, n, "—");
    else
        snprintf(b, n, "%s %%", t);
}

/* A table row whose cells may hold several lines ('\n'): one table row per line. */
static void row_lines(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *const *cells)
{
    char buf[8][256];
    const char *pos[8];
    int more = 1;
    for (int k = 0; k < t->ncol; k++)
        pos[k] = cells[k] ? cells[k] : "";
    rbs_pdfdoc_ensure(&c->doc, 3 * t->size * 1.35); /* keep short multi-line rows together */
    rbs_pdfdoc_hline(&c->doc, RBS_REPORT_MARGIN_L, RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W, c->doc.y - 1.5, 0.2);
    c->doc.y += 2;
    while (more && !c->doc.st) {
        more = 0;
        const char *line[8];
        for (int k = 0; k < t->ncol; k++) {
            const char *e = strchr(pos[k], '\n');
            size_t L = e ? (size_t)(e - pos[k]) : strlen(pos[k]);
            if (L >= sizeof buf[k])
                L = sizeof buf[k] - 1;
            memcpy(buf[k], pos[k], L);
            buf[k][L] = '\0';
            line[k] = buf[k];
            pos[k] = e ? e + 1 : pos[k] + strlen(pos[k]);
            if (e)
                more = 1;
        }
        rbs_pdfdoc_table_row(&c->doc, t, line);
    }
}

/* The method's verdict, NULL when it was not run or no verdict was given. */
static const rbs_criteria_result *CR(const rbs_report_ctx *c, int method)
{
    const rbs_method_result *m = M(c, method);
    return m && m->criteria.given ? &m->criteria : NULL;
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
        fnum(a, sizeof a, dl, 3);
        fnum(b, sizeof b, rq, 3);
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
        fnum(a, sizeof a, q, 3);
        fnum(b, sizeof b, s->max_amplitude_ratio, 2);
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
        fnum(a, sizeof a, ob->min_decrement, 3);
        fnum(b, sizeof b, rq, 3);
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
    if (method < 0 || method >= RBS_NMETHODS || !r->methods[method].present || !r->methods[method].criteria.given)
        return -1;
    crit_item it[RBS_NCRIT];
    int k = tightest(r, &r->methods[method].criteria, it);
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
    const rbs_criteria_result *v = CR(c, RBS_METHOD_VP), *t = CR(c, RBS_METHOD_TRAD);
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
            fsigned(dd, sizeof dd, (round(iv[key].val * q) - round(it[key].val * q)) / q, iv[key].dec);
            fnum(a1, sizeof a1, iv[key].val, iv[key].dec);
            fnum(a2, sizeof a2, it[key].val, it[key].dec);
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
    fnum(af, sizeof af, s->af_critically_damped, 2);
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
    fnum(a, sizeof a, k->af, 2);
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
    rbs_pdfdoc_text(&c->doc, c->doc.bold, 12, RBS_REPORT_MARGIN_L, c->doc.y, b);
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
    *t = (rbs_pdfdoc_table){.ncol = 8, .size = 7.5};
    static const char *const H[8] = {"criterion", "requirement", "VP value", "VP margin", "VP",
                                     "trad. value", "trad. margin", "trad."};
    static const double W[8] = {92, 82, 70, 56, 27, 70, 56, 28.89};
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
    table_begin(c, t, vcap);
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
            row_lines(c, t, cells);
        }
        if (nrow == 0) {
            char name[128];
            snprintf(name, sizeof name, "Separation margin,\ncritical (%s)",
                     src == RBS_SOURCE_LINEAR ? "linearised" : "nonlinear sweep");
            const char *cells[8] = {name, req, cv ? "none below\n1.25 × trip" : "", "", cv ? "PASS" : "",
                                    ct ? "none below\n1.25 × trip" : "", "", ct ? "PASS" : ""};
            row_lines(c, t, cells);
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
    fnum(rq, sizeof rq, r->criteria.min_log_decrement, 3);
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
        fnum(d, sizeof d, sc->min_log_decrement, 3);
        fspeed2(sp, sizeof sp, NULL, sc->at_speed, "\n");
        fnum(d1, sizeof d1, sc->ld_mcs, 3);
        fnum(d2, sizeof d2, sc->ld_trip, 3);
        mode_words(&sc->mode_min, mw, sizeof mw);
        snprintf(val[m], sizeof val[m], "δ = %s at\n%s\nMCS %s, trip %s\n%s", d, sp, d1, d2, mw);
        if (isfinite(sc->criterion_speed))
            snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "\n< %s from %.0f", rq, sc->criterion_speed);
        const double judged = rule == RBS_STAB_MCS ? sc->ld_mcs : rule == RBS_STAB_TRIP ? sc->ld_trip : sc->min_log_decrement;
        fsigned(mar[m], sizeof mar[m], judged - r->criteria.min_log_decrement, 3);
        res[m] = pass_word(!x->failed[RBS_CRIT_STABILITY]);
    }
    const char *cells[8] = {"Stability: smallest log\ndecrement (linearised\nmodel)", rqs, val[0],
                            mar[0], res[0], val[1], mar[1], res[1]};
    row_lines(c, t, cells);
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
    row_lines(c, t, qc);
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
        fnum(d, sizeof d, ob->min_decrement, 3);
        fspeed2(sp, sizeof sp, NULL, ob->at_speed, "\n");
        snprintf(val[m], sizeof val[m], "%s at\n%s\n|μ| = %.3f%s", d, sp, ob->mu_abs,
                 ob->resonance == RBS_RES_1_2 ? "\nnear 1:2 (period\ndoubling)" : ob->resonance == RBS_RES_1_1 ? "\nnear 1:1" : "");
        if (ob->resonance && ob->mode)
            snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), ",\nmode %d (%.0f rad/s)", ob->mode,
                     ob->mode_wd);
        if (ob->n_missing)
            snprintf(val[m] + strlen(val[m]), sizeof val[m] - strlen(val[m]), "\n%zu speeds without\nan orbit", ob->n_missing);
        fsigned(mar[m], sizeof mar[m], ob->min_decrement - r->criteria.min_orbit_decrement, 3);
        res[m] = pass_word(!x->failed[RBS_CRIT_ORBIT]);
    }
    const char *cells[8] = {"Synchronous orbit:\nsmallest decrement per\nwhirl cycle (Floquet)", rqs, val[0],
                            mar[0], res[0], val[1], mar[1], res[1]};
    row_lines(c, t, cells);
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
            const rbs_method_result *mr = M(c, m ? RBS_METHOD_TRAD : RBS_METHOD_VP);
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
        row_lines(c, t, cells);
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
        fnum(lim, sizeof lim, r->criteria.max_amplitude_ratio, 2);
        snprintf(rq, sizeof rq, "p-p / 2C ≤ %s\n(API 610)", lim);
        for (int m = 0; m < 2; m++) {
            const rbs_criteria_result *x = cr2[m];
            const double q = !x ? NAN : a ? x->amplitude.bearing_ratio : x->amplitude.seal_ratio;
            if (!crit_cells_begin(x, x && x->evaluated[crit] && isfinite(q), val[m], sizeof val[m], mar[m], &res[m]))
                continue;
            double um = a ? x->amplitude.bearing_um : x->amplitude.seal_um;
            double at = a ? x->amplitude.bearing_at : x->amplitude.seal_at;
            char qs[32], sp[64];
            fnum(qs, sizeof qs, q, 3);
            fspeed2(sp, sizeof sp, NULL, at, "\n");
            snprintf(val[m], sizeof val[m], "%s (%.0f µm)\nat %s", qs, um, sp);
            fsigned(mar[m], sizeof mar[m], r->criteria.max_amplitude_ratio - q, 3);
            if (x->amplitude.n_missing)
                snprintf(mar[m] + strlen(mar[m]), sizeof mar[m] - strlen(mar[m]), "\n%zu speeds\nmissing",
                         x->amplitude.n_missing);
            res[m] = pass_word(!x->failed[crit]);
        }
        const char *cells[8] = {a ? "Bearing amplitude\n(journal, p-p over\ndiametral clearance)"
                                  : "Seal amplitude (disk,\np-p over diametral\nclearance)",
                                rq, val[0], mar[0], res[0], val[1], mar[1], res[1]};
        row_lines(c, t, cells);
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
    row_lines(c, t, cells);
    rbs_pdfdoc_table_end(&c->doc);
    /* (the failed criteria are the verdict row's and the headline paragraph's: not listed a third time) */
}

static void sec_verdict(rbs_report_ctx *c)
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
            admin_line(r, b, sizeof b);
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
    const rbs_criteria_result *cv = CR(c, RBS_METHOD_VP), *ct = CR(c, RBS_METHOD_TRAD);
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
static void sec_floquet(rbs_report_ctx *c);

/* The bulk-flow seal model against the published measurements (rbs_bulkflow_cases; doc/validation.md):
 * measured, Childs short-seal, Black–Jenssen and the relative errors, per seal. Computed here from the
 * model (it does not depend on the run). */
static void sec_validation(rbs_report_ctx *c)
{
    rbs_pdfdoc_para(&c->doc,
                    "The bulk-flow seal model (doc/method.md §3.6) against measured plain annular seals, with the "
                    "published inputs only (Hirs' n0 = 0.079, m0 = −0.25; the measured inlet loss and swirl): leakage "
                    "from the pressure balance, coefficients of Childs' short-seal solution with inlet swirl and of "
                    "the Black–Jenssen finite-length correction. Every number is shown, including the misses.",
                    9.5);
    const rbs_bulkflow_case *cs;
    const size_t n = rbs_bulkflow_cases(&cs);
    static const char *const Q[6] = {"leakage Q [l/s]", "K [MN/m]", "k [MN/m]", "C [kN s/m]", "c [kN s/m]", "M [kg]"};
    static const double S[6] = {1e-3, 1e6, 1e6, 1e3, 1e3, 1.0};
    for (size_t i = 0; i < n; i++) {
        const rbs_bulkflow_case *k = &cs[i];
        rbs_bulkflow_leakage l;
        rbs_bulkflow_coeffs co[2];
        if (rbs_bulkflow_leakage_solve(&k->p, k->omega, &l, NULL) != RBS_OK ||
            rbs_bulkflow_coeffs_eval(&k->p, RBS_BULKFLOW_CHILDS, k->omega, &l, &co[0], NULL) != RBS_OK ||
            rbs_bulkflow_coeffs_eval(&k->p, RBS_BULKFLOW_BLACK_JENSSEN, k->omega, &l, &co[1], NULL) != RBS_OK)
            continue;
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_table t = {.ncol = 6, .size = 8.5};
        static const char *const H[6] = {"quantity", "measured", "Childs", "error", "Black–Jenssen", "error"};
        for (int q = 0; q < 6; q++) {
            t.head[q] = H[q];
            t.right[q] = q > 0;
            t.w[q] = q ? RBS_REPORT_TEXT_W * 0.15 : RBS_REPORT_TEXT_W * 0.25;
        }
        table_begin(c, &t, k->name);
        const double meas[6] = {k->Q, k->K, k->k, k->C, k->c, k->M};
        for (int q = 0; q < 6; q++) {
            if (!isfinite(meas[q]))
                continue;
            const double a = q == 0 ? l.Q : (double[]){0, co[0].K, co[0].k, co[0].C, co[0].c, co[0].M}[q];
            const double b = q == 0 ? l.Q : (double[]){0, co[1].K, co[1].k, co[1].C, co[1].c, co[1].M}[q];
            char v[5][32];
            snprintf(v[0], sizeof v[0], "%.4g", meas[q] / S[q]);
            snprintf(v[1], sizeof v[1], "%.4g", a / S[q]);
            snprintf(v[2], sizeof v[2], "%+.1f %%", 100.0 * (a / meas[q] - 1.0));
            snprintf(v[3], sizeof v[3], "%.4g", b / S[q]);
            snprintf(v[4], sizeof v[4], "%+.1f %%", 100.0 * (b / meas[q] - 1.0));
            const char *cells[6] = {Q[q], v[0], v[1], v[2], v[3], v[4]};
            rbs_pdfdoc_table_row(&c->doc, &t, cells);
        }
        rbs_pdfdoc_table_end(&c->doc);
    }
}

/* The sections after the title page: heading (with its outline entry), content, then the check of the
 * libharu calls naming the section. */
static const struct section {
    int id;
    const char *heading, *what;
    void (*write)(rbs_report_ctx *c);
} SECTIONS[] = {
    {RBS_SEC_VERDICT, "Design-review verdict", "the verdict page", sec_verdict},
    {RBS_SEC_SUMMARY, "Summary", "the summary", sec_summary},
    {RBS_SEC_EVENTS, "Events: rules and evidence", "the events section", sec_events},
    {RBS_SEC_REGRESSIONS, "Regressions against the baseline", "the regressions section", sec_regressions},
    {RBS_SEC_MODEL, "Model and parameters", "the model section", sec_model},
    {RBS_SEC_SAMPLES, "VP samples and response surfaces", "the samples section", sec_samples},
    {RBS_SEC_METHODS, "Methods", "the methods section", sec_methods},
    {RBS_SEC_WARNINGS, "Warnings", "the warnings section", sec_warnings},
    {RBS_SEC_VALIDATION, "Seal model validation", "the validation section", sec_validation},
    /* written right after the events section (same id): the located loss of synchronous stability */
    {RBS_SEC_EVENTS, "Located loss of synchronous stability (Floquet analysis)", "the Floquet section", sec_floquet},
};

void rbs_report_text_section(rbs_report_ctx *c, int section)
{
    if (section == RBS_SEC_TITLE) {
        sec_title(c);
        return;
    }
    for (size_t i = 0; i < sizeof SECTIONS / sizeof SECTIONS[0]; i++)
        if (SECTIONS[i].id == section) {
            heading(c, SECTIONS[i].heading, 1);
            SECTIONS[i].write(c);
            rbs_pdfdoc_check(&c->doc, SECTIONS[i].what);
        }
}

/* ------------------------------------------------------------------------------------------------ */
/* Synchronous stability loss: per method, the located loss of the period-1 orbit (Floquet analysis of
 * the continued branch) in the field's words — type, speed, critical multipliers, torus frequency
 * ratio against the sweep's sub-synchronous line, criticality, the coast-down return and hysteresis —
 * related to the linear threshold at the static equilibrium and the grid bifurcation point; absent
 * events with their reasons; speeds classified transient. */

static const char *floquet_type_phrase(int type)
{
    switch (type) {
    case RBS_BIF_NEIMARK_SACKER: return "Neimark–Sacker bifurcation (secondary Hopf: a complex pair of Floquet multipliers leaves the unit circle)";
    case RBS_BIF_PERIOD_DOUBLING: return "period-doubling bifurcation (a Floquet multiplier leaves the unit circle through −1)";
    case RBS_BIF_FOLD: return "fold (saddle-node) of the orbit (a Floquet multiplier leaves the unit circle through +1: a jump)";
    default: return "bifurcation of undetermined type";
    }
}

static void floquet_method_text(rbs_report_ctx *c, int method, char *b, size_t n)
{
    const rbs_method_result *m = M(c, method);
    const rbs_floquet_event *F = &m->floquet;
    size_t L = 0;
#define FQ_ADD(...)                                                                                                  \
    do {                                                                                                          \
        if (L < n)                                                                                                \
            L += (size_t)snprintf(b + L, n - L, __VA_ARGS__);                                                     \
    } while (0)
    if (!F->computed) {
        FQ_ADD("no Floquet analysis in these results (an independent sweep, or results written before it existed).");
        return;
    }
    double v = F->ev.value, thr = m->events[RBS_EV_STABILITY].value, grid = m->events[RBS_EV_BIFURCATION].value;
    if (!isfinite(v)) {
        FQ_ADD("no loss of synchronous stability located: %s.", F->ev.reason[0] ? F->ev.reason : "not found in the speed range");
    } else {
        char re[32], im[32];
        fnum(re, sizeof re, F->mu_re, 4);
        fnum(im, sizeof im, fabs(F->mu_im), 4);
        const char *crit = F->criticality == RBS_CRIT_SUPERCRITICAL ? "supercritical "
                           : F->criticality == RBS_CRIT_SUBCRITICAL  ? "subcritical "
                                                                     : "";
        FQ_ADD("the synchronous orbit loses stability in a %s%s at %.2f rad/s (located to %.2g rad/s; critical "
               "multipliers μ = %s ± %si, |μ| = %.6f).",
               crit, floquet_type_phrase(F->type), v, F->bracket, re, im, F->mu_abs);
        if (F->type == RBS_BIF_NEIMARK_SACKER) {
            FQ_ADD(" The emerging whirl is at %.3f× (arg μ / 2π)", F->ratio);
            if (isfinite(F->sweep_line_order))
                FQ_ADD("; the sweep sees %.3f× at %g rad/s just above.", F->sweep_line_order, F->sweep_line_speed);
            else
                FQ_ADD("; the sweep shows no sub-synchronous line just above.");
        } else if (F->type == RBS_BIF_PERIOD_DOUBLING)
            FQ_ADD(" The emerging motion is period-2 (a 0.5× line).");
        if (F->criticality == RBS_CRIT_SUPERCRITICAL)
            FQ_ADD(" Supercritical: the sub-synchronous amplitude grows from zero above the loss (fit of a² = α + β (Ω − Ωc) "
                   "on %u settled speeds: α = %.3g C², β = %.3g C²/(rad/s), jump share %.2f against ≈ 1 for a jump).",
                   F->crit_used, F->crit_alpha, F->crit_slope, F->crit_jump);
        else if (F->criticality == RBS_CRIT_SUBCRITICAL)
            FQ_ADD(" Subcritical: %s (fit of a² = α + β (Ω − Ωc) on %u settled speeds: jump share %.2f of the first "
                   "amplitude above) — the dangerous kind, a jump with hysteresis.",
                   F->hyst_status == RBS_HYST_BRACKET ? "a settled whirl on the coast-down coexists with the stable orbit below the loss"
                                                      : "the amplitude jumps at onset",
                   F->crit_used, F->crit_jump);
        else
            FQ_ADD(" Super- or subcritical could not be told from the sweep (criticality undetermined).");
        if (isfinite(F->fold_lo))
            FQ_ADD(" Soft, then folds: the small torus at %g rad/s jumps to a large whirl by %g rad/s.", F->fold_lo,
                   F->fold_hi);
        if (F->hyst_status == RBS_HYST_BRACKET) {
            FQ_ADD(" Hysteresis: going down, the coast-down regains period-1 between %g and %g rad/s (a width of %.1f to "
                   "%.1f rad/s below the loss; %u unsettled coast-down speed%s left out).",
                   F->regain_lo, F->regain_hi, v - F->regain_hi, v - F->regain_lo, F->hyst_excluded,
                   F->hyst_excluded == 1 ? "" : "s");
            /* issue 22: located between the grid speeds where the coast-down allows it (rbs_sweep_finish) */
            if (isfinite(F->return_lo))
                FQ_ADD(" Located between the grid speeds by %u coast-down run%s at bisection speeds: period-1 returns "
                       "between %.2f and %.2f rad/s (hysteresis %.1f to %.1f rad/s)%s%s.",
                       F->return_runs, F->return_runs == 1 ? "" : "s", F->return_lo, F->return_hi, v - F->return_hi,
                       v - F->return_lo, F->return_stop[0] ? "; stopped: " : "", F->return_stop);
        } else if (F->hyst_status == RBS_HYST_NONE || F->hyst_status == RBS_HYST_LOCATED) {
            FQ_ADD(" %s: the coast-down regains period-1 between %g and %g rad/s, the grid step that holds the "
                   "loss (%u unsettled coast-down speed%s left out).",
                   F->hyst_status == RBS_HYST_LOCATED ? "Hysteresis narrower than the grid step" : "No hysteresis",
                   F->regain_lo, F->regain_hi, F->hyst_excluded, F->hyst_excluded == 1 ? "" : "s");
            /* issue 22: located inside that step; a return below the loss is a hysteresis narrower than the grid */
            if (isfinite(F->return_lo))
                FQ_ADD(" Located between the grid speeds by %u coast-down run%s at bisection speeds: period-1 returns "
                       "between %.2f and %.2f rad/s%s%s%s.",
                       F->return_runs, F->return_runs == 1 ? "" : "s", F->return_lo, F->return_hi,
                       F->return_hi < v ? ", below the loss: a hysteresis narrower than the grid step" : "",
                       F->return_stop[0] ? "; stopped: " : "", F->return_stop);
        } else
            FQ_ADD(" Hysteresis not determined: %s.", F->hysteresis_reason[0] ? F->hysteresis_reason : "not computed");
        if (isfinite(thr)) {
            char d[32];
            fsigned(d, sizeof d, v - thr, 1);
            FQ_ADD(" The linear stability threshold at the static equilibrium (eigenvalues of the model linearised "
                   "there, a linear estimate that ignores the unbalance orbit) is %.1f rad/s: the located loss of synchronous stability differs "
                   "by %s rad/s (%.1f %%).",
                   thr, d, 100.0 * (v - thr) / thr);
        } else
            FQ_ADD(" The linear estimate at the static equilibrium finds no threshold in the range (%s).",
                   m->events[RBS_EV_STABILITY].reason[0] ? m->events[RBS_EV_STABILITY].reason : "not found");
        if (isfinite(grid)) {
            char d[32];
            fsigned(d, sizeof d, grid - v, 1);
            FQ_ADD(" The bifurcation point (the first grid speed whose Poincaré spread exceeds 1e-3 C) is %g rad/s (%s rad/s from the located loss of synchronous stability).",
                   grid, d);
        }
        for (size_t k = 1; k < F->n_crossings && k < RBS_FLOQ_MAX_CROSSINGS; k++)
            FQ_ADD(" Further crossing: the orbit %s stability at %.2f rad/s (%s, arg μ / 2π %.3f).",
                   F->crossings[k].direction < 0 ? "regains" : "loses", F->crossings[k].speed,
                   rbs_names_name(RBS_NAMES_BIF, F->crossings[k].type), F->crossings[k].ratio);
    }
    if (F->orbits && isfinite(F->max_residual))
        FQ_ADD(" Newton: orbits at %u speeds (%u failed), at most %u iterations, residual at most %.2g.", F->orbits,
               F->failures, F->max_iterations, F->max_residual);
    else if (F->orbits) /* never "nan" in a report */
        FQ_ADD(" Newton: orbits at %u speeds (%u failed), at most %u iterations, residual not finite.", F->orbits,
               F->failures, F->max_iterations);
    else
        FQ_ADD(" Newton: no period-1 orbit was computed (%u failed).", F->failures);
    size_t nt = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        nt += m->speeds[i].motion == RBS_MOTION_TRANSIENT;
    if (nt) {
        FQ_ADD(" %zu speed%s classified transient (Poincaré spread still growing through the kept window while max "
               "|μ| is within 1e-3 of 1):",
               nt, nt == 1 ? "" : "s");
        for (size_t i = 0, k = 0; i < m->n_speeds && k < 12; i++)
            if (m->speeds[i].motion == RBS_MOTION_TRANSIENT)
                FQ_ADD("%s %g", k++ ? "," : "", m->speeds[i].speed);
        FQ_ADD(" rad/s.");
    }
    /* issue 22: the largest Lyapunov exponent of the quasi-periodic and chaotic speeds */
    size_t nl = 0, nc = 0, imax = 0;
    for (size_t i = 0; i < m->n_speeds; i++)
        if (isfinite(m->speeds[i].lyap)) {
            if (!nl || m->speeds[i].lyap > m->speeds[imax].lyap)
                imax = i;
            nl++;
            nc += m->speeds[i].motion == RBS_MOTION_CHAOTIC;
        }
    if (nl) {
        const rbs_speed_result *sm = &m->speeds[imax];
        /* "unsettled": a settled torus keeps its label without an exponent (Methods, motion classes) */
        FQ_ADD(" Largest Lyapunov exponent (variational equations, over %d revolutions after %d to align, "
               "%u × as many for a chaotic candidate, error from %d blocks) at the %zu unsettled quasi-periodic or "
               "chaotic speeds: at most %.4f ± %.4f per revolution (%g rad/s, averaged over %.0f); %zu chaotic "
               "(positive beyond %.0f errors and above %.3f), the others quasi-periodic.",
               RBS_LYAP_REVS, RBS_LYAP_ALIGN, RBS_LYAP_CONFIRM, RBS_LYAP_BLOCKS, nl, sm->lyap, sm->lyap_se, sm->speed,
               sm->lyap_revs, nc, RBS_LYAP_SIGMAS, RBS_LYAP_FLOOR);
    }
#undef FQ_ADD
}

static void sec_floquet(rbs_report_ctx *c)
{
    char b[3000];
    rbs_pdfdoc_para(&c->doc,
                    "The period-1 (synchronous) orbit is found at every speed by Newton shooting on the stroboscopic "
                    "map, continued from the previous speed; its Floquet multipliers μ are the eigenvalues of the "
                    "monodromy matrix. The orbit is stable while every |μ| < 1; the loss is located where max |μ| = 1 "
                    "between grid speeds.",
                    9.5);
    for (int k = 0; k < 2; k++) {
        int method = k ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        if (!M(c, method))
            continue;
        floquet_method_text(c, method, b, sizeof b);
        char lead[32];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9.5, 0);
    }
    const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
    if (v && t && isfinite(v->floquet.ev.value) && isfinite(t->floquet.ev.value)) {
        char d[32];
        fsigned(d, sizeof d, v->floquet.ev.value - t->floquet.ev.value, 2);
        snprintf(b, sizeof b, "the VP model moves the located loss of synchronous stability by %s rad/s (%.2f against %.2f rad/s).",
                 d, v->floquet.ev.value, t->floquet.ev.value);
        rbs_pdfdoc_para_lead(&c->doc, "VP − traditional:", b, 9.5, 0);
    }
}
