/* test_plot.c — the plotting layer and the figures off-screen, the way cairo's own test suite works:
 * known data -> ARGB image surface -> properties of the pixels: axis extents map where they should, a
 * point lands on the expected pixel, nothing is drawn outside the figure's region (so no clipped text),
 * tick labels never overlap, the waterfall hides what is behind a front trace, heat-map colours, cairo
 * errors mapped to RBS_ELIB. Figures are drawn from the committed fixture tests/data/results-small.json. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <cairo.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "rbs/analysis.h"
#include "rbs/captions.h"
#include "rbs/export.h"
#include "rbs/fig_spectra.h"
#include "rbs/fig_stability.h"
#include "rbs/fig_whirl.h"
#include "rbs/figkit.h"
#include "rbs/file.h"
#include "rbs/figures.h"
#include "rbs/fig_speed.h"
#include "rbs/fig_model.h"
#include "rbs/sweep.h"
#include "rbs/fig_speed.h"
#include "rbs/sweep.h"
#include "rbs/model.h"
#include "rbs/plot.h"
#include "rbs/results.h"
#include "rbs/sim.h"

#define FIXTURE "tests/data/results-small.json"

static uint32_t pixel(cairo_surface_t *s, int x, int y)
{
    cairo_surface_flush(s);
    const unsigned char *d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    return ((const uint32_t *)(d + (size_t)stride * (size_t)y))[x];
}

/* A cairo canvas on cr (the plot layer draws on rbs_canvas). */
static rbs_canvas *wrap(cairo_t *cr)
{
    rbs_canvas *cv = NULL;
    rbs_error err;
    if (rbs_canvas_new_cairo(cr, &cv, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    return cv;
}

/* A white w x h picture (*s) with its cairo context (*cr) and a canvas on it (free all three). */
static rbs_canvas *white_canvas(int w, int h, cairo_surface_t **s, cairo_t **cr)
{
    *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    *cr = cairo_create(*s);
    rbs_canvas *cv = wrap(*cr);
    cairo_set_source_rgb(*cr, 1, 1, 1);
    cairo_paint(*cr);
    return cv;
}

/* white_canvas of 400 x 300 with axes in (20, 10, 360, 280) over x 0 .. 100, y -1 .. 1 */
static rbs_canvas *white_axes(cairo_surface_t **s, cairo_t **cr, rbs_axes *ax)
{
    rbs_canvas *cv = white_canvas(400, 300, s, cr);
    rbs_plot_axes_init(ax, cv, 20, 10, 360, 280);
    rbs_plot_axes_range(ax, 0, 100, -1, 1);
    return cv;
}

static void test_nice_ticks(void **state)
{
    (void)state;
    static const double R[][2] = {{0, 1500}, {90, 1500}, {-0.83, 0.61}, {0.013, 0.087}, {1e-5, 3e-5}, {-1, 1}, {2, 2.0001}};
    for (size_t k = 0; k < sizeof R / sizeof R[0]; k++)
        for (size_t maxt = 2; maxt <= 12; maxt++) {
            double t[RBS_PLOT_MAX_TICKS];
            size_t n;
            double step = rbs_plot_nice_ticks(R[k][0], R[k][1], maxt, t, &n);
            assert_true(n >= 1 || R[k][1] - R[k][0] < step);
            assert_true(n <= maxt);
            /* step = {1, 2, 2.5, 5} x 10^k */
            double e = floor(log10(step)), m = step / pow(10, e);
            assert_true(fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 2.5) < 1e-9 || fabs(m - 5) < 1e-9);
            for (size_t i = 0; i < n; i++) {
                assert_true(t[i] >= R[k][0] - 1e-9 * step && t[i] <= R[k][1] + 1e-9 * step);
                assert_true(fabs(t[i] / step - round(t[i] / step)) < 1e-6);
            }
        }
    double lo = 0.0123, hi = 0.771;
    rbs_plot_nice_range(&lo, &hi);
    assert_true(lo <= 0.0123 && hi >= 0.771 && lo >= 0 && hi <= 1.0);
    char b[32];
    rbs_plot_format(b, sizeof b, -0.5, 1);
    assert_string_equal(b, "\xe2\x88\x92" "0.5");
    rbs_plot_format(b, sizeof b, -0.0001, 1);
    assert_string_equal(b, "0.0");
}

static void test_axes_mapping_and_point(void **state)
{
    (void)state;
    cairo_surface_t *s;
    cairo_t *cr;
    rbs_axes ax;
    rbs_canvas *cv = white_axes(&s, &cr, &ax);
    rbs_error err;
    rbs_plot_axes_labels(&ax, "Ω [rad/s]", "x<sub>1</sub> = X<sub>1</sub>/C", "title");
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    /* the range maps onto the plot area */
    assert_true(fabs(rbs_plot_px(&ax, 0) - ax.plot.x) < 1e-9);
    assert_true(fabs(rbs_plot_px(&ax, 100) - (ax.plot.x + ax.plot.w)) < 1e-9);
    assert_true(fabs(rbs_plot_py(&ax, -1) - (ax.plot.y + ax.plot.h)) < 1e-9);
    assert_true(fabs(rbs_plot_py(&ax, 1) - ax.plot.y) < 1e-9);
    /* plot area inside the region, with room for the labels */
    assert_true(ax.plot.x > ax.outer.x + 10 && ax.plot.y >= ax.outer.y && ax.plot.x + ax.plot.w <= 380 &&
                ax.plot.y + ax.plot.h < 290 - 10);
    /* a point drawn at (25, 0.5) lands on its pixel */
    rbs_series_style st = {{1, 0, 0}, 0, 0, RBS_MARK_CIRCLE, 1, 8, 1};
    double x = 25, y = 0.5;
    rbs_plot_scatter(&ax, &x, &y, 1, 1, &st);
    assert_int_equal(rbs_plot_axes_frame(&ax, &err), RBS_OK);
    int px = (int)floor(rbs_plot_px(&ax, 25)), py = (int)floor(rbs_plot_py(&ax, 0.5));
    uint32_t v = pixel(s, px, py);
    assert_int_equal((v >> 16) & 0xff, 0xff);
    assert_true(((v >> 8) & 0xff) < 0x20 && (v & 0xff) < 0x20);
    /* and not somewhere else */
    v = pixel(s, (int)rbs_plot_px(&ax, 75), (int)rbs_plot_py(&ax, -0.5));
    assert_true(((v >> 8) & 0xff) > 0x80);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

/* Round dots: a dense cloud (an image layer) and a moderate series (zero-length round-capped strokes)
 * both land where the data are, keep the series colour, and darken where translucent dots overlap. */
static void check_dots(size_t n)
{
    cairo_surface_t *s;
    cairo_t *cr;
    rbs_axes ax;
    rbs_canvas *cv = white_axes(&s, &cr, &ax);
    rbs_error err;
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    assert_non_null(x);
    assert_non_null(y);
    /* 8 dots stacked at (23.85, 0.385), one alone at (71.3, -0.415), the rest along y = -0.9 */
    for (size_t i = 0; i < n; i++) {
        x[i] = i < 8 ? 23.85 : i == 8 ? 71.3 : 5.0 + 90.0 * (double)(i - 9) / (double)(n - 9);
        y[i] = i < 8 ? 0.385 : i == 8 ? -0.415 : -0.9;
    }
    rbs_series_style st = {{0.8, 0.1, 0.05}, 0, 0, RBS_MARK_DOT, 1, 3.0, 0.3};
    rbs_plot_scatter(&ax, x, y, n, 1, &st);
    assert_int_equal(rbs_plot_check(cv, "dots", &err), RBS_OK);
    uint32_t a = pixel(s, (int)floor(rbs_plot_px(&ax, 23.85)), (int)floor(rbs_plot_py(&ax, 0.385)));
    uint32_t b = pixel(s, (int)floor(rbs_plot_px(&ax, 71.3)), (int)floor(rbs_plot_py(&ax, -0.415)));
    uint32_t e = pixel(s, (int)floor(rbs_plot_px(&ax, 50)), (int)floor(rbs_plot_py(&ax, 0.5)));
    int ag = (a >> 8) & 0xff, bg = (b >> 8) & 0xff, br = (b >> 16) & 0xff;
    assert_int_equal(e & 0xffffff, 0xffffff); /* nothing where there are no data */
    assert_true(bg < 0xff - 40);                /* a lone dot shows */
    assert_true(br > bg + 20);                  /* in the series colour (red) */
    assert_true(ag < bg - 60);                  /* overlapping translucent dots darken */
    free(x);
    free(y);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

static void test_dots_and_clouds(void **state)
{
    (void)state;
    check_dots(40);
    check_dots(RBS_PLOT_CLOUD_MIN + 37);
}

static int overlap(const rbs_box *a, const rbs_box *b)
{
    return a->x < b->x + b->w && b->x < a->x + a->w && a->y < b->y + b->h && b->y < a->y + a->h;
}

static void test_tick_labels_never_overlap(void **state)
{
    (void)state;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 10, 10);
    cairo_t *cr = cairo_create(s);
    rbs_canvas *cv = wrap(cr);
    static const double W[] = {90, 140, 240, 480};
    static const double H[] = {60, 110, 300};
    static const double R[][2] = {{90, 1500}, {0, 123456}, {-0.0033, 0.0071}, {-1.1, 1.1}, {1e-6, 2e-6}, {-750, 12}};
    for (size_t a = 0; a < 4; a++)
        for (size_t b = 0; b < 3; b++)
            for (size_t k = 0; k < sizeof R / sizeof R[0]; k++) {
                rbs_axes ax;
                rbs_error err;
                rbs_plot_axes_init(&ax, cv, 0, 0, W[a], H[b]);
                rbs_plot_axes_range(&ax, R[k][0], R[k][1], R[(k + 1) % 6][0], R[(k + 1) % 6][1]);
                rbs_plot_axes_labels(&ax, "Ω [rad/s]", "y<sub>2</sub>", NULL);
                if (rbs_plot_axes_layout(&ax, &err) != RBS_OK)
                    continue; /* a region too small for labels is refused, never drawn badly */
                for (int which = 0; which < 2; which++) {
                    const rbs_axis *A = which ? &ax.y : &ax.x;
                    for (size_t i = 0; i < A->nticks; i++) {
                        const rbs_box *bx = &A->tick_box[i];
                        /* inside the region (no clipped labels) */
                        if (!(bx->x >= -0.5 && bx->y >= -0.5 && bx->x + bx->w <= W[a] + 0.5 &&
                                    bx->y + bx->h <= H[b] + 0.5))
                            fail_msg("region %.0f x %.0f, range %zu, %s tick %zu \"%s\" box %.1f %.1f %.1f %.1f", W[a],
                                     H[b], k, which ? "y" : "x", i, A->tick_text[i], bx->x, bx->y, bx->w, bx->h);
                        for (size_t j = i + 1; j < A->nticks; j++)
                            assert_false(overlap(bx, &A->tick_box[j]));
                    }
                }
            }
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

/* Draw a figure inside a transparent margin; every pixel outside the figure's region must stay empty. */
static void check_inside(const rbs_results *r, const rbs_figure *f, double w)
{
    const int M = 30;
    double h = rbs_figure_height(r, f, w);
    int W = (int)ceil(w) + 2 * M, H = (int)ceil(h) + 2 * M;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
    cairo_t *cr = cairo_create(s);
    rbs_canvas *cv = wrap(cr);
    rbs_error err;
    rbs_error_clear(&err);
    int st = rbs_figure_draw(cv, M, M, w, h, r, f, &err);
    if (st != RBS_OK)
        fail_msg("figure %s at %.0f pt: %s", f->id, w, err.msg);
    cairo_surface_flush(s);
    long outside = 0, ink = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint32_t v = pixel(s, x, y);
            int in = x >= M - 1 && x <= M + (int)ceil(w) && y >= M - 1 && y <= M + (int)ceil(h);
            if (!in && (v >> 24) != 0)
                outside++;
            if (in && (v >> 24) != 0 && (v & 0xffffff) != 0xffffff)
                ink++;
        }
    if (outside)
        fail_msg("figure %s at %.0f pt: %ld pixels drawn outside its region", f->id, w, outside);
    if (ink < 500)
        fail_msg("figure %s at %.0f pt: only %ld pixels of ink", f->id, w, ink);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

/* The fixture predates the full spectra (issue 23): give each speed with a spectrum a synthetic full spectrum,
 * its Y spectrum mirrored (forward) and a third of it reversed, so the full-spectrum cascades are drawn too. */
static void synthetic_fullspec(rbs_results *r)
{
    for (int k = 0; k < 2; k++) {
        rbs_method_result *m = &r->methods[k];
        for (size_t i = 0; m->present && i < m->n_speeds; i++) {
            rbs_speed_result *s = &m->speeds[i];
            if (s->n_spectrum < 2 || !s->spectrum_y1 || !s->spectrum_y2)
                continue;
            const size_t nb = s->n_spectrum, nf = 2 * nb - 1;
            s->fullspec_disk = malloc(nf * sizeof(double));
            s->fullspec_journal = malloc(nf * sizeof(double));
            assert_non_null(s->fullspec_disk);
            assert_non_null(s->fullspec_journal);
            for (size_t b = 0; b < nb; b++) {
                s->fullspec_disk[nb - 1 + b] = s->spectrum_y1[b];
                s->fullspec_disk[nb - 1 - b] = s->spectrum_y1[b] / 3.0;
                s->fullspec_journal[nb - 1 + b] = s->spectrum_y2[b];
                s->fullspec_journal[nb - 1 - b] = s->spectrum_y2[b] / 3.0;
            }
            s->n_fullspec = nf;
        }
    }
}

/* The fixture predates the Floquet analysis: give each method a synthetic one (max |mu| rising through 1
 * at 0.61 of the sweep, a complex critical pair) so the Floquet figure is drawn too. */
static void synthetic_floquet(rbs_results *r)
{
    for (int k = 0; k < 2; k++) {
        rbs_method_result *m = &r->methods[k];
        if (!m->present || m->n_speeds < 2)
            continue;
        double lo = m->speeds[0].speed, hi = m->speeds[m->n_speeds - 1].speed, vc = lo + 0.61 * (hi - lo);
        for (size_t i = 0; i < m->n_speeds; i++) {
            rbs_speed_result *s = &m->speeds[i];
            s->floquet_status = RBS_FLOQ_OK;
            s->floquet_max_abs = exp(0.7385 * (s->speed - vc) / (hi - lo));
            for (int j = 0; j < 12; j++) {
                double a = (j < 2 ? s->floquet_max_abs : 0.3 / (j + 1)), ph = (j % 2 ? -1 : 1) * 2.617;
                s->floquet_mu_re[j] = a * cos(ph);
                s->floquet_mu_im[j] = a * sin(ph);
            }
        }
        m->floquet.computed = 1;
        m->floquet.ev.value = vc;
        m->floquet.type = 1;
        m->floquet.mu_re = cos(2.617);
        m->floquet.mu_im = sin(2.617);
        m->floquet.n_crossings = 1;
        m->floquet.crossings[0] = (rbs_floquet_crossing){vc, 0.004, 1, 1, cos(2.617), sin(2.617), 2.617 / (2 * M_PI)};
    }
}

static void test_figures_stay_inside(void **state)
{
    (void)state;
    rbs_results *r = NULL;
    rbs_error err;
    if (rbs_results_read(&r, FIXTURE, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    synthetic_floquet(r);
    synthetic_fullspec(r);
    rbs_figure figs[128];
    size_t n = 0;
    assert_int_equal(rbs_figures_all(r, figs, 128, &n, &err), RBS_OK);
    assert_true(n > 12);
    int kinds[RBS_NFIGKINDS] = {0};
    for (size_t i = 0; i < n; i++) {
        kinds[figs[i].kind] = 1;
        /* one of each kind at both widths; speed panels only the first few */
        if (figs[i].kind == RBS_FIG_SPEED && figs[i].hist > 1)
            continue;
        check_inside(r, &figs[i], 481.9);
        check_inside(r, &figs[i], 241.0);
    }
    for (int k = 0; k < RBS_NFIGKINDS; k++)
        assert_true(kinds[k]);
    rbs_results_free(r);
}

static void test_expand_names(void **state)
{
    (void)state;
    rbs_results *r = NULL;
    rbs_error err = RBS_ERROR_INIT;
    assert_int_equal(rbs_results_read(&r, FIXTURE, &err), RBS_OK);
    rbs_figure f[64];
    size_t n = 0;
    assert_int_equal(rbs_figures_expand(r, "bifurcation", f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 2);
    assert_string_equal(f[0].id, "bifurcation-vp");
    assert_string_equal(f[1].id, "bifurcation-traditional");
    n = 0;
    assert_int_equal(rbs_figures_expand(r, "cascade-y2", f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 2);
    assert_string_equal(f[0].id, "cascade-y2-vp");
    n = 0;
    assert_int_equal(rbs_figures_expand(r, "cascade-traditional", f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 2);
    assert_string_equal(f[1].id, "cascade-y2-traditional");
    n = 0;
    assert_int_equal(rbs_figures_expand(r, "speed-panels-vp", f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, r->methods[RBS_METHOD_VP].n_hist);
    for (size_t i = 1; i < n; i++)
        assert_true(r->methods[1].hist[f[i].hist].speed > r->methods[1].hist[f[i - 1].hist].speed);
    char id[64];
    snprintf(id, sizeof id, "%s", f[0].id);
    n = 0;
    assert_int_equal(rbs_figures_expand(r, id, f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    /* the same name twice gives one figure */
    assert_int_equal(rbs_figures_expand(r, id, f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    n = 0;
    assert_int_equal(rbs_figures_expand(r, "bifurcashun", f, 64, &n, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "unknown figure \"bifurcashun\"; allowed: bifurcation"));
    assert_false(rbs_figures_known("nope"));
    assert_true(rbs_figures_known("spectrum-map-y1"));
    assert_true(rbs_figures_known("speed-traditional-880"));
    assert_false(rbs_figures_known("speed-"));
    /* the registry's names: single spaces, no leading or trailing one, each known and each a kind's */
    const char *allowed = rbs_figures_allowed();
    assert_true(allowed[0] != ' ' && allowed[strlen(allowed) - 1] != ' ');
    assert_null(strstr(allowed, "  "));
    size_t words = 0;
    for (const char *p = allowed; *p;) {
        char w[64];
        size_t k = strcspn(p, " ");
        assert_true(k > 0 && k < sizeof w);
        memcpy(w, p, k);
        w[k] = '\0';
        assert_true(rbs_figures_known(w));
        words++;
        p += k + (p[k] == ' ');
    }
    assert_int_equal(words, 42); /* + bode, coefficients, whirl, floquet; + 9 full-cascade names, + 3 + 3
                                    operating-orbits and coefficient-table names, + rotor-schematic (issue 23) */
    assert_int_equal(RBS_NFIGKINDS, 16);
    /* operating orbits: the fixture's range (min 471, rated 607, MCS 628, trip 660 rad/s) on its 100 rad/s grid
     * snaps to 490, 590, 590, 690; only the traditional method stores a history there (590): one figure with
     * one column that is both rated and MCS; the VP method none */
    {
        size_t hi[RBS_SWEEP_OP_SPEEDS];
        unsigned ro[RBS_SWEEP_OP_SPEEDS];
        assert_int_equal(rbs_sweep_operating_histories(r, &r->methods[RBS_METHOD_TRAD], hi, ro), 1);
        assert_true(fabs(r->methods[RBS_METHOD_TRAD].hist[hi[0]].speed - 590.0) < 1e-9);
        assert_int_equal(ro[0], (1u << RBS_OPSPEED_RATED) | (1u << RBS_OPSPEED_MCS));
        assert_int_equal(rbs_sweep_operating_histories(r, &r->methods[RBS_METHOD_VP], hi, ro), 0);
        char lab[96];
        rbs_fig_speed_operating_label(ro[0], lab, sizeof lab);
        assert_string_equal(lab, "rated, MCS");
        rbs_fig_speed_operating_label((1u << RBS_OPSPEED_TRIP) | (1u << RBS_OPSPEED_ORBIT), lab, sizeof lab);
        assert_string_equal(lab, "trip, least orbit margin");
        n = 0;
        assert_int_equal(rbs_figures_expand(r, "operating-orbits", f, 64, &n, &err), RBS_OK);
        assert_int_equal(n, 1);
        assert_string_equal(f[0].id, "operating-orbits-traditional");
        /* that history is a report or event speed's too, so the speed panels keep it */
        size_t np = 0;
        rbs_figure g[64];
        assert_int_equal(rbs_figures_expand(r, "speed-panels-traditional", g, 64, &np, &err), RBS_OK);
        assert_int_equal(np, r->methods[RBS_METHOD_TRAD].n_hist);
        /* without an operating range: no operating figure */
        const rbs_operating_range keep = r->operating;
        r->operating.given = 0;
        n = 0;
        assert_int_equal(rbs_figures_expand(r, "operating-orbits", f, 64, &n, &err), RBS_OK);
        assert_int_equal(n, 0);
        r->operating = keep;
    }
    /* the fixture has no full spectra: full-cascade expands to nothing; with them, to the four instances and
     * the subsets */
    n = 0;
    assert_int_equal(rbs_figures_expand(r, "full-cascade", f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 0);
    synthetic_fullspec(r);
    static const struct { const char *name; size_t n; const char *first; } FC[] = {
        {"full-cascade", 4, "full-cascade-disk-vp"}, {"full-cascade-journal", 2, "full-cascade-journal-vp"},
        {"full-cascade-traditional", 2, "full-cascade-disk-traditional"},
        {"full-cascade-journal-traditional", 1, "full-cascade-journal-traditional"}};
    for (size_t q = 0; q < sizeof FC / sizeof FC[0]; q++) {
        n = 0;
        assert_int_equal(rbs_figures_expand(r, FC[q].name, f, 64, &n, &err), RBS_OK);
        assert_int_equal(n, FC[q].n);
        assert_string_equal(f[0].id, FC[q].first);
        assert_int_equal(f[0].kind, RBS_FIG_FULL_CASCADE);
    }
    /* a method that was not run has no figures */
    r->methods[RBS_METHOD_TRAD].present = 0;
    n = 0;
    assert_int_equal(rbs_figures_expand(r, "bifurcation", f, 64, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    char cap[4096];
    rbs_captions_figure(r, &f[0], cap, sizeof cap);
    assert_non_null(strstr(cap, "VP method"));
    /* issue 23: the sweep's settings are the methods section's, not repeated in the caption */
    assert_null(strstr(cap, "tolerance"));
    assert_null(strstr(cap, "discarded as transient"));
    r->methods[RBS_METHOD_TRAD].present = 1;
    rbs_results_free(r);
}

static void test_heatmap_colours(void **state)
{
    (void)state;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 300, 300);
    cairo_t *cr = cairo_create(s);
    rbs_canvas *cv = wrap(cr);
    rbs_axes ax;
    rbs_error err;
    rbs_plot_axes_init(&ax, cv, 0, 0, 300, 300);
    rbs_plot_axes_range(&ax, -0.5, 1.5, -0.5, 1.5);
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    const double z[4] = {0, 1, 2, 3}; /* (i, j): (0,0)=0 (1,0)=1 (0,1)=2 (1,1)=3 */
    assert_int_equal(rbs_plot_heatmap(&ax, z, 2, 2, 0, 1, 0, 1, 0, 3, 0, 0, &err), RBS_OK);
    rbs_rgb top = rbs_plot_viridis(1.0), bot = rbs_plot_viridis(0.0);
    uint32_t v = pixel(s, (int)rbs_plot_px(&ax, 1), (int)rbs_plot_py(&ax, 1));
    assert_true(abs((int)((v >> 16) & 0xff) - (int)lround(top.r * 255)) <= 2);
    assert_true(abs((int)((v >> 8) & 0xff) - (int)lround(top.g * 255)) <= 2);
    v = pixel(s, (int)rbs_plot_px(&ax, 0), (int)rbs_plot_py(&ax, 0));
    assert_true(abs((int)(v & 0xff) - (int)lround(bot.b * 255)) <= 2);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

/* A grid finer than RBS_PLOT_HEATMAP_MAX_CELLS (the spectra of a 99,980-revolution kept window: 3 x 99,980
 * order bins) is drawn, not refused: each image cell takes the largest value it covers, so one narrow line
 * among 300,000 bins still shows at its place with the top colour, and the cells away from it the lowest. */
static void test_heatmap_fine_grid(void **state)
{
    (void)state;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 300, 300);
    cairo_t *cr = cairo_create(s);
    rbs_canvas *cv = wrap(cr);
    rbs_axes ax;
    rbs_error err;
    const size_t nx = 2, ny = 299941; /* 3 x 99,980 + 1 bins */
    rbs_plot_axes_init(&ax, cv, 0, 0, 300, 300);
    rbs_plot_axes_range(&ax, -0.5, 1.5, 0, 3);
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    double *z = malloc(nx * ny * sizeof *z);
    assert_non_null(z);
    for (size_t k = 0; k < nx * ny; k++)
        z[k] = 1e-6;
    const size_t line = (size_t)lround(1.385 / 3.0 * (double)(ny - 1)); /* one bin at order 1.385 */
    z[line * nx + 0] = z[line * nx + 1] = 1.0;
    assert_int_equal(rbs_plot_heatmap(&ax, z, nx, ny, 0, 1, 0, 3, 1e-6, 1.0, 1, 0, &err), RBS_OK);
    rbs_rgb top = rbs_plot_viridis(1.0), bot = rbs_plot_viridis(0.0);
    int found = 0; /* the line's colour within a pixel or two of its place */
    const int py = (int)lround(rbs_plot_py(&ax, 1.385));
    for (int dy = -2; dy <= 2; dy++) {
        const uint32_t p = pixel(s, (int)rbs_plot_px(&ax, 0.5), py + dy);
        found |= abs((int)((p >> 16) & 0xff) - (int)lround(top.r * 255)) <= 2 &&
                 abs((int)((p >> 8) & 0xff) - (int)lround(top.g * 255)) <= 2;
    }
    assert_true(found);
    uint32_t v = pixel(s, (int)rbs_plot_px(&ax, 0.5), (int)lround(rbs_plot_py(&ax, 2.5)));
    assert_true(abs((int)(v & 0xff) - (int)lround(bot.b * 255)) <= 2);
    free(z);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

/* A 400 x 300 white picture of a waterfall of n traces of nb bins each (v), depth offsets depth_dx, depth_dy
 * of the plot per trace, the first n_orders of the order lines {0.5×}. */
static cairo_surface_t *waterfall_draw(size_t n, const double *v, size_t nb, size_t n_orders, double depth_dx,
                                       double depth_dy)
{
    cairo_surface_t *s;
    cairo_t *cr;
    rbs_canvas *cv = white_canvas(400, 300, &s, &cr);
    double d[2] = {0, 1};
    static const double ORD[1] = {0.5};
    static const char *const OL[1] = {"0.5×"};
    rbs_waterfall wf = {.n = n, .nb = nb, .d = d, .v = v, .x0 = 0, .dx = 3.0 / (double)(nb - 1), .xmax = 3,
                        .vmax = 1, .xlabel = "f", .dlabel = "Ω", .vlabel = "a", .color = {0, 0, 0},
                        .order_x = ORD, .order_label = OL, .n_orders = n_orders, .depth_dx = depth_dx,
                        .depth_dy = depth_dy};
    rbs_error err;
    assert_int_equal(rbs_plot_waterfall(cv, 0, 0, 400, 300, &wf, &err), RBS_OK);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    return s;
}

static cairo_surface_t *waterfall(size_t n, const double *v, size_t nb)
{
    return waterfall_draw(n, v, nb, 0, 0.1, 0.15);
}

static void test_waterfall_hidden_lines(void **state)
{
    (void)state;
    enum { NB = 61 };
    double v[2 * NB];
    for (size_t b = 0; b < NB; b++) {
        v[b] = 1.0;                                   /* front trace: a plateau at full height */
        v[NB + b] = 0.5 + 0.5 * sin((double)b * 0.7); /* back trace: wiggles behind it */
    }
    cairo_surface_t *both = waterfall(2, v, NB), *front = waterfall(1, v, NB);
    /* find the plateau line of the front trace: the first row with a long dark run */
    int ytop = -1, xl = 0, xr = 0;
    for (int y = 0; y < 300 && ytop < 0; y++) {
        int run = 0, best = 0, end = 0;
        for (int x = 0; x < 400; x++) {
            uint32_t p = pixel(front, x, y);
            if ((p & 0xff) < 100) {
                run++;
                if (run > best) {
                    best = run;
                    end = x;
                }
            } else
                run = 0;
        }
        if (best > 150) {
            ytop = y;
            xr = end;
            xl = end - best + 1;
        }
    }
    assert_true(ytop > 0);
    /* the front axis below: the lowest row with a long dark run */
    int ybot = -1;
    for (int y = 299; y > ytop && ybot < 0; y--) {
        int run = 0;
        for (int x = xl; x <= xr; x++)
            run += (pixel(front, x, y) & 0xff) < 200;
        if (run > (xr - xl) / 2)
            ybot = y;
    }
    assert_true(ybot > ytop + 20);
    long inside_diff = 0, outside_diff = 0;
    for (int y = 0; y < 300; y++)
        for (int x = 0; x < 400; x++) {
            int differ = pixel(both, x, y) != pixel(front, x, y);
            int in = x > xl + 2 && x < xr - 2 && y > ytop + 2 && y < ybot - 2;
            if (differ && in)
                inside_diff++;
            else if (differ)
                outside_diff++;
        }
    assert_int_equal(inside_diff, 0); /* hidden behind the front trace */
    assert_true(outside_diff > 50);   /* but visible above it */
    cairo_surface_destroy(both);
    cairo_surface_destroy(front);
}

static void test_errors_mapped(void **state)
{
    (void)state;
    rbs_error err;
    cairo_t *bad = cairo_create(NULL);
    rbs_canvas *bcv = wrap(bad);
    rbs_error_clear(&err);
    assert_int_equal(rbs_plot_check(bcv, "probe", &err), RBS_ELIB);
    assert_non_null(strstr(err.msg, "probe: "));
    rbs_canvas_free(bcv);
    cairo_destroy(bad);
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 50, 50);
    cairo_t *cr = cairo_create(s);
    rbs_canvas *cv = wrap(cr);
    rbs_error_clear(&err);
    assert_int_equal(rbs_plot_text(cv, 1, 1, "<b>unclosed", 8, 0, 0, 0, (rbs_rgb){0, 0, 0}, NULL, &err), RBS_ELIB);
    assert_non_null(strstr(err.msg, "invalid markup"));
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, 0, 0, 12, 12);
    rbs_error_clear(&err);
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_EINVAL);
    assert_non_null(strstr(err.msg, "too small"));
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
}

/* The fixture's first amplitude figure exported as an 85 mm PNG at dpi into a new temporary folder: a
 * valid PNG of the width that makes. */
typedef struct export_fx {
    rbs_results *r;       /* the fixture's results (free with rbs_results_free) */
    rbs_figure f[4];      /* its amplitude figures */
    char dir[64];         /* the temporary folder (remove it when done) */
    char path[256];       /* dir/a.png */
} export_fx;

static void export_png(export_fx *x, int dpi)
{
    rbs_error err;
    x->r = NULL;
    assert_int_equal(rbs_results_read(&x->r, FIXTURE, &err), RBS_OK);
    size_t n = 0;
    assert_int_equal(rbs_figures_expand(x->r, "amplitude", x->f, 4, &n, &err), RBS_OK);
    snprintf(x->dir, sizeof x->dir, "/tmp/rbs_test_plot.XXXXXX");
    assert_non_null(mkdtemp(x->dir));
    snprintf(x->path, sizeof x->path, "%s/a.png", x->dir);
    assert_int_equal(rbs_export_figure(x->r, &x->f[0], RBS_EXPORT_PNG, 85, dpi, x->path, &err), RBS_OK);
    cairo_surface_t *s = cairo_image_surface_create_from_png(x->path);
    assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    assert_int_equal(cairo_image_surface_get_width(s), (int)lround(85 / 25.4 * dpi));
    cairo_surface_destroy(s);
}

/* The first len bytes of the file at path (the test fails when it is shorter than min). */
static void read_head(const char *path, unsigned char *buf, size_t len, size_t min)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    assert_true(fread(buf, 1, len, fp) >= min);
    fclose(fp);
}

static void test_export(void **state)
{
    (void)state;
    export_fx x;
    export_png(&x, 200);
    rbs_results *r = x.r;
    rbs_figure *f = x.f;
    char *dir = x.dir, *path = x.path;
    rbs_error err = RBS_ERROR_INIT;
    unlink(path);
    snprintf(path, sizeof x.path, "%s/a.svg", dir);
    assert_int_equal(rbs_export_figure(r, &f[0], RBS_EXPORT_SVG, 170, 0, path, &err), RBS_OK);
    char head[64] = "";
    read_head(path, (unsigned char *)head, 63, 11);
    assert_non_null(strstr(head, "<?xml"));
    unlink(path);
    snprintf(path, sizeof x.path, "%s/no/such/a.pdf", dir);
    assert_int_equal(rbs_export_figure(r, &f[0], RBS_EXPORT_PDF, 170, 0, path, &err), RBS_EWRITE); /* a write failure (exit 1), from the one file helper */
    rbs_error_clear(&err);
    assert_int_equal(rbs_export_figure(r, &f[0], RBS_EXPORT_PNG, 5, 200, path, &err), RBS_EINVAL);
    rmdir(dir);
    assert_int_equal(rbs_export_format_parse("svg"), RBS_EXPORT_SVG);
    assert_int_equal(rbs_export_format_parse("jpg"), -1);
    rbs_results_free(r);
}

/* Order lines of a waterfall are drawn in front of the traces and labelled above the top trace: with a
 * front plateau at full height (which hides everything behind it), the 0.5× order line still changes
 * pixels inside the plateau's area, and its label lies above the plateau (in the top margin). */
static cairo_surface_t *waterfall_orders(const double *v, size_t nb, size_t n_orders)
{
    return waterfall_draw(2, v, nb, n_orders, 0.3, 0.35);
}

static void test_waterfall_orders_in_front(void **state)
{
    (void)state;
    enum { NB = 61 };
    double v[2 * NB];
    for (size_t b = 0; b < 2 * NB; b++)
        v[b] = 1.0; /* both traces: plateaus at full height */
    cairo_surface_t *with = waterfall_orders(v, NB, 1), *without = waterfall_orders(v, NB, 0);
    /* the front plateau's top row: the lowest row of a long dark run in the picture without orders */
    int ytop_front = -1, ytop_back = -1;
    for (int y = 0; y < 300 && ytop_front < 0; y++) {
        int run = 0, best = 0;
        for (int x = 0; x < 400; x++) {
            run = (pixel(without, x, y) & 0xff) < 200 ? run + 1 : 0;
            best = run > best ? run : best;
        }
        if (best > 150) {
            if (ytop_back < 0)
                ytop_back = y;
            else if (y > ytop_back + 5)
                ytop_front = y;
        }
    }
    if (getenv("RBS_TEST_DUMP"))
        cairo_surface_write_to_png(with, getenv("RBS_TEST_DUMP"));
    assert_true(ytop_back > 0 && ytop_front > ytop_back + 20);
    long in_front = 0, above = 0;
    for (int y = 0; y < 300; y++)
        for (int x = 0; x < 400; x++)
            if (pixel(with, x, y) != pixel(without, x, y)) {
                if (y > ytop_front + 3)
                    in_front++; /* inside the front plateau's area: the line is in front */
                if (y < ytop_back - 1)
                    above++; /* the label above the highest trace */
            }
    assert_true(in_front > 20);
    assert_true(above > 5);
    cairo_surface_destroy(with);
    cairo_surface_destroy(without);
}

/* The spectrum map's white curve follows the least-stable mode (smallest log decrement), not the first. */
static void test_least_stable_mode(void **state)
{
    (void)state;
    rbs_modes md;
    memset(&md, 0, sizeof md);
    md.n = 3;
    md.wd[0] = 47.13;   /* an overdamped-looking low pair */
    md.logdec[0] = 3.82;
    md.wd[1] = 412.7;
    md.logdec[1] = -0.137; /* the unstable one */
    md.wd[2] = 1050.2;
    md.logdec[2] = 0.82;
    assert_true(fabs(rbs_fig_spectra_least_stable_wd(&md) - 412.7) < 1e-12);
    md.n = 0;
    assert_true(isnan(rbs_fig_spectra_least_stable_wd(&md)));
    assert_true(isnan(rbs_fig_spectra_least_stable_wd(NULL)));
}

/* PNG exports carry a pHYs chunk right after IHDR: pixels per metre = dpi / 0.0254, unit metre, and a
 * CRC-32 that zlib recomputes; a non-PNG stream is refused. */
static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static void test_png_resolution(void **state)
{
    (void)state;
    export_fx x;
    export_png(&x, 173); /* still a valid PNG with the chunk inserted */
    unsigned char b[64];
    read_head(x.path, b, sizeof b, sizeof b);
    assert_memory_equal(b + 12, "IHDR", 4);
    assert_int_equal(be32(b + 33), 9);
    assert_memory_equal(b + 37, "pHYs", 4);
    uint32_t ppm = (uint32_t)lround(173 / 0.0254); /* 6811 */
    assert_int_equal(be32(b + 41), ppm);
    assert_int_equal(be32(b + 45), ppm);
    assert_int_equal(b[49], 1);
    assert_int_equal(be32(b + 50), (uint32_t)crc32(0L, b + 37, 13));
    unlink(x.path);
    rmdir(x.dir);
    rbs_error err = RBS_ERROR_INIT;
    unsigned char *junk = malloc(40);
    assert_non_null(junk);
    memset(junk, 0x5a, 40);
    size_t jn = 40;
    assert_int_equal(rbs_export_png_set_dpi(&junk, &jn, 150, &err), RBS_EINVAL);
    assert_int_equal(jn, 40);
    free(junk);
    rbs_results_free(x.r);
}

/* δ = 0 crossings: every mode that changes sign between two speeds is found, at the linearly
 * interpolated speed, including a second crossing at a higher speed; two modes that swap places in the
 * stored (frequency) order without changing sign are not taken for a crossing. */
static void test_stability_crossings(void **state)
{
    (void)state;
    enum { NS = 5 };
    rbs_modes md[NS];
    rbs_speed_result sp[NS];
    memset(md, 0, sizeof md);
    memset(sp, 0, sizeof sp);
    /* mode A ~300 rad/s: δ 0.6, 0.2, -0.2, -0.6, -1.0 (crosses at 705.5 between 683 and 728);
     * mode B rises 250 -> 330 rad/s and stays at δ = 2.9 (swaps places with A in frequency order);
     * mode C ~650 rad/s: δ 1.1, 0.7, 0.3, 0.1, -0.3 (crosses at 818 + 45/4 = 829.25). */
    const double S[NS] = {683.0, 728.0, 773.0, 818.0, 863.0};
    const double dA[NS] = {0.6, 0.2, -0.2, -0.6, -1.0}, wA[NS] = {301.3, 302.1, 302.8, 303.4, 304.0};
    const double wB[NS] = {250.0, 280.0, 310.0, 320.0, 330.0};
    const double dC[NS] = {1.1, 0.7, 0.3, 0.1, -0.3}, wC[NS] = {641.7, 645.2, 648.8, 652.3, 655.9};
    for (size_t i = 0; i < NS; i++) {
        md[i].speed = S[i];
        sp[i].speed = S[i];
        md[i].n = 3;
        /* stored in frequency order */
        int a_first = wA[i] < wB[i];
        md[i].wd[a_first ? 0 : 1] = wA[i];
        md[i].logdec[a_first ? 0 : 1] = dA[i];
        md[i].wd[a_first ? 1 : 0] = wB[i];
        md[i].logdec[a_first ? 1 : 0] = 2.9;
        md[i].wd[2] = wC[i];
        md[i].logdec[2] = dC[i];
    }
    rbs_method_result m;
    memset(&m, 0, sizeof m);
    m.present = 1;
    m.n_speeds = NS;
    m.speeds = sp;
    m.modes = md;
    rbs_stability_crossing c[8];
    size_t n = rbs_fig_stability_crossings(&m, c, 8);
    assert_int_equal(n, 2);
    int ia = c[0].speed < c[1].speed ? 0 : 1, ic = 1 - ia;
    /* A: 0.2 at 728, -0.2 at 773 -> 750.5 */
    assert_true(fabs(c[ia].speed - 750.5) < 1e-9);
    assert_true(c[ia].destabilising);
    assert_true(fabs(c[ia].wd - 0.5 * (302.1 + 302.8)) < 1e-9);
    /* C: 0.1 at 818, -0.3 at 863 -> 818 + 45/4 */
    assert_true(fabs(c[ic].speed - (818.0 + 45.0 / 4.0)) < 1e-9);
    assert_int_equal(c[ic].mode, 3);
    assert_int_equal(rbs_fig_stability_crossings(&m, c, 1), 2); /* the count even when cap is smaller */
    assert_int_equal(rbs_fig_stability_crossings(NULL, c, 8), 0);
}

/* The whirl ratio: the largest line strictly between 0.05× and 0.9×, only when significant. */
static void test_whirl_ratio(void **state)
{
    (void)state;
    enum { NB = 301 };
    double y1[NB], y2[NB];
    const double step = 0.01;
    for (size_t b = 0; b < NB; b++) {
        y1[b] = 1e-5;
        y2[b] = 1e-5;
    }
    y1[2] = 0.9;      /* 0.02×: the DC / leakage end, ignored */
    y1[37] = 0.0437;  /* 0.37×: the whirl */
    y1[51] = 0.0211;  /* 0.51×: a smaller line */
    y1[95] = 0.5;     /* 0.95×: not sub-synchronous */
    y1[100] = 0.613;
    y2[41] = 0.0241;  /* 3.9 % of the 1×: not significant */
    y2[100] = 0.618;
    rbs_speed_result s;
    memset(&s, 0, sizeof s);
    s.n_spectrum = NB;
    s.spectrum_y1 = y1;
    s.spectrum_y2 = y2;
    s.comp1x[0] = 0.613;
    s.comp1x[1] = 0.618;
    double a = 0;
    assert_true(fabs(rbs_fig_whirl_ratio(&s, 0, step, &a) - 0.37) < 1e-12);
    assert_true(fabs(a - 0.0437) < 1e-15);
    assert_true(isnan(rbs_fig_whirl_ratio(&s, 1, step, &a)));
    assert_true(isnan(a));
    y2[41] = 0.0312; /* 5.05 % of the 1×: significant */
    assert_true(fabs(rbs_fig_whirl_ratio(&s, 1, step, NULL) - 0.41) < 1e-12);
    s.comp1x[1] = NAN; /* the 1× from the spectrum instead */
    assert_true(fabs(rbs_fig_whirl_ratio(&s, 1, step, NULL) - 0.41) < 1e-12);
    s.comp1x[0] = 1e-4;
    y1[37] = 9e-4; /* below 1e-3 clearance: not significant even with a tiny 1× */
    y1[51] = 8e-4;
    assert_true(isnan(rbs_fig_whirl_ratio(&s, 0, step, NULL)));
    assert_true(isnan(rbs_fig_whirl_ratio(NULL, 0, step, NULL)));
    assert_true(isnan(rbs_fig_whirl_ratio(&s, 0, 0, NULL)));
}

/* ---- layout of labels, legends, titles and column figures ---- */

/* An ARGB image of w × h pixels with a canvas drawing in points at scale px/pt (white when asked). */
typedef struct pad {
    cairo_surface_t *s;
    cairo_t *cr;
    rbs_canvas *cv;
} pad;

static pad pad_new(double w, double h, double scale, int white)
{
    pad p;
    p.s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)ceil(w * scale), (int)ceil(h * scale));
    p.cr = cairo_create(p.s);
    if (white) {
        cairo_set_source_rgb(p.cr, 1, 1, 1);
        cairo_paint(p.cr);
    }
    cairo_scale(p.cr, scale, scale);
    p.cv = wrap(p.cr);
    return p;
}

static void pad_free(pad *p)
{
    rbs_error err;
    if (rbs_canvas_status(p->cv, &err) != RBS_OK) /* nothing drawn went wrong */
        fail_msg("%s", err.msg);
    rbs_canvas_free(p->cv);
    cairo_destroy(p->cr);
    cairo_surface_destroy(p->s);
}

/* The committed fixture, or the test fails. */
static rbs_results *fixture(void)
{
    rbs_results *r = NULL;
    rbs_error err;
    assert_int_equal(rbs_results_read(&r, FIXTURE, &err), RBS_OK);
    return r;
}

/* Pixels of a plain grey (r = g = b within 170..188: the coast-down dots' 0.70 grey) in an ARGB image. */
static long grey_pixels(cairo_surface_t *s)
{
    cairo_surface_flush(s);
    long n = 0;
    for (int y = 0; y < cairo_image_surface_get_height(s); y++)
        for (int x = 0; x < cairo_image_surface_get_width(s); x++) {
            uint32_t v = pixel(s, x, y);
            int R = (v >> 16) & 0xff, G = (v >> 8) & 0xff, B = v & 0xff;
            n += R >= 170 && R <= 188 && abs(R - G) <= 2 && abs(R - B) <= 2;
        }
    return n;
}

/* The bifurcation map drawn at 2 px/pt into a fresh image: grey pixels. */
static long map_grey(const rbs_results *r, const rbs_figure *f, double w)
{
    double h = rbs_figure_height(r, f, w);
    pad p = pad_new(w, h, 2, 0);
    rbs_error err;
    if (rbs_figure_draw(p.cv, 0, 0, w, h, r, f, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    long g = grey_pixels(p.s);
    pad_free(&p);
    return g;
}

/* Both methods' maps share axes that include the coast-down branch: its points beyond every run-up point
 * are inside the range (rbs_figkit_poincare_range), gathered coast-down first, and drawn (grey dots on the
 * rendered map; clipped away they would leave only the legend's sample). */
static void test_coast_in_common_axes(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    rbs_error err;
    rbs_figure figs[8];
    size_t nf = 0;
    assert_int_equal(rbs_figures_expand(r, "bifurcation-vp", figs, 8, &nf, &err), RBS_OK);
    assert_int_equal(nf, 1);
    long grey_none = map_grey(r, &figs[0], 241.0);
    /* the run-up's extremes per coordinate, over both methods, computed here */
    double hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY}, lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    size_t n_up = 0;
    for (int mk = 0; mk < 2; mk++)
        for (size_t i = 0; i < r->methods[mk].n_speeds; i++) {
            const rbs_speed_result *s = &r->methods[mk].speeds[i];
            if (mk == RBS_METHOD_VP)
                n_up += s->n_poincare;
            for (size_t p = 0; p < s->n_poincare; p++)
                for (int k = 0; k < 4; k++) {
                    hi[k] = fmax(hi[k], s->poincare[p * RBS_NPC + (size_t)k]);
                    lo[k] = fmin(lo[k], s->poincare[p * RBS_NPC + (size_t)k]);
                }
        }
    rbs_method_result *m = &r->methods[RBS_METHOD_VP];
    assert_int_equal(rbs_results_alloc_coast(r, RBS_METHOD_VP, 3, &err), RBS_OK);
    for (size_t i = 0; i < 3; i++) { /* descending from the top speed, 4 points each above every run-up point */
        rbs_speed_result *s = &m->coast[i];
        s->speed = m->speeds[m->n_speeds - 1 - 2 * i].speed;
        s->n_poincare = 4;
        s->poincare = calloc(4 * RBS_NPC, sizeof *s->poincare);
        assert_non_null(s->poincare);
        for (size_t p = 0; p < 4; p++)
            for (int k = 0; k < 4; k++)
                s->poincare[p * RBS_NPC + (size_t)k] = hi[k] + 0.2385 * (double)(p + 1) * (1 + 0.1 * (double)i);
    }
    m->n_coast = 3;
    for (int k = 0; k < 4; k++) {
        double a, b;
        rbs_figkit_poincare_range(r, k, &a, &b);
        assert_true(fabs(a - lo[k]) < 1e-12);
        assert_true(fabs(b - (hi[k] + 0.2385 * 4 * 1.2)) < 1e-12);
    }
    double *xy = NULL;
    size_t nc = 0, nu = 0;
    assert_int_equal(rbs_figkit_poincare_points(m, 1, &xy, &nc, &nu, &err), RBS_OK);
    assert_int_equal(nc, 12);
    assert_int_equal(nu, n_up);
    assert_true(xy[0] == m->coast[0].speed && xy[nc + nu] == m->coast[0].poincare[1]);
    assert_true(xy[nc] == m->speeds[0].speed);
    free(xy);
    /* 12 dots of 3.4 pt in each of the 4 panels at 2 px/pt: about 1700 grey pixels more than without */
    long grey_coast = map_grey(r, &figs[0], 241.0);
    if (!(grey_coast - grey_none > 600))
        fail_msg("coast-down dots not drawn: %ld grey pixels with, %ld without", grey_coast, grey_none);
    rbs_results_free(r);
}

/* 1 when every pair of the first n boxes is disjoint. */
static int all_disjoint(const rbs_box *b, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (rbs_plot_box_overlap(b[i], b[j]))
                return 0;
    return 1;
}

/* Event labels and legends never overlap each other (the legend placed after the labels takes a free
 * corner), stay inside the plot, and avoid the data where there is room: a dense cloud fills the lower
 * half, so every label and the legend go into the empty upper half. Crowded lines in a small panel get
 * short labels or none, never overlapping ones. */
static void test_labels_avoid_each_other_and_data(void **state)
{
    (void)state;
    pad pd = pad_new(300, 240, 1, 0);
    rbs_canvas *cv = pd.cv;
    rbs_error err;
    enum { NP = 2400 };
    static double px[NP], py[NP];
    for (size_t i = 0; i < NP; i++) { /* the lower half, every x */
        px[i] = 100.0 * (double)(i % 600) / 599.0;
        py[i] = -0.97 + 0.94 * (double)(i / 600) / 3.0 + 0.013 * (double)(i % 7u);
    }
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, 5, 5, 290, 230);
    rbs_plot_axes_range(&ax, 0, 100, -1, 1);
    rbs_plot_axes_labels(&ax, "Ω [rad/s]", "x<sub>1</sub>", "(a) disk, horizontal");
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    rbs_plot_axes_avoid(&ax, px, py, NP, 1);
    static const double X[5] = {4.5, 14.2, 41.3, 51.85, 63.1};
    static const char *const L[5] = {"critical 332.6", "critical 335.7", "trip 6300 rpm", "bifurcation 750",
                                     "oil whirl 1490"};
    for (int k = 0; k < 5; k++)
        assert_int_equal(rbs_plot_vline(&ax, X[k], L[k], (rbs_rgb){0.12, 0.31, 0.61}, k == 2, 0.0, &err), RBS_OK);
    assert_int_equal(ax.nplaced, 5);
    const char *labels[2] = {"run-up", "coast-down"};
    rbs_series_style ls[2] = {{{0.12, 0.31, 0.61}, 0, 0, RBS_MARK_CIRCLE, 1, 2.6, 1}, {{0.7, 0.7, 0.7}, 0, 0, RBS_MARK_DOT, 1, 3.4, 1}};
    rbs_box lb;
    assert_int_equal(rbs_plot_legend_box(&ax, labels, ls, 2, 1, &lb, &err), RBS_OK); /* top left preferred */
    assert_int_equal(ax.nplaced, 6);
    assert_true(all_disjoint(ax.placed, ax.nplaced));
    for (size_t i = 0; i < ax.nplaced; i++) {
        const rbs_box *b = &ax.placed[i];
        assert_true(b->x >= ax.plot.x && b->x + b->w <= ax.plot.x + ax.plot.w && b->y >= ax.plot.y &&
                    b->y + b->h <= ax.plot.y + ax.plot.h);
        if (rbs_plot_avoid_count(&ax, *b) != 0)
            fail_msg("placed box %zu (%.1f %.1f %.1f %.1f) covers %zu data points", i, b->x, b->y, b->w, b->h,
                     rbs_plot_avoid_count(&ax, *b));
    }
    /* free labels: rbs_plot_label moves a label off one placed before */
    rbs_box a1, a2;
    assert_int_equal(rbs_plot_label(&ax, ax.plot.x + 150, ax.plot.y + 30, "mode 1", 7, 0, 0, (rbs_rgb){0, 0, 0}, &a1, &err), RBS_OK);
    assert_int_equal(rbs_plot_label(&ax, ax.plot.x + 150, ax.plot.y + 30, "mode 2", 7, 0, 0, (rbs_rgb){0, 0, 0}, &a2, &err), RBS_OK);
    assert_true(a1.w > 0 && a2.w > 0 && !rbs_plot_box_overlap(a1, a2));
    assert_true(all_disjoint(ax.placed, ax.nplaced));
    /* a crowded small panel: 9 labelled lines within a few points */
    rbs_axes sm;
    rbs_plot_axes_init(&sm, cv, 0, 0, 120, 90);
    rbs_plot_axes_range(&sm, 0, 100, -1, 1);
    assert_int_equal(rbs_plot_axes_layout(&sm, &err), RBS_OK);
    for (int k = 0; k < 9; k++)
        assert_int_equal(rbs_plot_vline(&sm, 40.0 + 1.7 * k, L[k % 5], (rbs_rgb){0, 0, 0}, 0, 0.45, &err), RBS_OK);
    assert_true(sm.nplaced <= 9);
    assert_true(all_disjoint(sm.placed, sm.nplaced));
    pad_free(&pd);
}

/* A title wider than its panel wraps onto more lines inside the region, above the plot and clear of the
 * secondary axis (never shortened with an ellipsis); a short one stays on one line. */
static void test_titles_wrap_not_cut(void **state)
{
    (void)state;
    pad pd = pad_new(10, 10, 1, 0);
    rbs_canvas *cv = pd.cv;
    rbs_error err;
    static const double W[3] = {118.5, 160.3, 241.0};
    for (int i = 0; i < 3; i++) {
        rbs_axes ax;
        rbs_plot_axes_init(&ax, cv, 3, 7, W[i], 170);
        rbs_plot_axes_range(&ax, 90, 1510, -1, 1);
        const char *title = "(i) journal Poincaré y<sub>2</sub>–ẏ<sub>2</sub>: quasi-periodic at Ω = 1350 rad/s";
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", "ẏ<sub>2</sub>", title);
        assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
        double tw, th;
        assert_int_equal(rbs_plot_text_size(cv, title, RBS_PLOT_TITLE_PT, &tw, &th, &err), RBS_OK);
        const rbs_box *t = &ax.title_box;
        assert_true(tw > ax.outer.x + ax.outer.w - ax.plot.x); /* it does not fit on one line */
        assert_true(ax.title_lines >= 2);
        assert_true(t->h >= 1.9 * th);
        assert_true(t->x >= ax.outer.x && t->x + t->w <= ax.outer.x + ax.outer.w + 0.01 && t->y >= ax.outer.y);
        assert_true(t->y + t->h <= ax.plot.y);
        for (size_t k = 0; k < ax.x2.nticks; k++) /* the rpm labels below the title */
            assert_false(rbs_plot_box_overlap(*t, ax.x2.tick_box[k]));
    }
    rbs_axes ax;
    rbs_plot_axes_init(&ax, cv, 0, 0, 481.9, 200);
    rbs_plot_axes_labels(&ax, "x", "y", "(a) disk");
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    assert_int_equal(ax.title_lines, 1);
    pad_free(&pd);
}

/* Pixels within 40 (sum of channel differences) of colour c in a white-backed ARGB image of w x h. */
static long colour_pixels(cairo_surface_t *s, int w, int h, rbs_rgb c)
{
    long n = 0;
    const int cr = (int)lround(c.r * 255), cg = (int)lround(c.g * 255), cb = (int)lround(c.b * 255);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const uint32_t v = pixel(s, x, y);
            const int R = (int)((v >> 16) & 0xff), G = (int)((v >> 8) & 0xff), B = (int)(v & 0xff);
            if (abs(R - cr) + abs(G - cg) + abs(B - cb) < 40)
                n++;
        }
    return n;
}

/* The one figure of registry name `name` drawn at 3x into a fresh image (caller frees the surface); *hp its
 * height [pt]. */
static cairo_surface_t *figure_image(const rbs_results *r, const char *name, int *W, int *H, double *hp)
{
    rbs_figure f[4];
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, name, f, 4, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    const double w = 481.9, h = rbs_figure_height(r, &f[0], w);
    *W = 3 * (int)ceil(w);
    *H = 3 * (int)ceil(h);
    *hp = h;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, *W, *H);
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, 3, 3);
    rbs_canvas *cv = wrap(cr);
    assert_int_equal(rbs_figure_draw(cv, 0, 0, w, h, r, &f[0], &err), RBS_OK);
    cairo_surface_flush(s);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    return s;
}

/* Count the VP-coloured pixels of the Bode drawn with the fixture's modes all stable, or unstable (max Re > 0)
 * above speed `above`; the grey band's pixels (r = g = b, darker than the grid) in *grey. */
static long bode_vp_pixels(rbs_results *r, double above, long *grey)
{
    rbs_method_result *m = &r->methods[RBS_METHOD_VP];
    rbs_method_result *t = &r->methods[RBS_METHOD_TRAD];
    for (size_t i = 0; i < m->n_speeds; i++)
        m->modes[i].max_re = m->speeds[i].speed > above ? 2.385 : -1.173;
    for (size_t i = 0; i < t->n_speeds; i++)
        t->modes[i].max_re = -1.173;
    int W, H;
    double h;
    cairo_surface_t *s = figure_image(r, "bode", &W, &H, &h);
    const long blue = colour_pixels(s, W, H, rbs_figkit_method_color(RBS_METHOD_VP));
    *grey = colour_pixels(s, W, H, (rbs_rgb){0.35 * 0.16 + 0.84, 0.35 * 0.16 + 0.84, 0.35 * 0.16 + 0.84});
    cairo_surface_destroy(s);
    return blue;
}

/* Issue 23: the Bode's linearised lines are not drawn through the speeds where the linearised rotor is
 * unstable: with the VP method unstable over the upper half of the sweep, fewer VP-coloured pixels (its three
 * lines broken there; only its label "unstable (VP)" is added) and a grey band; the caption names the range. */
static void test_bode_unstable_gap(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    assert_non_null(r->methods[RBS_METHOD_VP].modes);
    long g0, g1;
    const long stable = bode_vp_pixels(r, 1e9, &g0);
    const long unstable = bode_vp_pixels(r, 790.0, &g1);
    if (!((double)unstable < 0.75 * (double)stable))
        fail_msg("VP pixels: %ld all stable, %ld unstable above 790 rad/s (the lines should break there)", stable,
                 unstable);
    if (!(g1 > g0 + 20000)) /* the band */
        fail_msg("band pixels %ld stable, %ld unstable", g0, g1);
    rbs_figure f[4];
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, "bode", f, 4, &n, &err), RBS_OK);
    char cap[4096];
    rbs_captions_figure(r, &f[0], cap, sizeof cap);
    if (!strstr(cap, "VP 823–1490 rad/s; traditional stable over the whole sweep") || !strstr(cap, "broken"))
        fail_msg("caption: %s", cap);
    rbs_results_free(r);
}

/* Issue 23: the journal panel (b) of the Bode marks the nonlinear sweep's 1× of journal 2 (component_1x.y2),
 * not the disk's: with the disk's 1× components removed (component_1x.y1 NAN at every speed) panel (a) loses
 * its markers and panel (b) — every row from the lower edge of panel (a) down — stays the same pixel for pixel.
 * (Before the fix panel (b) drew the disk's |Y1|/C there, above its own |Y2|/c curve.) */
static void test_bode_journal_markers(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    int W, H, W2, H2;
    double h, h2;
    cairo_surface_t *a = figure_image(r, "bode", &W, &H, &h);
    for (int k = 0; k < 2; k++)
        for (size_t i = 0; i < r->methods[k].n_speeds; i++)
            r->methods[k].speeds[i].comp1x[0] = NAN;
    cairo_surface_t *b = figure_image(r, "bode", &W2, &H2, &h2);
    assert_int_equal(W, W2);
    assert_int_equal(H, H2);
    const unsigned char *pa = cairo_image_surface_get_data(a), *pb = cairo_image_surface_get_data(b);
    const int sa = cairo_image_surface_get_stride(a);
    int first = -1, last = -1;
    long below = 0;
    /* panel (a) takes 40 % of the height under the legend: it ends above 0.40 h + 0.6 × the legend (< 0.1 h) */
    const int lim = (int)(3 * 0.46 * h);
    for (int y = 0; y < H; y++)
        if (memcmp(pa + (size_t)y * (size_t)sa, pb + (size_t)y * (size_t)sa, (size_t)W * 4) != 0) {
            if (first < 0)
                first = y;
            last = y;
            below += y > lim;
        }
    print_message("rows that differ: %d .. %d of %d (panel (a) ends above row %d); %ld rows below it\n", first, last,
                  H, lim, below);
    assert_true(first >= 0); /* panel (a) lost its markers */
    if (below)
        fail_msg("%ld rows below panel (a) changed with the disk's 1× (rows %d .. %d): panel (b) draws the disk's",
                 below, first, last);
    cairo_surface_destroy(a);
    cairo_surface_destroy(b);
    rbs_results_free(r);
}

/* VP-coloured pixels of the coefficients figure with bearing 2's cross-coupled terms (kxy, kyx, cxy, cyx) of
 * every speed set to the given scale of a smooth curve (NAN: absent). */
static long coeff_vp_pixels(rbs_results *r, double scale)
{
    for (int k = 0; k < 2; k++) {
        rbs_method_result *m = &r->methods[k];
        for (size_t i = 0; i < m->n_speeds; i++) {
            const double s = m->speeds[i].speed;
            m->speeds[i].lin_brg2_k[1] = scale * (2.385e6 + 3.1e3 * s);
            m->speeds[i].lin_brg2_k[2] = -scale * (1.917e6 + 2.3e3 * s);
            m->speeds[i].lin_brg2_c[1] = scale * (4.27e3 - 1.3 * s);
            m->speeds[i].lin_brg2_c[2] = scale * (3.61e3 - 0.9 * s);
        }
    }
    rbs_figure f[4];
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, "coefficients", f, 4, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    const double w = 481.9, h = rbs_figure_height(r, &f[0], w);
    const int W = 3 * (int)ceil(w), H = 3 * (int)ceil(h);
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, 3, 3);
    rbs_canvas *cv = wrap(cr);
    assert_int_equal(rbs_figure_draw(cv, 0, 0, w, h, r, &f[0], &err), RBS_OK);
    cairo_surface_flush(s);
    const long blue = colour_pixels(s, W, H, rbs_figkit_method_color(RBS_METHOD_VP));
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return blue;
}

/* Issue 23: the coefficients figure draws the bearing's cross-coupled terms too (not only kxx, kyy, cxx, cyy):
 * with them present there are more VP-coloured pixels than with them absent (four more lines), and the
 * caption names them. */
static void test_coefficients_cross_coupled(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    const long absent = coeff_vp_pixels(r, NAN), present = coeff_vp_pixels(r, 1.0);
    if (!(present > absent + 3000))
        fail_msg("VP pixels: %ld with the cross-coupled terms, %ld without", present, absent);
    rbs_figure f[4];
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, "coefficients", f, 4, &n, &err), RBS_OK);
    char cap[4096];
    rbs_captions_figure(r, &f[0], cap, sizeof cap);
    if (!strstr(cap, "cross-coupled stiffnesses kxy, kyx") || !strstr(cap, "cross-coupled dampings cxy, cyx"))
        fail_msg("caption: %s", cap);
    rbs_results_free(r);
}

/* Issue 23: the clearance inset of a zoomed operating orbit goes into a free right-hand corner. A circular orbit
 * in a window 1.6 times its diameter (the operating orbits' zoom) leaves the top-right corner free for a square
 * of about a quarter of the plot; an orbit through that corner sends it to the bottom right; points in both
 * right-hand corners leave no place; a plot too small for a 14 pt inset has none. */
static void test_orbit_inset_place(void **state)
{
    (void)state;
    enum { N = 720 };
    double px[N + 1], py[N + 1], x0, y0, s;
    const double X0 = 61.3, Y0 = 37.9, W = 97.4, cx = X0 + W / 2, cy = Y0 + W / 2, rad = W / 1.6 / 2;
    for (int i = 0; i < N; i++) {
        px[i] = cx + rad * cos(2 * M_PI * i / N);
        py[i] = cy + 0.93 * rad * sin(2 * M_PI * i / N);
    }
    px[N] = cx + 2.385; /* the equilibrium */
    py[N] = cy - 1.17;
    assert_int_equal(rbs_fig_speed_inset_place(X0, Y0, W, W, px, py, N + 1, &x0, &y0, &s), 1);
    assert_true(s >= 0.2 * W && s <= 0.36 * W + 1e-9);
    assert_true(fabs(x0 + s - (X0 + W - 1.5)) < 1e-9 && fabs(y0 - (Y0 + 1.5)) < 1e-9);
    for (int i = 0; i <= N; i++) /* every inset point clear of the orbit by the margin */
        assert_false(px[i] >= x0 - 2 && px[i] <= x0 + s + 2 && py[i] >= y0 - 2 && py[i] <= y0 + s + 2);
    /* a point in the top-right corner: the bottom right */
    px[N] = X0 + W - 4.1;
    py[N] = Y0 + 5.3;
    assert_int_equal(rbs_fig_speed_inset_place(X0, Y0, W, W, px, py, N + 1, &x0, &y0, &s), 2);
    assert_true(fabs(y0 + s - (Y0 + W - 1.5)) < 1e-9);
    /* and one in the bottom-right corner too: none */
    double qx[3] = {px[N], X0 + W - 4.1, NAN}, qy[3] = {py[N], Y0 + W - 5.3, 2.0};
    assert_int_equal(rbs_fig_speed_inset_place(X0, Y0, W, W, qx, qy, 3, &x0, &y0, &s), 0);
    /* issue 23: both right-hand corners taken: rbs_fig_speed_inset_place_any puts it in a left-hand corner, below
     * the top-left note (7.3 pt) or above the bottom-left one, clear of every point */
    {
        const double tn = 7.3, bn = 6.9;
        assert_int_equal(rbs_fig_speed_inset_place_any(X0, Y0, W, W, qx, qy, 3, tn, bn, &x0, &y0, &s), 3);
        assert_true(fabs(x0 - (X0 + 1.5)) < 1e-9 && fabs(y0 - (Y0 + 1.5 + tn)) < 1e-9 && s > 0.3 * W);
        double rx[4] = {qx[0], qx[1], X0 + 3.2, NAN}, ry[4] = {qy[0], qy[1], Y0 + 12.4, 0};
        assert_int_equal(rbs_fig_speed_inset_place_any(X0, Y0, W, W, rx, ry, 3, tn, bn, &x0, &y0, &s), 4);
        assert_true(fabs(y0 + s - (Y0 + W - 1.5 - bn)) < 1e-9);
        for (int i = 0; i < 3; i++)
            assert_false(rx[i] >= x0 - 2 && rx[i] <= x0 + s + 2 && ry[i] >= y0 - 2 && ry[i] <= y0 + s + 2);
        /* every corner taken at the five sizes (points 0.22 W in from each corner), free at a smaller one */
        const double d = 0.2 * W;
        double cx4[4] = {X0 + W - d, X0 + W - d, X0 + d, X0 + d}, cy4[4] = {Y0 + d, Y0 + W - d, Y0 + tn + d, Y0 + W - bn - d};
        assert_int_equal(rbs_fig_speed_inset_place(X0, Y0, W, W, cx4, cy4, 4, &x0, &y0, &s), 0);
        const int c = rbs_fig_speed_inset_place_any(X0, Y0, W, W, cx4, cy4, 4, tn, bn, &x0, &y0, &s);
        assert_true(c >= 1 && c <= 4 && s < 0.36 * pow(0.88, 4) * W && s >= 14);
        for (int i = 0; i < 4; i++)
            assert_false(cx4[i] >= x0 - 2 && cx4[i] <= x0 + s + 2 && cy4[i] >= y0 - 2 && cy4[i] <= y0 + s + 2);
        /* the one old placement unchanged where a right-hand corner is free */
        assert_int_equal(rbs_fig_speed_inset_place_any(X0, Y0, W, W, px, py, N + 1, tn, bn, &x0, &y0, &s), 2);
    }
    /* nothing to avoid, but a plot of 30 pt: a 10.8 pt square is below 14 pt */
    assert_int_equal(rbs_fig_speed_inset_place(X0, Y0, 30, 30, qx + 2, qy + 2, 1, &x0, &y0, &s), 0);
    assert_int_equal(rbs_fig_speed_inset_place(X0, Y0, 50, 50, qx + 2, qy + 2, 1, &x0, &y0, &s), 1);
    assert_true(fabs(s - 18.0) < 1e-9);
    /* the fixture's operating orbits draw (with their insets) */
    rbs_results *r = fixture();
    rbs_figure f[4];
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, "operating-orbits", f, 4, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 482, 300);
    cairo_t *cr = cairo_create(sf);
    rbs_canvas *cv = wrap(cr);
    assert_int_equal(rbs_figure_draw(cv, 0, 0, 481.9, rbs_figure_height(r, &f[0], 481.9), r, &f[0], &err), RBS_OK);
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    rbs_results_free(r);
}

/* The fixture's operating orbits drawn at 3x (the figure paints its own white); its INK-coloured pixels (axes
 * text, ticks and the once-per-revolution keyphasor dots). */
static long operating_ink_pixels(const rbs_results *r)
{
    int W, H;
    double h;
    cairo_surface_t *s = figure_image(r, "operating-orbits", &W, &H, &h);
    const long k = colour_pixels(s, W, H, RBS_FIGKIT_INK);
    cairo_surface_destroy(s);
    return k;
}

/* Issue 23: the orbits where the pump runs carry the keyphasor mark: with the histories' samples per revolution
 * set to 0 (no once-per-revolution instants) the figure loses the dots' ink pixels and nothing else changes
 * that colour (the two panels' dots, about 2 pt across each at 3x). */
static void test_orbit_keyphasor_marks(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    const long with = operating_ink_pixels(r);
    for (size_t k = 0; k < r->n_methods; k++)
        for (size_t i = 0; i < r->methods[k].n_hist; i++)
            r->methods[k].hist[i].spr = 0;
    const long without = operating_ink_pixels(r);
    if (!(with - without >= 40))
        fail_msg("ink pixels %ld with the keyphasor dots, %ld without", with, without);
    rbs_results_free(r);
}

/* Issue 23: the orbits where the pump runs draw the clearance circle (r = 1, radius C of the disk, c of the
 * journal). Every history's disk and journal orbit made a circle of radius 0.5 about the bearing centre (span
 * 1 > 0.5: the whole clearance circle in view); the traditional figure's disk panel (left half) is found by its
 * orbit's pixels (the method colour: mean = the centre, median distance = 0.5 in pixels), and the circle of twice
 * that radius must be dark grey ink (the circle's 0.3 grey, r = g = b) at 70 % of 144 angles at least (the
 * notes' white boxes cover a little of it). Removing the circle's arc leaves none of them inked. */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void test_orbit_clearance_circle(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    for (size_t k = 0; k < r->n_methods; k++)
        for (size_t i = 0; i < r->methods[k].n_hist; i++) {
            rbs_history *H = &r->methods[k].hist[i];
            for (size_t j = 0; j < H->n; j++) {
                const double a = 2 * M_PI * (double)j / 97.3;
                H->data[j * RBS_NPC + 0] = H->data[j * RBS_NPC + 2] = 0.5 * cos(a);
                H->data[j * RBS_NPC + 1] = H->data[j * RBS_NPC + 3] = 0.5 * sin(a);
            }
        }
    int W, H;
    double h;
    cairo_surface_t *s = figure_image(r, "operating-orbits", &W, &H, &h);
    const rbs_rgb c = rbs_figkit_method_color(RBS_METHOD_TRAD);
    const int cr = (int)lround(c.r * 255), cg = (int)lround(c.g * 255), cb = (int)lround(c.b * 255);
    /* the orbit's pixels in the disk panel (left half) */
    const size_t cap = (size_t)W * (size_t)H / 2;
    double *px = malloc(cap * sizeof *px), *py = malloc(cap * sizeof *py), *dist = malloc(cap * sizeof *dist);
    assert_true(px && py && dist);
    size_t n = 0;
    double mx = 0, my = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W / 2; x++) {
            const uint32_t v = pixel(s, x, y);
            const int R = (int)((v >> 16) & 0xff), G = (int)((v >> 8) & 0xff), B = (int)(v & 0xff);
            if (abs(R - cr) + abs(G - cg) + abs(B - cb) < 40 && n < cap) {
                px[n] = x;
                py[n] = y;
                mx += x;
                my += y;
                n++;
            }
        }
    assert_true(n > 100);
    mx /= (double)n;
    my /= (double)n;
    /* the centre: the point near the mean (the arrow head pulls the mean off) about which most orbit pixels lie
     * within 1.5 px of their median distance */
    double cx = mx, cy = my, R0 = 0;
    size_t best = 0;
    for (int i = -30; i <= 30; i++)
        for (int j = -30; j <= 30; j++) {
            const double x0 = mx + i, y0 = my + j;
            for (size_t k = 0; k < n; k++)
                dist[k] = hypot(px[k] - x0, py[k] - y0);
            qsort(dist, n, sizeof dist[0], cmp_double);
            const double med = dist[n / 2];
            size_t near = 0;
            for (size_t k = 0; k < n; k++)
                near += fabs(dist[k] - med) < 1.5;
            if (near > best) {
                best = near;
                cx = x0;
                cy = y0;
                R0 = 2 * med;
            }
        }
    int inked = 0;
    for (int k = 0; k < 144; k++) {
        const double a = 2 * M_PI * k / 144;
        int hit = 0;
        for (int d = -2; d <= 2 && !hit; d++) {
            const int x = (int)lround(cx + (R0 + d) * cos(a)), y = (int)lround(cy - (R0 + d) * sin(a));
            if (x < 0 || y < 0 || x >= W || y >= H)
                continue;
            const uint32_t v = pixel(s, x, y);
            const int R = (int)((v >> 16) & 0xff), G = (int)((v >> 8) & 0xff), B = (int)(v & 0xff);
            hit = R < 150 && abs(R - G) < 8 && abs(G - B) < 8;
        }
        inked += hit;
    }
    print_message("# clearance circle: inked at %d of 144 angles\n", inked);
    if (inked < 101)
        fail_msg("clearance circle (radius %.1f px about %.1f, %.1f): inked at %d of 144 angles", R0, cx, cy, inked);
    free(px);
    free(py);
    free(dist);
    cairo_surface_destroy(s);
    rbs_results_free(r);
}

