// The reference evaluator: see eval.h. Per vector O(nodes the result needs):
// the conditions up to the first true one and that pair's action.
#include "ir/eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace gapps {

Evaluator::Step Evaluator::compile(Op op, i128 k, const ValueType& type, const std::vector<uint32_t>& args,
                                   uint32_t dst, std::vector<uint32_t>& argSlots, std::vector<Slow>& slow) {
  auto arg = [&](size_t j) { return j < args.size() ? args[j] : 0u; };
  Step s{Kind::Apply, dst, arg(0), arg(1), arg(2)};
  const bool smallShift = k >= 0 && k <= 127;
  switch (op) {
    case Op::Input: s.kind = Kind::Input; s.a = static_cast<uint32_t>(k); return s;
    case Op::Add: s.kind = Kind::Add; return s;
    case Op::Sub: s.kind = Kind::Sub; return s;
    case Op::Neg: s.kind = Kind::Neg; return s;
    case Op::Mul: s.kind = Kind::Mul; return s;
    case Op::Abs: s.kind = Kind::Abs; return s;
    case Op::Min: s.kind = Kind::Min; return s;
    case Op::Max: s.kind = Kind::Max; return s;
    case Op::Shl:
    case Op::Shr:
      if (!smallShift) break;
      s.kind = op == Op::Shl ? Kind::Shl : Kind::Shr;
      s.b = static_cast<uint32_t>(k);
      return s;
    case Op::BitAnd: s.kind = Kind::BitAnd; return s;
    case Op::BitOr: s.kind = Kind::BitOr; return s;
    case Op::BitXor: s.kind = Kind::BitXor; return s;
    case Op::Eq: s.kind = Kind::Eq; return s;
    case Op::Ne: s.kind = Kind::Ne; return s;
    case Op::Lt: s.kind = Kind::Lt; return s;
    case Op::Le: s.kind = Kind::Le; return s;
    case Op::And:
    case Op::Or:
      if (args.size() == 2) {
        s.kind = op == Op::And ? Kind::And2 : Kind::Or2;
        return s;
      }
      s.kind = op == Op::And ? Kind::AndN : Kind::OrN;
      s.a = static_cast<uint32_t>(argSlots.size());
      s.b = static_cast<uint32_t>(args.size());
      argSlots.insert(argSlots.end(), args.begin(), args.end());
      return s;
    case Op::Not: s.kind = Kind::Not; return s;
    case Op::Xor: s.kind = Kind::Xor; return s;
    case Op::Mux: s.kind = Kind::Mux; return s;
    case Op::BitNot:
    case Op::Const:
    case Op::Chosen:
    case Op::State:  // compiled as an Input (the constructor gives its place in the vector)
    case Op::Field: break;  // written by runNext, never computed
  }
  s.kind = Kind::Apply;
  s.a = static_cast<uint32_t>(slow.size());
  slow.push_back(Slow{op, static_cast<uint32_t>(argSlots.size()), static_cast<uint32_t>(args.size()), k, type});
  argSlots.insert(argSlots.end(), args.begin(), args.end());
  return s;
}

