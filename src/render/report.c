/* report.c — the PDF comparison report (rbs/report.h) with libharu: the template-driven layout.
 *
 * Purpose: one A4 document per variant that a design review can read the three events of both seal
 * models off, with every figure needed to defend them. The template (rbs/template.h) chooses which
 * sections (src/render/report_text.c) and figures appear and in which order.
 *
 * Method
 *   - Layout: the document layer (rbs/pdfdoc.h) runs a cursor down the page (margins 20 mm, text width
 *     170 mm); a section that follows a figure starts on a new page; page numbers and the footer are
 *     written after the last page, when the count is known (libharu keeps every page's content stream
 *     open until saving).
 *   - Figures: vector graphics. Each figure is laid out at its design size (the 170 mm text width) and
 *     drawn by its family into a recording canvas (rbs/canvas.h) — all figures concurrently before the
 *     layout (OpenMP; libharu is not thread-safe) — which is replayed into its place on the page in
 *     document order (the same bytes whatever the number of threads), with one uniform scale when it is placed smaller (figure and caption would not fit a page): paths,
 *     real PDF text in the document's embedded DejaVu fonts (shared with the body text through one font
 *     cache), and only heat maps and dense point clouds as image layers under the vector axes. Each
 *     figure gets an outline entry under "Figures".
 *   - Reproducibility: the dates come from SOURCE_DATE_EPOCH when set; everything else is a function of
 *     the results and the template.
 *   - Omissions: a template figure item that stands for no figure of these results is stated where
 *     it would have been, with the reason read off the results (no spectra, no histories, method not
 *     run, ...); a template that would draw nothing at all is an error naming its file:line.
 *   - Too few speeds with results (rbs_warnings_conclusive): the report is built from a view of the
 *     results whose events are absent ("not stated: ...") and whose verdict is not given, so no section,
 *     caption or figure marker states an event or an agreement drawn from failed speeds.
 *   - Interruption: the caller's stop flag (rbs_report_extra.cancel) is read between items, between
 *     figures and before saving; a set flag ends the build with RBS_EINTR and no document.
 *   - Output: the document is saved into memory, then written atomically (temporary file + fsync +
 *     rename).
 *
 * References: libharu 2.3 API. */
#include "rbs/report.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/captions.h"
#include "rbs/canvas.h"
#include "rbs/figkit.h"
#include "rbs/figures.h"
#include "rbs/rbf.h"
#include "rbs/sim.h"
#include "rbs/report_text.h"
#include "rbs/version.h"
#include "rbs/warnings.h"

#define MAX_FIGS 256

/* 1 (and the document's status RBS_EINTR) when the caller's stop flag is set. */
static int cancelled(rbs_report_ctx *c)
{
    if (c->doc.st == RBS_OK && c->x && c->x->cancel && *c->x->cancel)
        rbs_pdfdoc_fail(&c->doc, RBS_EINTR, "interrupted while rendering the report");
    return c->doc.st == RBS_EINTR;
}

/* Why the figure name stands for no figure of r, read off the data (rbs/report.h). */
void rbs_report_omission_reason(const rbs_results *r, const char *name, char *buf, size_t len)
{
    int only = -1;
    if (strstr(name, "-traditional"))
        only = RBS_METHOD_TRAD;
    else if (strstr(name, "-vp"))
        only = RBS_METHOD_VP;
    size_t n_speeds = 0, n_ok = 0, n_hist = 0, n_present = 0;
    for (int m = 0; m < RBS_NMETHODS; m++) {
        const rbs_method_result *mr = rbs_figkit_method(r, m);
        if (!mr || (only >= 0 && m != only))
            continue;
        n_present++;
        n_speeds += mr->n_speeds;
        n_hist += mr->n_hist;
        for (size_t i = 0; i < mr->n_speeds; i++)
            n_ok += mr->speeds[i].outcome == RBS_OUTCOME_OK;
    }
    if (only >= 0 && !n_present) {
        snprintf(buf, len, "the %s method was not run", rbs_figkit_method_label(only));
        return;
    }
    if (!n_present) {
        snprintf(buf, len, "the results hold no method's sweep");
        return;
    }
    const char *why_none = n_ok == 0 ? " (no speed of the sweep ended ok; only those store it)" : "";
    if (!strncmp(name, "surfaces", 8))
        snprintf(buf, len, "the results have no RBF samples (at least %d needed)", RBS_RBF_MIN_POINTS);
    else if (!strncmp(name, "campbell", 8))
        snprintf(buf, len, "the results have no linear stability modes");
    else if (!n_speeds)
        snprintf(buf, len, "the results have no swept speeds");
    else if (!strncmp(name, "cascade", 7) || !strncmp(name, "spectrum-map", 12))
        snprintf(buf, len, "the results have no spectra%s", n_ok == 0 ? why_none : " (none stored in the results file)");
    else if (!strncmp(name, "speed", 5))
        snprintf(buf, len, "the results store no time history %s%s",
                 n_hist ? "at that speed" : "of any speed", n_hist ? "" : why_none);
    else
        snprintf(buf, len, "the results hold no data it draws%s", why_none);
}

