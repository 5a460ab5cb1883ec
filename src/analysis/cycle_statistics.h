#pragma once
// Statistics of a quantity measured once per oscillation cycle: the mean over cycles with
// a cycle-to-cycle standard error inflated for positive correlation between successive
// cycles, and the detection of leading transient cycles (docs/analysis.md, "Oscillatory
// shear").
#include <cstddef>
#include <vector>

#include "analysis/autocorrelated_mean.h"

namespace rheo::analysis {

struct CycleStatistic {
  double mean = 0;
  double std_error = 0;                 // sqrt(s^2 g / n), s^2 with n - 1; infinite for n = 1
  double lag1_correlation = 0;          // r_1 of successive cycles; 0 when n < 4
  double statistical_inefficiency = 1;  // g = (1 + r_1)/(1 - r_1) if r_1 > 0, at most n; else 1
  std::size_t n = 0;

  MeanWithError value() const { return {mean, std_error}; }
};

// Values must be finite; n = 0 gives mean 0 and an infinite error.
CycleStatistic cycle_statistic(const std::vector<double>& values);

struct TransientCycles {
  std::size_t n_dropped = 0;  // leading cycles judged transient
  bool at_limit = false;      // no cycle passed: still transient with min_reference left,
                              // or too few cycles (<= min_reference) to test at all
};

// Cycle c is transient when, in any of the series, it differs from the mean of the later
// cycles c+1 .. by more than sigmas * s * sqrt(1 + 1/n_ref) (s the sample standard
// deviation of those later cycles: the spread of a single cycle about their mean) and by
// more than absolute_floor. Cycles are dropped from the start while they are transient and
// at least min_reference later cycles remain. All series must have the same length.
TransientCycles leading_transient_cycles(const std::vector<std::vector<double>>& series,
                                         double sigmas, double absolute_floor,
                                         std::size_t min_reference = 2);

}  // namespace rheo::analysis
