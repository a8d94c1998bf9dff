#!/usr/bin/env bash
# e2e_cases.sh — review cases (doc/method.md §8.1): [case NAME] sections and [report] cases = api610 are each
# swept and reported into DIR/<variant>/cases/<case>/, cases.json sums them up, and the design verdict
# passes only if every case passes — shown by a matrix whose verdict flips when one case is added.
# The sweeps are short (VP only, 31 speeds from 300 to 900 rad/s, 120 revolutions) to keep this quick.
. "$(dirname "$0")/e2e_lib.sh"
J="python3 $TOP/tests/results_json.py"
FAST="--method vp --start 300 --stop 900 --step 20 --revolutions 120 --transient 80 --threads 2 --quiet"
cp "$V/pump-default-samples.csv" "$T/"
sed 's/^name = .*/name = pc/' "$V/pump-default.ini" >"$T/pc.ini"
cat >>"$T/pc.ini" <<'INI'

[case hot-oil]   ; thinner oil
bearing.viscosity = 0.6x
INI

expect_exit 0 "run: a variant with one case" "$RBS" run "$T/pc.ini" -o "$T/out" $FAST
[ -s "$T/out/pc/cases/hot-oil/report.pdf" ] && [ -s "$T/out/pc/cases/hot-oil/results.json" ] &&
    ok "the case has its own results and report in DIR/pc/cases/hot-oil/" || nok "no case folder: $(ls -R "$T/out" | head -20)"
[ "$($J get "$T/out/pc/cases/hot-oil/results.json" variant.case)" = '"hot-oil"' ] &&
    ok "the case's results.json names its case" || nok "variant.case: $($J get "$T/out/pc/cases/hot-oil/results.json" variant.case)"
$J get "$T/out/pc/results.json" variant.case >/dev/null 2>&1 && nok "the variant's own results name a case" ||
    ok "the variant's own results.json names no case"
v0=$($J get "$T/out/pc/results.json" variant.parameters | python3 -c 'import json,sys; p=json.load(sys.stdin); print([x["value"] for x in p if x["key"]=="viscosity"][0])')
v1=$($J get "$T/out/pc/cases/hot-oil/results.json" variant.parameters | python3 -c 'import json,sys; p=json.load(sys.stdin); print([x["value"] for x in p if x["key"]=="viscosity"][0])')
python3 -c "import sys; sys.exit(0 if abs($v1 - 0.6 * $v0) <= 1e-15 else 1)" &&
    ok "the case swept 0.6x the variant's viscosity ($v0 -> $v1 Pa s)" || nok "viscosity $v0 -> $v1"
pdftotext "$T/out/pc/cases/hot-oil/report.pdf" - | grep -q "Case: review case hot-oil" &&
    ok "the case's report says which case it is" || nok "the case's title page does not name the case"
dv() { python3 -c "import json,sys; d=json.load(open('$1')); print(d['design_verdict']['vp'], d['governing_case']['vp'], len(d['cases']), d['cases'][0]['case'])"; }
read -r verdict gov n first < <(dv "$T/out/pc/cases.json")
[ "$verdict" = pass ] && [ "$n" = 2 ] && [ "$first" = as-written ] &&
    ok "cases.json: as-written + hot-oil, design verdict pass (governing $gov)" || nok "cases.json: $verdict $gov $n $first"
grep -q "pc: design verdict vp over 2 cases: PASS" "$LAST_OUT" && ok "the terminal states the design verdict" ||
    nok "terminal: $(cat "$LAST_OUT")"

cp -r "$T/out" "$T/base"   # tonight's baseline: the matrix that passes

# one more case, worn to 2x the seal clearance: the design verdict flips and names the worn case
cat >>"$T/pc.ini" <<'INI'
[case worn]      ; API 610: 2x as-new clearances
seal.clearance = 2x
INI
expect_exit 0 "run: the same variant with a worn case added" "$RBS" run "$T/pc.ini" -o "$T/out" $FAST
read -r verdict gov n first < <(dv "$T/out/pc/cases.json")
[ "$verdict" = fail ] && [ "$gov" = worn ] && [ "$n" = 3 ] &&
    ok "adding the worn case flips the design verdict to fail, governed by worn" || nok "cases.json: $verdict $gov $n"
python3 -c "
import json; d=json.load(open('$T/out/pc/cases.json'))
w=[c for c in d['cases'] if c['case']=='worn'][0]
assert w['overrides']==[{'key':'seal.clearance','value':'2x','line':w['overrides'][0]['line']}], w['overrides']
assert w['verdict']['vp']=='fail' and w['error'] is None and w['results']=='cases/worn/results.json'
" && ok "the worn row lists its override, verdict and results" || nok "worn row"

