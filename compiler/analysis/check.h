// `gapps check`: what an SMT solver can prove about a reduced program.
//
// Three analyses, on the exact bit-vector meaning of the conditions over the
// declared input types (smt.h), decided by Z3:
//   completeness  the program strongly satisfies its goal when some condition
//                 holds for every input, so that `error` is never 1; if not, a
//                 counterexample input vector, replayed through the evaluator;
//   dead pairs    a pair that can never be chosen: its condition is
//                 unsatisfiable, or every input satisfying it satisfies an
//                 earlier pair's (the selector takes the first true pair); the
//                 live pairs get a witness vector, also replayed;
//   empty goals   goals that reduced to nothing (Program::emptyGoals).
// A factored program (ir/program.h) is analysed on its tree, never expanded:
//   valid(pair) = c, valid(product) = cond ∧ dom(P1) ∧ … ∧ dom(Pn),
//   dom(block) = ∨ valid(its items)
//   complete      iff dom(top) holds for every input (`error` = ¬dom(top));
//   chosen        a pair at place k of a block whose context is R is chosen iff
//                 R ∧ c ∧ ¬valid(the block's items before k); R is true for the
//                 top block, and for part Pm of a product at place k of a block
//                 with context R it is R ∧ ¬valid(items before k) ∧ cond ∧
//                 dom(Pj) for every other part j: exactly where the evaluator
//                 (eval.cpp, chooseBlock) takes that part's first true pair;
//   dead          so a pair is dead when that is unsatisfiable; its shadowers
//                 are earlier items of its own block (pairs or products). A
//                 flat program is one block with R true: the rules above.
// A program with state (LANGUAGE.md, "State") is decided over the steps
// reachable from reset instead (reach.cpp): completeness is `error` = 0 in
// every step of every input sequence from reset, by k-induction (the base
// case from reset, the step with the simple-path constraint, k = 0 ..
// --depth); a pair is dead where no reachable step chooses it. The answer
// over any state (the analysis above, the states free inputs) is given
// beside it, and is the answer with --any-state.
// Every query has a time budget; one that runs out is "unknown", never a hang.
// The solver's answers are checked where they can be: each model (counterexample
// or witness) is run through the reference evaluator, and a disagreement is
// reported as an internal error rather than trusted.
//
// This header does not include Z3: the rest of the compiler only sees results.
#pragma once

#include <string>
#include <vector>

#include "ir/program.h"
#include "support/source.h"

namespace gapps {

struct CheckOptions {
  unsigned timeoutMs = 10000;  // per solver query; 0: no limit
  // A program with state: the largest k of the k-induction (--depth), and
  // --any-state: decide over any state (states as free inputs) instead.
  int depth = 20;
  bool anyState = false;
};

enum class Verdict { Holds, Fails, Unknown };

enum class PairStatus {
  Live,      // some input chooses it (witness)
  Unsat,     // its condition is never true
  Shadowed,  // whenever it is true, an earlier pair is true
  Dead,      // one of the two, not analysed further (many dead pairs: see check.cpp, kExplain)
  Unknown,   // the budget ran out (with state: or neither reached nor proven unreached within --depth)
  Unreached, // with state: some state chooses it, no step reachable from reset does (ReachCheck)
};

struct PairCheck {
  PairStatus status = PairStatus::Unknown;
  // Shadowed: earlier items of its block that together cover it, the pairs
  // and the products among them (both empty: not explained).
  std::vector<size_t> shadowers;
  std::vector<size_t> shadowerProducts;
  std::vector<i128> witness;  // Live: an input vector whose EvalResult::chosen holds it
  int product = -1;           // the innermost product it is in a part of; -1: the top block
};

// A program with state, decided over the steps reachable from reset (reach.cpp).
struct ReachCheck {
  bool done = false;  // the program has state and --any-state was not given
  int depth = 0;      // the largest k searched
  int provedAt = -1;  // complete Holds: the k at which the induction step closed
  // complete Fails: the steps from reset to the first with `error` = 1, each
  // step's inputs and its state (replayed through the evaluator).
  std::vector<std::vector<i128>> inputs, states;
  // The answer over any state (the states free inputs), given beside.
  Verdict anyState = Verdict::Unknown;
  std::vector<i128> anyStateCounterexample;  // its inputs, then its states
  std::vector<int> unreachedAt;  // per pair: Unreached, the k that closed; else -1
  std::vector<int> witnessSteps;  // per pair: the steps from reset of a witness that chooses it; 0 none
  bool outOfTime = false;         // a base-case query ran out of its budget: no induction rested on it
  int queries = 0;
};

struct CheckResult {
  Verdict complete = Verdict::Unknown;  // Holds: `error` is never 1
  std::vector<i128> counterexample;     // Fails: no condition holds for these inputs (and states, if free)
  ReachCheck reach;
  std::vector<PairCheck> pairs;
  std::vector<EmptyGoal> emptyGoals;        // deduplicated, in source order
  std::vector<std::string> internalErrors;  // the evaluator contradicted the solver: a bug in gapps
  int queries = 0;
  int unknowns = 0;
  double seconds = 0;

  size_t deadCount() const;
  // Anything `--strict` fails on: incompleteness, dead pairs, empty goals, unknowns.
  bool anyFinding() const;
};

CheckResult checkProgram(const Program& p, const CheckOptions& o);

// The report `gapps check` prints: one `file:line:col: kind: message` line per
// finding (with `note:` lines), then a summary line.
std::string formatCheck(const Program& p, const SourceManager& sm, const CheckResult& r);

// "name=value name=value ..." for an input vector (its inputs, then any states).
std::string formatInputs(const Program& p, const std::vector<i128>& in);

// Over the steps reachable from reset (reach.cpp): r holds the answer over any
// state (checkProgram's); this sets r.complete, the pairs some state chooses
// and no reachable step does, and r.reach. Cost: O(depth) unrolled frames of
// the core in two solvers, a query per depth and property (error, each
// pair), plus one per witness found.
void checkReachable(const Program& p, const CheckOptions& o, CheckResult& r);

// Formal equivalence of two programs over the same module (same inputs and
// fields): for every input vector, the same stored field values and the same
// `error` (and with state, for every state, the same next states). Fails comes with a distinguishing input vector. Each program is
// encoded on its tree (equivalent.cpp): a block's outputs an ite over its
// items, a product's field the first part's (in order) whose chosen pair sets
// it, else the default; `error` ¬dom(top). So a factored program can be proved
// equal to its flat one (--no-factor) in formulas linear in the tree.
struct EquivResult {
  Verdict equal = Verdict::Unknown;
  std::vector<i128> counterexample;
};
EquivResult checkEquivalent(const Program& a, const Program& b, const CheckOptions& o);

// The version of the solver, for reports.
std::string solverVersion();

}  // namespace gapps
