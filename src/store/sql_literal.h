#pragma once
// SQL string literals for the statements the store builds from known values (campaign
// names, point hashes): quotes doubled, so a value can never end the literal.
#include <string>
#include <vector>

namespace rheo {

inline std::string sql_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += (c == '\'' ? std::string("''") : std::string(1, c));
  return quoted + "'";
}

// "'a', 'b', ..." for an IN (...) list.
inline std::string sql_quoted_list(const std::vector<std::string>& texts) {
  std::string list;
  for (const auto& t : texts) list += (list.empty() ? "" : ", ") + sql_quote(t);
  return list;
}

}  // namespace rheo
