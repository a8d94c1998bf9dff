/* report.c — the PDF comparison report (SPEC §7, issue 4) with libharu.
 *
 * Purpose: one A4 document per variant that a design review can read the three events of both seal
 * models off, with every figure needed to defend them: title page, summary (event table VP vs traditional,
 * difference, the paper's Table 2 for paper-geometry, a generated text stating what moved and why it
 * matters, the seal-to-shaft stiffness ratio, absent events with their reason), model and parameter tables,
 * the samples table and RBF quality, numbered figures with captions, a methods page and a warnings section.
 * The template (rbs/template.h) chooses which sections and figures appear and in which order.
 *
 * Method
 *   - Layout: a cursor runs down the page (margins 20 mm, text width 170 mm); paragraphs are wrapped by
 *     measuring words with HPDF_Font_TextWidth; tables repeat their header after a page break; headings
 *     keep at least a few lines with them. Page numbers and the footer are written after the last page,
 *     when the count is known (libharu keeps every page's content stream open until saving).
 *   - Figures: rbs_export_raster draws each figure with cairo into an RGB raster at 200 dpi at its placed
 *     size (170 mm wide), embedded with HPDF_LoadRawImageFromMem; HPDF_COMP_ALL Flate-compresses images,
 *     text and fonts.
 *   - Text: DejaVu Sans / Bold / Mono from Debian, embedded TrueType with UTF-8 encoding, so Ω, ε, τ print
 *     and the text is searchable.
 *   - Errors: an HPDF_Error_Handler records the first libharu error (code, detail) in the context; it is
 *     checked after each block and turned into RBS_ELIB with a message, never ignored.
 *   - Reproducibility: creation and modification dates from SOURCE_DATE_EPOCH (else now); no encryption,
 *     so libharu writes no time-based /ID; everything else is a function of the results and the template.
 *   - Output: HPDF_SaveToStream into memory, then an atomic write (temporary file + fsync + rename).
 *
 * References: libharu 2.3 API; SPEC §5 (event definitions), §10 (shipped variants); paper Table 2. */
#include "rbs/report.h"

#include <hpdf.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "rbs/captions.h"
#include "rbs/export.h"
#include "rbs/fig_events.h"
#include "rbs/figkit.h"
#include "rbs/figures.h"
#include "rbs/model.h"
#include "rbs/sim.h"
#include "rbs/version.h"

#define FONT_REGULAR "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#define FONT_BOLD "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"
#define FONT_MONO "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"

#define PAGE_W 595.276
#define PAGE_H 841.890
#define MARGIN_L 56.693
#define MARGIN_T 56.693
#define MARGIN_B 62.0
#define TEXT_W 481.890
#define FIG_DPI 200.0
#define MAX_FIGS 256

typedef struct rep {
    HPDF_Doc pdf;
    HPDF_Font font, bold, mono;
    HPDF_Page page;
    double y; /* cursor from the top of the page [pt] */
    HPDF_Page *pages;
    size_t npages, cap;
    /* libharu error state (filled by the handler) */
    HPDF_STATUS code, detail;
    int failed;
    const rbs_results *r;
    const rbs_report_extra *x;
    const rbs_template *t;
    int fig_no, tab_no;
    HPDF_Outline fig_parent;
    HPDF_Encoder enc;
    rbs_report_info *info;
    rbs_error *err;
    int st;
    char date[64];
} rep;

static void on_error(HPDF_STATUS code, HPDF_STATUS detail, void *ud)
{
    rep *c = ud;
    if (!c->failed) {
        c->code = code;
        c->detail = detail;
    }
    c->failed = 1;
}

/* After a block of libharu calls: turn a recorded error into the context's status. */
static int hcheck(rep *c, const char *what)
{
    if (c->st == RBS_OK && c->failed)
        c->st = rbs_error_set(c->err, RBS_ELIB, "libharu error 0x%04X (detail %u) while writing %s", (unsigned)c->code,
                              (unsigned)c->detail, what);
    return c->st;
}

static int fail(rep *c, int status, const char *msg)
{
    if (c->st == RBS_OK)
        c->st = rbs_error_set(c->err, status, "%s", msg);
    return c->st;
}

/* ------------------------------------------------------------------------------------------------ */
/* pages and text                                                                                   */

static double bottom_limit(void)
{
    return PAGE_H - MARGIN_B;
}

static void new_page(rep *c)
{
    if (c->st)
        return;
    HPDF_Page p = HPDF_AddPage(c->pdf);
    if (!p) {
        hcheck(c, "a new page");
        return;
    }
    HPDF_Page_SetWidth(p, (HPDF_REAL)PAGE_W);
    HPDF_Page_SetHeight(p, (HPDF_REAL)PAGE_H);
    if (c->npages == c->cap) {
        size_t nc = c->cap ? c->cap * 2 : 32;
        HPDF_Page *np = realloc(c->pages, nc * sizeof *np);
        if (!np) {
            fail(c, RBS_ENOMEM, "out of memory");
            return;
        }
        c->pages = np;
        c->cap = nc;
    }
    c->pages[c->npages++] = p;
    c->page = p;
    c->y = MARGIN_T;
}

static void ensure(rep *c, double h)
{
    if (!c->page || c->y + h > bottom_limit())
        new_page(c);
}

static double text_width(HPDF_Font f, double size, const char *s, size_t len)
{
    if (len == 0)
        return 0;
    HPDF_TextWidth tw = HPDF_Font_TextWidth(f, (const HPDF_BYTE *)s, (HPDF_UINT)len);
    return (double)tw.width * size / 1000.0;
}

/* Text with its top at y (from the page top). */
static void text_at(rep *c, HPDF_Font f, double size, double x, double ytop, const char *s)
{
    if (c->st || !s || !*s)
        return;
    HPDF_Page_BeginText(c->page);
    HPDF_Page_SetFontAndSize(c->page, f, (HPDF_REAL)size);
    HPDF_Page_TextOut(c->page, (HPDF_REAL)x, (HPDF_REAL)(PAGE_H - ytop - size * 0.8), s);
    HPDF_Page_EndText(c->page);
}

static void text_right(rep *c, HPDF_Font f, double size, double xr, double ytop, const char *s)
{
    text_at(c, f, size, xr - text_width(f, size, s, strlen(s)), ytop, s);
}

static void rgb(rep *c, double r, double g, double b)
{
    HPDF_Page_SetRGBFill(c->page, (HPDF_REAL)r, (HPDF_REAL)g, (HPDF_REAL)b);
}

static void hline(rep *c, double x0, double x1, double y, double lw)
{
    if (c->st)
        return;
    HPDF_Page_SetLineWidth(c->page, (HPDF_REAL)lw);
    HPDF_Page_MoveTo(c->page, (HPDF_REAL)x0, (HPDF_REAL)(PAGE_H - y));
    HPDF_Page_LineTo(c->page, (HPDF_REAL)x1, (HPDF_REAL)(PAGE_H - y));
    HPDF_Page_Stroke(c->page);
}

