// `rheo-campaign render SPEC --out DIR`: the inputs of every point, for inspection. One
// folder per point, named by its hash, with in.create, in.run and point.json.
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cli/commands.h"
#include "render/input_renderer.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"

namespace rheo::cli {

std::string template_dir() {
  if (const char* dir = std::getenv("RHEO_TEMPLATE_DIR")) return dir;
  return RHEO_DEFAULT_TEMPLATE_DIR;
}

int render_command(const RenderArgs& args) {
  const CampaignSpec spec = load_campaign_spec(args.spec_path);
  const auto points = spec.points();
  for (const auto& point : points) {
    const auto dir = std::filesystem::path(args.out_dir) / point_hash(point);
    render_point_inputs(template_dir(), map_to_lammps(point), point, dir.string());
    std::ofstream(dir / "point.json") << point_to_json(point).dump(2) << "\n";
    fmt::print("{}  {}\n", dir.string(), canonical_point_json(point));
  }
  fmt::print("rendered {} point(s) of campaign '{}' into {}\n", points.size(), spec.name,
             args.out_dir);
  return 0;
}

}  // namespace rheo::cli
