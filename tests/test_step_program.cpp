// The step program of fix rheo/control (`steps n f_1 g_1 ...`, src/lammps/control_law.h)
// on its own: when a segment ends, where the overshoot goes, and that the last segment
// stays.
#include <gtest/gtest.h>

#include "lammps/control_law.h"

namespace {
using namespace rheo::control;

TEST(StepProgram, SwitchesAtTheFirstStepThatReachesTheStrain) {
  // Steps of 0.3 against g_1 = 1: the sums 0.3, 0.6, 0.9 stay below, 1.2 reaches it:
  // the switch comes on the 4th step, 0.2 (less than a step) past g_1, and the next
  // segment starts from 0 (the overshoot stays with the finished one).
  const StepProgram program{{1, -1}, {1.0, 0.5}};
  StepPosition position;
  for (int k = 0; k < 3; k++) EXPECT_FALSE(advance(program, position, 0.3)) << k;
  EXPECT_EQ(position.segment, 0);
  EXPECT_TRUE(advance(program, position, 0.3));
  EXPECT_EQ(position.segment, 1);
  EXPECT_EQ(position.path, 0.0);
}

TEST(StepProgram, ReachingTheStrainExactlySwitches) {
  const StepProgram program{{1, 2}, {0.5, 1.0}};
  StepPosition position;
  EXPECT_FALSE(advance(program, position, 0.25));
  EXPECT_TRUE(advance(program, position, 0.25));    // 0.25 + 0.25 = 0.5 exactly
}

TEST(StepProgram, TheLastSegmentStays) {
  // One segment never switches; after the last of several, the path only grows.
  const StepProgram single{{1}, {0.1}};
  StepPosition position;
  for (int k = 0; k < 10; k++) EXPECT_FALSE(advance(single, position, 0.1));
  EXPECT_EQ(position.segment, 0);
  EXPECT_DOUBLE_EQ(position.path, 1.0);

  const StepProgram three{{1, -1, 1}, {0.1, 0.1, 0.1}};
  StepPosition at;
  int switches = 0;
  for (int k = 0; k < 10; k++) switches += advance(three, at, 0.1);
  EXPECT_EQ(switches, 2);
  EXPECT_EQ(at.segment, 2);
}

}  // namespace
