#pragma once
// The affine flow imposed by a deforming periodic box: u_inf(x) = Gamma (x - x_lo) + u_lo,
// with Gamma = Hdot H^-1 the velocity gradient, E_inf = sym(Gamma) and
// omega_inf = (1/2) curl u_inf. Pure: built from the box matrices, no LAMMPS types.
#include "lammps/vec3.h"

namespace rheo::lubrication {

struct ImposedFlow {
  double gradient[3][3] = {};  // Gamma_ab = d u_a / d x_b
  Vec3 origin;                 // box lower corner
  Vec3 origin_velocity;        // velocity of the lower corner (LAMMPS h_ratelo)

  // Box in LAMMPS's Voigt order (xx, yy, zz, yz, xz, xy): the inverse of the (upper
  // triangular) box matrix H and its rate Hdot, plus the lower corner and its velocity.
  static ImposedFlow from_box(const double h_inv[6], const double h_rate[6],
                              const double h_ratelo[3], const double boxlo[3]) {
    ImposedFlow flow;
    flow.gradient[0][0] = h_rate[0] * h_inv[0];
    flow.gradient[0][1] = h_rate[0] * h_inv[5] + h_rate[5] * h_inv[1];
    flow.gradient[0][2] = h_rate[0] * h_inv[4] + h_rate[5] * h_inv[3] + h_rate[4] * h_inv[2];
    flow.gradient[1][1] = h_rate[1] * h_inv[1];
    flow.gradient[1][2] = h_rate[1] * h_inv[3] + h_rate[3] * h_inv[2];
    flow.gradient[2][2] = h_rate[2] * h_inv[2];
    flow.origin = {boxlo[0], boxlo[1], boxlo[2]};
    flow.origin_velocity = {h_ratelo[0], h_ratelo[1], h_ratelo[2]};
    return flow;
  }

  Vec3 velocity_at(Vec3 x) const {
    const Vec3 d = x - origin;
    return origin_velocity + Vec3{dot(row(0), d), dot(row(1), d), dot(row(2), d)};
  }

  Vec3 angular_velocity() const {
    const auto& g = gradient;
    return {0.5 * (g[2][1] - g[1][2]), 0.5 * (g[0][2] - g[2][0]), 0.5 * (g[1][0] - g[0][1])};
  }

  // Symmetric part of Gamma in LAMMPS's virial order (xx, yy, zz, xy, xz, yz).
  void strain_rate(double e[6]) const {
    const auto& g = gradient;
    e[0] = g[0][0];
    e[1] = g[1][1];
    e[2] = g[2][2];
    e[3] = 0.5 * (g[0][1] + g[1][0]);
    e[4] = 0.5 * (g[0][2] + g[2][0]);
    e[5] = 0.5 * (g[1][2] + g[2][1]);
  }

  bool is_zero() const {
    for (const auto& r : gradient)
      for (double v : r)
        if (v != 0) return false;
    return origin_velocity.x == 0 && origin_velocity.y == 0 && origin_velocity.z == 0;
  }

 private:
  Vec3 row(int a) const { return {gradient[a][0], gradient[a][1], gradient[a][2]}; }
};

}  // namespace rheo::lubrication
