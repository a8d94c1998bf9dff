# e2e: periodic windows, the oil whirl's dominant line and the threshold sensitivity, on a pump-default run
# of the whirl range only (1000..1500 rad/s, step 10; the traditional model's period-3 window near
# 1050-1080 rad/s and both oil whirls lie in it). Every number is checked against an independent reading
# of the same results (python, from the per-speed records of results.json and the arrays of results.bin):
#  - periodic_windows equals the windows the definition gives from the speeds' motion and period, with the
#    distinct Poincaré points and the return distance recomputed from the points;
#  - the oil whirl's dominant journal line equals the largest Y2 bin at order >= 0.05, and the evidence
#    and the report text state it;
#  - threshold_sensitivity: the bifurcation point and the windows recomputed with the period-1 spread and
#    the period-n return tolerance at 5e-4 and 2e-3 C;
#  - pdftotext of the report: the windows section with each window's range and period, the sensitivity
#    table with those numbers, the chaos criterion, no repeated event-rule list on the methods page, one
#    spelling (Poincaré, 1×: no "Poincare", no "0.5x");
#  - compare against a baseline without the window: a regression naming it, exit status 3.
. "$(dirname "$0")/e2e_lib.sh"

expect_exit 0 "whirl-range run (1000..1500 rad/s)" "$RBS" run "$V/pump-default.ini" -o "$T/run" --start 1000 --stop 1500 --step 10
D=$T/run/pump-default
# the report's words with line breaks and runs of blanks folded into single spaces
pdftotext -layout "$D/report.pdf" - 2>/dev/null | tr -s ' \n' '  ' >"$T/flat.txt"
[ -s "$T/flat.txt" ] || nok "no text from pdftotext of $D/report.pdf"

python3 - "$D/results.json" "$D/results.bin" "$T/flat.txt" <<'PY'
import json, re, struct, sys
r = json.load(open(sys.argv[1]))
B = open(sys.argv[2], "rb").read()
text = open(sys.argv[3]).read()
step = r["sweep"]["spectrum_order_step"]
def check(cond, msg):
    print(("ok - " if cond else "not ok - ") + msg)
def arr(o):
    if o is None:
        return []
    if isinstance(o, list):
        return o
    return list(struct.unpack_from("<%dd" % o["count"], B, o["offset"]))
def points(s):
    a = arr(s["poincare"])
    return [a[k:k + 8] for k in range(0, len(a), 8)]
def spread(P, qs=range(4)):
    return max(max(p[q] for p in P) - min(p[q] for p in P) for q in qs) if P else 0.0
def ret(P, n):
    return max([abs(P[k + n][q] - P[k][q]) for k in range(len(P) - n) for q in range(4)] or [0.0])
def distinct(P, tol):
    d = 0
    for i, p in enumerate(P):
        d += not any(max(abs(p[q] - P[j][q]) for q in range(4)) < tol for j in range(i))
    return d
def classify(s, tol):
    """period (1..8) or 0 for irregular; None when not an ok speed or transient (then no window bound)"""
    if s["outcome"] != "ok" or s["motion"] == "transient":
        return None
    P = points(s)
    if spread(P) <= tol:
        return 1
    for n in range(2, 9):
        if len(P) >= 2 * n and ret(P, n) < tol:
            return n
    return 0
def windows(S, cls):
    out, i = [], 1
    while i + 1 < len(S):
        if cls[i] and cls[i - 1] == 0:
            j = i
            while j + 1 < len(S) and cls[j + 1]:
                j += 1
            if j + 1 < len(S) and cls[j + 1] == 0:
                out.append((S[i]["speed"], S[j]["speed"], min(cls[i:j + 1])))
            i = j
        i += 1
    return out
def motion_cls(s):
    if s["outcome"] != "ok":
        return None
    return {"period-1": 1, "period-n": s["period"], "quasi-periodic": 0, "chaotic": 0}.get(s["motion"])

trad = r["methods"]["traditional"]
check(any(w["period"] == 3 and w["start"] <= 1080 and w["stop"] >= 1050 for w in trad["periodic_windows"]),
      "traditional: a period-3 window near 1050-1080 rad/s (%s)" %
      [(w["start"], w["stop"], w["period"]) for w in trad["periodic_windows"]])
