# Hard cases of the rheometer control (issue 16, item 6c): imposed pressure near jamming
# (J = 1e-4) runs without NaN or collapse and stays below the phi_J of rate-controlled
# points; a stress below a jammed packing's yield stress ends as "arrested"; a stress the
# controller cannot reach fails with the reason stored.
source "$(dirname "$0")/lib.sh"

# phi_J of rate-controlled points: Maron-Pierce over phi 0.45-0.55 (the demo's physics).
tiny_spec "$WORK/rate.json" rate '[0.45, 0.5, 0.55]' 5
"$BIN" run "$WORK/rate.json" --db "$WORK/rate.db" --jobs 2 --quiet > "$WORK/rate.out" 2>&1 ||
  { cat "$WORK/rate.out"; fail "the rate points should run"; }
"$BIN" flow-curve --db "$WORK/rate.db" --campaign rate --include-flagged --json \
  > "$WORK/fit.json" || fail "the rate fit should run"
phi_j=$(python3 -c "import json,sys; f=json.load(open(sys.argv[1]))['fits'][0]; \
print(f['parameters']['phi_J']['value'])" "$WORK/fit.json")
echo "rate-controlled phi_J = $phi_j"

cat > "$WORK/jam.json" <<'JSON'
{"name": "jam", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4, "stokes_number": 0.05,
  "mu": 0.1, "phi": 0.55, "strain": 12, "seed": 4242, "control": "pressure",
  "viscous_number": 1e-4}}
JSON
cat > "$WORK/yield.json" <<'JSON'
{"name": "yield", "base": {"a_over_L": 0.068, "mu": 1, "phi": 0.64, "strain": 5,
  "seed": 4242, "control": "stress", "stress_stiffness_number": 1e-4,
  "stress_stokes_number": 0.05}}
JSON
cat > "$WORK/dilute.json" <<'JSON'
{"name": "dilute", "base": {"a_over_L": 0.04, "mu": 0.1, "phi": 0.02, "strain": 50,
  "seed": 4242, "control": "stress", "stress_stiffness_number": 1e-3,
  "stress_stokes_number": 0.05}}
JSON
for c in jam yield dilute; do
  "$BIN" run "$WORK/$c.json" --db "$WORK/$c.db" --quiet > "$WORK/$c.out" 2>&1 &
done
wait

# Near jamming: done, finite, phi below the rate points' phi_J, the box not collapsed.
[ "$(sqlite3 "$WORK/jam.db" "SELECT status FROM results")" = done ] ||
  { cat "$WORK/jam.out"; fail "the J = 1e-4 point should be done"; }
python3 - "$WORK/jam.db" "$phi_j" <<'PY' || fail "the J = 1e-4 point is not a flowing state below phi_J"
import json, math, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
a = json.loads(db.execute("SELECT analysis_json FROM point_results").fetchone()[0])
phi, phi_err = a["volume_fraction"]["mean"], a["volume_fraction"]["std_error"]
rows = db.execute("SELECT pxx, pyy, pzz, pxy, volume_fraction FROM stress_samples").fetchall()
assert rows and all(all(math.isfinite(v) for v in r) for r in rows), "NaN in the series"
assert min(r[4] for r in rows) > 0.5 and max(r[4] for r in rows) < 0.70, "box collapsed"
print(f"J = 1e-4: phi = {phi:.4f} +- {phi_err:.2g}, below phi_J = {float(sys.argv[2]):.4f}")
assert phi < float(sys.argv[2]), "phi above the rate-controlled phi_J"
PY

# Below the yield stress: a result, flagged arrested, the controller's status stored.
[ "$(sqlite3 "$WORK/yield.db" "SELECT status FROM results")" = done ] ||
  { cat "$WORK/yield.out"; fail "the arrested point should end as done"; }
flags=$(sqlite3 "$WORK/yield.db" "SELECT quality_flags FROM results")
grep -q arrested <<<"$flags" || fail "no arrested flag: $flags"
[ "$(sqlite3 "$WORK/yield.db" \
  "SELECT json_extract(analysis_json, '$.controller.status') FROM point_results")" = arrested ] ||
  fail "control status not stored as arrested"
echo "ok: a stress below the yield stress arrests ($flags)"

# Unreachable: the dilute suspension's pair eta_r (~2.5 phi = 0.05) is below 0.1: the rate
# climbs to its cap over ~9 strains (5 % per update at most) and ends the run there.
[ "$(sqlite3 "$WORK/dilute.db" "SELECT status FROM results")" = failed ] ||
  { cat "$WORK/dilute.out"; fail "the unreachable stress should fail"; }
reason=$(sqlite3 "$WORK/dilute.db" "SELECT error FROM results")
grep -q "target stress unreachable" <<<"$reason" || fail "reason not stored: $reason"
echo "ok: unreachable target fails: $reason"
