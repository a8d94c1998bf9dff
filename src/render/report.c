/* report.c — the PDF comparison report (rbs/report.h) with libharu: the template-driven layout.
 *
 * Purpose: one A4 document per variant that a design review can read the three events of both seal
 * models off, with every figure needed to defend them. The template (rbs/template.h) chooses which
 * sections (src/render/report_text.c) and figures appear and in which order.
 *
 * Method
 *   - Layout: the document layer (rbs/pdfdoc.h) runs a cursor down the page (margins 20 mm, text width
 *     170 mm); a section that follows a figure starts on a new page; page numbers and the footer are
 *     written after the last page, when the count is known (libharu keeps every page's content stream
 *     open until saving).
 *   - Page layout of figures: a run of consecutive figure items is planned before it is drawn (see
 *     "figure layout" below): figures shrink a little to share a page, grow in height to fill one,
 *     characteristic-speed panels go two to a page; with journal sizes (the paper template) each figure
 *     keeps its width (85 mm column or 170 mm page) and column figures stand side by side. The nightly
 *     template's summary page is report_nightly.c; its figures are those of the regressed events.
 *   - Figures: vector graphics. Each figure is laid out at its design size (its planned width and height)
 *     and drawn by its family into a recording canvas (rbs/canvas.h) — the figures of a planned run
 *     concurrently (OpenMP; libharu is not thread-safe, so nothing touches the document there) — which is
 *     replayed into its place on the page in document order (the same bytes whatever the number of
 *     threads), with one uniform scale when it is placed smaller: paths,
 *     real PDF text in the document's embedded DejaVu fonts (shared with the body text through one font
 *     cache), and only heat maps and dense point clouds as image layers under the vector axes. Each
 *     figure gets an outline entry under "Figures".
 *   - Reproducibility: the dates come from SOURCE_DATE_EPOCH when set; everything else is a function of
 *     the results and the template.
 *   - Omissions: a template figure item that stands for no figure of these results is stated where
 *     it would have been, with the reason read off the results (no spectra, no histories, method not
 *     run, ...); a template that would draw nothing at all is an error naming its file:line.
 *   - Too few speeds with results (rbs_warnings_conclusive): the report is built from a view of the
 *     results whose events are absent ("not stated: ...") and whose verdict is not given, so no section,
 *     caption or figure marker states an event or an agreement drawn from failed speeds.
 *   - Interruption: the caller's stop flag (rbs_report_extra.cancel) is read between items, between
 *     figures and before saving; a set flag ends the build with RBS_EINTR and no document.
 *   - Output: the document is saved into memory, then written atomically (temporary file + fsync +
 *     rename).
 *
 * References: libharu 2.3 API. */
#include "rbs/report.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/captions.h"
#include "rbs/canvas.h"
#include "rbs/figkit.h"
#include "rbs/figures.h"
#include "rbs/rbf.h"
#include "rbs/report_nightly.h"
#include "rbs/report_text.h"
#include "rbs/version.h"
#include "rbs/warnings.h"

#define MAX_FIGS 256

/* 1 (and the document's status RBS_EINTR) when the caller's stop flag is set. */
static int cancelled(rbs_report_ctx *c)
{
    if (c->doc.st == RBS_OK && c->x && c->x->cancel && *c->x->cancel)
        rbs_pdfdoc_fail(&c->doc, RBS_EINTR, "interrupted while rendering the report");
    return c->doc.st == RBS_EINTR;
}

/* Why the figure name stands for no figure of r, read off the data (rbs/report.h). */
void rbs_report_omission_reason(const rbs_results *r, const char *name, char *buf, size_t len)
{
    int only = -1; /* a figure of one method: its name holds "-<method name>" */
    for (int k = 0; k < rbs_figkit_nmethods() && only < 0; k++) {
        char part[40];
        snprintf(part, sizeof part, "-%s", rbs_method_name(rbs_figkit_draw_id(k)));
        if (strstr(name, part))
            only = rbs_figkit_draw_id(k);
    }
    size_t n_speeds = 0, n_ok = 0, n_hist = 0, n_present = 0;
    for (size_t k = 0; k < r->n_methods; k++) {
        const rbs_method_result *mr = r->methods[k].present ? &r->methods[k] : NULL;
        if (!mr || (only >= 0 && mr->method != only))
            continue;
        n_present++;
        n_speeds += mr->n_speeds;
        n_hist += mr->n_hist;
        for (size_t i = 0; i < mr->n_speeds; i++)
            n_ok += mr->speeds[i].outcome == RBS_OUTCOME_OK;
    }
    if (only >= 0 && !n_present) {
        snprintf(buf, len, "the %s method was not run", rbs_figkit_method_label(only));
        return;
    }
    if (!n_present) {
        snprintf(buf, len, "the results hold no method's sweep");
        return;
    }
    const char *why_none = n_ok == 0 ? " (no speed of the sweep ended ok; only those store it)" : "";
    if (!strncmp(name, "surfaces", 8))
        snprintf(buf, len, "the results have no RBF samples (at least %d needed)", RBS_RBF_MIN_POINTS);
    else if (!strncmp(name, "campbell", 8))
        snprintf(buf, len, "the results have no linear stability modes");
    else if (!n_speeds)
        snprintf(buf, len, "the results have no swept speeds");
    else if (!strncmp(name, "cascade", 7) || !strncmp(name, "spectrum-map", 12))
        snprintf(buf, len, "the results have no spectra%s", n_ok == 0 ? why_none : " (none stored in the results file)");
    else if (!strncmp(name, "full-cascade", 12))
        snprintf(buf, len, "the results have no full spectra (x + iy; results written before rbsreport stored them "
                           "have none: run the sweep again)%s", why_none);
    else if (!strncmp(name, "speed", 5))
        snprintf(buf, len, "the results store no time history %s%s",
                 n_hist ? "at that speed" : "of any speed", n_hist ? "" : why_none);
    else
        snprintf(buf, len, "the results hold no data it draws%s", why_none);
}

