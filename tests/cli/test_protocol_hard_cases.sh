# Hard cases of the protocols. (1) Large-amplitude oscillation gamma_0 = 10 at phi = 0.58,
# mu = 0.1 (strain 40 a cycle, many tilt flips each way, strongly nonlinear): it completes,
# every stored stress is finite, and its harmonic share I3/I1 is reported (finite, > 0.01:
# a LAOS signal far from the ellipse). (2) A reversal of a dense packing (phi = 0.58)
# completes with a finite forward value and minimum.
source "$(dirname "$0")/lib.sh"

db="$WORK/hard.db"
cat > "$WORK/laos.json" <<'JSON'
{"name": "laos_hard",
 "base": {"a_over_L": 0.085, "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1,
          "phi": 0.58, "protocol": "oscillatory", "strain_amplitude": 10, "cycles": 4,
          "seed": 4242}}
JSON
cat > "$WORK/reversal.json" <<'JSON'
{"name": "reversal_hard",
 "base": {"a_over_L": 0.085, "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1,
          "phi": 0.58, "protocol": "reversal", "reversal_strain": 2, "strain": 2,
          "seed": 4242}}
JSON
"$BIN" run "$WORK/laos.json" --db "$db" > "$WORK/laos.out" 2>&1 ||
  fail "LAOS run: $(tail -n 5 "$WORK/laos.out")"
"$BIN" run "$WORK/reversal.json" --db "$db" > "$WORK/reversal.out" 2>&1 ||
  fail "reversal run: $(tail -n 5 "$WORK/reversal.out")"
[ "$(sqlite3 "$db" "SELECT count(*) FROM results WHERE status = 'done'")" = 2 ] ||
  fail "not both done: $(sqlite3 "$db" "SELECT campaign, status, error FROM results")"
bad=$(sqlite3 "$db" "SELECT count(*) FROM stress_samples WHERE abs(pxy) > 1e300 OR
                     pxy != pxy OR abs(pyy) > 1e300 OR pyy != pyy")
[ "$bad" = 0 ] || fail "$bad stored stresses are not finite"
"$BIN" flow-curve --db "$db" --campaign laos_hard --json > "$WORK/laos.json.out" ||
  fail "flow-curve LAOS"
"$BIN" flow-curve --db "$db" --campaign laos_hard
"$BIN" flow-curve --db "$db" --campaign reversal_hard --json > "$WORK/rev.json.out" ||
  fail "flow-curve reversal"
python3 - "$WORK/laos.json.out" "$WORK/rev.json.out" <<'PY' || fail "hard cases"
import json, math, sys
row = json.load(open(sys.argv[1]))["sweeps"][0]["rows"][0]
i3 = row["third_harmonic"]
print(f"gamma_0 = 10, phi = 0.58: I3/I1 = {i3['mean']:.4g} +- {i3['std_error']:.2g}, "
      f"G'' = {row['loss_modulus']['mean']:.4g}, delta = {row['phase_angle_degrees']['mean']:.2f}, "
      f"steady cycles {row['steady_cycles']}")
assert math.isfinite(i3["mean"]) and i3["mean"] > 0.01, "no harmonic share"
r = json.load(open(sys.argv[2]))["reversals"][0]
print(f"reversal at 0.58: forward {r['forward_eta_r']['mean']:.4g}, minimum {r['minimum']['mean']:.4g}")
assert math.isfinite(r["forward_eta_r"]["mean"]) and math.isfinite(r["minimum"]["mean"])
PY
echo "ok: protocol hard cases"
