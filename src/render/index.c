/* index.c — the batch summary PDF (issue 5): a table, one row per variant, with the four events of each
 * method, the status (error, regression, cached) and a link annotation to the variant's report. Built with
 * libharu; errors from libharu's handler are recorded in the context and reported, never ignored. Text in
 * DejaVu Sans (embedded TrueType, UTF-8). */
#include "rbs/index.h"

#include <hpdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rbs/atomic.h"
#include "rbs/version.h"

#define FONT_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#define FONT_BOLD_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"

typedef struct hctx {
    HPDF_STATUS code, detail;
    int failed;
} hctx;

static void on_error(HPDF_STATUS code, HPDF_STATUS detail, void *ud)
{
    hctx *c = ud;
    if (!c->failed) {
        c->code = code;
        c->detail = detail;
    }
    c->failed = 1;
}

static void text_at(HPDF_Page p, HPDF_Font f, double size, double x, double y, const char *s)
{
    HPDF_Page_BeginText(p);
    HPDF_Page_SetFontAndSize(p, f, (HPDF_REAL)size);
    HPDF_Page_TextOut(p, (HPDF_REAL)x, (HPDF_REAL)y, s);
    HPDF_Page_EndText(p);
}

static void fmt_ev(double v, char *b, size_t n)
{
    if (isnan(v))
        snprintf(b, n, "—");
    else
        snprintf(b, n, "%.0f", v);
}

