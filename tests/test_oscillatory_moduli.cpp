// Oscillatory-shear analysis on analytic and synthetic signals: Kelvin-Voigt and known
// harmonics to round-off, a noisy Newtonian liquid within its errors, transient cycles
// detected, whole cycles only, and degenerate inputs refused with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "analysis/cycle_statistics.h"
#include "analysis/harmonic_fit.h"
#include "analysis/oscillatory_moduli.h"
#include "synthetic_stress.h"

namespace rheo::analysis {
namespace {

// Exact signals: sums of O(100) products of O(1) numbers, so the coefficients carry a few
// 1e-16 relative rounding; 1e-12 relative leaves three orders of magnitude of margin and
// still fails for any O(1/N) quadrature error (N ~ 64: 1e-2).
constexpr double kRoundOff = 1e-12;

struct Signal {
  std::vector<double> time, stress;
};

// n_cycles periods of omega sampled every T / samples_per_cycle from t_start, stress(t).
Signal sampled(double omega, double samples_per_cycle, double n_cycles, double t_start,
               const std::function<double(double)>& stress) {
  Signal s;
  const double period = 2 * M_PI / omega, dt = period / samples_per_cycle;
  const auto n = static_cast<std::size_t>(std::floor(n_cycles * samples_per_cycle + 1e-9));
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t_start + dt * static_cast<double>(i);
    s.time.push_back(t);
    s.stress.push_back(stress(t));
  }
  return s;
}

TEST(OscillatoryModuli, KelvinVoigtGivesItsModuliToRoundOff) {
  const double g = 3.0, eta = 0.7, omega = 2.5, gamma0 = 0.05, t0 = 0.4;
  const Signal s = sampled(omega, 64, 6, t0, [&](double t) {
    const double gamma = gamma0 * std::sin(omega * (t - t0));
    const double rate = gamma0 * omega * std::cos(omega * (t - t0));
    return g * gamma + eta * rate;
  });
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {gamma0, omega, t0});
  ASSERT_TRUE(a.ok()) << a.error;
  const double modulus = std::hypot(g, eta * omega);
  ASSERT_EQ(a.cycles.size(), 6u);
  EXPECT_EQ(a.n_transient, 0u);
  EXPECT_EQ(a.n_steady, 6u);
  EXPECT_FALSE(a.few_steady_cycles);
  EXPECT_EQ(a.max_harmonic, 9u);
  for (const CycleModuli& c : a.cycles) {
    EXPECT_NEAR(c.storage_modulus, g, kRoundOff * modulus);
    EXPECT_NEAR(c.loss_modulus, eta * omega, kRoundOff * modulus);
    EXPECT_NEAR(c.complex_modulus, modulus, kRoundOff * modulus);
    EXPECT_NEAR(c.complex_viscosity, modulus / omega, kRoundOff * modulus / omega);
    EXPECT_NEAR(c.phase_angle, std::atan2(eta * omega, g), kRoundOff);
    EXPECT_NEAR(c.odd_harmonic_share, 0, kRoundOff);
    EXPECT_NEAR(c.even_harmonic_share, 0, kRoundOff);
    EXPECT_NEAR(c.mean_stress, 0, kRoundOff * modulus * gamma0);
    EXPECT_NEAR(c.residual_rms, 0, kRoundOff * modulus * gamma0);
  }
  EXPECT_NEAR(a.steady.storage_modulus.mean, g, kRoundOff * modulus);
  EXPECT_NEAR(a.steady.loss_modulus.mean, eta * omega, kRoundOff * modulus);
  EXPECT_NEAR(a.steady.complex_viscosity.mean, modulus / omega, kRoundOff * modulus / omega);
  EXPECT_NEAR(a.steady.odd_harmonic_share.mean, 0, kRoundOff);
  EXPECT_LT(a.steady.storage_modulus.std_error, kRoundOff * modulus);
}