// The expressions are ExprDag::apply's, case by case (bools are 0/1 both ways);
// the unit test EvalFast checks every case against it.
void Evaluator::exec(const Step* s, const Step* e, i128* V, const i128* inputs, const uint32_t* argSlots,
                     const Slow* slow, std::vector<i128>& scratch) {
  for (; s != e; ++s) {
    i128& v = V[s->dst];
    switch (s->kind) {
      case Kind::Input: v = inputs[s->a]; break;
      case Kind::Add: v = V[s->a] + V[s->b]; break;
      case Kind::Sub: v = V[s->a] - V[s->b]; break;
      case Kind::Neg: v = -V[s->a]; break;
      case Kind::Mul: v = V[s->a] * V[s->b]; break;
      case Kind::Abs: {
        const i128 x = V[s->a];
        v = x < 0 ? -x : x;
        break;
      }
      case Kind::Min: v = std::min(V[s->a], V[s->b]); break;
      case Kind::Max: v = std::max(V[s->a], V[s->b]); break;
      case Kind::Shl: v = V[s->a] * pow2(static_cast<int>(s->b)); break;
      case Kind::Shr: v = V[s->a] >> static_cast<int>(s->b); break;
      case Kind::BitAnd: v = V[s->a] & V[s->b]; break;
      case Kind::BitOr: v = V[s->a] | V[s->b]; break;
      case Kind::BitXor: v = V[s->a] ^ V[s->b]; break;
      case Kind::Eq: v = V[s->a] == V[s->b]; break;
      case Kind::Ne: v = V[s->a] != V[s->b]; break;
      case Kind::Lt: v = V[s->a] < V[s->b]; break;
      case Kind::Le: v = V[s->a] <= V[s->b]; break;
      case Kind::And2: v = (V[s->a] != 0) & (V[s->b] != 0); break;
      case Kind::Or2: v = (V[s->a] != 0) | (V[s->b] != 0); break;
      case Kind::AndN: {
        const uint32_t* a = argSlots + s->a;
        bool all = true;
        for (uint32_t j = 0; j < s->b && all; ++j) all = V[a[j]] != 0;
        v = all;
        break;
      }
      case Kind::OrN: {
        const uint32_t* a = argSlots + s->a;
        bool any = false;
        for (uint32_t j = 0; j < s->b && !any; ++j) any = V[a[j]] != 0;
        v = any;
        break;
      }
      case Kind::Not: v = !V[s->a]; break;
      case Kind::Xor: v = (V[s->a] != 0) != (V[s->b] != 0); break;
      case Kind::Mux: v = V[s->a] ? V[s->b] : V[s->c]; break;
      case Kind::Apply: {
        const Slow& w = slow[s->a];
        // No allocation: scratch has the capacity of the widest such node.
        scratch.resize(w.count);
        for (uint32_t j = 0; j < w.count; ++j) scratch[j] = V[argSlots[w.first + j]];
        v = ExprDag::apply(w.op, scratch, w.k, w.type);
        break;
      }
    }
  }
}

i128 Evaluator::applyStep(Op op, const std::vector<i128>& operands, i128 k, const ValueType& type) {
  // Slot 0 is the constant 0, as in an Evaluator; operand j in slot 1 + j;
  // the result in the slot after them.
  std::vector<i128> V(operands.size() + 2, 0);
  std::vector<uint32_t> args;
  for (size_t j = 0; j < operands.size(); ++j) {
    V[1 + j] = operands[j];
    args.push_back(static_cast<uint32_t>(1 + j));
  }
  const uint32_t dst = static_cast<uint32_t>(operands.size() + 1);
  std::vector<uint32_t> argSlots;
  std::vector<Slow> slow;
  std::vector<i128> scratch;
  // An Input node's k is its index: here, the index of the operand to read.
  Step s = compile(op, k, type, args, dst, argSlots, slow);
  exec(&s, &s + 1, V.data(), operands.data(), argSlots.data(), slow.data(), scratch);
  return V[dst];
}

