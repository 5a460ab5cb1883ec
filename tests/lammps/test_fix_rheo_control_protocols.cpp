// fix rheo/control's time-dependent protocols in real LAMMPS instances (docs/control.md,
// "Oscillatory shear" and "Step programs"): `oscillate G0 W` follows its closed form
// through flips and is fix deform's wiggle over a run from t0; its phase survives a
// restart; `steps` reverses a rate at the path strain asked, changes a stress target,
// and keeps its place through a restart; refusals (as `rheo-campaign lmp` subprocesses).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "domain.h"
#include "fix.h"
#include "lammps.h"
#include "lammps_box_state.h"
#include "lammps_test_instance.h"
#include "update.h"

namespace {
constexpr double kPi = 3.14159265358979323846;
using rheo::test::BoxState;
using rheo::test::box_state_of;
using rheo::test::Lmp;
using rheo::test::max_relative_difference;
using rheo::test::run_lmp;

std::string temp_path(const std::string& name) { return rheo::test::temp_path("protocols", name); }

// %.17g: a double that LAMMPS reads back as the same double.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// The packing of test_fix_rheo_control.cpp: 50 + 50 spheres of radii 1.4 and 1, phi =
// 0.45, L = 12.03, tilted to xy = 5.5 = 0.457 L_x.
const std::string& packing_file() {
  static std::string path;
  if (!path.empty()) return path;
  path = temp_path("packing.data");
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(12.03, 5.5, 50, 2000));
  l.cmd("write_data " + path);
  return path;
}

void read_packing(Lmp& l) {
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "read_data " + packing_file()});
}

// The seed's pair lines (templates/in.run) and the pair stress compute.
const std::vector<std::string> kScene = {
    "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
    "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
    "pair_coeff * * lubricate/bmpoly", "compute str all pressure NULL pair", "thermo 1000",
    "timestep 0.0001", "fix 1 all nve/sphere"};

// As in test_fix_rheo_control.cpp's restart test: the same order of summation in a run
// continued and a run restarted.
const std::vector<std::string> kSameArithmetic = {"atom_modify sort 0 0",
                                                  "neigh_modify every 1 delay 0 check no"};

// The tilt's difference from `expected` modulo L_x (a flip changes the tilt by L_x).
double tilt_difference(double xy, double expected, double lx) {
  const double d = xy - expected;
  return d - lx * std::round(d / lx);
}

