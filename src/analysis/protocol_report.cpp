#include "analysis/protocol_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "analysis/value_format.h"

namespace rheo::analysis {
namespace {

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::json mean_json(const MeanWithError& m) {
  return {{"mean", number(m.mean)}, {"std_error", number(m.std_error)}};
}

// The runs of each physical point (replica_group), in order of first appearance.
std::vector<std::vector<const ProtocolRun*>> replica_groups(const std::vector<ProtocolRun>& runs,
                                                            bool (*usable)(const ProtocolRun&)) {
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<const ProtocolRun*>> groups;
  for (const ProtocolRun& r : runs) {
    if (!usable(r)) continue;
    const auto [it, added] = index.emplace(r.replica_group, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(&r);
  }
  for (auto& g : groups)
    std::sort(g.begin(), g.end(), [](const ProtocolRun* a, const ProtocolRun* b) {
      return std::tie(a->replica, a->point_hash) < std::tie(b->replica, b->point_hash);
    });
  return groups;
}

bool oscillatory_ok(const ProtocolRun& r) { return r.analysis.ok() && r.analysis.oscillatory; }
bool reversal_ok(const ProtocolRun& r) {
  return r.analysis.ok() && r.analysis.reversal && !r.reversal_curve.strain.empty();
}

ModuliRow moduli_row(const std::vector<const ProtocolRun*>& group) {
  ModuliRow row;
  const ProtocolDescription& d = group.front()->analysis.description;
  row.phi = group.front()->phi;
  row.angular_frequency = d.angular_frequency;
  row.strain_amplitude = d.strain_amplitude;
  std::vector<MeanWithError> g1, g2, eta, delta, i3;
  row.steady_cycles = group.front()->analysis.oscillatory->moduli.n_steady;
  for (const ProtocolRun* r : group) {
    const OscillatoryResult& o = *r->analysis.oscillatory;
    g1.push_back(o.storage);
    g2.push_back(o.loss);
    eta.push_back(o.complex_viscosity);
    delta.push_back(o.phase_angle_degrees);
    i3.push_back(o.third_harmonic);
    row.steady_cycles = std::min(row.steady_cycles, o.moduli.n_steady);
    row.few_steady_cycles = row.few_steady_cycles || o.moduli.few_steady_cycles;
    row.point_hashes.push_back(r->point_hash);
  }
  row.storage = combine_replica_means(g1);
  row.loss = combine_replica_means(g2);
  row.complex_viscosity = combine_replica_means(eta);
  row.phase_angle_degrees = combine_replica_means(delta);
  row.third_harmonic = combine_replica_means(i3);
  return row;
}

std::string cell(const MeanWithError& m) { return format_with_error(m.mean, m.std_error); }

}  // namespace

MeanWithError combine_replica_means(const std::vector<MeanWithError>& values) {
  MeanWithError m;
  const auto n = static_cast<double>(values.size());
  if (values.empty()) return {NAN, NAN};
  if (values.size() == 1) return values.front();
  double pooled = 0, ss = 0;
  for (const auto& v : values) {
    m.mean += v.mean / n;
    pooled += v.std_error * v.std_error;
  }
  for (const auto& v : values) ss += (v.mean - m.mean) * (v.mean - m.mean);
  m.std_error = std::max(std::sqrt(ss / (n - 1)) / std::sqrt(n), std::sqrt(pooled) / n);
  return m;
}

LinearLimit linear_limit(const std::vector<ModuliRow>& rows) {
  LinearLimit limit;
  if (rows.size() < 2) return limit;
  limit.defined = true;
  const MeanWithError& ref = rows.front().loss;
  limit.strain_amplitude = rows.front().strain_amplitude;
  limit.whole_sweep = true;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double deviation = (rows[k].loss.mean - ref.mean) / std::abs(ref.mean);
    if (std::abs(deviation) <= kLinearTolerance) {
      limit.strain_amplitude = rows[k].strain_amplitude;
      continue;
    }
    limit.whole_sweep = false;
    limit.departure = deviation;
    limit.departure_amplitude = rows[k].strain_amplitude;
    const double error = std::hypot(rows[k].loss.std_error, ref.std_error);
    limit.departure_sigmas =
        error > 0 ? (rows[k].loss.mean - ref.mean) / error : std::copysign(INFINITY, deviation);
    break;
  }
  return limit;
}

std::vector<ModuliSweep> moduli_sweeps(const std::vector<ProtocolRun>& runs) {
  std::vector<ModuliRow> rows;
  for (const auto& group : replica_groups(runs, oscillatory_ok)) rows.push_back(moduli_row(group));
  std::set<double> omegas, amplitudes;
  for (const ModuliRow& r : rows) {
    omegas.insert(r.angular_frequency);
    amplitudes.insert(r.strain_amplitude);
  }
  const SweepKind kind = omegas.size() > 1 && amplitudes.size() == 1 ? SweepKind::kFrequency
                                                                     : SweepKind::kAmplitude;
  const auto varied = [kind](const ModuliRow& r) {
    return kind == SweepKind::kFrequency ? r.angular_frequency : r.strain_amplitude;
  };
  const auto fixed = [kind](const ModuliRow& r) {
    return kind == SweepKind::kFrequency ? r.strain_amplitude : r.angular_frequency;
  };
  std::map<std::pair<double, double>, ModuliSweep> by_key;
  for (const ModuliRow& r : rows) {
    ModuliSweep& s = by_key[{r.phi, fixed(r)}];
    s.kind = kind;
    s.phi = r.phi;
    s.fixed = fixed(r);
    s.rows.push_back(r);
  }
  std::vector<ModuliSweep> sweeps;
  for (auto& [key, s] : by_key) {
    std::stable_sort(s.rows.begin(), s.rows.end(),
                     [&](const ModuliRow& a, const ModuliRow& b) { return varied(a) < varied(b); });
    if (kind == SweepKind::kAmplitude) s.linear_limit = linear_limit(s.rows);
    sweeps.push_back(std::move(s));
  }
  return sweeps;
}

std::vector<ReversalRow> reversal_rows(const std::vector<ProtocolRun>& runs,
                                       const ReversalOptions& options) {
  std::vector<ReversalRow> rows;
  for (const auto& group : replica_groups(runs, reversal_ok)) {
    ReversalRow row;
    row.phi = group.front()->phi;
    row.reversal_strain = group.front()->analysis.description.reversal_strain;
    std::vector<ReversalCurve> curves;
    std::vector<RunRheology> forward;
    for (const ProtocolRun* r : group) {
      curves.push_back(r->reversal_curve);
      forward.push_back(r->reversal_curve.forward);
      row.point_hashes.push_back(r->point_hash);
    }
    row.forward = combine_replicas(forward).quantities.eta_r;
    row.response = analyse_reversal_replicas(curves, options);
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const ReversalRow& a, const ReversalRow& b) {
    return std::tie(a.phi, a.reversal_strain) < std::tie(b.phi, b.reversal_strain);
  });
  return rows;
}