for m in ("vp", "traditional"):
    M = r["methods"][m]
    S = M["speeds"]
    got = [(w["start"], w["stop"], w["period"]) for w in M["periodic_windows"]]
    want = windows(S, [motion_cls(s) for s in S])
    check(got == want, f"{m}: periodic_windows {got} = the definition applied to the speeds {want}")
    for w in M["periodic_windows"]:
        s0 = next(s for s in S if s["speed"] == w["start"])
        P = points(s0)
        check(distinct(P, 1e-3) == w["distinct_points"],
              f"{m} window {w['start']:g}: {w['distinct_points']} distinct Poincaré points (recomputed {distinct(P, 1e-3)})")
        rm = max(ret(points(s), s["period"] or 1) for s in S if w["start"] <= s["speed"] <= w["stop"])
        check(abs(rm - w["return_max"]) <= 1e-12 * max(rm, 1e-300), f"{m} window {w['start']:g}: return distance {w['return_max']:.4g} C (recomputed {rm:.4g})")
        rng = f"{w['start']:g}–{w['stop']:g} rad/s" if w["stop"] > w["start"] else f"{w['start']:g} rad/s"
        check(rng in text and (f"period-{w['period']}" in text), f"{m}: report states the window {rng}, period-{w['period']}")
    # dominant line at the oil whirl
    ws = M["events"]["oil_whirl_speed"]
    if ws is not None:
        s = next(s for s in S if s["speed"] == ws)
        y2 = arr(s["spectrum_y2"])
        k = max((k for k in range(len(y2)) if k * step >= 0.05), key=lambda k: y2[k])
        check(abs(k * step - M["oil_whirl_line_order"]) < 1e-12 and y2[k] == M["oil_whirl_line_amplitude"],
              f"{m}: dominant journal line {y2[k]:.3g} c at {k * step:.3f}× (stored {M['oil_whirl_line_amplitude']:.3g} at {M['oil_whirl_line_order']:.3f})")
        phrase = f"strongest journal Y2 line {y2[k]:.3g} c at {k * step:.3f}×"
        check(phrase in M["events"]["oil_whirl_speed_evidence"], f"{m}: oil-whirl evidence states '{phrase}'")
        check(phrase in text, f"{m}: the report text states '{phrase}'")
    else:
        check(M["oil_whirl_line_order"] is None, f"{m}: no oil whirl, no dominant line stored")
    # sensitivity: bifurcation point and windows at half and double tolerance, recomputed
    for case, tol in (("half", 5e-4), ("double", 2e-3)):
        T = M["threshold_sensitivity"][case]
        check(T["threshold"] == tol, f"{m} {case}: threshold {T['threshold']}")
        bif = next((s["speed"] for s in S if s["outcome"] == "ok" and spread(points(s), (0, 1)) > tol), None)
        check(T["bifurcation_speed"] == bif, f"{m} {case}: bifurcation {T['bifurcation_speed']} (recomputed {bif})")
        if not any(s["motion"] == "transient" for s in S):
            wt = windows(S, [classify(s, tol) for s in S])
            gt = [(w["start"], w["stop"], w["period"]) for w in T["periodic_windows"]]
            check(gt == wt, f"{m} {case}: windows {gt} (recomputed {wt})")
    vals = [M["threshold_sensitivity"]["half"]["bifurcation_speed"], M["events"]["bifurcation_speed"],
            M["threshold_sensitivity"]["double"]["bifurcation_speed"]]
    cells = " ".join(f"{v:.1f}" if v is not None else "—" for v in vals)
    check(cells in text, f"{m}: sensitivity table row has '{cells}'")

check("Periodic windows inside the whirl" in text, "report has the periodic-windows subsection")
check("Threshold sensitivity" in text, "methods page has the threshold sensitivity table")
check("Chaos criterion" in text and "0.25 per revolution" in text, "methods page states the chaos criterion")
for m, label in (("vp", "VP"), ("traditional", "traditional")):
    e = r["methods"][m].get("synchronous_stability_loss")
    if e and e["speed"] is not None:  # the tolerance study is about the located loss
        check(f"Convergence ({label})" in text, f"{m}: methods page has the convergence evidence")
    else:
        check(f"Convergence ({label})" not in text, f"{m}: no located loss, no convergence paragraph")
check("Event rules (as applied by the sweep)" not in text, "methods page does not repeat the event rules")
bad = sorted(set(re.findall(r"Poincare\b|\b\d+(?:\.\d+)?x\b", text)))
check(not bad, f"one spelling: no {bad} in the report text")
# the words this analysis writes into results.json hold no "nan"/"inf" substring (e2e_vertical greps for them)
words = json.dumps([r["methods"][m]["events"]["oil_whirl_speed_evidence"] for m in r["methods"]])
check("nan" not in words and "inf" not in words, "oil-whirl evidence has no 'nan'/'inf' substring")
PY

# compare against a baseline whose traditional window list is empty: the window appeared
mkdir -p "$T/base"
cp "$D/results.bin" "$T/base/"
python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
r["methods"]["traditional"]["periodic_windows"] = []
json.dump(r, open(sys.argv[2], "w"))' "$D/results.json" "$T/base/results.json"
expect_exit 3 "compare against a baseline without the window" "$RBS" compare "$D/results.json" "$T/base/results.json"
expect_out "REGRESSION: traditional: period-3 window [0-9]+\.\.[0-9]+ rad/s appeared \(none in the baseline\)" \
    "compare names the window that appeared"
expect_exit 0 "compare of the run with itself" "$RBS" compare "$D/results.json" "$D/results.json"

# the reader refuses a hand-edited window or sensitivity value it cannot place, naming the JSON path
mkdir -p "$T/bad"
cp "$D/results.bin" "$T/bad/"
python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
r["methods"]["traditional"]["periodic_windows"][0]["period"] = 0
json.dump(r, open(sys.argv[2], "w"))' "$D/results.json" "$T/bad/results.json"
expect_exit 2 "render refuses a window of period 0" "$RBS" render "$T/bad/results.json" -o "$T/bad/x.pdf"
expect_err "methods\.traditional\.periodic_windows\[0\]: expected start <= stop and 1 <= period" "the error names the window"
python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
r["methods"]["vp"]["threshold_sensitivity"]["double"]["bifurcation_speed"] = 5000.0
json.dump(r, open(sys.argv[2], "w"))' "$D/results.json" "$T/bad/results.json"
expect_exit 2 "render refuses a sensitivity speed outside the sweep" "$RBS" render "$T/bad/results.json" -o "$T/bad/x.pdf"
expect_err "methods\.vp\.threshold_sensitivity\.double\.bifurcation_speed: 5000 rad/s is outside the sweep" \
    "the error names the sensitivity value"
