#!/usr/bin/env bash
# e2e (issue 23): the nightly comparison lists every regression, the window regressions too, names the
# input key that changed, keeps every table cell inside its column, and `run --baseline` gives the count
# per variant and case and the total.
#   - a hysteresis window (coast-down return .. bifurcation point) whose return moved by 30 rad/s (the
#     bifurcation point itself only 2 rad/s, not a regression) is a regression: `compare` exits 3 and lists
#     it, the nightly PDF lists it ("Window: ...");
#   - a changed [rotor] k1 in variant.parameters is named with both values in compare and in the nightly;
#   - the words of the nightly regression table (pdftotext -bbox) end inside the column they start in,
#     with a --max-shift whose words ("moved more than 0.000123457 rad/s") are longer than the column;
#   - run --baseline on a planted regression prints "N regression(s) in total (per variant and case: ...)";
#   - the regressed amplitude figure of the nightly carries the baseline overlay (its legend entry; not in
#     the design review); a moved stability threshold brings the Campbell and Floquet figures;
#   - the regressed bifurcation map, Campbell and Floquet figures are drawn against the baseline too (their
#     legend entries "baseline: points and events", "baseline δ and threshold", "baseline max |μ|" in the
#     nightly, none of them in the design review).
. "$(dirname "$0")/e2e_lib.sh"
cd "$TOP" || exit 1
export SOURCE_DATE_EPOCH=1700000000
J=tests/results_json.py
"$RBS" sweep "$V/pump-default.ini" --start 90 --stop 400 --step 100 --revolutions 60 --transient 40 --quiet \
    -o "$T/a" --threads 2 >/dev/null 2>"$T/sweep.err" || nok "sweep failed: $(cat "$T/sweep.err")"
A=$T/a/results.json
# the baseline: a hysteresis window 300..350 rad/s of VP; now: 330..352 (return moved 30, bifurcation 2)
python3 $J set "$A" methods.vp.coastdown_return_speed 300.0 >"$T/a/b1.json"
python3 $J set "$T/a/b1.json" methods.vp.events.bifurcation_speed 350.0 >"$T/a/base.json"
python3 $J set "$A" methods.vp.coastdown_return_speed 330.0 >"$T/a/c1.json"
python3 $J set "$T/a/c1.json" methods.vp.events.bifurcation_speed 352.0 >"$T/a/cur.json"
k1=$(python3 $J get "$A" 'variant.parameters[3].key')
[ "$k1" = '"k1"' ] || nok "variant.parameters[3] is $k1, not k1 (the test edits the wrong key)"
python3 $J set "$T/a/cur.json" 'variant.parameters[3].value' 461234.5 >"$T/a/cur2.json"

expect_exit 3 "a moved hysteresis window is a regression" "$RBS" compare "$T/a/cur.json" "$T/a/base.json"
expect_out 'REGRESSION: vp: hysteresis window .*moved from 300\.\.350 to 330\.\.352' "compare lists the window regression"
if grep -q 'bifurcation_speed .*REGRESSION' "$LAST_OUT"; then nok "a 2 rad/s bifurcation move flagged"; else ok "the 2 rad/s bifurcation move alone is no regression"; fi
expect_exit 0 "the window against itself compares clean" "$RBS" compare "$T/a/cur.json" "$T/a/cur.json"
expect_exit 3 "a changed key with the window" "$RBS" compare "$T/a/cur2.json" "$T/a/base.json"
expect_out 'input keys +CHANGED: \[rotor\] k1 450000 -> 461234 N/m' "compare names the changed key with both values"
# issue 23: the criteria keys, the [report] keys and the samples table named too (not the hash alone)
python3 $J set "$T/a/cur2.json" criteria.min_log_decrement 0.125 >"$T/a/k1.json"
python3 $J set "$T/a/k1.json" report.revision '"C.2"' >"$T/a/k2.json"
python3 $J set "$T/a/k2.json" 'variant.samples.rows[2][4]' 0.4123 >"$T/a/k3.json"
python3 $J set "$T/a/k3.json" variant.samples_sha256 "\"$(printf '%064d' 7)\"" >"$T/a/cur3.json"
expect_exit 3 "changed criteria, report and samples keys" "$RBS" compare "$T/a/cur3.json" "$T/a/base.json"
expect_out '\[criteria\] min_log_decrement 0\.1 -> 0\.125' "compare names the changed criteria key"
expect_out '\[report\] revision "\(none\)" -> "C\.2"' "compare names the changed [report] key"
expect_out 'samples table: row 3 \(eps 0\.3, [0-9.]+ rpm\): tau [0-9.]+ -> 0\.4123' "compare names the samples row and column that differ"
python3 $J set "$T/a/cur.json" variant.samples_sha256 "\"$(printf '%064d' 7)\"" >"$T/a/cur4.json"
expect_exit 3 "a samples file that differs in its hash only" "$RBS" compare "$T/a/cur4.json" "$T/a/base.json"
expect_out 'samples table: the same rows and values' "compare says the samples rows are the same when only the hash differs"
"$RBS" render "$T/a/cur3.json" --template nightly --baseline "$T/a/base.json" -o "$T/n3.pdf" >/dev/null 2>"$T/r3.err" ||
    nok "nightly render with changed keys failed: $(cat "$T/r3.err")"
