# Bad input: a clear message naming the field and value, exit 2, the database untouched.
source "$(dirname "$0")/lib.sh"

db="$WORK/store.db"
tiny_spec "$WORK/good.json" good "[0.45]" 0.005
"$BIN" run "$WORK/good.json" --db "$db" --quiet >/dev/null || fail "the good spec did not run"
before=$(db_fingerprint "$db")

bad() {  # $1 = name, $2 = python expression editing spec s
  python3 - "$WORK/good.json" "$WORK/$1.json" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
  echo "$WORK/$1.json"
}

expect_input_error stoke_number "did you mean 'stokes_number'" \
  "$BIN" run "$(bad unknown 's["base"]["stoke_number"] = 0.1')" --db "$db"
expect_input_error mu missing "$BIN" run "$(bad missing 'del s["base"]["mu"]')" --db "$db"
expect_input_error base.phi half "$BIN" run "$(bad type 's["base"]["phi"] = "half"')" --db "$db"
expect_input_error phi 0.74 "$BIN" run "$(bad phi_high 's["sweep"]["phi"] = [0.5, 0.74]')" --db "$db"
expect_input_error phi 0 "$BIN" run "$(bad phi_zero 's["sweep"]["phi"] = [0]')" --db "$db"
expect_input_error base.mu -0.1 "$BIN" run "$(bad mu 's["base"]["mu"] = -0.1')" --db "$db"
expect_input_error base.strain 0 "$BIN" run "$(bad strain 's["base"]["strain"] = 0')" --db "$db"
expect_input_error base.timestep -1e-05 \
  "$BIN" run "$(bad dt 's["base"]["timestep"] = -1e-5')" --db "$db"
expect_input_error base.creation_timestep 0.01 \
  "$BIN" run "$(bad create_dt 's["base"]["creation_timestep"] = 0.01')" --db "$db"
expect_input_error base.creation_time 0 \
  "$BIN" run "$(bad create_time 's["base"]["creation_time"] = 0')" --db "$db"
expect_input_error base.creation_time 10000000 \
  "$BIN" run "$(bad create_long 's["base"]["creation_time"] = 1e7')" --db "$db"
expect_input_error base.size_ratio 0.9 \
  "$BIN" run "$(bad ratio 's["base"]["size_ratio"] = 0.9')" --db "$db"
expect_input_error h_min 0.05 \
  "$BIN" run "$(bad gaps 's["base"]["h_min"] = 0.05; s["base"]["h_cut"] = 0.05')" --db "$db"
expect_input_error a_over_L 0.4 "$BIN" run "$(bad small 's["base"]["a_over_L"] = 0.4')" --db "$db"
expect_input_error sweep.phi "[]" "$BIN" run "$(bad empty 's["sweep"]["phi"] = []')" --db "$db"

printf '{\n  "name": "broken",\n  "base": {"phi": 0.5,,}\n}\n' > "$WORK/malformed.json"
expect_input_error spec "line 3, column" "$BIN" run "$WORK/malformed.json" --db "$db"
expect_input_error spec "$WORK/nope.json" "$BIN" run "$WORK/nope.json" --db "$db"
expect_input_error --db "$WORK/missing/dir/x.db" \
  "$BIN" run "$WORK/good.json" --db "$WORK/missing/dir/x.db"
expect_input_error --sql "DELETE FROM runs" "$BIN" query --db "$db" --sql "DELETE FROM runs"
expect_input_error --sql "DROP" "$BIN" query --db "$db" --sql "DROP TABLE points"

[ "$(db_fingerprint "$db")" = "$before" ] || fail "the database changed"
[ ! -e "$WORK/missing" ] || fail "a missing directory was created"
echo "all bad inputs refused; database unchanged"