/* Issue 23: the rotor schematic draws from the fixture's parameters, and without any recorded (its note then
 * says it is not to scale) — in both cases without a text outside its box (rbs_plot_check). */
static void test_model_schematic(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    rbs_error err;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1)
            r->n_params = 0;
        const double w = 481.9, h = rbs_fig_model_height(w);
        assert_true(h > 100 && h < 0.5 * w);
        cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 2 * 482, 2 * (int)ceil(h));
        cairo_t *cr = cairo_create(sf);
        cairo_scale(cr, 2, 2);
        rbs_canvas *cv = wrap(cr);
        if (rbs_fig_model_schematic(cv, 0, 0, w, h, r, &err) != RBS_OK)
            fail_msg("pass %d: %s", pass, err.msg);
        cairo_surface_flush(sf);
        /* the disk (0.30 grey, filled) is drawn in both cases */
        if (colour_pixels(sf, 2 * 482, 2 * (int)ceil(h), (rbs_rgb){0.30, 0.30, 0.30}) < 500)
            fail_msg("pass %d: no disk drawn", pass);
        rbs_canvas_free(cv);
        cairo_destroy(cr);
        cairo_surface_destroy(sf);
    }
    rbs_results_free(r);
}

/* Issue 23: the operating range is visible on the dark spectrum maps: light lines at its edges (and the word
 * operating), pixels of their colour that the heat map's own colours do not have; none without a range. */
