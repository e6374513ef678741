// The rule index of the reduction: the rules that may match a goal, found by
// the principal functor of its pattern rather than by trying every rule.
//
// A goal can unify only with heads of its kind whose pattern has the same
// principal functor (symbol, number, string, or list head and length), so the
// single-head rules are indexed by that key; rules whose pattern (or list head)
// is a variable match any goal and are in every list. Without the index each
// goal tried every rule: O(goals x rules), quadratic in the program. Building
// it is O(rules x distinct keys) at worst, O(rules) in the usual case of few
// variable patterns; lists keep source order.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "ir/module.h"

namespace gapps::reduction {

class RuleIndex {
public:
  explicit RuleIndex(const Module& mod);

  // The rules of mod.rules (indices) that may match the goal (ach/maint PAT ..)
  // whose pattern is `pattern` under env, in source order. O(1) lookup.
  const std::vector<size_t>& candidates(bool maint, const Term* pattern, Env env) const {
    auto k = patternKey(maint, pattern, env);
    if (!k) return allRules_;
    auto it = index_.find(*k);
    return it == index_.end() ? wildRules_ : it->second;
  }

private:
  // The key: kind (with ach/maint), then the symbol or string (interned, so its
  // address names it), the integer, or the list's length and head symbol. A list
  // whose head is neither a symbol nor a variable gets no key (its rule is tried
  // on every goal), which is rare and only slower. O(1), no allocation.
  struct PatKey {
    int kind = 0;
    const std::string* name = nullptr;
    i128 ival = 0;
    size_t len = 0;
    bool operator==(const PatKey& o) const {
      return kind == o.kind && name == o.name && ival == o.ival && len == o.len;
    }
  };
  struct PatKeyHash {
    size_t operator()(const PatKey& k) const {
      size_t h = std::hash<const void*>()(k.name) ^ (static_cast<size_t>(k.kind) * 0x9e3779b97f4a7c15ULL);
      h ^= std::hash<uint64_t>()(static_cast<uint64_t>(k.ival)) + (h << 6) + (h >> 2);
      return h ^ (k.len * 0x100000001b3ULL);
    }
  };
  static std::optional<PatKey> patternKey(bool maint, const Term* t, Env env);

  std::unordered_map<PatKey, std::vector<size_t>, PatKeyHash> index_;  // pattern key -> candidate rules
  std::vector<size_t> wildRules_;                                     // rules with a variable pattern
  std::vector<size_t> allRules_;
};

}  // namespace gapps::reduction