# the cases are swept side by side on two threads; one thread gives the same results (timings masked)
expect_exit 0 "run: the same variant on one thread" "$RBS" run "$T/pc.ini" -o "$T/out1" ${FAST/--threads 2/--threads 1}
diff <($J mask-timings "$T/out/pc/cases/worn/results.json") <($J mask-timings "$T/out1/pc/cases/worn/results.json") >/dev/null &&
    cmp -s "$T/out/pc/cases/worn/results.bin" "$T/out1/pc/cases/worn/results.bin" &&
    ok "a case's results are the same swept side by side (2 threads) or alone (1 thread)" || nok "worn results differ between 1 and 2 threads"
# case by case against the baseline: compare of the two cases.json, and run --baseline
expect_exit 3 "compare CUR/cases.json BASE/cases.json: the design verdict regressed" \
    "$RBS" compare "$T/out/pc/cases.json" "$T/base/pc/cases.json"
expect_out "pc: vp design verdict over the cases: pass -> fail: design verdict regression" "the table names the design verdict regression"
expect_out "pc: case worn: new, no baseline" "the new case is listed, not a regression"
expect_exit 0 "compare of a case matrix with itself" "$RBS" compare "$T/out/pc/cases.json" "$T/out/pc/cases.json"
expect_out "no difference in any verdict" "it says there is no difference"
expect_exit 2 "compare of a cases.json with a results.json" "$RBS" compare "$T/out/pc/cases.json" "$T/base/pc/results.json"
expect_exit 3 "run --baseline: the case matrix regressed" "$RBS" run "$T/pc.ini" -o "$T/out" --baseline "$T/base" $FAST
expect_err "design verdict regression" "run lists the case regression"

# the standard matrix
sed 's/^name = .*/name = pa/; s/^\[report\]/[report]\ncases = api610/' "$V/pump-default.ini" >"$T/pa.ini"
# from 150 rad/s: the dry rotor's first critical speed (about 200 rad/s) is inside the sweep
FAST_API="--method vp --start 150 --stop 900 --step 25 --revolutions 120 --transient 80 --threads 2 --quiet"
expect_exit 0 "run: [report] cases = api610" "$RBS" run "$T/pa.ini" -o "$T/out" $FAST_API
python3 -c "
import json; d=json.load(open('$T/out/pa/cases.json'))
names=[c['case'] for c in d['cases']]
assert names==['as-new','worn','bearing-min','bearing-max','dry'], names
assert d['cases'][0]['results']=='results.json' and d['cases'][0]['standard']
dry=d['cases'][4]
assert dry['informative'] and not d['cases'][1]['informative'], dry
assert dry['seal_K_rated']['vp']==0 and d['cases'][0]['seal_K_rated']['vp']>0, (dry['seal_K_rated'], d['cases'][0]['seal_K_rated'])
# the dry rotor's first critical speed lies below the wet one (the seal's Lomakin stiffness is gone)
lin=lambda c: c['linear_critical_speed']['vp']
assert lin(dry) < lin(d['cases'][0]), (dry['linear_critical_speed'], d['cases'][0]['linear_critical_speed'])
" && ok "api610: as-new (the variant itself), worn, bearing-min, bearing-max, dry (informative; lower critical speed, no seal K)" || nok "api610 cases: $(head -c 600 "$T/out/pa/cases.json")"

# the variant's report leads its verdict page with the matrix; render re-makes it from results.json + cases.json
pdftotext "$T/out/pa/report.pdf" - | grep -q "Design verdict over 5 review cases" &&
    ok "the variant's report leads with the design verdict over its cases" || nok "no case matrix in the report"
pdftotext "$T/out/pa/report.pdf" - | grep -q "Seal wear margin, VP:" &&
    ok "the report states the seal wear margin" || nok "no wear margin in the report"
python3 -c "
import json; d=json.load(open('$T/out/pa/results.json'))
for m in ('vp',):
    w=d['methods'][m]['wear']
    assert w['orbit_kind'] in ('found','above','as-new') and w['linear_kind'] in ('found','above','as-new'), w
    assert w['orbit_kind']!='found' or 1 < w['orbit_factor'] < 4, w
" && ok "results.json records the wear margin per method" || nok "methods.vp.wear: $($J get "$T/out/pa/results.json" methods.vp.wear)"
$J get "$T/out/pc/results.json" methods.vp.wear >/dev/null 2>&1 && ok "(pc has cases: wear recorded too)" || nok "pc: no wear"
SOURCE_DATE_EPOCH=1700000000 "$RBS" run "$T/pa.ini" -o "$T/out" $FAST_API >/dev/null 2>&1
expect_exit 0 "render of a variant with cases" env SOURCE_DATE_EPOCH=1700000000 "$RBS" render "$T/out/pa/results.json" -o "$T/pa.pdf"
cmp -s "$T/pa.pdf" "$T/out/pa/report.pdf" && ok "render from results.json + cases.json gives run's report byte for byte" ||
    nok "render differs from run's report"
