#pragma once
// Lubrication and Stokes-drag resistance of spheres in a viscous fluid: the physics of
// pair_style lubricate/bmpoly, written without LAMMPS types so that it can be tested alone.
//
// Pair terms are the leading singular terms of Jeffrey & Onishi (1984) for two unequal
// spheres, assembled as in Ball & Melrose (1997): they act on the particles' own relative
// motion, so a pair moving rigidly feels no translation force. See docs/physics.md for
// the formulas and their normalisation.
//
// The per-pair functions are templates on the number type R: double for the reference
// loops, or Double4 / Double8 (four / eight pairs, one per lane) for the vector loops;
// simd_lanes.h holds those types and the arithmetic (mul_add, log_positive, larger) the
// formulas are written in, which rounds the same way for every R.
#include <algorithm>
#include <cmath>

#include "lammps/simd_lanes.h"
#include "lammps/vec3.h"

namespace rheo::lubrication {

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
template <class R> struct PairResistanceT {
  R x_a{};     // squeeze: 6 pi eta a_i X^A_11
  R y_a{};     // shear: 6 pi eta a_i Y^A_11
  R y_b_i{};   // shear-rotation seen from i: 4 pi eta a_i^2 Y^B_11(beta)
  R y_b_j{};   // shear-rotation seen from j: 4 pi eta a_j^2 Y^B_11(1/beta)
  R y_c_11{};  // rotation of i: 8 pi eta a_i^3 Y^C_11(beta)
  R y_c_12{};  // rotation coupling: pi eta (a_i + a_j)^3 Y^C_12(beta)
  R y_c_22{};  // rotation of j: 8 pi eta a_j^3 Y^C_11(1/beta)
};
using PairResistance = PairResistanceT<double>;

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

// Gap-independent part of a pair's resistance: depends on the radii and the viscosity
// only, so the pair style can tabulate it per type pair when every atom of a type has
// the same radius. With 1/xi = (a_i + a_j) / (2h), each coefficient of PairResistance is
// (prefactor / h) or (prefactor * ln(1/xi)).
template <class R> struct PairPrefactorsT {
  R half_radius_sum{};  // (a_i + a_j) / 2
  R xa_inverse_gap{};   // 6 pi eta a_i X^A_11[1/xi] (a_i + a_j) / 2, times 1/h
  R xa_log{};           // 6 pi eta a_i X^A_11[log]
  R ya_log{};           // 6 pi eta a_i Y^A_11[log]
  R yb_i_log{};         // 4 pi eta a_i^2 Y^B_11[log](beta)
  R yb_j_log{};         // 4 pi eta a_j^2 Y^B_11[log](1/beta)
  R yc11_log{};         // 8 pi eta a_i^3 Y^C_11[log](beta)
  R yc12_log{};         // pi eta (a_i + a_j)^3 Y^C_12[log](beta)
  R yc22_log{};         // 8 pi eta a_j^3 Y^C_11[log](1/beta)
  R log_half_radius_sum{};  // ln((a_i + a_j) / 2): ln(1/xi) = log_half_radius_sum - ln h
};
using PairPrefactors = PairPrefactorsT<double>;

inline PairPrefactors pair_prefactors(double a_i, double a_j, const Settings& s) {
  using F = ResistanceFunctionCoefficients;
  constexpr double pi = 3.14159265358979323846;
  const double beta = a_j / a_i;
  const double inverse_beta = a_i / a_j;
  const double eta = s.viscosity;
  PairPrefactors p;
  p.half_radius_sum = 0.5 * (a_i + a_j);
  p.xa_inverse_gap = 6 * pi * eta * a_i * F::xa_inverse_gap(beta) * p.half_radius_sum;
  p.xa_log = 6 * pi * eta * a_i * F::xa_log(beta);
  p.ya_log = 6 * pi * eta * a_i * F::ya_log(beta);
  p.yb_i_log = 4 * pi * eta * a_i * a_i * F::yb_log(beta);
  p.yb_j_log = 4 * pi * eta * a_j * a_j * F::yb_log(inverse_beta);
  p.yc11_log = 8 * pi * eta * a_i * a_i * a_i * F::yc11_log(beta);
  p.yc12_log = pi * eta * F::cube(a_i + a_j) * F::yc12_log(beta);
  p.yc22_log = 8 * pi * eta * a_j * a_j * a_j * F::yc11_log(inverse_beta);
  p.log_half_radius_sum = std::log(p.half_radius_sum);
  return p;
}

// Resistance of a pair with prefactors p at surface gap h. Zero for h >= h_cut; for
// h < h_min (overlapping pairs included) the value at h_min. One division and one log.
// ln(1/xi) is ln((a_i + a_j) / 2) - ln h, not ln((a_i + a_j) / (2h)): the log then waits
// for h only, not for 1/h and a product (the pair loop's longest dependency chain).
//
// close_pair_resistance: a pair closer than h_cut (not checked: see resistance_at_gap). keep(v)
// gives v, or for vector lanes v with some lanes set to zero (pairs out of reach): it is
// applied to 1/h and ln(1/xi), so every resistance of such a lane is zero.
template <class R, class Keep>
RHEO_LUBRICATION_INLINE PairResistanceT<R> close_pair_resistance(const PairPrefactorsT<R>& p, R gap,
                                                                 const Settings& s, Keep keep) {
  PairResistanceT<R> r;
  const R h = larger(gap, s.h_min);
  const R inverse_h = keep(1.0 / h);
  r.x_a = p.xa_inverse_gap * inverse_h;
  if (!s.log_terms) return r;
  const R log_xi = keep(p.log_half_radius_sum - log_positive(h));  // ln(1/xi)
  r.x_a = mul_add(p.xa_log, log_xi, r.x_a);
  r.y_a = p.ya_log * log_xi;
  r.y_b_i = p.yb_i_log * log_xi;
  r.y_b_j = p.yb_j_log * log_xi;
  r.y_c_11 = p.yc11_log * log_xi;
  r.y_c_12 = p.yc12_log * log_xi;
  r.y_c_22 = p.yc22_log * log_xi;
  return r;
}
template <class R>
RHEO_LUBRICATION_INLINE PairResistanceT<R> close_pair_resistance(const PairPrefactorsT<R>& p, R gap,
                                                                 const Settings& s) {
  return close_pair_resistance(p, gap, s, [](R v) { return v; });
}

RHEO_LUBRICATION_INLINE PairResistance resistance_at_gap(const PairPrefactors& p, double gap,
                                                         const Settings& s) {
  if (!(gap < s.h_cut)) return {};
  return close_pair_resistance(p, gap, s);
}

// Resistance of a pair with radii a_i, a_j and surface gap h (the same numbers as
// resistance_at_gap(pair_prefactors(a_i, a_j, s), h, s), which is what it does).
inline PairResistance pair_resistance(double a_i, double a_j, double gap, const Settings& s) {
  return resistance_at_gap(pair_prefactors(a_i, a_j, s), gap, s);
}

// Motion of the pair: velocity of j relative to i, and the two angular velocities.
template <class R> struct PairMotionT {
  Vec3T<R> relative_velocity;  // u_j - u_i
  Vec3T<R> omega_i;
  Vec3T<R> omega_j;
};
using PairMotion = PairMotionT<double>;

// Force on i (the force on j is its negative) and the torques on i and j.
template <class R> struct PairLoadsT {
  Vec3T<R> force_i;
  Vec3T<R> torque_i;
  Vec3T<R> torque_j;
};
using PairLoads = PairLoadsT<double>;

// a.b and a x b with each product fused into the sum that follows it (one rounding).
template <class R> RHEO_LUBRICATION_INLINE R dot_fused(Vec3T<R> a, Vec3T<R> b) {
  return mul_add(a.z, b.z, mul_add(a.y, b.y, a.x * b.x));
}
template <class R> RHEO_LUBRICATION_INLINE Vec3T<R> cross_fused(Vec3T<R> a, Vec3T<R> b) {
  return {mul_sub(a.y, b.z, a.z * b.y), mul_sub(a.z, b.x, a.x * b.z), mul_sub(a.x, b.y, a.y * b.x)};
}
// One torque of pair_loads: Y_B (du x n) - (c_i w_i + c_j w_j) + t_n n, t_n = c_i w_i.n + c_j w_j.n.
template <class R>
RHEO_LUBRICATION_INLINE Vec3T<R> pair_torque(R y_b, Vec3T<R> du_x_n, R c_i, R c_j, R t_n, Vec3T<R> wi,
                                             Vec3T<R> wj, Vec3T<R> n) {
  return {mul_add(t_n, n.x, mul_sub(y_b, du_x_n.x, mul_add(c_j, wj.x, c_i * wi.x))),
          mul_add(t_n, n.y, mul_sub(y_b, du_x_n.y, mul_add(c_j, wj.y, c_i * wi.y))),
          mul_add(t_n, n.z, mul_sub(y_b, du_x_n.z, mul_add(c_j, wj.z, c_i * wi.z)))};
}

// Loads of a pair with unit vector n from i to j. Exactly antisymmetric in force, and
// unchanged when i and j are swapped (with n -> -n), by construction of the coefficients:
//   F_i = X_A (du.n) n + Y_A (du - (du.n) n) + Y_B,i (w_i x n) + Y_B,j (w_j x n)
//   T_i = Y_B,i (du x n) - Y_C,11 w_i_perp - Y_C,12 w_j_perp
//   T_j = Y_B,j (du x n) - Y_C,12 w_i_perp - Y_C,22 w_j_perp,   w_perp = w - (w.n) n,
// evaluated in the equivalent form F_i = Y_A du + (X_A - Y_A)(du.n) n + (Y_B,i w_i +
// Y_B,j w_j) x n, T = Y_B (du x n) - (c_i w_i + c_j w_j) + (c_i w_i.n + c_j w_j.n) n
// (fewer operations in the pair style's inner loop; equal up to round-off), products fused
// into the sums that follow them.
template <class R>
RHEO_LUBRICATION_INLINE PairLoadsT<R> pair_loads(const PairResistanceT<R>& r, Vec3T<R> n,
                                                 const PairMotionT<R>& m) {
  const Vec3T<R> du = m.relative_velocity;
  const Vec3T<R> wi = m.omega_i;
  const Vec3T<R> wj = m.omega_j;
  const R du_n = dot_fused(du, n);
  const R wi_n = dot_fused(wi, n);
  const R wj_n = dot_fused(wj, n);
  const R normal = (r.x_a - r.y_a) * du_n;
  const Vec3T<R> w{mul_add(r.y_b_j, wj.x, r.y_b_i * wi.x), mul_add(r.y_b_j, wj.y, r.y_b_i * wi.y),
                   mul_add(r.y_b_j, wj.z, r.y_b_i * wi.z)};
  const Vec3T<R> w_n = cross_fused(w, n);
  PairLoadsT<R> loads;
  loads.force_i = {mul_add(r.y_a, du.x, mul_add(normal, n.x, w_n.x)),
                   mul_add(r.y_a, du.y, mul_add(normal, n.y, w_n.y)),
                   mul_add(r.y_a, du.z, mul_add(normal, n.z, w_n.z))};
  const Vec3T<R> c = cross_fused(du, n);
  const R ti_n = mul_add(r.y_c_12, wj_n, r.y_c_11 * wi_n);
  const R tj_n = mul_add(r.y_c_22, wj_n, r.y_c_12 * wi_n);
  loads.torque_i = pair_torque(r.y_b_i, c, r.y_c_11, r.y_c_12, ti_n, wi, wj, n);
  loads.torque_j = pair_torque(r.y_b_j, c, r.y_c_12, r.y_c_22, tj_n, wi, wj, n);
  return loads;
}

// One-body Stokes drag against the imposed flow: F = -6 pi eta a (u - u_inf),
// T = -8 pi eta a^3 (omega - omega_inf).
template <class R> struct DragLoadsT {
  Vec3T<R> force;
  Vec3T<R> torque;
};
using DragLoads = DragLoadsT<double>;

// The two coefficients, -6 pi eta a and -8 pi eta a^3 (the pair style's vector drag
// loops apply them to whole rows of atoms).
template <class R> struct DragCoefficientsT {
  R translation;
  R rotation;
};
template <class R>
RHEO_LUBRICATION_INLINE DragCoefficientsT<R> stokes_drag_coefficients(R a, double viscosity) {
  constexpr double pi = 3.14159265358979323846;
  return {-(6 * pi * viscosity * a), -(8 * pi * viscosity * a * a * a)};
}

template <class R>
RHEO_LUBRICATION_INLINE DragLoadsT<R> stokes_drag(R a, double viscosity, Vec3T<R> velocity_minus_flow,
                                                  Vec3T<R> omega_minus_flow) {
  const DragCoefficientsT<R> c = stokes_drag_coefficients(a, viscosity);
  return {c.translation * velocity_minus_flow, c.rotation * omega_minus_flow};
}

// Magnitude of the single-sphere stresslet S = (20/3) pi eta a^3 E_inf; summed over the
// particles it is the Einstein viscosity 2.5 phi eta.
inline double stresslet_coefficient(double a, double viscosity) {
  constexpr double pi = 3.14159265358979323846;
  return 20.0 / 3.0 * pi * viscosity * a * a * a;
}

}  // namespace rheo::lubrication