/* ---- figure layout ------------------------------------------------------------------------------
 * A run of consecutive figure items is planned before anything of it is drawn: every figure (or omission
 * statement) gets a slot — its design size W × H (the size its family lays it out at) and its placed
 * rectangle on a page — and only then are the slots drawn in order. Planning first is what lets a page
 * be filled: a figure that does not fit the rest of a page is shrunk to fit when that costs little
 * (down to FIG_SHRINK of its size), else it opens a new page; the figures of a page that still has room
 * at its foot are then made taller (design height, up to FIG_STRETCH more) until the page is full.
 * Characteristic-speed panels are sized two to a page. Journal sizes (option figure-sizes journal): every
 * figure at its own width exactly, no shrinking or stretching unless it exceeds a page, figures of at
 * most half the text width side by side in pairs (a 5 mm gutter: two 85 mm columns span 175 mm). */

#define FIG_GAP 8.0       /* between figures on a page [pt] */
#define CAP_GAP 5.0       /* between a figure and its caption [pt] */
#define CAP_SIZE 8.5      /* caption font size [pt] */
#define FIG_SHRINK 0.72   /* smallest scale (of the size that fits a page) a figure is shrunk to, to fit */
#define FIG_STRETCH 0.35  /* largest relative growth of a figure's design height to fill its page */
#define SECTION_ROOM 0.25 /* a section after figures begins on their last page when this share of it is left */
#define MM 2.834645669    /* pt per mm */
#define GUTTER (5.0 * MM)

typedef struct fig_slot {
    const rbs_figure *f;          /* NULL: the omission statement of item it */
    const rbs_template_item *it;
    double W, H;                  /* design size [pt]: the figure is laid out at W × H */
    double x, y, w, h;            /* placed rectangle [pt]; y from the top of the page */
    double cap_w, cap_h;          /* caption column width and height [pt] (omissions: their paragraph) */
    int new_page;                 /* a page break before the slot */
    int beside;                   /* journal sizes: on the row of the slot before (right column) */
    int pair;                     /* sized two to a page (characteristic-speed panels, regressed figures) */
    long twin;                    /* the slot index of its VP / traditional partner in the run (-1: none) */
    double cap_scale;             /* planning: the largest scale the slot may get (0: no cap) */
    double gap;                   /* space above the slot [pt] (0 at the top of a page) */
    rbs_canvas *rec;              /* its drawing recorded ahead (record_place), or NULL */
    int rec_st;                   /* the recording's status (RBS_OK also when not recorded) */
    int done;                     /* 1 once rec / rec_st are final (set and read atomically) */
    rbs_error rec_err;
    char cap[4096];
} fig_slot;

/* Caption of f as the template wants it: the full caption, or its title alone. */
static void caption_of(const rbs_report_ctx *c, const rbs_figure *f, char *buf, size_t len)
{
    if (c->t->short_captions)
        snprintf(buf, len, "%s.", f->title);
    else
        rbs_captions_figure(c->r, f, buf, len);
}

/* Bottom of a slot with its caption [pt from the top]. */
static double slot_end(const fig_slot *a)
{
    return a->f ? a->y + a->h + CAP_GAP + a->cap_h : a->y + a->cap_h;
}

/* Fill layout: figure i (at scale smax) did not fit below the slots from .. i-1 of its page, whose run
 * started at y0. When shrinking all of them and it by one factor (at least FIG_SHRINK) puts them all on the
 * page, do so and return 1; else 0 (nothing changed). */
static int shrink_page(fig_slot *s, size_t from, size_t i, double smax, double y0, double bottom)
{
    double fixed = 0, figs = 0;
    for (size_t k = from; k <= i; k++) {
        fixed += s[k].gap + (s[k].f ? CAP_GAP + s[k].cap_h : s[k].cap_h);
        figs += k == i ? smax * s[k].H : s[k].f ? s[k].h : 0;
    }
    double q = (bottom - y0 - fixed) / figs;
    if (!(q >= FIG_SHRINK && q < 1))
        return 0;
    s[i].w = smax * s[i].W;
    s[i].h = smax * s[i].H;
    double y = y0;
    for (size_t k = from; k <= i; k++) {
        if (s[k].f) {
            s[k].w *= q;
            s[k].h *= q;
            s[k].x = RBS_REPORT_MARGIN_L + (RBS_REPORT_TEXT_W - s[k].w) / 2;
        }
        s[k].y = y + s[k].gap;
        y = slot_end(&s[k]);
    }
    return 1;
}

/* Whether the fill layout may make slot a taller: figures, except those sized two to a page (speed
 * panels keep their proportions; a lone one ends its run). */
static int grows(const fig_slot *a)
{
    return a->f && !a->pair && a->f->kind != RBS_FIG_SPEED;
}

/* ---- VP / traditional pairs (issue 23: the two methods' figures of one quantity at the same size and
 * scale, so a reader compares them by eye) ----
 * Slot j is slot i's partner when their ids differ only in the method ("-vp" in i's id where j's has
 * "-traditional": bifurcation-vp / bifurcation-traditional, full-cascade-disk-vp / ...). The second member is
 * planned at most at the first one's scale, the two grow by the same factor to fill their pages, and once the
 * run is planned
 * the larger member of a pair that still differs (the second had to be shrunk to fit) is made the smaller
 * one's size, design size (so the same scale) and placed size alike; the slots below it on its page move up
 * by what it gave. */

/* The index of slot i's partner in s[0 .. n), or n (none): slot i a figure of the subject of the pair the report
 * compares (VP; id "<base>-vp[-...]"), its partner the same figure of the pair's reference ("<base>-traditional"). */
