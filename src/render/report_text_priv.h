/* report_text_priv.h — private to src/render/report_text*.c: what the section files of the PDF report share
 * (numbered tables, number formatting, the method and event accessors, multi-line table rows) and the
 * section writers that the table of sections in report_text.c calls. Not installed; see rbs/report_text.h
 * for the interface. */
#ifndef RBS_REPORT_TEXT_PRIV_H
#define RBS_REPORT_TEXT_PRIV_H

#include <stddef.h>

#include "rbs/report_text.h"

/* report_text.c */
extern const char *const rbs_rt_event_name[RBS_NEVENTS];  /* "First critical speed", … (headings) */
extern const char *const rbs_rt_event_lower[RBS_NEVENTS]; /* the same in running text */
/* "revision … · prepared by … · checked by …" ("—" and the key for a missing field) */
void rbs_rt_admin_line(const rbs_results *r, char *buf, size_t n);
/* the method's verdict, NULL when it was not run or no verdict was given */
const rbs_criteria_result *rbs_rt_criteria(const rbs_report_ctx *c, int method);
/* v in the short exponent form (1e-3, 1.5e-6) with at most sig significant digits; returns b */
const char *rbs_rt_e_text(char *b, size_t n, double v, int sig);
/* the value of event e of the method, NAN when the method was not run */
double rbs_rt_ev(const rbs_report_ctx *c, int method, int e);
/* v with dec decimals and a real minus sign, "—" when not finite; fsigned: with "+" when positive */
void rbs_rt_fnum(char *b, size_t n, double v, int dec);
void rbs_rt_fsigned(char *b, size_t n, double v, int dec);
/* the method's results, NULL when it was not run */
const rbs_method_result *rbs_rt_method(const rbs_report_ctx *c, int method);
/* the samples' provenance note without a leading "STAND-IN, NOT CFD." */
const char *rbs_rt_note_tail(const rbs_results *r);
/* a table row whose cells may hold several lines ('\n'): one table row per line */
void rbs_rt_row_lines(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *const *cells);
/* a numbered table ("Table n." before its caption) */
void rbs_rt_table_begin(rbs_report_ctx *c, const rbs_pdfdoc_table *t, const char *caption);

/* the sections (each after its heading, written by rbs_report_text_section) */
/* report_text_summary.c */
void rbs_rt_sec_events(rbs_report_ctx *c);
void rbs_rt_sec_regressions(rbs_report_ctx *c);
void rbs_rt_sec_summary(rbs_report_ctx *c);
/* report_text_model.c */
void rbs_rt_sec_model(rbs_report_ctx *c);
void rbs_rt_sec_samples(rbs_report_ctx *c);
/* report_text_methods.c */
void rbs_rt_sec_floquet(rbs_report_ctx *c);
void rbs_rt_sec_methods(rbs_report_ctx *c);
void rbs_rt_sec_validation(rbs_report_ctx *c);
/* report_text_verdict.c */
void rbs_rt_sec_verdict(rbs_report_ctx *c);

#endif
