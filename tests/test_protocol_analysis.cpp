// analyse_protocol on synthetic stress series whose answers are known in closed form: a
// Kelvin-Voigt oscillation (G', G'' exact), a noisy Newtonian oscillation (G' = 0 and
// G''/(eta_f omega) = eta_r within the stated errors), a reversal curve with a known
// minimum and recovery strain, and a rate-step program with known step means.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/protocol_analysis.h"

namespace rheo::analysis {
namespace {

constexpr double kEtaF = 0.5;

StressSample sample(double time, double sigma_xy, double strain, double rate) {
  StressSample s;
  s.time = time;
  s.pressure = {1, 1, 1, -sigma_xy, 0, 0};
  s.strain = strain;
  s.shear_rate = rate;
  return s;
}

ProtocolDescription oscillation(double gamma0, double omega) {
  ProtocolDescription d;
  d.protocol = ShearProtocol::oscillatory;
  d.shear_rate = d.angular_frequency = omega;
  d.strain_amplitude = gamma0;
  d.cycles = 10;
  return d;
}

// sigma = G gamma + eta gdot, gamma = gamma_0 sin(omega t), 100 samples a cycle, 10 cycles.
TEST(ProtocolAnalysis, KelvinVoigtModuliAreExact) {
  const double g = 3, eta = 7, gamma0 = 0.2, omega = 2;
  StressSeries series;
  const double period = 2 * M_PI / omega;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * period / 100;
    const double strain = gamma0 * std::sin(omega * t), rate = gamma0 * omega * std::cos(omega * t);
    series.samples.push_back(sample(t, g * strain + eta * rate, strain, rate));
  }
  const ProtocolAnalysis a = analyse_protocol(series, oscillation(gamma0, omega), kEtaF);
  ASSERT_TRUE(a.ok()) << a.error;
  ASSERT_TRUE(a.oscillatory);
  const OscillatoryResult& r = *a.oscillatory;
  EXPECT_EQ(r.moduli.cycles.size(), 10u);
  EXPECT_EQ(r.moduli.n_transient, 0u);
  EXPECT_DOUBLE_EQ(r.modulus_unit, kEtaF * omega);
  // Units of eta_f omega: G'/(eta_f omega) = G / (eta_f omega), G''/(eta_f omega) = eta/eta_f.
  EXPECT_NEAR(r.storage.mean, g / (kEtaF * omega), 1e-10);
  EXPECT_NEAR(r.loss.mean, eta / kEtaF, 1e-10);
  EXPECT_NEAR(r.complex_viscosity.mean, std::hypot(g / omega, eta) / kEtaF, 1e-10);
  EXPECT_NEAR(r.phase_angle_degrees.mean, std::atan2(eta * omega, g) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(r.third_harmonic.mean, 0, 1e-10);
  const auto main = protocol_eta_r(a);
  ASSERT_TRUE(main);
  EXPECT_DOUBLE_EQ(main->mean, r.complex_viscosity.mean);

  const nlohmann::json j = protocol_json(a);
  EXPECT_EQ(j["kind"], "oscillatory");
  EXPECT_NEAR(j["loss_modulus"]["mean"].get<double>(), eta / kEtaF, 1e-10);
  EXPECT_EQ(j["per_cycle"].size(), 10u);
  EXPECT_EQ(j["n_steady"], 10);
  EXPECT_FALSE(j["few_steady_cycles"].get<bool>());
}

// A Newtonian suspension (eta_r = 5) with white noise of 5 % of the peak stress: G' = 0 and
// G''/(eta_f omega) = eta_r within 3 of the reported errors, and those errors within a
// factor 2 of the least-squares value sqrt(2 / (n N)) s / gamma_0 (n samples a cycle, N
// cycles, s the noise deviation) in units of eta_f omega.
TEST(ProtocolAnalysis, NewtonianOscillationHasNoStorageModulus) {
  const double eta_r = 5, gamma0 = 0.5, omega = 0.1;
  const double peak = kEtaF * eta_r * gamma0 * omega, noise = 0.05 * peak;
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal(0.0, noise);
  StressSeries series;
  const double period = 2 * M_PI / omega;
  const int per_cycle = 64, cycles = 20;
  for (int i = 0; i < per_cycle * cycles; ++i) {
    const double t = i * period / per_cycle;
    const double rate = gamma0 * omega * std::cos(omega * t);
    series.samples.push_back(
        sample(t, kEtaF * eta_r * rate + normal(rng), gamma0 * std::sin(omega * t), rate));
  }
  const ProtocolAnalysis a = analyse_protocol(series, oscillation(gamma0, omega), kEtaF);
  ASSERT_TRUE(a.ok()) << a.error;
  const OscillatoryResult& r = *a.oscillatory;
  ASSERT_GE(r.moduli.n_steady, 15u);
  const double expected_error = std::sqrt(2.0 / (per_cycle * r.moduli.n_steady)) * noise /
                                gamma0 / (kEtaF * omega);
  EXPECT_LT(std::abs(r.storage.mean), 3 * r.storage.std_error);
  EXPECT_LT(std::abs(r.loss.mean - eta_r), 3 * r.loss.std_error);
  EXPECT_GT(r.storage.std_error, expected_error / 2);
  EXPECT_LT(r.storage.std_error, expected_error * 2);
  EXPECT_GT(r.loss.std_error, expected_error / 2);
  EXPECT_LT(r.loss.std_error, expected_error * 2);
  EXPECT_NEAR(r.phase_angle_degrees.mean, 90, 1.0);  // 1 degree ~ 0.017 rad, 5 sigma here
  EXPECT_NEAR(r.complex_viscosity.mean, eta_r, 3 * r.complex_viscosity.std_error + 1e-3);
}

// Forward at R to gamma_1 = 5 with eta_r = 10 +- 0.01 (alternating), then reversed with
// eta_r(g) = 10 (1 - A exp(-(g - g_m)^2 / (2 w^2))): minimum 10 (1 - A) at g_m, and 0.9 x
// steady reached at g_m + w sqrt(2 ln(10 A)).
constexpr double kA = 0.6, kGm = 0.5, kW = 0.4, kGamma1 = 5, kRate = 0.02;

double reversed_eta(double g) { return 10 * (1 - kA * std::exp(-std::pow(g - kGm, 2) / (2 * kW * kW))); }

StressSeries reversal_series(bool with_fix_outputs) {
  StressSeries series;
  const double dgamma = 0.002, dt = dgamma / kRate;
  for (int i = 0; i * dgamma <= kGamma1 + 1e-12; ++i) {
    const double eta = 10 + (i % 2 ? 0.01 : -0.01);
    series.samples.push_back(sample(i * dt, kEtaF * kRate * eta, i * dgamma, kRate));
  }
  for (int i = 1; i * dgamma <= 6 + 1e-12; ++i) {
    const double g = i * dgamma;
    series.samples.push_back(sample(kGamma1 / kRate + i * dt, -kEtaF * kRate * reversed_eta(g),
                                    kGamma1 - g, -kRate));
  }
  if (!with_fix_outputs)
    for (StressSample& s : series.samples) s.strain = s.shear_rate = NAN;
  return series;
}

ProtocolDescription reversal() {
  ProtocolDescription d;
  d.protocol = ShearProtocol::reversal;
  d.shear_rate = kRate;
  d.reversal_strain = kGamma1;
  d.strain = 6;
  return d;
}

TEST(ProtocolAnalysis, ReversalMinimumAndRecoveryAtKnownStrain) {
  for (bool with_fix_outputs : {true, false}) {
    SCOPED_TRACE(with_fix_outputs ? "strain and rate from the fix" : "strain = R t");
    const ProtocolAnalysis a = analyse_protocol(reversal_series(with_fix_outputs), reversal(),
                                                kEtaF);
    ASSERT_TRUE(a.ok()) << a.error;
    ASSERT_TRUE(a.reversal);
    const ReversalResult& r = *a.reversal;
    ASSERT_TRUE(r.response.ok()) << r.response.error;
    EXPECT_NEAR(r.curve.forward.quantities.eta_r.mean, 10, 0.01);
    EXPECT_EQ(r.curve.strain.size(), 3000u);
    EXPECT_NEAR(r.curve.strain.front(), 0.002, 1e-9);
    EXPECT_NEAR(r.response.minimum.mean, 10 * (1 - kA), 1e-9);  // g_m is on the grid
    EXPECT_NEAR(r.response.minimum_strain.mean, kGm, 1e-9);
    // Linear interpolation across one 0.002 step of a smooth curve: error << 1e-4.
    EXPECT_NEAR(r.response.recovery_strain.mean, kGm + kW * std::sqrt(2 * std::log(10 * kA)),
                1e-4);
    EXPECT_FALSE(r.response.not_recovered);
    EXPECT_NEAR(r.response.plateau.mean, 10, 1e-6);  // the Gaussian dip has gone by g = 3
    const auto main = protocol_eta_r(a);
    ASSERT_TRUE(main);
    EXPECT_DOUBLE_EQ(main->mean, r.curve.forward.quantities.eta_r.mean);
    const nlohmann::json j = protocol_json(a);
    EXPECT_EQ(j["kind"], "reversal");
    EXPECT_NEAR(j["minimum_strain"]["mean"].get<double>(), kGm, 1e-9);
    EXPECT_TRUE(j["recovered"].get<bool>());
  }
}

// Two replicas, the second sampled on a grid shifted by half a sample: interpolated onto
// the first's, the mean curve keeps the minimum (to the interpolation error of the dip).
TEST(ProtocolAnalysis, ReversalReplicasShareTheFirstGrid) {
  std::string error;
  const ReversalCurve first =
      reversal_curve(reversal_series(true), reversal(), kEtaF, {}, &error);
  ASSERT_EQ(error, "");
  ReversalCurve second = first;
  for (std::size_t i = 0; i < second.strain.size(); ++i) {
    second.strain[i] += 0.001;
    second.eta_r[i] = reversed_eta(second.strain[i]);
  }
  const ReversalResponse r = analyse_reversal_replicas({first, second});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.n_replicas, 2u);
  EXPECT_NEAR(r.strain.front(), first.strain[1], 1e-12);  // the range both cover
  EXPECT_NEAR(r.minimum.mean, 10 * (1 - kA), 1e-4);
  EXPECT_NEAR(r.minimum_strain.mean, kGm, 1e-9);
}

// Rates R, 4R, R, 4R for 2 strain units each; eta_r relaxes from the previous step's value
// E_{k-1} to E_k (10 at R, 6 at 4R) as exp(-g/0.1), so the second-half means are E_k to
// e^-10 of the jump, the first sample of a step E_k + (E_{k-1} - E_k) exp(-|r| dt / 0.1).
TEST(ProtocolAnalysis, StepMeansAndTransients) {
  ProtocolDescription d;
  d.protocol = ShearProtocol::steps;
  d.shear_rate = 0.1;
  d.step_factor = 4;
  d.step_strain = 2;
  d.strain = 8;
  const double ends[] = {10, 6, 10, 6}, bounds[] = {0, 20, 25, 45, 50}, dt = 0.05;
  StressSeries series;
  for (int i = 1; i * dt <= 50 + 1e-9; ++i) {
    const double t = i * dt;
    int k = 0;
    while (k < 3 && t > bounds[k + 1] + 1e-9) ++k;
    const double rate = k % 2 ? 0.4 : 0.1;
    const double before = k == 0 ? 5 : ends[k - 1];
    const double g = rate * (t - bounds[k]);
    const double eta = ends[k] + (before - ends[k]) * std::exp(-g / 0.1) + (i % 2 ? 1e-3 : -1e-3);
    series.samples.push_back(sample(t, kEtaF * rate * eta, NAN, rate));
  }
  const ProtocolAnalysis a = analyse_protocol(series, d, kEtaF);
  ASSERT_TRUE(a.ok()) << a.error;
  ASSERT_TRUE(a.steps);
  const auto& steps = a.steps->steps;
  ASSERT_EQ(steps.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    const RateStep& s = steps[k];
    EXPECT_NEAR(s.rate, k % 2 ? 0.4 : 0.1, 1e-12);  // the mean of the logged rates
    EXPECT_DOUBLE_EQ(s.start_strain, 2.0 * k);
    EXPECT_TRUE(s.complete);
    EXPECT_EQ(s.n_samples, k % 2 ? 100u : 400u);
    EXPECT_NEAR(s.end.mean, ends[k], 1e-3);
    const double before = k == 0 ? 5 : ends[k - 1];
    const double first = ends[k] + (before - ends[k]) * std::exp(-s.rate * dt / 0.1);
    EXPECT_NEAR(s.initial_eta_r, first, 2e-3);
    EXPECT_NEAR(s.transient, first - ends[k], 3e-3);
  }
  // The schedule itself: t = 22 is 2 time units (0.8 strain) into the 4R step.
  const StepPosition p = step_position(d, 22);
  EXPECT_EQ(p.index, 1);
  EXPECT_DOUBLE_EQ(p.rate, 0.4);
  EXPECT_NEAR(p.path_strain, 2.8, 1e-12);
  EXPECT_EQ(step_position(d, 20).index, 0);  // a step's end time is still that step
  const auto main = protocol_eta_r(a);
  ASSERT_TRUE(main);
  EXPECT_NEAR(main->mean, 10, 1e-3);
  EXPECT_EQ(protocol_json(a)["steps"].size(), 4u);
}

// Steps of the imposed stress: the rate is an output, so each step's duration is unknown to
// the schedule; the logged strain splits them. Nominal rate 0.1 (the controller's start),
// held rates 0.05 and 0.3: by time the steps would fall at t = 20, 25, ... instead of 40,
// 46.7, ...
TEST(ProtocolAnalysis, StressStepsAreSplitByTheLoggedStrain) {
  ProtocolDescription d;
  d.protocol = ShearProtocol::steps;
  d.shear_rate = 0.1;
  d.step_factor = 4;
  d.step_strain = 2;
  d.strain = 6;
  const double held[] = {0.05, 0.3, 0.05}, ends[] = {8, 20, 8}, dt = 0.05;
  StressSeries series;
  double t = 0, strain = 0;
  for (int k = 0; k < 3; ++k) {
    const int n = static_cast<int>(std::lround(d.step_strain / (held[k] * dt)));
    for (int i = 1; i <= n; ++i) {
      t += dt;
      strain = k * d.step_strain + held[k] * dt * i;
      series.samples.push_back(sample(t, kEtaF * held[k] * ends[k], strain, held[k]));
    }
  }
  const ProtocolAnalysis a = analyse_protocol(series, d, kEtaF);
  ASSERT_TRUE(a.ok()) << a.error;
  const auto& steps = a.steps->steps;
  ASSERT_EQ(steps.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(steps[k].n_samples, static_cast<std::size_t>(std::lround(2 / (held[k] * dt))));
    EXPECT_NEAR(steps[k].end.mean, ends[k], 1e-12);
    EXPECT_NEAR(steps[k].rate, held[k], 1e-12);  // the measured rate, not the schedule's
    EXPECT_TRUE(steps[k].complete);
  }
}

TEST(ProtocolAnalysis, DescriptionFromStoredPointJson) {
  const ProtocolDescription d = protocol_description_from_json(
      R"({"phi":0.5,"protocol":"oscillatory","strain_amplitude":0.3,"cycles":12,"strain":3})",
      0.7);
  EXPECT_EQ(d.protocol, ShearProtocol::oscillatory);
  EXPECT_DOUBLE_EQ(d.angular_frequency, 0.7);
  EXPECT_DOUBLE_EQ(d.strain_amplitude, 0.3);
  EXPECT_DOUBLE_EQ(d.cycles, 12);
  EXPECT_EQ(protocol_description_from_json(R"({"phi":0.5})", 1).protocol, ShearProtocol::steady);
  EXPECT_THROW(protocol_description_from_json(R"({"protocol":"wobble"})", 1),
               std::invalid_argument);

  DimensionlessPoint point;
  point.protocol = ShearProtocol::reversal;
  point.reversal_strain = 4;
  point.strain = 6;
  LammpsSettings settings;
  settings.shear_rate = 0.01;
  const ProtocolDescription r = protocol_description(point, settings);
  EXPECT_EQ(r.protocol, ShearProtocol::reversal);
  EXPECT_DOUBLE_EQ(r.reversal_strain, 4);
  EXPECT_DOUBLE_EQ(r.shear_rate, 0.01);
}

TEST(ProtocolAnalysis, RefusalsSayWhy) {
  StressSeries series;
  series.samples.push_back(sample(0, 1, 0, 1));
  EXPECT_NE(analyse_protocol(series, ProtocolDescription{}, kEtaF).error, "");
  EXPECT_NE(analyse_protocol(series, oscillation(0.1, 1), 0).error.find("eta_f"),
            std::string::npos);
  ProtocolDescription bad = oscillation(0, 1);
  EXPECT_NE(analyse_protocol(series, bad, kEtaF).error.find("amplitude"), std::string::npos);
  EXPECT_EQ(protocol_json(analyse_protocol(series, bad, kEtaF))["kind"], "oscillatory");
  EXPECT_FALSE(protocol_eta_r(analyse_protocol(series, bad, kEtaF)));
}

}  // namespace
}  // namespace rheo::analysis
