#include "run/point_chains.h"

#include <unordered_map>

namespace rheo {

std::vector<std::size_t> predecessor_indices(const std::vector<PointRecord>& records) {
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t k = 0; k < records.size(); ++k) index.emplace(records[k].hash, k);
  std::vector<std::size_t> predecessors(records.size(), records.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto found = index.find(records[k].point.continues_from);
    if (!records[k].point.continues_from.empty() && found != index.end())
      predecessors[k] = found->second;
  }
  return predecessors;
}

std::vector<std::size_t> chain_numbers(const std::vector<PointRecord>& records) {
  const auto predecessors = predecessor_indices(records);
  std::vector<std::size_t> chains(records.size(), 0);
  std::size_t next = 0;
  // A predecessor comes before its successor (the spec's order), but follow the links
  // all the same rather than rely on it.
  std::vector<bool> numbered(records.size(), false);
  for (std::size_t k = 0; k < records.size(); ++k) {
    std::vector<std::size_t> path;
    std::size_t j = k;
    while (!numbered[j] && predecessors[j] != records.size() && path.size() <= records.size()) {
      path.push_back(j);
      j = predecessors[j];
    }
    if (!numbered[j]) {
      chains[j] = next++;
      numbered[j] = true;
    }
    for (const std::size_t p : path) {
      chains[p] = chains[j];
      numbered[p] = true;
    }
  }
  return chains;
}

}  // namespace rheo
