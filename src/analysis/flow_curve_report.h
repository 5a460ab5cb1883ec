#pragma once
// What `flow-curve` prints: the table of the rows with notes on left-out and inflated
// replicas, each fit's report, the files written; or the same as one JSON document. Also
// the parameters of a fit as JSON, the form the store records them in (fits table).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/flow_curve_rows.h"
#include "analysis/viscosity_fits.h"

namespace rheo::analysis {

// A fit of the flow curve and, once recorded in the store, its id there.
struct FlowCurveFit {
  FitResult result;
  std::optional<std::int64_t> record_id;
};

struct FlowCurveReport {
  std::string db_path;
  std::string campaign;  // empty = every campaign
  std::string where;     // the --where condition; empty = none
  bool include_flagged = false;
  ControlMode control = ControlMode::rate;  // of every selected point (selection_control_mode)
  std::string normal_stress = "mean";       // the Boyer fits' P: "mean" or "yy"
  std::size_t n_runs = 0;             // stored runs the rows were made of
  std::vector<FlowCurvePoint> points;
  std::vector<FlowCurveFit> fits;     // fits.front(): the one whose phi_J or phi_m is quoted
  std::vector<std::string> warnings;
  std::map<std::string, std::string> files;  // "csv", "plot", "plot_mu_J" -> path written
};

// The report as text for a terminal: scope, aligned table (UTF-8 "±" counted as one
// column), notes, "warning: ..." lines, the fits, "fitted phi_J = ...", "wrote ...". The
// table's columns follow the control mode: rate phi, eta_r, mu_m, J, N1, N2, P; pressure
// J (imposed), phi, mu_yy, J_yy, eta_r, P_yy; stress phi, Sk_sigma (imposed), Sk_sigma and
// Sk measured (stiffness_numbers.h), sigma_xy, gdot, eta_r, mu_yy, P_yy.
std::string flow_curve_text(const FlowCurveReport& report);

// The same as JSON: db, campaign (null = every), where, include_flagged, control,
// normal_stress, rows, fits (with fit_id, null when not recorded), files, warnings.
// Controlled rows also have control, target, eta_f, shear_rate_measured, volume_fraction,
// shear_stress, P_yy, mu_yy, J_yy and (stress) stress_stiffness_number_measured,
// stiffness_number_measured. Non-finite numbers are null.
nlohmann::json flow_curve_json(const FlowCurveReport& report);

// {"order": [...], "parameters": {name: {value, std_error, fixed}}, "covariance": [[...]],
// "error_scale": x}, non-finite numbers null.
nlohmann::json fit_parameters_json(const FitResult& fit);

}  // namespace rheo::analysis
