#pragma once
// The rows of a read-only query, typed as sqlite returned them, ready for format_rows; and
// typed reads of one value for code that knows its columns.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace rheo {

// NULL, INTEGER, REAL, TEXT (BLOBs arrive as hex text, X'0a1b').
using QueryValue = std::variant<std::monostate, std::int64_t, double, std::string>;

struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<QueryValue>> rows;  // each row has columns.size() values
};

// The text of a TEXT value; empty for NULL and numbers.
inline std::optional<std::string> text_value(const QueryValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  return std::nullopt;
}

// An INTEGER or REAL value as a double; NaN for NULL and text.
inline double number_value(const QueryValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return *d;
  if (const auto* n = std::get_if<std::int64_t>(&value)) return static_cast<double>(*n);
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rheo