pdftotext "$T/n3.pdf" - 2>/dev/null | tr '\n' ' ' | grep -q 'min_log_decrement 0\.1 -> 0\.125.*revision "(none)" -> "C\.2".*samples table: row 3' &&
    ok "the nightly names the criteria, report and samples changes" ||
    nok "the nightly's Inputs line lacks them: $(pdftotext "$T/n3.pdf" - 2>/dev/null | grep -n -A3 'Inputs' | head -5)"
# the regressions section (a template with it) heads each kind of window note by its kind
printf 'title Regressions\nsection regressions\n' >"$T/reg.tmpl"
"$RBS" render "$T/a/cur.json" --template "$T/reg.tmpl" --baseline "$T/a/base.json" -o "$T/dw.pdf" >/dev/null 2>"$T/dw.err" ||
    nok "design review with a window regression failed: $(cat "$T/dw.err")"
pdftotext "$T/dw.pdf" "$T/dw.txt" 2>/dev/null
if grep -q "^Hysteresis window changes (regressions)" "$T/dw.txt" && ! grep -q "^Periodic window changes" "$T/dw.txt"; then
    ok "the hysteresis window note stands under its own heading"
else
    nok "window heading: $(grep -n 'window changes' "$T/dw.txt" | head -3)"
fi

"$RBS" render "$T/a/cur2.json" --template nightly --baseline "$T/a/base.json" --max-shift 0.000123456789 \
    -o "$T/n.pdf" >/dev/null 2>"$T/r.err" || nok "nightly render failed: $(cat "$T/r.err")"
pdftotext "$T/n.pdf" "$T/n.txt" 2>/dev/null
grep -q "^Window: vp: hysteresis window" "$T/n.txt" && ok "the nightly lists the window regression" ||
    nok "window regression missing: $(grep -n 'Window' "$T/n.txt" | head -3)"
tr '\n' ' ' <"$T/n.txt" | grep -q "keys changed: \[rotor\] k1 450000 -> 461234 N/m" &&
    ok "the nightly names the changed key" || nok "changed key missing: $(grep -n 'Inputs' "$T/n.txt")"
# every word of the regression table inside its column: columns as report_nightly.c sets them
pdftotext -bbox "$T/n.pdf" "$T/n.html" 2>/dev/null
python3 - "$T/n.html" <<'EOF' && ok "every word of the nightly regression table ends inside its column" || nok "a word crosses its column (above)"
import re, sys
words = [(float(a), float(b), float(c), float(d), w) for a, b, c, d, w in
         re.findall(r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">([^<]*)</word>',
                    open(sys.argv[1]).read().split('</page>')[0])]
