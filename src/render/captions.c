/* captions.c — the figure captions of the report and of `rbsreport figures --list` (rbs/captions.h):
 * what each figure shows, read off the data. The sweep's settings (variant, speeds, revolutions, integrator)
 * are not repeated in each caption: the methods section states them once (issue 23). Texts only; the figures themselves are drawn by src/render/fig_*.c.
 * References: the paper's figure numbers (Figs 8, 10-16). */
#include "rbs/captions.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/fig_coefftab.h"
#include "rbs/fig_events.h"
#include "rbs/fig_speed.h"
#include "rbs/fig_stability.h"
#include "rbs/fig_floquet.h"
#include "rbs/figkit.h"
#include "rbs/sweep.h"
#include "rbs/stability.h"

/* The paper's figure of a method's bifurcation maps (fig 0) and cascade (fig 1), by method name; "?" for a method
 * the paper does not show. */
static const char *paper_fig(int method, int fig)
{
    static const struct {
        const char *method, *fig[2];
    } PAPER[] = {{"vp", {"10", "12"}}, {"traditional", {"11", "13"}}};
    for (size_t k = 0; k < sizeof PAPER / sizeof PAPER[0]; k++)
        if (!strcmp(PAPER[k].method, rbs_method_name(method)))
            return PAPER[k].fig[fig];
    return "?";
}

/* The caption of the bifurcation maps, with the events marked and the coast-down overlay. */
static void cap_bifurcation(const rbs_results *r, const rbs_figure *f, const char *ml, char *what, size_t n)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    char ev[400] = "";
    if (m) {
        char a[32], b[32], c[32];
        rbs_figkit_fmt_speed(a, sizeof a, m->events[RBS_EV_CRITICAL].value);
        rbs_figkit_fmt_speed(b, sizeof b, m->events[RBS_EV_BIFURCATION].value);
        rbs_figkit_fmt_speed(c, sizeof c, m->events[RBS_EV_OIL_WHIRL].value);
        snprintf(ev, sizeof ev, " Vertical lines: critical speed %s, bifurcation point %s, oil whirl %s rad/s.", a,
                 b, c);
    }
    snprintf(what, n,
             "Bifurcation maps, %s method: Poincaré-sampled (once per revolution, t = 2πk/Ω) displacements "
             "x1 = X1/C, y1 = Y1/C of the disk and x2 = X2/c, y2 = Y2/c of the journal against speed; one dot "
             "per kept revolution (cf. paper Fig. %s).%s",
             ml, paper_fig(f->method, 0), ev);
    if (m && m->n_coast) { /* the coast-down overlay of the maps */
        size_t L = strlen(what);
        snprintf(what + L, n - L,
                 " Coast-down (from %g rad/s down to %g rad/s, each speed from the previous one's last state): "
                 "larger light-grey dots under the run-up's dots%s.",
                 m->coast[0].speed, m->coast[m->n_coast - 1].speed,
                 isfinite(m->coastdown_return) ? "" : "; it does not return to period-1 in that range");
    }
}

