#include "analysis/replica_choice.h"

namespace rheo::analysis {

ReplicaChoice choose_replicas(const std::vector<ReplicaDoubt>& replicas) {
  ReplicaChoice c;
  std::vector<std::size_t> clean, biased;
  for (std::size_t i = 0; i < replicas.size(); ++i)
    (replicas[i].biased ? biased : clean).push_back(i);
  if (biased.empty() || clean.size() < kMinCleanReplicas) {
    // Nothing to leave out, or too little left: the mean of all, flagged if any is biased
    // (a single run keeps its own verdict).
    for (std::size_t i = 0; i < replicas.size(); ++i) c.used.push_back(i);
    c.no_plateau = !biased.empty();
  } else {
    c.used = clean;
    c.left_out = biased;
  }
  if (c.used.size() < kMinReplicasForSpread)
    for (std::size_t i : c.used)
      c.error_uncertain = c.error_uncertain || replicas[i].error_uncertain;
  return c;
}

}  // namespace rheo::analysis
