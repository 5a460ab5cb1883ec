#pragma once
// Dimensionless point -> LAMMPS quantities, in the seed's units (a = 1, rho = 1,
// k_n = 1e4). Pure: no I/O, no validation (the spec parser validates every point it
// produces, including the checks that need these settings). Formulas: docs/spec.md.
#include <vector>

#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"

namespace rheo {

// Duration of the creation's relaxation ("auto" creation_time): this many slowest
// relaxation times of a contact with drag (TimeScales::creation_relaxation), at most the
// seed's 100 time units (1e6 steps of 1e-4). Measured in docs/numerics.md ("Packing
// creation", phi = 0.4-0.64): 2.3 of them leave overlaps above kMaxCreationOverlap at
// phi = 0.64, 5 stay 12x below it, 10 leave < 2e-6 a (fully relaxed).
inline constexpr double kCreateRelaxationTimes = 10.0;
inline constexpr double kMaxCreateDuration = 100.0;
// Strain between two stress outputs of the shear run (the seed: thermo 10000 at
// erate 1e-3 and dt 1e-4).
inline constexpr double kStressOutputStrain = 0.001;
// Number of thermo lines the creation stage prints (the seed: 1e6 steps / 10000).
inline constexpr double kCreateThermoLines = 100.0;
// Packings denser than this are not made by random insertion at the target phi (which
// jams with deep overlaps near random close packing) but inserted at kCreatePhi, relaxed,
// compressed to phi frictionlessly over the same duration and relaxed at fixed volume for
// kSettleFraction of it, docs/numerics.md. The seed's phi = 0.5 is made as in the seed.
inline constexpr double kCompressAbovePhi = 0.5;
inline constexpr double kCreatePhi = 0.3;
inline constexpr double kSettleFraction = 0.5;
// "auto" creation timestep: this fraction of the small-small contact time (the usual DEM
// resolution; the creation has neither lubrication nor a measured stress). Not the shear
// run's t_c/17: random insertion starts with near-coincident pairs, and at t_c/25 their
// first push-apart gains energy (mu = 0, phi = 0.5: kinetic energy 3e5 per atom).
inline constexpr double kCreationContactFraction = 1.0 / 50;
// Largest contact overlap (units of the small radius a) a created packing may keep.
inline constexpr double kMaxCreationOverlap = 0.01;

// fix rheo/control (docs/control.md). Imposed stress: the controller relaxes ln(gamma_dot)
// by (1 - sigma/sigma_t) over kStressControlStrain / (sigma_t / eta_f), i.e. one strain of a
// Newtonian fluid at that stress (but never faster than kControlDragTimes particle drag
// times, so the stress has followed the last rate change); it starts from the rate of a
// Maron-Pierce guess with phi_J = kGuessJammingPhi, is capped at kMaxRateOverScale
// sigma/eta_f (pair eta_r = 0.1: a target below that is unreachable) and arrested below
// kArrestRateOverScale sigma/eta_f.
inline constexpr double kStressControlStrain = 1.0;
inline constexpr double kControlDragTimes = 20.0;
inline constexpr double kGuessJammingPhi = 0.64;
inline constexpr double kMaxRateOverScale = 10.0;
inline constexpr double kArrestRateOverScale = 1e-4;
// Imposed pressure: d ln L_y / dt = (P_yy/P_t - 1) / (kPressureControlStrain / gamma_dot),
// at most kMaxDilationPerStrain per unit strain, the box never denser than
// kMaxControlledPhi (no flowing state is denser than random close packing). The
// packing's stiffness K = -d ln P_yy / d ln L_y (up to k_n / (P a) with contacts) needs
// K dt_c / T << 1; once it flows, K ~ 2 phi/(phi_m - phi) ~ 5-50 relaxes phi over
// 5/K strains, short enough for phi's autocorrelation to be resolved in a 20-strain run
// (at 40 it was 7 strains at J = 0.1, and phi's error came out 4x too small).
inline constexpr double kPressureControlStrain = 5.0;
inline constexpr double kMaxDilationPerStrain = 0.1;
inline constexpr double kMaxControlledPhi = 0.70;
// Steps between two controller updates (and stress evaluations).
inline constexpr std::int64_t kControlEverySteps = 10;

// Protocols (docs/spec.md, "Protocols"): stress outputs per oscillation cycle (harmonics
// up to the 9th are fitted per cycle: analysis/oscillatory_moduli.h), and the most steps a
// step program may hold (each is a pair of numbers on the fix's line).
inline constexpr double kOscillationSamplesPerCycle = 200;
inline constexpr double kMaxProgramSteps = 100;
// Stress-activated friction (docs/physics.md): sigma* = F / (kOnsetStressArea a^2) for the
// critical load F_CL or the repulsion F_0, and the default Debye length of the repulsion
// (Mari et al. 2014 use lambda = 0.02 a).
inline constexpr double kOnsetStressArea = 6 * 3.14159265358979323846;
inline constexpr double kDefaultRepulsionLength = 0.02;
// The repulsion's stiffness at contact, F_0 / lambda, at most this fraction of k_n: the
// timestep resolves the contact spring, and the exponential stiffens e-fold per lambda of
// overlap (yukawa/colloid continues it into the overlap).
inline constexpr double kMaxRepulsionStiffness = 0.5;
// Adhesion (pair cohesion, docs/physics.md): the pull F_a acts within this gap (units of
// a): ten times h_min, inside h_cut, so it adds no neighbour reach; and F_a's scale
// sigma_a = F_a / (kOnsetStressArea a^2), as sigma* is F's.
inline constexpr double kAdhesionRange = 0.01;
// The largest overlap an isolated adhesive bond may pull its contact to (F_a / k_n), in a.
inline constexpr double kMaxAdhesionOverlap = 0.01;

// Warm starts (docs/numerics.md, "Warm starts"): a point continued along phi is brought
// from its predecessor's phi to its own by an isotropic affine compression (or dilation)
// under shear, |d ln V| per unit shear strain at most kApproachVolumeRate, over at least
// kMinApproachStrain, unless approach_strain says otherwise. Measured on the 6-point
// curve (8 replicas each): at 0.1 per strain every point from phi 0.5 up agreed with its
// cold start within 1 combined s.e.; at 0.5-0.6 per strain (0.2 strain) phi 0.5 and 0.58
// came out 3-10 % low in some runs (up to 2.9 s.e.): a fast compression leaves the
// packing looser in stress for longer than the MSER cut sees.
inline constexpr double kApproachVolumeRate = 0.1;
inline constexpr double kMinApproachStrain = 0.1;
// The approach strain of a continued point along phi without approach_strain; 0 for a
// point that continues from none.
double default_approach_strain(const DimensionlessPoint& point);
// The approach strain the point runs (and its identity holds): approach_strain when given,
// else the default along phi; 0 for a point that continues from none or along a target.
double approach_strain(const DimensionlessPoint& point);

// Number of steps of a step program: the last may be shorter than step_strain.
std::int64_t program_step_count(const DimensionlessPoint& point);
// The steps of a step program, as run and as rendered: rate (or stress) factors 1, f, 1,
// f, ..., each held for step_strain, the last for what remains of `strain`.
struct ProgramStep {
  double factor = 1;
  double strain = 0;
};
std::vector<ProgramStep> program_steps(const DimensionlessPoint& point);

LammpsSettings map_to_lammps(const DimensionlessPoint& point);

}  // namespace rheo
