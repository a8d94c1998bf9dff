/* rbs/fig_verdict.h — the design-review figures (src/render/fig_verdict.c): the Bode plot of the 1×
 * unbalance response with critical speeds, half-power points, amplification factors and the required
 * separation-margin bands, and the linearised seal and bearing coefficients against speed. */
#ifndef RBS_FIG_VERDICT_H
#define RBS_FIG_VERDICT_H

#include "rbs/figures.h"

/* "bode": 1× amplitude (clearance units, µm in the label) and phase of the disk against speed, both
 * methods: linearised response as lines, the nonlinear sweep's 1× component as markers. */
extern const rbs_figure_kind rbs_fig_verdict_bode;
/* "coefficients": seal K, k, C, c, M and whirl-frequency ratio k/(CΩ); bearing kxx, kyy, cxx, cyy. */
extern const rbs_figure_kind rbs_fig_verdict_coefficients;

#endif
