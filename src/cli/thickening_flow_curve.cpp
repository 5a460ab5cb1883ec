#include "cli/thickening_flow_curve.h"

#include <fmt/format.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "analysis/flow_curve_rows.h"
#include "analysis/point_keys.h"
#include "analysis/thickening_plots.h"
#include "analysis/thickening_report.h"
#include "cli/output_file.h"
#include "cli/selection_option.h"
#include "common/input_error.h"
#include "store/thickening_runs.h"

namespace rheo::cli {
namespace {

namespace fs = std::filesystem;

// A thickening campaign varies phi and sigma/sigma* (and with it, the control mode's own
// ratio key); anything else differing is worth a warning.
std::vector<std::string> thickening_warnings(const FlowCurveSelection& selection) {
  static const std::set<std::string> varied = {"phi", "stress_ratio", "rate_ratio", "control"};
  std::vector<std::string> curve_keys;
  for (const auto& [hash, key] : selection.curve_key_of) curve_keys.push_back(key);
  std::string list;
  for (const auto& k : analysis::differing_keys(curve_keys))
    if (!varied.count(k)) list += (list.empty() ? "" : ", ") + k;
  std::vector<std::string> warnings;
  if (!list.empty())
    warnings.push_back("the selected points differ in more than phi and sigma/sigma* (" + list +
                       "): they are fitted as one campaign; select one with --campaign or "
                       "--where");
  for (const auto& [status, n] : selection.not_done)
    warnings.push_back(fmt::format("{} {} point(s) not shown (only done points are)", n, status));
  return warnings;
}

// --plot F: F itself, then F_rate, F_state and F_friction next to it.
fs::path companion(const fs::path& plot, const char* suffix) {
  return plot.parent_path() / (plot.stem().string() + suffix + plot.extension().string());
}

// The figures, listed in report->files; the error that stopped them, empty when none did.
// A figure with nothing to draw is a warning.
std::string write_figures(const FlowCurveArgs& args, analysis::ThickeningReport* report) {
  analysis::PlotOptions options;
  if (!args.campaign.empty()) options.title = "campaign " + args.campaign;
  const analysis::WyartCatesFit* fit = &report->fit;
  bool fractions = false;
  for (const auto& r : report->rows) fractions = fractions || std::isfinite(r.frictional_fraction);
  const auto attempt = [&](const char* key, const fs::path& path, const auto& draw) {
    try {
      draw(path);
      report->files[key] = path.string();
    } catch (const std::invalid_argument& e) {
      report->warnings.push_back(fmt::format("no {} figure: {}", key, e.what()));
    }
  };
  try {
    const fs::path plot(args.plot);
    attempt("plot", plot, [&](const fs::path& p) {
      analysis::plot_thickening_viscosity(report->rows, fit, p, options);
    });
    attempt("plot_rate", companion(plot, "_rate"), [&](const fs::path& p) {
      analysis::plot_thickening_rate(report->rows, fit, p, options);
    });
    attempt("plot_state", companion(plot, "_state"), [&](const fs::path& p) {
      analysis::plot_thickening_state(report->rows, fit, &report->onset, p, options);
    });
    if (fractions)
      attempt("plot_friction", companion(plot, "_friction"), [&](const fs::path& p) {
        analysis::plot_frictional_fraction(report->rows, fit, p, options);
      });
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

std::optional<int> thickening_flow_curve(const FlowCurveArgs& args, const ResultsStore& store,
                                         const FlowCurveSelection& selection) {
  const auto stored = stored_friction(store, selected_point_hashes(selection));

  std::set<std::string> models;
  for (const auto& [hash, f] : stored) models.insert(f.model);
  if (models.empty() || (models.size() == 1 && *models.begin() == "constant"))
    return std::nullopt;
  if (models.size() > 1) {
    std::string list;
    for (const auto& m : models) list += (list.empty() ? "" : ", ") + m;
    throw InputError(selection_field(args), selection_value(args),
                     "the selected points mix friction models (" + list +
                         "): select one friction model with --campaign or --where");
  }
  for (const auto& [hash, f] : stored)
    if (f.control == ControlMode::pressure)
      throw InputError(selection_field(args), selection_value(args),
                       "pressure-controlled points have no stress-activated friction");
  if (!args.csv.empty())
    throw InputError("--csv", args.csv, "no CSV table for shear thickening campaigns (use --json)");
  const auto law = analysis::parse_wyart_cates_law(args.law);
  if (!law) throw InputError("--law", args.law, "use maron-pierce or unit-amplitude");
  if (!args.plot.empty())
    for (const char* suffix : {"_rate", "_state", "_friction"})
      check_output_file("--plot", companion(args.plot, suffix).string());

  analysis::ThickeningReport report;
  report.friction_model = *models.begin();
  report.db_path = args.db_path;
  report.campaign = args.campaign;
  report.where = args.where;
  report.include_flagged = args.include_flagged;
  report.n_runs = selection.runs.size();
  report.warnings = thickening_warnings(selection);
  std::map<std::string, analysis::PointFriction> friction;
  for (const auto& [hash, f] : stored)
    friction[hash] = {f.ratio, f.onset_stress, f.frictional_fraction};
  for (const auto& point : analysis::group_replicas(selection.runs))
    report.rows.push_back(analysis::thickening_row(point, friction));
  analysis::analyse_thickening(&report, *law);

  const std::string file_error =
      args.plot.empty() || report.rows.empty() ? "" : write_figures(args, &report);
  if (args.json) {
    fmt::print("{}\n", analysis::thickening_json(report).dump(2));
    for (const auto& w : report.warnings) fmt::print(stderr, "flow-curve: warning: {}\n", w);
  } else {
    fmt::print("{}", analysis::thickening_text(report));
  }
  if (file_error.empty()) return 0;
  fmt::print(stderr, "flow-curve: error: an output file was not written: {}\n", file_error);
  return 1;
}

}  // namespace rheo::cli
