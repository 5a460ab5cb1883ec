#pragma once
// Hysteresis in a flow curve (docs/numerics.md, "Warm starts"): rows of the same point
// (history_group_key equal) reached by different histories, such as a chain going up in
// phi and one coming down, or a warm and a fresh start, must agree within their errors.
// Those that do not are reported and flagged history_dependent, never averaged silently.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/flow_curve_rows.h"

namespace rheo::analysis {

// Rows further apart than this many combined standard errors disagree.
inline constexpr double kMaxHistorySigmas = 2.0;

struct HistoryDisagreement {
  std::size_t first = 0, second = 0;  // indices into the points, first < second
  double sigmas = 0;                  // |eta_r1 - eta_r2| / sqrt(err1^2 + err2^2)
};

// Every pair of rows with the same history group and finite eta_r and errors that differ
// by more than max_sigmas combined standard errors, in index order.
std::vector<HistoryDisagreement> history_disagreements(const std::vector<FlowCurvePoint>& points,
                                                       double max_sigmas = kMaxHistorySigmas);

// Adds history_dependent to the rows of each disagreement.
void flag_history_dependence(std::vector<FlowCurvePoint>& points,
                             const std::vector<HistoryDisagreement>& disagreements);

// One line for the report: phi, both rows (point, eta_r +- error, how each started) and
// the distance in sigmas.
std::string history_disagreement_text(const std::vector<FlowCurvePoint>& points,
                                      const HistoryDisagreement& disagreement);

}  // namespace rheo::analysis