Evaluator::Evaluator(const Program& p) : p_(p), slotOf_(p.dag.size(), 0), vals_(1, 0) {
  const ExprDag& dag = p.dag;
  std::vector<char> need(dag.size(), 0);
  for (const Pair& pr : p.pairs) {
    need[static_cast<size_t>(pr.cond)] = 1;
    for (NodeId a : pr.action)
      if (a != kNoNode) need[static_cast<size_t>(a)] = 1;
  }
  for (NodeId n : p.next) need[static_cast<size_t>(n)] = 1;
  for (const Product& pd : p.products) {
    need[static_cast<size_t>(pd.cond)] = 1;
    for (const Merge& m : pd.merges) {
      need[static_cast<size_t>(m.out)] = 1;
      for (NodeId x : m.value)
        if (x != kNoNode) need[static_cast<size_t>(x)] = 1;
      for (NodeId x : m.set)
        if (x != kNoNode) need[static_cast<size_t>(x)] = 1;
    }
  }
  // Operands have smaller ids, so one backward sweep marks everything needed.
  for (size_t i = dag.size(); i-- > 0;)
    if (need[i])
      for (NodeId a : dag.node(static_cast<NodeId>(i)).args) need[static_cast<size_t>(a)] = 1;
  // Slots in id order: operands before their users, so all_ is topological.
  std::vector<uint32_t> stepOf(dag.size(), ~0u);
  std::vector<uint32_t> args;
  size_t widest = 0;
  for (size_t i = 0; i < dag.size(); ++i) {
    if (!need[i]) continue;
    const Node& n = dag.node(static_cast<NodeId>(i));
    const uint32_t slot = static_cast<uint32_t>(vals_.size());
    slotOf_[i] = slot;
    vals_.push_back(n.op == Op::Const ? n.value : 0);  // a constant: the same every vector
    // A merger unit's leaf is written by the tree walk (mergedValue), a
    // field's by runNext: not computed.
    if (n.op == Op::Const || n.op == Op::Chosen) continue;
    if (n.op == Op::Field) {
      fieldLeaves_.push_back({slot, static_cast<uint32_t>(n.value)});
      continue;
    }
    args.clear();
    for (NodeId a : n.args) args.push_back(slotOf_[static_cast<size_t>(a)]);
    stepOf[i] = static_cast<uint32_t>(all_.size());
    // A state is read from the run's vector after the inputs.
    const bool state = n.op == Op::State;
    all_.push_back(compile(state ? Op::Input : n.op, state ? dag.inputCount() + n.value : n.value, n.type, args,
                           slot, argSlots_, slow_));
    widest = std::max(widest, n.args.size());
  }
  operands_.reserve(widest);

  const auto& fields = p.fields();
  const size_t nf = fields.size();
  for (size_t f = 0; f < nf; ++f) {
    const TypeSpec& t = fields[f].type;
    FieldOut o{t.kind, t.width, t.isSigned, t.kind == VType::Str ? 0 : fields[f].dflt, {}};
    if (t.kind == VType::Str) {  // stringIndex is a scan of string compares: once per string here, not per vector
      o.strIndex.resize(dag.stringCount());
      for (size_t s = 0; s < dag.stringCount(); ++s) o.strIndex[s] = p.stringIndex(f, dag.stringOf(static_cast<i128>(s)));
    }
    fieldOut_.push_back(std::move(o));
  }
  for (const Product& pd : p.products) productSlot_.push_back(slotOf_[static_cast<size_t>(pd.cond)]);
  leaves_ = p.inputs().size() + p.states().size();
  if (!p.next.empty()) {
    // The next-state cones, whole, in id (topological) order.
    std::vector<char> inNext(dag.size(), 0);
    for (NodeId n : p.next) inNext[static_cast<size_t>(n)] = 1;
    for (size_t i = dag.size(); i-- > 0;)
      if (inNext[i])
        for (NodeId a : dag.node(static_cast<NodeId>(i)).args) inNext[static_cast<size_t>(a)] = 1;
    for (size_t i = 0; i < dag.size(); ++i)
      if (inNext[i] && stepOf[i] != ~0u) nextSteps_.push_back(all_[stepOf[i]]);
    for (NodeId n : p.next) nextSlot_.push_back(slotOf_[static_cast<size_t>(n)]);
  }
  // A factored program is chosen on its tree (runTree): its parts each on its
  // own, which the pair-by-pair segments below do not model (they assume
  // every earlier condition computed). It gets a cone per condition and
  // action instead, run on demand with a stamp per slot (cones).
  if (p.factored()) {
    lazy_ = false;
    buildCones(stepOf);
    buildMerges(stepOf);
  }
  for (const Pair& pr : p.pairs) {
    condSlot_.push_back(slotOf_[static_cast<size_t>(pr.cond)]);
    for (size_t f = 0; f < nf; ++f)
      actSlot_.push_back(pr.action[f] == kNoNode ? ~0u : slotOf_[static_cast<size_t>(pr.action[f])]);
  }

  // The pair-by-pair segments (see eval.h). inCond: computed by the conditions
  // so far; seen: gathered for this pair's action (stamped with k + 1).
  std::vector<char> inCond(dag.size(), 0);
  std::vector<uint32_t> seen(dag.size(), 0);
  std::vector<NodeId> stack, got;
  const size_t limit = kLazyLimit * all_.size() + 1024;
  // The steps of the nodes reachable from `roots` that `skip` rejects, appended in id order.
  auto gather = [&](const std::vector<NodeId>& roots, auto skip, auto mark) {
    got.clear();
    for (NodeId r : roots)
      if (!skip(r)) {
        mark(r);
        stack.push_back(r);
      }
    while (!stack.empty()) {
      NodeId x = stack.back();
      stack.pop_back();
      got.push_back(x);
      for (NodeId a : dag.node(x).args)
        if (!skip(a)) {
          mark(a);
          stack.push_back(a);
        }
    }
    std::sort(got.begin(), got.end());
    for (NodeId x : got)
      if (stepOf[static_cast<size_t>(x)] != ~0u) lazySteps_.push_back(all_[stepOf[static_cast<size_t>(x)]]);
  };
  std::vector<NodeId> roots;
  for (size_t k = 0; k < p.pairs.size() && lazy_; ++k) {
    const Pair& pr = p.pairs[k];
    roots.assign(1, pr.cond);
    gather(
        roots, [&](NodeId x) { return inCond[static_cast<size_t>(x)] != 0; },
        [&](NodeId x) { inCond[static_cast<size_t>(x)] = 1; });
    condEnd_.push_back(static_cast<uint32_t>(lazySteps_.size()));
    roots.clear();
    for (NodeId a : pr.action)
      if (a != kNoNode) roots.push_back(a);
    const uint32_t stamp = static_cast<uint32_t>(k + 1);
    actBegin_.push_back(static_cast<uint32_t>(lazySteps_.size()));
    gather(
        roots,
        [&](NodeId x) { return inCond[static_cast<size_t>(x)] != 0 || seen[static_cast<size_t>(x)] == stamp; },
        [&](NodeId x) { seen[static_cast<size_t>(x)] = stamp; });
    actEnd_.push_back(static_cast<uint32_t>(lazySteps_.size()));
    if (lazySteps_.size() > limit) lazy_ = false;
  }
  if (!lazy_) {
    lazySteps_ = {};
    condEnd_ = actBegin_ = actEnd_ = {};
  }
}

