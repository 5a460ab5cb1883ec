// Expansion of a spec into points (Cartesian product x replicas) and the checks that can
// only be made per point.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/auto_timestep.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "spec/repulsion_coefficients.h"

namespace rheo {
namespace {

constexpr std::int64_t kMaxInt32 = 2147483647;  // LAMMPS: seeds and `run N` are int
// Below 20 particles the box is a few diameters wide: each particle meets its own periodic
// images, and the stress is a box artefact (docs/numerics.md, hard cases).
constexpr std::int64_t kMinParticles = 20;
// Far beyond what one core shears in a useful time; mostly catches a misplaced exponent.
constexpr std::int64_t kMaxParticles = 10000000;

// Calls visit(point, sweep_index) for every point, in the order documented in points().
template <class Visit>
void for_each_point(const CampaignSpec& spec, Visit&& visit) {
  for (const auto& axis : spec.sweep) {
    if (axis.values.empty()) return;  // an empty product; the parser rejects this
  }
  for (int replica = 0; replica < spec.replicas; ++replica) {
    std::vector<std::size_t> index(spec.sweep.size(), 0);
    while (true) {
      DimensionlessPoint point = spec.base;
      for (std::size_t a = 0; a < spec.sweep.size(); ++a) {
        set_parameter(point, spec.sweep[a].key, spec.sweep[a].values[index[a]]);
      }
      point.replica = replica;
      point.seed += kReplicaSeedStride * replica;
      visit(point, index);
      // Odometer: the last axis turns fastest.
      std::size_t a = spec.sweep.size();
      while (a > 0 && ++index[a - 1] == spec.sweep[a - 1].values.size()) {
        index[a - 1] = 0;
        --a;
      }
      if (a == 0) break;
    }
  }
}

// Where in the spec the point's value of `key` came from.
std::string source_field(const CampaignSpec& spec, const std::vector<std::size_t>& index,
                         const std::string& key) {
  for (std::size_t a = 0; a < spec.sweep.size(); ++a) {
    if (spec.sweep[a].key == key) return fmt::format("sweep.{}[{}]", key, index[a]);
  }
  return "base." + key;
}

// Something wrong with one point. `key` is the input key the check itself points at; for
// a derived quantity (blame_by_reference) the error may name another: see blamed_key.
struct PointProblem {
  PointProblem(std::string key_, std::string message_, bool blame_by_reference_ = true,
               std::optional<std::string> value_ = std::nullopt)
      : key(std::move(key_)), message(std::move(message_)),
        blame_by_reference(blame_by_reference_), value(std::move(value_)) {}
  std::string key;
  std::string message;
  bool blame_by_reference;
  std::optional<std::string> value;  // the value to quote, when not the key's own
};

// A positive, finite double that is not subnormal (a subnormal one has lost digits, and
// its reciprocal is infinite).
bool is_positive_normal(double x) { return x > 0 && std::isnormal(x); }

// The first problem of the point, or none. Every LAMMPS quantity the templates receive is
// finite and positive where it must be, and every step count within [1, 2^31 - 1].
std::optional<PointProblem> point_problem(const DimensionlessPoint& point) {
  if (!(point.h_min < point.h_cut)) {
    return PointProblem{"h_min",
                        fmt::format("h_min (= {}) must be < h_cut (= {})", point.h_min,
                                    point.h_cut),
                        false, std::nullopt};
  }
  if (point.seed + 1 > kMaxInt32) {
    return PointProblem{
        "seed",
        fmt::format("replica {} would use seeds {} and {}, beyond LAMMPS's limit {}",
                    point.replica, point.seed, point.seed + 1, kMaxInt32),
        false, fmt::format("{}", point.seed - kReplicaSeedStride * point.replica)};
  }
  const LammpsSettings settings = map_to_lammps(point);
  const double large = settings.radius_large;
  if (!std::isfinite(large * large * large)) {
    return PointProblem{"size_ratio", "the volume of a large particle overflows a double"};
  }
  const std::int64_t particles = settings.n_large + settings.n_small;
  if (particles < kMinParticles) {
    return PointProblem{"a_over_L",
                        fmt::format("the box holds only {} particles at phi = {} and "
                                    "size_ratio = {}; at least {} are needed, lower a_over_L",
                                    particles, point.phi, point.size_ratio, kMinParticles)};
  }
  if (particles > kMaxParticles) {
    return PointProblem{"a_over_L",
                        fmt::format("the box would hold {} particles, more than the limit "
                                    "{}; raise a_over_L",
                                    particles, kMaxParticles)};
  }
  if (!is_positive_normal(settings.box_length)) {
    return PointProblem{"a_over_L", fmt::format("the box length {} is not a usable number",
                                                settings.box_length)};
  }
  const bool stress = point.control == ControlMode::stress;
  if (stress && !(is_positive_normal(settings.stress_rate_scale) &&
                  is_positive_normal(settings.arrest_shear_rate) &&
                  is_positive_normal(settings.target_stress))) {
    return PointProblem{"stress_stiffness_number",
                        fmt::format("the stress's rate scale sigma / eta_f = {} is not a "
                                    "usable positive number",
                                    settings.stress_rate_scale),
                        false, std::nullopt};
  }
  if (point.control == ControlMode::pressure && !is_positive_normal(settings.target_pressure)) {
    return PointProblem{"viscous_number",
                        fmt::format("the target pressure eta_f gamma_dot / J = {} is not a "
                                    "positive normal double",
                                    settings.target_pressure),
                        false, std::nullopt};
  }
  if (!is_positive_normal(settings.shear_rate)) {
    return PointProblem{stress ? "stress_stiffness_number" : "stiffness_number",
                        fmt::format("the shear rate gamma_dot = {} is not a positive normal "
                                    "double",
                                    settings.shear_rate)};
  }
  if (!is_positive_normal(settings.fluid_viscosity) ||
      !is_positive_normal(settings.drag_coefficient)) {
    return PointProblem{stress ? "stress_stokes_number" : "stokes_number",
                        fmt::format("the fluid viscosity eta_f = {} is not a positive normal "
                                    "double",
                                    settings.fluid_viscosity)};
  }
  // The lubrication cutoff of the largest pair within half the box: a pair then meets one
  // periodic image of each other particle (h_cut = 1e300 reached LAMMPS's neighbour bins).
  const double reach = 2 * large + settings.h_cut;
  if (!(reach <= settings.box_length / 2)) {
    return PointProblem{"h_cut",
                        fmt::format("the lubrication reach of two large particles, 2 a_large "
                                    "+ h_cut = {}, must be <= half the box length (= {})",
                                    reach, settings.box_length / 2)};
  }
  if (settings.friction_model == FrictionModel::repulsion) {
    // Its stiffness F_0 / lambda at contact (and e-fold more per lambda of overlap) must stay
    // below the contacts' k_n, which the timestep resolves (docs/physics.md).
    const double stiffness = settings.repulsion_force / settings.repulsion_length;
    if (!(stiffness <= kMaxRepulsionStiffness * settings.k_n)) {
      return PointProblem{point.control == ControlMode::stress ? "stress_ratio" : "rate_ratio",
                          fmt::format("gives a repulsion F_0 = {:.3g} whose stiffness F_0 / "
                                      "lambda = {:.3g} exceeds {} k_n = {:.3g}: raise the ratio "
                                      "or lower the point's stress numbers",
                                      settings.repulsion_force, stiffness,
                                      kMaxRepulsionStiffness, kMaxRepulsionStiffness * settings.k_n),
                          false, std::nullopt};
    }
    const double repulsion_reach =
        2 * large + kRepulsionCutoffDecayLengths * settings.repulsion_length;
    if (!(repulsion_reach <= settings.box_length / 2)) {
      return PointProblem{"repulsion_length",
                          fmt::format("the repulsion's reach 2 a_large + {} lambda = {} must be "
                                      "<= half the box length (= {})",
                                      kRepulsionCutoffDecayLengths, repulsion_reach,
                                      settings.box_length / 2),
                          false, std::nullopt};
    }
  }
  // An adhesive bond pulls its contact to an overlap F_a / k_n: beyond kMaxAdhesionOverlap
  // a the contacts no longer stand for rigid particles.
  if (point.adhesion_ratio > 0 &&
      !(is_positive_normal(settings.adhesion_force) &&
        settings.adhesion_force <= kMaxAdhesionOverlap * settings.k_n * settings.radius_small)) {
    return PointProblem{"adhesion_ratio",
                        fmt::format("gives an adhesive force F_a = {:.3g}, whose bond overlap "
                                    "F_a / k_n = {:.3g} a is not a positive number <= {} a: "
                                    "lower the ratio or the point's stress numbers",
                                    settings.adhesion_force, settings.adhesion_force / settings.k_n,
                                    kMaxAdhesionOverlap),
                        false, std::nullopt};
  }
  if (settings.friction_model == FrictionModel::critical_load &&
      !is_positive_normal(settings.critical_load)) {
    return PointProblem{point.control == ControlMode::stress ? "stress_ratio" : "rate_ratio",
                        fmt::format("gives a critical load F_CL = {} that is not a usable "
                                    "positive number",
                                    settings.critical_load),
                        false, std::nullopt};
  }
  const bool explicit_dt = point.timestep.has_value();
  if (!is_positive_normal(settings.timestep) ||
      !is_positive_normal(settings.stability_timestep)) {
    return PointProblem{explicit_dt ? "timestep" : "h_min",
                        fmt::format("the timestep {} (stability limit {}) is not a positive "
                                    "normal double",
                                    settings.timestep, settings.stability_timestep)};
  }
  if (explicit_dt && !point.allow_unstable &&
      settings.timestep > settings.stability_timestep) {
    DimensionlessPoint automatic = point;
    automatic.timestep.reset();
    return PointProblem{"timestep",
                        fmt::format("above the stability limit {:.3g} of this point "
                                    "(docs/numerics.md); use \"auto\" ({:.3g}), a timestep "
                                    "<= {:.3g}, or \"allow_unstable\": true",
                                    settings.stability_timestep,
                                    map_to_lammps(automatic).timestep,
                                    settings.stability_timestep),
                        false, std::nullopt};
  }
  const double strain_per_step = settings.shear_rate * settings.timestep;
  if (settings.run_steps < 1) {
    return PointProblem{"strain",
                        fmt::format("the strain is less than one timestep of shear "
                                    "(gamma_dot dt = {})",
                                    strain_per_step)};
  }
  if (settings.run_steps > kMaxInt32) {
    return PointProblem{"strain",
                        fmt::format("needs {} steps of dt = {} at shear rate {}, more than "
                                    "LAMMPS's {} per run; lower strain or raise "
                                    "stiffness_number or timestep",
                                    settings.run_steps, settings.timestep,
                                    settings.shear_rate, kMaxInt32)};
  }
  if (settings.approach_steps > kMaxInt32) {
    return PointProblem{"approach_strain",
                        fmt::format("the approach to phi = {} needs {} steps of dt = {}, more "
                                    "than LAMMPS's {} per run; lower approach_strain",
                                    point.phi, settings.approach_steps, settings.timestep,
                                    kMaxInt32),
                        false};
  }
  if (settings.thermo_every > kMaxInt32) {
    return PointProblem{"strain",
                        fmt::format("a stress output every {} strain needs {} steps, more "
                                    "than LAMMPS's {}",
                                    kStressOutputStrain, settings.thermo_every, kMaxInt32)};
  }
  if (point.target_error > 0 && point.max_strain > 0 && point.max_strain < point.strain) {
    return PointProblem{"max_strain",
                        fmt::format("must be >= strain (= {}): the run first shears "
                                    "`strain`, then continues up to max_strain",
                                    point.strain),
                        false, std::nullopt};
  }
  if (point.target_error > 0) {
    // Each further chunk is one LAMMPS run, at most up to max_strain.
    const double max_strain = point.max_strain > 0 ? point.max_strain : 10 * point.strain;
    const double chunk_steps = (max_strain - point.strain) / strain_per_step;
    if (!(chunk_steps <= static_cast<double>(kMaxInt32))) {
      return PointProblem{point.max_strain > 0 ? "max_strain" : "strain",
                          fmt::format("continuing to max_strain {} could need a run of {:.3g} "
                                      "steps, more than LAMMPS's {}",
                                      max_strain, chunk_steps, kMaxInt32)};
    }
  }
  const bool explicit_create_dt = point.creation_timestep.has_value();
  if (!is_positive_normal(settings.create_timestep)) {
    return PointProblem{"creation_timestep",
                        fmt::format("the creation timestep {} is not a positive normal double",
                                    settings.create_timestep)};
  }
  if (explicit_create_dt && !point.allow_unstable &&
      settings.create_timestep > settings.create_stability_timestep) {
    return PointProblem{"creation_timestep",
                        fmt::format("above the contact stability limit {:.3g} (t_c / 12.5 of "
                                    "the small pair, docs/numerics.md); use \"auto\" or a "
                                    "smaller value, or \"allow_unstable\": true",
                                    settings.create_stability_timestep),
                        false, std::nullopt};
  }
  // The creation's drag (fix viscous) is integrated explicitly: unstable above m / drag.
  if (!(explicit_create_dt && point.allow_unstable) &&
      !(settings.create_timestep <= kDragStabilityFraction * settings.drag_time)) {
    return PointProblem{"creation_timestep",
                        fmt::format("the creation timestep {:.3g} is above the drag limit "
                                    "m / (6 pi eta_f a) = {:.3g} of the creation's fix "
                                    "viscous; give a smaller creation_timestep",
                                    settings.create_timestep, settings.drag_time)};
  }
  if (!is_positive_normal(settings.create_duration)) {
    return PointProblem{"creation_time",
                        fmt::format("the creation time {} is not a positive normal double",
                                    settings.create_duration)};
  }
  // Blame the key that was set: an explicit creation_time, else the timestep.
  const char* create_key = point.creation_time ? "creation_time" : "creation_timestep";
  const std::int64_t shortest_create =
      point.phi > kCompressAbovePhi
          ? std::min({settings.create_steps, settings.compress_steps, settings.settle_steps})
          : settings.create_steps;
  if (shortest_create < 1) {
    return PointProblem{create_key,
                        fmt::format("the creation stage would run {} steps of dt = {} for {} "
                                    "time units; it needs at least 1",
                                    shortest_create, settings.create_timestep,
                                    settings.create_duration)};
  }
  if (settings.create_steps > kMaxInt32) {
    return PointProblem{create_key,
                        fmt::format("the creation stage needs {} steps, more than LAMMPS's "
                                    "{} per run",
                                    settings.create_steps, kMaxInt32)};
  }
  return std::nullopt;
}

// The seed paper's point (campaigns/seed.json): the reference that blamed_key resets a key
// to.
DimensionlessPoint reference_point() {
  DimensionlessPoint p;
  p.a_over_L = 0.06831487693074921;
  p.stiffness_number = 1e-5;
  p.stokes_number = 0.01;
  p.mu = 0.1;
  p.phi = 0.5;
  p.strain = 3;
  p.timestep = 1e-4;
  p.creation_timestep = 1e-4;
  p.creation_time = 100;
  return p;
}

// The keys a reset may blame: the numbers the LAMMPS quantities derive from.
const std::vector<std::string>& blameable_keys() {
  static const std::vector<std::string> keys = {
      "a_over_L", "stiffness_number", "stokes_number", "mu",       "phi",
      "strain",   "size_ratio",       "kt_over_kn",    "h_min",    "h_cut",
      "timestep", "creation_timestep", "creation_time", "max_strain"};
  return keys;
}

std::optional<double> parameter_of(const DimensionlessPoint& p, const std::string& key) {
  if (key == "a_over_L") return p.a_over_L;
  if (key == "stiffness_number") return p.stiffness_number;
  if (key == "stokes_number") return p.stokes_number;
  if (key == "mu") return p.mu;
  if (key == "phi") return p.phi;
  if (key == "strain") return p.strain;
  if (key == "size_ratio") return p.size_ratio;
  if (key == "kt_over_kn") return p.kt_over_kn;
  if (key == "h_min") return p.h_min;
  if (key == "h_cut") return p.h_cut;
  if (key == "timestep") return p.timestep;
  if (key == "creation_timestep") return p.creation_timestep;
  if (key == "creation_time") return p.creation_time;
  if (key == "max_strain") return p.max_strain;
  if (key == "viscous_number") return p.viscous_number;
  if (key == "stress_stiffness_number") return p.stress_stiffness_number;
  if (key == "stress_stokes_number") return p.stress_stokes_number;
  if (key == "reversal_strain") return p.reversal_strain;
  if (key == "strain_amplitude") return p.strain_amplitude;
  if (key == "cycles") return p.cycles;
  if (key == "step_factor") return p.step_factor;
  if (key == "step_strain") return p.step_strain;
  if (key == "stress_ratio") return p.stress_ratio;
  if (key == "rate_ratio") return p.rate_ratio;
  if (key == "repulsion_length") return p.repulsion_length;
  if (key == "rolling_friction") return p.rolling_friction;
  if (key == "adhesion_ratio") return p.adhesion_ratio;
  if (key == "start") return static_cast<double>(p.start);
  if (key == "approach_strain") return p.approach_strain;
  throw std::logic_error("parameter_of: no key " + key);
}

// How far a value is from the reference's, in decades ("auto" and 0 count as one).
double distance(const std::optional<double>& value, const std::optional<double>& reference) {
  if (value == reference) return 0;
  if (!value || !reference || !(*value > 0) || !(*reference > 0)) return 1;
  return std::abs(std::log10(*value / *reference));
}

// The keys of `candidates` that, reset alone to the reference point's value, leave the
// point without any problem, farthest from the reference first.
std::vector<std::string> keys_whose_reset_fixes(const DimensionlessPoint& point,
                                                const std::vector<std::string>& candidates) {
  const DimensionlessPoint reference = reference_point();
  std::vector<std::pair<double, std::string>> fixing;
  for (const auto& key : candidates) {
    const auto value = parameter_of(point, key);
    const auto reference_value = parameter_of(reference, key);
    if (value == reference_value) continue;
    DimensionlessPoint reset = point;
    set_parameter(reset, key, reference_value);
    if (!point_problem(reset)) fixing.emplace_back(distance(value, reference_value), key);
  }
  std::stable_sort(fixing.begin(), fixing.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> keys;
  for (const auto& [d, key] : fixing) keys.push_back(key);
  return keys;
}

// A derived quantity depends on several inputs (the timestep on h_min, the Stokes and
// stiffness numbers, ...): the error names the key whose reset to the seed paper's value
// alone makes the point valid (the farthest from it, if several do), else the check's own.
std::string blamed_key(const DimensionlessPoint& point, const PointProblem& problem) {
  const auto fixing = keys_whose_reset_fixes(point, blameable_keys());
  return fixing.empty() ? problem.key : fixing.front();
}

std::string value_text(const DimensionlessPoint& point, const std::string& key) {
  const auto value = parameter_of(point, key);
  return value ? fmt::format("{}", *value) : "\"auto\"";
}

// The keys that belong to one setting of a choice key (control, protocol, friction_model):
// a point sets exactly the required ones of its own setting and none of another's (their
// ranges exclude 0, so 0 is "not given"). `used[m]`: key used under setting m; `optional`:
// it may be left out (it has a default).
struct ChoiceKey {
  const char* key;
  std::vector<bool> used;
  bool optional = false;
};

template <class Setting>
void check_choice_keys(const CampaignSpec& spec, const DimensionlessPoint& point,
                       const std::vector<std::size_t>& index, const char* choice,
                       const char* role, Setting setting, const std::vector<Setting>& settings,
                       const std::vector<ChoiceKey>& keys) {
  const auto setting_index = static_cast<std::size_t>(setting);
  for (const ChoiceKey& k : keys) {
    const double value = parameter_of(point, k.key).value_or(0);
    const std::string field = source_field(spec, index, k.key);
    const bool used = k.used[setting_index];
    if (used && !k.optional && value == 0) {
      const std::string where = setting_index == 0
                                    ? ""
                                    : fmt::format(" with {} \"{}\"", choice, to_string(setting));
      throw InputError(field, "(missing)",
                       fmt::format("required key '{}' is missing{}; set it in base or sweep",
                                   k.key, where));
    }
    if (!used && value != 0) {
      std::string owners;
      for (Setting m : settings)
        if (k.used[static_cast<std::size_t>(m)])
          owners += (owners.empty() ? "\"" : "\" or \"") + std::string(to_string(m));
      throw InputError(field, fmt::format("{}", value),
                       fmt::format("{} {} {}\", not of this point's {} \"{}\"; remove it or "
                                   "set \"{}\"",
                                   role, choice, owners, choice, to_string(setting), choice));
    }
  }
}

void check_control_keys(const CampaignSpec& spec, const DimensionlessPoint& point,
                        const std::vector<std::size_t>& index) {
  // Under imposed stress the onset-stress ratio sets the stress instead of the rate, but
  // the stress's own two numbers are still given: they are the numerics' scale.
  static const std::vector<ChoiceKey> keys = {
      {"stiffness_number", {true, false, true}},
      {"stokes_number", {true, false, true}},
      {"viscous_number", {false, false, true}},
      {"stress_stiffness_number", {false, true, false}},
      {"stress_stokes_number", {false, true, false}},
  };
  check_choice_keys(spec, point, index, "control", "is a target of", point.control,
                    {ControlMode::rate, ControlMode::stress, ControlMode::pressure}, keys);
}

// Protocols: which control modes each runs under, and its keys.
void check_protocol_keys(const CampaignSpec& spec, const DimensionlessPoint& point,
                         const std::vector<std::size_t>& index) {
  static const std::vector<ChoiceKey> keys = {
      //             steady reversal oscillatory steps
      {"strain", {true, true, false, true}},
      {"reversal_strain", {false, true, false, false}},
      {"strain_amplitude", {false, false, true, false}},
      {"cycles", {false, false, true, false}},
      {"step_factor", {false, false, false, true}},
      {"step_strain", {false, false, false, true}},
  };
  check_choice_keys(spec, point, index, "protocol", "is a parameter of", point.protocol,
                    {ShearProtocol::steady, ShearProtocol::reversal, ShearProtocol::oscillatory,
                     ShearProtocol::steps},
                    keys);
  const ShearProtocol p = point.protocol;
  if (p == ShearProtocol::steady) return;
  const std::string protocol_field = source_field(spec, index, "protocol");
  const bool rate_only = p == ShearProtocol::reversal || p == ShearProtocol::oscillatory;
  if (point.control == ControlMode::pressure ||
      (rate_only && point.control != ControlMode::rate)) {
    throw InputError(protocol_field, fmt::format("\"{}\"", to_string(p)),
                     fmt::format("runs under control \"rate\"{}, not \"{}\"",
                                 rate_only ? "" : " or \"stress\"", to_string(point.control)));
  }
  // The protocol fixes the run's length: there is no steady state to stop at.
  if (point.target_error > 0) {
    throw InputError(source_field(spec, index, "target_error"),
                     fmt::format("{}", point.target_error),
                     fmt::format("stops a steady run at an error; protocol \"{}\" has its own "
                                 "length: remove target_error",
                                 to_string(p)));
  }
  if (p == ShearProtocol::steps && point.strain / point.step_strain > kMaxProgramSteps) {
    throw InputError(source_field(spec, index, "step_strain"), fmt::format("{}", point.step_strain),
                     fmt::format("makes {:.3g} steps of the strain {}; at most {} are run",
                                 std::ceil(point.strain / point.step_strain), point.strain,
                                 kMaxProgramSteps));
  }
  if (p == ShearProtocol::steps && !(point.step_factor != 1)) {
    throw InputError(source_field(spec, index, "step_factor"), "1",
                     "a step program of factor 1 is steady shear: use protocol \"steady\"");
  }
}

// Stress-activated friction: the onset ratio of the point's control mode; the repulsion's
// length for "repulsion" only.
void check_friction_keys(const CampaignSpec& spec, const DimensionlessPoint& point,
                         const std::vector<std::size_t>& index) {
  static const std::vector<ChoiceKey> keys = {
      //            constant critical_load repulsion
      {"repulsion_length", {false, false, true}, true},
  };
  check_choice_keys(spec, point, index, "friction_model", "is a parameter of",
                    point.friction_model,
                    {FrictionModel::constant, FrictionModel::critical_load,
                     FrictionModel::repulsion},
                    keys);
  const bool activated = point.friction_model != FrictionModel::constant;
  const bool stress = point.control == ControlMode::stress;
  const char* own = stress ? "stress_ratio" : "rate_ratio";
  const char* other = stress ? "rate_ratio" : "stress_ratio";
  const std::string model = fmt::format("\"{}\"", to_string(point.friction_model));
  if (activated && point.control == ControlMode::pressure) {
    throw InputError(source_field(spec, index, "friction_model"), model,
                     "runs under control \"rate\" or \"stress\", not \"pressure\"");
  }
  // granular/clm has no rolling model: the critical load acts on sliding only.
  if (point.rolling_friction > 0 && point.friction_model == FrictionModel::critical_load) {
    throw InputError(source_field(spec, index, "rolling_friction"),
                     fmt::format("{}", point.rolling_friction),
                     "is granular's rolling model; friction_model \"critical_load\" "
                     "(pair granular/clm) has none: use \"constant\" or \"repulsion\"");
  }
  for (const char* key : {"stress_ratio", "rate_ratio"}) {
    const double value = parameter_of(point, key).value_or(0);
    const std::string field = source_field(spec, index, key);
    if (activated && key == std::string(own) && value == 0)
      throw InputError(field, "(missing)",
                       fmt::format("required key '{}' is missing with friction_model {} under "
                                   "control \"{}\"; set it in base or sweep",
                                   key, model, to_string(point.control)));
    if (value != 0 && (!activated || key == std::string(other)))
      throw InputError(field, fmt::format("{}", value),
                       activated ? fmt::format("sets the onset stress under control \"{}\"; "
                                               "this point's control \"{}\" uses '{}'",
                                               stress ? "rate" : "stress",
                                               to_string(point.control), own)
                                 : "sets the onset stress of stress-activated friction; set "
                                   "friction_model to \"critical_load\" or \"repulsion\"");
  }
}

// The keys a chain may continue along, and the control each needs: along phi the state is
// compressed or dilated to the next phi; along the others the target simply changes.
struct ChainKey {
  const char* key;
  ControlMode control;
};
const std::vector<ChainKey>& chain_keys() {
  static const std::vector<ChainKey> keys = {{"phi", ControlMode::rate},
                                             {"rate_ratio", ControlMode::rate},
                                             {"viscous_number", ControlMode::pressure},
                                             {"stress_ratio", ControlMode::stress}};
  return keys;
}

// Warm starts: a continued point needs a swept chain key that fits its control, a steady
// protocol, and approach_strain only along phi.
void check_start_keys(const CampaignSpec& spec, const DimensionlessPoint& point,
                      const std::vector<std::size_t>& index) {
  const bool continued = point.start == StartMode::continued;
  const std::string approach_field = source_field(spec, index, "approach_strain");
  if (!continued) {
    if (point.approach_strain != 0)
      throw InputError(approach_field, fmt::format("{}", point.approach_strain),
                       "is a parameter of start \"continue\", not of this point's start "
                       "\"fresh\"; remove it or set \"start\"");
    return;
  }
  const std::string start_field = source_field(spec, index, "start");
  const std::string chain_text = fmt::format("\"{}\"", spec.chain);
  const ChainKey* chain = nullptr;
  for (const auto& k : chain_keys())
    if (spec.chain == k.key) chain = &k;
  if (!chain) {
    std::string names;
    for (const auto& k : chain_keys()) names += (names.empty() ? "\"" : "\", \"") + std::string(k.key);
    throw InputError("chain", chain_text,
                     fmt::format("a chain continues along one of {}\"", names));
  }
  bool swept = false;
  for (const auto& axis : spec.sweep) swept = swept || axis.key == spec.chain;
  if (!swept)
    throw InputError("chain", chain_text,
                     fmt::format("is not swept: a chain continues from one value of its sweep "
                                 "list to the next; sweep '{}' or set start \"fresh\" ({})",
                                 spec.chain, start_field));
  if (point.control != chain->control)
    throw InputError("chain", chain_text,
                     fmt::format("continues under control \"{}\", not this point's \"{}\"",
                                 to_string(chain->control), to_string(point.control)));
  if (point.protocol != ShearProtocol::steady)
    throw InputError(start_field, "\"continue\"",
                     fmt::format("continues a steady shear; protocol \"{}\" starts from rest: "
                                 "set start \"fresh\"",
                                 to_string(point.protocol)));
  if (point.approach_strain != 0 && spec.chain != "phi")
    throw InputError(approach_field, fmt::format("{}", point.approach_strain),
                     fmt::format("is the strain of the compression along phi; a chain along "
                                 "{} changes its target at once: remove it",
                                 chain_text));
}

// Links each continued point to the one before it in its chain, as points() documents:
// the chain axis, and per chain (replica and the other axes' indices) its last point so
// far; the odometer reaches a chain's points in its sweep list's order.
class ChainLinker {
 public:
  explicit ChainLinker(const CampaignSpec& spec) : axis_(spec.sweep.size()) {
    for (std::size_t a = 0; a < spec.sweep.size(); ++a)
      if (spec.sweep[a].key == spec.chain) axis_ = a;
  }
  void link(DimensionlessPoint& point, const std::vector<std::size_t>& index) {
    if (point.start != StartMode::continued || axis_ == index.size()) return;
    std::vector<std::size_t> others = index;
    others[axis_] = 0;
    const auto key = std::make_pair(point.replica, others);
    const auto end = ends_.find(key);
    if (end != ends_.end()) {
      point.continues_from = end->second.hash;
      point.chain_phi = end->second.first_phi;
      point.previous_phi = end->second.phi;
    }
    ends_[key] = {point_hash(point), point.chain_phi != 0 ? point.chain_phi : point.phi,
                  point.phi};
  }

 private:
  struct ChainEnd {
    std::string hash;
    double first_phi;
    double phi;
  };
  std::size_t axis_;
  std::map<std::pair<int, std::vector<std::size_t>>, ChainEnd> ends_;
};

void validate_point(const CampaignSpec& spec, const DimensionlessPoint& point,
                    const std::vector<std::size_t>& index) {
  check_start_keys(spec, point, index);
  check_control_keys(spec, point, index);
  check_protocol_keys(spec, point, index);
  check_friction_keys(spec, point, index);
  const auto problem = point_problem(point);
  if (!problem) return;
  const auto field = [&](const std::string& key) { return source_field(spec, index, key); };
  std::string key = problem->key;
  if (problem->blame_by_reference) {
    key = blamed_key(point, *problem);
  } else if (key == "h_min") {
    // The one of the pair whose reset fixes it; if both do, the swept one of the two, if
    // only one is swept: that is where the bad pair is.
    const auto fixing = keys_whose_reset_fixes(point, {"h_min", "h_cut"});
    if (fixing.size() == 1) {
      key = fixing.front();
    } else {
      const bool blame_h_cut = field("h_cut").rfind("sweep.", 0) == 0 &&
                               field("h_min").rfind("base.", 0) == 0;
      key = blame_h_cut ? "h_cut" : "h_min";
    }
  }
  throw InputError(field(key), problem->value && key == problem->key ? *problem->value
                                                                      : value_text(point, key),
                   problem->message);
}

}  // namespace

std::size_t CampaignSpec::point_count() const {
  constexpr std::size_t kSaturated = std::numeric_limits<std::size_t>::max();
  std::size_t count = replicas > 0 ? static_cast<std::size_t>(replicas) : 0;
  for (const auto& axis : sweep) {
    const std::size_t n = axis.values.size();
    if (n != 0 && count > kSaturated / n) return kSaturated;
    count *= n;
  }
  return count;
}

std::vector<DimensionlessPoint> CampaignSpec::points() const {
  std::vector<DimensionlessPoint> result;
  result.reserve(point_count() <= kMaxCampaignPoints ? point_count() : 0);
  ChainLinker chains(*this);
  for_each_point(*this, [&](DimensionlessPoint point, const std::vector<std::size_t>& index) {
    chains.link(point, index);
    result.push_back(point);
  });
  return result;
}

void validate_campaign_points(const CampaignSpec& spec) {
  if (spec.point_count() > kMaxCampaignPoints) {
    throw InputError("sweep", fmt::format("{} points", spec.point_count()),
                     fmt::format("a campaign may have at most {} points (sweep lengths "
                                 "times replicas)",
                                 kMaxCampaignPoints));
  }
  ChainLinker chains(spec);
  for_each_point(spec, [&](DimensionlessPoint point, const std::vector<std::size_t>& index) {
    chains.link(point, index);  // a continued point has its chain's particles
    validate_point(spec, point, index);
  });
}

}  // namespace rheo
