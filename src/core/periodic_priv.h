/* periodic_priv.h — private to src/core/periodic*.c: the two helpers of the shooter (periodic.c) that
 * its sweep driver (periodic_sweep.c) also calls. Not installed; see rbs/periodic.h for the interface. */
#ifndef RBS_PERIODIC_PRIV_H
#define RBS_PERIODIC_PRIV_H

#include "rbs/periodic.h"

/* max over i of |xT_i − x0_i| / s_i, the scaled fixed-point residual (p's scales s) */
double rbs_pd_scaled_res(const rbs_periodic *p, const double *x0, const double *xT);
/* the bracketing loop of rbs_periodic_locate from the solved orbits out->stable, out->unstable (at o's
 * tolerance); adds to out->nfev and out->solves */
int rbs_pd_locate_between(rbs_periodic *p, const rbs_periodic_opts *o, double ptol, rbs_periodic_crossing *out,
                          rbs_error *err);

#endif
