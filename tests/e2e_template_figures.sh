# e2e part: a template naming a figure the results cannot draw. With other content the report states the
# omission and why; with nothing else to draw it is an input error (exit 2) naming template file:line and
# the figure — never an empty page with exit 0.
# Usage: RBS=build/rbsreport TOP=$PWD bash tests/e2e_template_figures.sh
. "$TOP/tests/e2e_lib.sh"

# results without spectra (as a sweep whose speeds stored none would have) and without time histories
python3 - "$TOP/tests/data/results-small.json" "$T/nospec.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
for m in d["methods"].values():
    for s in m["speeds"]:
        s["spectrum_y1"] = []
        s["spectrum_y2"] = []
json.dump(d, open(sys.argv[2], "w"))
EOF

# only a figure that cannot be drawn: an error at the template's line
printf '# spectra only\n\nfigure cascade\n' >"$T/only.tmpl"
expect_exit 2 "template with only an undrawable figure is an input error" \
    "$RBS" render "$T/nospec.json" --template "$T/only.tmpl" -o "$T/only.pdf"
expect_err "only\.tmpl:3: figure \"cascade\" cannot be drawn: the results have no spectra" \
    "the error names template file:line, the figure and why"
[ -e "$T/only.pdf" ] && nok "the failed render wrote only.pdf" || ok "the failed render wrote nothing"

# two undrawable figures, nothing else: still an error, the first is named
printf 'figure spectrum-map-y1\nfigure cascade-y2-vp\n' >"$T/two.tmpl"
expect_exit 2 "template with two undrawable figures only is an input error" \
    "$RBS" render "$T/nospec.json" --template "$T/two.tmpl" -o "$T/two.pdf"
expect_err "two\.tmpl:1: figure \"spectrum-map-y1\"" "the first undrawable figure is named"

# with other content: the report is written and the omission is stated where the figure would be
printf 'title Omissions\nsection summary\nfigure cascade\nfigure bifurcation\n' >"$T/mixed.tmpl"
expect_exit 0 "template with other content renders" \
    "$RBS" render "$T/nospec.json" --template "$T/mixed.tmpl" -o "$T/mixed.pdf"
txt=$(pdftotext "$T/mixed.pdf" - 2>/dev/null | tr '\n' ' ')
case "$txt" in
*"Figure cascade omitted: the results have no spectra"*) ok "the report states the omitted figure and why" ;;
*) nok "no omission statement in: $(printf '%s' "$txt" | head -c 300)" ;;
esac
case "$txt" in
*"Bifurcation maps"*) ok "the drawable figure is still there" ;;
*) nok "the bifurcation figure is missing" ;;
esac

# the same template on complete results: no omission
expect_exit 0 "the same template on complete results" \
    "$RBS" render "$TOP/tests/data/results-small.json" --template "$T/mixed.tmpl" -o "$T/full.pdf"
pdftotext "$T/full.pdf" - 2>/dev/null | grep -q "omitted" && nok "complete results state an omission" ||
    ok "complete results state no omission"

# a method that was not run: the reason says so
python3 - "$TOP/tests/data/results-small.json" "$T/novp.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
del d["methods"]["vp"]
json.dump(d, open(sys.argv[2], "w"))
EOF
printf 'section events\nfigure speed-panels-vp\n' >"$T/vp.tmpl"
if "$RBS" render "$T/novp.json" --template "$T/vp.tmpl" -o "$T/vp.pdf" >"$LAST_OUT" 2>"$LAST_ERR"; then
    pdftotext "$T/vp.pdf" - 2>/dev/null | tr '\n' ' ' | grep -q "Figure speed-panels-vp omitted: the VP method was not run" &&
        ok "an omitted figure of a method not run says so" || nok "no 'VP method was not run' omission"
else
    ok "results without the VP method are refused on reading ($(head -c 120 "$LAST_ERR"))"
fi

# figures --only NAME that the results cannot draw: an input error, not "wrote 0 figures"
expect_exit 2 "figures --only cascade without spectra is an input error" \
    "$RBS" figures "$T/nospec.json" --format svg --only cascade -o "$T/figs"
expect_err "--only cascade cannot be drawn: the results have no spectra" "figures --only names the figure and why"
[ -e "$T/figs" ] && nok "figures --only without spectra created $T/figs" || ok "figures --only without spectra wrote nothing"
