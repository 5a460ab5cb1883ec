#pragma once
// How a point's contacts rub (docs/spec.md, "Friction models"): the seed's constant
// Coulomb mu, or stress-activated friction for shear thickening. "critical_load" (Seto et
// al. 2013): friction only in contacts whose normal force exceeds F_CL (pair_style
// granular/clm, src/lammps/pair_granular_clm.h). "repulsion" (Mari et al. 2014): a
// repulsion F_0 exp(-h / lambda) between the surfaces keeps them apart below the stress
// F_0 / (6 pi a^2), with constant mu once they touch (pair_style yukawa/colloid overlaid).
#include <optional>
#include <string_view>

namespace rheo {

enum class FrictionModel { constant, critical_load, repulsion };

// Spec names: "constant", "critical_load", "repulsion".
inline const char* to_string(FrictionModel model) {
  switch (model) {
    case FrictionModel::critical_load: return "critical_load";
    case FrictionModel::repulsion: return "repulsion";
    case FrictionModel::constant: break;
  }
  return "constant";
}

inline std::optional<FrictionModel> parse_friction_model(std::string_view name) {
  if (name == "constant") return FrictionModel::constant;
  if (name == "critical_load") return FrictionModel::critical_load;
  if (name == "repulsion") return FrictionModel::repulsion;
  return std::nullopt;
}

}  // namespace rheo