/* The statement of an omitted figure item at the cursor. */
static void place_omission(rbs_report_ctx *c, const rbs_template_item *it)
{
    rbs_pdfdoc *d = &c->doc;
    char why[300], lead[100];
    rbs_report_omission_reason(c->r, it->name, why, sizeof why);
    snprintf(lead, sizeof lead, "Figure %s omitted:", it->name);
    strncat(why, ".", sizeof why - strlen(why) - 1);
    rbs_pdfdoc_ensure(d, 30);
    if (d->y > RBS_REPORT_MARGIN_T + 1)
        rbs_pdfdoc_gap(d, 6);
    rbs_pdfdoc_para_lead(d, lead, why, 9, 0);
    rbs_pdfdoc_check(d, "a figure omission");
}

/* The size [pt] figure f is placed at (w x h: smaller than its design size at the text width when figure
 * and caption would not fit a page), its caption (cap, n bytes) and that caption's estimated height. */
static void figure_box(const rbs_report_ctx *c, const rbs_figure *f, double *w, double *h, char *cap, size_t n,
                       double *cap_h)
{
    const rbs_pdfdoc *d = &c->doc;
    *w = RBS_REPORT_TEXT_W;
    *h = rbs_figure_height(c->r, f, *w);
    rbs_captions_figure(c->r, f, cap, n);
    /* estimate caption height: characters per line at 8.5 pt */
    double cap_lines = ceil((double)strlen(cap) * 4.6 / RBS_REPORT_TEXT_W) + 1;
    *cap_h = cap_lines * 8.5 * 1.32;
    double avail = d->bottom - RBS_REPORT_MARGIN_T;
    if (*h + *cap_h + 8 > avail) {
        double s = (avail - *cap_h - 8) / *h;
        *w *= s;
        *h *= s;
    }
}

/* A figure drawn into a recording canvas (rbs/canvas.h) at its placed size w x h, designed at the text
 * width and scaled uniformly into it: RBS_OK and *out, or the status with the message in err. Reads the
 * results only, so figures can be recorded on several threads at once. */
static int record_figure(const rbs_report_ctx *c, const rbs_figure *f, double w, double h, rbs_canvas **out,
                         rbs_error *err)
{
    double W = RBS_REPORT_TEXT_W, H = rbs_figure_height(c->r, f, W);
    rbs_canvas *cv = NULL;
    int st = rbs_canvas_new_record(w, h, &cv, err);
    if (st == RBS_OK) {
        if (fabs(w - W) > 1e-9 || fabs(h - H) > 1e-9)
            rbs_canvas_scale(cv, w / W, h / H);
        st = rbs_figure_draw(cv, 0, 0, W, H, c->r, f, err);
        if (st == RBS_OK)
            st = rbs_canvas_status(cv, err);
    }
    if (st != RBS_OK) {
        rbs_canvas_free(cv);
        cv = NULL;
    }
    *out = cv;
    return st;
}

/* A figure's recording made ahead of the layout (record_figures), or its failure. */
typedef struct fig_rec {
    rbs_canvas *cv; /* NULL: not recorded (failed, or interrupted) */
    double w, h;    /* the size it was recorded at */
    int st;
    rbs_error err;
} fig_rec;

/* Scale and place figure f at the cursor (a new page when it does not fit), with its outline entry and
 * its numbered caption; its drawing is the recording fr when made at the size placed (drawn here
 * otherwise). */
