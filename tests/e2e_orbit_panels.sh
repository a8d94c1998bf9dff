#!/usr/bin/env bash
# e2e_orbit_panels.sh — issue 23: the orbits where the pump runs (operating-orbits-{vp,traditional}) draw every
# panel at one plot size. Read back from the drawing: each panel clips its data to its plot region
# (rbs_plot_clip), so the SVG export's clip rectangles are the plot regions; within a figure and between the
# VP and traditional figures of the pair they must all have one width and one height (0.02 pt), at the
# default 170 mm and in a journal column (85 mm), for the full sweeps of pump-short-bearing (five operating
# speeds: e580230 drew the least-orbit-margin panels 20.6 pt against 50.2 pt, their long title wrapped to
# three lines) and pump-default. A plot no smaller than 40 pt at 170 mm (the report's panels are about 46 pt).
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
for v in pump-short-bearing pump-default; do
    cp "$V/$v-samples.csv" "$T/" 2>/dev/null
    expect_exit 0 "sweep $v (the variant's grid)" "$RBS" sweep "$V/$v.ini" -o "$T/$v" --threads 2 --quiet
    for wd in 170 85; do
        expect_exit 0 "$v: figures --only operating-orbits --format svg --width $wd" \
            "$RBS" figures "$T/$v/results.json" --only operating-orbits --format svg --width "$wd" -o "$T/$v-$wd"
        out=$(python3 - "$wd" "$T/$v-$wd"/operating-orbits-vp.svg "$T/$v-$wd"/operating-orbits-traditional.svg <<'PY'
import re, sys
wd = int(sys.argv[1])
sizes, msg = {}, []
for p in sys.argv[2:]:
    s = open(p).read()
    rects = re.findall(r'<clipPath id="[^"]+">\s*<path d="M([-\d.]+) ([-\d.]+)l([-\d.]+) 0 0 ([-\d.]+)-[-\d.]+ 0Z"/>', s)
    if len(rects) < 2:
        msg.append("%s: %d clip rectangles" % (p, len(rects)))
        continue
    sizes[p] = [(float(w), float(h)) for _, _, w, h in rects]
allsz = [z for v in sizes.values() for z in v]
if allsz:
    w0, h0 = allsz[0]
    for p, v in sizes.items():
        bad = [z for z in v if abs(z[0] - w0) > 0.02 or abs(z[1] - h0) > 0.02]
        if bad:
            msg.append("%s: plot regions %s, not all %.2f x %.2f" % (p.rsplit("/", 1)[1], sorted(set(v)), w0, h0))
    if wd == 170 and min(w0, h0) < 40:
        msg.append("plot regions %.2f x %.2f pt, below 40 pt" % (w0, h0))
    print("# %d panels, plot regions %s" % (len(allsz), sorted(set(allsz))))
print("\n".join(msg) if msg else "OK")
PY
)
        echo "$out" | grep '^#'
        [ "$(echo "$out" | grep -v '^#')" = OK ] && ok "$v at $wd mm: every panel of both operating-orbits figures at one plot size" ||
            nok "$v at $wd mm: $(echo "$out" | grep -v '^#')"
    done
done
