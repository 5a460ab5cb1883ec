#include "analysis/protocol_analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo::analysis {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

bool positive(double x) { return std::isfinite(x) && x > 0; }

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json mean_json(const MeanWithError& m) {
  return {{"mean", number(m.mean)}, {"std_error", number(m.std_error)}};
}

MeanWithError scaled(const CycleStatistic& s, double factor) {
  return {s.mean * factor, s.std_error * std::abs(factor)};
}

// Oscillatory: moduli of the cycles after the transient, reduced by eta_f omega.
std::string analyse_oscillatory(const StressSeries& series, const ProtocolDescription& d,
                                double eta_f, const ProtocolOptions& o, ProtocolAnalysis& a) {
  if (!positive(d.angular_frequency))
    return fmt::format("angular frequency must be positive (omega = {})", d.angular_frequency);
  if (!positive(d.strain_amplitude))
    return fmt::format("strain amplitude must be positive (gamma_0 = {})", d.strain_amplitude);
  OscillatoryResult r;
  r.moduli = analyse_oscillation(series, {d.strain_amplitude, d.angular_frequency, 0.0},
                                 o.oscillatory);
  if (!r.moduli.ok()) return r.moduli.error;
  r.modulus_unit = eta_f * d.angular_frequency;
  const SteadyModuli& m = r.moduli.steady;
  r.storage = scaled(m.storage_modulus, 1 / r.modulus_unit);
  r.loss = scaled(m.loss_modulus, 1 / r.modulus_unit);
  r.complex_viscosity = scaled(m.complex_viscosity, 1 / eta_f);
  r.phase_angle_degrees = scaled(m.phase_angle, kDegrees);
  r.third_harmonic = m.third_relative_intensity.value();
  r.odd_harmonic_share = m.odd_harmonic_share.value();
  r.even_harmonic_share = m.even_harmonic_share.value();
  a.oscillatory = r;
  return {};
}

// Steps: the step k holds f_k = 1, f, 1, ... times the point's rate (or stress) for
// step_strain of path strain. A run that logged the fix's strain (every stored run does)
// is split by that strain: right under imposed stress too, where the rate, hence each
// step's duration, is an output. Without it, step k at rate R f_k lasts
// step_strain / (R |f_k|). A sample at a step's end belongs to that step (it is the state
// after the step acted up to then).
std::string analyse_steps(const StressSeries& series, const ProtocolDescription& d,
                          double eta_f, const ProtocolOptions& o, ProtocolAnalysis& a) {
  if (!positive(d.shear_rate))
    return fmt::format("shear rate must be positive (R = {})", d.shear_rate);
  if (!positive(d.step_strain))
    return fmt::format("step strain must be positive ({})", d.step_strain);
  if (!std::isfinite(d.step_factor) || d.step_factor == 0)
    return fmt::format("step factor must be finite and non-zero ({})", d.step_factor);
  bool logged_strain = true;
  for (const auto& s : series.samples) logged_strain = logged_strain && std::isfinite(s.strain);
  StepsResult result;
  const StressSample& last = series.samples.back();
  std::size_t i = 0;
  double start_time = 0;
  for (int k = 0; i < series.samples.size(); ++k) {
    const double factor = k % 2 ? d.step_factor : 1.0;
    const double rate = d.shear_rate * factor;
    const double stop_time = start_time + d.step_strain / std::abs(rate);
    const double stop_strain = (k + 1) * d.step_strain;
    const double tolerance = 1e-9 * (logged_strain ? stop_strain : stop_time);
    // How far into the step a sample is, in path strain, and whether it is past its end.
    const auto into = [&](const StressSample& s) {
      return logged_strain ? s.strain - k * d.step_strain : std::abs(rate) * (s.time - start_time);
    };
    const auto past = [&](const StressSample& s) {
      return logged_strain ? s.strain > stop_strain + tolerance : s.time > stop_time + tolerance;
    };
    RateStep step;
    step.index = k;
    step.rate = rate;
    step.start_strain = k * d.step_strain;
    step.complete = logged_strain ? last.strain >= stop_strain - tolerance
                                  : last.time >= stop_time - tolerance;
    std::vector<double> late;
    double measured_rate = 0;
    for (; i < series.samples.size() && !past(series.samples[i]); ++i) {
      const StressSample& s = series.samples[i];
      const double gdot = std::isfinite(s.shear_rate) && s.shear_rate != 0 ? s.shear_rate : rate;
      const double eta = -s.pressure[3] / (eta_f * gdot);
      if (step.n_samples++ == 0) step.initial_eta_r = eta;
      if (into(s) >= d.step_strain / 2) {
        late.push_back(eta);
        measured_rate += gdot;
      }
    }
    // The rate the step held: measured (an output under imposed stress), else the imposed one.
    if (!late.empty()) step.rate = measured_rate / static_cast<double>(late.size());
    if (step.n_samples > 0) {
      step.end = autocorrelated_mean(late, o.steady.window_factor);
      step.transient = step.initial_eta_r - step.end.mean;
      result.steps.push_back(step);
    }
    start_time = stop_time;
    if (k > 1000000) return "more than a million steps: step strain too small for the series";
  }
  if (result.steps.empty()) return "no sample in any step";
  a.steps = result;
  return {};
}

