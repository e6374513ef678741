// The program IR: the reduced program, an ordered list of condition-action pairs.
//
// This is what every later phase consumes: the evaluator (eval.h), the Verilog
// backend, the co-simulation harness and `gapps check`. Conditions and actions
// are nodes of the program's ExprDag; kNoNode in an action is ⊥ (the field keeps
// its default). Each pair knows where it came from: the goal being reduced by
// the innermost rule, and the form (a `do`, or the `and` that merged it).
#pragma once

#include <cstdint>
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

// A goal that reduced to the empty program (no rule matched, its rules gave
// no pair, or an `and` every combination of which was unmergeable): `gapps
// check` reports these.
struct EmptyGoal {
  std::string goal;
  Loc loc;
  bool noRule;  // true: no rule matched; false: its rules gave no pair
  std::string why = {};  // an `and`: the fields on which no combination merged, "" for the others
};

// The program as a tree (LANGUAGE.md, "Independent conjunctions"): a sequence
// of items, each a pair or a product of independent parts, every part a
// sequence of its own. A product's first true pair is the tuple of its parts'
// first true pairs, its action theirs merged field by field (⊥ takes the
// other part; where several set a field, the first part's value: they are
// identical, or the field's mergeability is the constant true and the merge
// the default). The flat program, every combination in LANGUAGE.md's order,
// stays the meaning (ir/flatten.h expands it); the tree is linear in the
// parts where the flat list is their product.
struct Item {
  enum Kind : uint8_t { PairItem, ProductItem } kind = PairItem;
  uint32_t index = 0;  // into Program::pairs or Program::products
};
struct Block {
  std::vector<Item> items;
};
// A merger unit: a field with a `defmerge` that several parts may set
// (its mergeability the constant true, so no pair is dropped and no test
// couples the parts). Its value is the merge folded left over the parts that
// set it, in part order, as the flat program merges the conjuncts' values:
// acc := part's value where acc is unset, merge(acc, value) where both are.
// Values are exact here (the field's store wraps only the result).
struct Merge {
  size_t field = 0;
  // Per part: an Op::Chosen leaf, the part's chosen pair's exact value of
  // the field (its default if the pair leaves it ⊥), and whether it sets it
  // (an Op::Chosen bool, or the constant true where every pair of the part
  // sets it); kNoNode both for a part that never sets the field.
  std::vector<NodeId> value, set;
  NodeId out = kNoNode;  // the merged value, a node over those leaves
};

struct Product {
  NodeId cond = kNoNode;     // conjoined outside the parts: the `if` conditions and prio guards above it
  std::vector<Block> parts;  // two or more, none empty
  Origin origin;             // the `and` that made it
  std::vector<Merge> merges;  // by field, ascending
  const Merge* mergeOf(size_t f) const {
    for (const Merge& m : merges)
      if (m.field == f) return &m;
    return nullptr;
  }
};

struct Program {
  std::shared_ptr<const Module> module;
  ExprDag dag;
  // Every pair. A flat program (no products) is these in priority order; a
  // factored one numbers them depth first along `top`.
  std::vector<Pair> pairs;
  std::vector<Product> products;  // depth first along `top`, a product before those in its parts
  Block top;                      // the tree; empty (unused) when there are no products
  std::vector<EmptyGoal> emptyGoals;
  // Per field: the string table (index 0 is the default); empty for other types.
  std::vector<std::vector<std::string>> stringTables;
  // Per state (Module::states): its defnext, the node of its value in the
  // next step, over the inputs, the states (Op::State) and the action as
  // stored (Op::Field). Exact: storing it wraps it into the state's type, as
  // a field's store does. Empty for a program without state.
  std::vector<NodeId> next;

  const std::vector<FieldDecl>& fields() const { return module->fields; }
  const std::vector<InputDecl>& inputs() const { return module->inputs; }
  const std::vector<StateDecl>& states() const { return module->states; }
  bool hasState() const { return !module->states.empty(); }
  // The names of the DAG's leaves, as ExprDag::print takes them: the inputs,
  // then the states, then the fields (a program without state: its inputs,
  // then its fields).
  std::vector<std::string> inputNames() const;
  // Some `and` was kept as a product; else the pairs are the program, in order.
  bool factored() const { return !products.empty(); }
  // The tree: `top`, or for a flat program one item per pair.
  Block topBlock() const;
  // Index of a string in a field's table, -1 if absent.
  int stringIndex(size_t field, const std::string& s) const;
};

// `gapps reduce` output: one line per pair (index, condition, action, origin),
// then "N pairs". Subexpressions used more than once and larger than a few
// symbols are printed once as `tK = ...` before the pairs, so the text stays
// linear in the size of the DAG.
// A factored program prints its tree: a product as a group `[*k] product of N
// parts (F flat pairs)` with each part's items indented below it, then its
// merger units (`merge FIELD = ...` over `partK.FIELD` leaves). A program
// with state then prints a line per state, `next NAME = EXPR`, its defnext.
// A pair shows the fields it sets; with allFields, every field (`_` for ⊥).
struct PrintOptions {
  bool allFields = false;
};
std::string printProgram(const Program& p, const SourceManager& sm, const PrintOptions& opts = {});

// The number of pairs of the flat program of a block, item or product: sums
// and products, saturating at UINT64_MAX (a 30-way product of 4 is 2^60).
uint64_t flatCount(const Program& p, const Block& b);
uint64_t flatCount(const Program& p, const Item& it);

// Per field: some pair of block b (at any depth) sets it. O(pairs of b x fields).
std::vector<char> fieldsSetIn(const Program& p, const Block& b);
// Every pair the block can choose sets field f (so its "set" bit is the constant 1).
bool alwaysSets(const Program& p, const Block& b, size_t f);
// The range of field f's exact value over block b's pairs (at any depth): their
// values, merged values, and the default where a pair leaves it ⊥. Int fields.
ValueType exactRange(const Program& p, const Block& b, size_t f);

}  // namespace gapps
