// The shear thickening report of flow-curve: the fitted law's local slope and DST range
// against independent evaluations; rows in units of sigma* under both control modes; and
// the command itself on a store built here with synthetic stress-controlled points drawn
// from the Wyart-Cates law (known parameters, 3 % noise in eta_r, 1 % in the stress): the
// fitted parameters within 3 standard errors, the thickening ratio, the S shape above
// phi_DST, the figures (when gnuplot is there) and the refusals (exit 2).
#include "temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/analysis_record.h"
#include "analysis/gnuplot_figure.h"
#include "analysis/stiffness_numbers.h"
#include "analysis/thickening_report.h"
#include "analysis/thickening_state.h"
#include "analysis/wyart_cates_fit.h"
#include "store/results_store.h"
#include "store/thickening_runs.h"

namespace rheo {
namespace {
using test_support::TempDir;
namespace fs = std::filesystem;
using analysis::MeanWithError;
using analysis::WyartCatesParameters;

// The synthetic campaign's physics: A, phi_0, phi_mu, s*, beta.
const WyartCatesParameters kTruth{1.3, 0.64, 0.575, 1.0, 1.2};
constexpr double kEtaF = 0.2, kOnset = 0.01, kStress = 0.02;  // LAMMPS units
const double kPhis[] = {0.45, 0.5, 0.54, 0.562, 0.572};

double ln_eta(double phi, double s, const WyartCatesParameters& p) {
  return std::log(analysis::wyart_cates_eta_r(phi, s, p));
}

TEST(ThickeningState, LocalSlopeIsTheDerivativeOfTheLaw) {
  for (double phi : {0.45, 0.55, 0.57})
    for (double s : {0.01, 0.3, 1.0, 4.0, 50.0}) {
      const double h = 1e-5;
      const double numeric =
          (ln_eta(phi, s * std::exp(h), kTruth) - ln_eta(phi, s * std::exp(-h), kTruth)) / (2 * h);
      // Central differences: error ~ h^2 times the third derivative, far below 1e-6.
      EXPECT_NEAR(analysis::local_thickening_slope(phi, s, kTruth), numeric,
                  1e-6 * std::max(1.0, numeric))
          << "phi " << phi << " s " << s;
    }
  EXPECT_TRUE(std::isinf(analysis::local_thickening_slope(0.6, 100, kTruth)));  // beyond phi_J
}

TEST(ThickeningState, DstRangeIsWhereTheSlopeReachesOne) {
  const auto onset = analysis::predict_dst_onset(kTruth);
  ASSERT_TRUE(onset.found);
  EXPECT_FALSE(analysis::dst_stress_range(onset.phi - 1e-3, kTruth).dst);
  // Between phi_DST and phi_mu: slope 1 at both ends (the bisection's 1e-10 in ln s), above
  // 1 at the maximum, which lies inside.
  const double phi = 0.5 * (onset.phi + kTruth.phi_mu);
  const auto range = analysis::dst_stress_range(phi, kTruth);
  ASSERT_TRUE(range.dst);
  EXPECT_NEAR(analysis::local_thickening_slope(phi, range.low, kTruth), 1, 1e-6);
  EXPECT_NEAR(analysis::local_thickening_slope(phi, range.high, kTruth), 1, 1e-6);
  const auto max = analysis::max_thickening_slope(phi, kTruth);
  EXPECT_GT(max.slope, 1);
  EXPECT_LT(range.low, max.stress);
  EXPECT_GT(range.high, max.stress);
  // Just above phi_DST the range closes on the onset stress.
  const auto narrow = analysis::dst_stress_range(onset.phi + 1e-6, kTruth);
  ASSERT_TRUE(narrow.dst);
  EXPECT_NEAR(std::log(narrow.low), std::log(onset.stress), 0.05);
  EXPECT_NEAR(std::log(narrow.high), std::log(onset.stress), 0.05);
  // Beyond phi_mu the top of the range is the jamming stress, phi_J(high) = phi.
  const auto jam = analysis::dst_stress_range(0.6, kTruth);
  ASSERT_TRUE(jam.dst);
  EXPECT_NEAR(analysis::wyart_cates_phi_j(jam.high, kTruth), 0.6, 1e-12);
}

analysis::FlowCurvePoint flow_point(ControlMode control, double eta_r, double sigma_xy,
                                    double rate) {
  analysis::FlowCurvePoint p;
  p.row.point = "h1";
  p.point_hashes = {"h1", "h2"};
  p.row.phi = 0.5;
  p.row.control = control;
  p.row.eta_f = kEtaF;
  p.row.shear_rate = rate;
  p.row.n_replicas = 2;
  p.row.quantities.eta_r = {eta_r, 0.1 * eta_r};
  p.row.quantities.shear_stress = {sigma_xy, 0.02 * sigma_xy};
  p.row.quantities.shear_rate = {rate, control == ControlMode::stress ? 0.03 * rate : 0.0};
  return p;
}

TEST(ThickeningRows, MeasuredStressAndRateInUnitsOfTheOnset) {
  // Rate control: sigma/sigma* = eta_r x rate_ratio, from sigma_xy or without it.
  const double rate = 0.05, ratio = kEtaF * rate / kOnset, eta = 7;
  std::map<std::string, analysis::PointFriction> friction = {
      {"h1", {ratio, kOnset, 0.2}}, {"h2", {ratio, kOnset, 0.4}}};
  auto p = flow_point(ControlMode::rate, eta, eta * kEtaF * rate, rate);
  auto r = analysis::thickening_row(p, friction);
  EXPECT_NEAR(r.stress.mean, eta * ratio, 1e-12 * eta * ratio);
  EXPECT_DOUBLE_EQ(r.shear_rate.mean, ratio);
  EXPECT_DOUBLE_EQ(r.frictional_fraction, 0.3);  // the replicas' mean
  p.row.quantities.shear_stress = {NAN, NAN};
  r = analysis::thickening_row(p, friction);
  EXPECT_NEAR(r.stress.mean, eta * ratio, 1e-12 * eta * ratio);
  EXPECT_NEAR(r.stress.std_error, 0.1 * eta * ratio, 1e-12);
  // Without a stored onset: eta_f gdot / rate_ratio.
  friction["h1"].onset_stress = NAN;
  EXPECT_NEAR(analysis::thickening_row(p, friction).onset_stress, kOnset, 1e-15);

  // Stress control: sigma_xy / sigma*, gdot eta_f / sigma*; a left-out replica's
  // frictional share is not in the mean.
  friction = {{"h1", {2.0, kOnset, 0.2}}, {"h2", {2.0, kOnset, 0.4}}};
  auto q = flow_point(ControlMode::stress, eta, 2.1 * kOnset, 2.1 * kOnset / (kEtaF * eta));
  q.left_out = {{"h2", "no_plateau (significant drift)"}};
  r = analysis::thickening_row(q, friction);
  EXPECT_NEAR(r.stress.mean, 2.1, 1e-12);
  EXPECT_NEAR(r.stress.std_error, 0.042, 1e-12);
  EXPECT_NEAR(r.shear_rate.mean, 2.1 / eta, 1e-12);
  EXPECT_NEAR(r.shear_rate.std_error, 0.03 * 2.1 / eta, 1e-12);
  EXPECT_DOUBLE_EQ(r.frictional_fraction, 0.2);
}

TEST(ThickeningRows, FrictionReadFromTheStoredJson) {
  const auto f = friction_from_json(
      R"({"control":"stress","friction_model":"critical_load","phi":0.5,"stress_ratio":10})",
      R"({"friction":{"model":"critical_load","onset_stress":0.001,"frictional_fraction":0.9}})");
  EXPECT_EQ(f.model, "critical_load");
  EXPECT_EQ(f.control, ControlMode::stress);
  EXPECT_DOUBLE_EQ(f.ratio, 10);
  EXPECT_DOUBLE_EQ(f.onset_stress, 0.001);
  EXPECT_DOUBLE_EQ(f.frictional_fraction, 0.9);
  const auto constant = friction_from_json(R"({"phi":0.5})", "{}");
  EXPECT_EQ(constant.model, "constant");
  EXPECT_TRUE(std::isnan(constant.ratio));
}

// ---- the command on a synthetic store ----

struct Synthetic {
  PointRecord record;
  analysis::RunRheology run;
  std::string friction_json;
};

// A stress-controlled point at the nominal s = stress_ratio: as a campaign sweeps it, at a
// fixed imposed stress (fixed stress numbers), so sigma* = sigma_t/s varies. The measured
// stress sigma_t (1 + 1 % noise), eta_r of the law at s (3 % noise), the rate
// sigma/(eta_f eta_r) (3 %).
Synthetic stress_point(double phi, double s, std::mt19937& rng, const std::string& model) {
  std::normal_distribution<double> z(0, 1);
  Synthetic p;
  const double sigma_t = kStress, onset = sigma_t / s;
  const double sk_sigma = sigma_t / (kEtaF * analysis::kStiffnessRate);
  p.record.json = nlohmann::json{{"control", "stress"},   {"friction_model", model},
                                 {"phi", phi},            {"stress_ratio", s},
                                 {"stress_stiffness_number", sk_sigma}}.dump();
  p.record.hash = fmt::format("{}{:04d}{:08d}", model == "critical_load" ? "c" : "r",
                              static_cast<int>(std::lround(phi * 1000)),
                              static_cast<long>(std::lround(s * 1e4)));
  p.record.point.phi = phi;
  p.record.point.a_over_L = 0.068;
  p.record.point.control = ControlMode::stress;
  p.record.point.stress_stiffness_number = sk_sigma;
  p.record.settings.shear_rate = sigma_t / kEtaF;
  p.record.settings.fluid_viscosity = kEtaF;
  const double eta_true = analysis::wyart_cates_eta_r(phi, s, kTruth);
  const double eta = eta_true * (1 + 0.03 * z(rng));
  const double sigma = sigma_t * (1 + 0.01 * z(rng));
  auto& q = p.run.quantities;
  q.eta_r = {eta, 0.03 * eta_true};
  q.shear_stress = {sigma, 0.01 * sigma_t};
  q.shear_rate = {sigma / (kEtaF * eta), 0.03 * sigma / (kEtaF * eta)};
  q.volume_fraction = {phi, 0};
  p.run.control = {ControlMode::stress, sigma_t / kEtaF, sigma_t, phi};
  p.run.steady_state.n_retained = 5000;
  p.run.steady_state.n_effective = 100;
  const double f = analysis::wyart_cates_fraction_frictional(s, kTruth);
  p.friction_json = nlohmann::json{{"model", model}, {"onset_stress", onset},
                                   {"frictional_fraction", f}}.dump();
  return p;
}

// A rate-controlled repulsion point at rate_ratio r = eta_f gdot/sigma* (so sigma* = eta_f
// gdot/r) measuring eta_r; no frictional fraction (repulsion stores none).
Synthetic rate_point(double phi, double r, double eta) {
  constexpr double kRate = 0.01;
  Synthetic p;
  p.record.json = nlohmann::json{{"friction_model", "repulsion"}, {"phi", phi},
                                 {"rate_ratio", r}, {"stiffness_number", 1e-4}}.dump();
  p.record.hash = fmt::format("q{:04d}{:08d}", static_cast<int>(std::lround(phi * 1000)),
                              static_cast<long>(std::lround(r * 1e4)));
  p.record.point.phi = phi;
  p.record.point.a_over_L = 0.068;
  p.record.settings.shear_rate = kRate;
  p.record.settings.fluid_viscosity = kEtaF;
  auto& q = p.run.quantities;
  q.eta_r = {eta, 0.02 * eta};
  q.shear_stress = {eta * kEtaF * kRate, 0.02 * eta * kEtaF * kRate};
  q.shear_rate = {kRate, 0};
  p.run.control.shear_rate = kRate;
  p.run.steady_state.n_retained = 5000;
  p.run.steady_state.n_effective = 100;
  p.friction_json =
      nlohmann::json{{"model", "repulsion"}, {"onset_stress", kEtaF * kRate / r}}.dump();
  return p;
}

StressSeries two_samples() {
  StressSeries series;
  for (int k = 0; k < 2; ++k) {
    StressSample s;
    s.step = k;
    s.time = k;
    s.pressure = {1, 1, 1, -0.1, 0, 0};
    series.samples.push_back(s);
  }
  return series;
}

void store_campaign(ResultsStore& store, const std::string& name,
                    const std::vector<Synthetic>& points) {
  const auto campaign = store.upsert_campaign(name, "{}");
  std::vector<PointRecord> records;
  for (const auto& p : points) records.push_back(p.record);
  store.add_points(campaign, records);
  for (const auto& p : points) {
    RunStart start;
    start.point_hash = p.record.hash;
    start.campaign_id = campaign;
    const auto run_id = store.begin_run(start);
    ASSERT_TRUE(run_id.has_value());
    PointResult result;
    result.eta_r = p.run.quantities.eta_r.mean;
    result.eta_r_err = p.run.quantities.eta_r.std_error;
    result.n_samples = 2;
    auto analysis_json = nlohmann::json::parse(analysis::analysis_record_json(p.run, {}, {}));
    analysis_json["friction"] = nlohmann::json::parse(p.friction_json);
    result.analysis_json = analysis_json.dump();
    store.finish_run(*run_id, two_samples(), result, {100, 1.0, "test"});
  }
}

// 16 stresses from 0.02 to 100 at each phi.
std::vector<double> stresses() {
  std::vector<double> s;
  for (int k = 0; k < 16; ++k) s.push_back(0.02 * std::pow(5000.0, k / 15.0));
  return s;
}

class ThickeningCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    auto store = ResultsStore::open(db);
    std::mt19937 rng(1717);
    std::vector<Synthetic> clm;
    for (double phi : kPhis)
      for (double s : stresses()) clm.push_back(stress_point(phi, s, rng, "critical_load"));
    store_campaign(store, "clm", clm);
    // One repulsion point with one critical_load point: mixed models.
    store_campaign(store, "mixed", {stress_point(0.5, 0.5, rng, "critical_load"),
                                    stress_point(0.5, 0.7, rng, "repulsion")});
    // Far below the onset everywhere: the fit is refused.
    std::vector<Synthetic> below;
    for (double phi : {0.45, 0.5, 0.55})
      for (double s : {1e-4, 2e-4, 5e-4}) below.push_back(stress_point(phi, s, rng, "repulsion"));
    store_campaign(store, "below", below);
    store_campaign(store, "rep", {rate_point(0.5, 0.1, 20), rate_point(0.5, 1, 30),
                                  rate_point(0.5, 10, 60)});
  }
  TempDir tmp;
  std::string db = tmp.file("t.db");
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// stdout to `out`, stderr to `out`.err; the exit status.
int run(const std::string& args, const std::string& out) {
  const std::string command =
      fmt::format("'{}' {} > '{}' 2> '{}.err'", RHEO_BINARY, args, out, out);
  return WEXITSTATUS(std::system(command.c_str()));
}

TEST_F(ThickeningCommand, FitRecoversTheLawAndSummariesSeeTheSShape) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("clm.json");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign clm --json", db), out), 0)
      << read(out + ".err");
  const auto j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["friction_model"], "critical_load");
  ASSERT_EQ(j["rows"].size(), 5u * 16u);
  const auto& fit = j["wyart_cates"];
  ASSERT_TRUE(fit["converged"].get<bool>()) << fit["message"];
  EXPECT_EQ(fit["law"], "maron-pierce");
  const double truth[] = {kTruth.amplitude, kTruth.phi_0, kTruth.phi_mu, kTruth.s_star,
                          kTruth.beta};
  const char* names[] = {"A", "phi_0", "phi_mu", "s_star", "beta"};
  for (int k = 0; k < 5; ++k) {
    const auto& p = fit["parameters"][names[k]];
    const double value = p["value"].get<double>(), error = p["std_error"].get<double>();
    EXPECT_GT(error, 0) << names[k];
    EXPECT_NEAR(value, truth[k], 3 * error) << names[k];
  }
  EXPECT_LT(fit["chi2_per_dof"].get<double>(), 1.5);  // 75 dof: 1.5 is beyond 4 sigma

  // DST onset of the truth, and the fitted one within 3 sigma of it.
  const auto onset = analysis::predict_dst_onset(kTruth);
  ASSERT_TRUE(onset.found);
  ASSERT_LT(onset.phi, 0.562);  // the test's premise: phi = 0.562, 0.572 are above phi_DST
  ASSERT_GT(onset.phi, 0.54);   //   (0.5567) and 0.45 - 0.54 below
  const auto& dst = j["dst_onset"];
  ASSERT_TRUE(dst["found"].get<bool>());
  EXPECT_NEAR(dst["phi"]["mean"].get<double>(), onset.phi,
              3 * dst["phi"]["std_error"].get<double>());

  ASSERT_EQ(j["summaries"].size(), 5u);
  ASSERT_EQ(j["slopes"].size(), 5u);
  const auto s_grid = stresses();
  int clear_s_shapes = 0;
  for (std::size_t k = 0; k < 5; ++k) {
    const auto& s = j["summaries"][k];
    const double phi = kPhis[k];
    EXPECT_NEAR(s["phi"].get<double>(), phi, 1e-12);
    // The ratio against the law's at the extreme stresses: within 3 of its errors.
    const double expected = analysis::wyart_cates_eta_r(phi, s_grid.back(), kTruth) /
                            analysis::wyart_cates_eta_r(phi, s_grid.front(), kTruth);
    EXPECT_NEAR(s["thickening_ratio"]["mean"].get<double>(), expected,
                3 * s["thickening_ratio"]["std_error"].get<double>()) << "phi " << phi;
    // S shape: the summary sees a fall of the rate by > 2 combined s.e. between stress
    // neighbours. Expected where the law's own rate falls by > 5 (3 % errors each) on this
    // grid, never where it does not fall; just above phi_DST the turn is too shallow for
    // this grid and noise to decide, and nothing is asserted.
    double deepest = -INFINITY;
    for (std::size_t i = 0; i + 1 < s_grid.size(); ++i) {
      const double a = s_grid[i] / analysis::wyart_cates_eta_r(phi, s_grid[i], kTruth);
      const double b = s_grid[i + 1] / analysis::wyart_cates_eta_r(phi, s_grid[i + 1], kTruth);
      deepest = std::max(deepest, (a - b) / (0.03 * std::hypot(a, b)));
    }
    if (deepest > 5) {
      ++clear_s_shapes;
      EXPECT_TRUE(s["s_shaped"].get<bool>()) << "phi " << phi;
    }
    if (deepest < 0) {
      EXPECT_FALSE(s["s_shaped"].get<bool>()) << "phi " << phi;
    }
    EXPECT_EQ(deepest > 0, phi > onset.phi) << "phi " << phi;  // the law turns above phi_DST
    const auto& slope = j["slopes"][k];
    EXPECT_EQ(slope["regime"], phi > onset.phi ? "DST" : "CST") << "phi " << phi;
    if (s["s_shaped"].get<bool>()) {
      // The measured turn lies within the law's DST range, widened by one stress step.
      const auto range = analysis::dst_stress_range(phi, kTruth);
      const double step = s_grid[1] / s_grid[0];
      EXPECT_GE(s["s_shape_stress_low"].get<double>(), range.low / step);
      EXPECT_LE(s["s_shape_stress_high"].get<double>(), range.high * step);
    }
  }

  EXPECT_GE(clear_s_shapes, 1);  // the test's premise: one phi well into DST

  // The text report says the same.
  const std::string text_out = tmp.file("clm.txt");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign clm", db), text_out), 0);
  const std::string text = read(text_out);
  EXPECT_NE(text.find("shear thickening (critical_load) of campaign clm"), std::string::npos);
  EXPECT_NE(text.find("Wyart-Cates fit (maron-pierce)"), std::string::npos);
  EXPECT_NE(text.find("predicted DST onset: phi_DST = "), std::string::npos);
  EXPECT_NE(text.find("S-shaped: the measured rate falls"), std::string::npos);
  EXPECT_NE(text.find("not S-shaped"), std::string::npos);
}

