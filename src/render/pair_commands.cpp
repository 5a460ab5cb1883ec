#include "render/pair_commands.h"

#include <fmt/format.h>

#include <regex>
#include <sstream>
#include <vector>

#include "spec/repulsion_coefficients.h"

namespace rheo {
namespace {

std::string real(double x) { return fmt::format("{:.6g}", x); }

}  // namespace

std::string pair_commands(const LammpsSettings& s) {
  std::string lubrication = fmt::format("lubricate/bmpoly {} 1 1 {} {} 1 0",
                                        real(s.fluid_viscosity), real(s.h_min), real(s.h_cut));
  // Adhesion: pair cohesion (reference radius a), its pull F_a within adhesion_range.
  std::string cohesion_coeff;
  if (s.adhesion_force > 0) {
    lubrication += fmt::format(" cohesion {}", real(s.radius_small));
    cohesion_coeff = fmt::format("\npair_coeff * * cohesion {} {}", real(s.adhesion_force),
                                 real(s.adhesion_range));
  }
  if (s.friction_model == FrictionModel::critical_load)
    return fmt::format(
        "pair_style hybrid/overlay granular/clm {}\n"
        "pair_coeff * * granular/clm {} 0 {} 0 {} {}\n"
        "pair_coeff * * lubricate/bmpoly{}\n"
        "compute friction all pair granular/clm",
        lubrication, real(s.k_n), real(s.k_t), real(s.mu), real(s.critical_load),
        cohesion_coeff);
  // Rolling friction: granular's sds model, k_roll = k_t, no damping.
  const std::string rolling =
      s.rolling_friction > 0
          ? fmt::format(" rolling sds {} 0 {}", real(s.k_t), real(s.rolling_friction))
          : "";
  std::string repulsion_style, repulsion_coeffs;
  if (s.friction_model == FrictionModel::repulsion) {
    RepulsionInput input;
    input.f0 = s.repulsion_force;
    input.debye_length = s.repulsion_length;
    input.radius_small = s.radius_small;
    input.radius_large = s.radius_large;
    const RepulsionCoefficients c = repulsion_coefficients(input);
    repulsion_style = " " + repulsion_pair_style_args(c);
    repulsion_coeffs = repulsion_pair_coeff_lines(c);  // newline-terminated lines
    repulsion_coeffs.insert(0, "\n");
    repulsion_coeffs.pop_back();
  }
  return fmt::format(
      "pair_style hybrid/overlay granular {}{}\n"
      "pair_coeff * * granular hooke {} 0 tangential linear_history {} 0 {}{}\n"
      "pair_coeff * * lubricate/bmpoly{}{}",
      lubrication, repulsion_style, real(s.k_n), real(s.k_t), real(s.mu), rolling,
      cohesion_coeff, repulsion_coeffs);
}

bool is_pair_commands(const std::string& text) {
  static const std::string num = R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)";
  static const std::string lubrication =
      " lubricate/bmpoly " + num + " 1 1 " + num + " " + num + " 1 0( cohesion " + num + ")?";
  static const std::vector<std::regex> lines = {
      std::regex("pair_style hybrid/overlay (granular|granular/clm)" + lubrication +
                 "( yukawa/colloid " + num + " " + num + ")?"),
      std::regex("pair_coeff [12] [12] yukawa/colloid " + num + " " + num),
      std::regex("pair_coeff \\* \\* granular hooke " + num + " 0 tangential linear_history " +
                 num + " 0 " + num + "( rolling sds " + num + " 0 " + num + ")?"),
      std::regex("pair_coeff \\* \\* cohesion " + num + " " + num),
      std::regex("pair_coeff \\* \\* granular/clm " + num + " 0 " + num + " 0 " + num + " " +
                 num),
      std::regex("pair_coeff \\* \\* lubricate/bmpoly"),
      std::regex("compute friction all pair granular/clm"),
  };
  if (text.empty() || text.back() == '\n') return false;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    bool known = false;
    for (const auto& form : lines) known = known || std::regex_match(line, form);
    if (!known) return false;
  }
  return text.rfind("pair_style ", 0) == 0;
}

}  // namespace rheo
