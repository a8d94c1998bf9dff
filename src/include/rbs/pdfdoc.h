/* rbs/pdfdoc.h — the libharu document layer shared by the report and the batch index
 * (src/render/pdfdoc.c): one document with its UTF-8 DejaVu fonts loaded once, libharu's errors
 * recorded by one handler and turned into an rbs_error, the dates from SOURCE_DATE_EPOCH, pages, an
 * outline entry helper, and a text cursor that runs down the page (wrapped paragraphs, tables that
 * repeat their header after a page break). Coordinates: x from the left edge, y from the top of the
 * page [pt] unless a function says "baseline" (PDF coordinates, from the bottom). */
#ifndef RBS_PDFDOC_H
#define RBS_PDFDOC_H

#include <hpdf.h>
#include <stddef.h>
#include <time.h>

#include "rbs/canvas.h"
#include "rbs/error.h"

#define RBS_PDFDOC_FONT_REGULAR "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#define RBS_PDFDOC_FONT_BOLD "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"
#define RBS_PDFDOC_FONT_MONO "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"

typedef struct rbs_pdfdoc {
    HPDF_Doc pdf;
    HPDF_Encoder enc;             /* UTF-8 (outline titles) */
    HPDF_Font font, bold, mono;   /* DejaVu Sans, Bold, Mono (mono NULL unless asked for) */
    rbs_canvas_fonts *fonts;      /* the document's font cache (owned), shared with vector figures */
    /* pages */
    double page_w, page_h;        /* size of new pages [pt] */
    HPDF_Page page;               /* current page, NULL before the first */
    HPDF_Page *pages;             /* every page in order (owned) */
    size_t npages, cap;
    /* the text cursor: margins, text width and the lowest y text may reach [pt] */
    double margin_l, margin_t, bottom, text_w;
    double y;                     /* cursor from the top of the page */
    /* errors: the first libharu error (filled by the handler) and the document's status */
    HPDF_STATUS code, detail;
    int failed;
    rbs_error *err;
    int st;
    /* issue 23, no text outside its box: text drawn wider than its box (a table cell less its 3 pt padding, a
       paragraph's line, or past the right edge of the text area), counted as drawn; the first one's text and
       widths in overflow_first ("" when none) */
    size_t overflow;
    char overflow_first[240];
} rbs_pdfdoc;

/* A table of at most 8 columns. */
typedef struct rbs_pdfdoc_table {
    int ncol;
    double w[8];       /* column widths [pt] */
    int right[8];      /* 1: right aligned */
    const char *head[8];
    double size;       /* font size [pt] */
} rbs_pdfdoc_table;

/* Open a document (Flate compression of everything, UTF-8) with DejaVu Sans and Bold, and Mono when
 * with_mono. d must not move until rbs_pdfdoc_close (the error handler points at it); err is kept for
 * later errors. Page size and margins are the caller's to set. */
int rbs_pdfdoc_open(rbs_pdfdoc *d, int with_mono, rbs_error *err);
/* Free the document and the page list. Accepts a document that failed to open. */
void rbs_pdfdoc_close(rbs_pdfdoc *d);

/* After a block of libharu calls: a recorded libharu error becomes the document's status (RBS_ELIB,
 * naming what was being written). Returns the status. */
int rbs_pdfdoc_check(rbs_pdfdoc *d, const char *what);
/* Set the status (the first failure wins); returns the status. */
int rbs_pdfdoc_fail(rbs_pdfdoc *d, int status, const char *msg);

/* The document time: SOURCE_DATE_EPOCH when set to a non-negative integer (reproducible), else now. */
time_t rbs_pdfdoc_epoch(void);
/* Creation and modification dates from rbs_pdfdoc_epoch; date (may be NULL) receives it as
 * "YYYY-MM-DD HH:MM UTC". */
void rbs_pdfdoc_dates(rbs_pdfdoc *d, char *date, size_t len);

/* Append a page of page_w × page_h and put the cursor at the top margin. */
void rbs_pdfdoc_new_page(rbs_pdfdoc *d);
/* A new page unless h more points fit above the bottom. */
void rbs_pdfdoc_ensure(rbs_pdfdoc *d, double h);
/* Move the cursor down by h. */
void rbs_pdfdoc_gap(rbs_pdfdoc *d, double h);

