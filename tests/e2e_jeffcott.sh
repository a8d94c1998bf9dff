# e2e: [rotor] model = jeffcott (src/core/rotor_jeffcott.c, issue 19) from the command line. The test variant
# tests/data/jeffcott.ini (one disk on a massless shaft on flexible supports) runs to a report; its results hold
# the closed forms at every speed of both methods: the modes' damped frequency ω_n √(1−ζ²) (both whirl roots),
# the largest real part −c/(2m), the linear unbalance response m e Ω²/|k_e − mΩ² + icΩ| (clearance units), the
# simulated amplitude equal to it, the linearised critical speed at the response's peak ω_n/√(1−2ζ²); with the
# applied cross-coupling q = 0.9 c ω_n the largest real part is the forward root's, still negative, and with
# 1.1 c ω_n positive at every speed; rbsreport simulate at one speed; the report's model section; an unknown
# topology, a key of another topology (either way) exit 2 naming the allowed ones; --help-format lists the
# topology key and the Jeffcott's own keys.
TOP=${TOP:-$(cd "$(dirname "$0")/.." && pwd)}
RBS=$(cd "$(dirname "${RBS:-build/rbsreport}")" && pwd)/$(basename "${RBS:-build/rbsreport}")
. "$(dirname "$0")/e2e_lib.sh"
D=$TOP/tests/data
export SOURCE_DATE_EPOCH=1700000000

expect_exit 0 "run the Jeffcott test variant" "$RBS" run "$D/jeffcott.ini" -o "$T/out" --force
R=$T/out/jeffcott/results.json
[ -s "$T/out/jeffcott/report.pdf" ] && ok "report written" || nok "no report.pdf"
python3 - "$R" 0 <<'PY' && ok "results: model jeffcott recorded; modes, largest real part, linear and simulated unbalance response and the linearised critical speed are the closed forms at every speed" || nok "Jeffcott closed forms in the results (above)"
import cmath, json, math, sys
d = json.load(open(sys.argv[1]))
P = {(p["section"], p["key"]): p for p in d["variant"]["parameters"]}
assert P[("rotor", "model")]["text"] == "jeffcott", P[("rotor", "model")]
m, k, ks, c, e = (P[("rotor", x)]["value"] for x in ("m1", "k1", "ks", "d1", "e1"))
C = P[("seal", "clearance")]["value"]
ke = k * ks / (k + ks); wn = math.sqrt(ke / m); z = c / (2 * math.sqrt(ke * m))
def rel(a, b, tol, what):
    assert abs(a - b) <= tol * abs(b), "%s: %.12g, want %.12g" % (what, a, b)
n = 0
for meth in ("vp", "traditional"):
    M = d["methods"][meth]
    for md in M["modes"]:
        assert len(md["wd"]) == 2, md
        for w in md["wd"]:
            rel(w, wn * math.sqrt(1 - z * z), 1e-9, "wd")
        rel(md["max_re"], -c / (2 * m), 1e-9, "max_re")
    for s in M["speeds"]:
        W = s["speed"]
        want = m * e * W * W / abs(ke - m * W * W + 1j * c * W) / C
        rel(s["linear_response"]["x1"], want, 1e-9, "linear x1 at %g" % W)
        rel(s["amplitude"]["x1"], want, 1e-5, "simulated x1 at %g" % W)
        assert s["amplitude"]["x2"] == 0.0
        n += 1
    rel(M["linear_critical_speed"], wn / math.sqrt(1 - 2 * z * z), 1e-3, "linear critical speed")
assert n >= 280, n
PY
# one speed from the command line (rbsreport simulate: its integrator of the topology's state size)
expect_exit 0 "simulate the Jeffcott rotor at 300 rad/s" "$RBS" simulate "$D/jeffcott.ini" --speed 300 --method traditional --json
python3 - "$LAST_OUT" <<'PY' && ok "simulate: amplitude x1 = m e W^2/|k_e - m W^2 + i c W| / C at 300 rad/s (1e-6)" || nok "simulate amplitude (above)"
import json, sys
d = json.load(open(sys.argv[1]))
ke = 4.0e6 * 8.0e6 / 12.0e6; W = 300.0
want = 23 * 2.0e-5 * W * W / abs(ke - 23 * W * W + 1j * 1500 * W) / 0.4e-3
a = d["amplitude"]["x1"] if "amplitude" in d else d["result"]["amplitude"]["x1"]
assert abs(a - want) <= 1e-6 * want, (a, want)
PY

