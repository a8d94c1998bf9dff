# e2e: the design-review verdict in the report. A short sweep of pump-default is rendered; the verdict page's
# numbers (separation margins, the smallest log decrement, the nonlinear margins, the amplitude ratios) and its
# PASS/FAIL words are recomputed from results.json by python3 and looked up in pdftotext of the page; the summary
# points to it rather than repeating the decision (issue 23: the verdict stated once); without [operating] the page says that no verdict is given and why (the reason of
# results.json); the Bode and coefficients figures are registered, listed and in the design-review template;
# an exported speed-axis figure carries the rpm axis; index.pdf of a batch has the verdict column and the
# tightest margin.
. "$(dirname "$0")/e2e_lib.sh"

cp "$V/pump-default.ini" "$V/pump-default-samples.csv" "$T/"
coarse() { # coarse sweep of $1 into $2
    "$RBS" sweep "$1" --step 30 --revolutions 60 --transient 40 --threads 2 --quiet -o "$2" >/dev/null 2>"$T/sweep.err"
}
coarse "$T/pump-default.ini" "$T/d" || nok "coarse sweep failed: $(cat "$T/sweep.err")"
R=$T/d/results.json
printf 'title Verdict check\nsection title\nsection verdict\nsection summary\nfigure bode\nfigure coefficients\n' >"$T/v.tmpl"
expect_exit 0 "render the verdict page" "$RBS" render "$R" --template "$T/v.tmpl" -o "$T/v.pdf"
"$RBS" render "$R" --template "$T/v.tmpl" --list >"$T/list.txt" 2>/dev/null
vp=$(awk -F'\t' '$1=="outline" && $4=="Design-review verdict" {print $2}' "$T/list.txt")
[ "$vp" = 2 ] && ok "the verdict page follows the title page (page 2)" || nok "verdict page at '$vp': $(cat "$T/list.txt")"
# the verdict section: page 2 up to the summary's heading (the summary follows on the same page when it fits)
pdftotext -layout -f 2 -l 2 "$T/v.pdf" - 2>/dev/null | sed '/^Summary$/,$d' >"$T/page.txt"
sp=$(awk -F'\t' '$1=="outline" && $4=="Summary" {print $2}' "$T/list.txt")
pdftotext -layout -f "$sp" -l "$((sp + 1))" "$T/v.pdf" - 2>/dev/null | sed -n '/^Summary$/,$p' >"$T/summary.txt"

# every expected string (derived from results.json here, formatted as the report prints: 1 decimal for
# percentages, 3 for log decrements and ratios, U+2212 for minus) must be on the verdict page
python3 - "$R" "$T/page.txt" "$T/summary.txt" <<'EOF'
import json, math, re, sys
d = json.load(open(sys.argv[1]))
page = open(sys.argv[2]).read()
summ = open(sys.argv[3]).read()
def f(v, dec, sign=False):
    s = ("%+.*f" if sign else "%.*f") % (dec, v)
    return s.replace("-", "\u2212")
def pct(v, sign=False):
    return f(100 * v, 1, sign) + " %"
def check(cond, what):
    print(("ok - " if cond else "not ok - ") + what)
words = {"pass": "PASS", "fail": "FAIL"}
both = all(d["verdict"][m] is not None for m in ("vp", "traditional"))
check(both, "results.json has a verdict for both methods")
head = "VP: %s" % words[d["verdict"]["vp"]]
check(head in page and ("traditional: %s" % words[d["verdict"]["traditional"]]) in page,
      "headline gives both verdicts as in results.json (%s / %s)" % (d["verdict"]["vp"], d["verdict"]["traditional"]))
changes = d["verdict"]["vp"] != d["verdict"]["traditional"]
check(("the seal model %s the decision" % ("changes" if changes else "does not change")) in page,
      "headline says whether the seal model changes the decision")
# the verdict row: PASS/FAIL of each method in the last table row
vrow = [l for l in page.splitlines() if l.strip().startswith("Verdict ")]
check(len(vrow) == 1 and re.findall(r"\b(PASS|FAIL)\b", vrow[0]) == [words[d["verdict"]["vp"]], words[d["verdict"]["traditional"]]],
      "the table's verdict row reads %s / %s" % (words[d["verdict"]["vp"]], words[d["verdict"]["traditional"]]))
# issue 23: the verdict stated once — the summary points to the verdict page instead of repeating it, and the
# decision sentence ("the seal model changes / does not change the decision") is the headline's alone
check("stated on the design-review verdict page" in summ and
      ("VP %s, traditional %s" % (words[d["verdict"]["vp"]], words[d["verdict"]["traditional"]])) not in summ,
      "the summary points to the verdict page, without repeating the verdicts")
