# Slurm's stop, then the resubmit (issue 14, finding 9), on a real single-node Slurm
# (scripts/slurm-local): a one-point array task gets SIGTERM mid-run as at its time limit
# (`scancel --batch --signal=TERM`, what `#SBATCH --signal=B:TERM@120` delivers); the task
# writes a restart file, records the point as interrupted and ends with 143. `merge`, then
# the same `array` again: the new task continues from the restart file, and eta_r equals an
# uninterrupted run's within 1e-5 relative (test_stop_signals.sh). Skipped (exit 0, "SKIP")
# only when Slurm cannot be installed on this machine.
source "$(dirname "$0")/lib.sh"

use_local_slurm

cat > "$WORK/spec.json" <<'JSON'
{"name": "slurmstop", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
 "stokes_number": 0.05, "mu": 0.1, "phi": 0.44, "strain": 1.0, "seed": 4242}}
JSON
db="$WORK/main.db"

wait_for_job() {  # $1 = job id; waits until it has left the queue
  for _ in $(seq 1 600); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 1
  done
  fail "job $1 did not end in 10 minutes"
}

"$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" --time 00:30:00 \
  > "$WORK/submit.out" 2>&1 || fail "array: $(cat "$WORK/submit.out")"
job=$(tail -n 1 "$WORK/submit.out")
grep -q -- "--signal=B:TERM@120" "$db.tasks/array.sbatch" || fail "no --signal in the script"
wait_for_thermo_rows "$WORK/main.runs" 15 "$db.tasks/logs/*"
dir=$point_dir
scancel --batch --signal=TERM "$job" || fail "scancel"
wait_for_job "$job"
log=$(cat "$db.tasks/logs/"*)
grep -q "interrupted by SIGTERM" <<<"$log" || fail "the task did not report the stop: $log"
step=$(ls "$dir" | sed -n 's/^restart\.\([0-9][0-9]*\)$/\1/p' | sort -n | tail -n1)
[ -n "$step" ] || fail "no restart file: $(ls "$dir")"
"$BIN" merge --db "$db" > /dev/null || fail "merge after the stop"
sqlite3 "$db" "SELECT error FROM runs" | grep -q "^interrupted at step $step" ||
  fail "not recorded as interrupted: $(sqlite3 "$db" 'SELECT status, error FROM runs')"
echo "ok: SIGTERM to the task: restart.$step, recorded as interrupted"

rm -f "$db.tasks/logs/"*
"$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" --time 00:30:00 \
  > "$WORK/resubmit.out" 2>&1 || fail "resubmit: $(cat "$WORK/resubmit.out")"
wait_for_job "$(tail -n 1 "$WORK/resubmit.out")"
"$BIN" merge --db "$db" > /dev/null || fail "merge after the resubmit"
# The task runs --quiet: its shear log tells that it resumed.
grep -q "read_restart" "$dir/run.log" && [ -f "$dir/run.part1.log" ] ||
  fail "the resubmitted task did not resume: $(ls "$dir")"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 1 ] || fail "not done once"

"$BIN" run "$WORK/spec.json" --db "$WORK/ref.db" --quiet > /dev/null || fail "reference run"
expect_resumed_eta_r "$db" "$WORK/ref.db" "stopped and resubmitted"
echo "PASS: Slurm's stop, then the resubmit, continues the point"
