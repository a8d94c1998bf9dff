#!/bin/bash
# bench_variants.sh — `make bench`, third part: the complete job (`rbsreport run VARIANT.ini --force`: sweeps
# with coast-downs, Floquet, histories, results, the report and the index; 2 threads) of every shipped
# variant, so that a regime that turns expensive is seen: per variant the wall and CPU time (GNU time, min of
# RUNS, default 1), and from its results.json per method the RHS-equivalent work of the run-up, of the
# coast-down (rhs_per_rev x revolutions run: RHS evaluations, plus the Rosenbrock method's Jacobians,
# decompositions and solves at their cost, rbs/integrator.h RBS_COST_*), the augmented evaluations (each one
# RHS, one Jacobian and the 12x12 variational product) of shooting and of the Floquet pass, the latter split
# into the branch solves, the period-n orbits, the tolerance check, the Lyapunov tangent runs and the located
# crossings with their lines; the VP coefficient-table cache's builds and hits; the share of the two threads'
# time left idle (2 x wall - CPU). The speeds that ran on the Rosenbrock method are not told apart in
# results.json. Then the ten most expensive speeds
# (branch, method, speed, motion, work per revolution x revolutions); for a case matrix (pump-api610) the
# cases' work and CPU. Timings only, nothing asserted; on a
# shared machine wall times are upper bounds, the work counts are deterministic.
# Usage: RBS=build/rbsreport bash tests/bench_variants.sh [VARIANT...]; RUNS=3 for a min of 3.
set -u
TOP=${TOP:-$(cd "$(dirname "$0")/.." && pwd)}
RBS=${RBS:-$TOP/build/rbsreport}
RUNS=${RUNS:-1}
TIME=/usr/bin/time
[ -x "$TIME" ] || { echo "bench_variants: /usr/bin/time (GNU time) is missing"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
variants=("$@")
[ ${#variants[@]} -eq 0 ] && variants=(pump-default pump-short-bearing pump-vertical paper-geometry pump-api610)
echo
echo "shipped variants, complete job (run --force, 2 threads, min of $RUNS):"
for v in "${variants[@]}"; do
    ini=$TOP/templates/variants/$v.ini
    : >"$T/times"
    for _ in $(seq "$RUNS"); do
        "$TIME" -f "%e %U %S %M" -o "$T/one" "$RBS" run "$ini" --force --quiet --threads 2 -o "$T/out" >/dev/null 2>"$T/err" ||
            { echo "  $v: failed: $(tail -2 "$T/err")"; continue 2; }
        cat "$T/one" >>"$T/times"
    done
    # idle: the share of the two threads' wall time that no CPU was spent in (2 x wall - CPU)
    sort -g "$T/times" | head -1 | awk -v l="$v" '{c = $2 + $3; printf "%-20s %7.2f s wall  %7.2f s CPU  peak RSS %6.1f MiB  cores busy %.2f of 2 (idle %.0f %%)\n", l, $1, c, $4 / 1024, c / $1, 100 * (1 - c / (2 * $1))}'
    python3 - "$T/out/$v/results.json" <<'PY'
import json, sys
R = json.load(open(sys.argv[1]))
rows = []
for m, M in R["methods"].items():
    up = sum(s["rhs_per_rev"] * s.get("revolutions_run", 0) for s in M["speeds"])
    cs = (M.get("coastdown") or {}).get("speeds", [])
    dn = sum(s["rhs_per_rev"] * s.get("revolutions_run", 0) for s in cs)
    fq = sum((s.get("floquet") or {}).get("evaluations", 0) or 0 for s in M["speeds"])
    pn = sum(((s.get("floquet") or {}).get("period_n_orbit") or {}).get("evaluations", 0) or 0 for s in M["speeds"])
    sh = sum(s.get("shooting_evaluations", 0) or 0 for s in M["speeds"] + cs)
    t = R.get("timings", {}).get(m, {})
    # the Floquet pass (synchronous_stability_loss.evaluations: every augmented evaluation of the pass) split
    # into the branch's solves, the period-n orbits, the tolerance check, the Lyapunov tangent runs
    # (timings.<m>.floquet.lyapunov_evaluations) and the rest: the located crossings and the mode lines
    F = M.get("synchronous_stability_loss") or {}
    tot = F.get("evaluations", 0) or 0
    tc = (F.get("tolerance_check") or {}).get("evaluations", 0) or 0
    ly = t.get("floquet", {}).get("lyapunov_evaluations", 0) or 0
    print("  %-12s work %7.2f M RHS-eq: run-up %7.2f M, coast-down %7.2f M; shooting %.2f M augmented evaluations;"
          " chains %.2f s CPU, Floquet %.2f s CPU" % (m, t.get("rhs_evals", 0) / 1e6, up / 1e6, dn / 1e6, sh / 1e6,
                                                    t.get("cpu_seconds", 0), t.get("floquet", {}).get("cpu_seconds", 0)))
    print("  %-12s Floquet pass %.2f M augmented evaluations: branch solves %.2f M, period-n %.2f M, tolerance check"
          " %.2f M, Lyapunov %.2f M, located crossings and lines %.2f M" % ("", tot / 1e6, fq / 1e6, pn / 1e6, tc / 1e6,
                                                                          ly / 1e6, (tot - fq - pn - tc - ly) / 1e6))
    for b, S in (("run-up", M["speeds"]), ("coast-down", cs)):
        for s in S:
            rows.append((s["rhs_per_rev"] * s.get("revolutions_run", 0), b, m, s))
# a case matrix (pump-api610: the review cases, the wear margin and the sensitivity runs, each a sweep of
# both methods in DIR/<variant>/cases/<case>/): their sweeps' work, which the job's wall time includes
import glob, os
cases = sorted(glob.glob(os.path.join(os.path.dirname(sys.argv[1]), "cases", "*", "results.json")))
if cases:
    per = []
    for c in cases:
        T = json.load(open(c)).get("timings", {})
        e = sum(T.get(m, {}).get("rhs_evals", 0) for m in ("vp", "traditional"))
        u = sum(T.get(m, {}).get("cpu_seconds", 0) + T.get(m, {}).get("floquet", {}).get("cpu_seconds", 0)
                for m in ("vp", "traditional"))
        per.append((e, u, os.path.basename(os.path.dirname(c))))
    print("  %d cases besides the variant: work %.2f M RHS-eq, chains + Floquet %.2f s CPU; the costliest: %s" % (
        len(cases), sum(p[0] for p in per) / 1e6, sum(p[1] for p in per),
        ", ".join("%s %.1f M / %.1f s" % (n, e / 1e6, u) for e, u, n in sorted(per, reverse=True)[:5])))
tcache = R.get("timings", {}).get("table_cache")
if tcache:
    n = tcache["tables"] + tcache["hits"]
    print("  coefficient-table cache: %d tables built, %d lookups found one (%.0f %% of %d)" % (
        tcache["tables"], tcache["hits"], 100.0 * tcache["hits"] / n if n else 0.0, n))
rows.sort(key=lambda r: -r[0])
print("  ten most expensive speeds:")
for w, b, m, s in rows[:10]:
    print("    %-10s %-12s %6g rad/s  %-15s %7.0f/rev x %3d rev = %6.2f M" % (
        b, m, s["speed"], s.get("motion", s["outcome"]), s["rhs_per_rev"], s.get("revolutions_run", 0), w / 1e6))
PY
done
