/* index.c — the batch summary PDF (rbs/index.h): a table, one row per variant, with the four events of
 * each method, the design-review verdict of each method and the tightest margin (the criterion with the
 * smallest headroom over its requirement: core's rbs_criteria_tightest, worded by rbs_report_text_tightest), the status (error, regression,
 * cached) and a link annotation to the variant's report.
 * Built on the document layer (rbs/pdfdoc.h: DejaVu fonts, libharu errors recorded and reported, never
 * ignored; dates from SOURCE_DATE_EPOCH), A4 landscape, 22 variants a page. */
#include "rbs/index.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/file.h"
#include "rbs/pdfdoc.h"
#include "rbs/report_text.h"
#include "rbs/results.h"
#include "rbs/warnings.h"
#include "rbs/version.h"

static void fmt_ev(double v, char *b, size_t n)
{
    if (isnan(v))
        snprintf(b, n, "—");
    else
        snprintf(b, n, "%.0f", v);
}

void rbs_index_row_verdict(rbs_index_row *row, const rbs_results *r)
{
    row->verdict_set = 1;
    row->tightest[0] = '\0';
    double best = INFINITY;
    for (int m = 0; m < RBS_NMETHODS; m++) { /* by id; a tie keeps the first */
        const rbs_method_result *mr = rbs_results_method(r, m);
        row->verdict[m] = mr && mr->criteria.given ? (mr->criteria.pass ? 1 : 0) : -1;
        double head;
        char brief[128];
        if (rbs_report_text_tightest(r, m, &head, brief, sizeof brief) >= 0 && head < best) {
            best = head;
            snprintf(row->tightest, sizeof row->tightest, "%s: %s", rbs_method_info_of(m)->short_title, brief);
        }
    }
    /* too few speeds produced results (every one failed, say): no verdict ("none"), and the row says why in
     * the words of results.json and the report (rbs_warnings_inconclusive_apply), as far as the column holds */
    size_t ok = 0, all = 0;
    if (!rbs_warnings_conclusive(r, NULL, 0, &ok, &all)) {
        for (int m = 0; m < RBS_NMETHODS; m++)
            row->verdict[m] = rbs_results_method(r, m) ? -2 : -1;
        snprintf(row->tightest, sizeof row->tightest, "no verdict: only %zu of %zu speeds produced results", ok, all);
    }
}

/* The verdict of a row whose caller did not fill it: from results.json beside its report. */
static void row_verdict_from_file(const rbs_index_row *in, const char *index_path, rbs_index_row *out)
{
    *out = *in;
    for (int m = 0; m < RBS_NMETHODS; m++)
        out->verdict[m] = -1;
    out->tightest[0] = '\0';
    if (in->verdict_set || !in->ok || !in->report[0])
        return;
    char p[4096];
    const char *slash = strrchr(index_path, '/');
    int dl = slash ? (int)(slash - index_path) + 1 : 0;
    const char *rs = strrchr(in->report, '/');
    int rl = rs ? (int)(rs - in->report) + 1 : 0;
    snprintf(p, sizeof p, "%.*s%.*sresults.json", dl, index_path, rl, in->report);
    rbs_results *r = NULL;
    rbs_error e;
    rbs_error_clear(&e);
    if (rbs_results_read(&r, p, &e) == RBS_OK && r) {
        rbs_index_row_verdict(out, r);
        out->verdict_set = 0;
    } else
        snprintf(out->tightest, sizeof out->tightest, "(verdict not read)");
    rbs_results_free(r);
}

static const char *verdict_word(int v)
{
    return v > 0 ? "PASS" : v == 0 ? "FAIL" : v == -2 ? "none" : "—";
}

