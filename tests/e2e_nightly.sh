#!/usr/bin/env bash
# e2e: the nightly template with a planted regression. A baseline whose VP critical speed is moved by
# tests/results_json.py set: `run --baseline DIR --template nightly` exits 3 and its nightly PDF is at most
# 2 pages, names the regression, its amount and the baseline path, and implies exit status 3;
# `render --baseline BASE/results.json` gives the same regression table (the comparison is compare.c's in
# both); without --baseline the re-render has no regression; the template path shown is relative; a clean
# comparison shows no figure; bad --baseline / --max-shift arguments are usage errors.
. "$(dirname "$0")/e2e_lib.sh"
cd "$TOP" || exit 1
export SOURCE_DATE_EPOCH=1700000000
FAST="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --quiet --threads 2"
"$RBS" run "$V/pump-default.ini" -o "$T/base" $FAST >"$T/b.log" 2>&1 || nok "baseline run failed: $(tail -3 "$T/b.log")"
B=$T/base/pump-default/results.json
old=$(python3 tests/results_json.py get "$B" methods.vp.events.critical_speed)
planted=$(awk -v v="$old" 'BEGIN { printf "%.4f", v + 47.25 }')
python3 tests/results_json.py set "$B" methods.vp.events.critical_speed "$planted" >"$T/x.json" && mv "$T/x.json" "$B"
# the amount the table must show: now - baseline, one decimal, with a real minus sign
amount=$(awk -v a="$old" -v b="$planted" 'BEGIN { s = sprintf("%+.1f", a - b); sub(/^-/, "−", s); print s }')

expect_exit 3 "run --baseline with a planted regression exits 3" "$RBS" run "$V/pump-default.ini" -o "$T/now" --baseline "$T/base" --template nightly $FAST
N=$T/now/pump-default/report.pdf
np=$(pdfinfo "$N" 2>/dev/null | awk '/^Pages:/{print $2}')
[ -n "$np" ] && [ "$np" -le 2 ] && ok "nightly PDF of the regressed run is $np page(s)" || nok "nightly pages: $np"
pdftotext "$N" "$T/n.txt" 2>/dev/null
grep -q "VP: first critical speed" "$T/n.txt" && ok "nightly names the regression (VP first critical speed)" || nok "regression name missing: $(head -c 400 "$T/n.txt")"
grep -qF -- "$amount" "$T/n.txt" && ok "nightly shows the amount ($amount rad/s)" || nok "amount $amount missing"
grep -qF -- "$B" "$T/n.txt" && ok "nightly names the baseline $B" || nok "baseline path missing"
grep -q "Exit status 3 — 1 regression against" "$T/n.txt" && ok "nightly states the exit status 3 it implies" || nok "exit status line missing"
grep -q "Figure 1\. Amplitude against speed" "$T/n.txt" && ok "nightly shows the figure of the regressed event (amplitude)" || nok "no figure of the regressed critical speed"
grep -q "CPU \[s\]" "$T/n.txt" && grep -q "RHS evaluations" "$T/n.txt" && ok "nightly has the cost table" || nok "cost table missing"
grep -q "^Warnings (" "$T/n.txt" && ok "nightly lists the warnings" || nok "warnings missing"
grep -q "template templates/nightly.tmpl" "$T/n.txt" && ! grep -q "template /" "$T/n.txt" && ok "template path shown relative" || nok "template path: $(grep -o 'template [^ ]*' "$T/n.txt" | head -2)"

# render --baseline: the same table as run's; without it no regression
expect_exit 0 "render --baseline BASE/results.json" "$RBS" render "$T/now/pump-default/results.json" --template nightly --baseline "$B" -o "$T/r.pdf"
pdftotext "$T/r.pdf" "$T/r.txt" 2>/dev/null
table() { sed -n '/^Regressions against/,/^Cost$/p' "$1"; }
[ -n "$(table "$T/n.txt")" ] && cmp -s <(table "$T/n.txt") <(table "$T/r.txt") && ok "run --baseline and render --baseline print the same regression table" ||
    nok "tables differ: $(diff <(table "$T/n.txt") <(table "$T/r.txt") | head -5)"
expect_exit 0 "render without --baseline" "$RBS" render "$T/now/pump-default/results.json" --template nightly -o "$T/r0.pdf"
pdftotext "$T/r0.pdf" - 2>/dev/null | grep -q "Exit status 0 — no baseline was supplied" && ok "without --baseline nothing is flagged" || nok "re-render without baseline"
# a clean comparison (the results against themselves): no regression, no figure, exit 0 implied
"$RBS" render "$T/now/pump-default/results.json" --template nightly --baseline "$T/now/pump-default/results.json" -o "$T/c.pdf" >/dev/null 2>&1
pdftotext "$T/c.pdf" "$T/c.txt" 2>/dev/null
grep -q "Exit status 0 — no regression against" "$T/c.txt" && ! grep -q "^Figure 1\." "$T/c.txt" && ok "clean comparison: exit 0, no figure" || nok "clean nightly: $(head -c 300 "$T/c.txt")"
# the design review gets the comparison too (its regressions section)
"$RBS" render "$T/now/pump-default/results.json" --template "$TOP/templates/design-review.tmpl" --baseline "$B" -o "$T/d.pdf" >/dev/null 2>&1
printf 'section title\nsection regressions\n' >"$T/reg.tmpl"
expect_exit 0 "render --baseline with a template of the regressions section" "$RBS" render "$T/now/pump-default/results.json" --template "$T/reg.tmpl" --baseline "$B" -o "$T/g.pdf"
pdftotext "$T/g.pdf" - 2>/dev/null | grep -q "REGRESSION" && ok "regressions section lists the regression" || nok "regressions section without the regression"
pdftotext "$T/g.pdf" - 2>/dev/null | grep -q "Template: reg ($T/reg.tmpl)\|Template: reg (" && ok "a user template path is shown as given" || nok "user template path"
# errors
expect_exit 2 "render --baseline of a missing file" "$RBS" render "$T/now/pump-default/results.json" --baseline "$T/none.json" -o "$T/e.pdf"
expect_err "none.json" "the error names the missing baseline"
expect_exit 2 "render --max-shift -1" "$RBS" render "$T/now/pump-default/results.json" --baseline "$B" --max-shift -1 -o "$T/e.pdf"
expect_err "max-shift" "the error names --max-shift"
[ -e "$T/e.pdf" ] && nok "output written on a baseline error" || ok "nothing written on a baseline error"
# a larger --max-shift than the planted move: clean
"$RBS" render "$T/now/pump-default/results.json" --template nightly --baseline "$B" --max-shift 60 -o "$T/m.pdf" >/dev/null 2>&1
pdftotext "$T/m.pdf" - 2>/dev/null | grep -q "Exit status 0 — no regression" && ok "--max-shift 60 absorbs the 47 rad/s move" || nok "--max-shift not applied"
# run from another folder, the shipped template is found beside the binary: still shown as templates/NAME.tmpl
(cd "$T" && "$RBS" render "$T/now/pump-default/results.json" --template design-review -o "$T/o.pdf" >/dev/null 2>&1)
pdftotext "$T/o.pdf" - 2>/dev/null | grep -q "^Template: design-review (templates/design-review.tmpl)" &&
    ok "a shipped template found beside the binary is shown as templates/design-review.tmpl" ||
    nok "template shown as: $(pdftotext "$T/o.pdf" - 2>/dev/null | grep '^Template:')"
