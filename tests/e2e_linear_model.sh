#!/usr/bin/env bash
# e2e_linear_model.sh — issue 23, the linear model a board expects: the design review's table of the damped
# modes at the maximum continuous speed holds, for each method, every oscillatory mode of the linear analysis at
# MCS (criteria.stability.modes_max_speed: damped frequency, its ratio to MCS, log decrement, whirl, the disk's and
# the journals' shares) and the mode-shape figure labels each; a results.json written before those keys still
# renders, from the modes stored at the swept speed nearest MCS with the least-damped mode's shape only — read
# back from the PDF's text and compared with results.json by an independent reader (python). The rotor
# schematic in the model section labels every mass, shaft stiffness, damper, the bearings' and the seal's
# radius, length and clearance with the variant's values (pump-default; pump-vertical's g = 0 named).
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --threads 2 --quiet"
cd "$T" || exit 1
expect_exit 0 "run pump-default (coarse)" "$RBS" run "$V/pump-default.ini" -o "$T/out" --template design-review $SWEEP
pdf=$T/out/pump-default/report.pdf
pdftotext -layout "$pdf" "$T/report.txt"
# the table of the new results: every mode of criteria.stability.modes_max_speed (exact at MCS) with its shape;
# then the same results with those keys removed (a file written before them): it still renders, from the modes
# stored at the swept speed nearest MCS with the least-damped mode's shape only
check_modes() { # results.json report.txt mode(new|old)
python3 - "$1" "$2" "$3" <<'PY'
import json, re, sys
d = json.load(open(sys.argv[1]))
txt = open(sys.argv[2], encoding="utf-8").read()
mode = sys.argv[3]
mcs = d["operating"]["max_speed"]
i = txt.find("Damped modes of the linearised rotor at the maximum continuous speed")
if i < 0:
    print("FAIL no damped-modes table"); sys.exit()
tab = txt[i:i + 4000]
head = "%.0f rad/s (%.0f rpm)" % (mcs, mcs * 30 / 3.141592653589793)
if head not in tab[:200]:
    print("FAIL the table does not name MCS as", head); sys.exit()
lines = tab.splitlines()
rows = [j for j, l in enumerate(lines) if re.match(r"^\s*\d+\s+\d", l)]
n_checked = 0
for col, m in enumerate(("vp", "traditional")):
    st = d["methods"][m]["criteria"]["stability"]
    if mode == "new":
        mm = st["modes_max_speed"]
        wds = [x["frequency"] for x in mm]; lds = [x["log_decrement"] for x in mm]; sp = mcs
        least = min(range(len(mm)), key=lambda j: lds[j])
    else:
        if "modes_max_speed" in st:
            print("FAIL the stripped file still has modes_max_speed"); sys.exit()
        modes = d["methods"][m]["modes"]
        k = min(range(len(modes)), key=lambda j: abs(modes[j]["speed"] - mcs))
        md = modes[k]; wds, lds, sp = md["wd"], md["logdec"], md["speed"]
        if ("%.0f rad/s" % sp) not in tab[:700]:
            print("FAIL %s: the nearest swept speed %.0f is not named" % (m, sp)); sys.exit()
        ms = st["mode_max_speed"]
        least = min(range(len(wds)), key=lambda j: abs(wds[j] - ms["frequency"]) / ms["frequency"] +
                    abs(lds[j] - ms["log_decrement"]))
    for j, (wd, ld) in enumerate(zip(wds, lds)):
        row, below = lines[rows[j]], lines[rows[j] + 1]
        cells = re.findall(r"(\d+\.\d) \((\d+\.\d\d)×\)\s+(-?\d+\.\d\d\d)", row)
        if len(cells) <= col:
            print("FAIL %s mode %d: row '%s'" % (m, j + 1, row)); sys.exit()
        f, ratio, dl = cells[col]
        if f != "%.1f" % wd or ratio != "%.2f" % (wd / sp) or dl != "%.3f" % ld:
            print("FAIL %s mode %d: table %s %s %s, results.json %.1f %.2f %.3f" % (m, j + 1, f, ratio, dl, wd,
                  wd / sp, ld)); sys.exit()
        if mode == "new":
            x = mm[j]
            want = "disk %.0f, J2 %.0f, J3 %.0f %%" % (100 * x["disk_share"], 100 * x["journal2_share"],
                                                      100 * x["journal3_share"])
            whirls = re.findall(r"\b(forward|backward)\b", row)
            shares = re.findall(r"disk \d+, J2 \d+, J3 \d+ %", below)
            if len(whirls) <= col or whirls[col] != x["whirl"] or len(shares) <= col or shares[col] != want:
                print("FAIL %s mode %d: whirl %s / shares %s, results.json %s / %s" % (m, j + 1, whirls, shares,
                      x["whirl"], want)); sys.exit()
            if abs(x["disk_share"] + x["journal2_share"] + x["journal3_share"] - 1) > 1e-9:
                print("FAIL %s mode %d: shares do not add up to 1" % (m, j + 1)); sys.exit()
            if (j == least) != ("least damped" in row.split("×)")[1 + col] if row.count("×)") > col else False):
                print("FAIL %s mode %d: 'least damped' marks the wrong row" % (m, j + 1)); sys.exit()
        else:
            if j != least and "not stored" not in row:
                print("FAIL %s mode %d: an old file's row without shape does not say 'not stored'" % (m, j + 1))
                sys.exit()
        n_checked += 1
    if mode == "old":
        ms = st["mode_max_speed"]
        want = "disk %.0f %%, journals %.0f %%" % (100 * ms["disk_share"], 100 - round(100 * ms["disk_share"]))
        if want not in tab or ("least damped, " + ms["whirl"]) not in lines[rows[least]]:
            print("FAIL %s: least-damped mode %d lacks '%s' / whirl %s" % (m, least + 1, want, ms["whirl"]))
            sys.exit()
print("OK %d modes" % n_checked)
PY
}
out=$(check_modes "$T/out/pump-default/results.json" "$T/report.txt" new)
case "$out" in
OK*) ok "damped modes at MCS: the table's ${out#OK } match modes_max_speed (whirl, disk/J2/J3 shares)" ;;
*) nok "damped modes at MCS: $out" ;;
esac
# the mode-shape figure under the table: every mode of both methods labelled with its frequency, whirl and δ
out=$(python3 - "$T/out/pump-default/results.json" "$pdf" <<'PY'
import json, subprocess, sys
d = json.load(open(sys.argv[1]))
pages = subprocess.run(["pdftotext", sys.argv[2], "-"], capture_output=True, text=True).stdout.split("\f")
pg = [p for p in pages if "Mode shapes at the maximum continuous speed." in p]
if not pg:
    print("FAIL no page with the mode shapes"); sys.exit()
t, n = pg[0], 0
for m in ("vp", "traditional"):
    for k, x in enumerate(d["methods"][m]["criteria"]["stability"]["modes_max_speed"]):
        for want in ("mode %d: ωd %.1f rad/s" % (k + 1, x["frequency"]), "%s, δ %.3f" % (x["whirl"], x["log_decrement"])):
            if want not in t:
                print("FAIL %s: '%s' not in the mode-shape figure" % (m, want)); sys.exit()
        n += 1
print("OK %d modes" % n)
PY
)
case "$out" in
OK*) ok "mode-shape figure: ${out#OK } labelled from modes_max_speed" ;;
*) nok "mode-shape figure: $out" ;;
esac
mkdir -p "$T/old"
python3 - "$T/out/pump-default/results.json" "$T/old/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if k not in ("journal2_share", "journal3_share", "modes_max_speed")}
    return [strip(v) for v in o] if isinstance(o, list) else o
