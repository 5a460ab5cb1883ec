// Dimensionless point -> LAMMPS quantities. The seed case must come out exactly as the
// seed paper's scripts (Ness 2022, in.create and in.run).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "spec/auto_timestep.h"
#include "spec/campaign_spec.h"
#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Volume of one large (radius 1.4) plus one small (radius 1) sphere.
const double kSeedPairVolume = 4.0 / 3.0 * kPi * (1 + 1.4 * 1.4 * 1.4);

DimensionlessPoint seed_point() {
  DimensionlessPoint p;
  p.a_over_L = 1 / 14.6381;  // the seed's box length
  p.stiffness_number = 1e-5;
  p.stokes_number = 0.01;
  p.mu = 0.1;
  p.phi = 0.5;
  p.strain = 3;
  p.timestep = 1e-4;
  p.creation_timestep = 1e-4;  // the seed's in.create uses the run's dt ...
  p.creation_time = 100;       // ... for 1e6 steps
  p.seed = 123456;
  return p;
}

double realised_phi(const LammpsSettings& s) {
  const double volume = 4.0 / 3.0 * kPi *
                        (s.n_large * std::pow(s.radius_large, 3) +
                         s.n_small * std::pow(s.radius_small, 3));
  return volume / std::pow(s.box_length, 3);
}

TEST(Mapping, ReproducesTheSeedScripts) {
  const LammpsSettings s = map_to_lammps(seed_point());
  // create_atoms 1 random 100 ... / create_atoms 2 random 100 ...
  EXPECT_EQ(s.n_large, 100);
  EXPECT_EQ(s.n_small, 100);
  // The seed prints L with 4 decimals; ours is 14.63810355, so it must print the same.
  EXPECT_EQ(fmt::format("{:.4f}", s.box_length), "14.6381");
  EXPECT_NEAR(s.box_length, 14.6381, 5e-5);
  EXPECT_DOUBLE_EQ(s.diameter_large, 2.8);
  EXPECT_DOUBLE_EQ(s.diameter_small, 2.0);
  EXPECT_DOUBLE_EQ(s.density, 1.0);
  EXPECT_DOUBLE_EQ(s.k_n, 10000.0);
  EXPECT_DOUBLE_EQ(s.k_t, 7000.0);
  EXPECT_DOUBLE_EQ(s.mu, 0.1);
  EXPECT_DOUBLE_EQ(s.fluid_viscosity, 0.1);
  // The seed writes `viscous 1.88`: 6 pi eta_f a = 1.88496 to its 3 significant figures.
  EXPECT_NEAR(s.drag_coefficient, 6 * kPi * 0.1, 1e-12);
  EXPECT_EQ(fmt::format("{:.3g}", s.drag_coefficient), "1.88");
  EXPECT_DOUBLE_EQ(s.drag_scale_large, 1.4);
  EXPECT_DOUBLE_EQ(s.shear_rate, 0.001);  // erate 0.001
  EXPECT_DOUBLE_EQ(s.h_min, 0.001);
  EXPECT_DOUBLE_EQ(s.h_cut, 0.05);
  EXPECT_DOUBLE_EQ(s.timestep, 1e-4);
  EXPECT_DOUBLE_EQ(s.create_timestep, 1e-4);
  EXPECT_EQ(s.create_steps, 1000000);   // in.create: run 1000000
  EXPECT_EQ(s.create_thermo_every, 10000);
  EXPECT_EQ(s.run_steps, 30000000);     // in.run: run 30000000, strain 3
  EXPECT_EQ(s.thermo_every, 10000);     // thermo 10000
  EXPECT_EQ(s.seed_large, 123456);
  EXPECT_EQ(s.seed_small, 123457);
}

TEST(Mapping, SeedCampaignFileMapsToTheSeed) {
  const CampaignSpec spec = load_campaign_spec(RHEO_SOURCE_DIR "/campaigns/seed.json");
  const auto points = spec.points();
  ASSERT_EQ(points.size(), 1u);
  const LammpsSettings s = map_to_lammps(points[0]);
  const LammpsSettings expected = map_to_lammps(seed_point());
  EXPECT_EQ(s.n_large, expected.n_large);
  EXPECT_DOUBLE_EQ(s.box_length, expected.box_length);
  EXPECT_EQ(s.run_steps, expected.run_steps);
  EXPECT_EQ(s.create_steps, expected.create_steps);
  EXPECT_DOUBLE_EQ(s.drag_coefficient, expected.drag_coefficient);
  EXPECT_EQ(points[0].dump_every, 10000);  // the seed dumps every 10000 steps
}

