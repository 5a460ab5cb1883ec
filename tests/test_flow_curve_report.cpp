// The flow-curve report as text and JSON (analysis/flow_curve_report.h): its scope line,
// the quantity the first fit is quoted by, the record id, and null for what is unknown.
#include "analysis/flow_curve_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

FlowCurvePoint point(const std::string& hash, double phi, double eta) {
  FlowCurvePoint p;
  p.row.point = hash;
  p.row.phi = phi;
  p.row.shear_rate = 0.01;
  p.row.n_replicas = 1;
  p.row.quantities.eta_r = {eta, 0.1};
  p.point_hashes = {hash};
  return p;
}

FitResult fit(FitModel model, const std::string& name, double value, bool converged) {
  FitResult r;
  r.model = model;
  r.parameter_names = {name};
  r.values = {value};
  r.std_errors = {0.01};
  r.fixed = {false};
  r.covariance = {{1e-4}};
  r.converged = converged;
  r.message = converged ? "" : "too few usable points for the fit";
  r.chi2 = converged ? 1.5 : kNaN;
  r.chi2_per_dof = kNaN;
  return r;
}

TEST(FlowCurveReport, NoDonePointsSaySoWithTheScope) {
  FlowCurveReport report;
  report.campaign = "fc";
  report.where = "phi > 0.4";
  report.warnings = {"2 failed point(s) not shown (only done points are)"};
  EXPECT_EQ(flow_curve_text(report),
            "no done points (campaign fc, where phi > 0.4): no table, no fit\n"
            "warning: 2 failed point(s) not shown (only done points are)\n");
  report.campaign.clear();
  report.where.clear();
  report.warnings.clear();
  EXPECT_EQ(flow_curve_text(report), "no done points (every campaign): no table, no fit\n");
}

TEST(FlowCurveReport, TheFirstFitIsQuotedByItsJammingFraction) {
  FlowCurveReport report;
  report.db_path = "x.db";
  report.n_runs = 2;
  report.points = {point("aaaa", 0.45, 5), point("bbbb", 0.5, 9)};
  report.fits = {{fit(FitModel::kBoyerVolumeFraction, "phi_m", 0.6, true), 7}};
  const std::string boyer = flow_curve_text(report);
  EXPECT_NE(boyer.find("flow curve of every campaign: 2 point(s), 2 run(s);"), std::string::npos);
  EXPECT_NE(boyer.find("\nfitted phi_m = 0.600 ± 0.010\n"), std::string::npos) << boyer;
  EXPECT_NE(boyer.find("  recorded as fit 7 in x.db\n"), std::string::npos) << boyer;

  report.fits = {{fit(FitModel::kMaronPierce, "phi_J", kNaN, false), std::nullopt}};
  const std::string failed = flow_curve_text(report);
  EXPECT_NE(failed.find("fit maron-pierce: not possible: too few usable points for the fit\n"),
            std::string::npos) << failed;
  EXPECT_NE(failed.find("\nfitted phi_J: none (the fit could not run)\n"), std::string::npos);
  EXPECT_EQ(failed.find("recorded as fit"), std::string::npos);
}

TEST(FlowCurveReport, JsonHasNullForWhatIsUnknown) {
  FlowCurveReport report;
  report.db_path = "x.db";
  report.points = {point("aaaa", 0.45, 5)};
  report.fits = {{fit(FitModel::kMaronPierce, "phi_J", kNaN, false), std::nullopt}};
  report.files = {{"csv", "x.csv"}};
  const nlohmann::json j = flow_curve_json(report);
  EXPECT_TRUE(j["campaign"].is_null());
  EXPECT_EQ(j["where"], "");
  EXPECT_EQ(j["db"], "x.db");
  EXPECT_EQ(j["files"]["csv"], "x.csv");
  ASSERT_EQ(j["rows"].size(), 1u);
  EXPECT_EQ(j["rows"][0]["eta_r"]["mean"], 5);
  ASSERT_EQ(j["fits"].size(), 1u);
  EXPECT_TRUE(j["fits"][0]["fit_id"].is_null());
  EXPECT_TRUE(j["fits"][0]["chi2"].is_null());
  EXPECT_TRUE(j["fits"][0]["parameters"]["phi_J"]["value"].is_null());
  EXPECT_EQ(j["fits"][0]["model"], "maron-pierce");
}

TEST(FlowCurveReport, ParametersJsonKeepsTheOrderAndMarksFixedOnes) {
  FitResult r = fit(FitModel::kBoyerFriction, "mu1", 0.3, true);
  r.parameter_names = {"mu1", "phi_m"};
  r.values = {0.3, 0.6};
  r.std_errors = {0.02};  // shorter than the names: the missing error is null
  r.fixed = {false, true};
  const nlohmann::json j = fit_parameters_json(r);
  EXPECT_EQ(j["order"], (nlohmann::json{"mu1", "phi_m"}));
  EXPECT_EQ(j["parameters"]["mu1"]["std_error"], 0.02);
  EXPECT_TRUE(j["parameters"]["phi_m"]["std_error"].is_null());
  EXPECT_EQ(j["parameters"]["phi_m"]["fixed"], true);
  EXPECT_EQ(j["error_scale"], 1);
}

}  // namespace
}  // namespace rheo::analysis
