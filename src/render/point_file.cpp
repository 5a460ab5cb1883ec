#include "render/point_file.h"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "render/point_folder.h"
#include "spec/parameter_keys.h"
#include "spec/point_hash.h"

namespace rheo {

void write_point_file(const std::filesystem::path& dir, const DimensionlessPoint& point) {
  const auto path = dir / kPointFile;
  std::ofstream out(path);
  out << canonical_point_json(point) << "\n";
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

DimensionlessPoint read_point_file(const std::filesystem::path& dir) {
  const auto path = dir / kPointFile;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  const auto json = nlohmann::ordered_json::parse(in);
  DimensionlessPoint point;
  for (const auto& key : parameter_keys()) {
    if (!json.contains(key.name)) continue;
    set_parameter(point, key.name, parse_parameter_value(key, json[key.name], key.name));
  }
  if (json.contains("replica")) point.replica = json["replica"].get<int>();
  // A continued point's link and particle count (not spec keys: the chain sets them).
  if (json.contains("continues_from")) point.continues_from = json["continues_from"].get<std::string>();
  if (json.contains("chain_phi")) point.chain_phi = json["chain_phi"].get<double>();
  if (json.contains("previous_phi")) point.previous_phi = json["previous_phi"].get<double>();
  return point;
}

}  // namespace rheo
