#pragma once
// Line and column of a byte offset in a text, for reporting malformed JSON.
#include <cstddef>
#include <string>

namespace rheo {

struct TextPosition {
  std::size_t line = 1;    // 1-based
  std::size_t column = 1;  // 1-based, in bytes
};

// Position of the character at 0-based `offset` (clamped to the text's end).
TextPosition text_position(const std::string& text, std::size_t offset);

}  // namespace rheo
