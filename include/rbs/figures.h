/* rbs/figures.h — the figure registry (src/render/figures.c): the figures of the report (doc/method.md §6.1), each
 * drawn from an rbs_results onto a region of a drawing canvas (rbs/canvas.h) by its family (src/render/fig_*.c), and
 * exported alone as PDF, SVG or PNG (src/render/export.c). Captions: rbs/captions.h.
 *
 * A figure instance is one kind plus its parameters (method, coordinate, time history); its id is the
 * file name of the export and can be named in a template. Template names may also name groups:
 *   bifurcation          bifurcation-vp, bifurcation-traditional         (Figs 10-11)
 *   amplitude            amplitude (both methods, disk and journal)
 *   cascade              cascade-{y1,y2}-{vp,traditional}                 (Figs 12-13)
 *   cascade-y1, cascade-y2, cascade-vp, cascade-traditional (subsets)
 *   spectrum-map         spectrum-map-y1, spectrum-map-y2 (heat maps, both methods)
 *   speed-panels         speed-<method>-<speed> for every stored time history (Figs 14-16)
 *   speed-panels-vp, speed-panels-traditional (one method)
 *   surfaces             surfaces (RBF response surfaces, Fig 8)
 *   campbell             campbell (linear stability, both methods)
 *   events               events (event comparison table)
 *   bode                 bode (1× unbalance response with criticals, AF and separation-margin bands)
 *   coefficients         coefficients (linearised seal and bearing coefficients, both methods)
 *   operating-orbits     operating-orbits-{vp,traditional} (orbits at min, rated, MCS, trip, least orbit margin)
 *   coefficient-table    coefficient-table-{vp,traditional} (8 coefficients of seal and bearings at min..trip)
 *   rotor-schematic      rotor-schematic (the linear model: masses, shaft springs, bearings, seal; issue 23)
 *   full-cascade         full-cascade-{disk,journal}-{vp,traditional} (full spectra of x + iy, forward and
 *                        reverse; subsets full-cascade-disk, -journal, -vp, -traditional)
 * Instances of a method that was not run are left out.
 *
 * Adding a figure family: one file src/render/fig_<family>.c with its header (an rbs_figure_kind per
 * kind it draws), one line in RBS_FIGURE_KINDS below, and its caption in src/render/captions.c. */
#ifndef RBS_FIGURES_H
#define RBS_FIGURES_H

#include "rbs/canvas.h"
#include <stddef.h>

#include "rbs/error.h"
#include "rbs/results.h"

/* The registry: X(KIND, object, report rank, template names). KIND gives RBS_FIG_<KIND>; object is the
 * family's `const rbs_figure_kind rbs_fig_<object>`; the report rank orders rbs_figures_all; the names
 * (space-separated) are those a template may use for this kind. */
#define RBS_FIGURE_KINDS(X)                                                                                        \
    X(BIFURCATION, bifurcation_map, 1, "bifurcation bifurcation-vp bifurcation-traditional")                      \
    X(AMPLITUDE, bifurcation_amplitude, 2, "amplitude")                                                           \
    X(CASCADE, spectra_cascade, 3,                                                                                \
      "cascade cascade-y1 cascade-y2 cascade-vp cascade-traditional cascade-y1-vp cascade-y2-vp "                  \
      "cascade-y1-traditional cascade-y2-traditional")                                                             \
    X(SPECTRUM_MAP, spectra_map, 4, "spectrum-map spectrum-map-y1 spectrum-map-y2")                               \
    X(SPEED, speed_panels, 5, "speed-panels speed-panels-vp speed-panels-traditional")                            \
    X(SURFACES, surfaces, 6, "surfaces")                                                                          \
    X(CAMPBELL, stability_campbell, 7, "campbell")                                                                \
    X(EVENTS, events_table, 0, "events")                                                                          \
    X(BODE, verdict_bode, 8, "bode")                                                                              \
    X(COEFFICIENTS, verdict_coefficients, 9, "coefficients")                                                      \
    X(WHIRL, whirl_track, 10, "whirl")                                                                            \
    X(FLOQUET, floquet, 11, "floquet")                                                                            \
    X(FULL_CASCADE, spectra_full_cascade, 12,                                                                     \
      "full-cascade full-cascade-disk full-cascade-journal full-cascade-vp full-cascade-traditional "              \
      "full-cascade-disk-vp full-cascade-disk-traditional full-cascade-journal-vp full-cascade-journal-traditional") \
    X(OPERATING, speed_operating, 13, "operating-orbits operating-orbits-vp operating-orbits-traditional") \
    X(COEFF_TABLE, coefftab_table, 14, "coefficient-table coefficient-table-vp coefficient-table-traditional") \
    X(SCHEMATIC, model_rotor, 15, "rotor-schematic")

