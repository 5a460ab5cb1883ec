// pair_style lubricate/bmpoly inside real LAMMPS instances: many-sphere properties, the
// dilute stress against the Einstein stresslet sum, the equal-radius cross-check against
// upstream pair lubricate, and the refusals (run as `rheo-campaign lmp` subprocesses,
// since any LAMMPS error ends the process). 1 vs 2 MPI ranks: tests/cli/test_bmpoly_mpi.sh.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "atom.h"
#include "compute.h"
#include "input.h"
#include "lammps.h"
#include "lammps/register_styles.h"
#include "lammps_test_instance.h"
#include "modify.h"
#include "neighbor.h"

namespace {
using LAMMPS_NS::LAMMPS;
constexpr double kPi = 3.14159265358979323846;
using rheo::test::Lmp;
using rheo::test::run_lmp;


// Per-atom force and torque by atom id.
using Loads = std::map<int, std::array<double, 6>>;
Loads loads_of(LAMMPS* lmp) {
  Loads out;
  auto* atom = lmp->atom;
  for (int i = 0; i < atom->nlocal; i++)
    out[atom->tag[i]] = {atom->f[i][0],      atom->f[i][1],      atom->f[i][2],
                         atom->torque[i][0], atom->torque[i][1], atom->torque[i][2]};
  return out;
}
double max_abs(const Loads& l) {
  double m = 0;
  for (const auto& [id, v] : l)
    for (double c : v) m = std::max(m, std::abs(c));
  return m;
}
double max_difference(const Loads& a, const Loads& b, int first = 0, int last = 6) {
  double m = 0;
  for (const auto& [id, v] : a)
    for (int k = first; k < last; k++) m = std::max(m, std::abs(v[k] - b.at(id)[k]));
  return m;
}

// A relaxed bidisperse packing (radii 1.4 and 1, 100 + 100, phi = 0.5 as the seed),
// written once per test process to a data file.
const std::string& packing_file() {
  static std::string path;
  if (!path.empty()) return path;
  path = "/tmp/rheo_test_bmpoly_packing_" + std::to_string(getpid()) + ".data";
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(14.6381, 0, 100, 3000));
  l.cmd("write_data " + path);
  return path;
}

// Random velocities and spins (deterministic in the atom id), so every pair term is on.
void set_random_motion(LAMMPS* lmp) {
  auto* atom = lmp->atom;
  for (int i = 0; i < atom->nlocal; i++) {
    std::mt19937 rng(1000 + atom->tag[i]);
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    for (int k = 0; k < 3; k++) atom->v[i][k] = u(rng);
    for (int k = 0; k < 3; k++) atom->omega[i][k] = u(rng);
  }
}

// Loads of the packing after `run 0` (or the given run commands) with the given newton
// setting and pair lines.
Loads packing_loads(const std::string& newton, const std::vector<std::string>& pair_lines,
                    const std::vector<std::string>& run = {"run 0"}) {
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
          "read_data " + packing_file()});
  l.cmds(pair_lines);
  set_random_motion(l.lmp);
  l.cmds({"timestep 0.0001", "fix 1 all nve/sphere"});
  l.cmds(run);
  return loads_of(l.lmp);
}

const std::vector<std::string> kLubricationOnly = {
    "pair_style lubricate/bmpoly 0.1 1 0 0.001 0.05 1 0", "pair_coeff * *"};
const std::vector<std::string> kGranularFirst = {
    "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
    "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
    "pair_coeff * * lubricate/bmpoly"};
const std::vector<std::string> kGranularLast = {
    "pair_style hybrid/overlay lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0 granular",
    "pair_coeff * * lubricate/bmpoly",
    "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1"};