// Linear interpolation of (x, y) at u inside [x.front(), x.back()].
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double u) {
  const auto it = std::lower_bound(x.begin(), x.end(), u);
  if (it == x.begin()) return y.front();
  if (it == x.end()) return y.back();
  const auto j = static_cast<std::size_t>(it - x.begin());
  const double w = (u - x[j - 1]) / (x[j] - x[j - 1]);
  return y[j - 1] + w * (y[j] - y[j - 1]);
}

}  // namespace

StepPosition step_position(const ProtocolDescription& d, double time) {
  StepPosition p;
  double start = 0;
  for (int k = 0;; ++k) {
    const double rate = d.shear_rate * (k % 2 ? d.step_factor : 1.0);
    const double stop = start + d.step_strain / std::abs(rate);
    if (time <= stop * (1 + 1e-9) || k > 1000000) {
      p.index = k;
      p.rate = rate;
      p.path_strain = k * d.step_strain + std::abs(rate) * (time - start);
      return p;
    }
    start = stop;
  }
}

ProtocolDescription protocol_description(const DimensionlessPoint& point,
                                         const LammpsSettings& settings) {
  ProtocolDescription d;
  d.protocol = point.protocol;
  d.shear_rate = settings.shear_rate;
  d.angular_frequency =
      settings.angular_frequency > 0 ? settings.angular_frequency : settings.shear_rate;
  d.strain_amplitude = point.strain_amplitude;
  d.cycles = point.cycles;
  d.reversal_strain = point.reversal_strain;
  d.step_factor = point.step_factor;
  d.step_strain = point.step_strain;
  d.strain = point.strain;
  if (point.protocol != ShearProtocol::oscillatory) d.angular_frequency = 0;
  return d;
}

ProtocolDescription protocol_description_from_json(const std::string& point_json,
                                                   double shear_rate) {
  const auto j = nlohmann::json::parse(point_json, nullptr, false);
  if (!j.is_object()) throw std::invalid_argument("point JSON is not an object: " + point_json);
  ProtocolDescription d;
  const std::string name = j.contains("protocol") && j["protocol"].is_string()
                               ? j["protocol"].get<std::string>()
                               : std::string("steady");
  const auto protocol = parse_shear_protocol(name);
  if (!protocol) throw std::invalid_argument("unknown protocol \"" + name + "\"");
  d.protocol = *protocol;
  const auto real = [&j](const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
  };
  d.shear_rate = shear_rate;
  if (d.protocol == ShearProtocol::oscillatory) d.angular_frequency = shear_rate;
  d.strain_amplitude = real("strain_amplitude");
  d.cycles = real("cycles");
  d.reversal_strain = real("reversal_strain");
  d.step_factor = real("step_factor");
  d.step_strain = real("step_strain");
  d.strain = real("strain");
  return d;
}

