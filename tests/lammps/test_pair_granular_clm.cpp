// pair_style granular/clm (critical load model) inside real LAMMPS instances: with F_CL = 0
// it is pair granular's hooke / linear_history bit for bit (forces, torques, pair virial,
// tangential springs) over 1000 steps of a sheared packing, alone and in hybrid/overlay
// with lubricate/bmpoly; newton on and off; springs through a restart file; the critical
// load rule on two spheres against the analytic forces; the refusals (subprocesses: any
// LAMMPS error ends the process). 1 vs 2 MPI ranks: tests/cli/test_clm_mpi.sh.
//
// Springs are read from each style's fix NEIGH_HISTORY (firstflag / firstvalue of the
// pair's neighbour list): one 3-vector per touching listed pair, keyed by the two atom IDs.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "atom.h"
#include "compute.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammps/pair_granular_clm.h"
#include "lammps/register_styles.h"
#include "lammps_test_instance.h"
#include "modify.h"
#include "neigh_list.h"
#include "pair.h"
#include "update.h"

namespace {
using LAMMPS_NS::LAMMPS;
using rheo::test::Lmp;
using rheo::test::run_lmp;

using Loads = std::map<int, std::array<double, 6>>;    // atom id -> force, torque
using Springs = std::map<std::pair<int, int>, std::array<double, 3>>;    // (id i, id j) -> xi

struct State {
  Loads loads;
  std::array<double, 6> virial{};    // compute pressure NULL pair
  Springs springs;
  std::array<double, 3> counts{};    // compute pair granular/clm: frictional, touching, sliding
};

Loads loads_of(LAMMPS* lmp) {
  Loads out;
  auto* atom = lmp->atom;
  for (int i = 0; i < atom->nlocal; i++)
    out[atom->tag[i]] = {atom->f[i][0],      atom->f[i][1],      atom->f[i][2],
                         atom->torque[i][0], atom->torque[i][1], atom->torque[i][2]};
  return out;
}

// The springs of touching pairs, from the fix NEIGH_HISTORY of the pair style `pair`
// (with its neighbour list). Keyed (smaller id, larger id), the spring then seen from the
// smaller id (xi_ji = -xi_ij), so that lists built with newton on and off compare.
Springs springs_of(LAMMPS* lmp, LAMMPS_NS::Pair* pair, const std::string& fix_id) {
  Springs out;
  const int ifix = lmp->modify->find_fix(fix_id);
  if (ifix < 0) return out;
  auto* fix = dynamic_cast<LAMMPS_NS::FixNeighHistory*>(lmp->modify->fix[ifix]);
  auto* list = pair->list;
  auto* tag = lmp->atom->tag;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (!fix->firstflag[i][jj]) continue;
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      const double* h = &fix->firstvalue[i][3 * jj];
      const double s = tag[i] < tag[j] ? 1.0 : -1.0;
      out[{std::min(tag[i], tag[j]), std::max(tag[i], tag[j])}] = {s * h[0], s * h[1], s * h[2]};
    }
  }
  return out;
}

double max_abs(const Loads& l) {
  double m = 0;
  for (const auto& [id, v] : l)
    for (double c : v) m = std::max(m, std::abs(c));
  return m;
}
double max_difference(const Loads& a, const Loads& b) {
  double m = 0;
  for (const auto& [id, v] : a)
    for (int k = 0; k < 6; k++) m = std::max(m, std::abs(v[k] - b.at(id)[k]));
  return m;
}
double max_abs(const Springs& s) {
  double m = 0;
  for (const auto& [key, v] : s)
    for (double c : v) m = std::max(m, std::abs(c));
  return m;
}
// Largest difference of two spring sets; a pair in one set only counts with its size.
double max_difference(const Springs& a, const Springs& b) {
  double m = 0;
  for (const auto& [key, v] : a) {
    const auto it = b.find(key);
    for (int k = 0; k < 3; k++)
      m = std::max(m, std::abs(v[k] - (it == b.end() ? 0.0 : it->second[k])));
  }
  for (const auto& [key, v] : b)
    if (!a.count(key))
      for (double c : v) m = std::max(m, std::abs(c));
  return m;
}

