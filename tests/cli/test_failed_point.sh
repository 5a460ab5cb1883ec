# A point that fails inside LAMMPS is 'failed' with LAMMPS's error text; the others finish;
# `run` exits 1; running again retries only the failed point.
source "$(dirname "$0")/lib.sh"

db="$WORK/fail.db"
# A good point and one whose timestep is far above every stability limit (allowed by
# "allow_unstable"): its random
# packing explodes and LAMMPS stops with "Lost atoms".
cat > "$WORK/spec.json" <<'JSON'
{
  "name": "fail",
  "base": {"a_over_L": 0.068, "stiffness_number": 1e-4, "stokes_number": 0.05,
           "mu": 0.1, "phi": 0.5, "strain": 0.02, "seed": 4242, "timestep": 2e-4,
           "allow_unstable": true},
  "sweep": {"timestep": [2e-4, 0.05]}
}
JSON
rc=0
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 2 > "$WORK/out" 2>&1 || rc=$?
cat "$WORK/out"
[ "$rc" -eq 1 ] || fail "run should exit 1 when a point failed, got $rc"
[ "$(sqlite3 "$db" "SELECT count(*) FROM results WHERE status = 'done'")" -eq 1 ] ||
  fail "the good point should be done"
error=$(sqlite3 "$db" "SELECT error FROM results WHERE status = 'failed'")
grep -q "ERROR" <<<"$error" || fail "failed point should carry LAMMPS's ERROR text: $error"
echo "failed with: $error"

rc=0
"$BIN" run "$WORK/spec.json" --db "$db" > "$WORK/out2" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "the retried point fails again, so exit 1; got $rc"
grep -q "1 already done" "$WORK/out2" || fail "the done point should be skipped: $(cat "$WORK/out2")"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs")" -eq 3 ] || fail "expected exactly one retry"
