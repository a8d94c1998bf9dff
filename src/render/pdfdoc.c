/* pdfdoc.c — the libharu document layer of the report and the batch index (rbs/pdfdoc.h).
 *
 * Method
 *   - Errors: HPDF_New gets one handler that records the first libharu error (code, detail) in the
 *     document; rbs_pdfdoc_check, called after each block of calls, turns it into RBS_ELIB with a message
 *     naming what was being written, so no libharu error is ignored.
 *   - Text: DejaVu Sans / Bold / Mono from Debian, embedded TrueType with UTF-8 encoding, so Ω, ε, τ print
 *     and the text is searchable; the fonts come from the document's canvas font cache (rbs/canvas.h),
 *     shared with the vector figures, which also repairs libharu's ToUnicode maps; HPDF_COMP_ALL Flate-compresses text, fonts and images.
 *   - Layout: a cursor runs down the page; paragraphs are wrapped by measuring words with
 *     HPDF_Font_TextWidth (and measured the same way without drawing, for planning); a table starts on a
 *     new page unless its caption, header and first six rows fit, and repeats its header after a break.
 *   - Reproducibility: the dates come from SOURCE_DATE_EPOCH when it is set (else now); no encryption,
 *     so libharu writes no time-based /ID.
 *
 * References: libharu 2.3 API; reproducible-builds.org SOURCE_DATE_EPOCH specification. */
#include "rbs/pdfdoc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void on_error(HPDF_STATUS code, HPDF_STATUS detail, void *ud)
{
    rbs_pdfdoc *d = ud;
    if (!d->failed) {
        d->code = code;
        d->detail = detail;
    }
    d->failed = 1;
}

int rbs_pdfdoc_open(rbs_pdfdoc *d, int with_mono, rbs_error *err)
{
    memset(d, 0, sizeof *d);
    d->err = err;
    d->pdf = HPDF_New(on_error, d);
    if (!d->pdf)
        return rbs_error_set(err, RBS_ELIB, "libharu: cannot create a document");
    HPDF_SetCompressionMode(d->pdf, HPDF_COMP_ALL);
    HPDF_UseUTFEncodings(d->pdf);
    HPDF_SetCurrentEncoder(d->pdf, "UTF-8");
    d->enc = HPDF_GetEncoder(d->pdf, "UTF-8");
    /* one font cache per document: the report's body text and its vector figures share each embedded
     * font (and its repaired ToUnicode map) */
    int st = rbs_canvas_fonts_new(d->pdf, &d->fonts, err);
    if (st == RBS_OK)
        st = rbs_canvas_fonts_get(d->fonts, RBS_CANVAS_FONT_SANS, &d->font, err);
    if (st == RBS_OK)
        st = rbs_canvas_fonts_get(d->fonts, RBS_CANVAS_FONT_SANS_BOLD, &d->bold, err);
    if (st == RBS_OK && with_mono)
        st = rbs_canvas_fonts_get(d->fonts, RBS_CANVAS_FONT_MONO, &d->mono, err);
    if (st != RBS_OK) {
        rbs_pdfdoc_close(d);
        return rbs_error_prefix(err, st, "libharu: cannot load the DejaVu fonts (Debian package fonts-dejavu-core)");
    }
    return RBS_OK;
}

void rbs_pdfdoc_close(rbs_pdfdoc *d)
{
    if (!d)
        return;
    if (d->pdf)
        HPDF_Free(d->pdf);
    d->pdf = NULL;
    rbs_canvas_fonts_free(d->fonts);
    d->fonts = NULL;
    free(d->pages);
    d->pages = NULL;
    d->npages = d->cap = 0;
}

int rbs_pdfdoc_check(rbs_pdfdoc *d, const char *what)
{
    if (d->st == RBS_OK && d->failed)
        d->st = rbs_error_set(d->err, RBS_ELIB, "libharu error 0x%04X (detail %u) while writing %s", (unsigned)d->code,
                              (unsigned)d->detail, what);
    return d->st;
}