static size_t partner_of(const fig_slot *s, size_t n, size_t i)
{
    int pair[2];
    rbs_method_pair_ids(0, pair);
    if (!s[i].f || s[i].f->method != pair[0])
        return n;
    char tag[40];
    snprintf(tag, sizeof tag, "-%s", rbs_method_name(pair[0]));
    const size_t tl = strlen(tag);
    const char *id = s[i].f->id, *vp = strstr(id, tag);
    if (!vp || (vp[tl] != '\0' && vp[tl] != '-'))
        return n;
    char want[96];
    snprintf(want, sizeof want, "%.*s-%s%s", (int)(vp - id), id, rbs_method_name(pair[1]), vp + tl);
    for (size_t j = 0; j < n; j++)
        if (j != i && s[j].f && s[j].f->method == pair[1] && !strcmp(s[j].f->id, want))
            return j;
    return n;
}

/* Slot k made w × h (design W × H), the slots after it on its page moved up by what it gave (centred again
 * when full-width). */
static void shrink_slot(fig_slot *s, size_t n, size_t k, double W, double H, double w, double h)
{
    const double dy = s[k].h - h;
    s[k].W = W;
    s[k].H = H;
    if (s[k].w > RBS_REPORT_TEXT_W / 2 + 1e-6)
        s[k].x += (s[k].w - w) / 2; /* centred */
    else if (!s[k].beside)
        s[k].x += s[k].w - w;       /* a left column ends at the gutter */
    s[k].w = w;
    s[k].h = h;
    for (size_t q = k + 1; q < n && !s[q].new_page; q++)
        if (!s[q].beside || q > k + 1)
            s[q].y -= dy;
}

/* Each pair of s[0 .. n) at the smaller member's size (both scale and placed size). */
static void equal_pairs(fig_slot *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        size_t j = partner_of(s, n, i);
        if (j >= n)
            continue;
        const double W = fmin(s[i].W, s[j].W), H = fmin(s[i].H, s[j].H);
        const double q = fmin(fmin(s[i].w / s[i].W, s[j].w / s[j].W), 1.0);
        const double w = q * W, h = q * H;
        if (fabs(s[i].w - w) > 1e-9 || fabs(s[i].h - h) > 1e-9 || s[i].W != W || s[i].H != H)
            shrink_slot(s, n, i, W, H, w, h);
        if (fabs(s[j].w - w) > 1e-9 || fabs(s[j].h - h) > 1e-9 || s[j].W != W || s[j].H != H)
            shrink_slot(s, n, j, W, H, w, h);
    }
}

/* Plan the slots s[0 .. n) from the cursor on, each at most at its cap_scale (plan_run). */
static void plan_once(rbs_report_ctx *c, fig_slot *s, size_t n)
{
    rbs_pdfdoc *d = &c->doc;
    /* (half a point below the foot: a caption planned to end there does not spill over by rounding) */
    const double top = RBS_REPORT_MARGIN_T, bottom = d->bottom - 0.5, avail = bottom - top;
    const int journal = c->t->journal_sizes, one_per_page = c->t->figures_per_page;
    double y = d->page ? d->y : bottom + 1; /* no page yet: the first slot opens one */
    int used = d->page && d->y > top + 1;   /* something above the cursor on this page */
    size_t pf = 0;                           /* the first slot on the current page */
    double y0 = y;                           /* where the run starts on that page */
    for (size_t i = 0; i < n; i++)
        s[i].twin = -1;
    for (size_t i = 0; i < n; i++) {
        size_t j = partner_of(s, n, i);
        if (j < n) {
            s[i].twin = (long)j;
            s[j].twin = (long)i;
        }
    }
    for (size_t i = 0; i < n; i++) {
        fig_slot *a = &s[i];
        double gap = used ? FIG_GAP : 0;
        if (!a->f) { /* an omission statement */
            char lead[100];
            snprintf(lead, sizeof lead, "Figure %s omitted:", a->it->name);
            a->cap_w = RBS_REPORT_TEXT_W;
            a->cap_h = rbs_pdfdoc_para_height(d, a->cap_w, lead, a->cap, 9);
            a->x = RBS_REPORT_MARGIN_L;
            if (y + gap + a->cap_h > bottom) {
                a->new_page = 1;
                y = y0 = top;
                gap = 0;
                pf = i;
            }
            a->gap = gap;
            a->y = y + gap;
            y = slot_end(a);
            used = 1;
            continue;
        }
        a->W = a->it->width_mm > 0 ? a->it->width_mm * MM : RBS_REPORT_TEXT_W;
        if (!journal && a->W > RBS_REPORT_TEXT_W)
            a->W = RBS_REPORT_TEXT_W;
        a->H = rbs_figure_height(c->r, a->f, a->W);
        const int column = journal && a->W <= RBS_REPORT_TEXT_W / 2 + 1e-6;
        /* journal sizes: a column figure is captioned under itself; else across the text width */
        a->cap_w = column ? a->W : RBS_REPORT_TEXT_W;
        char lead[32];
        snprintf(lead, sizeof lead, "Figure %zu.", (size_t)c->fig_no + i + 1);
        a->cap_h = rbs_pdfdoc_para_height(d, a->cap_w, lead, a->cap, CAP_SIZE);
        /* the largest scale that fits a page alone (two to a page for speed panels, unless journal) */
        double smax = (avail - CAP_GAP - a->cap_h) / a->H;
        if (!journal && (a->pair || a->f->kind == RBS_FIG_SPEED))
            smax = fmin(smax, (avail - FIG_GAP - 2 * (CAP_GAP + a->cap_h)) / (2 * a->H));
        smax = fmin(1.0, smax);
        if (a->cap_scale > 0)
            smax = fmin(smax, a->cap_scale);
        /* the second of a pair: at most its partner's scale (the pair at one size) */
        if (a->twin >= 0 && (size_t)a->twin < i && s[a->twin].f && s[a->twin].W > 0)
            smax = fmin(smax, s[a->twin].w / s[a->twin].W);
        double sc = smax;
        /* journal: the right column of the figure before, when both are columns and it fits that row */
        if (column && i > 0 && s[i - 1].f && !s[i - 1].beside && !one_per_page &&
            s[i - 1].w <= RBS_REPORT_TEXT_W / 2 + 1e-6 && s[i - 1].y + sc * a->H + CAP_GAP + a->cap_h <= bottom) {
            a->beside = 1;
            a->y = s[i - 1].y;
            a->w = sc * a->W;
            a->h = sc * a->H;
            a->x = RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W / 2 + GUTTER / 2;
            a->cap_w = a->w;
            y = fmax(y, slot_end(a));
            continue;
        }
        if (one_per_page || y + gap + smax * a->H + CAP_GAP + a->cap_h > bottom) {
            double fit = (bottom - y - gap - CAP_GAP - a->cap_h) / a->H;
            a->gap = gap;
            if (!one_per_page && !journal && fit >= FIG_SHRINK * smax)
                sc = fit;
            else if (!one_per_page && !journal && shrink_page(s, pf, i, smax, y0, bottom)) {
                y = slot_end(a);
                continue;
            } else {
                a->new_page = 1;
                y = y0 = top;
                gap = 0;
                pf = i;
            }
        }
        a->gap = gap;
        a->w = sc * a->W;
        a->h = sc * a->H;
        a->y = y + gap;
        a->x = column ? RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W / 2 - GUTTER / 2 - a->w
                      : RBS_REPORT_MARGIN_L + (RBS_REPORT_TEXT_W - a->w) / 2;
        if (column)
            a->cap_w = a->w;
        y = slot_end(a);
        used = 1;
    }
    if (journal || one_per_page) {
        equal_pairs(s, n);
        return;
    }
    /* fill: the figures of each page grow (design height) into the room left at its foot; the two figures of
     * a pair by the same factor, the smaller of their pages' (so they stay one size) */
    double *g = malloc(n * sizeof *g);
    if (!g) {
        rbs_pdfdoc_fail(&c->doc, RBS_ENOMEM, "out of memory");
        return;
    }
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && !s[j].new_page)
            j++;
        double room = bottom - slot_end(&s[j - 1]) - 1, figs_h = 0;
        for (size_t k = i; k < j; k++)
            figs_h += grows(&s[k]) ? s[k].h : 0;
        for (size_t k = i; k < j; k++)
            g[k] = room > 1 && figs_h > 0 ? fmin(FIG_STRETCH, room / figs_h) : 0;
        i = j;
    }
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && !s[j].new_page)
            j++;
        double shift = 0;
        for (size_t k = i; k < j; k++) {
            s[k].y += shift;
            if (!grows(&s[k]))
                continue;
            const double gk = s[k].twin >= 0 ? fmin(g[k], g[s[k].twin]) : g[k];
            shift += s[k].h * gk;
            s[k].H *= 1 + gk;
            s[k].h *= 1 + gk;
        }
        i = j;
    }
    free(g);
    equal_pairs(s, n);
}

