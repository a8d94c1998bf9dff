#!/usr/bin/env bash
# e2e_operating_orbits.sh — issue 23: orbits where the pump runs. With an [operating] section the sweep keeps a
# time history at the grid speed nearest each of min, rated, maximum continuous and trip speed and at the speed
# of the smallest orbit margin (criteria.orbit.at_speed), beside the report's characteristic speeds; the
# histories it keeps without [operating] are the same numbers (the paper's speeds unchanged); the figures
# operating-orbits-{vp,traditional} exist only then, their CSV (figures --data) holds those speeds, and the
# design review carries them ("Orbits where the pump runs") while the paper template does not.
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --threads 2 --quiet"
cp "$V/pump-default-samples.csv" "$T/"
sed 's/^name = .*/name = op/' "$V/pump-default.ini" >"$T/op.ini"
# the same variant without [operating] (its keys dropped, so no verdict and no operating speeds)
sed 's/^name = .*/name = noop/; /^\[operating\]/,/^\[/{/^\[operating\]/d; /^\[/!d}' "$V/pump-default.ini" >"$T/noop.ini"
grep -q '^rated_speed' "$T/noop.ini" && nok "the test's variant without [operating] still has rated_speed"
expect_exit 0 "run with [operating]" "$RBS" run "$T/op.ini" -o "$T/out" --template design-review $SWEEP
expect_exit 0 "run without [operating]" "$RBS" run "$T/noop.ini" -o "$T/out" --template design-review $SWEEP
out=$(python3 - "$T/out/op/results.json" "$T/out/noop/results.json" <<'PY'
import json, struct, sys
def load(p):
    d = json.load(open(p))
    side = open(p[:-5] + ".bin", "rb").read()
    return d, side
def hist(d, side, m):
    out = {}
    for h in d["methods"][m]["histories"]:
        ref = h["data"]
        out[float(h["speed"])] = struct.unpack_from("<%dd" % ref["count"], side, ref["offset"]) if isinstance(ref, dict) else tuple(ref)
    return out
(op, sop), (no, sno) = load(sys.argv[1]), load(sys.argv[2])
msg = []
o = op["operating"]
for m in ("vp", "traditional"):
    grid = [float(s["speed"]) for s in op["methods"][m]["speeds"]]
    near = lambda v: min(grid, key=lambda g: abs(g - v))
    want = {near(o[k]) for k in ("min_speed", "rated_speed", "max_speed", "trip_speed")}
    cr = op["methods"][m].get("criteria") or {}
    orb = (cr.get("orbit") or {}).get("at_speed") if isinstance(cr, dict) else None
    if isinstance(orb, (int, float)):
        want.add(near(orb))
    ho, hn = hist(op, sop, m), hist(no, sno, m)
    miss = sorted(w for w in want if w not in ho)
    if miss:
        msg.append("%s: no history at the operating speeds %s (has %s)" % (m, miss, sorted(ho)))
    for s, data in hn.items():
        if s not in ho:
            msg.append("%s: the history at %g rad/s kept without [operating] is missing with it" % (m, s))
        elif ho[s] != data:
            msg.append("%s: the history at %g rad/s differs with [operating]" % (m, s))
    extra = sorted(set(ho) - set(hn))
    if not extra or not set(extra) <= want:
        msg.append("%s: extra histories %s, expected a subset of the operating speeds %s" % (m, extra, sorted(want)))
    print("# %s: operating-speed histories %s; %d kept without [operating], all identical" % (m, sorted(want), len(hn)))
print("\n".join(msg) if msg else "OK")
PY
)
echo "$out" | grep '^#'
[ "$(echo "$out" | grep -v '^#')" = OK ] && ok "histories at min, rated, MCS, trip and the least orbit margin; the others unchanged" ||
    nok "$(echo "$out" | grep -v '^#')"
"$RBS" figures "$T/out/op/results.json" --list >"$T/l1" 2>&1
"$RBS" figures "$T/out/noop/results.json" --list >"$T/l2" 2>&1
grep -q '^operating-orbits-vp' "$T/l1" && grep -q '^operating-orbits-traditional' "$T/l1" && ! grep -q '^operating-orbits' "$T/l2" &&
    ok "operating-orbits-{vp,traditional} only with an operating range" || nok "figure lists: $(grep operating "$T/l1" "$T/l2")"
# the speed panels are the same figures with and without [operating]
cmp -s <(grep '^speed-' "$T/l1" | cut -f1) <(grep '^speed-' "$T/l2" | cut -f1) &&
    ok "the characteristic-speed panels are the same set with and without [operating]" ||
    nok "speed panels differ: $(diff <(grep '^speed-' "$T/l1" | cut -f1) <(grep '^speed-' "$T/l2" | cut -f1) | head -5)"
expect_exit 0 "figures --only operating-orbits --data" "$RBS" figures "$T/out/op/results.json" --only operating-orbits --format svg --data -o "$T/figs"
csv=$T/figs/operating-orbits-traditional.csv
[ "$(grep -v '^#' "$csv" | head -1)" = "roles,speed,rev,x1,y1,x2,y2" ] && grep -q '^min,' "$csv" && grep -Eq '(^|\|)trip(\||,)' "$csv" &&
    grep -Eq '(^|\|)MCS(\||,)' "$csv" && ok "the operating-orbits CSV names min, MCS and trip rows" || nok "CSV: $(head -3 "$csv")"
# a journal column (85 mm): every speed's orbit keeps room for its labels (three per row left 80 x 76 pt cells)
expect_exit 0 "figures --only operating-orbits --width 85" "$RBS" figures "$T/out/op/results.json" --only operating-orbits --format pdf --width 85 -o "$T/col"
[ -f "$T/col/operating-orbits-vp.pdf" ] && [ -f "$T/col/operating-orbits-traditional.pdf" ] &&
    ok "both operating-orbits figures at 85 mm" || nok "85 mm figures: $(ls "$T/col" 2>&1 | head -3)"
pdftotext "$T/out/op/report.pdf" "$T/op.txt"
pdftotext "$T/out/noop/report.pdf" "$T/noop.txt"
grep -q "Orbits where the pump runs" "$T/op.txt" && ! grep -q "Orbits where the pump runs" "$T/noop.txt" &&
    ok "the design review shows the operating orbits only with an operating range" || nok "report text"
grep -q "least orbit margin" "$T/op.txt" && ok "the orbit-margin speed is named in the figure" ||
    nok "no 'least orbit margin' in the report"
expect_exit 0 "render the paper template" "$RBS" render "$T/out/op/results.json" --template paper -o "$T/paper.pdf"
! pdftotext "$T/paper.pdf" - | grep -q "Orbits where the pump runs" && ok "the paper template has no operating orbits" ||
    nok "paper template shows operating orbits"
