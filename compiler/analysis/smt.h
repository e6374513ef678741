// The exact meaning of ExprDag nodes as Z3 bit-vector and Boolean terms.
//
// This is the only header that includes Z3; `check` and `-O` (check.cpp,
// optimize.cpp) are built on it and the rest of the compiler never sees Z3.
// TreeTerms (below) is a factored program's tree in the same terms.
//
// Encoding, exact under the integer semantics of LANGUAGE.md (ExprDag::apply):
//   bool node            -> a Z3 Bool
//   int node, range R    -> a bit-vector of reprWidth(R) = the two's complement
//                           width of R (an unsigned 64-bit range takes 65 bits),
//                           holding the mathematical value exactly
//   string node          -> a 32-bit vector holding the string's global id
//   input (int N)/(uint N) -> a variable of N bits, sign/zero-extended
//   state                -> the same, a variable of its type (free: any state;
//                           reach.cpp ties each step's to the step before)
//   field leaf (Op::Field) -> bound to the field's stored value (OutputTerms)
// Each integer operation sign-extends its operands to a working width W at least
// as large as every operand's and the result's representation, computes there,
// and truncates to the result's width. That is exact: + - * neg are ring
// operations modulo 2^W and the true result fits in W bits; bitand/bitor/bitxor
// commute with sign extension; comparisons, min, max, abs and if are exact on
// exactly represented operands; shl and shr are concatenation with zeros and
// bit extraction with sign extension (shr is floor division by 2^k, as the
// evaluator's arithmetic shift); bitnot is ~ on W bits (-a-1), or, of a
// (uint N) input, the subtraction 2^N-1-a. Cost: one Z3 term per node, memoised, so linear in the DAG.
#pragma once

#include <z3++.h>

#include <optional>
#include <string>
#include <vector>

#include "ir/program.h"

namespace gapps {

// Width of the exact two's complement representation of a range (1..65).
int reprWidth(const ValueType& t);

// The leaf variables of a module, shared by every encoder in one context (so
// that two programs over the same inputs can be compared): its inputs, then
// its states (the order of an evaluator's vector, eval.h), each the Bool or
// N-bit vector named after it, with `suffix` (a step of an unrolling: "@3").
std::vector<z3::expr> makeInputVars(z3::context& ctx, const Module& m, const std::string& suffix = "");

class SmtEncoder {
public:
  SmtEncoder(z3::context& ctx, const ExprDag& dag, std::vector<z3::expr> inputs);

  // A bool node as a Z3 Bool.
  z3::expr boolean(NodeId n);
  // An int node as a bit-vector of reprWidth(its type) bits; a string node as
  // its 32-bit global id.
  z3::expr value(NodeId n);
  // An int node sign-extended (or truncated) to w bits.
  z3::expr valueAt(NodeId n, int w);
  // The value stored in field f of `p` when it is given node a (a == kNoNode:
  // the field's default): an int field's width in bits (wrapped, as a store
  // wraps), a bool field's Bool, a string field's table index (32 bits).
  // `p.dag` must be the DAG this encoder encodes.
  z3::expr stored(const Program& p, size_t f, NodeId a);
  // An Op::Chosen or Op::Field leaf (a merger unit's operand, a field as
  // stored) stands for e: a Bool, or a bit-vector of reprWidth(its type).
  // Before any node above it is encoded.
  void bind(NodeId leaf, z3::expr e);
  bool bound(NodeId leaf) const {
    return static_cast<size_t>(leaf) < memo_.size() && memo_[static_cast<size_t>(leaf)].has_value();
  }
  // The integer v as a w-bit vector.
  z3::expr constAt(i128 v, int w) { return bvConst(v, w); }

  // The value of leaf i in a model (bools 0/1), as the evaluator takes it:
  // input i, or past the inputs a state.
  i128 inputValue(const z3::model& m, size_t i) const;
  std::vector<i128> inputVector(const z3::model& m) const;

