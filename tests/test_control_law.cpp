// The laws of fix rheo/control (src/lammps/control_law.h) on their own: the stress law
// against a Newtonian response, its clamp, cap and arrest, and the pressure law's sign,
// clamp and volume-fraction bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "lammps/control_law.h"

namespace {
using namespace rheo::control;

TEST(ControlLaw, NewtonianRateRelaxesAsExpMinusTOverT) {
  // sigma = eta rate: the target S is reached at rate S / eta. The law is
  // e' = e + h (1 - exp(e)) for e = ln(rate / (S / eta)), h = dt_c / T: for small e,
  // e(t) = e0 exp(-t / T) up to (a) the discrete step, relative k h^2 / 2 = 1.5e-3 at
  // t = 3T with h = 1e-3, and (b) the nonlinearity, relative e0 / 2 = 5e-4. Tolerance
  // 3e-3 relative (the two added, rounded up).
  const double eta = 2.0, h = 1e-3, e0 = 1e-3;
  const StressTarget target{1.0, 0.5, 100.0, 1e-6};
  const double dt_c = h * target.time_constant;
  const double rate_star = target.stress / eta;
  StressState state{rate_star * std::exp(e0)};
  for (int k = 1; k <= 3000; k++) {
    state = update_stress(target, state, eta * state.rate, dt_c);
    if (k % 1000 == 0) {
      const double t = k * dt_c;
      const double e = std::log(state.rate / rate_star);
      EXPECT_NEAR(e / e0, std::exp(-t / target.time_constant),
                  3e-3 * std::exp(-t / target.time_constant)) << "t/T = " << t / 0.5;
    }
  }
  EXPECT_EQ(state.status, kRunning);
  EXPECT_EQ(state.time_at_cap, 0.0);
}

TEST(ControlLaw, LargeErrorsChangeTheRateByAtMostFivePercent) {
  // Far above or below the target the step of ln(rate) is clamped at kMaxLogRateStep:
  // the rate changes by exp(-+0.05) exactly, to the rounding of exp and log (1e-15).
  const StressTarget target{1.0, 0.01, 100.0, 1e-6};
  const StressState start{1.0};
  const StressState down = update_stress(target, start, 1e3, 0.01);
  const StressState up = update_stress(target, start, 0.0, 0.01);
  EXPECT_NEAR(down.rate, std::exp(-kMaxLogRateStep), 1e-15);
  EXPECT_NEAR(up.rate, std::exp(kMaxLogRateStep), 1e-15);
  // Unclamped: the step is (dt_c / T)(1 - sigma / S) = 0.1 * 0.2 = 0.02.
  const StressState small = update_stress(target, start, 0.8, 0.001);
  EXPECT_NEAR(small.rate, std::exp(0.02), 1e-15);
  // An update longer than 10 T away from the cap leaves the run going.
  EXPECT_EQ(update_stress(target, start, 1.0, 100 * target.time_constant).status, kRunning);
}

TEST(ControlLaw, RateCapAndUnreachableStatus) {
  // A target the cap cannot reach: the rate climbs to max_rate and stays; after
  // 10 T at the cap (10 updates of dt_c = T) the status is unreachable.
  const StressTarget target{1.0, 0.01, 2.0, 1e-3};
  StressState state{1.9};
  int updates_at_cap = 0;
  for (int k = 0; k < 30 && state.status == kRunning; k++) {
    state = update_stress(target, state, 0.0, target.time_constant);
    EXPECT_LE(state.rate, target.max_rate);
    if (state.rate == target.max_rate) updates_at_cap++;
  }
  EXPECT_EQ(state.status, kUnreachable);
  EXPECT_EQ(updates_at_cap, 10);
  EXPECT_NEAR(state.time_at_cap, kCapTimeConstants * target.time_constant, 1e-15);
  // The status stays once set, even when the rate falls back.
  state = update_stress(target, state, 1e3, target.time_constant);
  EXPECT_EQ(state.status, kUnreachable);
  EXPECT_EQ(state.time_at_cap, 0.0);
  // A break below the cap starts the count afresh.
  StressState broken{2.0, 5 * target.time_constant};
  broken = update_stress(target, broken, 1e3, target.time_constant);
  EXPECT_LT(broken.rate, target.max_rate);
  EXPECT_EQ(broken.time_at_cap, 0.0);
  EXPECT_EQ(broken.status, kRunning);
}

TEST(ControlLaw, RateBelowArrestRateIsArrested) {
  // A stress above the target at every rate (a yield stress): the rate falls 5 % per
  // update until it is below arrest_rate: ln(1 / 0.5) / 0.05 = 13.9, so the 14th update.
  const StressTarget target{1e-3, 0.01, 10.0, 0.5};
  StressState state{1.0};
  int k = 0;
  while (state.status == kRunning && k < 100) {
    state = update_stress(target, state, 1.0, target.time_constant);
    k++;
  }
  EXPECT_EQ(state.status, kArrested);
  EXPECT_EQ(k, 14);
  EXPECT_LT(state.rate, target.arrest_rate);
}

TEST(ControlLaw, PressureLawDilatesAbovePressureAndCompressesBelow) {
  const PressureTarget target{2.0, 0.5, 0.1, 0.64};
  // (P_yy / P - 1) / T: 10 % above -> +0.1, 10 % below -> -0.1 at T = 1 (1e-15: the
  // rounding of 2.2 / 2 - 1).
  EXPECT_GT(pressure_strain_rate({2.0, 1.0, 10.0, 0.64}, 2.2), 0.0);
  EXPECT_NEAR(pressure_strain_rate({2.0, 1.0, 10.0, 0.64}, 2.2), 0.1, 1e-15);
  EXPECT_NEAR(pressure_strain_rate({2.0, 1.0, 10.0, 0.64}, 1.8), -0.1, 1e-15);
  // Clamped at +-max_strain_rate.
  EXPECT_EQ(pressure_strain_rate(target, 100.0), 0.1);
  EXPECT_EQ(pressure_strain_rate(target, 0.0), -0.1);
  EXPECT_EQ(pressure_strain_rate(target, 2.0), 0.0);
}

TEST(ControlLaw, VolumeFractionBoundsRefuseOnlyStrainOutwards) {
  const PressureTarget target{1.0, 1.0, 1.0, 0.6};
  // phi exp(-eps dt): compressing (eps < 0) raises phi.
  EXPECT_NEAR(volume_fraction_after(0.5, -0.1, 1.0), 0.5 * std::exp(0.1), 1e-15);
  EXPECT_TRUE(refuses_strain(target, 0.599, -0.1, 0.1));
  EXPECT_FALSE(refuses_strain(target, 0.59, -0.1, 0.1));
  EXPECT_FALSE(refuses_strain(target, 0.65, 0.1, 0.1));    // back towards the bounds
  EXPECT_TRUE(refuses_strain(target, 0.0501, 0.1, 0.1));
  EXPECT_FALSE(refuses_strain(target, 0.04, -0.1, 0.1));
  EXPECT_FALSE(refuses_strain(target, 0.9, 0.0, 0.1));     // no strain, nothing refused
}

TEST(ControlLaw, Expm1RatioIsOneAtZeroAndSmooth) {
  EXPECT_EQ(expm1_ratio(0.0), 1.0);
  // 1 + x/2 + x^2/6: to 1e-15 at x = 1e-6 (next term x^3/24).
  EXPECT_NEAR(expm1_ratio(1e-6), 1 + 0.5e-6 + 1e-12 / 6, 1e-15);
  EXPECT_NEAR(expm1_ratio(1.0), std::exp(1.0) - 1.0, 1e-15);
}

}  // namespace
