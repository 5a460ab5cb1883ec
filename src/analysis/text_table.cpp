#include "analysis/text_table.h"

#include <algorithm>

namespace rheo::analysis {

std::string aligned_columns(const std::vector<std::vector<std::string>>& table,
                            const std::vector<bool>& left, const std::string& indent) {
  if (table.empty()) return "";
  std::vector<std::size_t> width(table.front().size(), 0);
  const auto length = [](const std::string& s) {
    return static_cast<std::size_t>(
        std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xc0) != 0x80; }));
  };
  for (const auto& row : table)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], length(row[c]));
  std::string out;
  for (const auto& row : table) {
    std::string line = indent;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - length(row[c]), ' ');
      line += (c ? "  " : "") + (left[c] ? row[c] + pad : pad + row[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace rheo::analysis
