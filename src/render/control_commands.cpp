#include "render/control_commands.h"

#include <fmt/format.h>

#include <regex>

namespace rheo {
namespace {

std::string real(double x) { return fmt::format("{:.6g}", x); }

// The seed's thermo row (templates/in.run) and the controller's outputs after it. A new
// thermo_style resets thermo_modify, so that follows again.
constexpr const char* kControlThermo =
    "thermo_style custom step time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] "
    "c_contacts[1] c_contacts[2] f_2[1] f_2[2] f_2[3] f_2[4] f_2[5]\n"
    "thermo_modify flush yes norm no";

}  // namespace

std::string shear_fix_command(const LammpsSettings& s, const DimensionlessPoint& point) {
  switch (s.control) {
    case ControlMode::stress:
      return fmt::format(
          "fix 2 all rheo/control every {} stress_compute str stress {} {} {} {} {}\n{}\n"
          "variable rheo_strain equal f_2[5]\n"
          "fix rheo_halt all halt {} v_rheo_strain >= {} error continue",
          s.control_every, real(s.target_stress), real(s.shear_rate), real(s.control_time),
          real(s.max_shear_rate), real(s.arrest_shear_rate), kControlThermo, s.thermo_every,
          real(point.strain));
    case ControlMode::pressure:
      return fmt::format(
          "fix 2 all rheo/control every {} stress_compute str rate {} pressure {} {} {} {}\n{}",
          s.control_every, real(s.shear_rate), real(s.target_pressure), real(s.control_time),
          real(s.max_dilation_rate), real(s.max_controlled_phi), kControlThermo);
    case ControlMode::rate:
      break;
  }
  return fmt::format("fix 2 all deform 1 xy erate {} remap v", real(s.shear_rate));
}

bool is_shear_fix_command(const std::string& text) {
  static const std::string num = R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)";
  static const std::string count = "[1-9][0-9]*";
  static const std::string thermo =
      "\nthermo_style custom step time c_str\\[1\\] c_str\\[2\\] c_str\\[3\\] c_str\\[4\\] "
      "c_str\\[5\\] c_str\\[6\\] c_contacts\\[1\\] c_contacts\\[2\\] f_2\\[1\\] f_2\\[2\\] "
      "f_2\\[3\\] f_2\\[4\\] f_2\\[5\\]\nthermo_modify flush yes norm no";
  static const std::regex rate("fix 2 all deform 1 xy erate " + num + " remap v");
  static const std::regex stress("fix 2 all rheo/control every " + count +
                                 " stress_compute str stress " + num + " " + num + " " + num +
                                 " " + num + " " + num + thermo +
                                 "\nvariable rheo_strain equal f_2\\[5\\]\nfix rheo_halt all "
                                 "halt " + count + " v_rheo_strain >= " + num +
                                 " error continue");
  static const std::regex pressure("fix 2 all rheo/control every " + count +
                                   " stress_compute str rate " + num + " pressure " + num +
                                   " " + num + " " + num + " " + num + thermo);
  return std::regex_match(text, rate) || std::regex_match(text, stress) ||
         std::regex_match(text, pressure);
}

}  // namespace rheo
