#include "analysis/flow_curve_rows.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "analysis/replica_choice.h"
#include "analysis/uncertain_error.h"

namespace rheo::analysis {
namespace {

std::string with_reason(const char* flag, const std::string& reason) {
  return reason.empty() ? std::string(flag) : std::string(flag) + " (" + reason + ")";
}

}  // namespace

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
    std::vector<ReplicaDoubt> doubts;
    for (const StoredRun* r : members) {
      if (r->phi != first.phi || r->shear_rate != first.shear_rate) {
        throw std::invalid_argument("replicas " + first.point_hash + " and " + r->point_hash +
                                    " of one point differ in phi or shear rate");
      }
      p.point_hashes.push_back(r->point_hash);
      const bool biased = r->flags.count(QualityFlag::kNoPlateau) > 0;
      const bool uncertain = r->flags.count(QualityFlag::kErrorUncertain) > 0;
      doubts.push_back({biased, uncertain});
      for (QualityFlag f : r->flags)  // the doubts are the choice's to set
        if (f != QualityFlag::kNoPlateau && f != QualityFlag::kErrorUncertain)
          p.row.flags.insert(f);
    }
    const ReplicaChoice choice = choose_replicas(doubts);
    if (choice.no_plateau) p.row.flags.insert(QualityFlag::kNoPlateau);
    if (choice.error_uncertain) p.row.flags.insert(QualityFlag::kErrorUncertain);
    for (std::size_t i : choice.left_out) {
      const StoredRun& r = *members[i];
      p.left_out.push_back(
          {r.point_hash, with_reason("no_plateau", r.run.steady_state.no_plateau_reason)});
    }
    std::vector<RunRheology> replica_runs;
    for (std::size_t i : choice.used) {
      RunRheology run = members[i]->run;
      if (doubts[i].error_uncertain) {
        const SteadyStateEstimate& ss = run.steady_state;
        const double factor = uncertain_error_factor(ss.n_retained, ss.n_effective);
        run.quantities = with_errors_scaled(run.quantities, factor);
        p.inflated.push_back({members[i]->point_hash, factor,
                              with_reason("error_uncertain", ss.error_uncertain_reason)});
      }
      replica_runs.push_back(std::move(run));
    }
    const EnsembleRheology ensemble = combine_replicas(replica_runs);
    p.row.point = first.point_hash;
    p.row.phi = first.phi;
    p.row.shear_rate = first.shear_rate;
    p.row.n_replicas = ensemble.n_replicas;
    p.row.quantities = ensemble.quantities;
    p.row.control = first.control;
    p.row.target = first.target;
    p.row.eta_f = first.eta_f;
    p.history_group = first.history_group;
    p.continued = first.continued;
    keyed.emplace_back(key, std::move(p));
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return std::tie(a.second.row.phi, a.second.row.shear_rate, a.second.row.target, a.first) <
           std::tie(b.second.row.phi, b.second.row.shear_rate, b.second.row.target, b.first);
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

ControlMode selection_control_mode(const std::vector<StoredRun>& runs) {
  std::set<std::string> modes;
  for (const StoredRun& r : runs) modes.insert(to_string(r.control));
  if (modes.size() > 1) {
    std::string list;
    for (const std::string& m : modes) list += (list.empty() ? "" : ", ") + m;
    throw std::invalid_argument("the selected points mix control modes (" + list + ")");
  }
  return runs.empty() ? ControlMode::rate : runs.front().control;
}

std::vector<FitPointOutcome> fit_point_outcomes(const std::vector<FlowCurvePoint>& points,
                                                const FitResult& fit) {
  std::vector<FitPointOutcome> outcomes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    FitPointOutcome o;
    const bool used = std::find(fit.used.begin(), fit.used.end(), i) != fit.used.end();
    o.used = used;
    if (!used) {
      const auto ex = std::find_if(fit.excluded.begin(), fit.excluded.end(),
                                   [&](const ExcludedPoint& e) { return e.index == i; });
      o.reason = ex != fit.excluded.end() ? ex->reason
                                          : "not fitted: " + (fit.message.empty()
                                                                   ? std::string("no fit")
                                                                   : fit.message);
    }
    for (const std::string& hash : points[i].point_hashes) {
      FitPointOutcome replica = o;
      replica.point_hash = hash;
      for (const LeftOutReplica& l : points[i].left_out) {
        if (l.point_hash != hash) continue;
        replica.used = false;
        replica.reason = "left out of the point's mean: " + l.reason;
      }
      outcomes.push_back(std::move(replica));
    }
  }
  return outcomes;
}

}  // namespace rheo::analysis
