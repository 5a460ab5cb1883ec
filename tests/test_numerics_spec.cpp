// Numerics keys of the spec (docs/numerics.md): the stability limit refusing an explicit
// timestep, allow_unstable, target_error / max_strain, and point identity.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;

// Demo-like point: eta_f = 0.2, so m_eff/X_A(h_min) of the 1-1 pair is 2.2085e-3 and the
// stability limit 0.8 of it, 1.7668e-3.
Json spec_with(const Json& extra) {
  Json j = Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068,
      "stiffness_number": 1e-4, "stokes_number": 0.05, "mu": 0.1, "phi": 0.5,
      "strain": 1}})");
  for (auto it = extra.begin(); it != extra.end(); ++it) j["base"][it.key()] = it.value();
  return j;
}

std::string error_of(const Json& spec, std::string* field = nullptr) {
  try {
    parse_campaign_spec(spec.dump());
  } catch (const InputError& e) {
    if (field) *field = e.field();
    return e.what();
  }
  return "";
}

TEST(NumericsSpec, TimestepAboveTheLimitIsRefusedWithTheLimit) {
  std::string field;
  const std::string message = error_of(spec_with({{"timestep", 3.53e-3}}), &field);
  EXPECT_EQ(field, "base.timestep");
  EXPECT_NE(message.find("stability limit 0.00177"), std::string::npos) << message;
  EXPECT_NE(message.find("allow_unstable"), std::string::npos) << message;
  // Just below the limit is accepted.
  EXPECT_EQ(error_of(spec_with({{"timestep", 1.76e-3}})), "");
}

TEST(NumericsSpec, SweptTimestepNamesItsIndex) {
  Json j = spec_with({});
  j["sweep"]["timestep"] = {1e-4, 5e-3};
  std::string field;
  const std::string message = error_of(j, &field);
  EXPECT_EQ(field, "sweep.timestep[1]") << message;
}

TEST(NumericsSpec, AllowUnstableAcceptsAndIsABoolean) {
  EXPECT_EQ(error_of(spec_with({{"timestep", 3.53e-3}, {"allow_unstable", true}})), "");
  std::string field;
  error_of(spec_with({{"allow_unstable", 1}}), &field);
  EXPECT_EQ(field, "base.allow_unstable");
}

TEST(NumericsSpec, TargetErrorAndMaxStrain) {
  EXPECT_EQ(error_of(spec_with({{"target_error", 0.02}, {"max_strain", 10}})), "");
  std::string field;
  error_of(spec_with({{"target_error", 0.02}, {"max_strain", 0.5}}), &field);
  EXPECT_EQ(field, "base.max_strain");
  error_of(spec_with({{"target_error", -0.1}}), &field);
  EXPECT_EQ(field, "base.target_error");
}

TEST(NumericsSpec, DefaultsLeaveThePointHashUnchanged) {
  const auto plain = parse_campaign_spec(spec_with({}).dump()).points().at(0);
  const auto defaults = parse_campaign_spec(
      spec_with({{"allow_unstable", false}, {"target_error", 0}, {"max_strain", 0}}).dump())
                            .points().at(0);
  EXPECT_EQ(point_hash(plain), point_hash(defaults));
  EXPECT_EQ(canonical_point_json(plain).find("allow_unstable"), std::string::npos);
  const auto target = parse_campaign_spec(spec_with({{"target_error", 0.02}}).dump())
                          .points().at(0);
  EXPECT_NE(point_hash(plain), point_hash(target));
  EXPECT_NE(canonical_point_json(target).find("\"target_error\":0.02"), std::string::npos);
}

TEST(NumericsSpec, DensePackingsAreCompressed) {
  auto point = parse_campaign_spec(spec_with({{"phi", 0.64}}).dump()).points().at(0);
  const LammpsSettings s = map_to_lammps(point);
  EXPECT_GT(s.compress_steps, 0);
  EXPECT_GT(s.settle_steps, 0);
  // Inserted at phi = 0.3: the box is (0.64 / 0.3)^(1/3) times larger.
  EXPECT_NEAR(s.create_box_length / s.box_length, std::cbrt(0.64 / 0.3), 1e-12);
  point.phi = 0.5;  // the seed's protocol at and below 0.5
  EXPECT_EQ(map_to_lammps(point).compress_steps, 0);
  EXPECT_EQ(map_to_lammps(point).create_box_length, map_to_lammps(point).box_length);
}

}  // namespace
}  // namespace rheo
