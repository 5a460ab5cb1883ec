#include "analysis/cycle_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rheo::analysis {

namespace {

struct MeanAndSpread {
  double mean = 0, sd = 0;  // sd with n - 1
};

MeanAndSpread mean_and_spread(const std::vector<double>& v, std::size_t from) {
  MeanAndSpread r;
  const std::size_t n = v.size() - from;
  for (std::size_t i = from; i < v.size(); ++i) r.mean += v[i];
  r.mean /= static_cast<double>(n);
  double ss = 0;
  for (std::size_t i = from; i < v.size(); ++i) ss += (v[i] - r.mean) * (v[i] - r.mean);
  r.sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0;
  return r;
}

}  // namespace

CycleStatistic cycle_statistic(const std::vector<double>& values) {
  CycleStatistic s;
  s.n = values.size();
  if (s.n < 2) {
    s.mean = s.n == 1 ? values[0] : 0;
    s.std_error = std::numeric_limits<double>::infinity();
    return s;
  }
  const MeanAndSpread m = mean_and_spread(values, 0);
  s.mean = m.mean;
  // Lag-one correlation of successive cycles (biased 1/n autocovariances, as in
  // autocorrelated_mean); with fewer than 4 cycles it is pure noise and is not used.
  if (s.n >= 4 && m.sd > 0) {
    double c0 = 0, c1 = 0;
    for (std::size_t i = 0; i < s.n; ++i) c0 += (values[i] - m.mean) * (values[i] - m.mean);
    for (std::size_t i = 0; i + 1 < s.n; ++i)
      c1 += (values[i] - m.mean) * (values[i + 1] - m.mean);
    s.lag1_correlation = c1 / c0;
  }
  // An AR(1) process with lag-one correlation r has g = (1 + r)/(1 - r). Only positive
  // correlation inflates the error (a negative r_1 of a few cycles is mostly noise), and
  // never beyond g = n: the cycles cannot count as fewer than one independent value.
  if (s.lag1_correlation > 0) {
    const double r = s.lag1_correlation;
    s.statistical_inefficiency = r < 1 ? (1 + r) / (1 - r) : static_cast<double>(s.n);
    s.statistical_inefficiency =
        std::min(s.statistical_inefficiency, static_cast<double>(s.n));
  }
  s.std_error = m.sd * std::sqrt(s.statistical_inefficiency / static_cast<double>(s.n));
  return s;
}

TransientCycles leading_transient_cycles(const std::vector<std::vector<double>>& series,
                                         double sigmas, double absolute_floor,
                                         std::size_t min_reference) {
  TransientCycles result;
  if (series.empty()) return result;
  const std::size_t n = series.front().size();
  min_reference = std::max<std::size_t>(min_reference, 2);  // a spread needs two cycles
  std::size_t c = 0;
  bool steady_found = false;
  for (; c + min_reference < n; ++c) {
    bool transient = false;
    for (const std::vector<double>& v : series) {
      const MeanAndSpread ref = mean_and_spread(v, c + 1);
      const double n_ref = static_cast<double>(n - c - 1);
      const double deviation = std::abs(v[c] - ref.mean);
      if (deviation > sigmas * ref.sd * std::sqrt(1 + 1 / n_ref) &&
          deviation > absolute_floor)
        transient = true;
    }
    if (!transient) {
      steady_found = true;
      break;
    }
  }
  result.n_dropped = c;
  result.at_limit = !steady_found;
  return result;
}

}  // namespace rheo::analysis