static void place_figure(rbs_report_ctx *c, const rbs_figure *f, const fig_rec *fr)
{
    rbs_pdfdoc *d = &c->doc;
    if (d->st)
        return;
    double w, h, cap_h;
    char cap[4096], lead[32];
    figure_box(c, f, &w, &h, cap, sizeof cap, &cap_h);
    snprintf(lead, sizeof lead, "Figure %d.", c->fig_no + 1);
    if (c->t->figures_per_page || !d->page || d->y + h + cap_h + 8 > d->bottom)
        rbs_pdfdoc_new_page(d);
    else if (d->y > RBS_REPORT_MARGIN_T + 1)
        rbs_pdfdoc_gap(d, 8);
    c->fig_no++;
    if (!c->fig_parent) {
        rbs_report_text_outline(c, NULL, "Figures", 0, &c->fig_parent);
        if (d->st)
            return;
        if (c->fig_parent)
            HPDF_Outline_SetOpened(c->fig_parent, HPDF_FALSE);
    }
    char ot[260];
    snprintf(ot, sizeof ot, "Figure %d: %s", c->fig_no, f->title);
    rbs_report_text_outline(c, c->fig_parent, ot, 1, NULL);
    /* the figure is designed at the text width and drawn as vector graphics with one uniform scale into
     * its placed rectangle (smaller when figure and caption would not fit a page): its recording replayed
     * here, in document order */
    double x = RBS_REPORT_MARGIN_L + (RBS_REPORT_TEXT_W - w) / 2;
    rbs_error e2;
    rbs_error_clear(&e2);
    rbs_canvas *own = NULL;
    const rbs_canvas *cv = fr ? fr->cv : NULL;
    int st = fr && !fr->cv ? fr->st : RBS_OK;
    if (st != RBS_OK)
        e2 = fr->err;
    else if (!cv || fr->w != w || fr->h != h) { /* not recorded ahead (or at another size): now */
        st = record_figure(c, f, w, h, &own, &e2);
        cv = own;
    }
    if (st == RBS_OK)
        st = rbs_canvas_replay(cv, d->pdf, d->page, d->fonts, x, d->page_h - d->y - h, &e2);
    rbs_canvas_free(own);
    if (st != RBS_OK) {
        d->st = rbs_error_set(d->err, st, "figure %s: %s", f->id, e2.msg);
        return;
    }
    if (rbs_pdfdoc_check(d, "a figure"))
        return;
    d->y += h + 5;
    rbs_pdfdoc_para_lead(d, lead, cap, 8.5, 0);
    if (c->info)
        c->info->n_figures++;
    rbs_pdfdoc_check(d, "a figure");
}

/* Footer and "page i of n" on every page. */
static void footers(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    for (size_t i = 0; i < d->npages && !d->st; i++) {
        d->page = d->pages[i];
        char l[300], rgt[64];
        snprintf(l, sizeof l, "rbsreport %s — %s — %s", RBS_VERSION, c->r->variant_name, c->t->name);
        snprintf(rgt, sizeof rgt, "page %zu of %zu", i + 1, d->npages);
        rbs_pdfdoc_rgb(d, 0.35, 0.35, 0.35);
        double yb = RBS_REPORT_PAGE_H - 34;
        rbs_pdfdoc_text(d, d->font, 7.5, RBS_REPORT_MARGIN_L, yb, l);
        rbs_pdfdoc_text_right(d, d->font, 7.5, RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W, yb, rgt);
        rbs_pdfdoc_rgb(d, 0, 0, 0);
    }
    rbs_pdfdoc_check(d, "page numbers");
}

/* Expand the template's figure items against the data (unknown names are errors before any work):
 * the figures of item i are figs[first[i] .. first[i + 1]). A template whose every item is a figure
 * that these results cannot draw is an error (the first such item is named). */
static int expand_figures(const rbs_results *r, const rbs_template *t, rbs_figure *figs, size_t *first,
                          rbs_error *err)
{
    size_t nf = 0;
    for (size_t i = 0; i < t->n; i++) {
        first[i] = nf;
        if (t->items[i].type != RBS_TMPL_FIGURE)
            continue;
        int st = rbs_figures_expand(r, t->items[i].name, figs, MAX_FIGS, &nf, err);
        if (st != RBS_OK)
            return rbs_error_prefix(err, "%s:%d", t->path, t->items[i].line);
    }
    first[t->n] = nf;
    if (nf > 0)
        return RBS_OK;
    for (size_t i = 0; i < t->n; i++)
        if (t->items[i].type != RBS_TMPL_FIGURE)
            return RBS_OK; /* sections: the omissions are stated beside them */
    for (size_t i = 0; i < t->n; i++) {
        char why[300];
        rbs_report_omission_reason(r, t->items[i].name, why, sizeof why);
        return rbs_error_set(err, RBS_EINVAL,
                             "%s:%d: figure \"%s\" cannot be drawn: %s; the template has nothing else to draw, "
                             "so no report was written",
                             t->path, t->items[i].line, t->items[i].name, why);
    }
    return RBS_OK;
}

