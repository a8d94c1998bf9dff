/* rbs/report_cases.h — the review-case matrix and the seal wear margin on the report's verdict page
 * (src/render/report_cases.c, doc/method.md §8.1–8.2). */
#ifndef RBS_REPORT_CASES_H
#define RBS_REPORT_CASES_H

#include "rbs/report_text.h"

/* The case matrix of c->x (a row per case, a column per method: PASS/FAIL and the tightest criterion), the
 * design verdict over the cases with the governing case, and the wear margins of c->r's methods (when
 * computed). Writes nothing when there is neither. */
void rbs_report_cases_matrix(rbs_report_ctx *c);

/* One page per further review case with results loaded: its criterion table (rbs_report_text_verdict_body
 * on the case's results). */
void rbs_report_cases_tables(rbs_report_ctx *c);

#endif
