#pragma once
// Reading back what summarise_run (run_summary.h) stored for a done run: the per-run
// quantities and steady-state summary of analysis_json, and the key that identifies the
// replicas of one physical point.
#include <string>
#include <string_view>

#include "analysis/rheology_quantities.h"

namespace rheo {

// The quantities (eta_r, pressure, eta_n, n1, n2, mu_m, viscous_number, each {mean,
// std_error}; null or missing = NaN) and the steady-state summary of an analysis_json.
// The steady state's mean and std_error are eta_r's. Throws std::runtime_error on text
// that is not a JSON object.
analysis::RunRheology run_rheology_from_json(std::string_view analysis_json, double shear_rate,
                                             double eta_f);

// Canonical text of a point's JSON without the keys that tell replicas apart (`seed`,
// `replica`) or only control output (`dump_every`): equal keys, same physical point.
// Throws std::runtime_error on text that is not a JSON object.
std::string replica_group_key(std::string_view point_json);

// The same without `phi` too: points on one flow curve eta_r(phi) share it.
std::string flow_curve_key(std::string_view point_json);

}  // namespace rheo