/* Wrapped paragraph at the cursor: an optional bold lead-in, then text. Page breaks between lines. */
static void para_lead(rep *c, const char *lead, const char *s, double size, double indent)
{
    if (c->st)
        return;
    double lead_h = size * 1.32;
    double x0 = MARGIN_L + indent, w = TEXT_W - indent;
    double lw = lead && *lead ? text_width(c->bold, size, lead, strlen(lead)) + size * 0.3 : 0;
    const char *p = s ? s : "";
    int first = 1;
    while (first || *p) {
        double avail = w - (first ? lw : 0);
        /* longest prefix of whole words that fits */
        const char *q = p, *last_fit = NULL;
        while (*q) {
            const char *e = q;
            while (*e && *e != ' ')
                e++;
            if (text_width(c->font, size, p, (size_t)(e - p)) > avail && last_fit)
                break;
            last_fit = e;
            if (text_width(c->font, size, p, (size_t)(e - p)) > avail)
                break; /* a single word longer than the line: break it anyway */
            q = *e ? e + 1 : e;
        }
        if (!last_fit)
            last_fit = q;
        ensure(c, lead_h);
        if (first && lw > 0)
            text_at(c, c->bold, size, x0, c->y, lead);
        size_t n = (size_t)(last_fit - p);
        char line[2048];
        if (n >= sizeof line)
            n = sizeof line - 1;
        memcpy(line, p, n);
        line[n] = '\0';
        text_at(c, c->font, size, x0 + (first ? lw : 0), c->y, line);
        c->y += lead_h;
        p = last_fit;
        while (*p == ' ')
            p++;
        first = 0;
    }
}

static void para(rep *c, const char *s, double size)
{
    para_lead(c, NULL, s, size, 0);
}

static void gap(rep *c, double h)
{
    c->y += h;
}

static void outline_add(rep *c, HPDF_Outline parent, const char *title, int level)
{
    if (c->st)
        return;
    HPDF_Outline o = HPDF_CreateOutline(c->pdf, parent, title, c->enc);
    if (o) {
        HPDF_Destination d = HPDF_Page_CreateDestination(c->page);
        if (d) {
            HPDF_Destination_SetXYZ(d, 0, (HPDF_REAL)(PAGE_H - c->y + 12), 1);
            HPDF_Outline_SetDestination(o, d);
        }
    }
    hcheck(c, "the outline");
    if (c->info && c->info->n_outline < RBS_REPORT_MAX_OUTLINE) {
        size_t k = c->info->n_outline++;
        snprintf(c->info->outline[k].title, sizeof c->info->outline[k].title, "%s", title);
        c->info->outline[k].page = c->npages;
        c->info->outline[k].level = level;
    }
}

static void heading(rep *c, const char *title, int outline)
{
    ensure(c, 70);
    if (c->y > MARGIN_T + 1)
        gap(c, 10);
    if (outline)
        outline_add(c, NULL, title, 0);
    text_at(c, c->bold, 14, MARGIN_L, c->y, title);
    c->y += 20;
}

static void subheading(rep *c, const char *title)
{
    ensure(c, 50);
    gap(c, 4);
    text_at(c, c->bold, 10.5, MARGIN_L, c->y, title);
    c->y += 15;
}

/* ------------------------------------------------------------------------------------------------ */
/* tables                                                                                           */

typedef struct table {
    int ncol;
    double w[8];       /* column widths [pt] */
    int right[8];      /* 1: right aligned */
    const char *head[8];
    double size;
} table;

static void table_head(rep *c, const table *t)
{
    double x = MARGIN_L;
    hline(c, MARGIN_L, MARGIN_L + TEXT_W, c->y, 0.8);
    c->y += 3;
    for (int k = 0; k < t->ncol; k++) {
        if (t->right[k])
            text_right(c, c->bold, t->size, x + t->w[k] - 3, c->y, t->head[k]);
        else
            text_at(c, c->bold, t->size, x + 3, c->y, t->head[k]);
        x += t->w[k];
    }
    c->y += t->size * 1.35 + 1;
    hline(c, MARGIN_L, MARGIN_L + TEXT_W, c->y, 0.4);
    c->y += 3;
}

static void table_begin(rep *c, const table *t, const char *caption)
{
    ensure(c, 60);
    if (caption) {
        char lead[32];
        snprintf(lead, sizeof lead, "Table %d.", ++c->tab_no);
        para_lead(c, lead, caption, 9, 0);
        gap(c, 2);
    }
    table_head(c, t);
}

static void table_row(rep *c, const table *t, const char *const *cells)
{
    double rh = t->size * 1.35;
    if (c->y + rh > bottom_limit()) {
        hline(c, MARGIN_L, MARGIN_L + TEXT_W, c->y, 0.4);
        new_page(c);
        table_head(c, t);
    }
    double x = MARGIN_L;
    for (int k = 0; k < t->ncol; k++) {
        const char *s = cells[k] ? cells[k] : "";
        HPDF_Font f = c->font;
        if (t->right[k])
            text_right(c, f, t->size, x + t->w[k] - 3, c->y, s);
        else
            text_at(c, f, t->size, x + 3, c->y, s);
        x += t->w[k];
    }
    c->y += rh;
}

static void table_end(rep *c)
{
    hline(c, MARGIN_L, MARGIN_L + TEXT_W, c->y + 1, 0.8);
    c->y += 10;
}

/* ------------------------------------------------------------------------------------------------ */
/* numbers                                                                                          */

static void fnum(char *b, size_t n, double v, int dec)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else {
        snprintf(b, n, "%.*f", dec, v);
        if (!strncmp(b, "-", 1)) {
            char t[64];
            snprintf(t, sizeof t, "−%s", b + 1);
            snprintf(b, n, "%s", t);
        }
    }
}

static void fsigned(char *b, size_t n, double v, int dec)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else if (v > 0) {
        char t[64];
        snprintf(t, sizeof t, "%.*f", dec, v);
        snprintf(b, n, "+%s", t);
    } else
        fnum(b, n, v, dec);
}

static const rbs_method_result *M(const rep *c, int method)
{
    return c->r->methods[method].present ? &c->r->methods[method] : NULL;
}

static double ev(const rep *c, int method, int e)
{
    const rbs_method_result *m = M(c, method);
    return m ? m->events[e].value : NAN;
}

static const char *const EVENT_NAME[RBS_NEVENTS] = {"First critical speed", "Bifurcation point (loss of period-1)",
                                              "Oil-film instability (oil whirl)", "Linear stability threshold"};
static const char *const EVENT_LOWER[RBS_NEVENTS] = {"first critical speed", "bifurcation point", "oil-film instability",
                                               "linear stability threshold"};

/* The samples' provenance note without a leading "STAND-IN, NOT CFD." (the report prints that itself). */
static const char *note_tail(const rbs_results *r)
{
    const char *p = r->samples_note;
    static const char PFX[] = "stand-in, not cfd";
    if (!strncasecmp(p, PFX, sizeof PFX - 1)) {
        p += sizeof PFX - 1;
        while (*p == '.' || *p == ' ' || *p == ':' || *p == ';')
            p++;
    }
    return p;
}

static int is_paper(const rep *c)
{
    return !strcmp(c->r->variant_name, "paper-geometry");
}

/* ------------------------------------------------------------------------------------------------ */
/* sections                                                                                         */

