#!/usr/bin/env bash
# e2e_figures_audit.sh — issue 23's points that had no test of their own, read off pump-default's and
# pump-short-bearing's design review and their exported figures (coarse sweeps):
#   - the full-spectrum cascades of the disk and the journal, both methods, carry the order lines ±0.5×,
#     ±1×, ±2× on one reverse < 0 < forward axis (pdftotext of `figures --only full-cascade --format pdf`);
#   - the operating orbits name min, rated, MCS, trip and the least orbit margin (LM in the short panel
#     titles; the caption spells it out), and every orbit panel its whirl direction (forward / backward, fwd / bwd in a narrow panel);
#   - the sentence on the oil-film instability names the journal's dominant line of each method as
#     results.json records it (oil_whirl_line_order) and calls it half-frequency only as far as the orders
#     lie in 0.40–0.60× (words from the data: 0.37× is not a half-frequency whirl).
. "$(dirname "$0")/e2e_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --threads 2 --quiet"
for v in pump-default pump-short-bearing; do
    expect_exit 0 "$v: run (coarse)" "$RBS" run "$V/$v.ini" -o "$T/$v" $SWEEP
    res=$T/$v/$v/results.json
    [ -s "$res" ] || continue
    # full-spectrum cascades
    expect_exit 0 "$v: figures --only full-cascade --format pdf" "$RBS" figures "$res" --only full-cascade --format pdf -o "$T/$v.fc"
    nfc=0 bad=""
    for f in "$T/$v.fc"/full-cascade-{disk,journal}-{vp,traditional}.pdf; do
        [ -s "$f" ] || { bad="$bad $(basename "$f" .pdf):missing"; continue; }
        nfc=$((nfc + 1))
        t=$(pdftotext "$f" - 2>/dev/null | tr '\n' ' ')
        for lab in "−2×" "−1×" "−0.5×" "0.5×" "1×" "2×"; do
            case " $t " in *" $lab "*) ;; *) bad="$bad $(basename "$f" .pdf):'$lab'" ;; esac
        done
        case "$t" in *"(reverse < 0 < forward)"*) ;; *) bad="$bad $(basename "$f" .pdf):axis" ;; esac
    done
    [ "$nfc" -eq 4 ] && [ -z "$bad" ] && ok "$v: 4 full-spectrum cascades with the order lines ±0.5×, ±1×, ±2× on one axis" ||
        nok "$v: full-spectrum cascades ($nfc of 4):$bad"
    # operating orbits, from a sweep over both variants' operating ranges (471-660, 576-792 rad/s) at
    # 10 rad/s (on the coarse grid the characteristic speeds share grid speeds and panels), 85 mm wide
    expect_exit 0 "$v: run 450..820 rad/s" "$RBS" run "$V/$v.ini" -o "$T/$v.op" --start 450 --stop 820 --step 10 \
        --revolutions 60 --transient 40 --threads 2 --quiet
    expect_exit 0 "$v: figures --only operating-orbits --format pdf --width 85" "$RBS" figures \
        "$T/$v.op/$v/results.json" --only operating-orbits --format pdf --width 85 -o "$T/$v.oo"
    bad=""
    for m in vp traditional; do
        f=$T/$v.oo/operating-orbits-$m.pdf
        [ -s "$f" ] || { bad="$bad $m:missing"; continue; }
        t=$(pdftotext "$f" - 2>/dev/null | tr '\n' ' ')
        for lab in min rated MCS trip LM; do
            grep -qw -- "$lab" <<<"$t" || bad="$bad $m:'$lab'"
        done
        npan=$(grep -oE '\([a-j]\) ' <<<"$t" | sort -u | wc -l)
        ndir=$(grep -oE 'forward|backward|reverse|fwd|bwd' <<<"$t" | wc -l)
        [ "$npan" -ge 8 ] && [ "$ndir" -eq "$npan" ] || bad="$bad $m:$ndir directions for $npan panels"
    done
    [ -z "$bad" ] && ok "$v: operating orbits at min, rated, MCS, trip and the least orbit margin, each panel with its whirl direction" ||
        nok "$v: operating orbits:$bad"
    # `figures` of every figure at the default page width (170 mm): the operating orbits of five distinct
    # speeds (pump-short-bearing, pump-bulkflow) get five 96-pt columns there, too small for the cairo
    # canvas' labels (the report's libharu canvas draws them): fails until fig_speed.c operating_layout
    # gives that case two rows of speeds without changing the report's layout
    expect_exit 0 "$v: figures --only operating-orbits at the default 170 mm" "$RBS" figures \
        "$T/$v.op/$v/results.json" --only operating-orbits --format pdf -o "$T/$v.oo170"
    # the oil-film instability sentence against results.json
    pdftotext "$T/$v/$v/report.pdf" "$T/$v.txt" 2>/dev/null
    out=$(python3 - "$res" "$T/$v.txt" <<'EOF'
import json, math, re, sys
d = json.load(open(sys.argv[1]))
text = re.sub(r"\s+", " ", open(sys.argv[2]).read())
lines, half = [], 0
for m, name in (("vp", "VP"), ("traditional", "traditional")):
    mr = d["methods"].get(m) or {}
    o, ev = mr.get("oil_whirl_line_order"), (mr.get("events") or {}).get("oil_whirl_speed")
    if isinstance(o, (int, float)) and isinstance(ev, (int, float)) and math.isfinite(o) and math.isfinite(ev):
        lines.append("%.2f× with %s" % (o, name))
        half += 0.40 <= o <= 0.60
s = re.search(r"The oil-film instability marks the onset of a large journal whirl that limits continuous operation([^.]*(?:\.\d+[^.]*)*)\.", text)
if not s:
    print("no oil-film instability sentence"); sys.exit(0)
said = s.group(1)
if not lines:
    print("OK none" if "dominant line" not in said else "a dominant line named without one in results.json: " + said)
    sys.exit(0)
kind = ("half-frequency whirl (0.40–0.60×)" if half == len(lines) else
        "sub-synchronous, not at half speed" if half == 0 else "at half speed (0.40–0.60×) with one model only")
want = "; the journal's dominant line there is at " + " and ".join(lines)
if want not in said or kind not in said:
    print("expected '%s' ... '%s', the report says '%s'" % (want, kind, said))
else:
    print("OK " + " and ".join(lines) + ": " + kind)
EOF
)
    case $out in OK*) ok "$v: the oil-film instability sentence as results.json has it (${out#OK })" ;; *) nok "$v: $out" ;; esac
done
