#pragma once
// Automatic timestep for `"timestep": "auto"` and the stability limit that refuses an
// explicit timestep. The safety factors are measured, not guessed: docs/numerics.md gives
// paired-trajectory runs (phi = 0.5-0.64, N ~ 200) they come from.
namespace rheo {

// Leading-order squeeze resistance X_A = 6 pi eta a_i X^A_11 of two spheres at surface
// gap h (Jeffrey & Onishi 1984; docs/spec.md), symmetric in a_i, a_j.
double squeeze_resistance(double radius_i, double radius_j, double viscosity, double gap);

// Duration pi sqrt(m_eff / k_n) of a linear-spring contact.
double contact_time(double reduced_mass, double k_n);

// Slowest decay time of a contact spring with drag, m x'' + drag x' + k x = 0: 2m/drag when
// underdamped (the kinetic energy decays at drag/m), the slow root's when overdamped.
double damped_contact_relaxation_time(double mass, double drag, double k);

struct TimestepScales {
  double radius_small = 1;
  double radius_large = 1.4;
  double density = 1;
  double k_n = 1e4;
  double fluid_viscosity = 0;
  double h_min = 0.001;
};

// The three time scales of the shear run, each the minimum over the pair types
// (1,1), (1,r), (r,r) (or the particle sizes, for drag).
struct TimeScales {
  double lubrication = 0;  // m_eff / X_A(h_min)
  double contact = 0;      // pi sqrt(m_eff / k_n)
  double drag = 0;         // m / (6 pi eta_f a)
  // Of the creation stage (contacts and drag, no lubrication): the slowest
  // damped_contact_relaxation_time over the sizes (infinite without fluid).
  double creation_relaxation = 0;
};
TimeScales time_scales(const TimestepScales& scales);

// Measured safety factors (docs/numerics.md, "Timestep": paired trajectories from one
// state, bench/timestep_pairs). Bias of eta_r <= 0.2 % up to 0.6 m_eff/X_A at phi
// 0.5-0.64, no negative stress sample; 0.8 m_eff/X_A has the first negative samples from
// phi 0.58 and drifts by -8.6 % at 0.62; 1.2 is unstable everywhere. Contacts the same
// way: t_c/17 within 0.11 % (seed parameters, phi 0.5 and 0.58), t_c/13 has the first
// negative samples (seed, phi 0.58).
constexpr double kLubricationAccuracyFraction = 0.6;    // auto: dt = 0.6 m_eff/X_A
constexpr double kContactAccuracyFraction = 1.0 / 17;   // auto: dt <= t_c / 17
constexpr double kDragAccuracyFraction = 0.1;           // auto: dt <= 0.1 m / 6 pi eta a
constexpr double kLubricationStabilityFraction = 0.8;   // refused above 0.8 m_eff/X_A
constexpr double kContactStabilityFraction = 1.0 / 12.5; // refused above t_c / 12.5
constexpr double kDragStabilityFraction = 1.0;          // refused above m / 6 pi eta a

// dt = min(0.6 m_eff/X_A, t_c/17, 0.1 m/(6 pi eta a)), rounded down to 3 significant
// digits so the rendered input holds exactly this value.
double auto_timestep(const TimestepScales& scales);

// Largest explicit timestep accepted without "allow_unstable": above it the scan saw runs
// blow up or drift by more than their statistical error.
double stability_limit_timestep(const TimestepScales& scales);

}  // namespace rheo
