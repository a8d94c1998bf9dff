#!/bin/bash
# bench_figures.sh — `make bench`, fourth part (issue 23): `rbsreport figures` of pump-default's full sweep in
# each format against the design-review PDF of the same results (`render`): wall and CPU time (GNU time, min
# of RUNS, default 1), the number of files and their bytes. The target: png of all figures in about the time
# of the PDF, SVG no larger than the figures need. Timings only, nothing asserted (the size properties are
# tests/e2e_figures_size.sh); on a shared machine wall times are upper bounds.
# Usage: RBS=build/rbsreport bash tests/bench_figures.sh [RESULTS.json] (default: a fresh run of pump-default).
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
    for _ in $(seq "$RUNS"); do
        "$TIME" -f "%e %U %S" -o "$T/t" "$@" >/dev/null 2>&1 || { echo "bench_figures: $label failed"; return; }
        read -r w u s <"$T/t"
        c=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
        if awk -v a="$w" -v b="$bw" 'BEGIN { exit !(a < b) }'; then bw=$w bc=$c; fi
    done
    printf '  %-34s wall %6.2f s  cpu %6.2f s' "$label" "$bw" "$bc"
}
echo
echo "figures of pump-default (min of $RUNS):"
best "render (design-review PDF)" "$RBS" render "$res" -o "$T/r.pdf"
printf '  %s bytes\n' "$(stat -c %s "$T/r.pdf")"
for f in pdf png svg; do
    rm -rf "$T/$f"
    best "figures --format $f" "$RBS" figures "$res" --format "$f" -o "$T/$f"
    printf '  %d files %d bytes\n' "$(ls "$T/$f" | wc -l)" "$(cat "$T/$f"/* | wc -c)"
done