/* Pages of a planned run that are more than 30 % empty, its last page (the text goes on there) not counted. */
static int sparse_pages(const rbs_report_ctx *c, const fig_slot *s, size_t n)
{
    const double top = RBS_REPORT_MARGIN_T, avail = c->doc.bottom - 0.5 - top;
    int bad = 0;
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && !s[j].new_page)
            j++;
        double end = top;
        for (size_t k = i; k < j; k++)
            end = fmax(end, slot_end(&s[k]));
        if (j < n && (end - top) / avail < 0.70)
            bad++;
        i = j;
    }
    return bad;
}

/* Plan the slots s[0 .. n): the greedy plan (plan_once); when it leaves pages more than 30 % empty and the run
 * has VP / traditional pairs, the plans with one pair held smaller (its first member at most 0.8, 0.65 or 0.55
 * of its scale in the greedy plan, the second following it: so the figure after the pair may share the
 * second's page) are tried too, and the plan with the fewest such pages is kept (the greedy one on a tie). */
static void plan_run(rbs_report_ctx *c, fig_slot *s, size_t n)
{
    for (size_t k = 0; k < n; k++)
        s[k].cap_scale = 0;
    fig_slot *orig = malloc((n ? n : 1) * sizeof *orig);
    if (!orig) {
        plan_once(c, s, n);
        return;
    }
    memcpy(orig, s, n * sizeof *s);
    plan_once(c, s, n);
    int best = sparse_pages(c, s, n);
    if (best > 0 && !c->t->journal_sizes && !c->t->figures_per_page) {
        fig_slot *base = malloc(n * sizeof *base), *keep = malloc(n * sizeof *keep);
        if (base && keep) {
            memcpy(base, s, n * sizeof *s);
            memcpy(keep, s, n * sizeof *s);
            static const double F[3] = {0.8, 0.65, 0.55};
            for (size_t i = 0; i < n && best > 0; i++) {
                if (!(base[i].twin > (long)i) || !(base[i].W > 0))
                    continue;
                for (int q = 0; q < 3 && best > 0; q++) {
                    memcpy(s, orig, n * sizeof *s);
                    for (size_t k = 0; k < n; k++)
                        s[k].cap_scale = 0;
                    s[i].cap_scale = F[q] * base[i].w / base[i].W;
                    plan_once(c, s, n);
                    const int sp = sparse_pages(c, s, n);
                    if (sp < best) {
                        best = sp;
                        memcpy(keep, s, n * sizeof *s);
                    }
                }
            }
            memcpy(s, keep, n * sizeof *s);
        }
        free(base);
        free(keep);
    }
    free(orig);
}

/* Figure a->f recorded (rbs_canvas_new_record) at its placed size: laid out at its design size W × H and
 * drawn with one uniform scale into the rectangle. Reads the results only, so slots can be recorded on
 * several threads at once. */
