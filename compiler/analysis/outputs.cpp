// OutputTerms (smt.h): what one step of a program outputs, as Z3 terms over
// one encoder's inputs and states, on the program's tree, never expanded.
#include <optional>

#include "analysis/smt.h"

namespace gapps {

OutputTerms::OutputTerms(z3::context& ctx, SmtEncoder& enc, const Program& p)
    : ctx_(ctx), enc_(enc), p_(p), tree_(enc, p), fields_(p.fields().size()) {}

z3::expr OutputTerms::error() {
  const Block& top = tree_.top();
  z3::expr err = ctx_.bool_val(true);
  for (size_t i = top.items.size(); i-- > 0;) err = z3::ite(tree_.valid(top.items[i]), ctx_.bool_val(false), err);
  return err;
}

z3::expr OutputTerms::field(size_t f) {
  if (!fields_[f]) fields_[f] = block(tree_.top(), f, nullptr);
  return *fields_[f];
}

z3::expr_vector OutputTerms::all() {
  z3::expr_vector v(ctx_);
  v.push_back(error());
  for (size_t f = 0; f < p_.fields().size(); ++f) v.push_back(field(f));
  return v;
}

// Field f of block b: the value (the default where no item is true or the
// chosen pair leaves it ⊥) and, if `set`, whether the chosen pair sets it.
// exactW > 0: the exact value as a bit-vector of exactW bits (a merger
// unit's operand; a bool field's Bool), else the stored value.
z3::expr OutputTerms::block(const Block& b, size_t f, std::optional<z3::expr>* set, int exactW) {
  z3::expr x = dflt(f, exactW);
  z3::expr s = ctx_.bool_val(false);
  for (size_t i = b.items.size(); i-- > 0;) {
    const Item& it = b.items[i];
    const z3::expr v = tree_.valid(it);
    std::optional<z3::expr> is;
    x = z3::ite(v, item(it, f, set ? &is : nullptr, exactW), x);
    if (set) s = z3::ite(v, *is, s);
  }
  if (set) *set = s;
  return x;
}

z3::expr OutputTerms::dflt(size_t f, int exactW) {
  const FieldDecl& fd = p_.fields()[f];
  if (!exactW || fd.type.kind != VType::Int) return enc_.stored(p_, f, kNoNode);
  return enc_.constAt(fd.dflt, exactW);
}

z3::expr OutputTerms::value(NodeId a, size_t f, int exactW) {
  if (!exactW) return enc_.stored(p_, f, a);
  if (a == kNoNode) return dflt(f, exactW);
  return p_.fields()[f].type.kind == VType::Int ? enc_.valueAt(a, exactW) : enc_.boolean(a);
}

z3::expr OutputTerms::item(const Item& it, size_t f, std::optional<z3::expr>* set, int exactW) {
  if (it.kind == Item::PairItem) {
    const NodeId a = p_.pairs[it.index].action[f];
    if (set) *set = ctx_.bool_val(a != kNoNode);
    return value(a, f, exactW);
  }
  const Product& pd = p_.products[it.index];
  if (const Merge* mg = pd.mergeOf(f)) {
    // The merger unit: its leaves bound to the parts' exact values and set
    // bits, then its merged value as any node.
    z3::expr any = ctx_.bool_val(false);
    for (size_t m = 0; m < pd.parts.size(); ++m) {
      if (mg->value[m] == kNoNode) continue;
      const ValueType& t = p_.dag.node(mg->value[m]).type;
      std::optional<z3::expr> sm;
      const z3::expr v = block(pd.parts[m], f, &sm, t.kind == VType::Int ? reprWidth(t) : 1);
      enc_.bind(mg->value[m], v);
      if (!p_.dag.isConst(mg->set[m])) enc_.bind(mg->set[m], *sm);
      any = any || *sm;
    }
    if (set) *set = any;
    return value(mg->out, f, exactW);
  }
  // The first part whose chosen pair sets f; built from the last part back.
  z3::expr x = dflt(f, exactW);
  z3::expr any = ctx_.bool_val(false);
  for (size_t m = pd.parts.size(); m-- > 0;) {
    std::optional<z3::expr> sm;
    const z3::expr v = block(pd.parts[m], f, &sm, exactW);
    x = z3::ite(*sm, v, x);
    any = any || *sm;
  }
  if (set) *set = any;
  return x;
}

const std::vector<z3::expr>& OutputTerms::chosen() {
  if (chosen_.empty() && !p_.pairs.empty()) {
    chosen_.assign(p_.pairs.size(), ctx_.bool_val(false));
    chooseIn(tree_.top(), ctx_.bool_val(true));
  }
  return chosen_;
}

// The items of b under the context R (check.h): a pair is chosen where R, its
// condition and no earlier item of its block hold; part m of a product where
// R, no earlier item, the product's cond and the other parts' domains hold.
void OutputTerms::chooseIn(const Block& b, const z3::expr& R) {
  z3::expr before = R;
  for (const Item& it : b.items) {
    if (it.kind == Item::PairItem) {
      chosen_[it.index] = before && tree_.valid(it);
    } else {
      const Product& pd = p_.products[it.index];
      for (size_t m = 0; m < pd.parts.size(); ++m) {
        z3::expr_vector c(ctx_);
        c.push_back(before);
        c.push_back(enc_.boolean(pd.cond));
        for (size_t j = 0; j < pd.parts.size(); ++j)
          if (j != m) c.push_back(tree_.partDom(it.index, j));
        chooseIn(pd.parts[m], z3::mk_and(c));
      }
    }
    before = before && !tree_.valid(it);
  }
}

std::vector<z3::expr> OutputTerms::next() {
  // The fields as stored, each at its leaf's width (a string field's leaf is
  // its table index, an unsigned range).
  for (size_t n = 0; n < p_.dag.size(); ++n) {
    const Node& nd = p_.dag.node(static_cast<NodeId>(n));
    if (nd.op != Op::Field || enc_.bound(static_cast<NodeId>(n))) continue;
    const size_t f = static_cast<size_t>(nd.value);
    const z3::expr v = field(f);
    if (v.is_bool()) {
      enc_.bind(static_cast<NodeId>(n), v);
      continue;
    }
    const int from = static_cast<int>(v.get_sort().bv_size());
    const int to = reprWidth(nd.type);
    const bool isSigned = p_.fields()[f].type.kind == VType::Int && p_.fields()[f].type.isSigned;
    enc_.bind(static_cast<NodeId>(n), to > from && !isSigned ? z3::zext(v, static_cast<unsigned>(to - from))
                                                             : resizeBv(v, from, to));
  }
  std::vector<z3::expr> out;
  for (size_t s = 0; s < p_.next.size(); ++s) {
    const TypeSpec& t = p_.states()[s].type;
    // Truncation to the state's width is the store's reduction modulo 2^width.
    out.push_back(t.kind == VType::Bool ? enc_.boolean(p_.next[s]) : enc_.valueAt(p_.next[s], t.width));
  }
  return out;
}

}  // namespace gapps
