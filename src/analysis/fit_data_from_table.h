#pragma once
// FitData from flow-curve rows, index-aligned with the rows (so FitResult::used and
// ::excluded index the table). Flagged rows are left out with their flags as the reason,
// unless include_flagged; error_uncertain alone does not leave a row out (its error is
// already inflated).
#include <vector>

#include "analysis/flow_curve_table.h"
#include "analysis/viscosity_fits.h"

namespace rheo::analysis {

// The normal stress J and mu are built on in the Boyer fits: the mean particle pressure
// P (J, mu_m; the seed's convention) or P_yy (J_yy, mu_yy), the stress a pressure-imposed
// rheometer holds (flow-curve --normal-stress, docs/analysis.md "Controlled runs").
enum class NormalStress { kMean, kYY };

FitData viscosity_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged = false);
FitData volume_fraction_fit_data(const std::vector<FlowCurveRow>& rows,  // x = phi, y = J
                                 bool include_flagged = false,           //   (or J_yy)
                                 NormalStress normal = NormalStress::kMean);
FitData friction_fit_data(const std::vector<FlowCurveRow>& rows,  // x = J, y = mu_m,
                          bool include_flagged = false,           // x_sigma = J error
                          NormalStress normal = NormalStress::kMean);  // (or J_yy, mu_yy)
// Pressure-imposed rows: x = the imposed J (row.target), y = the measured phi
// (quantities.volume_fraction), sigma = its error.
FitData phi_of_j_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged = false);

}  // namespace rheo::analysis