static int record_slot(const rbs_report_ctx *c, const fig_slot *a, rbs_canvas **out, rbs_error *e2)
{
    rbs_canvas *cv = NULL;
    int st = rbs_canvas_new_record(a->w, a->h, &cv, e2);
    if (st == RBS_OK) {
        if (fabs(a->w - a->W) > 1e-9 || fabs(a->h - a->H) > 1e-9)
            rbs_canvas_scale(cv, a->w / a->W, a->h / a->H);
        st = rbs_figure_draw(cv, 0, 0, a->W, a->H, c->r, a->f, e2);
        if (st == RBS_OK)
            st = rbs_canvas_status(cv, e2);
    }
    if (st != RBS_OK) {
        rbs_canvas_free(cv);
        cv = NULL;
    }
    *out = cv;
    return st;
}

/* Record slot s[k] (a figure: its canvas; an omission or a stop request: nothing) and mark it done. */
static void record_one(const rbs_report_ctx *c, fig_slot *a, volatile const int *stop)
{
    a->rec = NULL;
    a->rec_st = RBS_OK;
    rbs_error_clear(&a->rec_err);
    if (a->f && !(stop && *stop))
        a->rec_st = record_slot(c, a, &a->rec, &a->rec_err);
#pragma omp atomic write seq_cst
    a->done = 1;
}

static void place_slot(rbs_report_ctx *c, const fig_slot *a);

/* Records the figures of planned slots s[0 .. n) concurrently and places them in document order as their
 * recordings become ready (OpenMP, rbs_report_extra.threads or the OpenMP default; each figure on one
 * thread with its own canvas and pango objects). Thread 0 places: before slot k it records pending figures
 * itself until slot k is done, then replays it into the PDF (libharu is used by that thread only), so the
 * replay of early figures overlaps the recording of later ones. The figures that take longest (point clouds
 * of every kept Poincaré point, the surfaces' RBF grid, the spectrum maps: 0.04–0.12 s each against
 * 0.02–0.03 s for the others) are recorded first, the rest in document order. Neither order changes the
 * output. Stops starting figures when the stop flag is set, and placing when the document fails or is
 * cancelled (the layout sees the flag too). */
static void record_place(rbs_report_ctx *c, fig_slot *s, size_t n)
{
    int nt = c->x && c->x->threads ? (int)c->x->threads : omp_get_max_threads();
    if (nt > (int)n)
        nt = n > 0 ? (int)n : 1;
    volatile const int *stop = c->x ? c->x->cancel : NULL;
    size_t *ord = malloc((n ? n : 1) * sizeof *ord);
    if (!ord) {
        rbs_pdfdoc_fail(&c->doc, RBS_ENOMEM, "out of memory");
        return;
    }
    size_t no = 0;
    for (int heavy = 1; heavy >= 0; heavy--)
        for (size_t k = 0; k < n; k++) {
            const int h = s[k].f && (s[k].f->kind == RBS_FIG_BIFURCATION || s[k].f->kind == RBS_FIG_SURFACES ||
                                     s[k].f->kind == RBS_FIG_SPECTRUM_MAP);
            if (h == heavy)
                ord[no++] = k;
        }
    for (size_t k = 0; k < n; k++)
        s[k].done = 0, s[k].rec = NULL;
    size_t next = 0; /* next entry of ord to record */
#pragma omp parallel num_threads(nt) shared(next)
    {
        const int placer = omp_get_thread_num() == 0;
        size_t k = 0; /* the placer's next slot */
        for (;;) {
            if (placer && k < n) {
                int d;
#pragma omp atomic read seq_cst
                d = s[k].done;
                if (d) {
                    if (!cancelled(c) && c->doc.st == RBS_OK)
                        place_slot(c, &s[k]);
                    k++;
                    continue;
                }
            }
            size_t j;
#pragma omp atomic read seq_cst
            j = next;
            if (j < n) {
#pragma omp atomic capture seq_cst
                j = next++;
                if (j < n) {
                    record_one(c, &s[ord[j]], stop);
                    continue;
                }
            }
            if (!placer || k >= n)
                break; /* nothing left to record (and, for the placer, nothing left to place) */
            /* the placer waits for slot k, which another thread is recording */
        }
    }
    free(ord);
}

/* Draw figure a->f into its placed rectangle on the current page: its recording (record_place) replayed.
 * A slot without one was skipped because the stop flag was set. */
static int draw_slot(rbs_report_ctx *c, const fig_slot *a, rbs_error *e2)
{
    rbs_pdfdoc *d = &c->doc;
    if (a->rec_st != RBS_OK) {
        *e2 = a->rec_err;
        return a->rec_st;
    }
    if (!a->rec)
        return rbs_error_set(e2, RBS_EINTR, "interrupted");
    return rbs_canvas_replay(a->rec, d->pdf, d->page, d->fonts, a->x, d->page_h - a->y - a->h, e2);
}

/* Place slot a (planned): its page break, outline entry, the figure and its numbered caption (or the
 * omission statement). */
