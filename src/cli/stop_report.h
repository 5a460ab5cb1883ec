#pragma once
// What `run` and `convergence` say and return when a stop signal ended them.
#include <cstdio>
#include <cstring>

#include "run/campaign_runner.h"

namespace rheo::cli {

// Prints the interruption to stderr and returns the shell's status for the signal,
// 128 + its number (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
inline int report_stop(const CampaignRunSummary& summary) {
  std::fprintf(stderr,
               "rheo-campaign: interrupted by SIG%s: %zu running point(s) stopped and recorded; "
               "run the same command again to continue them\n",
               sigabbrev_np(summary.stop_signal) ? sigabbrev_np(summary.stop_signal) : "?",
               summary.interrupted);
  return 128 + summary.stop_signal;
}

}  // namespace rheo::cli