#define RBS_FIGURES_ENUM_(kind, obj, rank, names) RBS_FIG_##kind,
enum { RBS_FIGURE_KINDS(RBS_FIGURES_ENUM_) RBS_NFIGKINDS };
#undef RBS_FIGURES_ENUM_

typedef struct rbs_figure {
    char id[64];         /* e.g. "bifurcation-vp", "speed-traditional-880" */
    int kind;            /* RBS_FIG_* */
    int method;          /* RBS_METHOD_*, or -1 for both */
    int coord;           /* 0 = Y1 (disk), 1 = Y2 (journal) for cascades / spectrum maps */
    size_t hist;         /* history index (speed panels) */
    char title[200];     /* short title (outline entry; UTF-8, no markup) */
    /* issue 23: results drawn under the figure for comparison, grey and dashed (the nightly's regressed
     * figures: the baseline), where the kind supports it (amplitude, bifurcation maps, Campbell, Floquet); NULL: none. Not owned. */
    const rbs_results *overlay;
} rbs_figure;

/* What a family provides for one kind. */
typedef struct rbs_figure_kind {
    /* Names beyond the registry's list that this kind accepts (e.g. speed-vp-880); NULL: none. */
    int (*known)(const char *name);
    /* Append the instances that name (one of this kind's names) stands for in these results. */
    int (*expand)(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err);
    /* Height [pt] the figure wants at width w [pt]; NULL: aspect · w. */
    double (*height)(const rbs_results *r, const rbs_figure *f, double w);
    double aspect;
    /* Draw into (x, y, w, h) [pt] of cr, white background included. */
    int (*draw)(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                rbs_error *err);
    /* Aspect (height / width) below RBS_FIGURE_NARROW_PT (a journal column), where the panels need more
     * height for the same labels; 0: aspect. Used only when height is NULL. */
    double narrow_aspect;
} rbs_figure_kind;

/* Widths below this [pt] are a journal column (85 mm = 241 pt); 170 mm = 482 pt is the page width. */
#define RBS_FIGURE_NARROW_PT 380.0

/* Names a template may use (groups and exact ids that do not depend on the data), space-separated. */
const char *rbs_figures_allowed(void);

/* 1 when name is an allowed figure name (group or data-independent id) or of the form
 * speed-<method>-<speed>. */
int rbs_figures_known(const char *name);

/* Expand a template name into instances for these results (appends to out[*n], up to cap). Returns
 * RBS_EINVAL for an unknown name. */
int rbs_figures_expand(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                       rbs_error *err);

/* Every figure of these results, in report order (what `rbsreport figures` exports). */
int rbs_figures_all(const rbs_results *r, rbs_figure *out, size_t cap, size_t *n, rbs_error *err);

/* Height [pt] the figure wants at width w [pt]. */
double rbs_figure_height(const rbs_results *r, const rbs_figure *f, double w);

/* Draw the figure into (x, y, w, h) [pt] of cv (white background included). */
int rbs_figure_draw(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                    const rbs_figure *f, rbs_error *err);

#endif
