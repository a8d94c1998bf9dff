# e2e part: SIGINT/SIGTERM end `render`, `figures` and the render phase of a cached `run` within a second,
# exit 128 + signal, and leave no output or temporary file. A render has exactly two allowed outcomes: that
# (interrupted: no report.pdf) or, when the signal lands during the final write, a clean finish (exit 0, a
# complete report.pdf); anything else fails. Needs a full-size results.json: one run of
# pump-default (about 10-20 CPU-s). Usage: RBS=build/rbsreport TOP=$PWD bash tests/e2e_render_signals.sh
. "$TOP/tests/e2e_lib.sh"

# sig CMD... : start CMD, send the signal $SIG after $DELAY s (or, with $WAIT_FOR set, once its stderr
# matches that regex), then print "<rc> <CPU seconds it used after the signal> <wall seconds>"; rc -N
# means killed by signal N (the default action, taken while results.json is read: nothing is written
# there), 128+N an exit of the handler. DONE when the command ended before the signal. The bound is on
# CPU seconds after the signal (the machine may be shared: wall time is only checked to be under 10 s).
sig() {
    python3 - "$SIG" "$DELAY" "${WAIT_FOR:-}" "$@" <<'EOF'
import os, re, signal, subprocess, sys, time
sig, delay, pat, cmd = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3], sys.argv[4:]
p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
t0 = time.monotonic()
if pat:
    while p.poll() is None and time.monotonic() - t0 < 120:
        line = p.stderr.readline()
        if re.search(pat, line):
            break
else:
    while p.poll() is None and time.monotonic() - t0 < delay:
        time.sleep(0.01)
if p.poll() is not None:
    print("DONE", p.returncode)
    sys.exit(0)
def cpu_now(pid):  # utime + stime of the process so far [s] (threads included)
    try:
        f = open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()
        return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return 0.0
c_sig = cpu_now(p.pid)
ts = time.monotonic()
p.send_signal(sig)
deadline = ts + 20
status = None
while time.monotonic() < deadline:
    pid, st, ru = os.wait4(p.pid, os.WNOHANG)
    if pid:
        status = st
        break
    time.sleep(0.005)
if status is None:
    p.kill()
    print("TIMEOUT", -9)
    sys.exit(0)
wall = time.monotonic() - ts
rc = os.waitstatus_to_exitcode(status)
p.returncode = rc
cpu = max(0.0, ru.ru_utime + ru.ru_stime - c_sig)
print(rc, "%.3f" % cpu, "%.3f" % wall)
EOF
}

# check DESC EXPECTED_RC RC CPU WALL: an exit of the handler (or a default kill while reading) that took
# at most 1 CPU-second after the signal (and under 10 s of wall time)
check() {
    local desc=$1 want=$2 rc=$3 cpu=$4 wall=${5:-}
    local sn=$((want - 128))
    if [ "$rc" = "$want" ] || [ "$rc" = "-$sn" ]; then
        if python3 -c "import sys; sys.exit(0 if float('$cpu') <= 1.0 and float('$wall') < 10 else 1)"; then
            ok "$desc: exit $rc, ${cpu} CPU-s (${wall} s) after the signal"
        else
            nok "$desc: exit $rc but ${cpu} CPU-s (${wall} s) after the signal (more than 1 CPU-s)"
        fi
    else
        nok "$desc: got '$rc $cpu $wall', expected exit $want within 1 s"
    fi
}

# no_leftovers DIR DESC: DIR holds no temporary files (dot files, *.tmp*, *.new-*)
no_leftovers() {
    local left
    left=$(find "$1" -mindepth 1 \( -name '.*' -o -name '*tmp*' -o -name '*.new-*' \) 2>/dev/null | head -3)
    if [ -z "$left" ]; then ok "$2: no temporary file left"; else nok "$2: left $left"; fi
}

# ---- a full-size result (one real run) ----
expect_exit 0 "run pump-default (the full-size results.json used below)" \
    "$RBS" run "$V/pump-default.ini" -o "$T/run" --quiet
R=$T/run/pump-default/results.json
[ -s "$R" ] || { nok "no results.json"; exit 0; }

