#include "analysis/harmonic_fit.h"

#include <cmath>

namespace rheo::analysis {

HarmonicFit fit_harmonics(const double* phase, const double* y, std::size_t count,
                          std::size_t n_max) {
  HarmonicFit fit;
  const std::size_t m = 2 * n_max + 1;  // columns: 1, sin theta, cos theta, sin 2 theta, ...
  if (count < m) return fit;

  // Normal equations: over a whole period the columns are nearly orthogonal (Gram matrix
  // ~ diag(N, N/2, ...)), so its condition number is ~2 and Cholesky loses nothing.
  std::vector<double> gram(m * m, 0.0), rhs(m, 0.0), row(m);
  for (std::size_t i = 0; i < count; ++i) {
    row[0] = 1;
    for (std::size_t n = 1; n <= n_max; ++n) {
      const double angle = static_cast<double>(n) * phase[i];
      row[2 * n - 1] = std::sin(angle);
      row[2 * n] = std::cos(angle);
    }
    for (std::size_t r = 0; r < m; ++r) {
      rhs[r] += row[r] * y[i];
      for (std::size_t c = 0; c <= r; ++c) gram[r * m + c] += row[r] * row[c];
    }
  }
  // In-place Cholesky G = L L^T (lower triangle); a pivot below 1e-10 of its diagonal
  // means the samples leave a harmonic undetermined (e.g. at or beyond Nyquist).
  for (std::size_t j = 0; j < m; ++j) {
    double d = gram[j * m + j];
    for (std::size_t k = 0; k < j; ++k) d -= gram[j * m + k] * gram[j * m + k];
    if (!(d > 1e-10 * gram[j * m + j])) return fit;
    const double l = std::sqrt(d);
    gram[j * m + j] = l;
    for (std::size_t r = j + 1; r < m; ++r) {
      double s = gram[r * m + j];
      for (std::size_t k = 0; k < j; ++k) s -= gram[r * m + k] * gram[j * m + k];
      gram[r * m + j] = s / l;
    }
  }
  std::vector<double> x(rhs);
  for (std::size_t r = 0; r < m; ++r) {  // L z = rhs
    for (std::size_t k = 0; k < r; ++k) x[r] -= gram[r * m + k] * x[k];
    x[r] /= gram[r * m + r];
  }
  for (std::size_t r = m; r-- > 0;) {  // L^T x = z
    for (std::size_t k = r + 1; k < m; ++k) x[r] -= gram[k * m + r] * x[k];
    x[r] /= gram[r * m + r];
  }

  fit.sine.assign(n_max + 1, 0.0);
  fit.cosine.assign(n_max + 1, 0.0);
  fit.cosine[0] = x[0];
  for (std::size_t n = 1; n <= n_max; ++n) {
    fit.sine[n] = x[2 * n - 1];
    fit.cosine[n] = x[2 * n];
  }
  double ss = 0;
  for (std::size_t i = 0; i < count; ++i) {
    double model = x[0];
    for (std::size_t n = 1; n <= n_max; ++n) {
      const double angle = static_cast<double>(n) * phase[i];
      model += x[2 * n - 1] * std::sin(angle) + x[2 * n] * std::cos(angle);
    }
    ss += (y[i] - model) * (y[i] - model);
  }
  fit.residual_rms = std::sqrt(ss / static_cast<double>(count));
  fit.ok = true;
  return fit;
}

}  // namespace rheo::analysis
