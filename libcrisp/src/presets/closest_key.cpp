// "Did you mean ...?" for misspelt parameter names.
#include <algorithm>
#include <numeric>

#include "preset_detail.hpp"

namespace crisp::presets::detail {

// Levenshtein distance (insert, delete, substitute: 1 each), or `limit` as soon as it is
// known to be at least that: a long unknown key is compared with every known one, and a
// full table for each would make a typo's error message cost more than the whole load.
std::size_t editDistance(const std::string& a, const std::string& b, std::size_t limit) {
  const std::size_t length_gap = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  if (length_gap >= limit) return limit;
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    std::size_t row_minimum = row[0];
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
      row_minimum = std::min(row_minimum, row[j]);
    }
    if (row_minimum >= limit) return limit;  // no later row can come below this one's minimum
  }
  return std::min(row[b.size()], limit);
}

namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string closestKey(const std::string& key, const std::vector<std::string>& candidates) {
  // A group left out ("k_pos_x" for "task.k_pos_x") or a name cut short ("use_coriolis",
  // "nullspace.weights.fr3_joint1" for "...fr3_joint1.value") is a likelier slip than any
  // spelling; take the shortest such candidate.
  std::string best;
  for (const std::string& candidate : candidates) {
    const bool group_missing = endsWith(candidate, "." + key);
    const bool cut_short =
        candidate.size() > key.size() && candidate.compare(0, key.size(), key) == 0;
    if ((group_missing || cut_short) && (best.empty() || candidate.size() < best.size()))
      best = candidate;
  }
  if (!best.empty()) return best;
  // Otherwise the nearest spelling, if it is nearer than a third of the name (at least 2).
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = editDistance(key, candidate, best_distance);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

}  // namespace crisp::presets::detail
