#!/usr/bin/env bash
# e2e_figures_size.sh — issue 23: the exported figures are no larger than they need (properties, not
# timings; the times are in `make bench`, tests/bench_figures.sh):
#   - SVG: no inline style attribute (one CSS class per distinct style), no coordinate of path data with
#     more than two decimals of a point, well-formed XML, and all SVGs together at most 2.6 times the PDFs
#     of the same figures (cairo's own SVG of this coarse run: 6.9 times; 9290cbe's compaction 3.77 times;
#     a880b59 2.81 times; the second pass 2.54 times); path data with no separator after a command or
#     before a minus sign and no move back after a close; no glyph <symbol> (each glyph is its path), the
#     glyphs of a text run on one baseline placed by x only (the run's group translated to it), every
#     <use> resolving to an id of its file;
#   - PNG: each file at most a quarter of its raw RGBA size, with the IHDR width of --width at --dpi;
#   - the export on 1 or 2 threads writes the same bytes (PNG and SVG).
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --threads 2 --quiet"
expect_exit 0 "run pump-default (coarse)" "$RBS" run "$V/pump-default.ini" -o "$T/out" $SWEEP
res=$T/out/pump-default/results.json
expect_exit 0 "figures --format svg" env OMP_NUM_THREADS=2 "$RBS" figures "$res" --format svg -o "$T/svg"
expect_exit 0 "figures --format pdf" "$RBS" figures "$res" --format pdf -o "$T/pdf"
nsvg=$(ls "$T"/svg/*.svg | wc -l)
styled=$(grep -l ' style="' "$T"/svg/*.svg | wc -l)
[ "$nsvg" -ge 30 ] && [ "$styled" -eq 0 ] && ok "no inline style in the $nsvg SVGs" || nok "$styled of $nsvg SVGs carry inline styles"
long=$(grep -ho ' d="[^"]*"' "$T"/svg/*.svg | grep -Eo '[0-9]\.[0-9]{3,}' | head -3 | tr '\n' ' ')
[ -z "$long" ] && ok "path data on the 0.01-pt grid" || nok "path numbers with more than two decimals: $long"
if command -v xmllint >/dev/null; then
    bad=$(for f in "$T"/svg/*.svg; do xmllint --noout "$f" 2>/dev/null || echo "$(basename "$f")"; done | tr '\n' ' ')
    [ -z "$bad" ] && ok "every SVG is well-formed XML" || nok "malformed SVG: $bad"
fi
s=$(cat "$T"/svg/*.svg | wc -c) p=$(cat "$T"/pdf/*.pdf | wc -c)
[ "$s" -le $((p * 26 / 10)) ] && ok "SVGs $s bytes <= 2.6 x PDFs $p bytes" || nok "SVGs $s bytes > 2.6 x PDFs $p bytes"
# the second pass (issue 23): glyphs as paths, text runs translated to their baseline, uses that resolve
sym=$(grep -l '<symbol' "$T"/svg/*.svg | wc -l)
runs=$(cat "$T"/svg/*.svg | grep -c '<g class="s[0-9]*" transform="translate(0 [-.0-9]*)"><use xlink:href="#g[0-9]*-[0-9]*" x="[-.0-9]*"/>')
[ "$sym" -eq 0 ] && [ "$runs" -ge 300 ] && ok "glyphs as paths, $runs text runs placed on their baseline" ||
    nok "$sym SVGs with <symbol>, $runs translated text runs"
python3 - "$T"/svg/*.svg <<'EOF' && ok "every <use> names an id of its SVG" || nok "dangling <use> references (above)"
import re, sys
bad = 0
for f in sys.argv[1:]:
    s = open(f).read()
    ids = set(re.findall(r' id="([^"]+)"', s))
    miss = set(re.findall(r'xlink:href="#([^"]+)"', s)) - ids
    if miss:
        print(f, sorted(miss)[:5])
        bad += 1
sys.exit(1 if bad else 0)
EOF
# the second pass renders what it replaced: each SVG with the pass undone (here, independently: glyph paths
# back into symbols, y back onto each glyph, the class back onto each path of a class group) gives the same
# rsvg-convert pixels
if command -v rsvg-convert >/dev/null; then
    mkdir -p "$T/undo"
    python3 - "$T/svg" "$T/undo" <<'EOF' || nok "undoing the second pass failed"
import glob, os, re, sys
for f in sorted(glob.glob(sys.argv[1] + "/*.svg")):
    s = open(f).read()
    s = re.sub(r'<path id="(g\d+-\d+)" ([^>]*)/>', r'<symbol overflow="visible" id="\1">\n<path \2/>\n</symbol>', s)
    def text(m):
        y = m.group(2)
        uses = re.sub(r'<use xlink:href="([^"]*)" x="([^"]*)"/>',
                      lambda u: '\n  <use xlink:href="%s" x="%s" y="%s"/>' % (u.group(1), u.group(2), y), m.group(3))
        return '<g class="%s">%s\n</g>' % (m.group(1), uses)
    s = re.sub(r'<g class="(s\d+)" transform="translate\(0 ([-.0-9]+)\)">((?:<use [^>]*/>)+)</g>', text, s)
    def group(m):
        return m.group(2).replace('<path d="', '<path class="%s" d="' % m.group(1))
    s = re.sub(r'<g class="(s\d+)">\n((?:<path d="[^"]*"/>\n)+)</g>', group, s)
    open(os.path.join(sys.argv[2], os.path.basename(f)), "w").write(s)
