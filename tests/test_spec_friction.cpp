// Friction models in the spec (docs/spec.md, "Friction models"): the onset-stress keys of
// each control mode, their refusals, sigma* and the forces it gives, and the rendered pair
// lines. The seed's own lines are pinned by test_render (byte for byte).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"
#include "render/input_renderer.h"
#include "render/pair_commands.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "spec/repulsion_coefficients.h"
#include "spec_error_check.h"
#include "spec_render_check.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kPi = 3.14159265358979323846;

Json rate_spec(const char* model) {
  Json j = Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
    "stokes_number": 0.1, "mu": 1, "phi": 0.5, "strain": 3, "rate_ratio": 0.5}})");
  j["base"]["friction_model"] = model;
  return j;
}
Json stress_spec(const char* model) {
  Json j = Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "control": "stress",
    "stress_stiffness_number": 1e-4, "stress_stokes_number": 0.1, "mu": 1, "phi": 0.5,
    "strain": 3, "stress_ratio": 2}})");
  j["base"]["friction_model"] = model;
  return j;
}

using test::expect_spec_error;

DimensionlessPoint base_of(const Json& spec) { return parse_campaign_spec(spec.dump()).base; }

TEST(SpecFriction, OnsetStressAgainstThePointsOwnStress) {
  // Stress control: sigma* = sigma / stress_ratio; F_CL = 6 pi a^2 sigma*.
  const LammpsSettings s = map_to_lammps(base_of(stress_spec("critical_load")));
  EXPECT_DOUBLE_EQ(s.onset_stress, s.target_stress / 2);
  EXPECT_DOUBLE_EQ(s.critical_load, 6 * kPi * s.onset_stress);
  EXPECT_EQ(s.repulsion_force, 0);
  // Rate control: sigma* = eta_f gamma_dot / rate_ratio; F_0 likewise, lambda 0.02 a.
  const LammpsSettings r = map_to_lammps(base_of(rate_spec("repulsion")));
  EXPECT_DOUBLE_EQ(r.onset_stress, r.fluid_viscosity * r.shear_rate / 0.5);
  EXPECT_DOUBLE_EQ(r.repulsion_force, 6 * kPi * r.onset_stress);
  EXPECT_DOUBLE_EQ(r.repulsion_length, kDefaultRepulsionLength);
  EXPECT_EQ(r.critical_load, 0);
  // The rest of the point (rate, fluid, timestep) is the constant-friction point's.
  Json constant = rate_spec("constant");
  constant["base"].erase("rate_ratio");
  const LammpsSettings c = map_to_lammps(base_of(constant));
  EXPECT_EQ(c.shear_rate, r.shear_rate);
  EXPECT_EQ(c.timestep, r.timestep);
  EXPECT_EQ(c.onset_stress, 0);
}

TEST(SpecFriction, ConstantPointsKeepTheirHash) {
  Json plain = rate_spec("constant");
  plain["base"].erase("rate_ratio");
  Json implicit = plain;
  implicit["base"].erase("friction_model");
  EXPECT_EQ(point_hash(base_of(plain)), point_hash(base_of(implicit)));
  EXPECT_NE(point_hash(base_of(rate_spec("critical_load"))),
            point_hash(base_of(rate_spec("repulsion"))));
}

TEST(SpecFriction, RatiosBelongToTheirModelAndControl) {
  expect_spec_error(rate_spec("constant"), "base.rate_ratio", "0.5",
               "set friction_model to \"critical_load\" or \"repulsion\"");
  Json j = stress_spec("critical_load");
  j["base"].erase("stress_ratio");
  expect_spec_error(j, "base.stress_ratio", "(missing)", "under control \"stress\"");
  j = stress_spec("critical_load");
  j["base"]["rate_ratio"] = 1;
  expect_spec_error(j, "base.rate_ratio", "1", "uses 'stress_ratio'");
  j = rate_spec("critical_load");
  j["base"]["repulsion_length"] = 0.05;
  expect_spec_error(j, "base.repulsion_length", "0.05", "of friction_model \"repulsion\"");
  j = rate_spec("repulsion");
  j["base"]["control"] = "pressure";
  j["base"]["viscous_number"] = 0.01;
  expect_spec_error(j, "base.friction_model", "\"repulsion\"", "not \"pressure\"");
  j = rate_spec("critical");
  expect_spec_error(j, "base.friction_model", "\"critical\"", "must be one of \"constant\"");
  j = rate_spec("repulsion");
  j["base"]["repulsion_length"] = 2;
  expect_spec_error(j, "base.repulsion_length", "2", "must be > 0 and <= 1");
}

TEST(SpecFriction, RepulsionStifferThanContactsIsRefused) {
  // A small rate_ratio is a large F_0: F_0 / lambda above k_n / 2.
  Json j = rate_spec("repulsion");
  j["base"]["rate_ratio"] = 1e-4;
  const LammpsSettings s = map_to_lammps(base_of(rate_spec("repulsion")));
  ASSERT_GT(s.repulsion_force / s.repulsion_length * 5000, kMaxRepulsionStiffness * s.k_n);
  expect_spec_error(j, "base.rate_ratio", "0.0001", "exceeds 0.5 k_n");
}

