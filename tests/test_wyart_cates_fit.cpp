// The Wyart-Cates fit recovers known parameters from synthetic (phi, s, eta_r) data, exact
// and noisy, with honest errors; the predicted DST onset agrees with the analytic slope on
// a dense grid and with the flow curve itself; refusals say why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "analysis/wyart_cates_fit.h"

namespace rheo::analysis {
namespace {

// phi_DST = 0.5634 lies between the two densest phi: 0.56 thickens continuously (max
// slope 0.91), 0.57 discontinuously (1.27) and, below phi_mu, still flows at every stress
// (an imposed-stress campaign measures its S-shaped branch).
const WyartCatesParameters kTruth = {1.2, 0.64, 0.575, 1.3, 1.0};
const std::vector<double> kPhi = {0.48, 0.51, 0.53, 0.545, 0.56, 0.57};

std::vector<double> stresses() {  // 0.02 .. 100, both sides of s* = 1.3
  std::vector<double> s;
  for (int k = 0; k < 14; ++k) s.push_back(0.02 * std::pow(5000.0, k / 13.0));
  return s;
}

// eta_r from the law with relative Gaussian noise `noise` (0 = exact) and that error
// reported (1 % when exact, so that chi2 is defined).
WyartCatesData law_data(const WyartCatesParameters& p, double noise, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  WyartCatesData d;
  for (double phi : kPhi) {
    for (double s : stresses()) {
      const double truth = wyart_cates_eta_r(phi, s, p);
      d.phi.push_back(phi);
      d.stress.push_back(s);
      d.eta_r.push_back(truth * (1 + noise * normal(rng)));
      d.eta_r_sigma.push_back((noise > 0 ? noise : 0.01) * truth);
    }
  }
  return d;
}

std::vector<double> truth_vector(const WyartCatesParameters& p) {
  return {p.amplitude, p.phi_0, p.phi_mu, p.s_star, p.beta};
}

TEST(WyartCates, ExactDataRecoversParametersToRoundOff) {
  const WyartCatesFit f = fit_wyart_cates(law_data(kTruth, 0, 0));
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_EQ(f.dof, static_cast<int>(kPhi.size() * stresses().size()) - 5);
  EXPECT_LT(f.chi2, 1e-12);
  EXPECT_EQ(f.error_scale, 1.0);
  const std::vector<double> truth = truth_vector(kTruth);
  for (std::size_t k = 0; k < truth.size(); ++k)  // LM stops at relative steps of 1e-8
    EXPECT_NEAR(f.values[k], truth[k], 1e-7 * truth[k]) << f.parameter_names[k];
  EXPECT_EQ(f.value("s_star"), f.values[3]);
  EXPECT_THROW(f.value("nope"), std::out_of_range);
  EXPECT_EQ(parse_wyart_cates_law(to_string(f.law)), f.law);
  EXPECT_FALSE(parse_wyart_cates_law("nope"));
}

TEST(WyartCates, UnitAmplitudeLawHoldsAFixed) {
  WyartCatesParameters p = kTruth;
  p.amplitude = 1;
  const WyartCatesFit f = fit_wyart_cates(law_data(p, 0, 0), WyartCatesLaw::kUnitAmplitude);
  ASSERT_TRUE(f.converged) << f.message;
  EXPECT_EQ(f.dof, static_cast<int>(kPhi.size() * stresses().size()) - 4);
  EXPECT_TRUE(f.fixed[0]);
  EXPECT_EQ(f.value("A"), 1.0);
  EXPECT_EQ(f.error("A"), 0.0);
  EXPECT_EQ(f.covariance[0][2], 0.0);
  const std::vector<double> truth = truth_vector(p);
  for (std::size_t k = 1; k < truth.size(); ++k)
    EXPECT_NEAR(f.values[k], truth[k], 1e-7 * truth[k]) << f.parameter_names[k];
}

// 3 % noise, 100 seeds: each parameter's pull (fit - truth)/error is standard normal if
// the errors are honest. Bands as in test_fits: 1 sigma coverage in [0.55, 0.85], 2 sigma
// >= 0.90, |mean pull| < 0.35 (3.5 standard errors of a mean of 100), none beyond 4.5;
// the same coverage bands for the predicted phi_DST and its linearised error.
TEST(WyartCates, NoisyDataPullsAreStandard) {
  const std::vector<double> truth = truth_vector(kTruth);
  const int n_seeds = 100;
  std::vector<int> within1(5, 0), within2(5, 0);
  std::vector<double> pull_sum(5, 0.0), pull_max(5, 0.0);
  double chi2_sum = 0;
  const double phi_dst = predict_dst_onset(kTruth).phi;
  int dst_within1 = 0, dst_within2 = 0;
  for (int seed = 0; seed < n_seeds; ++seed) {
    const WyartCatesFit f = fit_wyart_cates(law_data(kTruth, 0.03, 100 + seed));
    ASSERT_TRUE(f.converged) << "seed " << seed << ": " << f.message;
    chi2_sum += f.chi2_per_dof;
    const DstOnset d = predict_dst_onset(f);
    ASSERT_TRUE(d.found) << d.message;
    dst_within1 += std::abs(d.phi - phi_dst) < d.phi_err;
    dst_within2 += std::abs(d.phi - phi_dst) < 2 * d.phi_err;
    for (std::size_t k = 0; k < 5; ++k) {
      const double pull = (f.values[k] - truth[k]) / f.std_errors[k];
      within1[k] += std::abs(pull) < 1;
      within2[k] += std::abs(pull) < 2;
      pull_sum[k] += pull;
      pull_max[k] = std::max(pull_max[k], std::abs(pull));
    }
  }
  const std::vector<std::string> names = {"A", "phi_0", "phi_mu", "s_star", "beta"};
  for (std::size_t k = 0; k < 5; ++k) {
    std::printf("%-7s within 1 sigma %.2f  2 sigma %.2f  mean pull %+.3f  max |pull| %.2f\n",
                names[k].c_str(), within1[k] / double(n_seeds), within2[k] / double(n_seeds),
                pull_sum[k] / n_seeds, pull_max[k]);
    EXPECT_GE(within1[k], 0.55 * n_seeds) << names[k];
    EXPECT_LE(within1[k], 0.85 * n_seeds) << names[k];
    EXPECT_GE(within2[k], 0.90 * n_seeds) << names[k];
    EXPECT_LT(std::abs(pull_sum[k] / n_seeds), 0.35) << names[k];
    EXPECT_LT(pull_max[k], 4.5) << names[k];
  }
  std::printf("phi_DST within 1 sigma %.2f  2 sigma %.2f\n", dst_within1 / double(n_seeds),
              dst_within2 / double(n_seeds));
  EXPECT_GE(dst_within1, 0.55 * n_seeds);
  EXPECT_LE(dst_within1, 0.85 * n_seeds);
  EXPECT_GE(dst_within2, 0.90 * n_seeds);
  EXPECT_NEAR(chi2_sum / n_seeds, 1.0, 0.1);  // 79 dof: SE of the mean ~ 0.016
}

// ---- DST onset ----------------------------------------------------------------------------

// Independent: d ln eta_r/d ln s = 2 (phi/phi_J^2)(phi_0 - phi_mu) beta x e^-x / (1 - phi/phi_J)
// with x = (s*/s)^beta, maximised on a dense grid in ln x.
struct GridMax {
  double slope = 0, stress = 0;
};
GridMax analytic_max_slope(double phi, const WyartCatesParameters& p) {
  GridMax best{-1, 0};
  const int n = 200000;
  for (int k = 0; k <= n; ++k) {
    const double u = -36 + 42.0 * k / n, x = std::exp(u);
    const double f = std::exp(-x);
    const double phi_j = p.phi_mu - (p.phi_0 - p.phi_mu) * std::expm1(-x);
    const double slope = 2 * (phi / (phi_j * phi_j)) * (p.phi_0 - p.phi_mu) * p.beta * x * f /
                         (1 - phi / phi_j);
    if (slope > best.slope) best = {slope, p.s_star * std::pow(x, -1 / p.beta)};
  }
  return best;
}

double analytic_phi_dst(const WyartCatesParameters& p) {
  double lo = 0.3, hi = p.phi_mu * (1 - 1e-9);
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (analytic_max_slope(mid, p).slope >= 1 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// gamma_dot = s / eta_r on a fine stress grid: does it ever decrease?
bool flow_curve_turns_back(double phi, const WyartCatesParameters& p) {
  double previous = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double s = 1e-3 * std::pow(1e7, k / 20000.0);
    const double rate = s / wyart_cates_eta_r(phi, s, p);
    if (k > 0 && rate < previous) return true;
    previous = rate;
  }
  return false;
}

// Grid step 2e-4 in ln x: the maximum is quadratic, so the grid's slope is low by
// ~ 1e-8 relative and its location within 1e-4 in ln s / beta; the implementation's
// central differences in ln s (step 1e-5) are good to ~ 1e-9.
TEST(WyartCates, MaxSlopeMatchesAnalyticDerivative) {
  for (const WyartCatesParameters& p :
       {kTruth, WyartCatesParameters{1, 0.66, 0.58, 0.5, 2.0},
        WyartCatesParameters{1, 0.64, 0.56, 2.0, 0.7}}) {
    for (double phi : {0.40, 0.50, 0.54, 0.555}) {
      const ThickeningSlope m = max_thickening_slope(phi, p);
      const GridMax g = analytic_max_slope(phi, p);
      EXPECT_NEAR(m.slope, g.slope, 1e-6 * g.slope) << phi;
      EXPECT_NEAR(std::log(m.stress), std::log(g.stress), 2e-4 / p.beta) << phi;
    }
  }
  // Beyond phi_mu the viscosity diverges at the stress where phi_J(s) = phi.
  const ThickeningSlope j = max_thickening_slope(0.60, kTruth);
  EXPECT_TRUE(std::isinf(j.slope));
  EXPECT_NEAR(wyart_cates_phi_j(j.stress, kTruth), 0.60, 1e-12);
}

// phi_DST to 1e-7: bisection of the grid maximum (40 halvings of 0.3) against the
// implementation's; the flow curve itself turns back 1e-4 above phi_DST and not below.
TEST(WyartCates, DstOnsetMatchesAnalyticAndFlowCurve) {
  for (const WyartCatesParameters& p :
       {kTruth, WyartCatesParameters{1, 0.66, 0.58, 0.5, 2.0},
        WyartCatesParameters{1, 0.64, 0.56, 2.0, 0.7}}) {
    const DstOnset d = predict_dst_onset(p);
    ASSERT_TRUE(d.found) << d.message;
    EXPECT_GT(d.phi, 0.3);
    EXPECT_LT(d.phi, p.phi_mu);
    EXPECT_NEAR(d.phi, analytic_phi_dst(p), 1e-7);
    EXPECT_NEAR(max_thickening_slope(d.phi, p).slope, 1.0, 1e-6);
    EXPECT_NEAR(std::log(d.stress), std::log(analytic_max_slope(d.phi, p).stress),
                2e-4 / p.beta);
    EXPECT_FALSE(flow_curve_turns_back(d.phi - 1e-4, p));
    EXPECT_TRUE(flow_curve_turns_back(d.phi + 1e-4, p));
  }
  const DstOnset none = predict_dst_onset(WyartCatesParameters{1, 0.60, 0.62, 1, 1});
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.message.find("does not thicken"), std::string::npos);
  // beta < 1/2: the slope below phi_mu stays under 2 beta < 1; only jamming turns it.
  const DstOnset jam = predict_dst_onset(WyartCatesParameters{1, 0.64, 0.58, 1, 0.4});
  ASSERT_TRUE(jam.found);
  EXPECT_EQ(jam.phi, 0.58);
  EXPECT_TRUE(std::isinf(jam.stress));
}

// The linearised error of phi_DST against the spread of phi_DST over parameter sets drawn
// from the fit's covariance (Cholesky, fixed seed, 400 draws: the spread's own SE ~ 3.5 %);
// tolerance 15 %, since the map is mildly nonlinear over 1 sigma.
TEST(WyartCates, DstOnsetErrorMatchesParameterSampling) {
  const WyartCatesFit f = fit_wyart_cates(law_data(kTruth, 0.03, 7));
  ASSERT_TRUE(f.converged) << f.message;
  const DstOnset d = predict_dst_onset(f);
  ASSERT_TRUE(d.found) << d.message;
  ASSERT_GT(d.phi_err, 0);
  ASSERT_GT(d.stress_err, 0);
  const std::size_t n = 5;
  std::vector<std::vector<double>> l(n, std::vector<double>(n, 0.0));  // C = L L^T
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j <= i; ++j) {
      double s = f.covariance[i][j];
      for (std::size_t k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      l[i][j] = i == j ? std::sqrt(s) : s / l[j][j];
    }
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  double sum = 0, sum2 = 0;
  const int draws = 400;
  for (int k = 0; k < draws; ++k) {
    std::vector<double> z(n), v = f.values;
    for (double& zi : z) zi = normal(rng);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j <= i; ++j) v[i] += l[i][j] * z[j];
    const DstOnset s = predict_dst_onset(WyartCatesParameters{v[0], v[1], v[2], v[3], v[4]});
    ASSERT_TRUE(s.found);
    sum += s.phi;
    sum2 += s.phi * s.phi;
  }
  const double sd = std::sqrt(sum2 / draws - (sum / draws) * (sum / draws));
  std::printf("phi_DST %.5f +- %.5f (linearised), sampled sd %.5f\n", d.phi, d.phi_err, sd);
  EXPECT_NEAR(d.phi_err, sd, 0.15 * sd);
  // And the fitted onset covers the true one.
  EXPECT_NEAR(d.phi, predict_dst_onset(kTruth).phi, 3 * d.phi_err);
}

// ---- refusals and data handling -----------------------------------------------------------

TEST(WyartCates, RefusesWithReasons) {
  const WyartCatesFit empty = fit_wyart_cates(WyartCatesData{});
  EXPECT_FALSE(empty.converged);
  EXPECT_EQ(empty.message, "too few usable points for the fit");
  EXPECT_TRUE(std::isnan(empty.parameters().phi_0));

  WyartCatesData one_phi;
  for (double s : stresses()) {
    one_phi.phi.push_back(0.53);
    one_phi.stress.push_back(s);
    one_phi.eta_r.push_back(wyart_cates_eta_r(0.53, s, kTruth));
    one_phi.eta_r_sigma.push_back(0.01 * one_phi.eta_r.back());
  }
  const WyartCatesFit single = fit_wyart_cates(one_phi);
  EXPECT_FALSE(single.converged);
  EXPECT_NE(single.message.find("fewer than 2 distinct phi"), std::string::npos);

  // Every stress far below the onset: the crossover is not measured. Depending on where
  // the minimiser puts s* this is a singular normal matrix, an s* beyond the data or an s*
  // with a relative error above 1; always a refusal.
  WyartCatesData below = law_data(kTruth, 0, 0);
  for (double& s : below.stress) s *= 1e-3;
  for (std::size_t i = 0; i < below.phi.size(); ++i) {
    below.eta_r[i] = wyart_cates_eta_r(below.phi[i], below.stress[i], kTruth);
    below.eta_r_sigma[i] = 0.01 * below.eta_r[i];
  }
  const WyartCatesFit low = fit_wyart_cates(below);
  std::printf("all below the onset: %s\n", low.message.c_str());
  EXPECT_FALSE(low.converged);
  EXPECT_FALSE(low.message.empty());
  EXPECT_FALSE(predict_dst_onset(low).found);
}

TEST(WyartCates, LeavesOutBadPointsWithReasons) {
  WyartCatesData d = law_data(kTruth, 0, 0);
  const std::size_t n = d.phi.size();
  d.exclusion.assign(n, "");
  const auto add = [&](double phi, double s, double y, double e, const std::string& flag) {
    d.phi.push_back(phi), d.stress.push_back(s), d.eta_r.push_back(y);
    d.eta_r_sigma.push_back(e), d.exclusion.push_back(flag);
  };
  add(0.5, NAN, 10, 1, "");        // n: non-finite
  add(0.5, -1, 10, 1, "");         // n+1: non-positive stress
  add(0.5, 1, 10, 0, "");          // n+2: zero error
  add(0.5, 1, 1e5, 1, "no_plateau");  // n+3: flagged
  const WyartCatesFit f = fit_wyart_cates(d);
  ASSERT_TRUE(f.converged) << f.message;
  std::vector<std::string> reasons(d.phi.size());
  for (const ExcludedPoint& e : f.excluded) reasons.at(e.index) = e.reason;
  EXPECT_EQ(reasons[n], "non-finite");
  EXPECT_EQ(reasons[n + 1], "non-positive stress");
  EXPECT_EQ(reasons[n + 2], "non-positive error");
  EXPECT_EQ(reasons[n + 3], "flagged: no_plateau");
  EXPECT_EQ(f.used.size(), n);
  EXPECT_NEAR(f.value("phi_mu"), kTruth.phi_mu, 1e-7);
}

// A stress error moves a point along the law. With sigma_s = 5 % of s on top of 3 % on
// eta_r, 20 seeds: the effective variance brings the mean chi2/dof back to ~1 (its SE
// over 20 fits of 79 dof is 0.04; the fit itself sits ~0.07 high without stress errors,
// so 1 +- 0.15), while neglecting the stress error leaves it ~0.3 high.
TEST(WyartCates, StressErrorsEnterAsEffectiveVariance) {
  const std::vector<double> truth = truth_vector(kTruth);
  double chi2_with = 0, chi2_without = 0;
  const int n_seeds = 20;
  for (int seed = 0; seed < n_seeds; ++seed) {
    std::mt19937_64 rng(500 + seed);
    std::normal_distribution<double> normal;
    WyartCatesData d = law_data(kTruth, 0.0, 0);
    for (std::size_t i = 0; i < d.phi.size(); ++i) {
      const double s_true = d.stress[i], eta_true = d.eta_r[i];
      d.stress[i] = s_true * (1 + 0.05 * normal(rng));  // the measured stress
      d.stress_sigma.push_back(0.05 * s_true);
      d.eta_r[i] = eta_true * (1 + 0.03 * normal(rng));
      d.eta_r_sigma[i] = 0.03 * eta_true;
    }
    WyartCatesData no_x = d;
    no_x.stress_sigma.clear();
    const WyartCatesFit with = fit_wyart_cates(d), without = fit_wyart_cates(no_x);
    ASSERT_TRUE(with.converged) << with.message;
    ASSERT_TRUE(without.converged) << without.message;
    chi2_with += with.chi2_per_dof / n_seeds;
    chi2_without += without.chi2_per_dof / n_seeds;
    for (std::size_t k = 0; k < 5; ++k)
      EXPECT_NEAR(with.values[k], truth[k], 4 * with.std_errors[k]) << with.parameter_names[k];
  }
  std::printf("mean chi2/dof with stress errors %.3f, without %.3f\n", chi2_with,
              chi2_without);
  EXPECT_NEAR(chi2_with, 1.0, 0.15);
  EXPECT_GT(chi2_without, chi2_with + 0.1);
}

}  // namespace
}  // namespace rheo::analysis
