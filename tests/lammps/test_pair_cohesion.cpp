// pair_style cohesion (docs/physics.md, "Adhesion: pair_style cohesion") inside real LAMMPS
// instances: two spheres of each type pair against the analytic force, energy and pair
// virial, inside, outside and overlapping; a 200-sphere packing's forces and virial
// against a direct sum over pairs computed here; newton on and off; coefficients
// through a restart file; the refusals (subprocesses: any LAMMPS error ends the process);
// and what the model does: an isolated bond with contacts settles at overlap F/k_n, and
// in a sheared packing adhesion raises eta_r and makes it fall with the rate.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "atom.h"
#include "domain.h"
#include "force.h"
#include "lammps_test_instance.h"
#include "pair.h"
#include "update.h"

namespace {
using rheo::test::Lmp;
using rheo::test::run_lmp;

constexpr double kLarge = 1.4, kSmall = 1.0;    // the seed's radii, types 1 and 2
constexpr double kFa = 2.5, kHa = 0.01;         // force scale (two small spheres), range

// F_a times the pair's reduced radius over that of two small spheres (a = 1).
double pair_force(double ai, double aj) {
  return kFa * 2 * ai * aj / ((ai + aj) * kSmall);
}

// Two spheres of types ti, tj (radii 1.4, 1), at surface gap `gap` along the direction
// (1, 2, 2)/3 (off the axes, so that all virial components show), at rest; pair_style
// cohesion alone (or with `extra` sub-styles), evaluated by `run 0`.
struct Two {
  Lmp l;
  double ai, aj, r, n[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3};
  Two(int ti, int tj, double gap, const std::string& newton = "off") {
    ai = ti == 1 ? kLarge : kSmall;
    aj = tj == 1 ? kLarge : kSmall;
    r = ai + aj + gap;
    const double x0 = 5, y0 = 5, z0 = 5;
    char pos[200];
    std::snprintf(pos, sizeof(pos), "%.17g %.17g %.17g", x0 + r * n[0], y0 + r * n[1],
                  z0 + r * n[2]);
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
            "boundary p p p", "region reg block 0 20 0 20 0 20 units box", "create_box 2 reg",
            "create_atoms " + std::to_string(ti) + " single 5 5 5 units box",
            "create_atoms " + std::to_string(tj) + " single " + pos + " units box",
            "set atom 1 diameter " + std::to_string(2 * ai),
            "set atom 2 diameter " + std::to_string(2 * aj), "set group all density 1",
            "pair_style cohesion 1", "pair_coeff * * " + fmt(kFa) + " " + fmt(kHa),
            "compute p all pressure NULL pair", "compute c all pair cohesion",
            "thermo_style custom step c_p[1] c_c c_c[1]", "thermo_modify norm no",
            "run 0"});
    // the centre distance as LAMMPS holds it (the positions are rounded)
    const double* x1 = l.lmp->atom->x[index(1)];
    const double* x2 = l.lmp->atom->x[index(2)];
    r = std::sqrt((x2[0] - x1[0]) * (x2[0] - x1[0]) + (x2[1] - x1[1]) * (x2[1] - x1[1]) +
                  (x2[2] - x1[2]) * (x2[2] - x1[2]));
    for (int k = 0; k < 3; k++) n[k] = (x2[k] - x1[k]) / r;
  }
  static std::string fmt(double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return buf;
  }
  int index(int id) const {
    for (int i = 0; i < l.lmp->atom->nlocal; i++)
      if (l.lmp->atom->tag[i] == id) return i;
    return -1;
  }
  const double* f(int id) const { return l.lmp->atom->f[index(id)]; }
  std::array<double, 6> pressure() {
    auto* p = l.compute("p");
    p->compute_vector();
    return {p->vector[0], p->vector[1], p->vector[2], p->vector[3], p->vector[4], p->vector[5]};
  }
  double energy() { return l.compute("c")->compute_scalar(); }
  double bonds() {
    auto* c = l.compute("c");
    c->compute_vector();
    return c->vector[0];
  }
};

// Forces: F (a constant) times the unit vector, from positions rounded to 1e-16: the
// direction carries ~1e-16 relative error, so 1e-14 of |F| per component.
constexpr double kRel = 1e-14;

