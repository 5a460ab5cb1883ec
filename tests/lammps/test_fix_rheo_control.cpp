// fix rheo/control inside real LAMMPS instances: at a constant rate it is fix deform xy
// erate ... remap v; under stress control the rate follows the law from the measured
// stress; a pressure target moves L_y; restarts continue the controller; soft stops;
// refusals (run as `rheo-campaign lmp` subprocesses, since any LAMMPS error ends the
// process).
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "atom.h"
#include "compute.h"
#include "domain.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "lammps/control_law.h"
#include "lammps/register_styles.h"
#include "lammps_box_state.h"
#include "lammps_test_instance.h"
#include "modify.h"
#include "update.h"

namespace {
using LAMMPS_NS::LAMMPS;
constexpr double kPi = 3.14159265358979323846;
using rheo::test::Lmp;
using rheo::test::run_lmp;


std::string temp_path(const std::string& name) { return rheo::test::temp_path("control", name); }

// A relaxed bidisperse packing (radii 1.4 and 1, 50 + 50, phi = 0.45) in a box already
// tilted to xy = 0.457 L_x, so that shearing at 0.5 for 0.2 time units flips the tilt.
const std::string& packing_file() {
  static std::string path;
  if (!path.empty()) return path;
  path = temp_path("packing.data");
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(12.03, 5.5, 50, 2000));
  l.cmd("write_data " + path);
  return path;
}

// The seed's settings and pair lines (templates/in.run), the pair stress compute.
const std::vector<std::string> kScene = {
    "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
    "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
    "pair_coeff * * lubricate/bmpoly", "compute str all pressure NULL pair",
    "thermo_style custom step c_str[2] c_str[4]", "thermo 100", "timestep 0.0001",
    "fix 1 all nve/sphere"};

void start_scene(Lmp& l) {
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "read_data " + packing_file()});
  l.cmds(kScene);
}

// Everything a box fix can change (lammps_box_state.h).
using State = rheo::test::BoxState;
State state_of(LAMMPS* lmp) { return rheo::test::box_state_of(lmp); }
using rheo::test::max_relative_difference;

TEST(FixRheoControl, ConstantRateIsFixDeformBitForBit) {
  // 2000 steps at rate 0.5 from xy = 0.457 L_x: strain 0.1, so the tilt passes 0.5 L_x
  // and flips (checked). fix rheo/control's box follows fix deform's formula and order
  // of operations, so the runs are the same bit for bit: box, h_rate, h_ratelo,
  // positions, velocities, spins compared with ==.
  State runs[2];
  double last_xy[2];
  const std::vector<std::string> fixes = {
      "fix 2 all deform 1 xy erate 0.5 remap v",
      "fix 2 all rheo/control every 10 stress_compute str rate 0.5"};
  for (int k = 0; k < 2; k++) {
    Lmp l;
    start_scene(l);
    l.cmd(fixes[k]);
    l.cmd("run 2000");
    runs[k] = state_of(l.lmp);
    last_xy[k] = l.lmp->domain->xy;
    ASSERT_EQ(l.lmp->update->ntimestep, 2000);
  }
  EXPECT_LT(last_xy[0], 0.0) << "the tilt did not flip";
  ASSERT_EQ(runs[1].atoms.size(), 100u);
  EXPECT_EQ(runs[0].box, runs[1].box);
  EXPECT_EQ(runs[0].atoms, runs[1].atoms) << "largest relative difference "
                                          << max_relative_difference(runs[0], runs[1]);
  // h_rate[5] = 0.5 L_y, to the rounding of fix deform's (stop - start) / delt: one
  // rounding of the tilt (|xy| <= L_x) over delt = 0.2, 1e-15 * 12 / 0.2 < 1e-13.
  EXPECT_NEAR(runs[1].box[9 + 5], 0.5 * 12.03, 1e-13);
}

