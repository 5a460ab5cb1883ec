// rheo-campaign-lammps: the part of rheo-campaign that runs LAMMPS (`worker DIR`, `lmp
// ...`). A separate executable so that the orchestrator, status, merge and the other
// commands do not load LAMMPS, MPI and their ~60 shared libraries: that dynamic linking
// alone cost ~40 ms of CPU per process, more than everything else the orchestrator does
// for a point (docs/benchmarks.md, "Scaling"). `rheo-campaign worker|lmp` exec this.
#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "lammps/lammps_session.h"

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "lmp") == 0) return rheo::lmp_main(argc - 1, argv + 1);
  if (argc >= 2 && std::strcmp(argv[1], "worker") == 0)
    return rheo::cli::worker_main(argc - 1, argv + 1);
  std::fprintf(stderr, "usage: rheo-campaign-lammps worker POINT_DIR | lmp [lmp arguments]\n");
  return 2;
}
