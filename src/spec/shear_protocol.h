#pragma once
// What a point's shear run does in time (docs/spec.md, "Protocols"): steady shear (the
// seed's), a shear reversal, oscillatory shear, or a program of steps in the imposed rate
// (or stress). LAMMPS side: fix rheo/control's `oscillate` and `steps` keywords
// (src/lammps/fix_rheo_control.h).
#include <optional>
#include <string_view>

namespace rheo {

enum class ShearProtocol { steady, reversal, oscillatory, steps };

// Spec names: "steady", "reversal", "oscillatory", "steps".
inline const char* to_string(ShearProtocol protocol) {
  switch (protocol) {
    case ShearProtocol::reversal: return "reversal";
    case ShearProtocol::oscillatory: return "oscillatory";
    case ShearProtocol::steps: return "steps";
    case ShearProtocol::steady: break;
  }
  return "steady";
}

inline std::optional<ShearProtocol> parse_shear_protocol(std::string_view name) {
  if (name == "steady") return ShearProtocol::steady;
  if (name == "reversal") return ShearProtocol::reversal;
  if (name == "oscillatory") return ShearProtocol::oscillatory;
  if (name == "steps") return ShearProtocol::steps;
  return std::nullopt;
}

}  // namespace rheo
