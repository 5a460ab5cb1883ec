#include "analysis/rheology_quantities.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
  for (const StressSample& s : series.samples) strain.push_back(sample_strain(s, shear_rate));
  return strain;
}

std::vector<double> reduced_viscosity_series(const StressSeries& series, double shear_rate,
                                             double eta_f) {
  check_rates(shear_rate, eta_f);
  const double scale = eta_f * shear_rate;
  return per_sample(series, [scale](const auto& p) { return -p[kXY] / scale; });
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// tail_mean of a series that may hold non-finite values (controller outputs a run lacks):
// NaN then.
MeanWithError finite_tail_mean(const std::vector<double>& y, std::size_t cut, double c) {
  for (std::size_t i = cut; i < y.size(); ++i)
    if (!std::isfinite(y[i])) return {kNaN, kNaN};
  return tail_mean(y, cut, c);
}

// <a>/<b> over the tail, its error by linearisation: the mean error of (a_i - R b_i)/<b>,
// which carries the a-b covariance and the autocorrelation (as mu_m's, below).
MeanWithError ratio_of_means(const std::vector<double>& a, const std::vector<double>& b,
                             std::size_t cut, double c) {
  const MeanWithError ma = finite_tail_mean(a, cut, c), mb = finite_tail_mean(b, cut, c);
  if (!std::isfinite(ma.mean) || !std::isfinite(mb.mean)) return {kNaN, kNaN};
  const double r = ma.mean / mb.mean;
  std::vector<double> z(a.size());
  for (std::size_t i = cut; i < a.size(); ++i) z[i] = (a[i] - r * b[i]) / mb.mean;
  return {r, tail_mean(z, cut, c).std_error};
}

// The seed's quantities at a constant shear rate (rate and pressure modes), after the cut
// of run.steady_state, whose mean and error are eta_r's.
void constant_rate_quantities(const StressSeries& series, const std::vector<double>& eta_r,
                              double scale, double c, RunRheology& run) {
  const std::size_t cut = run.steady_state.cut_index;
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
}

// Under stress control every rate-scaled quantity is a ratio of means over <gdot>.
void stress_controlled_quantities(const StressSeries& series, const std::vector<double>& rate,
                                  double eta_f, double c, RunRheology& run) {
  const std::size_t cut = run.steady_state.cut_index;
  std::vector<double> viscous_rate(rate.size());  // eta_f gdot_i, the viscous stress scale
  for (std::size_t i = 0; i < rate.size(); ++i) viscous_rate[i] = eta_f * rate[i];
  const auto sigma = per_sample(series, [](const auto& p) { return -p[kXY]; });
  const auto pressure = per_sample(series, [](const auto& p) {
    return (p[kXX] + p[kYY] + p[kZZ]) / 3.0;
  });
  const auto n1 = per_sample(series, [](const auto& p) { return -(p[kXX] - p[kYY]); });
  const auto n2 = per_sample(series, [](const auto& p) { return -(p[kYY] - p[kZZ]); });
  RheologyQuantities& q = run.quantities;
  q.eta_r = ratio_of_means(sigma, viscous_rate, cut, c);
  q.pressure = finite_tail_mean(pressure, cut, c);
  q.eta_n = ratio_of_means(pressure, viscous_rate, cut, c);
  q.n1 = ratio_of_means(n1, viscous_rate, cut, c);
  q.n2 = ratio_of_means(n2, viscous_rate, cut, c);
  q.mu_m = ratio_of_means(sigma, pressure, cut, c);
  q.viscous_number = ratio_of_means(viscous_rate, pressure, cut, c);
  run.steady_state.mean = q.eta_r.mean;
  run.steady_state.std_error = q.eta_r.std_error;
}

// The quantities of issue 16, in every mode: measured rate and phi, sigma_xy, P_yy and the
// ratios built on P_yy.
void controlled_output_quantities(const StressSeries& series, const std::vector<double>& rate,
                                  const std::vector<double>& phi, double eta_f, double c,
                                  RunRheology& run) {
  const std::size_t cut = run.steady_state.cut_index;
  const RunControl& control = run.control;
  RheologyQuantities& q = run.quantities;
  const auto sigma = per_sample(series, [](const auto& p) { return -p[kXY]; });
  const auto p_yy = per_sample(series, [](const auto& p) { return p[kYY]; });
  q.shear_stress = finite_tail_mean(sigma, cut, c);
  q.pressure_yy = finite_tail_mean(p_yy, cut, c);
  q.mu_yy = ratio_of_means(sigma, p_yy, cut, c);
  if (control.mode == ControlMode::stress) {
    q.shear_rate = finite_tail_mean(rate, cut, c);
    std::vector<double> viscous_rate(rate.size());
    for (std::size_t i = 0; i < rate.size(); ++i) viscous_rate[i] = eta_f * rate[i];
    q.viscous_number_yy = ratio_of_means(viscous_rate, p_yy, cut, c);
  } else {
    q.shear_rate = {control.shear_rate, 0.0};
    const double j = eta_f * control.shear_rate / q.pressure_yy.mean;
    q.viscous_number_yy = {j, j * q.pressure_yy.std_error / std::abs(q.pressure_yy.mean)};
  }
  if (control.mode == ControlMode::pressure) {
    q.volume_fraction = finite_tail_mean(phi, cut, c);
  } else if (std::isfinite(control.volume_fraction)) {
    q.volume_fraction = {control.volume_fraction, 0.0};
  } else {
    q.volume_fraction = {kNaN, kNaN};
  }
}

// The output's doubts join eta_r's, each reason prefixed with the output's name.
void join_doubts(SteadyStateEstimate& main, const SteadyStateEstimate& output,
                 const std::string& name) {
  const auto add = [&name](bool flagged, const std::string& reasons, bool& to,
                           std::string& to_reasons) {
    if (!flagged) return;
    to = true;
    std::size_t start = 0;
    while (start <= reasons.size()) {
      const std::size_t end = std::min(reasons.find("; ", start), reasons.size());
      const std::string r = reasons.substr(start, end - start);
      if (!r.empty()) to_reasons += (to_reasons.empty() ? "" : "; ") + name + ": " + r;
      start = end + 2;
    }
  };
  add(output.no_plateau, output.no_plateau_reason, main.no_plateau, main.no_plateau_reason);
  add(output.error_uncertain, output.error_uncertain_reason, main.error_uncertain,
      main.error_uncertain_reason);
}

constexpr const char* kShorter = "shorter than the minimum transient";

bool has_reason(const SteadyStateEstimate& e, const std::string& reason) {
  return e.no_plateau_reason.find(reason) != std::string::npos;
}

}  // namespace

