/* figdata.c — the data behind each exported figure as CSV text, and the 8-coefficient bearing and seal
 * tables (rbs/figdata.h; issue 23, `rbsreport figures --data`).
 *
 * Method: each table reads the same stored numbers its figure draws (src/render/fig_*.c): Poincaré points,
 * amplitudes and 1× components, the amplitude and full spectra (wide: one row per speed, one column per
 * order, the orders the figure draws), time histories, RBF samples, linear modes, events, the linear
 * unbalance response, the linearised coefficients, the dominant sub-synchronous lines
 * (rbs_analysis_subsync_line, rbs_analysis_full_whirl: the whirl figure's rule) and the Floquet multipliers.
 * Numbers are printed with 10 significant digits ("%.10g"), NaN as an empty field. The seal's 2×2 matrices
 * are the isotropic Muszynska form of the stored coefficients (doc/method.md §3; F = −K q − C q̇ with
 * K = [[K, k], [−k, K]], C = [[C, c], [−c, C]]); the bearings' are the stored central-difference matrices of
 * Capone's film (row-major xx, xy, yx, yy). References: doc/method.md §6.1; doc/method.md §3, §5. */
#include "rbs/figdata.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/sim.h"
#include "rbs/sweep.h"

const char *const RBS_FIGDATA_ELEMENTS[3] = {"seal", "bearing2", "bearing3"};

static void num(rbs_buf *b, double v, int comma)
{
    if (comma)
        rbs_buf_append(b, ",", 1);
    if (isfinite(v))
        rbs_buf_printf(b, "%.10g", v);
}

/* n values of v, each after a comma (one table row's run of columns) */
static void nums(rbs_buf *b, const double *v, int n)
{
    for (int q = 0; q < n; q++)
        num(b, v[q], 1);
}

static void eol(rbs_buf *b) { rbs_buf_append(b, "\n", 1); }

static const rbs_method_result *method_of(const rbs_results *r, int m) { return rbs_results_method(r, m); }

/* the methods a table covers (method, or every method for method < 0): in report order (VP first), as the
 * figures' legends */
static int methods_list(int method, int out[RBS_NMETHODS])
{
    if (method >= 0) {
        out[0] = method;
        return 1;
    }
    return (int)rbs_method_ids_ranked(out, RBS_NMETHODS);
}

/* wide spectrum rows: bins lo..hi (inclusive) of one speed's array, header orders (j - mid)·step */
static void spectrum_header(rbs_buf *b, const char *lead, long lo, long hi, long mid, double step)
{
    rbs_buf_printf(b, "%s", lead);
    for (long j = lo; j <= hi; j++)
        rbs_buf_printf(b, ",%.6g", (double)(j - mid) * step);
    eol(b);
}

static int table_spectra(const rbs_results *r, int table, int method, int coord, rbs_buf *b, rbs_error *err)
{
    const double step = r->spectrum_order_step;
    if (!(step > 0))
        return rbs_error_set(err, RBS_EINVAL, "figure data: no spectrum order step in the results");
    const int full = table == RBS_FIGDATA_FULL_CASCADE, both = table == RBS_FIGDATA_SPECTRUM_MAP;
    /* the orders the figure draws: 0..min(3, stored) or -2.5..2.5 */
    size_t nb = 0;
    int ms[RBS_NMETHODS];
    const int nm = methods_list(both ? -1 : method, ms);
    for (int k = 0; k < nm; k++) {
        const rbs_method_result *m = method_of(r, ms[k]);
        for (size_t i = 0; m && i < m->n_speeds; i++)
            if (m->speeds[i].n_spectrum > nb)
                nb = m->speeds[i].n_spectrum;
    }
    if (nb < 2)
        return rbs_error_set(err, RBS_EINVAL, "figure data: the results have no spectra");
    const long mid = full ? (long)nb - 1 : 0;
    long lo, hi;
    if (full) {
        const long half = (long)floor(2.5 / step + 1e-9);
        lo = mid - (half < mid ? half : mid);
        hi = mid + (half < mid ? half : mid);
    } else {
        lo = 0;
        hi = (long)nb - 1;
        while (hi > 0 && (double)hi * step > 3.0 + 1e-9)
            hi--;
    }
    spectrum_header(b, both ? "method,speed" : "speed", lo, hi, mid, step);
    for (int k = 0; k < nm; k++) {
        const rbs_method_result *m = method_of(r, ms[k]);
        if (!m)
            continue;
        for (const rbs_speed_result *s = rbs_analysis_next_speed(m, -INFINITY); s;
             s = rbs_analysis_next_speed(m, s->speed)) { /* ascending speed */
            const double *sp = full ? (coord ? s->fullspec_journal : s->fullspec_disk)
                                    : (coord ? s->spectrum_y2 : s->spectrum_y1);
            const size_t ns = full ? s->n_fullspec : s->n_spectrum;
            const long smid = full ? (long)s->n_spectrum - 1 : 0;
            if (!sp || !ns)
                continue;
            if (both)
                rbs_buf_printf(b, "%s,", rbs_method_name(ms[k]));
            num(b, s->speed, 0);
            for (long j = lo; j <= hi; j++) {
                const long q = smid + (j - mid);
                num(b, q >= 0 && q < (long)ns ? sp[q] : NAN, 1);
            }
            eol(b);
        }
    }
    return RBS_OK;
}

