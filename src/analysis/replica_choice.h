#pragma once
// Which replicas of one physical point make its mean, and whether the point is still in
// doubt (docs/analysis.md, "Replicas decide"). A replica with a biased mean (no_plateau) is
// left out while at least kMinCleanReplicas others remain; from kMinReplicasForSpread
// replicas on, the point's error is their spread, which needs no autocorrelation time, so
// replicas whose only doubt is their own error bar do not make the point's error uncertain.
#include <cstddef>
#include <vector>

namespace rheo::analysis {

constexpr std::size_t kMinCleanReplicas = 2;
constexpr std::size_t kMinReplicasForSpread = 3;

struct ReplicaDoubt {
  bool biased = false;           // no_plateau
  bool error_uncertain = false;  // error_uncertain
};

struct ReplicaChoice {
  std::vector<std::size_t> used;      // indices of the replicas in the point's mean
  std::vector<std::size_t> left_out;  // biased replicas dropped from it
  bool no_plateau = false;            // fewer than kMinCleanReplicas clean: all used, flagged
  bool error_uncertain = false;       // a used replica's error is uncertain and too few
                                      // replicas are used for their spread to replace it
};

ReplicaChoice choose_replicas(const std::vector<ReplicaDoubt>& replicas);

}  // namespace rheo::analysis
