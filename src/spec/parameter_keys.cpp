#include "spec/parameter_keys.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "common/input_error.h"
#include "common/printable_text.h"

namespace rheo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxInt32 = 2147483647.0;  // LAMMPS reads seeds and intervals as int
// Random close packing is ~0.64 and ordered packing of spheres ends at pi/sqrt(18).
constexpr double kMaxPhi = 0.74;

std::string range_text(const ParameterKey& key) {
  std::string text;
  if (key.minimum > -kInf) {
    text = fmt::format("{} {}", key.minimum_open ? ">" : ">=", key.minimum);
  }
  if (key.maximum < kInf) {
    if (!text.empty()) text += " and ";
    text += fmt::format("{} {}", key.maximum_open ? "<" : "<=", key.maximum);
  }
  return text;
}

bool in_range(const ParameterKey& key, double x) {
  const bool above = key.minimum_open ? x > key.minimum : x >= key.minimum;
  const bool below = key.maximum_open ? x < key.maximum : x <= key.maximum;
  return above && below;
}

}  // namespace

const std::vector<ParameterKey>& parameter_keys() {
  using K = ParameterKind;
  static const std::vector<ParameterKey> keys = {
      {"a_over_L", K::real, true, 0, true, kInf, false,
       "small-particle radius over box length"},
      // Required by control "rate" and "pressure" (campaign_points.cpp checks per point).
      {"stiffness_number", K::real, false, 0, true, kInf, false,
       "shear rate in units of the contact frequency sqrt(k_n / rho a^3)"},
      {"stokes_number", K::real, false, 0, true, kInf, false,
       "rho gamma_dot a^2 / eta_f; it sets the fluid viscosity"},
      {"mu", K::real, true, 0, false, kInf, false, "friction coefficient"},
      {"phi", K::real, true, 0, true, kMaxPhi, true,
       "volume fraction; spheres cannot pack beyond 0.74"},
      // Required except under protocol "oscillatory" (campaign_points.cpp checks per point).
      {"strain", K::real, false, 0, true, kInf, false, "total shear strain"},
      {"size_ratio", K::real, false, 1, false, kInf, false,
       "large radius over small radius"},
      {"kt_over_kn", K::real, false, 0, false, 1, false,
       "tangential over normal contact stiffness; elastic spheres have 2/3 to 1, and the "
       "timestep rules resolve the normal contact, not a stiffer tangential one"},
      {"h_min", K::real, false, 0, true, kInf, false,
       "lubrication gap floor, in units of the small radius"},
      {"h_cut", K::real, false, 0, true, kInf, false,
       "lubrication gap cutoff, in units of the small radius"},
      {"timestep", K::real_or_auto, false, 0, true, kInf, false,
       "LAMMPS timestep, or \"auto\""},
      {"creation_timestep", K::real_or_auto, false, 0, true, kInf, false,
       "LAMMPS timestep of the packing creation, or \"auto\""},
      {"creation_time", K::real_or_auto, false, 0, true, kInf, false,
       "time units of the packing creation's relaxation, or \"auto\""},
      {"seed", K::integer, false, 1, false, kMaxInt32, false,
       "LAMMPS random seeds are positive 32-bit integers"},
      {"dump_every", K::integer, false, 0, false, kMaxInt32, false,
       "steps between particle dumps, 0 for none"},
      {"allow_unstable", K::boolean, false, 0, false, 1, false,
       "true accepts an explicit timestep above the stability limit"},
      {"target_error", K::real, false, 0, false, 1, true,
       "relative standard error of eta_r at which the shear run stops, 0 for none"},
      {"max_strain", K::real, false, 0, false, kInf, false,
       "largest total strain with target_error, 0 for 10 x strain"},
      {"control", K::choice, false, 0, false, 2, false,
       "what the rheometer holds: \"rate\", \"stress\" or \"pressure\""},
      {"viscous_number", K::real, false, 0, true, kInf, false,
       "imposed-pressure target J = eta_f gamma_dot / P_yy"},
      {"stress_stiffness_number", K::real, false, 0, true, kInf, false,
       "imposed stress in units of the contact scale: (sigma / eta_f) sqrt(rho a^3 / k_n)"},
      {"stress_stokes_number", K::real, false, 0, true, kInf, false,
       "imposed stress in units of the fluid's: rho sigma a^2 / eta_f^2"},
      {"protocol", K::choice, false, 0, false, 3, false,
       "what the shear run does in time: \"steady\", \"reversal\", \"oscillatory\" or "
       "\"steps\""},
      {"reversal_strain", K::real, false, 0, true, kInf, false,
       "strain sheared forward before the reversal"},
      {"strain_amplitude", K::real, false, 0, true, kInf, false,
       "oscillatory strain amplitude gamma_0"},
      {"cycles", K::integer, false, 1, false, 100000, false,
       "number of oscillation cycles, 1 to 100000"},
      {"step_factor", K::real, false, 0, true, kInf, false,
       "ratio of the second rate (or stress) of a step program to the first"},
      {"step_strain", K::real, false, 0, true, kInf, false, "strain of each step"},
      {"friction_model", K::choice, false, 0, false, 2, false,
       "how contacts rub: \"constant\", \"critical_load\" or \"repulsion\""},
      {"stress_ratio", K::real, false, 0, true, kInf, false,
       "imposed stress over the onset stress, sigma / sigma*"},
      {"rate_ratio", K::real, false, 0, true, kInf, false,
       "fluid stress over the onset stress, eta_f gamma_dot / sigma*"},
      {"repulsion_length", K::real, false, 0, true, 1, false,
       "Debye length of the repulsion over the small radius, lambda / a"},
      {"rolling_friction", K::real, false, 0, false, kInf, false,
       "rolling friction coefficient mu_roll, 0 for none"},
      {"adhesion_ratio", K::real, false, 0, false, kInf, false,
       "adhesive stress F_a / (6 pi a^2) over the point's stress, 0 for none"},
      {"start", K::choice, false, 0, false, 1, false,
       "where the shear run starts: \"fresh\" (a new packing) or \"continue\" (the state "
       "of the point before it along the chain key)"},
      {"approach_strain", K::real, false, 0, true, kInf, false,
       "strain over which a continued point is brought to its volume fraction"},
  };
  return keys;
}

