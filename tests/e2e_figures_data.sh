#!/usr/bin/env bash
# e2e_figures_data.sh — issue 23: `figures --data` writes the data behind every exported figure as
# <figure>.csv beside it (one header, rows of the header's width), the numbers read back equal to results.json
# and its sidecar (amplitudes, a cascade row, a full-spectrum row, linear coefficients), and with the
# coefficients figure the 8-coefficient tables coefficients-<method>-{seal,bearing2,bearing3}.csv with header
# speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy (the seal's isotropic: kxx = kyy, kxy = -kyx). Without --data no CSV.
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --threads 2 --quiet"
expect_exit 0 "run pump-default (coarse)" "$RBS" run "$V/pump-default.ini" -o "$T/out" $SWEEP
res=$T/out/pump-default/results.json
"$RBS" figures "$res" --list >"$T/list" 2>&1
nfig=$(wc -l <"$T/list")
expect_exit 0 "figures --format svg --data" "$RBS" figures "$res" --format svg --data -o "$T/figs"
missing=""
while IFS=$'\t' read -r id _; do
    [ -s "$T/figs/$id.svg" ] && [ -s "$T/figs/$id.csv" ] || missing="$missing $id"
done <"$T/list"
[ "$nfig" -ge 30 ] && [ -z "$missing" ] && ok "a CSV beside each of the $nfig exported figures" || nok "figures without a CSV ($nfig listed):$missing"
# issue 23: the rotor schematic is a registry figure: listed, exported, its CSV the parameters it draws (the
# shaft stiffness k1 read back equal to results.json's variant.parameters)
grep -q "^rotor-schematic"$'\t' "$T/list" && [ -s "$T/figs/rotor-schematic.svg" ] &&
    ok "figures exports the rotor schematic (rotor-schematic.svg)" || nok "no rotor-schematic in figures --list / the export"
