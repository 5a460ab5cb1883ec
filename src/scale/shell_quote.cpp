#include "scale/shell_quote.h"

namespace rheo {

std::string shell_quote(std::string_view text) {
  bool plain = !text.empty();
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '/' || c == ':' || c == '=' || c == '+' ||
                    c == '-';
    if (!ok) { plain = false; break; }
  }
  // A leading '-' could read as an option, '=' in the first word as an assignment: both
  // harmless as arguments, but quote them anyway to keep the rule simple.
  if (plain && text.front() != '-' && text.find('=') == std::string_view::npos)
    return std::string(text);
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  out += "'";
  return out;
}

}  // namespace rheo
