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

/* Orbits at the operating speeds (issue 23): per method, at [operating] min, rated, MCS, trip and the speed of
 * the smallest orbit margin (rbs_sweep_operating_histories), disk and journal, with the clearance circle,
 * keyphasor dots and the direction of precession (arrow and word). No figure without an operating range. */
extern const rbs_figure_kind rbs_fig_speed_operating;

/* The words for a column's roles (bits RBS_OPSPEED_*): "min", "rated", "MCS", "trip", "least orbit margin",
 * comma-separated (buf). */
void rbs_fig_speed_operating_label(unsigned roles, char *buf, size_t len);
/* A panel title of the operating orbits (issue 23), short so that it fits on one line: "(letter) " then the
 * roles abbreviated ("min", "rated", "MCS", "trip", "LM" = least orbit margin; "/" between roles sharing a speed)
 * and the speed [rad/s] (buf). */
void rbs_fig_speed_operating_short(unsigned roles, double speed, char letter, char *buf, size_t len);
/* The one plot size of the operating-orbits figures of r drawn n speeds wide in (x, y, w, h) on cv [pt]: every
 * panel's plot region is w [pt] wide and tall × w high (the window's ordinate span tall times its abscissa span, so
 * one scale on both axes), the narrowest square any panel of either method's figure of n speeds allows, made
 * as tall as the lowest room the labels leave; the panels of a figure, and the VP and traditional figures of the
 * pair, share it. Lays out only (draws nothing). RBS_EINVAL when no method has n speeds. */
typedef struct rbs_fig_speed_size {
    double w, tall;
} rbs_fig_speed_size;
int rbs_fig_speed_operating_size(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                                 size_t n, rbs_fig_speed_size *out, rbs_error *err);

/* Where a zoomed orbit's clearance inset goes (issue 23): the plot is [px0, px0 + pw] × [py0, py0 + ph] [pt, y
 * down]; px, py the n points it must not cover (the orbit and the static equilibrium, in pt; non-finite ones
 * ignored). Tries a square of side 0.36 min(pw, ph) in the top-right, then the bottom-right corner (1.5 pt
 * in), then 0.88 times that side, five sizes in all, a point's margin 2 pt. Returns 1 (top right) or 2
 * (bottom right) with its corner *x0, *y0 and side *s, or 0 when no corner is free at a side of at least 14 pt. */
int rbs_fig_speed_inset_place(double px0, double py0, double pw, double ph, const double *px, const double *py, size_t n,
                              double *x0, double *y0, double *s);
/* The same, and where no right-hand corner is free (issue 23): the left-hand corners at those five sizes (the
 * top-left square top_note [pt] lower, the bottom-left bottom_note higher: the panel's notes), then five sizes
 * smaller still (0.88 each), right-hand corners first, while the side is 14 pt at least. Returns 1, 2, 3 (top
 * left), 4 (bottom left) or 0. */
int rbs_fig_speed_inset_place_any(double px0, double py0, double pw, double ph, const double *px, const double *py,
                                  size_t n, double top_note, double bottom_note, double *x0, double *y0, double *s);

#endif
