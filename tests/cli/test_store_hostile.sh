# The store under the conditions of issue 14: 8 `run --task i --of 8` creating one new
# store at once; --db a device or a FIFO; unsafe or endless SQL in query and flow-curve
# --where; a garbage task database under status and merge; a store on a read-only mount.
source "$(dirname "$0")/lib.sh"

# ---- 8 tasks at once on one new store: every point done exactly once ----------------
db="$WORK/shared.db"
tiny_spec "$WORK/spec.json" shared8 "[0.40, 0.41, 0.42, 0.43, 0.44, 0.45, 0.46, 0.47]" 0.01
pids=()
for i in 0 1 2 3 4 5 6 7; do
  "$BIN" run "$WORK/spec.json" --db "$db" --task "$i" --of 8 --quiet > "$WORK/task$i.out" 2>&1 &
  pids+=($!)
done
for i in 0 1 2 3 4 5 6 7; do wait "${pids[$i]}" || fail "task $i: $(cat "$WORK/task$i.out")"; done
[ "$(sqlite3 "$db" "SELECT count(*) FROM campaigns")" -eq 1 ] || fail "campaigns"
[ "$(sqlite3 "$db" "SELECT count(*) FROM points")" -eq 8 ] || fail "expected 8 points"
[ "$(sqlite3 "$db" "SELECT count(*) FROM campaign_points")" -eq 8 ] || fail "campaign links"
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs")" -eq 8 ] ||
  fail "expected 8 runs: $(sqlite3 "$db" "SELECT point_hash, status, error FROM runs")"
[ "$(sqlite3 "$db" "SELECT count(DISTINCT point_hash) FROM runs WHERE status = 'done'")" -eq 8 ] ||
  fail "not 8 distinct done points"
echo "ok: 8 concurrent tasks on a new store, 8 points done once each"

# ---- --db that is not a regular file ------------------------------------------------
journal_before=no; [ -e /dev/null-journal ] && journal_before=yes
expect_input_error --db /dev/null "$BIN" run "$WORK/spec.json" --db /dev/null
expect_input_error --db /dev/null "$BIN" status --db /dev/null
expect_input_error --db /dev/null "$BIN" query --db /dev/null --sql "SELECT 1"
[ "$journal_before" = yes ] || [ ! -e /dev/null-journal ] || fail "/dev/null-journal created"
mkfifo "$WORK/fifo.db"
# A FIFO with no writer: opening it would block; `timeout` turns a hang into exit 124.
expect_input_error --db "$WORK/fifo.db" timeout 20 "$BIN" status --db "$WORK/fifo.db"
expect_input_error --db "$WORK/fifo.db" timeout 20 "$BIN" query --db "$WORK/fifo.db" --sql "SELECT 1"
expect_input_error --db "$WORK/fifo.db" timeout 20 "$BIN" run "$WORK/spec.json" --db "$WORK/fifo.db"

# ---- unsafe or endless SQL -----------------------------------------------------------
expect_input_error --sql fts3_tokenizer "$BIN" query --db "$db" --sql "SELECT fts3_tokenizer('simple')"
expect_input_error --where fts3_tokenizer \
  "$BIN" flow-curve --db "$db" --where "fts3_tokenizer('simple') IS NOT NULL"
expect_input_error --sql zeroblob "$BIN" query --db "$db" --sql "SELECT length(zeroblob(1e9))"
out=$("$BIN" query --db "$db" --sql "SELECT count(*) AS n FROM results WHERE status = 'done'") ||
  fail "an ordinary query failed: $out"
grep -qE "^ *8 *$" <<<"$out" || fail "ordinary query: $out"

# ---- a garbage task database: status and merge report it and go on ------------------
tdb="$WORK/tasks.db"
tiny_spec "$WORK/spec2.json" tasks2 "[0.40, 0.42]" 0.01
for i in 0 1; do
  "$BIN" run "$WORK/spec2.json" --db "$tdb" --task-store --task "$i" --of 2 --quiet \
    > "$WORK/t$i.out" 2>&1 || fail "task $i: $(cat "$WORK/t$i.out")"
