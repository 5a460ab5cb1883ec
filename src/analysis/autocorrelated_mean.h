#pragma once
// Mean of a correlated, stationary series and its honest standard error, from the
// integrated autocorrelation time with Sokal's self-consistent window.
#include <cstddef>
#include <vector>

namespace rheo::analysis {

struct MeanWithError {
  double mean = 0;
  double std_error = 0;
};

struct AutocorrelatedMean {
  double mean = 0;
  double std_error = 0;                 // sqrt(variance * g / n)
  double variance = 0;                  // C(0), biased (1/n) sample variance
  double statistical_inefficiency = 1;  // g = 1 + 2 sum_{t=1}^{W} rho(t) = 2 tau_int
  double n_effective = 0;               // n / g
  std::size_t n = 0;
  std::size_t window = 0;               // W, the last lag summed
  bool window_converged = true;         // false: no W <= n/4 satisfied W >= c tau_int(W)

  MeanWithError value() const { return {mean, std_error}; }
};

// Autocovariance C(t) = (1/n) sum_i (y_i - m)(y_{i+t} - m) for t = 0 .. max_lag, via FFT.
std::vector<double> autocovariance(const double* y, std::size_t n, std::size_t max_lag);

// window_factor is Sokal's c: the smallest W with W >= c tau_int(W) is used. The series
// must be finite; n = 0 gives NaNs, n = 1 gives an infinite error.
AutocorrelatedMean autocorrelated_mean(const double* y, std::size_t n,
                                       double window_factor = 5.0);
inline AutocorrelatedMean autocorrelated_mean(const std::vector<double>& y,
                                              double window_factor = 5.0) {
  return autocorrelated_mean(y.data(), y.size(), window_factor);
}

}  // namespace rheo::analysis
