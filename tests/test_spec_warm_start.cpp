// Warm starts in the spec (docs/spec.md, "Warm starts"): how start "continue" links the
// points of a sweep into chains, what a link puts into a point's identity, the chain's
// particle count and approach, the refusals, and the rendered first stage and read line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"
#include "render/input_renderer.h"
#include "render/point_file.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "spec_error_check.h"
#include "spec_render_check.h"
#include "temp_dir.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;

Json chain_spec() {
  return Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
    "stokes_number": 0.05, "mu": 0.1, "phi": 0.5, "strain": 1, "start": "continue"},
    "sweep": {"phi": [0.50, 0.53, 0.55]}})");
}

std::vector<DimensionlessPoint> points_of(const Json& spec) {
  return parse_campaign_spec(spec.dump()).points();
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

using test::expect_spec_error;

TEST(WarmStartSpec, EachPointContinuesFromTheOneBeforeInTheSweepList) {
  const auto points = points_of(chain_spec());
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].continues_from, "");
  EXPECT_EQ(points[1].continues_from, point_hash(points[0]));
  EXPECT_EQ(points[2].continues_from, point_hash(points[1]));
  // The chain keeps its first point's particles: chain_phi is its phi.
  EXPECT_EQ(points[0].chain_phi, 0);
  EXPECT_EQ(points[1].chain_phi, 0.5);
  EXPECT_EQ(points[2].chain_phi, 0.5);
  EXPECT_EQ(points[0].previous_phi, 0);
  EXPECT_EQ(points[1].previous_phi, 0.5);
  EXPECT_EQ(points[2].previous_phi, 0.53);
  for (const auto& p : points) EXPECT_EQ(p.start, StartMode::continued);
}

TEST(WarmStartSpec, ADescendingListChainsDownwards) {
  Json spec = chain_spec();
  spec["sweep"]["phi"] = {0.55, 0.53, 0.50};
  const auto points = points_of(spec);
  EXPECT_EQ(points[0].phi, 0.55);
  EXPECT_EQ(points[0].continues_from, "");
  EXPECT_EQ(points[2].continues_from, point_hash(points[1]));
  EXPECT_EQ(points[2].chain_phi, 0.55);
  // Not the points of the ascending chain: each has another history.
  const auto up = points_of(chain_spec());
  EXPECT_NE(point_hash(points[1]), point_hash(up[1]));
}

TEST(WarmStartSpec, ReplicasAndOtherSweptKeysMakeSeparateChains) {
  Json spec = chain_spec();
  spec["replicas"] = 2;
  spec["sweep"] = Json::parse(R"({"mu": [0.1, 0.5], "phi": [0.50, 0.53]})");
  const auto points = points_of(spec);
  ASSERT_EQ(points.size(), 8u);
  // Order: replica, then mu (slowest), then phi.
  for (std::size_t k = 0; k < points.size(); k += 2) {
    EXPECT_EQ(points[k].continues_from, "") << k;
    EXPECT_EQ(points[k + 1].continues_from, point_hash(points[k])) << k;
    EXPECT_EQ(points[k + 1].mu, points[k].mu);
    EXPECT_EQ(points[k + 1].replica, points[k].replica);
  }
}

TEST(WarmStartSpec, AChangedNeighbourChangesThePointsAfterItOnly) {
  const auto before = points_of(chain_spec());
  Json changed = chain_spec();
  changed["sweep"]["phi"] = {0.50, 0.52, 0.55};
  const auto after = points_of(changed);
  EXPECT_EQ(point_hash(after[0]), point_hash(before[0]));
  EXPECT_NE(point_hash(after[1]), point_hash(before[1]));
  // Same phi, but it continues from another state: another point.
  EXPECT_EQ(after[2].phi, before[2].phi);
  EXPECT_NE(point_hash(after[2]), point_hash(before[2]));
  // A value appended to the list extends the chain: the earlier points keep their hashes
  // (and results).
  Json longer = chain_spec();
  longer["sweep"]["phi"] = {0.50, 0.53, 0.55, 0.58};
  const auto extended = points_of(longer);
  for (std::size_t k = 0; k < before.size(); ++k)
    EXPECT_EQ(point_hash(extended[k]), point_hash(before[k]));
  EXPECT_EQ(extended[3].continues_from, point_hash(before[2]));
}