TEST(PairCohesionTwoSpheres, ForceIsTheScaledFaAlongTheLineOfCentres) {
  const std::vector<std::pair<int, int>> type_pairs = {{1, 1}, {1, 2}, {2, 1}, {2, 2}};
  for (const auto& [ti, tj] : type_pairs)
    for (const double gap : {-0.02, -0.001, 0.0, 0.002, 0.0099}) {
      SCOPED_TRACE("types " + std::to_string(ti) + " " + std::to_string(tj) + ", gap " +
                   std::to_string(gap));
      Two t(ti, tj, gap);
      const double F = pair_force(t.ai, t.aj);
      for (int k = 0; k < 3; k++) {
        EXPECT_NEAR(t.f(1)[k], F * t.n[k], kRel * F) << k;    // towards the other sphere
        EXPECT_NEAR(t.f(2)[k], -F * t.n[k], kRel * F) << k;
      }
      // pair virial: P_ab = sum r_a F_b / V with F the force on 1 from 2 and r = x1 - x2:
      // -r F n_a n_b / V for an attraction
      const double V = 20.0 * 20 * 20;
      const auto p = t.pressure();
      const int a[6] = {0, 1, 2, 0, 0, 1}, b[6] = {0, 1, 2, 1, 2, 2};
      for (int k = 0; k < 6; k++) {
        const double expected = -t.r * F * t.n[a[k]] * t.n[b[k]] / V;
        EXPECT_NEAR(p[k], expected, 1e-13 * t.r * F / V) << "virial " << k;
      }
      // E = F (h - h_a): h = r - a_i - a_j loses ~1e-16 r to cancellation
      const double h = t.r - t.ai - t.aj;
      EXPECT_NEAR(t.energy(), F * (h - kHa), 1e-14 * F * t.r);
      EXPECT_EQ(t.bonds(), 1.0);
    }
}

TEST(PairCohesionTwoSpheres, NothingAtAndBeyondTheRange) {
  for (const auto& [ti, tj] : std::vector<std::pair<int, int>>{{1, 1}, {1, 2}, {2, 2}})
    for (const double gap : {0.0101, 0.011, 0.05, 0.3}) {
      SCOPED_TRACE("types " + std::to_string(ti) + " " + std::to_string(tj) + ", gap " +
                   std::to_string(gap));
      Two t(ti, tj, gap);
      for (int k = 0; k < 3; k++) EXPECT_EQ(t.f(1)[k], 0.0);
      for (double p : t.pressure()) EXPECT_EQ(p, 0.0);
      EXPECT_EQ(t.energy(), 0.0);
      EXPECT_EQ(t.bonds(), 0.0);
    }
}

TEST(PairCohesionTwoSpheres, NewtonOnIsNewtonOff) {
  // One pair: the same operations, both atoms owned: equal bit for bit.
  for (const double gap : {-0.001, 0.005}) {
    Two off(1, 2, gap, "off"), on(1, 2, gap, "on");
    for (int id : {1, 2})
      for (int k = 0; k < 3; k++) EXPECT_EQ(off.f(id)[k], on.f(id)[k]);
    EXPECT_EQ(off.pressure(), on.pressure());
    EXPECT_EQ(off.energy(), on.energy());
  }
}

// ---- a packing: the loop against a direct sum, newton on/off, restart ----------------

// 100 + 100 spheres (radii 1.4, 1) at phi = 0.5, relaxed with pair granular (the shared
// test packing). With the range h_a = 0.2 (20x the default) about 300 pairs are within
// range, many across periodic boundaries.
constexpr double kPackingRange = 0.2;
const std::string& packing_file() {
  static std::string path;
  if (!path.empty()) return path;
  path = rheo::test::temp_path("cohesion", "packing.data");
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(14.6381, 0, 100, 5000));
  l.cmd("write_data " + path);
  return path;
}

using Forces = std::map<int, std::array<double, 3>>;
Forces forces_of(LAMMPS_NS::LAMMPS* lmp) {
  Forces out;
  auto* atom = lmp->atom;
  for (int i = 0; i < atom->nlocal; i++)
    out[atom->tag[i]] = {atom->f[i][0], atom->f[i][1], atom->f[i][2]};
  return out;
}
double max_abs(const Forces& a) {
  double m = 0;
  for (const auto& [id, v] : a)
    for (double c : v) m = std::max(m, std::abs(c));
  return m;
}
double max_difference(const Forces& a, const Forces& b) {
  double m = 0;
  for (const auto& [id, v] : a)
    for (int k = 0; k < 3; k++) m = std::max(m, std::abs(v[k] - b.at(id)[k]));
  return m;
}

void start_packing(Lmp& l, const std::string& newton, const std::string& coeff) {
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
          "read_data " + packing_file(), "pair_style cohesion 1", "pair_coeff " + coeff,
          "compute p all pressure NULL pair", "compute c all pair cohesion",
          "thermo_style custom step c_p[1] c_c[1]", "thermo_modify norm no"});
}

