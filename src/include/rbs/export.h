/* rbs/export.h — one figure exported alone as PDF, SVG or PNG (src/render/export.c); the report draws
 * its figures as vector graphics itself (rbs/report.h). */
#ifndef RBS_EXPORT_H
#define RBS_EXPORT_H

#include <stddef.h>

#include "rbs/error.h"
#include "rbs/figures.h"
#include "rbs/results.h"

/* Formats. */
enum { RBS_EXPORT_PDF = 0, RBS_EXPORT_SVG = 1, RBS_EXPORT_PNG = 2 };
int rbs_export_format_parse(const char *s); /* -1 when unknown */
const char *rbs_export_format_ext(int fmt);

/* Render one figure at width_mm to path (atomic: temporary file + rename). PNG at dpi; vector formats
 * ignore dpi. */
int rbs_export_figure(const rbs_results *r, const rbs_figure *f, int fmt, double width_mm, double dpi,
                      const char *path, rbs_error *err);

/* Insert a pHYs chunk (dpi as pixels per metre, unit metre) after the IHDR chunk of the PNG stream
 * (*png, *n) (malloc'ed; reallocated, *n grows by 21 bytes). RBS_EINVAL when it is not a PNG stream
 * starting with IHDR or dpi is outside 1 .. 1e6; RBS_ENOMEM. */
int rbs_export_png_set_dpi(unsigned char **png, size_t *n, double dpi, rbs_error *err);

/* issue 23: cairo's SVG text in[0..n) compacted (src/render/export.c): the numbers of path data (d) and of
 * glyph placements (<use x y>) on a 0.01-pt grid in their shortest form, path data with relative line-tos
 * (runs decimated within 0.03 pt) and curves, separators only where the path grammar needs them, no move
 * back to a subpath's start after a close, each segment of a plain stroke (no fill, no dashes) written
 * once; glyph ids "glyph0-1" as "g0-1"; each distinct style attribute replaced by a class of one CSS sheet
 * after the <svg> tag; cairo's surface and image ids numbered per file; everything else copied. *out
 * malloc'ed (caller frees), *out_len its length. RBS_ENOMEM; RBS_ELIB when there is no <svg> element. */
int rbs_export_svg_compact(const char *in, size_t n, char **out, size_t *out_len, rbs_error *err);

#endif
