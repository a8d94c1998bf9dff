#!/usr/bin/env python3
"""settle_compare.py FULL.json ACCEL.json LABEL [STEP] — compare a full-transient sweep (--no-early-exit) with an
accelerated one (period-1 and settled-attractor early ends of the transient, reuse of the settle windows, the
repeated period-1 orbit, shooting, the shorter coast-down kept window). Prints one table row per method: events
full vs accelerated (the sweep's events, the coast-down's return of period-1, and the Floquet-located loss of
synchronous stability "sync"), the largest run-up amplitude difference (clearance units) over all speeds, and
the RHS evaluations of the run-up (rhs_per_rev x revolutions run) and of the whole method (timings, run-up +
coast-down). Exit 1 when a grid event moved by more than one grid step, the located speed by more than
0.01 rad/s, or an amplitude by more than 1e-3 C. Both runs must use the same grid.
With a fifth argument NOISE.json (a second full-transient sweep whose transient is 10 revolutions longer) the
row also counts the speeds whose difference exceeds that speed's own reproducibility band
max(1e-3 C, |full - noise|): the amplitude a full transient gives there when its start moves along the
attractor. Such speeds are listed."""
import json
import sys

EVENTS = ("critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold")


def load(p):
    with open(p) as f:
        return json.load(f)


def main():
    full, acc, label = load(sys.argv[1]), load(sys.argv[2]), sys.argv[3]
    step = float(sys.argv[4]) if len(sys.argv) > 4 else 10.0
    noise = load(sys.argv[5]) if len(sys.argv) > 5 else None
    kept = full["sweep"]["revolutions"] - full["sweep"]["transient"]
    kept_a = acc["sweep"]["revolutions"] - acc["sweep"]["transient"]
    bad = 0
    for m in full["methods"]:
        F, A = full["methods"][m], acc["methods"][m]
        ev = []
        pairs = [(e, F["events"].get(e), A["events"].get(e), step) for e in EVENTS]
        pairs.append(("return_coastdown", F.get("coastdown_return_speed"), A.get("coastdown_return_speed"), step))
        fs, as_ = F.get("synchronous_stability_loss") or {}, A.get("synchronous_stability_loss") or {}
        pairs.append(("sync_loss", fs.get("speed"), as_.get("speed"), 0.01))
        for e, a, b, tol in pairs:
            same = (a is None and b is None) or (a is not None and b is not None and abs(a - b) <= tol * 1.0001)
            if not same:
                bad = 1
            ev.append("%s %s/%s%s" % (e.split("_")[0], "-" if a is None else "%.6g" % a,
                                      "-" if b is None else "%.6g" % b, "" if same else " (MOVED)"))
        dmax, wmax, nf, na, tf, ta, nbig, dearly = 0.0, None, 0.0, 0.0, 0, 0, 0, 0.0
        outside = []
        NS = noise["methods"][m]["speeds"] if noise else [None] * len(F["speeds"])
        for sf, sa, sn in zip(F["speeds"], A["speeds"], NS):
            if sf["speed"] != sa["speed"]:
                sys.exit("grids differ")
            if sf["outcome"] != sa["outcome"]:
                bad = 1
                print("  %s %s: outcome %s vs %s at %g" % (label, m, sf["outcome"], sa["outcome"], sf["speed"]))
            d = max(abs(sf["amplitude"][q] - sa["amplitude"][q]) for q in ("x1", "y1", "x2", "y2"))
            if d > dmax:
                dmax, wmax = d, sf["speed"]
            nbig += d > 1e-3
            if sn is not None:
                band = max(1e-3, max(abs(sf["amplitude"][q] - sn["amplitude"][q]) for q in ("x1", "y1", "x2", "y2")))
                if d > band:
                    outside.append("%g (%.1e > %.1e%s)" % (sf["speed"], d, band,
                                                           ", ended early" if sa["transient_used"] < acc["sweep"]["transient"] else ""))
            if sa["transient_used"] < acc["sweep"]["transient"]:
                dearly = max(dearly, d)
            nf += sf["rhs_per_rev"] * sf.get("revolutions_run", sf["transient_used"] + kept)
            na += sa["rhs_per_rev"] * sa.get("revolutions_run", sa["transient_used"] + kept_a)
            tf += sf["transient_used"]
            ta += sa["transient_used"]
        if dmax > 1e-3:
            bad = 1
        tf_all = full.get("timings", {}).get(m, {}).get("rhs_evals", 0)
        ta_all = acc.get("timings", {}).get(m, {}).get("rhs_evals", 0)
        print("| %s | %s | %s | %.2e (at %s) | %d of %d | %.2e | %.4g | %.4g | %.2f | %d / %d | %.4g / %.4g |" % (
            label, m, "; ".join(ev), dmax, wmax, nbig, len(F["speeds"]), dearly, nf, na, na / nf if nf else 0, tf, ta,
            tf_all, ta_all))
        if noise:
            print("  %s %s: %d speed(s) outside the full transient's own band max(1e-3 C, |full - full+10|)%s" % (
                label, m, len(outside), (": " + "; ".join(outside)) if outside else ""))
        # the coast-down, speed by speed where both ran it (its stop rule can end the two at different speeds)
        cf = {c["speed"]: c for c in (F.get("coastdown") or {}).get("speeds", [])}
        cn = {c["speed"]: c for c in ((noise["methods"][m].get("coastdown") or {}).get("speeds", []) if noise else [])}
        cd, cw, cout, cref, cnum = 0.0, None, [], 0, 0
        for c in (A.get("coastdown") or {}).get("speeds", []):
            f = cf.get(c["speed"])
            if f is None or f["outcome"] != "ok" or c["outcome"] != "ok":
                continue
            cnum += 1
            d = max(abs(f["amplitude"][q] - c["amplitude"][q]) for q in ("x1", "y1", "x2", "y2"))
            cref += bool(c.get("settle_reference"))
            if d > cd:
                cd, cw = d, c["speed"]
            n = cn.get(c["speed"])
            band = max(1e-3, max(abs(f["amplitude"][q] - n["amplitude"][q]) for q in ("x1", "y1", "x2", "y2"))) if n else 1e-3
            if d > band:
                cout.append("%g (%.1e > %.1e%s)" % (c["speed"], d, band, ", on the run-up's attractor" if c.get("settle_reference") else ""))
        if cnum:
            print("  %s %s coast-down: %d speeds compared, %d ended on the run-up's attractor; largest amplitude difference %.2e (at %s); %d outside %s%s" % (
                label, m, cnum, cref, cd, cw, len(cout), "the band" if noise else "1e-3 C", (": " + "; ".join(cout)) if cout else ""))
    sys.exit(bad)


main()
