#include "store/fit_records.h"

#include <stdexcept>

#include "store/sqlite_connection.h"

namespace rheo {

std::int64_t insert_fit_record(sqlite::Connection& db, const FitRecord& fit) {
  if (fit.model.empty()) throw std::invalid_argument("record_fit: empty model name");
  auto insert = db.prepare(
      "INSERT INTO fits (campaign, model, created_at, parameters_json, chi2, dof, "
      "chi2_per_dof, converged, message, where_clause, include_flagged) "
      "VALUES (NULLIF(?, ''), ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), ?, ?, ?, ?, ?, ?, ?, ?)");
  insert.bind_all(fit.campaign, fit.model, fit.parameters_json, fit.chi2,
                  std::int64_t{fit.dof}, fit.chi2_per_dof, std::int64_t{fit.converged ? 1 : 0},
                  fit.message, fit.where_clause, std::int64_t{fit.include_flagged ? 1 : 0});
  insert.run();
  const std::int64_t fit_id = db.last_insert_rowid();
  auto point = db.prepare(
      "INSERT INTO fit_points (fit_id, point_hash, used, reason) VALUES (?, ?, ?, ?)");
  for (const FitPointRecord& p : fit.points) {
    point.bind_all(fit_id, p.point_hash, std::int64_t{p.used ? 1 : 0}, p.reason);
    point.run();
    point.reset();
  }
  return fit_id;
}

}  // namespace rheo
