#pragma once
// `flow-curve` on a selection of stress-activated friction points (friction_model
// critical_load or repulsion; docs/analysis.md, "Shear thickening campaigns"): rows in
// units of the onset stress sigma*, per-phi thickening summaries, the Wyart-Cates fit, the
// predicted DST onset, and figures, instead of the steady flow curve.
#include <optional>

#include "cli/commands.h"
#include "store/flow_curve_selection.h"
#include "store/results_store.h"

namespace rheo::cli {

// Empty when every selected point has constant friction (the flow curve proper); else the
// exit status after printing the thickening report. Points of different friction models
// are InputError (--campaign or --where); so is --csv.
std::optional<int> thickening_flow_curve(const FlowCurveArgs& args, const ResultsStore& store,
                                         const FlowCurveSelection& selection);

}  // namespace rheo::cli
