// From stored runs to flow-curve rows: the replica key of a point's JSON, analysis_json read
// back, replicas grouped and combined with combine_replicas, flags joined, fit outcomes per
// stored point; and fits recorded in the store (schema v2 tables fits, fit_points).
#include "temp_dir.h"
#include "analysis/flow_curve_rows.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "analysis/fit_data_from_table.h"
#include "analysis/analysis_record.h"
#include "analysis/point_keys.h"
#include "store/results_store.h"

namespace rheo {
namespace {
using test_support::TempDir;
namespace fs = std::filesystem;
using analysis::QualityFlag;
using analysis::StoredRun;
using analysis::flow_curve_key;
using analysis::replica_group_key;
using analysis::run_rheology_from_json;
using analysis::stored_run_flags;

StoredRun run(const std::string& hash, const std::string& group, int replica, double phi,
              double eta, double eta_err, analysis::QualityFlags flags = {}) {
  StoredRun r;
  r.point_hash = hash;
  r.replica_group = group;
  r.replica = replica;
  r.phi = phi;
  r.shear_rate = 0.01;
  r.flags = flags;
  auto& q = r.run.quantities;
  q.eta_r = {eta, eta_err};
  q.pressure = {2 * eta, eta_err};
  q.eta_n = {3 * eta, eta_err};
  q.n1 = {0.1, 0.01};
  q.n2 = {-0.2, 0.02};
  q.mu_m = {eta / 10, eta_err / 10};
  q.viscous_number = {1 / eta, eta_err / (eta * eta)};
  r.run.steady_state.no_plateau = flags.count(QualityFlag::kNoPlateau) > 0;
  return r;
}

TEST(StoredAnalysis, ReplicaKeyIgnoresSeedReplicaAndDumpInterval) {
  const std::string a =
      R"({"a_over_L":0.068,"dump_every":0,"mu":0.1,"phi":0.5,"replica":0,"seed":4242})";
  const std::string b =
      R"({"seed":1004242,"replica":1,"phi":0.5,"mu":0.1,"dump_every":100,"a_over_L":0.068})";
  const std::string c =
      R"({"a_over_L":0.068,"dump_every":0,"mu":0.2,"phi":0.5,"replica":0,"seed":4242})";
  EXPECT_EQ(replica_group_key(a), replica_group_key(b));
  EXPECT_NE(replica_group_key(a), replica_group_key(c));
  const std::string d =
      R"({"a_over_L":0.068,"dump_every":0,"mu":0.1,"phi":0.55,"replica":0,"seed":4242})";
  EXPECT_NE(replica_group_key(a), replica_group_key(d));
  EXPECT_EQ(flow_curve_key(a), flow_curve_key(d));
  EXPECT_THROW(replica_group_key("[1]"), std::runtime_error);
}

TEST(StoredAnalysis, ReadsBackWhatTheRunnerStores) {
  const std::string json = R"({"eta_r":{"mean":8.5,"std_error":0.4},
    "pressure":{"mean":0.011,"std_error":0.0013},"eta_n":{"mean":5.5,"std_error":0.66},
    "n1":{"mean":0.27,"std_error":0.33},"n2":{"mean":null,"std_error":null},
    "mu_m":{"mean":1.57,"std_error":0.12},"viscous_number":{"mean":0.18,"std_error":0.02},
    "steady_state":{"cut_index":1001,"cut_strain":1.0009,"cut_at_limit":true,
      "n_retained":1001,"statistical_inefficiency":178.7,"n_effective":5.6,
      "correlation_strain":0.18,"trend_slope":-2.5,"trend_slope_error":0.44,
      "no_plateau":true,"no_plateau_reason":"significant drift"}})";
  const auto r = run_rheology_from_json(json, 0.01, 0.2);
  EXPECT_DOUBLE_EQ(r.quantities.eta_r.mean, 8.5);
  EXPECT_DOUBLE_EQ(r.quantities.eta_r.std_error, 0.4);
  EXPECT_DOUBLE_EQ(r.quantities.mu_m.mean, 1.57);
  EXPECT_DOUBLE_EQ(r.quantities.viscous_number.std_error, 0.02);
  EXPECT_TRUE(std::isnan(r.quantities.n2.mean));
  EXPECT_EQ(r.steady_state.cut_index, 1001u);
  EXPECT_DOUBLE_EQ(r.steady_state.cut_strain, 1.0009);
  EXPECT_TRUE(r.steady_state.no_plateau);
  EXPECT_EQ(r.steady_state.no_plateau_reason, "significant drift");
  EXPECT_DOUBLE_EQ(r.steady_state.mean, 8.5);
  EXPECT_DOUBLE_EQ(r.shear_rate, 0.01);
  EXPECT_THROW(run_rheology_from_json("not json", 1, 1), std::runtime_error);
}