/* Document set-up: the A4 page and cursor, page mode, dates and the document info. */
static int open_document(rbs_report_ctx *c, rbs_error *err)
{
    int st = rbs_pdfdoc_open(&c->doc, 1, err);
    if (st != RBS_OK)
        return st;
    rbs_pdfdoc *d = &c->doc;
    d->page_w = RBS_REPORT_PAGE_W;
    d->page_h = RBS_REPORT_PAGE_H;
    d->margin_l = RBS_REPORT_MARGIN_L;
    d->margin_t = RBS_REPORT_MARGIN_T;
    d->bottom = RBS_REPORT_PAGE_H - RBS_REPORT_MARGIN_B;
    d->text_w = RBS_REPORT_TEXT_W;
    HPDF_SetPageMode(d->pdf, HPDF_PAGE_MODE_USE_OUTLINE);
    rbs_pdfdoc_dates(d, c->date, sizeof c->date);
    const rbs_results *r = c->r;
    const rbs_template *t = c->t;
    char title[400], subject[300], kw[300], creator[64];
    snprintf(title, sizeof title, "%s — %s", r->variant_name, t->title[0] ? t->title : "rbsreport report");
    snprintf(subject, sizeof subject, "Rotor-bearing-seal dynamics of %s: VP vs traditional seal model", r->variant_name);
    snprintf(kw, sizeof kw, "rotordynamics, annular seal, oil whirl, bifurcation, cascade, %s, %s", r->variant_name, t->name);
    snprintf(creator, sizeof creator, "rbsreport %s", RBS_VERSION);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_TITLE, title);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_SUBJECT, subject);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_KEYWORDS, kw);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_CREATOR, creator);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_AUTHOR, creator);
    return rbs_pdfdoc_check(d, "the document info");
}

/* Records figures figs[0 .. nf) into fr[] concurrently (OpenMP, rbs_report_extra.threads or the OpenMP
 * default; dynamic schedule, each figure on one thread with its own canvas and pango objects): the drawing
 * reads the results only, libharu is not touched. Stops starting figures when the stop flag is set. */
static void record_figures(const rbs_report_ctx *c, const rbs_figure *figs, size_t nf, fig_rec *fr)
{
    int nt = c->x && c->x->threads ? (int)c->x->threads : omp_get_max_threads();
    if (nt > (int)nf)
        nt = nf > 0 ? (int)nf : 1;
    volatile const int *stop = c->x ? c->x->cancel : NULL;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (size_t k = 0; k < nf; k++) {
        if (stop && *stop)
            continue; /* lay_out sees the flag too */
        char cap[4096];
        double cap_h;
        figure_box(c, &figs[k], &fr[k].w, &fr[k].h, cap, sizeof cap, &cap_h);
        rbs_error_clear(&fr[k].err);
        fr[k].st = record_figure(c, &figs[k], fr[k].w, fr[k].h, &fr[k].cv, &fr[k].err);
    }
}

/* The template's items in order: figures placed, sections written. */
static void lay_out(rbs_report_ctx *c, const rbs_figure *figs, const size_t *first)
{
    const rbs_template *t = c->t;
    size_t nf = first[t->n];
    fig_rec *fr = nf ? calloc(nf, sizeof *fr) : NULL;
    if (fr)
        record_figures(c, figs, nf, fr); /* else each figure is drawn when placed */
    for (size_t i = 0; i < t->n && !cancelled(c) && c->doc.st == RBS_OK; i++) {
        const rbs_template_item *it = &t->items[i];
        if (it->type == RBS_TMPL_FIGURE) {
            if (first[i] == first[i + 1])
                place_omission(c, it);
            for (size_t k = first[i]; k < first[i + 1] && !cancelled(c) && c->doc.st == RBS_OK; k++)
                place_figure(c, &figs[k], fr ? &fr[k] : NULL);
            continue;
        }
        /* sections after a figure start on a new page (the next ensure opens it) */
        if (it->section != RBS_SEC_TITLE && i > 0 && t->items[i - 1].type == RBS_TMPL_FIGURE)
            c->doc.y = RBS_REPORT_PAGE_H;
        rbs_report_text_section(c, it->section);
        if (it->section == RBS_SEC_TITLE)
            c->doc.y = RBS_REPORT_PAGE_H; /* nothing else on the title page */
    }
    if (c->doc.st == RBS_OK && c->doc.npages == 0)
        rbs_pdfdoc_new_page(&c->doc);
    if (!cancelled(c) && c->doc.st == RBS_OK)
        footers(c);
    if (!cancelled(c) && c->doc.st == RBS_OK) { /* the deflating of the save, on the figures' threads */
        rbs_error e;
        if (rbs_canvas_precompress(c->doc.pdf, c->doc.pages, c->doc.npages, c->x ? c->x->threads : 0, &e) != RBS_OK)
            rbs_pdfdoc_fail(&c->doc, e.status, e.msg);
    }
    for (size_t k = 0; fr && k < nf; k++)
        rbs_canvas_free(fr[k].cv);
    free(fr);
}

