// `rheo-campaign flow-curve` and `series`: placeholders until the analysis lands.
#include <fmt/format.h>

#include "cli/commands.h"

namespace rheo::cli {
int flow_curve_command(const FlowCurveArgs&) {
  fmt::print(stderr, "flow-curve: not built yet\n");
  return 1;
}
int series_command(const SeriesArgs&) {
  fmt::print(stderr, "series: not built yet\n");
  return 1;
}
}  // namespace rheo::cli
