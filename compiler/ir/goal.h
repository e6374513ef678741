// The typed goal IR: a goal is a tree of a closed set of forms (do, ach, maint,
// and, or, not, if, prio, prio-and), built by the front end and by the reducer.
//
// Goal nodes are immutable and arena-owned, like terms (term.h). The parts that
// are compile-time data stay Terms: a do's value, an if's condition, and an
// ach/maint goal as the whole term (ach PAT [ARGS]), which the reducer unifies
// with rule heads, memoizes by value and prints in messages. Each node caches
// whether it is ground (no variables anywhere below), so instantiating a rule
// body shares its ground subtrees and rebuilds only the variable-holding spine.
// It also caches the depth and size the goal has written as a term, which the
// growth limits of term.h are applied to (a rule body is checked as the term
// it is in the source: the limits, and so the messages, are the same as when
// goals were terms).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/term.h"
#include "support/arena.h"
#include "support/source.h"

namespace gapps {

enum class GoalForm : uint8_t { Do, Ach, Maint, And, Or, Not, If, Prio, PrioAnd };
constexpr size_t kGoalFormCount = 9;

// The form's name as it is written: "do", "ach", ..., "prio-and".
const char* goalFormName(GoalForm f);
// The form a name is written as (a term's head symbol), if any.
std::optional<GoalForm> goalFormOf(const std::string& name);

struct Goal {
  GoalForm form = GoalForm::Do;
  bool ground = true;
  uint32_t field = 0;  // Do: the index of the field set
  uint32_t nkids = 0;
  int depth = 1;           // as a term (term.h): what the growth limits check
  uint32_t treeSize = 1;   // as a term, saturating
  Loc loc;
  // Do: the value (a Rex term); Ach/Maint: the goal (ach PAT [ARGS]); If: the
  // condition (a Rex term); otherwise null.
  const Term* term = nullptr;
  // And: 2; Or, Prio, PrioAnd: 1 or more; Not: 1; If: then [else].
  const Goal* const* kids = nullptr;

  const Goal* const* begin() const { return kids; }
  const Goal* const* end() const { return kids + nkids; }
  const Goal* operator[](size_t i) const { return kids[i]; }
  bool isAchMaint() const { return form == GoalForm::Ach || form == GoalForm::Maint; }
  // Ach/Maint: the pattern and the square list of Rex arguments.
  const Term* pattern() const { return term->kids[1]; }
  const Term* args() const { return term->kids[2]; }
  // If: the branches; elseGoal() is null for (if c A).
  const Goal* thenGoal() const { return kids[0]; }
  const Goal* elseGoal() const { return nkids > 1 ? kids[1] : nullptr; }
};

// Makes goal nodes. A node made while the term arena checks growth (the
// reduction, term.h) is checked as the term it stands for: O(children) a node.
class GoalArena {
public:
  GoalArena() = default;
  GoalArena(const GoalArena&) = delete;
  GoalArena& operator=(const GoalArena&) = delete;

  const Goal* doGoal(uint32_t field, const Term* value, Loc loc, TermArena& terms);
  // `goal` is the term (ach PAT [ARGS]) or (maint PAT [ARGS]); the node has its location.
  const Goal* achGoal(bool maint, const Term* goal, TermArena& terms);
  const Goal* ifGoal(const Term* cond, const Goal* then, const Goal* els, Loc loc, TermArena& terms);
  // And (2 children), Or, Not (1), Prio, PrioAnd.
  const Goal* node(GoalForm f, const Goal* const* kids, size_t n, Loc loc, TermArena& terms);
  const Goal* node(GoalForm f, std::initializer_list<const Goal*> kids, Loc loc, TermArena& terms) {
    return node(f, kids.begin(), kids.size(), loc, terms);
  }

  // g with its template variables v renamed to base+v and resolved under env
  // (TermArena::instantiateResolved on each of its terms, in the order they are
  // written; env null: only renamed). A ground node is returned itself, so
  // only the variable-holding spine is rebuilt: O(that spine plus its terms).
  const Goal* instantiate(const Goal* g, int base, Env env, TermArena& terms);

  // The goal (not g) pushed one level inward, as LANGUAGE.md fixes it: De
  // Morgan on and/or, (not (if c A B)) = (if c (not A) (not B)), (not (not G))
  // = G, ach P = maint (not P) and back (a double not in P cancels). nullptr
  // where it has none: do (the empty program), prio and prio-and (an error).
  // Each node made has the location of the goal it negates. O(children).
  const Goal* negate(const Goal* g, TermArena& terms);

private:
  const Goal* finish(Goal&& g, const Goal* const* kids, size_t n, TermArena& terms);
  ArrayArena<Goal> nodes_;
  ArrayArena<const Goal*> kids_;
  // instantiate() gathers a node's new children here (a stack shared by the
  // recursion, addressed by index), not in a vector per node.
  std::vector<const Goal*> scratch_;
};

// The goal as the term it stands for prints: (do 2 x), (ach P []), (if c A B).
// `limit`: the text may stop once it is longer than that (O(limit)).
std::string toString(const Goal* g, size_t limit = SIZE_MAX);
// The goal as the user wrote it: (ach P) for an ach without Rex arguments, at
// any depth of and, or, not, prio and prio-and (an if or do prints as its term,
// a do's field by its name when fieldNames are given, else by its index).
std::string goalText(const Goal* g, size_t limit = SIZE_MAX, const std::vector<std::string>* fieldNames = nullptr);

}  // namespace gapps
