// The flow-curve fits recover known parameters from synthetic noisy data, and their error
// bars cover the truth about as often as they should.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "analysis/viscosity_fits.h"

namespace rheo::analysis {
namespace {

struct Coverage {
  int n = 0, within1 = 0, within2 = 0, failed = 0;
  void add(const FitResult& f, const std::string& name, double truth) {
    if (!f.converged) {
      ++failed;
      return;
    }
    ++n;
    const double pull = std::abs(f.value(name) - truth) / f.error(name);
    within1 += pull < 1;
    within2 += pull < 2;
  }
  // The brief's rough bands: 68 % -> [0.55, 0.80], 95 % -> >= 0.90.
  void check(const std::string& name) const {
    std::printf("%-8s n %d  within 1 sigma %.3f  within 2 sigma %.3f  failed %d\n", name.c_str(),
                n, within1 / double(n), within2 / double(n), failed);
    EXPECT_EQ(failed, 0) << name;
    EXPECT_GE(within1, 0.55 * n) << name;
    EXPECT_LE(within1, 0.80 * n) << name;
    EXPECT_GE(within2, 0.90 * n) << name;
  }
};

const std::vector<double> kPhi = {0.40, 0.44, 0.48, 0.51, 0.54, 0.56, 0.58, 0.60};

// eta_r = A (1 - phi/phi_J)^-beta with 5 % Gaussian noise and that error reported.
FitData divergent_data(unsigned seed, double a, double phi_j, double beta) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  FitData d;
  for (double phi : kPhi) {
    const double truth = maron_pierce(phi, a, phi_j, beta);
    d.x.push_back(phi);
    d.sigma.push_back(0.05 * truth);
    d.y.push_back(truth + 0.05 * truth * normal(rng));
  }
  return d;
}

TEST(MaronPierce, RecoversParametersWithHonestErrors) {
  Coverage a, phi_j;
  double chi2_sum = 0;
  for (unsigned seed = 0; seed < 200; ++seed) {
    const FitResult f = fit_maron_pierce(divergent_data(seed, 1.3, 0.63, 2.0));
    ASSERT_TRUE(f.converged) << f.message;
    EXPECT_EQ(f.dof, 6);
    EXPECT_EQ(f.used.size(), kPhi.size());
    a.add(f, "A", 1.3);
    phi_j.add(f, "phi_J", 0.63);
    chi2_sum += f.chi2_per_dof;
  }
  a.check("A");
  phi_j.check("phi_J");
  EXPECT_NEAR(chi2_sum / 200, 1.0, 0.15);  // the noise is what the errors say
}

TEST(FreeExponent, RecoversParametersWithHonestErrors) {
  Coverage a, phi_j, beta;
  for (unsigned seed = 0; seed < 200; ++seed) {
    const FitResult f = fit_free_exponent(divergent_data(1000 + seed, 1.1, 0.64, 1.8));
    a.add(f, "A", 1.1);
    phi_j.add(f, "phi_J", 0.64);
    beta.add(f, "beta", 1.8);
  }
  a.check("A");
  phi_j.check("phi_J");
  beta.check("beta");
}

TEST(MaronPierce, EvaluatesTheFittedCurve) {
  FitData d;
  for (double phi : kPhi) {
    d.x.push_back(phi);
    d.y.push_back(maron_pierce(phi, 2.0, 0.62));
    d.sigma.push_back(0.01 * d.y.back());
  }
  const FitResult f = fit_maron_pierce(d);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.value("phi_J"), 0.62, 1e-6);
  EXPECT_NEAR(f.value("A"), 2.0, 1e-5);
  EXPECT_NEAR(evaluate_fit(f, 0.5), maron_pierce(0.5, 2.0, 0.62), 1e-4);
  EXPECT_EQ(f.error_scale, 1.0);  // chi2 ~ 0 < dof: errors not shrunk
  EXPECT_EQ(parse_fit_model(to_string(f.model)), f.model);
}

TEST(MaronPierce, LeavesOutBadPointsWithReasons) {
  FitData d = divergent_data(5, 1.0, 0.63, 2.0);
  d.exclusion.assign(d.x.size(), "");
  d.x.push_back(0.5), d.y.push_back(NAN), d.sigma.push_back(1);     // 8: non-finite
  d.x.push_back(0.5), d.y.push_back(20), d.sigma.push_back(0);      // 9: zero error
  d.x.push_back(0.52), d.y.push_back(-3), d.sigma.push_back(1);     // 10: negative eta_r
  d.x.push_back(0.55), d.y.push_back(1e4), d.sigma.push_back(10);   // 11: flagged
  d.x.push_back(0.66), d.y.push_back(300), d.sigma.push_back(15);   // 12: beyond phi_J
  d.exclusion.resize(d.x.size(), "");
  d.exclusion[11] = "no_plateau";
  const FitResult f = fit_maron_pierce(d);
  ASSERT_TRUE(f.converged) << f.message;
  std::vector<std::string> reasons(d.x.size());
  for (const ExcludedPoint& e : f.excluded) reasons.at(e.index) = e.reason;
  EXPECT_EQ(reasons[8], "non-finite");
  EXPECT_EQ(reasons[9], "non-positive error");
  EXPECT_EQ(reasons[10], "non-positive value");
  EXPECT_EQ(reasons[11], "flagged: no_plateau");
  EXPECT_EQ(reasons[12], "phi beyond phi_J fitted to the other points");
  EXPECT_EQ(f.used.size(), kPhi.size());
  EXPECT_NEAR(f.value("phi_J"), 0.63, 4 * f.error("phi_J"));
}