TEST(Mapping, RoundsNToNearestAndKeepsPhiExact) {
  DimensionlessPoint p = seed_point();
  p.a_over_L = 1.0 / 15;  // phi L0^3 / pair volume = 107.60 -> 108 of each type
  const LammpsSettings s = map_to_lammps(p);
  EXPECT_EQ(s.n_large, 108);
  EXPECT_EQ(s.n_small, 108);
  // The box is resized for the rounded N: phi is exact to rounding error.
  EXPECT_NEAR(realised_phi(s), 0.5, 1e-14);
  EXPECT_NEAR(s.box_length, std::cbrt(108 * kSeedPairVolume / 0.5), 1e-12);
  EXPECT_NEAR(s.box_length, 15.018483, 1e-6);  // hand computation
  EXPECT_DOUBLE_EQ(s.realised_a_over_L, 1 / s.box_length);
  // 1/15.018483, not the requested 1/15: the stored a/L is the one simulated.
  EXPECT_NEAR(s.realised_a_over_L, 0.0665846212, 1e-10);

  // The seed's own a/L lands 7e-7 below 100 and rounds up to it.
  const LammpsSettings seed = map_to_lammps(seed_point());
  EXPECT_NEAR(realised_phi(seed), 0.5, 1e-14);
  EXPECT_NEAR(seed.realised_a_over_L, 0.0683148604, 1e-10);
}

TEST(Mapping, RoundsDownBelowHalf) {
  DimensionlessPoint p = seed_point();
  p.a_over_L = 0.068;
  p.phi = 0.45;  // 91.256 -> 91
  EXPECT_EQ(map_to_lammps(p).n_large, 91);
  p.phi = 0.55;  // 111.535 -> 112
  EXPECT_EQ(map_to_lammps(p).n_large, 112);
  EXPECT_NEAR(realised_phi(map_to_lammps(p)), 0.55, 1e-14);
}

TEST(Mapping, OtherValues) {
  DimensionlessPoint p = seed_point();
  p.stiffness_number = 1e-4;  // gamma_dot = 1e-4 * sqrt(1e4) = 0.01
  p.stokes_number = 0.02;     // eta_f = 0.01 / 0.02 = 0.5
  p.size_ratio = 1.2;
  p.kt_over_kn = 0.5;
  p.mu = 1.0;
  p.h_min = 0.002;
  p.h_cut = 0.1;
  p.strain = 2;
  p.timestep = 5e-5;
  p.seed = 42;
  p.replica = 3;
  const LammpsSettings s = map_to_lammps(p);
  EXPECT_DOUBLE_EQ(s.shear_rate, 0.01);
  EXPECT_DOUBLE_EQ(s.fluid_viscosity, 0.5);
  EXPECT_NEAR(s.drag_coefficient, 3 * kPi, 1e-12);
  EXPECT_DOUBLE_EQ(s.radius_large, 1.2);
  EXPECT_DOUBLE_EQ(s.diameter_large, 2.4);
  EXPECT_DOUBLE_EQ(s.drag_scale_large, 1.2);
  EXPECT_DOUBLE_EQ(s.k_t, 5000);
  EXPECT_DOUBLE_EQ(s.mu, 1.0);
  EXPECT_DOUBLE_EQ(s.h_min, 0.002);
  EXPECT_DOUBLE_EQ(s.h_cut, 0.1);
  EXPECT_EQ(s.run_steps, 4000000);  // 2 / (0.01 * 5e-5)
  EXPECT_EQ(s.thermo_every, 2000);  // 0.001 / (0.01 * 5e-5)
  EXPECT_EQ(s.create_steps, 1000000);  // creation_timestep 1e-4 of seed_point()
  EXPECT_EQ(s.seed_large, 42);
  EXPECT_EQ(s.seed_small, 43);
  // Smaller large spheres: 1 + 1.2^3 = 2.728 per pair, same a/L -> more particles.
  const double n = 0.5 * std::pow(14.6381, 3) / (4.0 / 3.0 * kPi * 2.728);
  EXPECT_EQ(s.n_large, std::llround(n));
  EXPECT_EQ(s.n_large, 137);
}

TEST(Mapping, ThermoIntervalIsAtLeastOneStep) {
  DimensionlessPoint p = seed_point();
  p.stiffness_number = 1;  // gamma_dot = 100: 0.001 strain is 0.1 steps of 1e-4
  EXPECT_EQ(map_to_lammps(p).thermo_every, 1);
}

