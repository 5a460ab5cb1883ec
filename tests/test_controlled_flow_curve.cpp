// flow-curve on controlled campaigns, from a store built here: the control mode and target
// read from the points' JSON, the rows and fits of a pressure-imposed and a stress-imposed
// campaign, mixed modes refused; and the command itself on that store (JSON, figures, exit 2).
#include "temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/analysis_record.h"
#include "analysis/fit_data_from_table.h"
#include "analysis/flow_curve_rows.h"
#include "analysis/flow_curve_table.h"
#include "analysis/gnuplot_figure.h"
#include "analysis/stiffness_numbers.h"
#include "analysis/viscosity_fits.h"
#include "store/flow_curve_selection.h"
#include "store/query_result.h"
#include "store/results_store.h"

namespace rheo {
namespace {
using test_support::TempDir;
namespace fs = std::filesystem;
using analysis::MeanWithError;
using analysis::RunRheology;

constexpr double kPhiM = 0.585, kMu1 = 0.32, kMu2 = 0.7, kJ0 = 0.005;
constexpr double kEtaF = 0.2, kRate = 0.01;

struct StoredPoint {
  PointRecord record;
  RunRheology run;
};

StoredPoint pressure_point(double j) {
  StoredPoint p;
  p.record.json = nlohmann::json{{"control", "pressure"}, {"phi", 0.5}, {"viscous_number", j}}
                      .dump();
  p.record.hash = fmt::format("p{:08x}", static_cast<unsigned>(j * 1e8));
  p.record.point.phi = 0.5;
  p.record.point.a_over_L = 0.068;
  p.record.point.control = ControlMode::pressure;
  p.record.point.viscous_number = j;
  p.record.settings.shear_rate = kRate;
  p.record.settings.fluid_viscosity = kEtaF;
  auto& q = p.run.quantities;
  const double p_yy = kEtaF * kRate / j;
  const double mu = analysis::boyer_friction(j, kMu1, kMu2, kJ0, kPhiM);
  q.eta_r = {mu / j, 0.01 * mu / j};
  q.volume_fraction = {analysis::boyer_volume_fraction(j, kPhiM), 0.001};
  q.pressure_yy = {p_yy, 0.01 * p_yy};
  q.mu_yy = {mu, 0.01};
  q.viscous_number_yy = {j, 0.01 * j};
  q.shear_rate = {kRate, 0};
  q.shear_stress = {mu * p_yy, 0.01 * mu * p_yy};
  p.run.control = {ControlMode::pressure, kRate, p_yy, NAN};
  p.run.steady_state.n_retained = 5000;
  p.run.steady_state.n_effective = 100;
  return p;
}

StoredPoint stress_point(double phi, double sk_sigma) {
  StoredPoint p;
  p.record.json = nlohmann::json{{"control", "stress"}, {"phi", phi},
                                 {"stress_stiffness_number", sk_sigma}}.dump();
  p.record.hash = fmt::format("s{:04d}{:06d}", static_cast<int>(phi * 1000),
                              static_cast<int>(sk_sigma * 1e9));
  p.record.point.phi = phi;
  p.record.point.a_over_L = 0.068;
  p.record.point.control = ControlMode::stress;
  p.record.point.stress_stiffness_number = sk_sigma;
  const double sigma = kEtaF * analysis::kStiffnessRate * sk_sigma;
  const double eta = phi > 0.52 ? 40 : 12;
  const double rate = sigma / (kEtaF * eta);
  p.record.settings.shear_rate = analysis::kStiffnessRate * sk_sigma;  // gdot_sigma
  p.record.settings.fluid_viscosity = kEtaF;
  auto& q = p.run.quantities;
  q.eta_r = {eta, 0.03 * eta};
  q.shear_rate = {rate, 0.02 * rate};
  q.shear_stress = {sigma, 0.005 * sigma};
  q.volume_fraction = {phi, 0};
  q.pressure_yy = {sigma / 0.4, 0.01 * sigma};
  q.mu_yy = {0.4, 0.01};
  q.viscous_number_yy = {kEtaF * rate * 0.4 / sigma, 1e-4};
  p.run.control = {ControlMode::stress, p.record.settings.shear_rate, sigma, phi};
  return p;
}

StoredPoint rate_point(double phi) {
  StoredPoint p;
  p.record.json = nlohmann::json{{"phi", phi}}.dump();
  p.record.hash = fmt::format("r{:04d}", static_cast<int>(phi * 1000));
  p.record.point.phi = phi;
  p.record.point.a_over_L = 0.068;
  p.record.settings.shear_rate = kRate;
  p.record.settings.fluid_viscosity = kEtaF;
  p.run.quantities.eta_r = {10, 0.5};
  p.run.control.shear_rate = kRate;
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
                    const std::vector<StoredPoint>& points) {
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
    result.analysis_json = analysis::analysis_record_json(p.run, {}, {});
    store.finish_run(*run_id, two_samples(), result, {100, 1.0, "test"});
  }
}

std::vector<double> j_sweep() {
  std::vector<double> j;
  for (int k = 0; k <= 6; ++k) j.push_back(std::pow(10.0, -4.0 + 0.5 * k));
  return j;
}

class ControlledFlowCurve : public ::testing::Test {
 protected:
  void SetUp() override {
    auto store = ResultsStore::open(db);
    std::vector<StoredPoint> pressure, stress;
    for (double j : j_sweep()) pressure.push_back(pressure_point(j));
    for (double phi : {0.5, 0.55})
      for (double sk : {1e-5, 3e-5, 1e-4, 3e-4}) stress.push_back(stress_point(phi, sk));
    store_campaign(store, "boyer", pressure);
    store_campaign(store, "stress", stress);
    store_campaign(store, "seed", {rate_point(0.5), rate_point(0.55)});
  }
  TempDir tmp;
  std::string db = tmp.file("controlled.db");
};

TEST_F(ControlledFlowCurve, PressurePointsGiveBoyersLawsDirectly) {
  const auto store = ResultsStore::open_read_only(db);
  const auto selection = select_flow_curve_runs(store, "boyer", "");
  ASSERT_EQ(selection.runs.size(), 7u);
  EXPECT_EQ(analysis::selection_control_mode(selection.runs), ControlMode::pressure);
  const auto rows = analysis::flow_curve_rows(analysis::group_replicas(selection.runs));
  ASSERT_EQ(rows.size(), 7u);
  for (std::size_t k = 0; k < rows.size(); ++k) {  // by imposed J (phi the same for all)
    EXPECT_EQ(rows[k].control, ControlMode::pressure);
    EXPECT_DOUBLE_EQ(rows[k].target, j_sweep()[k]);
    EXPECT_EQ(rows[k].eta_f, kEtaF);
  }
  const auto fit = analysis::fit_boyer_imposed_pressure(
      analysis::phi_of_j_fit_data(rows),
      analysis::friction_fit_data(rows, false, analysis::NormalStress::kYY));
  ASSERT_TRUE(fit.volume_fraction.converged && fit.friction.converged);
  EXPECT_NEAR(fit.volume_fraction.value("phi_m"), kPhiM, 1e-10);  // exact data
  EXPECT_NEAR(fit.friction.value("mu1"), kMu1, 1e-6);
  EXPECT_NEAR(fit.friction.value("J0"), kJ0, 1e-6);
}

TEST_F(ControlledFlowCurve, TheCsvOfAControlledCampaignRoundTrips) {
  const auto store = ResultsStore::open_read_only(db);
  const auto rows = analysis::flow_curve_rows(
      analysis::group_replicas(select_flow_curve_runs(store, "stress", "").runs));
  std::stringstream csv;
  analysis::write_flow_curve_csv(csv, rows);
  EXPECT_NE(csv.str().find(",flags,control,target,eta_f,shear_rate_measured,"),
            std::string::npos);
  const auto back = analysis::read_flow_curve_csv(csv);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].control, ControlMode::stress);
    EXPECT_EQ(back[k].target, rows[k].target);
    EXPECT_EQ(back[k].eta_f, rows[k].eta_f);
    for (auto m : analysis::kRheologyQuantityMembers) {
      const MeanWithError a = rows[k].quantities.*m, b = back[k].quantities.*m;
      if (std::isnan(a.mean)) EXPECT_TRUE(std::isnan(b.mean));
      else EXPECT_EQ(a.mean, b.mean);
    }
  }
}

