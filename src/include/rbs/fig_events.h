/* rbs/fig_events.h — the event comparison table (src/render/fig_events.c). */
#ifndef RBS_FIG_EVENTS_H
#define RBS_FIG_EVENTS_H

#include "rbs/figures.h"

/* Events of both methods, with the paper's Table 2 for paper-geometry. */
extern const rbs_figure_kind rbs_fig_events_table;

/* The paper's Table 2 [rad/s] for an event and method (NAN when the paper gives none). */
double rbs_fig_events_paper_value(int event, int method);
/* 1 for a variant whose [report] reference is paper-table-2 (the paper's geometry, which Table 2 is of). */
int rbs_fig_events_paper_variant(const rbs_results *r);

#endif