// A compressed bidisperse packing: 100 + 100 spheres of radii 1.4 and 1 placed at
// random at phi = 0.55 and relaxed (pair granular + fix viscous), then both radii grown
// by 3 % (phi = 0.60): about 350 touching pairs, which push apart and slide under shear.
const std::string& packing_file() {
  static std::string path;
  if (!path.empty()) return path;
  path = "/tmp/rheo_test_clm_packing_" + std::to_string(getpid()) + ".data";
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(14.18, 0, 100, 2000));
  l.cmds({"set type 1 diameter 2.884", "set type 2 diameter 2.06",
          "set type 1 density 1", "set type 2 density 1", "write_data " + path});
  return path;
}

const std::vector<std::string> kSceneStart = {"atom_style sphere",
                                              "comm_modify mode single vel yes"};
// The seed's integration (in.run) at a rate that shears the packing by 0.1 in 1000 steps.
// The counts of compute c (granular/clm scenes) are printed, so that they are tallied.
std::vector<std::string> shear(Lmp& l) {
  const bool counts = l.lmp->modify->find_compute("c") >= 0;
  return {"compute p all pressure NULL pair",
          std::string("thermo_style custom step c_p[1] c_p[4]") +
              (counts ? " c_c[1] c_c[2] c_c[3]" : ""),
          "thermo 100", "timestep 0.0001", "fix 1 all nve/sphere",
          "fix 2 all deform 1 xy erate 1 remap v"};
}

State state_of(Lmp& l, const std::string& fix_id, LAMMPS_NS::Pair* pair = nullptr) {
  State s;
  s.loads = loads_of(l.lmp);
  auto* modify = l.lmp->modify;
  auto* p = modify->compute[modify->find_compute("p")];
  p->compute_vector();
  for (int k = 0; k < 6; k++) s.virial[k] = p->vector[k];
  s.springs = springs_of(l.lmp, pair ? pair : l.lmp->force->pair, fix_id);
  const int ic = modify->find_compute("c");
  if (ic >= 0) {
    modify->compute[ic]->compute_vector();
    for (int k = 0; k < 3; k++) s.counts[k] = modify->compute[ic]->vector[k];
  }
  return s;
}

// The packing sheared for `steps` steps with the given pair lines.
State sheared(const std::string& newton, const std::vector<std::string>& pair_lines,
              const std::string& fix_id, int steps = 1000) {
  Lmp l;
  l.cmds(kSceneStart);
  l.cmds({"newton " + newton, "read_data " + packing_file()});
  l.cmds(pair_lines);
  l.cmds(shear(l));
  l.cmd("run " + std::to_string(steps));
  return state_of(l, fix_id);
}

const char* kGranularFix = "NEIGH_HISTORY_GRANULAR";
const char* kClmFix = LAMMPS_NS::PairGranularCLM::history_fix_id;

std::vector<std::string> granular(const std::string& coeffs) {
  return {"pair_style granular", "pair_coeff * * " + coeffs};
}
std::vector<std::string> clm(const std::string& coeffs) {
  return {"pair_style granular/clm", "pair_coeff * * " + coeffs,
          "compute c all pair granular/clm"};
}

void expect_identical(const State& a, const State& b) {
  ASSERT_EQ(a.loads.size(), 200u);
  EXPECT_EQ(max_difference(a.loads, b.loads), 0.0);
  for (int k = 0; k < 6; k++) EXPECT_EQ(a.virial[k], b.virial[k]) << "virial " << k;
  EXPECT_EQ(a.springs.size(), b.springs.size());
  EXPECT_EQ(max_difference(a.springs, b.springs), 0.0);
}

void expect_round_off(const State& a, const State& b) {
  ASSERT_EQ(a.loads.size(), 200u);
  std::printf("loads: max |diff| %.3g of max %.3g; springs: %.3g of %.3g\n",
              max_difference(a.loads, b.loads), max_abs(a.loads),
              max_difference(a.springs, b.springs), max_abs(a.springs));
  EXPECT_LT(max_difference(a.loads, b.loads), 1e-10 * max_abs(a.loads));
  for (int k = 0; k < 6; k++)
    EXPECT_NEAR(a.virial[k], b.virial[k], 1e-10 * std::abs(a.virial[0])) << "virial " << k;
  EXPECT_EQ(a.springs.size(), b.springs.size());
  EXPECT_LT(max_difference(a.springs, b.springs), 1e-10 * max_abs(a.springs));
  for (int k = 0; k < 3; k++) EXPECT_EQ(a.counts[k], b.counts[k]) << "count " << k;
}

