#!/bin/bash
# bench_job.sh — `make bench`, second part: the complete default job end to end as a user runs it
# (`rbsreport run templates/variants/pump-default.ini --force`: sweeps with coast-downs, Floquet, histories,
# results write, the design review's render and the index), min of 3 wall times (RUNS=3), with user+system
# CPU and peak RSS (GNU time); then its parts from the command line: the sweep alone (`rbsreport sweep`) and
# the render alone (`rbsreport render` of the job's results.json: the report and the index), and the RHS
# evaluations of the job's results.json per method (timings.<method>.rhs_evals). Timings only, nothing
# asserted. Usage: RBS=build/rbsreport bash tests/bench_job.sh [VARIANT.ini]; RUNS=1 for a smoke run.
set -u
TOP=${TOP:-$(cd "$(dirname "$0")/.." && pwd)}
RBS=${RBS:-$TOP/build/rbsreport}
INI=${1:-$TOP/templates/variants/pump-default.ini}
RUNS=${RUNS:-3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
TIME=/usr/bin/time
[ -x "$TIME" ] || { echo "bench_job: /usr/bin/time (GNU time) is missing"; exit 1; }
name=$(basename "$INI" .ini)
best() { sort -g | head -1; }
measure() { # label, command...: min wall over RUNS, CPU and peak RSS of that run
    local label=$1; shift
    : >"$T/times"
    for _ in $(seq "$RUNS"); do
        "$TIME" -f "%e %U %S %M" -o "$T/one" "$@" >/dev/null 2>"$T/err" || { echo "$label: failed: $(tail -2 "$T/err")"; return 1; }
        cat "$T/one" >>"$T/times"
    done
    sort -g "$T/times" | head -1 | awk -v l="$label" '{printf "  %-46s %7.2f s wall  %7.2f s CPU (user+sys)  peak RSS %6.1f MiB\n", l, $1, $2 + $3, $4 / 1024}'
}
echo
echo "end-to-end job ($name, min of $RUNS):"
measure "run (sweeps, Floquet, histories, JSON, render, index)" "$RBS" run "$INI" --force --quiet -o "$T/out"
measure "sweep only (chains, Floquet, histories, JSON)" "$RBS" sweep "$INI" --quiet -o "$T/sw"
measure "render only (report + figures of results.json)" "$RBS" render "$T/out/$name/results.json" -o "$T/render.pdf"
python3 - "$T/out/$name/results.json" <<'PY'
import json, sys
R = json.load(open(sys.argv[1]))
t = R["timings"]
for m in R["methods"]:
    M, tm = R["methods"][m], t.get(m, {})
    up = sum(s["rhs_per_rev"] * s.get("revolutions_run", 0) for s in M["speeds"])
    dn = sum(s["rhs_per_rev"] * s.get("revolutions_run", 0) for s in (M.get("coastdown") or {}).get("speeds", []))
    print("  %-12s RHS %.2f M (run-up %.2f M, coast-down %.2f M), chains %.2f s CPU, Floquet %.2f s CPU" % (
        m, tm.get("rhs_evals", 0) / 1e6, up / 1e6, dn / 1e6, tm.get("cpu_seconds", 0), tm.get("floquet", {}).get("cpu_seconds", 0)))
PY
