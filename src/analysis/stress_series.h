#pragma once
// The stress time series of one shear run, as LAMMPS printed it (pressure tensor of
// `compute pressure NULL pair`, i.e. minus the particle stress).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rheo {

struct StressSample {
  std::int64_t step = 0;
  double time = 0;                  // LAMMPS time since the start of the shear run
  std::array<double, 6> pressure{}; // P_xx, P_yy, P_zz, P_xy, P_xz, P_yz
  // Outputs of fix rheo/control (docs/spec.md, "Control"); NaN in a run without it (the
  // imposed rate at fixed volume: strain = rate x time, phi constant).
  double strain = NAN;           // shear strain accumulated by the fix, f_<fix>[5]
  double shear_rate = NAN;       // the shear rate at this step, f_<fix>[1]
  double volume_fraction = NAN;  // particle volume / box volume, f_<fix>[3]
};

struct StressSeries {
  std::vector<StressSample> samples;
};

// The shear strain of a sample: the strain fix rheo/control accumulated when the run has it
// (the rate varies under stress control), else shear_rate x time (a constant imposed rate).
inline double sample_strain(const StressSample& sample, double shear_rate) {
  return std::isfinite(sample.strain) ? sample.strain : shear_rate * sample.time;
}

}  // namespace rheo
