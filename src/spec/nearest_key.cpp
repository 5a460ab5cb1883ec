#include "spec/nearest_key.h"

#include <algorithm>
#include <cctype>

#include "common/printable_text.h"

namespace rheo {
namespace {

constexpr std::size_t kCloseEnough = 3;  // edits beyond which we also list every key
// Keys longer than this get no suggestion: no valid key is near, and the edit distance
// costs their length times the candidates' (seconds for a megabyte-long key).
constexpr std::size_t kMaxSuggestedKeyBytes = 100;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::size_t edit_distance(const std::string& a_in, const std::string& b_in) {
  const std::string a = lower(a_in);
  const std::string b = lower(b_in);
  std::vector<std::size_t> previous(b.size() + 1);
  std::vector<std::size_t> current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitute});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 0;
  for (const auto& candidate : candidates) {
    const std::size_t distance = edit_distance(key, candidate);
    if (best.empty() || distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string unknown_key_message(const std::string& key,
                                const std::vector<std::string>& candidates) {
  std::string message = "unknown key '" + shortened(key, 60) + "'";
  if (key.size() > kMaxSuggestedKeyBytes) {
    message += " (valid keys:";
    for (const auto& candidate : candidates) message += " " + candidate;
    return message + ")";
  }
  const std::string nearest = nearest_key(key, candidates);
  if (nearest.empty()) return message;
  message += "; did you mean '" + nearest + "'?";
  if (edit_distance(key, nearest) > kCloseEnough) {
    message += " (valid keys:";
    for (const auto& candidate : candidates) message += " " + candidate;
    message += ")";
  }
  return message;
}

}  // namespace rheo