RunRheology analyse_run(const StressSeries& series, double shear_rate, double eta_f,
                        const SteadyStateOptions& options) {
  RunControl control;
  control.shear_rate = shear_rate;
  return analyse_run(series, control, eta_f, options);
}

RunRheology analyse_run(const StressSeries& series, const RunControl& control, double eta_f,
                        const SteadyStateOptions& options) {
  check_rates(control.shear_rate, eta_f);
  RunRheology run;
  run.shear_rate = control.shear_rate;
  run.eta_f = eta_f;
  run.control = control;
  const double scale = eta_f * control.shear_rate;
  const double c = options.window_factor;

  const std::vector<double> strain = sample_strains(series, control.shear_rate);
  std::vector<double> rate, phi;
  rate.reserve(series.samples.size());
  phi.reserve(series.samples.size());
  for (const StressSample& s : series.samples) {
    rate.push_back(s.shear_rate);
    phi.push_back(s.volume_fraction);
  }

  std::vector<double> eta_r;
  if (control.mode == ControlMode::stress) {
    // For the cut only: the instantaneous ratio (the reported eta_r is a ratio of means).
    for (std::size_t i = 0; i < rate.size(); ++i)
      eta_r.push_back(-series.samples[i].pressure[kXY] / (eta_f * rate[i]));
  } else {
    eta_r = reduced_viscosity_series(series, control.shear_rate, eta_f);
  }
  run.steady_state = estimate_steady_state(strain, eta_r, options);

  if (control.mode != ControlMode::rate) {
    const bool stress = control.mode == ControlMode::stress;
    const std::vector<double>& output = stress ? rate : phi;
    const std::string name = stress ? "shear rate" : "volume fraction";
    const SteadyStateEstimate own = estimate_steady_state(strain, output, options);
    const SteadyStateEstimate& later =
        own.cut_index > run.steady_state.cut_index ? own : run.steady_state;
    const std::size_t cut = later.cut_index;
    const bool at_limit = later.cut_at_limit;
    const bool shorter = has_reason(run.steady_state, kShorter) || has_reason(own, kShorter);
    SteadyStateEstimate main = steady_state_from_cut(strain, eta_r, cut, options);
    run.output_steady_state = steady_state_from_cut(strain, output, cut, options);
    for (SteadyStateEstimate* e : {&main, &run.output_steady_state}) {
      e->cut_at_limit = at_limit;
      if (shorter) {
        e->no_plateau = true;
        e->no_plateau_reason =
            kShorter + (e->no_plateau_reason.empty() ? "" : "; " + e->no_plateau_reason);
      }
    }
    join_doubts(main, run.output_steady_state, name);
    run.steady_state = main;
  }

  if (control.mode == ControlMode::stress) {
    stress_controlled_quantities(series, rate, eta_f, c, run);
  } else {
    constant_rate_quantities(series, eta_r, scale, c, run);
  }
  controlled_output_quantities(series, rate, phi, eta_f, c, run);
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
    for (auto m : kRheologyQuantityMembers) e.quantities.*m = {nan, nan};
    return e;
  }
  for (auto m : kRheologyQuantityMembers) e.quantities.*m = combine(runs, m);
  for (const RunRheology& r : runs)
    e.any_no_plateau = e.any_no_plateau || r.steady_state.no_plateau;
  return e;
}

}  // namespace rheo::analysis
