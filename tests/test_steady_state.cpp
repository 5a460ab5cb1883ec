// Steady-state detection and autocorrelation-aware errors on synthetic series with a known
// transient and known AR(1) correlation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "analysis/autocorrelated_mean.h"
#include "analysis/mser.h"
#include "analysis/steady_state.h"

namespace rheo::analysis {
namespace {

struct Series {
  std::vector<double> strain, y;
};

// y = mean + amplitude exp(-strain / decay) + x, x AR(1) with lag-one correlation rho and
// stationary standard deviation sigma.
Series synthetic(unsigned seed, std::size_t n, double d_strain, double mean, double amplitude,
                 double decay, double rho, double sigma) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Series s;
  double x = sigma * normal(rng);  // start in the stationary state
  for (std::size_t i = 0; i < n; ++i) {
    const double strain = d_strain * static_cast<double>(i);
    s.strain.push_back(strain);
    s.y.push_back(mean + amplitude * std::exp(-strain / decay) + x);
    x = rho * x + std::sqrt(1 - rho * rho) * sigma * normal(rng);
  }
  return s;
}

double analytic_error(double sigma, double rho, std::size_t n) {
  return sigma * std::sqrt((1 + rho) / ((1 - rho) * static_cast<double>(n)));
}

TEST(AutocorrelatedMean, StatisticalInefficiencyOfAr1) {
  const double rho = 0.9;  // g = (1 + rho) / (1 - rho) = 19
  double g_sum = 0;
  const int seeds = 50;
  for (int seed = 0; seed < seeds; ++seed) {
    const Series s = synthetic(1000 + seed, 4000, 0.005, 0, 0, 1, rho, 1.0);
    g_sum += autocorrelated_mean(s.y).statistical_inefficiency;
  }
  // One estimate scatters by ~sqrt(2(2W+1)/n) ~ 22 %; the mean of 50 by ~3 %.
  EXPECT_NEAR(g_sum / seeds, 19.0, 0.08 * 19.0);
}

TEST(AutocorrelatedMean, WhiteNoiseHasUnitInefficiency) {
  const Series s = synthetic(7, 20000, 0.001, 3, 0, 1, 0.0, 2.0);
  const AutocorrelatedMean m = autocorrelated_mean(s.y);
  EXPECT_NEAR(m.statistical_inefficiency, 1.0, 0.1);
  EXPECT_NEAR(m.std_error, 2.0 / std::sqrt(20000.0), 0.1 * 2.0 / std::sqrt(20000.0));
  EXPECT_TRUE(m.window_converged);
}

TEST(AutocorrelatedMean, ConstantAndTinySeries) {
  const std::vector<double> constant(100, 4.2);
  const AutocorrelatedMean c = autocorrelated_mean(constant);
  EXPECT_NEAR(c.mean, 4.2, 1e-12);
  EXPECT_NEAR(c.std_error, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(autocorrelated_mean(std::vector<double>{}).mean));
  EXPECT_TRUE(std::isinf(autocorrelated_mean(std::vector<double>{1.0}).std_error));
}

TEST(Autocovariance, MatchesDirectSum) {
  const Series s = synthetic(3, 257, 0.01, 1, 0, 1, 0.5, 1.0);
  const std::vector<double> c = autocovariance(s.y.data(), s.y.size(), 10);
  double mean = 0;
  for (double v : s.y) mean += v;
  mean /= static_cast<double>(s.y.size());
  for (std::size_t t = 0; t <= 10; ++t) {
    double direct = 0;
    for (std::size_t i = 0; i + t < s.y.size(); ++i)
      direct += (s.y[i] - mean) * (s.y[i + t] - mean);
    EXPECT_NEAR(c[t], direct / static_cast<double>(s.y.size()), 1e-12);
  }
}

TEST(Mser, FindsTheEndOfAStep) {
  // 100 samples offset by +5, then 900 at 0 with small noise: MSER cuts at the step (or a
  // few batches later, where dropping a batch happens to lower the statistic).
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0, 0.1);
  std::vector<double> y;
  for (int i = 0; i < 1000; ++i) y.push_back((i < 100 ? 5.0 : 0.0) + normal(rng));
  const MserCut cut = mser_truncation(y, 0, 500, 5);
  EXPECT_GE(cut.cut, 100u);
  EXPECT_LE(cut.cut, 150u);
  EXPECT_FALSE(cut.at_upper_limit);
  EXPECT_EQ(mser_truncation(y, 200, 500, 5).cut, 200u);  // the minimum is honoured
}

