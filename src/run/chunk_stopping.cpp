#include "run/chunk_stopping.h"

#include <algorithm>
#include <cmath>

namespace rheo {

ChunkDecision decide_after_chunk(const ChunkState& state, const ChunkRule& rule, double strain_step) {
  ChunkDecision d;
  const double window = state.strain - state.cut_strain;
  // A drift and an unresolved correlation time both keep the run going: neither error is
  // one to stop on.
  const bool error_known =
      std::isfinite(state.relative_error) && !state.no_plateau && !state.error_uncertain;
  if (error_known && state.relative_error <= rule.target_error &&
      window >= rule.min_averaging_strain * (1 - 1e-9)) {
    d.stop = true;
    d.reason = "target_error_met";
    return d;
  }
  if (state.strain + 0.5 * strain_step >= rule.max_strain * (1 - 1e-9)) {
    d.stop = true;
    d.reason = "max_strain_reached";
    return d;
  }
  // Error ~ 1/sqrt(retained strain): the strain still needed, and at least what the
  // averaging window still lacks. Without a plateau or a resolved correlation time yet,
  // half the strain so far again.
  const double retained = std::max(window, 0.1 * state.strain);
  double needed = error_known
                      ? retained * (std::pow(state.relative_error / rule.target_error, 2) - 1)
                      : 0.5 * state.strain;
  needed = std::max(needed, rule.min_averaging_strain - window);
  // 10 % more, at least a tenth of the first chunk, at most what max_strain leaves.
  d.next_strain = std::clamp(needed * 1.1, 0.1 * rule.first_strain, rule.max_strain - state.strain);
  return d;
}

}  // namespace rheo
