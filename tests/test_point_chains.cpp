// The chains a run and an array share out (run/point_chains.h): every fresh point its own
// chain, numbered as the points are (so campaigns without warm starts split as before),
// and a chain's points under one number whatever the order they come in.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run/point_chains.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"

namespace rheo {
namespace {

std::vector<PointRecord> records_of(const std::string& spec) {
  std::vector<PointRecord> records;
  for (const auto& p : parse_campaign_spec(spec).points())
    records.push_back({point_hash(p), canonical_point_json(p), p, map_to_lammps(p)});
  return records;
}

const char* kFresh = R"({"name": "t", "replicas": 2, "base": {"a_over_L": 0.068,
  "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1, "phi": 0.5, "strain": 1},
  "sweep": {"phi": [0.50, 0.53, 0.55]}})";
const char* kChains = R"({"name": "t", "replicas": 2, "base": {"a_over_L": 0.068,
  "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1, "phi": 0.5, "strain": 1,
  "start": "continue"}, "sweep": {"mu": [0.1, 0.5], "phi": [0.50, 0.53, 0.55]}})";

TEST(PointChains, FreshPointsAreChainsOfTheirOwnInTheirOrder) {
  const auto records = records_of(kFresh);
  const auto chains = chain_numbers(records);
  for (std::size_t k = 0; k < records.size(); ++k) EXPECT_EQ(chains[k], k);
  for (const auto p : predecessor_indices(records)) EXPECT_EQ(p, records.size());
}

TEST(PointChains, ContinuedPointsShareTheirFirstPointsChain) {
  const auto records = records_of(kChains);
  ASSERT_EQ(records.size(), 12u);
  const auto chains = chain_numbers(records);
  const auto previous = predecessor_indices(records);
  // Replica 0: mu 0.1 -> chain 0, mu 0.5 -> chain 1; replica 1: chains 2 and 3.
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_EQ(chains[k], k / 3) << k;
    EXPECT_EQ(previous[k], k % 3 == 0 ? records.size() : k - 1) << k;
  }
}

TEST(PointChains, TheNumbersDoNotDependOnTheRecordsOrderWithinAChain) {
  auto records = records_of(kChains);
  std::swap(records[0], records[2]);  // the last of chain 0 first
  const auto chains = chain_numbers(records);
  EXPECT_EQ(chains[0], chains[1]);
  EXPECT_EQ(chains[0], chains[2]);
  EXPECT_NE(chains[3], chains[0]);
  // A record whose predecessor is missing heads a chain of its own.
  records.erase(records.begin() + 1);  // the middle point of chain 0
  const auto split = chain_numbers(records);
  EXPECT_NE(split[0], split[1]);
}

}  // namespace
}  // namespace rheo
