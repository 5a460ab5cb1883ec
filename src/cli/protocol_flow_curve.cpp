#include "cli/protocol_flow_curve.h"

#include <fmt/format.h>

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/point_keys.h"
#include "analysis/protocol_plots.h"
#include "analysis/protocol_report.h"
#include "cli/selection_option.h"
#include "common/input_error.h"
#include "store/protocol_runs.h"

namespace rheo::cli {
namespace {

using analysis::ProtocolRun;

// Keys a protocol sweep may vary besides phi: the amplitude, and with omega the rate
// numbers built on it, the cycles and the strain they make.
std::vector<std::string> protocol_warnings(const FlowCurveSelection& selection) {
  static const std::set<std::string> varied = {"phi",    "strain_amplitude", "stiffness_number",
                                               "stokes_number", "cycles", "strain"};
  std::vector<std::string> curve_keys;
  for (const auto& [hash, key] : selection.curve_key_of) curve_keys.push_back(key);
  std::string list;
  for (const auto& k : analysis::differing_keys(curve_keys))
    if (!varied.count(k)) list += (list.empty() ? "" : ", ") + k;
  std::vector<std::string> warnings;
  if (!list.empty())
    warnings.push_back("the selected points differ in more than phi, the amplitude and the "
                       "frequency (" + list + "): select one set with --campaign or --where");
  for (const auto& [status, n] : selection.not_done)
    warnings.push_back(fmt::format("{} {} point(s) not shown (only done points are)", n, status));
  return warnings;
}

}  // namespace

std::optional<int> protocol_flow_curve(const FlowCurveArgs& args, const ResultsStore& store,
                                       const FlowCurveSelection& selection) {
  const auto stored = stored_protocol_runs(store, selected_point_hashes(selection));

  std::set<std::string> protocols;
  for (const auto& [hash, run] : stored)
    protocols.insert(to_string(analysis::protocol_description_from_json(run.point_json, 1)
                                   .protocol));
  if (protocols.empty() || (protocols.size() == 1 && *protocols.begin() == "steady"))
    return std::nullopt;
  if (protocols.size() > 1) {
    std::string list;
    for (const auto& p : protocols) list += (list.empty() ? "" : ", ") + p;
    throw InputError(selection_field(args), selection_value(args),
                     "the selected points mix protocols (" + list +
                         "): select one protocol with --campaign or --where");
  }
  const ShearProtocol protocol = *parse_shear_protocol(*protocols.begin());
  if (!args.csv.empty())
    throw InputError("--csv", args.csv, "no CSV table for protocol campaigns (use --json)");

  std::vector<ProtocolRun> runs;
  std::set<std::string> seen;
  for (const auto& r : selection.runs) {
    if (!seen.insert(r.point_hash).second) continue;
    const auto it = stored.find(r.point_hash);
    if (it == stored.end()) continue;
    ProtocolRun run;
    run.point_hash = r.point_hash;
    run.replica_group = r.replica_group;
    run.replica = r.replica;
    run.phi = r.phi;
    const auto description =
        analysis::protocol_description_from_json(it->second.point_json, r.shear_rate);
    run.analysis = analysis::analyse_protocol(store.stress_series(it->second.run_id),
                                              description, r.eta_f);
    if (run.analysis.reversal) run.reversal_curve = run.analysis.reversal->curve;
    runs.push_back(std::move(run));
  }

  std::vector<std::string> warnings = protocol_warnings(selection);
  const std::vector<std::string> problems = analysis::protocol_problems(runs);
  std::vector<analysis::ModuliSweep> sweeps;
  std::vector<analysis::ReversalRow> reversals;
  if (protocol == ShearProtocol::oscillatory) sweeps = analysis::moduli_sweeps(runs);
  if (protocol == ShearProtocol::reversal) reversals = analysis::reversal_rows(runs);

  nlohmann::json files = nlohmann::json::object();
  std::string file_error;
  if (!args.plot.empty()) {
    analysis::PlotOptions options;
    if (!args.campaign.empty()) options.title = "campaign " + args.campaign;
    try {
      if (protocol == ShearProtocol::oscillatory) {
        analysis::plot_moduli_sweeps(sweeps, args.plot, options);
        files["plot"] = args.plot;
      } else if (protocol == ShearProtocol::reversal) {
        std::vector<analysis::StrainCurve> curves;
        for (const auto& row : reversals) {
          if (!row.response.ok()) continue;
          curves.push_back({fmt::format("φ = {:.4g}, γ₁ = {:.4g} ({} replica{})", row.phi,
                                        row.reversal_strain, row.response.n_replicas,
                                        row.response.n_replicas == 1 ? "" : "s"),
                            row.response.strain, row.response.mean, row.response.std_error,
                            row.forward.mean});
        }
        analysis::plot_strain_curves(curves, "strain since the reversal", args.plot, options);
        files["plot"] = args.plot;
      } else {
        warnings.push_back("no figure for rate steps (see `series --point HASH --plot`)");
      }
    } catch (const std::invalid_argument& e) {
      warnings.push_back(fmt::format("no figure: {}", e.what()));
    } catch (const std::exception& e) {
      file_error = e.what();
    }
  }

  if (args.json) {
    nlohmann::json j = {{"db", args.db_path},
                        {"campaign", args.campaign.empty() ? nlohmann::json()
                                                           : nlohmann::json(args.campaign)},
                        {"where", args.where},
                        {"protocol", to_string(protocol)},
                        {"n_runs", runs.size()},
                        {"problems", problems},
                        {"warnings", warnings},
                        {"files", files}};
    if (protocol == ShearProtocol::oscillatory) j["sweeps"] = analysis::moduli_sweeps_json(sweeps);
    if (protocol == ShearProtocol::reversal)
      j["reversals"] = analysis::reversal_rows_json(reversals);
    if (protocol == ShearProtocol::steps) {
      j["steps"] = nlohmann::json::array();
      for (const auto& r : runs)
        j["steps"].push_back({{"point", r.point_hash}, {"phi", r.phi},
                              {"analysis", analysis::protocol_json(r.analysis)}});
    }
    fmt::print("{}\n", j.dump(2));
    for (const auto& w : warnings) fmt::print(stderr, "flow-curve: warning: {}\n", w);
  } else {
    fmt::print("{} done {} run(s) of {}{}\n\n", runs.size(), to_string(protocol),
               args.campaign.empty() ? "every campaign" : "campaign " + args.campaign,
               args.where.empty() ? "" : " where " + args.where);
    if (protocol == ShearProtocol::oscillatory) fmt::print("{}", analysis::moduli_sweeps_text(sweeps));
    if (protocol == ShearProtocol::reversal) fmt::print("{}\n", analysis::reversal_text(reversals));
    if (protocol == ShearProtocol::steps) fmt::print("{}", analysis::steps_text(runs));
    for (const auto& p : problems) fmt::print("note: {}\n", p);
    for (const auto& w : warnings) fmt::print("warning: {}\n", w);
    for (const auto& [name, path] : files.items())
      fmt::print("wrote {}: {}\n", name, path.get<std::string>());
  }
  if (file_error.empty()) return 0;
  fmt::print(stderr, "flow-curve: error: an output file was not written: {}\n", file_error);
  return 1;
}

}  // namespace rheo::cli