static long map_edge_pixels(rbs_results *r)
{
    rbs_figure f[4];
    size_t n = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, "spectrum-map-y1", f, 4, &n, &err), RBS_OK);
    assert_int_equal(n, 1);
    const double w = 481.9, h = rbs_figure_height(r, &f[0], w);
    const int W = 3 * (int)ceil(w), H = 3 * (int)ceil(h);
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_scale(cr, 3, 3);
    rbs_canvas *cv = wrap(cr);
    assert_int_equal(rbs_figure_draw(cv, 0, 0, w, h, r, &f[0], &err), RBS_OK);
    cairo_surface_flush(sf);
    const long k = colour_pixels(sf, W, H, (rbs_rgb){0.80, 1.00, 0.80});
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    return k;
}

static void test_map_operating_visible(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    assert_true(r->operating.given);
    const long with = map_edge_pixels(r);
    r->operating.given = 0;
    const long without = map_edge_pixels(r);
    if (!(with > without + 400))
        fail_msg("light edge pixels: %ld with the operating range, %ld without", with, without);
    rbs_results_free(r);
}

/* Issue 23: with labels_off_data a vertical line's label never sits on the avoided data: over a cloud that fills
 * the plot it is left out (without the flag it is drawn over the cloud), and over a cloud that leaves the top
 * free it goes there, every point of the cloud clear of its box by more than a marker's radius. */
