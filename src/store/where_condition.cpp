#include "store/where_condition.h"

#include <cctype>

#include "common/input_error.h"

namespace rheo {

void check_where_condition(const std::string& where) {
  const auto refuse = [&](const std::string& why) {
    return InputError("--where", where, why + "; give one SQL condition on the results view, "
                                              "e.g. \"phi >= 0.5 AND mu = 0.1\"");
  };
  int depth = 0;
  char quote = 0;
  bool any = false;
  for (std::size_t i = 0; i < where.size(); ++i) {
    const char c = where[i];
    if (quote) {
      if (c == quote) {
        if (i + 1 < where.size() && where[i + 1] == quote) ++i;  // doubled quote
        else quote = 0;
      }
      continue;
    }
    if (c == '\'' || c == '"' || c == '`') { quote = c; any = true; continue; }
    if (c == '[') { quote = ']'; any = true; continue; }
    if (c == ';') throw refuse("';' is not allowed (one condition, not statements)");
    if (c == '-' && i + 1 < where.size() && where[i + 1] == '-')
      throw refuse("comments ('--') are not allowed");
    if (c == '/' && i + 1 < where.size() && where[i + 1] == '*')
      throw refuse("comments ('/*') are not allowed");
    if (c == '(') ++depth;
    if (c == ')' && --depth < 0) throw refuse("unbalanced ')'");
    if (!std::isspace(static_cast<unsigned char>(c))) any = true;
  }
  if (quote) throw refuse("unterminated quote");
  if (depth != 0) throw refuse("unbalanced '('");
  if (!any) throw refuse("empty condition");
}

}  // namespace rheo