TEST(FixRheoControlOscillate, FollowsTheClosedFormThroughFlipsBothWays) {
  // Atoms at rest without forces (pair zero): only the box moves. G0 = 10, W = pi
  // (period 2 = 2000 steps of 1e-3), 3000 steps: the tilt sweeps 10 L_y up, down and up
  // again (strain path 60, L_x = L_y), 30 flips each way. At every step (t0 = 0):
  //   xy = xy(t0) + G0 L_y sin(W t) modulo L_x, h_rate[5] = G0 W L_y cos(W t),
  //   f[1] = G0 W cos(W t), f[5] = G0 sin(W t),
  // to 1e-12 of the amplitude (G0 L_y = 120, G0 W L_y = 378): the closed form's rounding
  // (1e-16 of 120) plus one rounding per flip; an accumulated tilt would drift by far
  // more over 3000 steps. f[7] is the total variation of the sampled strain: 6 G0 = 60
  // exactly, less O(G0 (W dt)^2) at each of the 3 turning points (< 1e-4).
  Lmp l;
  read_packing(l);
  l.cmds({"velocity all set 0 0 0", "pair_style zero 3.0", "pair_coeff * *",
          "compute str all pressure NULL pair", "timestep 0.001", "fix 1 all nve/sphere"});
  auto* d = l.lmp->domain;
  const double G0 = 10, W = kPi, dt = 0.001, ly = d->yprd, lx = d->xprd, xy0 = d->xy;
  l.cmd("fix 2 all rheo/control every 10 stress_compute str oscillate 10 " + exact(W));
  auto* fix = l.fix("2");
  int flips_down = 0, flips_up = 0;
  double worst_tilt = 0, worst_rate = 0, worst_out = 0, previous = d->xy;
  for (int step = 1; step <= 3000; step++) {
    l.cmd("run 1 pre no post no");
    ASSERT_EQ(l.lmp->update->ntimestep, step);
    // t: LAMMPS's clock (thermo's time), which sums each run's length in dt: 3000 runs
    // round it by up to 1e-12 from step dt.
    const auto* u = l.lmp->update;
    const double t = u->atime + (u->ntimestep - u->atimestep) * u->dt;
    EXPECT_NEAR(t, step * dt, 1e-11);
    worst_tilt = std::max(worst_tilt,
                          std::abs(tilt_difference(d->xy, xy0 + G0 * ly * std::sin(W * t), lx)));
    worst_rate = std::max(worst_rate, std::abs(d->h_rate[5] - G0 * W * ly * std::cos(W * t)));
    worst_out = std::max({worst_out, std::abs(fix->compute_vector(0) - G0 * W * std::cos(W * t)),
                          std::abs(fix->compute_vector(4) - G0 * std::sin(W * t))});
    EXPECT_LE(std::abs(d->xy), 0.5 * lx + G0 * W * ly * dt) << "step " << step;
    if (d->xy - previous < -0.5 * lx) flips_down++;
    if (d->xy - previous > 0.5 * lx) flips_up++;
    previous = d->xy;
  }
  EXPECT_LT(worst_tilt, 1e-12 * G0 * ly);
  EXPECT_LT(worst_rate, 1e-12 * G0 * W * ly);
  EXPECT_LT(worst_out, 1e-12 * G0 * W);
  EXPECT_GE(flips_down, 29);
  EXPECT_GE(flips_up, 29);
  EXPECT_EQ(d->h_rate[1], 0.0);
  EXPECT_EQ(d->h_ratelo[1], 0.0);
  EXPECT_EQ(fix->compute_vector(5), 0.0);
  EXPECT_NEAR(fix->compute_vector(6), 6 * G0, 1e-4);
  EXPECT_LE(fix->compute_vector(6), 6 * G0);
  std::printf("oscillate: %d + %d flips, worst tilt %.2e, h_rate %.2e, outputs %.2e\n",
              flips_down, flips_up, worst_tilt, worst_rate, worst_out);
}

TEST(FixRheoControlOscillate, IsFixDeformWiggleOverOneRunFromT0) {
  // fix deform xy wiggle A Tp, A = G0 L_y, Tp = 2 pi / W, over one run that starts at
  // t0: the same formula (fix deform computes sin(2 pi t / Tp), ours sin(W t): the same
  // to rounding). G0 = 0.02, W = 2 pi / 0.25, 2000 steps: the tilt stays within
  // 5.5 +- 0.24 < L_x / 2 (no flip). fix deform's init leaves h_rate[5] = 0 for the
  // first step (it cannot set a rate that varies), ours has the rate at t0, so the pair
  // forces are velocity-independent here (contacts without damping or friction, no
  // lubrication; with it the runs differ by 4e-3 after 2000 steps): the runs differ then
  // only by the rounding of the phase. Box, h_rate, positions, velocities, spins agree
  // to 1e-9 relative (round-off grown over 2000 steps; 0 measured).
  const double G0 = 0.02, period = 0.25, W = 2 * kPi / period;
  BoxState runs[2];
  for (int k = 0; k < 2; k++) {
    Lmp l;
    read_packing(l);
    l.cmds({"pair_style granular",
            "pair_coeff * * hooke 10000 0 tangential linear_nohistory 0 0",
            "compute str all pressure NULL pair", "timestep 0.0001", "fix 1 all nve/sphere"});
    const double ly = l.lmp->domain->yprd;
    l.cmd(k == 0 ? "fix 2 all deform 1 xy wiggle " + exact(G0 * ly) + " " + exact(period) +
                       " remap v units box"
                 : "fix 2 all rheo/control every 10 stress_compute str oscillate " +
                       exact(G0) + " " + exact(W));
    l.cmd("run 2000");
    runs[k] = box_state_of(l.lmp);
    ASSERT_EQ(l.lmp->update->ntimestep, 2000);
    if (k == 1) {
      const double t = 2000 * 1e-4;
      EXPECT_NEAR(l.fix("2")->compute_vector(4), G0 * std::sin(W * t), 1e-15);
    }
  }
  EXPECT_LT(5.5 + G0 * 12.03, 0.5 * 12.03);    // no flip
  const double difference = max_relative_difference(runs[0], runs[1]);
  std::printf("oscillate vs fix deform wiggle: largest relative difference %.2e\n", difference);
  EXPECT_LT(difference, 1e-9);
}

