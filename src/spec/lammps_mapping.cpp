#include "spec/lammps_mapping.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "spec/auto_timestep.h"

namespace rheo {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Rounds to the nearest integer, saturating instead of overflowing: absurd inputs then
// fail the spec's range checks rather than invoke undefined behaviour.
std::int64_t saturating_round(double x) {
  constexpr double kLimit = 9.0e18;
  if (!(x < kLimit)) return std::numeric_limits<std::int64_t>::max();
  if (x < -kLimit) return std::numeric_limits<std::int64_t>::min();
  return std::llround(x);
}

}  // namespace

std::int64_t program_step_count(const DimensionlessPoint& point) {
  if (!(point.step_strain > 0) || !(point.strain > 0)) return 0;
  // A last step shorter than 1e-9 of step_strain is round-off of an exact multiple.
  return std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::ceil(point.strain / point.step_strain - 1e-9)));
}

std::vector<ProgramStep> program_steps(const DimensionlessPoint& point) {
  const std::int64_t n = program_step_count(point);
  std::vector<ProgramStep> steps;
  for (std::int64_t k = 0; k < n; ++k)
    steps.push_back({k % 2 == 0 ? 1.0 : point.step_factor,
                     k + 1 < n ? point.step_strain
                               : point.strain - static_cast<double>(n - 1) * point.step_strain});
  return steps;
}

double default_approach_strain(const DimensionlessPoint& point) {
  if (!(point.previous_phi > 0)) return 0;
  return std::max(kMinApproachStrain,
                  std::abs(std::log(point.phi / point.previous_phi)) / kApproachVolumeRate);
}

double approach_strain(const DimensionlessPoint& point) {
  if (point.approach_strain > 0) return point.approach_strain;
  const bool along_phi = !point.continues_from.empty() && point.previous_phi != point.phi;
  return along_phi ? default_approach_strain(point) : 0;
}

