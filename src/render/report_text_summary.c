/* report_text_summary.c — the summary, events and regressions sections of the PDF report
 * (rbs/report_text.h): the event table of both methods with the linearised critical speed, the generated
 * "what moved / why it matters" text, the stiffness and notes paragraphs, the verdict line; the events
 * with their rules and evidence and the periodic windows inside the whirl; the regressions against a
 * baseline (rbs/compare.h).
 *
 * Method: sentences built from the events and verdicts of results.json, at the cursor of the document
 * layer (rbs/pdfdoc.h); speeds in rad/s with rpm in brackets. References: the paper (Machines 2022, 10,
 * 1238) Table 2; doc/method.md §5; rbs/analysis.h for the event rules printed. */
#include "rbs/report_text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/fig_events.h"
#include "rbs/figkit.h"
#include "rbs/model.h"
#include "rbs/warnings.h"

#include "report_text_priv.h"

/* The pair the report compares (rbs_method_pair_ids 0): subj() its subject (VP), ref() its reference
 * (traditional); the summary's comparisons are between these two. */
static int pair_id(int i)
{
    int p[2];
    rbs_method_pair_ids(0, p);
    return p[i];
}
static int subj(void) { return pair_id(0); }
static int ref(void) { return pair_id(1); }

static void subheading(rbs_report_ctx *c, const char *title)
{
    rbs_pdfdoc_ensure(&c->doc, 50);
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_text(&c->doc, c->doc.bold, 10.5, RBS_REPORT_MARGIN_L, c->doc.y, title);
    c->doc.y += 15;
}

/* 1 when both methods have a verdict and pass/fail differs. */
static int verdicts_differ(const rbs_report_ctx *c)
{
    const rbs_method_result *v = rbs_rt_method(c, subj()), *t = rbs_rt_method(c, ref());
    return v && t && v->criteria.given && t->criteria.given && v->criteria.pass != t->criteria.pass;
}

/* "333.5 (3185)": rad/s with rpm in brackets ("—" when not finite); sign = 1: signed (differences). */
static void with_rpm(char *b, size_t n, double v, int sign)
{
    char a[32], q[32];
    if (!isfinite(v)) {
        snprintf(b, n, "—");
        return;
    }
    if (sign) {
        rbs_rt_fsigned(a, sizeof a, v, 1);
        rbs_rt_fsigned(q, sizeof q, v * 30.0 / M_PI, 0);
    } else {
        rbs_rt_fnum(a, sizeof a, v, 1);
        rbs_rt_fnum(q, sizeof q, v * 30.0 / M_PI, 0);
    }
    snprintf(b, n, "%s (%s)", a, q);
}

/* A method's periodic windows in a table cell: "none", "1050–1080 (P3)", "2: 1050–1080 (P3), …". */
static void windows_cell(char *b, size_t n, const rbs_periodic_window *w, size_t nw)
{
    if (!nw) {
        snprintf(b, n, "none");
        return;
    }
    char p[16];
    if (w[0].period_max > w[0].period)
        snprintf(p, sizeof p, "P%d–%d", w[0].period, w[0].period_max);
    else
        snprintf(p, sizeof p, "P%d", w[0].period);
    if (w[0].stop > w[0].start)
        snprintf(b, n, "%g–%g (%s)%s", w[0].start, w[0].stop, p, nw > 1 ? ", …" : "");
    else
        snprintf(b, n, "%g (%s)%s", w[0].start, p, nw > 1 ? ", …" : "");
}

/* 1 when some event of a run method (or its linearised critical speed) is absent: the table's "—". */
static int any_event_absent(const rbs_report_ctx *c)
{
    for (int i = 0; i < 2; i++) { /* the table's columns: the pair */
        const rbs_method_result *mr = rbs_rt_method(c, pair_id(i));
        if (!mr)
            return 1;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (!isfinite(mr->events[e].value))
                return 1;
        if (!isfinite(mr->linear_critical))
            return 1;
    }
    return 0;
}

static void event_table(rbs_report_ctx *c)
{
    int paper = rbs_fig_events_paper_variant(c->r);
    /* paper: 7.9 pt and a 124 pt first column, so that "1400.0 (13369)" and "+200.0 (+1910)" fit the six
       columns (issue 23: no text outside its box) */
    rbs_pdfdoc_table t = {.ncol = paper ? 6 : 4, .size = paper ? 7.9 : 9};
    static const char *const H6[6] = {"event [rad/s (rpm)]", "VP", "traditional", "VP − trad.", "paper VP",
                                      "paper trad."};
    for (int k = 0; k < t.ncol; k++) {
        t.head[k] = H6[k];
        t.right[k] = k > 0;
    }
    t.w[0] = paper ? 124 : 220;
    for (int k = 1; k < t.ncol; k++)
        t.w[k] = (RBS_REPORT_TEXT_W - t.w[0]) / (t.ncol - 1);
    rbs_rt_table_begin(c, &t,
                paper ? "Events of both methods; the last two columns are the paper's Table 2 (its CFD-based VP "
                        "and constant-coefficient results)."
                      : any_event_absent(c) ? "Events of both methods ( — : not in the swept range; the reason is "
                                              "given below)."
                                            : "Events of both methods.");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        char a[32], b[32], d[32], p1[32], p2[32];
        double v = rbs_rt_ev(c, subj(), e), tr = rbs_rt_ev(c, ref(), e);
        with_rpm(a, sizeof a, v, 0);
        with_rpm(b, sizeof b, tr, 0);
        with_rpm(d, sizeof d, v - tr, 1);
        with_rpm(p1, sizeof p1, rbs_fig_events_paper_value(e, subj()), 0);
        with_rpm(p2, sizeof p2, rbs_fig_events_paper_value(e, ref()), 0);
        const char *cells[6] = {rbs_rt_event_lower[e], a, b, d, p1, p2};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    {
        char a[32], b[32], d[32];
        double v = rbs_rt_method(c, subj()) ? rbs_rt_method(c, subj())->linear_critical : NAN;
        double tr = rbs_rt_method(c, ref()) ? rbs_rt_method(c, ref())->linear_critical : NAN;
        with_rpm(a, sizeof a, v, 0);
        with_rpm(b, sizeof b, tr, 0);
        with_rpm(d, sizeof d, v - tr, 1);
        const char *cells[6] = {"(linearised critical speed)", a, b, d, "—", "—"};
        rbs_pdfdoc_table_row(&c->doc, &t, cells);
    }
    {
        /* periodic windows inside the whirl (rbs_analysis_windows), when computed and stated */
        const rbs_method_result *v = rbs_rt_method(c, subj()), *tr = rbs_rt_method(c, ref());
        if ((v && v->annotated) || (tr && tr->annotated)) {
            char a[64] = "", b[64] = "";
            if (v && v->annotated)
                windows_cell(a, sizeof a, v->windows, v->n_windows);
            if (tr && tr->annotated)
                windows_cell(b, sizeof b, tr->windows, tr->n_windows);
            const char *cells[6] = {"periodic windows in the whirl", a, b, "", "", ""};
            if (rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL))
                rbs_pdfdoc_table_row(&c->doc, &t, cells);
        }
    }
    rbs_pdfdoc_table_end(&c->doc);
    rbs_pdfdoc_para(&c->doc,
                    "First critical speed: the peak of the nonlinear sweep's 1× component of the disk (Y1/C) over the "
                    "period-1 speeds. (Linearised critical speed): the peak of the 1× unbalance response |Y1|/C of "
                    "the model linearised at the static equilibrium at each speed (the same rotor, seal and bearing "
                    "coefficients at zero orbit), parabola-refined — an estimate, shown for comparison.",
                    8.5);
}

