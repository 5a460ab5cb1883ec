#pragma once
// Which stored runs belong together: the replicas of one physical point, the points of one
// flow curve. Keys are canonical point JSON less the keys that do not change the physics.
#include <string>
#include <string_view>
#include <vector>

namespace rheo::analysis {

// Canonical text of a point's JSON without the keys that tell replicas apart (`seed`,
// `replica`) or only control output (`dump_every`): equal keys, same physical point.
// Throws std::runtime_error on text that is not a JSON object.
std::string replica_group_key(std::string_view point_json);

// The same without `phi` too: points on one flow curve eta_r(phi) share it.
std::string flow_curve_key(std::string_view point_json);

// The names, sorted, of the keys whose values differ among these flow_curve_keys (a key
// that only some have is compared among those): points mixing them are not one curve.
// Throws std::runtime_error on a key that is not a JSON object.
std::vector<std::string> differing_keys(const std::vector<std::string>& flow_curve_keys);

}  // namespace rheo::analysis