TEST(FixRheoControlOscillate, RestartMidCycleKeepsThePhase) {
  // G0 = 0.03, W = 2 pi / 0.15 (1500 steps a period). A: 1000 steps and 1000 more in one
  // instance; B: 1000 steps, write_restart at phase 4.19 (mid-cycle), a new instance
  // reads it, the same fix line, 1000 steps. (A is split too, as in
  // test_fix_rheo_control.cpp: LAMMPS's setup at a run's start changes the trajectory at
  // round-off, which the packing amplifies.) The tilt, box and atoms equal to 1e-10
  // relative and f[5] = G0 sin(W t) with t from the first definition (1e-15): a phase
  // restarted at the second definition (fix deform's wiggle restarts it at every run)
  // would give G0 sin(W (t - 0.1)), 0.05 away.
  const double G0 = 0.03, W = 2 * kPi / 0.15;
  const std::string fix = "fix 2 all rheo/control every 10 stress_compute str oscillate " +
                          exact(G0) + " " + exact(W);
  BoxState a, b;
  double out_a[7], out_b[7];
  {
    Lmp l;
    read_packing(l);
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmds({fix, "run 1000", "run 1000"});
    a = box_state_of(l.lmp);
    for (int k = 0; k < 7; k++) out_a[k] = l.fix("2")->compute_vector(k);
  }
  const std::string restart = temp_path("oscillate.restart");
  {
    Lmp l;
    read_packing(l);
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmds({fix, "run 1000"});
    EXPECT_LT(std::sin(W * 0.1), -0.5);
    // noinit: see src/run/point_stages.cpp (contact springs across a boundary).
    l.cmd("write_restart " + restart + " noinit");
  }
  {
    Lmp l;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "read_restart " + restart});
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmds({fix, "run 1000"});
    b = box_state_of(l.lmp);
    for (int k = 0; k < 7; k++) out_b[k] = l.fix("2")->compute_vector(k);
  }
  std::remove(restart.c_str());
  EXPECT_NEAR(out_b[4], G0 * std::sin(W * 0.2), 1e-15);
  EXPECT_NEAR(out_b[0], G0 * W * std::cos(W * 0.2), 1e-13);
  for (int k = 0; k < 7; k++)
    EXPECT_NEAR(out_b[k], out_a[k], 1e-10 * std::max(1.0, std::abs(out_a[k])))
        << "f_2[" << k + 1 << "]";
  EXPECT_NEAR(a.box[6], b.box[6], 1e-10 * 12.03);    // the tilt
  EXPECT_LT(max_relative_difference(a, b), 1e-10);
  std::printf("oscillate restart: largest relative difference %.2e\n",
              max_relative_difference(a, b));
}

TEST(FixRheoControlSteps, RateReversalSwitchesAtTheStrainAsked) {
  // rate 0.5 steps 2 1 0.05 -1 0.1: strain 5e-5 a step, so segment 0 ends at the first
  // step s at which the path strain reaches 0.05 (s = 1000 or 1001 as the sum rounds):
  // f[7] >= 0.05 there and below it a step earlier; then the rate is -0.5 and f[5]
  // falls. At step 2s the shear has come back: f[5] = 0 (1e-12) and the tilt is the
  // start's again modulo L_x (1e-10), after flipping at the top (xy 5.5 + 0.6 > L_x / 2)
  // and back.
  Lmp l;
  read_packing(l);
  l.cmds(kScene);
  auto* d = l.lmp->domain;
  const double xy0 = d->xy, lx = d->xprd;
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str rate 0.5 steps 2 1 0.05 -1 0.1",
          "run 990"});
  auto* fix = l.fix("2");
  EXPECT_EQ(fix->compute_vector(5), 0.0);
  double previous_path = fix->compute_vector(6);
  long long switch_step = -1;
  double max_strain = 0;
  while (switch_step < 0 && l.lmp->update->ntimestep < 1020) {
    l.cmd("run 1");
    max_strain = std::max(max_strain, fix->compute_vector(4));
    if (fix->compute_vector(5) == 1.0) {
      switch_step = l.lmp->update->ntimestep;
      EXPECT_GE(fix->compute_vector(6), 0.05);
      EXPECT_LT(previous_path, 0.05);
      EXPECT_LT(fix->compute_vector(6) - 0.05, 0.5 * 1e-4 * (1 + 1e-12));
      EXPECT_EQ(fix->compute_vector(0), -0.5);
      EXPECT_LT(d->xy, 0.0) << "the tilt did not flip on the way up";
    } else {
      EXPECT_EQ(fix->compute_vector(0), 0.5);
    }
    previous_path = fix->compute_vector(6);
  }
  ASSERT_GT(switch_step, 0) << "no switch by step 1020";
  const double peak = fix->compute_vector(4);
  EXPECT_EQ(peak, fix->compute_vector(6));    // all path so far was forward
  l.cmd("run " + std::to_string(switch_step));
  EXPECT_NEAR(fix->compute_vector(4), 0.0, 1e-12);
  EXPECT_NEAR(fix->compute_vector(6), 2 * peak, 1e-12);
  EXPECT_NEAR(tilt_difference(d->xy, xy0, lx), 0.0, 1e-10);
  EXPECT_GT(d->xy, 0.0) << "the tilt did not flip back";
  EXPECT_NEAR(d->h_rate[5], -0.5 * d->yprd, 1e-12);
  EXPECT_EQ(fix->compute_vector(5), 1.0);
}

