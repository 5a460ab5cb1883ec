// Every bad-input rule of the spec: the InputError names the field and the offending
// value, and says what is wrong.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "spec/campaign_spec.h"
#include "common/input_error.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;

Json valid() {
  return Json::parse(R"({
    "name": "t",
    "base": {"a_over_L": 0.068, "stiffness_number": 1e-5, "stokes_number": 0.01,
             "mu": 0.1, "phi": 0.5, "strain": 3}
  })");
}

// Parses `text` and checks the error's field, value and (part of) its message.
void expect_text_error(const std::string& text, const std::string& field,
                       const std::string& value, const std::string& message_part) {
  try {
    parse_campaign_spec(text);
    ADD_FAILURE() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.value(), value) << e.what();
    EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos)
        << "'" << message_part << "' not in: " << e.what();
  }
}

void expect_error(const Json& spec, const std::string& field, const std::string& value,
                  const std::string& message_part) {
  expect_text_error(spec.dump(), field, value, message_part);
}

Json with_base(const char* key, const Json& value) {
  Json j = valid();
  j["base"][key] = value;
  return j;
}

TEST(SpecErrors, ValidSpecParses) { EXPECT_NO_THROW(parse_campaign_spec(valid().dump())); }

TEST(SpecErrors, UnknownKeySuggestsTheNearest) {
  Json j = valid();
  j["base"]["stoks_number"] = 0.01;
  expect_error(j, "base.stoks_number", "0.01", "did you mean 'stokes_number'?");
  j = valid();
  j["sweep"]["Phi"] = {0.5};
  expect_error(j, "sweep.Phi", "[0.5]", "did you mean 'phi'?");
  j = valid();
  j["replica"] = 2;
  expect_error(j, "replica", "2", "did you mean 'replicas'?");
  j = valid();
  j["base"]["temperature"] = 1;  // far from everything: the valid keys are listed too
  expect_error(j, "base.temperature", "1", "valid keys: a_over_L stiffness_number");
}

TEST(SpecErrors, MissingKeys) {
  for (const char* key :
       {"a_over_L", "stiffness_number", "stokes_number", "mu", "phi", "strain"}) {
    Json j = valid();
    j["base"].erase(key);
    expect_error(j, std::string("base.") + key, "(missing)", "set it in base or sweep");
  }
  Json j = valid();
  j.erase("name");
  expect_error(j, "name", "(missing)", "needs a name");
  j = valid();
  j.erase("base");
  expect_error(j, "base", "(missing)", "needs a base");
}

TEST(SpecErrors, WrongTypes) {
  expect_error(with_base("phi", "0.5"), "base.phi", "\"0.5\"", "must be a number, not a string");
  expect_error(with_base("mu", true), "base.mu", "true", "must be a number, not a boolean");
  expect_error(with_base("strain", nullptr), "base.strain", "null", "must be a number");
  expect_error(with_base("seed", 1.5), "base.seed", "1.5", "must be an integer");
  expect_error(with_base("dump_every", "1000"), "base.dump_every", "\"1000\"", "an integer");
  expect_error(with_base("timestep", "fast"), "base.timestep", "\"fast\"", "or \"auto\"");
  expect_error(with_base("timestep", Json::array({1e-4})), "base.timestep", "[0.0001]",
               "must be a number or \"auto\", not a array");
  Json j = valid();
  j["sweep"]["phi"] = 0.5;
  expect_error(j, "sweep.phi", "0.5", "must be a list of values");
  j = valid();
  j["sweep"]["phi"] = {0.45, "0.5"};
  expect_error(j, "sweep.phi[1]", "\"0.5\"", "must be a number");
  j = valid();
  j["sweep"] = Json::array();
  expect_error(j, "sweep", "[]", "must be an object");
  j = valid();
  j["base"] = 3;
  expect_error(j, "base", "3", "must be an object");
  j = valid();
  j["name"] = 5;
  expect_error(j, "name", "5", "must be a string");
  j = valid();
  j["description"] = Json::array();
  expect_error(j, "description", "[]", "must be a string");
  expect_text_error("[1, 2]", "spec", "[1,2]", "a spec is a JSON object, not a array");
}

