# Imposed rate, stress and pressure name the same physics (issue 16, item 6b): at
# phi = 0.50, mu = 0.1, a rate-controlled point gives sigma and P_yy; a stress-controlled
# point at that sigma gives back its rate and eta_r, and a pressure-imposed point at that
# P_yy its phi and eta_r, each within 2 combined standard errors.
source "$(dirname "$0")/lib.sh"

spec() {  # $1 file, $2 name, $3 extra base keys
  cat > "$1" <<JSON
{"name": "$2", "base": {"a_over_L": 0.068, "mu": 0.1, "phi": 0.5, "strain": 20,
  "seed": 777, $3}}
JSON
}
value() {  # $1 db, $2 analysis_json path, e.g. '$.eta_r.mean'
  sqlite3 "$1" "SELECT json_extract(analysis_json, '$2') FROM point_results"
}

spec "$WORK/rate.json" rate '"stiffness_number": 1e-4, "stokes_number": 0.05'
"$BIN" run "$WORK/rate.json" --db "$WORK/rate.db" --quiet > "$WORK/rate.out" 2>&1 ||
  { cat "$WORK/rate.out"; fail "the rate point should run"; }
eta=$(value "$WORK/rate.db" '$.eta_r.mean')
j_yy=$(value "$WORK/rate.db" '$.viscous_number_yy.mean')
echo "rate point: eta_r = $eta, J_yy = $j_yy"

# The stress numbers of sigma = eta_r eta_f gamma_dot (docs/spec.md, "Control").
kappa=$(python3 -c "print(repr($eta * 1e-4))")
stokes=$(python3 -c "print(repr($eta * 0.05))")
spec "$WORK/stress.json" stress \
  "\"control\": \"stress\", \"stress_stiffness_number\": $kappa, \"stress_stokes_number\": $stokes"
spec "$WORK/pressure.json" pressure \
  "\"control\": \"pressure\", \"stiffness_number\": 1e-4, \"stokes_number\": 0.05, \"viscous_number\": $j_yy"
for mode in stress pressure; do
  "$BIN" run "$WORK/$mode.json" --db "$WORK/$mode.db" --quiet > "$WORK/$mode.out" 2>&1 &
done
wait
for mode in stress pressure; do
  [ "$(sqlite3 "$WORK/$mode.db" "SELECT status FROM results")" = done ] ||
    { cat "$WORK/$mode.out"; fail "the $mode point should be done"; }
done

python3 - "$WORK" <<'PY' || fail "the controlled points disagree with the rate point"
import json, math, sqlite3, sys
work = sys.argv[1]
def analysis(name):
    row = sqlite3.connect(f"{work}/{name}.db").execute(
        "SELECT analysis_json FROM point_results").fetchone()
    return json.loads(row[0])
r, s, p = analysis("rate"), analysis("stress"), analysis("pressure")
def q(a, key): return a[key]["mean"], a[key]["std_error"]
def check(label, a, ea, b, eb):
    combined = math.hypot(ea, eb)
    sigmas = abs(a - b) / combined
    print(f"{label}: {a:.5g} +- {ea:.2g} vs {b:.5g} +- {eb:.2g}: {sigmas:.2f} combined sigma")
    assert sigmas <= 2, label
eta_r, eta_r_err = q(r, "eta_r")
rate = 0.01  # stiffness number 1e-4 x sqrt(k_n)
# Stress point: its rate against the rate point's; the target carries eta_r's error.
rate_s, rate_s_err = q(s, "shear_rate")
check("stress: shear rate", rate_s, rate_s_err, rate, rate * eta_r_err / eta_r)
check("stress: eta_r", *q(s, "eta_r"), eta_r, eta_r_err)
# Pressure point: phi against 0.5. The target P_yy carries the rate point's error; in phi
# that is |d phi / d ln P| = phi (phi_m - phi) / (2 phi_m) (Boyer's phi(J), phi_m = 0.62
# taken as the scale: the factor enters the tolerance only).
phi_m = 0.62
p_yy, p_yy_err = q(r, "pressure_yy")
phi_err_from_target = 0.5 * (phi_m - 0.5) / (2 * phi_m) * p_yy_err / p_yy
check("pressure: phi", *q(p, "volume_fraction"), 0.5, phi_err_from_target)
check("pressure: eta_r", *q(p, "eta_r"), eta_r, eta_r_err)
PY
echo "ok: stress and pressure control reproduce the rate point"