TEST(PairLubricateBmpoly, PackingTotalPairForceIsZero) {
  // Pair terms only (no drag): every pair adds F and -F, so the sum vanishes up to the
  // round-off of adding O(max |F|) numbers: 1e-12 max |F|.
  const Loads l = packing_loads("off", kLubricationOnly);
  ASSERT_EQ(l.size(), 200u);
  double sum[3] = {0, 0, 0};
  for (const auto& [id, v] : l)
    for (int k = 0; k < 3; k++) sum[k] += v[k];
  const double scale = max_abs(l);
  ASSERT_GT(scale, 1e-4);    // the pair terms are really on
  for (double s : sum) EXPECT_LT(std::abs(s), 1e-12 * scale);
}

TEST(PairLubricateBmpoly, SameForcesWhateverOrderInHybridOverlay) {
  // Same terms summed in another order: equal to round-off (1e-12 of max |F|).
  const Loads first = packing_loads("off", kGranularFirst);
  const Loads last = packing_loads("off", kGranularLast);
  EXPECT_LT(max_difference(first, last), 1e-12 * max_abs(first));
}

TEST(PairLubricateBmpoly, NewtonOnAndOffGiveSameForces) {
  const Loads off = packing_loads("off", kGranularFirst);
  const Loads on = packing_loads("on", kGranularFirst);
  EXPECT_LT(max_difference(off, on), 1e-12 * max_abs(off));
  const Loads lub_off = packing_loads("off", kLubricationOnly);
  const Loads lub_on = packing_loads("on", kLubricationOnly);
  EXPECT_LT(max_difference(lub_off, lub_on), 1e-12 * max_abs(lub_off));
}

// Loads after the packing's top half moved at +0.5 and its bottom half at -0.5 along x
// for 400 steps of 1e-3 (fix move: the motion is prescribed, forces do not feed back),
// so pairs across the two interfaces approach, touch and separate.
Loads sheared_loads(const std::string& newton, const std::string& neigh_modify) {
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
          "read_data " + packing_file(), neigh_modify});
  l.cmds(kLubricationOnly);
  l.cmds({"region top block INF INF 7.31905 INF INF INF units box", "group top region top",
          "group bottom subtract all top", "timestep 0.001", "fix 1 top move linear 0.5 0 0",
          "fix 2 bottom move linear -0.5 0 0", "run 400"});
  return loads_of(l.lmp);
}

TEST(PairLubricateBmpoly, CandidatePairsFollowTheMotion) {
  // The style evaluates a sub-list of the neighbour list (pairs within reach + 0.03 when
  // gathered), gathered again when 2 x the largest displacement (+ box change) reaches
  // 0.03: about every 30 steps here, while LAMMPS rebuilds its list about once. The
  // loads must equal those with the lists rebuilt, and the candidates gathered, at every
  // step: to round-off, 1e-12 of max |F|; a pair missed would change them by O(max |F|).
  for (const std::string newton : {"off", "on"}) {
    const Loads reused = sheared_loads(newton, "neigh_modify every 1 delay 0 check yes");
    const Loads rebuilt = sheared_loads(newton, "neigh_modify every 1 delay 0 check no");
    ASSERT_EQ(reused.size(), 200u);
    ASSERT_GT(max_abs(reused), 1e-2);
    EXPECT_LT(max_difference(reused, rebuilt), 1e-12 * max_abs(reused)) << "newton " << newton;
  }
}

TEST(PairLubricateBmpoly, CandidatePairsFollowTheBoxDeformation) {
  // Atoms held in place (fix move at zero velocity) in a box sheared at xy erate 0.05:
  // only the periodic images across y move (7.3e-4 per step), so only the box term of
  // the check regathers the candidates (about every 40 steps). Same loads as with the
  // lists rebuilt at every step, to round-off.
  for (const std::string newton : {"off", "on"}) {
    Loads loads[2];
    int n = 0;
    for (const std::string check : {"yes", "no"}) {
      Lmp l;
      l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
              "read_data " + packing_file(), "neigh_modify every 1 delay 0 check " + check});
      l.cmds(kLubricationOnly);
      // Image flags 0: fix move keeps unwrapped positions, which would otherwise move the
      // atoms with images in y along with the box.
      l.cmds({"set group all image 0 0 0", "timestep 0.001", "fix 1 all move linear 0 0 0",
              "fix 2 all deform 1 xy erate 0.05 remap v", "run 400"});
      loads[n++] = loads_of(l.lmp);
    }
    ASSERT_GT(max_abs(loads[0]), 1e-2);
    EXPECT_LT(max_difference(loads[0], loads[1]), 1e-12 * max_abs(loads[0])) << "newton " << newton;
  }
}

