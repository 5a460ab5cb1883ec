// `rheo-campaign flow-curve --db PATH [--campaign NAME] [--where COND] [--fit MODEL]
// [--normal-stress mean|yy] [--law LAW] [--plot FILE] [--csv FILE] [--json]
// [--include-flagged]`:
// eta_r(phi) of the done points (replicas combined), a fit, its record in the database, the
// table as CSV and figures. The selected points' control mode decides what that is
// (docs/analysis.md, "Controlled runs"): rate as ever; pressure phi(J) and mu(J) with
// Boyer's laws fitted to them (--fit ignored, P = P_yy); stress eta_r against the measured
// stress and rate, fitted as rate points are when they share one imposed stress (not with
// Boyer's laws). Points of different modes are refused (exit 2).
//
// The runs are read on the read-only query path (store/flow_curve_selection.h); --where is
// pasted into it as one parenthesised condition on the `results` view. The store is opened
// read-write only at the end, to record the fit (tables fits, fit_points); a database that
// cannot be written gets a warning and no record. The report: analysis/flow_curve_report.h.
// Protocol points (oscillatory, reversal, steps) are reported by protocol_flow_curve.h,
// stress-activated friction points (shear thickening) by thickening_flow_curve.h.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "analysis/fit_data_from_table.h"
#include "analysis/flow_curve_report.h"
#include "analysis/flow_curve_rows.h"
#include "analysis/flow_curve_table.h"
#include "analysis/gnuplot_figure.h"
#include "analysis/history_check.h"
#include "analysis/plots.h"
#include "analysis/point_keys.h"
#include "analysis/viscosity_fits.h"
#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/protocol_flow_curve.h"
#include "cli/thickening_flow_curve.h"
#include "common/input_error.h"
#include "store/db_path.h"
#include "store/flow_curve_selection.h"
#include "store/results_store.h"
#include "store/where_condition.h"

