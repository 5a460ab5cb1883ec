// Replicas decide for a point (replica_choice.h, flow_curve_rows.h): biased replicas are
// left out while two clean ones remain, error_uncertain replicas are inflated and stop
// mattering from three replicas on; a single error_uncertain run is fitted with its
// inflated error; a true transient is left out of the fits as before.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/fit_data_from_table.h"
#include "analysis/flow_curve_rows.h"
#include "analysis/replica_choice.h"
#include "analysis/uncertain_error.h"

namespace rheo::analysis {
namespace {

using Idx = std::vector<std::size_t>;
const ReplicaDoubt kClean{false, false}, kUncertain{false, true}, kBiased{true, false},
    kBoth{true, true};

TEST(ReplicaChoice, ThreeReplicasWithUncertainErrorsAreNotInDoubt) {
  const ReplicaChoice c = choose_replicas({kUncertain, kClean, kUncertain});
  EXPECT_EQ(c.used, (Idx{0, 1, 2}));
  EXPECT_TRUE(c.left_out.empty());
  EXPECT_FALSE(c.no_plateau);
  EXPECT_FALSE(c.error_uncertain);  // the spread of three replicas is the error
}

TEST(ReplicaChoice, ABiasedReplicaIsLeftOutWhileTwoCleanRemain) {
  const ReplicaChoice c = choose_replicas({kClean, kBoth, kClean});
  EXPECT_EQ(c.used, (Idx{0, 2}));
  EXPECT_EQ(c.left_out, (Idx{1}));
  EXPECT_FALSE(c.no_plateau);
  EXPECT_FALSE(c.error_uncertain);
  // Two left of three, one uncertain: two replicas' spread is no error, so it stays doubtful.
  const ReplicaChoice u = choose_replicas({kUncertain, kBiased, kClean});
  EXPECT_EQ(u.used, (Idx{0, 2}));
  EXPECT_TRUE(u.error_uncertain);
  EXPECT_FALSE(u.no_plateau);
}

TEST(ReplicaChoice, FewerThanTwoCleanFlagsThePointWithAllItsReplicas) {
  const ReplicaChoice c = choose_replicas({kBiased, kClean, kBiased});
  EXPECT_EQ(c.used, (Idx{0, 1, 2}));
  EXPECT_TRUE(c.left_out.empty());
  EXPECT_TRUE(c.no_plateau);
  const ReplicaChoice single = choose_replicas({kBiased});  // a single transient: as before
  EXPECT_TRUE(single.no_plateau);
  const ReplicaChoice one = choose_replicas({kUncertain});
  EXPECT_FALSE(one.no_plateau);
  EXPECT_TRUE(one.error_uncertain);
  EXPECT_FALSE(choose_replicas({kClean}).no_plateau);
  EXPECT_TRUE(choose_replicas({}).used.empty());
}

TEST(UncertainError, FactorIsTheBiasCorrectionTimesTheStudentQuantile) {
  // n = 1000: W = 250, the window keeps 1 - 501/1000 of the variance. nu = 1 and 2 have
  // closed forms: t_1(p) = tan(pi (p - 1/2)), t_2(p) = (2p - 1) / sqrt(2 p (1 - p)).
  const double p = 0.8413447460685429, kept = 1 - 501.0 / 1000;
  EXPECT_NEAR(uncertain_error_factor(1000, 2.0), std::tan(M_PI * (p - 0.5)) / std::sqrt(kept),
              1e-9);
  EXPECT_NEAR(uncertain_error_factor(1000, 3.0),
              (2 * p - 1) / std::sqrt(2 * p * (1 - p)) / std::sqrt(kept), 1e-9);
  // Fewer samples than one: nu stays 1; unknowns take the conservative ends.
  EXPECT_DOUBLE_EQ(uncertain_error_factor(1000, 0.5), uncertain_error_factor(1000, 2.0));
  EXPECT_NEAR(uncertain_error_factor(0, NAN), std::tan(M_PI * (p - 0.5)) * std::sqrt(2.0), 1e-9);
  // Many samples: the Student quantile tends to 1, the factor to sqrt(2).
  EXPECT_NEAR(uncertain_error_factor(1000, 1e6), 1 / std::sqrt(kept), 1e-5);
  // The runs (n_eff 5-8): about 1.5.
  EXPECT_GT(uncertain_error_factor(1800, 6.0), 1.5);
  EXPECT_LT(uncertain_error_factor(1800, 6.0), 1.6);
}

StoredRun stored(const std::string& hash, int replica, double phi, double eta, double err,
                 QualityFlags flags, std::size_t n = 1800, double n_eff = 6) {
  StoredRun r;
  r.point_hash = hash;
  r.replica_group = "phi" + std::to_string(phi);
  r.replica = replica;
  r.phi = phi;
  r.shear_rate = 0.01;
  r.flags = flags;
  auto& q = r.run.quantities;
  q.eta_r = {eta, err};
  q.pressure = {2 * eta, 2 * err};
  q.eta_n = {3 * eta, 3 * err};
  q.n1 = {0.1, 0.01};
  q.n2 = {-0.2, 0.02};
  q.mu_m = {0.35, 0.01};
  q.viscous_number = {1 / eta, err / (eta * eta)};
  r.run.steady_state.n_retained = n;
  r.run.steady_state.n_effective = n_eff;
  r.run.steady_state.no_plateau = flags.count(QualityFlag::kNoPlateau) > 0;
  r.run.steady_state.no_plateau_reason = r.run.steady_state.no_plateau ? "significant drift" : "";
  r.run.steady_state.error_uncertain = flags.count(QualityFlag::kErrorUncertain) > 0;
  r.run.steady_state.error_uncertain_reason =
      r.run.steady_state.error_uncertain ? "autocorrelation time unresolved" : "";
  return r;
}

const QualityFlags kNone{}, kU{QualityFlag::kErrorUncertain}, kB{QualityFlag::kNoPlateau},
    kBU{QualityFlag::kNoPlateau, QualityFlag::kErrorUncertain};

TEST(FlowCurveRowsReplicas, ADriftingReplicaIsLeftOutOfTheMeanWithANote) {
  const auto points = group_replicas({stored("a", 0, 0.5, 20, 1, kNone),
                                      stored("b", 1, 0.5, 22, 1, kNone),
                                      stored("c", 2, 0.5, 35, 2, kBU)});
  ASSERT_EQ(points.size(), 1u);
  const FlowCurvePoint& p = points[0];
  EXPECT_TRUE(p.row.flags.empty());
  EXPECT_EQ(p.row.n_replicas, 2u);
  EXPECT_DOUBLE_EQ(p.row.quantities.eta_r.mean, 21);  // without the drifting 35
  EXPECT_EQ(p.point_hashes, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(p.left_out.size(), 1u);
  EXPECT_EQ(p.left_out[0].point_hash, "c");
  EXPECT_EQ(p.left_out[0].reason, "no_plateau (significant drift)");
  EXPECT_TRUE(p.inflated.empty());  // a left-out replica's error is not used at all

  // The fit's record: the left-out replica is unused, the others follow their row.
  FitResult fit;
  fit.used = {0};
  const auto outcomes = fit_point_outcomes(points, fit);
  ASSERT_EQ(outcomes.size(), 3u);
  EXPECT_TRUE(outcomes[0].used);
  EXPECT_TRUE(outcomes[1].used);
  EXPECT_FALSE(outcomes[2].used);
  EXPECT_EQ(outcomes[2].reason, "left out of the point's mean: no_plateau (significant drift)");
}

TEST(FlowCurveRowsReplicas, ThreeReplicasTakeTheirErrorFromTheSpread) {
  const auto runs = std::vector<StoredRun>{stored("a", 0, 0.5, 20, 0.5, kU),
                                           stored("b", 1, 0.5, 24, 0.5, kNone),
                                           stored("c", 2, 0.5, 22, 0.5, kNone)};
  const auto points = group_replicas(runs);
  const FlowCurvePoint& p = points[0];
  EXPECT_TRUE(p.row.flags.empty());
  EXPECT_EQ(p.row.n_replicas, 3u);
  // Between-replica error std(20, 24, 22)/sqrt(3) = 2/sqrt(3) beats the pooled one even
  // with a's error inflated (sqrt((0.5 f)^2 + 0.5) / 3 ~ 0.32).
  EXPECT_NEAR(p.row.quantities.eta_r.std_error, 2 / std::sqrt(3.0), 1e-12);
  ASSERT_EQ(p.inflated.size(), 1u);
  EXPECT_DOUBLE_EQ(p.inflated[0].factor, uncertain_error_factor(1800, 6));
  EXPECT_EQ(p.inflated[0].reason, "error_uncertain (autocorrelation time unresolved)");
}

TEST(FlowCurveRowsReplicas, ASingleUncertainRunIsFittedWithItsInflatedError) {
  const double f = uncertain_error_factor(1800, 6);
  const std::vector<StoredRun> runs = {
      stored("p40", 0, 0.40, std::pow(1 - 0.40 / 0.63, -2), 0.2, kNone),
      stored("p45", 0, 0.45, std::pow(1 - 0.45 / 0.63, -2), 0.4, kU),
      stored("p50", 0, 0.50, std::pow(1 - 0.50 / 0.63, -2), 0.8, kNone),
      stored("p55", 0, 0.55, std::pow(1 - 0.55 / 0.63, -2), 2.0, kNone),
  };
  const auto points = group_replicas(runs);
  ASSERT_EQ(points.size(), 4u);
  const FlowCurveRow& uncertain = points[1].row;
  EXPECT_EQ(uncertain.flags, kU);
  EXPECT_DOUBLE_EQ(uncertain.quantities.eta_r.std_error, 0.4 * f);
  EXPECT_DOUBLE_EQ(uncertain.quantities.mu_m.std_error, 0.01 * f);  // every quantity
  EXPECT_DOUBLE_EQ(uncertain.quantities.eta_r.mean, runs[1].run.quantities.eta_r.mean);

  const auto rows = flow_curve_rows(points);
  const FitData data = viscosity_fit_data(rows);
  EXPECT_EQ(data.exclusion[1], "");  // error_uncertain alone does not leave a row out
  EXPECT_DOUBLE_EQ(data.sigma[1], 0.4 * f);
  const FitResult mp = fit_maron_pierce(data);
  ASSERT_TRUE(mp.converged) << mp.message;
  EXPECT_EQ(mp.used, (Idx{0, 1, 2, 3}));
  EXPECT_NEAR(mp.value("phi_J"), 0.63, 1e-5);  // exact data
}

TEST(FlowCurveRowsReplicas, ATrueTransientIsLeftOutOfTheFitsAsBefore) {
  const std::vector<StoredRun> runs = {
      stored("p40", 0, 0.40, 7.5, 0.2, kNone),  stored("p45", 0, 0.45, 12.2, 0.4, kNone),
      stored("p50", 0, 0.50, 23.5, 0.8, kNone), stored("p55", 0, 0.55, 40, 2.0, kB),
      stored("q55", 1, 0.55, 45, 2.0, kBU),
  };
  const auto points = group_replicas(runs);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[3].row.flags, kBU);  // two biased replicas: flagged, both kept
  EXPECT_EQ(points[3].row.n_replicas, 2u);
  EXPECT_TRUE(points[3].left_out.empty());
  const FitData data = viscosity_fit_data(flow_curve_rows(points));
  EXPECT_EQ(data.exclusion[3], "no_plateau");
  const FitResult mp = fit_maron_pierce(data);
  ASSERT_EQ(mp.excluded.size(), 1u);
  EXPECT_EQ(mp.excluded[0].index, 3u);
  EXPECT_EQ(mp.excluded[0].reason, "flagged: no_plateau");
  // --include-flagged still takes it.
  EXPECT_EQ(viscosity_fit_data(flow_curve_rows(points), true).exclusion[3], "");
}

}  // namespace
}  // namespace rheo::analysis
