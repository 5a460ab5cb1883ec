#pragma once
// Where the start-up transient of a sheared suspension ends, and the steady-state mean with
// an autocorrelation-aware standard error (docs/analysis.md, "Steady state").
#include <cstddef>
#include <string>
#include <vector>

namespace rheo::analysis {

struct SteadyStateOptions {
  double min_transient_strain = 1.0;  // the cut is never earlier than this strain
  double max_cut_fraction = 0.5;      // ... and never beyond this fraction of the samples
  std::size_t mser_batch = 5;         // MSER-5
  double window_factor = 5.0;         // Sokal's c for the integrated autocorrelation time
  double min_independent_samples = 5; // fewer effective samples: the error is uncertain
  double trend_sigmas = 3.0;          // a drift is significant beyond this many sigma ...
  double trend_relative = 0.05;       // ... and when |slope * span| > this * |mean|
};

// The options of a run that starts from rest (a fresh packing), or from a sheared state (a
// warm start, start "continue"): that one has no start-up to wait out, and MSER alone
// places its cut (docs/numerics.md, "Warm starts").
inline SteadyStateOptions steady_state_options(bool starts_sheared) {
  SteadyStateOptions options;
  if (starts_sheared) options.min_transient_strain = 0;
  return options;
}

struct SteadyStateEstimate {
  std::size_t cut_index = 0;  // first retained sample
  double cut_strain = 0;      // strain of that sample
  bool cut_at_limit = false;  // MSER wanted to cut later than allowed (or could not search)
  std::size_t n_retained = 0;

  double mean = 0;
  double std_error = 0;                 // sqrt(var * g / n_retained)
  double naive_std_error = 0;           // sqrt(var / n_retained), ignoring correlation
  double statistical_inefficiency = 1;  // g = 2 tau_int, in samples
  double n_effective = 0;               // n_retained / g
  double correlation_strain = 0;        // g * (mean strain spacing): strain per independent sample

  double trend_slope = 0;        // d y / d strain over the retained part (least squares)
  double trend_slope_error = 0;  // its error, inflated by the residuals' inefficiency

  // Two kinds of doubt (docs/analysis.md, "Two kinds of doubt"). no_plateau: the mean is
  // biased (non-finite, shorter than the minimum transient, too few samples, drift).
  // error_uncertain: the mean is a steady-state average but its error is a lower bound
  // (autocorrelation time unresolved, too few independent samples).
  bool no_plateau = false;
  std::string no_plateau_reason;       // "; "-joined; empty when no_plateau is false
  bool error_uncertain = false;
  std::string error_uncertain_reason;  // the same for error_uncertain
};

// Whether a reason the estimator gives makes the error uncertain (true) or the mean biased
// (false). Reads back stores written when every reason came under no_plateau.
bool is_error_uncertainty_reason(const std::string& reason);

// strain must be non-decreasing and as long as y (std::invalid_argument otherwise). A series
// with non-finite values or too few samples is returned with no_plateau set and a reason.
SteadyStateEstimate estimate_steady_state(const std::vector<double>& strain,
                                          const std::vector<double>& y,
                                          const SteadyStateOptions& options = {});

// The statistics estimate_steady_state gives after its cut (mean, error, correlation,
// trend, the doubts they raise), for a cut chosen elsewhere: the later of two series' cuts
// in a controlled run (rheology_quantities.h). cut_at_limit and "shorter than the minimum
// transient" belong to the choice of the cut and are the caller's.
SteadyStateEstimate steady_state_from_cut(const std::vector<double>& strain,
                                          const std::vector<double>& y, std::size_t cut_index,
                                          const SteadyStateOptions& options = {});

// First sample index with strain >= min_strain (strain.size() when none).
std::size_t first_index_at_strain(const std::vector<double>& strain, double min_strain);

}  // namespace rheo::analysis