static void place_slot(rbs_report_ctx *c, const fig_slot *a)
{
    rbs_pdfdoc *d = &c->doc;
    if (d->st)
        return;
    if (a->new_page || !d->page)
        rbs_pdfdoc_new_page(d);
    d->y = a->y;
    if (!a->f) {
        char lead[100];
        snprintf(lead, sizeof lead, "Figure %s omitted:", a->it->name);
        rbs_pdfdoc_para_lead(d, lead, a->cap, 9, 0);
        rbs_pdfdoc_check(d, "a figure omission");
        return;
    }
    if (rbs_report_text_figure_outline(c, a->f->title))
        return;
    char lead[32];
    rbs_error e2;
    rbs_error_clear(&e2);
    int st = draw_slot(c, a, &e2);
    if (st != RBS_OK) {
        d->st = rbs_error_set(d->err, st, "figure %s: %s", a->f->id, e2.msg);
        return;
    }
    if (rbs_pdfdoc_check(d, "a figure"))
        return;
    d->y = a->y + a->h + CAP_GAP;
    snprintf(lead, sizeof lead, "Figure %d.", c->fig_no);
    rbs_pdfdoc_para_box(d, a->cap_w < RBS_REPORT_TEXT_W ? a->x : RBS_REPORT_MARGIN_L, a->cap_w, lead, a->cap,
                        CAP_SIZE);
    if (c->info) {
        c->info->n_figures++;
        if (c->info->n_placed < RBS_REPORT_MAX_OUTLINE) {
            size_t k = c->info->n_placed++;
            snprintf(c->info->placed[k].id, sizeof c->info->placed[k].id, "%s", a->f->id);
            c->info->placed[k].page = d->npages;
            c->info->placed[k].design_w = a->W;
            c->info->placed[k].design_h = a->H;
            c->info->placed[k].w = a->w;
            c->info->placed[k].h = a->h;
        }
    }
    rbs_pdfdoc_check(d, "a figure");
}

/* The slots of the figure items i0 .. i1 (exclusive): one per figure, one per item that stands for none. */
static fig_slot *run_slots(rbs_report_ctx *c, const rbs_figure *figs, const size_t *first, size_t i0, size_t i1,
                           size_t *n)
{
    size_t cnt = 0;
    for (size_t i = i0; i < i1; i++)
        cnt += first[i] == first[i + 1] ? 1 : first[i + 1] - first[i];
    fig_slot *s = calloc(cnt ? cnt : 1, sizeof *s);
    if (!s) {
        rbs_pdfdoc_fail(&c->doc, RBS_ENOMEM, "out of memory");
        return NULL;
    }
    size_t k = 0;
    for (size_t i = i0; i < i1; i++) {
        const rbs_template_item *it = &c->t->items[i];
        if (first[i] == first[i + 1]) {
            s[k].it = it;
            rbs_report_omission_reason(c->r, it->name, s[k].cap, sizeof s[k].cap);
            strncat(s[k].cap, ".", sizeof s[k].cap - strlen(s[k].cap) - 1);
            k++;
        }
        for (size_t f = first[i]; f < first[i + 1]; f++, k++) {
            s[k].it = it;
            s[k].f = &figs[f];
            caption_of(c, &figs[f], s[k].cap, sizeof s[k].cap);
        }
    }
    *n = cnt;
    return s;
}

/* Plan and place a run of figures (any of them an omission). */
static void place_run(rbs_report_ctx *c, fig_slot *s, size_t n)
{
    plan_run(c, s, n);
    if (!cancelled(c) && c->doc.st == RBS_OK)
        record_place(c, s, n);
    for (size_t k = 0; k < n; k++) {
        rbs_canvas_free(s[k].rec);
        s[k].rec = NULL;
    }
    if (n && c->doc.st == RBS_OK) { /* below the lowest slot of the last page (columns end unevenly) */
        size_t k = n - 1;
        while (k > 0 && !s[k].new_page)
            k--;
        for (c->doc.y = 0; k < n; k++)
            c->doc.y = fmax(c->doc.y, slot_end(&s[k]));
    }
}

/* The figure (template name) that shows regressed event e of method m, or NULL. */
static const char *regressed_figure(int m, int e, char *buf, size_t n)
{
    const char *ml = rbs_method_name(m);
    switch (e) {
    case RBS_EV_CRITICAL: return "amplitude";
    case RBS_EV_BIFURCATION: snprintf(buf, n, "bifurcation-%s", ml); return buf;
    case RBS_EV_OIL_WHIRL: snprintf(buf, n, "cascade-y2-%s", ml); return buf;
    case RBS_EV_STABILITY: return "campbell";
    case RBS_EV_SYNC_LOSS: return "floquet";
    }
    return NULL;
}

/* Append name to names[0 .. *nn) unless it is NULL or already there. */
static void add_name(char (*names)[64], size_t *nn, const char *name)
{
    if (!name)
        return;
    for (size_t q = 0; q < *nn; q++)
        if (!strcmp(names[q], name))
            return;
    snprintf(names[(*nn)++], 64, "%s", name);
}

#define MAX_REGRESSED_FIGS 4 /* two pages of figures at most (two when only the critical speed moved) */

/* The figures of the events that regressed (and of a method whose motion type changed: its bifurcation
 * map), each once, at most MAX_REGRESSED_FIGS, sized two to a page; nothing without a regression. */
