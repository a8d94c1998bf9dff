/* fig_whirl.c — the whirl tracked against speed (rbs/fig_whirl.h).
 *
 * Method: from each speed's stored amplitude spectrum (the one the cascades draw) the largest line strictly
 * between 0.05× and 0.9× is taken as the dominant sub-synchronous frequency; it is drawn as its order
 * f/f_rot against speed only where it is significant (at least 5 % of the 1× component and at least
 * 1e-3 clearance units), for the disk (Y1/C) and the journal (Y2/c), VP and traditional, with the 0.5×
 * line and the least-stable mode's damped natural frequency ω_d/Ω of each method as thin references, so
 * a whirl that locks onto a natural frequency (oil whip) and one that stays near half speed can be told
 * apart. The order resolution is the spectrum's bin spacing (1 / kept revolutions).
 * References: Muszynska, Rotordynamics (2005) ch. 4 (whirl ratio λ ≈ 0.4-0.48); doc/method.md §6.1. */
#include "rbs/fig_whirl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/fig_spectra.h"
#include "rbs/figkit.h"
#include "rbs/plot.h"

double rbs_fig_whirl_ratio(const rbs_speed_result *s, int coord, double order_step, double *amp)
{
    return rbs_analysis_subsync_line(s, coord, order_step, amp);
}

static int draw_track(rbs_canvas *cv, double x, double y, double w, double h, const rbs_results *r,
                      const rbs_figure *f, rbs_error *err)
{
    (void)f;
    /* the legend: both methods and the reference line, above the panels */
    char text[RBS_MAX_METHODS + 2][64];
    const char *labels[RBS_MAX_METHODS + 2];
    rbs_series_style styles[RBS_MAX_METHODS + 2];
    size_t nl = 0;
    rbs_figkit_method_legend(r, 3.2, "", text, labels, styles, NULL, &nl);
    rbs_figkit_white(cv, x, y, w, h);
    rbs_series_style ms = {RBS_FIGKIT_MUTED, 0.5, 1, RBS_MARK_NONE, 0, 0, 1.0};
    labels[nl] = "least-stable mode ω<sub>d</sub>/Ω";
    styles[nl++] = ms;
    RBS_FIGKIT_TRY(rbs_figkit_legend_top(cv, x, &y, w, &h, labels, styles, nl, err));
    for (int part = 0; part < 2; part++) { /* 0 disk, 1 journal */
        rbs_axes ax;
        double ph = h * 0.5;
        RBS_FIGKIT_TRY(rbs_figkit_speed_axes(&ax, cv, (rbs_box){x, y + part * ph, w, ph}, r, 0, RBS_FIG_WHIRL_MAX_ORDER, "f / f<sub>rot</sub>",
                             part ? "(b) journal Y<sub>2</sub>: dominant sub-synchronous line"
                                  : "(a) disk Y<sub>1</sub>: dominant sub-synchronous line", err));
        rbs_plot_clip(&ax);
        {
            double hx[2] = {ax.x.min, ax.x.max}, hy[2] = {0.5, 0.5};
            rbs_series_style hs = {RBS_FIGKIT_MUTED, 0.5, 1, RBS_MARK_NONE, 0, 0, 1.0};
            rbs_plot_line(&ax, hx, hy, 2, 1, &hs);
        }
        for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* traditional first, VP on top */
            int method = rbs_figkit_draw_id(k);
            const rbs_method_result *m = rbs_figkit_method(r, method);
            if (!m || !m->n_speeds)
                continue;
            size_t n = m->n_speeds;
            double *sx = malloc(3 * n * sizeof *sx); /* speeds, whirl orders, mode orders */
            if (!sx) {
                rbs_plot_unclip(&ax);
                return rbs_error_set(err, RBS_ENOMEM, "whirl: out of memory");
            }
            double *q = sx + n, *md = sx + 2 * n;
            for (size_t i = 0; i < n; i++) {
                const rbs_speed_result *s = &m->speeds[i];
                sx[i] = s->speed;
                q[i] = rbs_fig_whirl_ratio(s, part, r->spectrum_order_step, NULL);
                md[i] = m->modes && s->speed > 0 ? rbs_fig_spectra_least_stable_wd(&m->modes[i]) / s->speed : NAN;
            }
            rbs_series_style mst = ms;
            mst.color = rbs_figkit_method_color(method);
            mst.alpha = 0.55;
            rbs_plot_line(&ax, sx, md, n, 1, &mst);
            rbs_series_style st = rbs_figkit_method_style(method);
            st.marker_size = 3.2;
            rbs_series_style ln = st;
            ln.marker = RBS_MARK_NONE;
            rbs_plot_line(&ax, sx, q, n, 1, &ln);
            rbs_plot_scatter(&ax, sx, q, n, 1, &st);
            free(sx);
        }
        rbs_plot_unclip(&ax);
        /* at the low-speed end, where no whirl is tracked, clear of the labels placed before */
        RBS_FIGKIT_TRY(rbs_plot_label(&ax, ax.plot.x + 2, rbs_plot_py(&ax, 0.5) - 1, "0.5×", RBS_PLOT_TICK_PT, 0, 1,
                                      RBS_FIGKIT_MUTED, NULL, err));
        RBS_FIGKIT_TRY(rbs_plot_axes_frame(&ax, err));
    }
    return rbs_plot_check(cv, "whirl", err);
}

static int expand_track(const rbs_results *r, const char *name, rbs_figure *out, size_t cap, size_t *n,
                        rbs_error *err)
{
    (void)name;
    if (!rbs_figkit_any_spectra(r))
        return RBS_OK;
    return rbs_figkit_add(out, cap, n, RBS_FIG_WHIRL, -1, 0, 0, "whirl", "Whirl frequency ratio against speed", err);
}

const rbs_figure_kind rbs_fig_whirl_track = {NULL, expand_track, NULL, 0.80, draw_track, 0.95};
