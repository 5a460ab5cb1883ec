// `rheo-campaign render SPEC --out DIR`: the inputs of every point, for inspection. One
// folder per point, named by its hash, with in.create, in.run, point.json and lammps.json
// (the derived LAMMPS numbers and time scales, for scripts such as bench/timestep_pairs);
// a continued point has in.approach instead of in.create. A warm-start campaign's chains
// are listed at the end.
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
#include "run/point_chains.h"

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
  if (s.continued) j["approach_steps"] = s.approach_steps;
  return j;
}

// The chains of a warm-start campaign, one line each: every point's hash and phi (or its
// chain key's value), in the order they run, the first creating the packing.
void print_chains(const CampaignSpec& spec, const std::vector<PointRecord>& records) {
  const auto chains = chain_numbers(records);
  std::vector<std::vector<std::size_t>> members;
  bool any_continued = false;
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (chains[k] >= members.size()) members.resize(chains[k] + 1);
    members[chains[k]].push_back(k);
    any_continued = any_continued || records[k].point.start == StartMode::continued;
  }
  if (!any_continued) return;
  fmt::print("chains along {} (each point starts from the final state of the one before it; "
             "the first creates its packing):\n",
             spec.chain);
  for (std::size_t c = 0; c < members.size(); ++c) {
    const auto& first = records[members[c].front()].point;
    if (members[c].size() == 1 && first.start == StartMode::fresh) continue;
    std::string line = fmt::format("  chain {} (replica {}):", c, first.replica);
    for (std::size_t m = 0; m < members[c].size(); ++m) {
      const auto& r = records[members[c][m]];
      line += fmt::format("{} {} ({} {})", m == 0 ? "" : " ->", r.hash, spec.chain,
                          point_to_json(r.point).value(spec.chain, nlohmann::json(nullptr)).dump());
    }
    fmt::print("{}\n", line);
  }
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
  std::vector<PointRecord> records;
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
    records.push_back({point_hash(point), canonical_point_json(point), point, settings});
  }
  print_chains(spec, records);
  fmt::print("rendered {} point(s) of campaign '{}' into {}\n", points.size(), spec.name,
             args.out_dir);
  return 0;
}

}  // namespace rheo::cli