TEST(OscillatoryModuli, StressSeriesOverloadTakesSigmaAsMinusPxy) {
  const double g = 2.0, eta = 1.5, omega = 1.0, gamma0 = 0.1;
  const Signal s = sampled(omega, 50, 4, 0, [&](double t) {
    return g * gamma0 * std::sin(omega * t) + eta * gamma0 * omega * std::cos(omega * t);
  });
  StressSeries series;
  for (std::size_t i = 0; i < s.time.size(); ++i) {
    StressSample sample;
    sample.time = s.time[i];
    sample.pressure[3] = -s.stress[i];
    series.samples.push_back(sample);
  }
  const OscillatoryAnalysis a = analyse_oscillation(series, {gamma0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_NEAR(a.steady.storage_modulus.mean, g, kRoundOff * 3);
  EXPECT_NEAR(a.steady.loss_modulus.mean, eta, kRoundOff * 3);
}

TEST(OscillatoryModuli, KnownThirdHarmonicToRoundOff) {
  const double a1 = 2.0, b1 = 1.0, a3 = 0.3, b3 = -0.2, omega = 4.0, gamma0 = 0.5;
  const Signal s = sampled(omega, 80, 5, 0, [&](double t) {
    const double x = omega * t;
    return a1 * std::sin(x) + b1 * std::cos(x) + a3 * std::sin(3 * x) + b3 * std::cos(3 * x);
  });
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {gamma0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  const double ratio = std::hypot(a3, b3) / std::hypot(a1, b1);
  for (const CycleModuli& c : a.cycles) {
    EXPECT_NEAR(c.third_relative_intensity, ratio, kRoundOff);
    EXPECT_NEAR(c.odd_harmonic_share, ratio, kRoundOff);
    EXPECT_NEAR(c.even_harmonic_share, 0, kRoundOff);
    EXPECT_NEAR(c.relative_intensity[5], 0, kRoundOff);
    EXPECT_NEAR(c.e3, -a3 / gamma0, kRoundOff);
    EXPECT_NEAR(c.v3, b3 / (gamma0 * omega), kRoundOff);
    EXPECT_NEAR(c.storage_modulus, a1 / gamma0, kRoundOff * 5);
    EXPECT_NEAR(c.loss_modulus, b1 / gamma0, kRoundOff * 5);
  }
  EXPECT_NEAR(a.steady.third_relative_intensity.mean, ratio, kRoundOff);
  ASSERT_EQ(a.steady.harmonics.size(), 8u);  // n = 2 .. 9
  EXPECT_EQ(a.steady.harmonics[1].order, 3u);
  EXPECT_NEAR(a.steady.harmonics[1].coherent_relative_intensity, ratio, kRoundOff);
}

TEST(OscillatoryModuli, KnownFifthAndEvenHarmonicsToRoundOff) {
  const double omega = 1.3, gamma0 = 2.0;
  const Signal s = sampled(omega, 100, 4, 0, [&](double t) {
    const double x = omega * t;
    return 1.0 * std::sin(x) + 0.1 * std::cos(5 * x) - 0.05 * std::sin(5 * x) +
           0.02 * std::sin(2 * x) + 0.3;
  });
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {gamma0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  for (const CycleModuli& c : a.cycles) {
    EXPECT_NEAR(c.relative_intensity[5], std::hypot(0.1, 0.05), kRoundOff);
    EXPECT_NEAR(c.third_relative_intensity, 0, kRoundOff);
    EXPECT_NEAR(c.odd_harmonic_share, std::hypot(0.1, 0.05), kRoundOff);
    EXPECT_NEAR(c.even_harmonic_share, 0.02, kRoundOff);
    EXPECT_NEAR(c.mean_stress, 0.3, kRoundOff);
    EXPECT_NEAR(c.phase_angle, 0, kRoundOff);
  }
}

TEST(OscillatoryModuli, NonIntegralAndJitteredSamplingStaysExact) {
  // 37.3 samples per period, with +-10 % jitter: no quadrature rule is exact here, the
  // least-squares projection is, for a signal within the fitted harmonics.
  const double omega = 2.0, gamma0 = 0.2, period = 2 * M_PI / omega, dt = period / 37.3;
  testing::Gaussian normal(11);
  Signal s;
  for (int i = 0; i < 37 * 6; ++i) {
    const double t = dt * (i + 0.1 * std::tanh(normal()));
    const double x = omega * t;
    s.time.push_back(t);
    s.stress.push_back(0.8 * std::sin(x) + 0.6 * std::cos(x) + 0.1 * std::sin(3 * x));
  }
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {gamma0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_EQ(a.cycles.size(), 5u);  // 222 samples of 37.3 per period: 5 whole
  for (const CycleModuli& c : a.cycles) {
    EXPECT_NEAR(c.storage_modulus, 0.8 / gamma0, kRoundOff * 5);
    EXPECT_NEAR(c.loss_modulus, 0.6 / gamma0, kRoundOff * 5);
    EXPECT_NEAR(c.third_relative_intensity, 0.1, kRoundOff);
  }
}

TEST(HarmonicFit, EqualsTheRectangleRuleOnAUniformWholePeriod) {
  // Includes harmonics 12 and 20 beyond the fitted 9 but below Nyquist (N/2 = 32): the
  // discrete orthogonality keeps them out of both, so the two must agree to round-off.
  const std::size_t n = 64;
  std::vector<double> phase(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    phase[i] = 2 * M_PI * static_cast<double>(i) / n;
    y[i] = 0.5 + std::sin(phase[i]) + 0.3 * std::cos(2 * phase[i]) +
           0.2 * std::sin(7 * phase[i]) + 0.4 * std::cos(12 * phase[i]) +
           0.1 * std::sin(20 * phase[i]);
  }
  const HarmonicFit fit = fit_harmonics(phase.data(), y.data(), n, 9);
  ASSERT_TRUE(fit.ok);
  for (std::size_t k = 1; k <= 9; ++k) {
    double a = 0, b = 0;
    for (std::size_t i = 0; i < n; ++i) {
      a += 2.0 / n * y[i] * std::sin(k * phase[i]);
      b += 2.0 / n * y[i] * std::cos(k * phase[i]);
    }
    EXPECT_NEAR(fit.sine[k], a, kRoundOff) << k;
    EXPECT_NEAR(fit.cosine[k], b, kRoundOff) << k;
  }
  EXPECT_NEAR(fit.sine[7], 0.2, kRoundOff);
  EXPECT_NEAR(fit.residual_rms, std::sqrt((0.4 * 0.4 + 0.1 * 0.1) / 2), kRoundOff);
}

TEST(OscillatoryModuli, NewtonianWithNoiseHasNoStorageModulus) {
  // sigma = eta gamma_dot + white noise s. Per cycle a_1 and b_1 scatter by s sqrt(2/N),
  // so G' ~ 0 and G''/omega ~ eta within a few of their errors; the bound is 4 standard
  // errors (a Gaussian exceeds it with probability 6e-5; the seed is fixed).
  const double eta = 2.0, omega = 3.0, gamma0 = 0.1, noise = 0.05;
  const std::size_t per_cycle = 64, cycles = 20;
  testing::Gaussian normal(2024);
  const Signal s = sampled(omega, per_cycle, cycles, 0, [&](double t) {
    return eta * gamma0 * omega * std::cos(omega * t) + noise * normal();
  });
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {gamma0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_LE(a.n_transient, 1u);
  const CycleStatistic& g1 = a.steady.storage_modulus;
  const CycleStatistic& g2 = a.steady.loss_modulus;
  EXPECT_LT(std::abs(g1.mean), 4 * g1.std_error);
  EXPECT_LT(std::abs(g2.mean / omega - eta), 4 * g2.std_error / omega);
  EXPECT_NEAR(a.steady.phase_angle.mean, M_PI / 2, 4 * a.steady.phase_angle.std_error);
  // The stated error against the analytic one: a 20-cycle standard deviation scatters by
  // ~16 % and the lag-one inflation adds at most ~30 % for white noise, hence [0.6, 1.6].
  const double expected = noise * std::sqrt(2.0 / per_cycle) / gamma0 /
                          std::sqrt(static_cast<double>(a.n_steady));
  EXPECT_GT(g1.std_error / expected, 0.6);
  EXPECT_LT(g1.std_error / expected, 1.6);
  // Noise alone: the per-cycle I_3/I_1 has a positive (Rayleigh) bias ~ sqrt(pi/4) times
  // its rms, the coherent one averages it away over the cycles.
  const HarmonicStatistic& third = a.steady.harmonics[1];
  EXPECT_LT(third.coherent_relative_intensity, 0.6 * third.relative_intensity.mean);
}

// G' and G'' with an exponentially decaying start-up excess, plus noise.
Signal transient_signal(std::uint64_t seed, double excess, double decay_cycles) {
  const double g = 1.0, eta = 0.5, omega = 1.0, gamma0 = 0.1, noise = 0.002;
  const double period = 2 * M_PI / omega;
  testing::Gaussian normal(seed);
  return sampled(omega, 64, 24, 0, [&](double t) {
    const double boost = 1 + excess * std::exp(-t / (decay_cycles * period));
    return gamma0 * boost * (g * std::sin(omega * t) + eta * omega * std::cos(omega * t)) +
           noise * normal();
  });
}

TEST(OscillatoryModuli, DecayingTransientCyclesAreDropped) {
  // Per-cycle noise of G' ~ 0.002 sqrt(2/64) / 0.1 = 0.0035; an excess 0.5 e^{-t/T} is
  // > 10 such errors up to cycle 2.6, and below one beyond cycle 5 (mean excess of a
  // cycle k: 0.5 e^{-k} (1 - 1/e)).
  const OscillatoryAnalysis a = analyse_oscillation(transient_signal(5, 0.5, 1.0).time,
                                                    transient_signal(5, 0.5, 1.0).stress,
                                                    {0.1, 1.0, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_GE(a.n_transient, 3u);
  EXPECT_LE(a.n_transient, 7u);
  EXPECT_FALSE(a.transient_at_limit);
  EXPECT_LT(std::abs(a.steady.storage_modulus.mean - 1.0),
            4 * a.steady.storage_modulus.std_error + 0.002);
  EXPECT_LT(std::abs(a.steady.loss_modulus.mean - 0.5),
            4 * a.steady.loss_modulus.std_error + 0.001);
}

TEST(OscillatoryModuli, StationarySignalsDropAtMostOneCycle) {
  // 3 sigma on two quantities: a stationary cycle is dropped with probability ~2 %; over
  // 50 seeds none may drop two, and at most 5 (10 %) drop one.
  int dropped_one = 0;
  for (std::uint64_t seed = 100; seed < 150; ++seed) {
    const Signal s = transient_signal(seed, 0.0, 1.0);
    const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {0.1, 1.0, 0});
    ASSERT_TRUE(a.ok()) << a.error;
    EXPECT_LE(a.n_transient, 1u) << seed;
    if (a.n_transient == 1) ++dropped_one;
  }
  EXPECT_LE(dropped_one, 5);
}

TEST(OscillatoryModuli, OnlyWholeCyclesAreUsed) {
  // 5.4 periods, the last 0.4 period wildly off: it is left out, and the result equals
  // that of the first five periods alone.
  const double omega = 2.0, gamma0 = 0.3;
  auto stress = [&](double t) { return std::sin(omega * t) + 0.5 * std::cos(omega * t); };
  Signal s = sampled(omega, 50, 5.4, 0, stress);
  const Signal five = sampled(omega, 50, 5, 0, stress);
  for (std::size_t i = five.time.size(); i < s.stress.size(); ++i) s.stress[i] = 1e6;
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {gamma0, omega, 0});
  const OscillatoryAnalysis b = analyse_oscillation(five.time, five.stress, {gamma0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  ASSERT_TRUE(b.ok()) << b.error;
  EXPECT_EQ(a.cycles.size(), 5u);
  EXPECT_EQ(a.n_partial_cycles, 1u);
  EXPECT_EQ(b.n_partial_cycles, 0u);
  EXPECT_EQ(a.steady.storage_modulus.mean, b.steady.storage_modulus.mean);
  EXPECT_NEAR(a.steady.storage_modulus.mean, 1 / gamma0, kRoundOff * 10);
  // A series starting mid-cycle (phase origin before the first sample) skips that cycle.
  const Signal late = sampled(omega, 50, 4.5, 0.25 * M_PI / omega, stress);
  const OscillatoryAnalysis c = analyse_oscillation(late.time, late.stress, {gamma0, omega, 0});
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.cycles.front().index, 1);
  EXPECT_EQ(c.cycles.size(), 3u);
}

TEST(OscillatoryModuli, FewSteadyCyclesAreFlagged) {
  const double omega = 1.0;
  const Signal s = sampled(omega, 40, 2, 0, [&](double t) { return std::sin(omega * t); });
  const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, {1.0, omega, 0});
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_EQ(a.n_steady, 2u);
  EXPECT_TRUE(a.few_steady_cycles);
}

TEST(OscillatoryModuli, DegenerateInputsComeBackWithAMessage) {
  const double omega = 1.0;
  auto wave = [&](double t) { return std::sin(omega * t); };
  const Signal good = sampled(omega, 40, 3, 0, wave);
  auto error_of = [&](const Signal& s, OscillatoryProtocol p) {
    const OscillatoryAnalysis a = analyse_oscillation(s.time, s.stress, p);
    EXPECT_FALSE(a.ok());
    EXPECT_TRUE(a.cycles.empty());
    return a.error;
  };
  EXPECT_NE(error_of(sampled(omega, 5, 3, 0, wave), {1, omega, 0}).find("too few samples"),
            std::string::npos);
  EXPECT_NE(error_of(good, {0, omega, 0}).find("strain amplitude"), std::string::npos);
  EXPECT_NE(error_of(good, {1, 0, 0}).find("angular frequency"), std::string::npos);
  EXPECT_NE(error_of(good, {1, std::nan(""), 0}).find("angular frequency"), std::string::npos);
  EXPECT_NE(error_of(sampled(omega, 40, 0.8, 0, wave), {1, omega, 0}).find("no whole cycle"),
            std::string::npos);
  Signal with_nan = good;
  with_nan.stress[17] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(with_nan, {1, omega, 0}).find("stress of sample 17"), std::string::npos);
  Signal unordered = good;
  std::swap(unordered.time[3], unordered.time[4]);
  EXPECT_NE(error_of(unordered, {1, omega, 0}).find("increasing"), std::string::npos);
  Signal short_stress = good;
  short_stress.stress.pop_back();
  EXPECT_NE(error_of(short_stress, {1, omega, 0}).find("stresses"), std::string::npos);
  EXPECT_NE(error_of(Signal{}, {1, omega, 0}).find("no whole cycle"), std::string::npos);
  const Signal zero = sampled(omega, 40, 3, 0, [](double) { return 0.0; });
  EXPECT_NE(error_of(zero, {1, omega, 0}).find("I_1 = 0"), std::string::npos);
}

TEST(CycleStatistic, WhiteNoiseAndCorrelatedCycles) {
  testing::Gaussian normal(7);
  std::vector<double> white;
  for (int i = 0; i < 400; ++i) white.push_back(2 + normal());
  const CycleStatistic w = cycle_statistic(white);
  // r_1 of 400 white values scatters by 1/sqrt(400) = 0.05: g within 1 +- 0.2.
  EXPECT_LT(w.statistical_inefficiency, 1.2);
  EXPECT_NEAR(w.std_error, 1 / std::sqrt(400.0), 0.2 / std::sqrt(400.0));
  // AR(1), rho = 0.6: g = 1.6 / 0.4 = 4; r_1 of 400 values scatters by ~0.04, g by ~0.5.
  std::vector<double> ar;
  double x = normal();
  for (int i = 0; i < 400; ++i) {
    ar.push_back(x);
    x = 0.6 * x + std::sqrt(1 - 0.36) * normal();
  }
  EXPECT_NEAR(cycle_statistic(ar).statistical_inefficiency, 4.0, 1.0);
  const CycleStatistic one = cycle_statistic({3.0});
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isinf(one.std_error));
  const CycleStatistic three = cycle_statistic({1.0, 2.0, 3.0});
  EXPECT_EQ(three.statistical_inefficiency, 1.0);  // fewer than 4 cycles: no correlation
  EXPECT_NEAR(three.std_error, 1 / std::sqrt(3.0), 1e-15);
}

}  // namespace
}  // namespace rheo::analysis