TEST_F(ControlledFlowCurve, StressPointsCarryTheirTargetAndMeasuredAxes) {
  const auto store = ResultsStore::open_read_only(db);
  const auto selection = select_flow_curve_runs(store, "stress", "");
  EXPECT_EQ(analysis::selection_control_mode(selection.runs), ControlMode::stress);
  const auto rows = analysis::flow_curve_rows(analysis::group_replicas(selection.runs));
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_DOUBLE_EQ(rows[0].phi, 0.5);
  EXPECT_DOUBLE_EQ(rows[0].target, 1e-5);
  EXPECT_DOUBLE_EQ(rows[3].target, 3e-4);
  // The measured stress stiffness number is the target (it was stored so); Sk = gdot/100.
  const MeanWithError sk_sigma = analysis::measured_stress_stiffness_number(rows[1]);
  EXPECT_NEAR(sk_sigma.mean, 3e-5, 1e-15);
  EXPECT_NEAR(sk_sigma.std_error, 0.005 * 3e-5, 1e-18);
  const MeanWithError sk = analysis::measured_stiffness_number(rows[1]);
  EXPECT_NEAR(sk.mean, sk_sigma.mean / 12, 1e-15);  // eta_r = Sk_sigma / Sk
}

TEST_F(ControlledFlowCurve, MixedModesAreRefused) {
  const auto store = ResultsStore::open_read_only(db);
  const auto selection = select_flow_curve_runs(store, "", "");
  try {
    analysis::selection_control_mode(selection.runs);
    FAIL() << "mixed modes accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "the selected points mix control modes (pressure, rate, stress)");
  }
  EXPECT_EQ(analysis::selection_control_mode(select_flow_curve_runs(store, "seed", "").runs),
            ControlMode::rate);
}