/* The caption of the panels of one speed: its role, the motion, the revolutions shown. */
static void cap_speed(const rbs_results *r, const rbs_figure *f, const char *ml, char *what, size_t n)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    const rbs_history *H = m && f->hist < m->n_hist ? &m->hist[f->hist] : NULL;
    char role[256] = "", sp[32] = "";
    rbs_fig_speed_history_role(r, f->method, f->hist, role, sizeof role);
    if (H)
        rbs_figkit_fmt_speed(sp, sizeof sp, H->speed);
    const char *motion = "";
    int period = 0;
    size_t revs = 0;
    if (m && H) {
        const rbs_speed_result *s = &m->speeds[rbs_figkit_nearest_speed(m, H->speed)];
        motion = rbs_motion_name(s->motion);
        period = s->motion == RBS_MOTION_PERIODN ? s->period : 0;
        revs = rbs_fig_speed_history_revs(H, s);
    }
    char mot[64];
    if (period)
        snprintf(mot, sizeof mot, "period-%d", period);
    else
        snprintf(mot, sizeof mot, "%s", motion);
    snprintf(what, n,
             "Ω = %s rad/s (%.0f rpm; %s), %s method, motion classified %s: (a, b) time histories of y1, y2 "
             "over the last %zu of %zu stored revolutions (from revolution %u)%s with once-per-revolution "
             "marks; (c, g) orbits with keyphasor dots, static equilibrium (red +) and the direction of "
             "precession, inside the clearance circle (r = 1) when the orbit is large, else zoomed (marked "
             "\"zoomed\"; the circle is then outside the window); (d, h) phase portraits y–ẏ "
             "(ẏ = dy/d(Ωt)); (e, i) Poincaré maps; (f, j) amplitude spectra (cf. paper Figs 14–16).",
             sp, H ? H->speed * 30.0 / M_PI : 0.0, role, ml, mot, revs,
             H && H->spr ? H->n / H->spr : (size_t)0, H ? H->rev0 : 0u,
             H && H->spr && revs < H->n / H->spr ? " (fewer shown: the motion is periodic)" : "");
}

/* The caption of the orbits at the operating speeds (issue 23): each column's speed and roles. */
static void cap_operating(const rbs_results *r, const rbs_figure *f, const char *ml, char *what, size_t n)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    size_t hi[RBS_SWEEP_OP_SPEEDS];
    unsigned ro[RBS_SWEEP_OP_SPEEDS];
    const size_t no = m ? rbs_sweep_operating_histories(r, m, hi, ro) : 0;
    char cols[600] = "";
    for (size_t i = 0; i < no; i++) {
        char lab[96], sp[32];
        rbs_fig_speed_operating_label(ro[i], lab, sizeof lab);
        if (ro[i] & (1u << RBS_OPSPEED_ORBIT)) /* the panel titles' abbreviation */
            strncat(lab, " (LM)", sizeof lab - strlen(lab) - 1);
        rbs_figkit_fmt_speed(sp, sizeof sp, m->hist[hi[i]].speed);
        const size_t L = strlen(cols);
        snprintf(cols + L, sizeof cols - L, "%s(%c, %c) %s at %s rad/s (%.0f rpm)", i ? "; " : "", (char)('a' + 2 * i),
                 (char)('b' + 2 * i), lab, sp, m->hist[hi[i]].speed * 30.0 / M_PI);
    }
    snprintf(what, n,
             "Orbits where the pump runs, %s method, beside the characteristic-speed panels: disk x1–y1 and "
             "journal x2–y2 at the operating range's minimum, rated, maximum continuous (MCS) and trip speeds "
             "and at the speed of the smallest orbit margin (decrement of the synchronous orbit's Floquet "
             "multipliers), each at the nearest swept speed: %s. Keyphasor dots once per revolution, static "
             "equilibrium (red +), the direction of precession as an arrow and the word forward/backward (fwd/bwd "
             "in a narrow panel), "
             "inside the clearance circle (r = 1) when the orbit is large, else zoomed, with the clearance circle "
             "in an inset in a free right-hand corner (the orbit to its scale, the zoomed window as a black "
             "square); r_max: the orbit's largest distance from the bearing centre in clearances, the share "
             "of the clearance it uses.",
             ml, cols);
}