TEST(PairCohesionPacking, ForcesAndVirialAreTheDirectSumOverPairs) {
  Lmp l;
  start_packing(l, "off", "* * 2.5 " + std::to_string(kPackingRange));
  l.cmd("run 0");
  const Forces lammps = forces_of(l.lmp);
  auto* atom = l.lmp->atom;
  auto* domain = l.lmp->domain;
  Forces direct;
  std::array<double, 6> virial{};
  int bonds = 0;
  for (int i = 0; i < atom->nlocal; i++) direct[atom->tag[i]] = {0, 0, 0};
  for (int i = 0; i < atom->nlocal; i++)
    for (int j = i + 1; j < atom->nlocal; j++) {
      double d[3] = {atom->x[i][0] - atom->x[j][0], atom->x[i][1] - atom->x[j][1],
                     atom->x[i][2] - atom->x[j][2]};
      domain->minimum_image(d);
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double ai = atom->radius[i], aj = atom->radius[j];
      if (r - ai - aj >= kPackingRange) continue;
      bonds++;
      const double F = 2.5 * 2 * ai * aj / (ai + aj);
      for (int k = 0; k < 3; k++) {
        direct[atom->tag[i]][k] -= F * d[k] / r;
        direct[atom->tag[j]][k] += F * d[k] / r;
      }
      const int a[6] = {0, 1, 2, 0, 0, 1}, b[6] = {0, 1, 2, 1, 2, 2};
      for (int k = 0; k < 6; k++) virial[k] -= d[a[k]] * d[b[k]] * F / r;
    }
  ASSERT_GT(bonds, 100);
  l.compute("c")->compute_vector();
  EXPECT_EQ(l.compute("c")->vector[0], bonds);
  // sums of up to ~10 terms in another order: 1e-13 of the largest force
  EXPECT_LT(max_difference(lammps, direct), 1e-13 * max_abs(direct));
  auto* p = l.compute("p");
  p->compute_vector();
  const double V = domain->xprd * domain->yprd * domain->zprd;
  for (int k = 0; k < 6; k++)
    EXPECT_NEAR(p->vector[k], virial[k] / V, 1e-12 * std::abs(virial[0] / V)) << k;
}

// The packing sheared with granular + cohesion for `steps` steps.
struct Sheared {
  Forces forces;
  std::array<double, 6> virial{};
  double bonds = 0;
};
Sheared sheared(const std::string& newton, int steps) {
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton " + newton,
          "read_data " + packing_file(), "pair_style hybrid/overlay granular cohesion 1",
          "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
          "pair_coeff * * cohesion 10 " + std::to_string(kPackingRange),
          "compute p all pressure NULL pair", "compute c all pair cohesion",
          "thermo_style custom step c_p[1] c_c[1]", "thermo 100", "thermo_modify norm no",
          "timestep 0.0001", "fix 1 all nve/sphere", "fix 2 all deform 1 xy erate 1 remap v",
          "run " + std::to_string(steps)});
  Sheared s;
  s.forces = forces_of(l.lmp);
  auto* p = l.compute("p");
  p->compute_vector();
  for (int k = 0; k < 6; k++) s.virial[k] = p->vector[k];
  l.compute("c")->compute_vector();
  s.bonds = l.compute("c")->vector[0];
  return s;
}

TEST(PairCohesionPacking, NewtonOnAndOffAgree) {
  // 1000 sheared steps: the same physics summed in another order (ghost forces by reverse
  // communication): round-off, grown by the dynamics; 1e-10 of the largest force (a pair
  // missed or counted twice would be O(1)). The bond count is exact (whole pairs).
  const Sheared off = sheared("off", 1000), on = sheared("on", 1000);
  std::printf("newton on/off: max |diff| %.3g of max %.3g; bonds %g\n",
              max_difference(off.forces, on.forces), max_abs(off.forces), off.bonds);
  ASSERT_GT(off.bonds, 100);
  EXPECT_EQ(off.bonds, on.bonds);
  EXPECT_LT(max_difference(off.forces, on.forces), 1e-10 * max_abs(off.forces));
  for (int k = 0; k < 6; k++)
    EXPECT_NEAR(off.virial[k], on.virial[k], 1e-10 * std::abs(off.virial[0])) << k;
}

