/* rbs/fig_coefftab.h — the 8-coefficient bearing and seal tables at the operating speeds (src/render/fig_coefftab.c). */
#ifndef RBS_FIG_COEFFTAB_H
#define RBS_FIG_COEFFTAB_H

#include "rbs/figures.h"
#include "rbs/result.h"

/* Per method, a table of kxx kxy kyx kyy [MN/m] and cxx cxy cyx cyy [kN s/m] of the seal and bearings 2 and 3
 * at [operating] min, rated, MCS and trip speed (rbs_analysis_coeffs_at: linear between the swept speeds
 * around each). No figure without an operating range. */
extern const rbs_figure_kind rbs_fig_coefftab_table;

/* The operating speeds of the table [rad/s] and their names ("min", "rated", "MCS", "trip"); 4, or 0 without
 * an operating range. */
size_t rbs_fig_coefftab_speeds(const rbs_results *r, double v[4], const char *names[4]);

#endif
