/* rbs/index.h — the batch summary out/index.pdf of `rbsreport run a.ini b.ini ...`: one row per
 * variant with its events per method, its status and a link to its report. libharu, like the report. */
#ifndef RBS_INDEX_H
#define RBS_INDEX_H

#include <stddef.h>
#include "rbs/error.h"

typedef struct rbs_index_row {
    char name[128];
    int ok;                 /* 0: the variant failed; error says why */
    char error[512];
    int regression;         /* 1 when compared against a baseline and an event moved beyond the limit */
    int cached;             /* sweeps reused from the cache */
    double events[2][4];    /* [RBS_METHOD_*][RBS_EV_*], NAN when absent */
    char report[512];       /* report path relative to the index (link target) */
} rbs_index_row;

/* Write the index PDF atomically. Dates come from SOURCE_DATE_EPOCH when set (reproducible). */
int rbs_index_render(const rbs_index_row *rows, size_t n, const char *path, rbs_error *err);

#endif
