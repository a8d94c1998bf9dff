/* rbs/fig_floquet.h — the Floquet figure (src/render/fig_floquet.c): the largest Floquet multiplier of the
 * continued period-1 orbit against speed for both methods, and the multipliers in the complex plane at
 * the speed just above each method's located loss of synchronous stability. */
#ifndef RBS_FIG_FLOQUET_H
#define RBS_FIG_FLOQUET_H

#include "rbs/figures.h"

/* max |mu| against speed with the unit line and the located speeds; multiplier panels. */
extern const rbs_figure_kind rbs_fig_floquet;

/* Words of a bifurcation type RBS_BIF_* ("Neimark–Sacker", "period-doubling", "fold", "none"). */
const char *rbs_fig_floquet_type_words(int type);

#endif