static void test_vline_label_off_cloud(void **state)
{
    (void)state;
    enum { NX = 90, NY = 120 };
    static double cx[NX * NY], cy[NX * NY];
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 400, 300);
    cairo_t *cr = cairo_create(sf);
    rbs_canvas *cv = wrap(cr);
    rbs_error err;
    for (int pass = 0; pass < 3; pass++) {
        const double top = pass == 2 ? 0.45 : 1.02; /* the cloud's upper edge (data units; the axis ends at 1) */
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < NY; j++) {
                cx[i * NY + j] = 100.0 + 1400.0 * i / (NX - 1);
                cy[i * NY + j] = -1.02 + (top + 1.02) * j / (NY - 1);
            }
        rbs_axes ax;
        rbs_plot_axes_init(&ax, cv, 10, 10, 380, 280);
        rbs_plot_axes_range(&ax, 100, 1500, -1, 1);
        rbs_plot_axes_labels(&ax, "x", "y", NULL);
        assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
        rbs_plot_axes_avoid(&ax, cx, cy, NX * NY, 1);
        ax.labels_off_data = pass != 1;
        assert_int_equal(rbs_plot_vline(&ax, 1350.0, "oil whirl 1350", (rbs_rgb){0.8, 0.4, 0.1}, 0, 0.0, &err), RBS_OK);
        if (pass == 0)
            assert_int_equal(ax.nplaced, 0);
        if (pass == 1)
            assert_int_equal(ax.nplaced, 1);
        if (pass == 2) {
            assert_int_equal(ax.nplaced, 1);
            const rbs_box b = ax.placed[0];
            for (size_t k = 0; k < NX * NY; k++) {
                const double px = rbs_plot_px(&ax, cx[k]), py = rbs_plot_py(&ax, cy[k]);
                if (px >= b.x - 2.5 && px <= b.x + b.w + 2.5 && py >= b.y - 2.5 && py <= b.y + b.h + 2.5)
                    fail_msg("cloud point (%.1f, %.1f) under the label box (%.1f, %.1f, %.1f, %.1f)", px, py, b.x, b.y,
                             b.w, b.h);
            }
        }
    }
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
}

