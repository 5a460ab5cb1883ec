#include "run/stored_analysis.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

namespace rheo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json parse_object(std::string_view text, const char* what) {
  nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw std::runtime_error(std::string(what) + " is not a JSON object: " + std::string(text));
  }
  return j;
}

double number_or_nan(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

analysis::MeanWithError value(const nlohmann::json& record, const char* key) {
  const auto it = record.find(key);
  if (it == record.end() || !it->is_object()) return {kNaN, kNaN};
  return {number_or_nan(*it, "mean"), number_or_nan(*it, "std_error")};
}

std::vector<std::string> split_reasons(const std::string& text) {
  std::vector<std::string> reasons;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find("; ", start), text.size());
    if (end > start) reasons.push_back(text.substr(start, end - start));
    start = end + 2;
  }
  return reasons;
}

std::string joined(const std::vector<std::string>& reasons) {
  std::string out;
  for (const std::string& r : reasons) out += (out.empty() ? "" : "; ") + r;
  return out;
}

// The two doubts of a stored steady state; one stored before error_uncertain existed has
// its no_plateau reasons sorted again.
void read_doubts(const nlohmann::json& s, analysis::SteadyStateEstimate& ss) {
  ss.no_plateau = s.value("no_plateau", false);
  ss.no_plateau_reason = s.value("no_plateau_reason", std::string());
  if (s.contains("error_uncertain")) {
    ss.error_uncertain = s.value("error_uncertain", false);
    ss.error_uncertain_reason = s.value("error_uncertain_reason", std::string());
    return;
  }
  if (!ss.no_plateau) return;
  std::vector<std::string> biased, uncertain;
  for (const std::string& r : split_reasons(ss.no_plateau_reason))
    (analysis::is_error_uncertainty_reason(r) ? uncertain : biased).push_back(r);
  if (uncertain.empty()) return;  // unchanged (also a flag without reasons stays biased)
  ss.no_plateau = !biased.empty();
  ss.no_plateau_reason = joined(biased);
  ss.error_uncertain = true;
  ss.error_uncertain_reason = joined(uncertain);
}

std::string without(std::string_view point_json, std::initializer_list<const char*> keys) {
  nlohmann::json j = parse_object(point_json, "point_json");
  for (const char* key : keys) j.erase(key);
  return j.dump();  // nlohmann's object is a sorted map: the text is canonical
}

}  // namespace

analysis::RunRheology run_rheology_from_json(std::string_view analysis_json, double shear_rate,
                                             double eta_f) {
  const nlohmann::json record = parse_object(analysis_json, "analysis_json");
  analysis::RunRheology run;
  run.shear_rate = shear_rate;
  run.eta_f = eta_f;
  auto& q = run.quantities;
  q.eta_r = value(record, "eta_r");
  q.pressure = value(record, "pressure");
  q.eta_n = value(record, "eta_n");
  q.n1 = value(record, "n1");
  q.n2 = value(record, "n2");
  q.mu_m = value(record, "mu_m");
  q.viscous_number = value(record, "viscous_number");

  auto& ss = run.steady_state;
  ss.mean = q.eta_r.mean;
  ss.std_error = q.eta_r.std_error;
  const auto it = record.find("steady_state");
  if (it != record.end() && it->is_object()) {
    const nlohmann::json& s = *it;
    ss.cut_index = s.value("cut_index", std::size_t{0});
    ss.cut_strain = number_or_nan(s, "cut_strain");
    ss.cut_at_limit = s.value("cut_at_limit", false);
    ss.n_retained = s.value("n_retained", std::size_t{0});
    ss.statistical_inefficiency = number_or_nan(s, "statistical_inefficiency");
    ss.n_effective = number_or_nan(s, "n_effective");
    ss.correlation_strain = number_or_nan(s, "correlation_strain");
    ss.trend_slope = number_or_nan(s, "trend_slope");
    ss.trend_slope_error = number_or_nan(s, "trend_slope_error");
    read_doubts(s, ss);
  }
  return run;
}

analysis::QualityFlags stored_run_flags(const analysis::QualityFlags& column,
                                        std::string_view analysis_json) {
  const nlohmann::json record = parse_object(analysis_json, "analysis_json");
  const auto it = record.find("steady_state");
  if (it == record.end() || !it->is_object()) return column;
  analysis::SteadyStateEstimate ss;
  read_doubts(*it, ss);
  analysis::QualityFlags flags = column;
  flags.erase(analysis::QualityFlag::kNoPlateau);
  flags.erase(analysis::QualityFlag::kErrorUncertain);
  if (ss.no_plateau) flags.insert(analysis::QualityFlag::kNoPlateau);
  if (ss.error_uncertain) flags.insert(analysis::QualityFlag::kErrorUncertain);
  return flags;
}

std::string replica_group_key(std::string_view point_json) {
  return without(point_json, {"seed", "replica", "dump_every"});
}

std::string flow_curve_key(std::string_view point_json) {
  return without(point_json, {"seed", "replica", "dump_every", "phi"});
}

}  // namespace rheo
