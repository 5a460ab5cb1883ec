#pragma once
// PROVISIONAL automatic timestep for `"timestep": "auto"`. A later issue derives the rule
// from a measured accuracy study; until then this is a conservative stability bound. It
// lives in its own file so it can be replaced without touching the mapping.
namespace rheo {

// Leading-order squeeze resistance X_A = 6 pi eta a_i X^A_11 of two spheres at surface
// gap h (Jeffrey & Onishi 1984; docs/spec.md), symmetric in a_i, a_j.
double squeeze_resistance(double radius_i, double radius_j, double viscosity, double gap);

// Duration pi sqrt(m_eff / k_n) of a linear-spring contact.
double contact_time(double reduced_mass, double k_n);

struct TimestepScales {
  double radius_small = 1;
  double radius_large = 1.4;
  double density = 1;
  double k_n = 1e4;
  double fluid_viscosity = 0;
  double h_min = 0.001;
};

// dt = min over the three pair types of 0.05 m_eff / X_A(h_min) and contact time / 50,
// rounded down to 3 significant digits so the rendered input holds exactly this value.
double auto_timestep(const TimestepScales& scales);

}  // namespace rheo
