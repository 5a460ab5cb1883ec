// Hostile and careless specs (issue 14): deep nesting, huge values, special files, a BOM,
// long names, extreme numbers. Each ends in an InputError naming the field, with a short
// message, or in a spec whose every point renders to a runnable input; never a crash.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "render/input_renderer.h"
#include "run/file_text.h"
#include "run/restart_interval.h"
#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/lammps_mapping.h"
#include "spec/parameter_keys.h"
#include "spec/spec_file.h"
#include "spec_render_check.h"

namespace rheo {
namespace {
using test_support::TempDir;

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* kValid = R"({
    "name": "t",
    "base": {"a_over_L": 0.068, "stiffness_number": 1e-5, "stokes_number": 0.01,
             "mu": 0.1, "phi": 0.5, "strain": 3}
  })";

// The InputError of parsing `text` (fails the test when there is none).
InputError error_of(const std::string& text) {
  try {
    parse_campaign_spec(text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text.substr(0, 200);
  return InputError("", "", "");
}

InputError file_error_of(const std::string& path) {
  try {
    load_campaign_spec(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << path;
  return InputError("", "", "");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Finding 1: 10^5 levels crashed (a stack overflow in nlohmann's dump) while the error
// message was built.
TEST(SpecHardening, DeepNestingIsAnInputErrorNotACrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::vector<std::string> texts = {
      deep,                                                      // the spec itself
      R"({"name": "t", "base": )" + deep + "}",                  // under base
      R"({"name": "t", "nonsense": )" + deep + "}",              // under an unknown key
      R"({"name": "t", "base": {"phi": )" + deep + "}}",         // a parameter's value
      R"({"name": "t", "base": {}, "sweep": {"phi": )" + deep + "}}",
      [] {  // objects in objects, unterminated
        std::string text;
        for (int i = 0; i < 100000; ++i) text += R"({"a":)";
        return text;
      }(),
  };
  for (const auto& text : texts) {
    const InputError e = error_of(text);
    EXPECT_EQ(e.field(), "spec") << e.what();
    EXPECT_TRUE(contains(e.what(), "nested more than 32 levels")) << e.what();
  }
  // The position of the 33rd level: line 1, column 33 of a top-level list.
  EXPECT_EQ(error_of(deep).value(), "line 1, column 33");
}

TEST(SpecHardening, NestingUpToTheLimitIsNotANestingError) {
  // 32 levels: the spec is wrong (a list is not a spec), but not for its depth.
  const std::string text = std::string(32, '[') + std::string(32, ']');
  const InputError e = error_of(text);
  EXPECT_FALSE(contains(e.what(), "nested")) << e.what();
  EXPECT_TRUE(contains(e.what(), "a spec is a JSON object")) << e.what();
}

// The class of finding 1: whatever the spec holds, a message quotes a bounded part of it.
TEST(SpecHardening, MessagesQuoteABoundedPartOfHugeValues) {
  const std::string mb(1 << 20, 'x');
  const std::vector<std::string> texts = {
      R"({"name": ")" + mb + R"(", "base": {}})",              // a megabyte name
      R"({"name": "t", ")" + mb + R"(": 1, "base": {}})",      // a megabyte unknown key
      R"({"name": "t", "base": {"phi": ")" + mb + R"("}})",    // a megabyte wrong value
      R"({"name": "t", "base": {"phi": [)" + std::string(300000, '1') + "]}}",
      R"({"name": "t", "base": {"phi": 1)" + std::string(1000, '0') + "}}",  // overflow
      R"({"name": ")" + mb,                                    // unterminated string
      R"({"name": "t", "base": {"phi": [)" + [] {
        std::string list;
        for (int i = 0; i < 100000; ++i) list += "1,";
        return list;
      }() + "1]}}",
  };
  for (const auto& text : texts) {
    const InputError e = error_of(text);
    EXPECT_LE(std::string(e.what()).size(), 2000u) << std::string(e.what()).substr(0, 300);
    EXPECT_LE(e.value().size(), kMaxQuotedBytes);
  }
}

TEST(SpecHardening, JsonValueTextIsShortAndValidUtf8) {
  EXPECT_EQ(json_value_text(Json::parse(R"([1, "a", {"b": null}])")), R"([1,"a",{"b":null}])");
  // A cut never ends inside a character (nlohmann would throw on dumping half of one).
  const std::string text = json_value_text(Json(std::string(100, 'a') + "\xC3\xA9"));
  EXPECT_LE(text.size(), 60u);
  const std::string accents = json_value_text(Json(std::string(50, 'a') + "\xC3\xA9\xC3\xA9"
                                                   "\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9"));
  EXPECT_NO_THROW(Json(accents).dump()) << "not valid UTF-8: " << accents;
}

// Finding 3: /dev/zero read until memory ran out, a FIFO without a writer blocked forever.
TEST(SpecHardening, SpecialFilesAreRefused) {
  for (const char* path : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    const InputError e = file_error_of(path);
    EXPECT_EQ(e.field(), "spec");
    EXPECT_EQ(e.value(), path);
    EXPECT_TRUE(contains(e.what(), "not a regular file")) << e.what();
  }
  TempDir dir;
  const std::string fifo = dir.file("fifo.json");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_TRUE(contains(file_error_of(fifo).what(), "not a regular file"));
  // A regular file by stat, but unreadable: a clean error, not a raw one.
  const InputError mem = file_error_of("/proc/self/mem");
  EXPECT_EQ(mem.field(), "spec");
  EXPECT_TRUE(contains(mem.what(), "cannot be read")) << mem.what();
  EXPECT_TRUE(contains(file_error_of(dir.file("")).what(), "is a directory"));
  EXPECT_TRUE(contains(file_error_of(dir.file("missing.json")).what(), "does not exist"));
}

TEST(SpecHardening, SpecFilesAreAtMost16MiB) {
  TempDir dir;
  const std::string path = dir.file("big.json");
  {
    std::ofstream out(path);
    out << kValid;
  }
  // A valid spec padded with spaces to the limit is read; one byte more is refused.
  fs::resize_file(path, kMaxSpecBytes);
  {
    std::fstream pad(path, std::ios::in | std::ios::out | std::ios::binary);
    pad.seekp(static_cast<std::streamoff>(std::string(kValid).size()));
    pad << std::string(kMaxSpecBytes - std::string(kValid).size(), ' ');
  }
  EXPECT_EQ(read_spec_file(path).size(), kMaxSpecBytes);
  fs::resize_file(path, kMaxSpecBytes + 1);
  const InputError e = file_error_of(path);
  EXPECT_EQ(e.field(), "spec");
  EXPECT_TRUE(contains(e.what(), "more than the limit of 16 MiB")) << e.what();
}

// Finding 13: the byte order mark was stored in spec_json.
TEST(SpecHardening, AByteOrderMarkIsDropped) {
  TempDir dir;
  const std::string path = dir.file("bom.json");
  {
    std::ofstream out(path, std::ios::binary);
    out << "\xEF\xBB\xBF" << kValid;
  }
  const std::string text = read_spec_file(path);
  EXPECT_EQ(text.front(), '{');
  EXPECT_EQ(text, kValid);
  EXPECT_EQ(load_campaign_spec(path).name, "t");
}

// Finding 11: a 5000-character name was accepted and broke convergence's file names.
TEST(SpecHardening, NamesAreAtMost100Characters) {
  Json j = Json::parse(kValid);
  j["name"] = std::string(kMaxNameLength, 'n');
  EXPECT_EQ(parse_campaign_spec(j.dump()).name.size(), 100u);
  j["name"] = std::string(kMaxNameLength + 1, 'n');
  const InputError e = error_of(j.dump());
  EXPECT_EQ(e.field(), "name");
  EXPECT_TRUE(contains(e.what(), "more than 100")) << e.what();
}

// Finding 11, the class: a failed write is an error naming the file.
TEST(SpecHardening, FailedWritesAreReported) {
  TempDir dir;
  EXPECT_THROW(write_file_text(dir.file("missing/x.json"), "{}"), std::runtime_error);
  EXPECT_THROW(write_file_text(dir.file(std::string(300, 'n') + ".json"), "{}"),
               std::runtime_error);
  if (fs::exists("/dev/full")) {
    EXPECT_THROW(write_file_text("/dev/full", std::string(1 << 16, 'x')), std::runtime_error);
  }
  write_file_text(dir.file("ok.json"), "{}\n");
  EXPECT_EQ(read_file_text(dir.file("ok.json")), "{}\n");
}

// Finding 12: 1e300 overflowed the conversion to steps (a restart every thermo row), NaN
// passed.
TEST(SpecHardening, RestartIntervalIsFiniteAndBounded) {
  for (double bad : {1e300, std::nan(""), double(INFINITY), -double(INFINITY), -1.0, 1.0000001e6}) {
    try {
      check_restart_every(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--restart-every");
    }
  }
  for (double good : {0.0, 0.5, 2.0, 1e6}) EXPECT_NO_THROW(check_restart_every(good));
  const LammpsSettings seed =
      map_to_lammps(load_campaign_spec(RHEO_SOURCE_DIR "/campaigns/seed.json").points().at(0));
  EXPECT_EQ(restart_every_steps(seed, 1e300), 0);
  EXPECT_EQ(restart_every_steps(seed, 1e18), 0);
  EXPECT_EQ(restart_every_steps(seed, 2.0), 20000000);  // unchanged: 2 strain of 1e-7
}

// Finding 10 as reported: each blamed the wrong field or rendered `run 0`.
TEST(SpecHardening, ReportedExtremesNameTheirKey) {
  const std::vector<std::pair<const char*, double>> cases = {
      {"h_min", 1e-320},         {"stokes_number", 1e-320},   {"creation_time", 1e-320},
      {"stiffness_number", 1e300}, {"h_cut", 1e300},
  };
  for (const auto& [key, value] : cases) {
    Json j = Json::parse(kValid);
    j["base"][key] = value;
    const InputError e = error_of(j.dump());
    EXPECT_EQ(e.field(), std::string("base.") + key) << e.what();
    // In a sweep too: the second value of the list is the bad one.
    j = Json::parse(kValid);
    const Json reference = Json::parse(R"({"h_min": 0.001, "stokes_number": 0.01,
        "creation_time": 100, "stiffness_number": 1e-5, "h_cut": 0.05})")[key];
    j["sweep"][key] = {reference, value};
    EXPECT_EQ(error_of(j.dump()).field(), std::string("sweep.") + key + "[1]");
  }
}

// Finding 10, the class: every numeric key at extreme magnitudes either is refused naming
// that key, or gives points that render to runnable inputs.
TEST(SpecHardening, EveryNumericKeyAtExtremeValues) {
  const std::vector<double> extremes = {
      4.9406564584124654e-324,  // the smallest subnormal
      1e-320,                   // subnormal
      2.2250738585072014e-308,  // the smallest normal
      1e-300, 1e-30, 1e30, 1e300,
      1.7976931348623157e308,   // the largest double
  };
  int refused = 0, accepted = 0;
  for (const auto& key : parameter_keys()) {
    if (key.kind == ParameterKind::boolean) continue;
    for (const double value : extremes) {
      for (const bool with_target_error : {false, true}) {
        Json j = Json::parse(kValid);
        if (with_target_error) j["base"]["target_error"] = 0.05;
        j["base"][key.name] = value;
        const std::string label = std::string(key.name) + " = " + Json(value).dump() +
                                  (with_target_error ? " with target_error" : "");
        try {
          const CampaignSpec spec = parse_campaign_spec(j.dump());
          for (const auto& point : spec.points()) {
            EXPECT_EQ(test::render_problem(point), "") << label;
          }
          ++accepted;
        } catch (const InputError& e) {
          EXPECT_EQ(e.field(), std::string("base.") + key.name) << label << ": " << e.what();
          ++refused;
        }
      }
    }
  }
  // 17 keys x 8 values x 2: most are refused; mu, target_error, max_strain and others
  // take some of the values.
  EXPECT_GT(refused, 150);
  EXPECT_GT(accepted, 20);
  std::printf("%d refused, %d accepted\n", refused, accepted);
}

}  // namespace
}  // namespace rheo
