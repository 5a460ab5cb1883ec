// fix rheo/control's `volume_fraction PHI` in real LAMMPS instances (docs/control.md,
// "Volume fraction under shear (warm starts)"): over a run the box strains isotropically
// about its centre to phi = PHI while the strain xy / L_y grows at the rate R; later runs
// keep the size; a restarted fix takes phi0 at its run's start; granular contacts stay
// stable; refusals (as `rheo-campaign lmp` subprocesses).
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
#include "domain.h"
#include "fix.h"
#include "lammps.h"
#include "lammps_box_state.h"
#include "lammps_test_instance.h"
#include "update.h"

namespace {
using LAMMPS_NS::LAMMPS;
constexpr double kPi = 3.14159265358979323846;
using rheo::test::Lmp;
using rheo::test::run_lmp;

std::string temp_path(const std::string& name) { return rheo::test::temp_path("volume", name); }

// %.17g: a double that LAMMPS reads back as the same double.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// The particle volume of 40 spheres of radius 1.4 and 40 of radius 1.
const double kParticleVolume = 4.0 / 3.0 * kPi * (40 * 1.4 * 1.4 * 1.4 + 40);

// 40 + 40 spheres (radii 1.4 and 1) at random and at rest in a cube at volume fraction
// `phi`, tilted to xy = 0.4 L_x, without forces (pair zero): only the fix moves them.
void start_free_scene(Lmp& l, double phi) {
  const double side = std::cbrt(kParticleVolume / phi);
  const std::string s = exact(side);
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "boundary p p p",
          "region reg prism 0 " + s + " 0 " + s + " 0 " + s + " " + exact(0.4 * side) +
              " 0 0 units box",
          "create_box 2 reg", "create_atoms 1 random 40 123456 NULL",
          "create_atoms 2 random 40 123457 NULL", "set type 1 diameter 2.8",
          "set type 2 diameter 2", "set type 1 density 1", "set type 2 density 1"});
  l.cmds({"pair_style zero 3.0", "pair_coeff * *", "compute str all pressure NULL pair",
          "timestep 0.001", "fix 1 all nve/sphere", "thermo 500"});
}

// The volume fraction from the atoms' radii and the box, independently of the fix.
double phi_of(LAMMPS* lmp) {
  double volume = 0;
  for (int i = 0; i < lmp->atom->nlocal; i++)
    volume += 4.0 / 3.0 * kPi * std::pow(lmp->atom->radius[i], 3);
  const auto* d = lmp->domain;
  return volume / (d->xprd * d->yprd * d->zprd);
}

// Positions by atom id, the box centre, the box lengths, the tilt: what the fix scales.
struct Snapshot {
  std::map<int, std::array<double, 3>> x;
  std::array<double, 3> centre, length;
  double xy;
};

Snapshot snapshot_of(LAMMPS* lmp) {
  Snapshot s;
  const auto* d = lmp->domain;
  for (int k = 0; k < 3; k++) {
    s.centre[k] = 0.5 * (d->boxlo[k] + d->boxhi[k]);
    s.length[k] = d->boxhi[k] - d->boxlo[k];
  }
  s.xy = d->xy;
  const auto* a = lmp->atom;
  for (int i = 0; i < a->nlocal; i++) s.x[a->tag[i]] = {a->x[i][0], a->x[i][1], a->x[i][2]};
  return s;
}

// Atoms at rest are carried by the isotropic strain alone: each should sit at c + S (x0 -
// c) (c the box centre, S the length ratio) up to a lattice vector of the present box
// (wrapping, and flips, which change the basis but not the lattice). Returns the largest
// distance of h^-1 (x - that) from integers: the fractional coordinates' error. (The
// fractional x itself changes with the shear, as under fix deform ... remap v: atoms at
// rest stay while xy grows; in y and z it stays.)
double lattice_residual(LAMMPS* lmp, const Snapshot& start, double scale) {
  const auto* d = lmp->domain;
  const double* hi = d->h_inv;    // xx, yy, zz, yz, xz, xy
  double worst = 0;
  for (int i = 0; i < lmp->atom->nlocal; i++) {
    const auto& x0 = start.x.at(lmp->atom->tag[i]);
    double dx[3];
    for (int k = 0; k < 3; k++)
      dx[k] = lmp->atom->x[i][k] - (start.centre[k] + scale * (x0[k] - start.centre[k]));
    const double lamda[3] = {hi[0] * dx[0] + hi[5] * dx[1] + hi[4] * dx[2],
                             hi[1] * dx[1] + hi[3] * dx[2], hi[2] * dx[2]};
    for (double f : lamda) worst = std::max(worst, std::abs(f - std::round(f)));
  }
  return worst;
}