TEST(PairLubricateBmpoly, ResumedAfterPairModifyComputeNoAcrossAListRebuild) {
  // `pair_modify compute no` skips the style for steps 4-7, and LAMMPS rebuilds its lists
  // and sorts the atoms at step 5, among them. On resuming, the candidates gathered from
  // the old list must not be reused: the loads at step 8 equal those of a run that never
  // paused, to round-off (the pairs may be summed in another order). The motion is
  // prescribed (fix move: a shear and an extension, 1e-3 in all, under the candidates'
  // displacement check), so both runs have the same positions and velocities.
  Loads loads[2];
  for (int paused = 0; paused < 2; paused++) {
    Lmp l;
    l.cmds({"atom_style sphere", "atom_modify sort 1 0.0", "comm_modify mode single vel yes",
            "newton off", "read_data " + packing_file()});
    l.cmds(kLubricationOnly);
    set_random_motion(l.lmp);
    l.cmds({"variable vx atom 0.002*(y-7.3)", "variable vz atom 0.001*(z-7.3)", "timestep 0.01",
            "neigh_modify every 5 delay 0 check no",
            "fix 1 all move variable NULL NULL NULL v_vx NULL v_vz"});
    if (paused)
      l.cmds({"run 3", "pair_modify compute no", "run 4 pre no", "pair_modify compute yes",
              "run 1 pre no"});
    else
      l.cmd("run 8");
    EXPECT_EQ(l.lmp->neighbor->lastcall, 5);
    loads[paused] = loads_of(l.lmp);
  }
  ASSERT_EQ(loads[1].size(), 200u);
  ASSERT_GT(max_abs(loads[0]), 1e-4);
  EXPECT_LT(max_difference(loads[1], loads[0]), 1e-12 * max_abs(loads[0]));
}

TEST(PairLubricateBmpoly, RadiiChangedDuringARunAreUsed) {
  // fix adapt (atom_style sphere 1: radii communicated every step) shrinks the small
  // spheres' diameter 2 -> 1.98 over 400 steps, atoms held in
  // place: their pairs leave the tabulated prefactors (radius no longer the type's) and
  // the candidates must follow the radii. Same loads as with everything gathered again
  // at every step, to round-off. With the drag off (radii checked on their own) and on
  // (checked in the drag loop).
  const std::vector<std::string> with_drag = {"pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
                                              "pair_coeff * *"};
  for (const auto& lines : {kLubricationOnly, with_drag}) {
    Loads loads[2];
    int n = 0;
    for (const std::string check : {"yes", "no"}) {
      Lmp l;
      l.cmds({"atom_style sphere 1", "comm_modify mode single vel yes", "newton off",
              "read_data " + packing_file(), "neigh_modify every 1 delay 0 check " + check});
      l.cmds(lines);
      l.cmds({"group small type 2", "variable d equal 2.0-0.02*elapsed/400", "timestep 0.001",
              "fix 1 all move linear 0 0 0", "fix 2 small adapt 1 atom diameter v_d", "run 400"});
      EXPECT_NEAR(l.lmp->atom->radius[0] + l.lmp->atom->radius[199], 2.39, 0.02);
      loads[n++] = loads_of(l.lmp);
    }
    ASSERT_GT(max_abs(loads[0]), 1e-2);
    EXPECT_LT(max_difference(loads[0], loads[1]), 1e-12 * max_abs(loads[0])) << lines[0];
  }
}

