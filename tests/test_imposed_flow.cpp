// Unit tests of the imposed flow of a deforming periodic box (src/lammps/imposed_flow.h)
// and of the one-body drag against it: a sphere carried by u_inf feels no drag at any
// position, including its periodic images in a tilted box (whose velocities fix deform
// remap v shifts by the box-vector rate), and the rotational drag acts against
// omega_inf = -gammadot/2 z for xy shear.
#include <gtest/gtest.h>

#include <cmath>

#include "lammps/imposed_flow.h"
#include "lammps/lubrication_resistance.h"

namespace {
using namespace rheo::lubrication;
constexpr double kPi = 3.14159265358979323846;

// A triclinic box in LAMMPS's Voigt order (xx, yy, zz, yz, xz, xy) and its inverse.
struct Box {
  double h[6], h_inv[6], h_rate[6] = {}, h_ratelo[3] = {}, boxlo[3];
};
Box tilted_box(double lx, double ly, double lz, double xy, double xz, double yz) {
  Box b{};
  const double h[6] = {lx, ly, lz, yz, xz, xy};
  for (int k = 0; k < 6; k++) b.h[k] = h[k];
  // Inverse of the upper triangular H, as LAMMPS's Domain::set_global_box computes it.
  b.h_inv[0] = 1 / h[0];
  b.h_inv[1] = 1 / h[1];
  b.h_inv[2] = 1 / h[2];
  b.h_inv[3] = -h[3] / (h[1] * h[2]);
  b.h_inv[4] = (h[3] * h[5] - h[1] * h[4]) / (h[0] * h[1] * h[2]);
  b.h_inv[5] = -h[5] / (h[0] * h[1]);
  b.boxlo[0] = -2.0;
  b.boxlo[1] = 1.0;
  b.boxlo[2] = 0.5;
  return b;
}
ImposedFlow flow_of(const Box& b) {
  return ImposedFlow::from_box(b.h_inv, b.h_rate, b.h_ratelo, b.boxlo);
}
// Box vector k (columns of H) and its rate.
Vec3 box_vector(const double h[6], int k) {
  if (k == 0) return {h[0], 0, 0};
  if (k == 1) return {h[5], h[1], 0};
  return {h[4], h[3], h[2]};
}

TEST(ImposedFlow, SimpleShearInTiltedBox) {
  const double rate = 1e-3;
  Box b = tilted_box(10, 12, 9, 3.0, 0, 0);
  b.h_rate[5] = rate * b.h[1];    // fix deform xy erate: d(xy)/dt = gammadot * ly
  const ImposedFlow flow = flow_of(b);
  for (Vec3 x : {Vec3{0, 1, 0}, Vec3{4.2, 7.5, 3.3}, Vec3{-1.0, 12.9, 8.0}}) {
    const Vec3 u = flow.velocity_at(x);
    EXPECT_NEAR(u.x, rate * (x.y - b.boxlo[1]), 1e-16);
    EXPECT_EQ(u.y, 0);
    EXPECT_EQ(u.z, 0);
  }
  const Vec3 w = flow.angular_velocity();
  EXPECT_EQ(w.x, 0);
  EXPECT_EQ(w.y, 0);
  EXPECT_NEAR(w.z, -rate / 2, 1e-18);
  double e[6];
  flow.strain_rate(e);
  EXPECT_NEAR(e[3], rate / 2, 1e-18);
  EXPECT_EQ(e[0], 0);
  EXPECT_EQ(e[4], 0);
  EXPECT_EQ(e[5], 0);
}

TEST(ImposedFlow, GradientIsHdotHinverseForGeneralTriclinicBox) {
  // u(x_lo + H e_k) - u(x_lo) must be the rate of box vector k, for any deformation.
  Box b = tilted_box(10, 12, 9, 3.0, -1.5, 2.0);
  const double rates[6] = {0.01, -0.02, 0.005, 0.003, -0.004, 0.012};
  for (int k = 0; k < 6; k++) b.h_rate[k] = rates[k];
  b.h_ratelo[0] = -0.005;
  b.h_ratelo[1] = 0.01;
  b.h_ratelo[2] = -0.0025;
  const ImposedFlow flow = flow_of(b);
  const Vec3 lo{b.boxlo[0], b.boxlo[1], b.boxlo[2]};
  const Vec3 u_lo = flow.velocity_at(lo);
  EXPECT_NEAR(u_lo.x, b.h_ratelo[0], 1e-17);
  EXPECT_NEAR(u_lo.y, b.h_ratelo[1], 1e-17);
  for (int k = 0; k < 3; k++) {
    const Vec3 du = flow.velocity_at(lo + box_vector(b.h, k)) - u_lo;
    const Vec3 want = box_vector(b.h_rate, k);
    EXPECT_NEAR(du.x, want.x, 1e-15);
    EXPECT_NEAR(du.y, want.y, 1e-15);
    EXPECT_NEAR(du.z, want.z, 1e-15);
  }
}

TEST(ImposedFlow, SphereCarriedByFlowFeelsNoDragAcrossTiltedPeriodicBoundary) {
  // A sphere moving with u_inf at x, and its image across the y boundary of a tilted,
  // shearing box: fix deform remap v gives the image the velocity u + Hdot e_y (that is
  // what LAMMPS adds when an atom crosses, and what ghosts carry). Both see zero drag.
  const double rate = 1e-3, eta = 0.1, a = 1.4;
  Box b = tilted_box(14.6381, 14.6381, 14.6381, 4.0, 0, 0);
  b.h_rate[5] = rate * b.h[1];
  const ImposedFlow flow = flow_of(b);
  const Vec3 remap_v = box_vector(b.h_rate, 1);
  const Vec3 omega_inf = flow.angular_velocity();
  for (Vec3 x : {Vec3{1.0, 14.5, 3.0}, Vec3{13.9, 1.2, 7.7}, Vec3{5.0, 8.0, 0.1}}) {
    const Vec3 u = flow.velocity_at(x);
    for (int image : {-1, 1}) {
      const Vec3 x_image = x + static_cast<double>(image) * box_vector(b.h, 1);
      const Vec3 u_image = u + static_cast<double>(image) * remap_v;
      const DragLoads d =
          stokes_drag(a, eta, u_image - flow.velocity_at(x_image), omega_inf - omega_inf);
      EXPECT_NEAR(norm(d.force), 0, 1e-15) << "image " << image;
      EXPECT_EQ(norm(d.torque), 0);
    }
    // Across the x boundary (and z) the flow is the same: no remap needed.
    const Vec3 dx = flow.velocity_at(x + box_vector(b.h, 0)) - u;
    EXPECT_EQ(norm(dx), 0);
    // Moving otherwise: -6 pi eta a (u - u_inf).
    const Vec3 slip{0.01, -0.02, 0.005};
    const DragLoads d = stokes_drag(a, eta, (u + slip) - flow.velocity_at(x), {});
    EXPECT_NEAR(d.force.x, -6 * kPi * eta * a * slip.x, 1e-15);
    EXPECT_NEAR(d.force.y, -6 * kPi * eta * a * slip.y, 1e-15);
    EXPECT_NEAR(d.force.z, -6 * kPi * eta * a * slip.z, 1e-15);
  }
}

TEST(ImposedFlow, RotationalDragAgainstHalfShearRate) {
  // A non-rotating sphere in xy shear is driven towards omega_inf = -gammadot/2 z:
  // T = -8 pi eta a^3 (0 - omega_inf) = -4 pi eta a^3 gammadot z.
  const double rate = 2e-3, eta = 0.1, a = 1.0;
  Box b = tilted_box(10, 10, 10, -2.0, 0, 0);
  b.h_rate[5] = rate * b.h[1];
  const ImposedFlow flow = flow_of(b);
  const DragLoads d = stokes_drag(a, eta, {}, Vec3{} - flow.angular_velocity());
  EXPECT_NEAR(d.torque.z, -4 * kPi * eta * a * a * a * rate, 1e-17);
  EXPECT_EQ(d.torque.x, 0);
  EXPECT_EQ(d.torque.y, 0);
  // Rotating with omega_inf: no torque.
  const DragLoads still = stokes_drag(a, eta, {}, flow.angular_velocity() - flow.angular_velocity());
  EXPECT_EQ(norm(still.torque), 0);
}

TEST(ImposedFlow, StillBoxIsZero) {
  const Box b = tilted_box(10, 10, 10, 1.0, 0, 0);
  EXPECT_TRUE(flow_of(b).is_zero());
}

}  // namespace
