#!/usr/bin/env bash
# pair_style lubricate/bmpoly on 1 and 2 MPI ranks: same forces, torques and pair stress
# after a few shear steps (run 5: h_rate is 0 during run 0) of a relaxed bidisperse
# packing (N = 200, phi = 0.5), seed pair line, newton off. Differences come only from
# the order of summation across ranks: we allow 1e-9 of the largest value (round-off
# is ~1e-15 relative per step; 5 steps of the stiff contacts amplify it, not to 1e-9).
# Args: $1 = rheo-campaign binary, $2 = source dir. Exit 0 = pass.
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$bin" lmp -in "$src/bench/inputs/in.create" -var L 14.6381 -var n 100 -var out data.file \
  -var create_steps 3000 -log none -screen none -nocite
cat > in.check <<'IN'
atom_style sphere
comm_modify mode single vel yes
newton off
read_data data.file
include ${pair}
compute str all pressure NULL pair
thermo_style custom step c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6]
thermo_modify format float %.17g
thermo 5
timestep 0.0001
fix 1 all nve/sphere
fix 2 all deform 1 xy erate 0.001 remap v
dump d all custom 5 forces.${tag} id fx fy fz tqx tqy tqz
dump_modify d sort id format float %.17g
run 5
IN
pair="$src/bench/inputs/pair_bmpoly.in"
"$bin" lmp -in in.check -var pair "$pair" -var tag 1 -log log.1 -screen none -nocite
mpirun --allow-run-as-root --oversubscribe -np 2 \
  "$bin" lmp -in in.check -var pair "$pair" -var tag 2 -log log.2 -screen none -nocite
grep -q "on 2 procs" log.2 || { echo "FAIL: second run was not on 2 ranks"; exit 1; }

# Last dump frame of each run: 200 rows "id fx fy fz tqx tqy tqz".
frame() { awk '/ITEM: ATOMS/{n=NR} END{}{rows[NR]=$0} END{for(i=n+1;i<=NR;i++) print rows[i]}' "$1"; }
frame forces.1 > f1
frame forces.2 > f2
[ "$(wc -l < f1)" -eq 200 ] && [ "$(wc -l < f2)" -eq 200 ] || { echo "FAIL: frames"; exit 1; }
paste f1 f2 | awk '
  { if ($1 != $8) { print "FAIL: ids differ"; bad = 1; exit 1 }
    for (k = 2; k <= 7; k++) { a = $k; b = $(k + 7); d = a - b; if (d < 0) d = -d;
      if (d > maxd) maxd = d; if (a < 0) a = -a; if (a > maxv) maxv = a } }
  END { if (bad) exit 1; printf "loads: max |diff| %.3g of max %.3g\n", maxd, maxv;
        if (!(maxv > 0) || maxd > 1e-9 * maxv) { print "FAIL: loads differ"; exit 1 } }'

# Stress at step 5: the thermo row starting with 5.
row() { awk '$1 == "Step" {on = 1; next} on && $1 == 5 {print; exit}' "$1"; }
paste <(row log.1 | tr -s ' ' '\n' | sed '/^$/d') <(row log.2 | tr -s ' ' '\n' | sed '/^$/d') |
  awk 'NR > 1 { a = $1; b = $2; d = a - b; if (d < 0) d = -d; if (d > maxd) maxd = d;
                if (a < 0) a = -a; if (a > maxv) maxv = a; n++ }
       END { printf "stress: max |diff| %.3g of max %.3g (%d components)\n", maxd, maxv, n;
             if (n != 6 || !(maxv > 0) || maxd > 1e-9 * maxv) { print "FAIL: stress"; exit 1 } }'
echo PASS