LammpsSettings map_to_lammps(const DimensionlessPoint& point) {
  LammpsSettings s;  // a, rho, k_n keep their seed values
  const double a = s.radius_small;

  s.radius_large = point.size_ratio * a;
  s.diameter_small = 2 * a;
  s.diameter_large = 2 * s.radius_large;

  // Equal numbers n of each type. n is rounded from the requested a/L; the box is then
  // resized so phi is exact, and the a/L actually simulated is stored. A continued point
  // keeps the particles of its chain, whose first point's phi set them.
  const double pair_volume =
      4.0 / 3.0 * kPi * (std::pow(a, 3) + std::pow(s.radius_large, 3));
  const double nominal_length = a / point.a_over_L;
  const double count_phi = point.chain_phi > 0 ? point.chain_phi : point.phi;
  const std::int64_t n =
      saturating_round(count_phi * std::pow(nominal_length, 3) / pair_volume);
  s.n_large = n;
  s.n_small = n;
  s.box_length = std::cbrt(static_cast<double>(n) * pair_volume / point.phi);
  s.realised_a_over_L = a / s.box_length;

  s.k_t = point.kt_over_kn * s.k_n;
  s.mu = point.mu;
  const double contact_frequency = std::sqrt(s.k_n / (s.density * std::pow(a, 3)));
  s.control = point.control;
  if (point.control == ControlMode::stress) {
    // The stress numbers name sigma through the rate a Newtonian fluid would have at it.
    s.stress_rate_scale = point.stress_stiffness_number * contact_frequency;
    s.fluid_viscosity = s.density * s.stress_rate_scale * a * a / point.stress_stokes_number;
    s.target_stress = s.fluid_viscosity * s.stress_rate_scale;
    const double guess = std::pow(1 - std::min(point.phi, 0.95 * kGuessJammingPhi) /
                                          kGuessJammingPhi, 2);
    s.shear_rate = s.stress_rate_scale * guess;
    s.max_shear_rate = kMaxRateOverScale * s.stress_rate_scale;
    s.arrest_shear_rate = kArrestRateOverScale * s.stress_rate_scale;
  } else {
    s.shear_rate = point.stiffness_number * contact_frequency;
    s.fluid_viscosity = s.density * s.shear_rate * a * a / point.stokes_number;
  }
  s.drag_coefficient = 6 * kPi * s.fluid_viscosity * a;
  s.drag_scale_large = s.radius_large / a;  // Stokes drag grows linearly with radius
  s.h_min = point.h_min * a;
  s.h_cut = point.h_cut * a;

  TimestepScales scales;
  scales.radius_small = a;
  scales.radius_large = s.radius_large;
  scales.density = s.density;
  scales.k_n = s.k_n;
  scales.fluid_viscosity = s.fluid_viscosity;
  scales.h_min = s.h_min;
  const TimeScales times = time_scales(scales);
  s.lubrication_time = times.lubrication;
  s.contact_time = times.contact;
  s.drag_time = times.drag;
  s.stability_timestep = stability_limit_timestep(scales);
  s.timestep = point.timestep ? *point.timestep : auto_timestep(scales);

  // The creation stage has no lubrication; its step only has to resolve the contact of
  // the lightest (small-small) pair. It does not follow the shear timestep (the seed uses
  // one dt for both; campaigns/seed.json sets creation_timestep to match), so that points
  // differing only in their shear timestep start from the same packing.
  const double small_mass = s.density * 4.0 / 3.0 * kPi * std::pow(a, 3);
  const double small_pair_contact = contact_time(small_mass / 2, s.k_n);
  s.create_stability_timestep = small_pair_contact * kContactStabilityFraction;
  s.create_timestep = point.creation_timestep ? *point.creation_timestep
                                              : small_pair_contact * kCreationContactFraction;
  s.creation_relaxation_time = times.creation_relaxation;
  s.create_duration = point.creation_time
                          ? *point.creation_time
                          : std::min(kMaxCreateDuration,
                                     kCreateRelaxationTimes * times.creation_relaxation);
  s.create_steps = saturating_round(s.create_duration / s.create_timestep);
  s.create_thermo_every = std::max<std::int64_t>(
      1, saturating_round(static_cast<double>(s.create_steps) / kCreateThermoLines));

  s.create_box_length = s.box_length;
  if (point.phi > kCompressAbovePhi) {
    s.create_box_length = std::cbrt(static_cast<double>(n) * pair_volume / kCreatePhi);
    s.compress_steps = saturating_round(s.create_duration / s.create_timestep);
    s.settle_steps = saturating_round(kSettleFraction * s.create_duration / s.create_timestep);
  }

  if (point.control == ControlMode::stress) {
    s.control_time = std::max(kStressControlStrain / s.stress_rate_scale,
                              kControlDragTimes * s.drag_time);
    s.control_every = kControlEverySteps;
  } else if (point.control == ControlMode::pressure) {
    s.target_pressure = s.fluid_viscosity * s.shear_rate / point.viscous_number;
    s.control_time = kPressureControlStrain / s.shear_rate;
    s.max_dilation_rate = kMaxDilationPerStrain * s.shear_rate;
    s.max_controlled_phi = kMaxControlledPhi;
    s.control_every = kControlEverySteps;
  }

  const double strain_per_step = s.shear_rate * s.timestep;
  s.run_steps = saturating_round(point.strain / strain_per_step);
  // The output interval's strain at the fastest rate of the run.
  double fastest = 1;
  s.protocol = point.protocol;
  if (point.protocol == ShearProtocol::reversal) {
    s.reversal_strain = point.reversal_strain;
    s.run_steps = saturating_round((point.reversal_strain + point.strain) / strain_per_step);
  } else if (point.protocol == ShearProtocol::oscillatory) {
    // The stiffness and Stokes numbers name omega; the peak rate is gamma_0 omega.
    s.angular_frequency = s.shear_rate;
    s.strain_amplitude = point.strain_amplitude;
    const double period_steps = 2 * kPi / (s.angular_frequency * s.timestep);
    s.run_steps = saturating_round(point.cycles * period_steps);
  } else if (point.protocol == ShearProtocol::steps && point.control == ControlMode::rate) {
    // Each step's strain at its own rate.
    double steps = 0;
    for (const ProgramStep& step : program_steps(point))
      steps += step.strain / (step.factor * strain_per_step);
    s.run_steps = saturating_round(steps);
  }
  if (point.protocol == ShearProtocol::steps) fastest = std::max(1.0, point.step_factor);
  if (point.control == ControlMode::stress) {
    // The rate is an output: the run ends when fix rheo/control has accumulated `strain`
    // (fix halt in in.run), at the latest after the steps of that strain at the arrest rate.
    constexpr double kMaxRunSteps = 2147483647.0;  // LAMMPS's `run N` is an int
    s.run_steps = saturating_round(
        std::min(kMaxRunSteps, point.strain / (s.arrest_shear_rate * s.timestep)));
  }
  s.thermo_every = std::max<std::int64_t>(
      1, saturating_round(kStressOutputStrain / (fastest * strain_per_step)));
  if (point.protocol == ShearProtocol::oscillatory)
    s.thermo_every = std::max<std::int64_t>(
        1, saturating_round(2 * kPi / (s.angular_frequency * s.timestep) /
                            kOscillationSamplesPerCycle));

  // Adhesion against the point's own stress: the imposed one, or eta_f gamma_dot.
  s.rolling_friction = point.rolling_friction;
  if (point.adhesion_ratio > 0) {
    const double reference =
        point.control == ControlMode::stress ? s.target_stress : s.fluid_viscosity * s.shear_rate;
    s.adhesion_force = kOnsetStressArea * a * a * point.adhesion_ratio * reference;
    s.adhesion_range = kAdhesionRange * a;
  }

  // The onset stress against the point's own stress scale (friction_model.h).
  s.friction_model = point.friction_model;
  if (point.friction_model != FrictionModel::constant) {
    s.onset_stress = point.control == ControlMode::stress
                         ? s.target_stress / point.stress_ratio
                         : s.fluid_viscosity * s.shear_rate / point.rate_ratio;
    const double force = kOnsetStressArea * a * a * s.onset_stress;
    if (point.friction_model == FrictionModel::critical_load) s.critical_load = force;
    if (point.friction_model == FrictionModel::repulsion) {
      s.repulsion_force = force;
      s.repulsion_length =
          (point.repulsion_length > 0 ? point.repulsion_length : kDefaultRepulsionLength) * a;
    }
  }

  // A continued point's approach: along phi, the compression's steps at the point's rate;
  // along a target, none (the state is passed on as it is).
  s.continued = !point.continues_from.empty();
  if (s.continued && point.previous_phi != point.phi) {
    s.approach_steps =
        std::max<std::int64_t>(1, saturating_round(approach_strain(point) / strain_per_step));
  }

  s.seed_large = point.seed;
  s.seed_small = point.seed + 1;
  return s;
}

}  // namespace rheo