// The strain xy / L_y gained since `start`, less rate * time, in units of the flip
// period L_x / L_y (a flip changes xy by L_x): an integer (minus the flips) if the strain
// grew at the rate.
double strain_offset_in_flips(LAMMPS* lmp, const Snapshot& start, double rate, double time) {
  const auto* d = lmp->domain;
  const double gained = d->xy / d->yprd - start.xy / start.length[1];
  return (gained - rate * time) / (d->xprd / d->yprd);
}

TEST(FixRheoControlVolume, CompressesAndDilatesToPhiWhileShearing) {
  // 2000 steps of 0.001 at rate 1: strain 2 from xy = 0.4 L_x, so the tilt flips twice
  // (checked). At the end:
  //   phi = PHI to 1e-12 relative: L = L0 exp(eps T) in closed form (a few roundings);
  //   each length L0 (phi0 / PHI)^(1/3) to 1e-12 relative, the centre fixed to 1e-12 L;
  //   xy / L_y - xy0 / L_y0 = R T - 2 L_x / L_y to 1e-10 (closed-form tilt, ~1e-15, and
  //     two flips by L_x);
  //   every atom at c + S (x0 - c) up to a lattice vector, fractional coordinates to 1e-10
  //     (2000 per-step scalings, each rounding ~1e-16 of L: ~1e-13 measured);
  //   velocities 0 exactly (the strain is no flow), h_rate[0..2] and h_ratelo 0 exactly,
  //   h_rate[5] = R L_y to 1e-12 relative; f[2] = eps = ln(phi0 / PHI) / (3 T) to 1e-12.
  const double R = 1, T = 2;
  for (const auto& [phi0, target] : {std::pair{0.50, 0.55}, std::pair{0.55, 0.50}}) {
    Lmp l;
    start_free_scene(l, phi0);
    const Snapshot start = snapshot_of(l.lmp);
    ASSERT_NEAR(phi_of(l.lmp), phi0, 1e-12);
    l.cmd("fix 2 all rheo/control every 10 stress_compute str rate 1 volume_fraction " +
          exact(target));
    l.cmd("run 2000");
    auto* d = l.lmp->domain;
    auto* fix = l.fix("2");
    const double scale = std::cbrt(phi0 / target);
    EXPECT_NEAR(phi_of(l.lmp) / target, 1.0, 1e-12) << phi0 << " -> " << target;
    EXPECT_NEAR(fix->compute_vector(2) / target, 1.0, 1e-12);
    for (int k = 0; k < 3; k++) {
      EXPECT_NEAR((d->boxhi[k] - d->boxlo[k]) / start.length[k], scale, 1e-12) << "axis " << k;
      EXPECT_NEAR(0.5 * (d->boxlo[k] + d->boxhi[k]), start.centre[k], 1e-12 * start.length[k]);
    }
    const double flips = strain_offset_in_flips(l.lmp, start, R, T);
    EXPECT_NEAR(flips, -2.0, 1e-10);
    EXPECT_NEAR(fix->compute_vector(4), R * T, 1e-12);
    EXPECT_NEAR(fix->compute_vector(1), std::log(phi0 / target) / (3 * T),
                1e-12 * std::abs(std::log(phi0 / target) / (3 * T)));
    const double residual = lattice_residual(l.lmp, start, scale);
    EXPECT_LT(residual, 1e-10);
    double speed = 0;
    for (int i = 0; i < l.lmp->atom->nlocal; i++)
      for (int k = 0; k < 3; k++)
        speed = std::max({speed, std::abs(l.lmp->atom->v[i][k]),
                          std::abs(l.lmp->atom->omega[i][k])});
    EXPECT_EQ(speed, 0.0);
    for (int k = 0; k < 3; k++) {
      EXPECT_EQ(d->h_rate[k], 0.0);
      EXPECT_EQ(d->h_ratelo[k], 0.0);
    }
    EXPECT_NEAR(d->h_rate[5], R * d->yprd, 1e-12 * d->yprd);
    EXPECT_EQ(fix->compute_vector(3), 0.0);
    std::printf("phi %.2f -> %.2f: phi error %.1e, strain error %.1e flips, lattice %.1e\n",
                phi0, target, phi_of(l.lmp) / target - 1, flips + 2, residual);
  }
}