TEST(StoredAnalysis, AStoreFromBeforeErrorUncertainIsReadAsToday) {
  // Until issue 20 an unresolved correlation time was stored as no_plateau, with its reasons
  // in one list: the uncertain ones become error_uncertain, the biased ones stay.
  const std::string old_uncertain = R"({"eta_r":{"mean":8.5,"std_error":0.4},
    "steady_state":{"n_retained":1800,"n_effective":6.2,"no_plateau":true,
      "no_plateau_reason":"autocorrelation time unresolved"}})";
  const auto u = run_rheology_from_json(old_uncertain, 0.01, 0.2);
  EXPECT_FALSE(u.steady_state.no_plateau);
  EXPECT_TRUE(u.steady_state.no_plateau_reason.empty());
  EXPECT_TRUE(u.steady_state.error_uncertain);
  EXPECT_EQ(u.steady_state.error_uncertain_reason, "autocorrelation time unresolved");
  const analysis::QualityFlags column = {QualityFlag::kNoPlateau, QualityFlag::kInertia};
  EXPECT_EQ(stored_run_flags(column, old_uncertain),
            (analysis::QualityFlags{QualityFlag::kErrorUncertain, QualityFlag::kInertia}));

  const std::string old_both = R"({"steady_state":{"no_plateau":true,"no_plateau_reason":
    "autocorrelation time unresolved; fewer than 5 independent samples; significant drift"}})";
  const auto b = run_rheology_from_json(old_both, 0.01, 0.2);
  EXPECT_TRUE(b.steady_state.no_plateau);
  EXPECT_EQ(b.steady_state.no_plateau_reason, "significant drift");
  EXPECT_EQ(b.steady_state.error_uncertain_reason,
            "autocorrelation time unresolved; fewer than 5 independent samples");
  EXPECT_EQ(stored_run_flags({QualityFlag::kNoPlateau}, old_both),
            (analysis::QualityFlags{QualityFlag::kNoPlateau, QualityFlag::kErrorUncertain}));

  // A true transient of an old store is unchanged; so is a run without a steady state.
  const std::string old_short = R"({"steady_state":{"no_plateau":true,
    "no_plateau_reason":"shorter than the minimum transient"}})";
  EXPECT_EQ(stored_run_flags({QualityFlag::kNoPlateau}, old_short),
            analysis::QualityFlags{QualityFlag::kNoPlateau});
  EXPECT_EQ(stored_run_flags({QualityFlag::kNoPlateau}, R"({"eta_r":{"mean":1}})"),
            analysis::QualityFlags{QualityFlag::kNoPlateau});

  // Today's records are taken as stored.
  const std::string now = R"({"steady_state":{"no_plateau":false,"no_plateau_reason":"",
    "error_uncertain":true,"error_uncertain_reason":"autocorrelation time unresolved"}})";
  EXPECT_EQ(stored_run_flags({QualityFlag::kErrorUncertain}, now),
            analysis::QualityFlags{QualityFlag::kErrorUncertain});
  EXPECT_TRUE(run_rheology_from_json(now, 0.01, 0.2).steady_state.error_uncertain);
}

