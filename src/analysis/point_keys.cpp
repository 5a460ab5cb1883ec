#include "analysis/point_keys.h"

#include <initializer_list>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace rheo::analysis {
namespace {

nlohmann::json parse_object(std::string_view text, const char* what) {
  nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw std::runtime_error(std::string(what) + " is not a JSON object: " + std::string(text));
  }
  return j;
}

std::string without(std::string_view point_json, std::initializer_list<const char*> keys) {
  nlohmann::json j = parse_object(point_json, "point_json");
  for (const char* key : keys) j.erase(key);
  return j.dump();  // nlohmann's object is a sorted map: the text is canonical
}

}  // namespace

std::string replica_group_key(std::string_view point_json) {
  return without(point_json, {"seed", "replica", "dump_every", "continues_from"});
}

std::string history_group_key(std::string_view point_json) {
  nlohmann::json j = parse_object(point_json, "point_json");
  for (const char* key : {"seed", "replica", "dump_every", "continues_from", "start",
                          "chain_phi", "previous_phi", "approach_strain"})
    j.erase(key);
  // A steady run's mean is the same quantity whatever its length and stopping rule.
  if (!j.contains("protocol"))
    for (const char* key : {"strain", "target_error", "max_strain"}) j.erase(key);
  return j.dump();
}

std::string flow_curve_key(std::string_view point_json) {
  return without(point_json, {"seed", "replica", "dump_every", "phi", "continues_from",
                              "chain_phi", "previous_phi", "approach_strain"});
}

std::vector<std::string> differing_keys(const std::vector<std::string>& flow_curve_keys) {
  std::map<std::string, std::set<std::string>> values;
  for (const auto& key : flow_curve_keys) {
    const nlohmann::json fields = parse_object(key, "flow_curve_key");
    for (const auto& [name, value] : fields.items()) values[name].insert(value.dump());
  }
  std::vector<std::string> names;
  for (const auto& [name, distinct] : values)
    if (distinct.size() > 1) names.push_back(name);
  return names;
}

}  // namespace rheo::analysis
