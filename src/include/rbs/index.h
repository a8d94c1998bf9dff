/* rbs/index.h — the batch summary out/index.pdf of `rbsreport run a.ini b.ini ...`: one row per
 * variant with its events per method, its design-review verdict per method and tightest margin, its status
 * and a link to its report. libharu, like the report. */
#ifndef RBS_INDEX_H
#define RBS_INDEX_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/vocab.h"

typedef struct rbs_index_row {
    char name[128];
    int ok;                 /* 0: the variant failed; error says why */
    char error[512];
    int regression;         /* 1 when compared against a baseline and an event moved beyond the limit */
    int cached;             /* sweeps reused from the cache */
    double events[RBS_NMETHODS][RBS_NEVENTS]; /* [RBS_METHOD_*][RBS_EV_*], NAN when absent */
    char report[512];       /* report path relative to the index (link target) */
    /* design-review verdict per method [RBS_METHOD_*]: 1 pass, 0 fail, -1 none (no operating range, or the
     * method was not run); tightest: the smallest margin of both methods ("trad.: log dec. 0.080 (≥ 0.100)",
     * "" when none). verdict_set = 0 (a zeroed row): the index reads them from results.json beside the
     * report (row->report with "results.json" for its file name) */
    int verdict_set;
    int verdict[RBS_NMETHODS]; /* [RBS_METHOD_*] */
    char tightest[160];
    char cases[160];        /* the design verdict over review cases with the governing case ("" for none) */
} rbs_index_row;

struct rbs_results;
/* Fill the verdict fields of row from the results of its variant (sets verdict_set). */
void rbs_index_row_verdict(rbs_index_row *row, const struct rbs_results *r);

/* Write the index PDF atomically. Dates come from SOURCE_DATE_EPOCH when set (reproducible). */
int rbs_index_render(const rbs_index_row *rows, size_t n, const char *path, rbs_error *err);

#endif
