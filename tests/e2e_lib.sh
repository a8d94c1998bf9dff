# Helpers sourced by tests/e2e_*.sh: expect_exit CODE DESC -- CMD...; expect_stderr PATTERN; tmpdir per part.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
V=$TOP/templates/variants
LAST_ERR=$T/last.err
LAST_OUT=$T/last.out
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
# expect_exit CODE "description" cmd args...   (stdout -> $LAST_OUT, stderr -> $LAST_ERR)
expect_exit() {
    local code=$1 desc=$2; shift 2
    "$@" >"$LAST_OUT" 2>"$LAST_ERR"; local rc=$?
    if [ "$rc" -eq "$code" ]; then ok "$desc (exit $rc)"; else nok "$desc: exit $rc, expected $code; stderr: $(head -c 300 "$LAST_ERR")"; fi
}
# expect_err REGEX "description": the last stderr matches REGEX (extended grep)
expect_err() {
    if grep -Eq -- "$1" "$LAST_ERR"; then ok "$2"; else nok "$2: stderr '$(head -c 300 "$LAST_ERR")' does not match /$1/"; fi
}
expect_out() {
    if grep -Eq -- "$1" "$LAST_OUT"; then ok "$2"; else nok "$2: stdout '$(head -c 300 "$LAST_OUT")' does not match /$1/"; fi
}
