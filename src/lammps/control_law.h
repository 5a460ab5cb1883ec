#pragma once
// The laws of fix rheo/control (docs/control.md): pure functions of the measured stress,
// no LAMMPS types, so that tests/test_control_law.cpp checks them on their own.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace rheo::control {

// Largest change of ln(shear rate) in one update: the rate changes by at most 5 % per
// update, so one noisy stress reading cannot kick the flow far from its state.
inline constexpr double kMaxLogRateStep = 0.05;
// Smallest volume fraction the pressure law dilates to: below it the suspension is dilute
// and the particle pressure no longer sets the volume.
inline constexpr double kMinVolumeFraction = 0.05;
// A rate pinned at its cap for this many time constants cannot reach the target stress.
inline constexpr double kCapTimeConstants = 10.0;

enum Status { kRunning = 0, kArrested = 1, kUnreachable = 2, kPhiOutOfBounds = 3 };

struct StressTarget {
  double stress;          // target sigma_xy (> 0)
  double time_constant;   // T (time units)
  double max_rate;        // cap on the shear rate
  double arrest_rate;     // below this rate the packing is arrested
};

struct StressState {
  double rate;            // shear rate gamma_dot (> 0)
  double time_at_cap = 0; // time the rate has sat at max_rate without a break
  Status status = kRunning;
};

// One update of the stress law after an interval dt_c with measured stress sigma (=
// -P_xy): ln(rate) += clamp((dt_c / T)(1 - sigma / S), -c, c), then rate <= max_rate.
// Linearised for a Newtonian response sigma = eta rate, the error of ln(rate) decays by
// (1 - dt_c / T) per update: as exp(-t / T).
inline StressState update_stress(const StressTarget& target, StressState state, double sigma,
                                 double dt_c) {
  const double step = std::clamp(dt_c / target.time_constant * (1.0 - sigma / target.stress),
                                 -kMaxLogRateStep, kMaxLogRateStep);
  state.rate = std::exp(std::log(state.rate) + step);
  if (state.rate >= target.max_rate) {
    state.rate = target.max_rate;
    state.time_at_cap += dt_c;
  } else {
    state.time_at_cap = 0;
  }
  if (state.status == kRunning) {
    if (state.rate < target.arrest_rate) state.status = kArrested;
    // (Half an update of slack: a sum of updates dt_c may round below 10 T.)
    else if (state.time_at_cap > 0 &&
             state.time_at_cap >= kCapTimeConstants * target.time_constant - 0.5 * dt_c)
      state.status = kUnreachable;
  }
  return state;
}

struct PressureTarget {
  double pressure;        // target P_yy (> 0)
  double time_constant;   // T (time units)
  double max_strain_rate; // largest |d ln(L_y) / dt|
  double max_phi;         // refuse to compress above this volume fraction
};

// Strain rate of the y extent for a measured P_yy: dilate (> 0) when the particle
// pressure is above the target, compress when below; |rate| <= max_strain_rate.
inline double pressure_strain_rate(const PressureTarget& target, double p_yy) {
  return std::clamp((p_yy / target.pressure - 1.0) / target.time_constant,
                    -target.max_strain_rate, target.max_strain_rate);
}

// The volume fraction after an interval dt_c at strain rate eps_yy of the y extent (the
// x and z extents fixed): phi exp(-eps_yy dt_c).
inline double volume_fraction_after(double phi, double eps_yy, double dt_c) {
  return phi * std::exp(-eps_yy * dt_c);
}

// True when straining at eps_yy for dt_c would compress above max_phi or dilate below
// kMinVolumeFraction (straining back towards the bounds is allowed).
inline bool refuses_strain(const PressureTarget& target, double phi, double eps_yy,
                           double dt_c) {
  const double next = volume_fraction_after(phi, eps_yy, dt_c);
  return (eps_yy < 0 && next > target.max_phi) || (eps_yy > 0 && next < kMinVolumeFraction);
}

// expm1(x) / x, 1 at x = 0: the tilt grows by rate L_y0 tau expm1_ratio(eps tau) while
// L_y = L_y0 exp(eps tau).
inline double expm1_ratio(double x) {
  return x == 0.0 ? 1.0 : std::expm1(x) / x;
}

// volume_fraction PHI: the largest target (a face-centred crystal packs 0.7405; a random
// packing jams near 0.64).
inline constexpr double kMaxTargetVolumeFraction = 0.74;
// A run that starts with phi0 / PHI within this of 1 is at the target already: the last
// run's end reaches PHI to rounding (~1e-15), and its box then stays.
inline constexpr double kVolumeFractionReached = 1e-12;

// The strain rate of each box extent, d ln L / dt, that takes the volume fraction from
// phi0 to phi over a time `duration` by an isotropic strain: ln(phi0 / phi) / (3 duration);
// 0 when duration <= 0 or phi0 is phi already (kVolumeFractionReached).
inline double volume_strain_rate(double phi0, double phi, double duration) {
  if (!(duration > 0) || std::abs(phi0 / phi - 1.0) <= kVolumeFractionReached) return 0.0;
  return std::log(phi0 / phi) / (3.0 * duration);
}

// The tilt after a time tau of shear at `rate` while every extent grows as exp(eps tau):
// d(xy)/dt = eps xy + rate L_y with L_y = ly0 exp(eps tau) gives exp(eps tau) (xy0 +
// rate ly0 tau), so xy / L_y grows at `rate` exactly.
inline double dilated_tilt(double xy0, double ly0, double rate, double eps, double tau) {
  return std::exp(eps * tau) * (xy0 + rate * ly0 * tau);
}

// A step program (`steps n f_1 g_1 ... f_n g_n`): segment k holds factor[k] times the base
// target (rate or stress) until the path strain (the integral of |rate| dt) within it
// reaches strain[k] (> 0); the last segment's target stays.
struct StepProgram {
  std::vector<double> factor;
  std::vector<double> strain;
};

struct StepPosition {
  int segment = 0;        // index into the program (0-based)
  double path = 0;        // path strain within the segment
};

// Adds a step's path strain dpath (>= 0). At the first step at which the segment's path
// strain reaches its g_k the next segment starts, with path 0: the switch comes at most
// one step's strain after g_k, and that overshoot stays with the finished segment.
// Returns true on a switch.
inline bool advance(const StepProgram& program, StepPosition& position, double dpath) {
  position.path += dpath;
  const auto segment = static_cast<std::size_t>(position.segment);
  if (program.factor.empty() || segment >= program.factor.size() - 1 ||
      position.path < program.strain[segment])
    return false;
  position.segment++;
  position.path = 0;
  return true;
}

}  // namespace rheo::control