int rbs_pdfdoc_fail(rbs_pdfdoc *d, int status, const char *msg)
{
    if (d->st == RBS_OK)
        d->st = rbs_error_set(d->err, status, "%s", msg);
    return d->st;
}

time_t rbs_pdfdoc_epoch(void)
{
    time_t t = time(NULL);
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (sde && *sde) {
        char *end = NULL;
        long long v = strtoll(sde, &end, 10);
        if (end != sde && *end == '\0' && v >= 0)
            t = (time_t)v;
    }
    return t;
}

void rbs_pdfdoc_dates(rbs_pdfdoc *d, char *date, size_t len)
{
    time_t t = rbs_pdfdoc_epoch();
    struct tm tm;
    gmtime_r(&t, &tm);
    if (date && len)
        strftime(date, len, "%Y-%m-%d %H:%M UTC", &tm);
    HPDF_Date hd = {tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, 'Z', 0, 0};
    HPDF_SetInfoDateAttr(d->pdf, HPDF_INFO_CREATION_DATE, hd);
    HPDF_SetInfoDateAttr(d->pdf, HPDF_INFO_MOD_DATE, hd);
}

void rbs_pdfdoc_new_page(rbs_pdfdoc *d)
{
    if (d->st)
        return;
    HPDF_Page p = HPDF_AddPage(d->pdf);
    if (!p) {
        rbs_pdfdoc_check(d, "a new page");
        return;
    }
    HPDF_Page_SetWidth(p, (HPDF_REAL)d->page_w);
    HPDF_Page_SetHeight(p, (HPDF_REAL)d->page_h);
    if (d->npages == d->cap) {
        size_t nc = d->cap ? d->cap * 2 : 32;
        HPDF_Page *np = realloc(d->pages, nc * sizeof *np);
        if (!np) {
            rbs_pdfdoc_fail(d, RBS_ENOMEM, "out of memory");
            return;
        }
        d->pages = np;
        d->cap = nc;
    }
    d->pages[d->npages++] = p;
    d->page = p;
    d->y = d->margin_t;
}

void rbs_pdfdoc_ensure(rbs_pdfdoc *d, double h)
{
    if (!d->page || d->y + h > d->bottom)
        rbs_pdfdoc_new_page(d);
}

void rbs_pdfdoc_gap(rbs_pdfdoc *d, double h)
{
    d->y += h;
}

HPDF_Outline rbs_pdfdoc_outline(rbs_pdfdoc *d, HPDF_Outline parent, const char *title)
{
    HPDF_Outline o = HPDF_CreateOutline(d->pdf, parent, title, d->enc);
    if (o) {
        HPDF_Destination dst = HPDF_Page_CreateDestination(d->page);
        if (dst) {
            HPDF_Destination_SetXYZ(dst, 0, (HPDF_REAL)(d->page_h - d->y + 12), 1);
            HPDF_Outline_SetDestination(o, dst);
        }
    }
    rbs_pdfdoc_check(d, "the outline");
    return d->st ? NULL : o;
}

double rbs_pdfdoc_text_width(HPDF_Font f, double size, const char *s, size_t len)
{
    if (len == 0)
        return 0;
    HPDF_TextWidth tw = HPDF_Font_TextWidth(f, (const HPDF_BYTE *)s, (HPDF_UINT)len);
    return (double)tw.width * size / 1000.0;
}

void rbs_pdfdoc_text_out(rbs_pdfdoc *d, HPDF_Font f, double size, double x, double y_base, const char *s)
{
    HPDF_Page_BeginText(d->page);
    HPDF_Page_SetFontAndSize(d->page, f, (HPDF_REAL)size);
    HPDF_Page_TextOut(d->page, (HPDF_REAL)x, (HPDF_REAL)y_base, s);
    HPDF_Page_EndText(d->page);
}

