# e2e: `rbsreport compare` — identical inputs compare clean (exit 0, also across thread counts), a moved,
# appearing or disappearing event and a motion-type change are regressions (exit 3, listed first), a changed
# input hash is shown, usage and input errors exit 2.
. "$(dirname "$0")/e2e_lib.sh"

small() { # small sweep of the default variant into $1 (extra options after)
    local out=$1; shift
    "$RBS" sweep "$V/pump-default.ini" --start 90 --stop 400 --step 100 --revolutions 60 --transient 40 --quiet \
        -o "$out" "$@" >/dev/null 2>"$T/sweep.err"
}
small "$T/a" --threads 1 || nok "sweep a failed: $(cat "$T/sweep.err")"
small "$T/b" --threads 2 || nok "sweep b failed: $(cat "$T/sweep.err")"
A=$T/a/results.json B=$T/b/results.json

expect_exit 0 "compare a run with itself is clean" "$RBS" compare "$A" "$A"
expect_out '^result: clean' "clean result line"
expect_out 'unchanged' "unchanged hashes shown as unchanged"
expect_exit 0 "same inputs, 1 vs 2 threads, compare clean" "$RBS" compare "$A" "$B"
if grep -q 'REGRESSION' "$LAST_OUT"; then nok "clean compare lists a regression"; else ok "clean compare lists no regression"; fi
for ev in critical_speed bifurcation_speed oil_whirl_speed stability_threshold; do
    n=$(grep -c "^\(vp\|traditional\) *$ev " "$LAST_OUT")
    [ "$n" -eq 2 ] && ok "table has $ev for both methods" || nok "table has $n rows for $ev, expected 2"
done

# edit helper (results.json is one line: edited through its JSON tree)
set_event() { # file event value -> sets the vp method's event (vp comes first in the file)
    python3 "$TOP/tests/results_json.py" set "$1" "methods.vp.events.$2" "$3"
}
set_event "$A" critical_speed 333.0 >"$T/base.json"
set_event "$A" critical_speed 338.5 >"$T/near.json"
set_event "$A" critical_speed 363.5 >"$T/moved.json"

expect_exit 0 "event moved 5.5 rad/s (max shift 10): clean" "$RBS" compare "$T/near.json" "$T/base.json"
expect_out '^vp +critical_speed +338\.5 +333\.0 +\+5\.5 +within max shift' "the change is in the table"
expect_exit 3 "event moved 30.5 rad/s: regression" "$RBS" compare "$T/moved.json" "$T/base.json"
expect_out 'REGRESSION: moved more than 10 rad/s' "moved event flagged"
expect_err '^rbsreport: compare: 1 regression' "regression count on stderr"
# regressions first: the flagged row is printed before the first unflagged one
first_reg=$(grep -n 'REGRESSION' "$LAST_OUT" | head -1 | cut -d: -f1)
first_ok=$(grep -n 'none in both\|same$' "$LAST_OUT" | head -1 | cut -d: -f1)
[ -n "$first_reg" ] && [ -n "$first_ok" ] && [ "$first_reg" -lt "$first_ok" ] && ok "regressions listed first" \
    || nok "regressions not listed first (line $first_reg vs $first_ok)"
expect_exit 0 "--max-shift 40 tolerates the 30.5 rad/s move" "$RBS" compare "$T/moved.json" "$T/base.json" --max-shift 40
expect_exit 3 "--max-shift 0 flags the 5.5 rad/s move" "$RBS" compare --max-shift 0 "$T/near.json" "$T/base.json"
expect_exit 3 "an event that appeared is a regression" "$RBS" compare "$T/base.json" "$A"
expect_out 'REGRESSION: appeared' "appeared flagged"
expect_exit 3 "an event that disappeared is a regression" "$RBS" compare "$A" "$T/base.json"
expect_out 'REGRESSION: disappeared' "disappeared flagged"

# a motion-type change at a common speed
python3 "$TOP/tests/results_json.py" set "$A" 'methods.vp.speeds[0].motion' '"chaotic"' >"$T/motion.json" # 90 rad/s: period-1
expect_exit 3 "motion type changed at one speed: regression" "$RBS" compare "$T/motion.json" "$A"
expect_out 'motion at 90\.0 +chaotic +period-1 .*motion type changed' "motion change listed with speed and both types"

# a changed input hash is shown (not a regression by itself)
sed '0,/"ini_sha256": "[0-9a-f]*"/s//"ini_sha256": "0000000000000000000000000000000000000000000000000000000000000000"/' \
    "$A" >"$T/hash.json"
expect_exit 0 "changed variant hash alone is not a regression" "$RBS" compare "$T/hash.json" "$A"
expect_out 'variant.ini_sha256 +CHANGED: baseline [0-9a-f]{64}' "changed variant hash shown with the baseline's"
expect_out 'now +0{64}' "changed variant hash shown with the current one"

# errors
expect_exit 2 "missing baseline file" "$RBS" compare "$A" "$T/nope/results.json"
expect_err '^rbsreport: .*nope/results.json: cannot open' "missing file named"
printf '{"tool_version": "0.1.0", "variant": 3}' >"$T/bad.json"
expect_exit 2 "malformed baseline" "$RBS" compare "$A" "$T/bad.json"
expect_err '^rbsreport: .*bad.json: variant: expected an object' "malformed file named with the JSON path"
printf 'not json' >"$T/garbage.json"
expect_exit 2 "not JSON at all" "$RBS" compare "$T/garbage.json" "$A"
expect_err 'garbage.json:1:.*malformed JSON' "JSON syntax error names file and line"
expect_exit 2 "one file only" "$RBS" compare "$A"
expect_exit 2 "--max-shift -1" "$RBS" compare "$A" "$A" --max-shift -1
expect_err 'max-shift.*>= 0' "negative max shift message"
expect_exit 2 "--max-shift abc" "$RBS" compare "$A" "$A" --max-shift abc
expect_exit 2 "unknown option" "$RBS" compare "$A" "$A" --bogus
expect_exit 0 "compare --help" "$RBS" compare --help
expect_out '^usage: rbsreport compare' "compare --help prints usage"
expect_exit 3 "--quiet prints nothing but keeps the exit code" "$RBS" compare -q "$T/moved.json" "$T/base.json"
[ ! -s "$LAST_OUT" ] && ok "--quiet stdout empty" || nok "--quiet printed: $(head -c 200 "$LAST_OUT")"
