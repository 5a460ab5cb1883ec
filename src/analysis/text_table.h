#pragma once
// Text tables of the reports: columns padded to their widest cell, counted in UTF-8 code
// points (for "±"), two spaces apart, right-aligned unless `left` says otherwise.
#include <string>
#include <vector>

namespace rheo::analysis {

// One line per row, each prefixed with `indent`, trailing spaces trimmed. Rows have the
// first row's column count.
std::string aligned_columns(const std::vector<std::vector<std::string>>& table,
                            const std::vector<bool>& left, const std::string& indent = "");

}  // namespace rheo::analysis
