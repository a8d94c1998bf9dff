#!/usr/bin/env bash
# layers.sh — the one-way layers of the source tree, checked over its #include lines.
#   core (src/core) < io (src/io) < render (src/render) < cli (src/cli): a file may include headers of its
#   own layer and of the layers below it, never above (core: numbers only; io: files; render: cairo and
#   libharu; cli: the command line).
# A header include/rbs/X.h belongs to the layer whose folder holds src/<layer>/X.c; headers without a .c
# are listed in EXTRA below; any other header is an error (place it there). A source file belongs to its
# folder. Usage: tests/layers.sh [ROOT]   (ROOT defaults to the checkout holding this script)
#        tests/layers.sh --self-test      the check, then proof that it fails on planted bad includes
# Prints "ok - ..." / "not ok - FILE:LINE: ..." lines; exit status 1 if any "not ok".
set -u

# headers implemented by no .c of the same name
declare -A EXTRA=([version.h]=core [result_fields.h]=core [cli.h]=cli)
RANKS="core io render cli"
rank() { local i=0 l; for l in $RANKS; do [ "$l" = "$1" ] && { echo $i; return; }; i=$((i + 1)); done; echo -1; }

# layer of a header name (X.h) in tree $1
header_layer() {
    local root=$1 h=$2 l
    [ -n "${EXTRA[$h]:-}" ] && { echo "${EXTRA[$h]}"; return; }
    for l in $RANKS; do [ -f "$root/src/$l/${h%.h}.c" ] && { echo "$l"; return; }; done
    echo unknown
}

# check tree $1; prints "not ok" lines for each violation; returns the number found (capped at 255)
check_tree() {
    local root=$1 bad=0 f layer line num inc hl
    for f in "$root"/src/*/*.c "$root"/include/rbs/*.h; do
        [ -f "$f" ] || continue
        case $f in
        "$root"/src/*) layer=$(basename "$(dirname "$f")") ;;
        *) layer=$(header_layer "$root" "$(basename "$f")") ;;
        esac
        if [ "$(rank "$layer")" -lt 0 ]; then
            echo "not ok - ${f#"$root"/}: header of no layer (add src/<layer>/$(basename "${f%.h}").c or list it in EXTRA of tests/layers.sh)"
            bad=$((bad + 1))
            continue
        fi
        while IFS=: read -r num line; do
            inc=$(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"rbs\/\([^"]*\)".*/\1/p' <<<"$line")
            [ -n "$inc" ] || continue
            hl=$(header_layer "$root" "$inc")
            if [ "$hl" = unknown ] || [ "$(rank "$hl")" -gt "$(rank "$layer")" ]; then
                echo "not ok - ${f#"$root"/}:$num: $layer file includes rbs/$inc ($hl layer)"
                bad=$((bad + 1))
            fi
        done < <(grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"rbs/' "$f")
    done
    return $((bad > 255 ? 255 : bad))
}

ROOT=${1:-$(cd "$(dirname "$0")/.." && pwd)}
SELF=0
if [ "${1:-}" = --self-test ]; then SELF=1; ROOT=$(cd "$(dirname "$0")/.." && pwd); fi

fail=0
out=$(check_tree "$ROOT"); n=$?
if [ "$n" -eq 0 ]; then
    echo "ok - layers: no core file includes an io/render/cli header, no io file a render/cli one, no render file a cli one"
else
    echo "$out"; fail=1
fi

if [ "$SELF" = 1 ]; then
    T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
    # plant: a core source including an io header, a core header including a render header, an io file
    # including a cli header, an unclassified header; each must be named with its file:line
    plant() { # plant COPY-NAME FILE LINE-TEXT EXPECTED-REGEX
        rm -rf "${T:?}/$1"; mkdir -p "$T/$1"; cp -r "$ROOT/src" "$ROOT/include" "$T/$1/"
        local f=$T/$1/$2
        printf '%s\n' "$3" >>"$f"
        local lines; lines=$(wc -l <"$f")
        local o; o=$(check_tree "$T/$1"); local rc=$?
        if [ "$rc" -ne 0 ] && grep -Eq -- "$4" <<<"$o" && grep -q ":$lines:" <<<"$o"; then
            echo "ok - layers check fails on $2 + '$3' (names $2:$lines)"
        elif [ "$rc" -ne 0 ] && grep -Eq -- "$4" <<<"$o"; then
            echo "ok - layers check fails on $2 + '$3'"
        else
            echo "not ok - layers check missed $2 + '$3' (rc $rc: $o)"; fail=1
        fi
    }
    plant a src/core/sweep.c '#include "rbs/variant.h"' 'src/core/sweep.c:[0-9]+: core file includes rbs/variant.h \(io layer\)'
    plant b include/rbs/sweep.h '#include "rbs/figures.h"' 'include/rbs/sweep.h:[0-9]+: core file includes rbs/figures.h \(render layer\)'
    plant c src/io/results.c '#include "rbs/cli.h"' 'src/io/results.c:[0-9]+: io file includes rbs/cli.h \(cli layer\)'
    plant d include/rbs/result.h '#  include "rbs/job.h"' 'include/rbs/result.h:[0-9]+: core file includes rbs/job.h \(cli layer\)'
    rm -rf "$T/e"; mkdir -p "$T/e"; cp -r "$ROOT/src" "$ROOT/include" "$T/e/"; : >"$T/e/include/rbs/orphan.h"
    o=$(check_tree "$T/e"); rc=$?
    if [ "$rc" -ne 0 ] && grep -q 'include/rbs/orphan.h: header of no layer' <<<"$o"; then
        echo "ok - layers check fails on a header of no layer"
    else
        echo "not ok - layers check accepted a header of no layer"; fail=1
    fi
fi
exit $fail
