// The repulsion's per-type-pair coefficients (spec/repulsion_coefficients.h) against
// values worked by hand.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "spec/repulsion_coefficients.h"

namespace rheo {
namespace {

// The seed's radii, lambda = 0.02 a, F_0 = 10.
RepulsionInput seed_input(RepulsionRadiusScaling scaling) {
  RepulsionInput in;
  in.f0 = 10;
  in.debye_length = 0.02;
  in.radius_small = 1;
  in.radius_large = 1.4;
  in.scaling = scaling;
  return in;
}

TEST(RepulsionCoefficients, ReducedRadiusScalesTheAmplitudeBySizes) {
  const auto c = repulsion_coefficients(seed_input(RepulsionRadiusScaling::reduced_radius));
  EXPECT_DOUBLE_EQ(c.kappa, 50);
  ASSERT_EQ(c.pairs[0].type_i, 1);
  ASSERT_EQ(c.pairs[0].type_j, 1);
  ASSERT_EQ(c.pairs[1].type_i, 1);
  ASSERT_EQ(c.pairs[1].type_j, 2);
  ASSERT_EQ(c.pairs[2].type_i, 2);
  ASSERT_EQ(c.pairs[2].type_j, 2);
  // 2 a_i a_j / (a_i + a_j) over a = 1: 1.4 (large-large), 2.8 / 2.4 = 7/6, 1.
  EXPECT_DOUBLE_EQ(c.pairs[0].amplitude, 14);
  EXPECT_DOUBLE_EQ(c.pairs[1].amplitude, 70.0 / 6);
  EXPECT_DOUBLE_EQ(c.pairs[2].amplitude, 10);
  // a_i + a_j + 7 lambda.
  EXPECT_DOUBLE_EQ(c.pairs[0].cutoff, 2.94);
  EXPECT_DOUBLE_EQ(c.pairs[1].cutoff, 2.54);
  EXPECT_DOUBLE_EQ(c.pairs[2].cutoff, 2.14);
  EXPECT_DOUBLE_EQ(c.global_cutoff, 2.94);
}

TEST(RepulsionCoefficients, SameAmplitudeIgnoresSizes) {
  const auto c = repulsion_coefficients(seed_input(RepulsionRadiusScaling::same_amplitude));
  for (const auto& p : c.pairs) EXPECT_EQ(p.amplitude, 10);
  EXPECT_DOUBLE_EQ(c.pairs[1].cutoff, 2.54);
}

TEST(RepulsionCoefficients, ReducedRadiusIsRelativeToTheSmallRadius) {
  // Units with a = 2: the small-small amplitude stays F_0, the ratios stay 1.4 and 7/6.
  RepulsionInput in = seed_input(RepulsionRadiusScaling::reduced_radius);
  in.radius_small = 2;
  in.radius_large = 2.8;
  in.debye_length = 0.04;
  const auto c = repulsion_coefficients(in);
  EXPECT_DOUBLE_EQ(c.pairs[0].amplitude, 14);
  EXPECT_DOUBLE_EQ(c.pairs[1].amplitude, 70.0 / 6);
  EXPECT_DOUBLE_EQ(c.pairs[2].amplitude, 10);
  EXPECT_DOUBLE_EQ(c.kappa, 25);
  EXPECT_DOUBLE_EQ(c.pairs[2].cutoff, 4.28);
}

TEST(RepulsionCoefficients, CutoffDecayLengthsIsTheDroppedFraction) {
  RepulsionInput in = seed_input(RepulsionRadiusScaling::reduced_radius);
  in.cutoff_decay_lengths = 10;
  EXPECT_DOUBLE_EQ(repulsion_coefficients(in).pairs[2].cutoff, 2.2);
  EXPECT_EQ(kRepulsionCutoffDecayLengths, 7.0);  // exp(-7) = 9.1e-4 <= 1e-3
}

TEST(RepulsionCoefficients, StressScaleIsF0Over6PiASquared) {
  EXPECT_DOUBLE_EQ(repulsion_stress_scale(10, 1), 0.53051647697298445);
  EXPECT_DOUBLE_EQ(repulsion_stress_scale(10, 2), 0.53051647697298445 / 4);
}

TEST(RepulsionCoefficients, LinesForExactNumbers) {
  // lambda = 1/8, c = 8: the cutoff gap is 1; radii 1, 1.5; F_0 = 6 -> 9, 7.2, 6.
  RepulsionInput in;
  in.f0 = 6;
  in.debye_length = 0.125;
  in.radius_small = 1;
  in.radius_large = 1.5;
  in.cutoff_decay_lengths = 8;
  const auto c = repulsion_coefficients(in);
  EXPECT_EQ(repulsion_pair_style_args(c), "yukawa/colloid 8 4");
  EXPECT_EQ(repulsion_pair_coeff_lines(c),
            "pair_coeff 1 1 yukawa/colloid 9 4\n"
            "pair_coeff 1 2 yukawa/colloid 7.2 3.5\n"
            "pair_coeff 2 2 yukawa/colloid 6 3\n");
}

TEST(RepulsionCoefficients, LinesReadBackExactly) {
  const auto c = repulsion_coefficients(seed_input(RepulsionRadiusScaling::reduced_radius));
  std::istringstream lines(repulsion_pair_coeff_lines(c));
  std::string word, style, a, cut;
  int i = 0, j = 0;
  for (const auto& p : c.pairs) {
    ASSERT_TRUE(lines >> word >> i >> j >> style >> a >> cut);
    EXPECT_EQ(word, "pair_coeff");
    EXPECT_EQ(style, "yukawa/colloid");
    EXPECT_EQ(i, p.type_i);
    EXPECT_EQ(j, p.type_j);
    EXPECT_EQ(std::strtod(a.c_str(), nullptr), p.amplitude);
    EXPECT_EQ(std::strtod(cut.c_str(), nullptr), p.cutoff);
  }
  std::istringstream style_args(repulsion_pair_style_args(c));
  ASSERT_TRUE(style_args >> style >> a >> cut);
  EXPECT_EQ(std::strtod(a.c_str(), nullptr), 50);
  EXPECT_EQ(std::strtod(cut.c_str(), nullptr), c.global_cutoff);
}

TEST(RepulsionCoefficients, RefusesNonsense) {
  auto with = [](auto change) {
    RepulsionInput in = seed_input(RepulsionRadiusScaling::reduced_radius);
    change(in);
    return in;
  };
  EXPECT_THROW(repulsion_coefficients(with([](auto& in) { in.f0 = -1; })),
               std::invalid_argument);
  EXPECT_THROW(repulsion_coefficients(with([](auto& in) { in.debye_length = 0; })),
               std::invalid_argument);
  EXPECT_THROW(repulsion_coefficients(with([](auto& in) { in.cutoff_decay_lengths = 0; })),
               std::invalid_argument);
  EXPECT_THROW(repulsion_coefficients(with([](auto& in) { in.radius_large = 0.5; })),
               std::invalid_argument);
  EXPECT_THROW(repulsion_coefficients(with([](auto& in) { in.radius_small = 0; })),
               std::invalid_argument);
  EXPECT_NO_THROW(repulsion_coefficients(with([](auto& in) { in.f0 = 0; })));
}

}  // namespace
}  // namespace rheo
