// The program IR: the reduced program, an ordered list of condition-action pairs.
//
// This is what every later phase consumes: the evaluator (eval.h), the Verilog
// backend, the co-simulation harness and `gapps check`. Conditions and actions
// are nodes of the program's ExprDag; kNoNode in an action is ⊥ (the field keeps
// its default). Each pair knows where it came from: the goal being reduced by
// the innermost rule, and the form (a `do`, or the `and` that merged it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ir/expr.h"
#include "ir/module.h"

namespace gapps {

struct Origin {
  std::string goal;  // the goal the innermost rule was reducing, e.g. "(ach (at door1))", or "top-goal"
  Loc ruleLoc;       // that rule's defgoalr (invalid for the top goal)
  Loc formLoc;       // the `do` or `and` form that made the pair
  // The goal's kind and functor, "ach_at" for (ach (at door1)), the conjuncts of
  // a conjunctive head joined by "_and_", "top" for the top goal: what the
  // pair's Verilog wire names say (pairGoalStem legalizes it).
  std::string head;
};

struct Pair {
  NodeId cond;
  std::vector<NodeId> action;  // one per field; kNoNode: ⊥
  Origin origin;
};

// A goal that reduced to the empty program (no rule matched, or every
// combination was unmergeable): `gapps check` reports these.
struct EmptyGoal {
  std::string goal;
  Loc loc;
  bool noRule;  // true: no rule matched; false: its rules gave no pair
};

struct Program {
  std::shared_ptr<const Module> module;
  ExprDag dag;
  std::vector<Pair> pairs;
  std::vector<EmptyGoal> emptyGoals;
  // Per field: the string table (index 0 is the default); empty for other types.
  std::vector<std::vector<std::string>> stringTables;

  const std::vector<FieldDecl>& fields() const { return module->fields; }
  const std::vector<InputDecl>& inputs() const { return module->inputs; }
  std::vector<std::string> inputNames() const;
  // Index of a string in a field's table, -1 if absent.
  int stringIndex(size_t field, const std::string& s) const;
};

// `gapps reduce` output: one line per pair (index, condition, action, origin),
// then "N pairs". Subexpressions used more than once and larger than a few
// symbols are printed once as `tK = ...` before the pairs, so the text stays
// linear in the size of the DAG.
std::string printProgram(const Program& p, const SourceManager& sm);

}  // namespace gapps
