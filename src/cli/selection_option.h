#pragma once
// The option a flow-curve selection came from, for errors about the selected points
// (mixed protocols or friction models): --campaign NAME, or --where CONDITION.
#include <string>

#include "cli/commands.h"

namespace rheo::cli {

inline std::string selection_field(const FlowCurveArgs& args) {
  return args.campaign.empty() ? "--where" : "--campaign";
}
inline std::string selection_value(const FlowCurveArgs& args) {
  return args.campaign.empty() ? args.where : args.campaign;
}

}  // namespace rheo::cli