TEST(PairGranularClm, FclZeroIsPairGranularBitForBit) {
  // The same statements in the same order as pair granular's hooke / viscoelastic /
  // linear_history path, and the cap mu (|F| - 0) = mu |F| exactly: so equal to the last
  // bit after 1000 steps (any difference in rounding would grow through the contacts'
  // dynamics). Without damping (the seed's pair line) and with both dampings on.
  for (const auto& [damp_n, damp_t] : {std::pair<std::string, std::string>{"0", "0"},
                                        std::pair<std::string, std::string>{"100", "0.5"}}) {
    SCOPED_TRACE("damp_n " + damp_n + ", damp_t " + damp_t);
    const State g = sheared("off", granular("hooke 10000 " + damp_n +
                                            " tangential linear_history 7000 " + damp_t + " 0.1"),
                            kGranularFix);
    const State c = sheared("off", clm("10000 " + damp_n + " 7000 " + damp_t + " 0.1 0"), kClmFix);
    expect_identical(g, c);
    // The scene exercises every branch: contacts, springs, and sliding ones.
    EXPECT_GT(c.counts[1], 100);
    EXPECT_EQ(c.counts[0], c.counts[1]);    // F_CL = 0: every touching pair is frictional
    EXPECT_GT(c.counts[2], 10);
    EXPECT_GT(max_abs(c.springs), 1e-4);
    EXPECT_GT(std::abs(c.virial[3]), 1.0);
  }
}

TEST(PairGranularClm, FclZeroInHybridOverlayWithLubricationIsGranular) {
  // templates/in.run's pair line with granular replaced by granular/clm: the same loads,
  // stress and springs, bit for bit, over 1000 steps; and `compute pair granular/clm`
  // reads the counts of the sub-style.
  const std::string lub = "lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0";
  Lmp lg, lc;
  for (Lmp* l : {&lg, &lc}) {
    l->cmds(kSceneStart);
    l->cmds({"newton off", "read_data " + packing_file()});
  }
  lg.cmds({"pair_style hybrid/overlay granular " + lub,
           "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
           "pair_coeff * * lubricate/bmpoly"});
  lc.cmds({"pair_style hybrid/overlay granular/clm " + lub,
           "pair_coeff * * granular/clm 10000 0 7000 0 0.1 0", "pair_coeff * * lubricate/bmpoly",
           "compute c all pair granular/clm"});
  for (Lmp* l : {&lg, &lc}) {
    l->cmds(shear(*l));
    l->cmd("run 1000");
  }
  auto sub = [](Lmp& l, const char* style) { return l.lmp->force->pair_match(style, 1, 0); };
  const State g = state_of(lg, kGranularFix, sub(lg, "granular"));
  const State c = state_of(lc, kClmFix, sub(lc, "granular/clm"));
  expect_identical(g, c);
  EXPECT_GT(c.counts[1], 100);
  EXPECT_GT(max_abs(c.springs), 1e-4);
}

TEST(PairGranularClm, NewtonOnAndOffAgree) {
  // With F_CL = 300 (about 2/3 of the contacts frictional) the same physics computed in
  // another order (newton on sums ghost loads by reverse communication), over 1000 steps:
  // round-off (measured: 6e-14 of the largest load, 2e-14 of the largest spring), within
  // 1e-10 of the largest value (a pair missed or counted twice would be O(1)).
  const auto lines = clm("10000 0 7000 0 0.1 300");
  const State off = sheared("off", lines, kClmFix);
  const State on = sheared("on", lines, kClmFix);
  ASSERT_GT(off.counts[1] - off.counts[0], 20);    // some contacts are below F_CL
  ASSERT_GT(off.counts[0], 20);
  expect_round_off(off, on);
}

