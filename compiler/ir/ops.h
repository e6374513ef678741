// The operators, defined once: the Rex operators of the source language (name,
// arity, how their operands are typed and lowered, the DAG operator they
// become) and the operators of the expression DAG (name, arity, evaluation).
//
// Read by the front end's arity checks (frontend/syntax.cpp), the Rex lowering
// (reduce/lower_rex.cpp), the DAG's printer and constant folding
// (ExprDag::print, ExprDag::apply) and, through apply, the evaluator's check
// (its inline switch is compared with apply case by case by the EvalFast unit
// test). The value ranges a DAG operator gives its result stay in
// ExprDag::make, next to the simplifications that depend on them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "support/int128.h"

namespace gapps {

// The operators of the expression DAG (expr.h).
enum class Op {
  Const, Input,
  Add, Sub, Neg, Mul, Abs, Min, Max, Shl, Shr,
  BitAnd, BitOr, BitXor, BitNot,
  Eq, Ne, Lt, Le,
  And, Or, Not, Xor,
  Mux,
  // A value chosen at run time by a product's part (a leaf, like an input):
  // the operand of a merger unit (Product::Merge). Never in a pair's
  // condition or action; value: its number, distinct per node.
  Chosen,
  // A state's current value (a leaf, like an input; LANGUAGE.md, "State");
  // value: the state's index in Module::states.
  State,
  // An action field as stored in this step (wrapped into its type, its
  // default where the chosen pair leaves it ⊥ or no pair applies), a leaf
  // read only by the next-state expressions (Program::next), which the
  // evaluator, the SMT encoding and a backend bind to the action; value: the
  // field's index. A string field's is its table index (an integer).
  Field,
};

struct OpInfo {
  Op op;
  const char* name;  // as `gapps reduce` prints it
  int arity;         // operands; -1: any number (and, or)
  // The exact value on constant operands a[0 .. n) (bools 0/1, strings their
  // id); k is the node's value field (the shift of shl/shr, bitnot's width).
  i128 (*eval)(const i128* a, size_t n, i128 k);
};
// The row of op. O(1).
const OpInfo& opInfo(Op op);
inline const char* opName(Op op) { return opInfo(op).name; }

// How a Rex operator's operands are typed and lowered (RexLowering).
enum class RexForm : uint8_t {
  IntFold,   // int operands, folded left: (+ a b c) = (+ (+ a b) c)
  Minus,     // (- a) is Neg, (- a b) is Sub
  IntOp,     // int operands, one DAG node: abs
  BitNot,    // one int operand; the DAG node's k is the width of a (uint N) input operand
  Shift,     // one int operand and a constant shift from 0 to 64
  Compare,   // two operands of one type, the literals 0/1 against a bool; `ordered`: ints only
  BoolNary,  // bool operands, any number: and, or
  BoolOp,    // bool operands, one DAG node: not, xor
  If,        // a bool condition and two branches of one type
};

struct RexOpInfo {
  const char* name;
  int minArgs, maxArgs;  // maxArgs -1: any
  RexForm form;
  Op op;                 // the DAG operator it lowers to
  bool ordered = false;  // Compare: integers only
  bool swapped = false;  // Compare: operands swapped (> is < with b, a)
};
// Every Rex operator, in the order of the language reference.
const std::vector<RexOpInfo>& rexOps();
// The operator named `name`, or nullptr. O(log operators).
const RexOpInfo* findRexOp(const std::string& name);

}  // namespace gapps
