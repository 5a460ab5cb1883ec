#pragma once
// What the thickening report needs of stored points beyond the flow-curve selection: each
// point's friction model and its sigma/sigma* setting (point JSON), and what its done run
// measured of the friction (analysis_json.friction: the onset stress sigma*, the share of
// frictional contacts). docs/analysis.md, "Shear thickening campaigns".
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "spec/control_mode.h"
#include "store/results_store.h"

namespace rheo {

struct StoredFriction {
  std::string model = "constant";  // "constant" (key absent), "critical_load", "repulsion"
  ControlMode control = ControlMode::rate;
  // stress control: stress_ratio = sigma_t/sigma*; rate control: rate_ratio =
  // eta_f gdot/sigma*. NaN when the point has none.
  double ratio = NAN;
  double onset_stress = NAN;         // sigma*, LAMMPS stress units (NaN = not stored)
  double frictional_fraction = NAN;  // critical_load only (NaN = not stored)
};

// From one point's canonical JSON and its done run's analysis_json (either may be empty or
// not an object: the defaults stay).
StoredFriction friction_from_json(const std::string& point_json,
                                  const std::string& analysis_json);

// By point hash, for those of `hashes` that have a done run with a result.
std::map<std::string, StoredFriction> stored_friction(const ResultsStore& store,
                                                      const std::vector<std::string>& hashes);

}  // namespace rheo
