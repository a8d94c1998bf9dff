# e2e: `make install` into a temporary DESTDIR puts the binary, the templates, the shipped variants and the
# man page where a Debian tool has them; the installed binary runs coeffs, simulate and a small sweep on the
# installed default variant from another folder; --help for every command and --version work; uninstall
# removes it all.
. "$(dirname "$0")/e2e_lib.sh"

# `make install` as a user runs it; called from `make e2e` the command-line variables of that make
# (SANITIZE=..., WERROR=1) reach this one through MAKEFLAGS, so it installs the build under test
root=$T/root
prefix=/usr/local
if make -s -C "$TOP" DESTDIR="$root" install >"$T/install.out" 2>&1; then
    ok "make install DESTDIR=... PREFIX=$prefix"
else
    nok "make install failed: $(tail -c 400 "$T/install.out")"
fi
P=$root$prefix
bin=$P/bin/rbsreport
share=$P/share/rbsreport
[ -x "$bin" ] && ok "binary installed executable in bin/" || nok "no executable $bin"
[ "$(stat -c %a "$bin" 2>/dev/null)" = 755 ] && ok "binary mode 755" || nok "binary mode $(stat -c %a "$bin" 2>/dev/null)"
for f in "$TOP"/templates/variants/*.ini "$TOP"/templates/variants/*.csv; do
    n=$(basename "$f")
    cmp -s "$f" "$share/variants/$n" && ok "variant file $n installed" || nok "variant file $n missing or differs"
done
for f in "$TOP"/templates/*.tmpl; do
    [ -f "$f" ] || continue
    n=$(basename "$f")
    cmp -s "$f" "$share/$n" && ok "template $n installed" || nok "template $n missing or differs"
done
man1=$P/share/man/man1/rbsreport.1
if [ -f "$man1" ]; then
    ok "man page rbsreport(1) installed in share/man/man1"
    grep -q '^\.TH RBSREPORT 1' "$man1" && ok "man page header" || nok "man page has no .TH RBSREPORT 1"
    grep -q '@[A-Z]*@' "$man1" && nok "man page has unreplaced @...@ markers" || ok "man page markers replaced"
    grep -q "rbsreport $("$RBS" --version | awk '{print $2}')" "$man1" && ok "man page carries the version" \
        || nok "man page without the tool version"
    grep -q '^\.B \[rotor\] m1' "$man1" && ok "man page lists the variant keys" || nok "man page lacks the key reference"
    if command -v groff >/dev/null 2>&1; then
        w=$(groff -man -ww -z "$man1" 2>&1)
        [ -z "$w" ] && ok "man page formats without groff warnings" || nok "groff warnings: $(printf '%s' "$w" | head -c 300)"
    fi
    if command -v man >/dev/null 2>&1; then
        MANWIDTH=80 man -l "$man1" 2>/dev/null | grep -q 'EXIT STATUS' && ok "man -l renders the page" \
            || nok "man -l does not render the page"
    fi
else
    nok "no man page at $man1"
fi
# the installed binary looks for templates under PREFIX/share/rbsreport (compiled in)
grep -aq "$prefix/share/rbsreport" "$bin" && ok "binary knows its data folder $prefix/share/rbsreport" \
    || nok "binary does not name $prefix/share/rbsreport"
# a different PREFIX rebuilds what has the data folder compiled in (never installs a stale path)
stamps() { find "$TOP/build" -name datadir.stamp -printf '%p %T@\n' 2>/dev/null | sort; }
before=$(stamps)
make -n -C "$TOP" PREFIX=/opt/rbs-e2e DESTDIR="$T/other" install >"$T/n.out" 2>&1
grep -q 'src/cli/main.c' "$T/n.out" && ok "PREFIX change rebuilds the objects with RBS_DATADIR" \
    || nok "make install PREFIX=/opt/... would not rebuild main.o"
[ "$(stamps)" = "$before" ] && ok "dry run left the PREFIX stamp alone" || nok "datadir stamp changed by make -n"

# run the installed binary from somewhere else
mkdir -p "$T/elsewhere"
touch "$T/installed.ref"
sleep 1
cd "$T/elsewhere" || exit 1
iv=$share/variants/pump-default.ini
expect_exit 0 "installed --version" "$bin" --version
expect_out '^rbsreport [0-9]+\.[0-9]+\.[0-9]+' "version line"
expect_exit 0 "installed --help" "$bin" --help
expect_out '^usage: rbsreport COMMAND' "--help usage line"
for c in run sweep render figures compare coeffs simulate; do
    expect_exit 0 "installed $c --help" "$bin" "$c" --help
    expect_out "usage: rbsreport $c" "$c --help prints its usage"
done
expect_exit 0 "installed help compare" "$bin" help compare
expect_out 'usage: rbsreport compare' "help COMMAND prints the command's usage"
expect_exit 0 "installed --help-format" "$bin" --help-format
expect_out '\[rotor\] \| m1 \| kg' "key reference"
expect_exit 0 "installed coeffs on the installed default variant" "$bin" coeffs "$iv" --speed 300 --ecc 0.2
[ -s "$LAST_OUT" ] && ok "coeffs printed a table" || nok "coeffs printed nothing"
expect_exit 0 "installed simulate on the installed default variant" "$bin" simulate "$iv" --speed 300 --method vp \
    --revolutions 40 --transient 20
[ -s "$LAST_OUT" ] && ok "simulate printed its result" || nok "simulate printed nothing"
expect_exit 0 "installed simulate --json" "$bin" simulate "$iv" --speed 300 --method traditional --revolutions 40 \
    --transient 20 --json
head -c 1 "$LAST_OUT" | grep -q '{' && ok "simulate --json is JSON" || nok "simulate --json output: $(head -c 100 "$LAST_OUT")"
expect_exit 0 "installed sweep writes under the current folder" "$bin" sweep "$iv" --start 90 --stop 400 --step 100 \
    --revolutions 40 --transient 20 --quiet
[ -f "$T/elsewhere/out/pump-default/results.json" ] && ok "results in ./out/pump-default/" || nok "no ./out/pump-default/results.json"
# the main job from the installed files: a staged (DESTDIR) install is not at its PREFIX, so point the
# template lookup at the staged share folder the way a packager's test would
RBS_TEMPLATE_DIR=$share expect_exit 0 "installed run of the installed default variant writes its report" "$bin" run "$iv" \
    --start 90 --stop 1490 --step 350 --revolutions 60 --transient 40 --quiet -o "$T/elsewhere/runout"
[ -s "$T/elsewhere/runout/pump-default/report.pdf" ] && pdfinfo "$T/elsewhere/runout/pump-default/report.pdf" >/dev/null 2>&1 \
    && ok "installed run: report.pdf parses" || nok "installed run: no valid report.pdf"
[ -s "$T/elsewhere/runout/index.pdf" ] && ok "installed run: index.pdf" || nok "installed run: no index.pdf"
[ -z "$(find "$share" -newer "$T/installed.ref" 2>/dev/null)" ] && ok "nothing written into the installed share folder" \
    || nok "files written under $share"
cd "$TOP" || exit 1

# the library: librbs.a, its headers and rbs.pc; doc/example.c built with the installed pkg-config file
# (its prefix pointed at the staged install) and run on the installed default variant
[ -f "$P/lib/librbs.a" ] && ok "librbs.a installed" || nok "no $P/lib/librbs.a"
[ -f "$P/include/rbs/variant.h" ] && [ -f "$P/include/rbs/bearing_model.h" ] && ok "headers installed in include/rbs/" \
    || nok "headers missing in $P/include/rbs"
# rbs.pc's prefix pointed at the staged install in a copy (--define-variable=prefix would move the prefix of
# every required .pc too: cairo's headers looked for under the staged root)
mkdir -p "$T/pc"; sed "s|^prefix=.*|prefix=$P|" "$P/lib/pkgconfig/rbs.pc" >"$T/pc/rbs.pc" 2>/dev/null
pc() { PKG_CONFIG_PATH=$T/pc pkg-config "$@" rbs; }
# the public headers only (include/rbs/ of the tree, the umbrella rbs.h among them); no private one
# (src/include/rbs/); each compiles on its own with nothing but the installed include folder (and the
# flags of the libraries rbs.pc requires)
want=$(cd "$TOP/include/rbs" && ls *.h | sort); have=$(cd "$P/include/rbs" 2>/dev/null && ls *.h | sort)
[ -n "$want" ] && [ "$want" = "$have" ] && ok "installed headers are exactly the public set ($(echo "$want" | wc -l) headers)" \
    || nok "installed headers differ from include/rbs/: $(diff <(echo "$want") <(echo "$have") | head -c 300)"
[ -f "$P/include/rbs/rbs.h" ] && ok "umbrella header rbs/rbs.h installed" || nok "no umbrella header rbs/rbs.h"
leaked=""
for h in "$TOP"/src/include/rbs/*.h; do [ -e "$P/include/rbs/$(basename "$h")" ] && leaked="$leaked $(basename "$h")"; done
[ -z "$leaked" ] && ok "no private header installed ($(ls "$TOP"/src/include/rbs/*.h | wc -l) kept back)" \
    || nok "private headers installed:$leaked"
alone_bad=""
for h in "$P"/include/rbs/*.h; do
    b=$(basename "$h")
    printf '#include <rbs/%s>\n#include <rbs/%s>\nint rbs_alone_probe(void);\nint rbs_alone_probe(void) { return 0; }\n' "$b" "$b" |
        ${CC:-cc} -std=c11 -Wall -Wextra -Wstrict-prototypes -Werror -fsyntax-only $(pc --cflags) -x c - 2>"$T/alone.err" ||
        alone_bad="$alone_bad $b($(grep -m1 -o 'error: .*' "$T/alone.err" | head -c 120))"
done
[ -z "$alone_bad" ] && ok "each installed header compiles alone (twice, include guard) against the installed include folder" \
    || nok "installed headers that do not compile alone:$alone_bad"
pc --cflags | grep -q -- "$TOP" && nok "rbs.pc's flags point into the source tree" || ok "rbs.pc's flags name no folder of the tree"
if pc --exists && ${CC:-cc} -std=c11 -o "$T/example" "$TOP/doc/example.c" $(pc --cflags) $(pc --libs) 2>"$T/cc.err"; then
    ok "doc/example.c builds against the installed library (pkg-config rbs)"
    grep -q '^#include <rbs/rbs.h>' "$TOP/doc/example.c" && ok "the example includes the umbrella header" \
        || nok "doc/example.c does not include <rbs/rbs.h>"
    expect_exit 0 "the example runs one speed on the installed default variant" "$T/example" "$iv" 450
    expect_out "pump-default at 450.0 rad/s: disk half p-p" "the example prints the orbit's amplitudes"
    expect_out "^mode 1: " "the example prints the modes"
else
    nok "doc/example.c against the installed library: $(head -c 400 "$T/cc.err")"
fi

# uninstall
make -s -C "$TOP" DESTDIR="$root" uninstall >"$T/un.out" 2>&1 || nok "make uninstall failed"
left=$(find "$root" -type f 2>/dev/null)
[ -z "$left" ] && ok "make uninstall removes every installed file" || nok "left after uninstall: $left"
