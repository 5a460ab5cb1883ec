# kill -9 of an oscillatory point in the middle of a cycle, then the same command again:
# the point resumes from its restart file with the oscillation's phase (fix rheo/control
# keeps the time since its start, docs/control.md), and its G', G'' equal an uninterrupted
# run's within 2 combined standard errors (the resume perturbs one step at round-off, so
# they agree far closer; measured in the output).
source "$(dirname "$0")/lib.sh"

cat > "$WORK/spec.json" <<'JSON'
{"name": "oscillatory_resume",
 "base": {"a_over_L": 0.085, "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1,
          "phi": 0.5, "protocol": "oscillatory", "strain_amplitude": 0.5, "cycles": 5,
          "seed": 4242}}
JSON
# Restart files every 0.3 / omega of time: about 20 a run, never on a cycle boundary.
"$BIN" run "$WORK/spec.json" --db "$WORK/whole.db" --restart-every 0.3 > "$WORK/whole.out" 2>&1 ||
  fail "uninterrupted run: $(tail -n 5 "$WORK/whole.out")"
run=("$BIN" run "$WORK/spec.json" --db "$WORK/main.db" --restart-every 0.3)
"${run[@]}" > "$WORK/first.out" 2>&1 &
kill_after_two_restart_files $! "$WORK/main.runs"
"${run[@]}" > "$WORK/second.out" 2>&1 || fail "second run: $(cat "$WORK/second.out")"
grep -q "resuming from the restart file of step" "$WORK/second.out" ||
  fail "did not resume: $(cat "$WORK/second.out")"
[ "$(sqlite3 "$WORK/main.db" "SELECT status FROM results")" = done ] || fail "not done"
for db in whole main; do
  "$BIN" flow-curve --db "$WORK/$db.db" --campaign oscillatory_resume --json > "$WORK/$db.json" ||
    fail "flow-curve $db"
done
python3 - "$WORK/whole.json" "$WORK/main.json" <<'PY' || fail "resumed moduli differ"
import json, math, sys
a, b = (json.load(open(f))["sweeps"][0]["rows"][0] for f in sys.argv[1:3])
for key in ["storage_modulus", "loss_modulus"]:
    x, y = a[key], b[key]
    combined = math.hypot(x["std_error"], y["std_error"])
    print(f"{key}: uninterrupted {x['mean']:.8g} +- {x['std_error']:.2g}, resumed "
          f"{y['mean']:.8g} +- {y['std_error']:.2g}, relative difference "
          f"{abs(x['mean'] - y['mean']) / abs(x['mean']):.2g}")
    assert abs(x["mean"] - y["mean"]) <= 2 * combined, key
assert a["steady_cycles"] == b["steady_cycles"], "steady cycles differ"
PY
echo "ok: resumed oscillation"
