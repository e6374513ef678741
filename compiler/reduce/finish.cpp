// The reduction's final lowering (finish.h): every pair of the top goal
// resolved under its bindings, its condition and actions lowered to the
// expression DAG, false pairs dropped, then the string tables of the fields.
#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "reduce/finish.h"

namespace gapps::reduction {

std::string termGrowthMessage(const std::string& where) {
  return fmt::format("a term grows past {} levels of nesting or {} nodes in {} (a rule that wraps its "
                     "variables, or uses one twice, at each step without end?)",
                     kMaxTermDepth, kMaxTermSize, where);
}

const Term* instantiateMerge(TermArena& terms, const MergeDef& d, const Term* a, const Term* b) {
  int base = terms.freshVars(d.nvars);
  Env e = terms.bind(terms.bind(nullptr, base, a), base + 1, b);
  return terms.instantiateResolved(d.body, base, e);
}

Finisher::Finisher(const Module& mod, Program& prog, RexLowering& lower, TermArena& terms, DiagEngine& diags,
                   const GoalTexts& texts)
    : mod_(mod), prog_(prog), lower_(lower), terms_(terms), diags_(diags), texts_(texts) {
  for (const FieldDecl& f : mod_.fields) fieldTypes_.push_back(f.type.valueType());
}

void Finisher::growthError(Loc at, const char* what) {
  if (terms_.takeOverflowReport()) diags_.error(at, termGrowthMessage(what));
  throw LimitError{};
}

const Term* Finisher::mergeBody(const MergeDef& d, const Term* a, const Term* b) {
  const Term* r = instantiateMerge(terms_, d, a, b);
  checkGrowth(d.loc, "a merge");
  return r;
}

NodeId Finisher::lowerCond(const CondNode* c, Env env, bool real) {
  if (c->ground) {
    NodeId& slot = c->lowered[real ? 1 : 0];
    if (slot == CondNode::kUnlowered) slot = lowerCondUncached(c, env, real);
    return slot;
  }
  return lowerCondUncached(c, env, real);
}

bool Finisher::collectAnd(const CondNode* c, Env env, bool real, NodeId* stop) {
  const bool r = real || c->product;
  return pushOperand(c->a, env, r, stop) && pushOperand(c->b, env, r, stop);
}

bool Finisher::pushOperand(const CondNode* k, Env env, bool real, NodeId* stop) {
  if (k->kind == CondNode::And && !(k->ground && k->lowered[real ? 1 : 0] != CondNode::kUnlowered))
    return collectAnd(k, env, real, stop);
  NodeId n = lowerCond(k, env, real);
  if (n == kNoNode || prog_.dag.isFalse(n)) {
    *stop = n;
    return false;
  }
  opsStack_.push_back(n);
  return true;
}

// The conjunction of the operands on opsStack_ above `at`, popped; `stop` if
// collecting them stopped. One vector of the exact size per condition rather
// than one grown operand by operand.
NodeId Finisher::popAnd(size_t at, bool ok, NodeId stop) {
  std::vector<NodeId> ops(opsStack_.begin() + static_cast<ptrdiff_t>(at), opsStack_.end());
  opsStack_.resize(at);
  if (!ok) return stop;
  return prog_.dag.mkAnd(std::move(ops));
}

NodeId Finisher::lowerCondUncached(const CondNode* c, Env env, bool real) {
  ExprDag& dag = prog_.dag;
  switch (c->kind) {
    case CondNode::True: return dag.trueNode();
    case CondNode::Leaf: return lowerTerm(c->term, env, true);
    case CondNode::And: {
      // The operands of the whole and-tree, then one mkAnd: a condition of k
      // conjuncts costs O(k). (An mkAnd per And node re-flattens its right
      // operand, up to kFlatten operands, at every level: O(k x kFlatten) time
      // and as many DAG nodes per pair, which dominated deep reductions.)
      // The operands go on opsStack_ above `at` (a nested lowering, of a
      // guard's alternatives, works above them and pops its own).
      const size_t at = opsStack_.size();
      NodeId stop = kNoNode;
      const bool ok = collectAnd(c, env, real, &stop);
      return popAnd(at, ok, stop);
    }
    case CondNode::Guard: {
      if (!real) return dag.trueNode();
      std::vector<NodeId> d;
      for (size_t i = 0; i < c->ndom; ++i) {
        const CondNode* x = c->dom[i];
        NodeId n = lowerCond(x, env, true);
        if (n == kNoNode) return kNoNode;
        d.push_back(n);
      }
      return dag.mkNot(dag.mkOr(std::move(d)));
    }
    case CondNode::Any: {
      std::vector<NodeId> d;
      for (size_t i = 0; i < c->ndom; ++i) {
        NodeId n = lowerCond(c->dom[i], env, true);
        if (n == kNoNode) return kNoNode;
        d.push_back(n);
      }
      return dag.mkOr(std::move(d));
    }
  }
  return kNoNode;
}

NodeId Finisher::lowerTerm(const Term* t, Env env, bool isBool) {
  const Term* r = terms_.resolve(t, env);
  checkGrowth(t->loc, "a Rex expression");
  if (!r->ground) {
    const Term* v = firstVar(r, nullptr);
    diags_.error(v ? v->loc : t->loc,
                 fmt::format("compile-time variable '{}' is never bound in the derivation of this pair",
                             v && v->name ? *v->name : "?"),
                 r == v ? std::vector<std::pair<Loc, std::string>>{}
                        : std::vector<std::pair<Loc, std::string>>{{t->loc, fmt::format("in '{}'", texts_.shortText(r))}});
    return kNoNode;
  }
  return isBool ? lower_.lowerBool(r) : lower_.lower(r);
}

namespace {

const char* kindText(VType k) { return k == VType::Bool ? "bool" : k == VType::Str ? "a string" : "an integer"; }

}  // namespace

void Finisher::warnStore(const Term* r, const ValueType& vt, const char* value, const char* into,
                         const std::string& name, const TypeSpec& type) {
  diags_.report({Severity::Warning, r->loc,
                 fmt::format("{} '{}' in [{}, {}] does not fit {} '{}' of type {}: it is stored modulo 2^{}", value,
                             texts_.shortText(r), toString(vt.lo), toString(vt.hi), into, name, type.str(),
                             type.width),
                 {}, fmt::format("a value that does not fit its {}", into), true, vt.lo, vt.hi});
}

NodeId Finisher::lowerAction(const Term* t, Env env, size_t field) {
  const FieldDecl& f = mod_.fields[field];
  const Term* r = terms_.resolve(t, env);
  // A bool field takes the literals 0 and 1 too; any other value must have the
  // field's type, which is checked here for a message that names the field.
  const bool literal01 = r->kind == TermKind::Int && (r->ival == 0 || r->ival == 1);
  NodeId n = lowerTerm(t, env, f.type.kind == VType::Bool && literal01);
  if (n == kNoNode) return n;
  const ValueType& vt = prog_.dag.node(n).type;
  if (vt.kind != f.type.kind) {
    diags_.error(r->loc, fmt::format("field '{}' of type {} takes {}, but '{}' is {}", f.name, f.type.str(),
                                     kindText(f.type.kind), texts_.shortText(r), kindText(vt.kind)));
    return kNoNode;
  }
  if (vt.kind == VType::Int) {
    const ValueType& ft = fieldTypes_[field];
    // The message is a function of (r, field): a term shared by many pairs
    // (a memoized goal's action, a cross product's copies) is formatted once,
    // not once per pair only for the engine to drop the duplicate.
    if ((vt.lo < ft.lo || vt.hi > ft.hi) && fitWarned_.insert({r, field}).second)
      warnStore(r, vt, "the value", "field", f.name, f.type);
  }
  return n;
}

// The text of a pair's goal and its head (Origin::head). Pairs of a memoized
// goal share its (ground, resolved once) goal term, so both are made once per
// goal term, not once per pair.
const std::pair<std::string, std::string>& Finisher::originText(const Term* goal) {
  auto it = originText_.find(goal);
  if (it == originText_.end()) it = originText_.emplace(goal, std::make_pair(texts_.goalText(goal), texts_.goalHead(goal))).first;
  return it->second;
}

void Finisher::finish(const Seq& top) {
  WrapStack wraps;
  block_ = &prog_.top;
  if (top) finishSeq(*top, wraps);
  if (prog_.products.empty()) prog_.top.items.clear();  // a flat program: the pairs in order
  buildStringTables();
  finishStates();
}

void Finisher::finishSeq(const SeqNode& s, WrapStack& wraps) {
  switch (s.kind) {
    case SeqNode::Leaf:
      for (const RawPair* p = s.leafPairs(); p != s.leafPairs() + s.size; ++p) {
        if (isProduct(*p))
          finishProduct(*p, lowerUnder(wraps, *p));
        else
          finishPair(*p, lowerUnder(wraps, *p));
      }
      return;
    case SeqNode::Cat:
      for (const Seq& k : s.kids) finishSeq(*k, wraps);
      return;
    case SeqNode::Wrap:
      wraps.push(s.cond);
      finishSeq(*s.kids[0], wraps);
      wraps.pop();
      return;
  }
}

NodeId Finisher::lowerUnder(WrapStack& w, const RawPair& p) {
  const bool own = p.cond->kind != CondNode::True;  // conds_.conj(wk, true) is wk
  if (w.conds.empty()) return lowerCond(p.cond, p.env, false);
  if (w.conds.size() == 1 && !own) return lowerCond(w.conds[0], p.env, false);
  const size_t at = opsStack_.size();
  opsStack_.insert(opsStack_.end(), w.lowered.begin(), w.lowered.end());
  NodeId stop = kNoNode;
  bool ok = true;
  for (size_t i = w.lowered.size(); ok && i < w.conds.size(); ++i) {
    const CondNode* c = w.conds[i];
    ok = pushOperand(c, p.env, false, &stop);
    // A ground leaf lowers to one operand, the same for every pair.
    if (ok && i == w.lowered.size() && c->kind == CondNode::Leaf && c->ground) w.lowered.push_back(opsStack_.back());
  }
  if (ok && own) ok = pushOperand(p.cond, p.env, false, &stop);
  return popAnd(at, ok, stop);
}

void Finisher::finishPair(const RawPair& p, NodeId c) {
  Pair out;
  out.cond = c;
  out.action.reserve(mod_.fields.size());
  bool ok = c != kNoNode;
  for (size_t i = 0; i < mod_.fields.size(); ++i) {
    NodeId a = p.act[i] ? lowerAction(p.act[i], p.env, i) : kNoNode;
    ok = ok && (!p.act[i] || a != kNoNode);
    out.action.push_back(a);
  }
  if (!ok || prog_.dag.isFalse(c)) return;
  out.origin = originOf(p);
  block_->items.push_back({Item::PairItem, static_cast<uint32_t>(prog_.pairs.size())});
  prog_.pairs.push_back(std::move(out));
}

Origin Finisher::originOf(const RawPair& p) {
  const OriginRec* o = p.origin;
  if (!o->goal) return {"top-goal", o->ruleLoc, o->formLoc, "top"};
  const auto& [text, head] = originText(terms_.resolve(o->goal, p.env));
  return {text, o->ruleLoc, o->formLoc, head};
}

void Finisher::finishProduct(const RawPair& it, NodeId c) {
  if (c == kNoNode || prog_.dag.isFalse(c)) return;
  const size_t pairsAt = prog_.pairs.size();
  const size_t productsAt = prog_.products.size();
  prog_.products.emplace_back();  // its place, before the products in its parts
  Product pd;
  pd.cond = c;
  pd.origin = originOf(it);
  const OriginRec* o = it.origin;
  Block* outer = block_;
  bool ok = true;
  for (const Seq& s : o->product->parts) {
    Block b;
    block_ = &b;
    WrapStack wraps;  // a part is a program of its own: no condition above its pairs
    finishSeq(*s, wraps);
    block_ = outer;
    if (b.items.empty()) {  // every pair of a part false: the product has none
      ok = false;
      break;
    }
    pd.parts.push_back(std::move(b));
  }
  if (!ok) {
    prog_.pairs.resize(pairsAt);
    prog_.products.resize(productsAt);
    return;
  }
  if (!buildMerges(pd, o->product->flatOrigin)) {
    prog_.pairs.resize(pairsAt);
    prog_.products.resize(productsAt);
    return;
  }
  prog_.products[productsAt] = std::move(pd);
  block_->items.push_back({Item::ProductItem, static_cast<uint32_t>(productsAt)});
}

// A merger unit for each int or bool field with a `defmerge` that two or more
// parts may set (independent() admitted it: its mergeability is the constant
// true, or every value is one expression). Its operands are Op::Chosen leaves
// of one type, the range of the values any setter can give it; the body is
// the defmerge's, lowered once per setter after the first. Cost: O(parts x
// body) nodes per merged field, where the cross product has a body per pair.
bool Finisher::buildMerges(Product& pd, const OriginRec* orig) {
  ExprDag& dag = prog_.dag;
  std::vector<std::vector<char>> sets;  // per part, the fields it may set: once, not per field
  for (size_t f = 0; f < mod_.fields.size(); ++f) {
    const MergeDef& mf = mod_.merge[f];
    if (!mf.body || mod_.fields[f].type.kind == VType::Str) continue;
    if (sets.empty())
      for (const Block& part : pd.parts) sets.push_back(fieldsSetIn(prog_, part));
    std::vector<size_t> setters;
    for (size_t m = 0; m < pd.parts.size(); ++m)
      if (sets[m][f]) setters.push_back(m);
    // A merge whose node make() refused (a range past 64 bits): reported at the `and`.
    auto refused = [&](const std::string& err) {
      diags_.error(orig->formLoc, fmt::format("in the merge of field '{}': {}", mod_.fields[f].name, err),
                   {{mf.loc, "the field's defmerge"}});
      return false;
    };
    if (setters.size() < 2) continue;
    const bool isBool = mod_.fields[f].type.kind == VType::Bool;
    ValueType t = ValueType::boolean();
    if (!isBool) {
      i128 lo = mod_.fields[f].dflt, hi = lo;
      for (size_t m : setters) {
        const ValueType r = exactRange(prog_, pd.parts[m], f);
        lo = std::min(lo, r.lo);
        hi = std::max(hi, r.hi);
      }
      t = ValueType::range(lo, hi);
    }
    Merge mg;
    mg.field = f;
    mg.value.assign(pd.parts.size(), kNoNode);
    mg.set.assign(pd.parts.size(), kNoNode);
    for (size_t m : setters) {
      mg.value[m] = dag.addChosen(t);
      mg.set[m] = alwaysSets(prog_, pd.parts[m], f) ? dag.constBool(true) : dag.addChosen(ValueType::boolean());
    }
    std::string err;
    // Every setter always sets the field and the merge is one associative
    // operator of its two operands (+, min, max, the bit operations, and, or,
    // xor: exact on exact values): the fold re-associated as a balanced tree,
    // the same value at ceil(log2 k) operators deep instead of k - 1.
    if (setters.size() >= 3 && std::all_of(setters.begin(), setters.end(), [&](size_t m) { return dag.isTrue(mg.set[m]); })) {
      const Term* body = mergeBody(mf, lower_.symbolFor(mg.value[setters[0]]), lower_.symbolFor(mg.value[setters[1]]));
      const NodeId both = isBool ? lower_.lowerBool(body) : lower_.lower(body);
      if (both == kNoNode) return false;  // reported
      const Node& n = dag.node(both);
      const bool assoc = n.op == Op::Add || n.op == Op::Min || n.op == Op::Max || n.op == Op::BitAnd ||
                         n.op == Op::BitOr || n.op == Op::BitXor || n.op == Op::And || n.op == Op::Or ||
                         n.op == Op::Xor;
      if (assoc && n.args.size() == 2 && n.args[0] == mg.value[setters[0]] && n.args[1] == mg.value[setters[1]]) {
        const Op op = n.op;
        auto tree = [&](auto& self, size_t lo, size_t hi) -> NodeId {
          if (hi - lo == 1) return mg.value[setters[lo]];
          const size_t mid = lo + (hi - lo + 1) / 2;
          const NodeId l = self(self, lo, mid), r = self(self, mid, hi);
          return l == kNoNode || r == kNoNode ? kNoNode : dag.make(op, {l, r}, &err);
        };
        mg.out = tree(tree, 0, setters.size());
        if (mg.out == kNoNode) return refused(err);
        pd.merges.push_back(std::move(mg));
        continue;
      }
    }
    // acc := the first setter's; then per setter: its value where acc is
    // unset, merge(acc, its value) where both are, acc where it is unset.
    NodeId acc = mg.value[setters[0]], accSet = mg.set[setters[0]];
    for (size_t i = 1; i < setters.size() && acc != kNoNode; ++i) {
      const size_t m = setters[i];
      const Term* body = mergeBody(mf, lower_.symbolFor(acc), lower_.symbolFor(mg.value[m]));
      const NodeId both = isBool ? lower_.lowerBool(body) : lower_.lower(body);
      if (both == kNoNode) return false;  // reported
      NodeId v = dag.make(Op::Mux, {accSet, both, mg.value[m]}, &err);
      if (v != kNoNode) v = dag.make(Op::Mux, {mg.set[m], v, acc}, &err);
      if (v == kNoNode) return refused(err);
      acc = v;
      accSet = dag.mkOr({accSet, mg.set[m]});
    }
    mg.out = acc;
    pd.merges.push_back(std::move(mg));
  }
  return true;
}

void Finisher::finishStates() {
  if (mod_.states.empty()) return;
  lower_.beginNextState(&prog_.stringTables);
  prog_.next.assign(mod_.states.size(), kNoNode);
  for (size_t s = 0; s < mod_.states.size(); ++s) {
    const StateDecl& sd = mod_.states[s];
    const Term* r = sd.next;
    if (!r) continue;  // reported by the front end
    // A bool state takes the literals 0 and 1 too, as a bool field does.
    const bool literal01 = r->kind == TermKind::Int && (r->ival == 0 || r->ival == 1);
    const NodeId n = sd.type.kind == VType::Bool && literal01 ? lower_.lowerBool(r) : lower_.lower(r);
    checkGrowth(r->loc, "a Rex expression");
    if (n == kNoNode) continue;
    const ValueType& vt = prog_.dag.node(n).type;
    if (vt.kind != sd.type.kind) {
      diags_.error(r->loc, fmt::format("state '{}' of type {} takes {}, but '{}' is {}", sd.name, sd.type.str(),
                                       kindText(sd.type.kind), texts_.shortText(r), kindText(vt.kind)));
      continue;
    }
    const ValueType st = sd.type.valueType();
    if (vt.kind == VType::Int && (vt.lo < st.lo || vt.hi > st.hi))
      warnStore(r, vt, "the next value", "state", sd.name, sd.type);
    prog_.next[s] = n;
  }
}

void Finisher::buildStringTables() {
  const ExprDag& dag = prog_.dag;
  prog_.stringTables.assign(mod_.fields.size(), {});
  for (size_t f = 0; f < mod_.fields.size(); ++f) {
    if (mod_.fields[f].type.kind != VType::Str) continue;
    std::unordered_set<NodeId> seen;
    std::vector<std::string> found;
    std::vector<NodeId> stack;
    for (const Pair& p : prog_.pairs)
      if (p.action[f] != kNoNode) stack.push_back(p.action[f]);
    while (!stack.empty()) {
      NodeId n = stack.back();
      stack.pop_back();
      if (!seen.insert(n).second) continue;
      const Node& nd = dag.node(n);
      if (nd.op == Op::Const && nd.type.kind == VType::Str)
        found.push_back(dag.stringOf(nd.value));
      else if (nd.op == Op::Mux) {
        stack.push_back(nd.args[1]);
        stack.push_back(nd.args[2]);
      }
    }
    const auto& locs = mod_.stringFirst;
    std::sort(found.begin(), found.end(), [&](const std::string& a, const std::string& b) {
      auto ia = locs.find(a), ib = locs.find(b);
      Loc la = ia == locs.end() ? Loc{} : ia->second, lb = ib == locs.end() ? Loc{} : ib->second;
      if (la == lb) return a < b;
      return la < lb;
    });
    std::vector<std::string>& table = prog_.stringTables[f];
    table.push_back(mod_.fields[f].dfltString);
    for (const std::string& s : found)
      if (std::find(table.begin(), table.end(), s) == table.end()) table.push_back(s);
  }
}

}  // namespace gapps::reduction