int rbs_figdata_csv(const rbs_results *r, int table, int method, int coord, size_t hist, rbs_buf *b, rbs_error *err)
{
    if (table < 0 || table >= RBS_FIGDATA_N)
        return rbs_error_set(err, RBS_EINVAL, "figure data: unknown table %d", table);
    if (method >= 0 && !method_of(r, method))
        return rbs_error_set(err, RBS_EINVAL, "figure data: method %d not in the results", method);
    int ms[RBS_NMETHODS];
    const int nm = methods_list(method, ms);
    switch (table) {
    case RBS_FIGDATA_CASCADE:
    case RBS_FIGDATA_FULL_CASCADE:
    case RBS_FIGDATA_SPECTRUM_MAP: return table_spectra(r, table, method, coord, b, err);
    case RBS_FIGDATA_SURFACES:
        rbs_buf_printf(b, "eps,rpm,v_z,z,tau\n");
        for (size_t i = 0; i < r->n_samples; i++) {
            for (int q = 0; q < 5; q++)
                num(b, r->samples[i * 5 + (size_t)q], q > 0);
            eol(b);
        }
        return RBS_OK;
    case RBS_FIGDATA_SPEED: {
        const rbs_method_result *m = method_of(r, method);
        if (!m || hist >= m->n_hist)
            return rbs_error_set(err, RBS_EINVAL, "figure data: no time history %zu", hist);
        const rbs_history *h = &m->hist[hist];
        rbs_buf_printf(b, "# speed %.10g rad/s; rev: time in revolutions of the run; displacements in clearances, "
                          "velocities d/d(Omega t)\nrev,x1,y1,x2,y2,dx1,dy1,dx2,dy2\n", h->speed);
        for (size_t j = 0; j < h->n; j++) {
            num(b, (double)h->rev0 + (double)j / (double)(h->spr ? h->spr : 1), 0);
            for (int q = 0; q < 8; q++)
                num(b, h->data[j * 8 + (size_t)q], 1);
            eol(b);
        }
        return RBS_OK;
    }
    case RBS_FIGDATA_SCHEMATIC: { /* issue 23: the parameters the rotor schematic draws, one row each */
        static const struct {
            const char *station, *quantity, *section, *key, *unit;
        } P[] = {
            {"journal 2", "mass", "rotor", "m2", "kg"},
            {"disk", "mass", "rotor", "m1", "kg"},
            {"journal 3", "mass", "rotor", "m3", "kg"},
            {"journal 2 - disk", "shaft stiffness", "rotor", "k1", "N/m"},
            {"disk - journal 3", "shaft stiffness", "rotor", "k2", "N/m"},
            {"journal 2", "damping to ground", "rotor", "d2", "N s/m"},
            {"disk", "damping to ground", "rotor", "d1", "N s/m"},
            {"journal 3", "damping to ground", "rotor", "d3", "N s/m"},
            {"disk", "unbalance eccentricity", "rotor", "e1", "m"},
            {"all", "gravity", "rotor", "g", "m/s^2"},
            {"journals 2 and 3", "bearing radius", "bearing", "radius", "m"},
            {"journals 2 and 3", "bearing length", "bearing", "length", "m"},
            {"journals 2 and 3", "bearing radial clearance", "bearing", "clearance", "m"},
            {"journals 2 and 3", "oil viscosity", "bearing", "viscosity", "Pa s"},
            {"disk", "seal radius", "seal", "radius", "m"},
            {"disk", "seal length", "seal", "length", "m"},
            {"disk", "seal radial clearance", "seal", "clearance", "m"},
        };
        rbs_buf_printf(b, "station,quantity,symbol,value,unit\n");
        for (size_t i = 0; i < sizeof P / sizeof P[0]; i++) {
            double v = NAN;
            for (size_t q = 0; q < r->n_params; q++)
                if (!strcmp(r->params[q].section, P[i].section) && !strcmp(r->params[q].key, P[i].key) &&
                    !r->params[q].text[0])
                    v = r->params[q].value;
            rbs_buf_printf(b, "%s,%s,[%s] %s", P[i].station, P[i].quantity, P[i].section, P[i].key);
            num(b, v, 1);
            rbs_buf_printf(b, ",%s", P[i].unit);
            eol(b);
        }
        return RBS_OK;
    }
    case RBS_FIGDATA_COEFF_TABLE: {
        const rbs_method_result *m = method_of(r, method);
        if (!m || !r->operating.given)
            return rbs_error_set(err, RBS_EINVAL, "figure data: no operating range");
        static const char *const PN[4] = {"min", "rated", "MCS", "trip"};
        const double pv[4] = {r->operating.min, r->operating.rated, r->operating.max, r->operating.trip};
        rbs_buf_printf(b, "# stiffness N/m, damping N s/m; linear between the swept speeds from_speed and to_speed\n"
                          "point,speed,element,from_speed,to_speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy\n");
        for (int p = 0; p < 4; p++)
            for (int e = 0; e < 3; e++) {
                double k[4], c[4], lo, hi;
                rbs_analysis_coeffs_at(m, pv[p], e, k, c, &lo, &hi);
                rbs_buf_printf(b, "%s", PN[p]);
                num(b, pv[p], 1);
                rbs_buf_printf(b, ",%s", RBS_FIGDATA_ELEMENTS[e]);
                num(b, lo, 1);
                num(b, hi, 1);
                nums(b, k, 4);
                nums(b, c, 4);
                eol(b);
            }
        return RBS_OK;
    }
    case RBS_FIGDATA_OPERATING: {
        const rbs_method_result *m = method_of(r, method);
        size_t hi[RBS_SWEEP_OP_SPEEDS];
        unsigned ro[RBS_SWEEP_OP_SPEEDS];
        const size_t no = m ? rbs_sweep_operating_histories(r, m, hi, ro) : 0;
        if (!no)
            return rbs_error_set(err, RBS_EINVAL, "figure data: no operating range or no history there");
        static const char *const RN[RBS_SWEEP_OP_SPEEDS] = {"min", "rated", "MCS", "trip", "orbit_margin"};
        rbs_buf_printf(b, "# displacements in clearances; rev: time in revolutions of the run\n"
                          "roles,speed,rev,x1,y1,x2,y2\n");
        for (size_t c = 0; c < no; c++) {
            const rbs_history *h = &m->hist[hi[c]];
            char roles[80] = "";
            for (int q = 0; q < RBS_SWEEP_OP_SPEEDS; q++)
                if (ro[c] & (1u << q)) {
                    const size_t L = strlen(roles);
                    snprintf(roles + L, sizeof roles - L, "%s%s", L ? "|" : "", RN[q]);
                }
            for (size_t j = 0; j < h->n; j++) {
                rbs_buf_printf(b, "%s", roles);
                num(b, h->speed, 1);
                num(b, (double)h->rev0 + (double)j / (double)(h->spr ? h->spr : 1), 1);
                for (int q = 0; q < 4; q++)
                    num(b, h->data[j * 8 + (size_t)q], 1);
                eol(b);
            }
        }
        return RBS_OK;
    }
    case RBS_FIGDATA_BIFURCATION:
        rbs_buf_printf(b, "method,branch,speed,k,x1,y1,x2,y2\n");
        break;
    case RBS_FIGDATA_AMPLITUDE:
        rbs_buf_printf(b, "method,speed,amp_x1,amp_y1,amp_x2,amp_y2,y1_1x,y2_1x\n");
        break;
    case RBS_FIGDATA_CAMPBELL:
        rbs_buf_printf(b, "method,speed,mode,wd,logdec,max_re\n");
        break;
    case RBS_FIGDATA_EVENTS:
        rbs_buf_printf(b, "method,event,speed\n");
        break;
    case RBS_FIGDATA_BODE:
        rbs_buf_printf(b, "method,speed,x1,y1,x2,y2,x3,y3,phase_x1,phase_y1,phase_x2,phase_y2,phase_x3,phase_y3\n");
        break;
    case RBS_FIGDATA_COEFFICIENTS:
        rbs_buf_printf(b, "method,speed,seal_K,seal_k,seal_C,seal_c,seal_M,seal_wfr,bearing2_kxx,bearing2_kxy,"
                          "bearing2_kyx,bearing2_kyy,bearing2_cxx,bearing2_cxy,bearing2_cyx,bearing2_cyy,bearing3_kxx,"
                          "bearing3_kxy,bearing3_kyx,bearing3_kyy,bearing3_cxx,bearing3_cxy,bearing3_cyx,bearing3_cyy\n");
        break;
    case RBS_FIGDATA_WHIRL:
        rbs_buf_printf(b, "method,speed,disk_order,disk_amp,journal_order,journal_amp,disk_full_order,"
                          "journal_full_order\n");
        break;
    case RBS_FIGDATA_FLOQUET:
        rbs_buf_printf(b, "method,speed,status,period,max_abs,crit_arg");
        for (int q = 1; q <= 12; q++)
            rbs_buf_printf(b, ",mu_re_%d", q);
        for (int q = 1; q <= 12; q++)
            rbs_buf_printf(b, ",mu_im_%d", q);
        eol(b);
        break;
    default: break;
    }
    for (int k = 0; k < nm; k++) {
        const rbs_method_result *m = method_of(r, ms[k]);
        if (!m)
            continue;
        const char *mn = rbs_method_name(ms[k]);
        if (table == RBS_FIGDATA_EVENTS) {
            for (int e = 0; e < RBS_NEVENTS; e++) {
                rbs_buf_printf(b, "%s,%s", mn, rbs_event_key(e));
                num(b, m->events[e].value, 1);
                eol(b);
            }
            if (m->floquet.computed) {
                rbs_buf_printf(b, "%s,%s", mn, rbs_event_key(RBS_EV_SYNC_LOSS));
                num(b, m->floquet.ev.value, 1);
                eol(b);
            }
            continue;
        }
        for (int br = 0; br < (table == RBS_FIGDATA_BIFURCATION ? 2 : 1); br++) {
            const rbs_speed_result *S = br ? m->coast : m->speeds;
            const size_t n = br ? m->n_coast : m->n_speeds;
            for (size_t i = 0; S && i < n; i++) {
                const rbs_speed_result *s = &S[i];
                switch (table) {
                case RBS_FIGDATA_BIFURCATION:
                    for (size_t p = 0; p < s->n_poincare; p++) {
                        rbs_buf_printf(b, "%s,%s", mn, br ? "coast-down" : "run-up");
                        num(b, s->speed, 1);
                        rbs_buf_printf(b, ",%zu", p);
                        for (int q = 0; q < 4; q++)
                            num(b, s->poincare[p * RBS_NPC + (size_t)q], 1);
                        eol(b);
                    }
                    break;
                case RBS_FIGDATA_AMPLITUDE:
                    rbs_buf_printf(b, "%s", mn);
                    num(b, s->speed, 1);
                    nums(b, s->amplitude, 4);
                    num(b, s->comp1x[0], 1);
                    num(b, s->comp1x[1], 1);
                    eol(b);
                    break;
                case RBS_FIGDATA_CAMPBELL: {
                    const rbs_modes *md = m->modes ? &m->modes[i] : NULL;
                    for (size_t j = 0; md && j < md->n && j < 6; j++) {
                        rbs_buf_printf(b, "%s", mn);
                        num(b, s->speed, 1);
                        rbs_buf_printf(b, ",%zu", j + 1);
                        num(b, md->wd[j], 1);
                        num(b, md->logdec[j], 1);
                        num(b, md->max_re, 1);
                        eol(b);
                    }
                    break;
                }
                case RBS_FIGDATA_BODE:
                    rbs_buf_printf(b, "%s", mn);
                    num(b, s->speed, 1);
                    nums(b, s->lin_amp, 6);
                    nums(b, s->lin_phase, 6);
                    eol(b);
                    break;
                case RBS_FIGDATA_COEFFICIENTS:
                    rbs_buf_printf(b, "%s", mn);
                    num(b, s->speed, 1);
                    nums(b, s->lin_seal, 6);
                    nums(b, s->lin_brg2_k, 4);
                    nums(b, s->lin_brg2_c, 4);
                    nums(b, s->lin_brg3_k, 4);
                    nums(b, s->lin_brg3_c, 4);
                    eol(b);
                    break;
                case RBS_FIGDATA_WHIRL: {
                    double a0, a1;
                    const double o0 = rbs_analysis_subsync_line(s, 0, r->spectrum_order_step, &a0),
                                 o1 = rbs_analysis_subsync_line(s, 1, r->spectrum_order_step, &a1);
                    rbs_buf_printf(b, "%s", mn);
                    num(b, s->speed, 1);
                    num(b, o0, 1);
                    num(b, a0, 1);
                    num(b, o1, 1);
                    num(b, a1, 1);
                    num(b, rbs_analysis_full_whirl(s, 0, r->spectrum_order_step, NULL), 1);
                    num(b, rbs_analysis_full_whirl(s, 1, r->spectrum_order_step, NULL), 1);
                    eol(b);
                    break;
                }
                case RBS_FIGDATA_FLOQUET:
                    if (!s->floquet_status)
                        break;
                    rbs_buf_printf(b, "%s", mn);
                    num(b, s->speed, 1);
                    rbs_buf_printf(b, ",%s,%u", s->floquet_status == RBS_FLOQ_OK ? "converged" : "failed", s->floquet_period);
                    num(b, s->floquet_max_abs, 1);
                    num(b, s->floquet_crit_arg, 1);
                    nums(b, s->floquet_mu_re, 12);
                    nums(b, s->floquet_mu_im, 12);
                    eol(b);
                    break;
                default: break;
                }
            }
        }
    }
    return RBS_OK;
}