/* The caption of the 8-coefficient tables (issue 23): which swept speeds each row is taken from. */
static void cap_coefftab(const rbs_results *r, const rbs_figure *f, const char *ml, char *what, size_t n)
{
    const rbs_method_result *m = rbs_figkit_method(r, f->method);
    double v[4];
    const char *nm[4];
    const size_t ns = rbs_fig_coefftab_speeds(r, v, nm);
    char src[700] = "";
    for (size_t i = 0; m && i < ns; i++) {
        double k[4], c[4], lo, hi;
        const size_t L = strlen(src);
        if (!rbs_analysis_coeffs_at(m, v[i], 1, k, c, &lo, &hi))
            snprintf(src + L, sizeof src - L, "%s%s: no coefficients", i ? "; " : "", nm[i]);
        else if (fabs(hi - lo) < 1e-9)
            snprintf(src + L, sizeof src - L, "%s%s %.1f rad/s: the swept speed %g rad/s", i ? "; " : "", nm[i], v[i], lo);
        else
            snprintf(src + L, sizeof src - L, "%s%s %.1f rad/s: linear between the swept speeds %g and %g rad/s",
                     i ? "; " : "", nm[i], v[i], lo, hi);
    }
    snprintf(what, n,
             "The full 8-coefficient tables, %s method, at the operating range's minimum, rated, maximum "
             "continuous (MCS) and trip speeds: stiffness kxx kxy kyx kyy [MN/m] and damping cxx cxy cyx cyy "
             "[kN s/m], F = −K q − C q̇, of the Muszynska seal (isotropic: kxx = kyy = K, kxy = −kyx = k, "
             "cxx = cyy = C, cxy = −cyx = c; its added mass M is in the coefficient figure) and the oil films of "
             "bearings 2 and 3 (Capone short bearing, central differences), at each speed's static equilibrium. "
             "Rows: %s. As CSV against every swept speed: figures --data (coefficients-<method>-<element>.csv).",
             ml, src);
}

/* The caption of the RBF surfaces, their leave-one-out errors and the traditional constants. */
static void cap_surfaces(const rbs_results *r, char *what, size_t n)
{
    char tr[200] = "";
    double vz = rbs_figkit_param(r, "traditional", "v_z"), z = rbs_figkit_param(r, "traditional", "z"),
           t0 = rbs_figkit_param(r, "traditional", "tau0"), b = rbs_figkit_param(r, "traditional", "b");
    snprintf(tr, sizeof tr, "The traditional method uses the constants v_z = %g m/s, z = %g and τ = %g (1 − ε)^%g.",
             vz, z, t0, b);
    snprintf(what, n,
             "RBF response surfaces (kernel %s) of (a) the axial velocity v_z, (b) the inlet loss z and (c) the "
             "circumferential velocity ratio τ over eccentricity ε and speed ω = Ω/Ω_ref, rebuilt from the %zu "
             "samples (circles)%s; white contour lines. Leave-one-out error (rms / max): v_z %.3g / %.3g m/s, "
             "z %.3g / %.3g, τ %.3g / %.3g. %s (cf. paper Fig. 8).",
             r->kernel, r->n_samples, r->samples_stand_in ? " — a stand-in, not CFD" : "", r->loo_rms[0],
             r->loo_max[0], r->loo_rms[1], r->loo_max[1], r->loo_rms[2], r->loo_max[2], tr);
}

