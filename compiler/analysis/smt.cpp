// ExprDag nodes as exact Z3 terms: see smt.h for the encoding and why it is exact.
#include "analysis/smt.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_set>

namespace gapps {

int reprWidth(const ValueType& t) { return std::max(1, signedWidth(t.lo, t.hi)); }

z3::check_result checkCounted(z3::solver& s, const z3::expr_vector& assumptions, int& queries, int& unknowns) {
  ++queries;
  z3::check_result a;
  try {
    a = s.check(assumptions);
  } catch (const z3::exception&) {
    a = z3::unknown;
  }
  if (a == z3::unknown) ++unknowns;
  return a;
}

z3::expr resizeBv(const z3::expr& e, int from, int to) {
  if (to > from) return z3::sext(e, static_cast<unsigned>(to - from));
  if (to < from) return e.extract(static_cast<unsigned>(to - 1), 0);
  return e;
}

std::vector<z3::expr> makeInputVars(z3::context& ctx, const Module& m, const std::string& suffix) {
  std::vector<z3::expr> v;
  auto add = [&](const std::string& name, const TypeSpec& t) {
    const std::string n = name + suffix;
    if (t.kind == VType::Bool)
      v.push_back(ctx.bool_const(n.c_str()));
    else
      v.push_back(ctx.bv_const(n.c_str(), static_cast<unsigned>(t.width)));
  };
  for (const InputDecl& in : m.inputs) add(in.name, in.type);
  for (const StateDecl& s : m.states) add(s.name, s.type);
  return v;
}

SmtEncoder::SmtEncoder(z3::context& ctx, const ExprDag& dag, std::vector<z3::expr> inputs)
    : ctx_(ctx), dag_(dag), inputs_(std::move(inputs)) {}

z3::expr SmtEncoder::bvConst(i128 v, int w) {
  // The w-bit two's complement pattern of v, as an unsigned decimal (w <= 127).
  unsigned __int128 mask = (static_cast<unsigned __int128>(1) << w) - 1;
  i128 u = static_cast<i128>(static_cast<unsigned __int128>(v) & mask);
  return ctx_.bv_val(toString(u).c_str(), static_cast<unsigned>(w));
}

z3::expr SmtEncoder::value(NodeId root) {
  if (memo_.size() < dag_.size()) memo_.resize(dag_.size());
  if (memo_[static_cast<size_t>(root)]) return *memo_[static_cast<size_t>(root)];
  // Operands have smaller ids: collect the unencoded nodes below root without
  // recursion (a DAG may be deep), then encode them in increasing id order.
  std::vector<NodeId> todo, stack{root};
  std::vector<char> seen;
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    if (memo_[static_cast<size_t>(n)]) continue;
    if (seen.size() <= static_cast<size_t>(n)) seen.resize(static_cast<size_t>(n) + 1, 0);
    if (seen[static_cast<size_t>(n)]) continue;
    seen[static_cast<size_t>(n)] = 1;
    todo.push_back(n);
    for (NodeId a : dag_.node(n).args) stack.push_back(a);
  }
  std::sort(todo.begin(), todo.end());
  for (NodeId n : todo) memo_[static_cast<size_t>(n)] = encode(n);
  return *memo_[static_cast<size_t>(root)];
}

z3::expr SmtEncoder::boolean(NodeId n) {
  z3::expr e = value(n);
  if (e.is_bool()) return e;
  // An int where a bool is wanted (the literals 0 and 1): nonzero is true.
  return e != ctx_.bv_val(0, e.get_sort().bv_size());
}

void SmtEncoder::bind(NodeId leaf, z3::expr e) {
  if (memo_.size() < dag_.size()) memo_.resize(dag_.size());
  memo_[static_cast<size_t>(leaf)] = std::move(e);
}

z3::expr SmtEncoder::valueAt(NodeId n, int w) { return resizeBv(value(n), reprWidth(dag_.node(n).type), w); }

