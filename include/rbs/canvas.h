/* rbs/canvas.h — a narrow 2-D drawing interface with three back-ends: cairo (PNG/SVG/PDF exports),
 * libharu (vector figures inside the report's PDF document) and a recording one (the libharu back-end's
 * drawing as a display list made without a document, e.g. on another thread, replayed into a page later).
 *
 * Why this design. The plot layer uses about thirty cairo calls (paths, strokes, fills, clips, a
 * transform stack, dashes, alpha, one linear gradient, image layers, pango layouts). Putting exactly those
 * operations behind one interface lets the same figure code draw on a cairo_t or straight into an
 * HPDF_Page. The alternatives do not work with our document: a cairo recording surface has no public API
 * to walk its contents (only to replay them onto another cairo surface), and a cairo PDF surface writes a
 * complete PDF file of its own, which cannot be embedded into a libharu document (libharu has no way to
 * import pages or form XObjects). Converting cairo_copy_path per stroke would cover paths only, not the
 * state (dash, alpha, clips), images or text. One interface keeps both outputs identical by construction:
 * text is laid out and measured by pango in both back-ends (same PangoContext settings: 72 dpi, hint
 * metrics off), and only the final output differs (cairo glyphs vs PDF text runs in the embedded DejaVu
 * font, so figure words are searchable).
 *
 * Threads: libharu documents are not thread-safe, so the report records its figures concurrently (one
 * recording canvas per figure and thread; pango's default font map is per thread since pango 1.32.6, and
 * rbs_canvas_layout makes a new context per layout) and replays the recordings one after the other in
 * document order. A replay writes exactly the bytes that drawing straight into the page would have written
 * (the libharu back-end is itself a recording replayed as it goes), so the document does not depend on
 * the number of threads.
 *
 * Coordinates: cairo's convention everywhere — user units are points, x to the right, y DOWN, angles in
 * radians measured from +x towards +y (clockwise on screen), as cairo_arc. The libharu back-end maps its
 * user space (0,0)–(w,h) onto a rectangle of the page with one flip; it keeps its own transformation matrix
 * and writes path coordinates in the rectangle's space (placed on the page by one PDF Concat), so a path
 * survives a transform change (as in cairo), fill_preserve can replay it, and a recording does not depend
 * on where it is replayed.
 *
 * Errors are sticky, as in cairo: drawing calls return nothing; rbs_canvas_status() reports the first
 * failure (cairo status, libharu error code, invalid pango markup, out of memory) as RBS_ELIB/RBS_ENOMEM.
 * The libharu back-end writes to its page when rbs_canvas_status or rbs_canvas_free is called (libharu
 * errors show then); a recording reports libharu errors from rbs_canvas_replay.
 *
 * Ownership: the canvas borrows the cairo_t / HPDF_Doc / HPDF_Page / font cache; it never frees them.
 * Not thread-safe per object; no globals. */
#ifndef RBS_CANVAS_H
#define RBS_CANVAS_H

#include <cairo.h>
#include <hpdf.h>
#include <pango/pangocairo.h>
#include <stddef.h>

#include "rbs/error.h"

typedef struct rbs_canvas rbs_canvas;

/* Per-document cache of what the libharu back-end creates once per document: the DejaVu TrueType fonts
 * (UTF-8 encoding; loaded on first use) and one ExtGState per alpha value. Also repairs libharu 2.3's
 * ToUnicode CMap of every font it hands out (see rbs_canvas_fonts_get). Free it after HPDF_Free or
 * before; it owns no libharu object (they belong to the document). */
typedef struct rbs_canvas_fonts rbs_canvas_fonts;

/* Directory of the DejaVu TrueType files (Debian fonts-dejavu-core). */
#define RBS_CANVAS_FONT_DIR "/usr/share/fonts/truetype/dejavu/"

enum { RBS_CANVAS_CAP_BUTT = 0, RBS_CANVAS_CAP_ROUND = 1, RBS_CANVAS_CAP_SQUARE = 2 };
enum { RBS_CANVAS_JOIN_MITER = 0, RBS_CANVAS_JOIN_ROUND = 1, RBS_CANVAS_JOIN_BEVEL = 2 };
enum { RBS_CANVAS_FONT_SANS = 0, RBS_CANVAS_FONT_SANS_BOLD, RBS_CANVAS_FONT_SANS_OBLIQUE,
       RBS_CANVAS_FONT_SANS_BOLD_OBLIQUE, RBS_CANVAS_FONT_MONO, RBS_CANVAS_FONT_MONO_BOLD, RBS_CANVAS_NFONTS };

/* --- font cache -------------------------------------------------------------------------------------- */

/* New cache for document pdf (borrowed). Returns RBS_OK or RBS_ENOMEM. */
int rbs_canvas_fonts_new(HPDF_Doc pdf, rbs_canvas_fonts **out, rbs_error *err);
void rbs_canvas_fonts_free(rbs_canvas_fonts *f);

