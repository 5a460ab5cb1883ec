#include "analysis/analysis_record.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rheo::analysis {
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

MeanWithError value(const nlohmann::json& record, const char* key) {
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
void read_doubts(const nlohmann::json& s, SteadyStateEstimate& ss) {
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
    (is_error_uncertainty_reason(r) ? uncertain : biased).push_back(r);
  if (uncertain.empty()) return;  // unchanged (also a flag without reasons stays biased)
  ss.no_plateau = !biased.empty();
  ss.no_plateau_reason = joined(biased);
  ss.error_uncertain = true;
  ss.error_uncertain_reason = joined(uncertain);
}

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

nlohmann::json steady_state_json(const SteadyStateEstimate& ss) {
  return {{"cut_index", ss.cut_index},
          {"cut_strain", ss.cut_strain},
          {"cut_at_limit", ss.cut_at_limit},
          {"n_retained", ss.n_retained},
          {"statistical_inefficiency", ss.statistical_inefficiency},
          {"n_effective", ss.n_effective},
          {"correlation_strain", ss.correlation_strain},
          {"trend_slope", ss.trend_slope},
          {"trend_slope_error", ss.trend_slope_error},
          {"no_plateau", ss.no_plateau},
          {"no_plateau_reason", ss.no_plateau_reason},
          {"error_uncertain", ss.error_uncertain},
          {"error_uncertain_reason", ss.error_uncertain_reason}};
}

void read_steady_state(const nlohmann::json& s, SteadyStateEstimate& ss) {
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

// The quantities of analysis_json by key, in the order they are written.
struct QuantityKey {
  const char* key;
  MeanWithError RheologyQuantities::*member;
};
constexpr QuantityKey kQuantityKeys[] = {
    {"eta_r", &RheologyQuantities::eta_r},
    {"pressure", &RheologyQuantities::pressure},
    {"eta_n", &RheologyQuantities::eta_n},
    {"n1", &RheologyQuantities::n1},
    {"n2", &RheologyQuantities::n2},
    {"mu_m", &RheologyQuantities::mu_m},
    {"viscous_number", &RheologyQuantities::viscous_number},
    {"shear_rate", &RheologyQuantities::shear_rate},
    {"volume_fraction", &RheologyQuantities::volume_fraction},
    {"shear_stress", &RheologyQuantities::shear_stress},
    {"pressure_yy", &RheologyQuantities::pressure_yy},
    {"mu_yy", &RheologyQuantities::mu_yy},
    {"viscous_number_yy", &RheologyQuantities::viscous_number_yy},
};

const char* output_quantity(ControlMode mode) {
  return mode == ControlMode::stress ? "shear_rate" : "volume_fraction";
}

}  // namespace

nlohmann::json contacts_json(std::optional<double> mean_overlap_over_a,
                             std::optional<double> contact_number) {
  const auto optional_json = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"mean_overlap_over_a", optional_json(mean_overlap_over_a)},
          {"contact_number", optional_json(contact_number)}};
}

nlohmann::json mean_with_error_json(const MeanWithError& v) {
  return {{"mean", finite_or_null(v.mean)}, {"std_error", finite_or_null(v.std_error)}};
}

std::string analysis_record_json(const RunRheology& run,
                                 std::optional<double> mean_overlap_over_a,
                                 std::optional<double> contact_number) {
  nlohmann::json record = nlohmann::json::object();
  for (const QuantityKey& k : kQuantityKeys)
    record[k.key] = mean_with_error_json(run.quantities.*(k.member));
  record["steady_state"] = steady_state_json(run.steady_state);
  const RunControl& control = run.control;
  record["control"] = {{"mode", to_string(control.mode)},
                       {"shear_rate", finite_or_null(control.shear_rate)},
                       {"target", finite_or_null(control.target)},
                       {"volume_fraction", finite_or_null(control.volume_fraction)}};
  if (control.mode != ControlMode::rate) {
    nlohmann::json out = steady_state_json(run.output_steady_state);
    out["quantity"] = output_quantity(control.mode);
    out["mean"] = finite_or_null(run.output_steady_state.mean);
    out["std_error"] = finite_or_null(run.output_steady_state.std_error);
    record["output_steady_state"] = out;
  }
  record["contacts"] = contacts_json(mean_overlap_over_a, contact_number);
  return record.dump();
}

RunRheology run_rheology_from_json(std::string_view analysis_json, double shear_rate,
                                             double eta_f) {
  const nlohmann::json record = parse_object(analysis_json, "analysis_json");
  RunRheology run;
  run.shear_rate = shear_rate;
  run.eta_f = eta_f;
  auto& q = run.quantities;
  for (const QuantityKey& k : kQuantityKeys) q.*(k.member) = value(record, k.key);

  auto& ss = run.steady_state;
  ss.mean = q.eta_r.mean;
  ss.std_error = q.eta_r.std_error;
  const auto it = record.find("steady_state");
  if (it != record.end() && it->is_object()) read_steady_state(*it, ss);

  run.control.shear_rate = shear_rate;
  const auto c = record.find("control");
  if (c != record.end() && c->is_object()) {
    run.control.mode =
        parse_control_mode(c->value("mode", std::string("rate"))).value_or(ControlMode::rate);
    run.control.target = number_or_nan(*c, "target");
    run.control.volume_fraction = number_or_nan(*c, "volume_fraction");
  }
  const auto o = record.find("output_steady_state");
  if (o != record.end() && o->is_object()) {
    read_steady_state(*o, run.output_steady_state);
    run.output_steady_state.mean = number_or_nan(*o, "mean");
    run.output_steady_state.std_error = number_or_nan(*o, "std_error");
  }
  return run;
}

QualityFlags stored_run_flags(const QualityFlags& column,
                                        std::string_view analysis_json) {
  const nlohmann::json record = parse_object(analysis_json, "analysis_json");
  const auto it = record.find("steady_state");
  if (it == record.end() || !it->is_object()) return column;
  SteadyStateEstimate ss;
  read_doubts(*it, ss);
  QualityFlags flags = column;
  flags.erase(QualityFlag::kNoPlateau);
  flags.erase(QualityFlag::kErrorUncertain);
  if (ss.no_plateau) flags.insert(QualityFlag::kNoPlateau);
  if (ss.error_uncertain) flags.insert(QualityFlag::kErrorUncertain);
  return flags;
}

}  // namespace rheo::analysis
