# kill -9 of an array-style task (`run --task-store --task 0 --of 2`) in the middle of a
# point: status shows that point stale (its orchestrator is gone); the same task again
# completes it; after merge every point of the task is done exactly once and the killed
# attempt is kept as a failed ("abandoned") run. (Restart files are not implemented yet:
# the point reruns from zero, docs/scaling.md.)
source "$(dirname "$0")/lib.sh"

db="$WORK/main.db"
# Strain 0.3: the point must still run when it is killed (creation ~0.5 s, shear ~0.4 s
# here; with 0.05 it ended within the second below once the numerics got faster).
tiny_spec "$WORK/spec.json" kill "[0.40, 0.42, 0.43, 0.44]" 0.3
"$BIN" run "$WORK/spec.json" --db "$db" --task-store --task 0 --of 2 > "$WORK/first.out" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  grep -q "^\[2/2\].*started" "$WORK/first.out" 2>/dev/null && break
  sleep 0.1
done
grep -q "^\[2/2\].*started" "$WORK/first.out" || fail "second point never started: $(cat "$WORK/first.out")"
sleep 0.3
kill -9 "$pid" || fail "the task ended before it was killed (make its points longer)"
wait "$pid" 2>/dev/null || true
sleep 0.5
pgrep -f "rheo-campaign-lammps worker $WORK" >/dev/null && fail "a worker outlived its task"
"$BIN" status --db "$db" > "$WORK/status.out" || fail "status: $(cat "$WORK/status.out")"
grep -qE "^kill +4 +2 +0 +1 +1 +0" "$WORK/status.out" || fail "status after kill: $(cat "$WORK/status.out")"
grep -q "is gone" "$WORK/status.out" || fail "stale reason missing: $(cat "$WORK/status.out")"

"$BIN" run "$WORK/spec.json" --db "$db" --task-store --task 0 --of 2 > "$WORK/second.out" 2>&1 ||
  fail "second run: $(cat "$WORK/second.out")"
grep -q "1 already done or running elsewhere, 1 to run here" "$WORK/second.out" ||
  fail "the rerun did not take exactly the killed point: $(cat "$WORK/second.out")"
"$BIN" merge --db "$db" > /dev/null || fail merge
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 2 ] || fail "2 done runs expected"
[ "$(sqlite3 "$db" "SELECT count(DISTINCT point_hash) FROM runs WHERE status = 'done'")" -eq 2 ] ||
  fail "a point is done twice"
sqlite3 "$db" "SELECT error FROM runs WHERE status = 'failed'" | grep -q "abandoned" ||
  fail "the killed attempt is not recorded as abandoned"
[ "$(sqlite3 "$db" "SELECT count(*) FROM results WHERE status = 'done'")" -eq 2 ] ||
  fail "results view: the killed point's latest run is not the done one"
echo "PASS: killed task resumed, its points done once"
