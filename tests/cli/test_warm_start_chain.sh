# Warm starts (start "continue", docs/spec.md): a chain runs in order, each point from the
# final state of the one before; kill -9 in the middle and the same command again finishes
# the chain, every point done once, each continuing from its own predecessor; render and
# array --dry-run show the chain; a point whose predecessor's state is gone fails with the
# reason, and so does the rest of its chain; a chain of J targets runs no approach and
# starts where the point before ended.
source "$(dirname "$0")/lib.sh"

chain_spec() {  # $1 file, $2 JSON list of phi
  cat > "$1" <<JSON
{
  "name": "chain",
  "base": {"a_over_L": 0.068, "stiffness_number": 1e-4, "stokes_number": 0.05,
           "mu": 0.1, "phi": 0.5, "strain": 0.3, "seed": 4242, "start": "continue"},
  "sweep": {"phi": $2}
}
JSON
}
chain_spec "$WORK/spec.json" "[0.45, 0.5, 0.55]"
db="$WORK/chain.db"
runs="$WORK/chain.runs"

# render lists the chain, in order; the later points have in.approach, not in.create.
"$BIN" render "$WORK/spec.json" --out "$WORK/rendered" > "$WORK/render.out" ||
  fail "render: $(cat "$WORK/render.out")"
grep -q "chain 0 (replica 0): [0-9a-f]* (phi 0.45) -> [0-9a-f]* (phi 0.5) -> [0-9a-f]* (phi 0.55)" \
  "$WORK/render.out" || fail "render does not show the chain: $(cat "$WORK/render.out")"
[ "$(ls "$WORK"/rendered/*/in.approach | wc -l)" -eq 2 ] || fail "expected 2 approach inputs"
[ "$(ls "$WORK"/rendered/*/in.create | wc -l)" -eq 1 ] || fail "expected 1 creation input"

# array --dry-run: one chain, so one task holds all three points.
"$BIN" array "$WORK/spec.json" --scheduler slurm --db "$WORK/array.db" --dry-run \
  > "$WORK/dry.out" || fail "array dry run: $(cat "$WORK/dry.out")"
grep -q "3 points in 1 chains along phi, in 1 array tasks" "$WORK/dry.out" ||
  fail "array does not count the chain: $(cat "$WORK/dry.out")"

# kill -9 while the second point shears.
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 2 > "$WORK/first.out" 2>&1 &
pid=$!
kill_after_line "$pid" "$WORK/first.out" "^\\[2/3\\].*started (continues from"
# The third point waited for the second: it never started.
grep -q "^\[3/3\]" "$WORK/first.out" && fail "the third point started before the second ended"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 1 ] ||
  fail "exactly the first point should be done at the kill"
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 2 > "$WORK/second.out" 2>&1 ||
  fail "second run failed: $(cat "$WORK/second.out")"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 3 ] ||
  fail "not every point is done: $(cat "$WORK/second.out")"
dupes=$(sqlite3 "$db" "SELECT count(*) FROM (SELECT point_hash FROM runs WHERE status = 'done'
                       GROUP BY point_hash HAVING count(*) != 1)")
[ "$dupes" -eq 0 ] || fail "a point is done more than once"

