/* rbs/fig_bifurcation.h — bifurcation maps and amplitude against speed (src/render/fig_bifurcation.c). */
#ifndef RBS_FIG_BIFURCATION_H
#define RBS_FIG_BIFURCATION_H

#include "rbs/figures.h"

/* Bifurcation maps of one method (paper Figs 10-11). */
extern const rbs_figure_kind rbs_fig_bifurcation_map;
/* Amplitude and 1× component against speed, both methods. */
extern const rbs_figure_kind rbs_fig_bifurcation_amplitude;

#endif
