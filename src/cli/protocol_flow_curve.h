#pragma once
// `flow-curve` on a selection of protocol points (docs/analysis.md, "Protocol reports"):
// the stored series of each done run re-analysed with analyse_protocol, then oscillatory
// sweeps, reversal summaries or rate-step tables instead of the steady flow curve.
#include <optional>

#include "cli/commands.h"
#include "store/flow_curve_selection.h"
#include "store/results_store.h"

namespace rheo::cli {

// Empty when every selected point is steady (the flow curve proper); else the exit status
// after printing the protocol report. Points of different protocols, or protocol points
// with steady ones, are InputError (--campaign or --where); --csv is refused for them.
std::optional<int> protocol_flow_curve(const FlowCurveArgs& args, const ResultsStore& store,
                                       const FlowCurveSelection& selection);

}  // namespace rheo::cli
