#include "run/control_status.h"

#include <fmt/format.h>

#include <cmath>

namespace rheo {

ControlStatus control_status_from(double value) {
  switch (std::isfinite(value) ? static_cast<int>(std::lround(value)) : 0) {
    case 1: return ControlStatus::arrested;
    case 2: return ControlStatus::rate_cap;
    case 3: return ControlStatus::phi_bound;
    default: return ControlStatus::running;
  }
}

const char* to_string(ControlStatus status) {
  switch (status) {
    case ControlStatus::arrested: return "arrested";
    case ControlStatus::rate_cap: return "unreachable";
    case ControlStatus::phi_bound: return "phi_out_of_bounds";
    case ControlStatus::running: break;
  }
  return "running";
}

std::string control_failure_reason(ControlStatus status, double shear_rate,
                                   double volume_fraction) {
  switch (status) {
    case ControlStatus::rate_cap:
      return fmt::format("target stress unreachable: the shear rate reached the controller's "
                         "cap {:.4g} (10 sigma/eta_f: the pair stress needs eta_r < 0.1) and "
                         "stayed there",
                         shear_rate);
    case ControlStatus::phi_bound:
      return fmt::format("target pressure unreachable: holding it needs a volume fraction "
                         "beyond the bounds 0.05-0.70 (at phi = {:.4g})",
                         volume_fraction);
    default:
      return "";
  }
}

}  // namespace rheo
