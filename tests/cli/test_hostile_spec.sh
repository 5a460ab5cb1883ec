# Hostile specs through the CLI (issue 14): deep nesting, special files, oversized files, a
# byte order mark, long names, extreme numbers, --restart-every, and fixed-seed mutants of
# the shipped campaigns. Every one exits 0 or 2, never crashes or hangs.
source "$(dirname "$0")/lib.sh"

# At most 2 GB of memory and 30 s per command: /dev/zero read until memory ran out, and a
# FIFO without a writer blocked forever.
bounded() { bash -c 'ulimit -v 2000000; exec timeout 30 "$@"' _ "$@"; }

# Deep nesting (10^5 levels crashed with SIGSEGV): the spec itself, under base, under an
# unknown key.
python3 - "$WORK" <<'PY'
import sys
deep = "[" * 100000 + "]" * 100000
for name, text in [("top", deep), ("base", '{"name": "t", "base": %s}' % deep),
                   ("unknown", '{"name": "t", "nonsense": %s}' % deep)]:
    open(f"{sys.argv[1]}/deep_{name}.json", "w").write(text)
PY
for name in top base unknown; do
  expect_input_error spec "nested more than 32 levels" \
    bounded "$BIN" render "$WORK/deep_$name.json" --out "$WORK/out"
  expect_input_error spec "nested more than 32 levels" \
    bounded "$BIN" run "$WORK/deep_$name.json" --db "$WORK/deep.db"
done

# Special files: regular files only.
mkfifo "$WORK/fifo.json"
for path in /dev/zero /dev/urandom "$WORK/fifo.json"; do
  expect_input_error spec "not a regular file" bounded "$BIN" render "$path" --out "$WORK/out"
  expect_input_error spec "not a regular file" bounded "$BIN" run "$path" --db "$WORK/s.db"
done
expect_input_error spec "cannot be read" bounded "$BIN" render /proc/self/mem --out "$WORK/out"

# 16 MiB at most.
tiny_spec "$WORK/big.json" big "[0.45]"
truncate -s $((16 * 1024 * 1024 + 1)) "$WORK/big.json"
sed -i 's/\x0/ /g' "$WORK/big.json"
expect_input_error spec "more than the limit of 16 MiB" "$BIN" render "$WORK/big.json" --out "$WORK/out"
[ ! -e "$WORK/deep.db" ] && [ ! -e "$WORK/s.db" ] || fail "a database was created"

# Names: at most 100 characters.
long=$(printf 'n%.0s' $(seq 101))
tiny_spec "$WORK/long.json" "$long" "[0.45]"
expect_input_error name "more than 100" "$BIN" render "$WORK/long.json" --out "$WORK/out"
tiny_spec "$WORK/long100.json" "${long:1}" "[0.45]"
"$BIN" render "$WORK/long100.json" --out "$WORK/out100" >/dev/null || fail "a 100-character name"

# Extremes that blamed the wrong field or rendered `run 0` (issue 14, finding 10).
extreme() {  # $1 = key, $2 = value
  python3 - "$WORK/good.json" "$WORK/x_$1.json" "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["base"][sys.argv[3]] = float(sys.argv[4])
json.dump(s, open(sys.argv[2], "w"))
PY
  echo "$WORK/x_$1.json"
}
tiny_spec "$WORK/good.json" good "[0.45]" 0.005
for case in h_min=1e-320 stokes_number=1e-320 creation_time=1e-320 stiffness_number=1e300 \
            h_cut=1e300; do
  key=${case%=*}
  expect_input_error "base.$key =" "" "$BIN" render "$(extreme "$key" "${case#*=}")" --out "$WORK/out"
done

# --restart-every: finite, >= 0, <= 1e6 (1e300 overflowed, nan passed; CLI11 refuses inf).
for value in 1e300 nan 1e7 inf; do
  expect_input_error --restart-every "" \
    "$BIN" run "$WORK/good.json" --db "$WORK/r.db" --restart-every "$value"
done
[ ! -e "$WORK/r.db" ] || fail "a database was created for a bad --restart-every"

# A byte order mark: the spec runs, and spec_json is the JSON text (json_extract works).
printf '\xef\xbb\xbf' > "$WORK/bom.json"
tiny_spec "$WORK/bom_body.json" bom "[0.45]" 0.005
cat "$WORK/bom_body.json" >> "$WORK/bom.json"
"$BIN" run "$WORK/bom.json" --db "$WORK/bom.db" --quiet >/dev/null || fail "the BOM spec did not run"
first=$(sqlite3 "$WORK/bom.db" "SELECT hex(substr(spec_json, 1, 1)) FROM campaigns")
[ "$first" = "7B" ] || fail "spec_json starts with 0x$first, not '{'"
name=$(sqlite3 "$WORK/bom.db" "SELECT json_extract(spec_json, '$.name') FROM campaigns")
[ "$name" = bom ] || fail "json_extract(spec_json, '$.name') = '$name'"
echo "ok: BOM dropped, spec_json starts with '{'"

# Mutants of the shipped campaigns (fixed seed): exit 0 or 2 only, within the time limit.
python3 - "$SRC" "$WORK" <<'PY'
import random, sys
src, work = sys.argv[1], sys.argv[2]
specs = [open(f"{src}/campaigns/{n}.json", "rb").read() for n in ("seed", "demo")]
extremes = [b"1e-320", b"1e300", b"1.7976931348623157e308", b"1e400", b"-0", b"nan",
            b"2147483648", b"5e-324"]
rnd = random.Random(14)
for i in range(40):
    t = bytearray(specs[i % 2])
    for _ in range(rnd.randint(1, 3)):
        at = rnd.randrange(len(t) + 1)
        op = rnd.randrange(6)
        if op == 0 and t: t[rnd.randrange(len(t))] = rnd.randrange(256)
        elif op == 1: del t[at:at + rnd.randint(1, 20)]
        elif op == 2: t[at:at] = bytes([rnd.choice(b'[]{}",:0123456789e.-')]) * rnd.randint(1, 4)
        elif op == 3: t[at:at] = t[at:at + rnd.randint(1, 60)]
        elif op == 4:
            digits = [k for k in range(1, len(t)) if 48 <= t[k] <= 57 and t[k - 1] in b" :[,"]
            if digits:
                k = rnd.choice(digits); e = k
                while e < len(t) and t[e] in b"0123456789.eE+-": e += 1
                t[k:e] = rnd.choice(extremes)
        else: t[at:at] = b"[" * 100000
    open(f"{work}/mutant{i}.json", "wb").write(bytes(t))
PY
counts=""
for i in $(seq 0 39); do
  rc=0
  bounded "$BIN" render "$WORK/mutant$i.json" --out "$WORK/mutants/$i" >/dev/null 2>"$WORK/err" || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 2 ] || fail "mutant $i: exit $rc: $(head -c 300 "$WORK/err")"
  counts+=" $rc"
done
echo "ok: 40 mutants, exit statuses:$counts"
echo "all hostile specs refused with exit 2 or rendered"
