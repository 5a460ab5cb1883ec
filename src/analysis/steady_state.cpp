#include "analysis/steady_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/autocorrelated_mean.h"
#include "analysis/mser.h"

namespace rheo::analysis {
namespace {

struct LinearTrend {
  double slope = 0;
  double slope_error = 0;
};

// Ordinary least squares y = a + b x; the slope error uses the residuals' own statistical
// inefficiency, since correlated residuals make the textbook error far too small.
LinearTrend linear_trend(const double* x, const double* y, std::size_t n, double window_factor) {
  LinearTrend t;
  if (n < 3) {
    t.slope_error = std::numeric_limits<double>::infinity();
    return t;
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0)) {
    t.slope_error = std::numeric_limits<double>::infinity();
    return t;
  }
  t.slope = sxy / sxx;
  std::vector<double> residual(n);
  for (std::size_t i = 0; i < n; ++i) residual[i] = y[i] - my - t.slope * (x[i] - mx);
  const AutocorrelatedMean r = autocorrelated_mean(residual.data(), n, window_factor);
  const double s2 = r.variance * static_cast<double>(n) / static_cast<double>(n - 2);
  t.slope_error = std::sqrt(s2 * std::max(r.statistical_inefficiency, 1.0) / sxx);
  return t;
}

constexpr const char* kUnresolved = "autocorrelation time unresolved";

void append(std::string& reasons, const std::string& reason) {
  if (!reasons.empty()) reasons += "; ";
  reasons += reason;
}

void flag(SteadyStateEstimate& e, const std::string& reason) {
  e.no_plateau = true;
  append(e.no_plateau_reason, reason);
}

void flag_error(SteadyStateEstimate& e, const std::string& reason) {
  e.error_uncertain = true;
  append(e.error_uncertain_reason, reason);
}

// Everything estimate_steady_state says about the samples from e.cut_index on (mean, error,
// correlation, trend and their doubts), appended to the doubts e already carries.
void fill_after_cut(const std::vector<double>& strain, const std::vector<double>& y,
                    const SteadyStateOptions& options, SteadyStateEstimate& e) {
  const std::size_t n = y.size();
  e.n_retained = n - e.cut_index;

  const double* tail = y.data() + e.cut_index;
  const AutocorrelatedMean m = autocorrelated_mean(tail, e.n_retained, options.window_factor);
  e.mean = m.mean;
  e.std_error = m.std_error;
  e.naive_std_error = std::sqrt(m.variance / static_cast<double>(e.n_retained));
  e.statistical_inefficiency = m.statistical_inefficiency;
  e.n_effective = m.n_effective;
  if (e.n_retained > 1) {
    const double spacing = (strain.back() - e.cut_strain) / static_cast<double>(e.n_retained - 1);
    e.correlation_strain = m.statistical_inefficiency * spacing;
  }

  const LinearTrend trend =
      linear_trend(strain.data() + e.cut_index, tail, e.n_retained, options.window_factor);
  e.trend_slope = trend.slope;
  e.trend_slope_error = trend.slope_error;

  if (e.n_retained < 3 * std::max<std::size_t>(options.mser_batch, 1)) {
    flag(e, "too few samples after the cut");
  }
  // The error's doubts: the mean of a stationary stretch stays valid, only its error is
  // a lower bound (the drift test below still catches a mean that is not stationary).
  if (!m.window_converged) {
    // No window W <= n/4 reached W >= c tau_int: correlated over the whole record.
    flag_error(e, kUnresolved);
  }
  if (e.n_effective < options.min_independent_samples) {
    const int minimum = static_cast<int>(options.min_independent_samples);
    flag_error(e, "fewer than " + std::to_string(minimum) + " independent samples");
  }
  const double span = strain.back() - e.cut_strain;
  const double drift = std::abs(trend.slope) * span;
  if (std::abs(trend.slope) > options.trend_sigmas * trend.slope_error &&
      drift > options.trend_relative * std::abs(e.mean)) {
    flag(e, "significant drift");
  }
}

}  // namespace

bool is_error_uncertainty_reason(const std::string& reason) {
  const std::string independent = " independent samples";
  return reason == kUnresolved ||
         (reason.rfind("fewer than ", 0) == 0 && reason.size() > independent.size() &&
          reason.compare(reason.size() - independent.size(), independent.size(),
                         independent) == 0);
}

std::size_t first_index_at_strain(const std::vector<double>& strain, double min_strain) {
  return static_cast<std::size_t>(
      std::lower_bound(strain.begin(), strain.end(), min_strain) - strain.begin());
}

SteadyStateEstimate estimate_steady_state(const std::vector<double>& strain,
                                          const std::vector<double>& y,
                                          const SteadyStateOptions& options) {
  if (strain.size() != y.size())
    throw std::invalid_argument("estimate_steady_state: strain and y differ in length");
  for (std::size_t i = 1; i < strain.size(); ++i)
    if (!(strain[i] >= strain[i - 1]))
      throw std::invalid_argument("estimate_steady_state: strain must be non-decreasing");

  SteadyStateEstimate e;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = y.size();
  if (std::any_of(y.begin(), y.end(), [](double v) { return !std::isfinite(v); })) {
    e.mean = e.std_error = e.naive_std_error = nan;
    flag(e, "non-finite values");
    return e;
  }

  if (n == 0) {
    e.mean = e.std_error = e.naive_std_error = nan;
    flag(e, "empty series");
    return e;
  }
  // The physical minimum wins over the half-series limit: a series too short for both is
  // cut at the minimum and then judged by its (few) independent samples. One that ends
  // before the minimum keeps its second half, flagged, so short test runs still give a
  // (flagged) number rather than none.
  std::size_t min_cut = first_index_at_strain(strain, options.min_transient_strain);
  const auto max_cut = static_cast<std::size_t>(options.max_cut_fraction * static_cast<double>(n));
  if (min_cut >= n) {
    flag(e, "shorter than the minimum transient");
    min_cut = max_cut;
  }
  const MserCut cut = mser_truncation(y, min_cut, std::max(max_cut, min_cut), options.mser_batch);
  e.cut_index = std::clamp(cut.cut, min_cut, n - 1);
  e.cut_strain = strain[e.cut_index];
  e.cut_at_limit = cut.at_upper_limit || min_cut > max_cut;
  fill_after_cut(strain, y, options, e);
  return e;
}

SteadyStateEstimate steady_state_from_cut(const std::vector<double>& strain,
                                          const std::vector<double>& y, std::size_t cut_index,
                                          const SteadyStateOptions& options) {
  if (strain.size() != y.size())
    throw std::invalid_argument("steady_state_from_cut: strain and y differ in length");
  SteadyStateEstimate e;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (std::any_of(y.begin(), y.end(), [](double v) { return !std::isfinite(v); })) {
    e.mean = e.std_error = e.naive_std_error = nan;
    flag(e, "non-finite values");
    return e;
  }
  if (cut_index >= y.size()) {
    e.mean = e.std_error = e.naive_std_error = nan;
    flag(e, y.empty() ? "empty series" : "no sample after the cut");
    return e;
  }
  e.cut_index = cut_index;
  e.cut_strain = strain[cut_index];
  fill_after_cut(strain, y, options, e);
  return e;
}

}  // namespace rheo::analysis
