// Per-run quantities from the LAMMPS pressure tensor: signs, scalings, error propagation of
// the ratios, and the replica ensemble.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/rheology_quantities.h"

namespace rheo::analysis {
namespace {

constexpr double kEtaF = 0.1, kRate = 1e-3, kScale = kEtaF * kRate;

// Particle stress sigma = diag(-0.025, -0.020, -0.015) + 5e-3 (xy): LAMMPS prints P = -sigma.
// Shared fluctuation `common` moves shear stress and pressure together, as contacts do.
StressSeries series(unsigned seed, std::size_t n, double noise) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  StressSeries s;
  double common = 0;
  for (std::size_t i = 0; i < n; ++i) {
    common = 0.7 * common + std::sqrt(1 - 0.49) * normal(rng);
    const double f = 1 + noise * common;  // everything scales with the contact network
    StressSample x;
    x.step = static_cast<std::int64_t>(i) * 100;
    x.time = 0.01 * static_cast<double>(i) / kRate;  // strain 0.01 per sample
    x.pressure = {0.025 * f, 0.020 * f, 0.015 * f, -5e-3 * f * (1 + noise * normal(rng)), 0, 0};
    s.samples.push_back(x);
  }
  return s;
}

TEST(RheologyQuantities, SignsAndScalings) {
  const RunRheology r = analyse_run(series(1, 1000, 0.0), kRate, kEtaF);
  const RheologyQuantities& q = r.quantities;
  EXPECT_NEAR(q.eta_r.mean, 5e-3 / kScale, 1e-9);          // 50, positive under shear
  EXPECT_NEAR(q.pressure.mean, 0.02, 1e-12);               // compressive: positive
  EXPECT_NEAR(q.eta_n.mean, 0.02 / kScale, 1e-8);          // 200
  EXPECT_NEAR(q.n1.mean, (-0.025 + 0.020) / kScale, 1e-8); // sigma_xx - sigma_yy = -50
  EXPECT_NEAR(q.n2.mean, (-0.020 + 0.015) / kScale, 1e-8); // sigma_yy - sigma_zz = -50
  EXPECT_NEAR(q.mu_m.mean, 5e-3 / 0.02, 1e-12);            // 0.25
  EXPECT_NEAR(q.viscous_number.mean, kScale / 0.02, 1e-12);  // 0.005
  EXPECT_NEAR(q.mu_m.mean / q.viscous_number.mean, q.eta_r.mean, 1e-8);  // eta_s = mu / J
  EXPECT_GE(r.steady_state.cut_strain, 1.0);
}

TEST(RheologyQuantities, StrainIsRateTimesTime) {
  const StressSeries s = series(2, 10, 0.1);
  const std::vector<double> strain = sample_strains(s, kRate);
  EXPECT_NEAR(strain[7], 0.07, 1e-12);
  EXPECT_THROW(analyse_run(s, 0.0, kEtaF), std::invalid_argument);
  EXPECT_THROW(analyse_run(s, kRate, -1.0), std::invalid_argument);
}

// Errors of mu = <s>/<P> and J = eta_f gdot / <P> (delta method on correlated series) cover
// the truth like standard errors should.
TEST(RheologyQuantities, RatioErrorsAreHonest) {
  const int seeds = 200;
  int mu1 = 0, mu2 = 0, j1 = 0, j2 = 0, eta1 = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const RheologyQuantities q =
        analyse_run(series(100 + seed, 3000, 0.3), kRate, kEtaF).quantities;
    const double mu_pull = std::abs(q.mu_m.mean - 0.25) / q.mu_m.std_error;
    // <P> is unbiased; J = 1/<P> carries a second-order bias far below its error here.
    const double j_pull = std::abs(q.viscous_number.mean - 0.005) / q.viscous_number.std_error;
    mu1 += mu_pull < 1;
    mu2 += mu_pull < 2;
    j1 += j_pull < 1;
    j2 += j_pull < 2;
    eta1 += std::abs(q.eta_r.mean - 50) < q.eta_r.std_error;
  }
  EXPECT_GE(mu1, 0.55 * seeds);
  EXPECT_LE(mu1, 0.80 * seeds);
  EXPECT_GE(mu2, 0.90 * seeds);
  EXPECT_GE(j1, 0.55 * seeds);
  EXPECT_LE(j1, 0.80 * seeds);
  EXPECT_GE(j2, 0.90 * seeds);
  EXPECT_GE(eta1, 0.55 * seeds);
  EXPECT_LE(eta1, 0.80 * seeds);
}

RunRheology run_with_eta(double mean, double error) {
  RunRheology r;
  r.quantities.eta_r = {mean, error};
  return r;
}

TEST(CombineReplicas, MeanOfMeansWithTheLargerError) {
  // Spread 10, 12, 14: between-replica error std/sqrt(3) = 2/sqrt(3) = 1.155.
  const EnsembleRheology spread =
      combine_replicas({run_with_eta(10, 0.1), run_with_eta(12, 0.1), run_with_eta(14, 0.1)});
  EXPECT_EQ(spread.n_replicas, 3u);
  EXPECT_NEAR(spread.quantities.eta_r.mean, 12, 1e-12);
  EXPECT_NEAR(spread.quantities.eta_r.std_error, 2 / std::sqrt(3.0), 1e-12);
  // Replicas that agree too well: the pooled within-run error sqrt(3 * 1^2)/3 wins.
  const EnsembleRheology agree =
      combine_replicas({run_with_eta(12, 1), run_with_eta(12.01, 1), run_with_eta(11.99, 1)});
  EXPECT_NEAR(agree.quantities.eta_r.std_error, 1 / std::sqrt(3.0), 1e-12);
  const EnsembleRheology one = combine_replicas({run_with_eta(7, 0.5)});
  EXPECT_NEAR(one.quantities.eta_r.mean, 7, 1e-12);
  EXPECT_NEAR(one.quantities.eta_r.std_error, 0.5, 1e-12);
  RunRheology flat = run_with_eta(1, 1);
  flat.steady_state.no_plateau = true;
  EXPECT_TRUE(combine_replicas({run_with_eta(1, 1), flat}).any_no_plateau);
  EXPECT_TRUE(std::isnan(combine_replicas({}).quantities.eta_r.mean));
}

}  // namespace
}  // namespace rheo::analysis