/* ---- issue 23: why the methods differ, per result (rbs/report_text.h) ---- */

static void why_coeffs(const rbs_method_result *mr, double at, rbs_report_why_item *it, int m)
{
    it->K[m] = it->k[m] = it->C[m] = it->wfr[m] = NAN;
    if (!mr || !mr->n_speeds || !isfinite(at))
        return;
    const rbs_speed_result *s = &mr->speeds[rbs_figkit_nearest_speed(mr, at)];
    it->K[m] = s->lin_seal[0];
    it->k[m] = s->lin_seal[1];
    it->C[m] = s->lin_seal[2];
    it->wfr[m] = s->lin_seal[5];
}

void rbs_report_text_why_gather(const rbs_results *r, rbs_report_why *out)
{
    memset(out, 0, sizeof *out);
    const rbs_method_result *mm[RBS_NMETHODS]; /* by id */
    for (int m = 0; m < RBS_NMETHODS; m++)
        mm[m] = rbs_results_method(r, m);
    out->both = mm[subj()] && mm[ref()];
    out->step = r->step;
    for (int i = 0; i < RBS_WHY_N; i++) {
        rbs_report_why_item *it = &out->item[i];
        it->at = NAN;
        double amp_at[RBS_NMETHODS];
        for (int m = 0; m < RBS_NMETHODS; m++) {
            const rbs_method_result *mr = mm[m];
            amp_at[m] = NAN;
            double v = NAN;
            const rbs_criteria_result *cr = mr && mr->criteria.given ? &mr->criteria : NULL;
            if (mr)
                switch (i) {
                case RBS_WHY_CRITICAL: v = mr->events[RBS_EV_CRITICAL].value; break;
                case RBS_WHY_LOSS:
                    v = mr->floquet.computed && isfinite(mr->floquet.ev.value) ? mr->floquet.ev.value
                                                                                : mr->events[RBS_EV_BIFURCATION].value;
                    break;
                case RBS_WHY_WHIRL: v = mr->events[RBS_EV_OIL_WHIRL].value; break;
                case RBS_WHY_LD_MCS:
                    v = cr && cr->evaluated[RBS_CRIT_STABILITY] ? cr->stability.ld_mcs : NAN;
                    break;
                default:
                    if (cr && cr->evaluated[RBS_CRIT_SEAL_AMPLITUDE]) {
                        v = cr->amplitude.seal_ratio;
                        amp_at[m] = cr->amplitude.seal_at;
                    }
                    break;
                }
            it->value[m] = v;
        }
        if (i == RBS_WHY_LD_MCS)
            it->at = r->operating.given ? r->operating.max : NAN;
        else if (i == RBS_WHY_AMPLITUDE) {
            const double vr = it->value[ref()], vs = it->value[subj()];
            const int big = !(vr >= vs) && isfinite(vs) ? subj() : ref(), small = big == subj() ? ref() : subj();
            it->at = isfinite(amp_at[big]) ? amp_at[big] : amp_at[small]; /* where the larger one is */
        } else {
            const double vr = it->value[ref()], vs = it->value[subj()];
            it->at = isfinite(vr) && isfinite(vs) ? fmin(vr, vs) : isfinite(vr) ? vr : vs;
        }
        for (int m = 0; m < RBS_NMETHODS; m++)
            why_coeffs(mm[m], it->at, it, m);
    }
}

/* relative difference of VP against traditional [%] */
static double why_rel(double vp, double tr)
{
    return tr != 0 ? 100.0 * (vp - tr) / fabs(tr) : NAN;
}

/* "the seal's whirl-frequency ratio k/(CΩ) at 628 rad/s is 0.306 with VP against 0.336 (k 12.3 against 13.9
 * kN/m, C 1.02 against 1.04 kN s/m)" */
static int why_wfr_text(char *b, size_t n, const rbs_report_why_item *it)
{
    return snprintf(b, n,
                    "the seal's whirl-frequency ratio k/(CΩ) at %.0f rad/s is %.3f with VP against %.3f traditional "
                    "(cross-coupled k %.4g against %.4g kN/m, damping C %.3g against %.3g kN s/m)",
                    it->at, it->wfr[subj()], it->wfr[ref()], it->k[subj()] / 1e3,
                    it->k[ref()] / 1e3, it->C[subj()] / 1e3, it->C[ref()] / 1e3);
}

