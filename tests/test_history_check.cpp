// Hysteresis in a flow curve (analysis/history_check.h, point_keys.h): which rows count as
// the same point reached two ways, when they disagree, and the flag and report line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analysis/history_check.h"
#include "analysis/point_keys.h"

namespace rheo::analysis {
namespace {

FlowCurvePoint row(const std::string& hash, double phi, double eta, double err,
                   const std::string& group, bool continued) {
  FlowCurvePoint p;
  p.row.point = hash;
  p.row.phi = phi;
  p.row.n_replicas = 4;
  p.row.quantities.eta_r = {eta, err};
  p.history_group = group;
  p.continued = continued;
  return p;
}

TEST(HistoryKeys, UpAndDownChainsAreOneHistoryGroupButTwoReplicaGroups) {
  const std::string up = R"({"approach_strain":0.16,"chain_phi":0.58,"continues_from":"aaaa",
    "mu":0.1,"phi":0.61,"previous_phi":0.6,"replica":1,"seed":1777,"start":"continue",
    "strain":1,"target_error":0.05})";
  const std::string down = R"({"approach_strain":0.17,"chain_phi":0.64,"continues_from":"bbbb",
    "mu":0.1,"phi":0.61,"previous_phi":0.62,"replica":0,"seed":777,"start":"continue",
    "strain":1,"target_error":0.05})";
  const std::string fresh = R"({"mu":0.1,"phi":0.61,"replica":0,"seed":777,"strain":1.5,
    "target_error":0.05})";
  EXPECT_NE(replica_group_key(up), replica_group_key(down));
  EXPECT_EQ(history_group_key(up), history_group_key(down));
  // A steady fresh run of other length and stopping rule is the same point too.
  EXPECT_EQ(history_group_key(up), history_group_key(fresh));
  // Replicas of one chain position continue from different points: one replica group.
  std::string other_replica = up;
  other_replica.replace(other_replica.find("aaaa"), 4, "cccc");
  EXPECT_EQ(replica_group_key(other_replica), replica_group_key(up));
  // One flow curve: the chain's bookkeeping is no curve parameter.
  EXPECT_EQ(flow_curve_key(up), flow_curve_key(down));
  // A protocol run's length is part of what it measures.
  const std::string reversal_1 = R"({"mu":0.1,"phi":0.5,"protocol":"reversal","strain":1})";
  const std::string reversal_2 = R"({"mu":0.1,"phi":0.5,"protocol":"reversal","strain":2})";
  EXPECT_NE(history_group_key(reversal_1), history_group_key(reversal_2));
}

TEST(HistoryCheck, RowsOfOneGroupBeyondTwoSigmasAreFlagged) {
  std::vector<FlowCurvePoint> points = {
      row("up61", 0.61, 200, 10, "g61", true),  row("down61", 0.61, 260, 12, "g61", true),
      row("up60", 0.60, 150, 10, "g60", true),  row("down60", 0.60, 170, 10, "g60", true),
      row("other", 0.61, 500, 10, "h61", false)};
  const auto found = history_disagreements(points);
  // 60 / hypot(10, 12) = 3.84 sigmas; 20 / hypot(10, 10) = 1.41: within; other group apart.
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].first, 0u);
  EXPECT_EQ(found[0].second, 1u);
  EXPECT_NEAR(found[0].sigmas, 60 / std::hypot(10.0, 12.0), 1e-12);
  flag_history_dependence(points, found);
  EXPECT_TRUE(points[0].row.flags.count(QualityFlag::kHistoryDependent));
  EXPECT_TRUE(points[1].row.flags.count(QualityFlag::kHistoryDependent));
  EXPECT_FALSE(points[2].row.flags.count(QualityFlag::kHistoryDependent));
  EXPECT_FALSE(points[4].row.flags.count(QualityFlag::kHistoryDependent));
  // The flag leaves the rows out of fits (only error_uncertain stays in).
  EXPECT_TRUE(excludes_from_fits(QualityFlag::kHistoryDependent));
  const std::string text = history_disagreement_text(points, found[0]);
  EXPECT_NE(text.find("phi = 0.61"), std::string::npos) << text;
  EXPECT_NE(text.find("3.8 combined s.e."), std::string::npos) << text;
  EXPECT_NE(text.find("up61"), std::string::npos) << text;
  EXPECT_NE(text.find("down61"), std::string::npos) << text;
}

TEST(HistoryCheck, RowsWithoutAnErrorAreNotCompared) {
  std::vector<FlowCurvePoint> points = {row("a", 0.5, 10, NAN, "g", true),
                                        row("b", 0.5, 20, 1, "g", false)};
  EXPECT_TRUE(history_disagreements(points).empty());
  EXPECT_EQ(to_string(QualityFlag::kHistoryDependent), "history_dependent");
  EXPECT_EQ(parse_quality_flag("history_dependent"), QualityFlag::kHistoryDependent);
}

}  // namespace
}  // namespace rheo::analysis