/* The caption of linear stability, with every crossing of zero log decrement listed. */
static void cap_campbell(const rbs_results *r, char *what, size_t n)
{
    char cross[700] = "";
    size_t used = 0;
    for (int k = 0; k < rbs_figkit_nmethods(); k++) { /* report order: VP first */
        rbs_stability_crossing c[16];
        const rbs_method_result *mk = rbs_figkit_method(r, rbs_figkit_report_id(k));
        size_t nc = rbs_fig_stability_crossings(mk, c, 16);
        if (!mk || !mk->modes)
            continue;
        used += (size_t)snprintf(cross + used, used < sizeof cross ? sizeof cross - used : 0, " %s: %s",
                                 rbs_figkit_method_label(rbs_figkit_report_id(k)), nc ? "" : "no crossing.");
        /* the verdict's crossings are the same tracker's on the same modes; where it computed the shapes,
         * a journal mode (the oil film's own) is named */
        const rbs_stability_check *sc = &mk->criteria.stability;
        const int shapes = sc->n_crossings == nc;
        for (size_t i = 0; i < nc && i < 16 && used < sizeof cross; i++) {
            char sp[32];
            rbs_figkit_fmt_speed(sp, sizeof sp, c[i].speed);
            const int jm = shapes && i < RBS_CRITERIA_MAX_CROSSINGS && sc->crossings[i].speed == c[i].speed
                               ? rbs_stability_journal_mode(&sc->crossings[i])
                               : -1;
            used += (size_t)snprintf(cross + used, sizeof cross - used, "%smode %d%s at %s rad/s (ω_d ≈ %.0f rad/s, %s)%s",
                                     i ? "; " : "", c[i].mode, jm == 1 ? " (journal)" : "", sp, c[i].wd,
                                     c[i].destabilising ? "becomes unstable" : "becomes stable again",
                                     i + 1 == nc || i + 1 == 16 ? "." : "");
        }
    }
    snprintf(what, n,
             "Linear stability of the model linearised at the static equilibrium at each speed: (a) damped "
             "natural frequencies ω_d against speed coloured by log decrement δ (VP filled circles, "
             "traditional open squares drawn on top, unstable modes ringed), with the 1× and 0.5× lines, "
             "modes numbered at their right end; (b) log decrement of each mode with the zero line, every "
             "crossing of δ = 0 ringed; dashed vertical lines: the threshold speed where the first mode "
             "crosses δ = 0 (named in the legend). Crossings of δ = 0:%s",
             cross);
}

/* The caption of the 1× unbalance response. */
static void cap_bode(const rbs_results *r, char *what, size_t n)
{
    double C = rbs_figkit_param(r, "seal", "clearance");
    char cl[64] = "";
    if (isfinite(C))
        snprintf(cl, sizeof cl, " (1 = C = %.0f µm; peak-to-peak is twice the amplitude)", C * 1e6);
    const double Cb = rbs_figkit_param(r, "bearing", "clearance");
    char clb[64] = "";
    if (isfinite(Cb))
        snprintf(clb, sizeof clb, " (1 = bearing clearance %.0f µm)", Cb * 1e6);
    /* where the linearised rotor is unstable: no steady response, the lines are broken there (issue 23) */
    char un[600] = "", un2[1200] = "";
    size_t L = 0;
    for (int k = 0; k < rbs_figkit_nmethods(); k++) {
        const int method = rbs_figkit_report_id(k); /* report order: VP first */
        const rbs_method_result *m = rbs_figkit_method(r, method);
        double lo[8], hi[8];
        const size_t nu = m ? rbs_analysis_unstable_ranges(m, lo, hi, 8) : 0;
        if (!m || L >= sizeof un)
            continue;
        L += (size_t)snprintf(un + L, sizeof un - L, "%s%s", L ? "; " : "", rbs_figkit_method_label(method));
        if (!nu)
            L += (size_t)snprintf(un + L, sizeof un - L, " stable over the whole sweep");
        for (size_t i = 0; i < nu && i < 8 && L < sizeof un; i++)
            L += (size_t)snprintf(un + L, sizeof un - L, "%s %.0f–%.0f rad/s", i ? "," : "", lo[i], hi[i]);
    }
    if (L && L < sizeof un) {
        char tmp[1200];
        snprintf(tmp, sizeof tmp,
                 " Shaded grey and labelled: the speeds where the linearised rotor is unstable (largest real part "
                 "of its eigenvalues > 0, ends interpolated between swept speeds: %s); the linearised response is "
                 "no steady motion there, so its lines (a–c) are broken over that range, not drawn through it.",
                 un);
        snprintf(un2, sizeof un2, "%s", tmp);
    }
    snprintf(what, n,
             "Bode plot of the 1× unbalance response of the disk and journal 2, both methods: (a) disk amplitude |Y1|/C%s — lines: the "
             "model linearised at the static equilibrium at each speed; markers: the 1× component of the "
             "nonlinear sweep at period-1 speeds; at each linearised critical speed Nc the half-power points "
             "(0.707 × peak, open circles joined by a bar) and the amplification factor AF = Nc/(N2 − N1); "
             "shaded in the method's colour: the band [Nc/(1 + SM_above), Nc (1 + SM_below)] the operating "
             "range must stay out of (API 684 separation margins from AF; none for a critically damped peak, "
             "AF < %.2g). (b) journal 2 (bearing 2) amplitude |Y2|/C_b%s, lines and markers as in (a). (c) phase "
             "lag of Y1 behind the unbalance force; 90° dashed.%s",
             cl, r->criteria.af_critically_damped, clb, un2);
}

