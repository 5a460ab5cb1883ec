#pragma once
// The measured stress and rate of a flow-curve row as stiffness numbers, the dimensionless
// axes of a stress-controlled flow curve (docs/analysis.md, "Controlled runs"):
// Sk_sigma = (sigma_xy / eta_f) sqrt(rho a^3 / k_n), the spec's stress_stiffness_number,
// and Sk = gdot sqrt(rho a^3 / k_n), its stiffness_number; eta_r = Sk_sigma / Sk.
#include "analysis/flow_curve_table.h"

namespace rheo::analysis {

// sqrt(k_n / (rho a^3)) in LAMMPS units: the tool fixes a = rho = 1, k_n = 1e4
// (spec/lammps_settings.h).
constexpr double kStiffnessRate = 100.0;

inline MeanWithError measured_stress_stiffness_number(const FlowCurveRow& row) {
  const double scale = row.eta_f * kStiffnessRate;
  return {row.quantities.shear_stress.mean / scale, row.quantities.shear_stress.std_error / scale};
}

inline MeanWithError measured_stiffness_number(const FlowCurveRow& row) {
  return {row.quantities.shear_rate.mean / kStiffnessRate,
          row.quantities.shear_rate.std_error / kStiffnessRate};
}

}  // namespace rheo::analysis
