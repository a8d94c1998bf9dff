/* rbs/template.h — report templates (src/render/template.c): a small declarative text file, one item per
 * line, choosing the report's sections and figures in order.
 *
 *   # comment (also after an item)
 *   title Design review                 heading printed on the title page (optional)
 *   option figures-per-page 1           1: every figure on its own page; 0 (default): as many as fit
 *   section summary                     a section (names: rbs_template_sections())
 *   figure bifurcation                  a figure or figure group (names: rbs_figures_allowed())
 *
 * Lookup of a name like "nightly": $RBS_TEMPLATE_DIR/nightly.tmpl, then ./templates/nightly.tmpl, then
 * RBS_DATADIR/nightly.tmpl (the installed share folder); a name ending in ".tmpl" is used as a path as is.
 * Errors name file:line and list the allowed names. */
#ifndef RBS_TEMPLATE_H
#define RBS_TEMPLATE_H

#include <stddef.h>
#include "rbs/error.h"

enum { RBS_TMPL_SECTION = 0, RBS_TMPL_FIGURE = 1 };

enum {
    RBS_SEC_TITLE = 0,
    RBS_SEC_SUMMARY,
    RBS_SEC_EVENTS,
    RBS_SEC_REGRESSIONS,
    RBS_SEC_MODEL,
    RBS_SEC_SAMPLES,
    RBS_SEC_METHODS,
    RBS_SEC_WARNINGS,
    RBS_SEC_VERDICT,   /* design-review verdict page (after the title page) */
    RBS_NSECTIONS
};

#define RBS_TMPL_MAX_ITEMS 128

typedef struct rbs_template_item {
    int type;            /* RBS_TMPL_* */
    int section;         /* RBS_SEC_* for sections */
    char name[64];       /* section or figure name as written */
    int line;
} rbs_template_item;

typedef struct rbs_template {
    char path[4096];     /* file it was read from */
    char name[64];       /* template name (file name without .tmpl) */
    char title[128];     /* "title" line, or "" */
    int figures_per_page;
    size_t n;
    rbs_template_item items[RBS_TMPL_MAX_ITEMS];
} rbs_template;

/* Section names, space-separated ("title summary events regressions model samples methods warnings verdict"). */
const char *rbs_template_sections(void);
const char *rbs_template_section_name(int sec);
int rbs_template_section_parse(const char *s); /* -1 when unknown */

/* Find the file of a template name (see above). path receives it; the error lists the places tried. */
int rbs_template_resolve(const char *name, char *path, size_t len, rbs_error *err);

/* Resolve and parse. */
int rbs_template_load(rbs_template *t, const char *name, rbs_error *err);

/* Parse a buffer (file used in messages). */
int rbs_template_parse(rbs_template *t, const char *buf, size_t len, const char *file, rbs_error *err);

#endif
