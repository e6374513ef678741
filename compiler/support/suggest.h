// Near-miss suggestions: the names closest to a misspelt one, for the "did you
// mean ...?" of a diagnostic (unknown names, fields, goals, inputs of `gapps
// eval`, command-line options).
//
// The distance is the optimal string alignment distance (Levenshtein with a
// transposition of two neighbours counted as one edit, as `refl-lef` for
// `refl-left` is one edit and `rnage` for `range` one). A candidate is near when it
// is at most a third of the name's length away (at least one edit; Clang's
// typo correction allows (n + 2) / 3, which for short names suggested `shr` for
// `sqrt`), and never as far as the name is long (`x` does not suggest `y`).
// Cost: O(|a| |b|) a pair, bounded early by the limit; suggestions are made only
// for a message.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gapps {

// The edit distance of a and b, or limit + 1 as soon as it is known to exceed limit.
size_t editDistance(std::string_view a, std::string_view b, size_t limit);

// The candidates nearest to `name` (all those at the smallest distance, in their
// order, duplicates and `name` itself left out), if that distance is near
// (above); empty if none is.
std::vector<std::string> nearestNames(std::string_view name, const std::vector<std::string>& candidates);

// "'a'", "'a' or 'b'", "'a', 'b' or 'c'": names quoted for a message.
std::string quotedList(const std::vector<std::string>& names);

// "; did you mean 'x'?" (or "'x' or 'y'") for the nearest candidates, "" if none is near.
std::string didYouMean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace gapps
