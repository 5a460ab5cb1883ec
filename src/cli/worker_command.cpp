// `rheo-campaign worker DIR`: internal; runs one point's rendered inputs in DIR. Started
// by `run` as its own process (or under mpirun for a multi-rank point), so that a LAMMPS
// error, which ends the process, ends only this point. The stages are run/point_stages.h;
// a killed point retried from its restart file runs in.resume instead of both, and
// continues the same chunks (docs/scaling.md).
#include <mpi.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "lammps/lammps_session.h"
#include "lammps/stop_request.h"
#include "render/point_file.h"
#include "render/point_folder.h"
#include "run/point_stages.h"
#include "spec/lammps_mapping.h"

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
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int status = 0;
  if (access(kResumeInputFile, R_OK) == 0 && access(kPointFile, R_OK) == 0) {
    // A killed point continued from its newest restart file (docs/scaling.md), with the
    // rest of its chunks when it runs to a target error.
    const DimensionlessPoint point = read_point_file(".");
    install_stop_handlers();  // after MPI_Init, which may install handlers of its own
    status = shear_stage(point, map_to_lammps(point), MPI_COMM_WORLD, rank, kResumeInputFile);
  } else if (access(kResumeInputFile, R_OK) == 0) {
    run_lammps_stages({{kResumeInputFile, kRunLogFile}}, MPI_COMM_WORLD);
  } else if (access(kPointFile, R_OK) != 0) {
    // A folder rendered by hand (rheo-campaign render): the two stages as they are (a
    // continued point's first needs its predecessor's state.final as state.previous).
    const bool continued = access(kApproachInputFile, R_OK) == 0;
    run_lammps_stages({{continued ? kApproachInputFile : kCreateInputFile,
                        continued ? kApproachLogFile : kCreateLogFile},
                       {kRunInputFile, kRunLogFile}},
                      MPI_COMM_WORLD);
  } else {
    const DimensionlessPoint point = read_point_file(".");
    const LammpsSettings settings = map_to_lammps(point);
    install_stop_handlers();
    // A continued point (start "continue") starts from its chain's state, not a packing.
    status = settings.continued ? approach_stage(point, settings, MPI_COMM_WORLD, rank)
                                : create_stage(point, settings, MPI_COMM_WORLD, rank);
    if (status == 0) status = shear_stage(point, settings, MPI_COMM_WORLD, rank, kRunInputFile);
  }
  MPI_Finalize();
  return status;
}

}  // namespace rheo::cli
