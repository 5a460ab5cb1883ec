// `rheo-campaign series --db PATH --point HASH [--plot FILE] [--cycle K]`: eta_r against
// strain of the done run of one point (the seed's Fig. 1(e)), re-analysed from its stored
// samples: where the steady state starts, its mean and error, the flags, and a coarse
// strain profile. Protocol points (oscillatory, reversal, steps): protocol_series.h.
// The point and its stored averages are read through store/stored_point.h.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/analysis_record.h"
#include "analysis/gnuplot_figure.h"
#include "analysis/plots.h"
#include "analysis/rheology_quantities.h"
#include "analysis/value_format.h"
#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/protocol_series.h"
#include "common/input_error.h"
#include "store/db_path.h"
#include "store/results_store.h"
#include "store/protocol_runs.h"
#include "store/stored_point.h"

namespace rheo::cli {
namespace {

// Strain profile in `bins` equal strain windows: window, samples, mean eta_r.
std::string strain_profile(const std::vector<double>& strain, const std::vector<double>& eta_r,
                           double cut_strain, int bins) {
  const double lo = strain.front(), hi = strain.back();
  if (!(hi > lo)) return "";
  std::string out = "  strain window     samples   mean eta_r\n";
  std::size_t i = 0;
  for (int b = 0; b < bins; ++b) {
    const double from = lo + (hi - lo) * b / bins, to = lo + (hi - lo) * (b + 1) / bins;
    double sum = 0;
    std::size_t n = 0;
    for (; i < strain.size() && (strain[i] < to || b == bins - 1); ++i, ++n) sum += eta_r[i];
    out += fmt::format("  {:6.3f} - {:6.3f}  {:>8}   {:>10}{}\n", from, to, n,
                       n ? fmt::format("{:.4g}", sum / n) : std::string("-"),
                       cut_strain < to && cut_strain >= from ? "   <- steady state from here" : "");
  }
  return out;
}

}  // namespace

int series_command(const SeriesArgs& args) {
  check_existing_db_path(args.db_path);
  std::string prefix = args.point_hash;
  std::transform(prefix.begin(), prefix.end(), prefix.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (prefix.empty() || prefix.size() > 16 ||
      !std::all_of(prefix.begin(), prefix.end(),
                   [](unsigned char c) { return std::isxdigit(c) != 0; })) {
    throw InputError("--point", args.point_hash,
                     "a point hash is up to 16 hexadecimal digits (see `query --sql "
                     "\"SELECT point_hash, phi FROM results\"`)");
  }
  if (!args.plot.empty()) {
    check_output_file("--plot", args.plot);
    try {
      analysis::gnuplot_terminal_for(args.plot);
    } catch (const std::invalid_argument&) {
      throw InputError("--plot", args.plot, "use a .png, .svg or .pdf file name");
    }
  }

  const auto store = ResultsStore::open_read_only(args.db_path);
  const std::vector<StoredPoint> points = points_by_hash_prefix(store, prefix);
  if (points.empty()) {
    throw InputError("--point", args.point_hash, "no such point in " + args.db_path);
  }
  if (points.size() > 1) {
    std::string list;
    for (const auto& p : points) list += (list.empty() ? "" : ", ") + p.hash;
    throw InputError("--point", args.point_hash, "ambiguous prefix: " + list);
  }
  const StoredPoint& point = points.front();
  const std::string& hash = point.hash;
  const double phi = point.phi, shear_rate = point.shear_rate, eta_f = point.fluid_viscosity;
  if (!point.done_run) {
    const std::string& latest = point.latest_status;
    throw InputError("--point", args.point_hash,
                     "has no done run (latest run: " + (latest.empty() ? "none" : latest) + ")");
  }
  const std::int64_t id = *point.done_run;
  const auto stored = stored_run_averages(store, id);
  const std::string flags = stored ? stored->quality_flags : "";

  const StressSeries series = store.stress_series(id);
  if (series.samples.empty()) {
    throw std::runtime_error("run " + std::to_string(id) + " of point " + hash +
                             " has no stored samples");
  }
  // Oscillatory, reversal and step points: their own report (protocol_series.h).
  const auto description =
      analysis::protocol_description_from_json(stored_point_json(store, hash).value_or("{}"),
                                               shear_rate);
  if (description.protocol != ShearProtocol::steady)
    return protocol_series(args, point, id, series, description, stored);
  if (args.cycle >= 0)
    throw InputError("--cycle", std::to_string(args.cycle),
                     "only oscillatory points have cycles (this one is steady)");
  // What the rheometer held, as stored with the analysis (rate control if not recorded).
  analysis::RunControl control;
  control.shear_rate = shear_rate;
  control.volume_fraction = phi;
  if (stored && !stored->analysis_json.empty())
    control = analysis::run_rheology_from_json(stored->analysis_json, shear_rate, eta_f).control;
  // A continued point (start "continue") was analysed without the minimum transient.
  const auto point_json = nlohmann::json::parse(stored_point_json(store, hash).value_or("{}"),
                                                nullptr, false);
  const auto run = analysis::analyse_run(
      series, control, eta_f,
      analysis::steady_state_options(point_json.is_object() &&
                                     point_json.contains("continues_from")));
  const auto& ss = run.steady_state;
  // Under fix rheo/control each sample has its own strain and rate.
  std::vector<double> strain, eta_r;
  for (const StressSample& s : series.samples) {
    strain.push_back(rheo::sample_strain(s, shear_rate));
    eta_r.push_back(-s.pressure[3] /
                    (eta_f * (std::isfinite(s.shear_rate) ? s.shear_rate : shear_rate)));
  }

  fmt::print("point {} (campaign {}), phi = {:.4g}, run {}: {} samples, strain {:.4g} to {:.4g}\n",
             hash, point.campaigns, phi, id, strain.size(), strain.front(), strain.back());
  fmt::print("steady state from strain {:.4g} (sample {}{})\n", ss.cut_strain, ss.cut_index,
             ss.cut_at_limit ? ", at the limit of the MSER search" : "");
  fmt::print("eta_r = {} (1 s.e.) over {} samples: {:.3g} independent, correlation strain {:.3g}\n",
             analysis::format_with_error(ss.mean, ss.std_error), ss.n_retained, ss.n_effective,
             ss.correlation_strain);
  fmt::print("drift after the cut: d eta_r / d strain = {}\n",
             analysis::format_with_error(ss.trend_slope, ss.trend_slope_error));
  fmt::print("flags: {}{}{}\n", flags.empty() ? "none" : flags,
             ss.no_plateau ? " (no plateau: " + ss.no_plateau_reason + ")" : "",
             ss.error_uncertain ? " (error uncertain: " + ss.error_uncertain_reason + ")" : "");
  if (stored) {
    const double stored_eta = stored->eta_r;
    if (std::isfinite(stored_eta) && std::abs(stored_eta - ss.mean) > 1e-9 * std::abs(ss.mean)) {
      fmt::print("note: the stored eta_r ({}) differs from this re-analysis: it was analysed "
                 "by another version\n",
                 analysis::format_with_error(stored_eta, stored->eta_r_err));
    }
  }
  fmt::print("\n{}", strain_profile(strain, eta_r, ss.cut_strain, 10));

  if (!args.plot.empty()) {
    analysis::PlotOptions options;
    options.title = fmt::format("point {}, φ = {:.4g}", hash, phi);
    analysis::plot_strain_series(strain, eta_r, ss, args.plot, options);
    fmt::print("\nwrote plot: {}\n", args.plot);
  }
  return 0;
}

}  // namespace rheo::cli
