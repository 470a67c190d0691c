#include "maxinfo/core/registry.hpp"

#include <algorithm>
#include <cctype>

namespace maxinfo::core {
namespace {

char lower(char c) {
  return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions of
// neighbours each cost 1 ("eps-maxinfo" and "esp-maxinfo" are one edit apart).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

}  // namespace

std::string indefinite_article(std::string_view noun) {
  return !noun.empty() && std::string_view("aeiouAEIOU").find(noun.front()) != noun.npos ? "an"
                                                                                         : "a";
}

std::string closest_name(std::string_view name, const std::vector<std::string>& known) {
  // Names longer than this are not typos of a registered name; the cap bounds the work.
  if (name.empty() || name.size() > 256) return "";
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_distance) best = k, best_distance = d;  // ties: the first registered
  }
  return best;
}

std::string unknown_name_message(std::string_view kind, std::string_view name,
                                 const std::vector<std::string>& known) {
  std::string msg = "unknown " + std::string(kind) + " '" + std::string(name) + "'";
  if (known.empty()) return msg + "; none is registered";
  if (const std::string close = closest_name(name, known); !close.empty())
    msg += "; did you mean '" + close + "'? known: ";
  else
    msg += "; known: ";
  for (std::size_t i = 0; i < known.size(); ++i) msg += (i ? ", " : "") + known[i];
  return msg;
}

}  // namespace maxinfo::core
