#!/usr/bin/env bash
# stress.sh — whole-program stress test (`make stress`): random variants drawn inside the allowed ranges of
# the variant key table (read from `rbsreport --help-format`, so the draw follows the table), each swept
# (a few of them also rendered with `run`) under a time limit. Checks per run:
#   - it ends within the limit (timeout), with exit 0, 1 or 2 (README: 0 ok, 1 runtime, 2 input error),
#     and a non-zero exit says why on stderr ("rbsreport: ...");
#   - the output folder holds a complete set (results.json and both CSVs, report.pdf for run) or nothing,
#     and no temporary file;
#   - results.json has no NaN/Infinity anywhere, every event is null (with a reason) or finite inside the
#     sweep, no event rests on a failed speed (contact, diverged, stiff), and failed speeds carry no
#     motion type of a periodic orbit.
# Usage: tests/stress.sh [-n COUNT] [-s SEED] [-t SECONDS] [-j JOBS]   (env: RBS, STRESS_N, STRESS_SEED,
#        STRESS_TIMEOUT, STRESS_JOBS, STRESS_REVS, STRESS_TRANSIENT). The seed is printed; rerun with -s SEED.
# Prints "ok - ..." / "not ok - ..." per check and closes with "stress: N passed, N failed", then the
# outcome counts (exit codes, per-speed outcomes).
set -u
here=$(cd "$(dirname "$0")" && pwd)
TOP=${TOP:-$(cd "$here/.." && pwd)}
RBS=${RBS:-$TOP/build/rbsreport}
RBS=$(cd "$(dirname "$RBS")" && pwd)/$(basename "$RBS")
N=${STRESS_N:-36}
SEED=${STRESS_SEED:-$(( $(date +%s) % 100000 ))}
LIMIT=${STRESS_TIMEOUT:-60}
JOBS=${STRESS_JOBS:-2}
REVS=${STRESS_REVS:-120}
TRANS=${STRESS_TRANSIENT:-60}
while getopts "n:s:t:j:" o; do
    case $o in
    n) N=$OPTARG ;; s) SEED=$OPTARG ;; t) LIMIT=$OPTARG ;; j) JOBS=$OPTARG ;;
    *) echo "usage: $0 [-n COUNT] [-s SEED] [-t SECONDS] [-j JOBS]" >&2; exit 2 ;;
    esac
done
W=$(mktemp -d)
[ -n "${STRESS_KEEP:-}" ] || trap 'rm -rf "$W"' EXIT
echo "stress: seed $SEED, $N variants, time limit $LIMIT CPU s per run (one thread), $JOBS at a time, $REVS revolutions ($TRANS transient)"
echo "stress: rerun with: tests/stress.sh -n $N -s $SEED -t $LIMIT"

"$RBS" --help-format > "$W/keys.md" || { echo "not ok - rbsreport --help-format failed"; echo "stress: 0 passed, 1 failed"; exit 1; }
cp "$TOP/templates/variants/pump-default-samples.csv" "$W/samples.csv"

# ---- draw the variants (python3: a seeded generator reading the key table) ----
python3 - "$W" "$SEED" "$N" "$REVS" "$TRANS" <<'PY' || { echo "not ok - variant generator failed"; echo "stress: 0 passed, 1 failed"; exit 1; }
import math, random, re, sys
W, seed, N, REVS, TRANS = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
rng = random.Random(seed)
keys = []  # (section, key, default, lo, lo_incl, hi, hi_incl)
rows = [[x.strip() for x in line.strip().strip("|").split("|")] for line in open(W + "/keys.md")]
rows = [c for c in rows if len(c) >= 6 and c[0].startswith("[")]
# the variants keep each section's default model ([rotor] threemass, [bearing] capone, ...): a key the table
# marks "(model M)" / "(models M, N)" is drawn only when the section's default model is among them (a key of
# another model is an input error, exit 2, and every variant would be one)
default_model = {c[0][1:-1]: c[3] for c in rows if c[1] == "model"}
for c in rows:
    sec, key, unit, dflt, allowed = c[0][1:-1], c[1], c[2], c[3], c[4]
    tag = re.search(r"\(models? ([a-z0-9_]+(?:, [a-z0-9_]+)*)\)$", c[5])
    if tag and default_model.get(sec) not in tag.group(1).split(", "):
        continue
    m = re.match(r"^(-?[0-9.e+]+) (<=|<) x (<=|<) (-?[0-9.e+]+)$", allowed)
    if not m or sec in ("sweep", "report", "operating"):  # operating: no default, tied to the sweep
        continue
    try:  # optional keys without a numeric default (bearing.clearance_min "0.8 x clearance", ...) are left out
        d = float(dflt.split(",")[0])
    except ValueError:
        continue
    keys.append((sec, key, d, float(m.group(1)), m.group(2) == "<=", float(m.group(4)), m.group(3) == "<="))