void Evaluator::store(int chosen, EvalResult& r) const {
  const size_t nf = fieldOut_.size();
  r.fields.resize(nf);
  r.pair = chosen;
  r.error = chosen < 0;
  r.chosen.clear();
  if (chosen >= 0) r.chosen.push_back(static_cast<uint32_t>(chosen));
  const uint32_t* act = chosen < 0 ? nullptr : actSlot_.data() + static_cast<size_t>(chosen) * nf;
  for (size_t f = 0; f < nf; ++f) {
    const FieldOut& o = fieldOut_[f];
    if (!act || act[f] == ~0u) {
      r.fields[f] = o.dflt;
      continue;
    }
    r.fields[f] = stored(f, vals_[act[f]]);
  }
}

i128 Evaluator::stored(size_t f, i128 v) const {
  const FieldOut& o = fieldOut_[f];
  if (o.kind == VType::Int) return wrapTo(v, o.width, o.isSigned);
  if (o.kind == VType::Str)
    return v >= 0 && static_cast<size_t>(v) < o.strIndex.size() ? o.strIndex[static_cast<size_t>(v)]
                                                                 : p_.stringIndex(f, p_.dag.stringOf(v));
  return v;
}

void Evaluator::buildCones(const std::vector<uint32_t>& stepOf) {
  const ExprDag& dag = p_.dag;
  const size_t limit = kLazyLimit * all_.size() + 1024;
  std::vector<uint32_t> seen(dag.size(), 0);
  uint32_t stamp = 0;
  std::vector<NodeId> stack, got;
  // The steps of the nodes reachable from `roots`, in id (topological) order.
  auto cone = [&](std::initializer_list<NodeId> roots, const std::vector<NodeId>& more) {
    ++stamp;
    got.clear();
    auto push = [&](NodeId x) {
      if (x == kNoNode || seen[static_cast<size_t>(x)] == stamp) return;
      seen[static_cast<size_t>(x)] = stamp;
      stack.push_back(x);
    };
    for (NodeId x : roots) push(x);
    for (NodeId x : more) push(x);
    while (!stack.empty()) {
      NodeId x = stack.back();
      stack.pop_back();
      got.push_back(x);
      for (NodeId a : dag.node(x).args) push(a);
    }
    std::sort(got.begin(), got.end());
    const uint32_t begin = static_cast<uint32_t>(coneSteps_.size());
    for (NodeId x : got)
      if (stepOf[static_cast<size_t>(x)] != ~0u) coneSteps_.push_back(stepOf[static_cast<size_t>(x)]);
    return std::make_pair(begin, static_cast<uint32_t>(coneSteps_.size()));
  };
  for (const Pair& pr : p_.pairs) {
    condCone_.push_back(cone({pr.cond}, {}));
    actCone_.push_back(cone({}, pr.action));
  }
  for (const Product& pd : p_.products) {
    productCone_.push_back(cone({pd.cond}, {}));
    std::vector<uint64_t> parts;
    for (const Block& b : pd.parts) parts.push_back(flatCount(p_, b));
    partFlat_.push_back(std::move(parts));
  }
  if (coneSteps_.size() > limit) {  // cones that share most of their nodes: compute all_ instead
    coneSteps_ = {};
    condCone_ = actCone_ = productCone_ = {};
    return;
  }
  coned_ = true;
  computed_.assign(vals_.size(), 0);
}

