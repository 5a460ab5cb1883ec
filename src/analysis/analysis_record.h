#pragma once
// analysis_json, the per-run analysis a done run stores (docs/store.md), encoded and
// decoded in this one place: the quantities (eta_r, pressure, eta_n, n1, n2, mu_m,
// viscous_number, shear_rate, volume_fraction, shear_stress, pressure_yy, mu_yy,
// viscous_number_yy, each {mean, std_error}), the steady-state summary, the control
// ({mode, shear_rate, target, volume_fraction}), the controlled output's steady state
// (output_steady_state, stress and pressure modes only) and the contact statistics. A
// protocol run stores its own analysis under "protocol" instead of the quantities
// (analysis/protocol_analysis.h); stress-activated friction adds "friction"
// (run/run_summary.cpp, read by store/thickening_runs.h).
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "analysis/quality_flags.h"
#include "analysis/rheology_quantities.h"

namespace rheo::analysis {

// {"mean": m, "std_error": e}, a non-finite number as null: the form of every quantity in
// analysis_json and in flow-curve's JSON report.
nlohmann::json mean_with_error_json(const MeanWithError& value);

// {"mean_overlap_over_a": ..., "contact_number": ...} (missing = null): the contacts of
// every stored run, steady or protocol (run/run_summary.cpp).
nlohmann::json contacts_json(std::optional<double> mean_overlap_over_a,
                             std::optional<double> contact_number);

// The analysis_json text of a run: its quantities, its steady state and its contacts
// (mean overlap over a, contact number; missing = null).
std::string analysis_record_json(const RunRheology& run,
                                 std::optional<double> mean_overlap_over_a,
                                 std::optional<double> contact_number);

// The quantities (each {mean, std_error}; null or missing = NaN, so a record from before
// the controlled quantities reads them as NaN), the steady-state summary, the control (a
// missing "control" = rate mode; control.shear_rate = shear_rate) and, when stored, the
// output's steady state of an analysis_json.
// The steady state's mean and std_error are eta_r's. A steady state stored before
// error_uncertain existed (no "error_uncertain" key) had every doubt under no_plateau: its
// reasons are sorted into the two kinds again (is_error_uncertainty_reason), so an old
// store reads as a new one would have been written. Throws std::runtime_error on text that
// is not a JSON object.
RunRheology run_rheology_from_json(std::string_view analysis_json, double shear_rate,
                                             double eta_f);

// The flags of a stored run: its quality_flags column, with no_plateau and error_uncertain
// those of analysis_json's steady state (read as above) when it has one. So a run stored
// as no_plateau only because its autocorrelation time was unresolved is error_uncertain.
// Throws std::runtime_error on text that is not a JSON object.
QualityFlags stored_run_flags(const QualityFlags& column,
                                        std::string_view analysis_json);

}  // namespace rheo::analysis
