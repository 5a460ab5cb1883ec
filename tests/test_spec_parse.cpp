// Valid specs: defaults, Cartesian product order, replicas and their seeds, the shipped
// campaign files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

const char* kMinimalSpec = R"({
  "name": "minimal",
  "base": {"a_over_L": 0.068, "stiffness_number": 1e-5, "stokes_number": 0.01,
           "mu": 0.1, "phi": 0.5, "strain": 3}
})";

nlohmann::ordered_json minimal() { return nlohmann::ordered_json::parse(kMinimalSpec); }

TEST(SpecParse, DefaultsOfOptionalKeys) {
  const CampaignSpec spec = parse_campaign_spec(kMinimalSpec);
  EXPECT_EQ(spec.name, "minimal");
  EXPECT_EQ(spec.description, "");
  EXPECT_EQ(spec.replicas, 1);
  EXPECT_TRUE(spec.sweep.empty());
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 1u);
  const DimensionlessPoint& p = points[0];
  EXPECT_DOUBLE_EQ(p.a_over_L, 0.068);
  EXPECT_DOUBLE_EQ(p.stiffness_number, 1e-5);
  EXPECT_DOUBLE_EQ(p.stokes_number, 0.01);
  EXPECT_DOUBLE_EQ(p.mu, 0.1);
  EXPECT_DOUBLE_EQ(p.phi, 0.5);
  EXPECT_DOUBLE_EQ(p.strain, 3);
  EXPECT_DOUBLE_EQ(p.size_ratio, 1.4);
  EXPECT_DOUBLE_EQ(p.kt_over_kn, 0.7);
  EXPECT_DOUBLE_EQ(p.h_min, 0.001);
  EXPECT_DOUBLE_EQ(p.h_cut, 0.05);
  EXPECT_FALSE(p.timestep.has_value());  // "auto"
  EXPECT_EQ(p.seed, 123456);
  EXPECT_EQ(p.replica, 0);
  EXPECT_EQ(p.dump_every, 0);
}

TEST(SpecParse, ExplicitOptionalKeys) {
  auto j = minimal();
  j["description"] = "free text; never rendered";
  j["replicas"] = 2;
  j["base"]["size_ratio"] = 1.2;
  j["base"]["kt_over_kn"] = 0.5;
  j["base"]["h_min"] = 0.002;
  j["base"]["h_cut"] = 0.1;
  j["base"]["timestep"] = 1e-4;
  j["base"]["seed"] = 7;
  j["base"]["dump_every"] = 5000;
  const CampaignSpec spec = parse_campaign_spec(j.dump());
  EXPECT_EQ(spec.description, "free text; never rendered");
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[0].size_ratio, 1.2);
  EXPECT_DOUBLE_EQ(points[0].kt_over_kn, 0.5);
  EXPECT_DOUBLE_EQ(points[0].h_min, 0.002);
  EXPECT_DOUBLE_EQ(points[0].h_cut, 0.1);
  ASSERT_TRUE(points[0].timestep.has_value());
  EXPECT_DOUBLE_EQ(*points[0].timestep, 1e-4);
  EXPECT_EQ(points[0].seed, 7);
  EXPECT_EQ(points[1].seed, 1007);
  EXPECT_EQ(points[0].dump_every, 5000);
}

TEST(SpecParse, IntegersMayBeWrittenAsIntegralReals) {
  auto j = minimal();
  j["base"]["seed"] = 1e5;
  j["replicas"] = 2.0;
  const CampaignSpec spec = parse_campaign_spec(j.dump());
  EXPECT_EQ(spec.replicas, 2);
  EXPECT_EQ(spec.points()[0].seed, 100000);
}

TEST(SpecParse, CartesianProductFirstKeySlowest) {
  auto j = minimal();
  j["sweep"]["phi"] = {0.45, 0.5};
  j["sweep"]["mu"] = {0.0, 0.1, 1.0};
  const CampaignSpec spec = parse_campaign_spec(j.dump());
  ASSERT_EQ(spec.sweep.size(), 2u);
  EXPECT_EQ(spec.sweep[0].key, "phi");  // JSON order kept
  EXPECT_EQ(spec.sweep[1].key, "mu");
  EXPECT_EQ(spec.point_count(), 6u);
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 6u);
  const double expected[6][2] = {{0.45, 0.0}, {0.45, 0.1}, {0.45, 1.0},
                                 {0.5, 0.0},  {0.5, 0.1},  {0.5, 1.0}};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(points[i].phi, expected[i][0]) << i;
    EXPECT_DOUBLE_EQ(points[i].mu, expected[i][1]) << i;
    EXPECT_DOUBLE_EQ(points[i].strain, 3) << i;  // base values everywhere else
  }
}