EOF
    diffs=""
    for f in "$T"/svg/*.svg; do
        b=$(basename "$f" .svg)
        { rsvg-convert -d 100 -p 100 "$f" -o "$T/a.png" && rsvg-convert -d 100 -p 100 "$T/undo/$b.svg" -o "$T/b.png" &&
            cmp -s "$T/a.png" "$T/b.png"; } 2>/dev/null || diffs="$diffs $b"
    done
    n_undone=$(cat "$T"/undo/*.svg | grep -c '<symbol')
    [ -z "$diffs" ] && [ "$n_undone" -gt 1000 ] && ok "the second pass changes no rsvg-convert pixel ($nsvg SVGs, $n_undone glyphs undone)" ||
        nok "rsvg-convert pixels differ with the second pass undone:$diffs ($n_undone glyphs undone)"
fi
# the path data without what SVG does not need: no separator after a command letter or before a minus sign,
# (the moves back to a subpath's start after a close path, which cairo writes, are tested in test_export)
sep=$(grep -ho ' d="[^"]*"' "$T"/svg/*.svg | grep -Eo '[MlcZ] |[0-9] -' | sort | uniq -c | head -3 | tr '\n' ' ')
[ -z "$sep" ] && ok "path data without needless separators" || nok "path data with: $sep"

expect_exit 0 "figures --format png --dpi 100" env OMP_NUM_THREADS=2 "$RBS" figures "$res" --format png --dpi 100 -o "$T/png"
python3 - "$T/png" 100 170 <<'EOF' && ok "every PNG at most 1/4 of its raw size, 170 mm at 100 dpi wide" || nok "PNG size or width (above)"
import glob, struct, sys
bad = 0
files = sorted(glob.glob(sys.argv[1] + "/*.png"))
want = round(float(sys.argv[3]) / 25.4 * float(sys.argv[2]))
for f in files:
    d = open(f, "rb").read()
    w, h = struct.unpack(">II", d[16:24])
    if d[:8] != b"\x89PNG\r\n\x1a\n" or w != want or len(d) > w * h * 4 / 4:
        print("%s: %d bytes, %d x %d (want width %d, at most %d bytes)" % (f, len(d), w, h, want, w * h * 4 // 4))
        bad += 1
sys.exit(1 if bad or len(files) < 30 else 0)
EOF
expect_exit 0 "the same PNGs on one thread" env OMP_NUM_THREADS=1 "$RBS" figures "$res" --format png --dpi 100 -o "$T/png1"
expect_exit 0 "the same SVGs on one thread" env OMP_NUM_THREADS=1 "$RBS" figures "$res" --format svg -o "$T/svg1"
diff -r "$T/png" "$T/png1" >/dev/null && diff -r "$T/svg" "$T/svg1" >/dev/null && ok "1 and 2 threads write the same files" ||
    nok "files differ between 1 and 2 threads: $(diff -rq "$T/png" "$T/png1" | head -3)"
