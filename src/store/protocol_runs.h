#pragma once
// What the protocol reports need of stored points beyond the flow-curve selection: each
// point's canonical JSON (its protocol and parameters) and the id of its done run, whose
// stress series they re-analyse. Read on the read-only query path.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "store/results_store.h"

namespace rheo {

struct StoredProtocolRun {
  std::int64_t run_id = 0;  // the point's done run
  std::string point_json;   // canonical point JSON (spec/point_hash.h)
};

// By point hash, for those of `hashes` that have a done run (hashes quoted as SQL strings).
std::map<std::string, StoredProtocolRun> stored_protocol_runs(
    const ResultsStore& store, const std::vector<std::string>& hashes);

// The canonical JSON of one stored point; empty when the point is not stored.
std::optional<std::string> stored_point_json(const ResultsStore& store, const std::string& hash);

}  // namespace rheo