int rbs_report_text_why_sentences(const rbs_report_why *w, int skip_agreeing_events, char *out, size_t len,
                                  int *n_agree)
{
    static const char *const NAME[RBS_WHY_N] = {"First critical speed", "Located loss of synchronous stability",
                                                "Oil-whirl onset", "Smallest log decrement at MCS",
                                                "Largest seal amplitude (minimum continuous to trip)"};
    int nd = 0, na = 0;
    size_t L = 0;
    if (len)
        out[0] = '\0';
    if (n_agree)
        *n_agree = 0;
    if (!w->both || !len)
        return 0;
    const int V = subj(), T = ref();
    for (int i = 0; i < RBS_WHY_N && L + 1 < len; i++) {
        const rbs_report_why_item *it = &w->item[i];
        const double v = it->value[V], t = it->value[T];
        const int event = i <= RBS_WHY_WHIRL;
        char s[900], drv[400];
        s[0] = drv[0] = '\0';
        const int coeffs = isfinite(it->wfr[V]) && isfinite(it->wfr[T]) && isfinite(it->K[V]) && isfinite(it->K[T]);
        if (!isfinite(v) && !isfinite(t)) {
            if (!event || skip_agreeing_events)
                continue;
            snprintf(s, sizeof s, "%s: the methods agree, neither finds one in its sweep.", NAME[i]);
            na++;
            const int wr = snprintf(out + L, len - L, "%s%s", L ? " " : "", s);
            if (wr < 0 || (size_t)wr >= len - L) {
                out[L] = '\0';
                break;
            }
            L += (size_t)wr;
            continue;
        }
        int differ;
        if (event)
            differ = isfinite(v) != isfinite(t) || fabs(v - t) >= 0.5 * w->step;
        else if (i == RBS_WHY_LD_MCS)
            differ = isfinite(v) != isfinite(t) || (fabs(v - t) > 0.005 && fabs(v - t) > 0.02 * fabs(t));
        else
            differ = isfinite(v) != isfinite(t) || fabs(v - t) > 0.02 * fabs(t);
        if (!differ) {
            if (event && skip_agreeing_events)
                continue;
            if (event)
                snprintf(s, sizeof s, "%s: the methods agree (VP %.0f, traditional %.0f rad/s, within half a speed "
                                      "step).", NAME[i], v, t);
            else if (i == RBS_WHY_LD_MCS)
                snprintf(s, sizeof s, "%s: the methods agree (VP %.3f, traditional %.3f).", NAME[i], v, t);
            else
                snprintf(s, sizeof s, "%s: the methods agree (VP %.3f, traditional %.3f, peak-to-peak over the "
                                      "diametral clearance; within 2 %%).", NAME[i], v, t);
            na++;
        } else {
            /* the value part */
            char val[300];
            if (isfinite(v) && isfinite(t)) {
                char rs[32];
                rbs_rt_fsigned(rs, sizeof rs, why_rel(v, t), 1);
                if (event)
                    snprintf(val, sizeof val, "VP %.0f, traditional %.0f rad/s (%s %%)", v, t, rs);
                else
                    snprintf(val, sizeof val, "VP %.3f, traditional %.3f (%s %%)", v, t, rs);
            } else
                snprintf(val, sizeof val, isfinite(v) ? "VP %.*f%s, the traditional model none in its sweep"
                                                      : "traditional %.*f%s, the VP model none in its sweep",
                         event ? 0 : 3, isfinite(v) ? v : t, event ? " rad/s" : "");
            /* the driver: its difference and whether it goes the way that explains the result (sign of the VP −
               traditional difference of the result, +1 higher with VP; one-sided events: the method that finds it
               reaches it, taken as "lower" for it) */
            int dres = isfinite(v) && isfinite(t) ? (v > t ? 1 : -1) : isfinite(v) ? -1 : 1;
            if (coeffs) {
                if (i == RBS_WHY_CRITICAL) {
                    const double dk = it->K[V] - it->K[T];
                    const int fits = (dk > 0) == (dres > 0) && dk != 0;
                    char rk[32];
                    rbs_rt_fsigned(rk, sizeof rk, why_rel(it->K[V], it->K[T]), 1);
                    snprintf(drv, sizeof drv,
                             "the seal's direct stiffness K at %.0f rad/s is %.4g kN/m with VP against %.4g "
                             "traditional (%s %%), %s",
                             it->at, it->K[V] / 1e3, it->K[T] / 1e3, rk,
                             fits ? (dk > 0 ? "a stiffer seal that raises the rotor's first mode"
                                            : "a softer seal that lowers the rotor's first mode")
                                  : (dk > 0 ? "which alone would raise it, so the direct stiffness does not explain "
                                              "the difference"
                                            : "which alone would lower it, so the direct stiffness does not explain "
                                              "the difference"));
                } else if (i == RBS_WHY_AMPLITUDE) {
                    const double dc = it->C[V] - it->C[T];
                    const int fits = (dc < 0) == (dres > 0) && dc != 0;
                    char rc[32];
                    rbs_rt_fsigned(rc, sizeof rc, why_rel(it->C[V], it->C[T]), 1);
                    snprintf(drv, sizeof drv,
                             "the seal's direct damping C at %.0f rad/s is %.4g kN s/m with VP against %.4g "
                             "traditional (%s %%), %s (direct stiffness K %.4g against %.4g kN/m)",
                             it->at, it->C[V] / 1e3, it->C[T] / 1e3, rc,
                             fits ? (dc < 0 ? "less damping, so the larger orbit" : "more damping, so the smaller orbit")
                                  : (dc < 0 ? "less damping, which alone would enlarge the orbit, so the damping does "
                                              "not explain the difference"
                                            : "more damping, which alone would shrink the orbit, so the damping does "
                                              "not explain the difference"),
                             it->K[V] / 1e3, it->K[T] / 1e3);
                } else {
                    /* a lower whirl-frequency ratio delays a loss of stability and the oil whirl (higher speed) and
                       raises δ */
                    const double df = it->wfr[V] - it->wfr[T];
                    const int fits = df != 0 && (df < 0) == (dres > 0);
                    char wt[400];
                    why_wfr_text(wt, sizeof wt, it);
                    snprintf(drv, sizeof drv, "%s: %s", wt,
                             fits ? (i == RBS_WHY_LD_MCS
                                         ? (df < 0 ? "less destabilising cross-coupling per unit of damping, so the "
                                                     "higher log decrement"
                                                   : "more destabilising cross-coupling per unit of damping, so the "
                                                     "lower log decrement")
                                         : (df < 0 ? "less destabilising cross-coupling per unit of damping, so it "
                                                     "comes later"
                                                   : "more destabilising cross-coupling per unit of damping, so it "
                                                     "comes earlier"))
                                  : (i == RBS_WHY_LD_MCS
                                         ? (df < 0 ? "that alone would raise the log decrement with VP, so the seal's "
                                                     "swirl does not explain the difference"
                                                   : "that alone would lower the log decrement with VP, so the seal's "
                                                     "swirl does not explain the difference")
                                         : (df < 0 ? "that alone would bring it later with VP, so the seal's swirl "
                                                     "does not explain the difference"
                                                   : "that alone would bring it earlier with VP, so the seal's swirl "
                                                     "does not explain the difference")));
                }
            }
            snprintf(s, sizeof s, "%s: %s — the methods differ%s%s.", NAME[i], val, drv[0] ? "; " : "", drv);
            nd++;
        }
        const int wr = snprintf(out + L, len - L, "%s%s", L ? " " : "", s);
        if (wr < 0 || (size_t)wr >= len - L) {
            out[L] = '\0';
            break;
        }
        L += (size_t)wr;
    }
    if (n_agree)
        *n_agree = na;
    return nd;
}

