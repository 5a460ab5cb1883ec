// `rheo-campaign flow-curve --db PATH [--campaign NAME] [--where COND] [--fit MODEL]
// [--plot FILE] [--csv FILE] [--json] [--include-flagged]`: eta_r(phi) of the done points
// (replicas combined), a fit, its record in the database, the table as CSV and figures.
//
// The runs are read on the read-only query path (store/flow_curve_selection.h); --where is
// pasted into it as one parenthesised condition on the `results` view. The store is opened
// read-write only at the end, to record the fit (tables fits, fit_points); a database that
// cannot be written gets a warning and no record.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/analysis_record.h"
#include "analysis/fit_data_from_table.h"
#include "analysis/flow_curve_rows.h"
#include "analysis/flow_curve_table.h"
#include "analysis/gnuplot_figure.h"
#include "analysis/plots.h"
#include "analysis/point_keys.h"
#include "analysis/quality_flags.h"
#include "analysis/value_format.h"
#include "analysis/viscosity_fits.h"
#include "cli/commands.h"
#include "cli/output_file.h"
#include "spec/input_error.h"
#include "store/db_path.h"
#include "store/flow_curve_selection.h"
#include "store/results_store.h"
#include "store/where_condition.h"

namespace rheo::cli {
namespace {

namespace fs = std::filesystem;
using analysis::FitResult;
using analysis::FlowCurvePoint;
using analysis::FlowCurveRow;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Keys of the points' JSON (other than phi, seed, replica) whose values differ: a flow curve
// mixing them is not one curve.
std::vector<std::string> differing_keys(const FlowCurveSelection& s) {
  std::vector<std::string> curve_keys;
  for (const auto& [hash, key] : s.curve_key_of) curve_keys.push_back(key);
  return analysis::differing_keys(curve_keys);
}

// ---- fits ----------------------------------------------------------------------------------

struct Fit {
  FitResult result;
  std::optional<std::int64_t> record_id;
};

std::string model_formula(analysis::FitModel model) {
  switch (model) {
    case analysis::FitModel::kMaronPierce: return "eta_r = A (1 - phi/phi_J)^-2";
    case analysis::FitModel::kFreeExponent: return "eta_r = A (1 - phi/phi_J)^-beta";
    case analysis::FitModel::kBoyerVolumeFraction: return "phi = phi_m / (1 + J^1/2)";
    case analysis::FitModel::kBoyerFriction:
      return "mu_m = mu1 + (mu2 - mu1)/(1 + J0/J) + J + (5/2) phi_m J^1/2";
  }
  return "";
}

nlohmann::json number_json(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

nlohmann::json parameters_json(const FitResult& fit) {
  nlohmann::json parameters = nlohmann::json::object();
  for (std::size_t k = 0; k < fit.parameter_names.size(); ++k) {
    parameters[fit.parameter_names[k]] = {
        {"value", number_json(fit.values[k])},
        {"std_error", number_json(k < fit.std_errors.size() ? fit.std_errors[k] : kNaN)},
        {"fixed", k < fit.fixed.size() && fit.fixed[k]}};
  }
  nlohmann::json covariance = nlohmann::json::array();
  for (const auto& row : fit.covariance) {
    nlohmann::json r = nlohmann::json::array();
    for (double c : row) r.push_back(number_json(c));
    covariance.push_back(r);
  }
  return {{"order", fit.parameter_names},
          {"parameters", parameters},
          {"covariance", covariance},
          {"error_scale", number_json(fit.error_scale)}};
}

std::vector<Fit> run_fits(const std::vector<FlowCurveRow>& rows, const FlowCurveArgs& args,
                          analysis::BoyerFit* boyer) {
  std::vector<Fit> fits;
  if (args.fit == "boyer") {
    *boyer = analysis::fit_boyer(analysis::volume_fraction_fit_data(rows, args.include_flagged),
                                 analysis::friction_fit_data(rows, args.include_flagged));
    fits.push_back({boyer->volume_fraction, std::nullopt});
    fits.push_back({boyer->friction, std::nullopt});
  } else if (args.fit == "free") {
    fits.push_back(
        {analysis::fit_free_exponent(analysis::viscosity_fit_data(rows, args.include_flagged)),
         std::nullopt});
  } else {
    fits.push_back(
        {analysis::fit_maron_pierce(analysis::viscosity_fit_data(rows, args.include_flagged)),
         std::nullopt});
  }
  return fits;
}

FitRecord fit_record(const Fit& fit, const std::vector<FlowCurvePoint>& points,
                     const FlowCurveArgs& args) {
  const FitResult& r = fit.result;
  FitRecord record;
  record.campaign = args.campaign;
  record.model = analysis::to_string(r.model);
  record.parameters_json = parameters_json(r).dump();
  if (std::isfinite(r.chi2)) record.chi2 = r.chi2;
  record.dof = r.dof;
  if (std::isfinite(r.chi2_per_dof)) record.chi2_per_dof = r.chi2_per_dof;
  record.converged = r.converged;
  record.message = r.message;
  record.where_clause = args.where;
  record.include_flagged = args.include_flagged;
  for (const auto& o : analysis::fit_point_outcomes(points, r))
    record.points.push_back({o.point_hash, o.used, o.reason});
  return record;
}

// Records every fit; a database that cannot be written is a warning, not a failure.
void record_fits(std::vector<Fit>& fits, const std::vector<FlowCurvePoint>& points,
                 const FlowCurveArgs& args) {
  try {
    auto store = ResultsStore::open(args.db_path);
    for (Fit& fit : fits) fit.record_id = store.record_fit(fit_record(fit, points, args));
  } catch (const std::exception& e) {
    fmt::print(stderr, "flow-curve: warning: fit not recorded in {}: {}\n", args.db_path,
               e.what());
  }
}

// ---- output --------------------------------------------------------------------------------

std::string with_error(const analysis::MeanWithError& v, int digits = 4) {
  if (!std::isfinite(v.mean)) return "-";
  return analysis::format_with_error(v.mean, v.std_error, digits);
}

std::string aligned(const std::vector<std::vector<std::string>>& table,
                    const std::vector<bool>& left) {
  std::vector<std::size_t> width(table.front().size(), 0);
  // Display width: count UTF-8 code points, not bytes ("±").
  const auto length = [](const std::string& s) {
    return static_cast<std::size_t>(
        std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xc0) != 0x80; }));
  };
  for (const auto& row : table)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], length(row[c]));
  std::string out;
  for (const auto& row : table) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - length(row[c]), ' ');
      line += (c ? "  " : "") + (left[c] ? row[c] + pad : pad + row[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string rows_table(const std::vector<FlowCurvePoint>& points) {
  std::vector<std::vector<std::string>> table = {
      {"phi", "eta_r", "mu_m", "J", "N1", "N2", "P", "replicas", "flags", "point"}};
  for (const auto& p : points) {
    const auto& q = p.row.quantities;
    const std::string flags = analysis::to_string(p.row.flags);
    // "2 of 3": a replica with a biased mean was left out of this row's mean (notes below).
    const std::string replicas =
        p.left_out.empty() ? std::to_string(p.row.n_replicas)
                           : fmt::format("{} of {}", p.row.n_replicas, p.point_hashes.size());
    table.push_back({fmt::format("{:.4g}", p.row.phi), with_error(q.eta_r), with_error(q.mu_m),
                     with_error(q.viscous_number), with_error(q.n1), with_error(q.n2),
                     with_error(q.pressure), replicas, flags.empty() ? "-" : flags,
                     p.row.point});
  }
  return aligned(table, {false, false, false, false, false, false, false, false, true, true});
}

// Under the table: which replicas a row left out or took with an inflated error, and what
// the two steady-state flags mean when they appear.
std::string rows_notes(const std::vector<FlowCurvePoint>& points) {
  std::string out;
  bool biased = false, uncertain = false;
  for (const auto& p : points) {
    for (const auto& l : p.left_out) {
      out += fmt::format("note: phi = {:.4g}: replica {} left out of the mean: {}\n", p.row.phi,
                         l.point_hash, l.reason);
    }
    for (const auto& i : p.inflated) {
      out += fmt::format("note: phi = {:.4g}: replica {}: error x {:.3g}, {}\n", p.row.phi,
                         i.point_hash, i.factor, i.reason);
    }
    biased = biased || p.row.flags.count(analysis::QualityFlag::kNoPlateau);
    uncertain = uncertain || p.row.flags.count(analysis::QualityFlag::kErrorUncertain);
  }
  if (biased)
    out += "flag no_plateau: the mean is not a steady-state value (transient, drift, too short); "
           "left out of fits\n";
  if (uncertain)
    out += "flag error_uncertain: the mean is a steady-state value, its error a lower bound; "
           "fitted with the inflated error (docs/analysis.md)\n";
  return out;
}

std::string point_label(const FlowCurvePoint& p) {
  return fmt::format("phi = {:.4g} ({})", p.row.phi, p.row.point);
}

std::string fit_report(const Fit& fit, const std::vector<FlowCurvePoint>& points,
                       const FlowCurveArgs& args) {
  const FitResult& r = fit.result;
  const std::string name = analysis::to_string(r.model);
  std::string out;
  if (r.converged) {
    out += fmt::format("fit {}: {}, on {} of {} points\n", name, model_formula(r.model),
                       r.used.size(), points.size());
    std::size_t width = 0;
    for (const auto& n : r.parameter_names) width = std::max(width, n.size());
    for (std::size_t k = 0; k < r.parameter_names.size(); ++k) {
      out += fmt::format("  {:<{}} = {}{}\n", r.parameter_names[k], width,
                         analysis::format_with_error(r.values[k], r.std_errors[k]),
                         r.fixed[k] ? "  (fixed from boyer-phi, error propagated)" : "");
    }
    if (r.dof > 0) {
      out += fmt::format("  chi2/dof = {:.3g} (chi2 = {:.3g}, dof = {}); errors scaled by {:.3g}\n",
                         r.chi2_per_dof, r.chi2, r.dof, r.error_scale);
    } else {
      out += fmt::format("  chi2 = {:.3g}, dof = 0: as many parameters as points, no chi2/dof; "
                         "errors from the stored errors alone\n", r.chi2);
    }
  } else {
    out += fmt::format("fit {}: not possible: {}\n", name, r.message);
  }
  std::size_t flagged_out = 0;
  for (const auto& e : r.excluded) {
    out += fmt::format("  left out: {}: {}\n", point_label(points[e.index]), e.reason);
    if (e.reason.rfind("flagged", 0) == 0) ++flagged_out;
  }
  if (!r.converged && flagged_out > 0 && !args.include_flagged) {
    out += fmt::format("  {} of the {} points are flagged and left out; pass --include-flagged "
                       "to fit them anyway (their values are then not trustworthy "
                       "steady-state averages)\n", flagged_out, points.size());
  }
  if (r.converged && args.include_flagged) {
    std::size_t flagged_used = 0;
    for (std::size_t i : r.used)
      flagged_used += !analysis::fit_exclusion_flags(points[i].row.flags).empty();
    if (flagged_used > 0) {
      out += fmt::format("  {} flagged point(s) included (--include-flagged): read the "
                         "result with care\n", flagged_used);
    }
  }
  if (fit.record_id) out += fmt::format("  recorded as fit {} in {}\n", *fit.record_id, args.db_path);
  return out;
}

nlohmann::json output_json(const std::vector<FlowCurvePoint>& points,
                           const std::vector<Fit>& fits, const FlowCurveArgs& args,
                           const std::vector<std::string>& warnings,
                           const std::map<std::string, std::string>& files) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : points) {
    const auto& q = p.row.quantities;
    nlohmann::json flags = nlohmann::json::array();
    for (auto f : p.row.flags) flags.push_back(analysis::to_string(f));
    nlohmann::json left_out = nlohmann::json::array(), inflated = nlohmann::json::array();
    for (const auto& l : p.left_out)
      left_out.push_back({{"point", l.point_hash}, {"reason", l.reason}});
    for (const auto& i : p.inflated) {
      inflated.push_back({{"point", i.point_hash},
                          {"error_factor", number_json(i.factor)},
                          {"reason", i.reason}});
    }
    rows.push_back({{"point", p.row.point},
                    {"points", p.point_hashes},
                    {"phi", p.row.phi},
                    {"shear_rate", p.row.shear_rate},
                    {"n_replicas", p.row.n_replicas},
                    {"eta_r", analysis::mean_with_error_json(q.eta_r)},
                    {"eta_n", analysis::mean_with_error_json(q.eta_n)},
                    {"N1", analysis::mean_with_error_json(q.n1)},
                    {"N2", analysis::mean_with_error_json(q.n2)},
                    {"mu_m", analysis::mean_with_error_json(q.mu_m)},
                    {"J", analysis::mean_with_error_json(q.viscous_number)},
                    {"pressure", analysis::mean_with_error_json(q.pressure)},
                    {"flags", flags},
                    {"left_out", left_out},
                    {"inflated", inflated}});
  }
  nlohmann::json fit_list = nlohmann::json::array();
  for (const Fit& fit : fits) {
    const FitResult& r = fit.result;
    nlohmann::json j = parameters_json(r);
    j["model"] = analysis::to_string(r.model);
    j["converged"] = r.converged;
    j["message"] = r.message;
    j["chi2"] = number_json(r.chi2);
    j["dof"] = r.dof;
    j["chi2_per_dof"] = number_json(r.chi2_per_dof);
    nlohmann::json used = nlohmann::json::array(), excluded = nlohmann::json::array();
    for (std::size_t i : r.used) used.push_back(points[i].row.point);
    for (const auto& e : r.excluded)
      excluded.push_back({{"point", points[e.index].row.point}, {"reason", e.reason}});
    j["used"] = used;
    j["excluded"] = excluded;
    j["fit_id"] = fit.record_id ? nlohmann::json(*fit.record_id) : nlohmann::json(nullptr);
    fit_list.push_back(j);
  }
  return {{"db", args.db_path},
          {"campaign", args.campaign.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.campaign)},
          {"where", args.where},
          {"include_flagged", args.include_flagged},
          {"rows", rows},
          {"fits", fit_list},
          {"files", files},
          {"warnings", warnings}};
}

