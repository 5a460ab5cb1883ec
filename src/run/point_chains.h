#pragma once
// The chains of a campaign's points (start "continue", docs/spec.md "Warm starts"): a
// chain is its first point and every point that continues, link by link, from it. A
// point that starts fresh is a chain of its own. Runs and array tasks share out chains,
// never points of one chain, since each waits for the state of the one before.
#include <cstddef>
#include <string>
#include <vector>

#include "store/results_store.h"

namespace rheo {

// Chain number of each record, numbered by first appearance: chain c holds the records
// whose chain starts at the c-th chain head in `records`. With no continued point this
// is 0, 1, 2, ...: record k is chain k. A record whose predecessor (continues_from) is not
// among the records heads a chain of its own.
std::vector<std::size_t> chain_numbers(const std::vector<PointRecord>& records);

// Index in `records` of each record's predecessor, or records.size() for none.
std::vector<std::size_t> predecessor_indices(const std::vector<PointRecord>& records);

}  // namespace rheo
