// A bounded fuzz test of the spec reader: fixed-seed random mutations of valid specs
// (byte flips, deletions, insertions, duplicated spans, numbers replaced by extreme ones,
// deep nesting, a byte order mark) through parse, points, mapping and rendering. Each
// mutant either is refused with an InputError (the CLI's exit status 2) or renders every
// point to a runnable input; any other exception fails the test, a crash ends it.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec_render_check.h"

namespace rheo {
namespace {

constexpr int kMutants = 4000;          // about 2 s here
constexpr std::uint64_t kSeed = 20261219;

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> valid_specs() {
  return {
      file_text(RHEO_SOURCE_DIR "/campaigns/seed.json"),
      file_text(RHEO_SOURCE_DIR "/campaigns/demo.json"),
      R"({"name": "mixed", "description": "timesteps, a dense point, replicas",
          "base": {"a_over_L": 0.068, "stiffness_number": 1e-4, "stokes_number": 0.05,
                   "mu": 0.1, "phi": 0.5, "strain": 5, "seed": 4242, "dump_every": 0,
                   "creation_time": "auto", "h_min": 0.002, "h_cut": 0.04},
          "sweep": {"phi": [0.45, 0.58], "timestep": ["auto", 0.001]},
          "replicas": 2})",
      R"({"name": "target", "base": {"a_over_L": 0.06, "stiffness_number": 1e-5,
          "stokes_number": 0.01, "mu": 0, "phi": 0.55, "strain": 2, "size_ratio": 1.2,
          "kt_over_kn": 0.5, "target_error": 0.02, "max_strain": 20,
          "creation_timestep": 1e-4, "allow_unstable": false}})",
  };
}

const std::vector<std::string> kExtremeNumbers = {
    "1e-320", "4.9406564584124654e-324", "2.2250738585072014e-308", "1e-300", "1e300",
    "1.7976931348623157e308", "1e400", "-1e400", "-0", "0", "-1", "nan", "Infinity",
    "2147483647", "2147483648", "9223372036854775808", "18446744073709551616", "1e9",
    "123456789012345678901234567890", "0.740000001", "1.0000000000000002", "1e-5"};
const std::string kTokens = "[]{}\",:0123456789.eE+-tfn \n\\\x01\xC3\xFF";

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : random_(seed) {}

  std::string mutate(std::string text) {
    const int edits = 1 + static_cast<int>(below(3));
    for (int k = 0; k < edits; ++k) text = mutate_once(std::move(text));
    return text;
  }

 private:
  std::size_t below(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(random_);
  }
  char any_byte() {
    return below(2) ? kTokens[below(kTokens.size())] : static_cast<char>(below(256));
  }

  std::string mutate_once(std::string text) {
    const std::size_t at = below(text.size() + 1);
    switch (below(8)) {
      case 0:  // flip a byte
        if (!text.empty()) text[below(text.size())] = any_byte();
        break;
      case 1:  // delete a span
        text.erase(at, 1 + below(20));
        break;
      case 2:  // insert bytes
        text.insert(at, std::string(1 + below(4), any_byte()));
        break;
      case 3: {  // duplicate a span (keys twice, values repeated in lists)
        const std::string span = text.substr(at, 1 + below(60));
        text.insert(below(text.size() + 1), span);
        break;
      }
      case 4:
      case 5: {  // replace a number by an extreme one
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < text.size(); ++i) {
          const bool digit = (text[i] >= '0' && text[i] <= '9') || text[i] == '-';
          if (digit && (i == 0 || std::string(" :[,").find(text[i - 1]) != std::string::npos))
            starts.push_back(i);
        }
        if (starts.empty()) break;
        const std::size_t begin = starts[below(starts.size())];
        std::size_t end = begin;
        while (end < text.size() && std::string("0123456789.eE+-").find(text[end]) !=
                                        std::string::npos)
          ++end;
        text.replace(begin, end - begin, kExtremeNumbers[below(kExtremeNumbers.size())]);
        break;
      }
      case 6: {  // deep nesting at a value's place
        const std::size_t depth = below(2) ? 1 + below(40) : 1000 + below(100000);
        const bool close = below(2);
        text.insert(at, std::string(depth, below(2) ? '[' : '{') +
                            (close ? std::string(depth, ']') : ""));
        break;
      }
      default:  // a byte order mark, or one in the wrong place
        text.insert(below(4) ? 0 : at, "\xEF\xBB\xBF");
        break;
    }
    return text;
  }

  std::mt19937_64 random_;
};

TEST(SpecFuzz, MutantsAreRefusedOrRender) {
  const auto specs = valid_specs();
  for (const auto& spec : specs) ASSERT_NO_THROW(parse_campaign_spec(spec)) << spec;
  Mutator mutator(kSeed);
  int refused = 0, accepted = 0;
  for (int i = 0; i < kMutants; ++i) {
    const std::string text = mutator.mutate(specs[static_cast<std::size_t>(i) % specs.size()]);
    const std::string label = "mutant " + std::to_string(i) + ": " + text.substr(0, 400);
    try {
      const CampaignSpec spec = parse_campaign_spec(text);
      for (const auto& point : spec.points()) {
        const std::string problem = test::render_problem(point);
        ASSERT_EQ(problem, "") << label;
      }
      ++accepted;
    } catch (const InputError& e) {
      ASSERT_LE(std::string(e.what()).size(), 2000u) << label;
      ++refused;
    } catch (const std::exception& e) {
      FAIL() << "not an InputError: " << e.what() << "\n" << label;
    }
  }
  std::printf("%d mutants: %d refused, %d accepted\n", kMutants, refused, accepted);
  EXPECT_GT(refused, kMutants / 4);
  EXPECT_GT(accepted, kMutants / 20);
}

}  // namespace
}  // namespace rheo