TEST(AutoTimestep, SqueezeResistanceMatchesReferenceTable) {
  // docs: physics.md section 5, eta_f = 0.1, h = h_min = 0.001, printed to 3 figures.
  EXPECT_NEAR(squeeze_resistance(1, 1, 0.1, 0.001), 474, 0.5);
  EXPECT_NEAR(squeeze_resistance(1, 1.4, 0.1, 0.001), 645, 0.5);
  EXPECT_NEAR(squeeze_resistance(1.4, 1.4, 0.1, 0.001), 928, 0.5);
  // Symmetric in the two radii.
  EXPECT_NEAR(squeeze_resistance(1.4, 1, 0.1, 0.001), squeeze_resistance(1, 1.4, 0.1, 0.001),
              1e-9);
  // Leading term alone is (3/2) pi eta a^2 / h: 471.24 for a 1-1 pair at h = 0.01, eta = 1;
  // the log term adds 6 pi * 0.225 * ln(100) = 19.53.
  EXPECT_NEAR(squeeze_resistance(1, 1, 1, 0.01), 1.5 * kPi / 0.01 + 6 * kPi * 0.225 *
              std::log(100.0), 1e-9);
}

TEST(AutoTimestep, LubricationBoundForTheSeed) {
  // Seed parameters (eta_f = 0.1): 0.6 m_eff / X_A of the 1-1 pair = 0.6 * 2.0944 / 474.17
  // = 2.6502e-3 -> 2.65e-3, just below t_c / 17 = pi sqrt(2.0944 / 1e4) / 17 = 2.6744e-3:
  // 26.5 x the seed's 1e-4.
  DimensionlessPoint p = seed_point();
  p.timestep.reset();
  p.creation_timestep.reset();
  p.creation_time.reset();
  const LammpsSettings s = map_to_lammps(p);
  EXPECT_NEAR(s.timestep, 2.65e-3, 1e-15);
  EXPECT_EQ(fmt::format("{:.6g}", s.timestep), "0.00265");
  // "auto" creation resolves only the small-small contact: pi sqrt(2.0944 / 1e4) / 50.
  EXPECT_NEAR(s.create_timestep, 9.0930e-4, 1e-8);
  // ... for 10 relaxation times 2 m / (6 pi eta_f a) of the large sphere: 10 * 2 *
  // 11.4940 / 2.63894 = 87.111 time units.
  EXPECT_NEAR(s.create_duration, 87.1111, 1e-4);
  EXPECT_EQ(s.create_steps, 95800);                 // 87.111 / 9.0930e-4
  EXPECT_EQ(s.run_steps, 1132075);                  // 3 / (1e-3 * 2.65e-3)
  // Stability limit: min(0.8 * 4.4170e-3 = 3.5336e-3, t_c / 12.5 = 3.6372e-3).
  EXPECT_NEAR(s.stability_timestep, 3.5336e-3, 1e-7);
}

TEST(AutoTimestep, ContactBoundWhenFluidIsThin) {
  // Stokes number 10: eta_f = 1e-4, lubrication bound 2.65, drag bound 0.1 * 4.18879 /
  // (6 pi 1e-4) = 222; contact time of the 1-1 pair / 17 = 2.6744e-3 -> 2.67e-3.
  DimensionlessPoint p = seed_point();
  p.stokes_number = 10;
  p.timestep.reset();
  EXPECT_NEAR(map_to_lammps(p).timestep, 2.67e-3, 1e-15);
}

TEST(AutoTimestep, LubricationBoundForTheDemo) {
  // eta_f = 0.5: 0.6 * 2.0944 / 2370.84 = 5.3004e-4 -> 5.30e-4.
  DimensionlessPoint p = seed_point();
  p.stiffness_number = 1e-4;
  p.stokes_number = 0.02;
  p.strain = 2;
  p.timestep.reset();
  p.creation_timestep.reset();
  p.creation_time.reset();
  const LammpsSettings s = map_to_lammps(p);
  EXPECT_NEAR(s.timestep, 5.30e-4, 1e-16);
  EXPECT_EQ(s.run_steps, 377358);  // 2 / (0.01 * 5.30e-4)
  // The creation relaxes for 10 * 2 m / (6 pi eta_f a) of the large sphere = 17.42 time
  // units, at the contact-bound t_c / 50 = 9.0930e-4 (independent of eta_f).
  EXPECT_NEAR(s.create_duration, 17.4222, 1e-4);
  EXPECT_EQ(s.create_steps, 19160);
  EXPECT_NEAR(s.stability_timestep, 0.8 * 2.0944 / 2370.84, 1e-7);
}

