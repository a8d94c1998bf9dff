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

/* ---- issue 23: why the methods differ, one sentence per result (words from the data) ---- */

/* The results the two methods are compared on, in sentence order. */
enum { RBS_WHY_CRITICAL = 0, RBS_WHY_LOSS, RBS_WHY_WHIRL, RBS_WHY_LD_MCS, RBS_WHY_AMPLITUDE, RBS_WHY_N };

/* One result of both methods (index RBS_METHOD_*): the value (an event speed [rad/s], NAN when the method finds
 * none in its sweep; the smallest log decrement at MCS [-]; the largest seal amplitude over its diametral
 * clearance from minimum continuous to trip [-]), the speed the seal coefficients were read at [rad/s] (the
 * same for both methods: the lower of the two event speeds, MCS, or where the larger amplitude is; NAN: none),
 * and each method's Muszynska coefficients there: K [N/m], k [N/m], C [N s/m], whirl-frequency ratio k/(CΩ). */
typedef struct rbs_report_why_item {
    double value[RBS_NMETHODS];
    double at;
    double K[RBS_NMETHODS], k[RBS_NMETHODS], C[RBS_NMETHODS], wfr[RBS_NMETHODS];
} rbs_report_why_item;

typedef struct rbs_report_why {
    int both;                         /* 1: both methods were run (else nothing is compared) */
    double step;                      /* the sweep's speed step [rad/s] (events within half of it agree) */
    rbs_report_why_item item[RBS_WHY_N];
} rbs_report_why;

/* Gathers the comparison from r: first critical speed (events), located loss of synchronous stability (the
 * Floquet-located speed, else the bifurcation point), oil-whirl onset, δ at MCS and the largest seal amplitude
 * ratio (criteria; NAN without an operating range or criteria), each method's seal coefficients at the nearest
 * swept speed to the item's speed. */
void rbs_report_text_why_gather(const rbs_results *r, rbs_report_why *out);

/* One sentence per item into out (len bytes, NUL-terminated, sentences separated by a space), from the data
 * only: when the methods differ (events: by half a speed step or more, or one method only; δ: by more than
 * 0.005 and 2 %; amplitude: by more than 2 %) the sentence gives both values and the seal quantity that drives
 * that result (critical speed: direct stiffness K; loss of stability, oil whirl and δ at MCS: the
 * whirl-frequency ratio k/(CΩ) with k and C; amplitude: direct damping C), and says whether its difference
 * goes the way that explains the result or does not; when they agree it says so (and never "differ"). An event
 * neither method finds is an agreement too; δ or amplitude with no value in either method is left out; so are agreeing events when skip_agreeing_events (the report
 * states that agreement once elsewhere). Returns how many sentences say the methods differ; *n_agree (may be
 * NULL) receives how many say they agree. */
int rbs_report_text_why_sentences(const rbs_report_why *w, int skip_agreeing_events, char *out, size_t len,
                                  int *n_agree);

/* Write one section (RBS_SEC_*) at the cursor. */
void rbs_report_text_section(rbs_report_ctx *c, int section);

#endif
