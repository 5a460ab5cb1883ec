#pragma once
// Reading back what summarise_run (run_summary.h) stored for a done run: the per-run
// quantities and steady-state summary of analysis_json, and the key that identifies the
// replicas of one physical point.
#include <string>
#include <string_view>

#include "analysis/quality_flags.h"
#include "analysis/rheology_quantities.h"

namespace rheo {

// The quantities (eta_r, pressure, eta_n, n1, n2, mu_m, viscous_number, each {mean,
// std_error}; null or missing = NaN) and the steady-state summary of an analysis_json.
// The steady state's mean and std_error are eta_r's. A steady state stored before
// error_uncertain existed (no "error_uncertain" key) had every doubt under no_plateau: its
// reasons are sorted into the two kinds again (is_error_uncertainty_reason), so an old
// store reads as a new one would have been written. Throws std::runtime_error on text that
// is not a JSON object.
analysis::RunRheology run_rheology_from_json(std::string_view analysis_json, double shear_rate,
                                             double eta_f);

// The flags of a stored run: its quality_flags column, with no_plateau and error_uncertain
// those of analysis_json's steady state (read as above) when it has one. So a run stored
// as no_plateau only because its autocorrelation time was unresolved is error_uncertain.
// Throws std::runtime_error on text that is not a JSON object.
analysis::QualityFlags stored_run_flags(const analysis::QualityFlags& column,
                                        std::string_view analysis_json);

// Canonical text of a point's JSON without the keys that tell replicas apart (`seed`,
// `replica`) or only control output (`dump_every`): equal keys, same physical point.
// Throws std::runtime_error on text that is not a JSON object.
std::string replica_group_key(std::string_view point_json);

// The same without `phi` too: points on one flow curve eta_r(phi) share it.
std::string flow_curve_key(std::string_view point_json);

}  // namespace rheo
