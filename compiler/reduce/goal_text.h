// The text of goal terms, for messages and for the origins of pairs: what the
// goal reduction (its chain of goals) and the final lowering (each pair's
// origin) both print. Internal to compiler/reduce/.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/goal.h"
#include "ir/term.h"

namespace gapps::reduction {

class GoalTexts {
public:
  // fieldNames: for a goal tree's `do`, (do left-wheel 0) rather than (do 0 0).
  GoalTexts(TermArena& terms, std::vector<std::string> fieldNames);

  // The goal form a term's head names, by the address of its interned name
  // (O(forms) pointer compares, not string compares: an origin's text is made
  // once per goal term of the program).
  std::optional<GoalForm> headForm(const Term* g) const {
    if (g->kind != TermKind::List || g->kids.empty() || g->kids[0]->kind != TermKind::Sym) return std::nullopt;
    for (size_t i = 0; i < kGoalFormCount; ++i)
      if (formNames_[i] == g->kids[0]->name) return static_cast<GoalForm>(i);
    return std::nullopt;
  }
  // The interned name of a form (the head symbol's address).
  const std::string* formName(GoalForm f) const { return formNames_[static_cast<size_t>(f)]; }
  // A goal term (ach/maint, or a conjunctive rule's (and A B)) as the user wrote
  // it: (ach P) for an ach with no Rex arguments; any other term as it prints.
  // goalText(const Goal*) in goal.h is the same for goal trees.
  // `limit`: the text may stop once it is longer (shortText), so that naming a
  // deep goal costs O(limit), not O(size of the goal).
  std::string goalText(const Term* g, size_t limit = SIZE_MAX) const;
  // At most 120 bytes of a goal's text (or of any term's).
  std::string shortText(const Term* g) const;
  std::string shortText(const Goal* g) const;
  // The goal's kind and functor, "ach_at" for (ach (at door1)), the conjuncts
  // of a conjunctive head joined by "_and_" (Origin::head).
  std::string goalHead(const Term* g) const;

private:
  const std::string* formNames_[kGoalFormCount] = {};  // interned goalFormName of each form
  std::vector<std::string> fieldNames_;
};

}  // namespace gapps::reduction
