// checkEquivalent (check.h): two programs' stored outputs and `error` compared
// by Z3 for every input, each program encoded on its tree, never expanded.
//
// A block's outputs are an ite over its items, the first true one's; a pair's
// field is its stored action or the default, a product's the first part (in
// order) whose chosen pair sets the field, else the default (eval.cpp,
// runTree), or its merger unit's value over the parts' exact values. Where a part's value is merged, a "set" Bool beside it says whether
// the chosen pair sets the field, selected like the value. `error` is
// ¬dom(top). One term per item, block and field: linear in the tree.
#include <optional>

#include "analysis/check.h"
#include "analysis/smt.h"

namespace gapps {

namespace {

class Outputs {
public:
  Outputs(z3::context& ctx, SmtEncoder& enc, const Program& p) : ctx_(ctx), enc_(enc), p_(p), tree_(enc, p) {}

  // error, then every field's stored value.
  z3::expr_vector all() {
    z3::expr_vector v(ctx_);
    const Block& top = tree_.top();
    z3::expr err = ctx_.bool_val(true);
    for (size_t i = top.items.size(); i-- > 0;) err = z3::ite(tree_.valid(top.items[i]), ctx_.bool_val(false), err);
    v.push_back(err);
    for (size_t f = 0; f < p_.fields().size(); ++f) v.push_back(block(top, f, nullptr));
    return v;
  }

private:
  // Field f of block b: the value (the default where no item is true or the
  // chosen pair leaves it ⊥) and, if `set`, whether the chosen pair sets it.
  // exactW > 0: the exact value as a bit-vector of exactW bits (a merger
  // unit's operand; a bool field's Bool), else the stored value.
  z3::expr block(const Block& b, size_t f, std::optional<z3::expr>* set, int exactW = 0) {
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

  z3::expr dflt(size_t f, int exactW) {
    const FieldDecl& fd = p_.fields()[f];
    if (!exactW || fd.type.kind != VType::Int) return enc_.stored(p_, f, kNoNode);
    return enc_.constAt(fd.dflt, exactW);
  }
  z3::expr value(NodeId a, size_t f, int exactW) {
    if (!exactW) return enc_.stored(p_, f, a);
    if (a == kNoNode) return dflt(f, exactW);
    return p_.fields()[f].type.kind == VType::Int ? enc_.valueAt(a, exactW) : enc_.boolean(a);
  }

  z3::expr item(const Item& it, size_t f, std::optional<z3::expr>* set, int exactW) {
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

  z3::context& ctx_;
  SmtEncoder& enc_;
  const Program& p_;
  TreeTerms tree_;
};

}  // namespace

EquivResult checkEquivalent(const Program& a, const Program& b, const CheckOptions& o) {
  EquivResult res;
  z3::context ctx;
  std::vector<z3::expr> in = makeInputVars(ctx, *a.module);
  SmtEncoder ea(ctx, a.dag, in), eb(ctx, b.dag, in);
  z3::expr_vector oa = Outputs(ctx, ea, a).all(), ob = Outputs(ctx, eb, b).all();
  z3::expr differ = ctx.bool_val(false);
  for (unsigned i = 0; i < oa.size(); ++i) differ = differ || oa[i] != ob[i];
  z3::solver s(ctx);
  if (o.timeoutMs) s.set("timeout", o.timeoutMs);
  s.add(differ);
  z3::check_result r;
  try {
    r = s.check();
  } catch (const z3::exception&) {
    r = z3::unknown;
  }
  if (r == z3::unsat) res.equal = Verdict::Holds;
  if (r == z3::sat) {
    res.equal = Verdict::Fails;
    res.counterexample = ea.inputVector(s.get_model());
  }
  return res;
}

}  // namespace gapps
