#pragma once
// The rows of a read-only query, typed as sqlite returned them, ready for format_rows.
#include <cstdint>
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

}  // namespace rheo
