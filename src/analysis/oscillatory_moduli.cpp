#include "analysis/oscillatory_moduli.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/harmonic_fit.h"

namespace rheo::analysis {

namespace {

OscillatoryAnalysis failure(std::string message) {
  OscillatoryAnalysis a;
  a.error = std::move(message);
  return a;
}

std::string check_input(const std::vector<double>& time, const std::vector<double>& stress,
                        const OscillatoryProtocol& p, const OscillatoryOptions& o) {
  if (o.max_harmonic < 3) return "max_harmonic must be at least 3";
  if (o.min_samples_per_cycle < 7)
    return "min_samples_per_cycle must be at least 7 (harmonics up to 3)";
  if (!(o.max_gap_factor >= 1) || !std::isfinite(o.max_gap_factor))
    return "max_gap_factor must be finite and at least 1";
  if (!(o.transient_sigmas > 0) || !std::isfinite(o.transient_sigmas))
    return "transient_sigmas must be finite and positive";
  if (!std::isfinite(p.strain_amplitude) || !(p.strain_amplitude > 0))
    return fmt::format("strain amplitude must be finite and positive (gamma_0 = {})",
                       p.strain_amplitude);
  if (!std::isfinite(p.angular_frequency) || !(p.angular_frequency > 0))
    return fmt::format("angular frequency must be finite and positive (omega = {})",
                       p.angular_frequency);
  if (!std::isfinite(p.phase_origin)) return "phase origin t0 is not finite";
  if (time.size() != stress.size())
    return fmt::format("{} times but {} stresses", time.size(), stress.size());
  if (time.size() < 2) return fmt::format("{} samples: no whole cycle", time.size());
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (!std::isfinite(time[i])) return fmt::format("time of sample {} is not finite", i);
    if (!std::isfinite(stress[i])) return fmt::format("stress of sample {} is not finite", i);
    if (i > 0 && !(time[i] > time[i - 1]))
      return fmt::format("times not strictly increasing at sample {}", i);
  }
  return {};
}

double median_spacing(const std::vector<double>& time) {
  std::vector<double> d(time.size() - 1);
  for (std::size_t i = 0; i + 1 < time.size(); ++i) d[i] = time[i + 1] - time[i];
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

struct CycleSpan {
  long long index = 0;
  std::size_t begin = 0, end = 0;  // sample range [begin, end)
};

// Samples grouped by cycle k = floor((t - t0)/T); a tiny tolerance keeps a sample that
// rounding puts just before a cycle's start in that cycle.
std::vector<CycleSpan> cycle_spans(const std::vector<double>& time, double t0, double period) {
  std::vector<CycleSpan> spans;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const auto k = static_cast<long long>(std::floor((time[i] - t0) / period + 1e-9));
    if (spans.empty() || spans.back().index != k) spans.push_back({k, i, i});
    spans.back().end = i + 1;
  }
  return spans;
}

// Whole: no gap between samples, nor the wrap-around gap (start to first sample plus last
// sample to end), beyond max_gap.
bool is_whole(const CycleSpan& s, const std::vector<double>& time, double start,
              double period, double max_gap) {
  if (time[s.begin] - start + (start + period - time[s.end - 1]) > max_gap) return false;
  for (std::size_t i = s.begin + 1; i < s.end; ++i)
    if (time[i] - time[i - 1] > max_gap) return false;
  return true;
}

CycleModuli cycle_moduli(const CycleSpan& s, double start, const HarmonicFit& fit,
                         const OscillatoryProtocol& p) {
  CycleModuli c;
  c.index = s.index;
  c.start_time = start;
  c.n_samples = s.end - s.begin;
  c.sine = fit.sine;
  c.cosine = fit.cosine;
  const double g0 = p.strain_amplitude, omega = p.angular_frequency;
  c.storage_modulus = fit.sine[1] / g0;
  c.loss_modulus = fit.cosine[1] / g0;
  c.complex_modulus = std::hypot(c.storage_modulus, c.loss_modulus);
  c.phase_angle = std::atan2(c.loss_modulus, c.storage_modulus);
  c.complex_viscosity = c.complex_modulus / omega;
  c.mean_stress = fit.cosine[0];
  const double i1 = std::hypot(fit.sine[1], fit.cosine[1]);
  const std::size_t n_max = fit.sine.size() - 1;
  c.relative_intensity.assign(n_max + 1, 0.0);
  c.relative_intensity[0] = std::abs(fit.cosine[0]) / i1;
  double odd = 0, even = 0;
  for (std::size_t n = 1; n <= n_max; ++n) {
    const double r = std::hypot(fit.sine[n], fit.cosine[n]) / i1;
    c.relative_intensity[n] = r;
    if (n >= 2) (n % 2 ? odd : even) += r * r;
  }
  c.third_relative_intensity = c.relative_intensity[3];
  c.odd_harmonic_share = std::sqrt(odd);
  c.even_harmonic_share = std::sqrt(even);
  c.e3 = -fit.sine[3] / g0;
  c.v3 = fit.cosine[3] / (g0 * omega);
  c.residual_rms = fit.residual_rms;
  return c;
}

template <typename Get>
CycleStatistic statistic_of(const std::vector<CycleModuli>& cycles, std::size_t from, Get get) {
  std::vector<double> v;
  for (std::size_t i = from; i < cycles.size(); ++i) v.push_back(get(cycles[i]));
  return cycle_statistic(v);
}

SteadyModuli steady_moduli(const std::vector<CycleModuli>& cycles, std::size_t from,
                           std::size_t n_max) {
  SteadyModuli m;
  m.storage_modulus = statistic_of(cycles, from, [](auto& c) { return c.storage_modulus; });
  m.loss_modulus = statistic_of(cycles, from, [](auto& c) { return c.loss_modulus; });
  m.complex_modulus = statistic_of(cycles, from, [](auto& c) { return c.complex_modulus; });
  m.phase_angle = statistic_of(cycles, from, [](auto& c) { return c.phase_angle; });
  m.complex_viscosity = statistic_of(cycles, from, [](auto& c) { return c.complex_viscosity; });
  m.mean_stress = statistic_of(cycles, from, [](auto& c) { return c.mean_stress; });
  m.third_relative_intensity =
      statistic_of(cycles, from, [](auto& c) { return c.third_relative_intensity; });
  m.odd_harmonic_share = statistic_of(cycles, from, [](auto& c) { return c.odd_harmonic_share; });
  m.even_harmonic_share =
      statistic_of(cycles, from, [](auto& c) { return c.even_harmonic_share; });
  m.e3 = statistic_of(cycles, from, [](auto& c) { return c.e3; });
  m.v3 = statistic_of(cycles, from, [](auto& c) { return c.v3; });

  std::vector<double> a(n_max + 1, 0.0), b(n_max + 1, 0.0);
  for (std::size_t i = from; i < cycles.size(); ++i)
    for (std::size_t n = 0; n <= n_max; ++n) {
      a[n] += cycles[i].sine[n];
      b[n] += cycles[i].cosine[n];
    }
  const double i1 = std::hypot(a[1], b[1]);
  for (std::size_t n = 2; n <= n_max; ++n) {
    HarmonicStatistic h;
    h.order = n;
    h.relative_intensity =
        statistic_of(cycles, from, [n](auto& c) { return c.relative_intensity[n]; });
    h.coherent_relative_intensity = std::hypot(a[n], b[n]) / i1;
    m.harmonics.push_back(h);
  }
  return m;
}

}  // namespace