ReversalCurve reversal_curve(const StressSeries& series, const ProtocolDescription& d,
                             double eta_f, const SteadyStateOptions& options,
                             std::string* error) {
  ReversalCurve c;
  const double rate = d.shear_rate, gamma1 = d.reversal_strain;
  if (!positive(rate) || !positive(gamma1) || !positive(eta_f)) {
    *error = fmt::format("shear rate, reversal strain and eta_f must be positive ({}, {}, {})",
                         rate, gamma1, eta_f);
    return c;
  }
  // Reversed: the sample's own rate is negative; without one, after the time of gamma_1.
  const double switch_time = gamma1 / rate;
  const auto reversed = [&](const StressSample& s) {
    return std::isfinite(s.shear_rate) ? s.shear_rate < 0 : s.time > switch_time * (1 + 1e-9);
  };
  StressSeries forward;
  std::size_t i = 0;
  for (; i < series.samples.size() && !reversed(series.samples[i]); ++i)
    forward.samples.push_back(series.samples[i]);
  if (forward.samples.empty()) {
    *error = "no sample before the reversal";
    return c;
  }
  c.forward = analyse_run(forward, rate, eta_f, options);
  for (; i < series.samples.size(); ++i) {
    const StressSample& s = series.samples[i];
    const double since = std::isfinite(s.strain) ? gamma1 - s.strain : rate * s.time - gamma1;
    const double gdot = std::isfinite(s.shear_rate) && s.shear_rate != 0 ? s.shear_rate : -rate;
    if (!(since >= 0) || (!c.strain.empty() && !(since > c.strain.back()))) continue;
    c.strain.push_back(since);
    c.eta_r.push_back(-s.pressure[3] / (eta_f * gdot));
  }
  if (c.strain.empty()) *error = "no sample after the reversal";
  return c;
}

ReversalResponse analyse_reversal_replicas(const std::vector<ReversalCurve>& curves,
                                           const ReversalOptions& options) {
  ReversalInput input;
  if (curves.empty()) return analyse_reversal(input, options);
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (const ReversalCurve& c : curves) {
    if (c.strain.empty()) return analyse_reversal(input, options);  // "no replica"
    lo = std::max(lo, c.strain.front());
    hi = std::min(hi, c.strain.back());
  }
  for (double x : curves.front().strain)
    if (x >= lo && x <= hi) input.strain.push_back(x);
  std::vector<RunRheology> forward;
  for (const ReversalCurve& c : curves) {
    std::vector<double> y;
    for (double x : input.strain) y.push_back(interpolate(c.strain, c.eta_r, x));
    input.eta_r.push_back(std::move(y));
    forward.push_back(c.forward);
  }
  input.steady = combine_replicas(forward).quantities.eta_r;
  return analyse_reversal(input, options);
}

ProtocolAnalysis analyse_protocol(const StressSeries& series, const ProtocolDescription& d,
                                  double eta_f, const ProtocolOptions& options) {
  ProtocolAnalysis a;
  a.description = d;
  a.eta_f = eta_f;
  if (!positive(eta_f)) {
    a.error = fmt::format("eta_f must be positive ({})", eta_f);
    return a;
  }
  if (series.samples.empty()) {
    a.error = "no samples";
    return a;
  }
  switch (d.protocol) {
    case ShearProtocol::steady:
      a.error = "a steady run has no protocol analysis (analyse_run)";
      break;
    case ShearProtocol::oscillatory:
      a.error = analyse_oscillatory(series, d, eta_f, options, a);
      break;
    case ShearProtocol::steps:
      a.error = analyse_steps(series, d, eta_f, options, a);
      break;
    case ShearProtocol::reversal: {
      ReversalResult r;
      r.curve = reversal_curve(series, d, eta_f, options.steady, &a.error);
      if (!a.error.empty()) break;
      r.response = analyse_reversal_replicas({r.curve}, options.reversal);
      a.reversal = r;
      break;
    }
  }
  return a;
}

