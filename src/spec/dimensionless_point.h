#pragma once
// One simulation point of a campaign, in the dimensionless numbers of the seed paper
// (Ness 2022). Units: a = 1 (small radius), rho = 1, k_n = 1e4, see docs/spec.md.
#include <cstdint>
#include <optional>
#include <string>

#include "spec/control_mode.h"
#include "spec/friction_model.h"
#include "spec/shear_protocol.h"
#include "spec/start_mode.h"

namespace rheo {

struct DimensionlessPoint {
  double a_over_L = 0;          // small radius over box length (before rounding N)
  double stiffness_number = 0;  // gamma_dot * sqrt(rho a^3 / k_n)
  double stokes_number = 0;     // rho gamma_dot a^2 / eta_f
  double mu = 0;                // interparticle friction coefficient
  double phi = 0;               // solid volume fraction
  double strain = 0;            // total shear strain gamma_dot * t
  double size_ratio = 1.4;      // large radius / small radius
  double kt_over_kn = 0.7;      // tangential / normal contact stiffness
  double h_min = 0.001;         // lubrication gap regularisation (units of a)
  double h_cut = 0.05;          // lubrication gap cutoff (units of a)
  std::optional<double> timestep;  // LAMMPS time units; empty = "auto"
  // Timestep of the creation stage; empty = "auto" (t_c / 50 of the small pair), whatever
  // the shear timestep: points that differ only in `timestep` then shear the same packing.
  std::optional<double> creation_timestep;
  // Time units of the creation's relaxation (and compression); empty = "auto" (10 slowest
  // contact relaxation times with drag, at most the seed's 100).
  std::optional<double> creation_time;
  std::int64_t seed = 123456;   // RNG seed of the packing (seed, seed + 1 for the types)
  int replica = 0;              // replica index; replicas use distinct seeds
  std::int64_t dump_every = 0;  // particle dump interval in steps; 0 = no dump files
  // Numerics (docs/numerics.md). Non-default values only enter the point's identity.
  bool allow_unstable = false;  // accept an explicit timestep above the stability limit
  double target_error = 0;      // relative std error of eta_r to stop at; 0 = fixed strain
  double max_strain = 0;        // cap on the strain with target_error; 0 = 10 x strain
  // Control (docs/spec.md, "Control"). Targets of the other modes stay 0.
  ControlMode control = ControlMode::rate;
  double viscous_number = 0;           // pressure: J = eta_f gamma_dot / P_yy
  double stress_stiffness_number = 0;  // stress: (sigma / eta_f) sqrt(rho a^3 / k_n)
  double stress_stokes_number = 0;     // stress: rho sigma a^2 / eta_f^2
  // Protocol (docs/spec.md, "Protocols"). Parameters of the other protocols stay 0.
  // Under "oscillatory" the stiffness and Stokes numbers are built on the angular
  // frequency omega instead of the shear rate.
  ShearProtocol protocol = ShearProtocol::steady;
  double reversal_strain = 0;   // reversal: forward strain gamma_1; `strain` follows reversed
  double strain_amplitude = 0;  // oscillatory: gamma_0 (strain = gamma_0 sin(omega t))
  double cycles = 0;            // oscillatory: number of cycles run
  double step_factor = 0;       // steps: the rate (stress) alternates 1, f, 1, f, ...
  double step_strain = 0;       // steps: strain of each step; `strain` is the whole run
  // Stress-activated friction (docs/spec.md, "Friction models"): the onset stress sigma*
  // is set against the point's own stress (stress control) or fluid stress eta_f gamma_dot
  // (rate control), so the stiffness and Stokes numbers stay numerical parameters.
  FrictionModel friction_model = FrictionModel::constant;
  double stress_ratio = 0;      // stress control: sigma / sigma*
  double rate_ratio = 0;        // rate control: eta_f gamma_dot / sigma*
  double repulsion_length = 0;  // repulsion: Debye length lambda / a; 0 = the default
  // Other contact physics (docs/spec.md, "Contact extras"); 0 = none.
  double rolling_friction = 0;  // mu_roll of granular's rolling sds (k_roll = k_t)
  double adhesion_ratio = 0;    // sigma_a / the point's stress, sigma_a = F_a / (6 pi a^2)
  // Warm starts (docs/spec.md, "Warm starts"). Under "continue" the points along the spec's
  // chain key form a chain: the first creates its packing, each later one starts from the
  // final state of the one before (continues_from), with the first one's particles.
  StartMode start = StartMode::fresh;
  double approach_strain = 0;   // chain along phi: strain of the compression; 0 = by rate
  std::string continues_from;   // hash of the point this one starts from; empty: creates
  double chain_phi = 0;         // phi of the chain's first point (sets N); 0 = own phi
  double previous_phi = 0;      // phi of the point it continues from (the approach's start)
};

}  // namespace rheo