TEST(FlowCurveRows, ReplicasOfOnePointAreCombinedLikeCombineReplicas) {
  const std::vector<StoredRun> runs = {
      run("c0", "phi0.55", 0, 0.55, 30, 2),
      run("a1", "phi0.5", 1, 0.5, 16, 1),
      run("a0", "phi0.5", 0, 0.5, 14, 1),
      run("b0", "phi0.45", 0, 0.45, 8, 0.5, {QualityFlag::kNoPlateau}),
  };
  const auto points = analysis::group_replicas(runs);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_DOUBLE_EQ(points[0].row.phi, 0.45);
  EXPECT_DOUBLE_EQ(points[1].row.phi, 0.5);
  EXPECT_DOUBLE_EQ(points[2].row.phi, 0.55);

  const auto& pair = points[1];
  EXPECT_EQ(pair.row.n_replicas, 2u);
  EXPECT_EQ(pair.point_hashes, (std::vector<std::string>{"a0", "a1"}));
  EXPECT_EQ(pair.row.point, "a0");
  const auto expected = analysis::combine_replicas({runs[2].run, runs[1].run});
  EXPECT_DOUBLE_EQ(pair.row.quantities.eta_r.mean, 15);
  EXPECT_DOUBLE_EQ(pair.row.quantities.eta_r.mean, expected.quantities.eta_r.mean);
  EXPECT_DOUBLE_EQ(pair.row.quantities.eta_r.std_error, expected.quantities.eta_r.std_error);
  // between-replica error std/sqrt(n) = sqrt(2)/sqrt(2) = 1 > pooled sqrt(2)/2
  EXPECT_DOUBLE_EQ(pair.row.quantities.eta_r.std_error, 1.0);
  EXPECT_DOUBLE_EQ(pair.row.quantities.mu_m.mean, expected.quantities.mu_m.mean);
  EXPECT_DOUBLE_EQ(pair.row.quantities.viscous_number.mean,
                   expected.quantities.viscous_number.mean);
  EXPECT_TRUE(pair.row.flags.empty());

  EXPECT_EQ(points[0].row.flags, analysis::QualityFlags{QualityFlag::kNoPlateau});
  EXPECT_EQ(points[2].row.n_replicas, 1u);
  EXPECT_DOUBLE_EQ(points[2].row.quantities.eta_r.std_error, 2);
}

TEST(FlowCurveRows, FlagsOfAnyReplicaFlagTheRowAndDuplicatesCountOnce) {
  std::vector<StoredRun> runs = {
      run("a0", "g", 0, 0.5, 14, 1),
      run("a1", "g", 1, 0.5, 16, 1, {QualityFlag::kNoPlateau, QualityFlag::kInertia}),
      run("a0", "g", 0, 0.5, 14, 1),  // the same point again, from a second campaign
  };
  const auto points = analysis::group_replicas(runs);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].row.n_replicas, 2u);
  EXPECT_EQ(points[0].row.flags,
            (analysis::QualityFlags{QualityFlag::kNoPlateau, QualityFlag::kInertia}));
  runs.push_back(run("a2", "g", 2, 0.51, 15, 1));
  EXPECT_THROW(analysis::group_replicas(runs), std::invalid_argument);
  EXPECT_TRUE(analysis::group_replicas({}).empty());
}

