# e2e: the Floquet analysis in the rendered report, on a coarse pump-default run (600..800 rad/s, step 20,
# 60 revolutions, 40 transient):
#  - the run still locates a loss of synchronous stability for both methods (read from results.json);
#  - pdftotext of the report has the section heading, "Neimark" and each method's located speed as
#    results.json gives it (to 0.01 rad/s), the coast-down return and hysteresis when present;
#  - the bifurcation maps' legend says "coast-down" (the run has a coast-down branch);
#  - `figures --list` lists the new figure kind and the figure renders as PNG.
. "$(dirname "$0")/e2e_lib.sh"

ARGS="--start 600 --stop 800 --step 20 --revolutions 60 --transient 40"
if "$RBS" run "$V/pump-default.ini" -o "$T/run" $ARGS >"$T/run.out" 2>"$T/run.err"; then
    ok "coarse run exits 0"
else
    nok "coarse run failed: $(head -c 300 "$T/run.err")"
fi
J=$T/run/pump-default/results.json
P=$T/run/pump-default/report.pdf
pdftotext -layout "$P" "$T/report.txt" 2>/dev/null || nok "pdftotext of the report failed"
# pdftotext may break a paragraph anywhere: compare with whitespace collapsed
tr -s ' \n' '  ' <"$T/report.txt" >"$T/flat.txt"

python3 - "$J" "$T/flat.txt" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
text = open(sys.argv[2]).read()
def check(cond, msg):
    print(("ok - " if cond else "not ok - ") + msg)
check("Located loss of synchronous stability (Floquet analysis)" in text, "report has the Floquet section heading")
check("Neimark" in text, "report names the Neimark–Sacker bifurcation")
for m, label in (("vp", "VP"), ("traditional", "traditional")):
    e = r["methods"][m].get("synchronous_stability_loss")
    check(e is not None and e["speed"] is not None, f"{m}: the coarse run locates a loss ({e and e['speed']})")
    if not e or e["speed"] is None:
        continue
    s = f"{e['speed']:.2f} rad/s"
    check(s in text, f"{m}: located speed '{s}' in the report text")
    check(f"whirl is at {e['torus_ratio']:.3f}×" in text, f"{m}: torus ratio {e['torus_ratio']:.3f}× in the text")
    if e["hysteresis_width"] is not None:
        h = f"returns to period-1 at {e['return_speed']:g} rad/s: hysteresis {e['hysteresis_width']:.1f} rad/s"
        check(h in text, f"{m}: '{h}' in the text")
    else:
        check("Hysteresis not determined: " + e["hysteresis_reason"] in text, f"{m}: absent hysteresis with its reason")
    thr = r["methods"][m]["events"]["stability_threshold"]
    if thr is not None:
        d = e["speed"] - thr
        w = f"{'+' if d > 0 else '−'}{abs(d):.1f} rad/s"
        check(f"threshold at the static equilibrium" in text and w in text,
              f"{m}: relation to the linear threshold {thr:.1f} ({w}) in the text")
PY

# the maps' legend: the figure alone, its text layer (vector PDF)
if "$RBS" figures "$J" --format pdf -o "$T/figs" >"$T/figs.out" 2>"$T/figs.err" && [ -s "$T/figs/bifurcation-vp.pdf" ]; then
    if pdftotext "$T/figs/bifurcation-vp.pdf" - | grep -q "coast-down"; then
        ok "bifurcation map legend has 'coast-down'"
    else
        nok "no 'coast-down' in the bifurcation map"
    fi
    if pdftotext "$T/figs/bifurcation-traditional.pdf" - | grep -q "run-up"; then
        ok "bifurcation map legend has 'run-up'"
    else
        nok "no 'run-up' in the traditional bifurcation map"
    fi
else
    nok "figures --format pdf failed: $(head -c 300 "$T/figs.err")"
fi

expect_exit 0 "figures --list" "$RBS" figures "$J" --list
expect_out '(^|[^a-z-])floquet([^a-z-]|$)' "figures --list lists the floquet figure"

if "$RBS" figures "$J" --format png --dpi 100 -o "$T/png" >"$T/png.out" 2>"$T/png.err" && [ -s "$T/png/floquet.png" ]; then
    ok "Floquet figure renders as PNG"
else
    nok "Floquet figure PNG missing: $(head -c 300 "$T/png.err")"
fi
