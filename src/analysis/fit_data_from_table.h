#pragma once
// FitData from flow-curve rows, index-aligned with the rows (so FitResult::used and
// ::excluded index the table). Flagged rows are left out with their flags as the reason,
// unless include_flagged; error_uncertain alone does not leave a row out (its error is
// already inflated).
#include <vector>

#include "analysis/flow_curve_table.h"
#include "analysis/viscosity_fits.h"

namespace rheo::analysis {

FitData viscosity_fit_data(const std::vector<FlowCurveRow>& rows, bool include_flagged = false);
FitData volume_fraction_fit_data(const std::vector<FlowCurveRow>& rows,  // x = phi, y = J
                                 bool include_flagged = false);
FitData friction_fit_data(const std::vector<FlowCurveRow>& rows,  // x = J, y = mu_m,
                          bool include_flagged = false);                 // x_sigma = J error

}  // namespace rheo::analysis