/* An outline entry under parent (NULL: top level) pointing at the cursor on the current page; NULL when
 * libharu failed (the status says so). */
HPDF_Outline rbs_pdfdoc_outline(rbs_pdfdoc *d, HPDF_Outline parent, const char *title);

/* Width [pt] of the first len bytes of s. */
double rbs_pdfdoc_text_width(HPDF_Font f, double size, const char *s, size_t len);
/* How many bytes of s fit in w [pt] at f/size: all of s when it fits, else the longest prefix of whole
 * characters, cut after a space or one of "-_./" when one lies in its last two thirds; at least 1. */
size_t rbs_pdfdoc_fit_len(HPDF_Font f, double size, const char *s, double w);
/* s in lines no wider than w (rbs_pdfdoc_fit_len), the first with its top at ytop, the next line_h lower;
 * returns the number of lines (one for a text that fits: drawn as rbs_pdfdoc_text would draw it). */
int rbs_pdfdoc_text_wrap(rbs_pdfdoc *d, HPDF_Font f, double size, double x, double ytop, double w, double line_h,
                         const char *s);
/* s into out (n bytes) as it is when it fits in w [pt], else with characters from its middle replaced by
 * "…" so that it fits (a name keeps its head and tail). */
void rbs_pdfdoc_ellipsize(HPDF_Font f, double size, const char *s, double w, char *out, size_t n);
/* Text with its baseline at (x, y_base) in PDF coordinates on the current page. */
void rbs_pdfdoc_text_out(rbs_pdfdoc *d, HPDF_Font f, double size, double x, double y_base, const char *s);
/* Text with its top at ytop; nothing for an empty string or after a failure. */
void rbs_pdfdoc_text(rbs_pdfdoc *d, HPDF_Font f, double size, double x, double ytop, const char *s);
/* The same right-aligned at xr. */
void rbs_pdfdoc_text_right(rbs_pdfdoc *d, HPDF_Font f, double size, double xr, double ytop, const char *s);
/* Fill colour of the following text. */
void rbs_pdfdoc_rgb(rbs_pdfdoc *d, double r, double g, double b);
/* Horizontal rule from x0 to x1 at y (from the top), line width lw [pt]. */
void rbs_pdfdoc_hline(rbs_pdfdoc *d, double x0, double x1, double y, double lw);

/* Wrapped paragraph at the cursor, indented by indent: an optional bold lead-in, then the text; page
 * breaks between lines. */
void rbs_pdfdoc_para_lead(rbs_pdfdoc *d, const char *lead, const char *s, double size, double indent);
void rbs_pdfdoc_para(rbs_pdfdoc *d, const char *s, double size);
/* The same in the column x .. x + w [pt from the left edge] (figure captions beside each other). */
void rbs_pdfdoc_para_box(rbs_pdfdoc *d, double x, double w, const char *lead, const char *s, double size);
/* The height [pt] that paragraph takes at width w (its lines × 1.32 size); nothing is written. */
double rbs_pdfdoc_para_height(rbs_pdfdoc *d, double w, const char *lead, const char *s, double size);

/* Issue 23: the next line of s (up to its end; s holds no '\n') that fits w [pt] at t's size and regular font:
 * its length in bytes, cut after a word, or inside a word longer than w (at a UTF-8 character boundary);
 * *next the start of the line after it (spaces skipped). */
size_t rbs_pdfdoc_table_wrap(const rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *s, double w, const char **next);

/* Tables: begin (optional caption paragraph with a bold lead such as "Table 3.", then the header), rows
 * (the header is repeated after a page break), end (closing rule). */
void rbs_pdfdoc_table_begin(rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *lead, const char *caption);
void rbs_pdfdoc_table_row(rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *const *cells);
void rbs_pdfdoc_table_end(rbs_pdfdoc *d);
/* A row whose cells are wrapped at white space to their column widths (less 6 pt of padding; a word longer
 * than its column stands alone on its line), as many lines as the longest cell needs, kept on one page when
 * it fits on one, with a thin rule above it. Cells at most 1023 bytes. */
void rbs_pdfdoc_table_row_wrap(rbs_pdfdoc *d, const rbs_pdfdoc_table *t, const char *const *cells);

/* Save the document into memory: *out (malloc'ed, *len bytes). */
int rbs_pdfdoc_save(rbs_pdfdoc *d, unsigned char **out, size_t *len);

#endif
