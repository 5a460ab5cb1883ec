# 4 concurrent `run --task i --of 4 --task-store` processes on one 6-point campaign, then
# merge: every point present once and done once; status reads the task databases before
# the merge; a second merge changes nothing; `run` on the main database afterwards runs
# nothing.
source "$(dirname "$0")/lib.sh"

db="$WORK/main.db"
tiny_spec "$WORK/spec.json" tasks4 "[0.40, 0.42, 0.43, 0.44, 0.45, 0.48]" 0.02
pids=()
for i in 0 1 2 3; do
  "$BIN" run "$WORK/spec.json" --db "$db" --task-store --task "$i" --of 4 --quiet \
    > "$WORK/task$i.out" 2>&1 &
  pids+=($!)
done
for i in 0 1 2 3; do wait "${pids[$i]}" || fail "task $i: $(cat "$WORK/task$i.out")"; done
[ "$(ls "$db.tasks"/task-*.db | wc -l)" -eq 4 ] || fail "expected 4 task databases"
[ ! -e "$db" ] || fail "a task wrote the main database"
"$BIN" status --db "$db" > "$WORK/status.out" || fail "status: $(cat "$WORK/status.out")"
grep -qE "^tasks4 +6 +0 +0 +0 +6 +0" "$WORK/status.out" || fail "status: $(cat "$WORK/status.out")"

"$BIN" merge --db "$db" > "$WORK/merge.out" || fail "merge: $(cat "$WORK/merge.out")"
grep -q "6 done and 0 failed runs copied" "$WORK/merge.out" || fail "merge: $(cat "$WORK/merge.out")"
[ "$(sqlite3 "$db" "SELECT count(*) FROM points")" -eq 6 ] || fail "expected 6 points"
[ "$(sqlite3 "$db" "SELECT count(*) FROM campaign_points")" -eq 6 ] || fail "campaign links"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs")" -eq 6 ] || fail "expected 6 runs"
[ "$(sqlite3 "$db" "SELECT count(DISTINCT point_hash) FROM runs WHERE status = 'done'")" -eq 6 ] ||
  fail "not 6 distinct done points"
samples=$(sqlite3 "$db" "SELECT count(*) FROM stress_samples")
task_samples=0
for f in "$db.tasks"/task-*.db; do
  task_samples=$((task_samples + $(sqlite3 "$f" "SELECT count(*) FROM stress_samples")))
done
[ "$samples" -eq "$task_samples" ] && [ "$samples" -gt 0 ] ||
  fail "samples: main $samples, tasks $task_samples"
before=$(db_fingerprint "$db")
"$BIN" merge --db "$db" > /dev/null || fail "second merge"
[ "$(db_fingerprint "$db")" = "$before" ] || fail "a second merge changed the database"

# Every point is done in the main database: a task run again starts nothing.
"$BIN" run "$WORK/spec.json" --db "$db" --task-store --task 1 --of 4 > "$WORK/again.out" 2>&1 ||
  fail "rerun: $(cat "$WORK/again.out")"
grep -q "0 to run here" "$WORK/again.out" || fail "rerun ran points: $(cat "$WORK/again.out")"
echo "PASS: 4 concurrent tasks, 6 points present and done once after merge"
