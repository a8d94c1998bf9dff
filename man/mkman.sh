#!/bin/sh
# mkman.sh BINARY TEMPLATE DATADIR — print the man page: TEMPLATE (man/rbsreport.1.in) with @VERSION@ from
# `BINARY --version`, @DATADIR@ replaced by DATADIR and the line @KEYS@ replaced by the variant key reference
# of `BINARY --help-format` (a Markdown table) as roff .TP items. Used by the Makefile's man and install targets.
set -eu
bin=$1 in=$2 datadir=$3
ver=$("$bin" --version | awk '{ print $2 }')
keys=$(mktemp)
trap 'rm -f "$keys"' EXIT
"$bin" --help-format | awk -F '|' '
    function clean(s) { gsub(/^ +| +$/, "", s); gsub(/\\/, "\\\\e", s); gsub(/-/, "\\-", s); return s }
    NR <= 2 || NF < 7 { next }
    {
        sec = clean($2); key = clean($3); unit = clean($4); def = clean($5); rng = clean($6); what = clean($7)
        print ".TP"
        print ".B " sec " " key
        line = what "."
        if (unit != "") line = line " Unit: " unit "."
        line = line " Default: " def "."
        if (rng != "see meaning") line = line " Allowed: " rng "."
        print "\\&" line
    }' >"$keys"
[ -s "$keys" ] || { echo "mkman.sh: $bin --help-format printed no keys" >&2; exit 1; }
awk -v ver="$ver" -v datadir="$datadir" -v keys="$keys" '
    $0 == "@KEYS@" { while ((getline l < keys) > 0) print l; next }
    { gsub(/@VERSION@/, ver); gsub(/@DATADIR@/, datadir); print }' "$in"
