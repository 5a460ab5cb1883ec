// `rheo-campaign render SPEC --out DIR`: the inputs of every point, for inspection. One
// folder per point, named by its hash, with in.create, in.run, point.json and lammps.json
// (the derived LAMMPS numbers and time scales, for scripts such as bench/timestep_pairs).
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "render/input_renderer.h"
#include "render/point_file.h"
#include "render/point_folder.h"
#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"

namespace rheo::cli {
namespace {

nlohmann::ordered_json settings_json(const LammpsSettings& s) {
  nlohmann::ordered_json j;
  j["n_particles"] = s.n_small + s.n_large;
  j["box_length"] = s.box_length;
  j["shear_rate"] = s.shear_rate;
  j["fluid_viscosity"] = s.fluid_viscosity;
  j["k_n"] = s.k_n;
  j["lubrication_time"] = s.lubrication_time;
  j["contact_time"] = s.contact_time;
  j["drag_time"] = s.drag_time;
  j["timestep"] = s.timestep;
  j["stability_timestep"] = s.stability_timestep;
  j["create_timestep"] = s.create_timestep;
  j["creation_relaxation_time"] = s.creation_relaxation_time;
  j["create_duration"] = s.create_duration;
  j["create_steps"] = s.create_steps + s.compress_steps + s.settle_steps;
  j["run_steps"] = s.run_steps;
  j["thermo_every"] = s.thermo_every;
  return j;
}

}  // namespace

std::string template_dir() {
  if (const char* dir = std::getenv("RHEO_TEMPLATE_DIR")) return dir;
  return RHEO_DEFAULT_TEMPLATE_DIR;
}

int render_command(const RenderArgs& args) {
  const CampaignSpec spec = load_campaign_spec(args.spec_path);
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto status = fs::status(args.out_dir, ec);
    if (fs::exists(status) && !fs::is_directory(status))
      throw InputError("--out", args.out_dir, "exists and is not a directory");
    fs::create_directories(args.out_dir, ec);
    if (ec) throw InputError("--out", args.out_dir, "cannot be created: " + ec.message());
  }
  const auto points = spec.points();
  for (const auto& point : points) {
    const auto dir = std::filesystem::path(args.out_dir) / point_hash(point);
    render_point_inputs(template_dir(), map_to_lammps(point), point, dir.string());
    const LammpsSettings settings = map_to_lammps(point);
    write_point_file(dir, point);
    std::ofstream settings_file(dir / kLammpsSettingsFile);
    settings_file << settings_json(settings).dump(2) << "\n";
    if (!settings_file.flush())
      throw std::runtime_error("cannot write " + (dir / kLammpsSettingsFile).string());
    fmt::print("{}  {}\n", dir.string(), canonical_point_json(point));
  }
  fmt::print("rendered {} point(s) of campaign '{}' into {}\n", points.size(), spec.name,
             args.out_dir);
  return 0;
}

}  // namespace rheo::cli
