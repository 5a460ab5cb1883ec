#pragma once
// Lubrication and Stokes-drag resistance of spheres in a viscous fluid: the physics of
// pair_style lubricate/bmpoly, written without LAMMPS types so that it can be tested alone.
//
// Pair terms are the leading singular terms of Jeffrey & Onishi (1984) for two unequal
// spheres, assembled as in Ball & Melrose (1997): they act on the particles' own relative
// motion, so a pair moving rigidly feels no translation force. See docs/physics.md and
// ../shared/reference/physics.md §2 for the formulas and their normalisation.
#include <algorithm>
#include <cmath>

namespace rheo::lubrication {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

// The style's settings: fluid viscosity, gap regularisation and cutoff (surface gaps in
// distance units), and which terms are on.
struct Settings {
  double viscosity = 0;
  double h_min = 0;
  double h_cut = 0;
  bool log_terms = true;
};

// Dimensional resistance coefficients of one pair (i, j) at one gap.
// Force units per velocity for x_a, y_a; force per angular velocity for y_b_*; torque per
// angular velocity for y_c_*.
struct PairResistance {
  double x_a = 0;     // squeeze: 6 pi eta a_i X^A_11
  double y_a = 0;     // shear: 6 pi eta a_i Y^A_11
  double y_b_i = 0;   // shear-rotation seen from i: 4 pi eta a_i^2 Y^B_11(beta)
  double y_b_j = 0;   // shear-rotation seen from j: 4 pi eta a_j^2 Y^B_11(1/beta)
  double y_c_11 = 0;  // rotation of i: 8 pi eta a_i^3 Y^C_11(beta)
  double y_c_12 = 0;  // rotation coupling: pi eta (a_i + a_j)^3 Y^C_12(beta)
  double y_c_22 = 0;  // rotation of j: 8 pi eta a_j^3 Y^C_11(1/beta)
};

// Leading coefficients of the resistance functions for beta = a_j / a_i (Jeffrey & Onishi
// 1984; Jeffrey 1992). Each multiplies 1/xi or ln(1/xi) with xi = 2h / (a_i + a_j).
// (Products, not std::pow: these run for every close pair at every step.)
struct ResistanceFunctionCoefficients {
  static double cube(double x) { return x * x * x; }
  static double xa_inverse_gap(double b) { return 2 * b * b / cube(1 + b); }
  static double xa_log(double b) { return b * (1 + 7 * b + b * b) / (5 * cube(1 + b)); }
  static double ya_log(double b) { return 4 * b * (2 + b + 2 * b * b) / (15 * cube(1 + b)); }
  static double yb_log(double b) { return -b * (4 + b) / (5 * (1 + b) * (1 + b)); }
  static double yc11_log(double b) { return 2 * b / (5 * (1 + b)); }
  static double yc12_log(double b) { return 4 * b * b / (5 * cube(1 + b) * (1 + b)); }
};

// Resistance of a pair with radii a_i, a_j and surface gap h. Zero for h >= h_cut; for
// h < h_min (overlapping pairs included) the value at h_min.
inline PairResistance pair_resistance(double a_i, double a_j, double gap, const Settings& s) {
  PairResistance r;
  if (gap >= s.h_cut) return r;
  using F = ResistanceFunctionCoefficients;
  constexpr double pi = 3.14159265358979323846;
  const double h = std::max(gap, s.h_min);
  const double beta = a_j / a_i;
  const double inverse_beta = a_i / a_j;
  const double xi = 2 * h / (a_i + a_j);
  const double eta = s.viscosity;
  r.x_a = 6 * pi * eta * a_i * F::xa_inverse_gap(beta) / xi;
  if (!s.log_terms) return r;
  const double log_xi = std::log(1 / xi);
  r.x_a += 6 * pi * eta * a_i * F::xa_log(beta) * log_xi;
  r.y_a = 6 * pi * eta * a_i * F::ya_log(beta) * log_xi;
  r.y_b_i = 4 * pi * eta * a_i * a_i * F::yb_log(beta) * log_xi;
  r.y_b_j = 4 * pi * eta * a_j * a_j * F::yb_log(inverse_beta) * log_xi;
  r.y_c_11 = 8 * pi * eta * a_i * a_i * a_i * F::yc11_log(beta) * log_xi;
  r.y_c_12 = pi * eta * F::cube(a_i + a_j) * F::yc12_log(beta) * log_xi;
  r.y_c_22 = 8 * pi * eta * a_j * a_j * a_j * F::yc11_log(inverse_beta) * log_xi;
  return r;
}

// Motion of the pair: velocity of j relative to i, and the two angular velocities.
struct PairMotion {
  Vec3 relative_velocity;  // u_j - u_i
  Vec3 omega_i;
  Vec3 omega_j;
};

// Force on i (the force on j is its negative) and the torques on i and j.
struct PairLoads {
  Vec3 force_i;
  Vec3 torque_i;
  Vec3 torque_j;
};

// Loads of a pair with unit vector n from i to j. Exactly antisymmetric in force, and
// unchanged when i and j are swapped (with n -> -n), by construction of the coefficients.
inline PairLoads pair_loads(const PairResistance& r, Vec3 n, const PairMotion& m) {
  const Vec3 du = m.relative_velocity;
  const Vec3 du_normal = dot(du, n) * n;
  const Vec3 omega_i_perp = m.omega_i - dot(m.omega_i, n) * n;
  const Vec3 omega_j_perp = m.omega_j - dot(m.omega_j, n) * n;
  const Vec3 du_cross_n = cross(du, n);
  PairLoads loads;
  loads.force_i = r.x_a * du_normal + r.y_a * (du - du_normal) +
                  r.y_b_i * cross(m.omega_i, n) + r.y_b_j * cross(m.omega_j, n);
  loads.torque_i = r.y_b_i * du_cross_n - r.y_c_11 * omega_i_perp - r.y_c_12 * omega_j_perp;
  loads.torque_j = r.y_b_j * du_cross_n - r.y_c_12 * omega_i_perp - r.y_c_22 * omega_j_perp;
  return loads;
}

// One-body Stokes drag against the imposed flow: F = -6 pi eta a (u - u_inf),
// T = -8 pi eta a^3 (omega - omega_inf).
struct DragLoads {
  Vec3 force;
  Vec3 torque;
};

inline DragLoads stokes_drag(double a, double viscosity, Vec3 velocity_minus_flow,
                             Vec3 omega_minus_flow) {
  constexpr double pi = 3.14159265358979323846;
  return {-(6 * pi * viscosity * a) * velocity_minus_flow,
          -(8 * pi * viscosity * a * a * a) * omega_minus_flow};
}

// Magnitude of the single-sphere stresslet S = (20/3) pi eta a^3 E_inf; summed over the
// particles it is the Einstein viscosity 2.5 phi eta.
inline double stresslet_coefficient(double a, double viscosity) {
  constexpr double pi = 3.14159265358979323846;
  return 20.0 / 3.0 * pi * viscosity * a * a * a;
}

}  // namespace rheo::lubrication
