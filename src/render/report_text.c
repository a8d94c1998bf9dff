/* report_text.c — the sections of the PDF report (rbs/report_text.h): the outline entries, the helpers the
 * section files share (numbered tables, numbers with a real minus sign and "—" for absent values, the
 * method and event accessors, multi-line table rows), the title page, the warnings and the table of
 * sections that rbs_report_text_section walks. The sections themselves: report_text_summary.c (summary,
 * events, regressions), report_text_model.c (model and parameters, VP samples), report_text_methods.c
 * (methods, seal model validation, the Floquet section), report_text_verdict.c (the design-review verdict).
 *
 * Method: each section writes at the cursor of the shared document layer (rbs/pdfdoc.h); numbers are
 * printed with a real minus sign, "—" for absent values and Unicode superscripts for powers of ten.
 * The warnings are core's (rbs/warnings.h). References: the paper (Machines 2022, 10, 1238) Table 2;
 * rbs/analysis.h for the event rules printed. */
#include "rbs/report_text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "rbs/figkit.h"
#include "rbs/version.h"
#include "rbs/warnings.h"

#include "report_text_priv.h"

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

/* A numbered table ("Table n." before its caption). */
void rbs_rt_table_begin(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *caption)
{
    char lead[32] = "";
    if (caption)
        snprintf(lead, sizeof lead, "Table %d.", ++c->tab_no);
    rbs_pdfdoc_table_begin(&c->doc, t, lead, caption);
}

void rbs_rt_fnum(char *b, size_t n, double v, int dec)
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

void rbs_rt_fsigned(char *b, size_t n, double v, int dec)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else if (v > 0) {
        char t[64];
        snprintf(t, sizeof t, "%.*f", dec, v);
        snprintf(b, n, "+%s", t);
    } else
        rbs_rt_fnum(b, n, v, dec);
}

const rbs_method_result *rbs_rt_method(const rbs_report_ctx *c, int method)
{
    return rbs_results_method(c->r, method);
}

double rbs_rt_ev(const rbs_report_ctx *c, int method, int e)
{
    const rbs_method_result *m = rbs_rt_method(c, method);
    return m ? m->events[e].value : NAN;
}

const char *const rbs_rt_event_name[RBS_NEVENTS] = {"First critical speed", "Bifurcation point (loss of period-1)",
                                                    "Oil-film instability (oil whirl)", "Linear stability threshold"};
const char *const rbs_rt_event_lower[RBS_NEVENTS] = {"first critical speed", "bifurcation point",
                                                     "oil-film instability", "linear stability threshold"};

/* v in the report's short exponent form with at most sig significant digits: 1e-3, 1.5e-6, 2e4. */
const char *rbs_rt_e_text(char *b, size_t n, double v, int sig)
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

/* The samples' provenance note without a leading "STAND-IN, NOT CFD." (the report prints that itself). */
const char *rbs_rt_note_tail(const rbs_results *r)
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

/* A table row whose cells may hold several lines ('\n'): one table row per line. */
void rbs_rt_row_lines(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *const *cells)
{
    char buf[8][256], seg[1024];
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
            /* the rest of this '\n'-separated line, wrapped to the cell (issue 23: no text outside its box) */
            const char *e = strchr(pos[k], '\n');
            size_t S = e ? (size_t)(e - pos[k]) : strlen(pos[k]);
            if (S >= sizeof seg)
                S = sizeof seg - 1;
            memcpy(seg, pos[k], S);
            seg[S] = '\0';
            const char *next = seg + S;
            size_t L = S ? rbs_pdfdoc_table_wrap(&c->doc, t, seg, t->w[k] - 6, &next) : 0;
            if (L >= sizeof buf[k])
                L = sizeof buf[k] - 1;
            memcpy(buf[k], seg, L);
            buf[k][L] = '\0';
            line[k] = buf[k];
            const size_t used = (size_t)(next - seg);
            if (used < S)
                pos[k] += used; /* the line goes on in the next row */
            else
                pos[k] = e ? e + 1 : pos[k] + strlen(pos[k]);
            if (*pos[k] || (used < S))
                more = 1;
        }
        rbs_pdfdoc_table_row(&c->doc, t, line);
    }
}

/* The method's verdict, NULL when it was not run or no verdict was given. */
const rbs_criteria_result *rbs_rt_criteria(const rbs_report_ctx *c, int method)
{
    const rbs_method_result *m = rbs_rt_method(c, method);
    return m && m->criteria.given ? &m->criteria : NULL;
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

void rbs_rt_admin_line(const rbs_results *r, char *buf, size_t n)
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
                 rbs_rt_note_tail(r)[0] ? rbs_rt_note_tail(r) : "(no provenance note in the samples file)");
        rbs_pdfdoc_para_lead(&c->doc, "Notice:", b, 9.5, 0);
        rbs_pdfdoc_gap(&c->doc, 4);
    }
    rbs_pdfdoc_para_lead(&c->doc, "Note:",
              "the rotor and bearing values of the shipped variants are engineering choices for a 37–39 kg pump "
              "rotor on plain short journal bearings; the paper publishes none (doc/method.md §10).",
              9.5, 0);
    rbs_pdfdoc_check(&c->doc, "the title page");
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

/* The sections after the title page: heading (with its outline entry), content, then the check of the
 * libharu calls naming the section. */
static const struct section {
    int id;
    const char *heading, *what;
    void (*write)(rbs_report_ctx *c);
} SECTIONS[] = {
    {RBS_SEC_VERDICT, "Design-review verdict", "the verdict page", rbs_rt_sec_verdict},
    {RBS_SEC_SUMMARY, "Summary", "the summary", rbs_rt_sec_summary},
    {RBS_SEC_EVENTS, "Events: rules and evidence", "the events section", rbs_rt_sec_events},
    {RBS_SEC_REGRESSIONS, "Regressions against the baseline", "the regressions section", rbs_rt_sec_regressions},
    {RBS_SEC_MODEL, "Model and parameters", "the model section", rbs_rt_sec_model},
    {RBS_SEC_SAMPLES, "VP samples and response surfaces", "the samples section", rbs_rt_sec_samples},
    {RBS_SEC_METHODS, "Methods", "the methods section", rbs_rt_sec_methods},
    {RBS_SEC_WARNINGS, "Warnings", "the warnings section", sec_warnings},
    {RBS_SEC_VALIDATION, "Seal model validation", "the validation section", rbs_rt_sec_validation},
    /* written right after the events section (same id): the located loss of synchronous stability */
    {RBS_SEC_EVENTS, "Located loss of synchronous stability (Floquet analysis)", "the Floquet section", rbs_rt_sec_floquet},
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
