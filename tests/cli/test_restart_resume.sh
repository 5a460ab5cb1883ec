# A long point writes restart files (--restart-every 0.1 strain, a tenth of its shear
# steps); kill -9 of its task after two of them, then the same task again: the point
# resumes from the newest complete restart file (old log kept as run.part1.log), its
# stored series has every thermo step once from 0 to the end, and eta_r equals that of an
# uninterrupted run of the same point within 1e-5 relative. The restart file carries the
# positions, velocities, box tilt and contact history exactly, but the setup of the
# resumed run recomputes the forces with full-step velocities (the lubrication forces
# depend on them; an uninterrupted run uses the half-step ones), a one-step perturbation:
# measured 2.1e-6 (an earlier version of this test, at a smaller auto timestep, saw 0).
source "$(dirname "$0")/lib.sh"

db="$WORK/main.db"
cat > "$WORK/spec.json" <<'JSON'
{"name": "restart", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
 "stokes_number": 0.05, "mu": 0.1, "phi": 0.44, "strain": 1.0, "seed": 4242}}
JSON
run=("$BIN" run "$WORK/spec.json" --db "$db" --task-store --task 0 --of 1 --restart-every 0.1)
"${run[@]}" > "$WORK/first.out" 2>&1 &
kill_after_two_restart_files $! "$WORK/main.runs"
"${run[@]}" > "$WORK/second.out" 2>&1 || fail "second run: $(cat "$WORK/second.out")"
grep -q "resuming from the restart file of step" "$WORK/second.out" ||
  fail "did not resume: $(cat "$WORK/second.out")"
[ -f "$dir/run.part1.log" ] || fail "run.part1.log missing"
"$BIN" merge --db "$db" > /dev/null || fail merge
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'done'")" -eq 1 ] || fail "not done once"
read -r n distinct first last <<<"$(sqlite3 -separator ' ' "$db" \
  "SELECT count(*), count(DISTINCT step), min(step), max(step) FROM stress_samples")"
run_steps=$(awk '$1 == "run" {print $2}' "$dir/in.run")
[ "$n" -eq "$distinct" ] && [ "$first" -eq 0 ] && [ "$last" -eq "$run_steps" ] ||
  fail "series: $n samples, $distinct steps, $first..$last"

"$BIN" run "$WORK/spec.json" --db "$WORK/ref.db" --restart-every 0 --quiet > /dev/null ||
  fail "reference run"
expect_resumed_eta_r "$db" "$WORK/ref.db" "resumed"
echo "PASS: killed point resumed from its restart file"