// Runs for the lanes-against-double tests: run 0, whose thermo output asks for the
// pressure; 20 steps with no virial asked for; 20 steps under xy shear (the drag loop's
// u_inf read off the rows) and under a general deformation (positions transposed).
const std::vector<std::vector<std::string>> kLaneTestRuns = {
    {"run 0"},
    {"thermo_style custom step", "thermo 0", "run 20"},
    {"thermo_style custom step", "thermo 0", "fix 2 all deform 1 xy erate 0.05 remap v", "run 20"},
    {"thermo_style custom step", "thermo 0",
     "fix 2 all deform 1 x erate 0.01 xz erate 0.02 yz erate 0.03 remap v", "run 20"}};

TEST(PairLubricateBmpoly, FourPairLanesGiveTheDoubleLoopsNumbers) {
  // The AVX2 loop (four close pairs at a time) does the double loop's operations in the
  // same order: bit for bit the same loads, with the granular contacts on too, in each
  // of kLaneTestRuns.
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))
    GTEST_SKIP() << "no AVX2 and FMA on this CPU";
  for (const auto& lines : {kLubricationOnly, kGranularFirst})
    for (const auto& run : kLaneTestRuns) {
      const Loads lanes = packing_loads("off", lines, run);
      setenv("RHEO_BMPOLY_NO_AVX2", "1", 1);
      const Loads scalar = packing_loads("off", lines, run);
      unsetenv("RHEO_BMPOLY_NO_AVX2");
      ASSERT_GT(max_abs(lanes), 1e-4);
      EXPECT_EQ(max_difference(lanes, scalar), 0.0) << run.back();
    }
}

// Contact statistics (pvector, read by compute pair) and pair virial of separate
// pairs of radii 1.4 and 1 with the given surface gaps, each pair 6 apart from the next.
struct PairTally {
  double overlap_sum, touching, virial_xx, virial_xy;
};
PairTally separate_pairs_tally(const std::vector<double>& gaps) {
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "boundary p p p", "region reg block 0 40 0 40 0 40 units box", "create_box 2 reg"});
  for (size_t m = 0; m < gaps.size(); m++) {
    const std::string y = std::to_string(4.0 + 6.0 * m), z = std::to_string(5.0 + m);
    l.cmd("create_atoms 1 single 5 " + y + " " + z + " units box");
    l.cmd("create_atoms 2 single " + std::to_string(5.0 + 2.4 + gaps[m]) + " " + y + " " + z +
          " units box");
  }
  l.cmds({"set type 1 diameter 2.8", "set type 2 diameter 2", "set group all density 1",
          "pair_style lubricate/bmpoly 0.1 1 0 0.001 0.05 1 0", "pair_coeff * *"});
  // Approaching pairs: squeeze forces along x, a virial to compare.
  for (int i = 0; i < l.lmp->atom->nlocal; i++) l.lmp->atom->v[i][0] = l.lmp->atom->type[i] == 1 ? 0.01 : -0.01;
  l.cmds({"compute p all pair lubricate/bmpoly", "compute str all pressure NULL pair",
          "thermo_style custom step c_p[1] c_p[2] c_str[1] c_str[4]", "thermo_modify norm no",
          "run 0"});
  auto* p = l.lmp->modify->compute[l.lmp->modify->find_compute("p")];
  auto* str = l.lmp->modify->compute[l.lmp->modify->find_compute("str")];
  p->compute_vector();
  str->compute_vector();
  return {p->vector[0], p->vector[1], str->vector[0], str->vector[3]};
}

