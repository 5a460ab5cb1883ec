// Rolling friction from pair granular's own sub-model (docs/physics.md, "Rolling
// friction"): `rolling sds k_roll gamma_roll mu_roll` after the tangential model. With
// mu_roll = 0 the scene is granular without rolling bit for bit; on two spheres held in
// place with a relative spin, the resisting torque follows the spring k_roll R xi_r up to
// its cap mu_roll F_n R (granular's formulas, checked against the numbers written out
// here); in a sheared packing at phi = 0.55 it raises the shear stress. And a defect of
// LAMMPS 29 Sep 2021: under newton off the rolling spring changes sign when a pair is
// listed from its other atom after a neighbour list build (newton on keeps it).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "atom.h"
#include "lammps_test_instance.h"

namespace {
using rheo::test::Lmp;

using Loads = std::map<int, std::array<double, 6>>;    // atom id -> force, torque
Loads loads_of(LAMMPS_NS::LAMMPS* lmp) {
  Loads out;
  auto* atom = lmp->atom;
  for (int i = 0; i < atom->nlocal; i++)
    out[atom->tag[i]] = {atom->f[i][0],      atom->f[i][1],      atom->f[i][2],
                         atom->torque[i][0], atom->torque[i][1], atom->torque[i][2]};
  return out;
}
std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// 100 + 100 spheres (radii 1.4, 1) placed at random at phi = 0.55 and relaxed with pair
// granular (as the granular/clm tests' packing, not grown): ~300 touching pairs under
// shear.
const std::string& packing_file() {
  static std::string path;
  if (!path.empty()) return path;
  path = rheo::test::temp_path("rolling", "packing.data");
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(14.18, 0, 100, 5000));
  l.cmd("write_data " + path);
  return path;
}

// The shear run's scene (templates/in.run's pair line: eta_f = 0.1, h_min 0.001, h_cut
// 0.05, k_n 1e4, k_t 7000) with the given granular coefficients, sheared at rate 1.
void start_sheared(Lmp& l, const std::string& granular, const std::string& newton) {
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
          "read_data " + packing_file(),
          "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
          "pair_coeff * * granular " + granular, "pair_coeff * * lubricate/bmpoly",
          "compute p all pressure NULL pair", "variable s equal -c_p[4]",
          "thermo_style custom step c_p[4]", "thermo 0", "timestep 0.0001",
          "fix 1 all nve/sphere", "fix 2 all deform 1 xy erate 1 remap v"});
}

TEST(RollingFriction, MuRollZeroIsGranularWithoutRollingBitForBit) {
  // granular still keeps the rolling spring (3 more history values) and evaluates it,
  // but with mu_roll = 0 the cap is 0: the spring is reset to -(gamma_roll / k_roll) v_r
  // (= 0 with gamma_roll = 0) and the rolling "force" scaled to 0 at every step, so the
  // torque it adds is +-0 and nothing else changes (also under newton off: a zero spring
  // has no sign to lose). 500 sheared steps: loads, stress compared with ==.
  const std::string base = "hooke 10000 0 tangential linear_history 7000 0 0.5";
  Loads loads[2];
  std::array<double, 6> virial[2];
  for (int k = 0; k < 2; k++) {
    Lmp l;
    start_sheared(l, base + (k ? " rolling sds 7000 0 0" : ""), "off");
    l.cmd("run 500");
    loads[k] = loads_of(l.lmp);
    auto* p = l.compute("p");
    p->compute_vector();
    for (int c = 0; c < 6; c++) virial[k][c] = p->vector[c];
  }
  ASSERT_EQ(loads[0].size(), 200u);
  double torque = 0;
  for (const auto& [id, v] : loads[0]) torque = std::max(torque, std::abs(v[5]));
  EXPECT_GT(torque, 1.0);    // the scene has tangential torques
  EXPECT_EQ(loads[0], loads[1]);
  EXPECT_EQ(virial[0], virial[1]);
}

