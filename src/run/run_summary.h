#pragma once
// From a finished shear run's stress series to the averages stored for its point: the
// steady-state analysis of src/analysis, its quality flags, and a JSON record of every
// quantity with its standard error.
#include "run/stress_series.h"
#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"
#include "store/results_store.h"

namespace rheo {

PointResult summarise_run(const StressSeries& series, const DimensionlessPoint& point,
                          const LammpsSettings& settings);

}  // namespace rheo
