/* figures.c — the figure registry (rbs/figures.h): which template names exist, which family expands
 * them into instances, and the dispatch of height and drawing to that family.
 *
 * Method: RBS_FIGURE_KINDS (rbs/figures.h) lists every kind once, with its family object, its rank in
 * the report order and its template names; the list of allowed names is that table's names joined.
 * The families (src/render/fig_*.c) draw with the plotting layer of plot.c. References: doc/method.md §6.1. */
#include "rbs/figures.h"

#include <string.h>

#include "rbs/fig_bifurcation.h"
#include "rbs/fig_coefftab.h"
#include "rbs/fig_events.h"
#include "rbs/fig_floquet.h"
#include "rbs/fig_model.h"
#include "rbs/fig_spectra.h"
#include "rbs/fig_speed.h"
#include "rbs/fig_stability.h"
#include "rbs/fig_surfaces.h"
#include "rbs/fig_verdict.h"
#include "rbs/fig_whirl.h"

typedef struct entry {
    const rbs_figure_kind *kind;
    int rank;
    const char *names;
} entry;

#define RBS_FIGURES_ENTRY_(kind, obj, rank, names) {&rbs_fig_##obj, rank, names},
static const entry KINDS[RBS_NFIGKINDS] = {RBS_FIGURE_KINDS(RBS_FIGURES_ENTRY_)};
#undef RBS_FIGURES_ENTRY_

#define RBS_FIGURES_NAMES_(kind, obj, rank, names) " " names
static const char ALLOWED[] = RBS_FIGURE_KINDS(RBS_FIGURES_NAMES_);
#undef RBS_FIGURES_NAMES_

const char *rbs_figures_allowed(void)
{
    return ALLOWED + 1; /* the names joined by single spaces, without the leading one */
}

/* 1 when name is one of the space-separated words of list. */
static int in_list(const char *list, const char *name)
{
    size_t L = strlen(name);
    const char *p = list;
    while (*p) {
        const char *q = strchr(p, ' ');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        if (n == L && !strncmp(p, name, n))
            return 1;
        p += n;
        if (*p == ' ')
            p++;
    }
    return 0;
}

/* The kind that owns a template name, or -1. */
static int kind_of(const char *name)
{
    for (int k = 0; k < RBS_NFIGKINDS; k++)
        if (in_list(KINDS[k].names, name) || (KINDS[k].kind->known && KINDS[k].kind->known(name)))
            return k;
    return -1;
}

int rbs_figures_known(const char *name)
{
    return kind_of(name) >= 0;
}

int rbs_figures_expand(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    int k = kind_of(name);
    if (k < 0)
        return rbs_error_set(err, RBS_EINVAL, "unknown figure \"%s\"; allowed: %s", name, rbs_figures_allowed());
    return KINDS[k].kind->expand(r, name, out, cap, n, err);
}

int rbs_figures_all(const rbs_results *r, rbs_figure *out, size_t cap, size_t *n, rbs_error *err)
{
    *n = 0;
    for (int rank = 0; rank < RBS_NFIGKINDS; rank++)
        for (int k = 0; k < RBS_NFIGKINDS; k++) {
            if (KINDS[k].rank != rank)
                continue;
            /* the kind's group: the first of its names */
            char group[64];
            size_t g = strcspn(KINDS[k].names, " ");
            if (g >= sizeof group)
                g = sizeof group - 1;
            memcpy(group, KINDS[k].names, g);
            group[g] = '\0';
            int st = rbs_figures_expand(r, group, out, cap, n, err);
            if (st != RBS_OK)
                return st;
        }
    return RBS_OK;
}

double rbs_figure_height(const rbs_results *r, const rbs_figure *f, double w)
{
    if (f->kind < 0 || f->kind >= RBS_NFIGKINDS)
        return w * 0.6;
    const rbs_figure_kind *k = KINDS[f->kind].kind;
    if (k->height)
        return k->height(r, f, w);
    return (w < RBS_FIGURE_NARROW_PT && k->narrow_aspect > 0 ? k->narrow_aspect : k->aspect) * w;
}

int rbs_figure_draw(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r, const rbs_figure *f,
                    rbs_error *err)
{
    if (f->kind < 0 || f->kind >= RBS_NFIGKINDS)
        return rbs_error_set(err, RBS_EINVAL, "unknown figure kind %d", f->kind);
    return KINDS[f->kind].kind->draw(cv, x, y, w, h, r, f, err);
}
