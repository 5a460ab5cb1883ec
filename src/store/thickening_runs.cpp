#include "store/thickening_runs.h"

#include <nlohmann/json.hpp>

#include "store/sql_literal.h"

namespace rheo {
namespace {

double number_or_nan(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

}  // namespace

StoredFriction friction_from_json(const std::string& point_json,
                                  const std::string& analysis_json) {
  StoredFriction f;
  const auto point = nlohmann::json::parse(point_json, nullptr, false);
  if (point.is_object()) {
    if (point.contains("friction_model") && point["friction_model"].is_string())
      f.model = point["friction_model"].get<std::string>();
    const auto mode = parse_control_mode(point.value("control", std::string("rate")));
    if (mode) f.control = *mode;
    f.ratio = number_or_nan(point, f.control == ControlMode::stress ? "stress_ratio"
                                                                     : "rate_ratio");
  }
  const auto analysis = nlohmann::json::parse(analysis_json, nullptr, false);
  if (analysis.is_object() && analysis.contains("friction") &&
      analysis["friction"].is_object()) {
    const auto& friction = analysis["friction"];
    f.onset_stress = number_or_nan(friction, "onset_stress");
    f.frictional_fraction = number_or_nan(friction, "frictional_fraction");
  }
  return f;
}

std::map<std::string, StoredFriction> stored_friction(const ResultsStore& store,
                                                      const std::vector<std::string>& hashes) {
  std::map<std::string, StoredFriction> friction;
  if (hashes.empty()) return friction;
  // The latest done run of each point (a point has at most one; the max is a guard). The
  // hashes come from the store, but are quoted all the same.
  const auto result = store.query(
      "SELECT p.point_hash, p.point_json, pr.analysis_json FROM points p "
      "JOIN point_results pr ON pr.run_id = (SELECT max(r.id) FROM runs r "
      "WHERE r.point_hash = p.point_hash AND r.status = 'done') "
      "WHERE p.point_hash IN (" + sql_quoted_list(hashes) + ")");
  for (const auto& row : result.rows)
    friction[text_value(row[0]).value_or("")] = friction_from_json(
        text_value(row[1]).value_or("{}"), text_value(row[2]).value_or("{}"));
  return friction;
}

}  // namespace rheo