TEST(WarmStartSpec, FreshPointsKeepTheirIdentity) {
  Json fresh = chain_spec();
  fresh["base"].erase("start");
  Json explicit_fresh = fresh;
  explicit_fresh["base"]["start"] = "fresh";
  const auto a = points_of(fresh), b = points_of(explicit_fresh);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(point_hash(a[k]), point_hash(b[k]));
    EXPECT_EQ(canonical_point_json(a[k]).find("start"), std::string::npos);
    EXPECT_EQ(b[k].continues_from, "");
  }
  // The first point of a chain creates its packing as a fresh one does, but keeps its
  // final state for the next: its own identity.
  EXPECT_NE(point_hash(points_of(chain_spec())[0]), point_hash(a[0]));
}

TEST(WarmStartSpec, SweepingStartGivesFreshAndContinuedPointsSideBySide) {
  Json spec = chain_spec();
  spec["base"].erase("start");
  spec["sweep"] = Json::parse(R"({"start": ["fresh", "continue"], "phi": [0.50, 0.53]})");
  const auto points = points_of(spec);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[1].continues_from, "");  // fresh at 0.53
  EXPECT_EQ(points[3].continues_from, point_hash(points[2]));
}

TEST(WarmStartSpec, AContinuedPointHasItsChainsParticlesAndAnApproach) {
  const auto points = points_of(chain_spec());
  const LammpsSettings head = map_to_lammps(points[0]);
  const LammpsSettings next = map_to_lammps(points[2]);
  EXPECT_FALSE(head.continued);
  EXPECT_EQ(head.approach_steps, 0);
  EXPECT_TRUE(next.continued);
  EXPECT_EQ(next.n_large, head.n_large);
  EXPECT_EQ(next.n_small, head.n_small);
  // Same particles at phi 0.55 instead of 0.5: the box is (0.5/0.55)^(1/3) as long.
  EXPECT_NEAR(next.box_length / head.box_length, std::cbrt(0.5 / 0.55), 1e-12);
  // A fresh point at 0.55 rounds its own N from a/L instead.
  DimensionlessPoint fresh = points[2];
  fresh.start = StartMode::fresh;
  fresh.continues_from.clear();
  fresh.chain_phi = 0;
  EXPECT_NE(map_to_lammps(fresh).n_large, head.n_large);
  // The approach from 0.53 to 0.55: |ln(0.55/0.53)| / kApproachVolumeRate = 0.371 strain
  // at the point's rate and timestep; a small step (0.549 -> 0.55) still takes
  // kMinApproachStrain.
  EXPECT_EQ(points[2].previous_phi, 0.53);
  EXPECT_NEAR(default_approach_strain(points[2]), std::log(0.55 / 0.53) / kApproachVolumeRate,
              1e-12);
  EXPECT_EQ(next.approach_steps,
            std::llround(std::log(0.55 / 0.53) / kApproachVolumeRate /
                         (next.shear_rate * next.timestep)));
  DimensionlessPoint small_step = points[2];
  small_step.previous_phi = 0.549;
  EXPECT_EQ(default_approach_strain(small_step), kMinApproachStrain);
  // Down the chain (a dilation) the same rule holds.
  DimensionlessPoint down = points[2];
  down.previous_phi = 0.65;
  EXPECT_NEAR(default_approach_strain(down), std::log(0.65 / 0.55) / kApproachVolumeRate,
              1e-12);
  Json custom = chain_spec();
  custom["base"]["approach_strain"] = 0.5;
  const LammpsSettings slow = map_to_lammps(points_of(custom)[1]);
  EXPECT_EQ(slow.approach_steps, std::llround(0.5 / (slow.shear_rate * slow.timestep)));
  // The approach strain a point runs is part of its identity, given or by the rule: a
  // changed rule gives new points, not old results under old hashes.
  EXPECT_NE(canonical_point_json(points[2]).find("\"approach_strain\":0.37"), std::string::npos)
      << canonical_point_json(points[2]);
  EXPECT_EQ(canonical_point_json(points[0]).find("approach_strain"), std::string::npos);
}

TEST(WarmStartSpec, AChainOfTargetsHasNoApproach) {
  Json spec = Json::parse(R"({"name": "t", "chain": "viscous_number", "base": {
    "a_over_L": 0.068, "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1,
    "phi": 0.55, "strain": 1, "control": "pressure", "start": "continue"},
    "sweep": {"viscous_number": [0.1, 0.01]}})");
  const auto points = points_of(spec);
  EXPECT_EQ(points[1].continues_from, point_hash(points[0]));
  const LammpsSettings s = map_to_lammps(points[1]);
  EXPECT_TRUE(s.continued);
  EXPECT_EQ(s.approach_steps, 0);
  EXPECT_EQ(s.n_large, map_to_lammps(points[0]).n_large);
}

