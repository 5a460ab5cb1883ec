// Shear-reversal analysis on eta_r(gamma) = eta_s (1 - A exp(-gamma / g0)): the minimum, the
// recovery strain g0 ln(A / (1 - f)) and the plateau analytically, and noisy replicas whose
// errors match the noise put in.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "analysis/reversal_response.h"
#include "synthetic_stress.h"

namespace rheo::analysis {
namespace {

constexpr double kEtaS = 5.0, kDip = 0.6, kG0 = 0.5, kStep = 0.001, kLast = 10.0;

double recovery_curve(double gamma) { return kEtaS * (1 - kDip * std::exp(-gamma / kG0)); }

ReversalInput curve_input(std::size_t replicas, double noise, std::uint64_t seed) {
  ReversalInput in;
  testing::Gaussian normal(seed);
  const auto n = static_cast<std::size_t>(std::llround(kLast / kStep)) + 1;
  for (std::size_t i = 0; i < n; ++i) in.strain.push_back(kStep * static_cast<double>(i));
  in.eta_r.assign(replicas, {});
  for (auto& y : in.eta_r)
    for (double g : in.strain) y.push_back(recovery_curve(g) + noise * normal());
  in.steady = {kEtaS, 0.01};
  return in;
}

TEST(ReversalResponse, AnalyticRecoveryCurve) {
  const ReversalInput in = curve_input(1, 0, 1);
  const ReversalResponse r = analyse_reversal(in);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.single_replica);
  // The minimum is the first sample, exactly eta_s (1 - A).
  EXPECT_EQ(r.minimum_strain.mean, 0.0);
  EXPECT_NEAR(r.minimum.mean, kEtaS * (1 - kDip), 1e-14);
  // Linear interpolation between samples h apart errs by at most h^2 y'' / (8 y') =
  // h^2 / (8 g0) = 2.5e-7 in strain here.
  const double f = 0.9;
  EXPECT_NEAR(r.recovery_threshold, f * kEtaS, 1e-15);
  EXPECT_TRUE(r.replicas[0].recovered);
  EXPECT_FALSE(r.not_recovered);
  EXPECT_NEAR(r.recovery_strain.mean, kG0 * std::log(kDip / (1 - f)), 3e-7);
  EXPECT_FALSE(r.plateau_before_recovery);
  // Plateau from strain 5 (half the record): eta_s up to the exponential tail, whose mean
  // over [5, 10] is A g0 e^{-10} / 5 = 2.7e-6 relative; the sample mean is that of the
  // 5001 samples there, to round-off.
  EXPECT_EQ(r.plateau_start, 5.0);
  double sample_mean = 0;
  for (std::size_t i = 5000; i < in.strain.size(); ++i)
    sample_mean += recovery_curve(in.strain[i]) / 5001.0;
  EXPECT_NEAR(r.plateau.mean, sample_mean, 1e-13);
  EXPECT_NEAR(r.plateau.mean, kEtaS, 3e-6 * kEtaS);
  EXPECT_NEAR(r.plateau_difference, sample_mean - kEtaS, 1e-13);
  EXPECT_LT(std::abs(r.plateau_difference_sigmas), 0.01);  // steady error 0.01
  // The mean curve is the input, its error the plateau's (tiny) scatter.
  EXPECT_EQ(r.mean, in.eta_r[0]);
  EXPECT_LT(r.std_error[0], 1e-4);
}

TEST(ReversalResponse, RecoveryFractionAndPlateauStartAreOptions) {
  ReversalOptions options;
  options.recovery_fraction = 0.5;  // A = 0.6 > 0.5: g0 ln(1.2)
  options.plateau_start_strain = 8;
  const ReversalResponse r = analyse_reversal(curve_input(1, 0, 1), options);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_NEAR(r.recovery_strain.mean, kG0 * std::log(kDip / 0.5), 3e-7);
  EXPECT_EQ(r.plateau_start, 8.0);
  options.recovery_fraction = 0.3;  // never below 0.4 eta_s: recovered from the start
  const ReversalResponse never = analyse_reversal(curve_input(1, 0, 1), options);
  EXPECT_EQ(never.recovery_strain.mean, 0.0);
  EXPECT_TRUE(never.replicas[0].recovered);
}

TEST(ReversalResponse, NoisyReplicasGiveErrorsOfTheNoise) {
  // 8 replicas, white noise 0.2 per sample, smoothed over w = 0.1 (101 samples): smoothed
  // noise 0.2 / sqrt(101) = 0.02. Over 8 replicas:
  //  - the pointwise error of the mean curve is 0.2 / sqrt(8) = 0.071 on average (its
  //    estimate from 8 values scatters by 27 % per point, by < 1 % averaged over 10^4);
  //  - the recovery strain scatters by 0.02 / y' = 0.02 g0 / (eta_s (1 - f)) = 0.02;
  //  - the plateau by 0.2 / sqrt(5000 * 8) = 0.001.
  // Bounds: averages within 5 %, replica-based errors (8 values: +-25 %) within [0.5, 2]
  // of their expectation, and means within 4 of their errors.
  const double noise = 0.2;
  const ReversalInput in = curve_input(8, noise, 42);
  ReversalOptions options;
  options.smoothing_strain = 0.1;
  const ReversalResponse r = analyse_reversal(in, options);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_FALSE(r.single_replica);
  double mean_error = 0;
  for (double e : r.std_error) mean_error += e / static_cast<double>(r.std_error.size());
  // E[sample std of 8] = c4(8) sigma = 0.9650 sigma.
  EXPECT_NEAR(mean_error, noise / std::sqrt(8.0) * 0.9650, 0.05 * noise / std::sqrt(8.0));

  const double expected_recovery = kG0 * std::log(kDip / 0.1);
  const double recovery_scatter = noise / std::sqrt(101.0) * kG0 / (kEtaS * 0.1);
  EXPECT_EQ(r.n_recovered, 8u);
  EXPECT_GT(r.recovery_strain.std_error / (recovery_scatter / std::sqrt(8.0)), 0.5);
  EXPECT_LT(r.recovery_strain.std_error / (recovery_scatter / std::sqrt(8.0)), 2.0);
  // Smoothing the concave curve lowers it by |y''| w^2 / 24 = 8e-4 at the crossing, which
  // delays the crossing by 8e-4 / y' = 8e-4 in strain, a tenth of its error.
  EXPECT_LT(std::abs(r.recovery_strain.mean - expected_recovery),
            4 * r.recovery_strain.std_error + 2e-3);

  // The smoothed minimum sits at the reversal: its window is one-sided there (w/2), so it
  // averages the curve over [0, 0.05]: eta_s (1 - A g0 (1 - e^{-0.1}) / 0.05).
  const double smoothed_minimum = kEtaS * (1 - kDip * kG0 * (1 - std::exp(-0.1)) / 0.05);
  EXPECT_LT(r.minimum_strain.mean, 0.05);
  EXPECT_LT(std::abs(r.minimum.mean - smoothed_minimum), 4 * r.minimum.std_error + 0.01);

  EXPECT_LT(std::abs(r.plateau.mean - kEtaS), 4 * r.plateau.std_error);
  EXPECT_GT(r.plateau.std_error / (noise / std::sqrt(5000.0 * 8)), 0.5);
  EXPECT_LT(r.plateau.std_error / (noise / std::sqrt(5000.0 * 8)), 2.0);
  // Reversal symmetry (issue 18): the plateau equals the steady value within 2 combined
  // standard errors.
  EXPECT_LT(std::abs(r.plateau_difference_sigmas), 2.0);
}

TEST(ReversalResponse, OneNoisyReplicaGivesItsOwnScatterAsErrors) {
  const double noise = 0.2;
  ReversalOptions options;
  options.smoothing_strain = 0.1;
  const ReversalResponse r = analyse_reversal(curve_input(1, noise, 3), options);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.single_replica);
  // Pointwise error: the plateau's sample std, 0.2 (5000 samples: +-1 %).
  EXPECT_NEAR(r.std_error[100], noise, 0.03 * noise);
  // Minimum: the smoothed std 0.2 / sqrt(101) = 0.02 (+- 10 %: correlated smoothed samples).
  EXPECT_NEAR(r.minimum.std_error, noise / std::sqrt(101.0), 0.3 * noise / std::sqrt(101.0));
  // Recovery strain: half the strain range where the smoothed curve is within 0.02 of the
  // threshold, ~0.02 / y' = 0.02; positive and of that order.
  EXPECT_GT(r.recovery_strain.std_error, 0.005);
  EXPECT_LT(r.recovery_strain.std_error, 0.1);
  EXPECT_GT(r.minimum_strain.std_error, 0.0);
  EXPECT_TRUE(std::isfinite(r.plateau.std_error));
  EXPECT_GT(r.plateau.std_error, 0.0);
}

