#pragma once
// The keys a spec's `base` and `sweep` may set: JSON type, whether required, range rule,
// and how a value lands in a DimensionlessPoint. The single list of keys of the spec.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "spec/dimensionless_point.h"

namespace rheo {

enum class ParameterKind {
  real,          // finite JSON number
  integer,       // JSON number with an integral value
  real_or_auto,  // finite JSON number or the string "auto" (timestep)
  boolean,       // JSON true or false (held as 1 or 0)
  choice,        // one of the names of choice_names(key) (held as its index)
};

// One value of a key: a number, or empty for "auto". Integers are below 2^31 in magnitude
// and so held exactly.
using ParameterValue = std::optional<double>;

struct ParameterKey {
  const char* name;
  ParameterKind kind;
  bool required;     // must appear in base or in sweep (otherwise it has a default)
  double minimum;    // lowest allowed value
  bool minimum_open; // value must be strictly above the minimum
  double maximum;    // highest allowed value
  bool maximum_open; // value must be strictly below the maximum
  const char* why;   // reason for the range, appended to range errors
};

const std::vector<ParameterKey>& parameter_keys();
// The names a choice key accepts, in index order ("control": rate, stress, pressure).
const std::vector<std::string>& choice_names(const ParameterKey& key);
std::vector<std::string> parameter_key_names();
const ParameterKey* find_parameter_key(const std::string& name);  // nullptr if unknown

// Converts `json` into a value of `key`, checking type, finiteness and range; throws
// InputError(field, json as text, why).
ParameterValue parse_parameter_value(const ParameterKey& key,
                                     const nlohmann::ordered_json& json,
                                     const std::string& field);

// Writes a value (already parsed for `key`) into the matching field of `point`.
void set_parameter(DimensionlessPoint& point, const std::string& key,
                   const ParameterValue& value);

// Short JSON text of a value for error messages (long values are cut).
std::string json_value_text(const nlohmann::ordered_json& json);

}  // namespace rheo