TEST_F(ThickeningCommand, UnitAmplitudeHoldsA) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("unit.json");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign clm --json --law unit-amplitude",
                            db), out), 0) << read(out + ".err");
  const auto fit = nlohmann::json::parse(read(out))["wyart_cates"];
  EXPECT_EQ(fit["law"], "unit-amplitude");
  EXPECT_TRUE(fit["parameters"]["A"]["fixed"].get<bool>());
  EXPECT_EQ(fit["parameters"]["A"]["value"].get<double>(), 1.0);
}

TEST_F(ThickeningCommand, FiguresAreWritten) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  if (!analysis::gnuplot_available()) GTEST_SKIP() << "no gnuplot";
  const std::string plot = tmp.file("thick.png"), out = tmp.file("plot.txt");
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign clm --plot '{}'", db, plot), out), 0)
      << read(out + ".err");
  const std::string text = read(out);
  for (const char* name : {"thick.png", "thick_rate.png", "thick_state.png",
                           "thick_friction.png"}) {
    const fs::path path = tmp / name;
    ASSERT_TRUE(fs::exists(path)) << name;
    EXPECT_GT(fs::file_size(path), 1000u) << name;
    EXPECT_NE(text.find(path.string()), std::string::npos) << name << " not reported";
  }
}

