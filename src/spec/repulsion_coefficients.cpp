#include "spec/repulsion_coefficients.h"

#include <charconv>
#include <stdexcept>

namespace rheo {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The shortest text that reads back as x. std::to_chars, not fmt: this file has no
// dependencies, so that the LAMMPS scene test (which sees LAMMPS's own fmt, not rheo_core's)
// can compile it in (tests/lammps/test_repulsion_scene.cpp).
std::string shortest(double x) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof(buf), x).ptr;
  return std::string(buf, end);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

double pair_amplitude(const RepulsionInput& in, double a_i, double a_j) {
  if (in.scaling == RepulsionRadiusScaling::same_amplitude) return in.f0;
  return in.f0 * 2 * a_i * a_j / ((a_i + a_j) * in.radius_small);
}

RepulsionPairCoeff pair_coeff(const RepulsionInput& in, int type_i, int type_j) {
  const double a_i = type_i == 1 ? in.radius_large : in.radius_small;
  const double a_j = type_j == 1 ? in.radius_large : in.radius_small;
  return {type_i, type_j, pair_amplitude(in, a_i, a_j),
          a_i + a_j + in.cutoff_decay_lengths * in.debye_length};
}

}  // namespace

RepulsionCoefficients repulsion_coefficients(const RepulsionInput& in) {
  // Written so that NaN fails too.
  require(in.f0 >= 0, "F_0 = " + shortest(in.f0) + " must be >= 0");
  require(in.debye_length > 0, "lambda = " + shortest(in.debye_length) + " must be > 0");
  require(in.cutoff_decay_lengths > 0, "cutoff_decay_lengths = " +
                                           shortest(in.cutoff_decay_lengths) + " must be > 0");
  require(in.radius_small > 0 && in.radius_small <= in.radius_large,
          "radii " + shortest(in.radius_small) + ", " + shortest(in.radius_large) +
              " must satisfy 0 < small <= large");
  RepulsionCoefficients c;
  c.kappa = 1 / in.debye_length;
  c.pairs = {pair_coeff(in, 1, 1), pair_coeff(in, 1, 2), pair_coeff(in, 2, 2)};
  c.global_cutoff = c.pairs[0].cutoff;
  return c;
}

double repulsion_stress_scale(double f0, double radius_small) {
  return f0 / (6 * kPi * radius_small * radius_small);
}

std::string repulsion_pair_style_args(const RepulsionCoefficients& c) {
  return "yukawa/colloid " + shortest(c.kappa) + " " + shortest(c.global_cutoff);
}

std::string repulsion_pair_coeff_lines(const RepulsionCoefficients& c) {
  std::string lines;
  for (const auto& p : c.pairs)
    lines += "pair_coeff " + std::to_string(p.type_i) + " " + std::to_string(p.type_j) +
             " yukawa/colloid " + shortest(p.amplitude) + " " + shortest(p.cutoff) + "\n";
  return lines;
}

}  // namespace rheo