pdftotext "$T/out/pa/report.pdf" - | grep -q "Wet and dry first critical speeds" && ok "the report compares wet and dry critical speeds" ||
    nok "no wet/dry critical speeds in the report"
txt=$(pdftotext "$T/out/pa/report.pdf" -)
for w in "Case worn: design-review verdict" "Case bearing-max: design-review verdict" "one curve per review case" \
    "Largest Floquet multiplier modulus of the synchronous (period-1) orbit against speed, one curve per case"; do
    printf '%s' "$txt" | tr '\n' ' ' | grep -q "$w" && ok "the report has: $w" || nok "the report lacks: $w"
done
echo '{"format": "nope"}' >"$T/out/pa/cases.json"
expect_exit 0 "render with an unreadable cases.json" "$RBS" render "$T/out/pa/results.json" -o "$T/pa2.pdf"
expect_err "warning: .*cases.json: format.*no case matrix" "it warns, naming the file, and renders without the matrix"

# sensitivity: a pair of cases per input, informative (not in the design verdict), a table in the report
sed 's/^name = .*/name = ps/; s/^\[report\]/[report]\nsensitivity = viscosity/' "$V/pump-default.ini" >"$T/ps.ini"
expect_exit 0 "run: [report] sensitivity = viscosity" "$RBS" run "$T/ps.ini" -o "$T/out" $FAST
python3 -c "
import json; d=json.load(open('$T/out/ps/cases.json'))
c={x['case']: x for x in d['cases']}
lo, hi = c['sens-viscosity-lo'], c['sens-viscosity-hi']
assert lo['informative'] and hi['informative']
assert lo['sensitivity']=={'input':'viscosity','sign':-1} and hi['sensitivity']['sign']==1
base=c['as-written']['synchronous_stability_loss']['vp']
assert all(isinstance(x['synchronous_stability_loss']['vp'], float) for x in (lo, hi)), (lo, hi)
# a small change of a smooth input moves the located loss to opposite sides of the variant's, and not far
l, h = lo['synchronous_stability_loss']['vp'], hi['synchronous_stability_loss']['vp']
assert (l - base) * (h - base) < 0 and abs(l - base) < 50 and abs(h - base) < 50, (l, base, h)
assert d['design_verdict']['vp']==c['as-written']['verdict']['vp']
" && ok "sensitivity pair: informative, the located loss on either side of the variant's" || nok "sensitivity: $(head -c 300 "$T/out/ps/cases.json")"
pdftotext "$T/out/ps/report.pdf" - | grep -q "Sensitivity (a tornado" && ok "the report has the sensitivity table" ||
    nok "no sensitivity table in the report"

# a case that fails when it runs (its samples table is missing: read only when the case is loaded) is a row
# with its error; the others still run, and the design verdict says none can be given
cp "$T/pc.ini" "$T/pf.ini"
sed -i 's/^name = .*/name = pf/' "$T/pf.ini"
printf '\n[case lost]\nvp.samples = no-such-table.csv\n' >>"$T/pf.ini"
expect_exit 2 "run: a case whose samples table is missing" "$RBS" run "$T/pf.ini" -o "$T/out" $FAST
python3 -c "
import json; d=json.load(open('$T/out/pf/cases.json'))
c={x['case']: x for x in d['cases']}
assert 'no-such-table.csv' in c['lost']['error'] and c['lost']['results'] is None, c['lost']
assert c['hot-oil']['verdict']['vp']=='pass' and c['worn']['verdict']['vp']=='fail'
assert d['design_verdict']['vp']=='fail'   # a failing case still decides
" && ok "the failed case is a row with its error; the other cases ran" || nok "pf cases: $(head -c 400 "$T/out/pf/cases.json")"
expect_err "pf.ini: case lost: .*no-such-table.csv" "the terminal names the case and its error"
[ -s "$T/out/pf/report.pdf" ] && ok "the variant's report is written" || nok "no report for pf"

# bad overrides are refused before any sweep, naming file:line
printf '\n[case bad]\nseal.clearance = 40x\n' >>"$T/pc.ini"
expect_exit 2 "run: an override out of range" "$RBS" run "$T/pc.ini" -o "$T/out2" $FAST
expect_err "pc.ini:[0-9]+: \[case bad\]: seal.clearance = 40x gives 0.016" "the error names file:line, the case and the value"
[ ! -e "$T/out2/pc" ] && ok "nothing was written for the refused variant" || nok "out2/pc exists"