// The core requirement: right mean, and an error bar that means what it says.
TEST(SteadyState, Ar1WithTransientHasHonestErrors) {
  const double mean = 10, sigma = 1, rho = 0.9;
  const int seeds = 200;
  int within1 = 0, within2 = 0, flagged = 0;
  double bias_sum = 0, se_ratio_sum = 0, sq_dev = 0, analytic_sum = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    // Fast transient (decay 0.3 strain) of 5 sigma, 4000 samples over 20 strain units.
    const Series s = synthetic(seed, 4000, 0.005, mean, 5 * sigma, 0.3, rho, sigma);
    const SteadyStateEstimate e = estimate_steady_state(s.strain, s.y);
    ASSERT_GE(e.cut_strain, 1.0);
    ASSERT_LE(e.cut_index, 2000u);
    const double dev = e.mean - mean;
    bias_sum += dev;
    sq_dev += dev * dev;
    within1 += std::abs(dev) < e.std_error;
    within2 += std::abs(dev) < 2 * e.std_error;
    flagged += e.no_plateau;
    const double analytic = analytic_error(sigma, rho, e.n_retained);
    se_ratio_sum += e.std_error / analytic;
    analytic_sum += analytic;
  }
  const double rms_analytic = analytic_sum / seeds;
  std::printf("coverage 1 sigma %.3f, 2 sigma %.3f; <se>/analytic %.3f; scatter/analytic %.3f;"
              " flagged %d\n", within1 / double(seeds), within2 / double(seeds),
              se_ratio_sum / seeds, std::sqrt(sq_dev / seeds) / rms_analytic, flagged);
  // Mean: unbiased to within 3 standard errors of the 200-seed average.
  EXPECT_LT(std::abs(bias_sum / seeds), 3 * rms_analytic / std::sqrt(double(seeds)));
  // Reported error close to sigma sqrt((1+rho)/((1-rho) n)) on average ...
  EXPECT_NEAR(se_ratio_sum / seeds, 1.0, 0.1);
  // ... and to the actual scatter of the estimates (200 seeds: +-5 % on the std).
  EXPECT_NEAR(std::sqrt(sq_dev / seeds) / rms_analytic, 1.0, 0.15);
  // Coverage: Gaussian 68 % / 95 %, with room for the binomial scatter of 200 seeds.
  EXPECT_GE(within1, 0.55 * seeds);
  EXPECT_LE(within1, 0.80 * seeds);
  EXPECT_GE(within2, 0.90 * seeds);
  // A stationary plateau is rarely called a drift.
  EXPECT_LE(flagged, 0.03 * seeds);
}

TEST(SteadyState, SlowTransientIsCutLaterThanTheMinimum) {
  const double mean = 10, sigma = 1, rho = 0.8;
  const int seeds = 50;
  double cut_sum = 0, bias_sum = 0, se_sum = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    // 15 sigma with decay 1.5 strain: still 2 sigma at strain 3.
    const Series s = synthetic(500 + seed, 4000, 0.005, mean, 15 * sigma, 1.5, rho, sigma);
    const SteadyStateEstimate e = estimate_steady_state(s.strain, s.y);
    cut_sum += e.cut_strain;
    bias_sum += e.mean - mean;
    se_sum += e.std_error;
  }
  EXPECT_GT(cut_sum / seeds, 3.0);
  // MSER stops where the transient is comparable to the noise of one batch, so a tail of
  // about (amplitude at the cut) x decay / span remains: here ~0.1, against 0.61 had we cut
  // at the minimum strain 1 (15 * 1.5 * exp(-1/1.5) / 19). Require most of it removed.
  const double bias_at_minimum = 15 * sigma * 1.5 * std::exp(-1 / 1.5) / 19;
  EXPECT_LT(std::abs(bias_sum / seeds), 0.25 * bias_at_minimum);
  EXPECT_LT(std::abs(bias_sum / seeds), 2.0 * se_sum / seeds);
}

