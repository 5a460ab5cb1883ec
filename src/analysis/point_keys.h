#pragma once
// Which stored runs belong together: the replicas of one physical point, the points of one
// flow curve. Keys are canonical point JSON less the keys that do not change the physics.
#include <string>
#include <string_view>
#include <vector>

namespace rheo::analysis {

// Canonical text of a point's JSON without the keys that tell replicas apart (`seed`,
// `replica`, and under warm starts `continues_from`: each replica is a chain of its own)
// or only control output (`dump_every`): equal keys, same physical point reached the same
// way (a chain's `chain_phi` tells a chain up in phi from one down).
// Throws std::runtime_error on text that is not a JSON object.
std::string replica_group_key(std::string_view point_json);

// The same without the history too (`start`, `chain_phi`, `previous_phi`,
// `approach_strain`) and, for a
// steady run, its length and stopping rule (`strain`, `target_error`, `max_strain`):
// points that should give the same eta_r whatever state they started from
// (history_check.h compares them).
std::string history_group_key(std::string_view point_json);

// replica_group_key without `phi` and the chain's `chain_phi`, `previous_phi` and
// `approach_strain`: points on one flow curve eta_r(phi) share it.
std::string flow_curve_key(std::string_view point_json);

// The names, sorted, of the keys whose values differ among these flow_curve_keys (a key
// that only some have is compared among those): points mixing them are not one curve.
// Throws std::runtime_error on a key that is not a JSON object.
std::vector<std::string> differing_keys(const std::vector<std::string>& flow_curve_keys);

}  // namespace rheo::analysis
