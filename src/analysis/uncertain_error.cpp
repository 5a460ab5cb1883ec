#include "analysis/uncertain_error.h"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>

namespace rheo::analysis {

double uncertain_error_factor(std::size_t n_retained, double n_effective) {
  // A window of a quarter of the record misses (2W + 1) Var(mean) of the variance: half.
  double kept = 0.5;
  if (n_retained >= 4) {
    const double n = static_cast<double>(n_retained);
    const double w = std::floor(n / 4);
    kept = std::clamp(1 - (2 * w + 1) / n, 0.25, 1.0);
  }
  const double nu = std::isfinite(n_effective) ? std::max(n_effective - 1, 1.0) : 1.0;
  constexpr double kOneSigma = 0.8413447460685429;  // Phi(1): the Gaussian 68 % interval
  return gsl_cdf_tdist_Pinv(kOneSigma, nu) / std::sqrt(kept);
}

RheologyQuantities with_errors_scaled(const RheologyQuantities& quantities, double factor) {
  RheologyQuantities q = quantities;
  for (auto m : kRheologyQuantityMembers) (q.*m).std_error *= factor;
  return q;
}

}  // namespace rheo::analysis
