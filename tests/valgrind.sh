#!/usr/bin/env bash
# valgrind (memcheck, --leak-check=full) over end-to-end runs of the command line: one simulate at 300 rad/s
# (the CI check), a small single-thread sweep, compare, coeffs, and input-error paths (a bad file must
# be a message with no leak). Each run must finish with valgrind reporting no error and no definite/possible
# leak. Usage: bash tests/valgrind.sh [path/to/rbsreport]   (default build/rbsreport, built when missing).
# Prints "ok - ..." / "not ok - ..." and the closing line "valgrind: N passed, N failed"; exit 1 on a failure.
set -u
cd "$(dirname "$0")/.."
RBS=${1:-${RBS:-build/rbsreport}}
# valgrind is installed by the Makefile's dependency rule when missing (as root; else it prints the command)
make -s build/valgrind-tools.stamp || exit 1
[ -x "$RBS" ] || make -s "$RBS" || exit 1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
V=templates/variants
VGCODE=99 # valgrind's exit code on an error, distinct from the tool's 0..3
pass=0 fail=0
# vg "desc" EXPECTED_TOOL_EXIT args...
vg() {
    local desc=$1 want=$2; shift 2
    # one thread: libgomp keeps its pool threads alive at exit, which memcheck reports as "possibly lost"
    OMP_NUM_THREADS=1 valgrind --error-exitcode=$VGCODE --leak-check=full --errors-for-leak-kinds=definite,possible \
        --log-file="$T/vg.log" "$RBS" "$@" >"$T/out" 2>"$T/err"
    local rc=$?
    if [ "$rc" -eq "$want" ] && grep -q 'ERROR SUMMARY: 0 errors' "$T/vg.log"; then
        echo "ok - valgrind clean: $desc (exit $rc)"; pass=$((pass + 1))
    else
        echo "not ok - valgrind: $desc: exit $rc (expected $want)"; sed -n '/ERROR SUMMARY\|definitely\|possibly\|Invalid\|uninitialised/p' "$T/vg.log" | head -20
        head -c 300 "$T/err"; fail=$((fail + 1))
    fi
}

vg "simulate 300 rad/s vp" 0 simulate $V/pump-default.ini --speed 300 --method vp --revolutions 40 --transient 20
vg "simulate 300 rad/s traditional --json" 0 simulate $V/pump-default.ini --speed 300 --method traditional \
    --revolutions 40 --transient 20 --json
vg "coeffs --json" 0 coeffs $V/pump-default.ini --speed 300 --ecc 0.2 --json
vg "sweep (4 speeds, one thread)" 0 sweep $V/pump-default.ini --start 90 --stop 400 --step 100 --revolutions 40 \
    --transient 20 --threads 1 --quiet -o "$T/a"
vg "compare identical" 0 compare "$T/a/results.json" "$T/a/results.json"
python3 tests/results_json.py set "$T/a/results.json" 'methods.vp.speeds[0].motion' '"chaotic"' >"$T/m.json"
vg "compare with a regression" 3 compare "$T/m.json" "$T/a/results.json"
printf '[rotor]\nm1 = -3\n' >"$T/bad.ini"
vg "variant out of range" 2 simulate "$T/bad.ini" --speed 300
sed 's/^samples = .*/samples = nope.csv/' $V/pump-default.ini >"$T/nos.ini"
vg "missing samples file" 2 simulate "$T/nos.ini" --speed 300
cp $V/pump-default.ini "$T/hdr.ini"
sed '2s/.*/eps,rpm,vz,z,tau/' $V/pump-default-samples.csv >"$T/pump-default-samples.csv"
vg "wrong samples header" 2 simulate "$T/hdr.ini" --speed 300
printf '{"tool_version": "0.1.0"}' >"$T/bad.json"
vg "malformed results" 2 compare "$T/bad.json" "$T/a/results.json"
echo "valgrind: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