TEST(FlowCurveRows, FitOutcomesCoverEveryReplica) {
  const auto points = analysis::group_replicas({
      run("a0", "g1", 0, 0.45, 8, 0.5),
      run("a1", "g1", 1, 0.45, 8.2, 0.5),
      run("b0", "g2", 0, 0.5, 14, 1, {QualityFlag::kNoPlateau}),
      run("c0", "g3", 0, 0.55, 30, 2),
  });
  analysis::FitResult fit;
  fit.used = {0, 2};
  fit.excluded = {{1, "flagged: no_plateau"}};
  const auto outcomes = analysis::fit_point_outcomes(points, fit);
  ASSERT_EQ(outcomes.size(), 4u);
  EXPECT_EQ(outcomes[0].point_hash, "a0");
  EXPECT_TRUE(outcomes[0].used);
  EXPECT_EQ(outcomes[1].point_hash, "a1");
  EXPECT_TRUE(outcomes[1].used);
  EXPECT_EQ(outcomes[2].point_hash, "b0");
  EXPECT_FALSE(outcomes[2].used);
  EXPECT_EQ(outcomes[2].reason, "flagged: no_plateau");
  EXPECT_EQ(outcomes[3].point_hash, "c0");
  EXPECT_TRUE(outcomes[3].used);
  EXPECT_TRUE(outcomes[3].reason.empty());

  // The table built from these rows feeds the fits index-aligned: a real fit agrees.
  const auto rows = analysis::flow_curve_rows(points);
  const auto mp = analysis::fit_maron_pierce(analysis::viscosity_fit_data(rows));
  const auto real = analysis::fit_point_outcomes(points, mp);
  EXPECT_FALSE(real[2].used);
  EXPECT_EQ(real[2].reason, "flagged: no_plateau");
}

PointRecord point(const std::string& hash, double phi) {
  PointRecord record;
  record.hash = hash;
  record.json = nlohmann::json{{"phi", phi}}.dump();
  record.point.phi = phi;
  record.point.a_over_L = 0.068;
  record.settings.shear_rate = 0.01;
  record.settings.fluid_viscosity = 1;
  return record;
}

std::int64_t count(const ResultsStore& store, const std::string& sql) {
  return std::get<std::int64_t>(store.query(sql).rows.at(0).at(0));
}

TEST(FitRecords, AFitAndItsPointsAreStoredTogether) {
  TempDir tmp;
  auto store = ResultsStore::open(tmp.file("fits.db"));
  const auto campaign = store.upsert_campaign("c", "{}");
  store.add_points(campaign, {point("p1", 0.45), point("p2", 0.5)});

  FitRecord fit;
  fit.campaign = "c";
  fit.model = "maron-pierce";
  fit.parameters_json = R"({"parameters":{"phi_J":{"value":0.63,"std_error":0.01}}})";
  fit.chi2 = 1.5;
  fit.dof = 0;
  fit.converged = true;
  fit.where_clause = "phi > 0.4";
  fit.points = {{"p1", true, ""}, {"p2", false, "flagged: no_plateau"}};
  const auto id = store.record_fit(fit);
  EXPECT_GT(id, 0);
  EXPECT_EQ(count(store, "SELECT count(*) FROM fits"), 1);
  EXPECT_EQ(count(store, "SELECT count(*) FROM fit_points WHERE fit_id = " + std::to_string(id)),
            2);
  const auto row = store.query(
      "SELECT campaign, model, chi2, chi2_per_dof, converged, where_clause, include_flagged, "
      "json_extract(parameters_json, '$.parameters.phi_J.value') FROM fits");
  EXPECT_EQ(std::get<std::string>(row.rows[0][0]), "c");
  EXPECT_EQ(std::get<std::string>(row.rows[0][1]), "maron-pierce");
  EXPECT_DOUBLE_EQ(std::get<double>(row.rows[0][2]), 1.5);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(row.rows[0][3]));
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][4]), 1);
  EXPECT_EQ(std::get<std::string>(row.rows[0][5]), "phi > 0.4");
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][6]), 0);
  EXPECT_DOUBLE_EQ(std::get<double>(row.rows[0][7]), 0.63);
  const auto reason = store.query("SELECT reason FROM fit_points WHERE point_hash = 'p2'");
  EXPECT_EQ(std::get<std::string>(reason.rows[0][0]), "flagged: no_plateau");

  // An unknown point: nothing of the fit is stored.
  fit.points.push_back({"nope", true, ""});
  EXPECT_ANY_THROW(store.record_fit(fit));
  EXPECT_EQ(count(store, "SELECT count(*) FROM fits"), 1);

  auto read_only = ResultsStore::open_read_only(tmp.file("fits.db"));
  EXPECT_THROW(read_only.record_fit(fit), std::logic_error);
}

}  // namespace
}  // namespace rheo
