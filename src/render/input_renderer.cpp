#include "render/input_renderer.h"

#include "render/control_commands.h"
#include "render/pair_commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

namespace rheo {
namespace {

std::string real(double x) { return fmt::format("{:.6g}", x); }
std::string integer(std::int64_t x) { return fmt::format("{}", x); }

std::string dump_command(std::int64_t every, const char* file) {
  if (every <= 0) return "";
  return fmt::format("dump id all custom {} {} id x y z radius", every, file);
}

// Compression of a dense packing (docs/numerics.md): frictionless contacts while the box
// shrinks to the target, then a relaxation at fixed volume. Empty for the seed protocol.
std::string compress_command(const LammpsSettings& s) {
  if (s.compress_steps <= 0) return "";
  const std::string l = real(s.box_length);
  return fmt::format(
      "pair_coeff * * hooke {} 0 tangential linear_history {} 0 0\n"
      "fix 3 all deform 1 x final 0 {} y final 0 {} z final 0 {} remap x\n"
      "run {}\n"
      "unfix 3\n"
      "run {}",
      real(s.k_n), real(s.k_t), l, l, l, s.compress_steps, s.settle_steps);
}

// A continued point's in.run reads the approach's state; like in.approach it accepts a
// tilt just past L_x/2 (a flip due at the next step, when the state was written).
constexpr const char* kContinuedReadState = "box tilt large\nread_restart state.start";

bool is_plain_number(const std::string& text) {
  static const std::regex number(R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)");
  return std::regex_match(text, number);
}

// The only non-numeric values a template may receive: our own dump commands.
std::string restart_command(std::int64_t every) {
  if (every <= 0) return "";
  return fmt::format("restart {} restart.*", every);
}

bool is_generated_line(const std::string& name, const std::string& text) {
  static const std::regex restart(R"(restart [1-9][0-9]* restart\.\*)");
  if (name == "restart_command") return text.empty() || std::regex_match(text, restart);
  static const std::regex create_dump(
      R"(dump id all custom [1-9][0-9]* create\.dump id x y z radius)");
  static const std::regex run_dump(
      R"(dump id all custom [1-9][0-9]* run\.dump id x y z radius)");
  if (name == "create_dump_command") {
    return text.empty() || std::regex_match(text, create_dump);
  }
  if (name == "run_dump_command") return text.empty() || std::regex_match(text, run_dump);
  static const std::string num = R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)";
  static const std::regex compress(
      "pair_coeff \\* \\* hooke " + num + " 0 tangential linear_history " + num +
      " 0 0\nfix 3 all deform 1 x final 0 " + num + " y final 0 " + num + " z final 0 " +
      num + " remap x\nrun [1-9][0-9]*\nunfix 3\nrun [0-9]+");
  if (name == "compress_commands") return text.empty() || std::regex_match(text, compress);
  if (name == "shear_fix_command") return is_shear_fix_command(text);
  if (name == "pair_commands") return is_pair_commands(text);
  if (name == "newton") return text == "off" || text == "on";
  if (name == "read_state_command")
    return text == "read_data data.file" || text == kContinuedReadState;
  if (name == "approach_fix_command") return is_approach_fix_command(text);
  return false;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read template " + path.string());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Written under a temporary name and renamed, so a reader never sees half a file.
void write_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + partial.string());
  }
  std::filesystem::rename(partial, path);
}

}  // namespace

std::map<std::string, std::string> template_values(const LammpsSettings& s,
                                                   const DimensionlessPoint& point) {
  return {
      {"box_length", real(s.box_length)},
      {"create_box_length", real(s.create_box_length)},
      {"compress_commands", compress_command(s)},
      {"n_large", integer(s.n_large)},
      {"n_small", integer(s.n_small)},
      {"seed_large", integer(s.seed_large)},
      {"seed_small", integer(s.seed_small)},
      {"diameter_large", real(s.diameter_large)},
      {"diameter_small", real(s.diameter_small)},
      {"density", real(s.density)},
      {"k_n", real(s.k_n)},
      {"k_t", real(s.k_t)},
      {"mu", real(s.mu)},
      {"fluid_viscosity", real(s.fluid_viscosity)},
      {"drag_coefficient", real(s.drag_coefficient)},
      {"drag_scale_large", real(s.drag_scale_large)},
      {"h_min", real(s.h_min)},
      {"h_cut", real(s.h_cut)},
      {"shear_rate", real(s.shear_rate)},
      {"shear_fix_command", shear_fix_command(s, point)},
      {"pair_commands", pair_commands(s)},
      // granular's rolling spring is handed over with the wrong sign under newton off in
      // this LAMMPS (docs/physics.md, "Rolling friction"): rolling scenes run newton on.
      {"newton", s.rolling_friction > 0 ? "on" : "off"},
      {"create_timestep", real(s.create_timestep)},
      {"create_steps", integer(s.create_steps)},
      {"create_thermo_every", integer(s.create_thermo_every)},
      {"timestep", real(s.timestep)},
      {"run_steps", integer(s.run_steps)},
      {"thermo_every", integer(s.thermo_every)},
      {"dump_every", integer(point.dump_every)},
      {"create_dump_command", dump_command(point.dump_every, "create.dump")},
      {"run_dump_command", dump_command(point.dump_every, "run.dump")},
      {"restart_command",
       restart_command(restart_every_steps(s, kDefaultRestartEveryStrain))},
      {"read_state_command", s.continued ? kContinuedReadState : "read_data data.file"},
      {"approach_fix_command", approach_fix_command(s, point)},
      {"approach_steps", integer(s.approach_steps)},
  };
}

