#include "run/restart_interval.h"

#include <fmt/format.h>

#include <cmath>

#include "common/input_error.h"

namespace rheo {

void check_restart_every(double strain) {
  if (std::isfinite(strain) && strain >= 0 && strain <= kMaxRestartEveryStrain) return;
  throw InputError("--restart-every", fmt::format("{}", strain),
                   fmt::format("must be a strain >= 0 and <= {:g} (0: no restart files)",
                               kMaxRestartEveryStrain));
}

}  // namespace rheo
