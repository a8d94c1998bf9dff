/* rbs/fig_model.h — the rotor schematic of the model section (src/render/fig_model.c; issue 23: the linear
 * model a board expects): the three lumped masses, the two shaft springs, the journal bearings, the seal at
 * the disk, the dampers to ground, the unbalance and gravity, each labelled with the variant's values. */
#ifndef RBS_FIG_MODEL_H
#define RBS_FIG_MODEL_H

#include "rbs/canvas.h"
#include "rbs/error.h"
#include "rbs/figures.h"
#include "rbs/result.h"
#include "rbs/results.h"

struct rbs_rotor_type; /* rbs/rotor_type.h */

/* The rotor topology of r's model ([rotor] model, recorded when not the default: rbs_rotor_type_find of its
 * text), the default (threemass) when r records none or an unknown one. Its stations name the drawings'
 * stations; the schematic draws a three-station topology. */
const struct rbs_rotor_type *rbs_fig_model_topology(const rbs_results *r);

/* Height [pt] the schematic wants at width w [pt]. */
double rbs_fig_model_height(double w);

/* Draw the schematic of r's model into (x, y, w, h) [pt] of cv (white background included). Parameters that
 * r does not record are drawn without a value. Returns RBS_OK or the canvas/text error. */
int rbs_fig_model_schematic(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                            rbs_error *err);

/* Issue 23: the shape of every mode at the maximum continuous speed (criteria.stability.modes_max_speed), one
 * panel per method, a row per mode: its damped frequency, whirl direction and log decrement, and a bar per
 * station (journal 2, disk, journal 3) of height √share / max √share, the station's orbit size relative to
 * the largest. Height [pt] it wants at width w (0: the results hold no such modes, e.g. written before them). */
double rbs_fig_model_shapes_height(const rbs_results *r, double w);
int rbs_fig_model_shapes(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                         rbs_error *err);

/* The schematic as a registry figure (id "rotor-schematic"; `figures` exports it, its --data CSV lists the
 * parameters it draws). */
extern const rbs_figure_kind rbs_fig_model_rotor;

#endif