TEST(SpecErrors, PhiOutOfRange) {
  expect_error(with_base("phi", 0), "base.phi", "0", "must be > 0 and < 0.74");
  expect_error(with_base("phi", -0.1), "base.phi", "-0.1", "must be > 0 and < 0.74");
  expect_error(with_base("phi", 0.74), "base.phi", "0.74", "must be > 0 and < 0.74");
  Json j = valid();
  j["sweep"]["phi"] = {0.45, 0.5, 0.8};
  expect_error(j, "sweep.phi[2]", "0.8", "must be > 0 and < 0.74");
}

TEST(SpecErrors, NegativeFriction) {
  expect_error(with_base("mu", -0.1), "base.mu", "-0.1", "must be >= 0");
  EXPECT_NO_THROW(parse_campaign_spec(with_base("mu", 0).dump()));  // frictionless is fine
}

TEST(SpecErrors, NonPositiveStrainAndTimestep) {
  expect_error(with_base("strain", 0), "base.strain", "0", "must be > 0");
  expect_error(with_base("strain", -1), "base.strain", "-1", "must be > 0");
  expect_error(with_base("timestep", 0), "base.timestep", "0", "must be > 0");
  expect_error(with_base("timestep", -1e-4), "base.timestep", "-0.0001", "must be > 0");
}

TEST(SpecErrors, OtherRanges) {
  expect_error(with_base("size_ratio", 0.9), "base.size_ratio", "0.9", "must be >= 1");
  expect_error(with_base("h_min", 0), "base.h_min", "0", "must be > 0");
  expect_error(with_base("h_cut", -0.05), "base.h_cut", "-0.05", "must be > 0");
  expect_error(with_base("kt_over_kn", -0.7), "base.kt_over_kn", "-0.7", "must be >= 0");
  expect_error(with_base("stiffness_number", 0), "base.stiffness_number", "0", "must be > 0");
  expect_error(with_base("stokes_number", -1), "base.stokes_number", "-1", "must be > 0");
  expect_error(with_base("a_over_L", 0), "base.a_over_L", "0", "must be > 0");
  expect_error(with_base("seed", 0), "base.seed", "0", "positive 32-bit");
  expect_error(with_base("seed", 2147483648.0), "base.seed", "2147483648.0", "<= 2147483647");
  expect_error(with_base("dump_every", -1), "base.dump_every", "-1", "must be >= 0");
  Json j = valid();
  j["replicas"] = 0;
  expect_error(j, "replicas", "0", "must be an integer >= 1");
  j["replicas"] = 1.5;
  expect_error(j, "replicas", "1.5", "must be an integer >= 1");
  j["replicas"] = "2";
  expect_error(j, "replicas", "\"2\"", "must be an integer >= 1");
}

TEST(SpecErrors, HMinNotBelowHCut) {
  Json j = with_base("h_min", 0.05);
  expect_error(j, "base.h_min", "0.05", "h_min (= 0.05) must be < h_cut (= 0.05)");
  j = valid();
  j["base"]["h_min"] = 0.01;
  j["sweep"]["h_cut"] = {0.05, 0.005};  // the second combination is bad
  expect_error(j, "sweep.h_cut[1]", "0.005", "h_min (= 0.01) must be < h_cut");
}

TEST(SpecErrors, BoxWithTooFewParticles) {
  // a/L = 0.2 at phi = 0.5: n = round(3.99) = 4 of each type, 8 < 20.
  expect_error(with_base("a_over_L", 0.2), "base.a_over_L", "0.2",
               "the box holds only 8 particles");
  Json j = valid();
  j["sweep"]["a_over_L"] = {0.068, 0.3};
  expect_error(j, "sweep.a_over_L[1]", "0.3", "only 2 particles");
  // a/L = 0.19 holds 10 particles at phi = 0.5 (n = 4.65 -> 5): below 20, refused;
  // a/L = 0.14 holds 24 (n = 11.6 -> 12): allowed.
  expect_error(with_base("a_over_L", 0.19), "base.a_over_L", "0.19",
               "the box holds only 10 particles");
  EXPECT_NO_THROW(parse_campaign_spec(with_base("a_over_L", 0.14).dump()));
}

