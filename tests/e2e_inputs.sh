# e2e: input errors through the command line (`coeffs` and `simulate`): exit 2 and one message starting with
# "rbsreport:" that names file:line; bad flags exit 2; `coeffs --json` and `simulate --json` parse and carry
# the documented keys, and coeffs' traditional numbers match Childs' formulas evaluated here in Python.
. "$(dirname "$0")/e2e_lib.sh"

cp "$V/pump-default-samples.csv" "$T/good.csv"
n=0
SIM="--speed 300 --method vp --revolutions 40 --transient 20"

# check_both DESC FILE REGEX...: both commands exit 2, stderr starts with rbsreport: and matches every REGEX
check_both() {
    local desc=$1 f=$2; shift 2
    for cmd in coeffs simulate; do
        if [ $cmd = coeffs ]; then expect_exit 2 "$cmd: $desc" "$RBS" coeffs "$f" --speed 300 --ecc 0.2
        else expect_exit 2 "$cmd: $desc" "$RBS" simulate "$f" $SIM; fi
        expect_err '^rbsreport: ' "$cmd: $desc: message starts with rbsreport:"
        [ "$(wc -l <"$LAST_ERR")" -eq 1 ] && ok "$cmd: $desc: one line on stderr" \
            || nok "$cmd: $desc: $(wc -l <"$LAST_ERR") lines on stderr: $(head -c 300 "$LAST_ERR")"
        [ ! -s "$LAST_OUT" ] && ok "$cmd: $desc: nothing on stdout" || nok "$cmd: $desc: stdout not empty"
        local re
        for re in "$@"; do expect_err "$re" "$cmd: $desc: message matches /$re/"; done
    done
}

# bad_variant DESC LINE REGEX < INI text (a [vp] samples = good.csv line is added at the top)
bad_variant() {
    local desc=$1 line=$2; shift 2
    n=$((n + 1)); local f=$T/var$n.ini
    { printf '[vp]\nsamples = good.csv\n'; cat; } >"$f"
    check_both "$desc" "$f" "^rbsreport: .*var$n\\.ini:$line: " "$@"
}
# bad_samples DESC LINE REGEX < CSV text (LINE empty: the file is named without a line)
bad_samples() {
    local desc=$1 line=$2; shift 2
    n=$((n + 1)); local f=$T/var$n.ini s=$T/samp$n.csv
    printf '[vp]\nsamples = samp%d.csv\n' $n >"$f"
    cat >"$s"
    if [ -n "$line" ]; then check_both "$desc" "$f" "samp$n\\.csv:$line: " "$@"
    else check_both "$desc" "$f" "samp$n\\.csv" "$@"; fi
}
ROWS='0,900,5.4315,0.0783,0.4238
0.1,900,5.4326,0.0778,0.4185
0.3,900,5.4412,0.0738,0.4061
0,4300,5.2385,0.0612,0.4317
0.1,4300,5.2419,0.0607,0.4271
0.3,4300,5.2531,0.0588,0.4119'