static void sec_title(rep *c)
{
    const rbs_results *r = c->r;
    new_page(c);
    outline_add(c, NULL, "Title page", 0);
    c->y = 150;
    const char *kind = c->t->title[0] ? c->t->title : "Rotor–bearing–seal report";
    text_at(c, c->font, 13, MARGIN_L, c->y, kind);
    c->y += 26;
    text_at(c, c->bold, 26, MARGIN_L, c->y, r->variant_name);
    c->y += 40;
    para(c, r->variant_description[0] ? r->variant_description : "(no description)", 12);
    gap(c, 16);
    hline(c, MARGIN_L, MARGIN_L + TEXT_W, c->y, 0.6);
    gap(c, 10);
    char b[1024];
    snprintf(b, sizeof b, "Comparison of the varying-parameter (VP) seal model with the traditional "
                          "constant-coefficient model: first critical speed, bifurcation point, oil-film instability "
                          "and linear stability threshold (after Machines 2022, 10(12), 1238).");
    para(c, b, 10);
    gap(c, 10);
    snprintf(b, sizeof b, "%s", c->date);
    para_lead(c, "Date:", b, 10, 0);
    snprintf(b, sizeof b, "rbsreport %s (results written by rbsreport %s)", RBS_VERSION, r->tool_version);
    para_lead(c, "Tool:", b, 10, 0);
    snprintf(b, sizeof b, "%s (%s)", c->t->name, c->t->path);
    para_lead(c, "Template:", b, 10, 0);
    gap(c, 8);
    text_at(c, c->bold, 10, MARGIN_L, c->y, "Inputs (SHA-256)");
    c->y += 15;
    para_lead(c, "Variant:", r->variant_path, 9.5, 0);
    text_at(c, c->mono, 8.5, MARGIN_L + 12, c->y, r->ini_sha256[0] ? r->ini_sha256 : "(not recorded)");
    c->y += 14;
    para_lead(c, "Samples:", r->samples_path, 9.5, 0);
    text_at(c, c->mono, 8.5, MARGIN_L + 12, c->y, r->samples_sha256[0] ? r->samples_sha256 : "(not recorded)");
    c->y += 18;
    snprintf(b, sizeof b, "%g–%g rad/s in steps of %g rad/s, %s; %u revolutions per speed, %u discarded as transient; "
                          "relative tolerance %.0e.",
             r->start, r->stop, r->step, rbs_figkit_mode_text(r->mode), r->revolutions, r->transient, r->tolerance);
    para_lead(c, "Sweep:", b, 9.5, 0);
    gap(c, 14);
    if (r->samples_stand_in) {
        snprintf(b, sizeof b, "the VP seal samples used here are a STAND-IN, NOT CFD results. %s",
                 note_tail(r)[0] ? note_tail(r) : "(no provenance note in the samples file)");
        para_lead(c, "Notice:", b, 9.5, 0);
        gap(c, 4);
    }
    para_lead(c, "Note:",
              "the rotor and bearing values of the shipped variants are engineering choices for a 37–39 kg pump "
              "rotor on plain short journal bearings; the paper publishes none (SPEC §10).",
              9.5, 0);
    hcheck(c, "the title page");
}

static void event_table(rep *c)
{
    int paper = is_paper(c);
    table t = {.ncol = paper ? 6 : 4, .size = 9};
    static const char *const H6[6] = {"event [rad/s]", "VP", "traditional", "VP − trad.", "paper VP", "paper trad."};
    for (int k = 0; k < t.ncol; k++) {
        t.head[k] = H6[k];
        t.right[k] = k > 0;
    }
    t.w[0] = paper ? 150 : 250;
    for (int k = 1; k < t.ncol; k++)
        t.w[k] = (TEXT_W - t.w[0]) / (t.ncol - 1);
    table_begin(c, &t,
                paper ? "Events of both methods; the last two columns are the paper's Table 2 (its CFD-based VP "
                        "and constant-coefficient results)."
                      : "Events of both methods ( — : not in the swept range; the reason is given below).");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        char a[32], b[32], d[32], p1[32], p2[32];
        double v = ev(c, RBS_METHOD_VP, e), tr = ev(c, RBS_METHOD_TRAD, e);
        fnum(a, sizeof a, v, 1);
        fnum(b, sizeof b, tr, 1);
        fsigned(d, sizeof d, v - tr, 1);
        fnum(p1, sizeof p1, rbs_fig_events_paper_value(e, RBS_METHOD_VP), 0);
        fnum(p2, sizeof p2, rbs_fig_events_paper_value(e, RBS_METHOD_TRAD), 0);
        const char *cells[6] = {EVENT_LOWER[e], a, b, d, p1, p2};
        table_row(c, &t, cells);
    }
    {
        char a[32], b[32], d[32];
        double v = M(c, RBS_METHOD_VP) ? M(c, RBS_METHOD_VP)->linear_critical : NAN;
        double tr = M(c, RBS_METHOD_TRAD) ? M(c, RBS_METHOD_TRAD)->linear_critical : NAN;
        fnum(a, sizeof a, v, 1);
        fnum(b, sizeof b, tr, 1);
        fsigned(d, sizeof d, v - tr, 1);
        const char *cells[6] = {"(linearised critical speed)", a, b, d, "—", "—"};
        table_row(c, &t, cells);
    }
    table_end(c);
}

static void moved_sentence(rep *c, int e, char *out, size_t len)
{
    double v = ev(c, RBS_METHOD_VP, e), t = ev(c, RBS_METHOD_TRAD, e);
    char a[32], b[32];
    fnum(a, sizeof a, v, 0);
    fnum(b, sizeof b, t, 0);
    if (!M(c, RBS_METHOD_VP) || !M(c, RBS_METHOD_TRAD)) {
        snprintf(out, len, "%s: %s rad/s (one method only).", EVENT_NAME[e],
                 M(c, RBS_METHOD_VP) ? a : b);
        return;
    }
    if (isfinite(v) && isfinite(t)) {
        double d = v - t, rel = t != 0 ? 100.0 * d / t : NAN;
        char rs[32];
        fsigned(rs, sizeof rs, rel, 1);
        if (fabs(d) < 0.5 * c->r->step)
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — the methods agree to within half a speed "
                               "step (%g rad/s).",
                     EVENT_NAME[e], a, b, c->r->step);
        else if (fabs(d) <= c->r->step + 1e-9 && e != RBS_EV_CRITICAL && e != RBS_EV_STABILITY)
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — one speed step apart (%g rad/s), the "
                               "resolution of this sweep: a finer step is needed to tell whether it moved.",
                     EVENT_NAME[e], a, b, c->r->step);
        else
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — the VP model moves it %s by %.0f rad/s "
                               "(%s %%).",
                     EVENT_NAME[e], a, b, d > 0 ? "up" : "down", fabs(d), rs);
    } else if (isfinite(v))
        snprintf(out, len, "%s: VP %s rad/s; the traditional model shows none in the swept range.", EVENT_NAME[e], a);
    else if (isfinite(t))
        snprintf(out, len, "%s: traditional %s rad/s; the VP model shows none in the swept range.", EVENT_NAME[e], b);
    else
        snprintf(out, len, "%s: neither model shows one in the swept range.", EVENT_NAME[e]);
}