/* Issue 23: one more piece of text wider than its box (w drawn against avail [pt]; a tolerance of 0.01 pt). */
static void note_overflow(rbs_pdfdoc *d, const char *what, const char *s, double w, double avail)
{
    if (!(w > avail + 0.01))
        return;
    if (d->overflow++ == 0)
        snprintf(d->overflow_first, sizeof d->overflow_first, "%s on page %zu, %.1f pt wide in %.1f pt: \"%.120s\"",
                 what, d->npages, w, avail, s);
}

void rbs_pdfdoc_text(rbs_pdfdoc *d, HPDF_Font f, double size, double x, double ytop, const char *s)
{
    if (d->st || !s || !*s)
        return;
    /* no text past the right edge of the text area (the header and footer lie inside it too) */
    if (d->text_w > 0) {
        const double tw = rbs_pdfdoc_text_width(f, size, s, strlen(s));
        note_overflow(d, "text past the right margin", s, x + tw - d->margin_l, d->text_w);
    }
    rbs_pdfdoc_text_out(d, f, size, x, d->page_h - ytop - size * 0.8, s);
}

void rbs_pdfdoc_text_right(rbs_pdfdoc *d, HPDF_Font f, double size, double xr, double ytop, const char *s)
{
    rbs_pdfdoc_text(d, f, size, xr - rbs_pdfdoc_text_width(f, size, s, strlen(s)), ytop, s);
}

void rbs_pdfdoc_rgb(rbs_pdfdoc *d, double r, double g, double b)
{
    HPDF_Page_SetRGBFill(d->page, (HPDF_REAL)r, (HPDF_REAL)g, (HPDF_REAL)b);
}

void rbs_pdfdoc_hline(rbs_pdfdoc *d, double x0, double x1, double y, double lw)
{
    if (d->st)
        return;
    HPDF_Page_SetLineWidth(d->page, (HPDF_REAL)lw);
    HPDF_Page_MoveTo(d->page, (HPDF_REAL)x0, (HPDF_REAL)(d->page_h - y));
    HPDF_Page_LineTo(d->page, (HPDF_REAL)x1, (HPDF_REAL)(d->page_h - y));
    HPDF_Page_Stroke(d->page);
}

/* Bytes of s that start a UTF-8 character (not a continuation byte): where a line may be cut. */
static int char_start(unsigned char c) { return (c & 0xC0) != 0x80; }

size_t rbs_pdfdoc_fit_len(HPDF_Font f, double size, const char *s, double w)
{
    const size_t n = strlen(s);
    if (rbs_pdfdoc_text_width(f, size, s, n) <= w)
        return n;
    size_t fit = 0; /* the longest prefix (whole characters) within w */
    for (size_t k = 1; k <= n; k++)
        if ((k == n || char_start((unsigned char)s[k])) && rbs_pdfdoc_text_width(f, size, s, k) <= w)
            fit = k;
    /* rather after a space or a name's separator in the last two thirds of that prefix */
    for (size_t k = fit; k > fit / 3 && k > 0; k--)
        if (strchr(" -_./", s[k - 1]))
            return k;
    return fit ? fit : (n ? 1 : 0); /* at least one byte: the caller always advances */
}

int rbs_pdfdoc_text_wrap(rbs_pdfdoc *d, HPDF_Font f, double size, double x, double ytop, double w, double line_h,
                         const char *s)
{
    int lines = 0;
    char line[512];
    for (const char *p = s ? s : ""; *p; lines++) {
        size_t k = rbs_pdfdoc_fit_len(f, size, p, w);
        while (k < strlen(p) && !char_start((unsigned char)p[k]))
            k++; /* never cut a character */
        const size_t m = k < sizeof line ? k : sizeof line - 1;
        memcpy(line, p, m);
        line[m] = '\0';
        rbs_pdfdoc_text(d, f, size, x, ytop + line_h * lines, line);
        p += k;
        while (*p == ' ')
            p++;
    }
    return lines;
}

