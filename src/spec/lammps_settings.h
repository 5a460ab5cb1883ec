#pragma once
// The LAMMPS quantities that realise one DimensionlessPoint (see lammps_mapping.h).
#include <cstdint>

#include "spec/control_mode.h"
#include "spec/friction_model.h"
#include "spec/shear_protocol.h"

namespace rheo {

struct LammpsSettings {
  // Fixed unit choices of the seed: a = 1, rho = 1, k_n = 1e4.
  double radius_small = 1.0;
  double density = 1.0;
  double k_n = 1.0e4;

  double radius_large = 1.4;
  double diameter_small = 2.0;
  double diameter_large = 2.8;
  std::int64_t n_small = 0;  // LAMMPS type 2
  std::int64_t n_large = 0;  // LAMMPS type 1 (as in the seed)
  double box_length = 0;     // cubic box, chosen so that phi is exact for the rounded N
  double realised_a_over_L = 0;

  double k_t = 0;
  double mu = 0;
  // erate of fix deform; under stress control the starting rate of fix rheo/control, the
  // rate its step counts and output interval are planned with (lammps_mapping.h).
  double shear_rate = 0;
  double fluid_viscosity = 0;  // eta_f
  double drag_coefficient = 0; // 6 pi eta_f a (fix viscous in the creation stage)
  double drag_scale_large = 0; // fix viscous scale for type 1 (= size_ratio)
  double h_min = 0;
  double h_cut = 0;

  // Time scales of the shear run (auto_timestep.h): what timestep and the limit derive from.
  double lubrication_time = 0;  // m_eff / X_A(h_min), smallest over the pair types
  double contact_time = 0;      // pi sqrt(m_eff / k_n), smallest over the pair types
  double drag_time = 0;         // m / (6 pi eta_f a), smallest over the sizes
  double timestep = 0;
  double stability_timestep = 0;  // largest timestep accepted without allow_unstable
  double create_timestep = 0;  // timestep of the creation stage (no lubrication)
  double create_stability_timestep = 0;  // largest creation timestep accepted
  double creation_relaxation_time = 0;   // slowest contact relaxation with drag
  double create_duration = 0;  // time units of the relaxation (and of the compression)
  std::int64_t create_steps = 0;
  std::int64_t create_thermo_every = 0;  // thermo interval of the creation stage
  // Creation by compression (phi > kCompressAbovePhi): insertion box and step counts; the
  // insertion box equals box_length and both counts are 0 otherwise.
  double create_box_length = 0;
  std::int64_t compress_steps = 0;
  std::int64_t settle_steps = 0;
  std::int64_t run_steps = 0;
  std::int64_t thermo_every = 0;  // output interval of the stress, in steps
  // fix rheo/control (docs/control.md); all 0 under control "rate".
  ControlMode control = ControlMode::rate;
  double target_stress = 0;      // sigma_xy held under "stress" (= -P_xy)
  double stress_rate_scale = 0;  // sigma / eta_f: the rate of a Newtonian fluid at sigma
  double max_shear_rate = 0;     // "stress": the controller's cap; reaching it fails the point
  double arrest_shear_rate = 0;  // "stress": below it the flow has arrested
  double target_pressure = 0;    // P_yy held under "pressure"
  double max_dilation_rate = 0;  // "pressure": largest |d ln L_y / dt|
  double max_controlled_phi = 0; // "pressure": the box never compresses beyond it
  double control_time = 0;       // the controller's time constant
  std::int64_t control_every = 0;  // steps between controller updates
  // Protocol (shear_protocol.h): under "oscillatory" shear_rate is omega, the rate the
  // stiffness and Stokes numbers are built on, and the peak rate is strain_amplitude omega.
  ShearProtocol protocol = ShearProtocol::steady;
  double angular_frequency = 0;  // "oscillatory": omega (radians per time unit)
  double strain_amplitude = 0;   // "oscillatory": gamma_0
  double reversal_strain = 0;    // "reversal": forward strain before the reversal
  // Stress-activated friction (friction_model.h); 0 under "constant". Both models' onset
  // stress is sigma* = F / (6 pi a^2), F = F_CL or F_0 (docs/physics.md).
  FrictionModel friction_model = FrictionModel::constant;
  double onset_stress = 0;       // sigma*
  double critical_load = 0;      // "critical_load": F_CL of pair granular/clm
  double repulsion_force = 0;    // "repulsion": F_0, the repulsion at contact
  double repulsion_length = 0;   // "repulsion": lambda (length units)
  // Contact extras: rolling friction (needs newton on: docs/physics.md) and adhesion
  // (pair cohesion: F_a within the gap adhesion_range); 0 when absent.
  double rolling_friction = 0;
  double adhesion_force = 0;
  double adhesion_range = 0;
  // Warm start (start "continue", not the first of its chain): the shear run starts from
  // the state of the point before it (in.approach, not in.create), after approach_steps
  // of compression to this point's phi (0 along a chain of targets).
  bool continued = false;
  std::int64_t approach_steps = 0;
  std::int64_t seed_large = 0;    // create_atoms seed of type 1
  std::int64_t seed_small = 0;    // create_atoms seed of type 2
};

}  // namespace rheo
