#pragma once
// The stored runs a flow curve is made of (`flow-curve --campaign NAME --where COND`): the
// done runs of the selected points on the `results` view, as analysis::StoredRun records,
// and how many selected points are not done, by status. Read on the read-only query path.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "analysis/flow_curve_rows.h"
#include "store/results_store.h"

namespace rheo {

struct FlowCurveSelection {
  std::vector<analysis::StoredRun> runs;  // by phi, then point hash
  std::map<std::string, std::string> curve_key_of;  // point hash -> analysis::flow_curve_key
  std::map<std::string, std::int64_t> not_done;     // status -> selected points
};

// `campaign` empty = every campaign; else it must be stored (InputError "--campaign" naming
// the known ones). `where` empty = no condition; else one SQL condition on the results view,
// refused first as check_where_condition does (where_condition.h); any error of the
// statements is then InputError("--where", where, SQLite's message).
FlowCurveSelection select_flow_curve_runs(const ResultsStore& store, const std::string& campaign,
                                          const std::string& where);

// The distinct point hashes of the selection's runs, in their order.
std::vector<std::string> selected_point_hashes(const FlowCurveSelection& selection);

}  // namespace rheo