void rbs_pdfdoc_ellipsize(HPDF_Font f, double size, const char *s, double w, char *out, size_t n)
{
    static const char ELL[] = "\xe2\x80\xa6"; /* U+2026 … */
    const size_t len = strlen(s);
    if (rbs_pdfdoc_text_width(f, size, s, len) <= w || n < sizeof ELL + 2) {
        snprintf(out, n, "%s", s);
        return;
    }
    /* drop characters from the middle (the head and the tail of a name tell variants apart) */
    size_t head = len / 2, tail = len - head;
    while (head > 0 || tail > 0) {
        if (head >= tail && head > 0) {
            do head--; while (head > 0 && !char_start((unsigned char)s[head]));
        } else {
            do tail--; while (tail > 0 && !char_start((unsigned char)s[len - tail]));
        }
        if (head + tail + sizeof ELL > n)
            continue;
        snprintf(out, n, "%.*s%s%s", (int)head, s, ELL, s + len - tail);
        if (rbs_pdfdoc_text_width(f, size, out, strlen(out)) <= w)
            return;
    }
    snprintf(out, n, "%s", ELL);
}

/* End of the longest prefix of whole words of p that fits in avail (a single word longer than the line
 * is cut where it fits, at a UTF-8 character boundary: issue 23, no text outside its box). */
static const char *fit_words(const rbs_pdfdoc *d, const char *p, double size, double avail)
{
    {
        const char *e = p;
        while (*e && *e != ' ')
            e++;
        if (e > p && rbs_pdfdoc_text_width(d->font, size, p, (size_t)(e - p)) > avail) {
            size_t cut = 0;
            for (size_t k = 1; k <= (size_t)(e - p); k++)
                if ((k == (size_t)(e - p) || char_start((unsigned char)p[k])) &&
                    rbs_pdfdoc_text_width(d->font, size, p, k) <= avail)
                    cut = k;
            if (!cut) /* not even one character: one anyway (the caller always advances) */
                for (cut = 1; cut < (size_t)(e - p) && !char_start((unsigned char)p[cut]); cut++)
                    ;
            return p + cut;
        }
    }
    const char *q = p, *last_fit = NULL;
    while (*q) {
        const char *e = q;
        while (*e && *e != ' ')
            e++;
        if (rbs_pdfdoc_text_width(d->font, size, p, (size_t)(e - p)) > avail && last_fit)
            break;
        last_fit = e;
        if (rbs_pdfdoc_text_width(d->font, size, p, (size_t)(e - p)) > avail)
            break;
        q = *e ? e + 1 : e;
    }
    return last_fit ? last_fit : q;
}

/* The paragraph in the column x0 .. x0 + w starting at the cursor; draw = 0 only counts its lines (no
 * page break, nothing written). Returns the number of lines. */
static int para_core(rbs_pdfdoc *d, double x0, double w, const char *lead, const char *s, double size, int draw)
{
    double lead_h = size * 1.32;
    double lw = lead && *lead ? rbs_pdfdoc_text_width(d->bold, size, lead, strlen(lead)) + size * 0.3 : 0;
    const char *p = s ? s : "";
    int first = 1, lines = 0;
    while (first || *p) {
        const char *last_fit = fit_words(d, p, size, w - (first ? lw : 0));
        if (draw) {
            rbs_pdfdoc_ensure(d, lead_h);
            if (first && lw > 0)
                rbs_pdfdoc_text(d, d->bold, size, x0, d->y, lead);
            size_t n = (size_t)(last_fit - p);
            char line[2048];
            if (n >= sizeof line)
                n = sizeof line - 1;
            memcpy(line, p, n);
            line[n] = '\0';
            note_overflow(d, "a paragraph's line", line, rbs_pdfdoc_text_width(d->font, size, line, n),
                          w - (first ? lw : 0));
            rbs_pdfdoc_text(d, d->font, size, x0 + (first ? lw : 0), d->y, line);
            d->y += lead_h;
        }
        lines++;
        p = last_fit;
        while (*p == ' ')
            p++;
        first = 0;
    }
    return lines;
}

void rbs_pdfdoc_para_lead(rbs_pdfdoc *d, const char *lead, const char *s, double size, double indent)
{
    if (d->st)
        return;
    para_core(d, d->margin_l + indent, d->text_w - indent, lead, s, size, 1);
}