std::string render_template(const std::string& text,
                            const std::map<std::string, std::string>& values) {
  std::string out;
  out.reserve(text.size());
  std::size_t line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "{{") != 0) {
      if (text[i] == '\n') ++line;
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find("}}", i + 2);
    const std::size_t newline = text.find('\n', i);
    if (close == std::string::npos || close > newline) {
      throw std::runtime_error(fmt::format("template line {}: unterminated '{{{{'", line));
    }
    const std::string name = text.substr(i + 2, close - i - 2);
    const auto found = values.find(name);
    if (found == values.end()) {
      throw std::runtime_error(
          fmt::format("template line {}: unknown placeholder {{{{{}}}}}", line, name));
    }
    if (!is_plain_number(found->second) && !is_generated_line(name, found->second)) {
      throw std::runtime_error(fmt::format(
          "template line {}: value '{}' of {{{{{}}}}} is not a number", line, found->second,
          name));
    }
    out += found->second;
    i = close + 2;
  }
  return out;
}

std::int64_t restart_every_steps(const LammpsSettings& s, double strain_interval) {
  if (!(strain_interval > 0) || !(s.timestep > 0) || !(s.shear_rate > 0)) return 0;
  const std::int64_t thermo = std::max<std::int64_t>(1, s.thermo_every);
  const double steps = strain_interval / (s.timestep * s.shear_rate);
  // In thermo intervals; compared as a double first: an interval beyond the run (1e300
  // strain) would overflow the conversion, which is undefined behaviour.
  const double intervals = std::max(1.0, std::ceil(steps / static_cast<double>(thermo)));
  if (!(intervals * static_cast<double>(thermo) < static_cast<double>(s.run_steps))) return 0;
  const std::int64_t every = static_cast<std::int64_t>(intervals) * thermo;
  return every < s.run_steps ? every : 0;
}

namespace {
void render_files(const std::string& template_dir, const std::string& out_dir,
                  const std::map<std::string, std::string>& values,
                  std::initializer_list<const char*> files) {
  const std::filesystem::path in_dir(template_dir);
  const std::filesystem::path target(out_dir);
  std::filesystem::create_directories(target);
  for (const char* file : files) {
    const std::string text = read_file(in_dir / file);
    try {
      write_file(target / file, render_template(text, values));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error((in_dir / file).string() + ": " + e.what());
    }
  }
}
}  // namespace

// A continued point starts from in.approach, not from a packing of its own.
const char* first_stage_input(const LammpsSettings& settings) {
  return settings.continued ? kApproachInputFile : kCreateInputFile;
}

void render_point_inputs(const std::string& template_dir, const LammpsSettings& settings,
                         const DimensionlessPoint& point, const std::string& out_dir,
                         double restart_every_strain) {
  auto values = template_values(settings, point);
  values["restart_command"] = restart_command(restart_every_steps(settings, restart_every_strain));
  render_files(template_dir, out_dir, values, {first_stage_input(settings), kRunInputFile});
}

void render_point_inputs(const std::string& template_dir, const LammpsSettings& settings,
                         const DimensionlessPoint& point, const std::string& out_dir) {
  render_files(template_dir, out_dir, template_values(settings, point),
               {first_stage_input(settings), kRunInputFile});
}

void render_resume_input(const std::string& template_dir, const LammpsSettings& settings,
                         const DimensionlessPoint& point, const std::string& out_dir,
                         double restart_every_strain, std::int64_t restart_step) {
  auto values = template_values(settings, point);
  values["restart_command"] = restart_command(restart_every_steps(settings, restart_every_strain));
  // A run to a target error killed in a later chunk (restart step >= run_steps) goes on
  // for one thermo interval, and the worker continues its chunks from there. Not 0 steps:
  // fix deform takes its box rate from the run's length, so a 0-step run would have none,
  // and its setup row at the restart step would be stored with the wrong stress.
  const std::int64_t upto =
      point.target_error > 0 ? std::max(settings.run_steps, restart_step + settings.thermo_every)
                             : settings.run_steps;
  values["resume_upto_step"] = integer(upto);
  render_files(template_dir, out_dir, values, {kResumeInputFile});
}

}  // namespace rheo