TEST(PairCohesionPacking, RestartKeepsTheCoefficients) {
  // pair_style cohesion alone (hybrid restart files keep no sub-style coefficients): a
  // reference radius other than 1 and per-type-pair coefficients, one pair mixed; the
  // forces of the restarted instance are the writer's to round-off: the same pairs summed
  // in another order (the restarted instance holds its atoms sorted otherwise; measured
  // 4e-15 of the largest force). A lost or default coefficient would change them at O(1).
  const std::string file = rheo::test::temp_path("cohesion", "coeffs.restart");
  Forces written;
  {
    Lmp l;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "read_data " + packing_file(), "pair_style cohesion 1.3",
            "pair_coeff 1 1 2.5 0.2", "pair_coeff 2 2 1.5 0.15", "run 0"});
    written = forces_of(l.lmp);
    l.cmd("write_restart " + file);
  }
  Lmp l;
  l.cmds({"read_restart " + file, "run 0"});
  std::remove(file.c_str());
  ASSERT_GT(max_abs(written), 0.5);
  EXPECT_LT(max_difference(written, forces_of(l.lmp)), 1e-13 * max_abs(written));
}

// ---- refusals --------------------------------------------------------------------------

std::string scene(const std::string& pair_lines) {
  return "atom_style sphere\ncomm_modify vel yes\nboundary p p p\n"
         "region reg block 0 10 0 10 0 10 units box\ncreate_box 2 reg\n"
         "create_atoms 1 single 4 5 5 units box\ncreate_atoms 2 single 6.005 5 5 units box\n"
         "set group all diameter 2\n" + pair_lines + "\nfix 1 all nve/sphere\nrun 1\n";
}
void expect_refused(const std::string& pair_lines, const std::string& message) {
  std::string out;
  EXPECT_NE(run_lmp(scene(pair_lines), &out), 0) << out;
  EXPECT_NE(out.find("ERROR: " + message), std::string::npos) << out;
}

TEST(PairCohesionRefusals, BinaryRunsTheScene) {
  std::string out;
  EXPECT_EQ(run_lmp(scene("pair_style cohesion 1\npair_coeff * * 2 0.01"), &out), 0) << out;
}

TEST(PairCohesionRefusals, BadCoefficientsAreRefused) {
  expect_refused("pair_style cohesion 1\npair_coeff * * -2 0.01",
                 "Illegal pair_coeff cohesion F_a = -2: must be >= 0");
  expect_refused("pair_style cohesion 1\npair_coeff * * 2 0",
                 "Illegal pair_coeff cohesion h_a = 0: must be > 0");
  expect_refused("pair_style cohesion 1\npair_coeff * * 2 -0.01",
                 "Illegal pair_coeff cohesion h_a = -0.01: must be > 0");
  // LAMMPS's number parser already refuses nan (our std::isfinite check is a second net)
  expect_refused("pair_style cohesion 1\npair_coeff * * 2 nan",
                 "Expected floating point parameter instead of 'nan'");
  expect_refused("pair_style cohesion 1\npair_coeff * * 2",
                 "Incorrect args for pair coefficients: pair_coeff I J F_a h_a for cohesion "
                 "needs 2 numbers, got 1");
  expect_refused("pair_style cohesion 1\npair_coeff * * 2 0.01 3",
                 "Incorrect args for pair coefficients: pair_coeff I J F_a h_a for cohesion "
                 "needs 2 numbers, got 3");
  expect_refused("pair_style cohesion 1\npair_coeff 1 1 2 0.01", "All pair coeffs are not set");
}

TEST(PairCohesionRefusals, BadSettingsAreRefused) {
  expect_refused("pair_style cohesion\npair_coeff * * 2 0.01",
                 "Illegal pair_style cohesion command: pair_style cohesion a needs 1 number "
                 "(the reference radius), got 0");
  expect_refused("pair_style cohesion 1 2\npair_coeff * * 2 0.01",
                 "Illegal pair_style cohesion command: pair_style cohesion a needs 1 number "
                 "(the reference radius), got 2");
  expect_refused("pair_style cohesion 0\npair_coeff * * 2 0.01",
                 "Illegal pair_style cohesion a = 0: must be > 0");
}

// ---- what the model does -------------------------------------------------------------