TEST(PairLubricateBmpoly, ContactStatisticsCountEachTouchingPairOnce) {
  // Five of six pairs within h_cut overlap. Six: the vector loops pad the close list to
  // whole groups (copies of its last pair, out of reach), which must count nothing and
  // add no virial: the double loop's numbers. The overlaps are differences of box
  // coordinates: round-off, 1e-12.
  const std::vector<double> gaps = {-0.01, 0.02, -0.02, -0.005, -0.015, -0.001};
  const PairTally t = separate_pairs_tally(gaps);
  EXPECT_NEAR(t.overlap_sum, 0.051, 1e-12);
  EXPECT_EQ(t.touching, 5.0);
  ASSERT_GT(std::abs(t.virial_xx), 0.0);
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    setenv("RHEO_BMPOLY_NO_AVX2", "1", 1);
    const PairTally scalar = separate_pairs_tally(gaps);
    unsetenv("RHEO_BMPOLY_NO_AVX2");
    EXPECT_EQ(scalar.overlap_sum, t.overlap_sum);
    EXPECT_EQ(scalar.touching, t.touching);
    EXPECT_EQ(scalar.virial_xx, t.virial_xx);
    EXPECT_EQ(scalar.virial_xy, t.virial_xy);
  }
}

TEST(PairLubricateBmpoly, EightPairLanesGiveTheDoubleLoopsNumbers) {
  // The AVX-512 loop (eight close pairs at a time, then four, then one) does the double
  // loop's operations in the same order, without FMA contraction: bit for bit the same
  // loads as the double loop and as the AVX2 loop, in each of kLaneTestRuns.
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq") ||
      !__builtin_cpu_supports("avx512vl"))
    GTEST_SKIP() << "no AVX-512 F/DQ/VL on this CPU";
  if (getenv("RHEO_BMPOLY_NO_AVX512") || getenv("RHEO_BMPOLY_NO_AVX2"))
    GTEST_SKIP() << "vector paths switched off by the environment";
  for (const auto& lines : {kLubricationOnly, kGranularFirst})
    for (const auto& run : kLaneTestRuns) {
      const Loads lanes8 = packing_loads("off", lines, run);
      setenv("RHEO_BMPOLY_NO_AVX512", "1", 1);
      const Loads lanes4 = packing_loads("off", lines, run);
      setenv("RHEO_BMPOLY_NO_AVX2", "1", 1);
      const Loads scalar = packing_loads("off", lines, run);
      unsetenv("RHEO_BMPOLY_NO_AVX2");
      unsetenv("RHEO_BMPOLY_NO_AVX512");
      ASSERT_GT(max_abs(lanes8), 1e-4);
      EXPECT_EQ(max_difference(lanes8, scalar), 0.0) << run.back();
      EXPECT_EQ(max_difference(lanes8, lanes4), 0.0) << run.back();
    }
}

TEST(PairLubricateBmpoly, DiluteStressIsEinsteinStressletSum) {
  // 40 spheres of radius 1 in a box of side 40 (phi = 0.0026), placed on a lattice so that
  // no gap is below h_cut: the pair virial is then exactly the stresslet sum,
  // P_xy = -(20/3) pi eta a^3 N E_xy / V = -2.5 phi eta gammadot. Round-off only: 1e-10.
  // The particles start on u_inf and rotate with omega_inf, and flagHI = 1 is on.
  Lmp l;
  const double side = 40, eta = 0.1, rate = 1e-3;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "boundary p p p", "region reg prism 0 40 0 40 0 40 0 0 0 units box",
          "create_box 1 reg", "lattice sc 0.001 origin 0.25 0.25 0.25",
          "create_atoms 1 region reg", "set type 1 diameter 2", "set type 1 density 1",
          "variable vx atom " + std::to_string(rate) + "*y",
          "velocity all set v_vx 0 0", "set type 1 omega 0 0 " + std::to_string(-rate / 2),
          "pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0", "pair_coeff * *",
          "compute str all pressure NULL pair",
          "thermo_style custom step c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6]",
          "thermo 1", "timestep 0.0001", "fix 1 all nve/sphere",
          "fix 2 all deform 1 xy erate " + std::to_string(rate) + " remap v", "run 2"});
  const int n = static_cast<int>(l.lmp->atom->natoms);
  ASSERT_EQ(n, 64);
  auto* c = l.lmp->modify->compute[l.lmp->modify->find_compute("str")];
  c->compute_vector();
  const double phi = n * 4.0 / 3.0 * kPi / (side * side * side);
  EXPECT_NEAR(-c->vector[3] / (eta * rate), 2.5 * phi, 1e-10 * 2.5 * phi);
  EXPECT_NEAR(c->vector[0], 0, 1e-15);
  EXPECT_NEAR(c->vector[4], 0, 1e-15);
}

