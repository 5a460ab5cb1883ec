#include "analysis/thickening_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <set>

#include "analysis/analysis_record.h"
#include "analysis/stiffness_numbers.h"
#include "analysis/text_table.h"
#include "analysis/value_format.h"

namespace rheo::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number_json(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

std::string with_error(const MeanWithError& v, int digits = 4) {
  if (!std::isfinite(v.mean)) return "-";
  return format_with_error(v.mean, v.std_error, digits);
}

std::string number_text(double x) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.4g}", x);
}

// The point's own stress scale over its ratio: sigma_t/stress_ratio or eta_f gdot/rate_ratio.
double nominal_onset(const FlowCurveRow& row, double ratio) {
  if (!(ratio > 0)) return kNaN;
  const double sigma = row.control == ControlMode::stress
                           ? row.eta_f * kStiffnessRate * row.target  // sigma_t
                           : row.eta_f * row.shear_rate;
  return sigma / ratio;
}

const char* regime(const ThickeningSlope& s) {
  if (std::isinf(s.slope)) return "jams";
  if (std::isnan(s.slope)) return "-";
  return s.slope < 1 ? "CST" : "DST";
}

std::string dst_range_text(const PhiSlope& s) {
  if (!s.dst.dst) return "-";
  if (std::isinf(s.max_slope.slope))
    return fmt::format("{} to {} (shear jammed above)", number_text(s.dst.low),
                       number_text(s.dst.high));
  return fmt::format("{} to {}", number_text(s.dst.low), number_text(s.dst.high));
}

std::string summary_text(const ThickeningSummary& s) {
  std::string out;
  if (s.distinct_stresses < 2) {
    out = fmt::format("  thickening: one stress only (s = {}): no ratio\n",
                      number_text(s.stress_low));
  } else {
    out = fmt::format(
        "  thickening: eta_r {} at s = {} -> {} at s = {}: ratio {}\n",
        format_with_error(s.eta_r_low, s.eta_r_low_err), number_text(s.stress_low),
        format_with_error(s.eta_r_high, s.eta_r_high_err), number_text(s.stress_high),
        format_with_error(s.thickening_ratio, s.thickening_ratio_err));
  }
  if (s.s_shaped) {
    out += fmt::format("  S-shaped: the measured rate falls with the stress between s = {} and "
                       "{} (by > 2 combined s.e.)\n",
                       number_text(s.s_shape_stress_low), number_text(s.s_shape_stress_high));
  } else {
    out += "  not S-shaped: the measured rate does not fall with the stress\n";
  }
  return out;
}

std::string row_label(const ThickeningRow& r) {
  return fmt::format("phi = {:.4g}, s = {} ({})", r.phi, number_text(r.stress.mean), r.point);
}

std::string fit_text(const ThickeningReport& report) {
  const WyartCatesFit& f = report.fit;
  std::string out = fmt::format(
      "Wyart-Cates fit ({}): eta_r = {}(1 - phi/phi_J(s))^-2, phi_J = f phi_mu + (1 - f) "
      "phi_0, f = exp(-(s_star/s)^beta)\n",
      to_string(f.law), f.law == WyartCatesLaw::kMaronPierce ? "A " : "");
  if (!f.converged) {
    out += fmt::format("  not possible: {}\n", f.message);
  } else {
    out += fmt::format("  on {} of {} points\n", f.used.size(), report.rows.size());
    static const char* kNotes[] = {"", "  (frictionless jamming)", "  (frictional jamming)",
                                   "  (fitted onset sigma*_fit / sigma*)", ""};
    for (std::size_t k = 0; k < f.parameter_names.size(); ++k) {
      out += fmt::format("  {:<6} = {}{}{}\n", f.parameter_names[k],
                         format_with_error(f.values[k], f.std_errors[k]),
                         k < f.fixed.size() && f.fixed[k] ? "  (fixed)" : "",
                         k < 5 ? kNotes[k] : "");
    }
    if (f.dof > 0) {
      out += fmt::format("  chi2/dof = {:.3g} (chi2 = {:.3g}, dof = {}); errors scaled by {:.3g}\n",
                         f.chi2_per_dof, f.chi2, f.dof, f.error_scale);
    } else {
      out += fmt::format("  chi2 = {:.3g}, dof = 0: no chi2/dof\n", f.chi2);
    }
  }
  std::size_t flagged = 0;
  for (const auto& e : f.excluded) {
    out += fmt::format("  left out: {}: {}\n", row_label(report.rows[e.index]), e.reason);
    flagged += e.reason.rfind("flagged", 0) == 0;
  }
  if (!f.converged && flagged > 0 && !report.include_flagged)
    out += fmt::format("  {} of the {} points are flagged and left out; pass --include-flagged "
                       "to fit them anyway\n", flagged, report.rows.size());
  if (!f.converged) return out;

  const DstOnset& o = report.onset;
  if (o.found) {
    out += fmt::format("predicted DST onset: phi_DST = {} at s = {}{}\n",
                       format_with_error(o.phi, o.phi_err),
                       std::isfinite(o.stress) ? format_with_error(o.stress, o.stress_err)
                                               : number_text(o.stress),
                       o.message.empty() || o.message == "converged" ? ""
                                                                     : " (" + o.message + ")");
  } else {
    out += fmt::format("predicted DST onset: none{}\n",
                       o.message.empty() ? "" : ": " + o.message);
  }
  out += "steepest thickening of the fit, max over s of d ln eta_r / d ln s (CST < 1 <= DST):\n";
  std::vector<std::vector<std::string>> table = {
      {"phi", "max slope", "at s", "regime", "DST range of s"}};
  for (const PhiSlope& s : report.slopes)
    table.push_back({fmt::format("{:.4g}", s.phi), number_text(s.max_slope.slope),
                     number_text(s.max_slope.stress), regime(s.max_slope), dst_range_text(s)});
  out += aligned_columns(table, {false, false, false, true, true}, "  ");
  return out;
}

