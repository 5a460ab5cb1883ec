// Boyer's laws fitted to pressure-imposed points (fit_boyer_phi_of_j,
// fit_boyer_imposed_pressure): phi_m from exact phi(J) to round-off and from noisy data
// within 2 sigma; the same physics fitted as fixed-volume points (x = phi, y = J_yy) gives
// the same phi_m within the combined errors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/fit_data_from_table.h"
#include "analysis/viscosity_fits.h"
#include "synthetic_stress.h"

namespace rheo::analysis {
namespace {

constexpr double kPhiM = 0.585, kMu1 = 0.32, kMu2 = 0.7, kJ0 = 0.005;

std::vector<double> j_sweep() {  // the campaign's sweep: 1e-4 .. 1e-1, 7 points
  std::vector<double> j;
  for (int k = 0; k <= 6; ++k) j.push_back(std::pow(10.0, -4.0 + 0.5 * k));
  return j;
}

TEST(BoyerPhiOfJ, ExactDataGivePhiMToRoundOff) {
  FitData d;
  for (double j : j_sweep()) {
    d.x.push_back(j);
    d.y.push_back(boyer_volume_fraction(j, kPhiM));
    d.sigma.push_back(1e-3);
  }
  const FitResult f = fit_boyer_phi_of_j(d);
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_EQ(f.model, FitModel::kBoyerPhiOfJ);
  EXPECT_NEAR(f.value("phi_m"), kPhiM, 1e-10);
  EXPECT_EQ(f.dof, 6);
  // phi_m is linear: its error is 1/sqrt(sum f^2 / sigma^2) (chi2 = 0, no scaling).
  double sum = 0;
  for (double j : j_sweep()) sum += std::pow(boyer_volume_fraction(j, 1.0) / 1e-3, 2);
  EXPECT_NEAR(f.error("phi_m"), 1 / std::sqrt(sum), 1e-6 / std::sqrt(sum));
  EXPECT_NEAR(evaluate_fit(f, 0.01), kPhiM / 1.1, 1e-10);
  EXPECT_EQ(to_string(FitModel::kBoyerPhiOfJ), "boyer-phi-of-J");
  EXPECT_EQ(parse_fit_model("boyer-phi-of-J"), FitModel::kBoyerPhiOfJ);
}

TEST(BoyerPhiOfJ, NoisyDataGivePhiMWithinTwoSigmaAndTheFrictionLaw) {
  testing::Gaussian normal(2011);
  FitData phi, mu;
  for (double j : j_sweep()) {
    phi.x.push_back(j);
    phi.y.push_back(boyer_volume_fraction(j, kPhiM) + 0.002 * normal());
    phi.sigma.push_back(0.002);
    mu.x.push_back(j);
    mu.y.push_back(boyer_friction(j, kMu1, kMu2, kJ0, kPhiM) + 0.01 * normal());
    mu.sigma.push_back(0.01);
  }
  const BoyerFit b = fit_boyer_imposed_pressure(phi, mu);
  ASSERT_TRUE(b.volume_fraction.converged && b.friction.converged) << b.friction.message;
  EXPECT_NEAR(b.volume_fraction.value("phi_m"), kPhiM, 2 * b.volume_fraction.error("phi_m"));
  EXPECT_GT(b.volume_fraction.error("phi_m"), 0);
  for (const auto& [name, truth] :
       {std::pair{"mu1", kMu1}, std::pair{"mu2", kMu2}, std::pair{"J0", kJ0}})
    EXPECT_NEAR(b.friction.value(name), truth, 2 * b.friction.error(name)) << name;
  EXPECT_EQ(b.friction.value("phi_m"), b.volume_fraction.value("phi_m"));  // fixed from it
}

// One physics, two rheometers: pressure-imposed rows (J imposed, phi measured) and
// fixed-volume rows (phi imposed, J_yy measured), both with the errors the runs give.
TEST(BoyerPhiOfJ, AgreesWithTheFixedVolumeFitOnPYy) {
  testing::Gaussian normal(16);
  std::vector<FlowCurveRow> pressure, volume;
  for (double j : j_sweep()) {
    FlowCurveRow r;
    r.control = ControlMode::pressure;
    r.target = j;
    r.quantities.volume_fraction = {boyer_volume_fraction(j, kPhiM) + 0.001 * normal(), 0.001};
    r.quantities.mu_yy = {boyer_friction(j, kMu1, kMu2, kJ0, kPhiM) + 0.01 * normal(), 0.01};
    r.quantities.viscous_number_yy = {j, 0.02 * j};
    pressure.push_back(r);
  }
  for (double phi : {0.45, 0.48, 0.5, 0.52, 0.54, 0.56}) {
    FlowCurveRow r;
    r.phi = phi;
    const double j = boyer_viscous_number(phi, kPhiM);
    r.quantities.viscous_number_yy = {j * (1 + 0.03 * normal()), 0.03 * j};
    r.quantities.mu_yy = {boyer_friction(j, kMu1, kMu2, kJ0, kPhiM) + 0.01 * normal(), 0.01};
    // The mean-P quantities differ (P != P_yy): the fit must not read them.
    r.quantities.viscous_number = {2 * j, 0.03 * j};
    r.quantities.mu_m = {0.1, 0.01};
    volume.push_back(r);
  }
  const BoyerFit p = fit_boyer_imposed_pressure(phi_of_j_fit_data(pressure),
                                                friction_fit_data(pressure, false,
                                                                  NormalStress::kYY));
  const BoyerFit v = fit_boyer(volume_fraction_fit_data(volume, false, NormalStress::kYY),
                               friction_fit_data(volume, false, NormalStress::kYY));
  ASSERT_TRUE(p.volume_fraction.converged && v.volume_fraction.converged);
  const double a = p.volume_fraction.value("phi_m"), b = v.volume_fraction.value("phi_m");
  const double combined = std::hypot(p.volume_fraction.error("phi_m"),
                                     v.volume_fraction.error("phi_m"));
  EXPECT_NEAR(a, b, 2 * combined);
  EXPECT_NEAR(b, kPhiM, 2 * v.volume_fraction.error("phi_m"));
  // On the mean P (J doubled) the fixed-volume phi_m is another one: the choice matters.
  const BoyerFit mean = fit_boyer(volume_fraction_fit_data(volume), friction_fit_data(volume));
  ASSERT_TRUE(mean.volume_fraction.converged);
  EXPECT_GT(std::abs(mean.volume_fraction.value("phi_m") - a), 5 * combined);
}

}  // namespace
}  // namespace rheo::analysis
