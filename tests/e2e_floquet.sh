# e2e: the Floquet analysis of a sweep's continued period-1 branch, on a coarse pump-default sweep
# (600..800 rad/s, step 20, 60 revolutions, 40 transient):
#  - each method's results.json has the event synchronous_stability_loss, located between the last grid
#    speed whose orbit has max |mu| < 1 and the first with max |mu| > 1 (bracket <= 0.01 rad/s), type
#    neimark-sacker with 0.3 < torus ratio < 0.5 and the critical multiplier on the unit circle (1e-4);
#  - every period-1 speed carries "floquet" data (converged, 12 multipliers, residual <= 1e-10, max_abs
#    equal to the largest multiplier modulus); orbits past the loss point (unstable) are found too;
#  - the tolerance check of the located speed (tol and tol/100, 1e-4 rad/s brackets) moves it < 0.01 rad/s;
#  - a traditional sweep over the period-3 window (1040..1080): each period-n speed has a converged
#    period_n_orbit of that n (residual <= 1e-10) that is not a fixed point of P;
#  - --threads 1 and 2 give identical results.json apart from timings;
#  - compare: the located speed shifted by 4 rad/s is a regression with --max-shift 1, not with 5.
. "$(dirname "$0")/e2e_lib.sh"

ARGS="--start 600 --stop 800 --step 20 --revolutions 60 --transient 40 --quiet"
strip_timings() { python3 "$TOP/tests/results_json.py" strip-timings "$1"; }  # results.json is one line

# run_sweep DIR DESCRIPTION ARGS...: a pump-default sweep into $T/DIR, ok when it exits 0
run_sweep() {
    local dir=$1 desc=$2
    shift 2
    if "$RBS" sweep "$V/pump-default.ini" -o "$T/$dir" "$@" >"$T/$dir.out" 2>"$T/$dir.err"; then
        ok "$desc exits 0"
    else
        nok "$desc failed: $(head -c 300 "$T/$dir.err")"
    fi
}
run_sweep f2 "coarse sweep (2 threads)" $ARGS --threads 2
# period-n orbits: the traditional model's period-3 window (Newton on P^3 at the speeds classified so)
run_sweep pn "period-3 window sweep" --method traditional --start 1040 --stop 1080 --step 20 --revolutions 200 \
    --transient 120 --quiet

python3 - "$T/f2/results.json" "$T/pn/results.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
def check(cond, msg):
    print(("ok - " if cond else "not ok - ") + msg)
for m in ("vp", "traditional"):
    M = r["methods"][m]
    e = M.get("synchronous_stability_loss")
    check(e is not None, f"{m}: synchronous_stability_loss present")
    if e is None:
        continue
    sp = M["speeds"]
    fl = [(s["speed"], s["floquet"]["max_abs"]) for s in sp if s.get("floquet", {}).get("status") == "converged"]
    below = [w for w, a in fl if a < 1]
    above = [w for w, a in fl if a > 1]
    v = e["speed"]
    lo = max([w for w in below if v is not None and w < v], default=None)
    hi = min([w for w in above if v is not None and w > v], default=None)
    check(v is not None and lo is not None and hi is not None and hi - lo <= 20 + 1e-9,
          f"{m}: located {v} between the grid speeds {lo} (max|mu| < 1) and {hi} (max|mu| > 1)")
    check(e["bracket"] is not None and e["bracket"] <= 0.01, f"{m}: bracket {e['bracket']} <= 0.01 rad/s")
    check(e["type"] == "neimark-sacker", f"{m}: type {e['type']}")
    check(e["torus_ratio"] is not None and 0.3 < e["torus_ratio"] < 0.5, f"{m}: torus ratio {e['torus_ratio']} in (0.3, 0.5)")
    mu = e["critical_multiplier"]
    check(abs(math.hypot(mu["re"], mu["im"]) - 1) < 1e-4 and mu["im"] > 0,
          f"{m}: critical multiplier {mu['re']:.6f}{mu['im']:+.6f}i on the unit circle")
    check(abs(math.atan2(mu["im"], mu["re"]) / (2 * math.pi) - e["torus_ratio"]) < 1e-12,
          f"{m}: torus ratio = arg mu / 2 pi")
    check(e["criticality"] in ("supercritical", "subcritical", "undetermined"), f"{m}: criticality {e['criticality']}")
    # the default continuation sweep runs a coast-down: the width is the located loss minus its return speed
    # (a grid speed), or absent with the reason when the coast-down did not return to period-1
    if e["return_speed"] is not None:
        check(e["hysteresis_width"] is not None and abs(e["hysteresis_width"] - (v - e["return_speed"])) < 1e-9,
              f"{m}: hysteresis {e['hysteresis_width']} = located {v} - coast-down return {e['return_speed']}")
        check(e["return_speed"] in [s["speed"] for s in M["coastdown"]["speeds"]],
              f"{m}: the return speed is a coast-down speed")
    else:
        check(e["hysteresis_width"] is None and e.get("hysteresis_reason"), f"{m}: hysteresis absent, with a reason")
    p1 = [s for s in sp if s["motion"] == "period-1"]
    good = True
    for s in p1:
        f = s.get("floquet")
        if not f or f["status"] != "converged" or len(f["multipliers_re"]) != 12 or len(f["multipliers_im"]) != 12 \
           or not (f["residual"] <= 1e-10):
            good = False
            continue
        mods = [math.hypot(a, b) for a, b in zip(f["multipliers_re"], f["multipliers_im"])]
        if abs(max(mods) - f["max_abs"]) > 1e-12 or abs(mods[0] - f["max_abs"]) > 1e-12:
            good = False
    check(len(p1) >= 3 and good, f"{m}: all {len(p1)} period-1 speeds carry converged floquet data (12 multipliers, residual <= 1e-10)")
    check(len(above) >= 2, f"{m}: {len(above)} unstable orbits found past the loss point on the continued branch")
    check(e["newton_iterations_max"] >= 1 and e["residual_max"] <= 1e-10,
          f"{m}: Newton iterations max {e['newton_iterations_max']}, residual max {e['residual_max']:.3g}")
    check(len(e["crossings"]) >= 1 and e["crossings"][0]["direction"] == "loss" and e["crossings"][0]["speed"] == v,
          f"{m}: the event is the first crossing ({len(e['crossings'])} in all)")
    tc = e.get("tolerance_check")
    check(tc is not None and abs(tc["tol_b"] - tc["tol_a"] / 100) < 1e-20 and tc["bracket"] <= 1e-4
          and abs(tc["speed_a"] - v) <= e["bracket"] / 2 + tc["bracket"] and abs(tc["difference"]) < 0.01
          and abs(tc["difference"] - (tc["speed_b"] - tc["speed_a"])) < 1e-12,
          f"{m}: tolerance check {tc}: the located speed at tol/100 moves by less than 0.01 rad/s")

