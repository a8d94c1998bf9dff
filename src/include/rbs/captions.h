/* rbs/captions.h — figure captions (src/render/captions.c). */
#ifndef RBS_CAPTIONS_H
#define RBS_CAPTIONS_H

#include <stddef.h>

#include "rbs/figures.h"
#include "rbs/results.h"

/* Caption of figure f (plain UTF-8) into buf: what is shown, from the data (the sweep's settings are the
 * methods section's, stated once there). */
void rbs_captions_figure(const rbs_results *r, const rbs_figure *f, char *buf, size_t len);

#endif