top = next(y for x, y, X, Y, w in words if w == 'Regressions')
bottom = min(y for x, y, X, Y, w in words if w in ('Cost', 'Window:', 'Verdict:', 'Not') and y > top)
left, widths = 56.693, [170, 62, 62, 58, 129.89]
edges = [left]
for wd in widths:
    edges.append(edges[-1] + wd)
bad = 0
rows = [t for t in words if top + 12 < t[1] < bottom and t[0] < edges[-1] + 30]
for x, y, X, Y, w in rows:
    if not (edges[0] - 1 <= x < edges[-1]):
        continue
    k = max(i for i in range(len(widths)) if edges[i] - 1 <= x)
    if X > edges[k + 1] + 0.5:
        print("word %r at x %.1f..%.1f crosses column %d (%.1f..%.1f)" % (w, x, X, k, edges[k], edges[k + 1]))
        bad += 1
sys.exit(1 if bad or not rows else 0)
EOF

# run --baseline: the count per variant and case and the total
FAST="--start 90 --stop 590 --step 100 --revolutions 60 --transient 40 --quiet --threads 2"
"$RBS" run "$V/pump-default.ini" -o "$T/rb" $FAST >"$T/rb.log" 2>&1 || nok "baseline run failed: $(tail -3 "$T/rb.log")"
RB=$T/rb/pump-default/results.json
old=$(python3 $J get "$RB" methods.vp.events.critical_speed)
python3 $J set "$RB" methods.vp.events.critical_speed "$(awk -v v="$old" 'BEGIN { printf "%.4f", v + 47.25 }')" >"$T/x.json" && mv "$T/x.json" "$RB"
expect_exit 3 "run --baseline with a planted regression" "$RBS" run "$V/pump-default.ini" -o "$T/rn" --baseline "$T/rb" $FAST
expect_err 'run: [0-9]+ regressions? in total \(per variant and case: pump-default: [0-9]+' "run names the total and the count per variant/case"

# the regressed figure against the baseline: the nightly's amplitude figure carries the baseline overlay
# (its legend entry), the design review of the same comparison does not
"$RBS" render "$T/rn/pump-default/results.json" --template nightly --baseline "$RB" -o "$T/rn.pdf" >/dev/null 2>&1
pdftotext "$T/rn.pdf" "$T/rn.txt" 2>/dev/null
grep -q "^Figure 1\. Amplitude against speed" "$T/rn.txt" && grep -q "baseline, half peak-to-peak" "$T/rn.txt" &&
    ok "the regressed amplitude figure is drawn against the baseline (overlay legend)" ||
    nok "no baseline overlay in the nightly's amplitude figure: $(grep -n 'Figure\|baseline, half' "$T/rn.txt" | head -3)"
"$RBS" render "$T/rn/pump-default/results.json" --template design-review --baseline "$RB" -o "$T/dr.pdf" >/dev/null 2>&1
pdftotext "$T/dr.pdf" - 2>/dev/null | grep -q "baseline, half peak-to-peak" && nok "the design review draws an overlay" ||
    ok "the design review's figures carry no overlay"
# a stability event that moved: the Campbell (and, where computed, the Floquet) figure among the regressed ones
st=$(python3 $J get "$T/rn/pump-default/results.json" methods.traditional.events.stability_threshold)
if [ "$st" = null ] || [ -z "$st" ]; then planted_st=300.0; else planted_st=$(awk -v v="$st" 'BEGIN { printf "%.4f", v - 37.5 }'); fi
python3 $J set "$RB" methods.traditional.events.stability_threshold "$planted_st" >"$T/rb/pump-default/base_st.json"
"$RBS" render "$T/rn/pump-default/results.json" --template nightly --baseline "$T/rb/pump-default/base_st.json" -o "$T/st.pdf" >/dev/null 2>"$T/st.err" ||
    nok "render with a moved stability threshold: $(cat "$T/st.err")"
pdftotext "$T/st.pdf" "$T/st.txt" 2>/dev/null
grep -q "^Figure [0-9]*\. Campbell" "$T/st.txt" && ok "a moved stability threshold brings the Campbell figure" ||
    nok "no Campbell figure for a moved stability threshold: $(grep '^Figure' "$T/st.txt" | head -3)"