std::vector<std::string> protocol_problems(const std::vector<ProtocolRun>& runs) {
  std::vector<std::string> problems;
  for (const ProtocolRun& r : runs) {
    if (!r.analysis.ok())
      problems.push_back(fmt::format("point {}: not analysed: {}", r.point_hash, r.analysis.error));
    else if (r.analysis.reversal && !r.analysis.reversal->response.ok())
      problems.push_back(fmt::format("point {}: reversal not analysed: {}", r.point_hash,
                                     r.analysis.reversal->response.error));
  }
  return problems;
}

std::string moduli_sweeps_text(const std::vector<ModuliSweep>& sweeps) {
  std::string out;
  for (const ModuliSweep& s : sweeps) {
    const bool amplitude = s.kind == SweepKind::kAmplitude;
    out += fmt::format("oscillatory {} sweep, phi = {:.4g}, {} = {:.4g}\n",
                       amplitude ? "amplitude" : "frequency", s.phi,
                       amplitude ? "omega" : "gamma_0", s.fixed);
    out += "  G', G'' in units of eta_f omega (G''/(eta_f omega) = eta'/eta_f), |eta*| in "
           "eta_f; each +- 1 s.e.\n";
    out += fmt::format("  {:>10}  {:>20}  {:>20}  {:>20}  {:>20}  {:>22}  {:>6}  {}\n",
                       amplitude ? "gamma_0" : "omega", "G'/(eta_f w)", "G''/(eta_f w)",
                       "|eta*|/eta_f", "delta (deg)", "I3/I1", "cycles", "replicas");
    for (const ModuliRow& r : s.rows) {
      out += fmt::format("  {:>10.4g}  {:>20}  {:>20}  {:>20}  {:>20}  {:>22}  {:>6}  {}{}\n",
                         amplitude ? r.strain_amplitude : r.angular_frequency, cell(r.storage),
                         cell(r.loss), cell(r.complex_viscosity), cell(r.phase_angle_degrees),
                         cell(r.third_harmonic), r.steady_cycles, r.point_hashes.size(),
                         r.few_steady_cycles ? "  few_steady_cycles" : "");
    }
    const LinearLimit& l = s.linear_limit;
    if (amplitude && l.defined && l.whole_sweep) {
      out += fmt::format("  linear regime: G'' stays within {:.0f} % of its gamma_0 = {:.4g} "
                         "value over the whole sweep (limit >= {:.4g})\n",
                         100 * kLinearTolerance, s.rows.front().strain_amplitude,
                         l.strain_amplitude);
    } else if (amplitude && l.defined) {
      out += fmt::format("  linear regime: G'' within {:.0f} % of its gamma_0 = {:.4g} value up "
                         "to gamma_0 = {:.4g}; at {:.4g} it is {:+.1f} % ({:+.1f} sigma{})\n",
                         100 * kLinearTolerance, s.rows.front().strain_amplitude,
                         l.strain_amplitude, l.departure_amplitude, 100 * l.departure,
                         l.departure_sigmas,
                         std::abs(l.departure_sigmas) < 2 ? ", not significant" : "");
    }
    out += "\n";
  }
  return out;
}

