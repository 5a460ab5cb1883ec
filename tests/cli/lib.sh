# Shared helpers of the end-to-end tests. Each test is run by CTest as
#   bash tests/cli/test_X.sh <path of rheo-campaign> <source dir>
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d /tmp/rheo-cli-test.XXXXXX)
trap 'rm -rf "$WORK"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# A tiny campaign (N = 200, a few thousand steps per point) for tests of the plumbing.
# $1 = file, $2 = name, $3 = JSON list of phi values, $4 = strain (default 0.02)
tiny_spec() {
  cat > "$1" <<JSON
{
  "name": "$2",
  "base": {"a_over_L": 0.068, "stiffness_number": 1e-4, "stokes_number": 0.05,
           "mu": 0.1, "phi": 0.5, "strain": ${4:-0.02}, "seed": 4242},
  "sweep": {"phi": $3}
}
JSON
}

# Runs a command expecting exit status 2 and a message naming $1 (field) and $2 (value).
expect_input_error() {
  local field=$1 value=$2; shift 2
  local out rc=0
  out=$("$@" 2>&1) || rc=$?
  [ "$rc" -eq 2 ] || fail "expected exit 2, got $rc from: $* -> $out"
  grep -qF -- "$field" <<<"$out" || fail "message does not name field '$field': $out"
  grep -qF -- "$value" <<<"$out" || fail "message does not name value '$value': $out"
  echo "ok: $field = $value -> $(head -n1 <<<"$out")"
}

db_fingerprint() { sqlite3 "$1" .dump | sha256sum | cut -d' ' -f1; }

# Starts the single-node Slurm of scripts/slurm-local unless it is running already, and
# stops it when the test exits if the test started it. Exits 0 with "SKIP" only when Slurm
# cannot be installed on this machine.
use_local_slurm() {
  local slurm="$SRC/scripts/slurm-local" was_running=0
  export RHEO_SLURM_DIR=${RHEO_SLURM_DIR:-/tmp/rheo-slurm}
  [ -f "$RHEO_SLURM_DIR/slurmctld.pid" ] &&
    kill -0 "$(cat "$RHEO_SLURM_DIR/slurmctld.pid")" 2>/dev/null && was_running=1
  if ! "$slurm" start > "$WORK/slurm-start.out" 2>&1; then
    if ! command -v slurmctld >/dev/null; then
      echo "SKIP: Slurm could not be installed here: $(tail -n 3 "$WORK/slurm-start.out")"
      exit 0
    fi
    fail "scripts/slurm-local start failed: $(cat "$WORK/slurm-start.out")"
  fi
  [ "$was_running" = 1 ] || trap '"$SRC/scripts/slurm-local" stop >/dev/null 2>&1 || true; rm -rf "$WORK"' EXIT
  eval "$("$slurm" env)"
}

# Waits (up to 2 minutes) until the first point folder under $1 has a shear log with $2
# thermo rows; sets point_dir to it. $3: files (a glob) to show when it does not happen.
wait_for_thermo_rows() {
  local runs=$1 want=$2 rows=0
  point_dir=
  for _ in $(seq 1 1200); do
    point_dir=$(ls -d "$runs"/*/ 2>/dev/null | head -n1 || true)
    if [ -n "$point_dir" ] && [ -f "$point_dir/run.log" ]; then
      rows=$(awk '$1 ~ /^[0-9]+$/ && NF >= 10' "$point_dir/run.log" | wc -l)
      [ "$rows" -ge "$want" ] && return 0
    fi
    sleep 0.1
  done
  # shellcheck disable=SC2086  # $3 is a glob, expanded now
  fail "the shear run did not reach $want thermo rows: $(cat ${3:-/dev/null} 2>/dev/null)"
}

# Waits (up to 2 minutes) until file $2 has a line matching regex $3, then 1 s more, then
# kills process $1 without warning and waits for it (it must still be running).
kill_after_line() {
  local pid=$1 file=$2 pattern=$3
  for _ in $(seq 1 600); do
    if grep -q "$pattern" "$file" 2>/dev/null; then
      sleep 1; break
    fi
    sleep 0.2
  done
  kill -9 "$pid" || fail "the run ended before it was killed (make its points longer)"
  wait "$pid" 2>/dev/null || true
  sleep 0.5
}

# Waits (up to 90 s) until the first point folder under $2 holds two restart files, then
# kills process $1 without warning and waits for it; sets dir to that point folder.
kill_after_two_restart_files() {
  local pid=$1 runs=$2
  dir=
  for _ in $(seq 1 900); do
    dir=$(ls -d "$runs"/*/ 2>/dev/null | head -n1 || true)
    [ -n "$dir" ] && [ "$(ls "$dir" | grep -c '^restart\.[0-9]' || true)" -ge 2 ] && break
    sleep 0.1
  done
  [ "$(ls "$dir" | grep -c '^restart\.[0-9]')" -ge 2 ] || fail "no restart files: $(ls "$dir")"
  sleep 0.3
  kill -9 "$pid"
  wait "$pid" 2>/dev/null || true
  sleep 0.5
}

# The done eta_r of database $1 equals that of $2 (an uninterrupted run of the same point)
# within 1e-5 relative (or $4): the one-step perturbation of a resume
# (test_restart_resume.sh). $3 names the first run in the message.
expect_resumed_eta_r() {
  local a b tolerance=${4:-1e-5}
  a=$(sqlite3 "$1" "SELECT printf('%.17g', eta_r) FROM results WHERE status = 'done'")
  b=$(sqlite3 "$2" "SELECT printf('%.17g', eta_r) FROM results WHERE status = 'done'")
  awk -v a="$a" -v b="$b" -v what="$3" -v t="$tolerance" 'BEGIN { d = (a - b) / b
    if (d < 0) d = -d
    printf "eta_r %s %s, uninterrupted %s, relative difference %.2g\n", what, a, b, d
    exit !(d <= t) }' || fail "eta_r $3 differs from the uninterrupted run's"
}