const std::vector<std::string>& choice_names(const ParameterKey& key) {
  static const std::vector<std::string> control = {"rate", "stress", "pressure"};
  static const std::vector<std::string> protocol = {"steady", "reversal", "oscillatory",
                                                    "steps"};
  static const std::vector<std::string> friction = {"constant", "critical_load", "repulsion"};
  static const std::vector<std::string> start = {"fresh", "continue"};
  static const std::vector<std::string> none;
  const std::string name = key.name;
  return name == "control" ? control
         : name == "protocol" ? protocol
         : name == "friction_model" ? friction
         : name == "start" ? start
                                    : none;
}

std::vector<std::string> parameter_key_names() {
  std::vector<std::string> names;
  for (const auto& key : parameter_keys()) names.emplace_back(key.name);
  return names;
}

const ParameterKey* find_parameter_key(const std::string& name) {
  for (const auto& key : parameter_keys()) {
    if (name == key.name) return &key;
  }
  return nullptr;
}

namespace {

std::string quoted(const std::string& text, std::size_t limit) {
  // `replace`: a cut may not end inside a character, but be safe if it does.
  return nlohmann::ordered_json(shortened(text, limit + 1))
      .dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

// Appends the JSON text of `json` to `out`, stopping once `out` is longer than `limit`:
// never a dump of the whole value (megabytes, or a recursion as deep as its nesting, which
// overflowed the stack at 10^5 levels), and at most `limit` levels deep, since each level
// writes a bracket first.
void append_json_text(const nlohmann::ordered_json& json, std::string& out,
                      std::size_t limit) {
  if (out.size() > limit) return;
  if (json.is_array() || json.is_object()) {
    out += json.is_array() ? '[' : '{';
    bool first = true;
    for (auto item = json.begin(); item != json.end(); ++item) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      if (json.is_object()) out += quoted(item.key(), limit) + ":";
      append_json_text(*item, out, limit);
    }
    out += json.is_array() ? ']' : '}';
  } else if (json.is_string()) {
    out += quoted(json.get_ref<const std::string&>(), limit);
  } else {
    out += json.dump();  // a number, boolean or null: short
  }
}

}  // namespace

std::string json_value_text(const nlohmann::ordered_json& json) {
  constexpr std::size_t kMaxLength = 60;
  std::string text;
  append_json_text(json, text, kMaxLength);
  return shortened(text, kMaxLength);
}

