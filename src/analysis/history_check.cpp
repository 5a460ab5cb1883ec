#include "analysis/history_check.h"

#include <fmt/format.h>

#include <cmath>

namespace rheo::analysis {

std::vector<HistoryDisagreement> history_disagreements(const std::vector<FlowCurvePoint>& points,
                                                       double max_sigmas) {
  std::vector<HistoryDisagreement> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      if (points[i].history_group != points[j].history_group) continue;
      const auto& a = points[i].row.quantities.eta_r;
      const auto& b = points[j].row.quantities.eta_r;
      const double combined = std::hypot(a.std_error, b.std_error);
      if (!std::isfinite(a.mean) || !std::isfinite(b.mean) || !(combined > 0)) continue;
      const double sigmas = std::abs(a.mean - b.mean) / combined;
      if (sigmas > max_sigmas) out.push_back({i, j, sigmas});
    }
  }
  return out;
}

void flag_history_dependence(std::vector<FlowCurvePoint>& points,
                             const std::vector<HistoryDisagreement>& disagreements) {
  for (const auto& d : disagreements) {
    points[d.first].row.flags.insert(QualityFlag::kHistoryDependent);
    points[d.second].row.flags.insert(QualityFlag::kHistoryDependent);
  }
}

std::string history_disagreement_text(const std::vector<FlowCurvePoint>& points,
                                      const HistoryDisagreement& d) {
  const auto describe = [](const FlowCurvePoint& p) {
    const auto& eta = p.row.quantities.eta_r;
    return fmt::format("{} ({}, {} replica(s)): eta_r = {:.4g} +- {:.2g}", p.row.point,
                       p.continued ? "continued from a neighbour" : "own packing",
                       p.row.n_replicas, eta.mean, eta.std_error);
  };
  return fmt::format("history: at phi = {:g} the same point reached two ways disagrees by "
                     "{:.1f} combined s.e. (hysteresis; both rows flagged history_dependent): "
                     "{}; {}",
                     points[d.first].row.phi, d.sigmas, describe(points[d.first]),
                     describe(points[d.second]));
}

}  // namespace rheo::analysis