/* issue 23: a vertical line's label clear of a curve's segments, not only of its vertices. A limit line across
 * the plot (two vertices, far from the label) and a sparse rising curve (five vertices): avoiding their
 * vertices (the old way) the label "critical 335.7 rad/s" sits on them (the control: curve pixels under its
 * box); avoiding their traces (rbs_plot_trace_add) none of the curves' pixels lies under the box. And
 * labels_off_curves: a label whose every full-length place covers a curve is shortened to its number. */
static int curve_pixels_under(const rbs_axes *ax, const double (*cx)[5], const double (*cy)[5], const int *nv, int nc,
                              rbs_box b)
{
    /* the curves alone on a fresh white picture, then their (red) pixels inside the box counted */
    cairo_surface_t *s;
    cairo_t *cr;
    rbs_canvas *cv = white_canvas(400, 300, &s, &cr);
    rbs_axes a2 = *ax;
    a2.cv = cv;
    const rbs_series_style red = {{1, 0, 0}, 1.0, 0, RBS_MARK_NONE, 0, 0, 1};
    for (int c = 0; c < nc; c++)
        rbs_plot_line(&a2, cx[c], cy[c], (size_t)nv[c], 1, &red);
    int n = 0; /* pixels whose centre lies inside the box */
    for (int y = (int)floor(b.y); y <= (int)ceil(b.y + b.h) && y < 300; y++)
        for (int x = (int)floor(b.x); x <= (int)ceil(b.x + b.w) && x < 400; x++) {
            if (x + 0.5 < b.x || x + 0.5 > b.x + b.w || y + 0.5 < b.y || y + 0.5 > b.y + b.h)
                continue;
            const uint32_t v = pixel(s, x, y);
            n += ((v >> 16) & 0xff) > 0xc0 && ((v >> 8) & 0xff) < 0x90 && (v & 0xff) < 0x90;
        }
    rbs_canvas_free(cv);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return n;
}

