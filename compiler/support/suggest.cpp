// Near-miss suggestions: see suggest.h.
#include "support/suggest.h"

#include <algorithm>
#include <set>

namespace gapps {

size_t editDistance(std::string_view a, std::string_view b, size_t limit) {
  const size_t n = a.size(), m = b.size();
  if ((n > m ? n - m : m - n) > limit) return limit + 1;
  // Three rows of the dynamic programme (the transposition looks two back).
  std::vector<size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (size_t j = 0; j <= m; ++j) prev[j] = j;
  for (size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    size_t rowMin = cur[0];
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      size_t d = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d = std::min(d, prev2[j - 2] + 1);
      cur[j] = d;
      rowMin = std::min(rowMin, d);
    }
    if (rowMin > limit) return limit + 1;  // every later row is at least this
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return std::min(prev[m], limit + 1);
}

std::vector<std::string> nearestNames(std::string_view name, const std::vector<std::string>& candidates) {
  if (name.empty()) return {};
  const size_t limit = std::min(std::max<size_t>(name.size() / 3, 1), name.size() - 1);
  if (limit == 0) return {};
  size_t best = limit + 1;
  std::vector<std::string> out;
  std::set<std::string_view> seen;
  for (const std::string& c : candidates) {
    if (c == name || !seen.insert(c).second) continue;
    const size_t d = editDistance(name, c, std::min(limit, best));
    if (d > limit || d > best) continue;
    if (d < best) out.clear();
    best = d;
    out.push_back(c);
  }
  return out;
}

std::string quotedList(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += "'" + names[i] + "'";
  }
  return s;
}

std::string didYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  std::vector<std::string> near = nearestNames(name, candidates);
  if (near.size() > 3) near.resize(3);
  return near.empty() ? std::string() : "; did you mean " + quotedList(near) + "?";
}

}  // namespace gapps
