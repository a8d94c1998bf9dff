/* rbs/fig_surfaces.h — RBF response surfaces of the VP inputs (src/render/fig_surfaces.c). */
#ifndef RBS_FIG_SURFACES_H
#define RBS_FIG_SURFACES_H

#include "rbs/figures.h"

/* v_z, z and τ over (ε, ω) with the samples (paper Fig 8). */
extern const rbs_figure_kind rbs_fig_surfaces;

#endif
