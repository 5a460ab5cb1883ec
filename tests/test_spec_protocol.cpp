// Protocols in the spec (docs/spec.md, "Protocols"): the keys of each protocol, their
// refusals, the step plan of each, and the rendered fix rheo/control program.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"
#include "render/control_commands.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "spec_error_check.h"
#include "spec_render_check.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kPi = 3.14159265358979323846;

Json steady_spec() {
  return Json::parse(R"({"name": "t", "base": {"a_over_L": 0.068, "stiffness_number": 1e-5,
    "stokes_number": 0.01, "mu": 0.1, "phi": 0.5, "strain": 3}})");
}
Json reversal_spec() {
  Json j = steady_spec();
  j["base"]["protocol"] = "reversal";
  j["base"]["reversal_strain"] = 2;
  return j;
}
Json oscillatory_spec() {
  Json j = steady_spec();
  j["base"].erase("strain");
  j["base"]["protocol"] = "oscillatory";
  j["base"]["strain_amplitude"] = 0.5;
  j["base"]["cycles"] = 4;
  return j;
}
Json steps_spec() {
  Json j = steady_spec();
  j["base"]["protocol"] = "steps";
  j["base"]["strain"] = 1;
  j["base"]["step_factor"] = 10;
  j["base"]["step_strain"] = 0.3;
  return j;
}

using test::expect_spec_error;

DimensionlessPoint base_of(const Json& spec) { return parse_campaign_spec(spec.dump()).base; }

TEST(SpecProtocol, EachProtocolParsesAndRenders) {
  for (const Json& spec : {steady_spec(), reversal_spec(), oscillatory_spec(), steps_spec()}) {
    const CampaignSpec parsed = parse_campaign_spec(spec.dump());
    for (const auto& point : parsed.points())
      EXPECT_EQ(test::render_problem(point), "") << spec.dump();
  }
  EXPECT_EQ(base_of(oscillatory_spec()).protocol, ShearProtocol::oscillatory);
  EXPECT_EQ(base_of(reversal_spec()).protocol, ShearProtocol::reversal);
  EXPECT_EQ(base_of(steps_spec()).protocol, ShearProtocol::steps);
}

TEST(SpecProtocol, SteadyPointsKeepTheirHash) {
  Json explicit_steady = steady_spec();
  explicit_steady["base"]["protocol"] = "steady";
  EXPECT_EQ(point_hash(base_of(explicit_steady)), point_hash(base_of(steady_spec())));
  EXPECT_NE(point_hash(base_of(reversal_spec())), point_hash(base_of(steady_spec())));
  // The hash names the protocol's numbers.
  Json other = oscillatory_spec();
  other["base"]["strain_amplitude"] = 0.25;
  EXPECT_NE(point_hash(base_of(other)), point_hash(base_of(oscillatory_spec())));
}

TEST(SpecProtocol, KeysOfTheProtocolAreRequiredAndOthersRefused) {
  Json j = reversal_spec();
  j["base"].erase("reversal_strain");
  expect_spec_error(j, "base.reversal_strain", "(missing)", "with protocol \"reversal\"");
  j = oscillatory_spec();
  j["base"]["strain"] = 3;
  expect_spec_error(j, "base.strain", "3", "is a parameter of protocol \"steady\" or \"reversal\"");
  j = oscillatory_spec();
  j["base"].erase("cycles");
  expect_spec_error(j, "base.cycles", "(missing)", "required key 'cycles'");
  j = oscillatory_spec();
  j["base"]["cycles"] = 2.5;
  expect_spec_error(j, "base.cycles", "2.5", "must be an integer");
  j = steady_spec();
  j["base"]["step_factor"] = 2;
  expect_spec_error(j, "base.step_factor", "2", "of protocol \"steps\"");
  j = steady_spec();
  j["base"]["protocol"] = "echo";
  expect_spec_error(j, "base.protocol", "\"echo\"", "must be one of \"steady\", \"reversal\"");
  j = steady_spec();
  j["sweep"]["strain_amplitude"] = {0.1, -1};
  expect_spec_error(j, "sweep.strain_amplitude[1]", "-1", "must be > 0");
}

