# `array` whose sbatch fails (issue 14, finding 14): exit 1 with sbatch's message, and the
# main database is left as it was (not created here; unchanged when it exists). The
# campaign is added only after a held submission succeeded. A fake sbatch on PATH stands
# in for a scheduler that refuses the job.
source "$(dirname "$0")/lib.sh"

mkdir -p "$WORK/bin"
cat > "$WORK/bin/sbatch" <<'SH'
#!/bin/sh
echo "sbatch: error: Batch job submission failed: Invalid partition name specified" >&2
exit 1
SH
chmod +x "$WORK/bin/sbatch"
tiny_spec "$WORK/spec.json" refused "[0.40, 0.45]" 0.02
db="$WORK/main.db"

rc=0
PATH="$WORK/bin:$PATH" "$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" \
  > "$WORK/out" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc, expected 1: $(cat "$WORK/out")"
grep -q "Invalid partition name" "$WORK/out" || fail "sbatch's message not shown: $(cat "$WORK/out")"
[ ! -e "$db" ] || fail "a failed submission created $db: $(sqlite3 "$db" 'SELECT name FROM campaigns')"

tiny_spec "$WORK/other.json" other "[0.40]" 0.005
"$BIN" run "$WORK/other.json" --db "$db" --quiet > /dev/null || fail "run other"
before=$(db_fingerprint "$db")
rc=0
PATH="$WORK/bin:$PATH" "$BIN" array "$WORK/spec.json" --scheduler slurm --db "$db" \
  > "$WORK/out" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc on an existing database"
[ "$(db_fingerprint "$db")" = "$before" ] || fail "a failed submission changed the database"
echo "PASS: a failed sbatch stores nothing"