int rbs_index_render(const rbs_index_row *rows, size_t n, const char *path, rbs_error *err)
{
    rbs_pdfdoc doc;
    int st = rbs_pdfdoc_open(&doc, 0, err);
    if (st != RBS_OK)
        return st;
    HPDF_Doc pdf = doc.pdf;
    HPDF_Font font = doc.font, bold = doc.bold;
    char date[64];
    rbs_pdfdoc_dates(&doc, date, sizeof date);
    HPDF_SetInfoAttr(pdf, HPDF_INFO_TITLE, "rbsreport batch summary");
    HPDF_SetInfoAttr(pdf, HPDF_INFO_CREATOR, "rbsreport " RBS_VERSION);
    HPDF_SetInfoAttr(pdf, HPDF_INFO_SUBJECT, "Events per pump variant, VP vs traditional seal model");

    const double W = 841.89, H = 595.28; /* A4 landscape */
    /* variant, VP events ×4, traditional events ×4, verdict VP, verdict trad., tightest margin: the columns of
     * the pair the report compares (rbs_method_pair_ids 0: its subject, then its reference) */
    int pair[2];
    rbs_method_pair_ids(0, pair);
    const double col[] = {36, 150, 192, 234, 276, 330, 372, 414, 456, 512, 556, 606};
    const int per_page = 22;
    doc.page_w = W;
    doc.page_h = H;
    for (size_t i = 0; i < n || (n == 0 && !doc.page); i++) {
        if (!doc.page || (i % (size_t)per_page) == 0) {
            rbs_pdfdoc_new_page(&doc);
            if (doc.st)
                break;
            rbs_pdfdoc_text_out(&doc, bold, 16, 36, H - 48, "rbsreport — batch summary");
            char sub[256];
            snprintf(sub, sizeof sub, "%zu variant(s), %s, rbsreport %s. Events in rad/s; — = not in the swept range.",
                     n, date, RBS_VERSION);
            rbs_pdfdoc_text_out(&doc, font, 9, 36, H - 64, sub);
            rbs_pdfdoc_text_out(&doc, font, 8, 36, H - 76,
                                "Design-review verdict per method (— = none given: no operating range); tightest "
                                "margin: the criterion closest to its requirement, of either method.");
            rbs_pdfdoc_text_out(&doc, bold, 9, col[1], H - 92, rbs_method_info_of(pair[0])->title);
            rbs_pdfdoc_text_out(&doc, bold, 9, col[5], H - 92, rbs_method_info_of(pair[1])->title);
            rbs_pdfdoc_text_out(&doc, bold, 9, col[9], H - 92, "verdict");
            const char *hd[] = {"variant", "crit.", "bif.", "whirl", "thresh.", "crit.", "bif.", "whirl",
                                "thresh.", rbs_method_info_of(pair[0])->short_title,
                                rbs_method_info_of(pair[1])->short_title, "tightest margin"};
            for (int k = 0; k < 12; k++)
                rbs_pdfdoc_text_out(&doc, bold, 9, col[k], H - 106, hd[k]);
            rbs_pdfdoc_hline(&doc, 36, W - 36, 111, 0.5);
            if (n == 0)
                rbs_pdfdoc_text_out(&doc, font, 10, 36, H - 130, "No variants were given.");
        }
        if (n == 0)
            break;
        const rbs_index_row *r = &rows[i];
        const double y = H - 126 - 19.0 * (double)(i % (size_t)per_page);
        char shown[sizeof r->name + 8]; /* a long name shortened in the middle to its column */
        rbs_pdfdoc_ellipsize(bold, 9, r->name, col[1] - col[0] - 6, shown, sizeof shown);
        rbs_pdfdoc_text_out(&doc, bold, 9, col[0], y, shown);
        if (r->ok) {
            rbs_index_row vr;
            row_verdict_from_file(r, path, &vr);
            if (r->verdict_set)
                vr = *r;
            for (int m = 0; m < 2; m++)
                rbs_pdfdoc_text_out(&doc, vr.verdict[pair[m]] == 0 ? bold : font, 9, col[9 + m], y,
                                    verdict_word(vr.verdict[pair[m]]));
            rbs_pdfdoc_text_out(&doc, font, 7.5, col[11], y, vr.tightest[0] ? vr.tightest : "—");
            for (int m = 0; m < 2; m++)
                for (int e = 0; e < 4; e++) {
                    char b[32];
                    /* column order: the pair's subject first (VP), then its reference (traditional) */
                    fmt_ev(r->events[pair[m]][e], b, sizeof b);
                    rbs_pdfdoc_text_out(&doc, font, 9, col[1 + 4 * m + e], y, b);
                }
            char status[288];
            snprintf(status, sizeof status, "%s%s%s%s%s", r->regression ? "REGRESSION" : "ok", r->cached ? " (cached)" : "",
                     r->report[0] ? " — report ↗" : "", r->cases[0] ? " — " : "", r->cases);
            rbs_pdfdoc_text_out(&doc, r->regression ? bold : font, 7, col[0], y - 8.5, status);
            if (r->report[0]) {
                HPDF_Rect rc = {(HPDF_REAL)col[0], (HPDF_REAL)(y - 11), (HPDF_REAL)(W - 36), (HPDF_REAL)(y + 11)};
                HPDF_Annotation a = HPDF_Page_CreateURILinkAnnot(doc.page, rc, r->report);
                if (a)
                    HPDF_LinkAnnot_SetBorderStyle(a, 0, 0, 0);
            }
        } else {
            char msg[200];
            snprintf(msg, sizeof msg, "FAILED: %.150s", r->error);
            rbs_pdfdoc_text_out(&doc, font, 8, col[1], y, msg);
        }
    }
    if (rbs_pdfdoc_check(&doc, "the index") != RBS_OK) {
        rbs_pdfdoc_close(&doc);
        return doc.st;
    }
    /* into memory, then the one atomic writer (temporary file, fsync of file and folder, rename) */
    unsigned char *buf = NULL;
    size_t len = 0;
    st = rbs_pdfdoc_save(&doc, &buf, &len);
    rbs_pdfdoc_close(&doc);
    if (st == RBS_OK)
        st = rbs_file_write(path, buf, len, err);
    free(buf);
    return st;
}
