#!/usr/bin/env bash
# e2e_case_reuse.sh — a review case's method sweep is copied from the variant as written exactly when the case
# overrides no input that method reads (issue 24, doc/method.md §8.1, src/cli/job.c rbs_job_method_key): a
# case that changes only the traditional method's own keys ([traditional]) reuses the vp sweep, one that
# changes only [vp] keys reuses the traditional sweep; a case that also changes a key both read
# (seal.pressure_drop), or the seal model (the dry case), sweeps both. The copies are the sweeps themselves:
# the same cases swept again with the variant's sweep read from the cache (no reuse then: every case sweeps
# both methods) give the same results.json (timings masked), results.bin and CSVs, case by case. On two
# threads a case whose two methods are swept runs them as two jobs side by side, assembled (rbs_job_assemble);
# on one thread each case is one sweep: the files are the same, the reports too (under SOURCE_DATE_EPOCH,
# but for the wall-time line).
. "$(dirname "$0")/e2e_lib.sh"
# the reports' dates from a fixed clock: runs a minute apart must not differ in their "Date:" line
export SOURCE_DATE_EPOCH=1700000000
J="python3 $TOP/tests/results_json.py"
FAST="--start 300 --stop 700 --step 25 --revolutions 120 --transient 80 --threads 2"
cp "$V/pump-default-samples.csv" "$T/"
sed 's/^name = .*/name = pr/' "$V/pump-default.ini" >"$T/pr.ini"
cat >>"$T/pr.ini" <<'INI'

[case tau-lo]    ; the traditional swirl only: vp reads none of it
traditional.tau0 = 0.85x
[case vp-ref]    ; the surfaces' reference speed only: traditional reads none of it
vp.reference_rpm = 1.05x
[case tau-dp]    ; the swirl and the pressure drop, which both methods read
traditional.tau0 = 0.85x
seal.pressure_drop = 1.1x
[case dry]
seal.model = none
INI

expect_exit 0 "run: a variant with four cases" "$RBS" run "$T/pr.ini" -o "$T/out" $FAST --force
cp "$LAST_ERR" "$T/run1.err"
reused() { grep -c "case $1: $2 sweep reused from the variant as written" "$T/run1.err"; }
[ "$(reused tau-lo vp)" = 1 ] && [ "$(reused tau-lo traditional)" = 0 ] &&
    ok "tau-lo (traditional.tau0 only): the vp sweep is reused, the traditional one swept" ||
    nok "tau-lo: $(grep reused "$T/run1.err")"
[ "$(reused vp-ref traditional)" = 1 ] && [ "$(reused vp-ref vp)" = 0 ] &&
    ok "vp-ref (vp.reference_rpm only): the traditional sweep is reused, the vp one swept" ||
    nok "vp-ref: $(grep reused "$T/run1.err")"
[ "$(grep -c "case tau-dp: .* reused" "$T/run1.err")" = 0 ] &&
    ok "tau-dp (also seal.pressure_drop, read by both): nothing reused" || nok "tau-dp: $(grep reused "$T/run1.err")"
[ "$(grep -c "case dry: .* reused" "$T/run1.err")" = 0 ] &&
    ok "dry (seal.model = none, read by both): nothing reused" || nok "dry: $(grep reused "$T/run1.err")"
[ "$(grep -c "reused from the variant as written" "$T/run1.err")" = 2 ] && ok "two sweeps reused in all" ||
    nok "reused lines: $(grep -c "reused from the variant as written" "$T/run1.err")"

# the same cases swept in full: the variant as written from the cache (then nothing is reused), the cases'
# cache keys removed so that they sweep again
cp -r "$T/out" "$T/keep"
rm "$T/out/pr/cases/"*/cache-key.txt
expect_exit 0 "run: the cases again, the variant's sweep from the cache" "$RBS" run "$T/pr.ini" -o "$T/out" $FAST
grep -q "pr: inputs unchanged, cached sweeps reused" "$LAST_ERR" && ! grep -q "reused from the variant" "$LAST_ERR" &&
    ok "the second run read the variant from the cache and reused no case sweep" || nok "second run: $(grep -i reuse "$LAST_ERR")"
for c in tau-lo vp-ref tau-dp dry; do
    a="$T/keep/pr/cases/$c" b="$T/out/pr/cases/$c"
    if diff <($J mask-timings "$a/results.json") <($J mask-timings "$b/results.json") >/dev/null &&
        cmp -s "$a/results.bin" "$b/results.bin" && cmp -s "$a/sweep-vp.csv" "$b/sweep-vp.csv" &&
        cmp -s "$a/sweep-traditional.csv" "$b/sweep-traditional.csv"; then
        ok "case $c: results.json (timings masked), results.bin and both CSVs equal to the full sweep's"
    else
        nok "case $c: the reused run's results differ from the full sweep's"
    fi
done

# one thread: every case one sweep after the other (no jobs per method, reports in order)
expect_exit 0 "run: the same on one thread" "$RBS" run "$T/pr.ini" -o "$T/one" ${FAST/--threads 2/--threads 1} --force
# the report text with the one timing in it (the sweeps' "X s wall") masked, its words as one stream (a
# wall time of another width may move a line break)
report_words() { pdftotext "$1" - | tr -s ' \n' '  ' | sed -E 's/[0-9.]+ s wall/X s wall/g'; }
same=1 what=""
for c in tau-lo vp-ref tau-dp dry; do
    a="$T/keep/pr/cases/$c" b="$T/one/pr/cases/$c"
    diff <($J mask-timings "$a/results.json") <($J mask-timings "$b/results.json") >/dev/null &&
        cmp -s "$a/results.bin" "$b/results.bin" && cmp -s "$a/sweep-vp.csv" "$b/sweep-vp.csv" &&
        cmp -s "$a/sweep-traditional.csv" "$b/sweep-traditional.csv" || { same=0; what="$what $c:results"; }
    diff <(report_words "$a/report.pdf") <(report_words "$b/report.pdf") >/dev/null || { same=0; what="$what $c:report"; }
done
[ $same = 1 ] && ok "every case: the same results, CSVs and report text on one thread as split into jobs on two" ||
    nok "one thread and two differ:$what"