// The springs through a restart file written at step 500: a new instance reads it (pair
// coefficients from the file, springs from fix NEIGH_HISTORY's per-atom data) and runs 500
// more steps. Its result is that of the first instance running on, to round-off: the
// restarted instance holds its atoms (and so sums its pairs) in another order. Newton on
// against off, the same kind of change, moves the loads by 6e-14 relative over 1000
// steps: we allow 1e-10 of the largest value (a lost or wrong spring changes them at O(1)).
// - Without fix deform, the file comes from `restart 500` during one run of 1000 steps
//   (as templates/in.run writes them), and that run is the reference.
// - Under the seed's shear the reference is 500 + 500 steps in one instance, the file
//   written in between: a new run's setup evaluates the forces with ghost images shifted
//   by the current tilt, one step ahead of what the uninterrupted step 500 used; that
//   moves pair granular's stress as well (by 6e-4 at step 500, 5e-7 at step 1000), a
//   property of split runs, not of restarts. The file is written with `noinit`: LAMMPS
//   29 Sep 2021's write_restart command otherwise re-sorts the ghost atoms (init, pbc,
//   exchange, borders) and only then has fix NEIGH_HISTORY copy its springs from the
//   neighbour list, whose ghost indices are then stale: partners of pairs across a
//   periodic boundary get other atoms' IDs and their springs are lost (pair granular's
//   too; seen here as soon as an atom was wrapped since the last reneighbouring).
State restarted_run(bool deform, State* reference) {
  const std::string base = "/tmp/rheo_test_clm_" + std::to_string(getpid()) + ".restart";
  const std::string restart = deform ? base : base + ".500";
  const auto lines = clm("10000 0 7000 0 0.1 300");
  auto integration = [deform](Lmp& l) {
    auto out = shear(l);
    if (!deform) out.pop_back();
    return out;
  };
  {
    Lmp l;
    l.cmds(kSceneStart);
    l.cmds({"newton off", "read_data " + packing_file()});
    l.cmds(lines);
    l.cmds(integration(l));
    if (deform) {
      l.cmd("run 500");
      EXPECT_GT(max_abs(springs_of(l.lmp, l.lmp->force->pair, kClmFix)), 1e-4);
      l.cmds({"write_restart " + restart + " noinit", "run 500"});
    } else {
      l.cmds({"restart 500 " + base + ".*", "run 1000"});
    }
    *reference = state_of(l, kClmFix);
  }
  Lmp l;
  l.cmds({"read_restart " + restart, "comm_modify mode single vel yes", "newton off",
          "compute c all pair granular/clm"});
  EXPECT_EQ(l.lmp->update->ntimestep, 500);
  l.cmds(integration(l));
  l.cmd("run 500");
  std::remove(restart.c_str());
  std::remove((base + ".1000").c_str());
  return state_of(l, kClmFix);
}


TEST(PairGranularClm, SpringsSurviveARestartFile) {
  State whole;
  const State restarted = restarted_run(false, &whole);
  expect_round_off(whole, restarted);
  EXPECT_GT(max_abs(whole.springs), 1e-4);
  EXPECT_GT(whole.counts[1] - whole.counts[0], 20);    // frictionless contacts, too
}

TEST(PairGranularClm, SpringsSurviveARestartFileUnderShear) {
  State split;
  const State restarted = restarted_run(true, &split);
  expect_round_off(split, restarted);
}

// ---- the critical load rule on two spheres ------------------------------------------
//
// Two spheres of radius 1, centres 2 - delta apart along x, held in place (no integrator:
// positions and velocities stay as set); sphere 1 moves at u along y, so the spring grows
// by u dt per step, xi = n u dt after `run n`. Normal force kn delta on sphere 1 along -x;
// tangential force on sphere 1: -kt xi along y while kt xi < mu (kn delta - F_CL), then
// -mu (kn delta - F_CL) with xi = mu (kn delta - F_CL) / kt; none when kn delta < F_CL.
constexpr double kKn = 1000, kKt = 800, kMu = 0.5, kDelta = 0.01, kU = 0.2, kDt = 1e-3;

