/* rbs/figures.h — the figures of the report (SPEC §6, PLOTS.md), each drawn from an rbs_results onto a
 * region of a cairo context (src/render/figures.c), and exported alone as PDF, SVG or PNG
 * (src/render/export.c).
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
 * Instances of a method that was not run are left out. */
#ifndef RBS_FIGURES_H
#define RBS_FIGURES_H

#include <cairo.h>
#include <stddef.h>

#include "rbs/error.h"
#include "rbs/results.h"

enum {
    RBS_FIG_BIFURCATION = 0,
    RBS_FIG_AMPLITUDE,
    RBS_FIG_CASCADE,
    RBS_FIG_SPECTRUM_MAP,
    RBS_FIG_SPEED,
    RBS_FIG_SURFACES,
    RBS_FIG_CAMPBELL,
    RBS_FIG_EVENTS,
    RBS_NFIGKINDS
};

typedef struct rbs_figure {
    char id[64];         /* e.g. "bifurcation-vp", "speed-traditional-880" */
    int kind;            /* RBS_FIG_* */
    int method;          /* RBS_METHOD_*, or -1 for both */
    int coord;           /* 0 = Y1 (disk), 1 = Y2 (journal) for cascades / spectrum maps */
    size_t hist;         /* history index (speed panels) */
    char title[200];     /* short title (outline entry; UTF-8, no markup) */
} rbs_figure;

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

/* Draw the figure into (x, y, w, h) [pt] of cr (white background included). */
int rbs_figure_draw(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r,
                    const rbs_figure *f, rbs_error *err);

/* Caption (plain UTF-8): what is shown and what was simulated (method, variant, sweep mode, transient and
 * sampled revolutions, tolerance). */
void rbs_figure_caption(const rbs_results *r, const rbs_figure *f, char *buf, size_t len);

/* One function per figure kind (what rbs_figure_draw dispatches to). */
int rbs_figures_bifurcation(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int method,
                            rbs_error *err);
int rbs_figures_amplitude(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err);
int rbs_figures_cascade(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int method,
                        int coord, rbs_error *err);
int rbs_figures_spectrum_map(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int coord,
                             rbs_error *err);
int rbs_figures_speed_panels(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, int method,
                             size_t hist, rbs_error *err);
int rbs_figures_surfaces(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err);
int rbs_figures_campbell(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err);
int rbs_figures_events(cairo_t *cr, double x, double y, double w, double h, const rbs_results *r, rbs_error *err);

/* Helpers shared with the report. */
const char *rbs_figures_method_label(int method);        /* "VP", "traditional" */
const char *rbs_figures_mode_text(const char *mode);     /* "run-up (continuation)", ... */
/* The role of a time history: "report speed", "near the critical speed", ... (buf, UTF-8). */
void rbs_figures_history_role(const rbs_results *r, int method, size_t hist, char *buf, size_t len);
/* Parameter value by section/key (NAN when absent or textual). */
double rbs_figures_param(const rbs_results *r, const char *section, const char *key);
/* Paper's Table 2 (rad/s) for an event and method (NAN when the paper gives none). */
double rbs_figures_paper_value(int event, int method);

/* Export formats. */
enum { RBS_EXPORT_PDF = 0, RBS_EXPORT_SVG = 1, RBS_EXPORT_PNG = 2 };
int rbs_export_format_parse(const char *s); /* -1 when unknown */
const char *rbs_export_format_ext(int fmt);

/* Render one figure at width_mm to path (atomic: temporary file + rename). PNG at dpi; vector formats
 * ignore dpi. */
int rbs_export_figure(const rbs_results *r, const rbs_figure *f, int fmt, double width_mm, double dpi,
                      const char *path, rbs_error *err);

/* Render one figure to an opaque RGB raster (3 bytes per pixel, rows top to bottom) at width_pt × height_pt
 * and dpi; *px is malloc'ed. Used to embed figures in the PDF report. */
int rbs_export_raster(const rbs_results *r, const rbs_figure *f, double width_pt, double height_pt, double dpi,
                      unsigned char **px, int *pw, int *ph, rbs_error *err);

#endif
