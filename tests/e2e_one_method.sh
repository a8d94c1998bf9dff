# e2e (issue 19): results of one method load and render. A coarse sweep of pump-default with --method vp writes a
# results.json whose methods object holds "vp" alone; the design-review report and the figures render from it,
# the figure list names VP figures and no traditional one. The same file with its vp entry renamed to traditional
# (a traditional-only file) renders as well.
. "$(dirname "$0")/e2e_lib.sh"

cp "$V/pump-default.ini" "$V/pump-default-samples.csv" "$T/"
"$RBS" sweep "$T/pump-default.ini" --method vp --step 30 --revolutions 60 --transient 40 --threads 2 --quiet \
    -o "$T/d" >/dev/null 2>"$T/sweep.err" || nok "coarse vp sweep failed: $(cat "$T/sweep.err")"
R=$T/d/results.json
keys=$(python3 -c 'import json,sys; print(",".join(json.load(open(sys.argv[1]))["methods"]))' "$R")
[ "$keys" = vp ] && ok "results.json holds one method (vp)" || nok "methods of the sweep: '$keys'"
expect_exit 0 "render the design-review report of a vp-only file" env SOURCE_DATE_EPOCH=1700000000 "$RBS" render "$R" \
    --template design-review -o "$T/vp.pdf"
[ -s "$T/vp.pdf" ] && ok "the report is written" || nok "no report"
expect_exit 0 "list the figures of a vp-only file" "$RBS" figures "$R" --format svg --list
grep -q -- '-vp' "$LAST_OUT" && ok "VP figures listed" || nok "no VP figure in: $(head -c 300 "$LAST_OUT")"
grep -q -- '-traditional' "$LAST_OUT" && nok "a traditional figure listed for a vp-only file" || ok "no traditional figure listed"
expect_exit 0 "write the figures of a vp-only file" "$RBS" figures "$R" --format svg -o "$T/svg"
pdftotext "$T/vp.pdf" - 2>/dev/null | grep -q "VP" && ok "the report names VP" || nok "VP not in the report text"
# the traditional-only file: the same numbers under the other key (the sidecar is the same, named by offsets)
python3 - "$R" "$T/t/results.json" <<'PY'
import json, os, shutil, sys
src, dst = sys.argv[1], sys.argv[2]
os.makedirs(os.path.dirname(dst), exist_ok=True)
d = json.load(open(src))
def ren(o):
    if isinstance(o, dict) and "vp" in o:
        o["traditional"] = o.pop("vp")
ren(d["methods"]); ren(d["timings"]); ren(d["verdict"])
json.dump(d, open(dst, "w"))
shutil.copy(os.path.join(os.path.dirname(src), "results.bin"), os.path.join(os.path.dirname(dst), "results.bin"))
PY
expect_exit 0 "render the design-review report of a traditional-only file" "$RBS" render "$T/t/results.json" \
    --template design-review -o "$T/t.pdf"
expect_exit 0 "list the figures of a traditional-only file" "$RBS" figures "$T/t/results.json" --format svg --list
grep -q -- '-traditional' "$LAST_OUT" && ok "traditional figures listed" || nok "no traditional figure in: $(head -c 300 "$LAST_OUT")"
grep -q -- '-vp' "$LAST_OUT" && nok "a VP figure listed for a traditional-only file" || ok "no VP figure listed"