TEST(Fits, BadDataFailsWithoutCrashing) {
  FitData empty;
  const FitResult e = fit_maron_pierce(empty);
  EXPECT_FALSE(e.converged);
  EXPECT_FALSE(e.message.empty());

  FitData one{{0.5}, {10}, {1}, {}, {}};
  EXPECT_FALSE(fit_maron_pierce(one).converged);
  EXPECT_FALSE(fit_free_exponent(one).converged);

  // Viscosity falling with phi: no divergence to find. Either no convergence, or a
  // result that says so through a huge chi2 - but never a crash or a NaN without a flag.
  FitData falling{{0.4, 0.45, 0.5, 0.55}, {100, 50, 20, 10}, {1, 1, 1, 1}, {}, {}};
  const FitResult f = fit_maron_pierce(falling);
  if (f.converged) {
    EXPECT_GT(f.chi2_per_dof, 10);
    EXPECT_TRUE(std::isfinite(f.value("phi_J")));
  } else {
    EXPECT_FALSE(f.message.empty());
  }

  FitData all_nan{{NAN, NAN, NAN}, {1, 2, 3}, {1, 1, 1}, {}, {}};
  const BoyerFit b = fit_boyer(all_nan, all_nan);
  EXPECT_FALSE(b.volume_fraction.converged);
  EXPECT_FALSE(b.friction.converged);
  EXPECT_EQ(b.volume_fraction.excluded.size(), 3u);
  EXPECT_TRUE(std::isnan(evaluate_fit(b.friction, 0.01)));
}

// Boyer et al. constants (physics.md 4): phi_m 0.585, mu1 0.32, mu2 0.7, J0 0.005.
struct BoyerData {
  FitData phi_j, j_mu;
};

BoyerData boyer_data(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  BoyerData d;
  // J from 0.9 down to 7e-5: both sides of J0, so mu1, mu2 and J0 are all determined.
  for (double phi : {0.30, 0.34, 0.38, 0.42, 0.46, 0.50, 0.53, 0.55, 0.565, 0.575, 0.58}) {
    const double j = boyer_viscous_number(phi, 0.585);
    const double j_obs = j * (1 + 0.03 * normal(rng));
    d.phi_j.x.push_back(phi);
    d.phi_j.y.push_back(j_obs);
    d.phi_j.sigma.push_back(0.03 * j);
    d.j_mu.x.push_back(j_obs);  // the friction fit sees the measured J, with its error
    d.j_mu.x_sigma.push_back(0.03 * j);
    d.j_mu.y.push_back(boyer_friction(j, 0.32, 0.7, 0.005, 0.585) + 0.01 * normal(rng));
    d.j_mu.sigma.push_back(0.01);
  }
  return d;
}

TEST(Boyer, RecoversParametersWithHonestErrors) {
  Coverage phi_m, mu1, mu2, j0;
  for (unsigned seed = 0; seed < 200; ++seed) {
    const BoyerData d = boyer_data(2000 + seed);
    const BoyerFit f = fit_boyer(d.phi_j, d.j_mu);
    ASSERT_TRUE(f.volume_fraction.converged) << f.volume_fraction.message;
    ASSERT_TRUE(f.friction.converged) << f.friction.message;
    phi_m.add(f.volume_fraction, "phi_m", 0.585);
    mu1.add(f.friction, "mu1", 0.32);
    mu2.add(f.friction, "mu2", 0.7);
    j0.add(f.friction, "J0", 0.005);
  }
  phi_m.check("phi_m");
  mu1.check("mu1");
  mu2.check("mu2");
  j0.check("J0");
}

TEST(Boyer, CurvesAndFixedParameter) {
  EXPECT_NEAR(boyer_volume_fraction(boyer_viscous_number(0.5, 0.585), 0.585), 0.5, 1e-12);
  // eta_s = mu/J at phi = 0.55 is ~145 for the experimental constants (physics.md 4).
  const double j = boyer_viscous_number(0.55, 0.585);
  EXPECT_NEAR(boyer_friction(j, 0.32, 0.7, 0.005, 0.585) / j, 145, 5);
  const BoyerData d = boyer_data(1);
  const BoyerFit f = fit_boyer(d.phi_j, d.j_mu);
  ASSERT_TRUE(f.friction.converged);
  EXPECT_EQ(f.friction.parameter_names.back(), "phi_m");
  EXPECT_TRUE(f.friction.fixed.back());
  EXPECT_EQ(f.friction.value("phi_m"), f.volume_fraction.value("phi_m"));
  EXPECT_EQ(f.friction.dof, static_cast<int>(d.j_mu.x.size()) - 3);
  EXPECT_NEAR(evaluate_fit(f.friction, 0.01),
              boyer_friction(0.01, f.friction.value("mu1"), f.friction.value("mu2"),
                             f.friction.value("J0"), f.friction.value("phi_m")),
              1e-12);
  EXPECT_THROW(f.friction.value("nope"), std::out_of_range);
}

}  // namespace
}  // namespace rheo::analysis