assert len(keys) >= 25, "key table not understood (%d numeric keys)" % len(keys)

def inside(v, lo, li, hi, hh):
    return (v >= lo if li else v > lo) and (v <= hi if hh else v < hi)

def draw(d, lo, li, hi, hh):
    for _ in range(100):
        r = rng.random()
        if r < 0.5:        # near the default: a factor up to 3 either way (signed: plus noise)
            v = d * 10 ** rng.uniform(-0.5, 0.5) if d != 0 else rng.uniform(lo, hi) * 0.1
            if d <= 0:
                v = d + rng.uniform(-0.3, 0.3) * max(abs(d), 0.1)
        elif r < 0.9 and lo >= 0 and hi > 0:   # anywhere in the range, log-uniform over its decades
            a = max(lo, hi * 1e-6) if lo == 0 else lo
            v = 10 ** rng.uniform(math.log10(a), math.log10(hi))
        else:              # anywhere, uniform (reaches the signed and the upper parts of the range)
            v = rng.uniform(lo, hi)
            if lo == 0 and li and rng.random() < 0.3:
                v = 0.0
        if inside(v, lo, li, hi, hh):
            return v
    return d

for i in range(N):
    vals = {}
    for sec, key, d, lo, li, hi, hh in keys:
        vals[(sec, key)] = draw(d, lo, li, hi, hh)
    # cross-key rule of the table: 1 + z > 0 is in the range already; keep e1 inside the seal clearance
    start = rng.uniform(40, 1500)
    nsp = rng.randint(2, 4)
    step = rng.uniform(20, 300)
    stop = start + step * (nsp - 1)
    speeds = sorted(rng.uniform(start, stop) for _ in range(rng.randint(1, 2)))
    mode = rng.choice(["continuation", "independent", "coastdown"])
    kernel = rng.choice(["linear", "cubic", "quintic", "thin-plate"])
    ef = rng.choice(["childs", "paper"])
    with open("%s/v%03d.ini" % (W, i), "w") as f:
        f.write("; stress variant %d of seed %d\n[variant]\nname = stress-%03d\ndescription = random variant %d\n"
                % (i, seed, i, i))
        cur = None
        for sec, key, d, lo, li, hi, hh in keys:
            if sec != cur:
                f.write("[%s]\n" % sec)
                cur = sec
                if sec == "seal":
                    f.write("e_formula = %s\n" % ef)
                if sec == "vp":
                    f.write("samples = samples.csv\nkernel = %s\n" % kernel)
            f.write("%s = %.6g\n" % (key, vals[(sec, key)]))
        if "vp" not in {k[0] for k in keys}:
            f.write("[vp]\nsamples = samples.csv\nkernel = %s\n" % kernel)
        f.write("[sweep]\nstart = %.6g\nstop = %.6g\nstep = %.6g\nrevolutions = %d\ntransient = %d\n"
                "tolerance = 1e-8\nmode = %s\n" % (start, stop + 1e-6 * step, step, REVS, TRANS, mode))
        f.write("[report]\ntemplate = nightly\nspeeds = %s\n" % ", ".join("%.6g" % s for s in speeds))
PY

# %.6g may print a value just outside an open bound (e.g. 0 for a tiny positive); such a variant is then an
# input error (exit 2), which is a documented outcome too.

