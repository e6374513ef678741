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

EquivResult checkEquivalent(const Program& a, const Program& b, const CheckOptions& o) {
  EquivResult res;
  z3::context ctx;
  std::vector<z3::expr> in = makeInputVars(ctx, *a.module);
  SmtEncoder ea(ctx, a.dag, in), eb(ctx, b.dag, in);
  OutputTerms ta(ctx, ea, a), tb(ctx, eb, b);
  z3::expr_vector oa = ta.all(), ob = tb.all();
  z3::expr differ = ctx.bool_val(false);
  for (unsigned i = 0; i < oa.size(); ++i) differ = differ || oa[i] != ob[i];
  if (!a.next.empty()) {
    const std::vector<z3::expr> na = ta.next(), nb = tb.next();
    for (size_t s = 0; s < na.size(); ++s) differ = differ || na[s] != nb[s];
  }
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
