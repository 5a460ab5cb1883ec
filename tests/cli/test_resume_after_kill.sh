# kill -9 of `run` in the middle, then the same command again: every point ends done
# exactly once, and no run other than the done ones has stored samples.
source "$(dirname "$0")/lib.sh"

db="$WORK/resume.db"
# Strain 0.3 so that the run is still going 1 s after its second point started.
tiny_spec "$WORK/spec.json" resume "[0.45, 0.5, 0.55]" 0.3
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 1 > "$WORK/first.out" 2>&1 &
pid=$!
# Wait until the second point's shear run has written rows, then kill without warning.
kill_after_line "$pid" "$WORK/first.out" "^\\[2/3\\].*started"
pgrep -f "rheo-campaign-lammps worker $WORK" >/dev/null && fail "a worker outlived its orchestrator"

done_before=$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")
[ "$done_before" -ge 1 ] || fail "the first point should have finished before the kill"
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 2 --quiet > "$WORK/second.out" 2>&1 ||
  fail "second run failed: $(cat "$WORK/second.out")"

[ "$(sqlite3 "$db" "SELECT count(*) FROM points")" -eq 3 ] || fail "expected 3 points"
dupes=$(sqlite3 "$db" "SELECT count(*) FROM (SELECT point_hash FROM runs WHERE status = 'done'
                       GROUP BY point_hash HAVING count(*) != 1)")
[ "$dupes" -eq 0 ] || fail "a point is done more than once"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 3 ] ||
  fail "not every point is done"
orphans=$(sqlite3 "$db" "SELECT count(*) FROM stress_samples s JOIN runs r ON r.id = s.run_id
                         WHERE r.status != 'done'")
[ "$orphans" -eq 0 ] || fail "samples stored for a run that is not done"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'running'")" -eq 0 ] ||
  fail "a run is left running"
echo "killed run: $(sqlite3 "$db" "SELECT error FROM runs WHERE status = 'failed' LIMIT 1")"
echo "every point done exactly once after kill -9 and rerun"