TEST(SpecProtocol, ProtocolsRunUnderTheirControlModesOnly) {
  Json j = oscillatory_spec();
  j["base"]["control"] = "stress";
  j["base"].erase("stiffness_number");
  j["base"].erase("stokes_number");
  j["base"]["stress_stiffness_number"] = 1e-4;
  j["base"]["stress_stokes_number"] = 0.1;
  expect_spec_error(j, "base.protocol", "\"oscillatory\"", "runs under control \"rate\", not");
  j = steps_spec();
  j["base"]["control"] = "pressure";
  j["base"]["viscous_number"] = 0.01;
  expect_spec_error(j, "base.protocol", "\"steps\"", "\"rate\" or \"stress\", not \"pressure\"");
  j = reversal_spec();
  j["base"]["target_error"] = 0.05;
  expect_spec_error(j, "base.target_error", "0.05", "has its own length");
  j = steps_spec();
  j["base"]["step_factor"] = 1;
  expect_spec_error(j, "base.step_factor", "1", "is steady shear");
  j = steps_spec();
  j["base"]["step_strain"] = 0.001;
  expect_spec_error(j, "base.step_strain", "0.001", "at most 100 are run");
}

TEST(SpecProtocol, StepPlans) {
  // Oscillatory: the stiffness number names omega; cycles x period in steps, 200 outputs a
  // cycle.
  const DimensionlessPoint o = base_of(oscillatory_spec());
  const LammpsSettings so = map_to_lammps(o);
  EXPECT_DOUBLE_EQ(so.angular_frequency, 1e-5 * 100);  // sqrt(k_n / rho a^3) = 100
  EXPECT_DOUBLE_EQ(so.strain_amplitude, 0.5);
  const double period_steps = 2 * kPi / (so.angular_frequency * so.timestep);
  EXPECT_EQ(so.run_steps, std::llround(4 * period_steps));
  EXPECT_EQ(so.thermo_every, std::llround(period_steps / kOscillationSamplesPerCycle));
  // Reversal: forward 2 and back 3 at the same rate.
  const LammpsSettings sr = map_to_lammps(base_of(reversal_spec()));
  EXPECT_EQ(sr.run_steps, std::llround(5 / (sr.shear_rate * sr.timestep)));
  // Steps 1, 10, 1, 10 of 0.3, 0.3, 0.3, 0.1: each at its own rate; outputs every 0.001 of
  // strain at the faster rate.
  const DimensionlessPoint p = base_of(steps_spec());
  EXPECT_EQ(program_step_count(p), 4);
  const LammpsSettings ss = map_to_lammps(p);
  const double per_step = ss.shear_rate * ss.timestep;
  EXPECT_EQ(ss.run_steps, std::llround((0.3 + 0.03 + 0.3 + 0.01) / per_step));
  EXPECT_EQ(ss.thermo_every, std::llround(kStressOutputStrain / (10 * per_step)));
}

TEST(SpecProtocol, ShearFixPrograms) {
  const auto first_line = [](const Json& spec) {
    const DimensionlessPoint p = base_of(spec);
    const std::string text = shear_fix_command(map_to_lammps(p), p);
    EXPECT_TRUE(is_shear_fix_command(text)) << text;
    EXPECT_NE(text.find("f_2[5]"), std::string::npos) << text;  // the fix's strain is logged
    return text.substr(0, text.find('\n'));
  };
  EXPECT_EQ(first_line(oscillatory_spec()),
            "fix 2 all rheo/control every 10 stress_compute str oscillate 0.5 0.001");
  EXPECT_EQ(first_line(reversal_spec()),
            "fix 2 all rheo/control every 10 stress_compute str rate 0.001 steps 2 1 2 -1 3");
  EXPECT_EQ(first_line(steps_spec()),
            "fix 2 all rheo/control every 10 stress_compute str rate 0.001 steps 4 1 0.3 10 0.3 "
            "1 0.3 10 0.1");
  // Only numbers in the number places: anything else is refused before rendering.
  EXPECT_FALSE(is_shear_fix_command("fix 2 all rheo/control every 10 stress_compute str "
                                    "oscillate 0.5 ${x}"));
  EXPECT_FALSE(is_shear_fix_command("fix 2 all rheo/control every 10 stress_compute str rate 1 "
                                    "steps 2 1 1 -1"));
  EXPECT_FALSE(is_shear_fix_command("fix 2 all rheo/control every 10 stress_compute str rate 1"
                                    "\nshell rm -rf /"));
  EXPECT_FALSE(is_shear_fix_command("fix 2 all deform 1 xy erate 0.001 remap v\n"));
}

}  // namespace
}  // namespace rheo