/* The document's font `which` (RBS_CANVAS_FONT_*) in UTF-8 encoding, loaded (embedded) on first use, with
 * its ToUnicode CMap rewritten as a proper identity bfrange map (libharu 2.3.0 writes a `begincidrange`
 * there, which poppler rejects: "Invalid 'begincidrange'"). Report body text can use these fonts too, so
 * one document has one copy of each font. Returns RBS_OK, or RBS_ELIB (missing font file, libharu error). */
int rbs_canvas_fonts_get(rbs_canvas_fonts *f, int which, HPDF_Font *font, rbs_error *err);

/* --- construction ------------------------------------------------------------------------------------ */

/* Canvas drawing on cr (borrowed; its current transform is the canvas's user space). */
int rbs_canvas_new_cairo(cairo_t *cr, rbs_canvas **out, rbs_error *err);

/* Canvas drawing on page of pdf: user space (0,0)-(w,h) [pt], y down, is mapped onto the page rectangle
 * with lower-left corner (left, bottom) [pt, PDF page coordinates] and size w x h [pt], clipped to it.
 * fonts: the document's cache (borrowed). Wraps everything in one GSave/GRestore pair (closed by
 * rbs_canvas_free). Page coordinates up to 1310 pt (A3 and smaller; RBS_EINVAL beyond). */
int rbs_canvas_new_hpdf(HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left, double bottom,
                        double w, double h, rbs_canvas **out, rbs_error *err);

/* Canvas recording the drawing of a w x h [pt] region (user space (0,0)-(w,h), y down, as
 * rbs_canvas_new_hpdf) into a display list: no document, page or font cache is touched, so it may be
 * drawn on any thread. Pixels of image and mask layers are copied. Sizes up to 1310 pt (RBS_EINVAL
 * beyond, or when not finite and positive). Free with rbs_canvas_free. */
int rbs_canvas_new_record(double w, double h, rbs_canvas **out, rbs_error *err);

/* Draws recording rec (borrowed, unchanged; may be replayed again) into page of pdf with the region's
 * lower-left corner at (left, bottom) [pt, PDF page coordinates], clipped to the region: the same bytes
 * as rbs_canvas_new_hpdf(pdf, page, fonts, left, bottom, w, h) followed by the same drawing. Fonts,
 * ExtGStates and images are created in the document here, in the order of the drawing. Returns RBS_OK;
 * the recording's own sticky error (nothing is drawn then); RBS_ELIB for a libharu failure; RBS_EINVAL for
 * a canvas that is not a recording or a NULL document, page or font cache. Not thread-safe per document. */
int rbs_canvas_replay(const rbs_canvas *rec, HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left,
                      double bottom, rbs_error *err);

/* Deflates, on `threads` OpenMP threads (0: the OpenMP default), the content streams of pages[0 .. n) of
 * pdf and the images (with their soft masks) they draw — what libharu (HPDF_COMP_ALL) would deflate one
 * after the other when saving. Call it when nothing more is drawn on those pages, just before saving. The
 * saved document has the same bytes as without it (zlib's default parameters, as libharu; zlib's output
 * does not depend on how its input is fed). Returns RBS_OK, RBS_ENOMEM or RBS_ELIB. */
int rbs_canvas_precompress(HPDF_Doc pdf, const HPDF_Page *pages, size_t n, unsigned threads, rbs_error *err);

/* Ends the drawing (libharu: balances the save stack) and frees the canvas. Accepts NULL. */
void rbs_canvas_free(rbs_canvas *c);

/* First error since creation (sticky): RBS_OK or the status, with the message in err. Also checks
 * cairo's status / libharu's error code. */
int rbs_canvas_status(rbs_canvas *c, rbs_error *err);

/* Records a failure of the caller's drawing (e.g. no memory for an image layer) in the sticky status
 * (ignored when an error is already recorded); what: a short description. */
void rbs_canvas_set_error(rbs_canvas *c, int status, const char *what);

/* --- state --------------------------------------------------------------------------------------------- */
void rbs_canvas_save(rbs_canvas *c);
void rbs_canvas_restore(rbs_canvas *c);
void rbs_canvas_translate(rbs_canvas *c, double tx, double ty);
void rbs_canvas_scale(rbs_canvas *c, double sx, double sy);
void rbs_canvas_rotate(rbs_canvas *c, double angle); /* radians, +x towards +y, as cairo_rotate */
void rbs_canvas_set_rgb(rbs_canvas *c, double r, double g, double b);
void rbs_canvas_set_rgba(rbs_canvas *c, double r, double g, double b, double a);
void rbs_canvas_set_line_width(rbs_canvas *c, double w); /* user units at stroke time, as cairo */
/* dashes: n lengths [user units] (n = 0: solid), offset into the pattern */
void rbs_canvas_set_dash(rbs_canvas *c, const double *dashes, int n, double offset);
void rbs_canvas_set_line_cap(rbs_canvas *c, int cap);   /* RBS_CANVAS_CAP_* */
void rbs_canvas_set_line_join(rbs_canvas *c, int join); /* RBS_CANVAS_JOIN_* */