fs::path friction_plot_path(const fs::path& plot) {
  return plot.parent_path() / (plot.stem().string() + "_mu_J" + plot.extension().string());
}


}  // namespace

int flow_curve_command(const FlowCurveArgs& args) {
  check_existing_db_path(args.db_path);
  if (!args.where.empty()) check_where_condition(args.where);
  if (!args.plot.empty()) {
    check_output_file("--plot", args.plot);
    check_output_file("--plot", friction_plot_path(args.plot).string());  // its companion
    try {
      analysis::gnuplot_terminal_for(args.plot);
    } catch (const std::invalid_argument&) {
      throw InputError("--plot", args.plot, "use a .png, .svg or .pdf file name");
    }
  }
  if (!args.csv.empty()) check_output_file("--csv", args.csv);

  FlowCurveSelection selection;
  {
    const auto store = ResultsStore::open_read_only(args.db_path);
    selection = select_flow_curve_runs(store, args.campaign, args.where);
  }
  const std::vector<FlowCurvePoint> points = analysis::group_replicas(selection.runs);
  const std::vector<FlowCurveRow> rows = analysis::flow_curve_rows(points);

  std::vector<std::string> warnings;
  if (const auto keys = differing_keys(selection); !keys.empty()) {
    std::string list;
    for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
    warnings.push_back("the selected points differ in more than phi (" + list +
                       "): they are fitted as one curve; select one with --campaign or --where");
  }
  for (const auto& [status, n] : selection.not_done) {
    warnings.push_back(fmt::format("{} {} point(s) not shown (only done points are)", n, status));
  }

  std::vector<Fit> fits;
  analysis::BoyerFit boyer;
  if (!points.empty()) {
    fits = run_fits(rows, args, &boyer);
    record_fits(fits, points, args);
  }

  // The files come after the fit is recorded; one that fails to be written (its path was
  // checked, but a disk can fill) still leaves the table and the fit printed, then exit 1.
  std::map<std::string, std::string> files;
  std::string file_error;
  try {
    if (!args.csv.empty() && !points.empty()) {
      analysis::write_flow_curve_csv(fs::path(args.csv), rows);
      files["csv"] = args.csv;
    }
    if (!args.plot.empty() && !points.empty()) {
      analysis::PlotOptions options;
      if (!args.campaign.empty()) options.title = "campaign " + args.campaign;
      const FitResult* viscosity_fit =
          args.fit == "boyer" || fits.empty() ? nullptr : &fits.front().result;
      analysis::plot_viscosity_curve(rows, viscosity_fit, args.plot, options);
      files["plot"] = args.plot;
      const fs::path friction = friction_plot_path(args.plot);
      try {
        analysis::plot_friction_law(rows, args.fit == "boyer" ? &boyer : nullptr, friction,
                                    options);
        files["plot_mu_J"] = friction.string();
      } catch (const std::invalid_argument& e) {
        warnings.push_back(fmt::format("no mu_m(J) figure: {}", e.what()));
      }
    }
  } catch (const std::exception& e) {
    file_error = e.what();
  }
  const auto finish = [&] {
    if (file_error.empty()) return 0;
    fmt::print(stderr, "flow-curve: error: an output file was not written: {}\n", file_error);
    return 1;
  };

  if (args.json) {
    fmt::print("{}\n", output_json(points, fits, args, warnings, files).dump(2));
    for (const auto& w : warnings) fmt::print(stderr, "flow-curve: warning: {}\n", w);
    return finish();
  }

  const std::string scope =
      (args.campaign.empty() ? std::string("every campaign") : "campaign " + args.campaign) +
      (args.where.empty() ? std::string() : ", where " + args.where);
  if (points.empty()) {
    fmt::print("no done points ({}): no table, no fit\n", scope);
  } else {
    fmt::print("flow curve of {}: {} point(s), {} run(s); eta_r, N1, N2 scaled by eta_f "
               "gdot, P in LAMMPS units, errors are 1 standard error\n\n{}",
               scope, points.size(), selection.runs.size(), rows_table(points));
    fmt::print("{}", rows_notes(points));
  }
  for (const auto& w : warnings) fmt::print("warning: {}\n", w);
  for (const Fit& fit : fits) fmt::print("\n{}", fit_report(fit, points, args));
  if (!fits.empty()) {
    const FitResult& first = fits.front().result;
    const char* name = args.fit == "boyer" ? "phi_m" : "phi_J";
    fmt::print("\n");
    if (first.converged) {
      fmt::print("fitted {} = {}\n", name,
                 analysis::format_with_error(first.value(name), first.error(name)));
    } else {
      fmt::print("fitted {}: none (the fit could not run)\n", name);
    }
  }
  for (const auto& [what, path] : files) fmt::print("wrote {}: {}\n", what, path);
  return finish();
}

}  // namespace rheo::cli
