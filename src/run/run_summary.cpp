#include "run/run_summary.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "analysis/quality_flags.h"
#include "analysis/rheology_quantities.h"

namespace rheo {

namespace {
nlohmann::json value_json(const analysis::MeanWithError& v) {
  auto finite_or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; };
  return {{"mean", finite_or_null(v.mean)}, {"std_error", finite_or_null(v.std_error)}};
}
std::optional<double> finite(double x) {
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}
}  // namespace

PointResult summarise_run(const StressSeries& series, const DimensionlessPoint& point,
                          const LammpsSettings& settings) {
  const auto run = analysis::analyse_run(series, settings.shear_rate, settings.fluid_viscosity);
  const auto& q = run.quantities;
  const auto& ss = run.steady_state;

  PointResult result;
  result.eta_r = finite(q.eta_r.mean);
  result.eta_r_err = finite(q.eta_r.std_error);
  result.n_samples = static_cast<std::int64_t>(ss.n_retained);
  result.steady_from_strain = finite(ss.cut_strain);
  // Overlap is not recorded by the shear run yet, so soft_contacts cannot be raised here.
  result.quality_flags = analysis::to_string(analysis::quality_flags(
      ss, std::nullopt, point.stokes_number, settings.realised_a_over_L));

  nlohmann::json record = {
      {"eta_r", value_json(q.eta_r)},
      {"pressure", value_json(q.pressure)},
      {"eta_n", value_json(q.eta_n)},
      {"n1", value_json(q.n1)},
      {"n2", value_json(q.n2)},
      {"mu_m", value_json(q.mu_m)},
      {"viscous_number", value_json(q.viscous_number)},
      {"steady_state",
       {{"cut_index", ss.cut_index},
        {"cut_strain", ss.cut_strain},
        {"cut_at_limit", ss.cut_at_limit},
        {"n_retained", ss.n_retained},
        {"statistical_inefficiency", ss.statistical_inefficiency},
        {"n_effective", ss.n_effective},
        {"correlation_strain", ss.correlation_strain},
        {"trend_slope", ss.trend_slope},
        {"trend_slope_error", ss.trend_slope_error},
        {"no_plateau", ss.no_plateau},
        {"no_plateau_reason", ss.no_plateau_reason}}}};
  result.analysis_json = record.dump();
  return result;
}

}  // namespace rheo
