/* rbs/fig_spectra.h — FFT cascades and spectrum maps (src/render/fig_spectra.c). */
#ifndef RBS_FIG_SPECTRA_H
#define RBS_FIG_SPECTRA_H

#include "rbs/figures.h"

/* Cascade (waterfall) of Y1 or Y2 of one method (paper Figs 12-13). */
extern const rbs_figure_kind rbs_fig_spectra_cascade;
/* Spectrum heat map of Y1 or Y2, both methods. */
extern const rbs_figure_kind rbs_fig_spectra_map;

#endif
