# e2e: --lyapunov-tolerance (issue 24): the Lyapunov tangent runs at their own integrator tolerance, by
# default 1e-6 (the Floquet shots keep 1e-8). A short traditional pump-default sweep over the irregular
# whirl (1400..1420 rad/s, 200 revolutions, 150 transient), whose three speeds stay quasi-periodic without
# settling, so each gets an exponent; against a run at the shots' 1e-8 (the default before):
#  - the default run's motions are the same, every exponent within 1e-4 per revolution (a few per cent of
#    the standard errors here) and the Floquet pass's evaluations fewer (the tangent runs dominate them);
#  - apart from the exponents, their errors, the pass's evaluation count and the recorded tolerance,
#    results.json is the same; results.json records the tolerance as run (sweep.lyapunov_tolerance) and the
#    stiff method (sweep.stiff_method);
#  - both cache keys name their tolerance, so a run with another one sweeps again;
#  - out-of-range values are usage errors (exit 2).
. "$(dirname "$0")/e2e_lib.sh"

ARGS="--method traditional --start 1400 --stop 1420 --step 10 --revolutions 200 --transient 150 --quiet --threads 2"
"$RBS" sweep "$V/pump-default.ini" $ARGS --lyapunov-tolerance 1e-8 -o "$T/a" >/dev/null 2>"$T/a.err" &&
    ok "--lyapunov-tolerance 1e-8 sweep exits 0" || nok "--lyapunov-tolerance 1e-8 sweep failed: $(head -c 300 "$T/a.err")"
"$RBS" sweep "$V/pump-default.ini" $ARGS -o "$T/b" >/dev/null 2>"$T/b.err" && ok "default sweep exits 0" ||
    nok "default sweep failed: $(head -c 300 "$T/b.err")"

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
print("recorded", a["sweep"].get("lyapunov_tolerance"), b["sweep"].get("lyapunov_tolerance"),
      a["sweep"].get("stiff_method"), b["sweep"].get("stiff_method"))
for d in (a, b):
    d["sweep"].pop("lyapunov_tolerance", None)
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
echo "$out" | grep -q '^recorded 1e-08 1e-06 rodas rodas$' &&
    ok "results.json records the tolerance as run (1e-8 given, 1e-6 default) and the stiff method" ||
    nok "recorded: $(echo "$out" | grep '^recorded')"
grep -qx 'lyapunov_tolerance 9.9999999999999995e-07' "$T/b/cache-key.txt" &&
    ok "the default cache key names the default tolerance" || nok "cache key: $(tail -3 "$T/b/cache-key.txt")"
grep -qx 'lyapunov_tolerance 1e-08' "$T/a/cache-key.txt" &&
    ok "a given tolerance's cache key names it" || nok "cache key: $(tail -3 "$T/a/cache-key.txt")"
cmp -s "$T/a/cache-key.txt" "$T/b/cache-key.txt" && nok "the two cache keys are equal" || ok "the two cache keys differ"
expect_exit 2 "--lyapunov-tolerance 0 is a usage error" "$RBS" sweep "$V/pump-default.ini" --lyapunov-tolerance 0 -o "$T/c"
expect_exit 2 "--lyapunov-tolerance 0.01 is a usage error" "$RBS" sweep "$V/pump-default.ini" --lyapunov-tolerance 0.01 -o "$T/c"

# the report says what ran: the tangent runs' tolerance and the stiff stretches' method, and prints the
# largest exponent to the second digit of its standard error; a file without the recorded keys (written
# before them) renders without those words
"$RBS" render "$T/b/results.json" -o "$T/b.pdf" >/dev/null 2>"$T/r.err" && pdftotext "$T/b.pdf" "$T/b.txt" &&
    ok "the default sweep renders" || nok "render failed: $(head -c 300 "$T/r.err")"
tr '\n' ' ' <"$T/b.txt" >"$T/b1.txt"
grep -q 'variational equations at tolerance 1e-06' "$T/b1.txt" && ok "the report names the tangent runs' tolerance" ||
    nok "no tolerance in the Lyapunov text"
grep -q 'run on the L-stable Rosenbrock method RODAS of order 4' "$T/b1.txt" &&
    ok "the report names the stiff stretches' method" || nok "no stiff method in the Integration text"
pm=$(grep -o 'at most -\?[0-9.]* ± [0-9.]* per revolution' "$T/b1.txt" | head -1)
python3 - "$pm" <<'PY' && ok "the exponent is printed to its standard error's second digit ($pm)" || nok "exponent digits: '$pm'"
import sys, math
f = sys.argv[1].split()
lam, se = f[2], f[4]
dp = len(se.split(".")[1]) if "." in se else 0
sig = se.replace(".", "").lstrip("0")
sys.exit(0 if len(sig) == 2 and dp == len(lam.split(".")[1]) else 1)
PY
mkdir -p "$T/old" && cp "$T/b/results.bin" "$T/old/"
python3 - "$T/b/results.json" "$T/old/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("lyapunov_tolerance", "stiff_method"):
    d["sweep"].pop(k)
json.dump(d, open(sys.argv[2], "w"))
PY
"$RBS" render "$T/old/results.json" -o "$T/old.pdf" >/dev/null 2>"$T/o.err" && pdftotext "$T/old.pdf" - | tr '\n' ' ' >"$T/o1.txt" &&
    ok "a file without the recorded keys renders" || nok "older file: $(head -c 300 "$T/o.err")"
[ -s "$T/o1.txt" ] && ! grep -q 'variational equations at tolerance\|L-stable\|Rosenbrock\|Radau' "$T/o1.txt" &&
    ok "an older file's report does not name a tolerance or stiff method" ||
    nok "an older file's report names what it does not record"
