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
