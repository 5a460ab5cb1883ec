#include "store/stored_point.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace rheo {

std::vector<StoredPoint> points_by_hash_prefix(const ResultsStore& store,
                                               const std::string& hash_prefix) {
  if (!std::all_of(hash_prefix.begin(), hash_prefix.end(),
                   [](unsigned char c) { return std::isxdigit(c) != 0; })) {
    throw std::invalid_argument("a point hash prefix is hexadecimal digits: " + hash_prefix);
  }
  const auto result = store.query(
      "SELECT p.point_hash, p.phi, p.shear_rate, p.fluid_viscosity, "
      "(SELECT r.id FROM runs r WHERE r.point_hash = p.point_hash AND r.status = 'done'), "
      "(SELECT r.status FROM runs r WHERE r.point_hash = p.point_hash ORDER BY r.id DESC "
      "LIMIT 1), "
      "(SELECT group_concat(c.name, ', ') FROM campaign_points cp JOIN campaigns c "
      "ON c.id = cp.campaign_id WHERE cp.point_hash = p.point_hash) "
      "FROM points p WHERE p.point_hash LIKE '" + hash_prefix + "%' ORDER BY p.point_hash");
  std::vector<StoredPoint> points;
  for (const auto& row : result.rows) {
    StoredPoint p;
    p.hash = text_value(row[0]).value_or("");
    p.phi = number_value(row[1]);
    p.shear_rate = number_value(row[2]);
    p.fluid_viscosity = number_value(row[3]);
    if (const double id = number_value(row[4]); std::isfinite(id))
      p.done_run = static_cast<std::int64_t>(id);
    p.latest_status = text_value(row[5]).value_or("");
    p.campaigns = text_value(row[6]).value_or("");
    points.push_back(std::move(p));
  }
  return points;
}

std::optional<StoredRunAverages> stored_run_averages(const ResultsStore& store,
                                                     std::int64_t run_id) {
  const auto result = store.query(
      "SELECT quality_flags, eta_r, eta_r_err, analysis_json FROM point_results WHERE run_id = " +
      std::to_string(run_id));
  if (result.rows.empty()) return std::nullopt;
  const auto& row = result.rows.front();
  return StoredRunAverages{text_value(row[0]).value_or(""), number_value(row[1]),
                           number_value(row[2]), text_value(row[3]).value_or("")};
}

}  // namespace rheo
