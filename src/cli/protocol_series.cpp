#include "cli/protocol_series.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "analysis/protocol_plots.h"
#include "analysis/protocol_report.h"
#include "analysis/value_format.h"
#include "common/input_error.h"

namespace rheo::cli {
namespace {

using analysis::format_with_error;
constexpr double kDegrees = 180.0 / M_PI;

std::string cell(const analysis::MeanWithError& m) { return format_with_error(m.mean, m.std_error); }

// Mean eta_r in `bins` equal windows of x.
std::string profile(const std::vector<double>& x, const std::vector<double>& y,
                    const char* x_name, int bins) {
  if (x.size() < 2 || !(x.back() > x.front())) return "";
  std::string out = fmt::format("  {:<17}  {:>8}   mean eta_r\n", x_name, "samples");
  std::size_t i = 0;
  const double lo = x.front(), hi = x.back();
  for (int b = 0; b < bins; ++b) {
    const double from = lo + (hi - lo) * b / bins, to = lo + (hi - lo) * (b + 1) / bins;
    double sum = 0;
    std::size_t n = 0;
    for (; i < x.size() && (x[i] < to || b == bins - 1); ++i, ++n) sum += y[i];
    out += fmt::format("  {:7.3f} - {:7.3f}  {:>8}   {}\n", from, to, n,
                       n ? fmt::format("{:.4g}", sum / n) : std::string("-"));
  }
  return out;
}

void stored_note(const std::optional<StoredRunAverages>& stored,
                 const std::optional<analysis::MeanWithError>& main, const char* what) {
  if (!stored || !main || !std::isfinite(stored->eta_r)) return;
  if (std::abs(stored->eta_r - main->mean) > 1e-9 * std::abs(main->mean))
    fmt::print("note: the stored eta_r ({}) is not this re-analysis's {} ({})\n",
               format_with_error(stored->eta_r, stored->eta_r_err), what, cell(*main));
}

int oscillatory(const SeriesArgs& args, const StoredPoint& point, const StressSeries& series,
                const analysis::ProtocolAnalysis& a,
                const std::optional<StoredRunAverages>& stored) {
  const analysis::OscillatoryResult& r = *a.oscillatory;
  const analysis::OscillatoryAnalysis& m = r.moduli;
  const auto& d = a.description;
  // The cycle drawn: --cycle K, else the last whole one.
  const analysis::CycleModuli* drawn = &m.cycles.back();
  if (args.cycle >= 0) {
    drawn = nullptr;
    for (const auto& c : m.cycles)
      if (c.index == args.cycle) drawn = &c;
    if (!drawn)
      throw InputError("--cycle", std::to_string(args.cycle),
                       fmt::format("not a whole cycle of the series (whole cycles: {} to {})",
                                   m.cycles.front().index, m.cycles.back().index));
  }
  fmt::print("oscillatory shear: gamma_0 = {:.4g}, omega = {:.4g} (period {:.6g}); {} whole "
             "cycles, {} transient, {} steady{}{}\n",
             d.strain_amplitude, d.angular_frequency, m.period, m.cycles.size(), m.n_transient,
             m.n_steady, m.few_steady_cycles ? " (few_steady_cycles)" : "",
             m.transient_at_limit ? " (transient_at_limit)" : "");
  fmt::print("steady cycles (G', G'' in units of eta_f omega = {:.4g}; |eta*| in eta_f; "
             "+- 1 s.e.):\n", r.modulus_unit);
  fmt::print("  G'/(eta_f w) = {}, G''/(eta_f w) = {}, |eta*|/eta_f = {}, delta = {} deg\n",
             cell(r.storage), cell(r.loss), cell(r.complex_viscosity),
             cell(r.phase_angle_degrees));
  fmt::print("  I3/I1 = {}, odd share = {}, even share = {} (harmonics up to {})\n",
             cell(r.third_harmonic), cell(r.odd_harmonic_share), cell(r.even_harmonic_share),
             m.max_harmonic);
  stored_note(stored, r.complex_viscosity, "|eta*|/eta_f");
  fmt::print("\n  {:>5}  {:>12}  {:>7}  {:>12}  {:>13}  {:>12}  {:>11}  {:>9}\n", "cycle",
             "start time", "samples", "G'/(eta_f w)", "G''/(eta_f w)", "|eta*|/eta_f",
             "delta (deg)", "I3/I1");
  for (std::size_t k = 0; k < m.cycles.size(); ++k) {
    const auto& c = m.cycles[k];
    fmt::print("  {:>5}  {:>12.6g}  {:>7}  {:>12.5g}  {:>13.5g}  {:>12.5g}  {:>11.4g}  "
               "{:>9.3g}{}{}\n",
               c.index, c.start_time, c.n_samples, c.storage_modulus / r.modulus_unit,
               c.loss_modulus / r.modulus_unit, c.complex_viscosity / a.eta_f,
               c.phase_angle * kDegrees, c.third_relative_intensity,
               k < m.n_transient ? "  transient" : "",
               !args.plot.empty() && &c == drawn ? "  <- drawn" : "");
  }
  if (args.plot.empty()) return 0;

  analysis::LissajousCycle cycle;
  cycle.strain_amplitude = d.strain_amplitude;
  cycle.angular_frequency = d.angular_frequency;
  cycle.eta_f = a.eta_f;
  cycle.storage_modulus = drawn->storage_modulus;
  cycle.loss_modulus = drawn->loss_modulus;
  cycle.index = drawn->index;
  const double g0 = d.strain_amplitude, w = d.angular_frequency;
  for (const StressSample& s : series.samples) {
    if (s.time < drawn->start_time - 1e-9 * m.period ||
        s.time >= drawn->start_time + m.period * (1 - 1e-9))
      continue;
    cycle.strain.push_back(std::isfinite(s.strain) ? s.strain : g0 * std::sin(w * s.time));
    cycle.shear_rate.push_back(std::isfinite(s.shear_rate) ? s.shear_rate
                                                           : g0 * w * std::cos(w * s.time));
    cycle.shear_stress.push_back(-s.pressure[3]);
  }
  analysis::PlotOptions options;
  options.title = fmt::format("point {}, φ = {:.4g}, γ₀ = {:.4g}", point.hash, point.phi, g0);
  analysis::plot_lissajous(cycle, args.plot, options);
  fmt::print("\nwrote plot (elastic and viscous Lissajous figures of cycle {}): {}\n",
             drawn->index, args.plot);
  return 0;
}

int reversal(const SeriesArgs& args, const StoredPoint& point,
             const analysis::ProtocolAnalysis& a,
             const std::optional<StoredRunAverages>& stored) {
  const analysis::ReversalResult& r = *a.reversal;
  const auto& ss = r.curve.forward.steady_state;
  fmt::print("shear reversal after gamma_1 = {:.4g} at rate {:.4g}\n",
             a.description.reversal_strain, a.description.shear_rate);
  fmt::print("forward: eta_r = {} (1 s.e.), steady from strain {:.4g}, {} samples{}{}\n",
             cell(r.curve.forward.quantities.eta_r), ss.cut_strain, ss.n_retained,
             ss.no_plateau ? " (no plateau: " + ss.no_plateau_reason + ")" : "",
             ss.error_uncertain ? " (error uncertain: " + ss.error_uncertain_reason + ")" : "");
  stored_note(stored, r.curve.forward.quantities.eta_r, "forward eta_r");
  const analysis::ReversalResponse& s = r.response;
  if (!s.ok()) {
    fmt::print("after the reversal: not analysed: {}\n", s.error);
  } else {
    fmt::print("after the reversal ({} samples to strain {:.4g}):\n", s.strain.size(),
               s.strain.back());
    fmt::print("  minimum eta_r = {} at strain {}\n", cell(s.minimum), cell(s.minimum_strain));
    fmt::print("  recovery to {:.4g} ({:.2g} x forward): {}\n", s.recovery_threshold,
               s.recovery_threshold / r.curve.forward.quantities.eta_r.mean,
               s.n_recovered ? "at strain " + cell(s.recovery_strain) : "not recovered");
    fmt::print("  plateau from strain {:.4g}: eta_r = {}; plateau - forward = {} ({:+.1f} "
               "sigma){}\n", s.plateau_start, cell(s.plateau),
               format_with_error(s.plateau_difference, s.plateau_difference_error),
               s.plateau_difference_sigmas,
               s.plateau_before_recovery ? " (recovered only after the plateau start)" : "");
  }
  fmt::print("\n{}", profile(r.curve.strain, r.curve.eta_r, "strain since rev.", 10));
  if (args.plot.empty()) return 0;
  analysis::PlotOptions options;
  options.title = fmt::format("point {}, φ = {:.4g}", point.hash, point.phi);
  analysis::plot_strain_curves({{"after the reversal", r.curve.strain, r.curve.eta_r, {},
                                 r.curve.forward.quantities.eta_r.mean}},
                               "strain since the reversal", args.plot, options);
  fmt::print("\nwrote plot: {}\n", args.plot);
  return 0;
}

int steps(const SeriesArgs& args, const StoredPoint& point, const StressSeries& series,
          const analysis::ProtocolAnalysis& a) {
  analysis::ProtocolRun run;
  run.point_hash = point.hash;
  run.phi = point.phi;
  run.analysis = a;
  fmt::print("{}", analysis::steps_text({run}));
  if (args.plot.empty()) return 0;
  std::vector<double> strain, eta_r;
  for (const StressSample& s : series.samples) {
    const auto p = analysis::step_position(a.description, s.time);
    const double gdot = std::isfinite(s.shear_rate) && s.shear_rate != 0 ? s.shear_rate : p.rate;
    strain.push_back(p.path_strain);
    eta_r.push_back(-s.pressure[3] / (a.eta_f * gdot));
  }
  analysis::PlotOptions options;
  options.title = fmt::format("point {}, φ = {:.4g}", point.hash, point.phi);
  analysis::plot_strain_curves({{"instantaneous", strain, eta_r, {}, NAN}},
                               "path strain ∫|γ̇|dt", args.plot, options);
  fmt::print("\nwrote plot: {}\n", args.plot);
  return 0;
}

}  // namespace

int protocol_series(const SeriesArgs& args, const StoredPoint& point, std::int64_t run_id,
                    const StressSeries& series, const analysis::ProtocolDescription& description,
                    const std::optional<StoredRunAverages>& stored) {
  if (args.cycle >= 0 && description.protocol != ShearProtocol::oscillatory)
    throw InputError("--cycle", std::to_string(args.cycle),
                     std::string("only oscillatory points have cycles (this one is ") +
                         to_string(description.protocol) + ")");
  const auto a = analysis::analyse_protocol(series, description, point.fluid_viscosity);
  fmt::print("point {} (campaign {}), phi = {:.4g}, run {}: {} {} samples, time {:.6g} to "
             "{:.6g}\n",
             point.hash, point.campaigns, point.phi, run_id, series.samples.size(),
             to_string(description.protocol), series.samples.front().time,
             series.samples.back().time);
  fmt::print("flags: {}\n", !stored || stored->quality_flags.empty() ? std::string("none")
                                                                      : stored->quality_flags);
  if (!a.ok()) {
    fmt::print(stderr, "series: error: the {} run cannot be analysed: {}\n",
               to_string(description.protocol), a.error);
    return 1;
  }
  if (a.oscillatory) return oscillatory(args, point, series, a, stored);
  if (a.reversal) return reversal(args, point, a, stored);
  return steps(args, point, series, a);
}

}  // namespace rheo::cli