TEST(FixRheoControl, StressControlUpdatesTheRateByTheLaw) {
  // Runs of 10 steps, each ending on a control step (every 10): the rate after each
  // equals the law applied to the rate before and the P_xy that the compute measured at
  // that step, written out here: exp(ln r + clamp((dt_c/T)(1 - sigma/S), -0.05, 0.05)),
  // with sigma = -P_xy. The same operations in the same order: equal to 1e-15 relative.
  Lmp l;
  start_scene(l);
  const double S = 0.5, T = 0.005, dt_c = 10 * 1e-4;
  l.cmd("fix 2 all rheo/control every 10 stress_compute str stress 0.5 0.5 0.005 20 1e-4");
  l.cmd("thermo 10");
  auto* fix = l.fix("2");
  auto* str = l.compute("str");
  double rate = fix->compute_vector(0);
  double strain = 0;
  int changed = 0, clamped = 0;
  for (int k = 0; k < 20; k++) {
    l.cmd("run 10");
    const double sigma = -str->vector[3];
    const double step = std::clamp(dt_c / T * (1 - sigma / S), -0.05, 0.05);
    const double expected = std::exp(std::log(rate) + step);
    strain += 10 * 1e-4 * rate;
    EXPECT_NEAR(fix->compute_vector(0), expected, 1e-15 * expected) << "update " << k;
    EXPECT_NEAR(fix->compute_vector(4), strain, 1e-12 * strain);
    // The tilt rate is the rate times L_y, to the rounding of fix deform's (stop -
    // start) / delt: a rounding of the tilt (|xy| <= L_x = 12) over delt = dt_c,
    // 2e-16 * 12 / 1e-3 = 2.4e-12.
    EXPECT_NEAR(l.lmp->domain->h_rate[5], expected * l.lmp->domain->yprd, 2.4e-12);
    if (fix->compute_vector(0) != rate) changed++;
    if (std::abs(step) == 0.05) clamped++;
    rate = fix->compute_vector(0);
  }
  EXPECT_EQ(changed, 20);
  EXPECT_GT(clamped, 0);    // the noisy contact stress hits the clamp at times
  EXPECT_EQ(fix->compute_vector(3), 0.0);
}

TEST(FixRheoControl, PressureTargetMovesTheGradientExtent) {
  // Target far above the packing's P_yy (O(1-10)): the box compresses in y at -Emax,
  // symmetric about its centre; far below: it dilates at +Emax. phi is the particle
  // volume over the box volume (1e-14 relative: sums of 100 cubes).
  for (const double target : {1e3, 1e-3}) {
    Lmp l;
    start_scene(l);
    const double ylo = l.lmp->domain->boxlo[1], yhi = l.lmp->domain->boxhi[1];
    l.cmd("fix 2 all rheo/control every 10 stress_compute str rate 0.5 pressure " +
          std::to_string(target) + " 0.01 0.5 0.7");
    l.cmd("run 200");
    auto* d = l.lmp->domain;
    auto* fix = l.fix("2");
    const double eps = fix->compute_vector(1);
    if (target > 1) {
      EXPECT_EQ(eps, -0.5);
      EXPECT_LT(d->yprd, yhi - ylo);
    } else {
      EXPECT_EQ(eps, 0.5);
      EXPECT_GT(d->yprd, yhi - ylo);
    }
    // L_y = L_y0 exp(eps t) after the first update (step 10) at the clamp: 1e-12.
    EXPECT_NEAR(d->yprd, (yhi - ylo) * std::exp(eps * 190 * 1e-4), 1e-12 * d->yprd);
    EXPECT_NEAR(0.5 * (d->boxlo[1] + d->boxhi[1]), 0.5 * (ylo + yhi), 1e-12);
    // The dilation is an affine remap of the positions, no flow (docs/control.md).
    EXPECT_EQ(d->h_rate[1], 0.0);
    EXPECT_EQ(d->h_ratelo[1], 0.0);
    EXPECT_NEAR(d->h_rate[5], 0.5 * d->yprd, 1e-12);
    double volume = 0;
    for (int i = 0; i < l.lmp->atom->nlocal; i++)
      volume += 4.0 / 3.0 * kPi * std::pow(l.lmp->atom->radius[i], 3);
    const double phi = volume / (d->xprd * d->yprd * d->zprd);
    EXPECT_NEAR(fix->compute_vector(2), phi, 1e-14 * phi);
    EXPECT_EQ(fix->compute_vector(3), 0.0);
  }
}