# the report's model section: the topology's own sentence, its one station in the mode shapes, no three-mass schematic
pdftotext "$T/out/jeffcott/report.pdf" "$T/report.txt"
tr '\n' ' ' < "$T/report.txt" | grep -q "A Jeffcott rotor: one disk of mass m1" && ok "the model section states the Jeffcott rotor" || nok "no Jeffcott sentence in the report"
grep -q "^disk 100 %" "$T/report.txt" && ! grep -q "journals 0 %" "$T/report.txt" && ok "mode shapes: the disk alone" || nok "mode shapes name journals the rotor lacks"
! grep -q "Rotor schematic\." "$T/report.txt" && ok "no three-mass schematic" || nok "the three-mass schematic drawn for the Jeffcott rotor"

# the applied cross-coupling: 0.9 Q0 stable at the forward root's rate, 1.1 Q0 unstable
for f in 0.9 1.1; do
    Q=$(python3 -c "import math; k=4.0e6*8.0e6/12.0e6; print(repr($f*1500*math.sqrt(k/23)))")
    sed -e "s/^q = 0 .*/q = $Q/" -e "s/^name = jeffcott/name = jeffcott-q$f/" -e 's|^samples = \.\./\.\./|samples = '"$TOP"'/|' \
        "$D/jeffcott.ini" > "$T/jeffcott-q$f.ini"
    expect_exit 0 "run with q = $f Q0" "$RBS" run "$T/jeffcott-q$f.ini" -o "$T/out" --force
    python3 - "$T/out/jeffcott-q$f/results.json" "$f" <<'PY' && ok "q = $f Q0: the largest real part is the forward root's at every speed" || nok "q = $f Q0 (above)"
import cmath, json, math, sys
d = json.load(open(sys.argv[1])); f = float(sys.argv[2])
P = {(p["section"], p["key"]): p for p in d["variant"]["parameters"]}
m, k, ks, c, q = (P[("rotor", x)]["value"] for x in ("m1", "k1", "ks", "d1", "q"))
ke = k * ks / (k + ks)
r = cmath.sqrt(c * c - 4 * m * (ke - 1j * q))
want = max(((-c + r) / (2 * m)).real, ((-c - r) / (2 * m)).real)
assert (want < 0) == (f < 1), want
for meth in ("vp", "traditional"):
    for md in d["methods"][meth]["modes"]:
        assert abs(md["max_re"] - want) <= 1e-9 * abs(want), (md["max_re"], want)
PY
done

# --- input errors and the key reference ------------------------------------------------------------
sed -e 's/^model = jeffcott/model = fourmass/' -e 's|^samples = \.\./\.\./|samples = '"$TOP"'/|' "$D/jeffcott.ini" > "$T/bad.ini"
expect_exit 2 "an unknown rotor topology" "$RBS" run "$T/bad.ini" -o "$T/out" --force
expect_err "allowed threemass, jeffcott" "the error names the topologies"
sed -e 's/^e1 = 2.0e-5 .*/&\nm2 = 8/' -e 's|^samples = \.\./\.\./|samples = '"$TOP"'/|' "$D/jeffcott.ini" > "$T/bad2.ini"
expect_exit 2 "a three-mass key with the Jeffcott rotor" "$RBS" run "$T/bad2.ini" -o "$T/out" --force
expect_err "bad2.ini:[0-9]+: rotor.m2 is not a key of \[rotor\] model = jeffcott \(its keys: m1 k1 d1 ks q e1 g\)" "the error names the key, its line and the topology's keys"
sed -e 's/^model = jeffcott/model = threemass/' -e 's|^samples = \.\./\.\./|samples = '"$TOP"'/|' "$D/jeffcott.ini" > "$T/bad3.ini"
expect_exit 2 "a Jeffcott key with the three-mass rotor" "$RBS" run "$T/bad3.ini" -o "$T/out" --force
expect_err "bad3.ini:[0-9]+: rotor.ks is not a key of \[rotor\] model = threemass" "the error names the Jeffcott key"
expect_exit 0 "--help-format" "$RBS" --help-format
for k in "\[rotor\] \| model .*jeffcott" "\[rotor\] \| ks .*model jeffcott" "\[rotor\] \| q .*model jeffcott"; do
    expect_out "$k" "--help-format lists $k"
done