void rbs_pdfdoc_para_box(rbs_pdfdoc *d, double x, double w, const char *lead, const char *s, double size)
{
    if (d->st)
        return;
    para_core(d, x, w, lead, s, size, 1);
}

double rbs_pdfdoc_para_height(rbs_pdfdoc *d, double w, const char *lead, const char *s, double size)
{
    return para_core(d, 0, w, lead, s, size, 0) * size * 1.32;
}

void rbs_pdfdoc_para(rbs_pdfdoc *d, const char *s, double size)
{
    rbs_pdfdoc_para_lead(d, NULL, s, size, 0);
}

static void cell(rbs_pdfdoc *d, HPDF_Font f, const rbs_pdfdoc_table *t, int k, double x, const char *s)
{
    if (!d->st && s && *s) /* a cell's box: its column less 3 pt on either side */
        note_overflow(d, "a table cell", s, rbs_pdfdoc_text_width(f, t->size, s, strlen(s)), t->w[k] - 6);
    if (t->right[k])
        rbs_pdfdoc_text_right(d, f, t->size, x + t->w[k] - 3, d->y, s);
    else
        rbs_pdfdoc_text(d, f, t->size, x + 3, d->y, s);
}

static void table_head(rbs_pdfdoc *d, const rbs_pdfdoc_table *t)
{
    double x = d->margin_l;
    rbs_pdfdoc_hline(d, d->margin_l, d->margin_l + d->text_w, d->y, 0.8);
    d->y += 3;
    for (int k = 0; k < t->ncol; k++) {
        cell(d, d->bold, t, k, x, t->head[k]);
        x += t->w[k];
    }
    d->y += t->size * 1.35 + 1;
    rbs_pdfdoc_hline(d, d->margin_l, d->margin_l + d->text_w, d->y, 0.4);
    d->y += 3;
}

/* Rows a table keeps with its caption and header: a short table is not split, a long one breaks after at
 * least this many rows. */
#define TABLE_KEEP_ROWS 6

void rbs_pdfdoc_table_begin(rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *lead, const char *caption)
{
    double cap_h = caption ? rbs_pdfdoc_para_height(d, d->text_w, lead, caption, 9) + 2 : 0;
    rbs_pdfdoc_ensure(d, cap_h + 3 + t->size * 1.35 + 4 + TABLE_KEEP_ROWS * t->size * 1.35);
    if (caption) {
        rbs_pdfdoc_para_lead(d, lead, caption, 9, 0);
        rbs_pdfdoc_gap(d, 2);
    }
    table_head(d, t);
}

void rbs_pdfdoc_table_row(rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *const *cells)
{
    double rh = t->size * 1.35;
    if (d->y + rh > d->bottom) {
        rbs_pdfdoc_hline(d, d->margin_l, d->margin_l + d->text_w, d->y, 0.4);
        rbs_pdfdoc_new_page(d);
        table_head(d, t);
    }
    double x = d->margin_l;
    for (int k = 0; k < t->ncol; k++) {
        cell(d, d->font, t, k, x, cells[k] ? cells[k] : "");
        x += t->w[k];
    }
    d->y += rh;
}

/* The next line of s that fits width w at the table's size: its length in bytes (to a space, or the
 * whole first word when even that does not fit); *next the start of the line after it. */
static size_t wrap_line(const rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *s, double w, const char **next)
{
    size_t best = 0, n = strlen(s);
    for (size_t i = 0; i <= n; i++) {
        if (i < n && s[i] != ' ')
            continue;
        if (best && rbs_pdfdoc_text_width(d->font, t->size, s, i) > w)
            break;
        best = i;
        if (rbs_pdfdoc_text_width(d->font, t->size, s, i) > w)
            break; /* one word longer than the column */
    }
    if (best && rbs_pdfdoc_text_width(d->font, t->size, s, best) > w) { /* issue 23: a word longer than the
        column is cut where it fits (at a UTF-8 character boundary, one character at least) */
        size_t cut = 0;
        for (size_t i = 1; i <= best; i++) {
            if (i < best && ((unsigned char)s[i] & 0xC0) == 0x80)
                continue;
            if (cut && rbs_pdfdoc_text_width(d->font, t->size, s, i) > w)
                break;
            cut = i;
        }
        best = cut;
    }
    const char *e = s + best;
    while (*e == ' ')
        e++;
    *next = e;
    return best;
}

