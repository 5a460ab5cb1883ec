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
  std::string history_group;  // equal for points that differ only in their start history
  bool continued = false;     // a warm start: it continues from a neighbour's state
  int replica = 0;
  double phi = 0;
  double shear_rate = 0;
  QualityFlags flags;  // no_plateau and error_uncertain decide (stored_run_flags)
  RunRheology run;     // per-run means and errors; steady_state's n_retained, n_effective
                       // size an uncertain error's inflation, its reasons go into notes
  // From the point's JSON (docs/analysis.md, "Controlled runs"): its control mode and
  // dimensionless target (J for pressure, the stress stiffness number for stress, 0 for
  // rate); eta_f from the stored settings (NaN when not known).
  ControlMode control = ControlMode::rate;
  double target = 0;
  double eta_f = NAN;
};

// A replica of a row that is not in the row's mean, and why.
struct LeftOutReplica {
  std::string point_hash;
  std::string reason;  // "no_plateau (significant drift)"
};

// A replica whose error entered the row multiplied by uncertain_error_factor.
struct InflatedReplica {
  std::string point_hash;
  double factor = 1;
  std::string reason;  // "error_uncertain (autocorrelation time unresolved)"
};

// A row of the flow curve and the stored points (replicas) it combines.
struct FlowCurvePoint {
  FlowCurveRow row;                       // row.point = the first replica's hash
  std::vector<std::string> point_hashes;  // every replica, by replica index, then hash
  std::vector<LeftOutReplica> left_out;   // replicas with a biased mean, not in row's mean
  std::vector<InflatedReplica> inflated;  // used replicas whose error was inflated
  std::string history_group;              // the replicas' (StoredRun::history_group)
  bool continued = false;                 // its replicas continue from a neighbour's state
};

// Groups by replica_group; a point hash seen twice (a point shared by two campaigns) counts
// once. Per group (choose_replicas, replica_choice.h): replicas with a biased mean are left
// out while two clean ones remain; the errors of error_uncertain replicas are inflated
// (uncertain_error.h); combine_replicas of the runs kept gives the quantities, n_replicas
// counts them. Flags: the union of every replica's flags other than no_plateau and
// error_uncertain, which the choice sets. The row takes the first replica's control,
// target and eta_f. Rows sorted by phi, shear rate, target, then group key.
// Runs of one group must agree on phi and shear rate (std::invalid_argument).
std::vector<FlowCurvePoint> group_replicas(const std::vector<StoredRun>& runs);

std::vector<FlowCurveRow> flow_curve_rows(const std::vector<FlowCurvePoint>& points);

// The one control mode of the runs (rate when there are none); std::invalid_argument naming
// the modes when they mix: a flow curve is made of one kind of rheometer run.
ControlMode selection_control_mode(const std::vector<StoredRun>& runs);

// One stored point's part in a fit whose data were index-aligned with `points`.
struct FitPointOutcome {
  std::string point_hash;
  bool used = false;
  std::string reason;  // why it was left out; empty when used
};
// Every replica's hash of every row, with the row's outcome (a replica left out of its row's
// mean is unused, with that reason); a row neither used nor excluded (a fit that never ran)
// is reported unused with the fit's message as the reason.
std::vector<FitPointOutcome> fit_point_outcomes(const std::vector<FlowCurvePoint>& points,
                                                const FitResult& fit);

}  // namespace rheo::analysis
