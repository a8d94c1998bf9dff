# e2e: `rbsreport run` over several variants (one broken), the cache, --force, --baseline, untouched output on
# invalid input. Coarse sweeps keep it short.
. "$(dirname "$0")/e2e_lib.sh"
FAST="--start 90 --stop 1490 --step 350 --revolutions 60 --transient 40 --quiet"
mkdir -p "$T/v"
cp "$V"/*.ini "$V"/*.csv "$T/v/"
sed 's/^m1 = 23 .*/m1 = -4.5/' "$T/v/pump-default.ini" > "$T/v/broken.ini"
sed -i 's/^name = pump-default/name = broken/' "$T/v/broken.ini"

expect_exit 2 "run with one broken variant exits 2" "$RBS" run "$T/v/pump-default.ini" "$T/v/broken.ini" "$T/v/pump-short-bearing.ini" -o "$T/out" $FAST
expect_err "broken.ini:[0-9]+: rotor.m1 = -4.5 out of range" "the broken variant's error names file:line and key"
for n in pump-default pump-short-bearing; do
    [ -s "$T/out/$n/report.pdf" ] && ok "report of $n written" || nok "report of $n missing"
done
[ ! -e "$T/out/broken" ] && ok "nothing written for the broken variant" || nok "out/broken exists"
[ -s "$T/out/index.pdf" ] && ok "index.pdf written" || nok "index.pdf missing"
pdftotext "$T/out/index.pdf" - 2>/dev/null > "$T/index.txt"
grep -q "FAILED" "$T/index.txt" && grep -q "pump-short-bearing" "$T/index.txt" && ok "index lists the failure and the variants" \
    || nok "index text: $(head -c 300 "$T/index.txt")"
pdfinfo "$T/out/index.pdf" >/dev/null 2>&1 && ok "index.pdf parses (pdfinfo)" || nok "index.pdf does not parse"

# cache: same inputs and settings -> sweeps reused; --force -> swept again
"$RBS" run "$T/v/pump-default.ini" -o "$T/out" $FAST 2>"$T/c1.err" >/dev/null; rc=$?
"$RBS" run "$T/v/pump-default.ini" -o "$T/out" --start 90 --stop 1490 --step 350 --revolutions 60 --transient 40 2>"$T/c2.err" >/dev/null
grep -q "cached sweeps reused" "$T/c2.err" && ok "second run reuses the cached sweeps" || nok "no cache hit: $(cat "$T/c2.err")"
"$RBS" run "$T/v/pump-default.ini" -o "$T/out" --start 90 --stop 1490 --step 350 --revolutions 60 --transient 40 --force 2>"$T/c3.err" >/dev/null
grep -q "swept" "$T/c3.err" && ! grep -q "cached" "$T/c3.err" && ok "--force sweeps again" || nok "--force: $(cat "$T/c3.err")"
"$RBS" run "$T/v/pump-default.ini" -o "$T/out" --start 90 --stop 1490 --step 300 --revolutions 60 --transient 40 2>"$T/c4.err" >/dev/null
grep -q "swept" "$T/c4.err" && ok "changed settings invalidate the cache" || nok "settings change: $(cat "$T/c4.err")"
echo "; a comment changes the file's hash" >> "$T/v/pump-short-bearing.ini"
"$RBS" run "$T/v/pump-short-bearing.ini" -o "$T/out" $FAST 2>"$T/c5.err" >/dev/null
"$RBS" run "$T/v/pump-short-bearing.ini" -o "$T/out" --start 90 --stop 1490 --step 350 --revolutions 60 --transient 40 2>"$T/c5.err" >/dev/null
grep -q "cached" "$T/c5.err" && ok "cache hit after re-sweeping the changed file" || nok "c5: $(cat "$T/c5.err")"

# baseline: identical -> 0; a moved event -> 3
"$RBS" run "$T/v/pump-default.ini" -o "$T/out" $FAST >/dev/null 2>&1
cp -r "$T/out" "$T/base"
expect_exit 0 "run --baseline against identical results exits 0" "$RBS" run "$T/v/pump-default.ini" -o "$T/out" --baseline "$T/base" $FAST
python3 - "$T/base/pump-default/results.json" <<'PY'
import json, sys
p = sys.argv[1]; d = json.load(open(p))
ev = d["methods"]["vp"]["events"]
ev["critical_speed"] = (ev["critical_speed"] or 300.0) + 55.0
json.dump(d, open(p, "w"))
PY
expect_exit 3 "run --baseline with a moved event exits 3" "$RBS" run "$T/v/pump-default.ini" -o "$T/out" --baseline "$T/base" --template nightly $FAST
expect_err "regressed" "the regression is reported"

# invalid input only: the output folder stays untouched
mkdir -p "$T/clean"
expect_exit 2 "run of an invalid variant exits 2" "$RBS" run "$T/v/broken.ini" -o "$T/clean" $FAST
[ -z "$(ls -A "$T/clean")" ] && ok "output folder untouched on invalid input" || nok "files written: $(ls -A "$T/clean")"
expect_exit 2 "run without a variant exits 2" "$RBS" run
expect_exit 2 "run with a bad option exits 2" "$RBS" run "$T/v/pump-default.ini" --max-shift -3

# reproducible batch output: same inputs and SOURCE_DATE_EPOCH give the same index.pdf bytes (the reports of two
# fresh sweeps differ only in the measured sweep time on their methods page; the same results.json rendered
# twice gives the same report bytes: tests/e2e_report.sh)
SOURCE_DATE_EPOCH=1765600000 "$RBS" run "$T/v/pump-default.ini" -o "$T/r1" $FAST >/dev/null 2>&1
SOURCE_DATE_EPOCH=1765600000 "$RBS" run "$T/v/pump-default.ini" -o "$T/r2" $FAST >/dev/null 2>&1
cmp -s "$T/r1/index.pdf" "$T/r2/index.pdf" && ok "index.pdf byte-identical with SOURCE_DATE_EPOCH" || nok "index.pdf differs"
pdftotext "$T/r1/pump-default/report.pdf" - 2>/dev/null | grep -v '^Cost: ' > "$T/r1.txt"
pdftotext "$T/r2/pump-default/report.pdf" - 2>/dev/null | grep -v '^Cost: ' > "$T/r2.txt"
cmp -s "$T/r1.txt" "$T/r2.txt" && ok "two fresh runs: report text identical apart from the measured cost line" \
    || nok "report text differs: $(diff "$T/r1.txt" "$T/r2.txt" | head -3)"
