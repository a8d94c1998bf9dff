#!/bin/bash
# validate_settle.sh [VARIANT...] — the accelerated transient (period-1 and settled-attractor early ends)
# against the full transient (--no-early-exit) on the variants' whole grids, both methods. Prints a Markdown
# table (events full/accelerated incl. the coast-down return and the Floquet-located speed, largest amplitude difference, total RHS evaluations full vs accelerated) and
# exits non-zero when an event moved by more than one grid step or an amplitude by more than 1e-3 C.
# Takes minutes (paper-geometry alone ~1-2 min per sweep): not part of `make test`; e2e_settle.sh is the cheap
# version. Usage: RBS=build/rbsreport bash tests/validate_settle.sh [pump-default ...]; THREADS=2 by default,
# MODE=continuation (default) or independent (each speed from its equilibrium: isolates the criterion from the
# continuation chain). NOISE=1 adds a third, full-transient run with 10 more transient revolutions per speed
# (same kept window): each speed then starts 10 revolutions further along the previous speed's attractor, as
# an early end upstream does. Its differences to the full run are the full-transient result's own dependence
# on where its start lands (slow transients near a locking or whirl onset are not over after 300 revolutions).
set -u
TOP=${TOP:-$(cd "$(dirname "$0")/.." && pwd)}
RBS=${RBS:-$TOP/build/rbsreport}
THREADS=${THREADS:-2}
MODE=${MODE:-continuation}
NOISE=${NOISE:-0}
REF_RBS=${REF_RBS:-$RBS} # the binary of the full-transient (and noise) runs: e.g. an older tree's, "today's full transient"
REF=${REF:-}             # a folder with <variant>-full/ (and <variant>-noise/) from an earlier run: reused
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
variants=("$@")
[ ${#variants[@]} -eq 0 ] && variants=(pump-default pump-short-bearing pump-vertical paper-geometry)
echo "mode $MODE; amplitude differences in clearance units: max over all speeds (speed), number of speeds above 1e-3"
echo "| variant | method | events full/accelerated | max amplitude difference | speeds > 1e-3 | max difference where the accelerated run ended early | RHS run-up full | RHS run-up accelerated | ratio | transient revs full / accelerated | RHS method (up + coast) full / accelerated |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
rc=0
for v in "${variants[@]}"; do
    ini=$TOP/templates/variants/$v.ini
    step=$(awk -F'[=;]' '/^\[sweep\]/{s=1} s && $1 ~ /^step/ {gsub(/ /,"",$2); print $2; exit}' "$ini")
    revs=$(awk -F'[=;]' '/^\[sweep\]/{s=1} s && $1 ~ /^revolutions/ {gsub(/ /,"",$2); print $2; exit}' "$ini")
    trans=$(awk -F'[=;]' '/^\[sweep\]/{s=1} s && $1 ~ /^transient/ {gsub(/ /,"",$2); print $2; exit}' "$ini")
    run=("$RBS" sweep "$ini" --method both --mode "$MODE" --threads "$THREADS" --quiet)
    ref=("$REF_RBS" sweep "$ini" --method both --mode "$MODE" --threads "$THREADS" --quiet)
    if [ -n "$REF" ] && [ -f "$REF/$v-full/results.json" ]; then
        ln -sfn "$REF/$v-full" "$OUT/$v-full"
    else
        "${ref[@]}" --no-early-exit -o "$OUT/$v-full" >/dev/null || { echo "$v: full sweep failed"; rc=1; continue; }
    fi
    "${run[@]}" -o "$OUT/$v-acc" >/dev/null || { echo "$v: accelerated sweep failed"; rc=1; continue; }
    band=()
    if [ "$NOISE" = 1 ]; then
        if [ -n "$REF" ] && [ -f "$REF/$v-noise/results.json" ]; then
            ln -sfn "$REF/$v-noise" "$OUT/$v-noise"
        else
            "${ref[@]}" --no-early-exit --revolutions $((revs + 10)) --transient $((trans + 10)) -o "$OUT/$v-noise" >/dev/null || { echo "$v: noise sweep failed"; rc=1; continue; }
        fi
        band=("$OUT/$v-noise/results.json")
    fi
    python3 "$TOP/tests/settle_compare.py" "$OUT/$v-full/results.json" "$OUT/$v-acc/results.json" "$v" "${step:-10}" "${band[@]}" || rc=1
    if [ "$NOISE" = 1 ]; then
        python3 "$TOP/tests/settle_compare.py" "$OUT/$v-full/results.json" "$OUT/$v-noise/results.json" "$v (full vs full with transient $((trans + 10)))" "${step:-10}"
    fi
done
exit $rc