z3::expr SmtEncoder::encode(NodeId id) {
  const Node& n = dag_.node(id);
  const ValueType& t = n.type;
  auto raw = [&](size_t i) { return *memo_[static_cast<size_t>(n.args[i])]; };
  auto argType = [&](size_t i) -> const ValueType& { return dag_.node(n.args[i]).type; };
  const int r = t.kind == VType::Int ? reprWidth(t) : 1;
  // Working width: every int operand's representation and the result's.
  int W = r;
  for (size_t i = 0; i < n.args.size(); ++i)
    if (argType(i).kind == VType::Int) W = std::max(W, reprWidth(argType(i)));
  auto at = [&](size_t i, int w) { return resizeBv(raw(i), reprWidth(argType(i)), w); };
  auto out = [&](const z3::expr& e, int from) { return resizeBv(e, from, r); };

  switch (n.op) {
    case Op::Chosen:
    case Op::Field: break;  // bound, never encoded (below)
    case Op::Const:
      if (t.kind == VType::Bool) return ctx_.bool_val(n.value != 0);
      if (t.kind == VType::Str) return bvConst(n.value, kStrWidth);
      return bvConst(n.value, r);
    case Op::Input:
    case Op::State: {
      // A state's variable follows the inputs' (makeInputVars).
      const z3::expr& v = inputs_.at(static_cast<size_t>(n.op == Op::State ? dag_.inputCount() + n.value : n.value));
      if (t.kind == VType::Bool) return v;
      int w = static_cast<int>(v.get_sort().bv_size());
      return t.isSigned ? resizeBv(v, w, r) : z3::zext(v, static_cast<unsigned>(r - w));
    }
    case Op::Add: return out(at(0, W) + at(1, W), W);
    case Op::Sub: return out(at(0, W) - at(1, W), W);
    case Op::Neg: return out(-at(0, W), W);
    case Op::Mul: return out(at(0, W) * at(1, W), W);
    case Op::Abs: {
      z3::expr a = at(0, W);
      return out(z3::ite(z3::slt(a, ctx_.bv_val(0, static_cast<unsigned>(W))), -a, a), W);
    }
    case Op::Min:
    case Op::Max: {
      z3::expr a = at(0, W), b = at(1, W);
      z3::expr lt = z3::slt(a, b);
      return out(n.op == Op::Min ? z3::ite(lt, a, b) : z3::ite(lt, b, a), W);
    }
    case Op::Shl: {
      // a * 2^k: a followed by k zero bits.
      int wa = reprWidth(argType(0)), k = static_cast<int>(n.value);
      return out(z3::concat(raw(0), ctx_.bv_val(0, static_cast<unsigned>(k))), wa + k);
    }
    case Op::Shr: {
      // floor(a / 2^k): the bits above k, sign-extended; all sign bits once k >= width.
      int wa = reprWidth(argType(0)), k = static_cast<int>(n.value);
      if (k >= wa) return out(raw(0).extract(static_cast<unsigned>(wa - 1), static_cast<unsigned>(wa - 1)), 1);
      return out(raw(0).extract(static_cast<unsigned>(wa - 1), static_cast<unsigned>(k)), wa - k);
    }
    case Op::BitAnd: return out(at(0, W) & at(1, W), W);
    case Op::BitOr: return out(at(0, W) | at(1, W), W);
    case Op::BitXor: return out(at(0, W) ^ at(1, W), W);
    case Op::BitNot: {
      if (n.value == 0) return out(~at(0, W), W);  // -a-1: W holds it, signed
      int N = static_cast<int>(n.value), w = std::max(W, N + 1);
      return out(bvConst(pow2(N) - 1, w) - at(0, w), w);
    }
    case Op::Eq:
    case Op::Ne:
    case Op::Lt:
    case Op::Le: {
      const ValueType& a0 = argType(0);
      z3::expr a = raw(0), b = raw(1);
      if (a0.kind == VType::Bool) {
        a = a.is_bool() ? a : a != ctx_.bv_val(0, a.get_sort().bv_size());
        b = b.is_bool() ? b : b != ctx_.bv_val(0, b.get_sort().bv_size());
        switch (n.op) {
          case Op::Eq: return a == b;
          case Op::Ne: return a != b;
          case Op::Lt: return !a && b;
          default: return !a || b;
        }
      }
      if (a0.kind == VType::Int) {
        int w = std::max(reprWidth(a0), reprWidth(argType(1)));
        a = at(0, w);
        b = at(1, w);
      }
      switch (n.op) {
        case Op::Eq: return a == b;
        case Op::Ne: return a != b;
        case Op::Lt: return a0.kind == VType::Int ? z3::slt(a, b) : z3::ult(a, b);
        default: return a0.kind == VType::Int ? z3::sle(a, b) : z3::ule(a, b);
      }
    }
    case Op::And:
    case Op::Or: {
      z3::expr_vector v(ctx_);
      for (size_t i = 0; i < n.args.size(); ++i) v.push_back(boolean(n.args[i]));
      return n.op == Op::And ? z3::mk_and(v) : z3::mk_or(v);
    }
    case Op::Not: return !boolean(n.args[0]);
    case Op::Xor: return boolean(n.args[0]) != boolean(n.args[1]);
    case Op::Mux: {
      z3::expr c = boolean(n.args[0]);
      if (t.kind == VType::Int) return out(z3::ite(c, at(1, W), at(2, W)), W);
      if (t.kind == VType::Bool) return z3::ite(c, boolean(n.args[1]), boolean(n.args[2]));
      return z3::ite(c, raw(1), raw(2));
    }
  }
  if (n.op == Op::Chosen) throw std::logic_error("SmtEncoder: a merger unit's leaf encoded before it was bound");
  if (n.op == Op::Field) throw std::logic_error("SmtEncoder: a field's leaf encoded before it was bound");
  throw std::logic_error("SmtEncoder: unknown operation");
}

