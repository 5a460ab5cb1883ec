#include "run/run_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "analysis/analysis_record.h"
#include "analysis/protocol_analysis.h"
#include "analysis/quality_flags.h"
#include "analysis/rheology_quantities.h"
#include "render/point_folder.h"

namespace rheo {

namespace {
constexpr double kMaxNegativeStressFraction = 0.05;
std::optional<double> finite(double x) {
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}
}  // namespace

std::optional<std::string> instability_reason(const StressSeries& series,
                                              const LammpsSettings& settings) {
  const double limit = settings.k_n / (settings.radius_small * settings.radius_small);
  for (const auto& sample : series.samples) {
    for (std::size_t k = 0; k < 6; ++k) {
      const double p = sample.pressure[k];
      if (!std::isfinite(p) || std::abs(p) > limit) {
        return fmt::format("numerically unstable: stress component {} = {} at step {} "
                           "(strain {:.4g}) is {}; timestep {} vs stability limit {:.3g}",
                           k + 1, p, sample.step, sample.time * settings.shear_rate,
                           std::isfinite(p) ? fmt::format("above k_n/a^2 = {:g}", limit)
                                            : std::string("not finite"),
                           settings.timestep, settings.stability_timestep);
      }
    }
  }
  // All forces but the contact springs dissipate, so a sheared suspension takes up work:
  // its shear stress stays positive. An integrator that pumps energy (a timestep beyond
  // the lubrication limit, docs/numerics.md) makes it change sign; stable runs of the
  // timestep scan never had a negative sample after the first 10 % of the strain. Short
  // runs are still in the start-up transient, where contacts made by the creation stage
  // unload elastically and the stress may change sign: the check skips the first strain
  // unit, or the first half of a shorter run. Under a protocol the stress's sign is taken
  // against the rate's (a reversal turns both); an oscillation's elastic part takes work
  // back in every cycle, so it has no such test.
  if (settings.protocol == ShearProtocol::oscillatory) return std::nullopt;
  const std::size_t n = series.samples.size();
  const double total_strain = n > 0 ? series.samples.back().time * settings.shear_rate : 0;
  const double skip_strain = std::min(1.0, 0.5 * total_strain);
  std::size_t skip = 0;
  while (skip < n && series.samples[skip].time * settings.shear_rate < skip_strain) ++skip;
  std::size_t negative = 0;
  for (std::size_t i = skip; i < n; ++i) {
    const double rate = series.samples[i].shear_rate;
    const double sign = std::isfinite(rate) && rate < 0 ? -1 : 1;
    negative += sign * series.samples[i].pressure[3] > 0;
  }
  const double fraction = n > skip ? static_cast<double>(negative) / (n - skip) : 0;
  if (n - skip >= 20 && fraction > kMaxNegativeStressFraction) {
    return fmt::format("numerically unstable: the shear stress is negative in {:.0f} % of "
                       "the samples (a stable run stays positive); timestep {} vs "
                       "stability limit {:.3g}",
                       100 * fraction, settings.timestep, settings.stability_timestep);
  }
  return std::nullopt;
}

void attach_worker_records(PointResult& result, const std::string& point_dir) {
  nlohmann::json record = nlohmann::json::parse(result.analysis_json, nullptr, false);
  if (record.is_discarded()) return;
  // control.json goes under "controller": "control" is the analysis's own (its RunControl).
  const std::pair<const char*, const char*> records[] = {
      {kCreationRecordFile, "creation"}, {kStopRecordFile, "stop"},
      {kControlRecordFile, "controller"}, {kApproachRecordFile, "approach"}};
  for (const auto& [file, key] : records) {
    std::ifstream in(std::filesystem::path(point_dir) / file);
    if (!in) continue;
    const auto value = nlohmann::json::parse(in, nullptr, false);
    if (!value.is_discarded()) record[key] = value;
  }
  // A flow that arrested under imposed stress (control.json) is flagged, never averaged.
  if (record.contains("controller") &&
      record["controller"].value("status", "") == "arrested") {
    auto flags = analysis::parse_quality_flags(result.quality_flags);
    flags.insert(analysis::QualityFlag::kArrested);
    result.quality_flags = analysis::to_string(flags);
  }
  result.analysis_json = record.dump();
}

ContactStatistics contact_statistics(const ParsedLog& run_log, const LammpsSettings& settings) {
  ContactStatistics stats;
  for (auto block = run_log.blocks.rbegin(); block != run_log.blocks.rend(); ++block) {
    const auto overlap = block->column_index("c_contacts[1]");
    const auto pairs = block->column_index("c_contacts[2]");
    if (!overlap || !pairs || block->rows.empty()) continue;
    double overlap_sum = 0, pair_sum = 0;
    const std::size_t first = block->rows.size() / 2;
    for (std::size_t i = first; i < block->rows.size(); ++i) {
      overlap_sum += block->rows[i][*overlap];
      pair_sum += block->rows[i][*pairs];
    }
    const double rows = static_cast<double>(block->rows.size() - first);
    const double n = static_cast<double>(settings.n_large + settings.n_small);
    // No contact at all is a mean overlap of 0: nothing is too soft.
    stats.mean_overlap_over_a = pair_sum > 0 ? overlap_sum / pair_sum / settings.radius_small : 0;
    stats.contact_number = n > 0 ? 2 * pair_sum / rows / n : 0;
    const auto frictional = block->column_index("c_friction[1]");
    const auto touching = block->column_index("c_friction[2]");
    if (frictional && touching) {
      double f = 0, t = 0;
      for (std::size_t i = first; i < block->rows.size(); ++i) {
        f += block->rows[i][*frictional];
        t += block->rows[i][*touching];
      }
      stats.frictional_fraction = t > 0 ? f / t : 0;
    }
    return stats;
  }
  return stats;
}

analysis::RunControl run_control(const DimensionlessPoint& point,
                                 const LammpsSettings& settings) {
  analysis::RunControl control;
  control.mode = settings.control;
  control.volume_fraction = point.phi;
  control.shear_rate = settings.shear_rate;
  if (settings.control == ControlMode::stress) {
    control.shear_rate = settings.stress_rate_scale;
    control.target = settings.target_stress;
  } else if (settings.control == ControlMode::pressure) {
    control.target = settings.target_pressure;
  }
  return control;
}

analysis::SteadyStateOptions steady_state_options(const DimensionlessPoint& point) {
  return analysis::steady_state_options(!point.continues_from.empty());
}

namespace {

// A protocol run (reversal, oscillation, steps): its own analysis (analysis/
// protocol_analysis.h) under analysis_json.protocol, and as the point's eta_r the
// oscillation's |eta*| / eta_f, the reversal's forward steady value or the first step's.
// The flags are a steady point's, with the oscillation's steady cycles (or the reversal's
// forward plateau) for the plateau.
PointResult summarise_protocol_run(const StressSeries& series, const DimensionlessPoint& point,
                                   const LammpsSettings& settings,
                                   const ContactStatistics& contacts) {
  const auto analysis = analysis::analyse_protocol(
      series, analysis::protocol_description(point, settings), settings.fluid_viscosity);
  if (!analysis.ok()) throw std::runtime_error("protocol analysis: " + analysis.error);
  PointResult result;
  if (const auto eta_r = analysis::protocol_eta_r(analysis)) {
    result.eta_r = finite(eta_r->mean);
    result.eta_r_err = finite(eta_r->std_error);
  }
  result.n_samples = static_cast<std::int64_t>(series.samples.size());
  analysis::SteadyStateEstimate settled;
  if (analysis.reversal) settled = analysis.reversal->curve.forward.steady_state;
  if (analysis.oscillatory)
    settled.no_plateau = analysis.oscillatory->moduli.few_steady_cycles ||
                         analysis.oscillatory->moduli.transient_at_limit;
  // The flow's Stokes number at its fastest: gamma_0 omega in an oscillation.
  const double stokes_number = point.protocol == ShearProtocol::oscillatory
                                   ? point.stokes_number * point.strain_amplitude
                                   : point.stokes_number * std::max(1.0, point.step_factor);
  result.quality_flags = analysis::to_string(analysis::quality_flags(
      settled, contacts.mean_overlap_over_a, stokes_number, settings.realised_a_over_L));
  nlohmann::json record;
  record["protocol"] = analysis::protocol_json(analysis);
  record["contacts"] =
      analysis::contacts_json(contacts.mean_overlap_over_a, contacts.contact_number);
  result.analysis_json = record.dump();
  return result;
}

}  // namespace

PointResult summarise_run(const StressSeries& series, const DimensionlessPoint& point,
                          const LammpsSettings& settings, const ContactStatistics& contacts) {
  if (settings.protocol != ShearProtocol::steady)
    return summarise_protocol_run(series, point, settings, contacts);
  const auto run = analysis::analyse_run(series, run_control(point, settings),
                                         settings.fluid_viscosity, steady_state_options(point));
  const auto& q = run.quantities;
  const auto& ss = run.steady_state;

  PointResult result;
  result.eta_r = finite(q.eta_r.mean);
  result.eta_r_err = finite(q.eta_r.std_error);
  result.n_samples = static_cast<std::int64_t>(ss.n_retained);
  result.steady_from_strain = finite(ss.cut_strain);
  // Under imposed stress the flow's Stokes number is the measured rate's.
  const double stokes_number =
      settings.control == ControlMode::stress
          ? point.stress_stokes_number * q.shear_rate.mean / settings.stress_rate_scale
          : point.stokes_number;
  result.quality_flags = analysis::to_string(analysis::quality_flags(
      ss, contacts.mean_overlap_over_a, stokes_number, settings.realised_a_over_L));

  result.analysis_json =
      analysis::analysis_record_json(run, contacts.mean_overlap_over_a, contacts.contact_number);
  if (settings.friction_model != FrictionModel::constant) {
    // What the thickening analysis scales the stress with (docs/analysis.md).
    auto record = nlohmann::json::parse(result.analysis_json);
    record["friction"] = {{"model", to_string(settings.friction_model)},
                          {"onset_stress", settings.onset_stress}};
    if (contacts.frictional_fraction)
      record["friction"]["frictional_fraction"] = *contacts.frictional_fraction;
    result.analysis_json = record.dump();
  }
  return result;
}

}  // namespace rheo