# variant_cases < TABLE: for each case of TABLE, a header line "== DESC | LINE | REGEX | ..." and the INI text
# up to the next header, runs bad_variant DESC LINE REGEX... with that text
variant_cases() {
    local line hdr= body=$T/case.ini
    : >"$body"
    while IFS= read -r line; do
        if [ "${line#== }" != "$line" ]; then
            [ -z "$hdr" ] || variant_case "$hdr" <"$body"
            hdr=${line#== }
            : >"$body"
        else
            printf '%s\n' "$line" >>"$body"
        fi
    done
    [ -z "$hdr" ] || variant_case "$hdr" <"$body"
}
variant_case() { # "DESC | LINE | REGEX | ...": the fields without their surrounding blanks
    local -a a
    local i
    IFS='|' read -r -a a <<<"$1"
    for i in "${!a[@]}"; do
        a[i]=${a[i]#"${a[i]%%[![:space:]]*}"}
        a[i]=${a[i]%"${a[i]##*[![:space:]]}"}
    done
    bad_variant "${a[@]}"
}

variant_cases <<'EOF'
== unknown key | 5 | mass | allowed
[rotor]
m1 = 23.85
mass = 3
== unknown section | 4 | \[rotors\] | allowed
[rotors]
m1 = 23.85
== duplicate key | 6 | seal\.radius | line 4
[seal]
radius = 0.1
length = 0.01
radius = 0.11
== non-number | 4 | bearing\.viscosity | allowed 0 < x <= 10
[bearing]
viscosity = thick
== NaN | 4 | rotor\.k1 | finite | allowed 0 < x
[rotor]
k1 = nan
== inf | 4 | seal\.pressure_drop | finite
[seal]
pressure_drop = inf
== out of range below | 5 | rotor\.m2 | out of range | allowed 0 < x <= 100000
[rotor]
m1 = 23
m2 = -7.13
== out of range above | 4 | bearing\.clearance | allowed 0 < x <= 0\.01
[bearing]
clearance = 0.02385
== transient >= revolutions | 5 | sweep\.transient | sweep\.revolutions
[sweep]
revolutions = 200
transient = 238
== stop < start | 5 | sweep\.stop | sweep\.start
[sweep]
start = 617
stop = 238.5
== report speed outside the sweep | 6 | report\.speeds | 2385
[sweep]
stop = 1500
[report]
speeds = 300, 2385
== bad mode | 4 | sweep\.mode | continuation
[sweep]
mode = run-up
== bad kernel | 4 | vp\.kernel | thin-plate
[vp]
kernel = multiquadric
== bad e_formula | 4 | seal\.e_formula | childs, paper
[seal]
e_formula = black
== bad template | 4 | report\.template | design-review
[report]
template = glossy
== syntax error | 3 | syntax
[rotor
m1 = 23
== unknown speed unit | 4 | sweep\.stop | rps | allowed units: rad/s, rpm
[sweep]
stop = 6000 rps
== operating range out of order | 6 | operating\.rated_speed | operating\.max_speed | allowed min_speed <= rated_speed <= max_speed <= trip_speed
[operating]
min_speed = 4500 rpm
rated_speed = 6100 rpm
max_speed = 6000 rpm
== operating range outside the sweep | 11 | operating\.trip_speed | outside the sweep
[sweep]
stop = 650
[report]
speeds = 300
[operating]
rated_speed = 5800 rpm
min_speed = 4500 rpm
max_speed = 6000 rpm
trip_speed = 6300 rpm
== kept window too short (revolutions 2, transient 1) | 4 | sweep\.revolutions | 20 <= x
[sweep]
revolutions = 2
transient = 1
== kept window too short (30 - 15) | 5 | keeps 15 revolutions | at least 20 | 0\.4x
[sweep]
revolutions = 30
transient = 15
== fixed separation margin without % | 4 | criteria\.separation_margin | 15 %
[criteria]
separation_margin = 15
EOF
# long lines: a 4000-character comment is accepted; a 5000-character line is an error at its line
n=$((n + 1)); f=$T/var$n.ini
{ printf '[vp]\nsamples = good.csv\n;'; head -c 3999 /dev/zero | tr '\0' c; printf '\n[operating]\nrated_speed = 5800 rpm\nmin_speed = 4500 rpm\nmax_speed = 6000 rpm\n'; } >"$f"
[ "$(sed -n 3p "$f" | wc -c)" -eq 4001 ] && ok "a 4000-character comment line was written" || nok "comment line length $(sed -n 3p "$f" | wc -c)"
expect_exit 0 "coeffs: a 4000-character comment line is accepted (with rpm speeds)" "$RBS" coeffs "$f" --speed 300 --ecc 0.2
n=$((n + 1)); f=$T/var$n.ini
{ printf '[vp]\nsamples = good.csv\n[rotor]\nm1 = 23 ;'; head -c 5000 /dev/zero | tr '\0' ' '; printf 'x\n'; } >"$f"
check_both "a 5000-character line" "$f" "var$n\\.ini:4: " 'line too long' '4096'
# a directory given as the variant: the file is named once
mkdir -p "$T/adir.ini"
case $RBS in /*) rbs_abs=$RBS ;; *) rbs_abs=$PWD/$RBS ;; esac
(cd "$T" && "$rbs_abs" run adir.ini -o "$T/adir-out" >"$LAST_OUT" 2>"$LAST_ERR"); rc=$?
[ $rc -eq 2 ] && ok "run with a directory as the variant exits 2" || nok "run adir.ini: exit $rc"
expect_err '^rbsreport: adir\.ini: cannot read' "run adir.ini: message names the file"
grep -q 'adir\.ini: adir\.ini' "$LAST_ERR" && nok "run adir.ini prints the file twice: $(cat "$LAST_ERR")" || ok "run adir.ini names the file once"
check_both "a directory as the variant" "$T/adir.ini" 'adir\.ini: cannot read variant file' 'directory'

# samples errors (reported against the samples file and its line)
bad_samples "wrong header" 2 'header' 'eps,rpm,v_z,z,tau' <<EOF
# STAND-IN
eps,rpm,vz,z,tau
$ROWS
EOF
bad_samples "duplicate sample point" 9 'duplicate' 'line 4' <<EOF
eps,rpm,v_z,z,tau
$ROWS

0.3,900,5.5,0.07,0.41
EOF
bad_samples "too few rows" "" 'at least 6' <<'EOF'
eps,rpm,v_z,z,tau
0,900,5.4,0.07,0.42
0.1,900,5.4,0.07,0.41
0.3,4300,5.4,0.07,0.40
EOF
bad_samples "1 + z <= 0 in a row" 8 'column z' '1 \+ z > 0' <<EOF
eps,rpm,v_z,z,tau
$ROWS
0.5,7700,5.1,-1.2385,0.4
EOF
bad_samples "eps >= 1 in a row" 2 'column eps' '0 <= eps < 1' <<EOF
eps,rpm,v_z,z,tau
1.0,900,5.1,0.07,0.4
$ROWS
EOF
bad_samples "non-number in a row" 8 'column tau' 'finite' <<EOF
eps,rpm,v_z,z,tau
$ROWS
0.5,7700,5.1,0.07,high
EOF
bad_samples "empty samples file" "" 'empty' </dev/null
printf 'eps,rpm,v_z,z,tau\n0,900,5\0\1\2' | bad_samples "binary samples file" "" 'binary'

# missing files
n=$((n + 1)); printf '[vp]\nsamples = nowhere-2385.csv\n' >"$T/var$n.ini"
check_both "missing samples file" "$T/var$n.ini" "var$n\\.ini" 'nowhere-2385\.csv' 'No such file'
check_both "missing variant file" "$T/none-2385.ini" 'none-2385\.ini' 'No such file'

# bad flags
G=$V/pump-default.ini
flag() { # DESC REGEX CMD...
    local desc=$1 re=$2; shift 2
    expect_exit 2 "$desc" "$RBS" "$@"
    expect_err "^rbsreport: .*$re" "$desc: message"
}
flag "coeffs without --speed" '--speed' coeffs "$G" --ecc 0.2
flag "coeffs without --ecc" '--ecc' coeffs "$G" --speed 300
flag "coeffs --ecc 1.5" '--ecc' coeffs "$G" --speed 300 --ecc 1.5
flag "coeffs --ecc -0.1" '--ecc' coeffs "$G" --speed 300 --ecc -0.1
flag "coeffs --speed abc" 'abc' coeffs "$G" --speed abc --ecc 0.2
flag "coeffs --speed 0" '--speed' coeffs "$G" --speed 0 --ecc 0.2
flag "coeffs --speed nan" '--speed' coeffs "$G" --speed nan --ecc 0.2
flag "coeffs unknown option" '--frobnicate' coeffs "$G" --speed 300 --ecc 0.2 --frobnicate
flag "coeffs option without value" '--ecc' coeffs "$G" --speed 300 --ecc
flag "coeffs without a variant" 'VARIANT' coeffs --speed 300 --ecc 0.2
flag "coeffs with two variants" 'VARIANT' coeffs "$G" "$G" --speed 300 --ecc 0.2
flag "simulate without --speed" '--speed' simulate "$G" --method vp
flag "simulate without --method" '--method' simulate "$G" --speed 300
flag "simulate --method foo" 'foo' simulate "$G" --speed 300 --method foo
flag "simulate unknown option" '--bogus' simulate "$G" --speed 300 --method vp --bogus
flag "simulate --revolutions x" 'x' simulate "$G" --speed 300 --method vp --revolutions x
flag "simulate transient >= revolutions" 'transient' simulate "$G" --speed 300 --method vp --revolutions 20 --transient 20
flag "simulate --tolerance 0.5" 'tolerance' simulate "$G" --speed 300 --method traditional --tolerance 0.5
flag "simulate --json and --csv" 'json' simulate "$G" --speed 300 --method vp --json --csv
flag "unknown command" 'frobnicate' frobnicate "$G"

# coeffs --json: parses, has the keys, traditional numbers match Childs' formulas computed here
expect_exit 0 "coeffs --json" "$RBS" coeffs "$G" --speed 317.3 --ecc 0.2385 --json
python3 - "$LAST_OUT" "$G" <<'EOF' && ok "coeffs --json parses, has the keys, matches Childs' formulas" || nok "coeffs --json check failed"
import json, sys, math, configparser
d = json.load(open(sys.argv[1]))
for k in ("speed", "ecc", "traditional", "vp"):
    assert k in d, k
for m in ("traditional", "vp"):
    for k in ("v_z", "z", "tau", "K0", "D0", "Mf", "K", "D", "kxy"):
        assert k in d[m] and isinstance(d[m][k], float) and math.isfinite(d[m][k]), (m, k)
assert d["speed"] == 317.3 and d["ecc"] == 0.2385
ini = configparser.ConfigParser(inline_comment_prefixes=(";",))
ini.read(sys.argv[2])
S = lambda k: float(ini["seal"][k])
R, L, C, dP, nu, n0, m0 = S("radius"), S("length"), S("clearance"), S("pressure_drop"), S("kinematic_viscosity"), S("n0"), S("m0")
n1, n2 = S("n1"), S("n2")
vz, z = float(ini["traditional"]["v_z"]), float(ini["traditional"]["z"])
tau0, b = float(ini["traditional"]["tau0"]), float(ini["traditional"]["b"])
W, e = 317.3, 0.2385
Ra, Rv = 2 * vz * C / nu, R * W * C / nu
q = (Rv / Ra) ** 2
lam = n0 * Ra ** m0 * (1 + q) ** ((1 + m0) / 2)
s = lam * L / C; T = L / vz; B = 2 - (q - m0) / (q + 1)
E = (1 + z) / (2 * (1 + z + B * s)); den = 1 + z + 2 * s
mu0 = 2 * s * s * E * (1 - m0) / den; mu1 = 2 * s * s * (E / s + B * (1 / 6 + E) / 2) / den
mu2 = s * (1 / 6 + E) / den; mu3 = math.pi * R * dP / lam
K0, D0, Mf = mu0 * mu3, mu1 * mu3 * T, mu2 * mu3 * T * T
tau = tau0 * (1 - e) ** b
want = {"v_z": vz, "z": z, "tau": tau, "K0": K0, "D0": D0, "Mf": Mf, "K": K0 * (1 - e * e) ** -n1,
        "D": D0 * (1 - e * e) ** -n2, "kxy": W * D0 * (1 - e * e) ** -n2 * tau}
t = d["traditional"]
for k, v in want.items():
    assert abs(t[k] - v) <= 1e-12 * abs(v), (k, t[k], v)
v = d["vp"]
assert abs(v["kxy"] - W * v["D"] * v["tau"]) <= 1e-12 * abs(v["kxy"])
assert abs(v["K"] - v["K0"] * (1 - e * e) ** -n1) <= 1e-12 * v["K"]
EOF

# simulate --json: parses and has the keys
expect_exit 0 "simulate --json" "$RBS" simulate "$G" --speed 317.3 --method traditional --revolutions 40 --transient 25 --json
python3 - "$LAST_OUT" <<'EOF' && ok "simulate --json parses and has the keys" || nok "simulate --json check failed: $(head -c 300 "$LAST_OUT")"
import json, sys, math
d = json.load(open(sys.argv[1]))
for k in ("speed", "method", "outcome", "amplitude", "equilibrium", "poincare"):
    assert k in d, k
assert d["speed"] == 317.3 and d["method"] == "traditional" and d["outcome"] == "ok"
for k in ("x1", "y1", "x2", "y2"):
    assert math.isfinite(d["amplitude"][k]) and d["amplitude"][k] > 0, k
    assert math.isfinite(d["equilibrium"][k]), k
assert abs(d["equilibrium"]["x2"]) < 1 and abs(d["equilibrium"]["y2"]) < 1
assert len(d["poincare"]) == 15 and all(len(p) == 4 for p in d["poincare"])
EOF
expect_exit 0 "simulate --json vp" "$RBS" simulate "$G" --speed 317.3 --method vp --revolutions 40 --transient 25 --json
python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["method"]=="vp" and d["outcome"]=="ok"' <"$LAST_OUT" \
    && ok "simulate --json vp parses" || nok "simulate --json vp does not parse"
