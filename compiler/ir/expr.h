// The program IR's expressions: a hash-consed DAG of run-time (Rex) operations.
//
// Every condition and action of the reduced program is a NodeId in one ExprDag.
// Nodes are created only through make(), which simplifies first (constant
// folding, x∧false, x∧¬x, identical comparisons, comparisons decided by the value
// ranges, distinct constants) and then looks the node up, so that equal
// expressions are one node and a subexpression shared by several pairs is built
// once. Creation order is a topological order: a node's operands have smaller ids.
//
// Types: bool, int (an exact range [lo, hi] of mathematical integers, from which
// the width and signedness follow), and str (a global string id; each action
// field encodes its own table). Integer semantics are exact (LANGUAGE.md): the
// range of every node is computed from its operands', and a node whose range
// needs more than 64 bits is refused with a message.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <absl/container/flat_hash_map.h>

#include "ir/ops.h"
#include "support/int128.h"

namespace gapps {

using NodeId = int32_t;
constexpr NodeId kNoNode = -1;


enum class VType { Bool, Int, Str };

struct ValueType {
  VType kind = VType::Int;
  i128 lo = 0, hi = 0;  // Int: exact range; Bool: [0, 1]
  int width = 1;        // Int: smallest two's complement width holding [lo, hi]
  bool isSigned = false;
  static ValueType boolean() { return {VType::Bool, 0, 1, 1, false}; }
  static ValueType string() { return {VType::Str, 0, 0, 1, false}; }
  static ValueType range(i128 lo, i128 hi);
  // The full range of a declared (int N) or (uint N).
  static ValueType declared(int width, bool isSigned);
};

struct Node {
  Op op;
  ValueType type;
  std::vector<NodeId> args;
  i128 value = 0;  // Const: the value (bools 0/1, strings their id); Shl/Shr: the shift; Input: index
};

class ExprDag {
public:
  // Inputs are registered first, in declaration order: input(i) is node i;
  // then the states (Op::State), in declaration order: state(s) is node
  // inputCount() + s.
  NodeId addInput(ValueType t);
  NodeId addState(ValueType t);
  // The Op::Field leaf of field f (type t: the field's stored value), made
  // once per field (hash-consed).
  NodeId addField(size_t f, ValueType t);
  // A new Op::Chosen leaf of type t: what a product's part chooses at run time
  // (Product::Merge). Each call makes a distinct node.
  NodeId addChosen(ValueType t);
  // root with the nodes of `with` (Chosen leaves) replaced, rebuilt through
  // make() (so simplified as any node is); kNoNode with *err on a width error.
  // O(nodes of root's cone).
  NodeId substitute(NodeId root, const std::unordered_map<NodeId, NodeId>& with, std::string* err);
  NodeId constInt(i128 v);
  NodeId constBool(bool b);
  NodeId constStr(const std::string& s);
  NodeId trueNode() { return constBool(true); }

  // Builds (or finds) op(args); `k` is the shift of Shl/Shr. On a width or type
  // error returns kNoNode and sets *err (type errors are the caller's to find
  // first; this checks only what it must to stay exact).
  NodeId make(Op op, std::vector<NodeId> args, std::string* err, int k = 0);
  // Conveniences for conditions (never fail on bools).
  NodeId mkAnd(std::vector<NodeId> args);
  NodeId mkOr(std::vector<NodeId> args);
  NodeId mkNot(NodeId a);

  const Node& node(NodeId id) const { return nodes_[id]; }
  size_t size() const { return nodes_.size(); }
  bool isConst(NodeId id) const { return nodes_[id].op == Op::Const; }
  // The constants true and false are one node each (hash-consing): an id compare,
  // not a load of the node, as the simplifier asks it of every conjunct.
  bool isTrue(NodeId id) const { return id == trueId_ && id != kNoNode; }
  bool isFalse(NodeId id) const { return id == falseId_ && id != kNoNode; }
  int inputCount() const { return inputs_; }
  int stateCount() const { return states_; }

  const std::string& stringOf(i128 id) const { return strings_[static_cast<size_t>(id)]; }
  size_t stringCount() const { return strings_.size(); }

  // Exact value of op on constant operand values (the evaluator's semantics):
  // the operator table's evaluation (ops.h).
  static i128 apply(Op op, const std::vector<i128>& a, i128 k, const ValueType& resultType);

  // S-expression text of a node, for `gapps reduce` and messages; `inputNames`
  // names the leaves: the inputs, then the states, then the fields
  // (Program::inputNames()).
  std::string print(NodeId id, const std::vector<std::string>& inputNames,
                    const std::unordered_map<NodeId, std::string>* named = nullptr) const;

private:
  NodeId intern(Node&& n);
  NodeId lookup(Op op, const NodeId* args, size_t n, i128 value) const;
  NodeId complementOf(NodeId a) const;
  NodeId findComplement(NodeId a) const;
  NodeId makeBoolNary(Op op, std::vector<NodeId> args);
  // make()'s rewrites and result types, by operator family (expr.cpp).
  std::optional<NodeId> intRule(Op op, const std::vector<NodeId>& args, const std::vector<ValueType>& t, int k,
                                std::string* err, ValueType* rt);
  std::optional<NodeId> boolRule(Op op, const std::vector<NodeId>& args, const std::vector<ValueType>& t,
                                 std::string* err, ValueType* rt);

  // The hash-consing table. A key is looked up as a KeyView over the caller's
  // operands (heterogeneous lookup), so that a lookup, which the simplifier makes
  // for every conjunct of every condition (complementOf), allocates nothing.
  struct KeyView {
    Op op;
    const NodeId* args;
    size_t n;
    i128 value;
  };
  struct Key {
    explicit Key(const KeyView& v) : op(v.op), args(v.args, v.args + v.n), value(v.value) {}
    Op op;
    std::vector<NodeId> args;
    i128 value;
    KeyView view() const { return {op, args.data(), args.size(), value}; }
  };
  struct KeyHash {
    using is_transparent = void;
    size_t operator()(const KeyView& k) const;
    size_t operator()(const Key& k) const { return (*this)(k.view()); }
  };
  struct KeyEq {
    using is_transparent = void;
    static bool same(const KeyView& a, const KeyView& b) {
      return a.op == b.op && a.value == b.value && a.n == b.n && std::equal(a.args, a.args + a.n, b.args);
    }
    bool operator()(const Key& a, const Key& b) const { return same(a.view(), b.view()); }
    bool operator()(const Key& a, const KeyView& b) const { return same(a.view(), b); }
    bool operator()(const KeyView& a, const Key& b) const { return same(a, b.view()); }
  };
  std::vector<Node> nodes_;
  std::vector<NodeId> complement_;  // per node: its complement, if made (complementOf)
  std::vector<uint32_t> mark_;      // per node: makeBoolNary's stamp when an operand
  std::vector<Op> ops_;             // per node: its op, packed (makeBoolNary reads it per operand)
  NodeId trueId_ = kNoNode, falseId_ = kNoNode;
  uint32_t stamp_ = 0;
  absl::flat_hash_map<Key, NodeId, KeyHash, KeyEq> table_;
  std::vector<std::string> strings_;
  std::unordered_map<std::string, i128> stringIds_;
  int inputs_ = 0;
  int states_ = 0;
  int chosen_ = 0;
};

}  // namespace gapps