TEST_F(ThickeningCommand, RateControlMeasuresTheStressAsEtaTimesTheRatio) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("rep.json");
  const std::string plot = tmp.file("rep.png");
  const bool figures = analysis::gnuplot_available();
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign rep --json{}", db,
                            figures ? " --plot '" + plot + "'" : std::string()), out), 0)
      << read(out + ".err");
  const auto j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["friction_model"], "repulsion");
  ASSERT_EQ(j["rows"].size(), 3u);
  const double ratios[] = {0.1, 1, 10}, etas[] = {20, 30, 60};
  for (int k = 0; k < 3; ++k) {
    const auto& r = j["rows"][k];
    EXPECT_EQ(r["control"], "rate");
    const double stress = etas[k] * ratios[k];  // eta_r x rate_ratio
    EXPECT_NEAR(r["stress"]["mean"].get<double>(), stress, 1e-12 * stress);
    EXPECT_NEAR(r["stress"]["std_error"].get<double>(), 0.02 * etas[k] * ratios[k], 1e-12);
    EXPECT_NEAR(r["shear_rate"]["mean"].get<double>(), ratios[k], 1e-12 * ratios[k]);
    EXPECT_TRUE(r["frictional_fraction"].is_null());
  }
  EXPECT_NEAR(j["summaries"][0]["thickening_ratio"]["mean"].get<double>(), 3, 1e-12);
  EXPECT_FALSE(j["wyart_cates"]["converged"].get<bool>());  // one phi: refused, exit 0
  if (figures) {
    EXPECT_TRUE(j["files"].contains("plot_rate"));
    EXPECT_FALSE(j["files"].contains("plot_friction"));  // no fraction: no such figure
    EXPECT_FALSE(fs::exists(tmp / "rep_friction.png"));
  }
}

