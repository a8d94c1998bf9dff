# e2e: the settled-attractor end of the transient, the cheap version of tests/validate_settle.sh. On
# pump-default's quasi-periodic range (800-1400 rad/s, each speed from its equilibrium so that only the
# criterion differs), the accelerated sweep ends transients early, spends fewer RHS evaluations, and agrees
# with the full transient (--no-early-exit): events within one grid step, amplitudes within 1e-3 C.
. "$(dirname "$0")/e2e_lib.sh"

args=(sweep "$V/pump-default.ini" --method vp --mode independent --start 800 --stop 1400 --step 100 --threads 2 --quiet)
expect_exit 0 "settle: full-transient sweep" "$RBS" "${args[@]}" --no-early-exit -o "$T/full"
expect_exit 0 "settle: accelerated sweep" "$RBS" "${args[@]}" -o "$T/acc"
python3 "$TOP/tests/settle_compare.py" "$T/full/results.json" "$T/acc/results.json" pump-default 100 >"$T/cmp.txt" \
    && ok "settle: events within one grid step, amplitudes within 1e-3 C of the full transient" \
    || nok "settle: accelerated vs full: $(cat "$T/cmp.txt")"
python3 - "$T/full/results.json" "$T/acc/results.json" <<'PY' && ok "settle: transients ended early (decision after >= 100 revolutions, the agreeing windows start the kept window) and fewer RHS evaluations" || nok "settle: no early end or no saving"
import json, sys
F, A = (json.load(open(p))["methods"]["vp"]["speeds"] for p in sys.argv[1:3])
tu = [s["transient_used"] for s in A]
assert all(s["transient_used"] == 300 and s["kept_reused"] == 0 for s in F)
assert sum(t < 300 for t in tu) >= 3, tu
for s in A:
    # the decision needs two 50-revolution windows; what they reuse is 100 or 150 revolutions of the kept window
    assert s["transient_used"] + s["kept_reused"] >= 100 and s["kept_reused"] in (0, 100, 150), s
    assert s["kept_revolutions"] == 150 and s["revolutions_run"] == s["transient_used"] + 150, s
assert sum(s["kept_reused"] > 0 for s in A) >= 3
rhs = lambda S: sum(s["rhs_per_rev"] * s["revolutions_run"] for s in S)
assert rhs(A) < 0.9 * rhs(F), (rhs(A), rhs(F))
PY
