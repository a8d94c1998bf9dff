#!/usr/bin/env bash
# e2e: page layout of the design review, read off the rendered pages of all four shipped variants (coarse
# sweeps): no page more than a third empty (tests/page_fill.py: pixel rows with ink, blank bands of at
# least 8 mm count as empty) except the title page, the last page and a page whose successor is a section
# the layout starts on a new page (a section after the figures); characteristic-speed panels two to a page;
# every figure's caption on the figure's page (captions that fit); the page count that --list predicts; the
# VP and traditional figures of a pair at the same size and scale (issue 23).
. "$(dirname "$0")/e2e_lib.sh"
cd "$TOP" || exit 1
export SOURCE_DATE_EPOCH=1700000000
SWEEP="--start 90 --stop 1490 --step 100 --revolutions 80 --transient 50 --quiet --threads 2"
for v in pump-default pump-short-bearing pump-vertical paper-geometry; do
    "$RBS" run "$V/$v.ini" -o "$T/out" $SWEEP >"$T/$v.run" 2>&1 || { nok "$v: run failed: $(tail -3 "$T/$v.run")"; continue; }
    pdf=$T/out/$v/report.pdf
    "$RBS" render "$T/out/$v/results.json" --template design-review --list >"$T/$v.list" 2>&1
    python3 tests/page_fill.py "$pdf" >"$T/$v.fill" || { nok "$v: page_fill.py failed"; continue; }
    np=$(pdfinfo "$pdf" 2>/dev/null | awk '/^Pages:/{print $2}')
    [ "$np" = "$(wc -l <"$T/$v.fill")" ] && [ "$np" = "$(awk -F'\t' '$1=="pages"{print $2}' "$T/$v.list")" ] &&
        ok "$v: $np pages rendered, as --list predicts" || nok "$v: pdfinfo $np pages, fill lines $(wc -l <"$T/$v.fill"), list $(grep ^pages "$T/$v.list")"
    # exempt pages: the title page, the last page, a page followed by a section that starts after figures
    exempt=$(awk -F'\t' -v np="$np" '
        $1 == "outline" { n++; page[n] = $2; lvl[n] = $3; title[n] = $4 }
        END {
            print np
            for (i = 1; i <= n; i++) {
                if (title[i] == "Title page") print page[i]
                if (lvl[i] == 0 && i > 1 && lvl[i - 1] == 1 && page[i] > page[i - 1]) print page[i] - 1
            }
        }' "$T/$v.list" | sort -un | tr '\n' ' ')
    bad=$(awk -v ex=" $exempt" '{ if (index(ex, " " $1 " ") == 0 && $2 < 0.667) printf " p%d=%.2f", $1, $2 }' "$T/$v.fill")
    worst=$(awk -v ex=" $exempt" 'BEGIN { w = 2 } { if (index(ex, " " $1 " ") == 0 && $2 < w) { w = $2; p = $1 } } END { printf "p%d %.2f", p, w }' "$T/$v.fill")
    [ -z "$bad" ] && ok "$v: no page more than a third empty (worst $worst; exempt pages $exempt)" ||
        nok "$v: pages more than a third empty:$bad (exempt $exempt)"
    # characteristic-speed panels: two to a page
    awk -F'\t' '$1 == "outline" && $3 == 1 && $4 ~ /^Figure [0-9]+: Ω = / { c[$2]++; n++ }
        END { for (p in c) pages++; exit !(n >= 2 && pages == int((n + 1) / 2)) }' "$T/$v.list" &&
        ok "$v: characteristic-speed panels two to a page" ||
        nok "$v: speed panels per page: $(awk -F'\t' '$1 == "outline" && $4 ~ /: Ω = / {print $2}' "$T/$v.list" | uniq -c | tr '\n' ' ')"
    # issue 23: the VP and traditional figures of a pair (ids that differ only in -vp / -traditional) at the
    # same design size (so the same scale) and the same placed size
    pairs=$(awk -F'\t' '$1 == "figure" { dw[$3] = $4; dh[$3] = $5; w[$3] = $6; h[$3] = $7; ids[++n] = $3 }
        END {
            for (k = 1; k <= n; k++) {
                id = ids[k]
                if (!match(id, /-vp(-|$)/)) continue
                t = substr(id, 1, RSTART - 1) "-traditional" substr(id, RSTART + 3)
                if (!(t in w)) continue
                np++
                if (dw[id] != dw[t] || dh[id] != dh[t] || w[id] != w[t] || h[id] != h[t])
                    printf " %s %sx%s (design %sx%s) against %sx%s (design %sx%s);", id, w[id], h[id], dw[id],
                           dh[id], w[t], h[t], dw[t], dh[t]
            }
            printf "\t%d", np
        }' "$T/$v.list")
    npairs=${pairs##*$'\t'}
    [ "${pairs%$'\t'*}" = "" ] && [ "$npairs" -ge 4 ] && ok "$v: the $npairs VP/traditional figure pairs at equal size and scale" ||
        nok "$v: figure pairs ($npairs) of unequal size:${pairs%$'\t'*}"
    # every caption on its figure's page
    lost=""
    while IFS=$'\t' read -r _ p _ title; do
        num=${title#Figure }; num=${num%%:*}
        pdftotext -f "$p" -l "$p" "$pdf" - 2>/dev/null | grep -q "^Figure $num\. " || lost="$lost $num(p$p)"
    done < <(awk -F'\t' '$1 == "outline" && $3 == 1' "$T/$v.list")
    [ -z "$lost" ] && ok "$v: every figure's caption starts on the figure's page" || nok "$v: captions not on their figure's page:$lost"
done
# the old layout, for contrast: every figure on its own page leaves pages half empty, and the check sees it
printf 'option figures-per-page 1\nfigure amplitude\nfigure campbell\nfigure whirl\n' >"$T/sparse.tmpl"
"$RBS" render "$T/out/pump-default/results.json" --template "$T/sparse.tmpl" -o "$T/sparse.pdf" >/dev/null 2>&1
low=$(python3 tests/page_fill.py "$T/sparse.pdf" | awk '$2 < 0.667 {c++} END {print c + 0}')
[ "$low" -ge 1 ] && ok "page_fill.py flags a one-figure-per-page layout ($low pages more than a third empty)" ||
    nok "page_fill.py sees no sparse page in a one-figure-per-page layout"