namespace rheo::cli {
namespace {

namespace fs = std::filesystem;
using analysis::FitResult;
using analysis::FlowCurveFit;
using analysis::FlowCurvePoint;
using analysis::FlowCurveRow;

// Points that differ in more than the curve's variables, and selected points not done. A
// pressure campaign's curve runs over its imposed J, a stress campaign's over phi and its
// stress (docs/analysis.md, "Controlled runs").
std::vector<std::string> selection_warnings(const FlowCurveSelection& selection,
                                            ControlMode mode) {
  std::vector<std::string> warnings;
  std::vector<std::string> curve_keys;
  for (const auto& [hash, key] : selection.curve_key_of) curve_keys.push_back(key);
  std::vector<std::string> keys;
  for (const auto& k : analysis::differing_keys(curve_keys)) {
    const bool variable = (mode == ControlMode::pressure && k == "viscous_number") ||
                          (mode == ControlMode::stress && k == "stress_stiffness_number");
    if (!variable) keys.push_back(k);
  }
  if (!keys.empty()) {
    std::string list;
    for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
    warnings.push_back("the selected points differ in more than phi (" + list +
                       "): they are fitted as one curve; select one with --campaign or --where");
  }
  for (const auto& [status, n] : selection.not_done) {
    warnings.push_back(fmt::format("{} {} point(s) not shown (only done points are)", n, status));
  }
  return warnings;
}

// Warm starts (docs/numerics.md): rows whose points continue from a neighbour's state,
// whose errors correlate along the chain, and rows of one point reached two ways that
// disagree (flagged history_dependent, so left out of the fits unless --include-flagged).
void history_warnings(std::vector<FlowCurvePoint>& points, std::vector<std::string>* warnings) {
  std::size_t continued = 0;
  for (const auto& p : points) continued += p.continued ? 1 : 0;
  if (continued > 0)
    warnings->push_back(fmt::format(
        "{} of {} row(s) continue from a neighbour's sheared state (warm starts): the errors "
        "of neighbouring points of one chain correlate (docs/numerics.md, \"Warm starts\"); "
        "the fit treats them as independent",
        continued, points.size()));
  const auto disagreements = analysis::history_disagreements(points);
  analysis::flag_history_dependence(points, disagreements);
  for (const auto& d : disagreements)
    warnings->push_back(analysis::history_disagreement_text(points, d));
}

analysis::NormalStress normal_stress(const FlowCurveArgs& args, ControlMode mode) {
  const bool yy = mode == ControlMode::pressure || args.normal_stress == "yy";
  return yy ? analysis::NormalStress::kYY : analysis::NormalStress::kMean;
}

std::vector<FlowCurveFit> run_fits(const std::vector<FlowCurveRow>& rows,
                                   const FlowCurveArgs& args, ControlMode mode,
                                   analysis::BoyerFit* boyer) {
  std::vector<FlowCurveFit> fits;
  const analysis::NormalStress normal = normal_stress(args, mode);
  if (mode == ControlMode::stress) {
    // eta_r(phi) at one imposed stress is a flow curve, fitted as at an imposed rate; over
    // several stresses (eta_r(sigma), eta_r(gdot)) a law of phi alone would mix in the
    // stress dependence: no fit, nor Boyer's (its J and mu rest on an imposed rate).
    std::set<double> targets;
    for (const auto& row : rows) targets.insert(row.target);
    if (targets.size() != 1 || args.fit == "boyer") return fits;
  }
  if (mode == ControlMode::pressure) {
    *boyer = analysis::fit_boyer_imposed_pressure(
        analysis::phi_of_j_fit_data(rows, args.include_flagged),
        analysis::friction_fit_data(rows, args.include_flagged, normal));
    fits.push_back({boyer->volume_fraction, std::nullopt});
    fits.push_back({boyer->friction, std::nullopt});
  } else if (args.fit == "boyer") {
    *boyer = analysis::fit_boyer(
        analysis::volume_fraction_fit_data(rows, args.include_flagged, normal),
        analysis::friction_fit_data(rows, args.include_flagged, normal));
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

FitRecord fit_record(const FlowCurveFit& fit, const std::vector<FlowCurvePoint>& points,
                     const FlowCurveArgs& args) {
  const FitResult& r = fit.result;
  FitRecord record;
  record.campaign = args.campaign;
  record.model = analysis::to_string(r.model);
  nlohmann::json parameters = analysis::fit_parameters_json(r);
  // Boyer's J and mu rest on a normal stress: which one is part of the fit's identity.
  if (r.model != analysis::FitModel::kMaronPierce && r.model != analysis::FitModel::kFreeExponent) {
    const ControlMode mode = points.empty() ? ControlMode::rate : points.front().row.control;
    parameters["normal_stress"] =
        normal_stress(args, mode) == analysis::NormalStress::kYY ? "yy" : "mean";
  }
  record.parameters_json = parameters.dump();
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
void record_fits(std::vector<FlowCurveFit>& fits, const std::vector<FlowCurvePoint>& points,
                 const FlowCurveArgs& args) {
  try {
    auto store = ResultsStore::open(args.db_path);
    for (FlowCurveFit& fit : fits)
      fit.record_id = store.record_fit(fit_record(fit, points, args));
  } catch (const std::exception& e) {
    fmt::print(stderr, "flow-curve: warning: fit not recorded in {}: {}\n", args.db_path,
               e.what());
  }
}

// The second figure next to --plot F: F_mu_J (mu against J) or, for a stress-controlled
// campaign, F_eta_gdot (eta_r against the measured rate).
fs::path companion_plot_path(const fs::path& plot, ControlMode mode) {
  const char* suffix = mode == ControlMode::stress ? "_eta_gdot" : "_mu_J";
  return plot.parent_path() / (plot.stem().string() + suffix + plot.extension().string());
}

// The CSV table and the figures the arguments ask for, listed in report->files; the error
// that stopped them, empty when none did. A friction figure with nothing to show is a warning.
std::string write_files(const FlowCurveArgs& args, const std::vector<FlowCurveRow>& rows,
                        const analysis::BoyerFit& boyer, analysis::FlowCurveReport* report) {
  auto& files = report->files;
  const ControlMode mode = report->control;
  try {
    if (!args.csv.empty()) {
      analysis::write_flow_curve_csv(fs::path(args.csv), rows);
      files["csv"] = args.csv;
    }
    analysis::PlotOptions options;
    if (!args.campaign.empty()) options.title = "campaign " + args.campaign;
    options.normal_stress_yy = normal_stress(args, mode) == analysis::NormalStress::kYY;
    const fs::path companion = companion_plot_path(args.plot, mode);
    if (!args.plot.empty() && mode == ControlMode::stress) {
      analysis::plot_stress_flow_curve(rows, analysis::StressCurveAxis::kStress, args.plot,
                                       options);
      files["plot"] = args.plot;
      analysis::plot_stress_flow_curve(rows, analysis::StressCurveAxis::kShearRate, companion,
                                       options);
      files["plot_eta_gdot"] = companion.string();
    } else if (!args.plot.empty() && mode == ControlMode::pressure) {
      analysis::plot_volume_fraction_law(rows, &boyer.volume_fraction, args.plot, options);
      files["plot"] = args.plot;
      try {
        analysis::plot_friction_law(rows, &boyer, companion, options);
        files["plot_mu_J"] = companion.string();
      } catch (const std::invalid_argument& e) {
        report->warnings.push_back(fmt::format("no mu(J) figure: {}", e.what()));
      }
    } else if (!args.plot.empty()) {
      const FitResult* viscosity_fit = args.fit == "boyer" || report->fits.empty()
                                           ? nullptr
                                           : &report->fits.front().result;
      analysis::plot_viscosity_curve(rows, viscosity_fit, args.plot, options);
      files["plot"] = args.plot;
      try {
        analysis::plot_friction_law(rows, args.fit == "boyer" ? &boyer : nullptr, companion,
                                    options);
        files["plot_mu_J"] = companion.string();
      } catch (const std::invalid_argument& e) {
        report->warnings.push_back(fmt::format("no mu_m(J) figure: {}", e.what()));
      }
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

int flow_curve_command(const FlowCurveArgs& args) {
  check_existing_db_path(args.db_path);
  if (!args.where.empty()) check_where_condition(args.where);
  if (!args.plot.empty()) {
    check_output_file("--plot", args.plot);  // its companion once the mode is known, below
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
    // Oscillatory, reversal and step campaigns get their own report (protocol_flow_curve.h).
    if (const auto status = protocol_flow_curve(args, store, selection)) return *status;
    // Stress-activated friction gets the thickening report (thickening_flow_curve.h).
    if (const auto status = thickening_flow_curve(args, store, selection)) return *status;
  }
  ControlMode mode = ControlMode::rate;
  try {
    mode = analysis::selection_control_mode(selection.runs);
  } catch (const std::invalid_argument& e) {
    throw InputError(args.campaign.empty() ? "--where" : "--campaign",
                     args.campaign.empty() ? args.where : args.campaign,
                     std::string(e.what()) + ": select one mode with --campaign or --where");
  }
  if (!args.plot.empty())
    check_output_file("--plot", companion_plot_path(args.plot, mode).string());

  analysis::FlowCurveReport report;
  report.control = mode;
  report.normal_stress = normal_stress(args, mode) == analysis::NormalStress::kYY ? "yy" : "mean";
  report.db_path = args.db_path;
  report.campaign = args.campaign;
  report.where = args.where;
  report.include_flagged = args.include_flagged;
  report.n_runs = selection.runs.size();
  report.points = analysis::group_replicas(selection.runs);
  report.warnings = selection_warnings(selection, mode);
  history_warnings(report.points, &report.warnings);
  const auto& points = report.points;
  const std::vector<FlowCurveRow> rows = analysis::flow_curve_rows(points);

  analysis::BoyerFit boyer;
  if (!points.empty()) {
    report.fits = run_fits(rows, args, mode, &boyer);
    record_fits(report.fits, points, args);
  }

  // The files come after the fit is recorded; one that fails to be written (its path was
  // checked, but a disk can fill) still leaves the table and the fit printed, then exit 1.
  const std::string file_error = points.empty() ? "" : write_files(args, rows, boyer, &report);
  if (args.json) {
    fmt::print("{}\n", analysis::flow_curve_json(report).dump(2));
    for (const auto& w : report.warnings) fmt::print(stderr, "flow-curve: warning: {}\n", w);
  } else {
    fmt::print("{}", analysis::flow_curve_text(report));
  }
  if (file_error.empty()) return 0;
  fmt::print(stderr, "flow-curve: error: an output file was not written: {}\n", file_error);
  return 1;
}

}  // namespace rheo::cli
