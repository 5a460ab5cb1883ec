# Stop signals (issue 14, finding 9). SIGTERM mid-run, as Slurm sends at its time limit:
# the worker ends its shear run at the next thermo row and writes restart.<step> there
# (the point's periodic restart files are off: --restart-every is longer than the run),
# the row is recorded as interrupted, the command says so and exits 143. The same command
# again resumes from that file, and eta_r equals an uninterrupted run's within 1e-5
# relative (the one-step perturbation of a resume, test_restart_resume.sh). SIGHUP (a
# closed terminal) and SIGINT stop the same way, with 129 and 130, and leave no row
# 'running'.
source "$(dirname "$0")/lib.sh"

cat > "$WORK/spec.json" <<'JSON'
{"name": "stop", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
 "stokes_number": 0.05, "mu": 0.1, "phi": 0.44, "strain": 1.0, "seed": 4242}}
JSON

# Starts `run` on db $1 in the background (output $WORK/$2.out), waits until its shear
# log has 15 thermo rows, then sends signal $3. Sets `status` to the exit status.
interrupt_run() {
  local db=$1 name=$2 signal=$3
  "$BIN" run "$WORK/spec.json" --db "$db" > "$WORK/$name.out" 2>&1 &
  local pid=$!
  wait_for_thermo_rows "${db%.db}.runs" 15 "$WORK/$name.out"
  kill -"$signal" "$pid"
  status=0
  wait "$pid" || status=$?
}

db="$WORK/term.db"
interrupt_run "$db" term TERM
[ "$status" -eq 143 ] || fail "SIGTERM: exit $status, expected 143: $(cat "$WORK/term.out")"
grep -q "interrupted by SIGTERM" "$WORK/term.out" || fail "no interruption message: $(cat "$WORK/term.out")"
error=$(sqlite3 "$db" "SELECT status || ': ' || error FROM runs")
grep -q "^failed: interrupted at step [0-9]*; a rerun continues" <<<"$error" ||
  fail "row after SIGTERM: $error"
step=$(ls "$point_dir" | sed -n 's/^restart\.\([0-9][0-9]*\)$/\1/p' | sort -n | tail -n1)
[ -n "$step" ] || fail "no restart file after SIGTERM: $(ls "$point_dir")"
thermo=$(awk '$1 == "thermo" {print $2}' "$point_dir/in.run")
[ $((step % thermo)) -eq 0 ] || fail "restart step $step is not a thermo step ($thermo)"
echo "ok: SIGTERM -> exit 143, restart.$step written, row: $error"

"$BIN" run "$WORK/spec.json" --db "$db" > "$WORK/again.out" 2>&1 || fail "rerun: $(cat "$WORK/again.out")"
grep -q "resuming from the restart file of step $step" "$WORK/again.out" ||
  fail "did not resume from step $step: $(cat "$WORK/again.out")"
"$BIN" run "$WORK/spec.json" --db "$WORK/ref.db" --quiet > /dev/null || fail "reference run"
expect_resumed_eta_r "$db" "$WORK/ref.db" "after SIGTERM and rerun"

for signal in HUP:129 INT:130; do
  name=${signal%%:*}
  interrupt_run "$WORK/$name.db" "$name" "$name"
  [ "$status" -eq "${signal##*:}" ] ||
    fail "SIG$name: exit $status, expected ${signal##*:}: $(cat "$WORK/$name.out")"
  running=$(sqlite3 "$WORK/$name.db" "SELECT count(*) FROM runs WHERE status = 'running'")
  [ "$running" -eq 0 ] || fail "SIG$name left $running row(s) running"
  grep -q "interrupted by SIG$name" "$WORK/$name.out" || fail "SIG$name: no message"
  echo "ok: SIG$name -> exit $status, no row running"
done
echo "PASS: stop signals"
