// The repulsive-force model (docs/physics.md, "Repulsive-force model") as the shear run
// composes it: pair_style hybrid/overlay granular lubricate/bmpoly ... yukawa/colloid, with
// the coefficients of spec/repulsion_coefficients.h. Two spheres of each type pair at
// rest (so that lubrication and drag are zero) against F = A exp(-h/lambda) and the pair
// virial r F / V; touching spheres (granular's contact and the repulsion add); a sheared
// 200-sphere packing (no NaN; the repulsion raises the pair pressure at low rate; the
// pressure it adds equals a sum over the pairs computed here).
#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "atom.h"
#include "domain.h"
#include "lammps_test_instance.h"
// rheo_core (which holds this function) is not linked into the LAMMPS tests: its fmt
// would clash with LAMMPS's own. The file has no dependencies, so it is compiled in.
#include "spec/repulsion_coefficients.cpp"

namespace {
using rheo::RepulsionCoefficients;
using rheo::test::Lmp;

constexpr double kLambda = 0.02;  // Debye length, units of a (Mari et al. 2014)
constexpr double kF0 = 10;        // small-small force at contact
constexpr double kLarge = 1.4, kSmall = 1.0;

RepulsionCoefficients coefficients(double f0) {
  rheo::RepulsionInput in;
  in.f0 = f0;
  in.debye_length = kLambda;
  in.radius_small = kSmall;
  in.radius_large = kLarge;
  in.scaling = rheo::RepulsionRadiusScaling::reduced_radius;
  return rheo::repulsion_coefficients(in);
}

// The shear run's pair lines (templates/in.run: the seed's lubricate/bmpoly arguments,
// eta_f = 0.1, h_min 0.001, h_cut 0.05, k_n 1e4, k_t 7000, mu 0.1), with the repulsion's
// sub-style and coefficients when `repulsion`.
std::vector<std::string> pair_lines(bool repulsion, double f0 = kF0) {
  const auto c = coefficients(f0);
  std::vector<std::string> lines = {
      "pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0" +
          (repulsion ? " " + rheo::repulsion_pair_style_args(c) : std::string()),
      "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
      "pair_coeff * * lubricate/bmpoly"};
  if (repulsion) {
    const std::string text = rheo::repulsion_pair_coeff_lines(c);
    for (size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos;
         start = end + 1)
      lines.push_back(text.substr(start, end - start));
  }
  return lines;
}

// ---- two spheres ---------------------------------------------------------------------
//
// Sphere 1 of type t1 at (5, 10, 10), sphere 2 of type t2 at x = 5 + a_1 + a_2 + h on the
// x axis, at rest, in a periodic box of side 20 (no image within any cutoff); forces of
// `run 0`. The expected force is computed from the positions LAMMPS holds (so the
// round-off of placing them does not count): 1e-12 relative is ~100 ulp of the exp().
struct TwoSpheres {
  Lmp l;
  double r = 0;  // centre distance, as LAMMPS holds the positions
  TwoSpheres(int t1, int t2, double gap, bool repulsion) {
    const double a1 = t1 == 1 ? kLarge : kSmall, a2 = t2 == 1 ? kLarge : kSmall;
    char x2[64];
    std::snprintf(x2, sizeof(x2), "%.17g", 5 + a1 + a2 + gap);
    l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
            "boundary p p p", "region reg block 0 20 0 20 0 20 units box", "create_box 2 reg",
            "create_atoms " + std::to_string(t1) + " single 5 10 10 units box",
            "create_atoms " + std::to_string(t2) + " single " + x2 + " 10 10 units box",
            "set type 1 diameter 2.8", "set type 2 diameter 2", "set type 1 density 1",
            "set type 2 density 1", "velocity all set 0 0 0"});
    l.cmds(pair_lines(repulsion));
    l.cmds({"compute p all pressure NULL pair", "thermo_style custom step c_p[1]",
            "thermo_modify norm no", "run 0"});
    const auto* x = l.lmp->atom->x;
    const double d[3] = {x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]};
    r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  // Force on atom `id` (1 or 2) along x (the line of centres).
  double fx(int id) const {
    auto* atom = l.lmp->atom;
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->tag[i] == id) return atom->f[i][0];
    return NAN;
  }
  std::array<double, 6> pressure() {
    auto* p = l.compute("p");
    p->compute_vector();
    return {p->vector[0], p->vector[1], p->vector[2], p->vector[3], p->vector[4], p->vector[5]};
  }
  double volume() const { return l.lmp->domain->xprd * l.lmp->domain->yprd * l.lmp->domain->zprd; }
};

double radius_of(int type) { return type == 1 ? kLarge : kSmall; }
double amplitude_of(int t1, int t2) {
  const auto c = coefficients(kF0);
  return c.pairs[t1 == 1 ? (t2 == 1 ? 0 : 1) : (t2 == 1 ? 1 : 2)].amplitude;
}