nlohmann::json protocol_json(const ProtocolAnalysis& a) {
  const ProtocolDescription& d = a.description;
  nlohmann::json j = {{"kind", to_string(d.protocol)}};
  if (!a.ok()) {
    j["error"] = a.error;
    return j;
  }
  if (a.oscillatory) {
    const OscillatoryResult& r = *a.oscillatory;
    const OscillatoryAnalysis& m = r.moduli;
    j["strain_amplitude"] = number(d.strain_amplitude);
    j["angular_frequency"] = number(d.angular_frequency);
    j["modulus_unit"] = number(r.modulus_unit);  // eta_f omega
    j["storage_modulus"] = mean_json(r.storage);
    j["loss_modulus"] = mean_json(r.loss);
    j["complex_viscosity"] = mean_json(r.complex_viscosity);
    j["phase_angle_degrees"] = mean_json(r.phase_angle_degrees);
    j["third_harmonic"] = mean_json(r.third_harmonic);
    j["odd_harmonic_share"] = mean_json(r.odd_harmonic_share);
    j["even_harmonic_share"] = mean_json(r.even_harmonic_share);
    j["max_harmonic"] = m.max_harmonic;
    j["n_cycles"] = m.cycles.size();
    j["n_transient"] = m.n_transient;
    j["n_steady"] = m.n_steady;
    j["transient_at_limit"] = m.transient_at_limit;
    j["few_steady_cycles"] = m.few_steady_cycles;
    nlohmann::json table = nlohmann::json::array();
    for (const CycleModuli& c : m.cycles)
      table.push_back({{"index", c.index},
                       {"storage_modulus", number(c.storage_modulus / r.modulus_unit)},
                       {"loss_modulus", number(c.loss_modulus / r.modulus_unit)},
                       {"complex_viscosity", number(c.complex_viscosity / a.eta_f)},
                       {"phase_angle_degrees", number(c.phase_angle * kDegrees)},
                       {"third_harmonic", number(c.third_relative_intensity)}});
    j["per_cycle"] = table;
  }
  if (a.reversal) {
    const ReversalResult& r = *a.reversal;
    const ReversalResponse& s = r.response;
    j["shear_rate"] = number(d.shear_rate);
    j["reversal_strain"] = number(d.reversal_strain);
    const SteadyStateEstimate& ss = r.curve.forward.steady_state;
    j["forward"] = {{"eta_r", mean_json(r.curve.forward.quantities.eta_r)},
                    {"cut_strain", number(ss.cut_strain)},
                    {"no_plateau", ss.no_plateau},
                    {"error_uncertain", ss.error_uncertain}};
    j["n_reversed_samples"] = r.curve.strain.size();
    if (!s.ok()) {
      j["reversal_error"] = s.error;
    } else {
      j["minimum"] = mean_json(s.minimum);
      j["minimum_strain"] = mean_json(s.minimum_strain);
      j["recovery_threshold"] = number(s.recovery_threshold);
      j["recovery_strain"] = mean_json(s.recovery_strain);
      j["recovered"] = !s.not_recovered;
      j["plateau_start"] = number(s.plateau_start);
      j["plateau"] = mean_json(s.plateau);
      j["plateau_difference"] = number(s.plateau_difference);
      j["plateau_difference_error"] = number(s.plateau_difference_error);
      j["plateau_difference_sigmas"] = number(s.plateau_difference_sigmas);
      j["plateau_before_recovery"] = s.plateau_before_recovery;
    }
  }
  if (a.steps) {
    j["shear_rate"] = number(d.shear_rate);
    j["step_factor"] = number(d.step_factor);
    j["step_strain"] = number(d.step_strain);
    nlohmann::json steps = nlohmann::json::array();
    for (const RateStep& s : a.steps->steps)
      steps.push_back({{"index", s.index},
                       {"rate", number(s.rate)},
                       {"start_strain", number(s.start_strain)},
                       {"n_samples", s.n_samples},
                       {"initial_eta_r", number(s.initial_eta_r)},
                       {"eta_r", mean_json(s.end.value())},
                       {"transient", number(s.transient)},
                       {"complete", s.complete}});
    j["steps"] = steps;
  }
  return j;
}

std::optional<MeanWithError> protocol_eta_r(const ProtocolAnalysis& a) {
  if (!a.ok()) return std::nullopt;
  if (a.oscillatory) return a.oscillatory->complex_viscosity;
  if (a.reversal) return a.reversal->curve.forward.quantities.eta_r;
  if (a.steps && !a.steps->steps.empty()) return a.steps->steps.front().end.value();
  return std::nullopt;
}

}  // namespace rheo::analysis