static void test_vline_label_off_curve(void **state)
{
    (void)state;
    /* limit line at 0.35 (the label's preferred top reaches below it) and a curve rising through the line's place */
    static const double cx[2][5] = {{90, 1500}, {90, 300, 600, 900, 1500}};
    static const double cy[2][5] = {{0.35, 0.35}, {0.02, 0.12, 0.58, 0.91, 0.97}};
    static const int nv[2] = {2, 5};
    rbs_error err;
    for (int pass = 0; pass < 2; pass++) {
        cairo_surface_t *s;
        cairo_t *cr;
        rbs_canvas *cv = white_canvas(400, 300, &s, &cr);
        rbs_axes ax;
        rbs_plot_axes_init(&ax, cv, 10, 10, 380, 200);
        rbs_plot_axes_range(&ax, 90, 1500, 0, 1);
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", "Y/C", NULL);
        assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
        double vx[7], vy[7];
        rbs_plot_trace tr = {NULL, NULL, 0, 0};
        size_t q = 0;
        for (int c = 0; c < 2; c++)
            for (int i = 0; i < nv[c]; i++, q++) {
                vx[q] = cx[c][i];
                vy[q] = cy[c][i];
            }
        if (pass == 0) /* the vertices only */
            rbs_plot_axes_avoid(&ax, vx, vy, q, 1);
        else {
            for (int c = 0; c < 2; c++)
                assert_int_equal(rbs_plot_trace_add(&tr, &ax, cx[c], cy[c], (size_t)nv[c], 1, 1.0, &err), RBS_OK);
            assert_true(tr.n > 100); /* resampled: about a point per pt along the curves */
            rbs_plot_axes_avoid(&ax, tr.x, tr.y, tr.n, 1);
            ax.labels_off_curves = 1;
        }
        assert_int_equal(rbs_plot_vline(&ax, 700.0, "critical 335.7 rad/s", (rbs_rgb){0.1, 0.3, 0.6}, 0, 0.0, &err),
                         RBS_OK);
        assert_int_equal(ax.nplaced, 1);
        const int n = curve_pixels_under(&ax, cx, cy, nv, 2, ax.placed[0]);
        if (pass == 0 && n == 0)
            fail_msg("control: avoiding the vertices only, the label is already clear of the curves (test is void)");
        if (pass == 1 && n > 0)
            fail_msg("%d curve pixels under the label box (%.1f, %.1f, %.1f, %.1f)", n, ax.placed[0].x,
                     ax.placed[0].y, ax.placed[0].w, ax.placed[0].h);
        rbs_plot_trace_free(&tr);
        rbs_plot_trace_free(&tr); /* (twice: harmless) */
        rbs_plot_trace_free(NULL);
        rbs_canvas_free(cv);
        cairo_destroy(cr);
        cairo_surface_destroy(s);
    }
    /* labels_off_curves: two curves whose gaps (below, between, above) are all shorter than the full label
     * but the middle one longer than its number "6300 rpm": no full-length place is free, the number fits */
    for (int pass = 0; pass < 2; pass++) {
        cairo_surface_t *s;
        cairo_t *cr;
        rbs_canvas *cv = white_canvas(400, 300, &s, &cr);
        rbs_axes ax;
        rbs_plot_axes_init(&ax, cv, 10, 10, 380, 150);
        rbs_plot_axes_range(&ax, 90, 1500, 0, 1);
        rbs_plot_axes_labels(&ax, "Ω [rad/s]", "k [MN/m]", NULL);
        assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
        double tw, ts, th;
        assert_int_equal(rbs_plot_text_size(cv, "trip 6300 rpm", RBS_PLOT_TICK_PT, &tw, &th, &err), RBS_OK);
        assert_int_equal(rbs_plot_text_size(cv, "6300 rpm", RBS_PLOT_TICK_PT, &ts, &th, &err), RBS_OK);
        const double gap = (0.5 * (tw + ts) + 4) / ax.plot.h; /* the middle gap in data units */
        assert_true(0.5 * (1 - gap) * ax.plot.h < tw - 2); /* (the outer gaps too short for the full label) */
        double hx[2][5] = {{90, 1500}, {90, 1500}}, hy[2][5] = {{0.5 - 0.5 * gap, 0.5 - 0.5 * gap},
                                                                  {0.5 + 0.5 * gap, 0.5 + 0.5 * gap}};
        static const int hn[2] = {2, 2};
        rbs_plot_trace tr = {NULL, NULL, 0, 0};
        for (int c = 0; c < 2; c++)
            assert_int_equal(rbs_plot_trace_add(&tr, &ax, hx[c], hy[c], 2, 1, 1.0, &err), RBS_OK);
        rbs_plot_axes_avoid(&ax, tr.x, tr.y, tr.n, 1);
        ax.labels_off_curves = pass;
        assert_int_equal(rbs_plot_vline(&ax, 660.0, "trip 6300 rpm", (rbs_rgb){0.4, 0.4, 0.4}, 1, 0.0, &err), RBS_OK);
        assert_int_equal(ax.nplaced, 1);
        const int n = curve_pixels_under(&ax, (const double (*)[5])hx, (const double (*)[5])hy, hn, 2, ax.placed[0]);
        if (pass == 0 && n == 0)
            fail_msg("control: the full label fits clear of the curves (test is void)");
        if (pass == 1 && (n > 0 || ax.placed[0].h > ts + 0.5))
            fail_msg("shortened label: %d curve pixels under it, length %.1f pt (number %.1f, full %.1f)", n,
                     ax.placed[0].h, ts, tw);
        rbs_plot_trace_free(&tr);
        rbs_canvas_free(cv);
        cairo_destroy(cr);
        cairo_surface_destroy(s);
    }
}

