# Hard cases of the numerics (docs/numerics.md, "Hard cases"): each asserts its outcome
# (no NaN, bounded overlap, a clear status or error). Runs are short (strain 0.02-2,
# N ~ 60-260) so the whole script takes a few minutes on 2 cores.
source "$(dirname "$0")/lib.sh"

# $1 = file, $2 = name, $3 = extra base keys (JSON members, with a leading comma); the
# defaults phi = 0.5, strain = 0.02, mu = 0.1, a/L = 0.068, seed 4242 apply to keys not given there.
spec() {
  local base='"stiffness_number": 1e-4, "stokes_number": 0.05'
  grep -q '"seed"' <<<"$3" || base+=', "seed": 4242'
  grep -q '"phi"' <<<"$3" || base+=', "phi": 0.5'
  grep -q '"strain"' <<<"$3" || base+=', "strain": 0.02'
  grep -q '"mu"' <<<"$3" || base+=', "mu": 0.1'
  grep -q '"a_over_L"' <<<"$3" || base+=', "a_over_L": 0.068'
  cat > "$1" <<JSON
{"name": "$2", "base": {$base $3}}
JSON
}
# status, eta_r and max creation overlap of the only point of a database
row() { sqlite3 "$1" "SELECT r.status || ' ' || IFNULL(r.eta_r, 'null') || ' ' ||
  IFNULL(json_extract(pr.analysis_json, '\$.creation.max_overlap'), 'null') || ' ' ||
  IFNULL(r.error, '') FROM results r LEFT JOIN point_results pr ON pr.run_id = r.run_id"; }
expect_done() {  # $1 db, $2 label: done, eta_r finite and > 0, overlap <= 0.01 a
  local r; r=$(row "$1")
  read -r status eta overlap _ <<<"$r"
  [ "$status" = done ] || fail "$2: status is not done: $r"
  awk -v e="$eta" 'BEGIN { exit !(e == e + 0 && e > 0 && e < 1e7) }' || fail "$2: eta_r $eta"
  awk -v o="$overlap" 'BEGIN { exit !(o <= 0.01) }' || fail "$2: overlap $overlap > 0.01 a"
  echo "ok: $2 -> done, eta_r = $eta, creation max overlap = $overlap a"
}
case_run() {  # $1 name, $2 extra keys, $3 expected exit status
  spec "$WORK/$1.json" "$1" "$2"
  local rc=0
  "$BIN" run "$WORK/$1.json" --db "$WORK/$1.db" --quiet >"$WORK/$1.out" 2>&1 || rc=$?
  [ "$rc" -eq "$3" ] || { cat "$WORK/$1.out"; fail "$1: exit $rc, expected $3"; }
}

# Creation near random close packing (size ratio 1.4): compressed from phi = 0.3.
case_run phi062 ', "phi": 0.62' 0 && expect_done "$WORK/phi062.db" "phi = 0.62 creation"
case_run phi064 ', "phi": 0.64' 0 && expect_done "$WORK/phi064.db" "phi = 0.64 creation"
# phi = 0.60 sheared for 2 strain units: done means the runner's instability check (no
# negative-stress excursions, finite and bounded stress) passed on the whole series.
case_run phi060 ', "phi": 0.60, "strain": 2' 0 && expect_done "$WORK/phi060.db" "phi = 0.60 shear"
# Size ratio 4 (a bigger box so the large spheres fit: N = 58).
case_run ratio4 ', "size_ratio": 4, "a_over_L": 0.04, "phi": 0.45' 0 &&
  expect_done "$WORK/ratio4.db" "size ratio 4"
# Frictionless and very frictional contacts.
case_run mu0 ', "mu": 0' 0 && expect_done "$WORK/mu0.db" "mu = 0"
case_run mu10 ', "mu": 10' 0 && expect_done "$WORK/mu10.db" "mu = 10"
# A gap floor 100x below the seed's: the automatic timestep follows h_min.
case_run hmin ', "h_min": 1e-5, "strain": 0.002' 0 && expect_done "$WORK/hmin.db" "h_min = 1e-5"
dt_hmin=$(sqlite3 "$WORK/hmin.db" "SELECT timestep FROM results")
# X_A ~ 1/h_min: about 100x below the 1.32e-3 of h_min = 1e-3 (docs/numerics.md); 50x at least.
awk -v d="$dt_hmin" 'BEGIN { exit !(d < 1.32e-3 / 50) }' || fail "h_min = 1e-5: timestep $dt_hmin not scaled"
# A start with overlapping particles: random insertion at phi = 0.55 overlaps many pairs;
# creation must relax them below the bound (checked by expect_done).
case_run overlap ', "phi": 0.55, "seed": 99' 0 && expect_done "$WORK/overlap.db" "overlapping start"
grep -q '"max_overlap"' "$WORK"/overlap.runs/*/creation.json || fail "no creation record"

# An explicit timestep at 2x the stability limit (1.77e-3 here): refused, naming the field
# and the limit...
spec "$WORK/dt2x.json" dt2x ', "phi": 0.55, "strain": 0.5, "timestep": 0.00353'
expect_input_error base.timestep "stability limit 0.00177" "$BIN" run "$WORK/dt2x.json" --db "$WORK/dt2x.db"
[ ! -e "$WORK/dt2x.db" ] || fail "a refused spec created a database"
# ... and with allow_unstable, run, detected as unstable and marked failed.
case_run dt2xallowed ', "phi": 0.55, "strain": 0.5, "timestep": 0.00353, "allow_unstable": true' 1
r=$(row "$WORK/dt2xallowed.db")
grep -q "^failed .*numerically unstable" <<<"$r" || fail "unstable run not marked failed: $r"
echo "ok: dt = 2 x limit with allow_unstable -> ${r:0:140}"

# Beyond jamming (phi = 0.70): creation cannot reach the overlap bound; the point fails
# with the measured overlap, nothing is stored as a result.
case_run jam ', "phi": 0.70, "strain": 0.01' 1
r=$(row "$WORK/jam.db")
grep -q "^failed .*packing creation failed: max overlap .* above the bound 0.01 a" <<<"$r" ||
  fail "phi = 0.70: creation not failed with the overlap: $r"
echo "ok: phi = 0.70 -> ${r:0:140}"

# Fewer than 20 particles: refused.
spec "$WORK/few.json" few ', "a_over_L": 0.15'
expect_input_error base.a_over_L "the box holds only 18 particles" "$BIN" run "$WORK/few.json" --db "$WORK/few.db"
echo "hard cases: all passed"
