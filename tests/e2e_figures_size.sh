#!/usr/bin/env bash
# e2e_figures_size.sh — issue 23: the exported figures are no larger than they need (properties, not
# timings; the times are in `make bench`, tests/bench_figures.sh):
#   - SVG: no inline style attribute (one CSS class per distinct style), no coordinate of path data with
#     more than two decimals of a point, well-formed XML, and all SVGs together at most 3.3 times the PDFs
#     of the same figures (cairo's own SVG of this coarse run: 6.9 times; 9290cbe's compaction 3.77 times);
#     path data with no separator after a command or before a minus sign and no move back after a close;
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
[ "$s" -le $((p * 33 / 10)) ] && ok "SVGs $s bytes <= 3.3 x PDFs $p bytes" || nok "SVGs $s bytes > 3.3 x PDFs $p bytes"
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
