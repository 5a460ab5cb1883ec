#pragma once
// Marginal Standard Error Rule (White 1997) for the end of an initial transient.
#include <cstddef>
#include <vector>

namespace rheo::analysis {

struct MserCut {
  std::size_t cut = 0;         // index of the first retained sample
  double statistic = 0;        // MSER value at the cut
  bool at_upper_limit = false; // the minimum sat on max_cut: the transient may not be over
};

// MSER-m: the series is averaged in batches of `batch` samples and the truncation d (in
// batches) minimising  sum_{j>=d} (Y_j - mean_d)^2 / (N - d)^2  is chosen among the
// batches that start at or after min_cut and no later than max_cut. Samples beyond the
// last full batch are ignored by the statistic. Returns the cut in samples.
MserCut mser_truncation(const std::vector<double>& y, std::size_t min_cut, std::size_t max_cut,
                        std::size_t batch = 5);

}  // namespace rheo::analysis