TEST(PairCohesionPhysics, AnIsolatedBondSettlesAtOverlapFOverKn) {
  // Two spheres at gap 0.005 (within the range) with granular's hooke contact (k_n = 1e4,
  // frictionless) and cohesion F_a = 10: pulled together until k_n delta = F, delta =
  // F / k_n (1e-3 for two small spheres, 1.17e-3 small-large). fix viscous (gamma = m
  // omega of the pair's relative motion: damping ratio ~0.5) removes the kinetic energy;
  // 10000 steps of 1e-4 are > 20 decay times, so the rest is below 1e-6 of delta.
  for (const auto& [ti, tj] : std::vector<std::pair<int, int>>{{2, 2}, {1, 2}}) {
    Lmp l;
    const double ai = ti == 1 ? kLarge : kSmall, aj = tj == 1 ? kLarge : kSmall;
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "boundary p p p",
            "region reg block 0 20 0 20 0 20 units box", "create_box 2 reg",
            "create_atoms " + std::to_string(ti) + " single 5 5 5 units box",
            "create_atoms " + std::to_string(tj) + " single " +
                Two::fmt(5 + ai + aj + 0.005) + " 5 5 units box",
            "set atom 1 diameter " + Two::fmt(2 * ai), "set atom 2 diameter " + Two::fmt(2 * aj),
            "set group all density 1", "pair_style hybrid/overlay granular cohesion 1",
            "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0",
            "pair_coeff * * cohesion 10 0.01", "timestep 0.0001", "fix 1 all nve/sphere",
            "fix 2 all viscous 400", "run 10000"});
    auto* atom = l.lmp->atom;
    const double r = std::abs(atom->x[1][0] - atom->x[0][0]);
    const double delta = ai + aj - r;
    const double expected = 10 * 2 * ai * aj / (ai + aj) / 10000;
    std::printf("types %d %d: overlap %.12g, F/k_n %.12g\n", ti, tj, delta, expected);
    EXPECT_NEAR(delta, expected, 1e-6 * expected);
  }
}

// The shear run's scene (templates/in.run's pair line: eta_f = 0.1, h_min 0.001, h_cut
// 0.05, k_n 1e4, k_t 7000, mu 0.1) plus cohesion F_a (h_a = 0.01), sheared at `rate` for
// strain 2 from the test packing (phi = 0.5); eta_r = <sigma_xy> / (eta_f rate) over the
// second unit of strain (sigma_xy = -P_xy, the pair stress, sampled every 100 steps).
double eta_r(double fa, double rate) {
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "read_data " + packing_file(),
          "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0 "
          "cohesion 1",
          "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
          "pair_coeff * * lubricate/bmpoly", "pair_coeff * * cohesion " + Two::fmt(fa) + " 0.01",
          "compute p all pressure NULL pair", "variable s equal -c_p[4]",
          "thermo_style custom step c_p[4]", "thermo 0", "timestep 0.0001",
          "fix 1 all nve/sphere",
          "fix 2 all deform 1 xy erate " + Two::fmt(rate) + " remap v"});
  const int unit = static_cast<int>(std::lround(1.0 / rate / 1e-4));    // steps per strain
  l.cmd("run " + std::to_string(unit));
  l.cmd("fix avg all ave/time 100 1 100 v_s ave running");
  l.cmd("run " + std::to_string(unit));
  return l.fix("avg")->compute_scalar() / (0.1 * rate);
}

TEST(PairCohesionPhysics, AdhesionRaisesEtaRAndMakesItFallWithTheRate) {
  // Adhesion number F_a / (eta_f rate a^2): 600 at rate 0.5 and 150 at rate 2 with F_a =
  // 30 (sigma_a = F_a / (6 pi a^2) = 1.6 against eta_f rate = 0.05 and 0.2). Arrest under
  // fix rheo/control could not be shown cheaply: see docs/physics.md.
  // - At rate 0.5, adhesion raises eta_r (measured: 60.8 against 21.3 without, 2.9x):
  //   > 1.5x.
  // - Without adhesion eta_r grows with the rate in these units (inertia: Stokes number
  //   m rate / (6 pi eta_f a) ~ 1; measured 21.3 -> 41.8 from 0.5 to 2); with it, it
  //   falls (60.8 -> 45.0): the ratio eta_r(0.5) / eta_r(2) with adhesion over that
  //   without (measured 2.65) is > 1.5.
  const double without_low = eta_r(0, 0.5), without_high = eta_r(0, 2);
  const double with_low = eta_r(30, 0.5), with_high = eta_r(30, 2);
  std::printf("eta_r at rate 0.5, 2: without adhesion %.4g, %.4g; with F_a = 30 %.4g, %.4g\n",
              without_low, without_high, with_low, with_high);
  EXPECT_GT(with_low, 1.5 * without_low);
  EXPECT_GT((with_low / with_high) / (without_low / without_high), 1.5);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  std::remove(rheo::test::temp_path("cohesion", "packing.data").c_str());
  MPI_Finalize();
  return result;
}