// stdout to `out`, stderr to `out`.err.
int run_command(const std::string& args, const std::string& out) {
  const std::string command = fmt::format("'{}' flow-curve {} > '{}' 2> '{}.err'", RHEO_BINARY,
                                          args, out, out);
  return std::system(command.c_str());
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_F(ControlledFlowCurve, TheCommandDispatchesOnTheMode) {
  if (!fs::exists(RHEO_BINARY)) GTEST_SKIP() << "build rheo-campaign first";
  const std::string out = tmp.file("out.json");
  ASSERT_EQ(run_command(fmt::format("--db '{}' --campaign boyer --json", db), out), 0)
      << read(out + ".err");
  EXPECT_EQ(read(out + ".err"), "") << "the imposed J is the curve's variable: no warning";
  const nlohmann::json j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["control"], "pressure");
  EXPECT_EQ(j["normal_stress"], "yy");
  ASSERT_EQ(j["fits"].size(), 2u);
  EXPECT_EQ(j["fits"][0]["model"], "boyer-phi-of-J");
  EXPECT_NEAR(j["fits"][0]["parameters"]["phi_m"]["value"].get<double>(), kPhiM, 1e-9);
  EXPECT_EQ(j["fits"][1]["model"], "boyer-mu");
  EXPECT_DOUBLE_EQ(j["rows"][0]["target"].get<double>(), 1e-4);
  EXPECT_TRUE(j["rows"][0].contains("mu_yy"));
  // The recorded fits say which normal stress J and mu rest on.
  const auto recorded = ResultsStore::open_read_only(db).query(
      "SELECT json_extract(parameters_json, '$.normal_stress') FROM fits "
      "WHERE model IN ('boyer-phi-of-J', 'boyer-mu') ORDER BY id DESC LIMIT 2");
  ASSERT_EQ(recorded.rows.size(), 2u);
  for (const auto& row : recorded.rows) EXPECT_EQ(text_value(row[0]).value_or(""), "yy");

  ASSERT_EQ(run_command(fmt::format("--db '{}' --campaign stress --json", db), out), 0)
      << read(out + ".err");
  EXPECT_EQ(read(out + ".err"), "");
  const nlohmann::json s = nlohmann::json::parse(read(out));
  EXPECT_EQ(s["control"], "stress");
  EXPECT_TRUE(s["fits"].empty());
  EXPECT_TRUE(s["rows"][0].contains("stress_stiffness_number_measured"));

  // Mixed modes: exit 2, the field named.
  EXPECT_EQ(WEXITSTATUS(run_command(fmt::format("--db '{}'", db), out)), 2);
  EXPECT_NE(read(out + ".err").find("mix control modes"), std::string::npos)
      << read(out + ".err");

  if (!analysis::gnuplot_available()) GTEST_SKIP() << "no gnuplot: figures not checked";
  const std::string text = tmp.file("out.txt");
  ASSERT_EQ(run_command(fmt::format("--db '{}' --campaign boyer --plot '{}'", db,
                                    tmp.file("b.png")), text), 0) << read(text + ".err");
  EXPECT_GT(fs::file_size(tmp / "b.png"), 0u);
  EXPECT_GT(fs::file_size(tmp / "b_mu_J.png"), 0u);
  EXPECT_NE(read(text).find("fitted phi_m = "), std::string::npos) << read(text);
  // boyer-mu's phi_m is named after the fit it came from: phi(J), not boyer-phi.
  EXPECT_NE(read(text).find("(fixed from boyer-phi-of-J, error propagated)"),
            std::string::npos) << read(text);
  ASSERT_EQ(run_command(fmt::format("--db '{}' --campaign stress --plot '{}'", db,
                                    tmp.file("s.png")), text), 0) << read(text + ".err");
  EXPECT_GT(fs::file_size(tmp / "s.png"), 0u);
  EXPECT_GT(fs::file_size(tmp / "s_eta_gdot.png"), 0u);
}

}  // namespace
}  // namespace rheo
