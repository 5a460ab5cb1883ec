# A 6-point campaign through a real single-node Slurm (scripts/slurm-local): `rheo-campaign
# array` writes and submits the sbatch array (3 tasks of 2 points, 2 at a time), the test
# waits for it (squeue, then scontrol for each task's final state), merges the task
# databases, and checks 6 done points with no duplicates; a second merge changes nothing.
# Skipped (exit 0, "SKIP") only when Slurm cannot be installed on this machine.
source "$(dirname "$0")/lib.sh"

use_local_slurm

db="$WORK/main campaign.db"   # a space: the script must quote it
tiny_spec "$WORK/spec.json" slurm6 "[0.40, 0.42, 0.43, 0.44, 0.45, 0.48]" 0.02

"$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" --points-per-task 2 \
  --max-running 2 --dry-run > "$WORK/dry.out" || fail "dry run: $(cat "$WORK/dry.out")"
grep -q "new 6, done 0, failed 0" "$WORK/dry.out" || fail "dry run counts: $(cat "$WORK/dry.out")"
grep -q "core-hours" "$WORK/dry.out" || fail "no core-hours estimate"
[ ! -e "$db" ] || fail "--dry-run created the database"

"$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" --points-per-task 2 \
  --max-running 2 --time 00:10:00 > "$WORK/submit.out" 2>&1 || fail "array: $(cat "$WORK/submit.out")"
job=$(tail -n 1 "$WORK/submit.out")
[[ "$job" =~ ^[0-9]+$ ]] || fail "no job id printed: $(cat "$WORK/submit.out")"
grep -q -- "--array=0-2%2" "$db.tasks/array.sbatch" || fail "array range: $(cat "$db.tasks/array.sbatch")"
echo "submitted job $job"

for _ in $(seq 1 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "job $job did not end in 10 minutes"
states=$(scontrol show job "$job" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort | uniq -c)
echo "task states: $states"
grep -q "3 JobState=COMPLETED" <<<"$states" || {
  cat "$db.tasks/logs/"* >&2 || true
  fail "not every task completed: $states"
}
"$BIN" status --db "$db" > "$WORK/status.out" || fail "status"
grep -qE "^slurm6 +6 +0 +0 +0 +6 +0" "$WORK/status.out" || fail "status before merge: $(cat "$WORK/status.out")"

"$BIN" merge --db "$db" > "$WORK/merge.out" || fail "merge: $(cat "$WORK/merge.out")"
cat "$WORK/merge.out"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 6 ] || fail "not 6 done runs"
[ "$(sqlite3 "$db" "SELECT count(DISTINCT point_hash) FROM runs WHERE status = 'done'")" -eq 6 ] ||
  fail "a point is done twice"
[ "$(sqlite3 "$db" "SELECT count(*) FROM results WHERE status = 'done' AND eta_r > 0")" -eq 6 ] ||
  fail "results view lacks eta_r"
[ "$(sqlite3 "$db" "SELECT count(*) FROM point_results")" -eq 6 ] || fail "point_results"
before=$(db_fingerprint "$db")
"$BIN" merge --db "$db" > /dev/null || fail "second merge"
[ "$(db_fingerprint "$db")" = "$before" ] || fail "a second merge changed the database"
"$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" --points-per-task 2 --dry-run \
  > "$WORK/dry2.out" || fail "second dry run"
grep -q "new 0, done 6, failed 0" "$WORK/dry2.out" || fail "dry run after merge: $(cat "$WORK/dry2.out")"
grep "core-hours" "$WORK/dry2.out"
echo "PASS: 6 points through sbatch --array, merged once, no duplicates"