static void moved_sentence(rbs_report_ctx *c, int e, char *out, size_t len)
{
    double v = rbs_rt_ev(c, subj(), e), t = rbs_rt_ev(c, ref(), e);
    char a[32], b[32];
    rbs_rt_fnum(a, sizeof a, v, 0);
    rbs_rt_fnum(b, sizeof b, t, 0);
    if (!rbs_rt_method(c, subj()) || !rbs_rt_method(c, ref())) {
        snprintf(out, len, "%s: %s rad/s (one method only).", rbs_rt_event_name[e],
                 rbs_rt_method(c, subj()) ? a : b);
        return;
    }
    if (isfinite(v) && isfinite(t)) {
        double d = v - t, rel = t != 0 ? 100.0 * d / t : NAN;
        char rs[32];
        rbs_rt_fsigned(rs, sizeof rs, rel, 1);
        if (fabs(d) < 0.5 * c->r->step)
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — the methods agree to within half a speed "
                               "step (%g rad/s).",
                     rbs_rt_event_name[e], a, b, c->r->step);
        else if (fabs(d) <= c->r->step + 1e-9 && e != RBS_EV_CRITICAL && e != RBS_EV_STABILITY)
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — one speed step apart (%g rad/s), the "
                               "resolution of this sweep: a finer step is needed to tell whether it moved.",
                     rbs_rt_event_name[e], a, b, c->r->step);
        else
            snprintf(out, len, "%s: VP %s rad/s, traditional %s rad/s — the VP model moves it %s by %.0f rad/s "
                               "(%s %%).",
                     rbs_rt_event_name[e], a, b, d > 0 ? "up" : "down", fabs(d), rs);
    } else if (isfinite(v))
        snprintf(out, len, "%s: VP %s rad/s; the traditional model shows none in the swept range.", rbs_rt_event_name[e], a);
    else if (isfinite(t))
        snprintf(out, len, "%s: traditional %s rad/s; the VP model shows none in the swept range.", rbs_rt_event_name[e], b);
    else
        snprintf(out, len, "%s: neither model shows one in the swept range.", rbs_rt_event_name[e]);
}

/* "Why it matters": what the moved bifurcation and oil whirl mean for a design, events only one model
 * finds, agreement, and the linear threshold against the time-domain bifurcation. */