constexpr int kTypePairs[3][2] = {{2, 2}, {1, 2}, {1, 1}};  // small-small, small-large, large-large
constexpr double kRel = 1e-12;

TEST(RepulsionTwoSpheres, ForceIsAExpMinusGapOverLambdaForEachTypePair) {
  const double gaps[] = {0.001, 0.01, 0.03, 0.07, 0.13};
  for (const auto& t : kTypePairs) {
    for (double gap : gaps) {
      SCOPED_TRACE("types " + std::to_string(t[0]) + "-" + std::to_string(t[1]) + " gap " +
                   std::to_string(gap));
      TwoSpheres with(t[0], t[1], gap, true), without(t[0], t[1], gap, false);
      const double h = with.r - radius_of(t[0]) - radius_of(t[1]);
      // reduced-radius convention: A = F_0 2 a_i a_j / (a_i + a_j) (a = 1)
      const double a_i = radius_of(t[0]), a_j = radius_of(t[1]);
      const double amplitude = kF0 * 2 * a_i * a_j / (a_i + a_j);
      EXPECT_NEAR(amplitude_of(t[0], t[1]), amplitude, 1e-15 * amplitude);
      const double expected = amplitude * std::exp(-h / kLambda);
      // At rest, lubrication, drag and (no contact) granular give nothing: the whole pair
      // force is the repulsion, sphere 2 pushed along +x.
      EXPECT_EQ(without.fx(1), 0.0);
      EXPECT_EQ(without.fx(2), 0.0);
      EXPECT_NEAR(with.fx(2), expected, kRel * expected);
      EXPECT_NEAR(with.fx(1), -expected, kRel * expected);
      // Pair virial: P_xx = r F / V, the other components zero.
      const auto p = with.pressure();
      const double pxx = with.r * with.fx(2) / with.volume();
      EXPECT_NEAR(p[0], pxx, kRel * pxx);
      for (int k = 1; k < 6; k++) EXPECT_NEAR(p[k], 0.0, 1e-15 * pxx) << "component " << k;
    }
  }
}

TEST(RepulsionTwoSpheres, NoForceBeyondTheCutoff) {
  // The cutoff gap is 7 lambda = 0.14; just inside it the force is exp(-6.95) of A.
  for (const auto& t : kTypePairs) {
    SCOPED_TRACE("types " + std::to_string(t[0]) + "-" + std::to_string(t[1]));
    TwoSpheres inside(t[0], t[1], 0.139, true);
    EXPECT_NEAR(inside.fx(2), amplitude_of(t[0], t[1]) * std::exp(-0.139 / kLambda),
                1e-9 * amplitude_of(t[0], t[1]));
    for (double gap : {0.141, 0.2, 0.5}) {
      TwoSpheres outside(t[0], t[1], gap, true);
      EXPECT_EQ(outside.fx(1), 0.0) << "gap " << gap;
      EXPECT_EQ(outside.fx(2), 0.0) << "gap " << gap;
      EXPECT_EQ(outside.pressure()[0], 0.0) << "gap " << gap;
    }
  }
}

TEST(RepulsionTwoSpheres, TouchingContactAndRepulsionAdd) {
  // Overlap delta = 0.004 (h = -delta): granular's k_n delta = 40 and yukawa/colloid's
  // A exp(delta / lambda) (it continues the exponential into the overlap; LF_DEM holds it
  // at A: docs/physics.md), summed by hybrid/overlay.
  for (const auto& t : kTypePairs) {
    SCOPED_TRACE("types " + std::to_string(t[0]) + "-" + std::to_string(t[1]));
    TwoSpheres with(t[0], t[1], -0.004, true), without(t[0], t[1], -0.004, false);
    const double delta = radius_of(t[0]) + radius_of(t[1]) - with.r;
    const double contact = 1e4 * delta;
    const double repulsion = amplitude_of(t[0], t[1]) * std::exp(delta / kLambda);
    EXPECT_NEAR(without.fx(2), contact, kRel * contact);
    EXPECT_NEAR(with.fx(2), contact + repulsion, kRel * (contact + repulsion));
    EXPECT_NEAR(with.fx(2) - without.fx(2), repulsion, kRel * (contact + repulsion));
    const double pxx = with.r * (contact + repulsion) / with.volume();
    EXPECT_NEAR(with.pressure()[0], pxx, kRel * pxx);
  }
}

// ---- a sheared packing ---------------------------------------------------------------
//
// 100 + 100 spheres at phi = 0.5 (box side 14.6381, the seed's), relaxed with granular;
// then the shear run's scene at erate 0.1 (6 pi eta_f a^2 erate = 0.19) for 2000 steps of
// 1e-4, with F_0 = 100: sigma/sigma* ~ 0.002, the repulsion-dominated low-rate limit.
constexpr double kShearF0 = 100;
constexpr int kRelaxSteps = 10000;

