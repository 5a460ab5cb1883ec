#pragma once
// The flow-curve table (one row per campaign point, replicas combined) and its CSV form.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "analysis/quality_flags.h"
#include "analysis/rheology_quantities.h"
#include "spec/control_mode.h"

namespace rheo::analysis {

struct FlowCurveRow {
  std::string point;  // the point's identifier (hash) in the store
  double phi = 0;
  double shear_rate = 0;
  std::size_t n_replicas = 0;
  RheologyQuantities quantities;
  QualityFlags flags;
  // The point's control (docs/analysis.md, "Controlled runs"). target: the imposed J
  // (pressure), the stress stiffness number (stress), 0 (rate).
  ControlMode control = ControlMode::rate;
  double target = 0;
  double eta_f = NAN;  // LAMMPS units; NaN when not known
};

// Columns, in order: point, phi, shear_rate, n_replicas, then value and *_err for eta_r,
// eta_n, N1, N2, mu_m, J, pressure, then flags (comma list, quoted). When any row is
// controlled (stress or pressure), after flags: control, target, eta_f, then value and
// *_err for shear_rate_measured, volume_fraction, shear_stress, P_yy, mu_yy, J_yy (a rate
// campaign's CSV is unchanged). Numbers are written with 17 significant digits, so a round
// trip is exact.
std::vector<std::string> flow_curve_csv_columns();
std::vector<std::string> controlled_csv_columns();  // the columns after flags
void write_flow_curve_csv(std::ostream& out, const std::vector<FlowCurveRow>& rows);
// Columns are matched by header name (any order); throws std::runtime_error on a missing
// column, a malformed number, an unknown flag or control mode. Without the controlled
// columns the rows are rate rows.
std::vector<FlowCurveRow> read_flow_curve_csv(std::istream& in);

void write_flow_curve_csv(const std::filesystem::path& path, const std::vector<FlowCurveRow>& rows);
std::vector<FlowCurveRow> read_flow_curve_csv(const std::filesystem::path& path);

}  // namespace rheo::analysis