int rbs_figdata_coeff_table(const rbs_results *r, int method, int element, rbs_buf *b, rbs_error *err)
{
    const rbs_method_result *m = method_of(r, method);
    if (!m)
        return rbs_error_set(err, RBS_EINVAL, "coefficient table: method %d not in the results", method);
    if (element < 0 || element > 2)
        return rbs_error_set(err, RBS_EINVAL, "coefficient table: element %d (0 seal, 1 bearing 2, 2 bearing 3)", element);
    rbs_buf_printf(b, "%s\n", RBS_FIGDATA_COEFF_HEADER);
    for (size_t i = 0; i < m->n_speeds; i++) {
        const rbs_speed_result *s = &m->speeds[i];
        double k[4], c[4];
        if (element == 0) {
            const double K = s->lin_seal[0], kc = s->lin_seal[1], C = s->lin_seal[2], cc = s->lin_seal[3];
            const double kk[4] = {K, kc, -kc, K}, ccm[4] = {C, cc, -cc, C};
            memcpy(k, kk, sizeof k);
            memcpy(c, ccm, sizeof c);
        } else {
            memcpy(k, element == 1 ? s->lin_brg2_k : s->lin_brg3_k, sizeof k);
            memcpy(c, element == 1 ? s->lin_brg2_c : s->lin_brg3_c, sizeof c);
        }
        int any = 0;
        for (int q = 0; q < 4; q++)
            any |= isfinite(k[q]) || isfinite(c[q]);
        if (!isfinite(s->speed) || !any)
            continue;
        num(b, s->speed, 0);
        nums(b, k, 4);
        nums(b, c, 4);
        eol(b);
    }
    return RBS_OK;
}
