#!/usr/bin/env bash
# End-to-end tests of honest figures on the committed fixture tests/data/results-small.json: the VP and
# traditional bifurcation maps and cascades share their axes (same tick labels by pdftotext), the whirl
# figure exists with its panels and caption, the spectrum map's caption names the least-stable mode, and
# PNG exports carry their resolution (a pHYs chunk with a valid CRC, parsed by python3's zlib); at 85
# and 170 mm no two words overlap, the speed panel is a column figure, and the exports stay compact.
. "$(dirname "$0")/e2e_lib.sh"
cd "$TOP" || exit 1
FX=tests/data/results-small.json
export SOURCE_DATE_EPOCH=1700000000

expect_exit 0 "figures --format pdf" "$RBS" figures "$FX" --format pdf -o "$T/pdf"
# reproducible figure PDFs: the creation date is SOURCE_DATE_EPOCH's (cairo wrote the clock's), so a second
# export a clock second later is the same bytes, and the date is 2023-11-14 22:13:20 UTC
sleep 1.1
"$RBS" figures "$FX" --format pdf --only events -o "$T/pdf2" >/dev/null 2>&1
cmp -s "$T/pdf/events.pdf" "$T/pdf2/events.pdf" && ok "figure PDFs: two exports with SOURCE_DATE_EPOCH are the same bytes" ||
    nok "figure PDFs: two exports with SOURCE_DATE_EPOCH differ"
pdfinfo "$T/pdf/events.pdf" 2>/dev/null | grep -q "^CreationDate: *Tue Nov 14 22:13:20 2023 UTC" &&
    ok "figure PDF creation date from SOURCE_DATE_EPOCH" ||
    nok "figure PDF creation date: $(pdfinfo "$T/pdf/events.pdf" 2>/dev/null | grep CreationDate)"
# numbers of the axes, sorted (tick labels; the title words are the same apart from the method)
# (horizontal words only: the event lines' labels are rotated and differ between the methods by design)
ticks() {
    pdftotext -bbox "$1" - 2>/dev/null | python3 -c '
import re, sys
out = []
for m in re.finditer(r"<word xMin=\"([0-9.]+)\" yMin=\"([0-9.]+)\" xMax=\"([0-9.]+)\" yMax=\"([0-9.]+)\">([^<]*)</word>", sys.stdin.read()):
    x0, y0, x1, y1 = map(float, m.groups()[:4])
    if x1 - x0 >= y1 - y0 and re.fullmatch(r"[\u2212-]?[0-9]+(\.[0-9]+)?", m.group(5)):
        out.append(m.group(5))
print(" ".join(sorted(out)))'
}
for fig in bifurcation cascade-y1 cascade-y2; do
    a=$T/pdf/$fig-vp.pdf b=$T/pdf/$fig-traditional.pdf
    if [ -f "$a" ] && [ -f "$b" ]; then
        ta=$(ticks "$a") tb=$(ticks "$b")
        [ -n "$ta" ] && [ "$ta" = "$tb" ] && ok "$fig: VP and traditional on the same axes ($(echo "$ta" | wc -w) tick labels)" \
            || nok "$fig: tick labels differ: VP '$ta' / traditional '$tb'"
    else
        nok "$fig: $a or $b missing"
    fi
done

# the whirl figure: both panels, its legend, and a caption with its significance rule
if [ -f "$T/pdf/whirl.pdf" ]; then
    pdftotext "$T/pdf/whirl.pdf" "$T/whirl.txt" 2>/dev/null
    grep -q "dominant sub-synchronous" "$T/whirl.txt" && grep -q "least-stable mode" "$T/whirl.txt" \
        && grep -q "journal" "$T/whirl.txt" && ok "whirl figure has its panels and legend" || nok "whirl figure text: $(head -c 300 "$T/whirl.txt")"
else
    nok "no whirl figure among the exports: $(ls "$T/pdf" | tr '\n' ' ')"
fi
"$RBS" figures "$FX" --list >"$T/list.txt" 2>&1
grep -q "whirl" "$T/list.txt" && ok "figures --list names the whirl figure" || nok "figures --list: $(head -c 300 "$T/list.txt")"
grep -q "templates\|whirl" templates/design-review.tmpl && grep -q "^figure whirl" templates/design-review.tmpl \
    && ok "the design review includes the whirl figure" || nok "design-review.tmpl has no 'figure whirl'"
