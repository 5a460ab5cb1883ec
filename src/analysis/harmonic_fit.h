#pragma once
// Fourier coefficients of one sampled period of a signal, by least squares on the harmonics
// 0 .. n_max (docs/analysis.md, "Oscillatory shear"). For N uniform samples of a whole
// period this is the rectangle rule (2/N) sum y sin(n theta), exact for n < N/2; for
// nearly uniform or non-integral sampling it stays exact for a signal band-limited to n_max.
#include <cstddef>
#include <vector>

namespace rheo::analysis {

struct HarmonicFit {
  bool ok = false;             // false: the samples do not resolve harmonics 0 .. n_max
  std::vector<double> sine;    // a_n, n = 0 .. n_max (a_0 = 0)
  std::vector<double> cosine;  // b_n, n = 0 .. n_max (b_0 is the mean c_0)
  double residual_rms = 0;     // rms of y minus the fitted harmonics
};

// y(theta) ~ b_0 + sum_{n=1}^{n_max} (a_n sin(n theta) + b_n cos(n theta)) over the samples
// (phase theta_i in radians). Needs count >= 2 n_max + 1.
HarmonicFit fit_harmonics(const double* phase, const double* y, std::size_t count,
                          std::size_t n_max);

}  // namespace rheo::analysis
