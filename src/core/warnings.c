/* warnings.c — the warnings of a run read off its results (rbs/warnings.h): stand-in samples, VP
 * surface inputs clamped to the sampled box, contact, divergence, and period-1 speeds whose kept
 * Poincaré points have not settled (the transient may not have decayed); speeds classified transient
 * near the loss of synchronous stability and speeds where Newton found no period-1 orbit (Floquet).
 *
 * Method: one pass over each method's speeds; the Poincaré spread is analysis's (rbs_analysis_spread of
 * the disk's x1 and y1), flagged above 1e-6 clearance (far below RBS_BIF_SPREAD, the period-1 limit).
 * Numbers and strings only. References: rbs/analysis.h (motion classes, RBS_BIF_SPREAD). */
#include "rbs/warnings.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbs/analysis.h"
#include "rbs/model.h"
#include "rbs/sim.h"

/* Compact list of speeds "90, 160, 230 rad/s" (at most 24 shown). */
static void speed_list(char *b, size_t n, const double *v, size_t k)
{
    b[0] = '\0';
    for (size_t i = 0; i < k && i < 24; i++) {
        char s[32];
        snprintf(s, sizeof s, "%s%g", i ? ", " : "", v[i]);
        strncat(b, s, n - strlen(b) - 1);
    }
    if (k > 24) {
        char s[48];
        snprintf(s, sizeof s, " … (%zu in all)", k);
        strncat(b, s, n - strlen(b) - 1);
    }
    strncat(b, " rad/s", n - strlen(b) - 1);
}

/* Append one warning line to buf (lines separated by '\n'). */
static void add_line(char *buf, size_t len, size_t *count, const char *line)
{
    size_t used = strlen(buf);
    if (used + strlen(line) + 2 < len) {
        memcpy(buf + used, line, strlen(line));
        buf[used + strlen(line)] = '\n';
        buf[used + strlen(line) + 1] = '\0';
    }
    (*count)++;
}

/* Floquet analysis: speeds reclassified transient, and speeds where Newton found no orbit (sp: scratch
 * of 4096 speeds). */
static void floquet_warnings(const rbs_method_result *mr, const char *ml, char *buf, size_t len, size_t *count,
                             double *sp)
{
    char b[2048], lst[1200];
    size_t k = 0;
    for (size_t i = 0; i < mr->n_speeds; i++)
        if (mr->speeds[i].motion == RBS_MOTION_TRANSIENT && k < 4096)
            sp[k++] = mr->speeds[i].speed;
    if (k) {
        speed_list(lst, sizeof lst, sp, k);
        snprintf(b, sizeof b,
                 "%s: %zu speed%s classified transient, not period-n or quasi-periodic: the kept Poincaré spread is "
                 "still growing while the period-1 orbit's largest Floquet multiplier is within 1e-3 of the unit "
                 "circle (the motion there has not settled in the kept window): %s.",
                 ml, k, k == 1 ? "" : "s", lst);
        add_line(buf, len, count, b);
    }
    k = 0;
    for (size_t i = 0; i < mr->n_speeds; i++)
        if (mr->speeds[i].floquet_status == RBS_FLOQ_FAILED && k < 4096)
            sp[k++] = mr->speeds[i].speed;
    if (k) {
        speed_list(lst, sizeof lst, sp, k);
        snprintf(b, sizeof b,
                 "%s: Newton found no period-1 orbit at %zu speed%s (no Floquet multipliers there; the branch "
                 "restarts at the next period-1 speed): %s.",
                 ml, k, k == 1 ? "" : "s", lst);
        add_line(buf, len, count, b);
    }
}

size_t rbs_warnings_list(const rbs_results *r, char *buf, size_t len)
{
    size_t count = 0;
    if (!buf || len == 0)
        return 0;
    buf[0] = '\0';
    char b[2048], lst[1200];
    double *sp = malloc(sizeof(double) * 4096);
    if (!sp) {
        add_line(buf, len, &count, "out of memory while collecting the warnings");
        return count;
    }
    if (r->samples_stand_in)
        add_line(buf, len, &count, "VP samples are a stand-in, not CFD: the VP results show the method, not the pump.");
    for (int m = 0; m < 2; m++) {
        int method = m ? RBS_METHOD_TRAD : RBS_METHOD_VP;
        const rbs_method_result *mr = r->methods[method].present ? &r->methods[method] : NULL;
        if (!mr)
            continue;
        const char *ml = method == RBS_METHOD_VP ? "VP" : "traditional";
        /* clamping */
        size_t k = 0;
        double mx = 0, at = NAN;
        for (size_t i = 0; i < mr->n_speeds; i++)
            if (mr->speeds[i].clamped_share > 0) {
                if (k < 4096)
                    sp[k++] = mr->speeds[i].speed;
                if (mr->speeds[i].clamped_share > mx) {
                    mx = mr->speeds[i].clamped_share;
                    at = mr->speeds[i].speed;
                }
            }
        if (k) {
            speed_list(lst, sizeof lst, sp, k);
            snprintf(b, sizeof b,
                     "%s: the surface inputs left the sampled box and were clamped at %zu speed%s (largest share of "
                     "integration time %.1f %% at %g rad/s): %s.",
                     ml, k, k == 1 ? "" : "s", 100 * mx, at, lst);
            add_line(buf, len, &count, b);
        }
        /* contact, divergence */
        for (int o = RBS_OUTCOME_CONTACT; o <= RBS_OUTCOME_DIVERGED; o++) {
            k = 0;
            for (size_t i = 0; i < mr->n_speeds; i++)
                if (mr->speeds[i].outcome == o && k < 4096)
                    sp[k++] = mr->speeds[i].speed;
            if (k) {
                speed_list(lst, sizeof lst, sp, k);
                snprintf(b, sizeof b,
                         o == RBS_OUTCOME_CONTACT
                             ? "%s: contact (a journal at ρ ≥ 1 or the disk at ε ≥ 1: outside the model) at %zu speed%s: "
                               "%s; the run of those speeds was stopped and the sweep went on."
                             : "%s: the integration diverged (non-finite state) at %zu speed%s: %s; those speeds carry no "
                               "amplitudes.",
                         ml, k, k == 1 ? "" : "s", lst);
                add_line(buf, len, &count, b);
            }
        }
        /* period-1 speeds whose Poincaré points have not settled */
        k = 0;
        double worst = 0;
        for (size_t i = 0; i < mr->n_speeds; i++) {
            const rbs_speed_result *s = &mr->speeds[i];
            if (s->motion != RBS_MOTION_PERIOD1 || s->n_poincare < 2 || !s->poincare)
                continue;
            double spread = fmax(rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, 0),
                                 rbs_analysis_spread(s->poincare, s->n_poincare, RBS_NPC, 1));
            if (spread > 1e-6 && k < 4096) {
                sp[k++] = s->speed;
                worst = fmax(worst, spread);
            }
        }
        if (k) {
            speed_list(lst, sizeof lst, sp, k);
            snprintf(b, sizeof b,
                     "%s: %zu period-1 speed%s whose kept Poincaré points still spread by up to %.2g C (more than "
                     "1e-6 C): the transient may not have fully decayed (raise the transient revolutions): %s.",
                     ml, k, k == 1 ? "" : "s", worst, lst);
            add_line(buf, len, &count, b);
        }
        floquet_warnings(mr, ml, buf, len, &count, sp);
    }
    free(sp);
    return count;
}
