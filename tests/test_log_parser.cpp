// The log parser on real LAMMPS 29 Sep 2021 logs (tests/data/logs, made by
// tests/data/make_logs.sh) and on a few hand-made edge cases.
#include "run/log_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rheo {
namespace {

std::string read_log(const std::string& name) {
  const std::string path = std::string(RHEO_TEST_DATA_DIR) + "/logs/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::vector<std::string> kShearColumns = {"Step",     "Time",     "c_str[1]",
                                                "c_str[2]", "c_str[3]", "c_str[4]",
                                                "c_str[5]", "c_str[6]"};
const std::vector<double> kFirstShearRow = {2000,       0.2,        186.75204, 189.85544,
                                            186.84358,  -7.8430882, -5.9181526, 12.383814};

// Block 0 of every fixture: the packing stage with the default thermo style.
void expect_create_block(const ThermoBlock& block) {
  EXPECT_EQ(block.columns,
            (std::vector<std::string>{"Step", "Temp", "E_pair", "E_mol", "TotEng", "Press"}));
  ASSERT_EQ(block.rows.size(), 5u);
  EXPECT_EQ(block.rows.front(), (std::vector<double>{0, 0, 0, 0, 0, 395.042}));
  EXPECT_EQ(block.rows.back(), (std::vector<double>{2000, 1247.422, 0, 0, 1861.7774, 266.95999}));
  ASSERT_TRUE(block.complete());
  EXPECT_EQ(block.loop->steps, 2000);
  EXPECT_EQ(block.loop->atoms, 200);
}

const std::string kNewThermoStyleWarning =
    "WARNING: New thermo_style command, previous thermo_modify settings will be lost "
    "(src/output.cpp:689)";

TEST(LogParser, TwoCompleteRuns) {
  const ParsedLog log = parse_lammps_log(read_log("two_runs.log"));
  EXPECT_EQ(log.version_line, "LAMMPS (29 Sep 2021 - Update 2)");
  ASSERT_EQ(log.blocks.size(), 2u);
  expect_create_block(log.blocks[0]);
  EXPECT_EQ(log.blocks[0].loop->procs, 1);
  EXPECT_DOUBLE_EQ(log.blocks[0].loop->seconds, 0.0822251);

  const ThermoBlock& shear = log.blocks[1];
  EXPECT_EQ(shear.columns, kShearColumns);
  ASSERT_EQ(shear.rows.size(), 13u);
  EXPECT_EQ(shear.rows.front(), kFirstShearRow);
  EXPECT_EQ(shear.rows.back(), (std::vector<double>{5000, 0.5, 126.71152, 100.19467, 117.26555,
                                                    -10.837084, -1.529904, -8.9624139}));
  ASSERT_TRUE(shear.complete());
  EXPECT_EQ(shear.loop->steps, 3000);
  EXPECT_DOUBLE_EQ(shear.loop->seconds, 0.113634);

  // The only warning comes between the blocks.
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_EQ(log.warnings[0].text, kNewThermoStyleWarning);
  EXPECT_FALSE(log.warnings[0].block.has_value());
  EXPECT_FALSE(log.error.has_value());
  EXPECT_FALSE(log.truncated);
  EXPECT_TRUE(log.finished);
}

TEST(LogParser, StressSeriesFromTheShearBlockCountsFromItsStart) {
  const StressSeries series = stress_series_from_log(parse_lammps_log(read_log("two_runs.log")));
  ASSERT_EQ(series.samples.size(), 13u);
  EXPECT_EQ(series.samples[0].step, 0);
  EXPECT_DOUBLE_EQ(series.samples[0].time, 0.0);
  EXPECT_EQ(series.samples[0].pressure,
            (std::array<double, 6>{186.75204, 189.85544, 186.84358, -7.8430882, -5.9181526,
                                   12.383814}));
  EXPECT_EQ(series.samples[1].step, 250);
  EXPECT_NEAR(series.samples[1].time, 0.025, 1e-15);
  EXPECT_EQ(series.samples.back().step, 3000);
  EXPECT_NEAR(series.samples.back().time, 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(series.samples.back().pressure[3], -10.837084);  // P_xy
  EXPECT_DOUBLE_EQ(series.samples.back().pressure[5], -8.9624139);  // P_yz
}

TEST(LogParser, SeedThermoStyleWithoutStepColumn) {
  const ParsedLog log = parse_lammps_log(read_log("seed_style.log"));
  ASSERT_EQ(log.blocks.size(), 2u);
  const ThermoBlock& shear = log.blocks[1];
  EXPECT_EQ(shear.columns, (std::vector<std::string>{"Time", "c_str[1]", "c_str[2]", "c_str[3]",
                                                     "c_str[4]", "c_str[5]", "c_str[6]"}));
  ASSERT_EQ(shear.rows.size(), 5u);
  EXPECT_EQ(shear.rows.back(), (std::vector<double>{0.3, 174.10444, 159.76248, 190.35054,
                                                    -0.79338704, -1.5516556, -4.3218407}));
  EXPECT_EQ(shear.loop->steps, 1000);

  EXPECT_THROW(stress_series_from_log(log), std::runtime_error);  // steps need the timestep
  StressLogOptions options;
  options.timestep = 1e-4;
  const StressSeries series = stress_series_from_log(log, options);
  ASSERT_EQ(series.samples.size(), 5u);
  EXPECT_EQ(series.samples[2].step, 500);
  EXPECT_EQ(series.samples[4].step, 1000);
  EXPECT_DOUBLE_EQ(series.samples[4].pressure[3], -0.79338704);
}

TEST(LogParser, WarningInsideAThermoBlock) {
  const ParsedLog log = parse_lammps_log(read_log("lost_atoms_warning.log"));
  ASSERT_EQ(log.blocks.size(), 2u);
  expect_create_block(log.blocks[0]);
  const ThermoBlock& shear = log.blocks[1];
  ASSERT_EQ(shear.rows.size(), 21u);  // the warning line is not a row and does not end it
  EXPECT_EQ(shear.rows[10][0], 2100);
  EXPECT_EQ(shear.rows[11], (std::vector<double>{2110, 1.3, 379.56558, 398.41114, 434.81232,
                                                 -23.368532, 8.7329905, 2.6118505}));
  EXPECT_EQ(shear.rows.back()[0], 2200);
  ASSERT_TRUE(shear.complete());
  EXPECT_EQ(shear.loop->atoms, 189);

  ASSERT_EQ(log.warnings.size(), 2u);
  EXPECT_EQ(log.warnings[1].text,
            "WARNING: Lost atoms: original 200 current 199 (src/thermo.cpp:445)");
  EXPECT_EQ(log.warnings[1].block, std::optional<std::size_t>(1));
  EXPECT_EQ(log.warnings[1].rows_before, 11u);
  EXPECT_FALSE(log.error.has_value());
  EXPECT_FALSE(log.truncated);
  EXPECT_TRUE(log.finished);

  EXPECT_EQ(stress_series_from_log(log).samples.size(), 21u);
}

TEST(LogParser, ErrorEndsTheRunWithLastCommand) {
  const ParsedLog log = parse_lammps_log(read_log("lost_atoms_error.log"));
  ASSERT_EQ(log.blocks.size(), 2u);
  const ThermoBlock& shear = log.blocks[1];
  ASSERT_EQ(shear.rows.size(), 11u);
  EXPECT_EQ(shear.rows.back(), (std::vector<double>{2100, 1.2, 336.27202, 380.68345, 385.86865,
                                                    29.073008, 1.9476898, -1.5159501}));
  EXPECT_FALSE(shear.complete());
  ASSERT_TRUE(log.error.has_value());
  EXPECT_EQ(log.error->text, "ERROR: Lost atoms: original 200 current 199 (src/thermo.cpp:439)");
  EXPECT_EQ(log.error->last_command, "run ${run_steps}");
  EXPECT_FALSE(log.truncated);  // explained by the error
  EXPECT_FALSE(log.finished);
}

TEST(LogParser, LoopLineOnTwoProcs) {
  const ParsedLog log = parse_lammps_log(read_log("two_procs.log"));
  ASSERT_EQ(log.blocks.size(), 2u);
  ASSERT_TRUE(log.blocks[1].complete());
  EXPECT_EQ(log.blocks[1].loop->procs, 2);
  EXPECT_EQ(log.blocks[1].loop->steps, 2000);
  EXPECT_DOUBLE_EQ(log.blocks[1].loop->seconds, 0.101129);
  ASSERT_EQ(log.blocks[1].rows.size(), 5u);
  EXPECT_EQ(log.blocks[1].rows.back()[0], 4000);
}

TEST(LogParser, KilledRunIsTruncated) {
  const ParsedLog log = parse_lammps_log(read_log("killed.log"));
  ASSERT_EQ(log.blocks.size(), 2u);
  expect_create_block(log.blocks[0]);
  const ThermoBlock& shear = log.blocks[1];
  EXPECT_FALSE(shear.complete());
  ASSERT_EQ(shear.rows.size(), 93u);
  EXPECT_EQ(shear.rows.front(), kFirstShearRow);
  EXPECT_EQ(shear.rows.back(), (std::vector<double>{94000, 9.4, 0.027238253, 0.015986521,
                                                    0.026985597, 0.0027893787, 0.014722152,
                                                    -0.0061397314}));
  EXPECT_TRUE(log.truncated);
  EXPECT_FALSE(log.finished);
  EXPECT_FALSE(log.error.has_value());

  const StressSeries series = stress_series_from_log(log);
  ASSERT_EQ(series.samples.size(), 93u);
  EXPECT_EQ(series.samples.back().step, 92000);
}

TEST(LogParser, RowCutWithTooFewValuesIsIgnored) {
  const ParsedLog log = parse_lammps_log(read_log("killed_midline.log"));
  ASSERT_EQ(log.blocks.size(), 2u);
  ASSERT_EQ(log.blocks[1].rows.size(), 92u);
  EXPECT_EQ(log.blocks[1].rows.back()[0], 93000);
  EXPECT_TRUE(log.truncated);
}

TEST(LogParser, RowCutInsideItsLastNumberIsIgnored) {
  // "... 0.014722152 -0.0061397" still has 8 numbers, but without its newline it is partial.
  const ParsedLog log = parse_lammps_log(read_log("killed_midnumber.log"));
  ASSERT_EQ(log.blocks[1].rows.size(), 92u);
  EXPECT_EQ(log.blocks[1].rows.back()[0], 93000);
  EXPECT_TRUE(log.truncated);
}

TEST(LogParser, UnparsableTokenAndWrongCountRowsAreSkipped) {
  const std::string text =
      "LAMMPS (29 Sep 2021 - Update 2)\r\n"
      "Per MPI rank memory allocation (min/avg/max) = 10.02 | 10.02 | 10.02 Mbytes\r\n"
      "Step Time c_str[4]\r\n"
      "WARNING: before the first row\r\n"
      "  0 0 -1.5\r\n"
      "\r\n"
      "  10 0.1 2x\r\n"
      "  20 0.2\r\n"
      "  30 0.3 nan\r\n"
      "  40 0.4 -2.5e-3\r\n"
      "Loop time of 1.5 on 4 procs for 40 steps with 10 atoms\r\n";
  const ParsedLog log = parse_lammps_log(text);
  ASSERT_EQ(log.blocks.size(), 1u);
  const ThermoBlock& block = log.blocks[0];
  ASSERT_EQ(block.rows.size(), 3u);
  EXPECT_EQ(block.rows[0], (std::vector<double>{0, 0, -1.5}));
  EXPECT_TRUE(std::isnan(block.rows[1][2]));  // LAMMPS prints nan when a run blows up
  EXPECT_EQ(block.rows[2], (std::vector<double>{40, 0.4, -2.5e-3}));
  ASSERT_TRUE(block.complete());
  EXPECT_EQ(block.loop->procs, 4);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_EQ(log.warnings[0].rows_before, 0u);
  EXPECT_FALSE(log.warnings[0].block.has_value());  // the header is not confirmed yet
}

TEST(LogParser, NoStressColumnsIsAnError) {
  const ParsedLog log = parse_lammps_log("Step Temp\n0 1\n10 2\n");
  ASSERT_EQ(log.blocks.size(), 1u);
  EXPECT_TRUE(log.truncated);
  try {
    stress_series_from_log(log);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c_str[1]"), std::string::npos) << e.what();
  }
}

TEST(LogParser, EmptyText) {
  const ParsedLog log = parse_lammps_log("");
  EXPECT_TRUE(log.blocks.empty());
  EXPECT_FALSE(log.truncated);
  EXPECT_FALSE(log.finished);
  EXPECT_TRUE(log.version_line.empty());
}

}  // namespace
}  // namespace rheo
