// The expression DAG: construction with simplification, exact semantics, printing.
//
// make() is the only constructor. Rewrites it applies, each exact under the
// integer semantics of LANGUAGE.md:
//   op(c1..cn)            -> c                 all operands constant
//   int node, lo == hi    -> lo                the range decides the value
//   (= x x) (<= x x)      -> true; (/= x x) (< x x) -> false
//   (< a b), hi(a)<lo(b)  -> true, and the like for every comparison by ranges
//   (+ x 0) -> x; (- x 0) -> x; (- x x) -> 0; (* x 1) -> x
//   (not (not x)) -> x;  (not (< a b)) -> (<= b a);  (not (= a b)) -> (/= a b) ...
//   (and ... false ...) -> false; true operands dropped; duplicates dropped;
//   x and (not x) together -> false; nested ands flattened (up to kFlatten operands);
//   or: the duals;  (if c a a) -> a;  (if true a b) -> a;  (if c true false) -> c
// Each rewrite is O(operands) plus one hash lookup.
#include "ir/expr.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <unordered_set>

#include <absl/container/flat_hash_set.h>

namespace gapps {

namespace {
constexpr size_t kFlatten = 64;
constexpr NodeId kTagBool = -2, kTagStr = -3;
}  // namespace

ValueType ValueType::range(i128 lo, i128 hi) {
  ValueType t;
  t.kind = VType::Int;
  t.lo = lo;
  t.hi = hi;
  t.isSigned = lo < 0;
  t.width = t.isSigned ? signedWidth(lo, hi) : unsignedWidth(hi);
  return t;
}

ValueType ValueType::declared(int width, bool isSigned) {
  ValueType t = isSigned ? range(-pow2(width - 1), pow2(width - 1) - 1) : range(0, pow2(width) - 1);
  t.width = width;
  return t;
}

size_t ExprDag::KeyHash::operator()(const KeyView& k) const {
  uint64_t h = static_cast<uint64_t>(k.op) * 0x9e3779b97f4a7c15ULL;
  h ^= static_cast<uint64_t>(k.value) + (h << 6) + (h >> 2);
  h ^= static_cast<uint64_t>(k.value >> 64) + (h << 6) + (h >> 2);
  for (size_t i = 0; i < k.n; ++i) h ^= static_cast<uint64_t>(k.args[i]) + 0x9e3779b9 + (h << 6) + (h >> 2);
  // The combine above leaves the high bits poorly mixed for small, sequential
  // operand ids, and absl's table takes the slot from the high bits and the
  // control byte from the low 7: without a final mix, probes grow with the table
  // (bench/results/history.md). murmur3's 64-bit finalizer, O(1).
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

NodeId ExprDag::intern(Node&& n) {
  // A constant's key tells its kind apart by a tag operand (a bool 1, an int 1
  // and a string id 1 are three nodes).
  NodeId tag = n.type.kind == VType::Bool ? kTagBool : kTagStr;
  KeyView view{n.op, n.args.data(), n.args.size(), n.value};
  if (n.op == Op::Const) view = {n.op, &tag, n.type.kind == VType::Int ? size_t{0} : size_t{1}, n.value};
  // One probe: the key is made from the view only if it is new (a find, then
  // an emplace, hashed every operand of every new node twice).
  const NodeId id = static_cast<NodeId>(nodes_.size());
  auto [it, inserted] = table_.try_emplace(view, id);
  if (!inserted) return it->second;
  nodes_.push_back(std::move(n));
  const Node& made = nodes_.back();
  ops_.push_back(made.op);
  if (made.op == Op::Const && made.type.kind == VType::Bool) (made.value == 1 ? trueId_ : falseId_) = id;
  // Complements are paired when the second of the two is made, so that
  // complementOf() is an array lookup: the simplifier asks it of every conjunct
  // of every condition (10^7 times for 100,000 pairs of 100 conjuncts).
  complement_.push_back(kNoNode);
  mark_.push_back(0);
  if (nodes_[static_cast<size_t>(id)].type.kind == VType::Bool) {
    NodeId c = findComplement(id);
    if (c != kNoNode) {
      complement_[static_cast<size_t>(id)] = c;
      complement_[static_cast<size_t>(c)] = id;
    }
  }
  return id;
}

NodeId ExprDag::lookup(Op op, const NodeId* args, size_t n, i128 value) const {
  auto it = table_.find(KeyView{op, args, n, value});
  return it == table_.end() ? kNoNode : it->second;
}

NodeId ExprDag::addInput(ValueType t) {
  Node n{Op::Input, t, {}, inputs_++};
  return intern(std::move(n));
}

NodeId ExprDag::addState(ValueType t) { return intern(Node{Op::State, t, {}, states_++}); }

NodeId ExprDag::addField(size_t f, ValueType t) { return intern(Node{Op::Field, t, {}, static_cast<i128>(f)}); }

NodeId ExprDag::addChosen(ValueType t) { return intern(Node{Op::Chosen, t, {}, chosen_++}); }

NodeId ExprDag::substitute(NodeId root, const std::unordered_map<NodeId, NodeId>& with, std::string* err) {
  std::unordered_map<NodeId, NodeId> done(with);
  // Operands have smaller ids: post-order without recursion (a DAG may be deep).
  std::vector<std::pair<NodeId, bool>> stack{{root, false}};
  while (!stack.empty()) {
    auto [x, ready] = stack.back();
    stack.pop_back();
    if (done.count(x)) continue;
    const Node& n = nodes_[static_cast<size_t>(x)];
    if (n.args.empty()) {
      done[x] = x;
      continue;
    }
    if (!ready) {
      stack.push_back({x, true});
      for (NodeId a : n.args) stack.push_back({a, false});
      continue;
    }
    std::vector<NodeId> args;
    bool same = true;
    for (NodeId a : n.args) {
      args.push_back(done.at(a));
      if (args.back() == kNoNode) return kNoNode;
      same = same && args.back() == a;
    }
    const Op op = n.op;
    const int k = static_cast<int>(n.value);
    done[x] = same ? x : make(op, std::move(args), err, k);
  }
  return done.at(root);
}

NodeId ExprDag::constInt(i128 v) {
  // Looked up before its type is made (the widths of v, several 128-bit steps):
  // most requests are for a constant made already. An int's key has no operand (intern).
  if (NodeId n = lookup(Op::Const, nullptr, 0, v); n != kNoNode) return n;
  return intern(Node{Op::Const, ValueType::range(v, v), {}, v});
}
NodeId ExprDag::constBool(bool b) { return intern(Node{Op::Const, ValueType::boolean(), {}, b ? 1 : 0}); }
NodeId ExprDag::constStr(const std::string& s) {
  auto it = stringIds_.find(s);
  i128 id;
  if (it == stringIds_.end()) {
    id = static_cast<i128>(strings_.size());
    strings_.push_back(s);
    stringIds_.emplace(s, id);
  } else {
    id = it->second;
  }
  return intern(Node{Op::Const, ValueType::string(), {}, id});
}

i128 ExprDag::apply(Op op, const std::vector<i128>& a, i128 k, const ValueType& /*resultType*/) {
  return opInfo(op).eval(a.data(), a.size(), k);
}

// The node for (not a) if it already exists, without creating it: O(1).
NodeId ExprDag::complementOf(NodeId a) const { return complement_[static_cast<size_t>(a)]; }

// complementOf by lookup, when node a is made: O(1) hash lookups.
NodeId ExprDag::findComplement(NodeId a) const {
  const Node& n = nodes_[a];
  switch (n.op) {
    case Op::Not: return n.args[0];
    case Op::Eq: return lookup(Op::Ne, n.args.data(), n.args.size(), 0);
    case Op::Ne: return lookup(Op::Eq, n.args.data(), n.args.size(), 0);
    case Op::Lt: {
      const NodeId sw[2] = {n.args[1], n.args[0]};
      return lookup(Op::Le, sw, 2, 0);
    }
    case Op::Le: {
      const NodeId sw[2] = {n.args[1], n.args[0]};
      return lookup(Op::Lt, sw, 2, 0);
    }
    default: return lookup(Op::Not, &a, 1, 0);
  }
}

NodeId ExprDag::makeBoolNary(Op op, std::vector<NodeId> args) {
  const bool isAnd = op == Op::And;
  std::vector<NodeId> flat;
  flat.reserve(args.size());
  // "Already an operand" is a mark per node, stamped with this call's number:
  // O(1) per operand, no set to build and free per condition.
  if (++stamp_ == 0) {  // wrapped after 2^32 calls: old stamps could match again
    std::fill(mark_.begin(), mark_.end(), 0);
    stamp_ = 1;
  }
  const uint32_t stamp = stamp_;
  auto seen = [&](NodeId x) { return mark_[static_cast<size_t>(x)] == stamp; };
  // Absorbing element: false for and, true for or.
  auto absorbing = [&](NodeId x) { return isAnd ? isFalse(x) : isTrue(x); };
  auto identity = [&](NodeId x) { return isAnd ? isTrue(x) : isFalse(x); };
  auto push = [&](NodeId x) -> bool {
    if (absorbing(x)) return false;
    if (identity(x)) return true;
    if (seen(x)) return true;
    mark_[static_cast<size_t>(x)] = stamp;
    flat.push_back(x);
    return true;
  };
  for (NodeId a : args) {
    if (ops_[static_cast<size_t>(a)] == op && flat.size() + nodes_[a].args.size() <= kFlatten) {
      for (NodeId b : nodes_[a].args)
        if (!push(b)) return constBool(!isAnd);
    } else if (!push(a)) {
      return constBool(!isAnd);
    }
  }
  for (NodeId x : flat) {
    NodeId c = complementOf(x);
    if (c != kNoNode && seen(c)) return constBool(!isAnd);
  }
  if (flat.empty()) return constBool(isAnd);
  if (flat.size() == 1) return flat[0];
  return intern(Node{op, ValueType::boolean(), std::move(flat), 0});
}

NodeId ExprDag::mkAnd(std::vector<NodeId> args) { return makeBoolNary(Op::And, std::move(args)); }
NodeId ExprDag::mkOr(std::vector<NodeId> args) { return makeBoolNary(Op::Or, std::move(args)); }
NodeId ExprDag::mkNot(NodeId a) {
  std::string err;
  return make(Op::Not, {a}, &err);
}

static bool sameKind(const ValueType& a, const ValueType& b) { return a.kind == b.kind; }

// The integer operators' rewrites and result ranges (the banner's table): a
// node (or kNoNode with *err) when the rewrite or an error decides, else
// nullopt with *rt the result's range. O(1).
std::optional<NodeId> ExprDag::intRule(Op op, const std::vector<NodeId>& args, const std::vector<ValueType>& t,
                                       int k, std::string* err, ValueType* rt) {
  switch (op) {
    case Op::Add:
      if (isConst(args[1]) && nodes_[args[1]].value == 0) return args[0];
      if (isConst(args[0]) && nodes_[args[0]].value == 0) return args[1];
      *rt = ValueType::range(t[0].lo + t[1].lo, t[0].hi + t[1].hi);
      break;
    case Op::Sub:
      if (isConst(args[1]) && nodes_[args[1]].value == 0) return args[0];
      if (args[0] == args[1]) return constInt(0);
      *rt = ValueType::range(t[0].lo - t[1].hi, t[0].hi - t[1].lo);
      break;
    case Op::Neg: *rt = ValueType::range(-t[0].hi, -t[0].lo); break;
    case Op::Mul: {
      if (isConst(args[1]) && nodes_[args[1]].value == 1) return args[0];
      if (isConst(args[0]) && nodes_[args[0]].value == 1) return args[1];
      i128 p[4];
      if (!mulChecked(t[0].lo, t[1].lo, &p[0]) || !mulChecked(t[0].lo, t[1].hi, &p[1]) ||
          !mulChecked(t[0].hi, t[1].lo, &p[2]) || !mulChecked(t[0].hi, t[1].hi, &p[3])) {
        *err = "the product needs more than 64 bits";
        return kNoNode;
      }
      *rt = ValueType::range(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
      break;
    }
    case Op::Abs:
      if (t[0].lo >= 0) return args[0];
      *rt = t[0].hi <= 0 ? ValueType::range(-t[0].hi, -t[0].lo)
                         : ValueType::range(0, std::max(-t[0].lo, t[0].hi));
      break;
    case Op::Min:
      if (args[0] == args[1] || t[0].hi <= t[1].lo) return args[0];
      if (t[1].hi <= t[0].lo) return args[1];
      *rt = ValueType::range(std::min(t[0].lo, t[1].lo), std::min(t[0].hi, t[1].hi));
      break;
    case Op::Max:
      if (args[0] == args[1] || t[0].lo >= t[1].hi) return args[0];
      if (t[1].lo >= t[0].hi) return args[1];
      *rt = ValueType::range(std::max(t[0].lo, t[1].lo), std::max(t[0].hi, t[1].hi));
      break;
    case Op::Shl: {
      i128 lo, hi;
      if (k > 64 || !shlChecked(t[0].lo, k, &lo) || !shlChecked(t[0].hi, k, &hi)) {
        *err = "the shifted value needs more than 64 bits";
        return kNoNode;
      }
      if (k == 0) return args[0];
      *rt = ValueType::range(lo, hi);
      break;
    }
    case Op::Shr:
      if (k == 0) return args[0];
      *rt = ValueType::range(t[0].lo >> std::min(k, 126), t[0].hi >> std::min(k, 126));
      break;
    case Op::BitAnd:
    case Op::BitOr:
    case Op::BitXor: {
      bool sgn = t[0].isSigned || t[1].isSigned;
      int w = 0;
      for (const ValueType& x : t) w = std::max(w, sgn && !x.isSigned ? x.width + 1 : x.width);
      *rt = ValueType::declared(w, sgn);
      break;
    }
    case Op::BitNot:
      if (k > 0) {
        // The complement within N = k bits is exact only for an operand in [0, 2^N-1];
        // the Rex lowering makes it for a (uint N) input alone.
        if (k > 64 || t[0].lo < 0 || t[0].hi > pow2(k) - 1) {
          *err = fmt::format("bitnot within {} bits of a value in [{}, {}]", k, toString(t[0].lo), toString(t[0].hi));
          return kNoNode;
        }
        *rt = ValueType::range(pow2(k) - 1 - t[0].hi, pow2(k) - 1 - t[0].lo);
      } else {
        *rt = ValueType::range(-t[0].hi - 1, -t[0].lo - 1);
      }
      break;
    default: break;
  }
  return std::nullopt;
}

// The comparisons', the Boolean operators' and the multiplexer's rewrites and
// result types, as intRule. O(1).
std::optional<NodeId> ExprDag::boolRule(Op op, const std::vector<NodeId>& args, const std::vector<ValueType>& t,
                                        std::string* err, ValueType* rt) {
  switch (op) {
    case Op::Eq:
    case Op::Ne:
    case Op::Lt:
    case Op::Le: {
      if (!sameKind(t[0], t[1])) {
        *err = "operands of a comparison must have the same type";
        return kNoNode;
      }
      *rt = ValueType::boolean();
      const bool eq = op == Op::Eq, ne = op == Op::Ne, lt = op == Op::Lt;
      if (args[0] == args[1]) return constBool(eq || op == Op::Le);
      if (t[0].kind == VType::Int) {
        // Decided by the ranges: exact, and a common case after parameter binding.
        if (t[0].hi < t[1].lo) return constBool(!eq);            // a < b always
        if (t[0].lo > t[1].hi) return constBool(ne);             // a > b always
        if (op == Op::Le && t[0].hi <= t[1].lo) return constBool(true);
        if (lt && t[0].lo >= t[1].hi) return constBool(false);
      }
      break;
    }
    case Op::Not: {
      const Node& n = nodes_[args[0]];
      *rt = ValueType::boolean();
      switch (n.op) {
        case Op::Not: return n.args[0];
        case Op::Eq: return make(Op::Ne, n.args, err);
        case Op::Ne: return make(Op::Eq, n.args, err);
        case Op::Lt: return make(Op::Le, {n.args[1], n.args[0]}, err);
        case Op::Le: return make(Op::Lt, {n.args[1], n.args[0]}, err);
        default: break;
      }
      break;
    }
    case Op::Xor:
      *rt = ValueType::boolean();
      if (args[0] == args[1]) return constBool(false);
      if (isFalse(args[0])) return args[1];
      if (isFalse(args[1])) return args[0];
      break;
    case Op::Mux: {
      if (isTrue(args[0])) return args[1];
      if (isFalse(args[0])) return args[2];
      if (args[1] == args[2]) return args[1];
      if (!sameKind(t[1], t[2])) {
        *err = "the branches of 'if' must have the same type";
        return kNoNode;
      }
      if (t[1].kind == VType::Bool) {
        if (isTrue(args[1]) && isFalse(args[2])) return args[0];
        if (isFalse(args[1]) && isTrue(args[2])) return mkNot(args[0]);
        *rt = ValueType::boolean();
      } else if (t[1].kind == VType::Str) {
        *rt = ValueType::string();
      } else {
        *rt = ValueType::range(std::min(t[1].lo, t[2].lo), std::max(t[1].hi, t[2].hi));
      }
      break;
    }
    default: break;
  }
  return std::nullopt;
}

NodeId ExprDag::make(Op op, std::vector<NodeId> args, std::string* err, int k) {
  if (op == Op::And || op == Op::Or) return makeBoolNary(op, std::move(args));
  std::vector<ValueType> t;
  bool allConst = true;
  for (NodeId a : args) {
    t.push_back(nodes_[a].type);
    allConst = allConst && nodes_[a].op == Op::Const;
  }
  ValueType rt;
  switch (op) {
    case Op::Add: case Op::Sub: case Op::Neg: case Op::Mul: case Op::Abs: case Op::Min: case Op::Max:
    case Op::Shl: case Op::Shr: case Op::BitAnd: case Op::BitOr: case Op::BitXor: case Op::BitNot:
      if (std::optional<NodeId> d = intRule(op, args, t, k, err, &rt)) return *d;
      break;
    case Op::Eq: case Op::Ne: case Op::Lt: case Op::Le: case Op::Not: case Op::Xor: case Op::Mux:
      if (std::optional<NodeId> d = boolRule(op, args, t, err, &rt)) return *d;
      break;
    case Op::Const:
    case Op::Input:
    case Op::Chosen:
    case Op::State:
    case Op::Field:
    case Op::And:
    case Op::Or: break;
  }
  if (rt.kind == VType::Int && rt.width > 64) {
    *err = fmt::format("the value's range [{}, {}] needs {} bits, more than 64", toString(rt.lo),
                       toString(rt.hi), rt.width);
    return kNoNode;
  }
  if (allConst) {
    std::vector<i128> v;
    for (NodeId a : args) v.push_back(nodes_[a].value);
    i128 r = apply(op, v, k, rt);
    if (rt.kind == VType::Bool) return constBool(r != 0);
    if (rt.kind == VType::Str) return intern(Node{Op::Const, ValueType::string(), {}, r});
    return constInt(r);
  }
  if (rt.kind == VType::Int && rt.lo == rt.hi) return constInt(rt.lo);
  Node n{op, rt, std::move(args), (op == Op::Shl || op == Op::Shr || op == Op::BitNot) ? k : 0};
  return intern(std::move(n));
}

std::string ExprDag::print(NodeId id, const std::vector<std::string>& inputNames,
                           const std::unordered_map<NodeId, std::string>* named) const {
  const Node& n = nodes_[id];
  if (named) {
    auto it = named->find(id);
    if (it != named->end()) return it->second;
  }
  switch (n.op) {
    case Op::Const:
      if (n.type.kind == VType::Bool) return n.value ? "true" : "false";
      if (n.type.kind == VType::Str) {
        std::string s = "\"";
        for (char c : strings_[static_cast<size_t>(n.value)]) {
          if (c == '"' || c == '\\') s += '\\';
          s += c;
        }
        return s + "\"";
      }
      return toString(n.value);
    case Op::Input: return inputNames[static_cast<size_t>(n.value)];
    case Op::State: return inputNames[static_cast<size_t>(inputs_ + n.value)];
    case Op::Field: return inputNames[static_cast<size_t>(inputs_ + states_ + n.value)];
    case Op::Chosen: return "chosen" + toString(n.value);
    default: break;
  }
  std::string s = "(";
  s += opName(n.op);
  for (NodeId a : n.args) s += " " + print(a, inputNames, named);
  if (n.op == Op::Shl || n.op == Op::Shr) s += " " + toString(n.value);
  return s + ")";
}

}  // namespace gapps