TEST(SpecParse, SweepOrderFollowsTheSpecText) {
  auto j = minimal();
  j["sweep"]["mu"] = {0.0, 1.0};
  j["sweep"]["phi"] = {0.45, 0.5};
  const auto points = parse_campaign_spec(j.dump()).points();
  ASSERT_EQ(points.size(), 4u);
  EXPECT_DOUBLE_EQ(points[0].mu, 0.0);
  EXPECT_DOUBLE_EQ(points[1].mu, 0.0);
  EXPECT_DOUBLE_EQ(points[1].phi, 0.5);
  EXPECT_DOUBLE_EQ(points[2].mu, 1.0);
}

TEST(SpecParse, SweepOverridesBaseAndMaySetRequiredKeys) {
  auto j = minimal();
  j["sweep"]["phi"] = {0.45};  // also in base: the sweep wins
  j["base"].erase("strain");
  j["sweep"]["strain"] = {1, 2};  // required key given only in the sweep
  const auto points = parse_campaign_spec(j.dump()).points();
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[0].phi, 0.45);
  EXPECT_DOUBLE_EQ(points[1].phi, 0.45);
  EXPECT_DOUBLE_EQ(points[0].strain, 1);
  EXPECT_DOUBLE_EQ(points[1].strain, 2);
}

TEST(SpecParse, TimestepSweepMixesAutoAndNumbers) {
  auto j = minimal();
  j["sweep"]["timestep"] = {"auto", 1e-4};
  const auto points = parse_campaign_spec(j.dump()).points();
  ASSERT_EQ(points.size(), 2u);
  EXPECT_FALSE(points[0].timestep.has_value());
  ASSERT_TRUE(points[1].timestep.has_value());
  EXPECT_DOUBLE_EQ(*points[1].timestep, 1e-4);
}

TEST(SpecParse, ReplicasAreOutermostWithDistinctSeeds) {
  auto j = minimal();
  j["replicas"] = 3;
  j["sweep"]["phi"] = {0.45, 0.5};
  const CampaignSpec spec = parse_campaign_spec(j.dump());
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 6u);
  const int replica[6] = {0, 0, 1, 1, 2, 2};
  const double phi[6] = {0.45, 0.5, 0.45, 0.5, 0.45, 0.5};
  std::set<std::int64_t> seeds_of_replicas;
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(points[i].replica, replica[i]) << i;
    EXPECT_DOUBLE_EQ(points[i].phi, phi[i]) << i;
    EXPECT_EQ(points[i].seed, 123456 + 1000 * replica[i]) << i;
    const LammpsSettings s = map_to_lammps(points[i]);
    if (points[i].phi == 0.5) {  // one point per replica: its two type seeds
      seeds_of_replicas.insert(s.seed_large);
      seeds_of_replicas.insert(s.seed_small);
    }
  }
  EXPECT_EQ(seeds_of_replicas.size(), 6u);  // no two replicas share a packing seed
}

TEST(SpecParse, SweptSeedGetsTheReplicaOffsetToo) {
  auto j = minimal();
  j["replicas"] = 2;
  j["sweep"]["seed"] = {1, 2};
  const auto points = parse_campaign_spec(j.dump()).points();
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[0].seed, 1);
  EXPECT_EQ(points[1].seed, 2);
  EXPECT_EQ(points[2].seed, 1001);
  EXPECT_EQ(points[3].seed, 1002);
}

TEST(SpecParse, ShippedSeedCampaign) {
  const CampaignSpec spec = load_campaign_spec(RHEO_SOURCE_DIR "/campaigns/seed.json");
  EXPECT_EQ(spec.name, "seed");
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].a_over_L, 1 / 14.6381, 1e-15);
  ASSERT_TRUE(points[0].timestep.has_value());
  EXPECT_DOUBLE_EQ(*points[0].timestep, 1e-4);
}

TEST(SpecParse, ShippedDemoCampaign) {
  const CampaignSpec spec = load_campaign_spec(RHEO_SOURCE_DIR "/campaigns/demo.json");
  EXPECT_EQ(spec.name, "demo");
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 3u);
  // N = 2n with n rounded from phi (L0 = 1/0.068)^3 / pair volume: 91, 101, 112.
  const double phi[3] = {0.45, 0.50, 0.55};
  const std::int64_t n[3] = {91, 101, 112};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(points[i].phi, phi[i]);
    const LammpsSettings s = map_to_lammps(points[i]);
    EXPECT_EQ(s.n_large, n[i]);
    EXPECT_EQ(s.n_small, n[i]);
    // gdot = St_k sqrt(k_n / rho a^3), eta_f = rho gdot a^2 / St (the demo's own numbers).
    EXPECT_DOUBLE_EQ(s.shear_rate, points[i].stiffness_number * 100);
    EXPECT_DOUBLE_EQ(s.fluid_viscosity, s.shear_rate / points[i].stokes_number);
    EXPECT_FALSE(points[i].timestep.has_value());
  }
}

}  // namespace
}  // namespace rheo
