#include "analysis/flow_curve_rows.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace rheo::analysis {

std::vector<FlowCurvePoint> group_replicas(const std::vector<StoredRun>& runs) {
  std::map<std::string, std::vector<const StoredRun*>> groups;
  std::set<std::string> seen;
  for (const StoredRun& r : runs) {
    if (!seen.insert(r.point_hash).second) continue;
    groups[r.replica_group].push_back(&r);
  }

  std::vector<std::pair<std::string, FlowCurvePoint>> keyed;
  for (auto& [key, members] : groups) {
    std::sort(members.begin(), members.end(), [](const StoredRun* a, const StoredRun* b) {
      return std::tie(a->replica, a->point_hash) < std::tie(b->replica, b->point_hash);
    });
    const StoredRun& first = *members.front();
    FlowCurvePoint p;
    std::vector<RunRheology> replica_runs;
    for (const StoredRun* r : members) {
      if (r->phi != first.phi || r->shear_rate != first.shear_rate) {
        throw std::invalid_argument("replicas " + first.point_hash + " and " + r->point_hash +
                                    " of one point differ in phi or shear rate");
      }
      p.point_hashes.push_back(r->point_hash);
      replica_runs.push_back(r->run);
      p.row.flags.insert(r->flags.begin(), r->flags.end());
    }
    const EnsembleRheology ensemble = combine_replicas(replica_runs);
    if (ensemble.any_no_plateau) p.row.flags.insert(QualityFlag::kNoPlateau);
    p.row.point = first.point_hash;
    p.row.phi = first.phi;
    p.row.shear_rate = first.shear_rate;
    p.row.n_replicas = ensemble.n_replicas;
    p.row.quantities = ensemble.quantities;
    keyed.emplace_back(key, std::move(p));
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return std::tie(a.second.row.phi, a.second.row.shear_rate, a.first) <
           std::tie(b.second.row.phi, b.second.row.shear_rate, b.first);
  });
  std::vector<FlowCurvePoint> points;
  for (auto& [key, p] : keyed) points.push_back(std::move(p));
  return points;
}

std::vector<FlowCurveRow> flow_curve_rows(const std::vector<FlowCurvePoint>& points) {
  std::vector<FlowCurveRow> rows;
  for (const FlowCurvePoint& p : points) rows.push_back(p.row);
  return rows;
}

std::vector<FitPointOutcome> fit_point_outcomes(const std::vector<FlowCurvePoint>& points,
                                                const FitResult& fit) {
  std::vector<FitPointOutcome> outcomes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    FitPointOutcome o;
    o.used = std::find(fit.used.begin(), fit.used.end(), i) != fit.used.end();
    if (!o.used) {
      const auto ex = std::find_if(fit.excluded.begin(), fit.excluded.end(),
                                   [&](const ExcludedPoint& e) { return e.index == i; });
      o.reason = ex != fit.excluded.end() ? ex->reason
                                          : "not fitted: " + (fit.message.empty()
                                                                   ? std::string("no fit")
                                                                   : fit.message);
    }
    for (const std::string& hash : points[i].point_hashes) {
      o.point_hash = hash;
      outcomes.push_back(o);
    }
  }
  return outcomes;
}

}  // namespace rheo::analysis
