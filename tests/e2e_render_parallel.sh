#!/usr/bin/env bash
# End-to-end tests of the concurrent figure drawing of `render` (figures recorded on OpenMP threads, then
# replayed into the PDF in document order) on the committed fixture tests/data/results-small.json: the PDF
# bytes under SOURCE_DATE_EPOCH are the same for 1 and 2 threads (--threads and OMP_NUM_THREADS), the
# document passes qpdf --check and poppler renders it without complaint, and --threads rejects values
# outside 1..256.
. "$(dirname "$0")/e2e_lib.sh"
cd "$TOP" || exit 1
FX=tests/data/results-small.json
export SOURCE_DATE_EPOCH=1700000000

expect_exit 0 "render --threads 1" "$RBS" render "$FX" --threads 1 -o "$T/t1.pdf"
expect_exit 0 "render --threads 2" "$RBS" render "$FX" --threads 2 -o "$T/t2.pdf"
OMP_NUM_THREADS=2 "$RBS" render "$FX" -o "$T/omp2.pdf" >/dev/null 2>&1
OMP_NUM_THREADS=1 "$RBS" render "$FX" -o "$T/omp1.pdf" >/dev/null 2>&1
nfig=$(pdfinfo "$T/t2.pdf" 2>/dev/null | awk '/^Pages:/{print $2}')
if [ -s "$T/t1.pdf" ] && cmp -s "$T/t1.pdf" "$T/t2.pdf"; then
    ok "1 and 2 threads give the same PDF bytes ($(wc -c <"$T/t1.pdf") bytes, $nfig pages)"
else
    nok "1 and 2 threads differ: $(cmp "$T/t1.pdf" "$T/t2.pdf" 2>&1 | head -1)"
fi
cmp -s "$T/t1.pdf" "$T/omp2.pdf" && cmp -s "$T/t1.pdf" "$T/omp1.pdf" &&
    ok "the OpenMP default (OMP_NUM_THREADS 1 and 2) gives the same bytes" || nok "OMP_NUM_THREADS changes the PDF"
"$RBS" render "$FX" --threads 2 -o "$T/t2b.pdf" >/dev/null 2>&1
cmp -s "$T/t2.pdf" "$T/t2b.pdf" && ok "two 2-thread renders give the same bytes" || nok "2-thread renders differ"
if qpdf --check "$T/t2.pdf" >"$T/qpdf.txt" 2>&1; then ok "qpdf --check passes"; else nok "qpdf --check: $(tail -3 "$T/qpdf.txt")"; fi
pdftoppm -r 20 -png "$T/t2.pdf" "$T/pg" >"$T/ppm.txt" 2>&1
[ ! -s "$T/ppm.txt" ] && [ "$(ls "$T"/pg*.png 2>/dev/null | wc -l)" = "$nfig" ] &&
    ok "poppler renders all $nfig pages without a message" || nok "pdftoppm: $(head -c 300 "$T/ppm.txt")"
# figure words are PDF text (the replayed text runs), e.g. the axis label of every speed axis
pdftotext "$T/t2.pdf" - 2>/dev/null | grep -q 'rad/s' && ok "figure text is searchable" || nok "no figure text"

for bad in 0 257 two; do
    expect_exit 2 "render --threads $bad is a usage error" "$RBS" render "$FX" --threads "$bad" -o "$T/bad.pdf"
done
expect_err "threads" "the message names --threads"
[ ! -e "$T/bad.pdf" ] && ok "nothing written on a usage error" || nok "bad.pdf written"