json.dump(strip(d), open(sys.argv[2], "w"))
PY
cp "$T/out/pump-default/results.bin" "$T/old/" 2>/dev/null
expect_exit 0 "render results.json written before the mode shapes" "$RBS" render "$T/old/results.json" -o "$T/old.pdf"
pdftotext -layout "$T/old.pdf" "$T/old.txt"
out=$(check_modes "$T/old/results.json" "$T/old.txt" old)
case "$out" in
OK*) ok "old results.json: the table's ${out#OK } from the nearest swept speed, least-damped shape only" ;;
*) nok "old results.json: $out" ;;
esac
# the rotor schematic: its labels carry results.json's parameters
out=$(python3 - "$T/out/pump-default/results.json" "$pdf" <<'PY'
import json, subprocess, sys
d = json.load(open(sys.argv[1]))
P = {(p["section"], p["key"]): p.get("value") for p in d["variant"]["parameters"]}
pages = subprocess.run(["pdftotext", sys.argv[2], "-"], capture_output=True, text=True).stdout.split("\f")
pg = [p for p in pages if "Rotor schematic." in p]
if not pg:
    print("FAIL no page with the rotor schematic"); sys.exit()
t = pg[0]
want = ["m1 = %.3g kg" % P["rotor", "m1"], "m2 = %.3g kg" % P["rotor", "m2"], "m3 = %.3g kg" % P["rotor", "m3"],
        "k1 = %.3g kN/m" % (P["rotor", "k1"] / 1e3), "k2 = %.3g kN/m" % (P["rotor", "k2"] / 1e3),
        "d1 = %.3g N s/m" % P["rotor", "d1"], "d2 = %.3g N s/m" % P["rotor", "d2"], "d3 = %.3g N s/m" % P["rotor", "d3"],
        "e1 = %.3g µm" % (P["rotor", "e1"] * 1e6), "g = %.3g m/s²" % P["rotor", "g"],
        "R = %.3g mm, L = %.3g mm" % (P["bearing", "radius"] * 1e3, P["bearing", "length"] * 1e3),
        "c = %.3g µm" % (P["bearing", "clearance"] * 1e6), "R = %.3g mm," % (P["seal", "radius"] * 1e3),
        "L = %.3g mm, C = %.3g mm" % (P["seal", "length"] * 1e3, P["seal", "clearance"] * 1e3)]
miss = [w for w in want if w not in t]
# the schematic comes in the model section: after its heading, before the parameter table
at = lambda s: min([i for i, p in enumerate(pages) if s in p] or [-1])
ps, pm, pt = at("Rotor schematic."), at("Model and parameters"), at("Parameters of the variant as used by the sweeps")
if miss or not (0 <= pm <= ps <= pt):
    print("FAIL missing labels %s; pages: model %d, schematic %d, parameters %d" % (miss, pm, ps, pt)); sys.exit()
print("OK %d labels" % len(want))
PY
)
case "$out" in
OK*) ok "rotor schematic in the model section: ${out#OK } read off results.json's parameters" ;;
*) nok "rotor schematic: $out" ;;
esac
# a vertical pump: no gravity across the shaft, and the schematic says so
expect_exit 0 "run pump-vertical (coarse)" "$RBS" run "$V/pump-vertical.ini" -o "$T/out" --template design-review $SWEEP
pdftotext "$T/out/pump-vertical/report.pdf" - | grep -q "g = 0 (vertical shaft)" &&
    ok "pump-vertical's schematic: g = 0 (vertical shaft)" || nok "pump-vertical's schematic does not name g = 0"
