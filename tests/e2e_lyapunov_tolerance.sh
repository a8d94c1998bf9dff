# e2e: --lyapunov-tolerance (issue 24, opt-in): the Lyapunov tangent runs at their own integrator tolerance.
# A short traditional pump-default sweep over the irregular whirl (1400..1420 rad/s, 200 revolutions, 150
# transient), whose three speeds stay quasi-periodic without settling, so each gets an exponent:
#  - with --lyapunov-tolerance 1e-6 the motions are the same, every exponent within 1e-4 per revolution
#    (the report's %.4f) of the default run's and the Floquet pass's evaluations fewer (the tangent runs
#    dominate them);
#  - apart from the exponents, their errors and the pass's evaluation count, results.json is the same;
#  - the cache key names the tolerance (a run with another one sweeps again), and the default key does not;
#  - out-of-range values are usage errors (exit 2).
. "$(dirname "$0")/e2e_lib.sh"

ARGS="--method traditional --start 1400 --stop 1420 --step 10 --revolutions 200 --transient 150 --quiet --threads 2"
"$RBS" sweep "$V/pump-default.ini" $ARGS -o "$T/a" >/dev/null 2>"$T/a.err" && ok "default sweep exits 0" ||
    nok "default sweep failed: $(head -c 300 "$T/a.err")"
"$RBS" sweep "$V/pump-default.ini" $ARGS --lyapunov-tolerance 1e-6 -o "$T/b" >/dev/null 2>"$T/b.err" &&
    ok "--lyapunov-tolerance 1e-6 sweep exits 0" || nok "--lyapunov-tolerance sweep failed: $(head -c 300 "$T/b.err")"

out=$(python3 - "$T/a/results.json" "$T/b/results.json" <<'EOF'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
ma, mb = a["methods"]["traditional"], b["methods"]["traditional"]
sa, sb = ma["speeds"], mb["speeds"]
n = sum(1 for s in sa if s["lyapunov_exponent"] is not None)
print("exponents", n)
print("motions", "same" if [s["motion"] for s in sa] == [s["motion"] for s in sb] else "differ")
d = max(abs(x["lyapunov_exponent"] - y["lyapunov_exponent"]) for x, y in zip(sa, sb) if x["lyapunov_exponent"] is not None)
print("close", "yes" if d < 1e-4 else "no %g" % d)
ea, eb = ma["synchronous_stability_loss"]["evaluations"], mb["synchronous_stability_loss"]["evaluations"]
print("fewer", "yes" if eb < 0.8 * ea else "no %d %d" % (ea, eb))
for d in (a, b):
    d.pop("timings", None)
    d["methods"]["traditional"]["synchronous_stability_loss"].pop("evaluations", None)
    for s in d["methods"]["traditional"]["speeds"]:
        for k in ("lyapunov_exponent", "lyapunov_error"):
            s.pop(k, None)
print("rest", "same" if a == b else "differ")
EOF
)
echo "$out" | grep -q '^exponents [1-9]' && ok "the sweep has unsettled quasi-periodic speeds with exponents" ||
    nok "no exponents to compare: $out"
echo "$out" | grep -q '^motions same' && ok "the motions are the same" || nok "motions: $out"
echo "$out" | grep -q '^close yes' && ok "the exponents agree within 1e-4 per revolution" || nok "exponents: $out"
echo "$out" | grep -q '^fewer yes' && ok "the Floquet pass needs fewer evaluations" || nok "evaluations: $out"
echo "$out" | grep -q '^rest same' && ok "the rest of results.json is the same" || nok "results: $out"
grep -q '^lyapunov_tolerance 9.9999999999999995e-07$' "$T/b/cache-key.txt" && ok "the cache key names the tolerance" ||
    nok "cache key: $(tail -3 "$T/b/cache-key.txt")"
grep -q lyapunov "$T/a/cache-key.txt" && nok "the default cache key names a Lyapunov tolerance" ||
    ok "the default cache key is as before"
expect_exit 2 "--lyapunov-tolerance 0 is a usage error" "$RBS" sweep "$V/pump-default.ini" --lyapunov-tolerance 0 -o "$T/c"
expect_exit 2 "--lyapunov-tolerance 0.01 is a usage error" "$RBS" sweep "$V/pump-default.ini" --lyapunov-tolerance 0.01 -o "$T/c"
