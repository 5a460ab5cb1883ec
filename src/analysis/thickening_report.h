#pragma once
// `flow-curve` on a shear-thickening campaign (stress-activated friction, docs/analysis.md
// "Shear thickening campaigns"): the rows in units of the onset stress sigma*, the per-phi
// summary (thickening_summary.h), the Wyart-Cates fit over all points, the predicted DST
// onset and the per-phi steepest slope (wyart_cates_fit.h); as text or one JSON document.
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/flow_curve_rows.h"
#include "analysis/thickening_state.h"
#include "analysis/thickening_summary.h"
#include "analysis/wyart_cates_fit.h"

namespace rheo::analysis {

// What a stored thickening point says of its friction (point JSON and analysis_json).
struct PointFriction {
  double ratio = NAN;                // stress_ratio (stress control) or rate_ratio (rate)
  double onset_stress = NAN;         // sigma*, LAMMPS units
  double frictional_fraction = NAN;  // critical_load: share of frictional touching pairs
};

struct ThickeningRow {
  std::string point;                      // the first replica's hash
  std::vector<std::string> point_hashes;  // every replica
  double phi = 0;
  ControlMode control = ControlMode::rate;
  double ratio = NAN;         // the point's nominal stress_ratio or rate_ratio
  double onset_stress = NAN;  // sigma*, LAMMPS units
  MeanWithError stress;       // measured sigma_xy / sigma*
  MeanWithError shear_rate;   // measured gdot in units of sigma*/eta_f
  MeanWithError eta_r;
  double frictional_fraction = NAN;  // mean over the replicas kept; NaN = not stored
  QualityFlags flags;
  std::size_t n_replicas = 0;
  std::vector<LeftOutReplica> left_out;
  std::vector<InflatedReplica> inflated;
};

// One row of a flow-curve point (replicas already combined). sigma* is the stored
// onset_stress of the first replica; without one, the point's own scale over its ratio
// (sigma_t/stress_ratio, eta_f gdot/rate_ratio). The measured stress is sigma_xy/sigma*
// (under rate control that is eta_r x rate_ratio, which stands in when sigma_xy is not
// stored); the rate is gdot eta_f/sigma* (rate_ratio, error 0, under rate control).
ThickeningRow thickening_row(const FlowCurvePoint& point,
                             const std::map<std::string, PointFriction>& friction);

// Index-aligned with the rows: measured s with its error, eta_r with its error; flagged
// rows excluded (their fit-excluding flags) unless include_flagged.
WyartCatesData wyart_cates_data(const std::vector<ThickeningRow>& rows, bool include_flagged);
std::vector<ThickeningPoint> thickening_points(const std::vector<ThickeningRow>& rows);

// The fitted law's steepest thickening at one phi and its DST stress range.
struct PhiSlope {
  double phi = 0;
  ThickeningSlope max_slope;
  DstStressRange dst;
};

struct ThickeningReport {
  std::string friction_model;  // "critical_load" or "repulsion"
  std::vector<ThickeningRow> rows;  // by phi, then measured stress
  ThickeningSummaries summaries;    // indices into rows
  WyartCatesFit fit;
  DstOnset onset;
  std::vector<PhiSlope> slopes;  // per phi of the summaries, when the fit converged
  // The selection, for the text and JSON.
  std::string db_path, campaign, where;
  bool include_flagged = false;
  std::size_t n_runs = 0;
  std::vector<std::string> warnings;
  std::map<std::string, std::string> files;  // "plot", "plot_rate", ... -> path written
};

// Sorts the rows (phi, then measured stress) and fills summaries, fit, onset and slopes.
void analyse_thickening(ThickeningReport* report, WyartCatesLaw law);

std::string thickening_text(const ThickeningReport& report);
// {db, campaign, where, friction_model, include_flagged, n_runs, rows, summaries,
// wyart_cates: {law, converged, message, parameters {name: {value, std_error, fixed}},
// covariance, chi2, dof, chi2_per_dof, error_scale, used, excluded}, dst_onset, slopes,
// files, warnings}; non-finite numbers as null.
nlohmann::json thickening_json(const ThickeningReport& report);

}  // namespace rheo::analysis
