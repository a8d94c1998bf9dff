#!/usr/bin/env bash
# e2e_text_boxes.sh — issue 23, no text outside its box: the document layer counts every piece of text drawn
# wider than its box (a table cell less its padding, a paragraph's line, text past the right margin of the text
# area; src/render/pdfdoc.c) and `render --list` prints the count as "text_overflow N first"; it is 0 for the
# design reviews of pump-default, pump-short-bearing and pump-api610 with each of its review cases (coarse
# sweeps); a render warns on stderr only when text overflows. A planted 127-character name without a space (the
# longest [report] prepared allows: before, drawn past the right margin, 4 pieces counted) is cut inside the
# text width. The counter itself: tests/test_pdfdoc.c (test_overflow).
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --threads 2 --quiet"
cd "$T" || exit 1
for v in pump-default pump-short-bearing pump-api610; do
    expect_exit 0 "run $v (coarse)" "$RBS" run "$V/$v.ini" -o "$T/out" --template design-review $SWEEP
done
n=0
for j in "$T"/out/pump-default/results.json "$T"/out/pump-short-bearing/results.json \
    "$T"/out/pump-api610/results.json "$T"/out/pump-api610/cases/*/results.json; do
    [ -f "$j" ] || continue
    line=$("$RBS" render "$j" --list | awk -F'\t' '$1 == "text_overflow"')
    n=$((n + 1))
    name=${j#"$T/out/"}
    case "$line" in
    "text_overflow	0	") ok "no text outside its box: ${name%/results.json}" ;;
    *) nok "text outside its box in ${name%/results.json}: ${line:-no text_overflow line}" ;;
    esac
done
[ "$n" -ge 8 ] && ok "$n design reviews checked (pump-api610 with its cases)" || nok "only $n design reviews found"
# a planted overflow: the longest prepared name the input allows, one word
mkdir -p "$T/long"
python3 - "$T/out/pump-default/results.json" "$T/long/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.setdefault("report", {})["prepared"] = "W" * 127
json.dump(d, open(sys.argv[2], "w"))
PY
cp "$T/out/pump-default/results.bin" "$T/long/" 2>/dev/null
line=$("$RBS" render "$T/long/results.json" --list | awk -F'\t' '$1 == "text_overflow"')
"$RBS" render "$T/long/results.json" -o "$T/long.pdf" >/dev/null 2>"$T/err"
ws=$(pdftotext "$T/long.pdf" - 2>/dev/null | grep -o 'WWWWWW*' | awk '{ n += length($0) } END { print n + 0 }')
[ "$line" = "text_overflow	0	" ] && [ ! -s "$T/err" ] && [ "$ws" -ge 127 ] &&
    ok "a 127-character word is cut inside the text width (text_overflow 0, $ws W's on the pages)" ||
    nok "the long word: '$line', stderr '$(cat "$T/err")', $ws W's"
"$RBS" render "$T/out/pump-default/results.json" -o "$T/plain.pdf" >/dev/null 2>"$T/err0"
[ ! -s "$T/err0" ] && ok "no warning when every text fits" || nok "unexpected stderr: $(cat "$T/err0")"