static void summary_why(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    subheading(c, "Why it matters");
    double bv = rbs_rt_ev(c, subj(), RBS_EV_BIFURCATION), bt = rbs_rt_ev(c, ref(), RBS_EV_BIFURCATION);
    double wv = rbs_rt_ev(c, subj(), RBS_EV_OIL_WHIRL), wt = rbs_rt_ev(c, ref(), RBS_EV_OIL_WHIRL);
    /* issue 23: words from the data — the whirl named by the journal line the oil-whirl event found, and
     * whether the seal model moves the events here */
    int moved = 0;
    for (int e = 0; e < RBS_NEVENTS; e++) {
        double v = rbs_rt_ev(c, subj(), e), t = rbs_rt_ev(c, ref(), e);
        if (isfinite(v) != isfinite(t) || (isfinite(v) && fabs(v - t) >= 0.5 * r->step))
            moved = 1;
    }
    const int both = rbs_rt_method(c, subj()) && rbs_rt_method(c, ref());
    {
        char lines[256] = "";
        int n_half = 0, n_lines = 0;
        for (int k = 0; k < rbs_figkit_nmethods(); k++) {
            const int m = rbs_figkit_report_id(k); /* report order: VP first */
            const rbs_method_result *mr = rbs_rt_method(c, m);
            if (!mr || !isfinite(rbs_rt_ev(c, m, RBS_EV_OIL_WHIRL)) || !isfinite(mr->whirl_line_order))
                continue;
            const double o = mr->whirl_line_order;
            n_lines++;
            n_half += o >= RBS_WHIRL_BAND_LO && o <= RBS_WHIRL_BAND_HI;
            const size_t L = strlen(lines);
            snprintf(lines + L, sizeof lines - L, "%s%.2f× with %s", L ? " and " : "", o, k ? "traditional" : "VP");
        }
        const char *kind = n_lines == 0 ? ""
                           : n_half == n_lines ? ": half-frequency whirl (0.40–0.60×)"
                           : n_half == 0 ? ": sub-synchronous, not at half speed (outside 0.40–0.60×)"
                                         : ": at half speed (0.40–0.60×) with one model only";
        char lead[768];
        snprintf(lead, sizeof lead,
                 "The bifurcation point ends the speed range with a synchronous, period-1 orbit: above it the rotor "
                 "whirls sub-synchronously. The oil-film instability marks the onset of a large journal whirl that "
                 "limits continuous operation%s%s%s. %s",
                 n_lines ? "; the journal's dominant line there is at " : "", lines, kind,
                 !both ? "The seal's stiffness, damping and swirl (τ) feed the rotor's first mode, so the seal model "
                         "can move both."
                 : moved ? "The seal model moves the events here, because the seal's stiffness, damping and swirl "
                           "(τ) feed the rotor's first mode."
                         : "The seal's stiffness, damping and swirl (τ) feed the rotor's first mode, so the seal model "
                           "could move both; here it does not (below).");
        rbs_pdfdoc_para(&c->doc, lead, 9.5);
    }
    if (moved && both && r->operating.given) { /* why the methods differ: the seal's swirl over the range */
        unsigned nv = 0, nt = 0;
        const double fv = rbs_analysis_seal_wfr_mean(rbs_rt_method(c, subj()), r->operating.min, r->operating.max, &nv),
                     ft = rbs_analysis_seal_wfr_mean(rbs_rt_method(c, ref()), r->operating.min, r->operating.max, &nt);
        if (isfinite(fv) && isfinite(ft)) {
            snprintf(b, sizeof b,
                     "Why they differ: over the operating range (minimum to maximum continuous speed) the seal's "
                     "whirl-frequency ratio k/(CΩ) — the swirl τ of this seal model — averages %.3f with VP against "
                     "%.3f with the traditional constant (%u and %u speeds): %s.",
                     fv, ft, nv, nt,
                     fabs(fv - ft) < 0.005 ? "nearly the same, so the difference comes from the seal's stiffness and "
                                             "damping rather than its swirl"
                     : fv < ft ? "the VP table's lower swirl gives less destabilising cross-coupled stiffness per unit "
                                 "of damping"
                               : "the VP table's higher swirl gives more destabilising cross-coupled stiffness per unit "
                                 "of damping");
            rbs_pdfdoc_para(&c->doc, b, 9.5);
        }
    }
    if (both) { /* issue 23: every result the methods are compared on, with the seal quantity that drives it */
        rbs_report_why w;
        char wb[4096];
        rbs_report_text_why_gather(r, &w);
        int na = 0;
        const int nd = rbs_report_text_why_sentences(&w, !moved, wb, sizeof wb, &na);
        if (nd + na > 0)
            rbs_pdfdoc_para_lead(&c->doc, nd ? "Result by result:" : "Result by result, the methods agree:", wb, 9.5,
                                 0);
    }
    if (isfinite(bv) && isfinite(bt) && fabs(bv - bt) > r->step + 1e-9) {
        snprintf(b, sizeof b,
                 "Designed with the constant-coefficient model, the period-1 range would be taken to end at %.0f "
                 "rad/s instead of %.0f rad/s: the traditional model %s the margin to the bifurcation by %.0f rad/s.",
                 bt, bv, bv > bt ? "understates (is conservative about)" : "overstates", fabs(bv - bt));
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
    if (isfinite(wv) && isfinite(wt) && fabs(wv - wt) > r->step + 1e-9) {
        snprintf(b, sizeof b,
                 "For oil whirl the traditional model predicts %.0f rad/s against %.0f rad/s with VP: it %s the "
                 "speed range below the onset of the large journal whirl by %.0f rad/s (%.1f %%). "
                 "That range is not free of whirl: above the bifurcation point the rotor already whirls "
                 "sub-synchronously.",
                 wt, wv, wv > wt ? "understates" : "overstates", fabs(wv - wt), 100.0 * fabs(wv - wt) / wt);
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
    for (int e = RBS_EV_BIFURCATION; e <= RBS_EV_OIL_WHIRL; e++) {
        double v = rbs_rt_ev(c, subj(), e), t = rbs_rt_ev(c, ref(), e);
        if (!rbs_rt_method(c, subj()) || !rbs_rt_method(c, ref()) || isfinite(v) == isfinite(t))
            continue;
        snprintf(b, sizeof b,
                 isfinite(v) ? "The VP model finds the %s at %.0f rad/s where the traditional model finds none in the "
                               "swept range: a design checked with the constant-coefficient model alone would miss it."
                             : "The traditional model finds the %s at %.0f rad/s where the VP model finds none in the "
                               "swept range: the constant-coefficient model is conservative here.",
                 rbs_rt_event_lower[e], isfinite(v) ? v : t);
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
    {
        if (!moved && both) {
            snprintf(b, sizeof b,
                     "Here the two seal models agree on every event to within half a speed step (%g rad/s)%s.", r->step,
                     verdicts_differ(c)
                         ? ", yet their design-review verdicts differ: the criteria judge margins (log decrement, "
                           "separation, amplitude) that change although the events do not (see the verdict page)"
                     : rbs_model_seal_shaft_class(r->seal_shaft_ratio) == RBS_SEAL_WEAK
                         ? ": the seal is too weak against the shaft for its model to matter (see the stiffness ratio below)"
                         : "");
            rbs_pdfdoc_para(&c->doc, b, 9.5);
        }
    }
    double lv = rbs_rt_ev(c, subj(), RBS_EV_STABILITY), lt = rbs_rt_ev(c, ref(), RBS_EV_STABILITY);
    if (isfinite(lv) || isfinite(lt)) {
        char a1[32], a2[32];
        rbs_rt_fnum(a1, sizeof a1, lv, 0);
        rbs_rt_fnum(a2, sizeof a2, lt, 0);
        snprintf(b, sizeof b,
                 "The models linearised at the static equilibrium lose stability at %s rad/s (VP) and %s rad/s "
                 "(traditional). That is a linear estimate: the unbalance-forced rotor has no static equilibrium "
                 "to lose, it runs on a synchronous orbit, and the time-domain bifurcation is where that orbit "
                 "loses its stability. A bifurcation near the linear threshold means the small synchronous orbit "
                 "loses stability as the linearised model predicts; one far from it points at an "
                 "amplitude-dependent (nonlinear) mechanism.",
                 a1, a2);
        /* issue 23: conclude the comparison with this variant's numbers (near: within 10 % of the threshold) */
        size_t L = strlen(b);
        for (int k = 0; k < rbs_figkit_nmethods() && L < sizeof b; k++) {
            const int m = rbs_figkit_report_id(k); /* report order: VP first */
            const double lin = rbs_rt_ev(c, m, RBS_EV_STABILITY), bif = rbs_rt_ev(c, m, RBS_EV_BIFURCATION);
            if (!rbs_rt_method(c, m) || !isfinite(lin) || !(lin > 0))
                continue;
            int w;
            if (isfinite(bif)) {
                const double d = bif - lin, rel = fabs(d) / lin;
                w = snprintf(b + L, sizeof b - L,
                             " %s: the bifurcation (%.0f rad/s) lies %.0f rad/s (%.0f %%) %s the linear threshold, %s.",
                             k ? "Traditional" : "VP", bif, fabs(d), 100.0 * rel, d >= 0 ? "above" : "below",
                             rel <= 0.10 ? "near it (within 10 %): the linear mechanism" : "far from it (more than 10 %): "
                                                                                          "a nonlinear mechanism");
            } else
                w = snprintf(b + L, sizeof b - L, " %s: no bifurcation in the swept range, so the comparison is open.",
                             k ? "Traditional" : "VP");
            if (w < 0)
                break;
            L += (size_t)w;
        }
        rbs_pdfdoc_para(&c->doc, b, 9.5);
    }
}

/* The seal-to-shaft stiffness ratio with its reading. */
static void summary_stiffness(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    rbs_pdfdoc_gap(&c->doc, 4);
    subheading(c, "Seal-to-shaft stiffness ratio");
    double q = r->seal_shaft_ratio;
    const int cls = rbs_model_seal_shaft_class(q); /* core's reading */
    if (cls != RBS_SEAL_UNKNOWN) {
        const char *verdict = cls == RBS_SEAL_WEAK ? "the seal force is only a small part of the shaft's restoring force, so the VP "
                                         "and traditional models are expected to nearly coincide"
                              : cls == RBS_SEAL_SECOND_ORDER ? "the seal is a noticeable, second-order part of the dynamics"
                                        : "the seal is a first-order part of the dynamics, so the choice of seal model "
                                          "matters";
        snprintf(b, sizeof b,
                 "K0 (traditional, ε = 0, mid-sweep speed) / (k1 + k2) = %.3g (%.1f %%): %s%s.", q, 100 * q, verdict,
                 cls == RBS_SEAL_WEAK && verdicts_differ(c) ? "; here the design-review verdicts differ nevertheless (see the "
                                                  "verdict page)"
                                                : "");
    } else
        snprintf(b, sizeof b, "not recorded in the results.");
    rbs_pdfdoc_para(&c->doc, b, 9.5);
}

/* Absent events with their reasons, a single method, stand-in samples, the paper reference. */
static void summary_notes(rbs_report_ctx *c)
{
    const rbs_results *r = c->r;
    char b[2048];
    /* absent events */
    int any = 0;
    for (int m = 0; m < rbs_figkit_nmethods(); m++) {
        int method = rbs_figkit_report_id(m); /* report order: VP first */
        const rbs_method_result *mr = rbs_rt_method(c, method);
        if (!mr)
            continue;
        for (int e = 0; e < RBS_NEVENTS; e++)
            if (!isfinite(mr->events[e].value)) {
                if (!any) {
                    rbs_pdfdoc_gap(&c->doc, 4);
                    subheading(c, "Absent events");
                }
                any = 1;
                snprintf(b, sizeof b, "%s, %s method: %s.", rbs_rt_event_name[e], rbs_figkit_method_label(method),
                         mr->events[e].reason[0] ? mr->events[e].reason : "not found in the swept range");
                rbs_pdfdoc_para_lead(&c->doc, "•", b, 9.5, 0);
            }
    }
    if (!rbs_rt_method(c, subj()) || !rbs_rt_method(c, ref())) {
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_para(&c->doc, rbs_rt_method(c, subj()) ? "Only the VP method was run; the comparison columns are empty."
                                    : "Only the traditional method was run; the comparison columns are empty.",
             9.5);
    }
    if (r->samples_stand_in) {
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_para_lead(&c->doc, "Stand-in samples:",
                  "the VP results rest on a stand-in samples table, not on CFD (its provenance is on the title page "
                  "and in the samples section). Replace it with CFD results in the same columns before drawing "
                  "design conclusions from the VP column.",
                  9.5, 0);
    }
    if (rbs_fig_events_paper_variant(c->r)) {
        rbs_pdfdoc_gap(&c->doc, 4);
        rbs_pdfdoc_para_lead(&c->doc, "Paper reference:",
                  "the paper's Table 2 gives VP 300 / 880 / 1400 rad/s and traditional 300 / 710 / 1360 rad/s for the "
                  "critical speed, bifurcation point and oil-film instability. Its rotor and bearing data are not "
                  "published, so the numbers here come from engineering choices and are not expected to match.",
                  9.5, 0);
    }
}

/* One line that repeats the verdict page's decision (so the summary cannot read otherwise). */
static void summary_verdict_line(rbs_report_ctx *c)
{
    const rbs_method_result *v = rbs_rt_method(c, subj()), *t = rbs_rt_method(c, ref());
    int gv = v && v->criteria.given, gt = t && t->criteria.given;
    char b[600];
    /* the verdict is stated once (issue 23): with the design-review verdict section in the template, the
       summary points to it */
    int has_verdict = 0;
    for (size_t i = 0; i < c->t->n; i++)
        has_verdict |= c->t->items[i].type == RBS_TMPL_SECTION && c->t->items[i].section == RBS_SEC_VERDICT;
    if (has_verdict && (gv || gt)) {
        rbs_pdfdoc_para_lead(&c->doc, "Verdict:", "stated on the design-review verdict page (after the title page).",
                             9.5, 0);
        rbs_pdfdoc_gap(&c->doc, 2);
        return;
    }
    if (!gv && !gt)
        snprintf(b, sizeof b, "none given — %s.", c->r->verdict_reason[0] ? c->r->verdict_reason : "no verdict in the results");
    else if (gv && gt)
        snprintf(b, sizeof b, "VP %s, traditional %s: the seal model %s the decision (design-review verdict page).",
                 v->criteria.pass ? "PASS" : "FAIL", t->criteria.pass ? "PASS" : "FAIL",
                 v->criteria.pass != t->criteria.pass ? "changes" : "does not change");
    else
        snprintf(b, sizeof b, "%s %s (one method only; design-review verdict page).", gv ? "VP" : "traditional",
                 (gv ? v : t)->criteria.pass ? "PASS" : "FAIL");
    rbs_pdfdoc_para_lead(&c->doc, "Verdict:", b, 9.5, 0);
    rbs_pdfdoc_gap(&c->doc, 2);
}

void rbs_rt_sec_summary(rbs_report_ctx *c)
{
    summary_verdict_line(c);
    char b[2048];
    /* how many speeds produced results; too few: no events, no comparison (rbs_warnings_conclusive) */
    int conclusive = rbs_warnings_conclusive(c->r, b, sizeof b, NULL, NULL);
    rbs_pdfdoc_para(&c->doc, b, 9.5);
    if (!conclusive) {
        summary_notes(c);
        return;
    }
    event_table(c);
    /* what moved */
    subheading(c, "What moved");
    for (int e = 0; e < RBS_NEVENTS; e++) {
        moved_sentence(c, e, b, sizeof b);
        rbs_pdfdoc_para_lead(&c->doc, "•", b, 9.5, 0);
    }
    const rbs_method_result *v = rbs_rt_method(c, subj()), *t = rbs_rt_method(c, ref());
    if (v && t && v->annotated && t->annotated && (v->n_windows || t->n_windows)) {
        char a[64], d[64];
        windows_cell(a, sizeof a, v->windows, v->n_windows);
        windows_cell(d, sizeof d, t->windows, t->n_windows);
        snprintf(b, sizeof b, "Periodic windows inside the whirl [rad/s]: VP %s, traditional %s%s.", a, d,
                 !v->n_windows ? " — only the traditional model shows one"
                 : !t->n_windows ? " — only the VP model shows one"
                                 : "");
        rbs_pdfdoc_para_lead(&c->doc, "•", b, 9.5, 0);
    }
    rbs_pdfdoc_gap(&c->doc, 4);
    summary_why(c);
    summary_stiffness(c);
    summary_notes(c);
}

/* The motion name of the grid speed v of mr ("" when not on the grid). */
static const char *motion_at(const rbs_method_result *mr, double v)
{
    for (size_t i = 0; i < mr->n_speeds; i++)
        if (mr->speeds[i].speed == v)
            return rbs_motion_name(mr->speeds[i].motion);
    return "";
}

/* Periodic windows inside the whirl: the rule once, then per method each window with its evidence. */
static void sec_windows(rbs_report_ctx *c)
{
    const rbs_method_result *v = rbs_rt_method(c, subj()), *t = rbs_rt_method(c, ref());
    if (!(v && v->annotated) && !(t && t->annotated))
        return;
    subheading(c, "Periodic windows inside the whirl");
    rbs_pdfdoc_para_lead(&c->doc, "Rule:",
                         "a run of one or more grid speeds classified period-n (n ≥ 2) or period-1, with a "
                         "quasi-periodic or chaotic grid speed right below and right above it (doc/method.md §5).",
                         9, 0);
    const int conclusive = rbs_warnings_conclusive(c->r, NULL, 0, NULL, NULL);
    char b[1600];
    for (int m = 0; m < rbs_figkit_nmethods(); m++) {
        const int method = rbs_figkit_report_id(m); /* report order: VP first */
        const rbs_method_result *mr = rbs_rt_method(c, method);
        if (!mr || !mr->annotated)
            continue;
        size_t L = 0;
        b[0] = '\0';
        if (!conclusive)
            L += (size_t)snprintf(b, sizeof b, "not stated: too few speeds produced results for a conclusion.");
        else if (!mr->n_windows)
            L += (size_t)snprintf(b, sizeof b, "none: no periodic run lies between quasi-periodic or chaotic grid "
                                               "speeds.");
        for (size_t k = 0; conclusive && k < mr->n_windows && L < sizeof b; k++) {
            const rbs_periodic_window *w = &mr->windows[k];
            char range[64], per[32], line[96] = "";
            if (w->stop > w->start)
                snprintf(range, sizeof range, "%g–%g rad/s (%u speeds)", w->start, w->stop, w->n_speeds);
            else
                snprintf(range, sizeof range, "%g rad/s (1 speed)", w->start);
            if (w->period_max > w->period)
                snprintf(per, sizeof per, "period-%d to period-%d", w->period, w->period_max);
            else
                snprintf(per, sizeof per, w->period == 1 ? "period-1 re-entry" : "period-%d", w->period);
            if (isfinite(w->line_order))
                snprintf(line, sizeof line, "; strongest journal Y2 line %.3g c at %.3f×", w->line_amp, w->line_order);
            char rm[16];
            L += (size_t)snprintf(b + L, sizeof b - L,
                                  "%s%s, %s: %u distinct Poincaré point%s, |P(k+n) − P(k)| ≤ %s C; %s at %g rad/s "
                                  "(spread %.3g C) and %s at %g rad/s (%.3g C)%s.",
                                  k ? " " : "", range, per, w->distinct, w->distinct == 1 ? "" : "s",
                                  rbs_rt_e_text(rm, sizeof rm, w->return_max, 2),
                                  motion_at(mr, w->below), w->below, w->spread_below, motion_at(mr, w->above),
                                  w->above, w->spread_above, line);
        }
        char lead[32];
        snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
        rbs_pdfdoc_para_lead(&c->doc, lead, b, 9, 10);
    }
    rbs_pdfdoc_gap(&c->doc, 3);
}

void rbs_rt_sec_events(rbs_report_ctx *c)
{
    char b[1200];
    for (int e = 0; e < RBS_NEVENTS; e++) {
        subheading(c, rbs_rt_event_name[e]);
        const rbs_method_result *v = rbs_rt_method(c, subj()), *t = rbs_rt_method(c, ref());
        const char *rv = v ? v->events[e].rule : "", *rt = t ? t->events[e].rule : "";
        if (v && t && strcmp(rv, rt)) {
            rbs_pdfdoc_para_lead(&c->doc, "Rule (VP):", rv[0] ? rv : "(not recorded)", 9, 0);
            rbs_pdfdoc_para_lead(&c->doc, "Rule (traditional):", rt[0] ? rt : "(not recorded)", 9, 0);
        } else
            rbs_pdfdoc_para_lead(&c->doc, "Rule:", (v ? rv : rt)[0] ? (v ? rv : rt) : "(not recorded)", 9, 0);
        for (int m = 0; m < rbs_figkit_nmethods(); m++) {
            int method = rbs_figkit_report_id(m); /* report order: VP first */
            const rbs_method_result *mr = rbs_rt_method(c, method);
            if (!mr)
                continue;
            char val[32];
            rbs_rt_fnum(val, sizeof val, mr->events[e].value, 1);
            if (isfinite(mr->events[e].value))
                snprintf(b, sizeof b, "%s rad/s. Evidence: %s", val,
                         mr->events[e].evidence[0] ? mr->events[e].evidence : "(not recorded)");
            else
                snprintf(b, sizeof b, "absent: %s. %s", mr->events[e].reason[0] ? mr->events[e].reason : "not found",
                         mr->events[e].evidence);
            char lead[32];
            snprintf(lead, sizeof lead, "%s:", rbs_figkit_method_label(method));
            rbs_pdfdoc_para_lead(&c->doc, lead, b, 9, 10);
        }
        rbs_pdfdoc_gap(&c->doc, 3);
    }
    sec_windows(c);
}

void rbs_rt_sec_regressions(rbs_report_ctx *c)
{
    const rbs_compare *cmp = c->x ? c->x->compare : NULL;
    char b[3200];
    if (!cmp && c->x && c->x->baseline_error) {
        snprintf(b, sizeof b, "The baseline %s could not be read (%s), so nothing was compared; rbsreport run "
                              "lists it as a warning and exits 2 for it.",
                 c->x->baseline_label ? c->x->baseline_label : "given", c->x->baseline_error);
        rbs_pdfdoc_para(&c->doc, b, 9.5);
        rbs_pdfdoc_check(&c->doc, "the regressions section");
        return;
    }
    if (!cmp) {
        rbs_pdfdoc_para(&c->doc, "No baseline comparison was supplied, so nothing is flagged here (compare a run against a baseline "
             "with rbsreport run --baseline DIR or rbsreport compare CUR.json BASE.json).",
             9.5);
        rbs_pdfdoc_check(&c->doc, "the regressions section");
        return;
    }
    snprintf(b, sizeof b, "%s; an event counts as moved when it shifts by more than %g rad/s, appears or disappears.",
             c->x->baseline_label ? c->x->baseline_label : "baseline results", cmp->max_shift);
    rbs_pdfdoc_para_lead(&c->doc, "Baseline:", b, 9.5, 0);
    if (cmp->ini_changed || cmp->samples_changed || cmp->version_changed || cmp->settings_changed || cmp->n_keys) {
        snprintf(b, sizeof b, "%s%s%s%s%s%s%s", cmp->ini_changed ? "variant file changed; " : "",
                 cmp->samples_changed ? "samples file changed; " : "",
                 cmp->version_changed ? "tool version changed; " : "",
                 cmp->settings_changed ? "sweep settings changed: " : "", cmp->settings_changed ? cmp->settings_note : "",
                 cmp->n_keys ? (cmp->settings_changed ? "; keys changed: " : "keys changed: ") : "",
                 cmp->n_keys ? cmp->keys_note : ""); /* issue 23: the keys named */
        rbs_pdfdoc_para_lead(&c->doc, "Inputs:", b, 9.5, 0);
    }
    snprintf(b, sizeof b, "%zu regression%s.", cmp->n_regressions, cmp->n_regressions == 1 ? "" : "s");
    rbs_pdfdoc_para_lead(&c->doc, "Result:", b, 9.5, 0);
    rbs_pdfdoc_gap(&c->doc, 4);
    rbs_pdfdoc_table t = {.ncol = 6, .size = 8.5};
    static const char *const H[6] = {"method / event", "now", "baseline", "change", "status", ""};
    for (int k = 0; k < 6; k++) {
        t.head[k] = H[k];
        t.right[k] = k >= 1 && k <= 3;
    }
    t.w[0] = 180;
    t.w[1] = t.w[2] = t.w[3] = 62;
    t.w[4] = 115;
    t.w[5] = RBS_REPORT_TEXT_W - 180 - 3 * 62 - 115;
    rbs_rt_table_begin(c, &t, "Events now and in the baseline [rad/s]; regressions first.");
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < cmp->n_rows; i++) {
            const rbs_compare_event *e = &cmp->rows[i];
            if ((pass == 0) != (e->regression != 0))
                continue;
            char name[96], a[32], bb[32], d[32];
            snprintf(name, sizeof name, "%s: %s", rbs_figkit_method_label(e->method),
                     e->event < RBS_NEVENTS ? rbs_rt_event_lower[e->event] : "synchronous stability loss (Floquet)");
            rbs_rt_fnum(a, sizeof a, e->current, 1);
            rbs_rt_fnum(bb, sizeof bb, e->baseline, 1);
            rbs_rt_fsigned(d, sizeof d, e->change, 1);
            const char *cells[6] = {name, a, bb, d, rbs_compare_status_name(e->status), e->regression ? "REGRESSION" : ""};
            rbs_pdfdoc_table_row(&c->doc, &t, cells);
        }
    rbs_pdfdoc_table_end(&c->doc);
    if (cmp->n_motion) {
        subheading(c, "Motion type changes (regressions)");
        for (size_t i = 0; i < cmp->n_motion && i < 60; i++) {
            const rbs_compare_motion *mo = &cmp->motion[i];
            snprintf(b, sizeof b, "%s at %.0f rad/s: %s (baseline %s)", rbs_figkit_method_label(mo->method), mo->speed,
                     rbs_motion_name(mo->current), rbs_motion_name(mo->baseline));
            rbs_pdfdoc_para_lead(&c->doc, "•", b, 9, 0);
        }
        if (cmp->n_motion > 60) {
            snprintf(b, sizeof b, "… and %zu more.", cmp->n_motion - 60);
            rbs_pdfdoc_para(&c->doc, b, 9);
        }
    }
    /* issue 23: each kind of window note under its own heading */
    for (int kind = 0; kind < RBS_CMP_NWINDOW_KINDS; kind++) {
        int headed = 0;
        for (size_t i = 0; i < cmp->n_window && i < sizeof cmp->window_note / sizeof cmp->window_note[0]; i++) {
            if (cmp->window_kind[i] != kind)
                continue;
            if (!headed++) {
                snprintf(b, sizeof b, "%s (regressions)", rbs_compare_window_heading(kind));
                subheading(c, b);
            }
            rbs_pdfdoc_para_lead(&c->doc, "•", cmp->window_note[i], 9, 0);
        }
    }
}