  z3::context& context() const { return ctx_; }
  static constexpr int kStrWidth = 32;

private:
  z3::expr encode(NodeId n);
  z3::expr bvConst(i128 v, int w);

  z3::context& ctx_;
  const ExprDag& dag_;
  std::vector<z3::expr> inputs_;
  std::vector<std::optional<z3::expr>> memo_;  // grows with the DAG (optimize adds nodes)
};

// s.check(assumptions), counting the query, and the answer if it is unknown;
// a solver exception (a resource limit it raises instead of answering) is an
// unknown too. Every analysis asks through it.
z3::check_result checkCounted(z3::solver& s, const z3::expr_vector& assumptions, int& queries, int& unknowns);

// Sign-extends or truncates a bit-vector of `from` bits to `to` bits.
z3::expr resizeBv(const z3::expr& e, int from, int to);

// The program's tree (ir/program.h, Block/Item/Product) as Z3 Bools, without
// expanding a product:
//   valid(pair)    = its condition
//   valid(product) = its cond ∧ dom(P1) ∧ … ∧ dom(Pn)
//   dom(block)     = valid(item 1) ∨ … ∨ valid(item m)
// An item is true in a situation when it gives a pair there; the block's first
// true item is its chosen one (eval.cpp, chooseBlock). Each term is built once
// and shared, so the formulas are linear in the tree, not in the flat program.
class TreeTerms {
public:
  // `p.dag` must be the DAG `enc` encodes (or a prefix of it: -O appends).
  TreeTerms(SmtEncoder& enc, const Program& p);
  z3::expr valid(const Item& it);
  z3::expr dom(const Block& b);
  // dom of part m of product k, memoised.
  z3::expr partDom(size_t k, size_t m);
  // The top block: Program::topBlock(), kept (a flat program's is made here).
  const Block& top() const { return top_; }

private:
  SmtEncoder& enc_;
  const Program& p_;
  Block top_;
  std::vector<std::optional<z3::expr>> productValid_;
  std::vector<std::vector<std::optional<z3::expr>>> partDom_;
};

// What one step of a program outputs, in the terms of one encoder (its
// inputs and states): `error`, each field as stored, which pair the tree
// chooses, and each state's next value. A block's outputs are an ite over
// its items, the first true one's; a pair's field is its stored action or
// the default, a product's the first part (in order) whose chosen pair sets
// the field, else the default (eval.cpp, runTree), or its merger unit's value
// over the parts' exact values. Where a part's value is merged, a "set" Bool
// beside it says whether the chosen pair sets the field, selected like the
// value. `error` is ¬dom(top). One term per item, block and field: linear in
// the tree (equivalent.cpp, reach.cpp).
class OutputTerms {
public:
  OutputTerms(z3::context& ctx, SmtEncoder& enc, const Program& p);
  z3::expr error();
  // Field f as stored: an int field's width in bits, a bool's Bool, a string's table index (32 bits).
  z3::expr field(size_t f);
  // error, then every field's stored value.
  z3::expr_vector all();
  // Per pair (Program::pairs): the term that the tree chooses it, as
  // check.h defines it (R ∧ c ∧ ¬valid(the earlier items of its block)).
  const std::vector<z3::expr>& chosen();
  // Each state's next value stored into its type (the Op::Field leaves bound
  // to the fields first): an int state's width in bits, a bool's Bool.
  std::vector<z3::expr> next();

private:
  z3::expr block(const Block& b, size_t f, std::optional<z3::expr>* set, int exactW = 0);
  z3::expr dflt(size_t f, int exactW);
  z3::expr value(NodeId a, size_t f, int exactW);
  z3::expr item(const Item& it, size_t f, std::optional<z3::expr>* set, int exactW);
  void chooseIn(const Block& b, const z3::expr& ctx);

  z3::context& ctx_;
  SmtEncoder& enc_;
  const Program& p_;
  TreeTerms tree_;
  std::vector<std::optional<z3::expr>> fields_;
  std::vector<z3::expr> chosen_;
};

}  // namespace gapps