/* The caption of the Floquet analysis, with each method's located loss of stability. */
static void cap_floquet(const rbs_results *r, char *what, size_t n)
{
    char loc[400] = "";
    size_t L = 0;
    for (int k = 0; k < rbs_figkit_nmethods() && L < sizeof loc; k++) {
        int method = rbs_figkit_report_id(k); /* report order: VP first */
        const rbs_method_result *m = rbs_figkit_method(r, method);
        if (!m || !m->floquet.computed)
            continue;
        if (isfinite(m->floquet.ev.value))
            L += (size_t)snprintf(loc + L, sizeof loc - L, " %s: %s at %.2f rad/s.", rbs_figkit_method_label(method),
                                  rbs_fig_floquet_type_words(m->floquet.type), m->floquet.ev.value);
        else
            L += (size_t)snprintf(loc + L, sizeof loc - L, " %s: no loss located.", rbs_figkit_method_label(method));
    }
    snprintf(what, n,
             "Floquet analysis of the continued period-1 (synchronous) orbit, found at each speed by Newton "
             "shooting on the stroboscopic map with the monodromy matrix from the variational equations: "
             "(a) largest multiplier modulus max |μ| against speed (VP solid blue with filled circles, "
             "traditional dashed orange with open squares), the unit line |μ| = 1 and the located crossings "
             "(max |μ| = 1 solved between grid speeds to 0.01 rad/s; rings, vertical lines labelled with speed "
             "and type: NS Neimark–Sacker, PD period doubling); (b, c) the 12 multipliers of the first grid "
             "speed above each method's located loss of synchronous stability in the complex plane with the unit "
             "circle, the critical "
             "pair at the located speed ringed grey.%s",
             loc);
}

/* The full-spectrum cascade, with the dominant sub-synchronous line's whirl ratio and direction tracked
 * against speed (rbs_analysis_whirl_track: what the data shows, in words). */
static void cap_full_cascade(const rbs_results *r, const rbs_figure *f, const char *ml, char *what, size_t n)
{
    const char *part = f->coord ? "journal" : "disk", *sym = f->coord ? "x2 + iy2 (clearance c)" : "x1 + iy1 (clearance C)";
    int L = snprintf(what, n,
                     "Full-spectrum cascade of the %s, %s method: FFT of %s (Hann, means removed, %u samples "
                     "per revolution), forward whirl at positive, reverse at negative orders f/f_rot; dashed lines "
                     "at ±0.5×, ±1×, ±2×.",
                     part, ml, sym, r->spectrum_spr);
    if (L < 0 || (size_t)L >= n)
        return;
    rbs_whirl_track t;
    rbs_analysis_whirl_track(rbs_figkit_method(r, f->method), f->coord, r->spectrum_order_step, &t);
    char *p = what + L;
    size_t left = n - (size_t)L;
    if (t.n_forward + t.n_backward == 0) {
        snprintf(p, left,
                 " No significant sub-synchronous line (%.2f× < |order| < %.1f×, at least %.0f %% of +1× and "
                 "%.0e clearances) at any of the %u speeds: the %s does not whirl sub-synchronously here.",
                 RBS_FULLWHIRL_MIN_ORDER, RBS_FULLWHIRL_MAX_ORDER, 100 * RBS_FULLWHIRL_REL_1X, RBS_FULLWHIRL_MIN_AMP,
                 t.n_speeds, part);
        return;
    }
    int k = snprintf(p, left,
                     " Dominant sub-synchronous line (%.2f× < |order| < %.1f×, ≥ %.0f %% of +1×, ≥ %.0e "
                     "clearances) at %u of %u speeds: from %.0f rad/s (%s, whirl ratio %.3f) to %.0f "
                     "rad/s (%s, %.3f);",
                     RBS_FULLWHIRL_MIN_ORDER, RBS_FULLWHIRL_MAX_ORDER, 100 * RBS_FULLWHIRL_REL_1X, RBS_FULLWHIRL_MIN_AMP,
                     t.n_forward + t.n_backward, t.n_speeds, t.first_speed, t.first_dir > 0 ? "forward" : "backward",
                     t.first_ratio, t.last_speed, t.last_dir > 0 ? "forward" : "backward", t.last_ratio);
    if (k < 0 || (size_t)k >= left)
        return;
    p += k;
    left -= (size_t)k;
    if (t.n_forward)
        k = snprintf(p, left, " forward at %u speeds (ratio %.3f–%.3f)%s", t.n_forward, t.fwd_min, t.fwd_max,
                     t.n_backward ? "," : ".");
    else
        k = snprintf(p, left, " never forward,");
    if (k < 0 || (size_t)k >= left)
        return;
    p += k;
    left -= (size_t)k;
    if (t.n_backward)
        snprintf(p, left, " backward at %u speeds (ratio %.3f–%.3f).", t.n_backward, t.bwd_min, t.bwd_max);
    else if (!t.n_forward)
        snprintf(p, left, " never backward.");
}