# Each continued point started from its predecessor's state at the predecessor's phi.
for phi in 0.5 0.55; do
  hash=$(sqlite3 "$db" "SELECT point_hash FROM points WHERE json_extract(point_json, '$.phi') = $phi")
  previous=$(sqlite3 "$db" "SELECT json_extract(point_json, '$.continues_from') FROM points
                            WHERE point_hash = '$hash'")
  recorded=$(sqlite3 "$db" "SELECT json_extract(pr.analysis_json, '$.approach.continues_from')
                            FROM point_results pr JOIN runs r ON r.id = pr.run_id
                            WHERE r.point_hash = '$hash' AND r.status = 'done'")
  [ -n "$previous" ] && [ "$recorded" = "$previous" ] ||
    fail "phi $phi: continues from '$previous' but its approach read '$recorded'"
  before=$(sqlite3 "$db" "SELECT json_extract(pr.analysis_json, '$.approach.phi_before')
                          FROM point_results pr JOIN runs r ON r.id = pr.run_id
                          WHERE r.point_hash = '$hash' AND r.status = 'done'")
  after=$(sqlite3 "$db" "SELECT json_extract(pr.analysis_json, '$.approach.phi_after')
                         FROM point_results pr JOIN runs r ON r.id = pr.run_id
                         WHERE r.point_hash = '$hash' AND r.status = 'done'")
  previous_phi=$(sqlite3 "$db" "SELECT json_extract(point_json, '$.phi') FROM points
                                WHERE point_hash = '$previous'")
  awk -v b="$before" -v a="$after" -v p="$previous_phi" -v t="$phi" 'BEGIN {
    exit !(b - p < 1e-4 && p - b < 1e-4 && a - t < 1e-9 && t - a < 1e-9) }' ||
    fail "phi $phi: approach went $before -> $after, expected $previous_phi -> $phi"
  [ -f "$runs/$previous/state.final" ] || fail "phi $phi: its predecessor kept no state.final"
done
echo "chain finished after kill -9: each point continued from the one before"

# A new point appended to the chain continues from the last; with that one's state gone
# it fails, naming why, and the point after it fails as its chain's.
last=$(sqlite3 "$db" "SELECT point_hash FROM points WHERE json_extract(point_json, '$.phi') = 0.55")
rm "$runs/$last/state.final"
chain_spec "$WORK/spec.json" "[0.45, 0.5, 0.55, 0.56, 0.57]"
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 2 > "$WORK/third.out" 2>&1 || true
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 3 ] ||
  fail "the earlier points should stay done, and no new one be done"
missing=$(sqlite3 "$db" "SELECT r.error FROM runs r JOIN points p ON p.point_hash = r.point_hash
                         WHERE json_extract(p.point_json, '$.phi') = 0.56")
grep -q "continues from, $last, is done but its final state .* is missing" <<<"$missing" ||
  fail "phi 0.56: unexpected reason '$missing'"
chained=$(sqlite3 "$db" "SELECT r.error FROM runs r JOIN points p ON p.point_hash = r.point_hash
                         WHERE json_extract(p.point_json, '$.phi') = 0.57")
grep -q "continues from, [0-9a-f]*, failed in this run" <<<"$chained" ||
  fail "phi 0.57: unexpected reason '$chained'"
echo "missing state: '$missing'"
echo "rest of the chain: '$chained'"

# A chain of targets (J under imposed pressure): no approach step, the next point starts
# at the volume fraction where the one before ended.
cat > "$WORK/j.json" <<JSON
{
  "name": "jchain", "chain": "viscous_number",
  "base": {"a_over_L": 0.12, "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1,
           "phi": 0.55, "strain": 0.3, "seed": 4242, "control": "pressure", "start": "continue"},
  "sweep": {"viscous_number": [0.1, 0.03]}
}
JSON
"$BIN" run "$WORK/j.json" --db "$WORK/j.db" --jobs 2 > "$WORK/j.out" 2>&1 ||
  fail "J chain: $(cat "$WORK/j.out")"
first=$(sqlite3 "$WORK/j.db" "SELECT point_hash FROM points WHERE json_extract(point_json, '$.viscous_number') = 0.1")
second=$(sqlite3 "$WORK/j.db" "SELECT point_hash FROM points WHERE json_extract(point_json, '$.viscous_number') = 0.03")
ended=$(sed -n 's/.*"volume_fraction": *\([0-9.eE+-]*\).*/\1/p' "$WORK/j.runs/$first/control.json")
steps=$(sqlite3 "$WORK/j.db" "SELECT json_extract(pr.analysis_json, '$.approach.steps') FROM point_results pr
                              JOIN runs r ON r.id = pr.run_id WHERE r.point_hash = '$second'")
began=$(sqlite3 "$WORK/j.db" "SELECT json_extract(pr.analysis_json, '$.approach.phi_before') FROM point_results pr
                              JOIN runs r ON r.id = pr.run_id WHERE r.point_hash = '$second'")
[ "$steps" = 0 ] || fail "J chain: the approach ran $steps steps, expected none"
awk -v a="$ended" -v b="$began" 'BEGIN { exit !(a - b < 1e-6 && b - a < 1e-6) }' ||
  fail "J chain: the second point began at phi $began, the first ended at $ended"
echo "J chain: the second point began at phi $began, where the first ended ($ended)"