whole = " ".join((page + " " + summ).split())
n_dec = len(re.findall(r"the seal model (?:changes|does not change) the decision", whole))
check(n_dec == 1 and "fails on" not in whole, "the decision stated once (%d decision sentences)" % n_dec)
missing = []
npass = nfail = 0
for m in ("vp", "traditional"):
    c = d["methods"][m]["criteria"]
    st = c["stability"]
    missing += [s for s in ["δ = " + f(st["min_log_decrement"], 3), f(st["min_log_decrement"] - st["required"], 3, True)] if s not in page]
    for k in c["criticals"]:
        s = "SM " + pct(k["sm_actual"])
        if s not in page:
            missing.append(s)
        if k["af"] is not None and ("AF %s" % f(k["af"], 2)) not in page:
            missing.append("AF %s" % f(k["af"], 2))
        s = "%.0f rpm" % (k["speed"] * 30 / math.pi)
        if s not in page:
            missing.append(s)
    nl = c["nonlinear"]
    for key, b in (("bifurcation_margin", "bifurcation_bound"), ("oil_whirl_margin", "oil_whirl_bound")):
        s = ("≥ " if nl[b] else "") + pct(nl[key], True)
        if s not in page:
            missing.append(s)
    a = c["amplitude"]
    for key in ("seal_ratio", "bearing_ratio"):
        s = f(a[key], 3)
        if s not in page:
            missing.append(s)
        s = f(a["required"] - a[key], 3, True)
        if s not in page:
            missing.append(s)
check(not missing, "every verdict number of results.json is on the page" + ("" if not missing else ": missing %r" % missing))
# PASS/FAIL words per criterion row: criticals, stability, 2 nonlinear rows, 2 amplitude rows, verdict, per method
exp = 0
for m in ("vp", "traditional"):
    c = d["methods"][m]["criteria"]
    exp += sum(1 for k in c["criticals"] if not k["pass"])
    exp += (not c["stability"]["pass"]) + (not c["amplitude"]["seal_pass"]) + (not c["amplitude"]["bearing_pass"])
    nl = c["nonlinear"]
    exp += (nl["bifurcation_margin"] < nl["required"]) + (nl["oil_whirl_margin"] < nl["required"])
    exp += c["verdict"] == "fail"
    exp += c.get("orbit") is not None and not c["orbit"]["pass"]  # issue 22: the orbit-decrement row
got = len(re.findall(r"\bFAIL\b", page.split("Table 1.")[1])) if "Table 1." in page else -1
check(got == exp, "FAIL words in the table: %d, from results.json %d" % (got, exp))
# operating range in rad/s (rpm)
op = d["operating"]
s = "%s rad/s (%.0f rpm)" % (f(op["trip_speed"], 1), op["trip_speed"] * 30 / math.pi)
check(s in page, "the operating range is printed as rad/s (rpm): " + s)
check("≥ 0.100" in page or "≥ " + f(d["criteria"]["min_log_decrement"], 3) in page, "the log-decrement bound is written as a bound")
check(("≤ " + f(d["criteria"]["max_amplitude_ratio"], 2)) in page, "the amplitude limit is written as a bound")
# issue 23: a stand-in samples table (this variant's) is named where the verdict is, with whether the decision
# rests on it (it does when the two models decide differently)
stand = "that table is a stand-in, not CFD" if d["verdict"]["vp"] != d["verdict"]["traditional"] else "The VP samples table is a stand-in, not CFD"
check(stand in " ".join(page.split()), "the verdict says the decision %s on the stand-in table" %
      ("rests" if d["verdict"]["vp"] != d["verdict"]["traditional"] else "does not rest"))
# the executive summary: 3 to 6 sentences between the headline and the operating range
body = page.split("decision", 1)[1].split("Operating range:")[0]
n = len(re.findall(r"[.!?](\s|$)", " ".join(body.split())))
check(3 <= n <= 6, "executive summary has %d sentences (3 to 6)" % n)
# the summary's event table carries rpm
ev = d["methods"]["vp"]["events"]["bifurcation_speed"]
if ev is not None:
    s = "%s (%.0f)" % (f(ev, 1), ev * 30 / math.pi)
    check(s in summ, "summary event table gives rad/s (rpm): " + s)
EOF

