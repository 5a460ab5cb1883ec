// Run-time numerics: chunked shear runs read as one series, unstable series detected, and
// the compression block of dense packings rendered in its fixed form (docs/numerics.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/input_renderer.h"
#include "run/log_parser.h"
#include "run/run_summary.h"
#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

const char* kChunkedLog = R"(LAMMPS (29 Sep 2021 - Update 2)
Step Time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] 
       0            0  1 1 1 -0.5 0 0 
     100          0.1  1 1 1 -0.6 0 0 
     200          0.2  1 1 1 -0.7 0 0 
Loop time of 0.1 on 1 procs for 200 steps with 200 atoms

Step Time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] 
     200          0.2  1 1 1 -0.7 0 0 
     300          0.3  1 1 1 -0.8 0 0 
Loop time of 0.05 on 1 procs for 100 steps with 200 atoms
)";

TEST(NumericsRuntime, ChunksOfOneRunAreJoined) {
  const auto series = stress_series_from_log(parse_lammps_log(kChunkedLog));
  ASSERT_EQ(series.samples.size(), 4u);  // the repeated step-200 row once
  EXPECT_EQ(series.samples.back().step, 300);
  EXPECT_DOUBLE_EQ(series.samples.back().pressure[3], -0.8);
  EXPECT_DOUBLE_EQ(series.samples[2].time, 0.2);
}

TEST(NumericsRuntime, UnrelatedEarlierBlockIsNotJoined) {
  std::string log = kChunkedLog;
  // A second block starting at step 0 (a new run) is not a continuation.
  log += "Step Time c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6] \n"
         "       0            0  1 1 1 -0.5 0 0 \n"
         "     100          0.1  1 1 1 -0.5 0 0 \n"
         "Loop time of 0.1 on 1 procs for 100 steps with 200 atoms\n";
  EXPECT_EQ(stress_series_from_log(parse_lammps_log(log)).samples.size(), 2u);
}

StressSeries series_of(int n, double pxy_even, double pxy_odd) {
  StressSeries s;
  for (int i = 0; i < n; ++i) {
    StressSample x;
    x.step = i;
    x.time = i;
    x.pressure = {1, 1, 1, i % 2 ? pxy_odd : pxy_even, 0, 0};
    s.samples.push_back(x);
  }
  return s;
}

TEST(NumericsRuntime, InstabilityDetected) {
  LammpsSettings s;
  s.shear_rate = 0.01;
  s.timestep = 1e-3;
  s.stability_timestep = 5e-4;
  EXPECT_FALSE(instability_reason(series_of(100, -0.5, -0.4), s));
  // Shear stress -P_xy changing sign in half the samples.
  const auto flip = instability_reason(series_of(100, -0.5, 0.4), s);
  ASSERT_TRUE(flip);
  EXPECT_NE(flip->find("numerically unstable"), std::string::npos) << *flip;
  EXPECT_NE(flip->find("negative in 50 %"), std::string::npos) << *flip;
  auto nan = series_of(100, -0.5, -0.4);
  nan.samples[50].pressure[0] = NAN;
  ASSERT_TRUE(instability_reason(nan, s));
  auto huge = series_of(100, -0.5, -0.4);
  huge.samples[10].pressure[2] = 1e6;  // above k_n / a^2 = 1e4
  ASSERT_TRUE(instability_reason(huge, s));
}

TEST(NumericsRuntime, CompressionBlockRendersOnlyForDensePackings) {
  DimensionlessPoint p;
  p.a_over_L = 0.068;
  p.stiffness_number = 1e-4;
  p.stokes_number = 0.05;
  p.mu = 0.1;
  p.phi = 0.64;
  p.strain = 1;
  auto values = template_values(map_to_lammps(p), p);
  const std::string block = values.at("compress_commands");
  EXPECT_NE(block.find("fix 3 all deform 1 x final 0 "), std::string::npos) << block;
  EXPECT_NO_THROW(render_template("{{compress_commands}}\n", values));
  p.phi = 0.5;
  EXPECT_EQ(template_values(map_to_lammps(p), p).at("compress_commands"), "");
  // Anything else in that placeholder is refused.
  EXPECT_THROW(render_template("{{compress_commands}}", {{"compress_commands", "shell ls"}}),
               std::runtime_error);
}

}  // namespace
}  // namespace rheo
