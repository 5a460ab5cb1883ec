#pragma once
// What a point's rheometer holds (docs/spec.md, "Control"): the shear rate at fixed volume
// (the seed's protocol), the shear stress at fixed volume, or the particle pressure P_yy at
// an imposed shear rate (Boyer, Guazzelli & Pouliquen 2011). LAMMPS side:
// fix rheo/control (src/lammps/fix_rheo_control.h) for the last two.
#include <optional>
#include <string>
#include <string_view>

namespace rheo {

enum class ControlMode { rate, stress, pressure };

// Spec names: "rate", "stress", "pressure".
inline const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::stress: return "stress";
    case ControlMode::pressure: return "pressure";
    case ControlMode::rate: break;
  }
  return "rate";
}

inline std::optional<ControlMode> parse_control_mode(std::string_view name) {
  if (name == "rate") return ControlMode::rate;
  if (name == "stress") return ControlMode::stress;
  if (name == "pressure") return ControlMode::pressure;
  return std::nullopt;
}

}  // namespace rheo