TEST(AutoTimestep, DragBoundWhenTheFluidIsViscous) {
  // Stokes number 1e-4 with stiffness 1e-5: eta_f = 10; lubrication 0.6 * 2.0944 / 47417
  // = 2.6502e-5, drag 0.1 * 4.18879 / (6 pi 10) = 2.22e-3: lubrication still binds.
  TimestepScales scales;
  scales.fluid_viscosity = 10;
  const TimeScales t = time_scales(scales);
  EXPECT_NEAR(t.drag, 4.18879 / (6 * kPi * 10), 1e-6);
  EXPECT_NEAR(auto_timestep(scales), 2.65e-5, 1e-18);
}

TEST(AutoTimestep, ScalesWithTheGapFloor) {
  // h_min = 1e-5 makes X_A ~100x larger, so the step ~100x smaller.
  TimestepScales scales;
  scales.fluid_viscosity = 0.2;
  const double dt = auto_timestep(scales);
  scales.h_min = 1e-5;
  const double small = auto_timestep(scales);
  EXPECT_LT(small, dt / 80);
  EXPECT_GT(small, dt / 120);
}

}  // namespace
TEST(CreationTimestep, DoesNotFollowTheShearTimestep) {
  // Two points that differ only in their explicit shear timestep create the same packing
  // (same creation step and step count), so the timestep rungs of `convergence` and the
  // benchmarks compare paired trajectories.
  DimensionlessPoint p = seed_point();
  p.creation_timestep.reset();
  p.creation_time.reset();
  DimensionlessPoint q = p;
  q.timestep = 5e-5;
  const LammpsSettings a = map_to_lammps(p), b = map_to_lammps(q);
  EXPECT_NEAR(a.create_timestep, 9.0930e-4, 1e-8);  // t_c / 50 of the small pair
  EXPECT_DOUBLE_EQ(a.create_timestep, b.create_timestep);
  EXPECT_EQ(a.create_steps, b.create_steps);
  EXPECT_NE(a.run_steps, b.run_steps);
  // The limit of an explicit creation step is the contact limit t_c / 12.5 of the small pair.
  EXPECT_NEAR(a.create_stability_timestep, 4 * a.create_timestep, 1e-12);
}

TEST(CreationDuration, TenContactRelaxationTimesAtMostTheSeeds) {
  DimensionlessPoint p = seed_point();
  p.creation_timestep.reset();
  // The seed's own 100 time units when asked for (campaigns/seed.json does).
  p.creation_time = 100;
  EXPECT_EQ(map_to_lammps(p).create_steps, 109974);  // 100 / 9.0930e-4
  p.creation_time.reset();
  // Thin fluid (Stokes number 10, eta_f = 1e-4): 10 relaxation times would be 8.7e4 time
  // units; the seed's 100 is the cap.
  p.stokes_number = 10;
  EXPECT_DOUBLE_EQ(map_to_lammps(p).create_duration, 100);
  // Compression (phi > 0.5) over the same duration, then half of it at fixed volume.
  p = seed_point();
  p.creation_timestep.reset();
  p.creation_time.reset();
  p.phi = 0.6;
  const LammpsSettings s = map_to_lammps(p);
  EXPECT_EQ(s.create_steps, 95800);
  EXPECT_EQ(s.compress_steps, 95800);
  EXPECT_EQ(s.settle_steps, 47900);
}

TEST(CreationDuration, DampedContactRelaxationTime) {
  // m x'' + c x' + k x = 0. Underdamped: amplitude ~ exp(-c t / 2m).
  EXPECT_DOUBLE_EQ(damped_contact_relaxation_time(2, 1, 1), 4.0);
  // Critically damped (c^2 = 4 m k): both roots -c / 2m.
  EXPECT_DOUBLE_EQ(damped_contact_relaxation_time(1, 2, 1), 1.0);
  // Overdamped: the slow root (c - sqrt(c^2 - 4 m k)) / 2m = (10 - sqrt(96)) / 2, which tends
  // to k / c (here 0.1: time 9.899 against c / k = 10).
  EXPECT_NEAR(damped_contact_relaxation_time(1, 10, 1), 2 / (10 - std::sqrt(96.0)), 1e-12);
  // No drag: no relaxation.
  EXPECT_TRUE(std::isinf(damped_contact_relaxation_time(1, 0, 1)));
}

}  // namespace rheo
