/* rbs/report_nightly.h — the nightly summary section of the PDF report (src/render/report_nightly.c):
 * one page readable in ten seconds — the exit status the comparison implies, the regression table against
 * the baseline (what moved, by how much, against which baseline), each method's cost (CPU, wall, RHS
 * evaluations) with its change against the baseline, and the warnings. */
#ifndef RBS_REPORT_NIGHTLY_H
#define RBS_REPORT_NIGHTLY_H

#include "rbs/report_text.h"

/* Write the nightly section at the cursor (a new page when none is open). Reads c->x->compare,
 * c->x->baseline and c->x->baseline_label (each may be NULL: "no baseline supplied"). */
void rbs_report_nightly_section(rbs_report_ctx *c);

#endif
