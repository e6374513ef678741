// The reduction's final lowering, a component of its own that the Reducer
// calls once the top goal is evaluated: every pair of the top goal's sequence
// resolved under its bindings, its condition and actions lowered to the
// expression DAG (through the reduction's RexLowering, whose caches the goal
// evaluation filled), false pairs dropped, the products with their parts and
// merger units built, the string tables of the fields, then each state's
// defnext, lowered in the Rex lowering's next-state mode (finish.cpp).
// Internal to compiler/reduce/.
//
// Its state is its own: the lowerings of the conditions above the pairs being
// finished, the values already warned of, each field's range, the block being
// filled. It reads the goal reduction's results (the sequences, the products'
// records), never its state.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <absl/container/flat_hash_map.h>
#include <absl/container/flat_hash_set.h>

#include "ir/program.h"
#include "reduce/conditions.h"
#include "reduce/goal_text.h"
#include "reduce/lower_rex.h"
#include "reduce/pairs.h"

namespace gapps::reduction {

// Thrown to stop the reduction once a limit is passed (reported first).
struct LimitError {};

// The message of a term grown past the limits of term.h in `where`.
std::string termGrowthMessage(const std::string& where);
// A defmerge or defmergeability body with its two operands bound (the caller
// checks the terms' growth).
const Term* instantiateMerge(TermArena& terms, const MergeDef& d, const Term* a, const Term* b);

class Finisher {
public:
  Finisher(const Module& mod, Program& prog, RexLowering& lower, TermArena& terms, DiagEngine& diags,
           const GoalTexts& texts);
  Finisher(const Finisher&) = delete;
  Finisher& operator=(const Finisher&) = delete;

  // The program: the pairs of the top goal's sequence in order, each lowered,
  // then the string tables, then the states' next values.
  void finish(const Seq& top);

private:
  NodeId lowerCond(const CondNode* c, Env env, bool real);
  // Lowers the operands of the and-tree at c, left to right, onto opsStack_.
  // Stops at the first error or false operand: returns false with *stop set to it.
  bool collectAnd(const CondNode* c, Env env, bool real, NodeId* stop);
  // One operand of an and-tree: an And is opened unless it is ground and already lowered.
  bool pushOperand(const CondNode* k, Env env, bool real, NodeId* stop);
  // The conjunction of the operands on opsStack_ above `at`, popped; `stop` if
  // collecting them stopped.
  NodeId popAnd(size_t at, bool ok, NodeId stop);
  NodeId lowerCondUncached(const CondNode* c, Env env, bool real);
  NodeId lowerTerm(const Term* t, Env env, bool isBool);
  inline NodeId lowerAction(const Term* t, Env env, size_t field);
  // The text of a pair's goal and its head (Origin::head), made once per goal term.
  const std::pair<std::string, std::string>& originText(const Term* goal);
  // The conditions of the Wraps above the part of the sequence being finished,
  // outermost first, and the lowerings of their longest prefix of ground leaves
  // that lowered to neither false nor an error. Every pair below shares that
  // prefix: a pair under k Wraps copies it (O(k) words) rather than making k
  // calls.
  struct WrapStack {
    std::vector<const CondNode*> conds;
    std::vector<NodeId> lowered;  // of conds[0 .. lowered.size())
    void push(const CondNode* c) { conds.push_back(c); }
    void pop() {
      conds.pop_back();
      if (lowered.size() > conds.size()) lowered.pop_back();
    }
  };
  void finishSeq(const SeqNode& s, WrapStack& wraps);
  // The lowered condition of p under the Wraps w1..wk: what lowerCond gives for
  // the tree conj(w1, conj(w2, .. conj(wk, p.cond))) that materialize would
  // build, in the same order of lowering, without building it: O(k + p's tree).
  NodeId lowerUnder(WrapStack& w, const RawPair& p);
  // One pair of the program, its condition c lowered: dropped if c is false or
  // something in it could not be lowered (reported there).
  void finishPair(const RawPair& p, NodeId c);
  // A product of the program, its outer condition c lowered: each part a
  // block of its own; dropped with its pairs if c is false or a part is empty.
  void finishProduct(const RawPair& it, NodeId c);
  bool buildMerges(Product& pd, const OriginRec* orig);
  // A merge body over two operands, its growth checked.
  const Term* mergeBody(const MergeDef& d, const Term* a, const Term* b);
  // The origin of a pair or product of the program: its goal's text and head.
  Origin originOf(const RawPair& p);
  // Each string field's table: its default first, then the strings its actions
  // can take, in order of their first appearance in the source.
  void buildStringTables();
  // Each state's defnext lowered to Program::next, in the Rex lowering's
  // next-state mode (a string field's table is known by then); a value that
  // does not fit the state warned of as at a field's store.
  void finishStates();
  // The warning of a store that wraps: `value` (the value, the next value)
  // r in [vt.lo, vt.hi] into the `into` (field, state) `name` of type `type`.
  void warnStore(const Term* r, const ValueType& vt, const char* value, const char* into, const std::string& name,
                 const TypeSpec& type);
  // Stops once a term has grown past the limits of term.h (O(1) unless it
  // stops); the goals are reduced by now, so the message has no chain of goals.
  void checkGrowth(Loc at, const char* what) {
    if (terms_.overflowed()) growthError(at, what);
  }
  [[noreturn]] void growthError(Loc at, const char* what);

  const Module& mod_;
  Program& prog_;
  RexLowering& lower_;
  TermArena& terms_;
  DiagEngine& diags_;
  const GoalTexts& texts_;
  absl::flat_hash_map<const Term*, std::pair<std::string, std::string>> originText_;  // goal -> (text, head)
  absl::flat_hash_set<std::pair<const Term*, size_t>> fitWarned_;  // (value, field) warned of in lowerAction
  std::vector<ValueType> fieldTypes_;  // each field's range, made once (lowerAction asks per pair and field)
  std::vector<NodeId> opsStack_;  // collectAnd's operands, a stack of nested lowerings
  Block* block_ = nullptr;  // the block finish() is filling
};

}  // namespace gapps::reduction