void Evaluator::buildMerges(const std::vector<uint32_t>& stepOf) {
  const ExprDag& dag = p_.dag;
  // Pairs are numbered depth first along the tree: a product's are a range.
  productPairs_.assign(p_.products.size(), {0, 0});
  auto range = [&](auto& self, const Block& b) -> std::pair<uint32_t, uint32_t> {
    uint32_t lo = UINT32_MAX, hi = 0;
    for (const Item& it : b.items) {
      std::pair<uint32_t, uint32_t> r{it.index, it.index + 1};
      if (it.kind == Item::ProductItem) {
        r = {UINT32_MAX, 0};
        for (const Block& part : p_.products[it.index].parts) {
          auto q = self(self, part);
          r = {std::min(r.first, q.first), std::max(r.second, q.second)};
        }
        productPairs_[it.index] = r;
      }
      lo = std::min(lo, r.first);
      hi = std::max(hi, r.second);
    }
    return {lo, hi};
  };
  range(range, p_.top);
  std::vector<NodeId> stack, got;
  std::vector<uint32_t> seen(dag.size(), 0);  // stamped per merge: O(cone) each, not O(DAG)
  uint32_t stamp = 0;
  for (const Product& pd : p_.products) {
    std::vector<MergeSteps> ms;
    for (const Merge& m : pd.merges) {
      hasMerges_ = true;
      // The whole cone of the merged value (but its leaves), so that it is
      // right whatever the cones computed before it. O(cone) a vector.
      got.clear();
      stack.assign(1, m.out);
      ++stamp;
      while (!stack.empty()) {
        NodeId x = stack.back();
        stack.pop_back();
        if (seen[static_cast<size_t>(x)] == stamp) continue;
        seen[static_cast<size_t>(x)] = stamp;
        got.push_back(x);
        for (NodeId a : dag.node(x).args) stack.push_back(a);
      }
      std::sort(got.begin(), got.end());
      MergeSteps st;
      st.begin = static_cast<uint32_t>(mergeSteps_.size());
      for (NodeId x : got)
        if (stepOf[static_cast<size_t>(x)] != ~0u) mergeSteps_.push_back(all_[stepOf[static_cast<size_t>(x)]]);
      st.end = static_cast<uint32_t>(mergeSteps_.size());
      ms.push_back(st);
    }
    productMerges_.push_back(std::move(ms));
  }
}

