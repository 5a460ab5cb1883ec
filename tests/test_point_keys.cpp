// differing_keys: which settings other than phi, seed and replica differ among the points
// of a flow curve (flow-curve warns that they are fitted as one curve).
#include "analysis/point_keys.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace rheo::analysis {
namespace {

using Names = std::vector<std::string>;

TEST(DifferingKeys, PointsOfOneCurveDifferInNothing) {
  const std::string a = flow_curve_key(R"({"phi":0.4,"mu":0.1,"seed":1,"replica":0})");
  const std::string b = flow_curve_key(R"({"phi":0.5,"mu":0.1,"seed":2,"replica":1})");
  EXPECT_EQ(differing_keys({a, b}), Names{});
  EXPECT_EQ(differing_keys({a}), Names{});
  EXPECT_EQ(differing_keys({}), Names{});
}

TEST(DifferingKeys, NamesEveryKeyWithTwoValuesSorted) {
  const std::string a = flow_curve_key(R"({"phi":0.4,"mu":0.1,"strain":5,"n":1000})");
  const std::string b = flow_curve_key(R"({"phi":0.4,"mu":0.5,"strain":5,"n":2000})");
  const std::string c = flow_curve_key(R"({"phi":0.4,"mu":0.1,"strain":5,"n":1000})");
  EXPECT_EQ(differing_keys({a, b, c}), (Names{"mu", "n"}));
}

TEST(DifferingKeys, AKeyOnlySomeHaveIsComparedAmongThose) {
  EXPECT_EQ(differing_keys(Names{R"({"mu":0.1})", R"({"mu":0.1,"drag":true})"}), Names{});
  EXPECT_EQ(differing_keys(Names{R"({"drag":false})", "{}", R"({"drag":true})"}),
            Names{"drag"});
}

TEST(DifferingKeys, ValuesCompareAsJson) {
  EXPECT_EQ(differing_keys(Names{R"({"mu":0.1})", R"({"mu":"0.1"})"}), Names{"mu"});
  EXPECT_EQ(differing_keys(Names{R"({"o":{"a":1,"b":2}})", R"({"o":{"b":2,"a":1}})"}),
            Names{});
}

TEST(DifferingKeys, AKeyThatIsNoJsonObjectIsAnError) {
  EXPECT_THROW(differing_keys(Names{"{}", "not json"}), std::runtime_error);
}

}  // namespace
}  // namespace rheo::analysis
