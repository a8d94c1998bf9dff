#!/bin/bash
# validate_settle.sh [VARIANT...] — the accelerated transient (period-1 and settled-attractor early ends)
# against the full transient (--no-early-exit) on the variants' whole grids, both methods. Prints a Markdown
# table (events full/accelerated, largest amplitude difference, total RHS evaluations full vs accelerated) and
# exits non-zero when an event moved by more than one grid step or an amplitude by more than 1e-3 C.
# Takes minutes (paper-geometry alone ~1-2 min per sweep): not part of `make test`; e2e_settle.sh is the cheap
# version. Usage: RBS=build/rbsreport bash tests/validate_settle.sh [pump-default ...]; THREADS=2 by default.
set -u
TOP=${TOP:-$(cd "$(dirname "$0")/.." && pwd)}
RBS=${RBS:-$TOP/build/rbsreport}
THREADS=${THREADS:-2}
OUT=${OUT:-$(mktemp -d)}
variants=("$@")
[ ${#variants[@]} -eq 0 ] && variants=(pump-default pump-short-bearing pump-vertical paper-geometry)
echo "| variant | method | events full/accelerated | max amplitude difference [C] | RHS full | RHS accelerated | ratio | transient revs full / accelerated |"
echo "|---|---|---|---|---|---|---|---|"
rc=0
for v in "${variants[@]}"; do
    ini=$TOP/templates/variants/$v.ini
    step=$(awk -F'[=;]' '/^\[sweep\]/{s=1} s && $1 ~ /^step/ {gsub(/ /,"",$2); print $2; exit}' "$ini")
    "$RBS" sweep "$ini" --method both --threads "$THREADS" --quiet --no-early-exit -o "$OUT/$v-full" >/dev/null || { echo "$v: full sweep failed"; rc=1; continue; }
    "$RBS" sweep "$ini" --method both --threads "$THREADS" --quiet -o "$OUT/$v-acc" >/dev/null || { echo "$v: accelerated sweep failed"; rc=1; continue; }
    python3 "$TOP/tests/settle_compare.py" "$OUT/$v-full/results.json" "$OUT/$v-acc/results.json" "$v" "${step:-10}" || rc=1
done
exit $rc