static void sec_summary(rep *c)
{
    const rbs_results *r = c->r;
    heading(c, "Summary", 1);
    event_table(c);
    char b[2048];
    /* what moved */
    subheading(c, "What moved");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        moved_sentence(c, e, b, sizeof b);
        para_lead(c, "•", b, 9.5, 0);
    }
    gap(c, 4);
    subheading(c, "Why it matters");
    double bv = ev(c, RBS_METHOD_VP, RBS_EV_BIFURCATION), bt = ev(c, RBS_METHOD_TRAD, RBS_EV_BIFURCATION);
    double wv = ev(c, RBS_METHOD_VP, RBS_EV_OIL_WHIRL), wt = ev(c, RBS_METHOD_TRAD, RBS_EV_OIL_WHIRL);
    para(c,
         "The bifurcation point ends the speed range with a synchronous, period-1 orbit: above it the rotor "
         "whirls sub-synchronously. The oil-film instability marks the onset of a large half-frequency journal "
         "whirl that limits continuous operation. The seal model decides where both lie, because the seal's "
         "stiffness, damping and swirl (τ) feed the rotor's first mode.",
         9.5);
    if (isfinite(bv) && isfinite(bt) && fabs(bv - bt) > r->step + 1e-9) {
        snprintf(b, sizeof b,
                 "Designed with the constant-coefficient model, the period-1 range would be taken to end at %.0f "
                 "rad/s instead of %.0f rad/s: the traditional model %s the margin to the bifurcation by %.0f rad/s.",
                 bt, bv, bv > bt ? "understates (is conservative about)" : "overstates", fabs(bv - bt));
        para(c, b, 9.5);
    }
    if (isfinite(wv) && isfinite(wt) && fabs(wv - wt) > r->step + 1e-9) {
        snprintf(b, sizeof b,
                 "For oil whirl the traditional model predicts %.0f rad/s against %.0f rad/s with VP: it %s the "
                 "whirl-free range by %.0f rad/s (%.1f %%).",
                 wt, wv, wv > wt ? "understates" : "overstates", fabs(wv - wt), 100.0 * fabs(wv - wt) / wt);
        para(c, b, 9.5);
    }
    for (int e = RBS_EV_BIFURCATION; e <= RBS_EV_OIL_WHIRL; e++) {
        double v = ev(c, RBS_METHOD_VP, e), t = ev(c, RBS_METHOD_TRAD, e);
        if (!M(c, RBS_METHOD_VP) || !M(c, RBS_METHOD_TRAD) || isfinite(v) == isfinite(t))
            continue;
        snprintf(b, sizeof b,
                 isfinite(v) ? "The VP model finds the %s at %.0f rad/s where the traditional model finds none in the "
                               "swept range: a design checked with the constant-coefficient model alone would miss it."
                             : "The traditional model finds the %s at %.0f rad/s where the VP model finds none in the "
                               "swept range: the constant-coefficient model is conservative here.",
                 EVENT_LOWER[e], isfinite(v) ? v : t);
        para(c, b, 9.5);
    }
    {
        int moved = 0;
        for (int e = 0; e < RBS_NEVENTS; e++) {
            double v = ev(c, RBS_METHOD_VP, e), t = ev(c, RBS_METHOD_TRAD, e);
            if (isfinite(v) != isfinite(t) || (isfinite(v) && fabs(v - t) >= 0.5 * r->step))
                moved = 1;
        }
        if (!moved && M(c, RBS_METHOD_VP) && M(c, RBS_METHOD_TRAD)) {
            snprintf(b, sizeof b,
                     "Here the two seal models agree on every event to within half a speed step (%g rad/s)%s.", r->step,
                     isfinite(r->seal_shaft_ratio) && r->seal_shaft_ratio < 0.05
                         ? ": the seal is too weak against the shaft for its model to matter (see the stiffness ratio below)"
                         : "");
            para(c, b, 9.5);
        }
    }
    double lv = ev(c, RBS_METHOD_VP, RBS_EV_STABILITY), lt = ev(c, RBS_METHOD_TRAD, RBS_EV_STABILITY);
    if (isfinite(lv) || isfinite(lt)) {
        char a1[32], a2[32];
        fnum(a1, sizeof a1, lv, 0);
        fnum(a2, sizeof a2, lt, 0);
        snprintf(b, sizeof b,
                 "The linearised models lose stability at %s rad/s (VP) and %s rad/s (traditional); a time-domain "
                 "bifurcation near that speed is the expected Hopf bifurcation of the static equilibrium, one far "
                 "from it points at a nonlinear (amplitude-dependent) mechanism.",
                 a1, a2);
        para(c, b, 9.5);
    }
    gap(c, 4);
    subheading(c, "Seal-to-shaft stiffness ratio");
    double q = r->seal_shaft_ratio;
    if (isfinite(q)) {
        const char *verdict = q < 0.05 ? "the seal force is only a small part of the shaft's restoring force, so the VP "
                                         "and traditional models are expected to nearly coincide"
                              : q < 0.2 ? "the seal is a noticeable, second-order part of the dynamics"
                                        : "the seal is a first-order part of the dynamics, so the choice of seal model "
                                          "matters";
        snprintf(b, sizeof b,
                 "K0 (traditional, ε = 0, mid-sweep speed) / (k1 + k2) = %.3g (%.1f %%): %s.", q, 100 * q, verdict);
    } else
        snprintf(b, sizeof b, "not recorded in the results.");
    para(c, b, 9.5);
    /* absent events */
    int any = 0;
    for (int m = 0; m < 2; m++) {
        int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr)
            continue;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (!isfinite(mr->events[e].value)) {
                if (!any) {
                    gap(c, 4);
                    subheading(c, "Absent events");
                }
                any = 1;
                snprintf(b, sizeof b, "%s, %s method: %s.", EVENT_NAME[e], rbs_figkit_method_label(method),
                         mr->events[e].reason[0] ? mr->events[e].reason : "not found in the swept range");
                para_lead(c, "•", b, 9.5, 0);
            }
    }
    if (!M(c, RBS_METHOD_VP) || !M(c, RBS_METHOD_TRAD)) {
        gap(c, 4);
        para(c, M(c, RBS_METHOD_VP) ? "Only the VP method was run; the comparison columns are empty."
                                    : "Only the traditional method was run; the comparison columns are empty.",
             9.5);
    }
    if (r->samples_stand_in) {
        gap(c, 4);
        para_lead(c, "Stand-in samples:",
                  "the VP results rest on a stand-in samples table, not on CFD (its provenance is on the title page "
                  "and in the samples section). Replace it with CFD results in the same columns before drawing "
                  "design conclusions from the VP column.",
                  9.5, 0);
    }
    if (is_paper(c)) {
        gap(c, 4);
        para_lead(c, "Paper reference:",
                  "the paper's Table 2 gives VP 300 / 880 / 1400 rad/s and traditional 300 / 710 / 1360 rad/s for the "
                  "critical speed, bifurcation point and oil-film instability. Its rotor and bearing data are not "
                  "published, so the numbers here come from engineering choices and are not expected to match.",
                  9.5, 0);
    }
    hcheck(c, "the summary");
}

static void sec_events(rep *c)
{
    heading(c, "Events: rules and evidence", 1);
    char b[1200];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        subheading(c, EVENT_NAME[e]);
        const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
        const char *rv = v ? v->events[e].rule : "", *rt = t ? t->events[e].rule : "";
        if (v && t && strcmp(rv, rt)) {
            para_lead(c, "Rule (VP):", rv[0] ? rv : "(not recorded)", 9, 0);
            para_lead(c, "Rule (traditional):", rt[0] ? rt : "(not recorded)", 9, 0);
        } else
            para_lead(c, "Rule:", (v ? rv : rt)[0] ? (v ? rv : rt) : "(not recorded)", 9, 0);
        for (int m = 0; m < 2; m++) {
            int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
            const rbs_method_result *mr = M(c, method);
            if (!mr)
                continue;
            char val[32];
            fnum(val, sizeof val, mr->events[e].value, 1);
            if (isfinite(mr->events[e].value))
                snprintf(b, sizeof b, "%s rad/s. Evidence: %s", val,
                         mr->events[e].evidence[0] ? mr->events[e].evidence : "(not recorded)");
            else
                snprintf(b, sizeof b, "absent: %s. %s", mr->events[e].reason[0] ? mr->events[e].reason : "not found",
                         mr->events[e].evidence);
            char lead[32];
            snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
            para_lead(c, lead, b, 9, 10);
        }
        gap(c, 3);
    }
    hcheck(c, "the events section");
}

