// The chunk stopping rule (src/run/chunk_stopping.h): exact decisions on constructed states.
#include <gtest/gtest.h>

#include <cmath>

#include "run/chunk_stopping.h"

using rheo::ChunkRule;
using rheo::ChunkState;
using rheo::decide_after_chunk;

namespace {
const ChunkRule kRule{0.05, 3.0, 1.5};  // target 5 %, max strain 3, first chunk 1.5
const double kStep = 1e-5;
}  // namespace

TEST(ChunkStopping, StopsWhenTheTargetIsMetOverALongEnoughWindow) {
  const auto d = decide_after_chunk({2.325, 1.0, 0.0199, false}, kRule, kStep);
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.reason, "target_error_met");
}

TEST(ChunkStopping, AShortWindowIsNotTrustedEvenBelowTheTarget) {
  // phi = 0.55 at the seed's parameters: 2.8 % from 0.5 strain after the cut.
  const auto d = decide_after_chunk({1.5, 1.0, 0.028, false}, kRule, kStep);
  EXPECT_FALSE(d.stop);
  // The window still lacks 0.5 strain: that, times 1.1.
  EXPECT_NEAR(d.next_strain, 0.55, 1e-12);
}

TEST(ChunkStopping, NextChunkFromTheOneOverRootStrainLaw) {
  // 10 % error over a window of 1.32: 1.32 (4 - 1) more, times 1.1, capped by max strain.
  const auto d = decide_after_chunk({2.0, 0.68, 0.10, false}, kRule, kStep);
  EXPECT_FALSE(d.stop);
  EXPECT_NEAR(d.next_strain, 1.0, 1e-12);  // max_strain - strain
  const auto e = decide_after_chunk({1.5, 0.3, 0.055, false}, kRule, kStep);
  EXPECT_NEAR(e.next_strain, 1.2 * (std::pow(0.055 / 0.05, 2) - 1) * 1.1, 1e-12);
}

TEST(ChunkStopping, StopsAtMaxStrainWithinHalfAStep) {
  const auto d = decide_after_chunk({3.0 - 0.4 * kStep, 1.0, 0.09, false}, kRule, kStep);
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.reason, "max_strain_reached");
}

TEST(ChunkStopping, WithoutAPlateauHalfTheStrainAgainAndNeverTargetMet) {
  const auto d = decide_after_chunk({2.0, 1.0, 0.01, true}, kRule, kStep);
  EXPECT_FALSE(d.stop);
  EXPECT_NEAR(d.next_strain, 1.0, 1e-12);  // 0.5 * 2 * 1.1 = 1.1, capped at 3 - 2
  const auto n = decide_after_chunk({1.5, 1.0, NAN, false}, kRule, kStep);
  EXPECT_FALSE(n.stop);
  EXPECT_NEAR(n.next_strain, 0.75 * 1.1, 1e-12);
}

TEST(ChunkStopping, NeverLessThanATenthOfTheFirstChunk) {
  const auto d = decide_after_chunk({2.0, 0.5, 0.0501, false}, kRule, kStep);
  EXPECT_FALSE(d.stop);
  EXPECT_NEAR(d.next_strain, 0.15, 1e-12);
}

TEST(ChunkStopping, AnUnresolvedCorrelationTimeKeepsTheRunGoingLikeADrift) {
  // Below the target over a 1-strain window, but the autocorrelation time is not resolved
  // (error_uncertain): the error is a lower bound, so the run goes on, half its strain again.
  const ChunkState unresolved{2.0, 1.0, 0.01, false, true};
  const auto d = decide_after_chunk(unresolved, kRule, kStep);
  EXPECT_FALSE(d.stop);
  EXPECT_NEAR(d.next_strain, 1.0, 1e-12);  // 0.5 * 2 * 1.1 = 1.1, capped at 3 - 2
  const auto resolved = decide_after_chunk({2.0, 1.0, 0.01, false, false}, kRule, kStep);
  EXPECT_TRUE(resolved.stop);
  EXPECT_EQ(resolved.reason, "target_error_met");
  // ... up to max_strain, where it stops (and is stored error_uncertain, fitted inflated).
  const auto end = decide_after_chunk({3.0, 1.0, 0.01, false, true}, kRule, kStep);
  EXPECT_TRUE(end.stop);
  EXPECT_EQ(end.reason, "max_strain_reached");
}
