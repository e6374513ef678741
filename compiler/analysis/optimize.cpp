// `-O`: dead pairs and implied conjuncts removed, proved by Z3 (see optimize.h).
//
// One incremental solver holds, for each block of the tree, ¬c'_j for every
// kept item j so far (c'_j its new valid; within the block's context the
// disjunction of the c'_j equals that of the original c_j, so either would
// do), under the block's context literal (plain assertions in the top block),
// and for the pair k at hand h_k -> c_k, a_i -> x_i and b_i -> ¬x_i for its
// conjuncts x_i. Then, r the block's literal (none at the top),
//     pair k dead          unsat(r, h_k)
//     x_i implied          unsat(r, a_j for the kept j ≠ i, b_i)
// Conjuncts are tried left to right, each against the ones still kept, so the
// result is a maximal set of droppable conjuncts (not necessarily the largest).
// The earlier items are assertions, not assumptions, so a query's set-up does
// not grow with the program, and what the solver learns carries over.
#include "analysis/optimize.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "analysis/smt.h"

namespace gapps {

namespace {

z3::check_result ask(z3::solver& s, const z3::expr_vector& as, OptimizeReport& r) {
  return checkCounted(s, as, r.queries, r.unknowns);
}

}  // namespace

size_t conditionNodeCount(const Program& p) {
  std::vector<char> seen(p.dag.size(), 0);
  std::vector<NodeId> stack;
  for (const Pair& pr : p.pairs) stack.push_back(pr.cond);
  for (const Product& pd : p.products) stack.push_back(pd.cond);
  size_t n = 0;
  while (!stack.empty()) {
    NodeId x = stack.back();
    stack.pop_back();
    if (seen[static_cast<size_t>(x)]) continue;
    seen[static_cast<size_t>(x)] = 1;
    const Node& nd = p.dag.node(x);
    if (nd.op == Op::Const || nd.op == Op::Input) continue;
    ++n;
    for (NodeId a : nd.args) stack.push_back(a);
  }
  return n;
}

namespace {

// -O on the program's tree, block by block, depth first. A block's context
// literal (none for the top, whose items' ¬c' are plain assertions) implies
// its parent's literal and the product's cond, and within the block the ¬c'
// of its earlier kept items are asserted under it: so assuming it puts the
// pair at hand in the context X ∧ ¬valid(earlier items) of optimize.h.
class Optimizer {
public:
  Optimizer(const Program& p, Program& q, const CheckOptions& o, OptimizeReport& r)
      : p_(p), q_(q), r_(r), enc_(ctx_, q.dag, makeInputVars(ctx_, *p.module)), s_(ctx_) {
    if (o.timeoutMs) s_.set("timeout", o.timeoutMs);
    newCond_.assign(p.pairs.size(), kNoNode);
  }

  void run() {
    Block top = block(p_.topBlock(), std::nullopt, nullptr);
    // Renumber depth first along the new tree: pairs in order, a product
    // before those in its parts (ir/program.h).
    r_.newIndex.assign(p_.pairs.size(), -1);
    q_.top = renumber(top);
    if (q_.products.empty()) q_.top.items.clear();  // every product dropped: a flat program
    for (size_t k = 0; k < p_.pairs.size(); ++k)
      if (r_.newIndex[k] < 0) r_.droppedPairs.push_back(k);
    // A pair of a dropped product keeps no conjunct to report.
    std::vector<OptimizeReport::Conjunct> kept;
    for (const OptimizeReport::Conjunct& c : r_.droppedConjuncts)
      if (r_.newIndex[c.pair] >= 0) kept.push_back(c);
    r_.droppedConjuncts = std::move(kept);
    std::stable_sort(r_.droppedConjuncts.begin(), r_.droppedConjuncts.end(),
                     [](const OptimizeReport::Conjunct& a, const OptimizeReport::Conjunct& b) { return a.pair < b.pair; });
    std::sort(r_.droppedProducts.begin(), r_.droppedProducts.end());
  }

private:
  z3::expr literal() { return ctx_.bool_const(fmt::format("o!{}", fresh_++).c_str()); }
  void assertFailed(const std::optional<z3::expr>& lit, const z3::expr& notValid) {
    s_.add(lit ? z3::implies(*lit, notValid) : notValid);
  }

