#pragma once
// The judgement of `rheo-campaign convergence` (docs/numerics.md, "Convergence report"):
// a ladder of settings of one point, one numerical factor ("axis") at a time; each axis's
// last row is its finest setting and the reference of that axis. Pure: no I/O.
#include <string>
#include <vector>

namespace rheo::analysis {

struct ConvergenceRow {
  std::string axis;  // "base" for the point as given (row 0), else the factor varied
  bool done = false;
  double eta_r = 0, eta_r_err = 0;
  double cost = 0;   // wall seconds per strain unit
  // Filled by assess_convergence:
  bool reference = false;  // the finest row of its axis
  double error = 0, error_err = 0;  // relative to the reference; NaN when not comparable
  bool pareto = false;
};

struct AxisError {
  std::string axis;
  double error = 0, error_err = 0;  // base row against that axis's reference
};

struct ConvergenceReport {
  std::vector<ConvergenceRow> rows;
  std::vector<AxisError> base_errors;  // one per axis, in order of first appearance
  int recommended = -1;                // index into rows, -1 when none qualifies
};

// Relative error of each row against its axis's reference, error_err = combined standard
// error / reference (a row sharing its reference's packing is positively correlated with
// it, so this overstates the noise: conservative). The base row gets the largest |error|
// over the axes. Pareto front: the non-reference rows that no other is both cheaper than
// and closer to its reference. Recommended: the cheapest non-reference row with
// |error| <= tolerance or within 2 combined standard errors.
ConvergenceReport assess_convergence(std::vector<ConvergenceRow> rows, double tolerance);

}  // namespace rheo::analysis