// The item of b the tree chose (its pairs hold a chosen pair), nullptr if none.
// O(items x chosen pairs).
const Item* Evaluator::chosenItem(const Block& b, const EvalResult& r) const {
  for (const Item& k : b.items) {
    const std::pair<uint32_t, uint32_t> rg =
        k.kind == Item::PairItem ? std::make_pair(k.index, k.index + 1) : productPairs_[k.index];
    for (uint32_t c : r.chosen)
      if (c >= rg.first && c < rg.second) return &k;
  }
  return nullptr;
}

// Field f of item `it` as the tree chose it (r.chosen): its exact value (the
// field's default where the chosen pair leaves it ⊥) and *set, whether that
// pair sets it. A product's is its merger unit's, else its first part's that sets it.
i128 Evaluator::mergedValue(const Item& it, size_t f, const EvalResult& r, bool* set,
                            const std::vector<i128>& inputs) {
  const i128 dflt = p_.fields()[f].type.kind == VType::Str ? 0 : p_.fields()[f].dflt;
  if (it.kind == Item::PairItem) {
    const NodeId a = p_.pairs[it.index].action[f];
    *set = a != kNoNode;
    return a == kNoNode ? dflt : vals_[slotOf_[static_cast<size_t>(a)]];
  }
  const Product& pd = p_.products[it.index];
  const Merge* mg = pd.mergeOf(f);
  i128 first = dflt;
  bool any = false;
  for (size_t m = 0; m < pd.parts.size(); ++m) {
    const Item* chosen = chosenItem(pd.parts[m], r);
    bool sm = false;
    const i128 v = chosen ? mergedValue(*chosen, f, r, &sm, inputs) : dflt;
    if (mg && mg->value[m] != kNoNode) {
      vals_[slotOf_[static_cast<size_t>(mg->value[m])]] = v;
      if (!p_.dag.isConst(mg->set[m])) vals_[slotOf_[static_cast<size_t>(mg->set[m])]] = sm;
    }
    if (sm && !any) first = v;
    any = any || sm;
  }
  *set = any;
  if (!mg) return first;
  const MergeSteps& st = productMerges_[it.index][static_cast<size_t>(mg - pd.merges.data())];
  exec(mergeSteps_.data() + st.begin, mergeSteps_.data() + st.end, vals_.data(), inputs.data(), argSlots_.data(),
       slow_.data(), operands_);
  return vals_[slotOf_[static_cast<size_t>(mg->out)]];
}

void Evaluator::runCone(std::pair<uint32_t, uint32_t> c, const std::vector<i128>& inputs) {
  if (!coned_) return;  // all_ computed already
  for (uint32_t i = c.first; i < c.second; ++i) {
    const Step& st = all_[coneSteps_[i]];
    if (computed_[st.dst] == epoch_) continue;
    computed_[st.dst] = epoch_;
    exec(&st, &st + 1, vals_.data(), inputs.data(), argSlots_.data(), slow_.data(), operands_);
  }
}

bool Evaluator::chooseBlock(const Block& b, EvalResult& r, uint64_t* flat, bool* overflow,
                            const std::vector<i128>& inputs) {
  uint64_t before = 0;  // flat pairs of the items before the chosen one
  for (const Item& it : b.items) {
    if (it.kind == Item::PairItem) {
      if (coned_) runCone(condCone_[it.index], inputs);
      if (vals_[condSlot_[it.index]]) {
        r.chosen.push_back(it.index);
        *flat = before;
        return true;
      }
    } else if ((coned_ ? runCone(productCone_[it.index], inputs) : void()), vals_[productSlot_[it.index]]) {
      // The first true pair of a product is each part's first true pair
      // (LANGUAGE.md, "Independent conjunctions"); its flat index is theirs
      // in mixed radix, the first part outermost.
      const size_t mark = r.chosen.size();
      uint64_t idx = 0;
      bool all = true;
      const auto& parts = p_.products[it.index].parts;
      for (size_t m = 0; m < parts.size(); ++m) {
        uint64_t k = 0;
        if (!chooseBlock(parts[m], r, &k, overflow, inputs)) {
          all = false;
          break;
        }
        const unsigned __int128 w = static_cast<unsigned __int128>(idx) * partFlat_[it.index][m] + k;
        if (w >= (uint64_t{1} << 63)) *overflow = true;
        idx = static_cast<uint64_t>(w);
      }
      if (all) {
        const unsigned __int128 w = static_cast<unsigned __int128>(before) + idx;
        if (w >= (uint64_t{1} << 63)) *overflow = true;
        *flat = static_cast<uint64_t>(w);
        return true;
      }
      r.chosen.resize(mark);
    }
    uint64_t n = 1;
    if (it.kind == Item::ProductItem) {
      unsigned __int128 w = 1;
      for (uint64_t f : partFlat_[it.index]) w = std::min<unsigned __int128>(w * f, UINT64_MAX);
      n = static_cast<uint64_t>(w);
    }
    if (n >= (uint64_t{1} << 63) - before) *overflow = true;
    before += n;
  }
  return false;
}