ParameterValue parse_parameter_value(const ParameterKey& key,
                                     const nlohmann::ordered_json& json,
                                     const std::string& field) {
  const std::string text = json_value_text(json);
  if (key.kind == ParameterKind::real_or_auto && json.is_string()) {
    if (json.get<std::string>() == "auto") return std::nullopt;
    throw InputError(field, text, "must be a number > 0 or \"auto\"");
  }
  if (key.kind == ParameterKind::choice) {
    const auto& names = choice_names(key);
    if (json.is_string()) {
      const std::string name = json.get<std::string>();
      for (std::size_t i = 0; i < names.size(); ++i)
        if (name == names[i]) return static_cast<double>(i);
    }
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
    throw InputError(field, text, fmt::format("must be one of {} ({})", list, key.why));
  }
  if (key.kind == ParameterKind::boolean) {
    if (json.is_boolean()) return json.get<bool>() ? 1.0 : 0.0;
    throw InputError(field, text, fmt::format("must be true or false, not a {}",
                                              json.type_name()));
  }
  if (!json.is_number()) {
    const char* expected = key.kind == ParameterKind::integer        ? "an integer"
                           : key.kind == ParameterKind::real_or_auto ? "a number or \"auto\""
                                                                     : "a number";
    throw InputError(field, text,
                     fmt::format("must be {}, not a {}", expected, json.type_name()));
  }
  const double x = json.get<double>();
  if (!std::isfinite(x)) throw InputError(field, text, "must be a finite number");
  if (key.kind == ParameterKind::integer && x != std::floor(x)) {
    throw InputError(field, text, "must be an integer");
  }
  if (!in_range(key, x)) {
    throw InputError(field, text,
                     fmt::format("must be {} ({})", range_text(key), key.why));
  }
  return x;
}

void set_parameter(DimensionlessPoint& point, const std::string& key,
                   const ParameterValue& value) {
  const double x = value.value_or(0);
  if (key == "a_over_L") point.a_over_L = x;
  else if (key == "stiffness_number") point.stiffness_number = x;
  else if (key == "stokes_number") point.stokes_number = x;
  else if (key == "mu") point.mu = x;
  else if (key == "phi") point.phi = x;
  else if (key == "strain") point.strain = x;
  else if (key == "size_ratio") point.size_ratio = x;
  else if (key == "kt_over_kn") point.kt_over_kn = x;
  else if (key == "h_min") point.h_min = x;
  else if (key == "h_cut") point.h_cut = x;
  else if (key == "timestep") point.timestep = value;
  else if (key == "creation_timestep") point.creation_timestep = value;
  else if (key == "creation_time") point.creation_time = value;
  else if (key == "seed") point.seed = static_cast<std::int64_t>(x);
  else if (key == "dump_every") point.dump_every = static_cast<std::int64_t>(x);
  else if (key == "allow_unstable") point.allow_unstable = x != 0;
  else if (key == "target_error") point.target_error = x;
  else if (key == "max_strain") point.max_strain = x;
  else if (key == "control") point.control = static_cast<ControlMode>(static_cast<int>(x));
  else if (key == "viscous_number") point.viscous_number = x;
  else if (key == "stress_stiffness_number") point.stress_stiffness_number = x;
  else if (key == "stress_stokes_number") point.stress_stokes_number = x;
  else if (key == "protocol") point.protocol = static_cast<ShearProtocol>(static_cast<int>(x));
  else if (key == "reversal_strain") point.reversal_strain = x;
  else if (key == "strain_amplitude") point.strain_amplitude = x;
  else if (key == "cycles") point.cycles = x;
  else if (key == "step_factor") point.step_factor = x;
  else if (key == "step_strain") point.step_strain = x;
  else if (key == "friction_model")
    point.friction_model = static_cast<FrictionModel>(static_cast<int>(x));
  else if (key == "stress_ratio") point.stress_ratio = x;
  else if (key == "rate_ratio") point.rate_ratio = x;
  else if (key == "repulsion_length") point.repulsion_length = x;
  else if (key == "rolling_friction") point.rolling_friction = x;
  else if (key == "adhesion_ratio") point.adhesion_ratio = x;
  else if (key == "start") point.start = static_cast<StartMode>(static_cast<int>(x));
  else if (key == "approach_strain") point.approach_strain = x;
  else throw std::logic_error("set_parameter: no key " + key);
}

}  // namespace rheo