# narrative: no "whirl-free", no Hopf bifurcation of the static equilibrium, the linearised critical speed defined
pdftotext "$T/v.pdf" - 2>/dev/null | tr '\n' ' ' >"$T/all.txt"
grep -qi "whirl-free" "$T/all.txt" && nok "the text still says whirl-free" || ok "no 'whirl-free' in the report"
grep -qi "Hopf bifurcation of the static" "$T/all.txt" && nok "Hopf bifurcation of the static equilibrium still claimed" || ok "no Hopf bifurcation of the static equilibrium"
grep -q "(Linearised critical speed): the peak of the 1× unbalance response" "$T/all.txt" && ok "(linearised critical speed) is defined on its page" || nok "linearised critical speed not defined"

# no [operating]: the page says that no verdict can be given and why (results.json's reason)
python3 - "$T/pump-default.ini" "$T/noop.ini" <<'EOF'
import re, sys
s = open(sys.argv[1]).read()
s = re.sub(r"(?ms)^\[operating\].*?(?=^\[|\Z)", "", s)
open(sys.argv[2], "w").write(s)
EOF
grep -q '^\[operating\]' "$T/noop.ini" && nok "[operating] not removed"
sed -i 's/^name = .*/name = noop/' "$T/noop.ini"
coarse "$T/noop.ini" "$T/n" || nok "sweep without [operating] failed: $(cat "$T/sweep.err")"
expect_exit 0 "render without [operating]" "$RBS" render "$T/n/results.json" --template "$T/v.tmpl" -o "$T/n.pdf"
pdftotext "$T/n.pdf" - 2>/dev/null | tr '\n' ' ' | tr -s ' ' >"$T/n.txt"
reason=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["verdict"]["reason"] or "")' "$T/n/results.json")
[ -n "$reason" ] && ok "results.json gives a reason: $reason" || nok "no verdict reason in results.json"
grep -q "No verdict can be given" "$T/n.txt" && ok "the report states that no verdict can be given" || nok "no-verdict statement missing"
grep -qF "$(printf '%s' "$reason" | cut -c1-40)" "$T/n.txt" && ok "the report gives results.json's reason" || nok "reason '$reason' not in the text"
grep -q "Verdict: none given" "$T/n.txt" && ok "the summary says none given too" || nok "summary verdict line without [operating]"
grep -Eq "VP: (PASS|FAIL)" "$T/n.txt" && nok "a verdict is printed without [operating]" || ok "no PASS/FAIL headline without [operating]"

# figures: registry names, listed, exported; in the shipped design-review template
"$RBS" figures "$R" --list >"$T/figs.txt" 2>&1
grep -q "^bode	" "$T/figs.txt" && grep -q "^coefficients	" "$T/figs.txt" && ok "figures --list has bode and coefficients" || nok "figures --list: $(cat "$T/figs.txt" | head -20)"
grep -q "^figure bode" "$TOP/templates/design-review.tmpl" && grep -q "^figure coefficients" "$TOP/templates/design-review.tmpl" &&
    ok "design-review template has both figures" || nok "design-review template lacks bode/coefficients"
awk '/^section title/{t=NR} /^section verdict/{v=NR} END{exit !(v == t + 1)}' "$TOP/templates/design-review.tmpl" &&
    ok "design-review: verdict section right after the title" || nok "design-review: verdict not after title"
