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
// there (at a character boundary) with "... (N bytes)" appended.
std::string printable_text(std::string_view text, std::size_t max_length = 1000);

}  // namespace rheo
