#include "run/progress_reader.h"

#include <cctype>
#include <cstdlib>
#include <vector>

namespace rheo {
namespace {

std::vector<std::string_view> fields(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

bool is_integer(std::string_view field) {
  if (field.empty()) return false;
  for (char c : field)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

void LastThermoStep::line(std::string_view text) {
  const auto f = fields(text);
  if (f.empty()) return;
  if (f[0] == "Step") {
    columns_ = f.size();
    pending_.assign(f.begin(), f.end());
    return;
  }
  if (f.size() >= 2 && f[0] == "Loop" && f[1] == "time") {
    columns_ = 0;
    return;
  }
  if (columns_ > 0 && f.size() == columns_ && is_integer(f[0])) {
    step_ = std::stoll(std::string(f[0]));
    if (!pending_.empty()) header_ = std::move(pending_), pending_.clear();
    row_.assign(f.begin(), f.end());
  }
}

std::optional<double> LastThermoStep::value(std::string_view column) const {
  for (std::size_t k = 0; k < header_.size() && k < row_.size(); ++k) {
    if (header_[k] != column) continue;
    char* end = nullptr;
    const double x = std::strtod(row_[k].c_str(), &end);
    if (end && *end == '\0') return x;
    return std::nullopt;
  }
  return std::nullopt;
}

std::optional<std::int64_t> LogProgress::read() {
  std::FILE* file = std::fopen(path_.c_str(), "rb");
  if (!file) return seen_file_ ? last_.step() : std::nullopt;
  seen_file_ = true;
  if (std::fseek(file, offset_, SEEK_SET) == 0) {
    char buffer[1 << 16];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) {
      offset_ += static_cast<long>(n);
      partial_line_.append(buffer, n);
    }
  }
  std::fclose(file);
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_line_.find('\n', start)) != std::string::npos;
       start = nl + 1)
    last_.line(std::string_view(partial_line_).substr(start, nl - start));
  partial_line_.erase(0, start);
  return last_.step().value_or(0);
}

}  // namespace rheo