size_t rbs_pdfdoc_table_wrap(const rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *s, double w, const char **next)
{
    return wrap_line(d, t, s, w, next);
}

void rbs_pdfdoc_table_row_wrap(rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *const *cells)
{
    const char *pos[8];
    int lines = 1;
    for (int k = 0; k < t->ncol; k++) { /* count the lines first: keep a row that fits a page on one page */
        const char *p = cells[k] ? cells[k] : "";
        int nl = 0;
        while (*p && nl < 200) {
            wrap_line(d, t, p, t->w[k] - 6, &p);
            nl++;
        }
        lines = nl > lines ? nl : lines;
        pos[k] = cells[k] ? cells[k] : "";
    }
    const double rh = t->size * 1.35;
    if (d->y + lines * rh + 2 > d->bottom && lines * rh + 2 < d->bottom - d->margin_t) {
        rbs_pdfdoc_hline(d, d->margin_l, d->margin_l + d->text_w, d->y, 0.4);
        rbs_pdfdoc_new_page(d);
        table_head(d, t);
    }
    rbs_pdfdoc_hline(d, d->margin_l, d->margin_l + d->text_w, d->y - 1.5, 0.2);
    d->y += 2;
    for (int l = 0; l < lines && !d->st; l++) {
        char buf[8][1024];
        const char *line[8];
        for (int k = 0; k < t->ncol; k++) {
            const char *next;
            size_t L = *pos[k] ? wrap_line(d, t, pos[k], t->w[k] - 6, &next) : 0;
            if (L >= sizeof buf[k])
                L = sizeof buf[k] - 1;
            memcpy(buf[k], pos[k], L);
            buf[k][L] = '\0';
            line[k] = buf[k];
            if (*pos[k])
                pos[k] = next;
        }
        rbs_pdfdoc_table_row(d, t, line);
    }
}

void rbs_pdfdoc_table_end(rbs_pdfdoc *d)
{
    rbs_pdfdoc_hline(d, d->margin_l, d->margin_l + d->text_w, d->y + 1, 0.8);
    d->y += 10;
}

int rbs_pdfdoc_save(rbs_pdfdoc *d, unsigned char **out, size_t *len)
{
    *out = NULL;
    *len = 0;
    if (d->st)
        return d->st;
    if (HPDF_SaveToStream(d->pdf) != HPDF_OK)
        return rbs_pdfdoc_check(d, "the PDF stream");
    HPDF_UINT32 size = HPDF_GetStreamSize(d->pdf);
    unsigned char *buf = malloc(size ? size : 1);
    if (!buf)
        return rbs_pdfdoc_fail(d, RBS_ENOMEM, "out of memory for the PDF");
    HPDF_ResetStream(d->pdf);
    HPDF_UINT32 got = 0;
    while (got < size && d->st == RBS_OK) {
        HPDF_UINT32 n = size - got;
        HPDF_STATUS s = HPDF_ReadFromStream(d->pdf, buf + got, &n);
        got += n;
        if (s != HPDF_OK && s != HPDF_STREAM_EOF)
            rbs_pdfdoc_check(d, "the PDF stream");
        if (s == HPDF_STREAM_EOF || n == 0)
            break;
    }
    if (d->st == RBS_OK && got != size)
        rbs_pdfdoc_fail(d, RBS_ELIB, "libharu: short read of the PDF stream");
    if (d->st != RBS_OK) {
        free(buf);
        return d->st;
    }
    *out = buf;
    *len = size;
    return RBS_OK;
}
