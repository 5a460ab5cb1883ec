#pragma once
// Ensemble mode (docs/scaling.md): `mpirun -np K rheo-campaign run SPEC
// --ranks-per-point P` starts K copies; rank 0 is the orchestrator with K / P points at
// once, each a worker under its own `mpirun -np P`, and the other ranks leave at once so
// that their cores go to those workers.
#include <optional>

namespace rheo {

struct EnsembleRole {
  bool orchestrator = true;  // false: a rank other than 0, which should exit now
  int points_at_once = 1;    // of the orchestrator: K / P, at least 1
  int world = 1;             // K
};

// The role of this process under Open MPI's mpirun (OMPI_COMM_WORLD_SIZE/RANK), or
// nothing when it was not started by mpirun with more than one rank.
std::optional<EnsembleRole> ensemble_role(int ranks_per_point);

// mpirun binds rank 0 to one core and its workers would inherit that binding, all sharing
// the core: gives this process (and so its workers) every core it may use.
void release_core_binding();

}  // namespace rheo
