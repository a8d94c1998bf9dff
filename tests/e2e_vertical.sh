# e2e: a vertical pump (templates/variants/pump-vertical.ini: pump-default with g = 0). The static
# equilibrium is the bearing centre, the linear analysis is made there, and the sweep gives results at
# every speed: events finite or absent with a reason, no NaN anywhere in results.json, and the report
# renders. With e1 = 0 as well (no load at all) the same holds.
. "$(dirname "$0")/e2e_lib.sh"

check_results() { # FILE LABEL: no NaN/inf, every speed ok, events finite in the sweep or null with a reason
    python3 - "$1" <<'PY' && ok "$2: no NaN, every speed ok, events finite or absent with a reason" || nok "$2: results check failed (above)"
import json, math, sys
txt = open(sys.argv[1]).read()
for bad in ("NaN", "Infinity", "nan", "inf"):
    assert bad not in txt.replace("info", ""), "found %s in results.json" % bad
r = json.loads(txt)
lo, hi = r["sweep"]["start"], r["sweep"]["stop"]
def walk(x, path):
    if isinstance(x, float):
        assert math.isfinite(x), path
    elif isinstance(x, dict):
        for k, v in x.items(): walk(v, path + "." + k)
    elif isinstance(x, list):
        for i, v in enumerate(x): walk(v, "%s[%d]" % (path, i))
walk(r, "$")
for name, m in r["methods"].items():
    oc = [s["outcome"] for s in m["speeds"]]
    assert set(oc) == {"ok"}, (name, oc)
    for k in ("critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold"):
        v = m["events"][k]
        if v is None:
            assert m["events"][k + "_reason"], (name, k, "absent without a reason")
            assert "nan" not in m["events"][k + "_reason"], (name, k, m["events"][k + "_reason"])
        else:
            assert lo <= v <= hi, (name, k, v)
    for md in m["modes"]:
        assert md["max_re"] is not None, (name, md)
PY
}

vin=$V/pump-vertical.ini
[ -f "$vin" ] && ok "pump-vertical variant shipped" || nok "pump-vertical variant missing"
grep -Eq '^g = 0( |$)' "$vin" && ok "pump-vertical has g = 0" || nok "pump-vertical: g is not 0"
grep -Eq '^samples = pump-default-samples.csv' "$vin" && ok "pump-vertical uses the pump-default samples" \
    || nok "pump-vertical: samples line"

out=$T/vert
expect_exit 0 "sweep pump-vertical (short grid)" timeout 120 "$RBS" sweep "$vin" --step 100 --revolutions 120 \
    --transient 60 --threads 2 --quiet -o "$out"
if grep -q 'nan' "$LAST_OUT"; then nok "sweep table mentions nan: $(grep nan "$LAST_OUT" | head -2)"; else ok "sweep table has no nan"; fi
check_results "$out/results.json" "pump-vertical"
python3 - "$out/results.json" <<'PY' && ok "pump-vertical: equilibrium at the centre at every speed" || nok "pump-vertical: equilibrium not at the centre"
import json, sys
r = json.load(open(sys.argv[1]))
for m in r["methods"].values():
    for md in m["modes"]:
        assert all(abs(q) < 1e-9 for q in md["equilibrium"]), md["equilibrium"]
PY
expect_exit 0 "render the pump-vertical report" timeout 120 "$RBS" render "$out/results.json" --template nightly \
    -o "$T/vert.pdf"
if command -v pdftotext >/dev/null && pdftotext "$T/vert.pdf" - 2>/dev/null | grep -Eqiw 'nan|inf'; then
    nok "pump-vertical report text contains nan"
else
    ok "pump-vertical report renders without nan"
fi

# no load at all: g = 0 and e1 = 0 (the rotor stays at the centre)
sed -e 's/^e1 = .*/e1 = 0/' -e 's/^name = pump-vertical/name = pump-vertical-e0/' "$vin" > "$T/e0.ini"
cp "$V/pump-default-samples.csv" "$T/"
expect_exit 0 "sweep g = 0, e1 = 0" timeout 120 "$RBS" sweep "$T/e0.ini" --start 300 --stop 1500 --step 300 \
    --revolutions 120 --transient 60 --threads 2 --quiet -o "$T/e0"
if grep -q 'nan' "$LAST_OUT"; then nok "g = 0, e1 = 0: the event table mentions nan"; else ok "g = 0, e1 = 0: no nan in the event table"; fi
check_results "$T/e0/results.json" "g = 0, e1 = 0"