static void sec_regressions(rep *c)
{
    heading(c, "Regressions against the baseline", 1);
    const rbs_compare *cmp = c->x ? c->x->compare : NULL;
    char b[1024];
    if (!cmp) {
        para(c,
             "No baseline comparison was supplied, so nothing is flagged here (compare a run against a baseline "
             "with rbsreport run --baseline DIR or rbsreport compare CUR.json BASE.json).",
             9.5);
        hcheck(c, "the regressions section");
        return;
    }
    snprintf(b, sizeof b, "%s; an event counts as moved when it shifts by more than %g rad/s, appears or disappears.",
             c->x->baseline_label ? c->x->baseline_label : "baseline results", cmp->max_shift);
    para_lead(c, "Baseline:", b, 9.5, 0);
    if (cmp->ini_changed || cmp->samples_changed || cmp->version_changed || cmp->settings_changed) {
        snprintf(b, sizeof b, "%s%s%s%s%s", cmp->ini_changed ? "variant file changed; " : "",
                 cmp->samples_changed ? "samples file changed; " : "",
                 cmp->version_changed ? "tool version changed; " : "",
                 cmp->settings_changed ? "sweep settings changed: " : "", cmp->settings_changed ? cmp->settings_note : "");
        para_lead(c, "Inputs:", b, 9.5, 0);
    }
    snprintf(b, sizeof b, "%zu regression%s.", cmp->n_regressions, cmp->n_regressions == 1 ? "" : "s");
    para_lead(c, "Result:", b, 9.5, 0);
    gap(c, 4);
    table t = {.ncol = 6, .size = 8.5};
    static const char *const H[6] = {"method / event", "now", "baseline", "change", "status", ""};
    for (int k = 0; k < 6; k++) {
        t.head[k] = H[k];
        t.right[k] = k >= 1 && k <= 3;
    }
    t.w[0] = 180;
    t.w[1] = t.w[2] = t.w[3] = 62;
    t.w[4] = 115;
    t.w[5] = TEXT_W - 180 - 3 * 62 - 115;
    table_begin(c, &t, "Events now and in the baseline [rad/s]; regressions first.");
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < cmp->n_rows; i++) {
            const rbs_compare_event *e = &cmp->rows[i];
            if ((pass == 0) != (e->regression != 0))
                continue;
            char name[96], a[32], bb[32], d[32];
            snprintf(name, sizeof name, "%s: %s", rbs_figkit_method_label(e->method), EVENT_LOWER[e->event]);
            fnum(a, sizeof a, e->current, 1);
            fnum(bb, sizeof bb, e->baseline, 1);
            fsigned(d, sizeof d, e->change, 1);
            const char *cells[6] = {name, a, bb, d, rbs_compare_status_name(e->status), e->regression ? "REGRESSION" : ""};
            table_row(c, &t, cells);
        }
    table_end(c);
    if (cmp->n_motion) {
        subheading(c, "Motion type changes (regressions)");
        for (size_t i = 0; i < cmp->n_motion && i < 60; i++) {
            const rbs_compare_motion *mo = &cmp->motion[i];
            snprintf(b, sizeof b, "%s at %.0f rad/s: %s (baseline %s)", rbs_figkit_method_label(mo->method), mo->speed,
                     rbs_motion_name(mo->current), rbs_motion_name(mo->baseline));
            para_lead(c, "•", b, 9, 0);
        }
        if (cmp->n_motion > 60) {
            snprintf(b, sizeof b, "… and %zu more.", cmp->n_motion - 60);
            para(c, b, 9);
        }
    }
    hcheck(c, "the regressions section");
}

/* "2×10⁻⁵" with Unicode superscripts (DejaVu has them). */
static void sci_text(char *b, size_t n, double v)
{
    static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    int e = (int)floor(log10(fabs(v)));
    double m = v / pow(10.0, e);
    if (fabs(m) >= 9.99995) { /* rounding of the mantissa */
        m /= 10;
        e++;
    }
    char mm[32], t[64] = "";
    snprintf(mm, sizeof mm, "%.4g", fabs(m));
    if (v < 0)
        strncat(t, "−", sizeof t - strlen(t) - 1);
    if (strcmp(mm, "1"))
        snprintf(t + strlen(t), sizeof t - strlen(t), "%s×", mm);
    strncat(t, "10", sizeof t - strlen(t) - 1);
    if (e < 0)
        strncat(t, "⁻", sizeof t - strlen(t) - 1);
    char digits[16];
    snprintf(digits, sizeof digits, "%d", abs(e));
    for (const char *p = digits; *p; p++)
        strncat(t, SUP[*p - '0'], sizeof t - strlen(t) - 1);
    snprintf(b, n, "%s", t);
}

static void fmt_param(char *b, size_t n, double v)
{
    if (!isfinite(v))
        snprintf(b, n, "—");
    else if (v != 0 && (fabs(v) < 1e-3 || fabs(v) >= 1e6))
        sci_text(b, n, v);
    else {
        char t[48];
        snprintf(t, sizeof t, "%.6g", v);
        if (t[0] == '-')
            snprintf(b, n, "−%s", t + 1);
        else
            snprintf(b, n, "%s", t);
    }
}

/* Units as printed: "m/s^2" -> "m/s²", "kg/m^3" -> "kg/m³", "-" -> "–" (dimensionless). */
static void fmt_unit(char *b, size_t n, const char *u)
{
    if (!strcmp(u, "-")) {
        snprintf(b, n, "–");
        return;
    }
    b[0] = '\0';
    for (const char *p = u; *p; p++) {
        const char *add = NULL;
        char one[2] = {*p, 0};
        if (p[0] == '^' && p[1] == '2') {
            add = "²";
            p++;
        } else if (p[0] == '^' && p[1] == '3') {
            add = "³";
            p++;
        } else
            add = one;
        strncat(b, add, n - strlen(b) - 1);
    }
}

static void sec_model(rep *c)
{
    const rbs_results *r = c->r;
    heading(c, "Model and parameters", 1);
    para(c,
         "Three concentrated masses (disk with the seal, two journals) on a massless shaft of stiffness k1, k2, "
         "plain short journal bearings (Capone's closed-form force) and the seal force of Childs' short-seal "
         "solution of Hirs' equations (SPEC §3). The traditional method keeps v_z and z constant and "
         "τ = τ0 (1 − ε)^b; the VP method reads v_z, z and τ at every step from RBF surfaces over (ε, ω).",
         9.5);
    char b[512];
    snprintf(b, sizeof b, "E = (1 + z) / (2 (1 + z + %s)) — %s.", r->e_formula_paper ? "2σ" : "Bσ",
             r->e_formula_paper ? "as printed in the paper (seal.e_formula = paper)"
                                : "Childs' form (the paper prints 2σ; seal.e_formula = childs)");
    para_lead(c, "Seal E factor:", b, 9.5, 0);
    para_lead(c, "Engineering choices:",
              "the paper publishes no rotor or bearing values; those below are engineering choices for a 37–39 kg "
              "pump rotor on plain short journal bearings (SPEC §10), not data from the paper.",
              9.5, 0);
    gap(c, 4);
    table t = {.ncol = 4, .size = 8.5};
    static const char *const H[4] = {"section", "key", "value", "unit"};
    for (int k = 0; k < 4; k++) {
        t.head[k] = H[k];
        t.right[k] = k == 2;
    }
    t.w[0] = 110;
    t.w[1] = 150;
    t.w[2] = 130;
    t.w[3] = TEXT_W - 390;
    table_begin(c, &t, "Parameters of the variant as used by the sweeps (SI units).");
    for (size_t i = 0; i < r->n_params; i++) {
        char v[96];
        if (r->params[i].text[0])
            snprintf(v, sizeof v, "%s", r->params[i].text);
        else
            fmt_param(v, sizeof v, r->params[i].value);
        char u[48];
        fmt_unit(u, sizeof u, r->params[i].unit);
        const char *cells[4] = {r->params[i].section, r->params[i].key, v, u};
        table_row(c, &t, cells);
    }
    if (r->n_params == 0) {
        const char *cells[4] = {"(none recorded)", "", "", ""};
        table_row(c, &t, cells);
    }
    table_end(c);
    hcheck(c, "the model section");
}