# ---- one run: VARIANT INDEX -> $W/r<i>.res (lines "ok - ..." / "not ok - ...", and a summary line) ----
one() {
    local i=$1 ini=$W/v$(printf %03d "$1").ini out=$W/o$1 res=$W/r$1.res cmd
    # every 6th variant goes through `run` (sweep + report), the others through `sweep`
    if [ $((i % 6)) -eq 5 ]; then cmd=run; else cmd=sweep; fi
    local t0 t1 rc
    t0=$(date +%s%N)
    # the limit is on CPU time (one thread: the same on a busy machine); a wall-clock guard of 5x kills a
    # run that is stuck without using the CPU
    local TIMEFORMAT='%U %S'
    if [ $cmd = run ]; then
        { time timeout -s KILL $((5 * LIMIT)) bash -c 'ulimit -t "$1"; shift; exec "$@"' _ "$LIMIT" "$RBS" run "$ini" \
            -o "$out" --template nightly --threads 1 --quiet >"$W/e$i.out" 2>"$W/e$i.err"; } 2>"$W/t$i"; rc=$?
    else
        { time timeout -s KILL $((5 * LIMIT)) bash -c 'ulimit -t "$1"; shift; exec "$@"' _ "$LIMIT" "$RBS" sweep "$ini" \
            -o "$out" --threads 1 --quiet >"$W/e$i.out" 2>"$W/e$i.err"; } 2>"$W/t$i"; rc=$?
    fi
    t1=$(date +%s%N)
    local ms=$(( (t1 - t0) / 1000000 )) cpu
    cpu=$(awk '{ printf "%.1f", $1 + $2 }' "$W/t$i" 2>/dev/null)
    {
        local tag="variant $i ($cmd)"
        # ulimit -t ends a run over the limit with SIGKILL (137) or SIGXCPU (152)
        if [ "$rc" -eq 137 ] || [ "$rc" -eq 152 ]; then echo "not ok - $tag: did not end within $LIMIT CPU s (killed after $ms ms wall)"; rc=137;
        else echo "ok - $tag: ended in ${cpu} CPU s ($ms ms wall)"; fi
        case $rc in
        0|1|2) echo "ok - $tag: exit $rc is a documented code" ;;
        137) : ;;
        *) echo "not ok - $tag: exit $rc is not 0, 1 or 2: $(head -c 200 "$W/e$i.err")" ;;
        esac
        if [ "$rc" -ne 0 ] && [ "$rc" -ne 137 ]; then
            if grep -q '^rbsreport: ' "$W/e$i.err"; then echo "ok - $tag: exit $rc says why on stderr";
            else echo "not ok - $tag: exit $rc without a message"; fi
        fi
        local dir=$out
        [ $cmd = run ] && dir=$out/stress-$(printf %03d "$i")
        python3 - "$dir" "$cmd" "$rc" "$tag" <<'PY'
import json, math, os, sys
d, cmd, rc, tag = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
setf = ["results.json", "results.bin", "sweep-vp.csv", "sweep-traditional.csv"] + (["report.pdf"] if cmd == "run" else [])
have = [f for f in setf if os.path.exists(os.path.join(d, f))]
tmp = [f for f in (os.listdir(d) if os.path.isdir(d) else []) if f.startswith(".") and f not in (".", "..")]
if rc == 137:
    print("SUMMARY rc=137")
    sys.exit(0)
if have and len(have) != len(setf):
    print("not ok - %s: incomplete output set: %s" % (tag, ", ".join(have)))
elif have and rc != 0:
    print("not ok - %s: exit %d but outputs written" % (tag, rc))
else:
    print("ok - %s: a complete set or nothing (%d files)" % (tag, len(have)))
print(("not ok - %s: temporary files left: %s" % (tag, tmp)) if tmp else "ok - %s: no temporary file" % tag)
if "results.json" not in have:
    print("SUMMARY rc=%d" % rc)
    sys.exit(0)
txt = open(os.path.join(d, "results.json")).read()
def bad_const(c):
    raise ValueError("non-finite constant " + c)
try:
    r = json.loads(txt, parse_constant=bad_const)
except ValueError as e:
    print("not ok - %s: results.json: %s" % (tag, e)); print("SUMMARY rc=%d" % rc); sys.exit(0)
problems = []
def walk(x, p):
    if isinstance(x, float) and not math.isfinite(x):
        problems.append(p)
    elif isinstance(x, dict):
        for k, v in x.items(): walk(v, p + "." + k)
    elif isinstance(x, list):
        for j, v in enumerate(x): walk(v, "%s[%d]" % (p, j))