TEST(FixRheoControlVolume, LaterRunKeepsTheSizeAndTheStrainRate) {
  // After a first run has reached PHI, phi0 = PHI at the next run's start (to ~1e-15, within
  // kVolumeFractionReached): eps = 0, the box bounds stay exactly (==), and the fix
  // shears as `rate R` does: xy / L_y grows by R t (1e-10 modulo the flips), f[5] by R t
  // (1e-12), h_rate[5] = R L_y (fix deform's (stop - start) / delt: 1e-13 absolute).
  Lmp l;
  start_free_scene(l, 0.50);
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str rate 1 volume_fraction 0.55",
          "run 1000"});
  auto* d = l.lmp->domain;
  auto* fix = l.fix("2");
  const Snapshot first = snapshot_of(l.lmp);
  const double lo[3] = {d->boxlo[0], d->boxlo[1], d->boxlo[2]};
  const double hi[3] = {d->boxhi[0], d->boxhi[1], d->boxhi[2]};
  const double strain = fix->compute_vector(4);
  l.cmd("run 1000");
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(d->boxlo[k], lo[k]);
    EXPECT_EQ(d->boxhi[k], hi[k]);
  }
  EXPECT_EQ(fix->compute_vector(1), 0.0);
  EXPECT_NEAR(phi_of(l.lmp) / 0.55, 1.0, 1e-12);
  const double flips = strain_offset_in_flips(l.lmp, first, 1.0, 1.0);
  EXPECT_NEAR(flips, std::round(flips), 1e-10);
  EXPECT_EQ(std::round(flips), -1.0);    // xy / L_x from 0.4 to 1.4: one flip
  EXPECT_NEAR(fix->compute_vector(4), strain + 1.0, 1e-12);
  EXPECT_NEAR(d->h_rate[5], d->yprd, 1e-13);
  EXPECT_LT(lattice_residual(l.lmp, first, 1.0), 1e-10);    // atoms at rest, box fixed
}

TEST(FixRheoControlVolume, RunOfZeroStepsMovesNothing) {
  // T = 0: eps = 0 (no division by the run's length) and no step: the run is the plain
  // `rate 1` fix's `run 0` (whose setup only wraps the atoms), box, h_rate and atoms ==.
  rheo::test::BoxState states[2];
  const std::string fix = "fix 2 all rheo/control every 10 stress_compute str rate 1";
  for (int k = 0; k < 2; k++) {
    Lmp l;
    start_free_scene(l, 0.50);
    l.cmds({k == 0 ? fix + " volume_fraction 0.55" : fix, "run 0"});
    states[k] = rheo::test::box_state_of(l.lmp);
    if (k == 0) EXPECT_EQ(l.fix("2")->compute_vector(1), 0.0);
  }
  EXPECT_EQ(states[0].box, states[1].box);
  EXPECT_EQ(states[0].atoms, states[1].atoms);
}

TEST(FixRheoControlVolume, RestartedFixTakesPhi0AtItsRunsStart) {
  // The warm start: A compresses 0.50 -> 0.55 over 500 steps and writes a restart (xy /
  // L_x = 0.4 + 0.5 - 1 = -0.1: no flip due). A new instance reads it and defines the same
  // fix with PHI = 0.50: phi0 is measured at that run's start (0.55, not the record's), so
  // the box dilates to 0.50 (1e-12 relative), each length by (0.55 / 0.50)^(1/3) (1e-12),
  // and the strain continues from the record (0.5 + 0.5, 1e-12).
  const std::string restart = temp_path("volume.restart");
  {
    Lmp l;
    start_free_scene(l, 0.50);
    l.cmds({"fix 2 all rheo/control every 10 stress_compute str rate 1 volume_fraction 0.55",
            "run 500"});
    ASSERT_LE(std::abs(l.lmp->domain->xy / l.lmp->domain->xprd), 0.5);
    ASSERT_NEAR(phi_of(l.lmp) / 0.55, 1.0, 1e-12);
    l.cmd("write_restart " + restart);
  }
  Lmp l;
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "read_restart " + restart,
          "pair_style zero 3.0", "pair_coeff * *", "compute str all pressure NULL pair",
          "timestep 0.001", "fix 1 all nve/sphere",
          "fix 2 all rheo/control every 10 stress_compute str rate 1 volume_fraction 0.50"});
  std::remove(restart.c_str());
  const Snapshot start = snapshot_of(l.lmp);
  l.cmd("run 500");
  auto* d = l.lmp->domain;
  EXPECT_NEAR(phi_of(l.lmp) / 0.50, 1.0, 1e-12);
  for (int k = 0; k < 3; k++)
    EXPECT_NEAR((d->boxhi[k] - d->boxlo[k]) / start.length[k], std::cbrt(0.55 / 0.50), 1e-12);
  EXPECT_NEAR(l.fix("2")->compute_vector(4), 1.0, 1e-12);
  const double flips = strain_offset_in_flips(l.lmp, start, 1.0, 0.5);
  EXPECT_NEAR(flips, std::round(flips), 1e-10);
}