# a case that switches the bearing model: [case tilting-pad] bearing.model = table with its coefficient file
# (relative to the INI file); the variant's own Capone keys stay unused in that case, the case records the
# table model's keys and the table's hash, the variant itself stays on Capone's film
cp "$TOP/tests/data/bearing-table-coeffs.csv" "$T/"
# (the table's speeds begin at 900 rpm, 94.2 rad/s: the variant's own sweep, which the load checks against
# the table whatever the command line sweeps, starts at 100 rad/s)
sed 's/^name = .*/name = pt/; s/^start = 90$/start = 100/' "$V/pump-default.ini" >"$T/pt.ini"
grep -q '^start = 100$' "$T/pt.ini" || nok "pt.ini: the sweep start was not set to 100 rad/s"
cat >>"$T/pt.ini" <<'INI'

[case tilting-pad]   ; the bearing code's coefficients instead of Capone's film
bearing.model = table
bearing.file = bearing-table-coeffs.csv
bearing.speed_unit = rpm
INI
expect_exit 0 "run: a case that switches bearing.model to table" "$RBS" run "$T/pt.ini" -o "$T/out" $FAST
python3 - "$T/out/pt" "$T/bearing-table-coeffs.csv" <<'PY' && ok "the tilting-pad case swept the table bearings (model, file, hash recorded), the variant Capone's film; the case's bearing K, C = the table interpolated at every speed" || nok "case switching bearing.model (above)"
import hashlib, json, sys
top, csv = sys.argv[1], sys.argv[2]
d = json.load(open(top + "/cases.json"))
c = {x["case"]: x for x in d["cases"]}
assert list(c) == ["as-written", "tilting-pad"], list(c)
tp = c["tilting-pad"]
assert tp["error"] is None and tp["results"] == "cases/tilting-pad/results.json", tp
dc, do = json.load(open(top + "/cases/tilting-pad/results.json")), json.load(open(top + "/results.json"))
case, own = dc["variant"], do["variant"]
bp = lambda v: {p["key"]: p for p in v["parameters"] if p["section"] == "bearing"}
b1, b0 = bp(case), bp(own)
assert b1["model"]["text"] == "table" and b1["file"]["text"] == "bearing-table-coeffs.csv", b1
assert b1["speed_unit"]["text"] == "rpm" and "viscosity" not in b1 and "radius" not in b1, b1
assert "model" not in b0 and "viscosity" in b0 and "file" not in b0, b0
assert case["bearing_data_sha256"] == hashlib.sha256(open(csv, "rb").read()).hexdigest(), case["bearing_data_sha256"]
assert "coefficient table" in case["bearing_description"], case["bearing_description"]
assert not own.get("bearing_description"), own.get("bearing_description")
# the case's bearings are the table interpolated by hand at every swept speed; the variant's are not
import math
rows = [l for l in open(csv) if l.strip() and not l.startswith("#")][1:]
tab = [[float(x) for x in l.split(",")] for l in rows]
n = 0
for s0, s1 in zip(do["methods"]["vp"]["speeds"], dc["methods"]["vp"]["speeds"]):
    assert s0["speed"] == s1["speed"], (s0["speed"], s1["speed"])
    rpm = s1["speed"] * 30 / math.pi
    i = max(j for j in range(len(tab) - 1) if tab[j][0] <= rpm)
    a, b = tab[i], tab[i + 1]
    t = (rpm - a[0]) / (b[0] - a[0])
    for q, nm in ((0, "kxx"), (3, "kyy"), (4, "cxx")):
        want = a[q + 1] + t * (b[q + 1] - a[q + 1])
        got = s1["linear_coefficients"]["bearing2_" + nm]
        assert abs(got - want) <= 1e-9 * abs(want), (s1["speed"], nm, got, want)
        assert abs(s0["linear_coefficients"]["bearing2_" + nm] / want - 1) > 1e-3, (s0["speed"], nm)
    n += 1
assert n >= 25, n
print("# linear critical speed: Capone %s rad/s, table %s rad/s" %
      (c["as-written"]["linear_critical_speed"]["vp"], tp["linear_critical_speed"]["vp"]))
PY
# the case may not keep a key of the variant's own model that it sets itself
printf '\n[case tp-bad]\nbearing.model = table\nbearing.file = bearing-table-coeffs.csv\nbearing.viscosity = 0.02\n' >>"$T/pt.ini"
expect_exit 2 "run: a case that switches to table and sets a Capone key" "$RBS" run "$T/pt.ini" -o "$T/out3" $FAST
expect_err "pt.ini:[0-9]+: \[case tp-bad\] bearing.viscosity is not a key of \[bearing\] model = table" "the error names file:line, the case and the key"