walk(r, "$")
lo, hi, step = r["sweep"]["start"], r["sweep"]["stop"], r["sweep"]["step"]
counts = {}
for name, m in r["methods"].items():
    sp = m["speeds"]
    for s in sp:
        counts[s["outcome"]] = counts.get(s["outcome"], 0) + 1
        if s["outcome"] != "ok" and s["motion"] in ("period-1", "period-n", "quasi-periodic", "chaotic"):
            problems.append("%s %g: outcome %s with motion %s" % (name, s["speed"], s["outcome"], s["motion"]))
    okspeeds = [s["speed"] for s in sp if s["outcome"] == "ok"]
    for ev in ("critical_speed", "bifurcation_speed", "oil_whirl_speed", "stability_threshold"):
        v = m["events"].get(ev)
        if v is None:
            if not m["events"].get(ev + "_reason"):
                problems.append("%s %s: absent without a reason" % (name, ev))
            if "nan" in str(m["events"].get(ev + "_reason", "")).split():
                problems.append("%s %s: reason mentions nan" % (name, ev))
            continue
        if not (lo - 1e-9 <= v <= hi + 1e-9):
            problems.append("%s %s = %g outside the sweep %g..%g" % (name, ev, v, lo, hi))
        if ev != "stability_threshold":
            # an event must rest on a speed that produced results (within one step of it)
            if not any(abs(v - s) <= step * (1 + 1e-9) for s in okspeeds):
                problems.append("%s %s = %g rests on failed speeds" % (name, ev, v))
if problems:
    print("not ok - %s: results.json: %s" % (tag, "; ".join(problems[:4])))
else:
    print("ok - %s: results.json finite, events valid (%s)" % (tag, ", ".join("%s %d" % kv for kv in sorted(counts.items()))))
print("SUMMARY rc=%d %s" % (rc, " ".join("%s=%d" % kv for kv in sorted(counts.items()))))
PY
    } > "$res"
}
export -f one
export W RBS LIMIT

t0=$(date +%s)
seq 0 $((N - 1)) | xargs -P "$JOBS" -I{} bash -c 'one {}'
t1=$(date +%s)

pass=0; fail=0
for i in $(seq 0 $((N - 1))); do
    grep -E '^(not )?ok - ' "$W/r$i.res"
done
pass=$(cat "$W"/r*.res | grep -c '^ok - ' || true)
fail=$(cat "$W"/r*.res | grep -c '^not ok - ' || true)
missing=0
for i in $(seq 0 $((N - 1))); do [ -s "$W/r$i.res" ] || missing=$((missing + 1)); done
[ $missing -eq 0 ] || { echo "not ok - $missing runs left no result"; fail=$((fail + missing)); }
# a pass in which no variant swept tests nothing (since stop 29 every drawn variant was an input error
# until the generator learnt the model keys): at least one run must end with exit 0
if [ "$N" -gt 0 ]; then
    if cat "$W"/r*.res 2>/dev/null | grep -Eq '^SUMMARY rc=0( |$)'; then pass=$((pass + 1)); echo "ok - at least one variant swept (exit 0)"
    else fail=$((fail + 1)); echo "not ok - no variant swept (exit 0): the generator draws only input errors"; fi
fi
# outcome counts: exit codes and per-speed outcomes over all runs
python3 - "$W" "$N" $((t1 - t0)) <<'PY'
import glob, re, sys
W, N, secs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rc, oc = {}, {}
for f in glob.glob(W + "/r*.res"):
    for line in open(f):
        if line.startswith("SUMMARY"):
            parts = line.split()[1:]
            c = parts[0].split("=")[1]
            rc[c] = rc.get(c, 0) + 1
            for p in parts[1:]:
                k, v = p.split("=")
                oc[k] = oc.get(k, 0) + int(v)
print("stress: %d variants in %d s; exit codes: %s; speeds: %s" % (
    N, secs, ", ".join("%s x%d" % kv for kv in sorted(rc.items())) or "none",
    ", ".join("%s %d" % kv for kv in sorted(oc.items())) or "none"))
PY
echo "stress: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