done
echo garbage > "$tdb.tasks/task-7.db"
rc=0; "$BIN" status --db "$tdb" > "$WORK/status.out" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "status with a garbage task database: exit $rc: $(cat "$WORK/status.out")"
grep -qE "^tasks2 +2 +0 +0 +0 +2 +0" "$WORK/status.out" || fail "status table: $(cat "$WORK/status.out")"
grep -q "unreadable task databases" "$WORK/status.out" || fail "no unreadable section"
grep -q "task-7.db: .*not a database" "$WORK/status.out" || fail "task 7 not named: $(cat "$WORK/status.out")"
rc=0; "$BIN" merge --db "$tdb" > "$WORK/merge.out" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "merge with a garbage task database: exit $rc: $(cat "$WORK/merge.out")"
grep -q "task-7.db: not merged: .*not a database" "$WORK/merge.out" || fail "merge: $(cat "$WORK/merge.out")"
[ "$(sqlite3 "$tdb" "SELECT count(DISTINCT point_hash) FROM runs WHERE status = 'done'")" -eq 2 ] ||
  fail "merge did not merge the readable task databases: $(cat "$WORK/merge.out")"
echo "ok: a garbage task database is reported by status and merge, the others are read"

# ---- a read-only file: run exits 2 naming --db; the readers work ----------------------
# chattr +i: refused to root as well (a chmod is not), where the file system supports it.
imm="$WORK/immutable.db"
cp "$db" "$imm"
if chattr +i "$imm" 2>/dev/null; then
  trap 'chattr -i "$imm" 2>/dev/null; rm -rf "$WORK"' EXIT
  rc=0; out=$("$BIN" run "$WORK/spec.json" --db "$imm" 2>&1) || rc=$?
  [ "$rc" -eq 2 ] || fail "run on an immutable file: exit $rc: $out"
  grep -q -- "--db = $imm: the file cannot be written" <<<"$out" || fail "run: $out"
  "$BIN" status --db "$imm" > /dev/null 2>&1 || fail "status on an immutable file"
  chattr -i "$imm"
  echo "ok: run on a read-only file exits 2: $out"
else
  echo "SKIP: chattr +i is not supported here: the read-only file case is not tested"
fi

# ---- a store on read-only media ------------------------------------------------------
# Root passes permission bits, so a chmod proves nothing for root: a read-only bind mount
# in a private mount namespace (unshare -m) does. Without one (not root), chmod does.
ro="$WORK/ro"; mkdir "$ro"
cp "$db" "$ro/store.db"
hash=$(sqlite3 "$ro/store.db" "SELECT point_hash FROM points LIMIT 1")
[ ! -e "$ro/store.db-shm" ] || fail "a -shm came with the copy"
cat > "$WORK/readonly.sh" <<SH
set -u
fail() { echo "FAIL: \$*" >&2; exit 1; }
touch "$ro/probe" 2>/dev/null && fail "the directory is writable: the test would prove nothing"
out=\$("$BIN" status --db "$ro/store.db" 2>&1) || fail "status on read-only media: \$out"
grep -qE "^shared8 +8 +0 +0 +0 +8 +0" <<<"\$out" || fail "status: \$out"
grep -q "opened as immutable" <<<"\$out" || fail "status does not say it opened immutable: \$out"
out=\$("$BIN" query --db "$ro/store.db" --sql "SELECT count(*) FROM results" 2>&1) ||
  fail "query on read-only media: \$out"
out=\$("$BIN" series --db "$ro/store.db" --point "$hash" 2>&1) || fail "series on read-only media: \$out"
out=\$("$BIN" flow-curve --db "$ro/store.db" 2>&1) || fail "flow-curve on read-only media: \$out"
grep -q "fit not recorded" <<<"\$out" || fail "flow-curve does not say the fit was not recorded: \$out"
rc=0; out=\$("$BIN" run "$WORK/spec.json" --db "$ro/store.db" 2>&1) || rc=\$?
[ "\$rc" -eq 2 ] || fail "run on read-only media: exit \$rc: \$out"
grep -q -- "--db = $ro/store.db: .*Read-only file system" <<<"\$out" ||
  fail "run does not name --db and the reason: \$out"
echo "ok: status, query, series and flow-curve read a read-only store; run exits 2 (\$(head -n1 <<<"\$out"))"
SH
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
  unshare -m bash -c "mount --bind '$ro' '$ro' && mount -o remount,bind,ro '$ro' &&
                      bash '$WORK/readonly.sh'" || fail "read-only mount checks"
elif [ "$(id -u)" -ne 0 ]; then
  chmod a-w "$ro" "$ro/store.db"
  bash "$WORK/readonly.sh" || { chmod u+w "$ro"; fail "read-only directory checks"; }
  chmod u+w "$ro"
else
  echo "SKIP: read-only media: root without unshare -m / mount; not tested here"
fi
echo "PASS: store hostile cases"