# how long reading takes (a report with one section: practically only the read) and how long the whole
# build takes on one thread; the design review renders in well under a second, so the late signals are
# spread over the build (after the read) and a render that finished before its signal is said so
printf 'section events\n' >"$T/events.tmpl"
t0=$(date +%s.%N)
"$RBS" render "$R" --template "$T/events.tmpl" -o "$T/events.pdf" >/dev/null 2>&1
t1=$(date +%s.%N)
"$RBS" render "$R" --threads 1 -o "$T/full.pdf" >/dev/null 2>&1
t2=$(date +%s.%N)
LATE=$(python3 -c "print(round(($t1 - $t0) * 1.3 + 0.4, 2))")
DELAYS=$(python3 -c "
r, f = $t1 - $t0, $t2 - $t1
print(' '.join('%.2f' % (r + k * max(f - r, 0.05) / 6) for k in range(1, 6)))")

# ---- render: early (reading) and late (building the report) ----
# render_sig SIG WANT DELAY: one interrupted render; counts a handled build signal in $handled
handled=0
render_sig() {
    local d=$3 dir="$T/r$1-$3"
    mkdir -p "$dir"
    read -r rc cpu wall < <(SIG=$1 DELAY=$d sig "$RBS" render "$R" --threads 1 -o "$dir/report.pdf")
    if [ "$rc" = DONE ]; then # finished before the signal: then it must be the complete report
        if [ "$cpu" = 0 ] && pdfinfo "$dir/report.pdf" >/dev/null 2>&1; then ok "render finished before signal $1 at ${d}s: a complete report"; else
            nok "render finished before signal $1 at ${d}s with '$cpu' or an unreadable report"; fi
        return
    fi
    if [ "$rc" = 0 ]; then
        # the signal landed during the final write (the report was built, its bytes were going to disk):
        # the one other allowed outcome is a clean finish, exit 0 with the complete report
        if pdfinfo "$dir/report.pdf" >/dev/null 2>&1 && qpdf --check "$dir/report.pdf" >/dev/null 2>&1; then
            ok "render, signal $1 after ${d}s landed during the final write: finished cleanly (exit 0, a complete report)"
        else
            nok "render, signal $1 after ${d}s: exit 0 without a complete report"
        fi
        no_leftovers "$dir" "render finished as signal $1 came"
        return
    fi
    check "render, signal $1 after ${d}s" "$2" "$rc" "$cpu" "$wall"
    [ "$rc" = "$2" ] && handled=$((handled + 1))
    if [ -e "$dir/report.pdf" ]; then nok "render interrupted after ${d}s wrote report.pdf"; else ok "render interrupted after ${d}s: no report.pdf"; fi
    no_leftovers "$dir" "render interrupted after ${d}s"
}
render_sig 2 130 0.3
handled=0 # from here on the signals come after the read: in the build
k=0
for d in $DELAYS; do
    if [ $((k % 2)) = 0 ]; then render_sig 2 130 "$d"; else render_sig 15 143 "$d"; fi
    k=$((k + 1))
done
if [ "$handled" -ge 1 ]; then ok "the report build itself was interrupted ($handled of 5 times after the read)"; else
    nok "no signal reached the report build (delays $DELAYS s after a read of about $LATE s); its stop check is untested"; fi

# ---- the signal during the final write (RBS_TEST_FAULT=slow:NAME holds the commit a second): exactly one
# of the two outcomes, a clean finish (exit 0, the complete report) or nothing left (128 + signal) ----
for s in 2 15; do
    mkdir -p "$T/fw$s"
    read -r rc cpu wall < <(SIG=$s WAIT_FOR='test: committing fw.pdf' DELAY=0 RBS_TEST_FAULT=slow:fw.pdf \
        sig "$RBS" render "$R" --threads 1 -o "$T/fw$s/fw.pdf")
    if [ "$rc" = 0 ] && pdfinfo "$T/fw$s/fw.pdf" >/dev/null 2>&1 && qpdf --check "$T/fw$s/fw.pdf" >/dev/null 2>&1; then
        ok "signal $s during the final write: finished cleanly (exit 0, a complete report)"
    elif [ "$rc" = $((128 + s)) ] && [ ! -e "$T/fw$s/fw.pdf" ]; then
        ok "signal $s during the final write: nothing left (exit $rc)"
    else
        nok "signal $s during the final write: '$rc $cpu $wall', report $([ -e "$T/fw$s/fw.pdf" ] && echo present || echo absent)"
    fi
    no_leftovers "$T/fw$s" "signal $s during the final write"
done

# ---- run on a cached result: the signal during the render phase ----
before=$(sha256sum "$T/run/pump-default/report.pdf" | cut -d' ' -f1)
read -r rc cpu wall < <(SIG=2 WAIT_FOR='cached sweeps reused' DELAY=0 sig "$RBS" run "$V/pump-default.ini" -o "$T/run")
check "run (cached), SIGINT in the render phase" 130 "$rc" "$cpu" "$wall"
after=$(sha256sum "$T/run/pump-default/report.pdf" | cut -d' ' -f1)
[ "$before" = "$after" ] && ok "cached run interrupted: the earlier report.pdf is untouched" ||
    nok "cached run interrupted: report.pdf changed"
no_leftovers "$T/run" "cached run interrupted"

# ---- figures: between figures ----
# one OpenMP thread at 300 dpi: the export (on the OpenMP threads since issue 23, and much faster) must still
# outlast the late signal, or "not interrupted" says nothing about the signal handling
read -r rc cpu wall < <(OMP_NUM_THREADS=1 SIG=2 DELAY=$LATE sig "$RBS" figures "$R" --format png --dpi 300 -o "$T/figs")
check "figures, SIGINT after ${LATE}s" 130 "$rc" "$cpu" "$wall"
total=$("$RBS" figures "$R" --list | wc -l)
got=$(find "$T/figs" -name '*.png' 2>/dev/null | wc -l)
[ "$got" -lt "$total" ] && ok "figures interrupted: $got of $total written" || nok "figures not interrupted: $got of $total"
no_leftovers "$T/figs" "figures interrupted"
for f in "$T"/figs/*.png; do
    [ -e "$f" ] || continue
    python3 -c "import sys; d=open('$f','rb').read(); sys.exit(0 if d[:8]==b'\x89PNG\r\n\x1a\n' and d[-8:-4]==b'IEND' else 1)" ||
        nok "figures interrupted: $f is not a complete PNG"
done
ok "figures interrupted: every written PNG is complete"
