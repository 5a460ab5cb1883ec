# flow-curve and series on a real tiny campaign: table, fit (recorded in fits/fit_points),
# CSV that carries exactly the JSON's numbers, PNG figures; errors on bad input exit 2.
source "$(dirname "$0")/lib.sh"

db="$WORK/fc.db"
tiny_spec "$WORK/spec.json" fc '[0.45, 0.5, 0.55]'
"$BIN" run "$WORK/spec.json" --db "$db" --jobs 2 --quiet > "$WORK/run.out" 2>&1 ||
  { cat "$WORK/run.out"; fail "the tiny campaign should run"; }
[ "$(sqlite3 "$db" "SELECT count(*) FROM results WHERE status = 'done'")" -eq 3 ] ||
  fail "three done points expected"

# Strain 0.02 has no plateau: without --include-flagged there is no fit, but a table, a
# clear message, exit 0.
out=$("$BIN" flow-curve --db "$db" --campaign fc) || fail "flow-curve without a fit should exit 0"
echo "$out"
grep -q "not possible" <<<"$out" || fail "should say the fit is not possible"
grep -q -- "--include-flagged" <<<"$out" || fail "should suggest --include-flagged"
[ "$(grep -c "no_plateau" <<<"$out")" -ge 3 ] || fail "the table should show the flags"

"$BIN" flow-curve --db "$db" --campaign fc --include-flagged --plot "$WORK/x.png" \
  --csv "$WORK/x.csv" --json > "$WORK/x.json" || fail "flow-curve --include-flagged failed"
cat "$WORK/x.json"
for f in "$WORK/x.png" "$WORK/x_mu_J.png"; do
  [ -s "$f" ] || fail "no figure $f"
  [ "$(head -c 4 "$f" | tail -c 3)" = "PNG" ] || fail "$f is not a PNG"
done
[ "$(wc -l < "$WORK/x.csv")" -eq 4 ] || fail "CSV should have a header and 3 rows: $(cat "$WORK/x.csv")"
python3 - "$WORK/x.csv" "$WORK/x.json" <<'PY' || fail "CSV and JSON disagree"
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
doc = json.load(open(sys.argv[2]))
assert len(rows) == len(doc["rows"]) == 3, (len(rows), len(doc["rows"]))
def same(a, b):
    return (b is None and math.isnan(float(a))) or float(a) == b
for r, j in zip(rows, doc["rows"]):
    assert r["point"] == j["point"] and float(r["phi"]) == j["phi"], (r, j)
    for name in ["eta_r", "eta_n", "N1", "N2", "mu_m", "J", "pressure"]:
        assert same(r[name], j[name]["mean"]), (name, r[name], j[name])
        assert same(r[name + "_err"], j[name]["std_error"]), (name, r, j)
    assert r["flags"] == ",".join(j["flags"]), (r["flags"], j["flags"])
fit = doc["fits"][0]
assert fit["model"] == "maron-pierce" and fit["converged"], fit
assert fit["parameters"]["phi_J"]["value"] > 0.55 and fit["parameters"]["phi_J"]["std_error"] > 0
assert fit["fit_id"] is not None
print("CSV and JSON agree exactly; phi_J =", fit["parameters"]["phi_J"]["value"])
PY

# The fits are in the database, linked to the points they used (or not, and why).
[ "$(sqlite3 "$db" "SELECT count(*) FROM fits WHERE campaign = 'fc' AND model = 'maron-pierce'")" -eq 2 ] ||
  fail "both flow-curve calls should have recorded a fit"
[ "$(sqlite3 "$db" "SELECT count(*) FROM fit_points fp JOIN fits f ON f.id = fp.fit_id
     WHERE f.converged = 1 AND fp.used = 1")" -eq 3 ] || fail "the converged fit used 3 points"
[ "$(sqlite3 "$db" "SELECT count(*) FROM fit_points fp JOIN fits f ON f.id = fp.fit_id
     WHERE f.converged = 0 AND fp.used = 0 AND fp.reason LIKE 'flagged: no_plateau%'")" -eq 3 ] ||
  fail "the failed fit left the 3 flagged points out with the reason"

# Boyer: both laws fitted and recorded.
"$BIN" flow-curve --db "$db" --include-flagged --fit boyer --plot "$WORK/b.svg" > "$WORK/b.out" ||
  fail "flow-curve --fit boyer failed: $(cat "$WORK/b.out")"
grep -q "fit boyer-phi" "$WORK/b.out" && grep -q "fit boyer-mu" "$WORK/b.out" ||
  fail "boyer should report both laws: $(cat "$WORK/b.out")"
[ -s "$WORK/b_mu_J.svg" ] || fail "no mu_m(J) figure for boyer"

# series of one point, by hash and by prefix.
hash=$(sqlite3 "$db" "SELECT point_hash FROM results WHERE phi = 0.5")
"$BIN" series --db "$db" --point "$hash" --plot "$WORK/s.png" > "$WORK/s.out" ||
  fail "series failed: $(cat "$WORK/s.out")"
cat "$WORK/s.out"
grep -q "steady state from strain" "$WORK/s.out" || fail "series should print the cut"
[ "$(head -c 4 "$WORK/s.png" | tail -c 3)" = "PNG" ] || fail "series plot is not a PNG"
"$BIN" series --db "$db" --point "${hash:0:6}" > /dev/null || fail "a unique prefix should do"

# Bad input: exit 2, naming the option and the value; nothing recorded.
fits_before=$(sqlite3 "$db" "SELECT count(*) FROM fits")
expect_input_error --where "phi > 0; DELETE FROM runs" \
  "$BIN" flow-curve --db "$db" --where "phi > 0; DELETE FROM runs"
expect_input_error --where "1) OR (1" "$BIN" flow-curve --db "$db" --where "1) OR (1"
expect_input_error --where "no_such_column > 1" \
  "$BIN" flow-curve --db "$db" --where "no_such_column > 1"
expect_input_error --where "phi > 0 -- x" "$BIN" flow-curve --db "$db" --where "phi > 0 -- x"
expect_input_error --campaign nope "$BIN" flow-curve --db "$db" --campaign nope
expect_input_error --plot "$WORK/x.jpg" "$BIN" flow-curve --db "$db" --plot "$WORK/x.jpg"
expect_input_error --point 0123456789abcdef "$BIN" series --db "$db" --point 0123456789abcdef
expect_input_error --point "zz'" "$BIN" series --db "$db" --point "zz'"
[ "$(sqlite3 "$db" "SELECT count(*) FROM fits")" -eq "$fits_before" ] ||
  fail "a refused flow-curve must not record a fit"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs")" -eq 3 ] || fail "runs must be untouched"

# A condition that selects the points works.
"$BIN" flow-curve --db "$db" --where "phi >= 0.5" --include-flagged --json > "$WORK/w.json"
[ "$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["rows"]))' "$WORK/w.json")" -eq 2 ] ||
  fail "--where phi >= 0.5 should select 2 points"
echo "ok: flow-curve and series"