static void sec_samples(rep *c)
{
    const rbs_results *r = c->r;
    heading(c, "VP samples and response surfaces", 1);
    char b[1024];
    if (r->samples_stand_in) {
        snprintf(b, sizeof b, "these samples are a STAND-IN, NOT CFD. %s",
                 note_tail(r)[0] ? note_tail(r) : "(no provenance note)");
        para_lead(c, "Notice:", b, 9.5, 0);
    } else if (r->samples_note[0])
        para_lead(c, "Provenance:", r->samples_note, 9.5, 0);
    snprintf(b, sizeof b,
             "%zu samples from %s, interpolated with a %s radial-basis-function kernel and a polynomial tail over "
             "(ε, ω = Ω/Ω_ref). Leave-one-out cross-validation (each sample predicted by the fit without it): "
             "v_z rms %.3g, max %.3g m/s; z rms %.3g, max %.3g; τ rms %.3g, max %.3g. Outside the sampled box the "
             "inputs are clamped (see Warnings).",
             r->n_samples, r->samples_path, r->kernel, r->loo_rms[0], r->loo_max[0], r->loo_rms[1], r->loo_max[1],
             r->loo_rms[2], r->loo_max[2]);
    para(c, b, 9.5);
    gap(c, 4);
    table t = {.ncol = 5, .size = 8.5};
    static const char *const H[5] = {"ε [−]", "speed [rpm]", "v_z [m/s]", "z [−]", "τ [−]"};
    for (int k = 0; k < 5; k++) {
        t.head[k] = H[k];
        t.right[k] = 1;
        t.w[k] = TEXT_W / 5;
    }
    table_begin(c, &t, r->samples_stand_in ? "VP samples (stand-in, not CFD)." : "VP samples.");
    for (size_t i = 0; i < r->n_samples; i++) {
        char v[5][32];
        const double *s = r->samples + i * 5;
        fnum(v[0], sizeof v[0], s[0], 2);
        fnum(v[1], sizeof v[1], s[1], 0);
        fnum(v[2], sizeof v[2], s[2], 4);
        fnum(v[3], sizeof v[3], s[3], 4);
        fnum(v[4], sizeof v[4], s[4], 4);
        const char *cells[5] = {v[0], v[1], v[2], v[3], v[4]};
        table_row(c, &t, cells);
    }
    table_end(c);
    hcheck(c, "the samples section");
}

static void sec_methods(rep *c)
{
    const rbs_results *r = c->r;
    heading(c, "Methods", 1);
    char b[2048];
    snprintf(b, sizeof b,
             "the dimensional equations of motion (SPEC §3) are integrated with the embedded Dormand–Prince 5(4) "
             "Runge–Kutta pair with error control (relative tolerance %.0e) and dense output, so the Poincaré "
             "samples fall exactly on t = 2πk/Ω and the spectra get uniform samples; the step follows the stiff oil "
             "film rather than a fixed number of steps per revolution.",
             r->tolerance);
    para_lead(c, "Integration:", b, 9.5, 0);
    snprintf(b, sizeof b,
             "%g to %g rad/s in steps of %g rad/s, %s. The first speed starts from the static equilibrium (Newton "
             "solve of the static balance).",
             r->start, r->stop, r->step, rbs_figkit_mode_text(r->mode));
    para_lead(c, "Sweep:", b, 9.5, 0);
    snprintf(b, sizeof b,
             "%u revolutions per speed, of which the first %u are discarded as transient%s; the remaining "
             "revolutions are sampled.",
             r->revolutions, r->transient,
             r->early_exit ? " — the transient ends early once successive Poincaré points agree to 1e-9 of the "
                             "clearance (the kept window is then the same periodic orbit; transient_used in "
                             "results.json records where)"
                           : " (no early exit)");
    para_lead(c, "Transient:", b, 9.5, 0);
    for (int m = 0; m < 2; m++) {
        int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = M(c, method);
        if (!mr || !mr->n_speeds)
            continue;
        size_t early = 0;
        unsigned lo = UINT_MAX, hi = 0;
        for (size_t i = 0; i < mr->n_speeds; i++) {
            unsigned u = mr->speeds[i].transient_used;
            early += u < r->transient;
            lo = u < lo ? u : lo;
            hi = u > hi ? u : hi;
        }
        snprintf(b, sizeof b, "the transient ended early at %zu of %zu speeds (%u to %u revolutions discarded).", early,
                 mr->n_speeds, lo, hi);
        char lead[48];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        para_lead(c, lead, b, 9.5, 10);
    }
    snprintf(b, sizeof b,
             "amplitude = half peak-to-peak over the kept window from dense output; Poincaré section stroboscopic "
             "at t = 2πk/Ω; spectra of Y1 and Y2 over the kept window, mean removed, Hann window, FFTW real-to-complex "
             "at %u samples per revolution, amplitude in clearance units, bins every %.4g order; motion classified "
             "from the Poincaré points (period-1, period-n for n ≤ 8 clusters, quasi-periodic, chaotic, contact).",
             r->spectrum_spr, r->spectrum_order_step);
    para_lead(c, "Analysis:", b, 9.5, 0);
    para_lead(c, "Linear stability:",
              "Jacobian of the model at the static equilibrium per speed, eigenvalues with LAPACK: damped natural "
              "frequencies, log decrements δ = −2π Re λ / |Im λ|, and the threshold speed where the largest real "
              "part crosses zero.",
              9.5, 0);
    gap(c, 4);
    subheading(c, "Event rules (as applied by the sweep)");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        const rbs_method_result *v = M(c, RBS_METHOD_VP), *t = M(c, RBS_METHOD_TRAD);
        const char *rule = v ? v->events[e].rule : t ? t->events[e].rule : "";
        char lead[64];
        snprintf(lead, sizeof lead, "%s:", EVENT_NAME[e]);
        para_lead(c, lead, rule[0] ? rule : "(not recorded in the results)", 9.5, 0);
    }
    gap(c, 4);
    unsigned long rv = M(c, RBS_METHOD_VP) ? M(c, RBS_METHOD_VP)->rhs_evals : 0,
                  rt = M(c, RBS_METHOD_TRAD) ? M(c, RBS_METHOD_TRAD)->rhs_evals : 0;
    snprintf(b, sizeof b, "right-hand-side evaluations: VP %lu, traditional %lu; sweeps %.2f s wall on %u thread(s)%s.",
             rv, rt, r->wall_seconds, r->threads, r->threads == 0 ? " (timings masked)" : "");
    para_lead(c, "Cost:", b, 9.5, 0);
    hcheck(c, "the methods section");
}

/* Compact list of speeds "90, 160, 230 rad/s" (at most 24 shown). */
static void speed_list(char *b, size_t n, const double *v, size_t k)
{
    b[0] = '\0';
    for (size_t i = 0; i < k && i < 24; i++) {
        char s[32];
        snprintf(s, sizeof s, "%s%g", i ? ", " : "", v[i]);
        strncat(b, s, n - strlen(b) - 1);
    }
    if (k > 24) {
        char s[48];
        snprintf(s, sizeof s, " … (%zu in all)", k);
        strncat(b, s, n - strlen(b) - 1);
    }
    strncat(b, " rad/s", n - strlen(b) - 1);
}

/* Append one warning line to buf (lines separated by '\n'). */
static void add_line(char *buf, size_t len, size_t *count, const char *line)
{
    size_t used = strlen(buf);
    if (used + strlen(line) + 2 < len) {
        memcpy(buf + used, line, strlen(line));
        buf[used + strlen(line)] = '\n';
        buf[used + strlen(line) + 1] = '\0';
    }
    (*count)++;
}