OscillatoryAnalysis analyse_oscillation(const std::vector<double>& time,
                                        const std::vector<double>& shear_stress,
                                        const OscillatoryProtocol& protocol,
                                        const OscillatoryOptions& options) {
  if (std::string e = check_input(time, shear_stress, protocol, options); !e.empty())
    return failure(e);
  OscillatoryAnalysis a;
  a.period = 2 * M_PI / protocol.angular_frequency;
  const double h = median_spacing(time);
  const double per_cycle = a.period / h;
  if (per_cycle < static_cast<double>(options.min_samples_per_cycle))
    return failure(fmt::format("too few samples per cycle: T / dt = {:.3g}, at least {} needed",
                               per_cycle, options.min_samples_per_cycle));

  const double max_gap = options.max_gap_factor * h;
  std::vector<CycleSpan> whole;
  for (const CycleSpan& s : cycle_spans(time, protocol.phase_origin, a.period)) {
    const double start = protocol.phase_origin + static_cast<double>(s.index) * a.period;
    if (s.end - s.begin >= options.min_samples_per_cycle &&
        is_whole(s, time, start, a.period, max_gap))
      whole.push_back(s);
    else
      ++a.n_partial_cycles;
  }
  if (whole.empty())
    return failure(fmt::format(
        "no whole cycle: the series spans {:.3g} periods (T = {:.6g}) with no gap over {:.3g}",
        (time.back() - time.front()) / a.period, a.period, max_gap));

  // The same harmonics in every cycle, all strictly below the Nyquist order N/2 of the
  // most sparsely sampled one.
  std::size_t n_min = whole.front().end - whole.front().begin;
  for (const CycleSpan& s : whole) n_min = std::min(n_min, s.end - s.begin);
  a.max_harmonic = std::min(options.max_harmonic, (n_min - 1) / 2);

  std::vector<double> phase;
  for (const CycleSpan& s : whole) {
    const double start = protocol.phase_origin + static_cast<double>(s.index) * a.period;
    phase.clear();
    for (std::size_t i = s.begin; i < s.end; ++i)
      phase.push_back(protocol.angular_frequency * (time[i] - start));
    const HarmonicFit fit =
        fit_harmonics(phase.data(), shear_stress.data() + s.begin, phase.size(), a.max_harmonic);
    if (!fit.ok)
      return failure(fmt::format("cycle {}: its {} samples do not resolve harmonics up to {}",
                                 s.index, phase.size(), a.max_harmonic));
    if (!(std::hypot(fit.sine[1], fit.cosine[1]) > 0))
      return failure(fmt::format(
          "cycle {}: no first harmonic in the stress (I_1 = 0): moduli ratios undefined",
          s.index));
    a.cycles.push_back(cycle_moduli(s, start, fit, protocol));
  }

  // Transient cycles from G' and G''. The floor (1e-9 of the mean |G*|) keeps round-off
  // differences between the identical cycles of an exact signal from counting.
  std::vector<double> g1, g2;
  double mean_modulus = 0;
  for (const CycleModuli& c : a.cycles) {
    g1.push_back(c.storage_modulus);
    g2.push_back(c.loss_modulus);
    mean_modulus += c.complex_modulus / static_cast<double>(a.cycles.size());
  }
  const TransientCycles t =
      leading_transient_cycles({g1, g2}, options.transient_sigmas, 1e-9 * mean_modulus);
  a.n_transient = t.n_dropped;
  a.transient_at_limit = t.at_limit && a.cycles.size() > 2;
  a.n_steady = a.cycles.size() - a.n_transient;
  a.few_steady_cycles = a.n_steady < options.min_steady_cycles;
  a.steady = steady_moduli(a.cycles, a.n_transient, a.max_harmonic);
  return a;
}

OscillatoryAnalysis analyse_oscillation(const StressSeries& series,
                                        const OscillatoryProtocol& protocol,
                                        const OscillatoryOptions& options) {
  std::vector<double> time, stress;
  for (const StressSample& s : series.samples) {
    time.push_back(s.time);
    stress.push_back(-s.pressure[3]);  // sigma_xy = -P_xy
  }
  return analyse_oscillation(time, stress, protocol, options);
}

}  // namespace rheo::analysis
