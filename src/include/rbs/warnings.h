/* rbs/warnings.h — the warnings of a run read off its results (src/core/warnings.c): stand-in samples,
 * clamping of the VP surface inputs, contact, divergence, stiff speeds, period-1 speeds whose Poincaré
 * points have not settled, too few speeds with results for a conclusion, an oil whirl whose dominant journal
 * line lies outside the band its rule reads, events that move by more than a speed step when the Poincaré
 * tolerances are halved or doubled. Numbers and strings only (the report prints them). */
#ifndef RBS_WARNINGS_H
#define RBS_WARNINGS_H

#include <stddef.h>
#include "rbs/result.h"

/* The warnings of r, one per line ('\n'-separated) in buf; returns their number (0: none). Lines that do
 * not fit in len are counted but left out. */
size_t rbs_warnings_list(const rbs_results *r, char *buf, size_t len);

/* Whether a sweep supports conclusions. A method is conclusive when at least RBS_WARNINGS_MIN_OK of its
 * speeds ended ok (outcome RBS_OUTCOME_OK) and those are at least half of its speeds; events and the
 * agreement of the methods may be stated only when every method run is conclusive. */
#define RBS_WARNINGS_MIN_OK 3

/* The rule for one method: 1 when n_ok >= RBS_WARNINGS_MIN_OK and 2 n_ok >= n_speeds, else 0. */
int rbs_warnings_method_conclusive(size_t n_ok, size_t n_speeds);

/* The whole results: returns 1 when at least one method was run and every method run is conclusive, else
 * 0. buf (may be NULL) receives the sentence the report prints: always "N of M speeds produced results
 * (VP a of b, traditional c of d)."; when inconclusive followed by which method has too few and that no
 * conclusion can be drawn. n_ok, n_speeds (may be NULL) receive the totals over the methods run. */
int rbs_warnings_conclusive(const rbs_results *r, char *buf, size_t len, size_t *n_ok, size_t *n_speeds);

/* What an inconclusive sweep (rbs_warnings_conclusive 0; every speed failed is the extreme) states, the
 * same in results.json, the terminal, the index and the report: in r every event of every method NAN with
 * the reason "not stated: only N of M speeds produced results, too few for a conclusion", the linearised
 * critical speed NAN, no verdict (criteria.given = 0) and verdict_reason "no conclusion can be drawn: only
 * N of M speeds produced results (how the others ended: 10 contact, ...)". A conclusive r is left as it
 * is. Returns 1 when applied, else 0. */
int rbs_warnings_inconclusive_apply(rbs_results *r);

/* The speeds that produced no result (outcome other than RBS_OUTCOME_OK: contact, diverged, stiff) carry
 * no amplitude: amplitude, component_1x and component_half set NAN (null in results.json), run-up and
 * coast-down alike. */
void rbs_warnings_null_failed(rbs_results *r);

#endif
