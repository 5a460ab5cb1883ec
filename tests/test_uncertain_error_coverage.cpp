// The inflation of an uncertain error (uncertain_error.h) does what docs/analysis.md says:
// on the stationary AR(1) runs the estimator flags error_uncertain, the stated error covers
// the true mean less often than a 1-sigma interval should, the inflated one about as often
// or more.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/steady_state.h"
#include "analysis/uncertain_error.h"
#include "synthetic_stress.h"

namespace rheo::analysis {
namespace {

TEST(UncertainErrorCoverage, InflatedErrorsCoverTheMeanOfUnresolvedRuns) {
  // The regime: strain 3 at the tool's 0.001 output interval, correlation strain
  // 0.25 (g = 250), stationary (no transient): the true mean is 10.
  const double d_strain = 0.001, g = 250, rho = (g - 1) / (g + 1);
  const int seeds = 400;
  int flagged = 0, stated = 0, inflated = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    testing::Gaussian normal(90000 + seed);
    std::vector<double> strain, y;
    double x = normal();
    for (int i = 0; i <= 3000; ++i) {
      strain.push_back(d_strain * i);
      y.push_back(10 + x);
      x = rho * x + std::sqrt(1 - rho * rho) * normal();
    }
    const SteadyStateEstimate e = estimate_steady_state(strain, y);
    if (e.no_plateau || !e.error_uncertain) continue;
    ++flagged;
    const double deviation = std::abs(e.mean - 10);
    stated += deviation < e.std_error;
    inflated += deviation < e.std_error * uncertain_error_factor(e.n_retained, e.n_effective);
  }
  const double stated_coverage = double(stated) / flagged;
  const double inflated_coverage = double(inflated) / flagged;
  std::printf("%d of %d runs error_uncertain; 1-sigma coverage stated %.2f, inflated %.2f\n",
              flagged, seeds, stated_coverage, inflated_coverage);
  // About one run in seven is flagged (1000 seeds: 138): enough for a coverage to +-0.05.
  ASSERT_GE(flagged, 40);
  // 1000 seeds gave 0.66 stated and 0.85 inflated (docs/analysis.md); these 400 give 0.67
  // and 0.79 of 58 runs. The bounds are ~2.5 binomial sigma (0.055) around the 1000-seed
  // values; the upper one keeps the inflation from being absurdly wide (doubling the error
  // gave 0.97), and the paired gain (~0.19, sigma 0.05) must be there.
  EXPECT_LT(stated_coverage, 0.80);
  EXPECT_GE(inflated_coverage, 0.72);
  EXPECT_LE(inflated_coverage, 0.96);
  EXPECT_GT(inflated_coverage, stated_coverage + 0.05);
}

}  // namespace
}  // namespace rheo::analysis