// ---- two spheres ----------------------------------------------------------------------
//
// Sphere 1 (radius 1.4) at x = 4, sphere 2 (radius 1) at 4 + 2.4 - delta, held in place
// (no integrator: positions and spins stay as set); sphere 1 spins at w about z. Normal
// n = (x1 - x2) / r = -x, relative spin w z: granular's rolling velocity (Wang et al.
// 2015, eq. 31) v_r = R (w_rel x n) = (0, -R w, 0), R = a1 a2 / (a1 + a2); the spring
// xi_r grows by v_r dt per step (not in the setup of a run), the rolling "force"
// F_r = -k_roll xi_r (gamma_roll = 0), capped at |F_r| <= mu_roll |F_n| with F_n = k_n
// delta, and the torque on 1 is R (n x F_r), on 2 its opposite: after m steps,
//   torque_1,z = -k_roll R^2 w m dt   while below the cap, then -mu_roll k_n delta R.
// Tangential friction off (mu = 0), so that the spin's sliding adds no torque.
constexpr double kA1 = 1.4, kA2 = 1.0, kDelta = 0.01, kKn = 1000, kKroll = 800;
constexpr double kMuRoll = 0.2, kW = 0.2, kDt = 1e-3;
constexpr double kR = kA1 * kA2 / (kA1 + kA2);

struct Rolling {
  Lmp l;
  Rolling() {
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "boundary p p p",
            "region reg block 0 10 0 10 0 10 units box", "create_box 2 reg",
            "create_atoms 1 single 4 5 5 units box",
            "create_atoms 2 single " + fmt(4 + kA1 + kA2 - kDelta) + " 5 5 units box",
            "set atom 1 diameter " + fmt(2 * kA1), "set atom 2 diameter " + fmt(2 * kA2),
            "set group all density 1", "velocity all set 0 0 0",
            "set atom 1 omega 0 0 " + fmt(kW), "pair_style granular",
            "pair_coeff * * hooke " + fmt(kKn) + " 0 tangential linear_history 700 0 0 "
            "rolling sds " + fmt(kKroll) + " 0 " + fmt(kMuRoll),
            "timestep " + fmt(kDt)});
  }
  int index(int id) const {
    for (int i = 0; i < l.lmp->atom->nlocal; i++)
      if (l.lmp->atom->tag[i] == id) return i;
    return -1;
  }
  const double* torque(int id) const { return l.lmp->atom->torque[index(id)]; }
  const double* f(int id) const { return l.lmp->atom->f[index(id)]; }
};

// The numbers carry the positions' rounding (delta = 0.01 out of 6.39: ~1e-14 relative
// in k_n delta) and a few roundings of their own: 1e-12 relative.
constexpr double kRel = 1e-12;

TEST(RollingFrictionTwoSpheres, TorqueIsTheSpringThenItsCap) {
  Rolling p;
  const double cap = kMuRoll * kKn * kDelta * kR;    // the largest torque
  // 5 steps: the spring (0.27 against the cap 1.17)
  p.l.cmd("run 5");
  const double spring5 = kKroll * kR * kR * kW * 5 * kDt;
  ASSERT_LT(spring5, cap);
  EXPECT_NEAR(p.torque(1)[2], -spring5, kRel * spring5);
  EXPECT_NEAR(p.torque(2)[2], spring5, kRel * spring5);
  EXPECT_EQ(p.torque(1)[0], 0.0);
  EXPECT_EQ(p.torque(1)[1], 0.0);
  // the normal force only: rolling resistance adds no force
  EXPECT_NEAR(p.f(1)[0], -kKn * kDelta, kRel * kKn * kDelta);
  EXPECT_EQ(p.f(1)[1], 0.0);
  // past the cap (the spring would give 60 steps' worth): the cap, and it stays there
  p.l.cmd("run 55");
  ASSERT_GT(kKroll * kR * kR * kW * 60 * kDt, cap);
  EXPECT_NEAR(p.torque(1)[2], -cap, kRel * cap);
  EXPECT_NEAR(p.torque(2)[2], cap, kRel * cap);
  p.l.cmd("run 20");
  EXPECT_NEAR(p.torque(1)[2], -cap, kRel * cap);
}

TEST(RollingFrictionTwoSpheres, SpinReversedUnloadsTheSpringFromTheCap) {
  // At the cap the spring is shortened to cap / (k_roll R); reversing the spin then
  // unloads it linearly: after m more steps the torque is -cap + k_roll R^2 w m dt.
  Rolling p;
  const double cap = kMuRoll * kKn * kDelta * kR;
  p.l.cmd("run 60");
  ASSERT_NEAR(p.torque(1)[2], -cap, kRel * cap);
  p.l.cmd("set atom 1 omega 0 0 " + fmt(-kW));
  p.l.cmd("run 7");
  const double expected = -cap + kKroll * kR * kR * kW * 7 * kDt;
  EXPECT_NEAR(p.torque(1)[2], expected, kRel * cap);
}