TEST(PairLubricateBmpoly, DiluteRandomSuspensionNearEinstein) {
  // A dilute random suspension (phi = 0.02, bidisperse, relaxed): besides the stresslet
  // sum, pairs closer than h_cut add lubrication stress, O(phi^2) relative. At phi = 0.02
  // the pair part is bounded here by 5 % of the Einstein term (it is 0 when no pair is
  // closer than h_cut), so -P_xy/(eta gammadot) must lie in [2.5 phi, 1.05 * 2.5 phi]
  // up to the relaxation's random pair velocities (no shear-induced structure at strain
  // 1e-6).
  Lmp l;
  const double side = 30, eta = 0.1, rate = 1e-3;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "boundary p p p", "region reg prism 0 30 0 30 0 30 0 0 0 units box",
          "create_box 2 reg", "create_atoms 1 random 40 4242 NULL",
          "create_atoms 2 random 40 4343 NULL", "set type 1 diameter 2.8",
          "set type 2 diameter 2", "set type 1 density 1", "set type 2 density 1",
          "pair_style granular",
          "pair_coeff * * hooke 10000 0 tangential linear_history 7000 0 0.1",
          "timestep 0.001", "fix 1 all nve/sphere", "fix 2 all viscous 1.88496 scale 1 1.4",
          "run 500", "unfix 2", "velocity all set 0 0 0", "set group all omega 0 0 0",
          "variable vx atom " + std::to_string(rate) + "*y", "velocity all set v_vx 0 0",
          "set group all omega 0 0 " + std::to_string(-rate / 2),
          "pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0", "pair_coeff * *",
          "compute str all pressure NULL pair",
          "thermo_style custom step c_str[1] c_str[2] c_str[3] c_str[4] c_str[5] c_str[6]",
          "thermo 1", "timestep 0.0001", "fix 3 all deform 1 xy erate " +
          std::to_string(rate) + " remap v", "run 1"});
  auto* c = l.lmp->modify->compute[l.lmp->modify->find_compute("str")];
  c->compute_vector();
  const double volume = 40 * 4.0 / 3.0 * kPi * (1.4 * 1.4 * 1.4 + 1.0);
  const double phi = volume / (side * side * side);
  const double eta_r = -c->vector[3] / (eta * rate);
  EXPECT_GE(eta_r, 2.5 * phi * (1 - 1e-6));
  EXPECT_LE(eta_r, 1.05 * 2.5 * phi);
}

