// The hand-off of a warm start (templates/in.approach, docs/numerics.md "Warm starts"): a
// sheared state written with `write_restart ... noinit`, passed through in.approach's
// commands (read_restart, the pair lines, fix rheo/control for a run of 0 steps, unfix,
// reset_timestep 0, write_restart noinit) and read again shears on exactly as if read
// directly: positions, velocities, spins and contact springs are all carried over. The
// same shear from a data file of the same state (write_data keeps positions, velocities
// and spins but no contact history) differs: the test can tell a lost history.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <string>
#include <vector>

#include "domain.h"
#include "lammps_box_state.h"
#include "lammps_test_instance.h"
#include "update.h"

namespace {
using rheo::test::Lmp;

std::string temp_path(const std::string& name) { return rheo::test::temp_path("handoff", name); }

// The seed's pair lines (templates/in.run) and the pair stress compute.
const std::vector<std::string> kPair = {
    "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
    "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
    "pair_coeff * * lubricate/bmpoly", "compute str all pressure NULL pair",
    "thermo 100", "timestep 0.0001", "fix 1 all nve/sphere"};
const char* kShear = "fix 2 all deform 1 xy erate 0.5 remap v";

// 50 + 50 spheres at phi ~ 0.54, relaxed, then sheared 1000 steps: a state with touching,
// sliding contacts (their tangential springs in the history). Written with noinit.
const std::string& sheared_state() {
  static std::string path;
  if (!path.empty()) return path;
  path = temp_path("sheared.restart");
  const std::string data = temp_path("packing.data");
  {
    Lmp l;
    l.cmds(rheo::test::random_packing_commands(11.3, 0, 50, 3000));
    l.cmd("write_data " + data);
  }
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "read_data " + data});
  l.cmds(kPair);
  l.cmds({kShear, "run 1000", "write_restart " + path + " noinit"});
  std::remove(data.c_str());
  return path;
}

// Reads a restart file as in.run of a continued point does, shears 500 steps.
rheo::test::BoxState shear_from_restart(const std::string& restart) {
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "box tilt large", "read_restart " + restart});
  l.cmds(kPair);
  l.cmds({kShear, "run 500"});
  return rheo::test::box_state_of(l.lmp);
}

TEST(WarmStartHandoff, ThePassThroughApproachKeepsTheWholeState) {
  const auto direct = shear_from_restart(sheared_state());
  // in.approach along a chain of targets: no step, the state handed on.
  const std::string handed = temp_path("start.restart");
  {
    Lmp l;
    l.cmds({"box tilt large", "read_restart " + sheared_state(),
            "comm_modify mode single vel yes", "newton off"});
    l.cmds(kPair);
    l.cmds({"fix approach all rheo/control every 10 stress_compute str rate 0.5", "run 0",
            "unfix approach", "reset_timestep 0", "write_restart " + handed + " noinit"});
    EXPECT_EQ(l.lmp->update->ntimestep, 0);
  }
  const auto through = shear_from_restart(handed);
  std::remove(handed.c_str());
  // Equal to round-off (2.9e-14 measured): the same arithmetic from the same state, but for
  // the setup's re-wrapping of positions, which 500 steps of a dense packing amplify.
  const double difference = rheo::test::max_relative_difference(direct, through);
  std::printf("through in.approach against direct: %.3g relative\n", difference);
  EXPECT_LT(difference, 1e-10);
}

TEST(WarmStartHandoff, AStateWithoutItsContactHistoryShearsDifferently) {
  const auto direct = shear_from_restart(sheared_state());
  const std::string data = temp_path("state.data");
  {
    Lmp l;
    l.cmds({"box tilt large", "read_restart " + sheared_state(),
            "comm_modify mode single vel yes", "newton off"});
    l.cmds(kPair);
    l.cmds({"run 0", "write_data " + data});
  }
  rheo::test::BoxState without;
  {
    Lmp l;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "box tilt large", "read_data " + data});
    l.cmds(kPair);
    l.cmds({kShear, "run 500"});
    without = rheo::test::box_state_of(l.lmp);
  }
  std::remove(data.c_str());
  // The lost springs change the trajectory far above round-off (0.034 measured).
  const double difference = rheo::test::max_relative_difference(direct, without);
  std::printf("without the contact history against direct: %.3g relative\n", difference);
  EXPECT_GT(difference, 1e-6);
}

TEST(WarmStartHandoff, TheApproachBringsTheStateToItsPhiUnderShear) {
  // in.approach along phi: 2000 steps at rate 0.5 to phi 0.56; then the state reads back
  // at that phi with the strain of the approach added to its tilt (modulo flips).
  const std::string handed = temp_path("compressed.restart");
  double xy_over_ly_before = 0, phi_after = 0;
  {
    Lmp l;
    l.cmds({"box tilt large", "read_restart " + sheared_state(),
            "comm_modify mode single vel yes", "newton off"});
    xy_over_ly_before = l.lmp->domain->xy / l.lmp->domain->yprd;
    l.cmds(kPair);
    l.cmds({"fix approach all rheo/control every 10 stress_compute str rate 0.5 "
            "volume_fraction 0.56",
            "run 2000"});
    phi_after = l.fix("approach")->compute_vector(2);
    l.cmds({"unfix approach", "reset_timestep 0", "write_restart " + handed + " noinit"});
  }
  EXPECT_NEAR(phi_after, 0.56, 1e-12);
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "box tilt large", "read_restart " + handed});
  std::remove(handed.c_str());
  auto* d = l.lmp->domain;
  const double strain = d->xy / d->yprd - xy_over_ly_before;  // 0.5 * 2000 * 1e-4 = 0.1
  const double flips = std::round((strain - 0.1) * d->yprd / d->xprd);
  EXPECT_NEAR(strain - flips * d->xprd / d->yprd, 0.1, 1e-10);
  EXPECT_EQ(l.lmp->update->ntimestep, 0);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