TEST(FixRheoControlSteps, OneSegmentIsTheRateRunBitForBit) {
  // `steps 1 1 g` holds 1 x R for ever: the run is the plain rate run's, compared with ==
  // (box, rates, positions, velocities, spins), over 1000 steps past g = 0.01.
  BoxState runs[2];
  const std::vector<std::string> fixes = {
      "fix 2 all rheo/control every 10 stress_compute str rate 0.5",
      "fix 2 all rheo/control every 10 stress_compute str rate 0.5 steps 1 1 0.01"};
  for (int k = 0; k < 2; k++) {
    Lmp l;
    read_packing(l);
    l.cmds(kScene);
    l.cmds({fixes[k], "run 1000"});
    runs[k] = box_state_of(l.lmp);
    EXPECT_EQ(l.fix("2")->compute_vector(5), 0.0);
    EXPECT_NEAR(l.fix("2")->compute_vector(6), 0.05, 1e-12);
  }
  EXPECT_EQ(runs[0].box, runs[1].box);
  EXPECT_EQ(runs[0].atoms, runs[1].atoms) << max_relative_difference(runs[0], runs[1]);
}

TEST(FixRheoControlSteps, StressTargetChangesAtTheSwitch) {
  // stress 0.5 ... steps 2 1 0.02 10 1: the target is 0.5 until the path strain reaches
  // 0.02, then 5. Runs of 10 steps end on control steps: the rate after each equals the
  // law (test_fix_rheo_control.cpp's StressControlUpdatesTheRateByTheLaw) applied with
  // the target of the segment at that step (the switch precedes an update at the same
  // step), to 1e-15; updates at which the other target would have given another rate
  // (off the clamp) are counted, so the check tells the targets apart on both sides. The
  // segment is 1 exactly when f[7] has reached 0.02. After the switch the rate carries
  // on from its value and climbs (the stress at rate ~0.4 is far below 5), and the
  // stress it reads moves towards the new target: over the last 20 updates its mean is
  // more than twice that of the 20 before the switch, and within 30 % of 5.
  Lmp l;
  read_packing(l);
  l.cmds(kScene);
  const double S = 0.5, T = 0.005, dt_c = 10 * 1e-4;
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str stress 0.5 0.5 0.005 20 1e-4 "
          "steps 2 1 0.02 10 1",
          "thermo 10"});
  auto* fix = l.fix("2");
  auto* str = l.compute("str");
  auto law = [&](double rate, double sigma, double target) {
    return std::exp(std::log(rate) +
                    std::clamp(dt_c / T * (1 - sigma / target), -0.05, 0.05));
  };
  double rate = fix->compute_vector(0), rate_at_switch = 0;
  int updates_after = 0, told_apart[2] = {0, 0};
  std::vector<double> stress[2];
  for (int k = 0; k < 120; k++) {
    l.cmd("run 10");
    const int segment = static_cast<int>(fix->compute_vector(5));
    EXPECT_EQ(segment == 1, fix->compute_vector(6) >= 0.02) << "update " << k;
    const double sigma = -str->vector[3];
    const double expected = law(rate, sigma, (segment == 0 ? 1.0 : 10.0) * S);
    const double other = law(rate, sigma, (segment == 0 ? 10.0 : 1.0) * S);
    EXPECT_NEAR(fix->compute_vector(0), expected, 1e-15 * expected) << "update " << k;
    if (std::abs(other - expected) > 1e-12 * expected) told_apart[segment]++;
    stress[segment].push_back(sigma);
    if (segment == 1) {
      if (rate_at_switch == 0) rate_at_switch = rate;
      updates_after++;
    }
    rate = fix->compute_vector(0);
  }
  ASSERT_GT(updates_after, 10) << "the switch came too late";
  EXPECT_LT(updates_after, 110) << "the switch came too early";
  EXPECT_GT(told_apart[0], 0);
  EXPECT_GT(told_apart[1], 0);
  EXPECT_GT(rate, 2 * rate_at_switch);
  auto mean_of_last_20 = [](const std::vector<double>& v) {
    double sum = 0;
    for (size_t k = v.size() - 20; k < v.size(); k++) sum += v[k];
    return sum / 20;
  };
  ASSERT_GE(stress[0].size(), 20u);
  ASSERT_GE(stress[1].size(), 20u);
  const double before = mean_of_last_20(stress[0]), after = mean_of_last_20(stress[1]);
  EXPECT_GT(after, 2 * before);
  EXPECT_GT(after, 0.7 * 10 * S);    // 4.61 measured against 5
  EXPECT_LT(after, 1.3 * 10 * S);
  EXPECT_EQ(fix->compute_vector(3), 0.0);
  std::printf("stress steps: %d updates after the switch, rate %.3f -> %.3f, stress %.3f -> "
              "%.3f, told apart %d + %d\n", updates_after, rate_at_switch, rate, before, after,
              told_apart[0], told_apart[1]);
}

