// The per-phi thickening summary: grouping, stress order, thickening ratio with its
// error, and S-curve detection on synthetic flow curves.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/thickening_summary.h"

namespace rheo::analysis {
namespace {

ThickeningPoint point(double phi, double s, double eta, double eta_err, double rate,
                      double rate_err, double friction = NAN) {
  return {phi, s, eta, eta_err, rate, rate_err, friction};
}

TEST(ThickeningSummary, GroupsByRoundedPhiAndSortsByStress) {
  const std::vector<ThickeningPoint> pts = {
      point(0.55, 10, 40, 2, 0.25, 0.01, 0.6),
      point(0.50, 1, 10, 0.5, 0.1, 0.005, 0.1),
      point(0.55 + 3e-11, 0.1, 20, 1, 0.005, 0.0003, 0.05),  // same phi after rounding
      point(NAN, 1, 10, 1, 0.1, 0.01),                       // skipped
      point(0.55, 1, 25, 1, 0.04, 0.002, 0.3),
  };
  const ThickeningSummaries s = summarise_thickening(pts);
  ASSERT_EQ(s.by_phi.size(), 2u);
  EXPECT_EQ(s.skipped, std::vector<std::size_t>{3});
  EXPECT_EQ(s.by_phi[0].phi, 0.50);
  EXPECT_EQ(s.by_phi[0].distinct_stresses, 1u);
  EXPECT_TRUE(std::isnan(s.by_phi[0].thickening_ratio));  // one stress: no ratio

  const ThickeningSummary& g = s.by_phi[1];
  EXPECT_EQ(g.points, (std::vector<std::size_t>{2, 4, 0}));
  EXPECT_EQ(g.stress_low, 0.1);
  EXPECT_EQ(g.stress_high, 10);
  EXPECT_EQ(g.eta_r_low, 20);
  EXPECT_EQ(g.eta_r_high, 40);
  EXPECT_EQ(g.frictional_fraction_low, 0.05);
  EXPECT_EQ(g.frictional_fraction_high, 0.6);
  // 40/20 = 2; relative errors 1/20 and 2/40 add in quadrature: 2 * sqrt(2) * 0.05.
  EXPECT_DOUBLE_EQ(g.thickening_ratio, 2.0);
  EXPECT_NEAR(g.thickening_ratio_err, 2 * std::sqrt(2.0) * 0.05, 1e-15);
  EXPECT_FALSE(g.s_shaped);  // the rate rises: 0.005, 0.04, 0.25
  EXPECT_TRUE(std::isnan(g.s_shape_stress_low));
}

// gamma_dot = s / eta_r for a continuous thickening (eta_r grows slower than s): monotonic.
TEST(ThickeningSummary, MonotonicFlowCurveIsNotSShaped) {
  std::vector<ThickeningPoint> pts;
  for (int k = 0; k < 12; ++k) {
    const double s = 0.01 * std::pow(10.0, k / 3.0);
    const double eta = 10 + 40 / (1 + 1 / s);  // rises 4x, slope < 1 everywhere
    pts.push_back(point(0.52, s, eta, 0.03 * eta, s / eta, 0.03 * s / eta));
  }
  const ThickeningSummary g = summarise_thickening(pts).by_phi.at(0);
  EXPECT_FALSE(g.s_shaped);
  EXPECT_NEAR(g.thickening_ratio, pts.back().eta_r / pts.front().eta_r, 1e-12);
  EXPECT_GT(g.thickening_ratio, 3);
}

// A dip of the rate between two stress neighbours: beyond 2 combined errors it is an S,
// within them it is noise.
TEST(ThickeningSummary, DipBeyondTwoSigmaIsSShaped) {
  const std::vector<double> s = {0.1, 0.3, 1, 3, 10, 30};
  const std::vector<double> rate = {0.010, 0.030, 0.060, 0.050, 0.045, 0.120};
  const auto curve = [&](double err) {
    std::vector<ThickeningPoint> pts;
    for (std::size_t k = 0; k < s.size(); ++k)
      pts.push_back(point(0.56, s[k], s[k] / rate[k], 1, rate[k], err));
    return summarise_thickening(pts).by_phi.at(0);
  };
  // The rate falls 0.010 (1 -> 3), 0.005 (3 -> 10), 0.015 (1 -> 10). err 0.002 (combined
  // 0.00283): 1 -> 3 and 1 -> 10 count, 3 -> 10 alone would not; the range spans 1 to 10.
  const ThickeningSummary a = curve(0.002);
  EXPECT_TRUE(a.s_shaped);
  EXPECT_EQ(a.s_shape_stress_low, 1);
  EXPECT_EQ(a.s_shape_stress_high, 10);
  // err 0.004 (combined 0.00566): no neighbour step counts, but 1 -> 10 does (0.015 > 0.0113):
  // a turn spread over two steps is still a turn.
  const ThickeningSummary b = curve(0.004);
  EXPECT_TRUE(b.s_shaped);
  EXPECT_EQ(b.s_shape_stress_low, 1);
  EXPECT_EQ(b.s_shape_stress_high, 10);
  // err 0.008: 0.015 < 2 x 0.0113, noise.
  EXPECT_FALSE(curve(0.008).s_shaped);
  // Replicas at one stress with different rates are not a decrease with the stress.
  std::vector<ThickeningPoint> replicas = {point(0.5, 1, 10, 1, 0.2, 0.001),
                                           point(0.5, 1, 20, 1, 0.05, 0.001)};
  EXPECT_FALSE(summarise_thickening(replicas).by_phi.at(0).s_shaped);
}

TEST(ThickeningSummary, EmptyInput) {
  const ThickeningSummaries s = summarise_thickening({});
  EXPECT_TRUE(s.by_phi.empty());
  EXPECT_TRUE(s.skipped.empty());
}

}  // namespace
}  // namespace rheo::analysis