int rbs_index_render(const rbs_index_row *rows, size_t n, const char *path, rbs_error *err)
{
    hctx hc = {0, 0, 0};
    HPDF_Doc pdf = HPDF_New(on_error, &hc);
    if (!pdf)
        return rbs_error_set(err, RBS_ELIB, "libharu: cannot create a document");
    HPDF_SetCompressionMode(pdf, HPDF_COMP_ALL);
    HPDF_UseUTFEncodings(pdf);
    HPDF_SetCurrentEncoder(pdf, "UTF-8");
    const char *fn = HPDF_LoadTTFontFromFile(pdf, FONT_PATH, HPDF_TRUE);
    const char *fb = HPDF_LoadTTFontFromFile(pdf, FONT_BOLD_PATH, HPDF_TRUE);
    if (hc.failed || !fn || !fb) {
        HPDF_Free(pdf);
        return rbs_error_set(err, RBS_ELIB, "libharu: cannot load the DejaVu fonts (%s): error 0x%04X", FONT_PATH,
                             (unsigned)hc.code);
    }
    HPDF_Font font = HPDF_GetFont(pdf, fn, "UTF-8"), bold = HPDF_GetFont(pdf, fb, "UTF-8");
    /* dates: SOURCE_DATE_EPOCH for reproducible output */
    time_t t = time(NULL);
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (sde && *sde)
        t = (time_t)strtoll(sde, NULL, 10);
    struct tm tm;
    gmtime_r(&t, &tm);
    HPDF_Date d = {tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, 'Z', 0, 0};
    HPDF_SetInfoDateAttr(pdf, HPDF_INFO_CREATION_DATE, d);
    HPDF_SetInfoDateAttr(pdf, HPDF_INFO_MOD_DATE, d);
    HPDF_SetInfoAttr(pdf, HPDF_INFO_TITLE, "rbsreport batch summary");
    HPDF_SetInfoAttr(pdf, HPDF_INFO_CREATOR, "rbsreport " RBS_VERSION);
    HPDF_SetInfoAttr(pdf, HPDF_INFO_SUBJECT, "Events per pump variant, VP vs traditional seal model");

    const double W = 841.89, H = 595.28; /* A4 landscape */
    const double col[] = {36, 190, 245, 300, 355, 410, 470, 525, 580, 635, 700};
    const int per_page = 22;
    HPDF_Page page = NULL;
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", &tm);
    for (size_t i = 0; i < n || (n == 0 && !page); i++) {
        if (!page || (i % (size_t)per_page) == 0) {
            page = HPDF_AddPage(pdf);
            HPDF_Page_SetWidth(page, (HPDF_REAL)W);
            HPDF_Page_SetHeight(page, (HPDF_REAL)H);
            text_at(page, bold, 16, 36, H - 48, "rbsreport — batch summary");
            char sub[256];
            snprintf(sub, sizeof sub, "%zu variant(s), %s, rbsreport %s. Events in rad/s; — = not in the swept range.",
                     n, date, RBS_VERSION);
            text_at(page, font, 9, 36, H - 64, sub);
            text_at(page, bold, 9, col[1], H - 92, "VP");
            text_at(page, bold, 9, col[5], H - 92, "traditional");
            static const char *hd[] = {"variant", "crit.", "bif.", "whirl", "thresh.", "crit.", "bif.", "whirl",
                                       "thresh.", "status"};
            for (int k = 0; k < 10; k++)
                text_at(page, bold, 9, col[k], H - 106, hd[k]);
            HPDF_Page_SetLineWidth(page, 0.5);
            HPDF_Page_MoveTo(page, 36, (HPDF_REAL)(H - 111));
            HPDF_Page_LineTo(page, (HPDF_REAL)(W - 36), (HPDF_REAL)(H - 111));
            HPDF_Page_Stroke(page);
            if (n == 0)
                text_at(page, font, 10, 36, H - 130, "No variants were given.");
        }
        if (n == 0)
            break;
        const rbs_index_row *r = &rows[i];
        const double y = H - 126 - 19.0 * (double)(i % (size_t)per_page);
        text_at(page, bold, 9, col[0], y, r->name);
        if (r->ok) {
            for (int m = 0; m < 2; m++)
                for (int e = 0; e < 4; e++) {
                    char b[32];
                    /* column order: VP first (methods index 1), then traditional (index 0) */
                    fmt_ev(r->events[m == 0 ? 1 : 0][e], b, sizeof b);
                    text_at(page, font, 9, col[1 + 4 * m + e], y, b);
                }
            char st[96];
            snprintf(st, sizeof st, "%s%s%s", r->regression ? "REGRESSION" : "ok", r->cached ? " (cached)" : "",
                     r->report[0] ? " — report ↗" : "");
            text_at(page, r->regression ? bold : font, 9, col[9], y, st);
            if (r->report[0]) {
                HPDF_Rect rc = {(HPDF_REAL)col[0], (HPDF_REAL)(y - 4), (HPDF_REAL)(W - 36), (HPDF_REAL)(y + 11)};
                HPDF_Annotation a = HPDF_Page_CreateURILinkAnnot(page, rc, r->report);
                if (a)
                    HPDF_LinkAnnot_SetBorderStyle(a, 0, 0, 0);
            }
        } else {
            char msg[200];
            snprintf(msg, sizeof msg, "FAILED: %.150s", r->error);
            text_at(page, font, 8, col[1], y, msg);
        }
    }
    if (hc.failed) {
        HPDF_Free(pdf);
        return rbs_error_set(err, RBS_ELIB, "libharu error 0x%04X (detail %u) while drawing the index", (unsigned)hc.code,
                             (unsigned)hc.detail);
    }
    rbs_atomic a;
    int st = rbs_atomic_open(&a, path, err);
    if (st != RBS_OK) {
        HPDF_Free(pdf);
        return st;
    }
    /* libharu writes to a file name; save next to the temporary name, then move it over */
    fclose(a.f);
    a.f = NULL;
    if (HPDF_SaveToFile(pdf, a.tmp) != HPDF_OK || hc.failed) {
        HPDF_Free(pdf);
        rbs_atomic_abort(&a);
        return rbs_error_set(err, RBS_EIO, "%s: libharu could not write the PDF (error 0x%04X)", path, (unsigned)hc.code);
    }
    HPDF_Free(pdf);
    if (rename(a.tmp, a.path) != 0) {
        rbs_atomic_abort(&a);
        return rbs_error_set(err, RBS_EIO, "%s: rename failed", path);
    }
    a.tmp[0] = '\0';
    return RBS_OK;
}