# the nightly summary states both verdicts (words from results.json)
"$RBS" render "$R" --template nightly -o "$T/ng.pdf" >/dev/null 2>&1
word() { case "$(python3 "$TOP/tests/results_json.py" get "$R" "verdict.$1")" in '"pass"') echo PASS ;; '"fail"') echo FAIL ;; *) echo "not given" ;; esac; }
want="Design-review verdict: VP $(word vp), traditional $(word traditional)"
pdftotext "$T/ng.pdf" - 2>/dev/null | tr '\n' ' ' | grep -qF -- "$want" && ok "nightly states the verdicts ($want)" || nok "nightly verdict line: want '$want'"
awk -F'\t' '$1=="figures"{exit !($2 == 2)}' "$T/list.txt" && ok "both figures placed in the report" || nok "figures placed: $(grep figures "$T/list.txt")"
mkdir -p "$T/fx"
expect_exit 0 "export the figures as PDF" "$RBS" figures "$R" --format pdf -o "$T/fx"
[ -s "$T/fx/bode.pdf" ] && [ -s "$T/fx/coefficients.pdf" ] && ok "bode.pdf and coefficients.pdf exported" || nok "exports: $(ls "$T/fx")"
pdftotext "$T/fx/bode.pdf" - 2>/dev/null | tr '\n' ' ' >"$T/bode.txt"
grep -q "AF" "$T/bode.txt" && grep -q "µm" "$T/bode.txt" && ok "Bode figure annotates AF and gives µm" || nok "Bode text: $(head -c 300 "$T/bode.txt")"
pdftotext "$T/fx/coefficients.pdf" - 2>/dev/null | tr '\n' ' ' >"$T/coef.txt"
grep -q "k/(CΩ)" "$T/coef.txt" && grep -q "bearing" "$T/coef.txt" && ok "coefficients figure has the whirl ratio and the bearing" || nok "coefficients text: $(head -c 300 "$T/coef.txt")"
# secondary rpm axis on a speed axis
pdftotext "$T/fx/amplitude.pdf" - 2>/dev/null | grep -q "rpm" && ok "speed-axis figure (amplitude) has an rpm axis" || nok "no rpm on the amplitude figure"
grep -q "rpm" "$T/bode.txt" && ok "Bode figure has an rpm axis" || nok "no rpm on the Bode figure"
# in the report itself (vector figures: their words are text): the Bode page has the rpm axis and the trip line
bp=$(awk -F'\t' '$1=="outline" && $4 ~ /^Figure [0-9]+: Bode/ {print $2}' "$T/list.txt")
if [ -n "$bp" ]; then
    pdftotext -f "$bp" -l "$bp" "$T/v.pdf" - 2>/dev/null | tr '\n' ' ' >"$T/bpage.txt"
    grep -q "rpm" "$T/bpage.txt" && grep -q "trip 6300 rpm" "$T/bpage.txt" && ok "report's Bode page: rpm axis and trip line are text" ||
        nok "report's Bode page text: $(head -c 300 "$T/bpage.txt")"
else
    nok "no Bode figure in the outline: $(cat "$T/list.txt")"
fi

# index.pdf of a batch: verdict per method and the tightest margin; — for the variant without [operating]
printf 'title Batch\nsection title\nsection verdict\n' >"$T/b.tmpl"
"$RBS" run "$T/pump-default.ini" "$T/noop.ini" -o "$T/batch" --step 70 --revolutions 60 --transient 40 --template "$T/b.tmpl" >/dev/null 2>"$T/run.err"
[ -s "$T/batch/index.pdf" ] && ok "index.pdf written" || nok "index.pdf missing: $(cat "$T/run.err")"
pdftotext -layout "$T/batch/index.pdf" "$T/index.txt" 2>/dev/null
python3 - "$T/batch" "$T/index.txt" <<'EOF'
import json, sys
base, txt = sys.argv[1], open(sys.argv[2]).read()
def check(c, w): print(("ok - " if c else "not ok - ") + w)
check("verdict" in txt and "tightest margin" in txt, "index has the verdict and tightest-margin columns")
W = {"pass": "PASS", "fail": "FAIL", None: "—"}
for name in ("pump-default", "noop"):
    d = json.load(open("%s/%s/results.json" % (base, name)))
    line = [l for l in txt.splitlines() if l.startswith(name + " ")]
    want = [W[d["verdict"]["vp"]], W[d["verdict"]["traditional"]]]
    toks = line[0].split() if line else []
    # the verdict columns follow the eight event columns
    check(len(toks) >= 11 and toks[9:11] == want, "index row %s: verdicts %s (got %r)" % (name, want, toks[9:11]))
d = json.load(open("%s/pump-default/results.json" % base))
st = [d["methods"][m]["criteria"]["stability"]["min_log_decrement"] for m in ("vp", "traditional")]
line = [l for l in txt.splitlines() if l.startswith("pump-default ")][0]
check(any(("%.3f" % v) in line for v in st) or "SM " in line or "over trip" in line or "p-p/2C" in line,
      "index row names the tightest margin: " + " ".join(line.split()[11:]))
EOF
# issue 23: a bulk-flow samples table is named as such beside the verdict
cp "$V/pump-bulkflow.ini" "$V/pump-bulkflow-samples.csv" "$T/"
coarse "$T/pump-bulkflow.ini" "$T/bf" || nok "bulk-flow coarse sweep failed: $(cat "$T/sweep.err")"
"$RBS" render "$T/bf/results.json" --template "$T/v.tmpl" -o "$T/bf.pdf" >/dev/null 2>&1
pdftotext -f 2 -l 2 "$T/bf.pdf" - 2>/dev/null | tr '\n' ' ' | grep -q "is a bulk-flow estimate, not CFD" &&
    ok "pump-bulkflow: the verdict names the bulk-flow samples table" ||
    nok "pump-bulkflow: no bulk-flow sentence beside the verdict: $(pdftotext -f 2 -l 2 "$T/bf.pdf" - | head -c 600)"
