#!/usr/bin/env bash
# End-to-end tests of `render` and `figures` on the committed fixture tests/data/results-small.json (a coarse
# real sweep of pump-default), checked with poppler-utils, qpdf and rsvg-convert:
# page count, outline targets, embedded fonts, event numbers in the text, ink on figure pages, qpdf --check,
# vector figures (figure words as text, only intended image layers, poppler without complaints),
# SVG/PDF/PNG exports, reproducibility under SOURCE_DATE_EPOCH, error exits.
. "$(dirname "$0")/e2e_lib.sh"
cd "$TOP" || exit 1
FX=tests/data/results-small.json
export SOURCE_DATE_EPOCH=1700000000

# --- design-review report --------------------------------------------------------------------------------
expect_exit 0 "render design-review" "$RBS" render "$FX" -o "$T/r.pdf"
expect_out "wrote .*r.pdf \([0-9]+ pages, [0-9]+ figures" "render prints pages and figures"
"$RBS" render "$FX" --list >"$T/list.txt" 2>&1
want=$(awk -F'\t' '$1=="pages"{print $2}' "$T/list.txt")
got=$(pdfinfo "$T/r.pdf" 2>/dev/null | awk '/^Pages:/{print $2}')
[ -n "$want" ] && [ "$want" = "$got" ] && ok "page count $got matches the layout of the template" || nok "pages: pdfinfo $got, layout $want"

if qpdf --check "$T/r.pdf" >"$T/qpdf.txt" 2>&1; then ok "qpdf --check passes"; else nok "qpdf --check: $(tail -3 "$T/qpdf.txt")"; fi

# fonts: every font embedded
pdffonts "$T/r.pdf" 2>/dev/null | tail -n +3 >"$T/fonts.txt"
nf=$(wc -l <"$T/fonts.txt")
nemb=$(awk '{ if ($(NF-4) == "yes") c++ } END { print c + 0 }' "$T/fonts.txt")
[ "$nf" -ge 1 ] && [ "$nf" = "$nemb" ] && ok "all $nf fonts embedded" || nok "fonts: $nemb of $nf embedded"

# outline: every entry has a target page inside the document, and as many entries as the layout says
qpdf --json --json-key=outlines "$T/r.pdf" >"$T/outl.json" 2>/dev/null
nout=$(grep -c '"destpageposfrom1"' "$T/outl.json")
nnull=$(grep -c '"destpageposfrom1": null' "$T/outl.json")
maxp=$(grep -o '"destpageposfrom1": [0-9]*' "$T/outl.json" | awk '{ if ($2 > m) m = $2 } END { print m + 0 }')
wantout=$(grep -c '^outline' "$T/list.txt")
[ "$nout" -gt 10 ] && [ "$nnull" = 0 ] && [ "$maxp" -le "$got" ] && [ "$nout" = "$wantout" ] &&
    ok "outline: $nout entries, each pointing at a page (<= $got)" || nok "outline: $nout entries ($wantout expected), $nnull without page, max page $maxp"
grep -q '"title": "Summary"' "$T/outl.json" && grep -q '"title": "Warnings"' "$T/outl.json" && grep -q '"title": "Figure 1: ' "$T/outl.json" &&
    ok "outline names sections and figures" || nok "outline lacks Summary/Warnings/Figure 1"

# document info
pdfinfo "$T/r.pdf" 2>/dev/null >"$T/info.txt"
grep -q '^Creator: *rbsreport ' "$T/info.txt" && grep -q '^Title: *pump-default' "$T/info.txt" && grep -q '^Keywords: ' "$T/info.txt" &&
    grep -q '^Subject: ' "$T/info.txt" && ok "document info: title, subject, keywords, creator" || nok "document info: $(head -5 "$T/info.txt")"
grep -q 'CreationDate: *Tue Nov 14 22:13:20 2023' "$T/info.txt" && ok "creation date from SOURCE_DATE_EPOCH" || nok "creation date: $(grep Creation "$T/info.txt")"

