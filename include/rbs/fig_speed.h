/* rbs/fig_speed.h — characteristic-speed panels (src/render/fig_speed.c). */
#ifndef RBS_FIG_SPEED_H
#define RBS_FIG_SPEED_H

#include "rbs/figures.h"

/* Time histories, orbits, phase portraits, Poincaré maps and spectra at one stored speed (paper Figs 14-16). */
extern const rbs_figure_kind rbs_fig_speed_panels;

/* The role of time history hist of method: "report speed", "near the critical speed", ... (buf, UTF-8). */
void rbs_fig_speed_history_role(const rbs_results *r, int method, size_t hist, char *buf, size_t len);

#endif