sp = json.load(open(sys.argv[2]))["methods"]["traditional"]["speeds"]
pn = [s for s in sp if s["motion"] == "period-n" and 2 <= s["period"] <= 4]
check(len(pn) >= 1, f"{len(pn)} speeds classified period-n (2..4) in 1040..1080 rad/s")
for s in pn:
    g = s.get("floquet", {}).get("period_n_orbit")
    if not g:
        check(False, f"{s['speed']}: no period_n_orbit")
        continue
    mods = [math.hypot(a, b) for a, b in zip(g["multipliers_re"], g["multipliers_im"])]
    check(g["status"] == "converged" and g["period"] == s["period"] and g["residual"] <= 1e-10
          and g["residual_period1"] > 1e-3 and g["distinct_from_period1"] is True
          and abs(mods[0] - g["max_abs"]) < 1e-12 and len(mods) == 12,
          f"{s['speed']} rad/s: period-{g['period']} orbit, {g['newton_iterations']} Newton its, residual "
          f"{g['residual']:.2g}, |P(x)-x| {g['residual_period1']:.3g} (not period-1), max|mu| {g['max_abs']:.6f}")
others = [s for s in sp if s.get("floquet", {}).get("period_n_orbit") and s not in pn]
check(not others, "no period_n_orbit at speeds not classified period-n")
PY

run_sweep f1 "same sweep with 1 thread" $ARGS --threads 1
strip_timings "$T/f1/results.json" >"$T/f1.json"
strip_timings "$T/f2/results.json" >"$T/f2.json"
if grep -q '"synchronous_stability_loss"' "$T/f1.json" && cmp -s "$T/f1.json" "$T/f2.json"; then
    ok "results.json (with the Floquet analysis) identical for 1 and 2 threads apart from timings"
else
    nok "results.json differs between 1 and 2 threads: $(cmp "$T/f1.json" "$T/f2.json" 2>&1 | head -c 200)"
fi

# ---- compare: a 4 rad/s shift of the located speed ----
python3 - "$T/f2/results.json" "$T/shift.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["methods"]["vp"]["synchronous_stability_loss"]["speed"] += 4.0
json.dump(r, open(sys.argv[2], "w"), indent=1)
PY
expect_exit 3 "compare: located speed moved by 4 rad/s is a regression with --max-shift 1" \
    "$RBS" compare "$T/shift.json" "$T/f2/results.json" --max-shift 1
expect_out "vp +synchronous_stability_loss .*REGRESSION" "compare names the shifted synchronous_stability_loss"
expect_exit 0 "compare: the same shift is within --max-shift 5" \
    "$RBS" compare "$T/shift.json" "$T/f2/results.json" --max-shift 5
