#include "analysis/rheology_quantities.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo::analysis {
namespace {

enum Component { kXX = 0, kYY = 1, kZZ = 2, kXY = 3 };

void check_rates(double shear_rate, double eta_f) {
  if (!(shear_rate > 0) || !std::isfinite(shear_rate))
    throw std::invalid_argument("shear rate must be positive and finite");
  if (!(eta_f > 0) || !std::isfinite(eta_f))
    throw std::invalid_argument("fluid viscosity must be positive and finite");
}

template <class F>
std::vector<double> per_sample(const StressSeries& series, F f) {
  std::vector<double> out;
  out.reserve(series.samples.size());
  for (const StressSample& s : series.samples) out.push_back(f(s.pressure));
  return out;
}

MeanWithError tail_mean(const std::vector<double>& y, std::size_t cut, double window_factor) {
  if (cut >= y.size()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  return autocorrelated_mean(y.data() + cut, y.size() - cut, window_factor).value();
}

}  // namespace

std::vector<double> sample_strains(const StressSeries& series, double shear_rate) {
  if (!(shear_rate > 0)) throw std::invalid_argument("shear rate must be positive");
  std::vector<double> strain;
  strain.reserve(series.samples.size());
  for (const StressSample& s : series.samples) strain.push_back(shear_rate * s.time);
  return strain;
}

std::vector<double> reduced_viscosity_series(const StressSeries& series, double shear_rate,
                                             double eta_f) {
  check_rates(shear_rate, eta_f);
  const double scale = eta_f * shear_rate;
  return per_sample(series, [scale](const auto& p) { return -p[kXY] / scale; });
}

RunRheology analyse_run(const StressSeries& series, double shear_rate, double eta_f,
                        const SteadyStateOptions& options) {
  check_rates(shear_rate, eta_f);
  RunRheology run;
  run.shear_rate = shear_rate;
  run.eta_f = eta_f;
  const double scale = eta_f * shear_rate;

  const std::vector<double> strain = sample_strains(series, shear_rate);
  const std::vector<double> eta_r = reduced_viscosity_series(series, shear_rate, eta_f);
  run.steady_state = estimate_steady_state(strain, eta_r, options);
  const std::size_t cut = run.steady_state.cut_index;
  const double c = options.window_factor;

  const auto pressure = per_sample(series, [](const auto& p) {
    return (p[kXX] + p[kYY] + p[kZZ]) / 3.0;
  });
  const auto n1 = per_sample(series, [scale](const auto& p) { return -(p[kXX] - p[kYY]) / scale; });
  const auto n2 = per_sample(series, [scale](const auto& p) { return -(p[kYY] - p[kZZ]) / scale; });

  RheologyQuantities& q = run.quantities;
  q.eta_r = {run.steady_state.mean, run.steady_state.std_error};
  q.pressure = tail_mean(pressure, cut, c);
  q.eta_n = {q.pressure.mean / scale, q.pressure.std_error / scale};
  q.n1 = tail_mean(n1, cut, c);
  q.n2 = tail_mean(n2, cut, c);

  // Ratios of means. The error of mu = <s>/<P> comes from the linearised series
  // (s_i - mu P_i)/<P>, whose mean error carries the s-P covariance and the correlation.
  const double p_mean = q.pressure.mean;
  const double shear_stress = q.eta_r.mean * scale;
  q.mu_m.mean = shear_stress / p_mean;
  std::vector<double> linearised(eta_r.size());
  for (std::size_t i = 0; i < eta_r.size(); ++i)
    linearised[i] = (eta_r[i] * scale - q.mu_m.mean * pressure[i]) / p_mean;
  q.mu_m.std_error = tail_mean(linearised, cut, c).std_error;
  q.viscous_number.mean = scale / p_mean;
  q.viscous_number.std_error = q.viscous_number.mean * q.pressure.std_error / std::abs(p_mean);
  return run;
}

namespace {

MeanWithError combine(const std::vector<RunRheology>& runs,
                      MeanWithError RheologyQuantities::*member) {
  const double n = static_cast<double>(runs.size());
  double mean = 0, within = 0;
  for (const RunRheology& r : runs) {
    const MeanWithError& v = r.quantities.*member;
    mean += v.mean;
    within += v.std_error * v.std_error;
  }
  mean /= n;
  const double pooled = std::sqrt(within) / n;
  if (runs.size() == 1) return {mean, pooled};
  double ss = 0;
  for (const RunRheology& r : runs) {
    const double d = (r.quantities.*member).mean - mean;
    ss += d * d;
  }
  const double between = std::sqrt(ss / (n - 1.0)) / std::sqrt(n);
  return {mean, std::max(between, pooled)};
}

}  // namespace

EnsembleRheology combine_replicas(const std::vector<RunRheology>& runs) {
  EnsembleRheology e;
  e.n_replicas = runs.size();
  if (runs.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto m : {&RheologyQuantities::eta_r, &RheologyQuantities::pressure,
                   &RheologyQuantities::eta_n, &RheologyQuantities::n1, &RheologyQuantities::n2,
                   &RheologyQuantities::mu_m, &RheologyQuantities::viscous_number})
      e.quantities.*m = {nan, nan};
    return e;
  }
  for (auto m : {&RheologyQuantities::eta_r, &RheologyQuantities::pressure,
                 &RheologyQuantities::eta_n, &RheologyQuantities::n1, &RheologyQuantities::n2,
                 &RheologyQuantities::mu_m, &RheologyQuantities::viscous_number})
    e.quantities.*m = combine(runs, m);
  for (const RunRheology& r : runs)
    e.any_no_plateau = e.any_no_plateau || r.steady_state.no_plateau;
  return e;
}

}  // namespace rheo::analysis
