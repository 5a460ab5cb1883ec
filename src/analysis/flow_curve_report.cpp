#include "analysis/flow_curve_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/analysis_record.h"
#include "analysis/quality_flags.h"
#include "analysis/stiffness_numbers.h"
#include "analysis/text_table.h"
#include "analysis/value_format.h"

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string model_formula(FitModel model) {
  switch (model) {
    case FitModel::kMaronPierce: return "eta_r = A (1 - phi/phi_J)^-2";
    case FitModel::kFreeExponent: return "eta_r = A (1 - phi/phi_J)^-beta";
    case FitModel::kBoyerVolumeFraction: return "phi = phi_m / (1 + J^1/2)";
    case FitModel::kBoyerFriction:
      return "mu_m = mu1 + (mu2 - mu1)/(1 + J0/J) + J + (5/2) phi_m J^1/2";
    case FitModel::kBoyerPhiOfJ: return "phi = phi_m / (1 + J^1/2), J imposed";
  }
  return "";
}

nlohmann::json number_json(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

std::string with_error(const MeanWithError& v, int digits = 4) {
  if (!std::isfinite(v.mean)) return "-";
  return format_with_error(v.mean, v.std_error, digits);
}

std::string replicas_text(const FlowCurvePoint& p) {
  return p.left_out.empty() ? std::to_string(p.row.n_replicas)
                            : fmt::format("{} of {}", p.row.n_replicas, p.point_hashes.size());
}

std::string pressure_rows_table(const std::vector<FlowCurvePoint>& points) {
  std::vector<std::vector<std::string>> table = {
      {"J", "phi", "mu_yy", "J_yy", "eta_r", "P_yy", "replicas", "flags", "point"}};
  for (const auto& p : points) {
    const auto& q = p.row.quantities;
    const std::string flags = to_string(p.row.flags);
    table.push_back({fmt::format("{:.4g}", p.row.target), with_error(q.volume_fraction),
                     with_error(q.mu_yy), with_error(q.viscous_number_yy), with_error(q.eta_r),
                     with_error(q.pressure_yy), replicas_text(p), flags.empty() ? "-" : flags,
                     p.row.point});
  }
  return aligned_columns(table, {false, false, false, false, false, false, false, true, true});
}

std::string stress_rows_table(const std::vector<FlowCurvePoint>& points) {
  std::vector<std::vector<std::string>> table = {{"phi", "Sk_sigma", "Sk_sigma_meas", "Sk_meas",
                                                  "sigma_xy", "gdot", "eta_r", "mu_yy", "P_yy",
                                                  "replicas", "flags", "point"}};
  for (const auto& p : points) {
    const auto& q = p.row.quantities;
    const std::string flags = to_string(p.row.flags);
    table.push_back({fmt::format("{:.4g}", p.row.phi), fmt::format("{:.4g}", p.row.target),
                     with_error(measured_stress_stiffness_number(p.row)),
                     with_error(measured_stiffness_number(p.row)), with_error(q.shear_stress),
                     with_error(q.shear_rate), with_error(q.eta_r), with_error(q.mu_yy),
                     with_error(q.pressure_yy), replicas_text(p), flags.empty() ? "-" : flags,
                     p.row.point});
  }
  return aligned_columns(table, {false, false, false, false, false, false, false, false, false,
                                 false, true, true});
}

std::string rows_table(const std::vector<FlowCurvePoint>& points) {
  if (!points.empty() && points.front().row.control == ControlMode::pressure)
    return pressure_rows_table(points);
  if (!points.empty() && points.front().row.control == ControlMode::stress)
    return stress_rows_table(points);
  std::vector<std::vector<std::string>> table = {
      {"phi", "eta_r", "mu_m", "J", "N1", "N2", "P", "replicas", "flags", "point"}};
  for (const auto& p : points) {
    const auto& q = p.row.quantities;
    const std::string flags = to_string(p.row.flags);
    // "2 of 3": a replica with a biased mean was left out of this row's mean (notes below).
    const std::string replicas =
        p.left_out.empty() ? std::to_string(p.row.n_replicas)
                           : fmt::format("{} of {}", p.row.n_replicas, p.point_hashes.size());
    table.push_back({fmt::format("{:.4g}", p.row.phi), with_error(q.eta_r), with_error(q.mu_m),
                     with_error(q.viscous_number), with_error(q.n1), with_error(q.n2),
                     with_error(q.pressure), replicas, flags.empty() ? "-" : flags,
                     p.row.point});
  }
  return aligned_columns(table,
                         {false, false, false, false, false, false, false, false, true, true});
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
    biased = biased || p.row.flags.count(QualityFlag::kNoPlateau);
    uncertain = uncertain || p.row.flags.count(QualityFlag::kErrorUncertain);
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
  if (p.row.control == ControlMode::pressure)
    return fmt::format("J = {:.4g} ({})", p.row.target, p.row.point);
  if (p.row.control == ControlMode::stress)
    return fmt::format("phi = {:.4g}, Sk_sigma = {:.4g} ({})", p.row.phi, p.row.target,
                       p.row.point);
  return fmt::format("phi = {:.4g} ({})", p.row.phi, p.row.point);
}

std::string fit_report(const FlowCurveFit& fit, const std::vector<FlowCurvePoint>& points,
                       const std::string& db_path, bool include_flagged) {
  const FitResult& r = fit.result;
  const std::string name = to_string(r.model);
  std::string out;
  if (r.converged) {
    out += fmt::format("fit {}: {}, on {} of {} points\n", name, model_formula(r.model),
                       r.used.size(), points.size());
    std::size_t width = 0;
    for (const auto& n : r.parameter_names) width = std::max(width, n.size());
    // phi_m of boyer-mu comes from the phi fit of the same run: phi(J) on imposed pressure.
    const bool pressure = !points.empty() && points.front().row.control == ControlMode::pressure;
    const std::string fixed_note = fmt::format(
        "  (fixed from {}, error propagated)",
        to_string(pressure ? FitModel::kBoyerPhiOfJ : FitModel::kBoyerVolumeFraction));
    for (std::size_t k = 0; k < r.parameter_names.size(); ++k) {
      out += fmt::format("  {:<{}} = {}{}\n", r.parameter_names[k], width,
                         format_with_error(r.values[k], r.std_errors[k]),
                         r.fixed[k] ? fixed_note : "");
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
  if (!r.converged && flagged_out > 0 && !include_flagged) {
    out += fmt::format("  {} of the {} points are flagged and left out; pass --include-flagged "
                       "to fit them anyway (their values are then not trustworthy "
                       "steady-state averages)\n", flagged_out, points.size());
  }
  if (r.converged && include_flagged) {
    std::size_t flagged_used = 0;
    for (std::size_t i : r.used)
      flagged_used += !fit_exclusion_flags(points[i].row.flags).empty();
    if (flagged_used > 0) {
      out += fmt::format("  {} flagged point(s) included (--include-flagged): read the "
                         "result with care\n", flagged_used);
    }
  }
  if (fit.record_id) out += fmt::format("  recorded as fit {} in {}\n", *fit.record_id, db_path);
  return out;
}

}  // namespace

std::string flow_curve_text(const FlowCurveReport& report) {
  const auto& points = report.points;
  const std::string scope =
      (report.campaign.empty() ? std::string("every campaign") : "campaign " + report.campaign) +
      (report.where.empty() ? std::string() : ", where " + report.where);
  std::string out;
  if (points.empty()) {
    out += fmt::format("no done points ({}): no table, no fit\n", scope);
  } else {
    std::string units = "eta_r, N1, N2 scaled by eta_f gdot, P in LAMMPS units";
    if (report.control == ControlMode::pressure) {
      units = "imposed pressure P_yy: J = eta_f gdot / P_yy imposed, phi measured, P_yy in "
              "LAMMPS units";
    } else if (report.control == ControlMode::stress) {
      units = "imposed shear stress: Sk_sigma = sigma_xy/(eta_f 100), Sk = gdot/100 "
              "(stiffness numbers), sigma_xy, gdot, P_yy in LAMMPS units";
    }
    out += fmt::format("flow curve of {}: {} point(s), {} run(s); {}, errors are 1 standard "
                       "error\n\n{}",
                       scope, points.size(), report.n_runs, units, rows_table(points));
    out += rows_notes(points);
  }
  for (const auto& w : report.warnings) out += fmt::format("warning: {}\n", w);
  for (const FlowCurveFit& fit : report.fits)
    out += "\n" + fit_report(fit, points, report.db_path, report.include_flagged);
  if (!report.fits.empty()) {
    const FitResult& first = report.fits.front().result;
    const bool boyer =
        first.model == FitModel::kBoyerVolumeFraction || first.model == FitModel::kBoyerPhiOfJ;
    const char* name = boyer ? "phi_m" : "phi_J";
    out += "\n";
    if (first.converged) {
      out += fmt::format("fitted {} = {}\n", name,
                         format_with_error(first.value(name), first.error(name)));
    } else {
      out += fmt::format("fitted {}: none (the fit could not run)\n", name);
    }
  }
  for (const auto& [what, path] : report.files) out += fmt::format("wrote {}: {}\n", what, path);
  return out;
}

nlohmann::json fit_parameters_json(const FitResult& fit) {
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

nlohmann::json flow_curve_json(const FlowCurveReport& report) {
  const auto& points = report.points;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : points) {
    const auto& q = p.row.quantities;
    nlohmann::json flags = nlohmann::json::array();
    for (auto f : p.row.flags) flags.push_back(to_string(f));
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
                    {"eta_r", mean_with_error_json(q.eta_r)},
                    {"eta_n", mean_with_error_json(q.eta_n)},
                    {"N1", mean_with_error_json(q.n1)},
                    {"N2", mean_with_error_json(q.n2)},
                    {"mu_m", mean_with_error_json(q.mu_m)},
                    {"J", mean_with_error_json(q.viscous_number)},
                    {"pressure", mean_with_error_json(q.pressure)},
                    {"flags", flags},
                    {"left_out", left_out},
                    {"inflated", inflated}});
    if (p.row.control != ControlMode::rate) {
      nlohmann::json& row = rows.back();
      row["control"] = to_string(p.row.control);
      row["target"] = number_json(p.row.target);
      row["eta_f"] = number_json(p.row.eta_f);
      row["shear_rate_measured"] = mean_with_error_json(q.shear_rate);
      row["volume_fraction"] = mean_with_error_json(q.volume_fraction);
      row["shear_stress"] = mean_with_error_json(q.shear_stress);
      row["P_yy"] = mean_with_error_json(q.pressure_yy);
      row["mu_yy"] = mean_with_error_json(q.mu_yy);
      row["J_yy"] = mean_with_error_json(q.viscous_number_yy);
      if (p.row.control == ControlMode::stress) {
        row["stress_stiffness_number_measured"] =
            mean_with_error_json(measured_stress_stiffness_number(p.row));
        row["stiffness_number_measured"] = mean_with_error_json(measured_stiffness_number(p.row));
      }
    }
  }
  nlohmann::json fit_list = nlohmann::json::array();
  for (const FlowCurveFit& fit : report.fits) {
    const FitResult& r = fit.result;
    nlohmann::json j = fit_parameters_json(r);
    j["model"] = to_string(r.model);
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
  return {{"db", report.db_path},
          {"campaign",
           report.campaign.empty() ? nlohmann::json(nullptr) : nlohmann::json(report.campaign)},
          {"where", report.where},
          {"include_flagged", report.include_flagged},
          {"control", to_string(report.control)},
          {"normal_stress", report.normal_stress},
          {"rows", rows},
          {"fits", fit_list},
          {"files", report.files},
          {"warnings", report.warnings}};
}

}  // namespace rheo::analysis