TEST(SpecFriction, PairLinesPerModel) {
  const auto lines = [](const Json& spec) {
    const LammpsSettings s = map_to_lammps(base_of(spec));
    const std::string text = pair_commands(s);
    EXPECT_TRUE(is_pair_commands(text)) << text;
    return text;
  };
  Json constant = rate_spec("constant");
  constant["base"].erase("rate_ratio");
  EXPECT_EQ(lines(constant),
            "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0\n"
            "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 1\n"
            "pair_coeff * * lubricate/bmpoly");
  const LammpsSettings s = map_to_lammps(base_of(stress_spec("critical_load")));
  EXPECT_EQ(lines(stress_spec("critical_load")),
            "pair_style hybrid/overlay granular/clm lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0\n"
            "pair_coeff * * granular/clm 10000 0 7000 0 1 " +
                fmt::format("{:.6g}", s.critical_load) +
                "\npair_coeff * * lubricate/bmpoly\n"
                "compute friction all pair granular/clm");
  const LammpsSettings r = map_to_lammps(base_of(rate_spec("repulsion")));
  RepulsionInput input;
  input.f0 = r.repulsion_force;
  input.debye_length = r.repulsion_length;
  const auto c = repulsion_coefficients(input);
  const std::string text = lines(rate_spec("repulsion"));
  EXPECT_NE(text.find("1 0 " + repulsion_pair_style_args(c) + "\n"), std::string::npos) << text;
  EXPECT_NE(text.find(repulsion_pair_coeff_lines(c).substr(0, 20)), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
  // Only our forms: a pasted command or an extra style is refused.
  EXPECT_FALSE(is_pair_commands(lines(constant) + "\nshell ls"));
  EXPECT_FALSE(is_pair_commands("pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 "
                                "0.001 0.05 1 0 yukawa/colloid 50 ${c}"));
  for (const Json& spec : {rate_spec("repulsion"), rate_spec("critical_load"),
                           stress_spec("repulsion"), stress_spec("critical_load")})
    EXPECT_EQ(test::render_problem(base_of(spec)), "") << spec.dump();
}

}  // namespace
}  // namespace rheo

namespace rheo {
namespace {

// Contact extras (docs/spec.md, "Contact extras"): rolling friction and adhesion.
TEST(SpecContactExtras, RollingAndAdhesionLines) {
  Json j = Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "stiffness_number": 1e-4,
    "stokes_number": 0.1, "mu": 0.5, "phi": 0.5, "strain": 3, "rolling_friction": 0.2,
    "adhesion_ratio": 2}})");
  const DimensionlessPoint p = base_of(j);
  const LammpsSettings s = map_to_lammps(p);
  // F_a = 6 pi a^2 x ratio x eta_f gamma_dot, within 0.01 a.
  EXPECT_DOUBLE_EQ(s.adhesion_force, 6 * kPi * 2 * s.fluid_viscosity * s.shear_rate);
  EXPECT_DOUBLE_EQ(s.adhesion_range, kAdhesionRange);
  const std::string lines = pair_commands(s);
  EXPECT_TRUE(is_pair_commands(lines)) << lines;
  EXPECT_NE(lines.find("1 0 cohesion 1\n"), std::string::npos) << lines;
  EXPECT_NE(lines.find(" 0.5 rolling sds 7000 0 0.2\n"), std::string::npos) << lines;
  EXPECT_NE(lines.find("pair_coeff * * cohesion " + fmt::format("{:.6g}", s.adhesion_force) +
                       " 0.01"),
            std::string::npos)
      << lines;
  EXPECT_EQ(template_values(s, p).at("newton"), "on");  // rolling: newton on (physics.md)
  EXPECT_EQ(test::render_problem(p), "");
  // Without them: the seed's lines and newton off.
  j["base"].erase("rolling_friction");
  j["base"].erase("adhesion_ratio");
  const DimensionlessPoint plain = base_of(j);
  EXPECT_EQ(template_values(map_to_lammps(plain), plain).at("newton"), "off");
  EXPECT_EQ(pair_commands(map_to_lammps(plain)).find("cohesion"), std::string::npos);
}

TEST(SpecContactExtras, Refusals) {
  Json j = stress_spec("critical_load");
  j["base"]["rolling_friction"] = 0.1;
  expect_spec_error(j, "base.rolling_friction", "0.1", "has none");
  j = stress_spec("constant");
  j["base"].erase("stress_ratio");
  j["base"]["adhesion_ratio"] = 1e4;  // F_a / k_n beyond 0.01 a
  expect_spec_error(j, "base.adhesion_ratio", "10000", "bond overlap");
  j = stress_spec("constant");
  j["base"].erase("stress_ratio");
  j["base"]["adhesion_ratio"] = -1;
  expect_spec_error(j, "base.adhesion_ratio", "-1", "must be >= 0");
  EXPECT_FALSE(is_pair_commands("pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 "
                                "0.001 0.05 1 0 cohesion 1\npair_coeff * * cohesion 1 ${x}"));
}

}  // namespace
}  // namespace rheo
