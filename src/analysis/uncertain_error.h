#pragma once
// The error bar of a run flagged error_uncertain (its autocorrelation time is not resolved,
// so its stated error is a lower bound) made usable: the factor it is multiplied by before
// it enters a point's error and the fits (docs/analysis.md, "Inflating an uncertain error").
#include <cstddef>

#include "analysis/rheology_quantities.h"

namespace rheo::analysis {

// t_nu(Phi(1)) / sqrt(1 - (2W + 1)/n) with W = floor(n/4), the last lag the unconverged
// window summed, and nu = max(n_effective - 1, 1). The square root undoes the first-order
// bias of the mean-subtracted autocovariances summed over 2W + 1 lags; the Student-t
// quantile widens a 1-sigma interval whose error comes from ~n_effective samples. Unknown
// inputs (n_retained < 4, non-finite n_effective) take the conservative ends (sqrt 2, nu = 1).
double uncertain_error_factor(std::size_t n_retained, double n_effective);

// Every standard error times factor; means unchanged.
RheologyQuantities with_errors_scaled(const RheologyQuantities& quantities, double factor);

}  // namespace rheo::analysis