expect_exit 0 "render design-review" "$RBS" render "$FX" -o "$T/r.pdf"
pdftotext "$T/r.pdf" "$T/r.txt" 2>/dev/null
tr '\n' ' ' <"$T/r.txt" | grep -q "least-stable mode (smallest log decrement)" && ok "spectrum-map caption names the least-stable mode" \
    || nok "spectrum-map caption does not name the least-stable mode"
tr '\n' ' ' <"$T/r.txt" | grep -q "Whirl tracked against speed" && ok "the report has the whirl figure's caption" \
    || nok "the report has no whirl caption"

# PNG resolution: pHYs right after IHDR, pixels per metre = dpi / 0.0254, unit metre, valid CRC
expect_exit 0 "figures --format png --dpi 137" "$RBS" figures "$FX" --format png --dpi 137 -o "$T/png"
png=$T/png/amplitude.png
if python3 - "$png" 137 >"$T/phys.txt" 2>&1 <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
dpi = float(sys.argv[2])
assert data[:8] == b"\x89PNG\r\n\x1a\n", "signature"
pos, chunks = 8, []
while pos < len(data):
    n, = struct.unpack(">I", data[pos:pos + 4])
    typ = data[pos + 4:pos + 8]
    body = data[pos + 8:pos + 8 + n]
    crc, = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
    assert zlib.crc32(typ + body) & 0xffffffff == crc, "bad CRC in %r" % typ
    chunks.append((typ, body))
    pos += 12 + n
names = [c[0] for c in chunks]
assert names[0] == b"IHDR" and names[-1] == b"IEND", names
assert names.count(b"pHYs") == 1 and names.index(b"pHYs") < names.index(b"IDAT"), names
x, y, unit = struct.unpack(">IIB", chunks[names.index(b"pHYs")][1])
want = round(dpi / 0.0254)
assert x == y == want and unit == 1, (x, y, unit, want)
print("pHYs %d px/m = %.2f dpi" % (x, x * 0.0254))
PY
then ok "PNG carries its resolution: $(cat "$T/phys.txt")"; else nok "PNG pHYs: $(tail -3 "$T/phys.txt")"; fi
if command -v identify >/dev/null 2>&1; then
    d=$(identify -units PixelsPerInch -format '%x' "$png" 2>/dev/null)
    case $d in 137*|136.9*) ok "identify reports $d dpi" ;; *) nok "identify reports '$d', expected 137" ;; esac
fi

# Campbell: every speed interval where the least log decrement over all modes changes sign (derived here
# from results.json, independently of the figure code) has a crossing listed in the caption, near that
# interval; the threshold names are horizontal words (the legend), not rotated labels over the data.
tr '\n' ' ' <"$T/r.txt" | grep -o "Crossings of δ = 0:[^()]*([^)]*)[^C]*" | head -1 | sed "s/ rbsreport [0-9][^ ]* — .*//" >"$T/cross.txt"
if python3 - "$FX" "$T/cross.txt" >"$T/cross.out" 2>&1 <<'PY'
import json, re, sys
d = json.load(open(sys.argv[1]))
cap = open(sys.argv[2]).read()
assert cap.startswith("Crossings of δ = 0:"), "no crossing list in the Campbell caption: %r" % cap[:200]
label = {"vp": "VP", "traditional": "traditional"}
parts = re.split(r"\b(VP|traditional): ", cap)
listed = {parts[i]: [float(v) for v in re.findall(r"mode \d+ at ([0-9.]+) rad/s", parts[i + 1])]
          for i in range(1, len(parts) - 1, 2)}
total = 0
for key, m in d["methods"].items():
    md = m.get("modes") or []
    lo = [min(x["logdec"]) if x["logdec"] else None for x in md]
    for i in range(len(lo) - 1):
        if lo[i] is None or lo[i + 1] is None or (lo[i] >= 0) == (lo[i + 1] >= 0):
            continue
        a, b = md[i]["speed"], md[i + 1]["speed"]
        got = listed.get(label[key], [])
        assert any(a - 1e-6 <= s <= b + 1e-6 for s in got), "%s: sign change of min δ in [%g, %g] not listed in %s" % (key, a, b, got)
        total += 1
