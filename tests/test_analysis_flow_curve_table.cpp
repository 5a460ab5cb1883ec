// The flow-curve CSV round-trips exactly, and the table feeds the fits index-aligned.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "analysis/fit_data_from_table.h"
#include "analysis/flow_curve_table.h"

namespace rheo::analysis {
namespace {

std::vector<FlowCurveRow> sample_rows() {
  std::vector<FlowCurveRow> rows;
  for (int i = 0; i < 4; ++i) {
    FlowCurveRow r;
    r.point = "a1b2c3d" + std::to_string(i);
    r.phi = 0.45 + 0.05 * i + 1e-13;  // needs all 17 digits
    r.shear_rate = 1e-3;
    r.n_replicas = 3;
    r.quantities.eta_r = {10.0 / (i + 1) + 0.1, 0.123456789012345};
    r.quantities.eta_n = {std::exp(i), 1.0 / 3.0};
    r.quantities.n1 = {-5.5, 0.5};
    r.quantities.n2 = {NAN, NAN};  // not measured
    r.quantities.mu_m = {0.3 + 0.01 * i, 0.004};
    r.quantities.viscous_number = {0.01 / (i + 1), 1e-4};
    r.quantities.pressure = {2.5e-3, 1e-5};
    rows.push_back(r);
  }
  rows[1].flags = {QualityFlag::kNoPlateau, QualityFlag::kInertia};
  rows[2].point = "has,comma \"and quotes\"";
  return rows;
}

void expect_same(double a, double b) {
  if (std::isnan(a)) EXPECT_TRUE(std::isnan(b));
  else EXPECT_EQ(a, b);
}

TEST(FlowCurveCsv, RoundTripIsExact) {
  const std::vector<FlowCurveRow> rows = sample_rows();
  std::stringstream csv;
  write_flow_curve_csv(csv, rows);
  const std::string text = csv.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "point,phi,shear_rate,n_replicas,eta_r,eta_r_err,eta_n,eta_n_err,N1,N1_err,N2,"
            "N2_err,mu_m,mu_m_err,J,J_err,pressure,pressure_err,flags");
  const std::vector<FlowCurveRow> back = read_flow_curve_csv(csv);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].point, rows[i].point);
    EXPECT_EQ(back[i].phi, rows[i].phi);
    EXPECT_EQ(back[i].shear_rate, rows[i].shear_rate);
    EXPECT_EQ(back[i].n_replicas, rows[i].n_replicas);
    EXPECT_EQ(back[i].flags, rows[i].flags);
    for (auto m : {&RheologyQuantities::eta_r, &RheologyQuantities::eta_n,
                   &RheologyQuantities::n1, &RheologyQuantities::n2, &RheologyQuantities::mu_m,
                   &RheologyQuantities::viscous_number, &RheologyQuantities::pressure}) {
      expect_same((back[i].quantities.*m).mean, (rows[i].quantities.*m).mean);
      expect_same((back[i].quantities.*m).std_error, (rows[i].quantities.*m).std_error);
    }
  }
}

TEST(FlowCurveCsv, FileRoundTripAndErrors) {
  const auto path = std::filesystem::temp_directory_path() / "rheo_flow_curve_test.csv";
  write_flow_curve_csv(path, sample_rows());
  EXPECT_EQ(read_flow_curve_csv(path).size(), 4u);
  std::filesystem::remove(path);

  std::stringstream missing("point,phi\nx,0.5\n");
  EXPECT_THROW(read_flow_curve_csv(missing), std::runtime_error);
  std::stringstream csv;
  write_flow_curve_csv(csv, sample_rows());
  std::string text = csv.str();
  text.replace(text.find("0.45"), 4, "zero");
  std::stringstream bad(text);
  EXPECT_THROW(read_flow_curve_csv(bad), std::runtime_error);
  std::stringstream empty("");
  EXPECT_THROW(read_flow_curve_csv(empty), std::runtime_error);
}

TEST(FitDataFromTable, IndexAlignedWithFlagsAsReasons) {
  const std::vector<FlowCurveRow> rows = sample_rows();
  const FitData eta = viscosity_fit_data(rows);
  ASSERT_EQ(eta.x.size(), rows.size());
  EXPECT_EQ(eta.x[2], rows[2].phi);
  EXPECT_EQ(eta.y[2], rows[2].quantities.eta_r.mean);
  EXPECT_EQ(eta.exclusion[1], "no_plateau,inertia");
  EXPECT_EQ(eta.exclusion[0], "");
  EXPECT_EQ(viscosity_fit_data(rows, true).exclusion[1], "");
  const FitData mu = friction_fit_data(rows);
  EXPECT_EQ(mu.x[3], rows[3].quantities.viscous_number.mean);
  EXPECT_EQ(mu.x_sigma[3], rows[3].quantities.viscous_number.std_error);
  EXPECT_EQ(volume_fraction_fit_data(rows).y[0], rows[0].quantities.viscous_number.mean);
}

}  // namespace
}  // namespace rheo::analysis
