// Resuming a killed shear run: which restart file is complete, the joined series of the
// parts, and the restart interval of the renderer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "render/input_renderer.h"
#include "run/restart_resume.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

const char* kHeader =
    "Step Time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] \n";

std::string rows(int from, int to, int every, double dt, double time0) {
  std::string text;
  for (int s = from; s <= to; s += every)
    text += std::to_string(s) + " " + std::to_string(time0 + (s - from) * dt) +
            " 1 2 3 " + std::to_string(-s) + " 5 6\n";
  return text;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(RestartResume, NewestCompleteRestartNeedsALoggedRowAtItsStep) {
  const fs::path dir = fresh_dir("restart_complete");
  EXPECT_FALSE(newest_complete_restart(dir));
  // Killed at step 250: restart.200 is complete, restart.300 cannot exist yet, but a
  // restart.300 cut by a kill before its thermo row must not be chosen either.
  std::ofstream(dir / "run.log") << "LAMMPS (29 Sep 2021 - Update 2)\n" << kHeader
                                 << rows(0, 250, 50, 0.1, 0);
  std::ofstream(dir / "restart.100") << "x";
  std::ofstream(dir / "restart.200") << "x";
  std::ofstream(dir / "restart.300") << "partial";
  EXPECT_EQ(newest_complete_restart(dir), 200);

  prepare_resume(dir, 200);
  EXPECT_TRUE(fs::exists(dir / "run.part1.log"));
  EXPECT_FALSE(fs::exists(dir / "run.log"));
  EXPECT_TRUE(fs::exists(dir / "restart.resume"));
  EXPECT_TRUE(fs::exists(dir / "restart.200"));
  EXPECT_FALSE(fs::exists(dir / "restart.100"));
  EXPECT_FALSE(fs::exists(dir / "restart.300"));
}

TEST(RestartResume, JoinedSeriesTakesEachPartUpToTheNextOne) {
  const fs::path dir = fresh_dir("restart_join");
  // Part 1 ran to 250 and was killed; part 2 resumed from 200 (time restarts at 0 after
  // read_restart) and finished at 400.
  std::ofstream(dir / "run.part1.log") << kHeader << rows(0, 250, 50, 0.1, 0);
  std::ofstream(dir / "run.log") << kHeader << rows(200, 400, 50, 0.1, 0)
                                 << "Loop time of 1 on 1 procs for 200 steps with 10 atoms\n";
  const auto series = joined_stress_series(dir, 0.1);
  ASSERT_EQ(series.samples.size(), 9u);  // 0, 50, ..., 400 once each
  for (std::size_t k = 0; k < series.samples.size(); ++k) {
    EXPECT_EQ(series.samples[k].step, static_cast<std::int64_t>(50 * k));
    EXPECT_DOUBLE_EQ(series.samples[k].time, 5.0 * k);
    EXPECT_DOUBLE_EQ(series.samples[k].pressure[3], -50.0 * k);  // the row of that step
  }
}

TEST(RestartResume, TheRowAtTheRestartStepIsTheEarlierPartsNotTheSetupAfterIt) {
  const fs::path dir = fresh_dir("restart_boundary_row");
  std::ofstream(dir / "run.part1.log") << kHeader << rows(0, 250, 50, 0.1, 0);
  // Resumed from 200: its first row (setup after read_restart) has another stress.
  std::ofstream(dir / "run.log") << kHeader << "200 0 1 2 3 -999 5 6\n"
                                 << rows(250, 400, 50, 0.1, 5);
  const auto series = joined_stress_series(dir, 0.1);
  ASSERT_EQ(series.samples.size(), 9u);
  EXPECT_EQ(series.samples[4].step, 200);
  EXPECT_DOUBLE_EQ(series.samples[4].pressure[3], -200.0);  // part 1's row
  EXPECT_DOUBLE_EQ(series.samples[5].pressure[3], -250.0);  // then the resumed part's
}

TEST(RestartResume, APartKilledBeforeItsFirstRowAddsNothing) {
  const fs::path dir = fresh_dir("restart_empty_part");
  std::ofstream(dir / "run.part1.log") << kHeader << rows(0, 250, 50, 0.1, 0);
  std::ofstream(dir / "run.part2.log") << "LAMMPS (29 Sep 2021 - Update 2)\n";
  std::ofstream(dir / "run.log") << kHeader << rows(200, 300, 50, 0.1, 0);
  const auto series = joined_stress_series(dir, 0.1);
  ASSERT_EQ(series.samples.size(), 7u);
  EXPECT_EQ(series.samples.back().step, 300);
}

TEST(RestartResume, IntervalIsAMultipleOfTheThermoIntervalAndBelowTheRun) {
  LammpsSettings s;
  s.timestep = 1e-4;
  s.shear_rate = 1e-3;
  s.thermo_every = 10000;
  s.run_steps = 30000000;
  EXPECT_EQ(restart_every_steps(s, 2.0), 20000000);
  EXPECT_EQ(restart_every_steps(s, 0.00105), 20000);  // 10 500 steps, rounded up
  EXPECT_EQ(restart_every_steps(s, 3.0), 0);          // not below the run: none
  EXPECT_EQ(restart_every_steps(s, 0), 0);
}

}  // namespace
}  // namespace rheo