// The pair listed from its other atom: created in the order (2, 1), so that local index
// 0 is sphere 2; after 5 steps an atom sort (`atom_modify sort 1 1.0`, by spatial bin)
// swaps the indices at the next neighbour list build, and the half list then holds the
// pair from sphere 1's side. fix NEIGH_HISTORY hands the spring over with its default
// factor -1 (right for the tangential spring, which changes sign with the side); the
// rolling velocity R (w_i - w_j) x n does not (both factors change sign), so under newton
// off the rolling spring comes back reversed: the torque jumps from -5 to +4 steps'
// worth. Under newton on the handover keeps it (the torque goes on to 6, 7, 8 steps'
// worth). A LAMMPS 29 Sep 2021 defect, not ours: rolling friction must run with newton
// on. When Debian's LAMMPS fixes it, the newton off half of this test fails: then update
// docs/physics.md ("Rolling friction").
double torque_after_relisting(const std::string& newton, int steps_after) {
  Lmp l;
  l.cmds({"atom_style sphere", "atom_modify sort 0 0", "comm_modify mode single vel yes",
          "newton " + newton, "boundary p p p", "region reg block 0 10 0 10 0 10 units box",
          "create_box 2 reg", "create_atoms 1 single " + fmt(4 + kA1 + kA2 - kDelta) +
          " 5 5 units box", "create_atoms 2 single 4 5 5 units box",
          "set atom 1 diameter " + fmt(2 * kA1), "set atom 2 diameter " + fmt(2 * kA2),
          "set group all density 1", "velocity all set 0 0 0",
          "set atom 1 omega 0 0 " + fmt(kW), "pair_style granular",
          "pair_coeff * * hooke " + fmt(kKn) + " 0 tangential linear_history 700 0 0 "
          "rolling sds " + fmt(kKroll) + " 0 " + fmt(kMuRoll),
          "timestep " + fmt(kDt), "run 5", "atom_modify sort 1 1.0",
          "neigh_modify every 1 delay 0 check no", "run " + std::to_string(steps_after)});
  EXPECT_EQ(l.lmp->atom->tag[0], 2) << "the sort did not swap the atoms";
  for (int i = 0; i < l.lmp->atom->nlocal; i++)
    if (l.lmp->atom->tag[i] == 1) return l.lmp->atom->torque[i][2];
  return 0;
}

TEST(RollingFrictionTwoSpheres, ListedFromTheOtherSideKeepsTheSpringUnderNewtonOnOnly) {
  // sphere 1 (radius 1.4) spins here, as in the tests above: torque on it -k_roll R^2 w m dt
  const double step = kKroll * kR * kR * kW * kDt;
  for (const int after : {1, 3}) {
    EXPECT_NEAR(torque_after_relisting("on", after), -(5 + after) * step, kRel * 8 * step);
    // newton off: the spring reversed at the handover, then grown for `after` steps
    EXPECT_NEAR(torque_after_relisting("off", after), (5 - after) * step, kRel * 8 * step);
  }
}

// ---- effect in a sheared packing ----------------------------------------------------

double mean_stress(const std::string& granular) {
  Lmp l;
  start_sheared(l, granular, "on");    // newton on: see ListedFromTheOtherSide below
  l.cmd("run 10000");    // strain 1: from the relaxed packing to steady shear
  l.cmd("fix avg all ave/time 100 1 100 v_s ave running");
  l.cmd("run 10000");    // the second unit of strain
  return l.fix("avg")->compute_scalar();
}

TEST(RollingFriction, RollingResistanceRaisesTheShearStress) {
  // phi = 0.55, 200 spheres, rate 1, strain 2, newton on; tangential mu = 0.5 (with the
  // seed's 0.1 the difference was within the noise of one strain unit: 9.1, 9.8, 9.1 for
  // mu_roll = 0, 0.1, 0.5, measured under newton off). Mean sigma_xy over the second
  // strain unit, measured 24.35 without and 47.34 with mu_roll = 0.5 (k_roll = k_t):
  // more than 1.3x.
  const std::string base = "hooke 10000 0 tangential linear_history 7000 0 0.5";
  const double without = mean_stress(base);
  const double with = mean_stress(base + " rolling sds 7000 0 0.5");
  std::printf("mean sigma_xy: %.4g without rolling friction, %.4g with mu_roll = 0.5\n",
              without, with);
  EXPECT_GT(without, 0.0);
  EXPECT_GT(with, 1.3 * without);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::remove(rheo::test::temp_path("rolling", "packing.data").c_str());
  MPI_Finalize();
  return result;
}