size_t rbs_report_warnings(const rbs_results *r, char *buf, size_t len)
{
    size_t count = 0;
    if (!buf || len == 0)
        return 0;
    buf[0] = '\0';
    char b[2048], lst[1200];
    double *sp = malloc(sizeof(double) * 4096);
    if (!sp) {
        add_line(buf, len, &count, "out of memory while collecting the warnings");
        return count;
    }
    if (r->samples_stand_in)
        add_line(buf, len, &count, "VP samples are a stand-in, not CFD: the VP results show the method, not the pump.");
    for (int m = 0; m < 2; m++) {
        int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = r->methods[method].present ? &r->methods[method] : NULL;
        if (!mr)
            continue;
        const char *ml = rbs_figkit_method_label(method);
        /* clamping */
        size_t k = 0;
        double mx = 0, at = NAN;
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].clamped_share > 0) {
                if (k < 4096)
                    sp[k++] = mr->speeds[i].speed;
                if (mr->speeds[i].clamped_share > mx) {
                    mx = mr->speeds[i].clamped_share;
                    at = mr->speeds[i].speed;
                }
            }
        if (k) {
            speed_list(lst, sizeof lst, sp, k);
            snprintf(b, sizeof b,
                     "%s: the surface inputs left the sampled box and were clamped at %zu speed%s (largest share of "
                     "integration time %.1f %% at %g rad/s): %s.",
                     ml, k, k == 1 ? "" : "s", 100 * mx, at, lst);
            add_line(buf, len, &count, b);
        }
        /* contact, divergence */
        for (int o = RBS_OUTCOME_CONTACT; o <= RBS_OUTCOME_DIVERGED; o++) {
            k = 0;
            for (size_t i = 0; i < mr->n_speeds; i++)
                if (mr->speeds[i].outcome == o && k < 4096)
                    sp[k++] = mr->speeds[i].speed;
            if (k) {
                speed_list(lst, sizeof lst, sp, k);
                snprintf(b, sizeof b,
                         o == RBS_OUTCOME_CONTACT
                             ? "%s: contact (a journal at ρ ≥ 1 or the disk at ε ≥ 1: outside the model) at %zu speed%s: "
                               "%s; the run of those speeds was stopped and the sweep went on."
                             : "%s: the integration diverged (non-finite state) at %zu speed%s: %s; those speeds carry no "
                               "amplitudes.",
                         ml, k, k == 1 ? "" : "s", lst);
                add_line(buf, len, &count, b);
            }
        }
        /* period-1 speeds whose Poincaré points have not settled */
        k = 0;
        double worst = 0;
        for (size_t i = 0; i < mr->n_speeds; i++) {
            const rbs_speed_result *s = &mr->speeds[i];
            if (s->motion != RBS_MOTION_PERIOD1 || s->n_poincare < 2 || !s->poincare)
                continue;
            double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
            for (size_t p = 0; p < s->n_poincare; p++)
                for (int q = 0; q < 2; q++) {
                    double v = s->poincare[p * RBS_NPC + (size_t)q];
                    lo[q] = fmin(lo[q], v);
                    hi[q] = fmax(hi[q], v);
                }
            double spread = fmax(hi[0] - lo[0], hi[1] - lo[1]);
            if (spread > 1e-6 && k < 4096) {
                sp[k++] = s->speed;
                worst = fmax(worst, spread);
            }
        }
        if (k) {
            speed_list(lst, sizeof lst, sp, k);
            snprintf(b, sizeof b,
                     "%s: %zu period-1 speed%s whose kept Poincaré points still spread by up to %.2g C (more than "
                     "1e-6 C): the transient may not have fully decayed (raise the transient revolutions): %s.",
                     ml, k, k == 1 ? "" : "s", worst, lst);
            add_line(buf, len, &count, b);
        }
    }
    free(sp);
    return count;
}

static void sec_warnings(rep *c)
{
    heading(c, "Warnings", 1);
    size_t cap = 1 << 16;
    char *buf = malloc(cap);
    if (!buf) {
        fail(c, RBS_ENOMEM, "out of memory");
        return;
    }
    size_t n = rbs_report_warnings(c->r, buf, cap);
    if (n == 0)
        para(c, "No warnings.", 9.5);
    for (char *p = buf; *p && !c->st;) {
        char *e = strchr(p, '\n');
        if (e)
            *e = '\0';
        para_lead(c, "•", p, 9.5, 0);
        if (!e)
            break;
        p = e + 1;
    }
    free(buf);
    hcheck(c, "the warnings section");
}

/* ------------------------------------------------------------------------------------------------ */
/* figures                                                                                          */

static void place_figure(rep *c, const rbs_figure *f)
{
    if (c->st)
        return;
    double w = TEXT_W, h = rbs_figure_height(c->r, f, w);
    char cap[4096], lead[32];
    rbs_captions_figure(c->r, f, cap, sizeof cap);
    snprintf(lead, sizeof lead, "Figure %d.", c->fig_no + 1);
    /* estimate caption height: characters per line at 8.5 pt */
    double cap_lines = ceil((double)strlen(cap) * 4.6 / TEXT_W) + 1;
    double cap_h = cap_lines * 8.5 * 1.32;
    double avail = bottom_limit() - MARGIN_T;
    if (h + cap_h + 8 > avail) {
        double s = (avail - cap_h - 8) / h;
        w *= s;
        h *= s;
    }
    if (c->t->figures_per_page || !c->page || c->y + h + cap_h + 8 > bottom_limit())
        new_page(c);
    else if (c->y > MARGIN_T + 1)
        gap(c, 8);
    c->fig_no++;
    if (!c->fig_parent) {
        c->fig_parent = HPDF_CreateOutline(c->pdf, NULL, "Figures", c->enc);
        if (c->fig_parent) {
            HPDF_Destination d = HPDF_Page_CreateDestination(c->page);
            if (d) {
                HPDF_Destination_SetXYZ(d, 0, (HPDF_REAL)(PAGE_H - c->y + 12), 1);
                HPDF_Outline_SetDestination(c->fig_parent, d);
            }
            HPDF_Outline_SetOpened(c->fig_parent, HPDF_FALSE);
        }
        if (hcheck(c, "the outline"))
            return;
        if (c->info && c->info->n_outline < RBS_REPORT_MAX_OUTLINE) {
            size_t k = c->info->n_outline++;
            snprintf(c->info->outline[k].title, sizeof c->info->outline[k].title, "Figures");
            c->info->outline[k].page = c->npages;
            c->info->outline[k].level = 0;
        }
    }
    char ot[260];
    snprintf(ot, sizeof ot, "Figure %d: %s", c->fig_no, f->title);
    outline_add(c, c->fig_parent, ot, 1);
    unsigned char *px = NULL;
    int pw = 0, ph = 0;
    rbs_error e2;
    rbs_error_clear(&e2);
    int st = rbs_export_raster(c->r, f, w, h, FIG_DPI * TEXT_W / w, &px, &pw, &ph, &e2);
    if (st != RBS_OK) {
        c->st = rbs_error_set(c->err, st, "figure %s: %s", f->id, e2.msg);
        return;
    }
    HPDF_Image img = HPDF_LoadRawImageFromMem(c->pdf, px, (HPDF_UINT)pw, (HPDF_UINT)ph, HPDF_CS_DEVICE_RGB, 8);
    free(px);
    if (!img || hcheck(c, "a figure image"))
        return;
    double x = MARGIN_L + (TEXT_W - w) / 2;
    HPDF_Page_DrawImage(c->page, img, (HPDF_REAL)x, (HPDF_REAL)(PAGE_H - c->y - h), (HPDF_REAL)w, (HPDF_REAL)h);
    c->y += h + 5;
    para_lead(c, lead, cap, 8.5, 0);
    if (c->info)
        c->info->n_figures++;
    hcheck(c, "a figure");
}

/* ------------------------------------------------------------------------------------------------ */
/* document                                                                                         */

