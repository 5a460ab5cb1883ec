#pragma once
// The stress time series of one shear run, as LAMMPS printed it (pressure tensor of
// `compute pressure NULL pair`, i.e. minus the particle stress).
#include <array>
#include <cstdint>
#include <vector>

namespace rheo {

struct StressSample {
  std::int64_t step = 0;
  double time = 0;                  // LAMMPS time since the start of the shear run
  std::array<double, 6> pressure{}; // P_xx, P_yy, P_zz, P_xy, P_xz, P_yz
};

struct StressSeries {
  std::vector<StressSample> samples;
};

}  // namespace rheo
