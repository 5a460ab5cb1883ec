# convergence on a tiny point: all six rungs run into the database, each axis has its
# reference, the timestep rungs shear the same packing (so they agree to well under the
# per-rung noise), a plot is drawn, a second call reruns nothing, a bad --point exits 2.
source "$(dirname "$0")/lib.sh"

db="$WORK/conv.db"
tiny_spec "$WORK/spec.json" conv '[0.5]' 0.05
out=$("$BIN" convergence "$WORK/spec.json" --point 0 --db "$db" --plot "$WORK/conv.png" \
      --jobs 2 --quiet 2>&1) || { echo "$out"; fail "convergence should exit 0"; }
echo "$out"
[ "$(sqlite3 "$db" "SELECT count(*) FROM results WHERE status = 'done'")" -eq 6 ] ||
  fail "six done rungs expected"
for axis in base timestep stiffness_number stokes_number N; do
  grep -q "^$axis " <<<"$out" || fail "no row for axis $axis"
done
[ "$(grep -c '  ref' <<<"$out")" -eq 4 ] || fail "one reference per axis (4) expected"
grep -qE "^recommended: |^no setting is within" <<<"$out" || fail "no recommendation line"
[ "$(head -c 4 "$WORK/conv.png" | tail -c 3)" = "PNG" ] || fail "no PNG plot"

# Paired timestep rungs: the same packing and the same start, so after 0.05 strain their
# eta_r differ by the timestep's effect only. bench/timestep_pairs measured <= 0.05 % for
# c <= 0.4 at phi = 0.5; 1 % leaves room for the short series and the rounding of dt.
python3 - "$db" <<'PY' || fail "timestep rungs should agree to 1 % (same packing)"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("SELECT campaign, eta_r FROM results ORDER BY campaign").fetchall()
eta = {c.rsplit("-", 1)[1]: e for c, e in rows}  # rung index -> eta_r
base, fine, finest = eta["0"], eta["1"], eta["2"]
print("base", base, "dt/2", fine, "seed dt", finest)
worst = max(abs(base - finest), abs(fine - finest)) / finest
assert worst < 0.01, worst
PY

runs_before=$(sqlite3 "$db" "SELECT count(*) FROM runs")
out2=$("$BIN" convergence "$WORK/spec.json" --point 0 --db "$db" --quiet 2>&1) ||
  fail "second convergence call should exit 0"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs")" -eq "$runs_before" ] ||
  fail "a second call must reuse the stored rungs"
grep -q "^base " <<<"$out2" || fail "second call should print the table"

expect_input_error --point 7 "$BIN" convergence "$WORK/spec.json" --point 7 --db "$db"
echo "convergence: ok"