/* Every speed axis: the rpm scale on top and the operating range, appended to what. */
static void speed_axis_note(const rbs_results *r, char *what, size_t n, int dark)
{
    size_t L = strlen(what);
    if (r->operating.given)
        snprintf(what + L, n - L,
                 " Top axis: speed in rpm. %s: the operating range from minimum to maximum continuous speed "
                 "(%.0f–%.0f rpm); dashed %s line: trip speed (%.0f rpm).",
                 dark ? "Between the light lines (labelled operating)" : "Shaded",
                 r->operating.min * 30.0 / M_PI, r->operating.max * 30.0 / M_PI, dark ? "light" : "grey",
                 r->operating.trip * 30.0 / M_PI);
    else
        snprintf(what + L, n - L, " Top axis: speed in rpm (no operating range given).");
}

void rbs_captions_figure(const rbs_results *r, const rbs_figure *f, char *buf, size_t len)
{
    char what[2600];
    const char *ml = f->method >= 0 ? rbs_figkit_method_label(f->method) : "VP and traditional";
    switch (f->kind) {
    case RBS_FIG_BIFURCATION: cap_bifurcation(r, f, ml, what, sizeof what); break;
    case RBS_FIG_AMPLITUDE:
        snprintf(what, sizeof what,
                 "Vertical amplitude (half peak-to-peak over the kept window, clearance units) of the disk (Y1/C) "
                 "and journal (Y2/c) against speed, with the synchronous 1× component as a second curve "
                 "(triangles); VP solid blue with filled markers, traditional dashed orange with open markers; "
                 "first critical speeds marked.");
        break;
    case RBS_FIG_CASCADE:
        snprintf(what, sizeof what,
                 "Cascade (waterfall) of the %s vertical displacement %s, %s method: amplitude spectrum (Hann "
                 "window, mean removed, FFT of the kept window at %u samples per revolution) against frequency "
                 "as order f/f_rot, one trace per speed (at small sizes every k-th speed, traces at least 2.2 pt apart), hidden lines removed; dashed lines at 0.5×, 1× and 2× "
                 "(cf. paper Fig. %s).",
                 f->coord ? "journal" : "disk", f->coord ? "Y2/c" : "Y1/C", ml, r->spectrum_spr,
                 paper_fig(f->method, 1));
        break;
    case RBS_FIG_SPECTRUM_MAP:
        snprintf(what, sizeof what,
                 "Spectrum map of %s (%s): speed × order, colour = amplitude on a log scale (five decades), both "
                 "methods on the same colour scale; dashed white lines at 0.5×, 1×, 2×; the solid white curve is "
                 "the damped natural frequency of the least-stable mode (smallest log decrement) of the "
                 "linearised model as an order (ω_d/Ω), so a whirl locking onto it shows as a band following "
                 "that curve.",
                 f->coord ? "Y2/c" : "Y1/C", f->coord ? "journal" : "disk");
        break;
    case RBS_FIG_SPEED: cap_speed(r, f, ml, what, sizeof what); break;
    case RBS_FIG_SURFACES: cap_surfaces(r, what, sizeof what); break;
    case RBS_FIG_CAMPBELL: cap_campbell(r, what, sizeof what); break;
    case RBS_FIG_WHIRL:
        snprintf(what, sizeof what,
                 "Whirl tracked against speed: the dominant sub-synchronous line (the largest spectrum line "
                 "between 0.05× and 0.9×) of (a) the disk Y1/C and (b) the journal Y2/c as an order f/f_rot, "
                 "VP solid blue with filled markers, traditional dashed orange with open markers, shown only "
                 "where it is significant (at least 5 %% of the 1× component and at least 1e-3 clearance); "
                 "thin lines: each method's least-stable mode ω_d/Ω; dashed: 0.5×. Order resolution: "
                 "%.3g.",
                 r->spectrum_order_step);
        break;
    case RBS_FIG_EVENTS:
        snprintf(what, sizeof what, "Events of both methods [rad/s]%s.",
                 rbs_fig_events_paper_variant(r) ? " with the paper's Table 2 as a reference" : "");
        break;
    case RBS_FIG_BODE: cap_bode(r, what, sizeof what); break;
    case RBS_FIG_COEFFICIENTS:
        snprintf(what, sizeof what,
                 "Linearised coefficients at the static equilibrium against speed, VP solid, traditional dashed: "
                 "Muszynska seal (a) direct stiffness K (including −Mτ²Ω²) and cross-coupled stiffness k, "
                 "(b) direct damping C and cross-coupled damping c, (c) added mass M, (d) whirl-frequency "
                 "ratio k/(CΩ) (the seal destabilises the rotor when it is large against the damping); "
                 "bearing 2 %s (e) direct stiffnesses kxx, kyy, (f) direct dampings cxx, cyy, (g) cross-coupled "
                 "stiffnesses kxy, kyx and (h) cross-coupled dampings cxy, cyx.",
                 r->bearing_description[0] ? "(the variant's bearing model, F = −K q − C q̇)"
                                           : "oil film (Capone short bearing, F = −K q − C q̇)");
        break;
    case RBS_FIG_FLOQUET: cap_floquet(r, what, sizeof what); break;
    case RBS_FIG_FULL_CASCADE: cap_full_cascade(r, f, ml, what, sizeof what); break;
    case RBS_FIG_OPERATING: cap_operating(r, f, ml, what, sizeof what); break;
    case RBS_FIG_COEFF_TABLE: cap_coefftab(r, f, ml, what, sizeof what); break;
    default: snprintf(what, sizeof what, "%s", f->title);
    }
    if (f->kind == RBS_FIG_BIFURCATION || f->kind == RBS_FIG_AMPLITUDE || f->kind == RBS_FIG_SPECTRUM_MAP ||
        f->kind == RBS_FIG_CAMPBELL || f->kind == RBS_FIG_BODE || f->kind == RBS_FIG_COEFFICIENTS ||
        f->kind == RBS_FIG_WHIRL || f->kind == RBS_FIG_FLOQUET) {
        speed_axis_note(r, what, sizeof what, f->kind == RBS_FIG_SPECTRUM_MAP);
    }
    /* the sweep's settings (variant, speeds, mode, revolutions, integrator) are stated once, in the methods
       section, not in every caption (issue 23) */
    snprintf(buf, len, "%s", what);
}
