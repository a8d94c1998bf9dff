# e2e: --stiff-method (issue 24, opt-in): the integrator of the stiff stretches, RODAS (default) or Radau IIA.
# A short traditional paper-geometry run-up inside its oil whip (830..850 rad/s, journals near 0.96 c, where
# the sweep switches to the stiff method; 200 revolutions, 150 transient):
#  - with --stiff-method radau the sweep runs (exit 0), its work differs from the default's (the option
#    reaches the integrator), the motions are the same and the quasi-periodic envelopes agree within 1e-2 C
#    (such an envelope is itself uncertain to a few 1e-3 C: at the default revolutions RODAS's were up to
#    5e-3 C and Radau's up to 3.3e-3 C from a run at tolerance 1e-10, 830..850 rad/s, measured 2026-12-25);
#  - on pump-default's whirl (1400..1420 rad/s), where no speed switches, results.json is the same bytes
#    apart from timings (the option changes nothing but the stiff stretches);
#  - the cache key names the method (a run with the other one sweeps again) and the default key does not;
#  - an unknown method is a usage error (exit 2) naming the allowed values.
. "$(dirname "$0")/e2e_lib.sh"

ARGS="--method traditional --start 830 --stop 850 --step 10 --revolutions 200 --transient 150 --no-coastdown --quiet --threads 2"
"$RBS" sweep "$V/paper-geometry.ini" $ARGS -o "$T/a" >/dev/null 2>"$T/a.err" && ok "default (rodas) whip sweep exits 0" ||
    nok "default sweep failed: $(head -c 300 "$T/a.err")"
"$RBS" sweep "$V/paper-geometry.ini" $ARGS --stiff-method radau -o "$T/b" >/dev/null 2>"$T/b.err" &&
    ok "--stiff-method radau whip sweep exits 0" || nok "radau sweep failed: $(head -c 300 "$T/b.err")"

out=$(python3 - "$T/a/results.json" "$T/b/results.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
sa, sb = a["methods"]["traditional"]["speeds"], b["methods"]["traditional"]["speeds"]
print("speeds", len(sa), len(sb))
print("motions", "same" if [s["motion"] for s in sa] == [s["motion"] for s in sb] else "differ")
print("whip", "yes" if all(s["motion"] != "period-1" and s["amplitude"]["x2"] > 0.9 for s in sa) else "no")
d = max(abs(x["amplitude"][k] - y["amplitude"][k]) for x, y in zip(sa, sb) for k in ("x1", "y1", "x2", "y2"))
print("close", "yes" if d < 1e-2 else "no %g" % d)
ea, eb = a["timings"]["traditional"]["rhs_evals"], b["timings"]["traditional"]["rhs_evals"]
print("work", "differs" if ea != eb else "same %d" % ea)
PY
)
echo "$out" | grep -q '^speeds 3 3' && ok "both sweeps have the three speeds" || nok "speeds: $out"
echo "$out" | grep -q '^whip yes' && ok "the speeds are in the whip (journals above 0.9 c, not period-1)" || nok "whip: $out"
echo "$out" | grep -q '^motions same' && ok "the motions are the same" || nok "motions: $out"
echo "$out" | grep -q '^close yes' && ok "the envelopes agree within 1e-2 C" || nok "amplitudes: $out"
echo "$out" | grep -q '^work differs' && ok "the work differs: the stiff stretches ran on the other method" || nok "work: $out"
grep -q '^stiff_method radau$' "$T/b/cache-key.txt" && ok "the cache key names the stiff method" ||
    nok "cache key: $(tail -3 "$T/b/cache-key.txt")"
grep -q stiff_method "$T/a/cache-key.txt" && nok "the default cache key names a stiff method" ||
    ok "the default cache key is as before"

P="--method traditional --start 1400 --stop 1420 --step 10 --revolutions 200 --transient 150 --quiet --threads 2"
"$RBS" sweep "$V/pump-default.ini" $P -o "$T/c" >/dev/null 2>&1 && "$RBS" sweep "$V/pump-default.ini" $P --stiff-method radau -o "$T/d" >/dev/null 2>&1
# the same apart from timings and the method recorded in sweep.stiff_method
out=$(python3 - "$T/c/results.json" "$T/d/results.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
print("recorded", a["sweep"].pop("stiff_method", None), b["sweep"].pop("stiff_method", None))
for d in (a, b):
    d.pop("timings", None)
print("rest", "same" if a == b else "differ")
PY
)
echo "$out" | grep -q '^rest same' && ok "pump-default's whirl (no stiff stretch): results.json the same apart from timings" ||
    nok "pump-default results differ with --stiff-method radau: $out"
echo "$out" | grep -q '^recorded rodas radau$' && ok "results.json records the stiff method (sweep.stiff_method)" ||
    nok "stiff method recorded: $out"

expect_exit 2 "--stiff-method ros3p is a usage error" "$RBS" sweep "$V/pump-default.ini" --stiff-method ros3p -o "$T/e"
"$RBS" sweep "$V/pump-default.ini" --stiff-method ros3p -o "$T/e" 2>&1 | grep -q 'allowed rodas, radau' &&
    ok "the message names the allowed methods" || nok "message: $("$RBS" sweep "$V/pump-default.ini" --stiff-method ros3p -o "$T/e" 2>&1 | head -2)"
[ ! -e "$T/e" ] && ok "nothing written on the usage error" || nok "$T/e exists"
