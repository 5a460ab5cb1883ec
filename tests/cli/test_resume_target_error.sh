# A point run in chunks to a target error (docs/numerics.md) is killed (kill -9 of its
# task) after its first chunk, while a later chunk runs and has written a restart file past
# run_steps; the same task again resumes it from that file and continues the chunks: the
# stopping rule sees the whole series (the part before the kill joined with the part after
# it, as stored), the point stops with a recorded stop_reason at max_strain (the target
# 0.005 is out of reach at this strain), and the stored series has every step once, no
# gap wider than the thermo interval, up to the resume step exactly the rows of an
# uninterrupted run of the same point, and an eta_r within 1 % of that run's (measured
# 5e-5 and 1.3e-4 in two runs; its standard error is 3.6 %). Not bitwise after the
# resume: LAMMPS recomputes the forces with full-step velocities at the setup of every
# run (the resume, each chunk), and the two runs' chunks end at different steps.
source "$(dirname "$0")/lib.sh"

db="$WORK/main.db"
cat > "$WORK/spec.json" <<'JSON'
{"name": "resume-chunks", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
 "stokes_number": 0.05, "mu": 0.1, "phi": 0.44, "strain": 0.3, "seed": 4242,
 "target_error": 0.005, "max_strain": 1.5}}
JSON
run=("$BIN" run "$WORK/spec.json" --db "$db" --task-store --task 0 --of 1 --restart-every 0.1)
"${run[@]}" > "$WORK/first.out" 2>&1 &
pid=$!
dir= run_steps=
for _ in $(seq 1 1200); do
  dir=$(ls -d "$WORK/main.runs"/*/ 2>/dev/null | head -n1 || true)
  if [ -n "$dir" ] && [ -f "$dir/in.run" ] && grep -q "^chunk 1:" "$dir/worker.out" 2>/dev/null; then
    run_steps=$(awk '$1 == "run" {print $2}' "$dir/in.run")
    # a restart file written during a chunk after the first
    past=$(ls "$dir" | sed -n 's/^restart\.\([0-9]*\)$/\1/p' | awk -v r="$run_steps" '$1 > r' | wc -l)
    [ "$past" -ge 1 ] && break
  fi
  sleep 0.05
done
[ -n "$run_steps" ] && [ "${past:-0}" -ge 1 ] || fail "no restart file past run_steps: $(ls "$dir")"
sleep 0.2
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
sleep 0.5
grep -q "stop:" "$dir/worker.out" && fail "the first attempt finished before the kill"

"${run[@]}" > "$WORK/second.out" 2>&1 || fail "second run: $(cat "$WORK/second.out")"
resumed_at=$(sed -n 's/.*resuming from the restart file of step \([0-9]*\).*/\1/p' "$WORK/second.out")
[ -n "$resumed_at" ] && [ "$resumed_at" -gt "$run_steps" ] ||
  fail "did not resume past run_steps ($run_steps): $(cat "$WORK/second.out")"
# The resumed worker's chunk lines come after the kill: the last one stops.
grep '^chunk' "$dir/worker.out" | tail -n1 | grep -q "stop: max_strain_reached" ||
  fail "resumed run did not stop by the rule: $(grep '^chunk' "$dir/worker.out")"
echo "chunks (both attempts): $(grep -c '^chunk' "$dir/worker.out"); resumed at step $resumed_at > run_steps $run_steps"

"$BIN" merge --db "$db" > /dev/null || fail merge
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 1 ] || fail "not done once"
read -r reason resumed strain <<<"$(sqlite3 -separator ' ' "$db" "SELECT
  json_extract(analysis_json, '$.stop.stop_reason'), json_extract(analysis_json, '$.stop.resumed'),
  json_extract(analysis_json, '$.stop.strain') FROM point_results")"
[ "$reason" = max_strain_reached ] && [ "$resumed" = 1 ] ||
  fail "stop record: reason '$reason', resumed '$resumed'"
awk -v s="$strain" 'BEGIN { exit !(s > 1.5 * 0.999) }' || fail "stopped at strain $strain < max_strain"
thermo=$(awk '$1 == "thermo" {print $2}' "$dir/in.resume")
read -r n distinct first last widest <<<"$(sqlite3 -separator ' ' "$db" "
  SELECT count(*), count(DISTINCT step), min(step), max(step),
         (SELECT max(d) FROM (SELECT step - lag(step) OVER (ORDER BY step) AS d FROM stress_samples))
  FROM stress_samples")"
[ "$n" -eq "$distinct" ] && [ "$first" -eq 0 ] && [ "$widest" -le "$thermo" ] ||
  fail "series: $n samples, $distinct steps, from $first, widest gap $widest (thermo $thermo)"
echo "series: $n samples, steps 0..$last, widest gap $widest = thermo interval $thermo; stopped at strain $strain ($reason)"

# The same point uninterrupted.
"$BIN" run "$WORK/spec.json" --db "$WORK/ref.db" --restart-every 0 --quiet > /dev/null ||
  fail "reference run"
sqlite3 "$db" "ATTACH '$WORK/ref.db' AS ref;
  SELECT count(*), sum(a.pxy != b.pxy),
         (SELECT count(*) FROM ref.stress_samples WHERE step <= $resumed_at)
  FROM stress_samples a JOIN ref.stress_samples b USING (step) WHERE step <= $resumed_at;
  SELECT a.eta_r, b.eta_r, b.eta_r_err FROM point_results a, ref.point_results b" |
  awk -F'|' 'NR == 1 { printf "up to the resume step: %d rows, %d differ from the uninterrupted run (of %d)\n", $1, $2, $3;
                       if ($2 != 0 || $1 != $3) bad = 1 }
             NR == 2 { d = ($1 - $2) / $2; if (d < 0) d = -d;
                       printf "eta_r resumed %.6g, uninterrupted %.6g +- %.2g: relative difference %.2g\n", $1, $2, $3, d;
                       if (!(d <= 0.01)) bad = 1 }
             END { exit bad }' || fail "resumed series differs from the uninterrupted run"
echo "PASS: killed target-error point resumed past run_steps, continued its chunks, stopped by the rule"
