#include "spec/point_hash.h"

#include <fmt/format.h>

#include <cstdint>
#include <map>

#include "spec/lammps_mapping.h"

namespace rheo {
namespace {

std::string canonical_real(double x) {
  if (x == 0) x = 0;  // -0 and 0 are the same point
  return fmt::format("{:.17g}", x);
}

std::uint64_t fnv1a_64(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  return hash;
}

}  // namespace

std::string canonical_point_json(const DimensionlessPoint& p) {
  // std::map keeps the keys sorted; values are already JSON text.
  const std::map<std::string, std::string> fields = {
      {"a_over_L", canonical_real(p.a_over_L)},
      {"dump_every", fmt::format("{}", p.dump_every)},
      {"h_cut", canonical_real(p.h_cut)},
      {"h_min", canonical_real(p.h_min)},
      {"kt_over_kn", canonical_real(p.kt_over_kn)},
      {"mu", canonical_real(p.mu)},
      {"phi", canonical_real(p.phi)},
      {"replica", fmt::format("{}", p.replica)},
      {"seed", fmt::format("{}", p.seed)},
      {"size_ratio", canonical_real(p.size_ratio)},
      {"stiffness_number", canonical_real(p.stiffness_number)},
      {"stokes_number", canonical_real(p.stokes_number)},
      {"strain", canonical_real(p.strain)},
      {"timestep", p.timestep ? canonical_real(*p.timestep) : std::string("\"auto\"")},
  };
  // Keys added after the first release enter only with non-default values, so the hashes
  // of existing points (and their stored results) stay valid.
  auto all = fields;
  // A stress point's rate numbers are not given (its own are on the stress scale).
  if (p.control == ControlMode::stress) all.erase("stiffness_number"), all.erase("stokes_number");
  if (p.allow_unstable) all["allow_unstable"] = "true";
  if (p.creation_timestep) all["creation_timestep"] = canonical_real(*p.creation_timestep);
  if (p.creation_time) all["creation_time"] = canonical_real(*p.creation_time);
  if (p.target_error != 0) all["target_error"] = canonical_real(p.target_error);
  if (p.max_strain != 0) all["max_strain"] = canonical_real(p.max_strain);
  if (p.control != ControlMode::rate) all["control"] = fmt::format("\"{}\"", to_string(p.control));
  if (p.viscous_number != 0) all["viscous_number"] = canonical_real(p.viscous_number);
  if (p.stress_stiffness_number != 0)
    all["stress_stiffness_number"] = canonical_real(p.stress_stiffness_number);
  if (p.stress_stokes_number != 0)
    all["stress_stokes_number"] = canonical_real(p.stress_stokes_number);
  if (p.protocol != ShearProtocol::steady)
    all["protocol"] = fmt::format("\"{}\"", to_string(p.protocol));
  if (p.protocol == ShearProtocol::oscillatory) all.erase("strain");  // cycles say it
  if (p.reversal_strain != 0) all["reversal_strain"] = canonical_real(p.reversal_strain);
  if (p.strain_amplitude != 0) all["strain_amplitude"] = canonical_real(p.strain_amplitude);
  if (p.cycles != 0) all["cycles"] = canonical_real(p.cycles);
  if (p.step_factor != 0) all["step_factor"] = canonical_real(p.step_factor);
  if (p.step_strain != 0) all["step_strain"] = canonical_real(p.step_strain);
  if (p.friction_model != FrictionModel::constant)
    all["friction_model"] = fmt::format("\"{}\"", to_string(p.friction_model));
  if (p.stress_ratio != 0) all["stress_ratio"] = canonical_real(p.stress_ratio);
  if (p.rate_ratio != 0) all["rate_ratio"] = canonical_real(p.rate_ratio);
  if (p.repulsion_length != 0) all["repulsion_length"] = canonical_real(p.repulsion_length);
  if (p.rolling_friction != 0) all["rolling_friction"] = canonical_real(p.rolling_friction);
  if (p.adhesion_ratio != 0) all["adhesion_ratio"] = canonical_real(p.adhesion_ratio);
  // A continued point is its chain: the state it starts from is the hash of the point
  // before it, so a changed neighbour gives new points from it on (docs/spec.md).
  if (p.start != StartMode::fresh) all["start"] = fmt::format("\"{}\"", to_string(p.start));
  // The approach strain a continued point runs, given or by the rule (so that a changed
  // rule gives new points rather than old results under the same hash).
  const double approach = approach_strain(p);
  if (approach != 0) all["approach_strain"] = canonical_real(approach);
  if (!p.continues_from.empty()) all["continues_from"] = fmt::format("\"{}\"", p.continues_from);
  if (p.chain_phi != 0) all["chain_phi"] = canonical_real(p.chain_phi);
  if (p.previous_phi != 0) all["previous_phi"] = canonical_real(p.previous_phi);
  std::string text = "{";
  for (const auto& [key, value] : all) {
    if (text.size() > 1) text += ',';
    text += '"' + key + "\":" + value;
  }
  return text + '}';
}

std::string fnv1a_64_hex(const std::string& text) {
  return fmt::format("{:016x}", fnv1a_64(text));
}

std::string point_hash(const DimensionlessPoint& point) {
  return fnv1a_64_hex(canonical_point_json(point));
}

nlohmann::ordered_json point_to_spec_base(const DimensionlessPoint& p) {
  nlohmann::ordered_json j;
  j["a_over_L"] = p.a_over_L;
  if (p.control != ControlMode::stress) {  // stress points have theirs on the stress scale
    j["stiffness_number"] = p.stiffness_number;
    j["stokes_number"] = p.stokes_number;
  }
  j["mu"] = p.mu;
  j["phi"] = p.phi;
  if (p.protocol != ShearProtocol::oscillatory) j["strain"] = p.strain;
  j["size_ratio"] = p.size_ratio;
  j["kt_over_kn"] = p.kt_over_kn;
  j["h_min"] = p.h_min;
  j["h_cut"] = p.h_cut;
  if (p.timestep) {
    j["timestep"] = *p.timestep;
  } else {
    j["timestep"] = "auto";
  }
  if (p.creation_timestep) j["creation_timestep"] = *p.creation_timestep;
  if (p.creation_time) j["creation_time"] = *p.creation_time;
  j["seed"] = p.seed;
  j["dump_every"] = p.dump_every;
  if (p.allow_unstable) j["allow_unstable"] = true;
  if (p.target_error != 0) j["target_error"] = p.target_error;
  if (p.max_strain != 0) j["max_strain"] = p.max_strain;
  if (p.control != ControlMode::rate) j["control"] = to_string(p.control);
  if (p.viscous_number != 0) j["viscous_number"] = p.viscous_number;
  if (p.stress_stiffness_number != 0) j["stress_stiffness_number"] = p.stress_stiffness_number;
  if (p.stress_stokes_number != 0) j["stress_stokes_number"] = p.stress_stokes_number;
  if (p.protocol != ShearProtocol::steady) j["protocol"] = to_string(p.protocol);
  if (p.reversal_strain != 0) j["reversal_strain"] = p.reversal_strain;
  if (p.strain_amplitude != 0) j["strain_amplitude"] = p.strain_amplitude;
  if (p.cycles != 0) j["cycles"] = static_cast<std::int64_t>(p.cycles);
  if (p.step_factor != 0) j["step_factor"] = p.step_factor;
  if (p.step_strain != 0) j["step_strain"] = p.step_strain;
  if (p.friction_model != FrictionModel::constant)
    j["friction_model"] = to_string(p.friction_model);
  if (p.stress_ratio != 0) j["stress_ratio"] = p.stress_ratio;
  if (p.rate_ratio != 0) j["rate_ratio"] = p.rate_ratio;
  if (p.repulsion_length != 0) j["repulsion_length"] = p.repulsion_length;
  if (p.rolling_friction != 0) j["rolling_friction"] = p.rolling_friction;
  if (p.adhesion_ratio != 0) j["adhesion_ratio"] = p.adhesion_ratio;
  if (p.start != StartMode::fresh) j["start"] = to_string(p.start);
  if (p.approach_strain != 0) j["approach_strain"] = p.approach_strain;
  return j;
}

nlohmann::json point_to_json(const DimensionlessPoint& p) {
  nlohmann::json j = point_to_spec_base(p);
  j["replica"] = p.replica;
  if (!p.continues_from.empty()) j["continues_from"] = p.continues_from;
  if (p.chain_phi != 0) j["chain_phi"] = p.chain_phi;
  if (p.previous_phi != 0) j["previous_phi"] = p.previous_phi;
  return j;
}

}  // namespace rheo
