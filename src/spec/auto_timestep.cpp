#include "spec/auto_timestep.h"

#include <algorithm>
#include <cmath>

namespace rheo {
namespace {

constexpr double kPi = 3.14159265358979323846;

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

double damped_contact_relaxation_time(double mass, double drag, double k) {
  const double discriminant = drag * drag - 4 * mass * k;
  if (!(drag > 0)) return INFINITY;
  if (discriminant <= 0) return 2 * mass / drag;
  return 2 * mass / (drag - std::sqrt(discriminant));
}

TimeScales time_scales(const TimestepScales& scales) {
  const double radii[2] = {scales.radius_small, scales.radius_large};
  TimeScales t{INFINITY, INFINITY, INFINITY, 0};
  for (int i = 0; i < 2; ++i) {
    const double m_i = sphere_mass(radii[i], scales.density);
    const double drag_i = 6 * kPi * scales.fluid_viscosity * radii[i];
    if (scales.fluid_viscosity > 0) t.drag = std::min(t.drag, m_i / drag_i);
    t.creation_relaxation =
        std::max(t.creation_relaxation, damped_contact_relaxation_time(m_i, drag_i, scales.k_n));
    for (int j = i; j < 2; ++j) {
      const double m_j = sphere_mass(radii[j], scales.density);
      const double reduced_mass = m_i * m_j / (m_i + m_j);
      const double resistance =
          squeeze_resistance(radii[i], radii[j], scales.fluid_viscosity, scales.h_min);
      if (resistance > 0) t.lubrication = std::min(t.lubrication, reduced_mass / resistance);
      t.contact = std::min(t.contact, contact_time(reduced_mass, scales.k_n));
    }
  }
  return t;
}

double auto_timestep(const TimestepScales& scales) {
  const TimeScales t = time_scales(scales);
  const double dt = std::min({kLubricationAccuracyFraction * t.lubrication,
                              kContactAccuracyFraction * t.contact,
                              kDragAccuracyFraction * t.drag});
  return floor_to_significant_digits(dt, 3);
}

double stability_limit_timestep(const TimestepScales& scales) {
  const TimeScales t = time_scales(scales);
  return std::min({kLubricationStabilityFraction * t.lubrication,
                   kContactStabilityFraction * t.contact, kDragStabilityFraction * t.drag});
}

}  // namespace rheo