static void place_regressed(rbs_report_ctx *c)
{
    const rbs_compare *cmp = c->x ? c->x->compare : NULL;
    if (!cmp || !cmp->n_regressions)
        return;
    char names[RBS_NMETHODS * (RBS_NEVENTS + 2)][64];
    size_t nn = 0;
    for (size_t i = 0; i < cmp->n_rows; i++) {
        char b[64];
        if (cmp->rows[i].regression)
            add_name(names, &nn, regressed_figure(cmp->rows[i].method, cmp->rows[i].event, b, sizeof b));
    }
    for (size_t i = 0; i < cmp->n_rows; i++) /* issue 23: a stability event moved: Floquet and Campbell too */
        if (cmp->rows[i].regression && cmp->rows[i].event != RBS_EV_CRITICAL) {
            add_name(names, &nn, "floquet");
            add_name(names, &nn, "campbell");
        }
    for (int o = 0; o < rbs_figkit_nmethods(); o++) { /* traditional, then VP, as before */
        const int m = rbs_figkit_draw_id(o);
        for (size_t k = 0; k < cmp->n_motion; k++)
            if (cmp->motion[k].method == m) {
                char b[64];
                snprintf(b, sizeof b, "bifurcation-%s", rbs_method_name(m));
                add_name(names, &nn, b);
                break;
            }
    }
    rbs_figure figs[MAX_REGRESSED_FIGS];
    rbs_template_item items[MAX_REGRESSED_FIGS];
    fig_slot *s = calloc(MAX_REGRESSED_FIGS, sizeof *s);
    if (!s) {
        rbs_pdfdoc_fail(&c->doc, RBS_ENOMEM, "out of memory");
        return;
    }
    size_t n = 0;
    for (size_t q = 0; q < nn && n < MAX_REGRESSED_FIGS; q++) {
        rbs_figure one[8];
        size_t k = 0;
        rbs_error e2;
        rbs_error_clear(&e2);
        if (rbs_figures_expand(c->r, names[q], one, 8, &k, &e2) != RBS_OK || k == 0)
            continue; /* (a figure these results cannot draw is left out) */
        figs[n] = one[0];
        figs[n].overlay = c->x ? c->x->baseline : NULL; /* issue 23: drawn against the baseline */
        memset(&items[n], 0, sizeof items[n]);
        items[n].type = RBS_TMPL_FIGURE;
        snprintf(items[n].name, sizeof items[n].name, "%s", names[q]);
        s[n].it = &items[n];
        s[n].f = &figs[n];
        s[n].pair = 1;
        caption_of(c, &figs[n], s[n].cap, sizeof s[n].cap);
        n++;
    }
    if (n)
        place_run(c, s, n);
    free(s);
}

/* Footer and "page i of n" on every page. */
static void footers(rbs_report_ctx *c)
{
    rbs_pdfdoc *d = &c->doc;
    for (size_t i = 0; i < d->npages && !d->st; i++) {
        d->page = d->pages[i];
        char l[300], rgt[64];
        snprintf(l, sizeof l, "rbsreport %s — %s — %s", RBS_VERSION, c->r->variant_name, c->t->name);
        snprintf(rgt, sizeof rgt, "page %zu of %zu", i + 1, d->npages);
        rbs_pdfdoc_rgb(d, 0.35, 0.35, 0.35);
        double yb = RBS_REPORT_PAGE_H - 34;
        rbs_pdfdoc_text(d, d->font, 7.5, RBS_REPORT_MARGIN_L, yb, l);
        rbs_pdfdoc_text_right(d, d->font, 7.5, RBS_REPORT_MARGIN_L + RBS_REPORT_TEXT_W, yb, rgt);
        rbs_pdfdoc_rgb(d, 0, 0, 0);
    }
    rbs_pdfdoc_check(d, "page numbers");
}

/* Expand the template's figure items against the data (unknown names are errors before any work):
 * the figures of item i are figs[first[i] .. first[i + 1]). A template whose every item is a figure
 * that these results cannot draw is an error (the first such item is named). */
static int expand_figures(const rbs_results *r, const rbs_template *t, rbs_figure *figs, size_t *first,
                          rbs_error *err)
{
    size_t nf = 0;
    for (size_t i = 0; i < t->n; i++) {
        first[i] = nf;
        if (t->items[i].type != RBS_TMPL_FIGURE)
            continue;
        int st = rbs_figures_expand(r, t->items[i].name, figs, MAX_FIGS, &nf, err);
        if (st != RBS_OK)
            return rbs_error_prefix(err, st, "%s:%d", t->path, t->items[i].line);
    }
    first[t->n] = nf;
    if (nf > 0)
        return RBS_OK;
    for (size_t i = 0; i < t->n; i++)
        if (t->items[i].type != RBS_TMPL_FIGURE)
            return RBS_OK; /* sections: the omissions are stated beside them */
    for (size_t i = 0; i < t->n; i++) {
        char why[300];
        rbs_report_omission_reason(r, t->items[i].name, why, sizeof why);
        return rbs_error_set(err, RBS_EINVAL,
                             "%s:%d: figure \"%s\" cannot be drawn: %s; the template has nothing else to draw, "
                             "so no report was written",
                             t->path, t->items[i].line, t->items[i].name, why);
    }
    return RBS_OK;
}

/* Document set-up: the A4 page and cursor, page mode, dates and the document info. */
static int open_document(rbs_report_ctx *c, rbs_error *err)
{
    int st = rbs_pdfdoc_open(&c->doc, 1, err);
    if (st != RBS_OK)
        return st;
    rbs_pdfdoc *d = &c->doc;
    d->page_w = RBS_REPORT_PAGE_W;
    d->page_h = RBS_REPORT_PAGE_H;
    d->margin_l = RBS_REPORT_MARGIN_L;
    d->margin_t = RBS_REPORT_MARGIN_T;
    d->bottom = RBS_REPORT_PAGE_H - RBS_REPORT_MARGIN_B;
    d->text_w = RBS_REPORT_TEXT_W;
    HPDF_SetPageMode(d->pdf, HPDF_PAGE_MODE_USE_OUTLINE);
    rbs_pdfdoc_dates(d, c->date, sizeof c->date);
    const rbs_results *r = c->r;
    const rbs_template *t = c->t;
    char title[400], subject[300], kw[300], creator[64];
    snprintf(title, sizeof title, "%s — %s", r->variant_name, t->title[0] ? t->title : "rbsreport report");
    snprintf(subject, sizeof subject, "Rotor-bearing-seal dynamics of %s: VP vs traditional seal model", r->variant_name);
    snprintf(kw, sizeof kw, "rotordynamics, annular seal, oil whirl, bifurcation, cascade, %s, %s", r->variant_name, t->name);
    snprintf(creator, sizeof creator, "rbsreport %s", RBS_VERSION);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_TITLE, title);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_SUBJECT, subject);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_KEYWORDS, kw);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_CREATOR, creator);
    HPDF_SetInfoAttr(d->pdf, HPDF_INFO_AUTHOR, creator);
    return rbs_pdfdoc_check(d, "the document info");
}

/* The template's items in order: figures placed (a run of consecutive figure items planned together),
 * sections written. */