static void footers(rep *c)
{
    for (size_t i = 0; i < c->npages && !c->st; i++) {
        c->page = c->pages[i];
        char l[300], rgt[64];
        snprintf(l, sizeof l, "rbsreport %s — %s — %s", RBS_VERSION, c->r->variant_name, c->t->name);
        snprintf(rgt, sizeof rgt, "page %zu of %zu", i + 1, c->npages);
        rgb(c, 0.35, 0.35, 0.35);
        double yb = PAGE_H - 34;
        text_at(c, c->font, 7.5, MARGIN_L, yb, l);
        text_right(c, c->font, 7.5, MARGIN_L + TEXT_W, yb, rgt);
        rgb(c, 0, 0, 0);
    }
    hcheck(c, "page numbers");
}

static void set_date(rep *c)
{
    time_t t = time(NULL);
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (sde && *sde) {
        char *end = NULL;
        long long v = strtoll(sde, &end, 10);
        if (end != sde && *end == '\0' && v >= 0)
            t = (time_t)v;
    }
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(c->date, sizeof c->date, "%Y-%m-%d %H:%M UTC", &tm);
    HPDF_Date d = {tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, 'Z', 0, 0};
    HPDF_SetInfoDateAttr(c->pdf, HPDF_INFO_CREATION_DATE, d);
    HPDF_SetInfoDateAttr(c->pdf, HPDF_INFO_MOD_DATE, d);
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
    /* expand the figure items against the data first (unknown names are errors before any work) */
    rbs_figure *figs = calloc(MAX_FIGS, sizeof *figs);
    size_t *fig_of_item = calloc(RBS_TMPL_MAX_ITEMS + 1, sizeof *fig_of_item);
    if (!figs || !fig_of_item) {
        free(figs);
        free(fig_of_item);
        return rbs_error_set(err, RBS_ENOMEM, "out of memory");
    }
    size_t nf = 0;
    for (size_t i = 0; i < t->n; i++) {
        fig_of_item[i] = nf;
        if (t->items[i].type != RBS_TMPL_FIGURE)
            continue;
        int st = rbs_figures_expand(r, t->items[i].name, figs, MAX_FIGS, &nf, err);
        if (st != RBS_OK) {
            rbs_error_prefix(err, "%s:%d", t->path, t->items[i].line);
            free(figs);
            free(fig_of_item);
            return st;
        }
    }
    fig_of_item[t->n] = nf;

    rep c;
    memset(&c, 0, sizeof c);
    c.r = r;
    c.x = extra;
    c.t = t;
    c.info = info;
    c.err = err;
    c.pdf = HPDF_New(on_error, &c);
    if (!c.pdf) {
        free(figs);
        free(fig_of_item);
        return rbs_error_set(err, RBS_ELIB, "libharu: cannot create a document");
    }
    HPDF_SetCompressionMode(c.pdf, HPDF_COMP_ALL);
    HPDF_UseUTFEncodings(c.pdf);
    HPDF_SetCurrentEncoder(c.pdf, "UTF-8");
    c.enc = HPDF_GetEncoder(c.pdf, "UTF-8");
    const char *fr = HPDF_LoadTTFontFromFile(c.pdf, FONT_REGULAR, HPDF_TRUE);
    const char *fb = HPDF_LoadTTFontFromFile(c.pdf, FONT_BOLD, HPDF_TRUE);
    const char *fm = HPDF_LoadTTFontFromFile(c.pdf, FONT_MONO, HPDF_TRUE);
    if (!fr || !fb || !fm || c.failed) {
        HPDF_Free(c.pdf);
        free(figs);
        free(fig_of_item);
        return rbs_error_set(err, RBS_ELIB,
                             "libharu: cannot load the DejaVu fonts (%s; Debian package fonts-dejavu-core): error 0x%04X",
                             FONT_REGULAR, (unsigned)c.code);
    }
    c.font = HPDF_GetFont(c.pdf, fr, "UTF-8");
    c.bold = HPDF_GetFont(c.pdf, fb, "UTF-8");
    c.mono = HPDF_GetFont(c.pdf, fm, "UTF-8");
    HPDF_SetPageMode(c.pdf, HPDF_PAGE_MODE_USE_OUTLINE);
    set_date(&c);
    char title[400], subject[300], kw[300], creator[64];
    snprintf(title, sizeof title, "%s — %s", r->variant_name, t->title[0] ? t->title : "rbsreport report");
    snprintf(subject, sizeof subject, "Rotor-bearing-seal dynamics of %s: VP vs traditional seal model", r->variant_name);
    snprintf(kw, sizeof kw, "rotordynamics, annular seal, oil whirl, bifurcation, cascade, %s, %s", r->variant_name, t->name);
    snprintf(creator, sizeof creator, "rbsreport %s", RBS_VERSION);
    HPDF_SetInfoAttr(c.pdf, HPDF_INFO_TITLE, title);
    HPDF_SetInfoAttr(c.pdf, HPDF_INFO_SUBJECT, subject);
    HPDF_SetInfoAttr(c.pdf, HPDF_INFO_KEYWORDS, kw);
    HPDF_SetInfoAttr(c.pdf, HPDF_INFO_CREATOR, creator);
    HPDF_SetInfoAttr(c.pdf, HPDF_INFO_AUTHOR, creator);
    hcheck(&c, "the document info");

    for (size_t i = 0; i < t->n && c.st == RBS_OK; i++) {
        const rbs_template_item *it = &t->items[i];
        if (it->type == RBS_TMPL_FIGURE) {
            for (size_t k = fig_of_item[i]; k < fig_of_item[i + 1] && c.st == RBS_OK; k++)
                place_figure(&c, &figs[k]);
            continue;
        }
        /* sections after a figure start on a new page (the next ensure() opens it) */
        if (it->section != RBS_SEC_TITLE && i > 0 && t->items[i - 1].type == RBS_TMPL_FIGURE)
            c.y = PAGE_H;
        switch (it->section) {
        case RBS_SEC_TITLE:
            sec_title(&c);
            c.y = PAGE_H; /* nothing else on the title page */
            break;
        case RBS_SEC_SUMMARY: sec_summary(&c); break;
        case RBS_SEC_EVENTS: sec_events(&c); break;
        case RBS_SEC_REGRESSIONS: sec_regressions(&c); break;
        case RBS_SEC_MODEL: sec_model(&c); break;
        case RBS_SEC_SAMPLES: sec_samples(&c); break;
        case RBS_SEC_METHODS: sec_methods(&c); break;
        case RBS_SEC_WARNINGS: sec_warnings(&c); break;
        default: break;
        }
    }
    if (c.st == RBS_OK && c.npages == 0)
        new_page(&c);
    if (c.st == RBS_OK)
        footers(&c);
    free(figs);
    free(fig_of_item);
    if (c.st == RBS_OK) {
        if (HPDF_SaveToStream(c.pdf) != HPDF_OK)
            hcheck(&c, "the PDF stream");
    }
    if (c.st == RBS_OK) {
        HPDF_UINT32 size = HPDF_GetStreamSize(c.pdf);
        unsigned char *buf = malloc(size ? size : 1);
        if (!buf)
            fail(&c, RBS_ENOMEM, "out of memory for the PDF");
        else {
            HPDF_ResetStream(c.pdf);
            HPDF_UINT32 got = 0;
            while (got < size && c.st == RBS_OK) {
                HPDF_UINT32 n = size - got;
                HPDF_STATUS s = HPDF_ReadFromStream(c.pdf, buf + got, &n);
                got += n;
                if (s != HPDF_OK && s != HPDF_STREAM_EOF)
                    hcheck(&c, "the PDF stream");
                if (s == HPDF_STREAM_EOF || n == 0)
                    break;
            }
            if (c.st == RBS_OK && got != size)
                fail(&c, RBS_ELIB, "libharu: short read of the PDF stream");
            if (c.st == RBS_OK) {
                *out = buf;
                *len = size;
            } else
                free(buf);
        }
    }
    if (info && c.st == RBS_OK)
        info->pages = c.npages;
    free(c.pages);
    HPDF_Free(c.pdf);
    return c.st;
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
