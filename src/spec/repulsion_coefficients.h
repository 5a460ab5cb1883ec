#pragma once
// The repulsive-force model of Mari, Seto, Morris & Denn (J. Rheol. 2014) as LAMMPS's
// `yukawa/colloid` sub-style of the shear run's hybrid/overlay: F = A exp(-kappa h) in
// the surface gap h = r - a_i - a_j, per type pair (LAMMPS type 1 the large spheres,
// type 2 the small, as in templates/in.create). Pure: numbers in, numbers and text out;
// the spec's validation is the caller's. Convention and cutoff: docs/physics.md,
// "Repulsive-force model".
#include <array>
#include <string>

namespace rheo {

// How the amplitude of a pair depends on its radii.
enum class RepulsionRadiusScaling {
  // A_ij = F_0 for every pair.
  same_amplitude,
  // A_ij = F_0 * 2 a_i a_j / ((a_i + a_j) a): the reduced radius of the pair over that of
  // two small spheres (Derjaguin: a double layer's force between spheres goes with the
  // reduced radius; LF_DEM's RepulsiveForce scales it so). F_0 is the small-small one.
  reduced_radius,
};

// Surface gaps beyond which the force is dropped, in Debye lengths: the force at the
// cutoff is exp(-7) = 9.1e-4 of its value at contact (docs/physics.md).
inline constexpr double kRepulsionCutoffDecayLengths = 7.0;

struct RepulsionInput {
  double f0 = 0;                // F_0: force at contact of two small spheres (force units)
  double debye_length = 0;      // lambda (distance units; the spec's repulsion_length * a)
  double radius_small = 1;      // a, LAMMPS type 2
  double radius_large = 1.4;    // LAMMPS type 1
  RepulsionRadiusScaling scaling = RepulsionRadiusScaling::reduced_radius;
  double cutoff_decay_lengths = kRepulsionCutoffDecayLengths;  // c: cutoff gap c lambda
};

// `pair_coeff type_i type_j yukawa/colloid amplitude cutoff`.
struct RepulsionPairCoeff {
  int type_i = 0;
  int type_j = 0;
  double amplitude = 0;  // A: the force at contact (h = 0), force units
  double cutoff = 0;     // centre-to-centre: a_i + a_j + c lambda
};

struct RepulsionCoefficients {
  double kappa = 0;          // 1 / lambda
  double global_cutoff = 0;  // pair_style's cutoff: the largest of the three (1-1)
  std::array<RepulsionPairCoeff, 3> pairs;  // 1-1 (large-large), 1-2, 2-2 (small-small)
};

// Throws std::invalid_argument unless f0 >= 0, debye_length > 0, cutoff_decay_lengths
// > 0 and 0 < radius_small <= radius_large.
RepulsionCoefficients repulsion_coefficients(const RepulsionInput& input);

// sigma* = F_0 / (6 pi a^2), a the small radius: granular/clm's convention for F_CL
// (docs/physics.md), so that sigma/sigma* means the same in both models.
double repulsion_stress_scale(double f0, double radius_small);

// "yukawa/colloid kappa global_cutoff": the sub-style's part of
// `pair_style hybrid/overlay granular lubricate/bmpoly ... yukawa/colloid kappa cutoff`.
std::string repulsion_pair_style_args(const RepulsionCoefficients& c);

// The three lines "pair_coeff I J yukawa/colloid A cutoff", newline-terminated, numbers in
// the shortest form that reads back exactly.
std::string repulsion_pair_coeff_lines(const RepulsionCoefficients& c);

}  // namespace rheo
