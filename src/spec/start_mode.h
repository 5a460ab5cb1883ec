#pragma once
// Where a point's shear run starts (docs/spec.md, "Warm starts"): a fresh packing (the
// seed's in.create), or the final sheared state of the point before it along the spec's
// chain key, brought to this point's volume fraction (or target) under shear.
#include <optional>
#include <string_view>

namespace rheo {

enum class StartMode { fresh, continued };

// Spec names: "fresh", "continue".
inline const char* to_string(StartMode start) {
  return start == StartMode::continued ? "continue" : "fresh";
}

inline std::optional<StartMode> parse_start_mode(std::string_view name) {
  if (name == "fresh") return StartMode::fresh;
  if (name == "continue") return StartMode::continued;
  return std::nullopt;
}

}  // namespace rheo
