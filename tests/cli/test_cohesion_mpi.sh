#!/usr/bin/env bash
# pair_style cohesion and granular's rolling friction on 1 and 2 MPI ranks: same forces,
# torques, pair stress and bond count after 200 shear steps of a compressed bidisperse
# packing (N = 200, relaxed at phi = 0.5, radii then grown by 3 % to phi = 0.55), with
# hybrid/overlay granular cohesion (F_a = 10, h_a = 0.2: ~500 bonds, many across ranks
# and periodic boundaries), newton off and on; under newton on also granular's rolling
# sds 7000 0 0.1 (under newton off LAMMPS 29 Sep 2021 reverses rolling springs handed
# between the two atoms of a pair at a list build: docs/physics.md, "Rolling
# friction"; there 1 and 2 ranks differ at O(1) from the first build). Differences come
# only from the order of summation across ranks (3 list builds in the 200 steps, atoms
# migrating between ranks); we allow 1e-9 of the largest value, as
# tests/cli/test_clm_mpi.sh does (a pair lost between ranks, or a rolling spring not
# carried with its atom, would be O(1)). The bond count is a sum of halves: exact.
# Args: $1 = rheo-campaign binary, $2 = source dir. Exit 0 = pass.
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
cd "$work"
"$bin" lmp -in "$src/bench/inputs/in.create" -var L 14.6381 -var n 100 -var out data.file \
  -var create_steps 3000 -log none -screen none -nocite
cat > in.check <<'IN'
atom_style sphere
comm_modify mode single vel yes
newton ${newton}
read_data data.file
set type 1 diameter 2.884
set type 2 diameter 2.06
set type 1 density 1
set type 2 density 1
pair_style hybrid/overlay granular cohesion 1
pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1 ROLLING
pair_coeff * * cohesion 10 0.2
compute c all pair cohesion
compute str all pressure NULL pair
thermo_style custom step c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] c_c[1]
thermo_modify format float %.17g norm no
thermo 200
timestep 0.0001
fix 1 all nve/sphere
fix 2 all deform 1 xy erate 1 remap v
dump d all custom 200 forces.${tag} id fx fy fz tqx tqy tqz
dump_modify d sort id format float %.17g
run 200
IN

frame() { awk '/ITEM: ATOMS/{n=NR} {rows[NR]=$0} END{for(i=n+1;i<=NR;i++) print rows[i]}' "$1"; }
row() { awk '$1 == "Step" {on = 1; next} on && $1 == 200 {print; exit}' "$1"; }
for newton in off on; do
  if [ $newton = on ]; then roll="rolling sds 7000 0 0.1"; else roll=""; fi
  sed "s/ROLLING/$roll/" in.check > in.run
  "$bin" lmp -in in.run -var newton $newton -var tag 1 -log log.1 -screen none -nocite
  mpirun --allow-run-as-root --oversubscribe -np 2 \
    "$bin" lmp -in in.run -var newton $newton -var tag 2 -log log.2 -screen none -nocite
  grep -q "on 2 procs" log.2 || { echo "FAIL: second run was not on 2 ranks"; exit 1; }

  frame forces.1 > f1
  frame forces.2 > f2
  [ "$(wc -l < f1)" -eq 200 ] && [ "$(wc -l < f2)" -eq 200 ] || { echo "FAIL: frames"; exit 1; }
  paste f1 f2 | awk -v nt=$newton '
    { if ($1 != $8) { print "FAIL: ids differ"; bad = 1; exit 1 }
      for (k = 2; k <= 7; k++) { a = $k; b = $(k + 7); d = a - b; if (d < 0) d = -d;
        if (d > maxd) maxd = d; if (a < 0) a = -a; if (a > maxv) maxv = a } }
    END { if (bad) exit 1; printf "newton %s: loads: max |diff| %.3g of max %.3g\n", nt, maxd, maxv;
          if (!(maxv > 0) || maxd > 1e-9 * maxv) { print "FAIL: loads differ"; exit 1 } }'

  # Stress (6 components) and counts (3) at step 200.
  paste <(row log.1 | tr -s ' ' '\n' | sed '/^$/d') <(row log.2 | tr -s ' ' '\n' | sed '/^$/d') |
    awk -v nt=$newton '
      NR > 1 && NR <= 7 { a = $1; b = $2; d = a - b; if (d < 0) d = -d; if (d > maxd) maxd = d;
                          if (a < 0) a = -a; if (a > maxv) maxv = a; n++ }
      NR > 7 { if ($1 != $2) { printf "FAIL: count %d: %s vs %s\n", NR - 7, $1, $2; bad = 1 }
               counts = counts " " $1; m++ }
      END { printf "newton %s: stress: max |diff| %.3g of max %.3g; bonds:%s\n",
                   nt, maxd, maxv, counts;
            if (bad || n != 6 || m != 1 || !(maxv > 0) || maxd > 1e-9 * maxv) {
              print "FAIL: stress or counts"; exit 1 } }'
done
echo PASS
