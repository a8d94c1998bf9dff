/* canvas_priv.h — private to src/render/canvas*.c: the canvas's state, display-list records and the
 * rbs_cv_* helpers its pieces share. Not installed; see rbs/canvas.h for the interface. */
#ifndef RBS_CANVAS_PRIV_H
#define RBS_CANVAS_PRIV_H

#include <hpdf.h>

#include "rbs/canvas.h"
#include "rbs/error.h"

enum { BK_CAIRO = 0, BK_HPDF = 1, BK_REC = 2 };
enum { OP_MOVE, OP_LINE, OP_CURVE, OP_CLOSE };

/* display-list operations (one libharu call each, unless noted) */
enum {
    R_GSAVE, R_GRESTORE, R_PATH /* MoveTo + the path text */, R_FILL, R_STROKE, R_CLIP /* Clip + EndPath */,
    R_RGB_STROKE, R_RGB_FILL, R_ALPHA /* ExtGState of the (stroke, fill) alpha pair */, R_CAP, R_JOIN,
    R_WIDTH, R_DASH, R_CONCAT, R_TEXT_BEGIN, R_TEXT_END, R_TEXT /* font, Tf, Tc, Tm, Tj */,
    R_IMAGE /* image object(s), GSave, Concat, DrawImage, GRestore */
};

typedef struct pstate {
    cairo_matrix_t m; /* user -> region (PDF units of 1/HPDF_UNITS pt, y up) */
    double lw;
    double dash[8];
    int ndash;
    double doff;
    int cap, join;
    double r, g, b, a;
} pstate;

typedef struct pseg {
    int op;
    double p[6]; /* region coordinates */
} pseg;

typedef struct rop {
    int op;
    int i, j;           /* integer arguments: cap, join, dash count + phase, font + characters, image size */
    int rw, rh, alpha;  /* images: RGB plane size, 1 when an alpha plane (i x j) follows it */
    double v[8];        /* real arguments */
    size_t off, len;    /* path or text bytes in the canvas's text buffer */
    unsigned char *px;  /* images: owned pixels (RGB plane, then the alpha plane) */
} rop;

#define MAX_DEPTH 64
#define MAX_ALPHA 64

struct rbs_canvas_fonts {
    HPDF_Doc pdf;
    HPDF_Font font[RBS_CANVAS_NFONTS];
    int nalpha;
    int akey[MAX_ALPHA]; /* stroke alpha * 1000 * 1001 + fill alpha * 1000 */
    HPDF_ExtGState gs[MAX_ALPHA];
};

/* where a recording is replayed, and the first failure there */
typedef struct player {
    HPDF_Doc pdf;
    HPDF_Page page;
    rbs_canvas_fonts *fonts;
    double left, bottom;
    int st;
    char msg[RBS_ERRMSG_LEN];
} player;

struct rbs_canvas {
    int kind;
    int st;
    char msg[RBS_ERRMSG_LEN];
    /* cairo */
    cairo_t *cr;
    /* recording (BK_REC, BK_HPDF) */
    double w, h; /* region [pt] */
    pstate s[MAX_DEPTH];
    int depth;
    pseg *path;
    size_t np, cap;
    int has_cur;
    double cx, cy;   /* current point, user space */
    double sx0, sy0; /* start of the current sub-path, user space */
    rop *ops;
    size_t nops, capops;
    char *txt;
    size_t ntxt, captxt;
    /* BK_HPDF: the page the recording goes to, how much of it has gone */
    player pl;
    size_t done;
    int opened;
};

/* The libharu back-end writes region space in units of 1/HPDF_UNITS pt (one Concat at the start of each
 * canvas) so that path coordinates are short integers (exact in libharu's single-precision reals;
 * resolution 0.04 pt = 14 um). Region coordinates times HPDF_UNITS must stay below libharu's largest real,
 * 32767 (HPDF_LIMIT_MAX_REAL; larger values are clamped): regions up to 1310 pt, A3 (1191 pt) included. */
#define HPDF_UNITS 25.0
#define MAX_PT (32767.0 / HPDF_UNITS)

/* canvas.c */
pstate *rbs_cv_state(rbs_canvas *c);
int rbs_cv_check_target(HPDF_Doc pdf, HPDF_Page page, rbs_canvas_fonts *fonts, double left, double bottom,
                        rbs_error *err);
void rbs_cv_emit_colour(rbs_canvas *c, int stroke, int fill);
void rbs_cv_emit_path(rbs_canvas *c, double scale);
void rbs_cv_fail(rbs_canvas *c, int status, const char *what);
void rbs_cv_free_ops(rbs_canvas *c, size_t from);
rop *rbs_cv_op(rbs_canvas *c, int code);

/* canvas_hpdf.c */
void rbs_cv_flush(rbs_canvas *c);
void rbs_cv_replay_close(player *p, int depth);
void rbs_cv_replay_open(player *p, double w, double h);

#endif
