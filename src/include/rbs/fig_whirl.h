/* rbs/fig_whirl.h — the whirl tracked against speed (src/render/fig_whirl.c): the dominant
 * sub-synchronous frequency ratio of the disk and the journal for both methods. */
#ifndef RBS_FIG_WHIRL_H
#define RBS_FIG_WHIRL_H

#include "rbs/analysis.h"
#include "rbs/figures.h"
#include "rbs/result.h"

/* Lines at or above this order are not sub-synchronous; lines at or below RBS_FIG_WHIRL_MIN_ORDER are the
 * spectrum's DC / leakage end. */
#define RBS_FIG_WHIRL_MAX_ORDER RBS_FULLWHIRL_MAX_ORDER /* 0.9 */
#define RBS_FIG_WHIRL_MIN_ORDER RBS_FULLWHIRL_MIN_ORDER /* 0.05 */
/* Significance: the line is at least this share of the 1× component AND at least RBS_FIG_WHIRL_MIN_AMP
 * (clearance units). */
#define RBS_FIG_WHIRL_REL_1X RBS_FULLWHIRL_REL_1X   /* 0.05 */
#define RBS_FIG_WHIRL_MIN_AMP RBS_FULLWHIRL_MIN_AMP  /* 1e-3 */

/* Dominant sub-synchronous line of one speed's stored spectrum of Y1 (coord 0) or Y2 (coord 1), bins at
 * order k·order_step: the largest bin with RBS_FIG_WHIRL_MIN_ORDER < order < RBS_FIG_WHIRL_MAX_ORDER.
 * Returns its order f/f_rot and its amplitude in *amp (clearance units; may be NULL) when it is
 * significant (see above; the 1× component is comp1x[coord], or the spectrum at 1× when that is not
 * finite), NAN otherwise (no spectrum, no line, not significant). */
double rbs_fig_whirl_ratio(const rbs_speed_result *s, int coord, double order_step, double *amp);

/* The whirl figure: (a) disk, (b) journal, ratio against speed, both methods. */
extern const rbs_figure_kind rbs_fig_whirl_track;

#endif
