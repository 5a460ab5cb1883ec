# MPI: serial, ensemble mode (`mpirun -np 2 rheo-campaign run`: rank 0 orchestrates 2
# one-rank points at once, docs/scaling.md) and domain mode (`run --ranks-per-point 2`:
# each point's worker under `mpirun -np 2`) on the same 2 points and seed.
#
# Tolerances.
# - Ensemble mode runs each point in exactly the serial worker: eta_r and every stored
#   stress sample must be bitwise equal to serial.
# - Domain mode, shear stage: the same point's in.run from the same packing (the serial
#   data.file) on 1 and on 2 ranks, stresses logged at full precision (%.17g). Domain
#   decomposition only changes the order of the force and stress sums (round-off, ~1e-16
#   relative per sum); we measured 3e-14 of max |P_xy| per row and 6e-15 in the mean
#   (eta_r is -mean P_xy / (eta_f rate)) over the strain 0.02 here, and ≤ 4e-13 per row
#   after strain 0.05 (11 350 steps) at phi 0.55 with ~100 contacts: round-off is not
#   amplified over such a run. Asserted: ≤ 1e-10 relative, per row (of max |P_xy|) and in
#   the mean: round-off with three orders of margin, far below eta_r's statistical error.
# - Domain mode, whole point (creation + shear, as `run --ranks-per-point 2` stores it;
#   the phi = 0.42 point only, to keep the test short): checked for its plumbing (the
#   worker on 2 ranks, a done result), not for equality. The packing is not the serial
#   one: create_atoms random numbers the atoms per subdomain, so the creation run sums in
#   another order over its ~1e5 steps of contacts (positions ~1e-5 apart afterwards), and
#   a strain-0.02 eta_r depends on its packing far beyond its own standard error (at phi
#   0.55 we saw 5 standard errors). Its difference from serial is printed, not asserted.
source "$(dirname "$0")/lib.sh"

mpirun=(mpirun --allow-run-as-root --oversubscribe)
tiny_spec "$WORK/spec.json" mpi "[0.42, 0.55]" 0.02
tiny_spec "$WORK/domain.json" mpi "[0.42]" 0.02
BIN=$(readlink -f "$BIN")
cd "$WORK"
"$BIN" run spec.json --db serial.db --quiet > serial.out 2>&1 || fail "serial: $(cat serial.out)"
"${mpirun[@]}" -np 2 "$BIN" run spec.json --db ensemble.db --quiet > ensemble.out 2>&1 ||
  fail "ensemble: $(cat ensemble.out)"
"$BIN" run domain.json --db domain.db --ranks-per-point 2 --quiet > domain.out 2>&1 ||
  fail "domain: $(cat domain.out)"
grep -q "ensemble mode: 2 ranks, 1 ranks per point: 2 points at once" ensemble.out ||
  fail "not in ensemble mode: $(cat ensemble.out)"
[ "$(grep -l "on 2 procs" domain.runs/*/run.log | wc -l)" -eq 1 ] || fail "domain run not on 2 ranks"
[ "$(grep -l "on 1 procs" ensemble.runs/*/run.log | wc -l)" -eq 2 ] || fail "ensemble runs not on 1 rank"

# Ensemble = serial, bitwise: eta_r and every sample.
q="SELECT point_hash, printf('%.17g', eta_r), eta_r_err FROM results ORDER BY point_hash"
samples="SELECT r.point_hash, s.step, printf('%.17g %.17g %.17g %.17g %.17g %.17g', s.pxx,
         s.pyy, s.pzz, s.pxy, s.pxz, s.pyz) FROM stress_samples s JOIN runs r ON r.id = s.run_id
         ORDER BY r.point_hash, s.step"
sqlite3 serial.db "$q" > serial.txt
sqlite3 ensemble.db "$q" > ensemble.txt
sqlite3 domain.db "$q" > domain.txt
[ "$(wc -l < serial.txt)" -eq 2 ] || fail "serial results: $(cat serial.txt)"
cut -d'|' -f1,2 serial.txt > a; cut -d'|' -f1,2 ensemble.txt > b
cmp -s a b || fail "ensemble eta_r differs from serial: $(paste -d' ' a b)"
[ "$(sqlite3 serial.db "$samples" | sha256sum)" = "$(sqlite3 ensemble.db "$samples" | sha256sum)" ] ||
  fail "ensemble stress samples differ from serial"
echo "ensemble = serial bitwise ($(sqlite3 serial.db "SELECT count(*) FROM stress_samples") samples): $(tr '\n' ' ' < a)"

# Domain mode, shear stage from the serial packing: round-off only.
rows() {  # step and P_xy (c_str[4]) of the thermo rows of a log
  awk '/^ *Step /{f=1; next} /^Loop time/{f=0} f && $1 ~ /^[0-9]+$/ {print $1, $6}' "$1"
}
for dir in serial.runs/*/; do
  hash=$(basename "$dir")
  for np in 1 2; do
    mkdir -p "shear.$hash.$np"
    cp "$dir/data.file" "shear.$hash.$np/"
    sed 's/^thermo_modify flush yes norm no$/& format float %.17g/' "$dir/in.run" > "shear.$hash.$np/in.run"
    grep -q 'format float %.17g' "shear.$hash.$np/in.run" || fail "in.run has no thermo_modify line to extend"
    if [ "$np" = 1 ]; then launch=(); else launch=("${mpirun[@]}" -np 2); fi
    (cd "shear.$hash.$np" && "${launch[@]}" "$BIN" lmp -in in.run -log none -screen none -nocite) ||
      fail "shear stage of $hash on $np ranks"
  done
  grep -q "on 2 procs" "shear.$hash.2/run.log" || fail "shear stage not on 2 ranks"
  paste <(rows "shear.$hash.1/run.log") <(rows "shear.$hash.2/run.log") | awk -v h="$hash" '
    $1 != $3 { print "FAIL: steps differ"; exit 1 }
    { d = $2 - $4; if (d < 0) d = -d; if (d > dmax) dmax = d;
      a = $2 < 0 ? -$2 : $2; if (a > amax) amax = a; s1 += $2; s2 += $4; n++ }
    END { dm = (s1 - s2) / s1; if (dm < 0) dm = -dm;
          printf "domain vs serial shear stage %s: %d rows to step %d, max |d P_xy| / max |P_xy| = %.2g, mean %.2g relative\n",
                 h, n, $1, dmax / amax, dm;
          exit !(n > 10 && dmax <= 1e-10 * amax && dm <= 1e-10) }' ||
    fail "domain shear stage of $hash differs from serial beyond round-off"
done

# Domain mode, whole point: stored, done; another packing, so only printed.
join -t'|' serial.txt domain.txt | awk -F'|' '
  { n++; printf "domain mode whole point %s (own packing): eta_r %.6g vs serial %.6g (%.2f combined std errors)\n",
           $1, $4, $2, ($4 - $2) / sqrt($3 * $3 + $5 * $5) }
  END { exit !(n == 1) }' || fail "domain mode stored no result: $(cat domain.txt)"
echo "PASS: ensemble bitwise equal to serial; domain shear stage equal to serial within 1e-10 (round-off); domain whole point run and stored"
