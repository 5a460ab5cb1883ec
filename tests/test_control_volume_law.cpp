// fix rheo/control's `volume_fraction` laws (src/lammps/control_law.h) on their own: the
// isotropic strain rate that reaches PHI over a run, and the tilt under shear while the
// box strains so.
#include <gtest/gtest.h>

#include <cmath>

#include "lammps/control_law.h"

namespace {
using namespace rheo::control;

TEST(ControlVolumeLaw, StrainRateReachesTheTargetOverTheRun) {
  // Three extents at eps for T: phi0 exp(-3 eps T) = phi, to rounding (1e-15 relative).
  for (const auto& [phi0, phi] : {std::pair{0.50, 0.55}, std::pair{0.55, 0.50},
                                  std::pair{0.30, 0.64}}) {
    const double T = 2.5, eps = volume_strain_rate(phi0, phi, T);
    EXPECT_EQ(eps > 0, phi0 > phi);    // dilates when above the target
    EXPECT_NEAR(phi0 * std::exp(-3 * eps * T) / phi, 1.0, 1e-15);
  }
}

TEST(ControlVolumeLaw, NoStrainWithoutTimeOrAtTheTarget) {
  EXPECT_EQ(volume_strain_rate(0.5, 0.55, 0.0), 0.0);     // run 0
  EXPECT_EQ(volume_strain_rate(0.5, 0.55, -1.0), 0.0);
  EXPECT_EQ(volume_strain_rate(0.55, 0.55, 1.0), 0.0);
  // The last run's end rounds PHI by ~1e-15: at the target (kVolumeFractionReached).
  EXPECT_EQ(volume_strain_rate(0.55 * (1 + 1e-14), 0.55, 1.0), 0.0);
  EXPECT_NE(volume_strain_rate(0.55 * (1 + 1e-9), 0.55, 1.0), 0.0);
}

TEST(ControlVolumeLaw, TiltKeepsTheStrainGrowingAtTheRate) {
  // xy / L_y with L_y = ly0 exp(eps tau) grows by rate tau exactly (1e-14: rounding of
  // numbers of order 1), and xy solves d(xy)/dt = eps xy + rate L_y (central difference
  // with h = 1e-4: truncation ~ h^2 xy''' / 6 ~ 1e-9 here, tolerance 1e-7).
  const double xy0 = 3.1, ly0 = 8.0, rate = 0.7;
  for (const double eps : {-0.2, 0.0, 0.15}) {
    for (const double tau : {0.0, 0.5, 2.0}) {
      const double ly = ly0 * std::exp(eps * tau);
      EXPECT_NEAR(dilated_tilt(xy0, ly0, rate, eps, tau) / ly - xy0 / ly0, rate * tau, 1e-14);
      const double h = 1e-4;
      const double slope = (dilated_tilt(xy0, ly0, rate, eps, tau + h) -
                            dilated_tilt(xy0, ly0, rate, eps, tau - h)) / (2 * h);
      EXPECT_NEAR(slope, eps * dilated_tilt(xy0, ly0, rate, eps, tau) + rate * ly, 1e-7);
    }
  }
}

}  // namespace
