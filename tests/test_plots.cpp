// Figures are produced (non-empty PNG/SVG with the right signature) from synthetic data.
// Set RHEO_PLOT_DIR to keep them for a look; otherwise they go to a temporary directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "analysis/fit_data_from_table.h"
#include "analysis/gnuplot_figure.h"
#include "analysis/plots.h"
#include "analysis/steady_state.h"

namespace rheo::analysis {
namespace {

namespace fs = std::filesystem;

class Plots : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
    const char* keep = std::getenv("RHEO_PLOT_DIR");
    dir_ = keep ? fs::path(keep) : fs::temp_directory_path() / "rheo_test_plots";
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

std::string head(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  return s;
}

void expect_png(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p));
  EXPECT_GT(fs::file_size(p), 10000u);  // an empty 1200x900 canvas compresses to less
  EXPECT_EQ(head(p, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

// A flow curve shaped like the seed's physics: Maron-Pierce eta_r with phi_J = 0.63 and
// Boyer's mu(J), 4 % noise, one flagged point.
std::vector<FlowCurveRow> synthetic_rows() {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  std::vector<FlowCurveRow> rows;
  for (double phi : {0.40, 0.45, 0.50, 0.53, 0.55, 0.57, 0.58, 0.59, 0.60}) {
    FlowCurveRow r;
    r.point = "p" + std::to_string(rows.size());
    r.phi = phi;
    r.n_replicas = 3;
    const double eta = maron_pierce(phi, 1.2, 0.63);
    r.quantities.eta_r = {eta * (1 + 0.04 * normal(rng)), 0.04 * eta};
    const double j = boyer_viscous_number(phi, 0.63);
    r.quantities.viscous_number = {j * (1 + 0.03 * normal(rng)), 0.03 * j};
    r.quantities.mu_m = {boyer_friction(j, 0.32, 0.7, 0.005, 0.63) + 0.01 * normal(rng), 0.01};
    rows.push_back(r);
  }
  rows[3].flags = {QualityFlag::kNoPlateau};
  return rows;
}

TEST_F(Plots, ViscosityCurveWithFit) {
  const auto rows = synthetic_rows();
  const FitResult mp = fit_maron_pierce(viscosity_fit_data(rows));
  ASSERT_TRUE(mp.converged) << mp.message;
  plot_viscosity_curve(rows, &mp, dir_ / "eta_r_vs_phi.png");
  expect_png(dir_ / "eta_r_vs_phi.png");
  const FitResult free = fit_free_exponent(viscosity_fit_data(rows));
  ASSERT_TRUE(free.converged) << free.message;
  plot_viscosity_curve(rows, &free, dir_ / "eta_r_vs_phi_free.svg");
  EXPECT_NE(head(dir_ / "eta_r_vs_phi_free.svg", 400).find("<svg"), std::string::npos);
  plot_viscosity_curve(rows, &free, dir_ / "eta_r_vs_phi_free.png");
  expect_png(dir_ / "eta_r_vs_phi_free.png");
  plot_viscosity_curve(rows, nullptr, dir_ / "eta_r_vs_phi_nofit.png");  // data only
  expect_png(dir_ / "eta_r_vs_phi_nofit.png");
}

TEST_F(Plots, FrictionLawWithBoyerFit) {
  const auto rows = synthetic_rows();
  const BoyerFit fit = fit_boyer(volume_fraction_fit_data(rows), friction_fit_data(rows));
  ASSERT_TRUE(fit.friction.converged) << fit.friction.message;
  plot_friction_law(rows, &fit, dir_ / "mu_vs_J.png");
  expect_png(dir_ / "mu_vs_J.png");
}

TEST_F(Plots, StrainSeriesLikeSeedFigure1e) {
  // Start-up overshoot then a noisy plateau at eta_r ~ 40, strain 0..3 as in the seed.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::vector<double> strain, eta;
  double x = 0;
  for (int i = 0; i <= 3000; ++i) {
    const double g = 0.001 * i;
    x = 0.95 * x + std::sqrt(1 - 0.95 * 0.95) * 6 * normal(rng);
    strain.push_back(g);
    eta.push_back(40 + 500 * g * std::exp(-g / 0.08) + x);  // overshoot of ~15 at 0.08
  }
  const SteadyStateEstimate ss = estimate_steady_state(strain, eta);
  plot_strain_series(strain, eta, ss, dir_ / "eta_r_vs_strain.png",
                     {"point 3f2a9c (phi = 0.55)", {}});
  expect_png(dir_ / "eta_r_vs_strain.png");

  std::vector<double> ramp = eta;
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] += 20 * strain[i];
  const SteadyStateEstimate drift = estimate_steady_state(strain, ramp);
  ASSERT_TRUE(drift.no_plateau);
  plot_strain_series(strain, ramp, drift, dir_ / "eta_r_vs_strain_no_plateau.png");
  expect_png(dir_ / "eta_r_vs_strain_no_plateau.png");
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST_F(Plots, ErrorUncertainPointsAreFittedAndDrawnAsOpenSquares) {
  auto rows = synthetic_rows();
  rows[5].flags = {QualityFlag::kErrorUncertain};  // kept in the fit, inflated error bar
  const FitResult mp = fit_maron_pierce(viscosity_fit_data(rows));
  ASSERT_TRUE(mp.converged) << mp.message;
  ASSERT_EQ(mp.excluded.size(), 1u);  // only the no_plateau row 3
  const fs::path sources = dir_ / "uncertain_sources";
  fs::remove_all(sources);
  plot_viscosity_curve(rows, &mp, dir_ / "eta_r_vs_phi_uncertain.png", {"", sources});
  expect_png(dir_ / "eta_r_vs_phi_uncertain.png");
  const std::string uncertain = text_of(sources / "uncertain.dat");
  EXPECT_EQ(uncertain.rfind("0.57 ", 0), 0u) << uncertain;  // row 5 alone
  EXPECT_EQ(std::count(uncertain.begin(), uncertain.end(), '\n'), 1);
  EXPECT_EQ(text_of(sources / "points.dat").find("0.57 "), std::string::npos);
  EXPECT_EQ(text_of(sources / "left_out.dat").rfind("0.53 ", 0), 0u);
  EXPECT_NE(text_of(sources / "figure.gp").find("pt 4"), std::string::npos);
  const fs::path friction = dir_ / "mu_vs_J_uncertain_sources";
  fs::remove_all(friction);
  plot_friction_law(rows, nullptr, dir_ / "mu_vs_J_uncertain.png", {"", friction});
  EXPECT_TRUE(fs::exists(friction / "uncertain.dat"));
}

TEST_F(Plots, KeepsSourcesAndRejectsUnknownExtensions) {
  const auto rows = synthetic_rows();
  const fs::path sources = dir_ / "eta_r_vs_phi_sources";
  fs::remove_all(sources);
  plot_viscosity_curve(rows, nullptr, dir_ / "kept.png", {"", sources});
  EXPECT_TRUE(fs::exists(sources / "figure.gp"));
  EXPECT_TRUE(fs::exists(sources / "points.dat"));
  EXPECT_THROW(plot_viscosity_curve(rows, nullptr, dir_ / "figure.jpg"), std::invalid_argument);
  // A quote in the output name reaches neither the shell nor gnuplot unescaped.
  const fs::path odd = dir_ / "it's a figure.png";
  plot_viscosity_curve(rows, nullptr, odd);
  expect_png(odd);
}

}  // namespace
}  // namespace rheo::analysis
