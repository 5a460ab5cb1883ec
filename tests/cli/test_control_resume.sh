# kill -9 of a stress-controlled point after two restart files, then the same command
# again: the point resumes with the controller's state (the rate it had reached, not the
# start rate; its accumulated strain, so fix halt ends it at the point's strain), its
# series has every thermo step once, and eta_r equals that of an uninterrupted run within
# 1e-4 relative. The resume perturbs one step (test_restart_resume.sh: 2e-6 in eta_r at
# imposed rate); here that perturbation of the stress also moves the controlled rate, which
# feeds back into the flow: measured 1.5e-5, hence a bound ten times the rate-mode one.
source "$(dirname "$0")/lib.sh"

db="$WORK/main.db"
cat > "$WORK/spec.json" <<'JSON'
{"name": "stress_resume", "base": {"a_over_L": 0.068, "control": "stress",
 "stress_stiffness_number": 1e-3, "stress_stokes_number": 0.5, "mu": 0.1, "phi": 0.44,
 "strain": 1.0, "seed": 4242}}
JSON
run=("$BIN" run "$WORK/spec.json" --db "$db" --restart-every 0.1)
"${run[@]}" > "$WORK/first.out" 2>&1 &
kill_after_two_restart_files $! "$WORK/main.runs"
"${run[@]}" > "$WORK/second.out" 2>&1 || fail "second run: $(cat "$WORK/second.out")"
grep -q "resuming from the restart file of step" "$WORK/second.out" ||
  fail "did not resume: $(cat "$WORK/second.out")"
[ -f "$dir/run.part1.log" ] || fail "run.part1.log missing"
[ "$(sqlite3 "$db" "SELECT status FROM results")" = done ] || fail "not done"

# The controller's state at the restart step: the resumed log's first row has the rate
# and strain the killed run had at that step (its row in run.part1.log), not the start.
python3 - "$dir" <<'PY' || fail "the controller did not continue from its state"
import sys
def rows(path):
    header, out = None, {}
    for line in open(path):
        f = line.split()
        if f and f[0] == "Step":
            header = f
        elif header and len(f) == len(header) and f[0].isdigit():
            out[int(f[0])] = dict(zip(header, map(float, f)))
    return out
killed, resumed = rows(sys.argv[1] + "/run.part1.log"), rows(sys.argv[1] + "/run.log")
first = min(resumed)
start_rate = killed[min(killed)]["f_2[1]"]
assert first in killed and first > 0, (first, sorted(killed)[-3:])
for column in ["f_2[1]", "f_2[5]"]:
    a, b = killed[first][column], resumed[first][column]
    print(f"step {first}: {column} killed {a:.10g}, resumed {b:.10g}")
    assert abs(a - b) <= 1e-9 * abs(a), column
assert abs(resumed[first]["f_2[1]"] - start_rate) > 1e-6 * start_rate, "rate reset to start"
final = resumed[max(resumed)]["f_2[5]"]
print(f"start rate {start_rate:.6g}; final strain {final:.6g}")
assert 1.0 <= final < 1.01, final
PY
read -r n distinct first <<<"$(sqlite3 -separator ' ' "$db" \
  "SELECT count(*), count(DISTINCT step), min(step) FROM stress_samples")"
[ "$n" -eq "$distinct" ] && [ "$first" -eq 0 ] || fail "series: $n samples, $distinct steps"

"$BIN" run "$WORK/spec.json" --db "$WORK/ref.db" --restart-every 0 --quiet > /dev/null ||
  fail "reference run"
expect_resumed_eta_r "$db" "$WORK/ref.db" "resumed" 1e-4
echo "PASS: a stress-controlled point resumed with its controller's state"
