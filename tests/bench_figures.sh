#!/bin/bash
# bench_figures.sh — `make bench`, fourth part (issue 23): `rbsreport figures` of pump-default's full sweep in
# each format against the design-review PDF of the same results (`render`): wall and CPU time (GNU time, min
# of RUNS, default 1), the number of files and their bytes. The target: png of all figures in about the time
# of the PDF, SVG no larger than the figures need. Timings only, nothing asserted (the size properties are
# tests/e2e_figures_size.sh); on a shared machine wall times are upper bounds.
# Usage: RBS=build/rbsreport [RUNS=3] [CALLGRIND=1] bash tests/bench_figures.sh [RESULTS.json] (default: a fresh
# run of pump-default). Prints the png/render and svg/pdf ratios and the load; CALLGRIND=1 adds instruction counts.
set -u
TOP=${TOP:-$(cd "$(dirname "$0")/.." && pwd)}
RBS=${RBS:-$TOP/build/rbsreport}
RUNS=${RUNS:-1}
TIME=/usr/bin/time
[ -x "$TIME" ] || { echo "bench_figures: /usr/bin/time (GNU time) is missing"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
res=${1:-}
if [ -z "$res" ]; then
    "$RBS" run "$TOP/templates/variants/pump-default.ini" -o "$T/run" --threads 2 --quiet >/dev/null 2>&1 ||
        { echo "bench_figures: the run of pump-default failed"; exit 1; }
    res=$T/run/pump-default/results.json
fi
best() { # label cmd...: the min wall of RUNS runs, with its CPU
    local label=$1 w c bw=1e9 bc=0; shift
    rm -f "$T/best"
    for _ in $(seq "$RUNS"); do
        "$TIME" -f "%e %U %S" -o "$T/t" "$@" >/dev/null 2>&1 || { echo "bench_figures: $label failed"; return; }
        read -r w u s <"$T/t"
        c=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
        if awk -v a="$w" -v b="$bw" 'BEGIN { exit !(a < b) }'; then bw=$w bc=$c; fi
    done
    printf '  %-34s wall %6.2f s  cpu %6.2f s' "$label" "$bw" "$bc"
    echo "$bw $bc" >"$T/best"
}
echo
echo "figures of pump-default (min of $RUNS):"
best "render (design-review PDF)" "$RBS" render "$res" -o "$T/r.pdf"
printf '  %s bytes\n' "$(stat -c %s "$T/r.pdf")"
cp "$T/best" "$T/best.render" 2>/dev/null
for f in pdf png svg; do
    rm -rf "$T/$f"
    best "figures --format $f" "$RBS" figures "$res" --format "$f" -o "$T/$f"
    printf '  %d files %d bytes\n' "$(ls "$T/$f" | wc -l)" "$(cat "$T/$f"/* | wc -c)"
    cp "$T/best" "$T/best.$f" 2>/dev/null
done
# the two targets of issue 23 as ratios: PNG of all figures against the design-review PDF (wall and CPU),
# the SVGs against the per-figure PDFs (bytes); the load they were measured under
if [ -s "$T/best.render" ] && [ -s "$T/best.png" ]; then
    read -r rw rc <"$T/best.render"
    read -r pw pc <"$T/best.png"
    awk -v rw="$rw" -v rc="$rc" -v pw="$pw" -v pc="$pc" 'BEGIN {
        printf "  png / render: wall %.2f x, cpu %.2f x\n", (rw > 0 ? pw / rw : 0), (rc > 0 ? pc / rc : 0) }'
fi
[ -d "$T/svg" ] && [ -d "$T/pdf" ] && awk -v s="$(cat "$T"/svg/* | wc -c)" -v p="$(cat "$T"/pdf/* | wc -c)" \
    'BEGIN { printf "  svg / pdf figures: bytes %.2f x\n", (p > 0 ? s / p : 0) }'
echo "  load: $(cut -d' ' -f1-3 /proc/loadavg)"
# CALLGRIND=1: the instruction counts on one thread (callgrind; independent of the load, slow: ~10 min)
if [ "${CALLGRIND:-0}" = 1 ] && command -v valgrind >/dev/null; then
    ir() { OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$T/cg" "$@" >/dev/null 2>&1 &&
        awk '/^summary:/ { print $2 }' "$T/cg"; }
    ri=$(ir "$RBS" render "$res" -o "$T/r1.pdf")
    rm -rf "$T/png1"
    pi=$(ir "$RBS" figures "$res" --format png -o "$T/png1")
    awk -v r="$ri" -v p="$pi" 'BEGIN { printf "  instructions (callgrind, 1 thread): render %.3g, png %.3g, png / render %.2f x\n", r, p, (r > 0 ? p / r : 0) }'
fi
