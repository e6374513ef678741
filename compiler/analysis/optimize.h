// `-O`: the reduced program without the pairs `check` proves dead and without
// the condition conjuncts (prio guards above all) it proves implied.
//
//   pairs  c_0 -> a_0, ..., c_k = (and x_1 .. x_m) -> a_k, ...
//   drop pair k        when  c_k ∧ ¬c_0 ∧ … ∧ ¬c_{k-1}  is unsatisfiable
//   drop conjunct x_i  when  ¬c_0 ∧ … ∧ ¬c_{k-1} ∧ (the kept x_j, j ≠ i) → x_i
// (a condition that is not an `and` is one conjunct: it becomes true when the
// earlier pairs' failure implies it). Both keep, for every input, the chosen
// action and `error`: pair k is chosen exactly when ¬(c_0 ∨ … ∨ c_{k-1}) ∧ c_k,
// dropping an implied x_i leaves that set unchanged, and by induction on k the
// disjunction c_0 ∨ … ∨ c_{k-1} is unchanged too. Queries the time budget cuts
// short keep their pair or conjunct. Cost: one solver query per pair and one
// per conjunct, incremental (one solver for the whole program).
//
// A factored program (ir/program.h) is optimised on its tree, never expanded.
// Each block has a context X: true for the top block; for every part of a
// product at place k of a block with context X, X ∧ ¬valid(items before k) ∧
// cond (check.h defines valid and dom). The rules above hold within each
// block, the c_j being the valids of the block's earlier items, all under X:
//   drop pair k        when  X ∧ c_k ∧ ¬valid(earlier items)  is unsatisfiable
//   drop conjunct x_i  when  X ∧ ¬valid(earlier items) ∧ (the kept x_j) → x_i
// Under X each block keeps its first true item, so each part keeps its domain
// and chosen pair where its product can apply, and so the product its valid
// and chosen tuple. A part's context leaves out the other parts' domains (as
// `check` does not): a part's domain changes outside its context, so with
// sibling domains in each other's contexts two parts could each drop a
// conjunct on the strength of the other, which is unsound. A product with a
// part left empty never applies in its context and is dropped; product conds
// stay as they are. The result's pairs are renumbered depth first, its
// products and tree rebuilt.
#pragma once

#include <string>
#include <vector>

#include "analysis/check.h"
#include "ir/program.h"

namespace gapps {

struct OptimizeReport {
  std::vector<size_t> droppedPairs;     // indices in the original program (with those of dropped products)
  std::vector<size_t> droppedProducts;  // original product indices: a part of it had no pair left
  struct Conjunct {
    size_t pair;  // index in the original program
    NodeId node;  // the conjunct (a node of both programs' DAGs)
  };
  std::vector<Conjunct> droppedConjuncts;
  std::vector<int> newIndex;  // original pair -> its index in the result, -1 if dropped
  int queries = 0;
  int unknowns = 0;
  // Operator nodes (not constants or inputs) the conditions use, before and
  // after: a first measure of the logic saved, before synthesis counts cells.
  size_t condNodesBefore = 0, condNodesAfter = 0;
};

// The number of distinct operator nodes reachable from the pairs' and products' conditions.
size_t conditionNodeCount(const Program& p);

// The optimised program: a copy of `p` whose DAG has the new conditions added.
Program optimizeProgram(const Program& p, const CheckOptions& o, OptimizeReport* report = nullptr);

// What -O removed, one line per pair and conjunct, then a summary line.
std::string formatOptimizeReport(const Program& original, const OptimizeReport& r);

}  // namespace gapps