# the event numbers of both methods appear in the text (values from the fixture, one decimal)
pdftotext -layout "$T/r.pdf" "$T/r.txt" 2>/dev/null
missing=""
for key in critical_speed bifurcation_speed oil_whirl_speed stability_threshold; do
    for v in $(grep -o "\"$key\": [-0-9.e+]*" "$FX" | awk '{print $2}'); do
        s=$(printf '%.1f' "$v")
        grep -q -- "$s" "$T/r.txt" || missing="$missing $key=$s"
    done
done
[ -z "$missing" ] && ok "every event value is in the PDF text" || nok "event values missing from the text:$missing"
grep -q "Ω" "$T/r.txt" && grep -q "ε" "$T/r.txt" && grep -q "τ" "$T/r.txt" && ok "Greek letters extract as text (Ω ε τ)" || nok "Greek letters not in the text"
grep -q "STAND-IN, NOT CFD" "$T/r.txt" && ok "stand-in notice printed" || nok "stand-in notice missing"
grep -q "engineering choices" "$T/r.txt" && ok "engineering-choices note printed" || nok "engineering-choices note missing"
grep -q "1970\|2023-11-14" "$T/r.txt" && ok "title page date from SOURCE_DATE_EPOCH" || nok "date not on the title page"
grep -q "Dormand–Prince 5(4)" "$T/r.txt" && ok "methods page names the integrator" || nok "integrator not named"
# issue 23: one name per quantity — "the located loss of synchronous stability" (never a bare "located loss"),
# "the bifurcation point" (never "grid bifurcation point"); the operating range is minimum to maximum continuous
# speed (never "operating range ... minimum continuous to trip")
names=$(tr '\n' ' ' <"$T/r.txt" | sed 's/  */ /g' | python3 -c '
import re, sys
t = sys.stdin.read()
bad = []
bare = [m.start() for m in re.finditer(r"located loss(?! of synchronous stability)", t)]
if bare: bad.append("bare located loss x%d: %s" % (len(bare), t[bare[0] - 40:bare[0] + 40]))
if "grid bifurcation point" in t: bad.append("grid bifurcation point")
m = re.search(r"operating range[^.;]{0,40}minimum continuous to trip", t)
if m: bad.append("operating range called min-trip: " + m.group(0))
print("; ".join(bad))')
[ -z "$names" ] && ok "one name per quantity (located loss of synchronous stability, bifurcation point, operating range)" ||
    nok "names: $names"
# issue 23: the sweep's settings once (the methods section), not in every caption (whose form was "Variant X;
# sweep A–B rad/s ...; N revolutions per speed, the first M discarded as transient ...; Dormand–Prince 5(4) ...")
n_dp=$(grep -o "Dormand–Prince" "$T/r.txt" | wc -l)
n_cap=$(grep -o "revolutions per speed, the first" "$T/r.txt" | wc -l)
[ "$n_dp" = 1 ] && [ "$n_cap" = 0 ] && ok "the integrator stated once (the methods section), no caption repeats the sweep" ||
    nok "sweep boilerplate repeated: Dormand–Prince $n_dp times, caption form $n_cap times"
grep -Eq "Warnings" "$T/r.txt" && ok "warnings section present" || nok "warnings section missing"

# each figure page has ink in its plot area (upper part of the page below the margin)
inkfail=""
for p in $(awk -F'\t' '$1=="outline" && $3=="1" {print $2}' "$T/list.txt" | sort -un); do
    # 30 dpi grey: page 248 x 351 px; the figure area starts 20 mm (24 px) from the top, 170 mm wide
    pdftoppm -gray -r 30 -f "$p" -l "$p" -x 24 -y 26 -W 200 -H 110 "$T/r.pdf" "$T/ink" 2>/dev/null
    f=$(ls "$T"/ink*.pgm 2>/dev/null | head -1)
    if [ -z "$f" ]; then inkfail="$inkfail $p(no-image)"; continue; fi
    # non-white pixels (grey < 235) of the 200 x 110 crop; a blank page has none, a figure well over 1 %
    n=$(tail -c 22000 "$f" | od -An -tu1 -v | tr -s ' ' '\n' | awk '$1 != "" && $1 < 235 {c++} END {print c + 0}')
    rm -f "$T"/ink*.pgm
    [ "$n" -gt 300 ] || inkfail="$inkfail $p($n)"
done
[ -z "$inkfail" ] && ok "every figure page has ink in its plot area" || nok "figure pages without ink:$inkfail"

# figures are vector graphics with real text. Every word of every figure (tick labels, axis labels, titles,
# legends, event labels) that cairo's own PDF export of the same figure at the same 170 mm design width
# holds as text is found by pdftotext on the figure's report page (an independent text path: cairo's PDF
# surface vs our libharu canvas). A figure the fill layout laid out taller than its natural height (render
# --list: its design height against the export's page height) has axes with their own tick values: for it
# every word but the tick numbers.
"$RBS" figures "$FX" --list >"$T/flist.txt" 2>/dev/null
"$RBS" figures "$FX" --format pdf --width 170 -o "$T/vec" >/dev/null 2>&1
miss=""; nchk=0; nstretch=0
while IFS=$'\t' read -r id title; do
    p=$(awk -F'\t' -v t="$title" '$1=="outline" && $3=="1" { sub(/^Figure [0-9]+: /, "", $4); if ($4 == t) { print $2; exit } }' "$T/list.txt")
    [ -n "$p" ] || continue
    nchk=$((nchk + 1))
    dh=$(awk -F'\t' -v id="$id" '$1=="figure" && $3==id {print $5; exit}' "$T/list.txt")
    eh=$(pdfinfo "$T/vec/$id.pdf" 2>/dev/null | awk '/^Page size:/{print $5}')
    ticks='^$'
    awk -v a="$dh" -v b="$eh" 'BEGIN { exit !(a != "" && b != "" && (a - b) ^ 2 > 1) }' && { ticks='^[−0-9.×]+$'; nstretch=$((nstretch + 1)); }
    pdftotext "$T/vec/$id.pdf" - 2>/dev/null | tr -s ' \t' '\n\n' | grep -v '^$' | grep -Ev -- "$ticks" | sort -u >"$T/want.txt"
    pdftotext -f "$p" -l "$p" "$T/r.pdf" - 2>/dev/null | tr -s ' \t' '\n\n' | grep -v '^$' | sort -u >"$T/have.txt"
    nw=$(wc -l <"$T/want.txt")
    lost=$(comm -23 "$T/want.txt" "$T/have.txt" | head -5 | tr '\n' ' ')
    [ "$nw" -gt 5 ] && [ -z "$lost" ] || miss="$miss $id(p$p, $nw words, missing: $lost)"
done <"$T/flist.txt"
[ "$nchk" -gt 10 ] && [ -z "$miss" ] && ok "every word of $nchk figures is searchable text on its report page ($nstretch grown to fill their page: tick numbers not compared)" || nok "figure text not found:$miss ($nchk figures checked)"
# axis labels written by the figure code, on the pages of their figures (subscripts extract inline)
fig_page() { awk -F'\t' -v t="$1" '$1=="outline" && $3=="1" && index($4, t) { print $2; exit }' "$T/list.txt"; }
lab_missing=""
check_labels() { # title-substring label...
    local p; p=$(fig_page "$1"); shift
    [ -n "$p" ] || { lab_missing="$lab_missing (no page)"; return; }
    pdftotext -f "$p" -l "$p" "$T/r.pdf" "$T/pt.txt" 2>/dev/null
    for l in "$@"; do grep -qF -- "$l" "$T/pt.txt" || lab_missing="$lab_missing p$p:'$l'"; done
}
check_labels "Bifurcation maps, VP" "Ω [rad/s]" "x1 = X1/C" "y1 = Y1/C" "x2 = X2/c" "y2 = Y2/c" "(a) disk, horizontal" "500" "1000"
check_labels "Amplitude against speed" "Ω [rad/s]" "Y1/C" "Y2/c" "1000" "VP, half peak-to-peak"
check_labels "Cascade of Y1 (disk), VP" "f / frot (order)" "Y1/C" "Ω [rad/s]" "0.5×" "1×" "2×" "1.0" "2.0" "3.0"
check_labels "Spectrum map of Y1" "f / frot" "Ω [rad/s]" "amplitude Y1/C" "10−1" "10−2"
check_labels "Campbell" "ωd [rad/s]" "log decrement δ" "δ [−]" "Ω [rad/s]"
check_labels "Ω = 790 rad/s, VP" "t Ω / 2π (revolutions)" "x1 = X1/C" "(d) disk phase" "f / frot"
check_labels "response surfaces" "ω = Ω/Ωref" "(c) swirl ratio τ"
[ -z "$lab_missing" ] && ok "axis labels and ticks of bifurcation, amplitude, cascade, spectrum-map, Campbell, speed-panel and surface figures extract as text" || nok "labels missing:$lab_missing"

# what is still raster: only the intended image layers (heat maps, one-colour point-cloud masks, the colour
# bar's gradient strip), none of the size of a whole figure (>= 80 % of the 482 pt text width), and none on
# the pages of line and marker figures (amplitude, cascades, Campbell, speed panels)
pdfimages -list "$T/r.pdf" 2>/dev/null | tail -n +3 >"$T/img.txt"
big=$(awk '$3 == "image" && $4 > 1 && $5 > 1 && $4 / $13 * 72 > 0.8 * 482 {c++} END {print c + 0}' "$T/img.txt")
noflate=$(awk '$9 != "image" {c++} END {print c + 0}' "$T/img.txt")
rpages=""
for t in "Amplitude against speed" "Cascade of Y1 (disk), VP" "Cascade of Y2 (journal), traditional" "Ω = 290 rad/s, VP" "Ω = 1490 rad/s, traditional"; do
    p=$(fig_page "$t")
    [ -n "$p" ] && awk -v p="$p" '$1 == p {f = 1} END {exit !f}' "$T/img.txt" && rpages="$rpages $p"
done
nimg=$(awk '$3 == "image" {c++} END {print c + 0}' "$T/img.txt")
[ "$big" = 0 ] && [ -z "$rpages" ] && ok "$nimg image layers, none of figure size, none on line/marker figure pages" || nok "images: $big of figure size; raster on pages$rpages"
# poppler reads the document without complaint (the repaired ToUnicode CMap: no "Invalid 'begincidrange'")
{ pdftotext "$T/r.pdf" /dev/null; pdftoppm -r 20 -png "$T/r.pdf" "$T/pp"; } >"$T/poppler.txt" 2>&1
grep -qi "error\|invalid\|warning" "$T/poppler.txt" && nok "poppler complains: $(head -3 "$T/poppler.txt")" || ok "pdftotext and pdftoppm read the report without a syntax error or warning"
rm -f "$T"/pp*.png

# reproducible: a second render with the same SOURCE_DATE_EPOCH is byte-identical
"$RBS" render "$FX" -o "$T/r2.pdf" >/dev/null 2>&1
cmp -s "$T/r.pdf" "$T/r2.pdf" && ok "two renders with the same SOURCE_DATE_EPOCH are byte-identical" || nok "renders differ"
SOURCE_DATE_EPOCH=1800000000 "$RBS" render "$FX" -o "$T/r3.pdf" >/dev/null 2>&1
cmp -s "$T/r.pdf" "$T/r3.pdf" && nok "a different SOURCE_DATE_EPOCH gives the same bytes" || ok "the date is part of the bytes"

# default output next to results.json
mkdir -p "$T/d" && cp "$FX" "$T/d/results.json"
expect_exit 0 "render default output DIR/report.pdf" "$RBS" render "$T/d/results.json"
[ -s "$T/d/report.pdf" ] && ok "DIR/report.pdf written" || nok "DIR/report.pdf missing"
ls -a "$T/d" | grep -q '^\.report\.pdf\.' && nok "temporary file left behind" || ok "no temporary file left"

# --- other templates ---------------------------------------------------------------------------------------
expect_exit 0 "render nightly" "$RBS" render "$FX" --template nightly -o "$T/n.pdf"
np=$(pdfinfo "$T/n.pdf" 2>/dev/null | awk '/^Pages:/{print $2}')
[ -n "$np" ] && [ "$np" -le 2 ] && [ "$np" -lt "$got" ] && ok "nightly is 1-2 pages ($np < $got)" || nok "nightly pages $np"
pdftotext "$T/n.pdf" - 2>/dev/null >"$T/n.txt"
grep -q "Exit status 0 — no baseline was supplied" "$T/n.txt" && ok "nightly without a baseline says so and implies exit 0" || nok "nightly text: $(head -c 300 "$T/n.txt")"
grep -q "Figure 1\." "$T/n.txt" && nok "nightly without a regression shows a figure" || ok "nightly without a regression shows no figure"
# paper: journal sizes, several figures to a page, short captions, the amplitude and spectrum maps and both
# methods' speed panels
"$RBS" render "$FX" --template paper --list >"$T/plist.txt" 2>&1
expect_exit 0 "render paper" "$RBS" render "$FX" --template paper -o "$T/p.pdf"
pp=$(pdfinfo "$T/p.pdf" 2>/dev/null | awk '/^Pages:/{print $2}')
pf=$(awk -F'\t' '$1=="figures"{print $2}' "$T/plist.txt")
[ -n "$pp" ] && [ -n "$pf" ] && [ "$((2 * pp))" -le "$pf" ] && ok "paper: several figures to a page ($pf figures on $pp pages)" || nok "paper: $pp pages for $pf figures"
pmiss=""
for t in ": Amplitude against speed" ": Spectrum map of Y1" ": Spectrum map of Y2" ": Cascade of Y[12] " \
    ": Ω = [0-9]+ rad/s, VP method" ": Ω = [0-9]+ rad/s, traditional method"; do
    grep -Eq -- "$t" "$T/plist.txt" || pmiss="$pmiss '$t'"
done
[ -z "$pmiss" ] && ok "paper has the amplitude, spectrum-map, cascade figures and both methods' speed panels" || nok "paper lacks$pmiss"
pdftotext "$T/p.pdf" - 2>/dev/null >"$T/p.txt"
grep -q "Dormand\|discarded as transient\|relative tolerance" "$T/p.txt" && nok "paper captions carry the design-review boilerplate" || ok "paper captions are short (no simulation boilerplate)"
# two 85 mm column figures side by side: their captions start 85 mm + the 5 mm gutter apart on one line
side=0
for p in $(seq 1 "$pp"); do
    pdftotext -bbox -f "$p" -l "$p" "$T/p.pdf" - 2>/dev/null | grep '>Figure<' | sed 's/.*xMin="\([0-9.]*\)" yMin="\([0-9.]*\)".*/\1 \2/' >"$T/cap.txt"
    side=$((side + $(awk '{ x[NR] = $1; y[NR] = $2 } END { for (i = 1; i <= NR; i++) for (j = 1; j <= NR; j++)
        if (i != j && (y[i] - y[j]) ^ 2 < 0.01 && ((x[j] - x[i]) - 90 * 72 / 25.4) ^ 2 < 0.25) c++; print c + 0 }' "$T/cap.txt")))
done
[ "$side" -ge 3 ] && ok "paper: $side pairs of 85 mm figures side by side (captions 90 mm apart)" || nok "paper: $side side-by-side pairs"
# the paper's Table 2 reference column for paper-geometry, by content: the paper's values (Machines 2022,
# Table 2: VP 300 / 880 / 1400, traditional 300 / 710 / 1360 rad/s) with their rpm in the event rows
python3 tests/results_json.py set "$FX" report.reference '"paper-table-2"' >"$T/pg.json"
"$RBS" render "$T/pg.json" -o "$T/pg.pdf" >/dev/null 2>&1
pdftotext -layout "$T/pg.pdf" - 2>/dev/null >"$T/pg.txt"
t2() { awk -v v="$1" 'BEGIN { printf "%.1f (%.0f)", v, v * 60 / (2 * 3.14159265358979) }'; }
miss=""
for row in "first critical speed:300:300" "bifurcation point:880:710" "oil-film instability:1400:1360"; do
    IFS=: read -r name vp tr <<<"$row"
    grep -E "^$name " "$T/pg.txt" | grep -qF -- "$(t2 "$vp")   $(t2 "$tr")" ||
        grep -E "^$name " "$T/pg.txt" | grep -Eq -- "$(t2 "$vp" | sed 's/[()]/\\&/g') +$(t2 "$tr" | sed 's/[()]/\\&/g')\$" ||
        miss="$miss $name"
done
grep -q "paper VP" "$T/pg.txt" && grep -q "paper trad\." "$T/pg.txt" && grep -q "the last two columns are the paper's Table 2" "$T/pg.txt" &&
    [ -z "$miss" ] && ok "paper-geometry: Table 2 reference columns hold the paper's values (rad/s and rpm)" || nok "paper-geometry Table 2 column:$miss"
pdftotext -layout "$T/r.pdf" - 2>/dev/null | grep -q "paper VP" && nok "pump-default shows the paper's Table 2 column" || ok "other variants have no Table 2 column"
# the table follows the variant's [report] reference, never its name
python3 tests/results_json.py set "$FX" variant.name '"paper-geometry"' >"$T/pn.json"
"$RBS" render "$T/pn.json" -o "$T/pn.pdf" >/dev/null 2>&1
pdftotext -layout "$T/pn.pdf" - 2>/dev/null | grep -q "paper VP" && nok "a variant named paper-geometry without report.reference shows Table 2" ||
    ok "the name paper-geometry alone does not bring in Table 2 (report.reference does)"
python3 tests/results_json.py set "$FX" report.reference '"table-3"' >"$T/pb.json"
expect_exit 2 "render of an unknown report.reference" "$RBS" render "$T/pb.json" -o "$T/pb.pdf"
expect_err "report.reference.*paper-table-2" "the error names the key and the allowed value"
RBS_TEMPLATE_DIR=$T/tmpl; mkdir -p "$RBS_TEMPLATE_DIR"; printf 'section summary\nfigure amplitude\n' >"$RBS_TEMPLATE_DIR/mine.tmpl"
RBS_TEMPLATE_DIR=$RBS_TEMPLATE_DIR expect_exit 0 "template found through RBS_TEMPLATE_DIR" "$RBS" render "$FX" --template mine -o "$T/m.pdf"

# --- errors ------------------------------------------------------------------------------------------------
printf '# test\nsection summary\nsection sumary\n' >"$T/bad.tmpl"
expect_exit 2 "unknown section in a template" "$RBS" render "$FX" --template "$T/bad.tmpl" -o "$T/x.pdf"
expect_err "^rbsreport: .*bad.tmpl:3: unknown section \"sumary\"; allowed: title summary" "message names file:line and the allowed names"
printf 'figure bifurcashun\n' >"$T/bad2.tmpl"
expect_exit 2 "unknown figure in a template" "$RBS" render "$FX" --template "$T/bad2.tmpl" -o "$T/x.pdf"
expect_err "bad2.tmpl:1: unknown figure \"bifurcashun\"; allowed: bifurcation" "figure message names file:line"
expect_exit 2 "unknown template name" "$RBS" render "$FX" --template nosuch -o "$T/x.pdf"
expect_err "^rbsreport: template \"nosuch\" not found" "unknown template message"
[ -e "$T/x.pdf" ] && nok "output written on error" || ok "nothing written on error"
printf '{"tool_version": 3}' >"$T/bad.json"
expect_exit 2 "malformed results" "$RBS" render "$T/bad.json" -o "$T/x.pdf"
expect_err "^rbsreport: .*bad.json: tool_version: expected a string" "results error names the JSON path"
expect_exit 2 "missing results file" "$RBS" render "$T/none.json"
expect_exit 1 "unwritable output folder" "$RBS" render "$FX" -o "$T/no/such/dir/r.pdf"
expect_exit 2 "render without arguments" "$RBS" render

# --- figures -----------------------------------------------------------------------------------------------
expect_exit 0 "figures --format svg" "$RBS" figures "$FX" --format svg -o "$T/svg"
nsvg=$(ls "$T"/svg/*.svg 2>/dev/null | wc -l)
"$RBS" figures "$FX" --list >"$T/flist.txt" 2>/dev/null
nfig=$(wc -l <"$T/flist.txt")
[ "$nsvg" -gt 10 ] && [ "$nsvg" = "$nfig" ] && ok "one SVG per figure ($nsvg)" || nok "SVG count $nsvg, figures $nfig"
bad=""
for f in "$T"/svg/*.svg; do rsvg-convert "$f" -o "$T/svg.png" 2>/dev/null || bad="$bad $(basename "$f")"; done
[ -z "$bad" ] && ok "every SVG parses (rsvg-convert)" || nok "SVG not parsed:$bad"
expect_exit 0 "figures --format pdf" "$RBS" figures "$FX" --format pdf --width 85 -o "$T/pdf"
bad=""
for f in "$T"/pdf/*.pdf; do pdfinfo "$f" >/dev/null 2>&1 || bad="$bad $(basename "$f")"; done
[ -z "$bad" ] && [ "$(ls "$T"/pdf/*.pdf | wc -l)" = "$nfig" ] && ok "every PDF figure parses (pdfinfo)" || nok "PDF figures not parsed:$bad"
w=$(pdfinfo "$T/pdf/amplitude.pdf" 2>/dev/null | awk '/^Page size:/{print $3}')
awk -v w="$w" 'BEGIN { exit !(w > 240.5 && w < 241.5) }' && ok "85 mm PDF figure is 241 pt wide" || nok "PDF width $w pt"
pdffonts "$T/pdf/amplitude.pdf" 2>/dev/null | tail -n +3 | awk '{ if ($(NF-4) != "yes") bad = 1 } END { exit bad }' && ok "PDF figure fonts embedded" || nok "PDF figure font not embedded"
expect_exit 0 "figures --format png --dpi 150 --width 85" "$RBS" figures "$FX" --format png --dpi 150 --width 85 --only amplitude -o "$T/png"
png_w() { od -An -tu1 -j16 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }'; }
pw=$(png_w "$T/png/amplitude.png")
[ "$pw" = 502 ] && ok "PNG is 502 px wide (85 mm at 150 dpi)" || nok "PNG width $pw, expected 502"
expect_exit 0 "figures png at 300 dpi, 170 mm" "$RBS" figures "$FX" --format png --dpi 300 --width 170 --only bifurcation-vp -o "$T/png"
pw=$(png_w "$T/png/bifurcation-vp.png")
[ "$pw" = 2008 ] && ok "PNG is 2008 px wide (170 mm at 300 dpi)" || nok "PNG width $pw, expected 2008"
mkdir -p "$T/fd" && cp "$FX" "$T/fd/results.json"
expect_exit 0 "figures default folder DIR/figures" "$RBS" figures "$T/fd/results.json" --format png --dpi 60 --only campbell
[ -s "$T/fd/figures/campbell.png" ] && ok "DIR/figures/campbell.png written" || nok "default figures folder"
expect_exit 2 "figures: bad format" "$RBS" figures "$FX" --format jpg
expect_err "^rbsreport: figures: --format \"jpg\"" "bad format message"
expect_exit 2 "figures: bad width" "$RBS" figures "$FX" --format png --width 5
expect_exit 2 "figures: unknown figure" "$RBS" figures "$FX" --format png --only nope
expect_err "unknown figure \"nope\"" "unknown figure message"
expect_exit 2 "figures: missing --format" "$RBS" figures "$FX"
