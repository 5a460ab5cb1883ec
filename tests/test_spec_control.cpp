// Control modes in the spec (docs/spec.md, "Control"): the keys of each mode, their
// refusals, the mapping of the dimensionless targets to LAMMPS quantities, and the rendered
// shearing fix. The seed's own rendering is pinned by test_render (byte for byte).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"
#include "render/control_commands.h"
#include "render/input_renderer.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "spec_error_check.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;

Json rate_spec() {
  return Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "stiffness_number": 1e-5,
    "stokes_number": 0.01, "mu": 0.1, "phi": 0.5, "strain": 3}})");
}
Json stress_spec() {
  return Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "control": "stress",
    "stress_stiffness_number": 3e-4, "stress_stokes_number": 0.3, "mu": 0.1, "phi": 0.5,
    "strain": 3}})");
}
Json pressure_spec() {
  Json j = rate_spec();
  j["base"]["control"] = "pressure";
  j["base"]["viscous_number"] = 1e-2;
  return j;
}

using test::expect_spec_error;

TEST(SpecControl, EachModeParses) {
  EXPECT_EQ(parse_campaign_spec(rate_spec().dump()).base.control, ControlMode::rate);
  EXPECT_EQ(parse_campaign_spec(stress_spec().dump()).base.control, ControlMode::stress);
  EXPECT_EQ(parse_campaign_spec(pressure_spec().dump()).base.control, ControlMode::pressure);
}

TEST(SpecControl, RatePointsKeepTheirHash) {
  // "control": "rate" written out is the default: the same point, the same stored results.
  Json explicit_rate = rate_spec();
  explicit_rate["base"]["control"] = "rate";
  EXPECT_EQ(point_hash(parse_campaign_spec(explicit_rate.dump()).points()[0]),
            point_hash(parse_campaign_spec(rate_spec().dump()).points()[0]));
  EXPECT_NE(point_hash(parse_campaign_spec(pressure_spec().dump()).points()[0]),
            point_hash(parse_campaign_spec(rate_spec().dump()).points()[0]));
}

TEST(SpecControl, UnknownModeIsRefused) {
  Json j = rate_spec();
  j["base"]["control"] = "strain";
  expect_spec_error(j, "base.control", "\"strain\"", "must be one of \"rate\", \"stress\"");
  j["base"]["control"] = 1;
  expect_spec_error(j, "base.control", "1", "must be one of");
}

TEST(SpecControl, MissingTargetIsRefused) {
  Json j = pressure_spec();
  j["base"].erase("viscous_number");
  expect_spec_error(j, "base.viscous_number", "(missing)", "with control \"pressure\"");
  j = stress_spec();
  j["base"].erase("stress_stokes_number");
  expect_spec_error(j, "base.stress_stokes_number", "(missing)", "with control \"stress\"");
  j = rate_spec();
  j["base"].erase("stiffness_number");
  expect_spec_error(j, "base.stiffness_number", "(missing)", "required key 'stiffness_number'");
}

TEST(SpecControl, ZeroOrNegativeTargetIsRefused) {
  for (double bad : {0.0, -1e-3}) {
    Json j = pressure_spec();
    j["base"]["viscous_number"] = bad;
    expect_spec_error(j, "base.viscous_number", Json(bad).dump(), "must be > 0");
    j = stress_spec();
    j["base"]["stress_stiffness_number"] = bad;
    expect_spec_error(j, "base.stress_stiffness_number", Json(bad).dump(), "must be > 0");
  }
}

TEST(SpecControl, TargetOfAnotherModeIsRefused) {
  Json j = rate_spec();
  j["base"]["viscous_number"] = 0.01;
  expect_spec_error(j, "base.viscous_number", "0.01", "is a target of control \"pressure\"");
  j = stress_spec();
  j["base"]["stiffness_number"] = 1e-5;
  expect_spec_error(j, "base.stiffness_number", "1e-05",
               "is a target of control \"rate\" or \"pressure\", not of this point's control "
               "\"stress\"");
  // Swept: the point whose mode does not use the key is named through its sweep entry.
  j = pressure_spec();
  j["sweep"]["control"] = {"pressure", "rate"};
  expect_spec_error(j, "base.viscous_number", "0.01", "not of this point's control \"rate\"");
}