nlohmann::json mean_json(const MeanWithError& v) { return mean_with_error_json(v); }

}  // namespace

ThickeningRow thickening_row(const FlowCurvePoint& point,
                             const std::map<std::string, PointFriction>& friction) {
  const FlowCurveRow& row = point.row;
  const auto& q = row.quantities;
  ThickeningRow r;
  r.point = row.point;
  r.point_hashes = point.point_hashes;
  r.phi = row.phi;
  r.control = row.control;
  r.eta_r = q.eta_r;
  r.flags = row.flags;
  r.n_replicas = row.n_replicas;
  r.left_out = point.left_out;
  r.inflated = point.inflated;
  const auto first = friction.find(row.point);
  if (first != friction.end()) {
    r.ratio = first->second.ratio;
    r.onset_stress = first->second.onset_stress;
  }
  if (!(r.onset_stress > 0)) r.onset_stress = nominal_onset(row, r.ratio);
  const double onset = r.onset_stress;
  const bool rate = row.control != ControlMode::stress;
  if (std::isfinite(q.shear_stress.mean)) {
    r.stress = {q.shear_stress.mean / onset, q.shear_stress.std_error / onset};
  } else if (rate) {  // sigma = eta_r eta_f gdot, sigma* = eta_f gdot / rate_ratio
    r.stress = {q.eta_r.mean * r.ratio, q.eta_r.std_error * r.ratio};
  } else {
    r.stress = {r.ratio, 0};
  }
  if (rate) {
    r.shear_rate = {r.ratio, 0};
  } else if (std::isfinite(q.shear_rate.mean) && std::isfinite(row.eta_f)) {
    const double unit = row.eta_f / onset;  // gdot in sigma*/eta_f
    r.shear_rate = {q.shear_rate.mean * unit, q.shear_rate.std_error * unit};
  } else {
    r.shear_rate = {r.stress.mean / q.eta_r.mean, kNaN};
  }
  // The frictional share over the replicas in the row's mean.
  std::set<std::string> left;
  for (const auto& l : point.left_out) left.insert(l.point_hash);
  double sum = 0;
  int n = 0;
  for (const auto& h : point.point_hashes) {
    const auto it = friction.find(h);
    if (left.count(h) || it == friction.end() || !std::isfinite(it->second.frictional_fraction))
      continue;
    sum += it->second.frictional_fraction;
    ++n;
  }
  if (n > 0) r.frictional_fraction = sum / n;
  return r;
}

WyartCatesData wyart_cates_data(const std::vector<ThickeningRow>& rows, bool include_flagged) {
  WyartCatesData d;
  for (const ThickeningRow& r : rows) {
    d.phi.push_back(r.phi);
    d.stress.push_back(r.stress.mean);
    d.stress_sigma.push_back(std::isfinite(r.stress.std_error) ? r.stress.std_error : 0.0);
    d.eta_r.push_back(r.eta_r.mean);
    d.eta_r_sigma.push_back(r.eta_r.std_error);
    // error_uncertain rows stay in with their inflated errors, as in the other fits.
    d.exclusion.push_back(include_flagged ? std::string()
                                          : to_string(fit_exclusion_flags(r.flags)));
  }
  return d;
}

std::vector<ThickeningPoint> thickening_points(const std::vector<ThickeningRow>& rows) {
  std::vector<ThickeningPoint> points;
  for (const ThickeningRow& r : rows)
    points.push_back({r.phi, r.stress.mean, r.eta_r.mean, r.eta_r.std_error, r.shear_rate.mean,
                      r.shear_rate.std_error, r.frictional_fraction});
  return points;
}

