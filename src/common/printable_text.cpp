#include "common/printable_text.h"

#include <fmt/format.h>

namespace rheo {

std::string printable_text(std::string_view text, std::size_t max_length) {
  std::size_t end = text.size();
  if (end > max_length) {
    end = max_length;
    // Not inside a UTF-8 sequence: continuation bytes are 10xxxxxx.
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  }
  std::string out;
  out.reserve(end);
  for (std::size_t k = 0; k < end; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  if (end < text.size()) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

}  // namespace rheo