TEST(FixRheoControl, DilationRemapsThePositionsAffinely) {
  // With every force zeroed and the particles at rest, only the fix moves them: each keeps
  // its fraction of L_y (to round-off, 1e-12) while L_y changes, and no velocity appears
  // (the dilation is no flow: a flow made the drag and lubrication answer each change of
  // eps at once, and the controller read its own action; docs/control.md).
  for (const double target : {1e3, 1e-3}) {
    Lmp l;
    start_scene(l);
    l.cmds({"velocity all set 0 0 0", "fix zero all setforce 0 0 0"});
    auto* d = l.lmp->domain;
    std::map<int, double> fraction;
    for (int i = 0; i < l.lmp->atom->nlocal; i++)
      fraction[l.lmp->atom->tag[i]] = (l.lmp->atom->x[i][1] - d->boxlo[1]) / d->yprd;
    const double ly0 = d->yprd;
    l.cmd("fix 2 all rheo/control every 10 stress_compute str rate 0.5 pressure " +
          std::to_string(target) + " 0.01 0.5 0.7");
    l.cmd("run 200");
    ASSERT_NE(d->yprd, ly0);
    double worst = 0, speed = 0;
    for (int i = 0; i < l.lmp->atom->nlocal; i++) {
      const double f = (l.lmp->atom->x[i][1] - d->boxlo[1]) / d->yprd;
      double expected = fraction[l.lmp->atom->tag[i]];
      expected -= std::floor(expected);  // an atom may have been wrapped through y
      worst = std::max(worst, std::abs(f - expected));
      speed = std::max(speed, std::abs(l.lmp->atom->v[i][1]));
    }
    EXPECT_LT(worst, 1e-12) << "target " << target;
    EXPECT_EQ(speed, 0.0);
  }
}

// Stress control with a pressure target, for the restart test: time constants that keep
// the laws mostly off their clamps (sigma_xy ~ 1-2, P_yy ~ 3-7 here), so the state
// carries the stress history. The pressure's T = 50 keeps K dt_c / T ~ 0.1 with this
// packing's stiffness K = -d ln P_yy / d ln L_y ~ 5e3 (T = 1 oscillates at the clamps).
const std::string kControlledFix =
    "fix 2 all rheo/control every 10 stress_compute str stress 1.5 0.5 0.05 20 1e-4 "
    "pressure 5 50 0.5 0.7";

// Restarted atoms come in another order than the ones sorted at step 0 and their lists
// are built at once: no sorting and lists rebuilt every step give both runs the same
// order of summation.
const std::vector<std::string> kSameArithmetic = {"atom_modify sort 0 0",
                                                  "neigh_modify every 1 delay 0 check no"};

