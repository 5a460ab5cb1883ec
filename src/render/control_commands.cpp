#include "render/control_commands.h"

#include <fmt/format.h>

#include <regex>
#include <sstream>

#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

std::string real(double x) { return fmt::format("{:.6g}", x); }

// The seed's thermo row (templates/in.run), then fix rheo/control's outputs and the
// frictional-contact counts of pair granular/clm when the run has them. A new
// thermo_style resets thermo_modify, so that follows again.
std::string thermo_lines(bool fix_outputs, bool friction_counts) {
  std::string row =
      "thermo_style custom step time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] "
      "c_contacts[1] c_contacts[2]";
  if (fix_outputs) row += " f_2[1] f_2[2] f_2[3] f_2[4] f_2[5]";
  if (friction_counts) row += " c_friction[1] c_friction[2] c_friction[3]";
  return row + "\nthermo_modify flush yes norm no";
}

// fix rheo/control's step program (docs/control.md): rate or stress factors 1, f, 1, f,
// ... each held for step_strain, the last for what remains of `strain`. Reversal: forward
// for reversal_strain, then reversed for `strain`.
std::string program_keyword(const LammpsSettings& s, const DimensionlessPoint& point) {
  if (s.protocol == ShearProtocol::reversal)
    return fmt::format(" steps 2 1 {} -1 {}", real(point.reversal_strain), real(point.strain));
  if (s.protocol != ShearProtocol::steps) return "";
  const auto steps = program_steps(point);
  std::string text = fmt::format(" steps {}", steps.size());
  for (const ProgramStep& step : steps)
    text += fmt::format(" {} {}", real(step.factor), real(step.strain));
  return text;
}

}  // namespace

std::string shear_fix_command(const LammpsSettings& s, const DimensionlessPoint& point) {
  const bool friction_counts = s.friction_model == FrictionModel::critical_load;
  const std::string head =
      fmt::format("fix 2 all rheo/control every {} stress_compute str",
                  s.control_every > 0 ? s.control_every : kControlEverySteps);
  switch (s.control) {
    case ControlMode::stress:
      return fmt::format(
          "{} stress {} {} {} {} {}{}\n{}\n"
          "variable rheo_strain equal f_2[5]\n"
          "fix rheo_halt all halt {} v_rheo_strain >= {} error continue",
          head, real(s.target_stress), real(s.shear_rate), real(s.control_time),
          real(s.max_shear_rate), real(s.arrest_shear_rate), program_keyword(s, point),
          thermo_lines(true, friction_counts), s.thermo_every, real(point.strain));
    case ControlMode::pressure:
      return fmt::format("{} rate {} pressure {} {} {} {}\n{}", head, real(s.shear_rate),
                         real(s.target_pressure), real(s.control_time),
                         real(s.max_dilation_rate), real(s.max_controlled_phi),
                         thermo_lines(true, friction_counts));
    case ControlMode::rate:
      break;
  }
  if (s.protocol == ShearProtocol::oscillatory)
    return fmt::format("{} oscillate {} {}\n{}", head, real(s.strain_amplitude),
                       real(s.angular_frequency), thermo_lines(true, friction_counts));
  if (s.protocol != ShearProtocol::steady)
    return fmt::format("{} rate {}{}\n{}", head, real(s.shear_rate), program_keyword(s, point),
                       thermo_lines(true, friction_counts));
  // The seed's line; the thermo row again only when it has more columns.
  std::string text = fmt::format("fix 2 all deform 1 xy erate {} remap v", real(s.shear_rate));
  if (friction_counts) text += "\n" + thermo_lines(false, true);
  return text;
}

std::string approach_fix_command(const LammpsSettings& s, const DimensionlessPoint& point) {
  std::string text = fmt::format("fix approach all rheo/control every {} stress_compute str rate {}",
                                 kControlEverySteps, real(s.shear_rate));
  if (s.approach_steps > 0) text += fmt::format(" volume_fraction {}", real(point.phi));
  return text;
}

bool is_approach_fix_command(const std::string& text) {
  static const std::string num = R"([0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)";
  static const std::regex form("fix approach all rheo/control every [1-9][0-9]* stress_compute "
                               "str rate " + num + "( volume_fraction " + num + ")?");
  return std::regex_match(text, form);
}

bool is_shear_fix_command(const std::string& text) {
  static const std::string num = R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)";
  static const std::string count = "[1-9][0-9]*";
  static const std::string pair = " " + num + " " + num;
  // Each line one of these forms, numbers in the number places.
  static const std::vector<std::regex> lines = {
      std::regex("fix 2 all deform 1 xy erate " + num + " remap v"),
      std::regex("fix 2 all rheo/control every " + count + " stress_compute str( rate " + num +
                 "| stress " + num + " " + num + " " + num + " " + num + " " + num +
                 "| oscillate " + num + " " + num + ")( steps " + count + "(" + pair +
                 ")+)?( pressure " + num + " " + num + " " + num + " " + num + ")?"),
      std::regex("thermo_style custom step time c_str\\[1\\] c_str\\[2\\] c_str\\[3\\] "
                 "c_str\\[4\\] c_str\\[5\\] c_str\\[6\\] c_contacts\\[1\\] c_contacts\\[2\\]"
                 "( f_2\\[1\\] f_2\\[2\\] f_2\\[3\\] f_2\\[4\\] f_2\\[5\\])?"
                 "( c_friction\\[1\\] c_friction\\[2\\] c_friction\\[3\\])?"),
      std::regex("thermo_modify flush yes norm no"),
      std::regex("variable rheo_strain equal f_2\\[5\\]"),
      std::regex("fix rheo_halt all halt " + count + " v_rheo_strain >= " + num +
                 " error continue"),
  };
  if (text.empty()) return false;
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    bool known = false;
    for (const auto& form : lines) known = known || std::regex_match(line, form);
    if (!known) return false;
  }
  // The first line shears the box; a trailing newline would add an empty command line.
  return n > 0 && text.back() != '\n' && text.rfind("fix 2 all ", 0) == 0;
}

}  // namespace rheo
