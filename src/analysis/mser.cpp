#include "analysis/mser.h"

#include <algorithm>
#include <limits>

namespace rheo::analysis {

MserCut mser_truncation(const std::vector<double>& y, std::size_t min_cut, std::size_t max_cut,
                        std::size_t batch) {
  MserCut result;
  if (batch == 0) batch = 1;
  const std::size_t n_batches = y.size() / batch;
  if (n_batches < 2) {
    result.cut = std::min(min_cut, y.size());
    return result;
  }
  std::vector<double> means(n_batches, 0.0);
  for (std::size_t j = 0; j < n_batches; ++j) {
    for (std::size_t k = 0; k < batch; ++k) means[j] += y[j * batch + k];
    means[j] /= static_cast<double>(batch);
  }
  // Shifting by the overall mean keeps the sum-of-squares differences well conditioned.
  double shift = 0;
  for (double m : means) shift += m;
  shift /= static_cast<double>(n_batches);
  for (double& m : means) m -= shift;

  const std::size_t d_min = (min_cut + batch - 1) / batch;  // first batch fully after min_cut
  const std::size_t d_max = std::min(max_cut / batch, n_batches - 2);
  if (d_min > d_max) {
    result.cut = min_cut;
    result.at_upper_limit = true;
    return result;
  }

  // Suffix sums give every candidate's variance in one backward pass.
  std::vector<double> suffix_sum(n_batches + 1, 0.0), suffix_sq(n_batches + 1, 0.0);
  for (std::size_t j = n_batches; j-- > 0;) {
    suffix_sum[j] = suffix_sum[j + 1] + means[j];
    suffix_sq[j] = suffix_sq[j + 1] + means[j] * means[j];
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_d = d_min;
  for (std::size_t d = d_min; d <= d_max; ++d) {
    const double m = static_cast<double>(n_batches - d);
    const double mean = suffix_sum[d] / m;
    const double ss = std::max(0.0, suffix_sq[d] - m * mean * mean);
    const double statistic = ss / (m * m);
    if (statistic < best) {
      best = statistic;
      best_d = d;
    }
  }
  result.cut = best_d * batch;
  result.statistic = best;
  result.at_upper_limit = best_d == d_max && d_max > d_min;
  return result;
}

}  // namespace rheo::analysis
