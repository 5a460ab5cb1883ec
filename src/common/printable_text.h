#pragma once
// User text (a path, a spec value, a query cell) made safe to print on a terminal: control
// characters (newlines, ESC sequences, NUL) shown as escapes, so a message or a table keeps
// its lines and no byte of the text can drive the terminal.
#include <cstddef>
#include <string>
#include <string_view>

namespace rheo {

// "\n", "\r", "\t" as those two-character escapes, other bytes below 0x20 and 0x7f as
// "\xHH"; everything else (UTF-8 included) unchanged. Longer than max_length bytes: cut
// by shortened() below.
std::string printable_text(std::string_view text, std::size_t max_length = 1000);

// Longest field or value an InputError keeps, in bytes: a spec may hold megabytes in one
// key or value, and a message quoting all of it is unreadable (and was, for a 10^5-deep
// list, a crash).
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