TEST(FixRheoControlVolume, GranularPackingReachesPhiStably) {
  // A sanity run with forces: the relaxed packing of test_fix_rheo_control.cpp (50 + 50,
  // phi = 0.45, L = 12.03) with the seed's pairs (granular contacts + lubrication) and
  // random velocities, compressed to 0.50 while sheared at 0.5 over 3000 steps of 1e-4
  // (eps = -0.117 / time: a length change of 1.4e-4 per step, far below the radii).
  // The run must end at step 3000 with status 0, all 100 atoms, finite positions, speeds
  // below twice the imposed flow's range R L_y (no blow-up), and phi = 0.50 (1e-12).
  Lmp l;
  {
    Lmp p;
    p.cmds(rheo::test::random_packing_commands(12.03, 5.5, 50, 2000));
    p.cmd("write_data " + temp_path("packing.data"));
  }
  l.cmds({"atom_style sphere", "comm_modify mode single vel yes", "newton off",
          "read_data " + temp_path("packing.data")});
  std::remove(temp_path("packing.data").c_str());
  l.cmds({"pair_style hybrid/overlay granular lubricate/bmpoly 0.1 1 1 0.001 0.05 1 0",
          "pair_coeff * * granular hooke 10000 0 tangential linear_history 7000 0 0.1",
          "pair_coeff * * lubricate/bmpoly", "compute str all pressure NULL pair",
          "thermo 1000", "timestep 0.0001", "fix 1 all nve/sphere",
          "velocity all create 0.01 4928459 dist gaussian"});
  ASSERT_NEAR(phi_of(l.lmp), 0.45, 0.005);
  l.cmds({"fix 2 all rheo/control every 10 stress_compute str rate 0.5 volume_fraction 0.50",
          "run 3000"});
  auto* a = l.lmp->atom;
  EXPECT_EQ(l.lmp->update->ntimestep, 3000);
  EXPECT_EQ(a->natoms, 100);
  EXPECT_EQ(l.fix("2")->compute_vector(3), 0.0);
  EXPECT_NEAR(phi_of(l.lmp) / 0.50, 1.0, 1e-12);
  double speed = 0;
  bool finite = true;
  for (int i = 0; i < a->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      finite = finite && std::isfinite(a->x[i][k]) && std::isfinite(a->v[i][k]);
      speed = std::max(speed, std::abs(a->v[i][k]));
    }
  EXPECT_TRUE(finite);
  EXPECT_LT(speed, 2 * 0.5 * l.lmp->domain->yprd);
  std::printf("granular: phi %.6f, largest speed %.3f\n", phi_of(l.lmp), speed);
}

// ---- refusals: a LAMMPS error ends the process, so they run as subprocesses ----------

// One sphere of diameter 8 in a cube of side 10 (phi = 0.27), no forces.
std::string scene(const std::string& fix_args) {
  return "atom_style sphere\ncomm_modify vel yes\nboundary p p p\n"
         "region reg prism 0 10 0 10 0 10 0 0 0 units box\n"
         "create_box 1 reg\ncreate_atoms 1 single 5 5 5\nset type 1 diameter 8\n"
         "pair_style zero 1.0\npair_coeff * *\n"
         "compute str all pressure NULL pair\nfix 1 all nve/sphere\n"
         "fix 2 all rheo/control every 10 stress_compute str " + fix_args + "\nrun 20\n";
}

TEST(FixRheoControlVolumeRefusals, RateWithVolumeFractionRuns) {
  std::string out;
  EXPECT_EQ(run_lmp(scene("rate 1 volume_fraction 0.3"), &out), 0) << out;
  EXPECT_EQ(run_lmp(scene("volume_fraction 0.74 rate 1"), &out), 0) << out;
}

TEST(FixRheoControlVolumeRefusals, ConflictsAndBadPhiAreRefusedByName) {
  const std::string stress = "stress 1 0.1 0.01 1 1e-3";
  const std::string with = "volume_fraction cannot be combined with ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {stress + " volume_fraction 0.5", with + "stress (it needs a constant rate)"},
      {"volume_fraction 0.5 " + stress, with + "stress (it needs a constant rate)"},
      {"oscillate 0.1 1 volume_fraction 0.5", with + "oscillate (it needs a constant rate)"},
      {"rate 1 pressure 1 0.01 0.1 0.6 volume_fraction 0.5",
       with + "pressure (both change the box's size)"},
      {"rate 1 volume_fraction 0.5 steps 2 1 0.1 -1 0.1",
       with + "steps (it needs one rate over the run)"},
      {"rate 1 volume_fraction 0.05", "volume_fraction PHI must lie in (0.05, 0.74], got '0.05'"},
      {"rate 1 volume_fraction 0.75", "volume_fraction PHI must lie in (0.05, 0.74], got '0.75'"},
      {"rate 1 volume_fraction 0", "volume_fraction PHI must be positive, got '0'"},
      {"rate 1 volume_fraction x", "volume_fraction PHI must be a number, got 'x'"},
      {"rate 1 volume_fraction", "volume_fraction expects PHI"},
      {"rate 1 volume_fraction 0.5 volume_fraction 0.5", "volume_fraction given twice"},
      {"volume_fraction 0.5", "one of rate or stress is required"},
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
  MPI_Finalize();
  return result;
}