TEST(FixRheoControlSteps, RestartKeepsTheSegmentAndThePathStrain) {
  // rate 0.5 steps 3 1 0.05 -1 0.05 1 0.05: switches near steps 1000 and 2000. A: 1500
  // steps and 1000 more in one instance; B: 1500, write_restart (segment 1, half its
  // strain done), a new instance, the same line, 1000. Both end in segment 2 at rate 0.5
  // with the same f[1..7], box and atoms (1e-10 relative): a segment not kept would run
  // at +0.5 from the restart, a path strain not kept would switch 500 steps late.
  const std::string fix =
      "fix 2 all rheo/control every 10 stress_compute str rate 0.5 steps 3 1 0.05 -1 0.05 "
      "1 0.05";
  BoxState a, b;
  double out_a[7], out_b[7];
  {
    Lmp l;
    read_packing(l);
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmds({fix, "run 1500", "run 1000"});
    a = box_state_of(l.lmp);
    for (int k = 0; k < 7; k++) out_a[k] = l.fix("2")->compute_vector(k);
  }
  const std::string restart = temp_path("steps.restart");
  {
    Lmp l;
    read_packing(l);
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmds({fix, "run 1500"});
    EXPECT_EQ(l.fix("2")->compute_vector(5), 1.0);
    l.cmd("write_restart " + restart + " noinit");
  }
  {
    Lmp l;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "read_restart " + restart});
    l.cmds(kScene);
    l.cmds(kSameArithmetic);
    l.cmd(fix);
    EXPECT_EQ(l.fix("2")->compute_vector(0), -0.5);
    EXPECT_EQ(l.fix("2")->compute_vector(5), 1.0);
    l.cmd("run 1000");
    b = box_state_of(l.lmp);
    for (int k = 0; k < 7; k++) out_b[k] = l.fix("2")->compute_vector(k);
  }
  std::remove(restart.c_str());
  EXPECT_EQ(out_a[5], 2.0);
  EXPECT_EQ(out_a[0], 0.5);
  EXPECT_NEAR(out_a[6], 0.125, 1e-12);    // 2500 steps of 5e-5
  for (int k = 0; k < 7; k++)
    EXPECT_NEAR(out_b[k], out_a[k], 1e-10 * std::max(1.0, std::abs(out_a[k])))
        << "f_2[" << k + 1 << "]";
  EXPECT_LT(max_relative_difference(a, b), 1e-10);
  std::printf("steps restart: largest relative difference %.2e\n",
              max_relative_difference(a, b));
}

