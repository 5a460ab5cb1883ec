// Canonical point JSON and its FNV-1a hash: the identity of a point in the store.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <functional>
#include <set>

#include "spec/campaign_spec.h"
#include "spec/point_hash.h"

namespace rheo {
namespace {

DimensionlessPoint example() {
  DimensionlessPoint p;
  p.a_over_L = 0.068;
  p.stiffness_number = 1e-5;
  p.stokes_number = 0.01;
  p.mu = 0.1;
  p.phi = 0.5;
  p.strain = 3;
  return p;
}

TEST(PointHash, FnvKnownVectors) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(fnv1a_64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a_64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a_64_hex("foobar"), "85944171f73967e8");
}

TEST(PointHash, CanonicalJsonIsSortedAndExact) {
  EXPECT_EQ(canonical_point_json(example()),
            R"({"a_over_L":0.068000000000000005,"dump_every":0,"h_cut":0.050000000000000003,)"
            R"("h_min":0.001,"kt_over_kn":0.69999999999999996,"mu":0.10000000000000001,)"
            R"("phi":0.5,"replica":0,"seed":123456,"size_ratio":1.3999999999999999,)"
            R"("stiffness_number":1.0000000000000001e-05,"stokes_number":0.01,"strain":3,)"
            R"("timestep":"auto"})");
  DimensionlessPoint p = example();
  p.timestep = 1e-4;
  EXPECT_NE(canonical_point_json(p).find(R"("timestep":0.0001)"), std::string::npos);
  // The canonical text is valid JSON holding the same values.
  const auto parsed = nlohmann::json::parse(canonical_point_json(p));
  EXPECT_DOUBLE_EQ(parsed["timestep"].get<double>(), 1e-4);
  EXPECT_EQ(parsed["seed"].get<int>(), 123456);
}

TEST(PointHash, IsSixteenHexDigits) {
  const std::string hash = point_hash(example());
  ASSERT_EQ(hash.size(), 16u);
  for (char c : hash) EXPECT_TRUE(std::isxdigit(c) && !std::isupper(c)) << hash;
  EXPECT_EQ(hash, fnv1a_64_hex(canonical_point_json(example())));
}

TEST(PointHash, NegativeZeroIsZero) {
  DimensionlessPoint a = example();
  DimensionlessPoint b = example();
  a.mu = 0.0;
  b.mu = -0.0;
  EXPECT_EQ(point_hash(a), point_hash(b));
}

TEST(PointHash, EveryFieldChangesTheHash) {
  const std::vector<std::function<void(DimensionlessPoint&)>> changes = {
      [](DimensionlessPoint& p) { p.a_over_L = 0.069; },
      [](DimensionlessPoint& p) { p.stiffness_number = 2e-5; },
      [](DimensionlessPoint& p) { p.stokes_number = 0.02; },
      [](DimensionlessPoint& p) { p.mu = 0.2; },
      [](DimensionlessPoint& p) { p.phi = 0.5000000000000001; },  // one ulp
      [](DimensionlessPoint& p) { p.strain = 4; },
      [](DimensionlessPoint& p) { p.size_ratio = 1.5; },
      [](DimensionlessPoint& p) { p.kt_over_kn = 0.5; },
      [](DimensionlessPoint& p) { p.h_min = 0.002; },
      [](DimensionlessPoint& p) { p.h_cut = 0.06; },
      [](DimensionlessPoint& p) { p.timestep = 1e-4; },
      [](DimensionlessPoint& p) { p.seed = 123457; },
      [](DimensionlessPoint& p) { p.replica = 1; },
      [](DimensionlessPoint& p) { p.dump_every = 1000; },
  };
  std::set<std::string> hashes = {point_hash(example())};
  for (const auto& change : changes) {
    DimensionlessPoint p = example();
    change(p);
    hashes.insert(point_hash(p));
  }
  EXPECT_EQ(hashes.size(), changes.size() + 1);
}

TEST(PointHash, StableAcrossKeyOrderAndSpelling) {
  const std::string a = R"({"name": "a", "base": {"a_over_L": 0.068,
      "stiffness_number": 1e-5, "stokes_number": 0.01, "mu": 0.1, "phi": 0.5,
      "strain": 3, "timestep": "auto"}, "sweep": {"mu": [0.1, 1]}})";
  const std::string b = R"({"sweep": {"mu": [0.10, 1.0]}, "base": {"strain": 3.0,
      "phi": 0.50, "mu": 0.3, "stokes_number": 1.0e-2, "stiffness_number": 0.00001,
      "a_over_L": 6.8e-2}, "name": "other_name"})";
  const auto pa = parse_campaign_spec(a).points();
  const auto pb = parse_campaign_spec(b).points();
  ASSERT_EQ(pa.size(), 2u);
  ASSERT_EQ(pb.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(canonical_point_json(pa[i]), canonical_point_json(pb[i]));
    EXPECT_EQ(point_hash(pa[i]), point_hash(pb[i]));
  }
  EXPECT_NE(point_hash(pa[0]), point_hash(pa[1]));
}

TEST(PointHash, PointToJson) {
  DimensionlessPoint p = example();
  p.replica = 2;
  p.seed = 125456;
  const nlohmann::json j = point_to_json(p);
  EXPECT_EQ(j["timestep"], "auto");
  EXPECT_DOUBLE_EQ(j["phi"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["size_ratio"].get<double>(), 1.4);
  EXPECT_EQ(j["seed"].get<std::int64_t>(), 125456);
  EXPECT_EQ(j["replica"].get<int>(), 2);
  EXPECT_EQ(j["dump_every"].get<int>(), 0);
  EXPECT_EQ(j.size(), 14u);  // every field of DimensionlessPoint
  p.timestep = 1e-4;
  EXPECT_DOUBLE_EQ(point_to_json(p)["timestep"].get<double>(), 1e-4);
}

}  // namespace
}  // namespace rheo
