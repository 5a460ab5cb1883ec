#pragma once
// Thin shell around LAMMPS's C++ library API. Debian's LAMMPS has no exceptions: any
// LAMMPS error ends the calling process, which is why campaign points run in workers.
#include <mpi.h>

#include <string>
#include <vector>

namespace rheo {

// One LAMMPS stage: an input file run in a fresh instance with our styles registered,
// logging to log_file (both paths relative to the current directory).
struct LammpsStage {
  std::string input_file;
  std::string log_file;
};

// Runs the stages in order on comm, each in its own LAMMPS instance.
void run_lammps_stages(const std::vector<LammpsStage>& stages, MPI_Comm comm);

// `rheo-campaign lmp ...`: behaves like Debian's lmp binary (-in, -log, -screen, -var,
// stdin when no -in), with our styles registered. Initialises and finalises MPI.
int lmp_main(int argc, char** argv);

}  // namespace rheo
