#pragma once
// The stages of one point's worker process (`rheo-campaign worker DIR`, in DIR): creating
// the packing (or, for a continued point, bringing its chain's state to its phi), then
// shearing it; a continued point's shear ends by writing state.final for the next. Built into rheo-campaign-lammps only: they drive LAMMPS.
// Each returns the worker's exit status: 0, kWorkerCreationFailed or kWorkerInterrupted
// (run/worker_exit_status.h).
#include <mpi.h>

#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"

namespace rheo {

// in.create, then the packing's largest overlap against kMaxCreationOverlap
// (creation.json).
int create_stage(const DimensionlessPoint& point, const LammpsSettings& settings,
                 MPI_Comm comm, int rank);

// A continued point's first stage instead of create_stage: in.approach brings
// state.previous to the point's phi and writes state.start (approach.json records it).
int approach_stage(const DimensionlessPoint& point, const LammpsSettings& settings,
                   MPI_Comm comm, int rank);

// input (in.run, or in.resume for a point continued from its restart file), then with a
// target error its chunks until the stopping rule says stop (stop.json).
int shear_stage(const DimensionlessPoint& point, const LammpsSettings& settings, MPI_Comm comm,
                int rank, const char* input);

}  // namespace rheo
