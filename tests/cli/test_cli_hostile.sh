# The command line against careless and hostile arguments (issue 14, findings 8 and 14):
# an unwritable --plot is refused before the fit is recorded; messages keep control bytes
# out of the terminal and stay short; an unknown command is named; --jobs is bounded by
# the cores; render --out naming a file is refused. Each case exits 2 naming its option,
# and the database is unchanged.
source "$(dirname "$0")/lib.sh"

db="$WORK/store.db"
tiny_spec "$WORK/spec.json" hostile "[0.45]" 0.005
"$BIN" run "$WORK/spec.json" --db "$db" --quiet > /dev/null || fail "the tiny spec did not run"
before=$(db_fingerprint "$db")

# 8. /proc/1 is a folder nobody may create files in (root neither): the plot cannot be
# written, so nothing is fitted or recorded.
expect_input_error --plot /proc/1/curve.png \
  "$BIN" flow-curve --db "$db" --include-flagged --plot /proc/1/curve.png
expect_input_error --csv /proc/1/curve.csv "$BIN" flow-curve --db "$db" --csv /proc/1/curve.csv
expect_input_error --plot /dev/null "$BIN" series --db "$db" --point 0 --plot /dev/null
[ "$(db_fingerprint "$db")" = "$before" ] || fail "a refused flow-curve changed the database"

# 14. A newline and an ESC byte in a path are shown escaped, on one line.
out=$("$BIN" status --db "$WORK/a"$'\n'"b"$'\e'"[31m.db" 2>&1) && fail "status on a bad path exited 0"
[ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "message not on one line: $out"
grep -q $'\e' <<<"$out" && fail "ESC byte reached the terminal: $out"
grep -qF 'a\nb\x1b[31m.db' <<<"$out" || fail "path not shown escaped: $out"
echo "ok: control bytes in a path are escaped: $out"

# A range error is short and names the option.
rc=0; out=$("$BIN" run "$WORK/spec.json" --db "$db" --jobs -3 2>&1) || rc=$?
[ "$rc" -eq 2 ] && [ "${#out}" -lt 200 ] && grep -q -- "--jobs" <<<"$out" ||
  fail "--jobs -3: exit $rc, ${#out} characters: $out"
rc=0; out=$("$BIN" run "$WORK/spec.json" --db "$db" --restart-every nan 2>&1) || rc=$?
[ "$rc" -eq 2 ] && grep -q -- "--restart-every" <<<"$out" || fail "--restart-every nan: $rc $out"
echo "ok: range errors are short"

# An unknown command is named, with the nearest one.
expect_input_error "unknown command 'rnu'" "did you mean 'run'" "$BIN" rnu "$WORK/spec.json"

# Query cells with ESC are escaped in the table.
out=$("$BIN" query --db "$db" --sql "SELECT char(27) || '[2J' AS e, 'a' || char(10) || 'b' AS n")
grep -q $'\e' <<<"$out" && fail "query table passed an ESC byte: $(od -c <<<"$out" | head)"
grep -qF '\x1b[2J' <<<"$out" && grep -qF 'a\nb' <<<"$out" || fail "query cells not escaped: $out"
echo "ok: query table escapes control bytes"

# render --out naming a file.
touch "$WORK/file"
expect_input_error --out "$WORK/file" "$BIN" render "$WORK/spec.json" --out "$WORK/file"

[ "$(db_fingerprint "$db")" = "$before" ] || fail "the database changed"

# --jobs beyond the cores: a warning, and the run goes on (the point is done already).
out=$("$BIN" run "$WORK/spec.json" --db "$db" --jobs 100000 2>&1) || fail "--jobs 100000: $out"
grep -q "warning: --jobs 100000 .* exceed the [0-9]* core" <<<"$out" || fail "no warning: $out"
echo "ok: --jobs 100000 bounded: $(grep warning <<<"$out")"

echo "PASS: hostile command lines refused"