// ---- refusals: a LAMMPS error ends the process, so they run as subprocesses ----------

std::string scene(const std::string& fix_args) {
  return "atom_style sphere\ncomm_modify vel yes\nboundary p p p\n"
         "region reg prism 0 10 0 10 0 10 0 0 0 units box\n"
         "create_box 1 reg\ncreate_atoms 1 single 5 5 5\nset type 1 diameter 2\n"
         "pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0\npair_coeff * *\n"
         "compute str all pressure NULL pair\nfix 1 all nve/sphere\n"
         "fix 2 all rheo/control every 10 stress_compute str " + fix_args + "\nrun 20\n";
}

TEST(FixRheoControlProtocolRefusals, AcceptedProtocolsRun) {
  for (const std::string args :
       {"oscillate 0.1 2", "rate 1 steps 2 1 0.001 -2 0.001 pressure 1 0.01 0.1 0.6",
        "stress 1 0.1 0.01 1 1e-3 steps 2 1 1e-4 2 1"}) {
    std::string out;
    EXPECT_EQ(run_lmp(scene(args), &out), 0) << args << "\n" << out;
  }
}

TEST(FixRheoControlProtocolRefusals, BadArgumentsAreRefusedByName) {
  const std::string stress = "stress 1 0.1 0.01 1 1e-3 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"oscillate 0.1 1 rate 1", "oscillate cannot be combined with rate"},
      {"rate 1 oscillate 0.1 1", "oscillate cannot be combined with rate"},
      {stress + "oscillate 0.1 1", "oscillate cannot be combined with stress"},
      {"oscillate 0 1", "oscillate G0 must be positive, got '0'"},
      {"oscillate -0.1 1", "oscillate G0 must be positive, got '-0.1'"},
      {"oscillate 0.1 0", "oscillate W must be positive, got '0'"},
      {"oscillate 0.1 -2", "oscillate W must be positive, got '-2'"},
      {"oscillate 0.1", "oscillate expects G0 W"},
      {"oscillate 0.1 1 oscillate 0.1 1", "oscillate given twice"},
      {"oscillate 0.1 1 pressure 1 0.01 0.1 0.6", "oscillate cannot be combined with pressure"},
      {"oscillate 0.1 1 steps 1 1 0.1", "steps needs rate or stress, not oscillate"},
      {"pressure 1 0.01 0.1 0.6", "one of rate or stress is required, or oscillate"},
      {"rate 1 steps 0", "steps n must be a positive integer, got '0'"},
      {"rate 1 steps 1.5 1 0.1", "steps n must be a positive integer, got '1.5'"},
      {"rate 1 steps", "steps expects n f_1 g_1 ... f_n g_n"},
      {"rate 1 steps 2 1 0.1 -1", "steps n = 2 expects 2n = 4 numbers f_1 g_1 ... f_n g_n, got 3"},
      {"rate 1 steps 1 1 0.1 -1 0.1",
       "steps n = 1 expects 2n = 2 numbers f_1 g_1 ... f_n g_n, got 4"},
      {"rate 1 steps 2 1 0.1 -1 pressure 1 0.01 0.1 0.6",
       "steps n = 2 expects 2n = 4 numbers f_1 g_1 ... f_n g_n, got 3"},
      {"rate 1 steps 2 1 0.1 -1 0", "steps g_2 must be positive, got '0'"},
      {"rate 1 steps 2 1 -0.1 -1 1", "steps g_1 must be positive, got '-0.1'"},
      {"rate 1 steps 1 x 0.1", "steps f_1 must be a number, got 'x'"},
      {"rate 1 steps 2 1 0.1 0 0.1", "steps f_2 must be nonzero under rate, got '0'"},
      {stress + "steps 2 1 0.1 -1 0.1", "steps f_2 must be positive under stress, got '-1'"},
      {stress + "steps 1 0 0.1", "steps f_1 must be positive under stress, got '0'"},
      {"rate 1 steps 1 1 0.1 steps 1 1 0.1", "steps given twice"},
  };
  for (const auto& [args, message] : cases) {
    std::string out;
    EXPECT_NE(run_lmp(scene(args), &out), 0) << args;
    EXPECT_NE(out.find("ERROR: Illegal fix rheo/control command: " + message), std::string::npos)
        << args << "\n" << out;
  }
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