void Evaluator::runTree(const std::vector<i128>& inputs, EvalResult& r, bool all) {
  if (all || !coned_) execAll(inputs, all_);
  const bool lazy = coned_ && !all;
  if (lazy && ++epoch_ == 0) {  // the stamps wrapped: start again
    std::fill(computed_.begin(), computed_.end(), 0);
    epoch_ = 1;
  }
  const size_t nf = fieldOut_.size();
  r.fields.resize(nf);
  r.chosen.clear();
  uint64_t flat = 0;
  bool overflow = false;
  const bool saved = coned_;
  coned_ = lazy;  // with all_ computed, choose without the cones
  r.error = !chooseBlock(p_.top, r, &flat, &overflow, inputs);
  if (lazy)
    for (uint32_t k : r.chosen) runCone(actCone_[k], inputs);
  coned_ = saved;
  r.pair = r.error ? -1 : overflow ? -2 : static_cast<int64_t>(flat);
  if (hasMerges_ && !r.error) {
    // Through the tree: a merger unit needs its parts' values, not only the first.
    const Item* item = chosenItem(p_.top, r);
    for (size_t f = 0; f < nf; ++f) {
      bool set = false;
      const i128 v = mergedValue(*item, f, r, &set, inputs);
      r.fields[f] = set ? stored(f, v) : fieldOut_[f].dflt;
    }
    return;
  }
  // Field by field: the first chosen pair (in part order) that sets it.
  for (size_t f = 0; f < nf; ++f) {
    const FieldOut& o = fieldOut_[f];
    uint32_t slot = ~0u;
    for (uint32_t k : r.chosen)
      if ((slot = actSlot_[static_cast<size_t>(k) * nf + f]) != ~0u) break;
    if (slot == ~0u) {
      r.fields[f] = o.dflt;
      continue;
    }
    r.fields[f] = stored(f, vals_[slot]);
  }
}

void Evaluator::run(const std::vector<i128>& inputs, EvalResult& r) {
  if (inputs.size() < leaves_)
    throw std::logic_error(fmt::format("Evaluator: a vector of {} values, the program has {} inputs and states",
                                       inputs.size(), leaves_));
  runAction(inputs, r);
  if (!nextSlot_.empty()) runNext(inputs, r);
}

void Evaluator::runNext(const std::vector<i128>& inputs, EvalResult& r) {
  for (const auto& [slot, f] : fieldLeaves_) vals_[slot] = r.fields[f];
  exec(nextSteps_.data(), nextSteps_.data() + nextSteps_.size(), vals_.data(), inputs.data(), argSlots_.data(),
       slow_.data(), operands_);
  const auto& states = p_.states();
  r.next.resize(states.size());
  for (size_t s = 0; s < states.size(); ++s) {
    const TypeSpec& t = states[s].type;
    const i128 v = vals_[nextSlot_[s]];
    r.next[s] = t.kind == VType::Bool ? (v != 0) : wrapTo(v, t.width, t.isSigned);
  }
}

std::vector<i128> Evaluator::initialState() const {
  std::vector<i128> s;
  for (const StateDecl& d : p_.states()) s.push_back(d.init);
  return s;
}

void Evaluator::step(const std::vector<i128>& inputs, std::vector<i128>& state, EvalResult& r) {
  std::vector<i128> leaves(inputs);
  leaves.insert(leaves.end(), state.begin(), state.end());
  run(leaves, r);
  state = r.next;
}