assert total >= 1, "fixture has no crossing"
print("%d sign changes of the least log decrement, each listed" % total)
PY
then ok "Campbell caption lists the δ = 0 crossings: $(cat "$T/cross.out")"; else nok "Campbell crossings: $(tail -2 "$T/cross.out")"; fi
expect_exit 0 "figures campbell as pdf" "$RBS" figures "$FX" --format pdf -o "$T/pdf"
if pdftotext -bbox "$T/pdf/campbell.pdf" - 2>/dev/null | python3 -c '
import re, sys
words = [(float(a), float(b), float(c), float(d2), w) for a, b, c, d2, w in re.findall(r"<word xMin=\"([0-9.]+)\" yMin=\"([0-9.]+)\" xMax=\"([0-9.]+)\" yMax=\"([0-9.]+)\">([^<]*)</word>", sys.stdin.read())]
th = [w for w in words if w[4] == "threshold"]
modes = [w for w in words if w[4] == "mode"]
assert th and all(w[2] - w[0] > w[3] - w[1] for w in th), th
assert len(modes) >= 2, "no mode labels"
'; then ok "Campbell: threshold names horizontal (legend), modes labelled"; else nok "Campbell: threshold labels rotated over the data or modes unlabelled"; fi

# Speed panels: a period-1 time history spans at most 5 revolutions
# (its revolution tick labels), the caption says how many are shown; zoomed orbits are marked "zoomed"
# and the caption says the circle is then outside the window.
tr '\n' ' ' <"$T/r.txt" | grep -o "motion classified period-1: (a, b) time histories of y1, y2 over the last [0-9]* of" \
    | awk '{ n++; if ($(NF-1) + 0 > 5 || $(NF-1) + 0 < 1) bad++ } END { exit !(n > 0 && bad == 0) }' \
    && ok "period-1 captions: at most 5 revolutions shown" || nok "period-1 captions do not limit the revolutions"