struct Pair2 {
  Lmp l;
  explicit Pair2(double fcl) {
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "boundary p p p",
            "region reg block 0 10 0 10 0 10 units box", "create_box 1 reg",
            "create_atoms 1 single 4 5 5 units box",
            "create_atoms 1 single " + std::to_string(6 - kDelta) + " 5 5 units box",
            "set type 1 diameter 2", "set type 1 density 1", "velocity all set 0 0 0",
            "set atom 1 vx 0 vy " + std::to_string(kU) + " vz 0", "pair_style granular/clm"});
    coeff(fcl);
    l.cmds({"compute c all pair granular/clm", "thermo_style custom step c_c[1]",
            "thermo 1", "timestep " + std::to_string(kDt)});
  }
  void coeff(double fcl) {
    l.cmd("pair_coeff * * " + std::to_string(kKn) + " 0 " + std::to_string(kKt) + " 0 " +
          std::to_string(kMu) + " " + std::to_string(fcl));
  }
  int index(int id) const {    // no atom map in this scene: search the two atoms
    for (int i = 0; i < l.lmp->atom->nlocal; i++)
      if (l.lmp->atom->tag[i] == id) return i;
    return -1;
  }
  const double* f(int id) const { return l.lmp->atom->f[index(id)]; }
  const double* torque(int id) const { return l.lmp->atom->torque[index(id)]; }
  // The spring of the pair seen from atom 1.
  std::array<double, 3> spring() const {
    const Springs s = springs_of(l.lmp, l.lmp->force->pair, kClmFix);
    const auto it = s.find({1, 2});
    return it == s.end() ? std::array<double, 3>{0, 0, 0} : it->second;
  }
  std::array<double, 3> counts() {
    auto* c = l.lmp->modify->compute[l.lmp->modify->find_compute("c")];
    c->compute_vector();
    return {c->vector[0], c->vector[1], c->vector[2]};
  }
};

// Tolerance of the two-sphere checks: the positions carry 1e-16 relative round-off
// (delta = 0.01 from 6 - 0.01), the forces ~1e-13 relative to their size.
constexpr double kRel = 1e-10;