TEST(SteadyState, CutRespectsMinimumStrainAndHalfSeries) {
  const Series s = synthetic(11, 1000, 0.01, 5, 0, 1, 0.5, 1);
  SteadyStateOptions o;
  o.min_transient_strain = 2.5;
  const SteadyStateEstimate e = estimate_steady_state(s.strain, s.y, o);
  EXPECT_GE(e.cut_strain, 2.5);
  EXPECT_LE(e.cut_index, 500u);
  // Minimum beyond half the series: the minimum wins, and the estimate says so.
  o.min_transient_strain = 7.0;
  const SteadyStateEstimate late = estimate_steady_state(s.strain, s.y, o);
  EXPECT_GE(late.cut_strain, 7.0);
  EXPECT_TRUE(late.cut_at_limit);
}

TEST(SteadyState, RampHasNoPlateau) {
  for (int seed = 0; seed < 20; ++seed) {
    Series s = synthetic(300 + seed, 3000, 0.001, 10, 0, 1, 0.9, 1);
    for (std::size_t i = 0; i < s.y.size(); ++i) s.y[i] += 4.0 * s.strain[i];  // +12 over 3
    const SteadyStateEstimate e = estimate_steady_state(s.strain, s.y);
    EXPECT_TRUE(e.no_plateau) << "seed " << seed;
    EXPECT_NE(e.no_plateau_reason.find("drift"), std::string::npos) << e.no_plateau_reason;
    EXPECT_NEAR(e.trend_slope, 4.0, 5 * e.trend_slope_error);
  }
}

TEST(SteadyState, TooFewIndependentSamplesMakeTheErrorUncertain) {
  // rho = 0.995: g ~ 400 samples, 1000 retained samples are ~2 independent ones. The series
  // is stationary: its mean is valid, its error a lower bound (error_uncertain, not a
  // biased no_plateau; until issue 20 both were no_plateau).
  const Series s = synthetic(5, 2000, 0.001, 10, 0, 1, 0.995, 1);
  const SteadyStateEstimate e = estimate_steady_state(s.strain, s.y);
  EXPECT_FALSE(e.no_plateau) << e.no_plateau_reason;
  EXPECT_TRUE(e.error_uncertain);
  EXPECT_NE(e.error_uncertain_reason.find("autocorrelation time unresolved"), std::string::npos);
  EXPECT_TRUE(e.no_plateau_reason.empty());
}

TEST(SteadyState, ReasonsAreSortedIntoTheTwoKindsOfDoubt) {
  EXPECT_TRUE(is_error_uncertainty_reason("autocorrelation time unresolved"));
  EXPECT_TRUE(is_error_uncertainty_reason("fewer than 5 independent samples"));
  EXPECT_TRUE(is_error_uncertainty_reason("fewer than 12 independent samples"));
  for (const char* biased : {"significant drift", "shorter than the minimum transient",
                             "too few samples after the cut", "non-finite values",
                             "empty series", "fewer than", ""})
    EXPECT_FALSE(is_error_uncertainty_reason(biased)) << biased;
}

TEST(SteadyState, BadInput) {
  EXPECT_THROW(estimate_steady_state({0, 1}, {1}), std::invalid_argument);
  EXPECT_THROW(estimate_steady_state({0, 2, 1}, {1, 1, 1}), std::invalid_argument);
  Series s = synthetic(1, 500, 0.01, 1, 0, 1, 0.2, 1);
  s.y[300] = NAN;
  const SteadyStateEstimate e = estimate_steady_state(s.strain, s.y);
  EXPECT_TRUE(e.no_plateau);
  EXPECT_TRUE(std::isnan(e.mean));
  const SteadyStateEstimate none = estimate_steady_state({}, {});
  EXPECT_TRUE(none.no_plateau);
  // Ends before the minimum strain 1: flagged, but the second half still gives a number.
  std::vector<double> short_strain, short_y;
  for (int i = 0; i < 100; ++i) {
    short_strain.push_back(0.001 * i);
    short_y.push_back(i < 50 ? 0.0 : 2.0);
  }
  const SteadyStateEstimate brief = estimate_steady_state(short_strain, short_y);
  EXPECT_TRUE(brief.no_plateau);
  EXPECT_NE(brief.no_plateau_reason.find("minimum transient"), std::string::npos);
  EXPECT_EQ(brief.cut_index, 50u);
  EXPECT_DOUBLE_EQ(brief.mean, 2.0);
}

}  // namespace
}  // namespace rheo::analysis