/* Distance [pt] from box b to the polyline of mode j of method result m in panel p of the Campbell layout
 * (frequency or log decrement against speed; only points inside the plot). INFINITY when it has none. */
static double box_to_mode(const rbs_fig_stability_layout *lay, const rbs_method_result *m, int p, size_t j, rbs_box b)
{
    const rbs_axes *ax = &lay->panel[p];
    double best = INFINITY, px0 = NAN, py0 = NAN;
    for (size_t i = 0; i < m->n_speeds; i++) {
        const rbs_modes *md = &m->modes[i];
        double v = j < md->n ? (p ? md->logdec[j] : md->wd[j]) : NAN;
        double sp = isfinite(md->speed) ? md->speed : m->speeds[i].speed;
        if (!isfinite(v) || v < ax->y.min || v > ax->y.max) {
            px0 = py0 = NAN;
            continue;
        }
        const double px1 = rbs_plot_px(ax, sp), py1 = rbs_plot_py(ax, v);
        /* the segment from the previous point, sampled every 0.25 pt */
        const int ns = isfinite(px0) ? (int)ceil(hypot(px1 - px0, py1 - py0) / 0.25) + 1 : 1;
        for (int k = 0; k < ns; k++) {
            const double u = ns > 1 ? (double)k / (ns - 1) : 1.0;
            const double X = isfinite(px0) ? px0 + u * (px1 - px0) : px1, Y = isfinite(py0) ? py0 + u * (py1 - py0) : py1;
            const double dx = fmax(fmax(b.x - X, X - (b.x + b.w)), 0), dy = fmax(fmax(b.y - Y, Y - (b.y + b.h)), 0);
            best = fmin(best, hypot(dx, dy));
        }
        px0 = px1;
        py0 = py1;
    }
    return best;
}

/* issue 23: each "mode j" label of the Campbell figure lies on its own curve: within 5 pt of the polyline of
 * mode j (the labelled method's), in both panels, at page and column width, and on no other mode's curve
 * (nearer its own, or 3 pt clear of the other). */
static void test_campbell_labels_on_curves(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    rbs_figure f[4];
    size_t nf = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, "campbell", f, 4, &nf, &err), RBS_OK);
    assert_int_equal(nf, 1);
    static const double W[2] = {481.9, 241.0};
    for (int wi = 0; wi < 2; wi++) {
        const double w = W[wi], h = rbs_figure_height(r, &f[0], w);
        cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)ceil(w), (int)ceil(h));
        cairo_t *cr = cairo_create(s);
        rbs_canvas *cv = wrap(cr);
        static rbs_fig_stability_layout lay;
        if (rbs_fig_stability_layout_draw(cv, 0, 0, w, h, r, &f[0], &lay, &err) != RBS_OK)
            fail_msg("campbell at %.0f pt: %s", w, err.msg);
        if (lay.n < 2)
            fail_msg("campbell at %.0f pt: only %zu mode labels", w, lay.n);
        for (size_t q = 0; q < lay.n; q++) {
            const rbs_fig_mode_label *L = &lay.labels[q];
            const rbs_method_result *m = &r->methods[L->method];
            const double own = box_to_mode(&lay, m, L->panel, L->mode, L->box);
            double other = INFINITY;
            size_t jo = 0;
            for (size_t j = 0; j < 6; j++)
                if (j != L->mode) {
                    const double d = box_to_mode(&lay, m, L->panel, j, L->box);
                    if (d < other) {
                        other = d;
                        jo = j;
                    }
                }
            if (!(own <= 5.0) || !(other > own || other >= 3.0))
                fail_msg("%.0f pt, panel (%c): \"mode %zu\" at (%.1f, %.1f, %.1f x %.1f) is %.1f pt from its curve, "
                         "%.1f pt from mode %zu's", w, L->panel ? 'b' : 'a', L->mode + 1, L->box.x, L->box.y, L->box.w,
                         L->box.h, own, other, jo + 1);
        }
        rbs_canvas_free(cv);
        cairo_destroy(cr);
        cairo_surface_destroy(s);
    }
    rbs_results_free(r);
}

/* A speed panel in a journal column is a column figure (about 1.6 × as high as wide, not an 85 × 238 mm
 * strip), at page width a landscape one; every figure of the registry keeps a sensible aspect at both. */
static void test_column_aspects(void **state)
{
    rbs_figure figs[128];
    size_t n = 0;
    rbs_error err;
    (void)state;
    rbs_results *r = fixture();
    assert_int_equal(rbs_figures_all(r, figs, 128, &n, &err), RBS_OK);
    int speed = 0;
    for (size_t i = 0; i < n; i++) {
        double a85 = rbs_figure_height(r, &figs[i], 241.0) / 241.0, a170 = rbs_figure_height(r, &figs[i], 481.9) / 481.9;
        if (figs[i].kind == RBS_FIG_SPEED) {
            speed++;
            if (!(a85 >= 1.2 && a85 <= 1.75))
                fail_msg("%s at 85 mm: %.0f mm high", figs[i].id, a85 * 85);
            assert_true(a170 >= 0.5 && a170 <= 1.0);
        }
        if (figs[i].kind != RBS_FIG_EVENTS && figs[i].kind != RBS_FIG_SURFACES)
            if (!(a85 <= 1.75 && a170 <= 1.2))
                fail_msg("%s: aspect %.2f at 85 mm, %.2f at 170 mm", figs[i].id, a85, a170);
    }
    assert_true(speed > 0);
    rbs_results_free(r);
}

/* issue 23: the nightly's overlays tested by their pixels. The figure drawn at 2 px/pt on white with the
 * baseline f.overlay (NULL: none); the pixels of the baseline's grey (RBS_FIGKIT_BASELINE, R = G = B within
 * 4 of it), their count and mean column. */
static long baseline_pixels(const rbs_results *r, const char *name, const rbs_results *base, double *mean_x)
{
    rbs_figure f[8];
    size_t nf = 0;
    rbs_error err;
    assert_int_equal(rbs_figures_expand(r, name, f, 8, &nf, &err), RBS_OK);
    assert_true(nf >= 1);
    f[0].overlay = base;
    const double w = 481.9, h = rbs_figure_height(r, &f[0], w);
    pad p = pad_new(w, h, 2, 1);
    if (rbs_figure_draw(p.cv, 0, 0, w, h, r, &f[0], &err) != RBS_OK)
        fail_msg("%s: %s", name, err.msg);
    cairo_surface_flush(p.s);
    const int g = (int)lround(RBS_FIGKIT_BASELINE.color.r * 255);
    long n = 0;
    double sx = 0;
    for (int y = 0; y < cairo_image_surface_get_height(p.s); y++)
        for (int x = 0; x < cairo_image_surface_get_width(p.s); x++) {
            const uint32_t v = pixel(p.s, x, y);
            const int R = (v >> 16) & 0xff, G = (v >> 8) & 0xff, B = v & 0xff;
            if (abs(R - g) <= 4 && abs(G - g) <= 4 && abs(B - g) <= 4)
                n++, sx += x;
        }
    pad_free(&p);
    if (mean_x)
        *mean_x = n ? sx / (double)n : NAN;
    return n;
}

/* The amplitude overlay: a baseline 35 % higher puts baseline-grey pixels on the figure (along its own
 * curves, above the current ones); a baseline equal to the run puts (almost) none: its curves lie under the
 * current ones. */
static void test_overlay_amplitude_pixels(void **state)
{
    (void)state;
    rbs_results *r = fixture(), *same = fixture(), *moved = fixture();
    for (int m = 0; m < RBS_NMETHODS; m++)
        for (size_t i = 0; i < moved->methods[m].n_speeds; i++)
            for (int k = 0; k < 4; k++)
                moved->methods[m].speeds[i].amplitude[k] *= 1.35;
    const long none = baseline_pixels(r, "amplitude", NULL, NULL);
    const long eq = baseline_pixels(r, "amplitude", same, NULL);
    const long mv = baseline_pixels(r, "amplitude", moved, NULL);
    print_message("amplitude: baseline-grey pixels %ld without, %ld with an equal, %ld with a moved baseline\n", none,
                  eq, mv);
    assert_true(mv - none > 400);
    assert_true(eq - none < (mv - none) / 5);
    rbs_results_free(r);
    rbs_results_free(same);
    rbs_results_free(moved);
}

