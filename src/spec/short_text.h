#pragma once
// Bounded text for error messages: a spec may hold megabytes in one key or value, and a
// message quoting all of it is unreadable (and was, for a 10^5-deep list, a crash).
#include <cstddef>
#include <string>

namespace rheo {

// Longest field or value an InputError quotes, in bytes.
inline constexpr std::size_t kMaxQuotedBytes = 300;

// `text` when it has at most max_bytes bytes, else its first bytes (never half a UTF-8
// character) and "...".
inline std::string shortened(const std::string& text, std::size_t max_bytes = kMaxQuotedBytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t end = max_bytes >= 3 ? max_bytes - 3 : 0;
  // Back to the start of a character: UTF-8 continuation bytes are 10xxxxxx.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end) + "...";
}

}  // namespace rheo
