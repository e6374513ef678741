// The rule index of the reduction: its key and its construction (rule_index.h).
#include "reduce/rule_index.h"

#include <algorithm>
#include <iterator>

namespace gapps::reduction {

std::optional<RuleIndex::PatKey> RuleIndex::patternKey(bool maint, const Term* t, Env env) {
  t = TermArena::walk(t, env);
  PatKey k;
  k.kind = (maint ? 8 : 0) + static_cast<int>(t->kind);
  switch (t->kind) {
    case TermKind::Var: return std::nullopt;
    case TermKind::Sym:
    case TermKind::Str: k.name = t->name; return k;
    case TermKind::Int: k.ival = t->ival; return k;
    case TermKind::List: {
      k.len = t->size();
      if (t->size() == 0) return k;
      const Term* h = TermArena::walk(t->kids[0], env);
      if (h->kind != TermKind::Sym) return std::nullopt;
      k.name = h->name;
      return k;
    }
  }
  return std::nullopt;
}

RuleIndex::RuleIndex(const Module& mod) {
  std::unordered_map<PatKey, std::vector<size_t>, PatKeyHash> byKey;
  std::vector<PatKey> order;  // keys in order of first appearance: a deterministic build
  for (size_t i = 0; i < mod.rules.size(); ++i) {
    const GoalHead& h = mod.rules[i].heads[0];
    auto k = patternKey(h.maint, h.pattern, nullptr);
    if (k) {
      auto& v = byKey[*k];
      if (v.empty()) order.push_back(*k);
      v.push_back(i);
    } else {
      wildRules_.push_back(i);
    }
    allRules_.push_back(i);
  }
  for (const PatKey& k : order) {
    const std::vector<size_t>& v = byKey[k];
    std::vector<size_t> merged;
    std::merge(v.begin(), v.end(), wildRules_.begin(), wildRules_.end(), std::back_inserter(merged));
    index_.emplace(k, std::move(merged));
  }
}

}  // namespace gapps::reduction