p1=""
for f in "$T"/pdf/speed-*.pdf; do
    # the motion class is printed in the Poincaré panel; the time-history tick labels are the integers
    # above the orbit panel's title "(c)" (revolution numbers; the speed in the titles left out)
    pdftotext "$f" - 2>/dev/null | grep -q "^period-1 (" || continue
    speed=$(basename "$f" .pdf | sed 's/.*-//')
    span=$(pdftotext -bbox "$f" - 2>/dev/null | SPEED=$speed python3 -c '
import os, re, sys
t = sys.stdin.read()
H = min(float(y) for y in re.findall(r"<word xMin=\"[0-9.]+\" yMin=\"([0-9.]+)\" xMax=\"[0-9.]+\" yMax=\"[0-9.]+\">\(c\)</word>", t))
v = [int(w) for y, y1, w in re.findall(r"<word xMin=\"[0-9.]+\" yMin=\"([0-9.]+)\" xMax=\"[0-9.]+\" yMax=\"([0-9.]+)\">([0-9]+)</word>", t)
     if 15 < float(y) < H and float(y1) - float(y) > 5 and w != os.environ["SPEED"]]  # below the titles, no subscripts
print(max(v) - min(v) if v else -1)')
    p1="$p1 $(basename "$f" .pdf):$span"
    [ "$span" -ge 1 ] && [ "$span" -le 5 ] || { nok "$(basename "$f"): period-1 history spans $span revolutions"; p1=bad; break; }
done
[ -n "$p1" ] && [ "$p1" != bad ] && ok "period-1 time histories span at most 5 revolutions:$p1"
[ "$p1" = "" ] && nok "no period-1 speed panel in the fixture"
zoomed=$(for f in "$T"/pdf/speed-*.pdf; do pdftotext "$f" - 2>/dev/null; done | grep -c "zoom")
zoomedw=$(for f in "$T"/pdf/speed-*.pdf; do pdftotext "$f" - 2>/dev/null; done | grep -c "zoomed")
[ "$zoomed" = "$zoomedw" ] && tr '\n' ' ' <"$T/r.txt" | grep -q "else zoomed (marked \"zoomed\"; the circle is then outside the window)" \
    && ok "zoomed orbits marked \"zoomed\" ($zoomedw panels) and the caption says so" || nok "zoomed orbits: $zoomedw of $zoomed marks say zoomed, or the caption promises a circle"

# Journal sizes: at 85 mm (a column) and 170 mm (the page) no two words of a figure overlap (labels,
# legends, titles and tick labels by their pdftotext boxes) and every word is on the page; a speed panel
# in a column is a column figure, not an 85 × 238 mm strip.
cat >"$T/words.py" <<'PY'
import re, subprocess, sys
bad = []
for f in sys.argv[1:]:
    t = subprocess.run(["pdftotext", "-bbox", f, "-"], capture_output=True, text=True).stdout
    pw, ph = map(float, re.search(r'<page width="([0-9.]+)" height="([0-9.]+)"', t).groups())
    w = [(float(a), float(b), float(c), float(d), s) for a, b, c, d, s in re.findall(
        r'<word xMin="([0-9.]+)" yMin="([0-9.]+)" xMax="([0-9.]+)" yMax="([0-9.]+)">([^<]*)</word>', t)]
    for i, a in enumerate(w):
        if a[0] < -0.5 or a[1] < -0.5 or a[2] > pw + 0.5 or a[3] > ph + 0.5:
            bad.append("%s: '%s' off the page" % (f.split("/")[-1], a[4]))
        for b in w[i + 1:]:
            if min(a[2], b[2]) - max(a[0], b[0]) > 0.8 and min(a[3], b[3]) - max(a[1], b[1]) > 0.8:
                bad.append("%s: '%s' over '%s'" % (f.split("/")[-1], a[4], b[4]))
print("%d figures, %d overlaps%s" % (len(sys.argv) - 1, len(bad), (": " + "; ".join(bad[:6])) if bad else ""))
sys.exit(1 if bad or len(sys.argv) < 10 else 0)
PY
for wmm in 85 170; do
    expect_exit 0 "figures --width $wmm --format pdf" "$RBS" figures "$FX" --format pdf --width $wmm -o "$T/w$wmm"
    if python3 "$T/words.py" "$T/w$wmm"/*.pdf >"$T/words$wmm.txt" 2>&1; then ok "$wmm mm: $(cat "$T/words$wmm.txt")"
    else nok "$wmm mm: $(cat "$T/words$wmm.txt")"; fi
done
sp=$(ls "$T"/w85/speed-*.pdf | head -1)
if [ -n "$sp" ] && pdfinfo "$sp" 2>/dev/null | awk '/Page size/ { w = $3; h = $5 } END { r = h / w; print w, h, r; exit !(w > 240 && w < 242 && r >= 1.2 && r <= 1.75) }' >"$T/sp.txt"; then
    ok "speed panel at 85 mm is a column figure ($(cat "$T/sp.txt") pt, h/w)"
else nok "speed panel at 85 mm: page $(cat "$T/sp.txt" 2>/dev/null) (expected 241 pt wide, 1.2-1.75 x as high)"; fi

# Compact exports: every SVG and PDF of the fixture stays small; the Campbell markers are one path per
# colour class, not one per mode (dense clouds as image layers: test_plot's test_export_compact).
expect_exit 0 "figures --format svg" "$RBS" figures "$FX" --format svg -o "$T/svg"
big=$(find "$T/svg" "$T/pdf" "$T/w85" -name '*.svg' -size +800k -o -name '*.pdf' -size +400k | tr '\n' ' ')
[ -z "$big" ] && ok "every SVG <= 800 KB and PDF <= 400 KB (largest $(ls -S "$T"/svg/*.svg | head -1 | xargs basename) $(( $(stat -c %s "$(ls -S "$T"/svg/*.svg | head -1)") / 1024 )) KB)" \
    || nok "exports too large: $big"
modes=$(python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
print(sum(len(x['logdec']) for m in d['methods'].values() for x in (m.get('modes') or [])))" "$FX")
cpaths=$(grep -c "<path" "$T/svg/campbell.svg")
[ "$cpaths" -lt $((modes + 100)) ] && ok "Campbell SVG: $cpaths paths for $modes mode markers" \
    || nok "Campbell SVG: $cpaths paths for $modes mode markers (a path per marker?)"
