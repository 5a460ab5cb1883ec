#include "analysis/autocorrelated_mean.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_complex.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rheo::analysis {

std::vector<double> autocovariance(const double* y, std::size_t n, std::size_t max_lag) {
  if (n == 0) return {};
  if (max_lag >= n) max_lag = n - 1;
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += y[i];
  mean /= static_cast<double>(n);

  // Zero padding to >= 2n makes the circular correlation equal the linear one.
  std::size_t size = 1;
  while (size < 2 * n) size *= 2;
  std::vector<double> data(2 * size, 0.0);  // interleaved complex
  for (std::size_t i = 0; i < n; ++i) data[2 * i] = y[i] - mean;
  gsl_fft_complex_radix2_forward(data.data(), 1, size);
  for (std::size_t k = 0; k < size; ++k) {
    const double re = data[2 * k], im = data[2 * k + 1];
    data[2 * k] = re * re + im * im;
    data[2 * k + 1] = 0;
  }
  gsl_fft_complex_radix2_inverse(data.data(), 1, size);  // includes the 1/size

  std::vector<double> c(max_lag + 1);
  for (std::size_t t = 0; t <= max_lag; ++t) c[t] = data[2 * t] / static_cast<double>(n);
  return c;
}

AutocorrelatedMean autocorrelated_mean(const double* y, std::size_t n, double window_factor) {
  AutocorrelatedMean r;
  r.n = n;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n == 0) {
    r.mean = r.std_error = r.variance = nan;
    return r;
  }
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += y[i];
  r.mean = mean / static_cast<double>(n);
  if (n == 1) {
    r.std_error = std::numeric_limits<double>::infinity();
    r.n_effective = 1;
    return r;
  }

  const std::size_t max_lag = n / 4;
  const std::vector<double> c = autocovariance(y, n, max_lag);
  r.variance = c[0];
  if (!(c[0] > 0)) {  // constant series: no fluctuation, no error
    r.std_error = 0;
    r.n_effective = static_cast<double>(n);
    return r;
  }

  // tau_int(W) = 1/2 + sum_{t=1}^{W} rho(t); stop at the first W >= c * tau_int(W).
  double tau = 0.5;
  std::size_t w = 0;
  r.window_converged = false;
  for (std::size_t t = 1; t <= max_lag; ++t) {
    tau += c[t] / c[0];
    w = t;
    if (static_cast<double>(t) >= window_factor * tau) {
      r.window_converged = true;
      break;
    }
  }
  r.window = w;
  r.statistical_inefficiency = 2.0 * tau;
  // A noisy estimate can dip below the white-noise floor of strongly anticorrelated data
  // only; guard against a non-positive g that would give a zero or imaginary error.
  const double g = std::max(r.statistical_inefficiency, 1.0 / static_cast<double>(n));
  r.n_effective = static_cast<double>(n) / g;
  r.std_error = std::sqrt(c[0] * g / static_cast<double>(n));
  return r;
}

}  // namespace rheo::analysis
