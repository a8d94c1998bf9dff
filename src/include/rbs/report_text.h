/* rbs/report_text.h — the sections of the PDF report written at the cursor of the document layer
 * (src/render/report_text*.c), and the context the report's layout shares with them. */
#ifndef RBS_REPORT_TEXT_H
#define RBS_REPORT_TEXT_H

#include "rbs/pdfdoc.h"
#include "rbs/report.h"

/* A4 portrait, margins 20 mm left and top, 170 mm of text width [pt]. */
#define RBS_REPORT_PAGE_W 595.276
#define RBS_REPORT_PAGE_H 841.890
#define RBS_REPORT_MARGIN_L 56.693
#define RBS_REPORT_MARGIN_T 56.693
#define RBS_REPORT_MARGIN_B 62.0
#define RBS_REPORT_TEXT_W 481.890

typedef struct rbs_report_ctx {
    rbs_pdfdoc doc;
    const rbs_results *r;
    const rbs_report_extra *x;     /* may be NULL */
    const rbs_template *t;
    int fig_no, tab_no;            /* figures and tables numbered so far */
    HPDF_Outline fig_parent;       /* the "Figures" outline entry, NULL before the first figure */
    rbs_report_info *info;         /* may be NULL */
    char date[64];                 /* the document date as printed */
} rbs_report_ctx;

/* An outline entry at the cursor, recorded in c->info (level 0 top, 1 under "Figures"); *made (may be
 * NULL) receives it. */
void rbs_report_text_outline(rbs_report_ctx *c, HPDF_Outline parent, const char *title, int level, HPDF_Outline *made);

/* The tightest design-review criterion of one method's verdict: the smallest headroom relative to its
 * requirement (speed margins as fractions of speed: SM − SM_req, margin above trip − required; δ/δ_req − 1;
 * 1 − ratio/limit). Returns its RBS_CRIT_* (rbs/criteria.h), or -1 when the method has no verdict or no
 * criterion has data; *head receives the headroom (NAN then), brief (n bytes) a short text such as
 * "log dec. 0.080 (≥ 0.100)". */
int rbs_report_text_tightest(const rbs_results *r, int method, double *head, char *brief, size_t n);

/* Number the next figure and give it its outline entry "Figure N: title" under "Figures" (made at the first
 * figure, closed). Returns non-zero when the document has failed (nothing more to draw). */
int rbs_report_text_figure_outline(rbs_report_ctx *c, const char *title);

/* The design-review verdict of c->r (headline, criterion table) without the case matrix: for the criterion
 * table of each review case on the variant's verdict page (src/render/report_cases.c). */
void rbs_report_text_verdict_body(rbs_report_ctx *c);

/* Write one section (RBS_SEC_*) at the cursor. */
void rbs_report_text_section(rbs_report_ctx *c, int section);

#endif