void analyse_thickening(ThickeningReport* report, WyartCatesLaw law) {
  auto& rows = report->rows;
  std::stable_sort(rows.begin(), rows.end(), [](const ThickeningRow& a, const ThickeningRow& b) {
    return a.phi != b.phi ? a.phi < b.phi : a.stress.mean < b.stress.mean;
  });
  report->summaries = summarise_thickening(thickening_points(rows));
  report->fit = fit_wyart_cates(wyart_cates_data(rows, report->include_flagged), law);
  report->slopes.clear();
  if (!report->fit.converged) {
    report->onset = {};
    return;
  }
  report->onset = predict_dst_onset(report->fit);
  const WyartCatesParameters p = report->fit.parameters();
  for (const auto& s : report->summaries.by_phi)
    report->slopes.push_back({s.phi, max_thickening_slope(s.phi, p), dst_stress_range(s.phi, p)});
}

std::string thickening_text(const ThickeningReport& report) {
  const std::string scope =
      (report.campaign.empty() ? std::string("every campaign") : "campaign " + report.campaign) +
      (report.where.empty() ? std::string() : ", where " + report.where);
  std::string out;
  if (report.rows.empty()) {
    out += fmt::format("no done points ({}): no table, no fit\n", scope);
    for (const auto& w : report.warnings) out += fmt::format("warning: {}\n", w);
    return out;
  }
  out += fmt::format(
      "shear thickening ({}) of {}: {} point(s), {} run(s); s = sigma_xy/sigma* measured "
      "(sigma* the onset stress), gdot in units of sigma*/eta_f, errors are 1 standard error\n",
      report.friction_model, scope, report.rows.size(), report.n_runs);
  bool biased = false, uncertain = false;
  for (const ThickeningSummary& s : report.summaries.by_phi) {
    out += fmt::format("\nphi = {:.4g}\n", s.phi);
    std::vector<std::vector<std::string>> table = {{"control", "set", "s = sigma/sigma*",
                                                    "gdot eta_f/sigma*", "eta_r", "frictional",
                                                    "replicas", "flags", "point"}};
    for (std::size_t i : s.points) {
      const ThickeningRow& r = report.rows[i];
      const std::string flags = to_string(r.flags);
      table.push_back(
          {r.control == ControlMode::stress ? "stress" : "rate", number_text(r.ratio),
           with_error(r.stress), with_error(r.shear_rate), with_error(r.eta_r),
           std::isfinite(r.frictional_fraction) ? fmt::format("{:.3f}", r.frictional_fraction)
                                                : "-",
           r.left_out.empty() ? std::to_string(r.n_replicas)
                              : fmt::format("{} of {}", r.n_replicas, r.point_hashes.size()),
           flags.empty() ? "-" : flags, r.point});
      biased = biased || r.flags.count(QualityFlag::kNoPlateau);
      uncertain = uncertain || r.flags.count(QualityFlag::kErrorUncertain);
    }
    out += aligned_columns(table, {true, false, false, false, false, false, false, true, true},
                           "  ");
    out += summary_text(s);
  }
  out += "\n";
  for (const ThickeningRow& r : report.rows) {
    for (const auto& l : r.left_out)
      out += fmt::format("note: {}: replica {} left out of the mean: {}\n", row_label(r),
                         l.point_hash, l.reason);
    for (const auto& i : r.inflated)
      out += fmt::format("note: {}: replica {}: error x {:.3g}, {}\n", row_label(r),
                         i.point_hash, i.factor, i.reason);
  }
  for (std::size_t i : report.summaries.skipped)
    out += fmt::format("note: {}: no finite stress, not summarised\n", row_label(report.rows[i]));
  if (biased)
    out += "flag no_plateau: the mean is not a steady-state value (transient, drift, too short); "
           "left out of the fit\n";
  if (uncertain)
    out += "flag error_uncertain: the mean is a steady-state value, its error a lower bound; "
           "fitted with the inflated error (docs/analysis.md)\n";
  for (const auto& w : report.warnings) out += fmt::format("warning: {}\n", w);
  out += "\n" + fit_text(report);
  for (const auto& [what, path] : report.files) out += fmt::format("wrote {}: {}\n", what, path);
  return out;
}