TEST(ReversalResponse, AReplicaThatNeverRecoversIsFlagged) {
  ReversalInput in = curve_input(3, 0, 1);
  for (double& y : in.eta_r[2]) y = 0.5 * kEtaS;
  const ReversalResponse r = analyse_reversal(in);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.not_recovered);
  EXPECT_EQ(r.n_recovered, 2u);
  EXPECT_NEAR(r.recovery_strain.mean, kG0 * std::log(kDip / 0.1), 3e-7);
  // The stuck replica pulls the plateau down by eta_s / 6 = 0.833; the spread of the plateau
  // means {5, 5, 2.5} over sqrt(3) is 0.833 too, so the difference is -1.0 combined errors.
  EXPECT_NEAR(r.plateau_difference, -kEtaS / 6, 1e-4);
  EXPECT_NEAR(r.plateau.std_error, 2.5 / std::sqrt(3.0) / std::sqrt(3.0), 1e-4);
  EXPECT_NEAR(r.plateau_difference_sigmas, -1.0, 1e-3);
}

TEST(ReversalResponse, DegenerateInputsComeBackWithAMessage) {
  auto error_of = [](const ReversalInput& in, ReversalOptions o = {}) {
    const ReversalResponse r = analyse_reversal(in, o);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.mean.empty());
    return r.error;
  };
  const ReversalInput good = curve_input(2, 0, 1);
  ReversalInput none = good;
  none.eta_r.clear();
  EXPECT_NE(error_of(none).find("no replica"), std::string::npos);
  ReversalInput with_nan = good;
  with_nan.eta_r[1][7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(with_nan).find("replica 1 at sample 7"), std::string::npos);
  ReversalInput short_replica = good;
  short_replica.eta_r[0].pop_back();
  EXPECT_NE(error_of(short_replica).find("values for"), std::string::npos);
  ReversalInput backwards = good;
  std::swap(backwards.strain[2], backwards.strain[3]);
  EXPECT_NE(error_of(backwards).find("increasing"), std::string::npos);
  ReversalInput no_steady = good;
  no_steady.steady.mean = 0;
  EXPECT_NE(error_of(no_steady).find("steady"), std::string::npos);
  ReversalInput tiny = good;
  tiny.strain.resize(5);
  for (auto& y : tiny.eta_r) y.resize(5);
  EXPECT_NE(error_of(tiny).find("samples"), std::string::npos);
  ReversalOptions bad_fraction;
  bad_fraction.recovery_fraction = 1.0;
  EXPECT_NE(error_of(good, bad_fraction).find("fraction"), std::string::npos);
  ReversalOptions late_plateau;
  late_plateau.plateau_start_strain = 20;
  EXPECT_NE(error_of(good, late_plateau).find("plateau"), std::string::npos);
  EXPECT_NE(error_of(ReversalInput{}).find("steady"), std::string::npos);
}

TEST(RunningMean, CentredWindowAndOneSidedEnds) {
  const std::vector<double> x{0, 1, 2, 3, 4}, y{1, 2, 6, 4, 5};
  EXPECT_EQ(running_mean(x, y, 0), y);
  const std::vector<double> m = running_mean(x, y, 2);  // neighbours within 1
  EXPECT_DOUBLE_EQ(m[0], 1.5);
  EXPECT_DOUBLE_EQ(m[2], 4.0);
  EXPECT_DOUBLE_EQ(m[4], 4.5);
}

}  // namespace
}  // namespace rheo::analysis
