/* rbs/fig_stability.h — Campbell and stability diagram (src/render/fig_stability.c). */
#ifndef RBS_FIG_STABILITY_H
#define RBS_FIG_STABILITY_H

#include "rbs/figures.h"

/* Damped natural frequencies and log decrements of the linearised model against speed. */
extern const rbs_figure_kind rbs_fig_stability_campbell;

#endif
