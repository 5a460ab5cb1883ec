#pragma once
// One stored point as `series` reads it: found by a prefix of its hash, with its done run
// and the averages stored for that run (point_results). Read on the read-only query path.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/results_store.h"

namespace rheo {

struct StoredPoint {
  std::string hash;
  double phi = 0;              // NaN when NULL (so are the next two)
  double shear_rate = 0;
  double fluid_viscosity = 0;
  std::optional<std::int64_t> done_run;  // id of its done run, if any
  std::string latest_status;             // status of its latest run; empty: never run
  std::string campaigns;                 // names of its campaigns, ", "-separated
};

// Every stored point whose hash starts with `hash_prefix`, by hash. The prefix is pasted
// into the statement, so it must be hexadecimal digits (std::invalid_argument otherwise).
std::vector<StoredPoint> points_by_hash_prefix(const ResultsStore& store,
                                               const std::string& hash_prefix);

// The averages point_results holds for a run; empty when it holds none.
struct StoredRunAverages {
  std::string quality_flags;  // comma-separated, empty = none (or NULL)
  double eta_r = 0;           // NaN when NULL
  double eta_r_err = 0;       // NaN when NULL
  std::string analysis_json;  // empty when NULL
};
std::optional<StoredRunAverages> stored_run_averages(const ResultsStore& store,
                                                     std::int64_t run_id);

}  // namespace rheo