/* --- paths (cairo semantics) -------------------------------------------------------------------------- */
void rbs_canvas_move_to(rbs_canvas *c, double x, double y);
void rbs_canvas_line_to(rbs_canvas *c, double x, double y);
void rbs_canvas_curve_to(rbs_canvas *c, double x1, double y1, double x2, double y2, double x3, double y3);
void rbs_canvas_close_path(rbs_canvas *c);
void rbs_canvas_new_sub_path(rbs_canvas *c);
void rbs_canvas_new_path(rbs_canvas *c);
void rbs_canvas_rectangle(rbs_canvas *c, double x, double y, double w, double h);
/* arc of centre (xc, yc), radius r from angle a1 to a2 in the direction of increasing angle (cairo_arc) */
void rbs_canvas_arc(rbs_canvas *c, double xc, double yc, double r, double a1, double a2);
void rbs_canvas_stroke(rbs_canvas *c);
void rbs_canvas_stroke_preserve(rbs_canvas *c);
void rbs_canvas_fill(rbs_canvas *c);
void rbs_canvas_fill_preserve(rbs_canvas *c);
void rbs_canvas_clip(rbs_canvas *c); /* intersects the clip with the path (nonzero rule), clears the path */

/* Fills the current path with a linear gradient from (x0,y0) to (x1,y1) [user units], n stops at offsets
 * off[k] in [0,1] (ascending) with colours rgb[3k..3k+2]; padded beyond the ends (cairo's EXTEND_PAD).
 * libharu: a 256 x 1 image strip clipped to the path. Clears the path. */
void rbs_canvas_fill_linear(rbs_canvas *c, double x0, double y0, double x1, double y1, const double *off,
                            const double *rgb, int n);

/* Draws an image layer: data is cairo ARGB32 (premultiplied, native-endian uint32 per pixel), iw x ih
 * pixels, stride bytes per row, row 0 on top, mapped onto the user rectangle (x, y, w, h). cairo: filter
 * GOOD when smooth, else NEAREST, extend PAD (as plot.c's heat map). libharu: an RGB image, plus a DeviceGray
 * soft mask when some pixel is not opaque; libharu 2.3 cannot set /Interpolate, so viewers show the pixels
 * (nearest) — pass an image at the resolution wanted on paper when smooth matters. */
void rbs_canvas_image(rbs_canvas *c, const unsigned char *data, int iw, int ih, int stride, double x, double y,
                      double w, double h, int smooth);

/* Paints the current colour through a coverage mask: alpha is 8-bit (0 transparent .. 255 the current
 * colour's own alpha), iw x ih pixels, stride bytes per row, row 0 on top, mapped onto the user rectangle
 * (x, y, w, h). For one-colour layers such as point clouds: the libharu back-end writes a 1 x 1 RGB image
 * of the colour with the mask as its DeviceGray soft mask (PDF 1.7 §11.6.5.3); cairo: cairo_mask with
 * filter GOOD. */
void rbs_canvas_mask(rbs_canvas *c, const unsigned char *alpha, int iw, int ih, int stride, double x, double y,
                     double w, double h);

/* The same with the coverage taken from the alpha channel of cairo ARGB32 pixels (native-endian uint32,
 * stride >= 4 iw): a cloud rasterised by cairo into an ARGB32 surface, where pixman composites translucent
 * dots on a fast path (into A8 it takes a generic path that clears a 24 KB buffer per dot), gives the same
 * coverage. */
void rbs_canvas_mask_argb32(rbs_canvas *c, const unsigned char *data, int iw, int ih, int stride, double x,
                            double y, double w, double h);

/* --- text ---------------------------------------------------------------------------------------------- */

/* A pango layout for this canvas (caller unrefs with g_object_unref): font "family size" from font_desc
 * (e.g. "DejaVu Sans"; NULL: DejaVu Sans) at size [pt]; markup is pango markup (NULL: an empty layout).
 * One context set-up in both back-ends — the default pango-cairo font map, 72 dpi, hint metrics and hint
 * style off, glyph positions not rounded to device pixels — so both measure text identically whatever the
 * device transform. Invalid markup is shown as plain text and makes the canvas status RBS_ELIB. Returns
 * NULL only when out of memory. */
PangoLayout *rbs_canvas_layout(rbs_canvas *c, const char *font_desc, double size, const char *markup);

/* Shows layout with its top-left corner at the current point, in the current colour (cairo:
 * pango_cairo_show_layout). libharu: one PDF text run per pango run (font, size and baseline rise of the
 * run, so <sub>/<sup> are separate runs), character spacing set so that each run spans pango's width;
 * wrapped lines, alignment and ellipsis ("…") as pango laid them out. Colour: the canvas's current colour
 * for the whole layout (markup colour attributes such as foreground= are not carried into the PDF; the
 * plot layer uses none). Clears the path. */
void rbs_canvas_show_layout(rbs_canvas *c, PangoLayout *layout);

#endif
