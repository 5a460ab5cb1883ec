#!/usr/bin/env bash
# Regenerates the real LAMMPS logs in tests/data/logs/ with Debian's lmp (29 Sep 2021 -
# Update 2). Only this fixture script runs lmp; the product parses logs, never shells out.
# The runs are deterministic for a given proc count, except killed.log (whose length
# depends on when the KILL lands): after regenerating, update the counts in
# tests/test_log_parser.cpp.
set -euo pipefail
cd "$(dirname "$0")/logs"
input=in.granular_shear
base=(-var L 14.6381 -var n1 100 -var n2 100 -var create_every 500 -var create_steps 2000)

run_lmp() {  # run_lmp LOG [lmp args...]: the log is the product, lmp's exit status is not
  local log=$1; shift
  lmp -in "$input" -log "$log" -screen none -nocite "${base[@]}" "$@" || true
}

# Two complete runs (create, shear), seed-like numbers.
run_lmp two_runs.log -var with_step 1 -var run_every 250 -var run_steps 3000 \
  -var dt 0.0001 -var lost error
# The seed's thermo style: no Step column.
run_lmp seed_style.log -var with_step 0 -var run_every 250 -var run_steps 1000 \
  -var dt 0.0001 -var lost error
# A 100x timestep: atoms are lost mid-run; "lost warn" prints a WARNING inside the block.
run_lmp lost_atoms_warning.log -var with_step 1 -var run_every 10 -var run_steps 200 \
  -var dt 0.01 -var lost warn
# Same, with the default "lost error": LAMMPS stops with ERROR + Last command.
run_lmp lost_atoms_error.log -var with_step 1 -var run_every 10 -var run_steps 200 \
  -var dt 0.01 -var lost error
# Two MPI ranks: "Loop time of ... on 2 procs".
mpirun --allow-run-as-root --oversubscribe -np 2 \
  lmp -in "$input" -log two_procs.log -screen none -nocite "${base[@]}" \
  -var with_step 1 -var run_every 500 -var run_steps 2000 -var dt 0.0001 -var lost error
# Killed mid-run (as kill -9 of a worker would): the last block has no Loop line.
timeout -s KILL 2 lmp -in "$input" -log killed.log -screen none -nocite "${base[@]}" \
  -var with_step 1 -var run_every 1000 -var run_steps 100000000 -var dt 0.0001 \
  -var lost error || true
# The same log cut inside its last row, as a kill between two writes would leave it:
# with too few values, and with all values but the last one shortened (still a number).
head -c -30 killed.log > killed_midline.log
head -c -5 killed.log > killed_midnumber.log