  // The kept items of b (pair items by their old index, product items into
  // made_), with *dom their new domain: the disjunction of their new valids.
  Block block(const Block& b, const std::optional<z3::expr>& lit, std::optional<z3::expr>* dom) {
    Block nb;
    z3::expr_vector valids(ctx_);
    for (const Item& it : b.items) {
      std::optional<z3::expr> v = it.kind == Item::PairItem ? pair(it.index, lit) : product(it.index, lit);
      if (!v) continue;
      nb.items.push_back(it.kind == Item::PairItem ? it
                                                   : Item{Item::ProductItem, static_cast<uint32_t>(made_.size() - 1)});
      valids.push_back(*v);
      assertFailed(lit, !*v);
    }
    if (dom) *dom = z3::mk_or(valids);
    return nb;
  }

  // Pair k in its context: nothing if dead, else its new condition's term.
  std::optional<z3::expr> pair(size_t k, const std::optional<z3::expr>& lit) {
    const Pair& pr = p_.pairs[k];
    z3::expr hk = literal();
    s_.add(z3::implies(hk, enc_.boolean(pr.cond)));
    z3::expr_vector as(ctx_);
    if (lit) as.push_back(*lit);
    as.push_back(hk);
    if (ask(s_, as, r_) == z3::unsat) return std::nullopt;
    const Node& cn = q_.dag.node(pr.cond);
    std::vector<NodeId> conj = cn.op == Op::And ? cn.args : std::vector<NodeId>{pr.cond};
    std::vector<z3::expr> a, b;
    for (NodeId x : conj) {
      a.push_back(literal());
      b.push_back(literal());
      s_.add(z3::implies(a.back(), enc_.boolean(x)));
      s_.add(z3::implies(b.back(), !enc_.boolean(x)));
    }
    std::vector<char> kept(conj.size(), 1);
    for (size_t i = 0; i < conj.size(); ++i) {
      if (q_.dag.isTrue(conj[i])) continue;
      z3::expr_vector ai(ctx_);
      if (lit) ai.push_back(*lit);
      for (size_t j = 0; j < conj.size(); ++j)
        if (j != i && kept[j]) ai.push_back(a[j]);
      ai.push_back(b[i]);
      if (ask(s_, ai, r_) == z3::unsat) {
        kept[i] = 0;
        r_.droppedConjuncts.push_back({k, conj[i]});
      }
    }
    std::vector<NodeId> rest;
    for (size_t i = 0; i < conj.size(); ++i)
      if (kept[i]) rest.push_back(conj[i]);
    newCond_[k] = rest.size() == conj.size() ? pr.cond : q_.dag.mkAnd(rest);
    return enc_.boolean(newCond_[k]);
  }

  // Product k in its context: each part a block in the context X ∧
  // ¬valid(earlier items) ∧ cond, without the other parts' domains (a part's
  // domain changes outside its context, so a sibling's must not be assumed).
  // Nothing if a part has no pair left (the product never applies there),
  // else the product, appended to made_, and its new valid's term.
  std::optional<z3::expr> product(size_t k, const std::optional<z3::expr>& lit) {
    const Product& pd = p_.products[k];
    Product np{pd.cond, {}, pd.origin, pd.merges};
    z3::expr_vector valid(ctx_);
    valid.push_back(enc_.boolean(pd.cond));
    bool empty = false;
    for (const Block& part : pd.parts) {
      z3::expr e = literal();
      s_.add(z3::implies(e, lit ? *lit && enc_.boolean(pd.cond) : enc_.boolean(pd.cond)));
      std::optional<z3::expr> dom;
      np.parts.push_back(block(part, e, &dom));
      valid.push_back(*dom);
      empty = empty || np.parts.back().items.empty();
    }
    if (empty) {
      r_.droppedProducts.push_back(k);
      return std::nullopt;
    }
    made_.push_back(std::move(np));
    return z3::mk_and(valid);
  }