TEST(WarmStartSpec, RefusalsNameTheFieldAndValue) {
  Json unswept = chain_spec();
  unswept["sweep"] = Json::parse(R"({"mu": [0.1, 0.2]})");
  expect_spec_error(unswept, "chain", "\"phi\"", "is not swept");
  Json unknown = chain_spec();
  unknown["chain"] = "phy";
  expect_spec_error(unknown, "chain", "\"phy\"", "phi");
  Json not_string = chain_spec();
  not_string["chain"] = 1;
  expect_spec_error(not_string, "chain", "1", "must be the name of a swept key");
  Json not_chainable = chain_spec();
  not_chainable["chain"] = "mu";
  not_chainable["sweep"]["mu"] = {0.1, 0.2};
  expect_spec_error(not_chainable, "chain", "\"mu\"", "a chain continues along one of");
  Json wrong_control = chain_spec();
  wrong_control["chain"] = "viscous_number";
  wrong_control["sweep"] = Json::parse(R"({"viscous_number": [0.1, 0.01]})");
  expect_spec_error(wrong_control, "chain", "\"viscous_number\"", "under control \"pressure\"");
  Json protocol = chain_spec();
  protocol["base"]["protocol"] = "reversal";
  protocol["base"]["reversal_strain"] = 1;
  expect_spec_error(protocol, "base.start", "\"continue\"", "protocol \"reversal\"");
  Json fresh_approach = chain_spec();
  fresh_approach["base"]["start"] = "fresh";
  fresh_approach["base"]["approach_strain"] = 0.3;
  expect_spec_error(fresh_approach, "base.approach_strain", "0.3", "start \"continue\"");
  Json bad_start = chain_spec();
  bad_start["base"]["start"] = "warm";
  expect_spec_error(bad_start, "base.start", "\"warm\"", "\"fresh\", \"continue\"");
  Json negative = chain_spec();
  negative["base"]["approach_strain"] = -1;
  expect_spec_error(negative, "base.approach_strain", "-1", "> 0");
}

TEST(WarmStartSpec, ThePointFileKeepsTheLink) {
  const auto points = points_of(chain_spec());
  test_support::TempDir dir;
  write_point_file(dir.path(), points[2]);
  const DimensionlessPoint back = read_point_file(dir.path());
  EXPECT_EQ(back.continues_from, points[2].continues_from);
  EXPECT_EQ(back.chain_phi, points[2].chain_phi);
  EXPECT_EQ(back.previous_phi, points[2].previous_phi);
  EXPECT_EQ(point_hash(back), point_hash(points[2]));
}

TEST(WarmStartSpec, AContinuedPointRendersItsApproachAndReadsItsState) {
  const auto points = points_of(chain_spec());
  test_support::TempDir dir;
  const std::string templates = std::string(RHEO_SOURCE_DIR) + "/templates";
  const auto folder = dir.path() / "next";
  render_point_inputs(templates, map_to_lammps(points[1]), points[1], folder.string());
  EXPECT_FALSE(std::filesystem::exists(folder / kCreateInputFile));
  const std::string approach = read_text(folder / kApproachInputFile);
  EXPECT_NE(approach.find("read_restart state.previous"), std::string::npos);
  EXPECT_NE(approach.find("fix approach all rheo/control every 10 stress_compute str rate 0.01 "
                          "volume_fraction 0.53\n"),
            std::string::npos)
      << approach;
  EXPECT_NE(approach.find("write_restart state.start noinit"), std::string::npos);
  const std::string run = read_text(folder / kRunInputFile);
  EXPECT_NE(run.find("\nbox tilt large\nread_restart state.start\n"), std::string::npos);
  EXPECT_EQ(run.find("read_data"), std::string::npos);
  // The first point of the chain creates its packing and reads it as the seed does.
  const auto head = dir.path() / "head";
  render_point_inputs(templates, map_to_lammps(points[0]), points[0], head.string());
  EXPECT_TRUE(std::filesystem::exists(head / kCreateInputFile));
  EXPECT_NE(read_text(head / kRunInputFile).find("\nread_data data.file\n"),
            std::string::npos);
  for (const auto& p : points) EXPECT_EQ(test::render_problem(p), "");
}

}  // namespace
}  // namespace rheo
