#!/usr/bin/env bash
# End-to-end tests of the command line: runs every tests/e2e_*.sh with $RBS pointing at the binary.
# Each part prints "ok - ..." / "not ok - ..." lines; the summary line is "N passed, N failed".
set -u
here=$(cd "$(dirname "$0")" && pwd)
export RBS=${RBS:-build/rbsreport}
export RBS=$(cd "$(dirname "$RBS")" && pwd)/$(basename "$RBS")
export TOP=$(cd "$here/.." && pwd)
pass=0; fail=0
for part in "$here"/e2e_*.sh; do
    [ -f "$part" ] || continue
    out=$(bash "$part" 2>&1); rc=$?
    printf '%s\n' "$out"
    p=$(printf '%s\n' "$out" | grep -c '^ok - ' || true)
    f=$(printf '%s\n' "$out" | grep -c '^not ok - ' || true)
    pass=$((pass + p)); fail=$((fail + f))
    if [ $rc -ne 0 ] && [ "$f" -eq 0 ]; then echo "not ok - $(basename "$part") exited $rc"; fail=$((fail + 1)); fi
done
echo "e2e: $pass passed, $fail failed"
[ $fail -eq 0 ]
