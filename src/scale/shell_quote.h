#pragma once
// POSIX shell quoting for the scripts we generate (sbatch scripts): a user's path or
// name never reaches the shell unquoted.
#include <string>
#include <string_view>

namespace rheo {

// One shell word that expands to exactly `text`: '...' with every ' written as '\''.
// Plain words made only of [A-Za-z0-9_./:=+-] (and not empty) are returned as they are.
std::string shell_quote(std::string_view text);

}  // namespace rheo
