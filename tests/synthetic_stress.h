#pragma once
// Deterministic synthetic stress series for tests: eta_r(strain) = mean (1 + transient
// e^(-strain/decay) + drift strain + noise x), x an AR(1) process of unit variance whose
// statistical inefficiency g = (1 + rho)/(1 - rho) is correlation_strain / d_strain. The
// Gaussian numbers come from a seeded mt19937_64 through our own Box-Muller, because
// std::normal_distribution differs between standard libraries and fixtures must not.
#include <cmath>
#include <cstdint>
#include <random>

#include "analysis/stress_series.h"

namespace rheo::testing {

struct SyntheticRun {
  double mean = 10;                 // steady-state eta_r
  double noise = 0.15;              // standard deviation of eta_r / mean
  double correlation_strain = 0.05; // g * d_strain
  double transient = 0.5;           // start-up overshoot / mean
  double decay = 0.3;               // its decay strain
  double drift = 0;                 // d(eta_r / mean) / d strain
  double strain = 3;
  double d_strain = 0.001;          // the tool's thermo interval
  std::uint64_t seed = 1;
};

class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2 * std::log(u1)), angle = 2 * M_PI * u2;
    spare_ = r * std::sin(angle);
    have_spare_ = true;
    return r * std::cos(angle);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0;
  bool have_spare_ = false;
};

// The pressure tensor LAMMPS would print (P = -sigma): P_xy = -eta_r eta_f gdot, an
// isotropic particle pressure sigma_xy / mu_m with N1 = -0.1 P / (eta_f gdot).
inline StressSeries synthetic_stress_series(const SyntheticRun& run, double shear_rate,
                                            double eta_f, double mu_m = 0.35) {
  Gaussian normal(run.seed);
  const double g = run.correlation_strain / run.d_strain;
  const double rho = (g - 1) / (g + 1);
  const auto n = static_cast<std::size_t>(std::llround(run.strain / run.d_strain)) + 1;
  StressSeries series;
  double x = normal();  // start in the stationary state
  for (std::size_t i = 0; i < n; ++i) {
    const double strain = run.d_strain * static_cast<double>(i);
    const double eta = run.mean * (1 + run.transient * std::exp(-strain / run.decay) +
                                   run.drift * strain + run.noise * x);
    x = rho * x + std::sqrt(1 - rho * rho) * normal();
    const double shear_stress = eta * eta_f * shear_rate;
    const double p = shear_stress / mu_m;
    StressSample s;
    s.step = static_cast<std::int64_t>(i) * 100;
    s.time = strain / shear_rate;
    s.pressure = {1.05 * p, 0.95 * p, p, -shear_stress, 0, 0};
    series.samples.push_back(s);
  }
  return series;
}

}  // namespace rheo::testing
