// Progress of a running point from its growing run.log, read incrementally.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run/progress_reader.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

TEST(LastThermoStep, TakesRowsOfThermoBlocksOnly) {
  LastThermoStep last;
  last.line("LAMMPS (29 Sep 2021 - Update 2)");
  last.line("run 4535");
  EXPECT_FALSE(last.step());
  last.line("Step Time c_str[1] c_str[4]");
  last.line("       0            0 -0.08 -0.02");
  last.line("     227     0.100107 0.005 -0.0006");
  last.line("WARNING: something (src/x.cpp:1)");
  EXPECT_EQ(last.step(), 227);
  last.line("Loop time of 1.3 on 1 procs for 454 steps with 170 atoms");
  last.line("12 3 4 5");  // not a thermo row: outside a block
  EXPECT_EQ(last.step(), 227);
  // A continued chunk: a new block starting with the last row of the one before.
  last.line("Step Time c_str[1] c_str[4]");
  last.line("     227     0.100107 0.005 -0.0006");
  last.line("     454     0.200214 0.005 -0.0014");
  last.line("     681     0.3");  // cut by a flush: not a row
  EXPECT_EQ(last.step(), 454);
}

TEST(LogProgress, ReadsOnlyWhatWasAppendedAndWaitsForCompleteLines) {
  const fs::path log = fs::path(testing::TempDir()) / "progress_run.log";
  fs::remove(log);
  LogProgress progress(log.string());
  EXPECT_FALSE(progress.read());  // no run.log yet: creating the packing
  std::ofstream out(log);
  out << "LAMMPS (29 Sep 2021)\n" << std::flush;
  EXPECT_EQ(progress.read(), 0);  // shear stage started, no row yet
  out << "Step Time c_str[4]\n0 0 -1\n227 0.1 -2\n454 0." << std::flush;
  EXPECT_EQ(progress.read(), 227);  // the half-written row of 454 is not counted yet
  out << "2 -3\n" << std::flush;
  EXPECT_EQ(progress.read(), 454);
  EXPECT_EQ(progress.read(), 454);
}

}  // namespace
}  // namespace rheo
