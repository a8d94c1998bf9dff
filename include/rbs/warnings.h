/* rbs/warnings.h — the warnings of a run read off its results (src/core/warnings.c): stand-in samples,
 * clamping of the VP surface inputs, contact, divergence, period-1 speeds whose Poincaré points have not
 * settled. Numbers and strings only (the report prints them). */
#ifndef RBS_WARNINGS_H
#define RBS_WARNINGS_H

#include <stddef.h>
#include "rbs/result.h"

/* The warnings of r, one per line ('\n'-separated) in buf; returns their number (0: none). Lines that do
 * not fit in len are counted but left out. */
size_t rbs_warnings_list(const rbs_results *r, char *buf, size_t len);

#endif
