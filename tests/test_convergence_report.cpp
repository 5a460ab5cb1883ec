// assess_convergence: errors against each axis's finest row, the base row's largest error,
// the Pareto front and the recommendation, on hand-made ladders whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/convergence_report.h"

namespace rheo::analysis {
namespace {

ConvergenceRow row(const char* axis, double eta, double err, double cost) {
  ConvergenceRow r;
  r.axis = axis;
  r.done = true;
  r.eta_r = eta;
  r.eta_r_err = err;
  r.cost = cost;
  return r;
}

TEST(ConvergenceReport, ErrorsAgainstTheFinestRowOfEachAxis) {
  const auto report = assess_convergence(
      {row("base", 10.5, 0.3, 10), row("timestep", 10.2, 0.4, 20), row("timestep", 10.0, 0.4, 80),
       row("N", 11.0, 0.3, 20)},
      0.03);
  const auto& r = report.rows;
  EXPECT_TRUE(r[2].reference);
  EXPECT_TRUE(r[3].reference);  // a single-row axis is its own reference
  EXPECT_FALSE(r[1].reference);
  EXPECT_NEAR(r[1].error, 0.02, 1e-12);
  EXPECT_NEAR(r[1].error_err, std::hypot(0.4, 0.4) / 10.0, 1e-12);
  EXPECT_NEAR(r[2].error, 0.0, 1e-12);
  EXPECT_NEAR(r[2].error_err, 0.04, 1e-12);  // a reference row: its own error only
  // The base row: +5 % against timestep's reference, -4.5 % against N's: the largest wins.
  ASSERT_EQ(report.base_errors.size(), 2u);
  EXPECT_EQ(report.base_errors[0].axis, "timestep");
  EXPECT_NEAR(report.base_errors[0].error, 0.05, 1e-12);
  EXPECT_NEAR(report.base_errors[1].error, (10.5 - 11.0) / 11.0, 1e-12);
  EXPECT_NEAR(r[0].error, 0.05, 1e-12);
}

TEST(ConvergenceReport, ParetoFrontAndCheapestWithinTolerance) {
  // Costs 10, 20, 40 with errors 10 %, 2 %, 5 % against the reference (cost 160); tiny
  // statistical errors, so only the tolerance decides.
  const auto report = assess_convergence(
      {row("base", 11.0, 0.01, 10), row("timestep", 10.2, 0.01, 20),
       row("timestep", 10.5, 0.01, 40), row("timestep", 10.0, 0.01, 160)},
      0.03);
  const auto& r = report.rows;
  EXPECT_TRUE(r[0].pareto);   // cheapest
  EXPECT_TRUE(r[1].pareto);   // closest
  EXPECT_FALSE(r[2].pareto);  // dearer and further than row 1
  EXPECT_FALSE(r[3].pareto);  // references are not candidates
  EXPECT_EQ(report.recommended, 1);
  // A looser tolerance recommends the cheaper base row.
  EXPECT_EQ(assess_convergence(report.rows, 0.12).recommended, 0);
}

TEST(ConvergenceReport, TwoSigmaQualifiesAndMissingRowsDoNot) {
  auto rows = std::vector<ConvergenceRow>{row("base", 12.0, 1.0, 10), row("timestep", 10.0, 0.5, 80)};
  // 20 % off, but the combined error is 1.118 / 10 = 11 %: within 2 sigma.
  EXPECT_EQ(assess_convergence(rows, 0.03).recommended, 0);
  rows[0].eta_r_err = 0.1;  // now 20 % at 1.1 % combined: outside
  EXPECT_EQ(assess_convergence(rows, 0.03).recommended, -1);
  rows[1].done = false;  // no reference: nothing is comparable
  const auto none = assess_convergence(rows, 0.03);
  EXPECT_TRUE(std::isnan(none.rows[0].error));
  EXPECT_EQ(none.recommended, -1);
  EXPECT_FALSE(none.rows[0].pareto);
}

}  // namespace
}  // namespace rheo::analysis