TEST(PairLubricateBmpoly, EqualRadiiAgreeWithUpstreamLubricate) {
  // Equal radii (all 1), no box deformation. Upstream `pair lubricate` with centre-to-
  // centre cutinner 2.001, cutoff 2.05 covers the same gaps as h_min 0.001, h_cut 0.05.
  // Its squeeze (1/(4 xi) + 9/40 ln), shear (1/6 ln) and shear-rotation terms (through
  // the surface velocities) equal ours for beta = 1, and so does the drag: forces agree
  // to round-off. Torques differ by design in the differential rotation resistance
  // (upstream a_pu = 8 pi eta a^3 (3/160) ln on omega_i - omega_j; ours Jeffrey & Onishi's
  // Y^C_11, Y^C_12: docs/physics.md): with one common spin for all particles that term
  // vanishes and torques agree too.
  auto run = [](const std::string& pair, const std::string& coeff, bool common_spin) {
    Lmp l;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "read_data " + packing_file(), "set group all diameter 2"});
    l.cmds({pair, coeff});
    set_random_motion(l.lmp);
    if (common_spin)
      for (int i = 0; i < l.lmp->atom->nlocal; i++) {
        l.lmp->atom->omega[i][0] = 0.003;
        l.lmp->atom->omega[i][1] = -0.007;
        l.lmp->atom->omega[i][2] = 0.002;
      }
    l.cmds({"timestep 0.0001", "fix 1 all nve/sphere", "run 0"});
    return loads_of(l.lmp);
  };
  const std::string ours = "pair_style lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0";
  const std::string upstream = "pair_style lubricate 0.1 1 1 2.001 2.05 1 0";
  for (bool common : {false, true}) {
    const Loads a = run(ours, "pair_coeff * *", common);
    const Loads b = run(upstream, "pair_coeff * *", common);
    const double scale = max_abs(a);
    ASSERT_GT(scale, 1e-4);
    EXPECT_LT(max_difference(a, b, 0, 3), 1e-10 * scale) << "forces, common spin " << common;
    if (common) EXPECT_LT(max_difference(a, b, 3, 6), 1e-10 * scale) << "torques";
    else EXPECT_GT(max_difference(a, b, 3, 6), 1e-6 * scale) << "torques differ by design";
  }
}

// ---- refusals: a LAMMPS error ends the process, so they run as subprocesses ----------


std::string scene(const std::string& comm, const std::string& pair_args,
                  const std::string& deform) {
  return "atom_style sphere\n" + comm +
         "\nboundary p p p\nregion reg prism 0 10 0 10 0 10 0 0 0 units box\n"
         "create_box 1 reg\ncreate_atoms 1 single 5 5 5\nset type 1 diameter 2\n"
         "pair_style lubricate/bmpoly " + pair_args + "\npair_coeff * *\n"
         "fix 1 all nve/sphere\n" + deform + "\nrun 1\n";
}

TEST(PairLubricateBmpolyRefusals, BinaryRunsTheScene) {
  std::string out;
  EXPECT_EQ(run_lmp(scene("comm_modify vel yes", "0.1 1 1 0.001 0.05 1 0",
                          "fix 2 all deform 1 xy erate 0.001 remap v"), &out), 0) << out;
}

TEST(PairLubricateBmpolyRefusals, FlagVFIsRefused) {
  std::string out;
  EXPECT_NE(run_lmp(scene("comm_modify vel yes", "0.1 1 1 0.001 0.05 1 1", ""), &out), 0);
  EXPECT_NE(out.find("ERROR: pair_style lubricate/bmpoly flagVF = 1 is not supported"),
            std::string::npos) << out;
}

TEST(PairLubricateBmpolyRefusals, RemapXIsRefused) {
  std::string out;
  EXPECT_NE(run_lmp(scene("comm_modify vel yes", "0.1 1 1 0.001 0.05 1 0",
                          "fix 2 all deform 1 xy erate 0.001 remap x"), &out), 0);
  EXPECT_NE(out.find("ERROR: Pair lubricate/bmpoly requires fix deform with remap v"),
            std::string::npos) << out;
}

TEST(PairLubricateBmpolyRefusals, GhostVelocitiesAreRequired) {
  std::string out;
  EXPECT_NE(run_lmp(scene("", "0.1 1 1 0.001 0.05 1 0", ""), &out), 0);
  EXPECT_NE(out.find("ERROR: Pair lubricate/bmpoly requires ghost atoms store velocity"),
            std::string::npos) << out;
}

TEST(PairLubricateBmpolyRefusals, BadArgumentsAreRefused) {
  std::string out;
  EXPECT_NE(run_lmp(scene("comm_modify vel yes", "0.1 1 1 0.05 0.001 1 0", ""), &out), 0);
  EXPECT_NE(out.find("must exceed h_min"), std::string::npos) << out;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::remove(("/tmp/rheo_test_bmpoly_packing_" + std::to_string(getpid()) + ".data").c_str());
  MPI_Finalize();
  return result;
}
