#pragma once
// From the stored done runs of a campaign to the rows of its flow curve: replicas of one
// physical point are combined (combine_replicas), their flags joined; and, after a fit,
// which stored points it used and why it left the others out.
#include <string>
#include <vector>

#include "analysis/flow_curve_table.h"
#include "analysis/quality_flags.h"
#include "analysis/rheology_quantities.h"
#include "analysis/viscosity_fits.h"

namespace rheo::analysis {

// One done run of a point, as the store has it.
struct StoredRun {
  std::string point_hash;
  std::string replica_group;  // equal for the replicas of one physical point
  int replica = 0;
  double phi = 0;
  double shear_rate = 0;
  QualityFlags flags;
  RunRheology run;  // per-run means and errors; steady_state.no_plateau is used
};

// A row of the flow curve and the stored points (replicas) it combines.
struct FlowCurvePoint {
  FlowCurveRow row;                       // row.point = the first replica's hash
  std::vector<std::string> point_hashes;  // by replica index, then hash
};

// Groups by replica_group; a point hash seen twice (a point shared by two campaigns) counts
// once. Per group: combine_replicas of the runs, n_replicas, the union of the runs' flags
// (a group with any no-plateau replica is no_plateau). Rows sorted by phi, shear rate, then
// group key. Runs of one group must agree on phi and shear rate (std::invalid_argument).
std::vector<FlowCurvePoint> group_replicas(const std::vector<StoredRun>& runs);

std::vector<FlowCurveRow> flow_curve_rows(const std::vector<FlowCurvePoint>& points);

// One stored point's part in a fit whose data were index-aligned with `points`.
struct FitPointOutcome {
  std::string point_hash;
  bool used = false;
  std::string reason;  // why it was left out; empty when used
};
// Every replica's hash of every row, with the row's outcome; a row neither used nor excluded
// (a fit that never ran) is reported unused with the fit's message as the reason.
std::vector<FitPointOutcome> fit_point_outcomes(const std::vector<FlowCurvePoint>& points,
                                                const FitResult& fit);

}  // namespace rheo::analysis