if [ "$(python3 $J get "$T/rn/pump-default/results.json" methods.vp.synchronous_stability_loss)" != null ]; then
    grep -q "^Figure [0-9]*\. Floquet" "$T/st.txt" && ok "and the Floquet figure" ||
        nok "no Floquet figure for a moved stability threshold: $(grep '^Figure' "$T/st.txt" | head -3)"
fi
# the regressed bifurcation map, Campbell and Floquet figures against the baseline (issue 23): a baseline whose
# VP bifurcation point and traditional stability threshold differ from now
python3 $J set "$RB" methods.vp.events.bifurcation_speed 451.25 >"$T/rb/pump-default/b1.json"
python3 $J set "$T/rb/pump-default/b1.json" methods.traditional.events.stability_threshold 300.0 >"$T/rb/pump-default/base_ov.json"
"$RBS" render "$RB" --template nightly --baseline "$T/rb/pump-default/base_ov.json" -o "$T/ov.pdf" >/dev/null 2>"$T/ov.err" ||
    nok "nightly render with a moved bifurcation point: $(cat "$T/ov.err")"
pdftotext "$T/ov.pdf" "$T/ov.txt" 2>/dev/null
for want in "Bifurcation maps, VP method|baseline: points and events" "Campbell and stability|baseline δ and threshold" \
    "Floquet multipliers|baseline max |μ|"; do
    fig=${want%%|*} leg=${want#*|}
    if ! grep -q "^Figure [0-9]*\. $fig" "$T/ov.txt"; then
        nok "no regressed figure '$fig' in the nightly: $(grep '^Figure' "$T/ov.txt" | head -4)"
    elif grep -qF "$leg" "$T/ov.txt"; then
        ok "the regressed figure '$fig' is drawn against the baseline (legend '$leg')"
    else
        nok "the regressed figure '$fig' carries no baseline overlay (no legend '$leg')"
    fi
done
"$RBS" render "$RB" --template design-review --baseline "$T/rb/pump-default/base_ov.json" -o "$T/dr2.pdf" >/dev/null 2>&1
pdftotext "$T/dr2.pdf" - 2>/dev/null | grep -qF -e "baseline: points and events" -e "baseline δ and threshold" -e "baseline max |μ|" &&
    nok "the design review's maps, Campbell or Floquet figure draw an overlay" ||
    ok "the design review's maps, Campbell and Floquet figures carry no overlay"
# an oil-whirl regression: the journal cascade placed and drawn against the baseline (its sub-synchronous
# line named in the cascade's title; not in the design review)
python3 $J set "$RB" methods.vp.events.oil_whirl_speed 555.5 >"$T/rb/pump-default/base_ow.json"
"$RBS" render "$RB" --template nightly --baseline "$T/rb/pump-default/base_ow.json" -o "$T/ow.pdf" >/dev/null 2>"$T/ow.err" ||
    nok "nightly render with a moved oil whirl: $(cat "$T/ow.err")"
pdftotext "$T/ow.pdf" "$T/ow.txt" 2>/dev/null
grep -q "^Figure [0-9]*\. Cascade of Y2 (journal), VP method" "$T/ow.txt" && tr '\n' ' ' <"$T/ow.txt" | grep -q "the baseline's sub-synchronous line" &&
    ok "the oil-whirl regression's cascade is drawn against the baseline" ||
    nok "no baseline track on the regressed cascade: $(grep -n '^Figure\|sub-synchronous' "$T/ow.txt" | head -4)"
"$RBS" render "$RB" --template design-review --baseline "$T/rb/pump-default/base_ow.json" -o "$T/dr3.pdf" >/dev/null 2>&1
pdftotext "$T/dr3.pdf" - 2>/dev/null | grep -q "the baseline's sub-synchronous line" && nok "the design review's cascades carry the track" ||
    ok "the design review's cascades carry no baseline track"