  Block renumber(const Block& b) {
    Block nb;
    for (const Item& it : b.items) {
      if (it.kind == Item::PairItem) {
        Pair np = p_.pairs[it.index];
        np.cond = newCond_[it.index];
        r_.newIndex[it.index] = static_cast<int>(q_.pairs.size());
        nb.items.push_back({Item::PairItem, static_cast<uint32_t>(q_.pairs.size())});
        q_.pairs.push_back(std::move(np));
        continue;
      }
      const size_t at = q_.products.size();
      q_.products.push_back({});
      Product np{made_[it.index].cond, {}, made_[it.index].origin, made_[it.index].merges};
      for (const Block& part : made_[it.index].parts) np.parts.push_back(renumber(part));
      q_.products[at] = std::move(np);
      nb.items.push_back({Item::ProductItem, static_cast<uint32_t>(at)});
    }
    return nb;
  }

  const Program& p_;
  Program& q_;
  OptimizeReport& r_;
  z3::context ctx_;
  SmtEncoder enc_;
  z3::solver s_;
  int fresh_ = 0;
  std::vector<NodeId> newCond_;  // per original pair: its new condition (kNoNode: dropped)
  std::vector<Product> made_;    // the kept products, their items by original pair and made_ index
};

}  // namespace

Program optimizeProgram(const Program& p, const CheckOptions& o, OptimizeReport* report) {
  OptimizeReport local;
  OptimizeReport& r = report ? *report : local;
  r = OptimizeReport{};
  Program q;
  q.module = p.module;
  q.dag = p.dag;  // new conditions are appended; existing node ids stay valid
  q.emptyGoals = p.emptyGoals;
  q.stringTables = p.stringTables;
  q.next = p.next;  // over the action as stored, which -O keeps for every input and state
  Optimizer(p, q, o, r).run();
  r.condNodesBefore = conditionNodeCount(p);
  r.condNodesAfter = conditionNodeCount(q);
  return q;
}

std::string formatOptimizeReport(const Program& original, const OptimizeReport& r) {
  std::vector<std::string> names = original.inputNames();
  std::string out;
  for (size_t k : r.droppedProducts)
    out += fmt::format("-O: product [*{}] dropped: a part of it has no pair left, so it never applies\n", k);
  size_t c = 0;
  for (size_t k = 0; k < r.newIndex.size(); ++k) {
    if (r.newIndex[k] < 0) out += fmt::format("-O: pair [{}] dropped: it can never be chosen\n", k);
    for (; c < r.droppedConjuncts.size() && r.droppedConjuncts[c].pair == k; ++c) {
      std::string t = original.dag.print(r.droppedConjuncts[c].node, names);
      if (t.size() > 100) t = t.substr(0, 97) + "...";
      out +=
          fmt::format("-O: pair [{}]: conjunct {} dropped: implied by the earlier pairs' failure and the rest\n", k, t);
    }
  }
  const std::string products =
      original.factored() ? fmt::format(", {} of {} products dropped", r.droppedProducts.size(), original.products.size())
                          : "";
  out += fmt::format(
      "-O: {} of {} pairs dropped{}, {} conjuncts dropped; condition operators {} -> {}; {} unknown ({} queries)\n",
      r.droppedPairs.size(), r.newIndex.size(), products, r.droppedConjuncts.size(), r.condNodesBefore,
      r.condNodesAfter, r.unknowns, r.queries);
  return out;
}

}  // namespace gapps