z3::expr SmtEncoder::stored(const Program& p, size_t f, NodeId a) {
  const FieldDecl& fd = p.fields()[f];
  switch (fd.type.kind) {
    case VType::Bool: return a == kNoNode ? ctx_.bool_val(fd.dflt != 0) : boolean(a);
    case VType::Int: {
      int w = fd.type.width;
      if (a == kNoNode) return bvConst(fd.dflt, w);
      // Truncation to w bits is the store's reduction modulo 2^w.
      return valueAt(a, w);
    }
    case VType::Str: {
      if (a == kNoNode) return ctx_.bv_val(0, kStrWidth);
      // The field's table index of the string: the string constants below `a`
      // (leaves of a tree of ifs) are the only values it can take.
      std::vector<NodeId> consts, stack{a};
      std::unordered_set<NodeId> seen;
      while (!stack.empty()) {
        NodeId n = stack.back();
        stack.pop_back();
        const Node& nd = dag_.node(n);
        if (nd.type.kind != VType::Str || !seen.insert(n).second) continue;
        if (nd.op == Op::Const) consts.push_back(n);
        for (NodeId x : nd.args) stack.push_back(x);
      }
      auto index = [&](NodeId c) {
        int i = p.stringIndex(f, dag_.stringOf(dag_.node(c).value));
        return ctx_.bv_val(std::max(i, 0), kStrWidth);
      };
      if (dag_.node(a).op == Op::Const) return index(a);
      z3::expr s = value(a);
      z3::expr r = ctx_.bv_val(0, kStrWidth);
      for (NodeId c : consts) r = z3::ite(s == value(c), index(c), r);
      return r;
    }
  }
  throw std::logic_error("SmtEncoder: unknown field type");
}

i128 SmtEncoder::inputValue(const z3::model& m, size_t i) const {
  z3::expr e = m.eval(inputs_[i], true);
  if (e.is_bool()) return e.is_true() ? 1 : 0;
  std::string s;
  if (!e.is_numeral(s)) throw std::logic_error("SmtEncoder: the model gives no value to an input");
  i128 u = *parseDecimal(s);
  int w = static_cast<int>(e.get_sort().bv_size());
  // Inputs are the DAG's first nodes, in declaration order, then the states (expr.h).
  const Node& in = dag_.node(static_cast<NodeId>(i));
  const size_t nIn = static_cast<size_t>(dag_.inputCount());
  if (in.op != (i < nIn ? Op::Input : Op::State) || in.value != static_cast<i128>(i < nIn ? i : i - nIn))
    throw std::logic_error("SmtEncoder: input nodes out of order");
  return wrapTo(u, w, in.type.isSigned);
}

std::vector<i128> SmtEncoder::inputVector(const z3::model& m) const {
  std::vector<i128> v;
  for (size_t i = 0; i < inputs_.size(); ++i) v.push_back(inputValue(m, i));
  return v;
}

TreeTerms::TreeTerms(SmtEncoder& enc, const Program& p) : enc_(enc), p_(p), top_(p.topBlock()) {
  productValid_.resize(p.products.size());
  partDom_.resize(p.products.size());
  for (size_t k = 0; k < p.products.size(); ++k) partDom_[k].resize(p.products[k].parts.size());
}

z3::expr TreeTerms::valid(const Item& it) {
  if (it.kind == Item::PairItem) return enc_.boolean(p_.pairs[it.index].cond);
  std::optional<z3::expr>& v = productValid_[it.index];
  if (!v) {
    const Product& pd = p_.products[it.index];
    z3::expr_vector all(enc_.context());
    all.push_back(enc_.boolean(pd.cond));
    for (size_t m = 0; m < pd.parts.size(); ++m) all.push_back(partDom(it.index, m));
    v = z3::mk_and(all);
  }
  return *v;
}

z3::expr TreeTerms::dom(const Block& b) {
  z3::expr_vector any(enc_.context());
  for (const Item& it : b.items) any.push_back(valid(it));
  return z3::mk_or(any);
}

z3::expr TreeTerms::partDom(size_t k, size_t m) {
  std::optional<z3::expr>& d = partDom_[k][m];
  if (!d) d = dom(p_.products[k].parts[m]);
  return *d;
}

}  // namespace gapps