TEST(PairGranularClmTwoSpheres, BelowTheCriticalLoadNoFrictionAndNoSpring) {
  const double fn = kKn * kDelta;    // 10
  Pair2 p(1.5 * fn);
  p.l.cmd("run 50");
  EXPECT_NEAR(p.f(1)[0], -fn, kRel * fn);    // the normal force is untouched
  EXPECT_EQ(p.f(1)[1], 0.0);
  EXPECT_EQ(p.f(1)[2], 0.0);
  EXPECT_EQ(p.torque(1)[2], 0.0);
  EXPECT_EQ(p.spring(), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(p.counts(), (std::array<double, 3>{0, 1, 0}));    // touching, not frictional
}

TEST(PairGranularClmTwoSpheres, AboveTheCriticalLoadSpringThenCap) {
  const double fn = kKn * kDelta, fcl = 0.4 * fn;    // cap mu (fn - fcl) = 3
  const double cap = kMu * (fn - fcl);
  Pair2 p(fcl);
  // 10 steps: xi = 10 u dt = 2e-3, kt xi = 1.6 < 3: the spring force.
  p.l.cmd("run 10");
  const double xi = 10 * kU * kDt;
  EXPECT_NEAR(p.spring()[1], xi, kRel * xi);
  EXPECT_NEAR(p.f(1)[1], -kKt * xi, kRel * kKt * xi);
  EXPECT_NEAR(p.f(1)[0], -fn, kRel * fn);
  // torque on sphere 1: -(r - delta/2) (n x F_t), n = -x: along +z... with F_t along -y
  EXPECT_NEAR(p.torque(1)[2], (1 - kDelta / 2) * -kKt * xi, kRel * kKt * xi);
  EXPECT_NEAR(p.torque(2)[2], (1 - kDelta / 2) * -kKt * xi, kRel * kKt * xi);
  EXPECT_NEAR(p.f(2)[1], kKt * xi, kRel * kKt * xi);
  EXPECT_EQ(p.counts(), (std::array<double, 3>{1, 1, 0}));
  // 30 steps in all: kt xi would be 4.8 > 3: capped, the spring shortened to cap / kt.
  p.l.cmd("run 20");
  EXPECT_NEAR(p.f(1)[1], -cap, kRel * cap);
  EXPECT_NEAR(p.spring()[1], cap / kKt, kRel * cap / kKt);
  EXPECT_EQ(p.counts(), (std::array<double, 3>{1, 1, 1}));
}

TEST(PairGranularClmTwoSpheres, CapIsMuTimesTheExcessLoad) {
  // Same displacement, three critical loads: the sliding force is mu (fn - F_CL), so it
  // falls linearly to zero at F_CL = fn (not mu fn, the cap of some papers).
  const double fn = kKn * kDelta;
  for (const double fcl : {0.0, 0.25 * fn, 0.75 * fn}) {
    Pair2 p(fcl);
    p.l.cmd("run 100");    // kt xi = 16 > mu fn = 5: sliding in every case
    EXPECT_NEAR(p.f(1)[1], -kMu * (fn - fcl), kRel * fn) << "F_CL = " << fcl;
  }
}

TEST(PairGranularClmTwoSpheres, SpringIsResetWhenTheLoadFallsBelow) {
  // Frictional for 5 steps (xi = 5 u dt), then F_CL raised above the load for one step
  // (spring zeroed), then lowered again: the spring starts from zero, so after 3 more
  // steps xi = 3 u dt, not 9 u dt.
  const double fn = kKn * kDelta;
  Pair2 p(0.2 * fn);
  p.l.cmd("run 5");
  ASSERT_NEAR(p.spring()[1], 5 * kU * kDt, kRel);
  p.coeff(2 * fn);
  p.l.cmd("run 1");
  EXPECT_EQ(p.spring(), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(p.f(1)[1], 0.0);
  p.coeff(0.2 * fn);
  p.l.cmd("run 3");
  EXPECT_NEAR(p.spring()[1], 3 * kU * kDt, kRel);
  EXPECT_NEAR(p.f(1)[1], -kKt * 3 * kU * kDt, kRel * fn);
}

// ---- refusals: a LAMMPS error ends the process, so they run as subprocesses ----------


// Two touching spheres of two types, the given pair_coeff lines, one step.
std::string scene(const std::string& coeff_lines,
                  const std::string& pair_style = "pair_style granular/clm") {
  return "atom_style sphere\ncomm_modify vel yes\nboundary p p p\n"
         "region reg block 0 10 0 10 0 10 units box\ncreate_box 2 reg\n"
         "create_atoms 1 single 4 5 5 units box\ncreate_atoms 2 single 5.9 5 5 units box\n"
         "set group all diameter 2\n" + pair_style + "\n" + coeff_lines +
         "\nfix 1 all nve/sphere\nrun 1\n";
}

void expect_refused(const std::string& coeff_lines, const std::string& message,
                    const std::string& pair_style = "pair_style granular/clm") {
  std::string out;
  EXPECT_NE(run_lmp(scene(coeff_lines, pair_style), &out), 0) << out;
  EXPECT_NE(out.find("ERROR: " + message), std::string::npos) << out;
}

TEST(PairGranularClmRefusals, BinaryRunsTheScene) {
  std::string out;
  EXPECT_EQ(run_lmp(scene("pair_coeff * * 1000 0 800 0 0.5 2"), &out), 0) << out;
}

TEST(PairGranularClmRefusals, NegativeCoefficientsAreRefused) {
  expect_refused("pair_coeff * * 1000 0 800 0 0.5 -1",
                 "Illegal pair_coeff granular/clm F_CL = -1: must be >= 0");
  expect_refused("pair_coeff * * 1000 0 800 0 -0.5 2",
                 "Illegal pair_coeff granular/clm mu = -0.5: must be >= 0");
  expect_refused("pair_coeff * * -1000 0 800 0 0.5 2",
                 "Illegal pair_coeff granular/clm kn = -1000: must be > 0");
  expect_refused("pair_coeff * * 1000 0 0 0 0.5 2",
                 "Illegal pair_coeff granular/clm kt = 0: must be > 0");
  expect_refused("pair_coeff * * 1000 -1 800 0 0.5 2",
                 "Illegal pair_coeff granular/clm damp_n = -1: must be >= 0");
}

TEST(PairGranularClmRefusals, MissingCoefficientsAreRefused) {
  expect_refused("pair_coeff * * 1000 0 800 0 0.5",
                 "Incorrect args for pair coefficients: pair_coeff I J kn damp_n kt damp_t mu "
                 "F_CL for granular/clm needs 6 numbers, got 5");
  // type 2 never given: nothing to mix from
  expect_refused("pair_coeff 1 1 1000 0 800 0 0.5 2", "All pair coeffs are not set");
}

TEST(PairGranularClmRefusals, SettingsAndASecondInstanceAreRefused) {
  expect_refused("pair_coeff * * 1000 0 800 0 0.5 2",
                 "Illegal pair_style granular/clm command: it takes no arguments",
                 "pair_style granular/clm 0.5");
  // the springs' fix has one fixed ID (restart files): one instance per simulation
  expect_refused("", "pair_style granular/clm can be used once per simulation only",
                 "pair_style hybrid/overlay granular/clm granular/clm");
}



}  // namespace
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::remove(("/tmp/rheo_test_clm_packing_" + std::to_string(getpid()) + ".data").c_str());
  MPI_Finalize();
  return result;
}
