#include "spec/auto_timestep.h"

#include <algorithm>
#include <cmath>

namespace rheo {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Fractions of the two time scales that one step may take (provisional, see header).
constexpr double kLubricationFraction = 0.05;
constexpr double kContactFraction = 1.0 / 50.0;

double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * kPi * radius * radius * radius;
}

double floor_to_significant_digits(double x, int digits) {
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - (digits - 1));
  return std::floor(x / scale * (1 + 1e-12)) * scale;  // 1e-12: keep exact inputs exact
}

}  // namespace

double squeeze_resistance(double radius_i, double radius_j, double viscosity, double gap) {
  const double beta = radius_j / radius_i;
  const double cube = std::pow(1 + beta, 3);
  const double inverse_gap_term = 2 * beta * beta / cube;
  const double log_term = beta * (1 + 7 * beta + beta * beta) / (5 * cube);
  const double inverse_xi = (radius_i + radius_j) / (2 * gap);  // 1 / xi
  return 6 * kPi * viscosity * radius_i *
         (inverse_gap_term * inverse_xi + log_term * std::log(inverse_xi));
}

double contact_time(double reduced_mass, double k_n) {
  return kPi * std::sqrt(reduced_mass / k_n);
}

double auto_timestep(const TimestepScales& scales) {
  const double radii[2] = {scales.radius_small, scales.radius_large};
  double dt = INFINITY;
  for (int i = 0; i < 2; ++i) {
    for (int j = i; j < 2; ++j) {
      const double m_i = sphere_mass(radii[i], scales.density);
      const double m_j = sphere_mass(radii[j], scales.density);
      const double reduced_mass = m_i * m_j / (m_i + m_j);
      const double resistance =
          squeeze_resistance(radii[i], radii[j], scales.fluid_viscosity, scales.h_min);
      dt = std::min(dt, kLubricationFraction * reduced_mass / resistance);
      dt = std::min(dt, kContactFraction * contact_time(reduced_mass, scales.k_n));
    }
  }
  return floor_to_significant_digits(dt, 3);
}

}  // namespace rheo