TEST(FixRheoControl, RestartContinuesTheController) {
  // A: 500 steps, then 500 more in the same instance. B: 500 steps, write_restart, a new
  // instance reads it, the same fix line, 500 steps. The split is on a control step,
  // where both start a new box segment. (A is split too: LAMMPS's setup at a run's start
  // changes the trajectory at round-off, which 500 steps of this packing amplify to
  // 1e-6 relative, with fix deform as well; the restart is to be tested, not that.)
  // Rate, strain rate, strain, box and atoms equal to 1e-10 relative: round-off grown
  // over 500 steps (5e-13 measured); a rate, strain rate or contact history not carried
  // over would change the trajectory at the size of that state's effect, far above it.
  State a, b;
  std::array<double, 5> out_a, out_b;
  {
    Lmp l;
    start_scene(l);
    l.cmds(kSameArithmetic);
    l.cmds({kControlledFix, "run 500", "run 500"});
    a = state_of(l.lmp);
    for (int k = 0; k < 5; k++) out_a[k] = l.fix("2")->compute_vector(k);
  }
  const std::string restart = temp_path("control.restart");
  {
    Lmp l;
    start_scene(l);
    l.cmds(kSameArithmetic);
    l.cmds({kControlledFix, "run 500"});
    ASSERT_LE(std::abs(l.lmp->domain->xy / l.lmp->domain->xprd), 0.5);
    l.cmd("write_restart " + restart);
  }
  {
    Lmp l;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "read_restart " + restart});
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmds({kControlledFix, "run 500"});
    b = state_of(l.lmp);
    for (int k = 0; k < 5; k++) out_b[k] = l.fix("2")->compute_vector(k);
  }
  std::remove(restart.c_str());
  EXPECT_GT(out_a[4], 0.0);
  EXPECT_NE(out_a[1], 0.0);
  EXPECT_LT(std::abs(out_a[1]), 0.5);    // off the clamp
  for (int k = 0; k < 5; k++)
    EXPECT_NEAR(out_b[k], out_a[k], 1e-10 * std::max(1.0, std::abs(out_a[k])))
        << "f_2[" << k + 1 << "]";
  EXPECT_LT(max_relative_difference(a, b), 1e-10);
}

TEST(FixRheoControl, UnreachableStressEndsTheRunWithStatus2) {
  // Target 1e4, far above the stress at the cap Rmax = 1: the rate climbs 5 % per update
  // from 0.5 to 1 (14 updates), then sits there 10 T = 0.01 (10 updates): the run ends
  // softly at step 230 of 2000 with status 2. A further run does nothing (LAMMPS's run
  // returns at once once the timer has timed out, as after fix halt).
  Lmp l;
  start_scene(l);
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str stress 1e4 0.5 0.001 1 1e-3",
          "run 2000"});
  auto* fix = l.fix("2");
  EXPECT_EQ(fix->compute_vector(3), 2.0);
  EXPECT_EQ(fix->compute_vector(0), 1.0);
  EXPECT_EQ(l.lmp->update->ntimestep, 230);
  const auto stopped = l.lmp->update->ntimestep;
  l.cmd("run 100");
  EXPECT_EQ(l.lmp->update->ntimestep, stopped);
}

TEST(FixRheoControl, StressBelowTheStressAtRarrestEndsArrested) {
  // Lubrication alone (no contacts, whose residual stress changes sign in this unjammed
  // packing): sigma_xy = eta eta_r rate > 0, so a target of 1e-6 lies below the stress at
  // any rate above Rarrest (eta_r > 1). The rate falls 5 % per update from 0.01 to below
  // 0.005 (14 updates): status 1 at step 140.
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "read_data " + packing_file(), "velocity all set 0 0 0",
          "pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0", "pair_coeff * *",
          "compute str all pressure NULL pair", "timestep 0.0001", "fix 1 all nve/sphere"});
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str stress 1e-6 0.01 0.001 1 0.005",
          "run 2000"});
  auto* fix = l.fix("2");
  EXPECT_EQ(fix->compute_vector(3), 1.0);
  EXPECT_LT(fix->compute_vector(0), 0.005);
  EXPECT_EQ(l.lmp->update->ntimestep, 140);
}

TEST(FixRheoControl, CompressionPastPhiMaxEndsWithStatus3) {
  // A pressure target far above P_yy compresses at Emax = 0.5 from phi = 0.4504 towards
  // phi_max = 0.452: ln(0.452 / 0.4504) / 0.5 = 7e-3 time units, 70 steps. The update
  // that would pass phi_max within its interval is refused (eps = 0) and ends the run
  // with status 3, phi still below phi_max.
  Lmp l;
  start_scene(l);
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str rate 0.5 pressure 1e3 0.01 0.5 "
          "0.452",
          "run 2000"});
  auto* fix = l.fix("2");
  EXPECT_EQ(fix->compute_vector(3), 3.0);
  EXPECT_EQ(fix->compute_vector(1), 0.0);
  EXPECT_LE(fix->compute_vector(2), 0.452);
  EXPECT_GT(fix->compute_vector(2), 0.451);
  EXPECT_GE(l.lmp->update->ntimestep, 60);
  EXPECT_LE(l.lmp->update->ntimestep, 80);
  EXPECT_EQ(l.lmp->domain->h_rate[1], 0.0);
}