k1=$(python3 -c "
import json, sys
p = [q for q in json.load(open(sys.argv[1]))['variant']['parameters'] if q['section'] == 'rotor' and q['key'] == 'k1']
print(p[0]['value'] if p else '')" "$res")
if [ "$(head -1 "$T/figs/rotor-schematic.csv" 2>/dev/null)" = "station,quantity,symbol,value,unit" ] &&
    python3 - "$T/figs/rotor-schematic.csv" "$k1" <<'PY'
import csv, sys
rows = {r["symbol"]: r for r in csv.DictReader(open(sys.argv[1]))}
r = rows.get("[rotor] k1")
sys.exit(0 if r and sys.argv[2] and abs(float(r["value"]) - float(sys.argv[2])) <= 1e-9 * abs(float(sys.argv[2]))
         and r["unit"] == "N/m" and {"[rotor] m1", "[seal] radius", "[bearing] clearance"} <= rows.keys() else 1)
PY
then ok "rotor-schematic.csv: station,quantity,symbol,value,unit with k1 = $k1 N/m as results.json records"
else nok "rotor-schematic.csv: $(head -3 "$T/figs/rotor-schematic.csv" 2>&1 | tr '\n' '|') (k1 in results.json: $k1)"; fi
# every CSV: a header line (after # comments) and at least one row, every row as wide as the header
bad=$(python3 - "$T/figs" <<'PY'
import csv, glob, sys
bad = []
for p in sorted(glob.glob(sys.argv[1] + "/*.csv")):
    rows = [r for r in csv.reader(l for l in open(p) if not l.startswith("#"))]
    if len(rows) < 2 or any(len(r) != len(rows[0]) for r in rows[1:]):
        bad.append(p.split("/")[-1])
print(" ".join(bad))
PY
)
[ -z "$bad" ] && ok "every CSV has a header and rows of its width" || nok "malformed CSVs: $bad"
# the coefficient tables
hdr_bad=""
for m in vp traditional; do
    for e in seal bearing2 bearing3; do
        f=$T/figs/coefficients-$m-$e.csv
        [ "$(head -1 "$f" 2>/dev/null)" = "speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy" ] || hdr_bad="$hdr_bad $m-$e"
    done
done
[ -z "$hdr_bad" ] && ok "coefficients-{vp,traditional}-{seal,bearing2,bearing3}.csv have the header speed,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy" ||
    nok "coefficient tables missing or with another header:$hdr_bad"
# the numbers against results.json (inline) and its sidecar (binary64 at the stored offsets)
out=$(python3 - "$res" "$T/figs" <<'PY'
import csv, json, struct, sys
res, figs = sys.argv[1], sys.argv[2]
d = json.load(open(res))
side = open(res[:-5] + ".bin", "rb").read()
def bulk(ref):
    return list(struct.unpack_from("<%dd" % ref["count"], side, ref["offset"]))
def rows(name):
    return [r for r in csv.DictReader(l for l in open(figs + "/" + name) if not l.startswith("#"))]
def close(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))
msg = []
for m in ("vp", "traditional"):
    sp = d["methods"][m]["speeds"]
    byspeed = {float(s["speed"]): s for s in sp}
    # bearing 2 and seal tables equal results.json linear_coefficients
    for r in rows("coefficients-%s-bearing2.csv" % m):
        lc = byspeed[float(r["speed"])]["linear_coefficients"]
        for k in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"):
            if not close(float(r[k]), lc["bearing2_" + k]):
                msg.append("%s bearing2 %s at %s" % (m, k, r["speed"]))
    seal = rows("coefficients-%s-seal.csv" % m)
    for r in seal:
        lc = byspeed[float(r["speed"])]["linear_coefficients"]
        if not (close(float(r["kxx"]), lc["seal_K"]) and close(float(r["kxy"]), lc["seal_k"]) and
                float(r["kxy"]) == -float(r["kyx"]) and r["kxx"] == r["kyy"] and close(float(r["cxx"]), lc["seal_C"])
                and close(float(r["cxy"]), lc["seal_c"]) and float(r["cxy"]) == -float(r["cyx"])):
            msg.append("%s seal at %s" % (m, r["speed"]))
    if len(seal) != len(sp):
        msg.append("%s seal rows %d, speeds %d" % (m, len(seal), len(sp)))
    # amplitude.csv equals the stored amplitudes
    for r in rows("amplitude.csv"):
        if r["method"] == m:
            a = byspeed[float(r["speed"])]["amplitude"]
            if not close(float(r["amp_y1"]), a["y1"]) or not close(float(r["amp_x2"]), a["x2"]):
                msg.append("%s amplitude at %s" % (m, r["speed"]))
    # one cascade row and one full-spectrum row equal the sidecar's arrays
    s = sp[len(sp) // 2]
    casc = [r for r in csv.reader(open(figs + "/cascade-y2-%s.csv" % m))]
    row = [r for r in casc[1:] if float(r[0]) == float(s["speed"])][0]
    y2 = bulk(s["spectrum_y2"])
    if not all(close(float(v), y2[j]) for j, v in enumerate(row[1:])):
        msg.append("%s cascade-y2 row at %s" % (m, s["speed"]))
    full = [r for r in csv.reader(open(figs + "/full-cascade-disk-%s.csv" % m))]
    orders = [float(o) for o in full[0][1:]]
    row = [r for r in full[1:] if float(r[0]) == float(s["speed"])][0]
    fd = bulk(s["full_spectrum_disk"])
    mid = (len(fd) - 1) // 2
    step = d["sweep"]["spectrum_order_step"]
    for o, v in zip(orders, row[1:]):
        j = mid + round(o / step)
        if not close(float(v), fd[j]):
            msg.append("%s full-cascade-disk at %s order %g" % (m, s["speed"], o))
            break
    if not (orders[0] < 0 < orders[-1] and abs(orders[0] + orders[-1]) < 1e-9):
        msg.append("full-cascade orders not symmetric: %g .. %g" % (orders[0], orders[-1]))
print("; ".join(msg) if msg else "OK")
PY
)
[ "$out" = OK ] && ok "CSV numbers equal results.json and its sidecar (coefficients, amplitudes, a cascade row, a full-spectrum row)" ||
    nok "CSV numbers: $out"
# without --data: figures only
expect_exit 0 "figures --format svg without --data" "$RBS" figures "$res" --format svg --only bode -o "$T/plain"
[ -s "$T/plain/bode.svg" ] && [ -z "$(ls "$T/plain" | grep '\.csv$')" ] && ok "no CSV without --data" ||
    nok "without --data: $(ls "$T/plain")"
# --data with --only coefficients: the figure's CSV and the six tables
expect_exit 0 "figures --only coefficients --data" "$RBS" figures "$res" --format pdf --only coefficients --data -o "$T/co"
[ "$(ls "$T/co" | grep -c '^coefficients-.*\.csv$')" = 6 ] && [ -s "$T/co/coefficients.csv" ] &&
    ok "--only coefficients --data: coefficients.csv and the six 8-coefficient tables" || nok "co: $(ls "$T/co")"
