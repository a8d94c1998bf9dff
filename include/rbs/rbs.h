/* rbs/rbs.h — the umbrella header of librbs: every public header, the API a user of the library learns
 * (doc/example.c). Public: include/rbs/ (installed by `make install`); the private headers of the tool
 * (io helpers, figure kits, the CLI, split files' internals) are in src/include/rbs/ and are not installed.
 * Build against an installed library: cc prog.c $(pkg-config --cflags --libs rbs). */
#ifndef RBS_RBS_H
#define RBS_RBS_H

#include "rbs/version.h"
#include "rbs/error.h"
#include "rbs/vocab.h"
/* the physical model of a variant and its rotor at one speed */
#include "rbs/bearing_model.h"
#include "rbs/bearing.h"
#include "rbs/seal.h"
#include "rbs/rbf.h"
#include "rbs/model.h"
#include "rbs/unbalance.h"
#include "rbs/rotor.h"
/* one speed: integration, linear modes, periodic orbits and Floquet multipliers */
#include "rbs/integrator.h"
#include "rbs/sim.h"
#include "rbs/stability.h"
#include "rbs/periodic.h"
/* speed sweeps, their results, the design-review criteria */
#include "rbs/result_fields.h"
#include "rbs/criteria.h"
#include "rbs/result.h"
#include "rbs/sweep.h"
#include "rbs/results.h"
#include "rbs/compare.h"
/* variant files */
#include "rbs/variant.h"
/* figures and reports (cairo, libharu) */
#include "rbs/canvas.h"
#include "rbs/figures.h"
#include "rbs/template.h"
#include "rbs/report.h"

#endif
