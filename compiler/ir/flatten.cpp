// The flat program of a factored one: see flatten.h.
#include "ir/flatten.h"

#include <fmt/format.h>

namespace gapps {

namespace {

struct Flattener {
  const Program& p;

  // The pairs of block b, each as (its conditions, its chosen leaf pairs).
  struct Combo {
    std::vector<NodeId> conds;
    std::vector<uint32_t> leaves;
    const Origin* origin;  // a combination comes from the `and` that made its product
  };
  std::vector<Combo> block(const Block& b) {
    std::vector<Combo> res;
    for (const Item& it : b.items) {
      if (it.kind == Item::PairItem) {
        res.push_back({{p.pairs[it.index].cond}, {it.index}, &p.pairs[it.index].origin});
        continue;
      }
      const Product& pd = p.products[it.index];
      std::vector<Combo> acc = {{{pd.cond}, {}, &pd.origin}};
      for (const Block& part : pd.parts) {
        const std::vector<Combo> ks = block(part);
        std::vector<Combo> next;
        for (const Combo& a : acc)
          for (const Combo& k : ks) {
            Combo c = a;
            c.conds.insert(c.conds.end(), k.conds.begin(), k.conds.end());
            c.leaves.insert(c.leaves.end(), k.leaves.begin(), k.leaves.end());
            next.push_back(std::move(c));
          }
        acc = std::move(next);
      }
      for (Combo& c : acc) c.origin = &pd.origin;
      res.insert(res.end(), acc.begin(), acc.end());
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
  out->pairs.clear();
  out->products.clear();
  out->top.items.clear();
  if (!p.factored()) {
    out->pairs = p.pairs;
    return true;
  }
  Flattener fl{p};
  const size_t nf = p.fields().size();
  for (const Flattener::Combo& c : fl.block(p.top)) {
    Pair pr;
    pr.cond = out->dag.mkAnd(std::vector<NodeId>(c.conds));
    pr.action.assign(nf, kNoNode);
    for (size_t f = 0; f < nf; ++f)
      for (uint32_t k : c.leaves)
        if (p.pairs[k].action[f] != kNoNode) {
          pr.action[f] = p.pairs[k].action[f];
          break;
        }
    pr.origin = *c.origin;
    out->pairs.push_back(std::move(pr));
  }
  return true;
}

}  // namespace gapps
