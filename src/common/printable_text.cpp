#include "common/printable_text.h"

#include <fmt/format.h>

namespace rheo {

std::string printable_text(std::string_view text, std::size_t max_length) {
  const std::string cut = shortened(std::string(text), max_length);
  std::string out;
  out.reserve(cut.size());
  for (const char byte : cut) {
    const auto c = static_cast<unsigned char>(byte);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += byte;
  }
  return out;
}

}  // namespace rheo
