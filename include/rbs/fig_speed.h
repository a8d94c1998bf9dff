/* rbs/fig_speed.h — characteristic-speed panels (src/render/fig_speed.c). */
#ifndef RBS_FIG_SPEED_H
#define RBS_FIG_SPEED_H

#include "rbs/figures.h"
#include "rbs/result.h"

/* Time histories, orbits, phase portraits, Poincaré maps and spectra at one stored speed (paper Figs 14-16). */
extern const rbs_figure_kind rbs_fig_speed_panels;

/* The role of time history hist of method: "report speed", "near the critical speed", ... (buf, UTF-8). */
void rbs_fig_speed_history_role(const rbs_results *r, int method, size_t hist, char *buf, size_t len);

/* Revolutions the time histories (a, b) show: the last 5 for period-1 motion, max(5, 4n) for period-n,
 * every stored one otherwise (never more than are stored; 0 without samples per revolution). s is the
 * speed's result (its motion class), may be NULL. */
size_t rbs_fig_speed_history_revs(const rbs_history *H, const rbs_speed_result *s);

#endif
