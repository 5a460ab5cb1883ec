#include "store/flow_curve_selection.h"

#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "analysis/analysis_record.h"
#include "analysis/point_keys.h"
#include "analysis/quality_flags.h"
#include "common/input_error.h"
#include "store/sql_literal.h"
#include "store/where_condition.h"

namespace rheo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The message of an InputError without its "field = value: " prefix.
std::string bare_message(const InputError& e) {
  const std::string what = e.what();
  const std::string prefix = e.field() + " = " + e.value() + ": ";
  return what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
}

// Runs one read-only statement whose only user text is `where`: its errors are --where's.
QueryResult query_with_where(const ResultsStore& store, const std::string& where,
                             const std::string& sql) {
  try {
    return store.query(sql);
  } catch (const InputError& e) {
    if (!where.empty()) throw InputError("--where", where, bare_message(e));
    throw;
  }
}

void check_campaign_known(const ResultsStore& store, const std::string& campaign) {
  const auto known = store.query("SELECT name FROM campaigns ORDER BY name");
  bool found = false;
  std::string names;
  for (const auto& row : known.rows) {
    const std::string name = text_value(row[0]).value_or("");
    found = found || name == campaign;
    names += (names.empty() ? "" : ", ") + name;
  }
  if (!found) {
    throw InputError("--campaign", campaign,
                     "no such campaign in the database (known: " +
                         (names.empty() ? std::string("none") : names) + ")");
  }
}

// The control mode and dimensionless target of a point's canonical JSON (keys written only
// when not the default, spec/point_hash.cpp): J under pressure, the stress stiffness number
// under stress, 0 under rate.
void read_control(const std::string& point_json, analysis::StoredRun& run) {
  const auto j = nlohmann::json::parse(point_json, nullptr, false);
  if (!j.is_object()) return;
  const auto mode = parse_control_mode(j.value("control", std::string("rate")));
  if (!mode) throw std::runtime_error("unknown control mode in point " + run.point_hash);
  run.control = *mode;
  const char* key = run.control == ControlMode::pressure ? "viscous_number"
                    : run.control == ControlMode::stress  ? "stress_stiffness_number"
                                                          : nullptr;
  if (key && j.contains(key) && j[key].is_number()) run.target = j[key].get<double>();
}

// One row of the done-runs statement below.
analysis::StoredRun stored_run(const std::vector<QueryValue>& row,
                               std::map<std::string, std::string>* curve_key_of) {
  analysis::StoredRun run;
  run.point_hash = text_value(row[0]).value_or("");
  run.replica = static_cast<int>(number_value(row[1]));
  run.phi = number_value(row[2]);
  run.shear_rate = number_value(row[3]);
  const double eta_f = number_value(row[4]);
  run.flags = analysis::parse_quality_flags(text_value(row[5]).value_or(""));
  const std::string point_json = text_value(row[6]).value_or("{}");
  run.replica_group = analysis::replica_group_key(point_json);
  run.history_group = analysis::history_group_key(point_json);
  run.continued = point_json.find("\"continues_from\"") != std::string::npos;
  run.eta_f = eta_f;
  read_control(point_json, run);
  (*curve_key_of)[run.point_hash] = analysis::flow_curve_key(point_json);
  if (const auto analysis_json = text_value(row[7])) {
    run.run = analysis::run_rheology_from_json(*analysis_json, run.shear_rate, eta_f);
    // A store written before error_uncertain existed reads as today's (analysis/analysis_record.h).
    run.flags = analysis::stored_run_flags(run.flags, *analysis_json);
  } else {  // no analysis record: eta_r alone
    run.run.quantities = {};
    for (auto m : analysis::kRheologyQuantityMembers) run.run.quantities.*m = {kNaN, kNaN};
    run.run.quantities.eta_r = {number_value(row[8]), number_value(row[9])};
  }
  run.run.steady_state.no_plateau = run.flags.count(analysis::QualityFlag::kNoPlateau) > 0;
  run.run.steady_state.error_uncertain =
      run.flags.count(analysis::QualityFlag::kErrorUncertain) > 0;
  return run;
}

}  // namespace

FlowCurveSelection select_flow_curve_runs(const ResultsStore& store, const std::string& campaign,
                                          const std::string& where) {
  if (!where.empty()) check_where_condition(where);  // it is pasted into the statements
  if (!campaign.empty()) check_campaign_known(store, campaign);
  const std::string selected = "SELECT * FROM results WHERE 1" +
                               (campaign.empty() ? "" : " AND campaign = " + sql_quote(campaign)) +
                               (where.empty() ? "" : " AND (" + where + ")");

  FlowCurveSelection s;
  const auto counts = query_with_where(
      store, where,
      "SELECT status, count(DISTINCT point_hash) FROM (" + selected +
          ") WHERE status != 'done' GROUP BY status ORDER BY status");
  for (const auto& row : counts.rows) {
    s.not_done[text_value(row[0]).value_or("?")] =
        static_cast<std::int64_t>(number_value(row[1]));
  }

  const auto rows = query_with_where(
      store, where,
      "SELECT r.point_hash, r.replica, r.phi, r.shear_rate, p.fluid_viscosity, "
      "r.quality_flags, p.point_json, pr.analysis_json, r.eta_r, r.eta_r_err "
      "FROM (" + selected + " AND status = 'done') r "
      "JOIN points p ON p.point_hash = r.point_hash "
      "JOIN point_results pr ON pr.run_id = r.run_id "
      "ORDER BY r.phi, r.point_hash");
  for (const auto& row : rows.rows) s.runs.push_back(stored_run(row, &s.curve_key_of));
  return s;
}

std::vector<std::string> selected_point_hashes(const FlowCurveSelection& selection) {
  std::vector<std::string> hashes;
  std::set<std::string> seen;
  for (const auto& run : selection.runs)
    if (seen.insert(run.point_hash).second) hashes.push_back(run.point_hash);
  return hashes;
}

}  // namespace rheo