// ---- refusals: a LAMMPS error ends the process, so they run as subprocesses ----------


std::string scene(const std::string& region, const std::string& fix_args) {
  return "atom_style sphere\ncomm_modify vel yes\nboundary p p p\n" + region +
         "\ncreate_box 1 reg\ncreate_atoms 1 single 5 5 5\nset type 1 diameter 2\n"
         "pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0\npair_coeff * *\n"
         "compute str all pressure NULL pair\nfix 1 all nve/sphere\n"
         "fix 2 all rheo/control every 10 stress_compute str " + fix_args + "\nrun 20\n";
}
const std::string kPrism = "region reg prism 0 10 0 10 0 10 0 0 0 units box";

TEST(FixRheoControlRefusals, BinaryRunsTheScene) {
  std::string out;
  EXPECT_EQ(run_lmp(scene(kPrism, "stress 1 0.1 0.01 1 1e-3 pressure 1 0.01 0.1 0.6"), &out), 0)
      << out;
}

TEST(FixRheoControlRefusals, BadArgumentsAreRefusedByName) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"rate 0", "rate R must be positive, got '0'"},
      {"rate -1", "rate R must be positive, got '-1'"},
      {"rate", "rate expects R"},
      {"stress 0 0.1 0.01 1 1e-3", "stress S must be positive, got '0'"},
      {"stress 1 0.1 -0.01 1 1e-3", "stress T must be positive, got '-0.01'"},
      {"stress 1 0.1 0.01 1", "stress expects S R0 T Rmax Rarrest"},
      {"stress 1 0.1 0.01 x 1e-3", "stress Rmax must be a number, got 'x'"},
      {"rate 1 stress 1 0.1 0.01 1 1e-3", "rate and stress given twice or both"},
      {"pressure 1 0.01 0.1 0.6", "one of rate or stress is required"},
      {"rate 1 pressure 0 0.01 0.1 0.6", "pressure P must be positive, got '0'"},
      {"rate 1 pressure 1 0.01 0.1", "pressure expects P T Emax phi_max"},
      {"rate 1 pressure 1 0.01 0.1 1.2", "pressure phi_max must lie in (0.05, 1)"},
      {"rate 1 shear 2", "unknown keyword 'shear'"},
  };
  for (const auto& [args, message] : cases) {
    std::string out;
    EXPECT_NE(run_lmp(scene(kPrism, args), &out), 0) << args;
    EXPECT_NE(out.find("ERROR: Illegal fix rheo/control command: " + message), std::string::npos)
        << args << "\n" << out;
  }
}

TEST(FixRheoControlRefusals, OrthogonalBoxIsRefused) {
  std::string out;
  EXPECT_NE(run_lmp(scene("region reg block 0 10 0 10 0 10 units box", "rate 1"), &out), 0);
  EXPECT_NE(out.find("ERROR: Illegal fix rheo/control command: requires a triclinic box"),
            std::string::npos) << out;
}

TEST(FixRheoControlRefusals, FixDeformAlongsideIsRefused) {
  std::string out;
  const std::string input = scene(kPrism, "rate 1");
  const std::string with_deform =
      input.substr(0, input.find("run 20")) + "fix 3 all deform 1 xz erate 0.1 remap v\nrun 20\n";
  EXPECT_NE(run_lmp(with_deform, &out), 0);
  EXPECT_NE(out.find("ERROR: Fix rheo/control cannot be used with fix deform"),
            std::string::npos) << out;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::remove(temp_path("packing.data").c_str());
  MPI_Finalize();
  return result;
}