static void lay_out(rbs_report_ctx *c, const rbs_figure *figs, const size_t *first)
{
    const rbs_template *t = c->t;
    for (size_t i = 0; i < t->n && !cancelled(c) && c->doc.st == RBS_OK; i++) {
        const rbs_template_item *it = &t->items[i];
        if (it->type == RBS_TMPL_FIGURE) {
            size_t j = i + 1, n = 0;
            while (j < t->n && t->items[j].type == RBS_TMPL_FIGURE)
                j++;
            fig_slot *s = run_slots(c, figs, first, i, j, &n);
            if (s)
                place_run(c, s, n);
            free(s);
            i = j - 1;
            continue;
        }
        /* sections after a figure start on a new page (the next ensure opens it), unless a quarter of the
         * text area or more is left below the figures: the section begins there (issue 23: no page left
         * mostly empty by the page break before the methods) */
        if (it->section != RBS_SEC_TITLE && i > 0 && t->items[i - 1].type == RBS_TMPL_FIGURE) {
            const double text_h = c->doc.bottom - RBS_REPORT_MARGIN_T;
            if (!c->doc.page || c->doc.bottom - c->doc.y < SECTION_ROOM * text_h)
                c->doc.y = RBS_REPORT_PAGE_H;
            else
                c->doc.y += 2 * FIG_GAP;
        }
        if (it->section == RBS_SEC_NIGHTLY)
            rbs_report_nightly_section(c);
        else if (it->section == RBS_SEC_REGRESSED_FIGURES)
            place_regressed(c);
        else
            rbs_report_text_section(c, it->section);
        if (it->section == RBS_SEC_TITLE)
            c->doc.y = RBS_REPORT_PAGE_H; /* nothing else on the title page */
    }
    if (c->doc.st == RBS_OK && c->doc.npages == 0)
        rbs_pdfdoc_new_page(&c->doc);
    if (!cancelled(c) && c->doc.st == RBS_OK)
        footers(c);
    if (!cancelled(c) && c->doc.st == RBS_OK) { /* the deflating of the save, on the figures' threads */
        rbs_error e = RBS_ERROR_INIT;
        if (rbs_canvas_precompress(c->doc.pdf, c->doc.pages, c->doc.npages, c->x ? c->x->threads : 0, &e) != RBS_OK)
            rbs_pdfdoc_fail(&c->doc, e.status, e.msg);
    }
}

/* A shallow copy of r (the arrays shared, never freed through it) with every event absent and no
 * verdict, for results from which no conclusion can be drawn; NULL when out of memory. */
static rbs_results *inconclusive_view(const rbs_results *r)
{
    rbs_results *v = malloc(sizeof *v);
    if (!v)
        return NULL;
    *v = *r;
    rbs_warnings_inconclusive_apply(v); /* the same statement as results.json (rbs_sweep_finish) */
    return v;
}

int rbs_report_build(const rbs_results *r, const rbs_template *t, const rbs_report_extra *extra, unsigned char **out,
                     size_t *len, rbs_report_info *info, rbs_error *err)
{
    if (!r || !t || !out || !len)
        return rbs_error_set(err, RBS_EINVAL, "rbs_report_build: bad argument");
    *out = NULL;
    *len = 0;
    if (info)
        memset(info, 0, sizeof *info);
    rbs_figure *figs = calloc(MAX_FIGS, sizeof *figs);
    size_t *first = calloc(RBS_TMPL_MAX_ITEMS + 1, sizeof *first);
    rbs_report_ctx *c = calloc(1, sizeof *c);
    rbs_results *view = NULL;
    if (!rbs_warnings_conclusive(r, NULL, 0, NULL, NULL) && (view = inconclusive_view(r)) != NULL)
        r = view;
    int st = figs && first && c && (view || rbs_warnings_conclusive(r, NULL, 0, NULL, NULL))
                 ? RBS_OK
                 : rbs_error_set(err, RBS_ENOMEM, "out of memory");
    if (st == RBS_OK)
        st = expand_figures(r, t, figs, first, err);
    if (st == RBS_OK) {
        c->r = r;
        c->x = extra;
        c->t = t;
        c->info = info;
        st = open_document(c, err);
        if (st == RBS_OK) {
            lay_out(c, figs, first);
            st = rbs_pdfdoc_save(&c->doc, out, len);
            if (st == RBS_OK && cancelled(c)) {
                st = rbs_error_set(err, RBS_EINTR, "interrupted while rendering the report");
                free(*out);
                *out = NULL;
                *len = 0;
            }
        }
        if (info && st == RBS_OK) {
            info->pages = c->doc.npages;
            info->text_overflow = c->doc.overflow;
            snprintf(info->text_overflow_first, sizeof info->text_overflow_first, "%s", c->doc.overflow_first);
        }
        rbs_pdfdoc_close(&c->doc);
    }
    free(figs);
    free(first);
    free(c);
    free(view); /* the shallow copy only: its arrays are r's */
    return st;
}

int rbs_report_render(const rbs_results *r, const char *template_name, const char *out_pdf,
                      const rbs_report_extra *extra, rbs_error *err)
{
    if (!r || !out_pdf)
        return rbs_error_set(err, RBS_EINVAL, "rbs_report_render: bad argument");
    const char *name = template_name && *template_name ? template_name
                       : r->template_name[0]           ? r->template_name
                                                       : "design-review";
    rbs_template *t = malloc(sizeof *t);
    if (!t)
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    int st = rbs_template_load(t, name, err);
    unsigned char *pdf = NULL;
    size_t len = 0;
    if (st == RBS_OK)
        st = rbs_report_build(r, t, extra, &pdf, &len, NULL, err);
    if (st == RBS_OK)
        st = rbs_results_write_atomic(out_pdf, pdf, len, err);
    free(pdf);
    free(t);
    return st;
}

