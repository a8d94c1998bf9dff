/* rbs/cases.h — the review-case matrix of one variant (doc/method.md §8.1): a row per case with its
 * overrides, verdict per method and tightest criterion (or its error), the design verdict that passes only
 * when every case passes, the governing case, and DIR/<variant>/cases.json. */
#ifndef RBS_CASES_H
#define RBS_CASES_H

#include <stddef.h>
#include "rbs/error.h"
#include "rbs/variant.h"

typedef struct rbs_case_row {
    rbs_variant_case c;       /* name, overrides, note (name "as-written" for the variant itself) */
    int ok;                   /* 0: the case failed to run; error says why */
    char error[512];
    char results[512];        /* its results.json, relative to cases.json's folder */
    int verdict[RBS_NMETHODS];           /* [RBS_METHOD_*]: 1 pass, 0 fail, -1 no verdict (no range, method not run) */
    double headroom[RBS_NMETHODS];       /* of the tightest criterion (rbs_report_text_tightest), NAN when none */
    char tightest[RBS_NMETHODS][128];    /* its brief text ("" when none) */
    int informative;          /* 1: a dry case (seal.model = none): reported, not part of the design verdict */
    double critical[RBS_NMETHODS];       /* first critical speed [rad/s] per method (sweep event; NAN when none) */
    double linear_critical[RBS_NMETHODS];/* the linearised first critical speed [rad/s] (NAN when none) */
    double seal_k_rated[RBS_NMETHODS];   /* seal direct stiffness K [N/m] at the swept speed nearest the rated speed */
    double loss[RBS_NMETHODS];           /* located loss of synchronous stability [rad/s] (Floquet; NAN when none) */
    /* in-process only (not in cases.json): the case's results for the report's overlays and criterion
     * tables (NULL: not loaded); freed by whoever set it (res_owned) */
    struct rbs_results *res;
    int res_owned;
} rbs_case_row;

/* Design verdict of method over the rows (informative rows left out): 1 when every case passes, 0 when one fails, -1 when none fails
 * but a case has no verdict (failed to run, no operating range). *governing: the row that decides it — the
 * failing case with the least headroom, else the case with the least headroom — or -1. */
int rbs_cases_design_verdict(const rbs_case_row *rows, size_t n, int method, int *governing);

/* Write cases.json at path atomically: {"format": "rbsreport-cases", "version": 1, "variant", "cases": [...],
 * "design_verdict": {"vp", "traditional"}, "governing_case": {...}}. */
int rbs_cases_write(const char *path, const char *variant, const rbs_case_row *rows, size_t n, rbs_error *err);

/* The case matrix now (cur, n_cur) against a baseline's (base, n_base), method by method: a case whose
 * verdict turned from pass to fail, a design verdict that turned from pass to fail or is no longer given,
 * and a judged case of the baseline that is gone are regressions. *text (malloc'ed, caller frees; may be
 * NULL) lists every difference, regressions marked, one per line, each prefixed with label; returns the
 * number of regressions in *n_reg. */
int rbs_cases_compare(const rbs_case_row *cur, size_t n_cur, const rbs_case_row *base, size_t n_base,
                      const char *label, char **text, size_t *n_reg, rbs_error *err);

/* Read cases.json (as rbs_cases_write writes it): *rows (malloc'ed, caller frees) and *n; variant (len bytes)
 * receives its variant name. RBS_EPARSE naming the path and the key for anything else. */
int rbs_cases_read(const char *path, rbs_case_row **rows, size_t *n, char *variant, size_t len, rbs_error *err);

#endif
