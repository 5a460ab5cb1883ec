#pragma once
// Suggestions for misspelt spec keys.
#include <cstddef>
#include <string>
#include <vector>

namespace rheo {

// Levenshtein distance (insert, delete, substitute; each costs 1), case-insensitive.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `key` by edit_distance; the first one wins a tie. Empty when
// there are no candidates.
std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates);

// "unknown key 'stoks_number'; did you mean 'stokes_number'?", plus the list of valid keys
// when even the nearest one is far (more than 3 edits) from what was written.
std::string unknown_key_message(const std::string& key,
                                const std::vector<std::string>& candidates);

}  // namespace rheo
