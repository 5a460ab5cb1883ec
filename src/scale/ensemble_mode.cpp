#include "scale/ensemble_mode.h"

#include <sched.h>

#include <algorithm>
#include <cstdlib>

namespace rheo {

std::optional<EnsembleRole> ensemble_role(int ranks_per_point) {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) return std::nullopt;
  EnsembleRole role;
  role.world = std::atoi(size);
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  role.orchestrator = !(rank && std::atoi(rank) != 0);
  if (role.orchestrator && role.world <= 1) return std::nullopt;
  role.points_at_once = std::max(1, role.world / std::max(1, ranks_per_point));
  return role;
}

void release_core_binding() {
  cpu_set_t all;
  CPU_ZERO(&all);
  for (int c = 0; c < CPU_SETSIZE; ++c) CPU_SET(c, &all);
  sched_setaffinity(0, sizeof(all), &all);
}

}  // namespace rheo
