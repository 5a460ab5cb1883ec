# MPI: serial, domain mode (`run --ranks-per-point 2`: each point's worker under
# `mpirun -np 2`) and ensemble mode (`mpirun -np 2 rheo-campaign run`: rank 0 orchestrates
# 2 one-rank points at once, docs/scaling.md) on the same 2 points and seed.
#
# Tolerances. Ensemble mode runs each point in exactly the serial worker: eta_r must be
# bitwise equal. Domain decomposition changes the order of the force and stress sums
# (~1e-16 relative per step, see test_bmpoly_mpi.sh: 1e-9 after 5 steps); the dense,
# frictional packing is chaotic, so over the ~10^4 steps of creation and shear that
# round-off grows until the two trajectories are different samples of the same flow. The
# domain-mode eta_r must therefore agree with serial within the statistical error:
# |d eta_r| <= 4 sqrt(err_serial^2 + err_domain^2) (we measured 0.3 % and 3 %, i.e. 0.05
# and 0.36 combined standard errors).
source "$(dirname "$0")/lib.sh"

mpirun=(mpirun --allow-run-as-root --oversubscribe)
tiny_spec "$WORK/spec.json" mpi "[0.42, 0.44]" 0.02
BIN=$(readlink -f "$BIN")
cd "$WORK"
"$BIN" run spec.json --db serial.db --quiet > serial.out 2>&1 || fail "serial: $(cat serial.out)"
"$BIN" run spec.json --db domain.db --ranks-per-point 2 --quiet > domain.out 2>&1 ||
  fail "domain: $(cat domain.out)"
"${mpirun[@]}" -np 2 "$BIN" run spec.json --db ensemble.db --quiet > ensemble.out 2>&1 ||
  fail "ensemble: $(cat ensemble.out)"
grep -q "ensemble mode: 2 ranks, 1 ranks per point: 2 points at once" ensemble.out ||
  fail "not in ensemble mode: $(cat ensemble.out)"
[ "$(grep -l "on 2 procs" domain.runs/*/run.log | wc -l)" -eq 2 ] || fail "domain runs not on 2 ranks"
[ "$(grep -l "on 1 procs" ensemble.runs/*/run.log | wc -l)" -eq 2 ] || fail "ensemble runs not on 1 rank"
q="SELECT point_hash, printf('%.17g', eta_r), eta_r_err FROM results ORDER BY point_hash"
sqlite3 serial.db "$q" > serial.txt
sqlite3 ensemble.db "$q" > ensemble.txt
sqlite3 domain.db "$q" > domain.txt
[ "$(wc -l < serial.txt)" -eq 2 ] || fail "serial results: $(cat serial.txt)"
cut -d'|' -f1,2 serial.txt > a; cut -d'|' -f1,2 ensemble.txt > b
cmp -s a b || fail "ensemble eta_r differs from serial: $(paste -d' ' a b)"
echo "ensemble = serial bitwise: $(tr '\n' ' ' < a)"
paste -d'|' serial.txt domain.txt | awk -F'|' '
  { if ($1 != $4) { print "FAIL: points differ"; exit 1 }
    d = $2 - $5; if (d < 0) d = -d; s = sqrt($3 * $3 + $6 * $6);
    printf "domain vs serial %s: eta_r %.6g vs %.6g, |diff| %.3g = %.2f combined std errors (%.2f %%)\n",
           $1, $2, $5, d, d / s, 100 * d / $2;
    if (!(d <= 4 * s)) { print "FAIL: domain eta_r outside 4 combined standard errors"; bad = 1 } }
  END { exit bad }' || fail "domain mode"
echo "PASS: ensemble bitwise equal to serial, domain within statistical error"
