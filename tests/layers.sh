#!/usr/bin/env bash
# layers.sh — the one-way layers of the source tree, checked over its #include lines.
#   core (src/core) < io (src/io) < render (src/render) < cli (src/cli): a file may include headers of its
#   own layer and of the layers below it, never above (core: numbers only; io: files; render: cairo and
#   libharu; cli: the command line).
# A header include/rbs/X.h belongs to the layer whose folder holds src/<layer>/X.c; headers without a .c
# are listed in EXTRA below; any other header is an error (place it there). A source file belongs to its
# folder. Public headers (include/rbs/, installed) include no private one (src/include/rbs/, same "rbs/X.h"
# spelling, not installed), and no name is both. Usage: tests/layers.sh [ROOT]   (ROOT defaults to the checkout holding this script)
#        tests/layers.sh --self-test      the check, then proof that it fails on planted bad includes
# Prints "ok - ..." / "not ok - FILE:LINE: ..." lines; exit status 1 if any "not ok".
set -u

# headers implemented by no .c of the same name
declare -A EXTRA=([version.h]=core [result_fields.h]=core [cli.h]=cli [rbs.h]=render)
RANKS="core io render cli"
# check tree $1; prints "not ok" lines for each violation; returns the number found (capped at 255).
# One grep over every file and one awk pass (a shell loop per include took most of a minute).
check_tree() {
    local root=$1 h l c
    local files=("$root"/src/*/*.c "$root"/include/rbs/*.h "$root"/src/include/rbs/*.h)
    {
        # the layer of each header name: EXTRA first, then the lowest layer with src/<layer>/X.c
        for h in "${!EXTRA[@]}"; do echo "L $h ${EXTRA[$h]}"; done
        for l in $RANKS; do
            for c in "$root"/src/"$l"/*.c; do [ -f "$c" ] && echo "L $(basename "${c%.c}").h $l"; done
        done
        for c in "$root"/src/include/rbs/*.h; do [ -f "$c" ] && echo "P $(basename "$c")"; done
        for c in "${files[@]}"; do [ -f "$c" ] && echo "F $c"; done
        grep -Hn '^[[:space:]]*#[[:space:]]*include[[:space:]]*"rbs/' "${files[@]}" 2>/dev/null | sed 's/^/I /'
    } | awk -v root="$root/" -v ranks="$RANKS" '
        BEGIN { n = split(ranks, R, " "); for (i = 1; i <= n; i++) RANK[R[i]] = i - 1 }
        function rank(l) { return (l in RANK) ? RANK[l] : -1 }
        function rel(f) { return index(f, root) == 1 ? substr(f, length(root) + 1) : f }
        function layer_of(f,   b, parts, k) {
            if (index(f, root "src/") == 1 && index(f, root "src/include/") != 1) { k = split(rel(f), parts, "/"); return parts[2] }
            b = f; sub(/.*\//, "", b); return (b in HL) ? HL[b] : "unknown"
        }
        $1 == "L" { if (!($2 in HL)) HL[$2] = $3; next }
        $1 == "P" { PRIV[$2] = 1; next }
        $1 == "F" {
            f = substr($0, 3); fl = layer_of(f)
            if (index(f, root "include/rbs/") == 1) {
                b = f; sub(/.*\//, "", b); PUB[f] = 1
                if (b in PRIV) { printf "not ok - %s: both a public and a private header (src/include/rbs/%s)\n", rel(f), b; bad++ }
            }
            if (rank(fl) < 0) {
                b = f; sub(/.*\//, "", b); sub(/\.h$/, "", b)
                printf "not ok - %s: header of no layer (add src/<layer>/%s.c or list it in EXTRA of tests/layers.sh)\n", rel(f), b
                bad++; SKIP[f] = 1
            }
            next
        }
        $1 == "I" {
            rest = substr($0, 3); p = index(rest, ":"); f = substr(rest, 1, p - 1); rest = substr(rest, p + 1)
            p = index(rest, ":"); num = substr(rest, 1, p - 1); line = substr(rest, p + 1)
            if (f in SKIP) next
            if (!match(line, /"rbs\/[^"]*"/)) next
            inc = substr(line, RSTART + 5, RLENGTH - 6)
            hl = (inc in HL) ? HL[inc] : "unknown"; fl = layer_of(f)
            if (hl == "unknown" || rank(hl) > rank(fl)) {
                printf "not ok - %s:%s: %s file includes rbs/%s (%s layer)\n", rel(f), num, fl, inc, hl
                bad++
            }
            if ((f in PUB) && (inc in PRIV)) {
                printf "not ok - %s:%s: public header includes private rbs/%s (src/include/rbs/)\n", rel(f), num, inc
                bad++
            }
        }
        END { exit bad > 255 ? 255 : bad }'
}

ROOT=${1:-$(cd "$(dirname "$0")/.." && pwd)}
SELF=0
if [ "${1:-}" = --self-test ]; then SELF=1; ROOT=$(cd "$(dirname "$0")/.." && pwd); fi

fail=0
out=$(check_tree "$ROOT"); n=$?
if [ "$n" -eq 0 ]; then
    echo "ok - layers: no core file includes an io/render/cli header, no io file a render/cli one, no render file a cli one; no public header includes a private one"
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
    plant f include/rbs/sweep.h '#include "rbs/spectrum.h"' 'include/rbs/sweep.h:[0-9]+: public header includes private rbs/spectrum.h'
    plant g src/include/rbs/spectrum.h '#include "rbs/figkit.h"' 'src/include/rbs/spectrum.h:[0-9]+: core file includes rbs/figkit.h \(render layer\)'
    rm -rf "$T/e"; mkdir -p "$T/e"; cp -r "$ROOT/src" "$ROOT/include" "$T/e/"; : >"$T/e/include/rbs/orphan.h"
    o=$(check_tree "$T/e"); rc=$?
    if [ "$rc" -ne 0 ] && grep -q 'include/rbs/orphan.h: header of no layer' <<<"$o"; then
        echo "ok - layers check fails on a header of no layer"
    else
        echo "not ok - layers check accepted a header of no layer"; fail=1
    fi
    rm -rf "$T/h"; mkdir -p "$T/h"; cp -r "$ROOT/src" "$ROOT/include" "$T/h/"; cp "$ROOT/include/rbs/sim.h" "$T/h/src/include/rbs/"
    o=$(check_tree "$T/h"); rc=$?
    if [ "$rc" -ne 0 ] && grep -q 'include/rbs/sim.h: both a public and a private header' <<<"$o"; then
        echo "ok - layers check fails on a header both public and private"
    else
        echo "not ok - layers check accepted a header both public and private"; fail=1
    fi
fi
exit $fail