TEST(SpecErrors, EmptySweepList) {
  Json j = valid();
  j["sweep"]["mu"] = Json::array();
  expect_error(j, "sweep.mu", "[]", "empty sweep list");
}

TEST(SpecErrors, DuplicateSweepValue) {
  Json j = valid();
  j["sweep"]["phi"] = {0.5, 0.45, 0.50};
  expect_error(j, "sweep.phi[2]", "0.5", "already in this sweep list");
}

TEST(SpecErrors, DuplicateKeyInAnObject) {
  const std::string text = R"({"name": "t", "base": {"a_over_L": 0.068,
    "stiffness_number": 1e-5, "stokes_number": 0.01, "mu": 0.1, "phi": 0.5,
    "strain": 3, "phi": 0.6}})";
  expect_text_error(text, "base.phi", "phi", "key given twice");
}

TEST(SpecErrors, MalformedJsonGivesLineAndColumn) {
  // The second comma on line 4 is at column 16.
  const std::string text = "{\n  \"name\": \"t\",\n  \"base\": {\n    \"phi\": 0.5,,\n";
  expect_text_error(text, "spec", "line 4, column 16", "malformed JSON: syntax error");
  expect_text_error("", "spec", "line 1, column 1", "unexpected end of input");
  expect_text_error("{\"name\": \"t\"", "spec", "line 1, column 13", "malformed JSON");
}

TEST(SpecErrors, NumbersMustBeFinite) {
  const std::string text = "{\"name\": \"t\",\n \"base\": {\"phi\": 1e400}}";
  expect_text_error(text, "spec", "1e400", "line 2, column 18");
}

TEST(SpecErrors, NameMustBeAFolderName) {
  for (const char* bad : {"../x", "a b", "", "..", "x/y", "é"}) {
    Json j = valid();
    j["name"] = bad;
    expect_error(j, "name", Json(bad).dump(), "letters, digits");
  }
  Json j = valid();
  j["name"] = "phi-0.5_run.2";
  EXPECT_NO_THROW(parse_campaign_spec(j.dump()));
}

TEST(SpecErrors, TooManyStepsForLammps) {
  // strain 1e4 at gamma_dot dt = 1e-7: 1e11 steps, beyond LAMMPS's 2^31 - 1 per run.
  Json j = with_base("strain", 1e4);
  j["base"]["timestep"] = 1e-4;
  expect_error(j, "base.strain", "10000", "more than LAMMPS's 2147483647 per run");
  // A strain below one step of shear.
  j = with_base("strain", 1e-9);
  j["base"]["timestep"] = 1e-4;
  expect_error(j, "base.strain", "1e-09", "less than one timestep");
}

TEST(SpecErrors, SeedOverflowWithReplicas) {
  Json j = with_base("seed", 2147480000);
  j["replicas"] = 5;  // replica 3 would use 2147483000, 2147483001; replica 4 overflows
  expect_error(j, "base.seed", "2147480000", "replica 4 would use seeds 2147484000");
}

TEST(SpecErrors, TooManyPoints) {
  Json j = valid();
  Json many = Json::array();
  for (int i = 0; i < 400; ++i) many.push_back(0.001 * i);
  j["sweep"]["mu"] = many;
  j["sweep"]["strain"] = Json::array();
  for (int i = 1; i <= 300; ++i) j["sweep"]["strain"].push_back(i);
  expect_error(j, "sweep", "120000 points", "at most 100000 points");
}

TEST(SpecErrors, MissingFile) {
  const std::string path = RHEO_TEST_DATA_DIR "/specs/does_not_exist.json";
  try {
    load_campaign_spec(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "spec");
    EXPECT_EQ(e.value(), path);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
  try {
    load_campaign_spec(RHEO_TEST_DATA_DIR);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "spec");
    EXPECT_EQ(e.value(), RHEO_TEST_DATA_DIR);
  }
}

TEST(SpecErrors, MalformedFileNamesThePath) {
  const std::string path = RHEO_TEST_DATA_DIR "/specs/malformed.json";
  try {
    load_campaign_spec(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "spec");
    EXPECT_EQ(e.value(), "line 5, column 3");
    EXPECT_NE(std::string(e.what()).find("malformed JSON in " + path), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rheo
