#include "analysis/thickening_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ThickeningSummary summarise_group(const std::vector<ThickeningPoint>& all,
                                  std::vector<std::size_t> idx) {
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return all[a].stress < all[b].stress;
  });
  ThickeningSummary s;
  s.points = idx;
  const ThickeningPoint& lo = all[idx.front()];
  const ThickeningPoint& hi = all[idx.back()];
  s.phi = all[idx.front()].phi;
  s.stress_low = lo.stress;
  s.stress_high = hi.stress;
  s.eta_r_low = lo.eta_r, s.eta_r_low_err = lo.eta_r_err;
  s.eta_r_high = hi.eta_r, s.eta_r_high_err = hi.eta_r_err;
  s.frictional_fraction_low = lo.frictional_fraction;
  s.frictional_fraction_high = hi.frictional_fraction;
  s.distinct_stresses = 1;
  for (std::size_t k = 1; k < idx.size(); ++k)
    s.distinct_stresses += all[idx[k]].stress > all[idx[k - 1]].stress;
  if (s.distinct_stresses >= 2) {
    s.thickening_ratio = hi.eta_r / lo.eta_r;
    const double rl = lo.eta_r_err / lo.eta_r, rh = hi.eta_r_err / hi.eta_r;
    s.thickening_ratio_err = std::abs(s.thickening_ratio) * std::sqrt(rl * rl + rh * rh);
  } else {
    s.thickening_ratio = kNaN;
    s.thickening_ratio_err = 0;
  }
  s.s_shape_stress_low = s.s_shape_stress_high = kNaN;
  // Any higher stress that flows slower than a lower one, not only a stress-neighbour: a
  // turn spread over several points (each step within its errors) is still a turn. Its
  // range is the most significant such pair's: the rate's peak and trough, where the
  // branch with dgamma/dsigma < 0 begins and ends.
  double best = 0;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    for (std::size_t j = i + 1; j < idx.size(); ++j) {
      const ThickeningPoint& a = all[idx[i]];
      const ThickeningPoint& b = all[idx[j]];
      if (!(b.stress > a.stress)) continue;  // replicas at one stress say nothing of dgamma/dsigma
      const double drop = a.shear_rate - b.shear_rate;
      const double err = std::hypot(a.shear_rate_err, b.shear_rate_err);
      if (!(drop > 2 * err)) continue;  // NaN rates or errors never make an S
      s.s_shaped = true;
      const double significance = err > 0 ? drop / err : INFINITY;
      if (significance > best || s.s_shape_stress_low != s.s_shape_stress_low) {
        best = significance;
        s.s_shape_stress_low = a.stress;
        s.s_shape_stress_high = b.stress;
      }
    }
  }
  return s;
}

}  // namespace

ThickeningSummaries summarise_thickening(const std::vector<ThickeningPoint>& points) {
  ThickeningSummaries out;
  std::map<long long, std::vector<std::size_t>> groups;  // ordered by rounded phi
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ThickeningPoint& p = points[i];
    if (!std::isfinite(p.phi) || !std::isfinite(p.stress)) {
      out.skipped.push_back(i);
      continue;
    }
    groups[std::llround(p.phi * 1e9)].push_back(i);
  }
  for (const auto& group : groups) out.by_phi.push_back(summarise_group(points, group.second));
  return out;
}

}  // namespace rheo::analysis
