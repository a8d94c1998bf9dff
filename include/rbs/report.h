/* rbs/report.h — the PDF report (src/render/report.c): A4, libharu, figures as vector graphics with
 * searchable text (heat maps and dense point clouds as image layers under vector axes), text as real text
 * in embedded DejaVu Sans (UTF-8; one embedded copy per font, shared by body text and figures),
 * outline for every section and figure, page numbers, document info. Reproducible: with
 * SOURCE_DATE_EPOCH set, the same results and template give the same bytes. The warnings it prints are
 * core's (rbs/warnings.h). */
#ifndef RBS_REPORT_H
#define RBS_REPORT_H

#include <stddef.h>
#include "rbs/compare.h"
#include "rbs/error.h"
#include "rbs/results.h"
#include "rbs/template.h"

/* Optional input of the report (hook for the nightly job): a comparison against a baseline. With it the
 * "regressions" section lists the regressions first, then the other events with their change; without it
 * that section says that no baseline was supplied. */
typedef struct rbs_report_extra {
    const rbs_compare *compare;   /* NULL: no comparison */
    const char *baseline_label;   /* how to name the baseline (the path of its results.json); may be NULL */
    volatile const int *cancel;   /* NULL, or a stop flag (set by a signal handler) read between the
                                     template's items, between figures and before saving: when non-zero
                                     the build stops with RBS_EINTR and returns no document */
    const rbs_results *baseline;  /* the baseline results compared with (costs in the nightly); may be NULL */
    unsigned threads;             /* threads recording the figures (0: the OpenMP default); the document
                                     does not depend on it */
    const struct rbs_case_row *cases; /* the variant's review-case matrix (rbs/cases.h), row 0 the variant
                                         itself; NULL: none (the verdict page shows it when given) */
    size_t n_cases;
    const char *baseline_error;   /* with compare NULL: why the baseline given (baseline_label) could not
                                     be read; the report says so instead of "no baseline was supplied" */
} rbs_report_extra;

#define RBS_REPORT_MAX_OUTLINE 256

/* What a render produced (for `render --list`, tests and the run summary). */
typedef struct rbs_report_info {
    size_t pages;
    size_t n_figures;
    size_t n_outline;
    struct {
        char title[200];
        size_t page;   /* 1-based */
        int level;     /* 0 top level, 1 under "Figures" */
    } outline[RBS_REPORT_MAX_OUTLINE];
    /* the figures placed, in order: id, page, the design size the figure was laid out at and the placed
     * size [pt] (the fill layout grows a figure's design height to fill its page) */
    size_t n_placed;
    struct {
        char id[64];
        size_t page;
        double design_w, design_h, w, h;
    } placed[RBS_REPORT_MAX_OUTLINE];
    /* issue 23, no text outside its box: text blocks drawn wider than their box (rbs_pdfdoc.overflow: table
       cells, paragraph lines, text past the right margin; figures are checked by their own layout), and the
       first one ("" when none) */
    size_t text_overflow;
    char text_overflow_first[240];
} rbs_report_info;

/* A template figure item that expands to no figure for these results (e.g. "cascade" when no spectra
 * were stored) is stated on the page where it would have been ("Figure cascade omitted: the results have
 * no spectra (...)"); when nothing at all would be drawn (every item is such a figure) the build fails
 * with RBS_EINVAL naming the template file:line, the figure and why. */

/* Why the figure name (template or --only name) stands for no figure of r: one sentence without the final
 * period into buf ("the results have no spectra (...)", "the VP method was not run", ...). */
void rbs_report_omission_reason(const rbs_results *r, const char *name, char *buf, size_t len);

/* Render the report of r with the template (name or path; NULL or "" = r->template_name, else
 * "design-review") to out_pdf atomically (temporary file + rename; nothing left on failure). extra may be
 * NULL. */
int rbs_report_render(const rbs_results *r, const char *template_name, const char *out_pdf,
                      const rbs_report_extra *extra, rbs_error *err);

/* The same into memory: *pdf (malloc'ed, *len bytes); info (may be NULL) receives pages and outline. */
int rbs_report_build(const rbs_results *r, const rbs_template *t, const rbs_report_extra *extra,
                     unsigned char **pdf, size_t *len, rbs_report_info *info, rbs_error *err);

#endif