/* A shallow copy of r (the arrays shared, never freed through it) with every event absent and no
 * verdict, for results from which no conclusion can be drawn; NULL when out of memory. */
static rbs_results *inconclusive_view(const rbs_results *r)
{
    rbs_results *v = malloc(sizeof *v);
    if (!v)
        return NULL;
    *v = *r;
    size_t ok = 0, all = 0;
    rbs_warnings_conclusive(r, NULL, 0, &ok, &all);
    for (int m = 0; m < RBS_NMETHODS; m++) {
        rbs_method_result *mr = &v->methods[m];
        for (int e = 0; e < RBS_NEVENTS; e++) {
            mr->events[e].value = NAN;
            mr->events[e].evidence[0] = '\0';
            snprintf(mr->events[e].reason, sizeof mr->events[e].reason,
                     "not stated: only %zu of %zu speeds produced results, too few for a conclusion", ok, all);
        }
        mr->linear_critical = NAN;
        mr->criteria.given = 0;
    }
    snprintf(v->verdict_reason, sizeof v->verdict_reason,
             "no conclusion can be drawn: only %zu of %zu speeds produced results", ok, all);
    return v;
}

int rbs_report_build(const rbs_results *r, const rbs_template *t, const rbs_report_extra *extra, unsigned char **out,
                     size_t *len, rbs_report_info *info, rbs_error *err)
{
    if (!r || !t || !out || !len)
        return rbs_error_set(err, RBS_EINVAL, "rbs_report_build: bad argument");
    *out = NULL;
    *len = 0;
    if (info)
        memset(info, 0, sizeof *info);
    rbs_figure *figs = calloc(MAX_FIGS, sizeof *figs);
    size_t *first = calloc(RBS_TMPL_MAX_ITEMS + 1, sizeof *first);
    rbs_report_ctx *c = calloc(1, sizeof *c);
    rbs_results *view = NULL;
    if (!rbs_warnings_conclusive(r, NULL, 0, NULL, NULL) && (view = inconclusive_view(r)) != NULL)
        r = view;
    int st = figs && first && c && (view || rbs_warnings_conclusive(r, NULL, 0, NULL, NULL))
                 ? RBS_OK
                 : rbs_error_set(err, RBS_ENOMEM, "out of memory");
    if (st == RBS_OK)
        st = expand_figures(r, t, figs, first, err);
    if (st == RBS_OK) {
        c->r = r;
        c->x = extra;
        c->t = t;
        c->info = info;
        st = open_document(c, err);
        if (st == RBS_OK) {
            lay_out(c, figs, first);
            st = rbs_pdfdoc_save(&c->doc, out, len);
            if (st == RBS_OK && cancelled(c)) {
                st = rbs_error_set(err, RBS_EINTR, "interrupted while rendering the report");
                free(*out);
                *out = NULL;
                *len = 0;
            }
        }
        if (info && st == RBS_OK)
            info->pages = c->doc.npages;
        rbs_pdfdoc_close(&c->doc);
    }
    free(figs);
    free(first);
    free(c);
    free(view); /* the shallow copy only: its arrays are r's */
    return st;
}

int rbs_report_render(const rbs_results *r, const char *template_name, const char *out_pdf,
                      const rbs_report_extra *extra, rbs_error *err)
{
    if (!r || !out_pdf)
        return rbs_error_set(err, RBS_EINVAL, "rbs_report_render: bad argument");
    const char *name = template_name && *template_name ? template_name
                       : r->template_name[0]           ? r->template_name
                                                       : "design-review";
    rbs_template *t = malloc(sizeof *t);
    if (!t)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    int st = rbs_template_load(t, name, err);
    unsigned char *pdf = NULL;
    size_t len = 0;
    if (st == RBS_OK)
        st = rbs_report_build(r, t, extra, &pdf, &len, NULL, err);
    if (st == RBS_OK)
        st = rbs_results_write_atomic(out_pdf, pdf, len, err);
    free(pdf);
    free(t);
    return st;
}

