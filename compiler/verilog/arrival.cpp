// Estimated arrival times for the log selector's shape: see arrival.h.
//
// The model of a DAG node: its level is the latest of its operands' plus its
// operator's depth in the unit-gate model of a log-depth circuit (every 2-input
// gate and every 2:1 mux one level; lg = ceil(log2 w), w the width that sets the
// operator's size: the result's for arithmetic, the operands' for a comparison):
//   input, constant, shl/shr (wiring), not/bitnot (absorbed by the gate that
//   reads them)                                                        0
//   and/or of n operands (a balanced tree)                   ceil(log2 n)
//   xor, bitand/bitor/bitxor, if (one mux per bit)                     1
//   = /= (XNOR per bit, an AND tree)                              lg + 1
//   - of one operand (an incrementer's prefix tree and XOR)       lg + 1
//   + -, < <= (a prefix adder: propagate/generate, lg prefix
//   levels, the sum or carry out), abs (a negation and a mux)     lg + 2
//   min/max (a comparison and a mux)                              lg + 3
//   * (an AND array, a carry-save reduction, the final adder)  3 lg + 3
// A pair's condition is its node's level; its data the latest of its fields'
// (⊥: the default, a constant, 0). A product: its valid is the balanced AND of
// its condition and its parts' any, its data the latest of its parts' out plus
// the merge, one mux per part after the first that may set one field (the
// chain of module_writer.cpp), or for a merged field its merger unit's body
// above the parts' out (its Op::Chosen leaves counted at level 0). A part's any and out are what
// selectorTiming gives for its own items, with the shape it will be emitted in.
//
// What it is for: ranking the items of one selector by when they are ready, so
// that selector.cpp can give the late ones shallower leaves. The absolute
// figures are not yosys's: abc's circuits are deeper alone (16-bit operands:
// + is 14 generic levels, < 11, min 12, abs 7, against 7, 6, 7, 6 here) and
// much shallower in a chain, where an adder's carries overlap the next one's
// (16 bits: (a + b) + c is 16 levels, where two lone adders would be 28, and
// 14 here; yosys 0.23, `synth -flatten`, `ltp -noff`). So a chain of k
// additions counts k times an adder here; what matters is that it counts more
// than one addition and less than a multiplication, and that a selector's mux
// and OR are one level each, as in the unit-gate model. Cost: O(1) a node.
#include "verilog/arrival.h"

#include <algorithm>

#include "verilog/module_writer.h"

namespace gapps::vlog {

namespace {

int ceilLog2(size_t m) {
  int k = 0;
  while ((static_cast<size_t>(1) << k) < m) ++k;
  return k;
}

// The operator's own depth (the table above).
int opLevels(const ExprDag& dag, const Node& n) {
  auto lg = [](int w) { return ceilLog2(static_cast<size_t>(std::max(w, 2))); };
  int argWidth = 1;
  for (NodeId a : n.args) argWidth = std::max(argWidth, dag.node(a).type.width);
  const int w = n.type.width;
  switch (n.op) {
    case Op::Const:
    case Op::Input:
    case Op::Chosen:  // a merger unit's leaf: its part's out, added by product()
    case Op::State:   // leaves; a program with state is not lowered yet (pipeline.cpp)
    case Op::Field:
    case Op::Shl:
    case Op::Shr:
    case Op::Not:
    case Op::BitNot: return 0;
    case Op::And:
    case Op::Or: return ceilLog2(n.args.size());
    case Op::Xor:
    case Op::BitAnd:
    case Op::BitOr:
    case Op::BitXor:
    case Op::Mux: return 1;
    case Op::Eq:
    case Op::Ne: return lg(argWidth) + 1;
    case Op::Neg: return lg(w) + 1;
    case Op::Add:
    case Op::Sub:
    case Op::Abs: return lg(w) + 2;
    case Op::Lt:
    case Op::Le: return lg(argWidth) + 2;
    case Op::Min:
    case Op::Max: return lg(w) + 3;
    case Op::Mul: return 3 * lg(w) + 3;
  }
  return 0;
}

}  // namespace

ArrivalModel::ArrivalModel(const Program& p, SelectorKind kind) : p_(p), kind_(kind) {
  // Creation order is topological (ir/expr.h): operands first.
  level_.resize(p.dag.size());
  for (size_t i = 0; i < p.dag.size(); ++i) {
    const Node& n = p.dag.node(static_cast<NodeId>(i));
    int in = 0;
    for (NodeId a : n.args) in = std::max(in, level_[static_cast<size_t>(a)]);
    level_[i] = in + opLevels(p.dag, n);
  }
}

ArrivalModel::ItemTime ArrivalModel::pair(size_t k) const {
  const Pair& pr = p_.pairs[k];
  ItemTime t;
  t.cond = node(pr.cond);
  for (NodeId a : pr.action) t.data = std::max(t.data, node(a));
  return t;
}

SelectorTiming ArrivalModel::part(const Block& b) const {
  if (auto it = parts_.find(&b); it != parts_.end()) return it->second;
  SelectorSpec s;
  annotate(b, s);
  SelectorTiming t = selectorTiming(kind_, true, s.condArrival, s.dataArrival);
  parts_.emplace(&b, t);
  return t;
}

ArrivalModel::ItemTime ArrivalModel::product(size_t q) const {
  const Product& pd = p_.products[q];
  ItemTime t;
  std::vector<int> valids;
  if (pd.cond != kNoNode && !p_.dag.isTrue(pd.cond)) valids.push_back(node(pd.cond));
  const size_t nf = p_.fields().size();
  std::vector<int> setters(nf, 0);
  for (const Block& b : pd.parts) {
    SelectorTiming pt = part(b);
    valids.push_back(pt.any);
    t.data = std::max(t.data, pt.out);
    std::vector<char> sets = fieldsSetIn(p_, b);
    for (size_t f = 0; f < nf; ++f) setters[f] += sets[f] ? 1 : 0;
  }
  t.cond = *std::max_element(valids.begin(), valids.end()) + ceilLog2(valids.size());
  // The merge: the first of k setters through k - 1 muxes (their selects, the
  // set bits, are part of the parts' out); the set bits the block above asks
  // for are an OR of k, ceil(log2 k) <= k - 1 levels.
  const int most = *std::max_element(setters.begin(), setters.end());
  const int partsOut = t.data;
  t.data += std::max(most - 1, 0);
  // A merger unit: its body's depth above its leaves (level 0 here), after
  // the parts' out.
  for (const Merge& mg : pd.merges) t.data = std::max(t.data, partsOut + node(mg.out));
  return t;
}

void ArrivalModel::annotate(const Block& b, SelectorSpec& spec) const {
  spec.condArrival.clear();
  spec.dataArrival.clear();
  for (const Item& it : b.items) {
    ItemTime t = it.kind == Item::PairItem ? pair(it.index) : product(it.index);
    spec.condArrival.push_back(t.cond);
    spec.dataArrival.push_back(t.data);
  }
}

}  // namespace gapps::vlog
