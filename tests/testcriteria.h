/* testcriteria.h — a design-review criteria input over synthetic curves, for the unit tests (header only;
 * include after <cmocka.h>). */
#ifndef RBS_TESTCRITERIA_H
#define RBS_TESTCRITERIA_H

#include <math.h>

#include "rbs/criteria.h"

/* The curves of one method at the n speeds sp: linear amplitude and modes (n_modes, wd and ld with stride
 * RBS_CRITERIA_MAX_MODES), nonlinear 1x amplitude and seal / bearing half amplitudes. */
typedef struct test_curves {
    size_t n;
    const double *sp, *lin_amp, *wd, *ld, *nl_amp1x, *seal_half, *bearing_half;
    const size_t *n_modes;
} test_curves;

/* in: those curves (the linear and the nonlinear ones at the same speeds) over the sweep start .. stop,
 * the default settings, no operating range, the pump-default clearances (seal 0.4 mm, bearing 0.08 mm),
 * no bifurcation or oil whirl. */
static inline void test_criteria_input(rbs_criteria_input *in, const test_curves *c, double start, double stop)
{
    *in = (rbs_criteria_input){.sweep_start = start, .sweep_stop = stop, .n_lin = c->n, .n_nl = c->n,
                               .lin_speed = c->sp, .lin_amp = c->lin_amp, .lin_n_modes = c->n_modes,
                               .lin_wd = c->wd, .lin_logdec = c->ld, .nl_speed = c->sp, .nl_amp1x = c->nl_amp1x,
                               .nl_seal_half = c->seal_half, .nl_bearing_half = c->bearing_half,
                               .seal_clearance = 0.4e-3, .bearing_clearance = 0.8e-4, .bifurcation = NAN,
                               .oil_whirl = NAN};
    rbs_criteria_default(&in->set);
}

#endif
