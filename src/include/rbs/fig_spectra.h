/* rbs/fig_spectra.h — FFT cascades and spectrum maps (src/render/fig_spectra.c). */
#ifndef RBS_FIG_SPECTRA_H
#define RBS_FIG_SPECTRA_H

#include "rbs/figures.h"
#include "rbs/result.h"

/* Cascade (waterfall) of Y1 or Y2 of one method (paper Figs 12-13). */
extern const rbs_figure_kind rbs_fig_spectra_cascade;
/* Full-spectrum cascade (x + iy of the disk or the journal, one method): forward and reverse orders on one
 * axis, order lines at ±0.5×, ±1×, ±2×. */
extern const rbs_figure_kind rbs_fig_spectra_full_cascade;
/* Spectrum heat map of Y1 or Y2, both methods. */
extern const rbs_figure_kind rbs_fig_spectra_map;

/* Damped natural frequency [rad/s] of the least-stable stored mode (smallest log decrement) at one
 * speed; NAN when no mode is stored. The spectrum map draws it as an order ω_d/Ω. */
double rbs_fig_spectra_least_stable_wd(const rbs_modes *md);

#endif