TEST_F(ThickeningCommand, Refusals) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("r.txt");
  EXPECT_EQ(run(fmt::format("flow-curve --db '{}' --campaign mixed", db), out), 2);
  EXPECT_NE(read(out + ".err").find("--campaign = mixed"), std::string::npos);
  EXPECT_NE(read(out + ".err").find("mix friction models (critical_load, repulsion)"),
            std::string::npos);
  EXPECT_EQ(run(fmt::format("flow-curve --db '{}' --where \"campaign != 'below'\"", db), out), 2);
  EXPECT_NE(read(out + ".err").find("--where"), std::string::npos);
  EXPECT_EQ(run(fmt::format("flow-curve --db '{}' --campaign clm --law bogus", db), out), 2);
  EXPECT_EQ(run(fmt::format("flow-curve --db '{}' --campaign clm --csv '{}'", db,
                            tmp.file("t.csv")), out), 2);
  EXPECT_NE(read(out + ".err").find("--csv"), std::string::npos);
  // A fit that cannot run is a line of the report, not an error.
  ASSERT_EQ(run(fmt::format("flow-curve --db '{}' --campaign below", db), out), 0)
      << read(out + ".err");
  EXPECT_NE(read(out).find("Wyart-Cates fit (maron-pierce): "), std::string::npos);
  EXPECT_NE(read(out).find("  not possible: "), std::string::npos) << read(out);
}

}  // namespace
}  // namespace rheo