std::string Evaluator::formatState(size_t s, i128 v) const {
  return p_.states()[s].type.kind == VType::Bool ? (v ? "true" : "false") : toString(v);
}

void Evaluator::runAction(const std::vector<i128>& inputs, EvalResult& r) {
  if (p_.factored()) {
    runTree(inputs, r, false);
    return;
  }
  if (!lazy_) {
    execAll(inputs, all_);
    int chosen = -1;
    for (size_t k = 0; k < condSlot_.size() && chosen < 0; ++k)
      if (vals_[condSlot_[k]]) chosen = static_cast<int>(k);
    store(chosen, r);
    return;
  }
  i128* V = vals_.data();
  const Step* steps = lazySteps_.data();
  uint32_t begin = 0;
  for (size_t k = 0; k < condSlot_.size(); ++k) {
    exec(steps + begin, steps + condEnd_[k], V, inputs.data(), argSlots_.data(), slow_.data(), operands_);
    if (V[condSlot_[k]]) {
      exec(steps + actBegin_[k], steps + actEnd_[k], V, inputs.data(), argSlots_.data(), slow_.data(), operands_);
      store(static_cast<int>(k), r);
      return;
    }
    begin = actEnd_[k];
  }
  store(-1, r);
}

EvalResult Evaluator::run(const std::vector<i128>& inputs) {
  EvalResult r;
  run(inputs, r);
  return r;
}

EvalResult Evaluator::runAll(const std::vector<i128>& inputs) {
  EvalResult r;
  if (p_.factored()) {
    runTree(inputs, r, true);
  } else {
    execAll(inputs, all_);
    int chosen = -1;
    for (size_t k = 0; k < condSlot_.size() && chosen < 0; ++k)
      if (vals_[condSlot_[k]]) chosen = static_cast<int>(k);
    store(chosen, r);
  }
  if (!nextSlot_.empty()) runNext(inputs, r);
  return r;
}

std::string Evaluator::format(size_t field, i128 v) const {
  const FieldDecl& f = p_.fields()[field];
  switch (f.type.kind) {
    case VType::Bool: return v ? "true" : "false";
    case VType::Int: return toString(v);
    case VType::Str: {
      std::string s = "\"";
      for (char c : p_.stringTables[field][static_cast<size_t>(v)]) {
        if (c == '"' || c == '\\') s += '\\';
        s += c;
      }
      return s + "\"";
    }
  }
  return "?";
}

namespace {

// A value of type `type` for the input or state `name` (`what`).
std::string parseValue(const char* what, const std::string& name, const TypeSpec& type, const std::string& text,
                       i128* out) {
  if (type.kind == VType::Bool) {
    if (text == "true" || text == "1") *out = 1;
    else if (text == "false" || text == "0") *out = 0;
    else return fmt::format("{} '{}' is a bool: give true or false, not '{}'", what, name, text);
    return "";
  }
  std::optional<i128> v;
  if (text.size() > 2 && text[0] == '#' && (text[1] == 'x' || text[1] == 'b')) {
    int base = text[1] == 'x' ? 16 : 2;
    i128 acc = 0;
    bool ok = true;
    for (size_t i = 2; i < text.size() && ok; ++i) {
      char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
      int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : 99;
      ok = d < base && acc < pow2(100);
      acc = acc * base + d;
    }
    if (ok) v = acc;
  } else {
    v = parseDecimal(text);
  }
  if (!v) return fmt::format("{} '{}': '{}' is not an integer", what, name, text);
  ValueType t = type.valueType();
  if (*v < t.lo || *v > t.hi)
    return fmt::format("{} '{}' of type {}: {} is out of range [{}, {}]", what, name, type.str(), text, toString(t.lo),
                       toString(t.hi));
  *out = *v;
  return "";
}

}  // namespace

std::string parseInputValue(const InputDecl& in, const std::string& text, i128* out) {
  return parseValue("input", in.name, in.type, text, out);
}

std::string parseStateValue(const StateDecl& s, const std::string& text, i128* out) {
  return parseValue("state", s.name, s.type, text, out);
}

}  // namespace gapps
