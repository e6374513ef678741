// The flat program of a factored one: see flatten.h.
#include "ir/flatten.h"

#include <fmt/format.h>

#include <unordered_map>

namespace gapps {

namespace {

struct Flattener {
  const Program& p;
  ExprDag& dag;  // the flat program's (merged values are made in it)
  std::string err;

  // The pairs of block b, each as (its conditions, its action, its origin).
  struct Combo {
    std::vector<NodeId> conds;
    std::vector<NodeId> action;  // per field, kNoNode: ⊥
    const Origin* origin;        // a combination comes from the `and` that made its product
  };
  // Field f of a combination: ⊥ takes the other part; where both set it, the
  // first part's value, or the merger unit's merge of the two (its leaves
  // replaced by the values).
  NodeId mergeField(const Product& pd, size_t f, const std::vector<const Combo*>& parts) {
    const Merge* mg = pd.mergeOf(f);
    if (!mg) {
      for (const Combo* c : parts)
        if (c->action[f] != kNoNode) return c->action[f];
      return kNoNode;
    }
    std::unordered_map<NodeId, NodeId> with;
    bool any = false;
    const FieldDecl& fd = p.fields()[f];
    for (size_t m = 0; m < parts.size(); ++m) {
      if (mg->value[m] == kNoNode) continue;
      const NodeId a = parts[m]->action[f];
      any = any || a != kNoNode;
      with[mg->value[m]] = a != kNoNode ? a : fd.type.kind == VType::Bool ? dag.constBool(fd.dflt != 0)
                                                                           : dag.constInt(fd.dflt);
      if (!dag.isConst(mg->set[m])) with[mg->set[m]] = dag.constBool(a != kNoNode);
    }
    if (!any) return kNoNode;
    return dag.substitute(mg->out, with, &err);
  }
  std::vector<Combo> block(const Block& b) {
    std::vector<Combo> res;
    const size_t nf = p.fields().size();
    for (const Item& it : b.items) {
      if (it.kind == Item::PairItem) {
        res.push_back({{p.pairs[it.index].cond}, p.pairs[it.index].action, &p.pairs[it.index].origin});
        continue;
      }
      const Product& pd = p.products[it.index];
      std::vector<std::vector<Combo>> parts;
      for (const Block& part : pd.parts) parts.push_back(block(part));
      // Every combination, the first part outermost (LANGUAGE.md's order).
      std::vector<size_t> at(parts.size(), 0);
      std::vector<const Combo*> cs(parts.size());
      for (;;) {
        Combo c{{pd.cond}, std::vector<NodeId>(nf, kNoNode), &pd.origin};
        for (size_t m = 0; m < parts.size(); ++m) {
          cs[m] = &parts[m][at[m]];
          c.conds.insert(c.conds.end(), cs[m]->conds.begin(), cs[m]->conds.end());
        }
        for (size_t f = 0; f < nf; ++f) c.action[f] = mergeField(pd, f, cs);
        res.push_back(std::move(c));
        size_t m = parts.size();
        while (m-- > 0 && ++at[m] == parts[m].size()) at[m] = 0;
        if (m == SIZE_MAX) break;
      }
    }
    return res;
  }
};

}  // namespace

bool flattenProgram(const Program& p, uint64_t maxPairs, Program* out, std::string* why) {
  const uint64_t n = flatCount(p, p.topBlock());
  if (n > maxPairs) {
    *why = fmt::format("the flat program has {} pairs, past --max-pairs {}",
                       n == UINT64_MAX ? std::string("over 2^64") : std::to_string(n), maxPairs);
    return false;
  }
  out->module = p.module;
  out->dag = p.dag;
  out->emptyGoals = p.emptyGoals;
  out->stringTables = p.stringTables;
  out->next = p.next;  // over the fields as stored, which the flat program stores the same
  out->pairs.clear();
  out->products.clear();
  out->top.items.clear();
  if (!p.factored()) {
    out->pairs = p.pairs;
    return true;
  }
  Flattener fl{p, out->dag, {}};
  for (Flattener::Combo& c : fl.block(p.top)) {
    Pair pr;
    pr.cond = out->dag.mkAnd(std::move(c.conds));
    pr.action = std::move(c.action);
    pr.origin = *c.origin;
    out->pairs.push_back(std::move(pr));
  }
  if (!fl.err.empty()) {
    *why = "a merged value: " + fl.err;
    return false;
  }
  return true;
}

}  // namespace gapps
