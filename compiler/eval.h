// The reference evaluator: the reduced program run on one input vector.
//
// This is the meaning every circuit is checked against (co-simulation links it):
// the output is the action of the first pair whose condition is true, ⊥ fields
// and the no-pair case taking the field defaults, values stored modulo 2^width
// into their field's type; `error` is true when no condition is true.
#pragma once

#include <string>
#include <vector>

#include "program.h"

namespace gapps {

struct EvalResult {
  std::vector<i128> fields;  // int: the stored value; bool: 0/1; string: index in the field's table
  int pair = -1;             // chosen pair, -1 if none
  bool error = false;
};

class Evaluator {
public:
  explicit Evaluator(const Program& p);
  // inputs[i]: the value of input i (bools 0/1), within its declared type.
  EvalResult run(const std::vector<i128>& inputs);
  // The value of any node after the last run() (for diagnostics and `check`).
  i128 value(NodeId n) const { return values_[static_cast<size_t>(n)]; }
  // A field value as text: decimal, true/false, or a quoted string.
  std::string format(size_t field, i128 v) const;

private:
  // One node the pairs need, other than a constant (constants are stored once,
  // by the constructor), with what run() needs of it gathered when the
  // evaluator is made: per vector and node this saves the walk to the DAG's
  // Node and a copy of every operand's ValueType (two i128 each): the
  // evaluator alone runs 1.4x (diff_drive) to 1.7x (1000 generated pairs)
  // faster for it (`gapps cosim --only evaluator`, the same checksums).
  // Memory: a Step, plus an operand id and a ValueType per operand.
  struct Step {
    NodeId id;
    Op op;
    uint32_t firstArg, argCount;  // operands: args_[firstArg .. firstArg + argCount)
    i128 k;                       // Node::value (Input: the input's index; Shl/Shr: the shift)
    ValueType type;
    std::vector<ValueType> argTypes;
  };

  const Program& p_;
  std::vector<Step> steps_;  // the needed nodes, in topological order
  std::vector<NodeId> args_;
  std::vector<i128> operands_;  // scratch for ExprDag::apply
  std::vector<i128> values_;
};

// Parses an input value given on the command line or in a CSV cell: a decimal
// or #x/#b integer for int inputs, true/false (or 1/0) for bools. Returns an
// error message, empty on success; checks the declared range.
std::string parseInputValue(const InputDecl& in, const std::string& text, i128* out);

}  // namespace gapps