nlohmann::json thickening_json(const ThickeningReport& report) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ThickeningRow& r : report.rows) {
    nlohmann::json left = nlohmann::json::array(), inflated = nlohmann::json::array();
    for (const auto& l : r.left_out)
      left.push_back({{"point", l.point_hash}, {"reason", l.reason}});
    for (const auto& i : r.inflated)
      inflated.push_back(
          {{"point", i.point_hash}, {"error_factor", number_json(i.factor)}, {"reason", i.reason}});
    rows.push_back({{"point", r.point},
                    {"points", r.point_hashes},
                    {"phi", number_json(r.phi)},
                    {"control", to_string(r.control)},
                    {r.control == ControlMode::stress ? "stress_ratio" : "rate_ratio",
                     number_json(r.ratio)},
                    {"onset_stress", number_json(r.onset_stress)},
                    {"stress", mean_json(r.stress)},
                    {"shear_rate", mean_json(r.shear_rate)},
                    {"eta_r", mean_json(r.eta_r)},
                    {"frictional_fraction", number_json(r.frictional_fraction)},
                    {"n_replicas", r.n_replicas},
                    {"flags", to_string(r.flags)},
                    {"left_out", left},
                    {"inflated", inflated}});
  }
  nlohmann::json summaries = nlohmann::json::array();
  for (const ThickeningSummary& s : report.summaries.by_phi) {
    std::vector<std::string> points;
    for (std::size_t i : s.points) points.push_back(report.rows[i].point);
    summaries.push_back(
        {{"phi", number_json(s.phi)},
         {"points", points},
         {"distinct_stresses", s.distinct_stresses},
         {"stress_low", number_json(s.stress_low)},
         {"stress_high", number_json(s.stress_high)},
         {"eta_r_low", mean_json({s.eta_r_low, s.eta_r_low_err})},
         {"eta_r_high", mean_json({s.eta_r_high, s.eta_r_high_err})},
         {"thickening_ratio", mean_json({s.thickening_ratio, s.thickening_ratio_err})},
         {"frictional_fraction_low", number_json(s.frictional_fraction_low)},
         {"frictional_fraction_high", number_json(s.frictional_fraction_high)},
         {"s_shaped", s.s_shaped},
         {"s_shape_stress_low", number_json(s.s_shape_stress_low)},
         {"s_shape_stress_high", number_json(s.s_shape_stress_high)}});
  }
  const WyartCatesFit& f = report.fit;
  nlohmann::json parameters = nlohmann::json::object();
  for (std::size_t k = 0; k < f.parameter_names.size(); ++k)
    parameters[f.parameter_names[k]] = {
        {"value", number_json(f.values[k])},
        {"std_error", number_json(k < f.std_errors.size() ? f.std_errors[k] : kNaN)},
        {"fixed", k < f.fixed.size() && f.fixed[k]}};
  nlohmann::json covariance = nlohmann::json::array();
  for (const auto& row : f.covariance) {
    nlohmann::json c = nlohmann::json::array();
    for (double v : row) c.push_back(number_json(v));
    covariance.push_back(c);
  }
  std::vector<std::string> used;
  for (std::size_t i : f.used) used.push_back(report.rows[i].point);
  nlohmann::json excluded = nlohmann::json::array();
  for (const auto& e : f.excluded)
    excluded.push_back({{"point", report.rows[e.index].point}, {"reason", e.reason}});
  nlohmann::json fit = {{"law", to_string(f.law)},
                        {"converged", f.converged},
                        {"message", f.message},
                        {"order", f.parameter_names},
                        {"parameters", parameters},
                        {"covariance", covariance},
                        {"chi2", number_json(f.chi2)},
                        {"dof", f.dof},
                        {"chi2_per_dof", number_json(f.chi2_per_dof)},
                        {"error_scale", number_json(f.error_scale)},
                        {"used", used},
                        {"excluded", excluded}};
  const DstOnset& o = report.onset;
  nlohmann::json onset = {{"found", o.found},
                          {"phi", mean_json({o.found ? o.phi : kNaN, o.phi_err})},
                          {"stress", mean_json({o.found ? o.stress : kNaN, o.stress_err})},
                          {"message", o.message}};
  nlohmann::json slopes = nlohmann::json::array();
  for (const PhiSlope& s : report.slopes) {
    // An infinite slope (the law jams at that phi) has no JSON number: say it by regime.
    slopes.push_back({{"phi", number_json(s.phi)},
                      {"max_slope", number_json(s.max_slope.slope)},
                      {"stress", number_json(s.max_slope.stress)},
                      {"regime", regime(s.max_slope)},
                      {"dst", s.dst.dst},
                      {"dst_stress_low", number_json(s.dst.dst ? s.dst.low : kNaN)},
                      {"dst_stress_high", number_json(s.dst.dst ? s.dst.high : kNaN)}});
  }
  return {{"db", report.db_path},
          {"campaign", report.campaign.empty() ? nlohmann::json(nullptr)
                                               : nlohmann::json(report.campaign)},
          {"where", report.where},
          {"friction_model", report.friction_model},
          {"include_flagged", report.include_flagged},
          {"n_runs", report.n_runs},
          {"rows", rows},
          {"summaries", summaries},
          {"wyart_cates", fit},
          {"dst_onset", onset},
          {"slopes", slopes},
          {"files", report.files},
          {"warnings", report.warnings}};
}

}  // namespace rheo::analysis