std::string reversal_text(const std::vector<ReversalRow>& rows) {
  if (rows.empty()) return "";
  std::string out =
      "shear reversal: eta_r = sigma_xy / (eta_f gdot) against the strain since the reversal; "
      "each +- 1 s.e.\n";
  out += fmt::format("  {:>7}  {:>7}  {:>16}  {:>16}  {:>14}  {:>16}  {:>16}  {:>22}  {}\n",
                     "phi", "gamma_1", "forward eta_r", "minimum eta_r", "at strain",
                     "recovery strain", "plateau", "plateau - steady", "replicas");
  for (const ReversalRow& r : rows) {
    const ReversalResponse& s = r.response;
    if (!s.ok()) {
      out += fmt::format("  {:>7.4g}  {:>7.4g}  {:>16}  not analysed: {}\n", r.phi,
                         r.reversal_strain, cell(r.forward), s.error);
      continue;
    }
    const std::string recovery =
        s.n_recovered == 0 ? std::string("not recovered") : cell(s.recovery_strain);
    const std::string difference =
        fmt::format("{} ({:+.1f} sigma)", format_with_error(s.plateau_difference,
                                                            s.plateau_difference_error),
                    s.plateau_difference_sigmas);
    out += fmt::format("  {:>7.4g}  {:>7.4g}  {:>16}  {:>16}  {:>14}  {:>16}  {:>16}  {:>22}  {}{}\n",
                       r.phi, r.reversal_strain, cell(r.forward), cell(s.minimum),
                       cell(s.minimum_strain), recovery, cell(s.plateau), difference,
                       s.n_replicas,
                       s.not_recovered && s.n_recovered > 0
                           ? fmt::format("  ({} of {} recovered)", s.n_recovered, s.n_replicas)
                           : std::string());
  }
  out += fmt::format("  recovery: the strain after the minimum where eta_r reaches {:.2g} x the "
                     "forward steady value; plateau from half the last strain\n",
                     rows.front().response.ok() && rows.front().forward.mean > 0
                         ? rows.front().response.recovery_threshold / rows.front().forward.mean
                         : ReversalOptions{}.recovery_fraction);
  return out;
}