TEST(SpecControl, TargetsAreSweepable) {
  Json j = pressure_spec();
  j["base"].erase("viscous_number");
  j["sweep"]["viscous_number"] = {1e-4, 1e-3, 1e-2, 1e-1};
  const auto points = parse_campaign_spec(j.dump()).points();
  ASSERT_EQ(points.size(), 4u);
  EXPECT_DOUBLE_EQ(points[3].viscous_number, 0.1);
}

// A stress point whose stress numbers are X times a rate point's names the stress that rate
// point has at eta_r = X: the same fluid, and sigma_t = X eta_f gamma_dot (to round-off).
TEST(SpecControl, StressNumbersNameTheRatePointsPhysics) {
  const double eta_r = 27.5;
  DimensionlessPoint rate = parse_campaign_spec(rate_spec().dump()).base;
  DimensionlessPoint stress = rate;
  stress.control = ControlMode::stress;
  stress.stress_stiffness_number = eta_r * rate.stiffness_number;
  stress.stress_stokes_number = eta_r * rate.stokes_number;
  stress.stiffness_number = stress.stokes_number = 0;
  const LammpsSettings r = map_to_lammps(rate), s = map_to_lammps(stress);
  EXPECT_NEAR(s.fluid_viscosity / r.fluid_viscosity, 1.0, 1e-14);
  EXPECT_NEAR(s.target_stress / (eta_r * r.fluid_viscosity * r.shear_rate), 1.0, 1e-14);
  EXPECT_NEAR(s.stress_rate_scale, s.target_stress / s.fluid_viscosity, 1e-14 * s.stress_rate_scale);
  EXPECT_DOUBLE_EQ(s.timestep, r.timestep);  // dt does not depend on the rate
  // The controller's limits, in units of sigma/eta_f.
  EXPECT_DOUBLE_EQ(s.max_shear_rate, kMaxRateOverScale * s.stress_rate_scale);
  EXPECT_DOUBLE_EQ(s.arrest_shear_rate, kArrestRateOverScale * s.stress_rate_scale);
  EXPECT_GE(s.control_time, kStressControlStrain / s.stress_rate_scale);
  EXPECT_GE(s.control_time, kControlDragTimes * s.drag_time);
}

TEST(SpecControl, PressureTargetIsViscousNumber) {
  const DimensionlessPoint p = parse_campaign_spec(pressure_spec().dump()).base;
  const LammpsSettings s = map_to_lammps(p);
  EXPECT_NEAR(s.fluid_viscosity * s.shear_rate / s.target_pressure, 1e-2, 1e-16);
  EXPECT_DOUBLE_EQ(s.control_time, kPressureControlStrain / s.shear_rate);
  EXPECT_DOUBLE_EQ(s.max_dilation_rate, kMaxDilationPerStrain * s.shear_rate);
  // The imposed rate and its step plan are the rate point's.
  const LammpsSettings r = map_to_lammps(parse_campaign_spec(rate_spec().dump()).base);
  EXPECT_EQ(s.run_steps, r.run_steps);
  EXPECT_EQ(s.thermo_every, r.thermo_every);
}

TEST(SpecControl, ShearFixCommandPerMode) {
  const auto command = [](const Json& spec) {
    const DimensionlessPoint p = parse_campaign_spec(spec.dump()).base;
    return shear_fix_command(map_to_lammps(p), p);
  };
  const std::string rate = command(rate_spec());
  EXPECT_EQ(rate, "fix 2 all deform 1 xy erate 0.001 remap v");
  const std::string stress = command(stress_spec());
  EXPECT_EQ(stress.rfind("fix 2 all rheo/control every 10 stress_compute str stress ", 0), 0u)
      << stress;
  EXPECT_NE(stress.find("f_2[5]"), std::string::npos);
  EXPECT_NE(stress.find("fix rheo_halt all halt "), std::string::npos);
  EXPECT_NE(stress.find(" v_rheo_strain >= 3 error continue"), std::string::npos);
  const std::string pressure = command(pressure_spec());
  EXPECT_EQ(pressure.rfind("fix 2 all rheo/control every 10 stress_compute str rate 0.001 "
                           "pressure ", 0), 0u) << pressure;
  for (const auto& text : {rate, stress, pressure}) EXPECT_TRUE(is_shear_fix_command(text));
  // Anything else is refused by the renderer's check: no text but numbers gets in.
  EXPECT_FALSE(is_shear_fix_command(rate + "\nshell rm -rf /"));
  EXPECT_FALSE(is_shear_fix_command("fix 2 all rheo/control every 10 stress_compute str "
                                    "stress 1 1 1 1 $(x)"));
}

}  // namespace
}  // namespace rheo