struct ShearedPacking {
  double mean_pxy = 0, mean_pressure = 0;  // pair stress, averaged over the thermo lines
  bool finite = true;
  double repulsion_pressure_added = 0;  // at the end: yukawa/colloid's part of P
  double repulsion_pressure_sum = 0;    // the same from the pairs, computed here
};

ShearedPacking sheared(bool repulsion) {
  ShearedPacking s;
  Lmp l;
  l.cmds(rheo::test::random_packing_commands(14.6381, 0, 100, kRelaxSteps));
  // The shear run's fixes and newton pair off (newton bond cannot change now).
  l.cmds({"unfix 1", "unfix 2", "newton off on"});
  l.cmds(pair_lines(repulsion, kShearF0));
  l.cmds({"compute p all pressure NULL pair",
          "variable pr equal (c_p[1]+c_p[2]+c_p[3])/3", "variable pxy equal c_p[4]",
          "fix avg all ave/time 10 20 200 v_pr v_pxy", "thermo_style custom step c_p[1] c_p[4]",
          "thermo 200", "thermo_modify norm no", "timestep 0.0001", "fix 1 all nve/sphere",
          "fix 2 all deform 1 xy erate 0.1 remap v"});
  int samples = 0;
  for (int chunk = 0; chunk < 10; chunk++) {
    l.cmd("run 200");
    auto* avg = l.fix("avg");
    s.mean_pressure += avg->compute_vector(0);
    s.mean_pxy += avg->compute_vector(1);
    samples++;
  }
  s.mean_pressure /= samples;
  s.mean_pxy /= samples;
  auto* atom = l.lmp->atom;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++)
      s.finite = s.finite && std::isfinite(atom->x[i][k]) && std::isfinite(atom->f[i][k]);
  s.finite = s.finite && std::isfinite(s.mean_pressure) && std::isfinite(s.mean_pxy);
  if (!repulsion) return s;

  // The repulsion's part of the final state's pair pressure (compute pressure
  // pair/hybrid: its sub-style's virial alone), against the sum over pairs within the
  // cutoff of r F / (3 V), minimum image in the tilted box.
  l.cmds({"compute pr all pressure NULL pair/hybrid yukawa/colloid",
          "thermo_style custom step c_p[1] c_pr[1]", "run 0"});
  auto* pr = l.compute("pr");
  pr->compute_vector();
  s.repulsion_pressure_added = (pr->vector[0] + pr->vector[1] + pr->vector[2]) / 3;

  const auto c = coefficients(kShearF0);
  auto* domain = l.lmp->domain;
  double sum = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int j = i + 1; j < atom->nlocal; j++) {
      double d[3] = {atom->x[j][0] - atom->x[i][0], atom->x[j][1] - atom->x[i][1],
                     atom->x[j][2] - atom->x[i][2]};
      domain->minimum_image(d);
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const int ti = atom->type[i], tj = atom->type[j];
      const auto& p = c.pairs[ti == 1 ? (tj == 1 ? 0 : 1) : (tj == 1 ? 1 : 2)];
      if (r >= p.cutoff) continue;
      const double h = r - atom->radius[i] - atom->radius[j];
      sum += r * p.amplitude * std::exp(-h * c.kappa);
    }
  s.repulsion_pressure_sum = sum / (3 * domain->xprd * domain->yprd * domain->zprd);
  return s;
}

TEST(RepulsionShearedPacking, RunsAndRaisesThePairPressureAtLowRate) {
  const ShearedPacking with = sheared(true), without = sheared(false);
  std::printf("pair pressure: %.4g with repulsion, %.4g without; sigma_xy = -P_xy: %.4g, %.4g\n",
              with.mean_pressure, without.mean_pressure, -with.mean_pxy, -without.mean_pxy);
  std::printf("repulsion's pressure at the end: %.10g (scene), %.10g (sum over pairs)\n",
              with.repulsion_pressure_added, with.repulsion_pressure_sum);
  EXPECT_TRUE(with.finite);
  EXPECT_TRUE(without.finite);
  // Margin: at sigma/sigma* ~ 0.002 the repulsion between the close pairs (~F_0) dwarfs the
  // viscous loads (~6 pi eta_f a^2 erate ln(1/h) ~ 1); a factor 3 leaves room for the
  // packing's variation (measured ratio printed above).
  EXPECT_GT(with.mean_pressure, 3 * std::abs(without.mean_pressure));
  // No minimum-image ambiguity: the cutoffs (<= 2.94) are below half the box side.
  EXPECT_GT(with.repulsion_pressure_sum, 0.0);
  EXPECT_NEAR(with.repulsion_pressure_added, with.repulsion_pressure_sum,
              1e-10 * with.repulsion_pressure_sum);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