std::string steps_text(const std::vector<ProtocolRun>& runs) {
  std::string out;
  for (const ProtocolRun& r : runs) {
    if (!r.analysis.ok() || !r.analysis.steps) continue;
    const ProtocolDescription& d = r.analysis.description;
    out += fmt::format("rate steps, point {}, phi = {:.4g}: R = {:.4g}, factor {:.4g}, {:.4g} "
                       "strain a step\n", r.point_hash, r.phi, d.shear_rate, d.step_factor,
                       d.step_strain);
    out += fmt::format("  {:>4}  {:>8}  {:>12}  {:>8}  {:>12}  {:>18}  {:>12}\n", "step",
                       "rate/R", "from strain", "samples", "first eta_r",
                       "eta_r (2nd half)", "transient");
    for (const RateStep& s : r.analysis.steps->steps)
      out += fmt::format("  {:>4}  {:>8.4g}  {:>12.4g}  {:>8}  {:>12.4g}  {:>18}  {:>+12.4g}{}\n",
                         s.index, s.rate / d.shear_rate, s.start_strain, s.n_samples,
                         s.initial_eta_r, cell(s.end.value()), s.transient,
                         s.complete ? "" : "  (incomplete)");
    out += "  transient: the first sample's eta_r after the switch minus the step's mean\n\n";
  }
  return out;
}

nlohmann::json moduli_sweeps_json(const std::vector<ModuliSweep>& sweeps) {
  nlohmann::json out = nlohmann::json::array();
  for (const ModuliSweep& s : sweeps) {
    nlohmann::json rows = nlohmann::json::array();
    for (const ModuliRow& r : s.rows)
      rows.push_back({{"phi", number(r.phi)},
                      {"angular_frequency", number(r.angular_frequency)},
                      {"strain_amplitude", number(r.strain_amplitude)},
                      {"storage_modulus", mean_json(r.storage)},
                      {"loss_modulus", mean_json(r.loss)},
                      {"complex_viscosity", mean_json(r.complex_viscosity)},
                      {"phase_angle_degrees", mean_json(r.phase_angle_degrees)},
                      {"third_harmonic", mean_json(r.third_harmonic)},
                      {"steady_cycles", r.steady_cycles},
                      {"few_steady_cycles", r.few_steady_cycles},
                      {"points", r.point_hashes}});
    nlohmann::json j = {{"kind", s.kind == SweepKind::kAmplitude ? "amplitude" : "frequency"},
                        {"phi", number(s.phi)},
                        {s.kind == SweepKind::kAmplitude ? "angular_frequency"
                                                         : "strain_amplitude",
                         number(s.fixed)},
                        {"modulus_unit", "eta_f omega"},
                        {"rows", rows}};
    if (s.linear_limit.defined) {
      const LinearLimit& l = s.linear_limit;
      j["linear_limit"] = {{"tolerance", kLinearTolerance},
                           {"strain_amplitude", number(l.strain_amplitude)},
                           {"whole_sweep", l.whole_sweep}};
      if (!l.whole_sweep) {
        j["linear_limit"]["departure_amplitude"] = number(l.departure_amplitude);
        j["linear_limit"]["departure"] = number(l.departure);
        j["linear_limit"]["departure_sigmas"] = number(l.departure_sigmas);
      }
    }
    out.push_back(j);
  }
  return out;
}

nlohmann::json reversal_rows_json(const std::vector<ReversalRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const ReversalRow& r : rows) {
    const ReversalResponse& s = r.response;
    nlohmann::json j = {{"phi", number(r.phi)},
                        {"reversal_strain", number(r.reversal_strain)},
                        {"forward_eta_r", mean_json(r.forward)},
                        {"points", r.point_hashes}};
    if (!s.ok()) {
      j["error"] = s.error;
    } else {
      j["n_replicas"] = s.n_replicas;
      j["minimum"] = mean_json(s.minimum);
      j["minimum_strain"] = mean_json(s.minimum_strain);
      j["recovery_threshold"] = number(s.recovery_threshold);
      j["recovery_strain"] = mean_json(s.recovery_strain);
      j["n_recovered"] = s.n_recovered;
      j["plateau"] = mean_json(s.plateau);
      j["plateau_difference"] = number(s.plateau_difference);
      j["plateau_difference_error"] = number(s.plateau_difference_error);
      j["plateau_difference_sigmas"] = number(s.plateau_difference_sigmas);
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace rheo::analysis