/* The cascade overlay (an oil-whirl regression): the baseline's sub-synchronous line as grey circles on the
 * floor; a baseline whose spectra sit 0.25 order higher moves them right by about 0.25 / 3 of the floor. */
static void test_overlay_cascade_pixels(void **state)
{
    (void)state;
    rbs_results *r = fixture(), *same = fixture(), *moved = fixture();
    const double step = moved->spectrum_order_step;
    assert_true(step > 0);
    const size_t sh = (size_t)lround(0.25 / step);
    rbs_method_result *m = &moved->methods[RBS_METHOD_VP];
    size_t lines = 0;
    for (size_t i = 0; i < m->n_speeds; i++) {
        rbs_speed_result *sp = &m->speeds[i];
        lines += isfinite(rbs_analysis_subsync_line(&same->methods[RBS_METHOD_VP].speeds[i], 1, step, NULL));
        for (size_t b = sp->n_spectrum; sp->spectrum_y2 && b-- > 0;) /* the spectrum moved up by sh bins */
            sp->spectrum_y2[b] = b >= sh ? sp->spectrum_y2[b - sh] : 0.0;
    }
    assert_true(lines >= 3); /* the fixture's VP journal has a sub-synchronous line at some speeds */
    double x_none, x_eq, x_mv;
    const long none = baseline_pixels(r, "cascade-y2-vp", NULL, &x_none);
    const long eq = baseline_pixels(r, "cascade-y2-vp", same, &x_eq);
    const long mv = baseline_pixels(r, "cascade-y2-vp", moved, &x_mv);
    assert_true(eq - none > 100);
    assert_true(mv - none > 100);
    /* the mean column of the pixels the overlay adds */
    const double c_eq = (x_eq * (double)eq - x_none * (double)none) / (double)(eq - none);
    const double c_mv = (x_mv * (double)mv - x_none * (double)none) / (double)(mv - none);
    print_message("cascade: baseline-grey pixels %ld / %ld / %ld, the overlay's mean column %.1f / %.1f px\n", none, eq,
                  mv, c_eq, c_mv);
    /* 0.25 order of the 3-order floor at 2 px/pt: the floor is at least 240 pt wide, so more than 40 px */
    assert_true(c_mv - c_eq > 40 && c_mv - c_eq < 70);
    rbs_results_free(r);
    rbs_results_free(same);
    rbs_results_free(moved);
}

/* Waterfall at a journal column: traces closer than RBS_PLOT_WATERFALL_MIN_GAP are thinned, so along a
 * vertical line through the flat floor the drawn traces are at least that far apart (no moiré). */
static void test_waterfall_no_moire(void **state)
{
    (void)state;
    for (size_t n = 2; n < 400; n += 37)
        for (double depth = 10; depth < 300; depth += 23.7) {
            size_t k = rbs_plot_waterfall_every(n, depth);
            double gap = depth / (double)(n - 1);
            assert_true(k >= 1 && (double)k * gap >= RBS_PLOT_WATERFALL_MIN_GAP - 1e-9);
            assert_true(k == 1 || (double)(k - 1) * gap < RBS_PLOT_WATERFALL_MIN_GAP);
        }
    enum { NT = 151, NB = 80 };
    static double d[NT], v[NT * NB];
    for (size_t i = 0; i < NT; i++) {
        d[i] = 90 + 9.4 * (double)i;
        for (size_t b = 0; b < NB; b++)
            v[i * NB + b] = 0.0413;
    }
    rbs_waterfall wf = {.n = NT, .nb = NB, .d = d, .v = v, .x0 = 0, .dx = 3.0 / (NB - 1), .xmax = 3.0, .vmax = 1.0,
                        .xlabel = "f / f<sub>rot</sub>", .dlabel = "Ω [rad/s]", .vlabel = "Y<sub>1</sub>/C",
                        .color = {0.12, 0.31, 0.61}, .depth_dx = 0.22, .depth_dy = 0.6};
    const double K = 3.0; /* px per pt */
    pad pd = pad_new(241, 175, K, 1);
    cairo_surface_t *s = pd.s;
    rbs_error err;
    assert_int_equal(rbs_plot_waterfall(pd.cv, 0, 0, 241, 175, &wf, &err), RBS_OK);
    cairo_surface_flush(s);
    int runs = 0, prev = -1000, min_gap = 100000, in = 0;
    int col = (int)(0.72 * 241 * K);
    for (int y = 0; y < (int)(175 * K); y++) {
        uint32_t p = pixel(s, col, y);
        int R = (p >> 16) & 0xff, B = p & 0xff;
        int trace = B > R + 40;
        if (trace && !in) {
            if (runs)
                min_gap = y - prev < min_gap ? y - prev : min_gap;
            prev = y;
            runs++;
        }
        in = trace;
    }
    if (!(runs >= 10 && min_gap >= (int)floor(RBS_PLOT_WATERFALL_MIN_GAP * K) - 1))
        fail_msg("waterfall at 241 pt: %d traces along x = %d px, closest %d px apart", runs, col, min_gap);
    pad_free(&pd);
}

/* Size of a file [bytes] and the count of a tag in it (binary data: compressed PDF streams hold NULs). */
static long file_count(const char *path, const char *tag, long *count)
{
    char *b = NULL;
    size_t n = 0;
    rbs_error err;
    if (rbs_file_read(path, 64u << 20, &b, &n, &err) != RBS_OK)
        fail_msg("%s", err.msg);
    *count = 0;
    for (size_t i = 0, L = strlen(tag); i + L <= n; i++)
        *count += !memcmp(b + i, tag, L);
    free(b);
    return (long)n;
}

/* A dense bifurcation map (4 × 15 × 400 Poincaré points) exported as SVG and PDF is compact: each cloud
 * one image layer under vector axes (not a path per dot), far below a vector dot's cost per point. */
static void test_export_compact(void **state)
{
    (void)state;
    rbs_results *r = fixture();
    rbs_error err;
    rbs_method_result *m = &r->methods[RBS_METHOD_VP];
    size_t np = 0;
    for (size_t i = 0; i < m->n_speeds; i++) { /* a ring of 400 points per speed, growing with speed */
        rbs_speed_result *s = &m->speeds[i];
        free(s->poincare);
        s->n_poincare = 400;
        s->poincare = calloc(400 * RBS_NPC, sizeof *s->poincare);
        assert_non_null(s->poincare);
        for (size_t p = 0; p < 400; p++)
            for (int k = 0; k < RBS_NPC; k++)
                s->poincare[p * RBS_NPC + (size_t)k] = 0.0385 * (double)i * sin(0.731 * (double)p + k);
        np += 400;
    }
    rbs_figure figs[4];
    size_t nf = 0;
    assert_int_equal(rbs_figures_expand(r, "bifurcation-vp", figs, 4, &nf, &err), RBS_OK);
    char svg[] = "/tmp/test_plot_compact_XXXXXX";
    int fd = mkstemp(svg);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(rbs_export_figure(r, &figs[0], RBS_EXPORT_SVG, 170, 300, svg, &err), RBS_OK);
    long images, paths;
    long bytes = file_count(svg, "<image", &images);
    file_count(svg, "<path", &paths);
    if (!(images >= 4 && paths < 600 && bytes < 1500000))
        fail_msg("bifurcation SVG of %zu points a panel: %ld bytes, %ld images, %ld paths", np, bytes, images, paths);
    assert_int_equal(rbs_export_figure(r, &figs[0], RBS_EXPORT_PDF, 85, 300, svg, &err), RBS_OK);
    bytes = file_count(svg, "/Subtype /Image", &images);
    if (!(images >= 4 && bytes < 400000))
        fail_msg("bifurcation PDF at 85 mm: %ld bytes, %ld images", bytes, images);
    unlink(svg);
    rbs_results_free(r);
}

/* A dense cloud (one image layer, dots stamped at quantised sub-pixel phases) against the same dots drawn
 * one by one as vector discs by cairo, at the layer's own resolution: the same picture within the phase
 * quantisation (1/8 px) — a dot put at the wrong phase or place moves whole edges (~0.3 of the ink). */
static void test_cloud_matches_vector_dots(void **state)
{
    (void)state;
    const double k = RBS_PLOT_CLOUD_PX;
    const int W = (int)(400 * k), H = (int)(300 * k);
    cairo_surface_t *s[2];
    cairo_t *cr[2];
    for (int v = 0; v < 2; v++) {
        s[v] = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
        cr[v] = cairo_create(s[v]);
        cairo_set_source_rgb(cr[v], 1, 1, 1);
        cairo_paint(cr[v]);
        cairo_scale(cr[v], k, k);
    }
    rbs_canvas *cv = wrap(cr[0]);
    rbs_axes ax;
    rbs_error err;
    rbs_plot_axes_init(&ax, cv, 20, 10, 360, 280);
    rbs_plot_axes_range(&ax, 0, 100, -1, 1);
    assert_int_equal(rbs_plot_axes_layout(&ax, &err), RBS_OK);
    /* the layer's pixels on the surface's pixels (no resampling in the comparison) */
    ax.plot.x = round(ax.plot.x * k) / k;
    ax.plot.y = round(ax.plot.y * k) / k;
    const size_t n = RBS_PLOT_CLOUD_MIN + 613;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    assert_non_null(x);
    assert_non_null(y);
    unsigned long g = 2385;
    for (size_t i = 0; i < n; i++) {
        g = g * 6364136223846793005ul + 1442695040888963407ul;
        x[i] = 3.0 + 94.0 * (double)(g >> 11) / 9007199254740992.0;
        g = g * 6364136223846793005ul + 1442695040888963407ul;
        y[i] = -0.95 + 1.9 * (double)(g >> 11) / 9007199254740992.0;
    }
    rbs_series_style st = {{0.1, 0.2, 0.7}, 0, 0, RBS_MARK_DOT, 1, 1.1, 0.9};
    rbs_plot_scatter(&ax, x, y, n, 1, &st);
    assert_int_equal(rbs_plot_check(cv, "cloud", &err), RBS_OK);
    cairo_set_source_rgba(cr[1], st.color.r, st.color.g, st.color.b, st.alpha);
    for (size_t i = 0; i < n; i++) {
        cairo_new_sub_path(cr[1]);
        cairo_arc(cr[1], rbs_plot_px(&ax, x[i]), rbs_plot_py(&ax, y[i]), st.marker_size / 2, 0, 2 * M_PI);
        cairo_fill(cr[1]);
    }
    double ink[2] = {0, 0}, sum = 0;
    int worst = 0;
    for (int v = 0; v < 2; v++)
        cairo_surface_flush(s[v]);
    const int X0 = (int)(ax.plot.x * k) + 2, X1 = (int)((ax.plot.x + ax.plot.w) * k) - 2;
    const int Y0 = (int)(ax.plot.y * k) + 2, Y1 = (int)((ax.plot.y + ax.plot.h) * k) - 2;
    for (int j = Y0; j < Y1; j++)
        for (int i = X0; i < X1; i++) {
            int gv[2];
            for (int v = 0; v < 2; v++) {
                gv[v] = (int)((pixel(s[v], i, j) >> 8) & 0xff);
                ink[v] += 255 - gv[v];
            }
            int d = abs(gv[0] - gv[1]);
            sum += d;
            if (d > worst)
                worst = d;
        }
    const double mean = sum / ((double)(X1 - X0) * (Y1 - Y0));
    assert_true(ink[1] > 0);
    assert_true(fabs(ink[0] - ink[1]) < 0.02 * ink[1]); /* the same ink */
    assert_true(mean < 1.5);                           /* the same place */
    assert_true(worst < 90);                           /* no dot misplaced by a fraction of a pixel */
    free(x);
    free(y);
    rbs_canvas_free(cv);
    for (int v = 0; v < 2; v++) {
        cairo_destroy(cr[v]);
        cairo_surface_destroy(s[v]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nice_ticks),           cmocka_unit_test(test_axes_mapping_and_point),
        cmocka_unit_test(test_dots_and_clouds),         cmocka_unit_test(test_cloud_matches_vector_dots),
        cmocka_unit_test(test_tick_labels_never_overlap), cmocka_unit_test(test_figures_stay_inside),
        cmocka_unit_test(test_expand_names),         cmocka_unit_test(test_heatmap_colours), cmocka_unit_test(test_heatmap_fine_grid),
        cmocka_unit_test(test_waterfall_hidden_lines), cmocka_unit_test(test_errors_mapped),
        cmocka_unit_test(test_export),
        cmocka_unit_test(test_waterfall_orders_in_front), cmocka_unit_test(test_least_stable_mode),
        cmocka_unit_test(test_png_resolution),    cmocka_unit_test(test_stability_crossings),
        cmocka_unit_test(test_whirl_ratio),
        cmocka_unit_test(test_coast_in_common_axes), cmocka_unit_test(test_labels_avoid_each_other_and_data),
        cmocka_unit_test(test_titles_wrap_not_cut), cmocka_unit_test(test_column_aspects), cmocka_unit_test(test_bode_unstable_gap),
        cmocka_unit_test(test_bode_journal_markers),
        cmocka_unit_test(test_coefficients_cross_coupled), cmocka_unit_test(test_orbit_inset_place),
        cmocka_unit_test(test_orbit_keyphasor_marks), cmocka_unit_test(test_orbit_clearance_circle),
        cmocka_unit_test(test_model_schematic), cmocka_unit_test(test_map_operating_visible),
        cmocka_unit_test(test_vline_label_off_cloud), cmocka_unit_test(test_vline_label_off_curve),
        cmocka_unit_test(test_campbell_labels_on_curves),
        cmocka_unit_test(test_waterfall_no_moire), cmocka_unit_test(test_overlay_amplitude_pixels),
        cmocka_unit_test(test_overlay_cascade_pixels), cmocka_unit_test(test_export_compact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
