// `rheo-campaign worker DIR`: internal; runs one point's rendered inputs in DIR. Started
// by `run` as its own process (or under mpirun for a multi-rank point), so that a LAMMPS
// error, which ends the process, ends only this point.
#include <mpi.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "lammps/lammps_session.h"

namespace rheo::cli {

int worker_main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: rheo-campaign worker POINT_DIR\n");
    return 2;
  }
  if (chdir(argv[1]) != 0) {
    std::fprintf(stderr, "worker: cannot enter %s: %s\n", argv[1], std::strerror(errno));
    return 2;
  }
  MPI_Init(&argc, &argv);
  run_lammps_stages({{"in.create", "create.log"}, {"in.run", "run.log"}}, MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}

}  // namespace rheo::cli
